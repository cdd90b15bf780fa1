"""The optimisers on the paper scenario, and the OpenMP speed-up of a generation.

    python3 bench/bench_optimize.py [--seeds 1 2 3 4 5] [--skip-ga]

For paper-ga and ga on seeds 1-5 (the scenario's default budget, 2,000
simulations): the cut of the initial set's total fuel, feasibility,
generations, simulations, the simulations needed to reach a 50 % and a 60 %
cut, and the wall time. Then one generation of 16 candidates evaluated on 1
and on 2 OpenMP threads, alternately, in the same run: the ratio is the
speed-up.
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np

import swarmc


def first_reaching(res, cut):
    """Simulations until the incumbent was feasible with at least this cut."""
    f0 = res.initial.total_fuel
    for h in res.history:
        if h["best_violation"] == 0 and h["best"] <= (1 - cut) * f0:
            return h["evaluations"]
    return None


def optimisers(seeds, methods):
    sc = swarmc.Scenario.paper()
    print(f"paper scenario, rtol {sc.simulation['rtol']:g}, budget {sc.optimizer['max_evaluations']} simulations, "
          f"{os.cpu_count()} cores, OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', '(unset)')}")
    print(f"{'method':<9}{'seed':>5}{'fuel':>10}{'cut':>7}{'feasible':>9}{'gens':>6}{'sims':>6}"
          f"{'to 50%':>8}{'to 60%':>8}{'wall s':>8}  stop")
    for method in methods:
        cuts, walls = [], []
        for seed in seeds:
            t0 = time.perf_counter()
            res = swarmc.optimize(sc, method, seed=seed, progress=False)
            wall = time.perf_counter() - t0
            cuts.append(res.cut)
            walls.append(wall)
            to50, to60 = first_reaching(res, 0.5), first_reaching(res, 0.6)
            print(f"{method:<9}{seed:>5}{res.fun:>10.5g}{res.cut:>7.1%}{str(res.feasible):>9}{res.ngen:>6}"
                  f"{res.nfev:>6}{to50 or '-':>8}{to60 or '-':>8}{wall:>8.2f}  {res.message}", flush=True)
        print(f"{method:<9}{'all':>5}{'':>10}{min(cuts):>7.1%} (worst){'':>1}  median wall {statistics.median(walls):.2f} s")


def generation_times(repeat):
    """Wall times of one generation (16 random paper-scenario candidates) on 1
    and 2 threads, alternating: {threads: [seconds per repeat]}."""
    sc = swarmc.Scenario.paper()
    opt = swarmc.Optimizer(sc, "ga", seed=1)
    rng = np.random.default_rng(0)
    X = opt.lower + rng.random((16, len(opt.names))) * (opt.upper - opt.lower)
    times = {1: [], 2: []}
    for _ in range(repeat):
        for threads in (1, 2):
            t0 = time.perf_counter()
            opt.evaluate(X, threads=threads)
            times[threads].append(time.perf_counter() - t0)
    return times


def openmp(repeat):
    times = generation_times(repeat)
    # The fastest of the repeats measures the code; the median also measures
    # the machine's other tenants, which slow a two-thread run the most.
    m1, m2 = min(times[1]), min(times[2])
    t1, t2 = statistics.median(times[1]), statistics.median(times[2])
    print(f"\none generation of 16 random candidates (paper scenario), {repeat} repeats:")
    print(f"  fastest: 1 thread {m1 * 1e3:.1f} ms, 2 threads {m2 * 1e3:.1f} ms: speed-up {m1 / m2:.2f}x")
    print(f"  median:  1 thread {t1 * 1e3:.1f} ms, 2 threads {t2 * 1e3:.1f} ms: speed-up {t1 / t2:.2f}x")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--skip-ga", action="store_true", help="paper-ga only (the ga runs take ~20 s each)")
    ap.add_argument("--repeat", type=int, default=15)
    args = ap.parse_args()
    optimisers(args.seeds, ["paper-ga"] if args.skip_ga else ["paper-ga", "ga"])
    openmp(args.repeat)


if __name__ == "__main__":
    sys.exit(main())
