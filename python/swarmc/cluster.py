"""The ``--scheduler ADDRESS`` runner of swarmc_cli's hand-over
(:mod:`swarmc.handover`): a validated optimize or ensemble job run on the
Dask cluster through the package's executor paths (``optimize(...,
executor=client, checkpoint=...)``, ``ensemble(..., executor=client)``). It
prints the local command's lines and writes its files with the engine's
writers (``_core.optimize_start``, ``generation_line``, ``optimize_end``,
``write_json``, ensembles' summary and JSON text), so the two cannot drift.

A job (JSON, written by swarmc_cli): ``command`` ("optimize" or "ensemble"),
``file`` (the scenario file as given, for the messages), ``scenario`` (its
TOML with the command line's edits and overrides), ``solver`` (the solver
flags given, as Python's keywords), ``threads`` (null: OpenMP's default),
``quiet`` (optimize), ``outputs`` (flag -> path, checked by swarmc_cli),
``python`` (the hand-over flag and its value) and ``keywords`` (the flags that
tune the hand-over, cpp/cli/handover.cpp's handover_options(), as the Python
keywords of the same run: ``timeout``), passed to ``optimize``/``ensemble``.
"""

from __future__ import annotations

import math

import numpy as np

from . import _core
from .cli_job import FAILED, INTERRUPTED, Outputs, error
from .executor_pool import ensemble as ensemble_on
from .executors import SchedulerLost
from .optimize import Optimizer, optimize
from .scenario import Scenario
from .simulation import simulate


def run(job: dict, address: str) -> int:
    """The job on the cluster at ``address``; returns the exit code."""
    import distributed

    try:
        client = distributed.Client(address, timeout=30)
    except (OSError, TimeoutError, ValueError) as e:
        raise SchedulerLost(f"--scheduler {address}: cannot connect: {e}", address) from e
    try:
        return {"optimize": _optimize, "ensemble": _ensemble}[job["command"]](job, client)
    finally:
        client.close()


def _optimize(job: dict, client) -> int:
    sc = Scenario.from_toml(job["scenario"], job["file"])
    threads, max_steps = job["threads"], job["solver"].get("max_steps")
    outputs = Outputs(job["outputs"])
    checkpoint = outputs.paths.get("--checkpoint")
    # The run optimize() makes (and resumes), for the first lines as the local command prints them.
    start = Optimizer(sc, max_steps=max_steps)
    resumed = None
    if checkpoint is not None:
        resumed = _core.Checkpoint(checkpoint, start._core, start._problem)
        resumed.resume(start._core)
    fitness, violation, errors = start._problem.evaluate_batch(np.array([start._problem.initial]), threads)
    if errors[0]:
        raise RuntimeError(f"the initial set: {errors[0]}")
    f0 = float(fitness[0])
    print(_core.optimize_start(start._core, start._problem, job["file"], f0, float(violation[0]), resumed),
          end="", flush=True)
    line = None if job["quiet"] else (lambda rec: print(_core.generation_line(rec, f0), end="", flush=True))
    code = 0
    try:
        res = optimize(sc, executor=client, callback=line, progress=False, threads=threads, max_steps=max_steps,
                       checkpoint=checkpoint, **job["keywords"])
    except SchedulerLost as lost:
        res, code = lost.result, FAILED
        error(lost)
    interrupted = res.message.startswith("interrupted")
    # Ctrl-C in the robust optimum's validation, after the run: the optimum stands (as the local command's).
    validation_interrupted = res.message.endswith(_core.VALIDATION_INTERRUPTED)
    record = res.to_dict()
    optimum = None
    if code == 0 and not interrupted and math.isfinite(res.violation):
        optimum = simulate(res.scenario, outputs=job["solver"].get("outputs"), max_steps=max_steps)
    print(_core.optimize_end(record, None if optimum is None else optimum._core), end="", flush=True)
    if optimum is not None:
        outputs.write("--csv", optimum.write_csv)
        outputs.write("--save-scenario", res.scenario.save)
    outputs.write("--json", lambda path: _core.write_json(path, record))
    return outputs.status(INTERRUPTED if interrupted or validation_interrupted else code)


def _ensemble(job: dict, client) -> int:
    sc = Scenario.from_toml(job["scenario"], job["file"])
    outputs = Outputs(job["outputs"])
    _, summary, text = ensemble_on(client, sc, samples=None, seed=None, params=None, threads=job["threads"],
                                   chunk_size=None, options=job["solver"], **job["keywords"])
    outputs.write("--json", lambda path: _core.write_file(path, text.encode()))
    print(summary, end="", flush=True)
    return outputs.status(0)
