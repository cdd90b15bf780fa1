"""Batches and sweeps: many simulations in parallel (OpenMP, the GIL released).

    results = swarmc.simulate_many(sc, params=[{"C_h": 0.4}, {"C_h": 0.6}])
    table = swarmc.sweep(sc, {"C_h": [0.3, 0.5, 0.7], "swarm.count": [10, 20]})

A batch travels as chunks, each a scenario and a matrix of parameter values
(one row a simulation), so that a chunk can be shipped elsewhere as its
scenario's TOML and the matrix.
"""

from __future__ import annotations

import itertools
import os
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from . import _core, executor_pool
from .progress import Progress
from .scenario import Scenario, parameter_names
from .simulation import _OBSERVED, _VERDICT, SOLVER_OPTIONS, SWEEP_OUTPUTS, FailedSimulation, _sweep_row, _wrap_result

__all__ = ["simulate_many", "sweep", "SWEEP_OUTPUTS"]

# simulate()'s solver options, which every run of a batch takes.
_OPTIONS = SOLVER_OPTIONS


def simulate_many(
    scenario: Scenario | Sequence[Scenario],
    params: Sequence[Mapping[str, float]] | None = None,
    *,
    threads: int | None = None,
    progress: bool = False,
    executor: Any = None,
    chunk_size: int | None = None,
    timeout: float | None = None,
    **options: Any,
) -> list:
    """Simulate many parameter sets (or scenarios) in parallel, in input order.

    scenario: one :class:`Scenario` with ``params`` a list of
    ``{name: value}`` dicts (one simulation each, as ``simulate(scenario,
    params=...)``), or a list of scenarios (``params`` None, or one dict a
    scenario). threads: OpenMP threads (default: OMP_NUM_THREADS). options:
    :func:`swarmc.simulate`'s (rtol, atol, outputs, integrator,
    linear_solver, max_steps, pair_search, pair_tolerance, obstacle_search,
    obstacle_tolerance), for every run.
    progress: a tqdm bar. executor: a ``concurrent.futures.Executor`` or a
    ``dask.distributed.Client`` that runs the batch in chunks of
    ``chunk_size`` simulations (default
    :data:`swarmc.executors.DEFAULT_CHUNK_SIZE`), ``threads`` OpenMP threads
    each on its worker (see :mod:`swarmc.executors`); the results are the
    same bits as without (the series travel back with them). timeout: seconds
    to wait for each chunk (None: no limit; only with an executor); past it
    :class:`swarmc.executors.ChunkTimeout` is raised.

    Each entry is a :class:`SimulationResult`, bit for bit what
    :func:`swarmc.simulate` gives whatever the thread count, or, when that
    simulation failed (an invalid parameter value, a failed integration), a
    :class:`FailedSimulation` whose ``error`` says why: a failure never stops
    the others. Test with ``r.failed``. Unknown parameter names, wrong types
    and bad options raise at once.
    """
    scenarios, param_sets = _batch_inputs(scenario, params)
    return _run(scenarios, param_sets, threads, progress, options, executor, chunk_size, timeout=timeout)


def sweep(
    scenario: Scenario,
    grid: Mapping[str, Iterable] | Sequence[Mapping[str, Any]],
    *,
    progress: bool | None = None,
    threads: int | None = None,
    executor: Any = None,
    chunk_size: int | None = None,
    timeout: float | None = None,
    **options: Any,
):
    """Run a grid (or a list of points) and tabulate inputs and outputs.

    grid: ``{key: values}``, every combination in order (the last key
    varying fastest), or a list of points ``[{key: value}, ...]``. A key is a
    parameter name (``"C_h"``, ``"u_x"``: see :func:`parameter_names`, as
    ``simulate(params=...)``) or a dotted scenario key (``"swarm.count"``,
    ``"simulation.t_final"``, ``"potential.r"``: as :meth:`Scenario.replace`
    and ``swarmc_cli --set``). options: :func:`swarmc.simulate`'s, for every
    run; threads, progress, executor, chunk_size, timeout: as :func:`simulate_many`
    (on an executor only each point's outputs travel back).

    Returns a pandas.DataFrame, one row a point in order: the input columns,
    then ``total_fuel``, ``total_delta_v``, ``min_separation``,
    ``min_clearance``, ``formation_error``, ``max_craft_delta_v``, a
    ``<constraint>_margin`` column a constraint (``min_separation_margin``,
    ``min_clearance_margin``, ``formation_tolerance_margin``,
    ``max_craft_delta_v_margin``, ``max_lost_margin``: >= 0 holds, NaN when not set),
    ``violation``, ``feasible``, ``steps``, ``seconds`` (the integration's
    wall time) and ``error`` (None, or why that point failed: its outputs
    are then NaN).
    """
    import pandas as pd

    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario = {scenario!r}: expected a swarmc.Scenario")
    points = _points(grid)
    runs = []
    built: dict = {}  # one scenario per set of scenario-key values, so that its runs share a chunk
    for point in points:
        keys = {k: v for k, v in point.items() if not _is_parameter(k)}
        cache_key = repr(sorted(keys.items()))
        if cache_key not in built:
            built[cache_key] = _apply_scenario_keys(scenario, keys)
        runs.append((built[cache_key], {k: v for k, v in point.items() if _is_parameter(k)}))
    outputs = _run([sc for sc, _ in runs], [p for _, p in runs], threads, progress, options, executor, chunk_size,
                   kind="summarise", timeout=timeout)
    rows = [dict(point, **row) for point, row in zip(points, outputs)]
    columns = list(dict.fromkeys(k for point in points for k in point))
    succeeded = [row for row in outputs if row["error"] is None]
    margin_columns = [k for k in (succeeded[0] if succeeded else {}) if k.endswith("_margin")]
    ordered = columns + list(_OBSERVED) + margin_columns + list(_VERDICT)
    return pd.DataFrame(rows, columns=ordered)


# --- internals --------------------------------------------------------------

def _batch_inputs(scenario, params):
    if isinstance(scenario, Scenario):
        if params is None:
            params = [{}]
        params = list(params)
        return [scenario] * len(params), params
    scenarios = list(scenario)
    if not all(isinstance(s, Scenario) for s in scenarios):
        raise TypeError(f"scenario = {scenario!r}: expected a swarmc.Scenario or a list of them")
    if params is None:
        return scenarios, [{}] * len(scenarios)
    params = list(params)
    if len(params) != len(scenarios):
        raise ValueError(f"params has {len(params)} entries: expected one a scenario ({len(scenarios)})")
    return scenarios, params


def _chunks(scenarios, param_sets, size):
    """(scenario, names, rows, input indices) chunks of at most `size` runs,
    grouping runs of one scenario and one set of parameter names."""
    groups: dict = {}
    known = set(parameter_names())
    for index, (sc, p) in enumerate(zip(scenarios, param_sets)):
        if not isinstance(p, Mapping):
            raise TypeError(f"params[{index}] = {p!r}: expected a dict of name -> value")
        for name in p:
            if name not in known:
                raise ValueError(f"params[{index}].{name}: unknown parameter (known: {', '.join(parameter_names())})")
        names = tuple(n for n in parameter_names() if n in p)
        groups.setdefault((id(sc), names), (sc, names, []))[2].append(index)
    for sc, names, indices in groups.values():
        for start in range(0, len(indices), size):
            part = indices[start:start + size]
            rows = np.array([[_real(param_sets[i], i, n) for n in names] for i in part], dtype=float)
            yield sc, list(names), rows.reshape(len(part), len(names)), part


def _packed(chunks, size):
    """Consecutive chunks in lists of about `size` runs: one engine call each."""
    calls, runs = [], 0
    for chunk in chunks:
        calls.append(chunk)
        runs += len(chunk[3])
        if runs >= size:
            yield calls
            calls, runs = [], 0
    if calls:
        yield calls


def _real(params, index, name):
    value = params[name]
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"params[{index}].{name} = {value!r}: expected a number")
    return float(value)


_DESC = {"simulate": "simulate", "summarise": "sweep"}  # a batch's name in its progress


def _run(scenarios, param_sets, threads, progress, options, executor=None, chunk_size=None, kind="simulate",
         timeout=None):
    """Every run's SimulationResult or FailedSimulation, in order (kind "simulate"),
    or its sweep row (kind "summarise"), locally or on the executor."""
    unknown = set(options) - set(_OPTIONS)
    if unknown:
        raise TypeError(f"unknown option(s) {', '.join(sorted(unknown))}: expected {', '.join(_OPTIONS)}")
    _core.check_threads(threads)
    executor_pool.check_timeout_with(executor, timeout)
    if executor is not None:
        return _run_on(executor_pool.Pool(executor, timeout), scenarios, param_sets, threads, progress, options,
                       executor_pool.checked_chunk_size(chunk_size), kind)
    # Chunks a few times the thread count: the bar moves and the threads stay busy.
    size = 4 * (threads or os.cpu_count() or 1)
    out: list = [None] * len(scenarios)
    bar = Progress(len(scenarios), _DESC[kind], "runs", progress)
    try:
        for calls in _packed(_chunks(scenarios, param_sets, size), size):
            outcomes = _core.simulate_many([(sc._core, names, rows) for sc, names, rows, _ in calls],
                                           threads=threads, **options)
            indices = [i for *_, part in calls for i in part]
            for i, (core, ran, error) in zip(indices, outcomes):
                out[i] = (_wrap_result(core, ran, options) if core is not None
                          else FailedSimulation(error, scenarios[i], param_sets[i]))
            bar.update(bar.done + len(indices))
    finally:
        bar.close()
    return out if kind == "simulate" else [_sweep_row(r) for r in out]


def _run_on(pool, scenarios, param_sets, threads, progress, options, size, kind):
    """_run on an executor: every chunk submitted at once, outcomes placed by index."""
    chunks = list(_chunks(scenarios, param_sets, size))
    outcomes = pool.outcomes(executor_pool.simulation_chunks(kind, chunks, options, threads))
    out: list = [None] * len(scenarios)
    bar = Progress(len(scenarios), _DESC[kind], "runs", progress)
    try:
        for (*_, part), outcome in zip(chunks, outcomes):
            if kind == "summarise":
                for i, row in zip(part, outcome["rows"]):
                    out[i] = row
            else:
                for i, result, error in zip(part, outcome["results"], outcome["errors"]):
                    out[i] = result if result is not None else FailedSimulation(error, scenarios[i], param_sets[i])
            bar.update(bar.done + len(part))
    finally:
        bar.close()
    return out




def _is_parameter(key: str) -> bool:
    return "." not in key and key in parameter_names()


def _apply_scenario_keys(scenario: Scenario, keys: Mapping[str, Any]) -> Scenario:
    """The scenario with dotted keys set through Scenario.replace (a key without a
    dot that is no parameter is refused)."""
    if not keys:
        return scenario
    sections: dict = {}
    for key, value in keys.items():
        parts = key.split(".")
        if len(parts) < 2 or not all(parts):
            raise ValueError(f"{key} = {value!r}: expected a parameter name ({', '.join(parameter_names())}) "
                             "or a dotted scenario key such as swarm.count")
        at = sections
        for part in parts[:-1]:
            at = at.setdefault(part, {})
        at[parts[-1]] = value.item() if isinstance(value, np.generic) else value
    return scenario.replace(**sections)


def _points(grid) -> list[dict]:
    if isinstance(grid, Mapping):
        keys = list(grid)
        values = [list(grid[k]) for k in keys]
        return [dict(zip(keys, combo)) for combo in itertools.product(*values)]
    points = [dict(p) for p in grid]
    if not all(isinstance(p, Mapping) for p in grid):
        raise TypeError(f"grid = {grid!r}: expected a dict key -> values or a list of points")
    return points
