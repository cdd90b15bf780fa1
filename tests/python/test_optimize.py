import json
import math
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import swarmc
import swarmc.plot
from numpy_baseline import simulate_numpy


def short_scenario(**optimizer):
    """The paper's setting over 20 s (a short simulation); the formation has
    not settled by then, so its tolerance is loosened to leave feasible candidates."""
    return swarmc.Scenario.paper().replace(
        simulation={"t_final": 20.0, "rtol": 1e-6, "atol": 1e-8, "outputs": 21},
        constraints={"formation_tolerance": 5.0},
        optimizer=optimizer,
    )


@pytest.fixture(scope="module")
def paper_ga():
    return swarmc.optimize(swarmc.Scenario.paper(), "paper-ga", seed=1, progress=False)


def test_reported_fuel_is_the_fuel_of_x(paper_ga):
    res = paper_ga
    assert res.method == "paper-ga" and res.feasible and res.violation == 0.0
    assert set(res.x) == {"a", "b", "c", "C_h", "C_e", "L_e", "r"}
    # The same engine, fresh, with the scenario's outputs: bit for bit.
    fresh = swarmc.simulate(swarmc.Scenario.paper(), params=res.x)
    assert fresh.total_fuel == res.fun == res.result.total_fuel
    assert fresh.feasible and res.result.feasible
    assert res.cut == pytest.approx(1 - res.fun / fresh.total_fuel * fresh.total_fuel / res.initial.total_fuel)
    assert res.cut > 0.3  # the paper-ga cut measured on seed 1 is 37.5% (BENCHMARKS.md#bench-optimisers)
    # Bounds hold.
    for name, (lo, hi) in swarmc.Scenario.paper().optimizer["bounds"].items():
        assert lo <= res.x[name] <= hi


def test_optimum_agrees_with_an_independent_implementation(paper_ga):
    """x re-simulated by the numpy/scipy implementation (DOP853 at 1e-10) agrees
    with swarmc at a tight tolerance to 1e-7, and the reported fuel (at the
    scenario's rtol 1e-8) is within the 1e3 x rtol global-error allowance that
    the convergence tests justify (measured here: 1.7e-6)."""
    sc = swarmc.Scenario.paper().with_parameters(paper_ga.x)
    work, _ = simulate_numpy(sc, rtol=1e-10, atol=1e-12, method="DOP853")
    tight = swarmc.simulate(sc, rtol=1e-11, atol=1e-13).total_fuel
    assert tight == pytest.approx(work, rel=1e-7)
    assert paper_ga.fun == pytest.approx(work, rel=1e3 * sc.simulation["rtol"])


def test_history_records(paper_ga):
    h = paper_ga.history
    assert len(h) == paper_ga.ngen and h[-1]["evaluations"] == paper_ga.nfev
    # Five candidates a generation; repeated ones are looked up, not simulated again.
    assert all(r["candidates"] == 5 for r in h) and paper_ga.nfev <= 5 * paper_ga.ngen
    best = paper_ga.history_array("best")
    assert np.all(np.diff(best) <= 0)  # the incumbent never gets worse
    assert best[-1] == paper_ga.fun and h[-1]["best_x"] == paper_ga.x
    assert all(r["worst"] >= r["mean"] for r in h)
    assert paper_ga.converged and "equally fit" in paper_ga.message
    d = json.loads(json.dumps(paper_ga.to_dict(), allow_nan=False))
    assert d["fun"] == paper_ga.fun and d["ngen"] == paper_ga.ngen


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_ga_cuts_the_paper_fuel_by_60_percent_within_2000_simulations(seed):
    """The issue's target. The run stops once the cut is reached (the full runs
    are in bench/bench_optimize.py)."""
    sc = swarmc.Scenario.paper()
    f0 = swarmc.simulate(sc).total_fuel

    def reached(record):
        return not (record["best_violation"] == 0 and record["best"] <= 0.4 * f0)

    res = swarmc.optimize(sc, "ga", seed=seed, callback=reached, progress=False)
    assert res.feasible
    assert res.fun <= 0.4 * f0
    assert res.nfev <= 2000
    assert res.result.total_fuel == res.fun


def test_same_seed_same_history_at_any_thread_count():
    runs = [swarmc.optimize(short_scenario(max_evaluations=64), "ga", seed=9, threads=t, progress=False)
            for t in (1, 2, 2)]
    for other in runs[1:]:
        assert other.history_array("best").tolist() == runs[0].history_array("best").tolist()
        assert other.history_array("mean").tolist() == runs[0].history_array("mean").tolist()
        assert other.x == runs[0].x
    different = swarmc.optimize(short_scenario(max_evaluations=64), "ga", seed=10, progress=False)
    assert different.history_array("mean").tolist() != runs[0].history_array("mean").tolist()


def test_ask_tell_from_python_gives_the_same_run_as_optimize():
    sc = short_scenario(max_evaluations=48)
    opt = swarmc.Optimizer(sc, "paper-ga", seed=4)
    assert opt.names == ["a", "b", "c", "C_h", "C_e", "L_e", "r"]
    while not opt.done:
        X = opt.ask()
        if len(X) == 0:
            break
        assert X.shape[1] == 7 and 1 <= len(X) <= 5  # repeats are not asked again
        assert np.all(X >= opt.lower) and np.all(X <= opt.upper)
        f, v, errors = opt.evaluate(X)
        opt.tell(f, v)
    res = swarmc.optimize(sc, "paper-ga", seed=4, progress=False)
    assert opt.best_x == res.x and opt.best_fitness == res.fun
    assert [h["best"] for h in opt.history] == res.history_array("best").tolist()
    assert "swarmc.Optimizer('paper-ga'" in repr(opt)


@pytest.mark.parametrize("method", ["ga", "paper-ga"])
def test_the_documented_ask_tell_loop_ends_cleanly(method):
    """Issue 12: done turns true with the tell() that ends the run, so the loop
    needs no empty-batch check, and it gives optimize()'s run."""
    sc = short_scenario(max_evaluations=45)
    opt = swarmc.Optimizer(sc, method, seed=3)
    while not opt.done:
        X = opt.ask()
        assert len(X) > 0
        f, v, errors = opt.evaluate(X)
        opt.tell(f, v)
    assert len(opt.ask()) == 0
    res = swarmc.optimize(sc, method, seed=3, progress=False)
    assert opt.best_x == res.x and opt.best_fitness == res.fun and opt.message == res.message
    assert [h["best"] for h in opt.history] == res.history_array("best").tolist()


def test_an_infinite_fitness_is_a_failed_candidate():
    opt = swarmc.Optimizer(short_scenario(), "paper-ga", seed=1)
    assert len(opt.ask()) == 5
    opt.tell([5.0, math.inf, -math.inf, math.nan, 4.0], [0.0] * 5)
    assert opt.failures == 3 and opt.best_fitness == 4.0


def test_paper_ga_tolerance_follows_model_v2():
    """docs/model.md#model-paper-ga: tolerance 1e-6, so the population is not called equally fit
    while low-order bit flips still change the fuel (seed 2 stops after 7
    generations with v1's 1e-3; over seeds 1-10 no 1e-3 run went past 24)."""
    res = swarmc.optimize(swarmc.Scenario.paper(), "paper-ga", seed=2, progress=False)
    assert res.converged and res.ngen > 24 and res.feasible
    v1 = swarmc.optimize(swarmc.Scenario.paper(), "paper-ga", seed=2, tolerance=1e-3, progress=False)
    assert v1.converged and v1.ngen == 7


def test_options_from_the_table_and_keywords():
    sc = short_scenario(method="paper-ga", population=6, bits=8, max_generations=3)
    res = swarmc.optimize(sc, progress=False)
    assert res.method == "paper-ga" and res.ngen <= 3 and res.history[0]["candidates"] == 6
    assert 6 < res.nfev <= 6 * res.ngen
    # Keywords override the table.
    res = swarmc.optimize(sc, population=4, max_generations=2, progress=False)
    assert res.ngen == 2 and res.nfev <= 8 and "max_generations = 2" in res.message
    # The genes are 8-bit: every value is on the 255-step grid of its bounds.
    for name, (lo, hi) in sc.optimizer["bounds"].items():
        k = (res.x[name] - lo) / (hi - lo) * 255
        assert k == pytest.approx(round(k), abs=1e-9)
    # bounds= gives the free set.
    res = swarmc.optimize(sc, bounds={"C_h": (0.1, 2.0), "r": [8, 12]}, max_generations=2, progress=False)
    assert set(res.x) == {"C_h", "r"}
    assert res.scenario.parameter("C_h") == res.x["C_h"]
    assert res.scenario.parameter("a") == 1.0


def test_a_failing_candidate_is_infeasible_and_the_run_completes():
    sc = short_scenario(method="paper-ga", max_generations=6, bounds={"C_h": [0.1, 1e4]})
    res = swarmc.optimize(sc, max_steps=3000, progress=False)
    assert res.nfail > 0 and "too much work" in res.failure
    assert res.feasible and math.isfinite(res.fun)
    assert sum(h["failed"] for h in res.history) == res.nfail
    assert res.result.total_fuel == res.fun


def test_callback_can_stop_and_progress_bar_shows(capsys):
    seen = []
    res = swarmc.optimize(short_scenario(), "ga", callback=lambda r: seen.append(r) or False, progress=True)
    assert res.ngen == 1 and len(seen) == 1 and "stopped by the caller" in res.message
    assert "sim" in capsys.readouterr().err


def test_ctrl_c_stops_between_generations_with_the_best_so_far():
    sc = short_scenario(max_evaluations=100000)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.perf_counter()
    try:
        res = swarmc.optimize(sc, "ga", progress=False)
    finally:
        timer.cancel()
    assert time.perf_counter() - t0 < 10
    assert "interrupted" in res.message and not res.converged
    assert 0 < res.nfev < 100000 and math.isfinite(res.fun)


def test_the_gil_is_released_while_a_generation_runs():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    th = threading.Thread(target=count)
    th.start()
    swarmc.optimize(short_scenario(max_evaluations=32), "ga", threads=1, progress=False)
    stop.set()
    th.join()
    assert len(ticks) > 20


@pytest.mark.parametrize("kwargs, exc, text", [
    ({"method": "nope"}, ValueError, 'optimizer.method = "nope"'),
    ({"method": 3}, TypeError, "method = 3"),
    ({"population": 1}, ValueError, "optimizer.population = 1"),
    ({"population": 2.5}, TypeError, "optimizer.population"),
    ({"bits": 40}, ValueError, "optimizer.bits = 40"),
    ({"mutation_rate": 1.5}, ValueError, "optimizer.mutation_rate = 1.5"),
    ({"elitism": 20}, ValueError, "optimizer.elitism = 20: must be in [0, population = 16]"),
    ({"max_evaluations": 3}, ValueError, "optimizer.max_evaluations = 3"),
    ({"seed": -1}, ValueError, "optimizer.seed = -1"),
    ({"seed": "one"}, TypeError, "optimizer.seed"),
    ({"colour": "red"}, ValueError, "optimizer.colour"),
    ({"bounds": {"q": [0, 1]}}, ValueError, "optimizer.bounds.q"),
    ({"bounds": {"C_h": [2, 1]}}, ValueError, "optimizer.bounds.C_h = [2.0, 1.0]"),
    ({"bounds": {"L_e": [0, 1]}}, ValueError, "optimizer.bounds.L_e = [0.0, 1.0]: L_e must be positive"),
    ({"bounds": {"r": [11, 15]}}, ValueError, "potential.r = 10.0: the initial set lies outside"),
    ({"bounds": {}}, ValueError, "optimizer.bounds"),
    ({"bounds": [1, 2]}, TypeError, "bounds = [1, 2]"),
    ({"threads": 0}, ValueError, "threads = 0"),
    ({"callback": 5}, TypeError, "callback = 5"),
    ({"progress": "yes"}, TypeError, "progress = 'yes'"),
    ({"max_steps": 1.5}, TypeError, "max_steps = 1.5"),
])
def test_bad_optimizer_input(kwargs, exc, text):
    with pytest.raises(exc, match=None) as info:
        swarmc.optimize(swarmc.Scenario.paper(), **kwargs)
    assert text in str(info.value)


def test_cli_optimize_matches_python(tmp_path):
    path = tmp_path / "short.toml"
    sc = short_scenario(method="paper-ga", max_generations=4)
    sc.save(path)
    out = tmp_path / "result.json"
    p = subprocess.run(["swarmc_cli", "optimize", str(path), "--seed", "2", "--json", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    d = json.loads(out.read_text())
    res = swarmc.optimize(sc, seed=2, progress=False)
    assert d["fun"] == res.fun and d["x"] == res.x and d["ngen"] == res.ngen and d["nfev"] == res.nfev
    assert [h["best"] for h in d["history"]] == res.history_array("best").tolist()
    assert sum(line.startswith("gen ") for line in p.stdout.splitlines()) == res.ngen
    assert "cut" in p.stdout and "feasible" in p.stdout
    # --generations and --method override the file.
    p = subprocess.run(["swarmc_cli", "optimize", str(path), "--method", "ga", "--generations", "2", "--quiet"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "max_generations = 2 reached" in p.stdout


@pytest.mark.parametrize("args, text", [
    (["--population", "1"], "optimizer.population = 1"),
    (["--method", "nope"], 'optimizer.method = "nope"'),
    (["--seed", "x"], "--seed"),
    (["--bits", "0"], "optimizer.bits = 0"),
    (["--threads", "-2"], "--threads = -2"),
])
def test_cli_optimize_bad_input(tmp_path, args, text):
    out = tmp_path / "r.json"
    p = subprocess.run(["swarmc_cli", "optimize", "scenarios/paper.toml", *args, "--json", str(out)],
                       capture_output=True, text=True, timeout=60,
                       cwd=os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    assert p.returncode == 2
    assert p.stderr.count("\n") == 1 and text in p.stderr
    assert not out.exists()


def test_optimisation_plots(paper_ga):
    from matplotlib.figure import Figure

    assert isinstance(swarmc.plot.convergence(paper_ga), Figure)
    fig = swarmc.plot.comparison(paper_ga)
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    with pytest.raises(ValueError):
        swarmc.plot.convergence()
