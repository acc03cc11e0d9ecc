// Internal: the configuration spaces of the multi-dof joints, in Pinocchio's layouts.
//
// Free-flyer, SE(3): q = [p; x, y, z, w] (nq 7), the placement of the child frame in the parent
// frame, its axes R from the unit quaternion and its origin p; v = [linear; angular] (nv 6), the
// body twist, in child coordinates. Spherical, SO(3): q = [x, y, z, w] (nq 4), v = the angular
// velocity in child coordinates (nv 3). Planar, SE(2): q = [x, y, cos th, sin th] (nq 4), a motion
// in the parent's x-y plane about z; v = [vx, vy, omega] in child coordinates (nv 3).
//
// integrate(q, v) = q exp(v) and difference(q0, q1) = log(q0^-1 q1), the shortest path (the
// relative quaternion taken with w >= 0). integrate writes its rotation part normalized.
#pragma once

#include <cmath>

#include <Eigen/Geometry>

#include "robodyn/spatial.hpp"
#include "scalar.hpp"

namespace robodyn::detail {
inline namespace ROBODYN_FLAVOUR {

template <typename S>
using Quaternion = Eigen::Quaternion<S>;

/// As robodyn::Placement, for the scalar S: x_parent = R x_child + p.
template <typename S>
struct PlacementTpl {
  Matrix3<S> R;
  Vector3<S> p;
};

// ---- coefficients of the exponential maps ----

/// The squared angle below which a coefficient comes from its Taylor series: to the x^8 term
/// the series is below round-off there, and the closed forms (1 - ...) / t^2 lose at most
/// 12 eps / 1e-2, 3e-13 relative, above it.
inline constexpr double kSeriesBelow = 1e-2;

/// x2 where the closed form is taken, else 1: the closed forms stay finite at 0.
template <typename S>
inline S closed_form_argument(const S& x2) {
  return select(x2 < kSeriesBelow, S(1), x2);
}

/// sin(x) / x from x and sin x.
template <typename S>
inline S sinc(const S& x, const S& sin_x) {
  const S x2 = x * x;
  const S series = S(1) - x2 / 6 * (S(1) - x2 / 20 * (S(1) - x2 / 42 * (S(1) - x2 / 72)));
  return select(x2 < kSeriesBelow, series, sin_x / select(x2 < kSeriesBelow, S(1), x));
}

/// The half angle of the rotation exp(w), t = |w|: sin(t/2) / (t/2) and cos(t/2).
template <typename S>
struct HalfAngle {
  S sinc;
  S cos;
};

template <typename S>
inline HalfAngle<S> half_angle(const Vector3<S>& w) {
  using std::sqrt;
  const S half = sqrt(w.squaredNorm()) / 2;
  S s, c;
  sin_cos(half, s, c);
  return {sinc(half, s), c};
}

/// (1 - sin t / t) / t^2 from t^2 and the half angle.
template <typename S>
inline S one_minus_sinc_over_t2(const S& t2, const HalfAngle<S>& h) {
  const S series =
      S(1) / 6 - t2 / 120 + t2 * t2 / 5040 - t2 * t2 * t2 / 362880 + t2 * t2 * t2 * t2 / 39916800;
  return select(t2 < kSeriesBelow, series, (S(1) - h.sinc * h.cos) / closed_form_argument(t2));
}

/// (1 - (t/2) cot(t/2)) / t^2 from t^2 and the half angle.
template <typename S>
inline S one_minus_half_cot_over_t2(const S& t2, const HalfAngle<S>& h) {
  const S series =
      S(1) / 12 + t2 / 720 + t2 * t2 / 30240 + t2 * t2 * t2 / 1209600 + t2 * t2 * t2 * t2 / 47900160;
  return select(t2 < kSeriesBelow, series, (S(1) - h.cos / h.sinc) / closed_form_argument(t2));
}

// ---- SO(3) ----

/// The rotation of the unit quaternion (x, y, z, w).
template <typename S>
inline Matrix3<S> rotation_from_quaternion(const S* xyzw) {
  return Eigen::Map<const Quaternion<S>>(xyzw).toRotationMatrix();
}

/// | |q| - 1 |, how far (x, y, z, w) is from a unit quaternion.
template <typename S>
inline S quaternion_norm_error(const S* xyzw) {
  using std::abs;
  return abs(Eigen::Map<const Eigen::Matrix<S, 4, 1>>(xyzw).norm() - S(1));
}

/// exp3(w) as a unit quaternion: [sin(t/2) w / t; cos(t/2)], t = |w|.
template <typename S>
inline Quaternion<S> quaternion_exp(const Vector3<S>& w) {
  const HalfAngle<S> h = half_angle(w);
  Quaternion<S> q;
  q.vec() = h.sinc / 2 * w;
  q.w() = h.cos;
  return q;
}

/// log3 of a unit quaternion, the rotation vector t n / |n| of angle t = 2 atan2(|n|, w) in
/// [0, pi], n = q.vec(), with q taken with w >= 0.
template <typename S>
inline Vector3<S> quaternion_log(const Quaternion<S>& q) {
  using std::atan2;
  using std::sqrt;
  const S sign = select(q.w() < 0, S(-1), S(1));
  const Vector3<S> n = sign * q.vec();
  const S w = sign * q.w();
  // 2 atan2(|n|, w) / |n| = 2 atan(y) / (y w), y = |n| / w, by its series (to y^8) when y^2 < 1e-4
  const S n2 = n.squaredNorm();
  const auto small = n2 < S(1e-4) * w * w;
  const S y2 = n2 / select(small, w * w, S(1));
  const S series = (S(1) - y2 / 3 + y2 * y2 / 5 - y2 * y2 * y2 / 7 + y2 * y2 * y2 * y2 / 9) / select(small, w, S(1));
  const S norm = sqrt(n2);
  const S closed = atan2(norm, w) / select(small, S(1), norm);
  return 2 * select(small, series, closed) * n;
}

/// exp3(w) = I + (sin t / t) [w] + ((1 - cos t) / t^2) [w]^2, t = |w| (Rodrigues).
template <typename S>
inline Matrix3<S> so3_exp(const Vector3<S>& w) {
  const HalfAngle<S> h = half_angle(w);
  const Matrix3<S> W = skew(w);
  // sin t / t = sinc(t/2) cos(t/2), (1 - cos t) / t^2 = sinc(t/2)^2 / 2
  return Matrix3<S>::Identity() + h.sinc * h.cos * W + h.sinc * h.sinc / 2 * W * W;
}

/// The unit quaternion of a rotation, w >= 0, by Shepperd's method: the largest of
/// 4 w^2 = 1 + tr R and 4 x^2 = 1 + 2 R_xx - tr R (and y, z) gives its component by a square root,
/// the others by the sums and differences of the off-diagonal entries over it.
template <typename S>
inline Quaternion<S> quaternion_from_rotation(const Matrix3<S>& R) {
  using std::sqrt;
  const S tr = R.trace();
  // the largest square is at least 1 (the four add up to 4): max(d, 1) keeps the others finite
  auto root = [](const S& d) { return sqrt(select(d > S(1), d, S(1))); };
  S largest = S(1) + tr;
  const S r = root(largest);
  Quaternion<S> q;
  q.w() = r / 2;
  q.x() = (R(2, 1) - R(1, 2)) / (2 * r);
  q.y() = (R(0, 2) - R(2, 0)) / (2 * r);
  q.z() = (R(1, 0) - R(0, 1)) / (2 * r);
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const S d = S(1) + 2 * R(i, i) - tr;
    const S ri = root(d);
    Quaternion<S> qi;
    qi.vec()[i] = ri / 2;
    qi.w() = (R(k, j) - R(j, k)) / (2 * ri);
    qi.vec()[j] = (R(i, j) + R(j, i)) / (2 * ri);
    qi.vec()[k] = (R(i, k) + R(k, i)) / (2 * ri);
    const auto larger = d > largest;
    for (int c = 0; c < 4; ++c) q.coeffs()[c] = select(larger, qi.coeffs()[c], q.coeffs()[c]);
    largest = select(larger, d, largest);
  }
  const S sign = select(q.w() < 0, S(-1), S(1));
  q.coeffs() *= sign;
  return q;
}

/// log3(R), the rotation vector of angle in [0, pi].
template <typename S>
inline Vector3<S> so3_log(const Matrix3<S>& R) {
  return quaternion_log(quaternion_from_rotation(R));
}

// ---- SE(3) ----

/// The left Jacobian of SO(3), V(w) = I + ((1 - cos t) / t^2) [w] + ((t - sin t) / t^3) [w]^2.
template <typename S>
inline Matrix3<S> so3_left_jacobian(const Vector3<S>& w) {
  const HalfAngle<S> h = half_angle(w);
  const Matrix3<S> W = skew(w);
  return Matrix3<S>::Identity() + h.sinc * h.sinc / 2 * W + one_minus_sinc_over_t2(w.squaredNorm(), h) * W * W;
}

/// V(w)^-1 = I - [w] / 2 + ((1 - (t/2) cot(t/2)) / t^2) [w]^2.
template <typename S>
inline Matrix3<S> so3_left_jacobian_inverse(const Vector3<S>& w) {
  const HalfAngle<S> h = half_angle(w);
  const Matrix3<S> W = skew(w);
  return Matrix3<S>::Identity() - W / 2 + one_minus_half_cot_over_t2(w.squaredNorm(), h) * W * W;
}

/// exp6(xi), xi = [v; w]: R = exp3(w), p = V(w) v.
template <typename S>
inline PlacementTpl<S> se3_exp(const Vector6<S>& xi) {
  const Vector3<S> v = xi.template head<3>(), w = xi.template tail<3>();
  return {so3_exp(w), so3_left_jacobian(w) * v};
}

/// log6(g) = [V(w)^-1 p; w], w = log3(R).
template <typename S>
inline Vector6<S> se3_log(const PlacementTpl<S>& g) {
  const Vector3<S> w = so3_log(g.R);
  Vector6<S> xi;
  xi << so3_left_jacobian_inverse(w) * g.p, w;
  return xi;
}

// ---- the joints' configurations ----

/// q normalized: divided by its norm.
template <typename S>
inline Quaternion<S> normalized(const Quaternion<S>& q) {
  return Quaternion<S>(q.coeffs() / q.coeffs().norm());
}

template <typename S>
inline void write(const Quaternion<S>& q, S* xyzw) {
  for (int c = 0; c < 4; ++c) xyzw[c] = q.coeffs()[c];
}

/// The identity: p = 0, quaternion (0, 0, 0, 1).
template <typename S>
inline void neutral_free_flyer(S* q) {
  for (int c = 0; c < 6; ++c) q[c] = S(0);
  q[6] = S(1);
}

/// out = q exp6(v): quaternion q_R exp3(w), origin p + R V(w) v. out may be q.
template <typename S>
inline void integrate_free_flyer(const S* q, const S* v, S* out) {
  const Eigen::Map<const Vector3<S>> p(q), linear(v), w(v + 3);
  const Quaternion<S> r(Eigen::Map<const Quaternion<S>>(q + 3));
  const Vector3<S> p_out = p + r * (so3_left_jacobian(Vector3<S>(w)) * linear);
  write(normalized(Quaternion<S>(r * quaternion_exp(Vector3<S>(w)))), out + 3);
  for (int c = 0; c < 3; ++c) out[c] = p_out[c];
}

/// v = log6(q0^-1 q1) = [V(w)^-1 R0^T (p1 - p0); w], w = log3(q0^-1 q1) by the shortest path.
template <typename S>
inline void difference_free_flyer(const S* q0, const S* q1, S* v) {
  const Eigen::Map<const Vector3<S>> p0(q0), p1(q1);
  const Eigen::Map<const Quaternion<S>> r0(q0 + 3), r1(q1 + 3);
  const Vector3<S> w = quaternion_log(Quaternion<S>(r0.conjugate() * r1));
  const Vector3<S> linear = so3_left_jacobian_inverse(w) * (r0.conjugate() * Vector3<S>(p1 - p0));
  for (int c = 0; c < 3; ++c) {
    v[c] = linear[c];
    v[3 + c] = w[c];
  }
}

/// The identity quaternion (0, 0, 0, 1).
template <typename S>
inline void neutral_spherical(S* q) {
  for (int c = 0; c < 3; ++c) q[c] = S(0);
  q[3] = S(1);
}

/// out = q exp3(w). out may be q.
template <typename S>
inline void integrate_spherical(const S* q, const S* w, S* out) {
  const Eigen::Map<const Quaternion<S>> r(q);
  write(normalized(Quaternion<S>(r * quaternion_exp(Vector3<S>(Eigen::Map<const Vector3<S>>(w))))), out);
}

/// w = log3(q0^-1 q1), by the shortest path.
template <typename S>
inline void difference_spherical(const S* q0, const S* q1, S* w) {
  const Eigen::Map<const Quaternion<S>> r0(q0), r1(q1);
  Eigen::Map<Vector3<S>> log(w);
  log = quaternion_log(Quaternion<S>(r0.conjugate() * r1));
}

/// The identity (0, 0, 1, 0).
template <typename S>
inline void neutral_planar(S* q) {
  q[0] = q[1] = q[3] = S(0);
  q[2] = S(1);
}

/// out = q exp(v) in SE(2): the turn (cos, sin) rotated by omega, normalized, and the origin
/// p + R V(omega) [vx; vy], where V(omega) = sinc(omega/2) Rot(omega/2). out may be q.
template <typename S>
inline void integrate_planar(const S* q, const S* v, S* out) {
  using std::sqrt;
  const S half = v[2] / 2;
  S s, c;
  sin_cos(half, s, c);
  const S h = sinc(half, s);
  // V [vx; vy] in the child frame, then in the parent's
  const S dx = h * (c * v[0] - s * v[1]), dy = h * (s * v[0] + c * v[1]);
  const S x = q[0] + q[2] * dx - q[3] * dy, y = q[1] + q[3] * dx + q[2] * dy;
  // cos and sin of omega from its half angle, then of th + omega
  const S cw = c * c - s * s, sw = 2 * s * c;
  const S ct = q[2] * cw - q[3] * sw, st = q[3] * cw + q[2] * sw;
  const S norm = sqrt(ct * ct + st * st);
  out[0] = x;
  out[1] = y;
  out[2] = ct / norm;
  out[3] = st / norm;
}

/// v = log(q0^-1 q1) in SE(2): omega = th1 - th0 in (-pi, pi], [vx; vy] = V(omega)^-1 R0^T (p1 - p0),
/// where V(omega)^-1 = Rot(-omega/2) / sinc(omega/2).
template <typename S>
inline void difference_planar(const S* q0, const S* q1, S* v) {
  using std::atan2;
  const S omega = atan2(q0[2] * q1[3] - q0[3] * q1[2], q0[2] * q1[2] + q0[3] * q1[3]);
  const S ex = q1[0] - q0[0], ey = q1[1] - q0[1];
  const S dx = q0[2] * ex + q0[3] * ey, dy = q0[2] * ey - q0[3] * ex;
  const S half = omega / 2;
  S s, c;
  sin_cos(half, s, c);
  const S h = sinc(half, s);
  v[0] = (c * dx + s * dy) / h;
  v[1] = (c * dy - s * dx) / h;
  v[2] = omega;
}

// ---- dexp^-1 for Runge-Kutta-Munthe-Kaas ----
//
// dexp_inverse(theta, xi) = xi - [theta, xi] / 2 + [theta, [theta, xi]] / 12, dexp^-1 to third
// order. For the body-velocity ODE g' = g xi, g(t) = g0 exp(theta(t)) gives
// theta' = dexp^-1_{-theta}(xi): the caller passes -theta (the negated current increment) as the
// first argument.

/// [a, b] = ad_a b in se(3), [linear; angular]: [w_a x v_b - w_b x v_a; w_a x w_b].
template <typename S>
inline Vector6<S> se3_bracket(const Vector6<S>& a, const Vector6<S>& b) {
  const Vector3<S> va = a.template head<3>(), wa = a.template tail<3>();
  const Vector3<S> vb = b.template head<3>(), wb = b.template tail<3>();
  Vector6<S> out;
  out << wa.cross(vb) - wb.cross(va), wa.cross(wb);
  return out;
}

/// [a, b] = a x b in so(3).
template <typename S>
inline Vector3<S> so3_bracket(const Vector3<S>& a, const Vector3<S>& b) {
  return a.cross(b);
}

/// [a, b] in se(2), [vx; vy; omega]: the se(3) bracket restricted to the plane.
template <typename S>
inline Vector3<S> se2_bracket(const Vector3<S>& a, const Vector3<S>& b) {
  return {b[2] * a[1] - a[2] * b[1], a[2] * b[0] - b[2] * a[0], S(0)};
}

/// xi - [theta, xi] / 2 + [theta, [theta, xi]] / 12 with the bracket of the joint's algebra.
template <typename Vector, typename Bracket>
inline Vector dexp_inverse_series(const Vector& theta, const Vector& xi, Bracket bracket) {
  const Vector ad = bracket(theta, xi);
  return xi - ad / 2 + bracket(theta, ad) / 12;
}

/// dexp_inverse_series on the joint's tangent vectors at theta, xi, out (out may be either).
template <typename Vector, typename Bracket, typename S>
inline void dexp_inverse_at(const S* theta, const S* xi, S* out, Bracket bracket) {
  const Vector result = dexp_inverse_series(Vector(Eigen::Map<const Vector>(theta)), Vector(Eigen::Map<const Vector>(xi)), bracket);
  Eigen::Map<Vector> out_map(out);
  out_map = result;
}

template <typename S>
inline void dexp_inverse_free_flyer(const S* theta, const S* xi, S* out) {
  dexp_inverse_at<Vector6<S>>(theta, xi, out, se3_bracket<S>);
}

template <typename S>
inline void dexp_inverse_spherical(const S* theta, const S* xi, S* out) {
  dexp_inverse_at<Vector3<S>>(theta, xi, out, so3_bracket<S>);
}

template <typename S>
inline void dexp_inverse_planar(const S* theta, const S* xi, S* out) {
  dexp_inverse_at<Vector3<S>>(theta, xi, out, se2_bracket<S>);
}

}  // namespace ROBODYN_FLAVOUR
}  // namespace robodyn::detail
