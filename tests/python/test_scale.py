import math

import numpy as np
import pytest

import swarmc


def test_scaled_scenarios_keep_the_papers_spacing():
    assert swarmc.Scenario.scaled(20) == swarmc.Scenario.paper()
    sc = swarmc.Scenario.scaled(300)
    assert sc.count == 300 and len(sc.obstacles) == 3
    x = sc.positions
    d = np.linalg.norm(x[1] - x[0])
    assert d == pytest.approx(2 * math.pi * 4 / 20, rel=1e-4)  # the paper's neighbour distance
    # The ring keeps the paper's spacing (20 craft on r = 10 m); the horizon and
    # the obstacles' x grow with it; obstacles at the paper's distance from the
    # ring, same polar angle.
    grow = 300 / 20
    assert 2 * math.pi * sc.potential["r"] / 300 == pytest.approx(2 * math.pi * 10 / 20)
    assert sc.t_final == pytest.approx(60.0 * grow)
    for o, p in zip(sc.obstacles, swarmc.Scenario.paper().obstacles):
        assert o["position"][0] == pytest.approx(p["position"][0] * grow)
        rho, rho_p = np.hypot(*o["position"][1:]), np.hypot(*p["position"][1:])
        assert rho - sc.potential["r"] == pytest.approx(rho_p - 10.0)
        assert np.arctan2(*o["position"][1:]) == pytest.approx(np.arctan2(*p["position"][1:]))
    # Below 20 craft: the paper's ring, horizon and obstacles, the launch spacing kept.
    small = swarmc.Scenario.scaled(10)
    assert small.potential["r"] == 10.0 and small.t_final == 60.0
    assert small.obstacles == swarmc.Scenario.paper().obstacles
    assert np.linalg.norm(small.positions[1] - small.positions[0]) == pytest.approx(
        2 * 2.0 * math.sin(math.pi / 10))  # chord of the 2 m launch circle
    dense = swarmc.Scenario.scaled(500, "sphere")
    assert dense.count == 500 and dense.obstacles == []
    assert (dense.potential["a"], dense.potential["b"], dense.potential["c"]) == (0.0, 0.0, 0.0)
    radii = np.linalg.norm(dense.positions, axis=1)
    assert np.allclose(radii, radii[0]) and dense.potential["r"] == pytest.approx(radii[0] + 6.0)


@pytest.mark.parametrize("n", [100, 200, 500, 1000])
def test_scaled_ring_is_feasible(n):
    """The paper's setting stays a feasible baseline as the swarm grows (two
    outputs: only the summary at t_final is read)."""
    r = swarmc.simulate(swarmc.Scenario.scaled(n), outputs=2)
    c = r.scenario.constraints
    assert r.formation_error <= c["formation_tolerance"]
    assert r.min_separation >= c["min_separation"] and r.min_clearance >= c["min_clearance"]
    assert r.feasible


@pytest.mark.parametrize("args, exc", [((0,), ValueError), ((2.5,), TypeError), ((10, "cube"), ValueError),
                                       ((True,), TypeError), ((2_000_000,), ValueError)])
def test_scaled_bad_input(args, exc):
    with pytest.raises(exc):
        swarmc.Scenario.scaled(*args)


@pytest.fixture(scope="module")
def n200():
    # 200 craft settled on a dense ring (6 m outside the launch circle, the
    # obstacles 0.5 m to 1 m inside it, as scaled(200) was before it kept the
    # ring's spacing): a stiff test of the pair search. 20 s: the swarm's fuel
    # is well conditioned there (after ~30 s small perturbations grow; BENCHMARKS.md#bench-scale).
    sc = swarmc.Scenario.scaled(200)
    launch_r = sc.to_dict()["swarm"]["launch"]["radius"]
    obstacles = []
    for o in swarmc.Scenario.paper().obstacles:
        x, y, z = o["position"]
        out = (math.hypot(y, z) + launch_r - 4.0) / math.hypot(y, z)
        obstacles.append({**o, "position": [x, y * out, z * out]})
    return sc.replace(potential={"r": launch_r + 6.0}, obstacles=obstacles, simulation={"t_final": 20.0})


def test_cutoff_matches_all_pairs_at_n200(n200):
    """Cutoff and all-pairs differ by at most the cutoff's velocity bound (1e-3
    atol) plus the two integrations' errors: 1e3 x rtol relative, the
    allowance the convergence tests justify (measured: 2e-9)."""
    rtol = 1e-10
    full = swarmc.simulate(n200, rtol=rtol, atol=1e-12, outputs=5, pair_search="all-pairs")
    cut = swarmc.simulate(n200, rtol=rtol, atol=1e-12, outputs=5, pair_search="cells")
    assert full.stats["pair_search"] == "all-pairs" and full.stats["pairs"] == 200 * 199 // 2
    assert cut.stats["pair_search"] == "cells" and cut.stats["pairs"] < full.stats["pairs"]
    assert cut.total_fuel == pytest.approx(full.total_fuel, rel=1e3 * rtol)
    np.testing.assert_allclose(cut.positions, full.positions, atol=1e-6)
    # Distances are as close as the positions (a minimum moves with them).
    assert cut.min_separation == pytest.approx(full.min_separation, abs=1e-6)
    assert cut.min_clearance == pytest.approx(full.min_clearance, abs=1e-6)


def test_fuel_converges_as_the_cutoff_bound_tightens(n200):
    full = swarmc.simulate(n200, rtol=1e-10, atol=1e-12, outputs=2, pair_search="all-pairs").total_fuel
    errors = []
    for tol in (1e-1, 1e-3, 1e-5, 1e-7):
        r = swarmc.simulate(n200, rtol=1e-10, atol=1e-12, outputs=2, pair_search="cells", pair_tolerance=tol)
        expected_cutoff = 1.0 * math.log(199 * 2.0 / (1.0 * tol))  # L_r ln((n-1) C_r / (L_r tol))
        assert r.stats["pair_cutoff"] == pytest.approx(expected_cutoff, rel=1e-12)
        errors.append(abs(r.total_fuel - full) / full)
    # Measured: 2.8e-4, 8.5e-6, 1.5e-7, then the integration's own noise (~6e-9).
    assert errors[0] > errors[1] > errors[2] > errors[3]
    assert errors[3] < 1e-7


def test_pair_search_bad_input():
    sc = swarmc.Scenario.paper()
    with pytest.raises(ValueError, match='pair_search = "nearby"'):
        swarmc.simulate(sc, pair_search="nearby")
    with pytest.raises(ValueError, match="pair_tolerance = -1"):
        swarmc.simulate(sc, pair_tolerance=-1)
    with pytest.raises(TypeError, match="pair_search = 3"):
        swarmc.simulate(sc, pair_search=3)
