#include "robodyn/urdf.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "format.hpp"
#include "tree_copy.hpp"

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

// The tokens of a link name that mark a tool frame, most specific first (tool0 is the flange
// frame of ROS-Industrial arms; "ee"/"eef"/"end effector" and "hand" the usual others)
const std::vector<std::vector<std::string>> tool_tokens = {
    {"tcp"}, {"tool0"}, {"ee", "eef", "endeffector", "end_effector"}, {"tool"}, {"hand"}, {"gripper"}};

// How strongly a link name marks a tool frame: the rank of the token group its last word (or
// last two words) belongs to, 0 being the most; tool_tokens.size() when none. Words are split at
// '_', '-', '.', '/'; trailing "link", "frame" and numbers are not words of the name.
std::size_t tool_rank(const std::string& name) {
  std::vector<std::string> words(1);
  for (char c : name) {
    if (c == '_' || c == '-' || c == '.' || c == '/') words.emplace_back();
    else words.back() += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  const auto filler = [](const std::string& w) {
    return w.empty() || w == "link" || w == "frame" ||
           std::all_of(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  };
  while (!words.empty() && filler(words.back())) words.pop_back();
  if (words.empty()) return tool_tokens.size();
  const std::string last = words.back();
  const std::string last_two = words.size() > 1 ? words[words.size() - 2] + "_" + last : last;
  for (std::size_t rank = 0; rank < tool_tokens.size(); ++rank)
    for (const std::string& t : tool_tokens[rank])
      if (t == last || t == last_two) return rank;
  return tool_tokens.size();
}

std::string short_number(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

// The world frame of a floating base and the free-flyer that moves the root link in it (Pinocchio's names)
const std::string universe = "universe", root_joint = "root_joint";

// A mimic joint's position as an affine function of one independent coordinate (or none).
struct Follow {
  std::string master;  // the independent joint it follows (empty: a constant position)
  double multiplier = 1.0, offset = 0.0;
};

class Builder {
 public:
  Builder(const ::urdf::ModelInterface& urdf, const Options& options) : urdf_(urdf), options_(options) {}

  Model build(std::vector<LoadWarning>* warnings) {
    const ::urdf::LinkConstSharedPtr root = options_.root.empty() ? urdf_.getRoot() : urdf_.getLink(options_.root);
    if (!root) throw ModelError("URDF has no link named '" + options_.root + "' (root); " + valid_links(options_.root));
    check_single_parents();
    // strict: every <inertial> of the file is physical, the root's too (the fixed base)
    for (const auto& [name, link] : urdf_.links_)
      options_.strict ? validate_inertia(name, inertia_of(*link)) : validate_inertia_values(name, inertia_of(*link));
    for (const std::string& name : options_.locked_joints)
      if (!urdf_.getJoint(name))
        throw ModelError("URDF has no joint named '" + name + "' (locked_joints); " + valid_joints(name));
    model_ = Model(options_.floating_base ? universe : root->name);
    model_.name = urdf_.getName();
    model_.set_gravity(options_.gravity);
    if (options_.floating_base) {
      add_floating_root(*root);
    } else {
      group_ = {{root->name}};  // the links welded to the base
      add_to_base(*root, Placement{});
    }
    if (options_.tip.empty()) {
      add_subtree(*root);
    } else {
      const std::vector<const ::urdf::Link*> path = chain(*root);
      add_fixed_subtree(*root, path.empty() ? nullptr : path.front());
      for (std::size_t k = 0; k < path.size(); ++k) {
        add_link(*path[k]);
        add_fixed_subtree(*path[k], k + 1 < path.size() ? path[k + 1] : nullptr);
      }
    }
    model_.end_effector = model_.frame_id(options_.tip.empty() ? default_end_effector(*root) : options_.tip);
    if (options_.mimic) map_mimic_joints();
    if (options_.friction) set_friction();
    if (warnings) {
      *warnings = std::move(warnings_);
      for (LoadWarning& w : inertia_warnings()) warnings->push_back(std::move(w));
    }
    return std::move(model_);
  }

 private:
  std::string valid_links(const std::string& name) const {
    std::vector<std::string> names;
    for (const auto& [link, _] : urdf_.links_) names.push_back(link);
    return detail::valid_names(name, names, "links");
  }

  std::string valid_joints(const std::string& name) const {
    std::vector<std::string> names;
    for (const auto& [joint, _] : urdf_.joints_) names.push_back(joint);
    return detail::valid_names(name, names, "joints");
  }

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
    if (!tip) throw ModelError("URDF has no link named '" + options_.tip + "' (tip); " + valid_links(options_.tip));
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

  // floating_base: the root link moved by the free-flyer root_joint in the world frame
  void add_floating_root(const ::urdf::Link& root) {
    if (urdf_.getLink(universe))
      throw ModelError("floating_base: the URDF has a link named '" + universe +
                       "', the name of the world frame that a floating base moves in");
    group_ = {{}};
    model_.add_body(root.name, universe, root_joint, JointType::FreeFlyer, Vector3d::UnitZ(), {}, inertia_of(root), {},
                    {}, inertia_check());
    add_groups(6, root.name);
  }

  // the links of a joint's sub-bodies (docs/math.md §1.6): none but on the last, which is `link`
  void add_groups(int sub_bodies, const std::string& link) {
    for (int k = 1; k < sub_bodies; ++k) group_.emplace_back();
    group_.push_back({link});
  }

  // a floating joint as a free-flyer; a planar joint moving in the plane normal to its axis: its
  // frame turned so that z is the axis (as add_body turns a 1-dof joint's), the link frame at the origin
  void add_multi_dof(const ::urdf::Link& link, const ::urdf::Joint& joint, const Placement& origin) {
    const bool planar = joint.type == ::urdf::Joint::PLANAR;
    Matrix3d R = Matrix3d::Identity();
    if (planar) {
      const Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
      if (!axis.allFinite() || axis.norm() < 1e-12)
        throw ModelError("joint '" + joint.name + "' (planar) axis must be finite and non-zero");
      R = detail::rotation_z_to(axis.normalized());
    }
    model_.add_body(link.name, joint.parent_link_name, joint.name, planar ? JointType::Planar : JointType::FreeFlyer,
                    Vector3d::UnitZ(), Placement{origin.R * R, origin.p}, inertia_of(link), {},
                    Placement{R.transpose(), Vector3d::Zero()}, inertia_check());
    add_groups(planar ? 3 : 6, link.name);
  }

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
    loaded_.push_back(&link);
    switch (joint.type) {
      case ::urdf::Joint::REVOLUTE:
      case ::urdf::Joint::CONTINUOUS:
      case ::urdf::Joint::PRISMATIC: {
        if (is_locked(joint)) break;
        const JointType type = joint.type == ::urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
        const Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
        model_.add_body(link.name, parent, joint.name, type, axis, origin, inertia_of(link), limits_of(joint), {},
                        inertia_check());
        group_.push_back({link.name});
        return;
      }
      case ::urdf::Joint::FIXED:
        break;
      case ::urdf::Joint::FLOATING:
      case ::urdf::Joint::PLANAR:
        if (is_locked(joint)) break;
        add_multi_dof(link, joint, origin);
        return;
      default:
        throw ModelError("joint '" + joint.name + "' has an unknown type");
    }
    const int id = model_.add_fixed_body(link.name, parent, origin, inertia_of(link), inertia_check());
    const int body = model_.frames[id].body;
    group_[body + 1].push_back(link.name);
    if (body < 0) add_to_base(link, model_.frames[id].placement);
  }

  InertiaCheck inertia_check() const { return options_.strict ? InertiaCheck::Physical : InertiaCheck::Finite; }

  // the base's rigid body (never moved, kept only for its consistency check), in base coordinates
  void add_to_base(const ::urdf::Link& link, const Placement& P) {
    const BodyInertia b = inertia_of(link);
    base_inertia_ += Inertia::from_com(b.mass, P.R * b.com + P.p, P.R * b.inertia * P.R.transpose());
  }

  // ---- consistency of the merged bodies ----

  static Matrix3d about_com(const Inertia& I) {
    const Vector3d c = I.m > 0.0 ? Vector3d(I.h / I.m) : Vector3d::Zero();
    const Matrix3d C = skew(c);
    return I.I + I.m * C * C;
  }

  static double largest_moment(const Matrix3d& I) {
    return Eigen::SelfAdjointEigenSolver<Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues().cwiseAbs().maxCoeff();
  }

  std::vector<LoadWarning> inertia_warnings() const {
    std::vector<Matrix3d> I_c{about_com(base_inertia_)};
    for (const Inertia& body : model_.I) I_c.push_back(about_com(body));
    double scale = 0.0;
    for (const Matrix3d& I : I_c) scale = std::max(scale, largest_moment(I));
    std::vector<LoadWarning> out;
    for (std::size_t g = 0; g < I_c.size(); ++g) {
      const InertiaViolation v = inertia_violation(I_c[g], 1e-12 * scale);
      if (v.what.empty()) continue;
      LoadWarning w{LoadWarning::Kind::Inertia, g == 0 ? model_.frames[0].name : model_.body_names[g - 1],
                    group_[g], g == 0, v.size, ""};
      std::string links;
      for (const std::string& l : w.links) links += (links.empty() ? "'" : ", '") + l + "'";
      w.message = std::string(w.on_base ? "the fixed base '" : "body '") + w.name + "' (links " + links + "): " +
                  v.what + ", off by " + short_number(v.size) + " kg m^2 (" +
                  short_number(100.0 * v.size / std::max(largest_moment(I_c[g]), 1e-300)) +
                  " % of its largest principal moment)" +
                  (w.on_base ? "; welded to the fixed base, it cannot affect the dynamics" : "");
      out.push_back(std::move(w));
    }
    return out;
  }

  // ---- the default end effector ----

  // the loaded link that is a leaf of the loaded tree: a tool frame if one is named so, most
  // specific name first, else (and among equals) the one most moving joints from the root
  std::string default_end_effector(const ::urdf::Link& root) const {
    std::map<const ::urdf::Link*, int> depth{{&root, 0}};
    std::map<const ::urdf::Link*, bool> has_child;
    for (const ::urdf::Link* l : loaded_) {
      const ::urdf::Link* p = l->getParent().get();
      depth[l] = depth[p] + (welded(*l->parent_joint) ? 0 : 1);
      has_child[p] = true;
    }
    const ::urdf::Link* best = &root;
    auto key = [&](const ::urdf::Link* l) { return std::make_pair(tool_rank(l->name), -depth[l]); };
    for (const ::urdf::Link* l : loaded_)
      if (!has_child[l] && key(l) < key(best)) best = l;
    return best->name;
  }

  // ---- mimic joints ----

  // joint `name` as a function of an independent tree joint: the chain of mimics followed to its
  // end, and composed up to the first master that is locked or not in the model (fixed at 0)
  Follow follow(const std::string& name) {
    Follow f;
    const MimicChain chain = mimic_chain(name);
    for (const ::urdf::Joint* joint : chain.joints) {
      // q_joint = m q_master + o, so far q_name = f.multiplier q_joint + f.offset
      f.offset += f.multiplier * joint->mimic->offset;
      f.multiplier *= joint->mimic->multiplier;
      const std::string& master = joint->mimic->joint_name;
      if (is_locked(*urdf_.getJoint(master)) || !is_tree_joint(master)) return finite(name, f);
    }
    f.master = chain.end;
    return finite(name, f);
  }

  static Follow finite(const std::string& name, const Follow& f) {
    if (!std::isfinite(f.multiplier) || !std::isfinite(f.offset))
      throw ModelError("joint '" + name + "' <mimic>: multiplier and offset must be finite");
    return f;
  }

  // the joints from `name` on that mimic a master, in order, and the independent joint they end
  // at. Cycles and mimics of fixed joints are refused; a mimic of a joint the file lacks ends the
  // chain there (a warning, or refused with strict)
  struct MimicChain {
    std::vector<const ::urdf::Joint*> joints;
    std::string end;
  };
  MimicChain mimic_chain(const std::string& name) {
    MimicChain chain;
    std::vector<std::string> seen{name};
    for (std::string at = name;;) {
      const ::urdf::JointConstSharedPtr joint = urdf_.getJoint(at);
      chain.end = at;
      if (!joint->mimic) return chain;
      const std::string& master = joint->mimic->joint_name;
      const ::urdf::JointConstSharedPtr m = urdf_.getJoint(master);
      if (!m) {
        const std::string what = "joint '" + at + "' mimics joint '" + master + "', which is not in the URDF; " +
                                 valid_joints(master);
        if (options_.strict) throw ModelError(what);
        if (at == name)  // once, for the joint itself
          warnings_.push_back({LoadWarning::Kind::Mimic, at, {}, false, 0.0, what + "; '" + at + "' stays independent"});
        return chain;
      }
      if (m->type == ::urdf::Joint::FIXED || m->type == ::urdf::Joint::FLOATING || m->type == ::urdf::Joint::PLANAR)
        throw ModelError("joint '" + at + "' mimics joint '" + master +
                         "', which is not a revolute, continuous or prismatic joint");
      if (std::find(seen.begin(), seen.end(), master) != seen.end()) {
        std::string cycle;
        for (const std::string& s : seen) cycle += "'" + s + "' -> ";
        throw ModelError("mimic joints form a cycle: " + cycle + "'" + master + "'");
      }
      seen.push_back(master);
      chain.joints.push_back(joint.get());
      at = master;
    }
  }

  bool is_tree_joint(const std::string& name) const {
    return std::find(model_.joint_names.begin(), model_.joint_names.end(), name) != model_.joint_names.end();
  }

  // A multi-dof joint after the first mimic joint in the tree's order: the map would move its
  // coordinates, which it must keep (Model::set_coordinate_map)
  void refuse_moved_multi_dof(const std::vector<Follow>& follows) const {
    int follower = 0;
    while (follows[follower].master == model_.joint_names[follower]) ++follower;
    for (std::size_t k = 0; k < model_.multi_dof_first.size(); ++k)
      if (model_.multi_dof_first[k] > follower)
        throw ModelError("joint '" + model_.joint_names[follower] + "' <mimic>: the multi-dof joint '" +
                         model_.multi_dof_names[k] + "' comes after it in the tree, and the coordinate map " +
                         "of mimic joints keeps a multi-dof joint's coordinates only before the first mimic " +
                         "joint; load with mimic=False to keep every joint independent");
  }

  // q_tree = T q + q0 over the independent joints, when some joint mimics another
  void map_mimic_joints() {
    const int n = model_.tree_dof();
    std::vector<Follow> follows(n);
    bool any = false;
    for (int i = 0; i < n; ++i) {
      const bool one_dof = model_.configuration[i] == JointConfiguration::Scalar;
      follows[i] = one_dof ? follow(model_.joint_names[i]) : Follow{model_.joint_names[i]};
      any = any || follows[i].master != model_.joint_names[i];
    }
    if (!any) return;
    refuse_moved_multi_dof(follows);
    std::vector<int> column(n, -1);
    std::vector<std::string> names;
    std::vector<JointLimits> limits;
    for (int i = 0; i < n; ++i)
      if (follows[i].master == model_.joint_names[i]) {
        column[i] = static_cast<int>(names.size());
        names.push_back(model_.joint_names[i]);
        limits.push_back(model_.limits[i]);
      }
    MatrixXd T = MatrixXd::Zero(n, static_cast<Eigen::Index>(names.size()));
    VectorXd q0 = VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      const Follow& f = follows[i];
      if (!f.master.empty()) {
        const auto at = std::find(model_.joint_names.begin(), model_.joint_names.end(), f.master);
        T(i, column[at - model_.joint_names.begin()]) = f.multiplier;
      }
      q0[i] = f.offset;
    }
    if (names.empty()) throw ModelError("URDF: every joint follows a fixed mimic master; no coordinate is left");
    model_.set_coordinate_map(T, q0, names, limits);
  }

  // ---- friction ----

  // <dynamics damping friction> of every moving joint on the coordinates: a follower of
  // multiplier m adds m^2 damping and |m| friction to its master's coordinate (tau = T^T tau_tree)
  void set_friction() {
    const int n = model_.dof();
    std::vector<JointFriction> f(n);
    std::vector<bool> any(n, false);
    for (int i = 0; i < model_.tree_dof(); ++i) {
      if (model_.configuration[i] != JointConfiguration::Scalar) continue;  // a multi-dof joint's: none
      const ::urdf::JointConstSharedPtr joint = urdf_.getJoint(model_.joint_names[i]);
      if (!joint->dynamics || (joint->dynamics->damping == 0.0 && joint->dynamics->friction == 0.0)) continue;
      for (int j = 0; j < n; ++j) {
        const double m = model_.has_coordinate_map() ? model_.T(i, j) : (i == j ? 1.0 : 0.0);
        if (m == 0.0) continue;
        f[j].viscous += m * m * joint->dynamics->damping;
        f[j].coulomb_pos += std::abs(m) * joint->dynamics->friction;
        f[j].coulomb_neg = f[j].coulomb_pos;
        any[j] = true;
      }
    }
    for (int j = 0; j < n; ++j) {
      if (!any[j]) continue;
      try {
        model_.set_friction(j, f[j]);
      } catch (const ModelError& e) {
        throw ModelError(std::string("URDF <dynamics>: ") + e.what());
      }
    }
  }

  const ::urdf::ModelInterface& urdf_;
  const Options& options_;
  Model model_;
  std::vector<const ::urdf::Link*> loaded_;    // the links loaded, in order (the root excluded)
  std::vector<std::vector<std::string>> group_;  // the links of the base (0) and of body i (i + 1)
  Inertia base_inertia_;                       // the links welded to the base, in base coordinates
  std::vector<LoadWarning> warnings_;          // the mimic warnings
};

}  // namespace

Model load_string(const std::string& xml, const Options& options, std::vector<LoadWarning>* warnings) {
  if (const std::size_t n = count_links(xml); n > max_links)
    throw ModelError("URDF has " + std::to_string(n) + " <link> elements, more than robodyn reads (" +
                     std::to_string(max_links) + ")");
  const ::urdf::ModelInterfaceSharedPtr urdf = parse(xml);
  return Builder(*urdf, options).build(warnings);
}

Model load(const std::string& path, const Options& options, std::vector<LoadWarning>* warnings) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) throw ModelError("cannot read URDF file '" + path + "': no such file");
  if (fs::is_directory(status)) throw ModelError("cannot read URDF file '" + path + "': it is a directory");
  std::ifstream file(path);
  if (!file) throw ModelError("cannot read URDF file '" + path + "': " + std::strerror(errno));
  std::stringstream xml;
  xml << file.rdbuf();
  return load_string(xml.str(), options, warnings);
}

}  // namespace robodyn::urdf
