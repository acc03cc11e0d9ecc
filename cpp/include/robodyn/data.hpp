// The workspace of one thread: every buffer any algorithm needs, allocated once.
#pragma once

#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "robodyn/model.hpp"

namespace robodyn {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// A coordinate in forward_dynamics_stiction: moving (dynamic friction), stuck (held at
/// qdd = 0 by the friction it needs), or breaking away from rest in either direction.
enum class Stick : signed char { Moving, Stuck, SlipPositive, SlipNegative };

/// `Data data(model)` allocates everything; no algorithm allocates afterwards.
/// Results live in the fields named after them; algorithms return const references.
struct Data {
  explicit Data(const Model& model);

  // kinematics, per body (internal frames)
  std::vector<Transform> X_up;  // ^i X_parent(i) at the current q
  std::vector<Matrix3d> oR;     // internal frame axes in base coordinates
  std::vector<Vector3d> op;     // internal frame origin in base coordinates

  // Newton-Euler, per body
  std::vector<Vector6d> v, a, f;

  // composite and articulated inertias, per body
  std::vector<Inertia> Ic;
  // crba, per body between the turned frames of Model::crba_body: the placement (general bodies)
  // or the cosine and sine of the turn by q_i + theta_i (split ones)
  std::vector<Transform> X_crba;
  VectorXd crba_cos, crba_sin;
  std::vector<Matrix6d> IA;
  std::vector<Vector6d> pA, U, c_bias;
  VectorXd D, u;

  // results
  VectorXd tau;    // rnea
  VectorXd g;      // gravity_torque
  VectorXd c;      // coriolis
  VectorXd nle;    // nonlinear_effects = c + g
  MatrixXd M;      // crba (full symmetric)
  VectorXd qdd;    // aba / forward_dynamics
  Matrix6Xd J;     // jacobian, rows [linear; angular]
  double kinetic = 0.0, potential = 0.0;

  VectorXd tau_f;  // friction_torque / lugre_friction
  VectorXd zdot;   // lugre_state_derivative
  VectorXd dT_dq;  // kinetic_energy_gradient
  VectorXd x_momentum;  // momentum_dynamics: (qd, pd)
  std::vector<Stick> stick;  // forward_dynamics_stiction: per coordinate
  MatrixXd M_held;           // M with the stuck coordinates held (their rows and columns: identity)
  VectorXd tau_net, f_hold;  // tau - c - g - moving friction; the friction that holds the stuck

  MatrixXd M_ldl;            // forward_dynamics on a tree: M = L^T D L, L^T above the diagonal, D on it
  Eigen::LLT<MatrixXd> llt;  // Cholesky factor of M in forward_dynamics otherwise

  // coriolis_matrix, mass_matrix_derivative, coriolis_matrix_times, regressor (coriolis.hpp, regressor.hpp)
  std::vector<Vector6d> s0, sdot0, v_r;  // per body: S_i and dS_i/dt in base coordinates; J_i qd_r
  std::vector<Matrix6d> Ic0, Bc0;        // per body: subtree inertia and Coriolis matrices, base coordinates
  MatrixXd S, Mdot, S_tree, ST;          // S(q, qd), Mdot (N x N); the tree's S and S_tree T
  VectorXd S_qd_r;                       // S(q, qd) qd_r
  MatrixXd Y, Y_tree;                    // the regressor (N and tree_dof rows, 10 nbodies columns)

  // ---- derivatives.hpp: rnea_derivatives, gravity_jacobian, coriolis_derivatives,
  // forward_dynamics_derivatives, linearize (they also use s0, v, a, f, Ic, Bc0 as scratch) ----
  MatrixXd dtau_dq, dtau_dqd;             // N x N
  MatrixXd dg_dq;                         // G = dg/dq, N x N
  MatrixXd dc_dq, dc_dqd;                 // C1 = dc/dq and dc/dqd, N x N
  MatrixXd dqdd_dq, dqdd_dqd, dqdd_dtau;  // N x N
  MatrixXd A_lin, B_lin;                  // 2N x 2N and 2N x N
  std::vector<Vector6d> dv_dq, da_dq;     // per body, base coordinates: joint i's column of dv/dq, da/dq
  MatrixXd dq_tree, dqd_tree, dtree_T;    // the tree's derivatives (tree_dof x tree_dof), and one times T

  // tree coordinates and terms behind a coordinate map (tree_dof), and scratch
  VectorXd q_tree, qd_tree, qdd_tree, tau_tree, tmp;
  MatrixXd M_tree, MT;  // M_tree T
  Matrix6Xd J_tree;

  // task space (task_space.hpp): Jdot qd of a frame origin, Jdot (6 x N) and the tree's Jdot (6 x tree_dof);
  // jdot_qd and jacobian_derivative also use v, a, oR, op, s0, sdot0 above
  Vector6d Jdot_qd = Vector6d::Zero();
  Matrix6Xd Jdot, Jdot_tree;
};

}  // namespace robodyn
