// After `Data data(model)`, coriolis_matrix, coriolis_matrix_times, mass_matrix_derivative and
// regressor allocate no heap memory, with and without a coordinate map; and their results obey
// c = S qd, Mdot = S + S^T and Y pi = rnea (motors and friction off).
#undef NDEBUG  // Eigen's malloc check is an eigen_assert
#define EIGEN_RUNTIME_NO_MALLOC

#include "allocation_counter.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

// a branched tree behind a coordinate map onto fewer coordinates, with coupled motors
Model mapped_model() {
  Model model = random_tree(12, true, 4);
  Rng rng(41);
  const int N = 6;
  std::vector<std::string> names;
  for (int i = 0; i < N; ++i) names.push_back("q" + std::to_string(i));
  model.set_coordinate_map(random_matrix(rng, 12, N), random_vector(rng, 12), names, std::vector<JointLimits>(N));
  model.set_motors(VectorXd::Constant(N, 0.01), MatrixXd::Identity(N, N) + 0.1 * MatrixXd::Ones(N, N));
  return model;
}

void check_model(const std::string& name, const Model& model, unsigned seed) {
  std::cout << "model " << name << ": N = " << model.dof() << "\n";
  Rng rng(seed);
  const int N = model.dof();
  Data data(model);
  const VectorXd q = random_vector(rng, N), qd = random_vector(rng, N), qdd = random_vector(rng, N),
                 qd_r = random_vector(rng, N), pi = inertial_parameters(model);
  CHECK_NO_ALLOCATION(coriolis_matrix(model, data, q, qd));
  CHECK_NO_ALLOCATION(coriolis_matrix_times(model, data, q, qd, qd_r));
  CHECK_NO_ALLOCATION(mass_matrix_derivative(model, data, q, qd));
  CHECK_NO_ALLOCATION(regressor(model, data, q, qd, qdd));
  // the results, against the core algorithms
  const MatrixXd S = coriolis_matrix(model, data, q, qd);
  const double scale = 1.0 + S.norm();
  CHECK((S * qd - coriolis(model, data, q, qd)).norm() <= 1e-12 * scale);
  CHECK((S * qd_r - coriolis_matrix_times(model, data, q, qd, qd_r)).norm() <= 1e-12 * scale);
  CHECK((mass_matrix_derivative(model, data, q, qd) - S - S.transpose()).norm() <= 1e-14 * scale);
  const VectorXd tau = regressor(model, data, q, qd, qdd) * pi;
  VectorXd expected = rnea(model, data, q, qd, qdd);
  if (model.has_motors()) expected -= model.B_m * qdd;
  if (model.has_friction()) expected -= friction_torque(model, data, qd);
  CHECK((tau - expected).norm() <= 1e-12 * (1.0 + expected.norm()));
}

}  // namespace

int main() {
  run("serial chain", [] { check_model("serial chain", random_tree(7, false, 1), 21); });
  run("branched tree", [] { check_model("branched tree", random_tree(30, true, 3), 23); });
  run("URDF tree", [] { check_model("URDF tree", urdf::load_string(urdf_tree()), 24); });
  run("DH arm", [] { check_model("DH arm", dh::build(dh_arm_standard()), 25); });
  run("mapped tree with motors", [] { check_model("mapped tree with motors", mapped_model(), 26); });
  return exit_code();
}
