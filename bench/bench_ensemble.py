"""Ensemble throughput: ensemble(samples=S) on 1 and 2 OpenMP threads against
S sequential simulate() calls of the same samples, and against the same calls
split over 2 independent processes, in the same run.

    python3 bench/bench_ensemble.py [--samples 256] [--rounds 3]

The paper scenario with the stochastic paper's dispersions (launch 0.02 m, obstacle
positions 0.5 m, obstacle velocities 0.02 m/s). The sequential baseline
simulates the pre-built sample scenarios with two output samples (the
least simulate() takes; output samples do not change the steps), so both do
the same integrations (asserted bit for bit). The rounds alternate the ways and
the medians are reported. Perfect 2-core scaling is a ratio of 2.0 for the
2-thread ensemble; the 2-process row is what this machine gives two busy cores
with nothing shared (on a host whose clock drops when both cores are busy it is
below 2.0, and it is the ceiling a threaded run can reach). The CPU column is
user+system seconds of all the work's threads and processes: with a steady
clock, a parallel run that adds no work keeps it equal to the 1-thread run's.
"""

import argparse
import multiprocessing
import os
import resource
import statistics
import time

import swarmc

DISPERSIONS = {"launch_position": 0.02, "obstacle_position": 0.5, "obstacle_velocity": 0.02}


def _cpu_seconds():
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _simulate_all(samples, start_event, queue):
    start_event.wait()
    queue.put([swarmc.simulate(s, outputs=2).total_fuel for s in samples])


def _two_processes(samples):
    """Wall time of the samples split in two halves over two fresh processes
    (timed from a shared start signal, so the imports are not counted)."""
    ctx = multiprocessing.get_context("fork")
    start, queue = ctx.Event(), ctx.Queue()
    half = len(samples) // 2
    procs = [ctx.Process(target=_simulate_all, args=(part, start, queue)) for part in (samples[:half], samples[half:])]
    for p in procs:
        p.start()
    time.sleep(0.5)
    t0 = time.perf_counter()
    start.set()
    parts = [queue.get(), queue.get()]
    wall = time.perf_counter() - t0
    for p in procs:
        p.join()
    return wall, sorted(f for part in parts for f in part)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=256)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    sc = swarmc.Scenario.paper().replace(uncertainty=dict(DISPERSIONS, samples=args.samples))
    first = swarmc.ensemble(sc, threads=1, progress=False)
    samples = [first.scenario(s) for s in range(args.samples)]
    names = ["sequential simulate()", "2 processes, half each", "ensemble, 1 thread", "ensemble, 2 threads"]
    times = {n: [] for n in names}
    cpu = {n: [] for n in names}
    for _ in range(args.rounds):
        c0, t0 = _cpu_seconds(), time.perf_counter()
        fuel = [swarmc.simulate(s, outputs=2).total_fuel for s in samples]
        times[names[0]].append(time.perf_counter() - t0)
        cpu[names[0]].append(_cpu_seconds() - c0)
        assert fuel == first.fuel.tolist()  # the same integrations, bit for bit
        c0 = _cpu_seconds()
        wall, fuel = _two_processes(samples)
        times[names[1]].append(wall)
        cpu[names[1]].append(_cpu_seconds() - c0)
        assert fuel == sorted(first.fuel.tolist())
        for threads, name in ((1, names[2]), (2, names[3])):
            c0, t0 = _cpu_seconds(), time.perf_counter()
            swarmc.ensemble(sc, threads=threads, progress=False)
            times[name].append(time.perf_counter() - t0)
            cpu[name].append(_cpu_seconds() - c0)
    base = statistics.median(times[names[0]])
    print(f"{args.samples} samples of the dispersed paper scenario, {args.rounds} rounds, {os.cpu_count()} cores")
    print(f"{'':<24}{'median s':>10}{'CPU s':>8}{'sims/s':>10}{'ratio':>8}")
    for name in names:
        m = statistics.median(times[name])
        print(f"{name:<24}{m:>10.3f}{statistics.median(cpu[name]):>8.2f}{args.samples / m:>10.1f}{base / m:>8.2f}")


if __name__ == "__main__":
    main()
