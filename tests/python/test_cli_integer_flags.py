"""Every integer flag of the command line is read by one checked parser
a value out of range, or no integer at all, ends the
command with exit 2 and one line naming the flag and the value as typed,
where CLI11's own conversion clamped it to 2^63 - 1 and ran. The flags are
read from each command's --help (the parser shows its values as INT)."""

import json
import re
import subprocess

import pytest

import swarmc


def run(*args, timeout=120):
    return subprocess.run(["swarmc_cli", *map(str, args)], capture_output=True, text=True, timeout=timeout)


def commands() -> list[str]:
    text = run("--help").stdout
    return re.findall(r"^  (\w+)\s", text.split("Subcommands:")[1], re.M)


def flags(command: str, kind: str) -> list[str]:
    """The flags whose value the command's help shows as `kind` (the first name of each)."""
    return re.findall(rf"^\s+(--[\w-]+)(?:,--[\w-]+)* {kind}\b", run(command, "--help").stdout, re.M)


INTEGER_FLAGS = [(c, f) for c in commands() for f in flags(c, "INT")]
# What a command needs besides FILE and the flag to get as far as reading it.
EXTRA = {"expand": ["--out", "{tmp}/expanded.toml"]}


def tiny(tmp_path, samples=4):
    sc = swarmc.Scenario.paper().replace(swarm={"count": 3}, simulation={"t_final": 1.0, "outputs": 3},
                                         uncertainty={"samples": samples, "launch_position": 0.01},
                                         optimizer={"max_evaluations": 8, "population": 4})
    path = tmp_path / "tiny.toml"
    sc.save(path)
    return path


def test_the_help_lists_the_integer_flags():
    found = set(INTEGER_FLAGS)
    for expected in [("simulate", "--outputs"), ("simulate", "--max-steps"), ("ensemble", "--seed"),
                     ("ensemble", "--samples"), ("ensemble", "--export-sample"), ("ensemble", "--threads"),
                     ("optimize", "--threads"), ("optimize", "--seed"), ("optimize", "--population"),
                     ("optimize", "--max-generations"), ("gradient", "--max-steps")]:
        assert expected in found
    assert len(INTEGER_FLAGS) >= 20


@pytest.mark.parametrize("command,flag", INTEGER_FLAGS, ids=[f"{c}{f}" for c, f in INTEGER_FLAGS])
@pytest.mark.parametrize("value", ["99999999999999999999", "18446744073709551615", "9223372036854775808",
                                   "-9223372036854775809", "1.5", "0x10", "", "12abc"])
def test_an_integer_flag_refuses_what_it_cannot_hold(tmp_path, command, flag, value):
    extra = [a.format(tmp=tmp_path) for a in EXTRA.get(command, [])]
    p = run(command, tiny(tmp_path), *extra, flag, value)
    assert p.returncode == 2, p.stdout
    assert p.stderr.count("\n") == 1 and f"error: {flag} = {value}: " in p.stderr, p.stderr
    assert ("expected an integer" in p.stderr) == (value in ("1.5", "0x10", "", "12abc"))


def test_the_largest_seed_is_kept_exactly(tmp_path):
    out = tmp_path / "e.json"
    p = run("ensemble", tiny(tmp_path, samples=2), "--seed", 2**63 - 1, "--json", out)
    assert p.returncode == 0, p.stderr
    assert json.loads(out.read_text())["seed"] == 2**63 - 1
    p = run("ensemble", tiny(tmp_path), "--seed", 2**63)
    assert p.stderr == "swarmc_cli: error: --seed = 9223372036854775808: out of range (beyond 64-bit integers)\n"
    assert p.returncode == 2
    # Within 64 bits, the scenario's own check, as Python's and the cluster runner's.
    p = run("ensemble", tiny(tmp_path), "--seed", -1)
    assert p.returncode == 2 and p.stderr == "swarmc_cli: error: uncertainty.seed = -1: must be at least 0\n"


def test_export_sample_is_a_sample_of_the_ensemble(tmp_path):
    """Samples 0..S-1, as Python's EnsembleResult.scenario(s) takes them."""
    out = tmp_path / "s.toml"
    p = run("ensemble", tiny(tmp_path), "--export-sample", 4, "--out", out)
    assert p.returncode == 2 and "--export-sample = 4: must be in [0, 3]" in p.stderr and not out.exists()
    p = run("ensemble", tiny(tmp_path), "--export-sample", 3, "--out", out)
    assert p.returncode == 0, p.stderr
    e = swarmc.ensemble(swarmc.Scenario.load(tiny(tmp_path)), progress=False)
    assert swarmc.Scenario.load(out).to_toml() == e.scenario(3).to_toml()


def test_the_message_names_the_value_as_typed(tmp_path):
    p = run("simulate", tiny(tmp_path), "--outputs", "99999999999999999999")
    assert p.returncode == 2 and "9223372036854775807" not in p.stderr
    assert p.stderr == "swarmc_cli: error: --outputs = 99999999999999999999: out of range (beyond 64-bit integers)\n"
