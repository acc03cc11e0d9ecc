// Frame placements (4, 4) and frame Jacobians (6, N), rows [linear; angular], in the base frame.
#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

void def_jacobian(py::module_& m) {
  const char* doc =
      "Jacobian (6, N) of `frame`, rows [linear; angular], in `reference`: the origin's velocity in base axes "
      "(LocalWorldAligned), in the frame's axes (Local), or the body point at the base origin (World).";
  m.def(
      "jacobian",
      [](const Model& model, Data& data, const Array& q, int frame, Reference reference) {
        check_workspace(model, data);
        check_frame(model, frame);
        const Vector Q = vector_arg(q, "q", model.nq());
        return to_array(jacobian(model, data, Q, frame, reference));
      },
      "model"_a, "data"_a, "q"_a, "frame"_a,
      py::arg_v("reference", Reference::LocalWorldAligned, "Reference.LocalWorldAligned"), doc);
  m.def(
      "jacobian_batch",
      [](const Model& model, const Array& q, int frame, Reference reference) {
        check_frame(model, frame);
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq());
        py::array_t<double> out = new_array({Q.rows(), 6, N});
        double* J = out.mutable_data();
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          OutRows(J + t * 6 * N, 6, N) = jacobian(model, data, Q.row(t).transpose(), frame, reference);
        });
        return out;
      },
      "model"_a, "q"_a, "frame"_a, py::arg_v("reference", Reference::LocalWorldAligned, "Reference.LocalWorldAligned"),
      batch_doc(doc).c_str());
}

void def_frame_placement(py::module_& m) {
  const char* doc = "Homogeneous transform (4, 4) of `frame` in the base frame at configuration q.";
  m.def(
      "frame_placement",
      [](const Model& model, Data& data, const Array& q, int frame) {
        check_workspace(model, data);
        check_frame(model, frame);
        const Vector Q = vector_arg(q, "q", model.nq());
        forward_kinematics(model, data, Q);
        return to_array(homogeneous(frame_placement(model, data, frame)));
      },
      "model"_a, "data"_a, "q"_a, "frame"_a, doc);
  m.def(
      "frame_placement_batch",
      [](const Model& model, const Array& q, int frame) {
        check_frame(model, frame);
        const Samples Q = batch_arg(q, "q", model.nq());
        py::array_t<double> out = new_array({Q.rows(), 4, 4});
        double* H = out.mutable_data();
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          forward_kinematics(model, data, Q.row(t).transpose());
          OutRows(H + 16 * t, 4, 4) = homogeneous(frame_placement(model, data, frame));
        });
        return out;
      },
      "model"_a, "q"_a, "frame"_a, batch_doc(doc).c_str());
}

}  // namespace

// The configuration space: neutral, integrate, difference, normalize, dexp_inverse, one sample
// or rows of (T, .) inputs
void def_configuration(py::module_& m) {
  m.def(
      "neutral",
      [](const Model& model) {
        VectorXd q(model.nq());
        neutral(model, q);
        return to_array(q, true);
      },
      "model"_a, "The neutral configuration (nq,).");
  m.def(
      "integrate",
      [](const Model& model, const Array& q, const Array& v) {
        const Samples Q = batch_arg(q, "q", model.nq()), V = batch_arg(v, "v", model.nv(), Q.rows());
        py::array_t<double> out = new_array({Q.rows(), static_cast<Index>(model.nq())});
        OutRows y(out.mutable_data(), Q.rows(), model.nq());
        for (Index t = 0; t < Q.rows(); ++t) {
          VectorXd row(model.nq());
          integrate(model, Q.row(t).transpose(), V.row(t).transpose(), row);
          y.row(t) = row.transpose();
        }
        return out;
      },
      "model"_a, "q"_a, "v"_a, "q (+) v for every row of (T, nq) and (T, nv) inputs: (T, nq).");
  m.def(
      "difference",
      [](const Model& model, const Array& q0, const Array& q1) {
        const Samples A = batch_arg(q0, "q0", model.nq()), B = batch_arg(q1, "q1", model.nq(), A.rows());
        py::array_t<double> out = new_array({A.rows(), static_cast<Index>(model.nv())});
        OutRows y(out.mutable_data(), A.rows(), model.nv());
        for (Index t = 0; t < A.rows(); ++t) {
          VectorXd row(model.nv());
          difference(model, A.row(t).transpose(), B.row(t).transpose(), row);
          y.row(t) = row.transpose();
        }
        return out;
      },
      "model"_a, "q0"_a, "q1"_a, "q1 (-) q0 for every row of (T, nq) inputs: (T, nv).");
  m.def(
      "normalize",
      [](const Model& model, const Array& q) {
        const Samples Q = batch_arg(q, "q", model.nq());
        py::array_t<double> out = new_array({Q.rows(), static_cast<Index>(model.nq())});
        OutRows y(out.mutable_data(), Q.rows(), model.nq());
        for (Index t = 0; t < Q.rows(); ++t) {
          VectorXd row = Q.row(t).transpose();
          normalize(model, row);
          y.row(t) = row.transpose();
        }
        return out;
      },
      "model"_a, "q"_a, "Every row of (T, nq) with unit quaternions and planar (cos, sin): (T, nq).");
  m.def(
      "dexp_inverse",
      [](const Model& model, const Array& theta, const Array& xi) {
        const Vector T = vector_arg(theta, "theta", model.nv()), X = vector_arg(xi, "xi", model.nv());
        VectorXd out(model.nv());
        dexp_inverse(model, T, X, out);
        return to_array(out, true);
      },
      "model"_a, "theta"_a, "xi"_a, "dexp^-1_theta(xi) to third order, joint by joint (nv,).");
}

void bind_kinematics(py::module_& m) {
  def_configuration(m);
  def_jacobian(m);
  def_frame_placement(m);
}

}  // namespace robodyn::python
