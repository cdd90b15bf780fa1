"""The benchmark suite: one table, every row a ratio measured in this run.

    python3 bench/suite.py [--quick]

1. One simulation, swarmc against the numpy + scipy baseline (bench/numpy_baseline.py,
   RK45, same tolerances rtol 1e-6 / atol 1e-8), at several swarm sizes.
2. One thread against two: a generation of 16 paper-scenario candidates, and
   one large simulation (Scenario.scaled(3000) to 8 s, scaled(10000) to 5 s).
3. Optimisers at equal simulation budgets (355, the paper's, and 2,000) on
   the paper scenario, seeds 1-5: swarmc's paper-ga and ga against pygmo's
   sga, de and cmaes (death-penalty constraint handling, pygmo.unconstrain)
   and scipy.optimize.differential_evolution (deferred updating, the
   population evaluated in one batch, the violation as a penalty). Every
   method draws its simulations from the same counting evaluator, so "sims
   to 50 %" counts simulations the same way for all.

--quick: sizes 20 and 100, seeds 1-2, budget 355 only.
"""

import argparse
import os
import statistics
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import swarmc  # noqa: E402
from bench_optimize import generation_times  # noqa: E402
from bench_simulate import best_of  # noqa: E402
from numpy_baseline import simulate_numpy  # noqa: E402


def simulation_rows(sizes):
    print("\n1. one simulation to t_f = 60 s, rtol 1e-6, atol 1e-8, 61 outputs (best of runs)")
    print(f"{'n':>6}{'numpy+scipy s':>15}{'swarmc s':>10}{'speed-up':>10}{'fuel rel. diff':>16}")
    for n in sizes:
        sc = swarmc.Scenario.scaled(n).replace(simulation={"outputs": 61, "t_final": 60.0})
        t_np, (w_np, _) = best_of(lambda: simulate_numpy(sc, 1e-6, 1e-8, t_eval=sc.output_times), 1 if n > 50 else 3)
        t_sw, r = best_of(lambda: swarmc.simulate(sc, rtol=1e-6, atol=1e-8), 5)
        print(f"{n:>6}{t_np:>15.3f}{t_sw:>10.4f}{t_np / t_sw:>9.1f}x{abs(r.total_fuel - w_np) / w_np:>16.1e}",
              flush=True)


def thread_rows():
    print("\n2. one thread against two (alternating; the fastest of the repeats, and the median)")
    times = generation_times(15)
    m1, m2 = min(times[1]), min(times[2])
    t1, t2 = statistics.median(times[1]), statistics.median(times[2])
    print(f"  a generation of 16 candidates:      1 thread {m1:.3f} s, 2 threads {m2:.3f} s: {m1 / m2:.2f}x"
          f" (medians {t1:.3f} / {t2:.3f} s: {t1 / t2:.2f}x)")
    # A single large simulation: OMP_NUM_THREADS decides, so each count in its own process.
    for n, t_final in ((3000, 8.0), (10000, 5.0)):
        code = (f"import swarmc,time; sc=swarmc.Scenario.scaled({n}).replace(simulation={{'t_final': {t_final}}});"
                "t=time.perf_counter(); r=swarmc.simulate(sc, outputs=2); print(time.perf_counter()-t, r.total_fuel)")
        res = {}
        for th in (1, 2, 1, 2, 1, 2):
            out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                                 env={**os.environ, "OMP_NUM_THREADS": str(th)}).stdout.split()
            res.setdefault(th, []).append((float(out[0]), out[1]))
        s1, s2 = min(t for t, _ in res[1]), min(t for t, _ in res[2])
        same = res[1][0][1] == res[2][0][1]
        label = f"one simulation, {n} craft, {t_final:g} s:"
        print(f"  {label:<36}1 thread {s1:.2f} s, 2 threads {s2:.2f} s: {s1 / s2:.2f}x"
              f" (same total fuel to the last digit: {same})")


class Counter:
    """Every method's simulations go through here: (fuel, violation) in order."""

    def __init__(self, scenario, budget):
        self.opt = swarmc.Optimizer(scenario, "ga", seed=1)
        self.budget = budget
        self.f, self.v = [], []

    def batch(self, X, threads=None):
        X = np.atleast_2d(X)
        room = self.budget - len(self.f)
        if room <= 0:
            return np.full(len(X), np.inf), np.full(len(X), np.inf)
        f, v, _ = self.opt.evaluate(X[:room], threads=threads)
        self.f += f.tolist()
        self.v += v.tolist()
        pad = len(X) - len(f)
        return np.concatenate([f, np.full(pad, np.inf)]), np.concatenate([v, np.full(pad, np.inf)])

    def best(self):
        feas = [f for f, v in zip(self.f, self.v) if v == 0]
        return min(feas) if feas else float("inf")

    def to_cut(self, f0, cut):
        best = float("inf")
        for k, (f, v) in enumerate(zip(self.f, self.v)):
            if v == 0:
                best = min(best, f)
            if best <= (1 - cut) * f0:
                return k + 1
        return None


class PygmoUDP:
    def __init__(self, counter):
        self.c = counter

    def __deepcopy__(self, memo):  # pygmo copies its problem: keep counting in the same place
        return self

    def fitness(self, x):
        f, v = self.c.batch(x, threads=1)
        return [f[0], v[0]]

    def get_bounds(self):
        return (list(self.c.opt.lower), list(self.c.opt.upper))

    def get_nic(self):
        return 1


def run_method(name, sc, seed, budget):
    import pygmo as pg
    from scipy.optimize import differential_evolution

    c = Counter(sc, budget)
    t0 = time.perf_counter()
    if name in ("paper-ga", "ga"):
        opt = swarmc.Optimizer(sc, name, seed=seed, max_evaluations=budget)
        while not opt.done:
            X = opt.ask()
            if len(X) == 0:
                break
            f, v = c.batch(X)
            opt.tell(f, v)
    elif name.startswith("pygmo"):
        kind = name.split()[1]
        pop_size = 20
        gens = max(1, (budget - pop_size) // pop_size)
        prob = pg.problem(pg.unconstrain(PygmoUDP(c), method="death penalty"))
        algo = {"sga": lambda: pg.sga(gen=gens, seed=seed),
                "de": lambda: pg.de(gen=gens, seed=seed),
                "cmaes": lambda: pg.cmaes(gen=gens, force_bounds=True, seed=seed)}[kind]()
        pop = pg.population(prob, size=pop_size, seed=seed)
        pg.algorithm(algo).evolve(pop)
    else:  # scipy differential_evolution, the population in one batch
        dim = len(c.opt.names)
        popsize = 3  # x dim = 21 a generation

        def penalised(xT):
            f, v = c.batch(np.asarray(xT).T)
            return np.where(v == 0, f, 1e6 + v)

        differential_evolution(penalised, list(zip(c.opt.lower, c.opt.upper)), popsize=popsize, seed=seed,
                               maxiter=max(1, budget // (popsize * dim) - 1), polish=False, tol=0,
                               updating="deferred", vectorized=True)
    return c, time.perf_counter() - t0


def optimiser_rows(seeds, budgets):
    sc = swarmc.Scenario.paper()
    f0 = swarmc.simulate(sc).total_fuel
    methods = ["paper-ga", "ga", "pygmo sga", "pygmo de", "pygmo cmaes", "scipy de"]
    print(f"\n3. optimisers on the paper scenario (initial fuel {f0:.4f} J), seeds {seeds}")
    print(f"{'budget':>7} {'method':<12}{'best fuel':>10}{'cut':>7}{'vs ga':>7}{'sims':>7}{'to 50%':>14}"
          f"{'wall s':>8}{'wall vs ga':>11}   (medians over seeds; to 50%: median sims, runs that got there)")
    for budget in budgets:
        stats = {}
        for m in methods:
            rows = [run_method(m, sc, s, budget) for s in seeds]
            best = statistics.median(c.best() for c, _ in rows)
            reached = [c.to_cut(f0, 0.5) for c, _ in rows]
            got = [r for r in reached if r is not None]
            stats[m] = (best, statistics.median(len(c.f) for c, _ in rows),
                        f"{statistics.median(got):.0f} ({len(got)}/{len(rows)})" if got else f"- (0/{len(rows)})",
                        statistics.median(w for _, w in rows))
        ga_best, _, _, ga_wall = stats["ga"]
        for m in methods:
            best, sims, to50, wall = stats[m]
            print(f"{budget:>7} {m:<12}{best:>10.4f}{1 - best / f0:>7.1%}{best / ga_best:>6.2f}x{sims:>7.0f}"
                  f"{to50:>14}{wall:>8.2f}{wall / ga_wall:>10.2f}x", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    print(f"swarmc {swarmc.__version__}, {os.cpu_count()} cores")
    simulation_rows([20, 100] if args.quick else [20, 100, 300, 1000])
    thread_rows()
    optimiser_rows([1, 2] if args.quick else [1, 2, 3, 4, 5], [355] if args.quick else [355, 2000])


if __name__ == "__main__":
    sys.exit(main())
