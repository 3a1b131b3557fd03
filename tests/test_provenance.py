"""``provenance.commit``: ``+dirty`` means tracked files differ from the commit, on a
temporary git repository; untracked and ignored files do not count; a copy of the package
that is not the checkout's tracked source is ``unknown``."""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from pathlib import Path

import pytest

from fkmujoco.provenance import commit, environment, tracked_changes

pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="needs git")


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(
        ["git", "-c", "user.name=t", "-c", "user.email=t@example.org", *args],
        cwd=repo, capture_output=True, text=True, check=True,
    ).stdout.strip()  # fmt: skip


@pytest.fixture
def repo(tmp_path: Path) -> Path:
    """A checkout: a package ``pkg/``, a config under ``runs/``, ``.venv/`` ignored."""
    r = tmp_path / "repo"
    (r / "pkg").mkdir(parents=True)
    (r / "runs").mkdir()
    (r / "pkg" / "mod.py").write_text("x = 1\n")
    (r / "runs" / "study.toml").write_text("runs = 100\n")
    (r / ".gitignore").write_text(".venv/\n*.log\n")
    _git(r, "init", "-q")
    _git(r, "add", ".")
    _git(r, "commit", "-qm", "init")
    return r


def test_a_clean_checkout_is_its_commit(repo):
    head = _git(repo, "rev-parse", "HEAD")
    assert commit(repo / "pkg") == head
    assert tracked_changes(repo / "pkg") == []


def test_untracked_and_ignored_files_do_not_make_it_dirty(repo):
    head = _git(repo, "rev-parse", "HEAD")
    (repo / "runs" / "out").mkdir()
    (repo / "runs" / "out" / "kicks.csv").write_text("a study's new output\n")
    (repo / "pkg" / "scratch.py").write_text("untracked\n")
    (repo / "study.log").write_text("ignored\n")
    (repo / "pkg" / "mod.py").touch()  # a newer mtime, the same content
    assert commit(repo / "pkg") == head


def test_reading_the_tree_writes_nothing_to_the_repository(repo):
    """A read-only status must not refresh the index (under .git/index.lock): a call
    killed meanwhile would leave the lock behind, and the user's next commit fails."""
    index = repo / ".git" / "index"
    later = time.time() + 5  # a newer mtime, the same content: git status would refresh
    os.utime(repo / "pkg" / "mod.py", (later, later))  # the index entry and rewrite it
    before = (index.read_bytes(), index.stat().st_mtime_ns)
    assert tracked_changes(repo / "pkg") == []
    assert (index.read_bytes(), index.stat().st_mtime_ns) == before
    assert not (repo / ".git" / "index.lock").exists()


@pytest.mark.parametrize(
    "change",
    ["modify the package", "modify a config", "delete", "stage", "stage a new file"],
)
def test_tracked_files_that_differ_make_it_dirty(repo, change):
    head = _git(repo, "rev-parse", "HEAD")
    if change == "modify the package":
        (repo / "pkg" / "mod.py").write_text("x = 2\n")
        expected = ["pkg/mod.py"]
    elif change == "modify a config":
        (repo / "runs" / "study.toml").write_text("runs = 5\n")
        expected = ["runs/study.toml"]
    elif change == "delete":
        (repo / "runs" / "study.toml").unlink()
        expected = ["runs/study.toml"]
    elif change == "stage":
        (repo / "pkg" / "mod.py").write_text("x = 3\n")
        _git(repo, "add", "pkg/mod.py")
        expected = ["pkg/mod.py"]
    else:
        (repo / "pkg" / "new.py").write_text("y = 1\n")
        _git(repo, "add", "pkg/new.py")
        expected = ["pkg/new.py"]
    assert commit(repo / "pkg") == head + "+dirty"
    assert tracked_changes(repo / "pkg") == expected
    _git(repo, "stash", "-q")  # and back: clean again
    assert commit(repo / "pkg") == head


def test_a_rename_names_the_new_path_once(repo):
    _git(repo, "mv", "runs/study.toml", "runs/renamed.toml")
    assert tracked_changes(repo / "pkg") == ["runs/renamed.toml"]


def test_no_repository_is_unknown(tmp_path):
    (tmp_path / "pkg").mkdir()
    assert commit(tmp_path / "pkg") == "unknown"
    assert tracked_changes(tmp_path / "pkg") is None


def test_a_copy_inside_an_ignored_folder_is_not_the_checkouts_source(repo):
    """A wheel installed into a virtual environment inside a checkout: git finds the
    checkout from there, but the copy is not its tracked source (it was the checkout's
    commit before, and never dirty however the source was edited)."""
    site = repo / ".venv" / "lib" / "site-packages" / "pkg"
    site.mkdir(parents=True)
    shutil.copy(repo / "pkg" / "mod.py", site / "mod.py")
    (repo / "pkg" / "mod.py").write_text("x = 2\n")
    assert commit(site) == "unknown"


def test_the_environment_records_this_checkouts_commit():
    """The package itself: a commit, +dirty or not as git says, or unknown."""
    recorded = environment()["commit"]
    assert recorded == "unknown" or recorded.split("+")[0].isalnum()
