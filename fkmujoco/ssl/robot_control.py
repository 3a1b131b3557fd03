"""``RobotControl`` packets as plain numbers: by the protobuf runtime, and at C speed for
byte layouts seen before.

A team's AI sends the same packet every frame with other numbers in it: the same
robots, the same move form, the same optional fields, so the same bytes except the
floats. Reading it through the runtime costs a Python call per field (a dozen per
robot). Here the runtime reads a packet once; if its bytes are in the plain form every
protobuf encoder writes (known fields in order, each once, one-byte ids and lengths),
its layout is kept: a regular expression of its constant bytes and a ``struct`` format
of its floats. A later packet that the expression matches whole has the same fields
and ids and differs only in the floats, which one ``struct`` call reads. Anything else
(a new layout, garbage, a missing required field, unknown fields) goes through the
runtime, whose verdict stands. A layout is kept only if it reads its first packet as
the runtime did.
"""

from __future__ import annotations

import re
import struct
from typing import NamedTuple

from fkmujoco.ssl import messages

MOVE_FORMS = {1: "wheel_velocity", 2: "local_velocity", 3: "global_velocity"}
MOVE_FIELDS = {  # each form's required floats, in field order
    "wheel_velocity": ("front_right", "back_right", "back_left", "front_left"),
    "local_velocity": ("forward", "left", "angular"),
    "global_velocity": ("x", "y", "angular"),
}
SCALARS = {3: "kick_speed", 4: "kick_angle", 5: "dribbler_speed"}
"""RobotCommand's optional floats (unset reads 0: the proto's defaults)."""
MAX_LAYOUTS = 64
LEARN_EVERY = 64
"""Packets between two layouts learnt at most: learning one costs about a hundred reads
through the runtime, so a team whose packets never repeat a layout pays at most a
few microseconds a packet for the attempts."""


class Command(NamedTuple):
    """One ``RobotCommand`` as numbers (m/s, rad/s, degrees, rpm)."""

    id: int
    has_move: bool
    """``move_command`` is set (with or without a form)."""
    form: str | None
    values: tuple[float, ...]
    kick_speed: float
    kick_angle: float
    dribbler_speed: float


def from_message(c) -> Command:
    """A runtime ``RobotCommand`` as numbers."""
    move = c.move_command
    form = move.WhichOneof("command")
    values: tuple[float, ...] = ()
    has_move = True
    if form is not None:
        v = getattr(move, form)
        values = tuple(getattr(v, name) for name in MOVE_FIELDS[form])
    else:
        has_move = c.HasField("move_command")
    return Command(c.id, has_move, form, values, c.kick_speed, c.kick_angle, c.dribbler_speed)


_new = tuple.__new__  # a Command without NamedTuple's Python-level __new__


class _Layout(NamedTuple):
    pattern: re.Pattern
    unpack: object  # struct.Struct.unpack
    commands: tuple
    """Per command: id, has_move, form, the move's floats (first, end), the slots of
    kick_speed, kick_angle, dribbler_speed (-1: unset)."""

    def read(self, data: bytes) -> list[Command] | None:
        if self.pattern.fullmatch(data) is None:
            return None
        f = self.unpack(data) + (0.0,)  # slot -1: an unset optional float
        return [
            _new(Command, (rid, has_move, form, f[s:e], f[k], f[a], f[r]))
            for rid, has_move, form, s, e, k, a, r in self.commands
        ]


def _learn(data: bytes) -> _Layout | None:
    """The layout of ``data`` if it is in the plain form (else None)."""
    pattern, fmt, commands = [], ["<"], []
    n_floats = 0
    pos = 0

    def const(b: bytes) -> None:
        pattern.append(re.escape(b))
        fmt.append(f"{len(b)}x")

    def float32() -> int:
        nonlocal n_floats
        pattern.append(b".{4}")
        fmt.append("f")
        n_floats += 1
        return n_floats - 1

    def byte(at: int) -> int:
        if at >= len(data):
            raise ValueError
        return data[at]

    try:
        while pos < len(data):
            if byte(pos) != 0x0A:  # robot_commands, length-delimited
                return None
            size = byte(pos + 1)
            if size >= 0x80:
                return None
            end = pos + 2 + size
            if end > len(data):
                return None
            const(data[pos : pos + 2])
            pos += 2
            if byte(pos) != 0x08 or byte(pos + 1) >= 0x80:  # id, a one-byte varint
                return None
            rid = data[pos + 1]
            const(data[pos : pos + 2])
            pos += 2
            has_move, form, move = False, None, (0, 0)
            scalars = {3: -1, 4: -1, 5: -1}
            last = 1
            while pos < end:
                tag = byte(pos)
                field, wire = tag >> 3, tag & 7
                if field <= last:  # out of order or repeated
                    return None
                last = field
                if field == 2 and wire == 2:
                    msize = byte(pos + 1)
                    if msize >= 0x80:
                        return None
                    const(data[pos : pos + 2])
                    pos += 2
                    has_move = True
                    if msize:
                        ftag, fsize = byte(pos), byte(pos + 1)
                        form = MOVE_FORMS.get(ftag >> 3) if ftag & 7 == 2 else None
                        n = len(MOVE_FIELDS[form]) if form else 0
                        if form is None or fsize != 5 * n or msize != 2 + fsize:
                            return None
                        const(data[pos : pos + 2])
                        pos += 2
                        slots = []
                        for j in range(n):
                            if byte(pos) != ((j + 1) << 3 | 5):
                                return None
                            const(data[pos : pos + 1])
                            slots.append(float32())
                            pos += 5
                        move = (slots[0], slots[-1] + 1) if slots else (0, 0)
                elif field in SCALARS and wire == 5:
                    const(data[pos : pos + 1])
                    scalars[field] = float32()
                    pos += 5
                else:
                    return None
            if pos != end:
                return None
            commands.append((rid, has_move, form, *move, scalars[3], scalars[4], scalars[5]))
    except ValueError:
        return None
    if pos != len(data):
        return None
    unpack = struct.Struct("".join(fmt)).unpack
    return _Layout(re.compile(b"".join(pattern), re.DOTALL), unpack, tuple(commands))


class RobotControlReader:
    """Reads ``RobotControl`` packets (see the module docstring); one per team port."""

    def __init__(self):
        self._layouts: dict[int, list[_Layout]] = {}  # by packet length
        self._credit = LEARN_EVERY  # packets since the last layout learnt (capped)
        self.fast = 0
        """Packets read through a kept layout (the rest: through the runtime)."""
        self.learnt = 0

    def read(self, data: bytes) -> list[Command]:
        """The packet's commands; :class:`messages.DecodeError` if the runtime finds it
        unreadable (corrupt, truncated, a required field missing)."""
        if self._credit < LEARN_EVERY:
            self._credit += 1
        for layout in self._layouts.get(len(data), ()):
            commands = layout.read(data)
            if commands is not None:
                self.fast += 1
                return commands
        control = messages.parse(messages.RobotControl, data)
        commands = [from_message(c) for c in control.robot_commands]
        if self._credit < LEARN_EVERY:
            return commands
        self._credit = 0
        self.learnt += 1
        layout = _learn(data)
        if layout is not None and layout.read(data) == commands:
            kept = self._layouts.setdefault(len(data), [])
            if sum(len(v) for v in self._layouts.values()) >= MAX_LAYOUTS:
                self._layouts = {len(data): kept}
                kept.clear()
            kept.insert(0, layout)
        return commands
