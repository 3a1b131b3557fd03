"""One config machinery (fkmujoco.experiments.config): a config dataclass declares each
option once, and its flags, help, TOML keys, checks at construction and record derive
from that; the committed studies' truth.json and run.json are what their configs still
make, so they resume and replay."""

from __future__ import annotations

import argparse
import json
import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import pytest

from fkmujoco.errors import UserError
from fkmujoco.experiments.config import (
    NUMBER,
    PATH,
    TEXT,
    WHOLE,
    Config,
    add_arguments,
    option,
)
from fkmujoco.experiments.learn_config import LearnConfig
from fkmujoco.experiments.truth import study_config
from fkmujoco.experiments.truth_config import TruthConfig
from fkmujoco.experiments.truth_folder import SEED_INDEX
from fkmujoco.game.defenses.registry import DEFENSES
from fkmujoco.game.plan_sets import PLAN_SETS
from fkmujoco.game.plans import load_plans
from fkmujoco.values import argument, number, whole

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize(
    "make, needle",
    [
        (lambda: LearnConfig(runs="2"), "--runs '2' is not a whole number"),
        (lambda: LearnConfig(spots="x", seed=1.5), "--seed 1.5 is not a whole number"),
        (lambda: LearnConfig(spots="x"), "unknown --spots 'x' (choose from grid, continuous)"),
        (lambda: LearnConfig(beta=float("nan")), "--beta nan is not a finite number"),
        (lambda: LearnConfig(fit_hyperparameters=1), "--fit-hyperparameters 1 is not true or"),
        (lambda: LearnConfig(runs=None), "--runs None is not a whole number"),
        (lambda: LearnConfig(policy="nope"), "unknown policy 'nope' (choose from gp-ucb,"),
        (lambda: LearnConfig(noise=0), "--noise 0.0 must be > 0"),
        (lambda: LearnConfig(sim=[1]), "[sim] [1] is not a table"),
        (lambda: TruthConfig(defense=None), "--defense is required (time, angle, combined,"),
        (lambda: TruthConfig(), "--defense is required"),
        (lambda: TruthConfig("time", x_range=(0.5,)), "--x-range (0.5,) must be two numbers"),
        (lambda: TruthConfig("time", x_range=(3, 1)), "--x-range 3.0 1.0: LO must be <= HI"),
        (lambda: TruthConfig("time", y_range=(0, 9)), "--y-range 9.0 must be in [-3.0, 3.0]"),
        (lambda: TruthConfig("time", grid_step=True), "--grid True is not a number"),
        (lambda: TruthConfig("time", pass_score="nope"), "unknown pass score 'nope'"),
        (lambda: TruthConfig("time", address="auto"), "--address 'auto' needs --backend ray"),
    ],
)
def test_a_bad_value_is_one_line_at_construction(make, needle):
    with pytest.raises(UserError) as err:
        make()
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_values_are_canonical():
    cfg = TruthConfig(" TIME ", x_range=[1, 2], grid_step=1, plans_file="Principled")
    assert (cfg.defense, cfg.x_range, cfg.grid_step) == ("time", (1.0, 2.0), 1.0)
    assert cfg.plans_file == "principled" and isinstance(cfg.grid_step, float)
    assert TruthConfig("time", plans_file="my/plans.toml").plans_file == "my/plans.toml"
    assert LearnConfig(policy="GP-UCB", defense="None").policy == "gp-ucb"
    assert cfg.replace(seed=3).seed == 3
    with pytest.raises(UserError, match="--seed -1 must be in"):
        cfg.replace(seed=-1)


def test_a_config_pickles_as_itself():
    """What a worker process receives."""
    cfg = LearnConfig(policy="ucb1", runs=3, sim={"vision_noise": 0.01})
    again = pickle.loads(pickle.dumps(cfg))
    assert again == cfg and again.sim == {"vision_noise": 0.01}


def test_flags_and_files_give_one_error_form(tmp_path):
    with pytest.raises(UserError, match=r"^--runs: 'x' is not a whole number$"):
        LearnConfig.from_options({"runs": "x"})
    conf = tmp_path / "c.toml"
    conf.write_text('runs = "2"\n')
    with pytest.raises(UserError, match=r"c.toml: runs '2' is not a whole number"):
        LearnConfig.from_options({}, conf)
    conf.write_text("kicks-per-plan = 3\nkicks_per_plan = 4\ndefense = 'time'\n")
    with pytest.raises(UserError, match="'kicks-per-plan' and 'kicks_per_plan' are one option"):
        TruthConfig.from_options({}, conf)
    conf.write_text("plans = 'fk1'\nplan-ids = 'fk2'\n")
    with pytest.raises(UserError, match="'plans' and 'plan-ids' are one option"):
        LearnConfig.from_options({}, conf)
    conf.write_text("grid_step = 0.5\ndefense = 'time'\n")  # the key is the flag's name
    with pytest.raises(UserError, match="unknown key 'grid_step'"):
        TruthConfig.from_options({}, conf)


def test_either_spelling_of_a_key_and_the_flag_wins(tmp_path):
    conf = tmp_path / "c.toml"
    conf.write_text('defense = "angle"\nkicks-per-plan = 7\npass_score = "uniform"\n')
    cfg = TruthConfig.from_options({"seed": "4"}, conf)
    assert (cfg.defense, cfg.kicks_per_plan, cfg.pass_score, cfg.seed) == ("angle", 7, "uniform", 4)
    assert TruthConfig.from_options({"kicks_per_plan": "9"}, conf).kicks_per_plan == 9


def test_a_file_may_hold_a_table_per_command(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    conf = Path("study", "study.toml")  # relative: so are the paths read from it
    conf.parent.mkdir()
    conf.write_text(
        '[truth]\ndefense = "time"\nplans = "principled"\nout = "truth-time"\n\n'
        '[learn]\nsource = "sim"\ndefense = "time"\ntruth = "truth-time/map.csv"\n'
        "[learn.sim]\nvision_noise = 0.01\n"
    )
    truth = TruthConfig.from_options({}, conf)
    learn = LearnConfig.from_options({}, conf)
    assert truth.out == str(Path("study") / "truth-time") and truth.plans_file == "principled"
    assert learn.truth == str(Path("study") / "truth-time" / "map.csv")
    assert learn.sim == {"vision_noise": 0.01} and learn.defense == "time"
    conf.write_text('[truth]\ndefense = "time"\n')
    with pytest.raises(UserError, match=r"has the tables \[truth\] but no \[learn\]"):
        LearnConfig.from_options({}, conf)
    conf.write_text('seed = 1\n[truth]\ndefense = "time"\n')
    with pytest.raises(UserError, match=r"key 'seed' is outside the tables \[truth\]"):
        TruthConfig.from_options({}, conf)


def test_a_plan_set_name_in_a_file_is_not_a_path(tmp_path):
    conf = tmp_path / "c.toml"
    conf.write_text('defense = "time"\nplans = "principled"\n')
    assert TruthConfig.from_options({}, conf).plans_file == "principled"
    conf.write_text('defense = "time"\nplans = "mine.toml"\n')
    assert TruthConfig.from_options({}, conf).plans_file == str(tmp_path / "mine.toml")


def test_the_flags_and_help_come_from_the_declaration():
    parser = argparse.ArgumentParser()
    add_arguments(parser, TruthConfig)
    flags = {a.option_strings[0]: a for a in parser._actions if a.option_strings}
    assert {"--grid", "--plans", "--record", "--x-range", "--json", "--config"} <= set(flags)
    assert "(default 1000)" in flags["--kicks-per-plan"].help
    assert "none (goalie only)" in flags["--defense"].help
    assert ", ".join(PLAN_SETS) in flags["--plans"].help
    args = parser.parse_args(["--defense", "none", "--x-range", "1", "3", "--json"])
    cfg = TruthConfig.from_args(args)
    assert (cfg.defense, cfg.x_range, cfg.json, cfg.kicks_per_plan) == (
        "none",
        (1.0, 3.0),
        True,
        1000,
    )


def test_a_new_commands_config_is_a_few_declarations(tmp_path):
    """What the module docstring promises the coming DesignConfig."""

    @dataclass(frozen=True)
    class DesignConfig(Config):
        SECTION: ClassVar[str] = "design"

        defense: str = option(None, TEXT, "defense: {choices}", "D", choices=DEFENSES,
                              required=True)  # fmt: skip
        budget: int = option(200, WHOLE, "kicks the design may play", "N", at_least=1)
        spacing: float = option(0.3, NUMBER, "closest two receivers, m", above=0)
        out: str | None = option(None, PATH, "output folder", "DIR", record=None)

        def check(self) -> None:
            if self.budget < 10 and self.spacing > 1:
                raise UserError("a small budget needs a small spacing")

    conf = tmp_path / "d.toml"
    conf.write_text('[design]\ndefense = "Angle"\nbudget = 50\nout = "o"\n')
    cfg = DesignConfig.from_options({"spacing": "0.4"}, conf)
    assert cfg.describe() == {"defense": "angle", "budget": 50, "spacing": 0.4}
    assert cfg.out == str(tmp_path / "o")
    with pytest.raises(UserError, match="--budget 0 must be >= 1"):
        DesignConfig("time", budget=0)
    with pytest.raises(UserError, match="small budget"):
        DesignConfig("time", budget=5, spacing=2)


def test_numbers_for_every_command():
    assert whole("12") == 12 and whole(-3) == -3 and number("1e-3") == 0.001
    for bad in ("1.5", "abc", "", True, 2.0, None):
        with pytest.raises(UserError, match="is not a whole number"):
            whole(bad)
    for bad in ("nan", "-inf", "1e400", "x", True, None):
        with pytest.raises(UserError, match="is not a"):
            number(bad)
    seed = argument(whole, "seed", at_least=0)
    assert seed("5") == 5
    with pytest.raises(argparse.ArgumentTypeError, match="seed -1 must be >= 0"):
        seed("-1")


# ------------------------------------------------------------------ the contracts
TRUTH_STUDIES = sorted(p.parent for p in ROOT.glob("runs/**/truth.json"))


@pytest.mark.parametrize("study", TRUTH_STUDIES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_committed_truth_study_is_what_its_config_makes(study, monkeypatch):
    """truth.json, key for key and in order, is what the study's config file (read from
    the repository's root, as its run was) makes now: the study resumes and replays."""
    monkeypatch.chdir(ROOT)
    conf = study.with_suffix(".toml").relative_to(ROOT)
    cfg = TruthConfig.from_options({}, conf)
    made = study_config(cfg, [p.id for p in load_plans(cfg.plans_file)])
    saved = json.loads((study / "truth.json").read_text())
    made.pop("environment"), saved.pop("environment")
    if "plan_hashes" not in saved:  # recorded before plan hashes: read as it is
        made.pop("plan_hashes")
    saved.pop(SEED_INDEX, None)  # kicks taken over from another study: written by hand
    assert list(made.items()) == list(saved.items())
    assert cfg.out == str(study.relative_to(ROOT))


@pytest.mark.parametrize("defense", ["time", "angle", "combined"])
def test_the_committed_learning_runs_are_what_their_configs_make(defense, monkeypatch):
    from fkmujoco.experiments.learn import build, describe

    monkeypatch.chdir(ROOT)
    cfg = LearnConfig.from_options({}, f"runs/paper/learn-{defense}.toml")
    saved = json.loads(Path(cfg.out, "run.json").read_text())
    saved.pop("environment")
    assert list(describe(cfg, build(cfg)).items()) == list(saved.items())
