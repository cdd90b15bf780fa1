"""swarmc.sensitivity and swarmc_cli gradient: the exact gradients
against central differences of swarmc.simulate, and the API around them."""

import json
import math
import subprocess

import pytest

import swarmc

# Differences need a tight run: the fuel's jitter from the step sequence over h is their noise.
TIGHT = dict(rtol=1e-12, atol=1e-14, outputs=2)


def small(count=6, t_final=15.0, **simulation):
    """The paper's field with a few craft and a short horizon."""
    return swarmc.Scenario.paper().replace(swarm={"count": count}, simulation={"t_final": t_final, **simulation})


def richardson(scenario, name, observe, rel=2e-4):
    """(4 D(h/2) - D(h)) / 3 of observe(simulate(...)) by one parameter: truncation O(h^4)."""
    p = scenario.parameter(name)
    h = rel * max(1.0, abs(p))

    def at(x):
        return observe(swarmc.simulate(scenario, params={name: x}, **TIGHT))

    coarse = (at(p + h) - at(p - h)) / (2 * h)
    fine = (at(p + h / 2) - at(p - h / 2)) / h
    return (4 * fine - coarse) / 3


def check_fuel_gradient(scenario, wrt):
    """Each component within 1e-5 of the differences, relative to max(|g_k|, 0.1 max|g|)
    (the differences' noise is absolute, the same in every component), by the
    default integrator (Adams, or BDF with the delta-v sensitivities) and by BDF."""
    runs = [swarmc.sensitivity(scenario, wrt=wrt, integrator=m, **TIGHT) for m in ("auto", "bdf")]
    for name in wrt:
        fd = richardson(scenario, name, lambda r: r.total_fuel)
        for s in runs:
            largest = max(abs(g) for g in s.gradient.values())
            g = s.gradient[name]
            assert abs(g - fd) <= 1e-5 * max(abs(g), 0.1 * largest), (name, s.result.stats["integrator"], g, fd)


def test_gradient_matches_differences_with_delta_v_from_rest():
    sc = small(count=5, t_final=12.0, fuel_metric="delta_v", launch_from_rest=True)
    sc = sc.replace(motion={"velocity": [1.0, 0.2, 0.0]})
    check_fuel_gradient(sc, ["C_h", "r", "u_y"])


def test_result_api_and_defaults():
    sc = small(count=4, t_final=5.0)
    s = swarmc.sensitivity(sc)
    assert s.wrt == ["a", "b", "c", "C_h", "C_e", "L_e", "r"]  # the scenario's free parameters
    assert list(s.gradient) == s.wrt
    assert isinstance(s.result, swarmc.SimulationResult)
    assert s.total_fuel == s.result.total_fuel
    assert set(s.constraint_gradients) == {"min_separation", "min_clearance", "formation_error",
                                           "max_craft_delta_v"}
    # The work metric without a delta-v budget: max_craft_delta_v's gradient is not computed.
    assert s.constraint_gradients["max_craft_delta_v"] is None
    assert all(math.isfinite(v) for d in s.constraint_gradients.values() if d is not None for v in d.values())
    assert s.seconds > 0
    assert repr(s).startswith("SensitivityResult(total_fuel=") and "C_h=" in repr(s)


def test_max_craft_delta_v_gradient_with_a_budget():
    """A delta-v budget (or the delta_v metric) asks for the delta-v sensitivities."""
    sc = small(count=3, t_final=10.0)
    free = swarmc.simulate(sc, **TIGHT)
    budget = sc.replace(constraints={"max_craft_delta_v": free.max_craft_delta_v + 1.0})
    s = swarmc.sensitivity(budget, wrt=["C_h", "r"], **TIGHT)
    assert set(s.constraint_gradients["max_craft_delta_v"]) == {"C_h", "r"}
    for name in ("C_h", "r"):
        fd = richardson(budget, name, lambda r: r.max_craft_delta_v)
        g = s.constraint_gradients["max_craft_delta_v"][name]
        assert abs(g - fd) <= 1e-5 * max(abs(g), 1e-3), (name, g, fd)
    # The fuel gradient does not depend on whether the delta-v sensitivities ride along.
    plain = swarmc.sensitivity(sc, wrt=["C_h", "r"], **TIGHT)
    assert plain.constraint_gradients["max_craft_delta_v"] is None
    for name in ("C_h", "r"):
        assert plain.gradient[name] == pytest.approx(s.gradient[name], rel=1e-8)


def test_geometric_constraint_gradients_match_differences():
    """Each observable's gradient, the active pair's derivative held at its time, against
    Richardson differences of what simulate() measures. Eight craft pulled into a ring of
    r = 4, tighter than their launch circle, so that the closest approach falls mid-flight
    (at t = 12.5 s: at launch it would not depend on the parameters). Each component within
    1e-6 of the differences, relative to max(|g_k|, 0.1 max|g|) as in check_fuel_gradient:
    measured at most 1.5e-7 (the differences' noise), so 1e-6 leaves room for other
    compilers while a sign, a swapped component or a factor stays far outside."""
    sc = small(count=8, t_final=15.0).replace(potential={"r": 4.0})
    wrt = ["C_h", "r", "a", "L_e"]
    s = swarmc.sensitivity(sc, wrt=wrt, **TIGHT)
    assert 0 < s.result.min_separation_time < 15.0  # mid-flight: a pair the parameters move
    for observable in ("min_separation", "min_clearance", "formation_error"):
        gradient = s.constraint_gradients[observable]
        assert list(gradient) == wrt
        largest = max(abs(g) for g in gradient.values())
        for name in wrt:
            fd = richardson(sc, name, lambda r: getattr(r, observable))
            g = gradient[name]
            assert abs(g - fd) <= 1e-6 * max(abs(g), 0.1 * largest), (observable, name, g, fd)


def test_params_apply_and_nothing_to_measure_is_none():
    sc = small(count=1, t_final=4.0).replace(obstacles=[])
    s = swarmc.sensitivity(sc, params={"C_h": 0.7}, wrt=["C_h", "mu"])
    assert s.result.scenario.parameter("C_h") == 0.7
    assert s.constraint_gradients["min_separation"] is None  # one craft
    assert s.constraint_gradients["min_clearance"] is None  # no obstacles
    assert set(s.constraint_gradients["formation_error"]) == {"C_h", "mu"}


@pytest.mark.parametrize("wrt, message", [(["C_h", "zeta"], "wrt = zeta: unknown parameter"),
                                          (["r", "r"], "wrt = r: listed twice")])
def test_bad_wrt_is_named(wrt, message):
    with pytest.raises(ValueError, match=message):
        swarmc.sensitivity(small(count=2, t_final=1.0), wrt=wrt)


def test_wrt_must_be_a_list_of_names():
    with pytest.raises(TypeError, match="wrt = 'C_h': expected a list"):
        swarmc.sensitivity(small(count=2, t_final=1.0), wrt="C_h")


def cli(*args):
    return subprocess.run(["swarmc_cli", *map(str, args)], capture_output=True, text=True, timeout=120)


def test_cli_gradient_table_and_json(tmp_path):
    path = tmp_path / "s.toml"
    small(count=3, t_final=4.0).save(path)
    out = tmp_path / "g.json"
    r = cli("gradient", path, "--wrt", "C_h,r", "--json", out, "--rtol", "1e-10", "--atol", "1e-12")
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[0].split()[-2:] == ["C_h", "r"]
    j = json.loads(out.read_text())
    s = swarmc.sensitivity(swarmc.Scenario.load(path), wrt=["C_h", "r"], rtol=1e-10, atol=1e-12)
    assert j["gradient"] == pytest.approx(s.gradient, rel=1e-12)
    assert j["total_fuel"] == pytest.approx(s.total_fuel, rel=1e-12)
    assert set(j["constraint_gradients"]) == set(s.constraint_gradients)


def test_cli_gradient_unknown_parameter_is_one_line(tmp_path):
    path = tmp_path / "s.toml"
    small(count=2, t_final=1.0).save(path)
    r = cli("gradient", path, "--wrt", "a,zz")
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "wrt = zz: unknown parameter" in r.stderr


def test_paper_gradient_matches_differences():  # the full paper scenario: about 1.5 s, in the default suite
    check_fuel_gradient(swarmc.Scenario.paper(), ["a", "b", "c", "C_h", "C_e", "L_e", "r"])
