// CRBA's frames of a model (detail::CrbaFrame, data.hpp) and the fingerprint that ties a Data
// to the model it was built for.
#include <cmath>
#include <cstring>

#include "robodyn/data.hpp"

namespace robodyn::detail {
namespace {

// The turn by angle (cos, sin) = t about the z axis: its axes in the unturned coordinates
Matrix3d rotation_z(const Eigen::Vector2d& t) {
  Matrix3d R;
  R << t.x(), -t.y(), 0.0, t.y(), t.x(), 0.0, 0.0, 0.0, 1.0;
  return R;
}

Matrix3d rotation_x(double c, double s) {
  Matrix3d R;
  R << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return R;
}

// FNV-1a over the bytes of `n` values
template <typename T>
void hash(std::uint64_t& h, const T* values, std::size_t n) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(values);
  for (std::size_t k = 0; k < n * sizeof(T); ++k) h = (h ^ bytes[k]) * 1099511628211ull;
}

}  // namespace

std::vector<CrbaFrame> crba_frames(const Model& model) {
  const int n = model.nbodies();
  // each parent turns about its z axis so that its first child's placement E0 = E R_z(phi) has
  // E0(2, 0) = 0, i.e. E0 = R_z(a) R_x(alpha)
  std::vector<Eigen::Vector2d> turn(n, Eigen::Vector2d(1.0, 0.0));
  std::vector<int> first_child(n, -1);
  for (int c = 0; c < n; ++c) {
    const int p = model.parent[c];
    if (p < 0 || first_child[p] >= 0) continue;
    first_child[p] = c;
    const Matrix3d& E = model.X_tree[c].E;
    const double norm = std::hypot(E(2, 0), E(2, 1));
    if (norm > 0.0) turn[p] = Eigen::Vector2d(E(2, 1), -E(2, 0)) / norm;
  }
  // a multi-dof joint's first and last sub-bodies keep their axes: the joint's placement at q is a
  // general one, and its S are unit vectors in the last one's frame
  for (int c = 0; c < n; ++c)
    if (model.joint_first[c] != c) turn[c] = turn[model.joint_first[c]] = Eigen::Vector2d(1.0, 0.0);
  std::vector<CrbaFrame> frames(n);
  for (int c = 0; c < n; ++c) {
    const int p = model.parent[c];
    const Matrix3d R_p = p < 0 ? Matrix3d::Identity() : rotation_z(turn[p]), R_c = rotation_z(turn[c]);
    const Matrix3d E0 = model.X_tree[c].E * R_p;  // from the parent's turned axes to body c's own
    CrbaFrame& b = frames[c];
    b.X_tree = Transform{R_c.transpose() * E0, R_p.transpose() * model.X_tree[c].r};
    b.I = model.I[c].transformed_by_transpose(Transform{R_c, Vector3d::Zero()});
    const int joint_parent = model.parent[model.joint_first[c]];  // forces are handed to its joint
    if (joint_parent >= 0) b.parent_axis = model.joint_type[joint_parent] == JointType::Revolute ? 2 : 5;
    if (p >= 0) b.parent_turn = turn[p];
    b.split = model.joint_type[c] == JointType::Revolute && model.configuration[c] == JointConfiguration::Scalar &&
              (p < 0 ? E0(2, 0) == 0.0 : first_child[p] == c && model.joint_first[p] == p);
    if (!b.split) continue;
    const double a = std::atan2(E0(1, 0), E0(0, 0)), alpha = std::atan2(E0(2, 1), E0(2, 2));
    const double theta = std::atan2(turn[c].y(), turn[c].x()) - a;
    b.c_theta = std::cos(theta);
    b.s_theta = std::sin(theta);
    b.c_alpha = std::cos(alpha);
    b.s_alpha = std::sin(alpha);
    b.c_2alpha = std::cos(2.0 * alpha);
    b.s_2alpha = std::sin(2.0 * alpha);
    // the placement these parameters define, for the general code
    b.X_tree.E = rotation_z(Eigen::Vector2d(b.c_theta, b.s_theta)).transpose() * rotation_x(b.c_alpha, b.s_alpha);
  }
  // a sub-body's S, a unit vector in its joint's last sub-body's frame: the index of its 1
  for (int c = 0; c < n; ++c)
    if (model.configuration[c] != JointConfiguration::Scalar)
      model.joint_motion[c].cwiseAbs().maxCoeff(&frames[c].motion_axis);
  return frames;
}

std::uint64_t fingerprint(const Model& model) {
  std::uint64_t h = 14695981039346656037ull;
  const std::size_t n = model.parent.size();
  hash(h, model.parent.data(), n);
  hash(h, model.joint_type.data(), n);
  hash(h, model.configuration.data(), n);
  for (std::size_t i = 0; i < n; ++i) {
    hash(h, model.X_tree[i].E.data(), 9);
    hash(h, model.X_tree[i].r.data(), 3);
    hash(h, &model.I[i].m, 1);
    hash(h, model.I[i].h.data(), 3);
    hash(h, model.I[i].I.data(), 9);
  }
  return h;
}

bool checks_model_fingerprint() {
#ifdef NDEBUG
  return false;
#else
  return true;
#endif
}

}  // namespace robodyn::detail
