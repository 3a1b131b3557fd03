"""Episodes replay bit for bit: speed work on the episode loop must not change a result.

The free kick is chaotic (a last-digit change in one frame grows into another
episode), so reordering a floating-point expression, or swapping ``np.hypot``
for Python's ``math.hypot`` (which rounds differently in ~0.1 % of cases),
shows up here. Each stored case holds the episode's ``info`` (minus its wall
time) and a SHA-256 of its recorded trace: the state arrays' bytes, the role
labels and the events.

The hashes pin their environment (MuJoCo, numpy, numba, the CPU's SIMD paths
and libm), so the file stores one entry per platform the cases were recorded
on, and the test is skipped, not failed, on a platform it has no entry for (a
CI machine with another CPU would otherwise fail on a last-digit difference
that says nothing about the code). ``python tests/test_game_episode_identity.py
--write`` records this platform's entry, from code whose episodes are known to
be the reference ones (a commit before the change under test), leaving the
others; after a deliberate behaviour change, drop every entry, record again and
say why in the commit.
"""

from __future__ import annotations

import hashlib
import json
import platform
import sys
from pathlib import Path

import numpy as np
import pytest

from fkmujoco.game.episode import run_episode
from fkmujoco.physics.simulator import Simulator

DATA = Path(__file__).parent / "data" / "episode_identity.json"
CASES = (  # plan, defense, ball, seed, options: every defense, pre- and post-kick paths
    ("fk1", "time", (2.5, 1.5), 0, {}),
    ("fk3", "combined", (1.0, 2.5), 1, {}),
    ("fk5", "angle", (3.0, 2.5), 2, {}),
    ("fk2", "combined", (0.5, 0.8), 3, {}),
    ("fk6", "none", (2.0, 1.0), 4, {}),
    ("fk4", "time", (1.5, 2.0), 5, {"vision_noise": 0.01}),
)


def platform_fingerprint() -> dict:
    """What the bits of an episode depend on besides the code."""
    import mujoco
    import numba

    try:
        from numpy._core._multiarray_umath import __cpu_features__
    except ImportError:  # numpy < 2
        from numpy.core._multiarray_umath import __cpu_features__

    return {
        "python": platform.python_version(),
        "machine": platform.machine(),
        "numpy": np.__version__,
        "mujoco": mujoco.__version__,
        "numba": numba.__version__,
        "cpu_features": sorted(k for k, v in __cpu_features__.items() if v),
    }


def trace_hash(trace) -> str:
    """SHA-256 of everything an episode recording holds frame by frame."""
    h = hashlib.sha256()
    for a in (trace.t, trace.robot_pose, trace.robot_vel, trace.ball_pos, trace.ball_vel):
        a = np.ascontiguousarray(a, dtype=np.float64)
        h.update(repr(a.shape).encode())
        h.update(a.tobytes())
    h.update(repr([sorted(r.items()) for r in trace.roles]).encode())
    h.update(repr([(e.t, e.kind, e.text, e.robot) for e in trace.events]).encode())
    return h.hexdigest()


def play(case: tuple, sim: Simulator) -> dict:
    plan, defense, ball, seed, options = case
    res = run_episode(plan, defense, ball, seed, sim=sim, record=True, **options)
    info = {k: v for k, v in res.info.items() if k != "wall_seconds"}
    return {"info": info, "trace_sha256": trace_hash(res.trace)}


@pytest.fixture(scope="module")
def stored() -> list[dict]:
    here = platform_fingerprint()
    for entry in json.loads(DATA.read_text())["platforms"]:
        if entry["platform"] == here:
            return entry["cases"]
    pytest.skip("identity hashes were recorded on other platforms only (see the module doc)")


@pytest.mark.parametrize("k", range(len(CASES)))
def test_episode_replays_bit_identical(k: int, stored: list[dict], sim: Simulator) -> None:
    got = json.loads(json.dumps(play(CASES[k], sim)))  # as stored: lists, not tuples
    want = stored[k]
    assert got["info"] == want["info"]
    assert got["trace_sha256"] == want["trace_sha256"]


@pytest.fixture(scope="module")
def sim() -> Simulator:
    return Simulator()


if __name__ == "__main__" and "--write" in sys.argv:
    s = Simulator()
    here = platform_fingerprint()
    entries = [e for e in json.loads(DATA.read_text())["platforms"] if e["platform"] != here]
    entries.append({"platform": here, "cases": [play(c, s) for c in CASES]})
    DATA.write_text(json.dumps({"platforms": entries}, indent=1) + "\n")
    print(f"wrote {DATA} ({len(entries)} platforms)")
