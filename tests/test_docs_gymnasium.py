"""docs/gymnasium.md's script runs as written and prints both agents' rewards."""

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[1] / "docs" / "gymnasium.md"


def _script(marker: str = "gp-ucb rewards") -> str:
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)
    (script,) = [b for b in blocks if marker in b]
    return script


def test_the_docs_script_runs_a_random_agent_and_gp_ucb(tmp_path):
    path = tmp_path / "bandit.py"
    path.write_text(_script())
    out = subprocess.run(
        [sys.executable, str(path)], capture_output=True, text=True, timeout=600, cwd=tmp_path
    )
    assert out.returncode == 0, out.stderr[-2000:]
    lines = out.stdout.strip().splitlines()
    kicks = int(re.search(r"KICKS = (\d+)", _script()).group(1))
    for who, line in zip(("random", "gp-ucb"), lines[-2:], strict=True):
        m = re.fullmatch(who + r" rewards: \[([01, ]*)\] goals (\d+)", line)
        assert m, line
        rewards = [int(v) for v in m.group(1).split(",")]
        assert len(rewards) == kicks and sum(rewards) == int(m.group(2))


@pytest.mark.rl
@pytest.mark.skipif(
    not all(importlib.util.find_spec(m) for m in ("stable_baselines3", "torch", "moviepy")),
    reason="needs the [rl] extra and moviepy (make test-latest installs them)",
)
def test_the_docs_ppo_script_trains_and_films(tmp_path):
    script = _script("PPO(")
    assert len(script.strip().splitlines()) <= 30
    path = tmp_path / "ppo.py"
    path.write_text(script)
    out = subprocess.run(
        [sys.executable, str(path)], capture_output=True, text=True, timeout=900, cwd=tmp_path
    )
    assert out.returncode == 0, out.stderr[-2000:]
    assert re.fullmatch(r"outcome: \w+ return: -?[0-9.]+", out.stdout.strip().splitlines()[-1])
    assert (tmp_path / "ppo_ssl_free_kick.zip").stat().st_size > 10_000
    (video,) = (tmp_path / "videos").glob("*.mp4")
    assert video.stat().st_size > 1_000
