"""The caller's side of :mod:`swarmc.executors`: chunks submitted to a
``concurrent.futures`` pool or a Dask client and their outcomes gathered in
order (:class:`Pool`, with the executor's faults), and the batches that run
through it: an optimiser's generations (:class:`ExecutorEvaluator`), simulations and sweep
rows (:func:`simulation_chunks`) and ensembles (:func:`ensemble`).

Faults: a chunk that raised, or whose outcome is malformed, fails its rows
with the message and the batch goes on; an executor that is gone (a lost or
closed Dask client, a broken process pool) raises :class:`SchedulerLost`,
and a chunk past ``timeout`` raises :class:`ChunkTimeout` (a SchedulerLost).
"""

from __future__ import annotations

import concurrent.futures
import math
import sys
import time
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from . import _core
from .executors import DEFAULT_CHUNK_SIZE, Chunk, ChunkTimeout, SchedulerLost, _malformed, failed_outcome, run_chunk

__all__ = ["Pool", "ExecutorEvaluator", "evaluate", "simulation_chunks", "ensemble", "checked_chunk_size", "checked_timeout"]


def _is_dask_client(executor) -> bool:
    distributed = sys.modules.get("distributed")
    return distributed is not None and isinstance(executor, distributed.Client)


class Pool:
    """An executor as swarmc uses it: chunks out, outcomes back in order.

    timeout: seconds to wait for each chunk in turn (the first from the
    batch's submission, each next from its predecessor's arrival), None
    without limit; a chunk past it raises :class:`ChunkTimeout`."""

    def __init__(self, executor, timeout: float | None = None):
        self.executor = executor
        self.dask = _is_dask_client(executor)
        if not self.dask and not isinstance(executor, concurrent.futures.Executor):
            raise TypeError(f"executor = {executor!r}: expected a concurrent.futures.Executor "
                            "or a dask.distributed.Client")
        self.timeout = checked_timeout(timeout)
        self.address = (getattr(executor.scheduler, "address", None) or repr(executor)) if self.dask \
            else type(executor).__name__

    def lost(self, detail: str) -> SchedulerLost:
        where = f"the Dask scheduler at {self.address}" if self.dask else f"the {self.address}"
        return SchedulerLost(f"{where} was lost: {detail}", self.address)

    def run(self, chunks: Sequence[Chunk]) -> list[dict]:
        """Every chunk's outcome, in order; a chunk that raised is marked failed
        with its message. Raises SchedulerLost when the executor is gone."""
        return list(self.outcomes(chunks))

    def outcomes(self, chunks: Sequence[Chunk]):
        """As run(), one outcome at a time as they arrive in order (every chunk submitted first)."""
        if self.dask and self.executor.status != "running":  # a client reconnecting would hold the tasks
            raise self.lost(f"the client is {self.executor.status}")
        try:
            if self.dask:
                futures = [self.executor.submit(run_chunk, c, pure=False) for c in chunks]
            else:
                futures = [self.executor.submit(run_chunk, c) for c in chunks]
        except Exception as e:  # a closed client or a shut-down pool refuses work
            raise self.lost(f"{type(e).__name__}: {e}") from e
        try:
            for f, c in zip(futures, chunks):
                yield self._outcome(f, c)
        except BaseException:
            self._cancel(futures)
            raise

    @staticmethod
    def _cancel(futures) -> None:
        """Cancel what is left, as far as the executor still can (a closed client refuses)."""
        for f in futures:
            try:
                f.cancel()
            except Exception:  # noqa: BLE001 (the error being raised is the one to report)
                pass

    def _outcome(self, future, chunk: Chunk) -> dict:
        try:
            outcome = future.result(timeout=self.timeout)
        except (KeyboardInterrupt, SystemExit):
            raise
        except concurrent.futures.process.BrokenProcessPool as e:
            raise self.lost(str(e)) from e
        except BaseException as e:  # noqa: BLE001 (a worker's error of any type fails its chunk only)
            if self.timeout is not None and isinstance(e, TimeoutError) and not future.done():
                raise ChunkTimeout(f"a chunk of {len(chunk)} on {self.address} took longer than timeout = "
                                   f"{self.timeout:g} s", self.address) from e
            if self.dask and self.executor.status != "running":  # closed, or the cluster under it
                raise self.lost(f"the client is {self.executor.status} ({type(e).__name__})") from e
            if self.dask and _is_closed_client_error(e):
                raise self.lost(f"{type(e).__name__}: {e}") from e
            if isinstance(e, concurrent.futures.CancelledError) and self.dask:
                raise self.lost("its tasks were cancelled") from e
            return failed_outcome(chunk, f"chunk failed on the executor: {type(e).__name__}: {e}")
        problem = _malformed(outcome, chunk)
        return failed_outcome(chunk, f"chunk failed on the executor: {problem}") if problem else outcome


def _is_closed_client_error(e: BaseException) -> bool:
    distributed = sys.modules.get("distributed")
    closed = getattr(getattr(distributed, "client", None), "ClosedClientError", None)
    return closed is not None and isinstance(e, closed)


def _split(rows: np.ndarray, size: int):
    for start in range(0, len(rows), size):
        yield start, rows[start:start + size]


def checked_timeout(timeout) -> float | None:
    """A chunk's timeout as asked for (None: none), checked."""
    if timeout is None:
        return None
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float, np.integer, np.floating)) or \
            not timeout > 0 or not math.isfinite(timeout):
        raise ValueError(f"timeout = {timeout!r}: expected a positive number of seconds (or None)")
    return float(timeout)


def check_timeout_with(executor, timeout) -> None:
    """Refuse a timeout without an executor (a local batch is never cut short), before any work."""
    if timeout is not None and executor is None:
        raise ValueError(f"timeout = {timeout!r}: only with an executor (the local batch has no chunks to wait for)")
    checked_timeout(timeout)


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


class ExecutorEvaluator(_core.Evaluator):
    """The evaluator of ``optimize(..., executor=...)``: each plain batch the
    engine's driver (the one that runs locally) asks for is cut into chunks
    of ``chunk_size`` candidates and evaluated on the executor; a batch that
    needs gradients (hybrid's local phase) stays with the engine, one
    sensitivity run each over ``threads`` threads. A lost executor or a chunk
    past ``timeout`` stops the run and raises (SchedulerLost, ChunkTimeout);
    Ctrl-C while a generation is out stops it and raises KeyboardInterrupt,
    the message naming the generation cut short."""

    def __init__(self, opt, executor, *, threads, chunk_size, max_steps, timeout=None):
        super().__init__(opt._problem, threads)
        self._opt = opt
        self._pool = Pool(executor, timeout)
        self._size = checked_chunk_size(chunk_size)
        self._toml = opt.scenario.to_toml()
        self._options = {"max_steps": max_steps, "threads": threads}

    def evaluate(self, candidates):
        try:
            return evaluate(self._pool, self._toml, self._opt.names, candidates, chunk_size=self._size,
                            options=self._options)
        except SchedulerLost as lost:
            self._opt.stop(f"{lost}; stopped {_cut_short(self._opt)}")
            raise
        except KeyboardInterrupt:
            self._opt.stop(f"interrupted (Ctrl-C) {_cut_short(self._opt)}")
            raise


def _cut_short(opt) -> str:
    """Where a stop fell: in the generation out (``generations`` counts those told; records number from 0)."""
    out = opt.generations
    return (f"after generation {out - 1}, generation {out} cut short" if out else
            "in generation 0, before any generation was complete")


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
             progress: Callable[[int, int], Any] | None = None, timeout=None) -> tuple[dict, str, str]:
    """``ensemble(..., executor=...)``: the samples cut into "ensemble" chunks
    (the scenario's TOML, the params as each row, sample indices, the seed,
    the options), run on the executor, and their rows gathered in sample
    order into the engine's statistics: (ensemble_json's dict, the CLI's
    summary text, the CLI's --json text). progress(done, total) after each chunk arrives. A chunk
    that raised gives failed rows with its message; timeout: as :class:`Pool`'s."""
    pool = Pool(executor, timeout)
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
