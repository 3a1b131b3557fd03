"""The game controller's ``Referee`` messages, as fkmujoco's free kicks give them.

The states a free kick needs, in the order the server issues them:

* ``HALT`` before the first free kick and after the last;
* ``STOP`` while the teams take their places (``designated_position``: the free-kick
  spot; ``next_command``: the free kick), and after the free kick is over, with the
  outcome in ``status_message`` and a goal in the attacking team's ``score``;
* ``DIRECT_FREE_YELLOW`` (or ``INDIRECT_FREE_YELLOW``) when the kick may be taken, with
  ``current_action_time_remaining`` counting down the 10 s to take it;
* ``FORCE_START`` in free play (no free kicks: the world is the clients').

The rule monitor (:class:`fkmujoco.game.rules.RuleMonitor`) decides when a free kick is
over and why. Timestamps are simulation time in microseconds, like the vision
packets' seconds. The messages go out on every change and ten times a second.
"""

from __future__ import annotations

import uuid

from fkmujoco.constants import CONTROL_HZ
from fkmujoco.ssl import messages

SEND_EVERY = CONTROL_HZ // 10
"""Frames between referee packets when nothing changes (10 Hz, as the game controller)."""
US = 1_000_000


class RefereeState:
    """The referee's current command and team information; :meth:`packet` serializes it."""

    def __init__(self, yellow_name: str, blue_name: str, goalkeepers=(0, 0)):
        R = messages.Referee
        self.command = R.HALT
        self.counter = 0
        self.command_time = 0.0
        self.designated: tuple[float, float] | None = None
        self.next_command: int | None = None
        self.status = ""
        self.deadline: float | None = None
        self.names = {"yellow": yellow_name, "blue": blue_name}
        self.score = {"yellow": 0, "blue": 0}
        self.goalkeepers = {"yellow": goalkeepers[0], "blue": goalkeepers[1]}
        self.source = str(uuid.UUID(int=0x55C))
        """A fixed id: a deterministic server sends the same bytes for the same seed."""
        self._last_sent = -(10**9)
        self._changed = True
        self._message = None
        self._message_state: tuple | None = None

    def issue(
        self,
        command: int,
        now: float,
        designated: tuple[float, float] | None = None,
        next_command: int | None = None,
        status: str = "",
        deadline: float | None = None,
    ) -> None:
        """A new command at simulation time ``now`` (s); ``designated`` in metres,
        ``deadline`` the simulation time by which the action must be taken."""
        self.command = command
        self.counter += 1
        self.command_time = now
        self.designated = designated
        self.next_command = next_command
        self.status = status
        self.deadline = deadline
        self._changed = True

    def due(self, frame: int) -> bool:
        """Whether a packet goes out at ``frame``: on a change, else every SEND_EVERY."""
        return self._changed or frame - self._last_sent >= SEND_EVERY

    def packet(self, now: float, frame: int) -> bytes:
        """The serialized ``Referee`` message at simulation time ``now`` (s). The message
        is built once per command and score; each packet sets only its times."""
        state = (self.counter, self.score["yellow"], self.score["blue"])
        if self._message is None or self._message_state != state:
            self._message, self._message_state = self._build(), state
        msg = self._message
        msg.packet_timestamp = round(now * US)
        if self.deadline is not None:
            msg.current_action_time_remaining = round((self.deadline - now) * US)
        self._last_sent = frame
        self._changed = False
        return msg.SerializeToString()

    def _build(self):
        R = messages.Referee
        msg = R(
            source_identifier=self.source,
            stage=R.NORMAL_FIRST_HALF,
            command=self.command,
            command_counter=self.counter,
            command_timestamp=round(self.command_time * US),
            blue_team_on_positive_half=True,
            match_type=messages.enum_value("MatchType", "FRIENDLY"),
        )
        for team in ("yellow", "blue"):
            info = getattr(msg, team)
            info.name = self.names[team]
            info.score = self.score[team]
            info.red_cards = 0
            info.yellow_cards = 0
            info.timeouts = 4
            info.timeout_time = 300 * US
            info.goalkeeper = self.goalkeepers[team]
            info.max_allowed_bots = 6
        if self.designated is not None:
            msg.designated_position.x = self.designated[0] * 1000.0
            msg.designated_position.y = self.designated[1] * 1000.0
        if self.next_command is not None:
            msg.next_command = self.next_command
        if self.status:
            msg.status_message = self.status
        return msg
