// The Coriolis matrix, the derivative of M and the regressor. name(model, data, ...) evaluates one
// sample (N,) in `data`; name_batch(model, ...) evaluates every row of (T, N) inputs.
#include "vector_function.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

using MatrixAlgorithm2 = const MatrixXd& (*)(const Model&, Data&, const ConstVectorRef&, const ConstVectorRef&);

// f(q, qd) -> (N, N), (T, N, N) for batches
void def_matrix_function(py::module_& m, const char* name, MatrixAlgorithm2 f, const char* doc) {
  m.def(
      name,
      [f](const Model& model, Data& data, const Array& q, const Array& qd) {
        check_workspace(model, data);
        const Index N = model.dof();
        return to_array(f(model, data, vector_arg(q, "q", N), vector_arg(qd, "qd", N)));
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [f](const Model& model, const Array& q, const Array& qd) {
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", N), QD = batch_arg(qd, "qd", N, Q.rows());
        py::array_t<double> out = new_array({Q.rows(), N, N});
        double* S = out.mutable_data();
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          OutRows(S + t * N * N, N, N) = f(model, data, Q.row(t).transpose(), QD.row(t).transpose());
        });
        return out;
      },
      "model"_a, "q"_a, "qd"_a, batch_doc(doc).c_str());
}

// regressor(q, qd, qdd) -> (N, 10 nbodies), (T, N, 10 nbodies) for batches
void def_regressor(py::module_& m) {
  const char* doc =
      "The regressor Y(q, qd, qdd), (N, 10 nbodies): rigid-body inverse dynamics = Y @ "
      "inertial_parameters(model); motor inertia and friction are not part of it.";
  m.def(
      "regressor",
      [](const Model& model, Data& data, const Array& q, const Array& qd, const Array& qdd) {
        check_workspace(model, data);
        const Index N = model.dof();
        return to_array(regressor(model, data, vector_arg(q, "q", N), vector_arg(qd, "qd", N), vector_arg(qdd, "qdd", N)));
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, "qdd"_a, doc);
  m.def(
      "regressor_batch",
      [](const Model& model, const Array& q, const Array& qd, const Array& qdd) {
        const Index N = model.dof(), P = 10 * model.nbodies();
        const Samples Q = batch_arg(q, "q", N), QD = batch_arg(qd, "qd", N, Q.rows()),
                      QDD = batch_arg(qdd, "qdd", N, Q.rows());
        py::array_t<double> out = new_array({Q.rows(), N, P});
        double* Y = out.mutable_data();
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          OutRows(Y + t * N * P, N, P) =
              regressor(model, data, Q.row(t).transpose(), QD.row(t).transpose(), QDD.row(t).transpose());
        });
        return out;
      },
      "model"_a, "q"_a, "qd"_a, "qdd"_a, batch_doc(doc).c_str());
}

}  // namespace

void bind_analysis(py::module_& m) {
  def_matrix_function(m, "coriolis_matrix", coriolis_matrix,
                      "The Coriolis matrix S(q, qd) of the Christoffel symbols, (N, N): c = S qd, Mdot - 2 S "
                      "skew-symmetric.");
  def_matrix_function(m, "mass_matrix_derivative", mass_matrix_derivative,
                      "dM/dt along qd, (N, N): Mdot = S + S^T.");
  def_vector_function(m, "coriolis_matrix_times", coriolis_matrix_times, "q", "qd", "qd_r",
                      "S(q, qd) qd_r by the modified Newton-Euler recursion, O(N).");
  def_regressor(m);
  m.def(
      "inertial_parameters", [](const Model& model) { return to_array(inertial_parameters(model), true); }, "model"_a,
      "The 10 inertial parameters per body [m, m c, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz] in the user's body frame, "
      "I about its origin, (10 nbodies,).");
}

}  // namespace robodyn::python
