"""Figures of a simulation (the paper's FIGURES 5-7) and of an optimisation
(convergence; before and after, FIGURES 7 and 10), an animation, and the
figures of ensembles, robust runs and Pareto fronts. Each figure function
returns a matplotlib Figure; pass ``ax`` to draw into an existing Axes
instead (where it takes one).

This module is the figures' one namespace: each kind lives in its own module
(:mod:`~swarmc.plot_flight`, :mod:`~swarmc.plot_optimize`,
:mod:`~swarmc.plot_animation`, :mod:`~swarmc.plot_ensemble`,
:mod:`~swarmc.plot_robust`, :mod:`~swarmc.plot_pareto`), none of which
imports this one; ``save`` writes a figure for a report (300-dpi PNG and PDF).
"""

from .plot_animation import animate
from .plot_ensemble import ensemble, ensemble_trajectories
from .plot_files import save
from .plot_flight import MARK_EVERY, MAX_MARKS, fuel, overview, side_view, top_view, trajectories
from .plot_optimize import comparison, convergence
from .plot_pareto import pareto
from .plot_robust import robust_before_after, robust_comparison

__all__ = ["trajectories", "top_view", "side_view", "fuel", "overview", "convergence", "comparison", "pareto", "animate",
           "ensemble", "ensemble_trajectories",
           "robust_comparison", "robust_before_after", "save", "MARK_EVERY", "MAX_MARKS"]
