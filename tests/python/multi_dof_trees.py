"""Seeded random trees mixing free-flyer, spherical, planar, revolute and prismatic joints, built
body by body in robodyn and, joint by joint, in Pinocchio (JointModelFreeFlyer, JointModelSpherical,
JointModelPlanar, JointModelRevoluteUnaligned, JointModelPrismaticUnaligned): the same robot twice.
Bodies attach in depth-first order (to the last body or one of its ancestors), which Pinocchio's
subtree algorithms (crba, computeCoriolisMatrix, the derivatives) assume."""

import numpy as np
import pinocchio as pin

import robodyn as rd

KINDS = ("floating", "spherical", "planar", "revolute", "prismatic")


def _rotation(rng):
    return pin.Quaternion(*rng.normal(size=4)).normalized().toRotationMatrix()


def _pin_joint(kind, axis):
    if kind == "revolute":
        return pin.JointModelRevoluteUnaligned(axis)
    if kind == "prismatic":
        return pin.JointModelPrismaticUnaligned(axis)
    return {"floating": pin.JointModelFreeFlyer, "spherical": pin.JointModelSpherical,
            "planar": pin.JointModelPlanar}[kind]()


def random_tree(seed, kinds, rooted=False):
    """(robodyn.Robot, pin.Model) of a tree whose i-th body is moved by a joint of kinds[i], with
    random placements, axes and physical inertias; gravity -9.81 z in both. The base is among the
    parents unless `rooted` (then every body hangs below b0)."""
    rng = np.random.default_rng(seed)
    robot, model = rd.Robot(), pin.Model()
    model.gravity = pin.Motion(np.array([0.0, 0.0, -9.81, 0.0, 0.0, 0.0]))
    names, joint_ids, parents = ["base"], [0], [-1]
    for i, kind in enumerate(kinds):
        path = [len(names) - 1]
        while parents[path[-1]] >= 0:
            path.append(parents[path[-1]])
        k = path[int(rng.integers(0, len(path) - (rooted and i > 0)))]
        R, p = _rotation(rng), rng.normal(size=3) * 0.3
        origin = np.eye(4)
        origin[:3, :3], origin[:3, 3] = R, p
        mass, com = rng.uniform(0.5, 2.0), rng.normal(size=3) * 0.1
        R_b, l = _rotation(rng), rng.uniform(0.05, 0.2, 3)
        inertia = R_b @ np.diag([l[1] + l[2], l[0] + l[2], l[0] + l[1]]) @ R_b.T
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        name = f"b{i}"
        robot.add_body(name, names[k], kind, axis=axis, origin=origin, mass=mass, com=com, inertia=inertia,
                       joint_name=name + "_joint")
        jid = model.addJoint(joint_ids[k], _pin_joint(kind, axis), pin.SE3(R, p), name + "_joint")
        model.appendBodyToJoint(jid, pin.Inertia(mass, com, inertia), pin.SE3.Identity())
        names.append(name)
        joint_ids.append(jid)
        parents.append(k)
    return robot, model


def random_state(model, rng):
    """(q, v, a) of `model`: pin.randomConfiguration within +-1 (unit quaternions), normal v and a."""
    q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
    return q, rng.normal(size=model.nv), rng.normal(size=model.nv)
