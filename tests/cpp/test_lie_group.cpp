// The configuration spaces of the free-flyer, spherical and planar joints (cpp/src/lie_group.hpp):
// the exponentials against Rodrigues' formula and long Taylor series, exp and log inverse to each
// other (near 0 and near pi too), d/dt exp(t xi) = xi, one-parameter subgroups, difference
// inverse to integrate, planar = free-flyer in the plane, values of Pinocchio 4.1, and the
// dexp^-1 convention of the Munthe-Kaas integrators, on seeded random inputs.
#include <array>
#include <cstdio>
#include <functional>

#include "../../cpp/src/lie_group.hpp"
#include "check.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;
namespace lie = robodyn::detail;
using Matrix4d = Eigen::Matrix4d;
using Quaterniond = Eigen::Quaterniond;

constexpr double tol = 1e-12;
constexpr int samples = 200;

Vector3d random_vec3(Rng& rng, double scale) {
  return {uniform(rng, -scale, scale), uniform(rng, -scale, scale), uniform(rng, -scale, scale)};
}

Vector6d random_vec6(Rng& rng, double scale) {
  Vector6d x;
  x << random_vec3(rng, scale), random_vec3(rng, scale);
  return x;
}

// a direction drawn uniformly on the sphere
Vector3d random_axis(Rng& rng) {
  Vector3d u;
  do u = random_vec3(rng, 1.0);
  while (u.norm() < 0.1 || u.norm() > 1.0);
  return u.normalized();
}

// a rotation vector of angle in [0, max_angle)
Vector3d random_rotation_vector(Rng& rng, double max_angle) { return uniform(rng, 0.0, max_angle) * random_axis(rng); }

std::array<double, 4> random_quaternion(Rng& rng) {
  Eigen::Vector4d q;
  do q = Eigen::Vector4d(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  while (q.norm() < 0.1 || q.norm() > 1.0);
  q.normalize();
  return {q[0], q[1], q[2], q[3]};
}

std::array<double, 7> random_free_flyer(Rng& rng) {
  const Vector3d p = random_vec3(rng, 2.0);
  const std::array<double, 4> r = random_quaternion(rng);
  return {p[0], p[1], p[2], r[0], r[1], r[2], r[3]};
}

std::array<double, 4> random_planar(Rng& rng) {
  const double th = uniform(rng, -pi, pi);
  return {uniform(rng, -2, 2), uniform(rng, -2, 2), std::cos(th), std::sin(th)};
}

template <int N>
Eigen::Matrix<double, N, 1> vec(const std::array<double, N>& a) {
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(a.data());
}

Matrix4d homogeneous(const lie::PlacementTpl<double>& g) {
  Matrix4d M = Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = g.R;
  M.topRightCorner<3, 1>() = g.p;
  return M;
}

// the 4x4 matrix of xi = [v; w] in se(3)
Matrix4d hat(const Vector6d& xi) {
  Matrix4d X = Matrix4d::Zero();
  X.topLeftCorner<3, 3>() = skew(xi.tail<3>());
  X.topRightCorner<3, 1>() = xi.head<3>();
  return X;
}

// sum_k A^k / (k + shift)!, to 40 terms: exp(A) for shift 0, the left Jacobian V for shift 1
template <typename Matrix>
Matrix power_series(const Matrix& A, int shift) {
  Matrix sum = Matrix::Zero(), term = Matrix::Identity();
  double factorial = 1.0;
  for (int k = 1; k <= shift; ++k) factorial *= k;
  for (int k = 0; k < 40; ++k) {
    sum += term / factorial;
    term = term * A;
    factorial *= k + 1 + shift;
  }
  return sum;
}

// Rodrigues' formula and V in closed form, for angles away from 0
void exp_closed_forms() {
  Rng rng(1);
  for (int n = 0; n < samples; ++n) {
    const Vector6d xi = random_vec6(rng, 2.0);
    const Vector3d v = xi.head<3>(), w = xi.tail<3>();
    const double t = w.norm();
    const Matrix3d W = skew(w);
    const Matrix3d R = Matrix3d::Identity() + std::sin(t) / t * W + (1 - std::cos(t)) / (t * t) * W * W;
    const Matrix3d V = Matrix3d::Identity() + (1 - std::cos(t)) / (t * t) * W + (t - std::sin(t)) / (t * t * t) * W * W;
    CHECK_NEAR(lie::so3_exp(w), R, tol);
    CHECK_NEAR(lie::rotation_from_quaternion(lie::quaternion_exp(w).coeffs().data()), R, tol);
    const lie::PlacementTpl<double> g = lie::se3_exp(xi);
    CHECK_NEAR(g.R, R, tol);
    CHECK_NEAR(g.p, V * v, tol);
    CHECK_NEAR(homogeneous(g), power_series(hat(xi), 0), tol);
  }
}

// log exp = id for angles below pi, exp log = id for every rotation and placement
void exp_log_identities() {
  Rng rng(2);
  for (int n = 0; n < samples; ++n) {
    const Vector3d w = random_rotation_vector(rng, pi);
    Vector6d xi;
    xi << random_vec3(rng, 2.0), w;
    CHECK_NEAR(lie::so3_log(lie::so3_exp(w)), w, tol);
    CHECK_NEAR(lie::quaternion_log(lie::quaternion_exp(w)), w, tol);
    CHECK_NEAR(lie::se3_log(lie::se3_exp(xi)), xi, tol);
    const std::array<double, 4> r = random_quaternion(rng);
    const Matrix3d R = lie::rotation_from_quaternion(r.data());
    CHECK_NEAR(lie::so3_exp(lie::so3_log(R)), R, tol);
    const lie::PlacementTpl<double> g{R, random_vec3(rng, 2.0)};
    CHECK_NEAR(homogeneous(lie::se3_exp(lie::se3_log(g))), homogeneous(g), tol);
  }
}

// d/dt exp(t xi) at t = 0 is hat(xi): fourth-order central differences, h = 1e-3
void exp_derivative_at_zero() {
  Rng rng(3);
  const double h = 1e-3;
  auto derivative = [h](const std::function<Matrix4d(double)>& f) -> Matrix4d {
    return (8 * (f(h) - f(-h)) - (f(2 * h) - f(-2 * h))) / (12 * h);
  };
  for (int n = 0; n < samples; ++n) {
    const Vector6d xi = random_vec6(rng, 2.0);
    const Matrix4d d6 = derivative([&](double t) { return homogeneous(lie::se3_exp(Vector6d(t * xi))); });
    CHECK_NEAR(d6, hat(xi), 1e-11);
    const Vector3d w = xi.tail<3>();
    const Matrix4d d3 = derivative([&](double t) {
      Matrix4d M = Matrix4d::Identity();
      M.topLeftCorner<3, 3>() = lie::so3_exp(Vector3d(t * w));
      return M;
    });
    CHECK_NEAR(Matrix3d(d3.topLeftCorner<3, 3>()), skew(w), 1e-11);
  }
}

// exp(t xi) exp(s xi) = exp((t + s) xi)
void one_parameter_subgroups() {
  Rng rng(4);
  for (int n = 0; n < samples; ++n) {
    const Vector6d xi = random_vec6(rng, 2.0);
    const double t = uniform(rng, -1, 1), s = uniform(rng, -1, 1);
    const Matrix4d product = homogeneous(lie::se3_exp(Vector6d(t * xi))) * homogeneous(lie::se3_exp(Vector6d(s * xi)));
    CHECK_NEAR(product, homogeneous(lie::se3_exp(Vector6d((t + s) * xi))), tol);
    const Vector3d w = xi.tail<3>();
    CHECK_NEAR(lie::so3_exp(Vector3d(t * w)) * lie::so3_exp(Vector3d(s * w)), lie::so3_exp(Vector3d((t + s) * w)), tol);
  }
}

// |w| = 1e-9, 1e-6, 1e-3 and about the series thresholds (t^2 = 1e-2, (t/2)^2 = 1e-2): exp, V and
// V^-1 against their power series; logs relative to |w|
void small_angles() {
  Rng rng(5);
  for (const double angle : {1e-9, 1e-6, 1e-3, 0.0999, 0.1001, 0.1999, 0.2001}) {
    for (int n = 0; n < 20; ++n) {
      const Vector3d w = angle * random_axis(rng);
      const Matrix3d W = skew(w);
      const Matrix3d R = power_series(W, 0), V = power_series(W, 1);
      CHECK_NEAR(lie::so3_exp(w), R, 1e-15);
      CHECK_NEAR(lie::rotation_from_quaternion(lie::quaternion_exp(w).coeffs().data()), R, 1e-15);
      CHECK_NEAR(lie::so3_left_jacobian(w), V, 1e-15);
      CHECK_NEAR(Matrix3d(lie::so3_left_jacobian_inverse(w) * V), Matrix3d::Identity(), 1e-15);
      // the quaternion keeps w to full relative precision
      CHECK_NEAR(Vector3d(lie::quaternion_log(lie::quaternion_exp(w)) / angle), Vector3d(w / angle), tol);
      double q1[4];
      const double identity[4] = {0, 0, 0, 1};
      lie::integrate_spherical(identity, w.data(), q1);
      Vector3d back;
      lie::difference_spherical(identity, q1, back.data());
      CHECK_NEAR(Vector3d(back / angle), Vector3d(w / angle), tol);
      // a rotation matrix holds w to round-off of its entries
      CHECK_NEAR(lie::so3_log(R), w, 1e-15);
    }
  }
}

// rotations of angle pi - d: the log gives back w; at pi, one of +-w; past pi, the shortest path
void log_near_pi() {
  Rng rng(6);
  for (const double d : {0.0, 1e-12, 1e-8, 1e-4}) {
    for (int n = 0; n < 50; ++n) {
      const Vector3d u = random_axis(rng), w = (pi - d) * u;
      const Vector3d log = lie::so3_log(lie::so3_exp(w));
      if (d == 0.0) {
        CHECK_NEAR(std::abs(log.dot(u)), pi, tol);
        CHECK_NEAR(lie::so3_exp(log), lie::so3_exp(w), tol);
      } else {
        CHECK_NEAR(log, w, tol);
      }
      Vector6d xi;
      xi << random_vec3(rng, 2.0), w;
      if (d > 0.0) CHECK_NEAR(lie::se3_log(lie::se3_exp(xi)), xi, 1e-11);
      // past pi by d: the relative rotation is reached the short way, about -u
      const std::array<double, 4> q0 = random_quaternion(rng);
      const Vector3d beyond = (pi + d) * u;
      double q1[4];
      Vector3d back;
      lie::integrate_spherical(q0.data(), beyond.data(), q1);
      lie::difference_spherical(q0.data(), q1, back.data());
      if (d > 0.0) CHECK_NEAR(back, Vector3d(beyond - 2 * pi * u), tol);
      CHECK(back.norm() <= pi + 1e-15);
    }
  }
}

// difference(q, integrate(q, v)) = v, integrate(q0, difference(q0, q1)) = q1; unit quaternions out
void difference_inverts_integrate() {
  Rng rng(7);
  for (int n = 0; n < samples; ++n) {
    // free-flyer
    const std::array<double, 7> q = random_free_flyer(rng), q1 = random_free_flyer(rng);
    Vector6d v;
    v << random_vec3(rng, 2.0), random_rotation_vector(rng, pi);
    std::array<double, 7> out;
    Vector6d back;
    lie::integrate_free_flyer(q.data(), v.data(), out.data());
    CHECK(lie::quaternion_norm_error(out.data() + 3) <= 1e-15);
    lie::difference_free_flyer(q.data(), out.data(), back.data());
    CHECK_NEAR(back, v, tol);
    lie::difference_free_flyer(q.data(), q1.data(), back.data());
    lie::integrate_free_flyer(q.data(), back.data(), out.data());
    CHECK_NEAR(vec<7>(out).head<3>(), vec<7>(q1).head<3>(), tol);
    CHECK_NEAR(lie::rotation_from_quaternion(out.data() + 3), lie::rotation_from_quaternion(q1.data() + 3), tol);
    // in place
    std::array<double, 7> in_place = q;
    lie::integrate_free_flyer(in_place.data(), v.data(), in_place.data());
    lie::integrate_free_flyer(q.data(), v.data(), out.data());
    CHECK(in_place == out);

    // spherical
    const std::array<double, 4> r = random_quaternion(rng), r1 = random_quaternion(rng);
    const Vector3d w = random_rotation_vector(rng, pi);
    std::array<double, 4> r_out;
    Vector3d w_back;
    lie::integrate_spherical(r.data(), w.data(), r_out.data());
    CHECK(lie::quaternion_norm_error(r_out.data()) <= 1e-15);
    lie::difference_spherical(r.data(), r_out.data(), w_back.data());
    CHECK_NEAR(w_back, w, tol);
    lie::difference_spherical(r.data(), r1.data(), w_back.data());
    lie::integrate_spherical(r.data(), w_back.data(), r_out.data());
    CHECK_NEAR(lie::rotation_from_quaternion(r_out.data()), lie::rotation_from_quaternion(r1.data()), tol);

    // planar
    const std::array<double, 4> s = random_planar(rng), s1 = random_planar(rng);
    const Vector3d u(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -pi, pi));
    std::array<double, 4> s_out;
    Vector3d u_back;
    lie::integrate_planar(s.data(), u.data(), s_out.data());
    CHECK_NEAR(std::hypot(s_out[2], s_out[3]), 1.0, 1e-15);
    lie::difference_planar(s.data(), s_out.data(), u_back.data());
    CHECK_NEAR(u_back, u, tol);
    lie::difference_planar(s.data(), s1.data(), u_back.data());
    lie::integrate_planar(s.data(), u_back.data(), s_out.data());
    CHECK_NEAR(vec<4>(s_out), vec<4>(s1), tol);
  }
}

// the planar joint is the free-flyer restricted to (x, y, th about z)
void planar_is_free_flyer_in_plane() {
  Rng rng(8);
  auto free_flyer = [](const std::array<double, 4>& s) {
    const double th = std::atan2(s[3], s[2]);
    return std::array<double, 7>{s[0], s[1], 0, 0, 0, std::sin(th / 2), std::cos(th / 2)};
  };
  auto planar = [](const std::array<double, 7>& q) {
    const Matrix3d R = lie::rotation_from_quaternion(q.data() + 3);
    return std::array<double, 4>{q[0], q[1], R(0, 0), R(1, 0)};
  };
  for (int n = 0; n < samples; ++n) {
    const std::array<double, 4> s0 = random_planar(rng), s1 = random_planar(rng);
    const Vector3d u(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -3, 3));
    const Vector6d v = (Vector6d() << u[0], u[1], 0, 0, 0, u[2]).finished();
    std::array<double, 4> s_out;
    std::array<double, 7> q_out;
    lie::integrate_planar(s0.data(), u.data(), s_out.data());
    lie::integrate_free_flyer(free_flyer(s0).data(), v.data(), q_out.data());
    CHECK_NEAR(vec<4>(s_out), vec<4>(planar(q_out)), tol);
    Vector3d u_diff;
    Vector6d v_diff;
    lie::difference_planar(s0.data(), s1.data(), u_diff.data());
    lie::difference_free_flyer(free_flyer(s0).data(), free_flyer(s1).data(), v_diff.data());
    CHECK_NEAR(u_diff, Vector3d(v_diff[0], v_diff[1], v_diff[5]), tol);
    CHECK_NEAR(Vector3d(v_diff.segment<3>(2)), Vector3d::Zero(), tol);
    // the brackets too
    const Vector3d a(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    const Vector6d a6 = (Vector6d() << a[0], a[1], 0, 0, 0, a[2]).finished();
    const Vector6d b6 = lie::se3_bracket(a6, v);
    CHECK_NEAR(lie::se2_bracket(a, u), Vector3d(b6[0], b6[1], b6[5]), tol);
  }
}

// the se(3) bracket is RBDA's motion cross product in [linear; angular] order
void bracket_is_motion_cross_product() {
  Rng rng(9);
  auto swap = [](const Vector6d& x) { return (Vector6d() << x.tail<3>(), x.head<3>()).finished(); };
  for (int n = 0; n < samples; ++n) {
    const Vector6d a = random_vec6(rng, 1.0), b = random_vec6(rng, 1.0);
    CHECK_NEAR(lie::se3_bracket(a, b), swap(cross_motion(swap(a), swap(b))), tol);
  }
}

// Pinocchio 4.1's values for these inputs (pin.exp6, pin.log6, pin.integrate and pin.difference on
// a pin.Model of one JointModelFreeFlyer, JointModelSpherical or JointModelPlanar), printed to 17
// digits
void pinocchio_values() {
  {
    const Vector6d xi = (Vector6d() << 0.3, -0.7, 1.1, 0.9, -1.4, 0.5).finished();
    Matrix3d R;
    R << 0.14655729322255595, -0.7702922206439085, -0.6206213456035443, -0.20286416898467036, 0.5906564392832168,
        -0.7810064658345863, 0.9681771990423225, 0.24036402715204247, -0.06969968225046164;
    const lie::PlacementTpl<double> g = lie::se3_exp(xi);
    CHECK_NEAR(g.R, R, tol);
    CHECK_NEAR(g.p, Vector3d(-0.0572757513188033, -1.0825391754699067, 0.6719866610581069), tol);
  }
  {
    lie::PlacementTpl<double> g{Matrix3d(), Vector3d(0.2, 1.5, -0.8)};
    g.R << -0.35183422041439716, 0.13204906639566416, 0.9267015298408798, 0.08669384969402907, -0.9811479822249707,
        0.1727217803321229, 0.9320390859672263, 0.14110875607099124, 0.33375359352293865;
    const Vector6d log = (Vector6d() << -2.2425137780691715, 0.9584535575771818, 0.9661867295811702,
                          -1.772286300042319, -0.29923355387613054, -2.5426997598135173)
                             .finished();
    CHECK_NEAR(lie::se3_log(g), log, tol);
  }
  {
    const double q[7] = {0.1, -0.4, 0.9, 0.2324952774876386, -0.5812381937190965, 0.34874291623145787, 0.6974858324629157};
    const double v[6] = {0.5, -0.2, 0.8, 1.2, 0.3, -2.1};
    const double q1[7] = {0.3613444186165997,  -1.1546758944189315, 0.9537793235637066, 0.8323247659919998,
                          0.2292845109203816,  -0.14831534109130057, 0.4823553219000856};
    const double qb[7] = {-0.3, 0.8, 0.2, -0.10482848367219183, 0.7337993857053428, 0.4193139346887673, -0.5241424183609591};
    const Vector6d d = (Vector6d() << -1.1412109784467535, 1.1251503865163486, 0.27500944025487173,
                        -1.2358397038852451, -0.7689669268619304, -0.8238931359234967)
                           .finished();
    std::array<double, 7> out;
    Vector6d diff;
    lie::integrate_free_flyer(q, v, out.data());
    CHECK_NEAR(vec<7>(out), (Eigen::Map<const Eigen::Matrix<double, 7, 1>>(q1)), tol);
    lie::difference_free_flyer(q, qb, diff.data());
    CHECK_NEAR(diff, d, tol);
  }
  {
    const double q[4] = {0.32732683535398854, 0.1091089451179962, -0.7637626158259733, 0.5455447255899809};
    const double w[3] = {-0.6, 1.7, 0.4};
    const double q1[4] = {0.6357190532394019, 0.6077728327840295, -0.09781177159380304, 0.4657320328426596};
    const double qb[4] = {-0.20519567041703082, 0.9233805168766387, 0.10259783520851541, -0.3077935056255462};
    std::array<double, 4> out;
    Vector3d diff;
    lie::integrate_spherical(q, w, out.data());
    CHECK_NEAR(vec<4>(out), Eigen::Vector4d(q1[0], q1[1], q1[2], q1[3]), tol);
    lie::difference_spherical(q, qb, diff.data());
    CHECK_NEAR(diff, Vector3d(2.020242422139247, -1.149984147986956, 1.398629369173325), tol);
  }
  {
    const double q[4] = {1.2, -0.3, 0.6967067093471654, 0.7173560908995228};
    const double v[3] = {0.7, -1.3, 2.4};
    const double qb[4] = {-0.5, 2.0, -0.8011436155469337, -0.5984721441039565};
    std::array<double, 4> out;
    Vector3d diff;
    lie::integrate_planar(q, v, out.data());
    CHECK_NEAR(vec<4>(out), Eigen::Vector4d(1.8918711527731342, 0.6145626434269069, -0.9982947757947531, -0.05837414342757985),
               tol);
    lie::difference_planar(q, qb, diff.data());
    CHECK_NEAR(diff, Vector3d(4.264282590923112, -0.3602819347141914, 2.9831853071795864), tol);
  }
  double n[7];
  lie::neutral_free_flyer(n);
  CHECK(vec<7>(std::array<double, 7>{n[0], n[1], n[2], n[3], n[4], n[5], n[6]}) ==
        (Eigen::Matrix<double, 7, 1>() << 0, 0, 0, 0, 0, 0, 1).finished());
  lie::neutral_spherical(n);
  CHECK(Eigen::Vector4d(n[0], n[1], n[2], n[3]) == Eigen::Vector4d(0, 0, 0, 1));
  lie::neutral_planar(n);
  CHECK(Eigen::Vector4d(n[0], n[1], n[2], n[3]) == Eigen::Vector4d(0, 0, 1, 0));
}

// A joint's integrate, difference and dexp_inverse.
template <int NQ, int NV>
struct Joint {
  using Config = std::array<double, NQ>;
  using Tangent = Eigen::Matrix<double, NV, 1>;
  void (*integrate)(const double*, const double*, double*);
  void (*difference)(const double*, const double*, double*);
  void (*dexp_inverse)(const double*, const double*, double*);

  Config exp_at(const Config& g0, const Tangent& theta) const {
    Config g;
    integrate(g0.data(), theta.data(), g.data());
    return g;
  }
  Tangent log_between(const Config& g0, const Config& g1) const {
    Tangent v;
    difference(g0.data(), g1.data(), v.data());
    return v;
  }
  // theta' = dexp_inverse(sign theta, xi)
  Tangent theta_dot(double sign, const Tangent& theta, const Tangent& xi) const {
    const Tangent signed_theta = sign * theta;
    Tangent out;
    dexp_inverse(signed_theta.data(), xi.data(), out.data());
    return out;
  }
};

const Joint<7, 6> free_flyer{lie::integrate_free_flyer<double>, lie::difference_free_flyer<double>,
                             lie::dexp_inverse_free_flyer<double>};
const Joint<4, 3> spherical{lie::integrate_spherical<double>, lie::difference_spherical<double>,
                            lie::dexp_inverse_spherical<double>};
const Joint<4, 3> planar{lie::integrate_planar<double>, lie::difference_planar<double>,
                         lie::dexp_inverse_planar<double>};

template <int NV>
Eigen::Matrix<double, NV, 1> random_tangent(Rng& rng, double scale) {
  Eigen::Matrix<double, NV, 1> x;
  for (int k = 0; k < NV; ++k) x[k] = uniform(rng, -scale, scale);
  return x;
}

// g' = g xi(t), xi(t) = a + t b on [0, T]: g0 exp(theta(T)), theta' = dexp_inverse(sign theta, xi)
// by 200 RK4 steps, against the product of the exponentials of 20000 midpoint steps; returns
// |difference| between the two
template <typename J>
double body_ode_gap(const J& joint, const typename J::Config& g0, const typename J::Tangent& a,
                    const typename J::Tangent& b, double T, double sign) {
  using Tangent = typename J::Tangent;
  auto f = [&](double t, const Tangent& theta) { return joint.theta_dot(sign, theta, Tangent(a + t * b)); };
  Tangent theta = Tangent::Zero();
  const int rk_steps = 200;
  const double h = T / rk_steps;
  for (int k = 0; k < rk_steps; ++k) {
    const double t = k * h;
    const Tangent k1 = f(t, theta), k2 = f(t + h / 2, theta + h / 2 * k1);
    const Tangent k3 = f(t + h / 2, theta + h / 2 * k2), k4 = f(t + h, theta + h * k3);
    theta += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  typename J::Config product = g0;
  const int steps = 20000;
  const double dt = T / steps;
  for (int k = 0; k < steps; ++k) product = joint.exp_at(product, Tangent(dt * (a + (k + 0.5) * dt * b)));
  return joint.log_between(product, joint.exp_at(g0, theta)).norm();
}

// The body velocity of g0 exp(theta + t theta') at t = 0, theta' = dexp_inverse(sign theta, xi), by
// fourth-order central differences of difference(g0 exp(theta), .), h = 1e-3, minus xi.
template <typename J>
double body_velocity_gap(const J& joint, const typename J::Config& g0, const typename J::Tangent& theta,
                         const typename J::Tangent& xi, double sign) {
  using Tangent = typename J::Tangent;
  const Tangent rate = joint.theta_dot(sign, theta, xi);
  const typename J::Config g = joint.exp_at(g0, theta);
  const double h = 1e-3;
  auto at = [&](double t) { return joint.log_between(g, joint.exp_at(g0, Tangent(theta + t * rate))); };
  const Tangent velocity = (8 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12 * h);
  return (velocity - xi).norm();
}

// theta' = dexp^-1_{-theta}(xi): the caller passes -theta. Passing +theta leaves gaps of order
// |theta| |xi|; passing -theta, of the first term dropped, |theta|^4 |xi| / 720.
template <int NQ, int NV>
void check_dexp_inverse(const Joint<NQ, NV>& joint, Rng& rng, const typename Joint<NQ, NV>::Config& g0) {
  const Eigen::Matrix<double, NV, 1> a = random_tangent<NV>(rng, 1.0), b = random_tangent<NV>(rng, 2.0);
  const double right = body_ode_gap(joint, g0, a, b, 0.2, -1.0), wrong = body_ode_gap(joint, g0, a, b, 0.2, 1.0);
  CHECK(right < 1e-6);
  CHECK(wrong > 1e-5);
  const Eigen::Matrix<double, NV, 1> theta = random_tangent<NV>(rng, 0.01), xi = random_tangent<NV>(rng, 1.0);
  const double right_rate = body_velocity_gap(joint, g0, theta, xi, -1.0);
  const double wrong_rate = body_velocity_gap(joint, g0, theta, xi, 1.0);
  CHECK(right_rate < 1e-9);
  CHECK(wrong_rate > 1e-5);
  std::printf("        |gap| over T = 0.2: %.1e (-theta), %.1e (+theta); of the rate at |theta| ~ 0.01: %.1e, %.1e\n",
              right, wrong, right_rate, wrong_rate);
}

void dexp_inverse_convention() {
  Rng rng(10);
  for (int n = 0; n < 5; ++n) {
    check_dexp_inverse(free_flyer, rng, random_free_flyer(rng));
    check_dexp_inverse(spherical, rng, random_quaternion(rng));
    check_dexp_inverse(planar, rng, random_planar(rng));
  }
}

}  // namespace

int main() {
  RUN(exp_closed_forms);
  RUN(exp_log_identities);
  RUN(exp_derivative_at_zero);
  RUN(one_parameter_subgroups);
  RUN(small_angles);
  RUN(log_near_pi);
  RUN(difference_inverts_integrate);
  RUN(planar_is_free_flyer_in_plane);
  RUN(bracket_is_motion_cross_product);
  RUN(pinocchio_values);
  RUN(dexp_inverse_convention);
  return exit_code();
}
