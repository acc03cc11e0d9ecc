"""Optimal point-to-point motion (robodyn.optimal): the closed forms of a 1-dof rotor
(docs/optimal_motion.md), the properties an expert checks on the 2R of De Luca's lecture (docs/math.md, References) (bang-bang minimum
time below the scaled cubic, minimum energy below the cubic), the exact Jacobian of the
transcription, and the errors."""

import numpy as np
import pytest

import robodyn as rd
from robodyn import optimal

Q0, Q1 = np.array([-np.pi / 2, 0.0]), np.array([0.0, np.pi / 2])
TAU_MAX = np.array([20.0, 10.0])
J, DQ, TAU_1 = 0.3, 1.2, 2.0  # the rotor's inertia, its move and its torque limit


def rotor(motor=None, viscous=0.0):
    """A body spinning about the vertical axis (no gravity torque), inertia J about it."""
    robot = rd.Robot(gravity=(0.0, 0.0, -9.81))
    robot.add_body("rotor", joint="revolute", axis=(0, 0, 1), mass=1.0, inertia=np.diag([0.2, 0.2, J]))
    if motor:
        robot.set_motors(rotor_inertia=motor[0], gear_ratio=motor[1])
    if viscous:
        robot.set_friction(viscous=viscous)
    return robot


def cubic_energy(robot, duration):
    return optimal.energy(robot, rd.trajectory.cubic(Q0, Q1, duration))


def scaled_cubic_duration(robot):
    traj = rd.trajectory.cubic(Q0, Q1, 1.0)
    q, qd, qdd = traj.sample(traj.times(2001))
    return rd.time_scaling.minimum_factor(robot.inverse_dynamics(q, qd, qdd), robot.gravity_torque(q), TAU_MAX)


@pytest.fixture(scope="module")
def planar_2r():
    return rd.models.planar_2r()


@pytest.fixture(scope="module")
def fastest(planar_2r):
    return optimal.minimum_time(planar_2r, Q0, Q1, TAU_MAX)


# ---- the rotor's closed forms ----
@pytest.mark.parametrize("motor", [None, (2e-4, 30.0)], ids=["rigid", "motor"])
def test_rotor_minimum_time_is_bang_bang(motor):
    robot = rotor(motor)
    inertia = J + (motor[0] * motor[1] ** 2 if motor else 0.0)  # B_m = I_m n_r^2 adds to J
    result = optimal.minimum_time(robot, [0.0], [DQ], TAU_1)
    T_min = 2.0 * np.sqrt(DQ * inertia / TAU_1)
    assert result.duration == pytest.approx(T_min, rel=1e-7)
    assert result.energy == pytest.approx(TAU_1**2 * T_min, rel=1e-6)
    # the switch at T/2 is a node: the samples before it accelerate, after it decelerate
    switch = np.flatnonzero(np.isclose(result.t, result.duration / 2, rtol=1e-12))
    assert switch.size == 2
    accelerating, decelerating = np.arange(result.t.size) <= switch[0], np.arange(result.t.size) >= switch[1]
    np.testing.assert_allclose(result.tau[accelerating, 0], TAU_1, rtol=1e-6)
    np.testing.assert_allclose(result.tau[decelerating, 0], -TAU_1, rtol=1e-6)


def test_rotor_minimum_time_under_a_speed_limit():
    # bang-coast-bang: accelerate for t_a = v J / tau, cruise at v, brake: T = dq / v + v J / tau;
    # v = sqrt(dq tau / (3 J)) makes t_a = T / 4, a node of the 41-node mesh
    v = np.sqrt(DQ * TAU_1 / (3 * J))
    result = optimal.minimum_time(rotor(), [0.0], [DQ], TAU_1, qd_max=v)
    assert result.duration == pytest.approx(DQ / v + v * J / TAU_1, rel=1e-6)
    assert np.abs(result.qd).max() <= v * (1 + 1e-7)
    cruising = (result.t > result.duration / 4 + 1e-9) & (result.t < 3 * result.duration / 4 - 1e-9)
    np.testing.assert_allclose(result.qd[cruising, 0], v, rtol=1e-6)


def test_joint_limits_bound_the_motion(planar_2r, fastest):
    # the minimum-time motion reaches 14 rad/s; a speed limit slows it down
    limited = optimal.minimum_time(planar_2r, Q0, Q1, TAU_MAX, qd_max=8.0)
    assert np.abs(limited.qd).max() <= 8.0 * (1 + 1e-7) < np.abs(fastest.qd).max()
    assert limited.duration > fastest.duration
    with pytest.raises(ValueError, match="qd_max must be"):
        optimal.minimum_time(planar_2r, Q0, Q1, TAU_MAX, qd_max=[1.0, 0.0])
    puma = rd.models.puma560()  # joint 5 turns within +-100 degrees
    with pytest.raises(ValueError, match="q_goal = .* is outside the limits of joint"):
        optimal.minimum_energy(puma, np.zeros(6), [0, 0, 0, 0, 2.0, 0], 1.0)


def rotor_energy_closed_form(T):
    """E of the minimum-energy rest-to-rest move of the rotor under |tau| <= TAU_1 in T."""
    if T >= np.sqrt(6 * J * DQ / TAU_1):
        return 12.0 * J**2 * DQ**2 / T**3  # the cubic, bound inactive
    u0 = np.sqrt(3.0 * (T**2 / 4 - J * DQ / TAU_1))  # the saturated arcs last T/2 - u0
    return TAU_1**2 * (T - 4.0 * u0 / 3.0)


@pytest.mark.parametrize("factor", [1.0, 1.05, 1.15, 1.4, 2.0])
def test_rotor_minimum_energy(factor):
    T_min, T_c = 2.0 * np.sqrt(DQ * J / TAU_1), np.sqrt(6 * J * DQ / TAU_1)
    T = T_min + (factor - 1.0) * (T_c - T_min) if factor <= 1.4 else factor * T_c
    if factor == 1.0:
        T *= 1.01  # just above the minimum time: saturated nearly throughout
    result = optimal.minimum_energy(rotor(), [0.0], [DQ], T, tau_max=TAU_1)
    # exact while the bound is inactive; the kinks of the saturated torque fall between nodes
    exact = T >= T_c
    assert result.energy == pytest.approx(rotor_energy_closed_form(T), rel=1e-9 if exact else 2e-4)
    assert np.abs(result.tau).max() <= TAU_1 * (1 + 1e-7)


def test_rotor_minimum_energy_with_viscous_friction():
    # tau = J qdd + b qd; Euler-Lagrange: q = c0 + c1 t + c2 e^(l t) + c3 e^(-l t), l = b / J,
    # whose torque is b c1 + 2 b l c2 e^(l t) (the e^(-l t) term is a free motion)
    b, T = 0.5, 1.0
    lam = b / J
    A = np.array([[1, 0, 1, 1], [0, 1, lam, -lam],
                  [1, T, np.exp(lam * T), np.exp(-lam * T)], [0, 1, lam * np.exp(lam * T), -lam * np.exp(-lam * T)]])
    c = np.linalg.solve(A, [0.0, 0.0, DQ, 0.0])
    beta, gamma = b * c[1], 2 * b * lam * c[2]
    E = beta**2 * T + 2 * beta * gamma * np.expm1(lam * T) / lam + gamma**2 * np.expm1(2 * lam * T) / (2 * lam)
    result = optimal.minimum_energy(rotor(viscous=b), [0.0], [DQ], T)
    assert result.energy == pytest.approx(E, rel=1e-7)


# ---- the lecture's 2R ----
def test_minimum_time_is_bang_bang_and_beats_the_scaled_cubic(planar_2r, fastest):
    assert fastest.solver_stats["success"]
    assert fastest.duration < scaled_cubic_duration(planar_2r)
    assert np.all(np.abs(fastest.tau) <= TAU_MAX * (1 + 1e-7))
    # at least one joint at its limit at every sample (bang-bang), all but a few exactly
    saturation = (np.abs(fastest.tau) / TAU_MAX).max(axis=1)
    assert saturation.min() > 0.97
    assert np.mean(saturation > 1 - 1e-3) > 0.9
    # the limits hold between the samples too, up to the discretization
    assert fastest.solver_stats["max_torque_violation"] < 0.005 * TAU_MAX.min()


def test_minimum_time_converges_with_the_mesh(planar_2r, fastest):
    finer = optimal.minimum_time(planar_2r, Q0, Q1, TAU_MAX, nodes=81, initial=fastest.trajectory)
    assert finer.duration == pytest.approx(fastest.duration, rel=1e-3)
    assert finer.solver_stats["max_torque_violation"] < fastest.solver_stats["max_torque_violation"]


def test_result_is_a_consistent_motion(planar_2r, fastest):
    r = fastest
    K = r.solver_stats["nodes"] - 1
    assert r.t.shape == (3 * K,) and r.q.shape == r.tau.shape == (3 * K, 2)
    assert np.all(np.diff(r.t) >= 0) and r.t[0] == 0.0 and r.t[-1] == pytest.approx(r.duration)
    np.testing.assert_allclose(r.q[[0, -1]], [Q0, Q1], atol=1e-12)
    np.testing.assert_allclose(r.qd[[0, -1]], 0.0, atol=1e-12)
    np.testing.assert_allclose(planar_2r.inverse_dynamics(r.q, r.qd, r.qdd), r.tau, rtol=1e-12, atol=1e-12)
    # the continuous trajectory passes through the samples (right limits at the nodes)
    q, qd, _ = r.trajectory.sample(r.t)
    np.testing.assert_allclose(q, r.q, atol=1e-12)
    np.testing.assert_allclose(qd, r.qd, atol=1e-10)
    assert r.energy == pytest.approx(optimal.energy(planar_2r, r.trajectory, subdivisions=1), rel=1e-12)


def test_minimum_energy_beats_the_cubic(planar_2r):
    T = 1.0
    result = optimal.minimum_energy(planar_2r, Q0, Q1, T, tau_max=TAU_MAX)
    assert result.solver_stats["success"] and result.duration == T
    assert result.energy < cubic_energy(planar_2r, T)
    assert np.all(np.abs(result.tau) <= TAU_MAX * (1 + 1e-7))
    finer = optimal.minimum_energy(planar_2r, Q0, Q1, T, tau_max=TAU_MAX, nodes=81, initial=result.trajectory)
    assert finer.energy == pytest.approx(result.energy, rel=1e-3)
    # the torques drive the robot from rest at Q0 to rest at Q1 (open loop, RK4)
    t = finer.trajectory.times(4001)
    tau = planar_2r.inverse_dynamics(*finer.trajectory.sample(t))
    sim = rd.simulate(planar_2r, np.concatenate([Q0, [0.0, 0.0]]), T, dt=T / 4000,
                      control=rd.control.OpenLoop(tau, t))
    np.testing.assert_allclose(sim.x[-1], np.concatenate([Q1, [0.0, 0.0]]), atol=1e-3)


def test_minimum_energy_weight(planar_2r):
    T, R = 0.8, np.diag([1.0, 25.0])
    plain = optimal.minimum_energy(planar_2r, Q0, Q1, T)
    weighted = optimal.minimum_energy(planar_2r, Q0, Q1, T, R=R)
    # the weighted optimum spends less on joint 2 and its objective is int tau^T R tau dt
    share = [optimal.energy(planar_2r, r.trajectory, R=np.diag([0.0, 1.0])) for r in (plain, weighted)]
    assert share[1] < share[0]
    assert weighted.solver_stats["objective"] == pytest.approx(optimal.energy(planar_2r, weighted.trajectory, R=R),
                                                               rel=1e-3)
    assert optimal.energy(planar_2r, weighted.trajectory, R=R) < optimal.energy(planar_2r, plain.trajectory, R=R)


# ---- the exact derivatives ----
@pytest.mark.parametrize("continuous", [False, True])
def test_transcription_jacobian_against_central_differences(continuous):
    robot = rd.models.planar_2r()
    robot.set_motors(rotor_inertia=[2e-4, 1e-4], gear_ratio=[50, 40])
    robot.set_friction(viscous=[0.3, 0.2])
    tr = optimal._Transcription(robot, Q0, Q1, 4, np.array([3.0, np.inf]), continuous=continuous)
    x = tr.initial(rd.trajectory.cubic(Q0, Q1, 0.7), 0.7) + 0.05 * np.random.default_rng(1).standard_normal(tr.n)
    g, jac, rows, cols, _, _ = tr.constraints(TAU_MAX, -TAU_MAX)
    analytic = np.zeros((g(x).size, tr.n))
    analytic[rows, cols] = jac(x)
    R = np.array([[2.0, 0.3], [0.3, 1.0]])
    gradient = tr.energy(x, R)[1]
    h = 1e-6
    for i in range(tr.n):
        e = np.zeros(tr.n)
        e[i] = h
        column = (g(x + e) - g(x - e)) / (2 * h)
        assert np.abs(column - analytic[:, i]).max() < 1e-6 * max(np.abs(analytic).max(), 1.0)
        derivative = (tr.energy(x + e, R)[0] - tr.energy(x - e, R)[0]) / (2 * h)
        assert derivative == pytest.approx(gradient[i], rel=1e-6, abs=1e-6)


def test_the_solver_uses_the_analytic_derivatives():
    robot = rd.models.planar_2r()

    def refuse(*args):
        raise RuntimeError("inverse_dynamics_derivatives called")

    robot.inverse_dynamics_derivatives = refuse
    with pytest.raises(RuntimeError, match="inverse_dynamics_derivatives called"):
        optimal.minimum_time(robot, Q0, Q1, TAU_MAX, nodes=5)


# ---- errors ----
def test_infeasible_bounds(planar_2r):
    # holding link 1 horizontal needs g1 = 9.81 N m
    with pytest.raises(ValueError, match="infeasible bounds: holding q_goal"):
        optimal.minimum_time(planar_2r, Q0, Q1, [5.0, 10.0])
    T_min = 2.0 * np.sqrt(DQ * J / TAU_1)
    with pytest.raises(ValueError, match="infeasible bounds"):
        optimal.minimum_energy(rotor(), [0.0], [DQ], 0.8 * T_min, tau_max=TAU_1)


def test_errors(planar_2r):
    with pytest.raises(ValueError, match="finite torque limits"):
        optimal.minimum_time(planar_2r, Q0, Q1, [np.inf, 10.0])
    with pytest.raises(ValueError, match="equal"):
        optimal.minimum_time(planar_2r, Q0, Q0, TAU_MAX)
    with pytest.raises(ValueError, match="q_goal has shape"):
        optimal.minimum_energy(planar_2r, Q0, [0.0], 1.0)
    with pytest.raises(ValueError, match="duration"):
        optimal.minimum_energy(planar_2r, Q0, Q1, -1.0)
    with pytest.raises(ValueError, match="positive definite"):
        optimal.minimum_energy(planar_2r, Q0, Q1, 1.0, R=[1.0, -1.0])
    with pytest.raises(ValueError, match="nodes"):
        optimal.minimum_time(planar_2r, Q0, Q1, TAU_MAX, nodes=1)
    with pytest.raises(ValueError, match="initial runs from"):
        optimal.minimum_energy(planar_2r, Q0, Q1, 1.0, initial=rd.trajectory.cubic(Q1, Q0, 1.0))
    with pytest.raises(ValueError, match="tau_min needs tau_max"):
        optimal.minimum_energy(planar_2r, Q0, Q1, 1.0, tau_min=-5.0)
