"""fkmujoco's own definitions of the league's messages: compiled by protoc, encoded by
Google's runtime, and the same bytes as messages built by hand from the protobuf wire
format (https://protobuf.dev/programming-guides/encoding/) with the league's field
numbers, so that they speak the league's wire format and not just their own."""

from __future__ import annotations

import struct

import pytest
from google.protobuf import descriptor_pb2

from fkmujoco.ssl import messages as m
from fkmujoco.ssl.protogen import DESCRIPTOR_SET, compile_descriptor_set, proto_files


# --------------------------------------------------------------------- a wire encoder
def varint(n: int) -> bytes:
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


def key(field: int, wire: int) -> bytes:
    return varint(field << 3 | wire)


def f_varint(field: int, n: int) -> bytes:
    return key(field, 0) + varint(n)


def f_float(field: int, x: float) -> bytes:
    return key(field, 5) + struct.pack("<f", x)


def f_double(field: int, x: float) -> bytes:
    return key(field, 1) + struct.pack("<d", x)


def f_bytes(field: int, data: bytes) -> bytes:
    return key(field, 2) + varint(len(data)) + data


def zigzag(n: int) -> int:
    return (n << 1) ^ (n >> 63)


# --------------------------------------------------------------------- the definitions
def test_shipped_descriptor_set_is_what_protoc_makes_of_the_proto_files():
    shipped = descriptor_pb2.FileDescriptorSet.FromString(DESCRIPTOR_SET.read_bytes())
    fresh = descriptor_pb2.FileDescriptorSet.FromString(compile_descriptor_set())
    assert {f.name: f for f in shipped.file} == {f.name: f for f in fresh.file}
    names = {p.name for p in proto_files()}
    assert names <= {f.name for f in shipped.file}


def test_proto_files_are_written_here_and_say_so():
    for p in proto_files():
        head = p.read_text().splitlines()[:5]
        assert any("not a copy of" in line for line in head), p.name
        assert 'syntax = "proto2";' in p.read_text()
        assert "package " not in p.read_text()  # the league's messages have no package


def test_messages_live_in_a_private_pool_beside_another_copy():
    # the default pool may hold another generated copy of the same names
    from google.protobuf import descriptor_pool

    assert m.RobotCommand.DESCRIPTOR.file.pool is not descriptor_pool.Default()


# --------------------------------------------------------------------- wire format
def test_robot_control_bytes_match_hand_encoding():
    c = m.RobotControl()
    a = c.robot_commands.add(id=2, kick_speed=4.5, dribbler_speed=1000.0)
    v = a.move_command.local_velocity
    v.forward, v.left, v.angular = 1.5, -0.25, 2.0
    b = c.robot_commands.add(id=5, kick_angle=45.0)
    w = b.move_command.wheel_velocity
    w.front_right, w.back_right, w.back_left, w.front_left = 1.0, 2.0, 3.0, 4.0
    g = c.robot_commands.add(id=0).move_command.global_velocity
    g.x, g.y, g.angular = -1.0, 0.5, 0.0
    local = f_float(1, 1.5) + f_float(2, -0.25) + f_float(3, 2.0)
    wheels = f_float(1, 1.0) + f_float(2, 2.0) + f_float(3, 3.0) + f_float(4, 4.0)
    glob = f_float(1, -1.0) + f_float(2, 0.5) + f_float(3, 0.0)
    cmd_a = f_varint(1, 2) + f_bytes(2, f_bytes(2, local)) + f_float(3, 4.5) + f_float(5, 1000.0)
    cmd_b = f_varint(1, 5) + f_bytes(2, f_bytes(1, wheels)) + f_float(4, 45.0)
    cmd_g = f_varint(1, 0) + f_bytes(2, f_bytes(3, glob))
    hand = f_bytes(1, cmd_a) + f_bytes(1, cmd_b) + f_bytes(1, cmd_g)
    assert c.SerializeToString() == hand
    back = m.parse(m.RobotControl, hand)
    assert back.robot_commands[1].move_command.WhichOneof("command") == "wheel_velocity"


def test_simulator_command_and_response_bytes_match_hand_encoding():
    cmd = m.SimulatorCommand()
    ball = cmd.control.teleport_ball
    ball.x, ball.y, ball.vx, ball.roll = 1.0, -2.0, 3.0, True
    t = cmd.control.teleport_robot.add(x=0.5, y=0.25, orientation=1.0, present=False)
    t.id.id, t.id.team = 3, m.TEAM_BLUE
    cmd.control.simulation_speed = 2.0
    cmd.config.vision_port = 10020
    tb = f_float(1, 1.0) + f_float(2, -2.0) + f_float(4, 3.0) + f_varint(8, 1)
    rid = f_varint(1, 3) + f_varint(2, 2)
    tr = f_bytes(1, rid) + f_float(2, 0.5) + f_float(3, 0.25) + f_float(4, 1.0) + f_varint(8, 0)
    control = f_bytes(1, tb) + f_bytes(2, tr) + f_float(3, 2.0)
    hand = f_bytes(1, control) + f_bytes(2, f_varint(4, 10020))
    assert cmd.SerializeToString() == hand
    resp = m.SimulatorResponse()
    resp.errors.add(code="X", message="y")
    assert resp.SerializeToString() == f_bytes(1, f_bytes(1, b"X") + f_bytes(2, b"y"))
    fb = m.RobotControlResponse()
    fb.feedback.add(id=4, dribbler_ball_contact=True)
    assert fb.SerializeToString() == f_bytes(2, f_varint(1, 4) + f_varint(2, 1))


def test_vision_and_referee_bytes_match_hand_encoding():
    w = m.SSL_WrapperPacket()
    d = w.detection
    d.frame_number, d.t_capture, d.t_sent, d.camera_id = 7, 1.25, 1.5, 2
    d.balls.add(confidence=1.0, x=100.0, y=-50.0, z=21.5, pixel_x=1.0, pixel_y=2.0)
    d.robots_blue.add(
        confidence=1.0, robot_id=4, x=10.0, y=20.0, orientation=0.5, pixel_x=3.0, pixel_y=4.0
    )
    ball = f_float(1, 1.0) + f_float(3, 100.0) + f_float(4, -50.0) + f_float(5, 21.5)
    ball += f_float(6, 1.0) + f_float(7, 2.0)
    robot = f_float(1, 1.0) + f_varint(2, 4) + f_float(3, 10.0) + f_float(4, 20.0)
    robot += f_float(5, 0.5) + f_float(6, 3.0) + f_float(7, 4.0)
    frame = f_varint(1, 7) + f_double(2, 1.25) + f_double(3, 1.5) + f_varint(4, 2)
    frame += f_bytes(5, ball) + f_bytes(7, robot)
    assert w.SerializeToString() == f_bytes(1, frame)

    g = m.SSL_WrapperPacket()
    two = g.geometry.models.straight_two_phase
    two.acc_slide, two.acc_roll, two.k_switch = -3.0, -0.26, 0.64
    size = g.geometry.field
    size.field_length, size.field_width, size.goal_width = 9000, 6000, 1000
    size.goal_depth, size.boundary_width = 180, 700
    fs = f_varint(1, 9000) + f_varint(2, 6000) + f_varint(3, 1000) + f_varint(4, 180)
    fs += f_varint(5, 700)
    models = f_bytes(1, f_double(1, -3.0) + f_double(2, -0.26) + f_double(3, 0.64))
    assert g.SerializeToString() == f_bytes(2, f_bytes(1, fs) + f_bytes(3, models))

    R = m.Referee
    r = R(packet_timestamp=5, stage=R.NORMAL_FIRST_HALF, command=R.DIRECT_FREE_YELLOW)
    r.command_counter, r.command_timestamp = 3, 4
    for team in (r.yellow, r.blue):
        team.name, team.score, team.red_cards, team.yellow_cards = "t", 1, 0, 0
        team.timeouts, team.timeout_time, team.goalkeeper = 4, 300, 0
    r.designated_position.x, r.designated_position.y = 2500.0, 1500.0
    r.stage_time_left = -2
    r.current_action_time_remaining = 10
    info = f_bytes(1, b"t") + f_varint(2, 1) + f_varint(3, 0) + f_varint(5, 0)
    info += f_varint(6, 4) + f_varint(7, 300) + f_varint(8, 0)
    hand = f_varint(1, 5) + f_varint(2, 1) + f_varint(3, zigzag(-2)) + f_varint(4, 8)
    hand += f_varint(5, 3) + f_varint(6, 4) + f_bytes(7, info) + f_bytes(8, info)
    hand += f_bytes(9, f_float(1, 2500.0) + f_float(2, 1500.0)) + f_varint(15, 10)
    assert m.parse(R, r.SerializeToString()) == m.parse(R, hand)
    assert r.SerializeToString() == hand


def test_parse_names_what_is_missing_or_corrupt():
    good = m.RobotControl(robot_commands=[m.RobotCommand(id=1)]).SerializeToString()
    with pytest.raises(m.DecodeError):
        m.parse(m.RobotControl, good[:-1] + b"\xff\xff")
    with pytest.raises(m.DecodeError, match="missing required fields"):
        m.parse(m.RobotControl, f_bytes(1, b""))  # a RobotCommand without its id
