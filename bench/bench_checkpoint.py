"""What a checkpoint after every generation costs: optimize() on the paper
scenario with and without ``checkpoint=``, run alternately in the same
process (the ratio is the figure), and one checkpoint write of the finished
run (its largest state) against the mean generation's wall time; and one
write at the default budget's end (2000 simulations in the cache; the
candidates told analytic values, so no simulation runs).

    python3 bench/bench_checkpoint.py [--evaluations 480] [--repeat 3] [--threads 2]
"""

import argparse
import os
import tempfile
import time

import swarmc


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evaluations", type=int, default=480)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    sc = swarmc.Scenario.paper()
    kwargs = dict(seed=1, progress=False, threads=args.threads, max_evaluations=args.evaluations)
    plain, saved = [], []
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "run.ckpt")
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            a = swarmc.optimize(sc, "ga", **kwargs)
            plain.append(time.perf_counter() - t0)
            if os.path.exists(path):
                os.remove(path)
            t0 = time.perf_counter()
            b = swarmc.optimize(sc, "ga", checkpoint=path, **kwargs)
            saved.append(time.perf_counter() - t0)
            assert b.history_array("best").tobytes() == a.history_array("best").tobytes()
        size = os.path.getsize(path)
        opt = swarmc.Optimizer.resume(path, sc, "ga", seed=1, max_evaluations=args.evaluations)
        writes = timed_writes(opt, path)
        full = swarmc.Optimizer(sc, "ga", seed=1)
        while not full.done:
            X = full.ask()
            full.tell((X ** 2).sum(axis=1), [0.0] * len(X))
        full_writes = timed_writes(full, path)
        full_size = os.path.getsize(path)
    generation = min(plain) / a.ngen
    print(f"ga on the paper scenario, {a.nfev} simulations in {a.ngen} generations, {args.threads} threads; "
          f"fastest of {args.repeat}")
    print(f"  without checkpoint   {min(plain):8.3f} s")
    print(f"  with checkpoint      {min(saved):8.3f} s   ratio {min(saved) / min(plain):.3f}")
    print(f"  one write of the last state ({size / 1024:.0f} KiB): {1e3 * min(writes):.2f} ms = "
          f"{100 * min(writes) / generation:.1f} % of a mean generation ({1e3 * generation:.1f} ms)")
    print(f"  one write at {full.evaluations} simulations ({full_size / 1024:.0f} KiB): {1e3 * min(full_writes):.2f} ms")


def timed_writes(opt, path, repeat=20):
    """The wall times of `repeat` checkpoint writes of opt's state."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        opt.save_checkpoint(path)
        times.append(time.perf_counter() - t0)
    return times


if __name__ == "__main__":
    main()
