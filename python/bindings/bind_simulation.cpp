// Simulation: the built-in controllers and the integration loop (RK4 or Dormand-Prince 5(4))
// for rigid and elastic robots, recording x, u and the energy at the output times.
#include <optional>

#include <pybind11/stl.h>

#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

// A checked (rows, cols) input as an Eigen matrix
MatrixXd matrix_arg(const Array& x, const char* name, Index rows, Index cols) {
  check_array(x, name, {rows, cols});
  return Eigen::Map<const RowMatrix>(x.data(), x.shape(0), x.shape(1));
}

// A checked (T,) input of strictly increasing times
VectorXd times_arg(const Array& x, const char* name) {
  check_array(x, name, {-1});
  const VectorXd t = Vector(x.data(), x.shape(0));
  if (t.size() == 0) throw std::invalid_argument(std::string(name) + " is empty");
  for (Index k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1])) throw std::invalid_argument(std::string(name) + " must increase strictly");
  return t;
}

// A Python function f(t, x) -> tau (N,), called with the GIL held at every stage
class PythonController : public Controller {
 public:
  PythonController(py::function f, Index N) : f_(std::move(f)), tau_(N) {}
  const VectorXd& torque(double t, const ConstVectorRef& x) override {
    py::gil_scoped_acquire acquire;
    const Array tau = Array::ensure(f_(t, to_array(x, true)));
    if (!tau) throw std::invalid_argument("the control function must return an array-like of floats");
    tau_ = vector_arg(tau, "the control function's torque", tau_.size());
    return tau_;
  }

 private:
  py::function f_;
  VectorXd tau_;
};

// The PD part of a PD + gravity law
class Feedback : public Controller {
 public:
  explicit Feedback(PDGravity& law) : law_(&law) {}
  const VectorXd& torque(double t, const ConstVectorRef& x) override { return law_->feedback(t, x); }

 private:
  PDGravity* law_;
};

struct Settings {
  std::string method;  // "rk4" | "rk45"
  double dt;           // rk4: the largest step
  AdaptiveOptions adaptive;
};

// Integrates `system` under `controller` from t = 0 to every output time, recording x, the
// torque of `applied` and the energy of `observed` there (the same system and controller but
// for the gravity-cancelling shortcut of simulate_rigid); returns (x, u, energy, steps,
// rejected, success) with the rows reached
template <typename System>
py::tuple run(System system, const System& observed, typename System::Workspace& data, const Array& x0,
              const Array& t_eval, Controller& controller, Controller& applied, const Settings& settings,
              const std::optional<py::function>& progress) {
  const Index nx = system.state_size(), N = system.input_size();
  const Vector x_start = vector_arg(x0, "x0", nx);
  const VectorXd t_out = times_arg(t_eval, "t_eval");
  if (t_out[0] < 0.0) throw std::invalid_argument("t_eval must start at t >= 0");
  if (settings.method != "rk4" && settings.method != "rk45")
    throw std::invalid_argument("method '" + settings.method + "' is not one of ['rk4', 'rk45']");
  if (settings.method == "rk4" && !(settings.dt > 0.0))
    throw std::invalid_argument("rk4 needs dt > 0, got " + std::to_string(settings.dt));
  const Index T = t_out.size();
  RowMatrix X(T, nx), U(T, N);
  VectorXd E(T);
  RungeKutta4<System> rk4(system);
  DormandPrince5<System> rk45(system, settings.adaptive);
  long steps = 0;
  bool success = true;
  Index reached = 0;
  {
    py::gil_scoped_release release;
    VectorXd x = x_start;
    double t = 0.0;
    try {
      for (; reached < T; ++reached) {
        const double t_next = t_out[reached];
        if (settings.method == "rk4") {
          // equal steps of at most dt that end on t_next
          const Index n = static_cast<Index>(std::ceil((t_next - t) / settings.dt * (1.0 - 1e-12)));
          const double h = n > 0 ? (t_next - t) / n : 0.0;
          for (Index k = 0; k < n; ++k) rk4.step(data, t + k * h, x, controller, h);
          steps += n;
          t = t_next;
        } else if (!rk45.advance(data, t, x, t_next, controller)) {
          success = false;
          break;
        }
        if (!x.allFinite()) throw std::domain_error("the state is not finite");
        X.row(reached) = x.transpose();
        U.row(reached) = applied.torque(t, x).transpose();
        E[reached] = observed.energy(data, x);
        if (progress) {
          py::gil_scoped_acquire acquire;
          (*progress)(reached + 1, T);
        }
      }
    } catch (const std::domain_error& error) {
      // a diverging state, or a singular mass matrix on the way
      throw std::domain_error("the simulation stopped after t = " + std::to_string(t) + ": " + error.what() +
                              "; if the state diverged, a smaller dt or method 'rk45' helps");
    }
  }
  if (settings.method == "rk45") steps = rk45.steps();
  const long rejected = settings.method == "rk45" ? rk45.rejected() : 0;
  return py::make_tuple(to_array(X.topRows(reached)), to_array(U.topRows(reached)),
                        to_array(E.head(reached), true), steps, rejected, success);
}

// The controller argument: a built-in Controller or a Python function f(t, x) -> tau
std::unique_ptr<Controller> python_controller(const py::object& control, Index N) {
  if (py::isinstance<Controller>(control)) return nullptr;
  if (!PyCallable_Check(control.ptr()))
    throw std::invalid_argument("control must be a robodyn Controller or a callable f(t, x) -> tau");
  return std::make_unique<PythonController>(py::reinterpret_borrow<py::function>(control), N);
}

template <typename System>
py::tuple simulate(const System& system, typename System::Workspace& data, const Array& x0, const Array& t_eval,
                   Controller& law, const Settings& settings, const std::optional<Array>& effort,
                   const std::optional<py::function>& progress) {
  if (!effort) return run(system, system, data, x0, t_eval, law, law, settings, progress);
  Saturation saturated(law, vector_arg(*effort, "effort", system.input_size()));
  return run(system, system, data, x0, t_eval, saturated, saturated, settings, progress);
}

template <typename System>
py::tuple simulate(const System& system, typename System::Workspace& data, const Array& x0, const Array& t_eval,
                   const py::object& control, const Settings& settings, const std::optional<Array>& effort,
                   const std::optional<py::function>& progress) {
  std::unique_ptr<Controller> from_python = python_controller(control, system.input_size());
  Controller& law = from_python ? *from_python : control.cast<Controller&>();
  return simulate(system, data, x0, t_eval, law, settings, effort, progress);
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

// PD + gravity compensation of this very model, unsaturated: g(q) cancels exactly in the closed
// loop, M qdd + c + tau_f = Kp (q_ref - q) - Kd qd, so the gravity-free model is integrated
// under the PD part (one gravity pass less per stage); u and the energy are the real ones.
py::tuple simulate_rigid(const Model& model, const Array& x0, const Array& t_eval, const py::object& control,
                         const Settings& settings, const std::optional<Array>& effort,
                         const std::optional<py::function>& progress) {
  Data data(model);
  const RigidSystem system(model);
  if (effort || !py::isinstance<PDGravity>(control)) return simulate(system, data, x0, t_eval, control, settings,
                                                                     effort, progress);
  PDGravity& law = control.cast<PDGravity&>();
  if (&law.model() != &model) return simulate(system, data, x0, t_eval, control, settings, effort, progress);
  Model weightless = model;
  weightless.set_gravity(Vector3d::Zero());
  Feedback feedback(law);
  return run(RigidSystem(weightless), system, data, x0, t_eval, feedback, law, settings, progress);
}

Settings settings_arg(const std::string& method, double dt, double rtol, double atol, double max_step, long max_steps) {
  Settings s{method, dt, AdaptiveOptions{}};
  s.adaptive.rtol = rtol;
  s.adaptive.atol = atol;
  s.adaptive.max_step = max_step;
  s.adaptive.max_steps = max_steps;
  return s;
}

void bind_controllers(py::module_& m) {
  py::class_<Controller>(m, "Controller", "A control law tau(t, x) evaluated in C++ at every integrator stage.");
  py::class_<OpenLoop, Controller>(m, "OpenLoop", "Open-loop torque samples tau (T, N) at times (T,).")
      .def(py::init([](const Array& times, const Array& tau, bool zero_order_hold) {
             const VectorXd t = times_arg(times, "times");
             check_array(tau, "tau", {t.size(), -1});
             return OpenLoop(t, matrix_arg(tau, "tau", t.size(), tau.shape(1)),
                             zero_order_hold ? Interpolation::ZeroOrderHold : Interpolation::Linear);
           }),
           "times"_a, "tau"_a, "zero_order_hold"_a = false);
  py::class_<PD, Controller>(m, "PD", "tau = Kp (q_ref - q) - Kd qd.")
      .def(py::init([](const Array& Kp, const Array& Kd, const Array& q_ref) {
             check_array(q_ref, "q_ref", {-1});
             const Index N = q_ref.shape(0);
             return PD(matrix_arg(Kp, "Kp", N, N), matrix_arg(Kd, "Kd", N, N), Vector(q_ref.data(), N));
           }),
           "Kp"_a, "Kd"_a, "q_ref"_a);
  py::class_<PDGravity, PD>(m, "PDGravity", "tau = Kp (q_ref - q) - Kd qd + g(q).")
      .def(py::init([](const Model& model, const Array& Kp, const Array& Kd, const Array& q_ref) {
             const Index N = model.dof();
             return PDGravity(model, matrix_arg(Kp, "Kp", N, N), matrix_arg(Kd, "Kd", N, N),
                              vector_arg(q_ref, "q_ref", N));
           }),
           "model"_a, "Kp"_a, "Kd"_a, "q_ref"_a, py::keep_alive<1, 2>());
  py::class_<ComputedTorque, Controller>(
      m, "ComputedTorque",
      "tau = rnea(q, qd, qdd_d + Kd (qd_d - qd) + Kp (q_d - q)), the reference interpolated linearly.")
      .def(py::init([](const Model& model, const Array& Kp, const Array& Kd, const Array& times, const Array& q,
                       const Array& qd, const Array& qdd) {
             const Index N = model.dof();
             const VectorXd t = times_arg(times, "times");
             return ComputedTorque(model, matrix_arg(Kp, "Kp", N, N), matrix_arg(Kd, "Kd", N, N), t,
                                   matrix_arg(q, "q", t.size(), N), matrix_arg(qd, "qd", t.size(), N),
                                   matrix_arg(qdd, "qdd", t.size(), N));
           }),
           "model"_a, "Kp"_a, "Kd"_a, "times"_a, "q"_a, "qd"_a, "qdd"_a, py::keep_alive<1, 2>());
  py::class_<ElasticPD, Controller>(
      m, "ElasticPD", "tau = g(q_ref) + Kp (theta_ref - theta) - Kd thetad, theta_ref = q_ref + K^-1 g(q_ref).")
      .def(py::init([](const Model& model, const ElasticJoints& elastic, const Array& Kp, const Array& Kd,
                       const Array& q_ref) {
             const Index N = elastic.K.size();
             return ElasticPD(model, elastic, matrix_arg(Kp, "Kp", N, N), matrix_arg(Kd, "Kd", N, N),
                              vector_arg(q_ref, "q_ref", N));
           }),
           "model"_a, "elastic"_a, "Kp"_a, "Kd"_a, "q_ref"_a)
      .def_property_readonly("theta_ref", [](const ElasticPD& c) { return to_array(c.theta_ref(), true); });
}

}  // namespace

void bind_simulation(py::module_& m) {
  bind_controllers(m);
  const char* doc =
      "Integrates from t = 0, x0 to every time of t_eval under control (a Controller, or a Python function "
      "f(t, x) -> tau called at every stage with the GIL). method 'rk4' (steps of at most dt) or 'rk45' "
      "(Dormand-Prince 5(4), rtol, atol, max_step, max_steps). effort: clip tau to [-effort, effort]. "
      "progress(k, T) is called after each output. Returns (x, u, energy, steps, rejected, success).";
  m.def(
      "simulate_rigid",
      [](const Model& model, const Array& x0, const Array& t_eval, const py::object& control, const std::string& method,
         double dt, double rtol, double atol, double max_step, long max_steps, const std::optional<Array>& effort,
         const std::optional<py::function>& progress) {
        return simulate_rigid(model, x0, t_eval, control, settings_arg(method, dt, rtol, atol, max_step, max_steps),
                              effort, progress);
      },
      "model"_a, "x0"_a, "t_eval"_a, "control"_a, "method"_a, "dt"_a, "rtol"_a, "atol"_a, "max_step"_a,
      "max_steps"_a, "effort"_a = py::none(), "progress"_a = py::none(),
      (std::string(doc) + " Rigid: x = [q, qd] (+ the LuGre states z).").c_str());
  m.def(
      "simulate_momentum",
      [](const Model& model, const Array& x0, const Array& t_eval, const py::object& control, const std::string& method,
         double dt, double rtol, double atol, double max_step, long max_steps, const std::optional<Array>& effort,
         const std::optional<py::function>& progress) {
        Data data(model);
        std::unique_ptr<Controller> from_python = python_controller(control, model.dof());
        OnVelocities law(model, from_python ? *from_python : control.cast<Controller&>());
        return simulate(MomentumSystem(model), data, x0, t_eval, static_cast<Controller&>(law),
                        settings_arg(method, dt, rtol, atol, max_step, max_steps), effort, progress);
      },
      "model"_a, "x0"_a, "t_eval"_a, "control"_a, "method"_a, "dt"_a, "rtol"_a, "atol"_a, "max_step"_a,
      "max_steps"_a, "effort"_a = py::none(), "progress"_a = py::none(),
      (std::string(doc) + " Momentum form: x = [q, p], p = (M + B_m) qd; the controller sees [q, qd].").c_str());
  m.def(
      "simulate_elastic",
      [](const Model& model, const ElasticJoints& elastic, const Array& x0, const Array& t_eval,
         const py::object& control, const std::string& method, double dt, double rtol, double atol, double max_step,
         long max_steps, const std::optional<Array>& effort, const std::optional<py::function>& progress) {
        ElasticData data(model);
        return simulate(ElasticSystem(model, elastic), data, x0, t_eval, control,
                        settings_arg(method, dt, rtol, atol, max_step, max_steps), effort, progress);
      },
      "model"_a, "elastic"_a, "x0"_a, "t_eval"_a, "control"_a, "method"_a, "dt"_a, "rtol"_a, "atol"_a, "max_step"_a,
      "max_steps"_a, "effort"_a = py::none(), "progress"_a = py::none(),
      (std::string(doc) + " Elastic: x = [q, theta, qd, thetad].").c_str());
  m.def(
      "simulate_closed_chain",
      [](const ClosedChain& chain, const Array& x0, const Array& t_eval, const py::object& control,
         const std::string& method, double dt, double rtol, double atol, double max_step, long max_steps,
         const std::optional<Array>& effort, const std::optional<py::function>& progress) {
        ClosedChainData data(chain);
        return simulate(ClosedChainSystem(chain), data, x0, t_eval, control,
                        settings_arg(method, dt, rtol, atol, max_step, max_steps), effort, progress);
      },
      "chain"_a, "x0"_a, "t_eval"_a, "control"_a, "method"_a, "dt"_a, "rtol"_a, "atol"_a, "max_step"_a,
      "max_steps"_a, "effort"_a = py::none(), "progress"_a = py::none(),
      (std::string(doc) + " Closed chain: x = [q, qd] of the tree (2N), torques tau_a on the actuated coordinates, "
                          "Baumgarte-stabilised KKT dynamics.").c_str());
}

}  // namespace robodyn::python
