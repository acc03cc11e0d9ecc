"""Python threads on one Robot: single-sample calls share the Robot's workspace but hold the GIL
for the whole call (serialised, never interleaved), batch calls release it with a workspace of
their own; either way every thread gets exactly the results of a sequential run. The C++ side
(one Model, a Data per std::thread) is tests/cpp/test_threads.cpp."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

import robodyn as rd
from random_urdf import random_urdf

THREADS = 8


def evaluations(robot: rd.Robot, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> list:
    """Single-sample and batch results, interleaved so that threads switch between them."""
    out = []
    for t in range(q.shape[0]):
        out.append(robot.inverse_dynamics(q[t], qd[t], qdd[t]))
        out.append(robot.mass_matrix(q[t]))
        out.append(robot.forward_dynamics(q[t], qd[t], qdd[t]))
        out.append(robot.jacobian(q[t]))
        out.append(robot.coriolis_matrix(q[t], qd[t]))
    out.append(robot.inverse_dynamics(q, qd, qdd))
    out.append(robot.mass_matrix(q))
    return out


def run_in_threads(work, inputs: list) -> list:
    with ThreadPoolExecutor(THREADS) as pool:
        return list(pool.map(work, inputs))


def test_concurrent_calls_on_one_robot_equal_a_sequential_run():
    robot = rd.Robot.from_urdf(random_urdf(12, 3, branched=True))
    rng = np.random.default_rng(0)
    inputs = [tuple(rng.uniform(-1.0, 1.0, (40, robot.dof)) for _ in range(3)) for _ in range(2 * THREADS)]
    expected = [evaluations(robot, *x) for x in inputs]
    results = run_in_threads(lambda x: evaluations(robot, *x), inputs)
    for got, want in zip(results, expected):
        assert all(np.array_equal(a, b) for a, b in zip(got, want))


def test_concurrent_elastic_calls_equal_a_sequential_run():
    ej = rd.ElasticJointRobot(rd.models.planar_2r(), stiffness=[500.0, 300.0], motor_inertia=[2.0, 0.64])
    rng = np.random.default_rng(1)
    inputs = [(rng.normal(size=(30, 8)), rng.normal(size=(30, 2))) for _ in range(2 * THREADS)]

    def work(x):
        X, U = x
        return [ej.dynamics(X[t], U[t]) for t in range(len(X))] + [ej.energy(X), ej.dynamics(X, U)]

    expected = [work(x) for x in inputs]
    for got, want in zip(run_in_threads(work, inputs), expected):
        assert all(np.array_equal(a, b) for a, b in zip(got, want))


def test_concurrent_simulations_of_one_robot_equal_a_sequential_run():
    robot = rd.models.planar_2r()
    starts = [np.array([0.1 * k, -0.2, 0.0, 0.3]) for k in range(THREADS)]

    def work(x0):
        control = rd.control.PDGravity(Kp=[50.0, 30.0], Kd=[10.0, 6.0], q_ref=[0.5, 0.5])
        return rd.simulate(robot, x0, t_final=0.5, dt=1e-3, control=control).x

    expected = [work(x0) for x0 in starts]
    for got, want in zip(run_in_threads(work, starts), expected):
        assert np.array_equal(got, want)


def test_concurrent_urdf_loading_gives_identical_robots():
    xml = random_urdf(8, 4)
    bad = xml.replace('<mass value="', '<mass value="nan', 1)
    q = np.linspace(-1.0, 1.0, rd.Robot.from_urdf(xml).dof)

    def work(k):
        if k % 2:
            try:
                rd.Robot.from_urdf(bad)
            except ValueError as error:
                return str(error)
            raise AssertionError("a NaN mass was accepted")
        return rd.Robot.from_urdf(xml).mass_matrix(q)

    results = run_in_threads(work, range(4 * THREADS))
    M = rd.Robot.from_urdf(xml).mass_matrix(q)
    for k, result in enumerate(results):
        if k % 2:
            assert "not a float" in result and "nan" in result  # urdfdom's own message, not another thread's
        else:
            assert np.array_equal(result, M)
