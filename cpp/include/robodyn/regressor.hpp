// The inverse dynamics linear in the inertial parameters: tau_rigid = Y(q, qd, qdd) pi.
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// Y (N x 10 nbodies) with T^T tau_tree(q, qd, qdd) = Y pi, pi = inertial_parameters(model): the
/// rigid-body inverse dynamics with gravity, in the coordinates q. The motors' B_m qdd and joint
/// friction are not part of it. Columns 10 i .. 10 i + 9 belong to body i. O(N * depth).
const MatrixXd& regressor(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                          const ConstVectorRef& qdd);

/// The 10 standard inertial parameters of every body, body i at 10 i:
/// [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz], in the body frame the user
/// defined (URDF link frame, DH frame, ...), with the rotational inertia I about its origin
/// (not about the centre of mass), merged fixed links included.
VectorXd inertial_parameters(const Model& model);

}  // namespace robodyn
