"""paper-ga over seeds 1-10 side by side (swarmc.optimize_many) against one run
after another (swarmc.optimize), in the same process, alternately; each run
checked bit for bit against its sequential twin.

    OMP_NUM_THREADS=2 python3 bench/bench_optimize_many.py [--seeds 10] [--rounds 2]
"""

import argparse
import time

import swarmc


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--rounds", type=int, default=2)
    args = ap.parse_args()
    sc = swarmc.Scenario.paper()
    seeds = list(range(1, args.seeds + 1))
    best_one, best_many = float("inf"), float("inf")
    for _ in range(args.rounds):
        t = time.perf_counter()
        one = [swarmc.optimize(sc, "paper-ga", seed=s, threads=2, progress=False) for s in seeds]
        best_one = min(best_one, time.perf_counter() - t)
        t = time.perf_counter()
        many = swarmc.optimize_many(sc, "paper-ga", seeds=seeds, threads=2, progress=False)
        best_many = min(best_many, time.perf_counter() - t)
        assert all(a.x == b.x and a.fun == b.fun and a.ngen == b.ngen for a, b in zip(one, many))
    sims = sum(r.nfev for r in one)
    print(f"paper-ga seeds 1-{args.seeds}: {sims} simulations; one after another {best_one:.2f} s, "
          f"side by side {best_many:.2f} s: {best_one / best_many:.2f}x (best of {args.rounds}; bit for bit)")


if __name__ == "__main__":
    main()
