"""Property-based fuzzing of the scenario loader: every input either loads or
raises ValueError/TypeError. No crash (the process would die), no hang
(hypothesis' deadline), whatever the bytes."""

import swarmc
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

PAPER = swarmc.Scenario.paper().to_toml()

# Mutations of the paper's TOML: a slice replaced by random text, or a number changed.
mutation = st.tuples(
    st.integers(0, len(PAPER)), st.integers(0, 40),
    st.text(alphabet=st.sampled_from(list("[]{}=,.\"'#\n -+0123456789eEinfatrus_xyzabcL")), max_size=30),
)

toml_value = st.recursive(
    st.one_of(st.booleans(), st.integers(-10**20, 10**20), st.floats(allow_nan=True),
              st.text(max_size=8)),
    lambda children: st.one_of(st.lists(children, max_size=4),
                               st.dictionaries(st.text(max_size=6), children, max_size=4)),
    max_leaves=12,
)
SECTIONS = ["swarm", "potential", "motion", "obstacles", "simulation", "constraints", "optimizer"]
KEYS = ["count", "mass", "radius", "positions", "launch", "a", "C_h", "L_e", "r", "center",
        "velocity", "position", "C", "L", "t_final", "rtol", "atol", "outputs", "fuel_metric",
        "launch_from_rest", "min_separation", "method", "bounds", "seed", "population"]
scenario_dict = st.dictionaries(
    st.sampled_from(SECTIONS),
    st.one_of(st.dictionaries(st.sampled_from(KEYS), toml_value, max_size=4), toml_value),
    max_size=4,
)


def _loads_or_rejects(fn, *args):
    try:
        sc = fn(*args)
    except (ValueError, TypeError):
        return
    # What loads must round-trip.
    assert swarmc.Scenario.from_toml(sc.to_toml()) == sc


@settings(max_examples=600, deadline=2000, suppress_health_check=[HealthCheck.too_slow])
@given(mutation)
def test_mutated_paper_toml(m):
    start, length, text = m
    _loads_or_rejects(swarmc.Scenario.from_toml, PAPER[:start] + text + PAPER[start + length:])


@settings(max_examples=300, deadline=2000)
@given(st.text(max_size=200))
def test_random_text(text):
    _loads_or_rejects(swarmc.Scenario.from_toml, text)


@settings(max_examples=300, deadline=2000, suppress_health_check=[HealthCheck.too_slow])
@given(scenario_dict)
def test_random_dicts(d):
    _loads_or_rejects(swarmc.Scenario.from_dict, d)
