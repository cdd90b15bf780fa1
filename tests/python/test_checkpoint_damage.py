"""Damaged and edited checkpoints through the Python face: any damage is a
CheckpointError naming what is wrong (never a UnicodeDecodeError quoting the
bytes), a checkpoint edited with its checksum recomputed into a state no run
reaches is refused instead of resumed into another result, the size is
capped, and a robust run's checkpoint resumes."""

import json
import math
import os
import re

import numpy as np
import pytest

import swarmc
from swarmc import _core

from test_checkpoint import exact, short_scenario


def fnv1a(data: bytes) -> str:
    """The file's checksum, FNV-1a 64 in hex, computed here independently of the engine."""
    h = 14695981039346656037
    for c in data:
        h = ((h ^ c) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return format(h, "x")


def rewrite(path, file: dict) -> None:
    """The checkpoint `file` as the engine spells it (sorted compact JSON), its checksum recomputed."""
    body = json.dumps({k: v for k, v in file.items() if k != "checksum"}, sort_keys=True, separators=(",", ":"),
                      ensure_ascii=False)
    path.write_text('{"checksum":"' + fnv1a(body.encode()) + '",' + body[1:] + "\n")


def stopped_run(path, sc, **kwargs):
    """A ga run stopped after generation 1, its checkpoint at path."""
    return swarmc.optimize(sc, "ga", checkpoint=path, callback=lambda r: r["generation"] < 1, **kwargs)


def refused(path, sc, why, **kwargs):
    with pytest.raises(swarmc.CheckpointError, match="^checkpoint " + re.escape(str(path)) + ": .*" + re.escape(why)):
        swarmc.optimize(sc, "ga", checkpoint=path, **kwargs)


def test_the_checksum_recomputed_here_is_the_engines(tmp_path):
    # The edits below pass the checksum: what refuses them is the state's own consistency.
    sc = short_scenario()
    path = tmp_path / "run.ckpt"
    stopped_run(path, sc, seed=3, progress=False)
    file = json.loads(path.read_text())
    rewrite(path, file)
    assert json.loads(path.read_text())["checksum"] == file["checksum"]


@pytest.mark.parametrize("edit, why", [
    (lambda s: s.update(pending=[]), "pending: empty while the run goes on"),
    (lambda s: s.update(history=[]), "generations = 2, the state's is 0"),  # the summary beside the state
    (lambda s: s.update(done=True), "pending: a batch left in a finished run"),
    (lambda s: s.update(done=True, pending=[]), "done = true with the message of a running one"),
    (lambda s: s.update(done=True, converged=True, pending=[], message="converged"), "generation: a candidate neither"),
])
def test_an_edited_checkpoint_is_refused_not_resumed_into_another_result(tmp_path, edit, why):
    sc = short_scenario()
    kwargs = dict(seed=3, progress=False)
    path = tmp_path / "run.ckpt"
    stopped_run(path, sc, **kwargs)
    file = json.loads(path.read_text())
    edit(file["state"])
    rewrite(path, file)
    refused(path, sc, why, **kwargs)


def test_a_consistently_stopped_checkpoint_still_resumes(tmp_path):
    # The positive control of the edits above: the file as written resumes to the uninterrupted result.
    sc = short_scenario()
    kwargs = dict(seed=3, progress=False, threads=1)
    path = tmp_path / "run.ckpt"
    stopped_run(path, sc, **kwargs)
    rewrite(path, json.loads(path.read_text()))
    assert exact(swarmc.optimize(sc, "ga", checkpoint=path, **kwargs).to_dict()) == \
        exact(swarmc.optimize(sc, "ga", **kwargs).to_dict())


@pytest.mark.parametrize("damage, why", [
    (lambda good: good.replace(b'"running"', b'"\xffunning"'), "ill-formed UTF-8 byte; last read: '\"\\xff'"),
    (lambda good: bytes(range(128, 256)) * 4, "not a whole checkpoint (truncated or corrupt"),
    (lambda good: np.random.default_rng(2).integers(0, 256, 5000, dtype=np.uint8).tobytes(), "not a"),
    (lambda good: good[: len(good) // 3], "not a whole checkpoint (truncated or corrupt"),
    (lambda good: b'{"format": "swarmc optimizer checkpoint", "x": ' + b"[" * 100000 + b"]" * 100000 + b"}",
     "nested deeper than 64 levels"),
])
def test_damaged_bytes_are_a_checkpoint_error_naming_what(tmp_path, damage, why):
    sc = short_scenario()
    kwargs = dict(seed=3, progress=False)
    path = tmp_path / "run.ckpt"
    stopped_run(path, sc, **kwargs)
    path.write_bytes(damage(path.read_bytes()))
    with pytest.raises(swarmc.CheckpointError) as e:
        swarmc.optimize(sc, "ga", checkpoint=path, **kwargs)
    assert str(e.value).startswith(f"checkpoint {path}: ") and why in str(e.value)


@pytest.mark.parametrize("key, value, why", [
    ("generations", "2", 'generations = "2", the state\'s is 2'),
    ("first_failure", 0, "first_failure: expected a string"),
    ("format_version", "1", 'format version "1", this swarmc reads 1'),
])
def test_a_value_of_the_wrong_type_is_named(tmp_path, key, value, why):
    sc = short_scenario()
    kwargs = dict(seed=3, progress=False)
    path = tmp_path / "run.ckpt"
    stopped_run(path, sc, **kwargs)
    file = json.loads(path.read_text())
    file[key] = value
    rewrite(path, file)
    refused(path, sc, why, **kwargs)


def test_a_checkpoint_over_the_size_cap_is_refused_before_it_is_read(tmp_path):
    sc = short_scenario()
    path = tmp_path / "run.ckpt"
    stopped_run(path, sc, seed=3, progress=False)
    assert _core.MAX_CHECKPOINT_BYTES == 256 * 2 ** 20
    with open(path, "r+b") as f:  # sparse: no disk is used
        f.truncate(_core.MAX_CHECKPOINT_BYTES + 1)
    refused(path, sc, f"the file is {_core.MAX_CHECKPOINT_BYTES + 1} bytes (at most {_core.MAX_CHECKPOINT_BYTES} bytes)",
            seed=3, progress=False)


def test_a_robust_run_resumes_from_its_checkpoint_to_the_uninterrupted_result(tmp_path):
    # A robust candidate costs its training samples: the checkpoint's counters are simulations.
    sc = short_scenario(max_evaluations=64).replace(uncertainty={"launch_position": 0.02, "seed": 1})
    kwargs = dict(seed=1, progress=False, threads=1, robust={"samples": 2, "validation_samples": 4})
    path = tmp_path / "robust.ckpt"
    stopped = stopped_run(path, sc, **kwargs)
    assert stopped.ngen == 2 and stopped.nfev % 2 == 0
    resumed = swarmc.optimize(sc, "ga", checkpoint=path, **kwargs)
    whole = swarmc.optimize(sc, "ga", **kwargs)
    assert resumed.ngen > stopped.ngen and math.isfinite(resumed.fun)
    assert exact(resumed.to_dict()) == exact(whole.to_dict())
    assert os.listdir(tmp_path) == ["robust.ckpt"]
