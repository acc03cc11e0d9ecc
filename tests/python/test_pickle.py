"""Pickling: a Robot (and an ElasticJointRobot) that went through pickle is the same robot: every
batch function of the core gives the same bits, every description (names, frames, limits,
gravity, coordinate map, motors, friction) is equal; a corrupt model state raises ValueError."""

import copy
import pickle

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
    assert copied.model._model is copied._core_model  # shared, as in the original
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


def corrupt(change):
    """The ValueError of a Model state of the 2R changed by change(state)."""
    state = rd.models.planar_2r()._model.__getstate__()
    change(state)
    model = _core.Model.__new__(_core.Model)
    with pytest.raises(ValueError) as error:
        model.__setstate__(state)
    return str(error.value)


def test_corrupt_states_raise():
    assert "no 'parent' entry" in corrupt(lambda s: s.pop("parent"))
    assert "parent of body 1 is not below it" in corrupt(lambda s: s.update(parent=[-1, 1]))
    assert "X_tree_r has shape (1, 3), expected (2, 3)" in corrupt(lambda s: s.update(X_tree_r=s["X_tree_r"][:1]))
    assert "I must be finite" in corrupt(lambda s: s.update(I=np.full((2, 3, 3), np.nan)))
    assert "format 7, this robodyn reads format 1" in corrupt(lambda s: s.update(format=7))
    assert "'name' has the wrong type" in corrupt(lambda s: s.update(name=3.5))
    assert "frame 'link1' is on no body" in corrupt(lambda s: s.update(frame_bodies=[-1, 4, 1, 1]))
    assert "end_effector is not a frame" in corrupt(lambda s: s.update(end_effector=9))
    assert "T has shape (3, 2), expected (2, 2)" in corrupt(lambda s: s.update(T=np.ones((3, 2))))
    assert "coordinate_names has not N entries" in corrupt(lambda s: s.update(coordinate_names=["q1"]))
    friction = np.zeros((2, 10))
    friction[1, 0] = 2.0
    assert "friction kind of coordinate 1 is not 0 or 1" in corrupt(lambda s: s.update(friction=friction))
