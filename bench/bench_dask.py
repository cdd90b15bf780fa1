"""A Dask LocalCluster (2 single-threaded worker processes) against local OpenMP
on 2 threads: the same 64-candidate generations of the paper scenario.

    python bench/bench_dask.py [--generations 6] [--chunks 4,8,16,32]

Prints, per chunk size, the wall time a generation on the cluster, its
overhead over local OpenMP and the throughput ratio (local / cluster; 1 is
parity); then the per-task overhead (empty chunks through the scheduler and
back), from which the size a simulation must have for a 100-worker cluster
to pay follows. Each configuration alternates with the local run in the same
process, so the machine's load affects both alike.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import swarmc
from swarmc import executors


def generations(sc, count, size=64, seed=1):
    """`count` batches of `size` candidates, uniform within the scenario's bounds."""
    problem = swarmc.Optimizer(sc)
    rng = np.random.default_rng(seed)
    return problem, [rng.uniform(problem.lower, problem.upper, (size, len(problem.names))) for _ in range(count)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--generations", type=int, default=6)
    ap.add_argument("--chunks", default="4,8,16,32")
    ap.add_argument("--tasks", type=int, default=400, help="empty tasks for the per-task overhead")
    args = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    sc = swarmc.Scenario.paper()
    opt, batches = generations(sc, args.generations)
    toml = sc.to_toml()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        pool = executors.Pool(client)
        # Warm-up: every worker imports swarmc and builds the problem once.
        executors.evaluate(pool, toml, opt.names, batches[0][:8], chunk_size=1, options={})
        print(f"paper scenario, {len(batches)} generations of {len(batches[0])} candidates; "
              "local: OpenMP 2 threads; cluster: 2 worker processes x 1 thread")
        print(f"{'chunk':>6} {'local s/gen':>12} {'cluster s/gen':>14} {'overhead s/gen':>15} {'throughput':>11}")
        for size in map(int, args.chunks.split(",")):
            local = cluster_time = 0.0
            for X in batches:  # alternate, so that load changes hit both
                t = time.perf_counter()
                f_local, _, _ = opt.evaluate(X, threads=2)
                local += time.perf_counter() - t
                t = time.perf_counter()
                f_dask, _, _ = executors.evaluate(pool, toml, opt.names, X, chunk_size=size, options={"threads": 1})
                cluster_time += time.perf_counter() - t
                assert np.array_equal(f_local, f_dask, equal_nan=True)
            n = len(batches)
            print(f"{size:>6} {local / n:>12.4f} {cluster_time / n:>14.4f} {(cluster_time - local) / n:>15.4f} "
                  f"{local / cluster_time:>11.2f}")
        empty = [executors.Chunk("evaluate", toml, tuple(opt.names), np.empty((0, len(opt.names))))] * args.tasks
        t = time.perf_counter()
        pool.run(empty)
        per_task = (time.perf_counter() - t) / args.tasks
        t = time.perf_counter()
        for chunk in empty[:50]:
            pool.run([chunk])
        round_trip = (time.perf_counter() - t) / 50
        one = time.perf_counter()
        opt.evaluate(batches[0][:16], threads=1)
        sim = (time.perf_counter() - one) / 16
    print(f"per task: {per_task * 1e3:.2f} ms when {args.tasks} are in flight, {round_trip * 1e3:.2f} ms round trip "
          f"alone; one paper simulation {sim * 1e3:.2f} ms")
    print(f"a 100-worker cluster stays busy when a task runs at least 100 x {per_task * 1e3:.2f} ms = "
          f"{100 * per_task:.2f} s, i.e. about {100 * per_task / sim:.0f} paper simulations a chunk")


if __name__ == "__main__":
    main()
