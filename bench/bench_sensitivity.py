"""The cost of exact gradients: a sensitivity run against a plain simulation.

    python3 bench/bench_sensitivity.py [--repeats 5]

On the paper scenario, alternately in the same run: swarmc.simulate (its
default, Adams, and BDF, which the sensitivity run uses), and
swarmc.sensitivity by the seven free parameters. Prints the median wall time
of each, their ratio, the steps each took (the sensitivities' error control
changes the step sequence) and where the sensitivity run spent its time
(stats: rhs_seconds holds the state and sensitivity right-hand sides,
quad_seconds the fuel quadratures and their sensitivities).
"""

import argparse
import os
import statistics
import time

import swarmc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    sc = swarmc.Scenario.paper()
    plain, bdf, sens = [], [], []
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
    p, pb, q = statistics.median(plain), statistics.median(bdf), statistics.median(sens)
    print(f"paper scenario, {len(s.wrt)} parameters ({', '.join(s.wrt)}), {os.cpu_count()} cores, "
          f"median of {args.repeats}")
    print(f"simulate     {p * 1e3:9.1f} ms  steps {r.stats['steps']}")
    print(f"  bdf        {pb * 1e3:9.1f} ms  steps {rb.stats['steps']}")
    print(f"sensitivity  {q * 1e3:9.1f} ms  steps {s.result.stats['steps']}  "
          f"rhs {s.result.stats['rhs_seconds'] * 1e3:.1f} ms, quad {s.result.stats['quad_seconds'] * 1e3:.1f} ms")
    print(f"ratio        {q / p:9.2f} x  (steps {s.result.stats['steps'] / r.stats['steps']:.2f} x)")
    print(f"  to bdf     {q / pb:9.2f} x  (steps {s.result.stats['steps'] / rb.stats['steps']:.2f} x)")


if __name__ == "__main__":
    main()
