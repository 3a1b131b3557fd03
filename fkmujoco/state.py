"""The data that crosses layer boundaries: a world snapshot, robot commands, an
episode trace. Plain numpy, no MuJoCo, so that skills, defenses, rules,
recording and tests can be written and checked without a simulator.

Robot index order everywhere: yellow 0..5 (the kicking team, attacking +x),
then blue 0..5 (the defense). Poses are (x, y, yaw) in the field frame.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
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


Frame = tuple[float, np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""One 60 Hz frame as a trace keeps it: (t, robot_pose (12, 3), robot_vel (12, 3),
ball_pos (3,), ball_vel (3,)), e.g. ``(s.t, s.robot_pose, s.robot_vel, s.ball_pos,
s.ball_vel)`` of a :class:`Snapshot` ``s``."""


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

    @classmethod
    def build(
        cls,
        t: np.ndarray,
        robot_pose: np.ndarray,
        robot_vel: np.ndarray,
        ball_pos: np.ndarray,
        ball_vel: np.ndarray,
        *,
        roles: Sequence[dict[int, str]] = (),
        events: Iterable[Event] = (),
        info: dict | None = None,
        plan_points: dict[int, dict[str, tuple[float, float]]] | None = None,
    ) -> EpisodeTrace:
        """The one way a trace is assembled, whoever played the episode (the game, the
        Gymnasium environment, a synthetic recording): the state arrays as they are,
        checked to be T frames of the 12 robots and the ball, the roles one dict per frame
        (or none), the events in time order (a stable sort: events of one instant keep
        the order they happened in)."""
        n = len(t)
        for name, a, shape in (
            ("robot_pose", robot_pose, (n, N_ROBOTS, 3)),
            ("robot_vel", robot_vel, (n, N_ROBOTS, 3)),
            ("ball_pos", ball_pos, (n, 3)),
            ("ball_vel", ball_vel, (n, 3)),
        ):
            if np.shape(a) != shape:
                raise ValueError(f"trace {name} has shape {np.shape(a)}, expected {shape}")
        if roles and len(roles) != n:
            raise ValueError(f"trace has {len(roles)} role frames for {n} frames")
        return cls(
            t=t,
            robot_pose=robot_pose,
            robot_vel=robot_vel,
            ball_pos=ball_pos,
            ball_vel=ball_vel,
            roles=list(roles),
            events=sorted(events, key=lambda e: e.t),
            info={} if info is None else info,
            plan_points={} if plan_points is None else plan_points,
        )

    @classmethod
    def from_frames(cls, frames: Sequence[Frame], **parts) -> EpisodeTrace:
        """:meth:`build` from the episode's :data:`Frame` tuples, stacked in frame order;
        ``parts`` are :meth:`build`'s keywords."""
        if not frames:
            raise ValueError("a trace needs at least one frame")
        t, pose, vel, bpos, bvel = (np.array(x) for x in zip(*frames, strict=True))
        return cls.build(t, pose, vel, bpos, bvel, **parts)
