"""Built-in models: the closed forms of docs/math.md §1.1, an independent planar Lagrangian, De Luca's lecture's
inertial-coupling structures (found by evaluating M at sampled q), the PUMA 560 against the
Robotics Toolbox's published numbers and an independent DH Newton-Euler, the example-robot-data
robots by name against Pinocchio's models of the same files, and bad inputs."""

import math
import warnings

import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from hand_models import planar_2r_closed_form

LECTURE_MODELS = ("cartesian", "cartesian_skew", "pr", "planar_2r", "articulated_3r")


def random_states(rng, n, count=5, scale=2.0):
    return [rng.uniform(-scale, scale, (3, n)) for _ in range(count)]


# ---- planar 2R: the closed form of docs/math.md §1.1 ----
def random_2r_parameters(rng):
    l1, l2 = rng.uniform(0.2, 1.5, 2)
    return dict(m1=rng.uniform(0.5, 5), m2=rng.uniform(0.5, 5), l1=l1, l2=l2, d1=rng.uniform(0, l1),
                d2=rng.uniform(0, l2), I1=rng.uniform(0.01, 0.5), I2=rng.uniform(0.01, 0.5), g0=rng.uniform(1, 20))


def test_planar_2r_matches_the_closed_form(assert_close):
    rng = np.random.default_rng(2)
    for _ in range(10):
        p = random_2r_parameters(rng)
        robot = rd.models.planar_2r(**p)
        for q, qd, qdd in random_states(rng, 2):
            M, c, g = planar_2r_closed_form(p, q, qd)
            assert_close("planar_2r M", robot.mass_matrix(q), M, 1e-12)
            assert_close("planar_2r c", robot.coriolis(q, qd), c, 1e-12)
            assert_close("planar_2r g", robot.gravity_torque(q), g, 1e-12)
            assert_close("planar_2r tau", robot.inverse_dynamics(q, qd, qdd), M @ qdd + c + g, 1e-12)


def test_planar_2r_defaults_are_the_lecture_rods(assert_close):
    defaults = dict(m1=2.0, m2=1.0, l1=0.5, d1=0.25, d2=0.25, I1=2.0 * 0.25 / 12, I2=0.25 / 12, g0=9.81)
    robot = rd.models.planar_2r()
    q, qd = np.array([-math.pi / 2, 0.3]), np.array([0.7, -1.1])
    M, c, g = planar_2r_closed_form(defaults, q, qd)
    assert_close("planar_2r M", robot.mass_matrix(q), M, 1e-12)
    assert_close("planar_2r c", robot.coriolis(q, qd), c, 1e-12)
    assert_close("planar_2r g", robot.gravity_torque(q), g, 1e-12)
    # a1 = 0.5, a2 = 0.125, a3 = 1/12 for these rods
    m12 = 1 / 12 + 0.125
    np.testing.assert_allclose(robot.mass_matrix([0.0, 0.0]), [[0.75, m12], [m12, 1 / 12]], rtol=1e-12)
    assert robot.name == "planar_2r"


# ---- planar N-R: an independent Lagrangian ----
class PlanarLagrangian:
    """The planar N-R arm by hand: CoM Jacobians of the absolute link angles theta_i."""

    def __init__(self, l, m, d, I, g0):
        self.l, self.m, self.d, self.I, self.g0 = l, m, d, I, g0
        self.n = len(l)

    def _com_jacobian(self, q, i):
        """Jv (2 x N) of CoM i; J[:, k] = d p_ci / d q_k, with theta = cumsum(q)."""
        theta = np.cumsum(q)
        reach = np.append(self.l[:i], self.d[i])  # segments from joint 0..i to CoM i
        J = np.zeros((2, self.n))
        for k in range(i + 1):
            for j in range(k, i + 1):  # segment j turns with every q_k, k <= j
                J[:, k] += reach[j] * np.array([-math.sin(theta[j]), math.cos(theta[j])])
        return J

    def _com_centripetal(self, q, qd, i):
        """J̇v q̇ of CoM i: the acceleration of CoM i at q̈ = 0."""
        theta, omega = np.cumsum(q), np.cumsum(qd)
        reach = np.append(self.l[:i], self.d[i])
        return -sum(reach[j] * omega[j] ** 2 * np.array([math.cos(theta[j]), math.sin(theta[j])]) for j in range(i + 1))

    def _omega_jacobian(self, i):
        return np.array([1.0 if k <= i else 0.0 for k in range(self.n)])

    def mass_matrix(self, q):
        M = np.zeros((self.n, self.n))
        for i in range(self.n):
            Jv, Jw = self._com_jacobian(q, i), self._omega_jacobian(i)
            M += self.m[i] * Jv.T @ Jv + self.I[i] * np.outer(Jw, Jw)
        return M

    def coriolis(self, q, qd):
        # d'Alembert: c = sum_i m_i Jv_i^T (J̇v_i q̇); planar rotation adds no gyroscopic term
        return sum(self.m[i] * self._com_jacobian(q, i).T @ self._com_centripetal(q, qd, i) for i in range(self.n))

    def gravity_torque(self, q):
        return sum(self.m[i] * self.g0 * self._com_jacobian(q, i)[1] for i in range(self.n))

    def potential_energy(self, q):
        theta = np.cumsum(q)
        heights = [sum(np.append(self.l[:i], self.d[i]) * np.sin(theta[: i + 1])) for i in range(self.n)]
        return float(self.g0 * np.dot(self.m, heights))

    def tip(self, q):
        theta = np.cumsum(q)
        return np.array([np.dot(self.l, np.cos(theta)), np.dot(self.l, np.sin(theta)), 0.0])

    def tip_jacobian(self, q):
        """6 x N, rows [linear; angular]: d tip / d q_k sums the links k..N-1; omega = sum of qd."""
        theta = np.cumsum(q)
        J = np.zeros((6, self.n))
        for k in range(self.n):
            J[0, k] = -np.dot(self.l[k:], np.sin(theta[k:]))
            J[1, k] = np.dot(self.l[k:], np.cos(theta[k:]))
        J[5] = 1.0
        return J


@pytest.mark.parametrize("n", [1, 2, 3, 5, 8])
def test_planar_matches_an_independent_lagrangian(n, assert_close):
    rng = np.random.default_rng(n)
    l, m = rng.uniform(0.2, 1.2, n), rng.uniform(0.3, 4.0, n)
    d, I, g0 = rng.uniform(-0.2, 1.0, n) * l, rng.uniform(0.0, 0.3, n), rng.uniform(1.0, 20.0)
    robot = rd.models.planar(l, m, com=d, inertia=I, g0=g0)
    oracle = PlanarLagrangian(l, m, d, I, g0)
    assert robot.dof == n and list(robot.joint_types) == ["revolute"] * n
    np.testing.assert_allclose(robot.gravity, [0.0, -g0, 0.0])
    for q, qd, qdd in random_states(rng, n):
        M, c, g = oracle.mass_matrix(q), oracle.coriolis(q, qd), oracle.gravity_torque(q)
        assert_close("planar M", robot.mass_matrix(q), M, 1e-12)
        assert_close("planar c", robot.coriolis(q, qd), c, 1e-12)
        assert_close("planar g", robot.gravity_torque(q), g, 1e-12)
        assert_close("planar tau", robot.inverse_dynamics(q, qd, qdd), M @ qdd + c + g, 1e-12)
        assert_close("planar T", robot.kinetic_energy(q, qd), 0.5 * qd @ M @ qd, 1e-12)
        assert_close("planar U", robot.potential_energy(q), oracle.potential_energy(q), 1e-12)
        assert_close("planar tool", robot.frame_placement(q, "tool")[:3, 3], oracle.tip(q), 1e-12)
        assert_close("planar jacobian", robot.jacobian(q), oracle.tip_jacobian(q), 1e-12)
    assert robot.end_effector == "tool"


def test_planar_defaults_are_thin_rods_with_centred_coms(assert_close):
    l, m = np.array([0.4, 0.7, 0.3]), np.array([1.5, 2.5, 0.5])
    robot = rd.models.planar(l, m)
    oracle = PlanarLagrangian(l, m, l / 2, m * l**2 / 12, 9.81)
    q = np.array([0.3, -1.2, 2.0])
    assert_close("planar M", robot.mass_matrix(q), oracle.mass_matrix(q), 1e-12)
    assert_close("planar g", robot.gravity_torque(q), oracle.gravity_torque(q), 1e-12)
    np.testing.assert_allclose(robot.masses, m)
    assert robot.total_mass == pytest.approx(4.5)


# ---- the lecture's coupling examples: closed forms ----
def test_cartesian_closed_form():
    rng = np.random.default_rng(3)
    robot = rd.models.cartesian(m1=3.0, m2=1.5, g0=9.0)
    for q, qd, qdd in random_states(rng, 2):
        np.testing.assert_allclose(robot.mass_matrix(q), np.diag([4.5, 1.5]), rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(robot.gravity_torque(q), [0.0, 13.5], rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(robot.coriolis(q, qd), [0.0, 0.0], atol=1e-14)
    assert list(robot.joint_types) == ["prismatic", "prismatic"]


def test_cartesian_skew_closed_form():
    rng = np.random.default_rng(4)
    alpha = 1.1
    robot = rd.models.cartesian_skew(m1=3.0, m2=1.5, alpha=alpha, g0=9.0)
    M = np.array([[4.5, 1.5 * math.cos(alpha)], [1.5 * math.cos(alpha), 1.5]])
    for q, qd, qdd in random_states(rng, 2):
        np.testing.assert_allclose(robot.mass_matrix(q), M, rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(robot.gravity_torque(q), [0.0, 13.5 * math.sin(alpha)], rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(robot.coriolis(q, qd), [0.0, 0.0], atol=1e-13)


def test_pr_closed_form(assert_close):
    rng = np.random.default_rng(5)
    m1, m2, l2, d2, I2, g0 = 2.5, 1.2, 0.8, 0.3, 0.05, 9.81
    robot = rd.models.pr(m1=m1, m2=m2, l2=l2, d2=d2, I2=I2, g0=g0)
    for q, qd, qdd in random_states(rng, 2):
        s2, c2 = math.sin(q[1]), math.cos(q[1])
        M = np.array([[m1 + m2, -m2 * d2 * s2], [-m2 * d2 * s2, I2 + m2 * d2**2]])
        c = np.array([-m2 * d2 * c2 * qd[1] ** 2, 0.0])
        assert_close("pr M", robot.mass_matrix(q), M, 1e-12)
        assert_close("pr c", robot.coriolis(q, qd), c, 1e-12)
        assert_close("pr g", robot.gravity_torque(q), [0.0, m2 * g0 * d2 * c2], 1e-12)
        tip = [q[0] + l2 * c2, l2 * s2, 0.0]
        assert_close("pr tool", robot.frame_placement(q, "tool")[:3, 3], tip, 1e-12)


def test_articulated_3r_closed_form(assert_close):
    rng = np.random.default_rng(6)
    p = dict(m1=4.0, m2=2.5, m3=1.5, h1=0.6, l2=0.7, l3=0.4, d2=0.3, d3=0.25, I1=0.02, I2=0.1, I3=0.03, g0=9.81)
    robot = rd.models.articulated_3r(**p)
    for q, _, _ in random_states(rng, 3):
        c2, c3, c23 = math.cos(q[1]), math.cos(q[2]), math.cos(q[1] + q[2])
        J2, J3 = p["I2"] + p["m2"] * p["d2"] ** 2, p["I3"] + p["m3"] * p["d3"] ** 2
        reach = p["l2"] * c2 + p["d3"] * c23  # horizontal distance of CoM 3 from axis 1
        m11 = p["I1"] + p["I2"] * c2**2 + p["m2"] * (p["d2"] * c2) ** 2 + p["I3"] * c23**2 + p["m3"] * reach**2
        m23 = J3 + p["m3"] * p["l2"] * p["d3"] * c3
        m22 = J2 + J3 + p["m3"] * (p["l2"] ** 2 + 2 * p["l2"] * p["d3"] * c3)
        M = np.array([[m11, 0, 0], [0, m22, m23], [0, m23, J3]])
        g3 = p["g0"] * p["m3"] * p["d3"] * c23
        g2 = p["g0"] * (p["m2"] * p["d2"] + p["m3"] * p["l2"]) * c2 + g3
        assert_close("articulated_3r M", robot.mass_matrix(q), M, 1e-12)
        assert_close("articulated_3r g", robot.gravity_torque(q), [0.0, g2, g3], 1e-12)


# ---- the lecture's coupling structures, discovered by sampling M(q) ----
def coupling_structure(robot, rng, samples=6):
    """For each M_ij: the set of q_k whose change alters it (1-based), and whether it is zero."""
    n = robot.dof
    q0 = rng.uniform(-1.5, 1.5, (samples, n))
    M0 = robot.mass_matrix(q0)
    scale = np.abs(M0).max()
    depends = {(i, j): set() for i in range(n) for j in range(n)}
    for k in range(n):
        q1 = q0.copy()
        q1[:, k] += rng.uniform(0.3, 1.2, samples)
        changed = np.abs(robot.mass_matrix(q1) - M0).max(axis=0) > 1e-10 * scale
        for i, j in zip(*np.nonzero(changed)):
            depends[i, j].add(k + 1)
    zero = {(i, j): bool(np.abs(M0[:, i, j]).max() <= 1e-12 * scale) for i in range(n) for j in range(n)}
    return depends, zero


# entry (1-based): the q_k it depends on, or "0" for an identically zero entry
STRUCTURES = {
    "cartesian": {(1, 1): set(), (1, 2): "0", (2, 2): set()},
    "cartesian_skew": {(1, 1): set(), (1, 2): set(), (2, 2): set()},
    "pr": {(1, 1): set(), (1, 2): {2}, (2, 2): set()},
    "planar_2r": {(1, 1): {2}, (1, 2): {2}, (2, 2): set()},
    "articulated_3r": {(1, 1): {2, 3}, (1, 2): "0", (1, 3): "0", (2, 2): {3}, (2, 3): {3}, (3, 3): set()},
}


@pytest.mark.parametrize("name", LECTURE_MODELS)
def test_lecture_coupling_structure(name):
    robot = rd.models.get(name)
    depends, zero = coupling_structure(robot, np.random.default_rng(7))
    for (i, j), expected in STRUCTURES[name].items():
        entry = (i - 1, j - 1)
        assert depends[entry] == depends[entry[::-1]], f"M not symmetric in its dependencies at m{i}{j}"
        if expected == "0":
            assert zero[entry], f"{name}: m{i}{j} should be identically zero"
        else:
            assert not zero[entry], f"{name}: m{i}{j} should not be zero"
            found = sorted(depends[entry])
            assert depends[entry] == expected, f"{name}: m{i}{j} depends on q{found}, not q{sorted(expected)}"


# ---- PUMA 560 ----
QN = [0.0, math.pi / 4, -math.pi, 1.0, math.pi / 4, 0.0]
QN2 = [0.0, math.pi / 2, -math.pi, 1.0, math.pi / 2, 0.0]

# Robotics Toolbox for MATLAB, unit/SerialLinkTest.m (mdl_puma560), printed to 4 decimals.
# gravload and inertia; inertia includes the armature Jm G^2 on its diagonal.
RTB_GRAVLOAD = {0: [-0.0000, 31.6334, 6.0286, -0.0119, 0.0218, 0.0], 1: [0.0000, 7.7198, 8.7439, -0.0238, -0.0000, 0.0]}
RTB_INERTIA = {
    0: [[3.6591, -0.4042, 0.1013, -0.0021, -0.0015, -0.0000],
        [-0.4042, 4.4128, 0.3504, -0.0008, 0.0017, 0.0000],
        [0.1013, 0.3504, 0.9377, -0.0008, 0.0008, 0.0000],
        [-0.0021, -0.0008, -0.0008, 0.1925, 0.0000, 0.0000],
        [-0.0015, 0.0017, 0.0008, 0.0000, 0.1713, 0.0000],
        [-0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.1941]],
    1: [[2.6621, -0.6880, 0.0035, -0.0007, -0.0010, 0.0000],
        [-0.6880, 4.4114, 0.3487, -0.0010, 0.0015, 0.0000],
        [0.0035, 0.3487, 0.9359, -0.0010, 0.0003, 0.0000],
        [-0.0007, -0.0010, -0.0010, 0.1926, 0.0000, 0.0000],
        [-0.0010, 0.0015, 0.0003, 0.0000, 0.1713, 0.0000],
        [0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.1941]],
}
# coriolis(qn, qd) with qd = 0.5 (1, ..., 1): the matrix C, C qd = c(q, qd)
RTB_CORIOLIS = [[-0.1336, -0.6458, 0.0845, 0.0005, -0.0008, 0.0000],
                [0.3136, 0.1922, 0.3851, -0.0018, -0.0007, 0.0000],
                [-0.1803, -0.1934, -0.0005, -0.0009, -0.0014, 0.0000],
                [0.0007, 0.0008, 0.0003, 0.0001, 0.0003, -0.0000],
                [-0.0004, 0.0005, 0.0005, -0.0003, -0.0000, -0.0000],
                [0.0000, 0.0000, 0.0000, -0.0000, 0.0000, 0.0]]
# jacob0 at [0 1 0 0 2 0] and at qn: rows [linear; angular], base frame
RTB_JACOB0 = {
    (0, 1, 0, 0, 2, 0): [[0.1501, -0.6137, -0.2504, 0, 0, 0],
                         [-0.1191, -0.0000, -0.0000, 0, 0, 0],
                         [-0.0000, -0.1191, -0.3524, 0, 0, 0],
                         [0, -0.0000, -0.0000, -0.8415, -0.0000, -0.1411],
                         [0.0000, -1.0000, -1.0000, -0.0000, -1.0000, -0.0000],
                         [1.0000, 0.0000, 0.0000, 0.5403, 0.0000, -0.9900]],
    tuple(QN): [[0.1501, 0.0144, 0.3197, 0, 0, 0],
                [0.5963, -0.0000, -0.0000, 0, 0, 0],
                [-0.0000, 0.5963, 0.2910, 0, 0, 0],
                [0.0000, -0.0000, -0.0000, 0.7071, -0.5950, 0.7702],
                [-0.0000, -1.0000, -1.0000, 0, -0.5403, -0.5950],
                [1.0000, 0.0000, 0.0000, -0.7071, -0.5950, -0.2298]],
}
# RVC (Corke 2011, §9.2): gravload(qz)
RVC_GRAVLOAD_QZ = [0.0, 37.4837, 0.2489, 0.0, 0.0, 0.0]


@pytest.fixture(scope="module")
def puma():
    return rd.models.puma560()


def test_puma560_gravity_load_matches_the_toolbox(puma):
    for k, q in enumerate((QN, QN2)):
        np.testing.assert_allclose(puma.gravity_torque(q), RTB_GRAVLOAD[k], atol=1e-4)
    np.testing.assert_allclose(puma.gravity_torque(np.zeros(6)), RVC_GRAVLOAD_QZ, atol=1e-4)


def test_puma560_inertia_matches_the_toolbox_less_armature(puma):
    drives = rd.models.PUMA560_DRIVES
    armature = np.diag(np.array(drives["Jm"]) * np.array(drives["G"]) ** 2)
    for k, q in enumerate((QN, QN2)):
        np.testing.assert_allclose(puma.mass_matrix(q) + armature, RTB_INERTIA[k], atol=1e-4)


def test_puma560_coriolis_matches_the_toolbox(puma):
    qd = 0.5 * np.ones(6)
    # six entries rounded to 1e-4, each times 0.5
    np.testing.assert_allclose(puma.coriolis(QN, qd), np.array(RTB_CORIOLIS) @ qd, atol=2e-4)


def test_puma560_jacobian_matches_the_toolbox(puma):
    for q, J in RTB_JACOB0.items():
        np.testing.assert_allclose(puma.jacobian(q), J, atol=1e-4)


def test_puma560_description(puma):
    assert puma.name == "puma560" and puma.dof == 6
    assert list(puma.joint_names) == [f"joint{i}" for i in range(1, 7)]
    assert list(puma.joint_types) == ["revolute"] * 6
    np.testing.assert_allclose(puma.masses, [0.0, 17.4, 4.8, 0.82, 0.34, 0.09])
    assert puma.total_mass == pytest.approx(23.45)
    deg = math.pi / 180
    np.testing.assert_allclose(puma.limits.lower, np.array([-160, -45, -225, -110, -100, -266]) * deg)
    np.testing.assert_allclose(puma.limits.upper, np.array([160, 225, 45, 170, 100, 266]) * deg)
    np.testing.assert_allclose(puma.gravity, [0.0, 0.0, -9.81])
    assert all(len(v) == 6 for v in rd.models.PUMA560_DRIVES.values())


def dh_newton_euler(links, q, qd, qdd, gravity):
    """Inverse dynamics of a standard-DH chain by the recursive Newton-Euler equations in link
    frames (Luh, Walker & Paul 1980): links are (a, alpha, d, m, r, I) with the CoM r and the
    inertia I about it in the link's DH frame."""
    z = np.array([0.0, 0.0, 1.0])
    R, p = [], []  # rotation of frame i in frame i-1; origin of frame i from i-1, in frame i
    for (a, alpha, d, *_), theta in zip(links, q):
        ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
        R.append(np.array([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]]))
        p.append(np.array([a, d * sa, d * ca]))
    # outward: velocities and accelerations, then the force and moment on each link at its CoM
    w, wd, vd = np.zeros(3), np.zeros(3), -np.asarray(gravity, dtype=float)
    F, N = [], []
    for i, (_, _, _, m, r, I) in enumerate(links):
        wd = R[i].T @ (wd + z * qdd[i] + np.cross(w, z * qd[i]))
        w = R[i].T @ (w + z * qd[i])
        vd = np.cross(wd, p[i]) + np.cross(w, np.cross(w, p[i])) + R[i].T @ vd
        F.append(m * (np.cross(wd, r) + np.cross(w, np.cross(w, r)) + vd))
        N.append(I @ wd + np.cross(w, I @ w))
    # inward: force f and moment n exerted on link i by link i-1, torque about axis z_{i-1}
    f, n, tau = np.zeros(3), np.zeros(3), np.zeros(len(links))
    for i in reversed(range(len(links))):
        R_next = R[i + 1] if i + 1 < len(links) else np.eye(3)
        n = R_next @ (n + np.cross(R_next.T @ p[i], f)) + np.cross(p[i] + links[i][4], F[i]) + N[i]
        f = R_next @ f + F[i]
        tau[i] = n @ (R[i].T @ z)
    return tau


# the DH table of mdl_puma560 with the toolbox's own inertia tensors (not all physical)
PUMA560_TOOLBOX = [
    (0.0, math.pi / 2, 0.0, 0.0, np.zeros(3), np.diag([0.0, 0.35, 0.0])),
    (0.4318, 0.0, 0.0, 17.4, np.array([-0.3638, 0.006, 0.2275]), np.diag([0.13, 0.524, 0.539])),
    (0.0203, -math.pi / 2, 0.15005, 4.8, np.array([-0.0203, -0.0141, 0.070]), np.diag([0.066, 0.086, 0.0125])),
    (0.0, math.pi / 2, 0.4318, 0.82, np.array([0.0, 0.019, 0.0]), np.diag([1.8e-3, 1.3e-3, 1.8e-3])),
    (0.0, -math.pi / 2, 0.0, 0.34, np.zeros(3), np.diag([0.3e-3, 0.4e-3, 0.3e-3])),
    (0.0, 0.0, 0.0, 0.09, np.array([0.0, 0.0, 0.032]), np.diag([0.15e-3, 0.15e-3, 0.04e-3])),
]


def test_puma560_equals_the_toolbox_table_by_newton_euler(puma, assert_close):
    """The physically consistent inertias of rd.models.puma560 give exactly the dynamics of the
    toolbox's tensors, checked against an independent Newton-Euler in DH link frames."""
    rng = np.random.default_rng(8)
    gravity = (0.0, 0.0, -9.81)
    zero = np.zeros(6)
    for q, qd, qdd in random_states(rng, 6, count=10, scale=math.pi):
        tau = dh_newton_euler(PUMA560_TOOLBOX, q, qd, qdd, gravity)
        g = dh_newton_euler(PUMA560_TOOLBOX, q, zero, zero, gravity)
        c = dh_newton_euler(PUMA560_TOOLBOX, q, qd, zero, (0, 0, 0))
        M = np.column_stack([dh_newton_euler(PUMA560_TOOLBOX, q, zero, e, (0, 0, 0)) for e in np.eye(6)])
        assert_close("puma560 tau", puma.inverse_dynamics(q, qd, qdd), tau)
        assert_close("puma560 g", puma.gravity_torque(q), g)
        assert_close("puma560 c", puma.coriolis(q, qd), c)
        assert_close("puma560 M", puma.mass_matrix(q), M)


# ---- by name ----
BUILT_IN = ["articulated_3r", "cartesian", "cartesian_skew", "parallelogram", "planar", "planar_2r", "pr", "puma560"]


def test_names_and_get():
    assert rd.models.names() == sorted(BUILT_IN + list(rd.models.EXAMPLE_ROBOTS))
    for name in BUILT_IN:
        if name != "planar":
            robot = rd.models.get(name)
            assert robot.name == name
            assert isinstance(robot, rd.Robot)
    robot = rd.models.get("planar", lengths=[1.0, 0.5], masses=[2.0, 1.0])
    assert robot.dof == 2 and robot.name == "planar"
    q = [0.4, -0.2]
    np.testing.assert_allclose(rd.models.get("planar_2r", m2=1.5).mass_matrix(q),
                               rd.models.planar_2r(m2=1.5).mass_matrix(q), rtol=1e-15)


# ---- the robots of example-robot-data ----
def sample_within_limits(robot, rng, count=3):
    """q inside the joint limits, |q| <= 2 where a joint is unlimited."""
    lower, upper = np.maximum(robot.limits.lower, -2.0), np.minimum(robot.limits.upper, 2.0)
    return rng.uniform(lower, upper, (count, robot.dof))


class PinocchioLocked:
    """Pinocchio's model of a whole URDF file evaluated with some joints held at 0: M and g are
    the rows and columns of the other joints, as locking them at 0 makes them. (Pinocchio's
    buildReducedModel refuses so100.urdf, whose joint "gripper" moves a link "gripper".)"""

    def __init__(self, path, joint_names):
        self.model = pin.buildModelFromUrdf(str(path))
        self.data = self.model.createData()
        joints = [self.model.joints[self.model.getJointId(name)] for name in joint_names]
        self.idx_q, self.idx_v = [j.idx_q for j in joints], [j.idx_v for j in joints]
        self.unbounded = [j.nq == 2 for j in joints]

    def config(self, q):
        x = pin.neutral(self.model)  # the locked joints at 0 (a continuous one at cos = 1, sin = 0)
        for k, i in enumerate(self.idx_q):
            x[i:i + 1 + self.unbounded[k]] = [np.cos(q[k]), np.sin(q[k])] if self.unbounded[k] else [q[k]]
        return x

    def mass_matrix(self, q):
        M = pin.crba(self.model, self.data, self.config(q))
        M = np.triu(M) + np.triu(M, 1).T
        return M[np.ix_(self.idx_v, self.idx_v)]

    def gravity_torque(self, q):
        return pin.computeGeneralizedGravity(self.model, self.data, self.config(q))[self.idx_v]

    def frame_placement(self, q, frame):
        pin.framesForwardKinematics(self.model, self.data, self.config(q))
        return self.data.oMf[self.model.getFrameId(frame, pin.BODY)].homogeneous.copy()

    def jacobian(self, q, frame):
        J = pin.computeFrameJacobian(self.model, self.data, self.config(q), self.model.getFrameId(frame, pin.BODY),
                                     pin.LOCAL_WORLD_ALIGNED)
        return J[:, self.idx_v]


@pytest.mark.parametrize("name", sorted(rd.models.EXAMPLE_ROBOTS))
def test_example_robot_matches_pinocchio(name, robots_dir, assert_close):
    """The table's file with its locked joints, against Pinocchio's model of the whole file with
    those joints at 0: the same coordinates, M(q), g(q), and the placement and Jacobian of the
    table's end effector."""
    entry = rd.models.EXAMPLE_ROBOTS[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error", rd.ModelWarning)  # the table's files load without a warning
        robot = rd.models.get(name)
    assert robot.name == name and robot.end_effector == entry.end_effector
    pin_robot = PinocchioLocked(robots_dir / entry.urdf, robot.joint_names)
    moving = {pin_robot.model.names[j] for j in range(1, pin_robot.model.njoints)}
    assert moving - set(robot.joint_names) == set(entry.locked_joints)
    for q in sample_within_limits(robot, np.random.default_rng(17)):
        assert_close(f"{name} M", robot.mass_matrix(q), pin_robot.mass_matrix(q), 1e-9)
        assert_close(f"{name} g", robot.gravity_torque(q), pin_robot.gravity_torque(q), 1e-9)
        assert_close(f"{name} end effector placement", robot.frame_placement(q),
                     pin_robot.frame_placement(q, entry.end_effector), 1e-9)
        assert_close(f"{name} end effector Jacobian", robot.jacobian(q), pin_robot.jacobian(q, entry.end_effector),
                     1e-9)


def test_example_robot_defaults_give_way_to_keywords(robots_dir, panda_urdf, ur5_urdf, oracle, assert_close):
    """locked_joints=() and mimic=False free the Panda's two fingers (9 dof); tip cuts the UR5 at
    wrist_2_link and makes it the end effector; root starts it at shoulder_link; friction=False
    drops the <dynamics> friction."""
    rng = np.random.default_rng(18)
    panda = rd.models.get("panda", locked_joints=(), mimic=False)
    full = oracle.from_xml(panda_urdf.read_text(), panda)
    assert panda.dof == 9 and panda.end_effector == "panda_hand_tcp"
    for q in sample_within_limits(panda, rng):
        assert_close("panda, fingers free, M", panda.mass_matrix(q), full.mass_matrix(q), 1e-9)
    ur5 = rd.models.get("ur5", tip="wrist_2_link")
    assert ur5.dof == 5 and ur5.end_effector == "wrist_2_link"
    cut = oracle.from_xml(ur5_urdf.read_text(), ur5, ["wrist_3_joint"])
    for q in sample_within_limits(ur5, rng):
        assert_close("ur5 to wrist_2_link placement", ur5.frame_placement(q), cut.frame_placement(q, "wrist_2_link"),
                     1e-9)
        assert_close("ur5 to wrist_2_link Jacobian", ur5.jacobian(q), cut.jacobian(q, "wrist_2_link"), 1e-9)
    assert rd.models.get("ur5", root="shoulder_link").joint_names[0] == "shoulder_lift_joint"
    xarm = rd.models.get("xarm7")
    np.testing.assert_array_equal(xarm.friction.viscous, oracle.from_xml(
        (robots_dir / rd.models.EXAMPLE_ROBOTS["xarm7"].urdf).read_text(), xarm).model.damping)
    assert not rd.models.get("xarm7", friction=False).friction.viscous.any()


def test_unknown_model_lists_every_name_closest_first():
    with pytest.raises(ValueError) as error:
        rd.models.get("pandas")
    message = str(error.value)
    assert message.startswith("unknown model 'pandas'; models: panda, ")
    listed = message.split("models: ")[1].split(", ")
    assert sorted(listed) == rd.models.names() and "pip install" not in message


def test_without_example_robot_data_only_the_built_in_models(monkeypatch):
    monkeypatch.setattr(rd.models, "example_robots_dir", lambda: None)
    assert rd.models.names() == sorted(BUILT_IN)
    with pytest.raises(ValueError) as error:
        rd.models.get("ur5")
    message = str(error.value)
    listed = message.split("models: ")[1].split(" (")[0].split(", ")
    assert sorted(listed) == sorted(BUILT_IN)
    assert f"(pip install example-robot-data brings {', '.join(rd.models.EXAMPLE_ROBOTS)})" in message


def test_closest_first_orders_by_likeness_then_keeps_the_rest():
    from robodyn._names import closest_first
    choices = ["shoulder", "elbow", "wrist_1", "wrist_2", "wrist_3", "tool0"]
    assert closest_first("wrist2", choices)[:1] == ["wrist_2"]
    assert sorted(closest_first("wrist2", choices)) == sorted(choices)
    assert closest_first("xyz", choices) == choices


# ---- bad inputs ----
BAD_INPUTS = [
    (lambda: rd.models.planar([1.0, -1.0], [1.0, 1.0]), r"lengths\[1\].*-1"),
    (lambda: rd.models.planar([], []), r"lengths"),
    (lambda: rd.models.planar([1.0, 1.0], [1.0]), r"masses.*\(1,\)"),
    (lambda: rd.models.planar([1.0, 1.0], [1.0, 0.0]), r"masses\[1\].*0"),
    (lambda: rd.models.planar([1.0], [1.0], com=[float("nan")]), r"com\[0\].*nan"),
    (lambda: rd.models.planar([1.0], [1.0], com=[0.5, 0.5]), r"com.*\(2,\)"),
    (lambda: rd.models.planar([1.0], [1.0], inertia=[-0.1]), r"inertia\[0\].*-0.1"),
    (lambda: rd.models.planar([1.0], [1.0], g0=float("inf")), r"g0.*inf"),
    (lambda: rd.models.planar_2r(m2=0.0), r"m2.*0"),
    (lambda: rd.models.planar_2r(l1=-0.5), r"l1.*-0.5"),
    (lambda: rd.models.planar_2r(I2=-1.0), r"I2.*-1"),
    (lambda: rd.models.cartesian(m1=-2.0), r"m1.*-2"),
    (lambda: rd.models.cartesian_skew(alpha=0.0), r"alpha.*0"),
    (lambda: rd.models.cartesian_skew(alpha=math.pi), r"alpha.*3.14"),
    (lambda: rd.models.pr(l2=0.0), r"l2.*0"),
    (lambda: rd.models.articulated_3r(h1=float("nan")), r"h1.*nan"),
    (lambda: rd.models.articulated_3r(m3=0.0), r"m3.*0"),
    (lambda: rd.models.get("scara"), r"scara.*puma560"),
]


@pytest.mark.parametrize("build, message", BAD_INPUTS, ids=[m for _, m in BAD_INPUTS])
def test_bad_inputs_raise_value_error(build, message):
    with pytest.raises(ValueError, match=message):
        build()
