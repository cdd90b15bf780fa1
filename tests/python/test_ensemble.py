"""Ensembles (docs/model.md#model-uncertainty): samples are pure functions of (seed, s),
exports reproduce their rows, and every statistic agrees with numpy/scipy."""

import json
import pickle
import subprocess

import numpy as np
import pytest
import scipy.stats

import swarmc
from swarmc import plot

DISPERSIONS = {"samples": 24, "seed": 5, "launch_position": 0.02, "obstacle_position": 0.5,
               "obstacle_velocity": 0.02}


@pytest.fixture(scope="module")
def dispersed():
    return swarmc.Scenario.paper().replace(uncertainty=DISPERSIONS)


@pytest.fixture(scope="module")
def ens(dispersed):
    return swarmc.ensemble(dispersed, threads=1, progress=False)


@pytest.fixture(scope="module")
def tight(dispersed, ens):
    """An ensemble whose formation tolerance is the median error: about half the samples violate it."""
    median = float(np.median(ens.formation_error))
    return swarmc.ensemble(dispersed.replace(constraints={"formation_tolerance": median}), threads=2, progress=False)


def same_bits(a, b):
    return np.asarray(a, dtype=float).tobytes() == np.asarray(b, dtype=float).tobytes()


def test_the_uncertainty_table_in_python(dispersed):
    assert dispersed.uncertainty == DISPERSIONS
    assert swarmc.Scenario.paper().uncertainty is None
    assert swarmc.Scenario(uncertainty={"samples": 8}).uncertainty["samples"] == 8
    assert swarmc.Scenario.from_toml(dispersed.to_toml()).uncertainty == DISPERSIONS
    assert dispersed.replace(uncertainty={"seed": 9}).uncertainty == dict(DISPERSIONS, seed=9)


@pytest.mark.parametrize("table, fragment", [
    ({"launch_position": -1.0}, "uncertainty.launch_position = -1.0: must not be negative"),
    ({"samples": 0}, "uncertainty.samples = 0: must be at least 1"),
    ({"sigma": 0.1}, "uncertainty.sigma = 0.1: unknown key"),
])
def test_bad_uncertainty_is_a_value_error_naming_the_key(table, fragment):
    with pytest.raises(ValueError, match=fragment.replace(".", r"\.")):
        swarmc.Scenario(uncertainty=table)


def test_bad_ensemble_arguments(dispersed):
    with pytest.raises(ValueError, match=r"uncertainty\.samples = 0"):
        swarmc.ensemble(dispersed, samples=0, progress=False)
    with pytest.raises(ValueError, match=r"uncertainty\.seed = -1"):
        swarmc.ensemble(dispersed, seed=-1, progress=False)
    with pytest.raises(ValueError, match="no \\[uncertainty\\] table"):
        swarmc.ensemble(swarmc.Scenario.paper(), progress=False)
    with pytest.raises(ValueError, match=r"params\.zeta"):
        swarmc.ensemble(dispersed, params={"zeta": 1.0}, progress=False)
    with pytest.raises(TypeError, match="outputs"):
        swarmc.ensemble(dispersed, outputs=5, progress=False)


def test_a_sample_simulates_to_its_row(ens):
    for s in (0, 7, ens.samples - 1):
        r = swarmc.simulate(ens.scenario(s))
        assert r.total_fuel == ens.fuel[s]
        assert r.total_delta_v == ens.delta_v[s]
        assert r.min_separation == ens.min_separation[s]
        assert r.min_clearance == ens.min_clearance[s]
        assert r.formation_error == ens.formation_error[s]
        assert r.feasible == ens.feasible[s]
        assert ens.scenario(s).uncertainty is None
    assert len(set(ens.fuel.tolist())) == ens.samples  # the samples differ


def test_rows_are_the_same_bits_at_any_thread_count_and_with_params(dispersed, ens):
    two = swarmc.ensemble(dispersed, threads=2, progress=False)
    for key in ("fuel", "delta_v", "violation", "min_separation", "min_clearance", "formation_error"):
        assert same_bits(getattr(ens, key), getattr(two, key)), key
    # Parameters are set before sampling: the same draws on another field.
    moved = swarmc.ensemble(dispersed, samples=4, params={"C_h": 0.6}, progress=False)
    assert moved.params == {"C_h": 0.6}
    expected = swarmc.simulate(dispersed.with_parameters({"C_h": 0.6}))
    assert moved.scenario(2).parameter("C_h") == 0.6
    assert swarmc.simulate(moved.scenario(2)).total_fuel == moved.fuel[2]
    assert expected.total_fuel != moved.fuel[2]  # the nominal is not a sample


def test_statistics_against_numpy_and_scipy(tight):
    fuel = tight.fuel
    assert tight.mean == pytest.approx(np.mean(fuel), rel=1e-13)
    assert tight.std == pytest.approx(np.std(fuel, ddof=1), rel=1e-10)
    for q in (0.0, 0.1, 0.5, 0.9, 0.95, 1.0):
        assert tight.quantile(q) == pytest.approx(np.quantile(fuel, q), rel=1e-14)
    worst = np.sort(fuel)[::-1]
    for alpha, tail in ((0.0, 24), (0.75, 6), (0.875, 3)):  # (1 - alpha) S an integer: the plain tail mean
        assert tight.cvar(alpha) == pytest.approx(worst[:tail].mean(), rel=1e-13)
    assert tight.cvar(0.9) == pytest.approx((worst[:2].sum() + 0.4 * worst[2]) / 2.4, rel=1e-13)
    k = int(np.sum(~tight.feasible))
    assert 0 < k < tight.samples
    assert tight.p_violation == k / tight.samples
    ci = scipy.stats.binomtest(k, tight.samples).proportion_ci(confidence_level=0.95, method="wilson")
    assert tight.p_violation_interval == pytest.approx((ci.low, ci.high), rel=1e-9)
    margins = tight.margins
    assert tight.violations["formation_tolerance"] == int(np.sum(margins["formation_tolerance"] < 0))
    assert tight.violations["min_separation"] == int(np.sum(margins["min_separation"] < 0))
    with pytest.raises(ValueError):
        tight.quantile(1.5)
    with pytest.raises(ValueError):
        tight.cvar(1.0)


def test_to_dict_save_load_and_pickle(tmp_path, tight):
    path = tmp_path / "e.json"
    tight.save(path)
    for back in (swarmc.EnsembleResult.load(path), pickle.loads(pickle.dumps(tight))):
        for key in ("fuel", "delta_v", "violation", "feasible", "min_separation", "min_clearance", "formation_error"):
            assert same_bits(getattr(back, key), getattr(tight, key)), key
        assert json.dumps(back.to_dict()) == json.dumps(tight.to_dict())
        assert back.violations == tight.violations
        assert swarmc.simulate(back.scenario(3)).total_fuel == tight.fuel[3]
    d = tight.to_dict()
    assert d["samples"] == 24 and d["seed"] == 5 and len(d["fuel"]) == 24
    assert "scenario" in d["provenance"] and "swarmc_version" in d["provenance"]
    assert "EnsembleResult(samples=24" in repr(tight)


def test_the_cli_ensemble_json_and_export_give_the_rows(tmp_path, dispersed, ens):
    file = tmp_path / "dispersed.toml"
    dispersed.save(file)
    out = tmp_path / "e.json"
    run = subprocess.run(["swarmc_cli", "ensemble", str(file), "--threads", "2", "--json", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "P(violation)" in run.stdout and "CVaR_0.9" in run.stdout
    cli = swarmc.EnsembleResult.load(out)
    assert same_bits(cli.fuel, ens.fuel)
    sample = tmp_path / "sample7.toml"
    run = subprocess.run(["swarmc_cli", "ensemble", str(file), "--export-sample", "7", "--out", str(sample)],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert swarmc.simulate(swarmc.Scenario.load(sample)).total_fuel == ens.fuel[7]
    bad = subprocess.run(["swarmc_cli", "ensemble", str(file), "--samples", "0"], capture_output=True, text=True,
                         timeout=60)
    assert bad.returncode == 2 and "uncertainty.samples = 0" in bad.stderr


def test_ensemble_figures_render(tmp_path, tight):
    for name, fig in (("hist", plot.ensemble(tight)), ("trajectories", plot.ensemble_trajectories(tight, k=3))):
        path = tmp_path / f"{name}.png"
        fig.savefig(path, dpi=40)
        assert path.stat().st_size > 1000
    hist = plot.ensemble(tight).axes[0]
    marked = sorted(line.get_xdata()[0] for line in hist.lines)
    assert marked == pytest.approx(sorted([tight.mean, tight.quantile(0.9), tight.cvar(0.9)]))


def test_failed_samples_are_reported_and_count_as_violating(dispersed):
    e = swarmc.ensemble(dispersed, samples=3, max_steps=5, progress=False)
    assert e.failed == 3 and all(err and "steps" in err for err in e.errors), e.errors
    assert np.isnan(e.fuel).all() and np.isinf(e.violation).all() and not e.feasible.any()
    assert e.p_violation == 1.0 and np.isnan(e.mean) and np.isnan(e.quantile(0.5))
    assert sum(e.violations.values()) == 0  # by constraint: the samples that ran
    assert pickle.loads(pickle.dumps(e)).errors == e.errors


def test_a_failed_sample_s_margins_are_nan_however_it_arrives(dispersed, tmp_path):
    """A failed sample measured nothing: each margin NaN (a 0 would read as a constraint that
    just holds), from the engine, from swarmc_cli's JSON (which writes null) and saved again."""
    path, written = tmp_path / "dispersed.toml", tmp_path / "cli.json"
    dispersed.save(path)
    run = subprocess.run(["swarmc_cli", "ensemble", str(path), "--samples", "3", "--max-steps", "5",
                          "--json", str(written)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert set(map(tuple, json.loads(written.read_text())["margins"].values())) == {(None, None, None)}
    here = swarmc.ensemble(dispersed, samples=3, max_steps=5, progress=False)
    loaded = swarmc.EnsembleResult.load(written)
    here.save(tmp_path / "saved.json")
    for e in (here, loaded, swarmc.EnsembleResult.load(tmp_path / "saved.json"), pickle.loads(pickle.dumps(loaded))):
        assert e.failed == 3 and set(e.margins) == set(here.margins) and len(e.margins) >= 4
        for name, margin in e.margins.items():
            assert len(margin) == 3 and np.isnan(margin).all(), (name, margin)
