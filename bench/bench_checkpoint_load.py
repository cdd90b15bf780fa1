"""What loading a checkpoint costs as its history grows: ga on the paper
scenario (16 candidates a generation) told analytic values up to G
generations, saved, then resumed (Optimizer.resume: the file read, parsed,
checked and restored); the fastest of --repeat loads, wall and CPU time
(the CPU time is the steadier figure on a shared machine). Linear loading
keeps the cost per generation flat.

    python3 bench/bench_checkpoint_load.py [--generations 1000 2500 5000 10000] [--repeat 3]
"""

import argparse
import os
import tempfile
import time

import numpy as np

import swarmc


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--generations", type=int, nargs="+", default=[1000, 2500, 5000, 10000])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    sc = swarmc.Scenario.paper()
    kwargs = dict(seed=1, population=16, max_evaluations=10 ** 9)
    print(f"{'generations':>11} {'simulations':>11} {'MB':>6} {'load [s]':>9} {'CPU [s]':>8} {'per generation [ms]':>20}")
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "run.ckpt")
        opt = swarmc.Optimizer(sc, "ga", **kwargs)
        rng = np.random.default_rng(1)
        for target in sorted(args.generations):
            while opt.generations < target:
                X = opt.ask()
                opt.tell((X ** 2).sum(axis=1) + rng.random(len(X)), np.zeros(len(X)))
            opt.save_checkpoint(path)
            loads, cpu = [], []
            for _ in range(args.repeat):
                t0, c0 = time.perf_counter(), time.process_time()
                resumed = swarmc.Optimizer.resume(path, sc, "ga", **kwargs)
                loads.append(time.perf_counter() - t0)
                cpu.append(time.process_time() - c0)
                assert resumed.generations == target
            print(f"{target:>11} {opt.evaluations:>11} {os.path.getsize(path) / 1e6:>6.1f} {min(loads):>9.3f} "
                  f"{min(cpu):>8.3f} {1e3 * min(loads) / target:>20.3f}")


if __name__ == "__main__":
    main()
