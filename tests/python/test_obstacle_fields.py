"""Drawn obstacle fields and the obstacle index (MODEL.md section 8, issue 14)."""
import json
import subprocess

import numpy as np
import pytest
import scipy.stats

import swarmc

FIELD = """
[simulation]
t_final = 20.0
outputs = 5
[[obstacle_fields]]
count = {count}
box_min = [4.0, -12.0, -12.0]
box_max = [24.0, 12.0, 12.0]
radius_min = 0.05
radius_max = 1.0
q = 3.0
C = 2.0
L = 1.0
velocity = {velocity}
velocity_sigma = {sigma}
seed = 2
"""


def field(count=400, velocity="[0.0, 0.0, 0.0]", sigma=0.0):
    return swarmc.Scenario.from_toml(FIELD.format(count=count, velocity=velocity, sigma=sigma))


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
    src.write_text(FIELD.format(count=50, velocity="[-0.1, 0.0, 0.0]", sigma=0.05))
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
