"""The defenses: the paper's Time, Angle and Combined, the goalie-only "none", and a
registry through which a user adds their own.

One module per part: ``protocol`` (what a defense is: ``name``, ``reset``,
``decide(snapshot, kicked)``), ``decision`` (what it returns), ``registry`` (defenses by
name), ``base`` (the memory the built-ins share), ``stability`` (role hysteresis, the
latched kicker), ``goalie``, ``threats`` (the Time, Angle and Combined measures),
``reach`` (the goalie's reach behind the angle thresholds), ``roles`` (the
role-assignment core of the three marking defenses), ``goalie_only`` ("none") and
``separation`` (the waiting defenders kept apart, applied by the episode).

Names are imported from their module when first asked for, so that ``from
fkmujoco.game.defenses import make_defense`` (a help text listing the names) does not
compile the kernels.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "decision": (
        "BLOCKER", "BLUE", "GOALIE", "IDLE", "INTERCEPTOR", "MARKER", "ROLE_NAMES", "YELLOW",
        "DefenseDecision", "RoleAssignment",
    ),
    "protocol": ("Defense",),
    "base": ("DefenseBase",),
    "registry": ("DEFENSES", "as_defense", "make_defense"),
    "stability": ("KICKER_RADIUS", "ROLE_HYSTERESIS", "find_kicker"),
    "goalie": ("GoalieTarget",),
    "threats": (
        "MEASURE_CODES", "PASS_SPEED", "PHI_MAX", "SHOT_SPEED", "THREAT_ANGLE_HYSTERESIS",
        "THREAT_TIME_HYSTERESIS", "rank_threats", "threat_angle", "threat_time",
    ),
    "roles": ("RoleDefense",),
    "reach": ("MEAN_LATENCY", "goalie_reach_angle", "second_blocker_angle"),
    "goalie_only": ("GoalieOnlyDefense",),
    "separation": ("separate_defenders", "separate_defenders_reference"),
}  # fmt: skip
_MODULE_OF = {name: module for module, names in _EXPORTS.items() for name in names}
_MOVED = dict.fromkeys(("benchmark_snapshots", "measure_assign_time"), "fkmujoco.game.bench")
"""Old names of this package that now live elsewhere (benchmarks are not the domain's)."""

__all__ = sorted(_MODULE_OF)


def __getattr__(name: str) -> Any:
    if name in _MODULE_OF:
        module = importlib.import_module(f"{__name__}.{_MODULE_OF[name]}")
    elif name in _MOVED:
        module = importlib.import_module(_MOVED[name])
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(module, name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_MODULE_OF))
