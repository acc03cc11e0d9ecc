"""Analysis of the dynamic model (docs/math.md §1): inertial couplings, gravity structure, static
balancing and bounds on the dynamic terms.

Structure is decided from derivatives at generic configurations. Every entry of M(q) and g(q) is
a real-analytic function of q: products of the sines and cosines of the revolute coordinates
(trigonometric polynomials) and polynomials of degree <= 2 in the prismatic ones, composed with
the affine coordinate map q_tree = T q + q0 when there is one. A real-analytic function that is
not identically zero vanishes only on a set of measure zero, so at a configuration drawn from a
continuous distribution it is non-zero with probability one; a derivative dM_ij/dq_k that is
negligible at several independent random configurations is identically zero. This is exact
with probability one, unlike guessing from the values of M itself.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from . import _core
from ._names import unknown
from .robot import Robot

__all__ = ["Bound", "CouplingStructure", "Counterweight", "DynamicBounds", "GravityStructure", "ParallelogramDecoupling",
           "certified_bounds", "coupling_structure", "counterweight", "dynamic_bounds", "gravity_structure",
           "parallelogram_decoupled"]

#: Relative tolerance of the structure tests: round-off in M, Mdot, g and dg/dq is ~1e-15 of
#: their scale; a dependence weaker than 1e-9 of the scale is treated as none, far above
#: round-off and far below any physical coupling.
RELATIVE_TOLERANCE = 1e-9


def generic_configurations(robot: Robot, samples: int = 8, seed: int = 0) -> np.ndarray:
    """`samples` random configurations (samples, N): revolute coordinates uniform over a full turn,
    prismatic ones within their limits (or within +-1 m without limits)."""
    rng = np.random.default_rng(seed)
    lo, hi = robot.limits.lower, robot.limits.upper
    prismatic = np.array([t == "prismatic" for t in robot.joint_types])
    bounded = prismatic & np.isfinite(lo) & np.isfinite(hi)
    lower = np.where(prismatic, np.where(bounded, lo, -1.0), -np.pi)
    upper = np.where(prismatic, np.where(bounded, hi, 1.0), np.pi)
    return lower + (upper - lower) * rng.random((samples, robot.dof))


def mass_matrix_partials(robot: Robot, Q: np.ndarray) -> np.ndarray:
    """dM/dq_k = Mdot(q, e_k) (robot.mass_matrix_derivative, analytic) at each configuration of
    Q (T, N): (T, N, N, N) indexed [t, k, i, j]."""
    T, n = Q.shape
    E = np.repeat(np.eye(n), T, axis=0)  # row k T + t: e_k
    Mdot = robot.mass_matrix_derivative(np.tile(Q, (n, 1)), E)
    return Mdot.reshape(n, T, n, n).transpose(1, 0, 2, 3)


def gravity_partials(robot: Robot, Q: np.ndarray) -> np.ndarray:
    """dg/dq_k at each configuration of Q (T, N), exact (robot.gravity_jacobian): (T, N, N) indexed [t, k, i]."""
    return robot.gravity_jacobian(Q).transpose(0, 2, 1)


def _coordinate_list(ks) -> str:
    return ", ".join(f"q{k + 1}" for k in sorted(ks))


def _entry(name: str, depends_on: set, is_zero: bool) -> str:
    """"0", "m12" (constant) or "m12(q2, q3)"."""
    if is_zero:
        return "0"
    return f"{name}({_coordinate_list(depends_on)})" if depends_on else name


@dataclass(frozen=True)
class CouplingStructure:
    """Which coordinates each entry of M(q) depends on (0-based indices), and which entries are
    identically zero or constant. str() prints De Luca's table (upper triangle; "." below the
    diagonal, M being symmetric)."""

    depends_on: list      # depends_on[i][j]: set of k with dM_ij/dq_k not identically zero
    is_zero: np.ndarray   # (N, N) bool, M_ij = 0 for every q
    is_constant: np.ndarray  # (N, N) bool, M_ij independent of q

    @property
    def is_diagonal(self) -> bool:
        return bool(np.all(self.is_zero | np.eye(len(self.is_zero), dtype=bool)))

    @property
    def is_constant_matrix(self) -> bool:
        """M constant: the Coriolis and centrifugal terms vanish identically."""
        return bool(self.is_constant.all())

    def __str__(self) -> str:
        n = len(self.depends_on)
        sep = "" if n < 10 else ","
        cells = [["." if j < i else _entry(f"m{i + 1}{sep}{j + 1}", self.depends_on[i][j], self.is_zero[i, j])
                  for j in range(n)] for i in range(n)]
        width = max(len(cell) for row in cells for cell in row)
        return "\n".join("  ".join(cell.ljust(width) for cell in row).rstrip() for row in cells)


def coupling_structure(robot: Robot, samples: int = 8, seed: int = 0) -> CouplingStructure:
    """The inertial-coupling structure of M(q) (docs/math.md §1, the lecture's first slide).

    dM/dq_k is evaluated at `samples` random configurations (generic_configurations) with the
    analytic Mdot(q, e_k). M_ij depends on q_k when |dM_ij/dq_k| exceeds RELATIVE_TOLERANCE *
    sqrt(max M_ii max M_jj) at one of them (the scale of M_ij, which |M_ij| <= sqrt(M_ii M_jj)
    bounds); it is zero when it depends on no coordinate and |M_ij| stays below the same
    tolerance. Since each entry and each derivative is real-analytic in q (module docstring),
    an entry that is not identically constant has a non-zero derivative at almost every
    configuration, so the answer is exact with probability one; several samples guard against
    configurations that are merely close to a zero of a derivative. Rotors (set_motors,
    with_rotor_bodies) and coordinate maps need no special case: they are part of M.
    """
    Q = generic_configurations(robot, samples, seed)
    M = robot.mass_matrix(Q)
    dM = mass_matrix_partials(robot, Q)
    diag = np.abs(np.diagonal(M, axis1=1, axis2=2)).max(axis=0)
    tol = RELATIVE_TOLERANCE * np.sqrt(np.outer(diag, diag))
    dependent = np.abs(dM).max(axis=0) > tol[None]  # [k, i, j]
    n = robot.dof
    depends_on = [[set(np.flatnonzero(dependent[:, i, j]).tolist()) for j in range(n)] for i in range(n)]
    is_constant = ~dependent.any(axis=0)
    is_zero = is_constant & (np.abs(M).max(axis=0) <= tol)
    return CouplingStructure(depends_on, is_zero, is_constant)


@dataclass(frozen=True)
class GravityStructure:
    """Which coordinates each g_i(q) depends on (0-based), which entries vanish or are constant;
    balanced: g = 0 for every q."""

    depends_on: list         # depends_on[i]: set of k with dg_i/dq_k not identically zero
    is_zero: np.ndarray      # (N,) bool
    is_constant: np.ndarray  # (N,) bool

    @property
    def balanced(self) -> bool:
        return bool(self.is_zero.all())

    def __str__(self) -> str:
        n = len(self.depends_on)
        return "  ".join(_entry(f"g{i + 1}", self.depends_on[i], self.is_zero[i]) for i in range(n))


def moment_scale(robot: Robot, Q: np.ndarray) -> float:
    """sum_b m_b (1 m + max over Q of |p_b|), p_b the origin of body b: the size of the first
    mass moments (kg m) and masses (kg) if nothing cancelled."""
    reach = [np.linalg.norm(robot.frame_placement(Q, body)[:, :3, 3], axis=1).max() for body in robot.body_names]
    return float(np.dot(robot.masses, 1.0 + np.array(reach)))


def gravity_scale(robot: Robot, Q: np.ndarray) -> float:
    """|g0| moment_scale: the size of the gravity torques (N m) and forces (N) if nothing cancelled."""
    return float(np.linalg.norm(robot.gravity)) * moment_scale(robot, Q)


def gravity_structure(robot: Robot, samples: int = 8, seed: int = 0) -> GravityStructure:
    """The structure of g(q): the coordinates each g_i depends on, zero and constant entries.

    As coupling_structure, from the exact dg/dq_k (robot.gravity_jacobian) at `samples` random
    configurations: g is real-analytic in q, so an entry that depends on q_k has a non-zero
    derivative almost everywhere. The tolerance is RELATIVE_TOLERANCE times gravity_scale, a
    scale that does not shrink when gravity is balanced: a balanced robot has g = 0 up to
    round-off and every g_i is reported zero.
    """
    Q = generic_configurations(robot, samples, seed)
    tol = RELATIVE_TOLERANCE * gravity_scale(robot, Q)
    dependent = np.abs(gravity_partials(robot, Q)).max(axis=0) > tol  # [k, i]
    n = robot.dof
    depends_on = [set(np.flatnonzero(dependent[:, i]).tolist()) for i in range(n)]
    is_constant = ~dependent.any(axis=0)
    is_zero = is_constant & (np.abs(robot.gravity_torque(Q)).max(axis=0) <= tol)
    return GravityStructure(depends_on, is_zero, is_constant)


# ---- static balancing (the lecture's "distribution of masses") ----
@dataclass(frozen=True)
class Counterweight:
    """A point mass `mass` at `position` (3,) in the frame of `link`."""

    link: str
    mass: float
    position: np.ndarray


def _joint_axis(robot: Robot, q: np.ndarray, i: int) -> np.ndarray:
    """The axis of revolute joint i in the base frame at q (the angular column of its body's Jacobian)."""
    return robot.jacobian(q, frame=robot.body_names[i])[3:, i]


def carried_moment(robot: Robot, link: str, q: np.ndarray) -> np.ndarray:
    """w = sum_b m_b (p_b - o) over the bodies b that the joint of `link` carries (its own and all
    beyond), p_b their CoMs and o the joint's origin, without its component along the joint axis:
    (3,) in the frame of `link` at q. From the gravity torque g_i = -(g x a_i) . w of joint i
    with gravity along two directions normal to the axis a_i (robot.gravity is set to them and
    restored)."""
    i = robot.body_names.index(link)
    a = _joint_axis(robot, q, i)
    e1 = np.cross(a, np.eye(3)[np.argmin(np.abs(a))])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    gravity = robot.gravity
    try:
        # g x a = -e2 for g = e1, and e1 for g = e2
        robot.gravity = e1
        w2 = robot.gravity_torque(q)[i]
        robot.gravity = e2
        w1 = -robot.gravity_torque(q)[i]
    finally:
        robot.gravity = gravity
    R = robot.frame_placement(q, link)[:3, :3]
    return R.T @ (w1 * e1 + w2 * e2)


def counterweight(robot: Robot, link: str, direction=None, distance: Optional[float] = None,
                  mass: Optional[float] = None, samples: int = 4, seed: int = 0) -> Counterweight:
    """The point mass on `link` that brings the combined CoM of everything its joint carries onto
    the joint axis (static balancing by the distribution of masses, docs/math.md §1): the gravity
    torque of that joint then no longer depends on the configuration of what it carries, and
    vanishes when the joint carries only balanced links.

    The counterweight sits at distance r along `direction` ((3,) in the frame of `link`, normal to
    the joint axis; default: opposite the carried CoM, the link's extension beyond its joint), with
    mass m_c r = |w| (carried_moment). Give either `distance` (r) or `mass` (m_c). The carried CoM
    must be fixed in the link's frame (checked at `samples` random configurations): balance the
    links carried first, from the tip back. Tree models without a coordinate map only.
    """
    if (distance is None) == (mass is None):
        raise ValueError("counterweight: give exactly one of distance and mass")
    if robot._model.has_coordinate_map:
        raise ValueError("counterweight: needs a robot without a coordinate map (one coordinate per joint)")
    if link not in robot.body_names:
        raise ValueError(f"counterweight: {unknown('link', link, robot.body_names)}")
    if robot.joint_types[robot.body_names.index(link)] != "revolute":
        raise ValueError(f"counterweight: the joint of {link!r} is not revolute")
    Q = generic_configurations(robot, samples, seed)
    w = [carried_moment(robot, link, q) for q in Q]
    if np.ptp(w, axis=0).max() > RELATIVE_TOLERANCE * moment_scale(robot, Q):
        raise ValueError(f"counterweight: the CoM carried by {link!r} moves with the joints beyond it; "
                         f"balance the links it carries first")
    w = np.mean(w, axis=0)
    u = -w / np.linalg.norm(w) if direction is None else np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    if np.linalg.norm(np.cross(u, -w)) > 1e-9 * np.linalg.norm(w) or np.dot(u, w) > 0:
        raise ValueError(f"counterweight: direction {u} does not balance {link!r}; "
                         f"it must point along {-w / np.linalg.norm(w)}")
    moment = np.linalg.norm(w)
    r = moment / mass if distance is None else float(distance)
    return Counterweight(link, float(moment / r), r * u)


# ---- bounds on the dynamic terms (docs/math.md §1, "Bounds") ----
@dataclass(frozen=True)
class Bound:
    """One constant of the lecture's bounds: `estimate` found by a global search and attained at
    `q` (for a growth term k2, k3, k5, k7: about q along the unit `direction` of the unlimited
    prismatic coordinates), and `certified`, a bound on the other side of the true value (above
    it for k1..k7; below it for k0), so that estimate <= true <= certified (k0: certified <= true
    <= estimate). An infinite `certified` means that no bound is certified."""

    estimate: float
    certified: float
    q: np.ndarray
    direction: Optional[np.ndarray] = None


@dataclass(frozen=True)
class DynamicBounds:
    """k0 <= ||M(q)|| <= k1 + k2 ||q|| + k3 ||q||^2, ||S(q, qd)|| <= (k4 + k5 ||q|| + k5_quadratic
    ||q||^2) ||qd||, ||g(q)|| <= k6 + k7 ||q|| (induced 2-norms) over the box q_min..q_max of the
    limited coordinates, for every value of the unlimited prismatic ones (`free`; ||q|| may be
    read as the norm of those alone, at 0 in q_min and q_max). Without unlimited prismatic
    joints the growth terms vanish: k2 = k3 = k5 = k7 = 0. M is quadratic, S at most quadratic
    and g affine in those coordinates; k5_quadratic is zero unless a revolute joint sits between
    two of them (then the lecture's linear form of the S bound does not hold). The certified S
    bound is k4 + k5 ||q|| + k5_quadratic_certified ||q||^2 (see certified_bounds)."""

    k0: Bound
    k1: Bound
    k2: Bound
    k3: Bound
    k4: Bound
    k5: Bound
    k6: Bound
    k7: Bound
    q_min: np.ndarray
    q_max: np.ndarray
    free: np.ndarray
    k5_quadratic: float = 0.0
    k5_quadratic_certified: float = 0.0

    def __str__(self) -> str:
        rows = [("k0", "min lambda_min(M)", self.k0), ("k1", "max lambda_max(M)", self.k1),
                ("k4", "max ||S|| / ||qd||", self.k4), ("k6", "max ||g||", self.k6)]
        if self.free.any():
            rows += [("k2", "||M|| growth, linear", self.k2), ("k3", "||M|| growth, quadratic", self.k3),
                     ("k5", "||S|| / ||qd|| growth, linear", self.k5), ("k7", "||g|| growth, linear", self.k7)]
        text = "\n".join(f"{k} = {b.estimate:.6g}  ({what}; certified {'>=' if k == 'k0' else '<='} "
                         f"{b.certified:.6g})" for k, what, b in rows)
        if self.k5_quadratic > 0.0:
            text += f"\n||S|| / ||qd|| also grows quadratically: {self.k5_quadratic:.6g} ||q||^2"
        if self.k5_quadratic_certified > 0.0:
            text += f"\ncertified ||S|| / ||qd|| <= k4 + k5 ||q|| + {self.k5_quadratic_certified:.6g} ||q||^2"
        return text


_K0_REACH = 1.0  # k0's search covers |q_i| <= 1 (m) of the unlimited prismatic coordinates


def _box(robot: Robot, q_min, q_max) -> tuple:
    """(lo, hi, free): q_min/q_max when given, else the limits; unlimited revolute joints over
    [-pi, pi]; unlimited prismatic joints are `free`, at lo = hi = 0 (their growth is measured
    about 0)."""
    lo = np.array(robot.limits.lower if q_min is None else q_min, dtype=float)
    hi = np.array(robot.limits.upper if q_max is None else q_max, dtype=float)
    if lo.shape != (robot.dof,) or hi.shape != (robot.dof,):
        raise ValueError(f"q_min and q_max must have shape ({robot.dof},), got {lo.shape} and {hi.shape}")
    free = np.zeros(robot.dof, dtype=bool)
    for i, kind in enumerate(robot.joint_types):
        if np.isfinite(lo[i]) and np.isfinite(hi[i]):
            continue
        if kind == "prismatic":
            free[i], lo[i], hi[i] = True, 0.0, 0.0
        else:
            lo[i], hi[i] = -np.pi, np.pi
    if np.any(lo > hi):
        raise ValueError(f"dynamic_bounds: q_min {lo} exceeds q_max {hi}")
    return lo, hi, free


def _search(f, lo: np.ndarray, hi: np.ndarray, samples: int, seed: int, starts: int = 2, first=None,
            f_batch=None) -> tuple:
    """The maximum of f over the box and where: seeded uniform samples (the first one `first`,
    default the centre), evaluated at once by `f_batch` ((T, N) -> (T,)) when given, then a
    bounded local refinement (L-BFGS-B, difference gradients) from the best `starts`."""
    from scipy.optimize import minimize

    rng = np.random.default_rng(seed)
    Q = lo + (hi - lo) * rng.random((samples, lo.size))
    Q[0] = 0.5 * (lo + hi) if first is None else first
    values = np.asarray(f_batch(Q)) if f_batch is not None else np.array([f(q) for q in Q])
    best_q, best = Q[np.argmax(values)], values.max()
    for k in np.argsort(-values)[:starts]:
        result = minimize(lambda q: -f(q), Q[k], method="L-BFGS-B", bounds=list(zip(lo, hi)),
                          options=dict(maxiter=20))
        if -result.fun > best:
            best_q, best = result.x, -float(result.fun)
    return best, best_q


def _trilinear_gain(C: np.ndarray, starts: np.ndarray, iterations: int = 30) -> tuple:
    """(max ||sum_i qd_i C[i]||_2 over unit qd found from the unit vectors `starts`, the maximising qd)."""
    best, best_qd = -1.0, starts[0]
    for qd in starts:
        for _ in range(iterations):
            U, _, Vt = np.linalg.svd(np.tensordot(qd, C, axes=1))
            w = np.einsum("k,ikj,j->i", U[:, 0], C, Vt[0])
            if not np.any(w):
                break
            qd = w / np.linalg.norm(w)
        gain = float(np.linalg.norm(np.tensordot(qd, C, axes=1), 2))
        if gain > best:
            best, best_qd = gain, qd
    return best, best_qd


def _coriolis_terms(robot: Robot, q: np.ndarray) -> np.ndarray:
    """C (N, N, N) with C[i] = S(q, e_i), so that S(q, qd) = sum_i qd_i C[i]."""
    n = robot.dof
    return robot.coriolis_matrix(np.tile(q, (n, 1)), np.eye(n))


def _coriolis_starts(n: int) -> np.ndarray:
    starts = np.vstack([np.eye(n), np.random.default_rng(0).normal(size=(2 * n, n))])
    return starts / np.linalg.norm(starts, axis=1)[:, None]


def _coriolis_gain(robot: Robot, q: np.ndarray, starts: np.ndarray, iterations: int = 30) -> tuple:
    """(max ||S(q, qd)||_2 over unit qd found from the unit vectors `starts`, the maximising qd)."""
    return _trilinear_gain(_coriolis_terms(robot, q), starts, iterations)


def coriolis_gain(robot: Robot, q: np.ndarray) -> float:
    """max over unit qd of ||S(q, qd)||_2: S = sum_i qd_i C_i is linear in qd, so the maximum of
    the trilinear form u^T S(q, qd) v over unit u, v, qd is sought by alternating maximisation
    (a higher-order power iteration, monotone but local) from each coordinate direction and 2N
    seeded random ones, keeping the best."""
    return _coriolis_gain(robot, q, _coriolis_starts(robot.dof))[0]


def _coriolis_search(robot: Robot, lo: np.ndarray, hi: np.ndarray, samples: int, seed: int) -> tuple:
    """k4 and where: coriolis_gain at seeded samples, then a local refinement in q that follows
    the best sample's maximising qd (one warm start, so each step costs one power iteration)."""
    value, q = _search(lambda q: coriolis_gain(robot, q), lo, hi, samples, seed, starts=0)
    _, qd = _coriolis_gain(robot, q, _coriolis_starts(robot.dof))
    refined, q_refined = _search(lambda x: _coriolis_gain(robot, x, qd[None], iterations=5)[0], lo, hi, 1, seed,
                                 starts=1, first=q)
    return (refined, q_refined) if refined > value else (value, q)


def _direction(free: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The unit vector of the free coordinates along v, embedded in R^N."""
    u = np.zeros(free.size)
    norm = np.linalg.norm(v)
    u[np.flatnonzero(free)] = v / norm if norm > 1e-12 else np.eye(v.size)[0]
    return u


def _polynomial_coefficients(F, Q: np.ndarray, U: np.ndarray) -> tuple:
    """(F(q), the linear and the quadratic coefficient of t -> F(q + t u)) for each row q, u of
    Q, U (T, N), exact for an F of degree <= 2 in t: F(q), (F+ - F-)/2, (F+ + F-)/2 - F(q)."""
    T = len(Q)
    values = F(np.concatenate([Q, Q + U, Q - U]))
    f0, plus, minus = values[:T], values[T:2 * T], values[2 * T:]
    return f0, 0.5 * (plus - minus), 0.5 * (plus + minus) - f0


def _growth_search(robot: Robot, F, norm, lo, hi, free, samples: int, seed: int) -> tuple:
    """The largest norm of the linear and of the quadratic coefficient of F along a unit
    direction of the free coordinates, over the box and the directions: ((value, q, u) each)."""
    n_free = int(free.sum())
    lo_x, hi_x = np.concatenate([lo, -np.ones(n_free)]), np.concatenate([hi, np.ones(n_free)])

    def coefficients(X):
        U = np.array([_direction(free, x[robot.dof:]) for x in X])
        return _polynomial_coefficients(F, X[:, :robot.dof], U)

    out = []
    for k in (1, 2):
        def batch(X, k=k):
            return norm(coefficients(X)[k])
        value, x = _search(lambda x: float(batch(x[None])[0]), lo_x, hi_x, samples, seed, f_batch=batch)
        out.append((value, x[:robot.dof], _direction(free, x[robot.dof:])))
    return out


def _coriolis_growth(robot: Robot, lo, hi, free, samples: int, seed: int) -> tuple:
    """As _growth_search for S(q, qd)/||qd||: the gains of its linear and quadratic coefficients."""
    n = robot.dof

    def C(Q):  # (T, N, N, N): C[t, i] = S(q_t, e_i)
        T = len(Q)
        return robot.coriolis_matrix(np.repeat(Q, n, axis=0), np.tile(np.eye(n), (T, 1))).reshape(T, n, n, n)

    def gains(C_batch):
        return np.array([_trilinear_gain(c, _coriolis_starts(n), iterations=10)[0] for c in C_batch])

    return _growth_search(robot, C, gains, lo, hi, free, max(samples // 8, 2), seed)


def _rounded(found: tuple, scale: float) -> tuple:
    """(value, q, u) with a value below 1e-12 scale set to 0."""
    return (0.0 if found[0] <= 1e-12 * scale else found[0],) + tuple(found[1:])


def dynamic_bounds(robot: Robot, q_min=None, q_max=None, samples: int = 200, seed: int = 0) -> DynamicBounds:
    """The lecture's k0..k7 over the box q_min..q_max ((N,) each; default the joint limits, an
    unlimited revolute joint over a full turn), with the configurations that attain them and
    certified bounds. Unlimited prismatic joints are free: M, S and g grow with them, and k2, k3,
    k5 (k5_quadratic), k7 bound that growth for every value (see DynamicBounds); k0 is then
    sought over |q_i| <= 1 of those coordinates (an estimate >= the true infimum all the same).

    Estimates: a global search (`samples` seeded configurations, then local refinement with
    scipy.optimize); for k4 the inner maximum over unit qd is coriolis_gain; growth terms from
    the exact polynomial coefficients along unit directions of the free coordinates. An estimate
    can only miss the extreme, never overshoot it: estimate <= true value (>= for k0).
    Certified bounds (per-body terms, see certified_bounds): true value <= certified (>= for k0).
    """
    lo, hi, free = _box(robot, q_min, q_max)

    def eig(q: np.ndarray, k: int) -> np.ndarray:
        # eigenvalue k of M(q), for one q (N,) or a batch (T, N)
        return np.linalg.eigvalsh(robot.mass_matrix(q))[..., k]

    def gravity_norm(q: np.ndarray) -> np.ndarray:
        return np.linalg.norm(robot.gravity_torque(q), axis=-1)

    reach = np.where(free, _K0_REACH, 0.0)
    k0, q0 = _search(lambda q: -float(eig(q, 0)), lo - reach, hi + reach, samples, seed, f_batch=lambda Q: -eig(Q, 0))
    k1, q1 = _search(lambda q: float(eig(q, -1)), lo, hi, samples, seed, f_batch=lambda Q: eig(Q, -1))
    k6, q6 = _search(lambda q: float(gravity_norm(q)), lo, hi, samples, seed, f_batch=gravity_norm)
    k4, q4 = _coriolis_search(robot, lo, hi, max(samples // 4, 1), seed)
    c = certified_bounds(robot, lo, hi, free)
    centre = 0.5 * (lo + hi)
    zero = (0.0, centre, None)
    k2 = k3 = k5 = k7 = zero
    k5_quadratic = 0.0
    if free.any():
        k2, k3 = _growth_search(robot, robot.mass_matrix, lambda A: np.linalg.norm(A, 2, axis=(-2, -1)), lo, hi,
                                free, samples, seed)
        k7, _ = _growth_search(robot, robot.gravity_torque, lambda G: np.linalg.norm(G, axis=-1), lo, hi, free,
                               samples, seed)
        k5, quadratic = _coriolis_growth(robot, lo, hi, free, samples, seed)
        # rounding in the coefficient differences: zero below 1e-12 of the matching scale
        k2, k3 = _rounded(k2, k1), _rounded(k3, k1)
        k5, k7 = _rounded(k5, max(k4, k1)), _rounded(k7, max(k6, k1))
        k5_quadratic = quadratic[0] if quadratic[0] > 1e-9 * max(k4, k5[0], 1e-300) else 0.0
    return DynamicBounds(Bound(-k0, c["k0"], q0), Bound(k1, c["k1"], q1), Bound(k2[0], c["k2"], k2[1], k2[2]),
                         Bound(k3[0], c["k3"], k3[1], k3[2]), Bound(k4, c["k4"], q4),
                         Bound(k5[0], c["k5"], k5[1], k5[2]), Bound(k6, c["k6"], q6),
                         Bound(k7[0], c["k7"], k7[1], k7[2]), lo, hi, free, float(k5_quadratic),
                         c["k5_quadratic"])


def _body_inertias(robot: Robot) -> tuple:
    """Per body: mass m_b, CoM c_b (3,) in its frame and the largest principal moment about the CoM."""
    P = robot.inertial_parameters().reshape(-1, 10)
    m = P[:, 0]
    c = np.divide(P[:, 1:4], m[:, None], out=np.zeros((len(m), 3)), where=m[:, None] > 0)
    iota = []
    for mb, cb, (xx, xy, xz, yy, yz, zz) in zip(m, c, P[:, 4:]):
        I_o = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        iota.append(max(np.linalg.eigvalsh(I_o - mb * (cb @ cb * np.eye(3) - np.outer(cb, cb)))[-1], 0.0))
    return m, c, np.array(iota)


def carried_distances(robot: Robot, lo: np.ndarray, hi: np.ndarray, free=None) -> tuple:
    """(carries, rho, sigma), (N, nbodies) each: carries[i, b] when joint i moves body b, and then
    |p_c,b - o_i| <= rho[i, b] + sigma[i, b] ||d|| over the box (0 elsewhere), o_i a point of the
    axis of revolute joint i (the origin of body i for a prismatic joint), d the `free`
    (unlimited prismatic) coordinates, at 0 in the box.

    Along the path i = j_0, j_1, ..., j_m = b, each step o_{j_k+1} - o_{j_k} has a fixed length
    when joint j_k+1 is revolute (o_{j_k+1} lies on its axis, fixed in both bodies it joins) and
    grows at most by the half-stroke of a prismatic joint from the centre of the box, where it is
    measured, or by |d_k| for a free one (sum |d_k| <= sqrt(count) ||d||); p_c,b - o_b is fixed in
    body b. A tree without a coordinate map."""
    q = 0.5 * (lo + hi)
    free = np.zeros(robot.dof, dtype=bool) if free is None else free
    _, c, _ = _body_inertias(robot)
    n = robot.dof
    carries = np.zeros((n, n), dtype=bool)  # carries[i, b]: joint i moves body b
    o, p_c = np.empty((n, 3)), np.empty((n, 3))
    for b, body in enumerate(robot.body_names):
        X, J = robot.frame_placement(q, body), robot.jacobian(q, frame=body)
        carries[:, b] = np.linalg.norm(J, axis=0) > 0.5
        revolute = robot.joint_types[b] == "revolute"
        o[b] = X[:3, 3] + (np.cross(J[3:, b], J[:3, b]) if revolute else 0.0)
        p_c[b] = X[:3, :3] @ c[b] + X[:3, 3]
    stroke = np.where(np.array(robot.joint_types) == "prismatic", 0.5 * (hi - lo), 0.0)
    rho, sigma = np.zeros((n, n)), np.zeros((n, n))
    for b in range(n):
        for i in np.flatnonzero(carries[:, b]):
            path = [j for j in range(i, b + 1) if carries[j, b] and carries[i, j]]
            steps = sum(np.linalg.norm(o[k] - o[j]) + stroke[k] for j, k in zip(path, path[1:]))
            rho[i, b] = steps + np.linalg.norm(p_c[b] - o[b])
            sigma[i, b] = np.sqrt(sum(free[k] for k in path[1:]))
    return carries, rho, sigma


def certified_bounds(robot: Robot, lo: np.ndarray, hi: np.ndarray, free=None) -> dict:
    """Bounds c["k0"] <= k0 and k <= c[k] for k1..k7 over the box (and every value of the `free`
    coordinates d), from sums of per-body terms (m_b, CoM, largest principal moment iota_b; rho,
    sigma of carried_distances, so that the lever arm is at most rho + sigma ||d||):

    - ||M|| <= trace M_rigid + lambda_max(B_m), m_ii <= sum_b (m_b (rho_ib + sigma_ib ||d||)^2 +
      iota_b) for a revolute joint i and sum_b m_b for a prismatic one (sums over the bodies joint
      i carries): the constant, linear and quadratic parts give c1, c2, c3;
    - |g_i| <= |g| sum_b m_b (rho_ib + sigma_ib ||d||) (revolute), |g| sum_b m_b (prismatic):
      the norms of the two parts give c6, c7;
    - without free coordinates, x^T M y (unit x, y) is a trigonometric polynomial of degree <= 2
      in each revolute coordinate and a polynomial of degree <= 2 in each prismatic one, bounded
      by c1r = trace bound, so ||dM/dq_j|| <= D_j = 2 c1r (Bernstein) or 8 c1r / (q_max,j -
      q_min,j) (Markov), 0 when M does not depend on q_j (coupling_structure); S = Mdot/2 + (X -
      X^T)/2 with the columns X e_j = dM/dq_j qd gives ||S|| <= 1.5 sqrt(sum_j D_j^2) ||qd||:
      c4 (c5 = 0). With free coordinates d the same holds with D_j = D_j0 + D_j1 ||d|| + D_j2
      ||d||^2: the sup of ||M|| in q_j is c1 + c2 ||d|| + c3 ||d||^2 (times 2 or 8 / (q_max,j -
      q_min,j) as above), and along a free coordinate x^T M y is a quadratic p(s) with |p(s)| <=
      a + b |s| + c s^2 (a = c1 + c2 ||d|| + c3 ||d||^2, b = c2 + 2 c3 ||d||, c = c3), so
      |p'(0)| <= (p(t) - p(-t)) / 2t <= b + 2 sqrt(a c) <= 2 c2 + 2 sqrt(c1 c3) + 5 c3 ||d||:
      c4, c5 and c5_quadratic from the norms of D_0, D_1, D_2;
    - c0: the larger of lambda_min(B_m) (M + B_m >= B_m; 0 without motors) and, without free
      coordinates, a branch and bound over the box with the derivative bounds D_j (_certified_k0).

    A coordinate map q_tree = T q + q0 (rotor bodies, couplings, the parallelogram): the
    per-joint terms above for the tree (tree_model) over the box of q_tree that the box of q
    spans, carried through M = T^T M_tree T + B_m and g = T^T g_tree (_mapped_terms); c4 and the
    branch and bound as above from its D_j. Free coordinates with a map: c1..c7 = inf.
    Returns {k0, ..., k7, k5_quadratic}.
    """
    free = np.zeros(robot.dof, dtype=bool) if free is None else free
    lam_B = np.linalg.eigvalsh(robot.reflected_inertia)
    c = {"k0": max(float(lam_B[0]), 0.0)}
    mapped = robot._model.has_coordinate_map
    if mapped and free.any():
        return c | {k: np.inf for k in ("k1", "k2", "k3", "k4", "k5", "k6", "k7", "k5_quadratic")}
    terms, D = _mapped_terms(robot, lo, hi) if mapped else _tree_terms(robot, lo, hi, free)
    c |= terms | {"k1": terms["k1"] + float(lam_B[-1])}
    if free.any():
        D0, D1, D2 = _free_derivative_bounds(robot, lo, hi, free, terms)
        return c | {"k4": 1.5 * float(np.linalg.norm(D0)), "k5": 1.5 * float(np.linalg.norm(D1)),
                    "k5_quadratic": 1.5 * float(np.linalg.norm(D2))}
    c["k0"] = max(c["k0"], _certified_k0(robot, lo, hi, D))
    return c | {"k4": 1.5 * float(np.linalg.norm(D)), "k5": 0.0, "k5_quadratic": 0.0}


def _free_derivative_bounds(robot: Robot, lo: np.ndarray, hi: np.ndarray, free: np.ndarray, terms: dict) -> tuple:
    """(D0, D1, D2), (N,) each: ||dM/dq_j|| <= D0_j + D1_j ||d|| + D2_j ||d||^2 for every value of
    the free coordinates d, from the certified ||M|| <= c1 + c2 ||d|| + c3 ||d||^2 (terms without
    B_m): Bernstein (revolute), Markov (limited prismatic), the quadratic argument (free)."""
    c1, c2, c3 = terms["k1"], terms["k2"], terms["k3"]
    revolute = np.array(robot.joint_types) == "revolute"
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(revolute, 2.0, np.where(free, 0.0, 8.0 / (hi - lo)))
    moves = _moves_M(robot)
    D0 = np.where(moves, np.where(free, 2.0 * c2 + 2.0 * np.sqrt(c1 * c3), scale * c1), 0.0)
    D1 = np.where(moves, np.where(free, 5.0 * c3, scale * c2), 0.0)
    D2 = np.where(moves, np.where(free, 0.0, scale * c3), 0.0)
    return D0, D1, D2


def _tree_terms(robot: Robot, lo: np.ndarray, hi: np.ndarray, free: np.ndarray) -> tuple:
    """({k1 (without B_m), k2, k3, k6, k7}, D) of certified_bounds for a tree without a map;
    D (N,) is None with free coordinates."""
    m_ii, g_i = _joint_terms(robot, lo, hi, free)
    c1r = float(m_ii[0].sum())
    terms = {"k1": c1r, "k2": float(m_ii[1].sum()), "k3": float(m_ii[2].sum()),
             "k6": float(np.linalg.norm(g_i[0])), "k7": float(np.linalg.norm(g_i[1]))}
    if free.any():
        return terms, None
    revolute = np.array(robot.joint_types) == "revolute"
    with np.errstate(divide="ignore"):
        D = np.where(_moves_M(robot), np.where(revolute, 2.0 * c1r, 8.0 * c1r / (hi - lo)), 0.0)
    return terms, D


def _joint_terms(robot: Robot, lo: np.ndarray, hi: np.ndarray, free: np.ndarray) -> tuple:
    """Per joint i of a tree without a map: the bounds on m_ii (3, N: the constant, linear and
    quadratic parts in ||d||) and on |g_i| (2, N: constant and linear parts) of certified_bounds."""
    m, _, iota = _body_inertias(robot)
    carries, rho, sigma = carried_distances(robot, lo, hi, free)
    revolute = np.array(robot.joint_types) == "revolute"
    mass = (carries * m).sum(axis=1)
    m_ii = np.array([np.where(revolute, (carries * (m * rho**2 + iota)).sum(axis=1), mass),
                     np.where(revolute, 2.0 * (m * rho * sigma).sum(axis=1), 0.0),
                     np.where(revolute, (m * sigma**2).sum(axis=1), 0.0)])
    g0 = np.linalg.norm(robot.gravity)
    g_i = g0 * np.array([np.where(revolute, (m * rho).sum(axis=1), mass), np.where(revolute, (m * sigma).sum(axis=1), 0.0)])
    return m_ii, g_i


def _moves_M(robot: Robot) -> np.ndarray:
    """(N,) bool: M depends on q_k (coupling_structure)."""
    depends_on = coupling_structure(robot).depends_on
    return np.array([any(k in entry for row in depends_on for entry in row) for k in range(robot.dof)])


def _mapped_terms(robot: Robot, lo: np.ndarray, hi: np.ndarray) -> tuple:
    """_tree_terms of a robot with a coordinate map q_tree = T q + q0, from the per-joint terms
    of its tree over the box of q_tree that the box lo..hi of q spans:

    - ||M|| <= trace(T^T M_tree T) <= u^T |T T^T| u with u_l = sqrt(m_ll bound), as
      |M_tree,lm| <= sqrt(m_ll m_mm) (M_tree positive semi-definite);
    - ||g|| = ||T^T g_tree|| <= || |T|^T (|g_l| bounds) ||;
    - along q_j, x^T M y (unit x, y) is a sum of exponentials of frequency at most sigma_j = 2
      sum_l |T_lj| over the revolute tree coordinates that M depends on (Bernstein's inequality
      for functions of exponential type: D_j = sigma_j c1), or a polynomial of degree 2 p_j in
      q_j when q_j moves p_j prismatic ones (Markov: D_j = 8 p_j^2 c1 / (q_max,j - q_min,j));
      when q_j moves both kinds no bound is certified (D_j = inf)."""
    T, q0 = robot._model.coordinate_map, robot._model.coordinate_offset
    tree = Robot._from_model(_core.tree_model(robot._model))
    lo_tree = q0 + np.minimum(T * lo, T * hi).sum(axis=1)
    hi_tree = q0 + np.maximum(T * lo, T * hi).sum(axis=1)
    m_ii, g_i = _joint_terms(tree, lo_tree, hi_tree, np.zeros(tree.dof, dtype=bool))
    u = np.sqrt(m_ii[0])
    c1 = float(u @ np.abs(T @ T.T) @ u)
    revolute = np.array(tree.joint_types) == "revolute"
    moves = np.abs(T) * _moves_M(tree)[:, None]  # |T_lj| where M depends on q_tree,l
    sigma = 2.0 * (moves * revolute[:, None]).sum(axis=0)
    p = ((moves > 0) & ~revolute[:, None]).sum(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        D = np.where(p == 0, sigma * c1, np.where(sigma == 0, 8.0 * p**2 * c1 / (hi - lo), np.inf))
    return ({"k1": c1, "k2": 0.0, "k3": 0.0, "k6": float(np.linalg.norm(np.abs(T).T @ g_i[0])), "k7": 0.0}, D)


def _certified_k0(robot: Robot, lo: np.ndarray, hi: np.ndarray, D: np.ndarray, budget: int = 20000,
                  batch: int = 256) -> float:
    """A lower bound of min lambda_min(M) over the box by branch and bound: on a cell of centre q
    and half-widths w, lambda_min(M) >= lambda_min(M(q)) - sum_j D_j w_j (Weyl's inequality, with
    ||dM/dq_j|| <= D_j). The `batch` worst cells are halved along their largest D_j w_j, until
    `budget` evaluations are spent; the bound is the worst cell's (0 if that is negative)."""
    centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo) * (D > 0)
    lam = np.linalg.eigvalsh(robot.mass_matrix(centre[None]))[:, 0]
    cells_q, cells_w, cells_b = centre[None], half[None], lam - half @ D
    spent = 1
    while spent < budget and cells_b.min() < lam.min():
        worst = np.argsort(cells_b)[:batch]
        q, w = cells_q[worst], cells_w[worst].copy()
        j = np.argmax(w * D, axis=1)
        w[np.arange(len(j)), j] *= 0.5
        step = np.zeros_like(w)
        step[np.arange(len(j)), j] = w[np.arange(len(j)), j]
        children_q, children_w = np.concatenate([q - step, q + step]), np.concatenate([w, w])
        children_lam = np.linalg.eigvalsh(robot.mass_matrix(children_q))[:, 0]
        keep = np.setdiff1d(np.arange(len(cells_b)), worst)
        cells_q = np.concatenate([cells_q[keep], children_q])
        cells_w = np.concatenate([cells_w[keep], children_w])
        cells_b = np.concatenate([cells_b[keep], children_lam - children_w @ D])
        lam = np.concatenate([lam, children_lam])
        spent += len(children_q)
    return max(float(cells_b.min()), 0.0)


# ---- the parallelogram arm (lecture, closed kinematic chains) ----
@dataclass(frozen=True)
class ParallelogramDecoupling:
    """The dynamic model of a parallelogram arm in the lecture's form, read off its dynamics:

        M = [[m11, coupling cos(q2 - q1)], [., m22]],  g = (gravity[0] cos q1, gravity[1] cos q2)

    with coupling = m3 l2 lc3 - m4 l1 lc4 and gravity = (g0 (m1 lc1 + m3 lc3 + m4 l1),
    g0 (m2 lc2 + m3 l2 - m4 lc4)). decoupled: the structural condition m3 l2 lc3 = m4 l1 lc4
    holds, so M is diagonal and constant and c = 0 (m_ii qdd_i + g_i(q_i) = u_i); balanced: g = 0
    as well. bool() is `decoupled`."""

    m11: float
    m22: float
    coupling: float
    gravity: np.ndarray
    decoupled: bool
    balanced: bool

    def __bool__(self) -> bool:
        return self.decoupled


def parallelogram_decoupled(robot: Robot, samples: int = 8, seed: int = 0) -> ParallelogramDecoupling:
    """Whether the parallelogram arm `robot` (2 coordinates, the absolute angles q1, q2 of the
    lecture, gravity along -y; rd.models.parallelogram) is mechanically decoupled, from its dynamics.

    m11, m22, the coupling and the gravity amplitudes are M(0) and g(0); the lecture's form of M
    and g is then checked at `samples` random configurations (ValueError when the robot does not
    have it). The coupling counts as zero below RELATIVE_TOLERANCE sqrt(m11 m22), the gravity
    amplitudes below RELATIVE_TOLERANCE gravity_scale (as in coupling_structure and
    gravity_structure).
    """
    if robot.dof != 2:
        raise ValueError(f"parallelogram_decoupled: needs a 2-coordinate arm, got {robot.dof} coordinates")
    M0, g0 = robot.mass_matrix(np.zeros(2)), robot.gravity_torque(np.zeros(2))
    m11, m22, coupling = M0[0, 0], M0[1, 1], M0[0, 1]
    Q = generic_configurations(robot, samples, seed)
    c21 = np.cos(Q[:, 1] - Q[:, 0])
    M = np.stack([np.stack([np.full_like(c21, m11), coupling * c21], -1),
                  np.stack([coupling * c21, np.full_like(c21, m22)], -1)], -2)
    g = g0 * np.cos(Q)
    tol_M = RELATIVE_TOLERANCE * max(m11, m22)
    tol_g = RELATIVE_TOLERANCE * gravity_scale(robot, Q)
    if np.abs(robot.mass_matrix(Q) - M).max() > tol_M or np.abs(robot.gravity_torque(Q) - g).max() > tol_g:
        raise ValueError("parallelogram_decoupled: M(q) and g(q) do not have the parallelogram form "
                         "[[m11, k cos(q2 - q1)], [., m22]], (g1 cos q1, g2 cos q2)")
    return ParallelogramDecoupling(float(m11), float(m22), float(coupling), g0,
                                   bool(abs(coupling) <= RELATIVE_TOLERANCE * np.sqrt(m11 * m22)),
                                   bool(np.abs(g0).max() <= tol_g))
