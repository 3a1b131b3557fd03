"""Online learning with rewards from simulated free kicks (``learn --source sim``)."""

import json

from fkmujoco.cli import main
from fkmujoco.recording.reader import read_recording


def test_learning_from_the_simulator_records_every_kick(tmp_path, capsys):
    eps = tmp_path / "episodes"
    argv = [
        "learn", "--source", "sim", "--defense", "none", "--plans", "fk1,fk3",
        "--runs", "1", "--kicks", "2", "--seed", "3", "--json",
        "--record-episodes", str(eps), "--record", str(tmp_path / "exp.rrd"),
    ]  # fmt: skip
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["source"] == "sim" and out["kicks"] == 2
    assert all(r in (0.0, 1.0) for r in out["reward_mean"])
    files = sorted(eps.glob("*.rrd"))
    assert len(files) == 2
    info = read_recording(files[0]).info
    assert info["defense"] == "none" and info["plan"] in ("fk1", "fk3")
    assert read_recording(tmp_path / "exp.rrd").kind == "experiment"
