"""One paper-scenario simulation: swarmc against the plain numpy + scipy
solve_ivp baseline (bench/numpy_baseline.py), same tolerances, in one run.

    python3 bench/bench_simulate.py [--repeat 21]

Prints a table: the fastest wall time of the repeats (for the baseline too),
the ratio to the baseline, solver statistics and where swarmc's time goes
(right-hand side, quadrature, Jacobian, observables, and the rest inside
CVODES). Also the stiff case where BDF matters (C_h = 50).
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import swarmc  # noqa: E402
from numpy_baseline import simulate_numpy  # noqa: E402


def best_of(fn, repeat):
    """The fastest of the repeats (what the code costs; the machine's other
    tenants only ever add time) and the result."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=21)
    ap.add_argument("--baseline-repeat", type=int, default=5)
    args = ap.parse_args()
    rtol, atol = 1e-6, 1e-8
    sc = swarmc.Scenario.paper()

    t_base, (work_base, sol) = best_of(lambda: simulate_numpy(sc, rtol, atol, t_eval=sc.output_times),
                                     args.baseline_repeat)
    print(f"paper scenario, rtol {rtol:g}, atol {atol:g}, 601 outputs")
    print(f"numpy+scipy RK45 baseline: {t_base * 1e3:8.2f} ms  ({sol.nfev} rhs evaluations, "
          f"total work {work_base:.8g} J)")
    print()
    print(f"{'swarmc method':<18}{'best ms':>10}{'speed-up':>10}{'steps':>7}{'rhs':>6}{'quad':>6}"
          f"{'jac':>5}{'rhs%':>6}{'quad%':>6}{'jac%':>6}{'obs%':>6}{'cvodes%':>8}  total fuel")
    for method, ls in [("adams", "auto"), ("bdf", "dense"), ("bdf", "spgmr")]:
        t, r = best_of(lambda: swarmc.simulate(sc, rtol=rtol, atol=atol, integrator=method, linear_solver=ls),
                     args.repeat)
        s = r.stats
        tot = s["seconds"]
        parts = [s["rhs_seconds"], s["quad_seconds"], s["jac_seconds"], s["observe_seconds"]]
        rest = tot - sum(parts)
        pct = [100 * p / tot for p in parts + [rest]]
        name = method if method == "adams" else f"bdf/{ls}"
        print(f"{name:<18}{t * 1e3:>10.2f}{t_base / t:>9.1f}x{s['steps']:>7}{s['rhs_evals']:>6}"
              f"{s['quad_evals']:>6}{s['jac_evals'] + s['jtimes_evals']:>5}"
              + "".join(f"{p:>6.0f}" for p in pct[:4]) + f"{pct[4]:>8.0f}  {r.total_fuel:.8g}")

    print()
    stiff = sc.replace(potential={"C_h": 50.0})
    print("stiff case (C_h = 50): where BDF matters")
    for method in ["adams", "bdf"]:
        t, r = best_of(lambda: swarmc.simulate(stiff, rtol=rtol, atol=atol, integrator=method), 3)
        print(f"  {method:<6} {t * 1e3:9.1f} ms  {r.stats['steps']:>6} steps  {r.stats['rhs_evals']:>6} rhs  "
              f"total fuel {r.total_fuel:.8g}")


if __name__ == "__main__":
    main()
