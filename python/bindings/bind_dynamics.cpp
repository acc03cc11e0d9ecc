// The rigid-body dynamics terms M(q) qdd + c(q, qd) + g(q) = tau and the energies.
// name(model, data, ...) evaluates one sample (N,) in `data`; name_batch(model, ...) evaluates
// every row of (T, N) inputs.
#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

using Algorithm1 = const VectorXd& (*)(const Model&, Data&, const ConstVectorRef&);
using Algorithm2 = const VectorXd& (*)(const Model&, Data&, const ConstVectorRef&, const ConstVectorRef&);
using Algorithm3 = const VectorXd& (*)(const Model&, Data&, const ConstVectorRef&, const ConstVectorRef&,
                                       const ConstVectorRef&);

// f(q) -> (N,): `name` and `name_batch`
void def_vector_function(py::module_& m, const char* name, Algorithm1 f, const char* doc) {
  m.def(
      name,
      [f](const Model& model, Data& data, const Array& q) {
        check_workspace(model, data);
        const Vector Q = vector_arg(q, "q", model.dof());
        return to_array(f(model, data, Q), true);
      },
      "model"_a, "data"_a, "q"_a, doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [f](const Model& model, const Array& q) {
        const Samples Q = batch_arg(q, "q", model.dof());
        py::array_t<double> out = new_array({Q.rows(), Q.cols()});
        OutRows y(out.mutable_data(), Q.rows(), Q.cols());
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) { y.row(t) = f(model, data, Q.row(t).transpose()); });
        return out;
      },
      "model"_a, "q"_a, batch_doc(doc).c_str());
}

// f(q, x) -> (N,) with x named `x_name`
void def_vector_function(py::module_& m, const char* name, Algorithm2 f, const char* x_name, const char* doc) {
  m.def(
      name,
      [f, x_name](const Model& model, Data& data, const Array& q, const Array& x) {
        check_workspace(model, data);
        const Vector Q = vector_arg(q, "q", model.dof()), X = vector_arg(x, x_name, model.dof());
        return to_array(f(model, data, Q, X), true);
      },
      "model"_a, "data"_a, "q"_a, py::arg(x_name), doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [f, x_name](const Model& model, const Array& q, const Array& x) {
        const Samples Q = batch_arg(q, "q", model.dof()), X = batch_arg(x, x_name, model.dof(), Q.rows());
        py::array_t<double> out = new_array({Q.rows(), Q.cols()});
        OutRows y(out.mutable_data(), Q.rows(), Q.cols());
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          y.row(t) = f(model, data, Q.row(t).transpose(), X.row(t).transpose());
        });
        return out;
      },
      "model"_a, "q"_a, py::arg(x_name), batch_doc(doc).c_str());
}

// f(q, qd, x) -> (N,) with x named `x_name`
void def_vector_function(py::module_& m, const char* name, Algorithm3 f, const char* x_name, const char* doc) {
  m.def(
      name,
      [f, x_name](const Model& model, Data& data, const Array& q, const Array& qd, const Array& x) {
        check_workspace(model, data);
        const int N = model.dof();
        const Vector Q = vector_arg(q, "q", N), QD = vector_arg(qd, "qd", N), X = vector_arg(x, x_name, N);
        return to_array(f(model, data, Q, QD, X), true);
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, py::arg(x_name), doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [f, x_name](const Model& model, const Array& q, const Array& qd, const Array& x) {
        const int N = model.dof();
        const Samples Q = batch_arg(q, "q", N), QD = batch_arg(qd, "qd", N, Q.rows()),
                      X = batch_arg(x, x_name, N, Q.rows());
        py::array_t<double> out = new_array({Q.rows(), N});
        OutRows y(out.mutable_data(), Q.rows(), N);
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          y.row(t) = f(model, data, Q.row(t).transpose(), QD.row(t).transpose(), X.row(t).transpose());
        });
        return out;
      },
      "model"_a, "q"_a, "qd"_a, py::arg(x_name), batch_doc(doc).c_str());
}

void def_mass_matrix(py::module_& m) {
  const char* doc = "The joint-space inertia matrix M(q), (N, N), symmetric.";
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
  const char* kinetic_doc = "Kinetic energy T = 1/2 qd^T M(q) qd.";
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
  def_vector_function(m, "rnea", rnea, "qdd", "Inverse dynamics tau = M(q) qdd + c(q, qd) + g(q) (RNEA).");
  def_vector_function(m, "gravity_torque", gravity_torque, "Gravity torque g(q).");
  def_vector_function(m, "coriolis", coriolis, "qd", "Coriolis and centrifugal torque c(q, qd).");
  def_vector_function(m, "nonlinear_effects", nonlinear_effects, "qd", "c(q, qd) + g(q).");
  def_vector_function(m, "aba", aba, "tau", "Forward dynamics qdd = M^-1 (tau - c - g) (ABA).");
  def_vector_function(m, "forward_dynamics", forward_dynamics, "tau",
                      "Forward dynamics qdd = M^-1 (tau - c - g) (CRBA + Cholesky; ValueError if M is not "
                      "positive definite).");
  def_mass_matrix(m);
  def_energies(m);
}

}  // namespace robodyn::python
