// Model builders: standard and modified DH tables of the same arm agree; the URDF loader
// matches a hand-built model, merges fixed links, extracts root/tip chains, locks joints
// and reads files.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>

#include "check.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;

constexpr double tol = 1e-12;
constexpr double inf = std::numeric_limits<double>::infinity();

Placement rpy(double x, double y, double z, double roll, double pitch, double yaw) {
  using Eigen::AngleAxisd;
  const Matrix3d R = (AngleAxisd(yaw, Vector3d::UnitZ()) * AngleAxisd(pitch, Vector3d::UnitY()) *
                      AngleAxisd(roll, Vector3d::UnitX())).toRotationMatrix();
  return {R, Vector3d(x, y, z)};
}

Placement operator*(const Placement& a, const Placement& b) { return {a.R * b.R, a.R * b.p + a.p}; }

int joint_index(const Model& m, const std::string& name) {
  return static_cast<int>(std::find(m.joint_names.begin(), m.joint_names.end(), name) - m.joint_names.begin());
}

// q_b = P q_a, where P maps each joint of `a` to the joint of `b` with the same name.
MatrixXd joint_permutation(const Model& a, const Model& b) {
  MatrixXd P = MatrixXd::Zero(b.dof(), a.dof());
  for (int i = 0; i < a.dof(); ++i)
    for (int j = 0; j < b.dof(); ++j)
      if (a.joint_names[i] == b.joint_names[j]) P(j, i) = 1.0;
  return P;
}

// Same joints, same M, g, inverse dynamics and (optionally) frame placements at random states.
void check_same_robot(const Model& a, const Model& b, bool compare_frames, unsigned seed) {
  CHECK(a.dof() == b.dof());
  if (a.dof() != b.dof()) return;
  const int N = a.dof();
  const MatrixXd P = joint_permutation(a, b);
  CHECK(P * P.transpose() == MatrixXd::Identity(N, N));
  Data da(a), db(b);
  Rng rng(seed);
  for (int trial = 0; trial < 5; ++trial) {
    const VectorXd q = random_vector(rng, N, pi), qd = random_vector(rng, N), qdd = random_vector(rng, N);
    const VectorXd qb = P * q, qdb = P * qd, qddb = P * qdd;
    CHECK_NEAR(crba(b, db, qb), P * crba(a, da, q) * P.transpose(), tol);
    CHECK_NEAR(gravity_torque(b, db, qb), P * gravity_torque(a, da, q), tol);
    CHECK_NEAR(rnea(b, db, qb, qdb, qddb), P * rnea(a, da, q, qd, qdd), tol);
    if (!compare_frames) continue;
    forward_kinematics(a, da, q);
    forward_kinematics(b, db, qb);
    for (std::size_t k = 0; k < a.frames.size(); ++k) {
      const int kb = b.frame_id(a.frames[k].name);
      const Placement pa = frame_placement(a, da, static_cast<int>(k)), pb = frame_placement(b, db, kb);
      CHECK_NEAR(pb.R, pa.R, tol);
      CHECK_NEAR(pb.p, pa.p, tol);
      CHECK_NEAR(jacobian(b, db, qb, kb), jacobian(a, da, q, static_cast<int>(k)) * P.transpose(), tol);
    }
  }
}

// ---- DH ----

// Standard frame i = modified frame i followed by Tx(a_i) Rx(alpha_i); the modified row i
// takes a and alpha of standard row i - 1, and link i's inertia moves to the modified frame.
void dh_standard_equals_modified() {
  const std::vector<dh::Row> standard = dh_arm_standard();
  std::vector<dh::Row> modified = standard;
  std::vector<Placement> standard_in_modified;
  for (std::size_t i = 0; i < standard.size(); ++i) {
    const dh::Row& s = standard[i];
    const Placement P{Eigen::AngleAxisd(s.alpha, Vector3d::UnitX()).toRotationMatrix(), Vector3d(s.a, 0.0, 0.0)};
    standard_in_modified.push_back(P);
    modified[i].a = i == 0 ? 0.0 : standard[i - 1].a;
    modified[i].alpha = i == 0 ? 0.0 : standard[i - 1].alpha;
    modified[i].inertia.com = P.R * s.inertia.com + P.p;
    modified[i].inertia.inertia = P.R * s.inertia.inertia * P.R.transpose();
  }
  const Vector3d gravity(0.3, -1.0, -9.81);
  const Model ms = dh::build(standard, dh::Convention::Standard, gravity);
  const Model mm = dh::build(modified, dh::Convention::Modified, gravity);
  check_same_robot(ms, mm, false, 1);

  CHECK(ms.joint_names == std::vector<std::string>({"joint1", "joint2", "joint3"}));
  CHECK(ms.end_effector == ms.frame_id("link3"));
  Data ds(ms), dm(mm);
  Rng rng(2);
  const VectorXd q = random_vector(rng, 3, pi);
  forward_kinematics(ms, ds, q);
  forward_kinematics(mm, dm, q);
  for (int i = 0; i < 3; ++i) {
    const std::string link = "link" + std::to_string(i + 1);
    const Placement expected = frame_placement(mm, dm, mm.frame_id(link)) * standard_in_modified[i];
    const Placement actual = frame_placement(ms, ds, ms.frame_id(link));
    CHECK_NEAR(actual.R, expected.R, tol);
    CHECK_NEAR(actual.p, expected.p, tol);
  }
}

// ---- URDF ----

void add_link(Model& m, const std::string& name, const std::string& parent, const std::string& joint, JointType type,
              const Vector3d& axis, const Placement& origin, double mass, const Placement& inertial,
              const Matrix3d& I, const JointLimits& limits = {}) {
  BodyInertia b{mass, inertial.p, inertial.R * I * inertial.R.transpose()};
  m.add_body(name, parent, joint, type, axis, origin, b, limits);
}

BodyInertia inertia(double mass, const Vector3d& com, const Matrix3d& I) { return {mass, com, I}; }

Matrix3d diag(double x, double y, double z) { return Vector3d(x, y, z).asDiagonal(); }

// urdf_tree() written with add_body / add_fixed_body
Model urdf_tree_by_hand() {
  Model m("world");
  m.add_fixed_body("pedestal", "world", rpy(0.1, 0, 0, 0, 0, 0.3),
                   inertia(4, Vector3d(0, 0, 0.2), diag(0.1, 0.1, 0.05)));
  Matrix3d slider_I;
  slider_I << 0.02, 0.001, 0, 0.001, 0.03, 0.002, 0, 0.002, 0.025;
  add_link(m, "slider", "pedestal", "lift", JointType::Prismatic, Vector3d(0, 0, 2), rpy(0, 0, 0.4, 0, 0, 0), 2,
           rpy(0, 0.05, 0.1, 0.2, 0.1, 0), slider_I, JointLimits{-0.2, 0.3, 0.5, 200});
  add_link(m, "arm", "slider", "shoulder", JointType::Revolute, Vector3d(0, 1, 0), rpy(0, 0, 0.2, pi / 2, 0, 0), 1.5,
           rpy(0.25, 0, 0, 0.1, 0.3, 0.2), diag(0.002, 0.03, 0.03), JointLimits{-2, 2, 3, 50});
  m.add_fixed_body("arm_sensor", "arm", rpy(0.3, 0, 0.05, 0, 0.4, 0),
                   inertia(0.3, Vector3d(0, 0, 0.02), diag(0.0002, 0.0002, 0.0001)));
  add_link(m, "forearm", "arm", "elbow", JointType::Revolute, Vector3d(0, 0.6, 0.8), rpy(0.5, 0, 0, 0, 0, 0), 1,
           rpy(0.2, 0, 0, 0, 0, 0), diag(0.001, 0.015, 0.015));
  add_link(m, "telescope", "forearm", "extend", JointType::Prismatic, Vector3d(1, 0, 0), rpy(0.4, 0, 0, 0, 0, 0), 0.5,
           rpy(0.05, 0, 0, 0, 0, 0), diag(0.0005, 0.001, 0.001), JointLimits{0, 0.2, 0.2, 30});
  m.add_fixed_body("tool", "telescope", rpy(0.1, 0, 0, 0, 0, 0), BodyInertia{});
  add_link(m, "camera", "slider", "pan", JointType::Revolute, Vector3d(0, 0, 1), rpy(0.1, 0, 0.3, 0, 0, -0.5), 0.4,
           rpy(0, 0, 0.03, 0, 0, 0), diag(0.0003, 0.0003, 0.0002), JointLimits{-3, 3, 2, 5});
  return m;
}

void urdf_matches_hand_built() {
  const Model loaded = urdf::load_string(urdf_tree());
  const Model hand = urdf_tree_by_hand();
  check_same_robot(hand, loaded, true, 3);
  CHECK(loaded.frames[0].name == "world");
  CHECK_NEAR(loaded.total_mass(), hand.total_mass(), tol);
  for (int i = 0; i < loaded.dof(); ++i) CHECK(loaded.parent[i] < i);

  const int lift = joint_index(loaded, "lift"), elbow = joint_index(loaded, "elbow");
  const JointLimits& l = loaded.limits[lift];
  CHECK(l.lower == -0.2 && l.upper == 0.3 && l.velocity == 0.5 && l.effort == 200.0);
  CHECK(loaded.joint_type[lift] == JointType::Prismatic);
  // a continuous joint has no position limits; a non-unit axis is normalised
  const JointLimits& e = loaded.limits[elbow];
  CHECK(e.lower == -inf && e.upper == inf && e.velocity == inf);
  CHECK(loaded.joint_type[elbow] == JointType::Revolute);
  CHECK_NEAR(loaded.joint_axis[elbow], Vector3d(0, 0.6, 0.8), tol);
  CHECK_NEAR(loaded.joint_axis[lift], Vector3d(0, 0, 1), tol);
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string vec(const Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

std::string inertial_xml(double mass, const Vector3d& com, const Matrix3d& I) {
  return "<inertial><origin xyz=\"" + vec(com) + "\"/><mass value=\"" + num(mass) + "\"/><inertia ixx=\"" +
         num(I(0, 0)) + "\" ixy=\"" + num(I(0, 1)) + "\" ixz=\"" + num(I(0, 2)) + "\" iyy=\"" + num(I(1, 1)) +
         "\" iyz=\"" + num(I(1, 2)) + "\" izz=\"" + num(I(2, 2)) + "\"/></inertial>";
}

// Two revolute links; link 1 carries a welded "flange" with mass. The second URDF has the
// flange's mass merged into link 1 by hand (combined CoM, parallel-axis theorem).
void urdf_fixed_links_merged() {
  const double m1 = 2.0, m2 = 0.7;
  const Vector3d c1(0.2, 0.01, 0.0), c2(0.0, 0.05, 0.03);
  const Matrix3d I1 = diag(0.004, 0.02, 0.021), I2 = diag(0.001, 0.002, 0.0025);
  const Placement flange = rpy(0.4, 0, 0.1, 0, 0, 0.7), joint2 = rpy(0.15, 0, 0, 0, 0, 0);

  const std::string head = R"(<robot name="r"><link name="base"/>
    <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/><axis xyz="0 0 1"/>
      <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>)";
  const std::string link2 =
      "<link name=\"link2\">" + inertial_xml(1.0, Vector3d(0.1, 0, 0), diag(0.001, 0.01, 0.01)) + "</link>";
  const std::string with_flange =
      head + "<link name=\"link1\">" + inertial_xml(m1, c1, I1) + "</link>" + "<link name=\"flange\">" +
      inertial_xml(m2, c2, I2) + "</link>" +
      R"(<joint name="weld" type="fixed"><parent link="link1"/><child link="flange"/>
        <origin xyz="0.4 0 0.1" rpy="0 0 0.7"/></joint>
      <joint name="j2" type="revolute"><parent link="flange"/><child link="link2"/><origin xyz=")" + vec(joint2.p) +
      R"("/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>)" + link2 + "</robot>";

  // merged by hand: both bodies in link 1's frame, then about their common CoM
  const Vector3d c2_1 = flange.R * c2 + flange.p;
  const Matrix3d I2_1 = flange.R * I2 * flange.R.transpose();
  const double m = m1 + m2;
  const Vector3d c = (m1 * c1 + m2 * c2_1) / m;
  const auto shift = [](double mk, const Vector3d& d) {
    return Matrix3d(mk * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose()));
  };
  const Matrix3d I = I1 + shift(m1, c1 - c) + I2_1 + shift(m2, c2_1 - c);
  const std::string merged =
      head + "<link name=\"link1\">" + inertial_xml(m, c, I) + "</link>" +
      R"(<joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz=")" +
      vec((flange * joint2).p) +
      R"(" rpy="0 0 0.7"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>)" + link2 +
      "</robot>";

  const Model a = urdf::load_string(with_flange), b = urdf::load_string(merged);
  check_same_robot(a, b, false, 4);
  CHECK(a.has_frame("flange") && !b.has_frame("flange"));
  CHECK_NEAR(a.total_mass(), b.total_mass(), tol);
}

// Two arms branching at the base; a chain extracted with tip (and root) keeps one arm.
const char* two_arms() {
  return R"(<robot name="two_arms"><link name="base"/>
  <link name="left1"><inertial><origin xyz="0 0 0.15"/><mass value="2"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.004"/></inertial></link>
  <link name="left2"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="left_tool"/>
  <link name="right1"><inertial><origin xyz="0 0 0.15"/><mass value="2"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.004"/></inertial></link>
  <link name="right2"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="l1" type="revolute"><parent link="base"/><child link="left1"/><origin xyz="0 0.3 0.2"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="l2" type="revolute"><parent link="left1"/><child link="left2"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="l_tool" type="fixed"><parent link="left2"/><child link="left_tool"/><origin xyz="0.4 0 0"/></joint>
  <joint name="r1" type="revolute"><parent link="base"/><child link="right1"/><origin xyz="0 -0.3 0.2"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="r2" type="prismatic"><parent link="right1"/><child link="right2"/><origin xyz="0 0 0.3"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1" effort="10" velocity="1"/></joint>
</robot>)";
}

void urdf_chain_extraction() {
  const Model full = urdf::load_string(two_arms());
  CHECK(full.dof() == 4);
  urdf::Options options;
  options.tip = "left_tool";
  const Model left = urdf::load_string(two_arms(), options);
  CHECK(left.dof() == 2);
  CHECK(left.joint_names == std::vector<std::string>({"l1", "l2"}));
  CHECK(left.end_effector == left.frame_id("left_tool"));
  CHECK(!left.has_frame("right1"));

  // the left arm's block of the full model (branches at the fixed base do not interact)
  const MatrixXd P = joint_permutation(left, full);
  Data dl(left), df(full);
  Rng rng(5);
  const VectorXd q_full = random_vector(rng, 4, pi);
  const VectorXd q = P.transpose() * q_full;
  CHECK_NEAR(crba(left, dl, q), P.transpose() * crba(full, df, q_full) * P, tol);
  CHECK_NEAR(gravity_torque(left, dl, q), P.transpose() * gravity_torque(full, df, q_full), tol);
  forward_kinematics(left, dl, q);
  forward_kinematics(full, df, q_full);
  CHECK_NEAR(frame_placement(left, dl, left.end_effector).p, frame_placement(full, df, full.frame_id("left_tool")).p,
             tol);

  // from root left1 (aligned with the base at l1 = 0): the joint l2 alone
  options.root = "left1";
  const Model forearm = urdf::load_string(two_arms(), options);
  CHECK(forearm.dof() == 1 && forearm.joint_names[0] == "l2");
  CHECK(forearm.frames[0].name == "left1");
  VectorXd q_home = VectorXd::Zero(4);
  const int l2 = joint_index(full, "l2");
  Data dfa(forearm);
  for (const double angle : {-1.0, 0.3, 2.0}) {
    q_home[l2] = angle;
    const VectorXd q1 = VectorXd::Constant(1, angle);
    CHECK_NEAR(crba(forearm, dfa, q1)(0, 0), crba(full, df, q_home)(l2, l2), tol);
    CHECK_NEAR(gravity_torque(forearm, dfa, q1)[0], gravity_torque(full, df, q_home)[l2], tol);
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  return s.replace(s.find(from), from.size(), to);
}

// A locked joint is welded at 0: the same as writing it fixed.
void urdf_locked_joints() {
  urdf::Options options;
  options.locked_joints = {"elbow"};
  const Model locked = urdf::load_string(urdf_tree(), options);
  const Model welded =
      urdf::load_string(replace(urdf_tree(), R"(name="elbow" type="continuous")", R"(name="elbow" type="fixed")"));
  CHECK(locked.dof() == 4);
  CHECK(std::find(locked.joint_names.begin(), locked.joint_names.end(), "elbow") == locked.joint_names.end());
  CHECK(locked.has_frame("forearm"));
  check_same_robot(welded, locked, true, 6);
}

void urdf_from_file() {
  const std::string path = "robodyn_test_tree.urdf";
  std::ofstream(path) << urdf_tree();
  check_same_robot(urdf::load_string(urdf_tree()), urdf::load(path), true, 7);
  std::remove(path.c_str());
}

// A URDF whose trunk (moments 0, 0, 3e-6) is physical only with the plate welded to it, a bad
// hand on a joint and a bad antenna welded to the base; the finger b mimics a.
std::string cad_urdf() {
  const auto inertial = [](const std::string& m, const std::string& xx, const std::string& yy, const std::string& zz) {
    return "<inertial><mass value=\"" + m + "\"/><inertia ixx=\"" + xx + "\" iyy=\"" + yy + "\" izz=\"" + zz +
           "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
  };
  return R"(<robot name="cad"><link name="base"/>)"
         "<link name=\"antenna\">" + inertial("1e-9", "1e-8", "1e-8", "-1e-8") + "</link>"
         "<link name=\"trunk\">" + inertial("2", "0", "0", "3e-6") + "</link>"
         "<link name=\"plate\">" + inertial("1", "0.01", "0.01", "0.01") + "</link>"
         "<link name=\"hand\">" + inertial("1", "0.1", "0.1", "0.3") + "</link>"
         "<link name=\"a\">" + inertial("0.1", "1e-4", "1e-4", "1e-4") + "</link>"
         "<link name=\"b\">" + inertial("0.1", "1e-4", "1e-4", "1e-4") + "</link>"
         R"(<joint name="antenna_mount" type="fixed"><parent link="base"/><child link="antenna"/></joint>
            <joint name="yaw" type="continuous"><parent link="base"/><child link="trunk"/><axis xyz="0 0 1"/></joint>
            <joint name="plate_mount" type="fixed"><parent link="trunk"/><child link="plate"/><origin xyz="0 0 0.1"/></joint>
            <joint name="wrist" type="continuous"><parent link="trunk"/><child link="hand"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/></joint>
            <joint name="a" type="prismatic"><parent link="hand"/><child link="a"/><axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/><dynamics damping="0.5" friction="0.2"/></joint>
            <joint name="b" type="prismatic"><parent link="hand"/><child link="b"/><axis xyz="-1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/><dynamics damping="0.3" friction="0.1"/><mimic joint="a" multiplier="-2" offset="0.05"/></joint>
          </robot>)";
}

// Unphysical bodies load as written and are reported once per merged body; strict refuses them.
void urdf_load_warnings() {
  std::vector<urdf::LoadWarning> warnings;
  const Model model = urdf::load_string(cad_urdf(), {}, &warnings);
  CHECK(warnings.size() == 2);  // the trunk with its plate is physical
  if (warnings.size() != 2) return;
  const urdf::LoadWarning& base = warnings[0].on_base ? warnings[0] : warnings[1];
  const urdf::LoadWarning& hand = warnings[0].on_base ? warnings[1] : warnings[0];
  CHECK(base.on_base && base.name == "base" && base.links == std::vector<std::string>({"base", "antenna"}));
  CHECK(base.message.find("cannot affect the dynamics") != std::string::npos);
  CHECK(!hand.on_base && hand.name == "hand" && hand.kind == urdf::LoadWarning::Kind::Inertia);
  CHECK_NEAR(hand.size, 0.1, 1e-12);  // 0.3 - 0.1 - 0.1
  CHECK(hand.message.find("triangle") != std::string::npos);
  urdf::Options strict;
  strict.strict = true;
  CHECK_THROWS(urdf::load_string(cad_urdf(), strict), ModelError, "antenna");
  CHECK(model.body_names.size() == 4);
}

// <mimic>: b = -2 a + 0.05 through the coordinate map, its friction on a's coordinate.
void urdf_mimic_map() {
  const Model model = urdf::load_string(cad_urdf());
  CHECK(model.dof() == 3 && model.tree_dof() == 4);
  CHECK(model.coordinate_names == std::vector<std::string>({"yaw", "wrist", "a"}));
  MatrixXd T = MatrixXd::Zero(4, 3);
  T(0, 0) = T(1, 1) = T(2, 2) = 1.0;
  T(3, 2) = -2.0;
  CHECK_NEAR(model.T, T, 0.0);
  CHECK_NEAR(model.q0, Eigen::Vector4d(0.0, 0.0, 0.0, 0.05), 0.0);
  CHECK_NEAR(model.friction[2].viscous, 0.5 + 4.0 * 0.3, 1e-15);
  CHECK_NEAR(model.friction[2].coulomb_pos, 0.2 + 2.0 * 0.1, 1e-15);
  urdf::Options independent;
  independent.mimic = false;
  CHECK(urdf::load_string(cad_urdf(), independent).dof() == 4);
  CHECK_THROWS(urdf::load_string(replace(cad_urdf(), R"(<mimic joint="a")", R"(<mimic joint="b")")), ModelError,
               "cycle");
  CHECK(model.frames[model.end_effector].name == "a");  // no tool name: the first of the deepest leaves
}

}  // namespace

int main() {
  RUN(dh_standard_equals_modified);
  RUN(urdf_matches_hand_built);
  RUN(urdf_fixed_links_merged);
  RUN(urdf_chain_extraction);
  RUN(urdf_locked_joints);
  RUN(urdf_from_file);
  RUN(urdf_load_warnings);
  RUN(urdf_mimic_map);
  return exit_code();
}
