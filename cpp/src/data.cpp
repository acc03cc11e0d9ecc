#include "robodyn/data.hpp"

#include "robodyn/regressor.hpp"

namespace robodyn {

template <typename Scalar>
DataTpl<Scalar>::DataTpl(const Model& model) {
  const int n = model.nbodies();
  const int N = model.dof();
  crba_frame = detail::crba_frames(model);
  model_fingerprint = detail::fingerprint(model);
  // the joint layer: each joint's coordinates follow its predecessor's
  idx_q.assign(n, 0);
  idx_v.assign(n, 0);
  for (int i = 1; i < n; ++i) {
    idx_q[i] = idx_q[i - 1] + detail::joint_nq(model.configuration[i - 1]);
    idx_v[i] = i;
  }
  const int nq_tree = n + static_cast<int>(model.multi_dof_first.size());
  sin_q = VectorX<Scalar>::Zero(nq_tree);
  cos_q = VectorX<Scalar>::Ones(nq_tree);
  trig_begin = nq_tree;
  for (int i = n - 1; i >= 0; --i)
    if (model.configuration[i] == JointConfiguration::Scalar) trig_begin = idx_q[i];
  X_up.resize(n);
  oR.assign(n, Matrix3<Scalar>::Identity());
  op.assign(n, Vector3<Scalar>::Zero());
  path.assign(n, 0);
  for (int i = 0; i < n; ++i) serial = serial && model.parent[i] == i - 1;
  v.assign(n, Vector6<Scalar>::Zero());
  a.assign(n, Vector6<Scalar>::Zero());
  f.assign(n, Vector6<Scalar>::Zero());
  Ic.resize(n);
  X_crba.resize(n);
  crba_cos = VectorX<Scalar>::Ones(n);
  crba_sin = VectorX<Scalar>::Zero(n);
  IA.assign(n, Matrix6<Scalar>::Zero());
  pA.assign(n, Vector6<Scalar>::Zero());
  U.assign(n, Vector6<Scalar>::Zero());
  c_bias.assign(n, Vector6<Scalar>::Zero());
  D = VectorX<Scalar>::Zero(n);
  u = VectorX<Scalar>::Zero(n);
  tau = VectorX<Scalar>::Zero(N);
  g = VectorX<Scalar>::Zero(N);
  c = VectorX<Scalar>::Zero(N);
  nle = VectorX<Scalar>::Zero(N);
  M = MatrixX<Scalar>::Zero(N, N);
  qdd = VectorX<Scalar>::Zero(N);
  J = Matrix6X<Scalar>::Zero(6, N);
  tau_f = VectorX<Scalar>::Zero(N);
  zdot = VectorX<Scalar>::Zero(N);
  dT_dq = VectorX<Scalar>::Zero(N);
  x_momentum = VectorX<Scalar>::Zero(2 * N);
  stick.assign(N, Stick::Moving);
  M_held = MatrixX<Scalar>::Zero(N, N);
  tau_net = VectorX<Scalar>::Zero(N);
  f_hold = VectorX<Scalar>::Zero(N);
  M_ldl = MatrixX<Scalar>::Zero(N, N);
  llt.compute(MatrixX<Scalar>::Zero(N, N));  // sized, status set (LLT(N) leaves it unset); stops at the first pivot
  s0.assign(n, Vector6<Scalar>::Zero());
  sdot0.assign(n, Vector6<Scalar>::Zero());
  v_r.assign(n, Vector6<Scalar>::Zero());
  Ic0.assign(n, Matrix6<Scalar>::Zero());
  Bc0.assign(n, Matrix6<Scalar>::Zero());
  S = MatrixX<Scalar>::Zero(N, N);
  Mdot = MatrixX<Scalar>::Zero(N, N);
  S_tree = MatrixX<Scalar>::Zero(n, n);
  ST = MatrixX<Scalar>::Zero(n, N);
  S_qd_r = VectorX<Scalar>::Zero(N);
  Y = MatrixX<Scalar>::Zero(N, 10 * n);
  Y_tree = MatrixX<Scalar>::Zero(n, 10 * n);
  Y_full = MatrixX<Scalar>::Zero(N, 10 * n + 3 * N + motor_count(model));
  I_unit.assign(n, InertiaTpl<Scalar>{});
  // derivatives.hpp
  dtau_dq = MatrixX<Scalar>::Zero(N, N);
  dtau_dqd = MatrixX<Scalar>::Zero(N, N);
  dg_dq = MatrixX<Scalar>::Zero(N, N);
  dc_dq = MatrixX<Scalar>::Zero(N, N);
  dc_dqd = MatrixX<Scalar>::Zero(N, N);
  dqdd_dq = MatrixX<Scalar>::Zero(N, N);
  dqdd_dqd = MatrixX<Scalar>::Zero(N, N);
  dqdd_dtau = MatrixX<Scalar>::Zero(N, N);
  A_lin = MatrixX<Scalar>::Zero(2 * N, 2 * N);
  B_lin = MatrixX<Scalar>::Zero(2 * N, N);
  dv_dq.assign(n, Vector6<Scalar>::Zero());
  da_dq.assign(n, Vector6<Scalar>::Zero());
  dq_tree = MatrixX<Scalar>::Zero(n, n);
  dqd_tree = MatrixX<Scalar>::Zero(n, n);
  dtree_T = MatrixX<Scalar>::Zero(n, N);
  q_tree = VectorX<Scalar>::Zero(nq_tree);
  qd_tree = VectorX<Scalar>::Zero(n);
  qdd_tree = VectorX<Scalar>::Zero(n);
  tau_tree = VectorX<Scalar>::Zero(n);
  tmp = VectorX<Scalar>::Zero(N);
  M_tree = MatrixX<Scalar>::Zero(n, n);
  MT = MatrixX<Scalar>::Zero(n, N);
  J_tree = Matrix6X<Scalar>::Zero(6, n);
  // task space (task_space.hpp)
  Jdot = Matrix6X<Scalar>::Zero(6, N);
  Jdot_tree = Matrix6X<Scalar>::Zero(6, n);
  // centre of mass and centroidal momentum (centroidal.hpp)
  Jcom = Matrix3X<Scalar>::Zero(3, N);
  Ag = Matrix6X<Scalar>::Zero(6, N);
  Ag_tree = Matrix6X<Scalar>::Zero(6, n);
}

template struct DataTpl<double>;

}  // namespace robodyn
