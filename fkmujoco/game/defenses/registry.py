"""Defenses by name: the one list that the command line, the episode, truth, replay and
the sim source read.

``DEFENSES`` is a :class:`fkmujoco.registry.Registry`: a name and what builds the
defense, a callable returning an object implementing
:class:`~fkmujoco.game.defenses.protocol.Defense` (a class is one), or its
``"module:attr"`` path. The built-ins are registered here; a user registers their own
from their own script::

    DEFENSES.register("wall", WallDefense, description="five robots on the goal line")

and from then on ``run_episode(plan, "wall", ...)``, ``make_defense("wall")`` and
every name check (``DEFENSES.key``) know it. This module imports nothing heavy (the
built-ins are import paths, loaded when first built), so that ``--help`` texts can
list the names (``DEFENSES.describe()``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from fkmujoco.registry import Registry

if TYPE_CHECKING:
    from fkmujoco.game.defenses.protocol import Defense

DEFENSES: Registry[Defense] = Registry(
    "defense", methods=("reset", "decide"), attributes={"name": str}
)
"""Every defense by name; what it builds has ``reset``, ``decide`` and a str ``name``."""


def make_defense(name: str, **settings: Any) -> Defense:
    """A new defense by name; ``settings`` (for the built-ins: ``field``, ``rules``,
    ``model``, and ``phi_max`` for the marking ones) go to what builds it."""
    return DEFENSES.build(name, **settings)


def as_defense(defense: str | Defense) -> Defense:
    """A defense from a name (a new one, see :func:`make_defense`) or the object itself."""
    return DEFENSES.resolve(defense)


# ----------------------------------------------------------------------
# the built-ins
# ----------------------------------------------------------------------
_ROLES = "fkmujoco.game.defenses.roles:RoleDefense"
for _m in ("time", "angle", "combined"):
    DEFENSES.register(_m, _ROLES, kwargs={"measure": _m})
DEFENSES.register(
    "none", "fkmujoco.game.defenses.goalie_only:GoalieOnlyDefense", description="goalie only"
)
# variants for the library of known opponents (docs/reports/defense-audit.md, change 4): the
# marking defenses with the shot-blocking variant's distances (not the paper's)
for _m in ("time", "angle", "combined"):
    DEFENSES.register(
        f"{_m}-shotblock",
        _ROLES,
        kwargs={"measure": _m, "shot_blocking": True, "name": f"{_m}-shotblock"},
        description="shot-blocking variant",
    )
