// Robots with elastic joints (docs/math.md §3): N links driven by N motors through springs, with
// 2N coordinates (q, theta) (theta: motor positions after the reduction gears) and the state
// x = [q, theta, qd, thetad] (4N).
#pragma once

#include "robodyn/kinematics.hpp"
#include "robodyn/rotors.hpp"

namespace robodyn {

/// The springs K = diag(K_i) and transmission dampers D = diag(D_i) between link i and motor i.
struct ElasticJoints {
  /// Throws ModelError unless every stiffness is finite and positive and every damping finite
  /// and non-negative (as many as stiffnesses; empty: no damping).
  explicit ElasticJoints(const VectorXd& stiffness, const VectorXd& damping = VectorXd());

  VectorXd K;  // N
  VectorXd D;  // N
};

/// The reduced model (rotor spin only, De Luca/Spong) of `rigid` with motor inertias B_i =
/// I_m,i n_r,i^2 > 0: 2N coordinates (q, theta) and M = blockdiag(M(q), B). Motor i is a
/// massless body spinning about joint i's axis as placed at q = 0, carried by the base, so that
/// its kinetic energy is 1/2 B_i thetad_i^2 alone; the tree has no coordinate map (ABA applies).
/// Bodies, frames, gravity, end effector and friction (on q) are copied; motors of `rigid` are
/// not: the elastic model's motors replace them. Throws ModelError when `rigid` has a
/// coordinate map or B is not one positive inertia per joint. (The complete model:
/// with_rotor_bodies(rigid, rotors, RotorCoordinates::Free).)
Model reduced_elastic_model(const Model& rigid, const VectorXd& motor_inertia);

/// The workspace of elastic_dynamics and elastic_energy for one 2N-coordinate model.
struct ElasticData {
  explicit ElasticData(const Model& model);

  Data data;      // the 2N-coordinate model's workspace
  VectorXd u;     // generalized force on (q, theta), 2N
  VectorXd xdot;  // elastic_dynamics, 4N
};

/// xdot = [qd, thetad, qdd, thetadd] of a 2N-coordinate elastic model (reduced or complete)
/// at x = [q, theta, qd, thetad] (4N) under motor torques tau (N): the model's forward dynamics
/// under the generalized force u = [-K(q - theta) - D(qd - thetad); tau + K(q - theta) + D(qd -
/// thetad)], the model's friction (link side q, motor side theta) included. ABA on a tree (the
/// reduced model, O(N)), CRBA + Cholesky otherwise (O(N^3)). Allocates nothing.
const VectorXd& elastic_dynamics(const Model& model, ElasticData& data, const ElasticJoints& elastic,
                                 const ConstVectorRef& x, const ConstVectorRef& tau);

/// As above with a further generalized force f (2N) on (q, theta) added to u (the simulation
/// adds the dynamic LuGre friction correction this way).
const VectorXd& elastic_dynamics(const Model& model, ElasticData& data, const ElasticJoints& elastic,
                                 const ConstVectorRef& x, const ConstVectorRef& tau, const ConstVectorRef& f);

/// Total energy E = 1/2 v^T M v + U(q) + 1/2 (q - theta)^T K (q - theta), v = (qd, thetad),
/// with dE/dt = thetad^T tau - (qd - thetad)^T D (qd - thetad) without friction. O(N).
double elastic_energy(const Model& model, ElasticData& data, const ElasticJoints& elastic, const ConstVectorRef& x);

}  // namespace robodyn
