"""The researcher's toolkit: batches, sweeps, saved results, pickling, provenance."""

import copy
import json
import math
import pickle

import numpy as np
import pytest

import swarmc
from test_optimize import short_scenario  # the paper over 20 s, a few ms a simulation


@pytest.fixture(scope="module")
def optimum():
    return swarmc.optimize(short_scenario(method="paper-ga", max_generations=3), seed=2, progress=False)


def assert_same_result(a, b):
    for name in ("t", "positions", "velocities", "work", "delta_v", "fuel"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert a.summary() == b.summary()
    assert a.total_fuel == b.total_fuel and a.min_separation_pair == b.min_separation_pair
    assert a.scenario == b.scenario and a.margins == b.margins and a.provenance == b.provenance


# --- batches -----------------------------------------------------------------

def test_simulate_many_is_simulate_in_input_order_whatever_the_threads():
    sc = short_scenario()
    params = [{"C_h": 0.3}, {"C_h": 0.7, "r": 9.0}, {}, {"C_h": 0.5}, {"r": 11.0}]
    one = swarmc.simulate_many(sc, params, threads=1)
    two = swarmc.simulate_many(sc, params, threads=2)
    for p, a, b in zip(params, one, two):
        ref = swarmc.simulate(sc, params=p)
        assert a.total_fuel == b.total_fuel == ref.total_fuel  # bit for bit
        np.testing.assert_array_equal(a.positions, b.positions)
        np.testing.assert_array_equal(a.positions, ref.positions)
        assert a.scenario == ref.scenario and not a.failed


def test_simulate_many_over_scenarios_and_options():
    scenarios = [short_scenario().replace(swarm={"count": n}) for n in (5, 8)]
    results = swarmc.simulate_many(scenarios, outputs=5, rtol=1e-7, threads=2)
    for sc, r in zip(scenarios, results):
        ref = swarmc.simulate(sc, outputs=5, rtol=1e-7)
        assert r.total_fuel == ref.total_fuel and r.t.size == 5
        assert r.provenance["tolerances"]["rtol"] == 1e-7
    assert [r.positions.shape[1] for r in results] == [5, 8]


def test_a_failed_simulation_does_not_stop_the_others():
    sc = short_scenario()
    results = swarmc.simulate_many(sc, [{"C_h": 0.5}, {"L_e": -1.0}, {"C_h": 0.6}], threads=2)
    assert [r.failed for r in results] == [False, True, False]
    bad = results[1]
    assert "params.L_e = -1.0: L_e must be positive" in bad.error and bad.params == {"L_e": -1.0} and not bad.feasible
    with pytest.raises(RuntimeError, match="params.L_e"):
        bad.raise_error()
    # An integration that fails (too few steps) is a failed entry as well.
    failed = swarmc.simulate_many(sc, [{}], max_steps=5)
    assert failed[0].failed and "steps" in failed[0].error


def test_simulate_many_refuses_bad_input_at_once():
    sc = short_scenario()
    with pytest.raises(ValueError, match="nope"):
        swarmc.simulate_many(sc, [{"nope": 1.0}])
    with pytest.raises(TypeError, match=r"params\[0\].C_h"):
        swarmc.simulate_many(sc, [{"C_h": "x"}])
    with pytest.raises(ValueError, match="threads"):
        swarmc.simulate_many(sc, [{}], threads=0)
    with pytest.raises(TypeError, match="bogus"):
        swarmc.simulate_many(sc, [{}], bogus=1)


def test_sweep_table_equals_individual_runs():
    pd = pytest.importorskip("pandas")
    sc = short_scenario()
    table = swarmc.sweep(sc, {"C_h": [0.4, 0.6], "swarm.count": [6, 10]}, progress=False, threads=2)
    assert isinstance(table, pd.DataFrame) and len(table) == 4
    assert list(table["C_h"]) == [0.4, 0.4, 0.6, 0.6] and list(table["swarm.count"]) == [6, 10, 6, 10]
    for _, row in table.iterrows():
        ref = swarmc.simulate(sc.replace(swarm={"count": int(row["swarm.count"])}), params={"C_h": row["C_h"]})
        assert row["total_fuel"] == ref.total_fuel and row["total_delta_v"] == ref.total_delta_v
        assert row["min_separation"] == ref.min_separation and row["formation_error"] == ref.formation_error
        assert row["min_separation_margin"] == ref.margins["min_separation"]
        assert row["formation_tolerance_margin"] == ref.margins["formation_tolerance"]
        assert row["feasible"] == ref.feasible and row["steps"] == ref.stats["steps"] and row["error"] is None
    for column in ("violation", "seconds", "min_clearance", "min_clearance_margin", "max_craft_delta_v"):
        assert column in table.columns


def test_sweep_over_points_with_a_failure():
    sc = short_scenario()
    table = swarmc.sweep(sc, [{"C_h": 0.5}, {"L_e": -2.0}, {"simulation.t_final": 10.0}], progress=False)
    assert table["error"].isna().tolist() == [True, False, True]
    assert math.isnan(table["total_fuel"][1]) and not table["feasible"][1]
    margins = table.filter(like="_margin")
    assert len(margins.columns) >= 3 and margins.iloc[1].isna().all()  # measured nothing: NaN, never 0
    assert table["total_fuel"][2] == swarmc.simulate(sc.replace(simulation={"t_final": 10.0})).total_fuel
    with pytest.raises(ValueError, match="dotted scenario key"):
        swarmc.sweep(sc, {"count": [3]}, progress=False)


# --- saved results and pickling ------------------------------------------------

def test_simulation_result_save_load(tmp_path):
    r = swarmc.simulate(short_scenario(), params={"C_h": 0.45})
    path = tmp_path / "r.npz"
    r.save(path)
    loaded = swarmc.SimulationResult.load(path)
    assert_same_result(loaded, r)
    np.testing.assert_array_equal(loaded.final_positions, r.final_positions)
    assert loaded.stats == r.stats and loaded.hungriest_craft == r.hungriest_craft
    assert repr(loaded) == repr(r)
    # Its CSV is the simulated one's, written without the engine's result.
    r.write_csv(tmp_path / "a.csv")
    loaded.write_csv(tmp_path / "b.csv")
    assert (tmp_path / "a.csv").read_text() == (tmp_path / "b.csv").read_text()
    with np.load(path) as z:
        assert str(z["swarmc_version"]) == swarmc.__version__
        assert swarmc.Scenario.from_toml(str(z["scenario"])) == r.scenario


def test_save_load_keeps_inf():
    sc = swarmc.Scenario(swarm={"positions": [[0.0, 3.0, 0.0]]}, simulation={"t_final": 5.0})
    r = swarmc.simulate(sc)
    loaded = pickle.loads(pickle.dumps(r))
    assert math.isinf(loaded.min_separation) and loaded.min_separation_pair is None


def test_simulation_result_pickles_and_deep_copies():
    r = swarmc.simulate(short_scenario())
    for other in (pickle.loads(pickle.dumps(r)), copy.deepcopy(r)):
        assert_same_result(other, r)


def test_optimize_result_pickles_deep_copies_saves(optimum, tmp_path):
    optimum.result  # noqa: B018  (cached results travel with it)
    for other in (pickle.loads(pickle.dumps(optimum)), copy.deepcopy(optimum)):
        assert other.to_dict() == optimum.to_dict() and other.x == optimum.x
        assert other.result.total_fuel == optimum.result.total_fuel
    optimum.save(tmp_path / "o.json")
    loaded = swarmc.OptimizeResult.load(tmp_path / "o.json")
    assert loaded.to_dict() == optimum.to_dict()
    assert loaded.fun == optimum.fun and loaded.cut == optimum.cut and loaded.scenario == optimum.scenario
    assert loaded.result.total_fuel == optimum.fun  # re-simulated from the saved scenario
    assert [h["best"] for h in loaded.history] == optimum.history_array("best").tolist()
    # A strict JSON file (to_dict) loads as well.
    (tmp_path / "strict.json").write_text(json.dumps(optimum.to_dict(), allow_nan=False))
    assert swarmc.OptimizeResult.load(tmp_path / "strict.json").fun == optimum.fun


# --- provenance ------------------------------------------------------------------

def test_simulation_provenance():
    sc = short_scenario()
    r = swarmc.simulate(sc, rtol=1e-7, max_steps=50_000)
    s = json.loads(json.dumps(r.summary(), allow_nan=False))
    p = s["provenance"]
    assert p["swarmc_version"] == swarmc.__version__
    assert p["tolerances"] == {"rtol": 1e-7, "atol": 1e-8, "max_steps": 50_000}
    assert swarmc.Scenario.from_toml(p["scenario"]) == sc
    assert set(s["margins"]) == {"min_separation", "min_clearance", "formation_tolerance", "max_craft_delta_v",
                                 "max_lost"}
    assert s["margins"]["min_separation"] == r.min_separation - sc.constraints["min_separation"]
    assert s["margins"]["formation_tolerance"] == 5.0 - r.formation_error


def test_optimisation_provenance(optimum):
    d = json.loads(json.dumps(optimum.to_dict(), allow_nan=False))
    for key in ("swarmc_version", "scenario", "tolerances"):
        assert key in d["provenance"]
    assert d["provenance"]["swarmc_version"] == swarmc.__version__
    assert d["seed"] == 2 and d["method"] == "paper-ga" and d["options"]["max_generations"] == 3
    assert d["bounds"] == {k: list(v) for k, v in short_scenario().optimizer["bounds"].items()}
    assert d["initial_fuel"] == swarmc.simulate(short_scenario()).total_fuel
    assert d["margins"] == json.loads(json.dumps(optimum.result.margins, allow_nan=False))
    sc = swarmc.Scenario.from_toml(d["provenance"]["scenario"])
    assert sc == short_scenario(method="paper-ga", max_generations=3, seed=2)
    # The ask/tell run gives the same record (bar the wall time).
    opt = swarmc.Optimizer(short_scenario(method="paper-ga", max_generations=3), seed=2)
    while not opt.done:
        f, v, _ = opt.evaluate(opt.ask())
        opt.tell(f, v)
    mine = opt.result().to_dict()
    assert {k: v for k, v in mine.items() if k not in ("seconds", "history")} == \
        {k: v for k, v in d.items() if k not in ("seconds", "history")}


def test_initial_set_failure_is_reported_not_raised():
    res = swarmc.optimize(short_scenario(max_evaluations=20), "ga", max_steps=5, progress=False)
    assert math.isnan(res.cut) and res.initial_fuel is None and "steps" in res.initial_failure
    assert "initial set failed" in repr(res)
    assert "initial set failed" in res._repr_html_()


def test_html_summaries(optimum):
    assert "total fuel" in optimum.result._repr_html_() and "<table>" in optimum.result._repr_html_()
    assert "paper-ga" in optimum._repr_html_()


def test_public_names_have_docstrings():
    import inspect

    for obj in (swarmc.SimulationResult, swarmc.OptimizeResult, swarmc.Optimizer, swarmc.FailedSimulation):
        assert obj.__doc__
        for name, member in vars(obj).items():
            if name.startswith("_"):
                continue
            doc = getattr(member, "__doc__", None) if not isinstance(member, property) else member.__doc__
            if callable(member) or isinstance(member, (property,)) or hasattr(member, "__set_name__"):
                assert doc and doc.strip(), f"{obj.__name__}.{name} has no docstring"
    for fn in (swarmc.simulate, swarmc.simulate_many, swarmc.sweep, swarmc.optimize):
        assert inspect.getdoc(fn)
