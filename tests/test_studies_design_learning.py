"""The design study's learning part (studies/design_learning.py), on synthetic maps of the
study's 32 grid spots: the leads are the maps', the family's thresholds are read from the
committed family.json, the windows are those of the regret arrays written beside them,
and the verdict follows the pre-registered rule."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fkmujoco.constants import FIELD_2015, RULES
from fkmujoco.geometry import forward_left_grid
from fkmujoco.learning.reward_map import load_reward_map
from studies.design_learning import family_thresholds, leads, main, verdict
from studies.window import window

ROOT = Path(__file__).resolve().parents[1]
PLANS = ("a", "b", "c")


def write_map(path: Path, rbar) -> None:
    """map.csv of the 32 grid spots; ``rbar(x, y)`` gives the three plans' rates."""
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = ["x,y,plan,reward"]
    for x, y in forward_left_grid(0.5, (0.5, 4.0), (0.5, 2.5)):
        for p, r in zip(PLANS, rbar(x, y), strict=True):
            lines.append(f"{x:.3f},{y:.3f},{p},{r:.4f}")
    path.write_text("\n".join(lines) + "\n")


def dominant(x, y):
    return (0.1, 0.1, 0.9)  # plan c leads every other by 0.8 everywhere (not the first
    # plan, which a learner's tie-break would pick before it has learnt anything)


def flat(x, y):
    return (0.42, 0.40, 0.38)


def test_leads_are_the_maps(tmp_path):
    write_map(tmp_path / "m.csv", lambda x, y: (0.6, 0.5 if x < 2 else 0.2, 0.3))
    m = load_reward_map(tmp_path / "m.csv", FIELD_2015, RULES, False)
    got = leads(m)
    assert got["best_plan"] == "a" and got["spatial_mean"]["a"] == pytest.approx(0.6)
    share_left = np.mean(m.points[:, 0] < 2)
    assert got["next_plan"] == "b"
    assert got["lead_of_the_best_mean"] == pytest.approx(
        0.6 - (0.5 * share_left + 0.2 * (1 - share_left)), abs=1e-4
    )
    assert got["share_of_spots_best"] == {"a": 1.0, "b": 0.0, "c": 0.0}
    assert got["per_spot_lead"]["median"] == pytest.approx(0.1 if share_left > 0.5 else 0.3)


def test_family_thresholds_read_the_committed_family():
    fam = json.loads((ROOT / "runs/paper/controls/positive-family/family.json").read_text())
    t = family_thresholds(fam, 3)
    # docs/reports/reproduction.md: with 3 plans and one dominant plan GP-UCB halves from
    # c = 0.4 and nears 0 at 0.7 (0.047 at 0.6, undecided); the ideal bound halves from 0.3
    assert t["one"]["gp-ucb"]["halves_from"] == t["one"]["gp-ucb"]["halves_decided_from"] == 0.4
    assert t["one"]["gp-ucb"]["near_zero_from"] == 0.6
    assert t["one"]["gp-ucb"]["near_zero_decided_from"] == 0.7
    assert t["one"]["ideal"]["halves_from"] == 0.3
    assert t["one"]["gp-ucb"]["by_lead"]["0.4"]["ratio"] == pytest.approx(0.4598)


def test_the_verdict_is_the_pre_registered_rule():
    def w(ratio, late):
        return {"halves": ratio <= 0.5, "halves_decided": True, "near_zero": late <= 0.05,
                "near_zero_decided": True}  # fmt: skip

    def by(gp):
        return {d: {"learners": {"gp-ucb": w(*gp[d]), "ideal": w(0.1, 0.01)}} for d in gp}

    assert verdict(by({"time": (0.4, 0.04), "angle": (0.5, 0.1)}))["curve_appears"]
    assert not verdict(by({"time": (0.4, 0.04), "angle": (0.6, 0.1)}))["curve_appears"]
    assert not verdict(by({"time": (0.4, 0.06), "angle": (0.5, 0.1)}))["curve_appears"]


def test_the_study_runs_and_its_numbers_are_its_arrays(tmp_path):
    root = tmp_path / "set"
    write_map(root / "truth-time" / "map.csv", dominant)
    write_map(root / "truth-angle" / "map.csv", flat)
    write_map(root / "truth-combined" / "map.csv", flat)
    out = tmp_path / "out"
    assert main([str(out), "--root", str(root), "--runs", "6"]) == 0
    res = json.loads((out / "learning.json").read_text())
    arrays = np.load(out / "regret.npz")
    assert set(arrays.files) == {
        f"{d}/{n}" for d in ("time", "angle", "combined")
        for n in ("gp-ucb", "random", "best-fixed", "ideal", "ideal-thompson")
    }  # fmt: skip
    assert arrays["time/gp-ucb"].shape == (6, 40)
    for d in ("time", "angle", "combined"):
        for n in ("gp-ucb", "ideal"):
            got = res["defenses"][d]["learners"][n]
            assert got["kicks16_20"] == window(arrays[f"{d}/{n}"])["kicks16_20"]
    # against a plan leading by 0.8 everywhere the bound finds it at once; best-fixed plays it
    assert res["defenses"]["time"]["learners"]["ideal"]["kicks16_20"] == 0.0
    assert res["defenses"]["time"]["learners"]["best-fixed"]["kicks16_20"] == 0.0
    assert res["defenses"]["time"]["leads"]["lead_of_the_best_mean"] == pytest.approx(0.8)
    assert res["positive_family"]["plans"] == 3
    assert (out / "learning.png").stat().st_size > 10_000


def test_a_missing_map_is_one_line(tmp_path, one_line_error):
    err = one_line_error(main, [str(tmp_path / "out"), "--root", str(tmp_path)])
    assert "no truth map" in err and not (tmp_path / "out").exists()
