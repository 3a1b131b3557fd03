"""The errors that reach the user as one line, and every exit code, in one place.

The command line (:mod:`fkmujoco.cli`) prints each of these errors on one line,
without a traceback, and exits with its code; ``fkmujoco replay`` and ``fkmujoco
physics`` return their verdicts with the codes here too. :data:`EXIT_CODES` is the
table docs/robustness.md shows (a test holds them equal), so a script that runs a
study can tell "run it again" (5, 6, 130, 143) from "fix the input" (2, 7) and from
"the result differs" (1, 4).
"""

from __future__ import annotations

import errno
from enum import IntEnum


class Exit(IntEnum):
    """The exit codes of ``fkmujoco``."""

    OK = 0
    DIFFERS = 1
    BAD_INPUT = 2
    SIMULATION = 3
    INCONSISTENT = 4
    WORKER_LOST = 5
    WRITE_FAILED = 6
    NOT_WRITABLE = 7
    CLUSTER = 8
    INTERRUPTED = 130
    TERMINATED = 143


EXIT_CODES: dict[Exit, str] = {
    Exit.OK: "success (replay: identical, or statistically consistent elsewhere)",
    Exit.DIFFERS: "replay: a kick came out differently on the machine and versions that made "
    "the study; physics: a validation check failed",
    Exit.BAD_INPUT: "bad input: a value, a file, an option, or a folder that holds another "
    "study (the line names it)",
    Exit.SIMULATION: "MuJoCo went unstable in an episode (its result is void)",
    Exit.INCONSISTENT: "replay elsewhere (another CPU or versions): the replayed goal rates "
    "are statistically inconsistent with the study's",
    Exit.WORKER_LOST: "a worker process died (killed, e.g. by the out-of-memory killer); "
    "finished results are kept: run the same command again",
    Exit.WRITE_FAILED: "a result could not be written (disk full, file size limit, I/O "
    "error); finished results are kept: free space and run again",
    Exit.NOT_WRITABLE: "the output folder or file is not writable (read-only file system, "
    "permissions)",
    Exit.CLUSTER: "the Ray cluster did not answer within --connect-timeout, or a worker runs "
    "other versions than the driver (without --allow-mixed)",
    Exit.INTERRUPTED: "interrupted (Ctrl-C); finished results are kept: run again to resume",
    Exit.TERMINATED: "stopped by SIGTERM; finished results are kept: run again to resume",
}


class UserError(ValueError):
    """Bad input from a user (a value, a file, an option).

    The command line prints ``fkmujoco: error: <message>`` and exits with 2,
    without a traceback, so the message must name the bad value.
    """

    exit_code = Exit.BAD_INPUT


class NotWritable(UserError):
    """An output folder or file that cannot be written to (a read-only file system,
    permissions): found before anything is played, exit 7."""

    exit_code = Exit.NOT_WRITABLE


class SimulationError(RuntimeError):
    """MuJoCo went unstable (NaN, warning); the episode's result is void."""

    exit_code = Exit.SIMULATION


class WorkerLost(RuntimeError):
    """A worker process died while the run was using it (its message says how)."""

    exit_code = Exit.WORKER_LOST


class ClusterError(RuntimeError):
    """The Ray cluster cannot be used as asked: it does not answer, or a worker runs
    other versions than the driver."""

    exit_code = Exit.CLUSTER


NO_SPACE = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG)
"""Disk full, quota reached, file size limit (``ulimit -f``)."""
NOT_WRITABLE = (errno.EROFS, errno.EACCES, errno.EPERM)


def os_error_line(exc: OSError) -> tuple[Exit, str]:
    """The exit code and the one line for an operating-system error of a run."""
    where = f"{exc.filename}: " if exc.filename else ""
    cause = exc.strerror or str(exc)
    if exc.errno in NOT_WRITABLE:
        return Exit.NOT_WRITABLE, f"cannot write {where}{cause}; give a writable folder"
    if exc.errno in NO_SPACE:
        hint = "the disk is full or a file size limit was reached"
        return Exit.WRITE_FAILED, (
            f"cannot write {where}{cause} ({hint}); finished results are kept: free space "
            "and run the same command again to resume"
        )
    return Exit.WRITE_FAILED, f"{where}{cause}"
