"""Drawn obstacle fields and the obstacle index (docs/model.md#model-obstacle-fields)."""
import json
import subprocess

import numpy as np
import pytest
import scipy.stats

import swarmc

import shared_scenarios

def field(count=400, velocity="[0.0, 0.0, 0.0]", sigma=0.0):
    return shared_scenarios.field(count, velocity, sigma)


def cli(*args):
    return subprocess.run(["swarmc_cli", *map(str, args)], capture_output=True, text=True, timeout=300)


def test_expand_lists_the_particles_and_keeps_the_bits():
    sc = field(60)
    e = sc.expand()
    assert len(e.obstacles) == 60 and e.obstacle_fields == [] and len(sc.obstacle_fields) == 1
    assert "a field of 60 particles" in repr(sc)
    r0, r1 = swarmc.simulate(sc), swarmc.simulate(swarmc.Scenario.from_toml(e.to_toml()))
    assert r0.total_fuel == r1.total_fuel and r0.min_clearance == r1.min_clearance
    assert np.array_equal(r0.positions, r1.positions)


def test_radii_against_the_power_law_with_scipy():
    e = field(5000).expand()
    radii = np.array([o["radius"] for o in e.obstacles])
    a, b, q = 0.05, 1.0, 3.0

    def cdf(r):
        return (r ** (1 - q) - a ** (1 - q)) / (b ** (1 - q) - a ** (1 - q))

    assert scipy.stats.kstest(radii, cdf).pvalue > 1e-3
    assert scipy.stats.kstest(radii, lambda r: (r - a) / (b - a)).pvalue < 1e-6  # not uniform
    centres = np.array([o["position"] for o in e.obstacles])
    assert (centres >= [4, -12, -12]).all() and (centres <= [24, 12, 12]).all()
    d = np.linalg.norm(centres[:, None, :] - sc_positions()[None, :, :], axis=2)
    assert (d > radii[:, None] + 0.5).all()


def sc_positions():
    return swarmc.Scenario.paper().positions


def test_cli_expand_writes_a_scenario_that_simulates_to_the_same_bits(tmp_path):
    src = tmp_path / "field.toml"
    src.write_text(shared_scenarios.field_toml(50, "[-0.1, 0.0, 0.0]", 0.05))
    out = tmp_path / "expanded.toml"
    p = cli("expand", src, "--out", out)
    assert p.returncode == 0, p.stderr
    assert out.read_text().count("[[obstacles]]") == 50 and "obstacle_fields" not in out.read_text()
    a = json.loads(cli("simulate", src, "--summary-json").stdout)
    b = json.loads(cli("simulate", out, "--summary-json").stdout)
    for key in ("total_fuel", "min_clearance", "min_separation", "formation_error"):
        assert a[key] == b[key]
    bad = tmp_path / "bad.toml"
    bad.write_text("[[obstacle_fields]]\ncount = 3\nbox_min = [-0.1, 3.9, -0.1]\nbox_max = [0.1, 4.1, 0.1]\n")
    p = cli("expand", bad, "--out", tmp_path / "never.toml")
    assert p.returncode == 2 and "obstacle_fields[0].count = 3: particle 0 could not be placed" in p.stderr
    assert not (tmp_path / "never.toml").exists()
    with pytest.raises(ValueError, match="could not be placed"):
        swarmc.Scenario.load(bad).expand()


@pytest.mark.parametrize("velocity,sigma", [("[0.0, 0.0, 0.0]", 0.0), ("[-0.3, 0.1, 0.0]", 0.1)])
def test_index_agrees_with_all_obstacles(velocity, sigma):
    sc = field(400, velocity, sigma)
    every = swarmc.simulate(sc, obstacle_search="all")
    # 1e-6 puts the cutoff (20.5 m) inside the field: the index drops terms.
    index = swarmc.simulate(sc, obstacle_search="cells", obstacle_tolerance=1e-6)
    assert every.stats["obstacle_search"] == "all" and index.stats["obstacle_search"] == "cells"
    assert 0 < index.stats["obstacle_terms"] < 400 * sc.count
    assert index.total_fuel == pytest.approx(every.total_fuel, rel=1e-6)
    assert index.min_clearance == pytest.approx(every.min_clearance, abs=1e-6)
    assert index.summary()["min_clearance_craft_obstacle"] == every.summary()["min_clearance_craft_obstacle"]
    # A loose tolerance cuts more, and the fuel moves: the comparison can fail.
    loose = swarmc.simulate(sc, obstacle_search="cells", obstacle_tolerance=1e-1)
    assert loose.total_fuel != pytest.approx(every.total_fuel, rel=1e-6)


def test_obstacle_search_options_are_checked():
    with pytest.raises(ValueError, match='obstacle_search = "some": expected "auto", "all" or "cells"'):
        swarmc.simulate(swarmc.Scenario.paper(), obstacle_search="some")
    with pytest.raises(ValueError, match="obstacle_tolerance = -1.0: must be positive"):
        swarmc.simulate(swarmc.Scenario.paper(), obstacle_tolerance=-1.0)
    assert swarmc.simulate(swarmc.Scenario.paper(), outputs=2).stats["obstacle_search"] == "all"


# --- fields in ensembles (docs/model.md#model-uncertainty: drawn afresh in every sample) ---

MASK = (1 << 64) - 1


def splitmix64(x):
    """Steele, Lea and Flood's finaliser, written out independently of the engine."""
    z = (x + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def documented_field_seed(seed, s, f):
    """The rule in uncertainty.hpp and the README: splitmix64(key + 1 + f), top bit cleared."""
    key = splitmix64((splitmix64(seed) + s) & MASK)
    return splitmix64((key + 1 + f) & MASK) & ((1 << 63) - 1)


def particles(sc, skip=0):
    return np.array([o["position"] + o["velocity"] + [o["radius"]] for o in sc.to_dict()["obstacles"][skip:]])


@pytest.fixture(scope="module")
def field_ensemble():
    own = [{"position": [30.0, 5.0, 0.0], "velocity": [0.0, 0.0, 0.0], "radius": 1.0, "C": 2.0, "L": 1.0}]
    sc = field(25, sigma=0.01).replace(obstacles=own, uncertainty={
        "samples": 4, "seed": 11, "launch_position": 0.0, "obstacle_position": 0.5, "obstacle_velocity": 0.01})
    return sc, swarmc.ensemble(sc, threads=1, progress=False)


def test_an_ensemble_draws_its_fields_afresh_in_every_sample(field_ensemble):
    sc, e = field_ensemble
    samples = [e.scenario(s) for s in range(e.samples)]
    for s, sample in enumerate(samples):
        assert sample.obstacle_fields == [] and len(sample.obstacles) == 1 + 25
        # The rule as documented, checked against a plain draw of the nominal's field with that seed
        # (no launch dispersion here, so the particles avoid the nominal launch positions): the
        # particles are the draw's exactly, not moved by obstacle_position/obstacle_velocity.
        d = sc.to_dict()
        del d["uncertainty"]
        d["obstacle_fields"][0]["seed"] = documented_field_seed(11, s, 0)
        plain = swarmc.Scenario.from_dict(d).expand()
        assert particles(sample, 1).tobytes() == particles(plain, 1).tobytes()
        # The scenario's own obstacle is dispersed.
        assert sample.to_dict()["obstacles"][0]["position"] != [30.0, 5.0, 0.0]
    assert len({particles(x, 1).tobytes() for x in samples}) == e.samples  # every sample its own field
    nominal = particles(sc.expand(), 1)
    assert all(particles(x, 1).tobytes() != nominal.tobytes() for x in samples)


def test_a_sample_s_field_is_the_same_at_any_thread_count_and_order(field_ensemble):
    sc, e = field_ensemble
    two = swarmc.ensemble(sc, threads=2, progress=False)
    assert e.fuel.tobytes() == two.fuel.tobytes() and e.min_clearance.tobytes() == two.min_clearance.tobytes()
    alone = swarmc.Scenario._wrap(swarmc._core.sample_scenario(sc._core, 3))  # sample 3 drawn first and alone
    assert alone.to_toml() == e.scenario(3).to_toml() == two.scenario(3).to_toml()


def test_an_exported_field_sample_simulates_to_its_row(field_ensemble, tmp_path):
    sc, e = field_ensemble
    for s in (0, 2):
        r = swarmc.simulate(e.scenario(s))
        assert r.total_fuel == e.fuel[s] and r.min_clearance == e.min_clearance[s]
    src, out = tmp_path / "fields.toml", tmp_path / "sample.toml"
    sc.save(src)
    p = cli("ensemble", src, "--export-sample", 1, "--out", out)
    assert p.returncode == 0, p.stderr
    text = out.read_text()
    assert "obstacle_fields" not in text and text.count("[[obstacles]]") == 26
    assert swarmc.simulate(swarmc.Scenario.load(out)).total_fuel == e.fuel[1]
