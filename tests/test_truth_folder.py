"""A truth study's folder holds one study, checked (issue 27, items 1 and 2).

Each case is one the issue reproduced on the command line, in a tiny study (two plans,
two spots, defense "none"): a folder that would have silently held the wrong study is
refused with one line naming the file and the row; --kicks-per-plan grows a study (the
record says so) or is refused; a study recorded before plan hashes is still read,
resumed and replayed; a run with nothing to play changes no file; a write cut short
(``ulimit -f``) leaves every result whole."""

from __future__ import annotations

import json
import os
import re
import resource
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from fkmujoco.errors import UserError
from fkmujoco.experiments.truth import (
    TruthConfig,
    kick_table,
    read_kicks,
    run_truth,
    study_config,
)
from fkmujoco.experiments.truth_folder import check_record, check_rows
from fkmujoco.game.plans import load_plans, plans_toml

ROOT = Path(__file__).resolve().parents[1]
GRID = dict(grid_step=1.0, x_range=(2.0, 3.0), y_range=(2.0, 2.0))
"""Two spots, (2, 2) and (3, 2)."""


def _cfg(plans_file: Path, **kw) -> TruthConfig:
    return TruthConfig(
        **{"defense": "none", "kicks_per_plan": 2, "plans_file": str(plans_file), **GRID, **kw}
    )


def _run(cfg: TruthConfig, out: Path) -> dict:
    return run_truth(cfg, out, workers=1, progress=False)


@pytest.fixture(scope="module")
def plans(two_plans_file, tmp_path_factory) -> Path:
    """The study's own copy of the plans (a test edits its copies, never this one)."""
    path = tmp_path_factory.mktemp("plans") / "plans.toml"
    shutil.copy(two_plans_file, path)
    return path


@pytest.fixture(scope="module")
def base(plans, tmp_path_factory) -> Path:
    """A finished study: 2 plans x 2 spots x 1 repetition."""
    out = tmp_path_factory.mktemp("base") / "study"
    assert _run(_cfg(plans), out)["kicks"] == 4
    return out


@pytest.fixture(scope="module")
def grown(plans, base, tmp_path_factory) -> Path:
    """The base study grown to 4 kicks per plan: 4 more kicks, the same seeded ones."""
    out = tmp_path_factory.mktemp("grown") / "study"
    shutil.copytree(base, out)
    summary = _run(_cfg(plans, kicks_per_plan=4), out)
    assert summary["kicks"] == 8 and summary["new_kicks"] == 4
    return out


def _copy(base: Path, tmp_path: Path) -> Path:
    out = tmp_path / "study"
    shutil.copytree(base, out)
    return out


def snapshot(folder: Path) -> dict[str, tuple[bytes, int]]:
    """Every file's bytes and mtime (ns), but the lock's (it holds the last run's pid:
    not a result)."""
    return {
        str(p.relative_to(folder)): (p.read_bytes(), p.stat().st_mtime_ns)
        for p in sorted(folder.rglob("*"))
        if p.is_file() and p.name != ".lock"
    }


# ------------------------------------------------------------------ a folder of another study
def test_kicks_without_their_truth_json_are_refused(plans, base, tmp_path):
    """Issue: delete truth.json, keep kicks.csv, run `truth --defense angle --seed 99`:
    it printed `60 kicks (0 new)` and the Time / seed-0 kicks became the Angle / seed-99
    map."""
    out = _copy(base, tmp_path)
    (out / "truth.json").unlink()
    before = snapshot(out)
    with pytest.raises(UserError, match=r"kicks\.csv:2: kicks without their study: .*truth\.json"):
        _run(_cfg(plans, defense="angle", seed=99), out)
    assert snapshot(out) == before


def test_a_plan_edited_under_a_study_is_refused(plans, base, tmp_path):
    """Issue: edit a target in the --plans file and resume with more kicks: accepted,
    and the study mixed two plan definitions (truth.json kept only the path and ids)."""
    out = _copy(base, tmp_path)
    edited = tmp_path / "plans.toml"
    shutil.copy(plans, edited)
    truth = json.loads((out / "truth.json").read_text())
    truth["plans_file"] = str(edited)  # the study as made from this copy of the plans
    (out / "truth.json").write_text(json.dumps(truth, indent=2) + "\n")
    text = edited.read_text()
    edited.write_text(text.replace("target = [3.4, 1.6]", "target = [3.3, 1.5]"))
    assert edited.read_text() != text
    before = snapshot(out)
    with pytest.raises(UserError) as err:
        _run(_cfg(edited, kicks_per_plan=4), out)
    msg = str(err.value)
    assert "plan fk1 is not the one" in msg and "kicks.csv:2 and the other kicks of fk1" in msg
    assert "\n" not in msg
    assert snapshot(out) == before


def test_the_hash_is_of_the_points_and_id_only(plans):
    a, b = load_plans(plans)
    again = load_plans(plans)[0]
    assert a.digest() == again.digest() != b.digest()
    assert a.digest().startswith("sha256:") and len(a.digest()) == 7 + 64
    renamed = type(a)(a.id, "another name", "another text", a.setups.copy(), a.targets)
    assert renamed.digest() == a.digest()
    moved = a.targets.copy()
    moved[0, 0] += 1e-9
    assert type(a)(a.id, a.name, a.description, a.setups, moved).digest() != a.digest()


@pytest.mark.parametrize(
    "edit, needle",
    [
        ("duplicate", r"kicks\.csv:6: fk5 at \(3, 2\) repetition 0 is at line 5 already "
                      r"\(a duplicate row\)"),
        ("conflict", r"kicks\.csv:6: fk5 at \(3, 2\) repetition 0 is at line 5 already with "
                     r"another result \(reward"),
        ("seed", r"kicks\.csv:5: seed 12345 is not the study's for fk5 at \(3, 2\) repetition 0"),
        ("plan", r"kicks\.csv:5: plan 'fk9' is not one of the study's \(fk1, fk5\)"),
        ("spot", r"kicks\.csv:5: \(3\.5, 2\) is not a spot of the study's grid"),
        ("rep", r"kicks\.csv:5: repetition 7 is outside the study's 1 per spot and plan"),
    ],
)  # fmt: skip
def test_rows_that_are_not_the_studys_are_refused(plans, base, tmp_path, edit, needle):
    """Issue: append duplicate or conflicting rows to kicks.csv: `70 kicks (0 new)`, and
    the maps were recomputed from them. Each such row, and one of another seed, plan,
    spot or repetition, is refused with one line naming the file and the row."""
    out = _copy(base, tmp_path)
    path = out / "kicks.csv"
    lines = path.read_text().splitlines()
    last = lines[-1].split(",")
    if edit == "duplicate":
        lines.append(lines[-1])
    elif edit == "conflict":
        lines.append(",".join([*last[:5], str(1 - int(last[5])), *last[6:]]))
    else:
        column, value = {"seed": (4, "12345"), "plan": (0, "fk9"), "spot": (1, "3.5"),
                         "rep": (3, "7")}[edit]  # fmt: skip
        last[column] = value
        lines[-1] = ",".join(last)
    path.write_text("\n".join(lines) + "\n")
    before = snapshot(out)
    with pytest.raises(UserError, match=needle):
        _run(_cfg(plans), out)
    assert snapshot(out) == before


def test_every_committed_study_passes_the_folder_checks(monkeypatch):
    """The checks hold for every truth study in runs/ (recorded before plan hashes):
    they are read, resumed and replayed as before."""
    monkeypatch.chdir(ROOT)
    studies = sorted(ROOT.glob("runs/**/truth.json"))
    assert len(studies) >= 10
    for path in studies:
        folder = path.parent.relative_to(ROOT)
        cfg = TruthConfig.from_options({}, folder.with_suffix(".toml"))
        table = kick_table(folder / "kicks.csv")
        rows = table.read()
        plan_set = load_plans(cfg.plans_file)
        saved, _ = check_record(folder / "truth.json", study_config(cfg, plan_set), table, rows)
        assert saved is not None and "plan_hashes" not in saved
        check_rows(table, rows, cfg.seed, [p.id for p in plan_set], cfg.spots(), cfg.reps(), saved)
        assert len(rows) == cfg.reps() * len(cfg.spots()) * len(plan_set), folder


# ------------------------------------------------------------------ kicks taken over
def _composed(plans: Path, base: Path, tmp_path: Path, entry: object | None) -> tuple:
    """A study of the base's second plan alone (index 0 in its own file), holding the
    base's kicks of it (seeded with index 1), with ``entry`` as its seed_plan_index."""
    second = load_plans(plans)[1]
    plans_file = tmp_path / "second.toml"
    plans_file.write_text(plans_toml([second]))
    out = tmp_path / "composed"
    out.mkdir()
    (out / "kicks.csv").write_text(
        "".join(
            line
            for n, line in enumerate((base / "kicks.csv").read_text().splitlines(True))
            if n == 0 or line.startswith(second.id + ",")
        )
    )
    cfg = _cfg(plans_file)
    truth = study_config(cfg, [second])
    if entry is not None:
        truth["seed_plan_index"] = entry
    (out / "truth.json").write_text(json.dumps(truth, indent=2) + "\n")
    return cfg, out, second.id


def test_kicks_taken_over_from_another_study_need_their_seed_index(plans, base, tmp_path):
    """A plan set built from studied plans keeps their kicks and seeds (runs/design's
    truth folders hold fk4's from runs/paper): without the record of the index those
    seeds were drawn with, the rows are another study's."""
    cfg, out, _ = _composed(plans, base, tmp_path, None)
    with pytest.raises(UserError, match=r"kicks\.csv:2: seed \d+ is not the study's"):
        _run(cfg, out)


def test_a_study_with_a_seed_index_resumes_the_other_studys_seeds(plans, base, grown, tmp_path):
    cfg, out, plan = _composed(plans, base, tmp_path, {load_plans(plans)[1].id: 1})
    summary = _run(replace(cfg, kicks_per_plan=4), out)
    assert summary["kicks"] == 4 and summary["new_kicks"] == 2
    seeds = {(r["x"], r["rep"]): r["seed"] for r in read_kicks(out / "kicks.csv")}
    expected = {
        (r["x"], r["rep"]): r["seed"] for r in read_kicks(grown / "kicks.csv") if r["plan"] == plan
    }
    assert seeds == expected  # the new kicks are the grown base study's, seed for seed
    assert json.loads((out / "truth.json").read_text())["seed_plan_index"] == {plan: 1}


@pytest.mark.parametrize(
    "entry, needle",
    [
        ({"nope": 1}, "names 'nope', not a plan of the study"),
        ({"B": -1}, "is -1, not a whole index"),
        ({"B": "1"}, "is '1', not a whole index"),
        ([1], "is not a {plan: index} table"),
    ],
)
def test_a_bad_seed_index_is_refused_in_one_line(plans, base, tmp_path, entry, needle):
    second = load_plans(plans)[1].id
    if isinstance(entry, dict) and "B" in entry:
        entry = {second: entry["B"]}
    cfg, out, _ = _composed(plans, base, tmp_path, entry)
    before = snapshot(out)
    with pytest.raises(UserError, match=re.escape(needle)):
        _run(replace(cfg, kicks_per_plan=4), out)
    assert snapshot(out) == before


# ------------------------------------------------------------------ --kicks-per-plan
def test_fewer_kicks_per_plan_is_refused(plans, base, tmp_path):
    """Issue: resume with --kicks-per-plan 5 after 10: truth.json said 5 while the map
    used all 60 kicks."""
    out = _copy(base, tmp_path)
    (out / "truth.json").write_text(
        (out / "truth.json").read_text().replace('"kicks_per_plan": 2', '"kicks_per_plan": 3')
    )
    before = snapshot(out)
    with pytest.raises(UserError, match="records --kicks-per-plan 3: 2 would record fewer kicks"):
        _run(_cfg(plans), out)
    assert snapshot(out) == before


def test_more_kicks_per_plan_grows_the_study_and_says_so(plans, base, grown):
    truth = json.loads((grown / "truth.json").read_text())
    assert truth["kicks_per_plan"] == 4 and truth["grown_from"] == [2]
    summary = json.loads((grown / "summary.json").read_text())
    assert summary["kicks"] == 8
    rows = read_kicks(grown / "kicks.csv")
    old = read_kicks(base / "kicks.csv")
    assert rows[: len(old)] == old  # the base's kicks kept, in place
    assert sorted({r["rep"] for r in rows}) == [0, 1]


# ------------------------------------------------------------------ recorded before hashes
def _legacy(folder: Path) -> None:
    """truth.json as every study committed before 2026-12-24: no plan hashes."""
    truth = json.loads((folder / "truth.json").read_text())
    del truth["plan_hashes"]
    (folder / "truth.json").write_text(json.dumps(truth, indent=2) + "\n")


def test_a_finished_study_recorded_before_hashes_is_read_as_it_is(plans, base, tmp_path):
    out = _copy(base, tmp_path)
    _legacy(out)
    before = snapshot(out)
    summary = _run(_cfg(plans), out)
    assert summary["new_kicks"] == 0 and summary["maps_written"] is False
    assert snapshot(out) == before


def test_a_study_recorded_before_hashes_grows_once_its_kicks_replay(plans, base, grown, tmp_path):
    """Growing it replays the first kick of each plan; identical, the hashes of the plans
    as they are now are recorded, and the study is the one grown with hashes."""
    out = _copy(base, tmp_path)
    _legacy(out)
    summary = _run(_cfg(plans, kicks_per_plan=4), out)
    assert summary["new_kicks"] == 4
    truth = json.loads((out / "truth.json").read_text())
    assert truth["plan_hashes"] == json.loads((grown / "truth.json").read_text())["plan_hashes"]
    assert (out / "map.csv").read_bytes() == (grown / "map.csv").read_bytes()


def test_a_study_recorded_before_hashes_with_a_plan_edited_since_is_refused(plans, base, tmp_path):
    out = _copy(base, tmp_path)
    _legacy(out)
    edited = tmp_path / "plans.toml"
    text = plans.read_text()
    fk1 = text[: text.index('id = "fk5"')]
    moved = (
        fk1.replace("target = [3.4, 1.6]", "target = [3.0, 1.9]")
        .replace("target = [3.2, 0.9]", "target = [2.8, 1.3]")
        .replace("target = [2.7, 0.1]", "target = [2.3, 0.5]")
        .replace("target = [2.6, 2.3]", "target = [2.2, 2.1]")
    )  # every receiver's target of fk1 moved: the pass goes elsewhere
    edited.write_text(text.replace(fk1, moved))
    truth = json.loads((out / "truth.json").read_text())
    truth["plans_file"] = str(edited)
    (out / "truth.json").write_text(json.dumps(truth, indent=2) + "\n")
    before = snapshot(out)
    with pytest.raises(UserError, match=r"kicks\.csv:\d: fk1 at .* comes out differently now"):
        _run(_cfg(edited, kicks_per_plan=4), out)
    assert snapshot(out) == before


# ------------------------------------------------------------------ nothing lost
def test_a_run_with_nothing_to_play_changes_no_file(plans, base, tmp_path):
    """Issue: a rerun that plays nothing rewrote every file (and, under ulimit -f,
    truncated them)."""
    out = _copy(base, tmp_path)
    before = snapshot(out)
    summary = _run(_cfg(plans), out)
    assert summary["new_kicks"] == 0 and summary["maps_written"] is False
    assert snapshot(out) == before


def test_maps_of_fewer_kicks_than_the_table_are_made_again(plans, base, tmp_path):
    """A run stopped between its last kick and its maps: nothing to play, but the maps
    are stale (summary.json counts fewer kicks), so they are made again."""
    out = _copy(base, tmp_path)
    summary = json.loads((out / "summary.json").read_text())
    (out / "summary.json").write_text(json.dumps({**summary, "kicks": 3}))
    (out / "map.csv").unlink()
    result = _run(_cfg(plans), out)
    assert result["maps_written"] is True and result["kicks"] == 4
    assert (out / "map.csv").read_bytes() == (base / "map.csv").read_bytes()


def _limited(limit: int):
    def apply() -> None:  # in the child: every file it writes is cut at ``limit`` bytes
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return apply


def _truth_cli(plans: Path, out: Path, kicks: int, limit: int | None = None):
    args = ["--defense", "none", "--kicks-per-plan", str(kicks), "--plans", str(plans),
            "--grid", "1", "--x-range", "2", "3", "--y-range", "2", "2", "--workers", "1",
            "--out", str(out), "--no-progress"]  # fmt: skip
    return subprocess.run(
        [sys.executable, "-m", "fkmujoco", "truth", *args],
        capture_output=True, text=True, timeout=600,
        preexec_fn=None if limit is None else _limited(limit),
    )  # fmt: skip


def test_growing_a_study_against_a_file_size_limit_leaves_every_file_whole(
    plans, base, grown, tmp_path
):
    """Issue: with `ulimit -f 20` while growing a finished study, map.csv and
    map_fine.csv were truncated in place, and summary.json and empirical.csv were left
    from the old run. Now the maps and the summary are the old set, whole (none is
    renamed into place before all are written), every kick played is kept, and the next
    run (no limit) makes the study the uninterrupted run made."""
    out = _copy(base, tmp_path)
    limit = (base / "map_fine.csv").stat().st_size - 1  # kicks and map.csv fit, not map_fine
    assert (base / "kicks.csv").stat().st_size * 3 < limit
    old = snapshot(base)
    cut = _truth_cli(plans, out, 4, limit)
    assert cut.returncode != 0
    assert json.loads((out / "summary.json").read_text()) == json.loads(old["summary.json"][0])
    for name in ("map.csv", "map_fine.csv", "empirical.csv"):  # the old set, whole:
        assert (out / name).read_bytes() == old[name][0], name  # no new map by an old summary
    assert len(read_kicks(out / "kicks.csv")) == 8  # every kick it played is kept
    again = _truth_cli(plans, out, 4)
    assert again.returncode == 0, again.stderr
    assert "0 new" in again.stdout
    for name in ("map.csv", "map_fine.csv", "empirical.csv"):
        assert (out / name).read_bytes() == (grown / name).read_bytes(), name

    def kicks(folder: Path) -> list[dict]:  # each kick as played but its wall time
        return [{**r, "wall_seconds": None} for r in read_kicks(folder / "kicks.csv")]

    assert kicks(out) == kicks(grown)
    assert not [p.name for p in out.iterdir() if ".tmp" in p.name]  # stale temporaries gone


def test_a_study_under_a_file_size_limit_that_plays_nothing_changes_nothing(plans, base, tmp_path):
    out = _copy(base, tmp_path)
    before = snapshot(out)
    done = _truth_cli(plans, out, 2, 4096)
    assert done.returncode == 0, done.stderr
    assert "nothing new to play" in done.stdout
    assert snapshot(out) == before


def test_a_new_study_refuses_a_dirty_tree_before_writing(plans, tmp_path, monkeypatch):
    """The refusal itself (the git side is tests/test_robustness_dirty.py's): with the
    variable unset and a tree that tracked_changes() calls dirty, nothing is made."""
    import fkmujoco.provenance as provenance

    monkeypatch.delenv("FKMUJOCO_ALLOW_DIRTY")
    monkeypatch.setattr(provenance, "tracked_changes", lambda *a: ["fkmujoco/constants.py"])
    out = tmp_path / "study"
    with pytest.raises(
        UserError, match=r"uncommitted changes .*fkmujoco/constants\.py.*--allow-dirty"
    ):
        _run(_cfg(plans), out)
    assert not out.exists()
    assert os.environ.get("FKMUJOCO_ALLOW_DIRTY") is None
