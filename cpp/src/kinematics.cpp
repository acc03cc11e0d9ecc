#include "robodyn/kinematics.hpp"

#include "joint.hpp"
#include "robodyn/checks.hpp"

namespace robodyn {

namespace {

// every body's internal frame in the base at the tree's q, from the base outwards
template <typename S>
ROBODYN_KERNEL void place_bodies(const Model& model, DataTpl<S>& data, const S* q) {
  const bool multi_dof = model.has_multi_dof_joints();
  for (int i = 0; i < model.nbodies(); ++i) detail::place_body(model, data, i, q, multi_dof);
}

// the bodies from `body` to the base placed at the tree's q, from the base outwards (the others
// are left as they are)
template <typename S>
ROBODYN_KERNEL void place_path(const Model& model, DataTpl<S>& data, int body, const S* q) {
  const bool multi_dof = model.has_multi_dof_joints();
  if (data.serial) {  // the path is bodies 0..body
    for (int i = 0; i <= body; ++i) detail::place_body(model, data, i, q, multi_dof);
    return;
  }
  int depth = 0;
  for (int j = body; j >= 0; j = model.parent[j]) data.path[depth++] = j;
  while (depth > 0) detail::place_body(model, data, data.path[--depth], q, multi_dof);
}

// the origin of `frame` in the base, its body placed: op + oR (U.p + U.R p_frame), U the body's user frame
template <typename S>
inline Vector3<S> frame_origin(const Model& model, const DataTpl<S>& data, int frame) {
  const Frame& f = model.frames[frame];
  if (f.body < 0) return f.placement.p.template cast<S>();
  const Placement& U = model.user_frame[f.body];
  const Vector3d p_body = U.p + U.R * f.placement.p;
  return data.op[f.body] + data.oR[f.body] * p_body;
}

// the tree's Jacobian (6 x tree_dof, rows [linear; angular]) of the point p fixed to `body`: each
// joint on the path to the base moves it about (or along) its z axis
template <typename S>
inline void point_jacobian(const Model& model, const DataTpl<S>& data, int body, const Vector3<S>& p, Matrix6X<S>& J) {
  J.setZero();
  for (int j = body; j >= 0; j = model.parent[j]) {
    const Vector3<S> z = data.oR[j].col(2);
    auto J_j = J.col(data.idx_v[j]);
    if (model.joint_type[j] == JointType::Revolute) {
      J_j.template head<3>() = z.cross(p - data.op[j]);
      J_j.template tail<3>() = z;
    } else {
      J_j.template head<3>() = z;
    }
  }
}

// J (rows [linear; angular] of the frame origin p's velocity, base axes) turned into `reference`:
// the body point at the base origin moves at v + p x omega (World); the frame's axes R turn both
// halves (Local)
template <typename S>
inline void express_in(Reference reference, const Matrix3<S>& R, const Vector3<S>& p, Matrix6X<S>& J) {
  for (Eigen::Index k = 0; k < J.cols(); ++k) {
    auto J_k = J.col(k);
    const Vector3<S> v = J_k.template head<3>(), w = J_k.template tail<3>();
    if (reference == Reference::World) {
      J_k.template head<3>() = v + p.cross(w);
    } else {
      J_k.template head<3>().noalias() = R.transpose() * v;
      J_k.template tail<3>().noalias() = R.transpose() * w;
    }
  }
}

}  // namespace

void forward_kinematics(const Model& model, Data& data, const ConstVectorRef& q) {
  detail::check_configuration(model, q);
  place_bodies(model, data, detail::to_tree(model, data, q, nullptr, nullptr).q);
}

Placement frame_placement(const Model& model, const Data& data, int frame) {
  detail::check_frame(model, frame);
  const Frame& f = model.frames[frame];
  if (f.body < 0) return f.placement;
  const Placement& U = model.user_frame[f.body];
  const Matrix3d R = data.oR[f.body] * U.R;
  return {R * f.placement.R, data.op[f.body] + data.oR[f.body] * U.p + R * f.placement.p};
}

const Matrix6Xd& jacobian(const Model& model, Data& data, const ConstVectorRef& q, int frame, Reference reference) {
  detail::check_frame(model, frame);
  detail::check_configuration(model, q);
  place_path(model, data, model.frames[frame].body, detail::to_tree(model, data, q, nullptr, nullptr).q);
  Matrix6Xd& J = model.has_coordinate_map() ? data.J_tree : data.J;
  const Vector3d p = frame_origin(model, data, frame);
  point_jacobian(model, data, model.frames[frame].body, p, J);
  if (model.has_coordinate_map()) data.J.noalias() = data.J_tree * model.T;  // J = J_tree T
  if (reference != Reference::LocalWorldAligned)
    express_in(reference, frame_placement(model, data, frame).R, p, data.J);
  return data.J;
}

const Matrix6Xd& jacobian(const Model& model, Data& data, const ConstVectorRef& q) {
  return jacobian(model, data, q, model.end_effector);
}

}  // namespace robodyn
