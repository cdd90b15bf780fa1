"""swarmc_cli's hand-over: a command line with a flag that needs Python
(cpp/cli/handover.hpp's table: ``--scheduler`` today) is parsed and validated
by swarmc_cli, which then runs ``python -m swarmc.handover`` with the command
as a normalised job (JSON) on stdin (or in the file given as the one
argument). This module only runs jobs: the flag's runner in :data:`RUNNERS`
does the work and prints and writes through the engine's own writers; the
exit codes and the one-line errors are the CLI's (docs/architecture.md, "A
command that runs in Python").
"""

from __future__ import annotations

import json
import signal
import sys

from . import cluster
from .cli_job import BAD_INPUT, FAILED, INTERRUPTED, error
from .executors import SchedulerLost

#: Each hand-over flag's runner: run(job, value) -> exit code.
RUNNERS = {"--scheduler": cluster.run}


def main(argv=None) -> int:
    """Run the job on stdin (or in the file argv[0]); returns the exit code."""
    argv = sys.argv[1:] if argv is None else argv
    signal.signal(signal.SIGTERM, signal.default_int_handler)  # SIGTERM stops like Ctrl-C
    try:
        if argv:
            with open(argv[0]) as f:
                job = json.load(f)
        else:
            job = json.load(sys.stdin)
        ((flag, value),) = job["python"].items()
        return RUNNERS[flag](job, value)
    except KeyboardInterrupt:
        error("interrupted")
        return INTERRUPTED
    except (ValueError, TypeError) as e:  # swarmc_cli checked the input: what is left is the job's
        error(e)
        return BAD_INPUT
    except (SchedulerLost, RuntimeError, OSError, KeyError) as e:
        error(e)
        return FAILED


if __name__ == "__main__":
    sys.exit(main())
