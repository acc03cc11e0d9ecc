"""Identities of the rigid model (docs/math.md §1) that robodyn must satisfy on its own, checked on
seeded random trees and on the Panda and UR5 arms."""

import numpy as np
import pytest

from random_urdf import case_id, random_state

SIZES = (1, 2, 3, 5, 8, 13, 21, 30)
CASES = [(n, seed, branched) for n in SIZES for branched in (False, True) for seed in (3, 4)]
STATES = 3


@pytest.fixture(scope="module", params=["panda", "ur5", *CASES], ids=case_id)
def robot(request, oracle_robot):
    return oracle_robot(request.param).robot


def states(robot, count=STATES):
    rng = np.random.default_rng([robot.dof, len(robot.frame_names)])
    return [random_state(robot, rng) for _ in range(count)]


def test_crba_columns_are_rnea_differences(robot, assert_close):
    # M e_i = RNEA(q, 0, e_i) - g(q)
    for x in states(robot):
        q, zero, g = x["q"], np.zeros(robot.dof), robot.gravity_torque(x["q"])
        columns = [robot.inverse_dynamics(q, zero, e) - g for e in np.eye(robot.dof)]
        assert_close("M e_i = rnea(q, 0, e_i) - g", robot.mass_matrix(q), np.column_stack(columns))


def test_inverse_dynamics_splits_into_terms(robot, assert_close):
    for x in states(robot):
        q, qd, qdd = x["q"], x["qd"], x["qdd"]
        c, g = robot.coriolis(q, qd), robot.gravity_torque(q)
        assert_close("nle = c + g", robot.nonlinear_effects(q, qd), c + g)
        expected = robot.mass_matrix(q) @ qdd + c + g + robot.friction_torque(qd)
        assert_close("tau = M qdd + c + g + tau_f", robot.inverse_dynamics(q, qd, qdd), expected)


@pytest.mark.parametrize("method", ["aba", "cholesky"])
def test_forward_inverts_inverse(robot, method, assert_close):
    for x in states(robot):
        q, qd = x["q"], x["qd"]
        tau = robot.inverse_dynamics(q, qd, x["qdd"])
        assert_close(f"fd[{method}](id) = qdd", robot.forward_dynamics(q, qd, tau, method=method), x["qdd"])
        qdd = robot.forward_dynamics(q, qd, x["tau"], method=method)
        assert_close(f"id(fd[{method}]) = tau", robot.inverse_dynamics(q, qd, qdd), x["tau"])


def test_aba_equals_cholesky(robot, assert_close):
    for x in states(robot):
        args = x["q"], x["qd"], x["tau"]
        assert_close("aba = crba + cholesky", robot.forward_dynamics(*args, method="aba"),
                     robot.forward_dynamics(*args, method="cholesky"))


def test_kinetic_energy_is_quadratic_form(robot, assert_close):
    for x in states(robot):
        q, qd = x["q"], x["qd"]
        assert_close("T = qd^T M qd / 2", robot.kinetic_energy(q, qd), 0.5 * qd @ robot.mass_matrix(q) @ qd)


def test_mass_matrix_symmetric_positive_definite(robot):
    for x in states(robot):
        M = robot.mass_matrix(x["q"])
        assert np.array_equal(M, M.T)
        assert np.linalg.eigvalsh(M)[0] > 0.0


def derivative(f, h=1e-4):
    """f'(0) by the fourth-order central stencil."""
    return (-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) / (12 * h)


def test_coriolis_is_quadratic_and_passive(robot, assert_close):
    # c(q, k qd) = k^2 c(q, qd) and qd^T c = 1/2 qd^T Mdot qd, Mdot the derivative along qd
    for x in states(robot):
        q, qd = x["q"], x["qd"]
        c = robot.coriolis(q, qd)
        assert_close("c(q, 3 qd) = 9 c(q, qd)", robot.coriolis(q, 3.0 * qd), 9.0 * c)
        Mdot = derivative(lambda t: robot.mass_matrix(q + t * qd))
        assert_close("qd^T c = qd^T Mdot qd / 2", qd @ c, 0.5 * qd @ Mdot @ qd, tol=1e-7)


def test_power_balance(robot, assert_close):
    # dE/dt = qd^T (tau - tau_f) along the flow: differentiate E = T + U along the line
    # (q + t qd, qd + t qdd), whose tangent at t = 0 is the flow's (a fourth-order stencil:
    # E is orders of magnitude larger than qd^T tau on long chains)
    for x in states(robot):
        q, qd, tau = x["q"], x["qd"], x["tau"]
        qdd = robot.forward_dynamics(q, qd, tau)
        dE = derivative(lambda t: robot.kinetic_energy(q + t * qd, qd + t * qdd) + robot.potential_energy(q + t * qd))
        assert_close("dE/dt = qd^T (tau - tau_f)", dE, qd @ (tau - robot.friction_torque(qd)), tol=1e-6)


def central_difference(f, q, h):
    """Columns (f(q + h e_i) - f(q - h e_i)) / 2h, stacked along the last axis."""
    return np.stack([(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(len(q))], axis=-1)


def test_gravity_is_potential_gradient(robot, assert_close):
    for x in states(robot):
        grad = central_difference(robot.potential_energy, x["q"], 1e-6)
        assert_close("g = dU/dq", robot.gravity_torque(x["q"]), grad, tol=1e-7)


def skew_to_vector(W):
    return 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])


def test_jacobian_is_frame_velocity(robot, assert_close):
    # linear rows: dp/dq; angular rows: omega_i from dR/dq_i R^T = [omega_i]x
    frames = robot.frame_names[1:]
    for x in states(robot, 1):
        q = x["q"]
        for frame in frames:
            T = robot.frame_placement(q, frame)
            dT = central_difference(lambda q: robot.frame_placement(q, frame), q, 1e-6)
            angular = np.column_stack([skew_to_vector(dT[:3, :3, i] @ T[:3, :3].T) for i in range(robot.dof)])
            J = robot.jacobian(q, frame)
            assert_close("J linear = dp/dq", J[:3], dT[:3, 3], tol=1e-7)
            assert_close("J angular = vee(dR/dq R^T)", J[3:], angular, tol=1e-7)
