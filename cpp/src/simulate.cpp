#include "robodyn/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "format.hpp"
#include "joint.hpp"
#include "robodyn/configuration.hpp"
#include "robodyn/momentum.hpp"

namespace robodyn {
namespace {

using Eigen::Index;

// Output times: not empty, increasing strictly, from t >= 0 to a finite end
void check_times(const ConstVectorRef& times) {
  if (times.size() == 0) throw std::invalid_argument("the output times are empty");
  for (Index k = 1; k < times.size(); ++k)
    if (!(times[k] > times[k - 1]))
      throw std::invalid_argument("the output times must increase strictly, got " + detail::fmt(times[k - 1]) +
                                  " then " + detail::fmt(times[k]) + " at index " + std::to_string(k));
  if (!(times[0] >= 0.0) || !std::isfinite(times[times.size() - 1]))
    throw std::invalid_argument("the output times must lie in [0, inf), got " + detail::fmt(times[0]) + " .. " +
                                detail::fmt(times[times.size() - 1]));
}

// The sizes of x0 and of the effort limits, the output times and the step
template <typename System>
void check_input(const System& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                 const SimulationOptions& options) {
  detail::check_size("x0", x0.size(), system.state_size());
  check_times(times);
  if (options.method == Method::RK4 && !(options.dt > 0.0))
    throw std::invalid_argument("rk4 needs dt > 0, got " + detail::fmt(options.dt));
  if (!(options.control_period >= 0.0 && std::isfinite(options.control_period)))
    throw std::invalid_argument("control_period must be finite and > 0 (0: the controller at every stage), got " +
                                detail::fmt(options.control_period));
  if (options.effort.size() == 0) return;
  detail::check_size("effort", options.effort.size(), system.input_size());
  for (Index i = 0; i < options.effort.size(); ++i)
    if (!(options.effort[i] > 0.0))
      throw std::invalid_argument("effort[" + std::to_string(i) + "] must be positive (or infinite), got " +
                                  detail::fmt(options.effort[i]));
}

// Each system's workspace, allocated once per run
Data workspace(const RigidSystem& system) { return Data(system.model()); }
Data workspace(const MomentumSystem& system) { return Data(system.model()); }
ElasticData workspace(const ElasticSystem& system) { return ElasticData(system.model()); }
ClosedChainData workspace(const ClosedChainSystem& system) { return ClosedChainData(system.chain()); }

// A zero-order hold: the law evaluated at the control instants t_k = k h only (sample), its
// torque held in between (torque)
class ZeroOrderHold : public Controller {
 public:
  ZeroOrderHold(Controller& law, double period, Index inputs) : law_(&law), period_(period), u_(inputs) {}
  double next_instant() const { return static_cast<double>(k_) * period_; }
  // The law at the next instant, reached at t (up to rounding)
  void sample(double t, const ConstVectorRef& x) {
    const VectorXd& u = law_->torque(t, x);
    detail::check_size("the controller's torque", u.size(), u_.size());
    u_ = u;
    ++k_;
  }
  const VectorXd& torque(double, const ConstVectorRef&) override { return u_; }

 private:
  Controller* law_;
  double period_;
  Index k_ = 0;
  VectorXd u_;
};

// The environment's wrenches at (t, x), written into the list the simulated system reads, each
// time the loop's law is asked for its torque: the integrators ask it right before each
// evaluation of the system, at the same (t, x)
class Environment : public Controller {
 public:
  Environment(Controller& law, const ExternalForceFunction& forces, ExternalForces& fext)
      : law_(&law), forces_(&forces), fext_(&fext) {}
  const VectorXd& torque(double t, const ConstVectorRef& x) override {
    (*forces_)(t, x, *fext_);
    return law_->torque(t, x);
  }

 private:
  Controller* law_;
  const ExternalForceFunction* forces_;
  ExternalForces* fext_;
};

// Throws std::invalid_argument when options has external forces: `what` takes none
void refuse_external_forces(const SimulationOptions& options, const char* what) {
  if (options.external_forces)
    throw std::invalid_argument(std::string("external forces apply to rigid robots in the velocity form, not to ") +
                                what);
}

// A system under a controller, with the workspace it is evaluated in
template <typename System>
struct ClosedLoop {
  const System& system;
  typename System::Workspace& data;
  Controller& controller;
};

// Advances (t, x) from one output time to the next by the chosen method, counting steps and
// evaluations. Both integrators are built, so that the adaptive options are checked whichever runs.
template <typename System>
class Stepper {
 public:
  Stepper(const System& system, const SimulationOptions& options)
      : options_(options), rk4_(system), rk45_(system, options.adaptive) {}

  // False when RK45 gives up before t_next (t < t_next then)
  bool advance(typename System::Workspace& data, double& t, VectorXd& x, double t_next, Controller& controller) {
    if (options_.method == Method::RK4) {
      // equal steps of at most dt that end on t_next
      const Index n = static_cast<Index>(std::ceil((t_next - t) / options_.dt * (1.0 - 1e-12)));
      const double h = n > 0 ? (t_next - t) / n : 0.0;
      for (Index k = 0; k < n; ++k) rk4_.step(data, t + k * h, x, controller, h);
      steps_ += n;
      evaluations_ += 4 * n;
      t = t_next;
      return true;
    }
    // one evaluation at t, then six per step tried (the seventh is the next step's first)
    const long tried = rk45_.steps() + rk45_.rejected();
    if (t_next > t) ++evaluations_;
    const bool reached = rk45_.advance(data, t, x, t_next, controller);
    evaluations_ += 6 * (rk45_.steps() + rk45_.rejected() - tried);
    return reached;
  }

  SimulationStats stats() const {
    SimulationStats s;
    s.steps = options_.method == Method::RK4 ? steps_ : rk45_.steps();
    s.rejected = options_.method == Method::RK4 ? 0 : rk45_.rejected();
    s.evaluations = evaluations_;
    return s;
  }

  // Why RK45 stopped at t before t_next
  std::string failure(double t, double t_next) const {
    const long budget = options_.adaptive.max_steps;
    const std::string reason = rk45_.steps() + rk45_.rejected() >= budget
                                   ? "the step budget max_steps = " + std::to_string(budget) + " ran out"
                                   : "the step size fell below its bound";
    return "rk45 stopped at t = " + detail::fmt(t) + " before the output time " + detail::fmt(t_next) + ": " + reason;
  }

 private:
  const SimulationOptions& options_;
  RungeKutta4<System> rk4_;
  DormandPrince5<System> rk45_;
  long steps_ = 0, evaluations_ = 0;
};

// Advances (t, x) to the output time t_out. Under a zero-order hold (the loop's controller) the
// steps end at each control instant on the way, where the law is sampled; an instant within
// rounding of t_out is t_out, and one behind t (a period below the rounding) is sampled at t.
// False when RK45 gives up.
template <typename System>
bool advance(Stepper<System>& stepper, const ClosedLoop<System>& loop, ZeroOrderHold* hold, double& t, VectorXd& x,
             double t_out) {
  if (hold) {
    const double rounding = 1e-12 * t_out;
    for (double instant = hold->next_instant(); instant <= t_out + rounding; instant = hold->next_instant()) {
      const double end = instant < t_out - rounding ? std::max(t, instant) : t_out;
      if (!stepper.advance(loop.data, t, x, end, loop.controller)) return false;
      hold->sample(t, x);
    }
  }
  return stepper.advance(loop.data, t, x, t_out, loop.controller);
}

// Integrates `integrated` from t = 0, x0 to every output time, recording x, the torque of
// `recorded`'s controller and the energy of its system there. Both loops are the same but for
// the PD + gravity shortcut, which integrates a gravity-free model and records the real one.
// `hold`: the zero-order hold that is both loops' controller, or null.
template <typename System>
SimulationResult integrate(const ClosedLoop<System>& integrated, const ClosedLoop<System>& recorded,
                           ZeroOrderHold* hold, const ConstVectorRef& x0, const ConstVectorRef& times,
                           const SimulationOptions& options) {
  const Index nx = integrated.system.state_size(), N = integrated.system.input_size(), T = times.size();
  Stepper<System> stepper(integrated.system, options);
  SimulationResult result;
  result.x.resize(T, nx);
  result.u.resize(T, N);
  result.energy.resize(T);
  VectorXd x = x0;
  double t = 0.0;
  Index reached = 0;
  try {
    if (hold) hold->sample(t, x);
    for (; reached < T; ++reached) {
      if (!advance(stepper, integrated, hold, t, x, times[reached])) break;
      if (!x.allFinite()) throw std::domain_error("the state is not finite");
      result.x.row(reached) = x.transpose();
      const VectorXd& u = recorded.controller.torque(t, x);
      detail::check_size("the controller's torque", u.size(), N);  // the first output may take no step
      result.u.row(reached) = u.transpose();
      result.energy[reached] = recorded.system.energy(recorded.data, x);
      if (options.progress) options.progress(reached + 1, T);
    }
  } catch (const std::domain_error& error) {
    // a diverging state, or a singular mass matrix on the way
    throw std::domain_error("the simulation stopped after t = " + detail::fmt(t) + ": " + error.what() +
                            "; if the state diverged, a smaller dt or method 'rk45' helps");
  }
  result.stats = stepper.stats();
  if (reached < T) {
    result.stats.success = false;
    result.stats.message = stepper.failure(t, times[reached]);
    result.x.conservativeResize(reached, nx);
    result.u.conservativeResize(reached, N);
    result.energy.conservativeResize(reached);
  }
  result.t = times.head(reached);
  return result;
}

// The loop `controller` closes around `system`, its torque clipped when options has effort limits
// and held between control instants when it has a control period (the input checked by the caller);
// fext: the list `system` reads its external wrenches from, filled at every stage by
// options.external_forces (null: none)
template <typename System>
SimulationResult simulate_loop(const System& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                               Controller& controller, const SimulationOptions& options,
                               ExternalForces* fext = nullptr) {
  auto data = workspace(system);
  std::optional<Saturation> saturated;
  if (options.effort.size() > 0) saturated.emplace(controller, options.effort);
  Controller& law = saturated ? static_cast<Controller&>(*saturated) : controller;
  std::optional<ZeroOrderHold> hold;
  if (options.control_period > 0.0) hold.emplace(law, options.control_period, system.input_size());
  Controller& held = hold ? static_cast<Controller&>(*hold) : law;
  std::optional<Environment> environment;
  if (fext) environment.emplace(held, options.external_forces, *fext);
  const ClosedLoop<System> loop{system, data, environment ? static_cast<Controller&>(*environment) : held};
  return integrate(loop, loop, hold ? &*hold : nullptr, x0, times, options);
}

// A rigid robot under the environment's wrenches of options.external_forces
SimulationResult simulate_forced(const RigidSystem& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                                 Controller& controller, const SimulationOptions& options) {
  ExternalForces fext;
  RigidSystem forced = system;
  forced.set_external_forces(&fext);
  return simulate_loop(forced, x0, times, controller, options, &fext);
}

// The PD part of a PD + gravity law
class Feedback : public Controller {
 public:
  explicit Feedback(PDGravity& law) : law_(&law) {}
  const VectorXd& torque(double t, const ConstVectorRef& x) override { return law_->feedback(t, x); }

 private:
  PDGravity* law_;
};

// PD + gravity compensation of the system's own model, unclipped: M qdd + c + tau_f =
// Kp (q_ref - q) - Kd qd, the gravity-free model under the PD part
SimulationResult simulate_gravity_compensated(const RigidSystem& system, const ConstVectorRef& x0,
                                              const ConstVectorRef& times, PDGravity& law,
                                              const SimulationOptions& options) {
  Model weightless = system.model();
  weightless.set_gravity(Vector3d::Zero());
  const RigidSystem free_system(weightless);
  Data free_data(weightless), data(system.model());
  Feedback feedback(law);
  return integrate(ClosedLoop<RigidSystem>{free_system, free_data, feedback}, ClosedLoop<RigidSystem>{system, data, law},
                   nullptr, x0, times, options);
}

// A controller of the state [q, qd] driven from the momentum state [q, p]: qd = (M + B_m)^-1 p
class OnVelocities : public Controller {
 public:
  OnVelocities(const Model& model, Controller& law)
      : model_(&model), law_(&law), data_(model), x_(2 * model.dof()), zero_(VectorXd::Zero(model.dof())) {}
  const VectorXd& torque(double t, const ConstVectorRef& x) override {
    const Index N = model_->dof();
    x_.head(N) = x.head(N);
    x_.tail(N) = momentum_dynamics(*model_, data_, x.head(N), x.tail(N), zero_).head(N);
    return law_->torque(t, x_);
  }

 private:
  const Model* model_;
  Controller* law_;
  Data data_;
  VectorXd x_, zero_;
};

}  // namespace

VectorXd output_times(double t_final, double dt) {
  if (!(t_final > 0.0 && std::isfinite(t_final)) || !(dt > 0.0 && std::isfinite(dt)))
    throw std::invalid_argument("output_times needs t_final > 0 and dt > 0, finite, got t_final = " +
                                detail::fmt(t_final) + ", dt = " + detail::fmt(dt));
  const Index n = static_cast<Index>(std::ceil(t_final / dt * (1.0 - 1e-12)));
  return VectorXd::LinSpaced(n + 1, 0.0, t_final);
}

SimulationResult simulate(const RigidSystem& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                          Controller& controller, const SimulationOptions& options) {
  check_input(system, x0, times, options);
  detail::check_configuration(system.model(), x0.head(system.model().nq()));
  if (options.external_forces) return simulate_forced(system, x0, times, controller, options);
  auto* law = dynamic_cast<PDGravity*>(&controller);
  // the very model simulated (an estimate's g(q) does not cancel), fully actuated (S g = g), at every
  // stage, unclipped
  if (law && &law->model() == &system.model() && law->fully_actuated() &&
      system.input_size() == system.model().nv() && options.effort.size() == 0 && options.control_period == 0.0)
    return simulate_gravity_compensated(system, x0, times, *law, options);
  return simulate_loop(system, x0, times, controller, options);
}

SimulationResult simulate(const MomentumSystem& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                          Controller& controller, const SimulationOptions& options) {
  check_input(system, x0, times, options);
  refuse_external_forces(options, "the momentum form");
  OnVelocities law(system.model(), controller);
  return simulate_loop(system, x0, times, law, options);
}

SimulationResult simulate(const ElasticSystem& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                          Controller& controller, const SimulationOptions& options) {
  check_input(system, x0, times, options);
  refuse_external_forces(options, "elastic joints");
  return simulate_loop(system, x0, times, controller, options);
}

SimulationResult simulate(const ClosedChainSystem& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                          Controller& controller, const SimulationOptions& options) {
  check_input(system, x0, times, options);
  detail::refuse_multi_dof(system.chain().model(), "the simulation of closed chains");
  refuse_external_forces(options, "closed chains");
  return simulate_loop(system, x0, times, controller, options);
}

}  // namespace robodyn
