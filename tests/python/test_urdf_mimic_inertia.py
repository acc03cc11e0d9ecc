"""The URDF loader's inertia policy, <mimic> joints and defaults (issue 17, scope 1, 2 and 6).

- Inertias load as written; each merged rigid body that is not physical gives one ModelWarning
  (round-off is none), strict=True refuses per link, NaN and negative masses always raise, a
  massless link keeps its rotational inertia, a mass matrix that is not positive definite names q.
- <mimic> joints follow their masters through q_tree = T q + q0: against Pinocchio's mimic models
  (mimic=True) where it builds them, else against its tree model seen through T and q0 written by
  hand; chains, fixed masters, unknown masters, cycles and the friction of followers.
- Every layer (derivatives, Coriolis matrix, energies, simulation, elastic joints, rotor bodies,
  analysis, closed chains, pickling) sees the mapped model.
- The default end effector, closest-first name lists and file errors.
- A fuzz of random mimic graphs on random trees.
"""

import math
import os
import pickle
import re
import warnings

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st

import robodyn as rd
from conftest import PinocchioOracle, relative_error
from random_urdf import random_urdf
from test_closed_chains import FIVE_BAR, five_bar_robot, five_bar_urdf
from test_fuzz_urdf import fuzz
from test_pickle import assert_same_robot
from test_urdf import joint, limit, link, urdf, weld

TOL = 1e-10


# ---- URDF pieces ----
def mimic_joint(name, kind, parent, child, master, multiplier, offset, **joint_args):
    """A moving joint that follows `master`: q = multiplier q_master + offset."""
    tag = f'<mimic joint="{master}" multiplier="{multiplier!r}" offset="{offset!r}"/>'
    return joint(name, kind, parent, child, **joint_args).replace("</joint>", tag + "</joint>")


def with_dynamics(joint_xml, damping, friction):
    """The joint with <dynamics damping friction>."""
    return joint_xml.replace("</joint>", f'<dynamics damping="{damping!r}" friction="{friction!r}"/></joint>')


def inertial_link(name, mass, moments, xyz="0 0 0"):
    """A link whose <inertial> sits at `xyz` with the tensor (ixx, iyy, izz, ixy, ixz, iyz)."""
    ixx, iyy, izz, ixy, ixz, iyz = (repr(float(v)) for v in moments)
    return (f'<link name="{name}"><inertial><origin xyz="{xyz}"/><mass value="{float(mass)!r}"/><inertia ixx="{ixx}" '
            f'iyy="{iyy}" izz="{izz}" ixy="{ixy}" ixz="{ixz}" iyz="{iyz}"/></inertial></link>')


def massless(name):
    return f'<link name="{name}"/>'


def load(xml, **options):
    """The robot of `xml` and the messages of the ModelWarnings it gave."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = rd.Robot.from_urdf(xml, **options)
    return robot, [str(w.message) for w in caught if issubclass(w.category, rd.ModelWarning)]


def quoted(*names):
    """A regex that finds every name quoted in a message, in any order."""
    return "".join(f"(?=.*'{re.escape(n)}')" for n in names)


# ---- Pinocchio ----
def pinocchio_model(xml, mimic=False):
    """Pinocchio's model of `xml` without joint friction."""
    model = pin.buildModelFromXML(xml, mimic=mimic)
    model.damping[:] = 0.0
    model.friction[:] = 0.0
    return model


class Oracle(PinocchioOracle):
    """PinocchioOracle with a fresh Data for CRBA: Pinocchio 4.1's crba on a model with mimic
    joints adds the coupling terms to those of the Data's previous call."""

    def mass_matrix(self, q):
        self.data = self.model.createData()
        return super().mass_matrix(q)


def mimic_oracle(xml, robot):
    """Pinocchio's mimic model (mimic=True) at robot's coordinates."""
    return Oracle(pinocchio_model(xml, mimic=True), robot.joint_names, robot.gravity)


class MappedOracle:
    """Pinocchio's tree model seen through a coordinate map q_tree = T q + q0 of the tree joints
    `tree_names` (T and q0 written by hand, not read from robodyn)."""

    def __init__(self, xml, tree_names, T, q0, gravity):
        self.tree = Oracle(pinocchio_model(xml), tree_names, gravity)
        self.T, self.q0 = np.asarray(T, dtype=float), np.asarray(q0, dtype=float)

    def mass_matrix(self, q):
        return self.T.T @ self.tree.mass_matrix(self.T @ q + self.q0) @ self.T

    def gravity_torque(self, q):
        return self.T.T @ self.tree.gravity_torque(self.T @ q + self.q0)

    def nonlinear_effects(self, q, qd):
        return self.T.T @ self.tree.nonlinear_effects(self.T @ q + self.q0, self.T @ qd)

    def inverse_dynamics(self, q, qd, qdd):
        return self.T.T @ self.tree.inverse_dynamics(self.T @ q + self.q0, self.T @ qd, self.T @ qdd)

    def frame_placement(self, q, frame):
        return self.tree.frame_placement(self.T @ q + self.q0, frame)

    def jacobian(self, q, frame):
        return self.tree.jacobian(self.T @ q + self.q0, frame) @ self.T


def states(robot, count=3, seed=0):
    """Seeded (q, qd, qdd) within the position limits (|q| <= 1.5 where unlimited)."""
    rng = np.random.default_rng(seed)
    lower, upper = robot.limits.lower, robot.limits.upper
    lower, upper = np.where(np.isfinite(lower), lower, -1.5), np.where(np.isfinite(upper), upper, 1.5)
    return [(lower + (upper - lower) * rng.random(robot.dof), rng.normal(size=robot.dof), rng.normal(size=robot.dof))
            for _ in range(count)]


def assert_close(what, actual, expected, tol=TOL):
    err = relative_error(actual, expected)
    assert err <= tol, f"{what}: relative error {err:.2e} > {tol:.0e}\nactual   {actual}\nexpected {expected}"


def assert_dynamics(robot, oracle, frames=(), count=3):
    """M, g, tau, forward dynamics, and the Jacobians and placements of `frames`, at seeded states."""
    for q, qd, qdd in states(robot, count):
        M = oracle.mass_matrix(q)
        tau = oracle.inverse_dynamics(q, qd, qdd)
        assert_close("M", robot.mass_matrix(q), M)
        assert_close("g", robot.gravity_torque(q), oracle.gravity_torque(q))
        assert_close("tau", robot.inverse_dynamics(q, qd, qdd), tau)
        qdd_oracle = np.linalg.solve(M, tau - oracle.nonlinear_effects(q, qd))
        assert_close("qdd", robot.forward_dynamics(q, qd, tau), qdd_oracle)
        for frame in frames:
            assert_close(f"J {frame}", robot.jacobian(q, frame), oracle.jacobian(q, frame))
            assert_close(f"placement {frame}", robot.frame_placement(q, frame), oracle.frame_placement(q, frame))


def central_difference(f, x, h=1e-6):
    """df/dx by central differences: the columns of the Jacobian of f at x."""
    columns = []
    for k in range(len(x)):
        e = np.zeros(len(x))
        e[k] = h
        columns.append((np.asarray(f(x + e)) - np.asarray(f(x - e))) / (2.0 * h))
    return np.stack(columns, axis=-1)


# ==== 1. the inertia policy ====
TRUNK = (0.0, 0.0, 3e-6, 0.0, 0.0, 0.0)      # principal moments (0, 0, 3e-6): not physical alone
TRIANGLE = (0.1, 0.1, 0.3, 0.0, 0.0, 0.0)    # 0.1 + 0.1 < 0.3
INDEFINITE = (-3.5e-8, 1e-9, 1e-9, 0.0, 0.0, 0.0)
BOX = (0.05, 0.06, 0.07, 0.001, -0.002, 0.003)


def legged(trunk_alone=False):
    """base -> hip (revolute) -> the trunk, welded to a physical hip link (unless trunk_alone),
    -> knee (revolute) -> shin."""
    hip = [] if trunk_alone else [inertial_link("hip_link", 2.0, BOX, "0.02 0 0"),
                                  weld("trunk_to_hip", "trunk", "hip_link", xyz="0 0 -0.1")]
    parent = "trunk" if trunk_alone else "hip_link"
    return urdf(massless("base"), inertial_link("trunk", 1.0, TRUNK),
                joint("hip", "revolute", "base", "trunk", axis="0 1 0", xyz="0 0 0.5"), *hip,
                inertial_link("shin", 0.8, BOX, "0 0 -0.15"),
                joint("knee", "revolute", parent, "shin", axis="0 1 0", xyz="0 0.05 -0.2", rpy="0.1 0 0"))


def test_a_trunk_welded_to_a_physical_link_is_no_violation():
    """Moments (0, 0, 3e-6) merged with a physical link: no warning, and Pinocchio's M, g, tau."""
    xml = legged()
    robot, messages = load(xml, friction=False)
    assert messages == []
    assert_dynamics(robot, Oracle(pinocchio_model(xml), robot.joint_names, robot.gravity))


def test_the_trunk_alone_on_a_moving_joint_gives_one_warning():
    robot, messages = load(legged(trunk_alone=True))
    assert len(messages) == 1
    assert re.search(r"body 'trunk' \(links 'trunk'\).*triangle inequality.*off by 3e-06", messages[0])
    assert "strict=True" in messages[0] and "ModelWarning" in messages[0]  # how to refuse or silence it
    assert robot.dof == 2  # loaded as written


def test_strict_refuses_the_trunk_even_when_its_body_is_physical():
    """strict=True checks every <inertial> per link, as before: it names the trunk."""
    for xml in (legged(), legged(trunk_alone=True)):
        with pytest.raises(ValueError, match=r"'trunk'.*triangle inequality"):
            rd.Robot.from_urdf(xml, strict=True)


def test_two_bad_links_welded_into_one_bad_body_give_one_warning():
    """Links a and b, each unphysical, welded together: one warning naming the body and both links;
    a second bad body elsewhere gives its own."""
    xml = urdf(massless("base"), inertial_link("a", 1.0, TRIANGLE), joint("j1", "revolute", "base", "a"),
               inertial_link("b", 1.0, TRIANGLE), weld("a_to_b", "a", "b"),
               inertial_link("c", 1.0, TRIANGLE), joint("j2", "revolute", "b", "c", axis="1 0 0", xyz="0.3 0 0"))
    _, messages = load(xml)
    assert len(messages) == 2
    assert re.search(r"body 'a' \(links 'a', 'b'\).*triangle inequality", messages[0])
    assert re.search(r"body 'c' \(links 'c'\)", messages[1])


def antenna_robot(antenna=True):
    """A massless base with (optionally) a 1 ug antenna of indefinite inertia welded to it, and a
    two-joint arm."""
    parts = [inertial_link("antenna", 1e-9, INDEFINITE, "0.1 0 0.3"), weld("antenna_joint", "base", "antenna",
                                                                           xyz="0 0.2 0.4")] if antenna else []
    return urdf(massless("base"), *parts, inertial_link("upper", 1.2, BOX, "0 0 0.2"),
                joint("j1", "revolute", "base", "upper", axis="0 1 0", xyz="0 0 0.1"),
                inertial_link("lower", 0.7, BOX, "0.1 0 0"),
                joint("j2", "revolute", "upper", "lower", axis="1 0 0", xyz="0 0 0.4"))


def test_a_bad_body_welded_to_the_base_cannot_affect_the_dynamics():
    robot, messages = load(antenna_robot())
    assert len(messages) == 1
    assert re.search(r"fixed base 'base' \(links 'base', 'antenna'\).*not positive semi-definite", messages[0])
    assert "cannot affect the dynamics" in messages[0]
    without, no_messages = load(antenna_robot(antenna=False))
    assert no_messages == []
    for q, qd, qdd in states(robot):
        np.testing.assert_array_equal(robot.mass_matrix(q), without.mass_matrix(q))
        np.testing.assert_array_equal(robot.inverse_dynamics(q, qd, qdd), without.inverse_dynamics(q, qd, qdd))


@pytest.mark.parametrize("relative, warns", [(1e-14, False), (1e-9, True)])
def test_round_off_is_no_violation(relative, warns):
    """izz = (ixx + iyy)(1 + relative): 1e-14 is round-off (no warning), 1e-9 is a violation."""
    xml = urdf(massless("base"), inertial_link("a", 1.0, (0.1, 0.1, 0.2 * (1.0 + relative), 0, 0, 0)),
               joint("j1", "revolute", "base", "a"))
    _, messages = load(xml)
    assert len(messages) == int(warns)
    if warns:
        assert re.search(r"body 'a'.*triangle inequality", messages[0])


def test_round_off_is_relative_to_the_largest_moment_of_the_model():
    """A violation of 1e-8 of a small body's own moments, 2e-14 kg m^2, is round-off beside a body
    with moments ~1 (no warning); the small body alone is a violation."""
    small = inertial_link("small", 1e-3, (1e-6, 1e-6, 2e-6 * (1.0 + 1e-8), 0, 0, 0))
    alone = urdf(massless("base"), small, joint("j1", "revolute", "base", "small"))
    beside = urdf(massless("base"), small, joint("j1", "revolute", "base", "small"),
                  inertial_link("big", 10.0, (1.0, 1.2, 1.4, 0, 0, 0)), joint("j2", "revolute", "small", "big"))
    assert len(load(alone)[1]) == 1
    assert load(beside)[1] == []


BAD_VALUES = {
    "NaN inertia": inertial_link("gadget", 1.0, (0.1, 0.1, 0.1, 0, 0, 0)).replace('ixx="0.1"', 'ixx="nan"'),
    "infinite inertia": inertial_link("gadget", 1.0, (0.1, 0.1, 0.1, 0, 0, 0)).replace('iyy="0.1"', 'iyy="inf"'),
    "NaN mass": inertial_link("gadget", 1.0, BOX).replace('value="1.0"', 'value="nan"'),
    "negative mass": inertial_link("gadget", -1.0, BOX),
}


@pytest.mark.parametrize("strict", [False, True])
@pytest.mark.parametrize("name", BAD_VALUES)
@pytest.mark.parametrize("welded", [False, True])
def test_nan_and_negative_mass_always_raise(name, strict, welded):
    """On a moving link and on a link welded to a heavier one (the merged mass would be positive),
    naming the link."""
    xml = urdf(link("base"), inertial_link("b", 5.0, BOX), joint("j0", "revolute", "base", "b"), BAD_VALUES[name],
               weld("w", "b", "gadget") if welded else joint("j1", "revolute", "base", "gadget"))
    with pytest.raises(ValueError, match="gadget"):
        rd.Robot.from_urdf(xml, strict=strict)


def foot_robot(foot_inertia=True, moving=False):
    """A shin carrying a massless foot with rotational inertia (Bolt's foot), welded or on a joint."""
    foot = ('<link name="foot"><inertial><mass value="0"/><inertia ixx="0.004" iyy="0.006" izz="0.003" ixy="0.001" '
            'ixz="0" iyz="0.0005"/></inertial></link>') if foot_inertia else massless("foot")
    carry = (joint("ankle", "revolute", "shin", "foot", axis="0 1 0", xyz="0 0 -0.3") if moving
             else weld("ankle", "shin", "foot", xyz="0 0 -0.3", rpy="0.3 0 0.2"))
    return urdf(link("base"), inertial_link("thigh", 1.0, BOX, "0 0 -0.1"),
                joint("hip", "revolute", "base", "thigh", axis="1 0 0"),
                inertial_link("shin", 0.5, BOX, "0 0 -0.1"),
                joint("knee", "revolute", "thigh", "shin", axis="0 1 0", xyz="0 0 -0.3"), foot, carry)


@pytest.mark.parametrize("moving", [False, True], ids=["welded", "moving"])
def test_a_massless_link_keeps_its_rotational_inertia(moving):
    xml = foot_robot(moving=moving)
    robot, messages = load(xml, friction=False)
    assert messages == []
    assert_dynamics(robot, Oracle(pinocchio_model(xml), robot.joint_names, robot.gravity))
    # and it matters: without the foot's inertia M differs (so the comparison above can fail)
    without = rd.Robot.from_urdf(foot_robot(foot_inertia=False, moving=moving), friction=False)
    q = states(without)[0][0]
    assert relative_error(robot.mass_matrix(q), without.mass_matrix(q)) > 1e-3


def parse_q(message):
    """The q = [...] of an error message, as floats."""
    found = re.search(r"q = \[([^\]]*)\]", message)
    assert found, f"no 'q = [...]' in {message!r}"
    return [float(v) for v in found.group(1).split(",")]


MASSLESS_TIP = urdf(link("base"), inertial_link("a", 1.0, BOX), joint("j1", "revolute", "base", "a", axis="0 1 0"),
                    massless("b"), joint("j2", "revolute", "a", "b", xyz="0 0 0.3"))
MASSLESS_MIMIC = urdf(link("base"), massless("a"), joint("j1", "revolute", "base", "a", axis="0 1 0"),
                      massless("b"), mimic_joint("j2", "revolute", "a", "b", "j1", 1.5, 0.1, xyz="0.3 0 0.1"),
                      inertial_link("c", 1.0, BOX), joint("j3", "revolute", "base", "c"))


@pytest.mark.parametrize("xml, methods", [(MASSLESS_TIP, ("auto", "aba", "cholesky")),
                                          (MASSLESS_MIMIC, ("auto", "cholesky"))], ids=["tree", "mimic"])
def test_a_mass_matrix_that_is_not_positive_definite_names_q(xml, methods):
    """A massless moving subtree: forward dynamics (single, batch, derivatives) raises naming q,
    the robot's coordinates (not the tree's)."""
    robot = rd.Robot.from_urdf(xml)
    q = np.array([0.25, 1.0 / 3.0])
    zero = np.zeros(2)
    calls = [lambda m=m: robot.forward_dynamics(q, zero, zero, method=m) for m in methods]
    calls += [lambda: robot.forward_dynamics(np.array([q, q]), np.zeros((2, 2)), np.zeros((2, 2))),
              lambda: robot.forward_dynamics_derivatives(q, zero, zero)]
    for call in calls:
        with pytest.raises(ValueError, match="not positive") as error:
            call()
        assert parse_q(str(error.value)) == q.tolist()


# ==== 2. mimic joints ====
def mimic_arm(*extra, elbow=(-2.0, 0.3)):
    """shoulder (y) -> elbow (x, follows the shoulder: q = -2 q_shoulder + 0.3) -> wrist (z) -> a
    welded tool; `extra` elements are appended."""
    multiplier, offset = elbow
    return urdf(
        link("base"), inertial_link("upper", 1.5, BOX, "0.05 0 0.1"),
        joint("shoulder", "revolute", "base", "upper", axis="0 1 0", xyz="0 0 0.2",
              limits=limit("-2", "2.5", "3", "40")),
        inertial_link("forearm", 0.7, (0.01, 0.02, 0.015, 0, 0.001, 0), "0.1 0.02 0"),
        mimic_joint("elbow", "revolute", "upper", "forearm", "shoulder", multiplier, offset, axis="1 0 0",
                    xyz="0.3 0 0.1", rpy="0.1 0.2 0.3", limits=limit("-3", "3", "5", "50")),
        inertial_link("wrist_link", 0.4, BOX, "0 0 0.05"),
        joint("wrist", "revolute", "forearm", "wrist_link", axis="0 0 1", xyz="0 0.2 0",
              limits=limit("-1.5", "1.5", "2", "10")),
        inertial_link("flange", 0.1, (1e-3, 1e-3, 1e-3, 0, 0, 0)),
        weld("flange_weld", "wrist_link", "flange", xyz="0.1 0 0.05"),
        *extra)


MIMIC_ARM = mimic_arm()
ARM_T = np.array([[1.0, 0.0], [-2.0, 0.0], [0.0, 1.0]])
ARM_Q0 = np.array([0.0, 0.3, 0.0])


def test_revolute_follower_is_pinocchios_mimic_model():
    robot = rd.Robot.from_urdf(MIMIC_ARM, friction=False)
    model = pinocchio_model(MIMIC_ARM, mimic=True)
    assert robot.dof == model.nv == 2
    independent = [name for name, j in zip(model.names[1:], model.joints[1:]) if j.nv == 1]
    assert robot.joint_names == independent == ["shoulder", "wrist"]
    assert robot.tree_joint_names == ["shoulder", "elbow", "wrist"]
    T, q0 = robot.coordinate_map
    np.testing.assert_array_equal(T, ARM_T)
    np.testing.assert_array_equal(q0, ARM_Q0)
    assert_dynamics(robot, mimic_oracle(MIMIC_ARM, robot), frames=("forearm", "wrist_link", "flange"))


def test_coordinates_take_the_masters_limits():
    robot = rd.Robot.from_urdf(MIMIC_ARM)
    limits = robot.limits
    np.testing.assert_array_equal(limits.lower, [-2.0, -1.5])
    np.testing.assert_array_equal(limits.upper, [2.5, 1.5])
    np.testing.assert_array_equal(limits.velocity, [3.0, 2.0])
    np.testing.assert_array_equal(limits.effort, [40.0, 10.0])


def test_mimic_false_keeps_every_joint_independent():
    robot = rd.Robot.from_urdf(MIMIC_ARM, friction=False, mimic=False)
    assert robot.dof == 3 and robot.joint_names == ["shoulder", "elbow", "wrist"]
    np.testing.assert_array_equal(robot.coordinate_map[0], np.eye(3))
    assert_dynamics(robot, Oracle(pinocchio_model(MIMIC_ARM), robot.joint_names, robot.gravity),
                    frames=("forearm", "flange"))


def gripper(offset=0.002):
    """An arm joint and a palm with two prismatic fingers, the right one following the left
    (axis -y, multiplier 1, as the Panda's)."""
    return urdf(
        link("base"), inertial_link("palm", 0.6, BOX, "0 0 0.05"),
        joint("arm", "revolute", "base", "palm", axis="0 0 1", xyz="0 0 0.3", rpy="0.4 0 0"),
        inertial_link("left_finger", 0.05, (1e-5, 2e-5, 1.5e-5, 0, 0, 0), "0 0.01 0.02"),
        joint("left_slide", "prismatic", "palm", "left_finger", axis="0 1 0", xyz="0 0 0.1",
              limits=limit("0", "0.04", "0.2", "20")),
        inertial_link("right_finger", 0.05, (1e-5, 2e-5, 1.5e-5, 0, 0, 0), "0 -0.01 0.02"),
        mimic_joint("right_slide", "prismatic", "palm", "right_finger", "left_slide", 1.0, offset, axis="0 -1 0",
                    xyz="0 0 0.1", limits=limit("0", "0.04", "0.2", "20")))


def test_prismatic_gripper_pair_is_pinocchios_mimic_model():
    xml = gripper()
    robot = rd.Robot.from_urdf(xml, friction=False, gravity=(1.0, -4.0, -8.0))
    assert robot.dof == 2 and robot.joint_names == ["arm", "left_slide"]
    assert robot.joint_types == ["revolute", "prismatic"]
    T, q0 = robot.coordinate_map
    np.testing.assert_array_equal(T, [[1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])
    np.testing.assert_array_equal(q0, [0.0, 0.0, 0.002])
    assert_dynamics(robot, mimic_oracle(xml, robot), frames=("left_finger", "right_finger"))


CHAIN = urdf(
    link("base"), inertial_link("l1", 1.0, BOX, "0.1 0 0"), joint("a", "revolute", "base", "l1", axis="0 1 0"),
    inertial_link("l2", 0.8, BOX, "0.1 0 0"),
    mimic_joint("b", "revolute", "l1", "l2", "a", 1.5, 0.1, axis="1 0 0", xyz="0.3 0 0.1"),
    inertial_link("l3", 0.6, BOX, "0 0.1 0"),
    mimic_joint("c", "prismatic", "l2", "l3", "b", -0.5, 0.2, axis="0 0 1", xyz="0 0.2 0"),
    inertial_link("l4", 0.3, BOX), joint("d", "revolute", "l3", "l4", axis="0 1 0", xyz="0 0 0.2"))


def test_a_chain_of_mimics_composes_multipliers_and_offsets():
    """c follows b follows a: q_c = -0.5 (1.5 q_a + 0.1) + 0.2 (exactly as composed); Pinocchio
    cannot chain mimics, so its tree model through this T and q0 is the oracle."""
    robot = rd.Robot.from_urdf(CHAIN, friction=False)
    assert robot.dof == 2 and robot.joint_names == ["a", "d"]
    T, q0 = robot.coordinate_map
    T_hand = np.array([[1.0, 0.0], [1.5, 0.0], [-0.5 * 1.5, 0.0], [0.0, 1.0]])
    q0_hand = np.array([0.0, 0.1, -0.5 * 0.1 + 0.2, 0.0])
    np.testing.assert_array_equal(T, T_hand)
    np.testing.assert_array_equal(q0, q0_hand)
    assert robot.joint_types == ["prismatic", "revolute"]  # coordinate 0 moves the prismatic c
    oracle = MappedOracle(CHAIN, ["a", "b", "c", "d"], T_hand, q0_hand, robot.gravity)
    assert_dynamics(robot, oracle, frames=("l3", "l4"))


def fixed_follower(angle):
    """MIMIC_ARM with the shoulder fixed (at 0) and the elbow a fixed joint turned by `angle` about
    its axis (its origin's rpy is (0.1, 0.2, 0.3), its axis x: R = R(rpy) Rx(angle), written back
    as rpy)."""
    xml = MIMIC_ARM.replace('<joint name="shoulder" type="revolute">', '<joint name="shoulder" type="fixed">')
    R = pin.rpy.rpyToMatrix(0.1, 0.2, 0.3) @ pin.rpy.rpyToMatrix(angle, 0.0, 0.0)
    rpy = " ".join(repr(float(v)) for v in pin.rpy.matrixToRpy(R))
    return xml.replace('<joint name="elbow" type="revolute">', '<joint name="elbow" type="fixed">').replace(
        'rpy="0.1 0.2 0.3"', f'rpy="{rpy}"')


@pytest.mark.parametrize("options, by_hand", [
    ({"locked_joints": ["shoulder"]}, {}),
    ({"root": "upper"}, {"root": "upper"}),
], ids=["locked", "outside-root"])
def test_a_fixed_master_fixes_its_follower_at_the_offset(options, by_hand):
    """The shoulder locked (at 0), or above root: the elbow stays at -2 * 0 + 0.3, like a URDF whose
    elbow is a fixed joint turned by 0.3 about its axis."""
    robot = rd.Robot.from_urdf(MIMIC_ARM, friction=False, **options)
    hand = rd.Robot.from_urdf(fixed_follower(0.3), friction=False, **by_hand)
    assert robot.joint_names == hand.joint_names == ["wrist"]
    T, q0 = robot.coordinate_map
    np.testing.assert_array_equal(T, [[0.0], [1.0]])  # a zero row for the elbow
    np.testing.assert_array_equal(q0, [0.3, 0.0])
    oracle = Oracle(pinocchio_model(fixed_follower(0.3)), hand.joint_names, hand.gravity)
    if "root" in options:  # Pinocchio has no root=: compare with robodyn's own extraction of the hand-written file
        oracle = hand
    assert_dynamics(robot, oracle, frames=("wrist_link", "flange"))


def test_a_master_outside_the_tip_fixes_its_follower():
    """The master on another branch than tip's: the follower stays at its offset."""
    xml = mimic_arm(inertial_link("side", 0.5, BOX), joint("side_joint", "revolute", "base", "side", xyz="0 0.3 0"),
                    inertial_link("side_tip", 0.2, BOX),
                    mimic_joint("side_follower", "revolute", "side", "side_tip", "shoulder", 3.0, -0.4, axis="1 0 0",
                                xyz="0 0 0.2"),
                    inertial_link("side_end", 0.2, BOX), joint("side_end_joint", "revolute", "side_tip", "side_end"))
    robot = rd.Robot.from_urdf(xml, tip="side_end", friction=False)
    assert robot.joint_names == ["side_joint", "side_end_joint"]
    T, q0 = robot.coordinate_map
    np.testing.assert_array_equal(T, [[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])
    np.testing.assert_array_equal(q0, [0.0, -0.4, 0.0])


@pytest.mark.parametrize("options", [{"locked_joints": ["b"]}, {"root": "l2"}], ids=["locked", "outside-root"])
def test_a_fixed_master_in_the_middle_of_a_chain_fixes_its_followers(options):
    """c follows b, b follows a; with b locked (at 0), or above root, c is fixed at -0.5 * 0 + 0.2
    (the value the docstring promises: multiplier * 0 + offset), not moved by a through b."""
    robot = rd.Robot.from_urdf(CHAIN, friction=False, **options)
    T, q0 = robot.coordinate_map
    c = robot.tree_joint_names.index("c")
    np.testing.assert_array_equal(T[c], np.zeros(robot.dof))
    assert q0[c] == 0.2


def test_unknown_master_warns_and_strict_refuses():
    xml = MIMIC_ARM.replace('<mimic joint="shoulder"', '<mimic joint="shouldr"')
    robot, messages = load(xml, friction=False)
    assert len(messages) == 1
    assert re.search(r"joint 'elbow' mimics joint 'shouldr'.*valid joints: 'shoulder',", messages[0])
    assert "'elbow' stays independent" in messages[0]
    assert robot.dof == 3 and robot.joint_names == ["shoulder", "elbow", "wrist"]
    assert_dynamics(robot, Oracle(pinocchio_model(xml), robot.joint_names, robot.gravity), count=1)
    with pytest.raises(ValueError, match=quoted("elbow", "shouldr")):
        rd.Robot.from_urdf(xml, strict=True)


CYCLES = {
    "self": ({"elbow": "elbow"}, ["elbow"]),
    "two": ({"elbow": "wrist", "wrist": "elbow"}, ["elbow", "wrist"]),
    "three": ({"shoulder": "wrist", "elbow": "shoulder", "wrist": "elbow"}, ["shoulder", "elbow", "wrist"]),
}


def with_mimics(masters):
    """MIMIC_ARM's three joints with <mimic> tags {follower: master} (multiplier 2, offset 0)."""
    xml = MIMIC_ARM.replace('<mimic joint="shoulder" multiplier="-2.0" offset="0.3"/>', "")
    for follower, master in masters.items():
        start = xml.index(f'<joint name="{follower}"')
        end = xml.index("</joint>", start)
        xml = xml[:end] + f'<mimic joint="{master}" multiplier="2" offset="0"/>' + xml[end:]
    return xml


@pytest.mark.parametrize("name", CYCLES)
def test_a_cycle_of_mimics_is_refused_naming_its_joints(name):
    masters, cycle = CYCLES[name]
    xml = with_mimics(masters)
    with pytest.raises(ValueError, match="cycle") as error:
        rd.Robot.from_urdf(xml)
    assert re.search(quoted(*cycle), str(error.value))
    assert rd.Robot.from_urdf(xml, mimic=False).dof == 3  # independent joints need no resolution


def test_a_mimic_of_a_fixed_joint_is_refused():
    xml = with_mimics({"wrist": "flange_weld"})
    with pytest.raises(ValueError, match=quoted("wrist", "flange_weld")):
        rd.Robot.from_urdf(xml)


def test_friction_of_a_follower_acts_on_its_master():
    """Follower damping d, friction f, multiplier m: the master's coordinate gets own + m^2 d and
    own + |m| f; inverse dynamics is T^T (tau_tree + tau_f,tree(T qd)) by hand."""
    d_s, f_s, d_e, f_e, d_w = 0.2, 0.1, 0.05, 0.03, 0.4
    xml = MIMIC_ARM
    for name, (d, f) in {"shoulder": (d_s, f_s), "elbow": (d_e, f_e), "wrist": (d_w, 0.0)}.items():
        start = xml.index(f'<joint name="{name}"')
        end = xml.index("</joint>", start) + len("</joint>")
        xml = xml[:start] + with_dynamics(xml[start:end], d, f) + xml[end:]
    robot = rd.Robot.from_urdf(xml)
    m = -2.0
    np.testing.assert_allclose(robot.friction.viscous, [d_s + m * m * d_e, d_w], rtol=1e-15)
    np.testing.assert_allclose(robot.friction.coulomb, [f_s + abs(m) * f_e, 0.0], rtol=1e-15)
    tree = Oracle(pinocchio_model(xml), ["shoulder", "elbow", "wrist"], robot.gravity)
    damping, coulomb = np.array([d_s, d_e, d_w]), np.array([f_s, f_e, 0.0])
    for q, qd, qdd in states(robot):
        qt, qdt = ARM_T @ q + ARM_Q0, ARM_T @ qd
        tau_f = damping * qdt + coulomb * np.sign(qdt)
        expected = ARM_T.T @ (tree.inverse_dynamics(qt, qdt, ARM_T @ qdd) + tau_f)
        assert_close("tau with friction", robot.inverse_dynamics(q, qd, qdd), expected)
    # friction=False leaves the file's friction out
    assert np.all(rd.Robot.from_urdf(xml, friction=False).friction.viscous == 0.0)


# ==== 3. every layer sees the mapped model ====
@pytest.fixture(scope="module", params=["panda", "arm"])
def mapped(request, panda_urdf):
    """(robot with a mimic map, the same file with mimic=False): the Panda with its fingers free
    (the second follows the first) and MIMIC_ARM."""
    source = panda_urdf if request.param == "panda" else MIMIC_ARM
    robot = rd.Robot.from_urdf(source, friction=False)
    assert robot._model.has_coordinate_map
    return robot, rd.Robot.from_urdf(source, friction=False, mimic=False)


def test_the_mapped_model_is_the_tree_through_the_map(mapped):
    """c, energies and placements of the mapped robot are the mimic=False tree's at q_tree = T q + q0."""
    robot, tree = mapped
    T, q0 = robot.coordinate_map
    assert robot.dof == T.shape[1] == tree.dof - 1
    for q, qd, _ in states(robot):
        qt, qdt = T @ q + q0, T @ qd
        assert_close("c", robot.coriolis(q, qd), T.T @ tree.coriolis(qt, qdt))
        assert_close("T", robot.kinetic_energy(q, qd), tree.kinetic_energy(qt, qdt))
        assert_close("T = qd M qd / 2", robot.kinetic_energy(q, qd), 0.5 * qd @ robot.mass_matrix(q) @ qd)
        assert_close("U", robot.potential_energy(q), tree.potential_energy(qt))
        assert_close("dU/dq = g", central_difference(robot.potential_energy, q), robot.gravity_torque(q), 1e-8)
        assert_close("placement", robot.frame_placement(q), tree.frame_placement(qt, robot.end_effector))
        assert_close("J", robot.jacobian(q), tree.jacobian(qt, robot.end_effector) @ T)


def test_derivatives_are_central_differences(mapped):
    robot, _ = mapped
    for q, qd, qdd in states(robot, 2):
        dtau_dq, dtau_dqd = robot.inverse_dynamics_derivatives(q, qd, qdd)
        assert_close("dtau/dq", dtau_dq, central_difference(lambda x: robot.inverse_dynamics(x, qd, qdd), q), 1e-6)
        assert_close("dtau/dqd", dtau_dqd, central_difference(lambda x: robot.inverse_dynamics(q, x, qdd), qd), 1e-6)
        tau = robot.inverse_dynamics(q, qd, qdd)
        dqdd_dq, dqdd_dqd, dqdd_dtau = robot.forward_dynamics_derivatives(q, qd, tau)
        assert_close("dqdd/dq", dqdd_dq, central_difference(lambda x: robot.forward_dynamics(x, qd, tau), q), 1e-6)
        assert_close("dqdd/dqd", dqdd_dqd, central_difference(lambda x: robot.forward_dynamics(q, x, tau), qd), 1e-6)
        assert_close("dqdd/dtau", dqdd_dtau, np.linalg.inv(robot.mass_matrix(q)), 1e-12)
        A, B = robot.linearize(q, qd, qdd)
        N = robot.dof
        np.testing.assert_array_equal(A[:N], np.hstack([np.zeros((N, N)), np.eye(N)]))
        assert_close("A q", A[N:, :N], central_difference(lambda x: robot.forward_dynamics(x, qd, tau), q), 1e-6)
        assert_close("A qd", A[N:, N:], central_difference(lambda x: robot.forward_dynamics(q, x, tau), qd), 1e-6)
        assert_close("B", B[N:], np.linalg.inv(robot.mass_matrix(q)), 1e-12)


def test_coriolis_matrix_gives_a_skew_symmetric_mdot_minus_2s(mapped):
    robot, _ = mapped
    for q, qd, _ in states(robot, 2):
        S = robot.coriolis_matrix(q, qd)
        assert_close("S qd", S @ qd, robot.coriolis(q, qd), 1e-12)
        Mdot = (robot.mass_matrix(q + 1e-6 * qd) - robot.mass_matrix(q - 1e-6 * qd)) / 2e-6
        assert_close("Mdot", robot.mass_matrix_derivative(q, qd), Mdot, 1e-7)
        skew = Mdot - 2.0 * S
        assert np.abs(skew + skew.T).max() <= 1e-7 * np.abs(Mdot).max()


def test_simulation_without_control_conserves_energy(mapped):
    robot, _ = mapped
    q, qd, _ = states(robot, 1, seed=3)[0]
    result = rd.simulate(robot, np.concatenate([q, qd]), t_final=0.5, method="rk45", rtol=1e-10, atol=1e-12,
                         t_eval=np.linspace(0.0, 0.5, 11))
    assert result.stats.success
    N = robot.dof
    assert np.ptp(result.x[:, :N], axis=0).max() > 0.01  # it moves
    energy = robot.kinetic_energy(result.x[:, :N], result.x[:, N:]) + robot.potential_energy(result.x[:, :N])
    np.testing.assert_allclose(result.energy, energy, rtol=1e-12)
    assert np.abs(result.energy - result.energy[0]).max() <= 1e-8 * (1.0 + abs(result.energy[0]))


# ---- elastic joints and rotor bodies on the mimic arm, against Pinocchio with the rotors as links ----
GEAR = np.array([50.0, -30.0])
ROTOR_INERTIA = np.array([2e-4, 1e-4])   # I_m, before the gears
ROTOR_MASS = np.array([0.3, 0.2])
STIFFNESS, MOTOR_DAMPING = np.array([300.0, 150.0]), np.array([0.5, 0.2])


def rotor_links():
    """The arm's two motors as links spinning about the joints they drive (shoulder: on the base
    at the shoulder's frame, axis y; wrist: on the forearm at the wrist's frame, axis z), centred
    there, spin inertia I_m and transverse I_m / 2 (with_rotor_bodies' default)."""
    (a, b), (ta, tb) = ROTOR_INERTIA, ROTOR_INERTIA / 2.0
    return (inertial_link("shoulder_rotor_link", ROTOR_MASS[0], (ta, a, ta, 0, 0, 0)),
            joint("shoulder_rotor", "continuous", "base", "shoulder_rotor_link", axis="0 1 0", xyz="0 0 0.2",
                  limits=""),
            inertial_link("wrist_rotor_link", ROTOR_MASS[1], (tb, tb, b, 0, 0, 0)),
            joint("wrist_rotor", "continuous", "forearm", "wrist_rotor_link", axis="0 0 1", xyz="0 0.2 0", limits=""))


ROTOR_TREE = ["shoulder", "elbow", "wrist", "shoulder_rotor", "wrist_rotor"]


def rotor_oracle(robot, rotor_rows):
    """Pinocchio's tree of the arm and its rotor links through [q_tree; phi] = P x + p0, where
    x are the robot's coordinates and phi (the rotor angles) = rotor_rows x."""
    P = np.vstack([np.hstack([ARM_T, np.zeros((3, rotor_rows.shape[1] - 2))]), rotor_rows])
    return MappedOracle(mimic_arm(*rotor_links()), ROTOR_TREE, P, np.concatenate([ARM_Q0, [0, 0]]), robot.gravity)


def test_rotor_bodies_on_a_mimic_robot():
    """with_rotor_bodies: rotor j turns n_j q_j at the master joint of coordinate j."""
    arm = rd.Robot.from_urdf(MIMIC_ARM, friction=False)
    exact = rd.with_rotor_bodies(arm, ROTOR_INERTIA, GEAR, rotor_mass=ROTOR_MASS)
    assert exact.dof == 2 and exact.joint_names == arm.joint_names
    assert_dynamics(exact, rotor_oracle(exact, np.diag(GEAR)))


def elastic_state(seed):
    rng = np.random.default_rng(seed)
    return np.concatenate([rng.uniform(-1.0, 1.0, 4), rng.normal(size=4)]), rng.normal(size=2)


@pytest.mark.parametrize("kind", ["reduced", "complete"])
def test_elastic_joints_on_a_mimic_robot(kind):
    """dof, names and limits; the dynamics at a state against an independent computation: the
    reduced model blockdiag(M(q), B) from the rigid robot, the complete one from Pinocchio's tree
    with rotor links (with mass) turning n theta."""
    arm = rd.Robot.from_urdf(MIMIC_ARM, friction=False)
    B = ROTOR_INERTIA * GEAR**2
    options = {"gear_ratio": GEAR, "rotor_mass": ROTOR_MASS} if kind == "complete" else {}
    elastic = rd.ElasticJointRobot(arm, STIFFNESS, B, damping=MOTOR_DAMPING, model=kind, **options)
    assert elastic.dof == 2 and elastic.model.dof == 4
    assert elastic.model.joint_names == ["shoulder", "wrist", "shoulder_motor", "wrist_motor"]
    np.testing.assert_array_equal(elastic.model.limits.upper[:2], arm.limits.upper)
    for seed in range(2):
        x, tau = elastic_state(seed)
        q, theta, qd, thetad = np.split(x, 4)
        spring = STIFFNESS * (q - theta) + MOTOR_DAMPING * (qd - thetad)
        if kind == "reduced":
            qdd = arm.forward_dynamics(q, qd, -spring)
            thetadd = (tau + spring) / B
            M = np.block([[arm.mass_matrix(q), np.zeros((2, 2))], [np.zeros((2, 2)), np.diag(B)]])
        else:
            oracle = rotor_oracle(elastic.model, np.hstack([np.zeros((2, 2)), np.diag(GEAR)]))
            M = oracle.mass_matrix(x[:4])
            h = oracle.nonlinear_effects(x[:4], x[4:])
            qdd, thetadd = np.split(np.linalg.solve(M, np.concatenate([-spring, tau + spring]) - h), 2)
        assert_close("M (q, theta)", elastic.model.mass_matrix(x[:4]), M)
        assert_close("xdot", elastic.dynamics(x, tau), np.concatenate([qd, thetad, qdd, thetadd]))


@pytest.mark.parametrize("kind", ["reduced", "complete"])
def test_elastic_mimic_robot_conserves_energy(kind):
    arm = rd.Robot.from_urdf(MIMIC_ARM, friction=False)
    options = {"gear_ratio": GEAR} if kind == "complete" else {}
    elastic = rd.ElasticJointRobot(arm, STIFFNESS, ROTOR_INERTIA * GEAR**2, model=kind, **options)
    x0, _ = elastic_state(5)
    result = rd.simulate(elastic, x0, t_final=0.3, method="rk45", rtol=1e-10, atol=1e-12, t_eval=[0.0, 0.1, 0.3])
    assert result.stats.success and np.abs(result.x[-1] - x0).max() > 0.01
    np.testing.assert_allclose(result.energy, elastic.energy(result.x), rtol=1e-12)
    assert np.abs(result.energy - result.energy[0]).max() <= 1e-8 * (1.0 + abs(result.energy[0]))


def test_elastic_panda_with_mimic_fingers(panda_urdf):
    panda = rd.Robot.from_urdf(panda_urdf, friction=False)
    elastic = rd.ElasticJointRobot(panda, 1000.0, 0.5)
    assert elastic.dof == 8 and elastic.model.joint_names[:8] == panda.joint_names
    x, tau = np.random.default_rng(2).uniform(-0.5, 0.5, 32), np.ones(8)
    q, theta, qd, thetad = np.split(x, 4)
    xdot = elastic.dynamics(x, tau)
    assert_close("qdd", xdot[16:24], panda.forward_dynamics(q, qd, -1000.0 * (q - theta)))
    assert_close("thetadd", xdot[24:], (tau + 1000.0 * (q - theta)) / 0.5)


# ---- analysis and closed chains ----
def test_coupling_structure_sees_the_map():
    """The arm's tree M does not depend on the first joint; through the map it depends on the
    shoulder coordinate (the elbow follows it). robodyn's table against central differences."""
    robot = rd.Robot.from_urdf(MIMIC_ARM)
    structure = rd.analysis.coupling_structure(robot)
    Q = rd.analysis.generic_configurations(robot, 8, 0)
    dM = np.array([central_difference(robot.mass_matrix, q) for q in Q])  # [sample, i, j, k]
    scale = np.abs(np.diagonal(robot.mass_matrix(Q), axis1=1, axis2=2)).max()
    for i in range(2):
        for j in range(2):
            expected = {k for k in range(2) if np.abs(dM[:, i, j, k]).max() > 1e-6 * scale}
            assert structure.depends_on[i][j] == expected
    assert any(0 in structure.depends_on[i][j] for i in range(2) for j in range(2))


def test_dynamic_bounds_of_a_mimic_robot_hold():
    robot = rd.Robot.from_urdf(MIMIC_ARM)
    bounds = rd.analysis.dynamic_bounds(robot, samples=16)
    assert bounds.k0.certified <= bounds.k0.estimate
    for k in (bounds.k1, bounds.k4, bounds.k6):
        assert k.estimate <= k.certified
    # the estimates are attained by the mapped model, and random samples stay within the certified bounds
    assert math.isclose(bounds.k1.estimate, np.linalg.eigvalsh(robot.mass_matrix(bounds.k1.q))[-1], rel_tol=1e-12)
    Q = bounds.q_min + (bounds.q_max - bounds.q_min) * np.random.default_rng(0).random((200, 2))
    eigenvalues = np.linalg.eigvalsh(robot.mass_matrix(Q))
    assert eigenvalues.max() <= bounds.k1.certified and eigenvalues.min() >= bounds.k0.certified
    assert np.linalg.norm(robot.gravity_torque(Q), axis=1).max() <= bounds.k6.certified


def test_closed_chain_from_a_mapped_tree():
    """A five-bar whose right crank is geared to the left one (joint2 = -joint1 + 3): one degree of
    freedom; its M and g equal those of the five-bar without the mimic (both cranks free, 2 dof)
    restricted to the gear: t^T M_2 t, t^T g_2 with t = (1, -1)."""
    gear = '<mimic joint="joint1" multiplier="-1" offset="3"/>'
    text = five_bar_urdf(FIVE_BAR)
    start = text.index('<joint name="joint2"')
    end = text.index("</joint>", start)
    geared = text[:end] + gear + text[end:]
    loops, gravity = [("link3_tip", "link4_tip")], (0.0, -9.81, 0.0)
    chain = rd.Robot.from_urdf(geared, gravity=gravity, loops=loops, actuated=["joint1"])
    free = rd.Robot.from_urdf(text, gravity=gravity, loops=loops, actuated=["joint1", "joint2"])
    assert chain.dof == 1 and chain.tree_dof == 3 and chain.joint_names == ["joint1"]
    assert free.dof == 2 and free.joint_names == ["joint1", "joint2"]
    names, free_names = chain.tree.joint_names, free.tree.joint_names
    guess = dict(zip(free_names, five_bar_robot(FIVE_BAR, 1.0, np.array([2.0, 1.0])).q_guess))
    own_guess = {n: guess[n] for n in names}
    t = np.array([1.0, -1.0])
    for theta in (2.0, 2.1):
        q = dict(zip(names, chain.solve_positions([theta], q_guess=own_guess)))
        q_free = dict(zip(free_names, free.solve_positions([theta, 3.0 - theta], q_guess=guess)))
        assert q_free["joint2"] == 3.0 - theta
        assert_close("q", [q[n] for n in names], [q_free[n] for n in names], 1e-9)
        assert_close("M", chain.mass_matrix([theta], q_guess=own_guess),
                     [[t @ free.mass_matrix([theta, 3.0 - theta], q_guess=guess) @ t]], 1e-9)
        assert_close("g", chain.gravity_torque([theta], q_guess=own_guess),
                     [t @ free.gravity_torque([theta, 3.0 - theta], q_guess=guess)], 1e-9)


# ==== 4. the public coordinate map ====
def test_set_coordinate_map_equals_the_loaders_map(panda_urdf):
    """The loader's T and q0 through the public method: the same robot, bit for bit. (On the Panda,
    whose finger column moves two joints by 1 at offset 0, the default name is q8, not the
    master's: only its dynamics are compared.)"""
    for source, same_names in ((MIMIC_ARM, True), (panda_urdf, False)):
        loaded = rd.Robot.from_urdf(source, friction=False)
        robot = rd.Robot.from_urdf(source, friction=False, mimic=False)
        robot.set_coordinate_map(*loaded.coordinate_map)
        assert robot.dof == loaded.dof
        if same_names:
            assert robot.joint_names == loaded.joint_names
            for a, b in zip(robot.limits, loaded.limits):
                np.testing.assert_array_equal(a, b)
        for q, qd, qdd in states(loaded):
            np.testing.assert_array_equal(robot.mass_matrix(q), loaded.mass_matrix(q))
            np.testing.assert_array_equal(robot.inverse_dynamics(q, qd, qdd), loaded.inverse_dynamics(q, qd, qdd))
            np.testing.assert_array_equal(robot.jacobian(q, loaded.end_effector), loaded.jacobian(q))


def test_set_coordinate_map_names_and_limits():
    """A column with one joint moved by 1 at offset 0 takes that joint's name and limits; others
    are q1..qN and unlimited, unless names and limits are given."""
    robot = rd.Robot.from_urdf(MIMIC_ARM, mimic=False)
    T = np.array([[2.0, 0.0], [-1.0, 0.0], [0.0, 1.0]])
    robot.set_coordinate_map(T)
    assert robot.joint_names == ["q1", "wrist"]
    assert robot.limits.upper[0] == np.inf and robot.limits.upper[1] == 1.5
    robot.set_coordinate_map(T, names=["gear", "w"], limits=[{"lower": -1.0, "upper": 1.0}, {"effort": 3.0}])
    assert robot.joint_names == ["gear", "w"]
    np.testing.assert_array_equal(robot.limits.lower, [-1.0, -np.inf])
    np.testing.assert_array_equal(robot.limits.effort, [np.inf, 3.0])


BAD_MAPS = {
    "vector": (dict(T=np.ones(3)), r"T must have shape \(3, N\).*\(3,\)"),
    "rows": (dict(T=np.eye(2)), r"T must have shape \(3, N\).*\(2, 2\)"),
    "rank": (dict(T=[[1.0, 2.0], [2.0, 4.0], [0.0, 0.0]]), "full column rank"),
    "zero column": (dict(T=[[1.0, 0.0], [0.0, 0.0], [0.0, 0.0]]), "full column rank"),
    "NaN": (dict(T=[[1.0, 0.0], [0.0, np.nan], [0.0, 1.0]]), r"T must be finite.*T\[1, 1\]"),
    "infinite q0": (dict(T=ARM_T, q0=[0.0, np.inf, 0.0]), r"q0 must be finite"),
    "q0 shape": (dict(T=ARM_T, q0=[0.0, 0.3]), r"q0.*\(3,\)"),
    "names": (dict(T=ARM_T, names=["a"]), "one name"),
    "limits": (dict(T=ARM_T, limits=[{}]), "one limits dict per coordinate"),
}


@pytest.mark.parametrize("name", BAD_MAPS)
def test_bad_coordinate_maps_raise(name):
    arguments, message = BAD_MAPS[name]
    robot = rd.Robot.from_urdf(MIMIC_ARM, mimic=False)
    with pytest.raises(ValueError, match=message):
        robot.set_coordinate_map(**arguments)
    assert robot.dof == 3  # unchanged


def test_a_mapped_robot_pickles_bit_for_bit(panda_urdf):
    friction = MIMIC_ARM.replace("</joint>", '<dynamics damping="0.1" friction="0.05"/></joint>', 2)  # shoulder, elbow
    for robot in (rd.Robot.from_urdf(friction), rd.Robot.from_urdf(panda_urdf), rd.Robot.from_urdf(CHAIN)):
        copied = pickle.loads(pickle.dumps(robot, protocol=pickle.HIGHEST_PROTOCOL))
        assert copied._model.has_coordinate_map
        assert_same_robot(robot, copied)
    assert rd.Robot.from_urdf(friction).friction.viscous[0] > 0.0  # friction travelled with it


# ==== 5. defaults and messages ====
def tree(*leaves):
    """A tree from (link, parent, kind) triples below a base; moving joints are revolute."""
    parts = [link("base")]
    for name, parent, kind in leaves:
        parts.append(link(name, "0.5"))
        parts.append(weld(f"{name}_joint", parent, name) if kind == "fixed"
                     else joint(f"{name}_joint", "revolute", parent, name, xyz="0 0 0.1"))
    return urdf(*parts)


ARM_CHAIN = [("link_1", "base", "revolute"), ("link_2", "link_1", "revolute"), ("link_3", "link_2", "revolute"),
             ("link_4", "link_3", "revolute")]

END_EFFECTORS = {
    "tool0 before a deeper plain leaf": ([("l1", "base", "revolute"), ("l2", "l1", "revolute"),
                                          ("tool0", "l2", "fixed"), ("l3", "l2", "revolute"),
                                          ("l4", "l3", "revolute")], "tool0"),
    "the same leaf not named so": ([("l1", "base", "revolute"), ("l2", "l1", "revolute"), ("flange", "l2", "fixed"),
                                   ("l3", "l2", "revolute"), ("l4", "l3", "revolute")], "l4"),
    "tcp before tool0": ([("l1", "base", "revolute"), ("tool0", "l1", "fixed"), ("gripper_tcp", "l1", "fixed")],
                         "gripper_tcp"),
    "no tool name: most moving joints": ([("l1", "base", "revolute"), ("s1", "l1", "fixed"), ("s2", "s1", "fixed"),
                                         ("s3", "s2", "fixed"), ("l2", "base", "revolute"), ("l3", "l2", "revolute")],
                                        "l3"),
    "knee is not ee": ([("thigh", "base", "revolute"), ("left_knee", "thigh", "fixed"), ("shin", "thigh", "revolute"),
                        ("foot", "shin", "revolute")], "foot"),
    "ee is": ([("thigh", "base", "revolute"), ("left_ee", "thigh", "fixed"), ("shin", "thigh", "revolute"),
               ("foot", "shin", "revolute")], "left_ee"),
    "trailing link, frame and numbers": ([("l1", "base", "revolute"), ("hand_link_2", "l1", "fixed"),
                                         ("l2", "l1", "revolute"), ("ee_frame", "l2", "fixed"),
                                         ("l3", "l2", "revolute")], "ee_frame"),
    "a tool-named link that is not a leaf": ([("l1", "base", "revolute"), ("hand", "l1", "fixed"),
                                             ("left_finger", "hand", "revolute"), ("right_finger", "hand", "revolute"),
                                             ("left_tip", "left_finger", "revolute")], "left_tip"),
}


@pytest.mark.parametrize("name", END_EFFECTORS)
def test_default_end_effector(name):
    leaves, expected = END_EFFECTORS[name]
    assert rd.Robot.from_urdf(tree(*leaves)).end_effector == expected


def test_default_end_effectors_of_real_robots(panda_urdf, ur5_urdf):
    assert rd.Robot.from_urdf(ur5_urdf).end_effector == "tool0"
    assert rd.Robot.from_urdf(panda_urdf).end_effector == "panda_hand_tcp"
    assert rd.Robot.from_urdf(ur5_urdf, tip="wrist_2_link").end_effector == "wrist_2_link"  # tip= sets it


def test_unknown_names_list_the_valid_ones_closest_first(ur5_urdf):
    robot = rd.Robot.from_urdf(ur5_urdf)
    for call in (lambda: robot.frame_placement(np.zeros(6), frame="tol0"), lambda: robot.jacobian(np.zeros(6), "tol0")):
        with pytest.raises(ValueError, match=r"unknown frame 'tol0'; valid frames: 'tool0', .*\(closest first\)") as e:
            call()
        assert all(f"'{frame}'" in str(e.value) for frame in robot.frame_names)
    xml = tree(*ARM_CHAIN)
    with pytest.raises(ValueError, match=r"'link_3x' \(tip\); valid links: 'link_3', ") as e:
        rd.Robot.from_urdf(xml, tip="link_3x")
    assert all(f"'link_{k}'" in str(e.value) for k in range(1, 5))
    chain = xml.replace('name="link_1_joint"', 'name="joint1"').replace('name="link_2_joint"', 'name="joint2"')
    with pytest.raises(ValueError, match=r"'jiont1' \(locked_joints\); valid joints: 'joint1', "):
        rd.Robot.from_urdf(chain, locked_joints=["jiont1"])
    with pytest.raises(ValueError, match=r"'bse' \(root\); valid links: 'base', "):
        rd.Robot.from_urdf(xml, root="bse")


def test_file_errors_say_why(tmp_path):
    """Missing, a dangling link, a directory. (Unreadable files are not tested: the tests run as
    root, which reads a file of mode 000.)"""
    missing = tmp_path / "no_such_robot.urdf"
    dangling = tmp_path / "dangling.urdf"
    os.symlink(missing, dangling)
    for path in (missing, str(missing), dangling):
        with pytest.raises(ValueError, match=re.escape(f"cannot read URDF file '{path}': no such file")):
            rd.Robot.from_urdf(path)
    with pytest.raises(ValueError, match=re.escape(f"cannot read URDF file '{tmp_path}': it is a directory")):
        rd.Robot.from_urdf(tmp_path)
    good = tmp_path / "arm.urdf"
    good.write_text(MIMIC_ARM)
    assert rd.Robot.from_urdf(good).dof == 2


# ==== 6. fuzz: random mimic graphs on random trees ====
UNKNOWN = "no_such_joint"
KINDS = ["none"] * 3 + ["earlier"] * 6 + ["any", "fixed", "unknown", "unknown"]  # how a joint picks its master


@st.composite
def mimic_graphs(draw):
    """(URDF text, {follower: (master, multiplier, offset)}, locked joints) on a random tree of
    random_urdf: masters are moving joints (mostly earlier ones, else any, itself included), fixed
    joints or unknown names;
    locked joints are masters that follow no one."""
    n = draw(st.integers(1, 6))
    xml = random_urdf(n, draw(st.integers(0, 20)), draw(st.booleans()))
    fixed = re.findall(r'<joint name="([^"]+)" type="fixed"', xml)
    number = st.floats(-3.0, 3.0, allow_nan=False, allow_subnormal=False)
    mimics = {}
    for k in range(n):
        kind = draw(st.sampled_from(KINDS))
        if kind == "none" or (kind == "earlier" and k == 0) or (kind == "fixed" and not fixed):
            continue
        master = {"earlier": lambda: f"joint{draw(st.integers(0, k - 1))}",  # acyclic
                  "any": lambda: f"joint{draw(st.integers(0, n - 1))}",  # itself included: cycles
                  "fixed": lambda: draw(st.sampled_from(fixed)), "unknown": lambda: UNKNOWN}[kind]()
        mimics[f"joint{k}"] = (master, draw(number), draw(number))
    for follower, (master, multiplier, offset) in mimics.items():
        start = xml.index(f'<joint name="{follower}"')
        end = xml.index("</joint>", start)
        xml = xml[:end] + f'<mimic joint="{master}" multiplier="{multiplier!r}" offset="{offset!r}"/>' + xml[end:]
    masters = {m for m, _, _ in mimics.values()}
    lockable = [f"joint{k}" for k in range(n) if f"joint{k}" in masters and f"joint{k}" not in mimics]
    locked = []
    if lockable and draw(st.booleans()):
        locked = draw(st.lists(st.sampled_from(lockable), min_size=1, unique=True))
    return xml, mimics, locked


def expected_map(tree_names, mimics, locked):
    """(T, q0) by walking each tree joint's mimics to a joint that follows no known master (its
    column; a locked one: a zero row), in the loader's order of checks; a walk that meets a fixed
    joint or a joint already seen raises LookupError(kind, joints to name)."""
    moving = set(tree_names) | set(locked)
    columns = [name for name in tree_names if name not in mimics or mimics[name][0] == UNKNOWN]
    T, q0 = np.zeros((len(tree_names), len(columns))), np.zeros(len(tree_names))
    for i, name in enumerate(tree_names):
        multiplier, offset, seen, at = 1.0, 0.0, [name], name
        while at in mimics and mimics[at][0] != UNKNOWN:
            master, m, o = mimics[at]
            if master not in moving:
                raise LookupError("fixed", at, master)
            if master in seen:
                raise LookupError("cycle", *seen)
            seen.append(master)
            offset += multiplier * o
            multiplier *= m
            at = master
        if at not in locked:
            T[i, columns.index(at)] = multiplier
        q0[i] = offset
    return T, q0


@fuzz(30)
@given(mimic_graphs())
def test_fuzz_mimic_graphs(case):
    """Only ValueError or ModelWarning escape; a robot that loads has one coordinate per joint that
    follows no known master, the map of the walk by hand, and M = T^T M_tree T."""
    xml, mimics, locked = case
    tree = rd.Robot.from_urdf(xml, mimic=False, locked_joints=locked, friction=False)
    try:
        T_hand, q0_hand = expected_map(tree.tree_joint_names, mimics, locked)
    except LookupError as problem:
        kind, *names = problem.args
        with pytest.raises(ValueError, match=kind if kind == "cycle" else "not a revolute") as error:
            rd.Robot.from_urdf(xml, locked_joints=locked, friction=False)
        assert re.search(quoted(*names), str(error.value))
        return
    if T_hand.shape[1] == 0:
        with pytest.raises(ValueError, match="no coordinate is left"):
            rd.Robot.from_urdf(xml, locked_joints=locked, friction=False)
        return
    robot, messages = load(xml, locked_joints=locked, friction=False)
    unknown = [f for f, (m, _, _) in mimics.items() if m == UNKNOWN and f in tree.tree_joint_names]
    assert len(messages) == len(unknown) and all(UNKNOWN in message for message in messages)
    assert robot.dof == T_hand.shape[1]
    T, q0 = robot.coordinate_map
    np.testing.assert_array_equal(T, T_hand)
    np.testing.assert_array_equal(q0, q0_hand)
    for q, _, _ in states(robot, 2):
        assert_close("M", robot.mass_matrix(q), T.T @ tree.mass_matrix(T @ q + q0) @ T, 1e-12)
