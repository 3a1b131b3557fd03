"""Experiment recordings round-trip: kicks, GP maps, regret curves, summary."""

from __future__ import annotations

import numpy as np
import pytest

from fkmujoco.recording import layout as L
from fkmujoco.recording.experiment import ExperimentRecorder
from fkmujoco.recording.reader import read_recording
from fkmujoco.recording.synthetic import synthetic_experiment


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    path = tmp_path_factory.mktemp("exp") / "experiment.rrd"
    logged = synthetic_experiment(path, n_kicks=12, n_runs=2)
    return path, logged


def test_kind_and_summary(written):
    path, logged = written
    rec = read_recording(path)
    assert rec.kind == "experiment"
    assert rec.info["policy"] == "gp-ucb"
    assert rec.info["plans"] == logged["plans"]
    np.testing.assert_allclose(rec.info["grid_x"], logged["gx"])
    summary = rec.document["summary"]
    assert summary["kicks"] == len(logged["kicks"]) == 24
    assert summary["runs"] == 2
    assert sum(summary["plan_counts"].values()) == 24
    assert rec.kicks == 12
    assert summary["regret_curves"]["gp-ucb"]["kicks"] == 12


def test_per_kick_values(written):
    path, logged = written
    rec = read_recording(path)
    kicks, rewards = rec.temporal(f"{L.REWARDS}/run1", "Scalars:scalars", timeline=L.KICK)
    run1 = [k for k in logged["kicks"] if k[1] == 1]
    assert list(kicks) == [k[0] for k in run1]
    assert [r[0] for r in rewards] == [k[5] for k in run1]
    _, cum = rec.temporal(f"{L.CUM_REGRET}/run1", "Scalars:scalars", timeline=L.KICK)
    np.testing.assert_allclose([c[0] for c in cum], np.cumsum([k[6] for k in run1]))
    _, spots = rec.temporal(f"{L.SPOTS}/run1", "Points3D:positions", timeline=L.KICK)
    np.testing.assert_allclose(np.array(spots[-1])[:, :2], [(k[2], k[3]) for k in run1])


def test_gp_maps_round_trip(written):
    path, logged = written
    rec = read_recording(path)
    plan = logged["plans"][0]
    assert f"{L.GP}/{plan}/mean" in rec.entities and f"{L.GP}/{plan}/sigma" in rec.entities
    kicks, buffers = rec.temporal(f"{L.GP}/{plan}/mean", "DepthImage:buffer", timeline=L.KICK)
    assert list(kicks) == sorted(logged["maps"])
    ny, nx = len(logged["gy"]), len(logged["gx"])
    img = np.frombuffer(bytes(buffers[-1][0]), dtype=np.float32).reshape(ny, nx)
    expected = logged["maps"][kicks[-1]][0][plan]
    np.testing.assert_allclose(np.flipud(img), expected, atol=1e-6)  # row 0 is the top (max y)


def test_regret_curve(written):
    path, logged = written
    rec = read_recording(path)
    mean, ci = logged["curve"]
    _, got = rec.temporal(f"{L.REGRET_CURVES}/gp-ucb/mean", "Scalars:scalars", timeline=L.KICK)
    np.testing.assert_allclose([g[0] for g in got], mean)
    _, hi = rec.temporal(f"{L.REGRET_CURVES}/gp-ucb/ci_high", "Scalars:scalars", timeline=L.KICK)
    np.testing.assert_allclose([g[0] for g in hi], mean + ci)


def test_bad_map_shape_and_close_twice(tmp_path):
    rec = ExperimentRecorder(
        tmp_path / "e.rrd", policy="p", defense="d", plans=["a"], grid_x=[0, 1, 2], grid_y=[0, 1]
    )
    with pytest.raises(ValueError, match="shape"):
        rec.log_gp_maps(0, {"a": np.zeros((3, 2))}, {})
    rec.close()
    rec.close()
    assert read_recording(tmp_path / "e.rrd").kind == "experiment"
