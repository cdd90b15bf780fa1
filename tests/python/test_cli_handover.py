"""swarmc_cli's hand-over (cpp/cli/handover.hpp): the same command run locally
and with --scheduler on a real Dask LocalCluster (conftest's, worker
processes) prints the same lines and writes the same files, and fails the
same way. What legitimately differs: wall times (the lines' "N.NN s", the
JSON's seconds and validation seconds, the history's seconds)."""

import concurrent.futures
import json
import os
import re
import subprocess
import sys
import time

import pytest

import swarmc
from swarmc import executors

pytest.importorskip("distributed")

# The venv's swarmc_cli, built with the interpreter running the tests (its hand-over runs that one).
_HERE = os.path.join(os.path.dirname(sys.executable), "swarmc_cli")
CLI = _HERE if os.path.exists(_HERE) else "swarmc_cli"
PAPER = os.path.join(os.path.dirname(swarmc.__file__), "scenarios", "paper.toml")
OPTIMIZE = [CLI, "optimize", PAPER, "--method", "ga", "--seed", "3", "--max-evaluations", "48", "--threads", "1"]
NOWHERE = ["--scheduler", "tcp://127.0.0.1:1"]  # never reached: the input is refused first


def cli(args, timeout=180):
    return subprocess.run(list(map(str, args)), capture_output=True, text=True, timeout=timeout)


def lines(text):
    """The lines, wall times ("0.12 s") masked."""
    return [re.sub(r"\d+\.\d+ s\b", "T s", line) for line in text.splitlines()]


def without_seconds(value):
    """A JSON record with every wall time ("seconds", at any depth) taken out."""
    if isinstance(value, dict):
        return {k: without_seconds(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [without_seconds(v) for v in value]
    return value


def read_json(path):
    with open(path) as f:
        return json.load(f)


def test_optimize_prints_and_writes_the_local_command_s(client, tmp_path):
    runs = {}
    for where, extra in (("local", []), ("cluster", ["--scheduler", client.scheduler.address])):
        out = {key: tmp_path / f"{where}.{key}" for key in ("json", "csv", "toml")}
        run = cli(OPTIMIZE + ["--json", out["json"], "--csv", out["csv"], "--save-scenario", out["toml"], *extra])
        assert run.returncode == 0 and run.stderr == "", run.stderr
        runs[where] = (run.stdout, out)
    (here, a), (there, b) = runs["local"], runs["cluster"]
    assert lines(there) == lines(here) and "\ngen    2  sims    46  best " in here and "\ncraft  " in here
    assert without_seconds(read_json(b["json"])) == without_seconds(read_json(a["json"]))
    assert b["csv"].read_bytes() == a["csv"].read_bytes() and b["toml"].read_text() == a["toml"].read_text()


def test_ensemble_prints_and_writes_the_local_command_s(client, tmp_path):
    src = tmp_path / "dispersed.toml"
    swarmc.Scenario.paper().replace(uncertainty={"samples": 4, "seed": 4, "launch_position": 0.02}).save(src)
    common = [CLI, "ensemble", src, "--set", "potential.C_h=0.6", "--integrator", "bdf", "--rtol", "1e-7",
              "--threads", "1"]
    here = cli(common + ["--json", tmp_path / "here.json"])
    there = cli(common + ["--json", tmp_path / "there.json", "--scheduler", client.scheduler.address])
    assert here.returncode == 0 and there.returncode == 0 and there.stderr == "", there.stderr
    assert lines(there.stdout) == lines(here.stdout)
    a, b = read_json(tmp_path / "here.json"), read_json(tmp_path / "there.json")
    assert without_seconds(b) == without_seconds(a) and a["provenance"]["tolerances"]["rtol"] == 1e-7


@pytest.mark.parametrize("args", [
    OPTIMIZE + ["--population", "x"],
    OPTIMIZE + ["--threads", "0"],
    OPTIMIZE + ["--json", ""],
    OPTIMIZE + ["--set", "potential.C_h=abc"],
    OPTIMIZE + ["--bounds", "C_h=1"],
    [CLI, "ensemble", PAPER, "--samples", "3"],  # no [uncertainty]
    [CLI, "ensemble", PAPER, "--rtol", "2", "--set", "uncertainty.samples=2"],
])
def test_bad_input_is_refused_alike_before_the_hand_over(args):
    here, there = cli(args), cli(args + NOWHERE)
    assert here.returncode == there.returncode == 2
    assert there.stderr == here.stderr and here.stderr.startswith("swarmc_cli: error: ")
    assert here.stderr.count("\n") == 1 and there.stdout == ""


def test_a_failed_run_fails_alike(client):
    args = OPTIMIZE + ["--max-steps", "5"]  # the initial set runs out of steps
    here, there = cli(args), cli(args + ["--scheduler", client.scheduler.address])
    assert here.returncode == there.returncode == 1, there.stderr
    assert there.stderr == here.stderr and "the initial set: " in here.stderr and here.stderr.count("\n") == 1
    lost = cli(OPTIMIZE + NOWHERE, timeout=120)  # nothing listens there: the runner cannot connect
    assert lost.returncode == 1 and lost.stderr.startswith("swarmc_cli: error: --scheduler tcp://127.0.0.1:1: ")
    assert lost.stderr.count("\n") == 1


def test_a_checkpoint_resumes_across_the_hand_over(client, tmp_path):
    """A checkpoint written on the cluster resumes locally, and one written locally on the cluster:
    both say where they resumed from and report the uninterrupted run."""
    on_cluster = ["--scheduler", client.scheduler.address]
    made = {"cluster": cli(OPTIMIZE + ["--checkpoint", tmp_path / "a.ckpt", "--json", tmp_path / "a.json",
                                       *on_cluster]),
            "local": cli(OPTIMIZE + ["--checkpoint", tmp_path / "b.ckpt", "--json", tmp_path / "b.json"])}
    assert all(run.returncode == 0 for run in made.values()), made["cluster"].stderr
    resumed_here = cli(OPTIMIZE + ["--checkpoint", tmp_path / "a.ckpt", "--json", tmp_path / "a2.json"])
    resumed_there = cli(OPTIMIZE + ["--checkpoint", tmp_path / "b.ckpt", "--json", tmp_path / "b2.json", *on_cluster])
    assert resumed_here.returncode == 0 and resumed_there.returncode == 0, resumed_there.stderr
    for run, path in ((resumed_here, "a.ckpt"), (resumed_there, "b.ckpt")):
        assert f"\nresumed from {tmp_path / path} after generation 2 (46 simulations); the run had ended: " in run.stdout
    assert [line.replace("b.ckpt", "a.ckpt") for line in lines(resumed_there.stdout)] == lines(resumed_here.stdout)
    first = without_seconds(read_json(tmp_path / "a.json"))
    for name in ("b.json", "a2.json", "b2.json"):
        assert without_seconds(read_json(tmp_path / name)) == first, name


# --- --timeout SECONDS: Python's timeout= of the hand-over's run ----------------------------------

def install(hook, *args):
    """Run on the workers: executors.fault_hook set to hook(chunk, *args), or cleared."""
    from swarmc import executors
    executors.fault_hook = None if hook is None else (lambda chunk: hook(chunk, *args))


def stall_from(chunk, counter, flag, first):
    """Chunks from the `first`-th on (counted in the file `counter`, across workers) wait while
    `flag` exists, at most 30 s."""
    fd = os.open(counter, os.O_WRONLY | os.O_APPEND | os.O_CREAT)
    os.write(fd, b"x\n")
    os.close(fd)
    with open(counter) as f:
        index = len(f.readlines()) - 1
    deadline = time.monotonic() + 30
    while index >= first and os.path.exists(flag) and time.monotonic() < deadline:
        time.sleep(0.02)


def test_timeout_stops_a_stalled_run_as_python_s_timeout_does(client, tmp_path):
    """Generation 2's chunks (the 5th and later of eight candidates each) stall: Python's
    optimize(..., timeout=5) raises ChunkTimeout with the best so far, and swarmc_cli --scheduler
    --timeout 5 reports the same line (exit 1) and writes the same record."""
    # A flag file for each run: the first run's stalled chunks, left running on the workers when it
    # stops, end as soon as its flag is gone (one flag touched again would keep them stalled).
    flags = {run: tmp_path / f"{run}.stall" for run in ("python", "cli")}
    sc = swarmc.Scenario.load(PAPER)
    # 5 s: far above a chunk's time on a loaded 2-core machine, far below the stall's 30 s.
    try:
        client.run(install, stall_from, str(tmp_path / "python.count"), str(flags["python"]), 4)
        flags["python"].touch()
        with pytest.raises(executors.ChunkTimeout) as lost:
            swarmc.optimize(sc, "ga", seed=3, max_evaluations=64, threads=1, executor=client, timeout=5.0,
                            progress=False)
        flags["python"].unlink()
        swarmc._core.write_json(str(tmp_path / "python.json"), lost.value.result.to_dict())
        client.run(install, stall_from, str(tmp_path / "cli.count"), str(flags["cli"]), 4)
        flags["cli"].touch()
        run = cli([CLI, "optimize", PAPER, "--method", "ga", "--seed", "3", "--max-evaluations", "64",
                   "--threads", "1", "--scheduler", client.scheduler.address, "--timeout", "5",
                   "--json", tmp_path / "cli.json"])
    finally:
        for flag in flags.values():
            flag.unlink(missing_ok=True)
        client.run(install, None)
    assert "took longer than timeout = 5 s" in str(lost.value)
    assert run.returncode == 1 and run.stderr == f"swarmc_cli: error: {lost.value}\n", run.stderr
    python, there = read_json(tmp_path / "python.json"), read_json(tmp_path / "cli.json")
    assert python["ngen"] == 2 and python["message"].endswith("stopped after generation 1, generation 2 cut short")
    assert without_seconds(there) == without_seconds(python)


def test_timeout_within_its_limit_leaves_the_run_as_it_is(client, tmp_path):
    src = tmp_path / "dispersed.toml"
    swarmc.Scenario.paper().replace(uncertainty={"samples": 4, "seed": 4, "launch_position": 0.02}).save(src)
    common = [CLI, "ensemble", src, "--threads", "1", "--scheduler", client.scheduler.address]
    plain = cli(common + ["--json", tmp_path / "plain.json"])
    timed = cli(common + ["--json", tmp_path / "timed.json", "--timeout", "120"])
    assert plain.returncode == timed.returncode == 0 and timed.stderr == "", timed.stderr
    assert lines(timed.stdout) == lines(plain.stdout)
    assert without_seconds(read_json(tmp_path / "timed.json")) == without_seconds(read_json(tmp_path / "plain.json"))


@pytest.mark.parametrize("value, keyword", [("0", 0), ("-1", -1.0), ("nan", float("nan")), ("inf", float("inf")),
                                            ("5s", "5s"), ("", "")])
def test_a_bad_timeout_is_refused_before_any_work_as_python_refuses_it(value, keyword):
    run = cli(OPTIMIZE + NOWHERE + ["--timeout", value])
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr == f"swarmc_cli: error: --timeout = {value}: expected a positive number of seconds\n"
    with concurrent.futures.ThreadPoolExecutor(1) as pool, \
            pytest.raises(ValueError, match=r"timeout = .*: expected a positive number of seconds"):
        swarmc.optimize(swarmc.Scenario.paper(), executor=pool, timeout=keyword)


@pytest.mark.parametrize("command", [OPTIMIZE, [CLI, "ensemble", PAPER]])
def test_timeout_without_scheduler_is_refused_as_python_refuses_timeout_without_executor(command):
    run = cli(command + ["--timeout", "5"])
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr == ("swarmc_cli: error: --timeout = 5: only with --scheduler (a local run has no chunks "
                          "to wait for)\n")
    with pytest.raises(ValueError, match=r"timeout = 5: only with an executor"):
        swarmc.optimize(swarmc.Scenario.paper(), timeout=5)
