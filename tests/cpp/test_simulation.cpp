// The integrators and controllers: no allocation after construction (Rk4::step open loop and
// under every built-in controller, one Dormand-Prince advance, the elastic, LuGre and momentum
// systems), RK4's 4th order, Dormand-Prince against a fine RK4 solution, the momentum form
// against the velocity form, and LuGre stick-slip of a mass pulled through a spring.
#undef NDEBUG  // Eigen's malloc check is an eigen_assert
#define EIGEN_RUNTIME_NO_MALLOC

#include "allocation_counter.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

// q(t_final) of the 2R from x0 by n RK4 steps of the free motion
VectorXd rk4_free_motion(const Model& model, const VectorXd& x0, double t_final, int n) {
  Rk4 integrator(model);
  Data data(model);
  VectorXd x = x0;
  const VectorXd u = VectorXd::Zero(model.dof());
  for (int k = 0; k < n; ++k) integrator.step(data, x, u, t_final / n);
  return x;
}

void check_allocation_free(const Model& model, Rng& rng) {
  const int N = model.dof();
  std::cout << "allocation, N = " << N << "\n";
  Rk4 integrator(model);
  Data data(model);
  VectorXd x = random_vector(rng, 2 * N, 0.5);
  const VectorXd u = random_vector(rng, N), q_ref = random_vector(rng, N);
  const MatrixXd Kp = 50.0 * MatrixXd::Identity(N, N), Kd = 10.0 * MatrixXd::Identity(N, N);
  const VectorXd times = VectorXd::LinSpaced(5, 0.0, 1.0);
  const MatrixXd samples = random_matrix(rng, 5, N);
  PD pd(Kp, Kd, q_ref);
  PDGravity pd_gravity(model, Kp, Kd, q_ref);
  ComputedTorque computed_torque(model, Kp, Kd, times, samples, samples, samples);
  OpenLoop open_loop(times, samples, Interpolation::ZeroOrderHold);
  Saturation saturated(pd_gravity, VectorXd::Constant(N, 1.0));
  CHECK_NO_ALLOCATION(integrator.step(data, x, u, 1e-3));
  CHECK_NO_ALLOCATION(integrator.step(data, 0.1, x, pd, 1e-3));
  CHECK_NO_ALLOCATION(integrator.step(data, 0.2, x, pd_gravity, 1e-3));
  CHECK_NO_ALLOCATION(integrator.step(data, 0.3, x, computed_torque, 1e-3));
  CHECK_NO_ALLOCATION(integrator.step(data, 0.4, x, open_loop, 1e-3));
  CHECK_NO_ALLOCATION(integrator.step(data, 0.5, x, saturated, 1e-3));
  Dopri5 adaptive(model);
  double t = 0.0;
  bool ok = false;
  CHECK_NO_ALLOCATION(ok = adaptive.advance(data, t, x, 1e-2, pd_gravity));
  CHECK(ok && t == 1e-2 && adaptive.steps() >= 1);
  CHECK(x.allFinite());
}

void check_lugre_and_momentum(const Model& rigid, Rng& rng) {
  Model model = rigid;
  JointFriction lugre;
  lugre.kind = JointFriction::Kind::LuGre;
  lugre.coulomb_pos = lugre.coulomb_neg = 0.5;
  lugre.breakaway = 0.8;
  lugre.stribeck_velocity = 0.1;
  lugre.sigma0 = 1e3;
  lugre.sigma1 = 10.0;
  lugre.viscous = 0.1;
  model.set_friction(0, lugre);
  const int N = model.dof();
  Rk4 integrator(model);
  CHECK(integrator.system().state_size() == 3 * N);
  Data data(model);
  VectorXd x = random_vector(rng, 3 * N, 0.1);
  const VectorXd u = random_vector(rng, N);
  CHECK_NO_ALLOCATION(integrator.step(data, x, u, 1e-4));
  MomentumRk4 momentum(MomentumSystem{rigid});
  Data momentum_data(rigid);
  VectorXd xp = random_vector(rng, 2 * N);
  CHECK_NO_ALLOCATION(momentum.step(momentum_data, xp, u, 1e-3));
}

void check_elastic(const Model& rigid, Rng& rng) {
  const int N = rigid.dof();
  const Model model = reduced_elastic_model(rigid, VectorXd::Constant(N, 0.5));
  const ElasticJoints elastic(VectorXd::Constant(N, 500.0), VectorXd::Constant(N, 0.1));
  ElasticRk4 integrator(ElasticSystem(model, elastic));
  ElasticData data(model);
  ElasticPD controller(model, elastic, 20.0 * MatrixXd::Identity(N, N), 5.0 * MatrixXd::Identity(N, N),
                       random_vector(rng, N));
  VectorXd x = random_vector(rng, 4 * N, 0.1);
  CHECK_NO_ALLOCATION(integrator.step(data, 0.0, x, controller, 1e-3));
  ElasticDopri5 adaptive(ElasticSystem(model, elastic));
  double t = 0.0;
  CHECK_NO_ALLOCATION(adaptive.advance(data, t, x, 1e-2, controller));
  CHECK(x.allFinite() && t == 1e-2);
  // LuGre friction on link 0: the bristle states of (q, theta) join the state
  Model with_lugre = model;
  JointFriction lugre;
  lugre.kind = JointFriction::Kind::LuGre;
  lugre.coulomb_pos = lugre.coulomb_neg = 0.5;
  lugre.sigma0 = 1e3;
  lugre.sigma1 = 10.0;
  with_lugre.set_friction(0, lugre);
  ElasticRk4 bristles(ElasticSystem(with_lugre, elastic));
  CHECK(bristles.system().state_size() == 6 * N && bristles.system().has_lugre_states());
  ElasticData lugre_data(with_lugre);
  VectorXd xz = random_vector(rng, 6 * N, 0.1);
  CHECK_NO_ALLOCATION(bristles.step(lugre_data, 0.0, xz, controller, 1e-4));
  CHECK(xz.allFinite());
}

// halving dt divides the RK4 error by about 2^4 = 16
void check_rk4_order(const Model& model) {
  VectorXd x0(4);
  x0 << 0.3, -0.5, 0.2, 0.1;
  const VectorXd reference = rk4_free_motion(model, x0, 1.0, 4096);
  const double e1 = (rk4_free_motion(model, x0, 1.0, 32) - reference).norm();
  const double e2 = (rk4_free_motion(model, x0, 1.0, 64) - reference).norm();
  std::cout << "RK4 error ratio " << e1 / e2 << "\n";
  CHECK(e1 / e2 > 13.0 && e1 / e2 < 19.0);
}

// Dormand-Prince at rtol 1e-9 agrees with a fine RK4 solution; the momentum form with the velocity form
void check_dopri5_and_momentum(const Model& model) {
  VectorXd x0(4);
  x0 << 0.3, -0.5, 0.2, 0.1;
  const VectorXd reference = rk4_free_motion(model, x0, 1.0, 4096);
  AdaptiveOptions options;
  options.rtol = 1e-9;
  options.atol = 1e-12;
  Dopri5 adaptive(model, options);
  Data data(model);
  VectorXd x = x0;
  double t = 0.0;
  CHECK(adaptive.advance(data, t, x, 1.0, VectorXd::Zero(2)));
  CHECK_NEAR(x, reference, 1e-7);
  std::cout << "DOPRI5: " << adaptive.steps() << " steps, " << adaptive.rejected() << " rejected\n";
  MomentumDopri5 momentum(MomentumSystem(model), options);
  VectorXd xp(4);
  xp << x0.head(2), crba(model, data, x0.head(2)) * x0.tail(2);
  t = 0.0;
  CHECK(momentum.advance(data, t, xp, 1.0, VectorXd::Zero(2)));
  CHECK_NEAR(xp.head(2), reference.head(2), 1e-7);
  // a budget of 3 steps cannot reach t = 1: failure is reported
  options.max_steps = 3;
  Dopri5 budget(model, options);
  x = x0;
  t = 0.0;
  CHECK(!budget.advance(data, t, x, 1.0, VectorXd::Zero(2)) && t < 1.0);
  CHECK_THROWS(budget.advance(data, t, x, 0.0, VectorXd::Zero(2)), std::invalid_argument, "t_end");
  Rk4 rk4(model);
  CHECK_THROWS(rk4.step(data, x, VectorXd::Zero(2), -1e-3), std::invalid_argument, "dt");
  CHECK_THROWS(rk4.step(data, x, VectorXd::Zero(3), 1e-3), std::invalid_argument, "u");
}

// The force k (v t - q) of a spring whose free end moves at constant speed v
class PullingSpring : public Controller {
 public:
  PullingSpring(double k, double v) : k_(k), v_(v), tau_(1) {}
  const VectorXd& torque(double t, const ConstVectorRef& x) override {
    tau_[0] = k_ * (v_ * t - x[0]);
    return tau_;
  }

 private:
  double k_, v_;
  VectorXd tau_;
};

// Canudas de Wit et al. (1995), Fig. 5: m = 1, k = 2, v = 0.1 through LuGre friction gives
// stick phases (v ~ 0 while the spring loads up to about F_S) and slip phases faster than v
void check_lugre_stick_slip() {
  Model model("base");
  model.set_gravity(Vector3d::Zero());
  BodyInertia mass;
  mass.mass = 1.0;
  model.add_body("mass", "base", "slide", JointType::Prismatic, Vector3d::UnitX(), Placement{}, mass);
  JointFriction lugre;
  lugre.kind = JointFriction::Kind::LuGre;
  lugre.coulomb_pos = lugre.coulomb_neg = 1.0;
  lugre.breakaway = 1.5;
  lugre.stribeck_velocity = 0.001;
  lugre.sigma0 = 1e5;
  lugre.sigma1 = std::sqrt(1e5);
  lugre.viscous = 0.4;
  model.set_friction(0, lugre);
  const double k = 2.0, v = 0.1, dt = 1e-3;
  PullingSpring spring(k, v);
  AdaptiveOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  Dopri5 integrator(model, options);
  Data data(model);
  VectorXd x = VectorXd::Zero(3);
  double t = 0.0, max_speed = 0.0, max_stuck_force = 0.0;
  int stuck = 0, samples = 0, slips = 0;
  bool was_stuck = false;
  for (int n = 1; n <= 30000; ++n) {
    CHECK(integrator.advance(data, t, x, n * dt, spring));
    if (t < 5.0) continue;  // past the first stick phase
    const bool is_stuck = std::abs(x[1]) < 1e-3;
    ++samples;
    stuck += is_stuck;
    slips += was_stuck && !is_stuck;
    if (is_stuck) max_stuck_force = std::max(max_stuck_force, k * (v * t - x[0]));
    max_speed = std::max(max_speed, x[1]);
    was_stuck = is_stuck;
  }
  std::cout << "LuGre stick-slip: stuck " << double(stuck) / samples << " of the time, " << slips
            << " slips, top speed " << max_speed << ", largest force while stuck " << max_stuck_force << "\n";
  CHECK(stuck > 0.3 * samples && slips >= 2);
  CHECK(max_speed > 2.0 * v);
  CHECK(max_stuck_force > 1.0 && max_stuck_force < 1.5 * 1.01);
}

}  // namespace

int main() {
  // one generator through the tests, in this order
  Rng rng(7);
  const Model planar = planar_2r(random_planar_2r(rng));
  run("allocation free: planar 2R", [&] { check_allocation_free(planar, rng); });
  run("allocation free: branched tree", [&] { check_allocation_free(random_tree(6, true, 3), rng); });
  run("LuGre and momentum", [&] { check_lugre_and_momentum(random_tree(4, false, 5), rng); });
  run("elastic joints", [&] { check_elastic(random_tree(3, false, 11), rng); });
  run("RK4 order", [&] { check_rk4_order(planar); });
  run("Dormand-Prince and momentum", [&] { check_dopri5_and_momentum(planar); });
  RUN(check_lugre_stick_slip);
  return exit_code();
}
