#include "robodyn/centroidal.hpp"

#include <stdexcept>

#include "algorithms.hpp"
#include "base_frame.hpp"

namespace robodyn {
namespace {

// The robot's mass m, which the centre of mass divides by.
double robot_mass(const Model& model) {
  const double m = model.total_mass();
  if (!(m > 0.0))
    throw std::domain_error("the robot has no mass: its centre of mass and centroidal momentum are undefined");
  return m;
}

// the bodies' spatial inertias in base coordinates into data.Ic (every body placed; a multi-dof
// joint's massless sub-bodies need no transform), and their sum
template <typename S>
ROBODYN_KERNEL InertiaTpl<S> body_inertias(const Model& model, DataTpl<S>& data) {
  const bool multi_dof = model.has_multi_dof_joints();
  InertiaTpl<S> total;
  for (int i = 0; i < model.nbodies(); ++i) {
    if (multi_dof && detail::massless_sub_body(model, i))
      data.Ic[i] = InertiaTpl<S>();
    else
      total += data.Ic[i] = detail::inertia_in_base(model, data, i);
  }
  return total;
}

// a momentum [n; f] about the base origin as [f; n_G] about the point c: n_G = n - c x f
template <typename S>
Vector6<S> about(const Vector3<S>& c, const Vector6<S>& h) {
  const Vector3<S> f = h.template tail<3>();
  Vector6<S> out;
  out << f, h.template head<3>() - c.cross(f);
  return out;
}

// the tree's A_G into A (6 x tree_dof) and p_G into data.com, the joints' sines and cosines taken
// (joint_sin_cos): column j is the composite inertia of the subtree of joint j times S_j, in base
// coordinates, about p_G (docs/math.md §4.8)
template <typename S>
ROBODYN_KERNEL void tree_centroidal_map(const Model& model, DataTpl<S>& data, const S* q, Matrix6X<S>& A) {
  const int n = model.nbodies();
  // forward pass: body frames, S_i and the body inertias in base coordinates
  const bool multi_dof = model.has_multi_dof_joints();
  for (int i = 0; i < n; ++i) {
    TransformTpl<S> X;
    detail::joint_transform_at(model, data, i, q, multi_dof, X);
    detail::base_frame(model, data, i, X);
  }
  const InertiaTpl<S> total = body_inertias(model, data);
  data.com = total.h / total.m;
  // backward pass: each subtree's composite inertia Ic_j is complete when j is reached
  for (int j = n - 1; j >= 0; --j) {
    A.col(data.idx_v[j]) = about(data.com, Vector6<S>(data.Ic[j] * data.s0[j]));
    if (model.parent[j] >= 0) data.Ic[model.parent[j]] += data.Ic[j];
  }
}

// the tree's Adot_G qd into data.Agdot_qd and p_G into data.com: at qdd = 0 the momentum about the
// base origin changes at sum_i I_i a_i + v_i x* I_i v_i, and its moment about p_G at that moment's
// rate less p_G x fdot (pdot_G x f = 0, f = m pdot_G)
template <typename S>
ROBODYN_KERNEL void tree_centroidal_bias(const Model& model, DataTpl<S>& data, const detail::TreeStateTpl<S>& s) {
  detail::velocity_pass(model, data, s);
  const InertiaTpl<S> total = body_inertias(model, data);
  data.com = total.h / total.m;
  Vector6<S> hdot = Vector6<S>::Zero();
  for (int i = 0; i < model.nbodies(); ++i) {
    const InertiaTpl<S>& I = data.Ic[i];
    hdot += I * data.a[i] + cross_force(data.v[i], I * data.v[i]);
  }
  data.Agdot_qd = about(data.com, hdot);
}

}  // namespace

const Vector3d& center_of_mass(const Model& model, Data& data, const ConstVectorRef& q) {
  const double m = robot_mass(model);
  forward_kinematics(model, data, q);
  // m_i p_ci = m_i p_i + R_i h_i
  data.com.setZero();
  for (int i = 0; i < model.nbodies(); ++i) data.com += model.I[i].m * data.op[i] + data.oR[i] * model.I[i].h;
  data.com /= m;
  return data.com;
}

const Vector3d& com_velocity(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd) {
  data.vcom = centroidal_momentum(model, data, q, qd).head<3>() / model.total_mass();
  return data.vcom;
}

const Matrix3Xd& com_jacobian(const Model& model, Data& data, const ConstVectorRef& q) {
  data.Jcom = centroidal_momentum_matrix(model, data, q).topRows<3>() / model.total_mass();
  return data.Jcom;
}

const Matrix6Xd& centroidal_momentum_matrix(const Model& model, Data& data, const ConstVectorRef& q) {
  detail::check_configuration(model, q);
  robot_mass(model);
  detail::joint_sin_cos(model, data, q);
  const double* q_tree = model.has_coordinate_map() ? data.q_tree.data() : q.data();
  if (!model.has_coordinate_map()) {
    tree_centroidal_map(model, data, q_tree, data.Ag);
    return data.Ag;
  }
  tree_centroidal_map(model, data, q_tree, data.Ag_tree);
  data.Ag.noalias() = data.Ag_tree * model.T;  // A_G = A_G,tree T
  return data.Ag;
}

const Vector6d& centroidal_momentum(const Model& model, Data& data, const ConstVectorRef& q,
                                    const ConstVectorRef& qd) {
  detail::check_size(model, qd, "qd");
  data.hg.noalias() = centroidal_momentum_matrix(model, data, q) * qd;
  return data.hg;
}

const Vector6d& centroidal_momentum_bias(const Model& model, Data& data, const ConstVectorRef& q,
                                         const ConstVectorRef& qd) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  robot_mass(model);
  // Adot_G qd = Adot_G,tree qd_tree
  tree_centroidal_bias(model, data, detail::to_tree(model, data, q, qd.data(), nullptr));
  return data.Agdot_qd;
}

}  // namespace robodyn
