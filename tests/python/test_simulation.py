"""rd.simulate: integrator accuracy against scipy's DOP853, energy balance, closed loops
(PD + gravity, computed torque, elastic-joint PD), LuGre stick and slip, open loop, errors."""

import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import robodyn as rd

X0_2R = np.array([0.3, -0.5, 0.2, 0.1])


def reference(robot, x0, t_eval):
    """The free motion by scipy's DOP853 at rtol = atol = 1e-12."""
    N = robot.dof

    def f(t, x):
        return np.concatenate([x[N:], robot.forward_dynamics(x[:N], x[N:], np.zeros(N))])

    sol = solve_ivp(f, (0.0, t_eval[-1]), x0, method="DOP853", rtol=1e-12, atol=1e-12, t_eval=t_eval)
    return sol.y.T


def test_rk4_is_fourth_order():
    pendulum = rd.models.planar([1.0], [1.0])
    x_ref = reference(pendulum, [0.5, 0.0], [1.0])[-1]
    errors = [np.abs(rd.simulate(pendulum, [0.5, 0.0], 1.0, dt=dt).x[-1] - x_ref).max() for dt in (0.01, 0.005)]
    assert 14.0 < errors[0] / errors[1] < 18.0


@pytest.mark.parametrize("rtol", [1e-6, 1e-9])
def test_dopri5_meets_its_tolerance(rtol):
    """The global error stays within a small multiple of rtol, as with scipy's RK45 (the same method)."""
    robot = rd.models.planar_2r()
    t = np.linspace(0.0, 2.0, 21)
    x_ref = reference(robot, X0_2R, t)
    res = rd.simulate(robot, X0_2R, 2.0, method="rk45", rtol=rtol, atol=rtol * 1e-3, t_eval=t)
    error = np.abs(res.x - x_ref).max()

    def f(s, x):
        return np.concatenate([x[2:], robot.forward_dynamics(x[:2], x[2:], np.zeros(2))])

    scipy_rk45 = solve_ivp(f, (0.0, 2.0), X0_2R, method="RK45", rtol=rtol, atol=rtol * 1e-3, t_eval=t)
    assert error < 50 * rtol
    assert error < 1.5 * np.abs(scipy_rk45.y.T - x_ref).max()
    assert res.stats.success and res.stats.steps > 0


@pytest.mark.parametrize("name, x0", [("planar_2r", X0_2R), ("articulated_3r", [0.2, 0.4, -0.3, 1.0, -0.5, 0.8])])
def test_energy_is_conserved_by_free_motion(name, x0):
    robot = rd.models.get(name)
    res = rd.simulate(robot, x0, 10.0, method="rk45", rtol=1e-13, atol=1e-13, t_eval=np.linspace(0, 10, 101))
    drift = np.abs(res.energy - res.energy[0]).max() / np.abs(res.energy).max()
    assert drift < 1e-9
    kinetic = robot.kinetic_energy(res.x[:, :robot.dof], res.x[:, robot.dof:])
    assert np.allclose(res.energy, kinetic + robot.potential_energy(res.x[:, :robot.dof]))


def test_energy_is_conserved_behind_a_coupled_transmission():
    """Coupled motors make M + B_m non-diagonal: the rigid system uses CRBA + Cholesky instead of ABA."""
    robot = rd.models.planar_2r()
    robot.set_transmission([[1.0, 0.0], [1.0, 1.0]], rotor_inertia=[0.01, 0.02])
    res = rd.simulate(robot, X0_2R, 5.0, method="rk45", rtol=1e-12, atol=1e-12)
    assert np.abs(res.energy - res.energy[0]).max() < 1e-9 * np.abs(res.energy).max()
    q, qd = res.x[:, :2], res.x[:, 2:]
    assert np.allclose(res.energy, robot.kinetic_energy(q, qd) + robot.potential_energy(q))


def test_energy_decreases_with_viscous_friction():
    robot = rd.models.planar_2r()
    robot.set_friction(viscous=0.5)
    res = rd.simulate(robot, X0_2R, 5.0, dt=1e-3)
    assert np.all(np.diff(res.energy) < 0.0)
    assert res.energy[-1] < res.energy[0] - 0.1


def one_elastic_joint(J, B, K):
    """A link of inertia J about a vertical joint (no gravity torque) behind a spring K and motor B."""
    robot = rd.Robot(gravity=(0, 0, -9.81))
    robot.add_body("link", joint="revolute", axis=(0, 0, 1), mass=1.0, inertia=np.diag([J, J, J]))
    return rd.ElasticJointRobot(robot, stiffness=K, motor_inertia=B)


def test_single_elastic_joint_oscillates_at_its_natural_frequency():
    J, B, K = 0.5, 0.2, 40.0
    omega = np.sqrt(K * (1 / J + 1 / B))
    res = rd.simulate(one_elastic_joint(J, B, K), [0.1, 0.0, 0.0, 0.0], 3.0, method="rk45", rtol=1e-11, atol=1e-12,
                      t_eval=np.linspace(0, 3, 301))
    q, theta = res.x[:, 0], res.x[:, 1]
    # the spring deflection oscillates at omega; the momentum J qd + B thetad stays zero
    assert np.abs(q - theta - 0.1 * np.cos(omega * res.t)).max() < 1e-8
    assert np.abs(J * q + B * theta - J * 0.1).max() < 1e-8


def test_pd_gravity_converges_to_the_reference():
    robot = rd.models.planar_2r()
    q_ref = np.array([0.8, -0.4])
    res = rd.simulate(robot, np.zeros(4), 10.0, dt=1e-3, control=rd.control.PDGravity(100.0, [20.0, 15.0], q_ref))
    assert np.abs(res.x[-1, :2] - q_ref).max() < 1e-6
    assert np.abs(res.x[-1, 2:]).max() < 1e-6
    # without gravity compensation PD stops short of the reference
    res = rd.simulate(robot, np.zeros(4), 10.0, dt=1e-3, control=rd.control.PD(100.0, 20.0, q_ref))
    assert np.abs(res.x[-1, :2] - q_ref).max() > 1e-2


def cubic(q0, q1, T, t):
    s = np.clip(t / T, 0.0, 1.0)[:, None]
    dq = q1 - q0
    return q0 + dq * (3 * s**2 - 2 * s**3), dq * (6 * s - 6 * s**2) / T, dq * (6 - 12 * s) / T**2


def test_computed_torque_tracks_a_cubic():
    robot = rd.models.planar_2r()
    q0, q1 = np.array([0.0, 0.3]), np.array([1.2, -0.6])
    t_ref = np.linspace(0.0, 1.0, 10001)
    q_d, qd_d, qdd_d = cubic(q0, q1, 1.0, t_ref)
    control = rd.control.ComputedTorque(400.0, 40.0, t_ref, q_d, qd_d, qdd_d)
    res = rd.simulate(robot, np.concatenate([q0, np.zeros(2)]), 1.0, dt=1e-3, control=control)
    q_exact = cubic(q0, q1, 1.0, res.t)[0]
    assert np.abs(res.x[:, :2] - q_exact).max() < 1e-8
    # the torques are the inverse dynamics along the cubic
    tau = robot.inverse_dynamics(*cubic(q0, q1, 1.0, res.t))
    assert np.abs(res.u - tau).max() < 1e-5 * np.abs(tau).max()


def test_elastic_pd_converges_with_gravity_compensation():
    robot = rd.models.planar_2r()
    ej = rd.ElasticJointRobot(robot, stiffness=[800.0, 500.0], motor_inertia=[0.3, 0.2], damping=1.0)
    q_ref = np.array([0.6, 0.4])
    res = rd.simulate(ej, np.zeros(8), 20.0, method="rk45", rtol=1e-9, atol=1e-11,
                      control=rd.control.ElasticPD([200.0, 100.0], [30.0, 20.0], q_ref))
    theta_ref = q_ref + robot.gravity_torque(q_ref) / ej.stiffness
    assert np.abs(res.x[-1, :2] - q_ref).max() < 1e-6
    assert np.abs(res.x[-1, 2:4] - theta_ref).max() < 1e-6
    assert np.allclose(res.energy, ej.energy(res.x))


def slider(**friction):
    """A 1 kg mass on a horizontal prismatic joint with LuGre friction."""
    robot = rd.Robot(gravity=(0, 0, -9.81))
    robot.add_body("mass", joint="prismatic", axis=(1, 0, 0), mass=1.0)
    robot.set_friction(model="lugre", **friction)
    return robot


def test_lugre_sticks_below_breakaway_and_slips_above():
    F_C, F_S, sigma0 = 1.0, 1.5, 1e4
    robot = slider(coulomb=F_C, breakaway=F_S, stribeck_velocity=0.01, sigma0=sigma0, sigma1=2 * np.sqrt(sigma0),
                   viscous=0.4)
    # stick: a constant force below F_C only deflects the bristles, by F / sigma0 (presliding)
    res = rd.simulate(robot, np.zeros(2), 2.0, method="rk45", rtol=1e-9, atol=1e-12, control=[[0.8 * F_C]])
    q, v, z = res.x.T
    assert res.x.shape[1] == 3
    assert abs(z[-1] - 0.8 * F_C / sigma0) < 1e-9 and np.abs(q).max() < 2 * F_C / sigma0 and abs(v[-1]) < 1e-9
    # slip: above the breakaway force it slides to the speed where friction balances it
    force = 1.6 * F_S
    res = rd.simulate(robot, np.zeros(3), 40.0, method="rk45", rtol=1e-9, atol=1e-12, control=[[force]])
    assert abs(res.x[-1, 1] - (force - F_C) / 0.4) < 1e-3


def elastic_slider(**friction):
    """A 1 kg link on a horizontal prismatic joint driven through a spring by a motor (B = 0.5),
    LuGre friction on the link."""
    return rd.ElasticJointRobot(slider(**friction), stiffness=400.0, motor_inertia=0.5, damping=5.0)


def test_elastic_lugre_states_stick_then_slip():
    F_C, F_S, sigma0, sigma2, K = 1.0, 1.5, 1e4, 0.4, 400.0
    ej = elastic_slider(coulomb=F_C, breakaway=F_S, stribeck_velocity=0.01, sigma0=sigma0,
                        sigma1=2 * np.sqrt(sigma0), viscous=sigma2)
    # x = [q, theta, qd, thetad, z_q, z_theta]: the motor side has no friction, its z stays 0
    res = rd.simulate(ej, np.zeros(4), 3.0, method="rk45", rtol=1e-9, atol=1e-12, control=[[0.8 * F_C]])
    q, theta, qd, thetad, z, z_motor = res.x.T
    assert res.x.shape[1] == 6 and np.all(z_motor == 0.0)
    # stick: the spring passes the torque to the link, whose bristles hold it (presliding)
    assert abs(z[-1] - 0.8 * F_C / sigma0) < 1e-8 and abs(theta[-1] - q[-1] - 0.8 * F_C / K) < 1e-8
    assert np.ptp(q[res.t > 2.0]) < 1e-7 and abs(qd[-1]) < 1e-7 and abs(q[-1]) < 1e-3
    # slip: above the breakaway force link and motor slide at the speed where friction balances it
    force = 1.6 * F_S
    res = rd.simulate(ej, np.zeros(6), 40.0, method="rk45", rtol=1e-9, atol=1e-12, control=[[force]])
    assert abs(res.x[-1, 2] - (force - F_C) / sigma2) < 1e-3 and abs(res.x[-1, 3] - res.x[-1, 2]) < 1e-6


def test_momentum_form_gives_the_same_motion():
    robot = rd.models.planar_2r()
    q0, qd0 = X0_2R[:2], X0_2R[2:]
    t = np.linspace(0.0, 2.0, 11)
    control = rd.control.PDGravity(30.0, 5.0, [0.4, -0.3])
    velocity = rd.simulate(robot, X0_2R, 2.0, method="rk45", rtol=1e-11, atol=1e-12, t_eval=t, control=control)
    p0 = robot.mass_matrix(q0) @ qd0
    momentum = rd.simulate(robot, np.concatenate([q0, p0]), 2.0, method="rk45", rtol=1e-11, atol=1e-12, t_eval=t,
                           control=control, form="momentum")
    q, p = momentum.x[:, :2], momentum.x[:, 2:]
    qd = np.linalg.solve(robot.mass_matrix(q), p[..., None])[..., 0]
    assert np.abs(q - velocity.x[:, :2]).max() < 1e-8 and np.abs(qd - velocity.x[:, 2:]).max() < 1e-8
    assert np.allclose(momentum.u, velocity.u, rtol=0, atol=1e-7)
    assert np.allclose(momentum.energy, velocity.energy, rtol=1e-9)
    free = rd.simulate(robot, np.concatenate([q0, p0]), 5.0, method="rk45", rtol=1e-12, atol=1e-12, form="momentum")
    assert np.ptp(free.energy) < 1e-9 * np.abs(free.energy).max()


def test_momentum_form_has_no_bristle_states():
    with pytest.raises(ValueError, match="momentum"):
        rd.simulate(slider(coulomb=1.0, sigma0=1e4, sigma1=100.0), np.zeros(2), 1.0, dt=1e-3, form="momentum")
    with pytest.raises(ValueError, match="form"):
        rd.simulate(rd.models.planar_2r(), X0_2R, 1.0, dt=1e-3, form="hamilton")


def test_gravity_compensation_shortcut_is_exact():
    """Unsaturated PD + gravity integrates the gravity-free model under the PD part; the same law
    as a Python function takes the general path: the same motion, u and energy."""
    robot = rd.models.puma560()
    q_ref = np.array([0.2, -0.4, 0.6, 0.1, 0.3, -0.2])
    inertia = np.diag(robot.mass_matrix(q_ref))
    Kp, Kd = np.diag(100.0 * inertia), np.diag(20.0 * inertia)
    x0 = np.concatenate([q_ref + 0.3, np.zeros(6)])
    fused = rd.simulate(robot, x0, 1.0, dt=1e-3, control=rd.control.PDGravity(Kp, Kd, q_ref))
    general = rd.simulate(robot, x0, 1.0, dt=1e-3,
                          control=lambda t, x: Kp @ (q_ref - x[:6]) - Kd @ x[6:] + robot.gravity_torque(x[:6]))
    assert np.abs(fused.x - general.x).max() < 1e-11
    assert np.abs(fused.u - general.u).max() < 1e-9 * np.abs(general.u).max()
    assert np.abs(fused.energy - general.energy).max() < 1e-9 * np.abs(general.energy).max()
    assert np.abs(fused.x[-1, :6] - q_ref).max() < 1e-2  # from 0.3 away


def test_open_loop_inverse_dynamics_torques_reproduce_the_motion():
    robot = rd.models.planar_2r()
    t = np.linspace(0.0, 1.0, 4001)
    q = np.stack([0.5 * np.sin(2 * t), 0.3 * np.cos(3 * t)], axis=1)
    qd = np.stack([np.cos(2 * t), -0.9 * np.sin(3 * t)], axis=1)
    qdd = np.stack([-2 * np.sin(2 * t), -2.7 * np.cos(3 * t)], axis=1)
    tau = robot.inverse_dynamics(q, qd, qdd)
    res = rd.simulate(robot, np.concatenate([q[0], qd[0]]), 1.0, dt=2.5e-4, control=tau)
    assert np.abs(res.x[:, :2] - q).max() < 1e-5
    assert np.allclose(res.u, tau)
    # zero-order hold of the same samples lags by half a sample period: a larger error
    held = rd.simulate(robot, np.concatenate([q[0], qd[0]]), 1.0, dt=2.5e-4,
                       control=rd.control.OpenLoop(tau, zero_order_hold=True))
    assert np.abs(held.x[:, :2] - q).max() > np.abs(res.x[:, :2] - q).max()


def test_a_python_controller_matches_the_builtin():
    robot = rd.models.planar_2r()
    Kp, Kd, q_ref = 50.0, 10.0, np.array([0.5, -0.2])
    builtin = rd.simulate(robot, X0_2R, 1.0, dt=1e-3, control=rd.control.PDGravity(Kp, Kd, q_ref))
    calls = []

    def f(t, x):
        calls.append(t)
        return Kp * (q_ref - x[:2]) - Kd * x[2:] + robot.gravity_torque(x[:2])

    python = rd.simulate(robot, X0_2R, 1.0, dt=1e-3, control=f)
    assert np.allclose(python.x, builtin.x, rtol=0, atol=1e-12)
    assert len(calls) == 4 * 1000 + 1001  # four stages per step, and u at every output


def test_saturation_clips_at_the_effort_limits():
    robot = rd.Robot.from_dh([{"a": 0.5, "alpha": 0.0, "d": 0.0, "mass": 1.0, "com": (-0.25, 0, 0),
                               "limits": {"effort": 2.0}}], gravity=(0, -9.81, 0))
    control = rd.control.PDGravity(100.0, 10.0, [1.0])
    res = rd.simulate(robot, np.zeros(2), 1.0, dt=1e-3, control=control, saturate=True)
    assert np.abs(res.u).max() == pytest.approx(2.0)
    free = rd.simulate(robot, np.zeros(2), 1.0, dt=1e-3, control=control)
    assert np.abs(free.u).max() > 50.0


def test_rk45_reports_an_exhausted_step_budget():
    with pytest.warns(RuntimeWarning, match="max_steps"):
        res = rd.simulate(rd.models.planar_2r(), X0_2R, 5.0, method="rk45", max_steps=10)
    assert not res.stats.success and len(res.t) == len(res.x) < 1001


def test_a_diverging_simulation_raises_value_error():
    stiff = rd.control.PD(1e8, 0.0, [1.0, 1.0])
    with pytest.raises(ValueError, match="smaller dt"):
        rd.simulate(rd.models.planar_2r(), X0_2R, 1.0, dt=1e-2, control=stiff)


def test_plot_needs_matplotlib(monkeypatch):
    res = rd.simulate(rd.models.planar_2r(), X0_2R, 0.1, dt=1e-2)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(ImportError, match="robodyn\\[plot\\]"):
        res.plot()


@pytest.mark.parametrize("kwargs, message", [
    ({"dt": -1e-3}, "dt"),
    ({"dt": 1e-3, "x0": np.zeros(3)}, "x0"),
    ({"dt": 1e-3, "t_final": 0.0}, "t_final"),
    ({"dt": 1e-3, "t_final": -1.0}, "t_final"),
    ({"dt": 1e-3, "method": "euler"}, "method"),
    ({}, "needs dt"),
    ({"dt": 1e-3, "control": "pid"}, "unknown controller"),
    ({"dt": 1e-3, "control": np.zeros((5, 3))}, "tau"),
    ({"dt": 1e-3, "control": rd.control.PD(1.0, np.ones(3), [0, 0])}, "Kd"),
    ({"dt": 1e-3, "control": rd.control.ElasticPD(1.0, 1.0, [0, 0])}, "ElasticJointRobot"),
    ({"dt": 1e-3, "control": lambda t, x: np.zeros(3)}, "torque"),
    ({"dt": 1e-3, "t_eval": [0.5, 0.2]}, "t_eval"),
])
def test_bad_input_raises_value_error(kwargs, message):
    args = {"x0": np.zeros(4), "t_final": 1.0, **kwargs}
    with pytest.raises(ValueError, match=message):
        rd.simulate(rd.models.planar_2r(), args.pop("x0"), args.pop("t_final"), **args)


URDF_PENDULUM = """<robot name="pendulum">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="swing" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="0.5" upper="2" effort="10" velocity="3"/></joint>
</robot>"""


def test_cli_simulate_writes_the_run(tmp_path, capsys):
    from robodyn import cli

    out = tmp_path / "run.csv"
    assert cli.main(["simulate", "planar_2r", "--t-final", "3", "--q0", "0.4,-0.3", "--out", str(out)]) == 0
    assert "planar_2r" in capsys.readouterr().out
    table = np.genfromtxt(out, delimiter=",", names=True)
    assert table.dtype.names == ("t", "q_joint1", "q_joint2", "qd_joint1", "qd_joint2", "tau_joint1", "tau_joint2",
                                 "energy")
    assert len(table) == 3001 and table["t"][-1] == pytest.approx(3.0)
    # PD + gravity compensation brings the arm to q = 0
    assert abs(table["q_joint1"][0] - 0.4) < 1e-12
    assert max(abs(table["q_joint1"][-1]), abs(table["q_joint2"][-1])) < 1e-3


def test_cli_simulate_urdf_regulates_to_the_mid_range(tmp_path):
    from robodyn import cli

    urdf = tmp_path / "pendulum.urdf"
    urdf.write_text(URDF_PENDULUM)
    out = tmp_path / "run.csv"
    assert cli.main(["simulate", str(urdf), "--method", "rk45", "--q0", "1.25", "--out", str(out)]) == 0
    table = np.genfromtxt(out, delimiter=",", names=True)
    # 0 lies outside [0.5, 2]: the reference is the mid-range 1.25, held from the start q0 = 1.25 at rest
    assert np.abs(table["q_swing"] - 1.25).max() < 1e-9
    assert cli.main(["simulate", str(urdf), "--q0", "0.6", "--t-final", "3", "--out", str(out)]) == 0
    assert abs(np.genfromtxt(out, delimiter=",", names=True)["q_swing"][-1] - 1.25) < 1e-3


def test_cli_simulate_errors(tmp_path, monkeypatch, capsys):
    from robodyn import cli

    assert cli.main(["simulate", "planar_2r", "--q0", "0.1"]) == 2
    assert "--q0 has 1 values" in capsys.readouterr().err
    assert cli.main(["simulate", "planar_2r", "--dt", "-1"]) == 2
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert cli.main(["simulate", "planar_2r", "--t-final", "0.1", "--plot", str(tmp_path / "run.png")]) == 2
    assert "matplotlib" in capsys.readouterr().err


def test_a_slow_python_controller_shows_a_progress_bar(monkeypatch):
    import types

    from robodyn import simulation

    bars = []

    class FakeBar:
        def __init__(self, total, **kwargs):
            self.total, self.n, self.closed = total, 0, False
            bars.append(self)

        def update(self, k):
            self.n += k

        def close(self):
            self.closed = True

    monkeypatch.setitem(sys.modules, "tqdm", types.SimpleNamespace(tqdm=FakeBar))
    monkeypatch.setattr(simulation, "_PROGRESS_AFTER_S", 0.0)
    rd.simulate(rd.models.planar_2r(), X0_2R, 0.1, dt=1e-3, control=lambda t, x: np.zeros(2))
    assert len(bars) == 1 and bars[0].total == 101 and bars[0].n == 101 and bars[0].closed
    # a built-in controller runs without one
    rd.simulate(rd.models.planar_2r(), X0_2R, 0.1, dt=1e-3, control=rd.control.PD(1.0, 1.0, [0, 0]))
    assert len(bars) == 1
