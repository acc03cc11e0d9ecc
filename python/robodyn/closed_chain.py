"""Closed kinematic chains whose loops do not close under a linear coordinate map (the planar
five-bar of the MIT and Minnesota direct-drive arms, four-bars): a kinematic tree with each loop
cut open at one joint, plus loop-closure constraints phi(q) = 0 between pairs of frames.

    five_bar = rd.Robot.from_urdf("five_bar.urdf", loops=[("link3_tip", "link4_tip")])
    five_bar.forward_dynamics(q_act, qd_act, tau_act)     # in the actuated coordinates
    res = rd.simulate(five_bar, five_bar.state(q_act, qd_act), t_final=1.0, dt=1e-3)

The independent coordinates are the actuated ones, q_a (n_a); the tree has N coordinates q
and the loops m = N - n_a constraints. Every function that takes q_act solves the passive
coordinates by Newton on phi = 0 from a guess (``q_guess``, default the tree's q = 0 with the
actuated entries replaced): the assembly mode is the one Newton reaches from it. The math is
in the C++ core (robodyn/closed_chain.hpp); docs/closed_chains.md derives it.
"""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

from . import _core, _multi_dof
from ._arrays import real_array, require_finite, samples
from ._names import unknown
from ._system import System

__all__ = ["ClosedChainRobot"]

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def _directions(spec: Any, where: str) -> np.ndarray:
    """(k, 3) constrained directions: None / "auto" (chosen by the core: (0, 3)), a string of axes
    ("xy", "xyz"), or rows of directions in base coordinates."""
    if spec is None or (isinstance(spec, str) and spec == "auto"):
        return np.zeros((0, 3))
    if isinstance(spec, str):
        if not spec or any(axis not in _AXES for axis in spec) or len(set(spec)) != len(spec):
            raise ValueError(f"{where}: directions {spec!r} must be 'auto' or distinct axes among 'x', 'y', 'z'")
        return np.array([_AXES[axis] for axis in spec])
    D = np.atleast_2d(np.asarray(spec, dtype=float))
    if D.ndim != 2 or D.shape[1] != 3 or not 1 <= D.shape[0] <= 3:
        raise ValueError(f"{where}: directions must be 1 to 3 rows of 3 numbers, got shape {D.shape}")
    return D


class ClosedChainRobot(System):
    """A closed kinematic chain: the tree `tree` (a Robot, copied) closed by `loops`.

    loops: a sequence of (frame_a, frame_b) or (frame_a, frame_b, directions): the origins of
    the two frames (names of the tree) coincide along `directions` (base coordinates; "auto" /
    None: the directions in which they can move relative to each other, so a planar loop gets
    the two in-plane ones and a spatial loop all three; "xy"; or (k, 3) rows).
    actuated: the independent coordinates, names or indices of the tree's coordinates (default:
    the joints on the base, as in a direct-drive five-bar); the loops must leave exactly as many
    degrees of freedom. q_guess: Newton's starting configuration, (N,) in the order of
    tree.joint_names or a dict {coordinate name: value} (default zeros); alpha,
    beta: Baumgarte stabilisation of simulate (phi'' + 2 alpha phi' + beta^2 phi = 0, 1/s);
    tolerance: Newton's |phi| bound relative to the length scale of the mechanism.

    q_act, qd_act, tau_act: (n_a,) or (T, n_a); q, qd of the tree: (N,) or (T, N); the state of
    simulate is the tree's x = [q, qd] (2N). Every method that takes a batch takes `threads` (as
    Robot's: None is the default of robodyn.set_num_threads; the results do not depend on it).
    """

    _Workspace = _core.ClosedChainData

    def __init__(self, tree: Any, loops: Sequence, actuated: Optional[Sequence] = None,
                 q_guess: Any = None, alpha: float = 10.0, beta: float = 10.0, tolerance: float = 1e-12,
                 max_iterations: int = 50) -> None:
        _multi_dof.refuse(tree.model, "ClosedChainRobot", "the loop closure solves for the tree's coordinates by "
                          "Newton steps q + dq, which do not keep a quaternion or (cos, sin) pair of unit norm")
        model = tree.model
        constraints = [self._loop(model, loop, k) for k, loop in enumerate(loops)]
        indices = self._actuated(tree, actuated)
        options = _core.ClosedChainOptions(float(alpha), float(beta), float(tolerance), int(max_iterations))
        super().__init__(_core.ClosedChain(model, constraints, indices, options))
        self.tree = type(tree).from_model(self.chain.model)
        self.q_guess = np.zeros(self.tree_dof) if q_guess is None else q_guess

    @staticmethod
    def _loop(model: _core.Model, loop: Any, k: int) -> _core.LoopConstraint:
        if isinstance(loop, str) or len(loop) not in (2, 3):
            raise ValueError(f"loops[{k}] must be (frame_a, frame_b) or (frame_a, frame_b, directions), got {loop!r}")
        names = model.frame_names
        for frame in loop[:2]:
            if frame not in names:
                raise ValueError(f"loops[{k}]: {unknown('frame', frame, names)}")
        D = _directions(loop[2] if len(loop) == 3 else None, f"loops[{k}]")
        return _core.LoopConstraint(model.frame_id(loop[0]), model.frame_id(loop[1]), D)

    @staticmethod
    def _actuated(tree: Any, actuated: Optional[Sequence]) -> list:
        if actuated is None:
            return list(_core.base_coordinates(tree.model))
        names = tree.joint_names
        indices = []
        for a in actuated:
            if isinstance(a, str):
                if a not in names:
                    raise ValueError(f"actuated: {unknown('coordinate', a, names)}")
                indices.append(names.index(a))
            else:
                indices.append(int(a))
        return indices

    # ---- description ----

    @property
    def chain(self) -> _core.ClosedChain:
        """The C++ closed chain (robodyn._core.ClosedChain: the tree's model, the loops, the
        actuated coordinates), for robodyn._core's functions. Read it only."""
        return self._model

    @property
    def name(self) -> str:
        return self.tree.name

    @property
    def dof(self) -> int:
        """n_a, the independent (actuated) coordinates."""
        return self.chain.dof

    @property
    def tree_dof(self) -> int:
        """N, the coordinates of the tree."""
        return self.chain.tree_dof

    @property
    def constraints(self) -> int:
        """m = N - n_a, the loop-closure equations."""
        return self.chain.constraints

    @property
    def actuated(self) -> list:
        """Indices of the actuated coordinates in the tree's q."""
        return list(self.chain.actuated)

    @property
    def passive(self) -> list:
        return list(self.chain.passive)

    @property
    def joint_names(self) -> list:
        """The names of the actuated coordinates."""
        return [self.tree.joint_names[i] for i in self.actuated]

    @property
    def limits(self):
        """The limits of the actuated coordinates (as Robot.limits)."""
        return type(self.tree.limits)(*(values[self.actuated] for values in self.tree.limits))

    @property
    def loops(self) -> list:
        """(frame_a, frame_b, directions (k, 3)) per loop, the directions as the core uses them."""
        names = self.tree.frame_names
        return [(names[l.frame_a], names[l.frame_b], l.directions) for l in self.chain.loops]

    @property
    def baumgarte(self) -> tuple:
        """(alpha, beta) of the stabilisation phi'' + 2 alpha phi' + beta^2 phi = 0."""
        return self.chain.options.alpha, self.chain.options.beta

    @property
    def q_guess(self) -> np.ndarray:
        """Newton's starting configuration (N,) for every function of q_act."""
        return self._q_guess.copy()

    @q_guess.setter
    def q_guess(self, value: Any) -> None:
        self._q_guess = self._configuration(value)

    def _configuration(self, value: Any) -> np.ndarray:
        """A tree configuration (N,) from an array in the order of tree.joint_names, or from a dict
        {coordinate name: value} (the others 0)."""
        if isinstance(value, dict):
            names = self.tree.joint_names
            for name in value:
                if name not in names:
                    raise ValueError(f"q_guess: {unknown('coordinate', name, names)}")
            value = [value.get(name, 0.0) for name in names]
        q = np.asarray(value, dtype=float)
        if q.shape != (self.tree_dof,) or not np.all(np.isfinite(q)):
            raise ValueError(f"q_guess must be a finite ({self.tree_dof},) array, got shape {q.shape}")
        return q

    def __repr__(self) -> str:
        return (f"ClosedChainRobot(name={self.name!r}, dof={self.dof}, tree_dof={self.tree_dof}, "
                f"actuated={self.joint_names})")

    # ---- evaluation (System._evaluate: single(chain, workspace, x, ...) or batch(chain, X, ...)) ----

    def _rest(self, q_act: Any) -> np.ndarray:
        """Zero velocities (n_a,) or (T, n_a) for q_act: of the right size, so that errors name q_act."""
        return np.zeros((len(q_act), self.dof) if np.ndim(q_act) == 2 else self.dof)

    def _guess(self, q_guess: Any) -> np.ndarray:
        return self._q_guess if q_guess is None else self._configuration(q_guess)

    # tree configurations

    def loop_residual(self, q: Any, threads: Optional[int] = None) -> np.ndarray:
        """phi(q): the loop-closure error (m,) or (T, m) of tree configurations q."""
        return self._evaluate(_core.loop_residual, _core.loop_residual_batch, q, threads=threads)

    def loop_error(self, x: Any, threads: Optional[int] = None) -> Any:
        """max |phi| of a tree configuration q (N,) or state x (2N,), or of each row of (T, N) or
        (T, 2N) (a simulation's res.x): a float or (T,)."""
        x, N = real_array(x, "x"), self.tree_dof
        if x.ndim not in (1, 2) or x.shape[-1] not in (N, 2 * N):
            raise ValueError(f"x has shape {x.shape}, expected ({N},) or ({2 * N},), or (T, {N}) or (T, {2 * N})")
        require_finite(x, "x")
        return np.abs(self.loop_residual(x[..., :N], threads=threads)).max(axis=-1)

    def loop_jacobian(self, q: Any, threads: Optional[int] = None) -> np.ndarray:
        """K(q) = dphi/dq: (m, N) or (T, m, N)."""
        return self._evaluate(_core.loop_jacobian, _core.loop_jacobian_batch, q, threads=threads)

    def loop_acceleration_bias(self, q: Any, qd: Any, threads: Optional[int] = None) -> np.ndarray:
        """Kdot qd: (m,) or (T, m), phi'' = K qdd + Kdot qd."""
        return self._evaluate(_core.loop_acceleration_bias, _core.loop_acceleration_bias_batch, q, qd, threads=threads)

    def velocity_map(self, q: Any, threads: Optional[int] = None) -> np.ndarray:
        """W = dq/dq_a at closed configurations q: (N, n_a) or (T, N, n_a); qd = W qd_a."""
        return self._evaluate(_core.velocity_map, _core.velocity_map_batch, q, threads=threads)

    def constrained_dynamics(self, q: Any, qd: Any, tau_act: Any, threads: Optional[int] = None) -> tuple:
        """(qdd, loop forces) of the tree at any state (q, qd) under tau_act: qdd (N,) and lambda (m,)
        with M qdd + h = S tau_a + K^T lambda and K qdd = -Kdot qd - 2 alpha K qd - beta^2 phi (KKT,
        Baumgarte). What simulate integrates. Batches (T, N) give qdd only."""
        if not self._single(q):
            return self._batch(_core.closed_chain_dynamics_batch, threads, q, qd, tau_act)
        qdd = _core.closed_chain_dynamics(self.chain, self._data, q, qd, tau_act)
        return qdd, self._data.loop_forces

    def energy(self, x: Any, threads: Optional[int] = None) -> Any:
        """Kinetic + potential energy of tree states x = [q, qd]: (2N,) -> float, (T, 2N) -> (T,)."""
        x = samples(x, "x", 2 * self.tree_dof)
        q, qd = x[..., :self.tree_dof], x[..., self.tree_dof:]
        return self.tree.kinetic_energy(q, qd, threads=threads) + self.tree.potential_energy(q, threads=threads)

    # independent coordinates

    def solve_positions(self, q_act: Any, q_guess: Any = None, threads: Optional[int] = None) -> np.ndarray:
        """The tree configuration q (N,) or (T, N) that closes the loops with q_act."""
        return self._evaluate(_core.solve_positions, _core.solve_positions_batch, q_act, self._guess(q_guess),
                              threads=threads)

    def state(self, q_act: Any, qd_act: Any = None, q_guess: Any = None, threads: Optional[int] = None) -> np.ndarray:
        """The closed tree state x = [q, W qd_act] (2N,) or (T, 2N): an initial state for simulate
        (qd_act default zero)."""
        qd_act = self._rest(q_act) if qd_act is None else qd_act
        return self._evaluate(_core.assemble, _core.assemble_batch, q_act, qd_act, self._guess(q_guess), threads=threads)

    def actuated_state(self, x: Any) -> np.ndarray:
        """[q_a, qd_a] (2 n_a,) or (T, 2 n_a) of tree states x (2N,) or (T, 2N)."""
        x = samples(x, "x", 2 * self.tree_dof)
        a = np.array(self.actuated)
        return np.concatenate([x[..., a], x[..., self.tree_dof + a]], axis=-1)

    def mass_matrix(self, q_act: Any, q_guess: Any = None, threads: Optional[int] = None) -> np.ndarray:
        """The closed-chain inertia matrix W^T M W: (n_a, n_a) or (T, n_a, n_a)."""
        return self._evaluate(_core.closed_chain_mass_matrix, _core.closed_chain_mass_matrix_batch, q_act,
                              self._guess(q_guess), threads=threads)

    def forward_dynamics(self, q_act: Any, qd_act: Any, tau_act: Any, q_guess: Any = None,
                         threads: Optional[int] = None) -> np.ndarray:
        """qdd_a (n_a,) or (T, n_a): W^T M W qdd_a = tau_act - W^T (c + g + tau_f + M Wdot qd_a)."""
        return self._evaluate(_core.closed_chain_forward_dynamics, _core.closed_chain_forward_dynamics_batch, q_act,
                              qd_act, tau_act, self._guess(q_guess), threads=threads)

    def inverse_dynamics(self, q_act: Any, qd_act: Any, qdd_act: Any, q_guess: Any = None,
                         threads: Optional[int] = None) -> np.ndarray:
        """The actuator torques tau_act (n_a,) or (T, n_a) of the motion (q_act, qd_act, qdd_act)."""
        return self._evaluate(_core.closed_chain_inverse_dynamics, _core.closed_chain_inverse_dynamics_batch, q_act,
                              qd_act, qdd_act, self._guess(q_guess), threads=threads)

    def gravity_torque(self, q_act: Any, q_guess: Any = None, threads: Optional[int] = None) -> np.ndarray:
        """g_a = W^T g (n_a,) or (T, n_a): the actuator torques that hold the mechanism at rest."""
        zero = self._rest(q_act)
        return self.inverse_dynamics(q_act, zero, zero, q_guess, threads=threads)

    def coriolis(self, q_act: Any, qd_act: Any, q_guess: Any = None, threads: Optional[int] = None) -> np.ndarray:
        """c_a = W^T (c + M Wdot qd_a) (n_a,) or (T, n_a), quadratic in qd_a (friction-free robots)."""
        zero = self._rest(q_act)
        return (self.inverse_dynamics(q_act, qd_act, zero, q_guess, threads=threads)
                - self.inverse_dynamics(q_act, zero, zero, q_guess, threads=threads))

    def kinetic_energy(self, q_act: Any, qd_act: Any, q_guess: Any = None, threads: Optional[int] = None) -> Any:
        """1/2 qd_a^T W^T M W qd_a: a float or (T,)."""
        x = self.state(q_act, qd_act, q_guess, threads=threads)
        return self.tree.kinetic_energy(x[..., :self.tree_dof], x[..., self.tree_dof:], threads=threads)

    def potential_energy(self, q_act: Any, q_guess: Any = None, threads: Optional[int] = None) -> Any:
        """U of the closed configuration: a float or (T,)."""
        return self.tree.potential_energy(self.solve_positions(q_act, q_guess, threads=threads), threads=threads)
