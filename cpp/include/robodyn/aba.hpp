// Forward dynamics: articulated-body algorithm and CRBA + Cholesky.
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// qdd = M^-1 (tau - c - g) by the articulated-body algorithm (RBDA Table 7.1). O(N).
/// Throws std::domain_error when a joint's articulated inertia is not positive.
const VectorXd& aba(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                    const ConstVectorRef& tau);

/// qdd = M^-1 (tau - c - g) by CRBA, RNEA and a Cholesky factorization of M. O(N^3).
/// Throws std::domain_error when M is not positive definite (massless subtrees).
const VectorXd& forward_dynamics(const Model& model, Data& data, const ConstVectorRef& q,
                                 const ConstVectorRef& qd, const ConstVectorRef& tau);

}  // namespace robodyn
