// Joint friction (friction_torque, the LuGre state and torque) and forward dynamics with stiction.
#include <pybind11/stl.h>

#include "vector_function.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

// A new (T, N) array of booleans.
py::array_t<bool> new_flags(Index T, Index N) { return py::array_t<bool>(std::vector<py::ssize_t>{T, N}); }

// The stuck flags of the last forward_dynamics_stiction call into `out` (N entries).
void write_stuck(const Data& data, bool* out) {
  for (std::size_t i = 0; i < data.stick.size(); ++i) out[i] = data.stick[i] == Stick::Stuck;
}

void def_stiction(py::module_& m) {
  const char* doc =
      "Forward dynamics with Karnopp-type stiction: coordinates with friction slower than velocity_threshold "
      "stay stuck (qdd = 0) while the friction that holds them is within their break-away levels, else they "
      "break away; the coupled stuck set is solved exactly. Returns (qdd, friction torque, stuck flags).";
  m.def(
      "forward_dynamics_stiction",
      [](const Model& model, Data& data, const Array& q, const Array& qd, const Array& tau,
         double velocity_threshold) {
        check_workspace(model, data);
        const int N = model.dof();
        const Vector Q = vector_arg(q, "q", model.nq()), QD = vector_arg(qd, "qd", N), TAU = vector_arg(tau, "tau", N);
        forward_dynamics_stiction(model, data, Q, QD, TAU, velocity_threshold);
        py::array_t<bool> stuck(N);
        write_stuck(data, stuck.mutable_data());
        return py::make_tuple(to_array(data.qdd, true), to_array(data.tau_f, true), stuck);
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, "tau"_a, "velocity_threshold"_a, doc);
  m.def(
      "forward_dynamics_stiction_batch",
      [](const Model& model, const Array& q, const Array& qd, const Array& tau, double velocity_threshold) {
        const int N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows()),
                      TAU = batch_arg(tau, "tau", N, Q.rows());
        py::array_t<double> qdd = new_array({Q.rows(), N}), friction = new_array({Q.rows(), N});
        py::array_t<bool> stuck = new_flags(Q.rows(), N);
        OutRows qdd_rows(qdd.mutable_data(), Q.rows(), N), friction_rows(friction.mutable_data(), Q.rows(), N);
        bool* flags = stuck.mutable_data();
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          qdd_rows.row(t) = forward_dynamics_stiction(model, data, Q.row(t).transpose(), QD.row(t).transpose(),
                                                      TAU.row(t).transpose(), velocity_threshold);
          friction_rows.row(t) = data.tau_f;
          write_stuck(data, flags + t * N);
        });
        return py::make_tuple(qdd, friction, stuck);
      },
      "model"_a, "q"_a, "qd"_a, "tau"_a, "velocity_threshold"_a, batch_doc(doc).c_str());
}

}  // namespace

void bind_friction(py::module_& m) {
  def_vector_function(m, "friction_torque", friction_torque, "qd",
                      "Friction torque tau_f(qd) per coordinate (zero without friction; LuGre in its steady state).");
  def_vector_function(m, "lugre_state_derivative", lugre_state_derivative, "qd", "z",
                      "LuGre internal dynamics dz/dt = v - sigma0 |v| z / g(v) (zero at joints without LuGre).");
  def_vector_function(m, "lugre_friction", lugre_friction, "qd", "z",
                      "Friction torque with the LuGre states z: sigma0 z + sigma1 dz/dt + sigma2 v at LuGre "
                      "joints, the static friction elsewhere.");
  def_stiction(m);
}

}  // namespace robodyn::python
