// Forward dynamics: articulated-body algorithm and CRBA + Cholesky.
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// qdd = (M + B_m)^-1 (tau - c - g - tau_f) by the articulated-body algorithm (RBDA Table
/// 7.1), B_m as joint armature. O(N). Needs model.is_tree() (std::invalid_argument otherwise);
/// throws std::domain_error when a joint's articulated inertia is not positive.
const VectorXd& aba(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                    const ConstVectorRef& tau);

/// qdd = (M + B_m)^-1 (tau - c - g - tau_f) by CRBA, RNEA and a Cholesky factorization, for
/// every model (coordinate maps and coupled transmissions included). O(N^3).
/// Throws std::domain_error when M is not positive definite (massless subtrees).
const VectorXd& forward_dynamics(const Model& model, Data& data, const ConstVectorRef& q,
                                 const ConstVectorRef& qd, const ConstVectorRef& tau);

}  // namespace robodyn
