"""What every runner of swarmc_cli's hand-over (:mod:`swarmc.handover`)
keeps of the CLI's conventions: its exit codes, its one-line errors, and its
output files written each on its own (as cpp/cli/outputs.hpp's OutputFiles)."""

from __future__ import annotations

import sys

BAD_INPUT, FAILED, INTERRUPTED = 2, 1, 130


def error(message) -> None:
    """The CLI's one line on stderr."""
    print("swarmc_cli: error: " + " ".join(str(message).splitlines()), file=sys.stderr, flush=True)


class Outputs:
    """A job's output files (flag -> path, checked by swarmc_cli before the hand-over):
    one that fails to write is reported on its line and the others are still written."""

    def __init__(self, paths: dict):
        self.paths, self.failed = dict(paths), False

    def write(self, flag: str, write_to) -> None:
        if flag not in self.paths:
            return
        try:
            write_to(self.paths[flag])
        except (OSError, RuntimeError, ValueError) as e:
            error(e)
            self.failed = True

    def status(self, code: int) -> int:
        """The work's own exit code when it is not 0, else FAILED once a write failed."""
        return FAILED if code == 0 and self.failed else code
