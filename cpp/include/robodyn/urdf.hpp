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
};

/// Builds a fixed-base model from a URDF file. Fixed joints are merged; floating and
/// planar joints, malformed files and unphysical inertias throw ModelError naming the
/// element at fault.
Model load(const std::string& path, const Options& options = {});

/// The same from a URDF XML string.
Model load_string(const std::string& xml, const Options& options = {});

}  // namespace robodyn::urdf
