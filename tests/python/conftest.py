"""Shared fixtures: example-robot-data URDFs, seeded random robots, the Pinocchio oracle, one
factory of the robots the oracle tests sweep (the Panda, the UR5, random trees) and a
relative-error assertion that keeps the worst error of each quantity for the summary."""

import sys
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin
import pytest

import random_urdf
import robodyn as rd

ROBOTS_SUBDIR = Path("cmeel.prefix", "share", "example-robot-data", "robots")


def example_robots_dir():
    """<site-packages>/cmeel.prefix/share/example-robot-data/robots of this interpreter."""
    for entry in sys.path:
        candidate = Path(entry) / ROBOTS_SUBDIR
        if candidate.is_dir():
            return candidate
    raise RuntimeError(f"example-robot-data not found: no {ROBOTS_SUBDIR} under sys.path")


@pytest.fixture(scope="session")
def robots_dir():
    return example_robots_dir()


@pytest.fixture(scope="session")
def panda_urdf(robots_dir):
    return robots_dir / "panda_description" / "urdf" / "panda.urdf"


@pytest.fixture(scope="session")
def panda_fingers():
    """The Panda's finger joints, locked at q = 0 to leave the 7-dof arm."""
    return ("panda_finger_joint1", "panda_finger_joint2")


@pytest.fixture(scope="session")
def ur5_urdf(robots_dir):
    return robots_dir / "ur_description" / "urdf" / "ur5_robot.urdf"


@pytest.fixture(scope="session")
def random_robot_urdf():
    """random_urdf(n, seed, branched=False) -> URDF text of a seeded random robot."""
    return random_urdf.random_urdf


class PinocchioOracle:
    """Pinocchio's model of the same URDF, evaluated at robodyn's coordinates.

    Pinocchio numbers joints in its own parse order and gives a continuous joint two position
    coordinates (cos q, sin q); coordinates are matched to robodyn's by joint name.
    """

    def __init__(self, model, joint_names, gravity):
        self.model = model
        self.model.gravity.linear = np.asarray(gravity, dtype=float)
        self.data = model.createData()
        joints = [model.joints[model.getJointId(name)] for name in joint_names]
        if model.nv != len(joints) or any(j.nv != 1 for j in joints):
            raise AssertionError(f"Pinocchio has nv = {model.nv}, robodyn names {len(joints)} joints")
        self.idx_v = np.array([j.idx_v for j in joints])
        self.idx_q = np.array([j.idx_q for j in joints])
        self.unbounded = np.array([j.nq == 2 for j in joints])

    @classmethod
    def from_xml(cls, xml, robot, locked_joints=()):
        """The model of `xml` for `robot` (its joint names and gravity), with `locked_joints`
        welded at q = 0 like robodyn's."""
        model = pin.buildModelFromXML(xml)
        if locked_joints:
            ids = [model.getJointId(name) for name in locked_joints]
            model = pin.buildReducedModel(model, ids, pin.neutral(model))
        return cls(model, robot.joint_names, robot.gravity)

    # ---- coordinates ----
    def config(self, q):
        out = pin.neutral(self.model)
        for k, i in enumerate(self.idx_q):
            if self.unbounded[k]:
                out[i], out[i + 1] = np.cos(q[k]), np.sin(q[k])
            else:
                out[i] = q[k]
        return out

    def tangent(self, x):
        out = np.zeros(self.model.nv)
        out[self.idx_v] = x
        return out

    def ours(self, x):
        """A Pinocchio generalized vector (or the columns of a 6 x nv matrix) in robodyn's order."""
        return x[..., self.idx_v]

    def joint_friction(self, qd):
        """The URDF <dynamics> friction as Pinocchio reads it (damping v + friction sgn v), its order."""
        v = self.tangent(qd)
        return self.model.damping * v + self.model.friction * np.sign(v)

    # ---- the quantities, named as in robodyn.Robot ----
    def inverse_dynamics(self, q, qd, qdd):
        tau = pin.rnea(self.model, self.data, self.config(q), self.tangent(qd), self.tangent(qdd))
        return self.ours(tau + self.joint_friction(qd))

    def mass_matrix(self, q):
        nv = self.model.nv  # eigenpy returns 1-column matrices as vectors: reshape
        upper = np.triu(np.reshape(pin.crba(self.model, self.data, self.config(q)), (nv, nv)))
        M = upper + np.triu(upper, 1).T
        return M[np.ix_(self.idx_v, self.idx_v)]

    def gravity_torque(self, q):
        return self.ours(pin.computeGeneralizedGravity(self.model, self.data, self.config(q)))

    def nonlinear_effects(self, q, qd):
        return self.ours(pin.nonLinearEffects(self.model, self.data, self.config(q), self.tangent(qd)))

    def coriolis(self, q, qd):
        return self.nonlinear_effects(q, qd) - self.gravity_torque(q)

    def forward_dynamics(self, q, qd, tau):
        tau = self.tangent(tau) - self.joint_friction(qd)
        return self.ours(pin.aba(self.model, self.data, self.config(q), self.tangent(qd), tau))

    def kinetic_energy(self, q, qd):
        return pin.computeKineticEnergy(self.model, self.data, self.config(q), self.tangent(qd))

    def potential_energy(self, q):
        return pin.computePotentialEnergy(self.model, self.data, self.config(q))

    def frame_id(self, frame):
        return self.model.getFrameId(frame, pin.BODY)

    def jacobian(self, q, frame):
        q, frame_id = self.config(q), self.frame_id(frame)
        J = pin.computeFrameJacobian(self.model, self.data, q, frame_id, pin.LOCAL_WORLD_ALIGNED)
        return self.ours(np.reshape(J, (6, self.model.nv)))

    def frame_placement(self, q, frame):
        pin.forwardKinematics(self.model, self.data, self.config(q))
        pin.updateFramePlacements(self.model, self.data)
        return self.data.oMf[self.frame_id(frame)].homogeneous.copy()

    def total_mass(self):
        return pin.computeTotalMass(self.model)


@pytest.fixture(scope="session")
def oracle():
    return PinocchioOracle


class OracleRobot(NamedTuple):
    """A robot loaded from URDF text, with what its Pinocchio oracle is built from."""

    robot: rd.Robot
    urdf: str  # the URDF text
    locked: tuple  # the joints welded at q = 0

    def pinocchio(self) -> PinocchioOracle:
        """Pinocchio's model of the same text, at the robot's coordinates and gravity."""
        return PinocchioOracle.from_xml(self.urdf, self.robot, self.locked)


@pytest.fixture(scope="session")
def oracle_robot(panda_urdf, panda_fingers, ur5_urdf):
    """oracle_robot(case, friction=True, gravity=None) -> OracleRobot, a new robot on each call.

    case: "panda" (fingers locked, the 7-dof arm), "ur5", or a random tree (n, seed, branched) of
    random_urdf. gravity None: -9.81 z for the arms, random_gravity(default_rng([n, seed,
    branched, 1])) for a random tree. friction: the URDF's <dynamics> as in Robot.from_urdf (the
    random trees have none)."""
    arms = {"panda": (panda_urdf, panda_fingers), "ur5": (ur5_urdf, ())}

    def make(case, friction=True, gravity=None):
        if case in arms:
            path, locked = arms[case]
            urdf, default_gravity = path.read_text(), (0.0, 0.0, -9.81)
        else:
            urdf, locked = random_urdf.random_urdf(*case), ()
            default_gravity = random_urdf.random_gravity(np.random.default_rng([*case, 1]))
        gravity = default_gravity if gravity is None else gravity
        robot = rd.Robot.from_urdf(urdf, locked_joints=locked, friction=friction, gravity=gravity)
        return OracleRobot(robot, urdf, tuple(locked))

    return make


# ---- relative errors ----
WORST = {}


def relative_error(actual, expected):
    """|actual - expected| / max(1, |expected|), 2-norms over all entries."""
    actual, expected = np.asarray(actual, dtype=float), np.asarray(expected, dtype=float)
    if actual.shape != expected.shape:
        raise AssertionError(f"shape {actual.shape} != expected {expected.shape}")
    return float(np.linalg.norm(actual - expected) / max(1.0, np.linalg.norm(expected)))


@pytest.fixture(scope="session")
def assert_close():
    """assert_close(quantity, actual, expected, tol=1e-10): relative error check, recorded."""

    def check(quantity, actual, expected, tol=1e-10):
        err = relative_error(actual, expected)
        WORST[quantity] = max(WORST.get(quantity, 0.0), err)
        assert err <= tol, f"{quantity}: relative error {err:.3e} > {tol:.0e}\nactual   {actual}\nexpected {expected}"

    return check


def pytest_terminal_summary(terminalreporter):
    if WORST:
        terminalreporter.section("worst relative errors")
        for quantity, err in sorted(WORST.items()):
            terminalreporter.write_line(f"{quantity:40s} {err:.2e}")
