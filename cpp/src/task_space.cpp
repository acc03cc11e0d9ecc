#include "robodyn/task_space.hpp"

#include "base_frame.hpp"
#include "robodyn/checks.hpp"

namespace robodyn {
namespace {

// The tree state of (q, qd), checked.
detail::TreeState tree_state(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                             int frame) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  detail::check_frame(model, frame);
  return detail::to_tree(model, data, q, qd.data(), nullptr);
}

// the velocity of the point p carried by a body with spatial velocity v = [omega; v_o]
Vector3d point_velocity(const Vector6d& v, const Vector3d& p) { return v.tail<3>() + v.head<3>().cross(p); }

}  // namespace

const Vector6d& jdot_qd(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                        int frame) {
  const detail::TreeState s = tree_state(model, data, q, qd, frame);
  data.Jdot_qd.setZero();
  const int b = model.frames[frame].body;
  if (b < 0) return data.Jdot_qd;  // a frame on the base does not move
  detail::velocity_pass(model, data, s);
  // classical acceleration of the frame origin: a_o + alpha x p + omega x pdot
  const Vector3d p = frame_placement(model, data, frame).p;
  const Vector3d omega = data.v[b].head<3>(), alpha = data.a[b].head<3>();
  data.Jdot_qd.head<3>() = data.a[b].tail<3>() + alpha.cross(p) + omega.cross(point_velocity(data.v[b], p));
  data.Jdot_qd.tail<3>() = alpha;
  return data.Jdot_qd;
}

const Vector6d& jdot_qd(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd) {
  return jdot_qd(model, data, q, qd, model.end_effector);
}

const Matrix6Xd& jacobian_derivative(const Model& model, Data& data, const ConstVectorRef& q,
                                     const ConstVectorRef& qd, int frame) {
  const detail::TreeState s = tree_state(model, data, q, qd, frame);
  Matrix6Xd& Jdot = model.has_coordinate_map() ? data.Jdot_tree : data.Jdot;
  Jdot.setZero();
  const int b = model.frames[frame].body;
  if (b >= 0) {
    detail::velocity_pass(model, data, s);
    const Vector3d p = frame_placement(model, data, frame).p, pdot = point_velocity(data.v[b], p);
    // each joint on the path to the base: d/dt of its column [S_lin + S_ang x p; S_ang]
    for (int j = b; j >= 0; j = model.parent[j]) {
      const Vector6d &S = data.s0[j], &Sdot = data.sdot0[j];
      Jdot.col(j).head<3>() = Sdot.tail<3>() + Sdot.head<3>().cross(p) + S.head<3>().cross(pdot);
      Jdot.col(j).tail<3>() = Sdot.head<3>();
    }
  }
  if (model.has_coordinate_map()) data.Jdot.noalias() = data.Jdot_tree * model.T;  // Jdot = Jdot_tree T
  return data.Jdot;
}

const Matrix6Xd& jacobian_derivative(const Model& model, Data& data, const ConstVectorRef& q,
                                     const ConstVectorRef& qd) {
  return jacobian_derivative(model, data, q, qd, model.end_effector);
}

}  // namespace robodyn
