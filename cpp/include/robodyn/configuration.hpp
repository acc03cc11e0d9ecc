// The configuration space of a model: q has nq entries, velocities nv (docs/math.md §1.6).
#pragma once

#include "robodyn/data.hpp"
#include "robodyn/kinematics.hpp"

namespace robodyn {

using VectorRef = Eigen::Ref<VectorXd>;

/// How far from unit norm a quaternion (or a planar joint's (cos, sin)) in q may be: the
/// algorithms use it normalized; beyond this they refuse q.
constexpr double kUnitTolerance = 1e-6;

/// The neutral configuration: every coordinate 0, each quaternion (0, 0, 0, 1), each planar
/// (cos, sin) = (1, 0). q: nq.
void neutral(const Model& model, VectorRef q);

/// out = q (+) v, the configuration reached from q after moving at the velocity v for unit time
/// (pin.integrate): q + v for 1-dof joints, the exponential of SE(3), SO(3) or SE(2) applied in the
/// child frame for multi-dof joints. out (nq) may be q.
void integrate(const Model& model, const ConstVectorRef& q, const ConstVectorRef& v, VectorRef out);

/// v = q1 (-) q0, the velocity that moves q0 to q1 in unit time (pin.difference): the inverse of
/// integrate, by the shortest rotation. v: nv.
void difference(const Model& model, const ConstVectorRef& q0, const ConstVectorRef& q1, VectorRef v);

/// Each quaternion and planar (cos, sin) of q divided by its norm (nonzero and finite, else
/// std::invalid_argument).
void normalize(const Model& model, VectorRef q);

/// dexp^-1_theta(xi) to third order, joint by joint: xi - [theta, xi] / 2 + [theta, [theta, xi]] / 12
/// on multi-dof joints, xi on 1-dof ones (theta, xi, out: nv; out may not alias them). For
/// Runge-Kutta-Munthe-Kaas stages q(t) = q0 (+) theta(t): theta' = dexp^-1_{-theta}(v).
void dexp_inverse(const Model& model, const ConstVectorRef& theta, const ConstVectorRef& xi, VectorRef out);

namespace detail {

/// Throws std::invalid_argument unless q has the model's nq entries, each quaternion and planar
/// (cos, sin) pair of unit norm within kUnitTolerance.
void check_multi_dof_configuration(const Model& model, const Eigen::Ref<const VectorXd>& q);
inline void check_configuration(const Model& model, const Eigen::Ref<const VectorXd>& q) {
  if (q.size() != model.dof() || model.has_multi_dof_joints()) check_multi_dof_configuration(model, q);
}

/// The offset in q of the k-th multi-dof joint's configuration (model.multi_dof_first[k]).
int configuration_offset(const Model& model, int k);

}  // namespace detail

}  // namespace robodyn
