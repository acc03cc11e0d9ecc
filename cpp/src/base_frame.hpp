// Internal helper of the base-coordinate algorithms (coriolis.cpp, regressor.cpp).
#pragma once

#include "joint.hpp"

namespace robodyn::detail {

/// From X = ^i X_parent(i): body i's internal frame in the base (data.oR[i], data.op[i], from its
/// parent's) and its motion subspace S_i in base coordinates (data.s0[i]).
inline void base_frame(const Model& model, Data& data, int i, const Transform& X) {
  const int p = model.parent[i];
  data.oR[i] = p < 0 ? Matrix3d(X.E.transpose()) : Matrix3d(data.oR[p] * X.E.transpose());
  data.op[i] = p < 0 ? X.r : Vector3d(data.op[p] + data.oR[p] * X.r);
  const Vector3d z = data.oR[i].col(2);
  if (model.joint_type[i] == JointType::Revolute)
    data.s0[i] << z, data.op[i].cross(z);
  else
    data.s0[i] << Vector3d::Zero(), z;
}

}  // namespace robodyn::detail
