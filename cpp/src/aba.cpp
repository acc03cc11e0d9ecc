#include "robodyn/aba.hpp"

#include <stdexcept>

#include "algorithms.hpp"
#include "external_forces.hpp"
#include "format.hpp"
#include "joint.hpp"
#include "robodyn/crba.hpp"
#include "robodyn/friction.hpp"
#include "robodyn/rnea.hpp"

namespace robodyn {

namespace {

// ABA's passes over bodies 0..n-1 of a tree (RBDA §7.3 with a fixed frame): qdd of their joints
// into data.qdd from q, qd, tau, the friction tau_f and the wrenches fext on those bodies (null: none)
template <bool MultiDof, typename S>
void articulated_body(const Model& model, DataTpl<S>& data, const Eigen::Ref<const VectorX<S>>& q,
                      const Eigen::Ref<const VectorX<S>>& qd, const Eigen::Ref<const VectorX<S>>& tau,
                      const VectorX<S>* tau_f, const ExternalForces* fext, int n) {
  using detail::all_positive;
  constexpr bool multi_dof = MultiDof;
  // pass 1: placements, joint axes s_i, velocities, velocity-product accelerations, rigid-body
  // inertias and bias forces, all in base coordinates
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    detail::place_body(model, data, i, q.data(), multi_dof);
    const Vector6<S>& s = data.s0[i] = detail::joint_axis_in_base(model, data, i);
    const Vector6<S> vJ = s * qd[data.idx_v[i]];
    Vector6<S>& v = data.v[i];
    v = p < 0 ? vJ : Vector6<S>(data.v[p] + vJ);
    data.c_bias[i] = cross_motion(v, vJ);
    if (multi_dof && detail::ends_multi_dof(model, i))
      data.c_bias[i] += detail::motion_in_base(data, i, detail::multi_dof_bias(model, i, qd.data(), qd.data()));
    if (multi_dof && detail::massless_sub_body(model, i)) {
      data.IA[i].setZero();
      data.pA[i].setZero();
      continue;
    }
    const InertiaTpl<S> Y = model.I[i].transformed_by_transpose(TransformTpl<S>{data.oR[i].transpose(), data.op[i]});
    data.IA[i] = Y.matrix();
    data.pA[i] = cross_force(v, Y * v);
  }
  // the external wrenches leave the bias forces of their bodies
  if (fext)
    for (const ExternalForce& e : *fext) {
      const int body = model.frames[e.frame].body;
      if (body >= 0 && body < n) data.pA[body] -= detail::force_in_base(model, data, e);
    }
  // pass 2: articulated-body inertias and bias forces, tip to base; in base coordinates a
  // child's terms add to its parent's untransformed
  for (int i = n - 1; i >= 0; --i) {
    const int iv = data.idx_v[i];
    const Vector6<S>& s = data.s0[i];
    Vector6<S>& U = data.U[i];
    U.noalias() = data.IA[i] * s;
    data.D[i] = s.dot(U) + (model.has_motors() ? model.B_m(iv, iv) : 0.0);  // armature
    if (!all_positive(data.D[i]))
      throw std::domain_error("articulated inertia of joint '" + model.joint_names[i] + "' is not positive at q = " +
                              detail::fmt_vector(q) + " (a massless subtree?)");
    data.u[i] = tau[iv] - s.dot(data.pA[i]) - (tau_f ? (*tau_f)[iv] : 0.0);
    const int p = model.parent[i];
    if (p < 0) continue;
    // Ia = IA - U U^T / D, pa = pA + Ia c + U u / D
    const Vector6<S>& c = data.c_bias[i];
    data.pA[p].noalias() += data.pA[i] + data.IA[i] * c + U * ((data.u[i] - U.dot(c)) / data.D[i]);
    data.IA[p] += data.IA[i];
    data.IA[p].noalias() -= U * (U.transpose() / data.D[i]);
  }
  // pass 3: accelerations, base to tip
  const Vector6<S> a0 = detail::base_acceleration<S>(model);
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    const int iv = data.idx_v[i];
    Vector6<S>& a = data.a[i];
    a = (p < 0 ? a0 : data.a[p]) + data.c_bias[i];
    data.qdd[iv] = (data.u[i] - data.U[i].dot(a)) / data.D[i];
    a += data.s0[i] * data.qdd[iv];
  }
}

}  // namespace

namespace detail {

void aba_leading(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                 const ConstVectorRef& tau, int n, const ExternalForces* fext) {
  const VectorXd* tau_f = model.has_friction() ? &friction_torque(model, data, qd) : nullptr;
  if (model.has_multi_dof_joints())
    articulated_body<true>(model, data, q, qd, tau, tau_f, fext, n);
  else
    articulated_body<false>(model, data, q, qd, tau, tau_f, fext, n);
}

}  // namespace detail

namespace {

// aba with the wrenches fext (null: none)
const VectorXd& articulated_dynamics(const Model& model, Data& data, const ConstVectorRef& q,
                                     const ConstVectorRef& qd, const ConstVectorRef& tau,
                                     const ExternalForces* fext) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  detail::check_size(model, tau, "tau");
  if (!model.is_tree())
    throw std::invalid_argument("aba needs a tree without coordinate map and a diagonal B_m; use forward_dynamics");
  detail::aba_leading(model, data, q, qd, tau, model.nbodies(), fext);
  return data.qdd;
}

// forward_dynamics with the wrenches fext (null: none)
const VectorXd& cholesky_dynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                                  const ConstVectorRef& tau, const ExternalForces* fext) {
  detail::check_size(model, tau, "tau");
  detail::joint_sin_cos(model, data, q);
  detail::crba_from_sin_cos(model, data, q);
  detail::nonlinear_effects_from_sin_cos(model, data, q, qd, fext);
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

}  // namespace

const VectorXd& aba(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                    const ConstVectorRef& tau) {
  return articulated_dynamics(model, data, q, qd, tau, nullptr);
}

const VectorXd& aba(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                    const ConstVectorRef& tau, const ExternalForces& fext) {
  detail::check_external_forces(model, fext);
  return articulated_dynamics(model, data, q, qd, tau, fext.empty() ? nullptr : &fext);
}

const VectorXd& forward_dynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                                 const ConstVectorRef& tau) {
  return cholesky_dynamics(model, data, q, qd, tau, nullptr);
}

const VectorXd& forward_dynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                                 const ConstVectorRef& tau, const ExternalForces& fext) {
  detail::check_external_forces(model, fext);
  return cholesky_dynamics(model, data, q, qd, tau, fext.empty() ? nullptr : &fext);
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
    if (!all_positive(U(k, k)))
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
