// The time derivative of frame Jacobians: Jdot qd (6,) and Jdot (6, N) of a frame origin, rows
// [linear; angular], base coordinates; single samples and (T, N) batches.
#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

void def_jdot_qd(py::module_& m) {
  const char* doc =
      "Jdot(q, qd) qd (6,) of the origin of `frame`: its classical acceleration [a; alpha] at qdd = 0, base "
      "coordinates, so that [a; alpha] = J qdd + Jdot qd.";
  m.def(
      "jdot_qd",
      [](const Model& model, Data& data, const Array& q, const Array& qd, int frame) {
        check_workspace(model, data);
        check_frame(model, frame);
        const Index N = model.dof();
        return to_array(jdot_qd(model, data, vector_arg(q, "q", model.nq()), vector_arg(qd, "qd", N), frame), true);
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, "frame"_a, doc);
  m.def(
      "jdot_qd_batch",
      [](const Model& model, const Array& q, const Array& qd, int frame) {
        check_frame(model, frame);
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows());
        py::array_t<double> out = new_array({Q.rows(), 6});
        OutRows a(out.mutable_data(), Q.rows(), 6);
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          a.row(t) = jdot_qd(model, data, Q.row(t).transpose(), QD.row(t).transpose(), frame).transpose();
        });
        return out;
      },
      "model"_a, "q"_a, "qd"_a, "frame"_a, batch_doc(doc).c_str());
}

void def_jacobian_derivative(py::module_& m) {
  const char* doc = "Jdot(q, qd) (6, N): the time derivative along qd of the Jacobian of the origin of `frame`.";
  m.def(
      "jacobian_derivative",
      [](const Model& model, Data& data, const Array& q, const Array& qd, int frame) {
        check_workspace(model, data);
        check_frame(model, frame);
        const Index N = model.dof();
        return to_array(jacobian_derivative(model, data, vector_arg(q, "q", model.nq()), vector_arg(qd, "qd", N), frame));
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, "frame"_a, doc);
  m.def(
      "jacobian_derivative_batch",
      [](const Model& model, const Array& q, const Array& qd, int frame) {
        check_frame(model, frame);
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows());
        py::array_t<double> out = new_array({Q.rows(), 6, N});
        double* Jdot = out.mutable_data();
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          OutRows(Jdot + t * 6 * N, 6, N) =
              jacobian_derivative(model, data, Q.row(t).transpose(), QD.row(t).transpose(), frame);
        });
        return out;
      },
      "model"_a, "q"_a, "qd"_a, "frame"_a, batch_doc(doc).c_str());
}

}  // namespace

void bind_task_space(py::module_& m) {
  def_jdot_qd(m);
  def_jacobian_derivative(m);
}

}  // namespace robodyn::python
