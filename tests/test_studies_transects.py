"""The transects' runner (studies/transects.py): the lines, common random numbers, the
replayed defense log, resuming, and its entry point."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fkmujoco.errors import UserError
from studies.transects import (
    TRANSECT_FIELDS,
    Line,
    read_transect_kicks,
    run_transects,
    static_lines,
    transect_tasks,
)

ROOT = Path(__file__).resolve().parents[1]


def test_line_points_keep_legal_spots_only():
    pts = Line("y=1.0", "x", 1.0, 0.5, 4.3, 0.2).points()
    assert pts[0].tolist() == [0.5, 1.0]
    assert pts[:, 0].max() < 3.1  # spots too near the defense area are dropped
    with pytest.raises(UserError, match="axis 'z'"):
        Line("bad", "z", 1.0, 0.5, 1.0, 0.1).points()
    with pytest.raises(UserError, match="step"):
        Line("bad", "x", 1.0, 0.5, 1.0, 0.0).points()


def test_tasks_use_common_random_numbers_seed_major():
    lines = (Line("a", "x", 1.0, 0.5, 1.5, 0.5), Line("b", "y", 2.0, 0.5, 1.5, 0.5))
    tasks = transect_tasks(lines, ("fk1", "fk4"), ("time", "angle"), 3, 0)
    per_point = len(tasks) // 3
    for rep in range(3):
        block = tasks[rep * per_point : (rep + 1) * per_point]
        assert {t[5] for t in block} == {rep}  # seed-major
        assert len({t[6] for t in block}) == 1  # one seed at every point and plan
    assert len({t[6] for t in tasks}) == 3


def test_run_logs_the_episodes_own_roles_and_resumes(tmp_path):
    line = Line("t", "x", 1.0, 2.0, 2.2, 0.2)
    table = run_transects(tmp_path, 1, lines=(line,), plans=("fk1",), defenses=("time",))
    rows = read_transect_kicks(table)
    assert len(rows) == 2
    for r in rows:
        # the defense replayed over the recording made the recording's roles
        assert r["roles_match"] == "1"
        assert r["blockers_setup"] in ("1", "2") and r["phase"]
    before = table.read_text()
    run_transects(tmp_path, 1, lines=(line,), plans=("fk1",), defenses=("time",))
    assert table.read_text() == before  # nothing replayed twice


def test_the_fine_transect_crosses_the_second_blocker_switch():
    """Its stated ground: one and two blockers both occur along the fine line, and its
    points are legal, 0.25 m apart."""
    from studies.transects import FINE_DEFENSES, FINE_LINES, FINE_PLANS

    pts = FINE_LINES[0].points()
    assert len(pts) == 10 and np.allclose(np.diff(pts[:, 0]), 0.25)
    rows = static_lines(FINE_LINES, FINE_PLANS, FINE_DEFENSES, 0.25)
    assert {int(r["blockers_setup"]) for r in rows} == {1, 2}


def test_the_table_before_the_pass_terms_is_still_read(tmp_path):
    from studies.transects import TRANSECT_FIELDS, TRANSECT_FIELDS_V1

    path = tmp_path / "kicks.csv"
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, TRANSECT_FIELDS_V1)
        w.writeheader()
        row = dict.fromkeys(TRANSECT_FIELDS_V1, "1")
        row.update(defense="time", plan="fk1", line="y=1.0", x=1.0, y=1.0, rep=0, reward=1)
        w.writerow(row)
    [r] = read_transect_kicks(path)
    assert set(TRANSECT_FIELDS) <= set(r) and r["pass_score"] == "" and r["reward"] == 1


def test_a_kicks_row_logs_pass_terms_whose_factors_multiply_to_its_score():
    import math

    from studies.pass_calibration import _factors
    from studies.transects import play_transect_kick

    row = play_transect_kick(("time", "fk1", "y=1.0", 2.0, 1.0, 0, 7))
    row = {k: str(v) for k, v in row.items()}
    assert float(row["pass_score"]) > 0
    assert math.prod(_factors(row).values()) == pytest.approx(float(row["pass_score"]), abs=1e-4)


def test_module_main_refuses_bad_input_in_one_line(tmp_path, one_line_error):
    from studies.transects import main

    for argv, word in (([str(tmp_path), "many"], "'many'"),
                       ([str(tmp_path)], "REPS"),
                       ([str(tmp_path), "0"], "0 must be >= 1"),
                       ([str(tmp_path), "1", "--workers", "0"], "0 must be >= 1")):  # fmt: skip
        assert word in one_line_error(main, argv)
    assert not (tmp_path / "kicks.csv").exists()


def test_a_transect_with_another_kicker_plays_its_episodes_and_keeps_to_it(tmp_path):
    from fkmujoco.game.episode import run_episode
    from studies.transects import transect_pass_score, transect_seed

    line = Line("t", "x", 1.0, 2.0, 2.0, 0.2)
    table = run_transects(
        tmp_path, 1, lines=(line,), plans=("fk1",), defenses=("time",), pass_score="calibrated"
    )
    (row,) = read_transect_kicks(table)
    assert transect_pass_score(tmp_path) == "calibrated"
    res = run_episode("fk1", "time", (2.0, 1.0), transect_seed(0, 0), pass_score="calibrated")
    assert res.info["pass_scorer"] == "calibrated"
    assert row["reward"] == res.info["reward"] and row["outcome"] == res.info["outcome"]
    assert row["receiver"] == ("" if res.info["receiver"] is None else str(res.info["receiver"]))
    assert row["pass_score"] == str(round(res.info["pass_score"], 5))
    with pytest.raises(UserError, match="'calibrated', not 'heuristic'"):
        run_transects(tmp_path, 1, lines=(line,), plans=("fk1",), defenses=("time",))
    assert transect_pass_score(tmp_path / "elsewhere") == "heuristic"


def test_static_decisions_take_the_kickers_score():
    rows = static_lines(
        (Line("s", "x", 1.0, 2.0, 2.5, 0.5),), ("fk1",), ("time",), 0.5, "calibrated"
    )
    assert [r["receiver_targets"] for r in rows] and all(
        isinstance(r["receiver_targets"], int) for r in rows
    )
    with pytest.raises(UserError, match="unknown pass score 'nope'"):
        static_lines((Line("s", "x", 1.0, 2.0, 2.0, 0.5),), ("fk1",), ("time",), 0.5, "nope")


def test_module_main_refuses_an_unknown_pass_score_in_one_line(tmp_path, one_line_error):
    from studies.transects import main

    assert "unknown pass score 'nope'" in one_line_error(
        main, [str(tmp_path), "1", "--pass-score", "nope"]
    )
    assert "expected one argument" in one_line_error(main, [str(tmp_path), "1", "--pass-score"])


def test_a_fine_cell_is_named_plan_slash_defense_and_its_static_rows_join_the_others(
    tmp_path, one_line_error
):
    from studies.transects import fine_cell, main, write_static

    assert fine_cell("fk4/Angle") == ("fk4", "angle")
    for bad, word in (("fk4", "PLAN/DEFENSE"), ("fk9/angle", "'fk9'"), ("fk4/zone", "'zone'")):
        with pytest.raises(UserError, match=word):
            fine_cell(bad)
        assert word in one_line_error(main, [str(tmp_path), "1", "--fine", "--cell", bad])
    # a cell is of the fine transect
    assert "add --fine" in one_line_error(main, [str(tmp_path), "1", "--cell", "fk4/angle"])
    line = (Line("s", "x", 1.0, 2.0, 2.5, 0.5),)
    write_static(tmp_path / "static.csv", static_lines(line, ("fk1",), ("time",), 0.5))
    write_static(tmp_path / "static.csv", static_lines(line, ("fk4",), ("angle",), 0.5))
    write_static(tmp_path / "static.csv", static_lines(line, ("fk4",), ("angle",), 0.5))
    with open(tmp_path / "static.csv", newline="") as fh:
        cells = [(r["plan"], r["defense"]) for r in csv.DictReader(fh)]
    assert cells == [("fk1", "time")] * 2 + [("fk4", "angle")] * 2


def test_the_fine_second_axis_crosses_the_blocker_switch_and_meets_the_first_line(
    tmp_path, one_line_error
):
    from studies.transects import FINE_LINES, FINE_SECOND_AXIS, fine_line, main

    assert fine_line("x=2.0-fine") is FINE_SECOND_AXIS
    with pytest.raises(UserError, match="'x=9-fine' is not one of y=1.0-fine, x=2.0-fine"):
        fine_line("x=9-fine")
    # a line of the fine transect needs --fine
    assert "add --fine" in one_line_error(main, [str(tmp_path), "1", "--line", "x=2.0-fine"])
    pts = FINE_SECOND_AXIS.points()
    assert len(pts) == 9 and np.allclose(np.diff(pts[:, 1]), 0.25)
    # the two lines share the point (2.0, 1.0), where the same seeds replay the same kicks
    assert any(np.allclose(p, (2.0, 1.0)) for p in FINE_LINES[0].points())
    assert any(np.allclose(p, (2.0, 1.0)) for p in pts)
    rows = static_lines((FINE_SECOND_AXIS,), ("fk1",), ("time",), 0.25)
    assert {int(r["blockers_setup"]) for r in rows} == {1, 2}


def test_the_entry_point_plays_the_fine_transects_first_kicks_and_resumes(tmp_path):
    """``python -m studies.transects OUT 1 --fine --limit 2``: the settled decisions along
    the fine line, then the design's first two kicks, logged with the episodes' own
    roles; run again with a larger limit, it plays only the kick it lacks."""
    out = tmp_path / "fine"
    cmd = [sys.executable, "-m", "studies.transects", str(out), "1", "--fine", "--limit", "2"]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == str(out / "kicks.csv")
    with open(out / "kicks.csv", newline="") as fh:
        reader = csv.DictReader(fh)
        rows = list(reader)
    assert tuple(reader.fieldnames) == TRANSECT_FIELDS
    assert [(r["x"], r["y"], r["rep"]) for r in rows] == [("0.5", "1.0", "0"), ("0.75", "1.0", "0")]
    assert all(r["roles_match"] == "1" and r["defense"] == "time" for r in rows)
    with open(out / "static.csv", newline="") as fh:
        static = list(csv.DictReader(fh))
    # the settled decisions (no physics) are the committed fine transect's, row for row
    with open(ROOT / "runs/diagnostics/transect-fine/static.csv", newline="") as fh:
        cell = ("y=1.0-fine", "time", "fk1")
        committed = [r for r in csv.DictReader(fh) if (r["line"], r["defense"], r["plan"]) == cell]
    assert static == committed and {r["blockers_setup"] for r in static} == {"1", "2"}
    with open(ROOT / "runs/diagnostics/transect-fine/kicks.csv", newline="") as fh:
        seeds = {(r["line"], r["x"], r["rep"]): r["seed"] for r in csv.DictReader(fh)}
    assert [r["seed"] for r in rows] == [seeds[("y=1.0-fine", r["x"], "0")] for r in rows]
    before = (out / "kicks.csv").read_text()
    cmd[-1] = "3"
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    after = (out / "kicks.csv").read_text()
    assert after.startswith(before) and len(read_transect_kicks(out / "kicks.csv")) == 3
