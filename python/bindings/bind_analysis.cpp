// The Coriolis matrix, the derivative of M, the regressor, its derivatives and its parameters.
// name(model, data, ...) evaluates one sample (N,) in `data`; name_batch(model, ...) evaluates
// every row of (T, N) inputs.
#include <pybind11/stl.h>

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
        return to_array(f(model, data, vector_arg(q, "q", model.nq()), vector_arg(qd, "qd", N)));
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [f](const Model& model, const Array& q, const Array& qd) {
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows());
        py::array_t<double> out = new_array({Q.rows(), N, N});
        double* S = out.mutable_data();
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          OutRows(S + t * N * N, N, N) = f(model, data, Q.row(t).transpose(), QD.row(t).transpose());
        });
        return out;
      },
      "model"_a, "q"_a, "qd"_a, batch_doc(doc).c_str());
}

// RegressorColumns(viscous, coulomb, offset, motors)
void def_regressor_columns(py::module_& m) {
  py::class_<RegressorColumns>(m, "RegressorColumns",
                               "The regressor's columns after the bodies': viscous, Coulomb and offset friction "
                               "(N each), then one per motor.")
      .def(py::init([](bool viscous, bool coulomb, bool offset, bool motors) {
             return RegressorColumns{viscous, coulomb, offset, motors};
           }),
           "viscous"_a = false, "coulomb"_a = false, "offset"_a = false, "motors"_a = false)
      .def_readwrite("viscous", &RegressorColumns::viscous)
      .def_readwrite("coulomb", &RegressorColumns::coulomb)
      .def_readwrite("offset", &RegressorColumns::offset)
      .def_readwrite("motors", &RegressorColumns::motors);
}

// regressor(q, qd, qdd, columns) -> (N, P), (T, N, P) for batches
void def_regressor(py::module_& m) {
  const char* doc =
      "The regressor Y(q, qd, qdd), (N, P): inverse dynamics = Y @ dynamic_parameters(model, columns); "
      "the bodies' 10 nbodies columns (rigid-body terms), then the friction and motor columns of `columns`.";
  m.def(
      "regressor",
      [](const Model& model, Data& data, const Array& q, const Array& qd, const Array& qdd,
         const RegressorColumns& columns) {
        check_workspace(model, data);
        const Index N = model.dof();
        return to_array(regressor(model, data, vector_arg(q, "q", model.nq()), vector_arg(qd, "qd", N),
                                  vector_arg(qdd, "qdd", N), columns));
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, "qdd"_a, py::arg_v("columns", RegressorColumns{}, "RegressorColumns()"), doc);
  m.def(
      "regressor_batch",
      [](const Model& model, const Array& q, const Array& qd, const Array& qdd, const RegressorColumns& columns) {
        const Index N = model.dof(), P = parameter_count(model, columns);
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows()),
                      QDD = batch_arg(qdd, "qdd", N, Q.rows());
        py::array_t<double> out = new_array({Q.rows(), N, P});
        double* Y = out.mutable_data();
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          OutRows(Y + t * N * P, N, P) =
              regressor(model, data, Q.row(t).transpose(), QD.row(t).transpose(), QDD.row(t).transpose(), columns);
        });
        return out;
      },
      "model"_a, "q"_a, "qd"_a, "qdd"_a, py::arg_v("columns", RegressorColumns{}, "RegressorColumns()"), batch_doc(doc).c_str());
}

// regressor_derivatives(q, qd, qdd, columns) -> 3 x (N, P, N), 3 x (T, N, P, N) for batches
void def_regressor_derivatives(py::module_& m) {
  const char* doc =
      "(dY_dq, dY_dqd, dY_dqdd), (N, P, N) each, of regressor(model, data, q, qd, qdd, columns): "
      "dY[:, j, k] = d Y[:, j] / d x_k.";
  // sample t's three N x (P N) matrices into the (N, P, N) blocks at offset t N P N of `out`
  const auto store = [](const RegressorDerivatives& d, double* const* out, Index t, Index N, Index P) {
    const MatrixXd* parts[3] = {&d.dY_dq, &d.dY_dqd, &d.dY_dqdd};
    for (int k = 0; k < 3; ++k) OutRows(out[k] + t * N * P * N, N, P * N) = *parts[k];
  };
  m.def(
      "regressor_derivatives",
      [store](const Model& model, Data& data, const Array& q, const Array& qd, const Array& qdd,
              const RegressorColumns& columns) {
        check_workspace(model, data);
        const Index N = model.dof(), P = parameter_count(model, columns);
        const RegressorDerivatives d = regressor_derivatives(
            model, data, vector_arg(q, "q", model.nq()), vector_arg(qd, "qd", N), vector_arg(qdd, "qdd", N), columns);
        py::array_t<double> arrays[3] = {new_array({N, P, N}), new_array({N, P, N}), new_array({N, P, N})};
        double* out[3] = {arrays[0].mutable_data(), arrays[1].mutable_data(), arrays[2].mutable_data()};
        store(d, out, 0, N, P);
        return py::make_tuple(arrays[0], arrays[1], arrays[2]);
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, "qdd"_a, py::arg_v("columns", RegressorColumns{}, "RegressorColumns()"), doc);
  m.def(
      "regressor_derivatives_batch",
      [store](const Model& model, const Array& q, const Array& qd, const Array& qdd, const RegressorColumns& columns) {
        const Index N = model.dof(), P = parameter_count(model, columns);
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows()),
                      QDD = batch_arg(qdd, "qdd", N, Q.rows());
        const Index T = Q.rows();
        py::array_t<double> arrays[3] = {new_array({T, N, P, N}), new_array({T, N, P, N}), new_array({T, N, P, N})};
        double* out[3] = {arrays[0].mutable_data(), arrays[1].mutable_data(), arrays[2].mutable_data()};
        for_each_sample(model, T, [&](Data& data, Index t) {
          store(regressor_derivatives(model, data, Q.row(t).transpose(), QD.row(t).transpose(),
                                      QDD.row(t).transpose(), columns),
                out, t, N, P);
        });
        return py::make_tuple(arrays[0], arrays[1], arrays[2]);
      },
      "model"_a, "q"_a, "qd"_a, "qdd"_a, py::arg_v("columns", RegressorColumns{}, "RegressorColumns()"), batch_doc(doc).c_str());
}

// the parameter vector: its size, names and the model's values, and setting them
void def_parameters(py::module_& m) {
  m.def("motor_count", &motor_count, "model"_a,
        "The motors the regressor counts: the rows of Gamma, N without motors.");
  m.def("parameter_count", &parameter_count, "model"_a, py::arg_v("columns", RegressorColumns{}, "RegressorColumns()"),
        "P, the number of dynamic parameters of the regressor with `columns`.");
  m.def("parameter_names", &parameter_names, "model"_a, py::arg_v("columns", RegressorColumns{}, "RegressorColumns()"),
        "The names of the P dynamic parameters (m_<body>, ..., fv_<coordinate>, ..., Im_<motor>).");
  m.def(
      "dynamic_parameters",
      [](const Model& model, const RegressorColumns& columns) {
        return to_array(dynamic_parameters(model, columns), true);
      },
      "model"_a, py::arg_v("columns", RegressorColumns{}, "RegressorColumns()"),
      "The model's own P dynamic parameters: inertial_parameters, F_V, F_C, tau_off, I_m.");
  m.def(
      "set_dynamic_parameters",
      [](Model& model, const Array& pi, const RegressorColumns& columns, bool strict) {
        const Vector p = vector_arg(pi, "pi", parameter_count(model, columns));
        return set_dynamic_parameters(model, p, columns, strict ? InertiaCheck::Physical : InertiaCheck::Finite);
      },
      "model"_a, "pi"_a, py::arg_v("columns", RegressorColumns{}, "RegressorColumns()"), "strict"_a = false,
      "Sets the P dynamic parameters (bodies, friction levels, rotor inertias), everything validated before the "
      "model changes; returns the descriptions of the bodies that are not physically consistent (strict: "
      "ValueError instead).");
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
  def_regressor_columns(m);
  def_regressor(m);
  def_regressor_derivatives(m);
  def_parameters(m);
  m.def(
      "inertial_parameters", [](const Model& model) { return to_array(inertial_parameters(model), true); }, "model"_a,
      "The 10 inertial parameters per body [m, m c, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz] in the user's body frame, "
      "I about its origin, (10 nbodies,).");
}

}  // namespace robodyn::python
