// rnea_derivatives, gravity_jacobian, coriolis_derivatives, forward_dynamics_derivatives and
// linearize against central finite differences of rnea, coriolis and forward_dynamics, on random
// trees (serial, branched, prismatic joints) and on a mapped tree with coupled motors and friction
// of every smooth kind; and the identities between them.
#include <functional>

#include "check.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

using Function = std::function<VectorXd(const VectorXd&)>;

// central differences of f at x, column by column
MatrixXd central_differences(const Function& f, const VectorXd& x, double h = 1e-6) {
  const VectorXd f0 = f(x);
  MatrixXd J(f0.size(), x.size());
  for (int k = 0; k < x.size(); ++k) {
    VectorXd xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    J.col(k) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

// a branched tree behind a coordinate map onto fewer coordinates, with coupled motors and smooth
// friction (tanh Coulomb with Stribeck, LuGre's steady state away from v = 0)
Model mapped_model() {
  Model model = random_tree(12, true, 5);
  Rng rng(42);
  const int N = 6;
  std::vector<std::string> names;
  for (int i = 0; i < N; ++i) names.push_back("q" + std::to_string(i));
  model.set_coordinate_map(random_matrix(rng, 12, N), random_vector(rng, 12), names, std::vector<JointLimits>(N));
  model.set_motors(VectorXd::Constant(N, 0.01), MatrixXd::Identity(N, N) + 0.1 * MatrixXd::Ones(N, N));
  JointFriction smooth;
  smooth.viscous = 0.4;
  smooth.coulomb_pos = 1.0;
  smooth.coulomb_neg = 0.8;
  smooth.breakaway = 1.5;
  smooth.stribeck_velocity = 0.5;
  smooth.stribeck_exponent = 1.5;
  smooth.smoothing = 0.2;
  JointFriction lugre = smooth;
  lugre.kind = JointFriction::Kind::LuGre;
  lugre.coulomb_neg = lugre.coulomb_pos;
  lugre.stribeck_exponent = 2.0;
  lugre.smoothing = 0.0;
  lugre.sigma0 = 1e5;
  for (int i = 0; i < N; ++i) model.set_friction(i, i % 2 ? lugre : smooth);
  return model;
}

void check_model(const std::string& name, const Model& model, unsigned seed) {
  std::cout << "model " << name << ": N = " << model.dof() << "\n";
  Rng rng(seed);
  const int N = model.dof();
  Data data(model), fd(model);
  const VectorXd q = random_vector(rng, N), qd = random_vector(rng, N), qdd = random_vector(rng, N),
                 tau = random_vector(rng, N, 5.0);
  const double tol = 1e-7;

  // inverse dynamics
  const InverseDynamicsDerivatives d = rnea_derivatives(model, data, q, qd, qdd);
  CHECK_NEAR(d.dtau_dq, central_differences([&](const VectorXd& x) { return VectorXd(rnea(model, fd, x, qd, qdd)); }, q),
             tol);
  CHECK_NEAR(d.dtau_dqd,
             central_differences([&](const VectorXd& x) { return VectorXd(rnea(model, fd, q, x, qdd)); }, qd), tol);

  // G = dg/dq, and the split D = G + C1 + d(M qdd)/dq of docs/math.md §4.3 at constant qdd
  const MatrixXd G = gravity_jacobian(model, data, q);
  CHECK_NEAR(G, central_differences([&](const VectorXd& x) { return VectorXd(gravity_torque(model, fd, x)); }, q), tol);
  const InverseDynamicsDerivatives c = coriolis_derivatives(model, data, q, qd);
  CHECK_NEAR(c.dtau_dq, central_differences([&](const VectorXd& x) { return VectorXd(coriolis(model, fd, x, qd)); }, q),
             tol);
  CHECK_NEAR(c.dtau_dqd,
             central_differences([&](const VectorXd& x) { return VectorXd(coriolis(model, fd, q, x)); }, qd), tol);
  const MatrixXd C1 = c.dtau_dq;
  const MatrixXd dMqdd = rnea_derivatives(model, data, q, VectorXd::Zero(N), qdd).dtau_dq - G;
  CHECK_NEAR(MatrixXd(rnea_derivatives(model, data, q, qd, qdd).dtau_dq), G + C1 + dMqdd, 1e-12);

  // forward dynamics, at qdd = FD(q, qd, tau)
  const ForwardDynamicsDerivatives f = forward_dynamics_derivatives(model, data, q, qd, tau);
  auto forward = [&](const VectorXd& x, const VectorXd& xd, const VectorXd& u) {
    return VectorXd(forward_dynamics(model, fd, x, xd, u));
  };
  CHECK_NEAR(f.dqdd_dq, central_differences([&](const VectorXd& x) { return forward(x, qd, tau); }, q), tol);
  CHECK_NEAR(f.dqdd_dqd, central_differences([&](const VectorXd& x) { return forward(q, x, tau); }, qd), tol);
  CHECK_NEAR(f.dqdd_dtau, central_differences([&](const VectorXd& x) { return forward(q, qd, x); }, tau), tol);
  CHECK_NEAR(MatrixXd(f.dqdd_dtau * crba(model, fd, q)), MatrixXd::Identity(N, N), 1e-10);

  // the linearization along (q, qd, qdd): A = d(xdot)/dx, B = d(xdot)/du of xdot = (qd, FD(q, qd, u))
  // at u = rnea(q, qd, qdd)
  const VectorXd u = rnea(model, fd, q, qd, qdd);
  const Linearization lin = linearize(model, data, q, qd, qdd);
  VectorXd x(2 * N);
  x << q, qd;
  auto state_equation = [&](const VectorXd& s, const VectorXd& w) {
    VectorXd xdot(2 * N);
    xdot << s.tail(N), forward(s.head(N), s.tail(N), w);
    return xdot;
  };
  CHECK_NEAR(lin.A, central_differences([&](const VectorXd& s) { return state_equation(s, u); }, x), tol);
  CHECK_NEAR(lin.B, central_differences([&](const VectorXd& w) { return state_equation(x, w); }, u), tol);
}

// At an equilibrium (q_e, 0, 0) without friction: A = [[0, I], [-M^-1 G, 0]] (docs/math.md §4.3).
void check_equilibrium() {
  const Model model = random_tree(9, true, 7);
  Rng rng(8);
  const int N = model.dof();
  Data data(model);
  const VectorXd q = random_vector(rng, N), zero = VectorXd::Zero(N);
  const MatrixXd Minv = crba(model, data, q).inverse();
  const MatrixXd G = gravity_jacobian(model, data, q);
  MatrixXd A = MatrixXd::Zero(2 * N, 2 * N), B = MatrixXd::Zero(2 * N, N);
  A.topRightCorner(N, N).setIdentity();
  A.bottomLeftCorner(N, N) = -Minv * G;
  B.bottomRows(N) = Minv;
  const Linearization lin = linearize(model, data, q, zero, zero);
  CHECK_NEAR(lin.A, A, 1e-10);
  CHECK_NEAR(lin.B, B, 1e-10);
}

// the sizes are checked at the entry
void check_errors() {
  const Model model = random_tree(3, false, 9);
  Data data(model);
  const VectorXd ok = VectorXd::Zero(3), bad = VectorXd::Zero(2);
  CHECK_THROWS(rnea_derivatives(model, data, ok, bad, ok), std::invalid_argument, "qd has size 2");
  CHECK_THROWS(gravity_jacobian(model, data, bad), std::invalid_argument, "q has size 2");
  CHECK_THROWS(forward_dynamics_derivatives(model, data, ok, ok, bad), std::invalid_argument, "tau has size 2");
  CHECK_THROWS(linearize(model, data, ok, ok, bad), std::invalid_argument, "qdd has size 2");
}

}  // namespace

int main() {
  run("serial chain", [] { check_model("serial chain", random_tree(7, false, 1), 31); });
  run("branched tree", [] { check_model("branched tree", random_tree(20, true, 3), 33); });
  run("URDF tree", [] { check_model("URDF tree", urdf::load_string(urdf_tree()), 34); });
  run("DH arm", [] { check_model("DH arm", dh::build(dh_arm_standard()), 35); });
  run("mapped tree with motors and friction",
      [] { check_model("mapped tree with motors and friction", mapped_model(), 36); });
  RUN(check_equilibrium);
  RUN(check_errors);
  return exit_code();
}
