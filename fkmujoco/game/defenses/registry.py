"""Defenses by name: the one list that the command line, the episode, truth, replay and
the sim source read.

A defense is registered as a name and a factory, a callable that returns an object
implementing :class:`~fkmujoco.game.defenses.protocol.Defense` (a class is a factory).
The built-ins are registered here; a user registers their own from their own script::

    register_defense("wall", WallDefense, description="five robots on the goal line")

and from then on ``run_episode(plan, "wall", ...)``, ``make_defense("wall")`` and
every name check know it. This module imports nothing heavy (the built-ins' factories
import their module when first called), so that ``--help`` texts can list the names.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

from fkmujoco.errors import UserError

if TYPE_CHECKING:
    from fkmujoco.game.defenses.protocol import Defense

DefenseFactory = Callable[..., "Defense"]
"""Called with the keyword settings given to :func:`make_defense` (none by default)."""

_NAME = re.compile(r"[a-z0-9][a-z0-9_-]*\Z")
_FACTORIES: dict[str, DefenseFactory] = {}
_DESCRIPTIONS: dict[str, str] = {}


def register_defense(
    name: str, factory: DefenseFactory, *, description: str = "", replace: bool = False
) -> None:
    """Make ``factory`` the defense called ``name`` (lower case, digits, '-' or '_').

    A name already taken is refused unless ``replace`` (so that a script cannot shadow
    a built-in by accident); ``description`` is shown beside the name in help texts.
    """
    if not isinstance(name, str) or not _NAME.match(name):
        raise UserError(f"defense name {name!r} must be lower case letters, digits, '-' or '_'")
    if not callable(factory):
        raise UserError(f"defense factory {factory!r} for {name!r} is not callable")
    if name in _FACTORIES and not replace:
        raise UserError(f"defense {name!r} is already registered (pass replace=True)")
    _FACTORIES[name] = factory
    _DESCRIPTIONS[name] = description


def unregister_defense(name: str) -> None:
    """Forget the defense called ``name`` (a script cleaning up after itself)."""
    _FACTORIES.pop(defense_name(name))
    _DESCRIPTIONS.pop(name.strip().lower(), None)


def defense_names() -> tuple[str, ...]:
    """The registered names, built-ins first, then in the order they were registered."""
    return tuple(_FACTORIES)


def defense_name(name: object) -> str:
    """``name`` as registered (case and surrounding blanks ignored), or a UserError
    naming it and the known names: the one name check."""
    key = str(name).strip().lower()
    if key not in _FACTORIES:
        raise UserError(f"unknown defense {name!r} (choose from {', '.join(_FACTORIES)})")
    return key


def describe_defenses() -> str:
    """The names for a help text: "time, angle, combined, none (goalie only)"."""
    return ", ".join(f"{n} ({d})" if d else n for n, d in _DESCRIPTIONS.items())


def make_defense(name: str, **settings: Any) -> Defense:
    """A new defense by name; ``settings`` (for the built-ins: ``field``, ``rules``,
    ``model``, and ``phi_max`` for the marking ones) go to its factory."""
    key = defense_name(name)
    return _checked(_FACTORIES[key](**settings), key)


def as_defense(defense: str | Defense) -> Defense:
    """A defense from a name (a new one, see :func:`make_defense`) or the object itself."""
    if isinstance(defense, str):
        return make_defense(defense)
    return _checked(defense, getattr(defense, "name", type(defense).__name__))


def _checked(defense: Any, name: str) -> Defense:
    missing = [m for m in ("reset", "decide") if not callable(getattr(defense, m, None))]
    if missing or not isinstance(getattr(defense, "name", None), str):
        what = ", ".join(missing) if missing else "a str name"
        raise UserError(f"defense {name!r} ({type(defense).__name__}) has no {what}")
    return defense


class _Names(Sequence[str]):
    """The registered names as a live, read-only sequence (``DEFENSE_NAMES``)."""

    def __getitem__(self, i):  # type: ignore[override]
        return defense_names()[i]

    def __len__(self) -> int:
        return len(_FACTORIES)

    def __iter__(self) -> Iterator[str]:
        return iter(defense_names())

    def __contains__(self, name: object) -> bool:
        return name in _FACTORIES

    def __eq__(self, other: object) -> bool:
        return tuple(self) == (tuple(other) if isinstance(other, Sequence) else other)

    def __hash__(self) -> int:
        return hash(defense_names())

    def __repr__(self) -> str:
        return repr(defense_names())


DEFENSE_NAMES: Sequence[str] = _Names()
"""Every registered defense name, as the registry holds them now."""


# ----------------------------------------------------------------------
# the built-ins
# ----------------------------------------------------------------------
def _marking(measure: str, shot_blocking: bool = False) -> DefenseFactory:
    def build(**settings: Any) -> Defense:
        from fkmujoco.game.defenses.roles import RoleDefense

        if shot_blocking:
            settings = {"shot_blocking": True, "name": f"{measure}-shotblock", **settings}
        return RoleDefense(measure, **settings)

    tag = "_shotblock" if shot_blocking else ""
    build.__name__ = build.__qualname__ = f"{measure}{tag}_defense"
    build.__doc__ = (
        f"The {measure.capitalize()} defense with the shot-blocking variant's distances "
        "(a RoleDefense with shot_blocking=True; not the paper's)."
        if shot_blocking
        else f"The paper's {measure.capitalize()} defense (a RoleDefense)."
    )
    return build


def _goalie_only(phi_max: float | None = None, **settings: Any) -> Defense:
    """The goalie-only defense (``phi_max``, a marking setting, is not used)."""
    from fkmujoco.game.defenses.goalie_only import GoalieOnlyDefense

    return GoalieOnlyDefense(**settings)


for _m in ("time", "angle", "combined"):
    register_defense(_m, _marking(_m))
register_defense("none", _goalie_only, description="goalie only")
# variants for the library of known opponents (docs/defense-audit.md, change 4)
for _m in ("time", "angle", "combined"):
    register_defense(
        f"{_m}-shotblock",
        _marking(_m, shot_blocking=True),
        description="shot-blocking variant",
    )
