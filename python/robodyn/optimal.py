"""Optimal point-to-point motion between rest configurations under torque limits (docs/math.md §4):
minimum time, and minimum energy E = int tau^T R tau dt for a given duration.

    mt = rd.optimal.minimum_time(robot, q_start, q_goal, tau_max)
    me = rd.optimal.minimum_energy(robot, q_start, q_goal, duration=1.6, tau_max=tau_max)
    mt.duration, mt.t, mt.q, mt.qd, mt.qdd, mt.tau, mt.energy, mt.trajectory, mt.solver_stats

Transcription (inverse-dynamics collocation; docs/optimal_motion.md has the details). Time is
normalized, t = T s with s in [0, 1] on K equal intervals; on interval k the path is the cubic
whose second derivative q''(s) runs linearly from a+_k to a-_k. Decision variables: the node
positions p_k and slopes v_k = q'(s_k), the accelerations a+_k, a-_k and the duration T. The
path constraints are linear and exact (the end of interval k is node k+1),

    p_k+1 = p_k + v_k / K + (2 a+_k + a-_k) / (6 K^2),   v_k+1 = v_k + (a+_k + a-_k) / (2 K),

the rest-to-rest boundary conditions are bounds on p_0, p_K, v_0, v_K, and at both ends and the
midpoint of every interval the torque is the inverse dynamics of the robot as configured,

    tau = RNEA(q, q' / T, q'' / T^2),   tau_min <= tau <= tau_max,

with the exact Jacobian from the C++ core (inverse_dynamics_derivatives and the mass matrix, one
batched call each). IPOPT (through CasADi, the 'optimal' extra) solves the sparse NLP from the
cubic rest-to-rest motion, for minimum time uniformly time-scaled to the limits.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field, replace
from typing import Any, Optional

import numpy as np
import scipy.sparse as sp

from . import _multi_dof, time_scaling, trajectory as _trajectory
from ._arrays import configuration, positive
from ._casadi import nlp_callback
from .robot import Robot

__all__ = ["OptimalMotion", "energy", "minimum_energy", "minimum_time"]

_GAUSS_S, _GAUSS_W = np.polynomial.legendre.leggauss(4)  # exact to degree 7 on each interval
_RESOLUTION = 0.01  # torque excess between the samples, relative to the narrowest limit range, that warns


@dataclass(frozen=True)
class OptimalMotion:
    """An optimal rest-to-rest motion of duration T.

    t (3K,): the start, midpoint and end of each of the K intervals, where the transcription
    constrains the torque (inner nodes twice: the torque may jump there, as bang-bang torques
    do); q, qd, qdd, tau (3K, N) at t; energy = int tau^T tau dt along the motion (4-point
    Gauss-Legendre per interval); trajectory: the continuous motion (a
    robodyn.trajectory.PiecewiseCubicTrajectory) for any other time. solver_stats: solver,
    status, success, iterations, time [s], objective, max_torque_violation (the largest excess
    over the limits at the Gauss points, which the solver never saw), nodes, variables. robot:
    the robot it moves (None in motions built by hand)."""

    duration: float
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    energy: float
    trajectory: _trajectory.PiecewiseCubicTrajectory
    solver_stats: dict
    robot: Any = field(default=None, repr=False, compare=False)

    def animate(self, path: Any, robot: Any = None, fps: float = 30.0, tau_max: Any = None,
                progress: bool = True) -> Any:
        """The motion as .html, .gif or .mp4 (rd.viz.animate, the 'viz' extra), with torque bars
        against tau_max (default the robot's effort limits). robot: default self.robot."""
        from .viz import animation
        robot = self.robot if robot is None else robot
        if robot is None:
            raise ValueError("this OptimalMotion does not know its robot: pass robot=")
        return animation.animate_trajectory(self.trajectory, robot, path, fps=fps, tau_max=tau_max, progress=progress)


# ---- the transcription ----
_FRACTIONS = np.array([0.0, 0.5, 1.0])        # torque samples: both ends and the midpoint of each interval
_SIMPSON = np.array([1.0, 4.0, 1.0]) / 6.0     # their quadrature weights


def _stencil(K: int) -> tuple:
    """Coefficients of the interval variables (p_k, v_k, a+_k, a-_k) in q, q' and q'' at the
    fractions sigma of interval k (length ds = 1/K), from integrating the linear q'' exactly:
    q = p + v sigma ds + ds^2 (a+ (sigma^2/2 - sigma^3/6) + a- sigma^3/6), q' = v + ds (a+ (sigma -
    sigma^2/2) + a- sigma^2/2), q'' = a+ (1 - sigma) + a- sigma. Each (S, 4)."""
    ds, f = 1.0 / K, _FRACTIONS
    one, zero = np.ones_like(f), np.zeros_like(f)
    cq = np.stack([one, f * ds, ds**2 * (f**2 / 2 - f**3 / 6), ds**2 * f**3 / 6], axis=1)
    cv = np.stack([zero, one, ds * (f - f**2 / 2), ds * f**2 / 2], axis=1)
    ca = np.stack([zero, zero, 1.0 - f, f], axis=1)
    return cq, cv, ca


class _Transcription:
    """The NLP in x = [p (K+1, N), v (K+1, N), a+ (K, N), a- (K, N), T], with exact Jacobians.

    Interval k is the cubic of (p_k, v_k, a+_k, a-_k); the path constraints join it to node k+1
    (its end value must be p_k+1, v_k+1), and the torque is sampled at _FRACTIONS of it."""

    def __init__(self, robot: Robot, q_start: np.ndarray, q_goal: np.ndarray, K: int, qd_max: np.ndarray,
                 continuous: bool = False) -> None:
        self.robot, self.K, self.N = robot, K, robot.dof
        N, S = self.N, _FRACTIONS.size
        sizes = [(K + 1) * N, (K + 1) * N, K * N, K * N, 1]
        offsets = np.concatenate([[0], np.cumsum(sizes)])
        self.n = int(offsets[-1])
        self.i_p, self.i_v, self.i_ap, self.i_am = (
            np.arange(offsets[j], offsets[j + 1]).reshape(-1, N) for j in range(4))
        self.i_T = int(offsets[4])
        self.q_start, self.q_goal = q_start, q_goal
        # the variables of interval k, (K, 4, N), and the stencil of each sample j = S k + s, (J, 4)
        self.blocks = np.stack([self.i_p[:-1], self.i_v[:-1], self.i_ap, self.i_am], axis=1)
        cq, cv, ca = _stencil(K)
        self.cq, self.cv, self.ca = (np.tile(c, (K, 1)) for c in (cq, cv, ca))
        self.interval = np.repeat(np.arange(K), S)
        self.s = (self.interval + np.tile(_FRACTIONS, K)) / K
        self.A_path = self._path_matrix(continuous)
        self.A_speed = self._speed_matrix(qd_max)
        self.tau_rows, self.tau_cols = self._torque_pattern()
        self._cache_x: Optional[np.ndarray] = None

    def _path_matrix(self, continuous: bool) -> sp.csr_matrix:
        """The linear path constraints A x = 0: the end of interval k is node k+1 (2 K N rows);
        with `continuous`, the acceleration does not jump at the inner nodes, a-_k = a+_k+1."""
        K, N = self.K, self.N
        cq, cv, _ = _stencil(K)
        joins = [(self.i_p[1:], cq[-1]), (self.i_v[1:], cv[-1])]
        rows, cols, vals, row = [], [], [], 0
        for target, coefficients in joins:
            terms = [(target, 1.0)] + [(self.blocks[:, b], -c) for b, c in enumerate(coefficients) if c != 0.0]
            for index, value in terms:
                rows.append(row + np.arange(index.size))
                cols.append(index.ravel())
                vals.append(np.full(index.size, value))
            row += K * N
        if continuous:
            for index, value in ((self.i_am[:-1], 1.0), (self.i_ap[1:], -1.0)):
                rows.append(row + np.arange(index.size))
                cols.append(index.ravel())
                vals.append(np.full(index.size, value))
            row += (K - 1) * N
        return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(row, self.n))

    def _speed_matrix(self, qd_max: np.ndarray) -> sp.csr_matrix:
        """A x <= 0 for |qd| <= qd_max at every sample: +-q' - qd_max T <= 0 (q' = qd T is linear
        in x), for the joints with a finite qd_max."""
        J, rows, cols, vals = self.interval.size, [], [], []
        joints = np.flatnonzero(np.isfinite(qd_max))
        row = 0
        for sign in (1.0, -1.0):
            for i in joints:
                r = row + np.arange(J)
                for b in range(4):
                    rows.append(r)
                    cols.append(self.blocks[self.interval, b, i])
                    vals.append(sign * self.cv[:, b])
                rows.append(r)
                cols.append(np.full(J, self.i_T))
                vals.append(np.full(J, -qd_max[i]))
                row += J
        if not rows:
            return sp.csr_matrix((0, self.n))
        A = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(row, self.n))
        A.sum_duplicates()
        A.eliminate_zeros()  # the stencil's zero coefficients
        return A.tocsr()

    def _torque_pattern(self) -> tuple:
        """Rows and columns of d tau / dx: torque (j, i) depends on its interval's variables and T."""
        N, J = self.N, self.interval.size
        rows = np.broadcast_to(np.arange(J * N).reshape(J, N, 1, 1), (J, N, 4, N))
        cols = np.broadcast_to(self.blocks[self.interval][:, None, :, :], (J, N, 4, N))
        return (np.concatenate([rows.ravel(), np.arange(J * N)]),
                np.concatenate([cols.ravel(), np.full(J * N, self.i_T)]))

    def samples(self, x: np.ndarray) -> tuple:
        """(P, V, A, T): q, q', q'' at the J = 3K samples, (J, N) each, and the duration."""
        X = x[self.blocks][self.interval]  # (J, 4, N)
        return (np.einsum("jb,jbn->jn", self.cq, X), np.einsum("jb,jbn->jn", self.cv, X),
                np.einsum("jb,jbn->jn", self.ca, X), x[self.i_T])

    def evaluate(self, x: np.ndarray) -> tuple:
        """tau (J, N) and the entries of d tau/dx on the pattern, cached for the last x."""
        if self._cache_x is None or not np.array_equal(x, self._cache_x):
            P, V, A, T = self.samples(x)
            qd, qdd = V / T, A / T**2
            tau = self.robot.inverse_dynamics(P, qd, qdd)
            dtau_dq, dtau_dqd = self.robot.inverse_dynamics_derivatives(P, qd, qdd)
            M = self.robot.mass_matrix(P)
            # d tau/d(block b) = cq_b dtau/dq + cv_b dtau/dqd / T + ca_b M / T^2
            blocks = (np.einsum("jb,jil->jibl", self.cq, dtau_dq) + np.einsum("jb,jil->jibl", self.cv, dtau_dqd / T)
                      + np.einsum("jb,jil->jibl", self.ca, M / T**2))
            dtau_dT = -np.einsum("jik,jk->ji", dtau_dqd, qd) / T - 2.0 * np.einsum("jik,jk->ji", M, qdd) / T
            self._cache = (tau, np.concatenate([blocks.ravel(), dtau_dT.ravel()]))
            self._cache_x = x.copy()
        return self._cache

    def torque_jacobian(self, x: np.ndarray) -> sp.csr_matrix:
        tau, values = self.evaluate(x)
        return sp.csr_matrix((values, (self.tau_rows, self.tau_cols)), shape=(tau.size, self.n))

    def constraints(self, upper: np.ndarray, lower: np.ndarray) -> tuple:
        """g(x) = [A_path x = 0; A_speed x <= 0; lower <= tau(x) <= upper (when any is finite)], its
        bounds (lbg, ubg), the pattern (rows, cols) of its Jacobian and a function returning the
        Jacobian's entries there."""
        limited = bool(np.any(np.isfinite(upper)) or np.any(np.isfinite(lower)))
        linear = sp.vstack([self.A_path, self.A_speed]).tocoo()
        rows = np.concatenate([linear.row] + ([linear.shape[0] + self.tau_rows] if limited else []))
        cols = np.concatenate([linear.col] + ([self.tau_cols] if limited else []))
        J, m_path, m_speed = self.interval.size, self.A_path.shape[0], self.A_speed.shape[0]
        lbg = np.concatenate([np.zeros(m_path), np.full(m_speed, -np.inf)] + ([np.tile(lower, J)] if limited else []))
        ubg = np.concatenate([np.zeros(m_path + m_speed)] + ([np.tile(upper, J)] if limited else []))

        def g(x: np.ndarray) -> np.ndarray:
            return np.concatenate([linear @ x] + ([self.evaluate(x)[0].ravel()] if limited else []))

        def jac(x: np.ndarray) -> np.ndarray:
            return np.concatenate([linear.data] + ([self.evaluate(x)[1]] if limited else []))

        return g, jac, rows.astype(np.int64), cols.astype(np.int64), lbg, ubg

    def energy(self, x: np.ndarray, R: np.ndarray) -> tuple:
        """int tau^T R tau dt by Simpson's rule on each interval, and its gradient in x."""
        tau, _ = self.evaluate(x)
        T = x[self.i_T]
        w = T / self.K * np.tile(_SIMPSON, self.K)
        Rtau = tau @ R
        E = float(np.sum(w * np.sum(Rtau * tau, axis=1)))
        grad = self.torque_jacobian(x).T @ (2.0 * w[:, None] * Rtau).ravel()
        grad[self.i_T] += E / T
        return E, grad

    def energy_hessian_pattern(self) -> tuple:
        """Rows and columns (upper triangle) of the Gauss-Newton Hessian of the energy at a
        fixed duration: one dense block per interval, over its variables (p_k, v_k, a+_k, a-_k)."""
        local = self.blocks.reshape(self.K, -1)
        rows = np.repeat(local[:, :, None], local.shape[1], axis=2)
        cols = np.repeat(local[:, None, :], local.shape[1], axis=1)
        upper = rows <= cols
        return rows[upper], cols[upper]

    def energy_hessian(self, x: np.ndarray, R: np.ndarray) -> np.ndarray:
        """The Gauss-Newton Hessian of the energy, sum_j 2 w_j J_j^T R J_j (J_j = d tau_j / d
        interval variables, exact), on energy_hessian_pattern: positive semi-definite, and the
        exact Hessian but for the curvature of tau itself."""
        tau, values = self.evaluate(x)
        J, N, K = tau.shape[0], self.N, self.K
        Jj = values[:J * N * 4 * N].reshape(J, N, 4 * N)
        w = 2.0 * x[self.i_T] / K * np.tile(_SIMPSON, K)
        H = np.einsum("j,jia,ik,jkb->jab", w, Jj, R, Jj).reshape(K, -1, 4 * N, 4 * N).sum(axis=1)
        a, b = np.triu_indices(4 * N)  # row by row, as in energy_hessian_pattern
        return H[:, a, b].ravel()

    def bounds(self, T_bounds: tuple, q_lower: np.ndarray, q_upper: np.ndarray) -> tuple:
        """Variable bounds: the joint limits at the nodes, the rest-to-rest boundary conditions and
        the duration's range."""
        lb, ub = np.full(self.n, -np.inf), np.full(self.n, np.inf)
        lb[self.i_p], ub[self.i_p] = q_lower, q_upper
        for index, value in ((self.i_p[0], self.q_start), (self.i_p[-1], self.q_goal),
                             (self.i_v[0], 0.0), (self.i_v[-1], 0.0)):
            lb[index], ub[index] = value, value
        lb[self.i_T], ub[self.i_T] = T_bounds
        return lb, ub

    def initial(self, traj: _trajectory.Trajectory, T: float) -> np.ndarray:
        """x of the path of `traj` (from q_start to q_goal), lasting T: the node values, a+ at the
        start of each interval and a- = 2 qdd(midpoint) - a+ (exact for a piecewise-linear qdd)."""
        Ti, K = traj.duration, self.K
        t = Ti * np.linspace(0.0, 1.0, K + 1)
        q, qd, qdd = traj.sample(t)
        qdd_mid = traj.sample(0.5 * (t[1:] + t[:-1]))[2]
        x = np.empty(self.n)
        x[self.i_p], x[self.i_v] = q, qd * Ti
        x[self.i_ap] = qdd[:-1] * Ti**2
        x[self.i_am] = (2.0 * qdd_mid - qdd[:-1]) * Ti**2
        x[self.i_T] = T
        return x

    def motion(self, x: np.ndarray) -> tuple:
        """(t, q, qd, qdd, tau) at the samples, and the continuous trajectory."""
        P, V, A, T = self.samples(x)
        tau, _ = self.evaluate(x)
        nodes = T * np.linspace(0.0, 1.0, self.K + 1)
        traj = _trajectory.piecewise_cubic(nodes, x[self.i_p], x[self.i_v] / T, x[self.i_ap] / T**2,
                                           x[self.i_am] / T**2)
        return (T * self.s, P, V / T, A / T**2, tau), traj


# ---- the NLP and its solvers ----
@dataclass
class _Problem:
    """min f(x) s.t. lbg <= g(x) <= ubg, lb <= x <= ub; f, g with exact first derivatives."""

    f: Any             # x -> (f, grad f)
    g: Any             # x -> g
    jac: Any           # x -> the entries of d g / dx at (rows, cols)
    rows: np.ndarray   # the sparsity pattern of d g / dx, no duplicates
    cols: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    hess: Any = None   # x -> the entries of the objective's Hessian at (hess_rows, hess_cols), upper
    hess_rows: Optional[np.ndarray] = None     # triangle; None: a quasi-Newton approximation
    hess_cols: Optional[np.ndarray] = None


def _solve_ipopt(problem: _Problem, x0: np.ndarray, tol: float, max_iter: int, verbose: bool) -> tuple:
    """IPOPT through CasADi: the NLP as one callback whose Jacobian callback returns the exact
    sparse Jacobian; the Hessian of the Lagrangian is problem.hess (the objective's, the
    constraints' curvature left out) or else a limited-memory SR1 approximation."""
    try:
        import casadi as ca
    except ImportError:
        raise ImportError("robodyn.optimal needs CasADi (IPOPT): pip install 'robodyn[optimal]'") from None
    n, m = x0.size, problem.lbg.size
    # the pattern in CasADi's column-major order
    order = np.lexsort((problem.rows, problem.cols))
    colind = np.concatenate([[0], np.cumsum(np.bincount(problem.cols, minlength=n))])
    g_sparsity = ca.Sparsity(m, n, colind.tolist(), problem.rows[order].tolist())

    nlp = nlp_callback(ca, "robodyn_nlp", n, m, lambda x: (problem.f(x)[0], problem.g(x)),
                       lambda x: (problem.f(x)[1], ca.DM(g_sparsity, problem.jac(x)[order])), g_sparsity)

    class Hessian(ca.Callback):
        """sigma times the objective's Hessian (the constraints' curvature left out)."""

        def __init__(self) -> None:
            ca.Callback.__init__(self)
            self.construct("robodyn_hessian", {})

        def get_n_in(self) -> int:
            return 4

        def get_n_out(self) -> int:
            return 1

        def get_sparsity_in(self, i: int) -> Any:
            return ca.Sparsity.dense((n, 0, 1, m)[i], 1)

        def get_sparsity_out(self, i: int) -> Any:
            return h_sparsity

        def eval(self, arg: list) -> list:
            x, sigma = np.array(arg[0]).ravel(), float(arg[2])
            return [ca.DM(h_sparsity, sigma * problem.hess(x)[h_order])]

    x = ca.MX.sym("x", n)
    f, g = nlp(x)
    options = {"ipopt.tol": tol, "ipopt.max_iter": max_iter, "ipopt.print_level": 5 if verbose else 0,
               "ipopt.sb": "yes", "print_time": verbose}
    if problem.hess is None:
        # SR1, not BFGS: BFGS skips its update wherever the Lagrangian's curvature is negative
        options.update({"ipopt.hessian_approximation": "limited-memory", "ipopt.limited_memory_update_type": "sr1"})
    else:
        h_order = np.lexsort((problem.hess_rows, problem.hess_cols))
        h_colind = np.concatenate([[0], np.cumsum(np.bincount(problem.hess_cols, minlength=n))])
        h_sparsity = ca.Sparsity(n, n, h_colind.tolist(), problem.hess_rows[h_order].tolist())
        hessian = Hessian()
        options["hess_lag"] = hessian
    solver = ca.nlpsol("robodyn_ipopt", "ipopt", {"x": x, "f": f, "g": g}, options)
    start = time.perf_counter()
    out = solver(x0=x0, lbx=problem.lb, ubx=problem.ub, lbg=problem.lbg, ubg=problem.ubg)
    elapsed = time.perf_counter() - start
    stats = solver.stats()
    status = stats["return_status"]
    success = status in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
    infeasible = status in ("Infeasible_Problem_Detected", "Restoration_Failed")
    hessian = "limited-memory SR1" if problem.hess is None else "Gauss-Newton"
    return np.array(out["x"]).ravel(), {"solver": "ipopt", "status": status, "success": success,
                                        "infeasible": infeasible, "iterations": int(stats["iter_count"]),
                                        "time": elapsed, "hessian": hessian}


_GAUSS_NEWTON_ITERATIONS = 300  # then limited-memory SR1 from where Gauss-Newton stopped


def _solve(problem: _Problem, x0: np.ndarray, tol: float, max_iter: int, verbose: bool) -> tuple:
    """IPOPT with problem.hess; when that has not converged after _GAUSS_NEWTON_ITERATIONS (a poor
    Gauss-Newton model far from a minimum with large torques), limited-memory SR1 goes on from
    its last iterate."""
    if problem.hess is None:
        return _solve_ipopt(problem, x0, tol, max_iter, verbose)
    x, first = _solve_ipopt(problem, x0, tol, min(max_iter, _GAUSS_NEWTON_ITERATIONS), verbose)
    if first["success"] or first["infeasible"] or first["iterations"] >= max_iter:
        return x, first
    x, stats = _solve_ipopt(replace(problem, hess=None), x, tol, max_iter - first["iterations"], verbose)
    return x, dict(stats, iterations=first["iterations"] + stats["iterations"], time=first["time"] + stats["time"],
                   hessian="Gauss-Newton, then limited-memory SR1")


# ---- inputs ----
def _limits(robot: Robot, tau_max: Any, tau_min: Any) -> tuple:
    """(upper, lower) torque limits (N,) each; tau_min defaults to -tau_max; None: unlimited."""
    if tau_max is None:
        if tau_min is not None:
            raise ValueError("tau_min needs tau_max")
        return np.full(robot.dof, np.inf), np.full(robot.dof, -np.inf)
    return time_scaling.torque_limits(tau_max, tau_min, robot.dof)


def _check_rest(robot: Robot, q: np.ndarray, name: str, upper: np.ndarray, lower: np.ndarray) -> None:
    """The robot must be able to rest at q: its gravity torque within the limits."""
    g = robot.gravity_torque(q)
    bad = np.flatnonzero((g > upper) | (g < lower))
    if bad.size:
        i = bad[0]
        raise ValueError(f"infeasible bounds: holding {name} = {q} needs g = {g[i]:.6g} at joint "
                         f"'{robot.joint_names[i]}', outside [{lower[i]:.6g}, {upper[i]:.6g}]")


def _joint_limits(robot: Robot, qd_max: Any) -> tuple:
    """(q_lower, q_upper, qd_max), (N,) each: the robot's position limits and qd_max (default: its
    velocity limits), inf where there is none."""
    limits = robot.limits
    speed = limits.velocity if qd_max is None else np.asarray(qd_max, dtype=float)
    speed = np.full(robot.dof, float(speed)) if speed.ndim == 0 else speed
    if speed.shape != (robot.dof,) or np.any(np.isnan(speed)) or np.any(speed <= 0.0):
        raise ValueError(f"qd_max must be a number or ({robot.dof},) of values > 0, got {qd_max}")
    return limits.lower, limits.upper, speed


def _inputs(robot: Robot, q_start: Any, q_goal: Any, nodes: int, upper: np.ndarray, lower: np.ndarray,
            qd_max: Any) -> tuple:
    """(q0, q1, nodes, (q_lower, q_upper, qd_max)), checked."""
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be a robodyn.Robot, got {type(robot).__name__}")
    q0 = configuration(q_start, "q_start", robot.dof)
    q1 = configuration(q_goal, "q_goal", robot.dof)
    if np.array_equal(q0, q1):
        raise ValueError("q_start and q_goal are equal: there is no motion to optimize")
    if int(nodes) != nodes or nodes < 2:
        raise ValueError(f"nodes must be an integer >= 2, got {nodes}")
    joints = _joint_limits(robot, qd_max)
    for name, q in (("q_start", q0), ("q_goal", q1)):
        outside = np.flatnonzero((q < joints[0]) | (q > joints[1]))
        if outside.size:
            i = outside[0]
            raise ValueError(f"{name} = {q} is outside the limits of joint '{robot.joint_names[i]}', "
                             f"[{joints[0][i]:.6g}, {joints[1][i]:.6g}]")
        _check_rest(robot, q, name, upper, lower)
    return q0, q1, int(nodes), joints


def _warm_start(initial: Any, q0: np.ndarray, q1: np.ndarray) -> _trajectory.Trajectory:
    """`initial`, checked to be a trajectory from q0 to q1."""
    if not isinstance(initial, _trajectory.Trajectory):
        raise ValueError(f"initial must be a robodyn.trajectory.Trajectory, got {type(initial).__name__}")
    ends = initial.sample(np.array([0.0, initial.duration]))[0]
    if not (np.allclose(ends[0], q0, rtol=0, atol=1e-9) and np.allclose(ends[1], q1, rtol=0, atol=1e-9)):
        raise ValueError(f"initial runs from {ends[0]} to {ends[1]}, not from q_start {q0} to q_goal {q1}")
    return initial


def _result(tr: _Transcription, x: np.ndarray, stats: dict, objective: float, upper: np.ndarray,
            lower: np.ndarray) -> OptimalMotion:
    (t, q, qd, qdd, tau), traj = tr.motion(x)
    E, tau_dense = _dense_energy(tr.robot, traj, np.eye(tr.N))
    excess = np.maximum(tau_dense - upper, lower - tau_dense).max(initial=0.0)
    stats = dict(stats, objective=float(objective), max_torque_violation=float(max(excess, 0.0)),
                 nodes=tr.K + 1, variables=tr.n)
    span = np.min(np.where(np.isfinite(upper - lower), upper - lower, np.inf))
    if stats["max_torque_violation"] > _RESOLUTION * span:
        warnings.warn(f"the mesh does not resolve the motion: between the samples the torque exceeds the limits "
                      f"by {stats['max_torque_violation']:.3g}; give more nodes or bound the joint velocities "
                      f"(qd_max)", RuntimeWarning, stacklevel=3)
    return OptimalMotion(float(x[tr.i_T]), t, q, qd, qdd, tau, E, traj, stats, tr.robot)


def _failed(stats: dict, what: str) -> None:
    if stats["infeasible"]:
        raise ValueError(f"infeasible bounds: {stats['solver']} finds no {what} within the torque limits "
                         f"({stats['status']})")
    if not stats["success"]:
        warnings.warn(f"{what}: {stats['solver']} did not converge ({stats['status']}); the result is its last "
                      f"iterate", RuntimeWarning, stacklevel=3)


#: Why optimal motions refuse multi-dof joints: their trajectories interpolate q coordinate by
#: coordinate, which leaves the unit sphere of a quaternion and the circle of a planar (cos, sin).
INTERPOLATED = ("the trajectory interpolates each entry of q as a polynomial, which does not keep a quaternion "
                "or (cos, sin) pair of unit norm")


# ---- the public functions ----
def minimum_time(robot: Robot, q_start: Any, q_goal: Any, tau_max: Any, tau_min: Optional[Any] = None,
                 qd_max: Optional[Any] = None, nodes: int = 41, initial: Optional[_trajectory.Trajectory] = None,
                 tol: float = 1e-8, max_iter: int = 3000, verbose: bool = False) -> OptimalMotion:
    """The fastest motion from rest at q_start to rest at q_goal with tau_min <= tau <= tau_max
    (numbers or (N,); tau_min defaults to -tau_max), for the robot as configured (inertia, rotors,
    friction: Coulomb friction should be smoothed, set_friction(smoothing=...), for the solver),
    within its joint limits (robot.limits: positions at the nodes, |qd| <= qd_max at the samples;
    qd_max defaults to the velocity limits, inf where unknown).

    nodes: K + 1 nodes of the transcription (the torque is constrained at 3K samples); tol,
    max_iter, verbose: IPOPT's; initial: a trajectory from q_start to q_goal to start from
    (default: the cubic, uniformly scaled to the limits by rd.time_scaling). The torque may jump
    at the nodes; the Hessian is a limited-memory SR1 approximation. ValueError on
    infeasible bounds (gravity at either end beyond the limits, or IPOPT finds none); a
    RuntimeWarning when IPOPT stops without converging, or when the mesh does not resolve the
    motion (the torque between the samples beyond the limits).
    """
    _multi_dof.refuse(robot.model, "minimum_time", INTERPOLATED)
    upper, lower = _limits(robot, tau_max, tau_min)
    if not (np.all(np.isfinite(upper)) and np.all(np.isfinite(lower))):
        raise ValueError(f"minimum_time needs finite torque limits, got tau_max {upper}, tau_min {lower}")
    q0, q1, nodes, (q_lower, q_upper, speed) = _inputs(robot, q_start, q_goal, nodes, upper, lower, qd_max)
    tr = _Transcription(robot, q0, q1, nodes - 1, speed)
    # warm start: the unit-time cubic scaled by the smallest k that meets the limits at the samples
    if initial is None:
        x0 = tr.initial(_trajectory.cubic(q0, q1, 1.0), 1.0)
        tau0, _ = tr.evaluate(x0)
        try:
            T0 = time_scaling.minimum_factor(tau0, robot.gravity_torque(tr.samples(x0)[0]), upper, lower)
        except ValueError:
            T0 = 1.0  # gravity along the cubic's path breaks a limit: the optimal path must swing around
        T0 = max(T0, np.max(np.abs(tr.samples(x0)[1]) / speed), 1e-3)  # and within the velocity limits
    else:
        T0 = _warm_start(initial, q0, q1).duration
    x0 = tr.initial(_trajectory.cubic(q0, q1, 1.0) if initial is None else initial, T0)

    def f(x: np.ndarray) -> tuple:
        grad = np.zeros(tr.n)
        grad[tr.i_T] = 1.0 / T0
        return x[tr.i_T] / T0, grad

    g, jac, rows, cols, lbg, ubg = tr.constraints(upper, lower)
    problem = _Problem(f, g, jac, rows, cols, lbg, ubg, *tr.bounds((1e-3 * T0, 1e3 * T0), q_lower, q_upper))
    x, stats = _solve_ipopt(problem, x0, tol, max_iter, verbose)
    _failed(stats, "minimum-time motion")
    return _result(tr, x, stats, x[tr.i_T], upper, lower)


def _weight(R: Any, n: int, definite: bool = True) -> np.ndarray:
    """R as a symmetric positive definite (semi-definite unless `definite`) (N, N) matrix; a
    number or (N,) is a diagonal."""
    W = np.eye(n) if R is None else np.asarray(R, dtype=float)
    W = W * np.eye(n) if W.ndim == 0 else (np.diag(W) if W.ndim == 1 else W)
    if W.shape != (n, n) or not np.all(np.isfinite(W)):
        raise ValueError(f"R must be a number, ({n},) or ({n}, {n}), got shape {np.shape(R)}")
    smallest = np.linalg.eigvalsh(0.5 * (W + W.T)).min()
    if not np.allclose(W, W.T) or smallest < 0.0 or (definite and smallest == 0.0):
        raise ValueError(f"R must be symmetric positive {'definite' if definite else 'semi-definite'}, got {W.tolist()}")
    return 0.5 * (W + W.T)


def minimum_energy(robot: Robot, q_start: Any, q_goal: Any, duration: float, tau_max: Optional[Any] = None,
                   R: Optional[Any] = None, tau_min: Optional[Any] = None, qd_max: Optional[Any] = None,
                   nodes: int = 41, initial: Optional[_trajectory.Trajectory] = None, tol: float = 1e-8,
                   max_iter: int = 3000, verbose: bool = False) -> OptimalMotion:
    """The motion from rest at q_start to rest at q_goal in `duration` seconds that minimizes
    E = int tau^T R tau dt (R: SPD (N, N), (N,) diagonal or a number; default the identity),
    optionally under tau_min <= tau <= tau_max, within the joint limits as in minimum_time. The
    acceleration is continuous; the Hessian is the Gauss-Newton matrix of the energy (exact first
    derivatives, the curvature of tau left out; if that stalls, limited-memory SR1 goes on).
    initial: a trajectory from q_start to q_goal whose path is the warm start (default: the
    cubic). Other arguments as in minimum_time; ValueError on infeasible bounds (e.g. a duration
    below the minimum time). The result's energy is the unweighted int tau^T tau dt along the
    motion, the weighted objective (at the samples) is solver_stats["objective"]. The problem is
    non-convex under gravity (swinging motions): the result is a local minimum. Light distal
    links (a wrist) make fast motions cheap: without velocity limits the optimizer may exploit
    the samples (a RuntimeWarning says so), then give qd_max or more nodes."""
    _multi_dof.refuse(robot.model, "minimum_energy", INTERPOLATED)
    T = positive(duration, "duration")
    upper, lower = _limits(robot, tau_max, tau_min)
    W = _weight(R, robot.dof)
    q0, q1, nodes, (q_lower, q_upper, speed) = _inputs(robot, q_start, q_goal, nodes, upper, lower, qd_max)
    tr = _Transcription(robot, q0, q1, nodes - 1, speed, continuous=True)
    x0 = tr.initial(_trajectory.cubic(q0, q1, T) if initial is None else _warm_start(initial, q0, q1), T)
    E0 = max(tr.energy(x0, W)[0], 1e-12)

    def f(x: np.ndarray) -> tuple:
        E, grad = tr.energy(x, W)
        return E / E0, grad / E0

    g, jac, rows, cols, lbg, ubg = tr.constraints(upper, lower)
    problem = _Problem(f, g, jac, rows, cols, lbg, ubg, *tr.bounds((T, T), q_lower, q_upper),
                       lambda x: tr.energy_hessian(x, W) / E0, *tr.energy_hessian_pattern())
    x, stats = _solve(problem, x0, tol, max_iter, verbose)
    _failed(stats, f"motion of duration {T:g} s")
    result = _result(tr, x, stats, E0 * f(x)[0], upper, lower)
    dense = _dense_energy(robot, result.trajectory, W)[0]  # at 4 Gauss points per interval
    if abs(dense - result.solver_stats["objective"]) > _RESOLUTION * max(dense, 1e-12):
        warnings.warn(f"the mesh does not resolve the motion: its energy is {dense:.6g} along the trajectory but "
                      f"{result.solver_stats['objective']:.6g} at the samples; give more nodes or bound the joint "
                      f"velocities (qd_max)", RuntimeWarning, stacklevel=2)
    return result


# ---- energy of any trajectory ----
def _dense_energy(robot: Robot, traj: _trajectory.Trajectory, R: np.ndarray, subdivisions: int = 1) -> tuple:
    """int tau^T R tau dt by 4-point Gauss-Legendre on each interval between the trajectory's
    breakpoints (each cut in `subdivisions`), and the torques at those points and the ends."""
    edges = np.unique(np.concatenate([np.linspace(a, b, subdivisions + 1)
                                      for a, b in zip(traj.breakpoints[:-1], traj.breakpoints[1:])]))
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * (edges[1:] - edges[:-1])
    t = (mid[:, None] + half[:, None] * _GAUSS_S).ravel()
    w = (half[:, None] * _GAUSS_W).ravel()
    q, qd, qdd = traj.sample(np.concatenate([t, edges]))
    tau = robot.inverse_dynamics(q, qd, qdd)
    inner = tau[:t.size]
    return float(np.sum(w * np.einsum("ti,ij,tj->t", inner, R, inner))), tau


def energy(robot: Robot, traj: _trajectory.Trajectory, R: Optional[Any] = None, subdivisions: int = 50) -> float:
    """E = int_0^T tau^T R tau dt along a trajectory, tau its inverse dynamics (R symmetric positive
    semi-definite, default the identity): 4-point Gauss-Legendre on `subdivisions` equal parts of each smooth piece of it
    (exact for polynomial torques up to degree 3, e.g. a 1-dof rotor on a cubic)."""
    _multi_dof.refuse(robot.model, "energy", INTERPOLATED)
    if int(subdivisions) != subdivisions or subdivisions < 1:
        raise ValueError(f"subdivisions must be an integer >= 1, got {subdivisions}")
    return _dense_energy(robot, traj, _weight(R, robot.dof, definite=False), int(subdivisions))[0]
