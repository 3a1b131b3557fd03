"""The goalie of every built-in defense: the blue robot closest to its goal centre,
standing on its arc between ball and goal, or on the shot line once the ball is shot
(:func:`fkmujoco.skills.defend.goalie_target_xy`)."""

from __future__ import annotations

import math

import numpy as np

from fkmujoco.constants import FieldGeometry
from fkmujoco.game.defenses.stability import sticky_choice
from fkmujoco.jit import kernel
from fkmujoco.skills import defend
from fkmujoco.skills.ball_model import BallModel


@kernel
def pick_goalie(
    xy: np.ndarray, prev_robot: np.ndarray, prev_role: np.ndarray, gx: float, hyst: float
) -> int:
    """The blue robot (6..11) closest to its goal centre (x = gx), sticky by ``hyst``
    (ROLE_HYSTERESIS)."""
    n_blue = xy.shape[0] - 6
    cost = np.empty(n_blue)
    for i in range(n_blue):
        cost[i] = math.hypot(xy[6 + i, 0] - gx, xy[6 + i, 1])
    return 6 + sticky_choice(
        cost, np.ones(n_blue, dtype=np.bool_), prev_robot - 6, prev_role, 0, hyst
    )


class GoalieTarget:
    """The goalie's target pose, remembering it while the ball rests.

    A ball at rest (the whole wait before the kick) is no shot: the goalie's target then
    depends on the ball's position alone and is computed once; :meth:`reset` forgets it
    (between episodes)."""

    __slots__ = ("field", "model", "_rest")

    def __init__(self, field: FieldGeometry, model: BallModel) -> None:
        self.field = field
        self.model = model
        self._rest: tuple | None = None  # (ball, goalie target): the ball rests

    def reset(self) -> None:
        self._rest = None

    def __call__(
        self, g: int, xy: list, vel: np.ndarray, bx: float, by: float, bvx: float, bvy: float
    ) -> defend.Pose:
        """The target of goalie ``g`` (rows ``xy`` of x, y; velocities ``vel``)."""
        if bvx == 0.0 and bvy == 0.0:
            memo = self._rest
            if memo is None or memo[0] != (bx, by):
                gt = defend.goalie_target_xy(
                    bx, by, 0.0, 0.0, xy[g][0], xy[g][1], field=self.field, model=self.model
                )
                memo = self._rest = ((bx, by), gt)
            return memo[1]
        return defend.goalie_target_xy(
            bx, by, bvx, bvy, xy[g][0], xy[g][1], float(vel[g, 0]), float(vel[g, 1]),
            self.field, 1, self.model,
        )  # fmt: skip
