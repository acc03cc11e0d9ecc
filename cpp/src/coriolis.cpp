#include "robodyn/coriolis.hpp"

#include "base_frame.hpp"

namespace robodyn {
namespace {

// the 6x6 matrix of v x (RBDA eq. 2.31)
Matrix6d motion_cross(const Vector6d& v) {
  Matrix6d X = Matrix6d::Zero();
  X.topLeftCorner<3, 3>() = X.bottomRightCorner<3, 3>() = skew(v.head<3>());
  X.bottomLeftCorner<3, 3>() = skew(v.tail<3>());
  return X;
}

// the 6x6 matrix of m -> m x* h (skew-symmetric)
Matrix6d force_cross_bar(const Vector6d& h) {
  Matrix6d X = Matrix6d::Zero();
  X.topLeftCorner<3, 3>() = -skew(h.head<3>());
  X.topRightCorner<3, 3>() = X.bottomLeftCorner<3, 3>() = -skew(h.tail<3>());
  return X;
}

// B(v, I) = 1/2 ((v x*) I - I (v x) + (I v) xbar*): B + B^T = dI/dt, B v = v x* I v
Matrix6d body_coriolis(const Vector6d& v, const Matrix6d& I) {
  const Matrix6d vx = motion_cross(v);
  return 0.5 * (-vx.transpose() * I - I * vx + force_cross_bar(I * v));
}

// B(v, I) qd_r without forming B
Vector6d body_coriolis_times(const Vector6d& v, const Inertia& I, const Vector6d& v_r) {
  return 0.5 * (cross_force(v, I * v_r) - I * cross_motion(v, v_r) + cross_force(v_r, I * v));
}

// the tree's S(q, qd) into S (tree_dof x tree_dof)
void tree_coriolis_matrix(const Model& model, Data& data, const detail::TreeState& s, MatrixXd& S) {
  const int n = model.nbodies();
  // forward pass in base coordinates: S_i, v_i, dS_i/dt = v_i x S_i, I_i and B_i
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    detail::base_frame(model, data, i, detail::joint_transform(model, i, s.q[i]));
    const Vector6d& S_i = data.s0[i];
    data.v[i] = (p < 0 ? Vector6d::Zero() : data.v[p]) + S_i * s.qd[i];
    data.sdot0[i] = cross_motion(data.v[i], S_i);
    data.Ic0[i] = model.I[i].transformed_by_transpose(Transform{data.oR[i].transpose(), data.op[i]}).matrix();
    data.Bc0[i] = body_coriolis(data.v[i], data.Ic0[i]);
  }
  // backward pass: subtree sums Ic_k, Bc_k; for j on the path from k to the base
  // S_jk = S_j^T (Ic_k dS_k/dt + Bc_k S_k) and S_kj = S_k^T (Ic_k dS_j/dt + Bc_k S_j)
  S.setZero();  // entries of bodies on different branches stay zero
  for (int k = n - 1; k >= 0; --k) {
    const int p = model.parent[k];
    if (p >= 0) {
      data.Ic0[p] += data.Ic0[k];
      data.Bc0[p] += data.Bc0[k];
    }
    const Vector6d F = data.Ic0[k] * data.sdot0[k] + data.Bc0[k] * data.s0[k];
    const Vector6d IS = data.Ic0[k] * data.s0[k], BS = data.Bc0[k].transpose() * data.s0[k];
    S(k, k) = data.s0[k].dot(F);
    for (int j = p; j >= 0; j = model.parent[j]) {
      S(j, k) = data.s0[j].dot(F);
      S(k, j) = IS.dot(data.sdot0[j]) + BS.dot(data.s0[j]);
    }
  }
}

// the tree's S(q, qd) qd_r into tau (tree_dof): NE with qd_r for qdd in the joint terms
void tree_coriolis_times(const Model& model, Data& data, const detail::TreeState& s, VectorXd& tau) {
  const int n = model.nbodies();
  // forward pass: v_i, v_r,i = J_i qd_r, a_r,i = Jdot_i qd_r, f_i = I_i a_r,i + B_i v_r,i
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    const int k = detail::axis_index(model.joint_type[i]);
    const Transform& X = data.X_up[i] = detail::joint_transform(model, i, s.q[i]);
    Vector6d &v = data.v[i], &v_r = data.v_r[i], &a_r = data.a[i];
    v = p < 0 ? Vector6d::Zero() : X.apply(data.v[p]);
    v_r = p < 0 ? Vector6d::Zero() : X.apply(data.v_r[p]);
    a_r = p < 0 ? Vector6d::Zero() : X.apply(data.a[p]);
    v[k] += s.qd[i];
    Vector6d vJ_r = Vector6d::Zero();
    vJ_r[k] = s.qdd[i];
    a_r += cross_motion(v, vJ_r);
    v_r += vJ_r;
    data.f[i] = model.I[i] * a_r + body_coriolis_times(v, model.I[i], v_r);
  }
  // backward pass: joint torques, forces handed to the parents
  for (int i = n - 1; i >= 0; --i) {
    tau[i] = data.f[i][detail::axis_index(model.joint_type[i])];
    const int p = model.parent[i];
    if (p >= 0) data.f[p] += data.X_up[i].apply_transpose(data.f[i]);
  }
}

}  // namespace

const MatrixXd& coriolis_matrix(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd) {
  detail::check_size(model, q, "q");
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
  detail::check_size(model, q, "q");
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
