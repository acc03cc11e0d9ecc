// After `ElasticData data(model)` (or `Data data(model)`), no call on a model with rotor bodies
// or elastic joints allocates heap memory: elastic_dynamics and elastic_energy of the reduced
// and complete models, and the dynamics of a tree with exact rotors behind its coordinate map.
#undef NDEBUG  // Eigen's malloc check is an eigen_assert
#define EIGEN_RUNTIME_NO_MALLOC

#include "allocation_counter.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

std::vector<Rotor> random_rotors(Rng& rng, int N) {
  std::vector<Rotor> rotors(N);
  for (Rotor& r : rotors) {
    r.spin_inertia = uniform(rng, 1e-5, 1e-3);
    r.transverse_inertia = r.spin_inertia * uniform(rng, 0.5, 2.0);
    r.mass = uniform(rng, 0.0, 1.0);
    r.gear_ratio = uniform(rng, 5.0, 100.0);
  }
  return rotors;
}

// elastic_dynamics and elastic_energy of one 2N-coordinate model, with friction on a link and a motor
void check_elastic(const std::string& name, Model model, Rng& rng) {
  const int N = model.dof() / 2;
  std::cout << "elastic model " << name << ": N = " << N << ", tree bodies " << model.nbodies() << "\n";
  JointFriction friction;
  friction.viscous = 0.3;
  friction.coulomb_pos = friction.coulomb_neg = 0.2;
  friction.smoothing = 0.01;
  model.set_friction(0, friction);
  model.set_friction(2 * N - 1, friction);
  const ElasticJoints elastic(VectorXd::Constant(N, 1e4) + random_vector(rng, N, 100.0),
                              VectorXd::Constant(N, 1.0));
  ElasticData data(model);
  const VectorXd x = random_vector(rng, 4 * N), tau = random_vector(rng, N);
  double E = 0.0;
  CHECK_NO_ALLOCATION(elastic_dynamics(model, data, elastic, x, tau));
  CHECK_NO_ALLOCATION(E = elastic_energy(model, data, elastic, x));
  CHECK(data.xdot.allFinite() && std::isfinite(E));
}

// the rigid dynamics of the tree with exact rotors (N coordinates behind a 2N-body map)
void check_exact_rotors(const std::string& name, const Model& model, Rng& rng) {
  std::cout << "exact rotors " << name << ": N = " << model.dof() << "\n";
  const int N = model.dof();
  Data data(model);
  const VectorXd q = random_vector(rng, N), qd = random_vector(rng, N), qdd = random_vector(rng, N),
                 tau = random_vector(rng, N);
  double T = 0.0;
  CHECK_NO_ALLOCATION(rnea(model, data, q, qd, qdd));
  CHECK_NO_ALLOCATION(crba(model, data, q));
  CHECK_NO_ALLOCATION(forward_dynamics(model, data, q, qd, tau));
  CHECK_NO_ALLOCATION(T = kinetic_energy(model, data, q, qd));
  CHECK(data.qdd.allFinite() && std::isfinite(T));
}

void check_robot(const std::string& name, const Model& rigid, unsigned seed) {
  Rng rng(seed);
  const int N = rigid.dof();
  const std::vector<Rotor> rotors = random_rotors(rng, N);
  VectorXd B(N);
  for (int i = 0; i < N; ++i) B[i] = rotors[i].spin_inertia * rotors[i].gear_ratio * rotors[i].gear_ratio;
  check_exact_rotors(name, with_rotor_bodies(rigid, rotors, RotorCoordinates::Rigid), rng);
  check_elastic(name + " (reduced)", reduced_elastic_model(rigid, B), rng);
  check_elastic(name + " (complete)", with_rotor_bodies(rigid, rotors, RotorCoordinates::Free), rng);
}

}  // namespace

int main() {
  run("serial chain", [] { check_robot("serial chain", random_tree(7, false, 1), 21); });
  run("long serial chain", [] { check_robot("long serial chain", random_tree(40, false, 2), 22); });
  run("branched tree", [] { check_robot("branched tree", random_tree(20, true, 3), 23); });
  run("URDF tree", [] { check_robot("URDF tree", urdf::load_string(urdf_tree()), 24); });
  return exit_code();
}
