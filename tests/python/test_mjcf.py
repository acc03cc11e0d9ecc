"""Robot.from_mjcf against MuJoCo itself (python/robodyn/mjcf.py, docs/architecture.md "MJCF").

MuJoCo compiles the same text; at seeded random configurations its mj_fullM (armature included),
mj_rne at rest and mj_inverse (damping included, constraints disabled so that no frictionloss,
limit or contact force acts) must equal robodyn's mass_matrix, gravity_torque and
inverse_dynamics (less robodyn's Coulomb friction from frictionloss, which MuJoCo treats as a
constraint), and the placements of every body and site MuJoCo's xpos/xmat, to 1e-9. Models:
hand-written MJCF (hinge and slide joints, several joints per body, anchors off the body origin,
ref != 0, rotated bodies, defaults, frames, armature, damping, motors with gears), URDFs of
example-robot-data compiled by MuJoCo, and the MJCF files MuJoCo saves of them. Then the mapping
read back, the refusals and warnings, and a fuzz of random and broken MJCF texts, free and ball
joints included (their oracle: tests/python/test_mjcf_floating.py).
"""

from __future__ import annotations

import os
import pickle
import re
import sys
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import mujoco
import robodyn as rd
from conftest import example_robots_dir
from test_mjcf_floating import random_qpos, velocity_map, without_ignored_armature

TOL = 1e-9
CAMPAIGN = int(os.environ.get("ROBODYN_FUZZ_EXAMPLES", "0"))

@pytest.fixture(scope="module", autouse=True)
def in_scratch_directory(tmp_path_factory):
    """MuJoCo appends its warnings (a singular M of a fuzzed model, NaN in a text) to
    MUJOCO_LOG.TXT in the working directory: a scratch one, not the checkout."""
    here = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("mujoco_log"))
    yield
    os.chdir(here)


# ---- hand-written models ----
ARM = """<mujoco model="arm">
  <compiler angle="degree"/>
  <option gravity="0.3 -0.2 -9.81"/>
  <worldbody>
    <body name="base_link" pos="0.1 0.2 0.3" euler="10 20 30">
      <geom type="box" size="0.1 0.1 0.1" mass="2"/>
      <body name="upper" pos="0 0 0.2" quat="0.9 0.1 0.3 -0.2">
        <joint name="shoulder" axis="0 1 0.3" pos="0.05 -0.02 0.1" ref="20" armature="0.05" damping="0.3"
               range="-90 90"/>
        <joint name="twist" axis="1 0 0" pos="0 0.03 0" ref="-15" damping="0.1"/>
        <geom type="capsule" fromto="0 0 0 0.4 0 0" size="0.04" mass="1.5"/>
        <body name="slider" pos="0.4 0 0" euler="0 90 0">
          <joint name="extend" type="slide" axis="1 1 0" pos="0.3 0.1 0" ref="0.1" armature="0.2"
                 range="-0.2 0.3" frictionloss="0.5"/>
          <geom type="box" size="0.05 0.02 0.03" pos="0.05 0.01 0" mass="0.7"/>
          <body name="hand" pos="0.1 0 0">
            <inertial pos="0.02 0.01 -0.03" quat="0.7 0.2 0.1 0.3" mass="0.4" diaginertia="0.002 0.003 0.004"/>
            <joint name="wrist" axis="0 0 1" pos="0.01 0 0"/>
            <site name="tool" pos="0.1 0 0.02" euler="0 0 45"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="m_shoulder" joint="shoulder" gear="50" forcerange="-2 2" forcelimited="true"/>
    <motor name="m_extend" joint="extend" gear="-20" ctrlrange="-1 1" ctrllimited="true" armature="0.001"
           damping="0.01"/>
  </actuator>
</mujoco>"""

TREE = """<mujoco model="tree">
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 -9.81 -2"/>
  <default>
    <joint damping="0.05" armature="0.01"/>
    <default class="heavy"><geom density="3000"/></default>
  </default>
  <worldbody>
    <body name="pedestal" pos="0 0 0.5"><geom type="cylinder" size="0.1 0.5" mass="20"/></body>
    <body name="carriage" pos="0.2 -0.1 1.0" quat="0.5 0.5 0.5 0.5">
      <joint name="rail" type="slide" axis="0 0 1" ref="-0.3" range="-1 1" actuatorfrcrange="-40 40"/>
      <joint name="yaw" axis="0 1 0" pos="0.1 0 0" ref="0.7"/>
      <joint name="lift" type="slide" axis="0.2 0.3 1" ref="0.05"/>
      <geom class="heavy" type="box" size="0.05 0.1 0.08" pos="0.02 0 0.01"/>
      <frame pos="0 0.1 0" euler="0.3 0 0.2">
        <body name="left" pos="0.3 0 0">
          <joint name="left_pitch" axis="1 0 0" pos="0 -0.05 0" ref="-1.2" range="-2 2"/>
          <geom class="heavy" type="capsule" fromto="0 0 0 0 0.3 0.05" size="0.02"/>
          <body name="left_tip" pos="0 0.3 0.05" euler="0.4 -0.2 1.1">
            <geom type="sphere" size="0.03" pos="0.01 0 0" mass="0.2"/>
            <site name="left_tool" pos="0 0 0.04"/>
          </body>
        </body>
      </frame>
      <body name="right" pos="-0.2 0 0" euler="0 0 3">
        <joint name="right_roll" axis="0 0 1" pos="0.02 0 0.03"/>
        <joint name="right_pitch" axis="0 1 0" ref="0.4"/>
        <geom type="ellipsoid" size="0.03 0.04 0.12" mass="0.6"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="rail_motor" joint="rail" gear="100" ctrlrange="-0.5 0.5" gainprm="2" forcerange="-0.6 0.6"
           armature="2e-5"/>
    <motor name="pitch_motor" joint="left_pitch" gear="30"/>
  </actuator>
</mujoco>"""

CARTESIAN = """<mujoco model="cartesian">
  <option gravity="0 -9.81 0"/>
  <worldbody>
    <body name="x">
      <joint name="jx" type="slide" axis="1 0 0" armature="0.5"/>
      <joint name="jy" type="slide" axis="0 1 0" armature="0.4"/>
      <joint name="jz" type="hinge" axis="0 0 1" armature="0.1" pos="0.1 0.2 0"/>
      <geom type="box" size="0.2 0.1 0.05" pos="0.3 0.1 0" mass="3"/>
    </body>
  </worldbody>
</mujoco>"""

HAND_MODELS = {"arm": ARM, "tree": TREE, "cartesian": CARTESIAN}

# ---- URDFs of example-robot-data, compiled by MuJoCo ----
URDFS = {
    "panda": ("panda_description", "urdf", "panda.urdf"),
    "ur5": ("ur_description", "urdf", "ur5_robot.urdf"),
    "talos_left_arm": ("talos_data", "robots", "talos_left_arm.urdf"),
    "kinova": ("kinova_description", "robots", "kinova.urdf"),
}


def urdf_text(name: str) -> str:
    """The URDF without <visual> and <collision> (their meshes are not installed); its inertias
    are in <inertial>, so the dynamics do not change."""
    text = example_robots_dir().joinpath(*URDFS[name]).read_text()
    return re.sub(r"<(visual|collision)\b.*?</\1>", "", text, flags=re.S)


@pytest.fixture(scope="module")
def sources(tmp_path_factory) -> dict:
    """{model: MJCF text, URDF text or a file MuJoCo saved}."""
    out = dict(HAND_MODELS)
    folder = tmp_path_factory.mktemp("mjcf")
    for name in URDFS:
        text = urdf_text(name)
        out[f"urdf:{name}"] = text
        path = folder / f"{name}.xml"
        mujoco.mj_saveLastXML(str(path), mujoco.MjModel.from_xml_string(text))
        out[f"saved:{name}"] = path
    return out


MODEL_NAMES = list(HAND_MODELS) + [f"urdf:{n}" for n in URDFS] + [f"saved:{n}" for n in URDFS]


def compiled(source) -> mujoco.MjModel:
    if isinstance(source, str):
        return mujoco.MjModel.from_xml_string(source)
    return mujoco.MjModel.from_xml_path(str(source))


def load(source, **options) -> tuple:
    """(robot, the warnings it gave)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = rd.Robot.from_mjcf(source, **options)
    return robot, list(caught)


class MuJoCo:
    """MuJoCo's evaluation of a compiled model, without constraint forces."""

    def __init__(self, m: mujoco.MjModel) -> None:
        m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
        self.m, self.d = m, mujoco.MjData(m)

    def _at(self, q, qd=None) -> None:
        self.d.qpos[:] = q
        self.d.qvel[:] = 0.0 if qd is None else qd
        mujoco.mj_forward(self.m, self.d)

    def mass_matrix(self, q) -> np.ndarray:
        self._at(q)
        M = np.zeros((self.m.nv, self.m.nv))
        mujoco.mj_fullM(self.m, self.d, M)
        return M

    def gravity_torque(self, q) -> np.ndarray:
        self._at(q)
        g = np.zeros(self.m.nv)
        mujoco.mj_rne(self.m, self.d, 0, g)
        return g

    def inverse_dynamics(self, q, qd, qdd) -> np.ndarray:
        self.d.qpos[:], self.d.qvel[:], self.d.qacc[:] = q, qd, qdd
        mujoco.mj_inverse(self.m, self.d)
        return self.d.qfrc_inverse.copy()

    def placements(self, q) -> dict:
        """{body or site name: 4x4 placement in the world}."""
        self._at(q)
        out = {}
        for kind, count, pos, mat in ((mujoco.mjtObj.mjOBJ_BODY, self.m.nbody, self.d.xpos, self.d.xmat),
                                      (mujoco.mjtObj.mjOBJ_SITE, self.m.nsite, self.d.site_xpos, self.d.site_xmat)):
            for k in range(count):
                T = np.eye(4)
                T[:3, :3], T[:3, 3] = mat[k].reshape(3, 3), pos[k]
                out[mujoco.mj_id2name(self.m, kind, k)] = T
        return out


def samples(m: mujoco.MjModel, seed: int, count: int = 5):
    """Seeded random (q, qd, qdd): q uniform within the joint ranges (+-pi, +-0.5 m without one)."""
    rng = np.random.default_rng(seed)
    slide = m.jnt_type == mujoco.mjtJoint.mjJNT_SLIDE
    lo = np.where(m.jnt_limited, m.jnt_range[:, 0], np.where(slide, -0.5, -np.pi))
    hi = np.where(m.jnt_limited, m.jnt_range[:, 1], np.where(slide, 0.5, np.pi))
    for _ in range(count):
        yield rng.uniform(lo, hi), rng.normal(size=m.nv), rng.normal(size=m.nv)


# ---- the oracle comparison ----
@pytest.mark.parametrize("name", MODEL_NAMES)
def test_dynamics_and_placements_match_mujoco(name, sources, assert_close):
    source = sources[name]
    robot, caught = load(source)
    assert all(issubclass(w.category, rd.ModelWarning) for w in caught)
    if name in HAND_MODELS:
        assert not caught, [str(w.message) for w in caught]
    oracle = MuJoCo(compiled(source))
    assert robot.dof == oracle.m.nv
    joints = [mujoco.mj_id2name(oracle.m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(oracle.m.njnt)]
    assert robot.joint_names == joints
    for q, qd, qdd in samples(oracle.m, seed=MODEL_NAMES.index(name)):
        assert_close(f"mjcf {name} M", robot.mass_matrix(q), oracle.mass_matrix(q), TOL)
        assert_close(f"mjcf {name} g", robot.gravity_torque(q), oracle.gravity_torque(q), TOL)
        tau = robot.inverse_dynamics(q, qd, qdd) - robot.friction.coulomb * np.sign(qd)
        assert_close(f"mjcf {name} tau", tau, oracle.inverse_dynamics(q, qd, qdd), TOL)
        for frame, T in oracle.placements(q).items():
            assert_close(f"mjcf {name} placement", robot.frame_placement(q, frame), T, TOL)


def test_damping_and_armature_enter_the_comparison(sources):
    """The oracle models exercise what they should: damping, armature and ref change the numbers."""
    for name in ("arm", "tree", "urdf:panda"):
        m = compiled(sources[name])
        assert np.any(m.dof_damping) and (name == "urdf:panda" or np.any(m.dof_armature))
    assert np.any(compiled(ARM).qpos0) and np.any(compiled(TREE).qpos0)


# ---- the mapping read back ----
def test_arm_mapping():
    robot, caught = load(ARM)
    assert not caught
    assert robot.name == "arm"
    assert robot.joint_names == ["shoulder", "twist", "extend", "wrist"]
    assert robot.joint_types == ["revolute", "revolute", "prismatic", "revolute"]
    # the massless body between the two joints of "upper", named <body>/<joint>
    assert robot.body_names == ["upper/shoulder", "upper", "slider", "hand"]
    assert robot.frame_names == ["world", "base_link", "upper/shoulder", "upper", "slider", "hand", "tool"]
    assert robot.masses[0] == 0.0
    np.testing.assert_allclose(robot.gravity, [0.3, -0.2, -9.81], rtol=0, atol=0)
    limits = robot.limits
    np.testing.assert_allclose(limits.lower, [-np.pi / 2, -np.inf, -0.2, -np.inf], rtol=1e-15)
    np.testing.assert_allclose(limits.upper, [np.pi / 2, np.inf, 0.3, np.inf], rtol=1e-15)
    # effort: |gear| x forcerange (50 x 2), |gear| x gain x ctrlrange (20 x 1 x 1)
    np.testing.assert_array_equal(limits.effort, [100.0, np.inf, 20.0, np.inf])
    # B_m = armature (+ gear^2 x the actuator's armature), I_m = B_m / gear^2 on joints with armature
    B = np.array([0.05, 0.0, 0.2 + 400 * 0.001, 0.0])
    np.testing.assert_allclose(robot.reflected_inertia, np.diag(B), rtol=1e-15, atol=0)
    np.testing.assert_allclose(robot.rotor_inertia, [0.05 / 2500, 0.6 / 400], rtol=1e-15)
    np.testing.assert_array_equal(robot.transmission, [[50.0, 0, 0, 0], [0, 0, -20.0, 0]])
    np.testing.assert_allclose(robot.friction.viscous, [0.3, 0.1, 400 * 0.01, 0.0], rtol=1e-15)
    np.testing.assert_array_equal(robot.friction.coulomb, [0.0, 0.0, 0.5, 0.0])


def test_motors_on_some_joints_only(assert_close):
    """Armature on two of four joints: a Gamma of two rows, which forward dynamics (ABA, diagonal
    B_m) and pickling carry."""
    robot, _ = load(ARM)
    copy = pickle.loads(pickle.dumps(robot))
    np.testing.assert_array_equal(copy.transmission, robot.transmission)
    q, qd, qdd = next(samples(compiled(ARM), seed=3))
    tau = robot.inverse_dynamics(q, qd, qdd)
    for method in ("aba", "cholesky"):
        assert_close("mjcf partial motors qdd", copy.forward_dynamics(q, qd, tau, method=method), qdd, TOL)
    # tau = Gamma^T tau_m holds with two motors; Gamma^-1 does not exist
    G = robot.transmission
    np.testing.assert_array_equal(robot.joint_torque([1.0, -2.0]), np.array([1.0, -2.0]) @ G)
    for call in (lambda: robot.motor_torque(tau), lambda: robot.motor_side(q, search=False)):
        with pytest.raises(ValueError, match=f"{G.shape[0]} motors on {robot.dof} joints"):
            call()


def test_tree_mapping():
    robot, _ = load(TREE)
    assert robot.body_names == ["carriage/rail", "carriage/yaw", "carriage", "left", "right/right_roll", "right"]
    assert "left_tip" in robot.frame_names  # welded to "left", merged into it
    # effort: min(|gear| forcerange, |gear| gain ctrlrange) = 100 x min(0.6, 2 x 0.5), and actuatorfrcrange
    np.testing.assert_allclose(robot.limits.effort, [40.0, np.inf, np.inf, np.inf, np.inf, np.inf], rtol=1e-15)
    assert robot.limits.lower[0] == -1.0 and robot.limits.upper[3] == 2.0  # autolimits
    # every joint has armature (the default class): one motor each, gear 100 and 30 where a motor acts
    np.testing.assert_array_equal(np.diag(robot.transmission), [100, 1, 1, 30, 1, 1])
    np.testing.assert_allclose(np.diag(robot.reflected_inertia), [0.01 + 1e4 * 2e-5] + [0.01] * 5, rtol=1e-15)
    # the pedestal, welded to the world, is a frame of the base; its mass does not move
    assert "pedestal" in robot.frame_names and robot.total_mass == pytest.approx(
        float(compiled(TREE).body_mass[2:].sum()), rel=1e-14)


def test_gravity_option_and_flag():
    robot, _ = load(ARM, gravity=(0.0, 0.0, -1.0))
    np.testing.assert_array_equal(robot.gravity, [0.0, 0.0, -1.0])
    no_gravity = ARM.replace('<option gravity="0.3 -0.2 -9.81"/>',
                             '<option gravity="0.3 -0.2 -9.81"><flag gravity="disable"/></option>')
    robot, _ = load(no_gravity)
    np.testing.assert_array_equal(robot.gravity, np.zeros(3))
    np.testing.assert_array_equal(robot.gravity_torque(np.ones(4)), np.zeros(4))


def test_friction_false_drops_damping_and_frictionloss(assert_close):
    robot, _ = load(ARM, friction=False)
    assert not np.any(robot.friction.viscous) and not np.any(robot.friction.coulomb)
    m = compiled(ARM)
    m.dof_damping[:] = 0.0
    m.actuator_damping[:] = 0.0
    oracle = MuJoCo(m)
    for q, qd, qdd in samples(m, seed=1):
        assert_close("mjcf friction=False tau", robot.inverse_dynamics(q, qd, qdd), oracle.inverse_dynamics(q, qd, qdd),
                     TOL)
    # the armature stays: it is inertia, not friction
    assert robot.reflected_inertia[0, 0] == pytest.approx(0.05, rel=1e-15)


def test_disabled_damper_and_frictionloss_follow_the_model():
    robot, _ = load(ARM.replace('<option gravity="0.3 -0.2 -9.81"/>',
                                '<option gravity="0.3 -0.2 -9.81"><flag damper="disable" frictionloss="disable"/>'
                                '</option>'))
    assert not np.any(robot.friction.viscous) and not np.any(robot.friction.coulomb)


def test_urdf_effort_limits_through_mujoco():
    """MuJoCo turns the URDF's effort limits into actuatorfrcrange: robodyn's effort limits."""
    robot, _ = load(urdf_text("ur5"))
    np.testing.assert_array_equal(robot.limits.effort, [150, 150, 150, 28, 28, 28])


def test_unnamed_objects_get_deterministic_names():
    xml = """<mujoco><worldbody>
      <body><joint/><joint type="slide"/><geom size="0.1"/>
        <body name="body1"><joint name="joint0"/><geom size="0.1"/><site/></body>
      </body></worldbody></mujoco>"""
    robot, _ = load(xml)
    # body 1 is unnamed, but "body1" names body 2; joint 0 unnamed, "joint0" names joint 2
    assert robot.body_names == ["body1_1/joint0_1", "body1_1", "body1"]
    assert robot.joint_names == ["joint0_1", "joint1", "joint0"]
    assert robot.frame_names[-1] == "site0"
    assert rd.Robot.from_mjcf(xml).body_names == robot.body_names


def test_site_named_like_a_body_gets_a_suffix():
    xml = """<mujoco><worldbody><body name="hand"><joint/><geom size="0.1"/><site name="hand"/></body>
      </worldbody></mujoco>"""
    robot, _ = load(xml)
    assert robot.frame_names == ["world", "hand", "hand_1"]


def test_file_with_include(tmp_path, assert_close):
    """A file resolves its includes relative to itself, as MuJoCo's compiler does."""
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "arm.xml").write_text(
        '<mujoco><body name="link"><joint name="j" axis="0 1 0" damping="0.2"/>'
        '<geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.05"/></body></mujoco>')
    main = tmp_path / "robot.mjcf"
    main.write_text('<mujoco model="inc"><worldbody><include file="parts/arm.xml"/></worldbody></mujoco>')
    robot = rd.Robot.from_mjcf(main)
    assert robot.name == "inc" and robot.joint_names == ["j"]
    oracle = MuJoCo(mujoco.MjModel.from_xml_path(str(main)))
    for q, qd, qdd in samples(oracle.m, seed=2):
        assert_close("mjcf include tau", robot.inverse_dynamics(q, qd, qdd), oracle.inverse_dynamics(q, qd, qdd), TOL)


# ---- refusals ----
@pytest.mark.parametrize("text, words", [
    ("<mujoco><worldbody>", "XML"),
    ("<mujoco><worldbody><bodyy/></worldbody></mujoco>", "bodyy"),
    ('<mujoco><worldbody><body><joint type="hinged"/><geom size="0.1"/></body></worldbody></mujoco>', "hinged"),
    ('<mujoco><worldbody><body><joint/><geom size="-1"/></body></worldbody></mujoco>', "geom"),
    ('<mujoco><worldbody><body><joint/></body></worldbody></mujoco>', "mass and inertia"),
    ('<mujoco><worldbody><include file="/nonexistent/part.xml"/></worldbody></mujoco>', "part.xml"),
])
def test_compiler_errors_are_value_errors(text, words):
    with pytest.raises(ValueError, match="MuJoCo's compiler refuses it") as error:
        rd.Robot.from_mjcf(text)
    assert words in str(error.value)


def test_robodyn_refusals_name_the_joint():
    xml = '<mujoco><worldbody><body><joint name="j" damping="-1"/><geom size="0.1"/></body></worldbody></mujoco>'
    with pytest.raises(ValueError, match="'j'"):
        rd.Robot.from_mjcf(xml)
    xml = '<mujoco><worldbody><body><joint name="k" armature="-0.1"/><geom size="0.1"/></body></worldbody></mujoco>'
    with pytest.raises(ValueError, match=r"joint 'k': armature must be finite and non-negative, got -0.1"):
        rd.Robot.from_mjcf(xml)


def test_file_errors_say_why(tmp_path, monkeypatch):
    with pytest.raises(ValueError, match="does not exist"):
        rd.Robot.from_mjcf(tmp_path / "missing.xml")
    with pytest.raises(ValueError, match="is a directory"):
        rd.Robot.from_mjcf(tmp_path)
    path = tmp_path / "robot.xml"
    path.write_text(CARTESIAN)
    assert rd.Robot.from_mjcf(str(path)).dof == 3
    monkeypatch.setattr(rd.mjcf.os, "access", lambda p, mode: False)  # tests run as root, who reads every file
    with pytest.raises(ValueError, match="is not readable"):
        rd.Robot.from_mjcf(path)


def test_without_mujoco_says_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco raises ImportError
    with pytest.raises(ImportError, match=re.escape('pip install "robodyn[mujoco]"')):
        rd.Robot.from_mjcf(CARTESIAN)


# ---- warnings ----
POSITION = """<mujoco><worldbody><body name="b"><joint name="j" axis="0 1 0" {joint}/><geom size="0.1" pos="0 0 -1"/>
  </body></worldbody><actuator>{actuators}</actuator></mujoco>"""


def test_position_actuator_warns_once_and_is_ignored(assert_close):
    xml = POSITION.format(joint="", actuators='<position name="servo" joint="j" kp="30"/>')
    robot, caught = load(xml)
    assert len(caught) == 1 and issubclass(caught[0].category, rd.ModelWarning)
    assert "actuator 'servo'" in str(caught[0].message) and "ignored" in str(caught[0].message)
    assert robot.limits.effort[0] == np.inf and not np.any(robot.reflected_inertia)
    with pytest.raises(ValueError, match="strict=True.*actuator 'servo'"):
        rd.Robot.from_mjcf(xml, strict=True)


def test_actuator_armature_counts_for_every_joint_actuator(assert_close):
    """A position servo's force law is ignored, but its rotor is inertia MuJoCo's qM holds."""
    xml = POSITION.format(joint="", actuators='<position name="servo" joint="j" kp="30" gear="7" armature="0.02"/>')
    robot, caught = load(xml)
    assert len(caught) == 1
    q = np.array([0.3])
    assert_close("mjcf servo armature M", robot.mass_matrix(q), MuJoCo(compiled(xml)).mass_matrix(q), TOL)
    assert robot.reflected_inertia[0, 0] == pytest.approx(49 * 0.02, rel=1e-15)


def test_stiff_joint_warns():
    robot, caught = load(POSITION.format(joint='stiffness="5"', actuators=""))
    assert len(caught) == 1
    message = str(caught[0].message)
    assert "stiffness" in message and "'j'" in message and "strict=True" in message
    assert robot.dof == 1
    # with springs disabled the stiffness does nothing: no warning
    quiet = POSITION.format(joint='stiffness="5"', actuators="").replace(
        "<mujoco>", '<mujoco><option><flag spring="disable"/></option>')
    assert not load(quiet)[1]


@pytest.mark.parametrize("xml, words", [
    ('<mujoco><worldbody><body name="b" gravcomp="1"><joint name="j"/><geom size="0.1"/></body></worldbody></mujoco>',
     ["gravcomp", "'b'"]),
    ('<mujoco><option density="1.2"/><worldbody><body><joint/><geom size="0.1"/></body></worldbody></mujoco>',
     ["fluid"]),
    ('<mujoco><worldbody><body><joint name="a"/><geom size="0.1"/></body><body><joint name="b"/><geom size="0.1"/>'
     '</body></worldbody><equality><joint name="couple" joint1="a" joint2="b"/></equality></mujoco>',
     ["equality", "'couple'"]),
    ('<mujoco><worldbody><body><joint name="a"/><geom size="0.1"/></body></worldbody><tendon><fixed name="t">'
     '<joint joint="a" coef="1"/></fixed></tendon><actuator><motor name="tm" tendon="t"/></actuator></mujoco>',
     ["tendons 't'", "actuator 'tm'"]),
    ('<mujoco><worldbody><body><joint name="a"/><geom size="0.1"/></body></worldbody><actuator>'
     '<motor name="m" joint="a" forcerange="-1 3" forcelimited="true"/></actuator></mujoco>',
     ["not symmetric"]),
])
def test_unmodelled_parts_warn(xml, words):
    robot, caught = load(xml)
    messages = " | ".join(str(w.message) for w in caught)
    assert caught and all(issubclass(w.category, rd.ModelWarning) for w in caught)
    for word in words:
        assert word in messages
    with pytest.raises(ValueError, match="strict=True"):
        rd.Robot.from_mjcf(xml, strict=True)


def test_massless_welded_body_keeps_its_rotational_inertia(assert_close):
    """MuJoCo counts the rotational inertia of a massless body welded to a moving one; so does robodyn."""
    xml = """<mujoco><worldbody><body><joint axis="0 1 0"/><geom size="0.1" pos="0 0 -1"/>
      <body name="disk"><inertial pos="0 0 0" mass="0" diaginertia="0.5 0.5 0.5"/></body>
      </body></worldbody></mujoco>"""
    robot, caught = load(xml)
    assert not caught
    q = np.array([0.2])
    assert_close("mjcf massless welded M", robot.mass_matrix(q), MuJoCo(compiled(xml)).mass_matrix(q), TOL)


# ---- fuzzing: only a Robot that matches MuJoCo, a ValueError or a ModelWarning ----
def fuzz(examples: int):
    """`examples` derandomized examples, or a random campaign of ROBODYN_FUZZ_EXAMPLES."""
    return settings(max_examples=CAMPAIGN or examples, deadline=None, derandomize=not CAMPAIGN,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


BAD_VALUES = ["nan", "inf", "-inf", "1e400", "abc", "", "1 2", "-1", "0", "1e-300", "0x10"]
number = st.floats(-2.0, 2.0, allow_nan=False).map(lambda x: f"{x:.6g}")


def triple(draw) -> str:
    return " ".join(draw(number) for _ in range(3))


@st.composite
def joint_xml(draw, name: str, kind: str = "") -> str:
    kind = kind or draw(st.sampled_from(["hinge"] * 6 + ["slide"] * 4 + ["ball", "free"]))
    attrs = {"name": name, "type": kind, "axis": triple(draw), "pos": triple(draw)}
    for key, values in (("ref", number), ("armature", st.sampled_from(["0", "0.01", "0.3"])),
                        ("damping", st.sampled_from(["0", "0.2"])), ("frictionloss", st.sampled_from(["0", "0.1"])),
                        ("range", st.sampled_from(["-1 1", "-0.5 2", "1 -1"])),
                        ("stiffness", st.sampled_from(["0", "3"]))):
        if draw(st.booleans()):
            attrs[key] = draw(values)
    return "<joint " + " ".join(f'{k}="{v}"' for k, v in attrs.items()) + "/>"


@st.composite
def mass_xml(draw) -> str:
    kind = draw(st.sampled_from(["inertial", "geom", "geom", "none"]))
    if kind == "inertial":
        x, y, z = draw(st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3))
        moments = f"{y + z + 1e-3:.6g} {x + z + 1e-3:.6g} {x + y + 1e-3:.6g}"
        return (f'<inertial pos="{triple(draw)}" quat="{triple(draw)} 1" mass="{draw(st.floats(0.01, 10.0)):.6g}" '
                f'diaginertia="{moments}"/>')
    if kind == "geom":
        shape = draw(st.sampled_from(["sphere", "box", "capsule", "ellipsoid", "cylinder"]))
        size = " ".join(f"{draw(st.floats(0.01, 0.5)):.6g}" for _ in range(3))
        return f'<geom type="{shape}" size="{size}" pos="{triple(draw)}" mass="{draw(st.floats(0.01, 5.0)):.6g}"/>'
    return ""


@st.composite
def mjcf_texts(draw) -> str:
    """A random tree of bodies with 0-3 joints each (hinge, slide, ball, free: MuJoCo refuses a free
    joint below the world, a rotation after a ball, more than 6 dofs in a body), masses from
    inertials or geoms, actuators, and possibly one attribute value replaced by a bad one."""
    n = draw(st.integers(1, 5))
    parent = [draw(st.integers(0, k)) for k in range(n)]  # body k + 1 hangs from body parent[k] (0: world)
    joints, bodies = [], []
    for k in range(n):
        names = [f"j{k}_{i}" for i in range(draw(st.sampled_from([0, 1, 1, 2, 3])))]
        kinds = [""] * len(names)
        if names and draw(st.booleans()):
            kinds[-1] = "ball"  # last: MuJoCo lets only slides follow a ball
        if parent[k] == 0 and draw(st.integers(0, 2)) == 0:
            names, kinds = [f"j{k}_0"], ["free"]  # alone, in a body on the world, as MuJoCo demands
        joints += names
        bodies.append("".join(draw(joint_xml(name, kind)) for name, kind in zip(names, kinds)) + draw(mass_xml()))

    def body(k: int) -> str:
        children = "".join(body(c + 1) for c in range(n) if parent[c] == k)
        orientation = draw(st.sampled_from(["", f' quat="{triple(draw)} 1"', f' euler="{triple(draw)}"']))
        return f'<body name="b{k}" pos="{triple(draw)}"{orientation}>{bodies[k - 1]}{children}</body>'

    world = "".join(body(c + 1) for c in range(n) if parent[c] == 0)
    actuators = ""
    for i in range(draw(st.integers(0, 2)) if joints else 0):
        kind = draw(st.sampled_from(["motor", "motor", "position", "velocity"]))
        extra = draw(st.sampled_from(["", ' ctrlrange="-1 1"', ' forcerange="-2 2"', ' armature="0.01"']))
        actuators += f'<{kind} name="a{i}" joint="{draw(st.sampled_from(joints))}" gear="{draw(number)}"{extra}/>'
    text = (f'<mujoco model="fuzz"><option gravity="{triple(draw)}"/><worldbody>{world}</worldbody>'
            f"<actuator>{actuators}</actuator></mujoco>")
    if draw(st.booleans()):
        values = list(re.finditer(r'="([^"]*)"', text))
        spot = draw(st.sampled_from(values))
        text = text[:spot.start(1)] + draw(st.sampled_from(BAD_VALUES)) + text[spot.end(1):]
    return text


def check_text(text: str) -> None:
    """Robodyn loads `text` exactly when MuJoCo compiles it and robodyn can represent it; a loaded
    model has MuJoCo's M(q) and g(q); nothing but ValueError and ModelWarning escapes."""
    try:
        m = mujoco.MjModel.from_xml_string(text)
    except ValueError:
        m = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            robot = rd.Robot.from_mjcf(text)
        except ValueError as error:
            message, robot = str(error), None
    assert all(issubclass(w.category, rd.ModelWarning) for w in caught), [str(w.message) for w in caught]
    if m is None:
        assert robot is None, "robodyn loaded what MuJoCo's compiler refuses"
        return
    if robot is None:
        # refused although MuJoCo compiles it: a text that is no MJCF text (a path then), or an
        # item robodyn cannot represent, named in quotes
        assert not text.lstrip().startswith("<") or re.match(r"(joints?|body|site|actuator) '|gravity", message), \
            message
        return
    oracle = MuJoCo(without_ignored_armature(m))  # robodyn warns about it
    qpos = random_qpos(m, np.random.default_rng(0))
    q, _ = robot.from_mujoco_state(qpos, np.zeros(m.nv))
    P = velocity_map(robot, q)  # qvel = P qd: M = P^T M_mujoco P, g = P^T g_mujoco
    M = P.T @ oracle.mass_matrix(qpos) @ P
    assert np.linalg.norm(robot.mass_matrix(q) - M) <= TOL * max(1.0, np.linalg.norm(M))
    g = P.T @ oracle.gravity_torque(qpos)
    assert np.linalg.norm(robot.gravity_torque(q) - g) <= TOL * max(1.0, np.linalg.norm(g))


@given(mjcf_texts())
@fuzz(150)
def test_random_mjcf_matches_mujoco_or_refuses(text):
    check_text(text)


@st.composite
def mutated(draw) -> str:
    """A hand-written model cut, with a span deleted, or with characters inserted."""
    text = draw(st.sampled_from(list(HAND_MODELS.values())))
    i = draw(st.integers(0, len(text)))
    j = draw(st.integers(i, min(len(text), i + 40)))
    kind = draw(st.sampled_from(["truncate", "delete", "insert", "duplicate"]))
    if kind == "truncate":
        return text[:i]
    if kind == "delete":
        return text[:i] + text[j:]
    if kind == "insert":
        insert = draw(st.sampled_from(['"', "<", ">", "/>", "<body>", "<joint/>", ' x="1"', "-", "e9", "\0"]))
        return text[:i] + insert + text[i:]
    return text[:j] + text[i:j] + text[j:]


@given(mutated())
@fuzz(150)
def test_mutated_mjcf_matches_mujoco_or_refuses(text):
    check_text(text)
