"""Simulation of rigid and elastic robots: RK4 or Dormand-Prince 5(4) in C++, with a
controller in the loop, at every stage or sampled every control_period and held (a digital controller).

    res = rd.simulate(robot, x0, t_final=5.0, dt=1e-3, control=rd.control.PDGravity(Kp, Kd, q_ref))
    res.t, res.x, res.q, res.qd, res.u, res.energy, res.stats; res.plot()
    rd.simulate(robot, x0, t_final=5.0, dt=1e-3, control_period=2e-3,
                control=rd.control.PDGravity(Kp, Kd, q_ref, model=estimate))   # 500 Hz, estimated g(q)
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

import numpy as np

from . import _core, _wrenches, control as _control
from ._arrays import positive, real_array
from .closed_chain import ClosedChainRobot
from .elastic import ElasticJointRobot
from .robot import Robot

__all__ = ["SimulationResult", "SimulationStats", "simulate"]

_METHODS = ("rk4", "rk45")
_FORMS = ("velocity", "momentum")
_DEFAULT_OUTPUTS = 1001  # rk45 without dt nor t_eval
_PROGRESS_AFTER_S = 2.0  # a Python controller shows a progress bar (tqdm) after this time


@dataclass(frozen=True)
class SimulationStats:
    """steps: integration steps taken (accepted), rejected: steps rejected by the error control
    (rk45), success: False when rk45 ran out of its step budget or step size (the result then
    ends at the last output reached)."""

    steps: int
    rejected: int
    success: bool


@dataclass(frozen=True)
class SimulationResult:
    """t (T,), x (T, nx), u (T, N) the inputs applied at t (the torques of the actuated coordinates
    of a Robot, N = Robot.nu; held over [kh, (k+1)h) under a control period h), energy (T,) the
    total mechanical energy (kinetic + gravity, + springs for elastic joints; LuGre bristles not
    counted); system: the simulated system (None in results built by hand). q and qd: the
    configurations (T, nq) and velocities (T, nv) within x."""

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    energy: np.ndarray
    stats: SimulationStats
    system: Any = field(default=None, repr=False, compare=False)

    def _positions(self) -> tuple:
        """(nq, offset of the velocities in x, nv) of the simulated system."""
        system = self.system
        if isinstance(system, ElasticJointRobot):
            return system.dof, 2 * system.dof, system.dof  # the links' q and qd
        if isinstance(system, Robot):
            return system.nq, system.nq, system.nv
        if isinstance(system, ClosedChainRobot):
            return system.tree_dof, system.tree_dof, system.tree_dof
        raise ValueError("q and qd need the simulated system (this result has none)")

    @property
    def q(self) -> np.ndarray:
        """The configurations (T, nq) (a Robot's unit quaternions included; the links' q of an
        ElasticJointRobot; the tree's q of a ClosedChainRobot)."""
        nq, _, _ = self._positions()
        return self.x[:, :nq]

    @property
    def qd(self) -> np.ndarray:
        """The velocities (T, nv)."""
        _, at, nv = self._positions()
        return self.x[:, at:at + nv]

    def animate(self, path: Any, robot: Any = None, fps: float = 30.0, progress: bool = True) -> Any:
        """The motion as .html, .gif or .mp4 (rd.viz.animate, the 'viz' extra), with the applied
        torques as bars against the effort limits. robot: the system to draw (default
        self.system; an ElasticJointRobot is drawn as its rigid robot, a ClosedChainRobot as its
        tree). Returns the path written."""
        from .viz import animation
        return animation.animate_simulation(self, path, robot, fps=fps, progress=progress)

    def plot(self, path: Any = None) -> Any:
        """Positions, torques and energy against time (matplotlib, the 'plot' extra); saved to
        `path` when given. Returns the figure."""
        try:
            import matplotlib.pyplot as plt
        except ImportError:
            raise ImportError("SimulationResult.plot needs matplotlib: pip install 'robodyn[plot]'") from None
        N = self.u.shape[1]
        figure, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 8))
        q = self.q if self.system is not None else self.x[:, :N]
        axes[0].plot(self.t, q)
        axes[0].set_ylabel("q")
        axes[1].plot(self.t, self.u)
        axes[1].set_ylabel("tau")
        axes[2].plot(self.t, self.energy)
        axes[2].set_ylabel("energy [J]")
        axes[2].set_xlabel("t [s]")
        for k, (label, n) in enumerate((("q", q.shape[1]), ("tau", N))):
            axes[k].legend([f"{label}{i + 1}" for i in range(n)], loc="upper right", fontsize="small")
        figure.tight_layout()
        if path is not None:
            figure.savefig(path)
        return figure


def _state_size(system: Any) -> tuple:
    """(size of x without the LuGre states, number of LuGre states) of a Robot or an
    ElasticJointRobot."""
    if isinstance(system, ElasticJointRobot):
        return 4 * system.dof, (2 * system.dof if "lugre" in system.model.friction.model else 0)
    if isinstance(system, Robot):
        return system.nq + system.nv, (system.nv if "lugre" in system.friction.model else 0)
    if isinstance(system, ClosedChainRobot):
        return 2 * system.tree_dof, 0
    raise ValueError(f"system must be a Robot, an ElasticJointRobot or a ClosedChainRobot, got {type(system).__name__}")


def _refuse_multi_dof(system: Any, form: str) -> None:
    """ValueError for what does not simulate multi-dof joints: the momentum form, elastic joints,
    closed chains."""
    robot = system.rigid if isinstance(system, ElasticJointRobot) else (
        system.tree if isinstance(system, ClosedChainRobot) else system)
    if not isinstance(robot, Robot) or robot.nq == robot.nv:
        return
    what = ("elastic joints" if isinstance(system, ElasticJointRobot) else "closed chains"
            if isinstance(system, ClosedChainRobot) else f"the {form} form" if form == "momentum" else None)
    if what is not None:
        raise ValueError(f"simulate: {what} of robots with multi-dof joints are not supported; the robot has the "
                         f"multi-dof joint '{robot.model.multi_dof_names[0]}' (use form 'velocity' of a Robot)")


def _initial_state(system: Any, x0: Any, form: str) -> np.ndarray:
    _refuse_multi_dof(system, form)
    nx, nz = _state_size(system)
    if form == "momentum" and (nz or isinstance(system, ElasticJointRobot)):
        raise ValueError("form 'momentum' applies to rigid robots without LuGre friction (it has no bristle states)")
    x = real_array(x0, "x0")
    if isinstance(system, ClosedChainRobot) and form == "momentum":
        raise ValueError("form 'momentum' applies to rigid robots, not to a ClosedChainRobot")
    if isinstance(system, ClosedChainRobot) and x.shape == (2 * system.dof,):
        x = system.state(x[:system.dof], x[system.dof:])  # [q_act, qd_act]: the closed tree state
    if nz and x.shape == (nx,):
        x = np.concatenate([x, np.zeros(nz)])  # the bristles start relaxed
    if x.shape != (nx + nz,):
        expected = f"({nx + nz},) or ({nx},) (z = 0)" if nz else f"({nx},)"
        layout = f" = [q ({system.nq}), qd ({system.nv})]" if isinstance(system, Robot) else ""
        raise ValueError(f"x0 has shape {x.shape}, expected {expected}{layout}")
    return x


def _external_forces(system: Any, f_ext: Optional[Callable], reference: str, form: str) -> Optional[Callable]:
    """f_ext(t, x) -> {frame: wrench} as the core's f(t, x) -> (frames, wrenches (K, 6)); None without f_ext."""
    _wrenches.reference(reference)
    if f_ext is None:
        return None
    if not callable(f_ext):
        raise ValueError(f"f_ext must be a function f(t, x) -> {{frame name: wrench}}, got {f_ext!r}")
    if not isinstance(system, Robot) or form != "velocity":
        raise ValueError("f_ext applies to a Robot in the velocity form, not to "
                         f"{type(system).__name__} in the {form} form")
    model = system.model
    return lambda t, x: _wrenches.wrenches(model, f_ext(t, x), None)


def _output_times(t_final: float, dt: Optional[float], t_eval: Any) -> np.ndarray:
    if t_eval is not None:
        t = real_array(t_eval, "t_eval")
        if t.ndim != 1 or t.size == 0 or np.any(np.diff(t) <= 0) or t[0] < 0 or t[-1] > t_final:
            raise ValueError("t_eval must be a non-empty increasing (T,) array within [0, t_final]")
        return t
    if dt is None:
        return np.linspace(0.0, t_final, _DEFAULT_OUTPUTS)
    return np.linspace(0.0, t_final, math.ceil(t_final / dt * (1 - 1e-12)) + 1)


def _controller(system: Any, control: Any, t_final: float) -> Any:
    """A _core.Controller for the built-ins, samples and None; a Python callable as it is."""
    if control is None:
        return _core.OpenLoop([0.0], np.zeros((1, _control.inputs(system))))
    if hasattr(control, "build"):
        return control.build(system, t_final)
    if isinstance(control, (np.ndarray, list, tuple)):
        return _control.OpenLoop(control).build(system, t_final)
    if callable(control):
        return control
    raise ValueError(f"unknown controller {control!r}: use None, an rd.control controller, (T, N) torque samples "
                     "or a callable f(t, x) -> tau")


class _Progress:
    """A tqdm bar over the output times, shown once a run has taken more than a couple of seconds."""

    def __init__(self, tqdm: Callable) -> None:
        self.tqdm, self.bar, self.start = tqdm, None, time.monotonic()

    def __call__(self, k: int, total: int) -> None:
        if self.bar is None and time.monotonic() - self.start > _PROGRESS_AFTER_S:
            self.bar = self.tqdm(total=total, unit="sample", desc="simulate")
        if self.bar is not None:
            self.bar.update(k - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _progress(control: Any) -> Optional[_Progress]:
    """A progress bar for a Python controller when tqdm is installed."""
    if isinstance(control, _core.Controller):
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return _Progress(tqdm)


def simulate(system: Any, x0: Any, t_final: float, dt: Optional[float] = None, control: Any = None,
             method: str = "rk4", rtol: float = 1e-6, atol: float = 1e-9, t_eval: Any = None,
             saturate: bool = False, max_step: Optional[float] = None, max_steps: int = 1_000_000,
             form: str = "velocity", control_period: Optional[float] = None, f_ext: Optional[Callable] = None,
             reference: str = "local_world_aligned") -> SimulationResult:
    """Integrates the robot's state equations from x0 at t = 0 to t_final, in C++.

    system: a Robot (x = [q, qd] (2N), + the LuGre states z (N) when it has LuGre friction;
    x0 of size 2N then starts with z = 0) or an ElasticJointRobot (x = [q, theta, qd, thetad]
    (4N), + the LuGre states z (2N, on q then theta) when its model has LuGre friction).
    form: "velocity" (the states above) or "momentum" (rigid robots without LuGre friction:
    x = [q, p] with p = (M(q) + B_m) qd, in x0 and in the result; controllers still see [q, qd]).
    A Robot with multi-dof joints (a floating base): x = [q (nq), qd (nv)], its quaternions
    advanced by the exponential map (Runge-Kutta-Munthe-Kaas: rk4 and rk45 keep their order, the
    quaternions stay unit), res.q (T, nq) and res.qd (T, nv); the inputs drive its actuated
    coordinates (Robot.actuated, N = Robot.nu; by default all but the free-flyer's six),
    tau = S^T u. The momentum form, elastic joints and closed chains refuse multi-dof joints.
    control: None (zero torque); rd.control.PD, PDGravity, ComputedTorque, ElasticPD, OpenLoop
    (evaluated in C++); a (T, N) array of torque samples evenly spaced over [0, t_final],
    interpolated linearly; or a callable f(t, x) -> u (N,), called from C++ with the GIL at
    every stage (much slower; a tqdm progress bar appears after ~2 s when tqdm is installed).
    The controller is evaluated at every stage: the closed loop is the continuous-time one.
    control_period: h > 0 makes it a digital controller: evaluated at t = 0, h, 2h, ... only, on the
    state there, its torque (clipped when saturate) held until the next instant (a zero-order
    hold); every step ends at an instant it would pass (rk4: each interval between consecutive
    output times and instants split into the fewest equal steps of at most dt; rk45: a new step
    starts there). res.u is the held torque; a Python callable is called once per instant.
    PDGravity and ComputedTorque may carry an estimated model (rd.control): the controller then
    computes with the estimate while the integrator moves the simulated robot.
    method: "rk4" (fixed step: equal steps of at most dt between output times) or "rk45"
    (Dormand-Prince 5(4), error control by rtol and atol, steps of at most max_step, failure
    reported in stats after max_steps steps; output times are reached by stepping exactly to them).
    t_eval: output times within [0, t_final]; default every dt from 0 to t_final (the last
    interval shortened), or 1001 evenly spaced times for rk45 without dt.
    saturate: clip the torques to the effort limits (robot.limits.effort; infinite ones do not clip).
    A ClosedChainRobot (robodyn.closed_chain): x = [q, qd] of its tree (2N; x0 may also be the
    actuated [q_act, qd_act], completed by five_bar.state), torques on the actuated coordinates
    (None, OpenLoop, samples or a callable f(t, x)), the loops held by Baumgarte stabilisation.
    PD + gravity compensation of the robot's own model (no estimate), without saturation nor
    control_period nor f_ext, integrates the gravity-free model under the PD part: g(q) cancels
    exactly in the closed loop, and u and the energy are those of the robot.
    f_ext: the wrenches the environment applies, a function f_ext(t, x) -> {frame name: [force;
    torque] (6,)} called at every stage (a Robot in the velocity form only), each wrench in
    `reference` as in Robot.inverse_dynamics ("local_world_aligned", "local" or "world"); they
    are not held by control_period, not clipped by saturate and not part of res.u.
    """
    if method not in _METHODS:
        raise ValueError(f"method {method!r} is not one of {list(_METHODS)}")
    if form not in _FORMS:
        raise ValueError(f"form {form!r} is not one of {list(_FORMS)}")
    t_final = positive(t_final, "t_final")
    if dt is not None:
        dt = positive(dt, "dt")
    elif method == "rk4":
        raise ValueError("method 'rk4' needs dt")
    max_steps = int(max_steps)
    if not 1 <= max_steps <= 2**62:
        raise ValueError(f"max_steps must be a positive integer, got {max_steps}")
    # rk4 takes t_final / dt steps, rk45 at least one per output: refuse a run that cannot end in budget
    if dt is not None and t_final / dt > max_steps:
        raise ValueError(f"dt = {dt} needs {t_final / dt:.3g} steps or outputs to reach t_final = {t_final}, more "
                         f"than max_steps = {max_steps}: take a larger dt or raise max_steps")
    # every control instant ends a step
    if control_period is not None:
        control_period = positive(control_period, "control_period")
        if t_final / control_period > max_steps:
            raise ValueError(f"control_period = {control_period} needs {t_final / control_period:.3g} control "
                             f"instants (one step each at least) to reach t_final = {t_final}, more than max_steps = "
                             f"{max_steps}: take a larger control_period or raise max_steps")
    forces = _external_forces(system, f_ext, reference, form)
    x = _initial_state(system, x0, form)
    times = _output_times(t_final, dt, t_eval)
    controller = _controller(system, control, t_final)
    effort = None
    if saturate:
        robot = system.rigid if isinstance(system, ElasticJointRobot) else system
        effort = robot.limits.effort[robot.actuated] if isinstance(system, Robot) else robot.limits.effort
    step_bound = math.inf if max_step is None else positive(max_step, "max_step")
    settings = (method, dt or 0.0, float(rtol), float(atol), step_bound, max_steps)
    progress = _progress(controller if forces is None else f_ext)
    options = {"control_period": control_period or 0.0, "effort": effort, "progress": progress}
    if forces is not None:
        options.update(external_forces=forces, reference=_wrenches.reference(reference))
    try:
        if isinstance(system, ElasticJointRobot):
            out = _core.simulate_elastic(system.model.model, system.elastic_joints, x, times, controller, *settings,
                                         **options)
        elif isinstance(system, ClosedChainRobot):
            out = _core.simulate_closed_chain(system.chain, x, times, controller, *settings, **options)
        else:
            if form == "momentum":
                out = _core.simulate_momentum(system.model, x, times, controller, *settings, **options)
            else:
                out = _core.simulate_rigid(system.model, x, times, controller, *settings, **options,
                                           actuated=system.actuated)
    finally:
        if progress is not None:
            progress.close()
    X, U, E, steps, rejected, success = out
    if not success:
        reached = times[len(X) - 1] if len(X) else 0.0
        warnings.warn(f"rk45 stopped before t = {times[len(X)]} (outputs up to t = {reached}): the step budget "
                      f"max_steps = {max_steps} ran out or the step size fell below its bound", RuntimeWarning,
                      stacklevel=2)
    return SimulationResult(times[:len(X)], X, U, E, SimulationStats(int(steps), int(rejected), bool(success)), system)
