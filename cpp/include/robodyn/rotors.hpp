// Motor rotors as bodies of their own (docs/math.md §2, docs/design.md §3): the exact rotor kinetic
// energy, gyroscopic coupling included, where B_m = diag(I_m n_r^2) keeps only the spin.
#pragma once

#include <vector>

#include "robodyn/model.hpp"

namespace robodyn {

/// The rotor of the motor of one joint: an axisymmetric body centred on the joint axis.
struct Rotor {
  double spin_inertia = 0.0;        // I_m about the spin axis, > 0
  double transverse_inertia = 0.0;  // about any axis through its centre normal to the spin axis (>= I_m / 2)
  double mass = 0.0;                // >= 0
  double gear_ratio = 1.0;          // n_r != 0: the rotor turns n_r times the joint (theta_m = n_r q)
};

/// What turns the rotors: the joints themselves, or coordinates of their own.
enum class RotorCoordinates {
  Rigid,  // N coordinates q: rotor i turns n_r,i q_i (rigid transmissions)
  Free    // 2N coordinates (q, theta): rotor i turns n_r,i theta_i (the complete elastic-joint model)
};

/// The model `rigid` with one rotor body per joint: rotor i is carried by the parent of body i
/// (link i-1 or the base), centred at joint i's frame on its axis and spinning about it. The
/// tree interleaves rotor i before body i; the coordinate map sets the rotor joint to n_r,i q_i
/// (Rigid) or n_r,i theta_i (Free, coordinate names "<joint>_motor" with the joint's limits).
/// Bodies, frames, gravity, end effector and friction (on q) are copied; motors of `rigid` are
/// not: the rotor bodies replace their B_m. Throws ModelError when `rigid` already has a
/// coordinate map, when there is not one rotor per joint or a rotor is not physical.
Model with_rotor_bodies(const Model& rigid, const std::vector<Rotor>& rotors, RotorCoordinates mode);

}  // namespace robodyn
