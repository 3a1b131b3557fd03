"""How much open goal the goalie closes during a shot: the physics behind the defenses'
two angle thresholds (docs/reports/defense-audit.md).

An open interval of the goal seen from a shooter is only "open" if a shot through it
beats the goalie. A shot at ``SHOT_SPEED`` from ``d`` metres reaches the goalie's line
(``GOALIE_RADIUS`` in front of the goal) after the two-phase ball model's time; the
goalie reacts after the defense's mean latency and then, from rest at the robots'
acceleration, covers 0.5 a t^2 sideways. The shot is aimed at the interval's middle, so
the goalie must cover half of it (scaled to its line): the interval it closes has the
angle returned by :func:`goalie_reach_angle`.

It sets two thresholds, both grounded in that physics and not in any learner's result:

* Combined's ``PHI_MAX`` (5 deg): the reach at the plans' median receiving distance
  (1.91 m, 3.0 deg) plus two sigma of aim error; a constant of the defense.
* the second blocker: a second robot blocks from the spot x^b when the gap left by the
  goalie and the first blocker is wider than the reach at the distance of x^b
  (:func:`second_blocker_angle`), i.e. when a shot from x^b through that gap would beat
  the goalie. "One or two ..., depending on how many are needed" (the paper).
"""

from __future__ import annotations

import math

from fkmujoco.constants import CONTROL_DT, DEFENSE_LATENCY_FRAMES, FIELD_2015, FieldGeometry
from fkmujoco.game.defenses.threats import SHOT_SPEED
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel
from fkmujoco.skills.defend import GOALIE_RADIUS
from fkmujoco.skills.intercept import ROBOT_MAX_ACCEL

MEAN_LATENCY = 0.5 * sum(DEFENSE_LATENCY_FRAMES) * CONTROL_DT
"""s: the defense's mean latency (2.5 frames), after which the goalie starts to move."""


def goalie_reach_angle(
    d: float,
    shot_speed: float = SHOT_SPEED,
    latency: float = MEAN_LATENCY,
    accel: float = ROBOT_MAX_ACCEL,
    goalie_radius: float = GOALIE_RADIUS,
    model: BallModel = DEFAULT_BALL_MODEL,
) -> float:
    """Open angle (rad) the goalie closes during a ``shot_speed`` shot from ``d`` metres
    from the goal centre (see the module docstring); 0 for a shooter at the goalie's line."""
    if not math.isfinite(d) or d <= goalie_radius:
        return 0.0
    t = model.time_to_distance(d - goalie_radius, shot_speed)
    travel = 0.5 * accel * max(t - latency, 0.0) ** 2
    return 2.0 * travel / (d - goalie_radius)


def second_blocker_angle(
    spot_x: float,
    spot_y: float,
    field: FieldGeometry = FIELD_2015,
    model: BallModel = DEFAULT_BALL_MODEL,
) -> float:
    """The gap (rad) from the free-kick spot above which a second blocker is needed: the
    goalie's reach for a shot from the spot at the goal we defend (x = +length/2)."""
    d = math.hypot(field.half_length - spot_x, spot_y)
    return goalie_reach_angle(d, model=model)
