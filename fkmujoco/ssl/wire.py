"""The protobuf wire format of the messages the server sends every frame, written
directly: the robots' feedback and the vision detection packets.

The protobuf runtime costs Python a call for every field it sets (a camera's packet has
about fifty), and a frame has four camera packets and an answer per network team; the
physics of that frame takes only a few times longer. Written here, a detection is one
``struct`` call. The bytes are the runtime's, bit for bit: fields in the order of their
numbers, as Google's runtime writes them (varints, ``fixed32`` floats, ``fixed64``
doubles, length-delimited sub-messages:
https://protobuf.dev/programming-guides/encoding/). ``tests/test_ssl_wire.py`` holds
them to messages built by the runtime and reads them back with it. Everything else
(geometry, referee, errors, simulation control) is rarer and goes through the runtime
(:mod:`fkmujoco.ssl.messages`).
"""

from __future__ import annotations

import functools
import struct

VARINT, FIXED64, LENGTH, FIXED32 = 0, 1, 2, 5
"""Wire types."""


def varint(n: int) -> bytes:
    """``n`` (>= 0) as a base-128 varint."""
    if n < 0x80:
        return bytes((n,))
    if n < 0x4000:
        return bytes((n & 0x7F | 0x80, n >> 7))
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
# height = 8 (float). ``struct`` has no literal bytes: the one-byte keys between the
# floats are arguments.
TAG_Y, TAG_Z, TAG_ORIENTATION = 0x25, 0x2D, 0x2D  # fields 4 and 5, fixed32
TAG_PIXEL_X, TAG_PIXEL_Y = 0x35, 0x3D  # fields 6 and 7, fixed32
_F32 = struct.Struct("<f").pack
FRAME_TIMES = struct.Struct("<BdBd")
"""``t_capture`` and ``t_sent`` with their keys: ``pack(0x11, t_capture, 0x19, t_sent)``."""
BALL = struct.Struct("<8sfBfBfBfBf")
"""An ``SSL_DetectionBall`` entry: ``pack(ball_prefix(c), x, TAG_Y, y, TAG_Z, z,
TAG_PIXEL_X, pixel_x, TAG_PIXEL_Y, pixel_y)``."""
ROBOT = struct.Struct("<10sfBfBfBfBf5s")
"""An ``SSL_DetectionRobot`` entry: ``pack(robot_prefix(...), x, TAG_Y, y,
TAG_ORIENTATION, orientation, TAG_PIXEL_X, pixel_x, TAG_PIXEL_Y, pixel_y,
robot_suffix(height))``."""


def frame_start(frame_number: int, t_capture: float, t_sent: float) -> bytes:
    """A detection frame's first fields, the same for every camera of a frame."""
    return b"\x08" + varint(frame_number) + FRAME_TIMES.pack(0x11, t_capture, 0x19, t_sent)


def camera_field(camera_id: int) -> bytes:
    return key(4, VARINT) + varint(camera_id)


def ball_prefix(confidence: float) -> bytes:
    """``balls`` (5) and its length, ``confidence`` (1) and the key of ``x`` (3)."""
    body = 1 + 4 + 5 * 5  # confidence, then x, y, z, pixel_x, pixel_y
    return key(5, LENGTH) + varint(body) + key(1, FIXED32) + _F32(confidence) + key(3, FIXED32)


def robot_prefix(team_field: int, robot_id: int, confidence: float) -> bytes:
    """``robots_yellow`` (6) or ``robots_blue`` (7) and the entry's length,
    ``confidence`` (1), ``robot_id`` (2) and the key of ``x`` (3); ids below 128."""
    body = 5 + 2 + 5 * 5 + 5  # confidence, robot_id, the five floats, height
    return (
        key(team_field, LENGTH)
        + varint(body)
        + key(1, FIXED32)
        + _F32(confidence)
        + key(2, VARINT)
        + varint(robot_id)
        + key(3, FIXED32)
    )


def robot_suffix(height: float) -> bytes:
    return key(8, FIXED32) + _F32(height)


def wrapper_detection(frame: bytes) -> bytes:
    """``SSL_WrapperPacket`` holding the serialized ``SSL_DetectionFrame``."""
    return b"\x0a" + varint(len(frame)) + frame  # detection: field 1, length-delimited
