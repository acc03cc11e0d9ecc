// The centre of mass and the centroidal momentum, base coordinates, rows [linear; angular]: name(model,
// data, q[, qd]) evaluates one sample in `data`; name_batch(model, q[, qd]) every row of (T, N) inputs,
// result t at entry t of a (T, ...) array.
#include <robodyn/centroidal.hpp>

#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

template <typename Result>
using OfQ = const Result& (*)(const Model&, Data&, const ConstVectorRef&);
template <typename Result>
using OfState = const Result& (*)(const Model&, Data&, const ConstVectorRef&, const ConstVectorRef&);

// the shape of a result (rows, N) or, for a vector, (rows,); of T of them with T >= 0
template <typename Result>
std::vector<Index> result_shape(const Model& model, Index T = -1) {
  std::vector<Index> shape;
  if (T >= 0) shape.push_back(T);
  shape.push_back(Result::RowsAtCompileTime);
  if (Result::ColsAtCompileTime != 1) shape.push_back(model.dof());
  return shape;
}

// result t of a batch into `out`, laid out as result_shape
template <typename Result>
void write_sample(py::array_t<double>& out, Index t, const Result& x) {
  OutRows(out.mutable_data() + t * x.size(), x.rows(), x.cols()) = x;
}

// f(q)
template <typename Result>
void def_of_q(py::module_& m, const char* name, OfQ<Result> f, const char* doc) {
  m.def(
      name,
      [f](const Model& model, Data& data, const Array& q) {
        check_workspace(model, data);
        return to_array(f(model, data, vector_arg(q, "q", model.nq())), Result::ColsAtCompileTime == 1);
      },
      "model"_a, "data"_a, "q"_a, doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [f](const Model& model, const Array& q) {
        const Samples Q = batch_arg(q, "q", model.nq());
        py::array_t<double> out = new_array(result_shape<Result>(model, Q.rows()));
        for_each_sample(model, Q.rows(),
                        [&](Data& data, Index t) { write_sample(out, t, f(model, data, Q.row(t).transpose())); });
        return out;
      },
      "model"_a, "q"_a, batch_doc(doc).c_str());
}

// f(q, qd)
template <typename Result>
void def_of_state(py::module_& m, const char* name, OfState<Result> f, const char* doc) {
  m.def(
      name,
      [f](const Model& model, Data& data, const Array& q, const Array& qd) {
        check_workspace(model, data);
        const Index N = model.dof();
        return to_array(f(model, data, vector_arg(q, "q", model.nq()), vector_arg(qd, "qd", N)), Result::ColsAtCompileTime == 1);
      },
      "model"_a, "data"_a, "q"_a, "qd"_a, doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [f](const Model& model, const Array& q, const Array& qd) {
        const Index N = model.dof();
        const Samples Q = batch_arg(q, "q", model.nq()), QD = batch_arg(qd, "qd", N, Q.rows());
        py::array_t<double> out = new_array(result_shape<Result>(model, Q.rows()));
        for_each_sample(model, Q.rows(), [&](Data& data, Index t) {
          write_sample(out, t, f(model, data, Q.row(t).transpose(), QD.row(t).transpose()));
        });
        return out;
      },
      "model"_a, "q"_a, "qd"_a, batch_doc(doc).c_str());
}

}  // namespace

void bind_centroidal(py::module_& m) {
  def_of_q<Vector3d>(m, "center_of_mass", center_of_mass, "The centre of mass p_G (3,) of the bodies, base coordinates.");
  def_of_state<Vector3d>(m, "com_velocity", com_velocity, "The velocity of the centre of mass pdot_G = J_G qd (3,).");
  def_of_q<Matrix3Xd>(m, "com_jacobian", com_jacobian, "The centre-of-mass Jacobian J_G (3, N): pdot_G = J_G qd.");
  def_of_q<Matrix6Xd>(m, "centroidal_momentum_matrix", centroidal_momentum_matrix,
                      "The centroidal momentum matrix A_G (6, N): h_G = A_G qd, rows [linear; angular], the angular "
                      "momentum about the centre of mass, base axes.");
  def_of_state<Vector6d>(m, "centroidal_momentum", centroidal_momentum,
                         "The centroidal momentum h_G = A_G qd (6,), rows [linear; angular].");
  def_of_state<Vector6d>(m, "centroidal_momentum_bias", centroidal_momentum_bias,
                         "Adot_G qd (6,): the rate of the centroidal momentum at qdd = 0, so that hdot_G = A_G qdd + "
                         "Adot_G qd.");
}

}  // namespace robodyn::python
