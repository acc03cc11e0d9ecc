"""LQR at the upright equilibrium of the planar 2R (docs/math.md §4.3): linearize, design, simulate.

Both links pointing up, q_e = (pi/2, 0), is an equilibrium held by u_e = g(q_e), but an
unstable one: the linearization A = [[0, I], [-M^-1 G, 0]] has an eigenvalue with a positive
real part. An LQR gain K for (A, B) stabilises it locally: u = u_e - K (x - x_e) brings a small
perturbation back to x_e, while the torque u_e alone lets the arm fall.

    python examples/python/lqr_2r.py
"""

import numpy as np

import robodyn as rd

Q = np.diag([100.0, 100.0, 1.0, 1.0])  # weights on the position and velocity errors
R = np.eye(2)                          # weights on the torque deviations


def stabilise(perturbation=(0.05, -0.08), t_final=5.0, dt=1e-3):
    """Simulates the 2R from x_e + perturbation under the LQR law and under u_e alone.
    Returns (closed loop, open loop, x_e, A, B, K)."""
    robot = rd.models.planar_2r()
    q_e = np.array([np.pi / 2, 0.0])
    u_e = robot.gravity_torque(q_e)
    A, B = robot.linearize(q_e)
    K = rd.control.lqr(A, B, Q, R)
    x_e = np.concatenate([q_e, np.zeros(2)])
    x0 = x_e + np.concatenate([perturbation, np.zeros(2)])
    closed = rd.simulate(robot, x0, t_final, dt=dt, control=rd.control.StateFeedback(K, x_e, u_e))
    held = rd.simulate(robot, x0, 1.0, dt=dt, control=rd.control.OpenLoop(np.tile(u_e, (2, 1))))
    return closed, held, x_e, A, B, K


def main():
    closed, held, x_e, A, B, K = stabilise()
    np.set_printoptions(precision=3, suppress=True)
    print("open-loop eigenvalues of A:      ", np.linalg.eigvals(A))
    print("closed-loop eigenvalues of A - BK:", np.linalg.eigvals(A - B @ K))
    print("LQR gain K:\n", K)
    print(f"LQR:         |x - x_e| = {np.linalg.norm(closed.x[0] - x_e):.3f} at t = 0, "
          f"{np.linalg.norm(closed.x[-1] - x_e):.2e} at t = {closed.t[-1]:.1f} s")
    print(f"u_e alone:   |x - x_e| = {np.linalg.norm(held.x[-1] - x_e):.3f} at t = {held.t[-1]:.1f} s (falls)")


if __name__ == "__main__":
    main()
