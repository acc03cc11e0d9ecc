"""Inverse dynamics of a long trajectory on a Dask cluster: dask.array.map_blocks over (T, N) chunks.

A Robot pickles (its model travels, the workspace is rebuilt where it lands), so a batch can be
cut into row chunks and mapped over any Dask scheduler: the threads of one process, a local
cluster of worker processes (below), or an existing cluster's Client. Each chunk is one C++ batch
call, which can itself run in several threads (threads=). The result equals the single-process
batch bit for bit: every sample is computed alone, whatever the chunking.

    pip install ".[dask]"
    python examples/python/dask_batch.py [--samples 200000] [--chunk 25000] [--workers 2]
"""

import argparse
import time

import dask.array as da
import numpy as np

import robodyn as rd


def inverse_dynamics(robot, Q, QD, QDD, chunk, threads=None):
    """tau (T, N) of robot.inverse_dynamics as a lazy Dask array: chunks of `chunk` samples, one
    C++ batch call each (in `threads` threads); compute() it on any scheduler."""
    blocks = [da.from_array(X, chunks=(chunk, X.shape[1])) for X in (Q, QD, QDD)]
    return da.map_blocks(lambda q, qd, qdd: robot.inverse_dynamics(q, qd, qdd, threads=threads), *blocks,
                         dtype=float, meta=np.empty((0, robot.dof)))


def trajectory(robot, T, seed=0):
    """A smooth trajectory of T samples: q, qd, qdd of sums of sines through the joint range."""
    t = np.linspace(0.0, 10.0, T)[:, None]
    rng = np.random.default_rng(seed)
    amplitude, omega, phase = (rng.uniform(lo, hi, robot.dof) for lo, hi in ((0.2, 1.0), (0.5, 2.0), (0.0, 6.3)))
    q = amplitude * np.sin(omega * t + phase)
    return q, amplitude * omega * np.cos(omega * t + phase), -amplitude * omega**2 * np.sin(omega * t + phase)


def main():
    from dask.distributed import Client, LocalCluster

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=200_000)
    parser.add_argument("--chunk", type=int, default=25_000)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()

    robot = rd.models.puma560()
    Q, QD, QDD = trajectory(robot, args.samples)
    start = time.perf_counter()
    expected = robot.inverse_dynamics(Q, QD, QDD)
    local_s = time.perf_counter() - start
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True) as cluster, Client(cluster):
        lazy = inverse_dynamics(robot, Q, QD, QDD, args.chunk)
        start = time.perf_counter()
        tau = lazy.compute()
        cluster_s = time.perf_counter() - start
    print(f"{args.samples} samples of {robot.name} ({robot.dof} dof) in chunks of {args.chunk}")
    print(f"  one process, one call  {local_s * 1e3:8.1f} ms")
    print(f"  local Dask cluster     {cluster_s * 1e3:8.1f} ms  ({args.workers} worker processes, data sent to them)")
    print(f"  same result: {np.array_equal(tau, expected)}")


if __name__ == "__main__":
    main()
