"""Ensemble throughput: ensemble(samples=S) on 1 and 2 OpenMP threads against
S sequential simulate() calls of the same samples, in the same run.

    python3 bench/bench_ensemble.py [--samples 256] [--rounds 3]

The paper scenario with issue 13's dispersions (launch 0.02 m, obstacle
positions 0.5 m, obstacle velocities 0.02 m/s). The sequential baseline
simulates the pre-built sample scenarios with two output samples (the
least simulate() takes; output samples do not change the steps), so both do
the same integrations (asserted bit for bit); the rounds
alternate the three ways and the medians are reported. Perfect 2-core
scaling is a ratio of 2.0 for the 2-thread ensemble.
"""

import argparse
import os
import statistics
import time

import swarmc

DISPERSIONS = {"launch_position": 0.02, "obstacle_position": 0.5, "obstacle_velocity": 0.02}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=256)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    sc = swarmc.Scenario.paper().replace(uncertainty=dict(DISPERSIONS, samples=args.samples))
    first = swarmc.ensemble(sc, threads=1, progress=False)
    samples = [first.scenario(s) for s in range(args.samples)]
    times = {"sequential simulate()": [], "ensemble, 1 thread": [], "ensemble, 2 threads": []}
    for _ in range(args.rounds):
        t0 = time.perf_counter()
        fuel = [swarmc.simulate(s, outputs=2).total_fuel for s in samples]
        times["sequential simulate()"].append(time.perf_counter() - t0)
        assert fuel == first.fuel.tolist()  # the same integrations, bit for bit
        for threads in (1, 2):
            t0 = time.perf_counter()
            swarmc.ensemble(sc, threads=threads, progress=False)
            times[f"ensemble, {threads} thread{'s' if threads > 1 else ''}"].append(time.perf_counter() - t0)
    base = statistics.median(times["sequential simulate()"])
    print(f"{args.samples} samples of the dispersed paper scenario, {args.rounds} rounds, {os.cpu_count()} cores")
    print(f"{'':<24}{'median s':>10}{'sims/s':>10}{'ratio':>8}")
    for name, t in times.items():
        m = statistics.median(t)
        print(f"{name:<24}{m:>10.3f}{args.samples / m:>10.1f}{base / m:>8.2f}")


if __name__ == "__main__":
    main()
