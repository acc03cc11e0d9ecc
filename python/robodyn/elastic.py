"""Motor rotors as bodies, and robots with elastic joints (docs/math.md §2-3).

``with_rotor_bodies(robot, ...)`` gives the exact rotor model: rotor i is a body carried by link
i-1 (or the base), spinning n_r,i qd_i about joint axis i, so that the kinetic energy keeps the
rotor-link coupling that B_m = diag(I_m n_r^2) drops.

``ElasticJointRobot`` puts a spring K_i (and a damper D_i) between link i and motor i:
2N coordinates (q, theta), theta the motor positions after the reduction gears, and the state
x = [q, theta, qd, thetad] (4N)::

    M(q) qdd + c(q, qd) + g(q) + K(q - theta) + D(qd - thetad) = 0
    B thetadd + K(theta - q) + D(thetad - qd) = tau

(the reduced model; the complete model adds the rotor-link coupling S(q) thetadd and S(q)^T qdd).
"""

from __future__ import annotations

from typing import Any, Callable, NamedTuple, Optional

import numpy as np

from . import _core, _multi_dof
from ._arrays import finite_vector, per_joint, real_array, require_finite
from ._motors import gear_ratios, rotor_bodies
from ._system import System
from .robot import Robot

__all__ = ["ElasticJointRobot", "Equilibrium", "with_rotor_bodies"]

_MODELS = ("reduced", "complete")


def with_rotor_bodies(robot: Robot, rotor_inertia: Any, gear_ratio: Any, rotor_mass: Any = 0.0,
                      rotor_transverse_inertia: Any = None) -> Robot:
    """A new Robot whose motor rotors are bodies: the exact rotor kinetic energy
    (Robot.with_rotor_bodies, which says where the rotors sit)."""
    return robot.with_rotor_bodies(rotor_inertia, gear_ratio, rotor_mass, rotor_transverse_inertia)


class Equilibrium(NamedTuple):
    """A static equilibrium of an elastic-joint robot: g(q) = K(theta - q) = tau."""

    q: np.ndarray      # link positions (N,)
    theta: np.ndarray  # motor positions (N,)
    tau: np.ndarray    # the motor torques that hold them (N,)

    @property
    def state(self) -> np.ndarray:
        """x = [q, theta, 0, 0] (4N)."""
        return np.concatenate([self.q, self.theta, np.zeros(2 * self.q.size)])


class ElasticJointRobot(System):
    """A robot whose joints are elastic: N links, N motors, springs K and dampers D between them.

    robot: the rigid robot (its links: a fixed-base tree, with or without a coordinate map such as
    mimic joints; one motor per coordinate, at the joint it drives). Its motors, if any, are
    replaced by the elastic model's, its friction acts on the links.
    stiffness K (> 0), motor_inertia B (> 0, after the gears: B_i = I_m,i n_r,i^2), damping D
    (>= 0, default none): scalars or (N,).
    model: "reduced" (De Luca/Spong: only the rotor spin enters the kinetic energy, M =
    blockdiag(M(q), B)) or "complete" (the rotors are bodies carried by the links: the rotor-link
    coupling S(q) and its velocity terms, rotor i with spin inertia B_i / n_r,i^2). The complete
    model needs ``gear_ratio`` n_r and takes ``rotor_mass`` (default 0) and
    ``rotor_transverse_inertia`` (default I_m / 2), as with_rotor_bodies.

    The state is x = [q, theta, qd, thetad] (4N), theta the motor positions after the gears.
    ``model`` (the attribute) is the 2N-coordinate Robot of (q, theta): its mass matrix, gravity,
    energies and friction (coordinates q then theta) are those of the elastic model; ``rigid`` is
    the robot it was built from. dynamics, energy and linearize take batches (T, 4N) and
    `threads` (as Robot's methods).
    """

    _Workspace = _core.ElasticData

    def __init__(self, robot: Robot, stiffness: Any, motor_inertia: Any, damping: Any = None, model: str = "reduced",
                 gear_ratio: Any = None, rotor_mass: Any = None, rotor_transverse_inertia: Any = None) -> None:
        _multi_dof.refuse(robot.model, "ElasticJointRobot", "each coordinate gets a motor behind a spring, and the "
                          "coordinates of a multi-dof joint have none")
        N = robot.dof
        K = per_joint(stiffness, "stiffness", N)
        B = per_joint(motor_inertia, "motor_inertia", N)
        D = np.zeros(N) if damping is None else per_joint(damping, "damping", N)
        if model == "reduced":
            rotor_options = {"gear_ratio": gear_ratio, "rotor_mass": rotor_mass,
                             "rotor_transverse_inertia": rotor_transverse_inertia}
            given = sorted(name for name, value in rotor_options.items() if value is not None)
            if given:
                raise ValueError(f"{given} describe rotor bodies: they apply to model='complete' only")
            core_model = _core.reduced_elastic_model(robot.model, B)
        elif model == "complete":
            if gear_ratio is None:
                raise ValueError("model='complete' needs gear_ratio: rotor i has spin inertia B_i / n_r,i^2")
            n = gear_ratios(gear_ratio, robot.joint_names)
            core_model = rotor_bodies(robot.model, robot.joint_names, B / n**2, n,
                                      0.0 if rotor_mass is None else rotor_mass, rotor_transverse_inertia,
                                      _core.RotorCoordinates.Free)
        else:
            raise ValueError(f"model {model!r} is not one of {list(_MODELS)}")
        super().__init__(core_model, _core.ElasticJoints(K, D))
        self._motor_inertia = B
        self._dof = N
        self.rigid = robot
        self.kind = model
        self.model = Robot.from_model(core_model)

    # ---- description ----

    @property
    def dof(self) -> int:
        """N, the number of joints (the model has 2N coordinates and a 4N state)."""
        return self._dof

    @property
    def elastic_joints(self) -> _core.ElasticJoints:
        """The C++ springs K and dampers D (robodyn._core.ElasticJoints) that robodyn._core's
        elastic functions take after the model (``self.model.model``). Read it only."""
        return self._parameters[0]

    @property
    def stiffness(self) -> np.ndarray:
        """K (N,)."""
        return self.elastic_joints.stiffness

    @property
    def damping(self) -> np.ndarray:
        """D (N,)."""
        return self.elastic_joints.damping

    @property
    def motor_inertia(self) -> np.ndarray:
        """B (N,), after the gears."""
        return self._motor_inertia.copy()

    def __repr__(self) -> str:
        return f"ElasticJointRobot(model={self.kind!r}, dof={self.dof}, rigid={self.rigid.name!r})"

    # ---- evaluation: x (4N,) or a batch (T, 4N) evaluated in one C++ call (System._evaluate:
    # single(model, workspace, springs, x, ...), batch(model, springs, X, ...)) ----

    def dynamics(self, x: Any, tau: Any, threads: Optional[int] = None) -> np.ndarray:
        """xdot = [qd, thetad, qdd, thetadd] at x = [q, theta, qd, thetad] under motor torques tau:
        (4N,) for x (4N,) and tau (N,), or (T, 4N) for (T, 4N) and (T, N)."""
        return self._evaluate(_core.elastic_dynamics, _core.elastic_dynamics_batch, x, tau, threads=threads)

    def energy(self, x: Any, threads: Optional[int] = None) -> Any:
        """E = 1/2 v^T M v + U(q) + 1/2 (q - theta)^T K (q - theta), v = (qd, thetad): a float or
        (T,). dE/dt = thetad^T tau - (qd - thetad)^T D (qd - thetad) without friction."""
        return self._evaluate(_core.elastic_energy, _core.elastic_energy_batch, x, threads=threads)

    # ---- static equilibrium ----

    def _gravity(self, q: np.ndarray) -> np.ndarray:
        """g(q), the link-side gravity torque (the motors' positions do not enter it)."""
        return self.model.gravity_torque(np.concatenate([q, q]))[: self.dof]

    def _gravity_jacobian(self, q: np.ndarray) -> np.ndarray:
        """G(q) = dg/dq, the link-side gravity Jacobian (analytic)."""
        N = self.dof
        return self.model.gravity_jacobian(np.concatenate([q, q]))[:N, :N]

    def equilibrium(self, theta: Any = None, tau: Any = None, q_guess: Any = None,
                    max_iterations: int = 50) -> Equilibrium:
        """The static equilibrium (qd = thetad = 0) g(q) = K(theta - q) for given motor positions
        ``theta`` or given motor torques ``tau`` (exactly one of them).

        theta given: q solves g(q) + K(q - theta) = 0, by Newton's method from q = theta.
        tau given: q solves g(q) = tau, by Newton's method from ``q_guess`` (default: the link
        positions of the equilibrium for theta = 0), and theta = q + K^-1 tau; g(q) = tau may have
        several solutions (one is found, usually the nearest to q_guess) or none (ValueError).
        The Jacobian dg/dq is analytic (Robot.gravity_jacobian).
        """
        if (theta is None) == (tau is None):
            raise ValueError("equilibrium: give exactly one of theta (motor positions) and tau (motor torques)")
        N, K = self.dof, self.stiffness
        if theta is not None:
            theta = finite_vector(theta, "theta", N)
            q = self._newton(lambda q: self._gravity(q) + K * (q - theta),
                             lambda q: self._gravity_jacobian(q) + np.diag(K), theta.copy(), K * theta,
                             max_iterations, f"theta = {theta}")
            return Equilibrium(q, theta, K * (theta - q))
        tau = finite_vector(tau, "tau", N)
        q0 = self.equilibrium(theta=np.zeros(N)).q if q_guess is None else finite_vector(q_guess, "q_guess", N)
        q = self._newton(lambda q: self._gravity(q) - tau, self._gravity_jacobian, q0, tau, max_iterations,
                         f"tau = {tau}")
        return Equilibrium(q, q + tau / K, tau.copy())

    def _newton(self, residual: Callable, jacobian: Callable, q: np.ndarray, load: np.ndarray, max_iterations: int,
                what: str, max_step: float = 0.5) -> np.ndarray:
        """q with residual(q) = 0 to rounding, by least-squares Newton steps of at most `max_step`
        per coordinate, halved until |residual| decreases; converged when the step vanishes and
        the residual is small beside the gravity and `load` torques."""
        for _ in range(max_iterations):
            r = residual(q)
            size = np.linalg.norm(r)
            scale = 1.0 + np.linalg.norm(self._gravity(q)) + np.linalg.norm(load)
            if size <= 1e-15 * scale:
                return q
            step = np.linalg.lstsq(jacobian(q), r, rcond=None)[0]
            step *= min(1.0, max_step / max(np.abs(step).max(), np.finfo(float).tiny))
            for _ in range(30):
                if np.linalg.norm(residual(q - step)) < size:
                    break
                step /= 2.0
            q = q - step
            if np.linalg.norm(step) <= 1e-14 * (1.0 + np.linalg.norm(q)):
                if np.linalg.norm(residual(q)) <= 1e-9 * scale:
                    return q
                break
        raise ValueError(f"no static equilibrium found for {what}: Newton's method did not converge "
                         f"(|residual| = {np.linalg.norm(residual(q)):.3e})")

    # ---- linearization (docs/math.md §3-4) ----

    def _coupling(self, gains: np.ndarray) -> np.ndarray:
        """[[G, -G], [-G, G]], G = diag(gains): the springs' (or dampers') matrix on (q, theta)."""
        G = np.diag(gains)
        return np.block([[G, -G], [-G, G]])

    def linearize(self, x: Any, tau: Any = None, threads: Optional[int] = None) -> tuple:
        """(A, B), (4N, 4N) and (4N, N), of xdot = dynamics(x, tau) linearized at the state
        x = [q, theta, qd, thetad] under the motor torques tau (N,): exact, from the analytic
        forward dynamics derivatives of the 2N-coordinate model (z = (q, theta)) and the springs
        K_s = [[K, -K], [-K, K]] and dampers D_s (the same with D):

            A = [[0, I], [dzdd/dz - M^-1 K_s, dzdd/dzd - M^-1 D_s]],  B = [[0], [M^-1 [0; I]]].

        tau defaults to K (theta - q), the torque that holds a static equilibrium (give x =
        equilibrium(...).state). There, for the reduced model, M = blockdiag(M(q), B) and
        A = [[0, I], [-M^-1 (blockdiag(G(q), 0) + K_s), -M^-1 (D_s + friction slopes)]].
        A batch x (T, 4N) (and tau (T, N)) gives (T, 4N, 4N) and (T, 4N, N) in one C++ call.
        """
        N = self.dof
        x = real_array(x, "x")
        if x.ndim not in (1, 2) or x.shape[-1] != 4 * N:
            raise ValueError(f"x has shape {x.shape}, expected ({4 * N},) or (T, {4 * N})")
        require_finite(x, "x")
        z, zd = x[..., : 2 * N], x[..., 2 * N:]
        if tau is None:
            tau = self.stiffness * (z[..., N:] - z[..., :N])
        tau = real_array(tau, "tau")
        if tau.shape != x.shape[:-1] + (N,):
            raise ValueError(f"tau has shape {tau.shape}, expected {x.shape[:-1] + (N,)}")
        require_finite(tau, "tau")
        Ks, Ds = self._coupling(self.stiffness), self._coupling(self.damping)
        # the generalized force on (q, theta): springs, dampers and the motor torques
        u = -z @ Ks.T - zd @ Ds.T
        u[..., N:] += tau
        dz, dzd, Minv = self.model.forward_dynamics_derivatives(z, zd, u, threads=threads)
        A = np.zeros(x.shape[:-1] + (4 * N, 4 * N))
        A[..., : 2 * N, 2 * N:] = np.eye(2 * N)
        A[..., 2 * N:, : 2 * N] = dz - Minv @ Ks
        A[..., 2 * N:, 2 * N:] = dzd - Minv @ Ds
        B = np.zeros(x.shape[:-1] + (4 * N, N))
        B[..., 2 * N:, :] = Minv[..., :, N:]
        return A, B
