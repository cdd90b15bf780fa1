"""hybrid against ga and scipy's differential evolution on the paper scenario.

    python3 bench/bench_hybrid.py [--seeds 1 2 3 4 5] [--budget 2000] [--local-runs N] [--local-parallel N]
        [--ga-fraction F] [--de-popsize 4] [--de-strategy best1bin] [--de-init sobol] [--de-recombination 0.7]
        [--methods hybrid ga scipy-de] [--out bench_hybrid.png]

Each seed runs the three in turn, in the same process, with the same
simulation budget: swarmc's ``hybrid`` and ``ga`` through ``optimize()``
(a sensitivity run counts as one simulation), and
``scipy.optimize.differential_evolution`` on ``swarmc.Optimizer.evaluate``
(the OpenMP evaluator, whole generations at once) with the violation as a
penalty (fuel + 1e3 violation; its best feasible point is what counts).
Prints the final fuel, feasibility, simulations and wall time per run, and
saves the convergence plot (best feasible fuel against simulations and
against seconds, every run) to --out.
"""

import argparse
import math
import os
import statistics
import time

import numpy as np

import swarmc

PENALTY = 1e3
# The DE setting kept (BENCHMARKS.md#bench-hybrid): few members (28 for 7 parameters), many
# generations (70 in 2,000 simulations), greedy mutation about the best.
DE_POPSIZE, DE_STRATEGY, DE_INIT, DE_RECOMBINATION = 4, "best1bin", "sobol", 0.7


def swarmc_run(sc, method, seed, budget, **options):
    """(final fuel, feasible, simulations, wall s, curve [(sims, s, best feasible fuel)])."""
    t0 = time.perf_counter()
    res = swarmc.optimize(sc, method, seed=seed, progress=False, max_evaluations=budget, **options)
    wall = time.perf_counter() - t0
    curve, elapsed = [], 0.0
    for h in res.history:
        elapsed += h["seconds"]
        curve.append((h["evaluations"], elapsed, h["best"] if h["best_violation"] == 0 else math.nan))
    return res.fun, res.feasible, res.nfev, wall, curve, res.message


def scipy_de(sc, seed, budget, popsize=DE_POPSIZE, strategy=DE_STRATEGY, init=DE_INIT, recombination=DE_RECOMBINATION):
    """differential_evolution with popsize x n members and as many generations as the
    budget holds (members x (maxiter + 1) simulations at most); no polish (it would
    simulate outside the count)."""
    import warnings

    from scipy.optimize import differential_evolution

    opt = swarmc.Optimizer(sc, "ga", seed=seed)
    n = len(opt.names)
    members = popsize * n
    state = {"sims": 0, "best": math.inf, "curve": [], "t0": time.perf_counter()}

    def objective(X):  # vectorized: X is (n, S)
        f, v, _ = opt.evaluate(X.T)
        state["sims"] += X.shape[1]
        ok = (v == 0) & np.isfinite(f)
        if ok.any():
            state["best"] = min(state["best"], float(f[ok].min()))
        state["curve"].append((state["sims"], time.perf_counter() - state["t0"], state["best"]))
        return np.where(np.isfinite(f) & np.isfinite(v), f + PENALTY * v, 1e12)

    if init == "sobol":  # exactly `members` Sobol' points: scipy's own rounds them up to a power of 2
        from scipy.stats import qmc

        with warnings.catch_warnings():  # off a power of 2: scipy's balance warning
            warnings.simplefilter("ignore", UserWarning)
            unit = qmc.Sobol(d=n, scramble=True, rng=np.random.default_rng(seed)).random(members)
        init = qmc.scale(unit, opt.lower, opt.upper)
    t0 = time.perf_counter()
    differential_evolution(objective, list(zip(opt.lower, opt.upper)), popsize=popsize, maxiter=budget // members - 1,
                           strategy=strategy, recombination=recombination, seed=seed, polish=False, vectorized=True, updating="deferred", tol=0,
                           init=init)
    wall = time.perf_counter() - t0
    assert state["sims"] <= budget, state["sims"]
    return state["best"], math.isfinite(state["best"]), state["sims"], wall, state["curve"], "maxiter"


def plot(curves, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    colours = {"hybrid": "tab:red", "ga": "tab:blue", "scipy-de": "tab:green"}
    for (method, seed), curve in curves.items():
        sims, secs, best = (np.array(c, dtype=float) for c in zip(*curve))
        label = method if seed == min(s for m, s in curves if m == method) else None
        axes[0].plot(sims, best, color=colours[method], alpha=0.7, label=label)
        axes[1].plot(secs, best, color=colours[method], alpha=0.7, label=label)
    for ax, xlabel in zip(axes, ("simulations", "wall time [s]")):
        ax.set_xlabel(xlabel)
        ax.set_ylabel("best feasible total fuel [J]")
        ax.set_ylim(11.2, 12.0)
        ax.grid(alpha=0.3)
        ax.legend()
    axes[1].set_xscale("log")
    fig.suptitle("paper scenario: hybrid, ga, scipy differential evolution (one line a seed)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--budget", type=int, default=2000)
    ap.add_argument("--local-runs", type=int, default=None, help="hybrid's local_runs (default: the method's)")
    ap.add_argument("--ga-fraction", type=float, default=None, help="hybrid's ga_fraction (default: the method's)")
    ap.add_argument("--local-parallel", type=int, default=None, help="hybrid's local_parallel")
    ap.add_argument("--de-popsize", type=int, default=DE_POPSIZE)
    ap.add_argument("--de-strategy", default=DE_STRATEGY)
    ap.add_argument("--de-init", default=DE_INIT)
    ap.add_argument("--de-recombination", type=float, default=DE_RECOMBINATION)
    ap.add_argument("--methods", nargs="+", default=["hybrid", "ga", "scipy-de"], help="which to run")
    ap.add_argument("--out", default="bench_hybrid.png")
    args = ap.parse_args()
    sc = swarmc.Scenario.paper()
    print(f"paper scenario, budget {args.budget} simulations, {os.cpu_count()} cores, "
          f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', '(unset)')}")
    print(f"{'method':<10}{'seed':>5}{'fuel':>11}{'feasible':>9}{'sims':>6}{'wall s':>9}  stop")
    hybrid_options = {k: v for k, v in (("local_runs", args.local_runs), ("ga_fraction", args.ga_fraction),
                                        ("local_parallel", args.local_parallel)) if v is not None}
    results, curves = {}, {}
    for seed in args.seeds:
        runs = {
            "hybrid": lambda: swarmc_run(sc, "hybrid", seed, args.budget, **hybrid_options),
            "ga": lambda: swarmc_run(sc, "ga", seed, args.budget),
            "scipy-de": lambda: scipy_de(sc, seed, args.budget, args.de_popsize, args.de_strategy, args.de_init,
                                         args.de_recombination),
        }
        for method in args.methods:
            go = runs[method]
            fuel, feasible, sims, wall, curve, why = go()
            results.setdefault(method, []).append((fuel, wall))
            curves[(method, seed)] = curve
            print(f"{method:<10}{seed:>5}{fuel:>11.6f}{str(feasible):>9}{sims:>6}{wall:>9.1f}  {why}", flush=True)
    print()
    for method, rs in results.items():
        fuels, walls = zip(*rs)
        ratio = ""
        if "ga" in results:  # the machine is shared: wall time as a ratio to ga's in the same run, seed by seed
            ratios = [w / g for (_, w), (_, g) in zip(rs, results["ga"])]
            ratio = f", wall / ga's {statistics.median(ratios):.2f} (max {max(ratios):.2f})"
        print(f"{method:<10} fuel median {statistics.median(fuels):.6f} (worst {max(fuels):.6f}), "
              f"median wall {statistics.median(walls):.1f} s{ratio}")
    plot(curves, args.out)
    print(f"convergence plot: {args.out}")


if __name__ == "__main__":
    main()
