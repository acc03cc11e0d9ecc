// The Coriolis matrix S(q, qd) of the Christoffel symbols and the derivative of M (docs/math.md §1).
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// S(q, qd) (N x N) with S_kj = sum_i c_kij qd_i, c_kij the Christoffel symbols of M: c = S qd
/// and Mdot - 2 S is skew-symmetric. Whole model in the coordinates q: S = T^T S_tree T (the motors'
/// B_m is constant and adds nothing). Per body, in base coordinates, S = sum_i J_i^T (I_i Jdot_i +
/// B_i J_i) with B_i = 1/2 ((v_i x*) I_i - I_i (v_i x) + (I_i v_i) xbar*), (h xbar*) m = m x* h
/// (Echeandia & Wensing, "Numerical methods to compute the Coriolis matrix and Christoffel symbols
/// for rigid-body systems", ASME J. Comput. Nonlinear Dyn. 16(9), 2021), summed over subtrees as
/// in CRBA. O(N * depth) <= O(N^2).
const MatrixXd& coriolis_matrix(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd);

/// S(q, qd) qd_r (N) by the modified Newton-Euler recursion NE(q, qd, qd_r, 0) without gravity
/// (De Luca & Ferrajoli, ICRA 2009) with the same B_i as coriolis_matrix. O(N).
const VectorXd& coriolis_matrix_times(const Model& model, Data& data, const ConstVectorRef& q,
                                      const ConstVectorRef& qd, const ConstVectorRef& qd_r);

/// dM/dt along qd: Mdot = S + S^T (N x N), from coriolis_matrix. O(N^2).
const MatrixXd& mass_matrix_derivative(const Model& model, Data& data, const ConstVectorRef& q,
                                       const ConstVectorRef& qd);

}  // namespace robodyn
