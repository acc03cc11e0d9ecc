// The dynamics terms (M(q) + B_m) qdd + c(q, qd) + g(q) + tau_f(qd) = tau and the energies.
// name(model, data, ...) evaluates one sample (N,) in `data`; name_batch(model, ...) evaluates
// every row of (T, N) inputs.
#include "vector_function.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

void def_mass_matrix(py::module_& m) {
  const char* doc = "The joint-space inertia matrix M(q) + B_m, (N, N), symmetric.";
  m.def(
      "crba",
      [](const Model& model, Data& data, const Array& q) {
        check_workspace(model, data);
        const Vector Q = vector_arg(q, "q", model.dof());
        return to_array(crba(model, data, Q));
      },
      "model"_a, "data"_a, "q"_a, doc);
  m.def(
      "crba_batch",
      [](const Model& model, const Array& q) {
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", N);
        py::array_t<double> out = new_array({Q.rows(), N, N});
        double* M = out.mutable_data();
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          OutRows(M + t * N * N, N, N) = crba(model, data, Q.row(t).transpose());
        });
        return out;
      },
      "model"_a, "q"_a, batch_doc(doc).c_str());
}

// kinetic_energy(q, qd) and potential_energy(q) -> float, (T,) for batches
void def_energies(py::module_& m) {
  const char* kinetic_doc = "Kinetic energy T = 1/2 qd^T (M(q) + B_m) qd.";
  const char* potential_doc = "Potential energy U(q) = -sum_i m_i g^T p_ci (zero at the base origin).";
  m.def(
      "kinetic_energy",
      [](const Model& model, Data& data, const Array& q, const Array& qd) {
        check_workspace(model, data);
        const Vector Q = vector_arg(q, "q", model.dof()), QD = vector_arg(qd, "qd", model.dof());
        return kinetic_energy(model, data, Q, QD);
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, kinetic_doc);
  m.def(
      "kinetic_energy_batch",
      [](const Model& model, const Array& q, const Array& qd) {
        const Samples Q = batch_arg(q, "q", model.dof()), QD = batch_arg(qd, "qd", model.dof(), Q.rows());
        py::array_t<double> out = new_array({Q.rows()});
        double* E = out.mutable_data();
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          E[t] = kinetic_energy(model, data, Q.row(t).transpose(), QD.row(t).transpose());
        });
        return out;
      },
      "model"_a, "q"_a, "qd"_a, batch_doc(kinetic_doc).c_str());
  m.def(
      "potential_energy",
      [](const Model& model, Data& data, const Array& q) {
        check_workspace(model, data);
        const Vector Q = vector_arg(q, "q", model.dof());
        return potential_energy(model, data, Q);
      },
      "model"_a, "data"_a, "q"_a, potential_doc);
  m.def(
      "potential_energy_batch",
      [](const Model& model, const Array& q) {
        const Samples Q = batch_arg(q, "q", model.dof());
        py::array_t<double> out = new_array({Q.rows()});
        double* E = out.mutable_data();
        for_each_sample(model, Q.rows(),
                        [&](Data& data, Index t) { E[t] = potential_energy(model, data, Q.row(t).transpose()); });
        return out;
      },
      "model"_a, "q"_a, batch_doc(potential_doc).c_str());
}

}  // namespace

void bind_dynamics(py::module_& m) {
  def_vector_function(m, "rnea", rnea, "q", "qd", "qdd",
                      "Inverse dynamics tau = (M(q) + B_m) qdd + c(q, qd) + g(q) + tau_f(qd) (RNEA), the whole "
                      "model: motors and friction when configured, LuGre friction in its steady state.");
  def_vector_function(m, "gravity_torque", gravity_torque, "q", "Gravity torque g(q).");
  def_vector_function(m, "coriolis", coriolis, "q", "qd", "Coriolis and centrifugal torque c(q, qd).");
  def_vector_function(m, "nonlinear_effects", nonlinear_effects, "q", "qd", "c(q, qd) + g(q), without friction.");
  def_vector_function(m, "aba", aba, "q", "qd", "tau",
                      "Forward dynamics qdd = (M + B_m)^-1 (tau - c - g - tau_f) (ABA; ValueError unless "
                      "model.is_tree).");
  def_vector_function(m, "forward_dynamics", forward_dynamics, "q", "qd", "tau",
                      "Forward dynamics qdd = (M + B_m)^-1 (tau - c - g - tau_f) (CRBA + Cholesky, every model; "
                      "ValueError if M is not positive definite).");
  def_mass_matrix(m);
  def_energies(m);
}

}  // namespace robodyn::python
