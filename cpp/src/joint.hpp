// Internal helpers shared by the algorithms: the joint transform and motion subspace.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "robodyn/configuration.hpp"
#include "robodyn/data.hpp"
#include "scalar.hpp"
#include "tree_coordinates.hpp"

namespace robodyn::detail {
inline namespace ROBODYN_FLAVOUR {

/// Index of the joint's motion subspace S in a spatial vector: e_z angular (revolute,
/// index 2) or e_z linear (prismatic, index 5).
inline int axis_index(JointType type) { return type == JointType::Revolute ? 2 : 5; }

/// v x (S qd), S = e_k: the velocity-product term of a joint moving at qd about (revolute,
/// k = 2) or along (prismatic, k = 5) its local z axis.
template <typename S>
inline Vector6<S> cross_joint(const Vector6<S>& v, int k, const S& qd) {
  const int j = k == 2 ? 0 : 3;  // revolute: [w x e_z; vo x e_z], prismatic: [0; w x e_z]
  Vector6<S> out = Vector6<S>::Zero();
  out[j] = qd * v[1];
  out[j + 1] = -qd * v[0];
  if (k == 2) {
    out[3] = qd * v[4];
    out[4] = -qd * v[3];
  }
  return out;
}

/// The tree placement T followed by a joint turn (c, s) = (cos q, sin q) about the local z axis.
template <typename S>
inline TransformTpl<S> turned_about_z(const Transform& T, const S& c, const S& s) {
  TransformTpl<S> X;
  X.E.row(0) = c * T.E.row(0) + s * T.E.row(1);
  X.E.row(1) = c * T.E.row(1) - s * T.E.row(0);
  X.E.row(2) = T.E.row(2);
  X.r = T.r;
  return X;
}

/// The tree placement T followed by a joint slide q along the local z axis.
template <typename S>
inline TransformTpl<S> slid_along_z(const Transform& T, const S& q) {
  TransformTpl<S> X;
  X.E = T.E;
  X.r = T.r + q * T.E.row(2).transpose();
  return X;
}

/// ^i X_parent(i) at joint position qi: the tree placement followed by the joint motion
/// about (or along) the local z axis (a 1-dof joint's body).
template <typename S>
inline TransformTpl<S> joint_transform(const Model& model, int i, const S& qi) {
  if (model.joint_type[i] == JointType::Revolute) {
    S s, c;
    sin_cos(qi, s, c);
    return turned_about_z(model.X_tree[i], c, s);
  }
  return slid_along_z(model.X_tree[i], qi);
}

/// The child frame's axes R and origin p in the joint frame from a multi-dof joint's
/// configuration q_j (docs/math.md §1.6): [p; quaternion (x, y, z, w)], a quaternion, or
/// [x, y, cos, sin]; the quaternion and (cos, sin) are used normalized.
template <typename S>
inline void joint_placement(JointConfiguration c, const S* q_j, Matrix3<S>& R, Vector3<S>& p) {
  using std::sqrt;
  if (c == JointConfiguration::Planar) {
    const S n = sqrt(q_j[2] * q_j[2] + q_j[3] * q_j[3]), cos_t = q_j[2] / n, sin_t = q_j[3] / n;
    R << cos_t, -sin_t, S(0), sin_t, cos_t, S(0), S(0), S(0), S(1);
    p << q_j[0], q_j[1], S(0);
    return;
  }
  const S* quat = c == JointConfiguration::FreeFlyer ? q_j + 3 : q_j;
  R = Eigen::Quaternion<S>(quat[3], quat[0], quat[1], quat[2]).normalized().toRotationMatrix();
  if (c == JointConfiguration::FreeFlyer)
    p << q_j[0], q_j[1], q_j[2];
  else
    p.setZero();
}

/// ^c X_parent(first) of the multi-dof joint whose first sub-body is `first`, at its configuration
/// q_j: the joint frame (X_tree), then the child c placed in it. The joint's last sub-body has the
/// child's axes (Model::add_body).
template <typename S>
inline TransformTpl<S> multi_dof_joint_transform(const Model& model, int first, const S* q_j) {
  Matrix3<S> R;
  Vector3<S> p;
  joint_placement(model.configuration[first], q_j, R, p);
  const Transform& J = model.X_tree[first];
  return TransformTpl<S>{R.transpose() * J.E, J.r + J.E.transpose() * p};
}

/// ^i X_parent(i) of a multi-dof joint's first sub-body i at the configuration q_j: the child
/// placed by the joint (multi_dof_joint_transform), then the sub-body's axes, the child's turned
/// (y, z, x)
template <typename S>
inline TransformTpl<S> multi_dof_transform(const Model& model, int i, const S* q_j) {
  const TransformTpl<S> X_c = multi_dof_joint_transform(model, i, q_j);
  TransformTpl<S> X;
  X.E.row(0) = X_c.E.row(1);
  X.E.row(1) = X_c.E.row(2);
  X.E.row(2) = X_c.E.row(0);
  X.r = X_c.r;
  return X;
}

/// ^i X_parent(i) of a multi-dof joint's sub-body i at the tree configuration q: placed by the
/// joint's configuration (its first sub-body), or fixed (the later ones). Out of line: the 1-dof
/// joints' loops stay as small as without multi-dof joints.
template <typename S>
ROBODYN_OUT_OF_LINE void sub_body_transform(const Model& model, const DataTpl<S>& data, int i, const S* q,
                                            TransformTpl<S>& X) {
  if (model.configuration[i] == JointConfiguration::Rigid)
    X = TransformTpl<S>{model.X_tree[i].E.template cast<S>(), model.X_tree[i].r.template cast<S>()};
  else
    X = multi_dof_transform(model, i, q + data.idx_q[i]);
}

/// ^i X_parent(i) at the tree configuration q (all of it): by the body's coordinate, or as a
/// multi-dof joint's sub-body; `multi_dof`: the model has multi-dof joints (model.has_multi_dof_joints(),
/// taken once per call so that the loops of 1-dof models test a register).
template <typename S>
ROBODYN_KERNEL void joint_transform(const Model& model, const DataTpl<S>& data, int i, const S* q, bool multi_dof,
                            TransformTpl<S>& X) {
  if (multi_dof && model.configuration[i] != JointConfiguration::Scalar)
    sub_body_transform(model, data, i, q, X);
  else
    X = joint_transform(model, i, q[data.idx_q[i]]);
}

/// data.X_up[i] = ^i X_parent(i) at the tree configuration q (joint_transform).
template <typename S>
ROBODYN_KERNEL const TransformTpl<S>& place_joint(const Model& model, DataTpl<S>& data, int i, const S* q, bool multi_dof) {
  joint_transform(model, data, i, q, multi_dof, data.X_up[i]);
  return data.X_up[i];
}

/// ^i X_parent(i) at the tree configuration q, a revolute joint's from the sine and cosine that
/// joint_sin_cos left in data.sin_q and data.cos_q.
template <typename S>
ROBODYN_KERNEL void joint_transform_at(const Model& model, const DataTpl<S>& data, int i, const S* q, bool multi_dof,
                               TransformTpl<S>& X) {
  if (multi_dof && model.configuration[i] != JointConfiguration::Scalar) {
    sub_body_transform(model, data, i, q, X);
    return;
  }
  const int iq = data.idx_q[i];
  X = model.joint_type[i] == JointType::Prismatic ? slid_along_z(model.X_tree[i], q[iq])
                                                   : turned_about_z(model.X_tree[i], data.cos_q[iq], data.sin_q[iq]);
}

/// The velocity-product term a multi-dof joint adds at its last body `last` beyond that of its
/// sub-bodies' chain, sum over sub-bodies k < j of (S_j qd_j) x (S_k w_k) in the last body's internal
/// frame (docs/math.md §1.6): with w = qd, each sub-body's S_k qd_k then moves with the whole joint
/// velocity, as one joint's does.
template <typename S>
inline Vector6<S> multi_dof_bias(const Model& model, int last, const S* qd, const S* w) {
  Vector6<S> before = Vector6<S>::Zero(), c = Vector6<S>::Zero();
  for (int k = model.joint_first[last]; k <= last; ++k) {
    const Vector6<S> S_k = model.joint_motion[k].template cast<S>();
    c += cross_motion(Vector6<S>(S_k * qd[k]), before);
    before += S_k * w[k];
  }
  return c;
}

/// A motion in body i's internal frame in base coordinates (body i placed).
template <typename S>
inline Vector6<S> motion_in_base(const DataTpl<S>& data, int i, const Vector6<S>& m) {
  Vector6<S> out;
  out.template head<3>() = data.oR[i] * m.template head<3>();
  out.template tail<3>() = data.oR[i] * m.template tail<3>() + data.op[i].cross(Vector3<S>(out.template head<3>()));
  return out;
}

/// Whether body i is the last sub-body of a multi-dof joint.
inline bool ends_multi_dof(const Model& model, int i) { return model.joint_first[i] != i; }

/// Whether body i is a sub-body of a multi-dof joint before its last, which carries no mass.
inline bool massless_sub_body(const Model& model, int i) {
  return model.configuration[i] != JointConfiguration::Scalar && !ends_multi_dof(model, i);
}

/// The parent of the joint that moves body i: the body before a multi-dof joint's first sub-body.
inline int joint_parent(const Model& model, int i) { return model.parent[model.joint_first[i]]; }

/// Body i's axes oR[i] and origin op[i] in base coordinates from X = ^i X_parent(i), its
/// parent placed before it.
template <typename S>
inline void place_in_base(const Model& model, DataTpl<S>& data, int i, const TransformTpl<S>& X) {
  const int p = model.parent[i];
  if (p < 0) {
    data.oR[i] = X.E.transpose();
    data.op[i] = X.r;
  } else {
    data.oR[i].noalias() = data.oR[p] * X.E.transpose();
    data.op[i].noalias() = data.op[p] + data.oR[p] * X.r;
  }
}

/// Places body i at the tree configuration q (its parent placed before it; multi_dof as in joint_transform): X_up[i] and the body's
/// axes oR[i] and origin op[i] in base coordinates.
template <typename S>
ROBODYN_KERNEL void place_body(const Model& model, DataTpl<S>& data, int i, const S* q, bool multi_dof) {
  place_in_base(model, data, i, place_joint(model, data, i, q, multi_dof));
}

/// Joint i's motion subspace S_i in base coordinates (body i placed): [z; op x z] for a
/// revolute joint about the axis z = oR[i] e_z through op[i], [0; z] for a prismatic one.
template <typename S>
inline Vector6<S> joint_axis_in_base(const Model& model, const DataTpl<S>& data, int i) {
  const Vector3<S> z = data.oR[i].col(2);
  Vector6<S> s;
  if (model.joint_type[i] == JointType::Revolute)
    s << z, data.op[i].cross(z);
  else
    s << Vector3<S>::Zero(), z;
  return s;
}

/// The spatial acceleration of the base that stands for gravity: a_0 = [0; -g].
template <typename S = double>
inline Vector6<S> base_acceleration(const Model& model) {
  Vector6<S> a0;
  a0 << S(0), S(0), S(0), -model.gravity;
  return a0;
}

/// Throws std::invalid_argument when the model has multi-dof joints, which `what` does not handle.
inline void refuse_multi_dof(const Model& model, const char* what) {
  if (model.has_multi_dof_joints())
    throw std::invalid_argument(std::string(what) + " is for models whose joints have one coordinate each; this one has " +
                                "the multi-dof joint '" + model.multi_dof_names[0] + "'");
}

/// The first sub-body of the joint that moves body i (i for a 1-dof joint).
inline int joint_first_body(const Model& model, int i) {
  while (model.configuration[i] == JointConfiguration::Rigid) --i;
  return i;
}

/// Throws std::invalid_argument unless `x` has the model's number of coordinates.
inline void check_size(const Model& model, const Eigen::Ref<const VectorXd>& x, const char* name) {
  if (x.size() != model.dof())
    throw std::invalid_argument(std::string(name) + " has size " + std::to_string(x.size()) + ", expected " +
                                std::to_string(model.dof()));
}

/// Joint positions, velocities and accelerations of the tree (null: zero).
template <typename S>
struct TreeStateTpl {
  const S* q;
  const S* qd;
  const S* qdd;
};
using TreeState = TreeStateTpl<double>;

/// The tree coordinates of (q, qd, qdd): the inputs themselves without a coordinate map,
/// else T q + q0, T qd, T qdd in data's buffers (map_to_tree).
inline TreeState to_tree(const Model& model, Data& data, const Eigen::Ref<const VectorXd>& q, const double* qd,
                         const double* qdd) {
  if (!model.has_coordinate_map()) return {q.data(), qd, qdd};
  map_to_tree(model, data, q, qd, qdd);
  return {data.q_tree.data(), qd ? data.qd_tree.data() : nullptr, qdd ? data.qdd_tree.data() : nullptr};
}

}  // namespace ROBODYN_FLAVOUR
}  // namespace robodyn::detail
