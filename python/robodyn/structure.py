"""The structure of the dynamic model (docs/math.md §1.3): inertial couplings, gravity structure,
static balancing and the parallelogram arm's decoupling.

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

from . import _multi_dof
from ._names import unknown
from .robot import Robot

__all__ = ["CouplingStructure", "Counterweight", "GravityStructure", "ParallelogramDecoupling", "coupling_structure",
           "counterweight", "gravity_structure", "parallelogram_decoupled"]


#: Relative tolerance of the structure tests: round-off in M, Mdot, g and dg/dq is ~1e-15 of
#: their scale; a dependence weaker than 1e-9 of the scale is treated as none, far above
#: round-off and far below any physical coupling.
RELATIVE_TOLERANCE = 1e-9

#: Why the structure tests refuse multi-dof joints: they read how M and g depend on each joint
#: coordinate, and the entries of a quaternion or a planar (cos, sin) pair are not independent.
FIXED_BASE = ("the structure is read from the derivatives in each revolute or prismatic coordinate, and the "
              "entries of a quaternion or (cos, sin) pair are not independent coordinates")


def generic_configurations(robot: Robot, samples: int = 8, seed: int = 0) -> np.ndarray:
    """`samples` random configurations (samples, N): revolute coordinates uniform over a full turn,
    prismatic ones within their limits (or within +-1 m without limits)."""
    _multi_dof.refuse(robot.model, "generic_configurations", FIXED_BASE)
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
    _multi_dof.refuse(robot.model, "coupling_structure", FIXED_BASE)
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
    _multi_dof.refuse(robot.model, "gravity_structure", FIXED_BASE)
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
    beyond), p_b their CoMs and o the joint's origin, without its component along the joint axis a:
    (3,) in the frame of `link` at q. Column i of the CoM Jacobian of body b is a x (p_b - o) where
    joint i carries b and 0 elsewhere, so that a x w = sum_b m_b J_b e_i and w = (a x w) x a; the
    robot is not changed (batches may run in other threads)."""
    _multi_dof.refuse(robot.model, "carried_moment", FIXED_BASE)
    i = robot.body_names.index(link)
    a = _joint_axis(robot, q, i)
    P = robot.inertial_parameters().reshape(-1, 10)  # m_b, m_b c_b (CoM c_b in the frame of body b), ...
    a_x_w = np.zeros(3)
    for b, body in enumerate(robot.body_names):
        X, J = robot.frame_placement(q, body), robot.jacobian(q, frame=body)
        # m_b times the CoM velocity column: m_b v_origin + omega x (R m_b c_b)
        a_x_w += P[b, 0] * J[:3, i] + np.cross(J[3:, i], X[:3, :3] @ P[b, 1:4])
    R = robot.frame_placement(q, link)[:3, :3]
    return R.T @ np.cross(a_x_w, a)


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
    _multi_dof.refuse(robot.model, "counterweight", FIXED_BASE)
    if (distance is None) == (mass is None):
        raise ValueError("counterweight: give exactly one of distance and mass")
    if robot.model.has_coordinate_map:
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
    _multi_dof.refuse(robot.model, "parallelogram_decoupled", FIXED_BASE)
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
