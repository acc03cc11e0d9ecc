"""Dask (the [dask] extra): examples/python/dask_batch.py maps inverse dynamics over the row
chunks of a (T, N) trajectory with dask.array.map_blocks; on a local cluster of worker processes
(the robot pickled to them) and on the threaded scheduler it equals the single-process batch."""

import importlib.util
import os
from pathlib import Path

import numpy as np
import pytest
from dask.distributed import Client, LocalCluster

import robodyn as rd

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "python" / "dask_batch.py"


@pytest.fixture(scope="module")
def example():
    spec = importlib.util.spec_from_file_location("dask_batch", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def client():
    """Two worker processes on this machine."""
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            yield client


def robots(panda_urdf, panda_fingers):
    puma = rd.models.puma560()
    puma.set_motors(rotor_inertia=2e-4, gear_ratio=[60, 100, 50, 70, 70, 40])
    puma.set_friction(viscous=0.5, coulomb=1.0, breakaway=1.4, stribeck_velocity=0.02)
    return [puma, rd.Robot.from_urdf(panda_urdf, locked_joints=panda_fingers), rd.models.parallelogram()]


def test_workers_are_other_processes(client):
    pids = set(client.run(os.getpid).values())
    assert len(pids) == 2 and os.getpid() not in pids


def test_map_blocks_on_a_local_cluster_matches_one_process(example, client, panda_urdf, panda_fingers):
    for robot in robots(panda_urdf, panda_fingers):
        Q, QD, QDD = example.trajectory(robot, 10_007, seed=robot.dof)
        expected = robot.inverse_dynamics(Q, QD, QDD)
        lazy = example.inverse_dynamics(robot, Q, QD, QDD, chunk=1_500)  # 7 chunks, the last one short
        assert lazy.numblocks == (7, 1)
        assert np.array_equal(lazy.compute(), expected), robot.name
        assert np.array_equal(example.inverse_dynamics(robot, Q, QD, QDD, 4_000, threads=2).compute(), expected)


def test_map_blocks_on_threads_matches_one_process(example, panda_urdf, panda_fingers):
    robot = robots(panda_urdf, panda_fingers)[0]
    Q, QD, QDD = example.trajectory(robot, 3_001)
    lazy = example.inverse_dynamics(robot, Q, QD, QDD, chunk=1_000)
    assert np.array_equal(lazy.compute(scheduler="threads"), robot.inverse_dynamics(Q, QD, QDD))
