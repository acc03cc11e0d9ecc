// Test robots: seeded random trees, the planar 2R of docs/math.md §1.1, a URDF with fixed links and
// prismatic joints, and a DH arm.
#pragma once

#include <random>
#include <string>

#include <Eigen/Geometry>

#include <robodyn/robodyn.hpp>

namespace robodyn_test {

using namespace robodyn;
using Rng = std::mt19937;

constexpr double pi = 3.14159265358979323846;

inline double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

inline VectorXd random_vector(Rng& rng, int n, double scale = 1.0) {
  VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = uniform(rng, -scale, scale);
  return x;
}

inline MatrixXd random_matrix(Rng& rng, int rows, int cols, double scale = 1.0) {
  MatrixXd A(rows, cols);
  for (int j = 0; j < cols; ++j) A.col(j) = random_vector(rng, rows, scale);
  return A;
}

inline Vector3d random_vector3(Rng& rng, double scale = 1.0) { return random_vector(rng, 3, scale); }

inline Matrix3d random_rotation(Rng& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

inline Placement random_placement(Rng& rng) { return {random_rotation(rng), random_vector3(rng, 0.5)}; }

/// A physical rigid body: principal moments y+z, x+z, x+y from positive second moments
/// x, y, z (so the triangle inequalities hold), turned by a random rotation.
inline BodyInertia random_inertia(Rng& rng) {
  BodyInertia b;
  b.mass = uniform(rng, 0.5, 3.0);
  b.com = random_vector3(rng, 0.3);
  const Vector3d s(uniform(rng, 0.001, 0.05), uniform(rng, 0.001, 0.05), uniform(rng, 0.001, 0.05));
  const Matrix3d R = random_rotation(rng);
  b.inertia = R * Vector3d(s.y() + s.z(), s.x() + s.z(), s.x() + s.y()).asDiagonal() * R.transpose();
  return b;
}

/// A random tree of N bodies, mixed revolute and prismatic joints about random axes, random
/// joint and body placements and random physical inertias, plus a frame "tool" on a random
/// body. Serial: parent(i) = i - 1; branched: parent(i) drawn from 0..i-1 and the base.
inline Model random_tree(int N, bool branched, unsigned seed) {
  Rng rng(seed);
  Model model("base");
  model.set_gravity(random_vector3(rng, 10.0));
  for (int i = 0; i < N; ++i) {
    const int p = branched ? std::uniform_int_distribution<int>(-1, i - 1)(rng) : i - 1;
    const std::string parent = p < 0 ? "base" : "body" + std::to_string(p);
    const JointType type = uniform(rng, 0.0, 1.0) < 0.7 ? JointType::Revolute : JointType::Prismatic;
    model.add_body("body" + std::to_string(i), parent, "joint" + std::to_string(i), type, random_vector3(rng),
                   random_placement(rng), random_inertia(rng), {}, random_placement(rng));
  }
  const int carrier = std::uniform_int_distribution<int>(0, N - 1)(rng);
  model.add_frame("tool", "body" + std::to_string(carrier), random_placement(rng));
  return model;
}

/// A floating-base tree of N + 3 bodies: a free-flyer base, a spherical and a planar joint among
/// N revolute and prismatic ones, and a tool frame.
inline Model random_floating_tree(int N, unsigned seed) {
  Rng rng(seed);
  Model model("world");
  model.set_gravity(random_vector3(rng, 10.0));
  model.add_body("base_link", "world", "root", JointType::FreeFlyer, {}, random_placement(rng), random_inertia(rng));
  std::vector<std::string> names = {"base_link"};
  for (int i = 0; i < N + 2; ++i) {
    const std::string parent = names[std::uniform_int_distribution<int>(0, static_cast<int>(names.size()) - 1)(rng)];
    const JointType type = i == 0   ? JointType::Spherical
                           : i == 1 ? JointType::Planar
                           : uniform(rng, 0.0, 1.0) < 0.7 ? JointType::Revolute : JointType::Prismatic;
    names.push_back("body" + std::to_string(i));
    model.add_body(names.back(), parent, "joint" + std::to_string(i), type, random_vector3(rng),
                   random_placement(rng), random_inertia(rng), {}, random_placement(rng));
  }
  model.add_frame("tool", names.back(), random_placement(rng));
  return model;
}

/// Parameters of the planar 2R of docs/math.md §1.1: link lengths l, masses m, CoM distances d from
/// the joints, inertias I about the CoMs normal to the plane, gravity g0.
struct Planar2R {
  double l1, l2, m1, m2, d1, d2, I1, I2, g0;
};

inline Planar2R random_planar_2r(Rng& rng) {
  Planar2R p;
  p.l1 = uniform(rng, 0.2, 1.5);
  p.l2 = uniform(rng, 0.2, 1.5);
  p.m1 = uniform(rng, 0.5, 5.0);
  p.m2 = uniform(rng, 0.5, 5.0);
  p.d1 = uniform(rng, 0.1, 0.9) * p.l1;
  p.d2 = uniform(rng, 0.1, 0.9) * p.l2;
  p.I1 = uniform(rng, 0.5, 1.5) * p.m1 * p.l1 * p.l1 / 12.0;
  p.I2 = uniform(rng, 0.5, 1.5) * p.m2 * p.l2 * p.l2 / 12.0;
  p.g0 = uniform(rng, 1.0, 10.0);
  return p;
}

/// A rod-like body along x with inertia I about z through the CoM at (d, 0, 0).
inline BodyInertia planar_link(double m, double d, double I) {
  BodyInertia b;
  b.mass = m;
  b.com = Vector3d(d, 0.0, 0.0);
  b.inertia = Vector3d(0.1 * I, 0.9 * I, I).asDiagonal();
  return b;
}

/// The 2R in the vertical x-y plane, gravity along -y, joints about z, q = 0 along +x.
inline Model planar_2r(const Planar2R& p) {
  Model model("base");
  model.set_gravity(Vector3d(0.0, -p.g0, 0.0));
  const Vector3d z = Vector3d::UnitZ();
  model.add_body("link1", "base", "joint1", JointType::Revolute, z, Placement{}, planar_link(p.m1, p.d1, p.I1));
  const Placement elbow{Matrix3d::Identity(), p.l1 * Vector3d::UnitX()};
  model.add_body("link2", "link1", "joint2", JointType::Revolute, z, elbow, planar_link(p.m2, p.d2, p.I2));
  return model;
}

/// A tree with fixed links carrying mass, prismatic and revolute joints, rotated joint
/// origins and inertial frames, a non-unit axis, and two branches from the trunk.
inline const char* urdf_tree() {
  return R"(<?xml version="1.0"?>
<robot name="tree">
  <link name="world"/>
  <link name="pedestal">
    <inertial><origin xyz="0 0 0.2"/><mass value="4"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="world_to_pedestal" type="fixed">
    <parent link="world"/><child link="pedestal"/><origin xyz="0.1 0 0" rpy="0 0 0.3"/>
  </joint>
  <link name="slider">
    <inertial><origin xyz="0 0.05 0.1" rpy="0.2 0.1 0"/><mass value="2"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0.002" izz="0.025"/></inertial>
  </link>
  <joint name="lift" type="prismatic">
    <parent link="pedestal"/><child link="slider"/><origin xyz="0 0 0.4"/>
    <axis xyz="0 0 2"/><limit lower="-0.2" upper="0.3" effort="200" velocity="0.5"/>
  </joint>
  <link name="arm">
    <inertial><origin xyz="0.25 0 0" rpy="0.1 0.3 0.2"/><mass value="1.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="slider"/><child link="arm"/><origin xyz="0 0 0.2" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <link name="arm_sensor">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="arm_to_sensor" type="fixed">
    <parent link="arm"/><child link="arm_sensor"/><origin xyz="0.3 0 0.05" rpy="0 0.4 0"/>
  </joint>
  <link name="forearm">
    <inertial><origin xyz="0.2 0 0"/><mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="arm"/><child link="forearm"/><origin xyz="0.5 0 0"/><axis xyz="0 0.6 0.8"/>
  </joint>
  <link name="telescope">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="extend" type="prismatic">
    <parent link="forearm"/><child link="telescope"/><origin xyz="0.4 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="30" velocity="0.2"/>
  </joint>
  <link name="tool"/>
  <joint name="telescope_to_tool" type="fixed">
    <parent link="telescope"/><child link="tool"/><origin xyz="0.1 0 0"/>
  </joint>
  <link name="camera">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.4"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/></inertial>
  </link>
  <joint name="pan" type="revolute">
    <parent link="slider"/><child link="camera"/><origin xyz="0.1 0 0.3" rpy="0 0 -0.5"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="5" velocity="2"/>
  </joint>
</robot>
)";
}

/// Inertial parameters of a 3-link articulated arm, each in its link's standard DH frame.
inline BodyInertia dh_link(double mass, const Vector3d& com, const Vector3d& principal) {
  BodyInertia b;
  b.mass = mass;
  b.com = com;
  b.inertia = principal.asDiagonal();
  return b;
}

/// A 3-link articulated arm (revolute, revolute, prismatic) as a standard DH table.
inline std::vector<dh::Row> dh_arm_standard() {
  std::vector<dh::Row> rows(3);
  rows[0] = {0.1, pi / 2, 0.4, 0.0, JointType::Revolute,
             dh_link(3.0, Vector3d(-0.05, -0.2, 0.0), Vector3d(0.05, 0.02, 0.05)), {}};
  rows[1] = {0.5, 0.0, 0.1, 0.3, JointType::Revolute,
             dh_link(2.0, Vector3d(-0.25, 0.0, 0.02), Vector3d(0.004, 0.04, 0.04)), {}};
  rows[2] = {0.05, -pi / 2, 0.2, 0.0, JointType::Prismatic,
             dh_link(1.0, Vector3d(0.0, 0.0, -0.1), Vector3d(0.01, 0.01, 0.002)), {}};
  return rows;
}

}  // namespace robodyn_test
