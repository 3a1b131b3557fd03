"""Online learning of free-kick plans (the paper's GP-UCB) and its baselines.

Knows nothing of MuJoCo: a reward source is any callable
``(spot, plan, rng) -> 0/1``. Modules: ``reward_map`` (true/prior maps, CSV),
``gp_bank`` (one GP per plan), ``policies`` (gp-ucb and baselines), ``loop``
(Algorithm 1, records, resume), ``regret`` (Eq. 2, CIs), ``sources``,
``synthetic`` (a built-in map), ``latency`` (decision-time benchmark).
"""

from fkmujoco.learning.gp_bank import GPBank
from fkmujoco.learning.loop import (
    ContinuousSpots,
    Experiment,
    GridSpots,
    KickRecord,
    run_experiment,
    run_online,
)
from fkmujoco.learning.policies import POLICIES, GPSettings, Policy, PolicyConfig, make_policy
from fkmujoco.learning.reward_map import RewardMap, load_reward_map
from fkmujoco.learning.sources import RewardSource, SurrogateSource
from fkmujoco.learning.synthetic import synthetic_map

__all__ = [
    "POLICIES",
    "ContinuousSpots",
    "Experiment",
    "GPBank",
    "GPSettings",
    "GridSpots",
    "KickRecord",
    "Policy",
    "PolicyConfig",
    "RewardMap",
    "RewardSource",
    "SurrogateSource",
    "load_reward_map",
    "make_policy",
    "run_experiment",
    "run_online",
    "synthetic_map",
]
