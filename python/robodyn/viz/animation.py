"""Offline animations of a robot's motion: ``rd.viz.animate(robot, t, q, path, fps=30)``.

The suffix of `path` picks the format:

- ``.html``: one self-contained page, viser's own client with the recorded scene embedded
  (StateSerializer.as_html, viser >= 1.1.1): the meshes once, then the body poses of each frame.
  It plays with a timeline in any browser with WebGL and fetches nothing: the client, its
  default lighting and the scene are all in the file. ``page.html#t=1.5`` opens the instant
  t = 1.5 s (robot time, paused); changing the fragment seeks again.
- ``.gif`` / ``.mp4``: matplotlib drawings of the robot's stick figure (links between the origins
  of its bodies and its end effector), with torque bars against the effort limits when `tau` is
  given. A planar robot is drawn in its plane, any other in 3D. GIF through Pillow, MP4 (H.264)
  through imageio-ffmpeg.

The samples (t, q) are resampled at `fps` by linear interpolation, from t[0] to t[-1]. The file
is written to a temporary name beside `path` and renamed when complete: a failure leaves no
partial file. animate_motions and strobe draw several motions of one robot side by side (the
stroboscopic poses of strobe as a PNG), as `robodyn demo` does.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import secrets
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

import numpy as np

from .._arrays import positive, real_array, require_finite

__all__ = ["SUFFIXES", "animate", "animate_motions", "animate_simulation", "animate_trajectory", "strobe"]

SUFFIXES = (".html", ".gif", ".mp4")
VIDEO_SUFFIXES = (".gif", ".mp4")
PANEL_PX = 480             # the side of a robot panel in the GIF and MP4 frames (a multiple of 16 for H.264)
BARS_PX = 160              # the height of the torque bars under it
DPI = 80
PLANAR_TOLERANCE = 1e-9    # out-of-plane spread of the drawn points, relative to their extent
LINK_RGB = "#3a5a8c"
OVER_LIMIT_RGB = "#d62728"


# ---- input ----
@dataclass
class _Motion:
    """A motion to draw: its label, samples t (T,), q (T, N) and torques tau (T, N) or None."""

    label: str
    t: np.ndarray
    q: np.ndarray
    tau: Optional[np.ndarray] = None


def _samples(robot: Any, t: Any, q: Any, tau: Any = None, label: str = "") -> _Motion:
    """t (T,) increasing and finite, q (T, nq) and tau (T, N) finite: ValueError naming the culprit."""
    t = real_array(t, "t")
    if t.ndim != 1 or t.size == 0:
        raise ValueError(f"t has shape {t.shape}, expected (T,) with T >= 1")
    require_finite(t, "t")
    if np.any(np.diff(t) <= 0):
        raise ValueError("t must be increasing")
    arrays = {}
    for name, value, N in (("q", q, robot.nq), ("tau", tau, robot.dof)):
        if value is None:
            continue
        x = real_array(value, name)
        if x.ndim == 1 and N == 1:
            x = x[:, None]
        if x.shape != (t.size, N):
            size = "nq" if name == "q" and robot.nq != robot.dof else "N"
            raise ValueError(f"{name} has shape {x.shape}, expected (T, {size}) = ({t.size}, {N}): one row per "
                             f"time of t {t.shape} and one column per {'entry of q' if size == 'nq' else 'joint'}")
        require_finite(x, name)
        arrays[name] = x
    return _Motion(label, t, arrays["q"], arrays.get("tau"))


def _suffix(path: Any, allowed: tuple) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in allowed:
        raise ValueError(f"unknown animation format {Path(path).suffix!r} of {str(path)!r}: "
                         f"supported suffixes are {', '.join(allowed)}")
    return suffix


def _frame_times(start: float, stop: float, fps: float) -> np.ndarray:
    """Evenly spaced frame times from start to stop, about 1/fps apart (a single one if equal)."""
    return np.linspace(start, stop, max(1, int(round((stop - start) * fps)) + 1))


def _at(motion: _Motion, times: np.ndarray, values: np.ndarray) -> np.ndarray:
    """values (T, N) of the motion at `times`, linearly interpolated; held before and after it."""
    return np.stack([np.interp(times, motion.t, column) for column in values.T], axis=1)


def _configurations_at(robot: Any, motion: Any, times: np.ndarray) -> np.ndarray:
    """The motion's q (T, nq) at `times`: linearly interpolated, quaternions and planar (cos, sin)
    then normalized (robot.normalize; successive samples on the same side of the sphere, as
    robot.integrate and rd.simulate write them)."""
    q = _at(motion, times, motion.q)
    return robot.normalize(q) if robot.nq != robot.dof else q


@contextlib.contextmanager
def _replacing(path: Path):
    """Yields a temporary path beside `path` (same suffix) that replaces it on success and is
    removed on failure."""
    path.parent.mkdir(parents=True, exist_ok=True)
    name = path.parent / f".{path.stem}.{secrets.token_hex(6)}.partial{path.suffix}"
    try:
        yield Path(name)
        os.replace(name, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(name)
        raise


def _progress(total: int, desc: str, enabled: bool) -> Any:
    """A tqdm bar over the frames when tqdm is installed and `enabled`, else None."""
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="frame", desc=desc, leave=False)


# ---- the public functions ----
def animate(robot: Any, t: Any, q: Any, path: Any, fps: float = 30.0, tau: Any = None, tau_max: Any = None,
            title: Optional[str] = None, progress: bool = True) -> Path:
    """Writes the motion q(t) of `robot` (a robodyn.Robot) to `path`: .html (a self-contained
    viser page with a timeline, ``#t=1.5`` opens t = 1.5 s), .gif or .mp4 (matplotlib, planar
    robots in their plane). t (T,) increasing, q (T, N); tau (T, N): torque bars in the GIF and
    MP4 against tau_max (N,) (default robot.limits.effort; joints without a limit are scaled by
    their peak). fps: frames per second of robot time. title: the panel's and page's title
    (default the robot's name). progress: a tqdm bar over the frames (when tqdm is installed).
    Returns the path written."""
    path = Path(path)
    suffix = _suffix(path, SUFFIXES)
    motion = _samples(robot, t, q, tau, title if title is not None else (robot.name or ""))
    fps = positive(fps, "fps")
    times = _frame_times(motion.t[0], motion.t[-1], fps)
    limits = _limits(robot, tau_max)
    with _replacing(path) as partial:
        if suffix == ".html":
            partial.write_text(_html(robot, motion, times, progress), encoding="utf-8")
        else:
            _write_video(_Figure(robot, [motion], times, limits), partial, suffix, fps, progress)
    return path


def animate_motions(robot: Any, motions: dict, path: Any, fps: float = 30.0, tau_max: Any = None,
                    progress: bool = True) -> Path:
    """Writes several motions of one robot side by side on one clock to a .gif or .mp4: motions
    maps a label to (t, q) or (t, q, tau), each on its own t. Before its start and after its end
    a motion rests at its first or last pose, its torque bars showing g(q), the torque that
    holds it there. tau_max (N,): the limits of the torque bars (default robot.limits.effort).
    Returns the path written."""
    path = Path(path)
    suffix = _suffix(path, VIDEO_SUFFIXES)
    drawn = _motions(robot, motions)
    fps = positive(fps, "fps")
    times = _frame_times(min(m.t[0] for m in drawn), max(m.t[-1] for m in drawn), fps)
    limits = _limits(robot, tau_max)
    with _replacing(path) as partial:
        _write_video(_Figure(robot, drawn, times, limits), partial, suffix, fps, progress)
    return path


def strobe(robot: Any, motions: dict, path: Any, poses: int = 9) -> Path:
    """Writes the stroboscopic poses of one or more motions (a panel each, the later poses
    darker, the end-effector path dotted) to an image file (.png, .svg, .pdf: any format of
    matplotlib's savefig). motions maps a label to (t, q) or (t, q, tau). Returns the path."""
    path = Path(path)
    drawn = _motions(robot, motions)
    if int(poses) < 2:
        raise ValueError(f"poses must be an integer >= 2, got {poses}")
    figure = _Figure(robot, drawn, np.array([0.0]), None)
    with _replacing(path) as partial:
        figure.strobe(int(poses), partial)
    return path


def animate_simulation(result: Any, path: Any, robot: Any = None, fps: float = 30.0, progress: bool = True) -> Path:
    """SimulationResult.animate: the simulated system (or `robot`) at the positions q of its
    state, with the applied torques as bars; an ElasticJointRobot is drawn as its rigid robot at
    the link positions, a ClosedChainRobot as its tree (without torque bars: u acts on the
    actuated coordinates only)."""
    system = result.system if robot is None else robot
    if system is None:
        raise ValueError("this SimulationResult does not know its system: pass robot=")
    drawn, tau = _drawn_robot(system), result.u
    if drawn.dof != system.dof:
        tau = None
    elif tau is not None and tau.shape[1] != drawn.dof:
        tau = tau @ drawn.selection_matrix  # the actuated inputs u as joint torques S^T u
    return animate(drawn, result.t, result.x[:, :drawn.nq], path, fps=fps, tau=tau, progress=progress)


def animate_trajectory(trajectory: Any, robot: Any, path: Any, fps: float = 30.0, progress: bool = True,
                       tau_max: Any = None) -> Path:
    """A trajectory's (or an optimal motion's) .animate: q(t) sampled at every frame, the torques
    of its inverse dynamics as bars against tau_max (default robot.limits.effort)."""
    fps = positive(fps, "fps")
    t = _frame_times(0.0, trajectory.duration, fps)
    q, qd, qdd = trajectory.sample(t)
    tau = robot.inverse_dynamics(q, qd, qdd)
    return animate(robot, t, q, path, fps=fps, tau=tau, tau_max=tau_max, progress=progress)


def _drawn_robot(system: Any) -> Any:
    """The Robot whose configuration the system's state starts with."""
    for view in ("rigid", "tree"):  # ElasticJointRobot, ClosedChainRobot
        if hasattr(system, view):
            return getattr(system, view)
    return system


def _motions(robot: Any, motions: dict) -> list:
    if not isinstance(motions, dict) or not motions:
        raise ValueError("motions must be a non-empty dict {label: (t, q) or (t, q, tau)}")
    drawn = []
    for label, samples in motions.items():
        if not isinstance(samples, (tuple, list)) or len(samples) not in (2, 3):
            raise ValueError(f"motion {label!r}: expected (t, q) or (t, q, tau), got {type(samples).__name__}")
        drawn.append(_samples(robot, *samples, label=str(label)))
    return drawn


def _limits(robot: Any, tau_max: Any) -> np.ndarray:
    """The torque bars' limits: tau_max (a scalar or (N,), > 0; inf: none) or the effort limits."""
    if tau_max is None:
        return np.asarray(robot.limits.effort, dtype=float)
    limits = real_array(tau_max, "tau_max")
    if limits.ndim == 0:
        limits = np.full(robot.dof, float(limits))
    if limits.shape != (robot.dof,) or not np.all(limits > 0):
        raise ValueError(f"tau_max must be a scalar or ({robot.dof},) of limits > 0, got {limits}")
    return limits


# ---- the stick figure ----
class _Skeleton:
    """The origins of the base, the bodies and the end effector, and the links joining each
    body's origin to its parent's (the end effector to its body's)."""

    def __init__(self, robot: Any) -> None:
        self.robot = robot
        model = robot.model
        self.frames = list(robot.body_names)
        parents = list(model.parents)
        self.links = [(p + 1, i + 1) for i, p in enumerate(parents)]  # point 0 is the base origin
        ee = robot.end_effector
        self.tip = None
        if ee not in self.frames:
            carrier = model.frame_bodies[model.frame_id(ee)]
            self.frames.append(ee)
            self.tip = len(self.frames)
            self.links.append((carrier + 1, self.tip))

    def points(self, q: np.ndarray) -> np.ndarray:
        """(F, P, 3): the base origin and the frame origins at each row of q (F, N)."""
        origins = [self.robot.frame_placement(q, frame)[:, :3, 3] for frame in self.frames]
        return np.stack([np.zeros((q.shape[0], 3))] + origins, axis=1)


def _view_plane(points: np.ndarray, up: np.ndarray) -> Optional[np.ndarray]:
    """The (2, 3) basis (right, up) of the plane holding every point, or None when they span 3D.
    The in-plane up follows `up` (against gravity) where the plane contains it."""
    flat = points.reshape(-1, 3)
    centred = flat - flat.mean(axis=0)
    _, s, Vt = np.linalg.svd(centred, full_matrices=False)
    extent = max(s[0], 1e-300)
    if s[2] > PLANAR_TOLERANCE * extent:
        return None
    normal = Vt[2]
    if s[1] <= PLANAR_TOLERANCE * extent:  # a line: the plane through it and `up`
        side = np.cross(Vt[0], up)
        normal = side / np.linalg.norm(side) if np.linalg.norm(side) > 1e-9 else Vt[2]
    vertical = up - (up @ normal) * normal
    e2 = vertical / np.linalg.norm(vertical) if np.linalg.norm(vertical) > 1e-9 else Vt[0]
    e1 = np.cross(e2, normal)
    if e1 @ np.array([1.0, 1.0, 1e-3]) < 0:  # world x (else y) to the right
        e1 = -e1
    return np.stack([e1, e2])


def _up(robot: Any) -> np.ndarray:
    g = np.asarray(robot.gravity, dtype=float)
    return -g / np.linalg.norm(g) if np.linalg.norm(g) > 0 else np.array([0.0, 0.0, 1.0])


# ---- matplotlib figures ----
class _Stage:
    """One motion in its panel: the robot's stick figure at each frame, and its torque bars."""

    def __init__(self, figure: Any, cell: Any, skeleton: _Skeleton, motion: _Motion, times: np.ndarray,
                 basis: Optional[np.ndarray], limits: Optional[np.ndarray], box: tuple) -> None:
        self.motion, self.skeleton, self.basis = motion, skeleton, basis
        q = _configurations_at(skeleton.robot, motion, times)
        self.points = skeleton.points(q)
        self.tau = None if motion.tau is None or limits is None else _at(motion, times, motion.tau)
        resting = (times < motion.t[0]) | (times > motion.t[-1])
        if self.tau is not None and resting.any():  # before and after the motion: held at rest by g(q)
            self.tau[resting] = skeleton.robot.gravity_torque(q[resting])
        rows = cell.subgridspec(2, 1, height_ratios=(PANEL_PX, BARS_PX)) if self.tau is not None else None
        robot_cell = rows[0] if rows is not None else cell
        self.ax = figure.add_subplot(robot_cell, **({} if basis is not None else {"projection": "3d"}))
        self._frame_axes(box)
        self.ax.set_title(motion.label, fontsize="medium")
        self.lines = [self.line(color=LINK_RGB, lw=5, solid_capstyle="round") for _ in skeleton.links]
        self.joints = self.line(ls="", marker="o", ms=7, mfc="white", mec="black")
        self.tip = self.line(ls="", marker="o", ms=5, color="black") if skeleton.tip is not None else None
        self.clock = self.ax.text2D(0.02, 0.95, "", transform=self.ax.transAxes) if basis is None else \
            self.ax.text(0.02, 0.95, "", transform=self.ax.transAxes)
        self.times = times
        self.bars = _Bars(figure, rows[1], self.tau, limits) if self.tau is not None else None
        self.moving = [(self.ax, artist) for artist in self.lines + [self.joints, self.tip, self.clock] if artist]
        self.moving += [(self.bars.ax, bar) for bar in self.bars.bars] if self.bars is not None else []

    def project(self, p: np.ndarray) -> np.ndarray:
        return p if self.basis is None else p @ self.basis.T

    def line(self, **style) -> Any:
        dims = 2 if self.basis is not None else 3
        return self.ax.plot(*([[]] * dims), **style)[0]

    def _frame_axes(self, box: tuple) -> None:
        low, high = box
        if self.basis is not None:
            self.ax.set_xlim(low[0], high[0])
            self.ax.set_ylim(low[1], high[1])
            self.ax.set_aspect("equal")
            self.ax.grid(True, lw=0.3)
            self.ax.plot([0], [0], marker="s", ms=9, color="0.3")  # the base
        else:
            for setter, lo, hi in zip((self.ax.set_xlim, self.ax.set_ylim, self.ax.set_zlim), low, high):
                setter(lo, hi)
            self.ax.set_box_aspect(high - low)
            self.ax.plot([0], [0], [0], marker="s", ms=9, color="0.3")  # the base
            self.ax.set_xlabel("x")
            self.ax.set_ylabel("y")
            self.ax.set_zlabel("z")
        self.ax.tick_params(labelsize="x-small")

    def pose(self, points: np.ndarray, lines: list, joints: Any) -> None:
        """Draws the stick figure of one frame's points (P, 3) into the given artists."""
        p = self.project(points)
        for line, (a, b) in zip(lines, self.skeleton.links):
            _set(line, p[[a, b]])
        _set(joints, p[1:len(self.skeleton.links) + 1 if self.skeleton.tip is None else -1])

    def draw(self, k: int) -> list:
        """Updates the artists to frame k."""
        self.pose(self.points[k], self.lines, self.joints)
        if self.tip is not None:
            _set(self.tip, self.project(self.points[k, -1:]))
        self.clock.set_text(f"t = {self.times[k]:.2f} s")
        if self.bars is not None:
            self.bars.draw(k)


def _set(line: Any, p: np.ndarray) -> None:
    if p.shape[1] == 2:
        line.set_data(p[:, 0], p[:, 1])
    else:
        line.set_data_3d(p[:, 0], p[:, 1], p[:, 2])


class _Bars:
    """Horizontal bars of tau_i / tau_max,i with the limits at +-1 (red beyond them); joints
    without a finite limit are scaled by their largest |tau| in the motion."""

    def __init__(self, figure: Any, cell: Any, tau: np.ndarray, limits: np.ndarray) -> None:
        N = tau.shape[1]
        peak = np.maximum(np.abs(tau).max(axis=0), 1e-300)
        self.scale = np.where(np.isfinite(limits) & (limits > 0), limits, peak)
        self.tau = tau
        self.ax = figure.add_subplot(cell)
        self.ax.set_xlim(-1.5, 1.5)
        self.ax.set_ylim(-0.6, N - 0.4)
        self.ax.invert_yaxis()
        for x in (-1.0, 1.0):
            self.ax.axvline(x, color=OVER_LIMIT_RGB, ls="--", lw=0.8)
        self.ax.axvline(0.0, color="0.3", lw=0.6)
        unlimited = ~np.isfinite(limits)
        self.ax.set_yticks(range(N), [f"tau{i + 1}" + ("*" if unlimited[i] else "") for i in range(N)],
                           fontsize="x-small")
        if unlimited.any():
            self.ax.set_title("* no effort limit: scaled by its peak", fontsize="x-small", loc="left")
        self.ax.set_xticks([-1, 0, 1], ["-tau_max", "0", "tau_max"], fontsize="x-small")
        self.bars = self.ax.barh(range(N), np.zeros(N), height=0.6, color=LINK_RGB)

    def draw(self, k: int) -> None:
        ratio = self.tau[k] / self.scale
        for bar, r in zip(self.bars, ratio):
            bar.set_width(float(np.clip(r, -1.5, 1.5)))
            bar.set_color(OVER_LIMIT_RGB if abs(r) > 1.0 + 1e-9 else LINK_RGB)


class _Figure:
    """A matplotlib figure (Agg, no pyplot) with a panel per motion, sharing one clock and one box."""

    def __init__(self, robot: Any, motions: list, times: np.ndarray, limits: Optional[np.ndarray]) -> None:
        try:
            from matplotlib.figure import Figure
        except ImportError:
            raise ImportError("GIF, MP4 and PNG animations need matplotlib: pip install 'robodyn[viz]'") from None
        self.skeleton = _Skeleton(robot)
        self.motions = motions
        self.times = times
        every = np.concatenate([self.skeleton.points(m.q).reshape(-1, 3) for m in motions] + [np.zeros((1, 3))])
        self.basis = _view_plane(every, _up(robot))
        bars = limits is not None and any(m.tau is not None for m in motions)
        width, height = PANEL_PX * len(motions), PANEL_PX + (BARS_PX if bars else 0)
        self.figure = Figure(figsize=(width / DPI, height / DPI), dpi=DPI, layout="constrained")
        cells = self.figure.add_gridspec(1, len(motions))
        box = _box(every if self.basis is None else every @ self.basis.T)
        self.stages = [_Stage(self.figure, cells[0, i], self.skeleton, m, times, self.basis,
                              limits if bars else None, box) for i, m in enumerate(motions)]

    @property
    def size(self) -> tuple:
        return self.canvas.get_width_height()

    def start(self) -> None:
        """Draws the still parts once (the layout then stays fixed) and keeps their pixels."""
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        self.canvas = FigureCanvasAgg(self.figure)
        for _, artist in self.moving:
            artist.set_animated(True)
        self.canvas.draw()
        self.figure.set_layout_engine("none")
        self.still = self.canvas.copy_from_bbox(self.figure.bbox)

    @property
    def moving(self) -> list:
        return [pair for stage in self.stages for pair in stage.moving]

    def frame(self, k: int) -> np.ndarray:
        """The RGB pixels (H, W, 3) of frame k: the still parts, then the moving artists drawn over them."""
        self.canvas.restore_region(self.still)
        for stage in self.stages:
            stage.draw(k)
        for ax, artist in self.moving:
            ax.draw_artist(artist)
        return np.asarray(self.canvas.buffer_rgba())[:, :, :3].copy()

    def strobe(self, poses: int, path: Path) -> None:
        from matplotlib.colors import to_rgb
        for stage in self.stages:
            m = stage.motion
            times = np.linspace(m.t[0], m.t[-1], poses)
            points = self.skeleton.points(_configurations_at(self.skeleton.robot, m, times))
            path_points = stage.project(self.skeleton.points(
                _configurations_at(self.skeleton.robot, m, np.linspace(m.t[0], m.t[-1], 200)))[:, -1])
            stage.ax.plot(*path_points.T, ls=":", color="0.4", lw=1)
            base = np.array(to_rgb(LINK_RGB))
            for j, p in enumerate(points):
                shade = 0.25 + 0.75 * j / (poses - 1)
                color = tuple(1 - shade * (1 - base))
                lines = [stage.line(color=color, lw=3, solid_capstyle="round") for _ in self.skeleton.links]
                joints = stage.line(ls="", marker="o", ms=4, mfc="white", mec=color)
                stage.pose(p, lines, joints)
            stage.clock.set_text(f"{poses} poses, T = {m.t[-1] - m.t[0]:.3g} s")
            for artist in stage.lines + [stage.joints] + ([stage.tip] if stage.tip is not None else []):
                artist.set_visible(False)
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        FigureCanvasAgg(self.figure)
        self.figure.savefig(path, dpi=DPI * 1.5)


def _box(points: np.ndarray) -> tuple:
    """The bounds (low, high) of the points, padded by 10 % of their extent (at least 5 cm)."""
    low, high = points.min(axis=0), points.max(axis=0)
    pad = max(0.1 * float(np.max(high - low)), 0.05)
    return low - pad, high + pad


def _write_video(figure: _Figure, path: Path, suffix: str, fps: float, progress: bool) -> None:
    figure.start()
    bar = _progress(len(figure.times), f"animate {path.suffix[1:]}", progress)
    frames = _each_frame(figure, bar)
    try:
        if suffix == ".gif":
            _write_gif(frames, path, fps)
        else:
            _write_mp4(frames, path, fps, figure.size)
    finally:
        if bar is not None:
            bar.close()


def _each_frame(figure: _Figure, bar: Any):
    for k in range(len(figure.times)):
        yield figure.frame(k)
        if bar is not None:
            bar.update(1)


def _write_gif(frames, path: Path, fps: float) -> None:
    from PIL import Image
    frames = list(frames)
    # one palette for every frame (no flicker), from a strip of five frames across the motion
    strip = Image.fromarray(np.concatenate([frames[k] for k in np.linspace(0, len(frames) - 1, 5).astype(int)]))
    palette = strip.quantize(colors=64, method=Image.Quantize.MEDIANCUT)
    images = [Image.fromarray(pixels).quantize(palette=palette, dither=Image.Dither.NONE) for pixels in frames]
    # GIF counts in 1/100 s: frame k ends at round(100 (k + 1) / fps) cs (at least 2 cs each, as browsers need)
    ends = np.round(100.0 * np.arange(1, len(images) + 1) / fps)
    durations = [10 * max(2, int(d)) for d in np.diff(ends, prepend=0.0)]
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:], loop=0, duration=durations)


def _write_mp4(frames, path: Path, fps: float, size: tuple) -> None:
    try:
        import imageio_ffmpeg
    except ImportError:
        raise ImportError("MP4 animations need imageio-ffmpeg: pip install 'robodyn[viz]'") from None
    writer = imageio_ffmpeg.write_frames(str(path), size, fps=fps, codec="libx264", pix_fmt_in="rgb24",
                                         output_params=["-f", "mp4"], macro_block_size=16)
    writer.send(None)
    try:
        for pixels in frames:
            writer.send(np.ascontiguousarray(pixels))
    finally:
        writer.close()


# ---- the HTML page ----
def _html(robot: Any, motion: _Motion, times: np.ndarray, progress: bool) -> str:
    """The page: viser's client with the recorded scene (meshes once, then the changed poses
    each frame) and the seek script."""
    try:
        import viser
        import viser.transforms as tf
    except ImportError:
        raise ImportError("HTML animations need viser: pip install 'robodyn[viz]'") from None
    from .scene import Scene

    scene = Scene.from_robot(robot)
    poses = scene.poses(_configurations_at(robot, motion, times))  # (F, B, 4, 4)
    wxyz = tf.SO3.from_matrix(poses[..., :3, :3]).wxyz
    position = poses[..., :3, 3]
    with _quiet():
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        recording = server.get_scene_serializer()
        _stage_camera(server, robot, position)
        nodes = [f"/robot/{k}" for k in range(len(scene.bodies))]
        frames = [server.scene.add_frame(node, show_axes=False, wxyz=wxyz[0, k], position=position[0, k])
                  for k, node in enumerate(nodes)]
        for j, visual in enumerate(scene.visuals):
            _add_visual(server, f"{nodes[scene.index(visual.body)]}/visual{j}", visual)
        bar = _progress(len(times), "animate html", progress)
        for i in range(1, len(times)):
            recording.insert_sleep(float(times[i] - times[i - 1]))
            moved = np.any(wxyz[i] != wxyz[i - 1], axis=1) | np.any(position[i] != position[i - 1], axis=1)
            for k in np.flatnonzero(moved):
                frames[k].wxyz, frames[k].position = wxyz[i, k], position[i, k]
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
        page = recording.as_html()
    finally:
        with _quiet():
            server.stop()
    return _with_seek(page, float(times[0]), float(times[-1] - times[0]), motion.label or "robodyn animation")


@contextlib.contextmanager
def _quiet():
    """Silences viser's start and stop banners."""
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        yield


def _stage_camera(server: Any, robot: Any, position: np.ndarray) -> None:
    """Up against gravity; the camera looks at the centre of the motion from its plane's normal
    (planar robots) or obliquely, far enough for the whole motion to fit the field of view."""
    up = _up(robot)
    server.scene.set_up_direction(tuple(up))
    points = np.concatenate([position.reshape(-1, 3), np.zeros((1, 3))])
    low, high = points.min(axis=0), points.max(axis=0)
    centre = (low + high) / 2
    radius = max(0.5 * float(np.linalg.norm(high - low)), 0.2)
    basis = _view_plane(points, up)
    if basis is not None:
        direction = np.cross(basis[0], basis[1])
    else:
        side = np.cross(up, [1.0, 0.0, 0.0] if abs(up[0]) < 0.9 else [0.0, 1.0, 0.0])
        direction = side / np.linalg.norm(side) + 0.6 * np.cross(up, side) + 0.5 * up
        direction /= np.linalg.norm(direction)
    server.initial_camera.look_at = tuple(centre)
    server.initial_camera.position = tuple(centre + 1.6 * radius / np.tan(np.radians(37.5)) * direction)


def _add_visual(server: Any, node: str, visual: Any) -> None:
    """One mesh of uniform colour as vertices, faces and colour; a mesh of several colours (a
    DAE's materials) through trimesh's GLB export."""
    mesh = visual.mesh
    colors = getattr(mesh.visual, "face_colors", None) if mesh.visual.kind == "face" else None
    if colors is not None and len(colors) and np.any(colors != colors[0]):
        server.scene.add_mesh_trimesh(node, mesh)
        return
    rgba = np.asarray(visual.color, dtype=float)
    server.scene.add_mesh_simple(node, np.asarray(mesh.vertices, dtype=np.float32),
                                 np.asarray(mesh.faces, dtype=np.uint32), color=tuple(np.round(rgba[:3] * 255)),
                                 opacity=float(rgba[3]) if rgba[3] < 1 else None)


SEEK_SCRIPT = """<script>
/* robodyn: #t=SECONDS opens that instant of the recording, paused (viser's timeline input). */
(function () {
  var clip = %s;
  function wanted() {
    var m = /(?:^#|&)t=([^&]*)/.exec(window.location.hash);
    var t = m ? parseFloat(m[1]) : NaN;
    return isFinite(t) ? Math.min(Math.max(t - clip.start, 0), clip.duration) : null;
  }
  function seek() {
    var t = wanted();
    if (t === null) return;
    var input = document.querySelector('input[inputmode="decimal"]');
    if (!input) { setTimeout(seek, 20); return; }
    var set = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
    set.call(input, String(t));
    input.dispatchEvent(new Event("input", { bubbles: true }));
    document.documentElement.setAttribute("data-robodyn-seek", window.location.hash);
  }
  window.addEventListener("hashchange", seek);
  window.addEventListener("load", seek);
})();
</script>"""


def _with_seek(page: str, start: float, duration: float, title: str) -> str:
    """The page with its title and the #t= seek script."""
    import html
    clip = json.dumps({"start": start, "duration": duration})
    page = page.replace("<title>Viser</title>", f"<title>{html.escape(title)}</title>", 1)
    head_end = page.index("</head>")
    return page[:head_end] + SEEK_SCRIPT % clip + page[head_end:]
