// NumPy arrays at the binding boundary: checked once (shape, finiteness), then seen by
// Eigen without a copy. Row t of a (T, n) batch is sample t.
#pragma once

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <robodyn/robodyn.hpp>

namespace robodyn::python {

namespace py = pybind11;
using Eigen::Index;

/// Any array-like input as float64, C-contiguous: the NumPy array itself when it already is one
/// (checked by its type, dtype and flags, nothing converted or allocated), a converted copy
/// otherwise (type_caster<Array> below).
class Array : public py::array_t<double, py::array::c_style | py::array::forcecast> {
 public:
  using Base = py::array_t<double, py::array::c_style | py::array::forcecast>;
  using Base::Base;
  Array() : Base(py::handle(), py::object::borrowed_t{}) {}  // empty until loaded (array_t() would allocate)
  Array(Base a) : Base(std::move(a)) {}
};
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vector = Eigen::Map<const Eigen::VectorXd>;
using Samples = Eigen::Map<const RowMatrix>;
using OutRows = Eigen::Map<RowMatrix>;

/// "(2, 3)", "(3,)"; a negative extent reads "T" (any number of samples).
inline std::string shape_string(const Index* shape, std::size_t ndim) {
  std::string s = "(";
  for (std::size_t k = 0; k < ndim; ++k) s += (k ? ", " : "") + (shape[k] < 0 ? "T" : std::to_string(shape[k]));
  return s + (ndim == 1 ? ",)" : ")");
}

/// Throws ValueError naming `name` unless `x` has shape `expected` (a negative extent matches
/// any). Allocates nothing unless it throws.
inline void check_shape(const Array& x, const char* name, std::initializer_list<Index> expected) {
  const Index* shape = x.shape();
  const std::size_t ndim = static_cast<std::size_t>(x.ndim());
  bool match = ndim == expected.size();
  for (std::size_t k = 0; match && k < ndim; ++k) match = expected.begin()[k] < 0 || shape[k] == expected.begin()[k];
  if (!match)
    throw std::invalid_argument(std::string(name) + " has shape " + shape_string(shape, ndim) + ", expected " +
                                shape_string(expected.begin(), expected.size()));
}

/// Throws ValueError naming `name` unless `x` has shape `expected` (a negative extent matches
/// any) and finite entries. Allocates nothing unless it throws.
inline void check_array(const Array& x, const char* name, std::initializer_list<Index> expected) {
  check_shape(x, name, expected);
  const Index* shape = x.shape();
  const std::size_t ndim = static_cast<std::size_t>(x.ndim());
  const double* p = x.data();
  for (Index k = 0; k < x.size(); ++k)
    if (!std::isfinite(p[k])) {
      // the C-order index of entry k
      std::string at;
      for (Index r = k, d = static_cast<Index>(ndim) - 1; d >= 0; r /= shape[d], --d)
        at = std::to_string(r % shape[d]) + (at.empty() ? "" : ", ") + at;
      throw std::invalid_argument(std::string(name) + " must be finite, got " + std::to_string(p[k]) + " at " +
                                  name + "[" + at + "]");
    }
}

/// A checked (n,) input.
inline Vector vector_arg(const Array& x, const char* name, Index n) {
  check_array(x, name, {n});
  return Vector(x.data(), n);
}

/// A checked (T, n) input; T is free (any) for the first input of a batch.
inline Samples batch_arg(const Array& x, const char* name, Index n, Index T = -1) {
  check_array(x, name, {T, n});
  return Samples(x.data(), x.shape(0), n);
}

/// A fixed-size input (a 3-vector, a 3x3 or 4x4 matrix) as an Eigen value.
template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> fixed_arg(const Array& x, const char* name) {
  if (Cols == 1)
    check_array(x, name, {Rows});
  else
    check_array(x, name, {Rows, Cols});
  return Eigen::Map<const Eigen::Matrix<double, Rows, Cols, Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor>>(
      x.data());
}

/// A 4x4 homogeneous transform as a Placement.
inline Placement placement_arg(const Array& x, const char* name) {
  const Eigen::Matrix4d H = fixed_arg<4, 4>(x, name);
  if (H.row(3) != Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0))
    throw std::invalid_argument(std::string(name) + " must be a homogeneous transform with last row [0, 0, 0, 1]");
  return {H.topLeftCorner<3, 3>(), H.topRightCorner<3, 1>()};
}

inline Eigen::Matrix4d homogeneous(const Placement& P) {
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  H.topLeftCorner<3, 3>() = P.R;
  H.topRightCorner<3, 1>() = P.p;
  return H;
}

/// A new C-contiguous float64 array of the given shape: one NumPy call, no shape or stride vectors.
inline py::array_t<double> new_array(const Index* shape, std::size_t ndim) {
  constexpr std::size_t max_ndim = 32;  // NumPy's limit is 32 (1.x) or 64 (2.x)
  if (ndim > max_ndim) throw std::invalid_argument("new_array: more than 32 dimensions");
  Py_intptr_t dims[max_ndim];
  for (std::size_t k = 0; k < ndim; ++k) dims[k] = static_cast<Py_intptr_t>(shape[k]);
  const auto& api = py::detail::npy_api::get();
  PyObject* descr = api.PyArray_DescrFromType_(py::detail::npy_api::NPY_DOUBLE_);  // stolen below
  PyObject* out = api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, static_cast<int>(ndim), dims, nullptr,
                                            nullptr, 0, nullptr);
  if (!out) throw py::error_already_set();
  return py::reinterpret_steal<py::array_t<double>>(out);
}

inline py::array_t<double> new_array(std::initializer_list<Index> shape) {
  return new_array(shape.begin(), shape.size());
}

inline py::array_t<double> new_array(const std::vector<Index>& shape) { return new_array(shape.data(), shape.size()); }

/// A copy of an Eigen vector or matrix as a NumPy array ((n,) for a column vector).
template <typename Derived>
py::array_t<double> to_array(const Eigen::MatrixBase<Derived>& x, bool vector = false) {
  py::array_t<double> out = vector ? new_array({x.size()}) : new_array({x.rows(), x.cols()});
  OutRows(out.mutable_data(), x.rows(), x.cols()) = x;
  return out;
}

/// True for complex input (a complex scalar, array or nested sequence), whose imaginary part a
/// cast to float64 would drop.
inline bool is_complex(py::handle src) {
  if (PyComplex_Check(src.ptr())) return true;
  if (py::isinstance<py::array>(src)) return py::reinterpret_borrow<py::array>(src).dtype().kind() == 'c';
  const py::array discovered = py::array::ensure(src);
  return discovered && discovered.dtype().kind() == 'c';
}

}  // namespace robodyn::python

namespace pybind11::detail {

/// Array arguments: a float64 C-contiguous NumPy array is borrowed as it is (the fast path of
/// single calls); anything else is converted by NumPy, except complex input, refused with
/// ValueError instead of being cast to its real part.
template <>
class type_caster<robodyn::python::Array> {
 public:
  bool load(handle src, bool convert) {
    using robodyn::python::Array;
    if (Array::check_(src)) {
      value = reinterpret_borrow<Array>(src);
      return true;
    }
    if (robodyn::python::is_complex(src))
      throw value_error("complex input where real numbers are expected (the imaginary part would be lost): "
                        "pass its real part explicitly");
    if (!convert) return false;
    value = Array::ensure(src);
    return static_cast<bool>(value);
  }

  static handle cast(const handle& src, return_value_policy /* policy */, handle /* parent */) {
    return src.inc_ref();
  }

  PYBIND11_TYPE_CASTER(robodyn::python::Array, handle_type_name<robodyn::python::Array::Base>::name);
};

}  // namespace pybind11::detail
