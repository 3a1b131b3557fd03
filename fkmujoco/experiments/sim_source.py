"""Rewards from simulated free kicks, for the learner's loop (``--source sim``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fkmujoco.game.defenses.registry import DEFENSES
from fkmujoco.game.episode import run_episode
from fkmujoco.game.plans import load_plans
from fkmujoco.physics.simulator import Simulator


class SimSource:
    """``source(spot, plan, rng)`` plays one episode and returns its reward.

    The episode's seed is drawn from ``rng`` (the loop's per-kick generator),
    so a learning run is reproducible from its seed. With ``record_dir`` every
    episode is also written as ``<record_dir>/kick_<n>.rrd``.
    """

    name = "sim"

    def __init__(
        self,
        defense: str,
        plans_file: str | None = None,
        record_dir: str | Path | None = None,
        vision_noise: float = 0.0,
    ):
        DEFENSES.key(defense)  # a known defense, or a UserError naming the known ones
        self.defense = defense
        self._plans = load_plans(plans_file)
        self.plans = [p.id for p in self._plans]
        self.record_dir = Path(record_dir) if record_dir else None
        if self.record_dir is not None:
            self.record_dir.mkdir(parents=True, exist_ok=True)
        self.vision_noise = vision_noise
        self._sim = Simulator()
        self.episodes: list[dict] = []
        self.next_number = 1
        """The number of the next recorded episode (kick_NNNN.rrd); a parallel
        learner sets it to the kick's place in the experiment."""

    def __call__(self, spot, plan: str, rng: np.random.Generator) -> int:
        seed = int(rng.integers(2**31 - 1))
        res = run_episode(
            plan,
            self.defense,
            (float(spot[0]), float(spot[1])),
            seed,
            plans=self._plans,
            record=self.record_dir is not None,
            vision_noise=self.vision_noise,
            sim=self._sim,
        )
        self.episodes.append(res.info)
        if self.record_dir is not None:
            from fkmujoco.recording.episode import write_episode_recording

            n, self.next_number = self.next_number, self.next_number + 1
            write_episode_recording(res.trace, self.record_dir / f"kick_{n:04d}.rrd")
        return int(res.info["reward"])


def make_sim_source(defense: str, seed: int = 0, **kw) -> SimSource:
    """The learner's hook (``fkmujoco learn --source sim --defense D``)."""
    del seed  # episodes are seeded from the loop's per-kick generator
    return SimSource(defense, **kw)
