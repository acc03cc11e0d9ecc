// Every documented bad input throws, naming what is at fault: robodyn::ModelError while
// building a model, std::invalid_argument for wrong input sizes, std::domain_error for a
// singular inertia matrix or a robot without mass.
#include <limits>

#include "check.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

const double nan = std::numeric_limits<double>::quiet_NaN();
const double inf = std::numeric_limits<double>::infinity();

BodyInertia rod() { return BodyInertia{1.0, Vector3d(0.1, 0, 0), Vector3d(0.001, 0.01, 0.01).asDiagonal()}; }

BodyInertia with_inertia(const Matrix3d& I) { return BodyInertia{1.0, Vector3d::Zero(), I}; }

// Valid arguments of add_body for a body "arm" on a body "upper"; spoiled() changes one.
struct BodyArgs {
  std::string name = "arm", parent = "upper", joint = "elbow";
  Vector3d axis = Vector3d::UnitZ();
  Placement origin;
  BodyInertia inertia = rod();
  JointLimits limits;
};

// Adds the body "arm" to a model holding the body "upper".
void add(const BodyArgs& b) {
  Model m("base");
  m.add_body("upper", "base", "shoulder", JointType::Revolute, Vector3d::UnitZ(), Placement{}, rod());
  m.add_body(b.name, b.parent, b.joint, JointType::Revolute, b.axis, b.origin, b.inertia, b.limits);
}

template <typename Change>
BodyArgs spoiled(Change change) {
  BodyArgs b;
  change(b);
  return b;
}

void bad_inertia() {
  CHECK_THROWS(validate_inertia("link", BodyInertia{-1.0, Vector3d::Zero(), Matrix3d::Zero()}), ModelError, "link");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.inertia.mass = -0.5; })), ModelError, "'arm'");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.inertia.mass = -0.5; })), ModelError, "mass");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.inertia.mass = nan; })), ModelError, "'arm'");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.inertia.com.x() = inf; })), ModelError, "'arm'");
  Matrix3d asymmetric = Matrix3d::Identity();
  asymmetric(0, 1) = 0.3;
  CHECK_THROWS(add(spoiled([&](BodyArgs& b) { b.inertia = with_inertia(asymmetric); })), ModelError, "symmetric");
  CHECK_THROWS(add(spoiled([&](BodyArgs& b) { b.inertia = with_inertia(asymmetric); })), ModelError, "'arm'");
  const Matrix3d indefinite = Vector3d(1.0, 1.0, -0.5).asDiagonal();
  CHECK_THROWS(add(spoiled([&](BodyArgs& b) { b.inertia = with_inertia(indefinite); })), ModelError, "positive");
  const Matrix3d triangle = Vector3d(0.1, 0.1, 1.0).asDiagonal();
  CHECK_THROWS(add(spoiled([&](BodyArgs& b) { b.inertia = with_inertia(triangle); })), ModelError, "triangle");
  CHECK_THROWS(add(spoiled([&](BodyArgs& b) { b.inertia = with_inertia(triangle); })), ModelError, "'arm'");
  Model m("base");
  CHECK_THROWS(m.add_fixed_body("plate", "base", Placement{}, with_inertia(indefinite)), ModelError, "'plate'");
}

void bad_structure() {
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.parent = "nowhere"; })), ModelError, "'nowhere'");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.name = "upper"; })), ModelError, "'upper'");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.name = "base"; })), ModelError, "'base'");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.name = ""; })), ModelError, "empty");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.joint = "shoulder"; })), ModelError, "'shoulder'");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.axis = Vector3d::Zero(); })), ModelError, "'elbow' axis");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.axis.x() = nan; })), ModelError, "'elbow' axis");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.origin.R(0, 0) = 2.0; })), ModelError, "'elbow' origin");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.origin.p.y() = inf; })), ModelError, "'elbow' origin");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.limits = JointLimits{1.0, -1.0}; })), ModelError, "'elbow' limits");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.limits.velocity = -1.0; })), ModelError, "'elbow'");
  CHECK_THROWS(add(spoiled([](BodyArgs& b) { b.limits.effort = nan; })), ModelError, "'elbow'");

  Model m("base");
  m.add_frame("tool", "base", Placement{});
  CHECK_THROWS(m.add_frame("tool", "base", Placement{}), ModelError, "'tool'");
  CHECK_THROWS(m.add_frame("camera", "mast", Placement{}), ModelError, "'mast'");
  CHECK_THROWS(m.add_fixed_body("plate", "mast", Placement{}, rod()), ModelError, "'mast'");
  CHECK_THROWS(m.frame_id("gripper"), ModelError, "'gripper'");
  CHECK_THROWS(m.set_gravity(Vector3d(0, nan, 0)), ModelError, "gravity");

  std::vector<dh::Row> rows(2);
  rows[1].d = inf;
  CHECK_THROWS(dh::build(rows), ModelError, "DH row 2");
  rows[1].d = 0.0;
  rows[1].inertia.mass = -1.0;
  CHECK_THROWS(dh::build(rows), ModelError, "'link2'");
}

// A one-joint URDF whose joint has the given type and extra elements.
std::string one_joint(const std::string& type, const std::string& extra = "") {
  return R"(<robot name="r"><link name="base"/><link name="body"><inertial><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
    <joint name="hinge" type=")" + type + R"("><parent link="base"/><child link="body"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>)" + extra + "</joint></robot>";
}

void bad_urdf() {
  CHECK(urdf::load_string(one_joint("revolute")).dof() == 1);
  CHECK(urdf::load_string(one_joint("floating")).nv() == 6 && urdf::load_string(one_joint("floating")).nq() == 7);
  CHECK(urdf::load_string(one_joint("planar")).nv() == 3 && urdf::load_string(one_joint("planar")).nq() == 4);
  urdf::Options floating;
  floating.floating_base = true;
  CHECK(urdf::load_string(one_joint("revolute"), floating).nv() == 7);
  CHECK_THROWS(urdf::load_string(one_joint("spherical")), ModelError, "hinge");
  CHECK_THROWS(urdf::load_string(one_joint("revolute", "<origin xyz=\"0 0 x\"/>")), ModelError, "malformed URDF");
  CHECK_THROWS(urdf::load_string("<robot name=\"r\"><link name=\"base\"></robot>"), ModelError, "malformed URDF");
  CHECK_THROWS(urdf::load_string("not xml at all"), ModelError, "malformed URDF");
  CHECK_THROWS(urdf::load("/nonexistent/robot.urdf"), ModelError, "/nonexistent/robot.urdf");

  std::string negative = one_joint("revolute");
  negative.replace(negative.find("<mass value=\"1\"/>"), 17, "<mass value=\"-1\"/>");
  CHECK_THROWS(urdf::load_string(negative), ModelError, "'body'");

  urdf::Options options;
  options.tip = "gripper";
  CHECK_THROWS(urdf::load_string(urdf_tree(), options), ModelError, "'gripper'");
  options.tip = "camera";
  options.root = "arm";
  CHECK_THROWS(urdf::load_string(urdf_tree(), options), ModelError, "'camera'");
  options = {};
  options.root = "shelf";
  CHECK_THROWS(urdf::load_string(urdf_tree(), options), ModelError, "'shelf'");
  options = {};
  options.locked_joints = {"knee"};
  CHECK_THROWS(urdf::load_string(urdf_tree(), options), ModelError, "'knee'");
  options = {};
  options.gravity = Vector3d(inf, 0, 0);
  CHECK_THROWS(urdf::load_string(urdf_tree(), options), ModelError, "gravity");
}

// Each algorithm checks the size of each input, naming it; jacobian checks the frame index.
void wrong_sizes() {
  const Model model = random_tree(3, false, 1);
  Data data(model);
  const VectorXd x = VectorXd::Zero(3), bad = VectorXd::Zero(4), none;
  using std::invalid_argument;
  CHECK_THROWS(forward_kinematics(model, data, bad), invalid_argument, "q has size 4, expected nq = 3");
  CHECK_THROWS(jacobian(model, data, bad), invalid_argument, "q");
  CHECK_THROWS(jacobian(model, data, x, -1), invalid_argument, "frame");
  CHECK_THROWS(jacobian(model, data, x, static_cast<int>(model.frames.size())), invalid_argument, "frame");
  CHECK_THROWS(rnea(model, data, bad, x, x), invalid_argument, "q has size 4");
  CHECK_THROWS(rnea(model, data, x, bad, x), invalid_argument, "qd has size 4");
  CHECK_THROWS(rnea(model, data, x, x, none), invalid_argument, "qdd has size 0");
  CHECK_THROWS(gravity_torque(model, data, bad), invalid_argument, "q has size");
  CHECK_THROWS(coriolis(model, data, x, bad), invalid_argument, "qd has size");
  CHECK_THROWS(nonlinear_effects(model, data, bad, x), invalid_argument, "q has size");
  CHECK_THROWS(crba(model, data, bad), invalid_argument, "q has size");
  CHECK_THROWS(aba(model, data, x, x, bad), invalid_argument, "tau has size");
  CHECK_THROWS(aba(model, data, x, bad, x), invalid_argument, "qd has size");
  CHECK_THROWS(forward_dynamics(model, data, x, x, bad), invalid_argument, "tau has size");
  CHECK_THROWS(forward_dynamics(model, data, x, bad, x), invalid_argument, "qd has size");
  CHECK_THROWS(kinetic_energy(model, data, x, bad), invalid_argument, "qd has size");
  CHECK_THROWS(potential_energy(model, data, bad), invalid_argument, "q has size");
  CHECK_THROWS(center_of_mass(model, data, bad), invalid_argument, "q has size 4");
  CHECK_THROWS(com_velocity(model, data, bad, x), invalid_argument, "q has size 4");
  CHECK_THROWS(com_velocity(model, data, x, bad), invalid_argument, "qd has size 4");
  CHECK_THROWS(com_jacobian(model, data, bad), invalid_argument, "q has size 4");
  CHECK_THROWS(centroidal_momentum_matrix(model, data, bad), invalid_argument, "q has size 4");
  CHECK_THROWS(centroidal_momentum(model, data, bad, x), invalid_argument, "q has size 4");
  CHECK_THROWS(centroidal_momentum(model, data, x, none), invalid_argument, "qd has size 0");
  CHECK_THROWS(centroidal_momentum_bias(model, data, bad, x), invalid_argument, "q has size 4");
  CHECK_THROWS(centroidal_momentum_bias(model, data, x, bad), invalid_argument, "qd has size 4");
}

// A robot without mass has no centre of mass.
void massless_robot() {
  Model model("base");
  model.add_body("ghost", "base", "spin", JointType::Revolute, Vector3d::UnitZ(), Placement{}, BodyInertia{});
  Data data(model);
  const VectorXd x = VectorXd::Zero(1);
  CHECK_THROWS(center_of_mass(model, data, x), std::domain_error, "no mass");
  CHECK_THROWS(com_velocity(model, data, x, x), std::domain_error, "no mass");
  CHECK_THROWS(com_jacobian(model, data, x), std::domain_error, "no mass");
  CHECK_THROWS(centroidal_momentum_matrix(model, data, x), std::domain_error, "no mass");
  CHECK_THROWS(centroidal_momentum(model, data, x, x), std::domain_error, "no mass");
  CHECK_THROWS(centroidal_momentum_bias(model, data, x, x), std::domain_error, "no mass");
}

// A massless body at the tip makes M singular.
void singular_mass_matrix() {
  Model model("base");
  model.add_body("link", "base", "joint", JointType::Revolute, Vector3d::UnitZ(), Placement{}, rod());
  model.add_body("ghost", "link", "spin", JointType::Revolute, Vector3d::UnitX(), Placement{}, BodyInertia{});
  Data data(model);
  const VectorXd x = VectorXd::Zero(2);
  CHECK_THROWS(forward_dynamics(model, data, x, x, x), std::domain_error, "positive definite");
}

}  // namespace

int main() {
  RUN(bad_inertia);
  RUN(bad_structure);
  RUN(bad_urdf);
  RUN(wrong_sizes);
  RUN(singular_mass_matrix);
  RUN(massless_robot);
  return exit_code();
}
