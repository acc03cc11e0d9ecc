// The rigid model in generalized-momentum state form (docs/math.md §1).
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// dT/dq = S(q, qd)^T qd (N), the gradient of the kinetic energy at fixed qd, by one
/// forward and one backward pass: moving q_k turns the subtree of joint k, so
/// dT/dq_k = -H_k . (S_k x v_k) with H_k the subtree's momentum in frame k. O(N).
const VectorXd& kinetic_energy_gradient(const Model& model, Data& data, const ConstVectorRef& q,
                                        const ConstVectorRef& qd);

/// The state derivative for x~ = (q, p), p = (M(q) + B_m) qd (2N):
/// qd = (M + B_m)^-1 p,  pd = tau - tau_f(qd) + S^T(q, qd) qd - g(q). O(N^3) (Cholesky of M).
const VectorXd& momentum_dynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& p,
                                  const ConstVectorRef& tau);

}  // namespace robodyn
