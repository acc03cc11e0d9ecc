#include "robodyn/rotors.hpp"

#include <cmath>
#include <string>

#include "format.hpp"
#include "tree_copy.hpp"

namespace robodyn {
namespace {

using detail::fmt;

// The rotor's inertial parameters, centred on its spin axis z: mass m, diag(I_t, I_t, I_m).
// Throws ModelError unless I_m > 0, n_r is finite and non-zero and the body is physical.
BodyInertia rotor_body(const std::string& name, const Rotor& rotor) {
  const std::string who = "rotor '" + name + "': ";
  if (!std::isfinite(rotor.spin_inertia) || !(rotor.spin_inertia > 0.0))
    throw ModelError(who + "spin inertia must be finite and positive, got " + fmt(rotor.spin_inertia));
  if (!std::isfinite(rotor.gear_ratio) || rotor.gear_ratio == 0.0)
    throw ModelError(who + "gear ratio must be finite and non-zero, got " + fmt(rotor.gear_ratio));
  const double It = rotor.transverse_inertia;
  const BodyInertia body{rotor.mass, Vector3d::Zero(), Vector3d(It, It, rotor.spin_inertia).asDiagonal()};
  validate_inertia(name, body);  // mass >= 0, I_t >= I_m / 2
  return body;
}

}  // namespace

Model with_rotor_bodies(const Model& rigid, const std::vector<Rotor>& rotors, RotorCoordinates mode) {
  if (rigid.has_coordinate_map())
    throw ModelError("with_rotor_bodies: the model already has a coordinate map; add rotor bodies to a plain tree");
  const int N = rigid.dof();
  if (static_cast<int>(rotors.size()) != N)
    throw ModelError("with_rotor_bodies: give one rotor per joint (" + std::to_string(N) + "), got " +
                     std::to_string(rotors.size()));
  const bool free = mode == RotorCoordinates::Free;
  MatrixXd T = MatrixXd::Zero(2 * N, free ? 2 * N : N);

  // rotor i just before body i, carried by the same frame, at joint i's frame: q_rotor = n_r (q_i or theta_i)
  Model out = detail::copy_tree(rigid, [&](Model& model, int i) {
    const std::string name = rigid.body_names[i] + "_rotor";
    const int r = model.add_body(name, detail::parent_frame(rigid, i), rigid.joint_names[i] + "_rotor",
                                 JointType::Revolute, Vector3d::UnitZ(), detail::joint_frame(rigid, i),
                                 rotor_body(name, rotors[i]));
    T(r, free ? N + i : i) = rotors[i].gear_ratio;
  });
  // body i keeps coordinate q_i
  for (int i = 0; i < N; ++i) T(out.frames[out.frame_id(rigid.body_names[i])].body, i) = 1.0;

  std::vector<std::string> names = rigid.coordinate_names;
  std::vector<JointLimits> limits = rigid.coordinate_limits;
  if (free)
    for (int i = 0; i < N; ++i) {
      names.push_back(rigid.joint_names[i] + "_motor");
      limits.push_back(rigid.limits[i]);
    }
  out.set_coordinate_map(T, VectorXd::Zero(2 * N), names, limits);
  detail::copy_end_effector_and_friction(rigid, out);
  return out;
}

}  // namespace robodyn
