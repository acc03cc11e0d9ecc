// The workspace of one thread: every buffer any algorithm needs, allocated once.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "robodyn/model.hpp"

namespace robodyn {

template <typename S>
using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using Matrix3X = Eigen::Matrix<S, 3, Eigen::Dynamic>;
template <typename S>
using Matrix6X = Eigen::Matrix<S, 6, Eigen::Dynamic>;
using Matrix3Xd = Matrix3X<double>;
using Matrix6Xd = Matrix6X<double>;

/// A coordinate in forward_dynamics_stiction: moving (dynamic friction), stuck (held at
/// qdd = 0 by the friction it needs), or breaking away from rest in either direction.
enum class Stick : signed char { Moving, Stuck, SlipPositive, SlipNegative };

namespace detail {

/// Body i as CRBA sees it, in a frame of CRBA's own: the internal frame turned about its z axis
/// (the joint axis) by the angle that leaves the placement of its first child one turn about z
/// and one about x. For a revolute joint that is the first child of its parent (or a root placed
/// so), `split` holds and ^i X_parent(i)(q) = (R_z(q + theta)^T R_x(alpha), r), r = X_tree.r,
/// cheaper to apply than a general transform (a modified-DH placement). M does not depend on
/// the body frames. Built from the model by Data(model) (crba_frames, cpp/src/crba_frames.cpp).
struct CrbaFrame {
  Transform X_tree;    // ^i X_parent(i) at q = 0 between the turned frames
  Inertia I;           // the body's spatial inertia in its turned frame
  bool split = false;  // X_tree.E = R_z(theta)^T R_x(alpha) for a revolute joint
  int parent_axis = 2;  // the parent's joint axis index (2: revolute, 5: prismatic), where forces handed to it are read
  double c_theta = 1.0, s_theta = 0.0;  // cos and sin of theta
  double c_alpha = 1.0, s_alpha = 0.0, c_2alpha = 1.0, s_2alpha = 0.0;  // cos and sin of alpha and 2 alpha
  Eigen::Vector2d parent_turn{1.0, 0.0};  // a multi-dof joint's first sub-body: (cos, sin) of its parent's turn
  int motion_axis = 0;  // a multi-dof joint's sub-body: its S = e_k in the joint's last sub-body's frame
};

/// CRBA's frames of every body of `model`.
std::vector<CrbaFrame> crba_frames(const Model& model);

/// A hash of the tree a Data's derived fields depend on (parent, joint types, X_tree, I), which
/// debug builds compare on every use to catch a model edited after its Data was built.
std::uint64_t fingerprint(const Model& model);

/// Whether this build of the library compares fingerprints (debug builds: NDEBUG not defined).
bool checks_model_fingerprint();

/// The joint layer: the entries of the configuration q that place a body (JointConfiguration): 1
/// for a 1-dof joint, 7 for a free-flyer's first sub-body, 4 for a spherical or planar joint's, 0
/// for the sub-bodies after it. Each body has one velocity coordinate. DataTpl holds the offsets
/// idx_q and idx_v.
constexpr int joint_nq(JointConfiguration c) {
  switch (c) {
    case JointConfiguration::Scalar: return 1;
    case JointConfiguration::FreeFlyer: return 7;
    case JointConfiguration::Spherical:
    case JointConfiguration::Planar: return 4;
    case JointConfiguration::Rigid: return 0;
  }
  return 1;
}

}  // namespace detail

/// `Data data(model)` allocates everything; no algorithm allocates afterwards.
/// DataTpl<Scalar> holds values of that scalar type (Data: double): the kernels' workspace.
/// Results live in the fields named after them; algorithms return const references.
/// A Data belongs to the model it was built from, as that model was then: a model edited
/// afterwards needs a new Data (debug builds check it, detail::fingerprint).
///
/// forward_dynamics runs in stages, each writing its fields:
///   1. the joints' sines and cosines at q: sin_q, cos_q (and q_tree behind a coordinate map);
///   2. CRBA from them: X_crba, crba_cos, crba_sin (CRBA's frames at q), Ic, M (and M_tree, MT
///      behind a coordinate map);
///   3. the nonlinear effects by Newton-Euler from the same sines and cosines: X_up (every joint
///      at q), v, a, f, nle (and tau_tree);
///   4. friction, then the factor and solve: tau_f, M_ldl (a tree) or llt, qdd.
template <typename Scalar>
struct DataTpl {
  explicit DataTpl(const Model& model);

  // the model this workspace was built for: CRBA's frames and the model's fingerprint
  std::vector<detail::CrbaFrame> crba_frame;
  std::uint64_t model_fingerprint = 0;
  // the joint layer: body i's first entries in the tree's q (detail::joint_nq of them) and qd (one)
  std::vector<int> idx_q, idx_v;

  // kinematics, per body (internal frames)
  VectorX<Scalar> sin_q, cos_q;        // sin and cos of each joint coordinate of the tree (revolute joints)
  int trig_begin = 0;  // the first entry of sin_q, cos_q computed: those before are multi-dof configurations
  std::vector<TransformTpl<Scalar>> X_up;  // ^i X_parent(i) at the current q
  std::vector<Matrix3<Scalar>> oR;     // internal frame axes in base coordinates
  std::vector<Vector3<Scalar>> op;     // internal frame origin in base coordinates
  std::vector<int> path;               // jacobian: the bodies from a frame's body to the base
  bool serial = true;                  // a serial chain: body i's parent is body i - 1

  // Newton-Euler, per body
  std::vector<Vector6<Scalar>> v, a, f;

  // composite and articulated inertias, per body
  std::vector<InertiaTpl<Scalar>> Ic;
  // crba, per body between the frames of crba_frame: the placement (general bodies) or the
  // cosine and sine of the turn by q_i + theta_i (split ones)
  std::vector<TransformTpl<Scalar>> X_crba;
  VectorX<Scalar> crba_cos, crba_sin;
  std::vector<Matrix6<Scalar>> IA;
  std::vector<Vector6<Scalar>> pA, U, c_bias;
  VectorX<Scalar> D, u;

  // results
  VectorX<Scalar> tau;    // rnea
  VectorX<Scalar> g;      // gravity_torque
  VectorX<Scalar> c;      // coriolis
  VectorX<Scalar> nle;    // nonlinear_effects = c + g
  MatrixX<Scalar> M;      // crba (full symmetric)
  VectorX<Scalar> qdd;    // aba / forward_dynamics
  Matrix6X<Scalar> J;     // jacobian, rows [linear; angular]
  Scalar kinetic = Scalar(0), potential = Scalar(0);

  VectorX<Scalar> tau_f;  // friction_torque / lugre_friction
  VectorX<Scalar> zdot;   // lugre_state_derivative
  VectorX<Scalar> dT_dq;  // kinetic_energy_gradient
  VectorX<Scalar> x_momentum;  // momentum_dynamics: (qd, pd)
  std::vector<Stick> stick;  // forward_dynamics_stiction: per coordinate
  MatrixX<Scalar> M_held;           // M with the stuck coordinates held (their rows and columns: identity)
  VectorX<Scalar> tau_net, f_hold;  // tau - c - g - moving friction; the friction that holds the stuck

  MatrixX<Scalar> M_ldl;            // forward_dynamics on a tree: M = L^T D L, L^T above the diagonal, D on it
  Eigen::LLT<MatrixX<Scalar>> llt;  // Cholesky factor of M in forward_dynamics otherwise

  // coriolis_matrix, mass_matrix_derivative, coriolis_matrix_times, regressor (coriolis.hpp, regressor.hpp)
  std::vector<Vector6<Scalar>> s0, sdot0, v_r;  // per body: S_i and dS_i/dt in base coordinates; J_i qd_r
  std::vector<Matrix6<Scalar>> Ic0, Bc0;        // per body: subtree inertia and Coriolis matrices, base coordinates
  MatrixX<Scalar> S, Mdot, S_tree, ST;          // S(q, qd), Mdot (N x N); the tree's S and S_tree T
  VectorX<Scalar> S_qd_r;                       // S(q, qd) qd_r
  MatrixX<Scalar> Y, Y_tree;                    // the regressor (N and tree_dof rows, 10 nbodies columns)
  MatrixX<Scalar> Y_full;  // the regressor with every friction and motor column (N x 10 nbodies + 3 N + motors)
  MatrixX<Scalar> dY_dq, dY_dqd, dY_dqdd;      // regressor_derivatives: N x (P N) each, sized on first use
  std::vector<InertiaTpl<Scalar>> I_unit;       // per body: zero but for one unit parameter (regressor_derivatives)

  // ---- derivatives.hpp: rnea_derivatives, gravity_jacobian, coriolis_derivatives,
  // forward_dynamics_derivatives, linearize (they also use s0, v, a, f, Ic, Bc0 as scratch) ----
  MatrixX<Scalar> dtau_dq, dtau_dqd;             // N x N
  MatrixX<Scalar> dg_dq;                         // G = dg/dq, N x N
  MatrixX<Scalar> dc_dq, dc_dqd;                 // C1 = dc/dq and dc/dqd, N x N
  MatrixX<Scalar> dqdd_dq, dqdd_dqd, dqdd_dtau;  // N x N
  MatrixX<Scalar> A_lin, B_lin;                  // 2N x 2N and 2N x N
  std::vector<Vector6<Scalar>> dv_dq, da_dq;     // per body, base coordinates: joint i's column of dv/dq, da/dq
  MatrixX<Scalar> dq_tree, dqd_tree, dtree_T;    // the tree's derivatives (tree_dof x tree_dof), and one times T

  // tree coordinates and terms behind a coordinate map (tree_dof), and scratch
  VectorX<Scalar> q_tree, qd_tree, qdd_tree, tau_tree, tmp;
  MatrixX<Scalar> M_tree, MT;  // M_tree T
  Matrix6X<Scalar> J_tree;

  // task space (task_space.hpp): Jdot qd of a frame origin, Jdot (6 x N) and the tree's Jdot (6 x tree_dof);
  // jdot_qd and jacobian_derivative also use v, a, oR, op, s0, sdot0 above
  Vector6<Scalar> Jdot_qd = Vector6<Scalar>::Zero();
  Matrix6X<Scalar> Jdot, Jdot_tree;

  // centre of mass and centroidal momentum (centroidal.hpp), base coordinates, rows [linear; angular];
  // they also use oR, op, s0, sdot0, v, a and Ic (the bodies' inertias in base coordinates)
  Vector3<Scalar> com = Vector3<Scalar>::Zero(), vcom = Vector3<Scalar>::Zero();  // p_G, pdot_G
  Matrix3X<Scalar> Jcom;           // J_G (3 x N)
  Matrix6X<Scalar> Ag, Ag_tree;    // A_G (6 x N) and the tree's (6 x tree_dof)
  Vector6<Scalar> hg = Vector6<Scalar>::Zero(), Agdot_qd = Vector6<Scalar>::Zero();  // h_G = A_G qd, Adot_G qd
};

using Data = DataTpl<double>;

// compiled once, in data.cpp
extern template struct DataTpl<double>;

}  // namespace robodyn
