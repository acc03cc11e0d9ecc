// Models as bytes: robodyn's binary model format (robodyn/serialization.hpp) seen from Python, and
// pickling through it, so that a model sent to another process (multiprocessing, Dask) is the same
// model bit for bit and a corrupt state raises ValueError. ElasticJoints pickle as their (K, D)
// arrays, rebuilt through the constructor that checks them.
#include <string_view>

#include <pybind11/stl.h>

#include <robodyn/serialization.hpp>

#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

py::bytes model_bytes(const Model& model) { return py::bytes(serialize(model)); }

// The bytes of a Model's pickle state; the dict states of robodyn's earlier pickles are refused
Model model_from_state(const py::object& state) {
  if (!py::isinstance<py::bytes>(state))
    throw std::invalid_argument("Model state: expected the bytes of robodyn's model format, got " +
                                std::string(py::str(py::type::of(state).attr("__name__"))) +
                                " (pickles of robodyn before the binary format do not load: pickle the model again)");
  return deserialize(state.cast<std::string_view>());
}

void bind_model_bytes(py::module_& m) {
  m.def("serialize_model", &model_bytes, "model"_a,
        "The model as bytes of robodyn's binary model format (robodyn::serialize): a magic number, the "
        "format version, then every field, little-endian.");
  m.def("deserialize_model", [](std::string_view data) { return deserialize(data); }, "data"_a,
        "The model of serialize_model's bytes, the same bit for bit. ValueError for any other bytes: another "
        "magic number, an unknown version, truncated or trailing data, or a model the builders would refuse.");
  m.def("save_model", &save_model, "model"_a, "path"_a,
        "Writes serialize_model(model) to the file `path` (replaced if it exists).");
  m.def("load_model", &load_model, "path"_a,
        "The model saved by save_model in the file `path` (ValueError when it cannot be read or is not one).");
}

}  // namespace

void bind_serialization(py::module_& m) {
  bind_model_bytes(m);
  auto model_class = py::reinterpret_borrow<py::class_<Model>>(m.attr("Model"));
  model_class.def(py::pickle(&model_bytes, &model_from_state));
  auto elastic_class = py::reinterpret_borrow<py::class_<ElasticJoints>>(m.attr("ElasticJoints"));
  elastic_class.def(py::pickle(
      [](const ElasticJoints& e) { return py::make_tuple(to_array(e.K, true), to_array(e.D, true)); },
      [](const py::tuple& state) {
        if (state.size() != 2) throw std::invalid_argument("ElasticJoints state: expected (K, D)");
        const Array K = state[0].cast<Array>(), D = state[1].cast<Array>();
        check_array(K, "K", {-1});
        return ElasticJoints(Vector(K.data(), K.shape(0)), vector_arg(D, "D", K.shape(0)));
      }));
}

}  // namespace robodyn::python
