#include "robodyn/crba.hpp"

#include "algorithms.hpp"
#include "inertia_shift.hpp"
#include "joint.hpp"
#include "trig.hpp"

#include <tuple>
#include <utility>

namespace robodyn {
namespace {

// A split placement X = (R_z(t)^T R_x(alpha), r) (Model::crba_body) acts through two plane turns:
// turned<i, j, k> turns by (c, s) in the plane of axes i, j (k the third axis)
template <int i, int j, int k>
Vector3d turned(const Vector3d& v, double c, double s) {
  Vector3d out;
  out[i] = c * v[i] - s * v[j];
  out[j] = s * v[i] + c * v[j];
  out[k] = v[k];
  return out;
}

// R S R^T for the turn R by (c, s) in the plane of axes i, j of a symmetric S; c2, s2: cos and
// sin of twice the angle
template <int i, int j, int k>
Matrix3d turned(const Matrix3d& S, double c, double s, double c2, double s2) {
  Matrix3d out;
  const double mean = 0.5 * (S(i, i) + S(j, j)), half = 0.5 * (S(i, i) - S(j, j));
  const double d = half * c2 - S(i, j) * s2;
  out(i, i) = mean + d;
  out(j, j) = mean - d;
  out(i, j) = out(j, i) = half * s2 + S(i, j) * c2;
  out(i, k) = out(k, i) = c * S(i, k) - s * S(j, k);
  out(j, k) = out(k, j) = s * S(i, k) + c * S(j, k);
  out(k, k) = S(k, k);
  return out;
}

// E^T v = R_x(alpha)^T R_z(t) v, the parent's axes from the child's
Vector3d to_parent_axes(const CrbaBody& b, const Eigen::Vector2d& t, const Vector3d& v) {
  return turned<1, 2, 0>(turned<0, 1, 2>(v, t.x(), t.y()), b.c_alpha, -b.s_alpha);
}

// X^T F for a split placement: both halves to the parent's axes, then n += r x f
Vector6d split_apply_transpose(const CrbaBody& b, const Eigen::Vector2d& t, const Vector6d& F) {
  const Vector3d f = to_parent_axes(b, t, F.tail<3>());
  Vector6d out;
  out.head<3>() = to_parent_axes(b, t, F.head<3>()) + b.X_tree.r.cross(f);
  out.tail<3>() = f;
  return out;
}

// parent += X^T Y X for a split placement: Y turned about z, then about x, then moved by r
void split_add_transformed(Inertia& parent, const Inertia& Y, const CrbaBody& b, const Eigen::Vector2d& t) {
  const double c = t.x(), s = t.y();
  const Matrix3d I_z = turned<0, 1, 2>(Y.I, c, s, (c - s) * (c + s), 2.0 * c * s);
  const Inertia Z{Y.m, to_parent_axes(b, t, Y.h),
                  turned<1, 2, 0>(I_z, b.c_alpha, -b.s_alpha, b.c_2alpha, -b.s_2alpha)};
  detail::add_shifted(parent, Z, b.X_tree.r);
}

// S_p^T X^T F, the component of the force F carried to the parent's axes that joint p
// carries (k = 2: revolute, k = 5: prismatic), without the rest of X^T F
double transposed_component(const Transform& X, const Vector6d& F, int k) {
  const Matrix3d& E = X.E;
  const Vector3d f = F.tail<3>();
  if (k == 5) return E.col(2).dot(f);
  return E.col(2).dot(F.head<3>()) + X.r.x() * E.col(1).dot(f) - X.r.y() * E.col(0).dot(f);
}

// the same for a split placement
double split_transposed_component(const CrbaBody& b, const Eigen::Vector2d& t, const Vector6d& F, int k) {
  const Vector3d f = to_parent_axes(b, t, F.tail<3>());
  if (k == 5) return f.z();
  const double n_y = t.y() * F[0] + t.x() * F[1];  // y of R_z(t) n
  const Vector3d& r = b.X_tree.r;
  return -b.s_alpha * n_y + b.c_alpha * F[2] + r.x() * f.y() - r.y() * f.x();
}

// S_k^T F for a joint of axis index k
double component(const Vector6d& F, int k) { return k == 2 ? F[2] : F[5]; }

// the turn (cos, sin) of split joint i: q_i + theta_i
Eigen::Vector2d turn(const Data& data, int i) { return {data.crba_cos[i], data.crba_sin[i]}; }

// the joints at q in the frames of Model::crba_body; with `place`, data.X_up as well
void place_joints(const Model& model, Data& data, const double* q, bool place) {
  const int n = model.nbodies();
  detail::sin_cos(q, data.crba_sin.data(), data.crba_cos.data(), n);
  for (int i = 0; i < n; ++i) {
    const CrbaBody& b = model.crba_body[i];
    double& c = data.crba_cos[i];
    double& s = data.crba_sin[i];
    if (model.joint_type[i] == JointType::Prismatic) {
      data.X_crba[i] = detail::slid_along_z(b.X_tree, q[i]);
      if (place) data.X_up[i] = detail::slid_along_z(model.X_tree[i], q[i]);
    } else {
      if (place) data.X_up[i] = detail::turned_about_z(model.X_tree[i], c, s);
      if (b.split)  // the turn by q_i + theta_i, by the angle sum
        std::tie(c, s) = std::pair(c * b.c_theta - s * b.s_theta, s * b.c_theta + c * b.s_theta);
      else
        data.X_crba[i] = detail::turned_about_z(b.X_tree, c, s);
    }
    data.Ic[i] = b.I;
  }
}

// the tree's joint-space inertia matrix into M (tree_dof x tree_dof), RBDA Table 6.2
void tree_crba(const Model& model, Data& data, const double* q, MatrixXd& M, bool place) {
  const int n = model.nbodies();
  M.setZero();  // entries of bodies on different branches stay zero
  place_joints(model, data, q, place);
  for (int i = n - 1; i >= 0; --i) {
    // composite inertia of the subtree rooted at i, handed to the parent
    const int p = model.parent[i];
    const CrbaBody& b = model.crba_body[i];
    if (p >= 0) {
      if (b.split)
        split_add_transformed(data.Ic[p], data.Ic[i], b, turn(data, i));
      else
        data.Ic[p].add_transformed(data.Ic[i], data.X_crba[i]);
    }
    // F = Ic_i S_i, carried down the path to the base: M_ij = S_j^T F; the last step, into a
    // root body j, computes S_j^T X^T F alone
    const int k = detail::axis_index(model.joint_type[i]);
    Vector6d F = data.Ic[i].column(k);
    M(i, i) = component(F, k);
    for (int j = i; model.parent[j] >= 0;) {
      const int pj = model.parent[j];
      const int kp = detail::axis_index(model.joint_type[pj]);
      const CrbaBody& bj = model.crba_body[j];
      if (model.parent[pj] < 0) {
        M(i, pj) = M(pj, i) = bj.split ? split_transposed_component(bj, turn(data, j), F, kp)
                                       : transposed_component(data.X_crba[j], F, kp);
        break;
      }
      F = bj.split ? split_apply_transpose(bj, turn(data, j), F) : data.X_crba[j].apply_transpose(F);
      M(i, pj) = M(pj, i) = component(F, kp);
      j = pj;
    }
  }
}

void crba_(const Model& model, Data& data, const ConstVectorRef& q, bool place) {
  detail::check_size(model, q, "q");
  const detail::TreeState s = detail::to_tree(model, data, q, nullptr, nullptr);
  if (model.has_coordinate_map()) {
    // M = T^T M_tree T
    tree_crba(model, data, s.q, data.M_tree, place);
    data.MT.noalias() = data.M_tree * model.T;
    data.M.noalias() = model.T.transpose() * data.MT;
  } else {
    tree_crba(model, data, s.q, data.M, place);
  }
  if (model.has_motors()) data.M += model.B_m;
}

}  // namespace

const MatrixXd& crba(const Model& model, Data& data, const ConstVectorRef& q) {
  crba_(model, data, q, false);
  return data.M;
}

namespace detail {

void crba_placed(const Model& model, Data& data, const ConstVectorRef& q) { crba_(model, data, q, true); }

}  // namespace detail

}  // namespace robodyn
