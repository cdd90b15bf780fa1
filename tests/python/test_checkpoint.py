"""Checkpoints: a run stopped or killed at any moment
resumes from its last generation and ends with the uninterrupted run's result
and history, bit for bit (the wall times apart); a checkpoint made for another
run, or damaged, is refused with a message that says why."""

import json
import math
import os
import re
import signal
import subprocess
import time

import numpy as np
import pytest

import swarmc

PAPER = "scenarios/paper.toml"


def short_scenario(**optimizer):
    """The paper's setting over 20 s (as in test_optimize.py), with a small population."""
    return swarmc.Scenario.paper().replace(
        simulation={"t_final": 20.0, "rtol": 1e-6, "atol": 1e-8, "outputs": 21},
        constraints={"formation_tolerance": 5.0},
        optimizer={"population": 4, "max_evaluations": 28, **optimizer},
    )


def exact(record):
    """A record with every float as its hex (exact, NaN-safe) and the wall times dropped."""
    if isinstance(record, float):
        return "nan" if math.isnan(record) else record.hex()
    if isinstance(record, np.ndarray):
        return exact(record.tolist())
    if isinstance(record, dict):
        return {k: exact(v) for k, v in record.items() if k != "seconds"}
    if isinstance(record, (list, tuple)):
        return [exact(v) for v in record]
    return record


def ask_tell(opt, generations):
    """A few generations told analytic values (no simulation)."""
    for _ in range(generations):
        X = opt.ask()
        opt.tell(np.sum(X ** 2, axis=1), np.zeros(len(X)))


@pytest.mark.parametrize("method", swarmc.METHODS)
def test_a_stopped_run_resumes_to_the_uninterrupted_result(tmp_path, method):
    # C_h up to 1e4 with a small step budget: some simulations fail, so the
    # first failure's message must survive the checkpoint too.
    # hybrid's GA phase held at two generations (its share before the default became 0.1):
    # the stop after generation 1 then falls before the local phase has ended the run.
    phase = {"ga_fraction": 0.2} if method == "hybrid" else {}
    sc = short_scenario(bounds={"C_h": [0.1, 1e4], "r": [5.0, 15.0]}, **phase)
    kwargs = dict(seed=4, progress=False, max_steps=3000)
    whole = swarmc.optimize(sc, method, threads=2, **kwargs)
    path = tmp_path / "run.ckpt"
    stopped = swarmc.optimize(sc, method, checkpoint=path, callback=lambda r: r["generation"] < 1, threads=1,
                              **kwargs)
    assert stopped.message == "stopped by the caller after generation 1" and stopped.ngen == 2
    assert stopped.failure and whole.failure, "a failure before the stop, so that the checkpoint carries it"
    resumed = swarmc.optimize(sc, method, checkpoint=path, threads=1, **kwargs)
    assert exact(resumed.to_dict()) == exact(whole.to_dict())
    assert resumed.ngen > stopped.ngen and resumed.nfail == whole.nfail > 0
    # The restored generations keep their recorded wall times.
    assert [h["seconds"] for h in resumed.history[:2]] == [h["seconds"] for h in stopped.history]
    # A finished run's checkpoint gives the finished result at once.
    again = swarmc.optimize(sc, method, checkpoint=path, callback=lambda r: pytest.fail("no generation to run"),
                            **kwargs)
    assert exact(again.to_dict()) == exact(whole.to_dict())
    assert sorted(os.listdir(tmp_path)) == ["run.ckpt"]  # atomic writes leave no temporary


def test_the_cli_resumes_after_sigkill_to_the_uninterrupted_result(tmp_path):
    args = ["swarmc_cli", "optimize", PAPER, "--max-evaluations", "160", "--population", "8", "--quiet"]
    ckpt, killed_json, whole_json = tmp_path / "run.ckpt", tmp_path / "resumed.json", tmp_path / "whole.json"
    proc = subprocess.Popen(args + ["--threads", "1", "--checkpoint", str(ckpt), "--json", str(killed_json)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    generations = 0
    while proc.poll() is None and generations < 3:
        if ckpt.exists():
            generations = json.loads(ckpt.read_text())["generations"]  # renamed into place: always whole
        time.sleep(0.005)
    proc.kill()
    proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGKILL, "the run ended before it was killed: make it longer"
    assert not killed_json.exists()
    whole = subprocess.run(args + ["--threads", "2", "--json", str(whole_json)], capture_output=True, text=True,
                           timeout=120)
    assert whole.returncode == 0, whole.stderr
    resumed = subprocess.run(args + ["--threads", "1", "--checkpoint", str(ckpt), "--json", str(killed_json)],
                             capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    gen = json.loads(whole_json.read_text())
    assert f"resumed from {ckpt} after generation " in resumed.stdout
    resumed_after = int(resumed.stdout.split("after generation ")[1].split()[0])
    assert 2 <= resumed_after < gen["ngen"] - 1
    assert exact(json.loads(killed_json.read_text())) == exact(gen)
    # The same checkpoint for another seed: refused before any work, as bad input.
    other = subprocess.run(args + ["--seed", "2", "--checkpoint", str(ckpt)], capture_output=True, text=True,
                           timeout=60)
    assert other.returncode == 2
    assert other.stderr.strip() == f"swarmc_cli: error: checkpoint {ckpt}: made for seed 1, this run has seed 2"
    # A kill during a write may leave its temporary (run.ckpt.tmp.PID.N), never a damaged run.ckpt.
    left = [f for f in os.listdir(tmp_path) if not f.startswith("run.ckpt.tmp.")]
    assert sorted(left) == ["resumed.json", "run.ckpt", "whole.json"]


def test_ask_tell_save_and_resume_continue_the_same_run(tmp_path):
    sc = short_scenario(max_evaluations=80)
    reference = swarmc.Optimizer(sc, "ga", seed=5)
    ask_tell(reference, 3)
    path = tmp_path / "opt.ckpt"
    reference.save_checkpoint(path)
    resumed = swarmc.Optimizer.resume(path, sc, "ga", seed=5)
    assert resumed.generations == 3 and exact(resumed.history) == exact(reference.history)
    ask_tell(reference, 4)
    ask_tell(resumed, 4)
    assert exact(resumed.history) == exact(reference.history)
    assert resumed.best_x == reference.best_x and np.array_equal(resumed.ask(), reference.ask())
    with pytest.raises(ValueError, match=r"^checkpoint = .*missing\.ckpt: no such file$"):
        swarmc.Optimizer.resume(tmp_path / "missing.ckpt", sc, "ga", seed=5)


def test_a_checkpoint_for_another_run_is_refused_naming_what_differs(tmp_path):
    sc = short_scenario()
    path = tmp_path / "run.ckpt"
    opt = swarmc.Optimizer(sc, "ga", seed=1)
    ask_tell(opt, 2)
    opt.save_checkpoint(path)
    cases = [
        (dict(seed=2), "made for seed 1, this run has seed 2"),
        (dict(method="paper-ga"), 'made for method "ga", this run has method "paper-ga"'),
        (dict(population=6), "made for optimizer.population = 4, this run has optimizer.population = 6"),
        (dict(max_steps=5000), "made for max_steps = 1000000, this run has max_steps = 5000"),
        (dict(scenario=sc.replace(potential={"C_h": 0.75})),
         "made for another scenario (line "),
    ]
    for change, why in cases:
        kwargs = dict(scenario=sc, method="ga", seed=1, progress=False, checkpoint=path)
        kwargs.update(change)
        with pytest.raises(swarmc.CheckpointError, match="^checkpoint " + re.escape(str(path)) + ": .*" + re.escape(why)):
            swarmc.optimize(**kwargs)
    assert issubclass(swarmc.CheckpointError, ValueError)
    with pytest.raises(swarmc.CheckpointError, match=r"`C_h = 0.75` here\)"):
        swarmc.optimize(sc.replace(potential={"C_h": 0.75}), "ga", seed=1, checkpoint=path, progress=False)


def test_a_corrupt_or_truncated_checkpoint_is_refused(tmp_path):
    sc = short_scenario(method="paper-ga")
    path = tmp_path / "run.ckpt"
    opt = swarmc.Optimizer(sc, seed=1)
    ask_tell(opt, 2)
    opt.save_checkpoint(path)
    good = path.read_bytes()
    for text, why in [(good[: len(good) // 2], "not a whole checkpoint (truncated or corrupt"),
                      (b"", "not a whole checkpoint"),
                      (good.replace(b'"generations":2', b'"generations":3'), "corrupt (its checksum does not match"),
                      (b'{"format": "something else"}', "not a swarmc optimizer checkpoint")]:
        path.write_bytes(text)
        with pytest.raises(swarmc.CheckpointError, match="^checkpoint " + re.escape(str(path)) + ": " + re.escape(why)):
            swarmc.optimize(sc, seed=1, checkpoint=path, progress=False)


def test_checkpoint_path_errors_name_checkpoint(tmp_path):
    sc = short_scenario()
    for bad in [tmp_path, tmp_path / "no" / "such" / "dir.ckpt", ""]:
        with pytest.raises(ValueError, match=r"^checkpoint = "):
            swarmc.optimize(sc, checkpoint=bad, progress=False)
    with pytest.raises(TypeError, match=r"^checkpoint = 3: expected a path"):
        swarmc.optimize(sc, checkpoint=3, progress=False)
    with pytest.raises(ValueError, match=r"^checkpoint = "):
        swarmc.Optimizer(sc).save_checkpoint(tmp_path)
