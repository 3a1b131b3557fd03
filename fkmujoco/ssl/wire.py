"""The protobuf wire format of the messages the server sends every frame, written
directly: the robots' feedback and the vision detection packets.

The protobuf runtime costs Python a call for every field it sets (a camera's packet has
about fifty), and a frame has four camera packets and an answer per network team; the
physics of that frame takes only a few times longer. Written here, a frame's packets
cost a few numpy calls. The bytes are the runtime's, bit for bit: fields in the order
of their numbers, as Google's runtime writes them (https://protobuf.dev/programming-
guides/encoding/: varints, ``fixed32`` floats, ``fixed64`` doubles, length-delimited
sub-messages). ``tests/test_ssl_wire.py`` holds them to messages built by the runtime
and reads them back with it. Everything else (geometry, referee, errors, simulation
control) is rarer and goes through the runtime (:mod:`fkmujoco.ssl.messages`).
"""

from __future__ import annotations

import functools

import numpy as np

VARINT, FIXED64, LENGTH, FIXED32 = 0, 1, 2, 5
"""Wire types."""


def varint(n: int) -> bytes:
    """``n`` (>= 0) as a base-128 varint."""
    out = bytearray()
    while True:
        low = n & 0x7F
        n >>= 7
        if n:
            out.append(low | 0x80)
        else:
            out.append(low)
            return bytes(out)


def key(field: int, wire_type: int) -> bytes:
    return varint(field << 3 | wire_type)


def length_delimited(field: int, payload: bytes) -> bytes:
    return key(field, LENGTH) + varint(len(payload)) + payload


# ---------------------------------------------------------------------- feedback
@functools.lru_cache(maxsize=64)
def robot_feedback(robot_id: int, contact: bool) -> bytes:
    """``RobotControlResponse.feedback`` (field 2) entry: ``RobotFeedback`` with ``id``
    (1) and ``dribbler_ball_contact`` (2), the latter always set."""
    return length_delimited(
        2, key(1, VARINT) + varint(robot_id) + key(2, VARINT) + bytes([contact])
    )


def robot_control_response(errors: list, feedback: list[tuple[int, bool]]) -> bytes:
    """A ``RobotControlResponse``: ``errors`` (field 1, ``SimulatorError`` messages,
    serialized by the runtime: rare), then ``feedback`` (id, contact) in order."""
    parts = [length_delimited(1, e.SerializeToString()) for e in errors]
    parts += [robot_feedback(rid, contact) for rid, contact in feedback]
    return b"".join(parts)


# ---------------------------------------------------------------------- detections
# SSL_WrapperPacket.detection = 1; SSL_DetectionFrame: frame_number = 1 (varint),
# t_capture = 2, t_sent = 3 (double), camera_id = 4 (varint), balls = 5,
# robots_yellow = 6, robots_blue = 7; SSL_DetectionBall: confidence = 1, x = 3, y = 4,
# z = 5, pixel_x = 6, pixel_y = 7 (float); SSL_DetectionRobot: confidence = 1,
# robot_id = 2 (varint), x = 3, y = 4, orientation = 5, pixel_x = 6, pixel_y = 7,
# height = 8 (float).
BALL_FLOATS = ("x", "y", "z", "pixel_x", "pixel_y")
BALL_FIELDS = (3, 4, 5, 6, 7)
ROBOT_FLOATS = ("x", "y", "orientation", "pixel_x", "pixel_y")
ROBOT_FIELDS = (3, 4, 5, 6, 7)


class Bytes:
    """Where each byte of a packet comes from, as indices into a frame's byte store
    (:class:`DetectionLayout`): a constant byte, a byte of one of the frame's float32
    values, or a byte of its header (frame number, times)."""

    def __init__(self, constant_base: int):
        self.base = constant_base
        self.index: list[int] = []

    def const(self, data: bytes) -> None:
        self.index += [self.base + b for b in data]

    def float32(self, first_byte: int) -> None:
        self.index += range(first_byte, first_byte + 4)

    def extend(self, other: Bytes) -> None:
        self.index += other.index


class DetectionLayout:
    """The byte map of one frame's four camera packets for one set of sightings.

    The frame's byte store is one uint8 array: the float32 values of every detection
    any camera could make (``values`` of them, 4 bytes each), the frame's header (the
    frame number as a varint, ``t_capture`` and ``t_sent`` as doubles), and the 256
    byte values, so that a constant byte ``b`` is the store's byte ``constants + b``.
    A packet is then ``store[index]``: one gather builds all four."""

    def __init__(
        self,
        store: Store,
        camera_ids: tuple[int, ...],
        seen: np.ndarray,
        ball_seen: tuple[bool, ...],
        frame_number_length: int,
        robot_ids: tuple[int, ...],
        confidence: float,
        robot_height: float,
        yellow: int,
    ):
        import struct

        f32 = struct.Struct("<f").pack
        packets, self.spans = [], []
        start = 0
        for k, cam in enumerate(camera_ids):
            det = Bytes(store.constants)
            det.const(key(1, VARINT))
            det.index += range(store.frame_number, store.frame_number + frame_number_length)
            det.const(key(2, FIXED64))
            det.index += range(store.times, store.times + 8)
            det.const(key(3, FIXED64))
            det.index += range(store.times + 8, store.times + 16)
            det.const(key(4, VARINT) + varint(cam))
            if ball_seen[k]:
                ball = Bytes(store.constants)
                ball.const(key(1, FIXED32) + f32(confidence))
                for j, field in enumerate(BALL_FIELDS):
                    ball.const(key(field, FIXED32))
                    ball.float32(store.ball_value(k, j))
                det.const(key(5, LENGTH) + varint(len(ball.index)))
                det.extend(ball)
            for i in np.flatnonzero(seen[k]):
                robot = Bytes(store.constants)
                robot.const(key(1, FIXED32) + f32(confidence))
                robot.const(key(2, VARINT) + varint(robot_ids[i]))
                for j, field in enumerate(ROBOT_FIELDS):
                    robot.const(key(field, FIXED32))
                    robot.float32(store.robot_value(k, int(i), j))
                robot.const(key(8, FIXED32) + f32(robot_height))
                team = 6 if i < yellow else 7
                det.const(key(team, LENGTH) + varint(len(robot.index)))
                det.extend(robot)
            packet = Bytes(store.constants)
            packet.const(key(1, LENGTH) + varint(len(det.index)))
            packet.extend(det)
            packets.append(packet.index)
            self.spans.append((start, start + len(packet.index)))
            start += len(packet.index)
        self.index = np.array([b for p in packets for b in p], dtype=np.intp)


class Store:
    """The offsets of a frame's byte store (see :class:`DetectionLayout`) for
    ``cameras`` cameras and ``robots`` robots: per camera the ball's five floats, then
    each robot's five."""

    def __init__(self, cameras: int, robots: int):
        self.per_camera = len(BALL_FLOATS) + robots * len(ROBOT_FLOATS)
        self.values = cameras * self.per_camera
        self.frame_number = 4 * self.values
        self.times = self.frame_number + 8  # 8-aligned for a float64 view
        self.constants = self.times + 16
        self.size = self.constants + 256

    def ball_value(self, camera: int, j: int) -> int:
        """First byte of the ball's ``j``-th float in ``camera``'s block."""
        return 4 * (camera * self.per_camera + j)

    def robot_value(self, camera: int, robot: int, j: int) -> int:
        return 4 * (camera * self.per_camera + len(BALL_FLOATS) + robot * len(ROBOT_FLOATS) + j)
