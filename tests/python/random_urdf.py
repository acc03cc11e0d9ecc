"""Seeded random robots written as URDF text, read by robodyn and by Pinocchio alike, and
random gravity vectors and joint states to evaluate them at.

A robot has `n` moving joints (revolute, continuous or prismatic) about random axes,
placed by random origins (xyz + rpy). Fixed links, massive or massless, sit between moving
links and hang off them as tools; a massive fixed link may also be welded to the base. Every
moving link has a physically valid inertia (a solid box of random size, turned by a random
rotation) about a random centre of mass in a randomly turned inertial frame.
"""

import numpy as np

# (n, seed, branched) for the sweeps: N = 1..30, serial and branched, two seeds each
CASES = [(n, seed, branched) for n in range(1, 31) for branched in (False, True) for seed in (0, 1)]


def case_id(case):
    """The test id of a case: a named robot as named ("panda"), a random one as chain7-s0 or tree7-s0."""
    if isinstance(case, str):
        return case
    n, seed, branched = case
    return f"{'tree' if branched else 'chain'}{n}-s{seed}"


def _f(x):
    return repr(float(x))


def _vec(v):
    return " ".join(_f(x) for x in v)


def _rotation(rpy):
    """R = Rz(yaw) Ry(pitch) Rx(roll), the URDF convention."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _origin(rng, scale=0.4):
    return rng.uniform(-scale, scale, 3), rng.uniform(-np.pi, np.pi, 3)


def _inertial(rng, mass_range=(0.2, 5.0)):
    """<inertial> of a random solid box: mass, random CoM and frame, full inertia tensor."""
    m = rng.uniform(*mass_range)
    a, b, c = rng.uniform(0.05, 0.5, 3)
    principal = m / 12.0 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    Q = _rotation(rng.uniform(-np.pi, np.pi, 3))
    I = Q @ np.diag(principal) @ Q.T
    xyz, rpy = _origin(rng, 0.2)
    return (
        f'<inertial><origin xyz="{_vec(xyz)}" rpy="{_vec(rpy)}"/><mass value="{_f(m)}"/>'
        f'<inertia ixx="{_f(I[0, 0])}" ixy="{_f(I[0, 1])}" ixz="{_f(I[0, 2])}" '
        f'iyy="{_f(I[1, 1])}" iyz="{_f(I[1, 2])}" izz="{_f(I[2, 2])}"/></inertial>'
    )


def _axis(rng):
    """A random joint axis: one in ten left out (URDF's default, x), one in five a coordinate
    axis (Pinocchio's aligned joints), the rest random directions written with random lengths
    (URDF readers normalise them)."""
    u = rng.uniform()
    if u < 0.1:
        return None
    if u < 0.3:
        a = np.zeros(3)
        a[rng.integers(3)] = rng.choice([-1.0, 1.0])
        return a
    a = rng.normal(size=3)
    return rng.uniform(0.5, 2.0) * a / np.linalg.norm(a)


def _link(name, inertial=""):
    return f'<link name="{name}">{inertial}</link>'


def _joint(name, kind, parent, child, rng, axis=None, limits=""):
    xyz, rpy = _origin(rng)
    axis_xml = f'<axis xyz="{_vec(axis)}"/>' if axis is not None else ""
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{_vec(xyz)}" rpy="{_vec(rpy)}"/>{axis_xml}{limits}</joint>'
    )


def _limits(rng, kind):
    velocity, effort = rng.uniform(0.5, 5.0), rng.uniform(5.0, 200.0)
    if kind == "continuous":
        return f'<limit velocity="{_f(velocity)}" effort="{_f(effort)}"/>'
    lower = rng.uniform(-3.0, -0.1)
    upper = rng.uniform(0.1, 3.0)
    return f'<limit lower="{_f(lower)}" upper="{_f(upper)}" velocity="{_f(velocity)}" effort="{_f(effort)}"/>'


def random_urdf(n, seed, branched=False):
    """URDF text of a random fixed-base robot with n moving joints (see the module doc)."""
    rng = np.random.default_rng([n, seed, int(branched)])
    parts = [_link("base_link", _inertial(rng))]
    if rng.uniform() < 0.5:
        parts += [_link("pedestal", _inertial(rng)), _joint("pedestal_joint", "fixed", "base_link", "pedestal", rng)]
    attach = ["base_link"]  # links a moving joint may hang from
    for k in range(n):
        parent = attach[rng.integers(len(attach))] if branched else attach[-1]
        if rng.uniform() < 0.3:
            # a fixed link between the parent and the moving link, massive or massless
            spacer = f"spacer{k}"
            inertial = _inertial(rng) if rng.uniform() < 0.7 else ""
            parts += [_link(spacer, inertial), _joint(f"spacer{k}_joint", "fixed", parent, spacer, rng)]
            parent = spacer
        kind = rng.choice(["revolute", "continuous", "prismatic"], p=[0.45, 0.2, 0.35])
        link = f"link{k}"
        moving = _joint(f"joint{k}", kind, parent, link, rng, _axis(rng), _limits(rng, kind))
        parts += [_link(link, _inertial(rng)), moving]
        attach.append(link)
        if rng.uniform() < 0.2:
            # a tool hanging off the moving link
            tool = f"tool{k}"
            parts += [_link(tool, _inertial(rng, (0.05, 1.0))), _joint(f"tool{k}_joint", "fixed", link, tool, rng)]
    return f'<?xml version="1.0"?>\n<robot name="random_{n}_{seed}">\n' + "\n".join(parts) + "\n</robot>\n"


def random_gravity(rng):
    """9.81 m/s^2 along a random direction."""
    g = rng.normal(size=3)
    return 9.81 * g / np.linalg.norm(g)


def random_state(robot, rng):
    """q, qd, qdd, tau for the robot: revolute angles in [-pi, pi], prismatic in [-0.5, 0.5]."""
    n = robot.dof
    span = np.where(np.asarray(robot.joint_types) == "revolute", np.pi, 0.5)
    return {
        "q": rng.uniform(-1.0, 1.0, n) * span,
        "qd": rng.normal(size=n),
        "qdd": rng.normal(size=n),
        "tau": 10.0 * rng.normal(size=n),
    }


def rotation_z_to(a):
    """The rotation whose z axis is the unit vector a that robodyn turns a planar joint's frame by:
    x the coordinate axis least aligned with a, made orthogonal to it."""
    k = int(np.argmin(np.abs(a)))
    x = np.eye(3)[k] - a[k] * a
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(a, x), a])


def _rpy(R):
    """The URDF roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll), exact at gimbal lock too: yaw
    from the first column, pitch and roll from Rz(yaw)^T R = Ry(pitch) Rx(roll)."""
    yaw = np.arctan2(R[1, 0], R[0, 0])
    c, s = np.cos(yaw), np.sin(yaw)
    pitch = np.arctan2(-R[2, 0], c * R[0, 0] + s * R[1, 0])
    roll = np.arctan2(s * R[0, 2] - c * R[1, 2], c * R[1, 1] - s * R[0, 1])
    return np.array([roll, pitch, yaw])


def random_multi_dof_urdf(n, seed):
    """A random tree of n moving joints among which at least one floating and one planar joint
    (planar axes random, left out or along z): (robodyn's URDF text, Pinocchio's). Pinocchio's
    planar joint moves in its frame's x-y plane whatever the axis, so its text places each planar
    joint at origin R_a (R_a = rotation_z_to(a)) and welds the link back by the fixed joint
    "<link>_plane_fixed" at R_a^T, the robot robodyn reads from the first text."""
    rng = np.random.default_rng([n, seed, 21])
    kinds = ["floating", "planar"] + list(rng.choice(["revolute", "continuous", "prismatic", "floating", "planar"],
                                                    size=max(n - 2, 0), p=[0.35, 0.15, 0.2, 0.1, 0.2]))
    ours = [_link("base_link", _inertial(rng))]
    theirs = list(ours)
    attach = ["base_link"]
    for k, kind in enumerate(kinds[:n]):
        parent, link = attach[rng.integers(len(attach))], f"link{k}"
        xyz, rpy = _origin(rng)
        inertial = _inertial(rng)
        joint = f'<joint name="joint{k}" type="{kind}"><parent link="{parent}"/>'
        origin = f'<origin xyz="{_vec(xyz)}" rpy="{_vec(rpy)}"/>'
        if kind == "planar":
            u = rng.uniform()
            a = None if u < 0.2 else np.array([0.0, 0.0, 1.0]) if u < 0.4 else rng.normal(size=3)
            axis_xml = "" if a is None else f'<axis xyz="{_vec(a)}"/>'
            a = np.array([1.0, 0.0, 0.0]) if a is None else a / np.linalg.norm(a)
            R_a = rotation_z_to(a)
            ours += [_link(link, inertial), f'{joint}<child link="{link}"/>{origin}{axis_xml}</joint>']
            turned = f'<origin xyz="{_vec(xyz)}" rpy="{_vec(_rpy(_rotation(rpy) @ R_a))}"/>'
            theirs += [_link(f"{link}_plane"), f'{joint}<child link="{link}_plane"/>{turned}</joint>',
                       _link(link, inertial),
                       f'<joint name="{link}_plane_fixed" type="fixed"><parent link="{link}_plane"/>'
                       f'<child link="{link}"/><origin xyz="0 0 0" rpy="{_vec(_rpy(R_a.T))}"/></joint>']
        else:
            axis = _axis(rng)
            axis_xml = f'<axis xyz="{_vec(axis)}"/>' if axis is not None and kind != "floating" else ""
            limits = _limits(rng, kind) if kind != "floating" else ""
            text = [_link(link, inertial), f'{joint}<child link="{link}"/>{origin}{axis_xml}{limits}</joint>']
            ours += text
            theirs += text
        attach.append(link)
    head = f'<?xml version="1.0"?>\n<robot name="multi_dof_{n}_{seed}">\n'
    return head + "\n".join(ours) + "\n</robot>\n", head + "\n".join(theirs) + "\n</robot>\n"
