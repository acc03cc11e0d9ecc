"""Simulation of floating-base robots on the configuration manifold, and controllers on the
actuated coordinates.

Oracles: an independent integration of the same equations in another chart (scipy's DOP853 on
the embedded quaternion, qdot = 1/2 q (x) omega, pdot = R v, the accelerations from robodyn's
forward dynamics); the 4th order of RK4 (the error divided by ~16 when dt halves, against a tight
rk45 reference); Newton's laws (the centre of mass falls at g whatever the joints do, momentum and
energy are conserved without gravity); the controllers' laws written out on the results.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

import robodyn as rd
from robodyn import _core


def _rotation(rng):
    return Rotation.from_quat(rng.normal(size=4)).as_matrix()


def floating_robot(seed=0, joints=("revolute", "revolute", "revolute"), gravity=(0.0, 0.0, -9.81)):
    """A free-flyer torso carrying a branched tree of `joints` with random placements and inertias."""
    rng = np.random.default_rng(seed)
    robot = rd.Robot(gravity=gravity)
    names = []
    for i, kind in enumerate(("floating",) + tuple(joints)):
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = _rotation(rng), rng.normal(size=3) * 0.3
        R = _rotation(rng)
        ell = rng.uniform(0.05, 0.2, 3)
        inertia = R @ np.diag([ell[1] + ell[2], ell[0] + ell[2], ell[0] + ell[1]]) @ R.T
        axis = rng.normal(size=3)
        parent = "base" if i == 0 else names[int(rng.integers(0, len(names)))]
        robot.add_body(f"b{i}", parent, kind, axis=axis / np.linalg.norm(axis), origin=T,
                       mass=rng.uniform(0.5, 2.0), com=rng.normal(size=3) * 0.1, inertia=inertia)
        names.append(f"b{i}")
    return robot


def random_state(robot, seed=1, speed=1.0):
    rng = np.random.default_rng(seed)
    q = _core.integrate(robot.model, _core.neutral(robot.model)[None], rng.normal(size=(1, robot.nv)))[0]
    return np.concatenate([q, speed * rng.normal(size=robot.nv)])


def state_error(robot, x, y):
    """|x - y| with q compared by robodyn's difference (the tangent space) and qd plainly."""
    nq = robot.nq
    dq = _core.difference(robot.model, x[None, :nq], y[None, :nq])[0]
    return np.linalg.norm(np.concatenate([dq, x[nq:] - y[nq:]]))


# ---- the integrators on the manifold ----


def test_rk4_order_on_the_manifold():
    robot = floating_robot(gravity=(0.0, 0.0, -9.81))
    x0 = random_state(robot, speed=2.0)
    u = rd.control.OpenLoop(np.random.default_rng(2).normal(size=(2, robot.nu)))
    reference = rd.simulate(robot, x0, 0.5, control=u, method="rk45", rtol=1e-13, atol=1e-13, t_eval=[0.5]).x[-1]
    errors = [state_error(robot, rd.simulate(robot, x0, 0.5, dt, control=u).x[-1], reference)
              for dt in (0.02, 0.01, 0.005)]
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    print("RK4 errors", errors, "ratios", ratios)
    assert np.all((ratios > 14.0) & (ratios < 18.0))


def test_against_an_integration_in_another_chart():
    """The embedded quaternion integrated by scipy (qdot = 1/2 q (x) (omega, 0), pdot = R v_lin, in the
    free-flyer's child frame as Pinocchio's layout) reaches the state rk4 and rk45 reach."""
    robot = floating_robot(seed=3)
    x0 = random_state(robot, seed=4, speed=1.5)
    nq, nv = robot.nq, robot.nv

    def f(t, y):
        quat = y[3:7] / np.linalg.norm(y[3:7])
        q, v = np.concatenate([y[:3], quat, y[7:nq]]), y[nq:]
        R = Rotation.from_quat(quat).as_matrix()
        w = np.concatenate([v[3:6], [0.0]])
        x_, y_, z_, w_ = quat
        left = np.array([[w_, -z_, y_, x_], [z_, w_, -x_, y_], [-y_, x_, w_, z_], [-x_, -y_, -z_, w_]])
        return np.concatenate([R @ v[:3], 0.5 * left @ w, v[6:], robot.forward_dynamics(q, v, np.zeros(nv))])

    scipy = solve_ivp(f, (0.0, 0.4), x0, method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    scipy[3:7] /= np.linalg.norm(scipy[3:7])
    zero = np.zeros((1, robot.nu))
    rk4 = rd.simulate(robot, x0, 0.4, 1e-3, control=zero).x[-1]
    rk45 = rd.simulate(robot, x0, 0.4, control=zero, method="rk45", rtol=1e-12, atol=1e-12, t_eval=[0.4]).x[-1]
    print("against scipy: rk4", state_error(robot, rk4, scipy), "rk45", state_error(robot, rk45, scipy))
    assert state_error(robot, rk4, scipy) < 1e-9
    assert state_error(robot, rk45, scipy) < 1e-9


def test_quaternions_stay_unit_and_results_split():
    robot = floating_robot(joints=("revolute", "spherical", "prismatic"))
    x0 = random_state(robot, speed=3.0)
    res = rd.simulate(robot, x0, 1.0, 1e-3, control=np.zeros((1, robot.nu)))
    assert res.q.shape == (1001, robot.nq) and res.qd.shape == (1001, robot.nv) and res.x.shape[1] == robot.nq + robot.nv
    # the free-flyer's quaternion at q[3:7]; the spherical joint's configuration after its body's
    # index plus one (the free-flyer's q has one entry more than its v)
    norms = [np.linalg.norm(res.q[:, 3:7], axis=1)]
    at = robot.model.multi_dof_first[1] + 1
    norms.append(np.linalg.norm(res.q[:, at:at + 4], axis=1))
    assert np.abs(np.array(norms) - 1.0).max() < 1e-12
    adaptive = rd.simulate(robot, x0, 1.0, control=np.zeros((1, robot.nu)), method="rk45", rtol=1e-10, atol=1e-10)
    assert adaptive.stats.success
    assert state_error(robot, adaptive.x[-1], res.x[-1]) < 1e-7


# ---- physics ----


def test_free_fall_of_the_centre_of_mass():
    """Whatever the joints do (here a PD controller), the CoM accelerates at g."""
    robot = floating_robot(seed=5)
    g = np.array([0.0, 0.0, -9.81])
    x0 = random_state(robot, seed=6)
    pd = rd.control.PD(40.0, 4.0, np.full(robot.nu, 0.3))
    res = rd.simulate(robot, x0, 1.0, 1e-3, control=pd, t_eval=np.linspace(0, 1, 21))
    c = robot.center_of_mass(res.q)
    cdot = robot.com_velocity(res.q, res.qd)
    assert np.abs(res.u).max() > 1.0  # the joints move
    t = res.t[:, None]
    print("free fall", np.abs(cdot - (cdot[0] + g * t)).max(), np.abs(c - (c[0] + cdot[0] * t + 0.5 * g * t**2)).max())
    assert np.abs(cdot - (cdot[0] + g * t)).max() < 1e-8
    assert np.abs(c - (c[0] + cdot[0] * t + 0.5 * g * t**2)).max() < 1e-8
    # PD + gravity compensation of the joints alone: no gravity-free shortcut on a floating base
    pdg = rd.simulate(robot, x0, 1.0, 1e-3, control=rd.control.PDGravity(40.0, 4.0, np.full(robot.nu, 0.3)),
                      t_eval=np.linspace(0, 1, 21))
    assert np.abs(robot.com_velocity(pdg.q, pdg.qd) - (cdot[0] + g * t)).max() < 1e-8


def test_momentum_is_conserved_without_gravity():
    robot = floating_robot(seed=7, gravity=(0.0, 0.0, 0.0))
    x0 = random_state(robot, seed=8)
    pd = rd.control.PD(20.0, 2.0, np.full(robot.nu, -0.2))  # internal torques move the joints
    res = rd.simulate(robot, x0, 1.0, 1e-4, control=pd, t_eval=np.linspace(0, 1, 11))
    h = robot.centroidal_momentum(res.q, res.qd)
    drift = np.abs(h - h[0]).max(axis=0)
    print("momentum drift (linear, angular about the CoM)", drift[:3].max(), drift[3:].max())
    assert drift.max() < 1e-9
    assert np.abs(res.qd[-1] - res.qd[0]).max() > 1e-2


def test_energy_drift_at_the_order_of_rk4():
    robot = floating_robot(seed=9, gravity=(0.0, 0.0, 0.0))
    x0 = random_state(robot, seed=10, speed=2.0)
    zero = np.zeros((1, robot.nu))
    drifts = []
    for dt in (0.01, 0.005):
        res = rd.simulate(robot, x0, 1.0, dt, control=zero)
        drifts.append(np.abs(res.energy - res.energy[0]).max())
    fine = rd.simulate(robot, x0, 1.0, 1e-3, control=zero)
    print("energy drift", drifts, drifts[0] / drifts[1], np.abs(fine.energy - fine.energy[0]).max())
    assert 10.0 < drifts[0] / drifts[1] < 22.0
    assert np.abs(fine.energy - fine.energy[0]).max() < 1e-8 * fine.energy[0]


# ---- actuation ----


def test_actuation_of_a_floating_base():
    robot = floating_robot()
    assert robot.nv == 9 and robot.nu == 3 and robot.actuated == [6, 7, 8]
    assert robot.actuated_joints == ["b1_joint", "b2_joint", "b3_joint"]
    np.testing.assert_array_equal(robot.selection_matrix, np.eye(9)[6:])
    robot.set_actuated(["b3_joint", "b1_joint"])
    assert robot.actuated == [6, 8] and robot.nu == 2
    robot.set_actuated(["b0_joint"])  # a multi-dof joint by its name: all its coordinates
    assert robot.actuated == list(range(6))
    with pytest.raises(ValueError, match="unknown coordinate 'elbow'"):
        robot.set_actuated(["elbow"])
    robot.set_actuated()
    assert robot.nu == 3
    fixed = rd.Robot()
    fixed.add_body("a", "base", "revolute")
    fixed.add_body("b", "a", "prismatic")
    assert fixed.actuated == [0, 1] and fixed.nu == fixed.nv
    np.testing.assert_array_equal(fixed.selection_matrix, np.eye(2))


def test_inputs_drive_the_actuated_coordinates():
    """u (nu) enters as tau = S^T u: the simulation equals one under a callable that returns S^T u
    on the fully actuated robot."""
    robot = floating_robot(seed=11)
    x0 = random_state(robot, seed=12)
    u = np.array([0.5, -1.0, 2.0])
    res = rd.simulate(robot, x0, 0.2, 1e-3, control=np.tile(u, (2, 1)))
    assert res.u.shape == (201, 3) and np.all(res.u == u)
    full = floating_robot(seed=11)
    full.set_actuated(range(full.nv))
    tau = full.selection_matrix.T @ robot.selection_matrix.T @ u
    ref = rd.simulate(full, x0, 0.2, 1e-3, control=np.tile(tau, (2, 1)))
    np.testing.assert_array_equal(res.x, ref.x)


def test_pd_on_the_actuated_coordinates():
    robot = floating_robot(seed=13)
    x0 = random_state(robot, seed=14)
    Kp, Kd, q_ref = np.array([30.0, 20.0, 10.0]), np.array([3.0, 2.0, 1.0]), np.array([0.1, -0.2, 0.3])
    res = rd.simulate(robot, x0, 0.3, 1e-3, control=rd.control.PD(Kp, Kd, q_ref), t_eval=np.linspace(0, 0.3, 7))
    q_a = res.q[:, [7, 8, 9]]  # the free-flyer takes q[0:7]
    qd_a = res.qd[:, robot.actuated]
    np.testing.assert_allclose(res.u, Kp * (q_ref - q_a) - Kd * qd_a, rtol=0, atol=1e-13)
    # PD + gravity: S g(q) added
    pdg = rd.simulate(robot, x0, 0.3, 1e-3, control=rd.control.PDGravity(Kp, Kd, q_ref), t_eval=np.linspace(0, 0.3, 7))
    g = robot.gravity_torque(pdg.q)[:, robot.actuated]
    np.testing.assert_allclose(pdg.u, Kp * (q_ref - pdg.q[:, 7:]) - Kd * pdg.qd[:, 6:] + g, rtol=0, atol=1e-12)
    # a state feedback on [q_a, qd_a]
    K = np.hstack([np.diag(Kp), np.diag(Kd)])
    sf = rd.simulate(robot, x0, 0.3, 1e-3, control=rd.control.StateFeedback(K, np.concatenate([q_ref, np.zeros(3)])),
                     t_eval=np.linspace(0, 0.3, 7))
    np.testing.assert_allclose(sf.x, res.x, rtol=0, atol=1e-12)


def test_refusals():
    robot = floating_robot(joints=("revolute", "spherical"))
    x0 = random_state(robot)
    with pytest.raises(ValueError, match="multi-dof joint 'b2_joint'"):  # the spherical joint is actuated
        rd.simulate(robot, x0, 0.1, 1e-3, control=rd.control.PD(1.0, 1.0, np.zeros(robot.nu)))
    with pytest.raises(ValueError, match="ComputedTorque.*'b0_joint'"):
        rd.simulate(robot, x0, 0.1, 1e-3, control=rd.control.ComputedTorque(
            1.0, 1.0, [0.0], np.zeros((1, robot.nv)), np.zeros((1, robot.nv)), np.zeros((1, robot.nv))))
    with pytest.raises(ValueError, match=r"expected \(T, 4\)"):
        rd.simulate(robot, x0, 0.1, 1e-3, control=np.zeros((2, robot.nv)))
    with pytest.raises(ValueError, match=r"shape \(10,\), expected \(4,\)"):
        rd.simulate(robot, x0, 0.1, 1e-3, control=lambda t, x: np.zeros(robot.nv))
    with pytest.raises(ValueError, match="momentum form.*'b0_joint'"):
        rd.simulate(robot, x0, 0.1, 1e-3, form="momentum")
    with pytest.raises(ValueError, match=r"x0 has shape \(21,\), expected \(22,\) = \[q \(12\), qd \(10\)\]"):
        rd.simulate(robot, x0[1:], 0.1, 1e-3)
    bad = x0.copy()
    bad[3:7] *= 1.1
    with pytest.raises(ValueError, match="quaternion"):
        rd.simulate(robot, bad, 0.1, 1e-3)
    lugre = floating_robot()
    with pytest.raises(ValueError, match="'lugre' on coordinate 'b0_joint_tx' of the multi-dof joint 'b0_joint'"):
        lugre.set_friction(viscous=0.1, coulomb=0.2, model=["lugre"] * lugre.nv, sigma0=1e3, sigma1=10.0)
    lugre.set_friction(viscous=0.1, coulomb=0.2, model="lugre", sigma0=1e3, sigma1=10.0)  # the 1-dof joints
    assert np.all(lugre.friction_torque(np.ones(lugre.nv))[:6] == 0.0)
    assert rd.simulate(lugre, random_state(lugre), 0.01, 1e-3).q.shape[1] == lugre.nq


def test_fixed_base_unchanged():
    """A fixed-base robot: nu = nv, and PD + gravity compensation still takes the gravity-free shortcut
    (its u and states equal those of the explicit law to rounding)."""
    robot = rd.Robot()
    for i, kind in enumerate(["revolute", "prismatic", "revolute"]):
        robot.add_body(f"l{i}", "base" if i == 0 else f"l{i - 1}", kind, axis=(0, 1, 0) if i != 1 else (0, 0, 1),
                       origin=np.diag([1.0, 1.0, 1.0, 1.0]), mass=1.0, com=(0.1, 0, 0), inertia=np.eye(3) * 0.01)
    x0 = np.array([0.1, 0.2, -0.3, 0.0, 0.1, 0.0])
    pdg = rd.simulate(robot, x0, 0.5, 1e-3, control=rd.control.PDGravity(50.0, 5.0, [0.2, 0.0, 0.1]))
    explicit = rd.simulate(robot, x0, 0.5, 1e-3, control=lambda t, x: (
        50.0 * (np.array([0.2, 0.0, 0.1]) - x[:3]) - 5.0 * x[3:] + robot.gravity_torque(x[:3])))
    np.testing.assert_allclose(pdg.x, explicit.x, rtol=0, atol=1e-12)
    assert pdg.u.shape == (501, 3) and pdg.q.shape == (501, 3)


def test_external_force_drives_the_linear_momentum():
    """Without gravity a constant world force F at a frame changes the linear momentum at rate F."""
    robot = floating_robot(seed=15, gravity=(0.0, 0.0, 0.0))
    x0 = random_state(robot, seed=16)
    F = np.array([1.0, -2.0, 0.5])
    res = rd.simulate(robot, x0, 0.5, 1e-3, f_ext=lambda t, x: {"b2": np.concatenate([F, np.zeros(3)])},
                      t_eval=np.linspace(0, 0.5, 6))
    h = robot.centroidal_momentum(res.q, res.qd)[:, :3]
    np.testing.assert_allclose(h - h[0], res.t[:, None] * F, rtol=0, atol=1e-10)


def test_held_and_clipped_inputs_on_the_actuated_coordinates():
    robot = rd.Robot(gravity=(0.0, 0.0, -9.81))
    robot.add_body("torso", "base", "floating", mass=5.0, inertia=np.diag([0.2, 0.3, 0.4]))
    for i, effort in enumerate([0.5, 2.0]):
        robot.add_body(f"l{i}", "torso", "revolute", axis=(0, 1, 0), mass=1.0, com=(0.2, 0, 0),
                       inertia=0.01 * np.eye(3), limits={"effort": effort})
    x0 = np.concatenate([[0, 0, 1, 0, 0, 0, 1, 0.3, -0.3], np.zeros(8)])
    res = rd.simulate(robot, x0, 0.1, 1e-3, control=rd.control.PD(100.0, 1.0, [0.0, 0.0]), saturate=True,
                      control_period=1e-2)
    assert res.u.shape == (101, 2)
    np.testing.assert_array_equal(res.u[0], [-0.5, 2.0])  # 100 (0 - q) = -30, 30 clipped to the efforts
    np.testing.assert_array_equal(res.u[:10], np.tile(res.u[0], (10, 1)))  # held over the first period
