"""What a scenario holds, as every figure of flights draws it: the craft's
colours and the obstacles, explicit ones and the particles of its obstacle
fields (docs/model.md#model-obstacle-fields), each at its radius.

Colours: up to ``MAX_CYCLE_COLORS`` craft take the default colour cycle, one
colour each; more take ``CRAFT_COLORMAP`` by craft number (from 0, as in the
results), with a colour bar. Particles are drawn translucent at their radius
where the figure ends (a moving field's at the last sample), those outside
the plotted region left out; up to ``MAX_PARTICLE_SPHERES`` as spheres in 3-D,
more as points.
"""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps

from . import _core
from matplotlib.cm import ScalarMappable
from matplotlib.collections import PatchCollection
from matplotlib.colors import BoundaryNorm, to_rgba_array
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

__all__ = ["craft_colors", "craft_colorbar", "particles", "formation_target", "target_handle", "violation_intervals",
           "probability_limit", "PARTICLE_COLOR", "TARGET_COLOR", "MAX_CYCLE_COLORS"]

MAX_CYCLE_COLORS = 10  # the default cycle's distinct colours
CRAFT_COLORMAP = "viridis"
MAX_PARTICLE_SPHERES = 60  # a sphere a particle in 3-D up to this many, points beyond
PARTICLE_COLOR = "tab:brown"
PARTICLE_ALPHA = 0.35
TARGET_COLOR = "tab:green"


def craft_colors(n: int) -> np.ndarray:
    """(n, 4) RGBA, a distinct colour a craft: the cycle's first n, or the colormap over 0..n-1."""
    if n <= MAX_CYCLE_COLORS:
        return to_rgba_array([f"C{k}" for k in range(n)])
    return colormaps[CRAFT_COLORMAP](np.linspace(0.0, 1.0, n))


def craft_colorbar(fig, ax, n: int):
    """The colour bar that numbers the craft (only when the colormap colours them), else None."""
    if n <= MAX_CYCLE_COLORS:
        return None
    norm = BoundaryNorm(np.arange(-0.5, n), colormaps[CRAFT_COLORMAP].N)
    bar = fig.colorbar(ScalarMappable(norm=norm, cmap=CRAFT_COLORMAP), ax=ax, shrink=0.7, pad=0.02)
    bar.set_ticks(np.unique(np.linspace(0, n - 1, min(n, 6)).round().astype(int)))
    bar.set_label("craft (numbered from 0)")
    return bar


class Particles:
    """A result's obstacle-field particles where the figure ends: centres (k, 3) and radii (k,)."""

    def __init__(self, result):
        scenario = result.scenario
        self.fields = len(scenario.obstacle_fields)
        if not self.fields:
            self.centres, self.radii, self.moving = np.empty((0, 3)), np.empty(0), False
            return
        own = len(scenario.obstacles)
        drawn = scenario.expand().obstacles[own:]  # its own obstacles first, then the particles
        p0 = np.array([o["position"] for o in drawn], float).reshape(-1, 3)
        w = np.array([o["velocity"] for o in drawn], float).reshape(-1, 3)
        self.centres = p0 + w * result.t[-1]
        self.radii = np.array([o["radius"] for o in drawn], float)
        self.moving = bool(np.any(w))
        self.t_end = float(result.t[-1])

    @property
    def count(self) -> int:
        return len(self.radii)

    def inside(self, limits, axes=(0, 1, 2)) -> np.ndarray:
        """Which particles reach into the box `limits`, a (lo, hi) range for each of `axes`."""
        keep = np.ones(self.count, bool)
        for axis, (lo, hi) in zip(axes, limits):
            keep &= (self.centres[:, axis] + self.radii >= lo) & (self.centres[:, axis] - self.radii <= hi)
        return keep

    def draw_plane(self, ax, i: int, j: int, limits) -> int:
        """Circles at their radius in plane (i, j), inside `limits` ((x range), (y range)); returns how many."""
        keep = self.inside(limits, (i, j))
        if not keep.any():
            return 0
        circles = [Circle((c[i], c[j]), r) for c, r in zip(self.centres[keep], self.radii[keep])]
        ax.add_collection(PatchCollection(circles, facecolor=PARTICLE_COLOR, edgecolor="none",
                                          alpha=PARTICLE_ALPHA, zorder=1, label="_particles"))
        return int(keep.sum())

    def draw_3d(self, ax, limits, sphere) -> int:
        """Spheres (or points, for many) inside `limits` (three ranges); returns how many."""
        keep = self.inside(limits)
        centres, radii = self.centres[keep], self.radii[keep]
        if len(radii) <= MAX_PARTICLE_SPHERES:
            for c, r in zip(centres, radii):
                sphere(ax, c, r, color=PARTICLE_COLOR, alpha=PARTICLE_ALPHA, linewidth=0)
        else:
            ax.scatter(centres[:, 0], centres[:, 1], centres[:, 2], s=4, color=PARTICLE_COLOR,
                       alpha=PARTICLE_ALPHA, depthshade=False, label="_particles")
        return int(len(radii))

    def legend_handle(self, shown: int):
        """The legend's entry: how many particles of how many fields, and how many are in view."""
        if not self.count:
            return None
        fields = f"{self.fields} field" + ("s" if self.fields > 1 else "")
        when = f" at t = {self.t_end:g} s" if self.moving else ""
        inview = "" if shown == self.count else f", {shown} in view"
        return Line2D([], [], ls="", marker="o", ms=7, mfc=PARTICLE_COLOR, mec="none", alpha=0.6,
                      label=f"particles ({self.count} of {fields}{inview}){when}")


def particles(result) -> Particles:
    """The result's obstacle-field particles (none when its scenario has no field)."""
    return Particles(result)


def formation_target(result, points: int = 181) -> list[np.ndarray]:
    """The formation's target set where the flight ends (docs/model.md#model-observables), as polylines (P, 3):
    the ring of radius r about the axis k = (a, b, c) through the leader c(t_end) = c_0 + u_c t_end;
    for k = 0 the sphere of radius r, as its three great circles in the coordinate planes (each
    view's outline of it)."""
    p, motion = result.scenario.potential, result.scenario.motion
    centre = np.asarray(motion["center"], float) + np.asarray(motion["velocity"], float) * result.t[-1]
    k = np.array([p["a"], p["b"], p["c"]], float)
    phi = np.linspace(0.0, 2.0 * np.pi, points)
    ring = np.stack([np.cos(phi), np.sin(phi)], axis=1) * p["r"]
    if not k.any():
        planes = [(0, 1), (0, 2), (1, 2)]
        out = []
        for i, j in planes:
            line = np.tile(centre, (points, 1))
            line[:, i] += ring[:, 0]
            line[:, j] += ring[:, 1]
            out.append(line)
        return out
    axis = k / np.linalg.norm(k)
    # Two unit vectors normal to the axis: the ring's plane.
    helper = np.eye(3)[np.argmin(np.abs(axis))]
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    return [centre + np.outer(ring[:, 0], e1) + np.outer(ring[:, 1], e2)]


def target_handle(result):
    """The legend's entry for the formation target."""
    shape = "sphere" if not any(result.scenario.potential[x] for x in "abc") else "ring"
    return Line2D([], [], color=TARGET_COLOR, ls="-.", lw=1.2,
                  label=f"formation target ({shape}, r = {result.scenario.potential['r']:g} m, t = {result.t[-1]:g} s)")


def violation_intervals(violations, violating: int, samples: int):
    """The bars of P(violation): the names (each constraint, then "any") and each one's 95 % Wilson
    interval as rows (centre, lower, upper), from the samples violating it (``violating``: any)."""
    counts = list(violations.values()) + [violating]
    return list(violations) + ["any"], np.array([_core.wilson_interval(int(k), samples) for k in counts])


def probability_limit(top: float) -> float:
    """The upper limit of a probability axis whose largest interval ends at ``top``: its own scale,
    since probabilities of a few per cent would be invisible on [0, 1]."""
    return min(1.0, 1.15 * top) if top > 0 else 1.0
