"""The outcome of an optimisation: :class:`OptimizeResult`, built from the
engine's record (:func:`swarmc.optimize`, :meth:`swarmc.Optimizer.result`),
with its JSON save/load and pickling.
"""

from __future__ import annotations

import functools
import json
import math
import os
from typing import Any, Mapping

import numpy as np

from . import _core
from .renamed import Statistics
from .scenario import Scenario
from .simulation import SimulationResult, _html_table, fuel_unit, simulate

__all__ = ["OptimizeResult"]


class OptimizeResult:
    """The outcome of :func:`optimize` (or :meth:`Optimizer.result`).

    Every key of its record (:meth:`to_dict`, the same keys as ``swarmc_cli
    optimize --json``: one serialisation, in the engine) is an attribute:
    ``x`` (dict name -> value) and ``fun`` (its total fuel, by the
    scenario's metric), ``feasible`` and ``violation`` (docs/model.md#model-optimisation),
    ``margins`` (the optimum's margin a constraint, >= 0 holds),
    ``initial_fuel``, ``initial_violation``, ``initial_margins`` and
    ``initial_failure`` (the scenario's own parameters; the fuel is None and
    the failure a message when their simulation failed), ``method``,
    ``seed``, ``options`` (each optimiser option as the scenario set it, None
    for the method's default), ``bounds`` (name -> [lower, upper]), ``nfev``
    (simulations), ``ngen`` (generations, the initial one included),
    ``nfail`` (simulations that failed: infeasible, never fatal) and
    ``failure`` (the first one's message), ``converged`` and ``message``
    (why it stopped), and SciPy's ``success`` (feasible) and ``nit``
    (generations after the initial one); ``active_bounds`` (the free
    parameters within 1e-6 of a bound's width of it: name, side, value) and
    ``active_constraints`` (the constraints whose margin is within 1e-3
    times their bound, 1e-6 where it is 0: name, margin; none for a robust
    run, whose chance constraint is what binds), what holds the optimum, ``seconds`` (wall time; NaN after ask/tell),
    ``provenance`` (``swarmc_version``, the ``scenario`` as TOML, the
    ``tolerances``) and ``history``: a list with one record a generation,
    holding the ``best`` fitness of the incumbent so far, its
    ``best_violation`` and ``best_x``, the ``mean`` and ``worst`` over the
    generation's candidates, their number (``candidates``), how many of them
    are ``feasible`` (a count), the ``failed`` simulations, ``evaluations``
    (simulations so far: a repeated candidate is looked up, not simulated
    again) and wall ``seconds``.

    A robust run (``robust=`` or ``[optimizer.robust]``, docs/model.md#model-uncertainty)
    judges each candidate by its training samples: ``fun``, ``initial_fuel``
    and the history's fitnesses are the objective over them, ``margins`` the
    worst sample's, ``nfev`` counts every training simulation. ``robust``
    holds the settings and the optimum's ``training`` statistics; and
    ``validation`` the optimum on the independent validation ensemble:
    ``samples``, ``seed``, ``mean``, ``quantile`` and ``cvar`` (at
    ``alpha``), ``p_violation`` and ``p_violation_interval`` (95 % Wilson),
    ``violating``, ``failed``, ``violations`` (violating samples per
    constraint), the per-sample ``fuel`` and ``violation``, and ``seconds``
    (those simulations are not in ``nfev``). Both are None for a nominal run.

    ``scenario`` is the scenario with ``x`` set; :attr:`result` and
    :attr:`initial` are simulated when first read. A result pickles,
    deep-copies, and saves to JSON (:meth:`save`, :meth:`load`).
    """

    def __init__(self, record: Mapping[str, Any], *, initial: SimulationResult | None = None,
                 result: SimulationResult | None = None):
        self._record = dict(record)
        # A record written before these keys: read as holding nothing (it did not look).
        for key in ("active_bounds", "active_constraints"):
            self._record.setdefault(key, [])
        # Statistics records read their keys of before the rename too (renamed.py).
        if self._record.get("validation"):
            self._record["validation"] = Statistics(self._record["validation"])
        robust = self._record.get("robust")
        if robust and robust.get("training"):
            self._record["robust"] = dict(robust, training=Statistics(robust["training"]))
        self.__dict__.update(self._record)
        self._initial_scenario = Scenario.from_toml(self.provenance["scenario"], "<optimisation record>")
        self._max_steps = self.provenance["tolerances"]["max_steps"]
        self.scenario = self._initial_scenario.with_parameters(self.x) if self.x else self._initial_scenario
        if initial is not None:
            self.__dict__["initial"] = initial
        if result is not None:
            self.__dict__["result"] = result

    @functools.cached_property
    def initial(self) -> SimulationResult:
        """The :class:`SimulationResult` of the scenario's own parameters (simulated on first use;
        raises SimulationError when that simulation fails: see ``initial_failure``)."""
        return simulate(self._initial_scenario, max_steps=self._max_steps)

    @functools.cached_property
    def result(self) -> SimulationResult | None:
        """The :class:`SimulationResult` of ``x`` with the scenario's output samples
        (simulated on first use); None if no simulation succeeded."""
        if not math.isfinite(self.violation):
            return None
        return simulate(self.scenario, max_steps=self._max_steps)

    @property
    def success(self) -> bool:
        """SciPy's name: True when the optimum meets every constraint (``feasible``).
        Whether the method's own stopping test ended the run is ``converged``; why, ``message``."""
        return bool(self.feasible)

    @property
    def nit(self) -> int:
        """SciPy's name: the generations after the initial one (``ngen - 1``), as
        ``scipy.optimize.differential_evolution`` counts its iterations."""
        return max(0, int(self.ngen) - 1)

    @property
    def cut(self) -> float:
        """Fraction of the initial set's fuel saved: 1 - fun / initial_fuel (NaN if the initial set
        failed). In a robust run both are the training objective (``cut_against`` says which): the
        initial set's over the same training samples, not its nominal fuel."""
        if self.initial_fuel is None:
            return math.nan
        return 1.0 - self.fun / self.initial_fuel

    @property
    def cut_against(self) -> str:
        """What ``cut`` compares: the initial set's fuel, or in a robust run its training objective."""
        robust = self.get("robust")
        if robust:
            return f"the initial set's training {robust['objective']} over {robust['samples']} samples"
        return "the initial set's fuel"

    def history_array(self, key: str) -> np.ndarray:
        """One history field over the generations, e.g. ``history_array("best")``."""
        return np.array([h[key] for h in self.history])

    def to_dataframe(self):
        """The history as a pandas.DataFrame, one row a generation (index ``generation``):
        its record's fields, the incumbent's parameters as ``best_<name>`` columns."""
        import pandas as pd

        rows = []
        for h in self.history:
            row = {k: v for k, v in h.items() if k != "best_x"}
            best_x = h.get("best_x") or {}
            row.update({f"best_{name}": value for name, value in best_x.items()})
            rows.append(row)
        if not rows:  # no generation yet (stopped before the first ended)
            return pd.DataFrame(columns=["candidates", "evaluations", "best", "best_violation", "mean", "worst",
                                         "feasible", "failed", "seconds"],
                                index=pd.Index([], name="generation"))
        return pd.DataFrame(rows).set_index("generation")

    def validation_dataframe(self):
        """A robust run's validation samples (None for a nominal run), one row a sample: fuel and violation."""
        if not self.get("validation"):
            return None
        import pandas as pd

        v = self.validation
        frame = pd.DataFrame({"fuel": np.asarray(v["fuel"], float), "violation": np.asarray(v["violation"], float)})
        frame.index.name = "sample"
        return frame

    def to_dict(self) -> dict:
        """The record (the keys of ``swarmc_cli optimize --json``), JSON-ready: inf and NaN become None."""
        return _json_safe(self._record)

    def save(self, path: str | os.PathLike) -> None:
        """Write the record as JSON; inf and NaN stay (as Python's json writes them), so that
        :meth:`load` gives the same values back."""
        text = json.dumps(_plain(self._record), indent=1, allow_nan=True)
        _core.write_file(os.fspath(path), text.encode())  # whole or not at all

    @classmethod
    def load(cls, path: str | os.PathLike) -> "OptimizeResult":
        """Read a result written by :meth:`save` (or a ``to_dict()``/``--json`` file)."""
        with open(path, encoding="utf-8") as f:
            record = json.load(f)
        for key in ("fun", "violation"):  # a strict JSON file holds a failed run's inf as null
            if record.get(key) is None:
                record[key] = math.inf
        return cls(record)

    def __reduce__(self):
        cached = {k: self.__dict__[k] for k in ("initial", "result") if k in self.__dict__}
        return (_restore_optimize_result, (self._record, cached))

    def _headline(self) -> list[tuple[str, str]]:
        cut = "initial set failed" if self.initial_fuel is None else f"{self.cut:.1%}"
        unit = fuel_unit(self._initial_scenario.simulation["fuel_metric"])
        cut = cut if self.initial_fuel is None else f"{cut} (against {self.cut_against})"
        rows = [("method", f"{self.method} (seed {self.seed})"), ("fuel", f"{self.fun:.8g} {unit}"), ("cut", cut),
                ("feasible", f"{self.feasible} (violation {self.violation:.3g})"),
                ("simulations", f"{self.nfev} in {self.ngen} generations, {self.nfail} failed"),
                ("stopped", self.message)]
        if self.get("robust"):
            rows.insert(2, ("robust", f"{self.robust['objective']} over {self.robust['samples']} samples, "
                                      f"chance {self.robust['chance']:g}"))
        if self.get("validation"):
            v = self.validation
            lo, hi = v["p_violation_interval"]
            rows.append(("validation", f"{v['samples']} samples: mean {v['mean']:.6g} {unit}, "
                                       f"P(violation) {v['p_violation']:.3g} [{lo:.3g}, {hi:.3g}]"))
        if self.active_bounds:
            rows.append(("at a bound", ", ".join(f"{b['name']} ({b['side']})" for b in self.active_bounds)))
        if self.active_constraints:
            rows.append(("on a constraint", ", ".join(f"{a['name']} (margin {a['margin']:.3g})"
                                                       for a in self.active_constraints)))
        return rows + [(k, f"{v:.6g}") for k, v in self.x.items()]

    def get(self, key: str, default: Any = None) -> Any:
        """A record key, or default when the record has none (an older record may lack ``robust``)."""
        return self._record.get(key, default)

    def _repr_html_(self) -> str:
        return _html_table("OptimizeResult", self._headline())

    def __repr__(self) -> str:
        xs = ", ".join(f"{k}={v:.6g}" for k, v in self.x.items())
        cut = "initial set failed" if self.initial_fuel is None else f"{self.cut:.1%}"
        v = self.get("validation")
        checked = "" if not v else f", validation_p_violation={v['p_violation']:.3g}"
        return (f"OptimizeResult(method={self.method!r}, fun={self.fun:.6g}, cut={cut}, "
                f"feasible={self.feasible}, nfev={self.nfev}, ngen={self.ngen}, converged={self.converged}"
                f"{checked}, x={{{xs}}}, message={self.message!r})")


def _restore_optimize_result(record, cached):
    return OptimizeResult(record, **cached)


def _plain(v):
    """Plain Python values: numpy arrays and tuples as lists."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def _json_safe(v):
    """Plain values with inf and NaN as None, as JSON has no such numbers."""
    v = _plain(v)
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, dict):
        return {k: _json_safe(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_json_safe(x) for x in v]
    return v
