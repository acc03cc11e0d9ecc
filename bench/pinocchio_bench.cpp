// pinocchio_bench: the robodyn_bench measurement through Pinocchio's C++ API, for
// bench/compare.py. Same command line, URDF files, locked joints, input pools and timing
// (bench/harness.hpp). Built by compare.py against the `pin` wheel with
// PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: every timed call whose argument types match an
// instantiation precompiled in libpinocchio_default (Eigen::Ref<const VectorXd> inputs) runs it.
#include <exception>
#include <string>
#include <vector>

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/cholesky.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/energy.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include "harness.hpp"

namespace {

const char* kUsage =
    "usage: pinocchio_bench [--json] [--reps N] [--pool N] [--seed S] [--calls N] [--only ALGORITHM]\n"
    "                       [--panda PANDA.urdf] [[--lock J1,J2] [--frame F] [--floating] NAME=PATH.urdf]...\n"
    "The robodyn_bench measurement through Pinocchio (see robodyn_bench --help).\n";

using Eigen::VectorXd;
using Ref = Eigen::Ref<const VectorXd>;
using pinocchio::Data;
using pinocchio::Model;

pinocchio::JointIndex joint_id(const Model& model, const std::string& name) {
  if (!model.existJointName(name)) throw std::invalid_argument("no joint named '" + name + "'");
  return model.getJointId(name);
}

/// The frame of the link moved by the last joint (robodyn's default end effector).
pinocchio::FrameIndex last_link_frame(const Model& model) {
  const auto last = static_cast<pinocchio::JointIndex>(model.njoints - 1);
  for (pinocchio::FrameIndex f = 0; f < model.frames.size(); ++f)
    if (model.frames[f].type == pinocchio::BODY && model.frames[f].parentJoint == last) return f;
  throw std::invalid_argument("the last joint moves no link");
}

/// The URDF model with the locked joints welded at their neutral position (q = 0).
Model load(const bench::RobotSpec& spec) {
  // robodyn's chain extraction drops the links beyond the tip; locking joints would keep them
  if (!spec.root.empty() || !spec.tip.empty())
    throw std::invalid_argument("--root and --tip are robodyn_bench's; give the chain as its own URDF");
  Model full;
  if (spec.floating)
    pinocchio::urdf::buildModel(spec.path, pinocchio::JointModelFreeFlyer(), full);
  else
    pinocchio::urdf::buildModel(spec.path, full);
  std::vector<pinocchio::JointIndex> locked;
  for (const std::string& name : spec.locked) locked.push_back(joint_id(full, name));
  if (locked.empty()) return full;
  return pinocchio::buildReducedModel(full, locked, pinocchio::neutral(full));
}

std::vector<bench::Result> run(const std::string& robot, const Model& model, pinocchio::FrameIndex frame,
                               const bench::Options& o) {
  const int n = model.nv;
  bench::Pool p = bench::make_pool(n, o.pool, o.seed);
  // pool entries to configurations, as robodyn_bench makes them
  const bool floating = model.nq != n;
  for (VectorXd& q : p.q) q = floating ? bench::floating_configuration(q) : q;
  Data data(model);
  pinocchio::Data::Matrix6x J = pinocchio::Data::Matrix6x::Zero(6, n);
  VectorXd qdd(n);
  std::vector<bench::Result> out;
  auto measure = [&](const std::string& algorithm, auto&& call) {
    if (o.only.empty() || o.only == algorithm) out.push_back(bench::measure(robot, n, algorithm, p.size(), o, call));
  };
  measure("rnea", [&](int k) -> decltype(auto) {
    return pinocchio::rnea(model, data, Ref(p.q[k]), Ref(p.qd[k]), Ref(p.qdd[k]));
  });
  measure("gravity_torque",
          [&](int k) -> decltype(auto) { return pinocchio::computeGeneralizedGravity(model, data, Ref(p.q[k])); });
  measure("nonlinear_effects",
          [&](int k) -> decltype(auto) { return pinocchio::nonLinearEffects(model, data, Ref(p.q[k]), Ref(p.qd[k])); });
  // Pinocchio's faster convention for each (measured): LOCAL, the default, for crba, which
  // fills the upper triangle only (robodyn fills both), and WORLD for aba
  measure("crba", [&](int k) -> decltype(auto) { return pinocchio::crba(model, data, Ref(p.q[k])); });
  measure("aba", [&](int k) -> decltype(auto) {
    return pinocchio::aba(model, data, Ref(p.q[k]), Ref(p.qd[k]), Ref(p.tau[k]), pinocchio::Convention::WORLD);
  });
  // M qdd = tau - nle by Pinocchio's sparse Cholesky factorization of M
  measure("forward_dynamics", [&](int k) -> decltype(auto) {
    pinocchio::crba(model, data, Ref(p.q[k]));
    pinocchio::nonLinearEffects(model, data, Ref(p.q[k]), Ref(p.qd[k]));
    qdd = p.tau[k] - data.nle;
    pinocchio::cholesky::decompose(model, data);
    return pinocchio::cholesky::solve(model, data, qdd);
  });
  // the frame origin's [linear; angular] velocity Jacobian in base-aligned axes, as robodyn's
  measure("jacobian", [&](int k) -> decltype(auto) {
    pinocchio::computeFrameJacobian(model, data, p.q[k], frame, pinocchio::LOCAL_WORLD_ALIGNED, J);
    return (J);
  });
  measure("kinetic_energy",
          [&](int k) { return pinocchio::computeKineticEnergy(model, data, Ref(p.q[k]), Ref(p.qd[k])); });
  // the Christoffel-consistent C(q, v) with C v = c, as robodyn's coriolis_matrix
  measure("coriolis_matrix", [&](int k) -> decltype(auto) {
    return pinocchio::computeCoriolisMatrix(model, data, Ref(p.q[k]), Ref(p.qd[k]));
  });
  // A_G (6 x nv), rows [linear; angular] about the centre of mass, as robodyn's
  measure("centroidal_momentum_matrix",
          [&](int k) -> decltype(auto) { return pinocchio::computeCentroidalMap(model, data, Ref(p.q[k])); });
  if (!floating) {
    // one RK4 step of x = [q, qd] under a held torque, dt = 1 ms: four aba calls and the vector
    // arithmetic of robodyn's Rk4 (q integrates as a vector: nq = nv on the benchmark robots)
    VectorXd x(2 * n), x_stage(2 * n), k1(2 * n), k2(2 * n), k3(2 * n), k4(2 * n);
    measure("rk4_step", [&](int k) -> decltype(auto) {
      const double dt = 1e-3;
      const auto f = [&](const VectorXd& xs, VectorXd& xdot) {
        xdot.head(n) = xs.tail(n);
        xdot.tail(n) = pinocchio::aba(model, data, Ref(xs.head(n)), Ref(xs.tail(n)), Ref(p.tau[k]),
                                      pinocchio::Convention::WORLD);
      };
      x << p.q[k], p.qd[k];
      f(x, k1);
      x_stage = x + 0.5 * dt * k1;
      f(x_stage, k2);
      x_stage = x + 0.5 * dt * k2;
      f(x_stage, k3);
      x_stage = x + dt * k3;
      f(x_stage, k4);
      x += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      return (x);
    });
  }
  // dtau/dq, dtau/dv (it also fills tau and the upper triangle of M); ddq/dq, ddq/dv (and M^-1)
  measure("rnea_derivatives", [&](int k) {
    pinocchio::computeRNEADerivatives(model, data, Ref(p.q[k]), Ref(p.qd[k]), Ref(p.qdd[k]));
    return bench::derivatives(data.dtau_dq, data.dtau_dv);
  });
  measure("forward_dynamics_derivatives", [&](int k) {
    pinocchio::computeABADerivatives(model, data, Ref(p.q[k]), Ref(p.qd[k]), Ref(p.tau[k]));
    return bench::derivatives(data.ddq_dq, data.ddq_dv);
  });
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const bench::Options o = bench::parse(argc, argv, kUsage);
  if (!o.chains.empty() || o.robots.empty()) {
    std::fprintf(stderr, "pinocchio_bench: give URDF robots (built-in chains are robodyn_bench's)\n\n%s", kUsage);
    return 2;
  }
  std::vector<bench::Result> results;
  try {
    for (const bench::RobotSpec& spec : o.robots) {
      const Model model = load(spec);
      if (!spec.frame.empty() && !model.existFrame(spec.frame))
        throw std::invalid_argument("no frame named '" + spec.frame + "'");
      const pinocchio::FrameIndex frame = spec.frame.empty() ? last_link_frame(model) : model.getFrameId(spec.frame);
      for (bench::Result& r : run(spec.name, model, frame, o)) results.push_back(r);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pinocchio_bench: %s\n", e.what());
    return 1;
  }
  bench::report(results, o, "pinocchio");
  return 0;
}
