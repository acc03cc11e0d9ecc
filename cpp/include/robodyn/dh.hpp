// Models from Denavit-Hartenberg tables.
#pragma once

#include <vector>

#include "robodyn/model.hpp"

namespace robodyn::dh {

enum class Convention { Standard, Modified };

/// One row: the four DH parameters (the joint variable adds to theta for a revolute
/// joint, to d for a prismatic one), the joint type and offset, the link's inertial
/// parameters in its DH frame, and the joint limits.
struct Row {
  double a = 0.0, alpha = 0.0, d = 0.0, theta = 0.0;
  JointType type = JointType::Revolute;
  BodyInertia inertia;
  JointLimits limits;
};

/// Builds a serial chain. Standard DH (Denavit-Hartenberg, Spong): link i's frame sits
/// at the far end of link i, A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha). Modified DH (Craig):
/// frame i sits on joint i, A_i = Rx(alpha) Tx(a) Rz(theta) Tz(d). Bodies are named
/// link1..linkN, joints joint1..jointN.
Model build(const std::vector<Row>& rows, Convention convention = Convention::Standard,
            const Vector3d& gravity = Vector3d(0.0, 0.0, -9.81));

}  // namespace robodyn::dh
