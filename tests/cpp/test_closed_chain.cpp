// Closed chains: loop residual, Jacobian and bias against finite differences, Newton assembly,
// the KKT and projected forward dynamics against each other and the inverse dynamics, the
// closed-chain inertia against the kinetic energy, simulation of a free five-bar, and no heap
// allocation after ClosedChainData(chain).
#undef NDEBUG  // Eigen's malloc check is an eigen_assert
#define EIGEN_RUNTIME_NO_MALLOC

#include "allocation_counter.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

// Two random serial branches from the base (mixed revolute and prismatic joints about random
// axes) closed by one spatial loop: frame "closure" on the tip of branch B sits, at q_star, at
// the frame "tip" of branch A. The last 3 joints of branch A are passive (indices N - 3 .. N - 1).
struct RandomLoop {
  Model model;
  VectorXd q_star;
};

RandomLoop random_loop(int N, unsigned seed) {
  Rng rng(seed);
  RandomLoop r{Model("base"), VectorXd()};
  Model& model = r.model;
  model.set_gravity(random_vector3(rng, 10.0));
  const int n_b = (N - 3) / 2;  // branch B: bodies 0 .. n_b - 1, branch A: the rest
  for (int i = 0; i < N; ++i) {
    const std::string parent = i == 0 || i == n_b ? "base" : "body" + std::to_string(i - 1);
    const JointType type = uniform(rng, 0.0, 1.0) < 0.7 ? JointType::Revolute : JointType::Prismatic;
    model.add_body("body" + std::to_string(i), parent, "joint" + std::to_string(i), type, random_vector3(rng),
                   random_placement(rng), random_inertia(rng), {}, random_placement(rng));
  }
  model.add_frame("tip", "body" + std::to_string(N - 1), random_placement(rng));
  r.q_star = random_vector(rng, N);
  Data data(model);
  forward_kinematics(model, data, r.q_star);
  const Placement tip = frame_placement(model, data, model.frame_id("tip"));
  const std::string carrier = "body" + std::to_string(n_b - 1);
  const Placement body = frame_placement(model, data, model.frame_id(carrier));
  model.add_frame("closure", carrier, {Matrix3d::Identity(), body.R.transpose() * (tip.p - body.p)});
  return r;
}

ClosedChain chain_of(const RandomLoop& r, int n_a) {
  std::vector<int> actuated;
  for (int i = 0; i < n_a; ++i) actuated.push_back(i);
  return ClosedChain(r.model, {LoopConstraint{r.model.frame_id("tip"), r.model.frame_id("closure"), {}}}, actuated);
}

// Loop functions against central differences of phi and K
void check_loop_derivatives(const ClosedChain& chain, ClosedChainData& d, const VectorXd& q, const VectorXd& qd) {
  const int N = chain.tree_dof(), m = chain.constraints();
  const double h = 1e-6;
  MatrixXd K_fd(m, N);
  for (int k = 0; k < N; ++k) {
    const VectorXd e = VectorXd::Unit(N, k) * h;
    K_fd.col(k) = (VectorXd(loop_residual(chain, d, q + e)) - VectorXd(loop_residual(chain, d, q - e))) / (2 * h);
  }
  CHECK_NEAR(MatrixXd(loop_jacobian(chain, d, q)), K_fd, 1e-8);
  const VectorXd Kdot_qd_fd = (MatrixXd(loop_jacobian(chain, d, q + h * qd)) * qd -
                               MatrixXd(loop_jacobian(chain, d, q - h * qd)) * qd) / (2 * h);
  CHECK_NEAR(VectorXd(loop_acceleration_bias(chain, d, q, qd)), Kdot_qd_fd, 1e-7);
}

void check_random_loop(int N, unsigned seed) {
  const RandomLoop r = random_loop(N, seed);
  const ClosedChain chain = chain_of(r, N - 3);
  ClosedChainData d(chain);
  Rng rng(seed);
  CHECK(chain.constraints() == 3 && chain.dof() == N - 3);
  CHECK(loop_residual(chain, d, r.q_star).norm() < 1e-14);
  check_loop_derivatives(chain, d, random_vector(rng, N), random_vector(rng, N));

  // Newton from a perturbed guess closes the loop with the actuated coordinates as given
  const VectorXd q_act = r.q_star.head(N - 3) + random_vector(rng, N - 3, 0.05);
  const VectorXd guess = r.q_star + random_vector(rng, N, 0.05);
  const VectorXd q = solve_positions(chain, d, q_act, guess);
  CHECK(loop_residual(chain, d, q).lpNorm<Eigen::Infinity>() <= 1e-12 * chain.length_scale());
  CHECK_NEAR(VectorXd(q.head(N - 3)), q_act, 1e-15);

  // W: K W = 0, identity on the actuated rows
  const VectorXd qd_act = random_vector(rng, N - 3), tau_a = random_vector(rng, N - 3);
  const MatrixXd W = velocity_map(chain, d, q);
  CHECK_NEAR(MatrixXd(loop_jacobian(chain, d, q) * W), MatrixXd::Zero(3, N - 3), 1e-12);
  CHECK_NEAR(MatrixXd(W.topRows(N - 3)), MatrixXd::Identity(N - 3, N - 3), 0.0);
  const VectorXd x = assemble(chain, d, q_act, qd_act, guess);
  CHECK_NEAR(VectorXd(x.tail(N)), VectorXd(W * qd_act), 1e-14);

  // KKT: K qdd + Kdot qd = 0, M qdd + h = S tau_a + K^T lambda
  const VectorXd qd = x.tail(N);
  const VectorXd qdd = closed_chain_dynamics(chain, d, q, qd, tau_a);
  const VectorXd lambda = d.lambda;
  CHECK_NEAR(VectorXd(loop_jacobian(chain, d, q) * qdd + loop_acceleration_bias(chain, d, q, qd)),
             VectorXd::Zero(3), 1e-10);
  VectorXd tau = VectorXd::Zero(N);
  tau.head(N - 3) = tau_a;
  tau += MatrixXd(loop_jacobian(chain, d, q)).transpose() * lambda;
  CHECK_NEAR(VectorXd(rnea(chain.model(), d.data, q, qd, qdd)), tau, 1e-10);

  // the projected form in independent coordinates, and inverse dynamics
  const VectorXd qdd_a = closed_chain_forward_dynamics(chain, d, q_act, qd_act, tau_a, guess);
  CHECK_NEAR(qdd_a, VectorXd(qdd.head(N - 3)), 1e-10);
  CHECK_NEAR(VectorXd(closed_chain_inverse_dynamics(chain, d, q_act, qd_act, qdd_a, guess)), tau_a, 1e-10);

  // M_closed: 1/2 qd_a^T M_closed qd_a is the mechanism's kinetic energy
  const MatrixXd M_closed = closed_chain_mass_matrix(chain, d, q_act, guess);
  CHECK_NEAR(M_closed, MatrixXd(M_closed.transpose()), 1e-15);
  CHECK_NEAR(0.5 * qd_act.dot(M_closed * qd_act), kinetic_energy(chain.model(), d.data, q, qd), 1e-12);
}

// Every closed-chain call, and integrator steps, after ClosedChainData(chain)
void check_allocation_free(int N, unsigned seed) {
  const RandomLoop r = random_loop(N, seed);
  const ClosedChain chain = chain_of(r, N - 3);
  ClosedChainData d(chain);
  Rng rng(seed);
  const VectorXd q_act = r.q_star.head(N - 3), qd_act = random_vector(rng, N - 3), tau_a = random_vector(rng, N - 3);
  const VectorXd q = r.q_star, qd = random_vector(rng, N), guess = q + random_vector(rng, N, 0.01);
  CHECK_NO_ALLOCATION(loop_residual(chain, d, q));
  CHECK_NO_ALLOCATION(loop_jacobian(chain, d, q));
  CHECK_NO_ALLOCATION(loop_acceleration_bias(chain, d, q, qd));
  CHECK_NO_ALLOCATION(solve_positions(chain, d, q_act, guess));
  CHECK_NO_ALLOCATION(velocity_map(chain, d, q));
  CHECK_NO_ALLOCATION(closed_chain_dynamics(chain, d, q, qd, tau_a));
  CHECK_NO_ALLOCATION(assemble(chain, d, q_act, qd_act, q));
  CHECK_NO_ALLOCATION(closed_chain_mass_matrix(chain, d, q_act, q));
  CHECK_NO_ALLOCATION(closed_chain_forward_dynamics(chain, d, q_act, qd_act, tau_a, q));
  CHECK_NO_ALLOCATION(closed_chain_inverse_dynamics(chain, d, q_act, qd_act, tau_a, q));
  VectorXd x = assemble(chain, d, q_act, qd_act, q);
  ClosedChainRk4 rk4(chain);
  ClosedChainDopri5 dopri(chain);
  double t = 0.0;
  bool advanced = false;
  CHECK_NO_ALLOCATION(rk4.step(d, x, tau_a, 1e-3));
  CHECK_NO_ALLOCATION(advanced = dopri.advance(d, t, x, 0.01, tau_a));
  CHECK(advanced && x.allFinite());
}

// The planar five-bar: two 2-link arms from base joints a distance l0 apart, tips joined
Model five_bar() {
  Model model("base");
  model.set_gravity(Vector3d(0.0, -9.81, 0.0));
  const Vector3d z = Vector3d::UnitZ();
  const double l0 = 0.3, l1 = 0.5, l2 = 0.6;
  auto at = [](double x) { return Placement{Matrix3d::Identity(), Vector3d(x, 0.0, 0.0)}; };
  model.add_body("link1", "base", "joint1", JointType::Revolute, z, at(0.0), planar_link(1.0, 0.2, 0.02));
  model.add_body("link2", "base", "joint2", JointType::Revolute, z, at(l0), planar_link(1.2, 0.25, 0.03));
  model.add_body("link3", "link1", "joint3", JointType::Revolute, z, at(l1), planar_link(0.8, 0.3, 0.025));
  model.add_body("link4", "link2", "joint4", JointType::Revolute, z, at(l1), planar_link(0.7, 0.3, 0.02));
  model.add_frame("link3_tip", "link3", at(l2));
  model.add_frame("link4_tip", "link4", at(l2));
  return model;
}

// A free five-bar under RK4 and Dormand-Prince: the loop stays closed and the energy constant
void check_free_five_bar() {
  const Model model = five_bar();
  const ClosedChain chain(model, {LoopConstraint{model.frame_id("link3_tip"), model.frame_id("link4_tip"), {}}},
                          {0, 1});
  CHECK(chain.constraints() == 2);  // the automatic directions span the plane
  ClosedChainData d(chain);
  // elbows out: joint 3 turned left of link 1, joint 4 right of link 2
  const VectorXd guess = (VectorXd(4) << 1.8, 1.2, -1.0, 1.0).finished();
  VectorXd x = assemble(chain, d, Eigen::Vector2d(1.8, 1.2), Eigen::Vector2d(1.0, -0.5), guess);
  ClosedChainSystem system(chain);
  const double E0 = system.energy(d, x);
  ClosedChainDopri5 dopri(chain, AdaptiveOptions{1e-10, 1e-12});
  ClosedChainRk4 rk4(chain);
  VectorXd x_rk4 = x;
  double t = 0.0, worst = 0.0, worst_rk4 = 0.0, drift = 0.0;
  const VectorXd zero = VectorXd::Zero(2);
  for (int k = 1; k <= 100; ++k) {
    CHECK(dopri.advance(d, t, x, 0.01 * k, zero));
    for (int s = 0; s < 10; ++s) rk4.step(d, x_rk4, zero, 1e-3);
    worst = std::max(worst, loop_residual(chain, d, x.head(4)).lpNorm<Eigen::Infinity>());
    worst_rk4 = std::max(worst_rk4, loop_residual(chain, d, x_rk4.head(4)).lpNorm<Eigen::Infinity>());
    drift = std::max(drift, std::abs(system.energy(d, x) - E0));
  }
  std::cout << "free five-bar over 1 s: |phi| <= " << worst << " (rk45), " << worst_rk4 << " (rk4, dt 1 ms); |E - E0| <= "
            << drift << " of " << E0 << "\n";
  CHECK(worst < 1e-9 && worst_rk4 < 1e-7);
  CHECK(drift < 1e-7 * std::max(1.0, std::abs(E0)));
}

void check_errors() {
  const Model model = five_bar();
  const int a = model.frame_id("link3_tip"), b = model.frame_id("link4_tip");
  CHECK_THROWS(ClosedChain(model, {LoopConstraint{a, b, {}}}, {0}), ModelError, "leaves 2 degrees of freedom");
  CHECK_THROWS(ClosedChain(model, {LoopConstraint{a, b, {}}}, {0, 0}), ModelError, "given twice");
  CHECK_THROWS(ClosedChain(model, {LoopConstraint{a, a, {}}}, {0, 1}), ModelError, "itself");
  CHECK_THROWS(ClosedChain(model, {}, {0, 1, 2, 3}), ModelError, "at least one loop");
  Matrix3Xd D(3, 2);
  D << 1, 2, 0, 0, 0, 0;
  CHECK_THROWS(ClosedChain(model, {LoopConstraint{a, b, D}}, {0, 1}), ModelError, "linearly dependent");
  const ClosedChain chain(model, {LoopConstraint{a, b, {}}}, {0, 1});
  ClosedChainData d(chain);
  // the tips 1.3 m apart, links of 0.6 m: out of reach
  CHECK_THROWS(solve_positions(chain, d, Eigen::Vector2d(pi, 0.0), VectorXd::Zero(4)), std::domain_error,
               "do not close");
  CHECK_THROWS(solve_positions(chain, d, Eigen::Vector2d(1.0, 1.0), VectorXd::Zero(3)), std::invalid_argument,
               "q_guess has size 3");
}

}  // namespace

int main() {
  check_random_loop(7, 3);
  check_random_loop(9, 21);
  check_allocation_free(7, 3);
  check_free_five_bar();
  check_errors();
  return exit_code();
}
