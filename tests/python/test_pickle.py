"""Pickling: a Robot (and an ElasticJointRobot) that went through pickle is the same robot: every
batch function of the core gives the same bits, every description (names, frames, limits,
gravity, coordinate map, motors, friction) is equal; the bytes of robodyn's model format that a
Model pickles as are refused, with the precise reason, when corrupt."""

import copy
import math
import pickle
import re
import struct

import numpy as np
import pytest

import robodyn as rd
from robodyn import _core

from batch_calls import assert_same_bits, batch_functions, batch_inputs


def round_trip(obj):
    return pickle.loads(pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL))


def described(robot):
    """Everything a Robot tells about itself, as plain comparable values."""
    m = robot._model
    return {
        "name": robot.name, "dof": robot.dof, "joint_names": robot.joint_names, "body_names": robot.body_names,
        "frame_names": robot.frame_names, "joint_types": robot.joint_types, "end_effector": robot.end_effector,
        "tree_joints": m.joint_names, "tree_types": [t.name for t in m.joint_types], "is_tree": m.is_tree,
        "limits": [a.tolist() for a in robot.limits], "tree_limits": [(l.lower, l.upper, l.velocity, l.effort)
                                                                      for l in m.limits],
        "gravity": robot.gravity.tolist(), "masses": robot.masses.tolist(),
        "coordinate_map": m.coordinate_map.tolist(), "coordinate_offset": m.coordinate_offset.tolist(),
        "transmission": robot.transmission.tolist(), "rotor_inertia": robot.rotor_inertia.tolist(),
        "reflected_inertia": robot.reflected_inertia.tolist(),
        "friction": [v if isinstance(v, list) else v.tolist() for v in robot.friction],
        "inertial_parameters": robot.inertial_parameters().tolist(),
    }


def assert_same_robot(robot, copied, elastic=None, copied_elastic=None, T=9):
    """Same description; every batch function on random inputs gives the same bits or the same error."""
    assert type(copied) is type(robot)
    assert described(copied) == described(robot)
    for name, parameters in batch_functions("model").items():
        if parameters[1] == "elastic" and elastic is None:
            continue
        args = batch_inputs(name, parameters, robot, elastic, T, np.random.default_rng(len(name)))
        copied_args = batch_inputs(name, parameters, copied, copied_elastic, T, np.random.default_rng(len(name)))
        try:
            expected = getattr(_core, name)(*args)
        except ValueError as error:  # aba on a model with a coordinate map, ...
            with pytest.raises(ValueError, match=str(error).replace("(", r"\(").replace(")", r"\)")):
                getattr(_core, name)(*copied_args)
            continue
        assert_same_bits(getattr(_core, name)(*copied_args), expected, name)
    for frame in robot.frame_names:
        q = np.random.default_rng(1).uniform(-1.0, 1.0, robot.dof)
        assert np.array_equal(copied.jacobian(q, frame), robot.jacobian(q, frame))
        assert np.array_equal(copied.frame_placement(q, frame), robot.frame_placement(q, frame))


def with_motors_and_friction(robot, lugre=False):
    n = robot.dof
    robot.set_motors(rotor_inertia=np.linspace(1e-4, 2e-4, n), gear_ratio=np.linspace(40, 90, n))
    if lugre:
        robot.set_friction(viscous=0.4, coulomb=1.0, breakaway=1.5, stribeck_velocity=1e-3, model="lugre",
                           sigma0=1e5, sigma1=300.0)
    else:
        robot.set_friction(viscous=0.3, coulomb=np.linspace(0.5, 1.0, n), coulomb_negative=0.4, breakaway=1.2,
                           stribeck_velocity=0.01, smoothing=1e-3)
    return robot


@pytest.mark.parametrize("n, seed, branched", [(1, 0, False), (6, 1, False), (9, 2, True), (15, 3, True)])
def test_random_urdf_robots(random_robot_urdf, n, seed, branched):
    robot = rd.Robot.from_urdf(random_robot_urdf(n, seed, branched))
    robot.gravity = [0.3, -1.2, -9.7]
    assert_same_robot(robot, round_trip(robot))
    with_motors_and_friction(robot)
    assert_same_robot(robot, round_trip(robot))


def test_panda_and_ur5(panda_urdf, panda_fingers, ur5_urdf):
    panda = rd.Robot.from_urdf(panda_urdf, locked_joints=panda_fingers)
    panda.end_effector = "panda_hand"
    assert_same_robot(panda, round_trip(panda))
    ur5 = rd.Robot.from_urdf(ur5_urdf, tip="tool0")
    assert_same_robot(ur5, round_trip(ur5))


@pytest.mark.parametrize("name", ["planar_2r", "articulated_3r", "cartesian_skew", "pr", "puma560", "parallelogram"])
def test_built_in_models(name):
    robot = rd.models.get(name)
    assert_same_robot(robot, round_trip(robot))
    lugre = with_motors_and_friction(rd.models.get(name), lugre=True)
    assert_same_robot(lugre, round_trip(lugre))


def test_coupled_transmission_and_rotor_bodies():
    robot = rd.models.planar_2r()
    robot.set_transmission([[100.0, 0.0], [80.0, 80.0]], rotor_inertia=[2e-4, 1e-4])
    assert_same_robot(robot, round_trip(robot))
    exact = rd.models.puma560().with_rotor_bodies(rotor_inertia=1e-4, gear_ratio=[60, 100, 50, 70, 70, 40],
                                                 rotor_mass=0.3)
    assert exact._model.has_coordinate_map
    assert_same_robot(exact, round_trip(exact))


def test_code_built_robot_with_frames():
    robot = rd.Robot(gravity=(0.0, -9.81, 0.0), base="world")
    robot.name = "arm"
    tilt = np.eye(4)
    tilt[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]
    tilt[:3, 3] = [0.1, 0.2, 0.3]
    robot.add_body("l1", "world", axis=(0, 1, 1), origin=tilt, mass=1.5, com=(0.1, 0, 0),
                   inertia=np.diag([0.01, 0.02, 0.025]), limits={"lower": -1.0, "upper": 2.0, "effort": 30.0})
    robot.add_body("tool", "l1", joint="fixed", origin=tilt, mass=0.2)
    robot.add_body("l2", "tool", joint="prismatic", axis=(1, 0, 0), mass=0.7, body_origin=tilt)
    robot.add_frame("camera", "l2", tilt)
    robot.end_effector = "camera"
    copied = round_trip(robot)
    assert copied.end_effector == "camera" and copied.frame_names == robot.frame_names
    assert_same_robot(robot, copied)


@pytest.mark.parametrize("kind", ["reduced", "complete"])
def test_elastic_joint_robot(kind):
    rigid = rd.models.planar([0.5, 0.4, 0.3], [2.0, 1.5, 1.0])
    options = {"gear_ratio": [50.0, 80.0, 100.0]} if kind == "complete" else {}
    ej = rd.ElasticJointRobot(rigid, stiffness=[500.0, 300.0, 200.0], motor_inertia=[2.0, 0.6, 0.3],
                              damping=[1.0, 0.5, 0.2], model=kind, **options)
    ej.dynamics(np.zeros(12), np.zeros(3))  # the workspace exists before pickling
    copied = round_trip(ej)
    assert copied.kind == kind and copied._data is None
    assert np.array_equal(copied.stiffness, ej.stiffness) and np.array_equal(copied.damping, ej.damping)
    assert np.array_equal(copied.motor_inertia, ej.motor_inertia)
    assert copied.model.model is copied._model  # shared, as in the original
    assert_same_robot(ej.model, copied.model, ej, copied)
    assert_same_robot(ej.rigid, copied.rigid)
    x = np.random.default_rng(2).uniform(-1.0, 1.0, 12)
    assert np.array_equal(copied.dynamics(x, [1.0, -2.0, 0.5]), ej.dynamics(x, [1.0, -2.0, 0.5]))
    assert copied.energy(x) == ej.energy(x)


def test_workspace_is_rebuilt_and_copies_are_independent():
    robot = rd.models.puma560()
    q = np.full(6, 0.3)
    tau = robot.inverse_dynamics(q, q, q)
    assert robot._data is not None
    state = robot.__getstate__()
    assert state["_data"] is None and robot._data is not None
    copied = copy.deepcopy(robot)
    assert np.array_equal(copied.inverse_dynamics(q, q, q), tau)
    copied.gravity = [0.0, 0.0, -1.0]
    copied.set_friction(viscous=1.0)
    assert np.array_equal(robot.inverse_dynamics(q, q, q), tau)
    assert not np.array_equal(copied.inverse_dynamics(q, q, q), tau)


# ---- the bytes of a pickled Model: robodyn's binary model format (docs/architecture.md, "Serialization") ----
MAGIC = b"\x89robodyn"
HEADER = len(MAGIC) + 4  # the magic, then the format version (uint32)


def u64(data: bytes, at: int) -> int:
    return int.from_bytes(data[at:at + 8], "little")


def string_end(data: bytes, at: int) -> int:
    """The end of the length-prefixed string that starts at byte `at`."""
    return at + 8 + u64(data, at)


def body_offsets(data: bytes) -> list:
    """Per body, where its parent (int32), mass and rotational inertia (f64) start: after the
    header, the model's name, gravity (3 f64) and the body count, each body is its name and joint
    name, parent, joint type and configuration (int32), X_tree (12 f64), m (1), h (3), I (9), the
    user frame (12), the axis (3) and the limits (4)."""
    at = string_end(data, HEADER) + 3 * 8
    count, at = u64(data, at), at + 8
    bodies = []
    for _ in range(count):
        at = string_end(data, string_end(data, at))
        bodies.append({"parent": at, "mass": at + 12 + 12 * 8, "I": at + 12 + 16 * 8})
        at += 12 + 44 * 8
    return bodies


def refusal(data) -> str:
    """The ValueError of unpickling the Model state `data`, which deserialize_model gives too."""
    model = _core.Model.__new__(_core.Model)
    with pytest.raises(ValueError) as error:
        model.__setstate__(data)
    if isinstance(data, bytes):
        with pytest.raises(ValueError) as direct:
            _core.deserialize_model(data)
        assert str(direct.value) == str(error.value)
    return str(error.value)


def planar_2r_bytes() -> bytes:
    data = rd.models.planar_2r()._model.__getstate__()
    assert isinstance(data, bytes) and data == _core.serialize_model(rd.models.planar_2r()._model)
    return data


def spliced(data: bytes, at: int, value: bytes) -> bytes:
    return data[:at] + value + data[at + len(value):]


def test_wrong_magic_and_unknown_version_are_refused():
    data = planar_2r_bytes()
    assert data.startswith(MAGIC) and int.from_bytes(data[8:12], "little") == 2
    for bad in (b"\x89robodyX", b"GIF89a..", b"\x00" * 8):
        assert refusal(bad + data[8:]) == (
            "serialized model: header: not a robodyn model (it does not start with the magic bytes \\x89robodyn)")
    assert refusal(b"<?xml") == (
        "serialized model: header: not a robodyn model (it does not start with the magic bytes \\x89robodyn)")
    for version in (0, 1, 3, 7, 2**32 - 1):
        assert refusal(spliced(data, 8, version.to_bytes(4, "little"))) == (
            f"serialized model: header: format version {version} is unknown; this robodyn reads version 2")


TRUNCATED = re.compile(r"serialized model: (.+), (.+) at byte (\d+): (?:truncated: needs (\d+) bytes, (\d+) remain"
                       r"|the count (\d+) does not fit in the (\d+) bytes that remain \(at least (\d+) each\)"
                       r"|the length (\d+) exceeds the (\d+) bytes that remain)")


@pytest.mark.parametrize("model", ["planar_2r", "fuzz robot"])
def test_every_truncation_is_refused_where_the_bytes_end(model):
    """Each prefix of the bytes is refused by the read that runs past its end: the field's byte
    offset and the bytes said to remain add up to the prefix's length, and what is needed exceeds it."""
    robot = rd.models.planar_2r() if model == "planar_2r" else with_motors_and_friction(rd.models.puma560(), True)
    data = _core.serialize_model(robot._model)
    for length in range(len(data)):
        message = refusal(data[:length])
        match = TRUNCATED.fullmatch(message)
        assert match, (length, message)
        at = int(match[3])
        needs, remain, count, count_remain, each, text, text_remain = (
            None if g is None else int(g) for g in match.groups()[3:])
        if needs is not None:  # a field of `needs` bytes at `at`
            assert at + remain == length and needs > remain, (length, message)
        elif count is not None:  # a count (8 bytes) at `at`, then too few bytes for its entries
            assert at + 8 + count_remain == length and count * each > count_remain and count > 0, (length, message)
        else:  # a string's length (8 bytes) at `at`, then too few bytes for it
            assert at + 8 + text_remain == length and text > text_remain, (length, message)


def test_trailing_bytes_are_refused():
    data = planar_2r_bytes()
    assert refusal(data + b"\x00") == (
        f"serialized model: trailing data: 1 byte(s) after the end of the model at byte {len(data)}")
    assert refusal(data + data) == (
        f"serialized model: trailing data: {len(data)} byte(s) after the end of the model at byte {len(data)}")


def test_values_the_builders_refuse_are_refused_in_the_bytes():
    data = planar_2r_bytes()
    bodies = body_offsets(data)
    assert len(bodies) == 2
    nan = struct.pack("<d", math.nan)
    assert refusal(spliced(data, bodies[1]["I"] + 4 * 8, nan)) == (
        "serialized model: body 1 'link2': rotational inertia must be finite")
    assert refusal(spliced(data, bodies[0]["mass"], nan)) == (
        "serialized model: body 0 'link1': mass nan must be finite and non-negative")
    assert refusal(spliced(data, bodies[0]["mass"], struct.pack("<d", -1.0))) == (
        "serialized model: body 0 'link1': mass -1 must be finite and non-negative")
    # a name that is not UTF-8 is quoted with its bytes escaped
    unreadable = spliced(spliced(data, bodies[0]["mass"], struct.pack("<d", -1.0)), data.index(b"link1"), b"\xec")
    assert refusal(unreadable) == (
        "serialized model: body 0 '\\xecink1': mass -1 must be finite and non-negative")
    for parent in (1, 2, -2):
        assert refusal(spliced(data, bodies[1]["parent"], struct.pack("<i", parent))) == (
            f"serialized model: body 1 'link2': parent {parent} is neither the base (-1) nor a body before it")
    # the offsets are those of the fields: the unchanged bytes load, and the mass read back is the one written
    assert _core.deserialize_model(data).masses.tolist() == list(
        struct.unpack("<d", data[b["mass"]:b["mass"] + 8])[0] for b in bodies)


def test_an_old_dict_state_says_to_pickle_again():
    expected = ("Model state: expected the bytes of robodyn's model format, got {} (pickles of robodyn before the "
                "binary format do not load: pickle the model again)")
    old = {"format": 1, "name": "planar_2r", "parent": [-1, 0]}
    assert refusal(old) == expected.format("dict")
    assert refusal([1, 2]) == expected.format("list")
    assert refusal("\x89robodyn") == expected.format("str")
