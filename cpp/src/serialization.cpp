// robodyn's binary model format (serialization.hpp; docs/architecture.md, "Serialization").
// Each record's writer and reader sit side by side, so that they stay mirror images.
//
// Version 2, after the magic "\x89robodyn" and the version (uint32):
//   name (string), gravity (3 f64)
//   bodies: a count n, then per body its name and joint name (strings), parent, joint type
//     (int32; 0 revolute, 1 prismatic) and configuration (int32; 0 scalar, 1 free-flyer,
//     2 spherical, 3 planar: a multi-dof joint's first sub-body, 4 rigid: its later ones),
//     X_tree's E (9 f64, row by row) and r (3), the spatial
//     inertia's m (1), h (3) and I (9), the user frame's R (9) and p (3), the joint axis (3) and
//     the limits lower, upper, velocity, effort (4)
//   frames: a count, then per frame its name (string), body (int32), R (9 f64) and p (3)
//   end effector (int32)
//   coordinate map: a count N (0: none), then T (n x N f64, row by row), q0 (n), and per
//     coordinate its name (string) and limits (4 f64)
//   motors: a count (0: none), then the rotor inertias (1 f64 each) and Gamma (motors x N)
//   friction: a count (0, or one per coordinate), then per coordinate its kind (int32; 0 static,
//     1 LuGre) and viscous, coulomb_pos, coulomb_neg, breakaway, stribeck_velocity,
//     stribeck_exponent, smoothing, sigma0, sigma1 (9 f64)
// Derived, not stored: B_m, without a coordinate map coordinate_names and coordinate_limits (the
// joints' names and limits), and the multi-dof joints' joint_first, joint_motion, multi_dof_first and
// multi_dof_names (from the configurations, joint types and axes of their sub-bodies, which are checked).
#include "robodyn/serialization.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "format.hpp"
#include "tree_copy.hpp"

namespace robodyn {
namespace {

using detail::fmt;
using Eigen::Index;

constexpr std::string_view magic("\x89robodyn", 8);

// The invariants that the builders establish up to rounding (orthonormal rotations, unit axes,
// symmetric inertias) hold to this tolerance: the builders accept each placement to 1e-9 and
// compose placements along chains of frames.
constexpr double rounding = 1e-6;

// The fewest bytes of one entry of each list, against which its count is checked
constexpr std::size_t f64_bytes = 8, i32_bytes = 4, string_bytes = 8;
constexpr std::size_t limits_bytes = 4 * f64_bytes;
constexpr std::size_t body_bytes = 2 * string_bytes + 3 * i32_bytes + 40 * f64_bytes + limits_bytes;
constexpr std::size_t frame_bytes = string_bytes + i32_bytes + 12 * f64_bytes;
constexpr std::size_t friction_bytes = i32_bytes + 9 * f64_bytes;

// ---- little-endian numbers and length-prefixed strings ----

class Writer {
 public:
  Writer() : bytes_(magic) { u32(model_format_version); }

  void u32(std::uint32_t x) { little_endian(x, 4); }
  void i32(int x) { u32(static_cast<std::uint32_t>(x)); }
  void count(std::size_t n) { little_endian(n, 8); }
  void f64(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    little_endian(bits, 8);
  }
  void text(const std::string& s) {
    count(s.size());
    bytes_ += s;
  }
  template <typename Derived>
  void numbers(const Eigen::DenseBase<Derived>& x) {  // row by row
    for (Index i = 0; i < x.rows(); ++i)
      for (Index j = 0; j < x.cols(); ++j) f64(x(i, j));
  }
  std::string bytes() && { return std::move(bytes_); }

 private:
  void little_endian(std::uint64_t x, int size) {
    for (int k = 0; k < size; ++k) bytes_.push_back(static_cast<char>((x >> (8 * k)) & 0xffu));
  }

  std::string bytes_;
};

// Every read checks the bytes that remain; errors name the record being read (at()) and the field.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}

  void at(std::string record) { record_ = std::move(record); }

  std::uint32_t u32(const char* field) { return static_cast<std::uint32_t>(little_endian(take(field, 4))); }
  int i32(const char* field) {
    const std::uint32_t bits = u32(field);
    std::int32_t x;
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }
  double f64(const char* field) { return to_double(take(field, f64_bytes)); }

  /// A count of entries of at least `each` bytes, refused when the remaining bytes cannot hold them.
  std::size_t count(const char* field, std::size_t each) {
    const std::size_t at = position_;
    const std::uint64_t n = little_endian(take(field, 8));
    if (n > remaining() / each)
      fail(at, field, "the count " + std::to_string(n) + " does not fit in the " + std::to_string(remaining()) +
                      " bytes that remain (at least " + std::to_string(each) + " each)");
    return static_cast<std::size_t>(n);
  }
  std::string text(const char* field) {
    const std::size_t at = position_;
    const std::uint64_t length = little_endian(take(field, 8));
    if (length > remaining())
      fail(at, field, "the length " + std::to_string(length) + " exceeds the " + std::to_string(remaining()) +
                      " bytes that remain");
    return std::string(take(field, static_cast<std::size_t>(length)));
  }

  template <typename Matrix>
  Matrix numbers(const char* field) {
    Matrix x;
    fill(x, field);
    return x;
  }
  MatrixXd matrix(Index rows, Index cols, const char* field) {
    require(field, static_cast<std::size_t>(rows * cols) * f64_bytes);  // before allocating
    MatrixXd x(rows, cols);
    fill(x, field);
    return x;
  }
  VectorXd vector(Index size, const char* field) { return matrix(size, 1, field); }

  std::string_view take(const char* field, std::size_t size) {
    require(field, size);
    const std::string_view out = bytes_.substr(position_, size);
    position_ += size;
    return out;
  }
  void finish() const {
    if (remaining() > 0)
      throw ModelError("trailing data: " + std::to_string(remaining()) + " byte(s) after the end of the model at byte " +
                       std::to_string(position_));
  }

  /// Refuses the record read last: a value the builders would not accept.
  [[noreturn]] void refuse(const std::string& what) const { throw ModelError(record_ + ": " + what); }

 private:
  std::size_t remaining() const { return bytes_.size() - position_; }

  void require(const char* field, std::size_t size) const {
    if (size > remaining())
      fail(position_, field, "truncated: needs " + std::to_string(size) + " bytes, " + std::to_string(remaining()) + " remain");
  }

  // the field that starts at byte `at` cannot be read
  [[noreturn]] void fail(std::size_t at, const char* field, const std::string& what) const {
    throw ModelError(record_ + ", " + field + " at byte " + std::to_string(at) + ": " + what);
  }

  template <typename Derived>
  void fill(Eigen::DenseBase<Derived>& x, const char* field) {  // row by row
    const std::string_view s = take(field, static_cast<std::size_t>(x.size()) * f64_bytes);
    for (Index i = 0; i < x.rows(); ++i)
      for (Index j = 0; j < x.cols(); ++j) x(i, j) = to_double(s.substr((i * x.cols() + j) * f64_bytes, f64_bytes));
  }

  static std::uint64_t little_endian(std::string_view s) {
    std::uint64_t x = 0;
    for (std::size_t k = 0; k < s.size(); ++k) x |= std::uint64_t{static_cast<unsigned char>(s[k])} << (8 * k);
    return x;
  }
  static double to_double(std::string_view s) {
    const std::uint64_t bits = little_endian(s);
    double x;
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }

  std::string_view bytes_;
  std::size_t position_ = 0;
  std::string record_ = "header";
};

// ---- what the builders require of the stored fields ----

void check_finite(const Reader& in, const std::string& what, const Eigen::Ref<const MatrixXd>& x) {
  if (!x.allFinite()) in.refuse(what + " must be finite");
}

void check_placement(const Reader& in, const std::string& what, const Matrix3d& R, const Vector3d& p) {
  check_finite(in, what + " rotation", R);
  check_finite(in, what + " origin", p);
  const double error = (R.transpose() * R - Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (error > rounding || R.determinant() < 0.0)
    in.refuse(what + " rotation is not a proper rotation matrix (|R^T R - I| = " + fmt(error) +
              ", det R = " + fmt(R.determinant()) + ")");
}

void check_inertia(const Reader& in, const Inertia& I) {
  if (!std::isfinite(I.m) || I.m < 0.0) in.refuse("mass " + fmt(I.m) + " must be finite and non-negative");
  check_finite(in, "first moment h", I.h);
  check_finite(in, "rotational inertia", I.I);
  if ((I.I - I.I.transpose()).cwiseAbs().maxCoeff() > rounding * std::max(1.0, I.I.cwiseAbs().maxCoeff()))
    in.refuse("rotational inertia is not symmetric");
}

void check_limits(const Reader& in, const JointLimits& l) {
  if (std::isnan(l.lower) || std::isnan(l.upper) || l.lower > l.upper)
    in.refuse("limits: lower " + fmt(l.lower) + " > upper " + fmt(l.upper) + " (or NaN)");
  if (!(l.velocity >= 0.0) || !(l.effort >= 0.0))
    in.refuse("velocity and effort limits must be non-negative, got " + fmt(l.velocity) + " and " + fmt(l.effort));
}

// ---- the records ----

void write_limits(Writer& out, const JointLimits& l) {
  for (double x : {l.lower, l.upper, l.velocity, l.effort}) out.f64(x);
}

JointLimits read_limits(Reader& in) {
  // a braced list is evaluated left to right: the fields in the order written
  return JointLimits{in.f64("lower limit"), in.f64("upper limit"), in.f64("velocity limit"), in.f64("effort limit")};
}

void write_body(Writer& out, const Model& model, int i) {
  out.text(model.body_names[i]);
  out.text(model.joint_names[i]);
  out.i32(model.parent[i]);
  out.i32(model.joint_type[i] == JointType::Prismatic ? 1 : 0);
  out.i32(static_cast<int>(model.configuration[i]));
  out.numbers(model.X_tree[i].E);
  out.numbers(model.X_tree[i].r);
  out.f64(model.I[i].m);
  out.numbers(model.I[i].h);
  out.numbers(model.I[i].I);
  out.numbers(model.user_frame[i].R);
  out.numbers(model.user_frame[i].p);
  out.numbers(model.joint_axis[i]);
  write_limits(out, model.limits[i]);
}

// Body i, whose parent comes before it; its name is checked with the frames' (read_frames)
void read_body(Reader& in, Model& model, int i) {
  in.at("body " + std::to_string(i));
  const std::string name = in.text("name");
  in.at("body " + std::to_string(i) + " '" + name + "'");
  const std::string joint_name = in.text("joint name");
  const int parent = in.i32("parent");
  if (parent < -1 || parent >= i)
    in.refuse("parent " + std::to_string(parent) + " is neither the base (-1) nor a body before it");
  const int type = in.i32("joint type");
  if (type != 0 && type != 1) in.refuse("joint type " + std::to_string(type) + " is not 0 (revolute) or 1 (prismatic)");
  const int configuration = in.i32("configuration");
  if (configuration < 0 || configuration > static_cast<int>(JointConfiguration::Rigid))
    in.refuse("configuration " + std::to_string(configuration) + " is not 0 to 4");
  const Transform X{in.numbers<Matrix3d>("X_tree rotation"), in.numbers<Vector3d>("X_tree origin")};
  check_placement(in, "X_tree", X.E, X.r);
  const Inertia I{in.f64("mass"), in.numbers<Vector3d>("first moment"), in.numbers<Matrix3d>("rotational inertia")};
  check_inertia(in, I);
  const Placement U{in.numbers<Matrix3d>("user frame rotation"), in.numbers<Vector3d>("user frame origin")};
  check_placement(in, "user frame", U.R, U.p);
  const Vector3d axis = in.numbers<Vector3d>("joint axis");
  check_finite(in, "joint axis", axis);
  if (std::abs(axis.norm() - 1.0) > rounding) in.refuse("joint axis has norm " + fmt(axis.norm()) + ", not 1");
  const JointLimits limits = read_limits(in);
  check_limits(in, limits);

  model.body_names.push_back(name);
  model.joint_names.push_back(joint_name);
  model.parent.push_back(parent);
  model.joint_type.push_back(type == 1 ? JointType::Prismatic : JointType::Revolute);
  model.configuration.push_back(static_cast<JointConfiguration>(configuration));
  model.joint_first.push_back(i);
  model.joint_motion.push_back(Vector6d::Zero());
  model.joint_motion.back()[type == 1 ? 5 : 2] = 1.0;
  model.X_tree.push_back(X);
  model.I.push_back(I);
  model.user_frame.push_back(U);
  model.joint_axis.push_back(axis);
  model.limits.push_back(limits);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The multi-dof joint whose first sub-body is `first`: its sub-bodies must follow as add_body makes
// them (each the child of the one before, rigid, of the joint's types and axes, the joint names
// "<joint>_<suffix>"); gives them their joint_first and joint_motion. Returns the next body.
int read_multi_dof_joint(Reader& in, Model& model, int first) {
  const JointConfiguration c = model.configuration[first];
  const detail::SubBody* subs = detail::sub_bodies(c);
  const int m = detail::sub_body_count(c);
  in.at("body " + std::to_string(first) + " '" + model.body_names[first] + "'");
  const std::string suffix = std::string("_") + subs[0].suffix;
  if (!ends_with(model.joint_names[first], suffix))
    in.refuse("the joint name of a multi-dof joint's first sub-body must end in '" + suffix + "'");
  const std::string joint = model.joint_names[first].substr(0, model.joint_names[first].size() - suffix.size());
  if (first + m > model.nbodies()) in.refuse("the multi-dof joint '" + joint + "' lacks sub-bodies");
  for (int k = 0; k < m; ++k) {
    const int i = first + k;
    in.at("body " + std::to_string(i) + " '" + model.body_names[i] + "'");
    if (k > 0 && (model.configuration[i] != JointConfiguration::Rigid || model.parent[i] != i - 1))
      in.refuse("sub-body " + std::to_string(k) + " of the multi-dof joint '" + joint +
                "' must be rigid and the child of the body before it");
    if (model.joint_type[i] != subs[k].type || model.joint_axis[i] != Vector3d::Unit(subs[k].axis) ||
        model.joint_names[i] != joint + "_" + subs[k].suffix)
      in.refuse("sub-body " + std::to_string(k) + " of the multi-dof joint '" + joint + "' must be joint '" + joint +
                "_" + subs[k].suffix + "' of its type and axis");
    model.joint_motion[i].setZero();
    model.joint_motion[i][subs[k].type == JointType::Revolute ? subs[k].axis : 3 + subs[k].axis] = 1.0;
  }
  model.joint_first[first + m - 1] = first;
  model.multi_dof_first.push_back(first);
  model.multi_dof_names.push_back(joint);
  return first + m;
}

// The multi-dof joints, from their sub-bodies' configurations
void read_multi_dof_joints(Reader& in, Model& model) {
  for (int i = 0; i < model.nbodies();) {
    const JointConfiguration c = model.configuration[i];
    if (c == JointConfiguration::Scalar) {
      ++i;
    } else if (c == JointConfiguration::Rigid) {
      in.at("body " + std::to_string(i) + " '" + model.body_names[i] + "'");
      in.refuse("a rigid sub-body must follow the first sub-body of a multi-dof joint");
    } else {
      i = read_multi_dof_joint(in, model, i);
    }
  }
}

void write_tree(Writer& out, const Model& model) {
  out.count(model.nbodies());
  for (int i = 0; i < model.nbodies(); ++i) write_body(out, model, i);
}

void read_tree(Reader& in, Model& model) {
  in.at("tree");
  const std::size_t n = in.count("body count", body_bytes);
  for (std::size_t i = 0; i < n; ++i) read_body(in, model, static_cast<int>(i));
  read_multi_dof_joints(in, model);
  std::set<std::string> joints;
  for (int i = 0; i < model.nbodies(); ++i)
    if (!joints.insert(model.joint_names[i]).second) {
      in.at("body " + std::to_string(i) + " '" + model.body_names[i] + "'");
      in.refuse("joint name '" + model.joint_names[i] + "' is already used by another joint");
    }
}

void write_frames(Writer& out, const Model& model) {
  out.count(model.frames.size());
  for (const Frame& f : model.frames) {
    out.text(f.name);
    out.i32(f.body);
    out.numbers(f.placement.R);
    out.numbers(f.placement.p);
  }
  out.i32(model.end_effector);
}

bool is_identity(const Placement& P) { return P.R == Matrix3d::Identity() && P.p == Vector3d::Zero(); }

// Frame k, as the builders make frames: 0 the base; body b's frame (its name, at the identity),
// where body b is created; every other frame named uniquely, on the base or a body created before it
void read_frame(Reader& in, Model& model, std::size_t k, int& bodies_created, std::set<std::string>& names) {
  in.at("frame " + std::to_string(k));
  Frame f;
  f.name = in.text("name");
  in.at("frame " + std::to_string(k) + " '" + f.name + "'");
  f.body = in.i32("body");
  f.placement = Placement{in.numbers<Matrix3d>("rotation"), in.numbers<Vector3d>("origin")};
  check_placement(in, "placement", f.placement.R, f.placement.p);
  if (k > 0 && f.name.empty()) in.refuse("the name is empty");
  if (!names.insert(f.name).second) in.refuse("the name is already used by another frame");
  const bool is_body = k > 0 && f.body == bodies_created && bodies_created < model.nbodies() &&
                       f.name == model.body_names[f.body];
  if (k == 0 && (f.body != -1 || !is_identity(f.placement)))
    in.refuse("frame 0 (the base) must be on body -1 at the identity, got body " + std::to_string(f.body));
  if (is_body && !is_identity(f.placement)) in.refuse("the frame of a body must be at the identity");
  if (!is_body && (f.body < -1 || f.body >= bodies_created))
    in.refuse("body " + std::to_string(f.body) + " is neither the base (-1) nor a body created before the frame (" +
              std::to_string(bodies_created) + " are)");
  bodies_created += is_body;
  model.frames.push_back(std::move(f));
}

void read_frames(Reader& in, Model& model) {
  in.at("frames");
  const std::size_t count = in.count("frame count", frame_bytes);
  if (count == 0) in.refuse("no frames: frame 0 is the base");
  model.frames.clear();
  int bodies_created = 0;
  std::set<std::string> names;
  for (std::size_t k = 0; k < count; ++k) read_frame(in, model, k, bodies_created, names);
  in.at("frames");
  if (bodies_created < model.nbodies())
    in.refuse("body " + std::to_string(bodies_created) + " '" + model.body_names[bodies_created] +
              "' has no frame of its name (the bodies' frames come in body order)");
  model.end_effector = in.i32("end effector");
  if (model.end_effector < 0 || model.end_effector >= static_cast<int>(count))
    in.refuse("end effector " + std::to_string(model.end_effector) + " is not a frame (0 to " +
              std::to_string(count - 1) + ")");
}

void write_coordinates(Writer& out, const Model& model) {
  out.count(model.has_coordinate_map() ? model.dof() : 0);
  if (!model.has_coordinate_map()) return;
  out.numbers(model.T);
  out.numbers(model.q0);
  for (int j = 0; j < model.dof(); ++j) {
    out.text(model.coordinate_names[j]);
    write_limits(out, model.coordinate_limits[j]);
  }
}

// The coordinate map through the builder, which checks it; without one, q = q_tree
void read_coordinates(Reader& in, Model& model) {
  in.at("coordinate map");
  const Index n = model.tree_dof();
  const std::size_t N = in.count("coordinate count", (n + 4) * f64_bytes + string_bytes);
  if (N == 0) {
    model.coordinate_names = model.joint_names;
    model.coordinate_limits = model.limits;
    return;
  }
  const MatrixXd T = in.matrix(n, static_cast<Index>(N), "T");
  const VectorXd q0 = in.vector(n, "q0");
  std::vector<std::string> names;
  std::vector<JointLimits> limits;
  for (std::size_t j = 0; j < N; ++j) {
    in.at("coordinate " + std::to_string(j));
    names.push_back(in.text("name"));
    limits.push_back(read_limits(in));
  }
  model.set_coordinate_map(T, q0, names, limits);
}

void write_motors(Writer& out, const Model& model) {
  out.count(model.rotor_inertia.size());
  if (!model.has_motors()) return;
  out.numbers(model.rotor_inertia);
  out.numbers(model.Gamma);
}

// The motors through the builder, which checks them and computes B_m
void read_motors(Reader& in, Model& model) {
  in.at("motors");
  const std::size_t motors = in.count("motor count", (1 + model.dof()) * f64_bytes);
  if (motors == 0) return;
  const VectorXd rotor_inertia = in.vector(static_cast<Index>(motors), "rotor inertia");
  model.set_motors(rotor_inertia, in.matrix(static_cast<Index>(motors), model.dof(), "Gamma"));
}

void write_friction(Writer& out, const Model& model) {
  out.count(model.friction.size());
  for (const JointFriction& f : model.friction) {
    out.i32(f.kind == JointFriction::Kind::LuGre ? 1 : 0);
    for (double x : {f.viscous, f.coulomb_pos, f.coulomb_neg, f.breakaway, f.stribeck_velocity, f.stribeck_exponent,
                     f.smoothing, f.sigma0, f.sigma1})
      out.f64(x);
  }
}

// Each coordinate's friction through the builder, which checks it
void read_friction(Reader& in, Model& model) {
  in.at("friction");
  const std::size_t count = in.count("friction count", friction_bytes);
  if (count != 0 && count != static_cast<std::size_t>(model.dof()))
    in.refuse("friction is given for " + std::to_string(count) + " coordinates, not 0 or all " +
              std::to_string(model.dof()));
  for (std::size_t i = 0; i < count; ++i) {
    in.at("friction of coordinate " + std::to_string(i));
    const int kind = in.i32("kind");
    if (kind != 0 && kind != 1) in.refuse("kind " + std::to_string(kind) + " is not 0 (static) or 1 (LuGre)");
    const JointFriction f{kind == 1 ? JointFriction::Kind::LuGre : JointFriction::Kind::Static,
                          in.f64("viscous"), in.f64("coulomb_pos"), in.f64("coulomb_neg"), in.f64("breakaway"),
                          in.f64("stribeck_velocity"), in.f64("stribeck_exponent"), in.f64("smoothing"),
                          in.f64("sigma0"), in.f64("sigma1")};
    model.set_friction(static_cast<int>(i), f);
  }
}

void read_header(Reader& in, std::string_view bytes) {
  if (bytes.substr(0, magic.size()) != magic.substr(0, bytes.size()))
    in.refuse("not a robodyn model (it does not start with the magic bytes \\x89robodyn)");
  in.take("magic", magic.size());
  const std::uint32_t version = in.u32("format version");
  if (version != model_format_version)
    in.refuse("format version " + std::to_string(version) + " is unknown; this robodyn reads version " +
              std::to_string(model_format_version));
}

Model read_model(Reader& in, std::string_view bytes) {
  read_header(in, bytes);
  Model model;
  in.at("model");
  model.name = in.text("name");
  model.set_gravity(in.numbers<Vector3d>("gravity"));
  read_tree(in, model);
  read_frames(in, model);
  read_coordinates(in, model);
  read_motors(in, model);
  read_friction(in, model);
  in.finish();
  return model;
}

}  // namespace

std::string serialize(const Model& model) {
  Writer out;
  out.text(model.name);
  out.numbers(model.gravity);
  write_tree(out, model);
  write_frames(out, model);
  write_coordinates(out, model);
  write_motors(out, model);
  write_friction(out, model);
  return std::move(out).bytes();
}

Model deserialize(std::string_view bytes) {
  Reader in(bytes);
  try {
    return read_model(in, bytes);
  } catch (const ModelError& error) {  // the builders' messages too
    throw ModelError(std::string("serialized model: ") + error.what());
  }
}

void save_model(const Model& model, const std::string& path) {
  const std::string bytes = serialize(model);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw ModelError("cannot write model file '" + path + "': " + std::strerror(errno));
  file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.close();
  if (!file) throw ModelError("cannot write model file '" + path + "': the write failed");
}

Model load_model(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) throw ModelError("cannot read model file '" + path + "': no such file");
  if (!fs::is_regular_file(status)) throw ModelError("cannot read model file '" + path + "': not a regular file");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ModelError("cannot read model file '" + path + "': " + std::strerror(errno));
  std::ostringstream bytes;
  bytes << file.rdbuf();
  try {
    return deserialize(bytes.str());
  } catch (const ModelError& e) {
    throw ModelError("model file '" + path + "': " + e.what());
  }
}

}  // namespace robodyn
