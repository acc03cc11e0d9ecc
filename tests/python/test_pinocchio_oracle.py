"""robodyn against Pinocchio, built from the same URDF text: seeded random trees (N = 1..30,
serial and branched, random gravity) and the Panda (fingers locked) and UR5 arms."""

import numpy as np
import pytest

import robodyn as rd
from random_urdf import CASES, case_id, random_state

# each quantity with the state entries it takes, in order
ARGUMENTS = {
    "inverse_dynamics": ("q", "qd", "qdd"),
    "mass_matrix": ("q",),
    "gravity_torque": ("q",),
    "coriolis": ("q", "qd"),
    "nonlinear_effects": ("q", "qd"),
    "forward_dynamics": ("q", "qd", "tau"),
    "kinetic_energy": ("q", "qd"),
    "potential_energy": ("q",),
}
STATES = 3  # random states per test


class Pair:
    """A robodyn robot, the Pinocchio oracle of the same URDF, and a seed for its states."""

    def __init__(self, robot, oracle, seed):
        self.robot, self.oracle, self.seed = robot, oracle, seed

    def states(self, count=STATES):
        rng = np.random.default_rng(self.seed)
        return [random_state(self.robot, rng) for _ in range(count)]


@pytest.fixture(scope="module", params=["panda", "ur5", *CASES], ids=case_id)
def pair(request, oracle_robot):
    made = oracle_robot(request.param)
    seed = len(made.robot.joint_names) if isinstance(request.param, str) else [*request.param, 2]
    return Pair(made.robot, made.pinocchio(), seed)


def stacked(states):
    """The states as one batch: each entry stacked along a leading axis."""
    return {name: np.stack([x[name] for x in states]) for name in states[0]}


def test_same_joints(pair):
    names = list(pair.oracle.model.names)[1:]
    assert sorted(pair.robot.joint_names) == sorted(names)
    assert pair.robot.dof == pair.oracle.model.nv


@pytest.mark.parametrize("quantity", ARGUMENTS)
def test_quantity(pair, quantity, assert_close):
    for x in pair.states():
        args = [x[name] for name in ARGUMENTS[quantity]]
        assert_close(quantity, getattr(pair.robot, quantity)(*args), getattr(pair.oracle, quantity)(*args))


@pytest.mark.parametrize("method", ["aba", "cholesky"])
def test_forward_dynamics_methods(pair, method, assert_close):
    states = pair.states()
    batch = stacked(states)
    qdd_batch = pair.robot.forward_dynamics(batch["q"], batch["qd"], batch["tau"], method=method)
    for x, qdd_t in zip(states, qdd_batch):
        expected = pair.oracle.forward_dynamics(x["q"], x["qd"], x["tau"])
        qdd = pair.robot.forward_dynamics(x["q"], x["qd"], x["tau"], method=method)
        assert_close(f"forward_dynamics[{method}]", qdd, expected)
        assert_close(f"batch forward_dynamics[{method}]", qdd_t, expected)


def test_frame_placement(pair, assert_close):
    for x in pair.states():
        for frame in pair.robot.frame_names:
            expected = pair.oracle.frame_placement(x["q"], frame)
            assert_close("frame_placement", pair.robot.frame_placement(x["q"], frame), expected)


def test_jacobian(pair, assert_close):
    for x in pair.states():
        for frame in pair.robot.frame_names:
            assert_close("jacobian", pair.robot.jacobian(x["q"], frame), pair.oracle.jacobian(x["q"], frame))


def test_default_frame(pair, assert_close):
    x = pair.states(1)[0]
    frame = pair.robot.end_effector
    assert_close("jacobian", pair.robot.jacobian(x["q"]), pair.oracle.jacobian(x["q"], frame))
    assert_close("frame_placement", pair.robot.frame_placement(x["q"]), pair.oracle.frame_placement(x["q"], frame))


@pytest.mark.parametrize("quantity", ARGUMENTS)
def test_batch(pair, quantity, assert_close):
    states = pair.states(5)
    batch = stacked(states)
    result = getattr(pair.robot, quantity)(*[batch[name] for name in ARGUMENTS[quantity]])
    assert np.shape(result)[0] == len(states)
    for t, x in enumerate(states):
        expected = getattr(pair.oracle, quantity)(*[x[name] for name in ARGUMENTS[quantity]])
        assert_close(f"batch {quantity}", result[t], expected)


@pytest.mark.parametrize("quantity", ["jacobian", "frame_placement"])
def test_batch_kinematics(pair, quantity, assert_close):
    states = pair.states(5)
    frame = pair.robot.frame_names[-1]
    result = getattr(pair.robot, quantity)(stacked(states)["q"], frame)
    assert np.shape(result)[0] == len(states)
    for t, x in enumerate(states):
        assert_close(f"batch {quantity}", result[t], getattr(pair.oracle, quantity)(x["q"], frame))


def tilted_arm(kind, axis):
    """Two links: a `kind` joint about `axis`, then a revolute elbow about y."""
    inertia = '<inertia ixx="0.1" iyy="0.2" izz="0.25" ixy="0.01" ixz="0" iyz="0"/>'
    links = "".join(f'<link name="{name}"><inertial><origin xyz="0.1 0 0.05"/><mass value="1"/>{inertia}</inertial></link>'
                    for name in ("base", "arm", "hand"))
    limit = '<limit lower="-2" upper="2" velocity="1" effort="1"/>'
    joints = (f'<joint name="j1" type="{kind}"><parent link="base"/><child link="arm"/>'
              f'<origin xyz="0.1 0.2 0.3" rpy="0.2 -0.1 0.4"/><axis xyz="{axis}"/>{limit}</joint>'
              f'<joint name="j2" type="revolute"><parent link="arm"/><child link="hand"/>'
              f'<origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>{limit}</joint>')
    return f'<robot name="tilted">{links}{joints}</robot>'


@pytest.mark.parametrize("kind", ["revolute", "prismatic"])
@pytest.mark.parametrize("tilt", [1e-2, 1e-4, 1e-6, 1e-8, 0.0])
def test_axis_nearly_opposite_z(kind, tilt, oracle, assert_close):
    # joints are re-expressed about their local z axis: an axis close to -z must lose no precision
    xml = tilted_arm(kind, f"{tilt!r} {tilt / 2!r} -1")
    robot = rd.Robot.from_urdf(xml)
    pair = Pair(robot, oracle.from_xml(xml, robot), seed=7)
    for x in pair.states():
        q, qd, qdd = x["q"], x["qd"], x["qdd"]
        expected = pair.oracle.inverse_dynamics(q, qd, qdd)
        assert_close("tilted inverse_dynamics", robot.inverse_dynamics(q, qd, qdd), expected)
        assert_close("tilted mass_matrix", robot.mass_matrix(q), pair.oracle.mass_matrix(q))
        assert_close("tilted frame_placement", robot.frame_placement(q, "hand"), pair.oracle.frame_placement(q, "hand"))
        assert_close("tilted jacobian", robot.jacobian(q, "hand"), pair.oracle.jacobian(q, "hand"))
