"""MotionController against the real simulator: stops, limits, avoidance, keep-outs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fkmujoco.constants import FIELD_2015, FIELD_DIV_B, N_ROBOTS
from fkmujoco.geometry import distance_to_defense_area
from fkmujoco.physics.simulator import Simulator
from fkmujoco.physics.studies import parked_pose
from fkmujoco.skills.motion import (
    KEEP_OUT_OPPONENT,
    KEEP_OUT_OWN,
    MotionController,
    MotionLimits,
    MotionPlan,
    defense_area_sdf,
    write_commands,
)
from fkmujoco.state import Commands, Snapshot

FAR_BALL = (4.0, -2.5)


@pytest.fixture(scope="module")
def sim() -> Simulator:
    return Simulator()


def drive(sim, pose, target, seconds, ball=FAR_BALL, controller=None, **kw) -> list[Snapshot]:
    mc = controller or MotionController()
    s = sim.reset(pose, ball)
    mc.reset()
    cmd = Commands()
    out = [s]
    for _ in range(int(seconds * 60)):
        write_commands(cmd, s, mc.command(s, target, **kw))
        s = sim.step(cmd)
        out.append(s)
    return out


def targets(**rows) -> np.ndarray:
    t = np.full((N_ROBOTS, 3), np.nan)
    for k, v in rows.items():
        t[int(k[1:])] = v
    return t


@pytest.mark.parametrize(
    "start, goal",
    [
        ((-2.0, 0.0, 0.0), (1.0, 0.0, 0.0)),
        ((-2.0, -1.0, 0.7), (0.12, 1.12, -2.0)),  # diagonal in the body frame, turning
    ],
)
def test_drive_3m_stops_on_target_within_limits(sim, start, goal):
    pose = parked_pose()
    pose[0] = start
    limits = MotionLimits()
    traj = drive(sim, pose, targets(r0=goal), 3.5, controller=MotionController(limits))
    p = np.array([s.robot_pose[0] for s in traj])
    v = np.array([s.robot_vel[0, :2] for s in traj])
    err = float(np.hypot(*(p[-1, :2] - goal[:2])))
    yaw_err = abs(math.remainder(p[-1, 2] - goal[2], 2 * math.pi))
    assert err < 0.03
    assert math.degrees(yaw_err) < 3.0
    # peak acceleration of the robot itself, averaged over 3 frames (50 ms)
    acc = np.hypot(*np.diff(v, axis=0).T) * 60
    peak = float(np.convolve(acc, np.ones(3) / 3, "valid").max())
    assert peak <= limits.max_accel * 1.1
    # no overshoot along the line
    d = np.subtract(goal[:2], start[:2])
    u = d / np.linalg.norm(d)
    along = (p[:, :2] - start[:2]) @ u
    assert along.max() - np.linalg.norm(d) < 0.05
    # it got there in a sensible time (3 m in well under 3 s)
    t_arrive = int(np.argmax(np.hypot(*(p[:, :2] - goal[:2]).T) < 0.03)) / 60
    assert 0 < t_arrive < 3.0


def test_swap_places_no_collision(sim):
    pose = parked_pose()
    pose[0] = (-1.5, 0.0, 0.0)
    pose[6] = (1.5, 0.0, math.pi)
    tgt = targets(r0=(1.5, 0.0, 0.0), r6=(-1.5, 0.0, math.pi))
    traj = drive(sim, pose, tgt, 4.0)
    gap = min(float(np.hypot(*(s.robot_pose[0, :2] - s.robot_pose[6, :2]))) for s in traj)
    assert gap > 0.18
    for i in (0, 6):
        assert np.hypot(*(traj[-1].robot_pose[i, :2] - tgt[i, :2])) < 0.03


def test_four_way_crossing_no_collision(sim):
    pose = parked_pose()
    pose[0], pose[1] = (-1.2, 0.0, 0.0), (1.2, 0.0, math.pi)
    pose[6], pose[7] = (0.0, -1.2, 0.0), (0.0, 1.2, 0.0)
    tgt = targets(r0=(1.2, 0, 0), r1=(-1.2, 0, 0), r6=(0, 1.2, 0), r7=(0, -1.2, 0))
    traj = drive(sim, pose, tgt, 5.0)
    idx = [0, 1, 6, 7]
    for s in traj:
        p = s.robot_pose[idx, :2]
        d = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1)) + np.eye(4) * 9
        assert d.min() > 0.18
    for i in idx:
        assert np.hypot(*(traj[-1].robot_pose[i, :2] - tgt[i, :2])) < 0.03


def test_goes_around_the_ball_without_touching(sim):
    pose = parked_pose()
    pose[0] = (1.0, 0.02, math.pi)
    tgt = targets(r0=(-0.3, 0.0, 0.0))
    traj = drive(sim, pose, tgt, 3.5, ball=(0.0, 0.0), avoid_ball=np.ones(N_ROBOTS, bool))
    assert not any(s.ball_contact[0] for s in traj)
    assert np.hypot(*traj[-1].ball_pos[:2]) < 1e-3
    assert np.hypot(*(traj[-1].robot_pose[0, :2] - tgt[0, :2])) < 0.03


def test_defender_keeps_ball_clearance(sim):
    pose = parked_pose()
    pose[6] = (1.5, 0.3, math.pi)
    tgt = targets(r6=(-0.6, -0.1, 0.0))  # straight through the ball
    clear = np.full(N_ROBOTS, np.nan)
    clear[6] = 0.55
    traj = drive(
        sim,
        pose,
        tgt,
        4.0,
        ball=(0.0, 0.0),
        avoid_ball=np.ones(N_ROBOTS, bool),
        ball_clearance=clear,
    )
    assert min(float(np.hypot(*(s.robot_pose[6, :2] - s.ball_pos[:2]))) for s in traj) > 0.5
    assert np.hypot(*(traj[-1].robot_pose[6, :2] - tgt[6, :2])) < 0.03


def test_keeps_out_of_the_opponent_defense_area(sim):
    pose = parked_pose()
    pose[0] = (3.0, -1.5, 0.0)
    keep = np.zeros(N_ROBOTS, int)
    keep[0] = KEEP_OUT_OPPONENT
    # across the area, then to a target inside it (pushed out to the margin)
    for goal, secs in (((3.0, 1.5, 0.0), 3.5), ((4.2, 0.3, 0.0), 2.5)):
        traj = drive(sim, pose, targets(r0=goal), secs, keep_out_defense=keep)
        d = min(distance_to_defense_area(s.robot_pose[0, :2]) for s in traj)
        assert d > 0.2 + 0.09  # the rule's 0.2 m from the robot's edge


def test_sdf_matches_geometry():
    rng = np.random.default_rng(0)
    pts = rng.uniform([0.0, -3.0], [4.5, 3.0], (400, 2))
    for field in (FIELD_2015, FIELD_DIV_B):
        for side in (1, -1):
            q = pts * [side, 1]
            got = defense_area_sdf(q[:, 0], q[:, 1], float(side), field)[0]
            want = [distance_to_defense_area(p, field, side) for p in q]
            np.testing.assert_allclose(got, want, atol=1e-9)


def _still_snapshot(pose: np.ndarray, ball=(0.0, 0.0)) -> Snapshot:
    return Snapshot(
        t=0.0,
        robot_pose=pose,
        robot_vel=np.zeros((N_ROBOTS, 3)),
        ball_pos=np.array([ball[0], ball[1], 0.0215]),
        ball_vel=np.zeros(3),
    )


def test_uncontrolled_rows_get_zero_and_targets_stay_on_field():
    pose = parked_pose()
    pose[0] = (4.5 - 0.09, 3.0 - 0.09, 0.0)  # the corner of the allowed area
    mc = MotionController()
    plan = MotionPlan()
    plan.target[0] = (6.0, 4.0, 0.0)  # off the field: clamped, so the robot does not go on
    keep = np.full(N_ROBOTS, KEEP_OUT_OWN)
    s = _still_snapshot(pose)
    for _ in range(30):
        w = mc.command(s, plan.target, keep_out_defense=keep)
    assert np.all(w[1:] == 0.0)
    assert abs(w[0, 0]) < 1e-6 and abs(w[0, 1]) < 1e-6


@pytest.mark.parametrize("method", ["command", "command_reference"])
def test_ball_keep_out_wins_over_robot_avoidance(method):
    """A defender just inside its ball clearance, with a robot coming straight at it
    from outside: dodging that robot alone would send the defender toward the ball
    (in the committed study such squeezes put defenders inside the 0.5 m circle);
    the ball's keep-out is applied last, so the defender still moves out."""
    pose = parked_pose()
    vel = np.zeros((N_ROBOTS, 3))
    pose[6] = (0.75, 0.0, math.pi)
    pose[1] = (0.97, 0.0, math.pi)
    vel[1] = (-1.0, 0.0, 0.0)
    s = Snapshot(0.0, pose, vel, np.array([0.0, 0.0, 0.0215]), np.zeros(3))
    avoid = np.zeros(N_ROBOTS, bool)
    avoid[6] = True
    clear = np.full(N_ROBOTS, np.nan)
    clear[6] = 0.76
    tgt = targets(r6=(0.76, 0.0, math.pi))
    mc = MotionController()
    free = getattr(mc, method)(s, tgt)
    mc.reset()
    v = getattr(mc, method)(s, tgt, avoid_ball=avoid, ball_clearance=clear)
    assert free[6, 0] < -0.1  # without the keep-out it dodges toward the ball
    assert v[6, 0] >= 0.0  # with it, it does not


def test_plan_view_matches_command_view_and_rebinds():
    """The episode's call (a plan's arrays checked once, then passed as they are) gives
    command_view's velocities bit for bit, frame after frame as the plan is refilled in
    place, and also after an array of the plan is replaced (by one it must convert)."""
    rng = np.random.default_rng(4)
    pose = parked_pose()
    pose[:, :2] += rng.normal(0.0, 0.3, size=(N_ROBOTS, 2))
    vel = np.zeros((N_ROBOTS, 3))
    vel[:, :2] = rng.normal(0.0, 0.5, size=(N_ROBOTS, 2))
    s = Snapshot(0.0, pose, vel, np.array([0.3, -0.2, 0.0215]), np.array([0.5, 0.1, 0.0]))
    plan = MotionPlan()
    a, b = MotionController(), MotionController()
    for k in range(5):
        plan.target[:] = pose + rng.normal(0.0, 1.0, size=(N_ROBOTS, 3))
        plan.avoid_ball[:] = rng.random(N_ROBOTS) < 0.5
        plan.ball_clearance[:] = np.where(rng.random(N_ROBOTS) < 0.5, 0.7, np.nan)
        plan.keep_out_defense[:] = rng.integers(0, 4, N_ROBOTS)
        plan.max_speed[:] = np.where(rng.random(N_ROBOTS) < 0.3, 1.0, np.nan)
        plan.arrive_speed[:] = rng.random(N_ROBOTS) < 0.2
        if k == 3:
            plan.max_yaw_rate = [2.0] * N_ROBOTS  # replaced: converted on every call
        want = a.command_view(s, plan.target, **plan.kwargs()).copy()
        got = b.command_plan_view(s, plan)
        assert np.array_equal(got, want)
