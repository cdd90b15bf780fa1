"""The documentation site: it builds warning-free, its generated reference
agrees with the engine's tables, every model section has its anchor, and
every ``python`` snippet of docs/ and README.md runs on its own.

The build (``sphinx-build -W -b html docs OUT``) runs once per session; the
table tests read its HTML. A snippet runs in a fresh namespace in a temporary
directory, so it must make its own imports and files; a block preceded by a
line ``<!-- no-run: why -->`` is not run (the reason is required).
"""

from __future__ import annotations

import glob
import html
import json
import os
import re
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOCS = os.path.join(ROOT, "docs")
sys.path.insert(0, os.path.join(DOCS, "_ext"))  # swarmc_reference: the generator of the reference pages

import furo  # noqa: E402,F401  (the doc dependencies are in the test extra: a missing one fails, not skips)
import myst_parser  # noqa: E402,F401
import sphinx  # noqa: E402,F401

import swarmc  # noqa: E402
from swarmc import _core  # noqa: E402
from swarmc.simulation import OBSERVABLES  # noqa: E402


# --- the build ----------------------------------------------------------------


@pytest.fixture(scope="session")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs-html")
    doctrees = tmp_path_factory.mktemp("docs-doctrees")
    p = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
                        "-d", str(doctrees), DOCS, str(out)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, f"the docs build failed or warned:\n{p.stdout}\n{p.stderr}"
    return out


def _page(site, name: str) -> str:
    with open(os.path.join(site, name), encoding="utf-8") as f:
        return f.read()


def _literals(page: str) -> set[str]:
    """The texts of the page's inline code literals (``code``)."""
    out = set()
    for m in re.finditer(r'<code class="docutils literal notranslate">(.*?)</code>', page, re.S):
        out.add(html.unescape(re.sub(r"<[^>]+>", "", m.group(1))))
    return out


def _text(page: str) -> str:
    return html.unescape(re.sub(r"<[^>]+>", "", page))


def test_docs_build_warning_free(site):
    for page in ("index.html", "model.html", "install.html", "architecture.html", "benchmarks.html",
                 "changelog.html", "tutorials/paper.html", "tutorials/robust.html", "reference/api.html"):
        assert os.path.exists(os.path.join(site, page)), page


# --- the reference against the tables -----------------------------------------


def test_every_scenario_key_is_on_its_page(site):
    page = _literals(_page(site, "reference/generated/scenario-keys.html"))
    keys = [k["path"] for k in _core.scenario_key_table()]
    keys += ["obstacles." + k["path"] for k in _core.obstacle_key_table()]
    keys += ["obstacle_fields." + k["path"] for k in _core.obstacle_field_key_table()]
    assert len(keys) > 50
    missing = [k for k in keys if k not in page]
    assert not missing, f"scenario keys missing from the reference: {missing}"


def test_every_defaulted_key_shows_its_default():
    from swarmc_reference import key_default

    for row in _core.scenario_key_table():
        if row["presence"] == "defaulted" and row["shape"] == "value":
            assert key_default(row) != "none" or row["path"] == "swarm.positions", row["path"]
    for row in _core.obstacle_key_table() + _core.obstacle_field_key_table():
        assert (key_default(row) == "required") == (row["presence"] == "required"), row["path"]
    paper = swarmc.Scenario.paper().to_dict()
    for row in _core.scenario_key_table():
        section, *rest = row["path"].split(".")
        value = paper.get(section, {})
        for part in rest:
            value = value.get(part) if isinstance(value, dict) else None
        if isinstance(value, (int, float)) and not isinstance(value, bool) and row["shape"] == "value":
            assert float(key_default(row)) == value, row["path"]


def test_every_method_and_option_is_on_its_page(site):
    page = _literals(_page(site, "reference/generated/optimizers.html"))
    for m in _core.optimizer_method_table():
        assert m["name"] in page, m["name"]
        assert m["summary"] in _text(_page(site, "reference/generated/optimizers.html"))
    assert [m["name"] for m in _core.optimizer_method_table()] == list(swarmc.METHODS)
    for o in _core.optimizer_option_table():
        assert "optimizer." + o["key"] in page and "--" + o["key"].replace("_", "-") in page, o["key"]
    assert {o["key"] for o in _core.optimizer_option_table()} == {k for k, _ in _core.optimizer_options()}


def test_every_command_and_flag_is_on_its_page(site):
    from swarmc_reference import cli_commands

    page = _literals(_page(site, "reference/generated/cli.html"))
    commands = cli_commands()
    assert set(commands) >= {"simulate", "optimize", "ensemble", "expand", "gradient"}
    flags = {}
    for name, h in commands.items():
        assert name in page, name
        flags[name] = {n for names, _, _ in h["sections"].get("Options", []) for n in names}
        missing = [f for f in flags[name] if f not in page]
        assert not missing, f"swarmc_cli {name}: flags missing from the reference: {missing}"
    # The tables and the command line agree: an option flag per optimiser option, a flag per solver keyword.
    for o in _core.optimizer_option_table():
        assert "--" + o["key"].replace("_", "-") in flags["optimize"], o["key"]
    for name, _, _ in _core.SOLVER_KEYWORDS:
        assert "--" + name.replace("_", "-") in flags["simulate"], name


def test_every_solver_keyword_is_on_its_page(site):
    raw = _page(site, "reference/generated/solver.html")
    page = _literals(raw)
    for name, _, _ in _core.SOLVER_KEYWORDS:
        assert name in page, name
    for name, choices in _core.SOLVER_CHOICES.items():
        for c in choices:
            assert f'"{c}"' in _text(raw), (name, c)


def test_every_observable_and_summary_field_is_on_its_page(site):
    raw = _page(site, "reference/generated/results.html")
    page = _literals(raw)
    for o in OBSERVABLES:
        assert o["name"] in page and o["description"] in _text(raw), o["name"]
        if o["bound_key"]:
            assert "constraints." + o["bound_key"] in page
    sc = swarmc.Scenario.paper().replace(swarm={"count": 3}, simulation={"t_final": 1.0})
    for field in swarmc.simulate(sc).summary():
        assert field in page, field


def test_every_limit_and_parameter_is_on_its_page(site):
    from swarmc_reference import _number

    raw = _page(site, "reference/generated/limits.html")
    for limit in _core.LIMITS:
        assert limit["name"] in _literals(raw) and _number(limit["value"]) in _text(raw), limit["name"]
    assert {"kMaxCraft", "kMaxThreads", "kMaxCheckpointBytes"} <= {l["name"] for l in _core.LIMITS}
    assert dict((l["name"], l["value"]) for l in _core.LIMITS)["kMaxThreads"] == _core.MAX_THREADS
    page = _literals(_page(site, "reference/generated/parameters.html"))
    assert all(name in page for name in swarmc.parameter_names())


def test_model_sections_have_their_anchors(site):
    """One section per MODEL.md section number, in order, each with its anchor."""
    page = _page(site, "model.html")
    anchors = ["model-dynamics", "model-fuel", "model-observables", "model-paper-scenario", "model-optimisation",
               "model-scenario-file", "model-uncertainty", "model-obstacle-fields", "model-collisions",
               "model-sensitivities"]
    positions = []
    for number, anchor in enumerate(anchors, start=1):
        m = re.search(rf'<section id="{anchor}">\s*(?:<span id="[^"]*"></span>)*<h2>{number}\. ', page)
        assert m, f"section {number} has no anchor {anchor}"
        positions.append(m.start())
    assert positions == sorted(positions)
    for anchor in ("model-violation", "model-paper-ga", "model-ga", "model-hybrid", "model-seeds", "model-robust"):
        assert f'id="{anchor}"' in page, anchor


def test_the_uncertainty_example_runs_on_the_command_line(tmp_path):
    from importlib.resources import files

    path = str(files("swarmc") / "scenarios" / "paper_uncertainty.toml")
    p = subprocess.run(["swarmc_cli", "ensemble", path, "--samples", "4", "--json", str(tmp_path / "e.json")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    e = json.loads((tmp_path / "e.json").read_text())
    sc = swarmc.Scenario.load(path)
    assert e["samples"] == 4 and e["seed"] == sc.uncertainty["seed"] and len(e["fuel"]) == 4
    assert sc.uncertainty["launch_position"] > 0 and sc.optimizer["robust"]["samples"] > 0
    # Its rows are those of the Python ensemble of the same file.
    assert e["fuel"] == swarmc.ensemble(sc, samples=4, progress=False).fuel.tolist()


# --- every snippet runs --------------------------------------------------------

FENCE = re.compile(r"^(`{3,})(\S*)[^\n]*\n(.*?)^\1[ \t]*$", re.S | re.M)
NO_RUN = re.compile(r"<!--\s*no-run:\s*(\S.*?)\s*-->\s*$")


def _snippets():
    files = sorted(glob.glob(os.path.join(DOCS, "**", "*.md"), recursive=True)) + [os.path.join(ROOT, "README.md")]
    out = []
    for path in files:
        if os.sep + "generated" + os.sep in path or os.sep + "_build" + os.sep in path:
            continue
        text = open(path, encoding="utf-8").read()
        for m in FENCE.finditer(text):
            if m.group(2) != "python":
                continue
            line = text.count("\n", 0, m.start()) + 1
            before = text[:m.start()].rstrip("\n").rsplit("\n", 1)[-1]
            skip = NO_RUN.search(before)
            out.append(pytest.param(m.group(3), id=f"{os.path.relpath(path, ROOT)}:{line}",
                                    marks=[pytest.mark.skip(reason=f"no-run: {skip.group(1)}")] if skip else []))
    return out


SNIPPETS = _snippets()


def test_there_are_snippets():
    assert len(SNIPPETS) >= 20


@pytest.mark.parametrize("code", SNIPPETS)
def test_snippet_runs(code, tmp_path, monkeypatch):
    import matplotlib.pyplot as plt

    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__main__"}  # as a script runs
    try:
        exec(compile(code, "<snippet>", "exec"), namespace)
    finally:
        plt.close("all")
