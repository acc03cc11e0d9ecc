// Closed kinematic chains whose loops do not close under a linear coordinate map (docs/design.md
// §3): a kinematic tree (the mechanism with each loop cut open at one joint) plus loop-closure
// constraints phi(q) = 0 between pairs of frames, and the actuated coordinates q_a that are
// the mechanism's independent coordinates. docs/closed_chains.md derives the formulas.
//
//   phi_l = D_l^T (p_a(q) - p_b(q))      loop l: the origins of frames a and b coincide along
//                                        the directions D_l (3 x k_l, orthonormal, base coordinates)
//   K = dphi/dq (m x N),  K qdd = -Kdot qd on the loops
//   M qdd + h(q, qd) = S tau_a + K^T lambda   (S: N x n_a selects the actuated coordinates)
//
// In independent coordinates the passive coordinates q_p follow from q_a by Newton on phi = 0,
// qd = W qd_a with W = dq/dq_a = [I; -K_p^-1 K_a] (rows reordered), and
//   M_closed = W^T M W,   M_closed qdd_a = tau_a - W^T (h + M qdd_b),   qdd_b = W' qd_a.
#pragma once

#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "robodyn/integrators.hpp"

namespace robodyn {

using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// A loop closed by a point contact: the origins of frames `frame_a` and `frame_b` coincide
/// along the columns of `directions` (base coordinates; orthonormalized by ClosedChain). Two
/// in-plane directions close a planar loop with a revolute joint, three a spatial one with a
/// spherical joint. No columns: ClosedChain chooses the directions in which the two origins can
/// move relative to each other (the range of their relative Jacobian over generic configurations;
/// the base axes when as many of them span it, e.g. x and y for a loop in the x-y plane).
struct LoopConstraint {
  int frame_a = 0;
  int frame_b = 0;
  Matrix3Xd directions;
};

struct ClosedChainOptions {
  double alpha = 10.0;        // Baumgarte stabilisation: phi'' + 2 alpha phi' + beta^2 phi = 0 (1/s)
  double beta = 10.0;
  double tolerance = 1e-12;   // Newton stops at |phi|_inf <= tolerance * length_scale()
  int max_iterations = 50;    // Newton iterations before std::domain_error
};

/// A closed chain: the tree `model` (copied), its loops and the actuated coordinates (indices
/// into the model's N coordinates q). Throws ModelError unless the frames exist and differ, the
/// actuated indices are distinct and in range, and the loops leave exactly n_a degrees of
/// freedom (m = N - n_a constraints: the actuated coordinates are independent coordinates).
/// Immutable after construction.
class ClosedChain {
 public:
  ClosedChain(Model model, std::vector<LoopConstraint> loops, std::vector<int> actuated,
              const ClosedChainOptions& options = {});

  const Model& model() const { return model_; }
  const std::vector<LoopConstraint>& loops() const { return loops_; }
  const std::vector<int>& actuated() const { return actuated_; }
  const std::vector<int>& passive() const { return passive_; }  // the other coordinates, increasing
  const ClosedChainOptions& options() const { return options_; }
  int dof() const { return static_cast<int>(actuated_.size()); }  // n_a, the independent coordinates
  int tree_dof() const { return model_.dof(); }                    // N
  int constraints() const { return tree_dof() - dof(); }           // m
  /// The size of the mechanism (sum of joint offsets and frame placements, m): Newton's scale.
  double length_scale() const { return length_scale_; }

 private:
  Model model_;
  std::vector<LoopConstraint> loops_;
  std::vector<int> actuated_, passive_;
  ClosedChainOptions options_;
  double length_scale_ = 1.0;
};

/// The coordinates that move the joints carried by the base (with a coordinate map: those with a
/// non-zero entry in such a joint's row of T), increasing: the motors of a direct-drive closed
/// chain such as the five-bar, the default actuated coordinates.
std::vector<int> base_coordinates(const Model& model);

/// Workspace of the closed-chain functions; allocates everything once.
struct ClosedChainData {
  explicit ClosedChainData(const ClosedChain& chain);

  Data data;           // the tree's workspace
  VectorXd phi;        // loop_residual (m)
  MatrixXd K;          // loop_jacobian (m x N)
  VectorXd Kdot_qd;    // loop_acceleration_bias (m)
  VectorXd q, qd, qdd; // solve_positions; velocities and accelerations in the tree coordinates (N)
  VectorXd x;          // assemble: [q; qd] (2N)
  MatrixXd W;          // velocity_map (N x n_a)
  MatrixXd M_closed;   // closed_chain_mass_matrix (n_a x n_a)
  VectorXd qdd_a, tau_a;  // closed_chain_forward_dynamics, closed_chain_inverse_dynamics (n_a)
  VectorXd lambda;     // closed_chain_dynamics: the loop forces (m)

  // scratch
  std::vector<Vector3d> w, wd, v, a;  // per body, base coordinates: angular velocity, its bias
                                      // derivative, origin velocity, origin bias acceleration
  MatrixXd K_p, K_a, X;               // m x m, m x n_a, m x n_a
  VectorXd dq_p, q_trial;             // m, N
  Eigen::PartialPivLU<MatrixXd> lu;   // of K_p
  MatrixXd M, Y, A, MW;               // N x N, N x m (M^-1 K^T), m x m (K M^-1 K^T), N x n_a (M W)
  VectorXd h, gamma;                  // N, m
  Eigen::LLT<MatrixXd> llt_M, llt_A, llt_closed;
};

/// phi(q) (m): the loop-closure error, D_l^T (p_a - p_b) of each loop in order. Runs
/// forward_kinematics. O(N).
const VectorXd& loop_residual(const ClosedChain& chain, ClosedChainData& data, const ConstVectorRef& q);

/// K(q) = dphi/dq (m x N), so that phi' = K qd. O(N * depth) per loop.
const MatrixXd& loop_jacobian(const ClosedChain& chain, ClosedChainData& data, const ConstVectorRef& q);

/// Kdot qd (m): phi'' = K qdd + Kdot qd, the relative acceleration of the loop points at qdd = 0
/// (the velocity-product terms), by one forward pass in base coordinates. O(N).
const VectorXd& loop_acceleration_bias(const ClosedChain& chain, ClosedChainData& data, const ConstVectorRef& q,
                                       const ConstVectorRef& qd);

/// The configuration q (N) with the actuated coordinates q_act (n_a) that closes every loop:
/// Newton on phi(q) = 0 over the passive coordinates, from q_guess (N; its actuated entries are
/// replaced), with a backtracking line search on |phi|_inf and one more step once within the
/// tolerance (to round-off: the result hardly depends on the guess). The assembly mode (branch) is the one
/// Newton reaches from the guess. Throws std::domain_error at a singular K_p or without
/// convergence within the options' iterations.
const VectorXd& solve_positions(const ClosedChain& chain, ClosedChainData& data, const ConstVectorRef& q_act,
                                const ConstVectorRef& q_guess);

/// W = dq/dq_a (N x n_a) at a closed configuration q: identity rows for the actuated
/// coordinates, -K_p^-1 K_a for the passive ones, so that qd = W qd_a and K W = 0. Throws
/// std::domain_error where K_p is singular (the actuated coordinates do not fix the mechanism).
const MatrixXd& velocity_map(const ClosedChain& chain, ClosedChainData& data, const ConstVectorRef& q);

/// qdd (N) of the constrained tree at any state (q, qd) under actuated torques tau_a (n_a), from
/// the KKT system [[M, K^T], [K, 0]] [qdd; -lambda] = [S tau_a - h; gamma] with the Baumgarte
/// stabilised gamma = -Kdot qd - 2 alpha K qd - beta^2 phi, solved through the Schur complement
/// K M^-1 K^T (two Cholesky factorizations). h = rnea(q, qd, 0): Coriolis, gravity and friction.
/// data.lambda holds the loop forces (M qdd + h = S tau_a + K^T lambda). On a closed state
/// (phi = 0, K qd = 0) the stabilisation vanishes. O(N^3). Throws std::domain_error when M is
/// not positive definite or K is rank deficient.
const VectorXd& closed_chain_dynamics(const ClosedChain& chain, ClosedChainData& data, const ConstVectorRef& q,
                                      const ConstVectorRef& qd, const ConstVectorRef& tau_a);

// ---- independent coordinates: (q_act, qd_act) with the passive coordinates solved from q_guess ----

/// x = [q; qd] (2N): q = solve_positions(q_act, q_guess), qd = W qd_act.
const VectorXd& assemble(const ClosedChain& chain, ClosedChainData& data, const ConstVectorRef& q_act,
                         const ConstVectorRef& qd_act, const ConstVectorRef& q_guess);

/// M_closed = W^T M W (n_a x n_a): the kinetic energy 1/2 qd_a^T M_closed qd_a of the mechanism.
const MatrixXd& closed_chain_mass_matrix(const ClosedChain& chain, ClosedChainData& data,
                                         const ConstVectorRef& q_act, const ConstVectorRef& q_guess);

/// qdd_a (n_a) in the projected form M_closed qdd_a = tau_a - W^T rnea(q, qd, qdd_b), where
/// qdd_b (N, zero on the actuated rows, -K_p^-1 Kdot qd on the passive ones) is the acceleration
/// the loops impose at qdd_a = 0.
const VectorXd& closed_chain_forward_dynamics(const ClosedChain& chain, ClosedChainData& data,
                                              const ConstVectorRef& q_act, const ConstVectorRef& qd_act,
                                              const ConstVectorRef& tau_a, const ConstVectorRef& q_guess);

/// tau_a (n_a) = W^T rnea(q, qd, W qdd_a + qdd_b): the actuator torques of the motion (q_a, qd_a,
/// qdd_a), the passive joints free.
const VectorXd& closed_chain_inverse_dynamics(const ClosedChain& chain, ClosedChainData& data,
                                              const ConstVectorRef& q_act, const ConstVectorRef& qd_act,
                                              const ConstVectorRef& qdd_act, const ConstVectorRef& q_guess);

/// The closed chain for the integrators of integrators.hpp: x = [q, qd] (2N) in the tree
/// coordinates, input tau_a (n_a), xdot = [qd, closed_chain_dynamics(q, qd, tau_a)] (Baumgarte
/// stabilised: the loop-closure error of a closed initial state stays at the integration error).
/// Friction in its static form (LuGre in its steady state). Keeps a reference to `chain`.
class ClosedChainSystem {
 public:
  using Workspace = ClosedChainData;
  ClosedChainSystem(const ClosedChain& chain);  // implicit: ClosedChainRk4 integrator(chain)

  int state_size() const { return 2 * chain_->tree_dof(); }
  int input_size() const { return chain_->dof(); }
  const ClosedChain& chain() const { return *chain_; }
  void derivative(ClosedChainData& data, const ConstVectorRef& x, const ConstVectorRef& tau_a, VectorRef xdot);
  /// Kinetic + potential energy of the tree at x.
  double energy(ClosedChainData& data, const ConstVectorRef& x) const;

 private:
  const ClosedChain* chain_;
};

using ClosedChainRk4 = RungeKutta4<ClosedChainSystem>;
using ClosedChainDopri5 = DormandPrince5<ClosedChainSystem>;

}  // namespace robodyn
