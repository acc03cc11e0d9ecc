#include "robodyn/data.hpp"

namespace robodyn {

Data::Data(const Model& model) {
  const int n = model.nbodies();
  const int N = model.dof();
  crba_frame = detail::crba_frames(model);
  model_fingerprint = detail::fingerprint(model);
  sin_q = VectorXd::Zero(n);
  cos_q = VectorXd::Ones(n);
  X_up.resize(n);
  oR.assign(n, Matrix3d::Identity());
  op.assign(n, Vector3d::Zero());
  v.assign(n, Vector6d::Zero());
  a.assign(n, Vector6d::Zero());
  f.assign(n, Vector6d::Zero());
  Ic.resize(n);
  X_crba.resize(n);
  crba_cos = VectorXd::Ones(n);
  crba_sin = VectorXd::Zero(n);
  IA.assign(n, Matrix6d::Zero());
  pA.assign(n, Vector6d::Zero());
  U.assign(n, Vector6d::Zero());
  c_bias.assign(n, Vector6d::Zero());
  D = VectorXd::Zero(n);
  u = VectorXd::Zero(n);
  tau = VectorXd::Zero(N);
  g = VectorXd::Zero(N);
  c = VectorXd::Zero(N);
  nle = VectorXd::Zero(N);
  M = MatrixXd::Zero(N, N);
  qdd = VectorXd::Zero(N);
  J = Matrix6Xd::Zero(6, N);
  tau_f = VectorXd::Zero(N);
  zdot = VectorXd::Zero(N);
  dT_dq = VectorXd::Zero(N);
  x_momentum = VectorXd::Zero(2 * N);
  stick.assign(N, Stick::Moving);
  M_held = MatrixXd::Zero(N, N);
  tau_net = VectorXd::Zero(N);
  f_hold = VectorXd::Zero(N);
  M_ldl = MatrixXd::Zero(N, N);
  llt.compute(MatrixXd::Zero(N, N));  // sized, status set (LLT(N) leaves it unset); stops at the first pivot
  s0.assign(n, Vector6d::Zero());
  sdot0.assign(n, Vector6d::Zero());
  v_r.assign(n, Vector6d::Zero());
  Ic0.assign(n, Matrix6d::Zero());
  Bc0.assign(n, Matrix6d::Zero());
  S = MatrixXd::Zero(N, N);
  Mdot = MatrixXd::Zero(N, N);
  S_tree = MatrixXd::Zero(n, n);
  ST = MatrixXd::Zero(n, N);
  S_qd_r = VectorXd::Zero(N);
  Y = MatrixXd::Zero(N, 10 * n);
  Y_tree = MatrixXd::Zero(n, 10 * n);
  // derivatives.hpp
  dtau_dq = MatrixXd::Zero(N, N);
  dtau_dqd = MatrixXd::Zero(N, N);
  dg_dq = MatrixXd::Zero(N, N);
  dc_dq = MatrixXd::Zero(N, N);
  dc_dqd = MatrixXd::Zero(N, N);
  dqdd_dq = MatrixXd::Zero(N, N);
  dqdd_dqd = MatrixXd::Zero(N, N);
  dqdd_dtau = MatrixXd::Zero(N, N);
  A_lin = MatrixXd::Zero(2 * N, 2 * N);
  B_lin = MatrixXd::Zero(2 * N, N);
  dv_dq.assign(n, Vector6d::Zero());
  da_dq.assign(n, Vector6d::Zero());
  dq_tree = MatrixXd::Zero(n, n);
  dqd_tree = MatrixXd::Zero(n, n);
  dtree_T = MatrixXd::Zero(n, N);
  q_tree = VectorXd::Zero(n);
  qd_tree = VectorXd::Zero(n);
  qdd_tree = VectorXd::Zero(n);
  tau_tree = VectorXd::Zero(n);
  tmp = VectorXd::Zero(N);
  M_tree = MatrixXd::Zero(n, n);
  MT = MatrixXd::Zero(n, N);
  J_tree = Matrix6Xd::Zero(6, n);
  // task space (task_space.hpp)
  Jdot = Matrix6Xd::Zero(6, N);
  Jdot_tree = Matrix6Xd::Zero(6, n);
}

}  // namespace robodyn
