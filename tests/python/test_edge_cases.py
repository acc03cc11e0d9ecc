"""Numerical edge cases (docs/robustness.md): near-singular inertia matrices (tiny link masses,
huge gear ratios), near-singular task Jacobians, stiff elastic joints in simulation, Coulomb
friction at zero velocity, and chains of N = 500 joints. Each ends in an accurate result, within
the tolerance stated here, or in a ValueError that says what went wrong.

Oracles: exact rational solutions (fractions.Fraction) of the very float64 systems robodyn
solves, so that the error measured is that of the algorithm alone, closed forms, the identities
between the algorithms, and Pinocchio at N = 500.
"""

from __future__ import annotations

import time
import warnings
from fractions import Fraction

import numpy as np
import pytest

import robodyn as rd
from random_urdf import random_gravity, random_state, random_urdf

EPS = np.finfo(float).eps


def exact_solve(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """A^-1 B exactly (Gauss-Jordan in rationals) for the float64 entries of A and B as given,
    rounded to float64 at the end; B a vector or a matrix."""
    n = A.shape[0]
    B2 = B.reshape(n, -1)
    rows = [[Fraction(x) for x in A[i]] + [Fraction(x) for x in B2[i]] for i in range(n)]
    for k in range(n):
        pivot = next(i for i in range(k, n) if rows[i][k] != 0)
        rows[k], rows[pivot] = rows[pivot], rows[k]
        rows[k] = [x / rows[k][k] for x in rows[k]]
        for i in range(n):
            if i != k and rows[i][k] != 0:
                rows[i] = [a - rows[i][k] * b for a, b in zip(rows[i], rows[k])]
    return np.array([[float(x) for x in row[n:]] for row in rows]).reshape(B.shape)


def forward_error(qdd: np.ndarray, exact: np.ndarray) -> float:
    return float(np.linalg.norm(qdd - exact) / np.linalg.norm(exact))


ACCURATE = 1e-12  # relative error of the accelerations against the exact solution


def check_forward_dynamics_accuracy(robot: rd.Robot, q: np.ndarray, qd: np.ndarray, tau: np.ndarray,
                                    tol: float = ACCURATE) -> float:
    """ABA (where it applies) and CRBA + Cholesky against the exact solution of M qdd = tau - c - g
    - tau_f for robodyn's own M and right-hand side; returns cond(M). The worst case of a backward
    stable solver is ~N cond(M) eps; these ill-conditionings come from the scale of one body (or
    rotor), to which both algorithms are insensitive, and the error stays at rounding level."""
    M = robot.mass_matrix(q)
    rhs = tau - robot.inverse_dynamics(q, qd, np.zeros(robot.dof))
    exact = exact_solve(M, rhs)
    methods = ["cholesky"] + (["aba"] if robot._model.is_tree else [])
    for method in methods:
        qdd = robot.forward_dynamics(q, qd, tau, method=method)
        assert forward_error(qdd, exact) <= tol, (method, forward_error(qdd, exact))
    return np.linalg.cond(M)


# ---- near-singular M ----
@pytest.mark.parametrize("tip_mass", [1e-3, 1e-6, 1e-9, 1e-12])
def test_tiny_link_masses_give_accurate_accelerations(tip_mass):
    robot = rd.models.planar([0.5, 0.4, 0.3], [2.0, 1.5, tip_mass])
    q, qd, tau = np.array([0.3, -0.7, 1.1]), np.array([0.5, -1.0, 2.0]), np.array([3.0, -1.0, 1e-3 * tip_mass])
    condition = check_forward_dynamics_accuracy(robot, q, qd, tau)
    assert condition > 0.1 / tip_mass  # the tip's inertia is as small as its mass


def test_a_massless_tip_is_refused_by_forward_dynamics_and_fine_elsewhere():
    robot = rd.models.planar([0.5, 0.4], [2.0, 1.0])
    robot.add_body("massless", parent="link2", axis=(0, 0, 1))
    q = np.array([0.3, -0.7, 0.2])
    assert np.all(np.isfinite(robot.inverse_dynamics(q, q, q)))  # inverse dynamics needs no inverse
    with pytest.raises(ValueError, match=r"not positive definite"):
        robot.forward_dynamics(q, q, q, method="cholesky")
    with pytest.raises(ValueError, match=r"articulated inertia"):
        robot.forward_dynamics(q, q, q, method="aba")


@pytest.mark.parametrize("tip_mass, tol", [(1e-300, ACCURATE), (1e-310, ACCURATE), (1e-320, 1e-2)])
def test_masses_down_to_subnormal_numbers_solve(tip_mass, tol):
    """Accurate while M's entries are normal floats (1e-300: entries ~1e-301); subnormal ones
    (1e-320: entries ~1e-321, three significant digits) carry that accuracy only."""
    robot = rd.models.planar([0.5, 0.4], [2.0, tip_mass])
    q = np.array([0.3, -0.7])
    check_forward_dynamics_accuracy(robot, q, q, np.array([1.0, 0.0]), tol)


def test_a_mass_whose_inertia_underflows_to_zero_is_refused():
    robot = rd.models.planar([0.5, 0.4], [2.0, 5e-324])  # m l^2 / 12 underflows to 0
    q = np.array([0.3, -0.7])
    with pytest.raises(ValueError, match=r"not positive definite"):
        robot.forward_dynamics(q, q, q, method="cholesky")
    with pytest.raises(ValueError, match=r"articulated inertia"):
        robot.forward_dynamics(q, q, q, method="aba")


@pytest.mark.parametrize("gear_ratio", [1e2, 1e4, 1e6])
def test_huge_gear_ratios_give_accurate_accelerations(gear_ratio):
    robot = rd.models.planar([0.5, 0.4, 0.3], [2.0, 1.5, 1.0])
    robot.set_motors(rotor_inertia=1e-4, gear_ratio=[10.0, 10.0, gear_ratio])
    q, qd, tau = np.array([0.3, -0.7, 1.1]), np.array([0.5, -1.0, 2.0]), np.array([3.0, -1.0, 1.0])
    condition = check_forward_dynamics_accuracy(robot, q, qd, tau)
    assert condition > 1e-5 * gear_ratio**2
    # the stiff motor barely moves: its acceleration is tau_3 / (I_m n_r^2) to first order
    qdd = robot.forward_dynamics(q, qd, tau)
    rigid = robot.mass_matrix(q) - robot.reflected_inertia
    assert abs(qdd[2] * 1e-4 * gear_ratio**2 - (tau[2] - robot.nonlinear_effects(q, qd)[2])) <= \
        2 * np.abs(rigid[2]).sum() * np.abs(qdd).max() + 1e-9


# ---- near-singular task Jacobians ----
def test_a_singular_task_jacobian_raises_with_its_condition_number():
    arm = rd.models.planar([0.5, 0.4, 0.3], [2.0, 1.5, 1.0])
    qd = np.array([0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match=r"condition number"):
        arm.task_space(np.array([0.3, 0.0, 0.0]), qd, rows=("x", "y"))
    with pytest.raises(ValueError, match=r"condition number"):
        arm.task_space(np.array([0.3, 1e-6, 0.0]), qd, rows=("x", "y"))


@pytest.mark.parametrize("elbow", [1e-1, 1e-2, 1e-3])
def test_a_near_singular_task_jacobian_gives_an_accurate_task_inertia(elbow):
    """Lambda against the exact inverse of robodyn's J M^-1 J^T: error <= 100 cond eps."""
    arm = rd.models.planar([0.5, 0.4, 0.3], [2.0, 1.5, 1.0])
    q, qd = np.array([0.3, elbow, 0.0]), np.array([0.1, 0.2, 0.3])
    ts = arm.task_space(q, qd, rows=("x", "y"))
    J, M = ts.jacobian, arm.mass_matrix(q)
    A = J @ np.linalg.solve(M, J.T)
    exact = exact_solve(A, np.eye(2))
    assert np.linalg.norm(ts.inertia - exact) / np.linalg.norm(exact) <= 100 * ts.condition * EPS
    assert ts.condition == pytest.approx(np.linalg.cond(A), rel=1e-6)
    np.testing.assert_allclose(J @ ts.jbar, np.eye(2), atol=100 * ts.condition * EPS)


def test_the_damped_task_inertia_stays_bounded_at_the_singularity():
    arm = rd.models.planar([0.5, 0.4, 0.3], [2.0, 1.5, 1.0])
    ts = arm.task_space(np.array([0.3, 0.0, 0.0]), np.zeros(3), rows=("x", "y"), damping=0.05)
    assert np.all(np.isfinite(ts.inertia)) and np.linalg.norm(ts.inertia, 2) <= 1 / 0.05**2 * (1 + 1e-12)


# ---- stiff elastic joints ----
def stiff_arm(stiffness: float) -> rd.ElasticJointRobot:
    return rd.ElasticJointRobot(rd.models.planar_2r(), stiffness=[stiffness, stiffness], motor_inertia=[2.0, 0.64])


def test_rk45_on_stiff_joints_reports_the_step_budget_instead_of_hanging():
    x0 = np.zeros(8)
    x0[:2] = [0.3, -0.2]  # links away from the motors: the springs ring at sqrt(K / J) ~ 1e5 rad/s
    start = time.monotonic()
    with pytest.warns(RuntimeWarning, match=r"max_steps = 2000 ran out"):
        res = rd.simulate(stiff_arm(1e10), x0, t_final=1.0, method="rk45", max_steps=2000)
    assert time.monotonic() - start < 10.0
    assert not res.stats.success and res.stats.steps <= 2000
    assert res.t[-1] < 1.0 and np.all(np.isfinite(res.x))


def test_rk4_on_stiff_joints_with_a_large_step_stops_with_a_clear_error():
    x0 = np.zeros(8)
    x0[:2] = [0.3, -0.2]
    with pytest.raises(ValueError, match=r"not finite.*smaller dt or method 'rk45'"):
        rd.simulate(stiff_arm(1e10), x0, t_final=1.0, dt=1e-3)


def test_rk4_refuses_a_step_count_beyond_the_budget():
    with pytest.raises(ValueError, match=r"more than max_steps = 1000000"):
        rd.simulate(stiff_arm(1e10), np.zeros(8), t_final=10.0, dt=1e-6)


# ---- Coulomb friction at zero velocity ----
def coulomb_arm(smoothing: float = 0.0) -> rd.Robot:
    robot = rd.models.planar_2r()
    robot.set_friction(viscous=[0.1, 0.2], coulomb=[2.0, 1.0], smoothing=smoothing)
    return robot


def test_coulomb_friction_is_zero_at_zero_velocity_and_full_just_off_it():
    robot, rigid = coulomb_arm(), rd.models.planar_2r()
    zero = np.zeros(2)
    assert np.array_equal(robot.friction_torque(zero), zero)  # sgn(0) = 0
    tiny = np.array([1e-300, -1e-300])
    np.testing.assert_array_equal(robot.friction_torque(tiny), [2.0 + 0.1 * 1e-300, -1.0 - 0.2 * 1e-300])
    q, qdd = np.array([0.3, -0.4]), np.array([1.0, -2.0])
    np.testing.assert_array_equal(robot.inverse_dynamics(q, zero, qdd), rigid.inverse_dynamics(q, zero, qdd))
    tau = np.array([1.0, 0.5])
    np.testing.assert_array_equal(robot.forward_dynamics(q, zero, tau), rigid.forward_dynamics(q, zero, tau))
    # the step of sgn at 0 is left out of the derivative: the viscous slope only, finite
    _, dtau_dqd = robot.inverse_dynamics_derivatives(q, zero, qdd)
    _, rigid_dqd = rigid.inverse_dynamics_derivatives(q, zero, qdd)
    np.testing.assert_allclose(dtau_dqd - rigid_dqd, np.diag([0.1, 0.2]), rtol=0, atol=1e-12)


def test_stiction_holds_a_joint_at_rest_below_the_coulomb_level():
    robot = coulomb_arm()
    q = np.array([0.3, -0.4])
    g = robot.gravity_torque(q)
    held = robot.forward_dynamics_stiction(q, np.zeros(2), g + np.array([1.5, 0.5]))
    assert held.stuck.all() and np.array_equal(held.qdd, np.zeros(2))
    np.testing.assert_allclose(held.friction, [1.5, 0.5], rtol=1e-12)
    moving = robot.forward_dynamics_stiction(q, np.zeros(2), g + np.array([2.5, 0.0]))
    assert not moving.stuck[0] and moving.qdd[0] > 0.0


def test_smoothed_coulomb_friction_is_continuous_through_zero():
    robot = coulomb_arm(smoothing=1e-3)
    v = np.array([[-1e-6, -1e-6], [0.0, 0.0], [1e-6, 1e-6]])
    f = robot.friction_torque(v)
    assert np.array_equal(f[1], np.zeros(2)) and np.all(np.abs(f[[0, 2]]) < 1e-2)
    _, dtau_dqd = robot.inverse_dynamics_derivatives(np.zeros(2), np.zeros(2), np.zeros(2))
    _, rigid_dqd = rd.models.planar_2r().inverse_dynamics_derivatives(np.zeros(2), np.zeros(2), np.zeros(2))
    np.testing.assert_allclose(np.diag(dtau_dqd - rigid_dqd), [0.1 + 2.0 / 1e-3, 0.2 + 1.0 / 1e-3], rtol=1e-12)


X0 = np.array([-1.2, 0.3, 0.0, 0.0])  # released at rest: the Coulomb step acts at once


def test_rk45_with_sgn_coulomb_friction_at_rest_reports_its_step_budget():
    """sgn(qd) jumps at qd = 0, where the arm starts: the error control keeps rejecting steps across
    the jump and rk45 reports its step budget (quickly) instead of crawling for ever."""
    start = time.monotonic()
    with pytest.warns(RuntimeWarning, match=r"max_steps = 100000 ran out"):
        res = rd.simulate(coulomb_arm(), X0, t_final=3.0, method="rk45", max_steps=100_000)
    assert time.monotonic() - start < 10.0
    assert not res.stats.success and res.t[-1] < 3.0 and np.all(np.isfinite(res.x))


def test_smoothed_coulomb_friction_simulates_through_zero_velocity():
    """tanh(qd / 1e-3): rk45 runs to the end and the energy never increases (dissipation)."""
    res = rd.simulate(coulomb_arm(smoothing=1e-3), X0, t_final=3.0, method="rk45")
    assert res.stats.success and res.t[-1] == 3.0 and len(res.energy) > 100
    assert np.all(np.diff(res.energy) <= 1e-9 * np.abs(res.energy).max())
    assert res.energy[-1] < res.energy[0] - 1.0


def test_rk4_passes_sgn_coulomb_friction_with_bounded_chattering():
    """Fixed steps cross the jump: the run ends, and the energy may rise only by the chattering's
    O(dt) error (below 1e-6 relative at dt = 1e-3)."""
    res = rd.simulate(coulomb_arm(), X0, t_final=3.0, dt=1e-3)
    assert res.stats.success and len(res.energy) == 3001
    assert np.diff(res.energy).max() <= 1e-6 * np.abs(res.energy).max()
    assert res.energy[-1] < res.energy[0] - 1.0


# ---- very long chains ----
@pytest.fixture(scope="module")
def long_chain(oracle):
    xml = random_urdf(500, 0)
    robot = rd.Robot.from_urdf(xml, friction=False)
    rng = np.random.default_rng(500)
    robot.gravity = random_gravity(rng)
    return robot, oracle.from_xml(xml, robot), random_state(robot, rng)


def relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


LONG_TOL = 1e-12  # relative, 2-norm over all entries, at N = 500 (observed 3e-15 ... 1.2e-14)


def test_a_500_joint_chain_agrees_with_pinocchio(long_chain):
    robot, pin, s = long_chain
    assert robot.dof == 500
    assert relative(robot.inverse_dynamics(s["q"], s["qd"], s["qdd"]),
                    pin.inverse_dynamics(s["q"], s["qd"], s["qdd"])) <= LONG_TOL
    M = robot.mass_matrix(s["q"])
    assert relative(M, pin.mass_matrix(s["q"])) <= LONG_TOL
    # accelerations: compared through M (their forward error grows with cond(M))
    qdd, qdd_pin = robot.forward_dynamics(s["q"], s["qd"], s["tau"]), pin.forward_dynamics(s["q"], s["qd"], s["tau"])
    assert np.linalg.norm(M @ (qdd - qdd_pin)) / np.linalg.norm(M @ qdd_pin) <= LONG_TOL


def test_a_500_joint_chain_satisfies_the_identities(long_chain):
    robot, _, s = long_chain
    q, qd, qdd = s["q"], s["qd"], s["qdd"]
    tau = robot.inverse_dynamics(q, qd, qdd)
    M = robot.mass_matrix(q)
    assert relative(M @ qdd + robot.nonlinear_effects(q, qd), tau) <= LONG_TOL  # RNEA = CRBA + nle
    for method in ("aba", "cholesky"):  # forward o inverse = identity, in the residual M (qdd' - qdd)
        back = robot.forward_dynamics(q, qd, tau, method=method)
        assert np.linalg.norm(M @ (back - qdd)) / np.linalg.norm(tau) <= LONG_TOL, method
    assert np.allclose(M, M.T, rtol=0, atol=0)
