"""The live viewer: a robot in the browser, served by viser on 127.0.0.1 (docs/viz.md).

    viewer = rd.viz.Viewer(robot)            # prints the URL and returns at once
    viewer.show(q)                           # one configuration
    viewer.play(t, q, speed=1.0)             # a motion on a timeline, in a background thread
    viewer.play(result)                      # a SimulationResult, with its torques as bars
    viewer.close()                           # or: with rd.viz.Viewer(robot) as viewer: ...

The GUI has a slider per 1-dof joint (a floating base and the other multi-dof joints move with q),
toggles for the frames, the centres of mass (spheres whose volume is proportional to the mass), the
inertia ellipsoids (robodyn.viz.scene), the gravity vector and the torque bars, and a legend naming
the bodies whose inertia is not physical (no ellipsoid).
"""

from __future__ import annotations

import contextlib
import html
import io
import math
import threading
import time
from typing import Any, Callable, Optional

import numpy as np
import trimesh
import viser
import viser.transforms

from .. import _multi_dof
from .scene import Scene

COM_RGB = (230, 120, 20)
ELLIPSOID_RGB = (40, 150, 220)
GRAVITY_RGB = (150, 60, 200)
FRAME_RATE = 60.0


def _rgb(rgba: tuple) -> tuple:
    return tuple(int(round(255 * c)) for c in rgba[:3])


def _arrow(direction: np.ndarray, length: float) -> trimesh.Trimesh:
    """An arrow from the origin along `direction`: a shaft and a cone, length `length`."""
    shaft, head = 0.75 * length, 0.25 * length
    arrow = trimesh.util.concatenate([
        trimesh.creation.cylinder(radius=0.02 * length, height=shaft, transform=trimesh.transformations.translation_matrix([0, 0, shaft / 2])),
        trimesh.creation.cone(radius=0.06 * length, height=head, transform=trimesh.transformations.translation_matrix([0, 0, shaft])),
    ])
    return arrow.apply_transform(trimesh.geometry.align_vectors([0.0, 0.0, 1.0], direction))


def _joint_range(lower: float, upper: float, kind: str) -> tuple:
    """The slider range of a joint: its limits, or +-pi (revolute) / +-1 m (prismatic) where infinite."""
    span = 1.0 if kind == "prismatic" else math.pi
    return (lower if math.isfinite(lower) else -span), (upper if math.isfinite(upper) else span)


class Viewer:
    """A robodyn.Robot in the browser (viser), on 127.0.0.1.

    port: the first port tried; a port in use gives the next free one (viewer.port says which).
    q: the first configuration (default zeros). The viewer does not block: it serves from a
    background thread until close() (or the end of a `with` block, or of the interpreter).
    In Jupyter the viewer displays inline (an iframe of its URL, for a browser on the kernel's
    machine) with the link beside it.
    """

    def __init__(self, robot: Any, q: Any = None, port: int = 8080, host: str = "127.0.0.1",
                 verbose: bool = True) -> None:
        self.robot = robot
        self.scene = Scene.from_robot(robot)
        with contextlib.redirect_stdout(io.StringIO()):  # viser's banner: the URL is printed below
            self.server = viser.ViserServer(host=host, port=int(port), label=robot.name or "robodyn", verbose=False)
        self.url = f"http://{host}:{self.server.get_port()}"
        self._lock = threading.RLock()
        self._playback: Optional[_Playback] = None
        self._effort: Optional[np.ndarray] = None
        self._closed = False
        try:
            self._build_scene()
            self._build_gui()
            self.show(robot.neutral() if q is None else q)
        except BaseException:
            self.close()
            raise
        if verbose:
            moved = f" (port {port} is in use)" if self.port != int(port) else ""
            print(f"robodyn viewer of {robot.name or 'the robot'}: {self.url}{moved}")

    @property
    def port(self) -> int:
        return self.server.get_port()

    # ---- the scene ----

    def _build_scene(self) -> None:
        scene, api, length = self.scene, self.server.scene, self.scene.length
        up = -np.asarray(self.robot.gravity, dtype=float)
        up = up / np.linalg.norm(up) if np.linalg.norm(up) > 0 else np.array([0.0, 0.0, 1.0])
        api.set_up_direction(tuple(up))
        plane = {0: "yz", 1: "xz", 2: "xy"}[int(np.argmax(np.abs(up)))]
        api.add_grid("/grid", width=4 * length, height=4 * length, cell_size=length / 10, section_size=length / 2,
                     plane=plane)
        self._bodies = [api.add_frame(f"/robot/b{i}", show_axes=False) for i in range(len(scene.bodies))]
        for k, visual in enumerate(scene.visuals):
            name = f"/robot/b{scene.index(visual.body)}/visual{k}"
            if visual.kind == "mesh" and visual.mesh.visual.kind is not None:
                api.add_mesh_trimesh(name, visual.mesh)
            else:
                api.add_mesh_simple(name, visual.mesh.vertices, visual.mesh.faces, color=_rgb(visual.color),
                                    opacity=visual.color[3] if visual.color[3] < 1 else None)
        self._frames = [api.add_frame(f"/robot/b{i}/axes", axes_length=(0.25 if body == self.robot.end_effector
                                                                        else 0.15) * length,
                                      axes_radius=0.008 * length, visible=False)
                        for i, body in enumerate(scene.bodies)]
        self._coms, self._ellipsoids = [], []
        ellipsoids = scene.inertia_ellipsoids()
        heaviest = max((e.mass for e in ellipsoids), default=0.0)
        sphere = trimesh.creation.icosphere(subdivisions=3)
        for e in ellipsoids:
            if e.mass <= 0:
                continue
            node = f"/robot/b{scene.index(e.body)}"
            radius = 0.06 * length * (e.mass / heaviest) ** (1 / 3)
            self._coms.append(api.add_icosphere(f"{node}/com", radius=radius, color=COM_RGB, position=tuple(e.com),
                                                visible=False))
            if e.physical:
                vertices = sphere.vertices * e.radii @ e.axes.T + e.com
                self._ellipsoids.append(api.add_mesh_simple(f"{node}/ellipsoid", vertices, sphere.faces,
                                                            color=ELLIPSOID_RGB, opacity=0.35, visible=False))
        g = np.asarray(self.robot.gravity, dtype=float)
        self._gravity = []
        if np.linalg.norm(g) > 0:
            arrow = _arrow(g / np.linalg.norm(g), 0.4 * length)
            self._gravity = [api.add_mesh_simple("/gravity", arrow.vertices, arrow.faces, color=GRAVITY_RGB,
                                                 visible=False),
                             api.add_label("/gravity/label", f"g = {np.linalg.norm(g):.3g} m/s²",
                                           position=tuple(0.45 * length * g / np.linalg.norm(g)), visible=False)]
        self.server.initial_camera.position = tuple(1.6 * length * np.array([1.0, -1.0, 0.7]) @ _frame_of(up).T)
        self.server.initial_camera.look_at = (0.0, 0.0, 0.0)

    def _build_gui(self) -> None:
        gui, robot = self.server.gui, self.robot
        limits, kinds = robot.limits, robot.joint_types
        # a slider per 1-dof coordinate, on its entry of q; a multi-dof joint keeps the shown pose
        multi_dof = _multi_dof.coordinates(robot.model)
        offsets = _multi_dof.configuration_offsets(robot.model)
        self._slider_entries = np.array([offsets[j] for j in range(robot.dof) if j not in multi_dof], dtype=int)
        self._q = robot.neutral()
        with gui.add_folder("Joints"):
            self._sliders = []
            for j, name in enumerate(robot.joint_names):
                if j in multi_dof:
                    continue
                lower, upper = _joint_range(limits.lower[j], limits.upper[j], kinds[j])
                slider = gui.add_slider(name, min=float(lower), max=float(upper), step=(upper - lower) / 1000,
                                        initial_value=float(np.clip(0.0, lower, upper)))
                slider.on_update(_from_browser(self._from_sliders))
                self._sliders.append(slider)
        with gui.add_folder("Show"):
            toggles = {"Frames": self._frames, "Centres of mass": self._coms, "Inertia ellipsoids": self._ellipsoids,
                       "Gravity": self._gravity}
            self.toggles = {}
            for label, nodes in toggles.items():
                box = gui.add_checkbox(label, initial_value=False, disabled=not nodes)
                box.on_update(lambda _event, nodes=nodes, box=box: self._set_visible(nodes, box.value))
                self.toggles[label] = box
            self.toggles["Torques"] = gui.add_checkbox("Torques", initial_value=True, hint="while playing torques")
            self.toggles["Torques"].on_update(lambda _event: self._show_torques())
        gui.add_markdown(self._legend())
        with gui.add_folder("Timeline"):
            self._time = gui.add_slider("t [s]", min=0.0, max=1.0, step=0.001, initial_value=0.0, disabled=True)
            self._time.on_update(_from_browser(self._seek))
            self._speed = gui.add_number("speed", initial_value=1.0, min=0.01, max=100.0, step=0.1)
            self._pause = gui.add_button("Play / pause", disabled=True)
            self._pause.on_click(lambda _event: self._toggle_pause())
        self._torque_panel = gui.add_html("", visible=False)

    def _legend(self) -> str:
        flagged = [e.body for e in self.scene.inertia_ellipsoids() if not e.physical]
        text = ("**Legend** — frames: x red, y green, z blue; centres of mass: orange spheres, volume ∝ mass; "
                "inertia ellipsoids: blue, the uniform solid with each body's principal moments; gravity: purple.")
        if flagged:
            text += "\n\n⚠ Non-physical inertia (no ellipsoid): " + ", ".join(f"`{name}`" for name in flagged)
        return text

    def _show_torques(self) -> None:
        self._torque_panel.visible = self.toggles["Torques"].value and self._effort is not None

    def _set_visible(self, nodes: list, visible: bool) -> None:
        with self.server.atomic():
            for node in nodes:
                node.visible = visible

    # ---- configurations ----

    def _checked_q(self, q: Any, where: str) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.shape != (self.robot.nq,):
            entries = self.robot.joint_names if self.robot.nq == self.robot.dof else "nq entries (docs/math.md §1.6)"
            raise ValueError(f"{where}: q must have shape ({self.robot.nq},) for {entries}, got {q.shape}")
        if not np.isfinite(q).all():
            raise ValueError(f"{where}: q must be finite, got {q}")
        return q

    def show(self, q: Any) -> None:
        """Draws the robot at q (nq,): pauses a playing motion, moves the sliders. Returns at once;
        the browsers redraw when the messages arrive."""
        q = self._checked_q(q, "Viewer.show")
        if self._playback is not None:
            self._playback.paused = True
        self._place(self.scene.poses(q), q)

    def _place(self, poses: np.ndarray, q: np.ndarray, tau: Optional[np.ndarray] = None) -> None:
        """Moves the body frames to poses (nbodies, 4, 4), the sliders to q, the torque bars to tau."""
        wxyz = viser.transforms.SO3.from_matrix(poses[:, :3, :3]).wxyz
        with self._lock, self.server.atomic():
            self._q = np.array(q, dtype=float)
            for handle, position, rotation in zip(self._bodies, poses[:, :3, 3], wxyz):
                handle.position = position
                handle.wxyz = rotation
            for slider, value in zip(self._sliders, q[self._slider_entries]):
                slider.value = float(np.clip(value, slider.min, slider.max))
            if tau is not None and self.toggles["Torques"].value:
                self._torque_panel.content = self._torque_bars(tau)

    def _from_sliders(self) -> None:
        q = self._q.copy()
        q[self._slider_entries] = [slider.value for slider in self._sliders]
        if self._playback is not None:
            self._playback.paused = True
        self._place(self.scene.poses(q), q)

    # ---- motions ----

    def play(self, t: Any, q: Any = None, speed: float = 1.0, tau: Any = None, loop: bool = True) -> None:
        """Plays q (T, nq) at the times t (T,) on the timeline, `speed` times real time, in a
        background thread (returns at once). viewer.play(result) plays a SimulationResult: its
        positions, and its torques S^T u as bars against the effort limits. tau (T, N): torques to
        show as bars with any other motion. loop: start again at the end."""
        robot = self.robot
        if q is None and hasattr(t, "x") and hasattr(t, "u"):
            t, q, tau = t.t, t.x[:, :robot.nq], t.u
            if tau is not None and tau.shape[1] != robot.dof:
                tau = tau @ robot.selection_matrix  # the actuated inputs u as joint torques S^T u
        t = np.asarray(t, dtype=float)
        q = np.asarray(q, dtype=float)
        if t.ndim != 1 or t.size < 1 or q.shape != (t.size, robot.nq):
            raise ValueError(f"Viewer.play: t must be (T,) and q (T, {robot.nq}); got t {t.shape} and q {q.shape}")
        if not (np.isfinite(t).all() and np.isfinite(q).all()) or np.any(np.diff(t) < 0):
            raise ValueError("Viewer.play: t must be finite and non-decreasing, q finite")
        if tau is not None:
            tau = np.asarray(tau, dtype=float)
            if tau.shape != (t.size, robot.dof):
                raise ValueError(f"Viewer.play: tau must have shape (T, N) = {(t.size, robot.dof)}, got {tau.shape}")
        if not (math.isfinite(speed) and speed > 0):
            raise ValueError(f"Viewer.play: speed must be positive, got {speed}")
        self._stop_playback()
        self._effort = self._effort_scale(tau)
        self._show_torques()
        self._time.min, self._time.max = float(t[0]), float(max(t[-1], t[0] + 1e-9))
        self._time.step = float(max((t[-1] - t[0]) / 1000, 1e-6))
        self._time.disabled = self._pause.disabled = False
        self._speed.value = float(speed)
        self._playback = _Playback(self._place, self._time, self._speed, t, q, self.scene.poses(q), tau, loop)
        self._playback.start()

    def _effort_scale(self, tau: Optional[np.ndarray]) -> Optional[np.ndarray]:
        """Each joint's bar scale: its effort limit, or where it has none the largest |tau| it reaches."""
        if tau is None:
            return None
        effort = np.asarray(self.robot.limits.effort, dtype=float)
        peak = np.max(np.abs(tau), axis=0)
        self._limited = np.isfinite(effort) & (effort > 0)
        return np.where(self._limited, effort, np.where(peak > 0, peak, 1.0))

    def _torque_bars(self, tau: np.ndarray) -> str:
        """HTML: one signed bar per joint, full length at the effort limit (red beyond 90 %)."""
        rows = []
        for j, name in enumerate(self.robot.joint_names):
            share = tau[j] / self._effort[j]
            width = min(abs(share), 1.0) * 50
            left = 50 if share >= 0 else 50 - width
            color = "#d33" if abs(share) >= 0.9 else "#3a7"
            unit = "N" if self.robot.joint_types[j] == "prismatic" else "N·m"
            limit = f"{self._effort[j]:.3g}" if self._limited[j] else "no limit"
            rows.append(f'<div style="font:11px sans-serif">{html.escape(name)}: {tau[j]:.3g} {unit} / {limit}</div>'
                        f'<div style="position:relative;height:8px;background:#eee;margin-bottom:3px">'
                        f'<div style="position:absolute;left:{left:.1f}%;width:{width:.1f}%;height:8px;'
                        f'background:{color}"></div><div style="position:absolute;left:50%;width:1px;height:8px;'
                        f'background:#555"></div></div>')
        return '<div style="padding:4px"><b>Torques</b> (bar end: effort limit)' + "".join(rows) + "</div>"

    def _seek(self) -> None:
        if self._playback is not None:
            self._playback.seek(self._time.value)

    def _toggle_pause(self) -> None:
        if self._playback is not None:
            self._playback.paused = not self._playback.paused

    def _stop_playback(self) -> None:
        if self._playback is not None:
            self._playback.stop()
            self._playback = None

    @property
    def playing(self) -> bool:
        """True while a motion plays (not paused, not finished)."""
        return self._playback is not None and self._playback.is_alive() and not self._playback.paused

    # ---- life ----

    def close(self) -> None:
        """Stops playback and the server (idempotent)."""
        if not self._closed:
            self._closed = True
            self._stop_playback()
            with contextlib.redirect_stdout(io.StringIO()):  # viser's "Server stopped"
                self.server.stop()

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc_info: Any) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"Viewer({self.robot.name or 'robot'!r}, url={self.url!r}{', closed' if self._closed else ''})"

    def _repr_html_(self) -> str:
        """Jupyter: the viewer inline, and its link."""
        return (f'<iframe src="{self.url}" width="100%" height="480" style="border:0"></iframe>'
                f'<div><a href="{self.url}" target="_blank">{self.url}</a></div>')


def _from_browser(callback: Any) -> Any:
    """An on_update callback that runs `callback` for a change made in a browser, not for the
    viewer's own assignments (viser calls both, the latter with event.client None)."""
    return lambda event: callback() if event.client is not None else None


def _frame_of(up: np.ndarray) -> np.ndarray:
    """A rotation taking z to `up` (the camera's offset is written for z up)."""
    return trimesh.geometry.align_vectors([0.0, 0.0, 1.0], up)[:3, :3]


class _Playback(threading.Thread):
    """Moves a viewer along a motion at FRAME_RATE, `speed.value` times real time: place(poses, q, tau)
    draws a sample, `timeline` is the viewer's time slider and `speed` its speed field."""

    def __init__(self, place: Callable, timeline: Any, speed: Any, t: np.ndarray, q: np.ndarray, poses: np.ndarray,
                 tau: Optional[np.ndarray], loop: bool) -> None:
        super().__init__(daemon=True, name="robodyn-viewer-playback")
        self.place, self.timeline, self.speed = place, timeline, speed
        self.t, self.q, self.poses, self.tau, self.loop = t, q, poses, tau, loop
        self.paused = False
        self._stop_event = threading.Event()
        self._clock = t[0]

    def seek(self, time_s: float) -> None:
        self._clock = float(np.clip(time_s, self.t[0], self.t[-1]))
        self._draw()

    def stop(self) -> None:
        self._stop_event.set()
        if self is not threading.current_thread():
            self.join(timeout=2.0)

    def _draw(self) -> None:
        """The sample at or before the clock."""
        k = max(int(np.searchsorted(self.t, self._clock, side="right")) - 1, 0)
        self.place(self.poses[k], self.q[k], None if self.tau is None else self.tau[k])
        self.timeline.value = float(self._clock)

    def run(self) -> None:
        last = time.perf_counter()
        while not self._stop_event.wait(1.0 / FRAME_RATE):
            now = time.perf_counter()
            if not self.paused:
                self._clock += (now - last) * float(self.speed.value)
                if self._clock > self.t[-1]:
                    if not self.loop:
                        self._clock = self.t[-1]
                        self._draw()
                        return
                    self._clock = self.t[0]
                self._draw()
            last = now
