"""What every study's entry point shares: argparse with one-line errors, the library's
``UserError`` as one line and exit 2, the repository root that defaults are relative
to, and how a path is written into a result.

A study's defaults name folders of this repository (``runs/...``), found from this
file, so that ``python -m studies.NAME`` means the same run from any directory. A path
written into a result is given relative to the repository root when it lies inside it,
so that a result names the same folder on every clone.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from fkmujoco.errors import UserError
from fkmujoco.files import write_atomic
from fkmujoco.values import argument
from fkmujoco.values import whole as whole_number

REPO = Path(__file__).resolve().parents[1]
"""The repository this studies/ folder belongs to."""


class StudyParser(argparse.ArgumentParser):
    """argparse with the command line's error style: one line, exit 2."""

    def error(self, message: str) -> None:
        self.exit(2, f"{self.prog}: error: {message}\n")


class _DefaultsHelp(argparse.ArgumentDefaultsHelpFormatter):
    """Each option's default in its help, unless there is none to show (None, a flag)."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        if action.default in (None, False):
            return action.help
        return super()._get_help_string(action)


def study_parser(module: str, doc: str | None) -> StudyParser:
    """The parser of ``python -m MODULE``, its description the module docstring's
    first paragraph (reST roles dropped)."""
    first = (doc or "").strip().split("\n\n")[0]
    text = re.sub(r":\w+:`~?([^`]+)`", r"\1", " ".join(first.split())).replace("``", "")
    return StudyParser(prog=f"python -m {module}", description=text, formatter_class=_DefaultsHelp)


def run_study(
    parser: argparse.ArgumentParser,
    body: Callable[[argparse.Namespace], int | None],
    argv: Sequence[str] | None = None,
) -> int:
    """Parse ``argv`` (default: the command line) and run ``body``; a ``UserError``
    becomes ``PROG: error: MESSAGE`` on stderr and exit status 2, no traceback."""
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or a usage error already printed on one line
        return int(exc.code or 0)
    try:
        return int(body(args) or 0)
    except UserError as exc:
        print(f"{parser.prog}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{parser.prog}: interrupted", file=sys.stderr)
        return 130


def whole(lo: int = 0) -> Callable[[str], int]:
    """An argparse type: a whole number at least ``lo`` (the library's one number parser,
    :func:`fkmujoco.values.whole`), or a one-line error naming it."""
    return argument(whole_number, at_least=lo)


def names(text: str) -> tuple[str, ...]:
    """An argparse type: comma-separated names (``time,angle``)."""
    out = tuple(n.strip() for n in text.split(",") if n.strip())
    if not out:
        raise argparse.ArgumentTypeError(f"{text!r} names nothing")
    return out


def shown(path: str | Path) -> str:
    """``path`` as a result records it: relative to the repository root when inside it,
    else as given."""
    p = Path(path)
    full = p.resolve()
    if full.is_relative_to(REPO):
        return Path(os.path.relpath(full, REPO)).as_posix()
    return str(p)


def write_result(path: str | Path, text: str) -> Path:
    """Write a result file whole (:func:`fkmujoco.files.write_atomic`: a temporary file
    beside it, fsynced, then renamed), so that an interrupted study leaves the old file
    or the new one, never half of one."""
    write_atomic(path, text)
    return Path(path)
