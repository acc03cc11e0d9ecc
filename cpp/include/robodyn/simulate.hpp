// Simulation: the state equations of a system integrated under a controller from t = 0 to
// every output time, recording the state x, the applied torque u and the mechanical energy
// there. One entry point per system of integrators.hpp and closed_chain.hpp: a rigid robot
// (x = [q (nq), v (nv)], + the LuGre states z; multi-dof joints advanced on their configuration
// manifold, the inputs on the actuated coordinates), the momentum form (x = [q, p]), elastic joints
// (x = [q, theta, qd, thetad], + z) and closed chains (x = [q, qd] of the tree).
// The controller runs at every stage of the integrator (the continuous-time loop), or, with a
// control period h, as a digital controller: evaluated at t = 0, h, 2h, ... only, its torque held
// in between (a zero-order hold).
//
//   robodyn::SimulationOptions options;
//   options.dt = 1e-3;                                         // RK4, steps of at most 1 ms
//   robodyn::PDGravity law(model, Kp, Kd, q_ref);
//   const auto run = robodyn::simulate(model, x0, robodyn::output_times(2.0, 0.01), law, options);
//   run.x.bottomRows(1), run.energy, run.stats.steps
//
// A controller's model may be another Model than the simulated one, e.g. an estimate of its
// parameters (the same coordinates): the law acts on the estimate while the true model moves.
//
//   robodyn::PDGravity estimated(estimate, Kp, Kd, q_ref);       // g(q) of the estimate
//   options.control_period = 2e-3;                               // sampled at 500 Hz
//   const auto held = robodyn::simulate(model, x0, robodyn::output_times(2.0, 0.01), estimated, options);
//
// After setup, the integration loop allocates nothing: no allocation per step or per output.
#pragma once

#include <functional>
#include <string>

#include "robodyn/closed_chain.hpp"
#include "robodyn/controllers.hpp"
#include "robodyn/integrators.hpp"

namespace robodyn {

/// The integration method: classical RK4 with a fixed step, or Dormand-Prince 5(4) with error control.
enum class Method { RK4, RK45 };

/// A control law tau = f(t, x) written into tau (the system's input size), e.g. a lambda.
using ControlFunction = std::function<void(double t, const ConstVectorRef& x, VectorRef tau)>;

/// A Controller that calls a ControlFunction: any control law of a C++ program, without a
/// class of its own. Allocates nothing after construction unless the function does.
class FunctionController : public Controller {
 public:
  FunctionController(int inputs, ControlFunction f) : f_(std::move(f)), tau_(VectorXd::Zero(inputs)) {}
  const VectorXd& torque(double t, const ConstVectorRef& x) override {
    f_(t, x, tau_);
    return tau_;
  }

 private:
  ControlFunction f_;
  VectorXd tau_;
};

/// The wrenches the environment applies at (t, x), written into `fext` (the list keeps what the
/// previous call left in it: update the wrenches in place, or change the entries).
using ExternalForceFunction = std::function<void(double t, const ConstVectorRef& x, ExternalForces& fext)>;

struct SimulationOptions {
  Method method = Method::RK4;
  /// RK4: the largest step. Each interval between output times is split into the fewest equal
  /// steps of at most dt, so that every output time is reached exactly.
  double dt = 0.0;
  /// RK45: rtol, atol, max_step, max_steps (the budget of accepted + rejected steps over the run),
  /// min_step, initial_step. Checked for every method.
  AdaptiveOptions adaptive;
  /// When not empty, the torques are clipped to [-effort, effort] (one positive limit per input,
  /// infinite ones do not clip).
  VectorXd effort;
  /// > 0: a zero-order hold. The controller is evaluated at t = 0, h, 2h, ... (h = control_period)
  /// only and its torque (clipped when effort is set) held until the next instant; every step ends
  /// at an instant it would pass (RK4 splits each interval between consecutive output times and
  /// instants into the fewest equal steps of at most dt; RK45 starts a new step there), and an
  /// instant within 1e-12 t of an output time is that output time. 0: the controller at every stage.
  double control_period = 0.0;
  /// Rigid robots in the velocity form: the environment's wrenches, evaluated at (t, x) at every
  /// stage (not held by the control period, not clipped, not in u) and applied by the forward
  /// dynamics (aba or forward_dynamics with fext); empty: none. Other systems refuse it.
  ExternalForceFunction external_forces;
  /// Called after output k (1..T) is recorded, as progress(k, T); empty: none.
  std::function<void(Eigen::Index k, Eigen::Index T)> progress;
};

struct SimulationStats {
  long steps = 0;        // accepted steps
  long rejected = 0;     // steps rejected by the error control (RK45)
  long evaluations = 0;  // evaluations of xdot = f(x, u), one controller call each (without a control period)
  bool success = true;   // false: RK45 ran out of its step budget or step size before the last output
  std::string message;   // why it stopped, when it did (empty on success)
};

/// Row k is sample k (output time t_k).
using SampleRows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The outputs reached (all of them on success): times t (T), states x (T x nx), applied
/// torques u (T x inputs; the held torque under a control period) and mechanical energy (T):
/// kinetic + gravity, + the springs of
/// elastic joints; the LuGre bristles' energy is not counted.
struct SimulationResult {
  VectorXd t;
  SampleRows x, u;
  VectorXd energy;
  SimulationStats stats;
};

/// n + 1 equally spaced output times from 0 to t_final (> 0), n = ceil(t_final / dt): spaced by
/// at most dt (> 0).
VectorXd output_times(double t_final, double dt);

/// A rigid robot (a Model converts): x = [q (nq), v (nv)], + the LuGre states z (nv) when some
/// coordinate has LuGre friction; q0 checked (unit quaternions). The controller's and the result's u
/// have one entry per actuated coordinate (system.input_size(); tau = S^T u). `times`: the output
/// times, increasing strictly, from t >= 0.
/// PD + gravity compensation of this very model (the same Model object, not an estimate), fully actuated, unclipped,
/// without a control period and without external forces, is integrated as the gravity-free model under the PD part: g(q)
/// cancels exactly in the closed loop, one gravity pass less per stage; u and the energy are those
/// of the real model.
/// Throws std::invalid_argument for bad input (sizes, times, options) and std::domain_error
/// when the state stops being finite or the dynamics fail (a singular mass matrix), naming
/// the time reached.
SimulationResult simulate(const RigidSystem& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                          Controller& controller, const SimulationOptions& options = {});

/// The momentum form: x = [q, p], p = (M + B_m) qd, in x0 and in the result; the controller
/// still sees [q, qd] (one extra solve qd = (M + B_m)^-1 p per stage). Models with multi-dof
/// joints are refused.
SimulationResult simulate(const MomentumSystem& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                          Controller& controller, const SimulationOptions& options = {});

/// Elastic joints: x = [q, theta, qd, thetad], + the LuGre states z (2N) of the 2N-coordinate
/// model; the inputs are the N motor torques. Models with multi-dof joints are refused.
SimulationResult simulate(const ElasticSystem& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                          Controller& controller, const SimulationOptions& options = {});

/// A closed chain (a ClosedChain converts): x = [q, qd] of the tree (2N), torques on the
/// actuated coordinates, the loops held by Baumgarte stabilisation. Trees with multi-dof joints
/// are refused.
SimulationResult simulate(const ClosedChainSystem& system, const ConstVectorRef& x0, const ConstVectorRef& times,
                          Controller& controller, const SimulationOptions& options = {});

}  // namespace robodyn
