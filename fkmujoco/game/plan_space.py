"""A plan as 16 numbers, and the space a plan search moves in.

A Two-Step Free Kick Plan is four receivers' setup and target points
(:mod:`fkmujoco.game.plans`): 16 numbers, in the order of :data:`PARAM_NAMES`
(receiver 1's setup x, y, target x, y, then receiver 2's, ...), for a ball with
y >= 0 (mirrored for y < 0, as every plan is).

:class:`PlanSpace` is the box a search samples: every number within ``reach``
metres of a base plan's (the box's centre is the base plan, so a sampler that
starts at the centre of its box, as Optuna's CMA-ES does, starts from it). A
sample becomes a plan by two explicit rules, the plan rules of
docs/free-kick-plans.md:

1. **Projection** (every sample): each point is clipped into the field (the
   whole robot inside the lines), pushed straight out of both defense areas
   to :data:`~fkmujoco.game.plans.DEFENSE_AREA_CLEARANCE`, and rounded to the
   millimetre. It is the repair
   :meth:`~fkmujoco.game.plans.Plan.for_ball` applies to every plan at every kick
   anyway (a point already projected is left where it is), so projecting adds no
   rule the game does not have; it only makes the plan that is stored the plan
   that is played. A point has one nearest legal place, so the projection is
   well defined.
2. **Rejection** (what projection cannot repair): targets closer than
   :data:`TARGET_SEPARATION` to each other, or setups closer than
   :data:`SETUP_SEPARATION`. Which receiver should move, and where, has no single
   answer, so such a sample is not a plan: :meth:`PlanSpace.propose` names the
   broken rule and the search draws again, at no kick's cost.

Pure geometry: no physics, no optimiser (the search is
:mod:`fkmujoco.experiments.design`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from fkmujoco.constants import FIELD_2015, ROBOT, FieldGeometry
from fkmujoco.errors import UserError
from fkmujoco.game.plans import (
    DEFENSE_AREA_CLEARANCE,
    FIELD_MARGIN,
    RECEIVERS,
    Plan,
    push_out_of_defense_area,
)
from fkmujoco.geometry import distance_to_defense_area

TARGET_SEPARATION = 0.7
"""m between any two targets of a plan (docs/free-kick-plans.md: "targets of one plan
are at least 0.7 m apart"): two receivers running to one place are one option, not two."""
SETUP_SEPARATION = 2 * ROBOT.radius + 0.02
"""m between any two setup points: two receivers placed on each other would touch
before the kick (two robot radii, plus the 2 cm of tracking error the defense-area
clearance allows too)."""
PARAM_NAMES: tuple[str, ...] = tuple(
    f"r{k + 1}_{what}_{axis}"
    for k in range(RECEIVERS)
    for what in ("setup", "target")
    for axis in ("x", "y")
)
"""The 16 numbers of a plan, in order: r1_setup_x, r1_setup_y, r1_target_x, ..."""
POINT_RESOLUTION = 1e-3
"""m: a search's plan points are rounded to the millimetre (no robot is placed finer), so
that the plans file written from them holds exactly the plan that was played; a point
rounded to within this of the clearance is legal (the game pushes it the rest of the way,
as it does for every plan)."""
MAX_REACH = 2 * FIELD_2015.half_length
"""m: a reach beyond the field's length moves nothing more (points are projected in)."""


def plan_vector(plan: Plan) -> np.ndarray:
    """The plan's 16 numbers, in the order of :data:`PARAM_NAMES`."""
    s = np.asarray(plan.setups, dtype=float)
    t = np.asarray(plan.targets, dtype=float)
    return np.concatenate([np.r_[s[k], t[k]] for k in range(RECEIVERS)])


def plan_from_vector(
    values: Sequence[float] | np.ndarray, plan_id: str, name: str = "", description: str = ""
) -> Plan:
    """The plan of 16 numbers (order of :data:`PARAM_NAMES`), as they are (no rule applied)."""
    v = np.asarray(values, dtype=float).reshape(-1)
    if v.shape != (4 * RECEIVERS,) or not np.all(np.isfinite(v)):
        raise UserError(f"a plan is {4 * RECEIVERS} finite numbers, got {list(values)!r}")
    pts = v.reshape(RECEIVERS, 4)
    return Plan(plan_id, name or plan_id, description, pts[:, 0:2].copy(), pts[:, 2:4].copy())


def legal_point(p: Sequence[float] | np.ndarray, field: FieldGeometry = FIELD_2015) -> np.ndarray:
    """``p`` clipped into the field (the robot inside the lines) and pushed out of both
    defense areas to the clearance: the nearest point the game leaves where it is."""
    q = np.asarray(p, dtype=float).copy()
    hx, hy = field.half_length - FIELD_MARGIN, field.half_width - FIELD_MARGIN
    for _ in range(4):
        q = np.array([np.clip(q[0], -hx, hx), np.clip(q[1], -hy, hy)])
        for side in (1, -1):
            q = push_out_of_defense_area(q, field, side)
        if point_problem(q, field) is None:
            break
    return q


def point_problem(p: np.ndarray, field: FieldGeometry = FIELD_2015) -> str | None:
    """Why a point is not where a receiver may be placed, or None."""
    hx, hy = field.half_length - FIELD_MARGIN, field.half_width - FIELD_MARGIN
    if abs(p[0]) > hx + 1e-9 or abs(p[1]) > hy + 1e-9:
        return f"({p[0]:.2f}, {p[1]:.2f}) is not inside the field (|x| <= {hx:g}, |y| <= {hy:g})"
    for side, which in ((1, "opponent"), (-1, "own")):
        d = distance_to_defense_area(p, field, side)
        if d < DEFENSE_AREA_CLEARANCE - POINT_RESOLUTION:
            return (
                f"({p[0]:.2f}, {p[1]:.2f}) is {d:.2f} m from the {which} defense area "
                f"(at least {DEFENSE_AREA_CLEARANCE:.2f} m)"
            )
    return None


def _closest_pair(points: np.ndarray) -> tuple[float, int, int]:
    best = (math.inf, -1, -1)
    for i in range(len(points)):
        for j in range(i + 1, len(points)):
            d = float(np.hypot(*(points[i] - points[j])))
            if d < best[0]:
                best = (d, i, j)
    return best


def plan_problem(plan: Plan, field: FieldGeometry = FIELD_2015) -> str | None:
    """The first plan rule ``plan`` breaks (as a search's plan must keep them), or None."""
    for k in range(RECEIVERS):
        for what, pts in (("setup", plan.setups), ("target", plan.targets)):
            why = point_problem(np.asarray(pts[k], dtype=float), field)
            if why:
                return f"receiver {k + 1} {what} {why}"
    for what, pts, least in (
        ("targets", plan.targets, TARGET_SEPARATION),
        ("setups", plan.setups, SETUP_SEPARATION),
    ):
        d, i, j = _closest_pair(np.asarray(pts, dtype=float))
        if d < least - 1e-9:
            return (
                f"{what} of receivers {i + 1} and {j + 1} are {d:.2f} m apart "
                f"(at least {least:.2f})"
            )
    return None


def _mm(p: np.ndarray) -> np.ndarray:
    """To the millimetre, as the nearest double to a 3-decimal number (written shortest)."""
    return np.rint(np.asarray(p, dtype=float) * 1000.0) / 1000.0


@dataclass(frozen=True)
class PlanSpace:
    """Every plan number within ``reach`` m of ``base``'s, projected and checked."""

    base: Plan
    reach: float
    field: FieldGeometry = FIELD_2015

    def __post_init__(self) -> None:
        r = self.reach
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not math.isfinite(r):
            raise UserError(f"--reach {r!r} is not a finite number")
        if not 0 < r <= MAX_REACH:
            raise UserError(f"--reach {r!r} must be in (0, {MAX_REACH:g}] m")

    @property
    def centre(self) -> np.ndarray:
        return plan_vector(self.base)

    def bounds(self) -> dict[str, tuple[float, float]]:
        """Each parameter's (low, high): the base plan's number -+ reach."""
        return {
            n: (float(c - self.reach), float(c + self.reach))
            for n, c in zip(PARAM_NAMES, self.centre, strict=True)
        }

    def contains(self, values: Sequence[float] | np.ndarray) -> bool:
        v = np.asarray(values, dtype=float)
        return bool(np.all(np.abs(v - self.centre) <= self.reach + 1e-9))

    def propose(
        self,
        values: Mapping[str, float] | Sequence[float] | np.ndarray,
        plan_id: str,
        name: str = "",
    ) -> tuple[Plan, str | None]:
        """The plan a sample stands for (each point projected) and the rule it breaks, or
        None: the search plays it only if None."""
        if isinstance(values, Mapping):
            missing = [n for n in PARAM_NAMES if n not in values]
            if missing:
                raise UserError(f"plan parameters missing: {', '.join(missing)}")
            v = np.array([float(values[n]) for n in PARAM_NAMES])
        else:
            v = np.asarray(values, dtype=float)
        raw = plan_from_vector(v, plan_id, name)
        setups = np.array([_mm(legal_point(p, self.field)) for p in raw.setups])
        targets = np.array([_mm(legal_point(p, self.field)) for p in raw.targets])
        plan = Plan(plan_id, raw.name, self.base.description, setups, targets)
        return plan, plan_problem(plan, self.field)

    def rule(self, values: Mapping[str, float]) -> str | None:
        """The plan rule a sample (parameter name -> value) breaks, or None: what a
        sampler asks before it offers the sample (a sample without every parameter is
        not judged here)."""
        if any(n not in values for n in PARAM_NAMES):
            return None
        return self.propose(values, "sample")[1]

    def check(self, samples: int = 2000, seed: int = 0) -> None:
        """A UserError if no sample of the space is a plan: the centre, then ``samples``
        uniform draws (a space whose centre breaks a rule may still hold plans)."""
        _, why = self.propose(self.centre, "centre")
        if why is None:
            return
        rng = np.random.default_rng(seed)
        lo, hi = self.centre - self.reach, self.centre + self.reach
        for _ in range(samples):
            if self.propose(rng.uniform(lo, hi), "sample")[1] is None:
                return
        raise UserError(
            f"the search space (every point within {self.reach:g} m of plan "
            f"{self.base.id!r}) admits no legal plan in {samples} draws: at its centre {why}"
        )
