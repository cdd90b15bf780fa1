"""The stochastic paper: the nominal and the robust optimum under dispersions.

    python -m swarmc.robust [--out DIR] [--variant paper|ring|both] [--samples S] [--budget N]
                            [--ring-samples S] [--ring-budget N] [--chance P] [--seed N] [--threads N] [--quick]

The paper scenario with launch positions dispersed by 0.02 m per axis,
obstacle positions by 0.5 m and obstacle velocities by 0.02 m/s (docs/model.md
#model-uncertainty). It optimises the nominal problem with ``ga`` (2,000
simulations, as ``python -m swarmc.paper``) and the robust one (``ga``, the
mean fuel over S training samples, chance 0.05, within N simulations),
validates the initial set and both optima on the same 500 independent
samples, prints the table (nominal fuel, out-of-sample mean and 90 %
quantile, P(violation) with its 95 % Wilson interval, simulations, wall
time), and writes results.json and the figures.

The ring variant (the robust job's last variant, docs/model.md#model-obstacle-fields and #model-collisions) adds a
slab of ring particles across the path (:data:`RING_FIELD`, drawn afresh in
every sample), collisions model "lose" and max_lost = 0, so that a lost
craft is a violation; its robust run trains on --ring-samples samples
(default 32: a loss is a rare event, and 16 loss-free draws are too easily
found by chance); the table gains P(lost >= 1) and the mean number of
craft lost, and ring_results.json and the ring_*.png figures are written.

Every flag is checked before any work (the optimisers of the job are built
first): a bad value, a budget too small for one generation or an --out that
is not a folder ends in one line on stderr and exit code 2; a failure later
(an unwritable file), exit code 1; Ctrl-C, in any phase, 130 within a
fraction of a second (an optimisation it stops prints its best so far first).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import Any, Callable, Mapping

import numpy as np

from . import _core, plot
from .ensemble import ensemble
from .optimize import Optimizer, optimize
from .optimize_result import _json_safe
from .progress import log_unless_terminal
from .renamed import Statistics
from .scenario import Scenario
from .simulation import simulate

__all__ = ["DISPERSIONS", "RING_FIELD", "VARIANTS", "stochastic_paper", "ring_paper", "out_of_sample",
           "ring_out_of_sample"]

# The dispersions: sigma per axis [m], [m], [m/s].
DISPERSIONS = {"launch_position": 0.02, "obstacle_position": 0.5, "obstacle_velocity": 0.02}
VALIDATION_SAMPLES = 500
ALPHA = 0.9
VARIANTS = ("paper", "ring")
# --quick's budgets, a test of the job: nominal and robust simulations, training and validation samples.
QUICK = (32, 64, 2, 8)
# The flags that set what --quick sets (given with it, they are refused), and their defaults.
BUDGET_FLAGS = {"samples": 16, "budget": 10000, "ring_samples": 32, "ring_budget": 4000}
BAD_INPUT, FAILED, INTERRUPTED = 2, 1, 130

# A slab of ring particles the swarm crosses after the paper's obstacles, with
# time left to re-form before t_f; wider than any formation within the bounds
# (r <= 15), so no parameter set flies around it. Particles of C = 1.5,
# L = 0.75 with q = 3 radii: at C = 1, L = 0.5 they barely deflect a craft, so
# no parameter set keeps losses rare; at C = 2 the soft formations the fuel
# favours lose none, so there is no risk to design against (BENCHMARKS.md#bench-robust).
# Sparse enough that a simulation costs a few paper simulations.
RING_FIELD = {"count": 50, "box_min": [30.0, -20.0, -20.0], "box_max": [38.0, 20.0, 20.0],
              "radius_min": 0.05, "radius_max": 1.0, "q": 3.0, "C": 1.5, "L": 0.75, "seed": 1}


def stochastic_paper(seed: int = 1) -> Scenario:
    """The paper scenario with the issue's dispersions (its ``[uncertainty]`` seed ``seed``)."""
    return Scenario.paper().replace(uncertainty={**DISPERSIONS, "seed": seed})


def ring_paper(seed: int = 1) -> Scenario:
    """:func:`stochastic_paper` flying through :data:`RING_FIELD` under collisions model
    "lose" with ``max_lost = 0``: its nominal flight is the field's own draw, every
    ensemble sample draws the field afresh (docs/model.md#model-uncertainty)."""
    return stochastic_paper(seed).replace(obstacle_fields=[RING_FIELD], collisions={"model": "lose"},
                                          constraints={"max_lost": 0})


def _validation_seed(scenario: Scenario, seed: int | None) -> int:
    return _core.validation_seed(scenario.uncertainty["seed"]) if seed is None else seed


def out_of_sample(scenario: Scenario, params: Mapping[str, float] | None = None, *, samples: int,
                  seed: int | None = None, alpha: float = ALPHA, threads: int | None = None) -> dict:
    """The statistics of ``params`` on samples 0..samples-1 of the scenario's ``[uncertainty]``
    under ``seed`` (default: the validation seed of the table's, as a robust run validates):
    the keys of ``OptimizeResult.validation`` (mean, quantile and cvar at alpha, p_violation,
    p_violation_interval, violations, the per-sample fuel and violation, ...)."""
    at = scenario.with_parameters(params or {})
    seed = _validation_seed(scenario, seed)
    problem = _core.Problem(at._core)
    record = _core.sample_statistics(problem, problem.initial, samples, seed, alpha, threads)
    record["seed"] = seed
    return Statistics(record)


def ring_out_of_sample(scenario: Scenario, params: Mapping[str, float] | None = None, *, samples: int,
                       seed: int | None = None, alpha: float = ALPHA, threads: int | None = None) -> dict:
    """:func:`out_of_sample`'s statistics of the same samples, from an ensemble, with the
    craft lost: ``lost`` per sample (NaN when it failed), ``p_lost`` = P(lost >= 1) with its
    95 % Wilson ``p_lost_interval``, ``mean_lost`` (over the samples that ran)."""
    seed = _validation_seed(scenario, seed)
    e = ensemble(scenario, samples=samples, seed=seed, params=params, threads=threads, progress=False)
    lost = e.lost
    ran = np.isfinite(lost)
    p_lost, lo, hi = _core.wilson_interval(int(np.count_nonzero(lost[ran] >= 1)), samples)
    return Statistics({"samples": samples, "seed": seed, "alpha": alpha, "mean": e.mean, "quantile": e.quantile(alpha),
            "cvar": e.cvar(alpha), "p_violation": e.p_violation, "p_violation_interval": e.p_violation_interval,
            "violating": int(np.count_nonzero(~e.feasible)), "failed": e.failed, "violations": e.violations,
            "fuel": e.fuel, "violation": e.violation, "seconds": e.seconds, "lost": lost, "p_lost": p_lost,
            "p_lost_interval": (lo, hi), "mean_lost": float(lost[ran].mean()) if ran.any() else float("nan")})


def _row(name: str, scenario: Scenario, params: Mapping[str, float], validation: Mapping[str, Any], sims: int,
         wall: float) -> dict:
    nominal = simulate(scenario.with_parameters(params))
    row = Statistics({"name": name, "x": dict(params), "nominal_fuel": nominal.total_fuel,
                      "nominal_feasible": nominal.feasible, "mean": validation["mean"],
                      "quantile": validation["quantile"], "alpha": validation["alpha"],
                      "p_violation": validation["p_violation"], "p_violation_interval": validation["p_violation_interval"],
                      "simulations": sims, "seconds": wall, "validation": validation})
    if "p_lost" in validation:
        row.update(nominal_lost=len(nominal.lost), p_lost=validation["p_lost"],
                   p_lost_interval=validation["p_lost_interval"], mean_lost=validation["mean_lost"])
    return row


def _interval(p: float, bounds) -> str:
    return f"{p:.3f} [{bounds[0]:.3f}, {bounds[1]:.3f}]"


def _print_table(rows: list[dict], samples: int) -> None:
    losses = "p_lost" in rows[0]
    header = ("", "nominal fuel [J]", f"mean [J] ({samples} samples)", f"{rows[0]['alpha']:.0%} quantile [J]",
              "P(violation) [95 % interval]") + (("P(lost >= 1) [95 % interval]", "mean lost") if losses else ()) \
        + ("simulations", "wall")
    table = [header]
    for r in rows:
        nominal = f"{r['nominal_fuel']:.4g}" + ("" if r["nominal_feasible"] else " (infeasible)")
        cells = [r["name"], nominal, f"{r['mean']:.4g}", f"{r['quantile']:.4g}",
                 _interval(r["p_violation"], r["p_violation_interval"])]
        if losses:
            cells += [_interval(r["p_lost"], r["p_lost_interval"]), f"{r['mean_lost']:.3f}"]
        table.append(tuple(cells + [str(r["simulations"]), f"{r['seconds']:.1f} s"]))
    widths = [max(len(row[k]) for row in table) for k in range(len(header))]
    print()
    for row in table:
        print("  ".join(cell.ljust(w) if k == 0 else cell.rjust(w) for k, (cell, w) in enumerate(zip(row, widths))))


def _run(sc: Scenario, validate: Callable[..., dict], nominal_budget: int, robust_budget: int, samples: int,
         validation: int, args) -> tuple[list[dict], Any, Any]:
    """The initial set, the nominal and the robust ga optimum of ``sc``, each validated by
    ``validate`` on the same ``validation`` samples: (the table's rows, nominal, robust)."""
    rows = []
    t0 = time.perf_counter()
    rows.append(_row("initial set", sc, {}, validate(sc, samples=validation, threads=args.threads), 0,
                     time.perf_counter() - t0))
    t0 = time.perf_counter()
    nominal = _optimized("nominal ga", sc, seed=args.seed, max_evaluations=nominal_budget, threads=args.threads)
    wall = time.perf_counter() - t0
    rows.append(_row("nominal ga", sc, nominal.x, validate(sc, nominal.x, samples=validation, threads=args.threads),
                     nominal.nfev, wall))
    t0 = time.perf_counter()
    robust = _optimized("robust ga", sc, seed=args.seed, max_evaluations=robust_budget, threads=args.threads,
                        robust=_robust_table(samples, args.chance))
    wall = time.perf_counter() - t0
    rows.append(_row(f"robust ga (mean, {samples} samples)", sc, robust.x,
                     validate(sc, robust.x, samples=validation, threads=args.threads), robust.nfev, wall))
    _print_table(rows, validation)
    print(f"\nsimulations: the optimisers' budgets; the validation ({validation} samples each, the same for every "
          "row) is not counted in them")
    for r in rows[1:]:
        print(f"{r['name']}: x = " + ", ".join(f"{k}={v:.6g}" for k, v in r["x"].items()))
    return rows, nominal, robust


def _optimized(what: str, sc: Scenario, **kwargs):
    """optimize(sc, "ga", ...); when Ctrl-C stopped it, its best so far is printed and the job ends
    (KeyboardInterrupt) instead of validating an unfinished optimum."""
    result = optimize(sc, "ga", progress=False, **kwargs)
    if result.message.startswith("interrupted"):
        x = ", ".join(f"{k}={v:.6g}" for k, v in result.x.items()) or "none"
        print(f"{what}: {result.message}; the best so far: fuel {result.fun:.6g} J at {x}", flush=True)
        raise KeyboardInterrupt
    return result


def _robust_table(samples: int, chance: float) -> dict:
    """The robust runs' [optimizer.robust]: the mean fuel over the training samples, validated by the job."""
    return {"objective": "mean", "samples": samples, "chance": chance, "alpha": ALPHA, "validation_samples": 0}


def _budgets(args, variant: str) -> tuple[int, int, int, int]:
    """(nominal budget, robust budget, training samples, validation samples) of a variant."""
    if args.quick:
        return QUICK
    if variant == "paper":
        return 2000, args.budget, args.samples, VALIDATION_SAMPLES
    return args.ring_budget // 4, args.ring_budget, args.ring_samples, VALIDATION_SAMPLES


def _save(out: str, results: dict, name: str, figures: Mapping[str, Any]) -> None:
    os.makedirs(out, exist_ok=True)
    for file, fig in figures.items():
        plot.save(fig, os.path.join(out, file))  # 300-dpi PNG and a vector PDF beside it
    _core.write_file(os.path.join(out, name), json.dumps(_json_safe(results), indent=1).encode())
    print(f"{', '.join(figures)} and {name} written to {out}/")


def _paper_variant(args) -> None:
    sc = stochastic_paper()
    budgets = _budgets(args, "paper")
    print(sc, "with dispersions", DISPERSIONS)
    rows, nominal, robust = _run(sc, out_of_sample, *budgets, args)
    figures = {
        "robust_comparison.png": plot.robust_comparison({"nominal optimum": rows[1]["validation"],
                                                         "robust optimum": rows[2]["validation"]}),
        "before_after_robust.png": plot.robust_before_after(nominal.result, robust.result),
    }
    _save(args.out, {"dispersions": DISPERSIONS, "validation_samples": budgets[3], "rows": rows,
                     "nominal": nominal.to_dict(), "robust": robust.to_dict()}, "results.json", figures)


def _ring_variant(args) -> None:
    sc = ring_paper()
    budgets = _budgets(args, "ring")
    print(f"\n{sc} with dispersions {DISPERSIONS}, the field redrawn per sample")
    rows, nominal, robust = _run(sc, ring_out_of_sample, *budgets, args)
    lost = rows[1]["validation"]["lost"]
    # The flights through one validation sample: the first the nominal optimum loses craft in.
    s = int(np.argmax(lost >= 1)) if np.any(lost >= 1) else 0
    sample = Scenario._wrap(_core.sample_scenario(sc._core, s, rows[1]["validation"]["seed"]))
    flights = [simulate(sample.with_parameters(r["x"])) for r in rows[1:]]
    figures = {
        "ring_robust_comparison.png": plot.robust_comparison({"nominal optimum": rows[1]["validation"],
                                                              "robust optimum": rows[2]["validation"]}),
        "ring_before_after.png": plot.robust_before_after(
            *flights, title=f"Nominal and robust optimum through validation sample {s}'s ring field "
                            f"(lost: {len(flights[0].lost)} and {len(flights[1].lost)})"),
    }
    _save(args.out, {"dispersions": DISPERSIONS, "ring_field": RING_FIELD, "validation_samples": budgets[3],
                     "figure_sample": s, "rows": rows, "nominal": nominal.to_dict(), "robust": robust.to_dict()},
          "ring_results.json", figures)


class _BadInput(Exception):
    """A command line refused before any work: its message is the one line printed."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise _BadInput(message)


def _count(text: str) -> int:
    """A positive integer flag value."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a positive integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value}: expected a positive integer")
    return value


def _parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="python -m swarmc.robust", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/robust", help="folder for the figures and results (default: out/robust)")
    ap.add_argument("--variant", choices=(*VARIANTS, "both"), default="both",
                    help="the paper scenario, its ring-field variant, or both (default)")
    ap.add_argument("--samples", type=_count, help="training samples of the paper's robust run (default 16)")
    ap.add_argument("--chance", type=float, default=0.05, help="the robust runs' chance, in [0, 1] (default 0.05)")
    ap.add_argument("--budget", type=_count, help="the paper's robust run's simulations (default 10000)")
    ap.add_argument("--ring-samples", type=_count, help="training samples of the ring's robust run (default 32)")
    ap.add_argument("--ring-budget", type=_count,
                    help="the ring's robust run's simulations, its nominal run a quarter of them (default 4000)")
    ap.add_argument("--seed", type=int, default=1, help="optimiser seed (default 1)")
    ap.add_argument("--threads", type=int, default=None, help="OpenMP threads (default: OMP_NUM_THREADS)")
    ap.add_argument("--quick", action="store_true",
                    help=f"tiny budgets, for a test of the job (nominal {QUICK[0]} and robust {QUICK[1]} "
                         f"simulations, {QUICK[2]} training and {QUICK[3]} validation samples): "
                         "--samples, --budget, --ring-samples and --ring-budget are refused with it")
    return ap


def _arguments(argv) -> argparse.Namespace:
    """The command line, checked before any work: its flags, then every optimiser the job will run."""
    args = _parser().parse_args(argv)
    given = [k for k in BUDGET_FLAGS if getattr(args, k) is not None]
    if args.quick and given:
        raise _BadInput(f"--quick sets the budgets: {', '.join('--' + k.replace('_', '-') for k in given)} "
                        "cannot be given with it")
    for key, default in BUDGET_FLAGS.items():
        if getattr(args, key) is None:
            setattr(args, key, default)
    try:
        _core.check_threads(args.threads)
    except ValueError as e:
        raise _BadInput(f"--{e}") from None
    if os.path.exists(args.out) and not os.path.isdir(args.out):
        raise _BadInput(f"--out {args.out}: exists and is not a folder")
    try:
        os.makedirs(args.out, exist_ok=True)  # an unwritable place fails here, not after the work
    except OSError as e:
        raise _BadInput(f"--out {args.out}: {e.strerror or e}") from None
    if not os.access(args.out, os.W_OK | os.X_OK):
        raise _BadInput(f"--out {args.out}: not writable")
    for variant in VARIANTS if args.variant == "both" else (args.variant,):
        sc = stochastic_paper() if variant == "paper" else ring_paper()
        nominal, robust, samples, _ = _budgets(args, variant)
        flags = ("--budget, --samples" if variant == "paper" else "--ring-budget, --ring-samples") + ", --chance"
        runs = ((f"the {variant} variant's nominal run ({nominal} simulations)", nominal, None),
                (f"the {variant} variant's robust run ({flags})", robust, _robust_table(samples, args.chance)))
        for what, budget, table in runs:
            try:  # what the run will build: the same checks, at no cost
                Optimizer(sc, "ga", seed=args.seed, max_evaluations=budget, robust=table)
            except (ValueError, TypeError) as e:
                raise _BadInput(f"{what}: {e}") from None
    return args


def main(argv=None) -> int:
    """Run the job (see the module's docstring); returns the exit code."""
    try:
        args = _arguments(argv)
    except _BadInput as e:
        print(f"python -m swarmc.robust: error: {e}", file=sys.stderr)
        return BAD_INPUT
    log_unless_terminal()  # progress lines where no bar can show
    t0 = time.perf_counter()
    try:
        if args.variant in ("paper", "both"):
            _paper_variant(args)
        if args.variant in ("ring", "both"):
            _ring_variant(args)
    except (OSError, RuntimeError, ValueError) as e:
        print(f"python -m swarmc.robust: error: {e}", file=sys.stderr)
        return FAILED
    except KeyboardInterrupt:
        print("python -m swarmc.robust: error: interrupted", file=sys.stderr)
        return INTERRUPTED
    print(f"job: {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
