// Models written as URDF text (robodyn::urdf::to_string).
#include <pybind11/stl.h>

#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

void bind_export(py::module_& m) {
  m.def(
      "urdf_to_string",
      [](const Model& model) {
        std::vector<std::string> lost;
        std::string text = urdf::to_string(model, &lost);
        return std::make_pair(std::move(text), std::move(lost));
      },
      "model"_a,
      "The model as URDF text, and one line per thing URDF cannot hold (motors, LuGre friction, ...): "
      "(text, lost).");
}

}  // namespace robodyn::python
