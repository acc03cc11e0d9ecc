// The dynamics terms (M(q) + B_m) qdd + c(q, qd) + g(q) + tau_f(qd) = tau and the energies.
// name(model, data, ...) evaluates one sample (N,) in `data`; name_batch(model, ...) evaluates
// every row of (T, N) inputs.
#include <vector>

#include <pybind11/stl.h>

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
        const Vector Q = vector_arg(q, "q", model.nq());
        return to_array(crba(model, data, Q));
      },
      "model"_a, "data"_a, "q"_a, doc);
  m.def(
      "crba_batch",
      [](const Model& model, const Array& q) {
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq());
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
        const Vector Q = vector_arg(q, "q", model.nq()), QD = vector_arg(qd, "qd", model.dof());
        return kinetic_energy(model, data, Q, QD);
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, kinetic_doc);
  m.def(
      "kinetic_energy_batch",
      [](const Model& model, const Array& q, const Array& qd) {
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", model.dof(), Q.rows());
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
        const Vector Q = vector_arg(q, "q", model.nq());
        return potential_energy(model, data, Q);
      },
      "model"_a, "data"_a, "q"_a, potential_doc);
  m.def(
      "potential_energy_batch",
      [](const Model& model, const Array& q) {
        const Samples Q = batch_arg(q, "q", model.nq());
        py::array_t<double> out = new_array({Q.rows()});
        double* E = out.mutable_data();
        for_each_sample(model, Q.rows(),
                        [&](Data& data, Index t) { E[t] = potential_energy(model, data, Q.row(t).transpose()); });
        return out;
      },
      "model"_a, "q"_a, batch_doc(potential_doc).c_str());
}

using ForcedAlgorithm = const VectorXd& (*)(const Model&, Data&, const ConstVectorRef&, const ConstVectorRef&,
                                            const ConstVectorRef&, const ExternalForces&);

// A workspace with the list of external wrenches of its samples
struct ForcedData : Data {
  explicit ForcedData(const Model& model) : Data(model) {}
  ExternalForces fext;
};

// fext: the wrenches of rows W (K x 6, [force; torque]) on `frames`, all in `reference`
const ExternalForces& wrenches(ExternalForces& fext, const std::vector<int>& frames, Reference reference,
                               const double* W) {
  fext.resize(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k)
    fext[k] = ExternalForce{frames[k], reference, Eigen::Map<const Vector6d>(W + 6 * k)};
  return fext;
}

// name_fext(model, data, x1, x2, x3, frames, wrenches (K, 6), reference) -> (N,) and
// name_fext_batch(model, X1, X2, X3, frames, wrenches (T, K, 6), reference) -> (T, N): f with external wrenches
void def_forced_function(py::module_& m, const std::string& name, ForcedAlgorithm f, const char* x1, const char* x2,
                         const char* x3, const char* doc) {
  m.def(
      (name + "_fext").c_str(),
      [f, x1, x2, x3](const Model& model, Data& data, const Array& a, const Array& b, const Array& c,
                      const std::vector<int>& frames, const Array& W, Reference reference) {
        check_workspace(model, data);
        const Index N = model.dof(), K = static_cast<Index>(frames.size());
        for (int frame : frames) check_frame(model, frame);
        check_array(W, "f_ext", {K, 6});
        ExternalForces fext;
        return to_array(f(model, data, vector_arg(a, x1, input_size(model, x1)), vector_arg(b, x2, N), vector_arg(c, x3, N),
                          wrenches(fext, frames, reference, W.data())),
                        true);
      },
      py::arg("model"), py::arg("data"), py::arg(x1), py::arg(x2), py::arg(x3), py::arg("frames"),
      py::arg("wrenches"), py::arg("reference"), doc);
  m.def(
      (name + "_fext_batch").c_str(),
      [f, x1, x2, x3](const Model& model, const Array& a, const Array& b, const Array& c,
                      const std::vector<int>& frames, const Array& W, Reference reference) {
        const Index N = model.dof(), K = static_cast<Index>(frames.size());
        const Samples A = batch_arg(a, x1, input_size(model, x1)), B = batch_arg(b, x2, N, A.rows()), C = batch_arg(c, x3, N, A.rows());
        for (int frame : frames) check_frame(model, frame);
        check_array(W, "f_ext", {A.rows(), K, 6});
        py::array_t<double> out = new_array({A.rows(), N});
        OutRows y(out.mutable_data(), A.rows(), N);
        for_each_sample<ForcedData>(model, A.rows(), [&](ForcedData& data, Index t) {
          y.row(t) = f(model, data, A.row(t).transpose(), B.row(t).transpose(), C.row(t).transpose(),
                       wrenches(data.fext, frames, reference, W.data() + 6 * K * t));
        });
        return out;
      },
      py::arg("model"), py::arg(x1), py::arg(x2), py::arg(x3), py::arg("frames"), py::arg("wrenches"),
      py::arg("reference"), batch_doc(doc).c_str());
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
  const char* wrench_doc =
      " The wrenches [force; torque] (K, 6) act on `frames` (K), all in `reference` (docs/math.md, 'External "
      "forces').";
  def_forced_function(m, "rnea", rnea, "q", "qd", "qdd",
                      (std::string("Inverse dynamics with external wrenches: tau = rnea(q, qd, qdd) - sum_k J_k^T "
                                   "f_k.") + wrench_doc).c_str());
  def_forced_function(m, "aba", aba, "q", "qd", "tau",
                      (std::string("Forward dynamics with external wrenches (ABA): qdd = (M + B_m)^-1 (tau - c - g "
                                   "- tau_f + sum_k J_k^T f_k).") + wrench_doc).c_str());
  def_forced_function(m, "forward_dynamics", forward_dynamics, "q", "qd", "tau",
                      (std::string("Forward dynamics with external wrenches (CRBA + Cholesky): qdd = (M + B_m)^-1 "
                                   "(tau - c - g - tau_f + sum_k J_k^T f_k).") + wrench_doc).c_str());
  def_mass_matrix(m);
  def_energies(m);
}

}  // namespace robodyn::python
