"""Ctrl-C reaches every long phase on the paper scenario (its stochastic
version, 17 ms a simulation): an ensemble, a validation ensemble, a robust
optimisation's generation (keeping the best so far), hybrid's gradient batches,
a robust run's final validation (returning the run without it), the robust job,
and the CLI's ensemble, robust generation and validation. Each test sends a real SIGINT to a subprocess in the middle
of work that would run for minutes and times how long it takes to stop: to
the KeyboardInterrupt (or the result) in the subprocess where it can print
the time, else to the end of the process.

The engine asks for Ctrl-C every 20 ms of a simulation and hands the stop to
every thread (simulate/batch.hpp): stopping takes a few tens of ms on an idle
machine (BENCHMARKS.md#bench-interrupt). The bound leaves room for a loaded CI machine; a
check once every tenth of the samples (the earlier ensembles) took 4 s to
react to 3,000 samples and never to 100,000 within the bound."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import swarmc
from swarmc import robust

# The venv's swarmc_cli (its hand-over runs the interpreter running the tests), else the one on PATH.
_HERE = os.path.join(os.path.dirname(sys.executable), "swarmc_cli")
CLI = _HERE if os.path.exists(_HERE) else "swarmc_cli"

STOPPED_WITHIN = 2.5  # seconds from SIGINT to the stop (a loaded 2-core machine took up to 1 s)


def interrupted(args, wait_for="ready", delay=1.0):
    """Runs args, waits for a stdout line starting with `wait_for` and `delay` seconds more,
    sends SIGINT; (seconds from the signal to the child's "stopped AT" line, or else to its
    end; return code, stdout after the line, stderr)."""
    child = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        while True:
            line = child.stdout.readline()
            assert line, f"ended before {wait_for!r}: {child.stderr.read()}"
            if line.startswith(wait_for):
                break
        time.sleep(delay)
        assert child.poll() is None, "finished before the signal: make its work longer"
        sent = time.monotonic()  # CLOCK_MONOTONIC: the same clock in the child
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=120)
        ended = time.monotonic()
        stops = [float(w.split()[1]) for w in out.splitlines() if w.startswith("stopped ")]
        return (stops[0] if stops else ended) - sent, child.returncode, out, err
    finally:
        child.kill()


def python(code):
    return [sys.executable, "-c", textwrap.dedent(code)]


def stopping(call):
    """Seconds from SIGINT to the KeyboardInterrupt of `call` (one line of Python, on the
    stochastic paper scenario `sc`), which would run for minutes."""
    seconds, code, out, err = interrupted(python(f"""
        import time
        import swarmc
        from swarmc.robust import out_of_sample, stochastic_paper
        sc = stochastic_paper()
        print("ready", flush=True)
        try:
            {call}
            print("finished")
        except KeyboardInterrupt:
            print("stopped", time.monotonic())
        """))
    assert code == 0 and "finished" not in out, err
    return seconds


@pytest.mark.parametrize("progress", [False, True])
def test_ctrl_c_stops_a_long_ensemble(progress):
    # 100,000 samples: 15 minutes on two threads.
    assert stopping(f"swarmc.ensemble(sc, samples=100000, threads=2, progress={progress})") < STOPPED_WITHIN


def test_ctrl_c_stops_a_validation_ensemble():
    assert stopping("out_of_sample(sc, samples=100000, threads=2)") < STOPPED_WITHIN


def test_ctrl_c_in_a_robust_generation_keeps_the_best_so_far():
    # 8 candidates x 16 training samples: about a second a generation on two threads; the signal
    # lands inside generation 1, whose batch is dropped.
    seconds, code, out, err = interrupted(python("""
        import json, time, swarmc
        from swarmc.robust import stochastic_paper
        r = swarmc.optimize(stochastic_paper(), "ga", population=8, max_evaluations=10**6, threads=2,
                            robust={"samples": 16, "validation_samples": 0}, progress=False,
                            callback=lambda rec: print("generation", rec["generation"], flush=True))
        print("stopped", time.monotonic())
        print(json.dumps({"message": r.message, "fun": r.fun, "ngen": r.ngen, "nfev": r.nfev}))
        """), wait_for="generation 0", delay=0.2)
    assert code == 0, err
    r = json.loads(out.splitlines()[-1])
    last = r["ngen"] - 1
    assert r["message"] == f"interrupted (Ctrl-C) after generation {last}"
    assert r["nfev"] >= 8 * 16 and r["nfev"] % 16 == 0 and r["fun"] > 0  # whole generations only
    # The result re-evaluates the initial set and the incumbent on the training samples (32 simulations).
    assert seconds < STOPPED_WITHIN + 1.0


def test_ctrl_c_ends_the_robust_job_in_its_validation(tmp_path):
    # The job starts with the initial set's 500 validation samples (several seconds).
    seconds, code, out, err = interrupted([sys.executable, "-u", "-m", "swarmc.robust", "--variant", "paper",
                                           "--out", str(tmp_path / "out")], wait_for="", delay=1.0)
    assert code == robust.INTERRUPTED
    assert err.strip().splitlines()[-1] == "python -m swarmc.robust: error: interrupted"
    assert seconds < STOPPED_WITHIN


def test_an_interrupted_optimisation_ends_the_robust_job_with_its_best_so_far(capsys):
    # What the job does when Ctrl-C stops one of its optimisations (here the callback raises it,
    # as Python's handler does): it prints the best so far and stops instead of validating.
    sc = robust.stochastic_paper().replace(simulation={"t_final": 20.0, "rtol": 1e-6, "atol": 1e-8},
                                           constraints={"formation_tolerance": 5.0})

    def ctrl_c(record):
        if record["generation"] == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        robust._optimized("nominal ga", sc, seed=1, population=4, max_evaluations=100, callback=ctrl_c)
    line = capsys.readouterr().out.strip()
    assert line.startswith("nominal ga: interrupted (Ctrl-C) after generation 1; the best so far: fuel ")
    assert "C_h=" in line


def test_ctrl_c_stops_the_clis_ensemble(tmp_path):
    path = tmp_path / "dispersed.toml"
    robust.stochastic_paper().save(path)
    seconds, code, out, err = interrupted(["sh", "-c", f"echo ready; exec swarmc_cli ensemble {path} "
                                                       "--samples 100000 --threads 2"])
    assert code == 130 and err.strip() == "swarmc_cli: error: interrupted"
    assert seconds < STOPPED_WITHIN


def test_an_uninterrupted_ensemble_is_unchanged_by_the_checks():
    # The stop checks read the clock, never the numbers: the same bits as the samples run one by one.
    sc = robust.stochastic_paper().replace(simulation={"t_final": 10.0})
    e = swarmc.ensemble(sc, samples=6, threads=2, progress=False)
    for k in range(6):
        assert e.fuel[k] == swarmc.simulate(e.scenario(k)).total_fuel


# --- hybrid's gradient batches ------------------------------------------------------------------

# The paper swarm over a long horizon (5,000 s) at a tight tolerance: a sensitivity run by its seven
# free parameters takes about 10 s (a plain run 0.3 s), so a gradient batch of two on two threads
# runs for about 10 s; before the batch stop reached it, Ctrl-C took effect only after the batch.
HYBRID = """
    import time, swarmc
    sc = swarmc.Scenario.paper().replace(simulation={{"t_final": {t_final}, "rtol": 1e-10, "atol": 1e-12}})
"""


def test_ctrl_c_stops_a_gradient_batch_of_the_ask_tell_interface():
    # The GA phase told made-up values (no simulation), then the first gradient batch: local_parallel = 2
    # sensitivity runs, run with evaluate() as swarmc's own evaluator.
    stop, code, out, err = interrupted(python(HYBRID.format(t_final=5000.0) + """
    o = swarmc.Optimizer(sc, "hybrid", seed=1, population=4, max_evaluations=40, ga_fraction=0.1)
    while not o.wants_gradients:
        X = o.ask()
        o.tell(X.sum(axis=1), [0.0] * len(X))
    X = o.ask()
    print("ready", len(X), flush=True)
    try:
        o.evaluate(X, threads=2)
        print("finished")
    except KeyboardInterrupt:
        print("stopped", time.monotonic())
    """))
    assert code == 0 and "finished" not in out, err
    assert stop < STOPPED_WITHIN


def test_ctrl_c_in_hybrid_s_local_phase_keeps_the_ga_s_best():
    seconds, code, out, err = interrupted(python(HYBRID.format(t_final=5000.0) + """
    import json
    r = swarmc.optimize(sc, "hybrid", seed=1, population=4, max_evaluations=40, ga_fraction=0.1, threads=2,
                        progress=False, callback=lambda rec: print("generation", rec["generation"], flush=True))
    print("stopped", time.monotonic())
    print(json.dumps({"message": r.message, "ngen": r.ngen, "nfev": r.nfev, "fun": r.fun,
                      "ga_best": r.history[0]["best"]}))
    """), wait_for="generation 0", delay=1.0)
    assert code == 0, err
    r = json.loads(out.splitlines()[-1])
    # Generation 0 is the GA's four candidates (its share of 40); the signal lands in the first gradient batch.
    assert r["message"] == "interrupted (Ctrl-C) after generation 0" and r["ngen"] == 1 and r["nfev"] == 4
    assert r["fun"] == r["ga_best"]
    # The result re-simulates the initial set and the incumbent (two plain runs of the long horizon).
    assert seconds < STOPPED_WITHIN + 2.0


# --- a robust run's final validation, and the CLI's robust runs ----------------------------------

# One generation of four candidates on four training samples (the whole budget), then a validation
# ensemble of 100,000 samples (half an hour on two threads).
ROBUST_RUN = dict(population=4, max_evaluations=16, samples=4, validation_samples=100000)


def test_ctrl_c_in_optimize_s_final_validation_returns_the_result_without_it():
    seconds, code, out, err = interrupted(python("""
        import json, time, swarmc
        from swarmc.robust import stochastic_paper
        r = swarmc.optimize(stochastic_paper(), "ga", seed=1, population={population},
                            max_evaluations={max_evaluations}, threads=2, progress=False,
                            robust={{"samples": {samples}, "validation_samples": {validation_samples}}},
                            callback=lambda rec: print("generation", rec["generation"], flush=True))
        print("stopped", time.monotonic())
        print(json.dumps({{"message": r.message, "validation": r.validation, "ngen": r.ngen, "fun": r.fun,
                          "best": r.history[-1]["best"], "saved": r.to_dict()["validation"]}}))
        """.format(**ROBUST_RUN)), wait_for="generation 0", delay=1.0)
    assert code == 0, err
    r = json.loads(out.splitlines()[-1])
    assert r["message"].startswith("simulation budget used (16 of max_evaluations = 16")
    assert r["message"].endswith("; validation interrupted (Ctrl-C)")
    assert r["validation"] is None and r["saved"] is None
    assert r["ngen"] == 1 and r["fun"] == r["best"]  # the run itself is whole
    assert seconds < STOPPED_WITHIN


def robust_cli(tmp_path, **robust_keys):
    """The CLI's robust optimisation of the stochastic paper scenario (its [optimizer.robust] by --set)."""
    path = tmp_path / "dispersed.toml"
    robust.stochastic_paper().save(path)
    keys = [f"--set=optimizer.robust.{k}={v}" for k, v in robust_keys.items()]
    return [CLI, "optimize", str(path), "--method", "ga", "--seed", "1", "--threads", "2", *keys,
            "--json", str(tmp_path / "out.json")]


def test_ctrl_c_stops_the_clis_robust_generation_with_the_best_so_far(tmp_path):
    # Eight candidates on 96 training samples: several seconds a generation; the signal lands in generation 1.
    args = robust_cli(tmp_path, samples=96, validation_samples=0) + ["--population", "8", "--max-evaluations",
                                                                     str(8 * 96 * 100)]
    seconds, code, out, err = interrupted(args, wait_for="gen    0", delay=0.3)
    assert code == 130 and err == "", err
    with open(tmp_path / "out.json") as f:
        r = json.load(f)
    assert r["message"] == "interrupted after generation 0" and r["ngen"] == 1 and r["nfev"] == 8 * 96
    assert out.startswith("ga: interrupted after generation 0\n") and r["fun"] == r["history"][0]["best"]
    assert seconds < STOPPED_WITHIN


def test_ctrl_c_stops_the_clis_robust_validation_and_keeps_the_run(tmp_path):
    args = robust_cli(tmp_path, samples=ROBUST_RUN["samples"], validation_samples=ROBUST_RUN["validation_samples"])
    args += ["--population", str(ROBUST_RUN["population"]), "--max-evaluations", str(ROBUST_RUN["max_evaluations"])]
    seconds, code, out, err = interrupted(args, wait_for="gen    0", delay=1.0)
    assert code == 130 and err == "", err
    with open(tmp_path / "out.json") as f:
        r = json.load(f)
    # What Python's optimize() returns for the same interruption: the run whole, no validation.
    assert r["message"].startswith("simulation budget used (16 of max_evaluations = 16")
    assert r["message"].endswith("; validation interrupted (Ctrl-C)")
    assert r["validation"] is None and r["ngen"] == 1
    assert out.startswith(f"ga: {r['message']}\n") and "validation (" not in out
    assert "\nfuel " in out and r["fun"] == r["history"][0]["best"]  # the optimum's lines, as after a whole run
    assert seconds < STOPPED_WITHIN
