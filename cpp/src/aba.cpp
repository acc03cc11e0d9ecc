#include "robodyn/aba.hpp"

#include <stdexcept>

#include "algorithms.hpp"
#include "format.hpp"
#include "joint.hpp"
#include "robodyn/crba.hpp"
#include "robodyn/friction.hpp"
#include "robodyn/rnea.hpp"

namespace robodyn {

namespace detail {

void aba_leading(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                 const ConstVectorRef& tau, int n) {
  const VectorXd* tau_f = model.has_friction() ? &friction_torque(model, data, qd) : nullptr;
  // pass 1: placements, joint axes s_i, velocities, velocity-product accelerations, rigid-body
  // inertias and bias forces, all in base coordinates (RBDA §7.3 with a fixed frame)
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    detail::place_body(model, data, i, q[i]);
    const Vector6d& s = data.s0[i] = detail::joint_axis_in_base(model, data, i);
    const Vector6d vJ = s * qd[i];
    Vector6d& v = data.v[i];
    v = p < 0 ? vJ : Vector6d(data.v[p] + vJ);
    data.c_bias[i] = cross_motion(v, vJ);
    const Inertia Y = model.I[i].transformed_by_transpose(Transform{data.oR[i].transpose(), data.op[i]});
    data.IA[i] = Y.matrix();
    data.pA[i] = cross_force(v, Y * v);
  }
  // pass 2: articulated-body inertias and bias forces, tip to base; in base coordinates a
  // child's terms add to its parent's untransformed
  for (int i = n - 1; i >= 0; --i) {
    const Vector6d& s = data.s0[i];
    Vector6d& U = data.U[i];
    U.noalias() = data.IA[i] * s;
    data.D[i] = s.dot(U) + (model.has_motors() ? model.B_m(i, i) : 0.0);  // armature
    if (!(data.D[i] > 0.0))
      throw std::domain_error("articulated inertia of joint '" + model.joint_names[i] + "' is not positive at q = " +
                              detail::fmt_vector(q) + " (a massless subtree?)");
    data.u[i] = tau[i] - s.dot(data.pA[i]) - (tau_f ? (*tau_f)[i] : 0.0);
    const int p = model.parent[i];
    if (p < 0) continue;
    // Ia = IA - U U^T / D, pa = pA + Ia c + U u / D
    const Vector6d& c = data.c_bias[i];
    data.pA[p].noalias() += data.pA[i] + data.IA[i] * c + U * ((data.u[i] - U.dot(c)) / data.D[i]);
    data.IA[p] += data.IA[i];
    data.IA[p].noalias() -= U * (U.transpose() / data.D[i]);
  }
  // pass 3: accelerations, base to tip
  const Vector6d a0 = detail::base_acceleration(model);
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    Vector6d& a = data.a[i];
    a = (p < 0 ? a0 : data.a[p]) + data.c_bias[i];
    data.qdd[i] = (data.u[i] - data.U[i].dot(a)) / data.D[i];
    a += data.s0[i] * data.qdd[i];
  }
}

}  // namespace detail

const VectorXd& aba(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                    const ConstVectorRef& tau) {
  detail::check_size(model, q, "q");
  detail::check_size(model, qd, "qd");
  detail::check_size(model, tau, "tau");
  if (!model.is_tree())
    throw std::invalid_argument("aba needs a tree without coordinate map and a diagonal B_m; use forward_dynamics");
  detail::aba_leading(model, data, q, qd, tau, model.nbodies());
  return data.qdd;
}

const VectorXd& forward_dynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                                 const ConstVectorRef& tau) {
  detail::check_size(model, tau, "tau");
  detail::joint_sin_cos(model, data, q);
  detail::crba_from_sin_cos(model, data, q);
  detail::nonlinear_effects_from_sin_cos(model, data, q, qd);
  data.qdd = tau - data.nle;
  if (model.has_friction()) data.qdd -= friction_torque(model, data, qd);
  if (model.is_tree()) {
    detail::factor_tree(model, data, q);
    detail::solve_tree(model, data, data.qdd);
    return data.qdd;
  }
  data.llt.compute(data.M);
  if (data.llt.info() != Eigen::Success)
    throw detail::not_positive_definite(q);
  data.llt.solveInPlace(data.qdd);
  return data.qdd;
}

namespace detail {

std::domain_error not_positive_definite(const ConstVectorRef& q) {
  return std::domain_error("the inertia matrix M(q) is not positive definite at q = " + fmt_vector(q) +
                           " (a massless subtree?)");
}

void factor_tree(const Model& model, Data& data, const ConstVectorRef& q) {
  MatrixXd& U = data.M_ldl;  // the upper triangle: U(i, k) for i an ancestor of k
  U = data.M;
  const int c = chain_prefix(model);
  for (int k = model.nbodies() - 1; k >= 0; --k) {
    if (!(U(k, k) > 0.0))
      throw not_positive_definite(q);
    for (int i = model.parent[k]; i >= 0; i = model.parent[i]) {
      // the ancestors j of i (and i itself) lose a times their entry in column k
      const double a = U(i, k) / U(k, k);
      if (i < c)
        U.col(i).head(i + 1) -= a * U.col(k).head(i + 1);
      else
        for (int j = i; j >= 0; j = model.parent[j]) U(j, i) -= a * U(j, k);
      U(i, k) = a;
    }
  }
}

}  // namespace detail

}  // namespace robodyn
