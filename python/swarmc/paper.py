"""The main job: the paper scenario end to end.

    python -m swarmc.paper [--out DIR] [--seed N] [--threads N] [--seeds K]

Simulates the paper's initial parameter set, optimises it with the paper's
GA (``paper-ga``) and with swarmc's real-coded GA (``ga``), re-simulates
both optima, prints a table (fuel before and after, the cut, generations,
simulations, constraint margins, wall time) and writes the figures. Then the
paper's GA over seeds 1..K (default 10): the median run against the paper's
(71 generations, about half the fuel; docs/model.md#model-optimisation).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time

from . import _core, plot
from .optimize import optimize, optimize_many
from .progress import log_unless_terminal
from .scenario import Scenario
from .simulation import simulate


def _margin(value: float, bound: float, upper: bool = False) -> str:
    if math.isinf(value):
        return "inf"
    return f"{(bound - value) if upper else (value - bound):+.3f}"


def _paper_ga_over_seeds(sc: Scenario, k: int, threads) -> list[dict]:
    """paper-ga on seeds 1..k; prints the median run beside the paper's."""
    if k < 1:
        return []
    t0 = time.perf_counter()
    # Side by side: each run is its own, bit for bit, and the small generations fill the threads.
    runs = optimize_many(sc, "paper-ga", seeds=list(range(1, k + 1)), threads=threads, progress=False)
    rows = [{"seed": seed, "ngen": r.ngen, "nfev": r.nfev, "cut": r.cut, "feasible": r.feasible,
             "converged": r.converged} for seed, r in zip(range(1, k + 1), runs)]
    print(f"\npaper-ga over seeds 1-{k} ({time.perf_counter() - t0:.1f} s): median "
          f"{statistics.median(r['ngen'] for r in rows):g} generations, "
          f"{statistics.median(r['nfev'] for r in rows):g} simulations, "
          f"median cut {statistics.median(r['cut'] for r in rows):.1%} "
          f"(range {min(r['cut'] for r in rows):.1%} to {max(r['cut'] for r in rows):.1%}), "
          f"{sum(r['feasible'] for r in rows)}/{k} feasible, {sum(r['converged'] for r in rows)}/{k} equally fit; "
          "the paper: 71 generations, about half the fuel")
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m swarmc.paper", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/paper", help="folder for the figures and results (default: out/paper)")
    ap.add_argument("--seed", type=int, default=None, help="optimiser seed (default: the scenario's)")
    ap.add_argument("--threads", type=int, default=None, help="OpenMP threads (default: OMP_NUM_THREADS)")
    ap.add_argument("--seeds", type=int, default=10, help="paper-ga over seeds 1..K against the paper (0: skip)")
    args = ap.parse_args(argv)
    log_unless_terminal()  # progress lines where no bar can show

    sc = Scenario.paper()
    print(sc)
    c = sc.constraints
    t0 = time.perf_counter()
    initial = simulate(sc)
    rows = [("initial set", initial, None, time.perf_counter() - t0)]
    runs = {}
    for method in ("paper-ga", "ga"):
        t0 = time.perf_counter()
        res = optimize(sc, method, seed=args.seed, threads=args.threads)
        wall = time.perf_counter() - t0
        # The optimum re-simulated with the scenario's outputs: its fuel is the one reported.
        if res.result is None or res.result.total_fuel != res.fun:
            print(f"error: {method}'s re-simulated fuel differs from the reported one", file=sys.stderr)
            return 1
        runs[method] = res
        rows.append((method, res.result, res, wall))

    header = ("", "fuel [J]", "cut", "gens", "sims", "sep margin", "clear margin", "form margin", "feasible", "wall")
    table = [header]
    for name, r, opt, wall in rows:
        table.append((
            name,
            f"{r.total_fuel:.6g}",
            "" if opt is None else f"{opt.cut:.1%}",
            "" if opt is None else str(opt.ngen),
            "1" if opt is None else str(opt.nfev),
            _margin(r.min_separation, c["min_separation"]),
            _margin(r.min_clearance, c["min_clearance"]),
            _margin(r.formation_error, c["formation_tolerance"], upper=True),
            str(r.feasible),
            f"{wall:.2f} s",
        ))
    widths = [max(len(row[k]) for row in table) for k in range(len(header))]
    print()
    for row in table:
        print("  ".join(cell.ljust(w) if k == 0 else cell.rjust(w) for k, (cell, w) in enumerate(zip(row, widths))))
    print("\nmargins: min separation - bound, min clearance - bound, tolerance - formation error (metres; >= 0 holds)")
    for method, res in runs.items():
        print(f"{method}: {res.message}; x = " + ", ".join(f"{k}={v:.6g}" for k, v in res.x.items()))
    seeds = _paper_ga_over_seeds(sc, args.seeds, args.threads)

    os.makedirs(args.out, exist_ok=True)
    ga = runs["ga"]
    figures = {
        "trajectories_before.png": plot.trajectories(initial),
        "trajectories_after.png": plot.trajectories(ga.result),
        "top_view.png": plot.top_view(initial),
        "side_view.png": plot.side_view(initial),
        "fuel_hungriest.png": plot.fuel(initial),
        "convergence.png": plot.convergence(runs["paper-ga"], ga),
        "before_after_paper_ga.png": plot.comparison(runs["paper-ga"]),
        "before_after_ga.png": plot.comparison(ga),
    }
    for name, fig in figures.items():
        plot.save(fig, os.path.join(args.out, name))  # 300-dpi PNG and a vector PDF beside it
    results = {m: r.to_dict() for m, r in runs.items()} | {"paper_ga_over_seeds": seeds}
    _core.write_file(os.path.join(args.out, "results.json"), json.dumps(results, indent=1).encode())
    print(f"figures and results.json written to {args.out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
