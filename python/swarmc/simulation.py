"""Simulation: the CVODES integration and its observables (MODEL.md sections 2-3)."""

from __future__ import annotations

import functools
import json
import math
from typing import Mapping, Sequence

import numpy as np

from . import _core
from .scenario import Scenario

__all__ = ["simulate", "SimulationResult"]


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
    ``formation_error``, ``violation``, ``feasible``, and the solver's
    ``stats``.
    """

    def __init__(self, core: "_core.SimulationResult", scenario: Scenario):
        self._core = core
        self.scenario = scenario
        self.t = core.t
        self.positions = core.positions
        self.work = core.work
        self.delta_v = core.delta_v
        self.fuel = core.fuel
        # The engine's summary is the one list of result fields.
        self.__dict__.update(core.summary())

    @functools.cached_property
    def velocities(self) -> np.ndarray:
        """Commanded velocities f(x, t) at the output samples, (T, N, 3) (computed on first use)."""
        return self._core.velocities()

    @property
    def hungriest_craft(self) -> int:
        """Index of the craft that used the most fuel."""
        return int(np.argmax(self.fuel_per_craft))

    def summary(self) -> dict:
        """The JSON summary that ``swarmc_cli simulate --summary-json`` prints (None for inf)."""
        return json.loads(self._core.summary_json())

    def write_csv(self, path) -> None:
        """One row per sample and craft: t, craft, x, y, z, vx, vy, vz, fuel, delta_v."""
        self._core.write_csv(str(path))

    def __repr__(self) -> str:
        sep = "inf" if math.isinf(self.min_separation) else f"{self.min_separation:.4g} m"
        clr = "inf" if math.isinf(self.min_clearance) else f"{self.min_clearance:.4g} m"
        return (
            f"SimulationResult(N={self.positions.shape[1]}, T={self.t.size}, "
            f"total_fuel={self.total_fuel:.8g} ({self.fuel_metric}), min_separation={sep}, "
            f"min_clearance={clr}, formation_error={self.formation_error:.3g} m, "
            f"feasible={self.feasible}, steps={self.stats['steps']}, integrator={self.stats['integrator']!r})"
        )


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

    Raises ValueError/TypeError for bad input and RuntimeError
    (``swarmc._core.SimulationError``) when the integration fails.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario = {scenario!r}: expected a swarmc.Scenario")
    core, with_params = _core.simulate(scenario._core, params, rtol, atol, outputs, integrator, linear_solver,
                                       max_steps, pair_search, pair_tolerance)
    return SimulationResult(core, Scenario._wrap(with_params))
