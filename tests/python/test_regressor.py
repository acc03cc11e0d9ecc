"""The regressor Y(q, qd, qdd) and the inertial parameters pi: Y pi is the rigid-body inverse
dynamics (random trees, Panda, UR5, a mapped model with rotor bodies), and on URDF robots Y and pi
are Pinocchio's computeJointTorqueRegressor and dynamic parameters (the URDF link frame is
Pinocchio's joint frame), up to the order of the parameters."""

import numpy as np
import pinocchio as pin
import pytest

from random_urdf import case_id, random_state

CASES = [(n, seed, branched) for n in (1, 2, 5, 12, 30) for branched in (False, True) for seed in (0,)]
# Pinocchio's parameter k of a body is robodyn's PIN_ORDER[k]: [m, mc, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]
PIN_ORDER = [0, 1, 2, 3, 4, 5, 7, 6, 8, 9]


@pytest.fixture(scope="module", params=["panda", "ur5", *CASES], ids=case_id)
def pair(request, oracle_robot):
    made = oracle_robot(request.param)
    return made.robot, made.pinocchio()


def states(robot, seed=0, count=3):
    rng = np.random.default_rng(seed)
    return [random_state(robot, rng) for _ in range(count)]


def rigid_torque(robot, x):
    """inverse_dynamics without the motors' B_m qdd and the friction."""
    tau = robot.inverse_dynamics(x["q"], x["qd"], x["qdd"])
    return tau - robot.reflected_inertia @ x["qdd"] - robot.friction_torque(x["qd"])


def check_identity(robot, assert_close, quantity):
    pi = robot.inertial_parameters()
    assert pi.shape == (10 * len(robot.body_names),)
    for x in states(robot):
        Y = robot.regressor(x["q"], x["qd"], x["qdd"])
        assert_close(quantity, Y @ pi, rigid_torque(robot, x), 1e-12)


def test_y_pi_is_inverse_dynamics(pair, assert_close):
    check_identity(pair[0], assert_close, "regressor @ inertial_parameters")


def test_mapped_model_with_rotor_bodies(oracle_robot, assert_close):
    panda = oracle_robot("panda").robot
    robot = panda.with_rotor_bodies(np.full(7, 1e-4), np.linspace(50.0, 100.0, 7), rotor_mass=0.3)
    check_identity(robot, assert_close, "regressor @ inertial_parameters (rotor bodies)")


def test_motors_are_not_in_the_regressor(oracle_robot, assert_close):
    robot = oracle_robot("panda").robot
    x = states(robot)[0]
    Y, pi = robot.regressor(x["q"], x["qd"], x["qdd"]), robot.inertial_parameters()
    robot.set_motors(np.full(robot.dof, 0.01), 50.0)
    np.testing.assert_array_equal(robot.regressor(x["q"], x["qd"], x["qdd"]), Y)
    np.testing.assert_array_equal(robot.inertial_parameters(), pi)
    assert_close("regressor @ inertial_parameters (motors)", Y @ pi, rigid_torque(robot, x), 1e-12)


def pinocchio_columns(robot, pinocchio):
    """For robodyn's parameter columns, the matching columns of Pinocchio's regressor."""
    model = pinocchio.model
    columns = []
    for i in range(len(robot.body_names)):
        joint = model.getJointId(robot.joint_names[i])
        columns += [10 * (joint - 1) + k for k in np.argsort(PIN_ORDER)]
    return np.array(columns)


def test_inertial_parameters_against_pinocchio(pair, assert_close):
    robot, pinocchio = pair
    pi = np.concatenate([pinocchio.model.inertias[j].toDynamicParameters() for j in range(1, pinocchio.model.njoints)])
    assert_close("inertial_parameters (Pinocchio)", robot.inertial_parameters(), pi[pinocchio_columns(robot, pinocchio)],
                 1e-12)


def test_against_pinocchio(pair, assert_close):
    robot, pinocchio = pair
    columns = pinocchio_columns(robot, pinocchio)
    for x in states(robot, seed=1):
        Y = pin.computeJointTorqueRegressor(pinocchio.model, pinocchio.data, pinocchio.config(x["q"]),
                                            pinocchio.tangent(x["qd"]), pinocchio.tangent(x["qdd"]))
        Y = np.reshape(Y, (robot.dof, -1))[pinocchio.idx_v][:, columns]  # eigenpy returns one row as a vector
        assert_close("regressor (Pinocchio)", robot.regressor(x["q"], x["qd"], x["qdd"]), Y, 1e-10)


def test_batches(pair):
    robot = pair[0]
    xs = states(robot)
    Y = robot.regressor(*(np.stack([x[k] for x in xs]) for k in ("q", "qd", "qdd")))
    assert Y.shape == (len(xs), robot.dof, 10 * len(robot.body_names))
    for t, x in enumerate(xs):
        np.testing.assert_array_equal(Y[t], robot.regressor(x["q"], x["qd"], x["qdd"]))


def test_checked_inputs(pair):
    robot = pair[0]
    N = robot.dof
    with pytest.raises(ValueError, match="qdd"):
        robot.regressor(np.zeros(N), np.zeros(N), np.zeros(N + 1))
