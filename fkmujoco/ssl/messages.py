"""The league's messages as protobuf classes, from fkmujoco's own ``.proto`` files.

The SSL protocols declare no ``package``: their messages are called ``RobotCommand``,
``SSL_WrapperPacket``, ``Referee`` at the top level. Two generated copies of them in one
process collide in protobuf's default pool ("duplicate symbol"), and a team's own AI
usually loads its own copy. So the classes here are built in a private
:class:`~google.protobuf.descriptor_pool.DescriptorPool` from the descriptor set that
``protoc`` compiled (:mod:`fkmujoco.ssl.protogen`): they are the protobuf runtime's
own message classes (parse, serialize, ``oneof``, ``required``), with the league's names
and field numbers, and they live beside any other copy.

Enum values are plain ints here (``TEAM_BLUE``, ``REFEREE_STOP``; the classes also carry
them: ``Referee.STOP``).
"""

from __future__ import annotations

import functools

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from google.protobuf.message import DecodeError, Message

from fkmujoco.ssl.protogen import DESCRIPTOR_SET

__all__ = ["DecodeError", "Message", "message_class", "parse"]


@functools.lru_cache(maxsize=1)
def _pool() -> descriptor_pool.DescriptorPool:
    files = descriptor_pb2.FileDescriptorSet.FromString(DESCRIPTOR_SET.read_bytes())
    pool = descriptor_pool.DescriptorPool()
    for f in files.file:  # protoc lists each file after its imports
        pool.Add(f)
    return pool


def message_class(name: str) -> type[Message]:
    """The class of the protocol's message ``name`` (e.g. ``"RobotControl"``)."""
    return message_factory.GetMessageClass(_pool().FindMessageTypeByName(name))


def enum_value(enum: str, name: str) -> int:
    """The number of value ``name`` of the protocol's enum ``enum`` (``"Team"``, ``"BLUE"``)."""
    return _pool().FindEnumTypeByName(enum).values_by_name[name].number


def parse(cls: type[Message], data: bytes) -> Message:
    """``data`` as a ``cls`` message, with every required field set.

    Raises :class:`DecodeError` naming what is wrong: corrupt or truncated bytes, or a
    required field missing (the runtime's parser itself lets those through)."""
    msg = cls.FromString(data)
    if not msg.IsInitialized():
        missing = ", ".join(msg.FindInitializationErrors())
        raise DecodeError(f"{cls.__name__} is missing required fields: {missing}")
    return msg


# simulation protocol
RobotCommand = message_class("RobotCommand")
RobotControl = message_class("RobotControl")
RobotMoveCommand = message_class("RobotMoveCommand")
RobotFeedback = message_class("RobotFeedback")
RobotControlResponse = message_class("RobotControlResponse")
SimulatorError = message_class("SimulatorError")
SimulatorCommand = message_class("SimulatorCommand")
SimulatorControl = message_class("SimulatorControl")
SimulatorConfig = message_class("SimulatorConfig")
SimulatorResponse = message_class("SimulatorResponse")
TeleportBall = message_class("TeleportBall")
TeleportRobot = message_class("TeleportRobot")
RobotId = message_class("RobotId")
RobotSpecs = message_class("RobotSpecs")
RobotLimits = message_class("RobotLimits")
RealismConfig = message_class("RealismConfig")
RealismConfigErForce = message_class("RealismConfigErForce")
# vision
SSL_WrapperPacket = message_class("SSL_WrapperPacket")
SSL_DetectionFrame = message_class("SSL_DetectionFrame")
SSL_GeometryData = message_class("SSL_GeometryData")
# game controller
Referee = message_class("Referee")

TEAM_YELLOW = enum_value("Team", "YELLOW")
TEAM_BLUE = enum_value("Team", "BLUE")
SOURCE_OTHER = enum_value("SSL_Source", "SSL_SOURCE_OTHER")
ERFORCE_REALISM_TYPE = "RealismConfigErForce"
"""The message name a client's ``RealismConfig.custom`` Any names to set realism."""
