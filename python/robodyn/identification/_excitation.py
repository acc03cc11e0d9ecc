"""Excitation trajectories for dynamic identification (docs/identification.md, "Excitation").

Each joint follows a finite Fourier series of base frequency f (w_f = 2 pi f) with L harmonics
(Swevers, Ganseman, Tukel, De Schutter, Van Brussel 1997, "Optimal robot excitation and
identification"),

    q_i(t)   = q0_i + sum_l a_il / (l w_f) sin(l w_f t) - b_il / (l w_f) cos(l w_f t),
    qd_i(t)  = sum_l a_il cos(l w_f t) + b_il sin(l w_f t),
    qdd_i(t) = sum_l l w_f (b_il cos(l w_f t) - a_il sin(l w_f t)),

periodic with period 1/f and at rest at t = 0 (qd = qdd = 0: sum_l a_il = 0, sum_l l b_il = 0),
hence at the end of every whole period. excitation() maximizes a criterion of the information
matrix A = W^T W, W the base regressor stacked over S samples of one period, with the position,
velocity, acceleration and effort limits imposed at the samples:

    "log_det"     log det A (D-optimality, as Swevers et al.),
    "sphericity"  log det A - P log(tr A / P), the log of Mauchly's (1940, "Significance test for
                  sphericity of a normal n-variate distribution") sphericity det A / (tr A / P)^P:
                  D-optimality blind to the overall scale of W, <= 0 with equality iff all P
                  singular values of W are equal (cond W = 1), so it evens them out.

IPOPT through CasADi with the exact gradient (d log det A = tr(A^-1 dA), dA = 2 W^T dW in the
directions of x, dW from robot.regressor_derivatives), the exact effort Jacobian
(robot.inverse_dynamics_derivatives, robot.mass_matrix) and a limited-memory Hessian. With
Coulomb columns the criterion takes their sign law as tanh(qd_i / eps_i), eps_i 5 % of joint i's
top speed at the start, so that it stays differentiable where a sample's velocity changes sign;
the reported condition and log_det are the model's own. The effort is the inverse dynamics of
the robot as it is (its template, e.g. CAD, inertias, friction and motors). The start is a
seeded random series scaled into the limits: random_excitation().
"""

from __future__ import annotations

import math
import numbers
import time
import warnings
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Optional

import numpy as np
import scipy.linalg
import scipy.sparse as sp

from .. import _multi_dof
from .._arrays import positive, real_array, require_finite
from .._casadi import nlp_callback
from ..robot import Robot
from ._base import BaseParameters, base_parameters

__all__ = ["CRITERIA", "Excitation", "FourierCoefficients", "excitation", "random_excitation"]

CRITERIA = ("sphericity", "log_det")

_SAMPLES_PER_HARMONIC = 20  # default samples: 20 in each period of the highest harmonic
_SMOOTHING = 0.05           # the criterion's Coulomb columns: tanh(qd / eps), eps 5 % of the joint's top speed
_SHRINK = 0.95              # a random series shrinks by this factor until its effort is within the limits
_SHRINK_STEPS = 100         # ... at most this often (0.95^100 < 0.6 %)
_CONSTRAINT_TOLERANCE = 1e-9  # IPOPT's constr_viol_tol: the limits hold at the samples to this
_ACCEPTABLE_ITERATIONS = 5    # IPOPT stops once the criterion has changed by less than tol this often


class FourierCoefficients(NamedTuple):
    """The joints' Fourier series: offsets q0 (N,), coefficients a and b (N, L)."""

    q0: np.ndarray
    a: np.ndarray
    b: np.ndarray


def _basis(t: np.ndarray, harmonics: int, w: float) -> tuple:
    """The series' basis at times t (T,): for q, qd and qdd the pair (of a, of b), each (T, L),
    so that q = q0 + Bq_a a^T + Bq_b b^T and so on."""
    lw = w * np.arange(1, harmonics + 1)
    phase = np.outer(t, lw)
    sin, cos = np.sin(phase), np.cos(phase)
    return (sin / lw, -cos / lw), (cos, sin), (-lw * sin, lw * cos)


def _at_rest(a: np.ndarray, b: np.ndarray) -> tuple:
    """(a, b) projected onto qd(0) = sum_l a_il = 0 and qdd(0) = w_f sum_l l b_il = 0."""
    l = np.arange(1, a.shape[1] + 1)
    return a - a.mean(axis=1, keepdims=True), b - np.outer(b @ l, l) / (l @ l)


@dataclass(frozen=True)
class Excitation:
    """A periodic excitation trajectory: each joint a finite Fourier series (module docstring).

    coefficients: FourierCoefficients (q0 (N,), a and b (N, L)); base_frequency f [Hz]; duration
    (a whole number of periods 1/f); t (S,): the sample times of one period where the limits are
    imposed and the base regressor W is stacked; condition: cond(W) (2-norm); log_det:
    log det(W^T W); solver_stats: seed, and for an optimized trajectory criterion, objective (its value), solver,
    status, success, iterations, time [s] and the start's objective, condition and log_det."""

    coefficients: FourierCoefficients
    base_frequency: float
    duration: float
    t: np.ndarray
    condition: float
    log_det: float
    solver_stats: dict = field(default_factory=dict)

    @property
    def harmonics(self) -> int:
        return self.coefficients.a.shape[1]

    def sample(self, t: Any) -> tuple:
        """(q, qd, qdd) at the times t: (T, N) each for t (T,), (N,) each for a number."""
        times = real_array(t, "t")
        if times.ndim > 1:
            raise ValueError(f"t has shape {times.shape}, expected a number or (T,)")
        require_finite(times, "t")
        q0, a, b = self.coefficients
        basis = _basis(np.atleast_1d(times), self.harmonics, 2.0 * math.pi * self.base_frequency)
        q, qd, qdd = (Ba @ a.T + Bb @ b.T for Ba, Bb in basis)
        q = q + q0
        return (q[0], qd[0], qdd[0]) if times.ndim == 0 else (q, qd, qdd)


class _Limits(NamedTuple):
    """(N,) each: position range, and bounds on |qd|, |qdd| and |tau| (inf: none)."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    effort: np.ndarray


class _Design:
    """The optimization in x = [a (L, N), b (L, N), q0 (N)], raveled (a_il at l N + i): the motion
    at the S samples t, the criterion of its base regressor W (columns of base, friction and
    motors), the effort and the linear constraints, with their derivatives."""

    def __init__(self, robot: Robot, t: np.ndarray, harmonics: int, frequency: float, base: BaseParameters,
                 columns: tuple, limits: _Limits, criterion: str) -> None:
        self.robot, self.t, self.L, self.N = robot, t, harmonics, robot.dof
        self.frequency, self.w = frequency, 2.0 * math.pi * frequency
        self.base, (self.friction, self.motors), self.limits, self.criterion = base, columns, limits, criterion
        self.basis = _basis(t, harmonics, self.w)
        self.n = (2 * harmonics + 1) * self.N
        self.effort_joints = np.flatnonzero(np.isfinite(limits.effort))
        names = robot.parameter_names(friction=self.friction, motors=self.motors)
        self.coulomb = np.array([k for k, name in enumerate(names) if name.startswith("fc_")], dtype=int)
        self.smoothing: Optional[np.ndarray] = None  # (N,) eps of the criterion's tanh(qd / eps), set by smooth

    def smooth(self, x: np.ndarray) -> None:
        """The criterion's Coulomb columns become tanh(qd_i / eps_i), eps_i a fraction _SMOOTHING of
        joint i's largest speed at x, so that the criterion is differentiable where a sample's
        velocity changes sign (the model's sign law, sgn without smoothing, jumps there)."""
        if self.coulomb.size:
            self.smoothing = _SMOOTHING * np.abs(self.motion(x)[1]).max(axis=0)

    # ---- x and the motion ----
    def coefficients(self, x: np.ndarray) -> FourierCoefficients:
        LN = self.L * self.N
        return FourierCoefficients(x[2 * LN:].copy(), x[:LN].reshape(self.L, self.N).T.copy(),
                                   x[LN:2 * LN].reshape(self.L, self.N).T.copy())

    @staticmethod
    def pack(c: FourierCoefficients) -> np.ndarray:
        return np.concatenate([c.a.T.ravel(), c.b.T.ravel(), c.q0])

    def motion(self, x: np.ndarray) -> tuple:
        """(q, qd, qdd) at the samples, (S, N) each."""
        q0, a, b = self.coefficients(x)
        q, qd, qdd = (Ba @ a.T + Bb @ b.T for Ba, Bb in self.basis)
        return q + q0, qd, qdd

    def jacobian(self, h: tuple) -> np.ndarray:
        """dy/dx of outputs y_s (M,) that depend on sample s alone, from h = (dy/dq, dy/dqd, dy/dqdd)
        at each sample, (S, M, N) each: (S, M, n), by the chain rule through q(t_s; x)."""
        (Sq, Cq), (Sd, Cd), (Sa, Ca) = self.basis
        da = sum(np.einsum("sl,sim->silm", B, hk) for B, hk in zip((Sq, Sd, Sa), h))
        db = sum(np.einsum("sl,sim->silm", B, hk) for B, hk in zip((Cq, Cd, Ca), h))
        S, M = h[0].shape[:2]
        return np.concatenate([da.reshape(S, M, -1), db.reshape(S, M, -1), h[0]], axis=2)

    # ---- the information ----
    def regressor(self, x: np.ndarray, smoothed: bool = False) -> np.ndarray:
        """W: the base regressor stacked over the samples, (S N, P_b); smoothed: with the criterion's
        Coulomb columns (smooth)."""
        q, qd, qdd = self.motion(x)
        Y = self.robot.regressor(q, qd, qdd, friction=self.friction, motors=self.motors)
        if smoothed and self.smoothing is not None:
            Y[:, np.arange(self.N), self.coulomb] = np.tanh(qd / self.smoothing)
        return self.base.base_regressor(Y).reshape(len(self.t) * self.N, -1)

    def regressor_derivatives(self, x: np.ndarray) -> tuple:
        """dY/dq, dY/dqd, dY/dqdd at the samples, (S, N, P, N) each, of the smoothed regressor."""
        q, qd, qdd = self.motion(x)
        dq, dqd, dqdd = self.robot.regressor_derivatives(q, qd, qdd, friction=self.friction, motors=self.motors)
        if self.smoothing is not None:
            joints = np.arange(self.N)
            dqd[:, joints, self.coulomb, joints] = (1.0 - np.tanh(qd / self.smoothing) ** 2) / self.smoothing
        return dq, dqd, dqdd

    def information(self, x: np.ndarray, smoothed: bool = False) -> tuple:
        """(W, A = W^T W, the Cholesky factor of A or None where A is singular). A by Cholesky, not W
        by QR: LAPACK's QR of a tall W is slow on a loaded machine (OpenBLAS' threads wait)."""
        W = self.regressor(x, smoothed)
        A = W.T @ W
        try:
            return W, A, np.linalg.cholesky(A)
        except np.linalg.LinAlgError:
            return W, A, None

    def log_det(self, x: np.ndarray) -> float:
        """log det(W^T W) = 2 sum log L_jj, A = L L^T (-inf where W loses rank)."""
        L = self.information(x)[2]
        return -math.inf if L is None else 2.0 * float(np.sum(np.log(np.diag(L))))

    def objective(self, x: np.ndarray) -> float:
        """The criterion: log det A, less P log(tr A / P) for "sphericity" (-inf where W loses rank),
        of the smoothed regressor."""
        W, A, L = self.information(x, smoothed=True)
        if L is None:
            return -math.inf
        value = 2.0 * float(np.sum(np.log(np.diag(L))))
        if self.criterion == "sphericity":
            value -= A.shape[0] * math.log(np.trace(A) / A.shape[0])
        return value

    def objective_gradient(self, x: np.ndarray) -> np.ndarray:
        """d criterion/dx = <G, dW/dx> (Frobenius), G = d criterion/dW: d log det A/dW = 2 W A^-1 and
        d (P log tr A)/dW = 2 P W / tr A."""
        W, A, L = self.information(x, smoothed=True)
        G = 2.0 * W @ scipy.linalg.cho_solve((L, True), np.eye(A.shape[0]))
        if self.criterion == "sphericity":
            G -= 2.0 * A.shape[0] / np.trace(A) * W
        derivatives = self.regressor_derivatives(x)
        G_full = np.zeros(derivatives[0].shape[:3])  # G on all the columns of Y, zero off the base ones
        G_full[..., self.base.columns] = G.reshape(len(self.t), self.N, -1)
        h = tuple(np.einsum("sij,sijm->sm", G_full, dY)[:, None, :] for dY in derivatives)
        return self.jacobian(h).sum(axis=(0, 1))

    def condition(self, x: np.ndarray) -> float:
        return float(np.linalg.cond(self.regressor(x)))

    # ---- the constraints ----
    def effort(self, x: np.ndarray) -> np.ndarray:
        """tau at the samples of the joints with an effort limit, (S, M)."""
        return self.robot.inverse_dynamics(*self.motion(x))[:, self.effort_joints]

    def effort_jacobian(self, x: np.ndarray) -> np.ndarray:
        """d tau/dx, (S M, n): dtau/dq, dtau/dqd from the C++ derivatives, dtau/dqdd = M(q)."""
        q, qd, qdd = self.motion(x)
        dq, dqd = self.robot.inverse_dynamics_derivatives(q, qd, qdd)
        rows = self.effort_joints
        h = (dq[:, rows], dqd[:, rows], self.robot.mass_matrix(q)[:, rows])
        return self.jacobian(h).reshape(-1, self.n)

    def linear(self) -> tuple:
        """(A, lower, upper): the linear constraints lower <= A x <= upper, A sparse: q, qd and
        qdd at the samples within their limits (rows s N + i; rows without a bound left out), then
        the rest at t = 0, qd(0) = qdd(0) = 0."""
        S, I, lim = len(self.t), sp.identity(self.N), self.limits
        offset = (np.ones((S, 1)), np.zeros((S, 1)), np.zeros((S, 1)))
        blocks = [sp.hstack([sp.kron(Ba, I), sp.kron(Bb, I), sp.kron(c, I)])
                  for (Ba, Bb), c in zip(self.basis, offset)]
        lower = [np.tile(lim.lower, S), np.tile(-lim.velocity, S), np.tile(-lim.acceleration, S)]
        upper = [np.tile(lim.upper, S), np.tile(lim.velocity, S), np.tile(lim.acceleration, S)]
        A, lo, hi = sp.vstack(blocks).tocsr(), np.concatenate(lower), np.concatenate(upper)
        bounded = np.isfinite(lo) | np.isfinite(hi)
        rest = _basis(np.zeros(1), self.L, self.w)[1:]
        A_rest = sp.vstack([sp.hstack([sp.kron(Ba, I), sp.kron(Bb, I), sp.csr_matrix((self.N, self.N))])
                            for Ba, Bb in rest])
        zero = np.zeros(2 * self.N)
        return sp.vstack([A[bounded], A_rest]).tocsc(), np.concatenate([lo[bounded], zero]), \
            np.concatenate([hi[bounded], zero])

    # ---- the results ----
    def random(self, seed: int) -> np.ndarray:
        """x of a seeded random series at rest, each joint scaled to touch its position, velocity or
        acceleration limit at the samples, then all shrunk together by _SHRINK until the effort is
        within its limits: q0 the middle of the range, a and b standard normal before scaling."""
        rng = np.random.default_rng(seed)
        lim = self.limits
        a, b = _at_rest(*rng.standard_normal((2, self.N, self.L)))
        q0 = (lim.lower + lim.upper) / 2.0
        shape = self.pack(FourierCoefficients(np.zeros(self.N), a, b))
        p, pd, pdd = self.motion(shape)
        with np.errstate(divide="ignore", invalid="ignore"):
            room = np.where(p > 0.0, (lim.upper - q0) / p, np.where(p < 0.0, (lim.lower - q0) / p, np.inf))
        scale = np.min([room.min(axis=0), lim.velocity / np.abs(pd).max(axis=0),
                        lim.acceleration / np.abs(pdd).max(axis=0)], axis=0)
        for k in range(_SHRINK_STEPS):
            c = (_SHRINK**k * scale)[:, None]
            x = self.pack(FourierCoefficients(q0, c * a, c * b))
            if np.all(np.abs(self.effort(x)) <= lim.effort[self.effort_joints]):
                return x
        raise ValueError(f"effort limits tau_max = {lim.effort} are too tight: even a random series shrunk "
                         f"{_SHRINK**_SHRINK_STEPS:.2g} times around the middle of the joint ranges "
                         f"q0 = {q0} exceeds them; give larger tau_max")

    def excitation(self, x: np.ndarray, duration: float, stats: dict) -> Excitation:
        c = self.coefficients(x)
        a, b = _at_rest(c.a, c.b)  # exactly at rest (the solver holds the rest to its tolerance)
        x = self.pack(FourierCoefficients(c.q0, a, b))
        return Excitation(FourierCoefficients(c.q0, a, b), self.frequency, duration, self.t, self.condition(x),
                          self.log_det(x), stats)


# ---- IPOPT ----
def _progress_bar(enabled: bool, total: int) -> Any:
    """A tqdm bar over the IPOPT iterations when tqdm is installed and `enabled`, else None."""
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="it", desc="excitation", leave=False)


def _maximize(design: _Design, x0: np.ndarray, max_iter: int, tol: float, progress: bool) -> tuple:
    """(x, stats): IPOPT maximizing the criterion from x0. The criterion and the effort are one
    CasADi callback with an exact Jacobian callback; the linear constraints a sparse matrix."""
    try:
        import casadi as ca
    except ImportError:
        raise ImportError("robodyn.identification.excitation needs CasADi (IPOPT): "
                          "pip install 'robodyn[optimal]'") from None
    n, m = design.n, len(design.t) * design.effort_joints.size
    A, lower, upper = design.linear()

    def values(x: np.ndarray) -> tuple:
        """x -> (-criterion, tau at the samples)."""
        return -design.objective(x), design.effort(x).ravel() if m else np.zeros(0)

    def derivatives(x: np.ndarray) -> tuple:
        """x -> (the gradient of -criterion, the effort Jacobian)."""
        return -design.objective_gradient(x), ca.DM(design.effort_jacobian(x) if m else np.zeros((0, n)))

    bar = _progress_bar(progress, max_iter)

    class Iteration(ca.Callback):
        """Advances the progress bar once an IPOPT iteration (IPOPT reports the start as iteration 0)."""

        def __init__(self) -> None:
            ca.Callback.__init__(self)
            self.started = False
            self.construct("robodyn_excitation_iteration", {})

        def get_n_in(self) -> int:
            return ca.nlpsol_n_out()

        def get_n_out(self) -> int:
            return 1

        def get_name_in(self, i: int) -> str:
            return ca.nlpsol_out(i)

        def get_sparsity_in(self, i: int) -> Any:
            rows = {"f": 1, "x": n, "lam_x": n, "g": A.shape[0] + m, "lam_g": A.shape[0] + m}
            return ca.Sparsity.dense(rows[ca.nlpsol_out(i)], 1) if ca.nlpsol_out(i) in rows else ca.Sparsity(0, 0)

        def eval(self, arg: list) -> list:
            if bar is not None and self.started:
                bar.update(1)
            self.started = True
            return [0]

    problem = nlp_callback(ca, "robodyn_excitation", n, m, values, derivatives)
    iteration = Iteration()
    x = ca.MX.sym("x", n)
    f, tau = problem(x)
    A_dm = ca.DM(ca.Sparsity(A.shape[0], n, A.indptr.tolist(), A.indices.tolist()), A.data)
    g = ca.vertcat(ca.mtimes(A_dm, x), tau)
    # stop once the criterion changes by less than tol over _ACCEPTABLE_ITERATIONS (the limits holding);
    # AMD ordering: MUMPS' automatic choice fills in the dense effort rows (100 times slower at S N = 1800)
    options = {"ipopt.tol": 1e-8, "ipopt.acceptable_tol": 1e-2, "ipopt.acceptable_obj_change_tol": tol,
               "ipopt.acceptable_iter": _ACCEPTABLE_ITERATIONS, "ipopt.max_iter": max_iter,
               "ipopt.constr_viol_tol": _CONSTRAINT_TOLERANCE,
               "ipopt.acceptable_constr_viol_tol": _CONSTRAINT_TOLERANCE,
               "ipopt.hessian_approximation": "limited-memory", "ipopt.mumps_pivot_order": 0,
               "ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False, "iteration_callback": iteration}
    solver = ca.nlpsol("robodyn_excitation_ipopt", "ipopt", {"x": x, "f": f, "g": g}, options)
    lim = design.limits
    tau_max = np.tile(lim.effort[design.effort_joints], len(design.t))
    lbx = np.concatenate([np.full(2 * design.L * design.N, -np.inf), lim.lower])
    ubx = np.concatenate([np.full(2 * design.L * design.N, np.inf), lim.upper])
    start = time.perf_counter()
    try:
        out = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=np.concatenate([lower, -tau_max]),
                     ubg=np.concatenate([upper, tau_max]))
    finally:
        if bar is not None:
            bar.close()
    stats = solver.stats()
    status = stats["return_status"]
    return np.array(out["x"]).ravel(), {"solver": "ipopt", "status": status,
                                        "success": status in ("Solve_Succeeded", "Solved_To_Acceptable_Level"),
                                        "iterations": int(stats["iter_count"]), "time": time.perf_counter() - start}


# ---- inputs ----
def _per_joint_bound(value: Any, name: str, robot: Robot, default: np.ndarray) -> np.ndarray:
    """A bound > 0 per joint, (N,): `value` (a number or (N,); inf: none), or `default`."""
    v = default if value is None else real_array(value, name)
    v = np.full(robot.dof, float(v)) if v.ndim == 0 else v
    if v.shape != (robot.dof,) or np.any(np.isnan(v)) or np.any(v <= 0.0):
        raise ValueError(f"{name} must be a number or ({robot.dof},) of values > 0 (inf: no limit), got {value}")
    return v


def _position(value: Any, name: str, robot: Robot, default: np.ndarray) -> np.ndarray:
    """A finite position bound per joint, (N,), `value` or else `default` (the robot's limits)."""
    v = default if value is None else real_array(value, name)
    v = np.full(robot.dof, float(v)) if v.ndim == 0 else v
    if v.shape != (robot.dof,):
        raise ValueError(f"{name} has shape {v.shape}, expected a number or ({robot.dof},)")
    missing = np.flatnonzero(~np.isfinite(v))
    if missing.size:
        i = missing[0]
        where = "the robot has no position limit" if value is None else f"{name} = {v[i]}"
        raise ValueError(f"joint '{robot.joint_names[i]}': {where}; an excitation needs a finite position "
                         f"range for every joint: pass {name}")
    return v


def _limits(robot: Robot, q_lower: Any, q_upper: Any, qd_max: Any, qdd_max: Any, tau_max: Any) -> _Limits:
    """The limits: the robot's (robot.limits) where not given; no acceleration limit by default."""
    robot_limits = robot.limits
    lower = _position(q_lower, "q_lower", robot, robot_limits.lower)
    upper = _position(q_upper, "q_upper", robot, robot_limits.upper)
    empty = np.flatnonzero(lower >= upper)
    if empty.size:
        i = empty[0]
        raise ValueError(f"joint '{robot.joint_names[i]}': the position range [{lower[i]}, {upper[i]}] is empty")
    return _Limits(lower, upper, _per_joint_bound(qd_max, "qd_max", robot, robot_limits.velocity),
                   _per_joint_bound(qdd_max, "qdd_max", robot, np.full(robot.dof, np.inf)),
                   _per_joint_bound(tau_max, "tau_max", robot, robot_limits.effort))


def _integer(value: Any, name: str, minimum: int) -> int:
    """`value` as an int >= minimum; ValueError naming `name` otherwise."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _design(robot: Robot, duration: Any, harmonics: Any, base_frequency: Any, friction: Any, motors: bool,
            samples: Any, limits: tuple, criterion: str = CRITERIA[0]) -> tuple:
    """(design, duration), the inputs checked."""
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be a robodyn.Robot, got {type(robot).__name__}")
    _multi_dof.refuse(robot.model, "excitation", FOURIER)
    if criterion not in CRITERIA:
        raise ValueError(f"criterion {criterion!r} is not one of {list(CRITERIA)}")
    duration = positive(duration, "duration")
    harmonics = _integer(harmonics, "harmonics", 2)  # qd(0) = qdd(0) = 0 leave one harmonic no motion
    frequency = 1.0 / duration if base_frequency is None else positive(base_frequency, "base_frequency")
    periods = duration * frequency
    if abs(periods - round(periods)) > 1e-9 * periods or round(periods) < 1:
        raise ValueError(f"duration = {duration} must be a whole number of periods 1/base_frequency = "
                         f"{1.0 / frequency}, so that the trajectory ends at rest")
    samples = _integer(_SAMPLES_PER_HARMONIC * harmonics if samples is None else samples, "samples",
                       2 * harmonics + 1)
    robot.parameter_names(friction=friction, motors=motors)  # ValueError naming an unknown friction name
    bounds = _limits(robot, *limits)
    # midway between the rest at t = 0, where sgn(qd) of Coulomb friction would jump with rounding
    t = (np.arange(samples) + 0.5) / (samples * frequency)
    base = base_parameters(robot, friction=friction, motors=motors)
    return _Design(robot, t, harmonics, frequency, base, (friction, motors), bounds, criterion), duration


#: Why excitation trajectories refuse multi-dof joints: each coordinate is a Fourier series, which
#: a quaternion or a planar (cos, sin) pair of unit norm is not.
FOURIER = "each coordinate of q is a Fourier series, and a quaternion or (cos, sin) pair must keep unit norm"


def random_excitation(robot: Robot, duration: float, harmonics: int = 5, base_frequency: Optional[float] = None,
                      friction: Any = (), motors: bool = False, samples: Optional[int] = None, q_lower: Any = None,
                      q_upper: Any = None, qd_max: Any = None, qdd_max: Any = None, tau_max: Any = None,
                      seed: int = 0) -> Excitation:
    """A seeded random Fourier series within the limits, unoptimized: the start of excitation() with
    the same arguments and the baseline it is measured against. a and b are standard normal, made
    to rest at t = 0; q0 is the middle of each joint's range; each joint is scaled to touch its
    tightest position, velocity or acceleration limit at the samples, then all together shrunk in
    5 % steps until the effort is within its limits. Arguments as for excitation()."""
    design, duration = _design(robot, duration, harmonics, base_frequency, friction, motors, samples,
                               (q_lower, q_upper, qd_max, qdd_max, tau_max))
    return design.excitation(design.random(seed), duration, {"seed": seed})


def excitation(robot: Robot, duration: float, harmonics: int = 5, base_frequency: Optional[float] = None,
               friction: Any = (), motors: bool = False, samples: Optional[int] = None, q_lower: Any = None,
               q_upper: Any = None, qd_max: Any = None, qdd_max: Any = None, tau_max: Any = None,
               criterion: str = "sphericity", seed: int = 0, max_iter: int = 500, tol: float = 1e-4,
               progress: bool = True) -> Excitation:
    """The excitation trajectory of most information: the finite Fourier series (module docstring;
    Swevers et al. 1997) that maximizes a criterion of A = W^T W, W the base regressor of
    base_parameters(robot, friction, motors) stacked over the samples, within the limits.

    duration [s]: a whole number of periods 1/base_frequency (default base_frequency = 1/duration,
    one period); harmonics L >= 2 (one harmonic cannot leave the rest); friction, motors: the
    regressor's columns (robot.regressor).
    samples S: the times (k + 1/2) / (S f), k < S, of one period (none at the rest, t = 0), where
    the limits are imposed and W is stacked (default 20 L; > 2 L). Limits, at the samples:
    q_lower <= q <= q_upper, |qd| <= qd_max, |qdd| <= qdd_max, |tau| <= tau_max, each a number or
    (N,); default the robot's limits (robot.limits; every joint needs a finite position range), no
    acceleration limit; inf: none.
    tau is the inverse dynamics of the robot as it is, with its template (e.g. CAD) inertias.
    Between two samples, h = 1/(S f) apart, a quantity whose second time derivative stays within D
    exceeds its bound by at most D h^2 / 8 (the error of linear interpolation).
    criterion: "sphericity" (log det A - P log(tr A / P), which evens out the singular values of
    W) or "log_det" (log det A, D-optimality), see the module docstring. seed: the random start
    (random_excitation with the same arguments). IPOPT (limited-memory Hessian) stops once the
    criterion has changed by less than tol (relative) in 5 iterations with the limits holding, at
    convergence, or after max_iter iterations (with a RuntimeWarning); progress: a tqdm bar over
    its iterations. The result's condition is cond(W), which is not optimized itself (it is not
    smooth), and log_det is log det A whatever the criterion."""
    max_iter = _integer(max_iter, "max_iter", 1)
    tol = positive(tol, "tol")
    design, duration = _design(robot, duration, harmonics, base_frequency, friction, motors, samples,
                               (q_lower, q_upper, qd_max, qdd_max, tau_max), criterion)
    x0 = design.random(seed)
    design.smooth(x0)
    if not math.isfinite(design.objective(x0)):
        raise ValueError(f"the base regressor of the random start has rank < {design.base.count} at the "
                         f"{design.t.size} samples: give more samples or harmonics")
    x, stats = _maximize(design, x0, max_iter, tol, progress)
    if not stats["success"]:
        warnings.warn(f"excitation: IPOPT did not converge ({stats['status']}); the result is its last iterate, "
                      f"which may exceed the limits", RuntimeWarning, stacklevel=2)
    stats.update(seed=seed, criterion=criterion, objective=design.objective(x),
                 start_objective=design.objective(x0), start_condition=design.condition(x0),
                 start_log_det=design.log_det(x0))
    return design.excitation(x, duration, stats)
