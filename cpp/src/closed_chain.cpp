#include "robodyn/closed_chain.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "format.hpp"
#include "joint.hpp"
#include "robodyn/crba.hpp"
#include "robodyn/energy.hpp"
#include "robodyn/rnea.hpp"

namespace robodyn {
namespace {

using detail::fmt;

std::string frame_label(const Model& model, int frame) {
  return "'" + model.frames[frame].name + "'";
}

// The directions in which the origins of the loop's frames move relative to each other: the
// range of their relative Jacobian stacked over seeded generic configurations (orthonormal).
Matrix3Xd free_directions(const Model& model, const LoopConstraint& loop) {
  constexpr int samples = 8;
  const int N = model.dof();
  Data data(model);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  MatrixXd H(3, samples * N);
  VectorXd q(N);
  for (int s = 0; s < samples; ++s) {
    for (int i = 0; i < N; ++i) q[i] = angle(rng);
    H.middleCols(s * N, N) = jacobian(model, data, q, loop.frame_a).topRows<3>();
    H.middleCols(s * N, N) -= jacobian(model, data, q, loop.frame_b).topRows<3>();
  }
  const Eigen::JacobiSVD<MatrixXd> svd(H, Eigen::ComputeThinU);
  const VectorXd& sigma = svd.singularValues();
  if (sigma[0] == 0.0)
    throw ModelError("loop " + frame_label(model, loop.frame_a) + " - " + frame_label(model, loop.frame_b) +
                     ": the two frames never move relative to each other");
  const int k = static_cast<int>((sigma.array() > 1e-9 * sigma[0]).count());
  const MatrixXd U = svd.matrixU().leftCols(k);
  // the base axes when k of them span the range (a planar loop in the x-y plane gets x and y)
  Matrix3Xd axes(3, 0);
  for (int i = 0; i < 3; ++i)
    if ((U.transpose() * Vector3d::Unit(i)).norm() > 1.0 - 1e-12) {
      axes.conservativeResize(3, axes.cols() + 1);
      axes.col(axes.cols() - 1) = Vector3d::Unit(i);
    }
  return axes.cols() == k ? axes : Matrix3Xd(U);
}

// The given directions made orthonormal in order (Gram-Schmidt by a QR factorization, signs
// kept); ModelError when they are dependent
Matrix3Xd orthonormal(const Model& model, const LoopConstraint& loop) {
  const Matrix3Xd& D = loop.directions;
  const std::string where = "loop " + frame_label(model, loop.frame_a) + " - " + frame_label(model, loop.frame_b);
  if (D.cols() > 3 || !D.allFinite()) throw ModelError(where + ": give at most 3 finite directions");
  const Eigen::HouseholderQR<MatrixXd> qr(D);
  const MatrixXd& R = qr.matrixQR();
  Matrix3Xd Q = MatrixXd(qr.householderQ()).leftCols(D.cols());
  for (int j = 0; j < D.cols(); ++j) {
    if (!(std::abs(R(j, j)) > 1e-9 * D.cwiseAbs().maxCoeff()))
      throw ModelError(where + ": the constrained directions are linearly dependent (or zero)");
    if (R(j, j) < 0.0) Q.col(j) = -Q.col(j);
  }
  return Q;
}

// The size of the mechanism: joint offsets, user frames and frame placements
double length_scale(const Model& model) {
  double L = 0.0;
  for (int i = 0; i < model.nbodies(); ++i) L += model.X_tree[i].r.norm() + model.user_frame[i].p.norm();
  for (const Frame& f : model.frames) L += f.placement.p.norm();
  return L > 0.0 ? L : 1.0;
}

// K_p and K_a: the passive and actuated columns of K
void split_columns(const ClosedChain& chain, ClosedChainData& d) {
  for (int j = 0; j < static_cast<int>(chain.passive().size()); ++j) d.K_p.col(j) = d.K.col(chain.passive()[j]);
  for (int j = 0; j < chain.dof(); ++j) d.K_a.col(j) = d.K.col(chain.actuated()[j]);
}

// Factorizes K_p at q (loop_jacobian first); false where it is singular
bool factor_passive(const ClosedChain& chain, ClosedChainData& d, const ConstVectorRef& q) {
  loop_jacobian(chain, d, q);
  split_columns(chain, d);
  d.lu.compute(d.K_p);
  const double pivot = d.lu.matrixLU().diagonal().cwiseAbs().minCoeff();
  return pivot > 1e-12 * std::max(1.0, d.K_p.cwiseAbs().maxCoeff());
}

// qdd_b into d.qdd at the state (d.q, d.qd), K_p factored there: zero on the actuated rows,
// -K_p^-1 Kdot qd on the passive ones (the acceleration the loops impose at qdd_a = 0)
void constraint_acceleration(const ClosedChain& chain, ClosedChainData& d) {
  d.dq_p = d.lu.solve(loop_acceleration_bias(chain, d, d.q, d.qd));
  d.qdd.setZero();
  for (int j = 0; j < static_cast<int>(chain.passive().size()); ++j) d.qdd[chain.passive()[j]] = -d.dq_p[j];
}

// M_closed = W^T M W at d.q, W computed there
void projected_inertia(const ClosedChain& chain, ClosedChainData& d) {
  d.MW.noalias() = crba(chain.model(), d.data, d.q) * d.W;
  d.M_closed.noalias() = d.W.transpose() * d.MW;
}

}  // namespace

ClosedChain::ClosedChain(Model model, std::vector<LoopConstraint> loops, std::vector<int> actuated,
                         const ClosedChainOptions& options)
    : model_(std::move(model)), loops_(std::move(loops)), actuated_(std::move(actuated)), options_(options) {
  const int N = model_.dof(), nframes = static_cast<int>(model_.frames.size());
  std::vector<bool> is_actuated(N, false);
  for (int i : actuated_) {
    if (i < 0 || i >= N) throw ModelError("actuated coordinate " + std::to_string(i) + " out of range [0, " +
                                          std::to_string(N) + ")");
    if (is_actuated[i]) throw ModelError("actuated coordinate '" + model_.coordinate_names[i] + "' given twice");
    is_actuated[i] = true;
  }
  for (int i = 0; i < N; ++i)
    if (!is_actuated[i]) passive_.push_back(i);
  if (loops_.empty()) throw ModelError("a closed chain needs at least one loop");
  int m = 0;
  for (LoopConstraint& loop : loops_) {
    for (int f : {loop.frame_a, loop.frame_b})
      if (f < 0 || f >= nframes) throw ModelError("loop frame index " + std::to_string(f) + " out of range");
    if (loop.frame_a == loop.frame_b) throw ModelError("loop between frame " + frame_label(model_, loop.frame_a) +
                                                       " and itself");
    loop.directions = loop.directions.cols() == 0 ? free_directions(model_, loop) : orthonormal(model_, loop);
    m += static_cast<int>(loop.directions.cols());
  }
  if (m != N - dof())
    throw ModelError("the loops constrain " + std::to_string(m) + " directions, which leaves " +
                     std::to_string(N - m) + " degrees of freedom of the " + std::to_string(N) +
                     " coordinates, but " + std::to_string(dof()) + " are actuated: the actuated coordinates must "
                     "be independent coordinates of the mechanism");
  if (!(options.alpha >= 0.0) || !(options.beta >= 0.0) || !(options.tolerance > 0.0) || options.max_iterations < 1)
    throw ModelError("closed-chain options: alpha, beta >= 0, tolerance > 0 and max_iterations >= 1, got alpha " +
                     fmt(options.alpha) + ", beta " + fmt(options.beta) + ", tolerance " + fmt(options.tolerance) +
                     ", max_iterations " + std::to_string(options.max_iterations));
  length_scale_ = robodyn::length_scale(model_);
}

std::vector<int> base_coordinates(const Model& model) {
  std::vector<int> out;
  for (int j = 0; j < model.dof(); ++j)
    for (int i = 0; i < model.nbodies(); ++i)
      if (model.parent[i] < 0 && (model.has_coordinate_map() ? model.T(i, j) != 0.0 : i == j)) {
        out.push_back(j);
        break;
      }
  return out;
}

ClosedChainData::ClosedChainData(const ClosedChain& chain) : data(chain.model()) {
  const int N = chain.tree_dof(), n_a = chain.dof(), m = chain.constraints(), n = chain.model().nbodies();
  phi = VectorXd::Zero(m);
  K = MatrixXd::Zero(m, N);
  Kdot_qd = VectorXd::Zero(m);
  q = qd = qdd = VectorXd::Zero(N);
  x = VectorXd::Zero(2 * N);
  W = MatrixXd::Zero(N, n_a);
  M_closed = MatrixXd::Zero(n_a, n_a);
  qdd_a = tau_a = VectorXd::Zero(n_a);
  lambda = VectorXd::Zero(m);
  w = wd = v = a = std::vector<Vector3d>(n, Vector3d::Zero());
  K_p = MatrixXd::Zero(m, m);
  K_a = X = MatrixXd::Zero(m, n_a);
  dq_p = VectorXd::Zero(m);
  q_trial = VectorXd::Zero(N);
  lu = Eigen::PartialPivLU<MatrixXd>(m);
  M = MatrixXd::Zero(N, N);
  Y = MatrixXd::Zero(N, m);
  MW = MatrixXd::Zero(N, n_a);
  A = MatrixXd::Zero(m, m);
  h = VectorXd::Zero(N);
  gamma = VectorXd::Zero(m);
  // sized, status set (LLT(n) leaves it unset, and moving it reads that); zeros stop at the first pivot
  llt_M.compute(MatrixXd::Zero(N, N));
  llt_A.compute(MatrixXd::Zero(m, m));
  llt_closed.compute(MatrixXd::Zero(n_a, n_a));
}

const VectorXd& loop_residual(const ClosedChain& chain, ClosedChainData& d, const ConstVectorRef& q) {
  const Model& model = chain.model();
  forward_kinematics(model, d.data, q);
  int row = 0;
  for (const LoopConstraint& loop : chain.loops()) {
    const int k = static_cast<int>(loop.directions.cols());
    const Vector3d e = frame_placement(model, d.data, loop.frame_a).p - frame_placement(model, d.data, loop.frame_b).p;
    d.phi.segment(row, k).noalias() = loop.directions.transpose() * e;
    row += k;
  }
  return d.phi;
}

const MatrixXd& loop_jacobian(const ClosedChain& chain, ClosedChainData& d, const ConstVectorRef& q) {
  const Model& model = chain.model();
  detail::check_configuration(model, q);
  int row = 0;
  for (const LoopConstraint& loop : chain.loops()) {
    const int k = static_cast<int>(loop.directions.cols());
    d.K.middleRows(row, k).noalias() = loop.directions.transpose() * jacobian(model, d.data, q, loop.frame_a).topRows<3>();
    d.K.middleRows(row, k).noalias() -= loop.directions.transpose() * jacobian(model, d.data, q, loop.frame_b).topRows<3>();
    row += k;
  }
  return d.K;
}

const VectorXd& loop_acceleration_bias(const ClosedChain& chain, ClosedChainData& d, const ConstVectorRef& q,
                                       const ConstVectorRef& qd) {
  const Model& model = chain.model();
  detail::check_size(model, qd, "qd");
  forward_kinematics(model, d.data, q);
  const double* qd_tree = detail::to_tree(model, d.data, q, qd.data(), nullptr).qd;
  // forward pass in base coordinates: velocities and the accelerations at qdd = 0
  for (int i = 0; i < model.nbodies(); ++i) {
    const int p = model.parent[i];
    const Vector3d z = d.data.oR[i].col(2) * qd_tree[i];
    const Vector3d w_p = p < 0 ? Vector3d::Zero() : d.w[p];
    const Vector3d r = d.data.op[i] - (p < 0 ? Vector3d::Zero() : d.data.op[p]);
    d.w[i] = w_p;
    d.wd[i] = p < 0 ? Vector3d::Zero() : d.wd[p];
    d.v[i] = (p < 0 ? Vector3d::Zero() : d.v[p]) + w_p.cross(r);
    d.a[i] = (p < 0 ? Vector3d::Zero() : d.a[p]) + d.wd[i].cross(r) + w_p.cross(w_p.cross(r));
    if (model.joint_type[i] == JointType::Revolute) {
      d.w[i] += z;
      d.wd[i] += w_p.cross(z);
    } else {
      d.v[i] += z;
      d.a[i] += 2.0 * w_p.cross(z);
    }
  }
  // the acceleration of a frame origin fixed on body b: a_b + wd_b x r + w_b x (w_b x r)
  auto point_bias = [&](int frame) -> Vector3d {
    const int b = model.frames[frame].body;
    if (b < 0) return Vector3d::Zero();
    const Vector3d r = frame_placement(model, d.data, frame).p - d.data.op[b];
    return d.a[b] + d.wd[b].cross(r) + d.w[b].cross(d.w[b].cross(r));
  };
  int row = 0;
  for (const LoopConstraint& loop : chain.loops()) {
    const int k = static_cast<int>(loop.directions.cols());
    d.Kdot_qd.segment(row, k).noalias() = loop.directions.transpose() * (point_bias(loop.frame_a) - point_bias(loop.frame_b));
    row += k;
  }
  return d.Kdot_qd;
}

const VectorXd& solve_positions(const ClosedChain& chain, ClosedChainData& d, const ConstVectorRef& q_act,
                                const ConstVectorRef& q_guess) {
  detail::check_size("q_act", q_act.size(), chain.dof());
  detail::check_size(chain.model(), q_guess, "q_guess");
  const double tol = chain.options().tolerance * chain.length_scale();
  const std::vector<int>& passive = chain.passive();
  d.q = q_guess;
  for (int j = 0; j < chain.dof(); ++j) d.q[chain.actuated()[j]] = q_act[j];
  double e = loop_residual(chain, d, d.q).lpNorm<Eigen::Infinity>();
  // Newton steps on the passive coordinates, each halved until |phi| decreases, and one more
  // once within the tolerance (quadratic convergence takes it to round-off)
  for (int it = 0; it < chain.options().max_iterations && e > 0.0; ++it) {
    const bool converged = e <= tol;
    if (!factor_passive(chain, d, d.q)) {
      if (converged) break;
      throw std::domain_error("closed chain: the loops do not close from this guess: Newton met a singular "
                              "configuration (K_p singular) at |phi| = " + fmt(e) + "; q_act may be out of reach");
    }
    d.dq_p = d.lu.solve(d.phi);  // phi at d.q: the last residual evaluated
    double step = 1.0, e_trial = e;
    for (int halvings = 0; halvings < (converged ? 1 : 30); ++halvings, step *= 0.5) {
      d.q_trial = d.q;
      for (int j = 0; j < static_cast<int>(passive.size()); ++j) d.q_trial[passive[j]] -= step * d.dq_p[j];
      e_trial = loop_residual(chain, d, d.q_trial).lpNorm<Eigen::Infinity>();
      if (e_trial < e) break;
    }
    if (!(e_trial < e)) break;
    d.q = d.q_trial;
    e = e_trial;
    if (converged) break;
  }
  if (!(e <= tol))
    throw std::domain_error("closed chain: the loops do not close from this guess (|phi| = " + fmt(e) +
                            " after Newton; tolerance " + fmt(tol) + "): another q_guess, or q_act out of reach");
  return d.q;
}

const MatrixXd& velocity_map(const ClosedChain& chain, ClosedChainData& d, const ConstVectorRef& q) {
  if (!factor_passive(chain, d, q))
    throw std::domain_error("closed chain: the actuated coordinates do not fix the mechanism here (K_p is "
                            "singular): a singular configuration");
  d.X = d.lu.solve(d.K_a);
  d.W.setZero();
  for (int j = 0; j < chain.dof(); ++j) d.W(chain.actuated()[j], j) = 1.0;
  for (int j = 0; j < static_cast<int>(chain.passive().size()); ++j) d.W.row(chain.passive()[j]) = -d.X.row(j);
  return d.W;
}

const VectorXd& closed_chain_dynamics(const ClosedChain& chain, ClosedChainData& d, const ConstVectorRef& q,
                                      const ConstVectorRef& qd, const ConstVectorRef& tau_a) {
  const Model& model = chain.model();
  detail::check_size("tau_a", tau_a.size(), chain.dof());
  const ClosedChainOptions& o = chain.options();
  d.M = crba(model, d.data, q);
  d.qdd.setZero();
  d.h = rnea(model, d.data, q, qd, d.qdd);
  // gamma = -Kdot qd - 2 alpha K qd - beta^2 phi
  d.gamma = -loop_acceleration_bias(chain, d, q, qd);
  d.gamma.noalias() -= 2.0 * o.alpha * loop_jacobian(chain, d, q) * qd;
  d.gamma -= o.beta * o.beta * loop_residual(chain, d, q);
  d.llt_M.compute(d.M);
  if (d.llt_M.info() != Eigen::Success)
    throw std::domain_error("closed chain: the tree's inertia matrix is not positive definite (a massless subtree?)");
  // free acceleration M^-1 (S tau_a - h), then the Schur complement K M^-1 K^T for lambda
  d.h = -d.h;
  for (int j = 0; j < chain.dof(); ++j) d.h[chain.actuated()[j]] += tau_a[j];
  d.llt_M.solveInPlace(d.h);
  d.Y = d.K.transpose();
  d.llt_M.solveInPlace(d.Y);
  d.A.noalias() = d.K * d.Y;
  d.llt_A.compute(d.A);
  if (d.llt_A.info() != Eigen::Success)
    throw std::domain_error("closed chain: the loop constraints are dependent here (K M^-1 K^T is singular)");
  d.gamma.noalias() -= d.K * d.h;
  d.lambda = d.gamma;
  d.llt_A.solveInPlace(d.lambda);
  d.qdd = d.h;
  d.qdd.noalias() += d.Y * d.lambda;
  return d.qdd;
}

const VectorXd& assemble(const ClosedChain& chain, ClosedChainData& d, const ConstVectorRef& q_act,
                         const ConstVectorRef& qd_act, const ConstVectorRef& q_guess) {
  detail::check_size("qd_act", qd_act.size(), chain.dof());
  const int N = chain.tree_dof();
  solve_positions(chain, d, q_act, q_guess);
  velocity_map(chain, d, d.q);
  d.qd.noalias() = d.W * qd_act;
  d.x.head(N) = d.q;
  d.x.tail(N) = d.qd;
  return d.x;
}

const MatrixXd& closed_chain_mass_matrix(const ClosedChain& chain, ClosedChainData& d, const ConstVectorRef& q_act,
                                         const ConstVectorRef& q_guess) {
  solve_positions(chain, d, q_act, q_guess);
  velocity_map(chain, d, d.q);
  projected_inertia(chain, d);
  return d.M_closed;
}

const VectorXd& closed_chain_forward_dynamics(const ClosedChain& chain, ClosedChainData& d,
                                              const ConstVectorRef& q_act, const ConstVectorRef& qd_act,
                                              const ConstVectorRef& tau_a, const ConstVectorRef& q_guess) {
  detail::check_size("tau_a", tau_a.size(), chain.dof());
  assemble(chain, d, q_act, qd_act, q_guess);
  constraint_acceleration(chain, d);
  projected_inertia(chain, d);
  // M_closed qdd_a = tau_a - W^T rnea(q, qd, qdd_b)
  d.qdd_a = tau_a;
  d.qdd_a.noalias() -= d.W.transpose() * rnea(chain.model(), d.data, d.q, d.qd, d.qdd);
  d.llt_closed.compute(d.M_closed);
  if (d.llt_closed.info() != Eigen::Success)
    throw std::domain_error("closed chain: the closed-chain inertia matrix is not positive definite");
  d.llt_closed.solveInPlace(d.qdd_a);
  return d.qdd_a;
}

const VectorXd& closed_chain_inverse_dynamics(const ClosedChain& chain, ClosedChainData& d,
                                              const ConstVectorRef& q_act, const ConstVectorRef& qd_act,
                                              const ConstVectorRef& qdd_act, const ConstVectorRef& q_guess) {
  detail::check_size("qdd_act", qdd_act.size(), chain.dof());
  assemble(chain, d, q_act, qd_act, q_guess);
  constraint_acceleration(chain, d);
  // qdd = W qdd_a + qdd_b, then tau_a = W^T tau
  d.qdd.noalias() += d.W * qdd_act;
  d.tau_a.noalias() = d.W.transpose() * rnea(chain.model(), d.data, d.q, d.qd, d.qdd);
  return d.tau_a;
}

ClosedChainSystem::ClosedChainSystem(const ClosedChain& chain) : chain_(&chain) {}

void ClosedChainSystem::derivative(ClosedChainData& data, const ConstVectorRef& x, const ConstVectorRef& tau_a,
                                   VectorRef xdot) {
  const int N = chain_->tree_dof();
  xdot.head(N) = x.tail(N);
  xdot.tail(N) = closed_chain_dynamics(*chain_, data, x.head(N), x.tail(N), tau_a);
}

double ClosedChainSystem::energy(ClosedChainData& data, const ConstVectorRef& x) const {
  const int N = chain_->tree_dof();
  const Model& model = chain_->model();
  return kinetic_energy(model, data.data, x.head(N), x.tail(N)) + potential_energy(model, data.data, x.head(N));
}

template class RungeKutta4<ClosedChainSystem>;
template class DormandPrince5<ClosedChainSystem>;

}  // namespace robodyn
