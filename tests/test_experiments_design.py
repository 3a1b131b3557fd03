"""fkmujoco design: a real search (MuJoCo kicks, Optuna CMA-ES, an SQLite store) that
stores, resumes and reports; its bad input refused before anything is written."""

import csv
import json
import shutil
from collections import Counter
from pathlib import Path

import numpy as np
import optuna
import pytest

from fkmujoco.cli import main
from fkmujoco.errors import UserError
from fkmujoco.experiments.design import (
    HELD_OUT_STREAM,
    SEARCH_STREAM,
    kick_design,
    run_design,
)
from fkmujoco.experiments.design_config import DesignConfig
from fkmujoco.experiments.design_store import PLAN_ATTR, SETTINGS_ATTR, START_ATTR
from fkmujoco.experiments.runner import LocalBackend
from fkmujoco.game.plan_space import PARAM_NAMES, PlanSpace
from fkmujoco.game.plans import load_plans
from fkmujoco.geometry import is_legal_free_kick_spot

SMALL = dict(defense="none", base="fk1", kicks=2, trials=5, popsize=4, workers=1, parallel=1)


def _cfg(out, **kw):
    return DesignConfig(**{**SMALL, "out": str(out), **kw})


def _kicks(folder):
    with open(folder / "kicks.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def _study(folder, name="none-from-fk1"):
    return optuna.load_study(study_name=name, storage=f"sqlite:///{folder / 'study.db'}")


@pytest.fixture(scope="module")
def searched(tmp_path_factory):
    out = tmp_path_factory.mktemp("design") / "search"
    report = run_design(_cfg(out), progress=False)
    return out, report


def test_kick_design_is_legal_fixed_and_apart_from_the_held_out_one():
    a, b = kick_design(0, 50), kick_design(0, 50)
    assert np.array_equal(a.spots, b.spots) and np.array_equal(a.seeds, b.seeds)
    assert all(is_legal_free_kick_spot(s) for s in a.spots)
    assert a.spots[:, 0].min() >= 0.5 and a.spots[:, 0].max() <= 4.0
    assert a.spots[:, 1].min() >= 0.5 and a.spots[:, 1].max() <= 2.5
    h = kick_design(0, 50, HELD_OUT_STREAM)
    assert SEARCH_STREAM != HELD_OUT_STREAM
    assert not set(map(tuple, a.spots)) & set(map(tuple, h.spots))
    assert not set(a.seeds.tolist()) & set(h.seeds.tolist())
    assert np.array_equal(kick_design(0, 20).seeds, a.seeds[:20])  # a prefix: K grows cleanly


def test_search_stores_every_trial_on_common_random_numbers(searched):
    out, report = searched
    assert report["trials"]["complete"] == 5 and report["kicks"] == 10
    study = _study(out)
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    assert len(done) == 5
    assert done[0].user_attrs[START_ATTR] == "fk1"  # the hand-drawn plan plays first
    # a sample that breaks a plan rule is drawn again inside the sampler: no trial of it
    assert all(t.state != optuna.trial.TrialState.FAIL for t in study.trials)
    with open(out / "trials.csv", newline="") as fh:
        assert sum(int(r["rejected"]) for r in csv.DictReader(fh)) > 0  # fk1's close targets
    assert study.user_attrs[SETTINGS_ATTR]["base"]["id"] == "fk1"
    rows = _kicks(out)
    assert len(rows) == 10
    by_trial = {}
    for r in rows:
        by_trial.setdefault(r["trial"], set()).add((r["kick"], r["x"], r["y"], r["seed"]))
    design = kick_design(0, 2)
    pairs = enumerate(zip(design.spots, design.seeds, strict=True))
    expected = {(str(k), repr(float(s[0])), repr(float(s[1])), str(seed)) for k, (s, seed) in pairs}
    assert all(v == expected for v in by_trial.values())  # every trial, the same kicks
    for t in done:  # the value told is the goal rate of the trial's own kicks
        goals = sum(int(r["reward"]) for r in rows if r["trial"] == str(t.number))
        assert t.value == goals / 2
    base = plan_vector_of(load_plans()[0])
    assert done[0].user_attrs[PLAN_ATTR] == base
    space = PlanSpace(load_plans()[0], 1.0)
    for t in done[1:]:  # each played plan is its parameters under the space's rules
        plan, why = space.propose(t.params, "x")
        assert why is None and plan_vector_of(plan) == t.user_attrs[PLAN_ATTR]


def plan_vector_of(plan):
    from fkmujoco.game.plan_space import plan_vector

    return plan_vector(plan).tolist()


def test_report_figure_and_best_plan_file(searched):
    out, report = searched
    for name in ("report.json", "history.png", "best.toml", "trials.csv", "design.json"):
        assert (out / name).stat().st_size > 0
    best = load_plans(out / "best.toml")
    assert len(best) == 1 and best[0].id == "d-none-from-fk1"
    b = report["best_designed"]
    assert b["trial"] != 0 and np.allclose(np.r_[best[0].setups.ravel()[:2]], b["plan"][:2])
    o = report["optimizer"]
    assert o["trials_measured"] == 5 and o["median_seconds_per_trial"] > 0
    assert 0 < o["median_share_of_trial_kick_time"] < 10
    assert json.loads((out / "report.json").read_text())["study_name"] == "none-from-fk1"


def _stamps(folder):
    """Every file's bytes and mtime, but the lock's (it holds the running run's pid) and
    SQLite's write-ahead log and shared-memory index: they exist while any connection is
    open (this module's ``load_study`` keeps one) and any reader touches them; they are
    the database's working files, not results. ``study.db`` itself is compared."""
    return {
        p.name: (p.read_bytes(), p.stat().st_mtime_ns)
        for p in sorted(folder.iterdir())
        if p.is_file() and p.name != ".lock" and not p.name.endswith(("-wal", "-shm"))
    }


def test_a_finished_search_run_again_plays_nothing_and_changes_no_file(searched):
    full, report = searched  # run again in its own folder (the report names the store's path)
    before = _stamps(full)
    again = run_design(_cfg(full), progress=False)
    assert _stamps(full) == before
    assert again["this_run"] == report["this_run"] and again["kicks"] == report["kicks"]


class _Interrupting(LocalBackend):
    """A real pool that is interrupted (as by Ctrl-C) after ``after`` kicks."""

    def __init__(self, after):
        super().__init__(1)
        self.after = after

    def run(self, init, init_args, work, tasks):
        for n, row in enumerate(super().run(init, init_args, work, tasks)):
            if n == self.after:
                raise KeyboardInterrupt
            yield row


def test_interrupted_search_resumes_losing_only_the_kicks_in_flight(searched, tmp_path):
    full, _ = searched
    out = tmp_path / "cut"
    backend = _Interrupting(after=1)  # the base plan's first kick is in, its second not
    with pytest.raises(KeyboardInterrupt):
        run_design(_cfg(out), progress=False, backend=backend)
    backend.close()
    states = Counter(t.state.name for t in _study(out).trials)
    assert states == {"RUNNING": 1}  # the trial in flight is kept, not lost
    assert len(_kicks(out)) == 1
    report = run_design(_cfg(out), progress=False)
    assert report["trials"]["complete"] == 5 and report["trials"]["running"] == 0
    rows = _kicks(out)
    assert len(rows) == 10 and max(Counter((r["trial"], r["kick"]) for r in rows).values()) == 1
    # the same seeded search, interrupted or not: the same trials, values and plans
    a, b = _study(full), _study(out)
    key = [
        (t.number, t.value, t.user_attrs.get(PLAN_ATTR)) for t in a.trials if t.value is not None
    ]
    assert key == [(t.number, t.value, t.user_attrs.get(PLAN_ATTR)) for t in b.trials
                   if t.value is not None]  # fmt: skip
    # a larger budget extends the same search
    more = run_design(_cfg(out, trials=6), progress=False)
    assert more["trials"]["complete"] == 6 and len(_kicks(out)) == 12


def test_a_study_with_other_settings_is_refused_before_anything_is_written(searched, tmp_path):
    full, _ = searched
    url = f"sqlite:///{full / 'study.db'}"
    before = (full / "study.db").stat().st_mtime_ns
    other = tmp_path / "other"
    with pytest.raises(UserError, match="made with other settings: kicks was 2, now 3"):
        run_design(_cfg(other, kicks=3, storage=url, study_name="none-from-fk1"), progress=False)
    with pytest.raises(UserError, match="reach was 1.0, now 0.5"):
        run_design(_cfg(other, reach=0.5, storage=url, study_name="none-from-fk1"), progress=False)
    assert not other.exists() and (full / "study.db").stat().st_mtime_ns == before
    # the same folder with other options: refused by its design.json
    copy = tmp_path / "copy"
    shutil.copytree(full, copy)
    with pytest.raises(UserError, match="popsize was 4, now 6"):
        run_design(_cfg(copy, popsize=6), progress=False)


@pytest.mark.parametrize(
    "flags, message",
    [
        (["--defense", "time=0.5,wall=0.5"], "unknown defense 'wall'"),
        (["--defense", "time=0.5,angle=-1"], "must be > 0"),
        (["--trials", "0"], "--trials 0 must be in"),
        (["--kicks", "0"], "--kicks 0 must be in"),
        (["--storage", "postgresql+psycopg://fk@127.0.0.1:1/none"], "cannot be opened"),
        (["--storage", "sqlite:////no/such/folder/s.db"], "cannot be opened"),
        (["--storage", "sqlite:///:memory:"], "in-memory"),
        (["--storage", "nonsense"], "not a database URL"),
        (["--base", "fk9"], "unknown plan 'fk9'"),
        (["--start", "fk1,fk5"], "start plan 'fk5' lies outside the search space"),
        (["--popsize", "2"], "--popsize 2"),
        (["--reach", "0"], "--reach"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_writes_nothing(flags, message, tmp_path, capsys):
    out = tmp_path / "never"
    base = ["design", "--defense", "time", "--base", "fk1", "--out", str(out), "--no-progress"]
    assert main(base + flags) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and message in err and err.startswith("fkmujoco: error:")
    assert not out.exists()


def test_a_space_that_admits_no_legal_plan_exits_2(tmp_path, capsys):
    plans = tmp_path / "crowded.toml"
    plans.write_text(
        'schema = 1\n[[plan]]\nid = "c"\nname = "crowded"\nreceivers = [\n'
        "  { setup = [2.5, 1.2], target = [3.0, 1.6] },\n"
        "  { setup = [2.4, 0.3], target = [3.1, 1.6] },\n"
        "  { setup = [2.0, -0.6], target = [2.7, 0.1] },\n"
        "  { setup = [1.8, 1.9], target = [2.6, 2.3] },\n]\n"
    )
    out = tmp_path / "never"
    code = main(["design", "--defense", "time", "--base", "c", "--plans", str(plans),
                 "--reach", "0.02", "--out", str(out)])  # fmt: skip
    assert code == 2 and "admits no legal plan" in capsys.readouterr().err
    assert not out.exists()


def test_help_lists_the_options(capsys):
    assert main(["design", "--help"]) == 0
    text = capsys.readouterr().out
    for flag in ("--defense", "--base", "--reach", "--kicks", "--trials", "--storage",
                 "--study-name", "--sampler", "--popsize", "--parallel", "--backend"):  # fmt: skip
        assert flag in text
    assert set(PARAM_NAMES)  # the 16 numbers the options move


@pytest.mark.slow
def test_search_over_ray_is_the_local_search(searched, tmp_path):
    """The same seeded search with its kicks on a real (private, 127.0.0.1) Ray
    instance: the same trials, plans and values as on the local pool."""
    pytest.importorskip("ray")
    from fkmujoco.experiments.ray_backend import RayBackend

    full, _ = searched
    backend = RayBackend(2)
    try:
        run_design(_cfg(tmp_path / "ray"), progress=False, backend=backend)
    finally:
        backend.close()
    a, b = _study(full), _study(tmp_path / "ray")
    key = [
        (t.number, t.value, t.user_attrs.get(PLAN_ATTR)) for t in a.trials if t.value is not None
    ]
    assert key == [(t.number, t.value, t.user_attrs.get(PLAN_ATTR)) for t in b.trials
                   if t.value is not None]  # fmt: skip

    def played(folder):  # every field of every kick but its wall time
        return sorted(tuple(v for k, v in r.items() if k != "wall_seconds") for r in _kicks(folder))

    assert played(full) == played(tmp_path / "ray")


# ------------------------------------------------------------------ the committed study
ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("defense", ["time", "angle", "combined"])
def test_the_committed_searches_are_what_their_configs_make(defense, monkeypatch):
    """design.json of each committed search (runs/design/search-D) is what its config
    file makes now, key for key (the runner token and the environment aside), and the
    Optuna study in it holds the same settings: the search reads, resumes and reports."""
    from fkmujoco.experiments.design import design_record, search_settings, search_space

    monkeypatch.chdir(ROOT)
    cfg = DesignConfig.from_options({}, f"runs/design/search-{defense}.toml")
    assert cfg.out == f"runs/design/search-{defense}" and cfg.plans == "runs/design/hand-drawn.toml"
    _, base, starts = search_space(cfg)
    settings = search_settings(cfg, base, starts)
    saved = json.loads(Path(cfg.out, "design.json").read_text())
    saved.pop("environment"), saved.pop("runner")
    assert design_record(cfg, settings) == saved
    study = optuna.load_study(
        study_name=cfg.default_study_name(), storage=f"sqlite:///{cfg.out}/study.db"
    )
    assert study.user_attrs[SETTINGS_ATTR] == json.loads(json.dumps(settings))
