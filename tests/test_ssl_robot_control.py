"""RobotControl packets read through kept layouts (fkmujoco/ssl/robot_control.py) give
what Google's runtime reads, for every packet: plain ones (read fast from the second
time on), and ones in other forms, corrupt, truncated or missing a required field
(always through the runtime)."""

from __future__ import annotations

import math
import struct

import numpy as np
import pytest

from fkmujoco.ssl import messages as m
from fkmujoco.ssl import robot_control
from fkmujoco.ssl.robot_control import RobotControlReader, from_message

SPECIAL = [0.0, -0.0, 1e-30, -2.5, 3.4e38, math.inf, -math.inf, math.nan]


def value(rng) -> float:
    if rng.random() < 0.1:
        return SPECIAL[rng.integers(len(SPECIAL))]
    return float(np.float32(rng.normal(0, 3)))


def random_control(rng) -> m.RobotControl:
    packet = m.RobotControl()
    for _ in range(int(rng.integers(0, 8))):
        c = packet.robot_commands.add(id=int(rng.choice([0, 1, 2, 3, 4, 5, 5, 9, 200])))
        form = rng.integers(5)
        if form == 1:
            v = c.move_command.local_velocity
            v.forward, v.left, v.angular = value(rng), value(rng), value(rng)
        elif form == 2:
            v = c.move_command.global_velocity
            v.x, v.y, v.angular = value(rng), value(rng), value(rng)
        elif form == 3:
            v = c.move_command.wheel_velocity
            v.front_right, v.back_right = value(rng), value(rng)
            v.back_left, v.front_left = value(rng), value(rng)
        elif form == 4:
            c.move_command.SetInParent()  # set, holding no form
        for name in ("kick_speed", "kick_angle", "dribbler_speed"):
            if rng.random() < 0.4:
                setattr(c, name, value(rng))
    return packet


def runtime(data: bytes):
    try:
        control = m.parse(m.RobotControl, data)
    except m.DecodeError:
        return "unreadable"
    return [from_message(c) for c in control.robot_commands]


def same(a, b) -> bool:
    """Equal, NaN equal to NaN, -0.0 apart from 0.0 (the bytes' own values)."""
    return repr(a) == repr(b)


def read(reader: RobotControlReader, data: bytes):
    try:
        return reader.read(data)
    except m.DecodeError:
        return "unreadable"


def variants(rng, data: bytes) -> list[bytes]:
    """The packet, its floats changed, truncated, corrupted, and with a field the
    plain form does not have."""
    out = [data]
    if data:
        out.append(data[: int(rng.integers(len(data)))])
        flip = bytearray(data)
        flip[int(rng.integers(len(data)))] ^= 1 << int(rng.integers(8))
        out.append(bytes(flip))
        out.append(data + b"\x0a\x03\x08\x01\x30")  # a command with an unknown field 6
    return out


@pytest.mark.parametrize("seed", range(6))
def test_every_packet_reads_as_the_runtime_reads_it(seed, monkeypatch):
    monkeypatch.setattr(robot_control, "LEARN_EVERY", 1)  # learn every new layout
    rng = np.random.default_rng(seed)
    reader = RobotControlReader()
    for _ in range(300):
        packet = random_control(rng)
        for data in variants(rng, packet.SerializePartialToString()):
            for _ in range(2):  # the second time through a kept layout, if it was kept
                assert same(read(reader, data), runtime(data)), data.hex()
    assert reader.fast > 100


def test_a_team_sending_the_same_layout_is_read_fast_with_its_new_numbers():
    reader = RobotControlReader()
    packet = m.RobotControl()
    for i in range(6):
        c = packet.robot_commands.add(id=i, kick_speed=1.0, dribbler_speed=100.0)
        c.move_command.global_velocity.x = 0.5
        c.move_command.global_velocity.y = -0.5
        c.move_command.global_velocity.angular = 1.0
    for k in range(50):
        for c in packet.robot_commands:
            c.move_command.global_velocity.x = k * 0.01
            c.kick_speed = float(k % 3)
        data = packet.SerializeToString()
        assert same(reader.read(data), runtime(data))
    assert reader.fast == 49


def test_a_team_whose_layouts_never_repeat_costs_a_learning_every_64_packets():
    reader = RobotControlReader()
    for k in range(640):
        c = m.RobotCommand(id=k % 6, kick_speed=1.0)
        c.move_command.local_velocity.forward = 0.1
        c.move_command.local_velocity.left = 0.0
        c.move_command.local_velocity.angular = 0.0
        extra = [m.RobotCommand(id=i) for i in range(k % 7)]  # another length each time
        data = m.RobotControl(robot_commands=[c, *extra]).SerializeToString()
        assert same(reader.read(data), runtime(data))
    assert reader.learnt <= 640 // robot_control.LEARN_EVERY + 1
    assert reader.fast > 0  # the layouts that did repeat were read fast


def test_required_fields_missing_are_refused_as_the_runtime_refuses_them():
    reader = RobotControlReader()
    c = m.RobotCommand(id=1)
    c.move_command.local_velocity.forward = 1.0  # left and angular are required
    partial = m.RobotControl(robot_commands=[c]).SerializePartialToString()
    whole = m.RobotControl(robot_commands=[m.RobotCommand(id=1)]).SerializeToString()
    no_id = b"\x0a\x05\x1d" + struct.pack("<f", 1.0)  # a command without its id
    for data in (partial, whole, no_id, partial, no_id):
        assert same(read(reader, data), runtime(data))
    assert read(reader, partial) == read(reader, no_id) == "unreadable"


# --------------------------------------------------------------------- orders -> commands
def write_reference(orders, cmd, snap, rows, now) -> None:
    """RobotOrders.write as first written: one numpy statement for every case."""
    from fkmujoco.constants import CONTROL_DT
    from fkmujoco.ssl.commands import COMMAND_TIMEOUT, _limited

    live = (now - orders.stamp[rows]) <= COMMAND_TIMEOUT + 1e-9
    live &= orders.present[rows]
    vel = np.where(live[:, None], orders.vel[rows], 0.0)
    yaw = snap.robot_pose[rows, 2]
    glob = orders.is_global[rows]
    lim = orders.limits[rows]
    if np.isfinite(lim).any():
        c, s = np.cos(yaw), np.sin(yaw)
        world = vel.copy()
        loc = ~glob
        world[loc, 0] = c[loc] * vel[loc, 0] - s[loc] * vel[loc, 1]
        world[loc, 1] = s[loc] * vel[loc, 0] + c[loc] * vel[loc, 1]
        world = _limited(world, orders._applied[rows], lim, CONTROL_DT)
        orders._applied[rows] = world
        glob = np.ones_like(glob)
        vel = world
    else:
        orders._applied[rows] = vel
    body = vel.copy()
    if glob.any():
        h = yaw[glob] + vel[glob, 2] * (CONTROL_DT / 2)
        c, s = np.cos(h), np.sin(h)
        body[glob, 0] = c * vel[glob, 0] + s * vel[glob, 1]
        body[glob, 1] = -s * vel[glob, 0] + c * vel[glob, 1]
    cmd.body_vel[rows] = body
    cmd.kick_speed[rows] = np.where(live, orders.kick[rows], 0.0)
    cmd.dribble[rows] = live & (orders.roller[rows] > 0.0)


@pytest.mark.parametrize("seed", range(4))
def test_orders_become_the_reference_commands_bit_for_bit(seed):
    import copy

    from fkmujoco.constants import ROBOT
    from fkmujoco.ssl.commands import RobotOrders, team_rows
    from fkmujoco.state import Commands, Snapshot

    rng = np.random.default_rng(seed)
    orders = RobotOrders(ROBOT, 6.5)
    for frame in range(200):
        now = frame / 60
        for row in range(12):
            if rng.random() < 0.7:
                orders.vel[row] = rng.normal(0, 2, 3)
                orders.is_global[row] = rng.random() < [0.0, 0.5, 1.0][seed % 3]
                orders.kick[row] = max(0.0, rng.normal(1, 2))
                orders.roller[row] = max(0.0, rng.normal(0, 100))
                orders.stamp[row] = now - rng.choice([0.0, 0.1, 0.3])
            orders.present[row] = rng.random() > 0.05
        if frame == 100 and seed >= 2:
            orders.set_limit(int(rng.integers(12)), int(rng.integers(6)), 1.5)
        pose = np.c_[rng.normal(0, 2, (12, 2)), rng.uniform(-9, 9, 12)]
        snap = Snapshot(now, pose, np.zeros((12, 3)), np.zeros(3), np.zeros(3),
                        np.ones(12, bool), np.zeros(12, bool))  # fmt: skip
        ref_orders = copy.deepcopy(orders)
        got, want = Commands(), Commands()
        for team in (m.TEAM_YELLOW, m.TEAM_BLUE):
            orders.write(got, snap, team_rows(team), now)
            write_reference(ref_orders, want, snap, team_rows(team), now)
        for name in ("body_vel", "kick_speed", "dribble"):
            assert getattr(got, name).tobytes() == getattr(want, name).tobytes(), (frame, name)
        assert orders._applied.tobytes() == ref_orders._applied.tobytes()
        orders._applied[:] = ref_orders._applied
