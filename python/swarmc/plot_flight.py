"""One flight drawn (the paper's FIGURES 5-7): trajectories in 3-D, top and
side views, a craft's fuel, and the pieces every figure of flights shares (the
planes, their common extent, the time markers, the obstacles along their paths,
the legends). Exported by :mod:`swarmc.plot`.

Every view draws the obstacles along their paths (a dashed line over the
output samples, the obstacle at the last sample), the obstacle fields'
particles (:mod:`swarmc.plot_scene`), a distinct colour a craft (a colour bar
numbers them beyond ten), dots on every trajectory
every ``MARK_EVERY`` seconds (interpolated between the output samples; a
multiple of it on horizons that would need more than ``MAX_MARKS``), and
says the fuel with its unit (J for the work metric, kg m/s for delta-v). The
2-D views are projections: trajectories and obstacles are drawn whatever
their depth, and the legend says so.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.colors import to_rgba_array
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

from .plot_scene import TARGET_COLOR, craft_colorbar, craft_colors, formation_target, particles, target_handle
from .simulation import fuel_unit

__all__ = ["trajectories", "top_view", "side_view", "fuel", "overview", "MARK_EVERY", "MAX_MARKS"]

MARK_EVERY = 5.0  # seconds between the time markers along the trajectories (the paper's dots)
MAX_MARKS = 24  # markers a trajectory at most: longer horizons space them by a multiple of MARK_EVERY
_PLANES = {"top": (0, 1), "side": (0, 2)}
_AXIS = "xyz"


def _unit(result) -> str:
    """The unit of ``result.total_fuel``: J (work) or kg m/s (delta-v)."""
    return fuel_unit(result.fuel_metric)


def _total(result) -> str:
    return f"total fuel {result.total_fuel:.4g} {_unit(result)}"


def _at(result, times) -> np.ndarray:
    """Positions (len(times), N, 3) at any times in [t_0, t_end], linear between output samples."""
    t, x = result.t, result.positions
    k = np.clip(np.searchsorted(t, times, side="right") - 1, 0, len(t) - 2)
    w = ((np.asarray(times) - t[k]) / (t[k + 1] - t[k]))[:, None, None]
    return x[k] * (1 - w) + x[k + 1] * w


def _marker_step(result) -> float:
    """MARK_EVERY, or its smallest multiple that leaves at most MAX_MARKS a trajectory (long horizons)."""
    return MARK_EVERY * max(1, math.ceil(result.t[-1] / MARK_EVERY / MAX_MARKS))


def _marker_times(result) -> np.ndarray:
    # Multiples of the step after t = 0 (the launch has its own marker), inside the samples.
    step = _marker_step(result)
    times = np.arange(step, result.t[-1] * (1 + 1e-12), step)
    return times[times >= result.t[0]]


def _repeat_colors(lines, times: int) -> np.ndarray:
    """The lines' colours, once per marker time: matches positions[(T, N)].ravel()."""
    return np.tile(to_rgba_array([ln.get_color() for ln in lines]), (times, 1))


def _obstacle_tracks(result, t):
    """(obstacle, positions (len(t), 3), moving) for each obstacle: p_m(t) = p_m0 + w_m t."""
    for o in result.scenario.obstacles:
        p0, w = np.asarray(o["position"], float), np.asarray(o["velocity"], float)
        yield o, p0 + np.outer(t, w), bool(np.any(w))


def _extent(results, *axes, pad=0.05):
    """Common limits on `axes` over results: craft and explicit obstacles along their paths (an
    obstacle field's particles are drawn where they fall inside, not followed out)."""
    axes = list(axes)
    lo, hi = np.full(len(axes), np.inf), np.full(len(axes), -np.inf)
    for r in results:
        pts = r.positions[..., axes].reshape(-1, len(axes))
        lo, hi = np.minimum(lo, pts.min(0)), np.maximum(hi, pts.max(0))
        for o, track, _ in _obstacle_tracks(r, r.t):
            lo = np.minimum(lo, track[:, axes].min(0) - o["radius"])
            hi = np.maximum(hi, track[:, axes].max(0) + o["radius"])
    span = (hi - lo).max() * pad
    return tuple((a - span, b + span) for a, b in zip(lo, hi))


def _legend_handles(result, projection: str | None, particles_shown: int | None = None):
    """Legend entries; ``projection`` names the depth axis of a 2-D view (None: the 3-D view);
    particles_shown: how many of the fields' particles the view draws (None: all)."""
    t0, t_end = result.t[0], result.t[-1]
    n = result.positions.shape[1]
    handles = [
        Line2D([], [], color="C0", lw=0.9, label=f"trajectory (a colour a craft, 0 to {n - 1})" if n > 1
               else "trajectory (craft 0)"),
        Line2D([], [], ls="", marker="o", ms=3, color="C0", label=f"every {_marker_step(result):g} s"),
        Line2D([], [], ls="", marker="o", ms=4, color="k", label="launch" if t0 == 0 else f"t = {t0:g} s"),
        Line2D([], [], ls="", marker="s", ms=4, color="tab:red", label=f"final (t = {t_end:g} s)"),
    ]
    lost = getattr(result, "lost", [])
    if lost:
        handles.append(Line2D([], [], ls="", marker="X", ms=8, color="crimson", mec="k",
                              label=f"lost ({len(lost)}): where a craft touched"))
    obstacles = list(_obstacle_tracks(result, result.t[:1]))
    if obstacles:
        moving = any(m for _, _, m in obstacles)
        label = "obstacle" + (f" at t = {t_end:g} s" if moving else "") + (f", any {projection}" if projection else "")
        handles.append(Line2D([], [], ls="", marker="o", ms=10, mfc="0.75", mec="k", label=label))
        if moving:
            start = f" (dotted: at t = {t0:g} s)" if projection else ""
            handles.append(Line2D([], [], color="0.35", ls="--", lw=1, label="obstacle path" + start))
    handles.append(target_handle(result))
    field = particles(result)
    entry = field.legend_handle(field.count if particles_shown is None else particles_shown)
    if entry is not None:
        handles.append(entry)
    return handles


def _loss_points(result) -> np.ndarray:
    """Where each craft was lost, (k, 3) (none under collisions model "none")."""
    return np.array([loss.position for loss in getattr(result, "lost", [])], float).reshape(-1, 3)


def _outside_legend(ax, handles):
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1), borderaxespad=0, fontsize="small")


def _figure_legend(fig, handles):
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize="small", frameon=False)


def _sphere(ax, center, radius, **kw):
    u, v = np.mgrid[0 : 2 * np.pi : 24j, 0 : np.pi : 12j]
    ax.plot_surface(
        center[0] + radius * np.cos(u) * np.sin(v),
        center[1] + radius * np.sin(u) * np.sin(v),
        center[2] + radius * np.cos(v),
        **kw,
    )


def _new_axes(ax, projection=None, figsize=(8, 5)):
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.add_subplot(projection=projection)


def trajectories(result, ax=None, legend=True) -> Figure:
    """3D trajectories of every craft; obstacles as spheres at the last sample, with their paths if moving."""
    fig, ax = _new_axes(ax, projection="3d", figsize=(9, 6))
    x = result.positions
    colors = craft_colors(x.shape[1])
    lines = [ax.plot(x[:, k, 0], x[:, k, 1], x[:, k, 2], lw=0.8, color=colors[k])[0] for k in range(x.shape[1])]
    m = _at(result, _marker_times(result))
    ax.scatter(m[..., 0].ravel(), m[..., 1].ravel(), m[..., 2].ravel(), c=_repeat_colors(lines, len(m)), s=4,
               depthshade=False)
    ax.scatter(x[0, :, 0], x[0, :, 1], x[0, :, 2], c="k", s=10, depthshade=False)
    ax.scatter(x[-1, :, 0], x[-1, :, 1], x[-1, :, 2], c="tab:red", marker="s", s=10, depthshade=False)
    lost = _loss_points(result)
    if len(lost):
        ax.scatter(lost[:, 0], lost[:, 1], lost[:, 2], c="crimson", marker="X", s=60, edgecolors="k",
                   depthshade=False, zorder=4)
    for o, track, moving in _obstacle_tracks(result, result.t):
        _sphere(ax, track[-1], o["radius"], color="0.6", alpha=0.35, linewidth=0)
        if moving:
            ax.plot(track[:, 0], track[:, 1], track[:, 2], color="0.35", ls="--", lw=1)
    shown = particles(result).draw_3d(ax, _extent([result], 0, 1, 2), _sphere)
    for line in formation_target(result):
        ax.plot(line[:, 0], line[:, 1], line[:, 2], color=TARGET_COLOR, ls="-.", lw=1.2)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_aspect("equal")
    ax.set_title(f"Swarm trajectories, {_total(result)}")
    craft_colorbar(fig, ax, x.shape[1])
    if legend:
        _outside_legend(ax, _legend_handles(result, None, shown))
    return fig


def _plane(result, ax, view, title, legend=True, adjustable="datalim"):
    i, j = _PLANES[view]
    depth = _AXIS[3 - i - j]
    fig, ax = _new_axes(ax)
    x = result.positions
    lines = ax.plot(x[:, :, i], x[:, :, j], lw=0.9)
    for line, color in zip(lines, craft_colors(x.shape[1])):
        line.set_color(color)
    m = _at(result, _marker_times(result))
    ax.scatter(m[..., i].ravel(), m[..., j].ravel(), s=5, zorder=2, c=_repeat_colors(lines, len(m)))
    ax.plot(x[0, :, i], x[0, :, j], "o", color="k", ms=3.5, zorder=3)
    ax.plot(x[-1, :, i], x[-1, :, j], "s", color="tab:red", ms=3.5, zorder=3)
    lost = _loss_points(result)
    if len(lost):
        ax.plot(lost[:, i], lost[:, j], "X", color="crimson", mec="k", ms=8, zorder=4)
    for o, track, moving in _obstacle_tracks(result, result.t):
        if moving:
            ax.plot(track[:, i], track[:, j], color="0.35", ls="--", lw=1, zorder=1)
            ax.add_patch(Circle((track[0, i], track[0, j]), o["radius"], fill=False, color="0.35", ls=":", lw=1))
        ax.add_patch(Circle((track[-1, i], track[-1, j]), o["radius"], facecolor="0.75", edgecolor="k",
                            alpha=0.7, lw=1.2, zorder=1))
    shown = particles(result).draw_plane(ax, i, j, _extent([result], i, j))
    for line in formation_target(result):
        ax.plot(line[:, i], line[:, j], color=TARGET_COLOR, ls="-.", lw=1.2, zorder=2)
    ax.set_xlabel(f"{_AXIS[i]} [m]")
    ax.set_ylabel(f"{_AXIS[j]} [m]")
    ax.set_aspect("equal", adjustable=adjustable)
    ax.set_title(title)
    if legend:  # a standalone view; a figure of several panels has one legend below them and no bar
        craft_colorbar(fig, ax, x.shape[1])
        _outside_legend(ax, _legend_handles(result, depth, shown))
    return fig


def top_view(result, ax=None, legend=True) -> Figure:
    """Trajectories seen from above (x-y plane), obstacles as circles whatever their z."""
    return _plane(result, ax, "top", f"Top view (x-y), {_total(result)}", legend)


def side_view(result, ax=None, legend=True) -> Figure:
    """Trajectories seen from the side (x-z plane), obstacles as circles whatever their y."""
    return _plane(result, ax, "side", f"Side view (x-z), {_total(result)}", legend)


def fuel(result, craft=None, ax=None, label=None, color="tab:blue") -> Figure:
    """Cumulative fuel of one craft against time (default: the hungriest craft)."""
    fig, ax = _new_axes(ax, figsize=(7, 4.5))
    i = result.hungriest_craft if craft is None else int(craft)
    if not 0 <= i < result.positions.shape[1]:
        raise ValueError(f"craft = {craft!r}: no such craft (0..{result.positions.shape[1] - 1})")
    unit = _unit(result)
    ax.plot(result.t, result.fuel[:, i], color=color, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"cumulative fuel [{unit}]")
    ax.set_title(f"Fuel of craft {i}: {result.fuel_per_craft[i]:.4g} {unit}")
    ax.grid(alpha=0.3)
    return fig


def overview(result) -> Figure:
    """Top view, side view and the hungriest craft's fuel in one figure (one legend below)."""
    fig = Figure(figsize=(15, 5), layout="constrained")
    axes = fig.subplots(1, 3)
    _plane(result, axes[0], "top", "Top view (x-y)", legend=False)
    _plane(result, axes[1], "side", "Side view (x-z)", legend=False)
    fuel(result, ax=axes[2])
    fig.suptitle(f"{result.scenario.count} craft, {_total(result)}")
    _figure_legend(fig, _legend_handles(result, "depth"))
    return fig
