"""Dynamic identification from a measured motion: tau = W_b beta + rho, solved by ordinary or weighted
least squares or, physically consistent, by a semidefinite program (docs/identification.md).

W_b stacks the base regressor over the samples, one row per joint and sample. Only the robot's
kinematics, joint limits, friction law and transmission enter it; its inertial values enter only
as the optional prior, and as the template that fills the directions the data cannot see in the
full vector of an OLS or WLS estimate.
"""

from __future__ import annotations

import copy
import functools
import warnings
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Optional

import numpy as np
import scipy.linalg

from .. import _multi_dof
from .._arrays import real_array, require_finite
from . import _physical, _signals
from ._base import TOLERANCE, BaseParameters, base_parameters, friction_names, unseen

METHODS = ("ols", "wls", "physical")
#: the progress bar shows once the work has taken this long (at the start of its next stage)
PROGRESS_AFTER_S = 2.0
#: a joint's noise level below this share of the largest counts as this share (exact data)
NOISE_FLOOR = 1e-9


@dataclass(frozen=True)
class Identification:
    """The result of identify(): the base parameters and what they predict.

    .parameters is the full vector pi (P,) in the order of robot.parameter_names(friction, motors):
    for "physical" the constrained solution; for "ols" and "wls" the vector nearest (Euclidean
    norm) to the robot's own values that reproduces the estimated base parameters exactly, which
    may be non-physical (then .robot loads it with a robodyn.ModelWarning naming the body).
    """

    method: str
    base: BaseParameters
    base_parameters: np.ndarray   # beta (r,)
    std_percent: np.ndarray       # (r,) 100 sigma_beta / |beta| from the covariance sigma^2 (W^T W)^-1
    covariance: np.ndarray        # (r, r) of beta
    residual_rms: np.ndarray      # (N,) per joint, of the (filtered) torques used
    noise: np.ndarray             # (N,) the per-joint residual standard deviations that weight "wls"/"physical"
    condition: float              # of the stacked base regressor W_b
    parameters: np.ndarray        # (P,) the full vector (see the class doc)
    cutoff: Optional[float]       # the low-pass cut-off in Hz when qd and qdd were derived from q, else None
    samples: int                  # the samples used (after the filter's margins)
    template: Any = field(repr=False)  # a copy of the robot given, for its kinematics

    @property
    def base_names(self) -> list:
        return self.base.names

    @property
    def friction(self) -> tuple:
        return self.base.friction

    @property
    def motors(self) -> bool:
        return self.base.motors

    @functools.cached_property
    def robot(self) -> Any:
        """A copy of the robot with .parameters (Robot.set_dynamic_parameters): bodies, and the
        friction levels and rotor inertias that were identified; the rest as the robot had them.
        A non-physical body loads with a robodyn.ModelWarning; what no robot holds (a negative
        mass, friction level or rotor inertia, possible in an OLS or WLS estimate) raises ValueError."""
        robot = copy.deepcopy(self.template)
        robot.set_dynamic_parameters(self.parameters, friction=self.friction, motors=self.motors)
        return robot

    def predict(self, q: Any, qd: Any, qdd: Any) -> np.ndarray:
        """The torques W_b(q, qd, qdd) beta: (N,) or (T, N)."""
        Y = self.template.regressor(q, qd, qdd, friction=self.friction, motors=self.motors)
        return self.base.base_regressor(Y) @ self.base_parameters

    def to_urdf(self, path: Any = None) -> str:
        """Robot.to_urdf of .robot: URDF keeps the bodies, viscous and symmetric Coulomb friction."""
        return self.robot.to_urdf(path)

    def save(self, path: Any) -> None:
        """Robot.save of .robot: robodyn's model format keeps everything, rotor inertias and friction offsets too."""
        self.robot.save(path)


class _Stages:
    """A tqdm bar over identify's stages (when tqdm is installed and `enabled`), shown once the work
    has taken PROGRESS_AFTER_S."""

    def __init__(self, enabled: bool, stages: list) -> None:
        self.bar = None
        if enabled:
            try:
                from tqdm import tqdm
            except ImportError:
                return
            self.bar = tqdm(total=len(stages), desc="identify", unit="stage", delay=PROGRESS_AFTER_S)

    def next(self, stage: str) -> None:
        """Marks the previous stage done and names the one starting."""
        if self.bar is not None:
            self.bar.set_postfix_str(stage, refresh=False)
            self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _trajectory(robot: Any, t: Any, q: Any, tau: Any, qd: Any, qdd: Any) -> tuple:
    """The data as checked float arrays: t (T,), q, tau, qd, qdd (T, N) (qd, qdd None when not given)."""
    t = real_array(t, "t")
    if t.ndim != 1:
        raise ValueError(f"t has shape {t.shape}, expected (T,)")
    require_finite(t, "t")
    if (qd is None) != (qdd is None):
        raise ValueError("identify: give both qd and qdd, or neither (then they are derived from q)")
    if qd is None and getattr(robot, "multi_dof_joints", None):
        _multi_dof.refuse(robot.model, "identify", "give qd and qdd: they are not central differences of a q "
                          "with quaternions or (cos, sin) pairs")
    arrays = {}
    nq = getattr(robot, "nq", robot.dof)
    for name, value in (("q", q), ("tau", tau), ("qd", qd), ("qdd", qdd)):
        if value is None and name in ("qd", "qdd"):
            continue
        x = real_array(value, name)
        n = nq if name == "q" else robot.dof
        if x.shape != (t.size, n):
            raise ValueError(f"{name} has shape {x.shape}, expected ({t.size}, {n}): one row per time in t")
        require_finite(x, name)
        arrays[name] = x
    if np.any(np.diff(t) <= 0.0):
        raise ValueError("t must be strictly increasing")
    return t, arrays["q"], arrays["tau"], arrays.get("qd"), arrays.get("qdd")


def _options(method: str, prior_weight: float) -> float:
    if method not in METHODS:
        raise ValueError(f"identify: method={method!r} is not one of {list(METHODS)}")
    prior_weight = float(prior_weight)
    if not (np.isfinite(prior_weight) and prior_weight >= 0.0):
        raise ValueError(f"identify: prior_weight={prior_weight!r} must be a finite number >= 0")
    return prior_weight


def _joint_noise(rho: np.ndarray, W_b: np.ndarray) -> np.ndarray:
    """sigma_j (N,) of the residuals rho (T, N): ||rho_j||^2 / (T - r_j), r_j the base parameters in
    joint j's equations (Gautier & Poignet 2001); floored at NOISE_FLOOR of the largest."""
    T = rho.shape[0]
    r_j = np.count_nonzero(np.any(W_b != 0.0, axis=0), axis=-1)  # W_b (T, N, r)
    sigma = np.sqrt(np.sum(rho**2, axis=0) / np.maximum(T - r_j, 1))
    largest = sigma.max()
    return np.maximum(sigma, NOISE_FLOOR * largest) if largest > 0.0 else np.ones_like(sigma)


def _fit(Q: np.ndarray, R: np.ndarray, y: np.ndarray) -> tuple:
    """(beta, covariance) of the least-squares fit A beta ~ y, A = Q R: covariance
    sigma^2 (A^T A)^-1 = sigma^2 R^-1 R^-T with sigma^2 = ||rho||^2 / (rows - r)."""
    z = Q.T @ y
    rows, r = Q.shape
    sigma2 = float(np.sum((y - Q @ z) ** 2)) / max(rows - r, 1)
    R_inv = scipy.linalg.solve_triangular(R, np.eye(r))
    return scipy.linalg.solve_triangular(R, z), sigma2 * R_inv @ R_inv.T


def _nearest(E: np.ndarray, beta: np.ndarray, template: np.ndarray) -> np.ndarray:
    """The pi closest to `template` with E pi = beta: template + E^+ (beta - E template)."""
    return template + np.linalg.lstsq(E, beta - E @ template, rcond=None)[0]


def _ridge(A: np.ndarray, y: np.ndarray, E: np.ndarray, prior: np.ndarray, weight: float) -> np.ndarray:
    """pi minimizing ||A E pi - y||^2 + weight ||pi - prior||^2 (weight > 0)."""
    AE = A @ E
    lhs = np.vstack([AE, np.sqrt(weight) * np.eye(E.shape[1])])
    rhs = np.concatenate([y - AE @ prior, np.zeros(E.shape[1])])
    return prior + np.linalg.lstsq(lhs, rhs, rcond=None)[0]


def _physically_consistent(fit: _Fit, E: np.ndarray, bodies: int, names: list, own: np.ndarray,
                           prior_weight: float) -> np.ndarray:
    """The full vector of the constrained weighted fit (_physical.solve). Where the unconstrained
    optimum (the WLS beta, or the ridge solution with a prior) has a feasible full vector, the
    one nearest to the solver's x, that vector is the constrained optimum too, and exact: it
    replaces the solver's, which is only as accurate as its tolerances."""
    C = _physical.sign_constraints(names)
    prior = own if prior_weight > 0.0 else None
    x, solved = _physical.solve(fit.R, fit.Q.T @ fit.y_w, E, bodies, C, prior, prior_weight)
    x = _physical.signed(x, names)
    if prior is None:
        free = _nearest(E, fit.beta, x)
    else:
        free = _ridge(fit.A_w, fit.y_w, E, own, prior_weight * float(np.sum(fit.R**2)) / E.shape[0])
    if _physical.feasible(free, bodies, C):
        return free
    if not solved:
        warnings.warn("identify(method='physical'): Clarabel stopped at its reduced tolerances (cvxpy status "
                      "'optimal_inaccurate'): the estimate may be less accurate than the data allow", RuntimeWarning,
                      stacklevel=3)
    return x


def _base_regressor(robot: Any, base: BaseParameters, t: np.ndarray, q: np.ndarray, tau: np.ndarray,
                    qd: Optional[np.ndarray], qdd: Optional[np.ndarray], cutoff: Optional[float]) -> tuple:
    """(W_b (T', N, r), tau (T', N), cut-off or None): with qd and qdd given, the base regressor at
    the samples; else at the filtered states, each column then low-passed like the torques
    (Gautier's parallel filtering: tau_f = L(Y) pi holds for the filter L where tau = Y pi does,
    friction steps included), the filter's margins cut off."""
    columns = {"friction": base.friction, "motors": base.motors}
    if qd is not None:
        return base.base_regressor(robot.regressor(q, qd, qdd, **columns)), tau, None
    data = _signals.smoothed(t, q, tau, cutoff)
    W_b = base.base_regressor(robot.regressor(data.q, data.qd, data.qdd, **columns))
    kept = slice(data.margin, t.size - data.margin)
    fs = _signals.sampling_rate(t)
    return _signals.lowpass(W_b, fs, data.cutoff)[kept], data.tau[kept], data.cutoff


class _Fit(NamedTuple):
    """The weighted least-squares fit A_w beta ~ y_w of the stacked data, A_w = Q R."""

    beta: np.ndarray
    covariance: np.ndarray
    noise: np.ndarray      # (N,) sigma_j of the OLS residuals
    A_w: np.ndarray
    y_w: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    condition: float       # of the unweighted A


def _least_squares(base: BaseParameters, W_b: np.ndarray, tau: np.ndarray, weighted: bool, tolerance: float) -> _Fit:
    """OLS, then with `weighted` the WLS with the joints' noise sigma_j estimated from its residuals."""
    rows = W_b.shape[0] * W_b.shape[1]
    if rows < base.count:
        raise ValueError(f"identify: too few samples: {W_b.shape[0]} samples x {W_b.shape[1]} joints give "
                         f"{rows} equations for {base.count} base parameters")
    A, y = W_b.reshape(rows, base.count), tau.reshape(rows)
    Q, R = np.linalg.qr(A)  # A's singular values, and the |R_ii| of its pivoted QR, are R's
    blind = unseen(base, R, tolerance)
    if blind:
        raise ValueError(f"identify: the motion does not excite the base parameters {blind}: their columns "
                         f"of the base regressor are dependent on the others (a richer trajectory sees them)")
    condition = float(np.linalg.cond(R))
    beta, covariance = _fit(Q, R, y)
    noise = _joint_noise((y - A @ beta).reshape(tau.shape), W_b)
    if not weighted:
        return _Fit(beta, covariance, noise, A, y, Q, R, condition)
    A_w, y_w = (W_b / noise[:, None]).reshape(A.shape), (tau / noise).reshape(rows)
    Q, R = np.linalg.qr(A_w)
    beta, covariance = _fit(Q, R, y_w)
    return _Fit(beta, covariance, noise, A_w, y_w, Q, R, condition)


def identify(robot: Any, t: Any, q: Any, tau: Any, qd: Any = None, qdd: Any = None, friction: Any = (),
             motors: bool = False, method: str = "ols", cutoff: Optional[float] = None, prior_weight: float = 0.0,
             samples: int = 200, tolerance: float = TOLERANCE, seed: int = 0, progress: bool = True) -> Identification:
    """The dynamic parameters of `robot` from joint positions q (T, N) and torques tau (T, N) at times t (T,).

    qd, qdd: the velocities and accelerations; when omitted (both), q and tau pass through a
    zero-phase Butterworth low-pass at `cutoff` Hz (None: chosen from the spectrum of q), qd and
    qdd are central differences of the filtered q (robodyn.identification.filtered), and each
    regressor column passes through the same filter.
    friction: the friction columns identified, names of ("viscous", "coulomb", "offset") (or a
    comma-separated string), in the robot's sign law; motors: the rotor inertias.
    method: "ols" (least squares), "wls" (weighted by the per-joint noise estimated from the OLS
    residuals, Gautier & Poignet 2001) or "physical" (the WLS fit with every body's pseudo-inertia
    PSD, viscous friction, both Coulomb levels and rotor inertias >= 0: a semidefinite program,
    needs cvxpy and Clarabel, the `identification` extra).
    prior_weight > 0: a ridge towards the robot's own parameters, weighted relative to the data
    (1 weighs a unit deviation of each parameter like a weighted base column of mean size).
    samples, tolerance, seed: of base_parameters. progress: a tqdm bar over the stages once the
    work takes more than a couple of seconds (when tqdm is installed).
    """
    prior_weight = _options(method, prior_weight)
    friction = friction_names(friction)
    names = robot.parameter_names(friction=friction, motors=motors)  # checks the friction names
    t, q, tau, qd, qdd = _trajectory(robot, t, q, tau, qd, qdd)
    stages = _Stages(progress, ["base parameters", "regressor", "least squares"]
                     + (["semidefinite program"] if method == "physical" else []))
    try:
        base = base_parameters(robot, friction, motors, samples=samples, tolerance=tolerance, seed=seed)
        stages.next("regressor")
        W_b, tau, used_cutoff = _base_regressor(robot, base, t, q, tau, qd, qdd, cutoff)
        stages.next("least squares")
        fit = _least_squares(base, W_b, tau, method != "ols", tolerance)
        E, own = base.matrix, robot.dynamic_parameters(friction=friction, motors=motors)
        beta = fit.beta
        if method == "physical":
            stages.next("semidefinite program")
            pi = _physically_consistent(fit, E, len(robot.body_names), names, own, prior_weight)
            beta = E @ pi
        elif prior_weight > 0.0:
            pi = _ridge(fit.A_w, fit.y_w, E, own, prior_weight * float(np.sum(fit.R**2)) / base.count)
            beta = E @ pi
        else:
            pi = _nearest(E, beta, own)
        stages.next("done")
    finally:
        stages.close()
    rho = tau - W_b @ beta
    with np.errstate(divide="ignore"):
        std = 100.0 * np.sqrt(np.diag(fit.covariance)) / np.abs(beta)
    return Identification(method, base, beta, std, fit.covariance, np.sqrt(np.mean(rho**2, axis=0)), fit.noise,
                          fit.condition, pi, used_cutoff, W_b.shape[0], copy.deepcopy(robot))
