"""The largest-lead plan sets (studies/plan_sets.py) on a synthetic pool of two studies'
maps at the 32 grid spots: the sets are the pre-registration's rule, the leads the
set's columns', and a run writes every table with one prediction row per (set,
defense)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.geometry import forward_left_grid
from studies.plan_sets import best_set, choose_sets, lead, pool_maps, run, subset

DEFENSES = ("time", "angle", "combined")
RATES = {  # plan -> its rate against each defense, the same at every spot but "w"
    "a": (0.60, 0.30, 0.50),
    "b": (0.40, 0.55, 0.45),
    "c": (0.20, 0.25, 0.20),
    "w": (0.10, 0.10, 0.10),
}
POOL = (("one", ("a", "b")), ("two", ("c", "w")))


def _write_pool(root: Path, rates=RATES) -> None:
    spots = forward_left_grid(0.5, (0.5, 4.0), (0.5, 2.5))
    for study, plans in POOL:
        for k, d in enumerate(DEFENSES):
            path = root / study / f"truth-{d}" / "map.csv"
            path.parent.mkdir(parents=True, exist_ok=True)
            lines = ["x,y,plan,reward"]
            for x, y in spots:
                for p in plans:
                    r = rates[p][k] + (0.05 if p == "w" and x < 2 else 0.0)
                    lines.append(f"{x:.3f},{y:.3f},{p},{r:.4f}")
            path.write_text("\n".join(lines) + "\n")


def test_the_pool_is_the_studies_columns_in_order(tmp_path):
    _write_pool(tmp_path)
    maps = pool_maps(tmp_path, POOL)
    assert set(maps) == set(DEFENSES)
    assert maps["angle"].plans == ("a", "b", "c", "w")
    assert maps["angle"].values[:, 1] == pytest.approx(0.55)
    sub = subset(maps["time"], ["w", "a"])
    assert sub.plans == ("w", "a") and sub.values[:, 1] == pytest.approx(0.60)


def test_a_study_on_other_spots_is_refused(tmp_path):
    _write_pool(tmp_path)
    path = tmp_path / "two" / "truth-time" / "map.csv"
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:-2]) + "\n")  # its last spot lost
    with pytest.raises(UserError, match="truth-time/map.csv: its spots are not those"):
        pool_maps(tmp_path, POOL)


def test_the_sets_follow_the_rule():
    assert lead(np.array([0.2, 0.7, 0.5])) == pytest.approx(0.2)
    means = {d: np.array([RATES[p][k] for p in "abcw"]) for k, d in enumerate(DEFENSES)}
    # robust pairs: the smallest lead over the defenses; (a, w) 0.2, (b, w) 0.3
    assert best_set(means, "abcw", 2, DEFENSES) == ("b", "w")
    # per defense: the best plan and the worst
    assert best_set(means, "abcw", 2, ["time"]) == ("a", "w")
    # a tie goes to the first subset in the pool's order: with c's mean against time
    # made w's, (a, c) and (a, w) lead by the same
    means["time"][2] = means["time"][3]
    assert best_set(means, "abcw", 2, ["time"]) == ("a", "c")


def test_choose_sets_names_every_set_and_its_leads(tmp_path):
    _write_pool(tmp_path)
    sets = choose_sets(pool_maps(tmp_path, POOL), (2, 3))
    names = [s["name"] for s in sets]
    assert names == ["robust-2", "robust-3"] + [f"{d}-{k}" for d in DEFENSES for k in (2, 3)]
    by = {s["name"]: s for s in sets}
    assert by["robust-2"]["against"] == list(DEFENSES)
    assert by["angle-2"]["plans"] == ["b", "w"] and by["angle-2"]["against"] == ["angle"]
    # w's map is 0.15 on the near half of the spots: its spatial mean is above 0.10
    w_mean = np.mean([0.15 if x < 2 else 0.10 for x, _ in forward_left_grid(0.5, (0.5, 4.0),
                                                                          (0.5, 2.5))])  # fmt: skip
    assert by["angle-2"]["leads"]["angle"] == pytest.approx(0.55 - w_mean, abs=1e-4)


def test_a_run_writes_the_tables_and_the_predictions(tmp_path):
    _write_pool(tmp_path / "pool")
    out = tmp_path / "out"
    result = run(out, runs=2, root=tmp_path / "pool", pool=POOL, sizes=(2,))
    for f in ("sets.json", "learning.json", "regret.npz", "learning.png"):
        assert (out / f).is_file(), f
    saved = json.loads((out / "learning.json").read_text())
    assert saved["sets"] == result["sets"]
    # one robust pair against three defenses, three per-defense pairs against one each
    assert len(saved["prediction"]) == 3 + 3
    row = saved["prediction"][0]
    assert row["family_halves_from"] == 0.4  # 2 plans, one dominant (family.json)
    assert row["predicted_halves"] == (row["lead"] >= 0.4)
    assert row["agrees"] == (row["predicted_halves"] == row["halves"])
    arrays = np.load(out / "regret.npz")
    assert arrays["robust-2/time/gp-ucb"].shape == (2, 40)
    assert set(saved["verdicts"]["time-2"]["gp-ucb"]["halves"]) == {"time"}


def test_the_familys_protocol_and_workers(tmp_path):
    """Amendment 1: the family's protocol (grid spots, 20 kicks); two processes give the
    numbers one gives (every (set, defense) is seeded alike)."""
    _write_pool(tmp_path / "pool")
    opts = dict(runs=2, root=tmp_path / "pool", pool=POOL, sizes=(2,), protocol="family")
    one = run(tmp_path / "one", **opts)
    two = run(tmp_path / "two", **opts, workers=2)
    assert one["settings"]["spots"] == "grid" and one["settings"]["kicks"] == 20
    assert one["results"] == two["results"] and one["prediction"] == two["prediction"]
    assert np.load(tmp_path / "one" / "regret.npz")["time-2/time/gp-ucb"].shape == (2, 20)
    with pytest.raises(UserError, match="--protocol 'other' must be one of study, family"):
        run(tmp_path / "x", **{**opts, "protocol": "other"})
