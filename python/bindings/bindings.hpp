// The pieces of the robodyn._core module, one per topic, and what they share.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <pybind11/pybind11.h>

#include <robodyn/checks.hpp>

#include "arrays.hpp"

namespace robodyn::python {

/// The size of an algorithm's input `name`: nq for the configuration q, nv for the others.
inline Index input_size(const Model& model, const char* name) {
  return std::string(name) == "q" ? model.nq() : model.dof();
}

void bind_model(py::module_& m);       // JointType, JointLimits, BodyInertia, Model, Data
void bind_builders(py::module_& m);    // URDF and DH builders
void bind_dynamics(py::module_& m);    // RNEA and its terms, CRBA, forward dynamics, energy
void bind_friction(py::module_& m);    // friction torques, the LuGre state, stiction
void bind_kinematics(py::module_& m);  // frame placements and Jacobians
void bind_elastic(py::module_& m);     // rotor bodies, elastic joints
void bind_analysis(py::module_& m);    // the Coriolis matrix, dM/dt, the regressor
void bind_simulation(py::module_& m);  // controllers and the integration loop
void bind_closed_chain(py::module_& m);  // loop constraints, closed-chain dynamics
void bind_task_space(py::module_& m);  // Jdot qd and Jdot of frame origins
void bind_centroidal(py::module_& m);  // the centre of mass and the centroidal momentum
void bind_derivatives(py::module_& m); // dtau/dq, dtau/dqd, G, forward dynamics derivatives, linearization
void bind_parallel(py::module_& m);    // set_num_threads, get_num_threads: the threads of batches
void bind_serialization(py::module_& m);  // models as bytes and files, pickling of Model and ElasticJoints
void bind_export(py::module_& m);        // URDF text from a Model

/// The number of threads of a batch started by the calling thread: its own setting (a Robot
/// method's threads=, robodyn.threads(n)) when it has one, else set_num_threads' default (1).
int batch_threads();

/// Throws ValueError unless `data` was built for `model` (a stale workspace would be indexed out of bounds).
inline void check_workspace(const Model& model, const Data& data) {
  if (data.tau.size() != model.dof() || static_cast<int>(data.v.size()) != model.nbodies())
    throw std::invalid_argument("data was built for another model (" + std::to_string(data.tau.size()) +
                                " dof, the model has " + std::to_string(model.dof()) + "): build Data(model) again");
}

/// Frames are checked before a batch starts (ValueError), by the core's own check.
using detail::check_frame;

/// The docstring of name_batch from that of name.
inline std::string batch_doc(const std::string& doc) {
  return doc + " Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.";
}

/// Runs sample(data, t) for t = 0..T-1 with the GIL released: `sample` may touch only C++ memory
/// and write only the results of sample t. The samples are split into batch_threads() contiguous
/// chunks, each run by its own thread in its own fresh Workspace(owner), so the results are those
/// of one thread, bit for bit. A sample's exception is rethrown here: that of the first failing
/// sample, as with one thread (chunks after a failed one stop early).
template <typename Workspace = Data, typename Owner, typename Sample>
void for_each_sample(const Owner& owner, Index T, const Sample& sample) {
  const Index chunks = std::min<Index>(batch_threads(), T);
  py::gil_scoped_release release;
  if (chunks <= 1) {
    Workspace data(owner);
    for (Index t = 0; t < T; ++t) sample(data, t);
    return;
  }
  std::vector<std::exception_ptr> error(static_cast<std::size_t>(chunks));
  std::atomic<Index> first_failed(chunks);  // the lowest chunk that failed so far
  auto run = [&](Index c) {
    try {
      Workspace data(owner);
      for (Index t = c * T / chunks; t < (c + 1) * T / chunks && first_failed.load() > c; ++t) sample(data, t);
    } catch (...) {
      error[static_cast<std::size_t>(c)] = std::current_exception();
      for (Index seen = first_failed.load(); c < seen && !first_failed.compare_exchange_weak(seen, c);) {
      }
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(static_cast<std::size_t>(chunks - 1));
  for (Index c = 1; c < chunks; ++c) {
    try {
      workers.emplace_back(run, c);
    } catch (const std::system_error&) {
      run(c);  // no thread to be had: this one runs the chunk
    }
  }
  run(0);
  for (std::thread& worker : workers) worker.join();
  for (const std::exception_ptr& e : error)
    if (e) std::rethrow_exception(e);
}

}  // namespace robodyn::python
