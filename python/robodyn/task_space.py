"""Task-space dynamics of a frame and coordinate changes p = f(q) (docs/math.md §4).

Task space (operational space) of the origin of a frame, with task rows x = S [p; phi] chosen
from the 6 rows [linear; angular] of robot.jacobian (base coordinates), J = S J_6:

    Lambda(q) xdd + mu(q, qd) + p(q) = F,         tau = J^T F + N tau_0
    Lambda = (J M^-1 J^T)^-1,  Jbar = M^-1 J^T Lambda,  N = I - J^T Jbar^T
    mu = Lambda (J M^-1 c - Jdot qd) = Jbar^T c - Lambda Jdot qd,   p = Lambda J M^-1 g = Jbar^T g

Jbar is the dynamically consistent (M-weighted) generalized inverse: J Jbar = I, and a torque
N tau_0 causes no task acceleration (J M^-1 N = 0) and no task force (Jbar^T N = 0); a
pseudo-inverse has neither property. With damping lambda > 0, Lambda = (J M^-1 J^T + lambda^2 I)^-1
stays bounded at a singularity, at the price of J Jbar != I.

A coordinate change p = f(q) with a square, non-singular J = df/dq gives the model in p:
M_p = J^-T M J^-1, c_p = J^-T c - M_p Jdot qd, g_p = J^-T g, S_p = J^-T (S - M J^-1 Jdot) J^-1
(Mdot_p - 2 S_p skew-symmetric), u_q = J^T u_p.

Friction is a joint-space force and is not part of c, mu or c_p: add J^-T tau_f (square) or
Jbar^T tau_f (task space) when the robot has friction. M includes the motors' B_m.

task_space and coordinate_change take a Robot and use its public evaluations only (jacobian,
mass_matrix, ...); Robot.task_space and Robot.coordinate_change call them.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any, Callable, Iterator, Optional, Sequence, Union

import numpy as np

from ._arrays import real_array

ROW_NAMES = {"x": 0, "y": 1, "z": 2, "wx": 3, "wy": 4, "wz": 5}
ROW_GROUPS = {"all": (0, 1, 2, 3, 4, 5), "linear": (0, 1, 2), "angular": (3, 4, 5)}
MAX_CONDITION = 1e10  # default bound on the condition number of J M^-1 J^T
ComplexWarning = getattr(np, "exceptions", np).ComplexWarning  # np.exceptions from NumPy 1.25 on

Rows = Union[None, str, Sequence[Union[int, str]]]


def task_rows(rows: Rows) -> tuple:
    """The row indices (into [linear; angular]) that `rows` names: None or "all" (the 6 rows),
    "linear", "angular", or a sequence of indices 0..5 and names "x", "y", "z", "wx", "wy", "wz"."""
    if rows is None:
        return ROW_GROUPS["all"]
    if isinstance(rows, str):
        if rows in ROW_GROUPS:
            return ROW_GROUPS[rows]
        if rows in ROW_NAMES:
            return (ROW_NAMES[rows],)
        raise ValueError(f"rows {rows!r} is not one of {[*ROW_GROUPS, *ROW_NAMES]} or a sequence of them")
    out = []
    for row in rows:
        if isinstance(row, str) and row in ROW_NAMES:
            out.append(ROW_NAMES[row])
        elif isinstance(row, (int, np.integer)) and not isinstance(row, bool) and 0 <= row < 6:
            out.append(int(row))
        else:
            raise ValueError(f"rows: {row!r} is neither a row index 0..5 nor one of {list(ROW_NAMES)}")
    if not out or len(set(out)) != len(out):
        raise ValueError(f"rows must name distinct task rows, got {rows!r}")
    return tuple(out)


def _t(A: np.ndarray) -> np.ndarray:
    """The transpose of each matrix of a stack (..., r, c)."""
    return np.swapaxes(A, -1, -2)


def _sym(A: np.ndarray) -> np.ndarray:
    return 0.5 * (A + _t(A))


def _mv(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """A x for stacks of matrices and vectors."""
    return np.einsum("...ij,...j->...i", A, x)


def _check_conditioned(condition: Any, limit: float, what: str, hint: str) -> None:
    """ValueError when a condition number (a float or one per sample) exceeds `limit`."""
    kappa = np.atleast_1d(condition)
    bad = np.flatnonzero(~(kappa <= limit))  # inf and nan count as singular
    if bad.size:
        where = f" at sample {bad[0]} ({bad.size} of {kappa.size} samples)" if np.ndim(condition) else ""
        raise ValueError(f"{what} is singular or ill-conditioned{where}: condition number {kappa[bad[0]]:.3e} "
                         f"> max_condition {limit:.1e}; {hint}")


@dataclass(frozen=True)
class TaskSpace:
    """Task-space dynamics of a frame origin at (q, qd): every field has a leading (T,) axis for a
    batch. m = len(rows) task rows, N joints."""

    frame: str               # the frame whose origin is the task point
    rows: tuple              # the task rows, indices into [x, y, z, wx, wy, wz]
    damping: float           # lambda of the damped inverse (0: exact)
    condition: Any           # condition number of J M^-1 J^T (float, or (T,))
    jacobian: np.ndarray     # J (m, N): xd = J qd
    jdot_qd: np.ndarray      # Jdot qd (m,): xdd = J qdd + Jdot qd
    inertia: np.ndarray      # Lambda (m, m)
    mu: np.ndarray           # mu (m,), the task-space Coriolis and centrifugal force
    p: np.ndarray            # p (m,), the task-space gravity force
    jbar: np.ndarray         # Jbar (N, m), the dynamically consistent inverse
    nullspace: np.ndarray    # N = I - J^T Jbar^T (N, N): torques N tau_0 leave the task alone


def task_space(robot: Any, q: Any, qd: Any, frame: Optional[str] = None, rows: Rows = None,
               damping: float = 0.0, max_condition: float = MAX_CONDITION) -> TaskSpace:
    """The task-space dynamics of the origin of `frame` (default: the end effector); see the
    module docstring. q (nq,) and qd (N,), or (T, nq) and (T, N) for a batch (one C++ call per term).

    rows selects the task rows from [x, y, z, wx, wy, wz] (task_rows); the default is all six. A
    robot that cannot move all of them, such as a planar arm (its J has zero rows), must name the
    rows it controls, e.g. rows=("x", "y"). With damping == 0, a condition number of J M^-1 J^T
    above max_condition (a singular configuration, or dependent rows) raises ValueError; damping
    lambda > 0 gives Lambda = (J M^-1 J^T + lambda^2 I)^-1 instead, which never fails.
    """
    selected = task_rows(rows)
    damping = float(damping)
    if not (np.isfinite(damping) and damping >= 0.0):
        raise ValueError(f"damping must be finite and >= 0, got {damping}")
    frame = robot.end_effector if frame is None else frame
    q, qd = real_array(q, "q"), real_array(qd, "qd")
    if q.ndim not in (1, 2) or qd.shape != q.shape[:-1] + (robot.dof,):
        raise ValueError(f"qd has shape {qd.shape}, expected {q.shape[:-1] + (robot.dof,)} for q of shape {q.shape}")
    J = robot.jacobian(q, frame)[..., selected, :]
    Jdot_qd = robot.jdot_qd(q, qd, frame)[..., selected]
    M, c, g = robot.mass_matrix(q), robot.coriolis(q, qd), robot.gravity_torque(q)
    # Lambda^-1 = J M^-1 J^T, checked before it is inverted
    Minv_JT = np.linalg.solve(M, _t(J))
    A = _sym(J @ Minv_JT)
    condition = np.linalg.cond(A)
    if damping == 0.0:
        _check_conditioned(condition, max_condition, f"J M^-1 J^T of frame '{frame}', rows {selected},",
                           "the task rows are not independent here (a singular configuration, or more rows than "
                           "the robot moves: a planar arm needs rows=('x', 'y')); pass damping > 0 for the "
                           "damped inverse")
    Lambda = _sym(np.linalg.inv(A + damping ** 2 * np.eye(len(selected))))
    Jbar = Minv_JT @ Lambda
    return TaskSpace(
        frame=frame, rows=selected, damping=damping,
        condition=float(condition) if np.ndim(condition) == 0 else condition,
        jacobian=J, jdot_qd=Jdot_qd, inertia=Lambda,
        mu=_mv(_t(Jbar), c) - _mv(Lambda, Jdot_qd), p=_mv(_t(Jbar), g),
        jbar=Jbar, nullspace=np.eye(robot.dof) - _t(J) @ _t(Jbar),
    )


@dataclass(frozen=True)
class CoordinateChange:
    """The dynamic model M_p pdd + c_p + g_p = u_p in coordinates p = f(q) at (q, qd).
    Unpacks as (M, c, g)."""

    M: np.ndarray     # M_p = J^-T M J^-1 (N, N)
    c: np.ndarray     # c_p = J^-T c - M_p Jdot qd (N,)
    g: np.ndarray     # g_p = J^-T g (N,)
    S: np.ndarray     # S_p = J^-T (S - M J^-1 Jdot) J^-1: c_p = S_p pd, Mdot_p - 2 S_p skew
    p: np.ndarray     # f(q)
    pd: np.ndarray    # J qd
    J: np.ndarray     # df/dq
    Jdot: np.ndarray  # dJ/dt along qd
    condition: float  # condition number of J M^-1 J^T = M_p^-1

    def __iter__(self) -> Iterator[np.ndarray]:
        return iter((self.M, self.c, self.g))


COMPLEX_STEP = 1e-30  # complex-step size: its truncation error h^2 is far below rounding


def _jacobian_rate(f: Callable, q: np.ndarray, qd: np.ndarray, J: np.ndarray) -> np.ndarray:
    """dJ/dt along qd, Im J(q + i h qd) / h (complex step: exact to rounding for a real-analytic f
    written with complex-safe operations), verified against a central difference of J."""
    hint = ("f must accept complex q and keep the imaginary part (complex-step derivative; e.g. np.cos, not "
            "math.cos, no float casts), or pass jdot(q, qd) -> dJ/dt")
    with warnings.catch_warnings():
        warnings.simplefilter("error", ComplexWarning)
        try:
            Jc = np.asarray(f(q + 1j * COMPLEX_STEP * qd)[1])
        except (TypeError, ComplexWarning) as error:
            raise ValueError(f"coordinate_change: {hint} ({error})") from None
    Jdot = np.imag(Jc) / COMPLEX_STEP
    speed = np.linalg.norm(qd)
    if speed == 0.0:
        return Jdot
    # a central difference along u = qd / |qd| catches an f that drops the imaginary part
    u, h = qd / speed, 1e-6 * max(1.0, np.linalg.norm(q))
    D_fd = (np.asarray(f(q + h * u)[1], dtype=float) - np.asarray(f(q - h * u)[1], dtype=float)) / (2.0 * h)
    if np.linalg.norm(Jdot / speed - D_fd) > 1e-5 * (np.linalg.norm(D_fd) + np.linalg.norm(J)):
        raise ValueError(f"coordinate_change: the complex-step dJ/dt disagrees with a central difference: {hint}")
    return Jdot


def coordinate_change(robot: Any, f: Callable, q: Any, qd: Any, jdot: Optional[Callable] = None,
                      max_condition: float = MAX_CONDITION) -> CoordinateChange:
    """The dynamic model in coordinates p = f(q) at one sample (q, qd), (N,) each.

    f(q) -> (p, J): p (N,) and its square Jacobian J = df/dq (N, N). Jdot = dJ/dt along qd comes
    from jdot(q, qd) -> (N, N) when given, else from f itself by a complex step,
    Im J(q + i h qd) / h with h = 1e-30, exact to rounding (no truncation error at that h) when f
    is real-analytic and written with complex-safe NumPy operations; a central-difference check
    raises ValueError when f is not. A condition number of J M^-1 J^T (= M_p^-1) above
    max_condition raises ValueError (a singular J). Redundant or partial tasks: task_space.
    """
    q, qd = real_array(q, "q"), real_array(qd, "qd")
    N = robot.dof
    for name, x in (("q", q), ("qd", qd)):
        if x.shape != (N,):
            raise ValueError(f"{name} has shape {x.shape}, expected ({N},): coordinate_change takes one sample")
    p, J = (np.asarray(x, dtype=float) for x in f(q)[:2])
    if J.shape != (N, N):
        raise ValueError(f"f returned J of shape {J.shape}, expected ({N}, {N}) (square; redundant or partial "
                         f"tasks: robot.task_space)")
    Jdot = _jacobian_rate(f, q, qd, J) if jdot is None else np.asarray(jdot(q, qd), dtype=float)
    if Jdot.shape != (N, N):
        raise ValueError(f"jdot returned shape {Jdot.shape}, expected ({N}, {N})")
    M, c, g, S = robot.mass_matrix(q), robot.coriolis(q, qd), robot.gravity_torque(q), robot.coriolis_matrix(q, qd)
    condition = float(np.linalg.cond(_sym(J @ np.linalg.solve(M, J.T))))
    _check_conditioned(condition, max_condition, "J M^-1 J^T of the coordinate change",
                       "J = df/dq is singular here (p does not determine q locally)")
    Jinv = np.linalg.inv(J)
    M_p = _sym(Jinv.T @ M @ Jinv)
    return CoordinateChange(
        M=M_p, c=Jinv.T @ c - M_p @ (Jdot @ qd), g=Jinv.T @ g, S=Jinv.T @ (S - M @ Jinv @ Jdot) @ Jinv,
        p=p, pd=J @ qd, J=J, Jdot=Jdot, condition=condition,
    )
