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
  if (rigid.has_multi_dof_joints())
    throw ModelError("with_rotor_bodies: not available on a model with multi-dof joints (joint '" +
                     rigid.multi_dof_names[0] + "'): rotors drive 1-dof joints through a coordinate map");
  const int N = rigid.dof(), n = rigid.tree_dof();
  if (static_cast<int>(rotors.size()) != N)
    throw ModelError("with_rotor_bodies: give one rotor per coordinate (" + std::to_string(N) + "), got " +
                     std::to_string(rotors.size()));
  const bool free = mode == RotorCoordinates::Free;
  MatrixXd T = MatrixXd::Zero(n + N, free ? 2 * N : N);
  VectorXd q0 = VectorXd::Zero(n + N);

  // rotor j just before the body that q_j drives, carried by the same frame, at that joint's frame:
  // q_rotor = n_r (q_j or theta_j)
  Model out = detail::copy_tree(rigid, [&](Model& model, int i) {
    for (int j = 0; j < N; ++j) {
      if (detail::driven_body(rigid, j) != i) continue;
      const std::string name = rigid.body_names[i] + "_rotor";
      const int r = model.add_body(name, detail::parent_frame(rigid, i), rigid.coordinate_names[j] + "_rotor",
                                   JointType::Revolute, Vector3d::UnitZ(), detail::joint_frame(rigid, i),
                                   rotor_body(name, rotors[j]));
      T(r, free ? N + j : j) = rotors[j].gear_ratio;
    }
  });
  // the tree's bodies keep the rigid map q_tree = T q + q0
  const MatrixXd T_rigid = detail::map_matrix(rigid);
  const VectorXd q0_rigid = detail::map_offset(rigid);
  for (int i = 0; i < n; ++i) {
    const int body = out.frames[out.frame_id(rigid.body_names[i])].body;
    T.row(body).head(N) = T_rigid.row(i);
    q0[body] = q0_rigid[i];
  }

  std::vector<std::string> names = rigid.coordinate_names;
  std::vector<JointLimits> limits = rigid.coordinate_limits;
  if (free)
    for (int j = 0; j < N; ++j) {
      names.push_back(rigid.coordinate_names[j] + "_motor");
      limits.push_back(rigid.coordinate_limits[j]);
    }
  out.set_coordinate_map(T, q0, names, limits);
  detail::copy_end_effector_and_friction(rigid, out);
  return out;
}

}  // namespace robodyn
