"""robodyn.Robot and robodyn._core as an API: description, shapes, batch == loop, input
conversion, and the errors of bad inputs. (Numerical correctness is checked elsewhere against
Pinocchio, closed forms and identities.)"""

import os
import threading
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import robodyn as rd
from robodyn import _core


def translation(x=0.0, y=0.0, z=0.0):
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def small_robot():
    """base -> l1 (revolute z) -> l2 (prismatic x) -> l3 (revolute y) + a welded tool and a tip frame."""
    robot = rd.Robot()
    robot.add_body("l1", mass=2.0, com=(0.1, 0.0, 0.2), inertia=np.diag([0.02, 0.03, 0.04]),
                   limits={"lower": -2.0, "upper": 2.0, "effort": 50.0})
    robot.add_body("l2", parent="l1", joint="prismatic", axis=(1, 0, 0), origin=translation(z=0.3), mass=1.5,
                   com=(0.2, 0.0, 0.0), inertia=np.diag([0.01, 0.02, 0.02]), limits={"velocity": 1.0})
    robot.add_body("l3", parent="l2", axis=(0, 1, 0), origin=translation(x=0.4), mass=1.0, com=(0.0, 0.0, 0.1),
                   inertia=np.diag([0.005, 0.005, 0.002]), body_origin=translation(z=0.05), joint_name="wrist")
    robot.add_body("tool", parent="l3", joint="fixed", origin=translation(z=0.2), mass=0.5,
                   inertia=np.diag([1e-3, 1e-3, 1e-3]))
    robot.add_frame("tip", "tool", translation(z=0.1))
    return robot


@pytest.fixture(scope="module", params=["small", "panda"])
def robot(request, panda_urdf):
    # the Panda's fingers independent (mimic=False): a plain tree, which ABA needs
    return small_robot() if request.param == "small" else rd.Robot.from_urdf(panda_urdf, mimic=False)


def samples(robot, T, seed=0):
    """q, qd, qdd (T, N) batches of moderate values."""
    rng = np.random.default_rng(seed)
    return tuple(rng.uniform(-1.5, 1.5, (T, robot.dof)) for _ in range(3))


# each evaluation as f(robot, q, qd, qdd) and the shape of one sample's result
EVALUATIONS = {
    "inverse_dynamics": (lambda r, q, qd, qdd: r.inverse_dynamics(q, qd, qdd), lambda n: (n,)),
    "mass_matrix": (lambda r, q, qd, qdd: r.mass_matrix(q), lambda n: (n, n)),
    "gravity_torque": (lambda r, q, qd, qdd: r.gravity_torque(q), lambda n: (n,)),
    "coriolis": (lambda r, q, qd, qdd: r.coriolis(q, qd), lambda n: (n,)),
    "nonlinear_effects": (lambda r, q, qd, qdd: r.nonlinear_effects(q, qd), lambda n: (n,)),
    "forward_dynamics_aba": (lambda r, q, qd, qdd: r.forward_dynamics(q, qd, qdd, method="aba"), lambda n: (n,)),
    "forward_dynamics_cholesky": (lambda r, q, qd, qdd: r.forward_dynamics(q, qd, qdd, method="cholesky"),
                                  lambda n: (n,)),
    "kinetic_energy": (lambda r, q, qd, qdd: r.kinetic_energy(q, qd), lambda n: ()),
    "potential_energy": (lambda r, q, qd, qdd: r.potential_energy(q), lambda n: ()),
    "jacobian": (lambda r, q, qd, qdd: r.jacobian(q), lambda n: (6, n)),
    "jacobian_base_frame": (lambda r, q, qd, qdd: r.jacobian(q, r.frame_names[1]), lambda n: (6, n)),
    "frame_placement": (lambda r, q, qd, qdd: r.frame_placement(q), lambda n: (4, 4)),
    "frame_placement_last_frame": (lambda r, q, qd, qdd: r.frame_placement(q, r.frame_names[-1]), lambda n: (4, 4)),
}


# ---- description ----
def test_description_of_a_built_robot():
    robot = small_robot()
    assert robot.dof == 3
    assert robot.body_names == ["l1", "l2", "l3"]
    assert robot.joint_names == ["l1_joint", "l2_joint", "wrist"]
    assert robot.joint_types == ["revolute", "prismatic", "revolute"]
    assert robot.frame_names == ["base", "l1", "l2", "l3", "tool", "tip"]
    assert robot.end_effector == "l3"
    assert robot.name == ""
    np.testing.assert_array_equal(robot.masses, [2.0, 1.5, 1.5])  # the tool merged into l3
    assert robot.total_mass == pytest.approx(5.0)
    np.testing.assert_array_equal(robot.gravity, [0.0, 0.0, -9.81])
    limits = robot.limits
    np.testing.assert_array_equal(limits.lower, [-2.0, -np.inf, -np.inf])
    np.testing.assert_array_equal(limits.upper, [2.0, np.inf, np.inf])
    np.testing.assert_array_equal(limits.velocity, [np.inf, 1.0, np.inf])
    np.testing.assert_array_equal(limits.effort, [50.0, np.inf, np.inf])


def test_gravity_is_settable():
    robot = small_robot()
    robot.gravity = (0.0, 0.0, 0.0)
    np.testing.assert_array_equal(robot.gravity, np.zeros(3))
    np.testing.assert_array_equal(robot.gravity_torque(np.zeros(3)), np.zeros(3))


def test_end_effector_is_settable_by_name():
    robot = small_robot()
    robot.end_effector = "tip"
    assert robot.end_effector == "tip"
    q = np.array([0.1, 0.2, 0.3])
    np.testing.assert_array_equal(robot.jacobian(q), robot.jacobian(q, "tip"))


def test_adding_a_body_after_an_evaluation_rebuilds_the_workspace():
    robot = small_robot()
    assert robot.inverse_dynamics(np.zeros(3), np.zeros(3), np.zeros(3)).shape == (3,)
    robot.add_body("l4", parent="tool", mass=0.2, inertia=np.eye(3) * 1e-4)
    assert robot.inverse_dynamics(np.zeros(4), np.zeros(4), np.zeros(4)).shape == (4,)


def test_from_dh_names_and_limits():
    rows = [
        {"a": 0.5, "alpha": 0.0, "d": 0.0, "mass": 1.0, "com": (-0.25, 0, 0), "inertia": np.diag([0, 0.02, 0.02]),
         "limits": {"lower": -1.0, "upper": 1.0}},
        {"a": 0.0, "alpha": np.pi / 2, "d": 0.1, "theta": 0.3, "type": "prismatic", "mass": 0.5},
    ]
    for convention in ("standard", "modified"):
        robot = rd.Robot.from_dh(rows, convention=convention, gravity=(0, -9.81, 0))
        assert robot.body_names == ["link1", "link2"]
        assert robot.joint_names == ["joint1", "joint2"]
        assert robot.joint_types == ["revolute", "prismatic"]
        np.testing.assert_array_equal(robot.limits.lower, [-1.0, -np.inf])
        np.testing.assert_array_equal(robot.gravity, [0.0, -9.81, 0.0])


def test_from_urdf_takes_a_path_a_pathlike_and_xml_text(panda_urdf):
    by_path = rd.Robot.from_urdf(str(panda_urdf))
    by_pathlike = rd.Robot.from_urdf(Path(panda_urdf))
    by_text = rd.Robot.from_urdf("\n  " + panda_urdf.read_text())
    q = np.linspace(-1.0, 1.0, by_path.dof)
    for other in (by_pathlike, by_text):
        assert other.joint_names == by_path.joint_names
        np.testing.assert_array_equal(other.mass_matrix(q), by_path.mass_matrix(q))


def test_package_metadata():
    assert rd.__version__ == _core.__version__
    assert (Path(rd.cmake_prefix()) / "lib" / "cmake" / "robodyn" / "robodynConfig.cmake").is_file()
    assert rd.models.__name__ == "robodyn.models"
    with pytest.raises(AttributeError, match="no_such_thing"):
        rd.no_such_thing


# ---- shapes, batch == loop ----
@pytest.mark.parametrize("name", EVALUATIONS)
def test_single_sample_shape(robot, name):
    evaluate, shape = EVALUATIONS[name]
    q, qd, qdd = (x[0] for x in samples(robot, 1))
    result = evaluate(robot, q, qd, qdd)
    if shape(robot.dof) == ():
        assert isinstance(result, float)
    else:
        assert result.shape == shape(robot.dof) and result.dtype == np.float64


@pytest.mark.parametrize("name", EVALUATIONS)
def test_batch_equals_a_loop_bit_for_bit(robot, name):
    evaluate, shape = EVALUATIONS[name]
    q, qd, qdd = samples(robot, 7)
    batch = evaluate(robot, q, qd, qdd)
    loop = np.array([evaluate(robot, q[t], qd[t], qdd[t]) for t in range(7)])
    assert batch.shape == (7, *shape(robot.dof))
    np.testing.assert_array_equal(batch, loop)


@pytest.mark.parametrize("name", EVALUATIONS)
def test_zero_length_batch(robot, name):
    evaluate, shape = EVALUATIONS[name]
    empty = np.zeros((0, robot.dof))
    assert evaluate(robot, empty, empty, empty).shape == (0, *shape(robot.dof))


@given(data=st.data(), T=st.integers(0, 6))
@settings(max_examples=25, deadline=None)
def test_batch_equals_a_loop_on_any_finite_input(data, T):
    robot = small_robot()
    values = hnp.arrays(np.float64, (T, 3), elements=st.floats(-1e3, 1e3))
    q, qd, qdd = data.draw(values), data.draw(values), data.draw(values)
    batch = robot.inverse_dynamics(q, qd, qdd)
    loop = np.array([robot.inverse_dynamics(q[t], qd[t], qdd[t]) for t in range(T)]).reshape(T, 3)
    np.testing.assert_array_equal(batch, loop)


def test_batches_in_threads_agree():
    robot = rd.Robot.from_dh([{"a": 0.3, "alpha": 0.5, "mass": 1.0, "inertia": np.eye(3) * 0.01}] * 6)
    q, qd, qdd = samples(robot, 2000)
    expected = robot.inverse_dynamics(q, qd, qdd)
    results = [None] * 4

    def work(k):
        results[k] = robot.inverse_dynamics(q, qd, qdd)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for result in results:
        np.testing.assert_array_equal(result, expected)


def test_any_array_like_input_is_converted():
    robot = small_robot()
    q, qd, qdd = samples(robot, 5)
    expected = robot.inverse_dynamics(q, qd, qdd)
    fortran = np.asfortranarray(q)
    strided = np.repeat(qd, 2, axis=1)[:, ::2]
    as_lists = qdd.tolist()
    np.testing.assert_array_equal(robot.inverse_dynamics(fortran, strided, as_lists), expected)
    np.testing.assert_array_equal(robot.inverse_dynamics(q.astype(np.float32), qd, qdd),
                                  robot.inverse_dynamics(q.astype(np.float32).astype(float), qd, qdd))
    np.testing.assert_array_equal(robot.gravity_torque([0, 1, 0]), robot.gravity_torque(np.array([0.0, 1.0, 0.0])))


def test_empty_model():
    robot = rd.Robot()
    none = np.zeros(0)
    assert robot.dof == 0 and robot.end_effector == "base"
    assert robot.inverse_dynamics(none, none, none).shape == (0,)
    assert robot.mass_matrix(none).shape == (0, 0)
    assert robot.forward_dynamics(none, none, none, method="cholesky").shape == (0,)
    assert robot.jacobian(none).shape == (6, 0)
    np.testing.assert_array_equal(robot.frame_placement(none), np.eye(4))
    assert robot.kinetic_energy(none, none) == 0.0 and robot.potential_energy(none) == 0.0
    assert robot.inverse_dynamics(np.zeros((3, 0)), np.zeros((3, 0)), np.zeros((3, 0))).shape == (3, 0)


# ---- errors ----
Q3 = np.array([0.1, 0.2, 0.3])


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda r: r.inverse_dynamics(Q3, Q3[:2], Q3), r"qd has shape \(2,\), expected \(3,\)"),
        (lambda r: r.mass_matrix(np.zeros(4)), r"q has shape \(4,\), expected \(3,\)"),
        (lambda r: r.gravity_torque(0.5), r"q has shape \(\), expected \(3,\)"),
        (lambda r: r.coriolis(np.zeros((2, 5, 3)), Q3), r"q has shape \(2, 5, 3\), expected \(3,\)"),
        (lambda r: r.forward_dynamics(np.zeros((5, 3)), np.zeros((5, 3)), np.zeros((4, 3))),
         r"tau has shape \(4, 3\), expected \(5, 3\)"),
        (lambda r: r.inverse_dynamics(np.zeros((5, 3)), Q3, np.zeros((5, 3))),
         r"qd has shape \(3,\), expected \(5, 3\)"),
        (lambda r: r.jacobian(np.zeros((5, 2))), r"q has shape \(5, 2\), expected \(T, 3\)"),
        (lambda r: r.inverse_dynamics(Q3, [0.0, np.nan, 0.0], Q3), r"qd must be finite, got nan at qd\[1\]"),
        (lambda r: r.kinetic_energy(Q3, [np.inf, 0.0, 0.0]), r"qd must be finite, got inf at qd\[0\]"),
        (lambda r: r.mass_matrix(np.array([[0.0, 0.0, 0.0], [0.0, -np.inf, 0.0]])),
         r"q must be finite, got -inf at q\[1, 1\]"),
        (lambda r: r.jacobian(Q3, "nowhere"), r"unknown frame 'nowhere'"),
        (lambda r: r.frame_placement(np.zeros((2, 3)), "nowhere"), r"unknown frame 'nowhere'"),
        (lambda r: r.forward_dynamics(Q3, Q3, Q3, method="euler"), r"method 'euler'"),
        (lambda r: setattr(r, "gravity", (0.0, -9.81)), r"gravity has shape \(2,\), expected \(3,\)"),
        (lambda r: setattr(r, "gravity", (0.0, np.nan, -9.81)), r"gravity"),
        (lambda r: setattr(r, "end_effector", "nowhere"), r"unknown frame 'nowhere'"),
    ],
)
def test_bad_evaluation_inputs_raise_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call(small_robot())


def test_non_numeric_input_raises_a_clear_type_error():
    robot = small_robot()
    with pytest.raises((TypeError, ValueError), match=r"q: .*ArrayLike"):
        robot.inverse_dynamics("abc", Q3, Q3)
    with pytest.raises((TypeError, ValueError), match=r"qd"):
        robot.coriolis(np.zeros((2, 3)), [["a", "b", "c"], ["d", "e", "f"]])


def test_core_rejects_a_bad_frame_index_and_a_stale_workspace():
    robot = small_robot()
    model, data = robot._model, _core.Data(robot._model)
    for frame in (-1, len(robot.frame_names)):
        with pytest.raises(ValueError, match=rf"frame index {frame} out of range"):
            _core.jacobian(model, data, Q3, frame)
        with pytest.raises(ValueError, match=rf"frame index {frame} out of range"):
            _core.frame_placement_batch(model, np.zeros((2, 3)), frame)
    robot.add_body("l4", parent="l3", mass=1.0, inertia=np.eye(3) * 0.01)
    with pytest.raises(ValueError, match=r"data was built for another model"):
        _core.rnea(model, data, np.zeros(4), np.zeros(4), np.zeros(4))


def test_singular_mass_matrix_raises_value_error():
    robot = rd.Robot()
    robot.add_body("massless")
    with pytest.raises(ValueError, match=r"not positive definite"):
        robot.forward_dynamics([0.0], [0.0], [1.0], method="cholesky")


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda r: r.add_body("bad", mass=-1.0), r"body 'bad'.*mass.*-1"),
        (lambda r: r.add_body("bad", mass=1.0, inertia=np.diag([1.0, 1.0, -1.0])),
         r"body 'bad'.*positive semi-definite"),
        (lambda r: r.add_body("bad", mass=1.0, inertia=np.diag([0.1, 0.1, 1.0])), r"body 'bad'.*triangle"),
        (lambda r: r.add_body("bad", mass=np.nan), r"body 'bad'.*finite"),
        (lambda r: r.add_body("bad", com=(0.0, 0.0)), r"com has shape \(2,\), expected \(3,\)"),
        (lambda r: r.add_body("bad", inertia=np.eye(2)), r"inertia has shape \(2, 2\), expected \(3, 3\)"),
        (lambda r: r.add_body("bad", axis=(0, 0)), r"axis has shape \(2,\), expected \(3,\)"),
        (lambda r: r.add_body("bad", axis=(0, 0, 0)), r"joint 'bad_joint' axis is zero"),
        (lambda r: r.add_body("bad", origin=np.eye(3)), r"origin has shape \(3, 3\), expected \(4, 4\)"),
        (lambda r: r.add_body("bad", origin=2 * np.eye(4)), r"origin must be a homogeneous transform"),
        (lambda r: r.add_body("bad", origin=np.diag([1.0, 2.0, 1.0, 1.0])), r"joint 'bad_joint' origin rotation"),
        (lambda r: r.add_body("bad", body_origin=np.zeros((4, 4))), r"body_origin must be a homogeneous transform"),
        (lambda r: r.add_body("bad", joint="ball"), r"joint 'bad_joint': joint type 'ball'"),
        (lambda r: r.add_body("bad", parent="nowhere"), r"unknown frame 'nowhere'"),
        (lambda r: r.add_body("l1"), r"body name 'l1'"),
        (lambda r: r.add_body("bad", joint_name="wrist"), r"joint name 'wrist'"),
        (lambda r: r.add_body("bad", limits={"lower": 1.0, "upper": -1.0}), r"joint 'bad_joint' limits"),
        (lambda r: r.add_body("bad", limits={"max": 1.0}), r"joint 'bad_joint': unknown limit keys \['max'\]"),
        (lambda r: r.add_body("bad", joint="fixed", mass=-2.0), r"body 'bad'.*-2"),
        (lambda r: r.add_frame("tip", "l1"), r"frame name 'tip'"),
        (lambda r: r.add_frame("bad", "nowhere"), r"unknown frame 'nowhere'"),
    ],
)
def test_bad_model_parameters_raise_value_error(build, message):
    with pytest.raises(ValueError, match=message):
        build(small_robot())


@pytest.mark.parametrize(
    "rows, convention, message",
    [
        ([{"a": 1.0, "alhpa": 0.0}], "standard", r"DH row 1: unknown keys \['alhpa'\]"),
        ([{"a": 1.0}, {"type": "spherical"}], "standard", r"DH row 2: joint type 'spherical'"),
        ([{"a": 1.0, "mass": -3.0}], "standard", r"body 'link1'.*-3"),
        ([{"a": np.nan}], "standard", r"DH row 1: parameters must be finite"),
        ([{"a": 1.0}], "craig", r"DH convention 'craig'"),
    ],
)
def test_bad_dh_rows_raise_value_error(rows, convention, message):
    with pytest.raises(ValueError, match=message):
        rd.Robot.from_dh(rows, convention=convention)


LINK = ('<link name="{}"><inertial><mass value="1"/>'
        '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>')


@pytest.mark.parametrize(
    "source, message",
    [
        ("<robot name='r'><link name='a'></robot>", r"malformed URDF"),
        ("<robot name='r'><link name='a'/><joint name='j' type='revolute'><parent link='a'/></joint></robot>",
         r"malformed URDF"),
        (os.path.join("no", "such", "robot.urdf"), r"cannot read URDF file"),
    ],
)
def test_bad_urdf_raises_value_error(source, message):
    with pytest.raises(ValueError, match=message):
        rd.Robot.from_urdf(source)


def test_bad_urdf_options_raise_value_error(panda_urdf):
    with pytest.raises(ValueError, match=r"no link named 'nowhere' \(tip\)"):
        rd.Robot.from_urdf(panda_urdf, tip="nowhere")
    with pytest.raises(ValueError, match=r"no joint named 'nowhere' \(locked_joints\)"):
        rd.Robot.from_urdf(panda_urdf, locked_joints=["nowhere"])
    with pytest.raises(ValueError, match=r"gravity has shape \(2,\)"):
        rd.Robot.from_urdf(panda_urdf, gravity=(0.0, -9.81))
