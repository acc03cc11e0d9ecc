// A model written as URDF text (robodyn::urdf::to_string). docs/architecture.md, "URDF export",
// describes what is written, what is lost and the names of the links added.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include <Eigen/Geometry>

#include "robodyn/urdf.hpp"
#include "tree_copy.hpp"

namespace robodyn::urdf {
namespace {

constexpr double largest = std::numeric_limits<double>::max();

// ---- text ----

// The shortest decimal that reads back as the same double (at most 17 significant digits).
std::string number(double x) {
  if (x == 0.0) x = 0.0;  // -0 as 0
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, x).ptr);
}

std::string triple(double a, double b, double c) { return number(a) + " " + number(b) + " " + number(c); }

std::string triple(const Vector3d& v) { return triple(v.x(), v.y(), v.z()); }

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string quoted(const std::string& name) { return "\"" + escaped(name) + "\""; }

// ---- placements ----

Placement compose(const Placement& a, const Placement& b) { return {a.R * b.R, a.R * b.p + a.p}; }

// Roll, pitch, yaw of R = R_z(yaw) R_y(pitch) R_x(roll) (URDF). Yaw comes from the first column;
// pitch and roll from R_z(yaw)^T R = R_y(pitch) R_x(roll), whose entries used here are O(1) even
// at gimbal lock (pitch = +-pi/2), so that the angles reproduce R to round-off for every R.
Vector3d rpy_of(const Matrix3d& R) {
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double pitch = std::atan2(-R(2, 0), c * R(0, 0) + s * R(1, 0));
  const double roll = std::atan2(s * R(0, 2) - c * R(1, 2), c * R(1, 1) - s * R(0, 1));
  return {roll, pitch, yaw};
}

std::string origin(const Placement& P) {
  return "<origin xyz=\"" + triple(P.p) + "\" rpy=\"" + triple(rpy_of(P.R)) + "\"/>";
}

// The joint's motion at position q: a turn about z (revolute) or a shift along z (prismatic).
Placement joint_motion(JointType type, double q) {
  if (type == JointType::Prismatic) return {Matrix3d::Identity(), q * Vector3d::UnitZ()};
  return {Eigen::AngleAxisd(q, Vector3d::UnitZ()).toRotationMatrix(), Vector3d::Zero()};
}

// ---- the coordinate map as URDF joints ----

// How tree joint i is written: moving on its own (coordinate `coordinate`), a <mimic> of the joint
// of body `master` (q_i = multiplier q_master + offset), or fixed at the constant position offset.
struct Role {
  enum class Kind { Independent, Mimic, Fixed } kind = Kind::Independent;
  int coordinate = -1;
  int master = -1;
  double multiplier = 1.0, offset = 0.0;
};

// The roles of the tree joints under q_tree = T q + q0: row e_j with offset 0 is coordinate j's
// master (the first such row), a row c e_j is a mimic of it, a zero row fixes the joint at q0.
// Any other map gives an empty result and the reason in `why`.
std::vector<Role> roles_of(const Model& model, std::string* why) {
  const int n = model.tree_dof();
  std::vector<Role> roles(n);
  if (!model.has_coordinate_map()) {
    for (int i = 0; i < n; ++i) roles[i].coordinate = i;
    return roles;
  }
  const MatrixXd& T = model.T;
  std::vector<int> master(T.cols(), -1);
  for (int i = 0; i < n; ++i) {
    const Eigen::Index nonzeros = (T.row(i).array() != 0.0).count();
    if (nonzeros > 1) {
      *why = "joint '" + model.joint_names[i] + "' moves with " + std::to_string(nonzeros) + " coordinates";
      return {};
    }
    roles[i].offset = model.q0[i];
    if (nonzeros == 0) {
      roles[i].kind = Role::Kind::Fixed;
      continue;
    }
    Eigen::Index j;
    T.row(i).cwiseAbs().maxCoeff(&j);
    roles[i].coordinate = static_cast<int>(j);
    roles[i].multiplier = T(i, j);
    if (master[j] < 0 && T(i, j) == 1.0 && model.q0[i] == 0.0) master[j] = i;
  }
  for (Eigen::Index j = 0; j < T.cols(); ++j)
    if (master[j] < 0) {
      *why = "no joint equals coordinate '" + model.coordinate_names[j] + "' (a row e_j of T with q0 = 0)";
      return {};
    }
  for (int i = 0; i < n; ++i) {
    Role& r = roles[i];
    if (r.kind == Role::Kind::Fixed || master[r.coordinate] == i) continue;
    r.kind = Role::Kind::Mimic;
    r.master = master[r.coordinate];
  }
  return roles;
}

// ---- the writer ----

class Writer {
 public:
  Writer(const Model& model, std::vector<std::string>& lost) : model_(model), lost_(lost) {
    for (const Frame& f : model.frames) link_names_.insert(f.name);
    joint_names_.insert(model.joint_names.begin(), model.joint_names.end());
    joint_names_.insert(model.multi_dof_names.begin(), model.multi_dof_names.end());
  }

  std::string write() {
    std::string why;
    roles_ = roles_of(model_, &why);
    map_written_ = !roles_.empty() || model_.tree_dof() == 0;
    if (!map_written_) {
      lost_.push_back("coordinate map q_tree = T q + q0: " + why + "; written as " +
                      std::to_string(model_.tree_dof()) + " independent joints");
      roles_.assign(model_.tree_dof(), Role{});  // independent, of no coordinate
    }
    note_unwritten();
    out_ << "<?xml version=\"1.0\"?>\n<robot name=" << quoted(model_.name) << ">\n";
    out_ << "  <link name=" << quoted(model_.frames[0].name) << "/>\n";
    for (std::size_t k = 1; k < model_.frames.size(); ++k) {
      const Frame& f = model_.frames[k];
      if (f.body >= 0 && f.name == model_.body_names[f.body]) {
        const JointConfiguration c = model_.configuration[f.body];
        if (c == JointConfiguration::Scalar) write_body(f.body);
        else if (c != JointConfiguration::Rigid) write_multi_dof(f.body);  // its later sub-bodies with it
      } else
        write_fixed(f.name, f.body < 0 ? model_.frames[0].name : model_.body_names[f.body], f.placement, "");
    }
    out_ << "</robot>\n";
    return out_.str();
  }

 private:
  // what the model holds besides the tree and URDF cannot: gravity, motors, names and limits of q
  void note_unwritten() {
    if (model_.gravity != Vector3d(0.0, 0.0, -9.81))
      lost_.push_back("gravity (" + number(model_.gravity.x()) + ", " + number(model_.gravity.y()) + ", " +
                      number(model_.gravity.z()) + "): URDF has none; pass it to from_urdf");
    if (model_.has_motors()) {
      std::string I_m;
      for (Eigen::Index k = 0; k < model_.rotor_inertia.size(); ++k)
        I_m += (k ? ", " : "") + number(model_.rotor_inertia[k]);
      lost_.push_back("motors: rotor inertias (" + I_m +
                      ") and their transmission Gamma (reflected inertia B_m): URDF has no motors");
    }
    if (!map_written_ && model_.has_friction())
      lost_.push_back("friction: it acts on the coordinates of the coordinate map, which are not written");
    if (map_written_ && model_.has_coordinate_map())
      for (int i = 0; i < model_.tree_dof(); ++i)
        if (roles_[i].kind == Role::Kind::Independent) note_master(i, roles_[i].coordinate);
  }

  // coordinate j is written as its master, joint i: under the joint's name and with its limits
  void note_master(int i, int j) {
    const std::string coordinate = "coordinate '" + model_.coordinate_names[j] + "': ";
    const std::string& joint = model_.joint_names[i];
    if (model_.coordinate_names[j] != joint) lost_.push_back(coordinate + "written as joint '" + joint + "'");
    const JointLimits &a = model_.coordinate_limits[j], &b = model_.limits[i];
    if (a.lower != b.lower || a.upper != b.upper || a.velocity != b.velocity || a.effort != b.effort)
      lost_.push_back(coordinate + "its limits differ from those of joint '" + joint + "', which are written");
  }

  // `base`, or base_2, base_3, ... : the first of them not yet used in `used`
  static std::string unique(const std::string& base, std::set<std::string>& used) {
    std::string name = base;
    for (int k = 2; used.count(name); ++k) name = base + "_" + std::to_string(k);
    used.insert(name);
    return name;
  }

  void write_link(const std::string& name, const BodyInertia* inertia) {
    if (!inertia) {
      out_ << "  <link name=" << quoted(name) << "/>\n";
      return;
    }
    const Matrix3d& I = inertia->inertia;
    out_ << "  <link name=" << quoted(name) << ">\n    <inertial>\n      <origin xyz=\"" << triple(inertia->com)
         << "\" rpy=\"0 0 0\"/>\n      <mass value=\"" << number(inertia->mass) << "\"/>\n"
         << "      <inertia ixx=\"" << number(I(0, 0)) << "\" ixy=\"" << number(I(0, 1)) << "\" ixz=\""
         << number(I(0, 2)) << "\" iyy=\"" << number(I(1, 1)) << "\" iyz=\"" << number(I(1, 2)) << "\" izz=\""
         << number(I(2, 2)) << "\"/>\n    </inertial>\n  </link>\n";
  }

  // a link welded to `parent` at `placement` by the joint `joint` (empty: "<link>_fixed")
  void write_fixed(const std::string& link, const std::string& parent, const Placement& placement, std::string joint,
                   const BodyInertia* inertia = nullptr) {
    if (joint.empty()) joint = unique(link + "_fixed", joint_names_);
    write_link(link, inertia);
    out_ << "  <joint name=" << quoted(joint) << " type=\"fixed\">\n    <parent link=" << quoted(parent)
         << "/>\n    <child link=" << quoted(link) << "/>\n    " << origin(placement) << "\n  </joint>\n";
  }

  // body i: its link (the user's body frame, with the inertia) and its joint. A revolute joint
  // whose axis misses the body frame moves a massless link "<body>_axis" (the joint frame) that
  // carries the body's link.
  void write_body(int i) {
    const Placement J = detail::joint_frame(model_, i);  // the joint frame at q = 0 in the parent's frame
    const Placement& U = model_.user_frame[i];           // the body frame in the joint frame
    const BodyInertia inertia = detail::user_inertia(model_, i);
    const std::string& body = model_.body_names[i];
    const std::string parent = detail::parent_frame(model_, i);
    const Role& role = roles_[i];
    if (role.kind == Role::Kind::Fixed) {
      write_fixed(body, parent, compose(compose(J, joint_motion(model_.joint_type[i], role.offset)), U),
                  model_.joint_names[i], &inertia);
      return;
    }
    const bool off_axis = model_.joint_type[i] == JointType::Revolute && (U.p.x() != 0.0 || U.p.y() != 0.0);
    if (off_axis) {
      const std::string axis_link = unique(body + "_axis", link_names_);
      write_link(axis_link, nullptr);
      write_joint(i, parent, axis_link, J, Vector3d::UnitZ());
      write_fixed(body, axis_link, U, "", &inertia);
    } else {
      write_link(body, &inertia);
      write_joint(i, parent, body, compose(J, U), U.R.transpose().col(2));
    }
  }

  // the multi-dof joint whose first sub-body is `first`, as the loader reads it back: a floating
  // joint at the body frame; a planar joint at the body frame with the axis whose frame the loader
  // turns by detail::rotation_z_to, the body frame off it on "<body>_axis" (as write_body's); a
  // spherical joint, which URDF lacks, as a fixed joint at the identity
  void write_multi_dof(int first) {
    const JointConfiguration c = model_.configuration[first];
    const int last = first + detail::sub_body_count(c) - 1;
    const Placement J = detail::joint_frame(model_, first);
    const Placement& U = model_.user_frame[last];
    const BodyInertia inertia = detail::user_inertia(model_, last);
    const std::string& body = model_.body_names[last];
    const std::string parent = detail::parent_frame(model_, first);
    const auto k = std::find(model_.multi_dof_first.begin(), model_.multi_dof_first.end(), first);
    const std::string& name = model_.multi_dof_names[k - model_.multi_dof_first.begin()];
    note_multi_dof(first, last, name);
    if (c == JointConfiguration::Spherical) {
      lost_.push_back("joint '" + name + "' is spherical, which URDF has not: written as a fixed joint at the identity");
      write_fixed(body, parent, compose(J, U), name, &inertia);
      return;
    }
    const bool planar = c == JointConfiguration::Planar;
    const Vector3d axis = U.R.transpose().col(2);
    const Matrix3d R = planar ? detail::rotation_z_to(axis) : Matrix3d::Identity();
    if (U.p == Vector3d::Zero() && U.R.transpose() == R) {
      write_link(body, &inertia);
      write_multi_dof_joint(name, planar, parent, body, compose(J, U), axis);
    } else {
      const std::string axis_link = unique(body + "_axis", link_names_);
      write_link(axis_link, nullptr);
      write_multi_dof_joint(name, planar, parent, axis_link, J, Vector3d::UnitZ());
      write_fixed(body, axis_link, U, "", &inertia);
    }
  }

  void write_multi_dof_joint(const std::string& name, bool planar, const std::string& parent, const std::string& child,
                             const Placement& placement, const Vector3d& axis) {
    out_ << "  <joint name=" << quoted(name) << " type=\"" << (planar ? "planar" : "floating") << "\">\n    <parent link="
         << quoted(parent) << "/>\n    <child link=" << quoted(child) << "/>\n    " << origin(placement) << "\n";
    if (planar) out_ << "    <axis xyz=\"" << triple(axis) << "\"/>\n";
    out_ << "  </joint>\n";
  }

  // what a multi-dof joint's coordinates hold that URDF's floating and planar joints cannot
  void note_multi_dof(int first, int last, const std::string& name) {
    const JointLimits& l = model_.limits[first];
    if (!std::isinf(l.lower) || !std::isinf(l.upper) || !std::isinf(l.velocity) || !std::isinf(l.effort))
      lost_.push_back("joint '" + name + "': the limits of a multi-dof joint are not written");
    for (int i = first; i <= last && model_.has_friction(); ++i) {
      const JointFriction& f = model_.friction[i];
      if (f.viscous != 0.0 || f.coulomb_pos != 0.0 || f.coulomb_neg != 0.0 || f.breakaway != 0.0 || f.sigma0 != 0.0) {
        lost_.push_back("joint '" + name + "': the friction of a multi-dof joint is not written");
        return;
      }
    }
  }

  void write_joint(int i, const std::string& parent, const std::string& child, const Placement& placement,
                   const Vector3d& axis) {
    const JointLimits& l = model_.limits[i];
    const std::string& name = model_.joint_names[i];
    const bool prismatic = model_.joint_type[i] == JointType::Prismatic;
    const bool continuous = !prismatic && std::isinf(l.lower) && std::isinf(l.upper);
    out_ << "  <joint name=" << quoted(name) << " type=\""
         << (prismatic ? "prismatic" : continuous ? "continuous" : "revolute") << "\">\n    <parent link="
         << quoted(parent) << "/>\n    <child link=" << quoted(child) << "/>\n    " << origin(placement)
         << "\n    <axis xyz=\"" << triple(axis) << "\"/>\n";
    write_limits(i, continuous);
    if (roles_[i].kind == Role::Kind::Mimic)
      out_ << "    <mimic joint=" << quoted(model_.joint_names[roles_[i].master]) << " multiplier=\""
           << number(roles_[i].multiplier) << "\" offset=\"" << number(roles_[i].offset) << "\"/>\n";
    else if (roles_[i].coordinate >= 0 && model_.has_friction())
      write_dynamics(model_.friction[roles_[i].coordinate], name);
    out_ << "  </joint>\n";
  }

  // <limit>: position limits unless continuous (finite ones: URDF has no infinite bound), effort
  // and velocity as the URDF loader reads them (0: unknown, i.e. infinite)
  void write_limits(int i, bool continuous) {
    const JointLimits& l = model_.limits[i];
    const std::string who = "joint '" + model_.joint_names[i] + "': ";
    const auto rate = [&](double value, const char* what) {
      if (value == 0.0)
        lost_.push_back(who + what + " limit 0 is written as 0, which from_urdf reads as unknown (infinite)");
      return number(std::isinf(value) ? 0.0 : value);
    };
    const std::string effort = rate(l.effort, "effort"), velocity = rate(l.velocity, "velocity");
    if (continuous) {
      if (!std::isinf(l.effort) || !std::isinf(l.velocity))
        out_ << "    <limit effort=\"" << effort << "\" velocity=\"" << velocity << "\"/>\n";
      return;
    }
    if (std::isinf(l.lower) || std::isinf(l.upper))
      lost_.push_back(who + "its infinite position limit is written as +-" + number(largest) +
                      " (URDF's revolute and prismatic joints need finite limits)");
    out_ << "    <limit lower=\"" << number(std::isinf(l.lower) ? -largest : l.lower) << "\" upper=\""
         << number(std::isinf(l.upper) ? largest : l.upper) << "\" effort=\"" << effort << "\" velocity=\""
         << velocity << "\"/>\n";
  }

  // <dynamics damping friction>: viscous and symmetric Coulomb friction; the rest is reported
  void write_dynamics(const JointFriction& f, const std::string& joint) {
    const std::string who = "friction of joint '" + joint + "': ";
    double coulomb = f.coulomb_pos;
    if (f.kind == JointFriction::Kind::LuGre) {
      lost_.push_back(who + "LuGre (sigma0 " + number(f.sigma0) + ", sigma1 " + number(f.sigma1) +
                      ") is written as viscous and Coulomb friction without the bristle state");
    } else if (f.coulomb_pos != f.coulomb_neg) {
      coulomb = 0.5 * (f.coulomb_pos + f.coulomb_neg);
      lost_.push_back(who + "asymmetric Coulomb levels " + number(f.coulomb_pos) + " and " + number(f.coulomb_neg) +
                      " are written as their mean " + number(coulomb));
    }
    if (f.breakaway > 0.0)
      lost_.push_back(who + "the Stribeck term (breakaway " + number(f.breakaway) + ", velocity " +
                      number(f.stribeck_velocity) + ") is not written");
    if (f.smoothing > 0.0)
      lost_.push_back(who + "the smoothing tanh(v / " + number(f.smoothing) + ") is written as sgn(v)");
    if (f.viscous == 0.0 && coulomb == 0.0) return;
    out_ << "    <dynamics damping=\"" << number(f.viscous) << "\" friction=\"" << number(coulomb) << "\"/>\n";
  }

  const Model& model_;
  std::vector<std::string>& lost_;
  std::vector<Role> roles_;
  bool map_written_ = true;  // the coordinate map is written (as <mimic> and fixed joints, or none)
  std::set<std::string> link_names_, joint_names_;  // names used so far, for the links and joints added
  std::ostringstream out_;
};

}  // namespace

std::string to_string(const Model& model, std::vector<std::string>* lost) {
  std::vector<std::string> unwritten;
  const std::string text = Writer(model, unwritten).write();
  if (lost) *lost = std::move(unwritten);
  return text;
}

}  // namespace robodyn::urdf
