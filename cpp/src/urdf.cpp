#include "robodyn/urdf.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

namespace robodyn::urdf {
namespace {

// Collects urdfdom's error messages (it reports through console_bridge) so that they
// reach the user inside the exception instead of stderr.
class ErrorCapture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!messages.empty()) messages += "; ";
    messages += text;
  }
  std::string messages;
};

std::mutex parser_mutex;  // console_bridge's handler is global

::urdf::ModelInterfaceSharedPtr parse(const std::string& xml) {
  std::lock_guard<std::mutex> lock(parser_mutex);
  ErrorCapture capture;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&capture);
  ::urdf::ModelInterfaceSharedPtr model;
  try {
    model = ::urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    capture.messages += std::string(capture.messages.empty() ? "" : "; ") + e.what();
  }
  console_bridge::useOutputHandler(previous);
  // urdfdom logs some errors (an <inertial> it cannot read) and goes on with the element cleared
  if (!model || !capture.messages.empty())
    throw ModelError("malformed URDF: " + (capture.messages.empty() ? std::string("parse failed") : capture.messages));
  return model;
}

// URDF texts with more <link> elements than this are refused before parsing: urdfdom recurses
// once per link along the tree (its model's destructor overflows the stack near 100000 links),
// and a Data workspace holds about 50 N x N matrices (370 MB at N = 1000)
constexpr std::size_t max_links = 1000;

std::size_t count_links(const std::string& xml) {
  std::size_t n = 0;
  for (std::size_t at = xml.find("<link"); at != std::string::npos; at = xml.find("<link", at + 5)) {
    const char next = at + 5 < xml.size() ? xml[at + 5] : '\0';
    if (next == '>' || next == '/' || std::isspace(static_cast<unsigned char>(next))) ++n;
  }
  return n;
}

Placement placement_of(const ::urdf::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {q.normalized().toRotationMatrix(), Vector3d(pose.position.x, pose.position.y, pose.position.z)};
}

// Inertial parameters in the link frame (a link without <inertial> is massless).
BodyInertia inertia_of(const ::urdf::Link& link) {
  BodyInertia b;
  if (!link.inertial) return b;
  const ::urdf::Inertial& in = *link.inertial;
  const Placement P = placement_of(in.origin);
  Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  b.mass = in.mass;
  b.com = P.p;
  b.inertia = P.R * I * P.R.transpose();
  return b;
}

JointLimits limits_of(const ::urdf::Joint& joint) {
  JointLimits l;
  if (joint.limits && joint.type != ::urdf::Joint::CONTINUOUS) {
    l.lower = joint.limits->lower;
    l.upper = joint.limits->upper;
  }
  if (joint.limits) {
    if (joint.limits->velocity < 0.0 || joint.limits->effort < 0.0)
      throw ModelError("joint '" + joint.name + "' <limit>: velocity and effort must be non-negative");
    if (joint.limits->velocity > 0.0) l.velocity = joint.limits->velocity;
    if (joint.limits->effort > 0.0) l.effort = joint.limits->effort;
  }
  return l;
}

// Viscous and Coulomb friction from <dynamics damping="" friction="">.
JointFriction friction_of(const ::urdf::JointDynamics& dynamics) {
  JointFriction f;
  f.viscous = dynamics.damping;
  f.coulomb_pos = f.coulomb_neg = dynamics.friction;
  return f;
}

class Builder {
 public:
  Builder(const ::urdf::ModelInterface& urdf, const Options& options) : urdf_(urdf), options_(options) {}

  Model build() {
    const ::urdf::LinkConstSharedPtr root = options_.root.empty() ? urdf_.getRoot() : urdf_.getLink(options_.root);
    if (!root) throw ModelError("URDF has no link named '" + options_.root + "' (root)");
    check_single_parents();
    // every <inertial> of the file is physical, the root's too (the fixed base, left out of the model)
    for (const auto& [name, link] : urdf_.links_) validate_inertia(name, inertia_of(*link));
    for (const std::string& name : options_.locked_joints)
      if (!urdf_.getJoint(name)) throw ModelError("URDF has no joint named '" + name + "' (locked_joints)");
    model_ = Model(root->name);
    model_.name = urdf_.getName();
    model_.set_gravity(options_.gravity);
    if (options_.tip.empty()) {
      add_subtree(*root);
    } else {
      const std::vector<const ::urdf::Link*> path = chain(*root);
      add_fixed_subtree(*root, path.empty() ? nullptr : path.front());
      for (std::size_t k = 0; k < path.size(); ++k) {
        add_link(*path[k]);
        add_fixed_subtree(*path[k], k + 1 < path.size() ? path[k + 1] : nullptr);
      }
      model_.end_effector = model_.frame_id(options_.tip);
    }
    // friction acts on the coordinates, so it follows the whole tree
    for (const auto& [body, joint] : options_.friction ? dynamic_joints_ : decltype(dynamic_joints_){}) {
      try {
        model_.set_friction(body, friction_of(*joint->dynamics));
      } catch (const ModelError& e) {
        throw ModelError(std::string("URDF <dynamics>: ") + e.what());
      }
    }
    return std::move(model_);
  }

 private:
  // a tree gives every link at most one parent joint
  void check_single_parents() const {
    std::map<std::string, std::string> parent_joint;
    for (const auto& [name, joint] : urdf_.joints_) {
      const auto [it, inserted] = parent_joint.emplace(joint->child_link_name, name);
      if (!inserted)
        throw ModelError("link '" + joint->child_link_name + "' has two parent joints '" + it->second + "' and '" +
                         name + "' (closed loops are not a tree)");
    }
  }

  // links strictly below root on the path to the tip, base to tip
  std::vector<const ::urdf::Link*> chain(const ::urdf::Link& root) const {
    const ::urdf::LinkConstSharedPtr tip = urdf_.getLink(options_.tip);
    if (!tip) throw ModelError("URDF has no link named '" + options_.tip + "' (tip)");
    std::vector<const ::urdf::Link*> path;
    for (const ::urdf::Link* l = tip.get(); l != &root; l = l->getParent().get()) {
      if (!l->getParent()) throw ModelError("link '" + options_.tip + "' is not below link '" + root.name + "'");
      path.push_back(l);
    }
    std::reverse(path.begin(), path.end());
    return path;
  }

  void add_subtree(const ::urdf::Link& link) {
    for (const ::urdf::LinkSharedPtr& child : link.child_links) {
      add_link(*child);
      add_subtree(*child);
    }
  }

  bool is_locked(const ::urdf::Joint& joint) const {
    const std::vector<std::string>& l = options_.locked_joints;
    return std::find(l.begin(), l.end(), joint.name) != l.end();
  }

  bool welded(const ::urdf::Joint& joint) const { return joint.type == ::urdf::Joint::FIXED || is_locked(joint); }

  // the links welded to `link` (through fixed joints only) are part of its rigid body
  void add_fixed_subtree(const ::urdf::Link& link, const ::urdf::Link* next_on_path) {
    for (const ::urdf::LinkSharedPtr& child : link.child_links) {
      if (child.get() == next_on_path || !welded(*child->parent_joint)) continue;
      add_link(*child);
      add_fixed_subtree(*child, nullptr);
    }
  }

  // adds `link` through the joint that connects it to its parent link
  void add_link(const ::urdf::Link& link) {
    const ::urdf::Joint& joint = *link.parent_joint;
    const std::string parent = joint.parent_link_name;
    const Placement origin = placement_of(joint.parent_to_joint_origin_transform);
    const bool locked = is_locked(joint);
    switch (joint.type) {
      case ::urdf::Joint::REVOLUTE:
      case ::urdf::Joint::CONTINUOUS:
      case ::urdf::Joint::PRISMATIC: {
        if (locked) break;
        const JointType type = joint.type == ::urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
        const Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
        const int body =
            model_.add_body(link.name, parent, joint.name, type, axis, origin, inertia_of(link), limits_of(joint));
        if (joint.dynamics && (joint.dynamics->damping != 0.0 || joint.dynamics->friction != 0.0))
          dynamic_joints_.emplace_back(body, &joint);
        return;
      }
      case ::urdf::Joint::FIXED:
        break;
      case ::urdf::Joint::FLOATING:
        throw ModelError("joint '" + joint.name + "' is floating: robodyn models fixed-base robots");
      case ::urdf::Joint::PLANAR:
        throw ModelError("joint '" + joint.name + "' is planar: robodyn supports revolute, continuous, prismatic and fixed joints");
      default:
        throw ModelError("joint '" + joint.name + "' has an unknown type");
    }
    model_.add_fixed_body(link.name, parent, origin, inertia_of(link));
  }

  const ::urdf::ModelInterface& urdf_;
  const Options& options_;
  Model model_;
  std::vector<std::pair<int, const ::urdf::Joint*>> dynamic_joints_;  // bodies moved by joints with <dynamics>
};

}  // namespace

Model load_string(const std::string& xml, const Options& options) {
  if (const std::size_t n = count_links(xml); n > max_links)
    throw ModelError("URDF has " + std::to_string(n) + " <link> elements, more than robodyn reads (" +
                     std::to_string(max_links) + ")");
  const ::urdf::ModelInterfaceSharedPtr urdf = parse(xml);
  return Builder(*urdf, options).build();
}

Model load(const std::string& path, const Options& options) {
  std::ifstream file(path);
  if (!file) throw ModelError("cannot read URDF file '" + path + "'");
  std::stringstream xml;
  xml << file.rdbuf();
  return load_string(xml.str(), options);
}

}  // namespace robodyn::urdf
