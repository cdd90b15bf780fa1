"""Progress where no terminal shows a bar: log lines at a steady cadence (swarmc.progress)."""

import logging
import subprocess
import sys

import pytest

import swarmc
from swarmc import progress


def lines(caplog):
    return [r.getMessage() for r in caplog.records if r.name == "swarmc"]


def test_a_line_each_twentieth_of_the_work_and_at_its_end(caplog, monkeypatch):
    monkeypatch.setattr(progress, "LOG_EVERY_SECONDS", 1e9)  # the fraction alone sets the cadence here
    caplog.set_level(logging.INFO, logger="swarmc")
    with progress.Progress(100, "work", "items", progress=False) as p:
        for k in range(1, 98):
            p.update(k, note="x")
    got = lines(caplog)
    assert got[0] == "work: 5 of 100 items (5%), note x"
    assert len(got) == 19 + 1  # at 5, 10, ..., 95, then the end (97) when it closes
    assert got[-1] == "work: 97 of 100 items (97%), note x"


def test_a_line_every_so_many_seconds_whatever_the_fraction(caplog, monkeypatch):
    monkeypatch.setattr(progress, "LOG_EVERY_SECONDS", 0.0)
    caplog.set_level(logging.INFO, logger="swarmc")
    p = progress.Progress(10**6, "slow", "items", progress=False)
    for k in (1, 2, 3):
        p.update(k)
    assert lines(caplog) == [f"slow: {k} of 1000000 items (0%)" for k in (1, 2, 3)]


def test_a_bar_logs_nothing(caplog, capsys):
    caplog.set_level(logging.INFO, logger="swarmc")
    with progress.Progress(3, "bar", "items", progress=True) as p:
        p.update(3)
    assert lines(caplog) == [] and "3/3" in capsys.readouterr().err
    with pytest.raises(TypeError, match="progress = 'yes'"):
        progress.Progress(3, "bar", "items", progress="yes")


def test_optimize_and_ensemble_log_without_a_bar(caplog):
    caplog.set_level(logging.INFO, logger="swarmc")
    swarmc.optimize(swarmc.Scenario.paper(), "ga", seed=1, max_evaluations=32, progress=False)
    sc = swarmc.Scenario.paper().replace(uncertainty={"samples": 20, "launch_position": 0.02})
    swarmc.ensemble(sc, threads=2, progress=False)
    got = lines(caplog)
    assert any(t.startswith("optimize ga: 16 of 32 simulations (50%), gen 0, best ") for t in got)
    assert got[-1] == "ensemble: 20 of 20 samples (100%)"


def test_a_job_writes_its_progress_to_a_log_file(tmp_path):
    # stderr a file, as `python -m swarmc.robust ... 2> log`: time-stamped lines appear in it.
    log = tmp_path / "log"
    with open(log, "w") as err:
        p = subprocess.run([sys.executable, "-m", "swarmc.robust", "--quick", "--variant", "paper",
                            "--out", str(tmp_path / "out")], stdout=subprocess.DEVNULL, stderr=err, timeout=600)
    assert p.returncode == 0, log.read_text()
    text = log.read_text()
    assert "optimize ga: " in text and " of " in text
