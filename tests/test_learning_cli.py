"""``fkmujoco learn``: JSON fields, determinism, config files, output files, errors."""

import csv
import json

import pytest

from fkmujoco.cli import main

KEYS = ("regret_mean", "regret_ci95", "reward_mean", "optimal_mean")


def learn_json(capsys, *argv):
    assert main(["learn", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_fields_and_lengths(capsys):
    out = learn_json(capsys, "--policy", "gp-ucb", "--runs", "3", "--kicks", "7", "--seed", "2")
    assert out["policy"] == "gp-ucb" and out["runs"] == 3 and out["kicks"] == 7
    for k in KEYS:
        assert len(out[k]) == 7, k
        assert all(isinstance(v, float) for v in out[k])
    assert all(v >= 0 for v in out["regret_mean"])
    assert out["settings"]["beta"] == 1.0


def test_same_seed_same_json_other_seed_differs(capsys):
    argv = ("--policy", "gp-ts", "--runs", "2", "--kicks", "6")
    a = learn_json(capsys, *argv, "--seed", "9")
    b = learn_json(capsys, *argv, "--seed", "9")
    c = learn_json(capsys, *argv, "--seed", "10")
    assert a == b
    assert a["regret_mean"] != c["regret_mean"]


def test_user_map_and_out_dir(tmp_path, capsys):
    m = tmp_path / "map.csv"
    m.write_text(
        "x,y,plan,reward\n1,1,a,0.9\n1,1,b,0.1\n2,2,a,0.1\n2,2,b,0.8\n3,2,a,0.5\n3,2,b,0.5\n"
    )
    out = tmp_path / "res"
    argv = ["learn", "--truth", str(m), "--policy", "oracle", "--runs", "2", "--kicks", "4"]
    assert main([*argv, "--out", str(out)]) == 0
    assert "regret" in capsys.readouterr().out  # the human table
    res = json.loads((out / "results.json").read_text())
    assert res["plans"] == ["a", "b"] and res["regret_mean"] == [0.0] * 4
    rows = list(csv.DictReader(open(out / "per_kick.csv")))
    assert len(rows) == 4 and "regret_ci95" in rows[0]
    recs = list(csv.DictReader(open(out / "records.csv")))
    assert len(recs) == 8 and {r["plan"] for r in recs} <= {"a", "b"}


def test_resume_completes_and_matches(tmp_path, capsys):
    full = tmp_path / "full"
    part = tmp_path / "part"
    base = ["learn", "--runs", "2", "--kicks", "6", "--seed", "3"]
    assert main([*base, "--out", str(full)]) == 0
    assert main([*base, "--out", str(part)]) == 0
    lines = (part / "records.csv").read_text().splitlines()
    # header + 4 kicks of run 0 + half a line torn by the crash
    (part / "records.csv").write_text("\n".join(lines[:5]) + "\n0,4,1.5")
    assert main([*base, "--out", str(part), "--resume"]) == 0
    capsys.readouterr()
    a = json.loads((full / "results.json").read_text())
    b = json.loads((part / "results.json").read_text())
    assert a == b


def test_config_file_and_command_line_override(tmp_path, capsys):
    cfg = tmp_path / "learn.toml"
    cfg.write_text('policy = "ucb1"\nruns = 2\nkicks = 5\nseed = 4\n')
    out = learn_json(capsys, "--config", str(cfg))
    assert out["policy"] == "ucb1" and out["kicks"] == 5
    out = learn_json(capsys, "--config", str(cfg), "--kicks", "3", "--policy", "random")
    assert out["policy"] == "random" and out["kicks"] == 3 and out["runs"] == 2


def run_error(capsys, *argv) -> str:
    assert main(["learn", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err
    return err


@pytest.mark.parametrize(
    "argv, needle",
    [
        (("--beta", "-1"), "-1"),
        (("--beta", "x"), "'x' is not a number"),
        (("--runs", "0"), "runs 0"),
        (("--source", "sim", "--defense", "zonal"), "zonal"),
        (("--source", "sim"), "--defense"),
        (("--truth", "/no/such.csv"), "/no/such.csv"),
        (("--noise", "0"), "--noise 0.0 must be > 0"),
        (("--prior-mean", "0.2", "--prior-map", "x.csv"), "not both"),
        (("--policy", "best-fixed", "--source", "sim", "--defense", "time"), "true reward map"),
    ],
)
def test_errors_are_one_line_naming_the_value(capsys, argv, needle):
    assert needle in run_error(capsys, *argv)


def test_unknown_policy_and_bad_config(tmp_path, capsys):
    assert main(["learn", "--policy", "nope"]) == 2
    assert "nope" in capsys.readouterr().err
    cfg = tmp_path / "c.toml"
    cfg.write_text('policy = "nope"\n')
    assert "unknown policy 'nope'" in run_error(capsys, "--config", str(cfg))
    cfg.write_text("colour = 3\n")
    assert "unknown key 'colour'" in run_error(capsys, "--config", str(cfg))
    cfg.write_text("runs = [\n")
    assert "not valid TOML" in run_error(capsys, "--config", str(cfg))


def test_malformed_map_named(tmp_path, capsys):
    m = tmp_path / "bad.csv"
    m.write_text("x,y,plan,reward\n1,1,fk1,2\n")
    err = run_error(capsys, "--truth", str(m))
    assert "bad.csv:2" in err and "reward 2" in err


def test_prior_map_and_continuous_spots(tmp_path, capsys):
    from fkmujoco.learning.synthetic import synthetic_map

    p = tmp_path / "prior.csv"
    synthetic_map().to_csv(p)
    argv = ("--prior-map", str(p), "--beta", "0", "--runs", "4", "--kicks", "10")
    out = learn_json(capsys, *argv)
    assert out["settings"]["prior_map"] == str(p)
    # a perfect prior: the greedy choice starts optimal and stays close to it
    assert out["regret_mean"][0] == 0.0
    assert sum(out["regret_mean"]) / 10 < 0.05
    out = learn_json(capsys, "--spots", "continuous", "--runs", "1", "--kicks", "4")
    assert len(out["regret_mean"]) == 4


def test_config_paths_are_next_to_the_file(tmp_path, monkeypatch, capsys):
    from fkmujoco.learning.synthetic import synthetic_map

    d = tmp_path / "runs"
    d.mkdir()
    synthetic_map(n_plans=3).to_csv(d / "truth.csv")
    (d / "learn.toml").write_text(
        'truth = "truth.csv"\npolicy = "gp-ucb"\nprior-mean = 0.2\nruns = 1\nkicks = 3\n'
    )
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    out = learn_json(capsys, "--config", str(d / "learn.toml"))
    assert out["plans"] == ["fk1", "fk2", "fk3"]
    assert out["settings"]["prior_mean"] == 0.2
