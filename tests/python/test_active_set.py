"""What holds an optimum: the free parameters at a bound and the constraints without
margin, in the record, the result, its repr and the CLI's summary (optimize/active_set.hpp)."""

import os
import subprocess

import numpy as np
import pytest

import swarmc

# r alone in [8, 10]: the paper's fuel falls as the ring shrinks towards 8 m, and the GA's
# operators clamp onto the bound, so it ends on r = 8 exactly.
RUN = dict(method="ga", seed=1, max_evaluations=48, bounds={"r": (8.0, 10.0)}, progress=False)


@pytest.fixture(scope="module")
def held():
    return swarmc.optimize(swarmc.Scenario.paper(), **RUN)


def expected_bounds(res):
    out = []
    for name, (lo, hi) in res.bounds.items():
        room, x = 1e-6 * (hi - lo), res.x[name]
        if x >= hi - room or x <= lo + room:
            out.append({"name": name, "side": "upper" if x >= hi - room else "lower", "value": x})
    return out


def expected_constraints(res):
    bounds = res.scenario.constraints
    # max_lost cannot bind without collisions model "lose" (the paper's is "none").
    return [{"name": k, "margin": m} for k, m in res.margins.items()
            if m is not None and bounds.get(k) is not None and k != "max_lost"
            and abs(m) <= (1e-3 * abs(bounds[k]) if bounds[k] != 0 else 1e-6)]


def test_the_record_names_what_holds_the_optimum(held):
    assert held.active_bounds == expected_bounds(held)
    assert held.active_bounds == [{"name": "r", "side": "lower", "value": 8.0}]
    assert held.active_constraints == expected_constraints(held)
    assert "at a bound" in repr(held._headline())


def test_an_older_record_reads_as_holding_nothing(held):
    record = held.to_dict()
    del record["active_bounds"], record["active_constraints"]
    old = swarmc.OptimizeResult(record)
    assert old.active_bounds == [] and old.active_constraints == []


def test_the_cli_summary_says_it(tmp_path):
    src = tmp_path / "paper.toml"
    swarmc.Scenario.paper().save(src)
    p = subprocess.run(["swarmc_cli", "optimize", str(src), "--method", "ga", "--seed", "1", "--max-evaluations", "48",
                        "--bounds", "r=8:10", "--quiet"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "at a bound of the search box: r = 8 (lower)\n" in p.stdout


def test_a_constraint_without_margin_is_named(tmp_path):
    # The minimum separation is set at launch, the same for every candidate: a bound just under it
    # leaves every candidate feasible, the run unchanged, and the optimum 1e-4 of it from the bound.
    sc = swarmc.Scenario.paper()
    observed = swarmc.simulate(sc).min_separation
    tight = sc.replace(constraints={"min_separation": observed * (1 - 1e-4)})
    res = swarmc.optimize(tight, **RUN)
    (active,) = res.active_constraints
    assert active["name"] == "min_separation" and active["margin"] == pytest.approx(observed * 1e-4, rel=1e-6)
    assert res.active_constraints == expected_constraints(res)
    src = tmp_path / "tight.toml"
    tight.save(src)
    p = subprocess.run(["swarmc_cli", "optimize", str(src), "--method", "ga", "--seed", "1", "--max-evaluations", "48",
                        "--bounds", "r=8:10", "--quiet"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and "on a constraint (no margin): min_separation (margin 0.000125)" in p.stdout


def test_a_parameter_pinned_by_its_bounds_is_not_held_by_them():
    res = swarmc.optimize(swarmc.Scenario.paper(), "ga", seed=1, max_evaluations=32, progress=False,
                          bounds={"C_h": (1.0, 1.0), "r": (8.0, 10.0)})
    assert all(b["name"] != "C_h" for b in res.active_bounds)
