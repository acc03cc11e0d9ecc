#include "robodyn/momentum.hpp"

#include <stdexcept>

#include "algorithms.hpp"
#include "joint.hpp"
#include "robodyn/crba.hpp"
#include "robodyn/friction.hpp"
#include "robodyn/rnea.hpp"

namespace robodyn {
namespace {

// dT/dq of the tree into `out` (tree_dof)
void tree_kinetic_gradient(const Model& model, Data& data, const detail::TreeState& s, VectorXd& out) {
  const int n = model.nbodies();
  // forward pass: velocities and momenta h_i = I_i v_i, in body coordinates
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    const Transform& X = detail::place_joint(model, data, i, s.q, false);
    Vector6d& v = data.v[i];
    v = p < 0 ? Vector6d::Zero() : X.apply(data.v[p]);
    v[detail::axis_index(model.joint_type[i])] += s.qd[i];
    data.f[i] = model.I[i] * v;
  }
  // backward pass: subtree momenta H_i, and dT/dq_i = -H_i . (S_i x v_i)
  for (int i = n - 1; i >= 0; --i) {
    Vector6d S = Vector6d::Zero();
    S[detail::axis_index(model.joint_type[i])] = 1.0;
    out[i] = -data.f[i].dot(cross_motion(S, data.v[i]));
    const int p = model.parent[i];
    if (p >= 0) data.f[p] += data.X_up[i].apply_transpose(data.f[i]);
  }
}

}  // namespace

const VectorXd& kinetic_energy_gradient(const Model& model, Data& data, const ConstVectorRef& q,
                                        const ConstVectorRef& qd) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  detail::refuse_multi_dof(model, "kinetic_energy_gradient");
  const detail::TreeState s = detail::to_tree(model, data, q, qd.data(), nullptr);
  if (!model.has_coordinate_map()) {
    tree_kinetic_gradient(model, data, s, data.dT_dq);
  } else {
    tree_kinetic_gradient(model, data, s, data.tau_tree);
    data.dT_dq.noalias() = model.T.transpose() * data.tau_tree;
  }
  return data.dT_dq;
}

const VectorXd& momentum_dynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& p,
                                  const ConstVectorRef& tau) {
  detail::check_size(model, p, "p");
  detail::check_size(model, tau, "tau");
  const int N = model.dof();
  // qd = M^-1 p
  crba(model, data, q);
  data.llt.compute(data.M);
  if (data.llt.info() != Eigen::Success)
    throw detail::not_positive_definite(q);
  auto qd = data.x_momentum.head(N);
  auto pd = data.x_momentum.tail(N);
  qd = p;
  data.llt.solveInPlace(qd);
  // pd = tau - tau_f + dT/dq - g
  pd = tau + kinetic_energy_gradient(model, data, q, qd) - gravity_torque(model, data, q);
  if (model.has_friction()) pd -= friction_torque(model, data, qd);
  return data.x_momentum;
}

}  // namespace robodyn
