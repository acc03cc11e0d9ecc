"""The robot: a kinematic tree, its motors and joint friction, and the dynamic model

    (M(q) + B_m) qdd + c(q, qd) + g(q) + tau_f(qd) = tau

evaluated by the C++ core (docs/math.md §1-2). B_m is the motors' reflected rotor inertia, tau_f the
joint friction; both are zero until set_motors / set_transmission / set_friction configure them.
Every evaluation takes one sample, q of shape (N,), or a batch, q of shape (T, N) with one sample
per row, evaluated in one C++ call with the GIL released.
"""

from __future__ import annotations

import os
import warnings as _warnings
from pathlib import Path
from typing import Any, Callable, NamedTuple, Optional, Sequence

import numpy as np

from . import _core, _mjcf, _multi_dof, _wrenches
from . import parallel as _parallel
from . import task_space as _task_space
from ._arrays import finite_vector, per_joint, real_array, samples
from ._motors import gear_ratios, rotor_bodies
from ._names import unknown
from ._system import System
from .closed_chain import ClosedChainRobot
from .errors import ModelWarning

_JOINT_TYPES = {"revolute": _core.JointType.Revolute, "prismatic": _core.JointType.Prismatic,
                "floating": _core.JointType.FreeFlyer, "spherical": _core.JointType.Spherical,
                "planar": _core.JointType.Planar}
_ONE_DOF_TYPES = {"revolute": _core.JointType.Revolute, "prismatic": _core.JointType.Prismatic}
_DH_CONVENTIONS = {"standard": _core.DHConvention.Standard, "modified": _core.DHConvention.Modified}
_LIMIT_DEFAULTS = {"lower": -np.inf, "upper": np.inf, "velocity": np.inf, "effort": np.inf}
_DH_KEYS = {"a", "alpha", "d", "theta", "type", "mass", "com", "inertia", "limits"}
_FRICTION_KINDS = {"static": _core.FrictionKind.Static, "lugre": _core.FrictionKind.LuGre}
_FORWARD_METHODS = ("auto", "aba", "cholesky")
_FRICTION_COLUMNS = ("viscous", "coulomb", "offset")  # the regressor's friction blocks, in their order


class Limits(NamedTuple):
    """Joint limits, each (N,); inf where unknown."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


class MotorSide(NamedTuple):
    """The inertia each motor sees, I_m,i + (Gamma^-T M(q) Gamma^-1)_ii (I_m,i + m_ii(q) / n_r,i^2
    for plain gears, docs/math.md §2), and its range over a box of configurations (an estimate)."""

    inertia: Optional[np.ndarray]    # (N,) at q, (T, N) for a batch; None when no q was given
    minimum: Optional[np.ndarray]    # (N,) smallest value found for each motor (None: no search)
    maximum: Optional[np.ndarray]    # (N,) largest value found for each motor
    q_minimum: Optional[np.ndarray]  # (N, N): row i, the configuration of motor i's minimum
    q_maximum: Optional[np.ndarray]  # (N, N): row i, the configuration of motor i's maximum


class Friction(NamedTuple):
    """Friction parameters per joint, each (N,), as set_friction takes them (model: "static" | "lugre")."""

    viscous: np.ndarray
    coulomb: np.ndarray
    coulomb_negative: np.ndarray
    breakaway: np.ndarray
    stribeck_velocity: np.ndarray
    stribeck_exponent: np.ndarray
    smoothing: np.ndarray
    model: list
    sigma0: np.ndarray
    sigma1: np.ndarray


class StictionResult(NamedTuple):
    """Forward dynamics with stiction: (N,) each, or (T, N) for a batch."""

    qdd: np.ndarray       # joint accelerations, 0 where stuck
    friction: np.ndarray  # the friction torque acting, the holding torque where stuck
    stuck: np.ndarray     # bool, True where the joint is held by stiction


class LinearizationTerms(NamedTuple):
    """De Luca's matrices of the model linearized along (q_d, qd_d, qdd_d) (docs/math.md §4),
    M dqdd + C2 dqd + D dq = du: (N, N) each, or (T, N, N) for a batch."""

    M: np.ndarray   # M(q_d) + B_m
    G: np.ndarray   # dg/dq at q_d
    C1: np.ndarray  # dc/dq at (q_d, qd_d)
    C2: np.ndarray  # dtau/dqd: dc/dqd, plus the friction slopes when friction is set
    D: np.ndarray   # dtau/dq = G + C1 + d(M qdd_d)/dq


def _transform(origin: Any) -> Any:
    """A 4x4 homogeneous transform (None: identity)."""
    return np.eye(4) if origin is None else origin


def _joint_limits(limits: Optional[dict], where: str) -> _core.JointLimits:
    values = dict(limits or {})
    unknown = set(values) - set(_LIMIT_DEFAULTS)
    if unknown:
        raise ValueError(f"{where}: unknown limit keys {sorted(unknown)}, expected some of {list(_LIMIT_DEFAULTS)}")
    return _core.JointLimits(**{key: values.get(key, default) for key, default in _LIMIT_DEFAULTS.items()})


def _inertia(mass: float, com: Any, inertia: Any) -> _core.BodyInertia:
    return _core.BodyInertia(mass, com, np.zeros((3, 3)) if inertia is None else inertia)


def _joint_type(joint: str, where: str, types: dict = _JOINT_TYPES) -> _core.JointType:
    try:
        return types[joint]
    except KeyError:
        raise ValueError(f"{where}: joint type {joint!r} is not one of {list(types)}") from None


def _dh_row(row: dict, i: int) -> _core.DHRow:
    where = f"DH row {i + 1}"
    unknown = set(row) - _DH_KEYS
    if unknown:
        raise ValueError(f"{where}: unknown keys {sorted(unknown)}, expected some of {sorted(_DH_KEYS)}")
    return _core.DHRow(
        row.get("a", 0.0), row.get("alpha", 0.0), row.get("d", 0.0), row.get("theta", 0.0),
        _joint_type(row.get("type", "revolute"), where, _ONE_DOF_TYPES),
        _inertia(row.get("mass", 0.0), row.get("com", (0.0, 0.0, 0.0)), row.get("inertia")),
        _joint_limits(row.get("limits"), where),
    )


def _urdf_source(source: Optional[str | os.PathLike]) -> Optional[str | Path]:
    """What Robot.urdf_source holds: XML text as given, a file name as the file's absolute Path, or None."""
    if source is None or isinstance(source, str) and source.lstrip().startswith("<"):
        return source
    if not isinstance(source, (str, os.PathLike)):
        raise TypeError(f"urdf_source: expected a URDF file name, its XML text or None, got {type(source).__name__}")
    path = Path(os.fspath(source)).resolve()
    if not path.is_file():
        raise ValueError(f"urdf_source: no such URDF file {str(path)!r}")
    return path


def _regressor_columns(friction: Any, motors: Any) -> _core.RegressorColumns:
    """The regressor's columns after the bodies': `friction` names from _FRICTION_COLUMNS (a
    sequence or a comma-separated string; any order), `motors` True or False."""
    names = [name.strip() for name in friction.split(",") if name.strip()] if isinstance(friction, str) else friction
    if not isinstance(names, (list, tuple)):
        raise ValueError(f"friction must be a tuple of names from {list(_FRICTION_COLUMNS)} or a comma-separated "
                         f"string, got {friction!r}")
    for name in names:
        if not isinstance(name, str):
            raise ValueError(f"friction: {name!r} is not a name; friction columns: {', '.join(_FRICTION_COLUMNS)}")
        if name not in _FRICTION_COLUMNS:
            raise ValueError(f"friction: {unknown('friction column', name, _FRICTION_COLUMNS)}")
    if not isinstance(motors, (bool, np.bool_)):
        raise ValueError(f"motors must be True or False, got {motors!r}")
    return _core.RegressorColumns(*(column in names for column in _FRICTION_COLUMNS), bool(motors))


def _search_samples(lower: np.ndarray, upper: np.ndarray, samples: int, seed: int) -> np.ndarray:
    """`samples` seeded uniform configurations in the box, its centre among them."""
    rng = np.random.default_rng(seed)
    Q = lower + (upper - lower) * rng.random((max(int(samples), 1), lower.size))
    Q[0] = 0.5 * (lower + upper)
    return Q


def _refine(f: Callable, q0: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> tuple:
    """A local minimum of f (value and gradient) from q0 within the box: (q, f(q))."""
    from scipy.optimize import minimize

    result = minimize(f, q0, jac=True, method="L-BFGS-B", bounds=list(zip(lower, upper)))
    return result.x, float(result.fun)


class Robot(System):
    """A robot: a tree of bodies moved by revolute and prismatic joints, and by free-flyer
    ("floating"), spherical and planar joints (a floating base, a ball joint).

    Build it empty and add bodies, or load it with from_urdf / from_dh. N = dof = nv is the number
    of velocity coordinates; qd, qdd, tau are (N,) for one sample or (T, N) for a batch, and q is
    (nq,) or (T, nq), nq = N plus one per multi-dof joint (a quaternion or a planar (cos, sin);
    neutral, integrate, difference, normalize and random_configuration work in that space). Batches may
    run in several threads at once; adding bodies while another thread evaluates is not allowed.
    Every method that takes a batch takes `threads`: the C++ threads of that batch (None: the
    default of robodyn.set_num_threads, see robodyn.parallel); the results do not depend on it.
    Robots pickle (the model travels, the workspace is rebuilt), for multiprocessing or Dask.
    """

    _Workspace = _core.Data
    _urdf_source: Optional[str | Path] = None

    def __init__(self, gravity: Sequence[float] = (0.0, 0.0, -9.81), base: str = "base") -> None:
        """An empty tree with fixed base frame `base` and gravity (3,) in the base frame."""
        model = _core.Model(base)
        model.gravity = gravity
        super().__init__(model)

    @classmethod
    def from_model(cls, model: _core.Model) -> Robot:
        """The robot of a C++ model (robodyn._core.Model, e.g. from robodyn._core.tree_model or
        with_rotor_bodies), which it then owns: the model is not copied."""
        robot = cls.__new__(cls)
        System.__init__(robot, model)
        return robot

    @property
    def model(self) -> _core.Model:
        """The C++ model the robot evaluates, for robodyn._core's functions and for what Robot does
        not wrap (frame_bodies, parents, is_tree, ...). Read it; change the robot through its
        methods (add_body, set_motors, ...), which rebuild the workspace."""
        return self._model

    @property
    def urdf_source(self) -> Optional[str | Path]:
        """The URDF that from_urdf read: the file's absolute Path, or the XML text (str); None for
        a robot built otherwise. robodyn.viz reads its <visual> elements (the dynamics never do).
        Set it (a file name, XML text or None) to draw a robot built otherwise with a URDF's visuals."""
        return self._urdf_source

    @urdf_source.setter
    def urdf_source(self, source: Optional[str | os.PathLike]) -> None:
        self._urdf_source = _urdf_source(source)

    @property
    def name(self) -> str:
        """The robot's name: the URDF <robot name>, the built-in model's name, or ""."""
        return self._model.name

    @name.setter
    def name(self, value: str) -> None:
        self._model.name = str(value)

    # ---- building ----

    def add_body(self, name: str, parent: str = "base", joint: str = "revolute", axis: Sequence[float] = (0, 0, 1),
                 origin: Any = None, mass: float = 0.0, com: Sequence[float] = (0, 0, 0), inertia: Any = None,
                 joint_name: Optional[str] = None, limits: Optional[dict] = None, body_origin: Any = None) -> None:
        """Adds body `name` carried by frame `parent` through a "revolute", "prismatic", "floating"
        (free-flyer), "spherical", "planar" or "fixed" joint (docs/math.md, "Multi-dof joints").

        origin: 4x4 placement of the joint frame in the parent frame; axis (3,): the joint axis in
        the joint frame; body_origin: 4x4 placement of the body frame in the moving joint frame;
        mass, com (3,) and inertia (3, 3) about the CoM, in the body frame; limits: a dict with any
        of lower, upper, velocity, effort. A fixed body is merged into the body that carries it.
        """
        body_inertia = _inertia(mass, com, inertia)
        if joint == "fixed":
            if body_origin is not None:
                origin = np.asarray(_transform(origin), dtype=float) @ np.asarray(body_origin, dtype=float)
            self._model.add_fixed_body(name, parent, _transform(origin), body_inertia)
        else:
            joint_name = name + "_joint" if joint_name is None else joint_name
            where = f"joint '{joint_name}'"
            self._model.add_body(name, parent, joint_name, _joint_type(joint, where), axis, _transform(origin),
                                 body_inertia, _joint_limits(limits, where), _transform(body_origin))
        self._data = None

    def add_frame(self, name: str, parent: str, origin: Any = None) -> None:
        """Adds a massless frame `name` placed by the 4x4 `origin` in frame `parent`."""
        self._model.add_frame(name, parent, _transform(origin))
        self._data = None

    @classmethod
    def from_urdf(cls, path_or_xml: str | os.PathLike, root: Optional[str] = None, tip: Optional[str] = None,
                  locked_joints: Sequence[str] = (), gravity: Sequence[float] = (0.0, 0.0, -9.81),
                  friction: bool = True, loops: Optional[Sequence] = None,
                  actuated: Optional[Sequence] = None, strict: bool = False, mimic: bool = True,
                  floating_base: bool = False) -> Any:
        """Loads a URDF file, or URDF XML text (a str starting with "<").

        root/tip extract the chain between two links; locked_joints are welded at position 0
        (a floating or planar joint at the identity); fixed joints are merged.
        floating_base=True moves the root link (the URDF's, or `root`) by a free-flyer named
        "root_joint" in the world frame "universe", as Pinocchio's
        buildModelFromUrdf(path, JointModelFreeFlyer()): q = [position; quaternion (x, y, z, w);
        joints], nq = nv + 1 (robodyn.Robot.nq, nv). A floating joint of the file is a free-flyer
        too; a planar joint moves in the plane normal to its <axis> (URDF's meaning; Pinocchio
        takes the joint frame's x-y plane whatever the axis, the same for axis "0 0 1"),
        q = [x, y, cos, sin] in the joint frame turned so that its z axis is the <axis>. Their
        coordinates are unbounded and have no friction. With `friction`, each other joint's
        <dynamics damping="" friction=""> becomes viscous and Coulomb friction.
        mimic: a <mimic joint= multiplier= offset=> joint follows its master through the
        coordinate map (q_tree = T q + q0), so dof counts the independent joints; chains of mimics
        resolve, and a master that is locked or outside root/tip fixes its followers at
        multiplier * 0 + offset (a locked follower is welded at 0). mimic=False keeps every
        joint independent; a robot with a floating base, floating or planar joints and mimic joints
        needs it for now (ValueError otherwise).
        Inertias load as written: each rigid body (a link and the links welded to it) that is not
        physically consistent gives one robodyn.ModelWarning naming its links and the violation
        (round-off, below 1e-12 of the largest principal moment, is none); strict=True refuses
        every such <inertial> instead. NaN, infinite values and negative masses always raise.
        The default end effector is a leaf link named like a tool (tcp, tool0, ee, tool, hand,
        gripper), else the leaf most joints away from the root (docs/architecture.md).
        loops: closes the URDF tree into a closed chain, [(frame_a, frame_b[, directions]), ...],
        with the `actuated` coordinates (default: the joints on the base): returns a
        robodyn.closed_chain.ClosedChainRobot instead of a Robot.
        """
        options = (root or "", tip or "", list(locked_joints), gravity, friction, strict, mimic, floating_base)
        if isinstance(path_or_xml, str) and path_or_xml.lstrip().startswith("<"):
            model, warnings = _core.urdf_load_string(path_or_xml, *options)
            source = path_or_xml
        else:
            model, warnings = _core.urdf_load(os.fspath(path_or_xml), *options)
            source = Path(os.fspath(path_or_xml)).resolve()
        for _kind, message, *_ in warnings:
            _warnings.warn(f"URDF {message}; loaded as written (from_urdf(..., strict=True) refuses it; "
                           "warnings.simplefilter('ignore', robodyn.ModelWarning) silences this)", ModelWarning,
                           stacklevel=2)
        robot = cls.from_model(model)
        robot.urdf_source = source
        if loops is None:
            if actuated is not None:
                raise ValueError("from_urdf: actuated needs loops (a closed chain)")
            return robot
        return ClosedChainRobot(robot, loops, actuated)

    @classmethod
    def from_mjcf(cls, path_or_xml: str | os.PathLike, gravity: Optional[Sequence[float]] = None,
                  friction: bool = True, strict: bool = False) -> Robot:
        """Loads an MJCF file, or MJCF text (a str starting with "<"), through MuJoCo's compiler
        (the `mujoco` package: pip install "robodyn[mujoco]"); robodyn.mjcf says how it maps.

        Hinge and slide joints become revolute and prismatic joints, ball joints spherical and
        free joints floating (free-flyer) ones, in MuJoCo's order: q and qd have MuJoCo's qpos and
        qvel layout, one block per joint, and equal them for hinge and slide joints. A ball's or
        free joint's block differs: robodyn's quaternions are (x, y, z, w), MuJoCo's (w, x, y, z),
        and robodyn's free-flyer velocity is [v; omega] in body axes where MuJoCo's qvel has the
        linear velocity in world axes (and qacc its rate, qfrc the force in world axes).
        from_mujoco_state, to_mujoco_state, from_mujoco_acceleration, to_mujoco_acceleration,
        from_mujoco_force and to_mujoco_force convert. A ball joint's range is ignored (robodyn's
        spherical joints are unbounded) with a robodyn.ModelWarning. gravity: None takes the
        model's. With `friction`, damping becomes viscous and frictionloss Coulomb friction.
        Armature becomes the motors' B_m, motor actuators on hinge and slide joints give gear
        ratios and effort limits. What robodyn does not model (other actuators, a free joint's
        armature, springs, tendons, ...) gives a robodyn.ModelWarning each; `strict=True` refuses
        it with a ValueError instead.
        """
        return _mjcf.load(cls, path_or_xml, gravity, friction, strict)

    # ---- MuJoCo's coordinates ----

    def from_mujoco_state(self, qpos: Any, qvel: Any) -> tuple:
        """(q, qd) of MuJoCo's (qpos, qvel), rows (nq,)/(nv,) or (T, nq)/(T, nv), for a robot whose
        joints MuJoCo has (from_mjcf's): quaternions (w, x, y, z) become (x, y, z, w), normalized
        (MuJoCo normalizes them too), and a free joint's linear velocity v_world becomes
        R^T v_world (body axes), R its rotation."""
        return _mjcf.from_mujoco_state(self._model, qpos, qvel)

    def to_mujoco_state(self, q: Any, qd: Any) -> tuple:
        """(qpos, qvel) of (q, qd), the inverse of from_mujoco_state."""
        return _mjcf.to_mujoco_state(self._model, q, qd)

    def from_mujoco_acceleration(self, qpos: Any, qvel: Any, qacc: Any) -> np.ndarray:
        """qdd of MuJoCo's qacc at (qpos, qvel): a free joint's linear part a_world = d/dt v_world
        becomes d/dt v_b = R^T a_world - omega x v_b (docs/architecture.md, "MJCF: choices")."""
        return _mjcf.from_mujoco_acceleration(self._model, qpos, qvel, qacc)

    def to_mujoco_acceleration(self, q: Any, qd: Any, qdd: Any) -> np.ndarray:
        """qacc of qdd at (q, qd), the inverse of from_mujoco_acceleration: a_world = R (d/dt v_b + omega x v_b)."""
        return _mjcf.to_mujoco_acceleration(self._model, q, qd, qdd)

    def from_mujoco_force(self, qpos: Any, qfrc: Any) -> np.ndarray:
        """tau of a MuJoCo generalized force (qfrc_applied, qfrc_inverse, ...) at qpos: a free
        joint's force in world axes f becomes R^T f, so that tau . qd = qfrc . qvel. MuJoCo's
        qfrc_bias is not robodyn's nonlinear_effects where a free joint moves: that is
        from_mujoco_force(qpos, qfrc_bias + M qacc_0) with qacc_0 = to_mujoco_acceleration(q, qd, 0)."""
        return _mjcf.from_mujoco_force(self._model, qpos, qfrc)

    def to_mujoco_force(self, q: Any, tau: Any) -> np.ndarray:
        """qfrc of tau at q, the inverse of from_mujoco_force (e.g. for MuJoCo's qfrc_applied)."""
        return _mjcf.to_mujoco_force(self._model, q, tau)

    @classmethod
    def from_dh(cls, rows: Sequence[dict], convention: str = "standard",
                gravity: Sequence[float] = (0.0, 0.0, -9.81)) -> Robot:
        """A serial chain from Denavit-Hartenberg rows (dicts).

        Keys: a, alpha, d, theta (offsets, default 0), type ("revolute" | "prismatic"), mass,
        com (3,), inertia (3, 3) about the CoM in the DH frame of the link, limits (dict).
        convention: "standard" (A_i = Rz Tz Tx Rx, frame i at the far end of link i) or
        "modified" (Craig: A_i = Rx Tx Rz Tz). Bodies link1..linkN, joints joint1..jointN.
        """
        if convention not in _DH_CONVENTIONS:
            raise ValueError(f"DH convention {convention!r} is not one of {list(_DH_CONVENTIONS)}")
        dh_rows = [_dh_row(row, i) for i, row in enumerate(rows)]
        return cls.from_model(_core.dh_build(dh_rows, _DH_CONVENTIONS[convention], gravity))

    def to_urdf(self, path: Optional[str | os.PathLike] = None) -> str:
        """The robot as URDF text, also written to the file `path` when given.

        Robot.from_urdf(text, gravity=robot.gravity) reads back the same dynamics: bodies with
        their inertias (fixed links merged), frames, joints with limits, viscous and Coulomb
        friction as <dynamics damping friction>, and coordinate maps of <mimic> form. What URDF
        cannot hold (gravity other than (0, 0, -9.81), motors, LuGre, Stribeck, asymmetric or
        smoothed friction, other coordinate maps, infinite position limits of revolute and
        prismatic joints) is listed in one robodyn.ModelWarning. A body whose frame lies off its
        revolute joint's axis (DH frames) hangs on an added massless link "<body>_axis" that the
        joint moves (docs/architecture.md, "URDF export").
        """
        text, lost = _core.urdf_to_string(self._model)
        if lost:
            items = "\n".join(f"  - {item}" for item in lost)
            _warnings.warn(f"URDF export of {self.name or 'the robot'!r}: URDF cannot hold\n{items}", ModelWarning,
                           stacklevel=2)
        if path is not None:
            with open(path, "w", encoding="utf-8") as file:
                file.write(text)
        return text

    # ---- description ----

    @property
    def dof(self) -> int:
        """N, the number of joint coordinates: the size of velocities, nv."""
        return self._model.dof

    @property
    def nv(self) -> int:
        """The size of velocities, accelerations and torques (= dof)."""
        return self._model.nv

    @property
    def nq(self) -> int:
        """The size of the configuration q: nv plus one per free-flyer, spherical and planar joint
        (docs/math.md, "Multi-dof joints")."""
        return self._model.nq

    @property
    def multi_dof_joints(self) -> list[str]:
        """The names of the free-flyer, spherical and planar joints, in tree order (empty for a
        robot of revolute and prismatic joints only)."""
        return list(self._model.multi_dof_names)

    # ---- the configuration space (docs/math.md, "Multi-dof joints") ----
    # q has nq entries, velocities nv; on revolute and prismatic joints q (+) v = q + v

    def _configurations(self, q: Any, name: str) -> tuple:
        """q as (T, nq) rows and whether it was one sample (nq,); ValueError naming `name` otherwise."""
        x = real_array(q, name)
        if x.ndim not in (1, 2) or x.shape[-1] != self.nq:
            given = " (a velocity of size nv was given)" if x.ndim and x.shape[-1] == self.nv != self.nq else ""
            raise ValueError(f"{name} has shape {x.shape}, expected ({self.nq},) or (T, {self.nq}): nq = "
                             f"{self.nq}{given}")
        return np.atleast_2d(x), x.ndim == 1

    def _velocities(self, v: Any, name: str, rows: int, single: bool) -> np.ndarray:
        """v as (rows, nv), the shape of the configurations it goes with; ValueError naming `name` otherwise."""
        x = real_array(v, name)
        expected = (self.nv,) if single else (rows, self.nv)
        if x.shape != expected:
            raise ValueError(f"{name} has shape {x.shape}, expected {expected}: nv = {self.nv}")
        return np.atleast_2d(x)

    def neutral(self) -> np.ndarray:
        """The neutral configuration (nq,): zero on revolute and prismatic joints, identity
        quaternions (x, y, z, w) = (0, 0, 0, 1), planar (x, y, cos, sin) = (0, 0, 1, 0)."""
        return _core.neutral(self._model)

    def integrate(self, q: Any, v: Any, dt: float = 1.0) -> np.ndarray:
        """q (+) dt v, the configuration reached from q at the constant velocity v after dt
        (Pinocchio's integrate: q + dt v on 1-dof joints, q exp(dt v) on the Lie groups of the
        multi-dof joints, v in the child frame): (nq,) for q (nq,) and v (nv,), (T, nq) for rows."""
        Q, single = self._configurations(q, "q")
        dt = float(dt)
        if not np.isfinite(dt):
            raise ValueError(f"dt must be finite, got {dt}")
        out = _core.integrate(self._model, Q, dt * self._velocities(v, "v", len(Q), single))
        return out[0] if single else out

    def difference(self, q0: Any, q1: Any) -> np.ndarray:
        """q1 (-) q0, the velocity v with q0 (+) v = q1 (Pinocchio's difference, the logarithm on
        the multi-dof joints): (nv,) for one pair (nq,), (T, nv) for rows (T, nq)."""
        Q0, single = self._configurations(q0, "q0")
        Q1, single1 = self._configurations(q1, "q1")
        if Q1.shape != Q0.shape or single1 != single:
            raise ValueError(f"q1 has shape {np.shape(q1)}, expected the shape of q0 {np.shape(q0)}")
        out = _core.difference(self._model, Q0, Q1)
        return out[0] if single else out

    def normalize(self, q: Any) -> np.ndarray:
        """q with unit quaternions and unit planar (cos, sin) pairs, the other entries as given:
        (nq,) or (T, nq). ValueError for a pair or quaternion of norm zero."""
        Q, single = self._configurations(q, "q")
        out = _core.normalize(self._model, Q)
        return out[0] if single else out

    def random_configuration(self, rng: Any = None) -> np.ndarray:
        """A random configuration (nq,); rng: a numpy Generator, a seed, or None (fresh entropy).

        Revolute and prismatic coordinates are uniform within their limits, within +-pi rad or
        +-1 m where a limit is infinite (the finite bound kept). A free-flyer's and a planar
        joint's translation is uniform in the box +-1 m, a planar joint's angle within +-pi, and
        quaternions are uniform on the unit sphere S^3 (normalized Gaussian 4-vectors).
        """
        rng = np.random.default_rng(rng)
        model, limits, types = self._model, self._model.limits, self.joint_types
        q = self.neutral()
        for i, (kind, iq) in enumerate(zip(model.configurations, _multi_dof.configuration_offsets(model))):
            if kind == _core.JointConfiguration.Scalar:
                span = np.pi if types[i] == "revolute" else 1.0
                lo, hi = limits[i].lower, limits[i].upper
                lo = lo if np.isfinite(lo) else (hi - 2.0 * span if np.isfinite(hi) else -span)
                hi = hi if np.isfinite(hi) else lo + 2.0 * span
                q[iq] = rng.uniform(lo, hi)
            elif kind == _core.JointConfiguration.FreeFlyer:
                q[iq:iq + 3] = rng.uniform(-1.0, 1.0, 3)
                q[iq + 3:iq + 7] = _multi_dof.unit(rng, 4)
            elif kind == _core.JointConfiguration.Spherical:
                q[iq:iq + 4] = _multi_dof.unit(rng, 4)
            elif kind == _core.JointConfiguration.Planar:
                theta = rng.uniform(-np.pi, np.pi)
                q[iq:iq + 4] = [*rng.uniform(-1.0, 1.0, 2), np.cos(theta), np.sin(theta)]
        return q

    @property
    def joint_names(self) -> list[str]:
        """The names of the N coordinates: the joint names (a coordinate map may name its own)."""
        return self._model.coordinate_names

    @property
    def body_names(self) -> list[str]:
        return self._model.body_names

    @property
    def frame_names(self) -> list[str]:
        """Every named frame: the base, the bodies, merged fixed links and added frames."""
        return self._model.frame_names

    @property
    def joint_types(self) -> list[str]:
        """"revolute" or "prismatic" for each coordinate (prismatic when it moves a prismatic joint)."""
        types = [t.name.lower() for t in self._model.joint_types]
        if not self._model.has_coordinate_map:
            return types
        T = self._model.coordinate_map
        return ["prismatic" if any(types[k] == "prismatic" for k in np.flatnonzero(T[:, j])) else "revolute"
                for j in range(self.dof)]

    # ---- actuation ----

    _actuated_names: Optional[tuple] = None  # set_actuated's coordinates; None: the default

    @property
    def actuated(self) -> list[int]:
        """The indices in v of the actuated coordinates, increasing: those the inputs u (nu) drive,
        tau = S^T u (S = selection_matrix). Default: every coordinate but the six of each free-flyer
        joint (a floating base has no actuator of its own), so that a fixed-base robot has nu = nv;
        set_actuated chooses others."""
        if self._actuated_names is None:
            return list(_core.default_actuated(self._model))
        return sorted(self._coordinate(name, "actuated") for name in self._actuated_names)

    @property
    def actuated_joints(self) -> list[str]:
        """The names of the actuated coordinates (Robot.actuated)."""
        names = self.joint_names
        return [names[i] for i in self.actuated]

    @property
    def nu(self) -> int:
        """The number of inputs u: of actuated coordinates."""
        return len(self.actuated)

    @property
    def selection_matrix(self) -> np.ndarray:
        """S (nu, nv): the rows of the identity at the actuated coordinates; tau = S^T u."""
        return _core.selection_matrix(self._model, self.actuated)

    def set_actuated(self, joints: Optional[Sequence] = None) -> None:
        """Chooses the actuated coordinates: names or indices of coordinates (Robot.joint_names),
        or names of multi-dof joints (every coordinate of the joint); None restores the default
        (all but the free-flyers'). The controllers of rd.control and rd.simulate's inputs then have
        one entry per actuated coordinate, in increasing order of v."""
        if joints is None:
            self._actuated_names = None
            return
        if isinstance(joints, (str, int, np.integer)):
            raise ValueError(f"joints must be a sequence of coordinate names or indices, got {joints!r}")
        model, names, chosen = self._model, self.joint_names, set()
        multi_dof = dict(zip(model.multi_dof_names, model.multi_dof_first))
        for joint in joints:
            if isinstance(joint, str) and joint in multi_dof and joint not in names:
                last = next((i for i in range(multi_dof[joint] + 1, self.nv)
                             if model.configurations[i] != _core.JointConfiguration.Rigid), self.nv)
                chosen.update(range(multi_dof[joint], last))
            elif isinstance(joint, str) and joint not in names:
                raise ValueError(f"set_actuated: {unknown('coordinate', joint, names + list(multi_dof))}")
            else:
                chosen.add(self._coordinate(joint, "set_actuated"))
        self._actuated_names = tuple(names[i] for i in sorted(chosen))

    # ---- the coordinate map ----

    @property
    def tree_joint_names(self) -> list[str]:
        """The names of the tree's joints, one per body (q_tree), which the coordinate map relates to q."""
        return self._model.joint_names

    def set_coordinate_map(self, T: Any, q0: Any = None, names: Optional[Sequence[str]] = None,
                           limits: Optional[Sequence[dict]] = None) -> None:
        """Relates the robot's N coordinates q to the tree's joint coordinates: q_tree = T q + q0.

        T (tree_dof, N) of full column rank: column j says how q_j moves each tree joint (a mimic
        joint: its multiplier in its master's column; a joint fixed at q0_k: a zero row); q0
        (tree_dof,), default 0. names: the N coordinate names, limits: N dicts of lower, upper,
        velocity, effort. By default a column takes the name and limits of its master, the first
        tree joint it moves by 1 at offset 0 (as the URDF loader names mimic coordinates); a
        column without one is named q1..qN and unlimited. Every algorithm
        then evaluates the mapped model (tau = T^T tau_tree, M = T^T M_tree T, docs/architecture.md);
        motors and friction, which act on q, are cleared. Replaces any earlier map.

        With multi-dof joints the map acts on the velocities (v_tree = T v) and on the 1-dof joints'
        configurations; a multi-dof joint keeps its coordinates (its rows and columns of T unit
        vectors at its own indices, q0 = 0 there), else ValueError (docs/math.md §1.6).
        """
        n = self._model.tree_dof
        T = real_array(T, "T")
        if T.ndim != 2 or T.shape[0] != n:
            raise ValueError(f"coordinate map: T must have shape ({n}, N), one row per tree joint, got {T.shape}")
        q0 = np.zeros(n) if q0 is None else real_array(q0, "q0")
        if q0.shape != (n,):
            raise ValueError(f"coordinate map: q0 must have shape ({n},), one entry per tree joint, got {q0.shape}")
        own = [self._joint_of_column(T, q0, j) for j in range(T.shape[1])]
        if names is None:
            names = [self._model.joint_names[k] if k is not None else f"q{j + 1}" for j, k in enumerate(own)]
        if limits is None:
            joint_limits = [self._model.limits[k] if k is not None else _joint_limits(None, "") for k in own]
        else:
            if len(limits) != T.shape[1]:
                raise ValueError(f"coordinate map: give one limits dict per coordinate ({T.shape[1]}), got {len(limits)}")
            joint_limits = [_joint_limits(lim, f"coordinate '{name}'") for lim, name in zip(limits, names)]
        self._model.set_coordinate_map(T, q0, list(names), joint_limits)
        self._data = None

    @staticmethod
    def _joint_of_column(T: np.ndarray, q0: np.ndarray, j: int) -> Optional[int]:
        """The first tree joint that column j moves by 1 at offset 0 (its master), if there is one."""
        masters = np.flatnonzero((T[:, j] == 1.0) & (q0 == 0.0))
        return int(masters[0]) if masters.size else None

    @property
    def coordinate_map(self) -> tuple:
        """(T, q0) of q_tree = T q + q0: T (tree_dof, N), q0 (tree_dof,); the identity and 0 without a map."""
        if self._model.has_coordinate_map:
            return self._model.coordinate_map, self._model.coordinate_offset
        return np.eye(self._model.tree_dof), np.zeros(self._model.tree_dof)

    @property
    def gravity(self) -> np.ndarray:
        """Gravity (3,) in the base frame."""
        return self._model.gravity

    @gravity.setter
    def gravity(self, g: Sequence[float]) -> None:
        self._model.gravity = g

    @property
    def limits(self) -> Limits:
        """Joint limits: .lower .upper .velocity .effort, each (N,)."""
        limits = self._model.coordinate_limits
        return Limits(*(np.array([getattr(lim, key) for lim in limits], dtype=float) for key in _LIMIT_DEFAULTS))

    @property
    def masses(self) -> np.ndarray:
        """Body masses (nbodies,), fixed links merged into the bodies that carry them."""
        return self._model.masses

    @property
    def total_mass(self) -> float:
        return self._model.total_mass()

    @property
    def end_effector(self) -> str:
        """Name of the default frame of jacobian() and frame_placement()."""
        return self._model.frame_names[self._model.end_effector]

    @end_effector.setter
    def end_effector(self, frame: str) -> None:
        self._model.end_effector = self._model.frame_id(frame)

    def __repr__(self) -> str:
        return f"Robot(name={self.name!r}, dof={self.dof}, end_effector={self.end_effector!r})"

    def view(self, q: Any = None, **options: Any) -> Any:
        """The live viewer of this robot at q (default zeros) in the browser: a robodyn.viz.Viewer
        (the [viz] extra, docs/viz.md), returned at once; options go to it (port, host, verbose)."""
        from .viz import Viewer

        return Viewer(self, q=q, **options)

    def save(self, path: str | os.PathLike) -> None:
        """Writes the model to the file `path` in robodyn's binary model format, which Robot.load
        and C++'s robodyn::load_model read back as the same model, bit for bit."""
        _core.save_model(self._model, os.fspath(path))

    @classmethod
    def load(cls, path: str | os.PathLike) -> Robot:
        """The robot saved in the file `path` by save() or C++'s robodyn::save_model (ValueError
        when the file cannot be read or does not hold a robodyn model)."""
        return cls.from_model(_core.load_model(os.fspath(path)))

    # ---- motors and transmissions (docs/math.md §2) ----

    def with_rotor_bodies(self, rotor_inertia: Any, gear_ratio: Any, rotor_mass: Any = 0.0,
                          rotor_transverse_inertia: Any = None) -> Robot:
        """A new Robot whose motor rotors are bodies: the exact rotor kinetic energy, gyroscopic
        coupling included, where set_motors keeps only B_m.

        Rotor i is carried by the parent of the body that q_i drives (body i, or on a robot with a
        coordinate map the master joint of q_i; link i-1 or the base), centred at that joint's frame
        on its axis, and turns n_r,i q_i about that axis: spin inertia ``rotor_inertia`` I_m,i
        (before the gear), ``gear_ratio`` n_r,i (non-zero), ``rotor_mass`` and
        ``rotor_transverse_inertia`` about a diameter (default I_m / 2, a thin disc; at least I_m / 2).
        Each is a scalar or (N,). Compared with B_m = diag(I_m n_r^2), the inertia matrix gains the
        coupling I_m,i n_r,i z_i . z_j between rotor i and every joint j before it, and the links the
        rotors' mass and transverse inertia. The robot keeps its N coordinates; its motors, if
        any, are not copied (the rotor bodies replace their B_m), its friction is.
        """
        _multi_dof.refuse(self._model, "with_rotor_bodies", "a rotor turns with one revolute or prismatic coordinate")
        return Robot.from_model(rotor_bodies(self._model, self.joint_names, rotor_inertia, gear_ratio, rotor_mass,
                                             rotor_transverse_inertia, _core.RotorCoordinates.Rigid))

    def set_motors(self, rotor_inertia: Any, gear_ratio: Any = 1.0, joints: Optional[Sequence] = None) -> None:
        """Motors behind reduction gears, one per joint: theta_m = diag(n_r) q, B_m = diag(I_m n_r^2).

        rotor_inertia: I_m > 0 of each rotor about its spin axis; gear_ratio: n_r != 0 (negative
        reverses the motor); each a scalar or (N,). mass_matrix, inverse_dynamics,
        forward_dynamics and the kinetic energy include B_m from then on; tau = n_r tau_m.
        joints: the coordinates that have a motor (names or indices; None: all), for a robot with
        motors on some joints only (as MJCF's motor actuators): one row of diag(n_r) per motor in
        theta_m = Gamma q, and rotor_inertia and gear_ratio per motor. On a spherical or planar
        joint, a motor per coordinate adds I_m n_r^2 to the inertia about (or along) that axis of
        the child frame, as MuJoCo's armature does; a free-flyer's coordinates have none.
        """
        rows = list(range(self.dof)) if joints is None else [self._coordinate(j, "joints") for j in joints]
        free = _multi_dof.coordinates(self._model, kinds=("floating",))
        for i in rows:
            if i in free:
                raise ValueError(f"set_motors: coordinate '{self.joint_names[i]}' belongs to the free-flyer "
                                 f"'{free[i]}', which has no motor; give joints=, the coordinates that have motors")
        n_r = gear_ratios(gear_ratio, [self.joint_names[i] for i in rows])
        Gamma = np.zeros((len(rows), self.dof))
        Gamma[np.arange(len(rows)), rows] = n_r
        self._model.set_motors(per_joint(rotor_inertia, "rotor_inertia", len(rows)), Gamma)
        self._data = None

    def set_transmission(self, Gamma: Any, rotor_inertia: Any = None) -> None:
        """A coupled transmission theta_m = Gamma q (e.g. a wrist differential): Gamma (N, N),
        non-singular; B_m = Gamma^T diag(I_m) Gamma and tau = Gamma^T tau_m.

        rotor_inertia: I_m per motor (scalar or (N,)); None keeps those of set_motors.
        """
        _multi_dof.refuse(self._model, "set_transmission", "Gamma (N, N) puts a motor on every coordinate, and the "
                          "coordinates of a multi-dof joint have none; use set_motors(..., joints=...)")
        G = real_array(Gamma, "Gamma")
        if G.shape != (self.dof, self.dof):
            raise ValueError(f"Gamma has shape {G.shape}, expected ({self.dof}, {self.dof})")
        if rotor_inertia is None and not self._model.has_motors:
            raise ValueError("set_transmission: give rotor_inertia, or call set_motors first")
        I_m = self.rotor_inertia if rotor_inertia is None else per_joint(rotor_inertia, "rotor_inertia", self.dof)
        self._model.set_motors(I_m, G)
        self._data = None

    def _coordinate(self, joint: Any, where: str) -> int:
        """The index of coordinate `joint` (a name or an index)."""
        names = self.joint_names
        if isinstance(joint, str):
            if joint not in names:
                raise ValueError(f"{where}: {unknown('coordinate', joint, names)}")
            return names.index(joint)
        if not (isinstance(joint, (int, np.integer)) and not isinstance(joint, bool) and 0 <= joint < self.dof):
            raise ValueError(f"{where}: {joint!r} is neither a coordinate name nor an index 0..{self.dof - 1}")
        return int(joint)

    @property
    def transmission(self) -> np.ndarray:
        """Gamma (N, N) of theta_m = Gamma q: diag(n_r) for plain gears, the identity without motors."""
        return self._model.Gamma if self._model.has_motors else np.eye(self.dof)

    @property
    def rotor_inertia(self) -> np.ndarray:
        """I_m (N,) per motor; zeros without motors."""
        return self._model.rotor_inertia if self._model.has_motors else np.zeros(self.dof)

    @property
    def reflected_inertia(self) -> np.ndarray:
        """B_m = Gamma^T diag(I_m) Gamma (N, N), the rotor inertia seen by the joints; zeros without motors."""
        return self._model.B_m if self._model.has_motors else np.zeros((self.dof, self.dof))

    def _square_transmission(self, where: str) -> np.ndarray:
        """Gamma, which must have one motor per joint for `where` (an MJCF robot may have fewer)."""
        G = self.transmission
        if G.shape[0] != self.dof:
            raise ValueError(f"{where}: the robot has {G.shape[0]} motors on {self.dof} joints (transmission Gamma "
                             f"{G.shape[0]} x {self.dof}); Gamma^-1 needs one motor per joint")
        return G

    def motor_torque(self, tau: Any) -> np.ndarray:
        """The motor torques tau_m = Gamma^-T tau that give the joint torques tau: (N,) or (T, N)."""
        tau = samples(tau, "tau", self.dof)
        return np.linalg.solve(self._square_transmission("motor_torque").T, tau.T).T

    def joint_torque(self, tau_m: Any) -> np.ndarray:
        """The joint torques tau = Gamma^T tau_m of the motor torques tau_m: (motors,) or (T, motors)."""
        G = self.transmission
        return samples(tau_m, "tau_m", G.shape[0]) @ G

    def _motor_side_inertia(self, Q: np.ndarray) -> np.ndarray:
        """diag(Gamma^-T (M(q) + B_m) Gamma^-1) = I_m + diag(Gamma^-T M(q) Gamma^-1) for each row of Q (T, N)."""
        G_inv = np.linalg.inv(self._square_transmission("motor_side"))
        return np.einsum("ji,tjk,ki->ti", G_inv, self.mass_matrix(Q), G_inv)

    def _search_box(self, lower: Any, upper: Any) -> tuple:
        """The box of motor_side: lower/upper when given, else the joint limits; a revolute joint
        without limits spans a full turn (from its finite limit, or about 0)."""
        lo = self.limits.lower if lower is None else per_joint(lower, "lower", self.dof)
        hi = self.limits.upper if upper is None else per_joint(upper, "upper", self.dof)
        for i, joint in enumerate(self.joint_types):
            if np.isfinite(lo[i]) and np.isfinite(hi[i]):
                continue
            if joint != "revolute":
                raise ValueError(f"motor_side: prismatic joint '{self.joint_names[i]}' has no limits: "
                                 f"give lower and upper")
            if np.isfinite(hi[i]):
                lo[i] = hi[i] - 2.0 * np.pi
            else:
                lo[i] = lo[i] if np.isfinite(lo[i]) else -np.pi
                hi[i] = lo[i] + 2.0 * np.pi
        if np.any(lo > hi):
            raise ValueError(f"motor_side: lower {lo} exceeds upper {hi}")
        return lo, hi

    def _motor_side_objective(self, i: int, scale: float, h: float = 1e-6) -> Callable:
        """q -> (inertia of motor i / scale, its gradient by central differences), one batch call each."""
        n = self.dof
        steps = h * np.vstack([np.zeros(n), np.eye(n), -np.eye(n)])

        def f(q: np.ndarray) -> tuple:
            v = self._motor_side_inertia(q + steps)[:, i] / scale
            return v[0], (v[1:n + 1] - v[n + 1:]) / (2.0 * h)

        return f

    def motor_side(self, q: Any = None, search: bool = True, lower: Any = None, upper: Any = None,
                   samples: int = 1000, seed: int = 0) -> MotorSide:
        """The inertia each motor sees (docs/math.md §2): I_m,i + (Gamma^-T M(q) Gamma^-1)_ii, that is
        I_m,i + m_ii(q) / n_r,i^2 for plain gears, at q ((N,) or (T, N); None: the range only) and,
        when `search`, its minimum and maximum over a box of configurations.

        The range is an estimate from a global search over the box lower..upper ((N,) each;
        default: the joint limits, a revolute joint without limits over a full turn, a prismatic
        one needs limits): `samples` seeded uniform configurations, then a bounded local
        refinement (L-BFGS-B, central-difference gradients) from the best three samples of each
        extreme. A narrow extremum can be missed; more samples search harder.
        """
        _multi_dof.refuse(self._model, "motor_side", "it searches a box of revolute and prismatic coordinates, which "
                          "a quaternion or (cos, sin) pair is not")
        inertia = None
        if q is not None:
            inertia = self._motor_side_inertia(np.atleast_2d(q))
            inertia = inertia[0] if np.ndim(q) == 1 else inertia
        if not search:
            return MotorSide(inertia, None, None, None, None)
        lo, hi = self._search_box(lower, upper)
        Q = _search_samples(lo, hi, samples, seed)
        values = self._motor_side_inertia(Q)
        n = self.dof
        minimum, maximum, q_minimum, q_maximum = np.empty(n), np.empty(n), np.empty((n, n)), np.empty((n, n))
        for i in range(n):
            # the objective scaled to order one, minimised for the minimum, its negative for the maximum
            for scale, extreme, where in ((values[:, i].max(), minimum, q_minimum),
                                          (-values[:, i].max(), maximum, q_maximum)):
                f = self._motor_side_objective(i, scale)
                found = [_refine(f, Q[k], lo, hi) for k in np.argsort(values[:, i] / scale)[:3]]
                where[i], value = min(found, key=lambda result: result[1])
                extreme[i] = scale * value
        return MotorSide(inertia, minimum, maximum, q_minimum, q_maximum)

    # ---- joint friction (docs/math.md §2) ----

    def _friction_models(self, model: Any) -> list:
        """One friction kind name per joint from a name or a sequence of names."""
        names = [model] * self.dof if isinstance(model, str) else list(model)
        if len(names) != self.dof:
            raise ValueError(f"model has {len(names)} entries, expected a name or one per joint ({self.dof})")
        for name in names:
            if name not in _FRICTION_KINDS:
                raise ValueError(f"friction model {name!r} is not one of {list(_FRICTION_KINDS)}")
        return names

    def _one_dof_friction(self, levels: dict, model: Any, kinds: list) -> tuple:
        """The friction `levels` ({name: value}) and `kinds` with zeros and "static" on the
        coordinates of multi-dof joints, where a scalar level does not reach; ValueError for a
        level or a LuGre kind given there (friction acts on revolute and prismatic joints only),
        but for the viscous damping of their coordinates (MuJoCo's damping of a ball or free joint:
        the same on its three rotation axes is a torque -F_V omega, on its translations -F_V v)."""
        multi = _multi_dof.coordinates(self._model)
        if not multi:
            return tuple(levels.values()), kinds
        damped = multi
        out = []
        for name, value in levels.items():
            x = None if value is None else per_joint(value, name, self.dof)
            for i in multi if x is not None else ():
                if name == "viscous" and i in damped and np.ndim(value) != 0:
                    continue
                if x[i] != 0.0 and np.ndim(value) != 0:
                    raise ValueError(f"set_friction: {name}[{i}] = {x[i]} on coordinate '{self.joint_names[i]}' of "
                                     f"the multi-dof joint '{multi[i]}': friction acts on revolute and prismatic "
                                     f"joints only")
                x[i] = 0.0
            out.append(x)
        for i in multi:
            if kinds[i] == "lugre" and not isinstance(model, str):
                raise ValueError(f"set_friction: model[{i}] = 'lugre' on coordinate '{self.joint_names[i]}' of the "
                                 f"multi-dof joint '{multi[i]}': friction acts on revolute and prismatic joints only")
            kinds[i] = "static"
        return tuple(out), kinds

    def set_friction(self, viscous: Any = 0.0, coulomb: Any = 0.0, coulomb_negative: Any = None,
                     breakaway: Any = None, stribeck_velocity: Any = None, stribeck_exponent: Any = 2.0,
                     smoothing: Any = 0.0, model: Any = "static", sigma0: Any = None, sigma1: Any = None) -> None:
        """Friction at every joint, opposing the joint velocity v (docs/math.md §2); each parameter a
        scalar or (N,), every level a magnitude >= 0. It replaces any friction set before (from
        the URDF too); set_friction() sets it to zero.

        model "static": F_V v + (F_C + (F_S - F_C) exp(-|v / v_s|^delta)) s(v), with
            viscous F_V, coulomb F_C for v > 0 and coulomb_negative for v < 0 (default: coulomb),
            breakaway F_S >= F_C (the Stribeck peak and stiction level; None: no Stribeck term),
            stribeck_velocity v_s > 0 (needed with breakaway), stribeck_exponent delta,
            s = sgn(v), or tanh(v / smoothing) when smoothing > 0 (for simulation and optimisation).
        model "lugre" (one internal state z per joint): dz/dt = v - sigma0 |v| z / g(v),
            g(v) = F_C + (F_S - F_C) exp(-(v / v_s)^2), tau_f = sigma0 z + sigma1 dz/dt + F_V v
            (viscous is sigma2); needs sigma0 > 0 and one Coulomb level (sigma1 default 0).
        `model` may also name a kind per joint. The coordinates of free-flyer, spherical and
        planar joints have no friction but viscous damping (given per coordinate): a scalar leaves them out, another (N,) entry there must be 0.
        inverse_dynamics, forward_dynamics and
        friction_torque use the LuGre joints' steady state g(v) sgn(v) + F_V v; lugre_friction
        and lugre_state_derivative give the dynamic model for simulation.
        """
        kinds = self._friction_models(model)
        levels = {"viscous": viscous, "coulomb": coulomb, "coulomb_negative": coulomb_negative,
                  "breakaway": breakaway, "sigma0": sigma0, "sigma1": sigma1}
        (viscous, coulomb, coulomb_negative, breakaway, sigma0, sigma1), kinds = self._one_dof_friction(levels, model,
                                                                                                         kinds)
        FV = per_joint(viscous, "viscous", self.dof)
        FC = per_joint(coulomb, "coulomb", self.dof)
        FC_neg = FC if coulomb_negative is None else per_joint(coulomb_negative, "coulomb_negative", self.dof)
        FS = per_joint(0.0 if breakaway is None else breakaway, "breakaway", self.dof)
        vs = per_joint(0.0 if stribeck_velocity is None else stribeck_velocity, "stribeck_velocity", self.dof)
        delta = per_joint(stribeck_exponent, "stribeck_exponent", self.dof)
        eps = per_joint(smoothing, "smoothing", self.dof)
        s0 = per_joint(0.0 if sigma0 is None else sigma0, "sigma0", self.dof)
        s1 = per_joint(0.0 if sigma1 is None else sigma1, "sigma1", self.dof)
        for i, kind in enumerate(kinds):
            if kind != "lugre":
                continue
            where = f"LuGre friction of joint '{self.joint_names[i]}'"
            if sigma0 is None:
                raise ValueError(f"{where} needs sigma0 (the bristle stiffness)")
            if delta[i] != 2.0 or eps[i] != 0.0:
                raise ValueError(f"{where}: g(v) has the exponent 2 and no smoothing, got stribeck_exponent "
                                 f"{delta[i]} and smoothing {eps[i]}")
        self._model.set_friction([
            _core.JointFriction(_FRICTION_KINDS[kinds[i]], FV[i], FC[i], FC_neg[i], FS[i], vs[i], delta[i], eps[i],
                                s0[i], s1[i])
            for i in range(self.dof)
        ])
        self._data = None

    @property
    def friction(self) -> Friction:
        """The friction parameters per joint, as set_friction takes them (zeros without friction)."""
        joints = self._model.friction or [_core.JointFriction()] * self.dof
        field = {"coulomb": "coulomb_pos", "coulomb_negative": "coulomb_neg"}
        values = {key: np.array([getattr(f, field.get(key, key)) for f in joints])
                  for key in Friction._fields if key != "model"}
        kinds = {kind: name for name, kind in _FRICTION_KINDS.items()}
        return Friction(model=[kinds[f.kind] for f in joints], **values)

    def friction_torque(self, qd: Any, threads: Optional[int] = None) -> np.ndarray:
        """tau_f(qd) (N,) or (T, N): the friction torque of every joint at velocity qd (zero without
        friction; LuGre joints in their steady state g(v) sgn(v) + F_V v)."""
        return self._evaluate(_core.friction_torque, _core.friction_torque_batch, qd, threads=threads)

    def lugre_state_derivative(self, qd: Any, z: Any, threads: Optional[int] = None) -> np.ndarray:
        """dz/dt = v - sigma0 |v| z / g(v) of the LuGre states z at velocity qd: (N,) or (T, N)
        (zero at joints with static friction, whose z is ignored)."""
        return self._evaluate(_core.lugre_state_derivative, _core.lugre_state_derivative_batch, qd, z, threads=threads)

    def lugre_friction(self, qd: Any, z: Any, threads: Optional[int] = None) -> np.ndarray:
        """The friction torque with LuGre states z: sigma0 z + sigma1 dz/dt + sigma2 v at LuGre joints,
        the static friction elsewhere: (N,) or (T, N)."""
        return self._evaluate(_core.lugre_friction, _core.lugre_friction_batch, qd, z, threads=threads)

    # ---- evaluation (System._evaluate: one sample or a batch) ----

    # inverse_dynamics, mass_matrix and the other most used methods spell _evaluate out with _single
    # and _batch: CPython calls a function taking *args without its fast path, which costs some
    # 100 ns, a tenth of a single inverse_dynamics call.

    def _frame_id(self, frame: Optional[str]) -> int:
        return self._model.end_effector if frame is None else self._model.frame_id(frame)

    def _forced(self, single: Callable, batch: Callable, threads: Optional[int], q: Any, qd: Any, x: Any,
                f_ext: Any, reference: str) -> np.ndarray:
        """single or batch (a *_fext function of _core) at (q, qd, x) under the wrenches f_ext in `reference`."""
        ref = _wrenches.reference(reference)
        if self._single(q):
            return single(self._model, self._data, q, qd, x, *_wrenches.wrenches(self._model, f_ext, None), ref)
        T = np.shape(q)[0]
        return self._batch(batch, threads, q, qd, x, *_wrenches.wrenches(self._model, f_ext, T), ref)

    def inverse_dynamics(self, q: Any, qd: Any, qdd: Any, f_ext: Optional[dict] = None,
                         reference: str = "local_world_aligned", threads: Optional[int] = None) -> np.ndarray:
        """tau = (M(q) + B_m) qdd + c(q, qd) + g(q) + tau_f(qd) - sum_f J_f(q)^T f by RNEA: (N,) or (T, N).

        Motors and friction count when configured; LuGre friction in its steady state.
        f_ext: the wrenches the environment applies to the robot, {frame name: [force; torque]}, (6,)
        each, or (T, 6) (or (6,), the same at every sample) for a batch; J_f = jacobian(q, frame,
        reference). reference: what a wrench is (docs/math.md, "External forces"):
        "local_world_aligned" (base axes, the torque about the frame's origin), "local" (the frame's
        own axes, about its origin) or "world" (base axes, about the base origin). Wrenches on
        frames of the fixed base act on no joint.
        """
        if f_ext is not None:
            return self._forced(_core.rnea_fext, _core.rnea_fext_batch, threads, q, qd, qdd, f_ext, reference)
        if self._single(q):
            return _core.rnea(self._model, self._data, q, qd, qdd)
        return self._batch(_core.rnea_batch, threads, q, qd, qdd)

    def mass_matrix(self, q: Any, threads: Optional[int] = None) -> np.ndarray:
        """The symmetric positive definite inertia matrix M(q) + B_m by CRBA: (N, N) or (T, N, N)."""
        if self._single(q):
            return _core.crba(self._model, self._data, q)
        return self._batch(_core.crba_batch, threads, q)

    def gravity_torque(self, q: Any, threads: Optional[int] = None) -> np.ndarray:
        """g(q) = (dU/dq)^T: (N,) or (T, N)."""
        if self._single(q):
            return _core.gravity_torque(self._model, self._data, q)
        return self._batch(_core.gravity_torque_batch, threads, q)

    def coriolis(self, q: Any, qd: Any, threads: Optional[int] = None) -> np.ndarray:
        """The Coriolis and centrifugal vector c(q, qd) = S(q, qd) qd: (N,) or (T, N)."""
        if self._single(q):
            return _core.coriolis(self._model, self._data, q, qd)
        return self._batch(_core.coriolis_batch, threads, q, qd)

    def nonlinear_effects(self, q: Any, qd: Any, threads: Optional[int] = None) -> np.ndarray:
        """c(q, qd) + g(q): (N,) or (T, N)."""
        if self._single(q):
            return _core.nonlinear_effects(self._model, self._data, q, qd)
        return self._batch(_core.nonlinear_effects_batch, threads, q, qd)

    def coriolis_matrix(self, q: Any, qd: Any, threads: Optional[int] = None) -> np.ndarray:
        """The Coriolis matrix S(q, qd) of the Christoffel symbols: (N, N) or (T, N, N).

        c(q, qd) = S qd and Mdot - 2 S is skew-symmetric; computed by a recursion in O(N^2).
        """
        return self._evaluate(_core.coriolis_matrix, _core.coriolis_matrix_batch, q, qd, threads=threads)

    def mass_matrix_derivative(self, q: Any, qd: Any, threads: Optional[int] = None) -> np.ndarray:
        """dM/dt along qd, Mdot = S + S^T: (N, N) or (T, N, N)."""
        return self._evaluate(_core.mass_matrix_derivative, _core.mass_matrix_derivative_batch, q, qd, threads=threads)

    # ---- the regressor and the dynamic parameters (docs/math.md, "The identification regressor") ----

    def regressor(self, q: Any, qd: Any, qdd: Any, friction: Any = (), motors: bool = False,
                  threads: Optional[int] = None) -> np.ndarray:
        """Y(q, qd, qdd), (N, P) or (T, N, P), with inverse_dynamics = Y @ dynamic_parameters(friction, motors).

        The first 10 nbodies columns are the rigid-body terms (Y @ inertial_parameters()). friction:
        names from ("viscous", "coulomb", "offset") (or "viscous,coulomb"), whose blocks of N
        columns follow in that order whatever the order given: qd_i e_i, s(qd_i) e_i (sgn, or
        tanh(qd_i / smoothing) for a coordinate with smoothed friction) and e_i. motors: then one
        column Gamma_k^T (Gamma_k qdd) per motor k (a robot without motors counts one per
        coordinate, Gamma = I). The identity holds with static friction without Stribeck term at
        qd_i != 0; with smoothing, for equal Coulomb levels in both directions.
        """
        columns = _regressor_columns(friction, motors)
        return self._evaluate(_core.regressor, _core.regressor_batch, q, qd, qdd, columns, threads=threads)

    def regressor_derivatives(self, q: Any, qd: Any, qdd: Any, friction: Any = (), motors: bool = False,
                              threads: Optional[int] = None) -> tuple:
        """(dY_dq, dY_dqd, dY_dqdd) of regressor(q, qd, qdd, friction, motors): (N, P, N) each, or
        (T, N, P, N) for a batch, with dY[:, j, k] = d Y[:, j] / d x_k. Analytic: a body column is
        the inverse dynamics of one unit parameter, differentiated as inverse_dynamics_derivatives
        does; the Coulomb column's slope is tanh' / smoothing, 0 with sgn (its step at qd_i = 0
        left out)."""
        columns = _regressor_columns(friction, motors)
        return self._evaluate(_core.regressor_derivatives, _core.regressor_derivatives_batch, q, qd, qdd, columns,
                              threads=threads)

    def parameter_names(self, friction: Any = (), motors: bool = False) -> list[str]:
        """The names of the P dynamic parameters, in the order of regressor's columns: m_<body>,
        mx_<body>, my_<body>, mz_<body>, Ixx_<body>, Ixy_<body>, Ixz_<body>, Iyy_<body>, Iyz_<body>,
        Izz_<body> per body, fv_<joint>, fc_<joint>, fo_<joint> per friction block, Im_<joint> for a
        motor that drives one joint alone, Im_motor<k+1> for a coupled one."""
        return _core.parameter_names(self._model, _regressor_columns(friction, motors))

    def dynamic_parameters(self, friction: Any = (), motors: bool = False) -> np.ndarray:
        """The robot's own P parameters for regressor(..., friction, motors): inertial_parameters(),
        then F_V (viscous), F_C = (F_C+ + F_C-) / 2, tau_off = (F_C+ - F_C-) / 2 per joint (zeros
        without friction) and the rotor inertias I_m (zeros without motors)."""
        return _core.dynamic_parameters(self._model, _regressor_columns(friction, motors))

    def set_dynamic_parameters(self, pi: Any, friction: Any = (), motors: bool = False, strict: bool = False) -> None:
        """Sets the P parameters of dynamic_parameters(friction, motors) to `pi` (P,).

        Each body takes its 10 parameters (merged fixed links included), so that
        inertial_parameters() returns them and to_urdf() writes them; the friction blocks given set
        viscous, coulomb = F_C + tau_off and coulomb_negative = F_C - tau_off (the others keep
        their values); motors set the rotor inertias behind the present transmission (Gamma = I
        without motors, where all zeros leave the robot without motors). A body that is not
        physically consistent loads with a robodyn.ModelWarning naming it (strict=True: ValueError
        instead, the robot unchanged); non-finite values, negative masses, a first moment without
        mass, negative friction levels and rotor inertias <= 0 always raise ValueError. Nothing
        changes unless everything is valid.
        """
        columns = _regressor_columns(friction, motors)
        pi = finite_vector(pi, "pi", _core.parameter_count(self._model, columns))
        unphysical = _core.set_dynamic_parameters(self._model, pi, columns, bool(strict))
        self._data = None
        for message in unphysical:
            _warnings.warn(f"set_dynamic_parameters: {message}; set as given (strict=True refuses it; "
                           "warnings.simplefilter('ignore', robodyn.ModelWarning) silences this)", ModelWarning,
                           stacklevel=2)

    def inertial_parameters(self) -> np.ndarray:
        """The 10 standard inertial parameters of each body, (10 nbodies,): body i at 10 i is
        [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz] in its own frame (the URDF link
        or DH frame), the inertia about that frame's origin, merged fixed links included."""
        return _core.inertial_parameters(self._model)

    def forward_dynamics(self, q: Any, qd: Any, tau: Any, method: str = "auto", f_ext: Optional[dict] = None,
                         reference: str = "local_world_aligned", threads: Optional[int] = None) -> np.ndarray:
        """qdd = (M(q) + B_m)^-1 (tau - c(q, qd) - g(q) - tau_f(qd) + sum_f J_f(q)^T f): (N,) or (T, N).

        method: "aba" (articulated-body algorithm, O(N); a tree with a diagonal B_m only),
        "cholesky" (CRBA + Cholesky, every model) or "auto" (ABA where it applies). Friction as in
        inverse_dynamics; forward_dynamics_stiction adds sticking at rest. f_ext and reference: the
        wrenches the environment applies, as in inverse_dynamics.
        """
        if method not in _FORWARD_METHODS:
            raise ValueError(f"forward_dynamics method {method!r} is not one of {list(_FORWARD_METHODS)}")
        aba = method == "aba" or (method == "auto" and self._model.is_tree)
        if f_ext is not None:
            single, batch = ((_core.aba_fext, _core.aba_fext_batch) if aba
                             else (_core.forward_dynamics_fext, _core.forward_dynamics_fext_batch))
            return self._forced(single, batch, threads, q, qd, tau, f_ext, reference)
        if aba:
            single, batch = _core.aba, _core.aba_batch
        else:
            single, batch = _core.forward_dynamics, _core.forward_dynamics_batch
        if self._single(q):
            return single(self._model, self._data, q, qd, tau)
        return self._batch(batch, threads, q, qd, tau)

    def forward_dynamics_stiction(self, q: Any, qd: Any, tau: Any, velocity_threshold: float = 1e-4,
                                  threads: Optional[int] = None) -> StictionResult:
        """Forward dynamics with Karnopp-type stiction: StictionResult(qdd, friction, stuck), (N,)
        each or (T, N) for a batch.

        A joint with friction whose speed |qd_i| is below velocity_threshold counts as at rest: it
        sticks (qdd_i = 0) while the friction that holds it stays within its break-away level
        (breakaway F_S when set, else the Coulomb level of that direction), and otherwise breaks
        away against friction at that level, the rest-velocity limit of the friction law. Faster
        joints move with their friction as in forward_dynamics. The stuck joints are coupled
        through the inertia matrix: the C++ core solves the whole stuck set exactly (an active-set
        iteration on a strictly convex problem, whose solution is unique), not joint by joint.
        A simulation integrating qdd keeps the small velocities of stuck joints unless it zeroes them.
        """
        result = self._evaluate(_core.forward_dynamics_stiction, _core.forward_dynamics_stiction_batch, q, qd, tau,
                                velocity_threshold, threads=threads)
        return StictionResult(*result)

    def kinetic_energy(self, q: Any, qd: Any, threads: Optional[int] = None) -> Any:
        """T = 1/2 qd^T M(q) qd: a float or (T,)."""
        if self._single(q):
            return _core.kinetic_energy(self._model, self._data, q, qd)
        return self._batch(_core.kinetic_energy_batch, threads, q, qd)

    def potential_energy(self, q: Any, threads: Optional[int] = None) -> Any:
        """U(q) = -sum_i m_i g^T p_ci, zero at the base origin: a float or (T,)."""
        if self._single(q):
            return _core.potential_energy(self._model, self._data, q)
        return self._batch(_core.potential_energy_batch, threads, q)

    def jacobian(self, q: Any, frame: Optional[str] = None, reference: str = "local_world_aligned",
                 threads: Optional[int] = None) -> np.ndarray:
        """J(q), (6, N) or (T, 6, N): the twist [v; omega] = J(q) qd of `frame` (default: the end
        effector), rows [linear; angular], in `reference` (docs/math.md, "Frame references"):
        "local_world_aligned" (the velocity of the frame's origin, base axes), "local" (the same in
        the frame's own axes) or "world" (the velocity of the body point at the base origin, base axes)."""
        if reference == "local_world_aligned":
            if self._single(q):
                return _core.jacobian(self._model, self._data, q, self._frame_id(frame))
            return self._batch(_core.jacobian_batch, threads, q, self._frame_id(frame))
        return self._evaluate(_core.jacobian, _core.jacobian_batch, q, self._frame_id(frame),
                              _wrenches.reference(reference), threads=threads)

    def frame_placement(self, q: Any, frame: Optional[str] = None, threads: Optional[int] = None) -> np.ndarray:
        """The 4x4 homogeneous transform of `frame` (default: the end effector) in the base frame:
        (4, 4) or (T, 4, 4)."""
        return self._evaluate(_core.frame_placement, _core.frame_placement_batch, q, self._frame_id(frame),
                              threads=threads)

    # ---- centre of mass and centroidal momentum (docs/math.md §4.8) ----
    # the rigid bodies of the tree in base coordinates, exact rotor bodies included, the motors' B_m
    # not; a robot without mass raises ValueError

    def center_of_mass(self, q: Any, threads: Optional[int] = None) -> np.ndarray:
        """The centre of mass p_G = sum_i m_i p_ci / m of the bodies, (3,) or (T, 3), base
        coordinates (m = total_mass; the base link, fixed to the world, is not a body)."""
        return self._evaluate(_core.center_of_mass, _core.center_of_mass_batch, q, threads=threads)

    def com_velocity(self, q: Any, qd: Any, threads: Optional[int] = None) -> np.ndarray:
        """The velocity of the centre of mass pdot_G = J_G qd, (3,) or (T, 3)."""
        return self._evaluate(_core.com_velocity, _core.com_velocity_batch, q, qd, threads=threads)

    def com_jacobian(self, q: Any, threads: Optional[int] = None) -> np.ndarray:
        """J_G(q), (3, N) or (T, 3, N): pdot_G = J_G qd, the linear rows of
        centroidal_momentum_matrix over the mass."""
        return self._evaluate(_core.com_jacobian, _core.com_jacobian_batch, q, threads=threads)

    def centroidal_momentum_matrix(self, q: Any, threads: Optional[int] = None) -> np.ndarray:
        """The centroidal momentum matrix A_G(q) of Orin & Goswami (2008), (6, N) or (T, 6, N):
        h_G = A_G qd, rows [linear; angular], the angular momentum about the centre of mass in
        base axes (Pinocchio's computeCentroidalMap)."""
        return self._evaluate(_core.centroidal_momentum_matrix, _core.centroidal_momentum_matrix_batch, q,
                              threads=threads)

    def centroidal_momentum(self, q: Any, qd: Any, threads: Optional[int] = None) -> np.ndarray:
        """The centroidal momentum h_G = A_G(q) qd, (6,) or (T, 6), rows [linear; angular]: the
        linear momentum m pdot_G and the angular momentum about the centre of mass."""
        return self._evaluate(_core.centroidal_momentum, _core.centroidal_momentum_batch, q, qd, threads=threads)

    def centroidal_momentum_bias(self, q: Any, qd: Any, threads: Optional[int] = None) -> np.ndarray:
        """Adot_G(q, qd) qd, (6,) or (T, 6): the rate of change of the centroidal momentum at
        qdd = 0, so that hdot_G = A_G qdd + Adot_G qd (the bias, as jdot_qd is that of a frame).
        With gravity the only external force on the bodies besides the base's reaction w,
        hdot_G = [m g; 0] + w about the centre of mass."""
        return self._evaluate(_core.centroidal_momentum_bias, _core.centroidal_momentum_bias_batch, q, qd,
                              threads=threads)

    # ---- task space and coordinate changes (docs/math.md §4; robodyn.task_space) ----

    def jdot_qd(self, q: Any, qd: Any, frame: Optional[str] = None, threads: Optional[int] = None) -> np.ndarray:
        """Jdot(q, qd) qd, (6,) or (T, 6): the classical acceleration [a; alpha] of the origin of
        `frame` (default: the end effector) at qdd = 0, base coordinates, rows [linear; angular],
        so that [a; alpha] = J qdd + Jdot qd with J = jacobian(q, frame)."""
        return self._evaluate(_core.jdot_qd, _core.jdot_qd_batch, q, qd, self._frame_id(frame), threads=threads)

    def jacobian_derivative(self, q: Any, qd: Any, frame: Optional[str] = None,
                            threads: Optional[int] = None) -> np.ndarray:
        """Jdot(q, qd), (6, N) or (T, 6, N): the time derivative of jacobian(q, frame) along qd."""
        return self._evaluate(_core.jacobian_derivative, _core.jacobian_derivative_batch, q, qd, self._frame_id(frame),
                              threads=threads)

    def task_space(self, q: Any, qd: Any, frame: Optional[str] = None, rows: Any = None, damping: float = 0.0,
                   max_condition: float = _task_space.MAX_CONDITION,
                   threads: Optional[int] = None) -> _task_space.TaskSpace:
        """Task-space dynamics of the origin of `frame` (default: the end effector): a TaskSpace with
        .jacobian .jdot_qd .inertia (Lambda) .mu .p .jbar .nullspace .condition, for (N,) or (T, N).

        rows: the task rows of [x, y, z, wx, wy, wz] (None: all six; "linear", "angular", or a
        sequence such as ("x", "y") for a planar arm). damping lambda > 0: Lambda = (J M^-1 J^T +
        lambda^2 I)^-1; with damping 0 a condition number of J M^-1 J^T above max_condition raises
        ValueError. See robodyn.task_space.task_space.
        """
        with _parallel.threads(threads):
            return _task_space.task_space(self, q, qd, frame, rows, damping, max_condition)

    def coordinate_change(self, f: Callable, q: Any, qd: Any, jdot: Optional[Callable] = None,
                          max_condition: float = _task_space.MAX_CONDITION) -> _task_space.CoordinateChange:
        """The model M_p pdd + c_p + g_p = u_p in coordinates p = f(q), with f(q) -> (p, J), J square:
        a CoordinateChange (.M .c .g .S .p .pd .J .Jdot .condition) that unpacks as (M_p, c_p, g_p).
        dJ/dt comes from jdot(q, qd) when given, else by a complex step of f (exact to rounding for a
        complex-safe f; checked). See robodyn.task_space.coordinate_change.
        """
        _multi_dof.refuse(self._model, "coordinate_change", "p = f(q) needs a square J = df/dq and moves q along qd, "
                          "and q (nq) and qd (nv) differ in size")
        return _task_space.coordinate_change(self, f, q, qd, jdot, max_condition)

    # ---- derivatives and linearization (docs/math.md §4) ----

    def inverse_dynamics_derivatives(self, q: Any, qd: Any, qdd: Any, threads: Optional[int] = None) -> tuple:
        """(dtau_dq, dtau_dqd) of inverse_dynamics at (q, qd, qdd): (N, N) each, or (T, N, N) for a
        batch; d/dq in the tangent space of q (tau(q (+) dq), docs/math.md §4.3) on multi-dof joints. Analytic (the Carpentier-Mansard recursion in C++, O(N^2)), the whole model: motors add
        nothing (B_m is constant), friction its slope to dtau_dqd; with sgn Coulomb friction, the
        step at qd_i = 0 is left out there (only the viscous slope counts). dtau/dqdd = mass_matrix(q).
        """
        return self._evaluate(_core.rnea_derivatives, _core.rnea_derivatives_batch, q, qd, qdd, threads=threads)

    def forward_dynamics_derivatives(self, q: Any, qd: Any, tau: Any, threads: Optional[int] = None) -> tuple:
        """(dqdd_dq, dqdd_dqd, dqdd_dtau) of forward_dynamics at (q, qd, tau): (N, N) each, or
        (T, N, N) for a batch; -M^-1 dtau_dq, -M^-1 dtau_dqd and M^-1 at qdd = forward_dynamics(q, qd, tau)."""
        return self._evaluate(_core.forward_dynamics_derivatives, _core.forward_dynamics_derivatives_batch, q, qd,
                              tau, threads=threads)

    def gravity_jacobian(self, q: Any, threads: Optional[int] = None) -> np.ndarray:
        """G(q) = dg/dq: (N, N) or (T, N, N), analytic."""
        return self._evaluate(_core.gravity_jacobian, _core.gravity_jacobian_batch, q, threads=threads)

    def _trajectory_sample(self, q: Any, qd: Any, qdd: Any, where: str) -> tuple:
        """(q, qd, qdd) as arrays; qd and qdd both omitted: zero (an equilibrium)."""
        if (qd is None) != (qdd is None):
            raise ValueError(f"{where}: give both qd and qdd (a trajectory sample) or neither (an equilibrium)")
        q = real_array(q, "q")
        if qd is None:
            qd = qdd = np.zeros((len(q), self.dof) if q.ndim == 2 else self.dof)  # valid: errors name q
        return q, qd, qdd

    def linearize(self, q: Any, qd: Any = None, qdd: Any = None, threads: Optional[int] = None) -> tuple:
        """(A, B) of the state equation of x = [q, qd] linearized along (q, qd, qdd) (docs/math.md §4):

            A = [[0, I], [-M^-1 D, -M^-1 C2]],  B = [[0], [M^-1]],  D = dtau/dq, C2 = dtau/dqd,

        (2N, 2N) and (2N, N), or (T, 2N, 2N) and (T, 2N, N) for a trajectory (T, N) evaluated in one
        C++ call. With qd and qdd omitted: the equilibrium (q, 0) held by u_e = g(q), where
        A = [[0, I], [-M^-1 G, 0]] (the lower right block is -M^-1 F_V with viscous friction).
        With multi-dof joints x deviates in the tangent space, [dq; dqd] (2 nv) with q = q_d (+) dq
        (integrate), and the upper left block is -ad(qd) on each such joint (docs/math.md §4.3);
        q is (nq,) or (T, nq), the derivatives everywhere are tangent-space ones.
        """
        q, qd, qdd = self._trajectory_sample(q, qd, qdd, "linearize")
        return self._evaluate(_core.linearize, _core.linearize_batch, q, qd, qdd, threads=threads)

    def linearization_terms(self, q: Any, qd: Any = None, qdd: Any = None,
                            threads: Optional[int] = None) -> LinearizationTerms:
        """The lecture's M, G, C1, C2, D of the linearized model M dqdd + C2 dqd + D dq = du along
        (q, qd, qdd) (qd, qdd omitted: an equilibrium): G = dg/dq, C1 = dc/dq, C2 = dtau/dqd (= dc/dqd
        without friction), D = G + C1 + d(M qdd)/dq = dtau/dq. (N, N) each, or (T, N, N) for a batch."""
        q, qd, qdd = self._trajectory_sample(q, qd, qdd, "linearization_terms")
        D, C2 = self.inverse_dynamics_derivatives(q, qd, qdd, threads=threads)
        C1 = self._evaluate(_core.coriolis_derivatives, _core.coriolis_derivatives_batch, q, qd, threads=threads)[0]
        return LinearizationTerms(self.mass_matrix(q, threads=threads), self.gravity_jacobian(q, threads=threads), C1,
                                  C2, D)
