// Spatial vector algebra with fixed-size types (Featherstone, RBDA ch. 2).
//
// Motion and force vectors are 6-vectors in the book's order: angular part first,
// m = [omega; v], f = [n; f]. A Transform X = (E, r) maps coordinates of frame A to
// frame B (^B X_A): E rotates A coordinates into B coordinates, r is the origin of B
// expressed in A.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace robodyn {

using Vector3d = Eigen::Vector3d;
using Matrix3d = Eigen::Matrix3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// The cross-product matrix: skew(a) b = a x b.
inline Matrix3d skew(const Vector3d& a) {
  Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

/// Motion cross product v x m (RBDA eq. 2.31).
inline Vector6d cross_motion(const Vector6d& v, const Vector6d& m) {
  const Vector3d w = v.head<3>(), vo = v.tail<3>();
  Vector6d out;
  out.head<3>() = w.cross(m.head<3>());
  out.tail<3>() = w.cross(m.tail<3>()) + vo.cross(m.head<3>());
  return out;
}

/// Force cross product v x* f (RBDA eq. 2.32).
inline Vector6d cross_force(const Vector6d& v, const Vector6d& f) {
  const Vector3d w = v.head<3>(), vo = v.tail<3>();
  Vector6d out;
  out.head<3>() = w.cross(f.head<3>()) + vo.cross(f.tail<3>());
  out.tail<3>() = w.cross(f.tail<3>());
  return out;
}

/// Plücker transform ^B X_A = (E, r).
struct Transform {
  Matrix3d E = Matrix3d::Identity();
  Vector3d r = Vector3d::Zero();

  /// ^B X_A m: motion from A to B coordinates.
  Vector6d apply(const Vector6d& m) const {
    Vector6d out;
    out.head<3>() = E * m.head<3>();
    out.tail<3>() = E * (m.tail<3>() - r.cross(m.head<3>()));
    return out;
  }

  /// (^B X_A)^T f: force from B to A coordinates (= ^A X_B^* f).
  Vector6d apply_transpose(const Vector6d& f) const {
    Vector6d out;
    out.tail<3>() = E.transpose() * f.tail<3>();
    out.head<3>() = E.transpose() * f.head<3>() + r.cross(out.tail<3>());
    return out;
  }

  /// The 6x6 motion transform matrix [E 0; -E rx E].
  Matrix6d matrix() const {
    Matrix6d X;
    X.topLeftCorner<3, 3>() = E;
    X.topRightCorner<3, 3>().setZero();
    X.bottomLeftCorner<3, 3>() = -E * skew(r);
    X.bottomRightCorner<3, 3>() = E;
    return X;
  }
};

/// Rigid-body spatial inertia about a frame origin: mass m, first moment h = m c,
/// rotational inertia I about the origin (RBDA eq. 2.63).
struct Inertia {
  double m = 0.0;
  Vector3d h = Vector3d::Zero();
  Matrix3d I = Matrix3d::Zero();

  /// From mass, centre of mass c and inertia Ic about the centre of mass.
  static Inertia from_com(double mass, const Vector3d& c, const Matrix3d& Ic) {
    const Matrix3d C = skew(c);
    return Inertia{mass, mass * c, Ic - mass * C * C};
  }

  /// I v for a motion v: the momentum [n; f].
  Vector6d operator*(const Vector6d& v) const {
    const Vector3d w = v.head<3>(), vo = v.tail<3>();
    Vector6d out;
    out.head<3>() = I * w + h.cross(vo);
    out.tail<3>() = m * vo - h.cross(w);
    return out;
  }

  /// I e_k: the k-th column of the 6x6 matrix, the momentum of a unit motion along axis k.
  Vector6d column(int k) const {
    Vector6d out;
    if (k < 3) {
      out.head<3>() = I.col(k);
      out.tail<3>() = -h.cross(Vector3d::Unit(k));
    } else {
      out.head<3>() = h.cross(Vector3d::Unit(k - 3));
      out.tail<3>() = m * Vector3d::Unit(k - 3);
    }
    return out;
  }

  Inertia& operator+=(const Inertia& other) {
    m += other.m;
    h += other.h;
    I += other.I;
    return *this;
  }

  /// X^T I X with X = ^B X_A: this inertia (in B) expressed in A (RBDA eq. 2.66).
  Inertia transformed_by_transpose(const Transform& X) const {
    Inertia out;
    out.add_transformed(*this, X);
    return out;
  }

  /// *this += X^T Y X: the inertia Y (in B) expressed in A and added, as a composite inertia
  /// collects its subtree. Out of line (spatial.cpp): every algorithm runs the same code.
  Inertia& add_transformed(const Inertia& Y, const Transform& X);

  /// The 6x6 matrix [I hx; -hx m 1].
  Matrix6d matrix() const {
    Matrix6d M;
    const Matrix3d H = skew(h);
    M.topLeftCorner<3, 3>() = I;
    M.topRightCorner<3, 3>() = H;
    M.bottomLeftCorner<3, 3>() = -H;
    M.bottomRightCorner<3, 3>() = m * Matrix3d::Identity();
    return M;
  }
};

}  // namespace robodyn
