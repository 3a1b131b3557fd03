"""Ball skills against the real simulator: kick, pass and receive, shoot, redirect."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fkmujoco.physics.simulator import Simulator
from fkmujoco.physics.studies import hold_distance, parked_pose
from fkmujoco.skills.ball_handling import (
    HOLD_DISTANCE,
    REDIRECT_MAX_ANGLE,
    KickAt,
    Receive,
    Redirect,
    Shoot,
    pass_speed,
    redirect_heading,
)
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL
from fkmujoco.skills.motion import MotionController, MotionPlan, write_commands
from fkmujoco.state import Commands, Snapshot


@pytest.fixture(scope="module")
def sim() -> Simulator:
    return Simulator()


def play(sim, pose, ball, skills, seconds, until=None, start_after=None) -> list[Snapshot]:
    """Run skills (robots without one stay put); ``start_after[i]`` delays skill i (s)."""
    mc = MotionController()
    s = sim.reset(pose, ball)
    mc.reset()
    out = [s]
    for _ in range(int(seconds * 60)):
        plan, cmd = MotionPlan(), Commands()
        for k, sk in enumerate(skills):
            if start_after and s.t < start_after.get(k, 0.0):
                plan.target[sk.robot] = s.robot_pose[sk.robot]
                continue
            sk.update(s).apply(sk.robot, plan, cmd)
        write_commands(cmd, s, mc.command_plan(s, plan))
        s = sim.step(cmd)
        out.append(s)
        if until is not None and until(s):
            break
    return out


def velocity_after(traj: list[Snapshot], t: float) -> np.ndarray:
    i = next(k for k, s in enumerate(traj) if s.t >= t)
    return traj[min(i + 1, len(traj) - 1)].ball_vel[:2]


def goal_crossing(traj: list[Snapshot]) -> float | None:
    """y where the ball crossed x = 4.5, or None."""
    for a, b in zip(traj, traj[1:], strict=False):
        if a.ball_pos[0] < 4.5 <= b.ball_pos[0]:
            f = (4.5 - a.ball_pos[0]) / (b.ball_pos[0] - a.ball_pos[0])
            return float(a.ball_pos[1] + f * (b.ball_pos[1] - a.ball_pos[1]))
    return None


def test_hold_distance_matches_simulator(sim):
    assert HOLD_DISTANCE == pytest.approx(hold_distance(sim), abs=1e-3)


@pytest.mark.parametrize(
    "start, aim, speed",
    [
        ((-1.0, 0.0, 0.0), (3.0, 0.0), 4.0),  # from behind, straight on
        ((-0.5, 0.8, -1.0), (2.0, 2.0), 3.0),  # from the side: around to the line
        ((0.7, 0.3, math.pi), (-2.0, -1.0), 6.0),  # from in front: all the way round
    ],
)
def test_kick_at_aim_and_speed(sim, start, aim, speed):
    pose = parked_pose()
    pose[0] = start
    k = KickAt(0, aim, speed)
    traj = play(sim, pose, (0.0, 0.0), [k], 4.0, until=lambda s: k.done)
    assert k.status == "kicked"
    assert not any(s.ball_contact[0] for s in traj if s.t < k.kick_time - 1.0)  # no push-off
    v = velocity_after(traj, k.kick_time)
    want = math.atan2(aim[1], aim[0])
    assert abs(math.degrees(math.remainder(math.atan2(v[1], v[0]) - want, 2 * math.pi))) < 3.0
    assert np.hypot(*v) == pytest.approx(speed, rel=0.10)


def test_pass_and_receive_3m(sim):
    pose = parked_pose()
    pose[0] = (-0.6, 0.2, 0.0)
    pose[1] = (3.0, 0.5, math.pi)
    meet = np.array([3.0 - HOLD_DISTANCE, 0.5])
    speed = pass_speed(float(np.hypot(*meet)))
    k, r = KickAt(0, meet, speed), Receive(1, wait_point=(3.0, 0.5))
    play(sim, pose, (0.0, 0.0), [k, r], 5.0, until=lambda s: r.done)
    assert k.status == "kicked"
    assert r.status == "received"
    assert sim.ball_in_mouth()[1]


def test_pass_speed_arrives_trappable():
    v0 = pass_speed(3.0)
    assert DEFAULT_BALL_MODEL.speed_at_distance(3.0, v0) == pytest.approx(2.5, abs=0.05)
    assert pass_speed(3.0) < pass_speed(6.0) <= 8.0


@pytest.mark.parametrize("held", [False, True])
def test_shoot_empty_goal_from_3_1(sim, held):
    pose = parked_pose()
    if held:  # ball in the mouth, robot facing along the goal line: turn with it
        pose[0] = (3.0, 1.0 - hold_distance(sim), math.pi / 2)
    else:
        pose[0] = (2.5, 1.4, 0.0)
    sh = Shoot(0)
    traj = play(sim, pose, (3.0, 1.0), [sh], 4.0, until=lambda s: s.ball_pos[0] > 4.6)
    assert sh.status == "kicked"
    y = goal_crossing(traj)
    assert y is not None and abs(y) < 0.5


def test_shoot_picks_the_open_side(sim):
    """A keeper on the left half of the goal: the shot goes right of it."""
    pose = parked_pose()
    pose[0] = (2.5, 1.4, 0.0)
    pose[6] = (4.35, 0.2, math.pi)
    sh = Shoot(0)
    traj = play(sim, pose, (3.0, 1.0), [sh], 4.0, until=lambda s: s.ball_pos[0] > 4.6)
    y = goal_crossing(traj)
    assert y is not None and -0.5 < y < 0.05


@pytest.mark.parametrize(
    "spot, passer",
    [((2.6, 0.0), (4.0, 1.3)), ((2.5, -0.8), (3.8, 1.0)), ((3.0, 1.0), (4.2, -0.5))],
)
def test_redirect_3ms_pass_scores(sim, spot, passer):
    u = np.subtract(spot, passer)
    u /= np.linalg.norm(u)
    pose = parked_pose()
    pose[0] = (passer[0] - HOLD_DISTANCE * u[0], passer[1] - HOLD_DISTANCE * u[1], 0.0)
    pose[0, 2] = math.atan2(u[1], u[0])
    pose[1] = (spot[0] - 0.4, spot[1] + 0.3, 0.0)
    kick, rd = KickAt(0, spot, 3.0), Redirect(1, (4.5, 0.0), wait_point=spot)
    traj = play(
        sim,
        pose,
        passer,
        [rd, kick],
        4.0,
        until=lambda s: s.ball_pos[0] > 4.6 or rd.done,
        start_after={1: 1.0},  # the redirector gets a second to turn and stand
    )
    traj += play_on(sim, traj, 1.0)
    assert rd.status == "kicked"
    y = goal_crossing(traj)
    assert y is not None and abs(y) < 0.5


def play_on(sim, traj, seconds) -> list[Snapshot]:
    """Let the ball run (no more commands) until it crosses the goal line."""
    out = []
    s = traj[-1]
    for _ in range(int(seconds * 60)):
        if s.ball_pos[0] > 4.6:
            break
        s = sim.step(Commands())
        out.append(s)
    return out


def test_redirect_heading_model():
    # with no sideways ball velocity kept, the heading is the aim direction itself
    h = redirect_heading(np.array([-3.0, -1.0]), np.array([1.0, 0.0]), tangent_keep=0.0)
    assert h == pytest.approx(0.0, abs=1e-9)
    # a ball arriving from the left (+y) drags the shot to the right: aim left of the target
    h = redirect_heading(np.array([-2.6, -1.5]), np.array([1.0, 0.0]))
    assert h > 0.0
    # too wide a redirect is clamped to where the ball can still reach the mouth
    vin = np.array([0.0, -3.0])  # from +y
    h = redirect_heading(vin, np.array([-1.0, 0.0]))
    back = math.atan2(-vin[1], -vin[0])
    assert abs(math.remainder(h - back, 2 * math.pi)) <= REDIRECT_MAX_ANGLE + 1e-9
