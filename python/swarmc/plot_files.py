"""Figures written for a report: a PNG at 300 dpi and a vector PDF beside it,
cropped to what is drawn, each file whole or not at all. Exported by
:mod:`swarmc.plot` as ``save``."""

from __future__ import annotations

import os

from matplotlib.figure import Figure

__all__ = ["save", "REPORT_DPI"]

REPORT_DPI = 300  # what print asks of a raster figure


def _write(fig: Figure, path: str, **kw) -> None:
    partial = f"{path}.partial{os.getpid()}{os.path.splitext(path)[1]}"
    try:
        fig.savefig(partial, bbox_inches="tight", pad_inches=0.03, **kw)
        os.replace(partial, path)
    finally:
        if os.path.exists(partial):
            os.remove(partial)


def save(fig: Figure, path: str | os.PathLike, pdf: bool = True) -> list[str]:
    """Write ``fig`` to ``path`` (a .png, at REPORT_DPI) and, with ``pdf``, the same
    figure as a vector PDF beside it (the suffix .pdf). Returns the paths written."""
    if not isinstance(fig, Figure):
        raise TypeError(f"fig = {fig!r}: expected a matplotlib Figure")
    path = os.fspath(path)
    root, ext = os.path.splitext(path)
    if ext.lower() != ".png":
        raise ValueError(f"path = {path!r}: expected a .png file (the PDF is written beside it)")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f"path = {path!r}: no such directory {folder!r}")
    _write(fig, path, dpi=REPORT_DPI)
    written = [path]
    if pdf:
        _write(fig, root + ".pdf")
        written.append(root + ".pdf")
    return written
