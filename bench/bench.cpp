// robodyn_bench: median ns/call of every robodyn algorithm on URDF robots or on seeded
// random chains built in code.
#include <exception>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "harness.hpp"
#include "robodyn/robodyn.hpp"

namespace {

const char* kUsage =
    "usage: robodyn_bench [--json] [--reps N] [--pool N] [--seed S] [--calls N] [--only ALGORITHM]\n"
    "                     [--chains N1,N2,...] [--panda PANDA.urdf]\n"
    "                     [[--root LINK] [--tip LINK] [--lock J1,J2] [--frame F] [--floating] NAME=PATH.urdf]...\n"
    "Prints the median ns/call of rnea, gravity_torque, nonlinear_effects, crba, aba, forward_dynamics\n"
    "(CRBA + Cholesky), jacobian, kinetic_energy, coriolis_matrix, centroidal_momentum_matrix, rk4_step,\n"
    "rnea_derivatives and forward_dynamics_derivatives\n"
    "for each robot (rk4_step on fixed bases only). Robot options apply to the next\n"
    "NAME=PATH only (--floating: a free-flyer at the root); --panda P is short for --lock panda_finger_joint1,panda_finger_joint2 panda=P.\n"
    "Without robots, runs random chains of --chains joints (default 2,7,15,30,60).\n"
    "--only runs one algorithm; --calls N runs each algorithm N times untimed (for instruction counts).\n";

using robodyn::Matrix3d;
using robodyn::Vector3d;

Matrix3d random_rotation(bench::Rng& rng) {
  using Eigen::AngleAxisd;
  return (AngleAxisd(rng.uniform(-M_PI, M_PI), Vector3d::UnitZ()) *
          AngleAxisd(rng.uniform(-M_PI, M_PI), Vector3d::UnitY()) *
          AngleAxisd(rng.uniform(-M_PI, M_PI), Vector3d::UnitX()))
      .toRotationMatrix();
}

Vector3d random_vector(bench::Rng& rng, double scale) {
  return Vector3d(rng.uniform(-scale, scale), rng.uniform(-scale, scale), rng.uniform(-scale, scale));
}

// a solid box of random mass and size, turned and shifted at random
robodyn::BodyInertia random_inertia(bench::Rng& rng) {
  const double m = rng.uniform(0.2, 5.0);
  const Vector3d d(rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
  const Vector3d principal =
      m / 12.0 * Vector3d(d.y() * d.y() + d.z() * d.z(), d.x() * d.x() + d.z() * d.z(), d.x() * d.x() + d.y() * d.y());
  const Matrix3d Q = random_rotation(rng);
  return {m, random_vector(rng, 0.2), Q * principal.asDiagonal() * Q.transpose()};
}

/// A serial chain of n joints, 30% prismatic, with random placements, axes and inertias
/// (the distribution of bench/random_chain.py; the stream of numbers differs).
robodyn::Model random_chain(int n, std::uint64_t seed) {
  bench::Rng rng(seed * 1000003ULL + static_cast<std::uint64_t>(n));
  robodyn::Model model("base_link");
  std::string parent = "base_link";
  for (int i = 0; i < n; ++i) {
    const auto type = rng.uniform(0.0, 1.0) < 0.3 ? robodyn::JointType::Prismatic : robodyn::JointType::Revolute;
    const robodyn::Placement origin{random_rotation(rng), random_vector(rng, 0.4)};
    // a uniform direction on the sphere
    const double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(-M_PI, M_PI), s = std::sqrt(1.0 - z * z);
    const Vector3d axis(s * std::cos(phi), s * std::sin(phi), z);
    const std::string link = "link" + std::to_string(i);
    model.add_body(link, parent, "joint" + std::to_string(i), type, axis, origin, random_inertia(rng));
    parent = link;
  }
  return model;
}

std::vector<bench::Result> run(const std::string& robot, const robodyn::Model& model, int frame,
                               const bench::Options& o) {
  using Eigen::VectorXd;
  const int n = model.dof();
  bench::Pool p = bench::make_pool(n, o.pool, o.seed);
  const bool floating = model.nq() != n;
  if (floating)
    for (VectorXd& q : p.q) q = bench::floating_configuration(q);
  robodyn::Data data(model);
  std::vector<bench::Result> out;
  auto measure = [&](const std::string& algorithm, auto&& call) {
    if (o.only.empty() || o.only == algorithm) out.push_back(bench::measure(robot, n, algorithm, p.size(), o, call));
  };
  measure("rnea", [&](int k) -> decltype(auto) { return robodyn::rnea(model, data, p.q[k], p.qd[k], p.qdd[k]); });
  measure("gravity_torque", [&](int k) -> decltype(auto) { return robodyn::gravity_torque(model, data, p.q[k]); });
  measure("nonlinear_effects",
          [&](int k) -> decltype(auto) { return robodyn::nonlinear_effects(model, data, p.q[k], p.qd[k]); });
  measure("crba", [&](int k) -> decltype(auto) { return robodyn::crba(model, data, p.q[k]); });
  measure("aba", [&](int k) -> decltype(auto) { return robodyn::aba(model, data, p.q[k], p.qd[k], p.tau[k]); });
  measure("forward_dynamics",
          [&](int k) -> decltype(auto) { return robodyn::forward_dynamics(model, data, p.q[k], p.qd[k], p.tau[k]); });
  measure("jacobian", [&](int k) -> decltype(auto) { return robodyn::jacobian(model, data, p.q[k], frame); });
  measure("kinetic_energy", [&](int k) { return robodyn::kinetic_energy(model, data, p.q[k], p.qd[k]); });
  measure("coriolis_matrix",
          [&](int k) -> decltype(auto) { return robodyn::coriolis_matrix(model, data, p.q[k], p.qd[k]); });
  measure("centroidal_momentum_matrix",
          [&](int k) -> decltype(auto) { return robodyn::centroidal_momentum_matrix(model, data, p.q[k]); });
  if (!floating) {  // on a floating base q integrates on the manifold, which Pinocchio's step does not
    // one RK4 step of x = [q, qd] under a held torque, dt = 1 ms
    robodyn::Rk4 rk4(model);
    Eigen::VectorXd x(2 * n);
    measure("rk4_step", [&](int k) -> decltype(auto) {
      x << p.q[k], p.qd[k];
      rk4.step(data, x, p.tau[k], 1e-3);
      return (x);
    });
  }
  // dtau/dq, dtau/dqd; dqdd/dq, dqdd/dqd (and M^-1, not fingerprinted: Pinocchio fills its upper triangle)
  measure("rnea_derivatives", [&](int k) {
    const auto d = robodyn::rnea_derivatives(model, data, p.q[k], p.qd[k], p.qdd[k]);
    return bench::derivatives(d.dtau_dq, d.dtau_dqd);
  });
  measure("forward_dynamics_derivatives", [&](int k) {
    const auto d = robodyn::forward_dynamics_derivatives(model, data, p.q[k], p.qd[k], p.tau[k]);
    return bench::derivatives(d.dqdd_dq, d.dqdd_dqd);
  });
  return out;
}

robodyn::Model load(const bench::RobotSpec& spec) {
  robodyn::urdf::Options options;
  options.root = spec.root;
  options.tip = spec.tip;
  options.locked_joints = spec.locked;
  options.friction = false;  // the rigid-body terms alone, as Pinocchio computes them
  options.floating_base = spec.floating;
  return robodyn::urdf::load(spec.path, options);
}

}  // namespace

int main(int argc, char** argv) {
  bench::Options o = bench::parse(argc, argv, kUsage);
  if (o.robots.empty() && o.chains.empty()) o.chains = {2, 7, 15, 30, 60};
  std::vector<bench::Result> results;
  try {
    for (const bench::RobotSpec& spec : o.robots) {
      const robodyn::Model model = load(spec);
      const int frame = spec.frame.empty() ? model.end_effector : model.frame_id(spec.frame);
      for (bench::Result& r : run(spec.name, model, frame, o)) results.push_back(r);
    }
    for (int n : o.chains) {
      const robodyn::Model model = random_chain(n, o.seed);
      for (bench::Result& r : run("chain" + std::to_string(n), model, model.end_effector, o)) results.push_back(r);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robodyn_bench: %s\n", e.what());
    return 1;
  }
  bench::report(results, o, "robodyn");
  return 0;
}
