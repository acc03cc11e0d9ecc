"""Simulation speed: rd.simulate (RK4 and Dormand-Prince in C++, the controller in C++) against
scipy's solve_ivp driving pinocchio.aba from Python, on Panda (fingers locked) rigid under PD +
gravity compensation and with elastic joints under elastic-joint PD, for the same accuracy; and
rd.simulate's RK4 steps per second on the elastic PUMA 560. Times are the
fastest of 7 runs, the three contenders of a row called in turns.

Accuracy is the largest error of x(t_final) against a reference solution of the same model
(rd.simulate rk45 at rtol 1e-12; solve_ivp DOP853 at rtol 1e-13 with pinocchio); solve_ivp
(RK45) runs at the loosest rtol in 1e-6 .. 1e-12 that is as accurate as robodyn's RK4 at
dt = 1 ms, or at 1e-12; then at rtol 1e-6, against RK4 at the largest step that is as accurate.

    python bench/simulation.py [--t-final 2]
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp

import robodyn as rd

FINGERS = ["panda_finger_joint1", "panda_finger_joint2"]
Q_HOME = np.array([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8])


def panda_urdf():
    for entry in sys.path:
        path = Path(entry) / "cmeel.prefix/share/example-robot-data/robots/panda_description/urdf/panda.urdf"
        if path.is_file():
            return path
    raise SystemExit("example-robot-data's Panda URDF is not installed")


def timed(f, repeat=5):
    """(f(), the fastest of `repeat` wall times): the least disturbed run on a shared machine."""
    (value, seconds), = timed_in_turns([f], repeat)
    return value, seconds


def timed_in_turns(fs, repeat=7):
    """[(f(), the fastest of `repeat` wall times)] for each f, the fs called in turns, so that
    every one of them meets the same phases of a shared machine."""
    values, seconds = [None] * len(fs), [[] for _ in fs]
    for _ in range(repeat):
        for k, f in enumerate(fs):
            start = time.perf_counter()
            values[k] = f()
            seconds[k].append(time.perf_counter() - start)
    return [(value, min(s)) for value, s in zip(values, seconds)]


def pinocchio_panda(urdf):
    full = pin.buildModelFromUrdf(str(urdf))
    model = pin.buildReducedModel(full, [full.getJointId(j) for j in FINGERS], pin.neutral(full))
    return model, model.createData()


def scipy_solver(f, x0, t_final, rtol):
    return lambda: solve_ivp(f, (0.0, t_final), x0, method="RK45", rtol=rtol, atol=rtol * 1e-2, t_eval=[t_final])


def rk4_error_at(simulate, h, t_final, reference):
    """The RK4 error at x(t_final) with steps of h, infinite when the state diverges."""
    try:
        return np.abs(simulate("rk4", dt=h, t_eval=[t_final]).x[-1] - reference).max()
    except ValueError:
        return np.inf


def side_by_side(title, simulate, f, x0, t_final, dt):
    """rd.simulate (`simulate(method, **options)`) against solve_ivp RK45 on f (numpy in, numpy
    out) for the same accuracy, twice: (1) RK4 at dt, solve_ivp at the loosest rtol that is as
    accurate, rk45 at that rtol; (2) solve_ivp at rtol 1e-6, RK4 at the largest step that is as
    accurate (dt doubled while it is, then six bisections between h and 2 h), rk45 at rtol 1e-6."""
    reference = simulate("rk45", rtol=1e-12, atol=1e-12, t_eval=[t_final]).x[-1]
    # pinocchio's model may differ slightly (URDF joint friction): its own reference solution
    scipy_reference = solve_ivp(f, (0.0, t_final), x0, method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    print(title)

    def report(h, rtol):
        """solve_ivp at rtol, RK4 at h and rk45 at rtol, timed in turns."""
        runs = timed_in_turns([scipy_solver(f, x0, t_final, rtol),
                               lambda: simulate("rk4", dt=h, t_eval=[t_final]),
                               lambda: simulate("rk45", rtol=rtol, atol=rtol * 1e-2, t_eval=[t_final])])
        (sol, scipy_seconds), (rk4, rk4_seconds), (adaptive, rk45_seconds) = runs
        print(f"  solve_ivp RK45 + pinocchio.aba, rtol {rtol:.0e}: {scipy_seconds * 1e3:8.1f} ms, {sol.nfev:6d} "
              f"evaluations, error {np.abs(sol.y[:, -1] - scipy_reference).max():.1e}")
        print(f"  rd.simulate rk4, dt {h * 1e3:5g} ms:       {rk4_seconds * 1e3:8.1f} ms, {rk4.stats.steps:6d} steps, "
              f"error {np.abs(rk4.x[-1] - reference).max():.1e}: {scipy_seconds / rk4_seconds:5.1f}x faster")
        print(f"  rd.simulate rk45, rtol {rtol:.0e}:         {rk45_seconds * 1e3:8.1f} ms, {adaptive.stats.steps:6d} steps, "
              f"error {np.abs(adaptive.x[-1] - reference).max():.1e}: {scipy_seconds / rk45_seconds:5.1f}x faster")

    def scipy_error(rtol):
        return np.abs(scipy_solver(f, x0, t_final, rtol)().y[:, -1] - scipy_reference).max()

    rk4_error = rk4_error_at(simulate, dt, t_final, reference)
    rtol = next((r for r in 10.0 ** -np.arange(6, 12) if scipy_error(r) <= rk4_error), 1e-12)
    report(dt, rtol)
    loose_error = scipy_error(1e-6)
    h = dt
    while rk4_error_at(simulate, 2 * h, t_final, reference) <= loose_error:
        h *= 2
    longer = 2 * h
    for _ in range(6):
        middle = 0.5 * (h + longer)
        if rk4_error_at(simulate, middle, t_final, reference) <= loose_error:
            h = middle
        else:
            longer = middle
    report(h, 1e-6)


def panda(t_final):
    urdf = panda_urdf()
    robot = rd.Robot.from_urdf(urdf, locked_joints=FINGERS)
    N = robot.dof
    inertia = np.diag(robot.mass_matrix(Q_HOME))
    Kp, Kd = 100.0 * inertia, 20.0 * inertia  # omega = 10 rad/s, critically damped per joint
    x0 = np.concatenate([Q_HOME + 0.2, np.zeros(N)])
    control = rd.control.PDGravity(Kp, Kd, Q_HOME)
    model, data = pinocchio_panda(urdf)

    def f(t, x):
        q, v = x[:N], x[N:]
        tau = Kp * (Q_HOME - q) - Kd * v + pin.computeGeneralizedGravity(model, data, q)
        return np.concatenate([v, pin.aba(model, data, q, v, tau)])

    side_by_side(f"Panda, {t_final:g} s, PD + gravity compensation",
                 lambda method, **options: rd.simulate(robot, x0, t_final, method=method, control=control, **options),
                 f, x0, t_final, 1e-3)


def elastic_panda(t_final):
    """The reduced elastic-joint model (docs/math.md §3) of Panda under elastic-joint PD; on the
    Pinocchio side the link equation by pinocchio.aba and the motor equation in numpy."""
    urdf = panda_urdf()
    robot = rd.Robot.from_urdf(urdf, locked_joints=FINGERS)
    N = robot.dof
    K = 1e3 * np.diag(robot.mass_matrix(Q_HOME))  # link-side resonances of about 30 rad/s
    B, D = np.full(N, 0.2), np.full(N, 0.5)
    ej = rd.ElasticJointRobot(robot, stiffness=K, motor_inertia=B, damping=D)
    Kp, Kd = np.full(N, 50.0), np.full(N, 5.0)
    control = rd.control.ElasticPD(Kp, Kd, Q_HOME)
    model, data = pinocchio_panda(urdf)
    g_ref = pin.computeGeneralizedGravity(model, data, Q_HOME).copy()
    theta_ref = Q_HOME + g_ref / K
    x0 = np.concatenate([Q_HOME + 0.2, Q_HOME + 0.2, np.zeros(2 * N)])

    def f(t, x):
        q, theta, v, w = x[:N], x[N:2 * N], x[2 * N:3 * N], x[3 * N:]
        spring = K * (q - theta) + D * (v - w)
        tau = g_ref + Kp * (theta_ref - theta) - Kd * w
        return np.concatenate([v, w, pin.aba(model, data, q, v, -spring), (tau + spring) / B])

    side_by_side(f"elastic Panda, {t_final:g} s, elastic-joint PD",
                 lambda method, **options: rd.simulate(ej, x0, t_final, method=method, control=control, **options),
                 f, x0, t_final, 1e-3)


def elastic_puma(t_final):
    puma = rd.models.puma560()
    N = puma.dof
    q_ref = np.array([0.0, -0.5, 0.5, 0.0, 0.3, 0.0])
    stiffness = 1e4 * np.diag(puma.mass_matrix(q_ref))  # link-side resonances of 100-300 rad/s
    ej = rd.ElasticJointRobot(puma, stiffness=stiffness, motor_inertia=np.full(N, 0.5), damping=1.0)
    control = rd.control.ElasticPD(np.full(N, 200.0), np.full(N, 30.0), q_ref)
    res, seconds = timed(lambda: rd.simulate(ej, np.zeros(4 * N), t_final, dt=1e-4, control=control))
    print(f"elastic PUMA 560, {t_final:g} s, elastic-joint PD")
    print(f"  rd.simulate rk4 dt = 0.1 ms: {res.stats.steps / seconds:10.0f} steps/s "
          f"({seconds / res.stats.steps * 1e6:.2f} us/step)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t-final", type=float, default=2.0)
    args = parser.parse_args()
    panda(args.t_final)
    elastic_panda(args.t_final)
    elastic_puma(args.t_final)


if __name__ == "__main__":
    main()
