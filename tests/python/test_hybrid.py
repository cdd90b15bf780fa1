"""method = "hybrid": the GA, then SLSQP with exact gradients."""

import json
import subprocess

import pytest

import swarmc


def small_scenario(**optimizer):
    """Six craft over 20 s, the formation tolerance loosened (it has not settled by
    then): a sensitivity run takes a fraction of a second, so hybrid reaches its
    local phase quickly."""
    return swarmc.Scenario.paper().replace(
        swarm={"count": 6},
        simulation={"t_final": 20.0},
        constraints={"formation_tolerance": 5.0},
        optimizer={"method": "hybrid", "max_evaluations": 60, "population": 8, "ga_fraction": 0.5,
                   "local_runs": 2, **optimizer},
    )


@pytest.fixture(scope="module")
def hybrid_run():
    return swarmc.optimize(small_scenario(), seed=3, progress=False, threads=1)


def test_deterministic_at_any_thread_count_and_within_budget(hybrid_run):
    again = swarmc.optimize(small_scenario(), seed=3, progress=False, threads=2)
    assert again.history == [dict(h, seconds=g["seconds"]) for h, g in zip(hybrid_run.history, again.history)]
    assert again.fun == hybrid_run.fun and again.x == hybrid_run.x
    assert hybrid_run.nfev <= 60
    # The local phase ran: generations of the searches' points (local_parallel = 2 at most, the
    # population is 8) after the GA's share (30 simulations).
    local = [h for h in hybrid_run.history if h["candidates"] <= 2]
    assert local and local[0]["evaluations"] > 30
    # Both searches ran side by side: their points shared the batches from the first on.
    assert local[0]["candidates"] == 2


def test_feasible_and_at_least_as_low_as_ga_on_the_same_budget(hybrid_run):
    assert hybrid_run.feasible
    ga = swarmc.optimize(small_scenario(method="ga"), seed=3, progress=False)
    assert ga.nfev <= 60
    assert hybrid_run.fun <= ga.fun
    # The reported fuel is x's own, re-simulated (a plain simulation: within the tolerances of the sensitivity run's).
    assert hybrid_run.result.total_fuel == pytest.approx(hybrid_run.fun, rel=1e-5)


def test_the_optimum_is_a_plain_simulation_bit_for_bit(hybrid_run):
    """fun, feasible and the history's best are plain simulations' values (the local phase's
    sensitivity runs integrate on another step sequence): the last generation re-simulates
    the searches' best local_parallel points plainly, inside the budget."""
    plain = swarmc.simulate(small_scenario(), params=hybrid_run.x)
    assert plain.total_fuel.hex() == hybrid_run.fun.hex()
    assert hybrid_run.result.total_fuel.hex() == hybrid_run.fun.hex()
    assert hybrid_run.feasible == (plain.violation == 0.0)
    last = hybrid_run.history[-1]
    assert last["candidates"] <= 2 and last["evaluations"] == hybrid_run.nfev <= 60
    assert "the optimum by plain simulations of the searches' best" in hybrid_run.message
    # The history's incumbent at every generation is a plain simulation's too.
    for h in hybrid_run.history[-4:]:
        assert swarmc.simulate(small_scenario(), params=h["best_x"]).total_fuel.hex() == float(h["best"]).hex()


def test_checkpoint_resumes_at_the_plain_batch(tmp_path, hybrid_run):
    path = tmp_path / "hybrid.ckpt"
    last_local = hybrid_run.history[-2]["generation"]  # the last batch of sensitivity runs
    first = swarmc.optimize(small_scenario(), seed=3, progress=False, checkpoint=path,
                            callback=lambda h: h["generation"] < last_local)
    assert not first.converged and first.ngen == last_local + 1
    resumed = swarmc.optimize(small_scenario(), seed=3, progress=False, checkpoint=path, threads=2)
    assert resumed.fun.hex() == hybrid_run.fun.hex() and resumed.x == hybrid_run.x
    assert resumed.nfev == hybrid_run.nfev and resumed.message == hybrid_run.message


def test_ask_tell_with_gradients_is_the_same_run():
    opt = swarmc.Optimizer(small_scenario(), seed=3)
    saw_gradients = False
    while not opt.done:
        X = opt.ask()
        saw_gradients |= opt.wants_gradients
        f, v, _ = opt.evaluate(X)
        opt.tell(f, v)
    ref = swarmc.optimize(small_scenario(), seed=3, progress=False)
    assert saw_gradients
    assert opt.best_fitness == ref.fun and [h["best"] for h in opt.history] == ref.history_array("best").tolist()


def test_checkpoint_resumes_mid_local_phase(tmp_path, hybrid_run):
    path = tmp_path / "hybrid.ckpt"
    stop_after = next(h["generation"] for h in hybrid_run.history if h["candidates"] <= 2) + 2
    first = swarmc.optimize(small_scenario(), seed=3, progress=False, checkpoint=path,
                            callback=lambda h: h["generation"] < stop_after)
    assert not first.converged
    resumed = swarmc.optimize(small_scenario(), seed=3, progress=False, checkpoint=path)
    assert resumed.fun == hybrid_run.fun and resumed.nfev == hybrid_run.nfev
    assert resumed.history_array("best").tolist() == hybrid_run.history_array("best").tolist()


@pytest.mark.parametrize("options, text", [
    ({"ga_fraction": 1.5}, "optimizer.ga_fraction = 1.5: must be in [0, 1]"),
    ({"local_runs": 0}, "optimizer.local_runs = 0: must be at least 1"),
    ({"local_parallel": 0}, "optimizer.local_parallel = 0: must be at least 1"),
    ({"robust": {}}, "optimizer.method = \"hybrid\": cannot run with [optimizer.robust]"),
])
def test_bad_options(options, text):
    robust = options.pop("robust", None)
    with pytest.raises(ValueError) as info:
        sc = small_scenario(**options).replace(uncertainty={"samples": 4, "launch_position": 0.01})
        swarmc.optimize(sc, progress=False, robust=robust)
    assert text in str(info.value)


def test_collisions_lose_is_refused_before_any_work(tmp_path):
    """Every gradient point would fail (a sensitivity run cannot follow a lost craft): the run is
    refused at once, in Python and on the command line, as a robust one is."""
    sc = small_scenario().replace(collisions={"model": "lose"}, constraints={"max_lost": 1})
    text = 'optimizer.method = "hybrid": cannot run with collisions.model = "lose" (constraints.max_lost = 1)'
    with pytest.raises(ValueError) as info:
        swarmc.Optimizer(sc)
    assert str(info.value).startswith(text)
    calls = []
    with pytest.raises(ValueError):
        swarmc.optimize(sc, progress=False, callback=calls.append)
    assert calls == []  # not one generation
    path = tmp_path / "lose.toml"
    sc.save(path)
    p = subprocess.run(["swarmc_cli", "optimize", str(path)], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and p.stdout == "" and p.stderr == f"swarmc_cli: error: {str(info.value)}\n"
    # The GA runs it: its simulations follow the losses.
    assert swarmc.optimize(sc.replace(optimizer={"method": "ga", "max_evaluations": 16}), progress=False).nfev > 0


def test_cli_optimize_hybrid_matches_python(tmp_path, hybrid_run):
    path = tmp_path / "small.toml"
    small_scenario().save(path)
    out = tmp_path / "result.json"
    p = subprocess.run(["swarmc_cli", "optimize", str(path), "--seed", "3", "--threads", "1", "--json", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    d = json.loads(out.read_text())
    assert d["method"] == "hybrid" and d["fun"] == hybrid_run.fun and d["nfev"] == hybrid_run.nfev


def test_one_search_at_a_time(hybrid_run):
    """local_parallel = 1: the same GA phase, then the searches one after the other, each
    point its own batch (tests/cpp/test_hybrid.cpp checks the first search's points)."""
    alone = swarmc.optimize(small_scenario(local_parallel=1), seed=3, progress=False, threads=2)
    assert alone.nfev <= 60 and alone.feasible
    ga_phase = [h for h in hybrid_run.history if h["candidates"] > 2]
    assert alone.history[:len(ga_phase)] == [dict(h, seconds=g["seconds"]) for h, g in
                                             zip(ga_phase, alone.history)]
    local = alone.history[len(ga_phase):]
    assert local and all(h["candidates"] == 1 for h in local)
