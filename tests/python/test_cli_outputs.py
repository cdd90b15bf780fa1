"""Every output of a command is independent: all of them
are checked before any work (given empty, a directory, not writable, or the
same file as another -> exit 2 and one line), and after the work one that
cannot be written is reported (exit 1) while the others are still written.
The outputs are read from each command's --help (their values show as PATH)."""

import itertools
import json
import os
import re
import subprocess
import time

import pytest

import swarmc


def run(*args, timeout=120):
    return subprocess.run(["swarmc_cli", *map(str, args)], capture_output=True, text=True, timeout=timeout)


def commands() -> list[str]:
    return re.findall(r"^  (\w+)\s", run("--help").stdout.split("Subcommands:")[1], re.M)


def outputs(command: str) -> list[str]:
    return re.findall(r"^\s+(--[\w-]+)(?:,--[\w-]+)* PATH\b", run(command, "--help").stdout, re.M)


OUTPUTS = [(c, f) for c in commands() for f in outputs(c)]
PAIRS = [(c, a, b) for c in commands() for a, b in itertools.combinations(outputs(c), 2)]
# Flags an output needs beside it; a required output (expand's --out) is given where not driven.
NEEDS = {("ensemble", "--out"): ["--export-sample", "0"]}
REQUIRED = {"expand": "--out"}


def scenario_file(tmp_path, **optimizer):
    sc = swarmc.Scenario.paper().replace(
        swarm={"count": 4}, simulation={"t_final": 2.0, "outputs": 3},
        uncertainty={"samples": 3, "launch_position": 0.01},
        optimizer={"method": "ga", "max_evaluations": 8, "population": 4, **optimizer})
    path = tmp_path / "in" / "tiny.toml"
    path.parent.mkdir(exist_ok=True)
    sc.save(path)
    return path


def command_line(tmp_path, command, given: dict) -> list:
    args = [command, scenario_file(tmp_path)]
    required = REQUIRED.get(command)
    if required and required not in given:
        args += [required, tmp_path / "in" / "required.out"]
    for flag, path in given.items():
        args += [flag, path, *NEEDS.get((command, flag), [])]
    return args


def test_the_help_lists_every_output():
    assert set(OUTPUTS) >= {("simulate", "--csv"), ("optimize", "--json"), ("optimize", "--csv"),
                            ("optimize", "--save-scenario"), ("optimize", "--checkpoint"), ("ensemble", "--json"),
                            ("ensemble", "--out"), ("expand", "--out"), ("gradient", "--json")}


@pytest.mark.parametrize("command,flag", OUTPUTS, ids=[f"{c}{f}" for c, f in OUTPUTS])
@pytest.mark.parametrize("bad,why", [("", "an empty path"), ("{tmp}", "is a directory"),
                                     ("/proc/version", "cannot create a file in /proc"),
                                     ("{tmp}/missing/x", "no such directory")])
def test_an_output_that_cannot_be_written_is_refused_before_any_work(tmp_path, command, flag, bad, why):
    out = tmp_path / "out"
    out.mkdir()
    path = bad.format(tmp=out)
    start = time.perf_counter()
    p = run(*command_line(tmp_path, command, {flag: path}))
    assert p.returncode == 2 and p.stderr.startswith(f"swarmc_cli: error: {flag} = {path}: {why}"), p.stderr
    assert p.stderr.count("\n") == 1
    assert p.stdout == "" and os.listdir(out) == []  # refused before any work: nothing printed or written
    assert time.perf_counter() - start < 5


@pytest.mark.parametrize("command,first,second", PAIRS, ids=[f"{c}{a}{b}" for c, a, b in PAIRS])
def test_two_outputs_into_one_file_are_refused(tmp_path, command, first, second):
    same = tmp_path / "same.out"
    # The same file spelled two ways.
    p = run(*command_line(tmp_path, command, {first: same, second: tmp_path / "in" / ".." / "same.out"}))
    assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr
    assert f"{second} = {tmp_path}/in/../same.out: the same file as {first} = {same}" in p.stderr
    assert not same.exists()


def test_two_outputs_may_share_a_stream(tmp_path):
    """/dev/null (or a pipe) is streamed to, not overwritten: two outputs may share it."""
    p = run(*command_line(tmp_path, "optimize", {"--json": "/dev/null", "--csv": "/dev/null"}), "--quiet")
    assert p.returncode == 0, p.stderr


def test_one_failed_output_keeps_the_others(tmp_path):
    good, scenario = tmp_path / "good.json", tmp_path / "optimum.toml"
    p = run(*command_line(tmp_path, "optimize", {"--json": good, "--csv": "/dev/full", "--save-scenario": scenario}),
            "--quiet")
    assert p.returncode == 1
    assert p.stderr.count("\n") == 1 and "/dev/full" in p.stderr, p.stderr
    result = json.loads(good.read_text())
    assert result["nfev"] <= 8 and result["fun"] > 0
    assert swarmc.Scenario.load(scenario).parameter("C_h") == result["x"]["C_h"]  # the optimum, as written


@pytest.mark.parametrize("command,flag", [("simulate", "--csv"), ("ensemble", "--json"), ("gradient", "--json"),
                                          ("expand", "--out")])
def test_a_failed_write_after_the_work_is_reported(tmp_path, command, flag):
    p = run(*command_line(tmp_path, command, {flag: "/dev/full"}))
    assert p.returncode == 1 and p.stderr.count("\n") == 1 and "/dev/full" in p.stderr, p.stderr
    if command != "expand":
        assert p.stdout  # the summary is still printed


def test_export_sample_writes_no_ensemble(tmp_path):
    p = run(*command_line(tmp_path, "ensemble", {"--json": tmp_path / "e.json", "--out": tmp_path / "s.toml"}))
    assert p.returncode == 2 and "--json" in p.stderr and "--export-sample writes no ensemble" in p.stderr
    assert sorted(os.listdir(tmp_path)) == ["in"]
