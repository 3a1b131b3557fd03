"""What a defense decides each frame: one role and one target pose per blue robot.

A :class:`DefenseDecision` is the one thing every defense (built-in or a user's) hands to
the episode. It is held as rows, in role order, so that the episode copies it into its
motion plan in one compiled call; :class:`RoleAssignment` is the same decision robot by
robot, for people and for defenses written in plain Python (``DefenseDecision(
{robot: RoleAssignment(...)})``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fkmujoco.constants import N_ROBOTS, ROBOTS_PER_TEAM

GOALIE, INTERCEPTOR, BLOCKER, MARKER, IDLE = "goalie", "interceptor", "blocker", "marker", "idle"
BLUE = tuple(range(ROBOTS_PER_TEAM, N_ROBOTS))
YELLOW = tuple(range(ROBOTS_PER_TEAM))


@dataclass(slots=True)
class RoleAssignment:
    """One blue robot's job this frame. Indices are global (yellow 0..5, blue 6..11)."""

    robot: int
    role: str
    target: np.ndarray
    """(x, y, yaw) to drive to."""
    threat_rank: int | None = None
    """1 = the most threatening opponent (markers only)."""
    marked: int | None = None
    """Index of the marked yellow robot (markers only)."""
    may_touch_ball: bool = False
    """Only the interceptor and the goalie after the kick."""

    @property
    def label(self) -> str:
        return f"{MARKER}#{self.threat_rank}" if self.role == MARKER else self.role


class DefenseDecision:
    """The six roles of one frame, and the threat ranking behind the marking.

    Held as rows, one per robot in role order (goalie, interceptor, blockers, markers):
    ``robots``, ``role_codes`` (see ``ROLE_NAMES``), ``target_rows`` (n, 3) x, y, yaw,
    ``touch`` (may touch the ball), ``ranks`` and ``marks`` (markers' threat rank and
    marked yellow robot, else -1). The episode copies the rows into its motion plan in
    one compiled call; ``assignments`` (one :class:`RoleAssignment` per robot, in robot
    order, each target a view of its row) is built when first read, as are ``threats``,
    ``threat_time`` and ``threat_angle`` (from the compiled core's arrays): the episode
    reads the rows alone."""

    __slots__ = (
        "robots", "role_codes", "target_rows", "touch", "ranks", "marks", "kicker",
        "_assignments", "_threats", "_time", "_angle", "_arrays",
    )  # fmt: skip

    def __init__(
        self,
        assignments: dict[int, RoleAssignment],
        threats: list[int] | None = None,
        threat_time: dict[int, float] | None = None,
        threat_angle: dict[int, float] | None = None,
        kicker: int | None = None,
    ) -> None:
        """A decision from role assignments (the rows copy their targets)."""
        a = list(assignments.values())
        self._set(
            np.array(list(assignments), dtype=np.int64),
            np.array([ROLE_CODES[x.role] for x in a], dtype=np.int64),
            np.array([np.asarray(x.target, dtype=float)[:3] for x in a]).reshape(-1, 3),
            np.array([x.may_touch_ball for x in a], dtype=bool),
            np.array([-1 if x.threat_rank is None else x.threat_rank for x in a], np.int64),
            np.array([-1 if x.marked is None else x.marked for x in a], dtype=np.int64),
            kicker,
            None,
        )
        self._threats = [] if threats is None else threats
        self._time = {} if threat_time is None else threat_time
        self._angle = {} if threat_angle is None else threat_angle

    @classmethod
    def of_rows(
        cls,
        robots: np.ndarray,
        role_codes: np.ndarray,
        target_rows: np.ndarray,
        touch: np.ndarray,
        ranks: np.ndarray,
        marks: np.ndarray,
        kicker: int | None,
        arrays: tuple | None = None,
    ) -> DefenseDecision:
        """The decision as the built-in defenses build it; ``arrays`` (opponents,
        ranking positions, times, angles) stand in for the three threat containers."""
        d = cls.__new__(cls)
        d._set(robots, role_codes, target_rows, touch, ranks, marks, kicker, arrays)
        d._threats, d._time, d._angle = [], {}, {}
        return d

    def _set(self, robots, role_codes, target_rows, touch, ranks, marks, kicker, arrays):
        self.robots = robots
        self.role_codes = role_codes
        self.target_rows = target_rows
        self.touch = touch
        self.ranks = ranks
        self.marks = marks
        self.kicker = kicker
        self._arrays = arrays
        self._assignments: dict[int, RoleAssignment] | None = None

    @property
    def assignments(self) -> dict[int, RoleAssignment]:
        """Robot -> its role, in robot order (targets are views of ``target_rows``)."""
        if self._assignments is None:
            names, rows = ROLE_NAMES, self.target_rows
            out = {}
            for i, k in sorted(zip(self.robots.tolist(), range(len(self.robots)), strict=True)):
                rank, mark = int(self.ranks[k]), int(self.marks[k])
                out[i] = RoleAssignment(
                    i, names[int(self.role_codes[k])], rows[k],
                    threat_rank=None if rank < 0 else rank,
                    marked=None if mark < 0 else mark,
                    may_touch_ball=bool(self.touch[k]),
                )  # fmt: skip
            self._assignments = out
        return self._assignments

    def _unpack(self) -> None:
        if self._arrays is not None:
            opponents, order, times, angles = self._arrays
            self._threats = [opponents[j] for j in order.tolist()]
            self._time = dict(zip(opponents, times.tolist(), strict=True))
            self._angle = dict(zip(opponents, angles.tolist(), strict=True))
            self._arrays = None

    @property
    def threats(self) -> list[int]:
        self._unpack()
        return self._threats

    @property
    def threat_time(self) -> dict[int, float]:
        self._unpack()
        return self._time

    @property
    def threat_angle(self) -> dict[int, float]:
        self._unpack()
        return self._angle

    def labels(self) -> dict[int, str]:
        """Robot -> role label, as EpisodeTrace.roles stores them ("marker#2")."""
        return {i: a.label for i, a in self.assignments.items()}

    def with_role(self, role: str) -> list[int]:
        return sorted(i for i, a in self.assignments.items() if a.role == role)


ROLE_NAMES = (GOALIE, INTERCEPTOR, BLOCKER, MARKER, IDLE)
"""Role by code (``DefenseDecision.role_codes``, the compiled core's codes)."""
ROLE_CODES = {r: k for k, r in enumerate(ROLE_NAMES)}
TOUCH = (np.zeros(ROBOTS_PER_TEAM, dtype=bool), np.arange(ROBOTS_PER_TEAM) < 2)
"""``DefenseDecision.touch`` in role order before and after the kick: the goalie and the
interceptor (rows 0 and 1) may touch the ball once it is kicked."""
TOUCH_GOALIE_ONLY = (TOUCH[0], np.arange(ROBOTS_PER_TEAM) < 1)
"""The same for the goalie-only defense (the goalie, then five idle robots)."""
NONE_PER_ROW = np.full(ROBOTS_PER_TEAM, -1, dtype=np.int64)
"""-1 for each row: no threat rank, no marked opponent."""
for _a in (*TOUCH, *TOUCH_GOALIE_ONLY, NONE_PER_ROW):
    _a.flags.writeable = False
