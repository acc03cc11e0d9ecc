// Composite-rigid-body algorithm (RBDA Table 6.2).
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// The joint-space inertia matrix M(q) + B_m (N x N, both triangles filled): the tree's
/// T^T M_tree T plus the motors' reflected inertia. O(N * depth) without a coordinate map.
const MatrixXd& crba(const Model& model, Data& data, const ConstVectorRef& q);

}  // namespace robodyn
