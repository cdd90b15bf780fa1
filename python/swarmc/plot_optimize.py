"""Figures of an optimisation, exported by :mod:`swarmc.plot`: the convergence
of one or more runs, and the flight before and after (the paper's FIGURES 7 and 10)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from .plot_flight import _PLANES, _extent, _figure_legend, _legend_handles, _new_axes, _plane, _total, _unit, fuel

__all__ = ["convergence", "comparison"]


def convergence(*results, ax=None) -> Figure:
    """Best feasible fuel against simulations, one line per OptimizeResult
    (the initial set's fuel dashed); the population mean faint behind it,
    held at the top of the axis (1.6 times the initial set's fuel) where it
    rises above, as the legend then says."""
    fig, ax = _new_axes(ax)
    if not results:
        raise ValueError("convergence() needs at least one OptimizeResult")
    unit = _unit(results[0].initial)
    top = results[0].initial.total_fuel
    ceiling = 1.6 * top
    clipped = False
    for k, res in enumerate(results):
        color = f"C{k}"
        evals = res.history_array("evaluations")
        best = np.where(res.history_array("best_violation") == 0, res.history_array("best"), np.nan)
        mean = res.history_array("mean")
        clipped |= bool(np.any(mean > ceiling))
        ax.plot(evals, np.minimum(mean, ceiling), color=color, alpha=0.3, lw=0.8)
        ax.step(evals, best, where="post", color=color,
                label=f"{res.method}: {res.fun:.4g} {unit} ({res.cut:.0%} cut, {res.nfev} sims)")
    ax.axhline(top, color="k", ls="--", lw=0.8, label=f"initial set: {top:.4g} {unit}")
    ax.plot([], [], color="0.5", alpha=0.5, lw=0.8,
            label="generation mean" + (f" (held at {ceiling:.3g} {unit} above)" if clipped else ""))
    ax.set_xscale("log")  # a short run (paper-ga: tens of simulations) stays readable beside a long one
    ax.set_xlabel("simulations (log scale)")
    ax.set_ylabel(f"total fuel [{unit}]")
    ax.set_ylim(0, ceiling * 1.02)
    ax.set_title("Convergence: the best feasible total fuel so far")
    ax.grid(alpha=0.3)
    ax.legend()
    return fig


def _parameter_box(ax, optimized):
    """The free parameters before and after, as a table right of the Axes."""
    before = optimized.initial.scenario
    rows = [("free", "before", "after")] + [(name, f"{before.parameter(name):.4g}", f"{value:.4g}")
                                            for name, value in optimized.x.items()]
    widths = [max(len(r[k]) for r in rows) for k in range(3)]
    text = "\n".join(f"{a:<{widths[0]}}  {b:>{widths[1]}}  {c:>{widths[2]}}" for a, b, c in rows)
    ax.text(1.03, 1.0, text, family="monospace", va="top", transform=ax.transAxes,
            bbox={"boxstyle": "round", "facecolor": "0.95", "edgecolor": "0.6"})


def comparison(optimized) -> Figure:
    """Before and after an optimisation (the paper's FIGURES 7 and 10): the
    top views of the initial set and of the optimum (shared, equal axes), the
    fuel of the initial set's hungriest craft under both, and the free
    parameters' values."""
    before, after = optimized.initial, optimized.result
    if after is None:
        raise ValueError("comparison(): the optimisation has no successful simulation to show")
    fig = Figure(figsize=(13, 8.5), layout="constrained")
    axes = fig.subplot_mosaic([["before", "after"], ["fuel", "fuel"]], height_ratios=[1, 0.75])
    axes = [axes["before"], axes["after"], axes["fuel"]]
    axes[1].sharex(axes[0])
    axes[1].sharey(axes[0])
    _plane(before, axes[0], "top", f"Before: {_total(before)}", legend=False, adjustable="box")
    _plane(after, axes[1], "top", f"After ({optimized.method}): {_total(after)}", legend=False,
           adjustable="box")
    xlim, ylim = _extent([before, after], *_PLANES["top"])
    axes[0].set_xlim(xlim)
    axes[0].set_ylim(ylim)
    i = before.hungriest_craft
    fuel(before, craft=i, ax=axes[2], label="before", color="tab:red")
    fuel(after, craft=i, ax=axes[2], label=f"after ({optimized.method})", color="tab:blue")
    axes[2].set_title(f"Craft {i} (hungriest before): "
                      f"{before.fuel_per_craft[i]:.4g} -> {after.fuel_per_craft[i]:.4g} {_unit(before)}")
    axes[2].legend()
    _parameter_box(axes[2], optimized)
    fig.suptitle(f"{optimized.method}: {optimized.cut:.1%} less fuel in {optimized.nfev} simulations")
    _figure_legend(fig, _legend_handles(before, "z"))
    return fig
