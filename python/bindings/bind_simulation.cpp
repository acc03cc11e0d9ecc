// Simulation: the built-in controllers, and robodyn::simulate (robodyn/simulate.hpp) for rigid,
// momentum-form, elastic and closed-chain systems: NumPy arrays and Python callables in, arrays out.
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

// A Python function f(t, x) -> tau (N,) as a C++ controller, called with the GIL at every stage
// (or at every control instant)
// (f is borrowed: it must outlive the controller)
std::unique_ptr<Controller> python_function(const py::object& f, Index N) {
  return std::make_unique<FunctionController>(static_cast<int>(N), [&f, N](double t, const ConstVectorRef& x,
                                                                           VectorRef tau) {
    py::gil_scoped_acquire acquire;
    const Array out = Array::ensure(f(t, to_array(x, true)));
    if (!out) throw std::invalid_argument("the control function must return an array-like of floats");
    tau = vector_arg(out, "the control function's torque", N);
  });
}

// A Python function f(t, x) -> (frames (K,), wrenches (K, 6)) as the environment's wrenches of
// a simulation, all in `reference`, called with the GIL at every stage (f is borrowed)
ExternalForceFunction python_forces(const py::function& f, Reference reference) {
  return [&f, reference](double t, const ConstVectorRef& x, ExternalForces& fext) {
    py::gil_scoped_acquire acquire;
    const py::tuple out = f(t, to_array(x, true));
    const auto frames = out[0].cast<std::vector<int>>();
    const Array W = Array::ensure(out[1]);
    if (!W) throw std::invalid_argument("the external forces must be an array-like of floats");
    check_array(W, "f_ext", {static_cast<Index>(frames.size()), 6});
    fext.resize(frames.size());
    for (std::size_t k = 0; k < frames.size(); ++k)
      fext[k] = ExternalForce{frames[k], reference, Eigen::Map<const Vector6d>(W.data() + 6 * k)};
  };
}

// The simulation options of robodyn/simulate.hpp; progress(k, T) is called with the GIL
SimulationOptions options_arg(const std::string& method, double dt, double rtol, double atol, double max_step,
                              long max_steps, const std::optional<Array>& effort,
                              const std::optional<py::function>& progress, double control_period) {
  if (method != "rk4" && method != "rk45")
    throw std::invalid_argument("method '" + method + "' is not one of ['rk4', 'rk45']");
  SimulationOptions options;
  options.method = method == "rk4" ? Method::RK4 : Method::RK45;
  options.dt = dt;
  options.adaptive.rtol = rtol;
  options.adaptive.atol = atol;
  options.adaptive.max_step = max_step;
  options.adaptive.max_steps = max_steps;
  options.control_period = control_period;
  if (effort) {
    check_shape(*effort, "effort", {-1});  // infinite limits do not clip
    options.effort = Vector(effort->data(), effort->shape(0));
  }
  if (progress)
    options.progress = [&f = *progress](Index k, Index T) {
      py::gil_scoped_acquire acquire;
      f(k, T);
    };
  return options;
}

// simulate(system, ...) of robodyn/simulate.hpp with the GIL released: control is a built-in
// Controller or a Python function f(t, x) -> tau; returns (x, u, energy, steps, rejected, success)
template <typename System>
py::tuple simulate_system(const System& system, const Array& x0, const Array& t_eval, const py::object& control,
                          const SimulationOptions& options) {
  check_array(x0, "x0", {-1});
  check_array(t_eval, "t_eval", {-1});
  std::unique_ptr<Controller> from_python;
  if (!py::isinstance<Controller>(control)) {
    if (!PyCallable_Check(control.ptr()))
      throw std::invalid_argument("control must be a robodyn Controller or a callable f(t, x) -> tau");
    from_python = python_function(control, system.input_size());
  }
  Controller& law = from_python ? *from_python : control.cast<Controller&>();
  SimulationResult result;
  {
    py::gil_scoped_release release;
    result = simulate(system, Vector(x0.data(), x0.shape(0)), Vector(t_eval.data(), t_eval.shape(0)), law, options);
  }
  return py::make_tuple(to_array(result.x), to_array(result.u), to_array(result.energy, true), result.stats.steps,
                        result.stats.rejected, result.stats.success);
}

void bind_controllers(py::module_& m) {
  py::class_<Controller>(m, "Controller",
                         "A control law tau(t, x) evaluated in C++ at every integrator stage (or control instant).");
  py::class_<OpenLoop, Controller>(m, "OpenLoop", "Open-loop torque samples tau (T, N) at times (T,).")
      .def(py::init([](const Array& times, const Array& tau, bool zero_order_hold) {
             const VectorXd t = times_arg(times, "times");
             check_array(tau, "tau", {t.size(), -1});
             return OpenLoop(t, matrix_arg(tau, "tau", t.size(), tau.shape(1)),
                             zero_order_hold ? Interpolation::ZeroOrderHold : Interpolation::Linear);
           }),
           "times"_a, "tau"_a, "zero_order_hold"_a = false);
  py::class_<PD, Controller>(m, "PD", "u = Kp (q_ref - q) - Kd qd.")
      .def(py::init([](const Array& Kp, const Array& Kd, const Array& q_ref) {
             check_array(q_ref, "q_ref", {-1});
             const Index N = q_ref.shape(0);
             return PD(matrix_arg(Kp, "Kp", N, N), matrix_arg(Kd, "Kd", N, N), Vector(q_ref.data(), N));
           }),
           "Kp"_a, "Kd"_a, "q_ref"_a, "On x = [q (N), qd (N), ...], N = q_ref.size.")
      .def(py::init([](const Model& model, const std::vector<int>& actuated, const Array& Kp, const Array& Kd,
                       const Array& q_ref) {
             const auto nu = static_cast<Index>(actuated.size());
             return PD(model, actuated, matrix_arg(Kp, "Kp", nu, nu), matrix_arg(Kd, "Kd", nu, nu),
                       vector_arg(q_ref, "q_ref", nu));
           }),
           "model"_a, "actuated"_a, "Kp"_a, "Kd"_a, "q_ref"_a,
           "On the actuated coordinates (indices in v, 1-dof joints) of x = [q (nq), v (nv), ...].");
  py::class_<PDGravity, PD>(m, "PDGravity", "u = Kp (q_ref - q) - Kd qd + S g(q) on the actuated coordinates.")
      .def(py::init([](const Model& model, const Array& Kp, const Array& Kd, const Array& q_ref,
                       const std::optional<std::vector<int>>& actuated) {
             const std::vector<int> a = actuated ? *actuated : default_actuated(model);
             const auto nu = static_cast<Index>(a.size());
             return PDGravity(model, a, matrix_arg(Kp, "Kp", nu, nu), matrix_arg(Kd, "Kd", nu, nu),
                              vector_arg(q_ref, "q_ref", nu));
           }),
           "model"_a, "Kp"_a, "Kd"_a, "q_ref"_a, "actuated"_a = py::none(), py::keep_alive<1, 2>(),
           "actuated: indices in v (default: default_actuated(model)).");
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
  m.def("default_actuated", &default_actuated, "model"_a,
        "The actuated coordinates by default (indices in v): all but the six of each free-flyer joint.");
  m.def(
      "selection_matrix",
      [](const Model& model, const std::vector<int>& actuated) { return to_array(selection_matrix(model, actuated)); },
      "model"_a, "actuated"_a, "S (nu, nv): the rows of the identity at the actuated coordinates, tau = S^T u.");
  const char* doc =
      "Integrates from t = 0, x0 to every time of t_eval under control (a Controller, or a Python function "
      "f(t, x) -> tau called at every stage with the GIL). method 'rk4' (steps of at most dt) or 'rk45' "
      "(Dormand-Prince 5(4), rtol, atol, max_step, max_steps). effort: clip tau to [-effort, effort]. "
      "progress(k, T) is called after each output. control_period h > 0: the controller is evaluated at t = 0, h, "
      "2h, ... only and its torque held in between (no step straddles an instant); 0: at every stage. "
      "Returns (x, u, energy, steps, rejected, success).";
  m.def(
      "simulate_rigid",
      [](const Model& model, const Array& x0, const Array& t_eval, const py::object& control, const std::string& method,
         double dt, double rtol, double atol, double max_step, long max_steps, const std::optional<Array>& effort,
         const std::optional<py::function>& progress, double control_period,
         const std::optional<py::function>& external_forces, Reference reference,
         const std::optional<std::vector<int>>& actuated) {
        SimulationOptions options =
            options_arg(method, dt, rtol, atol, max_step, max_steps, effort, progress, control_period);
        if (external_forces) options.external_forces = python_forces(*external_forces, reference);
        const RigidSystem system = actuated ? RigidSystem(model, *actuated) : RigidSystem(model);
        return simulate_system(system, x0, t_eval, control, options);
      },
      "model"_a, "x0"_a, "t_eval"_a, "control"_a, "method"_a, "dt"_a, "rtol"_a, "atol"_a, "max_step"_a,
      "max_steps"_a, "effort"_a = py::none(), "progress"_a = py::none(), "control_period"_a = 0.0,
      "external_forces"_a = py::none(),
      py::arg_v("reference", Reference::LocalWorldAligned, "Reference.LocalWorldAligned"), "actuated"_a = py::none(),
      (std::string(doc) + " Rigid: x = [q (nq), v (nv)] (+ the LuGre states z), multi-dof joints on their manifold "
                          "(Munthe-Kaas); the inputs u drive the coordinates `actuated` (indices in v; default: "
                          "default_actuated(model)), tau = S^T u. external_forces: f(t, x) -> (frames (K,), "
                          "wrenches (K, 6)), the environment's wrenches in `reference`, at every stage.").c_str());
  m.def(
      "simulate_momentum",
      [](const Model& model, const Array& x0, const Array& t_eval, const py::object& control, const std::string& method,
         double dt, double rtol, double atol, double max_step, long max_steps, const std::optional<Array>& effort,
         const std::optional<py::function>& progress, double control_period) {
        return simulate_system(MomentumSystem(model), x0, t_eval, control,
                               options_arg(method, dt, rtol, atol, max_step, max_steps, effort, progress,
                                           control_period));
      },
      "model"_a, "x0"_a, "t_eval"_a, "control"_a, "method"_a, "dt"_a, "rtol"_a, "atol"_a, "max_step"_a,
      "max_steps"_a, "effort"_a = py::none(), "progress"_a = py::none(), "control_period"_a = 0.0,
      (std::string(doc) + " Momentum form: x = [q, p], p = (M + B_m) qd; the controller sees [q, qd].").c_str());
  m.def(
      "simulate_elastic",
      [](const Model& model, const ElasticJoints& elastic, const Array& x0, const Array& t_eval,
         const py::object& control, const std::string& method, double dt, double rtol, double atol, double max_step,
         long max_steps, const std::optional<Array>& effort, const std::optional<py::function>& progress,
         double control_period) {
        return simulate_system(ElasticSystem(model, elastic), x0, t_eval, control,
                               options_arg(method, dt, rtol, atol, max_step, max_steps, effort, progress,
                                           control_period));
      },
      "model"_a, "elastic"_a, "x0"_a, "t_eval"_a, "control"_a, "method"_a, "dt"_a, "rtol"_a, "atol"_a, "max_step"_a,
      "max_steps"_a, "effort"_a = py::none(), "progress"_a = py::none(), "control_period"_a = 0.0,
      (std::string(doc) + " Elastic: x = [q, theta, qd, thetad].").c_str());
  m.def(
      "simulate_closed_chain",
      [](const ClosedChain& chain, const Array& x0, const Array& t_eval, const py::object& control,
         const std::string& method, double dt, double rtol, double atol, double max_step, long max_steps,
         const std::optional<Array>& effort, const std::optional<py::function>& progress, double control_period) {
        return simulate_system(ClosedChainSystem(chain), x0, t_eval, control,
                               options_arg(method, dt, rtol, atol, max_step, max_steps, effort, progress,
                                           control_period));
      },
      "chain"_a, "x0"_a, "t_eval"_a, "control"_a, "method"_a, "dt"_a, "rtol"_a, "atol"_a, "max_step"_a,
      "max_steps"_a, "effort"_a = py::none(), "progress"_a = py::none(), "control_period"_a = 0.0,
      (std::string(doc) + " Closed chain: x = [q, qd] of the tree (2N), torques tau_a on the actuated coordinates, "
                          "Baumgarte-stabilised KKT dynamics.").c_str());
}

}  // namespace robodyn::python
