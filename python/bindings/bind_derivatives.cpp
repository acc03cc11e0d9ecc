// Derivatives of the dynamics and the linearization (derivatives.hpp). name(model, data, ...)
// evaluates one sample (N,) in `data` and returns its matrices; name_batch(model, ...) evaluates
// every row of (T, N) inputs and returns (T, rows, cols) arrays.
#include <tuple>
#include <utility>
#include <vector>

#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

/// The (T, rows, cols) result arrays of a batch, one per matrix a sample yields.
class BatchResults {
 public:
  BatchResults(Index T, std::initializer_list<std::pair<Index, Index>> shapes) {
    for (const auto& [rows, cols] : shapes) {
      arrays_.push_back(new_array({T, rows, cols}));
      out_.push_back({arrays_.back().mutable_data(), rows, cols});
    }
  }

  /// Copies sample t's matrices, in the order of the shapes (no Python object touched: GIL-free).
  void store(Index t, std::initializer_list<const MatrixXd*> matrices) const {
    std::size_t k = 0;
    for (const MatrixXd* m : matrices) {
      const Out& o = out_[k++];
      OutRows(o.data + t * o.rows * o.cols, o.rows, o.cols) = *m;
    }
  }

  py::array_t<double> array(std::size_t k) const { return arrays_[k]; }

 private:
  struct Out {
    double* data;
    Index rows, cols;
  };
  std::vector<py::array_t<double>> arrays_;
  std::vector<Out> out_;
};

void def_rnea_derivatives(py::module_& m) {
  const char* doc =
      "(dtau_dq, dtau_dqd), (N, N) each, of the inverse dynamics tau = rnea(q, qd, qdd): the whole model "
      "(coordinate map, motors, friction slopes), analytic (Carpentier & Mansard recursion), O(N^2).";
  m.def(
      "rnea_derivatives",
      [](const Model& model, Data& data, const Array& q, const Array& qd, const Array& qdd) {
        check_workspace(model, data);
        const Index N = model.dof();
        const auto d = rnea_derivatives(model, data, vector_arg(q, "q", model.nq()), vector_arg(qd, "qd", N),
                                        vector_arg(qdd, "qdd", N));
        return py::make_tuple(to_array(d.dtau_dq), to_array(d.dtau_dqd));
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, "qdd"_a, doc);
  m.def(
      "rnea_derivatives_batch",
      [](const Model& model, const Array& q, const Array& qd, const Array& qdd) {
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows()),
                      QDD = batch_arg(qdd, "qdd", N, Q.rows());
        const BatchResults out(Q.rows(), {{N, N}, {N, N}});
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          const auto d = rnea_derivatives(model, data, Q.row(t).transpose(), QD.row(t).transpose(),
                                          QDD.row(t).transpose());
          out.store(t, {&d.dtau_dq, &d.dtau_dqd});
        });
        return std::make_tuple(out.array(0), out.array(1));
      },
      "model"_a, "q"_a, "qd"_a, "qdd"_a, batch_doc(doc).c_str());
}

void def_gravity_jacobian(py::module_& m) {
  const char* doc = "G(q) = dg/dq, (N, N): the gravity Jacobian, analytic, O(N^2).";
  m.def(
      "gravity_jacobian",
      [](const Model& model, Data& data, const Array& q) {
        check_workspace(model, data);
        return to_array(gravity_jacobian(model, data, vector_arg(q, "q", model.nq())));
      },
      "model"_a, "data"_a, "q"_a, doc);
  m.def(
      "gravity_jacobian_batch",
      [](const Model& model, const Array& q) {
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq());
        const BatchResults out(Q.rows(), {{N, N}});
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          out.store(t, {&gravity_jacobian(model, data, Q.row(t).transpose())});
        });
        return out.array(0);
      },
      "model"_a, "q"_a, batch_doc(doc).c_str());
}

void def_coriolis_derivatives(py::module_& m) {
  const char* doc =
      "(dc_dq, dc_dqd), (N, N) each, of the Coriolis and centrifugal vector c(q, qd) (rigid-body terms; "
      "dc_dq is C1 of the linearization in docs/math.md §4.3).";
  m.def(
      "coriolis_derivatives",
      [](const Model& model, Data& data, const Array& q, const Array& qd) {
        check_workspace(model, data);
        const Index N = model.dof();
        const auto d = coriolis_derivatives(model, data, vector_arg(q, "q", model.nq()), vector_arg(qd, "qd", N));
        return py::make_tuple(to_array(d.dtau_dq), to_array(d.dtau_dqd));
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, doc);
  m.def(
      "coriolis_derivatives_batch",
      [](const Model& model, const Array& q, const Array& qd) {
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows());
        const BatchResults out(Q.rows(), {{N, N}, {N, N}});
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          const auto d = coriolis_derivatives(model, data, Q.row(t).transpose(), QD.row(t).transpose());
          out.store(t, {&d.dtau_dq, &d.dtau_dqd});
        });
        return std::make_tuple(out.array(0), out.array(1));
      },
      "model"_a, "q"_a, "qd"_a, batch_doc(doc).c_str());
}

void def_forward_dynamics_derivatives(py::module_& m) {
  const char* doc =
      "(dqdd_dq, dqdd_dqd, dqdd_dtau), (N, N) each, of qdd = forward_dynamics(q, qd, tau): -M^-1 dtau_dq, "
      "-M^-1 dtau_dqd and M^-1 at that qdd (ValueError if M is not positive definite).";
  m.def(
      "forward_dynamics_derivatives",
      [](const Model& model, Data& data, const Array& q, const Array& qd, const Array& tau) {
        check_workspace(model, data);
        const Index N = model.dof();
        const auto d = forward_dynamics_derivatives(model, data, vector_arg(q, "q", model.nq()), vector_arg(qd, "qd", N),
                                                    vector_arg(tau, "tau", N));
        return py::make_tuple(to_array(d.dqdd_dq), to_array(d.dqdd_dqd), to_array(d.dqdd_dtau));
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, "tau"_a, doc);
  m.def(
      "forward_dynamics_derivatives_batch",
      [](const Model& model, const Array& q, const Array& qd, const Array& tau) {
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows()),
                      TAU = batch_arg(tau, "tau", N, Q.rows());
        const BatchResults out(Q.rows(), {{N, N}, {N, N}, {N, N}});
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          const auto d = forward_dynamics_derivatives(model, data, Q.row(t).transpose(), QD.row(t).transpose(),
                                                      TAU.row(t).transpose());
          out.store(t, {&d.dqdd_dq, &d.dqdd_dqd, &d.dqdd_dtau});
        });
        return std::make_tuple(out.array(0), out.array(1), out.array(2));
      },
      "model"_a, "q"_a, "qd"_a, "tau"_a, batch_doc(doc).c_str());
}

void def_linearize(py::module_& m) {
  const char* doc =
      "(A, B), (2N, 2N) and (2N, N): the state equation of x = [q, qd] linearized along (q, qd, qdd), "
      "A = [[0, I], [-M^-1 D, -M^-1 C2]], B = [[0], [M^-1]] with D = dtau/dq, C2 = dtau/dqd (docs/math.md §4.3).";
  m.def(
      "linearize",
      [](const Model& model, Data& data, const Array& q, const Array& qd, const Array& qdd) {
        check_workspace(model, data);
        const Index N = model.dof();
        const auto lin =
            linearize(model, data, vector_arg(q, "q", model.nq()), vector_arg(qd, "qd", N), vector_arg(qdd, "qdd", N));
        return py::make_tuple(to_array(lin.A), to_array(lin.B));
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, "qdd"_a, doc);
  m.def(
      "linearize_batch",
      [](const Model& model, const Array& q, const Array& qd, const Array& qdd) {
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows()),
                      QDD = batch_arg(qdd, "qdd", N, Q.rows());
        const BatchResults out(Q.rows(), {{2 * N, 2 * N}, {2 * N, N}});
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          const auto lin = linearize(model, data, Q.row(t).transpose(), QD.row(t).transpose(), QDD.row(t).transpose());
          out.store(t, {&lin.A, &lin.B});
        });
        return std::make_tuple(out.array(0), out.array(1));
      },
      "model"_a, "q"_a, "qd"_a, "qdd"_a, batch_doc(doc).c_str());
}

}  // namespace

void bind_derivatives(py::module_& m) {
  def_rnea_derivatives(m);
  def_gravity_jacobian(m);
  def_coriolis_derivatives(m);
  def_forward_dynamics_derivatives(m);
  def_linearize(m);
}

}  // namespace robodyn::python
