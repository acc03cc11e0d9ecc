"""Motors behind gears and coupled transmissions (docs/math.md §2). The API of motors and friction:

    import numpy as np
    import robodyn as rd

    robot = rd.models.planar_2r()
    robot.set_motors(rotor_inertia=[2e-4, 1e-4], gear_ratio=[100, 80])   # B_m = diag(I_m n_r^2)
    robot.set_friction(viscous=0.4, coulomb=[1.0, 0.8], coulomb_negative=[0.9, 0.7],
                       breakaway=1.5, stribeck_velocity=1e-3)
    q, qd, qdd = np.array([0.1, 0.2]), np.array([0.5, -0.3]), np.array([1.0, 0.0])
    tau = robot.inverse_dynamics(q, qd, qdd)      # (M + B_m) qdd + c + g + tau_f(qd)
    tau_m = robot.motor_torque(tau)               # Gamma^-T tau, here tau / n_r
    side = robot.motor_side(q)                    # I_m + m_ii(q) / n_r^2 at q, min/max over the limits
    print(side.inertia, side.minimum, side.maximum)
    held = robot.forward_dynamics_stiction(q, [0.0, 0.0], robot.gravity_torque(q) + [1.2, 0.0])
    print(held.qdd, held.friction, held.stuck)    # held: 1.2 is under joint 1's break-away level
    robot.set_transmission([[100, 0], [80, 80]])  # theta_m = Gamma q: B_m = Gamma^T I_m Gamma
    print(robot.reflected_inertia, robot.forward_dynamics(q, qd, tau))   # CRBA + Cholesky now
    robot.set_friction(viscous=0.4, coulomb=1.0, breakaway=1.5, stribeck_velocity=1e-3,
                       model="lugre", sigma0=1e5, sigma1=np.sqrt(1e5))
    z = np.zeros(2)                               # LuGre states, integrated alongside q and qd
    print(robot.lugre_state_derivative(qd, z), robot.lugre_friction(qd, z))

Oracles: Pinocchio with `armature` = diag(B_m) on the Panda and random URDFs; closed forms (one
joint with a rotor, the 2R arm's m_11(q2)); the motor-side equation of docs/math.md §2; B_m and the
torque map of a coupled transmission; forward ∘ inverse = identity with motors and friction.
"""

import textwrap

import numpy as np
import pytest

import robodyn as rd
from random_urdf import random_gravity, random_state

RNG_SEED = 7


def rotor_parameters(n, seed):
    """Random rotor inertias I_m (> 0) and gear ratios n_r (signed, |n_r| >= 5)."""
    rng = np.random.default_rng(seed)
    return rng.uniform(1e-5, 1e-3, n), rng.choice([-1.0, 1.0], n) * rng.uniform(5.0, 150.0, n)


def rigid_mass_matrix(robot, q):
    """M(q) without the rotors."""
    return robot.mass_matrix(q) - robot.reflected_inertia


# ---- Pinocchio with armature as oracle ----

def with_rotors(made, seed):
    """(robot, Pinocchio oracle): random rotors on the robot, their I_m n_r^2 as the oracle's armature."""
    robot = made.robot
    I_m, n_r = rotor_parameters(robot.dof, seed)
    robot.set_motors(rotor_inertia=I_m, gear_ratio=n_r)
    pin = made.pinocchio()
    armature = np.zeros(pin.model.nv)
    armature[pin.idx_v] = I_m * n_r**2
    pin.model.armature = armature
    return robot, pin


ORACLE_CASES = [(3, 0, False), (6, 1, False), (8, 0, True), (12, 1, True)]


@pytest.fixture(params=["panda", *ORACLE_CASES], ids=str)
def pair(request, oracle_robot):
    if request.param == "panda":
        return with_rotors(oracle_robot("panda"), seed=1)
    n, seed, branched = request.param
    return with_rotors(oracle_robot(request.param, gravity=random_gravity(np.random.default_rng([n, seed]))), seed=n)


def test_rotor_terms_match_pinocchio_armature(pair, assert_close):
    robot, pin = pair
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(3):
        x = random_state(robot, rng)
        q, qd, qdd, tau = x["q"], x["qd"], x["qdd"], x["tau"]
        assert_close("motors: M + B_m", robot.mass_matrix(q), pin.mass_matrix(q))
        assert_close("motors: rnea", robot.inverse_dynamics(q, qd, qdd), pin.inverse_dynamics(q, qd, qdd))
        for method in ("auto", "aba", "cholesky"):
            assert_close(f"motors: forward[{method}]", robot.forward_dynamics(q, qd, tau, method=method),
                         pin.forward_dynamics(q, qd, tau))


def test_reflected_inertia_of_plain_gears(pair):
    robot, _ = pair
    I_m, n_r = robot.rotor_inertia, np.diag(robot.transmission)
    np.testing.assert_array_equal(robot.transmission, np.diag(n_r))
    np.testing.assert_allclose(robot.reflected_inertia, np.diag(I_m * n_r**2), rtol=1e-15)


# ---- closed forms ----

def single_joint(I_link=0.3, mass=2.0, gravity=(0.0, 0.0, -9.81)):
    """A body turning about the vertical z axis through its CoM (no gravity torque)."""
    robot = rd.Robot(gravity=gravity)
    robot.add_body("link", mass=mass, inertia=np.diag([0.1, 0.2, I_link]))
    return robot


def test_single_revolute_joint_with_rotor():
    robot = single_joint()
    robot.set_motors(rotor_inertia=1e-4, gear_ratio=50.0)
    J = 0.3 + 1e-4 * 50.0**2
    assert robot.mass_matrix([0.4])[0, 0] == pytest.approx(J, rel=1e-14)
    assert robot.inverse_dynamics([0.4], [3.0], [2.0])[0] == pytest.approx(J * 2.0, rel=1e-14)
    assert robot.forward_dynamics([0.4], [3.0], [1.5])[0] == pytest.approx(1.5 / J, rel=1e-14)
    # the motor turns n_r times faster with torque tau / n_r; its kinetic energy adds 1/2 I_m (n_r qd)^2
    assert robot.motor_torque([J * 2.0])[0] == pytest.approx(J * 2.0 / 50.0, rel=1e-14)
    assert robot.kinetic_energy([0.4], [3.0]) == pytest.approx(0.5 * J * 9.0, rel=1e-14)


def planar_2r_coefficients(m1=2.0, m2=1.0, l1=0.5, l2=0.5):
    """a1, a2, a3 of the planar 2R of docs/math.md §1.1 with uniform thin rods (rd.models.planar_2r defaults)."""
    d1, d2, I1, I2 = l1 / 2, l2 / 2, m1 * l1**2 / 12, m2 * l2**2 / 12
    return I1 + m1 * d1**2 + I2 + m2 * d2**2 + m2 * l1**2, m2 * l1 * d2, I2 + m2 * d2**2


def test_motor_side_of_the_2r_arm_over_a_full_turn():
    # m11 = a1 + 2 a2 cos q2 ranges over [a1 - 2 a2, a1 + 2 a2] (q2 = pi, 0); m22 = a3 is constant
    robot = rd.models.planar_2r()
    I_m, n_r = np.array([2e-4, 1e-4]), np.array([100.0, -80.0])
    robot.set_motors(rotor_inertia=I_m, gear_ratio=n_r)
    a1, a2, a3 = planar_2r_coefficients()
    side = robot.motor_side([0.3, 1.1])
    np.testing.assert_allclose(side.inertia, I_m + np.array([a1 + 2 * a2 * np.cos(1.1), a3]) / n_r**2, rtol=1e-13)
    np.testing.assert_allclose(side.minimum, I_m + np.array([a1 - 2 * a2, a3]) / n_r**2, rtol=1e-12)
    np.testing.assert_allclose(side.maximum, I_m + np.array([a1 + 2 * a2, a3]) / n_r**2, rtol=1e-12)
    assert abs(np.cos(side.q_minimum[0, 1]) + 1.0) < 1e-10
    assert abs(np.cos(side.q_maximum[0, 1]) - 1.0) < 1e-10


def test_motor_side_range_within_limits():
    robot = rd.models.planar_2r()
    robot.set_motors(rotor_inertia=[2e-4, 1e-4], gear_ratio=[100.0, 80.0])
    a1, a2, a3 = planar_2r_coefficients()
    side = robot.motor_side(lower=[-1.0, 0.5], upper=[1.0, 2.0])
    assert side.inertia is None
    assert side.minimum[0] == pytest.approx(2e-4 + (a1 + 2 * a2 * np.cos(2.0)) / 100.0**2, rel=1e-12)
    assert side.maximum[0] == pytest.approx(2e-4 + (a1 + 2 * a2 * np.cos(0.5)) / 100.0**2, rel=1e-12)
    np.testing.assert_allclose([side.q_minimum[0, 1], side.q_maximum[0, 1]], [2.0, 0.5], atol=1e-12)


def test_motor_side_equation_of_math_md(pair):
    # (I_m,i + m_ii/n_r,i^2) thetadd_m,i + (1/n_r,i)(sum_{j != i} m_ij qdd_j + c_i + g_i) = tau_m,i
    robot, _ = pair
    rng = np.random.default_rng(RNG_SEED)
    n_r = np.diag(robot.transmission)
    for _ in range(3):
        x = random_state(robot, rng)
        q, qd, qdd = x["q"], x["qd"], x["qdd"]
        M = rigid_mass_matrix(robot, q)
        coupling = (M - np.diag(np.diag(M))) @ qdd + robot.nonlinear_effects(q, qd)
        lhs = robot.motor_side(q, search=False).inertia * n_r * qdd + coupling / n_r
        tau = robot.inverse_dynamics(q, qd, qdd) - robot.friction_torque(qd)
        np.testing.assert_allclose(lhs, robot.motor_torque(tau), rtol=1e-10, atol=1e-10 * np.abs(lhs).max())


def test_motor_side_search_brackets_every_sample(oracle_robot):
    robot = oracle_robot("panda").robot
    robot.set_motors(rotor_inertia=1e-4, gear_ratio=[160, 160, 160, 160, 100, 100, 100])
    side = robot.motor_side(samples=300)
    lower, upper = robot.limits.lower, robot.limits.upper
    Q = np.random.default_rng(3).uniform(lower, upper, (200, robot.dof))
    values = robot.motor_side(Q, search=False).inertia
    assert np.all(values >= side.minimum * (1 - 1e-12)) and np.all(values <= side.maximum * (1 + 1e-12))
    for q_at, extreme in ((side.q_minimum, side.minimum), (side.q_maximum, side.maximum)):
        assert np.all((q_at >= lower) & (q_at <= upper))
        np.testing.assert_allclose(np.diag(robot.motor_side(q_at, search=False).inertia), extreme, rtol=1e-14)


# ---- coupled transmissions ----

def wrist():
    """A 3-dof wrist: three revolute joints about z, y, z with offsets and inertias."""
    robot = rd.Robot(gravity=(0.0, -9.81, 0.0))
    T = np.eye(4)
    T[2, 3] = 0.1
    robot.add_body("w1", axis=(0, 0, 1), mass=1.0, com=(0.02, 0, 0.05), inertia=np.diag([0.01, 0.012, 0.008]))
    robot.add_body("w2", parent="w1", axis=(0, 1, 0), origin=T, mass=0.7, com=(0, 0.01, 0.04),
                   inertia=np.diag([0.004, 0.005, 0.003]))
    robot.add_body("w3", parent="w2", axis=(0, 0, 1), origin=T, mass=0.4, com=(0.01, 0, 0.03),
                   inertia=np.diag([0.002, 0.002, 0.001]))
    return robot


# a wrist differential: motors 2 and 3 each drive joints 2 and 3 together
GAMMA = np.array([[100.0, 0.0, 0.0], [0.0, 60.0, 60.0], [0.0, -60.0, 60.0]])
ROTORS = np.array([3e-4, 1e-4, 1.5e-4])


def test_coupled_transmission_reflected_inertia_and_torques():
    robot = wrist()
    rigid = [robot.mass_matrix(q) for q in ([0.1, 0.2, 0.3], [-1.0, 0.5, 2.0])]
    robot.set_transmission(GAMMA, rotor_inertia=ROTORS)
    B_m = GAMMA.T @ np.diag(ROTORS) @ GAMMA
    np.testing.assert_allclose(robot.reflected_inertia, B_m, rtol=1e-15)
    np.testing.assert_array_equal(robot.transmission, GAMMA)
    np.testing.assert_array_equal(robot.rotor_inertia, ROTORS)
    for q, M in zip(([0.1, 0.2, 0.3], [-1.0, 0.5, 2.0]), rigid):
        np.testing.assert_allclose(robot.mass_matrix(q), M + B_m, rtol=1e-14)
    tau_m = np.random.default_rng(2).normal(size=(5, 3))
    tau = robot.joint_torque(tau_m)
    np.testing.assert_allclose(tau, (GAMMA.T @ tau_m.T).T, rtol=1e-15)
    np.testing.assert_allclose(robot.motor_torque(tau), tau_m, rtol=1e-13)
    np.testing.assert_allclose(robot.joint_torque(tau_m[0]), tau[0], rtol=1e-15)
    # the motors deliver the joints' power: tau_m . thetad_m = tau . qd
    qd = np.array([0.3, -1.2, 0.7])
    assert tau_m[0] @ (GAMMA @ qd) == pytest.approx(tau[0] @ qd, rel=1e-13)


def test_coupled_transmission_motor_side_and_forward_dynamics():
    robot = wrist()
    robot.set_motors(rotor_inertia=ROTORS, gear_ratio=1.0)
    robot.set_transmission(GAMMA)
    np.testing.assert_array_equal(robot.rotor_inertia, ROTORS)
    q, qd, tau = np.array([0.4, -0.3, 1.0]), np.array([0.5, 1.0, -2.0]), np.array([1.0, -0.5, 0.2])
    G_inv = np.linalg.inv(GAMMA)
    expected = ROTORS + np.diag(G_inv.T @ rigid_mass_matrix(robot, q) @ G_inv)
    np.testing.assert_allclose(robot.motor_side(q, search=False).inertia, expected, rtol=1e-13)
    # a dense B_m is no armature: the automatic method is CRBA + Cholesky, ABA refuses
    qdd = robot.forward_dynamics(q, qd, tau)
    np.testing.assert_allclose(qdd, robot.forward_dynamics(q, qd, tau, method="cholesky"), rtol=1e-15)
    np.testing.assert_allclose(robot.inverse_dynamics(q, qd, qdd), tau, rtol=1e-12, atol=1e-14)
    with pytest.raises(ValueError, match="aba"):
        robot.forward_dynamics(q, qd, tau, method="aba")


def test_forward_inverts_inverse_with_motors_and_friction(pair, assert_close):
    robot, _ = pair
    n = robot.dof
    robot.set_friction(viscous=0.3, coulomb=np.linspace(0.5, 1.5, n), coulomb_negative=0.8, breakaway=2.0,
                       stribeck_velocity=0.05, smoothing=0.01)
    rng = np.random.default_rng(RNG_SEED)
    states = [random_state(robot, rng) for _ in range(3)]
    Q, QD, QDD = (np.stack([x[key] for x in states]) for key in ("q", "qd", "qdd"))
    tau = robot.inverse_dynamics(Q, QD, QDD)
    for method in ("auto", "aba", "cholesky"):
        assert_close(f"motors + friction: forward o inverse [{method}]", robot.forward_dynamics(Q, QD, tau, method),
                     QDD, tol=1e-9)
    robot.set_transmission(np.eye(n) * 40.0 + np.triu(np.full((n, n), 5.0), 1))
    tau = robot.inverse_dynamics(Q, QD, QDD)
    assert_close("coupled motors + friction: forward o inverse", robot.forward_dynamics(Q, QD, tau), QDD, tol=1e-9)


# ---- bad input ----

def test_bad_motor_parameters_raise_value_error():
    robot = wrist()
    with pytest.raises(ValueError, match="rotor inertia.*positive"):
        robot.set_motors(rotor_inertia=[1e-4, -1e-4, 1e-4], gear_ratio=50.0)
    with pytest.raises(ValueError, match="gear_ratio of joint 'w2_joint' must be non-zero"):
        robot.set_motors(rotor_inertia=1e-4, gear_ratio=[50.0, 0.0, 50.0])
    with pytest.raises(ValueError, match="rotor_inertia has shape"):
        robot.set_motors(rotor_inertia=[1e-4, 1e-4], gear_ratio=50.0)
    with pytest.raises(ValueError, match="gear_ratio must be finite"):
        robot.set_motors(rotor_inertia=1e-4, gear_ratio=[50.0, np.nan, 50.0])
    with pytest.raises(ValueError, match="call set_motors first"):
        robot.set_transmission(GAMMA)
    with pytest.raises(ValueError, match="singular"):
        robot.set_transmission([[1.0, 0.0, 0.0], [0.0, 2.0, 2.0], [0.0, 1.0, 1.0]], rotor_inertia=1e-4)
    with pytest.raises(ValueError, match=r"Gamma has shape \(2, 3\)"):
        robot.set_transmission(GAMMA[:2], rotor_inertia=1e-4)
    assert not np.any(robot.reflected_inertia)  # nothing was set
    robot.set_motors(rotor_inertia=1e-4, gear_ratio=50.0)
    with pytest.raises(ValueError, match=r"tau has shape \(2,\)"):
        robot.motor_torque([1.0, 2.0])
    with pytest.raises(ValueError, match="tau_m must be finite"):
        robot.joint_torque([1.0, np.inf, 2.0])
    with pytest.raises(ValueError, match="prismatic joint 'b_joint' has no limits"):
        slider = rd.Robot()
        slider.add_body("b", joint="prismatic", mass=1.0)
        slider.motor_side()


def test_the_example_of_this_docstring_runs(capsys):
    example = __doc__.split("friction:\n", 1)[1].split("\nOracles", 1)[0]
    exec(textwrap.dedent(example), {})
    assert "[ True  True]" in capsys.readouterr().out
