"""Tables (pandas) of an ensemble, an optimisation's history and a robust validation,
named as the observable table names the quantities."""

import numpy as np
import pytest

import swarmc
from swarmc.simulation import OBSERVABLES


def test_an_ensemble_s_table_is_its_arrays():
    sc = swarmc.Scenario.paper().replace(uncertainty={"samples": 6, "launch_position": 0.02})
    e = swarmc.ensemble(sc, threads=2, progress=False)
    frame = e.to_dataframe()
    assert frame.index.name == "sample" and list(frame.index) == list(range(6))
    for name in ("fuel", "delta_v", "violation", "feasible") + tuple(o["name"] for o in OBSERVABLES):
        np.testing.assert_array_equal(frame[name].to_numpy(), getattr(e, name))
    for key, margins in e.margins.items():
        np.testing.assert_array_equal(frame[f"{key}_margin"].to_numpy(), margins)
    assert frame["error"].isna().all()


def test_an_optimisation_s_history_and_validation_as_tables():
    sc = swarmc.Scenario.paper().replace(uncertainty={"samples": 4, "launch_position": 0.02},
                                         optimizer={"robust": {"samples": 4, "validation_samples": 8}})
    res = swarmc.optimize(sc, "ga", seed=1, max_evaluations=64, progress=False)
    frame = res.to_dataframe()
    assert frame.index.name == "generation" and len(frame) == res.ngen
    np.testing.assert_array_equal(frame["best"].to_numpy(), res.history_array("best"))
    last = res.history[-1]["best_x"]
    assert {f"best_{k}": v for k, v in last.items()} == {k: frame[k].iloc[-1] for k in frame if k.startswith("best_")
                                                           and k not in ("best_violation",)}
    v = res.validation_dataframe()
    assert len(v) == 8 and v.index.name == "sample"
    np.testing.assert_array_equal(v["fuel"].to_numpy(), np.asarray(res.validation["fuel"], float))
    assert swarmc.optimize(swarmc.Scenario.paper(), "ga", seed=1, max_evaluations=16,
                           progress=False).validation_dataframe() is None


def test_the_cut_says_what_it_is_measured_against():
    nominal = swarmc.optimize(swarmc.Scenario.paper(), "ga", seed=1, max_evaluations=16, progress=False)
    assert nominal.cut_against == "the initial set's fuel"
    assert nominal.cut == pytest.approx(1 - nominal.fun / nominal.initial.total_fuel, rel=1e-12)
    sc = swarmc.Scenario.paper().replace(uncertainty={"samples": 4, "launch_position": 0.02},
                                         optimizer={"robust": {"samples": 4, "validation_samples": 0}})
    robust = swarmc.optimize(sc, "ga", seed=1, max_evaluations=64, progress=False)
    assert robust.cut_against == "the initial set's training mean over 4 samples"
    assert "against the initial set's training mean" in repr(robust._headline())


def test_a_run_stopped_before_its_first_generation_has_an_empty_history_table():
    opt = swarmc.Optimizer(swarmc.Scenario.paper(), "ga", seed=1, max_evaluations=32)
    opt.stop("stopped before any work")
    frame = opt.result().to_dataframe()
    assert len(frame) == 0 and frame.index.name == "generation" and "best" in frame.columns
