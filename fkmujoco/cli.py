"""``fkmujoco`` command line: sub-commands, one-line errors, no tracebacks."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from fkmujoco.commands import COMMANDS
from fkmujoco.errors import SimulationError, UserError


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, like UserError
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="fkmujoco",
        description="RoboCup SSL offensive free kicks in MuJoCo, and online learning of "
        "which free-kick plan to run (GP-UCB).",
    )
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


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or a usage error already printed on one line
        return int(exc.code or 0)
    try:
        return int(args.func(args) or 0)
    except UserError as exc:
        print(f"fkmujoco: error: {exc}", file=sys.stderr)
        return 2
    except SimulationError as exc:
        print(f"fkmujoco: simulation error: {exc}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("fkmujoco: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
