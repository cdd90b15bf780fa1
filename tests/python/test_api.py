"""The Python layer's own promises: one version, pickling, results that wrap
the engine's summary, callbacks by truth value, ask/tell into a result."""

import copy
import os
import math
import pickle
import subprocess
import tomllib

import numpy as np
import pytest

import swarmc
import swarmc.plot


def short_scenario(**optimizer):
    return swarmc.Scenario.paper().replace(
        simulation={"t_final": 20.0, "rtol": 1e-6, "atol": 1e-8, "outputs": 21},
        constraints={"formation_tolerance": 5.0},
        optimizer=optimizer,
    )


def test_one_version_everywhere():
    with open("pyproject.toml", "rb") as f:
        declared = tomllib.load(f)["project"]["version"]
    assert swarmc.__version__ == declared
    p = subprocess.run(["swarmc_cli", "--version"], capture_output=True, text=True, timeout=30)
    assert p.returncode == 0 and p.stdout.strip() == declared


def test_bare_cli_prints_its_help():
    p = subprocess.run(["swarmc_cli"], capture_output=True, text=True, timeout=30)
    assert p.returncode == 0
    assert "Usage: swarmc_cli" in p.stdout and "simulate" in p.stdout and "optimize" in p.stdout


def test_scenario_pickles_and_deep_copies():
    sc = swarmc.Scenario.paper().replace(potential={"C_h": 0.7}, swarm={"count": 7})
    assert pickle.loads(pickle.dumps(sc)) == sc
    assert copy.deepcopy(sc) == sc and copy.copy(sc) == sc


def test_paper_scenario_is_the_packaged_file():
    assert swarmc.Scenario.paper() == swarmc.Scenario.load("scenarios/paper.toml")


def test_result_attributes_are_the_engine_summary():
    sc = swarmc.Scenario.paper().replace(simulation={"t_final": 10.0, "outputs": 11})
    r = swarmc.simulate(sc)
    s = r.summary()  # JSON-ready: the same keys, inf as None
    for key, value in s.items():
        mine = getattr(r, key)
        if isinstance(mine, np.ndarray):
            np.testing.assert_array_equal(mine, np.array(value))
        elif isinstance(mine, tuple):
            assert list(mine) == value
        elif key != "stats":
            assert mine == value
    assert r.min_separation_pair == tuple(s["min_separation_pair"])
    np.testing.assert_array_equal(r.fuel[-1], r.fuel_per_craft)
    assert r.fuel_per_craft.sum() == pytest.approx(r.total_fuel, rel=1e-12)


@pytest.mark.parametrize("stop", [False, np.False_, 0, ""])
def test_a_falsy_callback_result_stops_and_none_continues(stop):
    res = swarmc.optimize(short_scenario(), "ga", callback=lambda r: stop, progress=False)
    assert res.ngen == 1 and "stopped by the caller" in res.message
    res = swarmc.optimize(short_scenario(max_evaluations=40), "ga", callback=lambda r: None, progress=False)
    assert res.ngen > 1


def test_ask_tell_becomes_the_same_result_as_optimize():
    sc = short_scenario(max_evaluations=40)
    opt = swarmc.Optimizer(sc, "ga", seed=3)
    while not opt.done:
        X = opt.ask()
        f, v, _ = opt.evaluate(X)
        opt.tell(f, v)
    mine = opt.result()
    ref = swarmc.optimize(sc, "ga", seed=3, progress=False)
    for key in ("method", "x", "fun", "feasible", "violation", "nfev", "ngen", "nfail", "converged", "message"):
        assert getattr(mine, key) == getattr(ref, key), key
    assert [h["best"] for h in mine.history] == [h["best"] for h in ref.history]
    assert mine.result.total_fuel == ref.fun and math.isfinite(mine.cut)
    swarmc.plot.convergence(mine)
    swarmc.plot.comparison(mine)


@pytest.mark.parametrize("kwargs,exc,text", [
    ({"rtol": -1}, ValueError, "rtol = -1.0: must be in (0, 1)"),
    ({"rtol": "x"}, TypeError, "rtol = 'x': expected a number"),
    ({"rtol": 1e-300}, ValueError, "rtol = 1e-300: must be at least 1e-15"),
    ({"atol": 5e-324}, ValueError, "atol = 5e-324: must be at least 1e-300"),
    ({"params": {"C_h": 10**400}}, ValueError, "params.C_h = 1000"),
    ({"params": {"C_h": None}}, TypeError, "params.C_h = None: expected a number"),
    ({"params": [1]}, TypeError, "params = [1]: expected a dict"),
    ({"max_steps": 10**30}, ValueError, "max_steps = 1000000000000000000000000000000: out of range"),
    ({"max_steps": 2.5}, TypeError, "max_steps = 2.5: expected an int"),
    ({"outputs": 10**8 + 1}, ValueError, "outputs = 100000001: too many samples"),
    ({"outputs": "abc"}, TypeError, "outputs = 'abc': expected a sample count"),
    ({"integrator": 3}, TypeError, "integrator = 3: expected a str"),
])
def test_simulate_arguments_get_the_engines_one_line_message(kwargs, exc, text):
    with pytest.raises(exc) as info:
        swarmc.simulate(swarmc.Scenario.paper(), **kwargs)
    assert text in str(info.value) and "\n" not in str(info.value)


def test_cli_and_python_give_the_same_message(tmp_path):
    p = subprocess.run(["swarmc_cli", "simulate", "scenarios/paper.toml", "--rtol", "-1"],
                       capture_output=True, text=True, timeout=30)
    with pytest.raises(ValueError) as info:
        swarmc.simulate(swarmc.Scenario.paper(), rtol=-1.0)
    assert p.returncode == 2 and p.stderr.strip() == f"swarmc_cli: error: {info.value}"


def test_self_referencing_and_deep_input_is_refused():
    rec = []
    rec.append(rec)
    with pytest.raises(ValueError, match="nested more than 64 levels deep"):
        swarmc.Scenario.from_dict({"swarm": {"positions": rec}})
    deep = [0.0]
    for _ in range(100_000):
        deep = [deep]
    with pytest.raises(ValueError, match="too deep to show"):
        swarmc.Scenario.from_dict({"swarm": {"positions": deep}})
    loop = {}
    loop["a"] = loop
    with pytest.raises(ValueError, match=r"swarm\.a\.a\.a"):
        swarmc.Scenario.from_dict({"swarm": loop})


def test_outputs_count_gives_the_engines_grid():
    sc = swarmc.Scenario.paper().replace(simulation={"t_final": 0.3})
    r = swarmc.simulate(sc, outputs=7)
    assert r.t[-1] == 0.3 and r.t.tolist() == swarmc.Scenario.paper().replace(
        simulation={"t_final": 0.3, "outputs": 7}).output_times.tolist()


def test_optimiser_solver_options_are_checked_before_the_run():
    with pytest.raises(ValueError, match="max_steps = 0: must be at least 1"):
        swarmc.optimize(short_scenario(), "ga", max_steps=0, progress=False)
    with pytest.raises(ValueError, match="max_steps = -5"):
        swarmc.Optimizer(short_scenario(), "ga", max_steps=-5)


def test_cli_edits_read_the_file_with_the_files_checks(tmp_path):
    p = subprocess.run(["swarmc_cli", "simulate", "/dev/zero", "--set", "potential.C_h=0.5"],
                       capture_output=True, text=True, timeout=30)
    assert p.returncode == 2 and "/dev/zero: not a scenario file" in p.stderr


def test_python_saves_are_whole_or_absent(tmp_path):
    sc = swarmc.Scenario.paper().replace(simulation={"t_final": 2.0, "outputs": 3})
    with pytest.raises(ValueError, match="is a directory"):
        sc.save(tmp_path)
    r = swarmc.simulate(sc)
    r.save(tmp_path / "r.npz")
    assert sorted(os.listdir(tmp_path)) == ["r.npz"]
    np.testing.assert_array_equal(swarmc.SimulationResult.load(tmp_path / "r.npz").positions, r.positions)


def test_long_choice_values_are_abbreviated_in_messages():
    with pytest.raises(ValueError) as info:
        swarmc.simulate(swarmc.Scenario.paper(), integrator="x" * 10_000)
    assert str(info.value).startswith('integrator = "xxx') and len(str(info.value)) < 200
    with pytest.raises(ValueError) as info:
        swarmc.Scenario.paper().replace(optimizer={"method": "y" * 10_000})
    assert "optimizer.method" in str(info.value) and len(str(info.value)) < 200
