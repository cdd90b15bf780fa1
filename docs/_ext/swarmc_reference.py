"""The reference pages, written at build time from the engine's own tables.

Every page under ``reference/generated/`` is produced here from what the
installed swarmc reports about itself (``swarmc._core``'s tables and
``swarmc_cli``'s own help), never typed by hand; the directory is not
committed. ``tests/python/test_docs.py`` builds the site and checks that every
key, flag, method, option, keyword, observable and limit of the tables is on
its page.

The functions ``*_page()`` return a page's Markdown; ``write_pages(outdir)``
writes them all; the Sphinx hook calls it before the sources are read.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import sys
import tomllib

GENERATED = os.path.join("reference", "generated")


# --- helpers ------------------------------------------------------------------


def _cell(text) -> str:
    """A Markdown table cell: pipes escaped, on one line."""
    s = "" if text is None else str(text)
    return s.replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ").strip()


def _code(text) -> str:
    s = _cell(text)
    return f"`{s}`" if s else ""


def _table(header: list[str], rows: list[list]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for r in rows:
        out.append("| " + " | ".join(_cell(c) if not str(c).startswith("`") else str(c) for c in r) + " |")
    return "\n".join(out) + "\n"


def _number(x) -> str:
    if isinstance(x, bool):
        return str(x).lower()
    if isinstance(x, int):
        return f"{x:,}"
    if isinstance(x, float):
        if math.isinf(x):
            return "none"
        if x == int(x) and abs(x) < 1e6:
            return f"{int(x):,}"
        if x == int(x) and abs(x) < 1e12 and not re.fullmatch(r"1e\+\d+", f"{x:g}"):
            return f"{int(x):,}"  # a byte count, whole
        return f"{x:g}"
    return str(x)


def _written_value(written: str, name: str, shape: str) -> str:
    """The default as the key's writer writes it: `name = value` -> value; a table's entries joined."""
    text = written.strip()
    if not text:
        return ""
    if shape == "value":
        prefix = f"{name} = "
        line = text.splitlines()[0]
        return line[len(prefix):] if line.startswith(prefix) else line
    entries = [ln for ln in text.splitlines() if " = " in ln]
    return "; ".join(entries)


def _core():
    from swarmc import _core

    return _core


# --- scenario keys ------------------------------------------------------------


def key_default(row: dict) -> str:
    """A key's default for the reference: the writer's text, the table's `default`, or what a missing key means."""
    if row["presence"] == "required":
        return "required"
    if row.get("default") is not None:
        return row["default"]
    value = _written_value(row["written"], row["name"], row["shape"])
    if value:
        return value
    return {"optional": "unset", "required": "required"}.get(row["presence"], "none")


def _key_rows(rows: list[dict], prefix: str = "") -> list[list]:
    out = []
    for r in rows:
        refused = ", ".join(r["invalid_examples"])
        out.append([_code(prefix + r["path"]), r["type"], _code(key_default(r)), _code(r["example"]),
                    refused and f"`{_cell(refused)}`", r["help"]])
    return out


HEADER = ["key", "type", "default", "example", "refused (examples)", "meaning"]


def scenario_keys_page() -> str:
    core = _core()
    rows = core.scenario_key_table()
    sections: dict[str, list[dict]] = {}
    for r in rows:
        top = r["path"].split(".")[0] if "." in r["path"] else r["path"]
        sections.setdefault(top, []).append(r)
    parts = [
        "(reference-scenario-keys)=\n# Scenario keys\n\n",
        "Every key of a scenario file, from the engine's key table (`scenario_keys()` in "
        "`cpp/src/scenario/scenario_keys.cpp`): its reader, writer and checks are the same entry, so "
        "the file, `Scenario.from_dict`, `--set` and these pages cannot disagree. The default is what "
        "the key's writer writes for a scenario of the defaults (the paper scenario's values, "
        "{ref}`model-paper-scenario`); *unset* keys take the optimiser method's own default "
        "({ref}`reference-optimizers`). The refused values are the ones the key-table tests feed the "
        "reader; the magnitudes are bounded by {ref}`reference-limits`.\n\n",
    ]
    for top, keys in sections.items():
        parts.append(f"(reference-keys-{top.replace('_', '-')})=\n## `[{top}]`\n\n")
        parts.append(_table(HEADER, _key_rows(keys)))
        if top == "obstacles":
            parts.append("\nThe keys of one `[[obstacles]]` table:\n\n")
            parts.append(_table(HEADER, _key_rows(core.obstacle_key_table(), "obstacles.")))
        if top == "obstacle_fields":
            parts.append("\nThe keys of one `[[obstacle_fields]]` table:\n\n")
            parts.append(_table(HEADER, _key_rows(core.obstacle_field_key_table(), "obstacle_fields.")))
        parts.append("\n")
    return "".join(parts)


# --- parameters ---------------------------------------------------------------


def parameters_page() -> str:
    core = _core()
    rows = []
    for p in core.parameter_table():
        domain = {"any": "finite", "positive": "positive", "non-negative": "non-negative"}[p["sign"]]
        if math.isfinite(p["most"]):
            domain += f", magnitude at most {_number(p['most'])}"
        if p["least"] > 0:
            domain += f", at least {_number(p['least'])}"
        bound = "" if p["default_bound"] is None else f"[{_number(p['default_bound'][0])}, {_number(p['default_bound'][1])}]"
        rows.append([_code(p["name"]), _code(p["key"]), _number(p["default"]), domain, bound, p["meaning"]])
    return ("(reference-parameters)=\n# Potential parameters\n\n"
            "The parameters a scenario, `params=`, `optimizer.bounds` and `wrt=` name, from the engine's "
            "parameter list (`cpp/include/swarmc/model/parameter_list.hpp`), in its canonical order "
            "(`swarmc.parameter_names()`). A parameter with a default bound is free in an optimisation "
            "unless `optimizer.bounds` says otherwise.\n\n"
            + _table(["name", "scenario key", "default", "domain", "default bound", "meaning"], rows))


# --- optimisers ---------------------------------------------------------------


def optimizers_page() -> str:
    core = _core()
    methods = core.optimizer_method_table()
    options = core.optimizer_option_table()
    parts = ["(reference-optimizers)=\n# Optimiser methods and options\n\n",
             "From the engine's method and option tables (`cpp/src/scenario/optimizer_methods.cpp`), which "
             "validation, the defaults, `swarmc_cli optimize`'s flags and `swarmc.METHODS` read. The first "
             "method is the default. A default `1/n` is divided by the number of free parameters; `none` "
             "leaves the option off unless it is set. Options a method does not read are ignored.\n\n",
             "## Methods\n\n"]
    parts.append(_table(["method", "summary"], [[_code(m["name"]), m["summary"]] for m in methods]))
    parts.append("\n## Options\n\n")
    rows = []
    for o in options:
        lo, hi = o["lower"], o["upper"]
        rng = f"[{_number(lo) if math.isfinite(lo) else '-inf'}, {_number(hi) if math.isfinite(hi) else 'inf'}]"
        flag = "--" + o["key"].replace("_", "-")
        rows.append([_code("optimizer." + o["key"]), _code(flag), o["type"], rng, o["help"]])
    parts.append(_table(["key", "flag", "type", "range", "meaning"], rows))
    parts.append("\n## Defaults by method\n\n")
    keys = [o["key"] for o in options]
    header = ["option"] + [f"`{m['name']}`" for m in methods]
    grid = []
    for k in keys:
        row = [_code(k)]
        for m in methods:
            d = dict(m["options"])
            row.append(_cell(d[k]) if k in d else "(not read)")
        grid.append(row)
    parts.append(_table(header, grid))
    return "".join(parts)


# --- solver keywords ----------------------------------------------------------


def solver_page() -> str:
    core = _core()
    choices = core.SOLVER_CHOICES
    rows = []
    for name, kind, default in core.SOLVER_KEYWORDS:
        values = ", ".join(f'"{c}"' for c in choices[name]) if name in choices else ""
        flag = "--" + name.replace("_", "-")
        rows.append([_code(name), _code(flag), kind, _code(repr(default)), values and f"`{_cell(values)}`"])
    return ("(reference-solver)=\n# Solver keywords\n\n"
            "The keywords `simulate()`, `simulate_many()`, `sweep()`, `ensemble()`, `sensitivity()` and "
            "`optimize()` share (their table is `swarmc._core.SOLVER_KEYWORDS`, declared once in "
            "`cpp/python/convert.cpp`; the command line's flags of the same names follow it). `None` takes "
            "the scenario's value or the engine's choice; a choice keyword takes one of its names.\n\n"
            + _table(["keyword", "flag", "kind", "default", "choices"], rows))


# --- results ------------------------------------------------------------------


def _summary_fields() -> dict:
    import swarmc

    sc = swarmc.Scenario.paper().replace(swarm={"count": 2}, simulation={"t_final": 1.0, "outputs": 2})
    return swarmc.simulate(sc).summary()


def results_page() -> str:
    from swarmc.simulation import OBSERVABLES

    rows = []
    for o in OBSERVABLES:
        bound = o["bound_key"]
        sense = "at most" if o["larger_is_worse"] else "at least"
        rows.append([_code(o["name"]), o["unit"] or "count", o["description"],
                     _code("constraints." + bound) if bound else "", f"{sense} the bound" if bound else "",
                     "yes" if o["differentiable"] else "no"])
    summary = _summary_fields()
    units = {o["name"]: o["unit"] for o in OBSERVABLES}
    srows = [[_code(k), units.get(k, ""), type(v).__name__] for k, v in summary.items()]
    return ("(reference-results)=\n# Result fields and observables\n\n"
            "The observables, from the engine's observable table (`observable_table()`, "
            "`cpp/src/simulate/observables.cpp`; in Python `swarmc.simulation.OBSERVABLES`). Each is a "
            "`SimulationResult` attribute, an ensemble column, a sweep column and a key of the summary; "
            "one with a `[constraints]` key adds a violation term ({ref}`model-violation`).\n\n"
            + _table(["observable", "unit", "what it measures", "constraint", "holds when", "gradient"], rows)
            + "\n## The summary\n\n"
            "The fields of `SimulationResult.summary()` and `swarmc_cli simulate --summary-json`, in their "
            "order, as a run of the engine reports them while this page is built (the observables' units "
            "from the table above; the fuel is in J under the `work` metric and kg m/s under `delta_v`).\n\n"
            + _table(["field", "unit", "Python type"], srows))


# --- limits -------------------------------------------------------------------


def limits_page() -> str:
    core = _core()
    def value(l):
        v = _number(l["value"])
        if l["unit"] == "bytes" and l["value"] >= 2**20:
            v += f" ({l['value'] / 2**20:g} MiB)" if l["value"] < 2**30 else f" ({l['value'] / 2**30:g} GiB)"
        return v

    rows = [[_code(l["name"]), value(l), l["unit"], l["what"]] for l in core.LIMITS]
    return ("(reference-limits)=\n# Limits\n\n"
            "What the engine refuses, each limit a named constant checked at the boundary (Python raises "
            "`ValueError` or `TypeError`, the command line exits with code 2 and one line on stderr, both with "
            "the same message naming the key and the value). From `swarmc._core.LIMITS`.\n\n"
            + _table(["constant", "value", "unit", "what it bounds"], rows))


# --- the command line ---------------------------------------------------------


def _cli() -> str:
    exe = shutil.which("swarmc_cli", path=os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", ""))
    if exe is None:
        raise RuntimeError("swarmc_cli is not on PATH: the CLI reference is generated from its help")
    return exe


def _help(*args: str) -> str:
    return subprocess.run([_cli(), *args, "--help"], capture_output=True, text=True, check=True, timeout=60).stdout


def parse_help(text: str) -> dict:
    """CLI11's help as {"summary", "usage", "sections": {name: [(names, value, description)]}}."""
    lines = text.splitlines()
    out = {"summary": lines[0].strip() if lines else "", "usage": "", "sections": {}}
    section = None
    for line in lines[1:]:
        if line.startswith("Usage:"):
            out["usage"] = line[len("Usage:"):].strip()
            continue
        if line and not line.startswith(" ") and line.endswith(":"):
            section = line[:-1]
            out["sections"][section] = []
            continue
        if section is None or not line.strip():
            continue
        entries = out["sections"][section]
        m = re.match(r"^  (\S.*?)(?:\s{2,}(\S.*))?$", line)
        if line.startswith(" " * 6) and entries:  # a description on its own line
            names, value, desc = entries[-1]
            entries[-1] = (names, value, (desc + " " + line.strip()).strip())
            continue
        if not m:
            continue
        head, desc = m.group(1), m.group(2) or ""
        parts = head.split(" ", 1)
        entries.append((parts[0].split(","), parts[1] if len(parts) > 1 else "", desc))
    return out


def cli_commands() -> dict:
    """{command: parsed help} for swarmc_cli's subcommands, in its order."""
    top = parse_help(_help())
    return {names[0]: parse_help(_help(names[0])) for names, _, _ in top["sections"].get("Subcommands", [])}


def cli_page() -> str:
    top = parse_help(_help())
    parts = ["(reference-cli)=\n# Command line\n\n",
             "`swarmc_cli`'s commands and flags, read from its own help while this page is built "
             "(the flags of the optimiser options come from the option table, the solver flags from the solver "
             "keywords: {ref}`reference-optimizers`, {ref}`reference-solver`). Bad input exits with code 2 "
             "and one line on stderr, a failed run with 1, Ctrl-C with 130.\n\n",
             f"```text\nswarmc_cli {top['usage'].split(' ', 1)[1] if ' ' in top['usage'] else ''}\n```\n\n"]
    parts.append(_table(["command", "what it does"],
                        [[_code(n[0]), d] for n, _, d in top["sections"].get("Subcommands", [])]))
    parts.append("\n")
    for name, h in cli_commands().items():
        parts.append(f"(reference-cli-{name})=\n## `swarmc_cli {name}`\n\n{h['summary']}\n\n")
        parts.append(f"```text\n{h['usage']}\n```\n\n")
        rows = []
        for section in ("Positionals", "Options"):
            for names, value, desc in h["sections"].get(section, []):
                rows.append([" ".join(f"`{n}`" for n in names), _code(value), desc])
        parts.append(_table(["flag", "value", "meaning"], rows) + "\n")
    return "".join(parts)


# --- the paper scenario and the violation (included by model.md) --------------


def paper_scenario_page() -> str:
    """The paper scenario's values as the engine builds them (included by model.md)."""
    import swarmc

    d = swarmc.Scenario.paper().to_dict()
    rows = []

    def walk(prefix, table):
        for k, v in table.items():
            if isinstance(v, dict):
                walk(f"{prefix}{k}.", v)
            elif k == "obstacles" or (isinstance(v, list) and v and isinstance(v[0], dict)):
                for i, o in enumerate(v):
                    rows.append([_code(f"{prefix}{k}[{i}]"), _code(", ".join(f"{a} = {b}" for a, b in o.items()))])
            else:
                rows.append([_code(prefix + k), _code(_toml_value(v))])

    walk("", d)
    return _table(["key", "value"], rows)


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, str):
        return f'"{v}"'
    return str(v)


def violation_page() -> str:
    """The violation's terms, one per constrained observable (included by model.md)."""
    from swarmc.simulation import OBSERVABLES

    rows = []
    for o in OBSERVABLES:
        if not o["bound_key"]:
            continue
        b = o["bound_key"]
        term = f"max(0, {o['name']} - {b})" if o["larger_is_worse"] else f"max(0, {b} - {o['name']})"
        rows.append([_code("constraints." + b), _code(o["name"]), _code(term), o["unit"] or "count"])
    return _table(["bound", "observable", "term", "unit"], rows)


PAGES = {
    "scenario-keys.md": scenario_keys_page,
    "parameters.md": parameters_page,
    "optimizers.md": optimizers_page,
    "solver.md": solver_page,
    "results.md": results_page,
    "limits.md": limits_page,
    "cli.md": cli_page,
    "paper-scenario.inc": paper_scenario_page,
    "violation.inc": violation_page,
}


def write_figures(outdir: str) -> list[str]:
    """The figures the chapters show, drawn by the engine and the plot module while the site builds."""
    import matplotlib

    matplotlib.use("Agg")
    import swarmc
    from swarmc import plot

    res = swarmc.simulate(swarmc.Scenario.paper(), outputs=241)
    figures = {"paper-trajectories.png": plot.trajectories(res), "paper-fuel.png": plot.fuel(res)}
    paths = []
    for name, fig in figures.items():
        path = os.path.join(outdir, name)
        fig.savefig(path, dpi=80)
        paths.append(path)
    return paths


def write_pages(outdir: str) -> list[str]:
    """Writes every page into outdir (only those whose text changed); returns their paths."""
    os.makedirs(outdir, exist_ok=True)
    paths = []
    for name, page in PAGES.items():
        path = os.path.join(outdir, name)
        text = page()
        old = open(path).read() if os.path.exists(path) else None
        if old != text:
            with open(path, "w") as f:
                f.write(text)
        paths.append(path)
    return paths


def _on_config_inited(app, config):
    write_pages(os.path.join(app.srcdir, GENERATED))
    write_figures(os.path.join(app.srcdir, GENERATED))


def setup(app):
    app.connect("config-inited", _on_config_inited)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
