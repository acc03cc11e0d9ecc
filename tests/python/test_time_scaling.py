"""Uniform time scaling (docs/math.md §4.5): the law tau_s = (tau - g)/k^2 + g against the inverse
dynamics of the scaled trajectory itself, and the minimum factor on hand-made cases."""

import numpy as np
import pytest

import robodyn as rd

Q0, Q1 = np.array([-np.pi / 2, 0.0]), np.array([0.0, np.pi / 2])
TAU_MAX = np.array([20.0, 10.0])


def relative_error(a, b):
    return np.abs(a - b).max() / max(np.abs(b).max(), 1.0)


def robots():
    """The 2R of De Luca's lecture (docs/math.md, References), the same with motors (B_m scales like M), and the PUMA 560."""
    motors = rd.models.planar_2r()
    motors.set_motors(rotor_inertia=[2e-4, 1e-4], gear_ratio=[100, 80])
    return [rd.models.planar_2r(), motors, rd.models.puma560()]


@pytest.mark.parametrize("robot", robots(), ids=["planar_2r", "planar_2r_motors", "puma560"])
@pytest.mark.parametrize("k", [0.5, 1.7, 3.0])
def test_scaling_law_matches_inverse_dynamics_of_the_scaled_motion(robot, k):
    rng = np.random.default_rng(robot.dof)
    q0, q1 = rng.uniform(-1.5, 1.5, robot.dof), rng.uniform(-1.5, 1.5, robot.dof)
    traj = rd.trajectory.quintic(q0, q1, 0.6)
    t = traj.times(101)
    q, qd, qdd = traj.sample(t)
    tau, g = robot.inverse_dynamics(q, qd, qdd), robot.gravity_torque(q)
    direct = robot.inverse_dynamics(*traj.scaled(k).sample(k * t))
    assert relative_error(rd.time_scaling.scaled_torque(tau, g, k), direct) < 1e-10


def test_scaling_law_on_a_random_urdf(random_robot_urdf):
    robot = rd.Robot.from_urdf(random_robot_urdf(6, seed=11), friction=False)
    rng = np.random.default_rng(5)
    traj = rd.trajectory.cubic(rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 6), 0.4)
    t = traj.times(51)
    q, qd, qdd = traj.sample(t)
    tau, g = robot.inverse_dynamics(q, qd, qdd), robot.gravity_torque(q)
    direct = robot.inverse_dynamics(*traj.scaled(2.2).sample(2.2 * t))
    assert relative_error(rd.time_scaling.scaled_torque(tau, g, 2.2), direct) < 1e-10


def test_friction_does_not_follow_the_law():
    robot = rd.models.planar_2r()
    robot.set_friction(viscous=[1.0, 0.5])
    traj = rd.trajectory.cubic(Q0, Q1, 0.5)
    q, qd, qdd = traj.sample(traj.times(21))
    tau, g = robot.inverse_dynamics(q, qd, qdd), robot.gravity_torque(q)
    direct = robot.inverse_dynamics(*traj.scaled(2.0).sample(2.0 * traj.times(21)))
    assert relative_error(rd.time_scaling.scaled_torque(tau, g, 2.0), direct) > 1e-3


def test_minimum_factor_hand_made():
    # d = tau - g = 2 > 0 against tau_max: 1 + 2 x <= 2, x = 1/k^2 <= 1/2, k = sqrt(2)
    assert rd.time_scaling.minimum_factor([3.0], [1.0], 2.0) == pytest.approx(np.sqrt(2.0), rel=1e-15)
    # d = -6 against tau_min = -3: 1 - 6 x >= -3, x <= 2/3, k = sqrt(3/2)
    assert rd.time_scaling.minimum_factor([-5.0], [1.0], 4.0, tau_min=-3.0) == pytest.approx(np.sqrt(1.5), rel=1e-15)
    # the same torque under symmetric limits 4: 1 - 6 x >= -4, k = sqrt(6/5)
    assert rd.time_scaling.minimum_factor([-5.0], [1.0], 4.0) == pytest.approx(np.sqrt(1.2), rel=1e-15)
    # well within the limits: the motion could be faster, k < 1 (1 + 0.5 x <= 2, k = sqrt(1/2))
    assert rd.time_scaling.minimum_factor([1.5], [1.0], 2.0) == pytest.approx(np.sqrt(0.5), rel=1e-15)
    # no dynamic part at all: any speed, k = 0
    assert rd.time_scaling.minimum_factor([[1.0, -2.0]], [[1.0, -2.0]], [3.0, 3.0]) == 0.0


def test_active_constraint_names_the_deciding_sample_and_joint():
    tau = np.array([[1.0, 0.0], [8.0, -1.0], [0.0, -9.0], [2.0, 0.5]])
    g = np.array([[0.5, 0.0], [0.5, 0.0], [0.5, -1.0], [0.5, 0.0]])
    limits = np.array([5.0, 4.0])
    # ratios x: (5 - .5)/7.5 = 0.6 at (1, 0); (-4 + 1)/(-8) = 0.375 at (2, 1); the latter decides
    found = rd.time_scaling.active_constraint(tau, g, limits)
    assert (found.sample, found.joint, found.side) == (2, 1, "lower")
    assert found.factor == pytest.approx(1 / np.sqrt(0.375), rel=1e-15)
    assert found.limit == -4.0 and found.torque == pytest.approx(-4.0, rel=1e-14)
    # asymmetric: a looser lower limit moves the decision to joint 0's upper limit
    other = rd.time_scaling.active_constraint(tau, g, limits, tau_min=[-5.0, -10.0])
    assert (other.sample, other.joint, other.side) == (1, 0, "upper")
    assert other.factor == pytest.approx(1 / np.sqrt(0.6), rel=1e-15)


def test_minimum_factor_is_tight_on_the_lecture_example():
    robot = rd.models.planar_2r()
    traj = rd.trajectory.cubic(Q0, Q1, 0.5)
    t = traj.times(501)
    q, qd, qdd = traj.sample(t)
    tau, g = robot.inverse_dynamics(q, qd, qdd), robot.gravity_torque(q)
    assert np.abs(tau[:, 0]).max() > TAU_MAX[0]  # the lecture's motion violates joint 1's limit
    found = rd.time_scaling.active_constraint(tau, g, TAU_MAX)
    k = found.factor
    assert k > 1.0 and found.joint == 0
    # at k the slowed motion touches the limit and stays within it; a little faster violates it
    for factor, inside in ((k, True), (0.999 * k, False)):
        tau_s = robot.inverse_dynamics(*traj.scaled(factor).sample(factor * t))
        assert np.all(np.abs(tau_s) <= TAU_MAX * (1 + 1e-12)) == inside
    tau_k = robot.inverse_dynamics(*traj.scaled(k).sample(k * t))
    assert np.abs(tau_k).max(axis=0)[0] == pytest.approx(TAU_MAX[0], rel=1e-12)


def test_gravity_alone_beyond_a_limit():
    with pytest.raises(ValueError, match="gravity alone exceeds tau_max at sample 1, joint 0"):
        rd.time_scaling.minimum_factor([[0.0, 0.0], [5.0, 0.0]], [[0.0, 0.0], [3.0, 0.0]], 2.0)
    with pytest.raises(ValueError, match="gravity alone exceeds tau_min"):
        rd.time_scaling.minimum_factor([-3.0], [-3.0], 4.0, tau_min=-2.0)
    # gravity exactly at the limit: only motion pushing past it is hopeless
    with pytest.raises(ValueError, match="gravity alone"):
        rd.time_scaling.minimum_factor([2.5], [2.0], 2.0)
    assert rd.time_scaling.minimum_factor([1.0], [2.0], 2.0) == pytest.approx(np.sqrt(1.0 / 4.0))


def test_errors():
    with pytest.raises(ValueError, match="k must be"):
        rd.time_scaling.scaled_torque([1.0], [0.0], 0.0)
    with pytest.raises(ValueError, match="g has shape"):
        rd.time_scaling.scaled_torque([1.0, 2.0], [0.0], 2.0)
    with pytest.raises(ValueError, match="tau_max must be"):
        rd.time_scaling.minimum_factor([1.0, 2.0], [0.0, 0.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="below tau_max"):
        rd.time_scaling.minimum_factor([1.0], [0.0], 1.0, tau_min=2.0)
    with pytest.raises(ValueError, match="finite"):
        rd.time_scaling.minimum_factor([np.nan], [0.0], 1.0)
