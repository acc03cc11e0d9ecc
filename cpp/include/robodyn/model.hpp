// The constant description of a robot: a kinematic tree of bodies, each moved by one joint
// (revolute, prismatic, or a multi-dof free-flyer, spherical or planar joint), with fixed links
// merged into their parents.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robodyn/spatial.hpp"

namespace robodyn {

/// Thrown when a model is built from invalid data (checked at build time).
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// A joint's kind. Revolute and prismatic joints have one coordinate; a free-flyer (nq 7, nv 6), a
/// spherical joint (nq 4, nv 3) and a planar joint (nq 4, nv 3) have the configurations and
/// velocities of Pinocchio's JointModelFreeFlyer, JointModelSpherical and JointModelPlanar
/// (docs/math.md §1.6).
enum class JointType { Revolute, Prismatic, FreeFlyer, Spherical, Planar };

/// How a body's placement follows the configuration q (docs/math.md §1.6). A multi-dof joint
/// moves a chain of sub-bodies at one origin, one per velocity coordinate: the first is placed by
/// the joint's configuration (FreeFlyer, Spherical, Planar: nq 7, 4, 4 entries of q), the others
/// are Rigid, fixed to the first; the last carries the body. A 1-dof joint's body is Scalar.
enum class JointConfiguration : unsigned char { Scalar, FreeFlyer, Spherical, Planar, Rigid };

/// What the builders require of inertial parameters: Physical, finite values that a rigid body
/// can have (validate_inertia); Finite, finite values with mass >= 0 only (a robot file's body
/// as written, whose consistency its loader reports: urdf::load).
enum class InertiaCheck { Physical, Finite };

/// Position, velocity and effort limits of one joint (infinite when unknown).
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
};

/// Inertial parameters of a body in its own frame: mass, centre of mass, and the
/// rotational inertia about the centre of mass.
struct BodyInertia {
  double mass = 0.0;
  Vector3d com = Vector3d::Zero();
  Matrix3d inertia = Matrix3d::Zero();
};

/// Friction torque at one joint, opposing the joint velocity v (docs/math.md §2).
/// Static kind: F_V v + (F_C + (F_S - F_C) exp(-|v / v_s|^delta)) s(v), with F_C = F_C+ for
/// v > 0 and F_C- for v < 0, s = sgn, or tanh(v / epsilon) when `smoothing` epsilon > 0; the
/// Stribeck term is absent while `breakaway` F_S is 0. LuGre kind (one internal state z):
/// dz/dt = v - sigma0 |v| z / g(v), g(v) = F_C + (F_S - F_C) exp(-(v / v_s)^2),
/// tau_f = sigma0 z + sigma1 dz/dt + F_V v; its steady state (dz/dt = 0) is g(v) sgn(v) + F_V v.
/// All levels are magnitudes, >= 0.
struct JointFriction {
  enum class Kind { Static, LuGre };
  Kind kind = Kind::Static;
  double viscous = 0.0;            // F_V (LuGre: sigma2)
  double coulomb_pos = 0.0;        // F_C+ (LuGre: F_C, both directions)
  double coulomb_neg = 0.0;        // F_C-
  double breakaway = 0.0;          // F_S: Stribeck peak and stiction level (0: none)
  double stribeck_velocity = 0.0;  // v_s > 0 when breakaway > 0
  double stribeck_exponent = 2.0;  // delta
  double smoothing = 0.0;          // epsilon of tanh(v / epsilon); 0: sgn(v)
  double sigma0 = 0.0, sigma1 = 0.0;  // LuGre bristle stiffness and damping
};

/// Placement of a child frame in a parent frame: rotation R (child axes in parent
/// coordinates) and origin p (in parent coordinates).
struct Placement {
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
};

/// A named frame rigidly attached to a body (body = -1: the fixed base).
/// `placement` is relative to the body frame as the user defined it.
struct Frame {
  std::string name;
  int body = -1;
  Placement placement;
};

/// Kinematic tree. Bodies are numbered 0..nbodies()-1 with parent[i] < i (-1: base).
/// Every joint is re-expressed at build time so that it moves about the local z axis
/// of its body's internal frame, whose origin lies on the joint axis; `user_frame[i]`
/// places the body frame the user defined (URDF link frame, DH frame, ...) in it. A multi-dof
/// joint is a chain of sub-bodies, one per velocity coordinate (JointConfiguration), so that
/// the tree has one body per velocity coordinate: nbodies() = tree_dof() = nv.
///
/// The robot's N independent coordinates q map to the tree's joint coordinates through a
/// constant coordinate map q_tree = T q + q_0 (docs/design.md §3; none: T = I). Motors add the
/// reflected inertia B_m = Gamma^T diag(I_m) Gamma (theta_m = Gamma q) and joint friction
/// acts on q: every algorithm evaluates the whole model, tau = T^T tau_tree + B_m qdd + tau_f.
class Model {
 public:
  explicit Model(const std::string& base_name = "base");

  /// Adds a body moved by a joint. `parent` names a frame (a body, a merged fixed
  /// link or the base); `joint_placement` places the joint frame in that frame;
  /// `axis` is the joint axis in the joint frame; `body_placement` places the body
  /// frame in the moving joint frame (identity in URDF). `inertia` is given in the body
  /// frame and checked by `check`. Returns the body index. A FreeFlyer, Spherical or Planar joint
  /// ignores `axis` (the planar joint moves in the joint frame's x-y plane) and adds its
  /// sub-bodies, named `name` + "_" + the coordinate (tx, ty, tz, rx, ry, rz), the last one
  /// `name`; its coordinates are named `joint_name` + the same suffix. Returns the last body.
  int add_body(const std::string& name, const std::string& parent, const std::string& joint_name,
               JointType type, const Vector3d& axis, const Placement& joint_placement,
               const BodyInertia& inertia, const JointLimits& limits = {},
               const Placement& body_placement = {}, InertiaCheck check = InertiaCheck::Physical);

  /// Adds a link welded to `parent`: its inertia (a massless link's rotational inertia too) is
  /// merged into the moving body that carries it and it stays reachable as a frame. Returns the
  /// frame index.
  int add_fixed_body(const std::string& name, const std::string& parent, const Placement& placement,
                     const BodyInertia& inertia, InertiaCheck check = InertiaCheck::Physical);

  /// Adds a massless named frame (a tool point, a sensor).
  int add_frame(const std::string& name, const std::string& parent, const Placement& placement);

  void set_gravity(const Vector3d& gravity);

  /// q_tree = T q + q0 with T (tree_dof x N) of full column rank; `names` and `limits`
  /// describe the N coordinates. Clears motors and friction (they act on q). A multi-dof joint
  /// keeps its coordinates: the rows and columns of its sub-bodies i are e_i, q0_i = 0 (the map
  /// acts on the velocities, and on the configurations of 1-dof joints only).
  void set_coordinate_map(const MatrixXd& T, const VectorXd& q0, const std::vector<std::string>& names,
                          const std::vector<JointLimits>& limits);

  /// Motors with rotor inertias I_m (> 0) and transmission theta_m = Gamma q (Gamma: motors x
  /// N, full row rank; diag(n_r) for plain reduction gears): B_m = Gamma^T diag(I_m) Gamma.
  void set_motors(const VectorXd& rotor_inertia, const MatrixXd& Gamma);

  /// Friction on coordinate i.
  void set_friction(int i, const JointFriction& friction);

  int dof() const { return has_coordinate_map() ? static_cast<int>(T.cols()) : tree_dof(); }
  int nv() const { return dof(); }
  /// The size of the configuration q: nv plus one per spherical or planar joint and per free-flyer.
  int nq() const { return dof() + static_cast<int>(multi_dof_first.size()); }
  bool has_multi_dof_joints() const { return !multi_dof_first.empty(); }
  int tree_dof() const { return static_cast<int>(parent.size()); }
  int nbodies() const { return static_cast<int>(parent.size()); }
  int frame_id(const std::string& name) const;  // throws ModelError if unknown
  bool has_frame(const std::string& name) const;
  double total_mass() const;
  bool has_coordinate_map() const { return T.size() > 0; }
  bool has_motors() const { return rotor_inertia.size() > 0; }
  bool has_friction() const { return !friction.empty(); }
  /// ABA applies: no coordinate map and a diagonal B_m (armature).
  bool is_tree() const;

  // ---- the tree, one entry per body (read-only for algorithms) ----
  std::vector<int> parent;
  std::vector<JointType> joint_type;  // Revolute or Prismatic: the body's motion (a sub-body's too)
  std::vector<JointConfiguration> configuration;
  std::vector<int> joint_first;      // the last sub-body of a multi-dof joint: the joint's first body; else i
  std::vector<Vector6d> joint_motion;  // S_i in the internal frame of its joint's last body
  std::vector<int> multi_dof_first;  // the first body of each multi-dof joint, in order
  std::vector<std::string> multi_dof_names;  // and its joint's name
  std::vector<Transform> X_tree;     // ^i X_parent(i) at q = 0, internal frames
  std::vector<Inertia> I;            // spatial inertia in the internal frame (merged links included)
  std::vector<Placement> user_frame; // the user's body frame in the internal frame
  std::vector<std::string> body_names, joint_names;
  std::vector<Vector3d> joint_axis;  // as given by the user, unit, in the joint frame
  std::vector<JointLimits> limits;
  std::vector<Frame> frames;         // frames[0] is the base; then every body and fixed link
  int end_effector = 0;              // default frame of jacobian(): the last body added, or set by builders
  Vector3d gravity = Vector3d(0.0, 0.0, -9.81);
  std::string name;                  // the robot's name (URDF <robot name>), may be empty

  // ---- the coordinates q (N), motors and friction ----
  MatrixXd T;                        // coordinate map (empty: identity)
  VectorXd q0;                       // its offset (tree_dof)
  std::vector<std::string> coordinate_names;  // N names (the joint names without a map)
  std::vector<JointLimits> coordinate_limits;  // N limits
  VectorXd rotor_inertia;            // I_m per motor (empty: no motors)
  MatrixXd Gamma;                    // theta_m = Gamma q
  MatrixXd B_m;                      // reflected rotor inertia, N x N (empty: none)
  std::vector<JointFriction> friction;  // per coordinate (empty: none)

 private:
  void require_multi_dof_kept(const MatrixXd& T, const VectorXd& q0) const;  // set_coordinate_map's check
  Placement internal_placement_(int frame) const;  // frame placement in its body's internal frame
  void check_new_body_(const std::string& name, const std::string& joint_name, const JointLimits& limits) const;
  void push_body_(const std::string& name, int parent_body, const std::string& joint_name, JointType type,
                  JointConfiguration config, const Transform& X, const Inertia& inertia, const Placement& user,
                  const Vector3d& axis, const JointLimits& limits, int first);
  int add_multi_dof_body_(const std::string& name, int frame, const std::string& joint_name, JointType type,
                          const Placement& joint_placement, const BodyInertia& inertia, const JointLimits& limits,
                          const Placement& body_placement);
};

/// The kinematic tree of `model` alone, one coordinate per joint: bodies, frames, gravity and end
/// effector, without coordinate map, motors or friction (q_tree of `model` are its coordinates).
Model tree_model(const Model& model);

/// Throws ModelError unless the inertial parameters are physical: finite, mass >= 0,
/// inertia symmetric, positive semi-definite and obeying the triangle inequalities of
/// principal moments (rods, point masses and massless links pass), to 1e-9 max(1, |I|).
void validate_inertia(const std::string& body, const BodyInertia& inertia);

/// Throws ModelError unless the inertial parameters are finite with mass >= 0 and a symmetric
/// inertia tensor: what every body needs, physical or not.
void validate_inertia_values(const std::string& body, const BodyInertia& inertia);

/// How far a rotational inertia about the centre of mass is from one a rigid body can have:
/// its principal moments l1 <= l2 <= l3 must satisfy l1 >= 0 and l1 + l2 >= l3. `what` says
/// which condition fails and by how much (empty: none fails by more than `tolerance`), `size`
/// is the amount, -l1 or l3 - l1 - l2 (kg m^2).
struct InertiaViolation {
  std::string what;
  double size = 0.0;
};
InertiaViolation inertia_violation(const Matrix3d& inertia, double tolerance);

}  // namespace robodyn
