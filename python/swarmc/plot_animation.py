"""A flight as a movie (top and side views), exported by :mod:`swarmc.plot`."""

from __future__ import annotations

import numbers
import os

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from .plot_flight import _AXIS, _PLANES, _at, _extent, _obstacle_tracks, _unit

__all__ = ["animate"]


def animate(result, path, fps: float = 20, frames: int | None = None, dpi: int = 100) -> str:
    """Write the flight as a movie: top and side views, the craft with their
    trails, the obstacles where they are, a time stamp in every frame.

    One frame per output sample (``len(result.t)`` frames), or ``frames``
    evenly spaced times on [t_0, t_end] (positions interpolated linearly).
    An MP4 (or any suffix but .gif) through ffmpeg when matplotlib finds it;
    a GIF through Pillow for a .gif path or without ffmpeg (the suffix then
    becomes .gif). Returns the path written.
    """
    from matplotlib.animation import FFMpegWriter, PillowWriter

    if frames is not None and (isinstance(frames, bool) or not isinstance(frames, numbers.Integral) or frames < 1):
        raise ValueError(f"frames = {frames!r}: expected an int >= 1 (or None: one per output sample)")
    times = np.asarray(result.t) if frames is None else np.linspace(result.t[0], result.t[-1], frames)
    path = os.fspath(path)
    root, ext = os.path.splitext(path)
    if ext.lower() != ".gif" and FFMpegWriter.isAvailable():
        writer = FFMpegWriter(fps=fps)
    else:
        path, writer = root + ".gif", PillowWriter(fps=fps)

    fig = Figure(figsize=(12, 5), layout="constrained")
    axes = fig.subplots(1, 2)
    x = result.positions
    n = x.shape[1]
    tracks = list(_obstacle_tracks(result, times))
    artists = []
    for ax, view in zip(axes, ("top", "side")):
        i, j = _PLANES[view]
        ghosts = ax.plot(x[:, :, i], x[:, :, j], lw=0.6, alpha=0.2)
        trails = [ax.plot([], [], lw=1.0, color=g.get_color())[0] for g in ghosts]
        craft = ax.scatter(x[0, :, i], x[0, :, j], s=12, c=[g.get_color() for g in ghosts], zorder=3)
        for o, tr, moving in tracks:
            if moving:
                ax.plot(tr[:, i], tr[:, j], color="0.35", ls="--", lw=0.8, alpha=0.6)
        circles = [ax.add_patch(Circle((tr[0, i], tr[0, j]), o["radius"], facecolor="0.75", edgecolor="k",
                                       alpha=0.7)) for o, tr, _ in tracks]
        xlim, ylim = _extent([result], i, j)
        ax.set(xlim=xlim, ylim=ylim, xlabel=f"{_AXIS[i]} [m]", ylabel=f"{_AXIS[j]} [m]",
               title=f"{'Top' if view == 'top' else 'Side'} view ({_AXIS[i]}-{_AXIS[j]}; obstacles at any "
                     f"{_AXIS[3 - i - j]})")
        ax.set_aspect("equal", adjustable="box")
        artists.append((i, j, trails, craft, circles))
    stamp = fig.suptitle("")
    now = _at(result, times)
    with writer.saving(fig, path, dpi):
        for f, t in enumerate(times):
            k = np.searchsorted(result.t, t, side="right")
            for i, j, trails, craft, circles in artists:
                for c in range(n):
                    trails[c].set_data(np.append(x[:k, c, i], now[f, c, i]), np.append(x[:k, c, j], now[f, c, j]))
                craft.set_offsets(now[f][:, [i, j]])
                for circle, (_, tr, _) in zip(circles, tracks):
                    circle.center = (tr[f, i], tr[f, j])
            stamp.set_text(f"t = {t:6.2f} s   ({n} craft, fuel so far {_fuel_at(result, t):.4g} "
                           f"{_unit(result)})")
            writer.grab_frame()
    return path


def _fuel_at(result, t) -> float:
    return float(np.interp(t, result.t, result.fuel.sum(axis=1)))
