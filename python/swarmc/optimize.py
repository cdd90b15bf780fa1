"""Optimisation of the guidance parameters for fuel (docs/model.md#model-optimisation).

    res = swarmc.optimize(swarmc.Scenario.paper(), "paper-ga", seed=3)
    res.x, res.fun, res.feasible, res.history

The optimisers run in C++ with the candidates of a generation simulated in
parallel (OpenMP). ``swarmc.Optimizer`` exposes their ask/tell interface for
other evaluators.
"""

from __future__ import annotations

import math
import os
import time
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from . import _core, executor_pool, executors
from .scenario import Scenario
from .optimize_result import OptimizeResult
from .progress import Progress, checked_progress
from .simulation import SimulationResult, simulate

__all__ = ["optimize", "optimize_many", "OptimizeResult", "Optimizer", "METHODS", "CheckpointError"]

METHODS = tuple(_core.optimizer_method_names())

#: A checkpoint that cannot be resumed: corrupt, truncated, or made for another run (a ValueError).
CheckpointError = _core.CheckpointError


class Optimizer:
    """An optimiser's ask/tell interface, for any evaluator::

        opt = swarmc.Optimizer(scenario, "ga", seed=2)
        while not opt.done:
            X = opt.ask()                        # (k, n) array, columns opt.names
            f, v = my_evaluator(X)               # fuel and constraint violation
            opt.tell(f, v)
        opt.best_x, opt.best_fitness

    ``evaluate(X)`` is swarmc's own (OpenMP) evaluator. A NaN fitness or
    violation, or an infinite violation, marks a failed candidate. In a
    robust run (``robust=``, see :func:`optimize`) ``evaluate`` simulates
    each candidate's training samples and ``evaluations`` counts them.
    """

    def __init__(self, scenario: Scenario, method: str | None = None, *, seed: int | None = None,
                 bounds: Mapping[str, Sequence[float]] | None = None, max_steps: int | None = None,
                 robust: Mapping[str, Any] | bool | None = None, **options: Any):
        self.scenario = _configured(scenario, method, seed, bounds, options, robust)
        self._max_steps = max_steps
        self._problem = _core.Problem(self.scenario._core, self._max_steps)
        self._core = _core.make_optimizer(self._problem, self.scenario._core)

    names = property(lambda self: list(self._core.names), doc="The free parameters, in column order.")
    lower = property(lambda self: np.array(self._problem.lower), doc="Lower bounds.")
    upper = property(lambda self: np.array(self._problem.upper), doc="Upper bounds.")
    method = property(lambda self: self._core.name, doc="The method's name (see METHODS).")
    done = property(lambda self: self._core.done,
                    doc="True once the run has ended: converged, budget used, or stopped.")
    converged = property(lambda self: self._core.converged, doc="True if the method's own stopping test ended the run.")
    message = property(lambda self: self._core.message, doc="Why the run ended (or 'running').")
    evaluations = property(lambda self: self._core.evaluations, doc="Simulations told so far.")
    generations = property(lambda self: self._core.generations, doc="Generations so far, the initial one included.")
    failures = property(lambda self: self._core.failures, doc="Candidates told as failed (NaN or infinite values).")
    history = property(lambda self: self._core.history,
                       doc="A record a generation (the keys of OptimizeResult.history).")
    best_fitness = property(lambda self: self._core.best_fitness, doc="The incumbent's fuel.")
    best_violation = property(lambda self: self._core.best_violation, doc="The incumbent's violation (0: feasible).")

    @property
    def best_x(self) -> dict:
        """The incumbent by the feasibility rules, name -> value."""
        return dict(zip(self.names, self._core.best_x))

    def ask(self) -> np.ndarray:
        """The next batch, shape (k, n); empty (0, n) once done."""
        return self._core.ask()

    def tell(self, fitness: Sequence[float], violation: Sequence[float], errors: Sequence[str] | None = None) -> None:
        """The batch's fitness and violation, in ask()'s order; ``errors`` (what
        :meth:`evaluate` returns third, so that ``opt.tell(*opt.evaluate(X))`` works)
        is checked for its length and otherwise not needed: a failed candidate's
        NaN or infinite values already mark it."""
        if errors is not None and len(errors) != len(np.atleast_1d(fitness)):
            raise ValueError(f"errors: {len(errors)} messages for a batch of {len(np.atleast_1d(fitness))}")
        f = np.asarray(fitness, dtype=float).ravel()
        v = np.asarray(violation, dtype=float).ravel()
        self._core.tell(f.tolist(), v.tolist())

    def stop(self, why: str = "stopped by the caller") -> None:
        """End the run now; the incumbent stays and ``message`` says ``why``."""
        self._core.stop(why)

    def result(self, *, failure: str | None = None, seconds: float = math.nan,
               initial: SimulationResult | None = None, threads: int | None = None) -> OptimizeResult:
        """The run so far as an :class:`OptimizeResult` (what :func:`optimize` returns
        for the same seed once ``done``), usable by every plot. The initial set and
        the incumbent are simulated once more, for the record's margins (and a robust
        incumbent validated, over ``threads`` OpenMP threads: Ctrl-C in it leaves the
        record without it, ``validation`` None and the message saying so).
        failure: the first failed simulation's message, if any; seconds: the run's wall time."""
        record = _core.optimize_record(self._core, self._problem, failure or "", seconds, threads)
        return OptimizeResult(record, initial=initial)

    def save_checkpoint(self, path: str | os.PathLike) -> None:
        """Write the optimiser's whole state to ``path`` (atomically: the old file or the new,
        whole), with the fingerprint of this run (see :func:`optimize`'s ``checkpoint``).
        A batch asked but not yet told is asked again by the resumed optimiser."""
        _checkpoint_file(path, self).write(self._core)

    @classmethod
    def resume(cls, path: str | os.PathLike, scenario: Scenario, method: str | None = None, *,
               seed: int | None = None, bounds: Mapping[str, Sequence[float]] | None = None,
               max_steps: int | None = None, **options: Any) -> "Optimizer":
        """The optimiser that ``Optimizer(scenario, method, ...)`` with the same arguments makes,
        restored from the checkpoint at ``path`` (written by :meth:`save_checkpoint` or
        ``optimize(..., checkpoint=path)``). Raises ValueError (a ``CheckpointError`` when the
        file is corrupt or made for another run, naming what differs) if it cannot."""
        opt = cls(scenario, method, seed=seed, bounds=bounds, max_steps=max_steps, **options)
        if not _checkpoint_file(path, opt).resume(opt._core):
            raise ValueError(f"checkpoint = {os.fspath(path)}: no such file")
        return opt

    wants_gradients = property(lambda self: self._core.wants_gradients,
                               doc="True when the pending batch needs its gradients (method \"hybrid\"'s "
                                   "local phase): evaluate() it, which hands them over, then tell().")

    def evaluate(self, candidates: np.ndarray, threads: int | None = None) -> tuple[np.ndarray, np.ndarray, list]:
        """Simulate candidates in parallel: (fitness, violation, error messages). When
        :attr:`wants_gradients`, ``candidates`` must be the pending batch: each is one
        sensitivity run (one simulation of the budget) and its gradients go to the
        optimiser, so that the tell() that follows completes the step."""
        X = np.atleast_2d(np.asarray(candidates, dtype=float))
        if self.wants_gradients:
            fitness, violation, errors, _seconds = _core.evaluate_gradients(self._core, self._problem, X, threads)
            return fitness, violation, errors
        return self._problem.evaluate_batch(X, threads)

    def __repr__(self) -> str:
        return (f"swarmc.Optimizer({self.method!r}, free={self.names}, generations={self.generations}, "
                f"evaluations={self.evaluations}, done={self.done})")


def optimize(
    scenario: Scenario,
    method: str | None = None,
    *,
    seed: int | None = None,
    bounds: Mapping[str, Sequence[float]] | None = None,
    callback: Callable[[dict], Any] | None = None,
    progress: bool | None = None,
    threads: int | None = None,
    max_steps: int | None = None,
    executor: Any = None,
    chunk_size: int | None = None,
    timeout: float | None = None,
    checkpoint: str | os.PathLike | None = None,
    robust: Mapping[str, Any] | bool | None = None,
    **options: Any,
) -> OptimizeResult:
    """Minimise the swarm's total fuel over the free potential parameters.

    method: ``"ga"`` (real-coded GA, the default), ``"paper-ga"`` (the
    paper's binary GA) or ``"hybrid"`` (the ga for ``ga_fraction`` of the
    budget, then NLopt's SLSQP with exact gradients, docs/model.md#model-sensitivities,
    from its best distinct points, ``local_runs`` at most, ``local_parallel``
    of them side by side; each gradient point is one sensitivity run and one
    simulation of the budget, each local generation the searches' points;
    the searches' best ``local_parallel`` points are then simulated plainly,
    so ``fun`` is a plain simulation's like every method's;
    not with ``robust``); default: the scenario's
    ``[optimizer] method``.
    seed: the random seed (default: the scenario's). bounds: the free
    parameters, ``{name: (lower, upper)}`` (replaces the scenario's
    ``[optimizer.bounds]``; the initial set, the scenario's own values, must
    lie inside). options: the method's options (``population``, ``bits``,
    ``mutation_rate``, ``elitism``, ``max_generations``, ``tolerance``,
    ``ga_fraction``, ``local_runs``, ``local_parallel``, ``max_evaluations``), overriding the scenario's ``[optimizer]`` table.
    callback(record) is called after every generation with its history
    record; returning False stops the run. progress: a tqdm bar (default:
    when stderr is a terminal; else log lines, :mod:`swarmc.progress`). threads: OpenMP threads (default:
    OMP_NUM_THREADS). Ctrl-C stops the run within a fraction of a second,
    in the middle of a generation too (its batch is dropped, as a checkpoint
    would), and returns the best so far (``message`` says so); Ctrl-C in a
    robust run's final validation returns the result without it
    (``validation`` None, ``message`` ending "; validation interrupted (Ctrl-C)").

    executor: a ``concurrent.futures.Executor`` or a ``dask.distributed.Client``
    that evaluates each generation in chunks of ``chunk_size`` candidates
    (default :data:`swarmc.executors.DEFAULT_CHUNK_SIZE`), ``threads`` OpenMP
    threads each on its worker; the same seed gives the same history as
    without. A chunk that raises fails its candidates; a lost scheduler
    raises :class:`swarmc.executors.SchedulerLost` with the best so far as
    its ``result`` (see :mod:`swarmc.executors`), and so does a closed client
    or cluster; timeout: seconds to wait for each chunk (None: no limit),
    past which :class:`swarmc.executors.ChunkTimeout` (a SchedulerLost) is
    raised the same way. Ctrl-C while a generation is out keeps the best so
    far, the message naming the generation cut short.
    checkpoint: a file for the optimiser's whole state, written atomically
    after every generation; when it exists at the start and was made for the
    same run (scenario, method, options, seed, integration settings, swarmc
    version), the run resumes from it and ends with the result an
    uninterrupted run gives (the wall times apart); made for another run, it
    is refused with a ``CheckpointError`` (a ValueError) naming what differs.
    robust: robust optimisation under the scenario's ``[uncertainty]``
    (docs/model.md#model-uncertainty): a dict of ``[optimizer.robust]`` keys
    (``objective`` "mean", "quantile" or "cvar", ``alpha``, ``samples``,
    ``chance``, ``validation_samples``) merged over the scenario's table
    (``{}`` or True: the defaults), or False for a nominal run of a scenario
    that has one. Every candidate is simulated on the same training samples;
    ``max_evaluations`` counts those simulations. After the run the optimum
    is validated on an independent ensemble (``OptimizeResult.validation``).
    """
    opt = Optimizer(scenario, method, seed=seed, bounds=bounds, max_steps=max_steps, robust=robust, **options)
    if callback is not None and not callable(callback):
        raise TypeError(f"callback = {callback!r}: expected a callable or None")
    checked_progress(progress)
    _core.check_threads(threads)  # now, not at the first batch
    executor_pool.check_timeout_with(executor, timeout)
    saved = None if checkpoint is None else _checkpoint_file(checkpoint, opt)
    if saved is not None:
        saved.resume(opt._core)
    sc = opt.scenario
    budget = sc.optimizer["max_evaluations"]
    bar = Progress(budget, f"optimize {opt.method}", "simulations", progress, initial=opt.evaluations)
    initial = None
    if bar.bar is not None:
        try:
            initial = simulate(sc, max_steps=max_steps)  # the bar shows the cut
        except _core.SimulationError:
            initial = None  # the run goes on; the record says why the initial set failed

    def on_generation(record: dict):
        best = record["best"]
        fields = {"gen": record["generation"], "best": f"{best:.5g}"}
        if record["best_violation"] != 0:
            fields["cut"] = "infeasible"
        elif initial is not None:  # the bar's; log lines go without (the initial set is not simulated for them)
            fields["cut"] = f"{1 - best / initial.total_fuel:.1%}"
        bar.update(record["evaluations"], **fields)
        if callback is not None:
            return callback(record)
        return True

    t0 = time.perf_counter()
    try:
        evaluator = _core.Evaluator(opt._problem, threads) if executor is None else \
            executor_pool.ExecutorEvaluator(opt, executor, threads=threads, chunk_size=chunk_size,
                                            max_steps=max_steps, timeout=timeout)
        failure = _core.run(opt._core, evaluator, on_generation, saved)
    except executors.SchedulerLost as lost:
        lost.result = opt.result(seconds=time.perf_counter() - t0, initial=initial)
        raise
    except KeyboardInterrupt:
        # Ctrl-C in a generation's batch (the engine stops it and keeps the generations before) or in
        # Python code (the bar, the callback): the run ends with its best so far.
        opt.stop(f"interrupted (Ctrl-C) after generation {opt.generations - 1}" if opt.generations else
                 "interrupted (Ctrl-C) before generation 0 ended")
        failure = ""
    finally:
        bar.close()
    seconds = time.perf_counter() - t0

    return opt.result(failure=failure, seconds=seconds, initial=initial, threads=threads)


def optimize_many(
    scenario: Scenario,
    method: str | None = None,
    *,
    seeds: Sequence[int],
    bounds: Mapping[str, Sequence[float]] | None = None,
    progress: bool | None = None,
    threads: int | None = None,
    max_steps: int | None = None,
    **options: Any,
) -> list[OptimizeResult]:
    """One run a seed, side by side: every round the runs' generations are
    simulated as one parallel batch, so that small generations (paper-ga's
    population of 20) keep every thread busy. Each result is, bit for bit,
    what ``optimize(scenario, method, seed=s, ...)`` returns (but ``seconds``,
    the batch's wall time, which the runs share). method, bounds, max_steps
    and options as :func:`optimize`'s. progress: one bar (or log lines) over
    every run's simulations. Ctrl-C stops every run and returns their best
    so far."""
    if isinstance(seeds, (str, bytes)) or not isinstance(seeds, Sequence) or not seeds:
        raise ValueError(f"seeds = {seeds!r}: expected a non-empty list of seeds")
    checked_progress(progress)
    _core.check_threads(threads)
    opts = [Optimizer(scenario, method, seed=seed, bounds=bounds, max_steps=max_steps, **options) for seed in seeds]
    budget = sum(o.scenario.optimizer["max_evaluations"] for o in opts)
    bar = Progress(budget, f"optimize {opts[0].method} x {len(opts)}", "simulations", progress)

    def on_generation(index: int, record: dict):
        bar.update(sum(o.evaluations for o in opts))
        return True

    t0 = time.perf_counter()
    failures = [""] * len(opts)
    try:
        failures = _core.run_many([o._core for o in opts], _core.Evaluator(opts[0]._problem, threads), on_generation)
    except KeyboardInterrupt:
        for o in opts:
            o.stop(f"interrupted (Ctrl-C) after generation {o.generations - 1}" if o.generations else
                   "interrupted (Ctrl-C) before generation 0 ended")
    finally:
        bar.close()
    seconds = time.perf_counter() - t0
    return [o.result(failure=f, seconds=seconds, threads=threads) for o, f in zip(opts, failures)]


def _configured(scenario, method, seed, bounds, options, robust=None) -> Scenario:
    """The scenario with the keyword overrides merged into its [optimizer] table."""
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario = {scenario!r}: expected a swarmc.Scenario")
    d = scenario.to_dict()
    table = d["optimizer"]
    if method is not None:
        if not isinstance(method, str):
            raise TypeError(f"method = {method!r}: expected a str ({', '.join(METHODS)})")
        table["method"] = method
    if seed is not None:
        table["seed"] = seed
    if bounds is not None:
        if not isinstance(bounds, Mapping):
            raise TypeError(f"bounds = {bounds!r}: expected a dict name -> (lower, upper)")
        table["bounds"] = {k: list(v) if isinstance(v, (tuple, list, np.ndarray)) else v for k, v in bounds.items()}
    for key, value in options.items():
        table[key] = value  # unknown keys and bad values are rejected by the scenario parser
    if robust is False:
        table.pop("robust", None)
    elif robust is True:
        table.setdefault("robust", {})
    elif robust is not None:
        if not isinstance(robust, Mapping):
            raise TypeError(f"robust = {robust!r}: expected a dict of [optimizer.robust] keys, True or False")
        table["robust"] = {**table.get("robust", {}), **robust}
    return Scenario.from_dict(d)


def _checkpoint_file(path, opt: Optimizer):
    """The engine's checkpoint file of opt's run at path (checked like an output file)."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"checkpoint = {path!r}: expected a path (str or os.PathLike)")
    return _core.Checkpoint(os.fspath(path), opt._core, opt._problem)
