"""Batches on other executors: a ``concurrent.futures`` pool or a Dask cluster.

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")
    swarmc.optimize(sc, "ga", seed=1, executor=client)        # or a ProcessPoolExecutor
    swarmc.simulate_many(sc, params=..., executor=client); swarmc.sweep(sc, grid, executor=client)

A batch is cut into :class:`Chunk` s that travel as plain values (the
scenario's TOML, parameter names, a parameter matrix, sample indices, solver
options) and run on a worker through :func:`run_chunk`, which hands the whole
chunk to swarmc's OpenMP batch evaluator with the GIL released. Results come
back as arrays, in order, so a run gives the same bits whatever the executor:
the optimiser draws all its random numbers on the caller's thread.

Faults: a Dask worker that dies mid-batch has its tasks rescheduled (the
result is unchanged); a chunk that raises, or whose result is malformed,
marks its candidates failed with the message and the run goes on; an
executor that is gone (a lost scheduler, a closed client or cluster, a
broken process pool) raises :class:`SchedulerLost`, and a chunk that takes
longer than ``timeout=`` (where given) :class:`ChunkTimeout`, a
SchedulerLost; both carry the best result so far. Ctrl-C while a chunk is
awaited stops the run with the best so far, as it does locally. The
caller's side is :mod:`swarmc.executor_pool`.
"""

from __future__ import annotations

import functools
import numbers
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np

from . import _core
from .simulation import FailedSimulation, SimulationResult, _sweep_row, _wrap_result

__all__ = ["Chunk", "run_chunk", "SchedulerLost", "ChunkTimeout", "DEFAULT_CHUNK_SIZE", "fault_hook"]

# Candidates a chunk by default: with 64-candidate generations on two
# single-threaded workers, 8 a chunk balanced uneven simulation times and kept
# the per-task overhead small (bench/bench_dask.py, BENCHMARKS.md#bench-dask).
DEFAULT_CHUNK_SIZE = 8

# Test hook: when set (in the process that runs the chunk: for Dask, through
# client.run), called with every chunk before it runs; what it raises is that
# chunk's failure, and what it returns, unless None, the chunk's result in
# place of the run's (a malformed one, say). Never set in normal use.
fault_hook: Callable[["Chunk"], Any] | None = None

_KINDS = ("evaluate", "simulate", "summarise", "ensemble")


class SchedulerLost(RuntimeError):
    """The executor went away mid-run: a Dask scheduler that no longer answers,
    or a broken process pool. ``address`` names it; ``result`` is the best so
    far (an :class:`~swarmc.OptimizeResult` whose ``message`` says the run was
    cut short; None outside :func:`swarmc.optimize`)."""

    def __init__(self, message: str, address: str, result: Any = None):
        super().__init__(message)
        self.address = address
        self.result = result


class ChunkTimeout(SchedulerLost):
    """A chunk did not come back within ``timeout=`` seconds: the executor is
    treated as lost (a stuck worker would hold the run forever). As
    :class:`SchedulerLost`, ``result`` is the best so far."""


@dataclass(frozen=True)
class Chunk:
    """A piece of a batch as it travels to a worker: plain values only.

    kind: ``"evaluate"`` (an optimiser's candidates: fitness and violation
    over the scenario's free parameters), ``"simulate"`` (whole
    SimulationResults), ``"summarise"`` (a sweep's rows) or ``"ensemble"``
    (an ensemble's per-sample rows). scenario: its TOML. names: the
    parameter columns of ``rows`` (one row a simulation). samples: an
    ``"ensemble"`` chunk's sample index per row (None for the other kinds:
    the nominal scenario), drawn under ``sample_seed`` (None: the scenario's
    uncertainty.seed). options: solver options and ``threads`` (OpenMP
    threads on the worker; None: its OMP_NUM_THREADS, which Dask's workers
    set to 1).
    """

    kind: str
    scenario: str
    names: tuple
    rows: np.ndarray
    samples: np.ndarray | None = None
    options: Mapping[str, Any] = field(default_factory=dict)
    sample_seed: int | None = None

    def __len__(self) -> int:
        return len(self.rows)

    def __repr__(self) -> str:
        return f"Chunk({self.kind!r}, rows={len(self.rows)}, names={list(self.names)}, options={dict(self.options)})"


@functools.lru_cache(maxsize=8)
def _problem(toml: str, max_steps):
    """A worker builds a scenario's Problem once and keeps it for the next chunks."""
    return _core.Problem(_core.Scenario.parse(toml, "<chunk>"), max_steps)


def run_chunk(chunk: Chunk) -> dict:
    """Run one chunk where it is (the worker side; importable on any worker).

    Returns for ``"evaluate"``: ``fitness``, ``violation`` (arrays),
    ``failed`` (bool array) and ``errors`` (a message a row, "" when it
    succeeded); for ``"simulate"``: ``results`` (a SimulationResult or None a
    row) and ``errors``; for ``"summarise"``: ``rows`` (a sweep's output
    columns a row); for ``"ensemble"``: ``rows`` (an ``_core.EnsembleSample``
    a row, the statistics' input)."""
    if fault_hook is not None:
        injected = fault_hook(chunk)
        if injected is not None:
            return injected
    if chunk.kind not in _KINDS:
        raise ValueError(f"kind = {chunk.kind!r}: expected one of {', '.join(_KINDS)}")
    if (chunk.samples is not None) != (chunk.kind == "ensemble"):
        raise ValueError(f"samples = {chunk.samples!r}: an \"ensemble\" chunk has a sample index a row, "
                         "the other kinds none")
    options = dict(chunk.options)
    threads = options.pop("threads", None)
    rows = np.asarray(chunk.rows, dtype=float).reshape(len(chunk.rows), len(chunk.names))
    if chunk.kind == "ensemble":
        scenario = _core.Scenario.parse(chunk.scenario, "<chunk>")
        samples = [int(s) for s in np.asarray(chunk.samples).reshape(-1)]
        return {"rows": _core.ensemble_rows(scenario, list(chunk.names), rows, samples, chunk.sample_seed,
                                            threads, options)}
    if chunk.kind == "evaluate":
        problem = _problem(chunk.scenario, options.get("max_steps"))
        if list(problem.names) != list(chunk.names):
            raise ValueError(f"chunk names {list(chunk.names)}: the scenario's free parameters are {problem.names}")
        fitness, violation, errors = problem.evaluate_batch(rows, threads)
        return {"fitness": fitness, "violation": violation, "failed": np.array([bool(e) for e in errors]),
                "errors": list(errors)}
    scenario = _core.Scenario.parse(chunk.scenario, "<chunk>")
    outcomes = _core.simulate_many([(scenario, list(chunk.names), rows)], threads=threads, **options)
    results = [None if core is None else _wrap_result(core, ran, options) for core, ran, _ in outcomes]
    errors = [error for *_, error in outcomes]
    if chunk.kind == "simulate":
        return {"results": results, "errors": errors}
    return {"rows": [_summary_row(r, e) for r, e in zip(results, errors)]}


def _summary_row(result, error: str) -> dict:
    return _sweep_row(result if result is not None else FailedSimulation(error, None))


def failed_outcome(chunk: Chunk, error: str) -> dict:
    """What a chunk that raised gives: every row failed with the message."""
    n = len(chunk)
    if chunk.kind == "evaluate":
        return {"fitness": np.full(n, np.inf), "violation": np.full(n, np.inf), "failed": np.ones(n, dtype=bool),
                "errors": [error] * n}
    if chunk.kind == "simulate":
        return {"results": [None] * n, "errors": [error] * n}
    if chunk.kind == "ensemble":
        return {"rows": [_core.EnsembleSample.failure(error)] * n}
    return {"rows": [_summary_row(None, error)] * n}


# What each kind's outcome holds: its keys, one entry a row each, and what an entry is.
_OUTCOMES = {
    "evaluate": {"fitness": numbers.Real, "violation": numbers.Real, "failed": (bool, np.bool_), "errors": str},
    "simulate": {"results": (SimulationResult, type(None)), "errors": str},
    "summarise": {"rows": dict},
    "ensemble": {"rows": _core.EnsembleSample},
}


def _malformed(outcome, chunk: Chunk) -> str:
    """Why a chunk's outcome cannot be used ("" when it can): a worker running
    other code (another swarmc, a hook) fails its chunk, not the run."""
    if not isinstance(outcome, dict):
        return f"a malformed result: {type(outcome).__name__}, expected a dict"
    for key, kind in _OUTCOMES[chunk.kind].items():
        value = outcome.get(key)
        if not isinstance(value, (list, tuple, np.ndarray)):
            return f"a malformed result: {key} = {value!r:.60}, expected {len(chunk)} entries"
        if len(value) != len(chunk):
            return f"a malformed result: {key} has {len(value)} entries, expected {len(chunk)}"
        if not all(isinstance(v, kind) for v in value):
            return f"a malformed result: {key} holds entries of another type than expected"
    return ""
