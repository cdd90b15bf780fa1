"""Simulation: the CVODES integration and its observables (docs/model.md#model-fuel and #model-observables)."""

from __future__ import annotations

import functools
import io
import html
import json
import math
import os
from typing import Any, Mapping, NamedTuple, Sequence

import numpy as np

from . import _core
from .scenario import Scenario

__all__ = ["simulate", "SimulationResult", "FailedSimulation", "Loss"]

# The series a result holds, saved and pickled with it.
_SERIES = ("t", "positions", "velocities", "work", "delta_v", "fuel")


def fuel_unit(fuel_metric: str) -> str:
    """The unit of a total fuel: J for the work metric, kg m/s for delta-v."""
    return "J" if fuel_metric == "work" else "kg m/s"


class Loss(NamedTuple):
    """A craft lost under collisions model ``"lose"`` (docs/model.md#model-collisions):
    ``craft`` touched obstacle ``other`` (``cause == "obstacle"``) or craft
    ``other`` (``cause == "craft"``) at ``time`` [s], at ``position`` (3,)."""

    craft: int
    time: float
    cause: str
    other: int
    position: np.ndarray

    @classmethod
    def of(cls, value) -> "Loss":
        """A Loss from itself, or from its summary dict (``craft``, ``time``, ``cause``, ``other``, ``position``)."""
        if isinstance(value, Loss):
            return value
        return cls(int(value["craft"]), float(value["time"]), str(value["cause"]), int(value["other"]),
                   np.asarray(value["position"], dtype=float))

    def to_dict(self) -> dict:
        """The summary's form: plain numbers and a list for the position."""
        return {"craft": self.craft, "time": self.time, "cause": self.cause, "other": self.other,
                "position": [float(x) for x in self.position]}

    def __repr__(self) -> str:
        x, y, z = (float(c) for c in self.position)
        return (f"Loss(craft={self.craft}, time={self.time:.9g} s, cause={self.cause!r}, other={self.other}, "
                f"position=({x:.6g}, {y:.6g}, {z:.6g}))")


class SimulationResult:
    """What one simulation measured; arrays are numpy.

    Series at the output times: ``t`` (T,), ``positions`` and ``velocities``
    (T, N, 3), ``fuel`` (by the scenario's metric), ``work`` and ``delta_v``
    (T, N, cumulative per craft). The summary at t_final, every key of
    :meth:`summary` as an attribute: ``total_fuel`` (by ``fuel_metric``),
    ``total_work``, ``total_delta_v``, ``fuel_per_craft``,
    ``delta_v_per_craft``, ``final_positions``, ``final_velocities``,
    ``min_separation`` (inf with one craft; ``min_separation_time``,
    ``min_separation_pair``), ``min_clearance`` (inf without obstacles;
    ``min_clearance_time``, ``min_clearance_craft_obstacle``),
    ``formation_error`` (over the survivors), ``max_craft_delta_v``,
    ``collision_model``, ``lost`` (a list of :class:`Loss`, in the order of
    the losses; empty under model ``"none"``), ``survivors`` (the craft still
    flying at t_final), ``violation``, ``feasible``,
    ``margins`` (each constraint's margin by its ``[constraints]`` key,
    >= 0 holds, None when not set), ``provenance`` (``swarmc_version``, the
    ``scenario`` as TOML, the ``tolerances``) and the solver's ``stats``.
    ``scenario`` is the :class:`Scenario` that ran (params applied).

    A result pickles, deep-copies, and saves to an ``.npz`` file
    (:meth:`save`, :meth:`load`); a loaded one behaves like a simulated one
    without calling the engine. ``failed`` is False (see
    :class:`FailedSimulation`).
    """

    failed = False
    error = None

    def __init__(self, core: "_core.SimulationResult", scenario: Scenario, *, rtol=None, atol=None,
                 max_steps=None):
        self._core = core
        self.scenario = scenario
        self._solver = (rtol, atol, max_steps)
        for name in _SERIES:
            if name != "velocities":
                setattr(self, name, getattr(core, name))
        # The engine's report is the one list of result fields.
        self.__dict__.update(_core.simulation_report(core, scenario._core, rtol, atol, max_steps))
        self.lost = [Loss.of(d) for d in self.lost]

    @functools.cached_property
    def velocities(self) -> np.ndarray:
        """Commanded velocities f(x, t) at the output samples, (T, N, 3) (computed on first use);
        a lost craft's are 0 from its loss on."""
        return self._core.velocities()

    def loss_times(self) -> np.ndarray:
        """Each craft's loss time, (N,); inf for a survivor."""
        times = np.full(self.positions.shape[1], np.inf)
        for loss in self.lost:
            times[loss.craft] = loss.time
        return times

    @property
    def hungriest_craft(self) -> int:
        """Index of the craft that used the most fuel."""
        return int(np.argmax(self.fuel_per_craft))

    def summary(self) -> dict:
        """The JSON summary that ``swarmc_cli simulate --summary-json`` prints (None for inf),
        with the margins and the provenance."""
        return json.loads(self._summary_text())

    def _summary_text(self) -> str:
        if self._core is None:
            return self._saved_summary
        return _core.simulation_report(self._core, self.scenario._core, *self._solver, as_text=True)

    def write_csv(self, path) -> None:
        """One row per sample and craft: t, craft, x, y, z, vx, vy, vz, fuel, delta_v, and under
        collisions model ``"lose"`` a column ``lost`` (1 from the craft's loss on, else 0)."""
        if self._core is not None:
            self._core.write_csv(os.fspath(path))
        else:
            loss_times = self.loss_times() if self.collision_model == "lose" else None
            _core.write_series_csv(os.fspath(path), self.t, self.positions, self.velocities, self.fuel, self.delta_v,
                                   loss_times)

    # --- saving and pickling ------------------------------------------------
    def _state(self) -> dict:
        """Everything a result holds, engine-free: series, summary attributes, the scenario's TOML."""
        summary = self._summary_text()
        return {
            "series": {name: np.asarray(getattr(self, name)) for name in _SERIES},
            "attributes": {k: self.__dict__[k] for k in json.loads(summary)},
            "summary": summary,
            "scenario": self.scenario.to_toml(),
            "swarmc_version": _core.version,
        }

    @classmethod
    def _from_state(cls, state: dict) -> "SimulationResult":
        obj = cls.__new__(cls)
        obj._core = None
        obj._solver = (None, None, None)
        obj.scenario = Scenario.from_toml(state["scenario"], "<saved result>")
        obj.__dict__.update(state["attributes"])
        obj.__dict__.update(state["series"])  # velocities too: no engine call needed
        obj.lost = [Loss.of(d) for d in obj.__dict__.get("lost", [])]
        obj._saved_summary = state["summary"]
        return obj

    def __reduce__(self):
        return (SimulationResult._from_state, (self._state(),))

    def save(self, path: str | os.PathLike) -> None:
        """Write an ``.npz`` file: every series, the summary arrays, the summary's
        scalars as JSON, the scenario's TOML and swarmc_version."""
        state = self._state()
        arrays = {f"series.{k}": v for k, v in state["series"].items()}
        scalars = {}
        for key, value in state["attributes"].items():
            if key == "lost":
                scalars[key] = [loss.to_dict() for loss in value]
            elif isinstance(value, np.ndarray):
                arrays[f"summary.{key}"] = value
            else:
                scalars[key] = value
        buffer = io.BytesIO()
        np.savez_compressed(
            buffer, **arrays, scalars=np.array(json.dumps(scalars, allow_nan=True)),
            summary=np.array(state["summary"]), scenario=np.array(state["scenario"]),
            swarmc_version=np.array(state["swarmc_version"]))
        _core.write_file(os.fspath(path), buffer.getvalue())  # whole or not at all

    @classmethod
    def load(cls, path: str | os.PathLike) -> "SimulationResult":
        """Read a result written by :meth:`save`."""
        with np.load(path, allow_pickle=False) as z:
            scalars = json.loads(str(z["scalars"]))
            # JSON has no tuples: the summary's lists are its index pairs.
            attributes = {k: tuple(v) if isinstance(v, list) else v for k, v in scalars.items()}
            attributes.update({k[len("summary."):]: z[k] for k in z.files if k.startswith("summary.")})
            series = {k[len("series."):]: z[k] for k in z.files if k.startswith("series.")}
            return cls._from_state({"series": series, "attributes": attributes, "summary": str(z["summary"]),
                                    "scenario": str(z["scenario"]), "swarmc_version": str(z["swarmc_version"])})

    # --- display --------------------------------------------------------------
    def _headline(self) -> list[tuple[str, str]]:
        def metres(x):
            return "inf" if math.isinf(x) else f"{x:.4g} m"

        unit = fuel_unit(self.fuel_metric)
        return [
            ("craft", f"{self.positions.shape[1]}"),
            ("samples", f"{self.t.size}"),
            ("total fuel", f"{self.total_fuel:.8g} {unit} ({self.fuel_metric})"),
            ("total delta-v", f"{self.total_delta_v:.6g} m/s"),
            ("min separation", metres(self.min_separation)),
            ("min clearance", metres(self.min_clearance)),
            ("formation error", f"{self.formation_error:.3g} m"),
            *[("lost", f"craft {loss.craft} at t = {loss.time:.6g} s ({loss.cause} {loss.other})")
              for loss in self.lost],
            ("feasible", f"{self.feasible} (violation {self.violation:.3g})"),
            ("solver", f"{self.stats['integrator']}, {self.stats['steps']} steps"),
        ]

    def _repr_html_(self) -> str:
        return _html_table("SimulationResult", self._headline())

    def __repr__(self) -> str:
        sep = "inf" if math.isinf(self.min_separation) else f"{self.min_separation:.4g} m"
        clr = "inf" if math.isinf(self.min_clearance) else f"{self.min_clearance:.4g} m"
        return (
            f"SimulationResult(N={self.positions.shape[1]}, T={self.t.size}, "
            f"total_fuel={self.total_fuel:.8g} ({self.fuel_metric}), min_separation={sep}, "
            f"min_clearance={clr}, formation_error={self.formation_error:.3g} m, "
            + (f"lost={len(self.lost)}, survivors={self.survivors}, " if self.lost else "")
            + f"feasible={self.feasible}, steps={self.stats['steps']}, integrator={self.stats['integrator']!r})"
        )


class FailedSimulation:
    """A simulation of a batch that failed (:func:`swarmc.simulate_many`):
    ``error`` says why (a bad parameter value, or the integration's
    SimulationError message), ``scenario`` is the scenario it was given
    (before its params) and ``params`` the params; ``failed`` is True,
    ``feasible`` False and ``total_fuel`` NaN. :meth:`raise_error` raises it."""

    failed = True
    feasible = False
    total_fuel = math.nan

    def __init__(self, error: str, scenario: Scenario, params: Mapping[str, float] | None = None):
        self.error = error
        self.scenario = scenario
        self.params = dict(params or {})

    def raise_error(self):
        """Raise the failure as ``swarmc._core.SimulationError``."""
        raise _core.SimulationError(self.error)

    def __eq__(self, other):
        return isinstance(other, FailedSimulation) and (self.error, self.scenario, self.params) == (
            other.error, other.scenario, other.params)

    def __repr__(self) -> str:
        return f"FailedSimulation(error={self.error!r}, params={self.params!r})"


# A result's one-row summary, the outputs of a sweep's table beside its inputs:
# these observables, a margin column a constraint, then the verdict and the
# solver's figures (a row of swarmc.sweep, made here and on executors' workers).
#: The observables (the engine's table, observables.hpp): one dict each with
#: name, unit, description, label, larger_is_worse, in_summary,
#: differentiable and bound_key (its [constraints] key, or None). Columns,
#: reports and plots loop over it.
OBSERVABLES = tuple(dict(o) for o in _core.OBSERVABLES)


def observed(result: "SimulationResult", name: str) -> float:
    """A run's value of the observable ``name``: the summary's number, or the
    length of the summary's list of that name (``lost``: the craft lost)."""
    info = next((o for o in OBSERVABLES if o["name"] == name), None)
    if info is None:
        raise ValueError(f"observable = {name!r}: expected one of {', '.join(o['name'] for o in OBSERVABLES)}")
    value = getattr(result, name)
    return float(value) if info["in_summary"] else float(len(value))


_OBSERVED = ("total_fuel", "total_delta_v") + tuple(o["name"] for o in OBSERVABLES)
_VERDICT = ("violation", "feasible", "steps", "seconds", "error")
SWEEP_OUTPUTS = _OBSERVED + _VERDICT


def _sweep_row(r: "SimulationResult | FailedSimulation") -> dict:
    """The result's sweep row (a failed one's outputs NaN, its error said)."""
    if r.failed:
        return {k: np.nan for k in SWEEP_OUTPUTS} | {"feasible": False, "error": r.error}
    row = {"total_fuel": r.total_fuel, "total_delta_v": r.total_delta_v}
    row.update({o["name"]: observed(r, o["name"]) for o in OBSERVABLES})
    row.update({f"{k}_margin": (np.nan if v is None else v) for k, v in r.margins.items()})
    return row | {"violation": r.violation, "feasible": r.feasible, "steps": r.stats["steps"],
                  "seconds": r.stats["seconds"], "error": None}


def _html_table(title: str, rows: Sequence[tuple[str, str]]) -> str:
    cells = "".join(f"<tr><th style='text-align:left'>{html.escape(k)}</th><td style='text-align:left'>"
                    f"{html.escape(v)}</td></tr>" for k, v in rows)
    return f"<table><caption style='text-align:left'><b>{html.escape(title)}</b></caption>{cells}</table>"


# simulate()'s solver options (its keywords but scenario and params), which the
# batches, sweeps and ensembles take for every run.
SOLVER_OPTIONS = ("rtol", "atol", "outputs", "integrator", "linear_solver", "max_steps", "pair_search",
                  "pair_tolerance", "obstacle_search", "obstacle_tolerance")


def simulate(
    scenario: Scenario,
    *,
    rtol: float | None = None,
    atol: float | None = None,
    outputs: int | Sequence[float] | None = None,
    params: Mapping[str, float] | None = None,
    integrator: str = "auto",
    linear_solver: str = "auto",
    max_steps: int | None = None,
    pair_search: str = "auto",
    pair_tolerance: float | None = None,
    obstacle_search: str = "auto",
    obstacle_tolerance: float | None = None,
) -> SimulationResult:
    """Integrate a scenario and measure its fuel and observables.

    rtol, atol: tolerances (default: the scenario's ``[simulation]``).
    outputs: a sample count on [0, t_final] or a sorted list of times.
    params: potential parameters overridden by name, e.g. ``{"C_h": 0.5}``.
    integrator: ``"adams"`` (non-stiff; the default, ``"auto"``) or ``"bdf"``
    (Newton iterations with an exact Jacobian; stiff-safe).
    linear_solver: BDF's ``"dense"`` (exact dense Jacobian; the default up to
    100 craft) or ``"spgmr"`` (matrix-free exact Jacobian-vector products).
    pair_search: ``"all-pairs"`` (every inter-craft pair), ``"cells"`` (a cell
    list: only pairs within the repulsion cutoff), or ``"auto"`` (cells from
    96 craft on). pair_tolerance: the cutoff's bound on the velocity error of
    any craft from the pairs it drops (default 1e-3 atol); the cutoff is
    ``L_r ln((n - 1) C_r / (L_r pair_tolerance))``, in ``stats["pair_cutoff"]``.
    obstacle_search: ``"all"`` (every obstacle's term for every craft),
    ``"cells"`` (an index that follows the obstacles: for each craft only those
    within their cutoff), or ``"auto"`` (cells from 200 obstacles on).
    obstacle_tolerance: the cutoffs' bound on the velocity error of any craft
    from the obstacle terms they drop (default 1e-3 atol): obstacle m's cutoff
    is ``L_m ln(M C_m / (L_m obstacle_tolerance))`` among M obstacles.
    Clearance is measured against every obstacle either way.
    max_steps: the steps the integration may take (default 1,000,000).

    Raises ValueError/TypeError for bad input and RuntimeError
    (``swarmc._core.SimulationError``) when the integration fails.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario = {scenario!r}: expected a swarmc.Scenario")
    core, with_params = _core.simulate(scenario._core, params, rtol, atol, outputs, integrator, linear_solver,
                                       max_steps, pair_search, pair_tolerance, obstacle_search, obstacle_tolerance)
    return SimulationResult(core, Scenario._wrap(with_params), rtol=rtol, atol=atol, max_steps=max_steps)


def _wrap_result(core: "_core.SimulationResult", scenario_core: "_core.Scenario", options: Mapping[str, Any]):
    """A batch's result as a SimulationResult, recording the options it ran with."""
    return SimulationResult(core, Scenario._wrap(scenario_core), rtol=options.get("rtol"), atol=options.get("atol"),
                            max_steps=options.get("max_steps"))
