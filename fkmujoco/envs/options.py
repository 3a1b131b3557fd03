"""What both Gymnasium environments take as configuration, checked in one place.

Every bad value is refused with a :class:`~fkmujoco.errors.UserError` that names it
(``gymnasium.make`` passes it through), never a traceback from deep in the game.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from fkmujoco.constants import FIELD_2015
from fkmujoco.errors import UserError
from fkmujoco.experiments.truth import TruthConfig
from fkmujoco.game.defenses import DEFENSES
from fkmujoco.game.plans import Plan, get_plan, load_plans
from fkmujoco.geometry import free_kick_spot_problem

_STUDY = TruthConfig(defense="none")
QUADRANT_X: tuple[float, float] = _STUDY.x_range
"""m: the free kicks' x range, the truth study's forward-left quadrant."""
QUADRANT_Y: tuple[float, float] = _STUDY.y_range
"""m: the free kicks' y range (the paper kicks from the left half; the right mirrors it)."""
SPOT_DRAWS = 10_000
"""Rejection-sampling attempts for a legal spot before the range is refused."""


def check_defense(defense: object) -> str:
    """The defense's name, or a UserError naming the bad one."""
    if not isinstance(defense, str) or defense not in DEFENSES:
        raise UserError(f"unknown defense {defense!r} (choose from {', '.join(DEFENSES)})")
    return defense


def resolve_plans(plans: object) -> list[Plan]:
    """``plans=``: None (the package's plans), a plans TOML file, or a sequence of plan
    ids of the package's plans or of :class:`Plan` objects."""
    if plans is None:
        return load_plans()
    if isinstance(plans, str | Path):
        return load_plans(plans)
    if isinstance(plans, Sequence) and plans:
        if all(isinstance(p, Plan) for p in plans):
            chosen = list(plans)
        elif all(isinstance(p, str) for p in plans):
            known = load_plans()
            chosen = [get_plan(known, p) for p in plans]
        else:
            raise UserError(f"plans {plans!r} must be plan ids or Plan objects, not a mix")
        ids = [p.id for p in chosen]
        if len(set(ids)) != len(ids):
            raise UserError(f"plans {ids!r} name a plan twice")
        return chosen
    raise UserError(f"plans {plans!r} must be None, a plans TOML file or a list of plans")


def check_range(name: str, value: object) -> tuple[float, float]:
    """A (low, high) pair of finite numbers with low < high."""
    try:
        lo, hi = (float(v) for v in value)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise UserError(f"{name} {value!r} is not two numbers (low, high)") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise UserError(f"{name} {value!r} must be two finite numbers, low < high")
    return lo, hi


def check_reset_options(env: str, options: object) -> None:
    """``reset(options=...)``: neither environment takes any (its defense, plans, spots
    and ball are fixed at ``gymnasium.make``); a value given is refused, naming it,
    rather than silently ignored while ``make`` refuses the same value."""
    if options is None:
        return
    if not isinstance(options, Mapping):
        raise UserError(f"{env}.reset: options {options!r} must be a dict or None")
    for key, value in options.items():
        raise UserError(
            f"{env}.reset: unknown option {key!r} = {value!r} (reset takes none: give the "
            "configuration to gymnasium.make)"
        )


def check_count(name: str, value: object) -> int:
    """A whole number >= 1 (bool refused: True is not a count)."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise UserError(f"{name} {value!r} must be a whole number >= 1")
    return int(value)


class QuadrantSpots:
    """Free-kick spots drawn uniformly from the legal part of a box (default the study's
    quadrant), by the generator the caller hands over (the environment's own)."""

    def __init__(
        self, x_range: object = QUADRANT_X, y_range: object = QUADRANT_Y, field=FIELD_2015
    ) -> None:
        self.x_range = check_range("x_range", x_range)
        self.y_range = check_range("y_range", y_range)
        self.field = field
        self.low = np.array([self.x_range[0], self.y_range[0]])
        self.high = np.array([self.x_range[1], self.y_range[1]])
        corners = [(x, y) for x in self.x_range for y in self.y_range]
        centre = (self.low + self.high) / 2
        if all(free_kick_spot_problem(p, field) for p in [*corners, centre]):
            # a box whose corners and centre are all illegal is almost surely all illegal:
            # say so now rather than after SPOT_DRAWS draws at the first reset
            raise UserError(
                f"x_range {self.x_range} x y_range {self.y_range} holds no legal free-kick spot"
            )

    def __call__(self, rng: np.random.Generator) -> np.ndarray:
        for _ in range(SPOT_DRAWS):
            s = self.low + (self.high - self.low) * rng.random(2)
            if free_kick_spot_problem(s, self.field) is None:
                return s
        raise UserError(f"x_range {self.x_range} x y_range {self.y_range}: no legal spot drawn")
