#include "robodyn/stiction.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "algorithms.hpp"
#include "joint.hpp"
#include "robodyn/crba.hpp"
#include "robodyn/friction.hpp"
#include "robodyn/rnea.hpp"

namespace robodyn {
namespace {

// the break-away levels of a coordinate at rest: F_S when set, else the Coulomb level of each direction
double upper_level(const JointFriction& f) { return f.breakaway > 0.0 ? f.breakaway : f.coulomb_pos; }
double lower_level(const JointFriction& f) { return -(f.breakaway > 0.0 ? f.breakaway : f.coulomb_neg); }

bool at_rest(const Model& model, int i, double v, double threshold) {
  if (!model.has_friction() || !(std::abs(v) < threshold)) return false;
  const JointFriction& f = model.friction[i];
  return upper_level(f) > 0.0 || lower_level(f) < 0.0;
}

bool slipping(Stick s) { return s == Stick::SlipPositive || s == Stick::SlipNegative; }

// qdd with the stuck coordinates held (qdd_i = 0) and the slipping ones against their friction
// level: M_held qdd = b - f; then f_hold = b - M qdd, on the stuck the friction that holds them
// (q names the configuration when M(q) is not positive definite).
void solve_held(Data& data, const ConstVectorRef& q) {
  const Eigen::Index N = data.qdd.size();
  data.M_held = data.M;
  data.qdd = data.tau_net;
  for (Eigen::Index i = 0; i < N; ++i) {
    if (data.stick[i] == Stick::Stuck) {
      data.M_held.row(i).setZero();
      data.M_held.col(i).setZero();
      data.M_held(i, i) = 1.0;
      data.qdd[i] = 0.0;
    } else if (slipping(data.stick[i])) {
      data.qdd[i] -= data.tau_f[i];
    }
  }
  data.llt.compute(data.M_held);
  if (data.llt.info() != Eigen::Success)
    throw detail::not_positive_definite(q);
  data.llt.solveInPlace(data.qdd);
  data.f_hold.noalias() = data.M * data.qdd;
  data.f_hold = data.tau_net - data.f_hold;
}

}  // namespace

const VectorXd& forward_dynamics_stiction(const Model& model, Data& data, const ConstVectorRef& q,
                                          const ConstVectorRef& qd, const ConstVectorRef& tau,
                                          double velocity_threshold) {
  detail::check_size(model, tau, "tau");
  if (!(velocity_threshold >= 0.0) || !std::isfinite(velocity_threshold))
    throw std::invalid_argument("velocity_threshold must be finite and non-negative, got " +
                                std::to_string(velocity_threshold));
  crba(model, data, q);
  nonlinear_effects(model, data, q, qd);
  const int N = model.dof();

  // the coordinates at rest start stuck without friction; the others move with theirs
  data.tau_net = tau - data.nle;
  double level_scale = 0.0;
  for (int i = 0; i < N; ++i) {
    if (at_rest(model, i, qd[i], velocity_threshold)) {
      data.stick[i] = Stick::Stuck;
      data.tau_f[i] = 0.0;
      const JointFriction& f = model.friction[i];
      level_scale = std::max({level_scale, upper_level(f), -lower_level(f)});
    } else {
      data.stick[i] = Stick::Moving;
      data.tau_f[i] = model.has_friction() ? friction_torque(model.friction[i], qd[i]) : 0.0;
      data.tau_net[i] -= data.tau_f[i];
    }
  }
  const double tol = 1e-12 * (data.tau_net.lpNorm<Eigen::Infinity>() + level_scale);

  // each step removes one coordinate from the stuck set or adds one back; the QP is strictly
  // convex, so the iteration ends after a few steps (the cap guards against round-off cycling)
  for (int step = 0; step < 10 * (N + 1); ++step) {
    solve_held(data, q);
    // the stuck coordinate whose holding friction first leaves its levels, going from f to f_hold
    double alpha = 1.0;
    int blocking = -1;
    for (int i = 0; i < N; ++i) {
      if (data.stick[i] != Stick::Stuck) continue;
      const JointFriction& f = model.friction[i];
      const double level = data.f_hold[i] > 0.0 ? upper_level(f) : lower_level(f);
      if (std::abs(data.f_hold[i]) <= std::abs(level) + tol) continue;
      const double a = (level - data.tau_f[i]) / (data.f_hold[i] - data.tau_f[i]);
      if (a < alpha) {
        alpha = a;
        blocking = i;
      }
    }
    if (blocking >= 0) {
      // step to the blocking level: that coordinate breaks away
      for (int i = 0; i < N; ++i)
        if (data.stick[i] == Stick::Stuck) data.tau_f[i] += alpha * (data.f_hold[i] - data.tau_f[i]);
      const bool positive = data.f_hold[blocking] > 0.0;
      const JointFriction& f = model.friction[blocking];
      data.tau_f[blocking] = positive ? upper_level(f) : lower_level(f);
      data.stick[blocking] = positive ? Stick::SlipPositive : Stick::SlipNegative;
      continue;
    }
    for (int i = 0; i < N; ++i)
      if (data.stick[i] == Stick::Stuck) data.tau_f[i] = data.f_hold[i];
    // a coordinate accelerated against its slip direction sticks again (the most violated first)
    double worst = -1e-12 * data.qdd.lpNorm<Eigen::Infinity>();
    int wrong = -1;
    for (int i = 0; i < N; ++i) {
      if (!slipping(data.stick[i])) continue;
      const double along = data.stick[i] == Stick::SlipPositive ? data.qdd[i] : -data.qdd[i];
      if (along < worst) {
        worst = along;
        wrong = i;
      }
    }
    if (wrong < 0) return data.qdd;
    data.stick[wrong] = Stick::Stuck;
  }
  throw std::domain_error("forward_dynamics_stiction: the stuck-set iteration did not converge");
}

}  // namespace robodyn
