// Time integration of the state equations: fixed-step RK4 and adaptive Dormand-Prince 5(4).
// A system gives the derivative of its state x = f(x, u) in its workspace; the integrators
// evaluate it once per stage, with u held over the step or u = controller.torque(t, x) at each
// stage. A state on a manifold (the quaternions of multi-dof joints) is advanced by the
// Runge-Kutta-Munthe-Kaas form of the same methods (docs/math.md §4.9), a state in a vector
// space by the classical one. Both integrators allocate nothing after construction.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "robodyn/checks.hpp"
#include "robodyn/controllers.hpp"
#include "robodyn/elastic.hpp"

namespace robodyn {

/// Rigid robot, x = [q (nq), v (nv)], plus the LuGre states z (nv) when some coordinate has LuGre
/// friction: x = [q, v, z]. Its tangent (the derivative) is dx = [v, vdot, zdot] (2 nv, + nv), vdot
/// by ABA on a tree, CRBA + Cholesky otherwise, with the LuGre friction sigma0 z + sigma1 zdot +
/// F_V v. The inputs u (nu) drive the actuated coordinates, tau = S^T u (default_actuated: all
/// but the free-flyers'). With multi-dof joints q lies on a manifold: x (+) dx moves q by
/// robodyn::integrate, the rest by addition. The systems keep a reference to their model: it must
/// outlive them.
class RigidSystem {
 public:
  using Workspace = Data;
  RigidSystem(const Model& model);  // implicit: Rk4 integrator(model); default_actuated(model)
  /// The inputs drive the coordinates `actuated` (indices in v, increasing; check_actuated).
  RigidSystem(const Model& model, std::vector<int> actuated);

  int state_size() const { return model_->nq() + (lugre_ ? 2 : 1) * model_->nv(); }
  int tangent_size() const { return (lugre_ ? 3 : 2) * model_->nv(); }
  int input_size() const { return static_cast<int>(actuated_.size()); }
  const std::vector<int>& actuated() const { return actuated_; }
  bool has_lugre_states() const { return lugre_; }
  const Model& model() const { return *model_; }
  /// The wrenches the environment applies in derivative (null: none): a list the caller owns
  /// and may update between evaluations; it must outlive the system.
  void set_external_forces(const ExternalForces* fext) { fext_ = fext; }
  /// xdot = dx/dt (tangent_size) at x under the inputs u (input_size).
  void derivative(Data& data, const ConstVectorRef& x, const ConstVectorRef& u, VectorRef xdot);
  /// Kinetic + potential energy (the bristles' energy is not counted).
  double energy(Data& data, const ConstVectorRef& x) const;

  // ---- the state space, for the integrators ----
  /// out = x (+) dx: q (+) dx_q by robodyn::integrate, the rest added (out may be x).
  void retract(const ConstVectorRef& x, const ConstVectorRef& dx, VectorRef out) const;
  /// A stage x (+) theta's derivative k as the derivative of theta: k_q <- dexp^-1_{-theta_q}(k_q),
  /// the rest unchanged (Munthe-Kaas); nothing to do without multi-dof joints.
  void dexp_inverse(const ConstVectorRef& theta, VectorRef k);
  /// The size of x per tangent coordinate, for the error control: |q_i| of a 1-dof coordinate and
  /// of a free-flyer's or planar joint's translation, 1 for a rotation (its quaternion's norm),
  /// |x_i| for the velocities and LuGre states.
  void magnitude(const ConstVectorRef& x, VectorRef out) const;

 private:
  const Model* model_;
  std::vector<int> actuated_;
  bool fully_actuated_, lugre_;
  VectorXd tau_;  // S^T u, with the dynamic LuGre friction in place of its steady state
  VectorXd minus_theta_, dexp_;  // -theta_q and dexp^-1_{-theta_q}(k_q)
  const ExternalForces* fext_ = nullptr;
};

/// Elastic joints, x = [q, theta, qd, thetad] (4N), plus the LuGre states z (2N, on (q, theta))
/// when some coordinate of the 2N-coordinate model has LuGre friction: x = [q, theta, qd,
/// thetad, z]. By elastic_dynamics, with the LuGre friction sigma0 z + sigma1 zdot + F_V v in
/// place of its steady state.
class ElasticSystem {
 public:
  using Workspace = ElasticData;
  ElasticSystem(const Model& model, const ElasticJoints& elastic);

  int state_size() const { return (lugre_ ? 6 : 4) * static_cast<int>(elastic_.K.size()); }
  int input_size() const { return static_cast<int>(elastic_.K.size()); }
  bool has_lugre_states() const { return lugre_; }
  const Model& model() const { return *model_; }
  void derivative(ElasticData& data, const ConstVectorRef& x, const ConstVectorRef& tau, VectorRef xdot);
  /// Kinetic + potential + spring energy (the bristles' energy is not counted).
  double energy(ElasticData& data, const ConstVectorRef& x) const;

 private:
  const Model* model_;
  ElasticJoints elastic_;
  bool lugre_;
  VectorXd f_;  // the dynamic LuGre friction's difference from its steady state, on (q, theta)
};

/// Rigid robot in momentum form, x = [q, p] (2N), p = (M + B_m) qd, by momentum_dynamics.
class MomentumSystem {
 public:
  using Workspace = Data;
  explicit MomentumSystem(const Model& model);

  int state_size() const { return 2 * model_->dof(); }
  int input_size() const { return model_->dof(); }
  const Model& model() const { return *model_; }
  void derivative(Data& data, const ConstVectorRef& x, const ConstVectorRef& tau, VectorRef xdot);
  /// Kinetic + potential energy, 1/2 p^T qd + U(q).
  double energy(Data& data, const ConstVectorRef& x) const;

 private:
  const Model* model_;
  VectorXd zero_;
};

namespace detail {

/// A system's state space as the integrators see it: the system's own retract, dexp_inverse and
/// magnitude when it has a tangent_size (RigidSystem), else those of a vector space: x + dx, the
/// identity, |x|.
template <typename System, typename = void>
struct StateSpace {
  static int tangent_size(const System& system) { return system.state_size(); }
  static void retract(const System&, const ConstVectorRef& x, const ConstVectorRef& dx, VectorRef out) {
    out = x + dx;
  }
  static void dexp_inverse(System&, const ConstVectorRef&, VectorRef) {}
  static void magnitude(const System&, const ConstVectorRef& x, VectorRef out) { out = x.cwiseAbs(); }
};

template <typename System>
struct StateSpace<System, std::void_t<decltype(std::declval<const System&>().tangent_size())>> {
  static int tangent_size(const System& system) { return system.tangent_size(); }
  static void retract(const System& system, const ConstVectorRef& x, const ConstVectorRef& dx, VectorRef out) {
    system.retract(x, dx, out);
  }
  static void dexp_inverse(System& system, const ConstVectorRef& theta, VectorRef k) {
    system.dexp_inverse(theta, k);
  }
  static void magnitude(const System& system, const ConstVectorRef& x, VectorRef out) {
    system.magnitude(x, out);
  }
};

}  // namespace detail

/// The classical 4th-order Runge-Kutta method, local error O(dt^5), global O(dt^4); on a
/// manifold its Munthe-Kaas form: stage s at x (+) theta_s, theta_s = dt sum_j a_sj K_j with
/// K_j = dexp^-1_{-theta_j}(f(x (+) theta_j)), the step's end x (+) dt sum_j b_j K_j.
template <typename System>
class RungeKutta4 {
 public:
  using Workspace = typename System::Workspace;
  using Space = detail::StateSpace<System>;

  explicit RungeKutta4(System system)
      : system_(std::move(system)), k1_(Space::tangent_size(system_)), k2_(k1_.size()), k3_(k1_.size()),
        k4_(k1_.size()), theta_(k1_.size()), x_stage_(system_.state_size()) {}

  /// One step of length dt > 0 with the torque u held constant over it.
  void step(Workspace& data, VectorRef x, const ConstVectorRef& u, double dt) {
    detail::check_size("u", u.size(), system_.input_size());
    step_(data, 0.0, x, dt, [&](double, const ConstVectorRef&) -> ConstVectorRef { return u; });
  }

  /// One step from time t under u = controller.torque(t, x) at every stage.
  void step(Workspace& data, double t, VectorRef x, Controller& controller, double dt) {
    step_(data, t, x, dt, [&](double s, const ConstVectorRef& xs) -> ConstVectorRef {
      const VectorXd& u = controller.torque(s, xs);
      detail::check_size("the controller's torque", u.size(), system_.input_size());
      return u;
    });
  }

  System& system() { return system_; }

 private:
  template <typename Input>
  void step_(Workspace& data, double t, VectorRef x, double dt, const Input& input) {
    detail::check_size("x", x.size(), system_.state_size());
    if (!(dt > 0.0)) throw std::invalid_argument("dt must be positive, got " + std::to_string(dt));
    system_.derivative(data, x, input(t, x), k1_);
    theta_ = 0.5 * dt * k1_;
    stage_(data, x, t + 0.5 * dt, input, k2_);
    theta_ = 0.5 * dt * k2_;
    stage_(data, x, t + 0.5 * dt, input, k3_);
    theta_ = dt * k3_;
    stage_(data, x, t + dt, input, k4_);
    theta_ = (dt / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    Space::retract(system_, x, theta_, x);
  }

  // k = the derivative of theta_ at the stage x (+) theta_, time t
  template <typename Input>
  void stage_(Workspace& data, const ConstVectorRef& x, double t, const Input& input, VectorXd& k) {
    Space::retract(system_, x, theta_, x_stage_);
    system_.derivative(data, x_stage_, input(t, x_stage_), k);
    Space::dexp_inverse(system_, theta_, k);
  }

  System system_;
  VectorXd k1_, k2_, k3_, k4_, theta_, x_stage_;
};

using Rk4 = RungeKutta4<RigidSystem>;
using ElasticRk4 = RungeKutta4<ElasticSystem>;
using MomentumRk4 = RungeKutta4<MomentumSystem>;

/// Error control of the adaptive integrator. The error estimate e of a step is accepted when
/// sqrt(mean((e_i / (atol + rtol max(|x_i|, |x_new_i|)))^2)) <= 1.
struct AdaptiveOptions {
  double rtol = 1e-6;
  double atol = 1e-9;
  double min_step = 0.0;  // a step that must shrink below max(min_step, 1e-14 |t|) fails
  double max_step = std::numeric_limits<double>::infinity();
  double initial_step = 0.0;  // 0: chosen from |x| / |xdot|
  long max_steps = 1000000;   // budget of steps (accepted + rejected) over the integrator's life
};

/// Dormand-Prince 5(4) (the method of ode45 and scipy's RK45): 7 stages (first same as last),
/// 5th-order solution, embedded 4th-order error estimate, step-size control
/// h_new = h min(5, max(0.2, 0.9 e^(-1/5))). Output times are hit by exact stepping: the step
/// that would pass t_end is shortened to end on it. On a manifold its Munthe-Kaas form (as
/// RungeKutta4), the error estimated in the tangent space and scaled by the system's magnitude of x.
template <typename System>
class DormandPrince5 {
 public:
  using Workspace = typename System::Workspace;
  using Space = detail::StateSpace<System>;

  explicit DormandPrince5(System system, const AdaptiveOptions& options = {})
      : system_(std::move(system)), options_(options), x_stage_(system_.state_size()), x_new_(x_stage_.size()),
        theta_(Space::tangent_size(system_)), k_last_(theta_.size()), error_(theta_.size()),
        size_(theta_.size()), size_new_(theta_.size()) {
    if (!(options.rtol >= 0.0) || !(options.atol >= 0.0) || options.rtol + options.atol <= 0.0)
      throw std::invalid_argument("rtol and atol must be non-negative, not both zero");
    if (!(options.max_step > 0.0) || options.min_step < 0.0 || options.max_steps < 1)
      throw std::invalid_argument("max_step and max_steps must be positive, min_step non-negative");
    for (VectorXd& k : k_) k.resize(theta_.size());
  }

  /// Integrates from t to t_end >= t under u = controller.torque(t, x); on return t and x hold
  /// the time reached. False when the step budget runs out or the step size falls below its
  /// bound (t < t_end then).
  bool advance(Workspace& data, double& t, VectorRef x, double t_end, Controller& controller) {
    return advance_(data, t, x, t_end, [&](double s, const ConstVectorRef& xs) -> ConstVectorRef {
      const VectorXd& u = controller.torque(s, xs);
      detail::check_size("the controller's torque", u.size(), system_.input_size());
      return u;
    });
  }

  /// As above with the torque u held constant.
  bool advance(Workspace& data, double& t, VectorRef x, double t_end, const ConstVectorRef& u) {
    detail::check_size("u", u.size(), system_.input_size());
    return advance_(data, t, x, t_end, [&](double, const ConstVectorRef&) -> ConstVectorRef { return u; });
  }

  long steps() const { return steps_; }        // accepted
  long rejected() const { return rejected_; }  // rejected
  System& system() { return system_; }

 private:
  template <typename Input>
  bool advance_(Workspace& data, double& t, VectorRef x, double t_end, const Input& input) {
    detail::check_size("x", x.size(), system_.state_size());
    if (!(t_end >= t)) throw std::invalid_argument("t_end must not precede t");
    if (t_end == t) return true;
    system_.derivative(data, x, input(t, x), k_[0]);
    if (h_ <= 0.0) h_ = initial_step_(x);
    while (t < t_end) {
      if (steps_ + rejected_ >= options_.max_steps) return false;
      double h = std::min(h_, options_.max_step);
      const bool last = t + h >= t_end;
      if (last) h = t_end - t;
      const double e = try_step_(data, t, x, h, input);
      if (e <= 1.0) {
        t = last ? t_end : t + h;
        x = x_new_;
        k_[0] = k_[6];  // first same as last
        ++steps_;
        const double grow = e == 0.0 ? 5.0 : std::min(5.0, std::max(0.2, 0.9 * std::pow(e, -0.2)));
        const double h_next = h * (just_rejected_ ? std::min(1.0, grow) : grow);
        h_ = last ? std::max(h_, h_next) : h_next;
        just_rejected_ = false;
      } else {
        ++rejected_;
        just_rejected_ = true;
        h_ = h * std::max(0.2, 0.9 * std::pow(e, -0.2));
        if (h_ < std::max(options_.min_step, 1e-14 * std::abs(t))) return false;
      }
    }
    return true;
  }

  double initial_step_(const ConstVectorRef& x) {
    if (options_.initial_step > 0.0) return options_.initial_step;
    Space::magnitude(system_, x, size_);
    const double d0 = scaled_norm_(size_, size_), d1 = scaled_norm_(k_[0], size_);
    return std::min(options_.max_step, d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1);
  }

  // sqrt(mean((v_i / (atol + rtol m_i))^2)), m the magnitude of x
  double scaled_norm_(const ConstVectorRef& v, const ConstVectorRef& m) const {
    const auto scale = options_.atol + options_.rtol * m.array();
    return std::sqrt((v.array() / scale).square().mean());
  }

  // k = the derivative of theta_ at the stage x (+) theta_, time t
  template <typename Input>
  void stage_(Workspace& data, const ConstVectorRef& x, double t, const Input& input, VectorXd& k) {
    Space::retract(system_, x, theta_, x_stage_);
    system_.derivative(data, x_stage_, input(t, x_stage_), k);
    Space::dexp_inverse(system_, theta_, k);
  }

  // One step of size h from (t, x) with k_[0] = f(t, x): x_new_, k_[6] = f(t + h, x_new_); returns the error norm
  template <typename Input>
  double try_step_(Workspace& data, double t, const ConstVectorRef& x, double h, const Input& input) {
    static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
    static constexpr double a21 = 1.0 / 5;
    static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
    static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
    static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
    static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                            a65 = -5103.0 / 18656;
    static constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                            b6 = 11.0 / 84;
    // e = b - b* (5th minus 4th order weights)
    static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                            e6 = 22.0 / 525, e7 = -1.0 / 40;
    VectorXd(&k)[7] = k_;
    theta_ = h * a21 * k[0];
    stage_(data, x, t + c2 * h, input, k[1]);
    theta_ = h * (a31 * k[0] + a32 * k[1]);
    stage_(data, x, t + c3 * h, input, k[2]);
    theta_ = h * (a41 * k[0] + a42 * k[1] + a43 * k[2]);
    stage_(data, x, t + c4 * h, input, k[3]);
    theta_ = h * (a51 * k[0] + a52 * k[1] + a53 * k[2] + a54 * k[3]);
    stage_(data, x, t + c5 * h, input, k[4]);
    theta_ = h * (a61 * k[0] + a62 * k[1] + a63 * k[2] + a64 * k[3] + a65 * k[4]);
    stage_(data, x, t + h, input, k[5]);
    theta_ = h * (b1 * k[0] + b3 * k[2] + b4 * k[3] + b5 * k[4] + b6 * k[5]);
    Space::retract(system_, x, theta_, x_new_);
    // k[6] = f(x_new), the next step's first stage; k_last_ its Munthe-Kaas form, the seventh stage
    system_.derivative(data, x_new_, input(t + h, x_new_), k[6]);
    k_last_ = k[6];
    Space::dexp_inverse(system_, theta_, k_last_);
    error_ = h * (e1 * k[0] + e3 * k[2] + e4 * k[3] + e5 * k[4] + e6 * k[5] + e7 * k_last_);
    Space::magnitude(system_, x, size_);
    Space::magnitude(system_, x_new_, size_new_);
    const auto scale = options_.atol + options_.rtol * size_.array().max(size_new_.array());
    return std::sqrt((error_.array() / scale).square().mean());
  }

  System system_;
  AdaptiveOptions options_;
  VectorXd k_[7];
  VectorXd x_stage_, x_new_, theta_, k_last_, error_;
  VectorXd size_, size_new_;  // the magnitudes of x and x_new
  double h_ = 0.0;
  bool just_rejected_ = false;
  long steps_ = 0, rejected_ = 0;
};

using Dopri5 = DormandPrince5<RigidSystem>;
using ElasticDopri5 = DormandPrince5<ElasticSystem>;
using MomentumDopri5 = DormandPrince5<MomentumSystem>;

}  // namespace robodyn
