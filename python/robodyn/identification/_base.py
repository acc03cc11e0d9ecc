"""The base parameters of a robot: the independent combinations of its dynamic parameters that the
joint torques determine (docs/identification.md, "Base parameters").

The regressor Y(q, qd, qdd) (N, P) of tau = Y pi (Robot.regressor, docs/math.md §4.7) has dependent
columns: parameters that never move a joint torque, and parameters that act only together. Stacked
over random samples, W = [Y(x_1); ...; Y(x_S)] has the rank r of the regressor as a function, and a
QR factorization with column pivoting, W P = Q R, orders its columns so that the first r are
independent (Gautier 1990, "Numerical calculation of the base inertial parameters of robots"):

    W [P_1 P_2] = Q [[R_11, R_12], [0, ~0]],   W_2 = W_1 K,   K = R_11^-1 R_12,

hence W pi = W_1 (pi_1 + K pi_2) = W_1 beta: beta = pi_1 + K pi_2 are the base parameters and W_1
the base regressor.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np
import scipy.linalg

from .._arrays import real_array

#: |R_ii| <= TOLERANCE |R_11| counts as zero: a dependent column leaves a residual of rounding size,
#: some 1e-15 |R_11|; an independent one, on the robots of the tests, above 1e-5 |R_11|.
TOLERANCE = 1e-10
#: the default number of random samples (each N rows of W)
SAMPLES = 200
#: the half width of the box sampled for a coordinate without limits: radians (a full turn) or metres
FREE_SPAN = {"revolute": np.pi, "prismatic": 1.0}
#: |K_ij| below this is a zero of rounding, left out of the names
NAME_ZERO = 1e-9


@dataclass(frozen=True)
class BaseParameters:
    """The base parameters beta = pi[columns] + K pi[dependent] of the full vector pi (P,) of
    Robot.regressor / Robot.dynamic_parameters with the same friction and motors, and
    Y pi = base_regressor(Y) beta for every Y of that robot."""

    columns: np.ndarray         # (r,) indices into pi of the independent columns, in pivot order
    dependent: np.ndarray       # (P - r,) the other indices
    combination: np.ndarray     # K (r, P - r)
    names: list                 # (r,) readable, e.g. "Izz_link1 + 0.25*m_link2"
    parameter_names: list       # (P,) the names of pi
    friction: tuple             # the friction columns, ("viscous", "coulomb", "offset") or a part
    motors: bool                # whether the rotor inertia columns are in pi
    diagonal: np.ndarray = field(repr=False)  # (P,) |R_ii| / |R_11| of the pivoted QR, the rank's margin

    @property
    def count(self) -> int:
        """r, the number of base parameters."""
        return int(self.columns.size)

    @property
    def matrix(self) -> np.ndarray:
        """E (r, P) with beta = E pi: the identity on the columns, K on the dependent ones."""
        E = np.zeros((self.count, len(self.parameter_names)))
        E[np.arange(self.count), self.columns] = 1.0
        E[:, self.dependent] = self.combination
        return E

    def values(self, pi: Any) -> np.ndarray:
        """beta (..., r) of pi (..., P)."""
        x = real_array(pi, "pi")
        if x.ndim == 0 or x.shape[-1] != len(self.parameter_names):
            raise ValueError(f"values: pi has shape {x.shape}, expected (..., {len(self.parameter_names)})")
        return x[..., self.columns] + x[..., self.dependent] @ self.combination.T

    def base_regressor(self, Y: Any) -> np.ndarray:
        """Y[..., columns]: the columns of the regressor Y (..., N, P) that multiply beta."""
        Y = real_array(Y, "Y")
        if Y.ndim < 2 or Y.shape[-1] != len(self.parameter_names):
            raise ValueError(f"base_regressor: Y has shape {Y.shape}, expected (..., N, {len(self.parameter_names)})")
        return Y[..., self.columns]


def _coefficient(k: float) -> str:
    """ + 0.25*, - 2*, + (a unit coefficient) for the readable names, rounded to 4 digits."""
    sign = "-" if k < 0 else "+"
    text = f"{abs(k):.4g}"
    return f" {sign} " if text == "1" else f" {sign} {text}*"


def readable_names(names: list, columns: np.ndarray, dependent: np.ndarray, K: np.ndarray) -> list:
    """"Izz_link1 + 0.25*m_link2 + 0.5*mx_link1"-style names of the base parameters (display only)."""
    scale = max(1.0, float(np.abs(K).max(initial=0.0)))
    result = []
    for i, j in enumerate(columns):
        terms = [f"{_coefficient(K[i, k])}{names[d]}" for k, d in enumerate(dependent)
                 if abs(K[i, k]) > NAME_ZERO * scale]
        result.append(names[j] + "".join(terms))
    return result


def sample_box(robot: Any) -> tuple:
    """(lower, upper) of the configurations sampled: the joint limits, FREE_SPAN where there are none."""
    limits = robot.limits
    span = np.array([FREE_SPAN[kind] for kind in robot.joint_types])
    lower, upper = limits.lower.copy(), limits.upper.copy()
    lower = np.where(np.isfinite(lower), lower, np.where(np.isfinite(upper), upper - 2.0 * span, -span))
    upper = np.where(np.isfinite(upper), upper, lower + 2.0 * span)
    return lower, upper


def random_states(robot: Any, samples: int, seed: int) -> tuple:
    """q uniform in sample_box, qd and qdd standard normal: (samples, N) each. A robot with
    multi-dof joints draws q (samples, nq) by Robot.random_configuration instead."""
    rng = np.random.default_rng(seed)
    if getattr(robot, "multi_dof_joints", None):
        q = np.array([robot.random_configuration(rng) for _ in range(samples)])
    else:
        lower, upper = sample_box(robot)
        q = lower + (upper - lower) * rng.random((samples, robot.dof))
    return q, rng.standard_normal((samples, robot.dof)), rng.standard_normal((samples, robot.dof))


def pivoted_rank(W: np.ndarray, tolerance: float) -> tuple:
    """(r, R, pivots, |R_ii| / |R_11|) of the pivoted QR W P = Q R; r counts |R_ii| > tolerance |R_11|."""
    R, pivots = scipy.linalg.qr(W, mode="r", pivoting=True)
    d = np.abs(np.diag(R))
    relative = np.zeros(W.shape[1])
    relative[:d.size] = d / d[0] if d.size and d[0] > 0 else 0.0
    return int(np.count_nonzero(relative > tolerance)), R, pivots, relative


def combination(R: np.ndarray, r: int) -> np.ndarray:
    """K = R_11^-1 R_12 (r, P - r)."""
    return scipy.linalg.solve_triangular(R[:r, :r], R[:r, r:]) if r else np.zeros((0, R.shape[1]))


def friction_names(friction: Any) -> tuple:
    """The friction argument as a tuple of names (a comma-separated string too); Robot.regressor checks them."""
    if isinstance(friction, str):
        return tuple(name.strip() for name in friction.split(",") if name.strip())
    return tuple(friction)


def base_parameters(robot: Any, friction: Any = (), motors: bool = False, samples: int = SAMPLES,
                    tolerance: float = TOLERANCE, seed: int = 0) -> BaseParameters:
    """The base parameters of `robot` with the friction columns `friction` (names of "viscous",
    "coulomb", "offset", or a comma-separated string) and, with `motors`, the rotor inertias.

    W stacks Robot.regressor over `samples` seeded random states: q uniform within the joint limits
    (a full turn, or +-1 m, for a coordinate without limits; Robot.random_configuration on a robot
    with multi-dof joints), qd and qdd standard normal. Its
    pivoted QR (scipy.linalg.qr, pivoting=True) keeps the columns with |R_ii| > tolerance |R_11|:
    tolerance is relative to the largest pivot, |R_11| = the largest column norm of W, so that it
    does not depend on the units of the torques (see TOLERANCE for the margin on both sides).
    Structure only: the result depends on the kinematics, gravity, friction law and transmission,
    not on the inertial values of the robot.
    """
    samples = int(samples)
    if samples < 1:
        raise ValueError(f"base_parameters: samples={samples} must be at least 1")
    if not (np.isfinite(tolerance) and 0.0 < tolerance < 1.0):
        raise ValueError(f"base_parameters: tolerance={tolerance!r} must lie in (0, 1)")
    friction = friction_names(friction)
    names = robot.parameter_names(friction=friction, motors=motors)
    q, qd, qdd = random_states(robot, samples, seed)
    W = robot.regressor(q, qd, qdd, friction=friction, motors=motors).reshape(-1, len(names))
    r, R, pivots, relative = pivoted_rank(W, tolerance)
    K = combination(R, r)
    columns, dependent = pivots[:r], pivots[r:]
    return BaseParameters(columns, dependent, K, readable_names(names, columns, dependent, K), list(names),
                          friction, bool(motors), relative)


def unseen(base: BaseParameters, W_b: np.ndarray, tolerance: Optional[float] = None) -> list:
    """The names of the base parameters that the stacked base regressor W_b of some data (or the
    R of its QR) cannot tell apart from the others: those its pivoted QR puts after its rank
    (empty when W_b has full column rank)."""
    r, _, pivots, _ = pivoted_rank(W_b, TOLERANCE if tolerance is None else tolerance)
    return [base.names[k] for k in pivots[r:]]
