#include "robodyn/elastic.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "robodyn/aba.hpp"
#include "robodyn/energy.hpp"
#include "algorithms.hpp"
#include "format.hpp"
#include "tree_copy.hpp"

namespace robodyn {
namespace {

using detail::fmt;

// Throws std::invalid_argument unless the model, workspace and inputs fit N elastic joints.
void check_sizes(const Model& model, const ElasticData& data, const ElasticJoints& elastic, const ConstVectorRef& x) {
  const Eigen::Index N = elastic.K.size();
  if (model.dof() != 2 * N)
    throw std::invalid_argument("elastic joints: the model has " + std::to_string(model.dof()) +
                                " coordinates, expected 2N = " + std::to_string(2 * N) + " (q and theta)");
  if (data.u.size() != model.dof() || static_cast<int>(data.data.v.size()) != model.nbodies())
    throw std::invalid_argument("elastic data was built for another model: build ElasticData(model) again");
  if (x.size() != 4 * N)
    throw std::invalid_argument("x has size " + std::to_string(x.size()) + ", expected 4N = " + std::to_string(4 * N));
}

// Whether the motors decouple from the links: bodies N..2N-1 are revolute leaves on the base,
// massless, spinning about a principal axis (I e_z = B e_z, B > 0), as reduced_elastic_model
// builds them. On them ABA gives thetadd = (u - tau_f) / B exactly.
bool motors_decouple(const Model& model) {
  const int n = model.nbodies(), N = n / 2;
  if (n % 2 != 0 || !model.is_tree() || model.has_motors()) return false;
  for (int i = N; i < n; ++i) {
    const Inertia& I = model.I[i];
    if (model.parent[i] >= 0 || model.joint_type[i] != JointType::Revolute || I.m != 0.0 || !I.h.isZero() ||
        I.I(0, 2) != 0.0 || I.I(1, 2) != 0.0 || !(I.I(2, 2) > 0.0))
      return false;
  }
  return true;  // and no body hangs from a motor: every body after N has the base as parent
}

// xdot of the reduced model at u: ABA on the N links, then each motor on its own
void decoupled_dynamics(const Model& model, ElasticData& data, const ConstVectorRef& x) {
  const int N = model.nbodies() / 2, n = 2 * N;
  Data& d = data.data;
  detail::aba_leading(model, d, x.head(n), x.tail(n), data.u, N);
  data.xdot.head(n) = x.tail(n);
  data.xdot.segment(n, N) = d.qdd.head(N);
  for (int i = N; i < n; ++i)
    data.xdot[n + i] = (data.u[i] - (model.has_friction() ? d.tau_f[i] : 0.0)) / model.I[i].I(2, 2);
}

// xdot under the transmission torques, tau on the motors and, when given, f on (q, theta)
const VectorXd& elastic_dynamics_(const Model& model, ElasticData& data, const ElasticJoints& elastic,
                                  const ConstVectorRef& x, const ConstVectorRef& tau, const ConstVectorRef* f) {
  check_sizes(model, data, elastic, x);
  const Eigen::Index N = elastic.K.size(), n = 2 * N;
  if (tau.size() != N)
    throw std::invalid_argument("tau has size " + std::to_string(tau.size()) + ", expected N = " + std::to_string(N));
  // the transmission torque on the links (spring and damper), its reaction on the motors
  data.u.head(N) = -(elastic.K.cwiseProduct(x.head(N) - x.segment(N, N)) +
                     elastic.D.cwiseProduct(x.segment(n, N) - x.tail(N)));
  data.u.tail(N) = tau - data.u.head(N);
  if (f) data.u += *f;
  if (motors_decouple(model)) {
    decoupled_dynamics(model, data, x);
    return data.xdot;
  }
  const VectorXd& a = model.is_tree() ? aba(model, data.data, x.head(n), x.tail(n), data.u)
                                      : forward_dynamics(model, data.data, x.head(n), x.tail(n), data.u);
  data.xdot.head(n) = x.tail(n);
  data.xdot.tail(n) = a;
  return data.xdot;
}

}  // namespace

ElasticJoints::ElasticJoints(const VectorXd& stiffness, const VectorXd& damping)
    : K(stiffness), D(damping.size() == 0 ? VectorXd::Zero(stiffness.size()) : damping) {
  if (K.size() == 0) throw ModelError("elastic joints: give one stiffness per joint, got none");
  if (D.size() != K.size())
    throw ModelError("elastic joints: " + std::to_string(K.size()) + " stiffnesses but " + std::to_string(D.size()) +
                     " dampings");
  for (Eigen::Index i = 0; i < K.size(); ++i) {
    if (!std::isfinite(K[i]) || !(K[i] > 0.0))
      throw ModelError("stiffness of joint " + std::to_string(i) + " must be finite and positive, got " + fmt(K[i]));
    if (!std::isfinite(D[i]) || D[i] < 0.0)
      throw ModelError("damping of joint " + std::to_string(i) + " must be finite and non-negative, got " + fmt(D[i]));
  }
}

Model reduced_elastic_model(const Model& rigid, const VectorXd& B) {
  if (rigid.has_multi_dof_joints())
    throw ModelError("reduced_elastic_model: not available on a model with multi-dof joints (joint '" +
                     rigid.multi_dof_names[0] + "'): a motor drives each 1-dof joint");
  const int N = rigid.dof(), n = rigid.tree_dof();
  if (B.size() != N)
    throw ModelError("motor inertia: give one per joint (" + std::to_string(N) + "), got " + std::to_string(B.size()));
  Model out = detail::copy_tree(rigid, [](Model&, int) {});
  // motor j after the links: spin inertia B_j about the axis of the joint q_j drives at q = 0, on the base
  Data home(rigid);
  forward_kinematics(rigid, home, VectorXd::Zero(N));
  for (int j = 0; j < N; ++j) {
    if (!std::isfinite(B[j]) || !(B[j] > 0.0))
      throw ModelError("motor inertia of joint '" + rigid.coordinate_names[j] + "' must be finite and positive, got " +
                       fmt(B[j]));
    const int i = detail::driven_body(rigid, j);
    const BodyInertia spin{0.0, Vector3d::Zero(), Vector3d(B[j] / 2.0, B[j] / 2.0, B[j]).asDiagonal()};
    out.add_body(rigid.body_names[i] + "_rotor", rigid.frames[0].name, rigid.coordinate_names[j] + "_motor",
                 JointType::Revolute, Vector3d::UnitZ(), Placement{home.oR[i], home.op[i]}, spin,
                 rigid.coordinate_limits[j]);
  }
  // a mapped rigid robot: its links keep q_tree = T q + q0, the motors their own coordinates
  if (rigid.has_coordinate_map()) {
    MatrixXd T = MatrixXd::Zero(n + N, 2 * N);
    T.topLeftCorner(n, N) = rigid.T;
    T.bottomRightCorner(N, N).setIdentity();
    VectorXd q0 = VectorXd::Zero(n + N);
    q0.head(n) = rigid.q0;
    std::vector<std::string> names = rigid.coordinate_names;
    std::vector<JointLimits> limits = rigid.coordinate_limits;
    for (int j = 0; j < N; ++j) {
      names.push_back(out.joint_names[n + j]);
      limits.push_back(rigid.coordinate_limits[j]);
    }
    out.set_coordinate_map(T, q0, names, limits);
  }
  detail::copy_end_effector_and_friction(rigid, out);
  return out;
}

ElasticData::ElasticData(const Model& model)
    : data(model), u(VectorXd::Zero(model.dof())), xdot(VectorXd::Zero(2 * model.dof())) {}

const VectorXd& elastic_dynamics(const Model& model, ElasticData& data, const ElasticJoints& elastic,
                                 const ConstVectorRef& x, const ConstVectorRef& tau) {
  return elastic_dynamics_(model, data, elastic, x, tau, nullptr);
}

const VectorXd& elastic_dynamics(const Model& model, ElasticData& data, const ElasticJoints& elastic,
                                 const ConstVectorRef& x, const ConstVectorRef& tau, const ConstVectorRef& f) {
  if (f.size() != model.dof())
    throw std::invalid_argument("f has size " + std::to_string(f.size()) + ", expected 2N = " +
                                std::to_string(model.dof()));
  return elastic_dynamics_(model, data, elastic, x, tau, &f);
}

double elastic_energy(const Model& model, ElasticData& data, const ElasticJoints& elastic, const ConstVectorRef& x) {
  check_sizes(model, data, elastic, x);
  const Eigen::Index N = elastic.K.size(), n = 2 * N;
  const double T = kinetic_energy(model, data.data, x.head(n), x.tail(n));
  const double U = potential_energy(model, data.data, x.head(n));
  const double U_spring = 0.5 * (elastic.K.array() * (x.head(N) - x.segment(N, N)).array().square()).sum();
  return T + U + U_spring;
}

}  // namespace robodyn
