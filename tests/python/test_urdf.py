"""The URDF loader: merged fixed links, joint types and limits, root/tip extraction and the
errors of bad files, checked against the URDF text itself and against Pinocchio."""

import math
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import robodyn as rd
from random_urdf import random_state

MOVING = ("revolute", "continuous", "prismatic")
RANDOM_TREES = [(4, 5, True), (9, 6, True), (17, 7, True), (30, 8, True), (12, 9, False)]


# ---- small URDFs written inline ----
def urdf(*elements):
    return '<?xml version="1.0"?><robot name="inline">' + "".join(elements) + "</robot>"


def link(name, mass="1", inertia=("0.1", "0.1", "0.1", "0", "0", "0")):
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    return (f'<link name="{name}"><inertial><mass value="{mass}"/><inertia ixx="{ixx}" iyy="{iyy}" '
            f'izz="{izz}" ixy="{ixy}" ixz="{ixz}" iyz="{iyz}"/></inertial></link>')


def limit(lower="-1", upper="1", velocity="1", effort="1"):
    return f'<limit lower="{lower}" upper="{upper}" velocity="{velocity}" effort="{effort}"/>'


def joint(name, kind, parent, child, axis="0 0 1", limits=limit(), xyz="0 0 0", rpy="0 0 0"):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>{limits}</joint>')


def weld(name, parent, child, xyz="0 0 0", rpy="0 0 0"):
    return joint(name, "fixed", parent, child, limits="", xyz=xyz, rpy=rpy)


def arm(kind="revolute", mass="1", inertia=("0.1", "0.1", "0.1", "0", "0", "0"), **joint_args):
    """base -> shoulder (moving) -> forearm: the smallest robot to break one thing in."""
    return urdf(link("base"), link("forearm", mass, inertia), joint("shoulder", kind, "base", "forearm", **joint_args))


# ---- reading the URDF text directly ----
class UrdfText:
    """The links and joints of a URDF text, read with ElementTree."""

    def __init__(self, xml):
        self.tree = ET.fromstring(xml)
        self.links = {e.get("name"): e for e in self.tree.findall("link")}
        self.joints = {e.get("name"): e for e in self.tree.findall("joint")}
        self.parent_joint = {e.find("child").get("link"): e for e in self.joints.values()}

    def path(self, link_name, root=None):
        """The joints from `root` (default: the URDF root) down to the link, base to tip."""
        joints = []
        while link_name != root and link_name in self.parent_joint:
            joints.append(self.parent_joint[link_name])
            link_name = joints[-1].find("parent").get("link")
        return joints[::-1]

    def moving_joints(self, tip, root=None):
        return [j.get("name") for j in self.path(tip, root) if j.get("type") in MOVING]

    def mass(self, link_name):
        mass = self.links[link_name].find("inertial/mass")
        return 0.0 if mass is None else float(mass.get("value"))

    def moving_mass(self):
        """Sum of the masses of the links that some moving joint carries."""
        return sum(self.mass(name) for name in self.links if self.moving_joints(name))

    def limits(self, joint_name):
        """(lower, upper, velocity, effort) as written; a continuous joint has an infinite range."""
        element = self.joints[joint_name]
        read = lambda key: float(element.find("limit").get(key))
        if element.get("type") == "continuous":
            return -math.inf, math.inf, read("velocity"), read("effort")
        return read("lower"), read("upper"), read("velocity"), read("effort")

    def chain(self, root, tip):
        """URDF text holding only the links on the path from root down to tip and the links
        welded to them by fixed joints (parts of their rigid bodies)."""
        joints = self.path(tip, root)
        keep = {root} | {j.find("child").get("link") for j in joints}
        welded = [j for j in self.joints.values() if j.get("type") == "fixed"]
        grown = True
        while grown:
            more = [j for j in welded if j.find("parent").get("link") in keep and j not in joints]
            grown = bool(more)
            joints += more
            keep |= {j.find("child").get("link") for j in more}
        tree = ET.fromstring(ET.tostring(self.tree))
        for element in tree.findall("link"):
            if element.get("name") not in keep:
                tree.remove(element)
        kept_joints = {j.get("name") for j in joints}
        for element in tree.findall("joint"):
            if element.get("name") not in kept_joints:
                tree.remove(element)
        return ET.tostring(tree, encoding="unicode")


@pytest.fixture(scope="module")
def panda_xml(panda_urdf):
    return panda_urdf.read_text()


@pytest.fixture(scope="module")
def ur5_xml(ur5_urdf):
    return ur5_urdf.read_text()


def compare_quantities(robot, pinocchio, seed, assert_close):
    """robodyn and Pinocchio agree on the dynamics and the end effector's kinematics."""
    rng = np.random.default_rng(seed)
    frame = robot.end_effector
    for _ in range(3):
        x = random_state(robot, rng)
        q, qd, qdd = x["q"], x["qd"], x["qdd"]
        expected = pinocchio.inverse_dynamics(q, qd, qdd)
        assert_close("urdf inverse_dynamics", robot.inverse_dynamics(q, qd, qdd), expected)
        assert_close("urdf mass_matrix", robot.mass_matrix(q), pinocchio.mass_matrix(q))
        assert_close("urdf gravity_torque", robot.gravity_torque(q), pinocchio.gravity_torque(q))
        assert_close("urdf potential_energy", robot.potential_energy(q), pinocchio.potential_energy(q))
        assert_close("urdf jacobian", robot.jacobian(q), pinocchio.jacobian(q, frame))
        assert_close("urdf frame_placement", robot.frame_placement(q), pinocchio.frame_placement(q, frame))


# ---- merged fixed links and masses ----
def test_fixed_links_merge_into_their_carrier(oracle, assert_close):
    xml = urdf(link("base", "7"), link("arm", "2"), link("bracket", "0.5"), link("forearm", "1.5"),
               link("tool", "0.25"),
               joint("shoulder", "revolute", "base", "arm", xyz="0 0 0.3"),
               weld("bracket_weld", "arm", "bracket", xyz="0.2 0.1 0", rpy="0.3 0 1.2"),
               joint("elbow", "prismatic", "bracket", "forearm", axis="1 0 0", xyz="0 0 0.1"),
               weld("tool_weld", "forearm", "tool", xyz="0.4 0 0", rpy="0 1.5 0"))
    robot = rd.Robot.from_urdf(xml)
    assert robot.joint_names == ["shoulder", "elbow"]
    np.testing.assert_allclose(robot.masses, [2.5, 1.75], rtol=1e-15)
    assert robot.total_mass == pytest.approx(4.25, rel=1e-15)
    assert {"bracket", "tool"} <= set(robot.frame_names)
    compare_quantities(robot, oracle.from_xml(xml, robot), 11, assert_close)


@pytest.mark.parametrize("case", RANDOM_TREES, ids=str)
def test_masses_of_random_tree(case, oracle, random_robot_urdf):
    xml = random_robot_urdf(*case)
    robot = rd.Robot.from_urdf(xml)
    pinocchio = oracle.from_xml(xml, robot)
    assert robot.total_mass == pytest.approx(UrdfText(xml).moving_mass(), rel=1e-12)
    assert robot.total_mass == pytest.approx(pinocchio.total_mass(), rel=1e-12)
    carried = [pinocchio.model.inertias[pinocchio.model.getJointId(j)].mass for j in robot.joint_names]
    np.testing.assert_allclose(robot.masses, carried, rtol=1e-12)


def test_masses_of_panda(panda_urdf, panda_fingers, panda_xml):
    robot = rd.Robot.from_urdf(panda_urdf, locked_joints=panda_fingers)
    text = UrdfText(panda_xml)
    assert robot.dof == 7
    assert robot.total_mass == pytest.approx(text.moving_mass(), rel=1e-12)
    # the hand and both (locked) fingers ride on link 7
    carried = ("panda_link7", "panda_link8", "panda_hand", "panda_leftfinger", "panda_rightfinger", "panda_hand_tcp")
    assert robot.masses[-1] == pytest.approx(sum(text.mass(name) for name in carried), rel=1e-12)


def test_base_welded_links_do_not_move(ur5_urdf, ur5_xml):
    # UR5's base_link is welded to the root link "world": part of the base, not of the robot's mass
    robot = rd.Robot.from_urdf(ur5_urdf)
    text = UrdfText(ur5_xml)
    assert text.mass("base_link") > 0.0
    total = sum(text.mass(name) for name in text.links)
    assert robot.total_mass == pytest.approx(total - text.mass("base_link"), rel=1e-12)


def test_every_link_is_a_frame(random_robot_urdf):
    xml = random_robot_urdf(10, 3, True)
    robot = rd.Robot.from_urdf(xml)
    assert sorted(robot.frame_names) == sorted(UrdfText(xml).links)
    assert robot.frame_names[0] == "base_link"


def test_path_and_text_load_the_same_robot(panda_urdf, panda_fingers, panda_xml):
    q = np.linspace(-1.0, 1.0, 7)
    from_path = rd.Robot.from_urdf(str(panda_urdf), locked_joints=panda_fingers)
    from_text = rd.Robot.from_urdf("\n  " + panda_xml, locked_joints=panda_fingers)
    assert from_path.joint_names == from_text.joint_names
    np.testing.assert_array_equal(from_path.mass_matrix(q), from_text.mass_matrix(q))


# ---- joint types and limits ----
def check_limits(robot, xml):
    text = UrdfText(xml)
    for k, name in enumerate(robot.joint_names):
        got = (robot.limits.lower[k], robot.limits.upper[k], robot.limits.velocity[k], robot.limits.effort[k])
        assert got == text.limits(name), name


@pytest.mark.parametrize("case", RANDOM_TREES, ids=str)
def test_limits_and_types_of_random_tree(case, random_robot_urdf):
    xml = random_robot_urdf(*case)
    robot = rd.Robot.from_urdf(xml)
    check_limits(robot, xml)
    joints = UrdfText(xml).joints
    written = [joints[name].get("type") for name in robot.joint_names]
    assert list(robot.joint_types) == ["prismatic" if t == "prismatic" else "revolute" for t in written]


def test_limits_of_real_robots(panda_urdf, panda_fingers, panda_xml, ur5_urdf, ur5_xml):
    check_limits(rd.Robot.from_urdf(panda_urdf, locked_joints=panda_fingers), panda_xml)
    check_limits(rd.Robot.from_urdf(ur5_urdf), ur5_xml)


def test_continuous_joint_has_infinite_range():
    spin = joint("spin", "continuous", "base", "arm", limits='<limit velocity="3" effort="40"/>')
    robot = rd.Robot.from_urdf(urdf(link("base"), link("arm"), spin))
    assert robot.joint_types[0] == "revolute"
    assert (robot.limits.lower[0], robot.limits.upper[0]) == (-math.inf, math.inf)
    assert (robot.limits.velocity[0], robot.limits.effort[0]) == (3.0, 40.0)


# ---- root / tip extraction ----
def check_chain(xml, root, tip, oracle, assert_close):
    # the extracted chain is the robot whose URDF holds only the root-tip path and its welded links
    robot = rd.Robot.from_urdf(xml, root=root, tip=tip)
    text = UrdfText(xml)
    assert robot.joint_names == text.moving_joints(tip, root)
    assert robot.end_effector == tip
    assert robot.frame_names[0] == root
    reference = text.chain(root, tip)
    assert robot.total_mass == pytest.approx(UrdfText(reference).moving_mass(), rel=1e-12)
    compare_quantities(robot, oracle.from_xml(reference, robot), robot.dof, assert_close)


PANDA_CHAINS = [("panda_link0", "panda_hand_tcp"), ("panda_link2", "panda_link5"), ("panda_link3", "panda_leftfinger")]


@pytest.mark.parametrize("root, tip", PANDA_CHAINS)
def test_panda_chain(panda_xml, root, tip, oracle, assert_close):
    check_chain(panda_xml, root, tip, oracle, assert_close)


def test_ur5_chain(ur5_xml, oracle, assert_close):
    check_chain(ur5_xml, "base_link", "tool0", oracle, assert_close)


def longest_chain(xml):
    """(root, tip): the tip has the most moving joints above it, the root is a third of the way down."""
    text = UrdfText(xml)
    tip = max(text.links, key=lambda name: len(text.moving_joints(name)))
    links = [j.find("parent").get("link") for j in text.path(tip)]
    return links[len(links) // 3], tip


@pytest.mark.parametrize("case", RANDOM_TREES, ids=str)
def test_random_tree_chain(case, oracle, assert_close, random_robot_urdf):
    xml = random_robot_urdf(*case)
    root, tip = longest_chain(xml)
    check_chain(xml, root, tip, oracle, assert_close)


# ---- errors ----
def naming(*words):
    """A regex matching a message that contains every word, in any order."""
    return "(?s)" + "".join(rf"(?=.*\b{re.escape(w)}\b)" for w in words)


TWO_PARENTS = urdf(link("base"), link("a"), link("b"), joint("j1", "revolute", "base", "a"),
                   joint("j2", "revolute", "base", "b"), joint("j3", "revolute", "a", "b"))

BAD_URDFS = {
    "malformed XML": (urdf(link("base"), '<link name="forearm">'), naming("malformed", "link")),
    "unknown joint type": (arm("screw"), naming("shoulder", "screw")),
    "planar joint about a zero axis": (arm("planar", axis="0 0 0"), naming("shoulder", "planar", "axis")),
    "negative mass": (arm(mass="-1"), naming("forearm", "mass")),
    "zero axis": (arm(axis="0 0 0"), naming("shoulder", "axis")),
    "lower above upper": (arm(limits=limit(lower="1", upper="-1")), naming("shoulder", "limits")),
    "link with two parents": (TWO_PARENTS, naming("b", "j2", "j3", "parent")),
}


@pytest.mark.parametrize("name", BAD_URDFS)
def test_bad_urdf(name):
    xml, message = BAD_URDFS[name]
    with pytest.raises(ValueError, match=message):
        rd.Robot.from_urdf(xml)


# bodies that load as written with a ModelWarning, and that strict=True refuses
UNPHYSICAL_URDFS = {
    "indefinite inertia": (arm(inertia=("-0.1", "0.1", "0.1", "0", "0", "0")), naming("forearm", "inertia")),
    "triangle inequality": (arm(inertia=("0.1", "0.1", "0.3", "0", "0", "0")), naming("forearm", "triangle")),
}


@pytest.mark.parametrize("name", UNPHYSICAL_URDFS)
def test_unphysical_urdf(name):
    xml, message = UNPHYSICAL_URDFS[name]
    with pytest.warns(rd.ModelWarning, match=message):
        rd.Robot.from_urdf(xml)
    with pytest.raises(ValueError, match=message):
        rd.Robot.from_urdf(xml, strict=True)


def test_non_symmetric_inertia():
    robot = rd.Robot()
    with pytest.raises(ValueError, match=naming("forearm", "symmetric")):
        robot.add_body("forearm", inertia=[[0.1, 0.05, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]], mass=1.0)


def test_missing_file(tmp_path):
    missing = tmp_path / "no_such_robot.urdf"
    for path in (missing, str(missing)):
        with pytest.raises(ValueError, match=re.escape(str(missing))):
            rd.Robot.from_urdf(path)


@pytest.mark.parametrize("option, value, name", [("root", "no_such_link", "no_such_link"),
                                                 ("tip", "no_such_link", "no_such_link"),
                                                 ("locked_joints", ("no_such_joint",), "no_such_joint")])
def test_unknown_names(panda_urdf, option, value, name):
    with pytest.raises(ValueError, match=naming(name, option)):
        rd.Robot.from_urdf(panda_urdf, **{option: value})


def test_tip_not_below_root(panda_urdf):
    with pytest.raises(ValueError, match=naming("panda_link2", "panda_link5")):
        rd.Robot.from_urdf(panda_urdf, root="panda_link5", tip="panda_link2")
