// The pieces of the robodyn._core module, one per topic, and what they share.
#pragma once

#include <string>

#include <pybind11/pybind11.h>

#include "arrays.hpp"

namespace robodyn::python {

void bind_model(py::module_& m);       // JointType, JointLimits, BodyInertia, Model, Data
void bind_builders(py::module_& m);    // URDF and DH builders
void bind_dynamics(py::module_& m);    // RNEA and its terms, CRBA, forward dynamics, energy
void bind_friction(py::module_& m);    // friction torques, the LuGre state, stiction
void bind_kinematics(py::module_& m);  // frame placements and Jacobians
void bind_elastic(py::module_& m);     // rotor bodies, elastic joints
void bind_analysis(py::module_& m);    // the Coriolis matrix, dM/dt, the regressor
void bind_simulation(py::module_& m);  // controllers and the integration loop
void bind_task_space(py::module_& m);  // Jdot qd and Jdot of frame origins

/// Throws ValueError unless `data` was built for `model` (a stale workspace would be indexed out of bounds).
inline void check_workspace(const Model& model, const Data& data) {
  if (data.tau.size() != model.dof() || static_cast<int>(data.v.size()) != model.nbodies())
    throw std::invalid_argument("data was built for another model (" + std::to_string(data.tau.size()) +
                                " dof, the model has " + std::to_string(model.dof()) + "): build Data(model) again");
}

/// The docstring of name_batch from that of name.
inline std::string batch_doc(const std::string& doc) {
  return doc + " Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.";
}

/// Runs sample(data, t) for t = 0..T-1 in one fresh workspace, with the GIL released:
/// `sample` may touch only C++ memory.
template <typename Sample>
void for_each_sample(const Model& model, Index T, const Sample& sample) {
  py::gil_scoped_release release;
  Data data(model);
  for (Index t = 0; t < T; ++t) sample(data, t);
}

}  // namespace robodyn::python
