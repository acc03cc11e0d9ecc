// Forward kinematics and frame Jacobians.
#pragma once

#include <vector>

#include "robodyn/data.hpp"

namespace robodyn {

using ConstVectorRef = Eigen::Ref<const VectorXd>;

/// Where a frame's twist or wrench is taken and in which axes (docs/math.md, "Frame references"):
/// LocalWorldAligned: at the frame's origin, base axes; Local: at the frame's origin, the frame's
/// own axes; World: at the base origin (the body point passing there), base axes.
enum class Reference { LocalWorldAligned, Local, World };

/// A wrench [force; torque] that the environment applies to the body carrying `frame`,
/// in the given reference (the torque about the frame's origin, or the base origin for World).
struct ExternalForce {
  int frame = 0;
  Reference reference = Reference::LocalWorldAligned;
  Vector6d wrench = Vector6d::Zero();
};

/// The external wrenches of one call, built once by the user and updated in place: the dynamics
/// read them and allocate nothing. Wrenches on frames of the fixed base act on no joint.
using ExternalForces = std::vector<ExternalForce>;

/// Body placements for configuration q (N): fills data.X_up, data.oR, data.op. O(N).
void forward_kinematics(const Model& model, Data& data, const ConstVectorRef& q);

/// Placement of frame `frame` in the base, from the last forward_kinematics call.
Placement frame_placement(const Model& model, const Data& data, int frame);

/// 6 x N Jacobian of `frame`, rows [linear; angular]: [v; omega] = J(q) qd, the twist in
/// `reference`: the frame origin's velocity in base axes (LocalWorldAligned), the same in the
/// frame's axes (Local), or the velocity of the body point at the base origin (World). Places
/// the bodies on the frame's path to the base (data.X_up, oR, op; the other bodies' are left as
/// they were). O(depth).
const Matrix6Xd& jacobian(const Model& model, Data& data, const ConstVectorRef& q, int frame,
                          Reference reference = Reference::LocalWorldAligned);

/// The Jacobian of the last body's frame (the end effector of a serial chain).
const Matrix6Xd& jacobian(const Model& model, Data& data, const ConstVectorRef& q);

}  // namespace robodyn
