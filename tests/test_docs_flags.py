"""Every ``fkmujoco SUB --flag`` the docs name exists in that sub-command's parser.

The parser is built from :func:`fkmujoco.cli.build_parser` (what ``--help``
prints), so flags added or renamed in the code are checked without a list kept
by hand. Commands are found in fenced code blocks (with ``\\`` continuation
lines joined) and in inline code spans; an inline span may also start with a
sub-command's name (```learn --record```), as the docs write them in prose.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest

from fkmujoco.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]  # reports too
FLAG = re.compile(r"(?<![\w-])--[a-z][\w-]*")


def sub_parsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def code_segments(text: str) -> list[str]:
    """Logical lines of fenced code blocks, and inline code spans outside them."""
    out = []
    fenced = re.compile(r"^```[^\n]*\n(.*?)^```", re.S | re.M)
    for block in fenced.findall(text):
        out += block.replace("\\\n", " ").splitlines()
    prose = fenced.sub("", text)
    out += re.findall(r"`([^`\n]+)`", prose)
    return out


def named_flags(segment: str, commands: set[str]) -> list[tuple[str, str]]:
    """(sub-command, flag) pairs a segment names: each ``fkmujoco SUB`` (or a
    segment starting with SUB) with the flags up to the next command or pipe."""
    starts = [(m.start(), m.group(1)) for m in re.finditer(r"\bfkmujoco\s+([a-z][\w-]*)", segment)]
    first = segment.split(maxsplit=1)[0] if segment.strip() else ""
    if not starts and first in commands:
        starts = [(0, first)]
    out = []
    for k, (pos, sub) in enumerate(starts):
        if sub not in commands:
            continue
        end = starts[k + 1][0] if k + 1 < len(starts) else len(segment)
        part = re.split(r"\s(?:\||&&|;|#)\s?", segment[pos:end])[0]
        out += [(sub, flag) for flag in FLAG.findall(part)]
    return out


def test_the_extractor_reads_blocks_spans_and_prose():
    text = (
        "a `learn --record` b\n```sh\nfkmujoco truth --defense d \\\n  --workers 2  # x --no\n```\n"
    )
    pairs = [p for s in code_segments(text) for p in named_flags(s, {"learn", "truth"})]
    assert sorted(pairs) == [("learn", "--record"), ("truth", "--defense"), ("truth", "--workers")]


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_every_flag_a_doc_names_exists(doc):
    parsers = sub_parsers()
    wrong = []
    for segment in code_segments(doc.read_text()):
        for sub, flag in named_flags(segment, set(parsers)):
            if flag not in parsers[sub]._option_string_actions:
                wrong.append(f"fkmujoco {sub} {flag}  (in: {segment.strip()[:80]})")
    assert not wrong, (
        f"{doc.name} names flags that `fkmujoco SUB --help` does not have:\n" + "\n".join(wrong)
    )


def test_the_docs_name_some_flags():
    """The check is not vacuous: the docs name many sub-command flags."""
    parsers = sub_parsers()
    pairs = {
        p
        for doc in DOCS
        for s in code_segments(doc.read_text())
        for p in named_flags(s, set(parsers))
    }
    assert len(pairs) > 20
