// Internal helpers of the base-coordinate algorithms (coriolis.cpp, regressor.cpp, task_space.cpp,
// centroidal.cpp).
#pragma once

#include "joint.hpp"

namespace robodyn::detail {
inline namespace ROBODYN_FLAVOUR {

/// From X = ^i X_parent(i): body i's internal frame in the base (data.oR[i], data.op[i], from its
/// parent's) and its motion subspace S_i in base coordinates (data.s0[i]).
template <typename S>
inline void base_frame(const Model& model, DataTpl<S>& data, int i, const TransformTpl<S>& X) {
  place_in_base(model, data, i, X);
  data.s0[i] = joint_axis_in_base(model, data, i);
}

/// Body i's spatial inertia in base coordinates, about the base origin (body i placed).
template <typename S>
inline InertiaTpl<S> inertia_in_base(const Model& model, const DataTpl<S>& data, int i) {
  return model.I[i].transformed_by_transpose(TransformTpl<S>{data.oR[i].transpose(), data.op[i]});
}

/// A multi-dof joint's dS_k/dt = v x S_k for each of its sub-bodies k, with v the velocity of its
/// last body `last` (placed, v known): each axis moves with the whole joint (docs/math.md §1.6).
template <typename S>
inline void multi_dof_axis_rates(const Model& model, DataTpl<S>& data, int last) {
  for (int k = model.joint_first[last]; k <= last; ++k) data.sdot0[k] = cross_motion(data.v[last], data.s0[k]);
}

/// A multi-dof joint's last body's acceleration a = a_parent + sum_k dS_k/dt qd_k + S_k qdd_k (qdd
/// null: zero), its axis rates set (multi_dof_axis_rates).
template <typename S>
inline Vector6<S> multi_dof_acceleration(const Model& model, const DataTpl<S>& data, int last, const Vector6<S>& a_p,
                                         const S* qd, const S* qdd) {
  Vector6<S> a = a_p;
  for (int k = model.joint_first[last]; k <= last; ++k) {
    a += data.sdot0[k] * qd[k];
    if (qdd) a += data.s0[k] * qdd[k];
  }
  return a;
}

/// The forward pass in base coordinates at qdd = 0: every body placed, S_i (data.s0), v_i =
/// v_parent + S_i qd_i, dS_i/dt = v_i x S_i (data.sdot0) and a_i = a_parent + dS_i/dt qd_i, the
/// spatial acceleration about the base origin (data.v, data.a).
template <typename S>
inline void velocity_pass(const Model& model, DataTpl<S>& data, const TreeStateTpl<S>& s) {
  const bool multi_dof = model.has_multi_dof_joints();
  for (int i = 0; i < model.nbodies(); ++i) {
    const int p = model.parent[i], iv = data.idx_v[i];
    TransformTpl<S> X;
    joint_transform(model, data, i, s.q, multi_dof, X);
    base_frame(model, data, i, X);
    data.v[i] = (p < 0 ? Vector6<S>::Zero() : data.v[p]) + data.s0[i] * s.qd[iv];
    data.sdot0[i] = cross_motion(data.v[i], data.s0[i]);
    data.a[i] = (p < 0 ? Vector6<S>::Zero() : data.a[p]) + data.sdot0[i] * s.qd[iv];
    if (multi_dof && ends_multi_dof(model, i)) {
      multi_dof_axis_rates(model, data, i);
      const int jp = joint_parent(model, i);
      const Vector6<S> a_jp = jp < 0 ? Vector6<S>::Zero() : data.a[jp];
      data.a[i] = multi_dof_acceleration(model, data, i, a_jp, s.qd, static_cast<const S*>(nullptr));
    }
  }
}

}  // namespace ROBODYN_FLAVOUR
}  // namespace robodyn::detail
