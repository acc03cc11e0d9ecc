// URDF loading through urdfdom.
#pragma once

#include <string>
#include <vector>

#include "robodyn/model.hpp"

namespace robodyn::urdf {

struct Options {
  std::string root;  // first link of the extracted chain (empty: the URDF root)
  std::string tip;   // last link of the extracted chain (empty: the whole tree); the chain keeps
                     // the links on the path and the links welded to them by fixed joints
  std::vector<std::string> locked_joints;  // moving joints welded at position 0
  Vector3d gravity = Vector3d(0.0, 0.0, -9.81);
  bool friction = true;  // read <dynamics damping="" friction=""> as viscous and Coulomb friction
  bool strict = false;   // refuse every <inertial> that is not physical, instead of reporting it
  bool mimic = true;     // <mimic> joints follow their masters (false: independent joints)
  bool floating_base = false;  // a free-flyer "root_joint" moves the root link in the frame "universe"
};

/// A part of the file that loads although it is not what it should be: a rigid body that is not
/// physically consistent (its links, a moving link and the links welded to it or the links
/// welded to the fixed base, checked as the dynamics see them), or a <mimic> of a joint the file
/// does not have (the joint then stays independent).
struct LoadWarning {
  enum class Kind { Inertia, Mimic };
  Kind kind = Kind::Inertia;
  std::string name;                // the body (Inertia: a moving body or the base) or joint (Mimic)
  std::vector<std::string> links;  // Inertia: the URDF links merged into the body
  bool on_base = false;            // Inertia: welded to the fixed base, it cannot affect the dynamics
  double size = 0.0;               // Inertia: by how much it fails (kg m^2)
  std::string message;             // all of the above in words
};

/// Builds a model from a URDF file: fixed-base, or with `floating_base` a free-flyer "root_joint"
/// between the frame "universe" and the root link (Pinocchio's buildModelFromUrdf with
/// JointModelFreeFlyer). Fixed joints are merged; floating joints load as free-flyers and planar
/// joints as planar joints moving in the plane normal to their <axis> (the joint frame turned so
/// that its z axis is the axis); `<mimic>` joints follow their masters through the coordinate map
/// q_tree = T q + q0, so the coordinates q are the independent joints (not yet with a floating base
/// or floating or planar joints: ModelError, load with `mimic` false). Malformed files, NaN or
/// infinite values, negative masses, cycles of mimics and (with `strict`) unphysical inertias and
/// mimics of unknown joints throw ModelError naming the element at fault. Without `strict`, each merged body that
/// is not physically consistent loads as written and is reported in `warnings` (when given):
/// violations below 1e-12 of the largest principal moment of the model are round-off and not
/// reported.
Model load(const std::string& path, const Options& options = {}, std::vector<LoadWarning>* warnings = nullptr);

/// The same from a URDF XML string.
Model load_string(const std::string& xml, const Options& options = {},
                  std::vector<LoadWarning>* warnings = nullptr);

}  // namespace robodyn::urdf

// ---- export ----
namespace robodyn::urdf {

/// The model as URDF text that load_string reads back as the same model: one link per body (its
/// frame, mass, centre of mass and inertia, merged links included) and its revolute, continuous
/// or prismatic joint with origin, axis, limits and <dynamics damping friction>; a massless link
/// and a fixed joint per other frame; <mimic> joints, or fixed ones, for the coordinate maps that
/// URDF can express. A body whose frame lies off its revolute joint's axis (DH frames) hangs, by
/// the fixed joint "<body>_fixed", on a massless link "<body>_axis" that the joint moves; other
/// frames hang by "<frame>_fixed" (a name already used gets "_2", "_3", ...). `lost`, when given,
/// receives one line per thing URDF cannot hold: gravity other than (0, 0, -9.81), motors,
/// friction beyond viscous and symmetric Coulomb, other coordinate maps, infinite position limits
/// of revolute and prismatic joints. docs/architecture.md, "URDF export", has the details.
std::string to_string(const Model& model, std::vector<std::string>* lost = nullptr);

}  // namespace robodyn::urdf
