// Identities between the algorithms on seeded random trees (serial and branched, N = 1..30,
// mixed revolute/prismatic joints, random axes, placements and inertias).
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "check.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

constexpr double tol = 1e-10;     // between algorithms
constexpr double h = 1e-5;        // central-difference step
constexpr double fd_tol = 1e-8;   // against central differences

// CRBA column i = rnea(q, 0, e_i) - g(q); rnea = M qdd + c + g; nle = c + g.
void check_inverse_dynamics(const Model& model, Data& data, const VectorXd& q, const VectorXd& qd,
                            const VectorXd& qdd) {
  const int N = model.dof();
  const MatrixXd M = crba(model, data, q);
  const VectorXd g = gravity_torque(model, data, q);
  const VectorXd c = coriolis(model, data, q, qd);
  for (int i = 0; i < N; ++i)
    CHECK_NEAR(rnea(model, data, q, VectorXd::Zero(N), VectorXd::Unit(N, i)) - g, M.col(i), tol);
  CHECK_NEAR(nonlinear_effects(model, data, q, qd), c + g, tol);
  CHECK_NEAR(rnea(model, data, q, qd, qdd), M * qdd + c + g, tol);
}

// M symmetric positive definite; T = 1/2 qd^T M qd.
void check_mass_matrix(const Model& model, Data& data, const VectorXd& q, const VectorXd& qd) {
  const MatrixXd M = crba(model, data, q);
  CHECK(M == M.transpose());
  CHECK(Eigen::SelfAdjointEigenSolver<MatrixXd>(M).eigenvalues().minCoeff() > 0.0);
  CHECK_NEAR(kinetic_energy(model, data, q, qd), 0.5 * qd.dot(M * qd), tol);
}

// rnea(q, qd, aba(q, qd, tau)) = tau; aba = forward_dynamics.
void check_forward_dynamics(const Model& model, Data& data, const VectorXd& q, const VectorXd& qd,
                            const VectorXd& tau) {
  const VectorXd qdd = aba(model, data, q, qd, tau);
  CHECK_NEAR(rnea(model, data, q, qd, qdd), tau, tol);
  CHECK_NEAR(forward_dynamics(model, data, q, qd, tau), qdd, tol);
}

// The angular velocity that turns R_minus into R_plus in time 2h: log(R_plus R_minus^T) / 2h.
Vector3d angular_rate(const Matrix3d& R_plus, const Matrix3d& R_minus) {
  const Eigen::AngleAxisd w(R_plus * R_minus.transpose());
  return w.angle() * w.axis() / (2.0 * h);
}

// Each Jacobian column against central differences of frame_placement along e_i.
void check_jacobians(const Model& model, Data& data, const VectorXd& q) {
  const int N = model.dof();
  for (int frame = 0; frame < static_cast<int>(model.frames.size()); ++frame) {
    const Matrix6Xd J = jacobian(model, data, q, frame);
    Matrix6Xd J_fd(6, N);
    for (int i = 0; i < N; ++i) {
      forward_kinematics(model, data, q + h * VectorXd::Unit(N, i));
      const Placement plus = frame_placement(model, data, frame);
      forward_kinematics(model, data, q - h * VectorXd::Unit(N, i));
      const Placement minus = frame_placement(model, data, frame);
      J_fd.col(i) << (plus.p - minus.p) / (2.0 * h), angular_rate(plus.R, minus.R);
    }
    CHECK_NEAR(J, J_fd, fd_tol);
  }
  CHECK(jacobian(model, data, q) == jacobian(model, data, q, model.end_effector));
}

// g(q) = dU/dq by central differences.
void check_potential_gradient(const Model& model, Data& data, const VectorXd& q) {
  const int N = model.dof();
  VectorXd dU(N);
  for (int i = 0; i < N; ++i)
    dU[i] = (potential_energy(model, data, q + h * VectorXd::Unit(N, i)) -
             potential_energy(model, data, q - h * VectorXd::Unit(N, i))) / (2.0 * h);
  CHECK_NEAR(gravity_torque(model, data, q), dU, fd_tol);
}

// dT/dq = S^T qd by central differences of the kinetic energy; the momentum form's
// pd = d/dt (M qd) = Mdot qd + M qdd along the flow, Mdot qd by central differences.
void check_momentum_form(const Model& model, Data& data, const VectorXd& q, const VectorXd& qd,
                         const VectorXd& tau) {
  const int N = model.dof();
  VectorXd dT(N);
  for (int i = 0; i < N; ++i)
    dT[i] = (kinetic_energy(model, data, q + h * VectorXd::Unit(N, i), qd) -
             kinetic_energy(model, data, q - h * VectorXd::Unit(N, i), qd)) / (2.0 * h);
  CHECK_NEAR(kinetic_energy_gradient(model, data, q, qd), dT, fd_tol);
  const MatrixXd M = crba(model, data, q);
  const VectorXd qdd = forward_dynamics(model, data, q, qd, tau);
  const MatrixXd M_plus = crba(model, data, q + h * qd);  // crba returns data.M: copy each
  const MatrixXd Mdot = (M_plus - crba(model, data, q - h * qd)) / (2.0 * h);
  const VectorXd x = momentum_dynamics(model, data, q, M * qd, tau);
  CHECK_NEAR(x.head(N), qd, tol);
  CHECK_NEAR(x.tail(N), Mdot * qd + M * qdd, fd_tol);
}

// A random coordinate map q_tree = T q + q0 onto fewer coordinates, coupled motors and smooth
// friction: the identities still hold in the coordinates q (rnea includes B_m and tau_f).
Model mapped_model(int N_tree, unsigned seed) {
  Model model = random_tree(N_tree, true, seed);
  Rng rng(seed + 7);
  const int N = (N_tree + 1) / 2;
  std::vector<std::string> names;
  for (int i = 0; i < N; ++i) names.push_back("q" + std::to_string(i));
  model.set_coordinate_map(random_matrix(rng, N_tree, N), random_vector(rng, N_tree, 1.0), names,
                           std::vector<JointLimits>(N));
  model.set_motors(random_vector(rng, N, 0.1).cwiseAbs() + VectorXd::Constant(N, 0.01),
                   random_matrix(rng, N, N) + 3.0 * MatrixXd::Identity(N, N));
  for (int i = 0; i < N; ++i) {
    JointFriction f;
    f.viscous = 0.1 * (i + 1);
    f.coulomb_pos = 0.2;
    f.coulomb_neg = 0.3;
    f.smoothing = 0.05;
    model.set_friction(i, f);
  }
  return model;
}

void check_mapped(int N_tree) {
  const Model model = mapped_model(N_tree, 100 + N_tree);
  Data data(model);
  const int N = model.dof();
  Rng rng(200 + N_tree);
  const VectorXd q = random_vector(rng, N, 1.0), qd = random_vector(rng, N, 1.0), qdd = random_vector(rng, N, 1.0),
                 tau = random_vector(rng, N, 5.0);
  const MatrixXd M = crba(model, data, q);
  const VectorXd g = gravity_torque(model, data, q), c = coriolis(model, data, q, qd);
  const VectorXd tau_f = friction_torque(model, data, qd);
  CHECK_NEAR(rnea(model, data, q, qd, qdd), M * qdd + c + g + tau_f, tol);
  for (int i = 0; i < N; ++i)
    CHECK_NEAR(rnea(model, data, q, VectorXd::Zero(N), VectorXd::Unit(N, i)) - g, M.col(i), tol);
  CHECK_NEAR(rnea(model, data, q, qd, forward_dynamics(model, data, q, qd, tau)), tau, tol);
  CHECK_NEAR(kinetic_energy(model, data, q, qd), 0.5 * qd.dot(M * qd), tol);
  CHECK(!model.is_tree());
  check_jacobians(model, data, q);
  check_potential_gradient(model, data, q);
  check_momentum_form(model, data, q, qd, tau);
}

// CRBA's own frames (detail::CrbaFrame, built by Data): the M of both kinds of placement, split
// and general, agrees with the columns of RNEA at q and at large angles; forward_dynamics' CRBA
// (joints placed by the angle sum) agrees with its nonlinear effects
int split_bodies = 0, general_bodies = 0;

void check_crba_frames(const Model& model, Data& data, const VectorXd& q, const VectorXd& qd, const VectorXd& tau) {
  for (const detail::CrbaFrame& b : data.crba_frame) (b.split ? split_bodies : general_bodies) += 1;
  const int N = model.dof();
  for (const VectorXd& x : {q, VectorXd(q + VectorXd::Constant(N, 1e4))}) {
    const VectorXd g = gravity_torque(model, data, x);
    MatrixXd M_rnea(N, N);
    for (int i = 0; i < N; ++i) M_rnea.col(i) = rnea(model, data, x, VectorXd::Zero(N), VectorXd::Unit(N, i)) - g;
    CHECK_NEAR(crba(model, data, x), M_rnea, tol);
  }
  const MatrixXd M = crba(model, data, q);
  const VectorXd qdd = forward_dynamics(model, data, q, qd, tau);
  CHECK_NEAR(M * qdd + nonlinear_effects(model, data, q, qd), tau, tol);
}

// A Data belongs to the model as it was when the Data was built: debug builds of the library
// refuse a model edited afterwards (its fingerprint differs), release builds do not check
void check_fingerprint() {
  Model model = random_tree(4, true, 7);
  Data data(model);
  const VectorXd q = VectorXd::Constant(4, 0.3);
  crba(model, data, q);  // the model it was built for
  model.I[2].m *= 2.0;
  bool refused = false;
  try {
    crba(model, data, q);
  } catch (const std::logic_error&) {
    refused = true;
  }
  CHECK(refused == detail::checks_model_fingerprint());
  Data rebuilt(model);  // a new Data for the edited model
  check_crba_frames(model, rebuilt, q, q, q);
}

void check_tree(int N, bool branched) {
  const unsigned seed = 2 * N + branched;
  const Model model = random_tree(N, branched, seed);
  Data data(model);
  Rng rng(seed + 1000);
  for (int trial = 0; trial < 3; ++trial) {
    const VectorXd q = random_vector(rng, N, pi), qd = random_vector(rng, N, 2.0),
                   qdd = random_vector(rng, N, 2.0), tau = random_vector(rng, N, 10.0);
    check_inverse_dynamics(model, data, q, qd, qdd);
    check_mass_matrix(model, data, q, qd);
    check_forward_dynamics(model, data, q, qd, tau);
    check_jacobians(model, data, q);
    check_potential_gradient(model, data, q);
    check_momentum_form(model, data, q, qd, tau);
    check_crba_frames(model, data, q, qd, tau);
  }
}

}  // namespace

int main() {
  for (int N = 1; N <= 30; ++N) {
    const std::string n = std::to_string(N);
    run("serial chain N = " + n, [N] { check_tree(N, false); });
    run("branched tree N = " + n, [N] { check_tree(N, true); });
    run("mapped tree N = " + n, [N] { check_mapped(N); });
  }
  run("both kinds of CRBA placement met", [] { CHECK(split_bodies > 0 && general_bodies > 0); });
  RUN(check_fingerprint);
  return exit_code();
}
