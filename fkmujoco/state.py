"""The data that crosses layer boundaries: a world snapshot, robot commands, an
episode trace. Plain numpy, no MuJoCo, so that skills, defenses, rules,
recording and tests can be written and checked without a simulator.

Robot index order everywhere: yellow 0..5 (the kicking team, attacking +x),
then blue 0..5 (the defense). Poses are (x, y, yaw) in the field frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fkmujoco.constants import N_ROBOTS


@dataclass
class Snapshot:
    """What every controller sees at one 60 Hz frame (perfect or noisy vision).

    ``robot_pose`` (12, 3) x, y, yaw; ``robot_vel`` (12, 3) world-frame
    vx, vy, yaw rate; ``ball_pos`` (3,), ``ball_vel`` (3,).
    ``kicker_ready`` (12,) whether each kicker has recharged.
    ``ball_contact`` (12,) whether each robot touches the ball this frame.
    """

    t: float
    robot_pose: np.ndarray
    robot_vel: np.ndarray
    ball_pos: np.ndarray
    ball_vel: np.ndarray
    kicker_ready: np.ndarray = field(default_factory=lambda: np.ones(N_ROBOTS, dtype=bool))
    ball_contact: np.ndarray = field(default_factory=lambda: np.zeros(N_ROBOTS, dtype=bool))

    @property
    def ball_xy(self) -> np.ndarray:
        return self.ball_pos[:2]


@dataclass
class Commands:
    """Commands for all 12 robots for one control frame.

    ``body_vel`` (12, 3): forward, left (m/s) and yaw rate (rad/s) in each
    robot's own frame, what an SSL radio packet carries. ``kick_speed``
    (12,): requested ball speed (m/s), 0 for no kick; the kicker fires only
    when the ball is in the mouth and the capacitor is charged.
    ``dribble`` (12,): dribbler roller on.
    """

    body_vel: np.ndarray = field(default_factory=lambda: np.zeros((N_ROBOTS, 3)))
    kick_speed: np.ndarray = field(default_factory=lambda: np.zeros(N_ROBOTS))
    dribble: np.ndarray = field(default_factory=lambda: np.zeros(N_ROBOTS, dtype=bool))


@dataclass
class Event:
    """Something that happened in an episode, for the log and the recording."""

    t: float
    kind: str
    """setup_reached, kick, pass, receive, shot, goal, save, intercepted, out,
    timeout, violation, ..."""
    text: str
    robot: int | None = None


@dataclass
class EpisodeTrace:
    """An episode frame by frame at 60 Hz, as the recorder and tests read it.

    ``t`` (T,), ``robot_pose`` (T, 12, 3), ``robot_vel`` (T, 12, 3),
    ``ball_pos`` (T, 3), ``ball_vel`` (T, 3); ``roles`` per frame maps a
    robot index to a role label ("goalie", "interceptor", "blocker",
    "marker#2", "kicker", "receiver", ...); ``events`` in time order;
    ``info`` is the episode's JSON result (plan, defense, ball, reward, ...);
    ``plan_points`` holds the setup and target points actually used
    (receiver index -> {"setup": (x, y), "target": (x, y)}).
    """

    t: np.ndarray
    robot_pose: np.ndarray
    robot_vel: np.ndarray
    ball_pos: np.ndarray
    ball_vel: np.ndarray
    roles: list[dict[int, str]] = field(default_factory=list)
    events: list[Event] = field(default_factory=list)
    info: dict = field(default_factory=dict)
    plan_points: dict[int, dict[str, tuple[float, float]]] = field(default_factory=dict)
