"""The paper's swarm through a drawn field of ring particles (issue 14): box
[8, 80] x [-30, 30]^2, radii 0.05-1.0 m with n(R) ~ R^-3, C = 2, L = 1, static.

    python3 bench/bench_fields.py [--counts 2000 10000 100000] [--tolerance 1e-6] [--compare 2000] [--craft 20]

For each particle count: wall time (the draw included), the CPU time of the
process, steps, the craft-obstacle terms the index lists, where the time goes
(right-hand side, quadratures, observers), the fuel and the clearance with the
index (obstacle_search="cells" at --tolerance). Then, at --compare particles,
the index against every obstacle (obstacle_search="all") in the same run:
the ratio of their wall times and the differences of fuel and clearance.
The machine may be shared: the CPU time and the ratio are the figures to read.
"""

import argparse
import time

import swarmc


def field_scenario(count, craft):
    base = swarmc.Scenario.paper() if craft == 20 else swarmc.Scenario.scaled(craft).replace(simulation={"t_final": 60.0})
    return base.replace(
        simulation={"outputs": 11},
        obstacle_fields=[{
            "count": count, "box_min": [8.0, -30.0, -30.0], "box_max": [80.0, 30.0, 30.0],
            "radius_min": 0.05, "radius_max": 1.0, "q": 3.0, "C": 2.0, "L": 1.0, "seed": 1,
        }],
    )


def timed(sc, search, tolerance):
    t0, c0 = time.perf_counter(), time.process_time()
    r = swarmc.simulate(sc, obstacle_search=search, obstacle_tolerance=tolerance)
    return r, time.perf_counter() - t0, time.process_time() - c0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--counts", type=int, nargs="+", default=[1000, 2000, 10000, 100000])
    ap.add_argument("--tolerance", type=float, default=1e-6, help="obstacle_tolerance of the index runs")
    ap.add_argument("--compare", type=int, default=2000, help="particle count of the index-vs-all comparison (0: none)")
    ap.add_argument("--craft", type=int, default=20)
    a = ap.parse_args()
    print(f"{a.craft} craft, obstacle_search='cells', obstacle_tolerance={a.tolerance:g}")
    print(f"{'particles':>10} {'wall s':>8} {'cpu s':>8} {'steps':>7} {'terms':>8} {'rhs s':>7} {'quad s':>7} "
          f"{'obs s':>7} {'fuel':>14} {'clearance':>11}")
    for count in a.counts:
        r, wall, cpu = timed(field_scenario(count, a.craft), "cells", a.tolerance)
        st = r.stats
        print(f"{count:>10} {wall:>8.2f} {cpu:>8.2f} {st['steps']:>7} {st['obstacle_terms']:>8} "
              f"{st['rhs_seconds']:>7.2f} {st['quad_seconds']:>7.2f} {st['observe_seconds']:>7.2f} "
              f"{r.total_fuel:>14.8f} {r.min_clearance:>11.6f}", flush=True)
    if a.compare:
        sc = field_scenario(a.compare, a.craft)
        every, t_all, c_all = timed(sc, "all", a.tolerance)
        index, t_index, c_index = timed(sc, "cells", a.tolerance)
        print(f"\n{a.compare} particles: all {t_all:.2f} s (cpu {c_all:.2f}), index {t_index:.2f} s (cpu {c_index:.2f}), "
              f"ratio {t_all / t_index:.1f}x (cpu {c_all / c_index:.1f}x); "
              f"fuel rel. diff {abs(index.total_fuel / every.total_fuel - 1):.2e}, "
              f"clearance diff {abs(index.min_clearance - every.min_clearance):.2e}")


if __name__ == "__main__":
    main()
