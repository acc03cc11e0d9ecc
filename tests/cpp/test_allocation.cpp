// After `Data data(model)`, no hot-path call allocates heap memory (the counting allocation
// functions of allocation_counter.hpp see every allocation in the process).
#undef NDEBUG  // Eigen's malloc check is an eigen_assert
#define EIGEN_RUNTIME_NO_MALLOC

#include "allocation_counter.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

// A branched tree behind a coordinate map onto fewer coordinates, with coupled motors and
// friction of every kind.
Model mapped_model() {
  Model model = random_tree(12, true, 4);
  Rng rng(40);
  const int N = 6;
  MatrixXd T(12, N);
  for (int j = 0; j < N; ++j) T.col(j) = random_vector(rng, 12);
  std::vector<std::string> names;
  for (int i = 0; i < N; ++i) names.push_back("q" + std::to_string(i));
  model.set_coordinate_map(T, random_vector(rng, 12), names, std::vector<JointLimits>(N));
  model.set_motors(VectorXd::Constant(N, 0.01), MatrixXd::Identity(N, N) + 0.1 * MatrixXd::Ones(N, N));
  JointFriction lugre;
  lugre.kind = JointFriction::Kind::LuGre;
  lugre.viscous = 0.4;
  lugre.coulomb_pos = lugre.coulomb_neg = 1.0;
  lugre.breakaway = 1.5;
  lugre.stribeck_velocity = 0.001;
  lugre.sigma0 = 1e5;
  lugre.sigma1 = 316.0;
  JointFriction stribeck = lugre;
  stribeck.kind = JointFriction::Kind::Static;
  stribeck.coulomb_neg = 0.8;
  stribeck.smoothing = 0.01;
  for (int i = 0; i < N; ++i) model.set_friction(i, i % 2 ? lugre : stribeck);
  return model;
}

// Every hot-path call on one model, inputs created before the counted region.
void check_model(const std::string& name, const Model& model, unsigned seed) {
  std::cout << "model " << name << ": N = " << model.dof() << "\n";
  Rng rng(seed);
  const int N = model.dof();
  Data data(model);
  VectorXd q(model.nq()), q0(model.nq());
  neutral(model, q0);
  integrate(model, q0, random_vector(rng, N), q);  // a valid configuration, unit quaternions included
  const VectorXd qd = random_vector(rng, N), qdd = random_vector(rng, N), tau = random_vector(rng, N);
  VectorXd v(N);
  const int frame = static_cast<int>(model.frames.size()) - 1;  // the last frame added
  Placement X;
  double T = 0.0, U = 0.0;
  CHECK_NO_ALLOCATION(forward_kinematics(model, data, q));
  CHECK_NO_ALLOCATION(X = frame_placement(model, data, frame));
  CHECK_NO_ALLOCATION(jacobian(model, data, q, frame));
  CHECK_NO_ALLOCATION(jacobian(model, data, q));
  CHECK_NO_ALLOCATION(jacobian(model, data, q, frame, Reference::Local));
  CHECK_NO_ALLOCATION(jacobian(model, data, q, frame, Reference::World));
  CHECK_NO_ALLOCATION(jdot_qd(model, data, q, qd, frame));
  CHECK_NO_ALLOCATION(jdot_qd(model, data, q, qd));
  CHECK_NO_ALLOCATION(jacobian_derivative(model, data, q, qd, frame));
  CHECK_NO_ALLOCATION(jacobian_derivative(model, data, q, qd));
  CHECK_NO_ALLOCATION(center_of_mass(model, data, q));
  CHECK_NO_ALLOCATION(com_velocity(model, data, q, qd));
  CHECK_NO_ALLOCATION(com_jacobian(model, data, q));
  CHECK_NO_ALLOCATION(centroidal_momentum_matrix(model, data, q));
  CHECK_NO_ALLOCATION(centroidal_momentum(model, data, q, qd));
  CHECK_NO_ALLOCATION(centroidal_momentum_bias(model, data, q, qd));
  CHECK_NO_ALLOCATION(rnea(model, data, q, qd, qdd));
  // a wrench in each reference, one on the base (it acts on no joint)
  const ExternalForces fext = {{frame, Reference::LocalWorldAligned, random_vector(rng, 6)},
                               {frame, Reference::Local, random_vector(rng, 6)},
                               {1, Reference::World, random_vector(rng, 6)},
                               {0, Reference::World, random_vector(rng, 6)}};
  CHECK_NO_ALLOCATION(rnea(model, data, q, qd, qdd, fext));
  if (model.is_tree()) CHECK_NO_ALLOCATION(aba(model, data, q, qd, tau, fext));
  CHECK_NO_ALLOCATION(forward_dynamics(model, data, q, qd, tau, fext));
  CHECK_NO_ALLOCATION(gravity_torque(model, data, q));
  CHECK_NO_ALLOCATION(coriolis(model, data, q, qd));
  CHECK_NO_ALLOCATION(nonlinear_effects(model, data, q, qd));
  CHECK_NO_ALLOCATION(crba(model, data, q));
  if (model.is_tree()) CHECK_NO_ALLOCATION(aba(model, data, q, qd, tau));
  CHECK_NO_ALLOCATION(forward_dynamics(model, data, q, qd, tau));
  CHECK_NO_ALLOCATION(T = kinetic_energy(model, data, q, qd));
  CHECK_NO_ALLOCATION(U = potential_energy(model, data, q));
  CHECK_NO_ALLOCATION(friction_torque(model, data, qd));
  CHECK_NO_ALLOCATION(lugre_state_derivative(model, data, qd, tau));
  CHECK_NO_ALLOCATION(lugre_friction(model, data, qd, tau));
  if (!model.has_multi_dof_joints()) {  // the momentum form refuses multi-dof joints
    CHECK_NO_ALLOCATION(kinetic_energy_gradient(model, data, q, qd));
    CHECK_NO_ALLOCATION(momentum_dynamics(model, data, q, qd, tau));
  }
  CHECK_NO_ALLOCATION(forward_dynamics_stiction(model, data, q, qd, tau, 2.0));  // every joint at rest
  CHECK_NO_ALLOCATION(rnea_derivatives(model, data, q, qd, qdd));
  CHECK_NO_ALLOCATION(gravity_jacobian(model, data, q));
  CHECK_NO_ALLOCATION(coriolis_derivatives(model, data, q, qd));
  CHECK_NO_ALLOCATION(forward_dynamics_derivatives(model, data, q, qd, tau));
  CHECK_NO_ALLOCATION(linearize(model, data, q, qd, qdd));
  CHECK_NO_ALLOCATION(integrate(model, q, qd, q0));
  CHECK_NO_ALLOCATION(difference(model, q, q0, v));
  CHECK_NO_ALLOCATION(normalize(model, q0));
  CHECK(X.p.allFinite() && std::isfinite(T) && std::isfinite(U) && data.qdd.allFinite());
}

volatile const void* sink;  // keeps the allocations below from being optimised away

// The counters see an allocation made inside a counted region.
void check_counters_work() {
  const Allocations vector = allocations_in([] {
    std::vector<double> v(10);
    sink = v.data();
  });
  CHECK(vector.news == 1);
#if defined(__GLIBC__)
  const long before = mallocs;
  {
    VectorXd x(10);
    sink = x.data();
  }
  CHECK(mallocs - before == 1);
  // and the library's own Eigen allocations: Data's nine result buffers, beyond its std::vectors
  const Model model = random_tree(3, false, 0);
  const Allocations before_data{news, mallocs};
  const Data data(model);
  CHECK((mallocs - before_data.mallocs) - (news - before_data.news) >= 9);
#endif
}

}  // namespace

int main() {
  RUN(check_counters_work);
  run("serial chain", [] { check_model("serial chain", random_tree(7, false, 1), 11); });
  run("long serial chain", [] { check_model("long serial chain", random_tree(60, false, 2), 12); });
  run("branched tree", [] { check_model("branched tree", random_tree(30, true, 3), 13); });
  run("URDF tree", [] { check_model("URDF tree", urdf::load_string(urdf_tree()), 14); });
  run("DH arm", [] { check_model("DH arm", dh::build(dh_arm_standard()), 15); });
  run("mapped tree with motors and friction",
      [] { check_model("mapped tree with motors and friction", mapped_model(), 16); });
  run("floating tree", [] { check_model("floating tree", random_floating_tree(8, 5), 17); });
  return exit_code();
}
