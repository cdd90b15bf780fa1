"""Progress of long work (optimisations, ensembles, batches, movies): a tqdm bar
where a terminal shows one, else lines through Python's ``logging`` (the
``"swarmc"`` logger, level INFO) at a steady cadence: every
``LOG_EVERY_SECONDS`` or each ``LOG_EVERY_FRACTION`` of the work, whichever
comes first, and when the work ends. ``logging.basicConfig(level="INFO")``
shows them; the jobs (``python -m swarmc.paper``, ``python -m swarmc.robust``)
do so when their stderr is not a terminal.

``progress``: True, a bar (wherever stderr goes); False, no bar; None (the
default), a bar on a terminal. Where no bar is drawn the log lines are
written.
"""

from __future__ import annotations

import logging
import sys
import time

__all__ = ["Progress", "LOG", "LOG_EVERY_SECONDS", "LOG_EVERY_FRACTION", "checked_progress", "log_unless_terminal"]

LOG = logging.getLogger("swarmc")
LOG_EVERY_SECONDS = 10.0
LOG_EVERY_FRACTION = 0.05


def log_unless_terminal() -> None:
    """For a job's main(): when stderr is not a terminal (a log file, a pipe), send the
    ``"swarmc"`` logger's INFO lines there, time-stamped (unless the logger has a handler)."""
    if sys.stderr.isatty() or LOG.handlers:
        return
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(asctime)s %(message)s", "%H:%M:%S"))
    LOG.addHandler(handler)
    LOG.setLevel(logging.INFO)


def checked_progress(progress) -> bool | None:
    if progress is not None and not isinstance(progress, bool):
        raise TypeError(f"progress = {progress!r}: expected True, False or None")
    return progress


class Progress:
    """``update(done, **fields)`` as the work goes on, ``close()`` at its end (or use ``with``)."""

    def __init__(self, total: int, desc: str, unit: str, progress: bool | None = None, initial: int = 0):
        self.total, self.desc, self.unit = int(total), desc, unit
        self.done = int(initial)
        show = sys.stderr.isatty() if checked_progress(progress) is None else progress
        self.bar = None
        if show:
            from tqdm.auto import tqdm

            self.bar = tqdm(total=self.total, initial=self.done, unit=unit, desc=desc, file=sys.stderr, leave=True)
        self._logged_at = time.monotonic()
        self._logged_done = self.done
        self._fields: dict = {}

    def update(self, done: int, total: int | None = None, **fields) -> None:
        """The work done so far (absolute), the total if it changed, and fields to show beside it."""
        if total is not None:
            self.total = int(total)
        self.done = int(done)
        self._fields = fields
        if self.bar is not None:
            self.bar.total = self.total
            self.bar.update(self.done - self.bar.n)
            if fields:
                self.bar.set_postfix(fields)
            return
        now = time.monotonic()
        step = max(1, int(LOG_EVERY_FRACTION * self.total)) if self.total else 1
        if now - self._logged_at >= LOG_EVERY_SECONDS or self.done - self._logged_done >= step:
            self._log()

    def _log(self) -> None:
        self._logged_at, self._logged_done = time.monotonic(), self.done
        share = f" ({self.done / self.total:.0%})" if self.total else ""
        extra = "".join(f", {k} {v}" for k, v in self._fields.items())
        LOG.info("%s: %d of %d %s%s%s", self.desc, self.done, self.total, self.unit, share, extra)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.done != self._logged_done or self.done == 0:
            self._log()

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
