"""Bounds on the dynamic terms (docs/math.md §1.4): the constants k0..k7 of De Luca's lecture,
k0 <= ||M(q)|| <= k1 + k2 ||q|| + k3 ||q||^2, ||S(q, qd)|| <= (k4 + k5 ||q||) ||qd|| and
||g(q)|| <= k6 + k7 ||q||, each estimated by a global search and certified from per-body terms.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from . import _core, _multi_dof
from .robot import Robot
from .structure import coupling_structure

__all__ = ["Bound", "DynamicBounds", "certified_bounds", "dynamic_bounds"]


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


#: Why the bounds refuse multi-dof joints: their box of q and their growth terms are in the
#: coordinates of revolute and prismatic joints, which a quaternion or a planar (cos, sin) is not.
FIXED_BASE = ("the bounds are taken over a box of revolute and prismatic coordinates, and a quaternion or "
              "(cos, sin) pair is not one")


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
    _multi_dof.refuse(robot.model, "coriolis_gain", FIXED_BASE)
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
    _multi_dof.refuse(robot.model, "dynamic_bounds", FIXED_BASE)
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
    _multi_dof.refuse(robot.model, "carried_distances", FIXED_BASE)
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
    """Certified bounds on the lecture's constants over the box lo..hi ((N,) each) and every value
    of the `free` coordinates d ((N,) bool: the unlimited prismatic joints, at 0 in the box; None:
    none), from sums of per-body terms (masses, CoMs, largest principal moments, and the lever
    arms of carried_distances), Bernstein's and Markov's inequalities on the derivatives of M, and
    a branch and bound on lambda_min(M); the derivation is docs/math.md §1.4.

    Returns {"k0", ..., "k7", "k5_quadratic"}, floats with c["k0"] <= k0 and k <= c[k] for k1..k7,
    and ||S(q, qd)|| <= (c["k4"] + c["k5"] ||d|| + c["k5_quadratic"] ||d||^2) ||qd||. An infinite
    value certifies nothing (with a coordinate map and free coordinates, k1..k7 all are).
    """
    _multi_dof.refuse(robot.model, "certified_bounds", FIXED_BASE)
    free = np.zeros(robot.dof, dtype=bool) if free is None else free
    lam_B = np.linalg.eigvalsh(robot.reflected_inertia)
    c = {"k0": max(float(lam_B[0]), 0.0)}
    mapped = robot.model.has_coordinate_map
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
    T, q0 = robot.coordinate_map
    tree = Robot.from_model(_core.tree_model(robot.model))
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
