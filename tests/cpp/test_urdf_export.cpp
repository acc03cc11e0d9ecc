// URDF export: urdf::to_string of random trees (body frames off their joint axes, prismatic
// joints, a tool frame) reads back through urdf::load_string with the same M, tau and frame
// placements, and says what URDF cannot hold (here: the gravity, unbounded prismatic joints).
#include "check.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

void check_round_trip(bool branched, unsigned seed, Rng& rng) {
  const Model model = random_tree(8, branched, seed);
  std::vector<std::string> lost;
  urdf::Options options;
  options.gravity = model.gravity;
  const Model back = urdf::load_string(urdf::to_string(model, &lost), options);
  CHECK(!lost.empty() && lost.front().rfind("gravity (", 0) == 0);
  // q_back = P q: the joints matched by name (the file lists a link's children by joint name)
  MatrixXd P = MatrixXd::Zero(back.dof(), model.dof());
  for (int i = 0; i < model.dof(); ++i)
    for (int j = 0; j < back.dof(); ++j)
      if (model.joint_names[i] == back.joint_names[j]) P(j, i) = 1.0;
  CHECK_NEAR(P.colwise().sum(), VectorXd::Ones(model.dof()).transpose(), 0.0);
  Data d(model), db(back);
  const VectorXd q = random_vector(rng, model.dof(), 2.0), qd = random_vector(rng, model.dof()),
                 qdd = random_vector(rng, model.dof());
  CHECK_NEAR(crba(back, db, P * q), P * crba(model, d, q) * P.transpose(), 1e-12);
  CHECK_NEAR(rnea(back, db, P * q, P * qd, P * qdd), P * rnea(model, d, q, qd, qdd), 1e-12);
  forward_kinematics(model, d, q);
  forward_kinematics(back, db, P * q);
  for (std::size_t k = 0; k < model.frames.size(); ++k) {
    const Placement a = frame_placement(model, d, static_cast<int>(k));
    const Placement b = frame_placement(back, db, back.frame_id(model.frames[k].name));
    CHECK_NEAR(b.R, a.R, 1e-12);
    CHECK_NEAR(b.p, a.p, 1e-12);
  }
}

}  // namespace

int main() {
  Rng rng(11);  // one generator through the trees, in this order
  for (const bool branched : {false, true})
    for (unsigned seed = 0; seed < 3; ++seed)
      run(std::string(branched ? "branched tree" : "serial chain") + " seed " + std::to_string(seed),
          [&] { check_round_trip(branched, seed, rng); });
  return exit_code();
}
