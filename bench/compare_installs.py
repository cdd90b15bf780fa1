"""Two installs of swarmc side by side (e.g. before and after a change), each
timed against the numpy baseline in the same process, alternately, so that the
machine's noise falls on both:

    python3 bench/compare_installs.py /path/to/venv-before/bin/python python3 [--rounds 3]

Each round runs every interpreter once: the paper scenario with Adams and dense
BDF at rtol 1e-6 (fastest of 41) and at the scenario's rtol 1e-8 (fastest of 21).
With --optimize, also the driver: ga, seed 1, 200 simulations on 2 threads
(fastest of 3; its fuel's bits printed, which must agree).
"""

import argparse
import os
import subprocess
import sys

WORKER = r"""
import inspect, sys, time
sys.path.insert(0, BENCH)
import swarmc
from numpy_baseline import simulate_numpy
sc = swarmc.Scenario.paper()
# Older installs called the integrator `method`.
kw = "integrator" if "integrator" in inspect.signature(swarmc.simulate).parameters else "method"
def best(f, n):
    b = 1e9
    for _ in range(n):
        t = time.perf_counter(); f(); b = min(b, time.perf_counter() - t)
    return b
base = best(lambda: simulate_numpy(sc, rtol=1e-6, atol=1e-8), 3)
out = []
for m in ("adams", "bdf"):
    t = best(lambda: swarmc.simulate(sc, rtol=1e-6, atol=1e-8, **{kw: m}), 41)
    out.append(f"{m} {t * 1e3:.2f} ms ({base / t:.1f}x)")
t8 = best(lambda: swarmc.simulate(sc), 21)
if OPTIMIZE:
    runs = []
    t = best(lambda: runs.append(swarmc.optimize(sc, "ga", seed=1, max_evaluations=200, progress=False, threads=2)), 3)
    out.append(f"rtol 1e-8 {t8 * 1e3:.2f} ms | ga 200 sims {t:.3f} s (fun {runs[-1].fun.hex()})")
else:
    out.append(f"rtol 1e-8 {t8 * 1e3:.2f} ms")
print(f"{sys.executable}: numpy {base * 1e3:.1f} ms | " + " | ".join(out))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("python", nargs="+", help="interpreters, each with its own swarmc installed")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--optimize", action="store_true", help="also time a ga run of 200 simulations")
    args = ap.parse_args()
    bench = os.path.dirname(os.path.abspath(__file__))
    for _ in range(args.rounds):
        for py in args.python:
            subprocess.run([py, "-c", f"BENCH = {bench!r}\nOPTIMIZE = {args.optimize}\n" + WORKER], check=True, cwd="/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
