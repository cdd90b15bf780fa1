"""Every numeric argument of the bindings goes through one conversion, before
the GIL is released: Python ints and numpy integers alike
(and floats, for a real argument); bools, strings, floats for an integer and
values beyond 64 bits refused with TypeError/ValueError naming the argument.

The functions and arguments driven are read from the bindings themselves: the
pybind11 signatures of every function and method of swarmc._core (a numeric
parameter shows its kind: int, int | None, float, list[int]) and the solver
keyword table (_core.SOLVER_KEYWORDS). Only the other, non-numeric arguments
have baseline values here, by parameter name.
"""

import os
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import swarmc
from swarmc import _core

settings.register_profile("ci", deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

KINDS = {"int": "integer", "int | None": "integer", "float": "real", "float | None": "real", "list[int]": "integers"}
SOLVER = {name: kind for name, kind, _ in _core.SOLVER_KEYWORDS}


def _split(params: str) -> list[str]:
    """A signature's parameters: split at the commas outside brackets."""
    out, depth, cur = [], 0, ""
    for c in params:
        depth += 1 if c in "[(" else -1 if c in "])" else 0
        if c == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
        else:
            cur += c
    return out + ([cur.strip()] if cur.strip() else [])


def _parameters(fn) -> list[tuple[str, str, bool]]:
    """(name, annotation, has a default) of a pybind11 function's signature, self left out."""
    doc = (fn.__doc__ or "").strip().splitlines()
    m = re.match(r"^\w+\((.*)\)( -> .*)?$", doc[0]) if doc else None
    out = []
    for p in _split(m.group(1)) if m else []:
        name, _, rest = p.partition(": ")
        annotation, _, default = rest.partition(" = ")
        if name != "self":
            out.append((name, annotation, bool(default)))
    return out


def _callables():
    """(qualified name, callable) of every function, method and constructor of _core."""
    for name in sorted(dir(_core)):
        obj = getattr(_core, name)
        if isinstance(obj, type) and obj.__module__ == "swarmc._core" and not issubclass(obj, BaseException):
            for attr in sorted(vars(obj)):
                if callable(vars(obj)[attr]) and (attr == "__init__" or not attr.startswith("_")):
                    yield f"{name}.{attr}", getattr(obj, attr)
        elif callable(obj) and not isinstance(obj, type):
            yield name, obj


def numeric_arguments():
    """(qualified name, argument, kind) of every numeric argument of the bindings."""
    out = []
    for qual, fn in _callables():
        for name, annotation, _ in _parameters(fn):
            if annotation in KINDS:
                out.append((qual, name, KINDS[annotation]))
            elif annotation == "object" and SOLVER.get(name) in ("real", "integer", "outputs"):
                out.append((qual, name, "real" if SOLVER[name] == "real" else "integer"))
    return out


NUMERIC = numeric_arguments()
KIND_OF = {(q, a): k for q, a, k in NUMERIC}


def test_the_enumeration_finds_the_arguments_of_the_issue():
    found = set(KIND_OF)
    for expected in [("ensemble", "samples"), ("ensemble", "seed"), ("ensemble", "threads"), ("simulate", "rtol"),
                     ("simulate", "max_steps"), ("simulate", "outputs"), ("Problem.__init__", "max_steps"),
                     ("sample_statistics", "alpha"), ("wilson_interval", "k"), ("ensemble_rows", "samples"),
                     ("Evaluator.__init__", "threads"), ("check_threads", "threads"), ("simulation_report", "max_steps")]:
        assert expected in found
    assert len(NUMERIC) >= 60


def test_no_argument_bypasses_the_conversion():
    """A scalar typed with pybind11's own casters (typing.SupportsInt, ...) would take True as
    1 and convert where no message names it: every numeric scalar is one of the kinds above."""
    bypassing = [(q, n, a) for q, fn in _callables() for n, a, _ in _parameters(fn)
                 if "typing.Supports" in a and "[" not in a]
    assert bypassing == []


# --- baseline values of the other arguments, by name ----------------------------------------------

def tiny():
    """Three craft for a second; hybrid with a budget of a few simulations."""
    return swarmc.Scenario.paper().replace(
        swarm={"count": 3}, simulation={"t_final": 1.0, "outputs": 3},
        uncertainty={"samples": 2, "launch_position": 0.01},
        optimizer={"method": "hybrid", "max_evaluations": 12, "population": 4, "ga_fraction": 0.3,
                   "local_runs": 1, "local_parallel": 1},
    )


SC = tiny()._core
PROBLEM = _core.Problem(SC)
X = np.asarray(PROBLEM.initial)


def local_phase_optimizer():
    """A fresh hybrid optimiser whose pending batch (one point) wants its gradients."""
    opt = _core.make_optimizer(PROBLEM, SC)
    while True:
        xs = opt.ask()
        if opt.wants_gradients:
            return opt
        fitness, violation, _ = PROBLEM.evaluate_batch(xs)
        opt.tell(fitness, violation)


BASELINE = {
    "scenario": lambda: SC, "problem": lambda: PROBLEM, "optimizer": lambda: _core.make_optimizer(PROBLEM, SC),
    "candidates": lambda: X[None, :], "x": lambda: list(X), "values": lambda: np.array([1.0, 2.0, 4.0]),
    "names": lambda: [], "options": lambda: {}, "failure": lambda: "", "params": lambda: None,
    "chunks": lambda: [(SC, ["C_h"], np.array([[1.0]]))], "result": lambda: _core.simulate(SC)[0],
    "file": lambda: "f.toml", "record": lambda: {"generation": 0, "candidates": 1, "evaluations": 1, "best": 1.0,
                                                  "best_violation": 0.0, "mean": 1.0, "feasible": 1, "failed": 0,
                                                  "seconds": 0.0},
}
# Where a function wants another value of an argument than the others do.
OVERRIDES = {("evaluate_gradients", "optimizer"): local_phase_optimizer}
# Valid numbers, by argument name where 1 would not do.
NUMBER = {"n": 2, "outputs": 3, "seconds": 0.5, "alpha": 0.5, "q": 0.5, "u": 0.5, "hi": 2.0, "z": 1.96,
          "index": 0, "max_steps": 1000, "rtol": 1e-6, "atol": 1e-9, "pair_tolerance": 1e-3,
          "obstacle_tolerance": 1e-3}


def call(qual: str, argument: str, value):
    """qual's binding with `argument` = value and valid values for the arguments without a default."""
    name, _, attr = qual.partition(".")
    owner = getattr(_core, name)
    fn = getattr(owner, attr) if attr else owner
    target = owner if attr == "__init__" else getattr({"Problem": PROBLEM}.get(name, owner), attr) if attr else fn
    kwargs = {}
    for pname, _, has_default in _parameters(fn):
        if pname == argument:
            kwargs[pname] = value
        elif (qual, pname) in KIND_OF:
            kwargs[pname] = [0] if KIND_OF[(qual, pname)] == "integers" else NUMBER.get(pname, 1)
        elif pname == "rows":  # the gathered rows of one sample, or a chunk's rows of no parameter
            kwargs[pname] = [_core.EnsembleSample.failure("stand-in")] if qual == "ensemble_gather" else np.zeros((1, 0))
        elif not has_default:
            if pname not in BASELINE:
                raise KeyError(f"{qual}: no baseline value for an argument named {pname!r}: add one to BASELINE")
            kwargs[pname] = OVERRIDES.get((qual, pname), BASELINE[pname])()
    return target(**kwargs)


def outcome(qual, argument, value):
    """"ok", or the error raised (any other fails the test), its message with the value shown as Python's."""
    try:
        call(qual, argument, value)
        return "ok"
    except _core.SimulationError as e:  # it ran, and the integration failed (max_steps = 1)
        return "SimulationError", str(e)
    except (TypeError, ValueError) as e:
        text = str(e)
        for v in value if isinstance(value, list) else [value]:
            text = text.replace(repr(v), repr(plain(v)))
        return "TypeError" if isinstance(e, TypeError) else "ValueError", text  # ScenarioError is a ValueError


def test_every_baseline_call_runs():
    """The driven calls are meaningful: with valid numbers every one of them runs."""
    failing = {}
    for qual, argument, kind in NUMERIC:
        o = outcome(qual, argument, [0] if kind == "integers" else NUMBER.get(argument, 1))
        if o != "ok":
            failing[(qual, argument)] = o
    assert failing == {}


small_int = st.integers(0, 3)
numpy_int = st.tuples(st.sampled_from([np.int8, np.int16, np.int32, np.int64, np.uint8, np.uint32, np.uint64,
                                       np.intp]), small_int).map(lambda t: t[0](t[1]))
numpy_float = st.tuples(st.sampled_from([np.float16, np.float32, np.float64]),
                        st.sampled_from([0.25, 0.5, 0.75, 1.0, 2.0])).map(lambda t: t[0](t[1]))
bools = st.sampled_from([True, False, np.True_, np.False_])
strings = st.sampled_from(["3", "", "nan", b"1"])
floats_for_ints = st.sampled_from([2.5, 1.0, np.float64(2.0), np.float32(0.5), float("nan"), float("inf")])
beyond_64_bits = st.sampled_from([2**63, 2**64 - 1, 2**64, 10**30, -2**63 - 1, -10**30])
huge_reals = st.sampled_from([2**63, 10**30, 1e300, float("inf"), float("nan"), np.float64(1e308)])
negative = st.sampled_from([-1, -2, -2**62, -2**63, np.int64(-1), np.int32(-3), np.int64(-2**63)])


def plain(value):
    """The Python number a numpy scalar stands for."""
    return value.item() if isinstance(value, np.generic) else value


def names_it(message: str, argument: str) -> bool:
    return message.startswith((f"{argument} = ", f"{argument}["))


@pytest.mark.parametrize("qual,argument,kind", NUMERIC, ids=[f"{q}-{a}" for q, a, _ in NUMERIC])
@given(data=st.data())
@settings(max_examples=20)
def test_numeric_arguments(qual, argument, kind, data):
    wrap = (lambda v: [v]) if kind == "integers" else (lambda v: v)
    value = data.draw(numpy_int if kind != "real" else st.one_of(numpy_int, numpy_float), label="numpy")
    # A numpy scalar does exactly what the Python number it holds does.
    assert outcome(qual, argument, wrap(value)) == outcome(qual, argument, wrap(plain(value)))
    # Bools and strings (and floats where an int is expected): TypeError naming the argument.
    bad = data.draw(st.one_of(bools, strings, floats_for_ints) if kind != "real" else st.one_of(bools, strings),
                    label="refused")
    o = outcome(qual, argument, wrap(bad))
    assert o != "ok" and o[0] == "TypeError" and names_it(o[1], argument), o
    # Beyond 64 bits: ValueError naming the argument, never a clamp.
    if kind != "real":
        o = outcome(qual, argument, wrap(data.draw(beyond_64_bits, label="beyond 64 bits")))
        assert o != "ok" and o[0] == "ValueError" and names_it(o[1], argument), o
    # Huge and negative values: they run, or the engine refuses them (no crash, no hang).
    for v in (data.draw(huge_reals if kind == "real" else st.just(2**62), label="huge"),
              data.draw(negative, label="negative")):
        o = outcome(qual, argument, wrap(v))
        assert o == "ok" or o[0] in ("ValueError", "TypeError", "SimulationError"), o


# --- the issue's reproducers -------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs,exc,text", [
    ({"samples": 2.5}, TypeError, "samples = 2.5: expected an int"),
    ({"samples": "3"}, TypeError, "samples = '3': expected an int"),
    ({"samples": True}, TypeError, "samples = True: expected an int"),
    ({"seed": 1.5}, TypeError, "seed = 1.5: expected an int"),
    ({"seed": 2**63}, ValueError, "seed = 9223372036854775808: out of range"),
    ({"seed": 2**64 - 1}, ValueError, "seed = 18446744073709551615: out of range"),
])
def test_ensemble_refuses_bad_numbers_without_crashing(kwargs, exc, text):
    with pytest.raises(exc) as info:
        swarmc.ensemble(tiny(), progress=False, **kwargs)
    assert str(info.value) == text


def test_numpy_integers_work_as_ints():
    e = swarmc.ensemble(tiny(), samples=np.int64(3), seed=np.uint32(5), threads=np.int64(2), progress=False)
    assert (e.samples, e.seed) == (3, 5)
    again = swarmc.ensemble(tiny(), samples=3, seed=5, threads=2, progress=False)
    assert e.fuel.tolist() == again.fuel.tolist()  # the same samples, bit for bit
    r = swarmc.simulate(tiny(), outputs=np.int32(4), max_steps=np.int64(10**6), rtol=np.float32(1e-6))
    assert r.t.shape == (4,)
