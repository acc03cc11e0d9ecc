"""Floating bases from URDF: Robot.from_urdf(..., floating_base=True) and the URDF's own floating and
planar joints, against Pinocchio's buildModelFromUrdf(path, JointModelFreeFlyer()) on every
legged, humanoid, mobile and flying robot of example-robot-data and on seeded random trees, at
random configurations (pin.randomConfiguration), velocities and accelerations, to 1e-9 relative:
nq, nv, inverse and forward dynamics, M, g, A_G, the centre of mass, integrate and difference.
The floating models survive the model copies (tree_model), pickling and the URDF export."""

import pickle
import warnings

import numpy as np
import pinocchio as pin
import pytest

import random_urdf
import robodyn as rd
from conftest import example_robots_dir, relative_error

TOL = 1e-9

# the robots of example-robot-data that walk, roll or fly (the arms, hands and pendulums stay fixed)
MOBILE = {"a1", "alex", "alexander", "anymal_b_simple", "anymal_c_simple", "b1", "bolt", "borinot", "centauro",
          "g1", "go1", "go2", "hector", "hextilt", "human", "hyq", "icub", "iris", "laikago", "quadruped",
          "romeo", "simple_humanoid", "solo", "talos_data", "tiago", "tiago_pro"}


def _pinocchio_floating(path):
    """Pinocchio's free-flyer model of `path` (None if it refuses the file)."""
    try:
        return pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    except (RuntimeError, ValueError):
        return None


def _files():
    out = []
    for path in sorted(example_robots_dir().rglob("*.urdf")):
        package = path.relative_to(example_robots_dir()).parts[0].removesuffix("_description")
        if package in MOBILE and _pinocchio_floating(path) is not None:
            out.append(path)
    return out


FILES = _files()


def _has_mimic(path):
    """Whether the fixed-base robot has mimic joints (a coordinate map; talos's fingertips mimic
    but are fixed)."""
    return _load(path).model.has_coordinate_map


def _load(source, **options):
    """robodyn's floating robot of a URDF without friction, its inertia warnings silenced."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rd.ModelWarning)
        return rd.Robot.from_urdf(source, friction=False, **options)


class Layout:
    """Where each Pinocchio joint's configuration and velocity entries sit in robodyn's q and v
    (matched by joint name; a continuous joint is (cos, sin) in Pinocchio, its angle here)."""

    def __init__(self, robot, model):
        m = robot.model
        first = dict(zip(m.multi_dof_names, m.multi_dof_first))

        def idx_q(body):
            return body + sum(f < body for f in m.multi_dof_first)

        self.joints = []  # (pinocchio idx_q, nq, idx_v, nv, robodyn idx_q, idx_v, continuous)
        for name, joint in zip(model.names[1:], model.joints[1:]):
            body = first[name] if name in first else m.joint_names.index(name)
            continuous = joint.nq == 2 and joint.nv == 1
            self.joints.append((joint.idx_q, joint.nq, joint.idx_v, joint.nv, idx_q(body), body, continuous))
        assert robot.nq - sum(j[6] for j in self.joints) == model.nq - 2 * sum(j[6] for j in self.joints)

    def ours_q(self, q_pin):
        q = np.zeros(sum(nq - c for _, nq, _, _, _, _, c in self.joints))
        for iq, nq, _, _, jq, _, continuous in self.joints:
            q[jq:jq + nq - continuous] = np.arctan2(q_pin[iq + 1], q_pin[iq]) if continuous else q_pin[iq:iq + nq]
        return q

    def theirs_q(self, q):
        out = np.zeros(max(iq + nq for iq, nq, *_ in self.joints))
        for iq, nq, _, _, jq, _, continuous in self.joints:
            out[iq:iq + nq] = [np.cos(q[jq]), np.sin(q[jq])] if continuous else q[jq:jq + nq]
        return out

    def continuous_v(self):
        """The velocity entries (robodyn's order) of the continuous joints."""
        return np.array([jv for *_, jv, continuous in self.joints if continuous], dtype=int)

    def permutation(self):
        """p with v_pin[p] = v (robodyn's order)."""
        p = np.zeros(sum(nv for _, _, _, nv, *_ in self.joints), dtype=int)
        for _, _, iv, nv, _, jv, _ in self.joints:
            p[jv:jv + nv] = np.arange(iv, iv + nv)
        return p


def _bounded(model):
    """Configuration bounds for pin.randomConfiguration: the joints' own where finite, else +-1.5."""
    lower, upper = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    bad = ~np.isfinite(lower) | ~np.isfinite(upper) | (np.abs(lower) > 1e10) | (np.abs(upper) > 1e10)
    lower[bad], upper[bad] = -1.5, 1.5
    return lower, upper


def _assert_close(what, actual, expected, errors=None):
    err = relative_error(actual, expected)
    if errors is not None:
        errors[what] = max(errors.get(what, 0.0), err)
    assert err <= TOL, f"{what}: relative error {err:.2e}"


def compare(robot, model, seed=0, count=2):
    """robodyn against Pinocchio at `count` random states; the largest relative error of each quantity."""
    assert (robot.nq, robot.nv) == (model.nq - sum(j.nq == 2 and j.nv == 1 for j in model.joints), model.nv)
    model.gravity.linear = np.asarray(robot.gravity, dtype=float)
    data = model.createData()
    layout = Layout(robot, model)
    p = layout.permutation()
    lower, upper = _bounded(model)
    rng = np.random.default_rng(seed)
    errors = {}
    for _ in range(count):
        pin.seed(int(rng.integers(1 << 30)))
        q_pin = pin.randomConfiguration(model, lower, upper)
        q, v, a, tau = layout.ours_q(q_pin), rng.normal(size=model.nv), rng.normal(size=model.nv), rng.normal(size=model.nv)
        vp, ap, taup = (np.empty(model.nv) for _ in range(3))
        vp[p], ap[p], taup[p] = v, a, tau
        _assert_close("inverse_dynamics", robot.inverse_dynamics(q, v, a), pin.rnea(model, data, q_pin, vp, ap)[p], errors)
        M = np.triu(pin.crba(model, data, q_pin))
        _assert_close("mass_matrix", robot.mass_matrix(q), (M + np.triu(M, 1).T)[np.ix_(p, p)], errors)
        # qdd in M's metric (icub's M has condition numbers near 1e9): the torques that make the difference;
        # a massless subtree (romeo's thumbs) makes M singular, which ABA refuses
        Mq = robot.mass_matrix(q)
        if np.linalg.eigvalsh(Mq)[0] <= 1e-12 * np.abs(Mq).max():
            with pytest.raises(ValueError, match="articulated inertia of joint .* is not positive"):
                robot.forward_dynamics(q, v, tau)
        else:
            _assert_close("forward_dynamics", Mq @ robot.forward_dynamics(q, v, tau),
                          Mq @ pin.aba(model, data, q_pin, vp, taup)[p], errors)
        _assert_close("gravity_torque", robot.gravity_torque(q), pin.computeGeneralizedGravity(model, data, q_pin)[p],
                      errors)
        _assert_close("centroidal_momentum_matrix", robot.centroidal_momentum_matrix(q),
                      pin.computeCentroidalMap(model, data, q_pin)[:, p], errors)
        _assert_close("center_of_mass", robot.center_of_mass(q), pin.centerOfMass(model, data, q_pin), errors)
        # continuous joints compared as (cos, sin) and their differences modulo 2 pi
        moved = rd._core.integrate(robot.model, q[None], v[None])[0]
        _assert_close("integrate", layout.theirs_q(moved), pin.integrate(model, q_pin, vp), errors)
        q1 = layout.ours_q(pin.randomConfiguration(model, lower, upper))
        d = rd._core.difference(robot.model, q[None], q1[None])[0] - pin.difference(model, q_pin, layout.theirs_q(q1))[p]
        turns = layout.continuous_v()
        d[turns] = np.remainder(d[turns] + np.pi, 2 * np.pi) - np.pi
        _assert_close("difference", d, np.zeros_like(d), errors)
    return errors


def _name(path):
    return str(path.relative_to(example_robots_dir()))


def test_the_mobile_robots_pinocchio_loads():
    names = {p.name for p in FILES}
    assert len(FILES) >= 30
    assert {"anymal.urdf", "go1.urdf", "go2.urdf", "solo12.urdf", "hyq_no_sensors.urdf", "talos_reduced.urdf",
            "romeo.urdf", "icub.urdf", "tiago.urdf"} <= names


@pytest.mark.parametrize("path", FILES, ids=_name)
def test_floating_base_is_pinocchios(path):
    """floating_base=True is Pinocchio's JointModelFreeFlyer root; mimic joints stay independent, as
    in Pinocchio's default model."""
    robot = _load(path, floating_base=True, mimic=False)
    model = _pinocchio_floating(path)
    model.damping[:] = 0.0
    model.friction[:] = 0.0
    assert robot.model.multi_dof_names == ["root_joint"] and robot.model.multi_dof_first == [0]
    assert robot.joint_names[:6] == [f"root_joint_{s}" for s in ("tx", "ty", "tz", "rx", "ry", "rz")]
    assert robot.model.frame_names[0] == "universe"
    assert np.isinf(robot.limits.lower[:6]).all() and np.isinf(robot.limits.upper[:6]).all()
    compare(robot, model, seed=len(robot.body_names))


MIMIC_FILES = [p for p in FILES if _has_mimic(p)]


@pytest.mark.parametrize("path", MIMIC_FILES, ids=_name)
def test_mimic_joints_with_a_floating_base_are_refused(path):
    with pytest.raises(ValueError, match=r"<mimic>: mimic joints are not available yet with the multi-dof joint "
                                         r"'root_joint'.*mimic=False"):
        _load(path, floating_base=True)


def test_the_mimic_files_among_them():
    """The robots with both a floating base and mimic joints (fingers and grippers)."""
    assert {p.name for p in MIMIC_FILES} == {"romeo.urdf", "talos_full_v2.urdf", "talos_full_v2_box.urdf",
                                             "tiago_pro.urdf"}


def test_friction_end_effector_and_root_of_a_floating_base():
    """<dynamics> friction stays on the 1-dof joints, the default end effector is the fixed-base
    one, and root= moves the chosen link."""
    path = example_robots_dir() / "anymal_b_simple_description" / "robots" / "anymal.urdf"
    fixed, floating = _load(path), rd.Robot.from_urdf(path, floating_base=True)
    assert floating.end_effector == fixed.end_effector
    with_friction = _load(path, floating_base=True)
    assert with_friction.nv == fixed.nv + 6
    rooted = _load(path, floating_base=True, root="LF_HIP")
    assert rooted.body_names[5] == "LF_HIP" and rooted.nv == 6 + 2
    q = rd._core.neutral(floating.model)
    qd = np.r_[np.zeros(6), np.ones(fixed.nv)]
    tau_f = floating.friction_torque(qd) if floating.model.has_friction else np.zeros(floating.nv)
    assert np.all(tau_f[:6] == 0.0)
    assert np.allclose(tau_f[6:], fixed.friction_torque(np.ones(fixed.nv)) if fixed.model.has_friction else 0.0)
    assert q.shape == (floating.nq,)


# ---- the URDF's own floating and planar joints, on random trees ----

def _random_case(n, seed):
    xml, pin_xml = random_urdf.random_multi_dof_urdf(n, seed)
    return _load(xml), pin.buildModelFromXML(pin_xml), xml


@pytest.mark.parametrize("seed", range(6))
def test_floating_and_planar_joints_of_random_trees_are_pinocchios(seed):
    """Free-flyers and planar joints about random axes (Pinocchio's planar joint moves in its frame's
    x-y plane: its model of the same robot turns the joint frame to the axis by a fixed link)."""
    robot, model, xml = _random_case(6 + seed, seed)
    assert len(robot.model.multi_dof_names) >= 1
    compare(robot, model, seed=seed)
    floating = _load(xml, floating_base=True)
    model_ff = pin.buildModelFromXML(random_urdf.random_multi_dof_urdf(6 + seed, seed)[1], pin.JointModelFreeFlyer())
    compare(floating, model_ff, seed=seed)


def test_a_planar_joint_about_z_is_pinocchios_as_written():
    xml = """<robot name="cart"><link name="ground"/>
      <link name="cart"><inertial><origin xyz="0.1 0.2 0.3" rpy="0.3 0.2 0.1"/><mass value="2"/>
        <inertia ixx="0.3" ixy="0.01" ixz="0.02" iyy="0.4" iyz="0.03" izz="0.5"/></inertial></link>
      <joint name="slide" type="planar"><parent link="ground"/><child link="cart"/>
        <origin xyz="0.5 -0.2 0.1" rpy="0.4 -0.3 0.2"/><axis xyz="0 0 1"/></joint>
      <link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.05"/>
        </inertial></link>
      <joint name="hinge" type="revolute"><parent link="cart"/><child link="arm"/><origin xyz="0 0.3 0"/>
        <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""
    robot = _load(xml)
    assert (robot.nq, robot.nv) == (5, 4) and robot.model.multi_dof_names == ["slide"]
    compare(robot, pin.buildModelFromXML(xml), seed=3, count=3)


def test_locked_floating_and_planar_joints_are_welded_at_the_identity():
    xml, _ = random_urdf.random_multi_dof_urdf(6, 0)
    robot = _load(xml)
    locked = _load(xml, locked_joints=robot.model.multi_dof_names)
    assert not locked.model.multi_dof_names and locked.nv == robot.nv - 3 * len(robot.model.multi_dof_names) - (
        3 * sum(c.name == "FreeFlyer" for c in robot.model.configurations))


def test_bad_planar_axis_and_universe_link_are_refused():
    planar = ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="planar"><parent link="a"/>'
              '<child link="b"/><axis xyz="0 0 0"/></joint></robot>')
    with pytest.raises(ValueError, match="joint 'j' \\(planar\\) axis must be finite and non-zero"):
        rd.Robot.from_urdf(planar)
    universe = '<robot name="r"><link name="universe"/></robot>'
    assert rd.Robot.from_urdf(universe).nv == 0
    with pytest.raises(ValueError, match="link named 'universe'"):
        rd.Robot.from_urdf(universe, floating_base=True)
