"""The controls (studies/controls.py): synthetic contrast maps, the paired ratio, the cached
runs, and the entry point rebuilding the committed controls from their cache."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fkmujoco.geometry import forward_left_grid
from fkmujoco.learning.policies import make_policy
from studies.controls import (
    CONTRASTS,
    SYNTHETIC_MEAN,
    contrast_map,
    map_contrast,
    ratio_ci,
    regret_runs,
)

ROOT = Path(__file__).resolve().parents[1]
PLANS = tuple(f"fk{j}" for j in range(1, 7))


def test_contrast_maps_have_the_study_mean_and_growing_lead():
    pts = forward_left_grid()
    leads = []
    for c in CONTRASTS:
        m = contrast_map(c, pts, PLANS)
        assert m.values.mean() == pytest.approx(SYNTHETIC_MEAN)
        assert (m.values >= 0).all() and (m.values <= 1).all()
        # the best plan's lead is c at most, everywhere
        v = np.sort(m.values, axis=1)
        assert (v[:, -1] - v[:, -2] <= c + 1e-12).all()
        leads.append(map_contrast(m)["median"])
    assert leads == sorted(leads) and leads[0] > 0


def test_ratio_is_late_over_first_with_a_paired_interval():
    rng = np.random.default_rng(0)
    reg = np.column_stack([rng.uniform(0.2, 0.4, 200)] + [rng.uniform(0, 0.2, 200)] * 39)
    r = ratio_ci(reg)
    want = reg[:, 15:25].mean() / reg[:, 0].mean()
    assert r["ratio"] == pytest.approx(want, abs=1e-4)
    lo, hi = r["ratio_ci95"]
    assert lo < r["ratio"] < hi


def test_regret_runs_are_cached_and_oracle_has_none(tmp_path):
    m = contrast_map(0.4, forward_left_grid(), PLANS)
    f = tmp_path / "c.npy"
    reg = regret_runs(lambda: make_policy("oracle", PLANS, truth=m), m, 3, 5, cache=f)
    assert reg.shape == (3, 5) and f.exists() and np.all(reg == 0)
    rnd = regret_runs(lambda: make_policy("random", PLANS), m, 3, 5, cache=tmp_path / "r.npy")
    assert rnd.mean() > 0
    again = regret_runs(lambda: make_policy("random", PLANS), m, 3, 5, cache=f)
    np.testing.assert_array_equal(again, reg)  # read back from the cache


def test_summary_keeps_the_ratios_and_the_noise_floor_and_drops_the_curves():
    from studies.reproduce import controls_summary

    lr = {"gp-ucb": {"regret_kick1": 0.2, "regret_kicks16_25": 0.1, "ratio": 0.5}}
    e = {"contrast": {"median": 0.1}, "learners": lr, "curves": {"gp-ucb": {"mean": [0.2]}}}
    ctl = {
        "settings": {"runs": 2},
        "defenses": {"time": {**e, "noise_floor": {"band95": [0.01, 0.02]}}},
        "positive_control": {"0.4": e},
    }
    s = controls_summary(ctl)
    assert s["defenses"]["time"]["learners"] == lr and "curves" not in s["defenses"]["time"]
    assert s["defenses"]["time"]["noise_floor"]["band95"] == [0.01, 0.02]
    assert s["positive_control"]["0.4"] == {"contrast": {"median": 0.1}, "learners": lr}
    assert s["settings"] == {"runs": 2}


def _variant_root(tmp_path, names):
    """A variants root whose maps are copies of a committed map (structure, not values)."""
    for n in names:
        (tmp_path / f"truth-{n}").mkdir()
        shutil.copy(ROOT / "runs/paper/truth-angle/map.csv", tmp_path / f"truth-{n}" / "map.csv")
    return tmp_path


def test_variant_maps_are_all_or_none(tmp_path):
    from studies.controls import VARIANTS, variant_maps

    assert variant_maps(None) == {} and variant_maps(tmp_path) == {}
    _variant_root(tmp_path, VARIANTS[:2])
    with pytest.raises(ValueError, match=VARIANTS[2]):
        variant_maps(tmp_path)
    _variant_root(tmp_path, VARIANTS[2:])
    assert sorted(variant_maps(tmp_path)) == sorted(VARIANTS)


def test_leave_one_out_with_variants_never_holds_the_opponent(tmp_path):
    from studies.controls import VARIANTS, _maps_and_truths, learners

    maps, truths = _maps_and_truths(ROOT / "runs/paper", None)
    assert "library-loo-variants" not in learners(truths["time"], "time", maps)
    maps, truths = _maps_and_truths(ROOT / "runs/paper", _variant_root(tmp_path, VARIANTS))
    for d in ("time", "angle", "combined"):
        pol = learners(truths[d], d, maps)["library-loo-variants"]()
        assert len(pol.library) == 6  # two other defenses, goalie-only, three variants
        assert not any(m is maps[d] for m in pol.library)
        assert all(any(m is maps[v] for m in pol.library) for v in VARIANTS)


def test_a_library_without_the_goalie_only_map():
    """A study whose goalie-only map is not made (yet) runs its library learners on the
    three defenses alone; a library without a defense is refused."""
    from studies.controls import DEFENSES, _maps_and_truths, learners

    maps, truths = _maps_and_truths(ROOT / "runs/paper", None, DEFENSES)
    assert "none" not in maps
    made = learners(truths["angle"], "angle", maps)
    assert len(made["library-own"]().library) == 3
    loo = made["library-loo"]().library
    assert len(loo) == 2 and not any(m is maps["angle"] for m in loo)
    with pytest.raises(ValueError, match="must hold"):
        _maps_and_truths(ROOT / "runs/paper", None, ("time", "angle"))


def _controls(*args: str) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "studies.controls", *args]
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize(
    "study, args",
    [
        ("paper/controls", ()),
        ("calibrated/controls", ("--root", "runs/calibrated", "--no-variants",
                                 "--synthetic-cache", "runs/paper/controls/controls-cache")),
    ],
)  # fmt: skip
def test_the_entry_point_rebuilds_the_committed_controls_from_their_cache(tmp_path, study, args):
    """The committed runs' regret arrays and noise floors, copied into a fresh folder: the
    controls.json written there is the committed one, byte for byte (the study's own
    recipes: runs/paper/reproduce.sh's last step, runs/calibrated/README.md)."""
    shutil.copytree(ROOT / "runs" / study / "controls-cache", tmp_path / "controls-cache")
    if args:  # the synthetic maps' arrays come from the other study's cache
        for f in (tmp_path / "controls-cache").glob("c0.*_*.npy"):
            f.unlink()
    done = _controls("--out", str(tmp_path), "--figure", str(tmp_path / "c.png"), *args)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "controls.json").read_bytes() == (
        ROOT / "runs" / study / "controls.json"
    ).read_bytes()
    assert (tmp_path / "c.png").stat().st_size > 50_000


def test_the_entry_point_refuses_bad_input_in_one_line(tmp_path, one_line_error):
    from studies.controls import main

    assert "must hold" in one_line_error(main, ["--library", "time,angle", "--out", str(tmp_path)])
    assert "'x' is not a whole number" in one_line_error(main, ["--runs", "x"])
    assert "not allowed with" in one_line_error(main, ["--no-variants", "--variants", "v"])
    err = one_line_error(
        main, ["--synthetic-cache", str(tmp_path / "none"), "--out", str(tmp_path)]
    )
    assert "is not a folder" in err
