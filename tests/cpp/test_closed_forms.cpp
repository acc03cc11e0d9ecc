// Closed-form oracles: the planar 2R of docs/math.md §1.1 (built with add_body and from DH tables),
// single pendulums, a Cartesian robot, and a free rigid body on a free-flyer joint.
#include <cmath>

#include "check.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

constexpr double tol = 1e-12;

struct Dynamics {
  Eigen::Matrix2d M;
  Eigen::Vector2d c, g;
};

// docs/math.md §1.1, canonical planar 2R
Dynamics planar_2r_closed_form(const Planar2R& p, const VectorXd& q, const VectorXd& qd) {
  const double a1 = p.I1 + p.m1 * p.d1 * p.d1 + p.I2 + p.m2 * p.d2 * p.d2 + p.m2 * p.l1 * p.l1;
  const double a2 = p.m2 * p.l1 * p.d2, a3 = p.I2 + p.m2 * p.d2 * p.d2;
  const double a4 = p.g0 * (p.m1 * p.d1 + p.m2 * p.l1), a5 = p.g0 * p.m2 * p.d2;
  const double c1 = std::cos(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]), c12 = std::cos(q[0] + q[1]);
  Dynamics d;
  d.M << a1 + 2 * a2 * c2, a3 + a2 * c2, a3 + a2 * c2, a3;
  d.c << -a2 * s2 * (qd[1] * qd[1] + 2 * qd[0] * qd[1]), a2 * s2 * qd[0] * qd[0];
  d.g << a4 * c1 + a5 * c12, a5 * c12;
  return d;
}

void check_against_2r(const Model& model, const Planar2R& p, Rng& rng) {
  Data data(model);
  const VectorXd q = random_vector(rng, 2, pi), qd = random_vector(rng, 2, 3.0), qdd = random_vector(rng, 2, 3.0);
  const Dynamics d = planar_2r_closed_form(p, q, qd);
  CHECK_NEAR(crba(model, data, q), d.M, tol);
  CHECK_NEAR(coriolis(model, data, q, qd), d.c, tol);
  CHECK_NEAR(gravity_torque(model, data, q), d.g, tol);
  CHECK_NEAR(nonlinear_effects(model, data, q, qd), d.c + d.g, tol);
  CHECK_NEAR(rnea(model, data, q, qd, qdd), d.M * qdd + d.c + d.g, tol);
}

void planar_2r_by_add_body() {
  Rng rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Planar2R p = random_planar_2r(rng);
    check_against_2r(planar_2r(p), p, rng);
  }
}

// The same arm as DH tables: standard frames sit at the far end of each link, modified
// frames on each joint, so the CoM lies at d - l (standard) or d (modified) along x.
void planar_2r_by_dh() {
  Rng rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const Planar2R p = random_planar_2r(rng);
    const Vector3d gravity(0.0, -p.g0, 0.0);
    std::vector<dh::Row> standard(2), modified(2);
    standard[0].a = p.l1;
    standard[0].inertia = planar_link(p.m1, p.d1 - p.l1, p.I1);
    standard[1].a = p.l2;
    standard[1].inertia = planar_link(p.m2, p.d2 - p.l2, p.I2);
    modified[0].inertia = planar_link(p.m1, p.d1, p.I1);
    modified[1].a = p.l1;
    modified[1].inertia = planar_link(p.m2, p.d2, p.I2);
    check_against_2r(dh::build(standard, dh::Convention::Standard, gravity), p, rng);
    check_against_2r(dh::build(modified, dh::Convention::Modified, gravity), p, rng);
  }
}

// A bob of mass m at distance l from the pivot, with inertia Ic about its CoM:
// M = J = Ic + m l^2, c = 0, g = dU/dq.
void check_pendulum(const Model& model, double J, double g, double U, Rng& rng, const VectorXd& q) {
  Data data(model);
  const VectorXd qd = random_vector(rng, 1, 3.0), tau = random_vector(rng, 1, 5.0);
  CHECK_NEAR(crba(model, data, q)(0, 0), J, tol);
  CHECK_NEAR(gravity_torque(model, data, q)[0], g, tol);
  CHECK_NEAR(coriolis(model, data, q, qd)[0], 0.0, tol);
  CHECK_NEAR(aba(model, data, q, qd, tau)[0], (tau[0] - g) / J, tol);
  CHECK_NEAR(forward_dynamics(model, data, q, qd, tau)[0], (tau[0] - g) / J, tol);
  CHECK_NEAR(kinetic_energy(model, data, q, qd), 0.5 * J * qd[0] * qd[0], tol);
  CHECK_NEAR(potential_energy(model, data, q), U, tol);
}

void pendulum() {
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const double m = uniform(rng, 0.1, 5.0), l = uniform(rng, 0.1, 2.0), Ic = uniform(rng, 0.0, 0.1);
    const double g0 = 9.81, J = Ic + m * l * l;
    const VectorXd q = random_vector(rng, 1, pi);
    const double s = std::sin(q[0]), c = std::cos(q[0]);
    BodyInertia bob;
    bob.mass = m;
    bob.com = Vector3d(l, 0.0, 0.0);
    bob.inertia = Vector3d(Ic, Ic, Ic).asDiagonal();

    // in the vertical x-y plane about z, gravity along -y: p_c = l (cos q, sin q, 0)
    Model xy("base");
    xy.set_gravity(Vector3d(0.0, -g0, 0.0));
    xy.add_body("bob", "base", "pivot", JointType::Revolute, Vector3d::UnitZ(), Placement{}, bob);
    check_pendulum(xy, J, m * g0 * l * c, m * g0 * l * s, rng, q);

    // in the x-z plane about y, default gravity along -z: p_c = l (cos q, 0, -sin q)
    Model xz("base");
    xz.add_body("bob", "base", "pivot", JointType::Revolute, Vector3d::UnitY(), Placement{}, bob);
    check_pendulum(xz, J, -m * g0 * l * c, -m * g0 * l * s, rng, q);
  }
}

// Three prismatic joints along orthogonal axes a_i (the columns of a random rotation; all
// frames keep the base orientation):
// M = diag(m1 + m2 + m3, m2 + m3, m3), c = 0, g_i = -(masses carried by joint i) g^T a_i.
void cartesian() {
  Rng rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const Matrix3d A = random_rotation(rng);
    const Vector3d gravity = random_vector3(rng, 10.0);
    Model model("base");
    model.set_gravity(gravity);
    Eigen::Vector3d m;
    std::string parent = "base";
    for (int i = 0; i < 3; ++i) {
      BodyInertia body = random_inertia(rng);
      m[i] = body.mass;
      const std::string name = "slide" + std::to_string(i);
      model.add_body(name, parent, "joint" + std::to_string(i), JointType::Prismatic, A.col(i),
                     Placement{Matrix3d::Identity(), random_vector3(rng)}, body);
      parent = name;
    }
    const Vector3d carried(m.sum(), m[1] + m[2], m[2]);
    const Vector3d g = -carried.cwiseProduct(A.transpose() * gravity);
    Data data(model);
    const VectorXd q = random_vector(rng, 3), qd = random_vector(rng, 3), qdd = random_vector(rng, 3);
    CHECK_NEAR(crba(model, data, q), Matrix3d(carried.asDiagonal()), tol);
    CHECK_NEAR(gravity_torque(model, data, q), g, tol);
    CHECK_NEAR(coriolis(model, data, q, qd), Vector3d::Zero(), tol);
    CHECK_NEAR(rnea(model, data, q, qd, qdd), carried.cwiseProduct(qdd) + g, tol);
  }
}

// One free rigid body on a free-flyer joint, body frame at its CoM: with q = [p; quaternion],
// v = [v; w] and qdd = [vdot; wdot] in the body frame (Pinocchio's layout), the Newton-Euler
// equations of the body give tau = [m (vdot + w x v) - m R^T g; I wdot + w x I w] (the force and
// torque on the body in its own frame, g the gravity in the base frame).
void free_body() {
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3d gravity = random_vector3(rng, 10.0);
    BodyInertia body = random_inertia(rng);
    body.com.setZero();
    Model model("world");
    model.set_gravity(gravity);
    const Placement joint = random_placement(rng);
    model.add_body("body", "world", "root", JointType::FreeFlyer, Vector3d::Zero(), joint, body);
    CHECK(model.nq() == 7 && model.nv() == 6);
    Data data(model);
    const Eigen::Quaterniond quaternion = Eigen::Quaterniond(Eigen::Vector4d(random_vector(rng, 4))).normalized();
    VectorXd q(7);
    q << random_vector3(rng), quaternion.coeffs();  // coeffs(): (x, y, z, w)
    const VectorXd qd = random_vector(rng, 6), qdd = random_vector(rng, 6);
    // R: the body's orientation in the world: the joint placement turned by the quaternion
    const Matrix3d R = joint.R * quaternion.toRotationMatrix();
    const Vector3d v = qd.head<3>(), w = qd.tail<3>();
    VectorXd tau(6);
    tau << body.mass * (qdd.head<3>() + w.cross(v)) - body.mass * R.transpose() * gravity,
        body.inertia * qdd.tail<3>() + w.cross(body.inertia * w);
    CHECK_NEAR(rnea(model, data, q, qd, qdd), tau, tol);
  }
}

}  // namespace

int main() {
  RUN(planar_2r_by_add_body);
  RUN(planar_2r_by_dh);
  RUN(pendulum);
  RUN(cartesian);
  RUN(free_body);
  return exit_code();
}
