"""The paper's swarm through a drawn field of ring particles: box
[8, 80] x [-30, 30]^2, radii 0.05-1.0 m with n(R) ~ R^-3, C = 2, L = 1, static.

    python3 bench/bench_fields.py [--counts 1000 2000 10000 100000] [--fly-through 100000]
                                  [--tolerance 1e-6] [--compare 2000] [--craft 20] [--t-final T]

The growth table: for each particle count, wall time (the draw included), the
CPU time of the process, steps, the craft-obstacle terms the index lists, the
fuel, the clearance and the formation error with the index
(obstacle_search="cells" at --tolerance). At 100,000 particles with C = 2,
L = 1 the summed repulsion at the box's face stops the swarm; --fly-through N
adds a row of N particles whose range is scaled so that the field pushes as
hard at its face as the 10,000-particle one (L by sqrt(10,000 / N): the face's
push grows as count x C x L^2), a field the swarm flies through. Then, at
--compare particles, the index against every obstacle (obstacle_search="all")
in the same run: the ratio of their times and the differences of fuel and
clearance. --craft 1000 flies Scenario.scaled(1000) instead (the field's box
widened in y and z to that swarm's launch circle; --t-final shortens the run).
The machine may be shared: the CPU time and the ratio are the figures to read.
"""

import argparse
import math
import time

import swarmc

PAPER_BOX = ([8.0, -30.0, -30.0], [80.0, 30.0, 30.0])


def field_box(base):
    """The paper's box for the paper's swarm; for a larger one the same x range
    with y and z widened to the launch circle's radius plus the paper's 30 m,
    so that every craft starts its flight through the field."""
    if base.count == 20:
        return PAPER_BOX
    lo, hi = PAPER_BOX
    half = float(abs(base.positions[:, 1:]).max()) + 30.0
    return ([lo[0], -half, -half], [hi[0], half, half])


def field_scenario(count, craft, length=1.0, t_final=None):
    """The paper scenario (or Scenario.scaled(craft)) with one drawn static field of `count` particles."""
    base = swarmc.Scenario.paper() if craft == 20 else swarmc.Scenario.scaled(craft)
    simulation = {"outputs": 11}
    if t_final is not None:
        simulation["t_final"] = t_final
    lo, hi = field_box(base)
    return base.replace(
        simulation=simulation,
        obstacle_fields=[{
            "count": count, "box_min": lo, "box_max": hi,
            "radius_min": 0.05, "radius_max": 1.0, "q": 3.0, "C": 2.0, "L": length, "seed": 1,
        }],
    )


def timed(sc, search, tolerance):
    """simulate() with the obstacle search given: the result, wall and CPU seconds."""
    t0, c0 = time.perf_counter(), time.process_time()
    r = swarmc.simulate(sc, obstacle_search=search, obstacle_tolerance=tolerance)
    return r, time.perf_counter() - t0, time.process_time() - c0


def row(label, sc, tolerance):
    """One line of the growth table."""
    r, wall, cpu = timed(sc, "cells", tolerance)
    st = r.stats
    print(f"{label:>16} {cpu:>8.2f} {wall:>8.2f} {st['steps']:>7} {st['obstacle_terms']:>9} "
          f"{r.total_fuel:>14.6f} {r.min_clearance:>11.6f} {r.formation_error:>10.4f}", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--counts", type=int, nargs="*", default=[1000, 2000, 10000, 100000])
    ap.add_argument("--fly-through", type=int, default=100000, help="particles of the shorter-range row (0: none)")
    ap.add_argument("--tolerance", type=float, default=1e-6, help="obstacle_tolerance of the index runs")
    ap.add_argument("--compare", type=int, default=2000, help="particle count of the index-vs-all comparison (0: none)")
    ap.add_argument("--craft", type=int, default=20)
    ap.add_argument("--t-final", type=float, default=None, help="shorter runs (default: the scenario's)")
    a = ap.parse_args()
    print(f"{a.craft} craft, obstacle_search='cells', obstacle_tolerance={a.tolerance:g}")
    print(f"{'particles':>16} {'cpu s':>8} {'wall s':>8} {'steps':>7} {'terms':>9} "
          f"{'fuel':>14} {'clearance':>11} {'form. err':>10}")
    for count in a.counts:
        row(f"{count}", field_scenario(count, a.craft, t_final=a.t_final), a.tolerance)
    if a.fly_through:
        length = math.sqrt(10000 / a.fly_through)
        row(f"{a.fly_through} L={length:.3f}", field_scenario(a.fly_through, a.craft, length, a.t_final), a.tolerance)
    if a.compare:
        sc = field_scenario(a.compare, a.craft, t_final=a.t_final)
        every, t_all, c_all = timed(sc, "all", a.tolerance)
        index, t_index, c_index = timed(sc, "cells", a.tolerance)
        print(f"\n{a.compare} particles: all {t_all:.2f} s (cpu {c_all:.2f}), index {t_index:.2f} s (cpu {c_index:.2f}), "
              f"ratio {t_all / t_index:.1f}x (cpu {c_all / c_index:.1f}x); "
              f"fuel rel. diff {abs(index.total_fuel / every.total_fuel - 1):.2e}, "
              f"clearance diff {abs(index.min_clearance - every.min_clearance):.2e}")


if __name__ == "__main__":
    main()
