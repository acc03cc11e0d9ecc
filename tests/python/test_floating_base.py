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


def _tree_configuration(robot, q):
    """The tree's q of a mapped floating robot at its q: the free-flyer's 7 entries, then
    q_tree = T q + q0 on the 1-dof joints (the map keeps the free-flyer's coordinates)."""
    T, q0 = robot.coordinate_map
    assert robot.model.multi_dof_first == [0] and np.array_equal(T[:6, :6], np.eye(6))
    return np.concatenate([q[:7], (T @ np.concatenate([np.zeros(6), q[7:]]) + q0)[6:]])


@pytest.mark.parametrize("path", MIMIC_FILES, ids=_name)
def test_mimic_joints_on_a_floating_base_are_pinocchios_projected(path):
    """Mimic joints and a free-flyer: the coordinate map acts on the velocities (v_tree = T v) and
    on the 1-dof joints' configurations; every quantity is Pinocchio's (its joints independent)
    projected by T: tau = T^T tau_tree, M = T^T M_tree T, A_G = A_G,tree T, d tau/dq = T^T (.) T."""
    robot = _load(path, floating_base=True)
    model = _pinocchio_floating(path)
    model.gravity.linear = np.asarray(robot.gravity, dtype=float)
    data = model.createData()
    layout = Layout(_load(path, floating_base=True, mimic=False), model)
    T, _ = robot.coordinate_map
    p = layout.permutation()
    assert robot.nv < robot.model.tree_dof and (robot.nq, robot.nv) == (robot.nv + 1, T.shape[1])
    rng = np.random.default_rng(len(robot.body_names))
    for _ in range(2):
        q = robot.random_configuration(rng)
        v, a, dv = rng.normal(size=robot.nv), rng.normal(size=robot.nv), rng.normal(size=robot.nv)
        q_pin = layout.theirs_q(_tree_configuration(robot, q))
        vp, ap = np.empty(model.nv), np.empty(model.nv)
        vp[p], ap[p] = T @ v, T @ a
        Tp = np.empty((model.nv, robot.nv))
        Tp[p] = T  # v_pin = Tp v

        _assert_close("inverse_dynamics", robot.inverse_dynamics(q, v, a), Tp.T @ pin.rnea(model, data, q_pin, vp, ap))
        M = np.triu(pin.crba(model, data, q_pin))
        _assert_close("mass_matrix", robot.mass_matrix(q), Tp.T @ (M + np.triu(M, 1).T) @ Tp)
        _assert_close("gravity_torque", robot.gravity_torque(q),
                      Tp.T @ pin.computeGeneralizedGravity(model, data, q_pin))
        _assert_close("centroidal_momentum_matrix", robot.centroidal_momentum_matrix(q),
                      pin.computeCentroidalMap(model, data, q_pin) @ Tp)
        dq, dqd, _ = pin.computeRNEADerivatives(model, data, q_pin, vp, ap)
        ours = robot.inverse_dynamics_derivatives(q, v, a)
        _assert_close("d tau / dq", ours[0], Tp.T @ dq @ Tp)
        _assert_close("d tau / dqd", ours[1], Tp.T @ dqd @ Tp)
        # the exponential on the free-flyer and q + v on the 1-dof coordinates, as Pinocchio's on the tree
        _assert_close("integrate", layout.theirs_q(_tree_configuration(robot, robot.integrate(q, dv, 1.0))),
                      pin.integrate(model, q_pin, Tp @ dv))
        Mq = robot.mass_matrix(q)
        if np.linalg.eigvalsh(Mq)[0] > 1e-12 * np.abs(Mq).max():  # romeo's massless thumbs make M singular
            tau = robot.inverse_dynamics(q, v, a)
            _assert_close("forward_dynamics", Mq @ robot.forward_dynamics(q, v, tau), Mq @ a)


def test_mimic_joints_on_a_floating_base_conserve_momentum_and_energy():
    """talos with its mimic fingers, unactuated without gravity: the exponential on the free-flyer
    and q + v dt on the mapped joints keep the centroidal momentum and the kinetic energy."""
    path = next(p for p in MIMIC_FILES if p.name == "talos_full_v2.urdf")
    robot = _load(path, floating_base=True, gravity=[0.0, 0.0, 0.0])
    rng = np.random.default_rng(1)
    q, v = robot.random_configuration(rng), 0.3 * rng.normal(size=robot.nv)
    x = rd.simulate(robot, np.concatenate([q, v]), 0.2, 1e-4, control=np.zeros((1, robot.nu))).x[-1]
    q1, v1 = x[:robot.nq], x[robot.nq:]
    assert np.abs(robot.centroidal_momentum(q1, v1) - robot.centroidal_momentum(q, v)).max() < 1e-9
    assert abs(robot.kinetic_energy(q1, v1) - robot.kinetic_energy(q, v)) < 1e-9


def test_a_map_that_moves_a_multi_dof_joints_coordinates_is_refused():
    """The map maps 1-dof coordinates: a free-flyer's rows and columns must stay unit vectors."""
    robot = rd.Robot()
    robot.add_body("trunk", "base", "floating", mass=1.0, inertia=np.eye(3) * 0.1)
    robot.add_body("arm", "trunk", "revolute", axis=[0, 0, 1], mass=1.0, inertia=np.eye(3) * 0.1)
    T = np.eye(7)
    T[6, 0] = 1.0  # the arm would follow the base's x
    with pytest.raises(ValueError, match=r"the multi-dof joint 'trunk_joint' must keep its coordinates: row and "
                                         r"column 0 of T the unit vector e_0"):
        robot.set_coordinate_map(T)
    moved = np.zeros((7, 7))
    moved[0, 6] = moved[6, 0] = 1.0  # the arm's coordinate first
    moved[1:6, 1:6] = np.eye(5)
    with pytest.raises(ValueError, match="must keep its coordinates"):
        robot.set_coordinate_map(moved)
    assert not robot.model.has_coordinate_map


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


# ---- copies, pickles and URDF export of floating models ----

def _states(robot, count=3, seed=0):
    """Random configurations (unit quaternions, angles in [-1, 1]), velocities and accelerations."""
    rng = np.random.default_rng(seed)
    neutral = rd._core.neutral(robot.model)
    for _ in range(count):
        q = rd._core.integrate(robot.model, neutral[None], rng.uniform(-1.0, 1.0, (1, robot.nv)))[0]
        yield q, rng.normal(size=robot.nv), rng.normal(size=robot.nv)


def _dynamics(robot, q, v, a):
    return [robot.inverse_dynamics(q, v, a), robot.mass_matrix(q), robot.forward_dynamics(q, v, a),
            robot.gravity_torque(q), robot.centroidal_momentum_matrix(q), robot.center_of_mass(q),
            robot.jacobian(q, robot.end_effector)]


def _coded(head="spherical"):
    """A robot built in code: a free-flyer and a planar joint whose body frames are off their joint
    frames, and a `head` joint (joint names in the order of the bodies, which a reloaded URDF keeps:
    urdfdom orders a link's children by joint name)."""
    coded = rd.Robot()
    turn = np.eye(4)
    turn[:3, :3] = random_urdf._rotation([0.3, -0.5, 1.1])
    turn[:3, 3] = [0.1, -0.2, 0.3]
    coded.add_body("trunk", "base", "floating", joint_name="j1_trunk", origin=turn, body_origin=turn, mass=3.0,
                   com=(0.1, 0, 0), inertia=np.diag([0.2, 0.3, 0.4]))
    coded.add_body("head", "trunk", head, joint_name="j2_head", origin=turn, mass=1.0,
                   inertia=np.diag([0.01, 0.02, 0.025]))
    coded.add_body("cart", "trunk", "planar", joint_name="j3_cart", origin=turn, body_origin=turn, mass=0.5,
                   inertia=np.diag([0.01, 0.01, 0.015]))
    coded.add_body("arm", "cart", "revolute", joint_name="j4_arm", axis=(0, 1, 1), origin=turn, mass=0.7,
                   inertia=np.diag([0.01, 0.02, 0.025]))
    return coded


def _robots():
    """A floating anymal, a random tree of free-flyers and planar joints, and a robot built in code
    with a spherical joint and a free-flyer whose body frame is off its joint frame."""
    anymal = _load(example_robots_dir() / "anymal_b_simple_description" / "robots" / "anymal.urdf",
                   floating_base=True)
    tree = _load(random_urdf.random_multi_dof_urdf(8, 1)[0])
    return {"anymal": anymal, "tree": tree, "coded": _coded()}


ROBOTS = _robots()


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_tree_model_copies_the_multi_dof_joints(name):
    robot = ROBOTS[name]
    tree = rd.Robot.from_model(rd._core.tree_model(robot.model))
    assert tree.model.multi_dof_names == robot.model.multi_dof_names
    assert tree.model.multi_dof_first == robot.model.multi_dof_first and tree.frame_names == robot.frame_names
    for q, v, a in _states(robot):
        for x, y in zip(_dynamics(tree, q, v, a), _dynamics(robot, q, v, a)):
            assert relative_error(x, y) <= 1e-13


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_pickles_and_model_bytes_are_the_same_model_bit_for_bit(name):
    robot = ROBOTS[name]
    copied = pickle.loads(pickle.dumps(robot))
    data = rd._core.serialize_model(robot.model)
    assert rd._core.serialize_model(copied.model) == data
    assert rd._core.serialize_model(rd._core.deserialize_model(data)) == data
    assert copied.model.multi_dof_names == robot.model.multi_dof_names
    assert [c.name for c in copied.model.configurations] == [c.name for c in robot.model.configurations]
    for q, v, a in _states(robot):
        for x, y in zip(_dynamics(copied, q, v, a), _dynamics(robot, q, v, a)):
            assert np.array_equal(x, y)


def test_corrupt_multi_dof_joints_are_refused():
    robot = ROBOTS["coded"]
    data = rd._core.serialize_model(robot.model)
    configurations = [c.value for c in robot.model.configurations]
    assert configurations[:6] == [1, 4, 4, 4, 4, 4]
    # the first body's configuration field: after the header, name, gravity, body count, its name,
    # joint name, parent and joint type
    m = robot.model
    at = 8 + 4 + 8 + len(m.name) + 24 + 8 + 8 + len(m.body_names[0]) + 8 + len(m.joint_names[0]) + 4 + 4
    assert data[at:at + 4] == (1).to_bytes(4, "little")
    for value, message in [(0, "a rigid sub-body must follow the first sub-body of a multi-dof joint"),
                           (2, "body 0 'trunk_tx': the joint name of a multi-dof joint's first sub-body must end in '_rx'"),
                           (4, "a rigid sub-body must follow"), (5, "configuration 5 is not 0 to 4")]:
        with pytest.raises(ValueError, match=message):
            rd._core.deserialize_model(data[:at] + value.to_bytes(4, "little") + data[at + 4:])


def _exported(robot):
    xml, lost = rd._core.urdf_to_string(robot.model)
    return xml, lost


def test_urdf_export_writes_floating_and_planar_joints():
    """Exported and reloaded: the same dynamics to 1e-12 (the floating base's "universe" link and
    root_joint give the same free-flyer without floating_base)."""
    for robot in (ROBOTS["anymal"], ROBOTS["tree"], _coded(head="revolute")):
        xml, lost = _exported(robot)
        assert not [line for line in lost if "multi-dof" in line or "spherical" in line]
        again = _load(xml)
        assert again.model.multi_dof_names == robot.model.multi_dof_names and again.nq == robot.nq
        again.end_effector = robot.end_effector
        for q, v, a in _states(robot):
            for x, y in zip(_dynamics(again, q, v, a), _dynamics(robot, q, v, a)):
                assert relative_error(x, y) <= 1e-12
    assert 'type="floating"' in _exported(ROBOTS["anymal"])[0] and 'type="planar"' in _exported(ROBOTS["tree"])[0]


def test_urdf_export_of_a_spherical_joint_is_lost():
    xml, lost = _exported(ROBOTS["coded"])
    assert "joint 'j2_head' is spherical, which URDF has not: written as a fixed joint at the identity" in lost
    again = _load(xml)
    # off their joints' frames, the free-flyer and the planar joint move "<body>_axis" links
    assert again.model.multi_dof_names == ["j1_trunk", "j3_cart"] and again.nv == ROBOTS["coded"].nv - 3
    assert {"trunk_axis", "cart_axis"} <= set(again.body_names)


def test_rotor_bodies_and_reduced_elastic_models_refuse_multi_dof_joints():
    robot = ROBOTS["coded"]
    with pytest.raises(ValueError, match="with_rotor_bodies: not available on a model with multi-dof joints"):
        n = robot.nv
        rd._core.with_rotor_bodies(robot.model, np.full(n, 1e-4), np.full(n, 50.0), np.zeros(n), np.zeros(n),
                                   rd._core.RotorCoordinates.Rigid)
    with pytest.raises(ValueError, match="reduced_elastic_model: not available on a model with multi-dof joints"):
        rd._core.reduced_elastic_model(robot.model, np.ones(robot.nv))
