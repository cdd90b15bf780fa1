"""A flight as a movie (top and side views), exported by :mod:`swarmc.plot`.

MP4 is encoded by the ffmpeg that the imageio-ffmpeg wheel ships (no system
ffmpeg needed); GIF (Pillow) only for a ``.gif`` path. The movie is written
to a temporary file beside ``path`` and renamed when whole.
"""

from __future__ import annotations

import math
import numbers
import os

import numpy as np
from matplotlib import rc_context
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from .plot_flight import _AXIS, _PLANES, _at, _extent, _obstacle_tracks, _unit
from .plot_scene import craft_colors
from .progress import Progress, checked_progress

__all__ = ["animate", "MAX_DEFAULT_FRAMES"]

MAX_DEFAULT_FRAMES = 300  # frames=None: one per output sample up to this many (15 s at 20 fps), else evenly spaced


def _frame_times(result, frames) -> np.ndarray:
    if frames is None:
        t = np.asarray(result.t)
        return t if len(t) <= MAX_DEFAULT_FRAMES else np.linspace(t[0], t[-1], MAX_DEFAULT_FRAMES)
    if isinstance(frames, bool) or not isinstance(frames, numbers.Integral) or frames < 1:
        raise ValueError(f"frames = {frames!r}: expected an int >= 1 (or None: one per output sample, "
                         f"at most {MAX_DEFAULT_FRAMES})")
    return np.linspace(result.t[0], result.t[-1], int(frames))


def _writer(path: str, fps: float):
    """The writer for the path's suffix: .mp4 through imageio-ffmpeg's encoder, .gif through Pillow."""
    from matplotlib.animation import FFMpegWriter, PillowWriter

    ext = os.path.splitext(path)[1].lower()
    if ext == ".gif":
        return PillowWriter(fps=fps), {}
    if ext != ".mp4":
        raise ValueError(f"path = {path!r}: expected a .mp4 or .gif file")
    import imageio_ffmpeg

    # yuv420p: the pixel format every player reads (ffmpeg's default for RGB frames is not).
    return FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"]), \
        {"animation.ffmpeg_path": imageio_ffmpeg.get_ffmpeg_exe()}


def animate(result, path, fps: float = 20, frames: int | None = None, dpi: int = 100,
            progress: bool | None = None) -> str:
    """Write the flight as a movie: top and side views, the craft with their
    trails, the obstacles where they are, a time stamp in every frame.

    path: a ``.mp4`` (H.264, encoded by imageio-ffmpeg's ffmpeg) or a
    ``.gif`` (Pillow; much larger). fps: frames a second of the movie.
    frames: how many, at evenly spaced times on [t_0, t_end] (positions
    interpolated linearly); None: one per output sample, or
    ``MAX_DEFAULT_FRAMES`` evenly spaced when there are more. progress: a
    tqdm bar over the frames (default: when stderr is a terminal). The movie
    is whole or not written. Returns the path written.
    """
    path = os.fspath(path)
    if isinstance(fps, bool) or not isinstance(fps, numbers.Real) or not (math.isfinite(fps) and fps > 0):
        raise ValueError(f"fps = {fps!r}: expected a positive number of frames a second")
    if isinstance(dpi, bool) or not isinstance(dpi, numbers.Integral) or dpi < 1:
        raise ValueError(f"dpi = {dpi!r}: expected a positive int")
    checked_progress(progress)
    times = _frame_times(result, frames)
    writer, rc = _writer(path, float(fps))
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f"path = {path!r}: no such directory {folder!r}")

    fig = Figure(figsize=(12, 5), layout="constrained")
    axes = fig.subplots(1, 2)
    x = result.positions
    n = x.shape[1]
    tracks = list(_obstacle_tracks(result, times))
    artists = []
    for ax, view in zip(axes, ("top", "side")):
        i, j = _PLANES[view]
        ghosts = ax.plot(x[:, :, i], x[:, :, j], lw=0.6, alpha=0.2)
        for ghost, color in zip(ghosts, craft_colors(n)):
            ghost.set_color(color)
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
    bar = Progress(len(times), "animate", "frames", progress)
    # Beside the target, with its suffix (the writer picks the format by it).
    partial = os.path.join(folder, f".{os.path.basename(path)}.partial{os.getpid()}{os.path.splitext(path)[1]}")
    try:
        with rc_context(rc), writer.saving(fig, partial, dpi):
            _frames(result, times, now, artists, tracks, stamp, writer, bar)
        os.replace(partial, path)
    finally:
        bar.close()
        if os.path.exists(partial):
            os.remove(partial)
    return path


def _frames(result, times, now, artists, tracks, stamp, writer, bar) -> None:
    x = result.positions
    n = x.shape[1]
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
        bar.update(f + 1)


def _fuel_at(result, t) -> float:
    return float(np.interp(t, result.t, result.fuel.sum(axis=1)))
