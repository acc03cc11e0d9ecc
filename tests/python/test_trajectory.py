"""Rest-to-rest trajectories: closed forms of the polynomials and trapezoids, velocities and
accelerations against central differences of the positions, sampling shapes, uniform scaling."""

import numpy as np
import pytest

import robodyn as rd

Q0, Q1 = np.array([-np.pi / 2, 0.0, 0.3]), np.array([0.0, np.pi / 2, 0.3])


def check_derivatives(traj, h=1e-6):
    """qd and qdd match central differences of q and qd inside every smooth piece."""
    edges = traj.breakpoints
    t = np.concatenate([np.linspace(a + 1e-3 * (b - a), b - 1e-3 * (b - a), 7) for a, b in zip(edges[:-1], edges[1:])])
    q_p, qd_p, _ = traj.sample(t + h)
    q_m, qd_m, _ = traj.sample(t - h)
    _, qd, qdd = traj.sample(t)
    scale_v, scale_a = max(np.abs(qd).max(), 1.0), max(np.abs(qdd).max(), 1.0)
    assert np.abs((q_p - q_m) / (2 * h) - qd).max() < 1e-7 * scale_v
    assert np.abs((qd_p - qd_m) / (2 * h) - qdd).max() < 1e-7 * scale_a


@pytest.mark.parametrize("make", [rd.trajectory.cubic, rd.trajectory.quintic])
def test_polynomials_rest_to_rest(make):
    T = 0.5
    traj = make(Q0, Q1, duration=T)
    q, qd, qdd = traj.sample(np.array([0.0, T]))
    np.testing.assert_allclose(q, [Q0, Q1], atol=1e-15)
    np.testing.assert_allclose(qd, 0.0, atol=1e-14)
    check_derivatives(traj)
    # the midpoint is halfway, with the peak velocity
    q_mid, qd_mid, qdd_mid = traj.sample(T / 2)
    peak = 1.5 if make is rd.trajectory.cubic else 15.0 / 8.0
    np.testing.assert_allclose(q_mid, (Q0 + Q1) / 2, atol=1e-15)
    np.testing.assert_allclose(qd_mid, peak * (Q1 - Q0) / T, rtol=1e-14)
    np.testing.assert_allclose(qdd_mid, 0.0, atol=1e-12)


def test_boundary_accelerations():
    T, dq = 0.5, Q1 - Q0
    _, _, qdd = rd.trajectory.cubic(Q0, Q1, T).sample(np.array([0.0, T]))
    np.testing.assert_allclose(qdd, [6 * dq / T**2, -6 * dq / T**2], rtol=1e-14, atol=1e-14)
    _, _, qdd = rd.trajectory.quintic(Q0, Q1, T).sample(np.array([0.0, T]))
    np.testing.assert_allclose(qdd, 0.0, atol=1e-12)


def test_sample_shapes_and_rest_outside():
    traj = rd.trajectory.cubic(Q0, Q1, 2.0)
    q, qd, qdd = traj.sample(0.3)
    assert q.shape == qd.shape == qdd.shape == (3,)
    q, qd, qdd = traj.sample(np.linspace(-1.0, 3.0, 9))
    assert q.shape == (9, 3)
    np.testing.assert_array_equal(q[0], Q0)
    np.testing.assert_array_equal(q[-1], Q1)
    assert not qd[[0, -1]].any() and not qdd[[0, -1]].any()
    assert traj.duration == 2.0 and traj.dof == 3


@pytest.mark.parametrize("k", [0.4, 1.0, 2.5])
def test_scaled_is_the_same_path_in_k_times_the_time(k):
    traj = rd.trajectory.quintic(Q0, Q1, 0.8)
    slow = traj.scaled(k)
    t = np.linspace(0.0, traj.duration, 11)
    q, qd, qdd = traj.sample(t)
    q_s, qd_s, qdd_s = slow.sample(k * t)
    np.testing.assert_allclose(q_s, q, rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(qd_s, qd / k, rtol=1e-13, atol=1e-13 * np.abs(qd).max() / k)
    np.testing.assert_allclose(qdd_s, qdd / k**2, rtol=1e-13, atol=1e-13 * np.abs(qdd).max() / k**2)
    assert slow.duration == pytest.approx(k * 0.8, rel=1e-15)
    np.testing.assert_allclose(slow.breakpoints, k * traj.breakpoints)
    check_derivatives(slow)


def test_trapezoid_closed_forms():
    # one joint: a trapezoid with cruise, T = D / v + v / a; a triangle, T = 2 sqrt(D / a)
    traj = rd.trajectory.trapezoidal([0.0], [2.0], v_max=1.0, a_max=2.0)
    assert traj.duration == pytest.approx(2.0 / 1.0 + 1.0 / 2.0, rel=1e-15)
    np.testing.assert_allclose(traj.breakpoints, [0.0, 0.5, 2.0, 2.5])
    _, qd, qdd = traj.sample(np.array([0.25, 1.0, 2.25]))
    np.testing.assert_allclose(qd[:, 0], [0.5, 1.0, 0.5])
    np.testing.assert_allclose(qdd[:, 0], [2.0, 0.0, -2.0])
    check_derivatives(traj)
    tri = rd.trajectory.trapezoidal([1.0], [0.5], v_max=10.0, a_max=2.0)
    assert tri.duration == pytest.approx(2 * np.sqrt(0.5 / 2.0), rel=1e-15)
    assert tri.sample(tri.duration / 2)[1][0] == pytest.approx(-np.sqrt(0.5 * 2.0), rel=1e-14)
    check_derivatives(tri)


def test_trapezoid_synchronized_straight_line_within_limits():
    v_max, a_max = np.array([1.0, 2.0, 1.0]), np.array([3.0, 1.0, 1.0])
    traj = rd.trajectory.trapezoidal(Q0, Q1, v_max, a_max)
    t = traj.times(2001)
    q, qd, qdd = traj.sample(t)
    moving = Q1 != Q0
    s = (q[:, moving] - Q0[moving]) / (Q1 - Q0)[moving]
    np.testing.assert_allclose(s, s[:, :1].repeat(moving.sum(), axis=1), atol=1e-14)
    assert np.all(np.abs(qd) <= v_max * (1 + 1e-12)) and np.all(np.abs(qdd) <= a_max * (1 + 1e-12))
    # joint 1 (|dq| / v = 0.785 s at 2 rad/s, |dq| / a = 1.57 at 1 rad/s^2) binds both limits
    assert np.abs(qdd[:, 1]).max() == pytest.approx(a_max[1], rel=1e-12)
    check_derivatives(traj)
    longer = rd.trajectory.trapezoidal(Q0, Q1, v_max, a_max, duration=2 * traj.duration)
    assert longer.duration == pytest.approx(2 * traj.duration, rel=1e-14)
    np.testing.assert_allclose(longer.sample(longer.duration)[0], Q1, atol=1e-12)
    check_derivatives(longer)


def test_trapezoid_each_joint_on_its_own():
    v_max, a_max = np.array([1.0, 2.0, 1.0]), np.array([3.0, 1.0, 1.0])
    traj = rd.trajectory.trapezoidal(Q0, Q1, v_max, a_max, synchronized=False)
    dq = np.abs(Q1 - Q0)
    ends = np.where(dq * a_max < v_max**2, 2 * np.sqrt(dq / a_max), dq / v_max + v_max / a_max)
    ends[dq == 0] = 0.0
    assert traj.duration == pytest.approx(ends.max(), rel=1e-14)
    q, qd, _ = traj.sample(ends[0] + 1e-9)
    assert q[0] == pytest.approx(Q1[0], abs=1e-8) and qd[0] == 0.0  # joint 0 has arrived and rests
    check_derivatives(traj)
    fixed = rd.trajectory.trapezoidal(Q0, Q1, v_max, a_max, duration=3.0, synchronized=False)
    np.testing.assert_allclose(fixed.sample(3.0 - 1e-12)[0], Q1, atol=1e-9)
    np.testing.assert_allclose(fixed.sample(1.5)[2][:2], 0.0)  # both cruising at mid-time


def test_piecewise_cubic_integrates_its_acceleration():
    rng = np.random.default_rng(3)
    K, N = 5, 2
    t = np.linspace(0.0, 1.0, K + 1)
    a0, a1 = rng.normal(size=(K, N)), rng.normal(size=(K, N))
    q, qd = np.zeros((K + 1, N)), np.zeros((K + 1, N))
    for k in range(K):
        h = t[k + 1] - t[k]
        q[k + 1] = q[k] + qd[k] * h + h**2 * (2 * a0[k] + a1[k]) / 6
        qd[k + 1] = qd[k] + h * (a0[k] + a1[k]) / 2
    traj = rd.trajectory.piecewise_cubic(t, q, qd, a0, a1)
    check_derivatives(traj)
    # continuous at the nodes: the left limits reach the next node
    q_left, qd_left, qdd_left = traj.sample(t[1:] - 1e-12)
    np.testing.assert_allclose(q_left, q[1:], atol=1e-10)
    np.testing.assert_allclose(qd_left, qd[1:], atol=1e-10)
    np.testing.assert_allclose(qdd_left, a1, atol=1e-9)


def test_errors():
    with pytest.raises(ValueError, match="duration"):
        rd.trajectory.cubic(Q0, Q1, duration=0.0)
    with pytest.raises(ValueError, match="q1 has shape"):
        rd.trajectory.cubic(Q0, [0.0, 1.0], duration=1.0)
    with pytest.raises(ValueError, match="finite"):
        rd.trajectory.quintic([np.nan], [1.0], duration=1.0)
    with pytest.raises(ValueError, match="v_max"):
        rd.trajectory.trapezoidal(Q0, Q1, v_max=[1.0, -1.0, 1.0], a_max=1.0)
    with pytest.raises(ValueError, match="below the fastest"):
        rd.trajectory.trapezoidal([0.0], [1.0], v_max=1.0, a_max=1.0, duration=1.5)
    with pytest.raises(ValueError, match="equal"):
        rd.trajectory.trapezoidal(Q0, Q0, v_max=1.0, a_max=1.0)
    with pytest.raises(ValueError, match="k must be"):
        rd.trajectory.cubic(Q0, Q1, 1.0).scaled(-2.0)
    with pytest.raises(ValueError, match="t must be"):
        rd.trajectory.cubic(Q0, Q1, 1.0).sample(np.ones((2, 2)))
