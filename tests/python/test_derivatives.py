"""Analytic derivatives of the dynamics and the linearization (docs/math.md §4.2-4.3).

Oracles: Pinocchio's computeRNEADerivatives / computeABADerivatives /
computeGeneralizedGravityDerivatives on seeded random trees (serial and branched, revolute,
continuous and prismatic joints) and on the Panda (fingers locked) and UR5; central finite
differences of the inverse dynamics, forward dynamics and state equations (the whole model:
coordinate map, coupled motors, smooth friction); the 2R closed forms; the single elastic joint's
natural frequency; the Riccati equation.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from hand_models import P, rigid_2r
from random_urdf import case_id, random_state

ROOT = Path(__file__).resolve().parents[2]
CASES = [(n, seed, branched) for n in (1, 2, 5, 9, 16, 30) for branched in (False, True) for seed in (0, 1)]
FD_TOL = 1e-7  # central differences with h = 1e-6


def central_differences(f, x, h=1e-6):
    """df/dx at x, column k = (f(x + h e_k) - f(x - h e_k)) / 2h, in one batch call of f."""
    steps = h * np.eye(x.size)
    values = f(np.vstack([x + steps, x - steps]))
    return np.moveaxis(values[: x.size] - values[x.size:], 0, -1) / (2.0 * h)


class Pair:
    """A robodyn robot (URDF friction ignored), Pinocchio's model of the same URDF, seeded states."""

    def __init__(self, robot, oracle, seed):
        self.robot, self.oracle, self.rng = robot, oracle, np.random.default_rng(seed)

    def states(self, count=3):
        return [random_state(self.robot, self.rng) for _ in range(count)]

    def matrix(self, A):
        """A Pinocchio (nv, nv) matrix in robodyn's coordinate order."""
        i = self.oracle.idx_v
        return np.asarray(A)[np.ix_(i, i)]


@pytest.fixture(scope="module", params=["panda", "ur5", *CASES], ids=case_id)
def pair(request, oracle_robot):
    made = oracle_robot(request.param, friction=False)
    seed = made.robot.dof if isinstance(request.param, str) else [*request.param, 3]
    return Pair(made.robot, made.pinocchio(), seed)


# ---- against Pinocchio ----

def test_inverse_dynamics_derivatives_pinocchio(pair, assert_close):
    o = pair.oracle
    for x in pair.states():
        dq, dqd = pair.robot.inverse_dynamics_derivatives(x["q"], x["qd"], x["qdd"])
        pin.computeRNEADerivatives(o.model, o.data, o.config(x["q"]), o.tangent(x["qd"]), o.tangent(x["qdd"]))
        assert_close("dtau_dq vs Pinocchio", dq, pair.matrix(o.data.dtau_dq))
        assert_close("dtau_dqd vs Pinocchio", dqd, pair.matrix(o.data.dtau_dv))


def test_forward_dynamics_derivatives_pinocchio(pair, assert_close):
    o = pair.oracle
    for x in pair.states():
        dq, dqd, dtau = pair.robot.forward_dynamics_derivatives(x["q"], x["qd"], x["tau"])
        pin.computeABADerivatives(o.model, o.data, o.config(x["q"]), o.tangent(x["qd"]), o.tangent(x["tau"]))
        Minv = np.triu(o.data.Minv) + np.triu(o.data.Minv, 1).T  # Pinocchio fills the upper triangle
        assert_close("dqdd_dq vs Pinocchio", dq, pair.matrix(o.data.ddq_dq), 1e-9)
        assert_close("dqdd_dqd vs Pinocchio", dqd, pair.matrix(o.data.ddq_dv), 1e-9)
        assert_close("dqdd_dtau vs Pinocchio", dtau, pair.matrix(Minv), 1e-9)


def test_gravity_jacobian_pinocchio(pair, assert_close):
    o = pair.oracle
    for x in pair.states():
        G = pin.computeGeneralizedGravityDerivatives(o.model, o.data, o.config(x["q"]))
        assert_close("G vs Pinocchio", pair.robot.gravity_jacobian(x["q"]), pair.matrix(G))


def test_batches_equal_single_calls(pair, assert_close):
    states = pair.states(4)
    Q, QD, QDD, TAU = (np.stack([x[k] for x in states]) for k in ("q", "qd", "qdd", "tau"))
    r = pair.robot
    batches = {
        "inverse_dynamics_derivatives": (r.inverse_dynamics_derivatives(Q, QD, QDD), (Q, QD, QDD)),
        "forward_dynamics_derivatives": (r.forward_dynamics_derivatives(Q, QD, TAU), (Q, QD, TAU)),
        "linearize": (r.linearize(Q, QD, QDD), (Q, QD, QDD)),
    }
    for name, (batch, inputs) in batches.items():
        for t in range(len(states)):
            single = getattr(r, name)(*(x[t] for x in inputs))
            for b, s in zip(batch, single):
                assert b.shape == (len(states),) + s.shape
                assert_close(f"batch {name}", b[t], s, 1e-14)
    G = r.gravity_jacobian(Q)
    for t in range(len(states)):
        assert_close("batch gravity_jacobian", G[t], r.gravity_jacobian(Q[t]), 1e-14)


# ---- the whole model against central differences ----

def full_model(random_robot_urdf, n=9, N=5, seed=4):
    """A branched random tree behind a coordinate map q_tree = T q + q0 onto N < n coordinates, with
    a coupled transmission and friction of every smooth kind (tanh Coulomb with Stribeck, viscous,
    LuGre's steady state)."""
    robot = rd.Robot.from_urdf(random_robot_urdf(n, seed, True))
    rng = np.random.default_rng(seed)
    limits = [rd._core.JointLimits(-np.inf, np.inf, np.inf, np.inf)] * N
    robot._model.set_coordinate_map(rng.normal(size=(n, N)), rng.normal(size=n), [f"c{i}" for i in range(N)],
                                    limits)
    robot._data = None
    robot.set_transmission(np.eye(N) * 50 + rng.normal(size=(N, N)), rotor_inertia=np.full(N, 1e-4))
    robot.set_friction(viscous=0.3, coulomb=[1.0, 0.8, 0.5, 1.2, 0.7], coulomb_negative=[0.6, 0.8, 0.6, 1.2, 0.6], breakaway=1.5,
                       stribeck_velocity=0.4, stribeck_exponent=[1.5, 2, 1.5, 2, 1.5], smoothing=[0.1, 0, 0.1, 0, 0.1],
                       model=["static", "lugre", "static", "lugre", "static"], sigma0=1e4)
    return robot


def test_full_model_finite_differences(random_robot_urdf, assert_close):
    robot = full_model(random_robot_urdf)
    rng = np.random.default_rng(5)
    N = robot.dof
    for _ in range(3):
        q, qd, qdd, tau = rng.normal(size=(4, N))
        dq, dqd = robot.inverse_dynamics_derivatives(q, qd, qdd)
        ones = np.ones((2 * N, 1))
        assert_close("full dtau_dq vs FD", dq,
                     central_differences(lambda Q: robot.inverse_dynamics(Q, ones * qd, ones * qdd), q), FD_TOL)
        assert_close("full dtau_dqd vs FD", dqd,
                     central_differences(lambda QD: robot.inverse_dynamics(ones * q, QD, ones * qdd), qd), FD_TOL)
        fq, fqd, ftau = robot.forward_dynamics_derivatives(q, qd, tau)
        fd = robot.forward_dynamics
        assert_close("full dqdd_dq vs FD", fq, central_differences(lambda Q: fd(Q, ones * qd, ones * tau), q), FD_TOL)
        assert_close("full dqdd_dqd vs FD", fqd,
                     central_differences(lambda QD: fd(ones * q, QD, ones * tau), qd), FD_TOL)
        assert_close("full dqdd_dtau vs FD", ftau,
                     central_differences(lambda U: fd(ones * q, ones * qd, U), tau), FD_TOL)
        assert_close("full G vs FD", robot.gravity_jacobian(q), central_differences(robot.gravity_torque, q), FD_TOL)


def test_friction_slopes():
    """dtau_f/dqd on the diagonal: the law's derivative away from 0; at qd = 0 with sgn Coulomb only
    F_V (the step is left out), with tanh smoothing F_V + F_S / epsilon."""
    robot = rd.Robot(gravity=(0, 0, 0))
    robot.add_body("slider", joint="prismatic", axis=(1, 0, 0), mass=2.0)
    at_rest = np.zeros(1)
    for smoothing, expected in ((0.0, 0.4), (0.05, 0.4 + 1.5 / 0.05)):
        robot.set_friction(viscous=0.4, coulomb=1.0, breakaway=1.5, stribeck_velocity=0.1, smoothing=smoothing)
        _, dqd = robot.inverse_dynamics_derivatives(at_rest, at_rest, at_rest)
        assert dqd[0, 0] == pytest.approx(expected, rel=1e-14)
        for v in (-0.3, -0.02, 0.07, 0.5):
            _, dqd = robot.inverse_dynamics_derivatives(at_rest, [v], at_rest)
            fd = central_differences(lambda QD: robot.friction_torque(QD), np.array([v]), 1e-7)
            assert dqd == pytest.approx(fd, rel=1e-7)


# ---- linearization ----

def test_linearize_along_trajectory(random_robot_urdf, assert_close):
    """A(t), B(t) from one batch call against central differences of the state equation
    xdot = (qd, FD(q, qd, u)) at u = ID(q_d, qd_d, qdd_d), and the formula of docs/math.md §4.3."""
    for robot in (rd.Robot.from_urdf(random_robot_urdf(7, 2, True)), full_model(random_robot_urdf)):
        N, T = robot.dof, 4
        rng = np.random.default_rng(6)
        Q, QD, QDD = rng.normal(size=(3, T, N))
        A, B = robot.linearize(Q, QD, QDD)
        assert A.shape == (T, 2 * N, 2 * N) and B.shape == (T, 2 * N, N)
        U = robot.inverse_dynamics(Q, QD, QDD)
        terms = robot.linearization_terms(Q, QD, QDD)
        for t in range(T):
            x, u = np.concatenate([Q[t], QD[t]]), U[t]
            ones = np.ones((4 * N, 1))

            def state_equation(X, W):
                return np.hstack([X[:, N:], robot.forward_dynamics(X[:, :N], X[:, N:], W)])

            assert_close("A(t) vs FD", A[t], central_differences(lambda X: state_equation(X, ones * u), x), FD_TOL)
            # linear in u: a large step has no truncation error and less rounding
            assert_close("B(t) vs FD", B[t],
                         central_differences(lambda W: state_equation(ones[: 2 * N] * x, W), u, 1e-3), FD_TOL)
            Minv = np.linalg.inv(terms.M[t])
            formula = np.block([[np.zeros((N, N)), np.eye(N)], [-Minv @ terms.D[t], -Minv @ terms.C2[t]]])
            assert_close("A(t) formula", A[t], formula, 1e-10)
            assert_close("B(t) formula", B[t], np.vstack([np.zeros((N, N)), Minv]), 1e-10)


def test_linearize_equilibrium(pair, assert_close):
    """At (q_e, 0): A = [[0, I], [-M^-1 G, 0]], B = [[0], [M^-1]] (docs/math.md §4.3)."""
    N = pair.robot.dof
    for x in pair.states(2):
        A, B = pair.robot.linearize(x["q"])
        Minv = np.linalg.inv(pair.robot.mass_matrix(x["q"]))
        G = pair.robot.gravity_jacobian(x["q"])
        assert_close("A at equilibrium", A, np.block([[np.zeros((N, N)), np.eye(N)], [-Minv @ G, np.zeros((N, N))]]))
        assert_close("B at equilibrium", B, np.vstack([np.zeros((N, N)), Minv]))


def test_linearization_terms_2r_closed_form(assert_close):
    """G, C1, C2, D of the 2R by hand from docs/math.md §1.1, and D = G + C1 + d(M qdd)/dq (De Luca's lecture (docs/math.md, References))."""
    robot = rd.models.planar_2r(**P)
    a2 = P["m2"] * P["l1"] * P["d2"]
    a4, a5 = P["g0"] * (P["m1"] * P["d1"] + P["m2"] * P["l1"]), P["g0"] * P["m2"] * P["d2"]
    rng = np.random.default_rng(7)
    for _ in range(3):
        q, qd, qdd = rng.normal(size=(3, 2))
        s1, s2, c2, s12 = np.sin(q[0]), np.sin(q[1]), np.cos(q[1]), np.sin(q[0] + q[1])
        G = np.array([[-a4 * s1 - a5 * s12, -a5 * s12], [-a5 * s12, -a5 * s12]])
        C1 = np.array([[0, -a2 * c2 * (qd[1] ** 2 + 2 * qd[0] * qd[1])], [0, a2 * c2 * qd[0] ** 2]])
        C2 = np.array([[-2 * a2 * s2 * qd[1], -2 * a2 * s2 * (qd[0] + qd[1])], [2 * a2 * s2 * qd[0], 0]])
        dMqdd = np.array([[0, -a2 * s2 * (2 * qdd[0] + qdd[1])], [0, -a2 * s2 * qdd[0]]])
        terms = robot.linearization_terms(q, qd, qdd)
        assert_close("2R M", terms.M, rigid_2r(q, qd)[0])
        assert_close("2R G", terms.G, G)
        assert_close("2R C1", terms.C1, C1)
        assert_close("2R C2", terms.C2, C2)
        assert_close("2R D", terms.D, G + C1 + dMqdd)


def test_upright_2r_is_unstable():
    """The 2R upright: G(q_e) is negative definite, so A has an eigenvalue with positive real part."""
    A, _ = rd.models.planar_2r().linearize([np.pi / 2, 0.0])
    assert np.linalg.eigvals(A).real.max() > 1.0


def test_linearize_errors():
    robot = rd.models.planar_2r()
    with pytest.raises(ValueError, match="both qd and qdd"):
        robot.linearize([0.1, 0.2], qd=[0.0, 0.0])
    with pytest.raises(ValueError, match="qdd has shape"):
        robot.linearize([0.1, 0.2], [0.0, 0.0], [0.0])
    with pytest.raises(ValueError, match="q has shape"):
        robot.inverse_dynamics_derivatives(np.zeros(3), np.zeros(2), np.zeros(2))
    with pytest.raises(ValueError, match="tau has shape"):
        robot.forward_dynamics_derivatives(np.zeros((4, 2)), np.zeros((4, 2)), np.zeros((3, 2)))
    with pytest.raises(ValueError, match="must be finite"):
        robot.gravity_jacobian([np.nan, 0.0])


# ---- elastic joints ----

def test_elastic_linearize_finite_differences(assert_close):
    robot = rd.models.planar_2r(**P)
    robot.set_friction(viscous=[0.2, 0.1])
    for kind, options in (("reduced", {}), ("complete", {"gear_ratio": [50.0, 30.0]})):
        ej = rd.ElasticJointRobot(robot, stiffness=[400.0, 250.0], motor_inertia=[1.5, 0.6], damping=[0.5, 0.3],
                                  model=kind, **options)
        rng = np.random.default_rng(8)
        X, TAU = rng.normal(size=(3, 8)), rng.normal(size=(3, 2))
        A, B = ej.linearize(X, TAU)
        for t in range(3):
            ones = np.ones((16, 1))
            assert_close(f"elastic A ({kind}) vs FD", A[t],
                         central_differences(lambda Y: ej.dynamics(Y, ones * TAU[t]), X[t]), FD_TOL)
            assert_close(f"elastic B ({kind}) vs FD", B[t],
                         central_differences(lambda W: ej.dynamics(ones[:4] * X[t], W), TAU[t], 1e-3), FD_TOL)
            single = ej.linearize(X[t], TAU[t])
            assert_close(f"elastic batch ({kind})", A[t], single[0], 1e-14)


def test_elastic_equilibrium_analytic(assert_close):
    """At an equilibrium of the reduced model: A = [[0, I], [-M^-1 (blockdiag(G, 0) + K_s), 0]] with
    M = blockdiag(M(q), B), K_s = [[K, -K], [-K, K]]."""
    robot = rd.models.planar_2r(**P)
    K, Bm = np.array([400.0, 250.0]), np.array([1.5, 0.6])
    ej = rd.ElasticJointRobot(robot, stiffness=K, motor_inertia=Bm)
    rest = ej.equilibrium(theta=[0.4, -0.3])
    A, B = ej.linearize(rest.state)
    q = rest.q
    M = np.block([[robot.mass_matrix(q), np.zeros((2, 2))], [np.zeros((2, 2)), np.diag(Bm)]])
    stiffness = np.block([[robot.gravity_jacobian(q) + np.diag(K), -np.diag(K)], [-np.diag(K), np.diag(K)]])
    Minv = np.linalg.inv(M)
    assert_close("elastic A at equilibrium", A, np.block([[np.zeros((4, 4)), np.eye(4)], [-Minv @ stiffness,
                                                                                            np.zeros((4, 4))]]))
    assert_close("elastic B at equilibrium", B, np.vstack([np.zeros((4, 2)), Minv[:, 2:]]))


def test_single_elastic_joint_frequency():
    """One elastic joint without gravity: eigenvalues of A are 0, 0 (the rigid rotation) and
    +-i omega with omega^2 = K (1/J + 1/B) (docs/math.md §3)."""
    J, K, Bm = 0.8, 300.0, 0.5
    link = rd.Robot(gravity=(0.0, 0.0, 0.0))
    link.add_body("link", mass=1.0, com=(0.3, 0, 0), inertia=np.diag([0.4, 0.4, J - 0.09]))
    assert link.mass_matrix([0.0])[0, 0] == pytest.approx(J)
    ej = rd.ElasticJointRobot(link, stiffness=K, motor_inertia=Bm)
    A, _ = ej.linearize(np.zeros(4))
    eigenvalues = np.linalg.eigvals(A)
    eigenvalues = eigenvalues[np.argsort(np.abs(eigenvalues))]
    omega = np.sqrt(K * (1.0 / J + 1.0 / Bm))
    # the zero pair is defective (q = theta turning together: A [1, 1, 0, 0] = 0, A [0, 0, 1, 1] =
    # [1, 1, 0, 0]), so rounding splits it by about sqrt(eps)
    assert np.abs(eigenvalues[:2]).max() < 1e-6
    assert np.allclose(A @ [1.0, 1.0, 0.0, 0.0], 0.0) and np.allclose(A @ [0.0, 0.0, 1.0, 1.0], [1, 1, 0, 0])
    assert np.allclose(eigenvalues[2:].real, 0.0, atol=1e-12)
    assert np.sort(eigenvalues[2:].imag) == pytest.approx([-omega, omega], rel=1e-12)


# ---- LQR ----

def test_lqr_riccati():
    A, B = rd.models.planar_2r().linearize([np.pi / 2, 0.0])
    Q, R = np.diag([10.0, 5.0, 1.0, 2.0]), np.diag([1.0, 0.5])
    K, S = rd.control.lqr(A, B, Q, R, riccati=True)
    residual = A.T @ S + S @ A - S @ B @ np.linalg.solve(R, B.T) @ S + Q
    assert np.abs(residual).max() <= 1e-9 * np.abs(S).max()
    assert np.allclose(K, np.linalg.solve(R, B.T @ S), rtol=1e-12)
    assert np.linalg.eigvals(A - B @ K).real.max() < 0.0
    assert np.allclose(rd.control.lqr(A, B, [10.0, 5.0, 1.0, 2.0], [1.0, 0.5]), K, rtol=1e-12)


def test_lqr_errors():
    A, B = np.eye(2), np.ones((2, 1))
    with pytest.raises(ValueError, match="A has shape"):
        rd.control.lqr(np.eye(3), B, np.eye(2), 1.0)
    with pytest.raises(ValueError, match="Q has shape"):
        rd.control.lqr(A, B, np.eye(3), 1.0)
    with pytest.raises(ValueError, match="R has shape"):
        rd.control.lqr(A, B, np.eye(2), np.eye(2))
    with pytest.raises(ValueError, match="B has shape"):
        rd.control.lqr(A, np.ones(2), np.eye(2), 1.0)
    with pytest.raises(ValueError, match="lqr"):  # the unstable mode along e2 is not controllable
        rd.control.lqr(np.eye(2), np.array([[1.0], [0.0]]), np.eye(2), 1.0)


def load_example():
    spec = importlib.util.spec_from_file_location("lqr_2r", ROOT / "examples" / "python" / "lqr_2r.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_lqr_example_stabilises():
    """examples/python/lqr_2r.py: the LQR law brings the upright 2R back from a perturbation; the
    gravity torque u_e alone lets it fall."""
    closed, held, x_e, A, B, K = load_example().stabilise()
    assert np.linalg.norm(closed.x[0] - x_e) > 0.05
    assert np.linalg.norm(closed.x[-1] - x_e) < 1e-6
    assert np.linalg.norm(held.x[-1] - x_e) > 1.0


def test_state_feedback_is_the_linear_law():
    """StateFeedback (C++ PD with a shifted reference) applies u_ref - K (x - x_ref) exactly."""
    robot = rd.models.planar_2r()
    rng = np.random.default_rng(9)
    K, x_ref, u_ref = rng.normal(size=(2, 4)) + np.hstack([5 * np.eye(2), np.eye(2)]), rng.normal(size=4), \
        rng.normal(size=2)
    x0 = x_ref + 0.01 * rng.normal(size=4)
    res = rd.simulate(robot, x0, 0.2, dt=1e-3, control=rd.control.StateFeedback(K, x_ref, u_ref))
    assert np.allclose(res.u, u_ref - (res.x - x_ref) @ K.T, rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="non-singular position gain"):
        rd.simulate(robot, x0, 0.1, dt=1e-3, control=rd.control.StateFeedback(np.zeros((2, 4)), x_ref))
