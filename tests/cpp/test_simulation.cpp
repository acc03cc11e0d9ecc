// The integrators and controllers: no allocation after construction (Rk4::step open loop and
// under every built-in controller, one Dormand-Prince advance, the elastic, LuGre and momentum
// systems), RK4's 4th order, Dormand-Prince against a fine RK4 solution, the momentum form
// against the velocity form, and LuGre stick-slip of a mass pulled through a spring.
// robodyn::simulate: the output times reached exactly (its outputs are those of the integrators
// stepped by hand, bit for bit), RK4 against RK45, the PD + gravity shortcut against the explicit
// law, the momentum form against [q, qd], energy conservation without friction, elastic joints and
// a closed four-bar, the zero-order hold of a control period against the integrators stepped by
// hand under the held torque, the refusals of bad input, external wrenches against their joint
// torques J^T f, and allocations that do not grow with the steps or outputs. A floating base: the
// Munthe-Kaas integrators allocation-free, of order 4 (RK4) and agreeing with each other.
#undef NDEBUG  // Eigen's malloc check is an eigen_assert
#define EIGEN_RUNTIME_NO_MALLOC

#include <vector>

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
  // the environment's wrenches, read by the system at every stage
  const ExternalForces fext = {{static_cast<int>(model.frames.size()) - 1, Reference::World, random_vector(rng, 6)}};
  Rk4 forced(model);
  forced.system().set_external_forces(&fext);
  CHECK_NO_ALLOCATION(forced.step(data, 0.6, x, pd, 1e-3));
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


// ---- robodyn::simulate ----

// Diagonal PD gains and a reference of N coordinates
struct Gains {
  MatrixXd Kp, Kd;
  VectorXd q_ref;
};

Gains gains(int N, Rng& rng, double kp = 40.0, double kd = 8.0) {
  return {kp * MatrixXd::Identity(N, N), kd * MatrixXd::Identity(N, N), random_vector(rng, N, 0.5)};
}

bool same_bits(const Eigen::Ref<const MatrixXd>& a, const Eigen::Ref<const MatrixXd>& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}

// A tree with motors (B_m) and static friction: every term of the rigid model
Model geared_tree(int N, unsigned seed, bool friction) {
  Model model = random_tree(N, true, seed);
  model.set_motors(VectorXd::LinSpaced(N, 1e-4, 3e-4), MatrixXd(VectorXd::LinSpaced(N, 40.0, 90.0).asDiagonal()));
  JointFriction f;
  f.viscous = 0.2;
  f.coulomb_pos = f.coulomb_neg = 0.3;
  f.smoothing = 0.05;
  if (friction)
    for (int i = 0; i < N; ++i) model.set_friction(i, f);
  return model;
}

// The fewest equal steps of at most dt from each output time to the next, by hand
SimulationResult rk4_by_hand(const Model& model, const VectorXd& x0, const VectorXd& times, Controller& law,
                             double dt) {
  Rk4 rk4(model);
  Data data(model);
  SimulationResult out;
  out.x.resize(times.size(), x0.size());
  VectorXd x = x0;
  double t = 0.0;
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    const double span = times[k] - t;
    const long n = static_cast<long>(std::ceil(span / dt));
    for (long s = 0; s < n; ++s) rk4.step(data, t + s * (span / n), x, law, span / n);
    out.stats.steps += n;
    t = times[k];
    out.x.row(k) = x.transpose();
  }
  return out;
}

void output_times_are_reached_exactly() {
  const VectorXd times = output_times(0.5, 0.03);  // 17 intervals of 0.0294...
  CHECK(times.size() == 18 && times[0] == 0.0 && times[17] == 0.5);
  CHECK((times.tail(17) - times.head(17)).maxCoeff() <= 0.03);
  CHECK(output_times(1.0, 0.25).size() == 5 && output_times(1.0, 2.0).size() == 2);

  const Model model = geared_tree(4, 21, true);
  const int N = model.dof();
  Rng rng(5);
  const Gains g = gains(N, rng);
  PD law(g.Kp, g.Kd, g.q_ref);
  const VectorXd x0 = random_vector(rng, 2 * N, 0.5);
  SimulationOptions options;
  options.dt = 4e-3;  // 8 steps of 0.0294 / 8 per interval
  const SimulationResult run = simulate(model, x0, times, law, options);
  CHECK(run.stats.success && run.stats.message.empty());
  CHECK(same_bits(run.t, times) && run.x.rows() == 18 && run.u.rows() == 18 && run.energy.size() == 18);
  CHECK(same_bits(run.x.row(0), x0.transpose()));  // t_0 = 0: the initial state
  const SimulationResult by_hand = rk4_by_hand(model, x0, times, law, options.dt);
  CHECK(same_bits(run.x, by_hand.x));
  CHECK(run.stats.steps == 17 * 8 && run.stats.steps == by_hand.stats.steps);
  CHECK(run.stats.evaluations == 4 * run.stats.steps && run.stats.rejected == 0);
  // u and the energy are those of the recorded states
  Data data(model);
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    const VectorXd x = run.x.row(k).transpose();
    CHECK(same_bits(run.u.row(k), law.torque(times[k], x).transpose()));
    CHECK(run.energy[k] == kinetic_energy(model, data, x.head(N), x.tail(N)) + potential_energy(model, data, x.head(N)));
  }

  // RK45: Dormand-Prince advanced to each output time in turn, which it reaches exactly
  options.method = Method::RK45;
  options.adaptive.rtol = 1e-8;
  const VectorXd later = times.tail(17);  // from t_0 = 0.0294...: the first output is integrated to
  const SimulationResult adaptive = simulate(model, x0, later, law, options);
  Dopri5 dopri(model, options.adaptive);
  Data dopri_data(model);
  VectorXd x = x0;
  double t = 0.0;
  for (Eigen::Index k = 0; k < later.size(); ++k) {
    CHECK(dopri.advance(dopri_data, t, x, later[k], law) && t == later[k]);
    CHECK(same_bits(adaptive.x.row(k), x.transpose()));
  }
  CHECK(adaptive.stats.success && adaptive.stats.steps == dopri.steps() && adaptive.stats.rejected == dopri.rejected());
  // one evaluation at the start of each advance, six per step tried
  CHECK(adaptive.stats.evaluations == later.size() + 6 * (dopri.steps() + dopri.rejected()));
  CHECK(!same_bits(adaptive.x.row(0), x0.transpose()));
}

void rk4_agrees_with_rk45() {
  const Model model = geared_tree(5, 22, true);
  const int N = model.dof();
  Rng rng(6);
  const Gains g = gains(N, rng);
  PD law(g.Kp, g.Kd, g.q_ref);
  const VectorXd x0 = random_vector(rng, 2 * N, 0.5);
  const VectorXd times = output_times(1.0, 0.05);
  SimulationOptions fixed;
  fixed.dt = 1e-3;
  SimulationOptions adaptive;
  adaptive.method = Method::RK45;
  adaptive.adaptive.rtol = 1e-11;
  adaptive.adaptive.atol = 1e-13;
  const SimulationResult a = simulate(model, x0, times, law, fixed), b = simulate(model, x0, times, law, adaptive);
  CHECK(a.stats.steps == 1000 && b.stats.success && b.stats.steps > 20);
  CHECK_NEAR(MatrixXd(a.x), MatrixXd(b.x), 1e-8);
  CHECK_NEAR(MatrixXd(a.u), MatrixXd(b.u), 1e-7);
  CHECK_NEAR(a.energy, b.energy, 1e-8);
  CHECK((b.x.row(20) - b.x.row(0)).norm() > 0.1);  // it moved
}

// PD + gravity of the simulated model is integrated as the weightless model under the PD part:
// the same run as the explicit law tau = Kp (q_ref - q) - Kd qd + g(q), up to rounding
void pd_gravity_shortcut_equals_the_explicit_law() {
  for (const bool lugre : {false, true}) {
    Model model = geared_tree(4, 23, true);
    if (lugre) model.set_friction(1, [] {
      JointFriction f;
      f.kind = JointFriction::Kind::LuGre;
      f.coulomb_pos = f.coulomb_neg = 0.3;
      f.sigma0 = 1e3;
      f.sigma1 = 10.0;
      return f;
    }());
    const int N = model.dof(), nx = lugre ? 3 * N : 2 * N;
    Rng rng(7);
    const Gains g = gains(N, rng);
    Data data(model);
    PDGravity shortcut(model, g.Kp, g.Kd, g.q_ref);
    FunctionController explicit_law(N, [&](double, const ConstVectorRef& x, VectorRef tau) {
      tau = g.Kp * (g.q_ref - x.head(N)) - g.Kd * x.segment(N, N) + gravity_torque(model, data, x.head(N));
    });
    const Model copy = model;  // another model: PDGravity of it takes the general path
    PDGravity general(copy, g.Kp, g.Kd, g.q_ref);
    VectorXd x0 = VectorXd::Zero(nx);
    x0.head(2 * N) = random_vector(rng, 2 * N, 0.5);
    const VectorXd times = output_times(1.0, 0.1);
    for (const Method method : {Method::RK4, Method::RK45}) {
      SimulationOptions options;
      options.method = method;
      options.dt = 1e-3;
      options.adaptive.rtol = 1e-10;
      options.adaptive.atol = 1e-12;
      const SimulationResult fast = simulate(model, x0, times, shortcut, options);
      const SimulationResult slow = simulate(model, x0, times, explicit_law, options);
      const SimulationResult other = simulate(model, x0, times, general, options);
      const double tol = method == Method::RK4 ? 1e-11 : 1e-8;
      CHECK_NEAR(MatrixXd(fast.x), MatrixXd(slow.x), tol);
      CHECK_NEAR(MatrixXd(fast.u), MatrixXd(slow.u), tol);
      CHECK_NEAR(fast.energy, slow.energy, tol);
      CHECK_NEAR(MatrixXd(other.x), MatrixXd(slow.x), tol);
      CHECK((fast.x.row(10) - fast.x.row(0)).norm() > 0.1);
    }
  }
}

// The break points of a zero-order hold: the output times and the control instants k h merged,
// an instant within 1e-12 t of an output time taken as that output time. output: its index, or -1.
struct Break {
  double t;
  bool instant;
  Eigen::Index output;
};

std::vector<Break> merged_breaks(const VectorXd& times, double h) {
  std::vector<Break> breaks;
  Eigen::Index j = 0;
  for (long k = 0; j < times.size(); ++k) {
    const double instant = static_cast<double>(k) * h;
    for (; j < times.size() && times[j] < instant - 1e-12 * times[j]; ++j) breaks.push_back({times[j], false, j});
    if (j == times.size()) break;
    if (std::abs(times[j] - instant) <= 1e-12 * times[j]) {
      breaks.push_back({times[j], true, j});
      ++j;
    } else {
      breaks.push_back({instant, true, -1});
    }
  }
  return breaks;
}

// The held loop by hand: from break point to break point, the law sampled at the instants and its
// torque applied open loop, by RK4 (the fewest equal steps of at most dt) or Dormand-Prince
SimulationResult held_by_hand(const Model& model, const VectorXd& x0, const VectorXd& times, Controller& law,
                              double h, const SimulationOptions& options) {
  Rk4 rk4(model);
  Dopri5 dopri(model, options.adaptive);
  Data data(model);
  SimulationResult out;
  out.x.resize(times.size(), x0.size());
  out.u.resize(times.size(), model.dof());
  VectorXd x = x0, u(model.dof());
  double t = 0.0;
  for (const Break& b : merged_breaks(times, h)) {
    if (options.method == Method::RK4) {
      const double span = b.t - t;
      const long n = static_cast<long>(std::ceil(span / options.dt));
      for (long s = 0; s < n; ++s) rk4.step(data, x, u, span / n);
      out.stats.steps += n;
      t = b.t;
    } else {
      CHECK(dopri.advance(data, t, x, b.t, u) && t == b.t);
    }
    if (b.instant) u = law.torque(t, x);
    if (b.output >= 0) {
      out.x.row(b.output) = x.transpose();
      out.u.row(b.output) = u.transpose();
    }
  }
  if (options.method == Method::RK45) out.stats.steps = dopri.steps();
  return out;
}

// A control period h: the law sampled at t = k h on the state there, its torque held until the next
// instant. The run is the integrators stepped by hand from break point to break point under the
// held torque, bit for bit: RK4 steps end at every output time and instant, RK45 starts a new step
// at each instant, and PD + gravity of the simulated model takes the general path (a held g(q)
// does not cancel in the closed loop).
void zero_order_hold_samples_at_the_control_instants() {
  const Model model = geared_tree(3, 31, true);
  const int N = model.dof();
  Rng rng(13);
  const Gains g = gains(N, rng, 200.0, 20.0);
  PDGravity law(model, g.Kp, g.Kd, g.q_ref);
  const VectorXd x0 = random_vector(rng, 2 * N, 0.5);
  const double h = 0.01;
  const VectorXd times = output_times(0.5, 0.025);  // an output at every other instant, one between
  SimulationOptions options;
  options.dt = 0.004;
  options.control_period = h;
  const SimulationResult run = simulate(model, x0, times, law, options);
  const SimulationResult by_hand = held_by_hand(model, x0, times, law, h, options);
  CHECK(run.stats.success && same_bits(run.t, times));
  CHECK(same_bits(run.x, by_hand.x) && same_bits(run.u, by_hand.u));
  // each 0.05 s: spans 0.01, 0.01, 0.005, 0.005, 0.01, 0.01 of 3, 3, 2, 2, 3, 3 steps
  CHECK(run.stats.steps == 10 * 16 && by_hand.stats.steps == run.stats.steps);
  CHECK(run.stats.evaluations == 4 * run.stats.steps);
  // at the outputs that are instants, u is the law on the recorded state; between them, held
  for (Eigen::Index k = 0; k < times.size(); k += 2)
    CHECK(same_bits(run.u.row(k), law.torque(times[k], run.x.row(k).transpose()).transpose()));
  for (Eigen::Index k = 1; k < times.size(); k += 2)
    CHECK(!same_bits(run.u.row(k), law.torque(times[k], run.x.row(k).transpose()).transpose()));
  CHECK((run.x.row(20) - run.x.row(0)).norm() > 0.1);  // it moved

  options.method = Method::RK45;
  options.adaptive.rtol = 1e-9;
  options.adaptive.atol = 1e-11;
  const SimulationResult adaptive = simulate(model, x0, times, law, options);
  const SimulationResult adaptive_by_hand = held_by_hand(model, x0, times, law, h, options);
  CHECK(adaptive.stats.success && same_bits(adaptive.x, adaptive_by_hand.x));
  CHECK(same_bits(adaptive.u, adaptive_by_hand.u) && adaptive.stats.steps == adaptive_by_hand.stats.steps);
  CHECK(adaptive.stats.steps >= 10 * 6);  // at least one step per interval between break points
  CHECK_NEAR(MatrixXd(adaptive.x), MatrixXd(run.x), 1e-6);

  // outputs that miss the instants (t_0 > 0, not multiples of h): the same loop by hand
  const VectorXd uneven = VectorXd::LinSpaced(9, 0.013, 0.3);
  options.method = Method::RK4;
  CHECK(same_bits(simulate(model, x0, uneven, law, options).x, held_by_hand(model, x0, uneven, law, h, options).x));
  // a period longer than the run: the law at t = 0 alone, applied open loop
  OpenLoop first(VectorXd::Zero(1), law.torque(0.0, x0).transpose());
  SimulationOptions every_stage = options;
  every_stage.control_period = 0.0;
  options.control_period = 1.0;
  CHECK(same_bits(simulate(model, x0, uneven, law, options).x, simulate(model, x0, uneven, first, every_stage).x));
}

// Effort limits: the torque is clipped, the shortcut not taken (it would not clip)
void effort_limits_clip_the_torque() {
  const Model model = geared_tree(3, 24, false);
  const int N = model.dof();
  Rng rng(8);
  const Gains g = gains(N, rng, 400.0, 40.0);
  PDGravity law(model, g.Kp, g.Kd, g.q_ref);
  SimulationOptions options;
  options.dt = 1e-3;
  options.effort = VectorXd::Constant(N, 2.0);
  options.effort[1] = std::numeric_limits<double>::infinity();
  const VectorXd x0 = random_vector(rng, 2 * N, 0.5), times = output_times(0.5, 0.05);
  const SimulationResult clipped = simulate(model, x0, times, law, options);
  CHECK(clipped.u.col(0).cwiseAbs().maxCoeff() == 2.0 && clipped.u.col(2).cwiseAbs().maxCoeff() <= 2.0);
  CHECK(clipped.u.col(1).cwiseAbs().maxCoeff() > 2.0);  // an infinite limit does not clip
  Saturation saturated(law, options.effort);
  options.effort.resize(0);
  CHECK(same_bits(simulate(model, x0, times, saturated, options).x, clipped.x));
}

// x = [q, p], p = (M + B_m) qd: the run of x = [q, qd], the controller seeing [q, qd] in both
void momentum_form_equals_the_velocity_form() {
  const Model model = geared_tree(4, 25, true);
  const int N = model.dof();
  Rng rng(9);
  const Gains g = gains(N, rng);
  PD law(g.Kp, g.Kd, g.q_ref);
  const VectorXd x0 = random_vector(rng, 2 * N, 0.5), times = output_times(1.0, 0.1);
  Data data(model);
  VectorXd p0(2 * N);
  p0 << x0.head(N), crba(model, data, x0.head(N)) * x0.tail(N);
  SimulationOptions options;
  options.method = Method::RK45;
  options.adaptive.rtol = 1e-11;
  options.adaptive.atol = 1e-13;
  const SimulationResult velocity = simulate(model, x0, times, law, options);
  const SimulationResult momentum = simulate(MomentumSystem(model), p0, times, law, options);
  CHECK(momentum.x.cols() == 2 * N && momentum.stats.success);
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    const VectorXd q = velocity.x.row(k).head(N).transpose(), qd = velocity.x.row(k).tail(N).transpose();
    CHECK_NEAR(VectorXd(momentum.x.row(k).head(N).transpose()), q, 1e-9);
    CHECK_NEAR(VectorXd(momentum.x.row(k).tail(N).transpose()), VectorXd(crba(model, data, q) * qd), 1e-8);
  }
  CHECK_NEAR(MatrixXd(momentum.u), MatrixXd(velocity.u), 1e-8);
  CHECK_NEAR(momentum.energy, velocity.energy, 1e-9);
}

// Free motion without friction: the energy is constant up to the integration error
void energy_is_conserved_without_friction() {
  const Model model = geared_tree(6, 26, false);
  const int N = model.dof();
  Rng rng(10);
  FunctionController free_motion(N, [](double, const ConstVectorRef&, VectorRef tau) { tau.setZero(); });
  const VectorXd x0 = random_vector(rng, 2 * N, 1.0), times = output_times(2.0, 0.02);
  SimulationOptions options;
  options.dt = 1e-3;
  const SimulationResult rk4 = simulate(model, x0, times, free_motion, options);
  options.method = Method::RK45;
  options.adaptive.rtol = 1e-11;
  options.adaptive.atol = 1e-13;
  const SimulationResult rk45 = simulate(model, x0, times, free_motion, options);
  MomentumSystem momentum_system(model);
  Data data(model);
  VectorXd p0(2 * N);
  p0 << x0.head(N), crba(model, data, x0.head(N)) * x0.tail(N);
  const SimulationResult momentum = simulate(momentum_system, p0, times, free_motion, options);
  const double E0 = rk4.energy[0], scale = std::max(1.0, std::abs(E0));
  const auto drift = [&](const VectorXd& E) { return (E.array() - E0).abs().maxCoeff() / scale; };
  std::cout << "energy drift: rk4 " << drift(rk4.energy) << ", rk45 " << drift(rk45.energy) << ", momentum "
            << drift(momentum.energy) << "\n";
  CHECK(drift(rk4.energy) < 1e-6 && drift(rk45.energy) < 1e-8 && drift(momentum.energy) < 1e-8);
  CHECK(rk45.energy[0] == E0 && std::abs(momentum.energy[0] - E0) < 1e-14 * scale);
  CHECK((rk45.x.row(100) - rk45.x.row(0)).norm() > 0.5);  // it moved
}

// Elastic joints: free and undamped, the energy with the springs' is constant; under ElasticPD
// with damping, the run settles at (q_ref, theta_ref)
void elastic_joints_simulate() {
  const Model rigid = random_tree(3, false, 27);
  const int N = rigid.dof();
  const Model model = reduced_elastic_model(rigid, VectorXd::Constant(N, 0.5));
  Rng rng(11);
  const VectorXd times = output_times(1.0, 0.05);
  SimulationOptions options;
  options.method = Method::RK45;
  options.adaptive.rtol = 1e-11;
  options.adaptive.atol = 1e-13;
  const ElasticJoints springs(VectorXd::Constant(N, 300.0));
  FunctionController free_motion(N, [](double, const ConstVectorRef&, VectorRef tau) { tau.setZero(); });
  const VectorXd x0 = random_vector(rng, 4 * N, 0.3);
  const SimulationResult free = simulate(ElasticSystem(model, springs), x0, times, free_motion, options);
  CHECK(free.x.cols() == 4 * N && free.u.cols() == N && free.stats.success);
  ElasticData data(model);
  CHECK(free.energy[0] == elastic_energy(model, data, springs, x0));
  CHECK((free.energy.array() - free.energy[0]).abs().maxCoeff() < 1e-8 * std::max(1.0, std::abs(free.energy[0])));

  const ElasticJoints damped(VectorXd::Constant(N, 300.0), VectorXd::Constant(N, 2.0));
  const VectorXd q_ref = random_vector(rng, N, 0.5);
  ElasticPD law(model, damped, 200.0 * MatrixXd::Identity(N, N), 40.0 * MatrixXd::Identity(N, N), q_ref);
  const SimulationResult settled =
      simulate(ElasticSystem(model, damped), VectorXd::Zero(4 * N), output_times(20.0, 1.0), law, options);
  const VectorXd x = settled.x.bottomRows(1).transpose();
  CHECK_NEAR(VectorXd(x.head(N)), q_ref, 1e-6);
  CHECK_NEAR(VectorXd(x.segment(N, N)), law.theta_ref(), 1e-6);
  CHECK(x.tail(2 * N).norm() < 1e-6);
}

// A planar crank-rocker four-bar (Grashof: the crank turns fully): bodies crank (base joint at
// the origin), rocker (base joint at l0 along x) and coupler (on the crank's tip), the coupler's
// tip pinned to the rocker's tip. One actuated coordinate, the crank.
ClosedChain four_bar() {
  Model model("base");
  model.set_gravity(Vector3d(0.0, -9.81, 0.0));
  const Vector3d z = Vector3d::UnitZ();
  const double l0 = 0.4, l1 = 0.2, l2 = 0.45, l3 = 0.35;
  auto at = [](double x) { return Placement{Matrix3d::Identity(), Vector3d(x, 0.0, 0.0)}; };
  model.add_body("crank", "base", "crank_joint", JointType::Revolute, z, at(0.0), planar_link(0.5, 0.1, 0.002));
  model.add_body("rocker", "base", "rocker_joint", JointType::Revolute, z, at(l0), planar_link(0.8, 0.17, 0.008));
  model.add_body("coupler", "crank", "coupler_joint", JointType::Revolute, z, at(l1), planar_link(0.9, 0.22, 0.015));
  model.add_frame("coupler_tip", "coupler", at(l2));
  model.add_frame("rocker_tip", "rocker", at(l3));
  return ClosedChain(model, {LoopConstraint{model.frame_id("coupler_tip"), model.frame_id("rocker_tip"), {}}}, {0});
}

// The free four-bar keeps its loop closed and its energy; under PD on the crank it settles
void closed_chain_simulates() {
  const ClosedChain chain = four_bar();
  CHECK(chain.tree_dof() == 3 && chain.dof() == 1 && chain.constraints() == 2);
  ClosedChainData data(chain);
  const VectorXd x0 = assemble(chain, data, VectorXd::Constant(1, 1.0), VectorXd::Constant(1, 3.0),
                               Eigen::Vector3d(1.0, 1.2, -0.65));
  CHECK(loop_residual(chain, data, x0.head(3)).norm() < 1e-12);
  FunctionController free_motion(1, [](double, const ConstVectorRef&, VectorRef tau) { tau.setZero(); });
  SimulationOptions options;
  options.method = Method::RK45;
  options.adaptive.rtol = 1e-11;
  options.adaptive.atol = 1e-13;
  const SimulationResult free = simulate(chain, x0, output_times(2.0, 0.02), free_motion, options);
  CHECK(free.stats.success && free.x.cols() == 6 && free.u.cols() == 1);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < free.x.rows(); ++k)
    worst = std::max(worst, loop_residual(chain, data, free.x.row(k).head(3).transpose()).norm());
  const double drift = (free.energy.array() - free.energy[0]).abs().maxCoeff();
  std::cout << "four-bar: loop error " << worst << ", energy drift " << drift << "\n";
  CHECK(worst < 1e-9 && drift < 1e-8 * std::max(1.0, std::abs(free.energy[0])));
  CHECK(free.x.col(0).maxCoeff() - free.x.col(0).minCoeff() > 1.0);  // the crank turns

  // PD on the crank: at rest where the spring torque holds the mechanism's gravity torque
  FunctionController crank_pd(1, [](double, const ConstVectorRef& x, VectorRef tau) {
    tau[0] = 5.0 * (0.5 - x[0]) - 1.0 * x[3];
  });
  const SimulationResult settled = simulate(chain, x0, output_times(20.0, 1.0), crank_pd, options);
  const VectorXd x = settled.x.bottomRows(1).transpose();
  CHECK(x.tail(3).norm() < 1e-6 && loop_residual(chain, data, x.head(3)).norm() < 1e-9);
  const VectorXd gravity = closed_chain_inverse_dynamics(chain, data, x.head(1), VectorXd::Zero(1), VectorXd::Zero(1),
                                                         x.head(3));
  CHECK_NEAR(settled.u(settled.u.rows() - 1, 0), gravity[0], 1e-6);
  CHECK(std::abs(gravity[0]) > 0.1);
}

// Sizes, output times, steps and options are refused with std::invalid_argument; a diverging
// state and an exhausted RK45 budget say where they stopped
void bad_input_is_refused() {
  const Model model = geared_tree(2, 28, false);
  PD law(MatrixXd::Identity(2, 2), MatrixXd::Identity(2, 2), VectorXd::Zero(2));
  const VectorXd x0 = VectorXd::Zero(4), times = output_times(0.1, 0.05);
  SimulationOptions rk4;
  rk4.dt = 1e-3;
  using std::invalid_argument;
  CHECK_THROWS(simulate(model, VectorXd::Zero(5), times, law, rk4), invalid_argument, "x0 has size 5, expected 4");
  CHECK_THROWS(simulate(model, x0, VectorXd(), law, rk4), invalid_argument, "the output times are empty");
  CHECK_THROWS(simulate(model, x0, Eigen::Vector3d(0.0, 0.2, 0.2), law, rk4), invalid_argument,
               "the output times must increase strictly, got 0.20000000000000001 then 0.20000000000000001 at index 2");
  CHECK_THROWS(simulate(model, x0, Eigen::Vector2d(0.3, 0.1), law, rk4), invalid_argument, "increase strictly");
  CHECK_THROWS(simulate(model, x0, Eigen::Vector2d(-0.1, 0.1), law, rk4), invalid_argument,
               "the output times must lie in [0, inf), got -0.10000000000000001 .. 0.10000000000000001");
  CHECK_THROWS(simulate(model, x0, Eigen::Vector2d(0.0, INFINITY), law, rk4), invalid_argument, "[0, inf)");
  CHECK_THROWS(simulate(model, x0, Eigen::Vector2d(0.0, NAN), law, rk4), invalid_argument, "increase strictly");
  SimulationOptions no_step;
  CHECK_THROWS(simulate(model, x0, times, law, no_step), invalid_argument, "rk4 needs dt > 0, got 0");
  no_step.dt = NAN;
  CHECK_THROWS(simulate(model, x0, times, law, no_step), invalid_argument, "rk4 needs dt > 0, got nan");
  SimulationOptions effort = rk4;
  effort.effort = VectorXd::Ones(3);
  CHECK_THROWS(simulate(model, x0, times, law, effort), invalid_argument, "effort has size 3, expected 2");
  effort.effort = Eigen::Vector2d(1.0, 0.0);
  CHECK_THROWS(simulate(model, x0, times, law, effort), invalid_argument,
               "effort[1] must be positive (or infinite), got 0");
  SimulationOptions tolerances = rk4;  // checked whichever method runs
  tolerances.adaptive.rtol = -1.0;
  CHECK_THROWS(simulate(model, x0, times, law, tolerances), invalid_argument, "rtol and atol must be non-negative");
  tolerances.adaptive.rtol = 1e-6;
  tolerances.adaptive.max_steps = 0;
  CHECK_THROWS(simulate(model, x0, times, law, tolerances), invalid_argument, "max_steps must be positive");
  SimulationOptions period = rk4;
  for (const double h : {-1e-3, double(NAN), double(INFINITY)}) {
    period.control_period = h;
    CHECK_THROWS(simulate(model, x0, times, law, period), invalid_argument,
                 "control_period must be finite and > 0 (0: the controller at every stage), got ");
  }
  CHECK_THROWS(output_times(0.0, 0.1), invalid_argument, "output_times needs t_final > 0 and dt > 0");
  CHECK_THROWS(output_times(1.0, -0.1), invalid_argument, "got t_final = 1, dt = -0.10000000000000001");
  CHECK_THROWS(output_times(INFINITY, 0.1), invalid_argument, "t_final = inf");
  FunctionController wrong_size(3, [](double, const ConstVectorRef&, VectorRef tau) { tau.setZero(); });
  CHECK_THROWS(simulate(model, x0, times, wrong_size, rk4), invalid_argument,
               "the controller's torque has size 3, expected 2");
  CHECK_THROWS(simulate(MomentumSystem(model), VectorXd::Zero(3), times, law, rk4), invalid_argument, "x0 has size 3");
  CHECK_THROWS(simulate(four_bar(), VectorXd::Zero(4), times, law, rk4), invalid_argument, "x0 has size 4, expected 6");

  // a NaN torque from t = 0.05 on, first seen by the last stage of the step that ends there: the
  // state is not finite at that output
  FunctionController nan_at_output(2, [](double t, const ConstVectorRef&, VectorRef tau) {
    tau.setConstant(t < 0.05 ? 0.0 : NAN);
  });
  CHECK_THROWS(simulate(model, x0, times, nan_at_output, rk4), std::domain_error,
               "the simulation stopped after t = 0.050000000000000003: the state is not finite; if the state "
               "diverged, a smaller dt or method 'rk45' helps");
  // a torque that blows up: the dynamics fail on the way to the first output after t = 0
  FunctionController blow_up(2, [](double, const ConstVectorRef& x, VectorRef tau) {
    tau = 1e200 * (x.tail(2).array() + 1.0).matrix();
  });
  CHECK_THROWS(simulate(model, x0, times, blow_up, rk4), std::domain_error,
               "the simulation stopped after t = 0: articulated inertia of joint 'joint1' is not positive at q = [");
  CHECK_THROWS(simulate(model, x0, times, blow_up, rk4), std::domain_error,
               "; if the state diverged, a smaller dt or method 'rk45' helps");
  // RK45 out of its budget: the outputs reached, and why it stopped
  SimulationOptions budget;
  budget.method = Method::RK45;
  budget.adaptive.max_steps = 3;
  budget.adaptive.initial_step = 1e-3;
  budget.adaptive.max_step = 1e-3;
  const SimulationResult cut = simulate(model, x0, Eigen::Vector3d(0.0, 1e-3, 1.0), law, budget);
  CHECK(!cut.stats.success && cut.t.size() == 2 && cut.x.rows() == 2 && cut.u.rows() == 2 && cut.energy.size() == 2);
  CHECK(cut.stats.message.rfind("rk45 stopped at t = 0.003", 0) == 0);
  CHECK_NEAR(std::stod(cut.stats.message.substr(20)), 3e-3, 1e-15);
  CHECK(cut.stats.message.find(" before the output time 1: the step budget max_steps = 3 ran out") != std::string::npos);
}

// Allocations of a whole run: those of its setup, the same for 2 steps as for 1000, for 3 outputs
// as for 300 (tests/cpp/allocation_counter.hpp counts every operator new and malloc)
template <typename Run>
void check_allocations_per_run(const std::string& name, const Run& run) {
  const auto allocations = [&](double t_final, double dt, int outputs) {
    const VectorXd times = VectorXd::LinSpaced(outputs, 0.0, t_final);
    const long before = news + mallocs;
    run(times, dt);
    return news + mallocs - before;
  };
  allocations(0.02, 1e-2, 3);  // the first run's one-time allocations (static buffers)
  const long few = allocations(0.02, 1e-2, 3), many_steps = allocations(0.1, 1e-4, 3),
             many_outputs = allocations(0.1, 1e-2, 300);
  std::cout << name << ": " << few << " allocations per run (" << many_steps << " over 1000 steps, " << many_outputs
            << " over 300 outputs)\n";
  CHECK(few > 0 && many_steps == few && many_outputs == few);
}

void no_allocation_per_step_or_output() {
  Model model = geared_tree(4, 29, true);
  const int N = model.dof();
  Rng rng(12);
  const Gains g = gains(N, rng);
  PD pd(g.Kp, g.Kd, g.q_ref);
  PDGravity pd_gravity(model, g.Kp, g.Kd, g.q_ref);
  const VectorXd x0 = random_vector(rng, 2 * N, 0.3);
  for (const Method method : {Method::RK4, Method::RK45}) {
    const std::string suffix = method == Method::RK4 ? " (rk4)" : " (rk45)";
    const auto options = [method](double dt) {
      SimulationOptions o;
      o.method = method;
      o.dt = dt;
      o.adaptive.max_step = dt;  // RK45 takes steps of at most dt too
      return o;
    };
    check_allocations_per_run("PD" + suffix, [&](const VectorXd& t, double dt) { simulate(model, x0, t, pd, options(dt)); });
    check_allocations_per_run("PD + gravity shortcut" + suffix,
                              [&](const VectorXd& t, double dt) { simulate(model, x0, t, pd_gravity, options(dt)); });
    check_allocations_per_run("PD + gravity, effort limits" + suffix, [&](const VectorXd& t, double dt) {
      SimulationOptions o = options(dt);
      o.effort = VectorXd::Constant(N, 5.0);
      simulate(model, x0, t, pd_gravity, o);
    });
    check_allocations_per_run("momentum form" + suffix, [&](const VectorXd& t, double dt) {
      simulate(MomentumSystem(model), x0, t, pd, options(dt));
    });
    check_allocations_per_run("PD + gravity, control period, effort limits" + suffix,
                              [&](const VectorXd& t, double dt) {
                                SimulationOptions o = options(dt);
                                o.control_period = 3e-3;
                                o.effort = VectorXd::Constant(N, 5.0);
                                simulate(model, x0, t, pd_gravity, o);
                              });
  }
  // LuGre states, elastic joints and the closed chain, by RK4
  Model lugre = model;
  JointFriction f;
  f.kind = JointFriction::Kind::LuGre;
  f.coulomb_pos = f.coulomb_neg = 0.3;
  f.sigma0 = 1e3;
  f.sigma1 = 10.0;
  lugre.set_friction(0, f);
  VectorXd xz = VectorXd::Zero(3 * N);
  xz.head(2 * N) = x0;
  const auto rk4 = [](double dt) {
    SimulationOptions o;
    o.dt = dt;
    return o;
  };
  check_allocations_per_run("LuGre states", [&](const VectorXd& t, double dt) { simulate(lugre, xz, t, pd, rk4(dt)); });
  const Model elastic_model = reduced_elastic_model(random_tree(3, false, 30), VectorXd::Constant(3, 0.5));
  const ElasticJoints springs(VectorXd::Constant(3, 300.0), VectorXd::Constant(3, 1.0));
  ElasticPD elastic_pd(elastic_model, springs, 50.0 * MatrixXd::Identity(3, 3), 5.0 * MatrixXd::Identity(3, 3),
                       VectorXd::Constant(3, 0.2));
  check_allocations_per_run("elastic joints", [&](const VectorXd& t, double dt) {
    simulate(ElasticSystem(elastic_model, springs), VectorXd::Zero(12), t, elastic_pd, rk4(dt));
  });
  const ClosedChain chain = four_bar();
  ClosedChainData data(chain);
  const VectorXd x_chain = assemble(chain, data, VectorXd::Constant(1, 1.0), VectorXd::Constant(1, 3.0),
                                    Eigen::Vector3d(1.0, 1.2, -0.65));
  FunctionController crank(1, [](double, const ConstVectorRef& x, VectorRef tau) { tau[0] = -x[3]; });
  check_allocations_per_run("closed chain", [&](const VectorXd& t, double dt) { simulate(chain, x_chain, t, crank, rk4(dt)); });
}

// A wrench of the environment on the tool, in each reference, moves the robot as its joint
// torques J^T f (the Jacobian of that reference) added by the controller: the same run to rounding,
// under RK4 and RK45 and through the PD + gravity law (whose shortcut the forces turn off); the
// wrench turns with the state, and u stays the controller's
void external_forces_equal_their_joint_torques() {
  const Model model = geared_tree(4, 24, true);
  const int N = model.dof(), tool = static_cast<int>(model.frames.size()) - 1;
  Rng rng(8);
  const Gains g = gains(N, rng);
  const VectorXd x0 = random_vector(rng, 2 * N, 0.5), w = random_vector(rng, 6);
  const VectorXd times = output_times(0.5, 0.05);
  for (const Reference reference : {Reference::LocalWorldAligned, Reference::Local, Reference::World})
    for (const Method method : {Method::RK4, Method::RK45}) {
      // a wrench that depends on the state: w scaled by 1 + t + q_0
      const auto wrench = [&](double t, const ConstVectorRef& x) -> Vector6d { return (1.0 + t + x[0]) * w; };
      SimulationOptions options;
      options.method = method;
      options.dt = 1e-3;
      options.external_forces = [&](double t, const ConstVectorRef& x, ExternalForces& fext) {
        fext.assign(1, ExternalForce{tool, reference, wrench(t, x)});
      };
      PDGravity law(model, g.Kp, g.Kd, g.q_ref);
      const SimulationResult forced = simulate(model, x0, times, law, options);
      Data data(model);
      FunctionController equivalent(N, [&](double t, const ConstVectorRef& x, VectorRef tau) {
        tau = law.torque(t, x) + jacobian(model, data, x.head(N), tool, reference).transpose() * wrench(t, x);
      });
      options.external_forces = nullptr;
      const SimulationResult by_torque = simulate(model, x0, times, equivalent, options);
      CHECK(forced.stats.success && by_torque.stats.success);
      CHECK_NEAR(MatrixXd(forced.x), MatrixXd(by_torque.x), 1e-10);
      for (Eigen::Index k = 0; k < times.size(); ++k)
        CHECK_NEAR(VectorXd(forced.u.row(k).transpose()), law.torque(times[k], forced.x.row(k).transpose()), 1e-14);
      CHECK((forced.x.row(times.size() - 1) - simulate(model, x0, times, law, options).x.row(times.size() - 1))
                .norm() > 1e-3);  // the wrench moved it
    }
  SimulationOptions options;
  options.dt = 1e-3;
  options.external_forces = [&](double, const ConstVectorRef&, ExternalForces& fext) {
    fext.assign(1, ExternalForce{tool, Reference::World, w});
  };
  PD pd(g.Kp, g.Kd, g.q_ref);
  CHECK_THROWS(simulate(MomentumSystem(model), x0, times, pd, options), std::invalid_argument, "velocity form");
  options.external_forces = [&](double, const ConstVectorRef&, ExternalForces& fext) {
    fext.assign(1, ExternalForce{tool + 1, Reference::World, w});
  };
  CHECK_THROWS(simulate(model, x0, times, pd, options), std::invalid_argument, "out of range");
}

// A free-flyer torso carrying three revolute links (nq = nv + 1)
Model floating_tree(unsigned seed) {
  Rng rng(seed);
  Model model("base");
  model.add_body("torso", "base", "root", JointType::FreeFlyer, Vector3d::UnitZ(), random_placement(rng),
                 random_inertia(rng));
  const char* parents[] = {"torso", "link0", "torso"};
  for (int i = 0; i < 3; ++i)
    model.add_body("link" + std::to_string(i), parents[i], "joint" + std::to_string(i), JointType::Revolute,
                   random_vector3(rng).normalized(), random_placement(rng), random_inertia(rng));
  return model;
}

// |x - y| with q compared in the tangent space (robodyn::difference)
double state_error(const Model& model, const VectorXd& x, const VectorXd& y) {
  const int nq = model.nq(), nv = model.nv();
  VectorXd dq(nv);
  difference(model, x.head(nq), y.head(nq), dq);
  return std::sqrt(dq.squaredNorm() + (x.tail(nv) - y.tail(nv)).squaredNorm());
}

// x(t_final) of n RK4 steps under u
VectorXd rk4_on_the_manifold(const Model& model, const VectorXd& x0, const VectorXd& u, double t_final, int n) {
  Rk4 integrator(model);
  Data data(model);
  VectorXd x = x0;
  for (int k = 0; k < n; ++k) integrator.step(data, x, u, t_final / n);
  return x;
}

// The Munthe-Kaas integrators on a floating base: the state and tangent sizes, the inputs on the
// joints alone, no allocation, unit quaternions, RK4's 4th order (the error by difference), and
// Dormand-Prince against RK4
void floating_base_on_the_manifold() {
  const Model model = floating_tree(21);
  Rng rng(22);
  const int nq = model.nq(), nv = model.nv(), nu = nv - 6;
  Rk4 integrator(model);
  CHECK(integrator.system().state_size() == nq + nv && integrator.system().tangent_size() == 2 * nv);
  CHECK(integrator.system().input_size() == nu && default_actuated(model) == std::vector<int>({6, 7, 8}));
  VectorXd x(nq + nv);
  neutral(model, x.head(nq));
  integrate(model, x.head(nq), random_vector(rng, nv), x.head(nq));
  x.tail(nv) = random_vector(rng, nv);
  const VectorXd x0 = x, u = random_vector(rng, nu);
  Data data(model);
  PD pd(model, default_actuated(model), 30.0 * MatrixXd::Identity(nu, nu), 3.0 * MatrixXd::Identity(nu, nu),
        random_vector(rng, nu));
  CHECK_NO_ALLOCATION(integrator.step(data, x, u, 1e-3));
  CHECK_NO_ALLOCATION(integrator.step(data, 0.0, x, pd, 1e-3));
  Dopri5 adaptive(model);
  double t = 0.0;
  CHECK_NO_ALLOCATION(adaptive.advance(data, t, x, 1e-2, pd));
  CHECK(t == 1e-2 && std::abs(x.segment(3, 4).norm() - 1.0) < 1e-14);
  CHECK_THROWS(integrator.step(data, x, VectorXd::Zero(nv), 1e-3), std::invalid_argument, "u has size 9");
  const VectorXd reference = rk4_on_the_manifold(model, x0, u, 0.5, 2048);
  const double e1 = state_error(model, rk4_on_the_manifold(model, x0, u, 0.5, 32), reference);
  const double e2 = state_error(model, rk4_on_the_manifold(model, x0, u, 0.5, 64), reference);
  std::cout << "RK4 error ratio on the manifold " << e1 / e2 << "\n";
  CHECK(e1 / e2 > 14.0 && e1 / e2 < 18.0);
  AdaptiveOptions tight;
  tight.rtol = tight.atol = 1e-12;
  Dopri5 accurate(model, tight);
  VectorXd y = x0;
  t = 0.0;
  CHECK(accurate.advance(data, t, y, 0.5, u));
  std::cout << "Dormand-Prince against RK4 " << state_error(model, y, reference) << "\n";
  CHECK(state_error(model, y, reference) < 1e-10);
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
  RUN(output_times_are_reached_exactly);
  RUN(rk4_agrees_with_rk45);
  RUN(pd_gravity_shortcut_equals_the_explicit_law);
  RUN(effort_limits_clip_the_torque);
  RUN(momentum_form_equals_the_velocity_form);
  RUN(energy_is_conserved_without_friction);
  RUN(elastic_joints_simulate);
  RUN(closed_chain_simulates);
  RUN(zero_order_hold_samples_at_the_control_instants);
  RUN(bad_input_is_refused);
  RUN(external_forces_equal_their_joint_torques);
  RUN(no_allocation_per_step_or_output);
  RUN(floating_base_on_the_manifold);
  return exit_code();
}
