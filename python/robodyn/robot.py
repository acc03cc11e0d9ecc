"""The robot: a kinematic tree and its rigid-body dynamics

    M(q) qdd + c(q, qd) + g(q) = tau

evaluated by the C++ core. Every evaluation takes one sample, q of shape (N,), or a batch,
q of shape (T, N) with one sample per row, evaluated in one C++ call with the GIL released.
"""

from __future__ import annotations

import os
from typing import Any, Callable, NamedTuple, Optional, Sequence

import numpy as np

from . import _core

_JOINT_TYPES = {"revolute": _core.JointType.Revolute, "prismatic": _core.JointType.Prismatic}
_DH_CONVENTIONS = {"standard": _core.DHConvention.Standard, "modified": _core.DHConvention.Modified}
_LIMIT_DEFAULTS = {"lower": -np.inf, "upper": np.inf, "velocity": np.inf, "effort": np.inf}
_DH_KEYS = {"a", "alpha", "d", "theta", "type", "mass", "com", "inertia", "limits"}


class Limits(NamedTuple):
    """Joint limits, each (N,); inf where unknown."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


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


def _joint_type(joint: str, where: str) -> _core.JointType:
    try:
        return _JOINT_TYPES[joint]
    except KeyError:
        raise ValueError(f"{where}: joint type {joint!r} is not one of {list(_JOINT_TYPES)}") from None


def _dh_row(row: dict, i: int) -> _core.DHRow:
    where = f"DH row {i + 1}"
    unknown = set(row) - _DH_KEYS
    if unknown:
        raise ValueError(f"{where}: unknown keys {sorted(unknown)}, expected some of {sorted(_DH_KEYS)}")
    return _core.DHRow(
        row.get("a", 0.0), row.get("alpha", 0.0), row.get("d", 0.0), row.get("theta", 0.0),
        _joint_type(row.get("type", "revolute"), where),
        _inertia(row.get("mass", 0.0), row.get("com", (0.0, 0.0, 0.0)), row.get("inertia")),
        _joint_limits(row.get("limits"), where),
    )


class Robot:
    """A fixed-base robot: a tree of bodies moved by revolute and prismatic joints.

    Build it empty and add bodies, or load it with from_urdf / from_dh. N = dof is the number of
    joint coordinates; q, qd, qdd, tau are (N,) for one sample or (T, N) for a batch. Batches may
    run in several threads at once; adding bodies while another thread evaluates is not allowed.
    """

    def __init__(self, gravity: Sequence[float] = (0.0, 0.0, -9.81), base: str = "base") -> None:
        """An empty tree with fixed base frame `base` and gravity (3,) in the base frame."""
        model = _core.Model(base)
        model.gravity = gravity
        self._attach(model)

    @classmethod
    def _from_model(cls, model: _core.Model) -> Robot:
        robot = cls.__new__(cls)
        robot._attach(model)
        return robot

    def _attach(self, model: _core.Model) -> None:
        self._model = model
        self._data: Optional[_core.Data] = None

    @property
    def name(self) -> str:
        """The robot's name: the URDF <robot name>, the built-in model's name, or ""."""
        return self._model.name

    @name.setter
    def name(self, value: str) -> None:
        self._model.name = str(value)

    def _workspace(self) -> _core.Data:
        """The workspace of single-sample calls, built on first use after each model change."""
        if self._data is None:
            self._data = _core.Data(self._model)
        return self._data

    # ---- building ----

    def add_body(self, name: str, parent: str = "base", joint: str = "revolute", axis: Sequence[float] = (0, 0, 1),
                 origin: Any = None, mass: float = 0.0, com: Sequence[float] = (0, 0, 0), inertia: Any = None,
                 joint_name: Optional[str] = None, limits: Optional[dict] = None, body_origin: Any = None) -> None:
        """Adds body `name` carried by frame `parent` through a "revolute", "prismatic" or "fixed" joint.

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
                  locked_joints: Sequence[str] = (), gravity: Sequence[float] = (0.0, 0.0, -9.81)) -> Robot:
        """Loads a URDF file, or URDF XML text (a str starting with "<").

        root/tip extract the chain between two links; locked_joints are welded at position 0;
        fixed joints are merged. Floating and planar joints are rejected.
        """
        options = (root or "", tip or "", list(locked_joints), gravity)
        if isinstance(path_or_xml, str) and path_or_xml.lstrip().startswith("<"):
            return cls._from_model(_core.urdf_load_string(path_or_xml, *options))
        return cls._from_model(_core.urdf_load(os.fspath(path_or_xml), *options))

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
        return cls._from_model(_core.dh_build(dh_rows, _DH_CONVENTIONS[convention], gravity))

    # ---- description ----

    @property
    def dof(self) -> int:
        """N, the number of joint coordinates."""
        return self._model.dof

    @property
    def joint_names(self) -> list[str]:
        return self._model.joint_names

    @property
    def body_names(self) -> list[str]:
        return self._model.body_names

    @property
    def frame_names(self) -> list[str]:
        """Every named frame: the base, the bodies, merged fixed links and added frames."""
        return self._model.frame_names

    @property
    def joint_types(self) -> list[str]:
        """"revolute" or "prismatic" for each joint."""
        return [t.name.lower() for t in self._model.joint_types]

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
        limits = self._model.limits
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

    # ---- evaluation ----

    def _evaluate(self, single: Callable, batch: Callable, q: Any, *args: Any) -> Any:
        """single(model, data, q, ...) for q of shape (N,), batch(model, q, ...) for (T, N)."""
        if np.ndim(q) == 2:
            return batch(self._model, q, *args)
        return single(self._model, self._workspace(), q, *args)

    def _frame_id(self, frame: Optional[str]) -> int:
        return self._model.end_effector if frame is None else self._model.frame_id(frame)

    def inverse_dynamics(self, q: Any, qd: Any, qdd: Any) -> np.ndarray:
        """tau = M(q) qdd + c(q, qd) + g(q) by RNEA: (N,) or (T, N)."""
        return self._evaluate(_core.rnea, _core.rnea_batch, q, qd, qdd)

    def mass_matrix(self, q: Any) -> np.ndarray:
        """The symmetric positive definite inertia matrix M(q) by CRBA: (N, N) or (T, N, N)."""
        return self._evaluate(_core.crba, _core.crba_batch, q)

    def gravity_torque(self, q: Any) -> np.ndarray:
        """g(q) = (dU/dq)^T: (N,) or (T, N)."""
        return self._evaluate(_core.gravity_torque, _core.gravity_torque_batch, q)

    def coriolis(self, q: Any, qd: Any) -> np.ndarray:
        """The Coriolis and centrifugal vector c(q, qd) = S(q, qd) qd: (N,) or (T, N)."""
        return self._evaluate(_core.coriolis, _core.coriolis_batch, q, qd)

    def nonlinear_effects(self, q: Any, qd: Any) -> np.ndarray:
        """c(q, qd) + g(q): (N,) or (T, N)."""
        return self._evaluate(_core.nonlinear_effects, _core.nonlinear_effects_batch, q, qd)

    def forward_dynamics(self, q: Any, qd: Any, tau: Any, method: str = "aba") -> np.ndarray:
        """qdd = M(q)^-1 (tau - c(q, qd) - g(q)): (N,) or (T, N).

        method: "aba" (articulated-body algorithm, O(N)) or "cholesky" (CRBA + Cholesky of M).
        """
        if method == "aba":
            return self._evaluate(_core.aba, _core.aba_batch, q, qd, tau)
        if method == "cholesky":
            return self._evaluate(_core.forward_dynamics, _core.forward_dynamics_batch, q, qd, tau)
        raise ValueError(f"forward_dynamics method {method!r} is not one of ['aba', 'cholesky']")

    def kinetic_energy(self, q: Any, qd: Any) -> Any:
        """T = 1/2 qd^T M(q) qd: a float or (T,)."""
        return self._evaluate(_core.kinetic_energy, _core.kinetic_energy_batch, q, qd)

    def potential_energy(self, q: Any) -> Any:
        """U(q) = -sum_i m_i g^T p_ci, zero at the base origin: a float or (T,)."""
        return self._evaluate(_core.potential_energy, _core.potential_energy_batch, q)

    def jacobian(self, q: Any, frame: Optional[str] = None) -> np.ndarray:
        """J(q), (6, N) or (T, 6, N): [v; omega] = J(q) qd for the origin of `frame` (default: the
        end effector), rows [linear; angular], in base coordinates."""
        return self._evaluate(_core.jacobian, _core.jacobian_batch, q, self._frame_id(frame))

    def frame_placement(self, q: Any, frame: Optional[str] = None) -> np.ndarray:
        """The 4x4 homogeneous transform of `frame` (default: the end effector) in the base frame:
        (4, 4) or (T, 4, 4)."""
        return self._evaluate(_core.frame_placement, _core.frame_placement_batch, q, self._frame_id(frame))
