"""Simulation speed: rd.simulate (RK4 in C++, PD + gravity compensation in C++) against
scipy's solve_ivp driving pinocchio.aba from Python, on Panda (fingers locked) for the same
accuracy, and rd.simulate's RK4 steps per second on the elastic PUMA 560. Times are the
fastest of 5 runs.

Accuracy is the largest error of x(t_final) against a reference solution of the same model
(rd.simulate rk45 at rtol 1e-12; solve_ivp DOP853 at rtol 1e-13 with pinocchio); solve_ivp
(RK45) runs at the loosest rtol in 1e-6 .. 1e-12 that is as accurate as robodyn's RK4 at
dt = 1 ms, or at 1e-12.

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
    seconds = []
    for _ in range(repeat):
        start = time.perf_counter()
        value = f()
        seconds.append(time.perf_counter() - start)
    return value, min(seconds)


def panda(t_final):
    urdf = panda_urdf()
    robot = rd.Robot.from_urdf(urdf, locked_joints=FINGERS)
    N = robot.dof
    inertia = np.diag(robot.mass_matrix(Q_HOME))
    Kp, Kd = 100.0 * inertia, 20.0 * inertia  # omega = 10 rad/s, critically damped per joint
    x0 = np.concatenate([Q_HOME + 0.2, np.zeros(N)])
    control = rd.control.PDGravity(Kp, Kd, Q_HOME)
    reference = rd.simulate(robot, x0, t_final, method="rk45", rtol=1e-12, atol=1e-12, t_eval=[t_final],
                            control=control).x[-1]
    res, seconds = timed(lambda: rd.simulate(robot, x0, t_final, dt=1e-3, control=control))
    error = np.abs(res.x[-1] - reference).max()
    print(f"Panda, {t_final:g} s, PD + gravity compensation")
    print(f"  rd.simulate rk4 dt = 1 ms: {res.stats.steps / seconds:10.0f} steps/s, {seconds * 1e3:8.1f} ms, "
          f"error {error:.1e}")

    full = pin.buildModelFromUrdf(str(urdf))
    model = pin.buildReducedModel(full, [full.getJointId(j) for j in FINGERS], pin.neutral(full))
    data = model.createData()

    def f(t, x):
        q, v = x[:N], x[N:]
        tau = Kp * (Q_HOME - q) - Kd * v + pin.computeGeneralizedGravity(model, data, q)
        return np.concatenate([v, pin.aba(model, data, q, v, tau)])

    # pinocchio's model may differ slightly (URDF joint friction): its own reference solution
    scipy_reference = solve_ivp(f, (0.0, t_final), x0, method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    for rtol in 10.0 ** -np.arange(6, 13):
        sol, scipy_seconds = timed(lambda: solve_ivp(f, (0.0, t_final), x0, method="RK45", rtol=rtol,
                                                     atol=rtol * 1e-2, t_eval=[t_final]))
        scipy_error = np.abs(sol.y[:, -1] - scipy_reference).max()
        if scipy_error <= error:
            break
    print(f"  solve_ivp RK45 + pinocchio.aba, rtol {rtol:.0e}: {scipy_seconds * 1e3:8.1f} ms, {sol.nfev} evaluations, "
          f"error {scipy_error:.1e}: rd.simulate rk4 {scipy_seconds / seconds:.1f}x faster")
    adaptive, rk45_seconds = timed(lambda: rd.simulate(robot, x0, t_final, method="rk45", rtol=rtol, atol=rtol * 1e-2,
                                                       t_eval=[t_final], control=control))
    print(f"  rd.simulate rk45, rtol {rtol:.0e}: {rk45_seconds * 1e3:8.1f} ms, {adaptive.stats.steps} steps, error "
          f"{np.abs(adaptive.x[-1] - reference).max():.1e}: {scipy_seconds / rk45_seconds:.1f}x faster than solve_ivp")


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
    elastic_puma(args.t_final)


if __name__ == "__main__":
    main()
