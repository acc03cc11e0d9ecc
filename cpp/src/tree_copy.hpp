// Internal helpers: rebuilding a model body by body through Model::add_body, so that bodies
// can be inserted into a copy of its tree (rotor bodies, motor bodies).
#pragma once

#include <string>

#include "robodyn/model.hpp"

namespace robodyn::detail {

/// A rotation whose z axis is the unit vector a: x is the coordinate axis least aligned with a,
/// made orthogonal to it (well conditioned for every a). add_body turns a joint frame by it.
inline Matrix3d rotation_z_to(const Vector3d& a) {
  int k;
  a.cwiseAbs().minCoeff(&k);
  const Vector3d x = (Vector3d::Unit(k) - a[k] * a).normalized();
  Matrix3d R;
  R << x, a.cross(x), a;
  return R;
}

/// The frame that carries body i: its parent body, or the base.
inline const std::string& parent_frame(const Model& model, int i) {
  const int p = model.parent[i];
  return p < 0 ? model.frames[0].name : model.body_names[p];
}

/// Joint i's frame at q = 0, which is body i's internal frame (origin on the joint axis, z along
/// it), placed in the user frame of the frame that carries it: add_body's joint placement for
/// the axis e_z.
inline Placement joint_frame(const Model& model, int i) {
  const int p = model.parent[i];
  const Placement& U = p < 0 ? model.frames[0].placement : model.user_frame[p];
  // X_tree = (E, r) places the internal frame in the parent's by R = E^T and origin r
  const Transform& X = model.X_tree[i];
  return {U.R.transpose() * X.E.transpose(), U.R.transpose() * (X.r - U.p)};
}

/// Body i's inertial parameters in its user frame (merged fixed links included).
inline BodyInertia user_inertia(const Model& model, int i) {
  const Inertia& I = model.I[i];
  const Placement& U = model.user_frame[i];
  const Vector3d c = I.m > 0.0 ? Vector3d(I.h / I.m) : Vector3d::Zero();
  const Matrix3d C = skew(c);
  const Matrix3d Ic = I.I + I.m * C * C;  // about the centre of mass: Inertia::from_com inverted
  return {I.m, U.R.transpose() * (c - U.p), U.R.transpose() * Ic * U.R};
}

/// Adds to `out` a copy of body i of `model` (its parent is already in `out`). Returns its index.
inline int copy_body(const Model& model, int i, Model& out) {
  return out.add_body(model.body_names[i], parent_frame(model, i), model.joint_names[i], model.joint_type[i],
                      Vector3d::UnitZ(), joint_frame(model, i), user_inertia(model, i), model.limits[i],
                      model.user_frame[i], InertiaCheck::Finite);  // as the model holds it
}

/// A copy of the tree and frames of `model` (name and gravity too), rebuilt in the order of
/// creation of its frames; before_body(out, i) runs just before body i is added. The end
/// effector, motors, friction and coordinate map are left to the caller.
template <typename BeforeBody>
Model copy_tree(const Model& model, BeforeBody&& before_body) {
  Model out(model.frames[0].name);
  out.name = model.name;
  out.set_gravity(model.gravity);
  for (std::size_t k = 1; k < model.frames.size(); ++k) {
    const Frame& f = model.frames[k];
    if (f.body >= 0 && f.name == model.body_names[f.body]) {
      before_body(out, f.body);
      copy_body(model, f.body, out);
    } else {
      out.add_frame(f.name, f.body < 0 ? model.frames[0].name : model.body_names[f.body], f.placement);
    }
  }
  return out;
}

/// The tree body that coordinate j of `model` drives: body j without a coordinate map, else the
/// first body whose joint moves with q_j (a mimic map's master).
inline int driven_body(const Model& model, int j) {
  if (!model.has_coordinate_map()) return j;
  int k = 0;
  while (model.T(k, j) == 0.0) ++k;  // T has full column rank: column j is not zero
  return k;
}

/// q_tree = T q + q0 of `model`: its coordinate map, the identity without one.
inline MatrixXd map_matrix(const Model& model) {
  return model.has_coordinate_map() ? model.T : MatrixXd::Identity(model.tree_dof(), model.dof());
}
inline VectorXd map_offset(const Model& model) {
  return model.has_coordinate_map() ? model.q0 : VectorXd::Zero(model.tree_dof());
}

/// Gives `out` the end effector of `model` (by name) and its friction on the first coordinates.
inline void copy_end_effector_and_friction(const Model& model, Model& out) {
  out.end_effector = out.frame_id(model.frames[model.end_effector].name);
  for (std::size_t i = 0; i < model.friction.size(); ++i) out.set_friction(static_cast<int>(i), model.friction[i]);
}

}  // namespace robodyn::detail
