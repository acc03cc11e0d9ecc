"""Robot.from_mjcf with MuJoCo's free and ball joints, against MuJoCo itself (python/robodyn/_mjcf.py,
docs/architecture.md "MJCF: choices").

At seeded random states (random unit quaternions, random velocities and accelerations) MuJoCo's
mj_fullM, qfrc_bias, forward dynamics (qacc under qfrc_applied), mj_inverse, energies and the
placements of every body and site must equal robodyn's mass_matrix, nonlinear_effects,
forward_dynamics, inverse_dynamics, kinetic and potential energy and frame_placement, to 1e-9,
through the conversions Robot.from_mujoco_state, to_mujoco_acceleration, from_mujoco_force, ...
(quaternions (w, x, y, z) against (x, y, z, w); a free joint's linear velocity, acceleration and
force in world axes against body axes). Models: a floating humanoid (free torso, ball shoulders
and hips off their body origins, hinge elbows and knees, armature and damping), a quadruped on a
free base, bodies with a ball joint among hinges and slides, and the model.xml MuJoCo ships. Then
the conversions on their own, the names, the warnings and the refusals.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np
import pytest

import mujoco
import robodyn as rd
from robodyn import _core

TOL = 1e-9
FREE, BALL = mujoco.mjtJoint.mjJNT_FREE, mujoco.mjtJoint.mjJNT_BALL


@pytest.fixture(scope="module", autouse=True)
def in_scratch_directory(tmp_path_factory):
    """MuJoCo writes MUJOCO_LOG.TXT into the working directory: a scratch one."""
    here = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("mujoco_log"))
    yield
    os.chdir(here)


HUMANOID = """<mujoco model="humanoid">
  <option gravity="0.2 -0.1 -9.81"/>
  <default><joint damping="0.2" armature="0.02"/><geom density="800"/></default>
  <worldbody>
    <body name="torso" pos="0.1 -0.2 1.3" euler="5 -10 20">
      <freejoint name="root"/>
      <geom type="capsule" fromto="0 -0.07 0 0 0.07 0" size="0.07"/>
      <geom type="box" pos="0.01 0 -0.25" size="0.06 0.09 0.12"/>
      <site name="head" pos="0 0 0.2"/>
      <body name="upper_arm_l" pos="0 0.18 0.05" euler="0 20 0">
        <joint name="shoulder_l" type="ball" pos="0.01 -0.02 0.03" armature="0.05"/>
        <geom type="capsule" fromto="0 0 0 0 0.05 -0.25" size="0.04"/>
        <body name="forearm_l" pos="0 0.05 -0.27">
          <joint name="elbow_l" axis="1 0.2 0" pos="0 0 0.02" ref="10"/>
          <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.035"/>
          <site name="hand_l" pos="0.22 0 0"/>
        </body>
      </body>
      <body name="upper_arm_r" pos="0 -0.18 0.05" quat="0.9 0.2 -0.1 0.3">
        <joint name="shoulder_r" type="ball" damping="0.5"/>
        <geom type="capsule" fromto="0 0 0 0 -0.05 -0.25" size="0.04"/>
        <body name="forearm_r" pos="0 -0.05 -0.27">
          <joint name="elbow_r" axis="1 0 0"/>
          <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.035" mass="0.8"/>
        </body>
      </body>
      <body name="pelvis" pos="0 0 -0.45">
        <geom type="capsule" fromto="0 -0.08 0 0 0.08 0" size="0.09"/>
        <body name="thigh_l" pos="0 0.1 -0.04">
          <joint name="hip_l" type="ball" pos="0 -0.01 0.02"/>
          <geom type="capsule" fromto="0 0 0 0 0.01 -0.34" size="0.06"/>
          <body name="shin_l" pos="0 0.01 -0.4">
            <joint name="knee_l" axis="0 -1 0" pos="0 0 0.02"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.3" size="0.049"/>
            <body name="foot_l" pos="0 0 -0.35">
              <joint name="ankle_l" type="ball" pos="0.01 0 0.03"/>
              <geom type="box" pos="0.05 0 -0.02" size="0.1 0.04 0.02"/>
              <site name="sole_l" pos="0.05 0 -0.04"/>
            </body>
          </body>
        </body>
        <body name="thigh_r" pos="0 -0.1 -0.04">
          <joint name="hip_r" type="ball"/>
          <geom type="capsule" fromto="0 0 0 0 -0.01 -0.34" size="0.06"/>
          <body name="shin_r" pos="0 -0.01 -0.4">
            <joint name="knee_r" axis="0 -1 0"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.3" size="0.049"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>"""


def _leg(name: str, x: float, y: float) -> str:
    return f"""
      <body name="{name}_hip" pos="{x} {y} 0">
        <joint name="{name}_abduct" axis="1 0 0" pos="0 0 0.01" armature="0.01"/>
        <geom type="sphere" size="0.04" mass="0.6"/>
        <body name="{name}_thigh" pos="0 {0.08 if y > 0 else -0.08} 0">
          <joint name="{name}_pitch" axis="0 1 0" ref="0.3" damping="0.1"/>
          <geom type="capsule" fromto="0 0 0 0.05 0 -0.2" size="0.025" mass="1"/>
          <body name="{name}_calf" pos="0.05 0 -0.2">
            <joint name="{name}_knee" axis="0 1 0" ref="-0.6"/>
            <geom type="capsule" fromto="0 0 0 -0.03 0 -0.2" size="0.02" mass="0.3"/>
            <site name="{name}_foot" pos="-0.03 0 -0.2"/>
          </body>
        </body>
      </body>"""


QUADRUPED = f"""<mujoco model="quadruped">
  <compiler angle="radian"/>
  <worldbody>
    <body name="pedestal" pos="2 0 0.1"><geom type="box" size="0.1 0.1 0.1" mass="3"/></body>
    <body name="trunk" pos="0 0 0.45" quat="0.8 0.1 -0.2 0.3">
      <joint name="base" type="free"/>
      <inertial pos="0.01 -0.02 0.005" quat="0.9 0.1 0.2 0.3" mass="8" diaginertia="0.05 0.2 0.22"/>
      {_leg("fl", 0.2, 0.1)}{_leg("fr", 0.2, -0.1)}{_leg("hl", -0.2, 0.1)}{_leg("hr", -0.2, -0.1)}
    </body>
  </worldbody>
</mujoco>"""

# a ball among hinge and slide joints in one body (MuJoCo lets only slides follow a ball), a ball
# on a body fixed to the world, and a second free body
MIXED = """<mujoco model="mixed">
  <option gravity="0 -3 -9.81"/>
  <worldbody>
    <body name="gimbal" pos="0.1 0.2 0.3" euler="10 20 30">
      <joint name="swing" pos="0.02 0 0.05" axis="0 1 0" ref="0.4"/>
      <joint name="socket" type="ball" pos="0 0.03 0.01" armature="0.3"/>
      <joint name="reach" type="slide" axis="1 0.5 0" pos="0.1 0 0" ref="0.05" damping="0.4"/>
      <geom type="box" size="0.1 0.05 0.02" pos="0.1 0 0" mass="1.2"/>
      <body name="wrist" pos="0.2 0 0" quat="0.7 0.1 0.6 -0.2">
        <joint name="rail" type="slide" axis="0 0 1"/>
        <joint name="knob" type="ball" pos="0.03 -0.01 0"/>
        <geom type="ellipsoid" size="0.03 0.05 0.08" pos="0.01 0.02 0" mass="0.4"/>
        <site name="tip" pos="0.05 0 0"/>
      </body>
    </body>
    <body name="puck" pos="-0.5 0 0.2">
      <freejoint name="puck_free"/>
      <geom type="cylinder" size="0.1 0.02" pos="0.03 0 0" mass="0.5"/>
      <body name="flag" pos="0 0 0.1">
        <joint name="flag_ball" type="ball"/>
        <geom type="box" size="0.01 0.05 0.08" pos="0 0.05 0.08" mass="0.05"/>
      </body>
    </body>
  </worldbody>
</mujoco>"""

MODELS = {"humanoid": HUMANOID, "quadruped": QUADRUPED, "mixed": MIXED}
MUJOCO_MODEL = Path(mujoco.__file__).parent / "testdata" / "model.xml"  # MuJoCo's own: free, ball, hinge


def load(source) -> tuple:
    """(robot, the warnings it gave)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = rd.Robot.from_mjcf(source)
    assert all(issubclass(w.category, rd.ModelWarning) for w in caught)
    return robot, [str(w.message) for w in caught]


def compiled(source) -> mujoco.MjModel:
    """MuJoCo's model, without what robodyn does not model (constraints, springs, fluid forces,
    gravity compensation, actuators other than motors, which apply no force at ctrl = 0, the
    armature of free joints and of actuators on ball and free joints), as robodyn's warnings say."""
    if isinstance(source, Path):
        m = mujoco.MjModel.from_xml_path(str(source))
    else:
        m = mujoco.MjModel.from_xml_string(source)
    off = mujoco.mjtDisableBit
    m.opt.disableflags |= off.mjDSBL_CONSTRAINT | off.mjDSBL_SPRING | off.mjDSBL_ACTUATION
    m.opt.density = m.opt.viscosity = 0.0
    m.body_gravcomp[:] = 0.0
    m.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    return without_ignored_armature(m)


def without_ignored_armature(m: mujoco.MjModel) -> mujoco.MjModel:
    """MuJoCo's model without the armature, damping and frictionloss robodyn ignores with a warning:
    the armature of free joints, the frictionloss of ball and free joints, and actuators on them."""
    m.dof_armature[m.jnt_type[m.dof_jntid] == FREE] = 0.0
    m.dof_frictionloss[np.isin(m.jnt_type[m.dof_jntid], [FREE, BALL])] = 0.0
    on_joint = m.actuator_trntype == int(mujoco.mjtTrn.mjTRN_JOINT)
    multi_dof = on_joint & np.isin(m.jnt_type[np.where(on_joint, m.actuator_trnid[:, 0], 0)], [int(FREE), int(BALL)])
    m.actuator_armature[multi_dof] = 0.0
    m.actuator_damping[multi_dof] = 0.0
    return m


def random_unit_quaternion(rng) -> np.ndarray:
    x = rng.normal(size=4)
    return x / np.linalg.norm(x)


def random_qpos(m: mujoco.MjModel, rng) -> np.ndarray:
    """Hinges and slides uniform in +-pi and +-0.5, free positions normal, unit quaternions uniform."""
    qpos = np.empty(m.nq)
    for j in range(m.njnt):
        a = m.jnt_qposadr[j]
        if m.jnt_type[j] == FREE:
            qpos[a:a + 3], qpos[a + 3:a + 7] = rng.normal(size=3), random_unit_quaternion(rng)
        elif m.jnt_type[j] == BALL:
            qpos[a:a + 4] = random_unit_quaternion(rng)
        else:
            qpos[a] = rng.uniform(-0.5, 0.5) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE else rng.uniform(-3, 3)
    return qpos


class MuJoCo:
    """MuJoCo's quantities at (qpos, qvel)."""

    def __init__(self, m: mujoco.MjModel) -> None:
        self.m, self.d = m, mujoco.MjData(m)

    def at(self, qpos, qvel, qfrc=None) -> mujoco.MjData:
        self.d.qpos[:], self.d.qvel[:], self.d.ctrl[:] = qpos, qvel, 0.0
        self.d.qfrc_applied[:] = 0.0 if qfrc is None else qfrc
        mujoco.mj_forward(self.m, self.d)
        return self.d

    def mass_matrix(self) -> np.ndarray:
        M = np.zeros((self.m.nv, self.m.nv))
        mujoco.mj_fullM(self.m, self.d, M)
        return M

    def inverse(self, qpos, qvel, qacc) -> np.ndarray:
        self.d.qpos[:], self.d.qvel[:], self.d.qacc[:] = qpos, qvel, qacc
        mujoco.mj_inverse(self.m, self.d)
        return self.d.qfrc_inverse.copy()


def velocity_map(robot: rd.Robot, q: np.ndarray) -> np.ndarray:
    """P with qvel = P qd at q, column by column through to_mujoco_state."""
    return np.array([robot.to_mujoco_state(q, e)[1] for e in np.eye(robot.nv)]).reshape(robot.nv, robot.nv).T


def states(m: mujoco.MjModel, seed: int, count: int = 5):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield random_qpos(m, rng), rng.normal(size=m.nv), rng.normal(size=m.nv), rng.normal(size=m.nv)


SOURCES = {**MODELS, "mujoco:model.xml": MUJOCO_MODEL}


@pytest.mark.parametrize("name", list(SOURCES))
def test_dynamics_match_mujoco(name, assert_close):
    source = SOURCES[name]
    robot, caught = load(source)
    if name in MODELS:
        assert not caught, caught
    oracle = MuJoCo(compiled(source))
    m = oracle.m
    assert (robot.nq, robot.nv) == (m.nq, m.nv)
    assert any(m.jnt_type == FREE)
    for k, (qpos, qvel, qacc, qfrc) in enumerate(states(m, seed=list(SOURCES).index(name))):
        q, qd = robot.from_mujoco_state(qpos, qvel)
        d = oracle.at(qpos, qvel)
        M, P = oracle.mass_matrix(), velocity_map(robot, q)
        assert_close(f"mjcf floating {name} M", robot.mass_matrix(q), P.T @ M @ P, TOL)
        # qfrc_bias is M qacc + bias at qacc = 0, robodyn's h at qdd = 0: they differ by M (P-dot qd)
        h = robot.from_mujoco_force(qpos, d.qfrc_bias + M @ robot.to_mujoco_acceleration(q, qd, np.zeros(m.nv)))
        assert_close(f"mjcf floating {name} h", robot.nonlinear_effects(q, qd), h, TOL)
        assert_close(f"mjcf floating {name} g", robot.gravity_torque(q),
                     robot.from_mujoco_force(qpos, oracle.at(qpos, 0 * qvel).qfrc_bias), TOL)
        # forward dynamics under an applied force, damping included (no frictionloss in these models)
        tau = robot.from_mujoco_force(qpos, qfrc)
        d = oracle.at(qpos, qvel, qfrc)
        assert_close(f"mjcf floating {name} qdd", robot.forward_dynamics(q, qd, tau),
                     robot.from_mujoco_acceleration(qpos, qvel, d.qacc), TOL)
        welded = m.body_weldid == 0  # MuJoCo counts the potential energy of bodies fixed to the world
        U_welded = -np.sum(m.body_mass[welded] * (d.xipos[welded] @ m.opt.gravity))
        assert_close(f"mjcf floating {name} energy", [robot.kinetic_energy(q, qd), robot.potential_energy(q)],
                     [d.energy[1], d.energy[0] - U_welded], TOL)
        for frame in robot.frame_names[1:]:
            kind = mujoco.mjtObj.mjOBJ_SITE if frame in SITES.get(name, ()) else mujoco.mjtObj.mjOBJ_BODY
            i = mujoco.mj_name2id(m, kind, frame)
            if i < 0:
                continue  # a sub-body or in-between body of robodyn
            pos, mat = (d.site_xpos, d.site_xmat) if kind == mujoco.mjtObj.mjOBJ_SITE else (d.xpos, d.xmat)
            T = np.eye(4)
            T[:3, :3], T[:3, 3] = mat[i].reshape(3, 3), pos[i]
            assert_close(f"mjcf floating {name} placement", robot.frame_placement(q, frame), T, TOL)
        # inverse dynamics at an acceleration robodyn's qdd, MuJoCo's qacc
        qdd = qacc
        tau = robot.from_mujoco_force(qpos, oracle.inverse(qpos, qvel, robot.to_mujoco_acceleration(q, qd, qdd)))
        assert_close(f"mjcf floating {name} tau", robot.inverse_dynamics(q, qd, qdd), tau, TOL)


SITES = {"humanoid": ("head", "hand_l", "sole_l"), "quadruped": tuple(f"{leg}_foot" for leg in ("fl", "fr", "hl", "hr")),
         "mixed": ("tip",)}


def test_oracle_models_exercise_what_they_should():
    """Off-centre ball anchors, ball and hinge armature and damping, a rotated free body: the
    placements and the conversions have something to get wrong."""
    m = compiled(HUMANOID)
    balls = m.jnt_type == BALL
    assert np.any(m.jnt_pos[balls]) and np.any(m.dof_armature[m.jnt_type[m.dof_jntid] == BALL])
    assert np.any(m.dof_damping[m.jnt_type[m.dof_jntid] == FREE] == 0)
    assert np.any(compiled(QUADRUPED).qpos0[3:7] != [1, 0, 0, 0])
    m = compiled(MIXED)
    assert list(m.jnt_type[:3]) == [mujoco.mjtJoint.mjJNT_HINGE, BALL, mujoco.mjtJoint.mjJNT_SLIDE]


# ---- the layout ----
def test_coordinates_are_in_mujocos_order():
    """One block per MuJoCo joint in MuJoCo's order; a free joint's six coordinates <joint>_tx ...
    <joint>_rz (body axes), a ball's <joint>_rx, _ry, _rz; the body keeps MuJoCo's name."""
    robot, _ = load(MIXED)
    m = compiled(MIXED)
    expected = []
    for j in range(m.njnt):
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)
        suffixes = {int(FREE): ("tx", "ty", "tz", "rx", "ry", "rz"), int(BALL): ("rx", "ry", "rz")}.get(int(m.jnt_type[j]))
        expected += [f"{name}_{s}" for s in suffixes] if suffixes else [name]
    assert robot.joint_names == expected
    assert robot.model.multi_dof_names == ["socket", "knob", "puck_free", "flag_ball"]
    assert {"gimbal", "wrist", "puck", "flag", "gimbal/socket", "gimbal/socket_rx"} <= set(robot.frame_names)


def test_qpos0_is_the_pose_as_written(assert_close):
    """At MuJoCo's qpos0 every body sits where the file puts it."""
    for source in MODELS.values():
        robot, _ = load(source)
        oracle = MuJoCo(compiled(source))
        d = oracle.at(oracle.m.qpos0, np.zeros(oracle.m.nv))
        q, _ = robot.from_mujoco_state(oracle.m.qpos0, np.zeros(oracle.m.nv))
        for b in range(1, oracle.m.nbody):
            name = mujoco.mj_id2name(oracle.m, mujoco.mjtObj.mjOBJ_BODY, b)
            assert_close("mjcf floating qpos0 placement", robot.frame_placement(q, name)[:3, 3], d.xpos[b], TOL)


def test_free_joint_velocity_in_world_and_body_axes(assert_close):
    """A free body turned 90 degrees about z: MuJoCo's qvel (1, 0, 0) is robodyn's (0, -1, 0), its
    quaternion (w, x, y, z) robodyn's (x, y, z, w)."""
    robot, _ = load('<mujoco><worldbody><body><freejoint name="f"/><geom size="0.1"/></body></worldbody></mujoco>')
    c = np.sqrt(0.5)
    q, qd = robot.from_mujoco_state([1, 2, 3, c, 0, 0, c], [1, 0, 0, 0.1, 0.2, 0.3])
    assert_close("mjcf floating free q", q, [1, 2, 3, 0, 0, c, c], 1e-15)
    q2, qd2 = robot.from_mujoco_state([1, 2, 3, 2 * c, 0, 0, 2 * c], [1, 0, 0, 0.1, 0.2, 0.3])  # MuJoCo normalizes
    assert_close("mjcf floating free q", q2, q, 1e-15)
    assert_close("mjcf floating free qd", qd2, qd, 1e-15)
    assert_close("mjcf floating free qd", qd, [0, -1, 0, 0.1, 0.2, 0.3], 1e-15)
    assert_close("mjcf floating free force", robot.from_mujoco_force([1, 2, 3, c, 0, 0, c], [0, 2, 0, 1, 1, 1]),
                 [2, 0, 0, 1, 1, 1], 1e-15)
    # a body spinning about z with world velocity (1, 0, 0) held: qacc 0, yet d/dt v_b = -omega x v_b
    qdd = robot.from_mujoco_acceleration([0, 0, 0, 1, 0, 0, 0], [1, 0, 0, 0, 0, 2], np.zeros(6))
    assert_close("mjcf floating free qdd", qdd, [0, -2, 0, 0, 0, 0], 1e-15)


def test_conversions_invert_each_other_and_take_batches(assert_close):
    robot, _ = load(HUMANOID)
    m = compiled(HUMANOID)
    rng = np.random.default_rng(7)
    qpos = np.array([random_qpos(m, rng) for _ in range(4)])
    qvel, qacc, qfrc = (rng.normal(size=(4, m.nv)) for _ in range(3))
    q, qd = robot.from_mujoco_state(qpos, qvel)
    back = robot.to_mujoco_state(q, qd)
    assert_close("mjcf floating round trip qpos", back[0], qpos, 1e-15)
    assert_close("mjcf floating round trip qvel", back[1], qvel, 1e-14)
    qdd = robot.from_mujoco_acceleration(qpos, qvel, qacc)
    assert_close("mjcf floating round trip qacc", robot.to_mujoco_acceleration(q, qd, qdd), qacc, 1e-14)
    tau = robot.from_mujoco_force(qpos, qfrc)
    assert_close("mjcf floating round trip qfrc", robot.to_mujoco_force(q, tau), qfrc, 1e-14)
    for t in range(4):  # a batch is its rows
        assert_close("mjcf floating batch q", robot.from_mujoco_state(qpos[t], qvel[t])[1], qd[t], 0.0)
        assert_close("mjcf floating batch qdd", robot.from_mujoco_acceleration(qpos[t], qvel[t], qacc[t]), qdd[t], 0.0)
        # power is invariant: tau . qd = qfrc . qvel
        assert_close("mjcf floating power", tau[t] @ qd[t], qfrc[t] @ qvel[t], 1e-13)


def test_integrate_agrees_with_mujoco_without_linear_velocity(assert_close):
    """MuJoCo integrates a free joint's position in world axes and its rotation separately, robodyn on
    SE(3); they agree where the linear velocity is zero (the rotation, the balls and hinges always)."""
    robot, _ = load(HUMANOID)
    m = compiled(HUMANOID)
    rng = np.random.default_rng(3)
    for _ in range(3):
        qpos, qvel = random_qpos(m, rng), rng.normal(size=m.nv)
        qvel[:3] = 0.0
        q, qd = robot.from_mujoco_state(qpos, qvel)
        mj = qpos.copy()
        mujoco.mj_integratePos(m, mj, qvel, 0.3)
        q1 = _core.integrate(robot.model, q[None], 0.3 * qd[None])[0]
        assert_close("mjcf floating integrate", robot.to_mujoco_state(q1, qd)[0], mj, 1e-12)


# ---- warnings and refusals ----
def test_ball_range_warns_naming_the_joint():
    xml = ('<mujoco><compiler autolimits="true"/><worldbody><body><joint name="cone" type="ball" range="0 45"/>'
           '<geom size="0.1"/></body></worldbody></mujoco>')
    robot, caught = load(xml)
    assert len(caught) == 1 and "joint 'cone': the range of a ball joint" in caught[0] and "0.785398" in caught[0]
    assert np.all(np.isinf(robot.limits.lower)) and np.all(np.isinf(robot.limits.upper))
    with pytest.raises(ValueError, match="joint 'cone': the range of a ball joint"):
        rd.Robot.from_mjcf(xml, strict=True)


def test_free_joint_armature_warns_and_is_ignored(assert_close):
    xml = ('<mujoco><worldbody><body><joint name="f" type="free" armature="0.3"/><geom size="0.1" mass="2"/>'
           '</body></worldbody></mujoco>')
    robot, caught = load(xml)
    assert len(caught) == 1 and "joint 'f': the armature of a free joint is ignored" in caught[0]
    q = np.array([0, 0, 0, 0, 0, 0, 1.0])
    assert_close("mjcf floating free armature M", robot.mass_matrix(q)[:3, :3], 2 * np.eye(3), 1e-14)


def test_actuator_on_a_ball_joint_warns():
    xml = ('<mujoco><worldbody><body><joint name="b" type="ball"/><geom size="0.1"/></body></worldbody>'
           '<actuator><motor name="push" joint="b" gear="0 0 1 0 0 0" armature="0.1"/></actuator></mujoco>')
    robot, caught = load(xml)
    assert len(caught) == 1 and "actuator 'push' on the ball joint 'b' is ignored" in caught[0]
    assert robot.reflected_inertia.size == 0 or not np.any(robot.reflected_inertia)


def test_derived_names_do_not_collide():
    """A body or joint named like a sub-body or coordinate of a ball joint: the ball's gets a suffix."""
    xml = """<mujoco><worldbody>
      <body name="arm_rx"><joint name="j_rx"/><geom size="0.1"/></body>
      <body name="arm"><joint name="j" type="ball"/><geom size="0.1"/></body>
    </worldbody></mujoco>"""
    robot, _ = load(xml)
    assert robot.joint_names == ["j_rx", "j_1_rx", "j_1_ry", "j_1_rz"]
    assert {"arm_rx", "arm_1", "arm_1_rx", "arm_1_ry"} <= set(robot.frame_names)


def test_free_joint_below_the_world_is_mujocos_refusal():
    xml = ('<mujoco><worldbody><body><joint/><geom size="0.1"/><body><freejoint/><geom size="0.1"/></body></body>'
           '</worldbody></mujoco>')
    with pytest.raises(ValueError, match="MuJoCo's compiler refuses it.*free joint can only be used on top level"):
        rd.Robot.from_mjcf(xml)


def test_conversions_refuse_bad_input():
    robot, _ = load(HUMANOID)
    with pytest.raises(ValueError, match=rf"qpos has shape \(3,\), expected \({robot.nq},\) or \(T, {robot.nq}\)"):
        robot.from_mujoco_state(np.zeros(3), np.zeros(robot.nv))
    with pytest.raises(ValueError, match=rf"qvel has shape \({robot.nv},\), expected \(2, {robot.nv}\)"):
        robot.from_mujoco_state(np.zeros((2, robot.nq)), np.zeros(robot.nv))
    qpos = compiled(HUMANOID).qpos0.copy()
    qpos[3:7] = 0.0
    with pytest.raises(ValueError, match=r"qpos: the quaternion qpos\[\.\.\., 3:7\] is zero"):
        robot.from_mujoco_state(qpos, np.zeros(robot.nv))
    with pytest.raises(ValueError, match=r"qvel must be finite, got nan at qvel\[4\]"):
        robot.from_mujoco_state(compiled(HUMANOID).qpos0, np.r_[np.zeros(4), np.nan, np.zeros(robot.nv - 5)])
    planar = rd.Robot()
    planar.add_body("slab", "base", joint="planar", mass=1.0, inertia=np.eye(3), joint_name="floor")
    with pytest.raises(ValueError, match="joint 'floor' is planar, which MuJoCo has no joint for"):
        planar.to_mujoco_state(np.array([0, 0, 1.0, 0]), np.zeros(3))
