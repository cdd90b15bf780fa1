"""Figures of an ensemble (:func:`swarmc.ensemble`): the fuel distribution with
its statistics, the violation probability by constraint, and sampled
trajectories over the nominal. Available as ``swarmc.plot.ensemble`` and
``swarmc.plot.ensemble_trajectories``.
"""

from __future__ import annotations

import numbers

import numpy as np
from matplotlib.figure import Figure

from .batch import simulate_many
from .plot_flight import _extent, _obstacle_tracks, _sphere
from .plot_scene import TARGET_COLOR, formation_target, particles, probability_limit, violation_intervals
from .simulation import fuel_unit, simulate

__all__ = ["ensemble", "ensemble_trajectories"]


def _fuel_unit(e) -> str:
    return fuel_unit(e.nominal.simulation["fuel_metric"])


def ensemble(e, alpha: float = 0.9) -> Figure:
    """Left: the fuel histogram with the mean, the alpha-quantile and CVaR_alpha
    marked. Right: P(violation) by constraint (and over all) with 95 % Wilson intervals."""
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    hist, bars = fig.subplots(1, 2, width_ratios=(3, 2))
    fuel = e.fuel[np.isfinite(e.fuel)]
    unit = _fuel_unit(e)
    hist.hist(fuel, bins=max(5, min(50, int(np.sqrt(max(fuel.size, 1))) * 2)), color="tab:blue", alpha=0.7)
    marks = (("mean", e.mean, "k", "-"), (f"quantile {alpha:g}", e.quantile(alpha), "tab:orange", "--"),
             (f"CVaR {alpha:g}", e.cvar(alpha), "tab:red", ":"))
    for label, value, color, style in marks:
        hist.axvline(value, color=color, ls=style, lw=1.5, label=f"{label} {value:.4g} {unit}")
    hist.set_xlabel(f"total fuel [{unit}]")
    hist.set_ylabel("samples")
    hist.set_title(f"Fuel over {e.samples} samples ({e.failed} failed)")
    hist.legend(fontsize="small")

    names, props = violation_intervals(e.violations, round(e.p_violation * e.samples), e.samples)
    y = np.arange(len(names))
    bars.barh(y, props[:, 0], xerr=[props[:, 0] - props[:, 1], props[:, 2] - props[:, 0]],
              color=["tab:gray"] * (len(names) - 1) + ["tab:red"], capsize=3)
    bars.set_yticks(y, names)
    bars.set_xlim(0, probability_limit(props[:, 2].max()))
    bars.set_xlabel("P(violation), 95 % Wilson interval")
    lo, hi = e.p_violation_interval
    bars.set_title(f"P(violation) {e.p_violation:.3g} [{lo:.3g}, {hi:.3g}]")
    return fig


def ensemble_trajectories(e, k: int = 20, threads: int | None = None) -> Figure:
    """The first k samples' trajectories (re-simulated with output samples; thin)
    over the nominal scenario's (black, dashed), in 3D; each sample's obstacles
    at their radius where its flight ends (translucent spheres), the nominal's
    obstacle fields' particles and formation target."""
    if isinstance(k, bool) or not isinstance(k, numbers.Integral) or k < 1:
        raise ValueError(f"k = {k!r}: expected a positive int")
    k = min(int(k), e.samples)
    nominal = simulate(e.nominal)
    runs = [r for r in simulate_many([e.scenario(s) for s in range(k)], threads=threads) if not r.failed]
    fig = Figure(figsize=(9, 6), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    for r in runs:
        x = r.positions
        for c in range(x.shape[1]):
            ax.plot(x[:, c, 0], x[:, c, 1], x[:, c, 2], color="tab:blue", lw=0.7, alpha=0.45)
        for o, track, _ in _obstacle_tracks(r, r.t[-1:]):
            _sphere(ax, track[-1], o["radius"], color="0.5", alpha=0.12, linewidth=0)
    particles(nominal).draw_3d(ax, _extent([nominal], 0, 1, 2), _sphere)
    for line in formation_target(nominal):
        ax.plot(line[:, 0], line[:, 1], line[:, 2], color=TARGET_COLOR, ls="-.", lw=1.2)
    x = nominal.positions
    for c in range(x.shape[1]):
        ax.plot(x[:, c, 0], x[:, c, 1], x[:, c, 2], color="k", lw=0.8, ls="--")
    ax.set_xlabel("x [m]", labelpad=10)  # clear of the tick labels
    ax.set_ylabel("y [m]", labelpad=10)
    ax.set_zlabel("z [m]")
    ax.set_aspect("equal")
    ax.set_title(f"{len(runs)} samples (blue) over the nominal (black, dashed), nominal fuel "
                 f"{nominal.total_fuel:.4g} {_fuel_unit(e)}")
    return fig
