"""The main job: the paper scenario end to end.

    python -m swarmc.paper [--out DIR]

Simulates the paper's initial parameter set, prints its summary and writes
the figures (trajectories, top and side views, fuel of the hungriest craft).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

from . import plot
from .scenario import Scenario
from .simulation import simulate


def _fmt(x: float, unit: str) -> str:
    return "inf (nothing to measure)" if math.isinf(x) else f"{x:.6g} {unit}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m swarmc.paper", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/paper", help="folder for the figures (default: out/paper)")
    args = ap.parse_args(argv)

    sc = Scenario.paper()
    print(sc)
    t0 = time.perf_counter()
    res = simulate(sc)
    wall = time.perf_counter() - t0
    c = sc.constraints
    rows = [
        ("total fuel", f"{res.total_fuel:.10g} J ({res.fuel_metric})"),
        ("total delta-v", f"{res.total_delta_v:.10g} m/s"),
        ("hungriest craft", f"{res.hungriest_craft} ({res.fuel_per_craft[res.hungriest_craft]:.6g} J)"),
        ("min separation", f"{_fmt(res.min_separation, 'm')} (bound {c['min_separation']:g} m, "
                           f"craft {res.min_separation_pair} at t = {res.min_separation_time:.4g} s)"),
        ("min clearance", f"{_fmt(res.min_clearance, 'm')} (bound {c['min_clearance']:g} m)"),
        ("formation error", f"{res.formation_error:.4g} m (tolerance {c['formation_tolerance']:g} m)"),
        ("feasible", str(res.feasible)),
        ("solver", f"{res.stats['method']}: {res.stats['steps']} steps, {res.stats['rhs_evals']} rhs, "
                   f"rtol {sc.simulation['rtol']:g}, {wall * 1e3:.1f} ms"),
    ]
    width = max(len(k) for k, _ in rows)
    for k, v in rows:
        print(f"  {k:<{width}}  {v}")

    os.makedirs(args.out, exist_ok=True)
    figures = {
        "trajectories.png": plot.trajectories(res),
        "top_view.png": plot.top_view(res),
        "side_view.png": plot.side_view(res),
        "fuel_hungriest.png": plot.fuel(res),
    }
    for name, fig in figures.items():
        fig.savefig(os.path.join(args.out, name), dpi=120)
    print(f"figures written to {args.out}/: {', '.join(figures)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
