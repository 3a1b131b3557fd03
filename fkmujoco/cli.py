"""``fkmujoco`` command line: sub-commands, one-line errors, no tracebacks.

Every error that ends a run is one line and an exit code of
:class:`fkmujoco.errors.Exit` (docs/robustness.md). Ctrl-C and SIGTERM stop a run the
same way (finished results are kept; the same command resumes); a second one while
the first is being handled exits at once.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import signal
import sys
import threading
from collections.abc import Iterator, Sequence

from fkmujoco.commands import COMMANDS
from fkmujoco.errors import (
    ClusterError,
    Exit,
    SimulationError,
    UserError,
    WorkerLost,
    os_error_line,
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, like UserError
        self.exit(2, f"{self.prog}: error: {message}\n")


def version_text() -> str:
    """``fkmujoco 0.2.0 on MuJoCo 4.1.0 (Python 3.11.7)``: read from the installed
    packages' metadata, so that it answers at once (MuJoCo is not imported)."""
    import platform

    from fkmujoco.provenance import package_version

    return (
        f"fkmujoco {package_version('fkmujoco')} on MuJoCo {package_version('mujoco')} "
        f"(Python {platform.python_version()})"
    )


class _Version(argparse.Action):
    """``--version``, its text made only when asked for (argparse's own action wants
    the text when the parser is built, which every command would pay for)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: object) -> None:
        super().__init__(option_strings, dest, nargs=0, help="print the version and exit")

    def __call__(self, parser: argparse.ArgumentParser, *args: object) -> None:
        print(version_text())  # to stdout, as argparse's own version action does
        parser.exit(0)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="fkmujoco",
        description="RoboCup SSL offensive free kicks in MuJoCo, and online learning of "
        "which free-kick plan to run (GP-UCB).",
    )
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"fkmujoco.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"fkmujoco.commands.{name}":
                raise
            continue  # a command not written yet
        module.register(sub)
    return parser


class _Stop:
    """Ctrl-C and SIGTERM while a command runs: the first raises KeyboardInterrupt
    (the run stops as on Ctrl-C, keeping what it finished), a second one exits at once,
    without waiting for anything (worker processes die with their parent)."""

    def __init__(self) -> None:
        self.signal: int | None = None

    def __call__(self, signum: int, frame: object) -> None:
        if self.signal is not None:
            os.write(2, b"fkmujoco: interrupted again: exiting now\n")
            os._exit(128 + signum)
        self.signal = signum
        raise KeyboardInterrupt


@contextlib.contextmanager
def _stop_signals() -> Iterator[_Stop]:
    """Install :class:`_Stop` for SIGINT and SIGTERM (in the main thread; a signal that
    was ignored when the process started stays ignored), and restore the handlers after
    a run that got neither (after one that did, the process is ending: a second signal
    must still exit at once while the interpreter shuts down)."""
    stop = _Stop()
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return
    old = {}
    for sig, default in (
        (signal.SIGINT, signal.default_int_handler),
        (signal.SIGTERM, signal.SIG_DFL),
    ):
        current = signal.getsignal(sig)
        if current is default:
            old[sig] = current
            signal.signal(sig, stop)
    try:
        yield stop
    finally:
        if stop.signal is None:
            for sig, handler in old.items():
                signal.signal(sig, handler)


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or a usage error already printed on one line
        return int(exc.code or 0)
    from fkmujoco.provenance import check_validated

    check_validated()
    with _stop_signals() as stop:
        try:
            return int(args.func(args) or 0)
        except UserError as exc:  # bad input (2), or a folder not writable (7)
            print(f"fkmujoco: error: {exc}", file=sys.stderr)
            return exc.exit_code
        except SimulationError as exc:
            print(f"fkmujoco: simulation error: {exc}", file=sys.stderr)
            return Exit.SIMULATION
        except (WorkerLost, ClusterError) as exc:
            print(f"fkmujoco: error: {exc}", file=sys.stderr)
            return exc.exit_code
        except KeyboardInterrupt:
            if stop.signal == signal.SIGTERM:
                print("fkmujoco: terminated (SIGTERM); finished results are kept", file=sys.stderr)
                return Exit.TERMINATED
            print("fkmujoco: interrupted", file=sys.stderr)
            return Exit.INTERRUPTED
        except BrokenPipeError:
            return Exit.OK
        except OSError as exc:  # the disk, the folder: one line with the cause
            code, line = os_error_line(exc)
            print(f"fkmujoco: error: {line}", file=sys.stderr)
            return code
