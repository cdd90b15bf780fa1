"""The cost of exact gradients: a sensitivity run against a plain simulation.

    python3 bench/bench_sensitivity.py [--repeats 5] [--nearby 7]

On the paper scenario, alternately in the same run: swarmc.simulate (its
default, Adams, and BDF), and swarmc.sensitivity by the seven free parameters
(its default, Adams here, and BDF). Prints the median wall time of each, its ratio
to the plain (Adams) simulation, the steps each took (the sensitivities'
error control changes the step sequence) and where the sensitivity runs spent
their time (stats: rhs_seconds holds the state and sensitivity right-hand
sides, quad_seconds the fuel quadratures and any quadrature sensitivities).

--nearby K then repeats the default pair (simulate, sensitivity) at K
parameter sets 1e-12 apart (C_h = 1 + j 1e-12): the step sequences
depend on rounding, so the ratio at one point is one draw of a spread.
"""

import argparse
import os
import statistics
import time

import swarmc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--nearby", type=int, default=0, help="parameter sets 1e-12 apart to repeat the ratio at")
    args = ap.parse_args()
    sc = swarmc.Scenario.paper()
    plain, bdf, sens, sens_bdf = [], [], [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        r = swarmc.simulate(sc)
        plain.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        rb = swarmc.simulate(sc, integrator="bdf")
        bdf.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        s = swarmc.sensitivity(sc)
        sens.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        sb = swarmc.sensitivity(sc, integrator="bdf")
        sens_bdf.append(time.perf_counter() - t0)
    p, pb = statistics.median(plain), statistics.median(bdf)
    print(f"paper scenario, {len(s.wrt)} parameters ({', '.join(s.wrt)}), {os.cpu_count()} cores, "
          f"median of {args.repeats}")
    print(f"simulate     {p * 1e3:9.1f} ms  steps {r.stats['steps']}")
    print(f"  bdf        {pb * 1e3:9.1f} ms  ratio {pb / p:6.2f} x  steps {rb.stats['steps']}")
    for label, run, times in (("sensitivity", s, sens), ("  bdf", sb, sens_bdf)):
        q = statistics.median(times)
        print(f"{label:<11}  {q * 1e3:9.1f} ms  ratio {q / p:6.2f} x  steps {run.result.stats['steps']}  "
              f"{run.result.stats['integrator']}, "
              f"rhs {run.result.stats['rhs_seconds'] * 1e3:.1f} ms, quad {run.result.stats['quad_seconds'] * 1e3:.1f} ms")


    if args.nearby:
        ratios = []
        for j in range(args.nearby):
            p = {"C_h": 1.0 + j * 1e-12}
            plain, sens = [], []
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                r = swarmc.simulate(sc, params=p)
                plain.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                s = swarmc.sensitivity(sc, params=p)
                sens.append(time.perf_counter() - t0)
            ratios.append(statistics.median(sens) / statistics.median(plain))
            print(f"C_h = 1 + {j}e-12: steps {r.stats['steps']} / {s.result.stats['steps']}, ratio {ratios[-1]:5.2f} x")
        print(f"nearby ratio: median {statistics.median(ratios):.2f} x, range {min(ratios):.2f}-{max(ratios):.2f} x")


if __name__ == "__main__":
    main()
