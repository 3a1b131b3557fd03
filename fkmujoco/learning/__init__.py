"""Online learning of free-kick plans (the paper's GP-UCB) and its baselines.

Knows nothing of MuJoCo: a reward source is any callable
``(spot, plan, rng) -> 0/1``. Modules: ``reward_map`` (true/prior maps, CSV),
``gp_bank`` (one GP per plan), ``policies`` (gp-ucb and baselines), ``registry``
(learners by name), ``loop`` (Algorithm 1, records, resume), ``regret`` (Eq. 2,
CIs), ``sources``, ``synthetic`` (a built-in map), ``latency`` (decision-time
benchmark).

Names are imported from their module when first asked for, so that the registry
(``--policy`` names for a help text) loads without scikit-learn.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "gp_bank": ("GPBank",),
    "loop": ("ContinuousSpots", "Experiment", "GridSpots", "KickRecord", "run_experiment",
             "run_online"),
    "policies": ("GPSettings", "Policy", "PolicyConfig", "make_policy"),
    "registry": ("POLICIES", "PolicyEntry"),
    "reward_map": ("RewardMap", "load_reward_map"),
    "sources": ("RewardSource", "SurrogateSource"),
    "synthetic": ("synthetic_map",),
}  # fmt: skip
_MODULE_OF = {name: module for module, names in _EXPORTS.items() for name in names}

__all__ = sorted(_MODULE_OF)


def __getattr__(name: str) -> Any:
    if name not in _MODULE_OF:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{_MODULE_OF[name]}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_MODULE_OF))
