"""The built-in opponents: ``fkmujoco serve`` with both teams built in plays the truth
study's kicks to the bit, and writes its table (the same columns), resumably."""

from __future__ import annotations

import json
import signal
import subprocess
import sys

import pytest

from fkmujoco.experiments import truth
from fkmujoco.experiments.store import cell
from fkmujoco.experiments.truth import KICK_FIELDS, read_kicks
from fkmujoco.ssl import messages as m
from fkmujoco.ssl.world import SSLWorld, WorldConfig


def serve(out, *args) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "fkmujoco", "serve", "--time-mode", "fast", "--quiet"]
    cmd += ["--control-port", "0", "--blue-port", "0", "--yellow-port", "0", "--no-referee"]
    cmd += ["--out", str(out), "--json", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600)


def test_serve_with_both_teams_built_in_writes_truths_rows_and_resumes(tmp_path):
    out = tmp_path / "fk3-combined"
    args = ["--yellow", "fk3", "--blue", "combined", "--vision-address", "127.0.0.1:9"]
    first = serve(out, *args, "--free-kicks", "2")
    assert first.returncode == 0, first.stderr
    assert json.loads(first.stdout)["free_kicks"] == 2
    header = (out / "kicks.csv").read_text().splitlines()[0].split(",")
    assert tuple(header) == KICK_FIELDS
    again = serve(out, *args, "--free-kicks", "3")  # one more: the first two are kept
    assert again.returncode == 0, again.stderr
    rows = read_kicks(out / "kicks.csv")
    assert len(rows) == 3 and len({(r["x"], r["y"]) for r in rows}) == 3
    # the same kicks played by truth's own worker: the same rows
    truth.init_worker("combined", None, None)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    for r in rows:
        ref = truth.play_kick(("fk3", r["x"], r["y"], r["rep"], int(r["seed"])))
        for k in KICK_FIELDS:
            if k in ("wall_seconds", "x", "y", "rep", "reward"):
                continue
            assert str(r[k]) == str(cell(ref[k])), k
        assert [r[k] for k in ("x", "y", "rep", "reward")] == [
            ref[k] for k in ("x", "y", "rep", "reward")
        ]
    different = serve(out, "--yellow", "fk3", "--blue", "time", "--free-kicks", "1")
    assert different.returncode == 2 and "other options" in different.stderr


def test_a_network_attack_against_a_built_in_defense_is_refereed():
    rows: list[dict] = []
    world = SSLWorld(
        WorldConfig(blue="time", free_kicks=1, ball_spots="3.0,2.0", setup_time=0.5),
        time_mode="lockstep",
        on_kick=rows.append,
    )
    while not world.done:  # the network attack never kicks
        world.step()
    assert rows[0]["outcome"] == "timeout" and rows[0]["plan"] == "network"
    assert rows[0]["end_time"] == pytest.approx(10.0, abs=0.1)
    assert world.referee.command == m.Referee.HALT  # after the last free kick
    assert "timeout" in world.referee.status
