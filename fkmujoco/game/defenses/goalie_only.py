"""The goalie-only defense ("none"): a goalie, and five robots standing in a far formation.

The baseline that tells how much of a plan's success is the defense's doing: the goalie
is the built-ins' own (:mod:`fkmujoco.game.defenses.goalie`), the others wait out of play
(:func:`fkmujoco.skills.defend.formation_target`).
"""

from __future__ import annotations

import numpy as np

from fkmujoco.game.defenses import stability
from fkmujoco.game.defenses.base import DefenseBase
from fkmujoco.game.defenses.decision import (
    BLUE,
    GOALIE,
    IDLE,
    NONE_PER_ROW,
    ROLE_CODES,
    TOUCH_GOALIE_ONLY,
    DefenseDecision,
)
from fkmujoco.game.defenses.goalie import pick_goalie
from fkmujoco.skills import defend
from fkmujoco.state import Snapshot


class GoalieOnlyDefense(DefenseBase):
    """Only the goalie defends; the other five stand in a far formation (idle)."""

    def __init__(self, name: str = "none", **settings) -> None:
        super().__init__(name, **settings)

    def decide(self, snapshot: Snapshot, kicked: bool) -> DefenseDecision:
        """The goalie's target, and the formation of the five others."""
        f, side = self.field, 1
        pose, vel, xy, bx, by, bvx, bvy = self._observe(snapshot, kicked)
        prev_robot, prev_role, _ = self._prev
        g = pick_goalie(
            np.ascontiguousarray(pose), prev_robot, prev_role, self._goal_x,
            stability.ROLE_HYSTERESIS,
        )  # fmt: skip
        robots = np.array([g, *(i for i in BLUE if i != g)], dtype=np.int64)
        rows = np.empty((len(BLUE), 3))
        rows[0] = self._goalie(g, xy, vel, bx, by, bvx, bvy)
        ball = np.array([bx, by])
        for k in range(1, len(BLUE)):
            rows[k] = defend.formation_target(k - 1, ball, f, side)
        codes = np.full(len(BLUE), ROLE_CODES[IDLE], dtype=np.int64)
        codes[0] = ROLE_CODES[GOALIE]
        self._prev = (robots, codes, NONE_PER_ROW)  # as the role core's memory
        return DefenseDecision.of_rows(
            robots,
            codes,
            rows,
            TOUCH_GOALIE_ONLY[1 if kicked else 0],
            NONE_PER_ROW,
            NONE_PER_ROW,
            self._kicker,
        )
