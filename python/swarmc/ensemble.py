"""Ensembles: a scenario's dispersions sampled and simulated (docs/model.md#model-uncertainty).

    sc = swarmc.Scenario.paper().replace(uncertainty={"samples": 256, "launch_position": 0.02,
                                                      "obstacle_position": 0.5, "obstacle_velocity": 0.02})
    e = swarmc.ensemble(sc)
    e.mean, e.quantile(0.9), e.cvar(0.9), e.p_violation, e.p_violation_interval
    swarmc.simulate(e.scenario(3))      # row 3, bit for bit

Every statistic is the engine's (statistics.hpp), computed over the finite
fuels: a failed sample has NaN fuel (and NaN ``lost``), and counts as violating.
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, Mapping

import numpy as np

from . import _core, executor_pool
from .progress import Progress, checked_progress
from .scenario import Scenario
from .simulation import OBSERVABLES, SOLVER_OPTIONS

__all__ = ["ensemble", "EnsembleResult"]

# Each sample's fuel, delta-v and violation, and every observable (the engine's table).
_PER_SAMPLE = ("fuel", "delta_v", "violation") + tuple(o["name"] for o in OBSERVABLES)
# simulate()'s options but outputs: an ensemble keeps no series.
_OPTIONS = tuple(k for k in SOLVER_OPTIONS if k != "outputs")


def ensemble(
    scenario: Scenario,
    *,
    samples: int | None = None,
    seed: int | None = None,
    params: Mapping[str, float] | None = None,
    threads: int | None = None,
    progress: bool | None = None,
    executor: Any = None,
    chunk_size: int | None = None,
    timeout: float | None = None,
    **options: Any,
) -> "EnsembleResult":
    """Simulate samples 0..S-1 of the scenario's ``[uncertainty]`` in parallel.

    samples, seed: the ensemble's size and seed (default: the table's).
    params: ``{name: value}`` set on the scenario before sampling (as
    ``simulate(params=...)``). options: :func:`swarmc.simulate`'s rtol,
    atol, integrator, linear_solver, max_steps, pair_search,
    pair_tolerance (no output samples are kept: each row's fuel and margins
    are those ``simulate(e.scenario(s))`` reports). threads: OpenMP threads
    (default OMP_NUM_THREADS); the rows are the same bits at any count.
    progress: a tqdm bar (default: on a terminal; else log lines,
    :mod:`swarmc.progress`). A failed sample never stops the others (its
    ``errors`` entry says why). Ctrl-C stops the ensemble (KeyboardInterrupt).
    executor: a ``concurrent.futures.Executor`` or a
    ``dask.distributed.Client`` (:mod:`swarmc.executors`): the samples travel
    in chunks of ``chunk_size`` (default
    :data:`swarmc.executors.DEFAULT_CHUNK_SIZE`), run with ``threads`` OpenMP
    threads each on their worker, and come back as rows whose statistics are
    computed here, once: the same result, bit for bit, as locally (but
    ``seconds``). A chunk that raised fails its samples with its message.
    timeout: seconds to wait for each chunk (None: no limit; only with an
    executor); past it :class:`swarmc.executors.ChunkTimeout` is raised.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario = {scenario!r}: expected a swarmc.Scenario")
    unknown = set(options) - set(_OPTIONS)
    if unknown:
        raise TypeError(f"unknown option(s) {', '.join(sorted(unknown))}: expected {', '.join(_OPTIONS)}")
    checked_progress(progress)
    _core.check_threads(threads)
    executor_pool.check_timeout_with(executor, timeout)
    bar = Progress(samples or (scenario.uncertainty or {}).get("samples", 0), "ensemble", "samples", progress)

    def report(done: int, total: int) -> None:
        bar.update(done, total)

    try:
        if executor is not None:
            d, *_ = executor_pool.ensemble(executor, scenario, samples=samples, seed=seed, params=params,
                                           threads=threads, chunk_size=chunk_size, options=options, progress=report,
                                           timeout=timeout)
        else:
            d = _core.ensemble(scenario._core, samples=samples, seed=seed, params=params, threads=threads,
                               progress=report, **options)
    finally:
        bar.close()
    return EnsembleResult(d)


class EnsembleResult:
    """An ensemble's per-sample outcomes (numpy arrays of S) and their statistics.

    Attributes: ``fuel``, ``delta_v``, ``violation``, ``feasible``, one
    array per observable (:data:`swarmc.simulation.OBSERVABLES`:
    ``min_separation``, ``min_clearance``, ``formation_error``,
    ``max_craft_delta_v``, ``lost``: craft lost under collisions model
    "lose", 0 under "none"), ``margins``
    (constraint -> array; NaN where not set or failed), ``errors`` (None or
    why a sample failed), ``samples``, ``seed``, ``params``, ``mean``,
    ``std``, ``p_violation`` with ``p_violation_interval`` (95 % Wilson),
    ``violations`` (constraint -> count), ``failed``, ``seconds``; methods
    :meth:`quantile`, :meth:`cvar`, :meth:`scenario`, :meth:`to_dataframe`.
    """

    def __init__(self, d: Mapping[str, Any]):
        self._d = dict(d)
        # Files written before a column (lost, max_craft_delta_v): its values are unknown.
        for key in _PER_SAMPLE:
            self._d.setdefault(key, [None] * len(d["fuel"]))
        for key in _PER_SAMPLE:
            self._d[key] = np.asarray([np.nan if v is None else v for v in self._d[key]], dtype=float)
        self._d["feasible"] = np.asarray(d["feasible"], dtype=bool)
        self._d["margins"] = {k: np.asarray([np.nan if x is None else x for x in v], dtype=float)
                              for k, v in d["margins"].items()}
        self._d["error"] = [None if e is None else str(e) for e in d["error"]]
        self._d["p_violation_interval"] = tuple(float(x) for x in d["p_violation_interval"])
        self._nominal = None

    # --- per sample -------------------------------------------------------------
    fuel = property(lambda self: self._d["fuel"], doc="Total fuel of each sample (NaN: failed).")
    delta_v = property(lambda self: self._d["delta_v"], doc="Total delta-v of each sample [m/s].")
    violation = property(lambda self: self._d["violation"], doc="Constraint violation of each sample (inf: failed).")
    feasible = property(lambda self: self._d["feasible"], doc="Whether each sample meets every constraint.")
    margins = property(lambda self: dict(self._d["margins"]), doc="Constraint -> each sample's margin (>= 0 holds).")
    errors = property(lambda self: list(self._d["error"]), doc="None, or why each sample failed.")

    # --- the ensemble -----------------------------------------------------------
    samples = property(lambda self: int(self._d["samples"]), doc="Number of samples S.")
    seed = property(lambda self: int(self._d["seed"]), doc="The ensemble's seed.")
    params = property(lambda self: dict(self._d["params"]), doc="The parameters set before sampling.")
    mean = property(lambda self: float(self._d["mean"]), doc="Mean fuel over the finite samples.")
    std = property(lambda self: float(self._d["std"]), doc="Sample standard deviation of the fuel (ddof = 1).")
    p_violation = property(lambda self: float(self._d["p_violation"]),
                           doc="Fraction of samples that violate a constraint or failed.")
    p_violation_interval = property(lambda self: self._d["p_violation_interval"],
                                    doc="95 % Wilson interval (lower, upper) of p_violation.")
    violations = property(lambda self: dict(self._d["violations"]),
                          doc="Constraint -> number of samples violating it (failed samples: ``failed``).")
    failed = property(lambda self: int(self._d["failed"]), doc="Number of failed samples.")
    seconds = property(lambda self: float(self._d["seconds"]), doc="Wall time of the batch [s].")

    def quantile(self, q: float) -> float:
        """The q-quantile of the fuel (numpy's default linear interpolation)."""
        return _core.stat_quantile(self.fuel, _real("q", q))

    def cvar(self, alpha: float) -> float:
        """CVaR_alpha of the fuel: the mean of the worst (1 - alpha) fraction of the samples."""
        return _core.stat_cvar(self.fuel, _real("alpha", alpha))

    @property
    def nominal(self) -> Scenario:
        """The scenario that was sampled: its parameters set, its ``[uncertainty]`` the ensemble's."""
        if self._nominal is None:
            self._nominal = Scenario.from_toml(self._d["provenance"]["scenario"], "ensemble provenance")
        return self._nominal

    def scenario(self, s: int) -> Scenario:
        """Sample s as a deterministic Scenario: simulating it gives row s exactly."""
        if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or not 0 <= s < self.samples:
            raise ValueError(f"s = {s!r}: expected a sample index in [0, {self.samples})")
        return Scenario._wrap(_core.sample_scenario(self.nominal._core, int(s)))

    def to_dataframe(self):
        """A pandas.DataFrame, one row a sample (index ``sample``): fuel, delta_v, violation,
        feasible, one column per observable (the observable table's names), each constraint's
        margin (``<constraint>_margin``) and the error (None where the sample ran)."""
        import pandas as pd

        columns = {key: self._d[key] for key in _PER_SAMPLE}
        columns["feasible"] = self._d["feasible"]
        columns.update({f"{k}_margin": v for k, v in self._d["margins"].items()})
        columns["error"] = list(self._d["error"])
        return pd.DataFrame(columns, index=pd.RangeIndex(self.samples, name="sample"))

    # --- persistence ----------------------------------------------------------
    def to_dict(self) -> dict:
        """The ensemble as ``swarmc_cli ensemble --json`` writes it (lists, numbers, provenance)."""
        d = dict(self._d)
        for key in _PER_SAMPLE:
            d[key] = d[key].tolist()
        d["feasible"] = d["feasible"].tolist()
        d["margins"] = {k: v.tolist() for k, v in d["margins"].items()}
        d["error"] = list(d["error"])
        d["p_violation_interval"] = list(d["p_violation_interval"])
        return json.loads(json.dumps(d))  # a deep copy of plain objects

    def save(self, path: str | os.PathLike) -> None:
        """Write the ensemble as JSON (NaN and Infinity as Python's json writes them), whole or not at all."""
        _core.write_file(os.fspath(path), json.dumps(self.to_dict(), indent=1).encode())

    @classmethod
    def load(cls, path: str | os.PathLike) -> "EnsembleResult":
        """Read an ensemble written by :meth:`save` or ``swarmc_cli ensemble --json``."""
        with open(path, encoding="utf-8") as f:
            return cls(json.load(f))

    def __reduce__(self):
        return (EnsembleResult, (self.to_dict(),))

    def __repr__(self) -> str:
        lo, hi = self.p_violation_interval
        return (f"EnsembleResult(samples={self.samples}, seed={self.seed}, mean={self.mean:.6g}, "
                f"std={self.std:.3g}, quantile_90={self.quantile(0.9):.6g}, cvar_90={self.cvar(0.9):.6g}, "
                f"p_violation={self.p_violation:.3g} [{lo:.3g}, {hi:.3g}], failed={self.failed})")



def _per_sample(name: str, doc: str) -> property:
    return property(lambda self: self._d[name], doc=doc)


# One array per observable, as the table describes it.
for _o in OBSERVABLES:
    setattr(EnsembleResult, _o["name"], _per_sample(
        _o["name"], f"Each sample's {_o['label']}: {_o['description']}" + (f" [{_o['unit']}]" if _o["unit"] else "")
        + " (NaN: failed)."))
del _o


def _real(key: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) or \
            not math.isfinite(value):
        raise TypeError(f"{key} = {value!r}: expected a finite number")
    return float(value)
