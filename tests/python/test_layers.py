"""The Python package's layers: import-linter's layers contract in
pyproject.toml holds over this tree's python/swarmc (no module imports upward
or across a layer, so there is no import cycle), and the check fails on an
upward import, so that it can catch one."""

import ast
import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PACKAGE = os.path.join(ROOT, "python", "swarmc")
CONFIG = os.path.join(ROOT, "pyproject.toml")

pytest.importorskip("importlinter")


def lint(source_root):
    """lint-imports on the swarmc found under source_root (its .py files; nothing is imported)."""
    env = dict(os.environ, PYTHONPATH=source_root)
    return subprocess.run([sys.executable, "-c", "from importlinter.cli import lint_imports_command as c; c()",
                           CONFIG, "--no-cache", "--no-logo"], capture_output=True, text=True, env=env,
                          cwd=source_root, timeout=120)


def test_the_layers_contract_holds():
    run = lint(os.path.join(ROOT, "python"))
    assert run.returncode == 0, run.stdout + run.stderr
    assert "swarmc's layers KEPT" in run.stdout


def test_an_upward_import_breaks_the_contract(tmp_path):
    shutil.copytree(PACKAGE, tmp_path / "swarmc", ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    scenario = tmp_path / "swarmc" / "scenario.py"
    scenario.write_text(scenario.read_text() + "\nfrom . import optimize  # upward: the scenario is below it\n")
    run = lint(str(tmp_path))
    assert run.returncode == 1, run.stdout
    assert "swarmc.scenario is not allowed to import swarmc.optimize" in run.stdout


def test_the_package_itself_is_imported_only_for_the_engine():
    """grimp cannot see the compiled _core, so `from . import _core` reads as an import of the
    package (ignored by the contract); any other name taken from the package itself would be
    an import of its __init__, which imports every layer: none may be."""
    modules = {name[:-3] for name in os.listdir(PACKAGE) if name.endswith(".py")} - {"__init__"}
    for module in sorted(modules):
        path = os.path.join(PACKAGE, module + ".py")
        with open(path, encoding="utf-8") as f:
            tree = ast.parse(f.read(), path)
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):  # import swarmc[.x]: the package's __init__ first
                assert not any(a.name.split(".")[0] == "swarmc" for a in node.names), (module, node.lineno)
            elif isinstance(node, ast.ImportFrom) and (node.level == 1 or node.module == "swarmc"):
                if node.level == 1 and node.module:
                    continue  # from .x import y: an import of module x, which the contract sees
                names = {a.name for a in node.names}
                assert names <= modules | {"_core"}, (module, node.lineno, names - modules)
