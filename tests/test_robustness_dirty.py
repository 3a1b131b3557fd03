"""A study refuses to start from a dirty git tree unless told to (issue 30, item 1).

"Dirty" is :func:`fkmujoco.provenance.tracked_changes`: tracked files that differ from
the commit (untracked ones do not count). The cases run the command line of a copy of
the package committed into a git repository of the test's own (the suite itself sets
``FKMUJOCO_ALLOW_DIRTY=1``, unset here): a clean tree starts; an edited tracked file
is refused before anything is written, naming the file; ``--allow-dirty`` starts and
the record names the changed files; the study's own folder, tracked and changed, does
not count (a committed study resumed); outside a checkout (an installed wheel) there
is no commit to differ from and nothing is refused."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fkmujoco.experiments.truth import TruthConfig, run_truth

ROOT = Path(__file__).resolve().parents[1]
STUDY = ["--defense", "none", "--kicks-per-plan", "2", "--grid", "1", "--x-range", "2", "3",
         "--y-range", "2", "2", "--workers", "1", "--no-progress"]  # fmt: skip
LEARN = ["learn", "--runs", "1", "--kicks", "2", "--no-progress"]
DESIGN = ["design", "--defense", "none", "--base", "fk1", "--kicks", "1", "--trials", "1",
          "--workers", "1", "--no-progress"]  # fmt: skip


def git(repo: Path, *args: str) -> str:
    return subprocess.run(
        ["git", "-c", "user.name=t", "-c", "user.email=t@t", *args],
        cwd=repo, check=True, capture_output=True, text=True,
    ).stdout  # fmt: skip


def package_copy(where: Path) -> Path:
    shutil.copytree(
        ROOT / "fkmujoco", where / "fkmujoco", ignore=shutil.ignore_patterns("__pycache__")
    )
    return where


@pytest.fixture(scope="module")
def study(two_plans_file, tmp_path_factory) -> Path:
    """A finished tiny truth study (made by this checkout): resuming it plays nothing."""
    out = tmp_path_factory.mktemp("made") / "study"
    cfg = TruthConfig(defense="none", kicks_per_plan=2, grid_step=1.0, x_range=(2.0, 3.0),
                      y_range=(2.0, 2.0), plans_file=str(two_plans_file))  # fmt: skip
    run_truth(cfg, out, workers=1, progress=False)
    return out


@pytest.fixture()
def checkout(tmp_path) -> Path:
    repo = package_copy(tmp_path / "checkout")
    git(repo, "init", "-q")
    git(repo, "add", "-A")
    git(repo, "commit", "-qm", "the package")
    return repo


def fkmujoco(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    """The copy's command line, with the suite's permission to run dirty taken away."""
    env = {k: v for k, v in os.environ.items() if k != "FKMUJOCO_ALLOW_DIRTY"}
    env["PYTHONPATH"] = str(cwd)
    return subprocess.run([sys.executable, "-m", "fkmujoco", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=600)  # fmt: skip


def edit(repo: Path, name: str = "fkmujoco/constants.py") -> None:
    with open(repo / name, "a") as fh:
        fh.write("# an uncommitted edit\n")


def files(folder: Path) -> dict[str, bytes]:
    """The source files (the caches Python and numba write beside them aside)."""
    return {
        str(p.relative_to(folder)): p.read_bytes()
        for p in folder.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts
    }


def test_a_clean_checkout_starts(checkout, study, two_plans_file, tmp_path):
    out = tmp_path / "s"
    shutil.copytree(study, out)
    done = fkmujoco(checkout, "truth", *STUDY, "--plans", str(two_plans_file), "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert "nothing new to play" in done.stdout


def test_a_dirty_checkout_is_refused_before_anything_is_written(checkout, two_plans_file, tmp_path):
    edit(checkout)
    assert git(checkout, "status", "--porcelain", "--untracked-files=no").strip()
    out = tmp_path / "new-study"
    done = fkmujoco(checkout, "truth", *STUDY, "--plans", str(two_plans_file), "--out", str(out))
    errors = [line for line in done.stderr.splitlines() if "compiling numba" not in line]
    assert done.returncode == 2 and len(errors) == 1, done.stderr
    assert "uncommitted changes to tracked files (fkmujoco/constants.py)" in done.stderr
    assert "--allow-dirty" in done.stderr
    assert not out.exists()
    learn = fkmujoco(checkout, *LEARN, "--out", str(tmp_path / "L"))
    assert learn.returncode == 2 and "fkmujoco/constants.py" in learn.stderr
    assert not (tmp_path / "L").exists()
    design = fkmujoco(checkout, *DESIGN, "--out", str(tmp_path / "D"))
    assert design.returncode == 2 and "fkmujoco/constants.py" in design.stderr
    assert "before a plan search" in design.stderr and not (tmp_path / "D").exists()


def test_an_untracked_file_is_no_change(checkout, study, two_plans_file, tmp_path):
    (checkout / "scratch.txt").write_text("notes")
    (checkout / "fkmujoco" / "mine.py").write_text("x = 1\n")
    out = tmp_path / "s"
    shutil.copytree(study, out)
    done = fkmujoco(checkout, "truth", *STUDY, "--plans", str(two_plans_file), "--out", str(out))
    assert done.returncode == 0, done.stderr


def test_allow_dirty_starts_and_the_record_names_the_changes(checkout, tmp_path):
    edit(checkout)
    assert fkmujoco(checkout, *LEARN).returncode == 0  # records nothing: not refused
    done = fkmujoco(checkout, *LEARN, "--out", str(tmp_path / "L"), "--allow-dirty")
    assert done.returncode == 0, done.stderr
    env = json.loads((tmp_path / "L" / "run.json").read_text())["environment"]
    assert env["commit"].endswith("+dirty")
    assert env["changes"] == ["fkmujoco/constants.py"] and env["changed_files"] == 1
    done = fkmujoco(checkout, *DESIGN, "--out", str(tmp_path / "D"), "--allow-dirty")
    assert done.returncode == 0, done.stderr
    for name in ("design.json", "report.json"):
        env = json.loads((tmp_path / "D" / name).read_text())["environment"]
        assert env["commit"].endswith("+dirty") and env["changes"] == ["fkmujoco/constants.py"]


def test_the_studys_own_tracked_files_do_not_count(checkout, study, two_plans_file):
    """A committed study whose own files changed (a run interrupted, then resumed) is
    not refused for them; the record still says the tree was dirty, and which files."""
    shutil.copytree(study, checkout / "runs" / "s")
    git(checkout, "add", "-A")
    git(checkout, "commit", "-qm", "the study")
    (checkout / "runs" / "s" / "map_fine.csv").unlink()  # tracked, now deleted: dirty
    before = files(checkout / "fkmujoco")
    args = ["truth", *STUDY, "--plans", str(two_plans_file), "--out", "runs/s"]
    done = fkmujoco(checkout, *args)
    assert done.returncode == 0, done.stderr
    assert (checkout / "runs" / "s" / "map_fine.csv").is_file()  # made again
    env = json.loads((checkout / "runs" / "s" / "summary.json").read_text())["environment"]
    assert env["commit"].endswith("+dirty") and env["changes"] == ["runs/s/map_fine.csv"]
    assert files(checkout / "fkmujoco") == before
    edit(checkout)  # but the code is not the study's own
    refused = fkmujoco(checkout, *args)
    assert refused.returncode == 2 and "fkmujoco/constants.py" in refused.stderr


def test_outside_a_checkout_nothing_is_refused(tmp_path):
    """An installed package (here a copy in no repository) has no commit: there is
    nothing to differ from; the record says the commit is unknown."""
    site = package_copy(tmp_path / "site")
    edit(site)
    done = fkmujoco(site, *LEARN, "--out", str(tmp_path / "L"))
    assert done.returncode == 0, done.stderr
    env = json.loads((tmp_path / "L" / "run.json").read_text())["environment"]
    assert env["commit"] == "unknown" and "changes" not in env
