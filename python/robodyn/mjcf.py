"""MJCF models: Robot.from_mjcf builds a Robot from MuJoCo's compiled model.

MuJoCo's own compiler reads the file (defaults, includes, <frame>s, inertias from geoms, angles
in degrees, URDF files too); robodyn reads the compiled mjModel, so that it gets the robot MuJoCo
simulates. The mapping (docs/architecture.md, "MJCF: choices"):

- q is MuJoCo's qpos for hinge and slide joints. The joints of one body act in sequence in the
  body's current frame, a hinge turning about its anchor and a slide shifting along its axis,
  each by q - qpos0 (qpos0 is the joint's ref); the placements hold qpos0. A body with k joints
  becomes k - 1 massless bodies named "<body>/<joint>", then the body itself on its last joint;
  a body without joints is welded to its parent. Sites become frames.
- A ball joint is a spherical joint turning about its anchor, a free joint a floating joint
  placing the body in the world; their blocks of q and qd follow Pinocchio's layout, not
  MuJoCo's: quaternions (x, y, z, w) for MuJoCo's (w, x, y, z), and a free joint's velocity
  [v; omega] in body axes for MuJoCo's [v_world; omega]. Robot.from_mujoco_state,
  to_mujoco_state, from_mujoco_acceleration, to_mujoco_acceleration, from_mujoco_force and
  to_mujoco_force convert qpos, qvel, qacc and generalized forces (qfrc_*). A ball joint's range,
  a free joint's armature and actuators on ball and free joints are ignored with a warning.
- Armature: B_m = diag(dof_armature + gear^2 actuator armature) exactly, i.e. the rotor inertia
  I_m = B_m / n_r^2 with the gear ratio n_r of the joint's motor actuator (1 without one); only
  joints with armature get a motor.
- damping becomes viscous friction; frictionloss Coulomb friction, an approximation: MuJoCo
  treats it as a soft constraint.
- motor actuators on joints give the gear ratio and the effort limit; other actuators, and what
  robodyn does not model (springs, gravity compensation, tendons, equality constraints, ...), give
  a robodyn.ModelWarning each, or a ValueError with strict=True.
- Names are MuJoCo's; unnamed bodies, joints and sites are body<id>, joint<id>, site<id>, and a
  name already taken gets the suffix _1, _2, ...
"""

from __future__ import annotations

import os
from typing import Optional, Sequence

from .robot import Robot

__all__ = ["load"]


def load(path_or_xml: str | os.PathLike, gravity: Optional[Sequence[float]] = None, friction: bool = True,
         strict: bool = False) -> Robot:
    """The Robot of an MJCF file, or MJCF text (a str starting with "<"); see Robot.from_mjcf."""
    return Robot.from_mjcf(path_or_xml, gravity=gravity, friction=friction, strict=strict)
