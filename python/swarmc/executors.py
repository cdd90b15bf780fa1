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
result is unchanged); a chunk that raises marks its candidates failed with
the message and the run goes on; a lost scheduler (or a broken process pool)
raises :class:`SchedulerLost`, which carries the best result so far.
"""

from __future__ import annotations

import concurrent.futures
import functools
import sys
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from . import _core
from .simulation import FailedSimulation, _sweep_row, _wrap_result

__all__ = ["Chunk", "run_chunk", "SchedulerLost", "DEFAULT_CHUNK_SIZE", "fault_hook"]

# Candidates a chunk by default: with 64-candidate generations on two
# single-threaded workers, 8 a chunk balanced uneven simulation times and kept
# the per-task overhead small (bench/bench_dask.py, BENCHMARKS.md).
DEFAULT_CHUNK_SIZE = 8

# Test hook: when set (in the process that runs the chunk: for Dask, through
# client.run), called with every chunk before it runs; what it raises is that
# chunk's failure. Never set in normal use.
fault_hook: Callable[["Chunk"], None] | None = None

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
        fault_hook(chunk)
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


# --- the caller's side --------------------------------------------------------

def _is_dask_client(executor) -> bool:
    distributed = sys.modules.get("distributed")
    return distributed is not None and isinstance(executor, distributed.Client)


class Pool:
    """An executor as swarmc uses it: chunks out, outcomes back in order."""

    def __init__(self, executor):
        self.executor = executor
        self.dask = _is_dask_client(executor)
        if not self.dask and not isinstance(executor, concurrent.futures.Executor):
            raise TypeError(f"executor = {executor!r}: expected a concurrent.futures.Executor "
                            "or a dask.distributed.Client")
        self.address = (getattr(executor.scheduler, "address", None) or repr(executor)) if self.dask \
            else type(executor).__name__

    def lost_message(self, detail: str) -> str:
        where = f"the Dask scheduler at {self.address}" if self.dask else f"the {self.address}"
        return f"{where} was lost: {detail}"

    def run(self, chunks: Sequence[Chunk]) -> list[dict]:
        """Every chunk's outcome, in order; a chunk that raised is marked failed
        with its message. Raises SchedulerLost when the executor is gone."""
        return list(self.outcomes(chunks))

    def outcomes(self, chunks: Sequence[Chunk]):
        """As run(), one outcome at a time as they arrive in order (every chunk submitted first)."""
        if self.dask and self.executor.status != "running":  # a client reconnecting would hold the tasks
            raise SchedulerLost(self.lost_message(f"the client is {self.executor.status}"), self.address)
        try:
            if self.dask:
                futures = [self.executor.submit(run_chunk, c, pure=False) for c in chunks]
            else:
                futures = [self.executor.submit(run_chunk, c) for c in chunks]
        except Exception as e:  # a closed client or a shut-down pool refuses work
            raise SchedulerLost(self.lost_message(f"{type(e).__name__}: {e}"), self.address) from e
        try:
            for f, c in zip(futures, chunks):
                yield self._outcome(f, c)
        except BaseException:
            for f in futures:
                f.cancel()
            raise

    def _outcome(self, future, chunk: Chunk) -> dict:
        try:
            return future.result()
        except (KeyboardInterrupt, SystemExit):
            raise
        except concurrent.futures.process.BrokenProcessPool as e:
            raise SchedulerLost(self.lost_message(str(e)), self.address) from e
        except BaseException as e:  # noqa: BLE001 (a worker's error of any type fails its chunk only)
            if self.dask and self.executor.status != "running":
                raise SchedulerLost(self.lost_message(f"{type(e).__name__}: {e}"), self.address) from e
            if isinstance(e, concurrent.futures.CancelledError) and self.dask:
                raise SchedulerLost(self.lost_message("its tasks were cancelled"), self.address) from e
            return failed_outcome(chunk, f"chunk failed on the executor: {type(e).__name__}: {e}")


def _split(rows: np.ndarray, size: int):
    for start in range(0, len(rows), size):
        yield start, rows[start:start + size]


def checked_chunk_size(chunk_size) -> int:
    """The chunk size asked for (None: DEFAULT_CHUNK_SIZE), checked."""
    if chunk_size is None:
        return DEFAULT_CHUNK_SIZE
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, (int, np.integer)) or chunk_size < 1:
        raise ValueError(f"chunk_size = {chunk_size!r}: expected a positive integer")
    return int(chunk_size)


def evaluate(pool: Pool, toml: str, names: Sequence[str], candidates: np.ndarray, *, chunk_size: int,
             options: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """An optimiser's candidates evaluated on the pool: (fitness, violation, errors) in order."""
    chunks = [Chunk("evaluate", toml, tuple(names), part, None, dict(options))
              for _, part in _split(np.asarray(candidates, dtype=float), chunk_size)]
    outcomes = pool.run(chunks)
    if not outcomes:
        return np.empty(0), np.empty(0), []
    return (np.concatenate([o["fitness"] for o in outcomes]), np.concatenate([o["violation"] for o in outcomes]),
            [e for o in outcomes for e in o["errors"]])


def drive(opt, executor, on_generation: Callable[[dict], Any], *, threads, chunk_size, max_steps,
          checkpoint=None) -> str:
    """The ask/tell loop of ``optimize(..., executor=...)``, as the engine's run()
    drives it locally: every generation evaluated on the executor, the callback
    after each tell, preceded by the checkpoint's write when there is one.
    Returns the first failure's message ("" if none)."""
    pool = Pool(executor)
    size = checked_chunk_size(chunk_size)
    toml = opt.scenario.to_toml()
    options = {"max_steps": max_steps, "threads": threads}
    first_failure = ""
    while not opt.done:
        candidates = opt.ask()
        if len(candidates) == 0:
            break
        try:
            if opt.wants_gradients:  # one sensitivity run (hybrid's local phase): here, not shipped
                fitness, violation, errors = opt.evaluate(candidates, threads)
            else:
                fitness, violation, errors = evaluate(pool, toml, opt.names, candidates, chunk_size=size,
                                                      options=options)
        except SchedulerLost:
            opt.stop(f"{pool.lost_message('stopped')} after generation {opt.generations - 1}")
            raise
        first_failure = first_failure or next((e for e in errors if e), "")
        opt.tell(fitness, violation)
        if checkpoint is not None:
            checkpoint.write(opt._core)
        keep_going = on_generation(opt.history[-1])
        if not (keep_going is None or bool(keep_going)):
            opt.stop(f"stopped by the caller after generation {opt.generations - 1}")
    return first_failure


def simulation_chunks(kind: str, chunks, options: Mapping[str, Any], threads) -> list[Chunk]:
    """The batch's (scenario, names, rows, indices) chunks as Chunks, each scenario's TOML written once."""
    tomls: dict = {}
    plain = {k: (np.asarray(v, dtype=float).tolist() if isinstance(v, (np.ndarray, list, tuple)) else v)
             for k, v in options.items()}
    plain["threads"] = threads
    out = []
    for sc, names, rows, _ in chunks:
        toml = tomls.setdefault(id(sc), sc.to_toml())
        out.append(Chunk(kind, toml, tuple(names), rows, None, plain))
    return out


def ensemble(executor, scenario, *, samples, seed, params, threads, chunk_size, options,
             progress: Callable[[int, int], Any] | None = None) -> tuple[dict, str, str]:
    """``ensemble(..., executor=...)``: the samples cut into "ensemble" chunks
    (the scenario's TOML, the params as each row, sample indices, the seed,
    the options), run on the executor, and their rows gathered in sample
    order into the engine's statistics: (ensemble_json's dict, the CLI's
    summary text, the CLI's --json text). progress(done, total) after each chunk arrives. A chunk
    that raised gives failed rows with its message."""
    pool = Pool(executor)
    size = checked_chunk_size(chunk_size)
    plain = dict(options)
    total = _core.ensemble_size(scenario._core, samples, seed, params, plain)
    names = tuple(params or {})
    values = np.array([[float(v) for v in (params or {}).values()]], dtype=float).reshape(1, len(names))
    toml = scenario.to_toml()
    indices = np.arange(total, dtype=np.int64)
    chunks = [Chunk("ensemble", toml, names, np.repeat(values, len(part), axis=0), part,
                    {**plain, "threads": threads}, seed)
              for _, part in _split(indices, size)]
    start = time.perf_counter()
    rows = []
    for outcome in pool.outcomes(chunks):
        rows.extend(outcome["rows"])
        if progress is not None:
            progress(len(rows), total)
    seconds = time.perf_counter() - start
    return _core.ensemble_gather(scenario._core, samples, seed, params, rows, seconds, plain)
