"""Figures of robust optimisation (docs/model.md#model-uncertainty), exported by :mod:`swarmc.plot`:
the out-of-sample fuel and violations of optima under the same dispersions,
and the nominal against the robust optimum's flight."""

from __future__ import annotations

from typing import Mapping

import numpy as np
from matplotlib.figure import Figure

from .ensemble import EnsembleResult
from .plot_flight import _PLANES, _extent, _figure_legend, _legend_handles, _plane, _total
from .plot_scene import probability_limit, violation_intervals

__all__ = ["robust_comparison", "robust_before_after"]


def _statistics(label, v, alpha: float) -> dict:
    """One optimum's statistics as robust_comparison draws them, from an EnsembleResult, its
    ``to_dict()``, or a validation's statistics (``OptimizeResult.validation``): fuel, mean, the
    alpha-quantile, samples, the violations by constraint and the samples violating any."""
    if isinstance(v, Mapping) and "provenance" in v:  # an ensemble's dict (EnsembleResult.to_dict)
        v = EnsembleResult(v)
    if isinstance(v, EnsembleResult):
        return {"fuel": v.fuel, "mean": v.mean, "alpha": alpha, "quantile": v.quantile(alpha), "samples": v.samples,
                "violations": v.violations, "violating": round(v.p_violation * v.samples)}
    if isinstance(v, Mapping) and {"fuel", "mean", "quantile", "alpha", "samples", "violations", "violating"} <= set(v):
        return dict(v)
    raise TypeError(f"robust_comparison(): {label!r} = {type(v).__name__}: expected an EnsembleResult, its "
                    "to_dict(), or a validation's statistics (OptimizeResult.validation)")


def robust_comparison(validations: Mapping[str, object], unit: str = "J", alpha: float = 0.9) -> Figure:
    """Optima under the same dispersions, keyed by a label: each an
    :class:`~swarmc.EnsembleResult` (its quantile at ``alpha``), its
    ``to_dict()``, or a validation's statistics (``OptimizeResult.validation``
    or ``swarmc.robust.out_of_sample``, at their own alpha). Left: the fuel
    histograms, each mean (solid line) and quantile (dashed) marked. Right:
    P(violation) by constraint with 95 % Wilson intervals (the last group: any
    constraint, failed samples included), on an axis scaled to the largest
    interval."""
    if not isinstance(validations, Mapping) or not validations:
        raise ValueError("robust_comparison() needs a dict of at least one label -> statistics")
    stats = {label: _statistics(label, v, alpha) for label, v in validations.items()}
    fig = Figure(figsize=(13, 5), layout="constrained")
    hist, bars = fig.subplots(1, 2, width_ratios=[1.3, 1])
    fuels = [np.asarray(v["fuel"], dtype=float) for v in stats.values()]
    finite = np.concatenate([f[np.isfinite(f)] for f in fuels])
    edges = np.histogram_bin_edges(finite, bins=40) if finite.size else 10
    names = list(next(iter(stats.values()))["violations"]) + ["any"]
    width = 0.8 / len(stats)
    top = 0.0
    for k, (label, v) in enumerate(stats.items()):
        color = f"C{k}"
        f = fuels[k][np.isfinite(fuels[k])]
        hist.hist(f, bins=edges, color=color, alpha=0.5,
                  label=f"{label}: mean {v['mean']:.4g} {unit}, quantile {v['alpha']:g} {v['quantile']:.4g} {unit}")
        hist.axvline(v["mean"], color=color, lw=1.5)
        hist.axvline(v["quantile"], color=color, lw=1.2, ls="--")
        _, props = violation_intervals({c: v["violations"][c] for c in names[:-1]}, v["violating"], v["samples"])
        top = max(top, props[:, 2].max())
        x = np.arange(len(names)) + (k - (len(stats) - 1) / 2) * width
        bars.bar(x, props[:, 0], width, color=color, label=label,
                 yerr=[props[:, 0] - props[:, 1], props[:, 2] - props[:, 0]], capsize=3)
    hist.set_xlabel(f"total fuel [{unit}]")
    hist.set_ylabel("samples")
    hist.set_title(f"Fuel over {next(iter(stats.values()))['samples']} dispersed samples "
                   "(solid: mean, dashed: quantile)")
    hist.legend(fontsize="small")
    bars.set_xticks(np.arange(len(names)), names, rotation=20)
    bars.set_ylim(0, probability_limit(top))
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
