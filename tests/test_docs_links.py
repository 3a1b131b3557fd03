"""Every link between the project's documents resolves: the reference pages in
``docs/``, the dated reports in ``docs/reports/``, the README, the changelog and the
studies' READMEs under ``runs/``.

Two kinds of reference are checked: Markdown links (``[text](path)``, relative to the
file that holds them) and the plain paths into ``docs/`` that prose, docstrings and
config comments write relative to the repository's root. A page moved without
fixing what points at it fails here, naming the file, the line and the path."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MARKDOWN_LINK = re.compile(r"\]\(([^)\s]+)\)")
DOCS_PATH = re.compile(r"(?<![\w/.])docs/[\w./-]+\.md")
TEXT = (".md", ".py", ".toml", ".sh", ".cff")


def _tracked() -> list[Path]:
    out = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    return [ROOT / p for p in out if p.endswith(TEXT) or p == "Makefile"]


def _lines(path: Path):
    try:
        text = path.read_text()
    except (UnicodeDecodeError, FileNotFoundError):
        return
    yield from enumerate(text.splitlines(), 1)


def test_markdown_links_resolve() -> None:
    broken, seen = [], 0
    for path in _tracked():
        if path.suffix != ".md":
            continue
        for n, line in _lines(path):
            for target in MARKDOWN_LINK.findall(line):
                if re.match(r"[a-z]+:", target) or target.startswith("#"):
                    continue  # a URL or an anchor in the same page
                seen += 1
                if not (path.parent / target.split("#")[0]).exists():
                    broken.append(f"{path.relative_to(ROOT)}:{n}: {target}")
    assert seen > 40 and not broken, broken


def test_docs_paths_in_prose_and_code_resolve() -> None:
    broken, seen = [], 0
    for path in _tracked():
        rel = str(path.relative_to(ROOT))
        for n, line in _lines(path):
            for target in DOCS_PATH.findall(line):
                seen += 1
                if not (ROOT / target).exists():
                    broken.append(f"{rel}:{n}: {target}")
    assert seen > 40 and not broken, broken


def test_the_reports_open_with_a_summary() -> None:
    """Each dated report in docs/reports/ opens, under its title, with a summary that
    says what was asked, what was found, the verdict and the files behind it."""
    reports = sorted((ROOT / "docs" / "reports").glob("*.md"))
    assert {p.name for p in reports} >= {"reproduction.md", "diagnostics.md", "defense-audit.md"}
    for report in reports:
        lines = report.read_text().splitlines()
        assert lines[0].startswith("# ") and lines[2] == "## Summary", report.name
        end = next(i for i, line in enumerate(lines[3:], 3) if line.startswith("## "))
        summary = "\n".join(lines[3:end])
        assert "**Files.**" in summary, report.name
        assert re.search(r"\*\*(Asked|What this is)", summary), report.name
        assert "verdict" in summary.lower(), report.name
        assert len(summary.split()) < 500, f"{report.name}: a summary is read in a minute"


def test_reference_pages_carry_no_dated_notes() -> None:
    """Dates belong to reports: a reference page says what is, and points to the
    report for when and how it was measured."""
    dated = re.compile(r"20\d\d-\d\d-\d\d|\d{1,2} Dec 20\d\d|\bsession \d")
    found = [
        f"{page.name}:{n}"
        for page in sorted((ROOT / "docs").glob("*.md"))
        for n, line in _lines(page)
        if dated.search(line)
    ]
    assert not found, found
