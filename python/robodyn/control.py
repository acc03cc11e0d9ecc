"""Built-in controllers for :func:`robodyn.simulate`, evaluated in C++ at every stage of the
integrator, or at every control instant under simulate's control_period (no Python call in the loop).

Gains Kp, Kd are scalars, (N,) diagonals or (N, N) matrices. The rigid state is
x = [q (nq), qd (nv)] (+ the LuGre states z), the elastic state x = [q, theta, qd, thetad].

On a Robot the controllers act on its actuated coordinates (Robot.actuated: by default all but
the six of a free-flyer base; Robot.set_actuated chooses): N = Robot.nu, gains (N, N), q_ref (N,)
and their output u (N,) drive tau = S^T u (S = Robot.selection_matrix). A fixed-base robot is fully
actuated (N = nv, S = I). PD, PDGravity and StateFeedback read q and qd of the actuated coordinates
from x; they need those to be coordinates of 1-dof joints. ComputedTorque refuses robots with
multi-dof joints: on a floating base tau = M qdd + h asks for the base's wrench, which no actuator gives.

    PD(Kp, Kd, q_ref)              tau = Kp (q_ref - q) - Kd qd
    PDGravity(Kp, Kd, q_ref, model=None)
                                   tau = Kp (q_ref - q) - Kd qd + g(q)
    ComputedTorque(Kp, Kd, t, q, qd, qdd, model=None)
                                   tau = M(q) (qdd_d + Kd (qd_d - qd) + Kp (q_d - q)) + c + g + tau_f,
                                   the reference samples (T,), (T, N) x 3 interpolated linearly
    ElasticPD(Kp, Kd, q_ref)       elastic joints: tau = g(q_ref) + Kp (theta_ref - theta) - Kd thetad,
                                   theta_ref = q_ref + K^-1 g(q_ref), q_ref the link reference
    OpenLoop(tau, t=None, zero_order_hold=False)
                                   tau(t) from samples (T, N) at times t (default: evenly over
                                   [0, t_final]), linear interpolation or zero-order hold
    StateFeedback(K, x_ref, u_ref=None)
                                   tau = u_ref - K (x - x_ref), x = [q, qd]: e.g. an LQR gain

PDGravity and ComputedTorque compute g, M, c, tau_f from `model` when given: an estimate of the
simulated robot (a Robot with the same coordinates, e.g. other masses), so that simulate closes
the loop of a controller that knows the robot imperfectly; default, the simulated robot itself.

lqr(A, B, Q, R) gives the LQR gain K of a linearized model (Robot.linearize, ElasticJointRobot.linearize).

Each controller's build(system, t_final) gives the C++ controller (robodyn._core.Controller) of its
law for `system` over [0, t_final], checking its gains and references; simulate calls it.

A Python function f(t, x) -> tau passed as ``control`` works as well; it is called with the GIL
at every stage (or control instant) and is much slower.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from . import _core
from ._arrays import finite_vector, real_array, require_finite
from .elastic import ElasticJointRobot
from .robot import Robot

__all__ = ["ComputedTorque", "ElasticPD", "OpenLoop", "PD", "PDGravity", "StateFeedback", "lqr"]


def _gain(name: str, value: Any, n: int) -> np.ndarray:
    """A gain matrix (n, n) from a scalar, a diagonal (n,) or a matrix (n, n)."""
    K = real_array(value, name)
    if K.ndim == 0 or K.shape == (n,):
        K = np.diag(np.broadcast_to(K, (n,)))
    if K.shape != (n, n):
        raise ValueError(f"{name} has shape {K.shape}, expected a scalar, ({n},) or ({n}, {n})")
    if not np.all(np.isfinite(K)):
        raise ValueError(f"{name} must be finite")
    return K


def _rigid(system: Any, controller: str) -> Robot:
    if not isinstance(system, Robot):
        raise ValueError(f"{controller} controls a Robot; use ElasticPD for an ElasticJointRobot")
    return system


def inputs(system: Any) -> int:
    """The number of inputs u of a system: Robot.nu, else its dof (motor torques, actuated coordinates)."""
    return system.nu if isinstance(system, Robot) else system.dof


def _controller_model(estimate: Optional[Robot], robot: Robot, controller: str) -> Any:
    """The model the controller computes with: the estimate's when given (a Robot with the robot's
    coordinates), else the simulated robot's."""
    if estimate is None:
        return robot.model
    if not isinstance(estimate, Robot):
        raise ValueError(f"{controller}: model must be a robodyn Robot (an estimate of the simulated robot), "
                         f"got {type(estimate).__name__}")
    if estimate.joint_names != robot.joint_names:
        raise ValueError(f"{controller}: model {estimate.name!r} has the coordinates {estimate.joint_names} "
                         f"({estimate.dof}), the simulated robot {robot.name!r} has {robot.joint_names} ({robot.dof}): "
                         "an estimate needs the same coordinates")
    return estimate.model


class PD:
    """u = Kp (q_ref - q) - Kd qd on the actuated coordinates (a Robot; N = Robot.nu)."""

    def __init__(self, Kp: Any, Kd: Any, q_ref: Any) -> None:
        self.Kp, self.Kd, self.q_ref = Kp, Kd, q_ref

    def build(self, system: Any, t_final: float) -> _core.Controller:
        robot = _rigid(system, type(self).__name__)
        N = robot.nu
        return _core.PD(robot.model, robot.actuated, _gain("Kp", self.Kp, N), _gain("Kd", self.Kd, N),
                        finite_vector(self.q_ref, "q_ref", N))


class PDGravity(PD):
    """u = Kp (q_ref - q) - Kd qd + S g(q) on the actuated coordinates (a Robot; N = Robot.nu): on a
    fully actuated robot q_ref is globally asymptotically stable without friction for positive
    definite Kp, Kd. model: a Robot whose g(q) is used (an estimate of the simulated robot with the
    same coordinates; default the simulated robot); an estimate g_hat moves the equilibrium to
    Kp (q_ref - q) = g(q) - g_hat(q). On a floating base S g compensates the joints only."""

    def __init__(self, Kp: Any, Kd: Any, q_ref: Any, model: Optional[Robot] = None) -> None:
        super().__init__(Kp, Kd, q_ref)
        self.model = model

    def build(self, system: Any, t_final: float) -> _core.Controller:
        robot = _rigid(system, "PDGravity")
        N = robot.nu
        # the C++ controller keeps the model it references alive (keep_alive in the binding)
        return _core.PDGravity(_controller_model(self.model, robot, "PDGravity"), _gain("Kp", self.Kp, N),
                               _gain("Kd", self.Kd, N), finite_vector(self.q_ref, "q_ref", N),
                               actuated=robot.actuated)


class ComputedTorque:
    """Feedback linearization tracking samples of (q_d, qd_d, qdd_d) at times t (a Robot):
    tau = rnea(q, qd, qdd_d + Kd (qd_d - qd) + Kp (q_d - q)); the error obeys
    e'' + Kd e' + Kp e = 0 when the model is exact. The reference is interpolated linearly
    and held outside [t_0, t_last]. model: a Robot whose dynamics rnea uses (an estimate of the
    simulated robot with the same coordinates; default the simulated robot). A robot with
    multi-dof joints (a floating base) is refused: ValueError."""

    def __init__(self, Kp: Any, Kd: Any, t: Any, q: Any, qd: Any, qdd: Any, model: Optional[Robot] = None) -> None:
        self.Kp, self.Kd, self.t, self.q, self.qd, self.qdd = Kp, Kd, t, q, qd, qdd
        self.model = model

    def build(self, system: Any, t_final: float) -> _core.Controller:
        robot = _rigid(system, "ComputedTorque")
        if robot.nq != robot.nv:
            raise ValueError(f"ComputedTorque needs a robot whose joints have one coordinate each; {robot.name!r} has "
                             f"the multi-dof joint '{robot.model.multi_dof_names[0]}' (on a floating base, "
                             "tau = M qdd + h asks for the base's wrench, which no actuator gives): use PD, "
                             "PDGravity, StateFeedback or a callable f(t, x) -> u")
        N = robot.dof
        t = real_array(self.t, "t")
        if t.ndim != 1:
            raise ValueError(f"t has shape {t.shape}, expected (T,)")
        require_finite(t, "t")
        return _core.ComputedTorque(_controller_model(self.model, robot, "ComputedTorque"), _gain("Kp", self.Kp, N),
                                    _gain("Kd", self.Kd, N), t, self.q, self.qd, self.qdd)


class ElasticPD:
    """Elastic joints: PD on the motor positions with constant gravity compensation,
    tau = g(q_ref) + Kp (theta_ref - theta) - Kd thetad with theta_ref = q_ref + K^-1 g(q_ref),
    so that (q_ref, theta_ref) is the equilibrium (an ElasticJointRobot; q_ref: link positions)."""

    def __init__(self, Kp: Any, Kd: Any, q_ref: Any) -> None:
        self.Kp, self.Kd, self.q_ref = Kp, Kd, q_ref

    def build(self, system: Any, t_final: float) -> _core.Controller:
        if not isinstance(system, ElasticJointRobot):
            raise ValueError("ElasticPD controls an ElasticJointRobot")
        N = system.dof
        return _core.ElasticPD(system.model.model, system.elastic_joints, _gain("Kp", self.Kp, N),
                               _gain("Kd", self.Kd, N), finite_vector(self.q_ref, "q_ref", N))


class OpenLoop:
    """Open-loop torques: samples tau (T, N) at times t (T,) (default: evenly spaced over
    [0, t_final]), interpolated linearly or held (zero_order_hold), held after the last sample.
    N: the system's inputs (Robot.nu on a Robot)."""

    def __init__(self, tau: Any, t: Optional[Any] = None, zero_order_hold: bool = False) -> None:
        self.tau, self.t, self.zero_order_hold = tau, t, zero_order_hold

    def build(self, system: Any, t_final: float) -> _core.Controller:
        tau = real_array(self.tau, "tau")
        N = inputs(system)
        if tau.ndim != 2 or tau.shape[1] != N:
            raise ValueError(f"open-loop tau has shape {tau.shape}, expected (T, {N}): one column per input "
                             f"(actuated coordinate)")
        t = np.linspace(0.0, t_final, len(tau)) if self.t is None else self.t
        return _core.OpenLoop(t, tau, self.zero_order_hold)


class StateFeedback:
    """Linear state feedback u = u_ref - K (x - x_ref) on x = [q, qd] of the actuated coordinates
    (a Robot, N = Robot.nu; LuGre states are not fed back): K (N, 2N), x_ref (2N,), u_ref (N,) (default 0), e.g. an LQR gain at an
    equilibrium (x_ref = [q_e, 0], u_ref = g(q_e)). It runs in C++ as the PD law tau = Kp (q_r - q) -
    Kd qd with Kp = K[:, :N], Kd = K[:, N:] and q_r = q_ref + Kp^-1 (u_ref + Kd qd_ref), the same
    affine law; it needs a non-singular position gain Kp (ValueError otherwise: use a Python
    controller f(t, x) then)."""

    def __init__(self, K: Any, x_ref: Any, u_ref: Optional[Any] = None) -> None:
        self.K, self.x_ref, self.u_ref = K, x_ref, u_ref

    def build(self, system: Any, t_final: float) -> _core.Controller:
        robot = _rigid(system, "StateFeedback")
        N = robot.nu
        K = real_array(self.K, "K")
        if K.shape != (N, 2 * N) or not np.all(np.isfinite(K)):
            raise ValueError(f"K has shape {K.shape}, expected finite ({N}, {2 * N})")
        x_ref = finite_vector(self.x_ref, "x_ref", 2 * N)
        u_ref = np.zeros(N) if self.u_ref is None else finite_vector(self.u_ref, "u_ref", N)
        Kp, Kd = K[:, :N], K[:, N:]
        condition = np.linalg.cond(Kp)
        if not condition < 1e12:
            raise ValueError(f"StateFeedback needs a non-singular position gain K[:, :{N}] (condition number "
                             f"{condition:.3e}); use a Python controller f(t, x)")
        q_r = x_ref[:N] + np.linalg.solve(Kp, u_ref + Kd @ x_ref[N:])
        return _core.PD(robot.model, robot.actuated, Kp, Kd, q_r)


def _square(name: str, value: Any, n: int) -> np.ndarray:
    M = real_array(value, name)
    if M.shape != (n, n):
        raise ValueError(f"{name} has shape {M.shape}, expected ({n}, {n})")
    if not np.all(np.isfinite(M)):
        raise ValueError(f"{name} must be finite")
    return M


def lqr(A: Any, B: Any, Q: Any, R: Any, riccati: bool = False) -> Any:
    """The continuous-time LQR gain of dx/dt = A x + B u minimising the integral of x^T Q x + u^T R u:
    u = -K x with K = R^-1 B^T S (m, n), S the stabilising solution of the algebraic Riccati equation
    A^T S + S A - S B R^-1 B^T S + Q = 0 (scipy.linalg.solve_continuous_are). A (n, n), B (n, m);
    Q and R are scalars, diagonals or matrices ((n, n), (m, m)). Returns K, or (K, S) when riccati.
    ValueError for shapes that do not match, non-finite entries, or when no stabilising solution
    exists ((A, B) not stabilisable, R not positive definite, ...)."""
    from scipy.linalg import solve_continuous_are

    B = real_array(B, "B")
    if B.ndim != 2:
        raise ValueError(f"B has shape {B.shape}, expected (n, m)")
    n, m = B.shape
    A = _square("A", A, n)
    Q, R = _gain("Q", Q, n), _gain("R", R, m)
    if not np.all(np.isfinite(B)):
        raise ValueError("B must be finite")
    try:
        S = solve_continuous_are(A, B, Q, R)
    except (np.linalg.LinAlgError, ValueError) as error:
        raise ValueError(f"lqr: no stabilising Riccati solution ({error})") from None
    K = np.linalg.solve(R, B.T @ S)
    growth = np.linalg.eigvals(A - B @ K).real.max()
    if not growth < 0.0:
        raise ValueError(f"lqr: the Riccati solution does not stabilise A - B K (largest real part of its "
                         f"eigenvalues {growth:.3e}): is (A, B) stabilisable?")
    return (K, S) if riccati else K
