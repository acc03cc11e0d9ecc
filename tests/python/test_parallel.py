"""Threads of batch calls (robodyn.parallel, for_each_sample in python/bindings/bindings.hpp):
every *_batch function gives the same bits in 1, 2 or 3 threads, for any T (0, fewer samples
than threads, T not divisible by the thread count); the settings nest and stay per Python thread;
an error inside a worker thread raises the ValueError of the first failing sample."""

import threading

import numpy as np
import pytest

import robodyn as rd
from robodyn import _core

from batch_calls import as_arrays, assert_same_bits, batch_functions, batch_inputs
from test_closed_chains import FIVE_BAR, five_bar_urdf

SAMPLES = (0, 1, 2, 5, 101)
THREADS = (1, 2, 3)


@pytest.fixture(autouse=True)
def default_threads():
    """Every test starts and ends with the default of one thread."""
    rd.set_num_threads(1)
    yield
    rd.set_num_threads(1)


@pytest.fixture(scope="module")
def robot(random_robot_urdf):
    """A random 7-joint tree with motors and Stribeck friction: every batch function has work to do."""
    robot = rd.Robot.from_urdf(random_robot_urdf(7, seed=11, branched=True))
    robot.set_motors(rotor_inertia=np.linspace(1e-4, 3e-4, robot.dof), gear_ratio=np.linspace(50, 100, robot.dof))
    robot.set_friction(viscous=0.3, coulomb=0.5, breakaway=0.8, stribeck_velocity=0.05)
    return robot


@pytest.fixture(scope="module")
def elastic():
    return rd.ElasticJointRobot(rd.models.planar([0.5, 0.4, 0.3], [2.0, 1.5, 1.0]), stiffness=[500.0, 300.0, 200.0],
                                motor_inertia=[2.0, 0.6, 0.3], damping=[1.0, 0.5, 0.2])


def test_every_model_batch_function_is_covered():
    """The input rules know every batch function on a Model (a new one fails above, not silently)."""
    names = batch_functions("model")
    assert {"rnea_batch", "crba_batch", "aba_batch", "jacobian_batch", "elastic_dynamics_batch"} <= set(names)


@pytest.mark.parametrize("name", sorted(batch_functions("model")))
def test_batch_results_do_not_depend_on_threads(name, robot, elastic):
    parameters = batch_functions("model")[name]
    function = getattr(_core, name)
    for T in SAMPLES:
        args = batch_inputs(name, parameters, robot, elastic, T, np.random.default_rng(T))
        reference = function(*args)
        assert all(x.shape[0] == T for x in as_arrays(reference)), name
        for n in THREADS[1:]:
            with rd.threads(n):
                assert_same_bits(function(*args), reference, f"{name}, T = {T}, {n} threads")
            rd.set_num_threads(n)
            assert_same_bits(function(*args), reference, f"{name}, T = {T}, default {n} threads")
            rd.set_num_threads(1)


def test_rows_equal_single_calls(robot):
    """Row t of a threaded batch is the single call on sample t, bit for bit."""
    rng = np.random.default_rng(3)
    Q, QD, QDD = (rng.uniform(-1.0, 1.0, (13, robot.dof)) for _ in range(3))
    TAU = robot.inverse_dynamics(Q, QD, QDD, threads=3)
    M = robot.mass_matrix(Q, threads=2)
    for t in range(13):
        assert np.array_equal(TAU[t], robot.inverse_dynamics(Q[t], QD[t], QDD[t]))
        assert np.array_equal(M[t], robot.mass_matrix(Q[t]))


def test_robot_methods_take_threads(robot):
    """threads= on the Robot methods that dispatch batches, composite ones included."""
    rng = np.random.default_rng(4)
    Q, QD, QDD = (rng.uniform(-1.0, 1.0, (50, robot.dof)) for _ in range(3))
    for method, args in [("inverse_dynamics", (Q, QD, QDD)), ("mass_matrix", (Q,)), ("gravity_torque", (Q,)),
                         ("coriolis", (Q, QD)), ("nonlinear_effects", (Q, QD)), ("forward_dynamics", (Q, QD, QDD)),
                         ("kinetic_energy", (Q, QD)), ("potential_energy", (Q,)), ("jacobian", (Q,)),
                         ("frame_placement", (Q,)), ("coriolis_matrix", (Q, QD)), ("regressor", (Q, QD, QDD)),
                         ("forward_dynamics_stiction", (Q, 0 * QD, QDD)), ("friction_torque", (QD,)),
                         ("jdot_qd", (Q, QD)), ("inverse_dynamics_derivatives", (Q, QD, QDD)),
                         ("forward_dynamics_derivatives", (Q, QD, QDD)), ("gravity_jacobian", (Q,)),
                         ("linearize", (Q, QD, QDD)), ("linearization_terms", (Q, QD, QDD))]:
        f = getattr(robot, method)
        assert_same_bits(f(*args, threads=3), f(*args), method)
    ts, ts3 = robot.task_space(Q, QD, damping=0.1), robot.task_space(Q, QD, damping=0.1, threads=2)
    assert np.array_equal(ts.inertia, ts3.inertia) and np.array_equal(ts.mu, ts3.mu)


@pytest.fixture(scope="module")
def five_bar():
    return rd.Robot.from_urdf(five_bar_urdf(FIVE_BAR), gravity=(0.0, -9.81, 0.0), loops=[("link3_tip", "link4_tip")])


def test_closed_chain_batches_do_not_depend_on_threads(five_bar):
    """Every _core batch function of a closed chain, through the ClosedChainRobot methods."""
    assert {"solve_positions_batch", "closed_chain_dynamics_batch"} <= set(batch_functions("chain"))
    rng = np.random.default_rng(7)
    q_act = np.array([2.0, 1.0]) + rng.uniform(-0.1, 0.1, (41, 2))
    qd_act, tau_act = rng.normal(size=(41, 2)), rng.normal(size=(41, 2))
    x = five_bar.state(q_act, qd_act)
    q, qd = x[:, :five_bar.tree_dof], x[:, five_bar.tree_dof:]
    for method, args in [("solve_positions", (q_act,)), ("state", (q_act, qd_act)), ("loop_residual", (q,)),
                         ("loop_jacobian", (q,)), ("loop_acceleration_bias", (q, qd)), ("velocity_map", (q,)),
                         ("constrained_dynamics", (q, qd, tau_act)), ("mass_matrix", (q_act,)),
                         ("forward_dynamics", (q_act, qd_act, tau_act)), ("inverse_dynamics", (q_act, qd_act, tau_act)),
                         ("gravity_torque", (q_act,)), ("coriolis", (q_act, qd_act)), ("kinetic_energy", (q_act, qd_act)),
                         ("potential_energy", (q_act,)), ("energy", (x,)), ("loop_error", (x,))]:
        f = getattr(five_bar, method)
        assert_same_bits(f(*args, threads=3), f(*args, threads=1), method)


def test_elastic_methods_take_threads(elastic):
    rng = np.random.default_rng(8)
    x, tau = rng.uniform(-1.0, 1.0, (23, 4 * elastic.dof)), rng.uniform(-1.0, 1.0, (23, elastic.dof))
    for method, args in [("dynamics", (x, tau)), ("energy", (x,)), ("linearize", (x, tau))]:
        f = getattr(elastic, method)
        assert_same_bits(f(*args, threads=2), f(*args), method)


def test_empty_batches(robot):
    Q = np.zeros((0, robot.dof))
    for n in THREADS:
        assert robot.inverse_dynamics(Q, Q, Q, threads=n).shape == (0, robot.dof)
        assert robot.mass_matrix(Q, threads=n).shape == (0, robot.dof, robot.dof)


def test_settings():
    assert rd.get_num_threads() == 1
    rd.set_num_threads(4)
    assert rd.get_num_threads() == 4
    for bad in (0, -2):
        with pytest.raises(ValueError, match=f"positive number of threads, got {bad}"):
            rd.set_num_threads(bad)
        with pytest.raises(ValueError, match=f"threads must be a positive number of threads, got {bad}"):
            with rd.threads(bad):
                pass
    with pytest.raises(ValueError, match="threads must be a positive number of threads, got 0"):
        rd.models.planar_2r().inverse_dynamics(np.zeros((3, 2)), np.zeros((3, 2)), np.zeros((3, 2)), threads=0)
    assert rd.get_num_threads() == 4


def test_thread_setting_nests_and_stays_in_its_python_thread():
    """robodyn.threads(n) overrides the default in its own Python thread only, and restores on exit."""
    seen = {}
    with rd.threads(3):
        assert _core.set_batch_threads(3) == 3
        with rd.threads(2):
            assert _core.set_batch_threads(2) == 2
            other = threading.Thread(target=lambda: seen.update(other=_core.set_batch_threads(None)))
            other.start()
            other.join()
        assert _core.set_batch_threads(3) == 3
        with rd.threads(None):
            assert _core.set_batch_threads(3) == 3
    assert _core.set_batch_threads(None) is None
    assert seen["other"] is None  # the other Python thread had no setting of its own


def two_branches():
    """Two branches of a revolute joint carrying a prismatic joint with a point mass: joint X1's
    articulated inertia is m q_X2^2, zero (ABA raises, naming the joint) when q_X2 = 0. ABA reaches
    b1 before a1."""
    robot = rd.Robot()
    for branch in ("a", "b"):
        robot.add_body(f"{branch}1", "base", joint="revolute", axis=(0, 0, 1))
        robot.add_body(f"{branch}2", f"{branch}1", joint="prismatic", axis=(1, 0, 0), mass=1.0)
    return robot


@pytest.mark.parametrize("failing, joint", [({10: 3, 90: 1}, "b1_joint"), ({10: 1, 90: 3}, "a1_joint"),
                                            ({95: 1}, "a1_joint"), ({40: 1, 60: 3, 61: 1}, "a1_joint")])
def test_worker_errors_raise_the_first_failing_sample(failing, joint):
    """The error of the first failing sample, whichever thread ran it (sample 95 lies in a worker's
    chunk for every thread count above one), as with one thread."""
    robot = two_branches()
    Q = np.random.default_rng(5).uniform(0.5, 1.0, (100, 4))
    for sample, coordinate in failing.items():
        Q[sample, coordinate] = 0.0
    for n in (1, 2, 3, 4, 7):
        with pytest.raises(ValueError, match=f"articulated inertia of joint '{joint}' is not positive"):
            robot.forward_dynamics(Q, Q, Q, method="aba", threads=n)
    Q_regular = np.delete(Q, list(failing), axis=0)
    assert robot.forward_dynamics(Q_regular, Q_regular, Q_regular, method="aba", threads=3).shape == Q_regular.shape
