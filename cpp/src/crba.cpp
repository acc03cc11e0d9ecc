// Built without vectorization: CMakeLists.txt compiles this file with EIGEN_DONT_VECTORIZE (Eigen's
// alignment pinned, so every type keeps its layout) and ROBODYN_FLAVOUR=scalar, as spatial.cpp,
// rnea.cpp and energy.cpp. Its recursions work on 3- and 6-vectors, where Eigen's two-wide packets
// split a vector differently for stores and loads and store-to-load forwarding fails
// (docs/architecture.md, "Scalar Eigen in the recursions"). Its dynamic-size matrix work goes through
// tree_coordinates.hpp, compiled vectorized.
#include "robodyn/crba.hpp"

#include "algorithms.hpp"
#include "inertia_shift.hpp"
#include "joint.hpp"
#include "trig.hpp"

#include <stdexcept>

namespace robodyn {
namespace {

// A split placement X = (R_z(t)^T R_x(alpha), r) (detail::CrbaFrame) acts through two plane turns:
// turned<i, j, k> turns by (c, s) in the plane of axes i, j (k the third axis)
template <int i, int j, int k, typename S>
Vector3<S> turned(const Vector3<S>& v, const S& c, const S& s) {
  Vector3<S> out;
  out[i] = c * v[i] - s * v[j];
  out[j] = s * v[i] + c * v[j];
  out[k] = v[k];
  return out;
}

// R A R^T for the turn R by (c, s) in the plane of axes i, j of a symmetric A; c2, s2: cos and
// sin of twice the angle
template <int i, int j, int k, typename S>
Matrix3<S> turned(const Matrix3<S>& A, const S& c, const S& s, const S& c2, const S& s2) {
  Matrix3<S> out;
  const S mean = 0.5 * (A(i, i) + A(j, j)), half = 0.5 * (A(i, i) - A(j, j));
  const S d = half * c2 - A(i, j) * s2;
  out(i, i) = mean + d;
  out(j, j) = mean - d;
  out(i, j) = out(j, i) = half * s2 + A(i, j) * c2;
  out(i, k) = out(k, i) = c * A(i, k) - s * A(j, k);
  out(j, k) = out(k, j) = s * A(i, k) + c * A(j, k);
  out(k, k) = A(k, k);
  return out;
}

// E^T v = R_x(alpha)^T R_z(t) v, the parent's axes from the child's
template <typename S>
Vector3<S> to_parent_axes(const detail::CrbaFrame& b, const Eigen::Matrix<S, 2, 1>& t, const Vector3<S>& v) {
  return turned<1, 2, 0>(turned<0, 1, 2>(v, t.x(), t.y()), b.c_alpha, -b.s_alpha);
}

// S_p^T X^T F for a general placement X: the component of the force F carried to the parent's
// axes that joint p carries (k = 2: revolute, k = 5: prismatic), without the rest of X^T F
template <typename S>
S transposed_component(const TransformTpl<S>& X, const Vector6<S>& F, int k) {
  const Matrix3<S>& E = X.E;
  const Vector3<S> f = F.template tail<3>();
  if (k == 5) return E.col(2).dot(f);
  return E.col(2).dot(F.template head<3>()) + X.r.x() * E.col(1).dot(f) - X.r.y() * E.col(0).dot(f);
}

// S_k^T F for a joint of axis index k
template <typename S>
S component(const Vector6<S>& F, int k) { return k == 2 ? F[2] : F[5]; }

// ^i X_parent(i) at q between CRBA's frames: a split placement (R_z(q + theta)^T R_x(alpha), r)
// acts by two plane turns and a shift, a general one as a Transform
template <typename S>
class Placement {
 public:
  Placement(const DataTpl<S>& data, int i) : data_(data), i_(i) {}

  // parent += X^T Y X: Y turned about z, then about x, then moved by r
  ROBODYN_KERNEL void add_congruence(InertiaTpl<S>& parent, const InertiaTpl<S>& Y) const {
    const detail::CrbaFrame& b = frame();
    if (!b.split) {
      parent.add_transformed(Y, data_.X_crba[i_]);
      return;
    }
    const Turn t = turn();
    const S c = t.x(), s = t.y();
    const Matrix3<S> I_z = turned<0, 1, 2>(Y.I, c, s, S((c - s) * (c + s)), S(2.0 * c * s));
    const InertiaTpl<S> Z{Y.m, to_parent_axes(b, t, Y.h),
                          turned<1, 2, 0>(I_z, b.c_alpha, -b.s_alpha, b.c_2alpha, -b.s_2alpha)};
    detail::add_shifted(parent, Z, b.X_tree.r);
  }

  // X^T F: both halves to the parent's axes, then n += r x f
  ROBODYN_KERNEL Vector6<S> apply_transpose(const Vector6<S>& F) const {
    const detail::CrbaFrame& b = frame();
    if (!b.split) return data_.X_crba[i_].apply_transpose(F);
    const Turn t = turn();
    const Vector3<S> f = to_parent_axes(b, t, Vector3<S>(F.template tail<3>()));
    Vector6<S> out;
    out.template head<3>() = to_parent_axes(b, t, Vector3<S>(F.template head<3>())) + b.X_tree.r.cross(f);
    out.template tail<3>() = f;
    return out;
  }

  // S_p^T F for the parent's joint p, F in the parent's axes
  S parent_component(const Vector6<S>& F) const { return component(F, frame().parent_axis); }

  // S_p^T X^T F for the parent's joint p, without the rest of X^T F
  ROBODYN_KERNEL S transposed_component(const Vector6<S>& F) const {
    const detail::CrbaFrame& b = frame();
    const int k = b.parent_axis;
    if (!b.split) return ::robodyn::transposed_component(data_.X_crba[i_], F, k);
    const Turn t = turn();
    const Vector3<S> f = to_parent_axes(b, t, Vector3<S>(F.template tail<3>()));
    if (k == 5) return f.z();
    const S n_y = t.y() * F[0] + t.x() * F[1];  // y of R_z(t) n
    const Vector3d& r = b.X_tree.r;
    return -b.s_alpha * n_y + b.c_alpha * F[2] + r.x() * f.y() - r.y() * f.x();
  }

 private:
  using Turn = Eigen::Matrix<S, 2, 1>;
  const detail::CrbaFrame& frame() const { return data_.crba_frame[i_]; }
  // (cos, sin) of the turn q_i + theta_i of a split placement
  Turn turn() const { return Turn(data_.crba_cos[i_], data_.crba_sin[i_]); }

  const DataTpl<S>& data_;
  const int i_;
};

// ^last X_parent(first) at q between CRBA's frames, the placement of the multi-dof joint whose
// first and last sub-bodies are `first` and `last` (neither turned; the parent turned about z by
// parent_turn)
template <typename S>
TransformTpl<S> multi_dof_placement(const Model& model, const DataTpl<S>& data, int first, const S* q) {
  const Eigen::Vector2d& t = data.crba_frame[first].parent_turn;
  const TransformTpl<S> X = detail::multi_dof_joint_transform(model, first, q + data.idx_q[first]);
  if (model.parent[first] < 0) return X;
  Matrix3d R_p;
  R_p << t.x(), -t.y(), 0.0, t.y(), t.x(), 0.0, 0.0, 0.0, 1.0;
  return TransformTpl<S>{X.E * R_p, R_p.transpose() * X.r};
}

// CRBA's frames at q from the joints' sines and cosines (data.sin_q, data.cos_q): the placement
// of each general body, the turn by q_i + theta_i of each split one (by the angle sum), and a
// multi-dof joint's placement at its last sub-body (CRBA passes over the others)
template <bool MultiDof, typename S>
void place_crba_frames(const Model& model, DataTpl<S>& data, const S* q) {
  constexpr bool multi_dof = MultiDof;
  for (int i = 0; i < model.nbodies(); ++i) {
    const detail::CrbaFrame& b = data.crba_frame[i];
    const int iq = data.idx_q[i];
    if (multi_dof && model.configuration[i] != JointConfiguration::Scalar) {
      if (detail::massless_sub_body(model, i)) continue;
      data.Ic[i] = b.I;
      data.X_crba[i] = multi_dof_placement(model, data, model.joint_first[i], q);
      continue;
    }
    data.Ic[i] = b.I;
    const S c = data.cos_q[iq], s = data.sin_q[iq];
    if (model.joint_type[i] == JointType::Prismatic) {
      data.X_crba[i] = detail::slid_along_z(b.X_tree, q[iq]);
    } else if (b.split) {
      data.crba_cos[i] = c * b.c_theta - s * b.s_theta;
      data.crba_sin[i] = s * b.c_theta + c * b.s_theta;
    } else {
      data.X_crba[i] = detail::turned_about_z(b.X_tree, c, s);
    }
  }
}

// M_kv = M_vk = S_k^T F for the members k of the multi-dof joint whose last sub-body is `last`, F
// in its frame, where S_k = e_(motion_axis)
template <typename S>
void multi_dof_rows(const Model& model, const DataTpl<S>& data, int last, int v, const Vector6<S>& F,
                    MatrixX<S>& M) {
  for (int k = model.joint_first[last]; k <= last; ++k) {
    const int kv = data.idx_v[k];
    M(kv, v) = M(v, kv) = F[data.crba_frame[k].motion_axis];
  }
}

// the body CRBA hands body j's composite inertia and forces to: its parent, or for a multi-dof
// joint's last sub-body the parent of the joint's first
template <bool MultiDof>
int crba_parent(const Model& model, int j) { return MultiDof ? detail::joint_parent(model, j) : model.parent[j]; }

// F = Ic_i S, the momentum of body i's column v, carried down the path to the base: M_jv = S_j^T F
// at each joint j on the way; the last step, into a root body j, computes S_j^T X^T F alone. A
// multi-dof joint is one step, from its last sub-body to the parent of its first.
template <bool MultiDof, typename S>
ROBODYN_KERNEL void carry_down(const Model& model, const DataTpl<S>& data, int i, int v, Vector6<S>& F, MatrixX<S>& M) {
  for (int j = i; crba_parent<MultiDof>(model, j) >= 0;) {
    const int pj = crba_parent<MultiDof>(model, j), jv = data.idx_v[pj];
    const Placement X(data, j);
    if (MultiDof && detail::ends_multi_dof(model, pj)) {
      F = X.apply_transpose(F);
      multi_dof_rows(model, data, pj, v, F, M);
    } else if (model.parent[pj] < 0) {
      M(v, jv) = M(jv, v) = X.transposed_component(F);
      break;
    } else {
      F = X.apply_transpose(F);
      M(v, jv) = M(jv, v) = X.parent_component(F);
    }
    j = pj;
  }
}

// the tree's joint-space inertia matrix into M (tree_dof x tree_dof), RBDA Table 6.2, with CRBA's
// frames placed at q; a multi-dof joint at its last sub-body, as one body of several columns
template <bool MultiDof, typename S>
void tree_crba(const Model& model, DataTpl<S>& data, MatrixX<S>& M) {
  const int n = model.nbodies();
  if (!data.serial) M.setZero();  // entries of bodies on different branches stay zero (a chain has none)
  for (int i = n - 1; i >= 0; --i) {
    if (MultiDof && detail::massless_sub_body(model, i)) continue;
    const bool sub_body = MultiDof && detail::ends_multi_dof(model, i);  // a multi-dof joint's last
    // composite inertia of the subtree rooted at i, handed to the parent
    const int p = crba_parent<MultiDof>(model, i);
    if (p >= 0) Placement(data, i).add_congruence(data.Ic[p], data.Ic[i]);
    if (sub_body) {
      for (int k = model.joint_first[i]; k <= i; ++k) {
        Vector6<S> F = data.Ic[i].column(data.crba_frame[k].motion_axis);
        multi_dof_rows(model, data, i, data.idx_v[k], F, M);
        carry_down<MultiDof>(model, data, i, data.idx_v[k], F, M);
      }
      continue;
    }
    const int k = detail::axis_index(model.joint_type[i]), iv = data.idx_v[i];
    Vector6<S> F = data.Ic[i].column(k);
    M(iv, iv) = component(F, k);
    carry_down<MultiDof>(model, data, i, iv, F, M);
  }
}

void check_model(const Model& model, const Data& data) {
#ifndef NDEBUG
  if (data.model_fingerprint != detail::fingerprint(model))
    throw std::logic_error("Data was built for another model, or the model changed since: build Data(model) again");
#else
  (void)model;
  (void)data;
#endif
}

// M + B_m in the coordinates q from the joints' sines and cosines at the tree's q_tree
void mass_matrix(const Model& model, Data& data, const double* q_tree) {
  check_model(model, data);
  MatrixXd& M = model.has_coordinate_map() ? data.M_tree : data.M;
  if (model.has_multi_dof_joints()) {
    place_crba_frames<true>(model, data, q_tree);
    tree_crba<true>(model, data, M);
  } else {
    place_crba_frames<false>(model, data, q_tree);
    tree_crba<false>(model, data, M);
  }
  if (model.has_coordinate_map()) detail::inertia_from_tree(model, data);  // M = T^T M_tree T
  if (model.has_motors()) data.M += model.B_m;
}

}  // namespace

const MatrixXd& crba(const Model& model, Data& data, const ConstVectorRef& q) {
  detail::joint_sin_cos(model, data, q);
  detail::crba_from_sin_cos(model, data, q);
  return data.M;
}

namespace detail {

void joint_sin_cos(const Model& model, Data& data, const ConstVectorRef& q) {
  check_configuration(model, q);
  const int b = data.trig_begin;
  sin_cos(to_tree(model, data, q, nullptr, nullptr).q + b, data.sin_q.data() + b, data.cos_q.data() + b,
          static_cast<int>(data.sin_q.size()) - b);
}

void crba_from_sin_cos(const Model& model, Data& data, const ConstVectorRef& q) {
  mass_matrix(model, data, to_tree(model, data, q, nullptr, nullptr).q);
}

}  // namespace detail

}  // namespace robodyn
