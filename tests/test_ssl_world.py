"""The SSL world in-process: every supported command changes the world as commanded,
every unsupported one is answered with its error code, bad input leaves the world as it
was. Packets are encoded by Google's protobuf runtime, as a client's would be."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fkmujoco.constants import CONTROL_DT, ROBOT
from fkmujoco.physics.firmware import wheel_matrix
from fkmujoco.ssl import messages as m
from fkmujoco.ssl.client import global_velocity, local_velocity, wheel_velocity
from fkmujoco.ssl.commands import RPM, protocol_wheel_order
from fkmujoco.ssl.errors import ERROR_CODES
from fkmujoco.ssl.world import SSLWorld, WorldConfig

Y, B = m.TEAM_YELLOW, m.TEAM_BLUE


def world(**kw) -> SSLWorld:
    return SSLWorld(WorldConfig(**kw), time_mode="lockstep")


def control(*commands) -> bytes:
    packet = m.RobotControl()
    packet.robot_commands.extend(commands)
    return packet.SerializeToString()


def send(w: SSLWorld, team: int, *commands):
    errors, ids = w.robot_control(team, control(*commands))
    return m.RobotControlResponse.FromString(w.add_feedback(team, errors, ids))


def codes(response) -> list[str]:
    return [e.code for e in response.errors]


def sim_command(w: SSLWorld, cmd) -> list[str]:
    return codes(m.SimulatorResponse.FromString(w.simulator_command(cmd.SerializeToString())))


def teleport_robot(w, team, rid, x, y, yaw=0.0, **kw) -> list[str]:
    cmd = m.SimulatorCommand()
    t = cmd.control.teleport_robot.add(x=x, y=y, orientation=yaw, **kw)
    t.id.id, t.id.team = rid, team
    return sim_command(w, cmd)


def teleport_ball(w, x, y, **kw) -> list[str]:
    cmd = m.SimulatorCommand()
    cmd.control.teleport_ball.x, cmd.control.teleport_ball.y = x, y
    for k, v in kw.items():
        setattr(cmd.control.teleport_ball, k, v)
    return sim_command(w, cmd)


def run(w: SSLWorld, frames: int, team=Y, commands=()) -> None:
    for _ in range(frames):
        if commands:
            send(w, team, *commands)
        w.step()


# --------------------------------------------------------------------- moves
def test_local_velocity_drives_the_robot_at_the_commanded_speed():
    w = world()
    assert teleport_robot(w, Y, 1, 0.0, 1.0, yaw=math.pi / 2) == []
    run(w, 60, Y, [local_velocity(1, forward=1.5)])
    v = w.snap.robot_vel[1]
    assert v[1] == pytest.approx(1.5, abs=0.05)  # forward is +y at yaw pi/2
    assert abs(v[0]) < 0.05


def test_speed_beyond_the_motors_is_capped_by_the_firmware():
    w = world()
    teleport_robot(w, Y, 1, -4.5, -3.3)  # along the touch line: nothing in the way
    run(w, 90, Y, [local_velocity(1, forward=20.0)])
    speed = float(np.hypot(*w.snap.robot_vel[1, :2]))
    rim = np.abs(wheel_matrix(ROBOT) @ w.snap.robot_vel[1]).max()
    assert 1.5 < speed and rim <= ROBOT.wheel_speed_max * 1.02


def test_global_velocity_moves_in_the_field_frame_while_turning():
    w = world()
    teleport_robot(w, Y, 2, -2.0, 0.0, yaw=0.0)
    run(w, 60, Y, [global_velocity(2, x=0.0, y=1.0, angular=2.0)])
    v = w.snap.robot_vel[2]
    assert v[1] == pytest.approx(1.0, abs=0.08) and abs(v[0]) < 0.08
    assert v[2] == pytest.approx(2.0, abs=0.1)


def test_wheel_velocity_maps_onto_the_wheels():
    w = world()
    teleport_robot(w, Y, 3, -2.0, -1.0)
    order = protocol_wheel_order(ROBOT)
    rims = wheel_matrix(ROBOT)[order] @ np.array([1.0, 0.0, 0.0])  # forward 1 m/s
    r = send(w, Y, wheel_velocity(3, *rims))
    assert codes(r) == []
    run(w, 60, Y, [wheel_velocity(3, *rims)])
    assert w.snap.robot_vel[3, 0] == pytest.approx(1.0, abs=0.05)
    r = send(w, Y, wheel_velocity(3, 1.0, 1.0, -1.0, 0.0))
    assert codes(r) == ["FKMUJOCO_WHEEL_VELOCITY_INCONSISTENT"]


def test_robot_limits_from_specs_are_applied():
    w = world()
    cmd = m.SimulatorCommand()
    spec = cmd.config.robot_specs.add()
    spec.id.id, spec.id.team = 1, Y
    spec.limits.vel_absolute_max = 0.8
    spec.limits.acc_speedup_absolute_max = 2.0
    assert sim_command(w, cmd) == []
    teleport_robot(w, Y, 1, -3.0, 1.0)
    run(w, 12, Y, [local_velocity(1, forward=3.0)])  # 0.2 s at 2 m/s^2: 0.4 m/s
    assert w.snap.robot_vel[1, 0] == pytest.approx(0.4, abs=0.08)
    run(w, 60, Y, [local_velocity(1, forward=3.0)])
    assert w.snap.robot_vel[1, 0] == pytest.approx(0.8, abs=0.05)


# --------------------------------------------------------------------- kicker, dribbler
def _ball_in_mouth(w, row=0):
    x, y, yaw = w.snap.robot_pose[row]
    d = w.sim.kicker.hold_distance
    assert teleport_ball(w, x + d * math.cos(yaw), y + d * math.sin(yaw)) == []


@pytest.mark.parametrize("speed", [2.0, 5.0, 8.0])
def test_kick_speed_is_the_kickers_calibration(speed):
    w = world()
    teleport_robot(w, Y, 0, -1.0, 0.0)
    _ball_in_mouth(w)
    r = send(w, Y, local_velocity(0, kick_speed=speed))
    assert codes(r) == []
    run(w, 2)
    v = float(np.hypot(*w.snap.ball_vel[:2]))
    assert v == pytest.approx(speed, rel=0.05)  # the physics report's kick_speed_error


def test_chip_kicks_are_refused_by_code():
    w = world()
    teleport_robot(w, Y, 0, -1.0, 0.0)
    _ball_in_mouth(w)
    r = send(w, Y, local_velocity(0, kick_speed=3.0, kick_angle=30.0))
    assert codes(r) == ["FKMUJOCO_CHIP_UNSUPPORTED"]
    run(w, 3)
    assert float(np.hypot(*w.snap.ball_vel[:2])) < 0.05


@pytest.mark.parametrize(("field", "legal"), [("2015", 8.0), ("divb", 6.5)])
def test_kick_above_the_legal_speed_is_answered_and_kicked_at_the_limit(field, legal):
    w = world(field=field)
    teleport_robot(w, Y, 0, -1.0, 0.0)
    _ball_in_mouth(w)
    r = send(w, Y, local_velocity(0, kick_speed=legal + 2.0))
    assert codes(r) == ["FKMUJOCO_KICK_SPEED_LIMIT"]
    assert f"{legal:g} m/s" in r.errors[0].message
    run(w, 2)
    assert float(np.hypot(*w.snap.ball_vel[:2])) == pytest.approx(legal, rel=0.05)


def test_dribbler_speed_drives_the_roller_and_contact_is_reported():
    w = world()
    teleport_robot(w, Y, 0, -1.0, 0.0)
    _ball_in_mouth(w)
    r = send(w, Y, local_velocity(0, dribbler_speed=2000.0))
    run(w, 10, Y, [local_velocity(0, dribbler_speed=2000.0)])
    roller = w.sim.data.ctrl[w.sim.idx.dribbler_ctrl[0]]
    assert roller == pytest.approx(2000.0 * RPM)
    r = send(w, Y, local_velocity(0, dribbler_speed=2000.0))
    assert r.feedback[0].id == 0 and r.feedback[0].dribbler_ball_contact
    r = send(w, Y, local_velocity(0, dribbler_speed=1e6))
    assert codes(r) == ["FKMUJOCO_DRIBBLER_SPEED_LIMIT"]
    teleport_ball(w, 1.0, 1.0)
    run(w, 2, Y, [local_velocity(0)])
    assert not send(w, Y, local_velocity(0)).feedback[0].dribbler_ball_contact


# --------------------------------------------------------------------- teleports
def test_teleports_place_ball_and_robots_exactly():
    w = world()
    assert teleport_ball(w, 1.25, -0.5, vx=2.0, roll=True) == []
    s = w.sim.snapshot()
    assert s.ball_pos[:2] == pytest.approx([1.25, -0.5])
    assert s.ball_vel[0] == pytest.approx(2.0)
    assert teleport_robot(w, B, 4, 2.0, 2.0, yaw=1.0, v_x=0.5) == []
    s = w.sim.snapshot()
    assert s.robot_pose[10] == pytest.approx([2.0, 2.0, 1.0])
    assert s.robot_vel[10, 0] == pytest.approx(0.5)


def test_bad_teleports_are_refused_by_code_and_move_nothing():
    w = world()
    before = w.sim.snapshot()
    y0 = before.robot_pose[0]
    assert teleport_robot(w, Y, 1, *y0[:2]) == ["FKMUJOCO_TELEPORT_OVERLAP"]
    assert teleport_robot(w, Y, 1, 9.0, 0.0) == ["FKMUJOCO_TELEPORT_OFF_FIELD"]
    assert teleport_robot(w, Y, 1, float("nan"), 0.0) == ["FKMUJOCO_NOT_FINITE"]
    assert teleport_robot(w, Y, 7, 0.0, 0.0) == ["FKMUJOCO_UNKNOWN_ROBOT"]
    assert teleport_robot(w, Y, 1, 0.0, 1.0, by_force=True) == ["FKMUJOCO_BY_FORCE_UNSUPPORTED"]
    assert teleport_ball(w, *y0[:2]) == ["FKMUJOCO_TELEPORT_OVERLAP"]
    assert teleport_ball(w, 0.0, 9.0) == ["FKMUJOCO_TELEPORT_OFF_FIELD"]
    after = w.sim.snapshot()
    assert np.array_equal(after.robot_pose, before.robot_pose)
    assert np.array_equal(after.ball_pos, before.ball_pos)
    # teleport_safely clears the spot instead
    assert teleport_ball(w, *y0[:2], teleport_safely=True) == []
    s = w.sim.snapshot()
    assert np.hypot(*(s.robot_pose[0, :2] - s.ball_pos[:2])) > ROBOT.radius


def test_a_robot_taken_off_is_unseen_and_uncommanded_until_brought_back():
    w = world()
    assert teleport_robot(w, B, 2, 0.0, 0.0, present=False) == []
    vision, _ = w.step()
    packets = [m.SSL_WrapperPacket.FromString(p) for p in vision]
    seen = [r.robot_id for p in packets for r in p.detection.robots_blue]
    assert 2 not in seen and 3 in seen
    assert codes(send(w, B, local_velocity(2, forward=1.0))) == ["FKMUJOCO_ROBOT_ABSENT"]
    assert teleport_robot(w, B, 2, 1.0, 1.0, present=True) == []
    assert w.sim.snapshot().robot_pose[8, :2] == pytest.approx([1.0, 1.0])


# --------------------------------------------------------------------- configuration
def test_specs_the_model_cannot_honour_are_refused_by_code():
    w = world()
    cmd = m.SimulatorCommand()
    spec = cmd.config.robot_specs.add(radius=0.08, mass=ROBOT.mass, max_chip_kick_speed=3.0)
    spec.id.id, spec.id.team = 0, B
    got = sim_command(w, cmd)
    assert got == ["FKMUJOCO_UNSUPPORTED_ROBOT_SPEC", "FKMUJOCO_CHIP_UNSUPPORTED"]
    cmd = m.SimulatorCommand()
    cmd.config.geometry.field.field_length = 12000
    for k in ("field_width", "goal_width", "goal_depth", "boundary_width"):
        setattr(cmd.config.geometry.field, k, getattr(w.geometry.field, k))
    assert sim_command(w, cmd) == ["FKMUJOCO_UNSUPPORTED_GEOMETRY"]
    cmd = m.SimulatorCommand()
    cmd.control.simulation_speed = 2.0
    assert sim_command(w, cmd) == ["FKMUJOCO_SIMULATION_SPEED"]  # lockstep


def test_erforce_realism_is_honoured_where_modelled():
    w = world()
    cmd = m.SimulatorCommand()
    erf = m.RealismConfigErForce(vision_delay=50_000_000, stddev_robot_p=0.002)
    erf.enable_invisible_ball = True
    cmd.config.realism_config.custom.add().Pack(erf)
    assert sim_command(w, cmd) == ["FKMUJOCO_UNSUPPORTED_REALISM"]
    assert w.realism.delay == pytest.approx(0.05) and w.realism.robot_sigma == pytest.approx(0.002)


# --------------------------------------------------------------------- bad input
BAD = {
    "garbage": (b"\x0a\xff\xff\xff\x0f garbage", "FKMUJOCO_UNREADABLE"),
    "truncated": (control(local_velocity(0, forward=1.0))[:-3], "FKMUJOCO_UNREADABLE"),
    "unknown id": (control(local_velocity(9, forward=1.0)), "FKMUJOCO_UNKNOWN_ROBOT"),
    "nan": (control(local_velocity(0, forward=float("nan"))), "FKMUJOCO_NOT_FINITE"),
    "inf": (control(local_velocity(0, angular=float("inf"))), "FKMUJOCO_NOT_FINITE"),
    # the same motion with a refused kick: the motion is applied, the kick is not
    "negative kick": (
        control(local_velocity(0, forward=1.0, angular=0.5, kick_speed=-1.0)),
        "FKMUJOCO_KICK_SPEED_NEGATIVE",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_packets_are_answered_and_leave_the_world_as_good_ones_do(case):
    data, code = BAD[case]
    good = control(local_velocity(0, forward=1.0, angular=0.5))
    clean, dirty = world(), world()
    for k in range(30):
        for w in (clean, dirty):
            w.robot_control(Y, good)
        if k % 3 == 0:
            errors, _ = dirty.robot_control(Y, data)
            assert [e.code for e in errors] == [code]
        clean.step()
        dirty.step()
    assert np.array_equal(clean.snap.robot_pose, dirty.snap.robot_pose)
    assert np.array_equal(clean.snap.ball_pos, dirty.snap.ball_pos)
    assert dirty.stats.errors[code] == 10


def test_commands_for_a_built_in_team_are_refused():
    w = SSLWorld(WorldConfig(blue="combined", free_kicks=1), time_mode="lockstep")
    assert codes(send(w, B, local_velocity(0, forward=1.0))) == ["FKMUJOCO_TEAM_BUILT_IN"]


def test_every_code_is_documented():
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[1] / "docs" / "ssl.md").read_text()
    for code in ERROR_CODES:
        assert f"`{code}`" in doc, code


def test_robot_stops_when_commands_stop():
    w = world()
    teleport_robot(w, Y, 1, -3.0, 1.0)
    run(w, 30, Y, [local_velocity(1, forward=1.0)])
    run(w, round(0.5 / CONTROL_DT))
    assert abs(w.snap.robot_vel[1, 0]) < 0.05


def test_the_commands_help_names_are_the_librarys():
    from fkmujoco.commands import serve
    from fkmujoco.ssl.realism import PROFILES
    from fkmujoco.ssl.world import TIME_MODES

    assert serve.REALISM == tuple(PROFILES)
    assert serve.TIME_MODES == TIME_MODES
