"""The Pareto front of a multi-objective run (:func:`swarmc.interop.pymoo_problem`
through pymoo). Available as ``swarmc.plot.pareto``.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from .interop import _objective
from .plot_flight import _new_axes
from .simulation import OBSERVABLES, fuel_unit

__all__ = ["pareto"]


def pareto(result, ax=None, nominal: bool = True, knee: bool = True) -> Figure:
    """The front of a pymoo run on :func:`swarmc.interop.pymoo_problem` (its first
    two objectives), in natural units: margins as margins (pymoo minimised them
    negated). ``knee``: the front's point nearest the ideal point once both
    objectives are scaled to [0, 1]; ``nominal``: the scenario's own parameters
    (simulated once more)."""
    problem = result.problem
    names = list(problem.objectives[:2])
    if len(names) < 2:
        raise ValueError(f"pareto: the problem has {len(names)} objective; a front needs two")
    sign = np.array([1.0 if n in ("fuel", "delta_v") else -1.0 for n in names])
    front = np.atleast_2d(result.F)[:, :2] * sign
    order = np.argsort(front[:, 0])
    fig, ax = _new_axes(ax)
    # Points only: the front is the set pymoo found, not a curve between them.
    count = f"{len(front)} point" + ("s" if len(front) != 1 else "")
    ax.plot(*front[order].T, "o", ls="", color="tab:blue", label=f"front ({count})")
    if knee and len(front) > 1:
        span = np.ptp(front, axis=0)
        scaled = (front - front.min(axis=0)) / np.where(span > 0, span, 1.0)
        ideal = np.where(sign > 0, 0.0, 1.0)  # fuel low, margins high
        k = int(np.argmin(np.linalg.norm(scaled - ideal, axis=1)))
        ax.plot(*front[k], "*", ms=16, color="tab:orange",
                label="knee (nearest the ideal point, both axes scaled to [0, 1])")
    if nominal:
        row = problem.evaluate_rows(problem.initial)[0]
        point = np.array([_objective(row, n) for n in names]) * sign
        ax.plot(*point, "s", ms=10, color="tab:red", label="nominal (the scenario's parameters)")
    unit = fuel_unit(problem.scenario.simulation["fuel_metric"])
    labels = {"fuel": f"total fuel [{unit}]", "delta_v": "total delta-v [m/s]"}
    ax.set_xlabel(labels.get(names[0]) or _margin_label(names[0]))
    ax.set_ylabel(labels.get(names[1]) or _margin_label(names[1]))
    ax.set_title("Pareto front (pymoo)")
    ax.grid(alpha=0.3)
    ax.legend()
    return fig


def _margin_label(bound_key: str) -> str:
    """A constraint's margin in words, from the observable table: "minimum separation margin [m]"."""
    o = next(o for o in OBSERVABLES if o["bound_key"] == bound_key)
    return f"{o['label']} margin (how far inside constraints.{bound_key})" + (f" [{o['unit']}]" if o["unit"] else "")
