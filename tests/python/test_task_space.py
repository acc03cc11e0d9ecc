"""Task space (docs/math.md §4.4): Jdot qd and Jdot of frame origins against Pinocchio (seeded random
trees, the Panda) and central differences of J; the task-space identities (joint torques from
task forces, the operational-space equation under forward dynamics, dynamic consistency of Jbar
and the null-space projector, Lambda = M_p for a square J), the damped variant and the errors at
singularities; coordinate changes p = f(q) against the 2R in absolute angles (closed form),
inverse dynamics and central differences of M_p (Mdot_p - 2 S_p skew)."""

import math

import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from random_urdf import case_id, random_state, random_urdf

CASES = [(n, 0, branched) for n in (1, 2, 5, 9, 16, 30) for branched in (False, True)]
H = 1e-6  # central-difference step along qd
FD_TOL = 1e-7


# ---- Pinocchio: the classical acceleration at qdd = 0 and the Jacobian's time variation ----

def pin_classical_acceleration(oracle, q, qd, frame):
    model, data = oracle.model, oracle.data
    pin.forwardKinematics(model, data, oracle.config(q), oracle.tangent(qd), np.zeros(model.nv))
    a = pin.getFrameClassicalAcceleration(model, data, oracle.frame_id(frame), pin.LOCAL_WORLD_ALIGNED)
    return np.r_[a.linear, a.angular]


def pin_jacobian_time_variation(oracle, q, qd, frame):
    model, data = oracle.model, oracle.data
    pin.computeJointJacobiansTimeVariation(model, data, oracle.config(q), oracle.tangent(qd))
    pin.updateFramePlacements(model, data)
    dJ = pin.getFrameJacobianTimeVariation(model, data, oracle.frame_id(frame), pin.LOCAL_WORLD_ALIGNED)
    return oracle.ours(np.reshape(dJ, (6, model.nv)))


@pytest.fixture(scope="module", params=["panda", *CASES], ids=case_id)
def pair(request, oracle_robot):
    """(robot, Pinocchio oracle, rng) of the Panda or a seeded random tree with random gravity."""
    made = oracle_robot(request.param)
    rng = np.random.default_rng(3 if request.param == "panda" else [*request.param, 5])
    return made.robot, made.pinocchio(), rng


def test_jdot_qd_against_pinocchio(pair, assert_close):
    robot, oracle, rng = pair
    for _ in range(3):
        x = random_state(robot, rng)
        for frame in robot.frame_names:
            expected = pin_classical_acceleration(oracle, x["q"], x["qd"], frame)
            assert_close("jdot_qd vs pinocchio", robot.jdot_qd(x["q"], x["qd"], frame), expected)


def test_jacobian_derivative_against_pinocchio(pair, assert_close):
    robot, oracle, rng = pair
    for _ in range(3):
        x = random_state(robot, rng)
        for frame in robot.frame_names:
            expected = pin_jacobian_time_variation(oracle, x["q"], x["qd"], frame)
            Jdot = robot.jacobian_derivative(x["q"], x["qd"], frame)
            assert_close("jacobian_derivative vs pinocchio", Jdot, expected)


def test_jdot_against_central_differences(pair, assert_close):
    robot, _, rng = pair
    x = random_state(robot, rng)
    q, qd = x["q"], x["qd"]
    for frame in robot.frame_names:
        Jdot = robot.jacobian_derivative(q, qd, frame)
        J_fd = (robot.jacobian(q + H * qd, frame) - robot.jacobian(q - H * qd, frame)) / (2 * H)
        assert_close("jacobian_derivative vs central differences", Jdot, J_fd, FD_TOL)
        assert_close("jdot_qd = Jdot qd", robot.jdot_qd(q, qd, frame), Jdot @ qd, 1e-12)


def test_jdot_batch(pair, assert_close):
    robot, _, rng = pair
    states = [random_state(robot, rng) for _ in range(4)]
    Q, QD = np.stack([x["q"] for x in states]), np.stack([x["qd"] for x in states])
    a, Jdot = robot.jdot_qd(Q, QD), robot.jacobian_derivative(Q, QD)
    assert a.shape == (4, 6) and Jdot.shape == (4, 6, robot.dof)
    for t in range(4):
        assert_close("batch jdot_qd", a[t], robot.jdot_qd(Q[t], QD[t]), 0.0)
        assert_close("batch jacobian_derivative", Jdot[t], robot.jacobian_derivative(Q[t], QD[t]), 0.0)


@pytest.mark.parametrize("build", [lambda: rd.models.parallelogram(),
                                   lambda: rd.models.planar_2r().with_rotor_bodies([2e-4, 1e-4], [50, 30], 0.3)],
                         ids=["parallelogram", "rotor-bodies"])
def test_jdot_behind_a_coordinate_map(build, assert_close):
    # q_tree = T q + q0: Jdot = Jdot_tree T, against central differences of J = J_tree T
    robot = build()
    assert robot._model.has_coordinate_map
    rng = np.random.default_rng(11)
    q, qd = rng.uniform(-1, 1, robot.dof), rng.normal(size=robot.dof)
    for frame in robot.frame_names:
        J_fd = (robot.jacobian(q + H * qd, frame) - robot.jacobian(q - H * qd, frame)) / (2 * H)
        assert_close("mapped jacobian_derivative", robot.jacobian_derivative(q, qd, frame), J_fd, FD_TOL)
        assert_close("mapped jdot_qd", robot.jdot_qd(q, qd, frame), J_fd @ qd, FD_TOL)


# ---- task-space dynamics ----

def redundant_cases(oracle_robot, random_robot_urdf):
    """(robot, rows) with more joints than task rows."""
    panda = oracle_robot("panda").robot
    tree = rd.Robot.from_urdf(random_robot_urdf(9, 1, False))
    tree.end_effector = tree.body_names[-1]  # the chain's tip (its default is a leaf named tool0 on link0)
    return [(panda, None), (panda, "linear"), (tree, None), (rd.models.articulated_3r(), ("x", "z")),
            (rd.models.planar(lengths=[0.5, 0.4, 0.3], masses=[2.0, 1.5, 1.0]), ("x", "y"))]


def square_cases():
    """(robot, rows) with as many task rows as joints."""
    return [(rd.models.planar_2r(), ("x", "y")), (rd.models.articulated_3r(), "linear"), (rd.models.puma560(), None),
            (rd.models.planar(lengths=[0.5, 0.4, 0.3], masses=[2.0, 1.5, 1.0]), ("x", "y", "wz"))]


@pytest.fixture(scope="module")
def redundant(oracle_robot, random_robot_urdf):
    return redundant_cases(oracle_robot, random_robot_urdf)


def state(robot, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.2, 1.2, robot.dof), rng.normal(size=robot.dof), rng.normal(size=robot.dof)


def test_operational_space_equation_under_forward_dynamics(redundant, assert_close):
    # tau = J^T F + N tau_0 drives the task by Lambda xdd + mu + p = F, xdd = J qdd + Jdot qd
    # (friction, a joint-space force, is compensated in joint space: the Panda's URDF has some)
    for k, (robot, rows) in enumerate(redundant):
        q, qd, tau0 = state(robot, k)
        ts = robot.task_space(q, qd, rows=rows)
        F = np.random.default_rng(k + 50).normal(size=len(ts.rows))
        tau = ts.jacobian.T @ F + ts.nullspace @ tau0 + robot.friction_torque(qd)
        qdd = robot.forward_dynamics(q, qd, tau)
        xdd = ts.jacobian @ qdd + ts.jdot_qd
        assert_close("operational-space equation", ts.inertia @ xdd + ts.mu + ts.p, F, 1e-9)


def test_dynamically_consistent_inverse(redundant, assert_close):
    for k, (robot, rows) in enumerate(redundant):
        q, qd, _ = state(robot, k)
        ts = robot.task_space(q, qd, rows=rows)
        J, Jbar, Nproj, M = ts.jacobian, ts.jbar, ts.nullspace, robot.mass_matrix(q)
        m = len(ts.rows)
        assert_close("J Jbar = I", J @ Jbar, np.eye(m))
        # Jbar xd is the M-weighted least-norm solution of J qd = xd: the KKT system of min 1/2 qd^T M qd
        xd = np.random.default_rng(k).normal(size=m)
        KKT = np.block([[M, J.T], [J, np.zeros((m, m))]])
        least_norm = np.linalg.solve(KKT, np.r_[np.zeros(robot.dof), xd])[:robot.dof]
        assert_close("Jbar = M-weighted inverse", Jbar @ xd, least_norm)
        # null-space torques: no task acceleration, no task force; task forces pass untouched
        Minv = np.linalg.inv(M)
        assert_close("J M^-1 N = 0", J @ Minv @ Nproj, np.zeros_like(J), 1e-9)
        assert_close("Jbar^T N = 0", Jbar.T @ Nproj, np.zeros_like(J), 1e-9)
        assert_close("N J^T = 0", Nproj @ J.T, np.zeros_like(J.T), 1e-9)
        assert_close("N^2 = N", Nproj @ Nproj, Nproj, 1e-9)
        # the pseudo-inverse is not dynamically consistent
        N_pinv = np.eye(robot.dof) - J.T @ np.linalg.pinv(J).T
        assert np.linalg.norm(J @ Minv @ N_pinv) > 1e-3 * np.linalg.norm(J @ Minv)
        assert np.linalg.norm(np.linalg.pinv(J) - Jbar) > 1e-3 * np.linalg.norm(Jbar)


@pytest.mark.parametrize("k", range(4))
def test_square_task_space_is_the_coordinate_change(k, assert_close):
    # J square: Lambda = J^-T M J^-1 = M_p, mu = c_p, p = g_p, Jbar = J^-1, N = 0, and
    # J^T (Lambda xdd + mu + p) reproduces the inverse dynamics for xdd = J qdd + Jdot qd
    robot, rows = square_cases()[k]
    q, qd, qdd = state(robot, 10 + k)
    ts = robot.task_space(q, qd, rows=rows)
    J, M = ts.jacobian, robot.mass_matrix(q)
    assert J.shape == (robot.dof, robot.dof)
    Jinv = np.linalg.inv(J)
    M_p = Jinv.T @ M @ Jinv
    assert_close("square Lambda = M_p", ts.inertia, M_p, 1e-9)
    assert_close("square mu = c_p", ts.mu, Jinv.T @ robot.coriolis(q, qd) - M_p @ ts.jdot_qd, 1e-9)
    assert_close("square p = g_p", ts.p, Jinv.T @ robot.gravity_torque(q), 1e-9)
    assert_close("square Jbar = J^-1", ts.jbar, Jinv, 1e-9)
    assert_close("square N = 0", ts.nullspace, np.zeros_like(M), 1e-9)
    xdd = J @ qdd + ts.jdot_qd
    assert_close("u_q = J^T u_p", J.T @ (ts.inertia @ xdd + ts.mu + ts.p), robot.inverse_dynamics(q, qd, qdd), 1e-9)


def test_task_space_batch(redundant, assert_close):
    robot, rows = redundant[0]
    rng = np.random.default_rng(4)
    Q, QD = rng.uniform(-1, 1, (5, robot.dof)), rng.normal(size=(5, robot.dof))
    batch = robot.task_space(Q, QD, rows=rows)
    assert batch.inertia.shape == (5, 6, 6) and batch.nullspace.shape == (5, robot.dof, robot.dof)
    assert batch.condition.shape == (5,)
    for t in range(5):
        one = robot.task_space(Q[t], QD[t], rows=rows)
        for name in ("jacobian", "jdot_qd", "inertia", "mu", "p", "jbar", "nullspace"):
            assert_close(f"batch task_space {name}", getattr(batch, name)[t], getattr(one, name), 1e-12)


def test_rows_select_the_task(assert_close):
    robot = rd.models.articulated_3r()
    q, qd, _ = state(robot, 3)
    ts = robot.task_space(q, qd, rows=("x", 2))
    assert ts.rows == (0, 2) and ts.jacobian.shape == (2, 3)
    assert_close("rows of J", ts.jacobian, robot.jacobian(q)[[0, 2]], 0.0)
    assert_close("rows of Jdot qd", ts.jdot_qd, robot.jdot_qd(q, qd)[[0, 2]], 0.0)
    assert robot.task_space(q, qd, rows="linear").rows == (0, 1, 2)
    assert robot.task_space(q, qd, rows="wz").rows == (5,)
    assert ts.frame == robot.end_effector


def test_damped_task_space(assert_close):
    robot = rd.models.planar_2r()
    q, qd = np.array([0.4, 0.9]), np.array([0.5, -1.0])
    exact = robot.task_space(q, qd, rows=("x", "y"))
    lam = 0.3
    damped = robot.task_space(q, qd, rows=("x", "y"), damping=lam)
    # Lambda_d = (A + lam^2 I)^-1, A = Lambda^-1: the same eigenvectors, eigenvalues 1 / (1/l + lam^2)
    w, V = np.linalg.eigh(exact.inertia)
    assert_close("damped Lambda", damped.inertia, V @ np.diag(1.0 / (1.0 / w + lam**2)) @ V.T, 1e-12)
    A = np.linalg.inv(exact.inertia)
    assert_close("damped J Jbar", damped.jacobian @ damped.jbar, A @ damped.inertia, 1e-12)
    assert_close("damped p", damped.p, damped.inertia @ A @ exact.p, 1e-12)
    slight = robot.task_space(q, qd, rows=("x", "y"), damping=1e-4).inertia  # Lambda - O(lam^2 Lambda^2)
    assert_close("small damping -> exact", slight, exact.inertia, 1e-7)
    assert not np.allclose(slight, exact.inertia, rtol=1e-10, atol=0.0)
    # at the stretched-out singularity q2 = 0: bounded by 1 / lam^2, and the exact one refuses
    at_singularity = robot.task_space([0.4, 0.0], qd, rows=("x", "y"), damping=lam)
    assert np.all(np.isfinite(at_singularity.inertia))
    assert np.linalg.eigvalsh(at_singularity.inertia).max() <= 1.0 / lam**2 * (1 + 1e-12)
    assert at_singularity.condition > 1e15


def test_singular_configuration_raises():
    robot = rd.models.planar_2r()
    with pytest.raises(ValueError, match=r"rows=\('x', 'y'\)"):
        robot.task_space([0.3, 0.7], [0.0, 0.0])  # all six rows of a planar arm
    with pytest.raises(ValueError, match="condition number .* > max_condition 1.0e\\+10"):
        robot.task_space([0.3, 0.0], [0.0, 0.0], rows=("x", "y"))  # stretched out
    with pytest.raises(ValueError, match="condition number"):
        robot.task_space([0.3, 1e-4], [0.0, 0.0], rows=("x", "y"), max_condition=1e6)  # near it
    Q = np.array([[0.3, 0.7], [0.1, 0.0], [0.2, 0.5]])
    with pytest.raises(ValueError, match=r"at sample 1 \(1 of 3 samples\)"):
        robot.task_space(Q, np.zeros_like(Q), rows=("x", "y"))
    assert robot.task_space([0.3, 1e-4], [0.0, 0.0], rows=("x", "y")).condition > 1e6


@pytest.mark.parametrize("rows, message", [
    ("xy", "rows 'xy' is not one of"), (("x", "x"), "distinct"), ((), "distinct"), ((6,), "row index 0..5"),
    ((True,), "row index 0..5"), (("vx",), "row index 0..5")])
def test_bad_rows(rows, message):
    robot = rd.models.planar_2r()
    with pytest.raises(ValueError, match=message):
        robot.task_space([0.3, 0.7], [0.0, 0.0], rows=rows)


def test_bad_task_space_inputs():
    robot = rd.models.planar_2r()
    with pytest.raises(ValueError, match="damping must be finite and >= 0, got -0.1"):
        robot.task_space([0.3, 0.7], [0.0, 0.0], rows=("x", "y"), damping=-0.1)
    with pytest.raises(ValueError, match="qd has shape"):
        robot.task_space([0.3, 0.7], [0.0, 0.0, 0.0], rows=("x", "y"))
    with pytest.raises(ValueError):
        robot.task_space([0.3, 0.7], [0.0, 0.0], frame="no_such_frame")


# ---- coordinate changes p = f(q) ----

P2R = dict(m1=2.7, m2=1.3, l1=0.6, l2=0.45, d1=0.2, d2=0.3, I1=0.05, I2=0.02, g0=9.81)


def absolute_angles(q):
    """p = (q1, q1 + q2), the 2R's absolute link angles."""
    return np.array([q[0], q[0] + q[1]]), np.array([[1.0, 0.0], [1.0, 1.0]])


def tip_position(l1, l2):
    """p = the 2R's tip position (x, y), written with complex-safe NumPy operations."""
    def f(q):
        c1, s1, c12, s12 = np.cos(q[0]), np.sin(q[0]), np.cos(q[0] + q[1]), np.sin(q[0] + q[1])
        p = np.array([l1 * c1 + l2 * c12, l1 * s1 + l2 * s12])
        return p, np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])
    return f


def tip_jdot(l1, l2):
    """dJ/dt of tip_position along qd, by hand."""
    def jdot(q, qd):
        c1, s1, c12, s12 = np.cos(q[0]), np.sin(q[0]), np.cos(q[0] + q[1]), np.sin(q[0] + q[1])
        w1, w12 = qd[0], qd[0] + qd[1]
        return np.array([[-l1 * c1 * w1 - l2 * c12 * w12, -l2 * c12 * w12],
                         [-l1 * s1 * w1 - l2 * s12 * w12, -l2 * s12 * w12]])
    return jdot


def mixing(N, seed):
    """A nonlinear diffeomorphism near q: p = A q + 0.2 sin(B q), J = A + 0.2 diag(cos(B q)) B."""
    rng = np.random.default_rng(seed)
    A, B = np.eye(N) + 0.3 * rng.normal(size=(N, N)), rng.normal(size=(N, N)) / N
    return lambda q: (A @ q + 0.2 * np.sin(B @ q), A + 0.2 * np.cos(B @ q)[:, None] * B)


def test_2r_in_absolute_angles(assert_close):
    # M_p = [[a1 - a3, a2 cos(p2 - p1)], [a2 cos(p2 - p1), a3]], c_p = (-a2 s ṗ2², a2 s ṗ1²),
    # g_p = (a4 cos p1, a5 cos p2), S_p = [[0, -a2 s ṗ2], [a2 s ṗ1, 0]], s = sin(p2 - p1)
    p = P2R
    a1 = p["I1"] + p["m1"] * p["d1"]**2 + p["I2"] + p["m2"] * p["d2"]**2 + p["m2"] * p["l1"]**2
    a2, a3 = p["m2"] * p["l1"] * p["d2"], p["I2"] + p["m2"] * p["d2"]**2
    a4, a5 = p["g0"] * (p["m1"] * p["d1"] + p["m2"] * p["l1"]), p["g0"] * p["m2"] * p["d2"]
    robot = rd.models.planar_2r(**P2R)
    rng = np.random.default_rng(2)
    for _ in range(5):
        q, qd = rng.uniform(-np.pi, np.pi, 2), rng.normal(size=2)
        cc = robot.coordinate_change(absolute_angles, q, qd)
        (p1, p2), (w1, w2) = cc.p, cc.pd
        s, c = np.sin(p2 - p1), np.cos(p2 - p1)
        assert_close("2R absolute M_p", cc.M, [[a1 - a3, a2 * c], [a2 * c, a3]])
        assert_close("2R absolute c_p", cc.c, [-a2 * s * w2**2, a2 * s * w1**2])
        assert_close("2R absolute g_p", cc.g, [a4 * np.cos(p1), a5 * np.cos(p2)])
        assert_close("2R absolute S_p", cc.S, [[0.0, -a2 * s * w2], [a2 * s * w1, 0.0]])
        M_p, c_p, g_p = cc
        assert M_p is cc.M and c_p is cc.c and g_p is cc.g


def change_cases():
    l1, l2 = P2R["l1"], P2R["l2"]
    return [(rd.models.planar_2r(**P2R), tip_position(l1, l2)), (rd.models.planar_2r(**P2R), absolute_angles),
            (rd.models.articulated_3r(), mixing(3, 1)), (rd.models.puma560(), mixing(6, 2)),
            (rd.Robot.from_urdf(random_urdf(7, 0, True)), mixing(7, 3))]


@pytest.mark.parametrize("k", range(5))
def test_coordinate_change_identities(k, assert_close):
    robot, f = change_cases()[k]
    q, qd, qdd = state(robot, 20 + k)
    cc = robot.coordinate_change(f, q, qd)
    J = cc.J
    # u_q = J^T u_p reproduces the inverse dynamics, pdd = J qdd + Jdot qd
    pdd = J @ qdd + cc.Jdot @ qd
    assert_close("u_q = J^T u_p", J.T @ (cc.M @ pdd + cc.c + cc.g), robot.inverse_dynamics(q, qd, qdd), 1e-9)
    # Jdot against central differences of J, c_p = S_p pd, and Mdot_p - 2 S_p skew with Mdot_p by central differences
    Jdot_fd = (f(q + H * qd)[1] - f(q - H * qd)[1]) / (2 * H)
    assert_close("complex-step Jdot", cc.Jdot, Jdot_fd, FD_TOL)
    assert_close("c_p = S_p pd", cc.S @ cc.pd, cc.c, 1e-9)
    Mdot_p = (robot.coordinate_change(f, q + H * qd, qd).M - robot.coordinate_change(f, q - H * qd, qd).M) / (2 * H)
    K = Mdot_p - 2 * cc.S
    assert_close("Mdot_p - 2 S_p skew", K + K.T, np.zeros_like(K), 1e-6)
    assert np.linalg.norm(K) > 1e-3 * np.linalg.norm(Mdot_p)  # not trivially zero


def test_coordinate_change_matches_square_task_space(assert_close):
    robot = rd.models.planar_2r(**P2R)
    q, qd, _ = state(robot, 5)
    f = tip_position(P2R["l1"], P2R["l2"])
    assert_close("tip position", f(q)[0], robot.frame_placement(q)[:2, 3], 1e-14)
    cc, ts = robot.coordinate_change(f, q, qd), robot.task_space(q, qd, rows=("x", "y"))
    for ours, theirs in ((cc.M, ts.inertia), (cc.c, ts.mu), (cc.g, ts.p), (cc.J, ts.jacobian)):
        assert_close("coordinate change = square task space", ours, theirs, 1e-12)
    # a hand-written jdot gives the same as the complex step
    by_hand = robot.coordinate_change(f, q, qd, jdot=tip_jdot(P2R["l1"], P2R["l2"]))
    assert_close("jdot by hand", by_hand.Jdot, cc.Jdot, 1e-13)
    assert_close("jdot by hand c_p", by_hand.c, cc.c, 1e-13)


def test_coordinate_change_rejects_functions_it_cannot_differentiate():
    robot = rd.models.planar_2r()
    q, qd = np.array([0.3, 0.7]), np.array([1.0, 0.5])

    def with_math(q):  # math.cos refuses complex numbers
        return absolute_angles(q)[0], np.array([[1.0, 0.0], [math.cos(q[1]), 1.0]])

    def with_cast(q):  # a float cast discards the imaginary part, with a ComplexWarning
        q = np.asarray(q).astype(float)
        return absolute_angles(q)[0], np.array([[1.0, 0.0], [np.cos(q[1]), 1.0]])

    def with_real(q):  # np.real drops it silently: the central-difference check catches it
        q = np.real(q)
        return absolute_angles(q)[0], np.array([[1.0, 0.0], [np.cos(q[1]), 1.0]])

    for f in (with_math, with_cast, with_real):
        with pytest.raises(ValueError, match="pass jdot"):
            robot.coordinate_change(f, q, qd)
    Jdot = np.array([[0.0, 0.0], [-np.sin(q[1]) * qd[1], 0.0]])
    cc = robot.coordinate_change(with_real, q, qd, jdot=lambda q, qd: Jdot)
    assert np.array_equal(cc.Jdot, Jdot)


def test_coordinate_change_errors():
    robot = rd.models.planar_2r()
    q, qd = np.array([0.3, 0.0]), np.array([1.0, 0.5])
    with pytest.raises(ValueError, match="condition number .*J = df/dq is singular"):
        robot.coordinate_change(tip_position(0.5, 0.5), q, qd)  # stretched out
    with pytest.raises(ValueError, match=r"expected \(2, 2\) \(square"):
        robot.coordinate_change(lambda q: (q[:1], np.ones((1, 2))), q, qd)
    with pytest.raises(ValueError, match="one sample"):
        robot.coordinate_change(absolute_angles, np.zeros((3, 2)), np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"jdot returned shape \(3,\)"):
        robot.coordinate_change(absolute_angles, q, qd, jdot=lambda q, qd: np.zeros(3))
