"""Plan sets by name: what ``--plans NAME`` (``kick``, ``truth``, a ``[sim]`` table's
``plans_file``) and :func:`fkmujoco.game.plans.load_plans` accept besides a file.

``PLAN_SETS`` is a :class:`fkmujoco.registry.Registry`; an entry builds its set with no
arguments (a list of :class:`~fkmujoco.game.plans.Plan`, or anything ``load_plans``
takes: the set is checked as a file's plans are). The built-ins are the package's plan
files: ``default``, the draft six of every study (``fkmujoco/data/plans.toml``, what
no ``--plans`` means), and ``principled``, the six designed against the defenses'
stated weaknesses (``fkmujoco/data/plans_principled.toml``). A script adds its own::

    PLAN_SETS.register("wide", lambda: load_plans("my_plans.toml"), description="wide runs")

Where a plan set goes, a value is a registered name if it is one (case and blanks
ignored), else the path of a plan file (``./default`` for a file named like a set).
A name is recorded as given (``truth.json``'s ``plans_file``), so a study replays from
the same set. This module imports nothing heavy: help texts list the names.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fkmujoco.registry import Registry

if TYPE_CHECKING:
    from fkmujoco.game.plans import Plan


def packaged(file: str) -> Path:
    """A plan file of the package (``fkmujoco/data/``)."""
    return Path(str(resources.files("fkmujoco") / "data" / file))


PLAN_SETS: Registry[list[Plan]] = Registry("plan set")
"""Every plan set by name; what an entry builds is checked by ``load_plans``."""

_LOAD = "fkmujoco.game.plans:load_plans"
PLAN_SETS.register(
    "default", _LOAD, kwargs={"path": packaged("plans.toml")}, description="fk1-fk6, the draft set"
)
PLAN_SETS.register(
    "principled",
    _LOAD,
    kwargs={"path": packaged("plans_principled.toml")},
    description="pr1-pr6, designed against the defenses' weaknesses",
)


def is_plan_set(value: Any) -> bool:
    """Whether ``value`` names a registered plan set (rather than a file)."""
    return isinstance(value, str) and value in PLAN_SETS
