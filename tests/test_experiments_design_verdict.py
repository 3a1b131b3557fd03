"""fkmujoco held-out: a finished search's best plan on fresh, paired kicks."""

import csv
import json

import numpy as np
import pytest

from fkmujoco.cli import main
from fkmujoco.experiments.design import HELD_OUT_STREAM, kick_design, run_design
from fkmujoco.experiments.design_config import DesignConfig, HeldOutConfig
from fkmujoco.experiments.design_verdict import run_held_out
from fkmujoco.game.plans import load_plans


@pytest.fixture(scope="module")
def search(tmp_path_factory):
    out = tmp_path_factory.mktemp("verdict") / "search"
    cfg = DesignConfig(
        defense="none", base="fk1", kicks=2, trials=3, popsize=4, workers=1, parallel=1,
        out=str(out),
    )  # fmt: skip
    run_design(cfg, progress=False)
    return out


def _held(search, out, **kw):
    return HeldOutConfig(
        **{"designs": str(search), "kicks": 4, "cross_kicks": 2, "compare": "time=fk5",
           "workers": 1, "out": str(out), **kw}
    )  # fmt: skip


@pytest.fixture(scope="module")
def verdict(search, tmp_path_factory):
    out = tmp_path_factory.mktemp("verdict") / "held"
    return out, run_held_out(_held(search, out), progress=False)


def _rows(out):
    with open(out / "kicks.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def test_held_out_kicks_are_fresh_and_paired(search, verdict):
    out, res = verdict
    rows = _rows(out)
    # the best plan and the base against the search's defense, fk5 against time (4 each),
    # the best plan against time for the cross table (2)
    cells = {(r["plan"], r["defense"]) for r in rows}
    assert cells == {("d-none-from-fk1", "none"), ("fk1", "none"), ("fk5", "time"),
                     ("d-none-from-fk1", "time")}  # fmt: skip
    assert len(rows) == 4 + 4 + 4 + 2
    fresh = kick_design(0, 4, HELD_OUT_STREAM)
    for r in rows:  # every plan plays kick k at spot k with seed k: the pairs
        k = int(r["kick"])
        assert int(r["seed"]) == int(fresh.seeds[k])
        assert (float(r["x"]), float(r["y"])) == tuple(fresh.spots[k])
    with open(search / "kicks.csv", newline="") as fh:
        searched = {int(r["seed"]) for r in csv.DictReader(fh)}
    assert not searched & {int(r["seed"]) for r in rows}


def test_verdict_is_the_paired_difference_of_the_kicks(verdict):
    out, res = verdict
    rows = _rows(out)

    def rewards(plan, defense):
        got = sorted((int(r["kick"]), int(r["reward"])) for r in rows
                     if r["plan"] == plan and r["defense"] == defense)  # fmt: skip
        return np.array([v for _, v in got])

    e = res["searches"][0]
    a, b = rewards("d-none-from-fk1", "none"), rewards("fk1", "none")
    c = e["comparisons"]["fk1"]
    assert c["difference"] == pytest.approx((a - b).mean())
    assert c["rate_comparator"] == pytest.approx(b.mean())
    assert e["held_out_rate"] == pytest.approx(a.mean())
    se = (a - b).std(ddof=1) / 2
    assert c["ci95"] == pytest.approx([(a - b).mean() - 1.96 * se, (a - b).mean() + 1.96 * se],
                                      abs=1e-3)  # fmt: skip
    assert e["selection_bias"] == pytest.approx(e["search_estimate"] - e["held_out_rate"])
    cross = res["cross"]["d-none-from-fk1"]["time"]
    t = rewards("d-none-from-fk1", "time")
    assert cross["n"] == 2 and cross["rate"] == pytest.approx(t.mean())
    assert cross["vs"]["fk5"] == pytest.approx((t - rewards("fk5", "time")[:2]).mean())
    text = (out / "verdicts.md").read_text()
    assert "| none-from-fk1 | d-none-from-fk1 |" in text and "| fk5 |" in text
    assert json.loads((out / "verdicts.json").read_text())["searches"][0]["best"] == e["best"]


def test_the_team_gets_the_designed_plans_and_the_winners(search, verdict):
    out, res = verdict
    designed = load_plans(out / "plans.toml")
    best = load_plans(search / "best.toml")[0]
    assert [p.id for p in designed] == [best.id]
    assert np.array_equal(designed[0].setups, best.setups)
    winners = load_plans(out / "plan-set.toml")
    e = res["searches"][0]
    expected = e["best"] if e["comparisons"]["fk1"]["difference"] > 0 else "fk1"
    assert [p.id for p in winners] == [expected]
    assert (out / "plans.png").stat().st_size > 10_000


def test_a_finished_verdict_run_again_plays_nothing_and_changes_no_file(search, verdict, tmp_path):
    import shutil

    full, res = verdict
    out = tmp_path / "again"
    shutil.copytree(full, out)
    before = {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in out.iterdir()
              if p.is_file() and p.name != ".lock"}  # fmt: skip
    again = run_held_out(_held(search, out), progress=False)
    after = {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in out.iterdir()
             if p.is_file() and p.name != ".lock"}  # fmt: skip
    assert after == before and again == res


def test_an_interrupted_verdict_resumes(search, verdict, tmp_path):
    full, res = verdict
    out = tmp_path / "cut"
    out.mkdir()
    (out / "held-out.json").write_text((full / "held-out.json").read_text())
    lines = (full / "kicks.csv").read_text().splitlines()
    (out / "kicks.csv").write_text("\n".join(lines[:9]) + "\n" + lines[9][:15])
    again = run_held_out(_held(search, out), progress=False)
    assert again["new_kicks"] == len(lines) - 9
    assert again["searches"] == res["searches"] and again["cross"] == res["cross"]


@pytest.mark.parametrize(
    "flags, message",
    [
        (["--designs", "/no/such/search"], "is not a finished search"),
        (["--kicks", "4", "--cross-kicks", "8"], "--cross-kicks 8 must be <= --kicks 4"),
        (["--compare", "time:fk5"], "is not DEFENSE=PLAN"),
        (["--compare", "wall=fk5"], "unknown defense 'wall'"),
    ],
)
def test_bad_input_exits_2_and_writes_nothing(search, flags, message, tmp_path, capsys):
    out = tmp_path / "never"
    base = ["held-out", "--designs", str(search), "--out", str(out), "--no-progress"]
    assert main(base + flags) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and err.count("\n") == 0
    assert not out.exists()


def test_the_committed_verdict_is_what_its_config_makes(monkeypatch):
    """held-out.json of the committed verdicts (runs/design/held-out) is what
    runs/design/held-out.toml makes now (its folders relative to the file's), key for
    key and in order, the environment aside."""
    from pathlib import Path

    from fkmujoco.experiments.design_verdict import held_out_cells, held_out_record

    root = Path(__file__).resolve().parents[1]
    monkeypatch.chdir(root)
    cfg = HeldOutConfig.from_options({}, "runs/design/held-out.toml")
    assert cfg.design_dirs() == tuple(f"runs/design/search-{d}" for d in
                                      ("time", "angle", "combined"))  # fmt: skip
    searches, _, _, cells = held_out_cells(cfg)
    saved = json.loads(Path(cfg.out, "held-out.json").read_text())
    saved.pop("environment")
    assert list(held_out_record(cfg, searches, cells).items()) == list(saved.items())
