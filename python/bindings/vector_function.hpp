// Algorithms f(model, data, x1, ..., xk) -> (N,), every input of size N (q: nq), bound twice:
// name(model, data, x1, ..., xk) evaluates one sample (N,) in `data`; name_batch(model, x1,
// ..., xk) evaluates every row of (T, N) inputs in one C++ loop with the GIL released.
#pragma once

#include <string>

#include "bindings.hpp"

namespace robodyn::python {

using Algorithm1 = const VectorXd& (*)(const Model&, Data&, const ConstVectorRef&);
using Algorithm2 = const VectorXd& (*)(const Model&, Data&, const ConstVectorRef&, const ConstVectorRef&);
using Algorithm3 = const VectorXd& (*)(const Model&, Data&, const ConstVectorRef&, const ConstVectorRef&,
                                       const ConstVectorRef&);

/// f(x1) -> (N,), inputs named x1.
inline void def_vector_function(py::module_& m, const char* name, Algorithm1 f, const char* x1, const char* doc) {
  m.def(
      name,
      [f, x1](const Model& model, Data& data, const Array& a) {
        check_workspace(model, data);
        return to_array(f(model, data, vector_arg(a, x1, input_size(model, x1))), true);
      },
      py::arg("model"), py::arg("data"), py::arg(x1), doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [f, x1](const Model& model, const Array& a) {
        const int N = model.dof();
        const Samples A = batch_arg(a, x1, input_size(model, x1));
        py::array_t<double> out = new_array({A.rows(), N});  // (T, N) also for q of nq entries
        OutRows y(out.mutable_data(), A.rows(), N);
        for_each_sample(model, A.rows(), [&](Data& data, Index t) { y.row(t) = f(model, data, A.row(t).transpose()); });
        return out;
      },
      py::arg("model"), py::arg(x1), batch_doc(doc).c_str());
}

/// f(x1, x2) -> (N,), inputs named x1, x2.
inline void def_vector_function(py::module_& m, const char* name, Algorithm2 f, const char* x1, const char* x2,
                                const char* doc) {
  m.def(
      name,
      [f, x1, x2](const Model& model, Data& data, const Array& a, const Array& b) {
        check_workspace(model, data);
        const int N = model.dof();
        return to_array(f(model, data, vector_arg(a, x1, input_size(model, x1)), vector_arg(b, x2, N)), true);
      },
      py::arg("model"), py::arg("data"), py::arg(x1), py::arg(x2), doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [f, x1, x2](const Model& model, const Array& a, const Array& b) {
        const int N = model.dof();
        const Samples A = batch_arg(a, x1, input_size(model, x1)), B = batch_arg(b, x2, N, A.rows());
        py::array_t<double> out = new_array({A.rows(), N});
        OutRows y(out.mutable_data(), A.rows(), N);
        for_each_sample(model, A.rows(), [&](Data& data, Index t) {
          y.row(t) = f(model, data, A.row(t).transpose(), B.row(t).transpose());
        });
        return out;
      },
      py::arg("model"), py::arg(x1), py::arg(x2), batch_doc(doc).c_str());
}

/// f(x1, x2, x3) -> (N,), inputs named x1, x2, x3.
inline void def_vector_function(py::module_& m, const char* name, Algorithm3 f, const char* x1, const char* x2,
                                const char* x3, const char* doc) {
  m.def(
      name,
      [f, x1, x2, x3](const Model& model, Data& data, const Array& a, const Array& b, const Array& c) {
        check_workspace(model, data);
        const int N = model.dof();
        return to_array(f(model, data, vector_arg(a, x1, input_size(model, x1)), vector_arg(b, x2, N), vector_arg(c, x3, N)), true);
      },
      py::arg("model"), py::arg("data"), py::arg(x1), py::arg(x2), py::arg(x3), doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [f, x1, x2, x3](const Model& model, const Array& a, const Array& b, const Array& c) {
        const int N = model.dof();
        const Samples A = batch_arg(a, x1, input_size(model, x1)), B = batch_arg(b, x2, N, A.rows()), C = batch_arg(c, x3, N, A.rows());
        py::array_t<double> out = new_array({A.rows(), N});
        OutRows y(out.mutable_data(), A.rows(), N);
        for_each_sample(model, A.rows(), [&](Data& data, Index t) {
          y.row(t) = f(model, data, A.row(t).transpose(), B.row(t).transpose(), C.row(t).transpose());
        });
        return out;
      },
      py::arg("model"), py::arg(x1), py::arg(x2), py::arg(x3), batch_doc(doc).c_str());
}

}  // namespace robodyn::python
