"""Figures of robust optimisation (MODEL.md section 7), exported by :mod:`swarmc.plot`:
the out-of-sample fuel and violations of optima under the same dispersions,
and the nominal against the robust optimum's flight."""

from __future__ import annotations

from typing import Mapping

import numpy as np
from matplotlib.figure import Figure

from . import _core
from .plot_flight import _PLANES, _extent, _figure_legend, _legend_handles, _plane, _total

__all__ = ["robust_comparison", "robust_before_after"]


def robust_comparison(validations: Mapping[str, Mapping], unit: str = "J") -> Figure:
    """Optima under the same dispersions, from their ensemble statistics
    (``OptimizeResult.validation`` or ``swarmc.robust.out_of_sample``), keyed
    by a label: the fuel histograms with each mean (solid) and quantile
    (dashed) marked, and P(violation) by constraint with 95 % Wilson
    intervals (the last group: any constraint, failed samples included)."""
    if not validations:
        raise ValueError("robust_comparison() needs at least one set of statistics")
    fig = Figure(figsize=(13, 5), layout="constrained")
    hist, bars = fig.subplots(1, 2, width_ratios=[1.3, 1])
    fuels = [np.asarray(v["fuel"], dtype=float) for v in validations.values()]
    finite = np.concatenate([f[np.isfinite(f)] for f in fuels])
    edges = np.histogram_bin_edges(finite, bins=40) if finite.size else 10
    names = list(next(iter(validations.values()))["violations"]) + ["any"]
    width = 0.8 / len(validations)
    for k, (label, v) in enumerate(validations.items()):
        color = f"C{k}"
        f = fuels[k][np.isfinite(fuels[k])]
        hist.hist(f, bins=edges, color=color, alpha=0.5,
                  label=f"{label}: mean {v['mean']:.4g}, q{v['alpha']:g} {v['quantile']:.4g} {unit}")
        hist.axvline(v["mean"], color=color, lw=1.5)
        hist.axvline(v["quantile"], color=color, lw=1.2, ls="--")
        n = v["samples"]
        counts = [v["violations"][c] for c in names[:-1]] + [v["violating"]]
        props = np.array([_core.wilson_interval(int(c), n) for c in counts])
        x = np.arange(len(names)) + (k - (len(validations) - 1) / 2) * width
        bars.bar(x, props[:, 0], width, color=color, label=label,
                 yerr=[props[:, 0] - props[:, 1], props[:, 2] - props[:, 0]], capsize=3)
    hist.set_xlabel(f"total fuel [{unit}]")
    hist.set_ylabel("samples")
    hist.set_title(f"Fuel over {next(iter(validations.values()))['samples']} dispersed samples")
    hist.legend(fontsize="small")
    bars.set_xticks(np.arange(len(names)), names, rotation=20)
    bars.set_ylim(0, 1.05)
    bars.set_ylabel("P(violation)")
    bars.set_title("P(violation) by constraint (95 % Wilson intervals)")
    bars.legend(fontsize="small")
    bars.grid(axis="y", alpha=0.3)
    return fig


def robust_before_after(nominal, robust,
                        title: str = "Before (nominal optimum) and after (robust optimum), undispersed") -> Figure:
    """The nominal (before) and the robust (after) optimum's flights, two
    SimulationResults (by default the undispersed ones: ``title`` says what
    they are), as top views on shared, equal axes; losses are marked."""
    if nominal is None or robust is None:
        raise ValueError("robust_before_after(): both optima need a successful simulation")
    fig = Figure(figsize=(13, 5.5), layout="constrained")
    axes = fig.subplots(1, 2, sharex=True, sharey=True)
    _plane(nominal, axes[0], "top", f"Nominal optimum: {_total(nominal)}", legend=False, adjustable="box")
    _plane(robust, axes[1], "top", f"Robust optimum: {_total(robust)}", legend=False, adjustable="box")
    xlim, ylim = _extent([nominal, robust], *_PLANES["top"])
    axes[0].set_xlim(xlim)
    axes[0].set_ylim(ylim)
    fig.suptitle(title)
    # The legend's loss entry from whichever flight lost more craft.
    _figure_legend(fig, _legend_handles(max(nominal, robust, key=lambda r: len(getattr(r, "lost", []))), "z"))
    return fig
