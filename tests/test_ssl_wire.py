"""The server's hand-written wire format (fkmujoco/ssl/wire.py) against Google's
protobuf runtime: the same bytes as messages the runtime builds field by field, and the
runtime reads them back as the numbers that went in. (A third-party decoder reads the
same packets in tests/test_ssl_server.py.)"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fkmujoco.constants import ROBOTS_PER_TEAM
from fkmujoco.physics.scene import SceneOptions
from fkmujoco.ssl import messages as m
from fkmujoco.ssl import wire
from fkmujoco.ssl.errors import simulator_error
from fkmujoco.ssl.realism import PROFILES, Realism
from fkmujoco.ssl.vision import FOCAL_LENGTH, IMAGE_SIZE, MM, VisionEncoder, cameras

OPTIONS = SceneOptions()


@pytest.mark.parametrize("n", [0, 1, 127, 128, 300, 16383, 16384, 2**21, 2**32 - 1])
def test_varint_is_the_runtimes(n):
    raw = m.RobotFeedback(id=n).SerializeToString()
    assert raw == wire.key(1, wire.VARINT) + wire.varint(n)


def test_robot_control_response_is_the_runtimes():
    errors = [
        simulator_error("FKMUJOCO_KICK_SPEED_LIMIT", "robot 2: too fast"),
        simulator_error("FKMUJOCO_NOT_FINITE", "robot 3: nan"),
    ]
    feedback = [(0, False), (5, True), (2, False)]
    ref = m.RobotControlResponse()
    ref.errors.extend(errors)
    for rid, contact in feedback:
        ref.feedback.add(id=rid, dribbler_ball_contact=contact)
    assert wire.robot_control_response(errors, feedback) == ref.SerializeToString()
    assert wire.robot_control_response([], []) == b""


class RuntimeVisionEncoder:
    """The reference: the same packets built field by field with the protobuf runtime
    (fkmujoco's encoder before it wrote the bytes itself)."""

    def __init__(self, options: SceneOptions, robot_height: float):
        self.options = options
        self.cameras = cameras(options)
        self.robot_height = robot_height * MM
        self._packets = [m.SSL_WrapperPacket() for _ in self.cameras]
        for cam, w in zip(self.cameras, self._packets, strict=True):
            w.detection.camera_id = cam.id
        self._in_view: list[tuple] = [((), False)] * len(self.cameras)

    def packets(
        self,
        frame_number: int,
        t_capture: float,
        t_sent: float,
        pose: np.ndarray,
        present: np.ndarray,
        ball: np.ndarray,
        realism: Realism,
        rng: np.random.Generator,
    ) -> list[bytes]:
        """The serialized ``SSL_WrapperPacket`` of each camera for the world at
        ``t_capture``: ``pose`` (12, 3) yellow 0-5 then blue 0-5, ``present`` (12,),
        ``ball`` (3,) in metres."""
        out = []
        noisy = realism.robot_sigma > 0 or realism.heading_sigma > 0 or realism.ball_sigma > 0
        overlap = realism.camera_overlap
        top = self.options.robot.height
        n = len(pose)
        for k, cam in enumerate(self.cameras):
            if noisy or k == 0:
                p = pose
                b = ball
                if noisy:
                    p = pose.copy()
                    p[:, :2] += rng.normal(0.0, realism.robot_sigma, size=(n, 2))
                    p[:, 2] += rng.normal(0.0, realism.heading_sigma, size=n)
                    b = ball.copy()
                    b[:2] += rng.normal(0.0, realism.ball_sigma, size=2)
                x, y = p[:, 0].tolist(), p[:, 1].tolist()
                yaw = np.arctan2(np.sin(p[:, 2]), np.cos(p[:, 2])).tolist()
                bx, by, bz = b.tolist()
                alive = present.tolist()
            missed = realism.ball_missing > 0 and rng.random() < realism.ball_missing
            sx, sy, cx, cy = cam.sx, cam.sy, cam.x, cam.y
            view = tuple(
                i for i in range(n) if alive[i] and sx * x[i] > -overlap and sy * y[i] > -overlap
            )
            ball_seen = not missed and sx * bx > -overlap and sy * by > -overlap
            w = self._packets[k]
            d = w.detection
            d.frame_number = frame_number
            d.t_capture = t_capture
            d.t_sent = t_sent
            if self._in_view[k] != (view, ball_seen):
                self._rebuild(d, view, ball_seen)
                self._in_view[k] = (view, ball_seen)
            half_w, half_h, f = IMAGE_SIZE[0] / 2, IMAGE_SIZE[1] / 2, FOCAL_LENGTH
            if ball_seen:
                det = d.balls[0]
                depth = cam.z - bz
                det.x, det.y, det.z = bx * MM, by * MM, bz * MM
                det.pixel_x = half_w + f * (bx - cx) / depth
                det.pixel_y = half_h - f * (by - cy) / depth
            depth = cam.z - top
            ny = nb = 0
            for i in view:
                if i < ROBOTS_PER_TEAM:
                    det = d.robots_yellow[ny]
                    ny += 1
                else:
                    det = d.robots_blue[nb]
                    nb += 1
                xi, yi = x[i], y[i]
                det.x = xi * MM
                det.y = yi * MM
                det.orientation = yaw[i]
                det.pixel_x = half_w + f * (xi - cx) / depth
                det.pixel_y = half_h - f * (yi - cy) / depth
            out.append(w.SerializeToString())
        return out

    def _rebuild(self, d, view: tuple, ball_seen: bool) -> None:
        """A camera's detection lists for a new set of robots in view."""
        del d.balls[:]
        del d.robots_yellow[:]
        del d.robots_blue[:]
        if ball_seen:
            d.balls.add(confidence=1.0, x=0.0, y=0.0, z=0.0, pixel_x=0.0, pixel_y=0.0)
        for i in view:
            team = d.robots_yellow if i < ROBOTS_PER_TEAM else d.robots_blue
            team.add(
                confidence=1.0,
                robot_id=i % ROBOTS_PER_TEAM,
                x=0.0,
                y=0.0,
                orientation=0.0,
                pixel_x=0.0,
                pixel_y=0.0,
                height=self.robot_height,
            )


def random_world(rng: np.random.Generator, spread: float = 5.0):
    pose = np.c_[rng.uniform(-spread, spread, (12, 2)), rng.uniform(-12.0, 12.0, 12)]
    pose[rng.integers(12), :2] = (0.0, -0.0)  # on the centre lines
    pose[rng.integers(12), :2] = (0.2, -0.2)  # on the overlap's edges
    present = rng.random(12) > 0.15
    ball = np.array([rng.uniform(-spread, spread), rng.uniform(-spread, spread), 0.0215])
    if rng.random() < 0.3:
        ball[2] = rng.uniform(0.0, 0.3)  # in the air
    return pose, present, ball


PROFILE_CASES = {**PROFILES, "missing only": Realism("missing only", ball_missing=0.5)}


@pytest.mark.parametrize("profile", sorted(PROFILE_CASES))
def test_vision_packets_are_the_runtimes_bit_for_bit(profile):
    realism = PROFILE_CASES[profile]
    ours = VisionEncoder(OPTIONS, OPTIONS.robot.height)
    ref = RuntimeVisionEncoder(OPTIONS, OPTIONS.robot.height)
    rng = np.random.default_rng(7)
    numbers = [0, 1, 127, 128, 129, 16383, 16384, 2**21 + 5, 2**32 - 1]
    for k in range(120):
        pose, present, ball = random_world(rng, spread=5.0 if k % 2 else 0.5)
        frame = numbers[k % len(numbers)] if k < 40 else 1000 + k
        t = frame / 60.0
        seed = int(rng.integers(2**31))
        got = ours.packets(
            frame, t, t + 0.01, pose, present, ball, realism, np.random.default_rng(seed)
        )
        want = ref.packets(
            frame, t, t + 0.01, pose, present, ball, realism, np.random.default_rng(seed)
        )
        assert got == want, (profile, k)


def test_vision_packets_read_back_as_the_world():
    """Google's runtime reads our bytes as the world's numbers (float32 of the mm)."""
    enc = VisionEncoder(OPTIONS, OPTIONS.robot.height)
    rng = np.random.default_rng(3)
    pose, present, ball = random_world(rng)
    present[:] = True
    packets = enc.packets(4242, 70.7, 70.71, pose, present, ball, PROFILES["none"], rng)
    seen_yellow, seen_blue, balls = set(), set(), 0
    for raw, cam in zip(packets, cameras(OPTIONS), strict=True):
        d = m.parse(m.SSL_WrapperPacket, raw).detection
        assert (d.frame_number, d.t_capture, d.t_sent, d.camera_id) == (4242, 70.7, 70.71, cam.id)
        depth = cam.z - OPTIONS.robot.height
        for team, first, seen in ((d.robots_yellow, 0, seen_yellow), (d.robots_blue, 6, seen_blue)):
            for r in team:
                x, y, yaw = pose[first + r.robot_id]
                seen.add(r.robot_id)
                assert (r.x, r.y) == pytest.approx((x * MM, y * MM), rel=1e-7)
                assert r.orientation == pytest.approx(math.remainder(yaw, 2 * math.pi), abs=1e-6)
                px = IMAGE_SIZE[0] / 2 + FOCAL_LENGTH * (x - cam.x) / depth
                assert r.pixel_x == pytest.approx(px, rel=1e-6)
                assert r.height == pytest.approx(OPTIONS.robot.height * MM)
                assert r.confidence == 1.0
        for b in d.balls:
            balls += 1
            assert (b.x, b.y, b.z) == pytest.approx(tuple(ball * MM), rel=1e-7)
    assert seen_yellow == seen_blue == set(range(ROBOTS_PER_TEAM))
    assert balls >= 1


def test_referee_packets_built_once_per_command_are_those_built_anew():
    import copy

    from fkmujoco.ssl.referee import RefereeState

    R = m.Referee
    ref = RefereeState("network", "fkmujoco combined")
    t = 0.0
    for step in range(40):
        if step % 7 == 0:
            ref.issue(R.STOP, t, designated=(2.5, 1.5), next_command=R.DIRECT_FREE_YELLOW)
        if step % 7 == 3:
            ref.issue(R.DIRECT_FREE_YELLOW, t, designated=(2.5, 1.5), deadline=t + 10.0)
        if step == 20:
            ref.score["yellow"] += 1  # a goal, without a new command yet
        t += 0.1
        fresh = copy.deepcopy(ref)
        fresh._message = None
        assert ref.packet(t, step) == fresh.packet(t, step), step
    assert m.parse(R, ref.packet(t, 99)).yellow.score == 1
