"""Robust optimisation (docs/model.md#model-uncertainty) from Python: optimize(robust=...),
its budget in simulations, determinism at any thread count, the validation
statistics against numpy over its own samples, and the job's --quick run
(both variants), the ring variant's scenario, its samples and its losses."""

import json
import math
import os
import subprocess
import sys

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


@pytest.fixture(scope="module")
def quick_job(tmp_path_factory):
    """The whole job, both variants, at its --quick budgets: its output folder."""
    out = tmp_path_factory.mktemp("robust_job")
    assert swarmc.robust.main(["--out", str(out), "--quick"]) == 0
    return out


def test_the_robust_job_quick(quick_job):
    tmp_path = quick_job
    results = json.loads((tmp_path / "results.json").read_text())
    names = [r["name"] for r in results["rows"]]
    assert names[0] == "initial set" and names[1] == "nominal ga" and names[2].startswith("robust ga")
    for row in results["rows"]:
        assert 0 <= row["p_violation"] <= 1 and math.isfinite(row["mean"])
        # The table's 90 % quantile is numpy's of the row's validation fuels, not their CVaR or mean.
        fuel = np.array(row["validation"]["fuel"], dtype=float)
        assert row["alpha"] == 0.9  # the level it names (the key was "quantile_90": CHANGELOG.md)
        assert row["quantile"] == pytest.approx(np.quantile(fuel[np.isfinite(fuel)], 0.9), rel=1e-14)
        assert row["quantile"] != row["validation"]["cvar"]
    assert results["rows"][2]["simulations"] <= 64
    # Both optima validated on the same samples: the initial set's are those of out_of_sample.
    assert results["rows"][0]["validation"]["seed"] == results["rows"][2]["validation"]["seed"]
    for name in ("robust_comparison.png", "before_after_robust.png"):
        assert os.path.getsize(tmp_path / name) > 10_000


def test_the_ring_scenario_validates_and_its_field_clears_the_launch():
    sc = swarmc.robust.ring_paper()
    again = swarmc.Scenario.from_toml(sc.to_toml())
    assert again.to_dict() == sc.to_dict()
    assert sc.collisions["model"] == "lose" and sc.constraints.get("max_lost", 0) == 0  # 0: not written
    assert sc.obstacle_fields[0]["count"] == swarmc.robust.RING_FIELD["count"]
    assert {k: sc.uncertainty[k] for k in swarmc.robust.DISPERSIONS} == swarmc.robust.DISPERSIONS
    particles = sc.expand().obstacles[3:]
    assert len(particles) == swarmc.robust.RING_FIELD["count"]
    centres = np.array([o["position"] for o in particles])
    radii = np.array([o["radius"] for o in particles])
    gaps = np.linalg.norm(centres[:, None, :] - sc.positions[None, :, :], axis=2) - radii[:, None]
    assert gaps.min() > sc.to_dict()["swarm"]["radius"]  # docs/model.md#model-obstacle-fields: no sphere R + rho holds a launch
    # Wider than any formation within the bounds: no parameter set flies around the slab.
    assert swarmc.robust.RING_FIELD["box_max"][1] > sc.to_dict()["optimizer"]["bounds"]["r"][1] + 1


def test_each_ring_sample_draws_its_field_afresh_and_reproduces_its_row():
    sc = swarmc.robust.ring_paper()
    e = swarmc.ensemble(sc, samples=3, seed=5, threads=2, progress=False)
    box_min, box_max = (np.array(swarmc.robust.RING_FIELD[k]) for k in ("box_min", "box_max"))
    fields = []
    for s in range(3):
        sample = e.scenario(s)
        assert sample.obstacle_fields == [] and sample.uncertainty is None
        centres = np.array([o["position"] for o in sample.obstacles[3:]])
        assert len(centres) == swarmc.robust.RING_FIELD["count"]
        assert (centres >= box_min).all() and (centres <= box_max).all()
        fields.append(centres)
        r = swarmc.simulate(sample, outputs=2)
        assert r.total_fuel == e.fuel[s] and r.violation == e.violation[s]
        assert len(r.lost) == -e.margins["max_lost"][s]
    for a in range(3):
        for b in range(a + 1, 3):  # no particle in common: each field is a draw of its own
            assert np.linalg.norm(fields[a][:, None] - fields[b][None], axis=2).min() > 0
    # The ring job's statistics (through an ensemble) are the engine's sample statistics of the same samples.
    ring = swarmc.robust.ring_out_of_sample(sc, samples=3, seed=5, threads=2)
    plain = swarmc.robust.out_of_sample(sc, samples=3, seed=5, threads=2)
    assert np.array_equal(ring["fuel"], plain["fuel"]) and np.array_equal(ring["violation"], plain["violation"])
    for key in ("mean", "quantile", "cvar", "p_violation", "violating", "violations"):
        assert ring[key] == plain[key], key
    assert np.array_equal(ring["lost"], -e.margins["max_lost"])
    assert np.array_equal(ring["lost"], e.lost)  # the ensemble's own column


def test_the_ring_variant_quick(quick_job):
    results = json.loads((quick_job / "ring_results.json").read_text())
    rows = results["rows"]
    assert [r["name"] for r in rows][:2] == ["initial set", "nominal ga"] and rows[2]["name"].startswith("robust ga")
    assert results["ring_field"] == swarmc.robust.RING_FIELD and rows[2]["simulations"] <= 64
    for row in rows:
        v = row["validation"]
        lost = np.array(v["lost"])
        assert len(lost) == v["samples"] == 8 and v["seed"] == rows[0]["validation"]["seed"]
        assert row["p_lost"] == np.mean(lost >= 1) and row["mean_lost"] == pytest.approx(lost.mean(), rel=1e-15)
        lo, hi = row["p_lost_interval"]
        assert lo <= row["p_lost"] <= hi
        # A lost craft violates max_lost = 0: every sample that lost one is among the violating.
        assert v["violations"]["max_lost"] == np.count_nonzero(lost >= 1) <= v["violating"]
        assert row["p_lost"] <= row["p_violation"]
    for name in ("ring_robust_comparison.png", "ring_before_after.png"):
        assert os.path.getsize(quick_job / name) > 10_000


# --- python -m swarmc.robust: bad command lines end in one line, before any work ---

@pytest.mark.parametrize("argv, message", [
    (["--quick", "--ring-samples", "0", "--ring-budget", "-1"], "argument --ring-samples: 0: expected a positive"),
    (["--quick", "--ring-samples", "4", "--budget", "99"], "--quick sets the budgets: --budget, --ring-samples "
                                                           "cannot be given with it"),
    (["--ring-budget", "40"], "the ring variant's nominal run (10 simulations): optimizer.max_evaluations = 10: "
                              "smaller than one generation"),
    (["--variant", "paper", "--budget", "100"], "the paper variant's robust run (--budget, --samples, --chance): "
                                                "optimizer.max_evaluations = 100: smaller than one generation"),
    (["--chance", "1.5"], "optimizer.robust.chance = 1.5: must be in [0, 1]"),
    (["--seed", "-1"], "optimizer.seed = -1: must not be negative"),
    (["--threads", "0"], "--threads = 0"),
    (["--samples", "2.5"], "argument --samples: '2.5': expected a positive integer"),
    (["--variant", "moon"], "argument --variant: invalid choice: 'moon'"),
])
def test_the_job_refuses_a_bad_command_line_in_one_line(tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    assert swarmc.robust.main(["--out", str(out), *argv]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1  # nothing ran
    assert captured.err.startswith("python -m swarmc.robust: error: ") and message in captured.err, captured.err


def test_an_existing_file_as_out_is_refused_without_a_traceback(tmp_path):
    existing = tmp_path / "results.json"
    existing.write_text("{}")
    run = subprocess.run([sys.executable, "-m", "swarmc.robust", "--quick", "--out", str(existing)],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr == f"python -m swarmc.robust: error: --out {existing}: exists and is not a folder\n"
    assert existing.read_text() == "{}"


def test_help_says_what_quick_refuses(capsys):
    with pytest.raises(SystemExit) as done:
        swarmc.robust.main(["--help"])
    assert done.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "--samples, --budget, --ring-samples and --ring-budget are refused with it" in text
