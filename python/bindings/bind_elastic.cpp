// Motor rotors as bodies and elastic joints (docs/math.md §2-3): the model builders, the
// elastic-joint state derivative and the total energy. x = [q, theta, qd, thetad] (4N).
#include <pybind11/native_enum.h>

#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

// One Rotor per joint from (N,) arrays of its parameters
std::vector<Rotor> rotors_arg(const Model& model, const Array& spin, const Array& transverse, const Array& mass,
                              const Array& gear_ratio) {
  const Index N = model.dof();
  const Vector Im = vector_arg(spin, "rotor_inertia", N), It = vector_arg(transverse, "rotor_transverse_inertia", N),
               m = vector_arg(mass, "rotor_mass", N), n = vector_arg(gear_ratio, "gear_ratio", N);
  std::vector<Rotor> rotors(N);
  for (Index i = 0; i < N; ++i) rotors[i] = Rotor{Im[i], It[i], m[i], n[i]};
  return rotors;
}

// N, the number of elastic joints, after checking that the model has 2N coordinates
Index joint_count(const Model& model, const ElasticJoints& elastic) {
  const Index N = elastic.K.size();
  if (model.dof() != 2 * N)
    throw std::invalid_argument("the model has " + std::to_string(model.dof()) + " coordinates, the elastic joints " +
                                std::to_string(N) + ": expected 2N = " + std::to_string(2 * N) + " (q and theta)");
  return N;
}

void bind_builders_and_parameters(py::module_& m) {
  py::native_enum<RotorCoordinates>(m, "RotorCoordinates", "enum.Enum",
                                    "What turns the rotor bodies: Rigid (rotor i turns n_r,i q_i, N coordinates) "
                                    "or Free (n_r,i theta_i, 2N coordinates (q, theta)).")
      .value("Rigid", RotorCoordinates::Rigid)
      .value("Free", RotorCoordinates::Free)
      .finalize();
  m.def(
      "with_rotor_bodies",
      [](const Model& model, const Array& rotor_inertia, const Array& gear_ratio, const Array& rotor_mass,
         const Array& rotor_transverse_inertia, RotorCoordinates coordinates) {
        const std::vector<Rotor> rotors = rotors_arg(model, rotor_inertia, rotor_transverse_inertia, rotor_mass,
                                                     gear_ratio);
        return with_rotor_bodies(model, rotors, coordinates);
      },
      "model"_a, "rotor_inertia"_a, "gear_ratio"_a, "rotor_mass"_a, "rotor_transverse_inertia"_a, "coordinates"_a,
      "A new model with one rotor body per joint, each (N,): spin inertia I_m, reduction n_r, mass and "
      "transverse inertia; rotor i is carried by the parent of body i at joint i's frame and spins about "
      "its axis.");
  m.def(
      "reduced_elastic_model",
      [](const Model& model, const Array& motor_inertia) {
        return reduced_elastic_model(model, vector_arg(motor_inertia, "motor_inertia", model.dof()));
      },
      "model"_a, "motor_inertia"_a,
      "The reduced elastic-joint model (2N coordinates (q, theta)) with motor inertias B (N,) after the gears.");

  py::class_<ElasticJoints>(m, "ElasticJoints", "Joint springs K (N,) > 0 and transmission dampers D (N,) >= 0.")
      .def(py::init([](const Array& stiffness, const Array& damping) {
             check_array(stiffness, "stiffness", {-1});
             const Index N = stiffness.shape(0);
             return ElasticJoints(Vector(stiffness.data(), N), vector_arg(damping, "damping", N));
           }),
           "stiffness"_a, "damping"_a)
      .def_property_readonly("stiffness", [](const ElasticJoints& e) { return to_array(e.K, true); })
      .def_property_readonly("damping", [](const ElasticJoints& e) { return to_array(e.D, true); });
  py::class_<ElasticData>(m, "ElasticData", "Workspace of elastic_dynamics and elastic_energy for one model.")
      .def(py::init<const Model&>(), "model"_a);
}

void bind_evaluation(py::module_& m) {
  const char* dynamics_doc =
      "State derivative xdot = [qd, thetad, qdd, thetadd] (4N) of an elastic-joint model at x (4N) under motor "
      "torques tau (N).";
  const char* dynamics_batch_doc = "elastic_dynamics for every row of x (T, 4N) and tau (T, N): (T, 4N).";
  const char* energy_doc = "Total energy: kinetic, gravity and springs 1/2 (q - theta)^T K (q - theta).";
  const char* energy_batch_doc = "elastic_energy for every row of x (T, 4N): (T,).";
  m.def(
      "elastic_dynamics",
      [](const Model& model, ElasticData& data, const ElasticJoints& elastic, const Array& x, const Array& tau) {
        const Index N = joint_count(model, elastic);
        const Vector X = vector_arg(x, "x", 4 * N), U = vector_arg(tau, "tau", N);
        return to_array(elastic_dynamics(model, data, elastic, X, U), true);
      },
      "model"_a, "data"_a, "elastic"_a, "x"_a, "tau"_a, dynamics_doc);
  m.def(
      "elastic_dynamics_batch",
      [](const Model& model, const ElasticJoints& elastic, const Array& x, const Array& tau) {
        const Index N = joint_count(model, elastic);
        const Samples X = batch_arg(x, "x", 4 * N), U = batch_arg(tau, "tau", N, X.rows());
        py::array_t<double> out = new_array({X.rows(), 4 * N});
        OutRows y(out.mutable_data(), X.rows(), 4 * N);
        for_each_sample<ElasticData>(model, X.rows(), [&](ElasticData& data, Index t) {
          y.row(t) = elastic_dynamics(model, data, elastic, X.row(t).transpose(), U.row(t).transpose());
        });
        return out;
      },
      "model"_a, "elastic"_a, "x"_a, "tau"_a, dynamics_batch_doc);
  m.def(
      "elastic_energy",
      [](const Model& model, ElasticData& data, const ElasticJoints& elastic, const Array& x) {
        const Vector X = vector_arg(x, "x", 4 * joint_count(model, elastic));
        return elastic_energy(model, data, elastic, X);
      },
      "model"_a, "data"_a, "elastic"_a, "x"_a, energy_doc);
  m.def(
      "elastic_energy_batch",
      [](const Model& model, const ElasticJoints& elastic, const Array& x) {
        const Samples X = batch_arg(x, "x", 4 * joint_count(model, elastic));
        py::array_t<double> out = new_array({X.rows()});
        double* E = out.mutable_data();
        for_each_sample<ElasticData>(model, X.rows(), [&](ElasticData& data, Index t) {
          E[t] = elastic_energy(model, data, elastic, X.row(t).transpose());
        });
        return out;
      },
      "model"_a, "elastic"_a, "x"_a, energy_batch_doc);
}

}  // namespace

void bind_elastic(py::module_& m) {
  bind_builders_and_parameters(m);
  bind_evaluation(m);
}

}  // namespace robodyn::python
