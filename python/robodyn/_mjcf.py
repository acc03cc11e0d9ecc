"""The mapping of MuJoCo's compiled model onto a robot, which robodyn.mjcf describes: the work
of Robot.from_mjcf and robodyn.mjcf.load, given the robot type to build."""

from __future__ import annotations

import os
import warnings
from functools import partial
from pathlib import Path
from typing import Any, Callable, NamedTuple, Optional, Sequence

import numpy as np

from . import _arrays
from .errors import ModelWarning

_INSTALL = 'Robot.from_mjcf needs the mujoco package: pip install "robodyn[mujoco]"'
_FREE_SUFFIXES = ("tx", "ty", "tz", "rx", "ry", "rz")
_BALL_SUFFIXES = ("rx", "ry", "rz")
_JOINT_KINDS = {"mjJNT_HINGE": "revolute", "mjJNT_SLIDE": "prismatic", "mjJNT_BALL": "spherical",
                "mjJNT_FREE": "floating"}
_SILENCE = (" (from_mjcf(..., strict=True) refuses it; warnings.simplefilter('ignore', robodyn.ModelWarning) "
            "silences this)")


class _Names(NamedTuple):
    """The robodyn names of MuJoCo's objects, each list indexed by MuJoCo's id."""

    body: list      # the frame of each body (body 0: the world, the fixed base)
    joint: list
    between: list   # per joint: the massless body after it, "<body>/<joint>" (None for a body's last joint)
    site: list
    actuator: list


class _Actuation(NamedTuple):
    """What the actuators give each hinge and slide joint (arrays of nv, indexed by the joint's dof)."""

    gear: np.ndarray      # n_r of the joint's motor, 1 without one
    effort: np.ndarray    # the largest torque (force) the actuators may apply, inf without a bound
    armature: np.ndarray  # sum of gear^2 armature of the actuators on the joint
    damping: np.ndarray   # sum of gear^2 damping of the actuators on the joint


def load(robot_type: Callable[..., Any], path_or_xml: str | os.PathLike, gravity: Optional[Sequence[float]],
         friction: bool, strict: bool) -> Any:
    """The robot of an MJCF file, or MJCF text (a str starting with "<"), built by robot_type(gravity=,
    base=) and its add_body, add_frame, set_motors, set_transmission and set_friction (Robot.from_mjcf)."""
    mujoco = _mujoco()
    m = _compile(mujoco, path_or_xml)
    names = _names(mujoco, m)
    _require_finite(m, names)
    notes: list[str] = []  # what robodyn reads approximately or not at all
    actuation = _actuation(mujoco, m, names, notes)
    robot = robot_type(gravity=_gravity(mujoco, m) if gravity is None else gravity, base=names.body[0])
    robot.name = m.names.split(b"\0", 1)[0].decode()
    for b in range(1, m.nbody):
        _add_body(mujoco, m, robot, b, names, actuation.effort, notes)
    for s in range(m.nsite):
        robot.add_frame(names.site[s], names.body[m.site_bodyid[s]], _pose(mujoco, m.site_pos[s], m.site_quat[s]))
    _set_motors(mujoco, m, robot, names, actuation, notes)
    if friction:
        _set_friction(mujoco, m, robot, names, actuation, notes)
    notes += _unmodelled(mujoco, m, names)
    _report(notes, strict)
    return robot


# ---- compiling ----
def _mujoco() -> Any:
    try:
        import mujoco
    except ImportError as error:
        raise ModuleNotFoundError(_INSTALL, name="mujoco") from error
    return mujoco


def _check_file(path: Path) -> None:
    """A ValueError saying why `path` cannot be read as a file."""
    if not path.exists():
        raise ValueError(f"MJCF file '{path}' does not exist")
    if path.is_dir():
        raise ValueError(f"MJCF file '{path}' is a directory, not a file")
    if not os.access(path, os.R_OK):
        raise ValueError(f"MJCF file '{path}' is not readable (permission denied)")


def _compile(mujoco: Any, path_or_xml: str | os.PathLike) -> Any:
    """MuJoCo's compiled model; its compiler's errors as ValueError."""
    if isinstance(path_or_xml, str) and not path_or_xml.strip():
        raise ValueError("from_mjcf: got an empty string, expected MJCF text (starting with '<') or a file path")
    if isinstance(path_or_xml, str) and path_or_xml.lstrip().startswith("<"):
        where, compile_model = "MJCF text", partial(mujoco.MjModel.from_xml_string, path_or_xml)
    else:
        path = Path(os.fspath(path_or_xml))
        _check_file(path)
        where, compile_model = f"MJCF file '{path}'", partial(mujoco.MjModel.from_xml_path, str(path))
    try:
        return compile_model()
    except (ValueError, mujoco.FatalError) as error:
        raise ValueError(f"{where}: MuJoCo's compiler refuses it: {str(error).strip()}") from None


# ---- names ----
def _unique(name: str, taken: set) -> str:
    """`name`, or name_1, name_2, ... where it is taken; recorded as taken."""
    candidate, k = name, 0
    while candidate in taken:
        k += 1
        candidate = f"{name}_{k}"
    taken.add(candidate)
    return candidate


def _mj_names(mujoco: Any, m: Any, kind: Any, count: int, stem: str, taken: set) -> list:
    """MuJoCo's names of `count` objects of `kind`, `stem<id>` (made unique) for unnamed ones."""
    named = [mujoco.mj_id2name(m, kind, k) or None for k in range(count)]
    taken.update(n for n in named if n)
    return [n if n else _unique(f"{stem}{k}", taken) for k, n in enumerate(named)]


def _suffixes(mujoco: Any, m: Any, j: int) -> tuple:
    """The suffixes robodyn appends to the names of a free or ball joint's sub-bodies and
    coordinates (docs/math.md §1.6); none for a hinge or slide."""
    return {int(mujoco.mjtJoint.mjJNT_FREE): _FREE_SUFFIXES,
            int(mujoco.mjtJoint.mjJNT_BALL): _BALL_SUFFIXES}.get(int(m.jnt_type[j]), ())


def _free_of_derived(name: str, suffixes: Sequence[str], taken: set, own: bool) -> str:
    """`name` (taken by the object itself when `own`), or name_1, name_2, ... where a derived
    name name_<suffix> is taken; the derived names recorded as taken."""
    if own:
        taken.discard(name)
    candidate, k = name, 0
    while candidate in taken or any(f"{candidate}_{s}" in taken for s in suffixes):
        k += 1
        candidate = f"{name}_{k}"
    taken.update({candidate, *(f"{candidate}_{s}" for s in suffixes)})
    return candidate


def _names(mujoco: Any, m: Any) -> _Names:
    """robodyn's names of the model's bodies, joints, in-between bodies, sites and actuators.
    A free or ball joint also names robodyn's sub-bodies <frame>_rx, ... and coordinates
    <joint>_rx, ...: where one of those is taken, the frame or joint gets a suffix _1, _2, ..."""
    obj = mujoco.mjtObj
    frames: set = set()  # bodies, the bodies between joints and sites share robodyn's frame names
    body = _mj_names(mujoco, m, obj.mjOBJ_BODY, m.nbody, "body", frames)
    coordinates: set = set()
    joint = _mj_names(mujoco, m, obj.mjOBJ_JOINT, m.njnt, "joint", coordinates)
    for j in range(m.njnt):
        joint[j] = _free_of_derived(joint[j], _suffixes(mujoco, m, j), coordinates, own=True)
    between: list = [None] * m.njnt
    for b in range(1, m.nbody):
        joints = range(m.body_jntadr[b], m.body_jntadr[b] + m.body_jntnum[b])
        for j in joints:
            sub_bodies = _suffixes(mujoco, m, j)[:-1]  # the last sub-body is the frame itself
            if j != joints[-1]:
                between[j] = _free_of_derived(f"{body[b]}/{joint[j]}", sub_bodies, frames, own=False)
            elif sub_bodies:
                body[b] = _free_of_derived(body[b], sub_bodies, frames, own=True)
    site = [_unique(n, frames) for n in _mj_names(mujoco, m, obj.mjOBJ_SITE, m.nsite, "site", set())]
    actuator = _mj_names(mujoco, m, obj.mjOBJ_ACTUATOR, m.nu, "actuator", set())
    return _Names(body, joint, between, site, actuator)


def _quoted(names: Sequence[str]) -> str:
    return ", ".join(f"'{n}'" for n in names)


def _require_finite(m: Any, names: _Names) -> None:
    """A ValueError naming the first body, joint or site whose compiled placement, axis, ref or
    inertia is not finite (MuJoCo compiles e.g. a geom of infinite size)."""
    fields = (("body", names.body, "body_", ("pos", "quat", "mass", "ipos", "iquat", "inertia")),
              ("joint", names.joint, "jnt_", ("pos", "axis")), ("site", names.site, "site_", ("pos", "quat")))
    for kind, labels, prefix, keys in fields:
        for key in keys if labels else ():
            values = np.reshape(getattr(m, prefix + key), (len(labels), -1))
            for k in np.flatnonzero(~np.all(np.isfinite(values), axis=1)):
                raise ValueError(f"{kind} '{labels[k]}': its compiled {key} {values[k]} is not finite")
    for j in np.flatnonzero(~np.isfinite(m.qpos0[m.jnt_qposadr])):
        raise ValueError(f"joint '{names.joint[j]}': its ref {m.qpos0[m.jnt_qposadr[j]]} is not finite")


# ---- placements and inertias ----
def _pose(mujoco: Any, pos: Any, quat: Any) -> np.ndarray:
    """The 4x4 transform of position `pos` and unit quaternion `quat` (w, x, y, z)."""
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, np.asarray(quat, dtype=float))
    T = np.eye(4)
    T[:3, :3] = R.reshape(3, 3)
    T[:3, 3] = pos
    return T


def _shift(p: Any) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _turn(mujoco: Any, axis: Any, angle: float) -> np.ndarray:
    """The rotation by `angle` about the unit `axis`, as MuJoCo's joints turn."""
    quat = np.empty(4)
    mujoco.mju_axisAngle2Quat(quat, np.asarray(axis, dtype=float), angle)
    return _pose(mujoco, np.zeros(3), quat)


def _inertia(mujoco: Any, m: Any, b: int) -> dict:
    """Mass, CoM and the inertia tensor about the CoM of body b, in its frame (add_body's keywords)."""
    R = _pose(mujoco, np.zeros(3), m.body_iquat[b])[:3, :3]
    return {"mass": float(m.body_mass[b]), "com": m.body_ipos[b].copy(),
            "inertia": R @ np.diag(m.body_inertia[b]) @ R.T}


def _joint_placements(mujoco: Any, m: Any, j: int, placement: np.ndarray) -> tuple:
    """(origin, body_origin) of joint j in add_body's terms, `placement` the body's current frame
    F in its parent's at qpos0. MuJoCo moves F to F T(p) R(a, q - q0) T(-p) (hinge, anchor p),
    F T(a (q - q0)) (slide) or F T(p) R(quat) T(-p) (ball, quat = qpos: qpos0 is the identity),
    with R(a, q - q0) = R(a, q) R(a, -q0); a free joint places the body in the world by qpos
    itself (the body's pos and quat are its qpos0, and its anchor is the body origin)."""
    kind = m.jnt_type[j]
    if kind == mujoco.mjtJoint.mjJNT_FREE:
        return np.eye(4), np.eye(4)
    a, q0, p = m.jnt_axis[j], float(m.qpos0[m.jnt_qposadr[j]]), m.jnt_pos[j]
    if kind == mujoco.mjtJoint.mjJNT_HINGE:
        return placement @ _shift(p), _turn(mujoco, a, -q0) @ _shift(-p)
    if kind == mujoco.mjtJoint.mjJNT_BALL:
        return placement @ _shift(p), _shift(-p)
    return placement, _shift(-q0 * a)


def _limits(mujoco: Any, m: Any, j: int, effort: float, name: str, notes: list) -> dict:
    """A hinge's or slide's range and effort limit; a ball joint's range (a cone) is noted, robodyn's
    spherical joints being unbounded."""
    if _suffixes(mujoco, m, j):
        if m.jnt_limited[j]:
            notes.append(f"joint '{name}': the range of a ball joint (rotation angle at most {m.jnt_range[j, 1]:g} "
                         f"rad) is ignored: robodyn's spherical joints are unbounded")
        return {}
    lower, upper = m.jnt_range[j] if m.jnt_limited[j] else (-np.inf, np.inf)
    return {"lower": float(lower), "upper": float(upper), "effort": float(effort)}


def _add_body(mujoco: Any, m: Any, robot: Any, b: int, names: _Names, effort: np.ndarray, notes: list) -> None:
    """Body b on its joints in sequence (massless bodies between them), or welded without joints."""
    parent = names.body[m.body_parentid[b]]
    placement = _pose(mujoco, m.body_pos[b], m.body_quat[b])  # the body frame in its parent's at qpos0
    inertia = _inertia(mujoco, m, b)
    joints = range(m.body_jntadr[b], m.body_jntadr[b] + m.body_jntnum[b])
    if not joints:
        robot.add_body(names.body[b], parent, joint="fixed", origin=placement, **inertia)
        return
    for j in joints:
        last = j == joints[-1]
        child = names.body[b] if last else names.between[j]
        origin, body_origin = _joint_placements(mujoco, m, j, placement)
        limits = _limits(mujoco, m, j, effort[m.jnt_dofadr[j]], names.joint[j], notes)
        robot.add_body(child, parent, _JOINT_KINDS[mujoco.mjtJoint(m.jnt_type[j]).name], axis=m.jnt_axis[j],
                       origin=origin, body_origin=body_origin, joint_name=names.joint[j], limits=limits,
                       **(inertia if last else {}))
        parent, placement = child, np.eye(4)


def _gravity(mujoco: Any, m: Any) -> np.ndarray:
    """opt.gravity, zero where the model disables gravity."""
    if m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_GRAVITY:
        return np.zeros(3)
    return np.array(m.opt.gravity, dtype=float)


# ---- actuators, motors, friction ----
def _is_motor(mujoco: Any, m: Any, a: int) -> bool:
    """A motor: force = gain ctrl, without bias or activation dynamics."""
    return (m.actuator_gaintype[a] == mujoco.mjtGain.mjGAIN_FIXED
            and m.actuator_biastype[a] == mujoco.mjtBias.mjBIAS_NONE
            and m.actuator_dyntype[a] == mujoco.mjtDyn.mjDYN_NONE)


def _bound(interval: Any, what: str, notes: list) -> float:
    """The largest magnitude of `interval` (robodyn's effort limits are symmetric; an asymmetric
    interval is noted)."""
    lo, hi = (float(x) for x in interval)
    if lo != -hi:
        notes.append(f"{what} [{lo:g}, {hi:g}] is not symmetric: robodyn's effort limit is {max(-lo, hi):g} "
                     f"in both directions")
    return max(abs(lo), abs(hi))


def _motor_force(mujoco: Any, m: Any, a: int, name: str, notes: list) -> float:
    """The largest force of motor a: its force range, and gain times its control range."""
    bounds = [np.inf]
    if m.actuator_forcelimited[a]:
        bounds.append(_bound(m.actuator_forcerange[a], f"actuator '{name}': forcerange", notes))
    if m.actuator_ctrllimited[a] and not m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CLAMPCTRL:
        gain = abs(float(m.actuator_gainprm[a, 0]))
        bounds.append(gain * _bound(m.actuator_ctrlrange[a], f"actuator '{name}': ctrlrange", notes))
    return min(bounds)


def _ignored_actuator(mujoco: Any, m: Any, a: int, name: str) -> str:
    kind = (f"gain {mujoco.mjtGain(m.actuator_gaintype[a]).name[7:].lower()}, "
            f"bias {mujoco.mjtBias(m.actuator_biastype[a]).name[7:].lower()}, "
            f"dynamics {mujoco.mjtDyn(m.actuator_dyntype[a]).name[6:].lower()}, "
            f"transmission {mujoco.mjtTrn(m.actuator_trntype[a]).name[6:].lower()}")
    return (f"actuator '{name}' ({kind}) is ignored: robodyn reads motor actuators on joints (gain fixed, "
            f"bias none, dynamics none); the torques it would apply are inputs tau of robodyn")


def _actuation(mujoco: Any, m: Any, names: _Names, notes: list) -> _Actuation:
    """Gear ratio, effort limit, armature and damping per hinge and slide joint from the actuators
    (and the joints' actuatorfrcrange)."""
    gear, effort = np.ones(m.nv), np.full(m.nv, np.inf)
    armature, damping = np.zeros(m.nv), np.zeros(m.nv)
    motor_of: dict = {}
    for a in range(m.nu):
        name = names.actuator[a]
        if m.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT:
            notes.append(_ignored_actuator(mujoco, m, a, name) + ", its armature and damping too")
            continue
        joint = int(m.actuator_trnid[a, 0])
        if _suffixes(mujoco, m, joint):
            kind = mujoco.mjtJoint(m.jnt_type[joint]).name[6:].lower()
            notes.append(f"actuator '{name}' on the {kind} joint '{names.joint[joint]}' is ignored, its armature and "
                         f"damping too: robodyn reads motors on hinge and slide joints; the torques it would apply "
                         f"are inputs tau of robodyn")
            continue
        j, n = int(m.jnt_dofadr[joint]), float(m.actuator_gear[a, 0])
        for key, value in (("gear", n), ("armature", m.actuator_armature[a]), ("damping", m.actuator_damping[a])):
            if not np.isfinite(value):
                raise ValueError(f"actuator '{name}': {key} must be finite, got {value}")
        # the actuator's rotor and damper act at gear n: n^2 at the joint (MuJoCo's qM and passive force)
        armature[j] += n * n * m.actuator_armature[a]
        damping[j] += n * n * m.actuator_damping[a]
        if not _is_motor(mujoco, m, a) or n == 0.0:
            notes.append(_ignored_actuator(mujoco, m, a, name) + ("" if n else " (gear 0)"))
        elif j in motor_of:
            notes.append(f"actuator '{name}' is ignored: joint '{names.joint[joint]}' has motor '{motor_of[j]}', "
                         f"whose gear and force range robodyn reads")
        else:
            motor_of[j] = name
            gear[j] = n
            effort[j] = abs(n) * _motor_force(mujoco, m, a, name, notes)
    for j in np.flatnonzero(m.jnt_actfrclimited):
        bound = _bound(m.jnt_actfrcrange[j], f"joint '{names.joint[j]}': actuatorfrcrange", notes)
        effort[m.jnt_dofadr[j]] = min(effort[m.jnt_dofadr[j]], bound)
    return _Actuation(gear, effort, armature, damping)


def _free_armature(mujoco: Any, m: Any, names: _Names, notes: list) -> np.ndarray:
    """dof_armature without that of free joints, which is noted: MuJoCo adds it for the linear
    velocity in world axes, whose rate differs from that of robodyn's body-axes velocity by
    omega x v, so B_m would lack a velocity term."""
    B = m.dof_armature.copy()
    free = m.jnt_type[m.dof_jntid] == mujoco.mjtJoint.mjJNT_FREE
    for j in np.unique(m.dof_jntid[free & (B != 0.0)]):
        notes.append(f"joint '{names.joint[j]}': the armature of a free joint is ignored: MuJoCo adds it to the "
                     f"linear velocity in world axes, which robodyn's reflected inertia B_m cannot express")
    B[free] = 0.0
    return B


def _set_motors(mujoco: Any, m: Any, robot: Any, names: _Names, actuation: _Actuation, notes: list) -> None:
    """B_m = diag(armature) exactly: a motor with I_m = armature / n_r^2 on each coordinate with armature
    (a ball joint's armature on each of its three)."""
    B = _free_armature(mujoco, m, names, notes) + actuation.armature
    joint = [names.joint[j] for j in m.dof_jntid]
    for j in np.flatnonzero(~(np.isfinite(B) & (B >= 0.0))):
        raise ValueError(f"joint '{joint[j]}': armature must be finite and non-negative, got {B[j]}")
    driven = np.flatnonzero(B > 0.0)
    with np.errstate(all="ignore"):  # only the joints with armature are checked and used
        I_m = B / actuation.gear**2
    for j in driven[~np.isfinite(I_m[driven])]:
        raise ValueError(f"joint '{joint[j]}': the rotor inertia armature / gear^2 = {B[j]} / "
                         f"{actuation.gear[j]}^2 overflows")
    if driven.size == 0:
        return
    try:  # a motor on each coordinate with armature: theta_m = Gamma q, one row of diag(gear) per motor
        robot.set_motors(I_m[driven], actuation.gear[driven], joints=driven)
    except ValueError as error:  # e.g. gears so far apart that Gamma is numerically singular
        motors = ", ".join(f"'{robot.joint_names[j]}' (gear {actuation.gear[j]:g})" for j in driven)
        raise ValueError(f"joints {motors}: robodyn refuses their motors: {error}") from None


def _set_friction(mujoco: Any, m: Any, robot: Any, names: _Names, actuation: _Actuation, notes: list) -> None:
    """Viscous friction from damping, Coulomb friction from frictionloss (where not disabled); the
    frictionloss of ball and free joints, which robodyn's friction does not take, is noted."""
    flags, bit = m.opt.disableflags, mujoco.mjtDisableBit
    viscous = np.zeros(m.nv) if flags & bit.mjDSBL_DAMPER else m.dof_damping + actuation.damping
    dry = flags & (bit.mjDSBL_FRICTIONLOSS | bit.mjDSBL_CONSTRAINT)
    coulomb = np.zeros(m.nv) if dry else m.dof_frictionloss.copy()
    multi_dof = np.isin(m.jnt_type[m.dof_jntid], [mujoco.mjtJoint.mjJNT_FREE, mujoco.mjtJoint.mjJNT_BALL])
    for j in np.unique(m.dof_jntid[multi_dof & (coulomb != 0.0)]):
        notes.append(f"joint '{names.joint[j]}': the frictionloss of a ball or free joint is ignored: robodyn's "
                     f"Coulomb friction acts on revolute and prismatic joints")
    coulomb[multi_dof] = 0.0
    for j in np.flatnonzero(~((viscous >= 0.0) & (coulomb >= 0.0) & np.isfinite(viscous + coulomb))):
        raise ValueError(f"joint '{robot.joint_names[j]}': damping {viscous[j]} and frictionloss {coulomb[j]} must be "
                         f"finite and non-negative")
    if np.any(viscous) or np.any(coulomb):
        robot.set_friction(viscous=viscous, coulomb=coulomb)


# ---- what robodyn does not model ----
def _passive(mujoco: Any, m: Any, names: _Names) -> list:
    """The passive forces of the model that robodyn does not model, one phrase each."""
    flags, bit = m.opt.disableflags, mujoco.mjtDisableBit
    found = []
    if not flags & bit.mjDSBL_SPRING:
        stiff = [names.joint[j] for j in range(m.njnt) if m.jnt_stiffness[j] or np.any(m.jnt_stiffnesspoly[j])]
        if stiff:
            found.append(f"the stiffness (springs) of joints {_quoted(stiff)}")
        yielding = [names.joint[j] for j in range(m.njnt) if m.jnt_springyield[j] or m.jnt_plasticadr[j] >= 0]
        if yielding:
            found.append(f"the plastic springs of joints {_quoted(yielding)}")
    if not flags & bit.mjDSBL_DAMPER:
        poly = [names.joint[j] for j in range(m.njnt) if np.any(m.dof_dampingpoly[j])]
        poly += [names.actuator[a] for a in range(m.nu) if np.any(m.actuator_dampingpoly[a])]
        if poly:
            found.append(f"the nonlinear damping (dampingpoly) of {_quoted(poly)}")
    gravcomp = [names.body[b] for b in range(m.nbody) if m.body_gravcomp[b]]
    if gravcomp:
        found.append(f"the gravity compensation (gravcomp) of bodies {_quoted(gravcomp)}")
    if m.opt.density or m.opt.viscosity:
        found.append(f"fluid forces (density {m.opt.density:g}, viscosity {m.opt.viscosity:g})")
    return found


def _equality(mujoco: Any, m: Any, names: _Names, e: int, name: str) -> str:
    """'name' (its kind, and the joints of a joint equality, e.g. a URDF <mimic>)."""
    kind = mujoco.mjtEq(m.eq_type[e]).name[5:].lower()
    if m.eq_type[e] != mujoco.mjtEq.mjEQ_JOINT:
        return f"'{name}' ({kind})"
    joints = [names.joint[k] for k in (m.eq_obj1id[e], m.eq_obj2id[e]) if k >= 0]
    return f"'{name}' (joint: {' and '.join(repr(j) for j in joints)})"


def _unmodelled(mujoco: Any, m: Any, names: _Names) -> list:
    """One note per kind of element that robodyn ignores."""
    obj = mujoco.mjtObj
    notes = []
    passive = _passive(mujoco, m, names)
    if passive:
        notes.append("passive forces robodyn does not model are ignored: " + "; ".join(passive))
    if m.ntendon:
        tendons = _mj_names(mujoco, m, obj.mjOBJ_TENDON, m.ntendon, "tendon", set())
        notes.append(f"tendons {_quoted(tendons)} are ignored")
    if m.neq:
        labels = _mj_names(mujoco, m, obj.mjOBJ_EQUALITY, m.neq, "equality", set())
        equalities = ", ".join(_equality(mujoco, m, names, e, labels[e]) for e in range(m.neq))
        notes.append(f"equality constraints {equalities} are ignored: what they couple moves independently in robodyn")
    if m.nflex:
        notes.append(f"{m.nflex} flex (deformable) objects are ignored")
    if m.nplugin:
        notes.append(f"{m.nplugin} engine plugins are ignored")
    return notes


def _report(notes: list, strict: bool) -> None:
    """A ModelWarning per note, or with `strict` one ValueError listing them."""
    if strict and notes:
        raise ValueError("from_mjcf(strict=True) refuses what robodyn does not read exactly: " + "; ".join(notes))
    for note in notes:
        warnings.warn(f"MJCF {note}{_SILENCE}", ModelWarning, stacklevel=4)


# ---- MuJoCo's coordinates (qpos, qvel, qacc, qfrc) and robodyn's (q, qd, qdd, tau) ----
class _Layout(NamedTuple):
    """Where the free-flyer and spherical joints of a model sit in q and in qd (robodyn's order,
    which is MuJoCo's: hinge, slide, ball and free joints in body order, one block each)."""

    nq: int
    nv: int
    free: list       # (q offset, v offset) of each free-flyer joint
    spherical: list  # (q offset, v offset) of each spherical joint


_CONFIGURATION_SIZE = {"Scalar": 1, "FreeFlyer": 7, "Spherical": 4, "Planar": 4, "Rigid": 0}


def _layout(model: Any) -> _Layout:
    """The layout of a model whose joints MuJoCo has (a ValueError for a planar joint or a
    coordinate map, which MuJoCo's qpos cannot hold)."""
    if model.has_coordinate_map:
        raise ValueError("MuJoCo's coordinates: the robot has a coordinate map; MuJoCo's qpos holds one entry "
                         "per hinge and slide joint of the tree")
    free, spherical, iq = [], [], 0
    for i, configuration in enumerate(model.configurations):
        if configuration.name == "Planar":
            name = dict(zip(model.multi_dof_first, model.multi_dof_names))[i]
            raise ValueError(f"MuJoCo's coordinates: joint '{name}' is planar, which MuJoCo has no joint for "
                             f"(hinge, slide, ball and free joints)")
        if configuration.name == "FreeFlyer":
            free.append((iq, i))
        elif configuration.name == "Spherical":
            spherical.append((iq, i))
        iq += _CONFIGURATION_SIZE[configuration.name]
    return _Layout(iq, len(model.configurations), free, spherical)


def _rows(x: Any, name: str, size: int, like: Optional[np.ndarray] = None) -> np.ndarray:
    """`x` as a real, finite float array (size,) or (T, size), copied, with as many rows as `like`;
    a ValueError naming it otherwise."""
    a = _arrays.samples(x, name, size).copy()
    if like is not None and a.shape[:-1] != like.shape[:-1]:
        raise ValueError(f"{name} has shape {a.shape}, expected {like.shape[:-1] + (size,)}")
    return a


def _unit_quaternions(qpos: np.ndarray, layout: _Layout) -> None:
    """MuJoCo's quaternions in qpos normalized in place, as MuJoCo's kinematics normalizes them; a
    ValueError for a zero one."""
    for iq in [iq + 3 for iq, _ in layout.free] + [iq for iq, _ in layout.spherical]:
        norm = np.linalg.norm(qpos[..., iq:iq + 4], axis=-1, keepdims=True)
        if np.any(norm == 0.0):
            raise ValueError(f"qpos: the quaternion qpos[..., {iq}:{iq + 4}] is zero, expected a rotation")
        qpos[..., iq:iq + 4] /= norm


def _rotate(quat_wxyz: np.ndarray, x: np.ndarray, inverse: bool = False) -> np.ndarray:
    """R x (R^T x when `inverse`) for the rotation R of the normalized quaternion (w, x, y, z),
    row-wise: x + 2 w (u x x) + 2 u x (u x x) with u the vector part (of the conjugate for R^T)."""
    q = quat_wxyz / np.linalg.norm(quat_wxyz, axis=-1, keepdims=True)
    w, u = q[..., :1], -q[..., 1:] if inverse else q[..., 1:]
    t = 2.0 * np.cross(u, x)
    return x + w * t + np.cross(u, t)


def from_mujoco_state(model: Any, qpos: Any, qvel: Any) -> tuple:
    """(q, qd) of MuJoCo's (qpos, qvel): quaternions (w, x, y, z) become (x, y, z, w), normalized
    as MuJoCo's kinematics normalizes them, and a free joint's linear velocity in world axes
    R^T v_world (body axes)."""
    layout = _layout(model)
    qpos = _rows(qpos, "qpos", layout.nq)
    qvel = _rows(qvel, "qvel", layout.nv, qpos)
    _unit_quaternions(qpos, layout)
    q, qd = qpos.copy(), qvel.copy()
    for iq, iv in layout.free:
        q[..., iq + 3:iq + 7] = qpos[..., [iq + 4, iq + 5, iq + 6, iq + 3]]
        qd[..., iv:iv + 3] = _rotate(qpos[..., iq + 3:iq + 7], qvel[..., iv:iv + 3], inverse=True)
    for iq, _ in layout.spherical:
        q[..., iq:iq + 4] = qpos[..., [iq + 1, iq + 2, iq + 3, iq]]
    return q, qd


def to_mujoco_state(model: Any, q: Any, qd: Any) -> tuple:
    """(qpos, qvel) of robodyn's (q, qd), the inverse of from_mujoco_state."""
    layout = _layout(model)
    q = _rows(q, "q", layout.nq)
    qd = _rows(qd, "qd", layout.nv, q)
    qpos, qvel = q.copy(), qd.copy()
    for iq, iv in layout.free:
        qpos[..., iq + 3:iq + 7] = q[..., [iq + 6, iq + 3, iq + 4, iq + 5]]
        qvel[..., iv:iv + 3] = _rotate(qpos[..., iq + 3:iq + 7], qd[..., iv:iv + 3])
    for iq, _ in layout.spherical:
        qpos[..., iq:iq + 4] = q[..., [iq + 3, iq, iq + 1, iq + 2]]
    return qpos, qvel


def from_mujoco_acceleration(model: Any, qpos: Any, qvel: Any, qacc: Any) -> np.ndarray:
    """qdd of MuJoCo's qacc at (qpos, qvel): a free joint's a_world = d/dt v_world becomes
    d/dt v_b = R^T a_world - omega x v_b (v_b = R^T v_world, omega its angular velocity)."""
    layout = _layout(model)
    qpos = _rows(qpos, "qpos", layout.nq)
    qvel = _rows(qvel, "qvel", layout.nv, qpos)
    qdd = _rows(qacc, "qacc", layout.nv, qpos)
    for iq, iv in layout.free:
        quat, omega = qpos[..., iq + 3:iq + 7], qvel[..., iv + 3:iv + 6]
        v_b = _rotate(quat, qvel[..., iv:iv + 3], inverse=True)
        qdd[..., iv:iv + 3] = _rotate(quat, qdd[..., iv:iv + 3], inverse=True) - np.cross(omega, v_b)
    return qdd


def to_mujoco_acceleration(model: Any, q: Any, qd: Any, qdd: Any) -> np.ndarray:
    """qacc of robodyn's qdd at (q, qd), the inverse of from_mujoco_acceleration:
    a_world = R (d/dt v_b + omega x v_b)."""
    layout = _layout(model)
    q = _rows(q, "q", layout.nq)
    qd = _rows(qd, "qd", layout.nv, q)
    qacc = _rows(qdd, "qdd", layout.nv, q)
    for iq, iv in layout.free:
        quat, v_b, omega = q[..., [iq + 6, iq + 3, iq + 4, iq + 5]], qd[..., iv:iv + 3], qd[..., iv + 3:iv + 6]
        qacc[..., iv:iv + 3] = _rotate(quat, qacc[..., iv:iv + 3] + np.cross(omega, v_b))
    return qacc


def from_mujoco_force(model: Any, qpos: Any, qfrc: Any) -> np.ndarray:
    """tau of a MuJoCo generalized force qfrc at qpos: a free joint's force in world axes becomes
    R^T f (body axes), so that tau . qd = qfrc . qvel."""
    layout = _layout(model)
    qpos = _rows(qpos, "qpos", layout.nq)
    tau = _rows(qfrc, "qfrc", layout.nv, qpos)
    for iq, iv in layout.free:
        tau[..., iv:iv + 3] = _rotate(qpos[..., iq + 3:iq + 7], tau[..., iv:iv + 3], inverse=True)
    return tau


def to_mujoco_force(model: Any, q: Any, tau: Any) -> np.ndarray:
    """qfrc of robodyn's tau at q, the inverse of from_mujoco_force: f = R tau_linear."""
    layout = _layout(model)
    q = _rows(q, "q", layout.nq)
    qfrc = _rows(tau, "tau", layout.nv, q)
    for iq, iv in layout.free:
        qfrc[..., iv:iv + 3] = _rotate(q[..., [iq + 6, iq + 3, iq + 4, iq + 5]], qfrc[..., iv:iv + 3])
    return qfrc
