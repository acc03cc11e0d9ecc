#include "robodyn/model.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "format.hpp"
#include "tree_copy.hpp"

namespace robodyn {
namespace {

using detail::fmt;

// a ∘ b: placement b (given in frame a) expressed in a's parent.
Placement compose(const Placement& a, const Placement& b) { return {a.R * b.R, a.R * b.p + a.p}; }

void require_finite(const std::string& what, const Eigen::Ref<const Eigen::MatrixXd>& x) {
  if (!x.allFinite()) throw ModelError(what + " must be finite");
}

void validate_placement(const std::string& what, const Placement& P) {
  require_finite(what + " position", P.p);
  require_finite(what + " rotation", P.R);
  const double err = (P.R.transpose() * P.R - Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > 1e-9 || P.R.determinant() < 0.0)
    throw ModelError(what + " rotation is not a proper rotation matrix (|R^T R - I| = " + fmt(err) + ")");
}

// Finite mass, centre of mass and inertia can still overflow in m c and m c x c x (huge values)
void require_finite_inertia(const std::string& body, const Inertia& I) {
  if (!std::isfinite(I.m) || !I.h.allFinite() || !I.I.allFinite())
    throw ModelError("body '" + body + "': inertial parameters overflow (m c or m |c|^2 is not finite)");
}

}  // namespace

void validate_inertia_values(const std::string& body, const BodyInertia& in) {
  const std::string who = "body '" + body + "': ";
  if (!std::isfinite(in.mass)) throw ModelError(who + "mass must be finite, got " + fmt(in.mass));
  if (in.mass < 0.0) throw ModelError(who + "mass must be non-negative, got " + fmt(in.mass));
  require_finite(who + "centre of mass", in.com);
  require_finite(who + "inertia", in.inertia);
  const Matrix3d& I = in.inertia;
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, I.cwiseAbs().maxCoeff()))
    throw ModelError(who + "inertia tensor is not symmetric");
}

InertiaViolation inertia_violation(const Matrix3d& I, double tol) {
  const Vector3d l = Eigen::SelfAdjointEigenSolver<Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  if (l(0) < -tol) return {"inertia tensor is not positive semi-definite (smallest eigenvalue " + fmt(l(0)) + ")", -l(0)};
  if (l(0) + l(1) < l(2) - tol)
    return {"principal moments violate the triangle inequality (" + fmt(l(0)) + " + " + fmt(l(1)) + " < " +
                fmt(l(2)) + ")",
            l(2) - l(0) - l(1)};
  return {};
}

void validate_inertia(const std::string& body, const BodyInertia& in) {
  validate_inertia_values(body, in);
  const InertiaViolation v = inertia_violation(in.inertia, 1e-9 * std::max(1.0, in.inertia.cwiseAbs().maxCoeff()));
  if (!v.what.empty()) throw ModelError("body '" + body + "': " + v.what);
}

namespace {

void check_inertia(const std::string& body, const BodyInertia& in, InertiaCheck check) {
  if (check == InertiaCheck::Physical) validate_inertia(body, in);
  else validate_inertia_values(body, in);
}

}  // namespace

Model::Model(const std::string& base_name) { frames.push_back(Frame{base_name, -1, Placement{}}); }

bool Model::has_frame(const std::string& name) const {
  for (const Frame& f : frames)
    if (f.name == name) return true;
  return false;
}

int Model::frame_id(const std::string& name) const {
  for (std::size_t k = 0; k < frames.size(); ++k)
    if (frames[k].name == name) return static_cast<int>(k);
  std::vector<std::string> names;
  for (const Frame& f : frames) names.push_back(f.name);
  throw ModelError("unknown frame '" + name + "'; " + detail::valid_names(name, names, "frames"));
}

double Model::total_mass() const {
  double m = 0.0;
  for (const Inertia& body : I) m += body.m;
  return m;
}

void Model::set_gravity(const Vector3d& g) {
  require_finite("gravity", g);
  gravity = g;
}

Placement Model::internal_placement_(int frame) const {
  const Frame& f = frames[frame];
  return f.body < 0 ? f.placement : compose(user_frame[f.body], f.placement);
}

namespace {

using detail::SubBody;

// The internal axes of a sub-body along child-frame axis k, in the child frame: z along e_k,
// (x, y, z) a cyclic turn of the child's axes, so that the last sub-body (k = 2) has the child's
Matrix3d sub_body_axes(int k) {
  Matrix3d R;
  R << Vector3d::Unit((k + 1) % 3), Vector3d::Unit((k + 2) % 3), Vector3d::Unit(k);
  return R;
}

JointConfiguration configuration_of(JointType type) {
  switch (type) {
    case JointType::FreeFlyer: return JointConfiguration::FreeFlyer;
    case JointType::Spherical: return JointConfiguration::Spherical;
    case JointType::Planar: return JointConfiguration::Planar;
    default: return JointConfiguration::Scalar;
  }
}

bool is_multi_dof(JointType type) { return configuration_of(type) != JointConfiguration::Scalar; }

}  // namespace

void Model::check_new_body_(const std::string& name, const std::string& joint_name, const JointLimits& lim) const {
  if (has_coordinate_map() || has_motors() || has_friction())
    throw ModelError("body '" + name + "': add every body before the coordinate map, motors and friction");
  if (name.empty() || has_frame(name)) throw ModelError("body name '" + name + "' is empty or already used");
  for (const std::string& j : joint_names)
    if (j == joint_name) throw ModelError("joint name '" + joint_name + "' is already used");
  if (std::isnan(lim.lower) || std::isnan(lim.upper) || lim.lower > lim.upper)
    throw ModelError("joint '" + joint_name + "' limits: lower " + fmt(lim.lower) + " > upper " + fmt(lim.upper));
  if (!(lim.velocity >= 0.0) || !(lim.effort >= 0.0))
    throw ModelError("joint '" + joint_name + "' velocity and effort limits must be non-negative");
}

void Model::push_body_(const std::string& name, int parent_body, const std::string& joint_name, JointType type,
                       JointConfiguration config, const Transform& X, const Inertia& inertia, const Placement& U,
                       const Vector3d& axis, const JointLimits& lim, int first) {
  parent.push_back(parent_body);
  joint_type.push_back(type);
  configuration.push_back(config);
  joint_first.push_back(first);
  joint_motion.push_back(Vector6d::Zero());
  X_tree.push_back(X);
  I.push_back(inertia);
  user_frame.push_back(U);
  body_names.push_back(name);
  joint_names.push_back(joint_name);
  joint_axis.push_back(axis);
  limits.push_back(lim);
  coordinate_names.push_back(joint_name);
  coordinate_limits.push_back(lim);
  frames.push_back(Frame{name, nbodies() - 1, Placement{}});
  end_effector = static_cast<int>(frames.size()) - 1;
}

int Model::add_body(const std::string& name, const std::string& parent_name, const std::string& joint_name,
                    JointType type, const Vector3d& axis, const Placement& joint_placement,
                    const BodyInertia& inertia, const JointLimits& lim, const Placement& body_placement,
                    InertiaCheck check) {
  check_new_body_(name, joint_name, lim);
  const int f = frame_id(parent_name);
  validate_placement("joint '" + joint_name + "' origin", joint_placement);
  validate_placement("body '" + name + "' placement", body_placement);
  check_inertia(name, inertia, check);
  if (is_multi_dof(type)) return add_multi_dof_body_(name, f, joint_name, type, joint_placement, inertia, lim,
                                                     body_placement);
  require_finite("joint '" + joint_name + "' axis", axis);
  if (axis.norm() < 1e-12) throw ModelError("joint '" + joint_name + "' axis is zero");

  // internal frame: the joint frame turned so that its z axis is the joint axis
  const Vector3d a = axis.normalized();
  const Matrix3d R_a = detail::rotation_z_to(a);
  const Placement J = compose(internal_placement_(f), joint_placement);
  Transform X;
  X.E = (J.R * R_a).transpose();
  X.r = J.p;

  // the user's body frame and inertia in the internal frame
  const Placement U{R_a.transpose() * body_placement.R, R_a.transpose() * body_placement.p};
  const Vector3d c = U.R * inertia.com + U.p;
  const Matrix3d Ic = U.R * inertia.inertia * U.R.transpose();
  const Inertia body_inertia = Inertia::from_com(inertia.mass, c, Ic);
  require_finite_inertia(name, body_inertia);

  const int body = nbodies();
  push_body_(name, frames[f].body, joint_name, type, JointConfiguration::Scalar, X, body_inertia, U, a, lim, body);
  joint_motion.back()[type == JointType::Revolute ? 2 : 5] = 1.0;
  return body;
}

int Model::add_multi_dof_body_(const std::string& name, int f, const std::string& joint_name, JointType type,
                               const Placement& joint_placement, const BodyInertia& inertia, const JointLimits& lim,
                               const Placement& body_placement) {
  const SubBody* subs = detail::sub_bodies(configuration_of(type));
  const int m = detail::sub_body_count(configuration_of(type));
  for (int k = 0; k < m; ++k)
    if (k + 1 < m && has_frame(name + "_" + subs[k].suffix))
      throw ModelError("body name '" + name + "_" + subs[k].suffix + "' of joint '" + joint_name + "' is already used");
  const Vector3d c = body_placement.R * inertia.com + body_placement.p;
  const Inertia body_inertia =
      Inertia::from_com(inertia.mass, c, body_placement.R * inertia.inertia * body_placement.R.transpose());
  require_finite_inertia(name, body_inertia);

  // the first sub-body: X_tree places the joint frame (the configuration places the child in it);
  // each later one is turned from its predecessor's axes to its own; the last has the child's axes
  const Placement J = compose(internal_placement_(f), joint_placement);
  const int first = nbodies();
  const JointLimits free;  // a multi-dof joint's coordinates are unbounded
  for (int k = 0; k < m; ++k) {
    const bool last = k + 1 == m;
    const Transform X = k == 0 ? Transform{J.R.transpose(), J.p}
                               : Transform{sub_body_axes(subs[k].axis).transpose() * sub_body_axes(subs[k - 1].axis),
                                           Vector3d::Zero()};
    push_body_(last ? name : name + "_" + subs[k].suffix, k == 0 ? frames[f].body : nbodies() - 1,
               joint_name + "_" + subs[k].suffix, subs[k].type,
               k == 0 ? configuration_of(type) : JointConfiguration::Rigid, X, last ? body_inertia : Inertia{},
               last ? body_placement : Placement{}, Vector3d::Unit(subs[k].axis), k == 0 ? lim : free,
               last ? first : nbodies());
    joint_motion.back()[subs[k].type == JointType::Revolute ? subs[k].axis : 3 + subs[k].axis] = 1.0;
  }
  multi_dof_first.push_back(first);
  multi_dof_names.push_back(joint_name);
  return nbodies() - 1;
}

void Model::require_multi_dof_kept(const MatrixXd& T_, const VectorXd& q0_) const {
  for (int i = 0; i < nbodies(); ++i) {
    if (configuration[i] == JointConfiguration::Scalar) continue;
    const bool kept = i < T_.cols() && q0_[i] == 0.0 && T_(i, i) == 1.0 && (T_.row(i).array() != 0.0).count() == 1 &&
                      (T_.col(i).array() != 0.0).count() == 1;
    if (!kept) {
      int first = i;
      while (configuration[first] == JointConfiguration::Rigid) --first;
      const auto k = std::find(multi_dof_first.begin(), multi_dof_first.end(), first) - multi_dof_first.begin();
      throw ModelError("coordinate map: the multi-dof joint '" + multi_dof_names[k] + "' must keep its coordinates: " +
                       "row and column " + std::to_string(i) + " of T the unit vector e_" + std::to_string(i) +
                       " and q0[" + std::to_string(i) + "] = 0 (q_tree = T q + q0 maps 1-dof coordinates; a " +
                       "multi-dof joint after a coordinate the map removes is not available)");
    }
  }
}

bool Model::is_tree() const {
  return !has_coordinate_map() && (!has_motors() || B_m.isDiagonal(0.0));
}

void Model::set_coordinate_map(const MatrixXd& T_, const VectorXd& q0_, const std::vector<std::string>& names,
                               const std::vector<JointLimits>& lims) {
  const Eigen::Index n = T_.cols();
  if (T_.rows() != tree_dof() || q0_.size() != tree_dof())
    throw ModelError("coordinate map: T must have " + std::to_string(tree_dof()) + " rows and q0 as many entries, got " +
                     std::to_string(T_.rows()) + " x " + std::to_string(n) + " and " + std::to_string(q0_.size()));
  require_finite("coordinate map T", T_);
  require_finite("coordinate map q0", q0_);
  if (n == 0 || Eigen::FullPivLU<MatrixXd>(T_).rank() < n)
    throw ModelError("coordinate map: T must have full column rank (independent coordinates)");
  require_multi_dof_kept(T_, q0_);
  if (static_cast<Eigen::Index>(names.size()) != n || static_cast<Eigen::Index>(lims.size()) != n)
    throw ModelError("coordinate map: give one name and one limit per coordinate (" + std::to_string(n) + ")");
  T = T_;
  q0 = q0_;
  coordinate_names = names;
  coordinate_limits = lims;
  rotor_inertia.resize(0);
  Gamma.resize(0, 0);
  B_m.resize(0, 0);
  friction.clear();
}

void Model::set_motors(const VectorXd& I_m, const MatrixXd& G) {
  if (G.cols() != dof() || G.rows() != I_m.size() || I_m.size() == 0)
    throw ModelError("motors: Gamma must be (motors x " + std::to_string(dof()) + ") with one rotor inertia per motor, got " +
                     std::to_string(G.rows()) + " x " + std::to_string(G.cols()) + " and " +
                     std::to_string(I_m.size()) + " inertias");
  require_finite("rotor inertia", I_m);
  require_finite("transmission Gamma", G);
  for (Eigen::Index k = 0; k < I_m.size(); ++k)
    if (!(I_m[k] > 0.0)) throw ModelError("rotor inertia of motor " + std::to_string(k) + " must be positive, got " + fmt(I_m[k]));
  if (Eigen::FullPivLU<MatrixXd>(G).rank() < G.rows())
    throw ModelError("transmission Gamma is singular (rank below the number of motors)");
  const MatrixXd B = G.transpose() * I_m.asDiagonal() * G;
  require_finite("reflected rotor inertia Gamma^T diag(I_m) Gamma (overflow)", B);
  rotor_inertia = I_m;
  Gamma = G;
  B_m = B;
}

void Model::set_friction(int i, const JointFriction& f) {
  if (i < 0 || i >= dof()) throw ModelError("friction: coordinate index " + std::to_string(i) + " out of range");
  const std::string who = "friction of '" + coordinate_names[i] + "': ";
  for (double x : {f.viscous, f.coulomb_pos, f.coulomb_neg, f.breakaway, f.stribeck_velocity, f.stribeck_exponent,
                   f.smoothing, f.sigma0, f.sigma1})
    if (!std::isfinite(x) || x < 0.0) throw ModelError(who + "parameters must be finite and non-negative, got " + fmt(x));
  if (f.breakaway > 0.0 && !(f.stribeck_velocity > 0.0))
    throw ModelError(who + "a breakaway level needs a positive Stribeck velocity");
  if (f.breakaway > 0.0 && f.breakaway < std::max(f.coulomb_pos, f.coulomb_neg))
    throw ModelError(who + "breakaway level " + fmt(f.breakaway) + " is below the Coulomb level");
  if (f.kind == JointFriction::Kind::LuGre &&
      (!(f.sigma0 > 0.0) || !(f.coulomb_pos > 0.0) || f.coulomb_pos != f.coulomb_neg))
    throw ModelError(who + "LuGre needs sigma0 > 0 and one positive Coulomb level for both directions");
  if (friction.empty()) friction.assign(dof(), JointFriction{});
  friction[i] = f;
}

int Model::add_fixed_body(const std::string& name, const std::string& parent_name, const Placement& placement,
                          const BodyInertia& inertia, InertiaCheck check) {
  check_inertia(name, inertia, check);
  const int id = add_frame(name, parent_name, placement);
  const int body = frames[id].body;
  if (body >= 0 && (inertia.mass > 0.0 || !inertia.inertia.isZero(0.0))) {
    // merge: express the link's inertia in the carrying body's internal frame
    const Placement P = internal_placement_(id);
    Inertia merged = I[body];
    merged += Inertia::from_com(inertia.mass, P.R * inertia.com + P.p, P.R * inertia.inertia * P.R.transpose());
    try {
      require_finite_inertia(name, merged);
    } catch (const ModelError&) {
      frames.pop_back();  // leave the model as it was
      throw;
    }
    I[body] = merged;
  }
  return id;
}

int Model::add_frame(const std::string& name, const std::string& parent_name, const Placement& placement) {
  if (name.empty() || has_frame(name)) throw ModelError("frame name '" + name + "' is empty or already used");
  const int f = frame_id(parent_name);
  validate_placement("frame '" + name + "' placement", placement);
  frames.push_back(Frame{name, frames[f].body, compose(frames[f].placement, placement)});
  return static_cast<int>(frames.size()) - 1;
}

Model tree_model(const Model& model) {
  Model tree = detail::copy_tree(model, [](Model&, int) {});
  tree.end_effector = tree.frame_id(model.frames[model.end_effector].name);
  return tree;
}

}  // namespace robodyn
