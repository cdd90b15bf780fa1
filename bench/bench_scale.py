"""Large swarms: Scenario.scaled(n) integrated to t_f = 60 s (the paper's horizon,
not the scaled scenario's own, which grows with the ring: the cost per craft and
step is measured over the same flight at every size).

    python3 bench/bench_scale.py [--sizes 1000 3000 10000] [--rtol 1e-8] [--outputs 61]

Each size runs in its own process so that its peak memory (ru_maxrss) is its
own. Prints wall time, steps, the pairs inside the repulsion cutoff, the cost
per craft and step (its growth from the first size is the linearity check),
peak memory and the size of the output arrays; then the cell list against
all pairs at the first size, in the same run; then both on small swarms, where
pair_search="auto" switches from one to the other.
"""

import argparse
import json
import resource
import subprocess
import sys
import time


def child(n, formation, pair_search, rtol, outputs):
    import swarmc

    sc = swarmc.Scenario.scaled(n, formation).replace(simulation={"t_final": 60.0})
    t0 = time.perf_counter()
    r = swarmc.simulate(sc, rtol=rtol, atol=rtol * 1e-2, outputs=outputs, pair_search=pair_search)
    wall = time.perf_counter() - t0
    st = r.stats
    print(json.dumps({
        "n": n, "formation": formation, "pair_search": st["pair_search"], "wall": wall, "steps": st["steps"],
        "pairs": st["pairs"], "cutoff": st["pair_cutoff"], "fuel": r.total_fuel,
        "output_mb": (r.positions.nbytes + r.work.nbytes + r.delta_v.nbytes) / 2**20,
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }))


def run(n, formation, pair_search, rtol, outputs):
    out = subprocess.run([sys.executable, __file__, "--child", str(n), formation, pair_search, str(rtol), str(outputs)],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        n, formation, pair_search, rtol, outputs = sys.argv[2:7]
        return child(int(n), formation, pair_search, float(rtol), int(outputs))
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 3000, 10000])
    ap.add_argument("--rtol", type=float, default=1e-8, help="the scenario's own (atol = rtol / 100)")
    ap.add_argument("--outputs", type=int, default=61)
    args = ap.parse_args()
    print(f"Scenario.scaled(n), t_f = 60 s, rtol {args.rtol:g}, atol {args.rtol * 1e-2:g}, {args.outputs} outputs")
    print(f"{'n':>6} {'formation':>9} {'pairs by':>9} {'wall s':>8} {'steps':>6} {'pairs':>8} {'cutoff m':>9}"
          f" {'us/craft/step':>14} {'growth':>7} {'peak MB':>8} {'outputs MB':>11}")
    base = None
    rows = [(n, "ring", "auto") for n in args.sizes] + [(args.sizes[0], "sphere", "auto"),
                                                      (args.sizes[0], "ring", "all-pairs")]
    for n, formation, ps in rows:
        r = run(n, formation, ps, args.rtol, args.outputs)
        per = r["wall"] / (r["n"] * r["steps"]) * 1e6
        if base is None:
            base = per
        cutoff = "-" if r["cutoff"] is None else f"{r['cutoff']:.1f}"
        print(f"{r['n']:>6} {formation:>9} {r['pair_search']:>9} {r['wall']:>8.2f} {r['steps']:>6} {r['pairs']:>8}"
              f" {cutoff:>9} {per:>14.3f} {per / base:>6.2f}x {r['peak_mb']:>8.0f} {r['output_mb']:>11.1f}",
              flush=True)
    crossover(args.rtol, args.outputs)


def crossover(rtol, outputs, sizes=(32, 48, 64, 80, 128, 256)):
    """Where pair_search="auto" switches to cells: both searches on small scaled swarms, best of 3."""
    import swarmc

    print(f"\ncell list against all pairs on small swarms (kCellListCraft = where auto switches), best of 3:")
    print(f"{'n':>6} {'all-pairs s':>12} {'cells s':>8} {'all / cells':>12}")
    for n in sizes:
        sc = swarmc.Scenario.scaled(n).replace(simulation={"t_final": 60.0})
        best = {}
        for ps in ("all-pairs", "cells"):
            times = []
            for _ in range(3):
                t0 = time.perf_counter()
                swarmc.simulate(sc, rtol=rtol, atol=rtol * 1e-2, outputs=outputs, pair_search=ps)
                times.append(time.perf_counter() - t0)
            best[ps] = min(times)
        print(f"{n:>6} {best['all-pairs']:>12.3f} {best['cells']:>8.3f} {best['all-pairs'] / best['cells']:>11.2f}x",
              flush=True)


if __name__ == "__main__":
    sys.exit(main())
