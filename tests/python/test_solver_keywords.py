"""The solver options, described once: the CLI's flags (cpp/cli/common.cpp's
SolverFlags), the bindings' keywords (convert.cpp's table, _core.SOLVER_KEYWORDS)
are read from one place each (a --scheduler job carries the CLI's flags as the
keywords), so the commands, the bindings and the hand-written Python wrappers
agree with each other."""

import inspect
import json
import re
import subprocess

import pytest

import swarmc
from swarmc import _core, batch

TABLE = _core.SOLVER_KEYWORDS
NAMES = [name for name, _, _ in TABLE]
ALL_FLAGS = ["--" + name.replace("_", "-") for name in NAMES]
METHOD_FLAGS = [f for f in ALL_FLAGS if f not in ("--outputs", "--max-steps")]
SHORT = swarmc.Scenario.paper().replace(simulation={"t_final": 20.0})
DISPERSED = SHORT.replace(uncertainty={"samples": 3, "seed": 2, "launch_position": 0.02, "obstacle_position": 0.5})


def cli(*args, timeout=120):
    return subprocess.run(["swarmc_cli", *map(str, args)], capture_output=True, text=True, timeout=timeout)


def keyword_defaults(function):
    """A Python wrapper's solver keywords and their defaults, in its signature's order."""
    return [(p.name, p.default) for p in inspect.signature(function).parameters.values() if p.name in NAMES]


def test_the_table_is_the_wrappers_keywords_in_order_with_their_defaults():
    expected = [(name, default) for name, _, default in TABLE]
    assert keyword_defaults(swarmc.simulate) == expected
    assert keyword_defaults(swarmc.sensitivity) == expected
    assert list(batch._OPTIONS) == NAMES  # simulate_many's and sweep's **options
    assert NAMES[:3] == ["rtol", "atol", "outputs"] and len(set(NAMES)) == len(NAMES)


def test_the_bindings_show_every_keyword_and_default():
    shown = ", ".join(f"{name}: object = {default!r}" for name, _, default in TABLE)
    for function in (_core.simulate, _core.simulate_many, _core.sensitivity):
        assert shown in function.__doc__, function.__doc__
    without = ", ".join(f"{name}: object = {default!r}" for name, _, default in TABLE if name != "outputs")
    assert without in _core.ensemble.__doc__ and "outputs" not in _core.ensemble.__doc__


def test_positional_and_keyword_calls_are_the_same_run():
    sc = swarmc.Scenario.paper()._core
    by_position, _ = _core.simulate(sc, None, 1e-7, 1e-9, 5, "bdf", "auto", 100000)
    by_name, _ = _core.simulate(sc, rtol=1e-7, atol=1e-9, outputs=5, integrator="bdf", max_steps=100000)
    assert len(by_name.t) == 5 and by_name.summary()["stats"]["integrator"] == "bdf"
    assert by_position.positions.tobytes() == by_name.positions.tobytes()
    with pytest.raises(TypeError):
        _core.simulate(sc, None, *([None] * (len(NAMES) + 1)))  # one value too many


def test_a_dict_of_options_converts_through_the_same_table():
    sc = DISPERSED._core
    assert _core.ensemble_size(sc, None, None, None, {"integrator": "bdf", "rtol": 1e-7}) == 3
    for key in ("bogus", "outputs"):  # an ensemble keeps no trajectories
        with pytest.raises(TypeError, match=f"^unknown option {key}$"):
            _core.ensemble_size(sc, None, None, None, {key: 5})
    with pytest.raises(ValueError) as direct:
        swarmc.simulate(DISPERSED, integrator="rk4")
    with pytest.raises(ValueError) as through_dict:
        _core.ensemble_size(sc, None, None, None, {"integrator": "rk4"})
    assert str(through_dict.value) == str(direct.value) and str(direct.value).startswith('integrator = "rk4"')
    with pytest.raises(TypeError, match=r"^pair_tolerance = 'x': expected a number$"):
        _core.ensemble_size(sc, None, None, None, {"pair_tolerance": "x"})


def help_lines(command):
    """A command's flags and their help text, from swarmc_cli COMMAND --help."""
    p = cli(command, "--help")
    assert p.returncode == 0, p.stderr
    return dict(re.findall(r"^\s+(--[a-z-]+)(?:,[^ ]+)?(?: [A-Z:]+)?\s+(.*)$", p.stdout, re.M))


def test_every_command_declares_the_solver_flags_alike():
    flags = {c: help_lines(c) for c in ("simulate", "gradient", "ensemble", "optimize")}
    assert set(ALL_FLAGS) <= set(flags["simulate"]) and set(ALL_FLAGS) <= set(flags["gradient"])
    assert set(METHOD_FLAGS) | {"--max-steps"} <= set(flags["ensemble"]) and "--outputs" not in flags["ensemble"]
    assert {"--outputs", "--max-steps"} <= set(flags["optimize"]) and not set(METHOD_FLAGS) & set(flags["optimize"])
    for flag in ALL_FLAGS:  # one help text a flag, whichever command shows it
        texts = {flags[c][flag] for c in flags if flag in flags[c]}
        assert len(texts) == 1, (flag, texts)
    # The help each flag had before it had one home; the choices' names are the engine's.
    assert flags["simulate"]["--integrator"] == "auto, bdf or adams"
    assert flags["simulate"]["--linear-solver"] == "BDF's linear solver: auto, dense or spgmr"
    assert flags["simulate"]["--pair-search"] == "inter-craft pairs: auto, all-pairs or cells"
    assert flags["simulate"]["--obstacle-search"] == "obstacle terms: auto, all or cells"
    assert flags["simulate"]["--max-steps"] == "steps a simulation may take (default 1000000)"


def test_ensemble_runs_with_the_solver_flags(tmp_path):
    path, out = tmp_path / "dispersed.toml", tmp_path / "e.json"
    DISPERSED.save(path)
    p = cli("ensemble", path, "--integrator", "bdf", "--rtol", "1e-7", "--json", out, "--threads", "1")
    assert p.returncode == 0, p.stderr
    ran = swarmc.EnsembleResult.load(out)
    bdf = swarmc.ensemble(DISPERSED, threads=1, progress=False, integrator="bdf", rtol=1e-7)
    adams = swarmc.ensemble(DISPERSED, threads=1, progress=False, rtol=1e-7)
    assert ran.fuel.tobytes() == bdf.fuel.tobytes() and ran.fuel.tobytes() != adams.fuel.tobytes()
    with pytest.raises(ValueError) as info:
        swarmc.ensemble(DISPERSED, progress=False, pair_search="some")
    bad = cli("ensemble", path, "--pair-search", "some")
    assert bad.returncode == 2 and bad.stderr == f"swarmc_cli: error: {info.value}\n"


def test_gradient_runs_with_the_solver_flags(tmp_path):
    path, out = tmp_path / "short.toml", tmp_path / "g.json"
    sc = SHORT
    sc.save(path)
    p = cli("gradient", path, "--wrt", "C_h", "--integrator", "bdf", "--linear-solver", "spgmr", "--json", out)
    assert p.returncode == 0, p.stderr
    with open(out) as f:
        ran = json.load(f)
    g = swarmc.sensitivity(sc, wrt=["C_h"], integrator="bdf", linear_solver="spgmr")
    assert ran["simulation"]["stats"]["linear_solver"] == "spgmr"
    assert ran["gradient"]["C_h"] == g.gradient["C_h"] and ran["total_fuel"] == g.total_fuel
