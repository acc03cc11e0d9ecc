#include "robodyn/coriolis.hpp"

#include "base_frame.hpp"

namespace robodyn {
namespace {

// the 6x6 matrix of v x (RBDA eq. 2.31)
template <typename S>
Matrix6<S> motion_cross(const Vector6<S>& v) {
  Matrix6<S> X = Matrix6<S>::Zero();
  X.template topLeftCorner<3, 3>() = X.template bottomRightCorner<3, 3>() = skew(v.template head<3>());
  X.template bottomLeftCorner<3, 3>() = skew(v.template tail<3>());
  return X;
}

// the 6x6 matrix of m -> m x* h (skew-symmetric)
template <typename S>
Matrix6<S> force_cross_bar(const Vector6<S>& h) {
  Matrix6<S> X = Matrix6<S>::Zero();
  X.template topLeftCorner<3, 3>() = -skew(h.template head<3>());
  X.template topRightCorner<3, 3>() = X.template bottomLeftCorner<3, 3>() = -skew(h.template tail<3>());
  return X;
}

// B(v, I) = 1/2 ((v x*) I - I (v x) + (I v) xbar*): B + B^T = dI/dt, B v = v x* I v
template <typename S>
Matrix6<S> body_coriolis(const Vector6<S>& v, const Matrix6<S>& I) {
  const Matrix6<S> vx = motion_cross(v);
  return 0.5 * (-vx.transpose() * I - I * vx + force_cross_bar(Vector6<S>(I * v)));
}

// B(v, I) qd_r without forming B
template <typename S>
Vector6<S> body_coriolis_times(const Vector6<S>& v, const Inertia& I, const Vector6<S>& v_r) {
  return 0.5 * (cross_force(v, I * v_r) - I * cross_motion(v, v_r) + cross_force(v_r, I * v));
}

// the tree's S(q, qd) into C (tree_dof x tree_dof)
template <typename S>
void tree_coriolis_matrix(const Model& model, DataTpl<S>& data, const detail::TreeStateTpl<S>& s, MatrixX<S>& C) {
  const int n = model.nbodies();
  const bool multi_dof = model.has_multi_dof_joints();
  // forward pass in base coordinates: S_i, v_i, dS_i/dt = v_i x S_i, I_i and B_i
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    TransformTpl<S> X;
    detail::joint_transform(model, data, i, s.q, multi_dof, X);
    detail::base_frame(model, data, i, X);
    const Vector6<S>& S_i = data.s0[i];
    data.v[i] = (p < 0 ? Vector6<S>::Zero() : data.v[p]) + S_i * s.qd[data.idx_v[i]];
    data.sdot0[i] = cross_motion(data.v[i], S_i);
    if (multi_dof && detail::ends_multi_dof(model, i)) detail::multi_dof_axis_rates(model, data, i);
    data.Ic0[i] =
        model.I[i].transformed_by_transpose(TransformTpl<S>{data.oR[i].transpose(), data.op[i]}).matrix();
    data.Bc0[i] = body_coriolis(data.v[i], data.Ic0[i]);
  }
  // backward pass: subtree sums Ic_k, Bc_k; for j on the path from k to the base
  // S_jk = S_j^T (Ic_k dS_k/dt + Bc_k S_k) and S_kj = S_k^T (Ic_k dS_j/dt + Bc_k S_j)
  C.setZero();  // entries of bodies on different branches stay zero
  for (int k = n - 1; k >= 0; --k) {
    const int p = model.parent[k], kv = data.idx_v[k];
    if (p >= 0) {
      data.Ic0[p] += data.Ic0[k];
      data.Bc0[p] += data.Bc0[k];
    }
    const Vector6<S> F = data.Ic0[k] * data.sdot0[k] + data.Bc0[k] * data.s0[k];
    const Vector6<S> IS = data.Ic0[k] * data.s0[k], BS = data.Bc0[k].transpose() * data.s0[k];
    C(kv, kv) = data.s0[k].dot(F);
    for (int j = p; j >= 0; j = model.parent[j]) {
      const int jv = data.idx_v[j];
      C(jv, kv) = data.s0[j].dot(F);
      C(kv, jv) = IS.dot(data.sdot0[j]) + BS.dot(data.s0[j]);
    }
  }
}

// the tree's S(q, qd) qd_r into tau (tree_dof): NE with qd_r for qdd in the joint terms
template <typename S>
void tree_coriolis_times(const Model& model, DataTpl<S>& data, const detail::TreeStateTpl<S>& s, VectorX<S>& tau) {
  const int n = model.nbodies();
  const bool multi_dof = model.has_multi_dof_joints();
  // forward pass: v_i, v_r,i = J_i qd_r, a_r,i = Jdot_i qd_r, f_i = I_i a_r,i + B_i v_r,i
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    const int k = detail::axis_index(model.joint_type[i]), iv = data.idx_v[i];
    const TransformTpl<S>& X = detail::place_joint(model, data, i, s.q, multi_dof);
    Vector6<S> &v = data.v[i], &v_r = data.v_r[i], &a_r = data.a[i];
    v = p < 0 ? Vector6<S>::Zero() : X.apply(data.v[p]);
    v_r = p < 0 ? Vector6<S>::Zero() : X.apply(data.v_r[p]);
    a_r = p < 0 ? Vector6<S>::Zero() : X.apply(data.a[p]);
    v[k] += s.qd[iv];
    Vector6<S> vJ_r = Vector6<S>::Zero();
    vJ_r[k] = s.qdd[iv];
    a_r += cross_motion(v, vJ_r);
    if (multi_dof && detail::ends_multi_dof(model, i)) a_r += detail::multi_dof_bias(model, i, s.qd, s.qdd);
    v_r += vJ_r;
    data.f[i] = model.I[i] * a_r + body_coriolis_times(v, model.I[i], v_r);
  }
  // backward pass: joint torques, forces handed to the parents
  for (int i = n - 1; i >= 0; --i) {
    tau[data.idx_v[i]] = data.f[i][detail::axis_index(model.joint_type[i])];
    const int p = model.parent[i];
    if (p >= 0) data.f[p] += data.X_up[i].apply_transpose(data.f[i]);
  }
}

}  // namespace

const MatrixXd& coriolis_matrix(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  const detail::TreeState s = detail::to_tree(model, data, q, qd.data(), nullptr);
  if (!model.has_coordinate_map()) {
    tree_coriolis_matrix(model, data, s, data.S);
    return data.S;
  }
  // S = T^T S_tree T
  tree_coriolis_matrix(model, data, s, data.S_tree);
  data.ST.noalias() = data.S_tree * model.T;
  data.S.noalias() = model.T.transpose() * data.ST;
  return data.S;
}

const VectorXd& coriolis_matrix_times(const Model& model, Data& data, const ConstVectorRef& q,
                                      const ConstVectorRef& qd, const ConstVectorRef& qd_r) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  detail::check_size(model, qd_r, "qd_r");
  const detail::TreeState s = detail::to_tree(model, data, q, qd.data(), qd_r.data());
  if (!model.has_coordinate_map()) {
    tree_coriolis_times(model, data, s, data.S_qd_r);
    return data.S_qd_r;
  }
  tree_coriolis_times(model, data, s, data.tau_tree);
  data.S_qd_r.noalias() = model.T.transpose() * data.tau_tree;
  return data.S_qd_r;
}

const MatrixXd& mass_matrix_derivative(const Model& model, Data& data, const ConstVectorRef& q,
                                       const ConstVectorRef& qd) {
  const MatrixXd& S = coriolis_matrix(model, data, q, qd);
  data.Mdot = S + S.transpose();
  return data.Mdot;
}

}  // namespace robodyn
