"""Property-based fuzzing of every way into the engine: scenario text, dicts
(with recursion, deep nesting, huge magnitudes and odd keys), simulate's
arguments and the command line. Every input is either accepted, and then runs
in bounded time to a finite result, or refused with ValueError/TypeError (the
CLI: exit code 2 and one line on stderr). No crash (the process would die), no
hang (each example has a deadline), whatever the input.

The suite runs about 9,000 examples. More: ``HYPOTHESIS_PROFILE=nightly
python3 -m pytest tests/python/test_fuzz.py`` (ten times as many each).
"""

import math
import os
import subprocess
import sys

import swarmc
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

settings.register_profile("ci", deadline=5000, suppress_health_check=[HealthCheck.too_slow], derandomize=True)
settings.register_profile("nightly", deadline=20000, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
SCALE = 10 if os.environ.get("HYPOTHESIS_PROFILE") == "nightly" else 1

PAPER = swarmc.Scenario.paper().to_toml()

# Mutations of the paper's TOML: a slice replaced by random text, or a number changed.
mutation = st.tuples(
    st.integers(0, len(PAPER)), st.integers(0, 40),
    st.text(alphabet=st.sampled_from(list("[]{}=,.\"'#\n -+0123456789eEinfatrus_xyzabcL")), max_size=30),
)

# Numbers at the edges: huge, tiny, non-finite, integers past 64 bits.
edge_number = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([1e300, -1e300, 1e200, 1e160, 1e-300, 5e-324, 0.0, -0.0, 1e9, 1e6, 1e-170]),
    st.integers(-10**400, 10**400),
)
odd_text = st.one_of(st.text(max_size=8), st.text(max_size=3).map(lambda s: s * 5000),
                     st.sampled_from(["\x00", "a\x00b", "é", "\U0001F680", ""]))
toml_value = st.recursive(
    st.one_of(st.booleans(), st.integers(-10**20, 10**20), edge_number, odd_text),
    lambda children: st.one_of(st.lists(children, max_size=4),
                               st.dictionaries(odd_text, children, max_size=4)),
    max_leaves=12,
)
SECTIONS = ["swarm", "potential", "motion", "obstacles", "simulation", "constraints", "optimizer", "uncertainty",
            "obstacle_fields", "collisions"]
KEYS = ["count", "mass", "radius", "positions", "launch", "a", "C_h", "L_e", "r", "center",
        "velocity", "position", "C", "L", "t_final", "rtol", "atol", "outputs", "fuel_metric",
        "launch_from_rest", "min_separation", "method", "bounds", "seed", "population", "normal",
        "C_r", "L_r", "mu", "max_craft_delta_v", "formation_tolerance", "samples", "launch_position",
        "obstacle_position", "obstacle_velocity", "box_min", "box_max", "radius_min", "radius_max", "q",
        "velocity_sigma", "model", "max_lost", "robust", "objective", "alpha", "chance", "validation_samples"]
scenario_dict = st.dictionaries(
    st.sampled_from(SECTIONS),
    st.one_of(st.dictionaries(st.sampled_from(KEYS), toml_value, max_size=4), toml_value),
    max_size=4,
)

# A value of one paper key replaced by an edge number: the likeliest to load and then run.
PAPER_DICT = swarmc.Scenario.paper().to_dict()
NUMERIC_KEYS = [(section, key) for section, table in PAPER_DICT.items() if isinstance(table, dict)
                for key, value in table.items() if isinstance(value, (int, float)) and not isinstance(value, bool)]
edge_paper = st.tuples(st.sampled_from(NUMERIC_KEYS), edge_number)


def _loads_or_rejects(fn, *args):
    try:
        sc = fn(*args)
    except (ValueError, TypeError):
        return None
    # What loads must round-trip.
    assert swarmc.Scenario.from_toml(sc.to_toml()) == sc
    return sc


def _runs_or_rejects(sc):
    """An accepted scenario, shortened, runs to finite numbers or fails with a clear error."""
    if sc is None or sc.count > 64:
        return
    short = sc.replace(simulation={"t_final": min(sc.t_final, 2.0), "outputs": 2})
    try:
        r = swarmc.simulate(short, max_steps=5_000)
    except (ValueError, TypeError, RuntimeError) as e:
        assert str(e) and "\n" not in str(e)
        return
    assert math.isfinite(r.total_fuel) and r.total_fuel >= 0 and math.isfinite(r.formation_error)


@settings(max_examples=3500 * SCALE)
@given(mutation)
def test_mutated_paper_toml(m):
    start, length, text = m
    _loads_or_rejects(swarmc.Scenario.from_toml, PAPER[:start] + text + PAPER[start + length:])


@settings(max_examples=2000 * SCALE)
@given(st.text(max_size=200))
def test_random_text(text):
    _loads_or_rejects(swarmc.Scenario.from_toml, text)


@settings(max_examples=2000 * SCALE)
@given(scenario_dict)
def test_random_dicts(d):
    _loads_or_rejects(swarmc.Scenario.from_dict, d)


@settings(max_examples=1000 * SCALE)
@given(edge_paper)
def test_edge_values_load_and_run_or_are_refused(case):
    (section, key), value = case
    d = swarmc.Scenario.paper().to_dict()
    d[section][key] = value
    _runs_or_rejects(_loads_or_rejects(swarmc.Scenario.from_dict, d))


@settings(max_examples=200 * SCALE)
@given(st.integers(1, 3000), st.sampled_from(["list", "dict"]))
def test_deep_and_self_referencing_input_is_refused(depth, kind):
    nested = [0.0, 0.0, 0.0]
    for _ in range(depth):
        nested = [nested] if kind == "list" else {"a": nested}
    try:
        swarmc.Scenario.from_dict({"swarm": {"positions": nested}})
    except (ValueError, TypeError) as e:
        assert "\n" not in str(e) and len(str(e)) < 400
    loop = []
    loop.append(loop)
    try:
        swarmc.Scenario.from_dict({"swarm": {"positions": [loop]}})
        raise AssertionError("a self-referencing list was accepted")
    except ValueError as e:
        assert "nested more than" in str(e)


simulate_kwargs = st.fixed_dictionaries({}, optional={
    "rtol": st.one_of(edge_number, odd_text, st.none()),
    "atol": st.one_of(edge_number, st.none()),
    # Counts that run quickly, and counts far past every limit (refused before any allocation).
    "outputs": st.one_of(st.integers(-5, 10**4), st.integers(10**8, 10**20), st.lists(edge_number, max_size=4),
                         odd_text, st.booleans()),
    "max_steps": st.one_of(st.integers(-10, 5000), st.integers(10**19, 10**30), edge_number, odd_text),
    "integrator": st.one_of(st.sampled_from(["auto", "adams", "bdf", "rk4", ""]), edge_number),
    "pair_search": st.one_of(st.sampled_from(["auto", "cells", "all-pairs", "x"]), st.integers()),
    "pair_tolerance": st.one_of(edge_number, st.none()),
    "params": st.one_of(st.dictionaries(st.sampled_from(["C_h", "a", "r", "L_e", "zeta", "u_x"]), toml_value,
                                        max_size=2), toml_value),
})
SHORT = swarmc.Scenario.paper().replace(simulation={"t_final": 1.0, "outputs": 2})


@settings(max_examples=300 * SCALE)
@given(simulate_kwargs)
def test_simulate_arguments(kwargs):
    try:
        r = swarmc.simulate(SHORT, **{"max_steps": 5_000, **kwargs})
    except (ValueError, TypeError, RuntimeError, OverflowError) as e:
        assert not isinstance(e, OverflowError), f"OverflowError without a key: {e}"
        assert str(e) and "\n" not in str(e)
        return
    assert math.isfinite(r.total_fuel)


CLI_VALUES = st.one_of(st.sampled_from(["0", "-1", "1e400", "nan", "inf", "99999999999999999999", "", "x", "1.5",
                                        "2", "adams", "cells", "--", "-", "\u00e9"]),
                       st.integers(-10**6, 10**6).map(str))
CLI_FLAGS = ["--rtol", "--atol", "--integrator", "--linear-solver", "--pair-search", "--pair-tolerance",
             "--seed", "--population", "--bits", "--mutation-rate", "--elitism", "--tolerance",
             "--max-evaluations", "--generations", "--threads", "--method"]


@settings(max_examples=60 * SCALE, deadline=60000)
@given(st.sampled_from(["simulate", "optimize"]), st.lists(st.tuples(st.sampled_from(CLI_FLAGS), CLI_VALUES),
                                                            max_size=3))
def test_cli_arguments(tmp_path_factory, command, flags):
    path = tmp_path_factory.mktemp("fuzz") / "short.toml"
    SHORT.replace(optimizer={"max_evaluations": 6, "population": 3}).save(path)
    argv = ["swarmc_cli", command, str(path), *[x for pair in flags for x in pair]]
    if command == "optimize":
        argv.append("--quiet")
    p = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    assert p.returncode in (0, 1, 2), (argv, p.returncode, p.stderr)  # never a signal (negative)
    if p.returncode != 0:
        lines = p.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("swarmc_cli: error: "), (argv, p.stderr)
