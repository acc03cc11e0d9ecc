#include "robodyn/aba.hpp"

#include <stdexcept>

#include "aba_leading.hpp"
#include "joint.hpp"
#include "robodyn/crba.hpp"
#include "robodyn/friction.hpp"
#include "robodyn/rnea.hpp"

namespace robodyn {
namespace {

// M skew(r): row i is m_i x r
Matrix3d times_skew(const Matrix3d& M, const Vector3d& r) {
  Matrix3d out;
  for (int i = 0; i < 3; ++i) out.row(i) = M.row(i).cross(r.transpose());
  return out;
}

// skew(r) M: column j is r x m_j
Matrix3d skew_times(const Vector3d& r, const Matrix3d& M) {
  Matrix3d out;
  for (int j = 0; j < 3; ++j) out.col(j) = r.cross(M.col(j));
  return out;
}

// E^T B E for a 3x3 block B
template <typename Block>
Matrix3d rotated(const Matrix3d& E, const Block& B) {
  const Matrix3d BE = B.lazyProduct(E);
  return E.transpose().lazyProduct(BE);
}

// X^T A X for a symmetric 6x6 A and X = ^i X_p = diag(E, E) [1 0; -rx 1]: the blocks turned to
// the parent's axes, B = E^T A E, then shifted: C21 = B21 - B22 rx, C11 = B11 - B12 rx + rx C21.
Matrix6d congruence(const Transform& X, const Matrix6d& A) {
  const Matrix3d B11 = rotated(X.E, A.topLeftCorner<3, 3>());
  const Matrix3d B12 = rotated(X.E, A.topRightCorner<3, 3>());
  const Matrix3d B22 = rotated(X.E, A.bottomRightCorner<3, 3>());
  const Matrix3d C21 = B12.transpose() - times_skew(B22, X.r);
  Matrix6d C;
  C.topLeftCorner<3, 3>() = B11 - times_skew(B12, X.r) + skew_times(X.r, C21);
  C.bottomLeftCorner<3, 3>() = C21;
  C.topRightCorner<3, 3>() = C21.transpose();
  C.bottomRightCorner<3, 3>() = B22;
  return C;
}

}  // namespace

namespace detail {

void aba_leading(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                 const ConstVectorRef& tau, int n) {
  const VectorXd* tau_f = model.has_friction() ? &friction_torque(model, data, qd) : nullptr;
  // pass 1: velocities, velocity-product accelerations, rigid-body inertias and bias forces
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    const int k = detail::axis_index(model.joint_type[i]);
    const Transform& X = data.X_up[i] = detail::joint_transform(model, i, q[i]);
    Vector6d& v = data.v[i];
    if (p < 0)
      v.setZero();
    else
      v = X.apply(data.v[p]);
    data.c_bias[i] = detail::cross_joint(v, k, qd[i]);  // v x vJ, since vJ x vJ = 0
    v[k] += qd[i];
    const Inertia& I = model.I[i];
    data.IA[i] = I.matrix();
    data.pA[i] = cross_force(data.v[i], I * data.v[i]);
  }
  // pass 2: articulated-body inertias and bias forces, tip to base
  for (int i = n - 1; i >= 0; --i) {
    const int k = detail::axis_index(model.joint_type[i]);
    data.U[i] = data.IA[i].col(k);
    data.D[i] = data.U[i][k] + (model.has_motors() ? model.B_m(i, i) : 0.0);  // armature
    if (!(data.D[i] > 0.0))
      throw std::domain_error("articulated inertia of joint '" + model.joint_names[i] +
                              "' is not positive (a massless subtree?)");
    data.u[i] = tau[i] - data.pA[i][k] - (tau_f ? (*tau_f)[i] : 0.0);
    const int p = model.parent[i];
    if (p < 0) continue;
    const Matrix6d Ia = data.IA[i] - data.U[i] * data.U[i].transpose() / data.D[i];
    const Vector6d pa = data.pA[i] + Ia * data.c_bias[i] + data.U[i] * (data.u[i] / data.D[i]);
    data.IA[p] += congruence(data.X_up[i], Ia);
    data.pA[p] += data.X_up[i].apply_transpose(pa);
  }
  // pass 3: accelerations, base to tip
  const Vector6d a0 = detail::base_acceleration(model);
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    const int k = detail::axis_index(model.joint_type[i]);
    Vector6d& a = data.a[i];
    a = data.X_up[i].apply(p < 0 ? a0 : data.a[p]) + data.c_bias[i];
    data.qdd[i] = (data.u[i] - data.U[i].dot(a)) / data.D[i];
    a[k] += data.qdd[i];
  }
}

}  // namespace detail

const VectorXd& aba(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                    const ConstVectorRef& tau) {
  detail::check_size(model, q, "q");
  detail::check_size(model, qd, "qd");
  detail::check_size(model, tau, "tau");
  if (!model.is_tree())
    throw std::invalid_argument("aba needs a tree without coordinate map and a diagonal B_m; use forward_dynamics");
  detail::aba_leading(model, data, q, qd, tau, model.nbodies());
  return data.qdd;
}

const VectorXd& forward_dynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                                 const ConstVectorRef& tau) {
  detail::check_size(model, tau, "tau");
  crba(model, data, q);
  nonlinear_effects(model, data, q, qd);
  data.llt.compute(data.M);
  if (data.llt.info() != Eigen::Success)
    throw std::domain_error("the inertia matrix M(q) is not positive definite (a massless subtree?)");
  data.qdd = tau - data.nle;
  if (model.has_friction()) data.qdd -= friction_torque(model, data, qd);
  data.llt.solveInPlace(data.qdd);
  return data.qdd;
}

}  // namespace robodyn
