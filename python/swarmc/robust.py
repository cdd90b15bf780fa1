"""The stochastic paper: the nominal and the robust optimum under dispersions.

    python -m swarmc.robust [--out DIR] [--samples S] [--budget N] [--threads N] [--quick]

The paper scenario with launch positions dispersed by 0.02 m per axis,
obstacle positions by 0.5 m and obstacle velocities by 0.02 m/s (MODEL.md
section 7). It optimises the nominal problem with ``ga`` (2,000
simulations, as ``python -m swarmc.paper``) and the robust one (``ga``, the
mean fuel over S training samples, chance 0.05, within N simulations),
validates the initial set and both optima on the same 500 independent
samples, prints the table (nominal fuel, out-of-sample mean and 90 %
quantile, P(violation) with its 95 % Wilson interval, simulations, wall
time), and writes results.json and the figures.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import Any, Mapping

from . import _core, plot
from .optimize import optimize
from .optimize_result import _json_safe
from .scenario import Scenario
from .simulation import simulate

__all__ = ["DISPERSIONS", "stochastic_paper", "out_of_sample"]

# The dispersions: sigma per axis [m], [m], [m/s].
DISPERSIONS = {"launch_position": 0.02, "obstacle_position": 0.5, "obstacle_velocity": 0.02}
VALIDATION_SAMPLES = 500
ALPHA = 0.9


def stochastic_paper(seed: int = 1) -> Scenario:
    """The paper scenario with the issue's dispersions (its ``[uncertainty]`` seed ``seed``)."""
    return Scenario.paper().replace(uncertainty={**DISPERSIONS, "seed": seed})


def out_of_sample(scenario: Scenario, params: Mapping[str, float] | None = None, *, samples: int,
                  seed: int | None = None, alpha: float = ALPHA, threads: int | None = None) -> dict:
    """The statistics of ``params`` on samples 0..samples-1 of the scenario's ``[uncertainty]``
    under ``seed`` (default: the validation seed of the table's, as a robust run validates):
    the keys of ``OptimizeResult.validation`` (mean, quantile and cvar at alpha, p_violation,
    p_violation_interval, by_constraint, the per-sample fuel and violation, ...)."""
    at = scenario.with_parameters(params or {})
    if seed is None:
        seed = _core.validation_seed(at.to_dict()["uncertainty"]["seed"])
    problem = _core.Problem(at._core)
    record = _core.sample_statistics(problem, problem.initial, samples, seed, alpha, threads)
    record["seed"] = seed
    return record


def _row(name: str, params: Mapping[str, float], validation: Mapping[str, Any], sims: int, wall: float) -> dict:
    nominal = simulate(Scenario.paper().with_parameters(params))
    return {"name": name, "x": dict(params), "nominal_fuel": nominal.total_fuel, "nominal_feasible": nominal.feasible,
            "mean": validation["mean"], "quantile_90": validation["quantile"],
            "p_violation": validation["p_violation"], "p_violation_interval": validation["p_violation_interval"],
            "simulations": sims, "seconds": wall, "validation": validation}


def _print_table(rows: list[dict], samples: int) -> None:
    header = ("", "nominal fuel [J]", f"mean [J] ({samples} samples)", "90 % quantile [J]",
              "P(violation) [95 % interval]", "simulations", "wall")
    table = [header]
    for r in rows:
        lo, hi = r["p_violation_interval"]
        table.append((r["name"], f"{r['nominal_fuel']:.4g}" + ("" if r["nominal_feasible"] else " (infeasible)"),
                      f"{r['mean']:.4g}", f"{r['quantile_90']:.4g}", f"{r['p_violation']:.3f} [{lo:.3f}, {hi:.3f}]",
                      str(r["simulations"]), f"{r['seconds']:.1f} s"))
    widths = [max(len(row[k]) for row in table) for k in range(len(header))]
    print()
    for row in table:
        print("  ".join(cell.ljust(w) if k == 0 else cell.rjust(w) for k, (cell, w) in enumerate(zip(row, widths))))


def main(argv=None) -> int:
    """Run the job (see the module's docstring); returns the exit code."""
    ap = argparse.ArgumentParser(prog="python -m swarmc.robust", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/robust", help="folder for the figures and results (default: out/robust)")
    ap.add_argument("--samples", type=int, default=16, help="training samples of the robust run (default 16)")
    ap.add_argument("--chance", type=float, default=0.05, help="the robust run's chance (default 0.05)")
    ap.add_argument("--budget", type=int, default=10000, help="the robust run's simulations (default 10000)")
    ap.add_argument("--seed", type=int, default=1, help="optimiser seed (default 1)")
    ap.add_argument("--threads", type=int, default=None, help="OpenMP threads (default: OMP_NUM_THREADS)")
    ap.add_argument("--quick", action="store_true", help="tiny budgets, for a test of the job")
    args = ap.parse_args(argv)

    sc = stochastic_paper()
    nominal_budget, robust_budget, samples, validation = 2000, args.budget, args.samples, VALIDATION_SAMPLES
    if args.quick:
        nominal_budget, robust_budget, samples, validation = 32, 64, 2, 8
    print(sc, "with dispersions", DISPERSIONS)
    rows = []
    t0 = time.perf_counter()
    rows.append(_row("initial set", {}, out_of_sample(sc, samples=validation, threads=args.threads), 0,
                     time.perf_counter() - t0))
    t0 = time.perf_counter()
    nominal = optimize(sc, "ga", seed=args.seed, max_evaluations=nominal_budget, threads=args.threads,
                       progress=False)
    wall = time.perf_counter() - t0
    rows.append(_row("nominal ga", nominal.x, out_of_sample(sc, nominal.x, samples=validation, threads=args.threads),
                     nominal.nfev, wall))
    t0 = time.perf_counter()
    robust = optimize(sc, "ga", seed=args.seed, max_evaluations=robust_budget, threads=args.threads, progress=False,
                      robust={"objective": "mean", "samples": samples, "chance": args.chance, "alpha": ALPHA,
                              "validation_samples": validation})
    wall = time.perf_counter() - t0 - robust.validation["seconds"]
    rows.append(_row(f"robust ga (mean, {samples} samples)", robust.x, robust.validation, robust.nfev, wall))
    _print_table(rows, validation)
    print(f"\nsimulations: the optimisers' budgets; the validation ({validation} samples each, the same for every "
          "row) is not counted in them")
    for r in rows[1:]:
        print(f"{r['name']}: x = " + ", ".join(f"{k}={v:.6g}" for k, v in r["x"].items()))

    os.makedirs(args.out, exist_ok=True)
    figures = {
        "robust_comparison.png": plot.robust_comparison({"nominal optimum": rows[1]["validation"],
                                                         "robust optimum": rows[2]["validation"]}),
        "before_after_robust.png": plot.robust_before_after(nominal.result, robust.result),
    }
    for name, fig in figures.items():
        fig.savefig(os.path.join(args.out, name), dpi=120)
    results = {"dispersions": DISPERSIONS, "validation_samples": validation, "rows": rows,
               "nominal": nominal.to_dict(), "robust": robust.to_dict()}
    _core.write_file(os.path.join(args.out, "results.json"), json.dumps(_json_safe(results), indent=1).encode())
    print(f"figures and results.json written to {args.out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
