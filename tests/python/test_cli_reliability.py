"""The command line refuses bad output paths and thread counts before any
work, writes files whole, and stops cleanly on Ctrl-C."""

import json
import os
import signal
import subprocess
import time

import pytest

import swarmc

PAPER = "scenarios/paper.toml"


def run(*args, timeout=60):
    return subprocess.run(["swarmc_cli", *args], capture_output=True, text=True, timeout=timeout)


def test_output_path_checked_before_any_work(tmp_path):
    start = time.perf_counter()
    p = run("optimize", PAPER, "--json", str(tmp_path))
    assert p.returncode == 2 and f"--json = {tmp_path}: is a directory" in p.stderr
    p = run("simulate", PAPER, "--csv", str(tmp_path / "missing" / "out.csv"))
    assert p.returncode == 2 and "no such directory" in p.stderr and p.stderr.count("\n") == 1
    assert time.perf_counter() - start < 5  # refused, not run (an optimisation takes far longer)


@pytest.mark.parametrize("threads", ["100000", "-1", "1025"])
def test_thread_count_is_bounded(threads):
    p = run("optimize", PAPER, "--threads", threads, "--max-evaluations", "5")
    assert p.returncode == 2 and f"--threads = {threads}: must be in [1, 1024]" in p.stderr


@pytest.mark.parametrize("threads,exc,text", [
    (10**6, ValueError, "threads = 1000000: must be in [1, 1024]"),
    (2**80, ValueError, "must be in [1, 1024]"),
    (0, ValueError, "threads = 0"),
    ("2", TypeError, "threads = '2': expected an int"),
    (True, TypeError, "expected an int"),
])
def test_python_thread_count_is_bounded(threads, exc, text):
    opt = swarmc.Optimizer(swarmc.Scenario.paper(), "ga")
    with pytest.raises(exc, match=None) as info:
        opt.evaluate(opt.ask(), threads=threads)
    assert text in str(info.value)


def test_files_are_written_whole_without_clobbering_a_users_tmp(tmp_path):
    sc = swarmc.Scenario.paper().replace(simulation={"t_final": 2.0, "outputs": 3})
    path = tmp_path / "s.toml"
    sc.save(path)
    mine = tmp_path / "out.csv.tmp"
    mine.write_text("the user's own file")
    link = tmp_path / "link.csv"
    os.symlink(tmp_path / "out.csv", link)
    p = run("simulate", str(path), "--csv", str(link))
    assert p.returncode == 0, p.stderr
    assert mine.read_text() == "the user's own file"
    assert link.is_symlink() and (tmp_path / "out.csv").read_text().startswith("t,craft,x,y,z")
    assert sorted(os.listdir(tmp_path)) == ["link.csv", "out.csv", "out.csv.tmp", "s.toml"]


def test_csv_streams_to_a_non_regular_file(tmp_path):
    sc = swarmc.Scenario.paper().replace(simulation={"t_final": 2.0, "outputs": 3})
    path = tmp_path / "s.toml"
    sc.save(path)
    p = run("simulate", str(path), "--summary-json", "--csv", "/dev/stdout")
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0] == "t,craft,x,y,z,vx,vy,vz,fuel,delta_v" and len(lines) == 1 + 3 * 20 + 1
    assert json.loads(lines[-1])["total_fuel"] > 0


def test_ctrl_c_stops_an_optimisation_with_the_best_so_far(tmp_path):
    out = tmp_path / "r.json"
    proc = subprocess.Popen(["swarmc_cli", "optimize", PAPER, "--json", str(out), "--threads", "1"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Wait for the first generations, then interrupt.
    seen = ""
    while seen.count("\ngen ") < 2:
        seen += proc.stdout.readline()
        assert proc.poll() is None, proc.stderr.read()
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    r = json.loads(out.read_text())
    assert r["message"].startswith("interrupted after generation") and r["nfev"] >= 2 and r["fun"] > 0
    assert [f for f in os.listdir(tmp_path)] == ["r.json"]


def test_ctrl_c_stops_a_long_simulation_without_output(tmp_path):
    sc = swarmc.Scenario.paper().replace(potential={"C_h": 1e6}, simulation={"t_final": 600.0, "outputs": 3})
    path = tmp_path / "stiff.toml"
    sc.save(path)
    csv = tmp_path / "out.csv"
    proc = subprocess.Popen(["swarmc_cli", "simulate", str(path), "--csv", str(csv)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    assert proc.poll() is None  # still integrating
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=30)
    assert proc.returncode == 130 and stderr.strip() == "swarmc_cli: error: interrupted"
    assert time.perf_counter() - sent < 2.0
    assert os.listdir(tmp_path) == ["stiff.toml"]
