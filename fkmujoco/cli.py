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
