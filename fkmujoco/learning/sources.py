"""Reward sources: whatever turns a (spot, plan) into a 0/1 reward.

The learning loop only calls ``source(spot, plan, rng)``. The surrogate draws
Bernoulli(rbar(s, a)) from a true-reward map; the simulator source of the
experiments code (``fkmujoco.experiments.sim_source.make_sim_source``) kicks a
MuJoCo episode seeded from ``rng``. Either may carry metadata: ``name``,
``plans`` (the plan ids it can run) and ``truth`` (a map for regret).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import numpy as np

from fkmujoco.learning.reward_map import RewardMap


@runtime_checkable
class RewardSource(Protocol):
    """``__call__(spot, plan, rng) -> 0 or 1``: one free kick and whether it scored."""

    def __call__(
        self, spot: Sequence[float] | np.ndarray, plan: str, rng: np.random.Generator
    ) -> int: ...


class SurrogateSource:
    """Bernoulli(rbar(s, a)) with rbar from a true map (lookup rule of RewardMap).

    One uniform draw per kick, compared with rbar: two policies that choose
    the same plan at the same kick of the same seed see the same outcome
    (common random numbers make policy comparisons less noisy).
    """

    name = "surrogate"

    def __init__(self, truth: RewardMap) -> None:
        self.truth = truth
        self.plans = truth.plans

    def __call__(self, spot, plan: str, rng: np.random.Generator) -> int:
        p = self.truth.rbar(spot)[self.truth.plan_index(plan)]
        return int(rng.random() < p)
