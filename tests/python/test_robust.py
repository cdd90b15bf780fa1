"""Robust optimisation (MODEL.md section 7) from Python: optimize(robust=...),
its budget in simulations, determinism at any thread count, the validation
statistics against numpy over its own samples, and the job's --quick run."""

import json
import math
import os

import numpy as np
import pytest

import swarmc
import swarmc.robust

ROBUST = {"samples": 4, "chance": 0.25, "validation_samples": 12}


def tiny(**optimizer):
    """Five craft for 8 s, no obstacles: the launch dispersion spreads the formation error about its tolerance."""
    return swarmc.Scenario(
        swarm={"count": 5},
        simulation={"t_final": 8.0, "rtol": 1e-6, "atol": 1e-8, "outputs": 2},
        constraints={"formation_tolerance": 0.2},
        uncertainty={"launch_position": 0.3, "obstacle_position": 0.5, "obstacle_velocity": 0.05},
        optimizer={"method": "ga", "seed": 3, "max_evaluations": 96, "population": 4,
                   "bounds": {"C_h": [0.1, 3.0], "r": [5.0, 15.0]}, **optimizer},
    )


@pytest.fixture(scope="module")
def robust_run():
    return swarmc.optimize(tiny(), robust=ROBUST, progress=False, threads=2)


def test_robust_runs_are_deterministic_at_any_thread_count(robust_run):
    one = swarmc.optimize(tiny(), robust=ROBUST, progress=False, threads=1)

    def timeless(record):  # arrays as lists, so that == compares them whole
        return {k: np.asarray(v).tolist() for k, v in record.items() if k != "seconds"}

    assert [timeless(h) for h in one.history] == [timeless(h) for h in robust_run.history]
    assert one.x == robust_run.x and one.fun == robust_run.fun
    assert timeless(one.validation) == timeless(robust_run.validation)


def test_the_budget_counts_each_candidates_samples(robust_run):
    res = robust_run
    evals = res.history_array("evaluations")
    assert np.all(evals % ROBUST["samples"] == 0)
    assert res.nfev == evals[-1] <= 96 < res.nfev + 4 * ROBUST["samples"]
    assert res.robust["samples"] == 4 and res.robust["objective"] == "mean"
    # The same candidates nominally cost a quarter as many simulations each.
    nominal = swarmc.optimize(tiny(max_evaluations=24), progress=False)
    assert nominal.robust is None and nominal.validation is None
    assert nominal.history_array("candidates").sum() >= nominal.nfev


def test_the_optimum_honours_chance_and_reports_its_training_statistics(robust_run):
    res = robust_run
    training = res.robust["training"]
    assert res.feasible
    assert training["violating"] / training["samples"] <= ROBUST["chance"]
    assert training["mean"] == res.fun == pytest.approx(np.mean(training["fuel"]), rel=1e-14)
    lo, hi = training["p_violation_interval"]
    assert lo <= training["p_violation"] <= hi


def test_validation_statistics_are_those_of_its_samples(robust_run):
    v = robust_run.validation
    fuel, violation = np.array(v["fuel"]), np.array(v["violation"])
    assert v["samples"] == len(fuel) == 12
    assert v["seed"] == swarmc._core.validation_seed(1)
    assert v["mean"] == pytest.approx(fuel.mean(), rel=1e-14)
    assert v["quantile"] == pytest.approx(np.quantile(fuel, 0.9), rel=1e-14)
    assert v["p_violation"] == np.mean(violation > 0)
    # The same samples as the job's out_of_sample, computed apart, bit for bit.
    again = swarmc.robust.out_of_sample(robust_run.scenario, samples=12)
    assert np.array_equal(again["fuel"], v["fuel"])
    # A saved record loads back with its validation.
    assert swarmc.OptimizeResult(robust_run.to_dict()).validation["mean"] == v["mean"]
    assert isinstance(v["fuel"], np.ndarray)


def test_robust_keyword_merges_over_the_table_and_false_turns_it_off():
    sc = tiny(robust={"samples": 3, "objective": "cvar"})
    opt = swarmc.Optimizer(sc, robust={"chance": 0.5})
    assert opt.scenario.optimizer["robust"] == {"objective": "cvar", "alpha": 0.9, "samples": 3, "chance": 0.5,
                                                "validation_samples": 256}
    assert "robust" not in swarmc.Optimizer(sc, robust=False).scenario.optimizer
    with pytest.raises(ValueError, match=r"optimizer\.robust = .*needs an \[uncertainty\] table"):
        swarmc.optimize(swarmc.Scenario.paper(), robust={}, progress=False)
    with pytest.raises(ValueError, match=r"optimizer\.robust\.alpha = 1\.5: must be in \(0, 1\)"):
        swarmc.optimize(tiny(), robust={"alpha": 1.5}, progress=False)
    with pytest.raises(ValueError, match=r"max_evaluations = 15: smaller than one generation"):
        swarmc.optimize(tiny(max_evaluations=15), robust=ROBUST, progress=False)
    with pytest.raises(TypeError, match="robust = 3"):
        swarmc.optimize(tiny(), robust=3, progress=False)


def test_the_robust_job_quick(tmp_path):
    assert swarmc.robust.main(["--out", str(tmp_path), "--quick"]) == 0
    results = json.loads((tmp_path / "results.json").read_text())
    names = [r["name"] for r in results["rows"]]
    assert names[0] == "initial set" and names[1] == "nominal ga" and names[2].startswith("robust ga")
    for row in results["rows"]:
        assert 0 <= row["p_violation"] <= 1 and math.isfinite(row["mean"])
    assert results["rows"][2]["simulations"] <= 64
    # Both optima validated on the same samples: the initial set's are those of out_of_sample.
    assert results["rows"][0]["validation"]["seed"] == results["rows"][2]["validation"]["seed"]
    for name in ("robust_comparison.png", "before_after_robust.png"):
        assert os.path.getsize(tmp_path / name) > 10_000
