// Forward kinematics and frame Jacobians.
#pragma once

#include "robodyn/data.hpp"

namespace robodyn {

using ConstVectorRef = Eigen::Ref<const VectorXd>;

/// Body placements for configuration q (N): fills data.X_up, data.oR, data.op. O(N).
void forward_kinematics(const Model& model, Data& data, const ConstVectorRef& q);

/// Placement of frame `frame` in the base, from the last forward_kinematics call.
Placement frame_placement(const Model& model, const Data& data, int frame);

/// 6 x N Jacobian of the origin of `frame` in base coordinates, rows [linear; angular]:
/// [v; omega] = J(q) qd. Runs forward_kinematics. O(N * depth).
const Matrix6Xd& jacobian(const Model& model, Data& data, const ConstVectorRef& q, int frame);

/// The Jacobian of the last body's frame (the end effector of a serial chain).
const Matrix6Xd& jacobian(const Model& model, Data& data, const ConstVectorRef& q);

}  // namespace robodyn
