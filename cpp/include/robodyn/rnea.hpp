// Recursive Newton-Euler inverse dynamics and the terms it yields (RBDA Table 5.1).
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// tau = (M(q) + B_m) qdd + c(q, qd) + g(q) + tau_f(qd), all inputs of size N: the whole
/// model, with motors and friction when configured (LuGre in its steady state). O(N).
const VectorXd& rnea(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                     const ConstVectorRef& qdd);

/// g(q) = rnea(q, 0, 0). O(N).
const VectorXd& gravity_torque(const Model& model, Data& data, const ConstVectorRef& q);

/// c(q, qd) = rnea(q, qd, 0) with gravity off: Coriolis and centrifugal torques. O(N).
const VectorXd& coriolis(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd);

/// c(q, qd) + g(q): rnea(q, qd, 0) without friction. O(N).
const VectorXd& nonlinear_effects(const Model& model, Data& data, const ConstVectorRef& q,
                                  const ConstVectorRef& qd);

}  // namespace robodyn
