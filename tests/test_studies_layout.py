"""The library apart from the studies: fkmujoco never imports studies/, runs/ holds no code,
every study is an argparse entry point, and every command a document shows for a study
names that study and flags it has."""

from __future__ import annotations

import argparse
import ast
import importlib
import pkgutil
import re
import shlex
import subprocess
from pathlib import Path

import pytest

import studies

ROOT = Path(__file__).resolve().parents[1]
STUDIES = sorted(
    m.name for m in pkgutil.iter_modules(studies.__path__) if not m.name.startswith("_")
)
HELPERS = {"stats", "window"}
"""Modules the studies share (statistics, the report's regret windows): no entry point."""
ENTRY_POINTS = [m for m in STUDIES if m not in HELPERS]
DOCUMENTS = sorted(
    {ROOT / "README.md", *ROOT.glob("docs/**/*.md"), *ROOT.glob("runs/**/README.md"),
     *ROOT.glob("runs/**/*.sh")}
)  # fmt: skip
MOVED = re.compile(
    r"fkmujoco[./]experiments[./](transects|controls|pass_calibration|reproduce|early_stop)\b"
    r"|runs/[\w/-]+\.py\b"
)
"""How the docs named the studies before they moved (the module paths, the scripts)."""


def _python_files(folder: str) -> list[Path]:
    return sorted((ROOT / folder).rglob("*.py"))


def test_the_library_never_imports_the_studies():
    for f in _python_files("fkmujoco"):
        for node in ast.walk(ast.parse(f.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module or ""]
            assert not any(n == "studies" or n.startswith("studies.") for n in names), f


@pytest.mark.parametrize("folder", ["fkmujoco", "studies"])
def test_no_entry_point_parses_sys_argv_by_hand(folder):
    for f in _python_files(folder):
        for node in ast.walk(ast.parse(f.read_text())):
            is_argv = isinstance(node, ast.Attribute) and node.attr == "argv"
            assert not (is_argv and getattr(node.value, "id", None) == "sys"), f


def test_runs_holds_results_and_configs_only():
    tracked = subprocess.run(
        ["git", "ls-files", "runs"], cwd=ROOT, capture_output=True, text=True
    ).stdout.split()
    files = tracked or [str(p.relative_to(ROOT)) for p in (ROOT / "runs").rglob("*")]
    assert not [f for f in files if f.endswith(".py")]
    assert not [f for f in files if f.endswith("/.lock")]  # a run's lock is not a result


@pytest.mark.parametrize("name", ENTRY_POINTS)
def test_every_study_is_an_argparse_entry_point_with_help(name, capsys):
    module = importlib.import_module(f"studies.{name}")
    assert isinstance(module.build_parser(), argparse.ArgumentParser)
    assert module.main(["--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: python -m studies.{name}")
    assert "if __name__ ==" in Path(module.__file__).read_text()


def _commands(text: str) -> list[tuple[str, str]]:
    """(study, rest of the command line) of every ``python -m studies.NAME ...`` in a
    document, shell continuation lines joined, up to the end of its code span."""
    text = text.replace("\\\n", " ")
    found = re.finditer(r"python -m studies\.([a-z][a-z_]*)\b([^`\n|;&#]*)", text)
    return [(m.group(1), m.group(2)) for m in found]


def _options(parser: argparse.ArgumentParser) -> set[str]:
    out = set(parser._option_string_actions)
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                out |= _options(sub)
    return out


@pytest.mark.parametrize("doc", DOCUMENTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_documents_show_the_studies_by_their_entry_points(doc):
    text = doc.read_text()
    old = [m.group(0) for m in MOVED.finditer(text)]
    assert not old, f"{doc} names a study by its old place: {old}"
    for name, rest in _commands(text):
        assert name in ENTRY_POINTS, f"{doc}: no study {name!r}"
        known = _options(importlib.import_module(f"studies.{name}").build_parser())
        flags = [w.split("=")[0] for w in shlex.split(rest.replace("'", "")) if w.startswith("--")]
        assert set(flags) <= known, f"{doc}: python -m studies.{name} has no {set(flags) - known}"


def test_the_documents_show_how_every_study_is_run():
    shown = {name for doc in DOCUMENTS for name, _ in _commands(doc.read_text())}
    assert set(ENTRY_POINTS) <= shown
