"""How long Ctrl-C takes to stop each long phase on the stochastic paper
scenario: a SIGINT to a subprocess in the middle of an ensemble, a
validation ensemble and a robust optimisation's generation (which then
returns its best so far), timed from the signal to the KeyboardInterrupt in
the subprocess (to optimize()'s return, which re-evaluates the initial set
and the incumbent: 32 simulations), and to the end of the process; the
median of --repeat runs each.

    python3 bench/bench_interrupt.py [--repeat 5] [--threads 2]
"""

import argparse
import signal
import statistics
import subprocess
import sys
import textwrap
import time

PRELUDE = "import time\n"
PHASES = {
    "ensemble (100,000 samples)": """
        import swarmc
        from swarmc.robust import stochastic_paper
        sc = stochastic_paper()
        print("ready", flush=True)
        try:
            swarmc.ensemble(sc, samples=100000, threads=THREADS, progress=False)
        except KeyboardInterrupt:
            print("stopped", time.monotonic(), flush=True)
        """,
    "validation (out_of_sample, 100,000 samples)": """
        from swarmc.robust import out_of_sample, stochastic_paper
        sc = stochastic_paper()
        print("ready", flush=True)
        try:
            out_of_sample(sc, samples=100000, threads=THREADS)
        except KeyboardInterrupt:
            print("stopped", time.monotonic(), flush=True)
        """,
    "robust ga generation (8 x 16 samples)": """
        import swarmc
        from swarmc.robust import stochastic_paper
        swarmc.optimize(stochastic_paper(), "ga", population=8, max_evaluations=10**6, threads=THREADS,
                        robust={"samples": 16, "validation_samples": 0}, progress=False,
                        callback=lambda r: print("ready", flush=True))
        print("stopped", time.monotonic(), flush=True)
        """,
}


def latency(code: str, delay: float) -> tuple[float, float]:
    """(seconds from SIGINT to the child's "stopped" line, to its end)."""
    child = subprocess.Popen([sys.executable, "-c", PRELUDE + textwrap.dedent(code)], stdout=subprocess.PIPE,
                             text=True)
    while child.stdout.readline().strip() != "ready":
        pass
    time.sleep(delay)
    sent = time.monotonic()  # CLOCK_MONOTONIC, the child's clock too
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=120)
    ended = time.monotonic()
    stopped = [float(line.split()[1]) for line in out.splitlines() if line.startswith("stopped ")]
    return stopped[0] - sent, ended - sent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    print(f"{'phase':40s} {'to the stop [s]':>26s} {'to the exit [s]':>26s}")
    for name, code in PHASES.items():
        runs = [latency(code.replace("THREADS", str(args.threads)), 0.5 + 0.1 * k) for k in range(args.repeat)]
        cells = []
        for times in zip(*runs):
            cells.append(f"{statistics.median(times):.3f} ({min(times):.3f}-{max(times):.3f})")
        print(f"{name:40s} {cells[0]:>26s} {cells[1]:>26s}")

if __name__ == "__main__":
    main()
