// Composite-rigid-body algorithm (RBDA Table 6.2).
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// The joint-space inertia matrix M(q) (N x N, both triangles filled). O(N * depth).
const MatrixXd& crba(const Model& model, Data& data, const ConstVectorRef& q);

}  // namespace robodyn
