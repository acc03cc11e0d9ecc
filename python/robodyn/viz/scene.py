"""What robodyn.viz draws of a robot: its visuals, the frames they hang on, and its mass model.

``scene = Scene.from_robot(robot)`` collects:

- ``scene.bodies``: the frames the scene places, robot frame names: the robot's bodies, then the
  other frames that carry visuals, then the end effector; ``scene.poses(q)`` gives their world
  placements, (nbodies, 4, 4) for q (N,) and (T, nbodies, 4, 4) for q (T, N), from
  Robot.frame_placement.
- ``scene.visuals``: a list of :class:`Visual` (body, kind, mesh, color, stand_in), each mesh a
  trimesh.Trimesh in its body's frame (the URDF <origin> and mesh scale applied). A robot loaded
  from URDF (Robot.urdf_source) is drawn with its <visual> elements: meshes (STL, DAE, OBJ, ...
  through trimesh; a DAE's own colours become face colours), boxes, cylinders, spheres and
  <material> colours (named materials included). A mesh that cannot be found or read gives a
  RuntimeWarning and a stand-in, a capsule along its link (stand_in=True). Robots without URDF
  visuals (built-in, DH, URDF without <visual>) are drawn as capsules between joint origins with
  a cylinder on each revolute joint axis (a box along each prismatic one), from Robot.to_urdf.
- ``scene.inertia_ellipsoids()``: one :class:`Ellipsoid` per robot body: mass, centre of mass,
  principal axes and the semi-axes of the uniform solid ellipsoid with the body's principal
  moments about its CoM (I_1 = m (b^2 + c^2) / 5, ...), from Robot.inertial_parameters; a body
  whose inertia is not physical (not positive semi-definite, or violating the triangle inequality
  beyond 1e-12 of its largest moment, as the URDF loader's ModelWarning) has physical=False and no
  semi-axes.
- ``scene.length``: the robot's size (m), for the sizes of markers.

File names resolve as robodyn.viz._urdf says (``package://`` through ROS_PACKAGE_PATH, the URDF's
folder and parents, example-robot-data); names that leave their package raise ValueError.
"""

from __future__ import annotations

import functools
import os
import warnings
from pathlib import Path
from typing import Any, NamedTuple, Optional

import numpy as np
import trimesh

from . import _urdf

JOINT_RGBA = (0.35, 0.45, 0.6, 1.0)
# what a scene reads of a robodyn.Robot, checked by name: robodyn.robot imports robodyn.viz (Robot.view),
# so robodyn.viz does not import it back
_ROBOT_API = ("urdf_source", "frame_names", "body_names", "end_effector", "frame_placement", "to_urdf",
             "inertial_parameters")


class Visual(NamedTuple):
    body: str  # a name of scene.bodies
    kind: str  # "mesh", "box", "cylinder", "sphere" or "capsule"
    mesh: trimesh.Trimesh  # in the body frame
    color: tuple  # RGBA floats in [0, 1]
    stand_in: bool  # True: drawn in place of a mesh that could not be read


class Ellipsoid(NamedTuple):
    body: str  # a robot body (and a name of scene.bodies)
    mass: float
    com: np.ndarray  # (3,) in the body frame
    axes: np.ndarray  # (3, 3): the principal axes (columns) in the body frame
    radii: np.ndarray  # (3,) semi-axes along them; zeros when not physical or massless
    physical: bool


# ---- primitives in a link frame ----

def _segment(a: np.ndarray, b: np.ndarray, radius: float) -> trimesh.Trimesh:
    """A capsule of `radius` from point a to point b."""
    length = float(np.linalg.norm(b - a))
    capsule = trimesh.creation.capsule(height=length, radius=radius, count=[12, 8])
    T = trimesh.geometry.align_vectors([0.0, 0.0, 1.0], (b - a) / length)
    T[:3, 3] = (a + b) / 2
    return capsule.apply_transform(T)


def _joint_marker(kind: str, axis: np.ndarray, radius: float) -> tuple:
    """(kind, mesh): a cylinder on a revolute axis, a box along a prismatic one, at the origin."""
    T = trimesh.geometry.align_vectors([0.0, 0.0, 1.0], axis / np.linalg.norm(axis))
    if kind == "prismatic":
        return "box", trimesh.creation.box(extents=(1.4 * radius, 1.4 * radius, 4 * radius), transform=T)
    return "cylinder", trimesh.creation.cylinder(radius=1.6 * radius, height=3.5 * radius, sections=24, transform=T)


def _geometry_mesh(geometry: _urdf.Geometry) -> trimesh.Trimesh:
    if geometry.kind == "box":
        return trimesh.creation.box(extents=geometry.size)
    if geometry.kind == "cylinder":
        return trimesh.creation.cylinder(radius=geometry.radius, height=geometry.length, sections=32)
    return trimesh.creation.icosphere(subdivisions=2, radius=geometry.radius)


@functools.lru_cache(maxsize=64)
def _read_mesh(path: str, mtime: float) -> trimesh.Trimesh:
    """The file's geometry as one mesh, each part's material colour as its face colours."""
    loaded = trimesh.load(path)
    parts = loaded.dump() if isinstance(loaded, trimesh.Scene) else [loaded]
    meshes = [part for part in parts if isinstance(part, trimesh.Trimesh) and len(part.faces)]
    if not meshes:
        raise ValueError("no triangles in it")
    for mesh in meshes:
        if mesh.visual.kind == "texture":
            _painted(mesh, mesh.visual.material.main_color / 255.0)
    return trimesh.util.concatenate(meshes)


def _mean_rgba(mesh: trimesh.Trimesh) -> Optional[tuple]:
    if mesh.visual.kind != "face" and mesh.visual.kind != "vertex":
        return None
    weights = mesh.area_faces / max(mesh.area, 1e-300)
    rgba = (mesh.visual.face_colors[:, :4] / 255.0).T @ weights
    return tuple(float(c) for c in rgba)


def _painted(mesh: trimesh.Trimesh, rgba: tuple) -> trimesh.Trimesh:
    mesh.visual = trimesh.visual.ColorVisuals(mesh, face_colors=np.round(np.array(rgba) * 255).astype(np.uint8))
    return mesh


# ---- the link graph of a URDF, placed on the robot's frames ----

class _Links:
    """The links of a URDF drawing, each placed on a robot frame through fixed joints."""

    def __init__(self, drawing: _urdf.UrdfDrawing, frames: set) -> None:
        self.drawing = drawing
        self.children: dict = {}
        for joint in drawing.joints:
            self.children.setdefault(joint.parent, []).append(joint)
        self.placement = self._place(frames)

    def _place(self, frames: set) -> dict:
        """{link: (frame, T_frame_link)} for the links that are frames or welded to one."""
        placed = {link: (link, np.eye(4)) for link in self.drawing.links if link in frames}
        fixed = [j for j in self.drawing.joints if j.kind == "fixed"]
        grown = True
        while grown:
            grown = False
            for joint in fixed:
                if joint.parent in placed and joint.child not in placed:
                    frame, T = placed[joint.parent]
                    placed[joint.child] = (frame, T @ joint.origin)
                    grown = True
                elif joint.child in placed and joint.parent not in placed:
                    frame, T = placed[joint.child]
                    placed[joint.parent] = (frame, T @ np.linalg.inv(joint.origin))
                    grown = True
        return placed

    def segments(self, link: str, com: Optional[np.ndarray]) -> list:
        """The points, in the link frame, its capsules join its origin to: its child joints'
        origins, else its centre of mass."""
        ends = [joint.origin[:3, 3] for joint in self.children.get(link, [])]
        return ends if ends else ([] if com is None else [com])


# ---- the scene ----

class Scene:
    """The visuals, frames and mass model of a robot (see the module docstring)."""

    def __init__(self, robot: Any, bodies: list, visuals: list, length: float) -> None:
        self.robot = robot
        self.bodies = bodies
        self.visuals = visuals
        self.length = length
        self._index = {name: i for i, name in enumerate(bodies)}

    def index(self, body: str) -> int:
        """The position of `body` in scene.bodies (and in poses' second-to-last axis)."""
        return self._index[body]

    @classmethod
    def from_robot(cls, robot: Any) -> Scene:
        """The scene of a robodyn.Robot: its URDF visuals, or capsules and joint cylinders."""
        if not all(hasattr(robot, name) for name in _ROBOT_API):
            raise TypeError(f"robodyn.viz draws a robodyn.Robot, got {type(robot).__name__} (an ElasticJointRobot: "
                            "its .rigid; a ClosedChainRobot: its .tree with tree coordinates)")
        source = robot.urdf_source
        own = None if source is None else _urdf.parse(Path(source).read_text(encoding="utf-8")
                                                       if isinstance(source, Path) else source)
        exported = own if own is not None and own.visuals else _exported_drawing(robot)
        links = _Links(exported, set(robot.frame_names))
        length = _size(robot)
        radius = 0.03 * length
        coms = _coms(robot)
        if own is not None and own.visuals:
            urdf_dir = source.parent if isinstance(source, Path) else None
            visuals = _urdf_visuals(own, _Links(own, set(robot.frame_names)), urdf_dir, coms, radius)
        else:
            visuals = _capsules(links, robot, coms, radius)
        on = {visual.body for visual in visuals}
        bodies = list(robot.body_names)
        bodies += [f for f in robot.frame_names if f in on and f not in bodies]
        if robot.end_effector not in bodies:
            bodies.append(robot.end_effector)
        return cls(robot, bodies, visuals, length)

    def poses(self, q: Any) -> np.ndarray:
        """World placements of scene.bodies: (nbodies, 4, 4) for q (N,), (T, nbodies, 4, 4) for q (T, N)."""
        q = np.asarray(q, dtype=float)
        if q.ndim == 1:
            return np.stack([self.robot.frame_placement(q, body) for body in self.bodies])
        return np.stack([self.robot.frame_placement(q, body) for body in self.bodies], axis=1)

    def inertia_ellipsoids(self) -> list:
        """One Ellipsoid per robot body (robot.body_names order)."""
        parameters = np.asarray(self.robot.inertial_parameters()).reshape(-1, 10)
        return [_ellipsoid(body, p) for body, p in zip(self.robot.body_names, parameters)]


def _exported_drawing(robot: Any) -> _urdf.UrdfDrawing:
    """The links and joints of robot.to_urdf(); what URDF cannot hold does not matter here."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _urdf.parse(robot.to_urdf())


def _coms(robot: Any) -> dict:
    """{body: centre of mass (3,) in its frame} of the bodies with mass."""
    parameters = np.asarray(robot.inertial_parameters()).reshape(-1, 10)
    return {body: p[1:4] / p[0] for body, p in zip(robot.body_names, parameters) if p[0] > 0}


def _size(robot: Any) -> float:
    """The largest distance of a frame origin from the base at the neutral q, at least 0.1 m."""
    q0 = robot.neutral()
    reach = [np.linalg.norm(robot.frame_placement(q0, frame)[:3, 3]) for frame in robot.frame_names]
    return max(0.1, float(max(reach, default=0.0)))


def _capsules(links: _Links, robot: Any, coms: dict, radius: float) -> list:
    """Capsules from each link's origin to its children's, and a marker on each moving joint."""
    visuals = []
    for link, (frame, T) in links.placement.items():
        com = coms.get(link) if link == frame else None
        for end in links.segments(link, com):
            if np.linalg.norm(end) > radius:
                mesh = _segment(np.zeros(3), np.asarray(end, dtype=float), radius).apply_transform(T)
                visuals.append(Visual(frame, "capsule", mesh, _urdf.DEFAULT_RGBA, False))
    for joint in links.drawing.joints:
        if joint.kind != "fixed" and joint.child in links.placement:
            frame, T = links.placement[joint.child]
            kind, mesh = _joint_marker(joint.kind, joint.axis, radius)
            visuals.append(Visual(frame, kind, mesh.apply_transform(T), JOINT_RGBA, False))
    return visuals


def _stand_in(links: _Links, link: str, frame: str, T: np.ndarray, coms: dict, radius: float) -> list:
    """Capsules along `link` (to its children, else to its CoM), placed by T on `frame`."""
    ends = links.segments(link, coms.get(link) if link == frame else None)
    ends = [end for end in ends if np.linalg.norm(end) > radius] or [np.array([0.0, 0.0, 2 * radius])]
    return [Visual(frame, "capsule", _segment(np.zeros(3), np.asarray(end, dtype=float), radius).apply_transform(T),
                   _urdf.DEFAULT_RGBA, True) for end in ends]


def _urdf_visuals(drawing: _urdf.UrdfDrawing, links: _Links, urdf_dir: Optional[Path], coms: dict,
                  radius: float) -> list:
    """The URDF's <visual> elements on the robot's frames; stand-ins for meshes that fail."""
    visuals = []
    for visual in drawing.visuals:
        if visual.link not in links.placement:
            continue  # a link the robot does not hold (outside root/tip)
        frame, T = links.placement[visual.link]
        geometry = visual.geometry
        if geometry.kind != "mesh":
            mesh = _geometry_mesh(geometry).apply_transform(T @ visual.origin)
            visuals.append(Visual(frame, geometry.kind, mesh, visual.rgba or _urdf.DEFAULT_RGBA, False))
            continue
        mesh, problem = _mesh(geometry, urdf_dir)
        if mesh is None:
            warnings.warn(f"robodyn.viz: mesh {geometry.filename!r} of link {visual.link!r} {problem}; "
                          "drawn as a capsule along the link", RuntimeWarning, stacklevel=4)
            visuals += _stand_in(links, visual.link, frame, T, coms, radius)
            continue
        mesh.apply_scale(geometry.scale).apply_transform(T @ visual.origin)
        if visual.rgba is not None:
            mesh = _painted(mesh, visual.rgba)
        visuals.append(Visual(frame, "mesh", mesh, visual.rgba or _mean_rgba(mesh) or _urdf.DEFAULT_RGBA, False))
    return visuals


def _mesh(geometry: _urdf.Geometry, urdf_dir: Optional[Path]) -> tuple:
    """(a copy of the mesh, None) or (None, what went wrong)."""
    path = _urdf.resolve(geometry.filename, urdf_dir)
    if path is None:
        return None, "was not found"
    try:
        return _read_mesh(str(path), os.path.getmtime(path)).copy(), None
    except Exception as error:  # trimesh raises what its readers raise
        return None, f"could not be read ({type(error).__name__}: {error})"


def _ellipsoid(body: str, p: np.ndarray) -> Ellipsoid:
    """The uniform ellipsoid of body's 10 inertial parameters [m, m c, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz]
    (inertia about the body origin), moved to the CoM by the parallel-axis theorem."""
    m = float(p[0])
    c = p[1:4] / m if m > 0 else np.zeros(3)
    I_o = np.array([[p[4], p[5], p[6]], [p[5], p[7], p[8]], [p[6], p[8], p[9]]])
    I_c = I_o - m * (c @ c * np.eye(3) - np.outer(c, c))
    moments, axes = np.linalg.eigh(I_c)
    tol = 1e-12 * max(abs(moments).max(), 1e-300)
    physical = bool(moments[0] >= -tol and moments[0] + moments[1] >= moments[2] - tol)
    if not physical or m <= 0:
        return Ellipsoid(body, m, c, axes, np.zeros(3), physical)
    # I_i = m (r_j^2 + r_k^2) / 5  =>  r_i^2 = 5 (I_j + I_k - I_i) / (2 m)
    squares = 5.0 * (moments.sum() - 2.0 * moments) / (2.0 * m)
    return Ellipsoid(body, m, c, axes, np.sqrt(np.maximum(squares, 0.0)), True)
