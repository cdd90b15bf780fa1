"""What collisions model "lose" costs where nothing touches: the paper
scenario (no contact) under "none" and under "lose" (two CVODES root
functions checked at every step end, and the in-step dip search), timed
alternately in one run so that the machine's load falls on both alike.

    python3 bench/bench_loss.py [--repeat 31] [--scaled-repeat 3]

Prints the fastest time of each, their ratio, and checks that both runs
give the same bits (the roots never fire, so the steps are the same). Also
Scenario.scaled(200) (200 craft, cell lists), where the root functions see
more pairs.
"""

import argparse
import time

import swarmc


def compare(label, none, rtol, repeat):
    """Times `none` and the same scenario under "lose", alternately; prints one line."""
    lose = none.replace(collisions={"model": "lose"})
    best = {"none": float("inf"), "lose": float("inf")}
    results = {}
    for _ in range(repeat):
        for name, sc in (("none", none), ("lose", lose)):
            t0 = time.perf_counter()
            results[name] = swarmc.simulate(sc, rtol=rtol, atol=rtol * 1e-2, outputs=11)
            best[name] = min(best[name], time.perf_counter() - t0)
    same = results["none"].total_fuel.hex() == results["lose"].total_fuel.hex()
    print(f"{label}, rtol {rtol:g}, 11 outputs, best of {repeat}: "
          f"none {best['none'] * 1e3:.2f} ms, lose {best['lose'] * 1e3:.2f} ms, "
          f"ratio lose/none {best['lose'] / best['none']:.3f}; steps {results['lose'].stats['steps']}, "
          f"lost {len(results['lose'].lost)}, same bits: {same}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=31)
    ap.add_argument("--scaled-repeat", type=int, default=3)
    args = ap.parse_args()
    for rtol in (1e-6, 1e-8):
        compare("paper scenario", swarmc.Scenario.paper(), rtol, args.repeat)
    compare("Scenario.scaled(200)", swarmc.Scenario.scaled(200), 1e-8, args.scaled_repeat)


if __name__ == "__main__":
    main()
