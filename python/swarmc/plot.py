"""Figures of a simulation (the paper's FIGURES 5-7) and of an optimisation
(convergence; before and after, FIGURES 7 and 10). Each function returns a
matplotlib Figure; pass ``ax`` to draw into an existing Axes instead."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle

__all__ = ["trajectories", "top_view", "side_view", "fuel", "overview", "convergence", "comparison"]


def _obstacles(result):
    return result.scenario.obstacles


def _sphere(ax, center, radius, **kw):
    u, v = np.mgrid[0 : 2 * np.pi : 24j, 0 : np.pi : 12j]
    ax.plot_surface(
        center[0] + radius * np.cos(u) * np.sin(v),
        center[1] + radius * np.sin(u) * np.sin(v),
        center[2] + radius * np.cos(v),
        **kw,
    )


def _new_axes(ax, projection=None, figsize=(7, 5)):
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.add_subplot(projection=projection)


def trajectories(result, ax=None) -> Figure:
    """3D trajectories of every craft, obstacles as spheres (at t = 0, with their paths if moving)."""
    fig, ax = _new_axes(ax, projection="3d", figsize=(8, 6))
    x = result.positions
    for i in range(x.shape[1]):
        ax.plot(x[:, i, 0], x[:, i, 1], x[:, i, 2], lw=0.9)
    ax.scatter(x[0, :, 0], x[0, :, 1], x[0, :, 2], c="k", s=8, label="launch")
    ax.scatter(x[-1, :, 0], x[-1, :, 1], x[-1, :, 2], c="tab:red", s=8, label="final")
    t_end = result.t[-1]
    for o in _obstacles(result):
        p0, w = np.asarray(o["position"]), np.asarray(o["velocity"])
        _sphere(ax, p0, o["radius"], color="grey", alpha=0.35, linewidth=0)
        if np.any(w):
            p1 = p0 + w * t_end
            ax.plot(*zip(p0, p1), color="grey", ls="--", lw=0.8)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_aspect("equal")
    ax.set_title(f"Swarm trajectories, total fuel {result.total_fuel:.4g} ({result.fuel_metric})")
    ax.legend(loc="upper left")
    return fig


def _plane(result, ax, i, j, labels, title):
    fig, ax = _new_axes(ax)
    x = result.positions
    for k in range(x.shape[1]):
        ax.plot(x[:, k, i], x[:, k, j], lw=0.9)
    ax.plot(x[0, :, i], x[0, :, j], "k.", ms=4)
    ax.plot(x[-1, :, i], x[-1, :, j], ".", color="tab:red", ms=4)
    for o in _obstacles(result):
        p = o["position"]
        ax.add_patch(Circle((p[i], p[j]), o["radius"], fill=False, color="k", lw=1.5))
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title)
    return fig


def top_view(result, ax=None) -> Figure:
    """Trajectories seen from above (x-y plane), obstacles as circles."""
    return _plane(result, ax, 0, 1, ("x [m]", "y [m]"), "Top view")


def side_view(result, ax=None) -> Figure:
    """Trajectories seen from the side (x-z plane), obstacles as circles."""
    return _plane(result, ax, 0, 2, ("x [m]", "z [m]"), "Side view")


def fuel(result, craft=None, ax=None, label=None, color="tab:blue") -> Figure:
    """Cumulative fuel of one craft against time (default: the hungriest craft)."""
    fig, ax = _new_axes(ax)
    i = result.hungriest_craft if craft is None else int(craft)
    if not 0 <= i < result.positions.shape[1]:
        raise ValueError(f"craft = {craft!r}: no such craft (0..{result.positions.shape[1] - 1})")
    unit = "J" if result.fuel_metric == "work" else "kg m/s"
    ax.plot(result.t, result.fuel[:, i], color=color, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"fuel [{unit}]")
    ax.set_title(f"Fuel of craft {i}: {result.fuel_per_craft[i]:.4g} {unit}")
    ax.grid(alpha=0.3)
    return fig


def overview(result) -> Figure:
    """Top view, side view and the hungriest craft's fuel in one figure."""
    fig = Figure(figsize=(14, 4.5), layout="constrained")
    axes = fig.subplots(1, 3)
    top_view(result, ax=axes[0])
    side_view(result, ax=axes[1])
    fuel(result, ax=axes[2])
    return fig


def convergence(*results, ax=None) -> Figure:
    """Best feasible fuel against simulations, one line per OptimizeResult
    (the initial set's fuel dashed); the population mean faint behind it."""
    fig, ax = _new_axes(ax)
    if not results:
        raise ValueError("convergence() needs at least one OptimizeResult")
    for k, res in enumerate(results):
        color = f"C{k}"
        evals = res.history_array("evaluations")
        best = np.where(res.history_array("best_violation") == 0, res.history_array("best"), np.nan)
        mean = res.history_array("mean")
        ax.plot(evals, mean, color=color, alpha=0.3, lw=0.8)
        ax.step(evals, best, where="post", color=color,
                label=f"{res.method}: {res.fun:.4g} ({res.cut:.0%} cut, {res.nfev} sims)")
    ax.axhline(results[0].initial.total_fuel, color="k", ls="--", lw=0.8, label="initial set")
    ax.set_xlabel("simulations")
    ax.set_ylabel(f"total fuel ({results[0].initial.fuel_metric})")
    top = results[0].initial.total_fuel
    ax.set_ylim(0, 1.6 * top)
    ax.set_title("Convergence (best feasible so far; faint: generation mean)")
    ax.grid(alpha=0.3)
    ax.legend()
    return fig


def comparison(optimized) -> Figure:
    """Before and after an optimisation (the paper's FIGURES 7 and 10): the
    top views of the initial set and of the optimum, and the fuel of the
    initial set's hungriest craft under both."""
    before, after = optimized.initial, optimized.result
    if after is None:
        raise ValueError("comparison(): the optimisation has no successful simulation to show")
    fig = Figure(figsize=(14, 4.5), layout="constrained")
    axes = fig.subplots(1, 3)
    _plane(before, axes[0], 0, 1, ("x [m]", "y [m]"), f"Before: total fuel {before.total_fuel:.4g}")
    _plane(after, axes[1], 0, 1, ("x [m]", "y [m]"), f"After ({optimized.method}): total fuel {after.total_fuel:.4g}")
    i = before.hungriest_craft
    fuel(before, craft=i, ax=axes[2], label="before", color="tab:red")
    fuel(after, craft=i, ax=axes[2], label=f"after ({optimized.method})", color="tab:blue")
    axes[2].set_title(f"Craft {i} (hungriest before): "
                      f"{before.fuel_per_craft[i]:.4g} -> {after.fuel_per_craft[i]:.4g}")
    axes[2].legend()
    return fig
