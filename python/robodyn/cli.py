"""The robodyn command line.

    robodyn inspect ROBOT [--root R] [--tip T] [--lock J1,J2] [--no-friction] [--no-bounds]
    robodyn bench [robodyn_bench arguments]       (also the robodyn_bench console script)
    robodyn simulate ROBOT [--t-final 5] [--dt 1e-3] [--control pdgravity] [--q0 Q1,Q2,...]
                     [--q-ref Q1,Q2,...] [--root R] [--tip T] [--lock J1,J2] [--no-friction]
                     [--out run.csv] [--plot run.png] [--animate run.html]
    robodyn demo [--out demo] [--nodes 81] [--energy-duration T]
    robodyn view ROBOT [--q Q1,Q2,...] [--port 8080] [--root R] [--tip T] [--lock J1,J2]
    robodyn torques | scale | optimize ROBOT [--q0 ...] [--q1 ...] [--duration T]
                     [--tau-max T1,T2,...] [--objective time | energy] [--root ...] ...
    robodyn excite ROBOT --duration 10 [--harmonics 5] [--rate 1000] [--friction viscous,coulomb]
                     [--motors] [--q-lower ...] [--q-upper ...] [--qd-max ...] [--tau-max ...]
                     [--criterion sphericity|log_det] [--seed 0] [--max-iter 500] [--out excitation.csv]
    robodyn identify ROBOT data.csv [--friction viscous,coulomb] [--motors] [--method ols|wls|physical]
                     [--cutoff HZ] [--out identified.urdf | identified.robodyn]

ROBOT is a built-in model (robodyn.models), a robot of example-robot-data by name (panda, ur5,
..., robodyn.models.EXAMPLE_ROBOTS), a URDF file, an MJCF file (.xml, .mjcf), or a model saved
by Robot.save (.robodyn). ``excite`` writes the excitation trajectory of most information
(robodyn.identification.excitation) as CSV, t, q_*, qd_*, qdd_* and the torques tau_* of the
robot's own model, each column per joint (q_<joint>); ``identify`` reads such a table of
measurements, t, q_<joint> or q1..qN, tau_<joint> or tau1..tauN, optionally qd_* and qdd_*
(without them, both are derived from q), and prints the base parameters
(robodyn.identification.identify, docs/identification.md). ``inspect``
prints a robot's joints, masses, the leaves of its tree, its friction, M(q) and g(q) at its home
configuration, the structure of M and g and the bounds on the dynamic terms (robodyn.analysis);
for a robot with free-flyer, spherical or planar joints also nq and nv, those joints and the
centre of mass at the neutral configuration (the structure and bounds do not apply to it);
``bench`` runs the compiled microbenchmark installed with the package; ``view`` serves the live
viewer (robodyn.viz, the [viz] extra) on 127.0.0.1 until Ctrl-C.
"""

import argparse
import inspect
import os
import re
import signal
import sys
import threading
import time
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import NamedTuple, Optional

import numpy as np

from . import _core, _multi_dof, analysis, models
from ._names import unknown
from .errors import ModelWarning
from .models import example_robots_dir
from .robot import Robot

MJCF_SUFFIXES = (".xml", ".mjcf")
MODEL_SUFFIX = ".robodyn"  # robodyn's binary model format (Robot.save, Robot.load)
ROBOT_HELP = ("a built-in model, an example-robot-data robot (panda, ur5, ...: robodyn.models.names()), "
              "a URDF file, an MJCF file (.xml, .mjcf) or a saved model (.robodyn)")


class UsageError(Exception):
    """A bad command line: printed without a traceback, exit status 2."""


# ---- loading a robot: one helper for every command ----
class UrdfTree(NamedTuple):
    """The names of a URDF file and its tree: the parent link of each child link."""

    links: list
    joints: list
    parent: dict


def urdf_tree(path: Path) -> Optional[UrdfTree]:
    """The links, joints and link tree of a URDF file; None when it is no XML (the loader then
    says what is wrong)."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError):
        return None
    joints = root.findall("joint")
    ends = [(j.find("parent"), j.find("child")) for j in joints]
    parent = {child.get("link"): up.get("link") for up, child in ends if up is not None and child is not None}
    return UrdfTree([link.get("name") for link in root.findall("link")], [j.get("name") for j in joints], parent)


def _not_a_file(path: Path) -> str:
    """Why `path` cannot be read as a robot file."""
    if not path.exists():
        return "no such file"
    return "a directory" if path.is_dir() else "not a regular file"


def robot_source(spec: str) -> tuple:
    """What a ROBOT argument names: ("built-in", None), ("example-robot-data", its URDF),
    ("URDF", path), ("MJCF", path) or ("model", path) (Robot.save's format); a UsageError, closest
    names first, when it names nothing."""
    if spec in models.names():
        path = models.example_robot_urdf(spec)
        return ("built-in", None) if path is None else ("example-robot-data", path)
    path = Path(spec)
    if not path.is_file():
        raise UsageError(f"'{spec}' is neither a model nor a robot file ({_not_a_file(path)}); "
                         f"{models.choices(spec)}")
    if not os.access(path, os.R_OK):
        raise UsageError(f"'{spec}': the file is not readable (permissions)")
    suffix = path.suffix.lower()
    if suffix == MODEL_SUFFIX:
        return "model", path
    return ("MJCF", path) if suffix in MJCF_SUFFIXES else ("URDF", path)


def _check_urdf_names(path: Path, options: dict) -> None:
    """--root, --tip and --lock name links and joints of the URDF file: else a UsageError listing
    the valid names, the closest first."""
    tree = urdf_tree(path)
    if tree is None:
        return
    for option, key in (("--root", "root"), ("--tip", "tip")):
        if key in options and options[key] not in tree.links:
            raise UsageError(f"{option}: {unknown('link', options[key], tree.links)}")
    for name in options.get("locked_joints", ()):
        if name not in tree.joints:
            raise UsageError(f"--lock: {unknown('joint', name, tree.joints)}")


def load_robot(spec: str, root: Optional[str] = None, tip: Optional[str] = None,
               locked_joints: Optional[list] = None, friction: bool = True) -> Robot:
    """The robot of a ROBOT argument (robot_source). root, tip and locked_joints (None: the file's
    whole tree, no joint locked, or an example-robot-data robot's defaults) as Robot.from_urdf takes
    them; friction=False leaves out the friction of the file."""
    kind, path = robot_source(spec)
    chain = {key: value for key, value in (("root", root), ("tip", tip), ("locked_joints", locked_joints))
             if value is not None}
    if chain and kind in ("built-in", "MJCF", "model"):
        other = {"built-in": "built-in models", "MJCF": "MJCF files", "model": "saved models"}[kind]
        raise UsageError(f"--root, --tip and --lock apply to URDF files and example-robot-data robots, not to {other}")
    if kind == "built-in":
        return _build_builtin(spec)
    if kind in ("URDF", "example-robot-data"):
        _check_urdf_names(path, chain)
    try:
        if kind == "model":
            return _saved_model(path, friction)
        if kind == "MJCF":
            return Robot.from_mjcf(path, friction=friction)
        if kind == "example-robot-data":
            return models.get(spec, friction=friction, **chain)
        return Robot.from_urdf(path, friction=friction, **chain)
    except ValueError as error:
        raise UsageError(f"{spec}: {error}") from None


def _saved_model(path, friction):
    """The robot saved by Robot.save at `path`; friction=False sets its friction to zero."""
    robot = Robot.load(path)
    if not friction:
        robot.set_friction()
    return robot


def _build_builtin(name):
    builder = getattr(models, name)
    required = [p.name for p in inspect.signature(builder).parameters.values() if p.default is p.empty]
    if required:
        raise UsageError(f"model '{name}' needs {', '.join(required)}: build it in Python, rd.models.{name}(...)")
    return builder()


def add_robot_arguments(parser: argparse.ArgumentParser) -> None:
    """ROBOT and the options that shape it: --root, --tip, --lock, --no-friction."""
    parser.add_argument("robot", help=ROBOT_HELP)
    parser.add_argument("--root", help="URDF link where the chain starts (default: the URDF root)")
    parser.add_argument("--tip", help="URDF link where the chain ends, the end effector (default: the whole tree)")
    parser.add_argument("--lock", metavar="J1,J2",
                        help="URDF joints welded at q = 0 (replaces an example-robot-data robot's default; "
                             "--lock= locks none)")
    parser.add_argument("--no-friction", action="store_true",
                        help="leave out the friction of the file (URDF <dynamics>, MJCF damping and frictionloss, "
                             "a saved model's)")


def robot_from_args(args: argparse.Namespace) -> Robot:
    """The robot of a command's parsed add_robot_arguments."""
    locked = None if args.lock is None else [j for j in args.lock.split(",") if j]
    return load_robot(args.robot, root=args.root, tip=args.tip, locked_joints=locked, friction=not args.no_friction)


# ---- inspect ----
def home_configuration(lower, upper):
    """q = 0 where 0 lies within the limits, else the mid-range (the finite bound if one is
    infinite). Returns (q, moved), moved[i] telling which joints left 0."""
    inside = (lower <= 0.0) & (upper >= 0.0)
    low = np.where(np.isfinite(lower), lower, np.where(np.isfinite(upper), upper, 0.0))
    high = np.where(np.isfinite(upper), upper, low)
    return np.where(inside, 0.0, 0.5 * (low + high)), ~inside


def home(robot):
    """The home configuration (nq,) of `robot` and which coordinates left 0 (home_configuration
    on the revolute and prismatic coordinates; the multi-dof joints at their neutral element)."""
    limits = robot.limits
    q_one_dof, moved = home_configuration(limits.lower, limits.upper)
    if robot.nq == robot.nv:
        return q_one_dof, moved
    q = robot.neutral()
    multi = _multi_dof.coordinates(robot.model)
    offsets = _multi_dof.configuration_offsets(robot.model)
    for i in range(robot.nv):
        if i not in multi:
            q[offsets[i]] = q_one_dof[i]
    moved[list(multi)] = False
    return q, moved


def joint_axes(robot, q):
    """Joint axes in the base frame at q: the angular (revolute) or linear (prismatic) column
    of each joint in the Jacobian of the body it moves."""
    axes = []
    for i, (body, kind) in enumerate(zip(robot.body_names, robot.joint_types)):
        column = robot.jacobian(q, frame=body)[:, i]
        axes.append(column[3:] if kind == "revolute" else column[:3])
    return np.array(axes)


def _num(x):
    """A number with 6 significant digits, no negative zero."""
    return f"{x + 0.0:.6g}"


def _table(rows, header=None):
    """Left-aligned first column, right-aligned others, two spaces apart."""
    rows = ([header] if header else []) + rows
    widths = [max(len(row[k]) for row in rows) for k in range(len(rows[0]))]
    lines = []
    for row in rows:
        cells = [row[0].ljust(widths[0])] + [cell.rjust(w) for cell, w in zip(row[1:], widths[1:])]
        lines.append("  " + "  ".join(cells).rstrip())
    return lines


def _matrix(A):
    """Rows of A; entries below 1e-12 of the largest are shown as 0 (round-off)."""
    A = np.where(np.abs(A) <= 1e-12 * max(np.abs(A).max(), 1.0), 0.0, A)
    cells = [[_num(x) for x in row] for row in np.atleast_2d(A)]
    width = max(len(c) for row in cells for c in row)
    return ["  [" + "  ".join(c.rjust(width) for c in row) + "]" for row in cells]


def _joints(robot, q):
    limits = robot.limits
    rows = [[name, kind, "(" + ", ".join(_num(round(a, 12)) for a in axis) + ")", _num(limits.lower[i]),
             _num(limits.upper[i]), _num(limits.velocity[i]), _num(limits.effort[i])]
            for i, (name, kind, axis) in enumerate(zip(robot.joint_names, robot.joint_types, joint_axes(robot, q)))]
    header = ["name", "type", "axis", "lower", "upper", "velocity", "effort"]
    title = "joints (axis in the base frame at home; limits in rad or m, rad/s or m/s, N m or N)"
    return [title] + _table(rows, header)


def _masses(robot):
    rows = [[name, _num(m)] for name, m in zip(robot.body_names, robot.masses)] + [["total", _num(robot.total_mass)]]
    return ["link masses [kg] (fixed links merged)"] + _table(rows)


def _multi_dof_joints(robot):
    """The multi-dof joints and the centre of mass at the neutral configuration (a floating base
    has no home but its neutral pose); nothing for a robot of 1-dof joints."""
    if not robot.multi_dof_joints:
        return []
    model = robot.model
    joints = ", ".join(f"{name} ({_multi_dof.KINDS[model.configurations[first]]})"
                       for name, first in zip(model.multi_dof_names, model.multi_dof_first))
    com = ", ".join(_num(x) for x in robot.center_of_mass(robot.neutral()))
    return [f"multi-dof joints: {joints}; q has nq = {robot.nq} entries (quaternions x, y, z, w; planar x, y, "
            f"cos, sin), velocities nv = {robot.nv}",
            f"centre of mass at the neutral configuration: ({com}) m"]


def _home(robot, q, moved):
    if moved.any():
        names = ", ".join(np.asarray(robot.joint_names)[moved])
        line = f"home configuration: q = 0 except the mid-range of the limits for {names} (0 is outside)"
    else:
        line = "home configuration: q = 0 (within all joint limits)"
    return [line, "  q = [" + ", ".join(_num(x) for x in q) + "]"]


def _dynamics(robot, q):
    M = robot.mass_matrix(q)
    eig = np.linalg.eigvalsh(M)
    return (["M(q) at home [kg m^2, kg m, kg]"] + _matrix(M)
            + [f"  eigenvalues in [{_num(eig[0])}, {_num(eig[-1])}], condition number {_num(eig[-1] / eig[0])}", ""]
            + ["g(q) at home [N m or N]"] + _matrix(robot.gravity_torque(q)[np.newaxis, :]))


def _structure(robot):
    if robot.multi_dof_joints:
        try:
            analysis.coupling_structure(robot)
        except ValueError as error:
            return ["inertial couplings of M(q) and gravity structure", f"  not computed: {error}"]
    gs = analysis.gravity_structure(robot)
    return (["inertial couplings of M(q) (mij(qk, ...): depends on those q; mij: constant; 0: identically zero)"]
            + ["  " + row for row in str(analysis.coupling_structure(robot)).splitlines()]
            + ["", "gravity g(q)" + (": balanced, g = 0 for every q" if gs.balanced else ""), "  " + str(gs)])


def _bounds(robot):
    title = ("bounds over the joint limits (unlimited revolute joints: a full turn; unlimited prismatic joints: "
             "growth terms; quick search, certified bounds)")
    try:
        bounds = analysis.dynamic_bounds(robot, samples=40)
    except ValueError as error:
        return [title, f"  not computed: {error}"]
    return [title] + ["  " + row for row in str(bounds).splitlines()]


def frame_parents(robot, tree=None):
    """{frame: its parent frame} for every frame but the base. From the URDF's joints when the
    robot came from a URDF file (`tree`, a UrdfTree); else from the model's body tree (its parent
    bodies and the body each frame is welded to), where a frame welded to a body hangs off it."""
    model = robot.model
    frames, body_of, parent_body = model.frame_names, model.frame_bodies, model.parents
    if tree is not None:
        return {f: tree.parent[f] for f in frames[1:] if tree.parent.get(f) in frames}
    names = [frames[0]] + robot.body_names  # the frame of body b is names[b + 1], the base's names[0]
    parents = {}
    for frame, b in zip(frames[1:], body_of[1:]):
        is_body = b >= 0 and frame == names[b + 1]
        parents[frame] = names[parent_body[b] + 1] if is_body else names[b + 1]
    return parents


def tree_leaves(robot, tree=None):
    """The frames without children (frame_parents), in frame order: the candidates for the end effector."""
    parents = frame_parents(robot, tree)
    has_children = set(parents.values())
    return [f for f in robot.frame_names[1:] if f not in has_children]


def _leaves(robot, tree):
    ee = robot.end_effector
    leaves = tree_leaves(robot, tree)
    title = ("leaves of the kinematic tree (frames without children, the candidates for the end effector; "
             "choose with --tip (URDF) or robot.end_effector = NAME)")
    lines = [f"  {leaf}" + ("  (end effector)" if leaf == ee else "") for leaf in leaves]
    return [title] + lines + ([] if ee in leaves else [f"  end effector '{ee}' is not a leaf"])


# where a robot's friction comes from, and the loader call that leaves it out
URDF_FRICTION = ("the URDF's <dynamics damping friction> tags", "Robot.from_urdf(..., friction=False)")
FRICTION_SOURCES = {"URDF": URDF_FRICTION, "example-robot-data": URDF_FRICTION,
                    "MJCF": ("the MJCF's damping and frictionloss", "Robot.from_mjcf(..., friction=False)")}


def _friction(robot, kind):
    """The joint friction a file brought, and how to leave it out; nothing when there is none."""
    f = robot.friction
    if not (f.viscous.any() or f.coulomb.any() or f.coulomb_negative.any()):
        return []
    origin, off = FRICTION_SOURCES.get(kind, ("the model", "robot.set_friction()"))
    title = (f"joint friction from {origin}, in inverse and forward dynamics (viscous in N m s/rad or N s/m, "
             f"Coulomb in N m or N; turn it off: --no-friction, or {off})")
    rows = [[name, _num(f.viscous[i]), _num(f.coulomb[i]), _num(f.coulomb_negative[i])]
            for i, name in enumerate(robot.joint_names)]
    return [title] + _table(rows, ["joint", "viscous", "Coulomb (v > 0)", "Coulomb (v < 0)"])


def summary(robot, label, bounds=True, source=("built-in", None)):
    """The text printed by `robodyn inspect`; `label` names a robot that has no name; `bounds`
    adds the bounds on the dynamic terms; `source` is robot_source's (kind, path) of the robot."""
    kind, path = source
    tree = urdf_tree(path) if kind in ("URDF", "example-robot-data") else None
    q, moved = home(robot)
    sizes = f" (nq = {robot.nq}, nv = {robot.nv})" if robot.nq != robot.nv else ""
    header = (f"{robot.name or label}: {robot.dof} dof{sizes}, total mass {_num(robot.total_mass)} kg, "
              f"gravity ({', '.join(_num(x) for x in robot.gravity)}) m/s^2, end effector '{robot.end_effector}'")
    sections = [[header], _multi_dof_joints(robot), _joints(robot, q), _masses(robot), _leaves(robot, tree),
                _friction(robot, kind), _home(robot, q, moved), _dynamics(robot, q),
                _structure(robot)] + ([_bounds(robot)] if bounds else [])
    return "\n\n".join("\n".join(lines) for lines in sections if lines)


# ---- bench ----
def bench_executable():
    """<robodyn package dir>/bin/robodyn_bench, installed beside the compiled module (in an
    editable install the Python sources live elsewhere)."""
    return Path(_core.__file__).resolve().parent / "bin" / ("robodyn_bench.exe" if os.name == "nt" else "robodyn_bench")


BENCH_CHAINS = "2,7,15,30,60"  # robodyn_bench's default random chains


def bench_arguments(args, robots_dir):
    """`args` for robodyn_bench; when they name no robot (NAME=PATH or --panda), Panda with its
    fingers locked and UR5 from example-robot-data go first, if installed, followed by the
    benchmark's random chains."""
    names_robot = any(a == "--panda" or (not a.startswith("-") and "=" in a) for a in args)
    if names_robot or robots_dir is None:
        return list(args)
    panda, ur5 = (robots_dir / models.EXAMPLE_ROBOTS[name].urdf for name in ("panda", "ur5"))
    defaults = []
    if panda.is_file():
        defaults += ["--lock", ",".join(models.EXAMPLE_ROBOTS["panda"].locked_joints), f"panda={panda}"]
    if ur5.is_file():
        defaults += [f"ur5={ur5}"]
    if defaults and "--chains" not in args:
        defaults += ["--chains", BENCH_CHAINS]
    return defaults + list(args)


def bench_main(argv=None):
    """Replaces this process by robodyn_bench with the arguments passed through."""
    args = sys.argv[1:] if argv is None else list(argv)
    exe = bench_executable()
    if not exe.is_file():
        print(f"robodyn bench: the benchmark executable is not installed ({exe})", file=sys.stderr)
        return 2
    os.execv(exe, [str(exe)] + bench_arguments(args, example_robots_dir()))


# ---- simulate ----
SIMULATION_CONTROLS = ("none", "pd", "pdgravity")


def start_offset(q_ref, lower, upper, prismatic):
    """The default start of `robodyn simulate`: q_ref with each joint moved by 0.2 rad (prismatic:
    0.05 m) up, or down where that leaves the limits, so that the controller has an error to remove."""
    step = np.where(prismatic, 0.05, 0.2)
    return np.where(q_ref + step <= upper, q_ref + step, np.maximum(q_ref - step, lower))


def simulate_main(args):
    """`robodyn simulate`: the robot from q0 at rest under zero torque, PD or PD + gravity
    compensation towards q_ref (default: home, q = 0 or the mid-range of the limits where 0 lies
    outside them; default q0: q_ref offset by start_offset), with gains scaled to the robot,
    Kp = omega^2 diag(M(q_ref)) and Kd = 2 omega diag(M(q_ref)) (critical damping of each joint
    alone); writes t, q, qd (, z), tau and energy as CSV."""
    from . import control, simulation

    try:
        robot = robot_from_args(args)
        limits = robot.limits
        home, _ = home_configuration(limits.lower, limits.upper)
        q_ref = home if args.q_ref is None else _values(args.q_ref, "--q-ref", robot.dof, repeat=False)
        prismatic = np.array([kind == "prismatic" for kind in robot.joint_types], dtype=bool)
        q0 = (start_offset(q_ref, limits.lower, limits.upper, prismatic) if args.q0 is None
              else _values(args.q0, "--q0", robot.dof, repeat=False))
        inertia = np.diag(robot.mass_matrix(q_ref))
        Kp, Kd = args.omega**2 * inertia, 2.0 * args.omega * inertia
        controller = {"none": None, "pd": control.PD(Kp, Kd, q_ref), "pdgravity": control.PDGravity(Kp, Kd, q_ref)}
        controller = controller[args.control]
        res = simulation.simulate(robot, np.concatenate([q0, np.zeros(robot.dof)]), args.t_final, dt=args.dt,
                                  control=controller, method=args.method)
    except (UsageError, ValueError) as error:
        print(f"robodyn simulate: {error}", file=sys.stderr)
        return 2
    names = robot.joint_names
    columns = (["t"] + [f"q_{n}" for n in names] + [f"qd_{n}" for n in names]
               + [f"z_{n}" for n in names][:res.x.shape[1] - 2 * robot.dof] + [f"tau_{n}" for n in names] + ["energy"])
    table = np.column_stack([res.t, res.x, res.u, res.energy])
    if args.out:
        np.savetxt(args.out, table, delimiter=",", header=",".join(columns), comments="", fmt="%.10g")
    towards = "" if args.control == "none" else f" towards q_ref = [{', '.join(_num(v) for v in q_ref)}]"
    print(f"{robot.name or args.robot}: {args.t_final:g} s, {res.stats.steps} steps ({args.method}), control "
          f"{args.control} from q0 = [{', '.join(_num(v) for v in q0)}]{towards}; "
          f"q(t_final) = [{', '.join(_num(v) for v in res.x[-1, :robot.dof])}], "
          f"energy {_num(res.energy[0])} -> {_num(res.energy[-1])} J")
    if args.plot:
        try:
            res.plot(args.plot)
        except ImportError as error:
            print(f"robodyn simulate: {error}", file=sys.stderr)
            return 2
    if args.animate:
        try:
            print(f"wrote {res.animate(args.animate, robot)}")
        except (ImportError, ValueError) as error:
            print(f"robodyn simulate: {error}", file=sys.stderr)
            return 2
    return 0


def _add_simulate_parser(commands):
    run = commands.add_parser("simulate", help="simulate a robot under zero torque, PD or PD + gravity compensation")
    add_robot_arguments(run)
    run.add_argument("--t-final", type=float, default=5.0, help="duration [s] (default 5)")
    run.add_argument("--dt", type=float, default=1e-3, help="step and output interval [s] (default 1e-3)")
    run.add_argument("--method", choices=("rk4", "rk45"), default="rk4", help="integrator (default rk4)")
    run.add_argument("--control", choices=SIMULATION_CONTROLS, default="pdgravity",
                     help="zero torque, PD or PD + gravity compensation towards --q-ref (default pdgravity)")
    run.add_argument("--omega", type=float, default=10.0,
                     help="closed-loop natural frequency [rad/s]: Kp = omega^2 M_ii, Kd = 2 omega M_ii (default 10)")
    run.add_argument("--q0", metavar="Q1,Q2,...",
                     help="initial joint positions, at rest (default: q_ref with each joint moved by 0.2 rad or "
                          "0.05 m within its limits)")
    run.add_argument("--q-ref", metavar="Q1,Q2,...",
                     help="the PD reference (default: home, q = 0 or the mid-range where 0 is outside the limits)")
    run.add_argument("--out", metavar="run.csv", help="write t, q, qd, tau, energy as CSV")
    run.add_argument("--plot", metavar="run.png", help="plot q, tau and energy (needs matplotlib)")
    run.add_argument("--animate", metavar="run.html",
                     help="animate the motion: .html (self-contained, #t=1.5 seeks), .gif or .mp4 (needs robodyn[viz])")


# ---- motions: demo, torques, scale, optimize ----
MOTION_PROFILES = ("cubic", "quintic")


def _values(text, name, n, repeat=True):
    """Comma-separated numbers for the n joints; a single number is repeated (when `repeat`)."""
    try:
        values = np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise UsageError(f"{name} must be comma-separated numbers, got '{text}'") from None
    if repeat and values.size == 1:
        values = np.full(n, values[0])
    if values.size != n:
        raise UsageError(f"{name} has {values.size} values, the robot has {n} joints")
    return values


def motion_task(args, robot):
    """(q0, q1, duration, tau_max) of a motion command. planar_2r defaults to De Luca's task
    (robodyn.demo.LECTURE); other robots start at home, need --q1, last 1 s and use their effort
    limits (tau_max None when some are unknown)."""
    from .demo import LECTURE

    lecture = args.robot == "planar_2r"
    home, _ = home_configuration(robot.limits.lower, robot.limits.upper)
    q0 = _values(args.q0, "--q0", robot.dof) if args.q0 else (np.array(LECTURE["q_start"]) if lecture else home)
    if args.q1:
        q1 = _values(args.q1, "--q1", robot.dof)
    elif lecture:
        q1 = np.array(LECTURE["q_goal"])
    else:
        raise UsageError("give the goal configuration --q1 (only planar_2r has a default, the lecture's task)")
    duration = args.duration if args.duration else (LECTURE["duration"] if lecture else 1.0)
    if args.tau_max:
        tau_max = _values(args.tau_max, "--tau-max", robot.dof)
    elif lecture:
        tau_max = np.array(LECTURE["tau_max"])
    else:
        effort = robot.limits.effort
        tau_max = effort if np.all(np.isfinite(effort)) else None
    return q0, q1, duration, tau_max


def _motion_profile(args, q0, q1, duration):
    from . import trajectory
    return getattr(trajectory, args.profile)(q0, q1, duration)


def _peaks(names, tau, t, tau_max, label="tau"):
    """Lines: the largest |tau_i| of each joint, when, and against its limit."""
    lines = []
    for i, name in enumerate(names):
        k = int(np.abs(tau[:, i]).argmax())
        violated = tau_max is not None and abs(tau[k, i]) > tau_max[i] * (1 + 1e-6)  # beyond the solver's tolerance
        limit = "" if tau_max is None else f" (limit {_num(tau_max[i])}" + (", VIOLATED)" if violated else ")")
        lines.append(f"  max |{label}| of {name}: {_num(abs(tau[k, i]))} at t = {_num(t[k])} s{limit}")
    return lines


def _write_csv(path, robot, t, q, qd, qdd, tau, extra=()):
    """t, q, qd, qdd, tau (and extra (name, (T, N)) pairs) per joint as CSV."""
    names = robot.joint_names
    blocks = [("q", q), ("qd", qd), ("qdd", qdd), ("tau", tau)] + list(extra)
    columns = ["t"] + [f"{label}_{n}" for label, _ in blocks for n in names]
    table = np.column_stack([t] + [values for _, values in blocks])
    np.savetxt(path, table, delimiter=",", header=",".join(columns), comments="", fmt="%.10g")


def _outputs(args, command, robot, motion, tau_max, title, extra=()):
    """--out (CSV, with the `extra` (name, (T, N)) columns) and --plot (PNG) of one motion; 2 when
    the plot needs matplotlib and it is missing, else 0."""
    if args.out:
        _write_csv(args.out, robot, motion.t, motion.q, motion.qd, motion.qdd, motion.tau, extra)
    if args.plot:
        from . import demo
        try:
            demo.plot_torques([motion], np.full(robot.dof, np.inf) if tau_max is None else tau_max, Path(args.plot),
                              title)
        except ImportError as error:
            print(f"robodyn {command}: {error}", file=sys.stderr)
            return 2
    return 0


def torques_main(args):
    """`robodyn torques`: tau and g along a rest-to-rest cubic or quintic (inverse dynamics)."""
    try:
        robot = robot_from_args(args)
        q0, q1, duration, tau_max = motion_task(args, robot)
        traj = _motion_profile(args, q0, q1, duration)
    except (UsageError, ValueError) as error:
        print(f"robodyn torques: {error}", file=sys.stderr)
        return 2
    t = traj.times(args.samples)
    q, qd, qdd = traj.sample(t)
    tau, g = robot.inverse_dynamics(q, qd, qdd), robot.gravity_torque(q)
    print(f"{robot.name or args.robot}: {args.profile} from q = [{', '.join(_num(v) for v in q0)}] to "
          f"[{', '.join(_num(v) for v in q1)}] in {_num(duration)} s, {args.samples} samples")
    shown = np.unique(np.linspace(0, t.size - 1, min(t.size, 11)).round().astype(int))
    header = ["t [s]"] + [f"tau_{n}" for n in robot.joint_names] + [f"g_{n}" for n in robot.joint_names]
    rows = [[_num(t[k])] + [_num(v) for v in tau[k]] + [_num(v) for v in g[k]] for k in shown]
    print("\n".join(_table(rows, header)))
    print("\n".join(_peaks(robot.joint_names, tau, t, tau_max) + _peaks(robot.joint_names, g, t, None, "g")))
    from . import demo
    return _outputs(args, "torques", robot, demo.Motion(args.profile, t, q, qd, qdd, tau, g, 0.0), tau_max,
                    f"{robot.name or args.robot}: {args.profile} in {_num(duration)} s", [("g", g)])


def scale_main(args):
    """`robodyn scale`: the smallest uniform time scaling k of a cubic or quintic under torque limits."""
    from . import time_scaling
    try:
        robot = robot_from_args(args)
        q0, q1, duration, tau_max = motion_task(args, robot)
        if tau_max is None:
            raise UsageError("the robot's effort limits are unknown: give --tau-max")
        tau_min = None if args.tau_min is None else _values(args.tau_min, "--tau-min", robot.dof)
        traj = _motion_profile(args, q0, q1, duration)
        t = traj.times(args.samples)
        q, qd, qdd = traj.sample(t)
        tau, g = robot.inverse_dynamics(q, qd, qdd), robot.gravity_torque(q)
        found = time_scaling.active_constraint(tau, g, tau_max, tau_min)
    except (UsageError, ValueError) as error:
        print(f"robodyn scale: {error}", file=sys.stderr)
        return 2
    print(f"{robot.name or args.robot}: {args.profile} in T = {_num(duration)} s, limits tau_max = "
          f"[{', '.join(_num(v) for v in tau_max)}]" + ("" if tau_min is None else
                                                        f", tau_min = [{', '.join(_num(v) for v in tau_min)}]"))
    print("\n".join(_peaks(robot.joint_names, tau, t, tau_max)))
    if found.sample < 0:
        print("  the motion has no dynamic part (tau = g): any speed meets the limits")
        return 0
    k = found.factor
    verdict = "slow down" if k > 1 else "could be faster"
    print(f"minimum uniform time scaling k = {_num(k)} ({verdict}): T' = k T = {_num(k * duration)} s")
    print(f"  decided by {robot.joint_names[found.joint]} at t = {_num(t[found.sample])} s "
          f"(t_s = {_num(k * t[found.sample])} s), {found.side} limit {_num(found.limit)}")
    tau_s = time_scaling.scaled_torque(tau, g, k)
    print("\n".join(_peaks(robot.joint_names, tau_s, k * t, tau_max, "tau_s")))
    if robot.friction.viscous.any() or robot.friction.coulomb.any():
        print("  note: the robot has friction, which the scaling law (tau - g)/k^2 + g neglects")
    return 0


def optimize_main(args):
    """`robodyn optimize`: the minimum-time or minimum-energy motion (robodyn.optimal, IPOPT)."""
    from . import optimal, time_scaling
    try:
        robot = robot_from_args(args)
        q0, q1, duration, tau_max = motion_task(args, robot)
        qd_max = None if args.qd_max is None else _values(args.qd_max, "--qd-max", robot.dof)
        if args.objective == "time":
            if tau_max is None:
                raise UsageError("minimum time needs torque limits: give --tau-max")
            result = optimal.minimum_time(robot, q0, q1, tau_max, qd_max=qd_max, nodes=args.nodes)
        else:
            result = optimal.minimum_energy(robot, q0, q1, duration, tau_max=tau_max, qd_max=qd_max, nodes=args.nodes)
    except (UsageError, ValueError, ImportError) as error:
        print(f"robodyn optimize: {error}", file=sys.stderr)
        return 2
    stats = result.solver_stats
    print(f"{robot.name or args.robot}: minimum {args.objective} from q = [{', '.join(_num(v) for v in q0)}] to "
          f"[{', '.join(_num(v) for v in q1)}]" + ("" if tau_max is None else
                                                   f", tau_max = [{', '.join(_num(v) for v in tau_max)}]"))
    print(f"  T = {_num(result.duration)} s, E = int tau^T tau dt = {_num(result.energy)}")
    print(f"  IPOPT: {stats['status']}, {stats['iterations']} iterations, {stats['time']:.2f} s, {stats['nodes']} nodes; "
          f"largest torque excess between samples {stats['max_torque_violation']:.2g}")
    print("\n".join(_peaks(robot.joint_names, result.tau, result.t, tau_max)))
    if args.objective == "time":
        traj = _motion_profile(args, q0, q1, 1.0)
        q, qd, qdd = traj.sample(traj.times(args.samples))
        tau, g = robot.inverse_dynamics(q, qd, qdd), robot.gravity_torque(q)
        try:
            k = time_scaling.minimum_factor(tau, g, tau_max)
            print(f"  the uniformly scaled {args.profile} needs {_num(k)} s")
        except ValueError as error:
            print(f"  the uniformly scaled {args.profile} cannot meet the limits: {error}")
    from . import demo
    motion = demo.Motion(f"minimum {args.objective}", result.t, result.q, result.qd, result.qdd, result.tau,
                         robot.gravity_torque(result.q), result.energy)
    return _outputs(args, "optimize", robot, motion, tau_max,
                    f"{robot.name or args.robot}: minimum {args.objective}, T = {_num(result.duration)} s")


def demo_main(args):
    """`robodyn demo`: the lecture's example end to end (robodyn.demo)."""
    from . import demo
    try:
        demo.run(args.out, nodes=args.nodes, energy_duration=args.energy_duration)
    except (ImportError, ValueError) as error:
        print(f"robodyn demo: {error}", file=sys.stderr)
        return 2
    return 0


def _add_motion_parsers(commands):
    demo = commands.add_parser("demo", help="the lecture's time-scaling example end to end: figures and report.md")
    demo.add_argument("--out", default="demo", help="output folder (default demo)")
    demo.add_argument("--nodes", type=int, default=81, help="nodes of the optimal-control transcription (default 81)")
    demo.add_argument("--energy-duration", type=float, metavar="T",
                      help="duration of the minimum-energy motion [s] (default: the scaled cubic's)")
    helps = {"torques": "torques and gravity along a rest-to-rest cubic or quintic",
             "scale": "the minimal uniform time scaling of a rest-to-rest motion under torque limits",
             "optimize": "the minimum-time or minimum-energy rest-to-rest motion under torque limits (IPOPT)"}
    parsers = {}
    for name, text in helps.items():
        cmd = parsers[name] = commands.add_parser(name, help=text)
        add_robot_arguments(cmd)
        cmd.add_argument("--q0", metavar="Q1,Q2,...", help="start configuration (default: home; planar_2r: the lecture's)")
        cmd.add_argument("--q1", metavar="Q1,Q2,...", help="goal configuration (needed but for planar_2r)")
        cmd.add_argument("--duration", type=float, help="duration T [s] (default 1; planar_2r: the lecture's 0.5)")
        cmd.add_argument("--profile", choices=MOTION_PROFILES, default="cubic", help="rest-to-rest profile (default cubic)")
        cmd.add_argument("--tau-max", metavar="T1,T2,...",
                         help="torque limits (default: the effort limits; planar_2r: the lecture's 20,10)")
        cmd.add_argument("--samples", type=int, default=501, help="samples along the motion (default 501)")
    parsers["torques"].add_argument("--out", metavar="torques.csv", help="write t, q, qd, qdd, tau, g as CSV")
    parsers["torques"].add_argument("--plot", metavar="torques.png", help="plot tau and g (needs matplotlib)")
    parsers["scale"].add_argument("--tau-min", metavar="T1,T2,...",
                                  help="lower torque limits, e.g. --tau-min=-5,-3 (default -tau_max)")
    optimize = parsers["optimize"]
    optimize.add_argument("--objective", choices=("time", "energy"), default="time",
                          help="minimum time, or minimum energy in --duration (default time)")
    optimize.add_argument("--nodes", type=int, default=41, help="nodes of the transcription (default 41)")
    optimize.add_argument("--qd-max", metavar="V1,V2,...", help="joint speed limits (default: the velocity limits)")
    optimize.add_argument("--out", metavar="motion.csv", help="write t, q, qd, qdd, tau as CSV")
    optimize.add_argument("--plot", metavar="motion.png", help="plot the torques (needs matplotlib)")


# ---- view ----
def view_main(args):
    """`robodyn view`: the robot in the live viewer at --q (default: home), served until Ctrl-C."""
    try:
        robot = robot_from_args(args)
        home, _ = home_configuration(robot.limits.lower, robot.limits.upper)
        q = _values(args.q, "--q", robot.dof, repeat=False) if args.q else home
        from .viz import Viewer
        viewer = Viewer(robot, q=q, port=args.port)
    except (UsageError, ImportError, ValueError) as error:
        print(f"robodyn view: {error}", file=sys.stderr)
        return 2
    # Ctrl-C stops it even where SIGINT was ignored when Python started (a job started in the
    # background inherits that)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    with viewer:
        print("Ctrl-C stops the viewer", flush=True)
        try:
            threading.Event().wait()
        except KeyboardInterrupt:
            pass
    return 0


def _add_view_parser(commands):
    view = commands.add_parser("view", help="the robot in the browser (the [viz] extra), served until Ctrl-C")
    add_robot_arguments(view)
    view.add_argument("--q", metavar="Q1,Q2,...", help="the configuration shown (default: home)")
    view.add_argument("--port", type=int, default=8080, help="the first port tried (default 8080; busy: the next)")


# ---- identification: excite, identify ----
# the excitation's limits from the command line: option, excitation() keyword
EXCITATION_LIMITS = (("--q-lower", "q_lower"), ("--q-upper", "q_upper"), ("--qd-max", "qd_max"),
                     ("--qdd-max", "qdd_max"), ("--tau-max", "tau_max"))


def excitation_limits(args, robot):
    """{excitation keyword: (N,) values} of the limit options given; a UsageError when a joint
    has no finite position range and none is given."""
    limits = {key: _values(getattr(args, key), option, robot.dof) for option, key in EXCITATION_LIMITS
              if getattr(args, key) is not None}
    for key, option, robot_bound in (("q_lower", "--q-lower", robot.limits.lower),
                                     ("q_upper", "--q-upper", robot.limits.upper)):
        bound = limits.get(key, robot_bound)
        if not np.all(np.isfinite(bound)):
            joint = robot.joint_names[int(np.flatnonzero(~np.isfinite(bound))[0])]
            raise UsageError(f"joint '{joint}' has no finite position limit: an excitation needs a range for "
                             f"every joint, give {option}")
    return limits


def excite_main(args):
    """`robodyn excite`: the excitation trajectory of most information for identification
    (robodyn.identification.excitation) within the robot's limits, sampled at --rate Hz, with the
    torques of the robot's own model along it; writes t, q, qd, qdd, tau as CSV."""
    from . import identification

    try:
        robot = robot_from_args(args)
        limits = excitation_limits(args, robot)
        if not args.rate > 0.0:
            raise UsageError(f"--rate must be > 0 Hz, got {args.rate:g}")
        _check_output(args.out)
        start = time.perf_counter()
        with warnings.catch_warnings(record=True) as caught:  # said below, after the result
            warnings.simplefilter("always", RuntimeWarning)
            options = limits | ({} if args.criterion is None else {"criterion": args.criterion})
            found = identification.excitation(robot, args.duration, harmonics=args.harmonics, friction=args.friction,
                                              motors=args.motors, seed=args.seed, max_iter=args.max_iter, **options)
        elapsed = time.perf_counter() - start
    except (UsageError, ValueError, ImportError) as error:
        print(f"robodyn excite: {error}", file=sys.stderr)
        return 2
    t = np.arange(int(np.floor(found.duration * args.rate + 1e-9)) + 1) / args.rate
    q, qd, qdd = found.sample(t)
    try:
        _write_csv(args.out, robot, t, q, qd, qdd, robot.inverse_dynamics(q, qd, qdd))
    except OSError as error:
        print(f"robodyn excite: {args.out} not written: {error.strerror}", file=sys.stderr)
        return 2
    stats = found.solver_stats
    print(f"{robot.name or args.robot}: excitation of {_num(found.duration)} s, {found.harmonics} harmonics of "
          f"{_num(found.base_frequency)} Hz, criterion {stats['criterion']}, seed {args.seed}"
          + _columns_text(args.friction, args.motors))
    print(f"  condition number of the base regressor {_num(found.condition)} (random start "
          f"{_num(stats['start_condition'])}), log det(W^T W) {_num(found.log_det)} (start "
          f"{_num(stats['start_log_det'])})")
    print(f"  IPOPT: {stats['status']}, {stats['iterations']} iterations; {elapsed:.2f} s in all")
    print(f"wrote {args.out}: {t.size} samples at {_num(args.rate)} Hz, t, q, qd, qdd and the torques tau of "
          f"the robot's own model")
    for warning in caught:
        print(f"robodyn excite: note: {warning.message}", file=sys.stderr)
    return 0


def _columns_text(friction, motors):
    """The regressor's extra columns in words, e.g. ", with friction viscous, coulomb and rotor inertias"."""
    names = [name.strip() for name in (friction or "").split(",") if name.strip()]
    parts = ([f"friction {', '.join(names)}"] if names else []) + (["rotor inertias"] if motors else [])
    return (", with " + " and ".join(parts)) if parts else ""


# the measured signals of an identification CSV: column prefix, meaning
MEASURED = {"q": "positions", "qd": "velocities", "qdd": "accelerations", "tau": "torques"}


def _column_signal(name, joints):
    """(signal, joint index) of a column q_<joint> or q<k> (k = 1..N; likewise qd, qdd, tau);
    None for a column of no signal; a UsageError for a signal of an unknown joint."""
    numbered = re.fullmatch(r"(q|qd|qdd|tau)(\d+)", name)
    if numbered:
        k = int(numbered.group(2))
        if not 1 <= k <= len(joints):
            raise UsageError(f"column '{name}': the robot has {len(joints)} joints, numbered 1 to {len(joints)} "
                             f"({', '.join(joints)})")
        return numbered.group(1), k - 1
    signal, _, joint = name.partition("_")
    if signal not in MEASURED or not joint:
        return None
    if joint not in joints:
        raise UsageError(f"column '{name}': {unknown('joint', joint, joints)}")
    return signal, joints.index(joint)


def _signal_columns(header, joints):
    """({signal: [the column of each joint]} for t, q, tau and, when both are there, qd and qdd;
    the names of the columns not used) of a CSV header. A UsageError for a missing t, q or tau
    of some joint, a signal given twice, or velocities or accelerations of only some joints."""
    found, ignored = {}, []
    for c, name in enumerate(header):
        key = ("t", 0) if name == "t" else _column_signal(name, joints)
        if key is None:
            ignored.append(name)
        elif key in found:
            raise UsageError(f"columns '{header[found[key]]}' and '{name}' are the same signal")
        else:
            found[key] = c
    if ("t", 0) not in found:
        raise UsageError("no column 't' (the times in s)")
    signals = {"t": [found[("t", 0)]]}
    for signal, meaning in MEASURED.items():
        missing = [j for k, j in enumerate(joints) if (signal, k) not in found]
        if len(missing) == len(joints) and signal in ("qd", "qdd"):
            continue
        if missing:
            k = joints.index(missing[0])
            raise UsageError(f"no column {signal}_{missing[0]} (or {signal}{k + 1}): the {meaning} of "
                             f"{', '.join(missing)} are missing, {len(joints) - len(missing)} of the robot's "
                             f"{len(joints)} joints are there" + (f"; columns not used: {', '.join(ignored)}"
                                                                   if ignored else ""))
        signals[signal] = [found[(signal, k)] for k in range(len(joints))]
    if ("qd" in signals) != ("qdd" in signals):  # e.g. robodyn simulate's CSV: qd without qdd
        ignored += [header[c] for c in signals.pop("qd", []) + signals.pop("qdd", [])]
    return signals, ignored


def read_measurements(path, robot):
    """The measured motion of an identification CSV: ({signal: (T,) or (T, N) array} for t, q,
    tau and, when the file has them, qd and qdd; the columns ignored). Columns: t, then per
    joint q_<joint> (or q1..qN), tau_<joint> (or tau1..tauN) and optionally qd_* and qdd_*, in
    any order; other columns are ignored, and so are qd without qdd or qdd without qd (identify
    then derives both from q). A UsageError naming the column for anything else."""
    try:
        with open(path, encoding="utf-8") as file:
            header = [name.strip() for name in file.readline().strip().split(",")]
            table = np.loadtxt(file, delimiter=",", ndmin=2)
    except OSError as error:
        raise UsageError(f"{path}: {error.strerror}") from None
    except ValueError as error:
        raise UsageError(f"{path}: not a table of numbers below the header line ({error})") from None
    if table.shape[0] and table.shape[1] != len(header):
        raise UsageError(f"{path}: {table.shape[1]} values a row, {len(header)} column names in the header")
    try:
        signals, ignored = _signal_columns(header, list(robot.joint_names))
    except UsageError as error:
        raise UsageError(f"{path}: {error}") from None
    data = {}
    for signal, columns in signals.items():
        values = table[:, columns]
        bad = np.argwhere(~np.isfinite(values))
        if bad.size:
            row, column = bad[0]
            raise UsageError(f"{path}: line {row + 2}, column '{header[columns[column]]}': {values[row, column]} "
                             "is not a finite number")
        data[signal] = values[:, 0] if signal == "t" else values
    return data, ignored


def _base_table(result, own):
    """The lines of the identified base parameters: number, value, the robot's own value, std %
    and the name (a combination of the full parameters, robot.parameter_names), last as it is long."""
    rows = [[str(k + 1), _num(value), _num(mine), f"{std:.3g}"]
            for k, (value, mine, std) in enumerate(zip(result.base_parameters, own, result.std_percent))]
    lines = _table(rows, ["", "identified", "robot", "std %"])
    names = ["base parameter"] + list(result.base_names)
    return [f"{line}  {name}" for line, name in zip(lines, names)]


def _check_output(path):
    """A UsageError, before any work, when the folder of the file `path` does not exist."""
    folder = Path(path).resolve().parent
    if not folder.is_dir():
        raise UsageError(f"--out {path}: the folder {folder} does not exist")


def _robot_file_suffix(path):
    """.urdf or .robodyn, the suffix of the file the identified robot goes to; a UsageError otherwise."""
    suffix = Path(path).suffix.lower()
    if suffix not in (".urdf", MODEL_SUFFIX):
        raise UsageError(f"--out {path}: the identified robot is written as .urdf or {MODEL_SUFFIX} (robodyn's "
                         "model format, which keeps everything)")
    return suffix


def write_identified(result, path):
    """Writes the identified robot: URDF for .urdf (Identification.to_urdf), robodyn's model format
    for .robodyn (Identification.save); returns the ModelWarnings raised meanwhile (what URDF
    cannot hold, bodies that are not physical)."""
    suffix = _robot_file_suffix(path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ModelWarning)
        if suffix == ".urdf":
            result.to_urdf(path)
        else:
            result.save(path)
    return [str(w.message) for w in caught if issubclass(w.category, ModelWarning)]


def identify_main(args):
    """`robodyn identify`: the base parameters of a robot from a measured motion (CSV), with their
    standard deviations, the residuals and the condition number (robodyn.identification.identify);
    writes the identified robot (--out)."""
    from . import identification

    try:
        robot = robot_from_args(args)
        if args.out:
            _robot_file_suffix(args.out)  # refused before the work
            _check_output(args.out)
        data, ignored = read_measurements(args.data, robot)
        result = identification.identify(robot, data["t"], data["q"], data["tau"], qd=data.get("qd"),
                                         qdd=data.get("qdd"), friction=args.friction, motors=args.motors,
                                         method=args.method, cutoff=args.cutoff)
    except (UsageError, ValueError, ImportError) as error:
        print(f"robodyn identify: {error}", file=sys.stderr)
        return 2
    print(identification_report(result, robot, args.robot, args.data, ignored))
    if not args.out:
        return 0
    try:
        notes = write_identified(result, args.out)
    except (ValueError, OSError) as error:  # e.g. an estimate that makes no robot, a first moment without mass
        print(f"robodyn identify: {args.out} not written: {getattr(error, 'strerror', None) or error}",
              file=sys.stderr)
        return 2
    print("\n".join([""] + [f"note: {note}" for note in notes] + [f"wrote {args.out}"]))
    return 0


def identification_report(result, robot, label, data, ignored):
    """The text `robodyn identify` prints: the data used, the base parameters, the residuals and
    the condition number."""
    own = result.base.values(robot.dynamic_parameters(friction=result.friction, motors=result.motors))
    derived = ("qd and qdd given" if result.cutoff is None else
               f"qd and qdd from q through a zero-phase low-pass at {_num(result.cutoff)} Hz")
    columns = _columns_text(",".join(result.friction), result.motors)
    head = [f"{robot.name or label}: identified from {data} ({result.samples} samples used, {derived}), "
            f"method {result.method}{columns}"] + ([f"  columns not used: {', '.join(ignored)}"] if ignored else [])
    rows = [[name, _num(rms)] for name, rms in zip(robot.joint_names, result.residual_rms)]
    sections = [head,
                [f"{result.base.count} base parameters (SI units; robot: the values of the robot's own model; "
                 "std %: 100 sigma / |value|)"] + _base_table(result, own),
                ["residual RMS per joint [N m or N]"] + _table(rows),
                [f"condition number of the base regressor {_num(result.condition)}"]]
    return "\n\n".join("\n".join(lines) for lines in sections)


def _add_identification_parsers(commands):
    excite = commands.add_parser("excite", help="the excitation trajectory of most information for identification, "
                                                "as CSV (IPOPT)")
    add_robot_arguments(excite)
    excite.add_argument("--duration", type=float, required=True, help="duration [s], one period of the series")
    excite.add_argument("--harmonics", type=int, default=5, help="harmonics of the Fourier series (default 5)")
    excite.add_argument("--rate", type=float, default=1000.0, help="samples per second in the CSV (default 1000)")
    for option, key in EXCITATION_LIMITS:
        excite.add_argument(option, dest=key, metavar="V1,V2,...",
                            help={"q_lower": "lower position limits (default: the robot's)",
                                  "q_upper": "upper position limits (default: the robot's)",
                                  "qd_max": "speed limits (default: the robot's velocity limits)",
                                  "qdd_max": "acceleration limits (default: none)",
                                  "tau_max": "torque limits (default: the robot's effort limits)"}[key])
    excite.add_argument("--criterion", choices=("sphericity", "log_det"),
                        help="what is maximized: sphericity (evens out the singular values of the base regressor; "
                             "the default) or log_det (D-optimality, blind to the scales of its columns)")
    excite.add_argument("--seed", type=int, default=0, help="the random start (default 0)")
    excite.add_argument("--max-iter", type=int, default=500, help="IPOPT iterations at most (default 500, as excitation())")
    excite.add_argument("--out", default="excitation.csv",
                        help="the CSV written: t, q_*, qd_*, qdd_*, tau_* (default excitation.csv)")
    identify = commands.add_parser("identify", help="the base parameters of a robot from a measured motion (CSV)")
    add_robot_arguments(identify)
    identify.add_argument("data", help="CSV: t, q_<joint> (or q1..qN), tau_<joint> (or tau1..tauN), optionally "
                                       "qd_* and qdd_* (both; else derived from q); other columns are ignored")
    identify.add_argument("--method", choices=("ols", "wls", "physical"), default="ols",
                          help="least squares, weighted least squares, or physically consistent (needs cvxpy) "
                               "(default ols)")
    identify.add_argument("--cutoff", type=float, metavar="HZ",
                          help="low-pass cut-off when qd and qdd are derived from q (default: from the spectrum of q)")
    identify.add_argument("--out", metavar="identified.urdf",
                          help=f"write the identified robot: .urdf, or {MODEL_SUFFIX} (robodyn's model format, "
                               "which keeps rotor inertias and friction offsets)")
    for cmd in (excite, identify):
        cmd.add_argument("--friction", default="", metavar="viscous,coulomb",
                         help="friction identified along the bodies: any of viscous, coulomb, offset (default none)")
        cmd.add_argument("--motors", action="store_true", help="identify the rotor inertias too")


MOTION_COMMANDS = {"demo": demo_main, "torques": torques_main, "scale": scale_main, "optimize": optimize_main}
IDENTIFICATION_COMMANDS = {"excite": excite_main, "identify": identify_main}


# ---- entry point ----
def _parser():
    parser = argparse.ArgumentParser(prog="robodyn", description="Dynamics of robot manipulators.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="command")
    show = commands.add_parser("inspect", help="summary of a robot: joints, masses, leaves, friction, M(q) and g(q) "
                                               "at home, couplings, bounds")
    add_robot_arguments(show)
    show.add_argument("--no-bounds", action="store_true", help="skip the bounds on the dynamic terms")
    commands.add_parser("bench", add_help=False, help="run robodyn_bench (arguments are passed through)")
    _add_simulate_parser(commands)
    _add_motion_parsers(commands)
    _add_view_parser(commands)
    _add_identification_parsers(commands)
    return parser


def main(argv=None):
    """`robodyn` and `python -m robodyn`; returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["bench"]:
        return bench_main(argv[1:])
    args = _parser().parse_args(argv)
    if args.command == "simulate":
        return simulate_main(args)
    if args.command in MOTION_COMMANDS:
        return MOTION_COMMANDS[args.command](args)
    if args.command in IDENTIFICATION_COMMANDS:
        return IDENTIFICATION_COMMANDS[args.command](args)
    if args.command == "view":
        return view_main(args)
    try:
        robot = robot_from_args(args)
    except UsageError as error:
        print(f"robodyn inspect: {error}", file=sys.stderr)
        return 2
    print(summary(robot, args.robot, bounds=not args.no_bounds, source=robot_source(args.robot)))
    return 0
