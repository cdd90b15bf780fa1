"""swarmc_cli's toolkit flags: --set, --outputs, --max-steps, --bounds,
--save-scenario, --csv, and the provenance of its JSON."""

import json
import os
import subprocess

import numpy as np
import pytest

import swarmc
from test_optimize import short_scenario  # the paper over 20 s, a few ms a simulation

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER = os.path.join(ROOT, "scenarios", "paper.toml")


def run(*args, timeout=120):
    return subprocess.run(["swarmc_cli", *map(str, args)], capture_output=True, text=True, timeout=timeout)


def short_file(tmp_path, **optimizer):
    sc = short_scenario(**optimizer)
    path = tmp_path / "short.toml"
    sc.save(path)
    return sc, path


def summary(*args):
    p = run("simulate", *args, "--summary-json")
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def test_set_equals_params_and_replace(tmp_path):
    sc, path = short_file(tmp_path)
    s = summary(path, "--set", "potential.C_h=0.5")
    assert s["total_fuel"] == swarmc.simulate(sc, params={"C_h": 0.5}).total_fuel  # the same bits
    assert summary("--set", "potential.C_h=0.5", path)["total_fuel"] == s["total_fuel"]  # one value a flag
    s = summary(path, "--set", "swarm.count=12", "--set", "simulation.t_final=15", "--set", "potential.r=9.5")
    ref = swarmc.simulate(sc.replace(swarm={"count": 12}, simulation={"t_final": 15.0}, potential={"r": 9.5}))
    assert s["total_fuel"] == ref.total_fuel and len(s["fuel_per_craft"]) == 12
    assert swarmc.Scenario.from_toml(s["provenance"]["scenario"]) == ref.scenario
    # A table that the file lacks is created; strings need no quotes.
    s = summary(path, "--set", "simulation.fuel_metric=delta_v")
    assert s["fuel_metric"] == "delta_v"


@pytest.mark.parametrize("args, text", [
    (["--set", "potential.C_h=abc"], 'potential.C_h = "abc": expected a number'),
    (["--set", "potential.C_h"], "--set potential.C_h: expected KEY=VALUE"),
    (["--set", "potential.C_h.x=1"], "potential.C_h is not a table"),
    (["--set", "potential.nope=1"], "potential.nope = 1: unknown key"),
    (["--outputs", "1"], "outputs = 1: needs at least 2 samples"),
    (["--max-steps", "0"], "max_steps = 0"),
])
def test_bad_edits_are_the_files_messages(args, text):
    p = run("simulate", PAPER, *args)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and text in p.stderr, p.stderr


def test_outputs_and_max_steps(tmp_path):
    _, path = short_file(tmp_path)
    csv = tmp_path / "out.csv"
    p = run("simulate", path, "--outputs", "5", "--csv", csv)
    assert p.returncode == 0, p.stderr
    assert np.loadtxt(csv, delimiter=",", skiprows=1).shape == (5 * 20, 10)
    p = run("simulate", path, "--max-steps", "5")
    assert p.returncode == 1 and "steps" in p.stderr


def test_summary_json_provenance(tmp_path):
    sc, path = short_file(tmp_path)
    s = summary(path, "--rtol", "1e-7")
    assert s["provenance"]["swarmc_version"] == swarmc.__version__
    assert s["provenance"]["tolerances"] == {"rtol": 1e-7, "atol": 1e-8, "max_steps": 1_000_000}
    assert swarmc.Scenario.from_toml(s["provenance"]["scenario"]) == sc
    assert s == swarmc.simulate(sc, rtol=1e-7).summary() | {"stats": s["stats"]}


def test_optimize_bounds_save_scenario_csv_and_json(tmp_path):
    sc, path = short_file(tmp_path, method="paper-ga", max_generations=3)
    out = {k: tmp_path / f"o.{k}" for k in ("json", "csv", "toml")}
    p = run("optimize", path, "--seed", "2", "--bounds", "C_h=0.1:2", "--bounds", "r=5:15", "--quiet",
            "--outputs", "11", "--json", out["json"], "--csv", out["csv"], "--save-scenario", out["toml"])
    assert p.returncode == 0, p.stderr
    res = swarmc.optimize(sc, seed=2, bounds={"C_h": (0.1, 2), "r": (5, 15)}, progress=False)
    d = json.loads(out["json"].read_text())
    assert d["x"] == res.x and d["fun"] == res.fun and set(d["x"]) == {"C_h", "r"}
    # One serialisation: the same keys, and the same values bar the wall times.
    mine = res.to_dict()
    assert list(d) == list(mine)
    assert {k: v for k, v in d.items() if k not in ("seconds", "history")} == \
        {k: v for k, v in mine.items() if k not in ("seconds", "history")}
    saved = swarmc.Scenario.load(out["toml"])
    assert saved == res.scenario
    assert swarmc.simulate(saved).total_fuel == res.fun
    rows = np.loadtxt(out["csv"], delimiter=",", skiprows=1)
    ref = swarmc.simulate(res.scenario, outputs=11)
    assert rows.shape == (11 * 20, 10)
    np.testing.assert_array_equal(rows[-20:, 2:5], ref.final_positions)


def test_optimize_checks_every_output_path_first(tmp_path):
    _, path = short_file(tmp_path, method="paper-ga", max_generations=2)
    json_out = tmp_path / "r.json"
    for flag in ("--csv", "--save-scenario", "--json"):
        args = ["--json", json_out] if flag != "--json" else []
        p = run("optimize", path, *args, flag, tmp_path / "missing" / "x")
        assert p.returncode == 2 and f"{flag} = " in p.stderr and "gen " not in p.stdout
        assert not json_out.exists()


@pytest.mark.parametrize("args, text", [
    (["--bounds", "C_h=x"], "--bounds C_h=x: expected NAME=LO:HI"),
    (["--bounds", "nope=1:2"], "optimizer.bounds.nope"),
    (["--bounds", "C_h=2:3"], "the initial set lies outside"),
])
def test_optimize_bad_bounds(args, text):
    p = run("optimize", PAPER, *args)
    assert p.returncode == 2 and text in p.stderr, p.stderr
