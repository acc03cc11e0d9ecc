"""The Coriolis matrix S(q, qd) of the Christoffel symbols and Mdot = S + S^T: the identities
that define them (c = S qd, Mdot - 2 S skew, S(q, x) y = S(q, y) x, Mdot against central
differences of M) on random trees, the Panda and the UR5, with motors and behind coordinate
maps; and Pinocchio's computeCoriolisMatrix, which is Christoffel-consistent too."""

import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from random_urdf import case_id, random_state

CASES = [(n, seed, branched) for n in (1, 2, 3, 7, 12, 30) for branched in (False, True) for seed in (0,)]
STATES = 3


def with_motors(robot):
    """The robot with coupled motors: a constant B_m, which S and Mdot must not see."""
    N = robot.dof
    robot.set_transmission(np.eye(N) + 0.2 * np.eye(N, k=1), rotor_inertia=np.full(N, 0.01))
    return robot


@pytest.fixture(scope="module", params=["panda", "ur5", "panda-rotors", "ur5-motors", *CASES], ids=case_id)
def robot(request, oracle_robot):
    if request.param == "panda-rotors":
        # rotor bodies behind a coordinate map; S = T^T S_tree T cancels terms of order n_r^3, so
        # moderate gear ratios keep the rounding of S qd under 1e-12 |S| |qd|
        panda = oracle_robot("panda").robot
        return panda.with_rotor_bodies(np.full(7, 1e-4), np.linspace(5.0, 10.0, 7), rotor_mass=0.3)
    if request.param == "ur5-motors":
        return with_motors(oracle_robot("ur5").robot)
    return oracle_robot(request.param).robot


def states(robot, seed=0, count=STATES):
    rng = np.random.default_rng(seed)
    return [random_state(robot, rng) for _ in range(count)]


def assert_products_close(assert_close, quantity, actual, expected, S, x):
    """actual = expected for products S x, to 1e-12 relative to |S| |x| (gear ratios make S @ x cancel)."""
    scale = max(1.0, np.linalg.norm(S) * np.linalg.norm(x))
    assert_close(quantity, actual / scale, expected / scale, 1e-12)


def test_factorizes_c(robot, assert_close):
    for x in states(robot):
        S = robot.coriolis_matrix(x["q"], x["qd"])
        assert_products_close(assert_close, "coriolis_matrix qd = coriolis", S @ x["qd"],
                              robot.coriolis(x["q"], x["qd"]), S, x["qd"])


def test_mdot_minus_2s_is_skew(robot):
    for x in states(robot):
        S = robot.coriolis_matrix(x["q"], x["qd"])
        K = robot.mass_matrix_derivative(x["q"], x["qd"]) - 2.0 * S
        assert np.abs(K + K.T).max() <= 1e-12 * max(1.0, np.abs(S).max())


def test_symmetric_in_the_velocities(robot, assert_close):
    # S(q, x) y = S(q, y) x: the Christoffel symbols c_kij are symmetric in i, j; with Mdot = S + S^T
    # this singles out the Christoffel factorization
    rng = np.random.default_rng(1)
    for x in states(robot):
        a, b = rng.normal(size=(2, robot.dof))
        Sa = robot.coriolis_matrix(x["q"], a)
        assert_products_close(assert_close, "S(q, a) b = S(q, b) a", Sa @ b, robot.coriolis_matrix(x["q"], b) @ a,
                              Sa, b)


def test_mdot_against_central_differences(robot, assert_close):
    h = 1e-6
    for x in states(robot):
        q, qd = x["q"], x["qd"]
        expected = (robot.mass_matrix(q + h * qd) - robot.mass_matrix(q - h * qd)) / (2.0 * h)
        assert_close("mass_matrix_derivative (central differences)", robot.mass_matrix_derivative(q, qd), expected,
                     1e-7)


def test_times_matches_the_matrix(robot, assert_close):
    from robodyn import _core

    rng = np.random.default_rng(2)
    for x in states(robot):
        qd_r = rng.normal(size=robot.dof)
        S = robot.coriolis_matrix(x["q"], x["qd"])
        actual = _core.coriolis_matrix_times(robot._model, _core.Data(robot._model), x["q"], x["qd"], qd_r)
        assert_products_close(assert_close, "coriolis_matrix_times", actual, S @ qd_r, S, qd_r)


def test_batches(robot):
    xs = states(robot)
    Q, QD = np.stack([x["q"] for x in xs]), np.stack([x["qd"] for x in xs])
    S, Mdot = robot.coriolis_matrix(Q, QD), robot.mass_matrix_derivative(Q, QD)
    assert S.shape == Mdot.shape == (len(xs), robot.dof, robot.dof)
    for t, x in enumerate(xs):
        np.testing.assert_array_equal(S[t], robot.coriolis_matrix(x["q"], x["qd"]))
        np.testing.assert_array_equal(Mdot[t], robot.mass_matrix_derivative(x["q"], x["qd"]))


@pytest.fixture(scope="module", params=["panda", "ur5", *CASES], ids=case_id)
def pair(request, oracle_robot):
    """A robot and the Pinocchio oracle of the same URDF."""
    made = oracle_robot(request.param)
    return made.robot, made.pinocchio()


def test_against_pinocchio(pair, assert_close):
    robot, pinocchio = pair
    idx = pinocchio.idx_v
    for x in states(robot, seed=3):
        C = pin.computeCoriolisMatrix(pinocchio.model, pinocchio.data, pinocchio.config(x["q"]),
                                      pinocchio.tangent(x["qd"]))
        C = np.reshape(C, (robot.dof, robot.dof))[np.ix_(idx, idx)]
        assert_close("coriolis_matrix (Pinocchio)", robot.coriolis_matrix(x["q"], x["qd"]), C, 1e-10)


def test_closed_form_2r(assert_close):
    # docs/math.md §1.1: S = a2 s2 [[-qd2, -(qd1 + qd2)], [qd1, 0]] is the Christoffel matrix of the 2R
    m1, m2, l1, l2 = 2.0, 1.0, 0.5, 0.5
    robot = rd.Robot(gravity=(0.0, -9.81, 0.0))
    rod = lambda m, l: np.diag([0.0, m * l * l / 12.0, m * l * l / 12.0])
    robot.add_body("link1", mass=m1, com=(l1 / 2, 0, 0), inertia=rod(m1, l1))
    origin = np.eye(4)
    origin[0, 3] = l1
    robot.add_body("link2", parent="link1", origin=origin, mass=m2, com=(l2 / 2, 0, 0), inertia=rod(m2, l2))
    q, qd = np.array([0.3, -1.1]), np.array([0.7, 1.9])
    a2 = m2 * l1 * l2 / 2
    expected = a2 * np.sin(q[1]) * np.array([[-qd[1], -(qd[0] + qd[1])], [qd[0], 0.0]])
    assert_close("coriolis_matrix (2R closed form)", robot.coriolis_matrix(q, qd), expected, 1e-14)


def test_checked_inputs(robot):
    N = robot.dof
    with pytest.raises(ValueError, match="qd"):
        robot.coriolis_matrix(np.zeros(N), np.zeros(N + 1))
    with pytest.raises(ValueError, match="q"):
        robot.mass_matrix_derivative(np.full(N, np.nan), np.zeros(N))
