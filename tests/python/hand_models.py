"""Hand-derived models for the rotor and elastic-joint tests: the planar 2R of docs/math.md §1.1 (vertical
plane, relative angles) and the terms its motors add when they sit on the joint axes, rotor 1 on
the base and rotor 2 (mass m_r2, at joint 2) on link 1:
    T_rotors = 1/2 I_m1 (n1 w1)^2 + 1/2 m_r2 l1^2 qd1^2 + 1/2 I_m2 (qd1 + n2 w2)^2,
with w = qd (rigid transmissions) or w = thetad (elastic joints, theta after the gears). Also the
crank-rocker four-bar of the closed-chain and fuzzing tests."""

import numpy as np

import robodyn as rd

P = dict(m1=3.0, m2=2.0, l1=0.6, l2=0.4, d1=0.25, d2=0.15, I1=0.07, I2=0.03, g0=9.81)


# two arms on the base, each with a second joint that mimics the first: q = (q_a, q_b)
TWIN_MIMIC_URDF = """<robot name="twin">
  <link name="base"/>
  <link name="a1"><inertial><origin xyz="0.2 0 0"/><mass value="1.5"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="a2"><inertial><origin xyz="0.15 0 0"/><mass value="0.8"/><inertia ixx="0.005" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b1"><inertial><origin xyz="0 0.2 0"/><mass value="1.2"/><inertia ixx="0.02" iyy="0.01" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b2"><inertial><origin xyz="0 0.1 0"/><mass value="0.6"/><inertia ixx="0.01" iyy="0.004" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="qa" type="revolute"><parent link="base"/><child link="a1"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="3"/></joint>
  <joint name="qa2" type="revolute"><parent link="a1"/><child link="a2"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="3"/><mimic joint="qa" multiplier="-0.5" offset="0.2"/></joint>
  <joint name="qb" type="revolute"><parent link="base"/><child link="b1"/><origin xyz="1 0 0"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="50" velocity="3"/></joint>
  <joint name="qb2" type="revolute"><parent link="b1"/><child link="b2"/><origin xyz="0 0.4 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="3"/><mimic joint="qb" multiplier="1.5"/></joint>
</robot>"""


def twin_mimic():
    """The two-arm robot of TWIN_MIMIC_URDF: four tree joints, two coordinates (q_a, q_b), both
    masters on the base."""
    return rd.Robot.from_urdf(TWIN_MIMIC_URDF)


def robot_2r():
    return rd.models.planar_2r(**P)


def planar_2r_closed_form(p, q, qd):
    """M, c, g of the canonical 2R (docs/math.md §1.1) from its a1..a5, for the parameters `p`."""
    m1, m2, l1, d1, d2, I1, I2, g0 = (p[k] for k in ("m1", "m2", "l1", "d1", "d2", "I1", "I2", "g0"))
    a1 = I1 + m1 * d1**2 + I2 + m2 * d2**2 + m2 * l1**2
    a2, a3 = m2 * l1 * d2, I2 + m2 * d2**2
    a4, a5 = g0 * (m1 * d1 + m2 * l1), g0 * m2 * d2
    c1, c2, s2, c12 = np.cos(q[0]), np.cos(q[1]), np.sin(q[1]), np.cos(q[0] + q[1])
    M = np.array([[a1 + 2 * a2 * c2, a3 + a2 * c2], [a3 + a2 * c2, a3]])
    c = np.array([-a2 * s2 * (qd[1] ** 2 + 2 * qd[0] * qd[1]), a2 * s2 * qd[0] ** 2])
    g = np.array([a4 * c1 + a5 * c12, a5 * c12])
    return M, c, g


def rigid_2r(q, qd):
    """M(q), c(q, qd), g(q) of the 2R with the parameters P, docs/math.md §1.1."""
    return planar_2r_closed_form(P, q, qd)


def rotor_terms_2r(q, I_m, n, m_r):
    """What the rotors add to the 2R: the links' inertia M_r (rotor 2's mass and spin axis inertia
    on link 1), the rotor-link coupling S (strictly upper triangular: S_12 = I_m2 n2), the spin
    inertias B = I_m n^2 and the gravity torque g_r of rotor 2's mass."""
    l1, g0 = P["l1"], P["g0"]
    M_r = np.array([[m_r[1] * l1**2 + I_m[1], 0.0], [0.0, 0.0]])
    S = np.array([[0.0, I_m[1] * n[1]], [0.0, 0.0]])
    g_r = np.array([g0 * m_r[1] * l1 * np.cos(q[0]), 0.0])
    return M_r, S, I_m * n**2, g_r


def four_bar():
    """A crank-rocker four-bar in the vertical plane: crank (0.2 m) at the origin, coupler (0.6 m) on its
    tip, rocker (0.5 m) hanging from (0.6, 0); the coupler's tip meets the rocker's. Built in code."""
    tree = rd.Robot(gravity=(0.0, -9.81, 0.0))

    def at(x, y=0.0):
        T = np.eye(4)
        T[:2, 3] = (x, y)
        return T

    rod = lambda m, l: dict(mass=m, com=(l / 2, 0, 0), inertia=np.diag([0.0, m * l**2 / 12, m * l**2 / 12]))
    tree.add_body("crank", joint_name="crank_joint", **rod(0.5, 0.2))
    tree.add_body("coupler", parent="crank", origin=at(0.2), joint_name="coupler_joint", **rod(1.0, 0.6))
    tree.add_body("rocker", origin=at(0.6), joint_name="rocker_joint", **rod(0.8, 0.5))
    tree.add_frame("coupler_tip", "coupler", at(0.6))
    tree.add_frame("rocker_tip", "rocker", at(0.5))
    chain = rd.ClosedChainRobot(tree, loops=[("coupler_tip", "rocker_tip", "xy")], actuated=["crank_joint"],
                                q_guess=[0.0, 1.5, 2.0])
    return chain
