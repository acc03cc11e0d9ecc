// Jdot qd and Jdot of frame origins (task_space.hpp): the closed form of the planar 2R tip,
// Jdot qd = jacobian_derivative qd, and central differences of J along qd, on seeded random
// trees (serial and branched) and on trees behind a coordinate map.
#include "check.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

constexpr double tol = 1e-12;    // between the two recursions, and against the closed form
constexpr double h = 1e-5;       // central-difference step along qd
constexpr double fd_tol = 1e-8;  // against central differences

// Every frame: jdot_qd = Jdot qd; Jdot = (J(q + h qd) - J(q - h qd)) / 2h.
void check_frames(const Model& model, Data& data, const VectorXd& q, const VectorXd& qd) {
  for (int frame = 0; frame < static_cast<int>(model.frames.size()); ++frame) {
    const Matrix6Xd Jdot = jacobian_derivative(model, data, q, qd, frame);
    CHECK_NEAR(jdot_qd(model, data, q, qd, frame), Jdot * qd, tol);
    const Matrix6Xd J_plus = jacobian(model, data, q + h * qd, frame);
    const Matrix6Xd J_fd = (J_plus - jacobian(model, data, q - h * qd, frame)) / (2.0 * h);
    CHECK_NEAR(Jdot, J_fd, fd_tol);
  }
  CHECK(jdot_qd(model, data, q, qd) == jdot_qd(model, data, q, qd, model.end_effector));
  CHECK(jacobian_derivative(model, data, q, qd) == jacobian_derivative(model, data, q, qd, model.end_effector));
}

// The 2R tip (l2 along link 2's x axis) at qdd = 0: a = -l1 qd1^2 (c1, s1) - l2 (qd1 + qd2)^2 (c12, s12).
void check_planar_2r() {
  Rng rng(5);
  const Planar2R p = random_planar_2r(rng);
  Model model = planar_2r(p);
  model.add_frame("tip", "link2", Placement{Matrix3d::Identity(), p.l2 * Vector3d::UnitX()});
  Data data(model);
  const VectorXd q = random_vector(rng, 2, pi), qd = random_vector(rng, 2, 3.0);
  const double q12 = q[0] + q[1], w12 = qd[0] + qd[1];
  Vector6d expected = Vector6d::Zero();
  expected.head<2>() << -p.l1 * std::cos(q[0]) * qd[0] * qd[0] - p.l2 * std::cos(q12) * w12 * w12,
      -p.l1 * std::sin(q[0]) * qd[0] * qd[0] - p.l2 * std::sin(q12) * w12 * w12;
  CHECK_NEAR(jdot_qd(model, data, q, qd, model.frame_id("tip")), expected, tol);
  CHECK(jdot_qd(model, data, q, qd, 0) == Vector6d::Zero());  // the base frame
}

void check_tree(int N, bool branched) {
  const unsigned seed = 3 * N + branched;
  const Model model = random_tree(N, branched, seed);
  Data data(model);
  Rng rng(seed + 500);
  for (int trial = 0; trial < 3; ++trial)
    check_frames(model, data, random_vector(rng, N, pi), random_vector(rng, N, 2.0));
}

// q_tree = T q + q0 onto fewer coordinates: Jdot = Jdot_tree T.
void check_mapped(int N_tree) {
  Model model = random_tree(N_tree, true, 300 + N_tree);
  Rng rng(400 + N_tree);
  const int N = (N_tree + 1) / 2;
  std::vector<std::string> names;
  for (int i = 0; i < N; ++i) names.push_back("q" + std::to_string(i));
  model.set_coordinate_map(random_matrix(rng, N_tree, N), random_vector(rng, N_tree), names,
                           std::vector<JointLimits>(N));
  Data data(model);
  check_frames(model, data, random_vector(rng, N, 1.0), random_vector(rng, N, 1.0));
}

void check_errors() {
  const Model model = random_tree(3, false, 1);
  Data data(model);
  const VectorXd q = VectorXd::Zero(3), qd = VectorXd::Zero(3);
  CHECK_THROWS(jdot_qd(model, data, q, VectorXd::Zero(2), 1), std::invalid_argument, "qd has size 2");
  CHECK_THROWS(jdot_qd(model, data, VectorXd::Zero(4), qd, 1), std::invalid_argument, "q has size 4");
  CHECK_THROWS(jacobian_derivative(model, data, q, qd, 99), std::invalid_argument, "frame index 99");
  CHECK_THROWS(jdot_qd(model, data, q, qd, -1), std::invalid_argument, "frame index -1");
}

}  // namespace

int main() {
  RUN(check_planar_2r);
  for (int N = 1; N <= 20; ++N) {
    const std::string n = std::to_string(N);
    run("serial chain N = " + n, [N] { check_tree(N, false); });
    run("branched tree N = " + n, [N] { check_tree(N, true); });
    run("mapped tree N = " + n, [N] { check_mapped(N); });
  }
  RUN(check_errors);
  return exit_code();
}
