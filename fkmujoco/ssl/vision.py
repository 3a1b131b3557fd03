"""SSL-Vision packets of the simulated world: detection frames and the geometry.

Four cameras look straight down on the four quadrants of the field, as in grSim; each
sees its quadrant and :data:`~fkmujoco.ssl.realism.CAMERA_OVERLAP` beyond the centre
lines, and sends its own ``SSL_DetectionFrame`` every frame (all four with the same
``frame_number`` and ``t_capture``: a client merges them). Positions are millimetres
and orientations radians in the field frame, which is SSL-Vision's (x along the field,
the blue team's goal at +x). Times are simulation time in seconds. Pixel coordinates
are those of an ideal pinhole camera (no distortion) at the camera's derived position in
the geometry packet.

The geometry (``SSL_GeometryData``, in a packet of its own every
:data:`GEOMETRY_INTERVAL` frames and in the first) carries the field, its markings, the
cameras, and the straight-kick ball model (``SSL_BallModelStraightTwoPhase``) as this
physics produces it: read off two simulated kicks by the physics report's own
measurement (``fkmujoco physics``, :func:`fkmujoco.physics.studies.study_rollout`), not
the parameters' nominal values.
"""

from __future__ import annotations

import functools
import math
import struct
from dataclasses import dataclass

import numpy as np

from fkmujoco.constants import CONTROL_HZ, ROBOTS_PER_TEAM
from fkmujoco.physics.scene import SceneOptions
from fkmujoco.ssl import messages, wire
from fkmujoco.ssl.realism import Realism

GEOMETRY_INTERVAL = CONTROL_HZ
"""Frames between geometry packets (one a second)."""
CAMERA_HEIGHT = 4.0
"""m above the carpet."""
FOCAL_LENGTH = 800.0
"""px, of the ideal pinhole cameras (1280 x 1024 px images)."""
IMAGE_SIZE = (1280, 1024)
MM = 1000.0


@dataclass(frozen=True)
class Camera:
    """One quadrant camera: its id, position (m) and which quadrant (signs of x, y)."""

    id: int
    x: float
    y: float
    z: float
    sx: int
    sy: int

    def sees(self, x: np.ndarray, y: np.ndarray, overlap: float) -> np.ndarray:
        return (self.sx * x > -overlap) & (self.sy * y > -overlap)

    def pixels(self, x: np.ndarray, y: np.ndarray, z: np.ndarray) -> tuple:
        """Pixel coordinates of points (m) in this camera's image."""
        depth = self.z - z
        u = IMAGE_SIZE[0] / 2 + FOCAL_LENGTH * (x - self.x) / depth
        v = IMAGE_SIZE[1] / 2 - FOCAL_LENGTH * (y - self.y) / depth
        return u, v


def cameras(options: SceneOptions) -> tuple[Camera, ...]:
    """The four quadrant cameras, in grSim's order (0: +x +y, 1: +x -y, 2: -x -y,
    3: -x +y), each above the middle of its quadrant."""
    f = options.field
    signs = ((1, 1), (1, -1), (-1, -1), (-1, 1))
    return tuple(
        Camera(i, sx * f.length / 4, sy * f.width / 4, CAMERA_HEIGHT, sx, sy)
        for i, (sx, sy) in enumerate(signs)
    )


@functools.lru_cache(maxsize=4)
def measured_ball_model(options: SceneOptions) -> tuple[float, float, float]:
    """(acc_slide, acc_roll, k_switch) of this physics' straight kicks: the means of the
    physics report's 3 and 5 m/s roll-outs (accelerations negative, as the league's
    message has them). About half a second, once per process and scene."""
    from dataclasses import replace

    from fkmujoco.constants import FIELD_2015
    from fkmujoco.physics.studies import study_rollout

    # the roll-out is the ball's and the carpet's: measured on the 2015 field, whose
    # run-off holds the study's parked robots
    items = {i.name: i.value for i in study_rollout(replace(options, field=FIELD_2015)).items}
    speeds = (3, 5)
    slide = np.mean([items[f"rollout_{v}_sliding_decel"] for v in speeds])
    roll = np.mean([items[f"rollout_{v}_rolling_decel"] for v in speeds])
    switch = np.mean([items[f"rollout_{v}_switch_ratio"] for v in speeds])
    return -float(slide), -float(roll), float(switch)


def _line(size, name: str, p1, p2, thickness: float, kind: str | None = None) -> None:
    seg = size.field_lines.add(name=name, thickness=thickness * MM)
    seg.p1.x, seg.p1.y = p1[0] * MM, p1[1] * MM
    seg.p2.x, seg.p2.y = p2[0] * MM, p2[1] * MM
    if kind is not None:
        seg.type = messages.enum_value("SSL_FieldShapeType", kind)


def _arc(size, name: str, centre, radius: float, a1: float, a2: float, t: float, kind=None):
    arc = size.field_arcs.add(name=name, radius=radius * MM, a1=a1, a2=a2, thickness=t * MM)
    arc.center.x, arc.center.y = centre[0] * MM, centre[1] * MM
    if kind is not None:
        arc.type = messages.enum_value("SSL_FieldShapeType", kind)


def geometry_message(options: SceneOptions, ball_model: tuple[float, float, float]):
    """The ``SSL_GeometryData`` of the scene (field, markings, cameras, ball model)."""
    f, robot, ball = options.field, options.robot, options.ball
    g = messages.SSL_GeometryData()
    size = g.field
    size.field_length = round(f.length * MM)
    size.field_width = round(f.width * MM)
    size.goal_width = round(f.goal_width * MM)
    size.goal_depth = round(f.goal_depth * MM)
    size.boundary_width = round(f.runoff * MM)
    size.boundary_width_goal_line = round(f.runoff * MM)
    size.center_circle_radius = round(f.center_circle_radius * MM)
    size.line_thickness = round(f.line_width * MM)
    size.goal_height = round(f.goal_height * MM)
    size.ball_radius = ball.radius * MM
    size.max_robot_radius = robot.radius * MM
    hx, hy, t = f.half_length, f.half_width, f.line_width
    _line(size, "TopTouchLine", (-hx, hy), (hx, hy), t, "TopTouchLine")
    _line(size, "BottomTouchLine", (-hx, -hy), (hx, -hy), t, "BottomTouchLine")
    _line(size, "LeftGoalLine", (-hx, -hy), (-hx, hy), t, "LeftGoalLine")
    _line(size, "RightGoalLine", (hx, -hy), (hx, hy), t, "RightGoalLine")
    _line(size, "HalfwayLine", (0.0, -hy), (0.0, hy), t, "HalfwayLine")
    _line(size, "CenterLine", (-hx, 0.0), (hx, 0.0), t, "CenterLine")
    _arc(size, "CenterCircle", (0, 0), f.center_circle_radius, 0.0, 2 * math.pi, t, "CenterCircle")
    if f.defense_area == "rectangle":
        d, w = f.defense_depth, f.defense_width / 2
        size.penalty_area_depth = round(d * MM)
        size.penalty_area_width = round(f.defense_width * MM)
        _line(size, "LeftPenaltyStretch", (-hx + d, -w), (-hx + d, w), t, "LeftPenaltyStretch")
        _line(size, "RightPenaltyStretch", (hx - d, -w), (hx - d, w), t, "RightPenaltyStretch")
        for name, p1, p2 in (
            ("LeftFieldLeftPenaltyStretch", (-hx, w), (-hx + d, w)),
            ("LeftFieldRightPenaltyStretch", (-hx, -w), (-hx + d, -w)),
            ("RightFieldLeftPenaltyStretch", (hx, -w), (hx - d, -w)),
            ("RightFieldRightPenaltyStretch", (hx, w), (hx - d, w)),
        ):
            _line(size, name, p1, p2, t, name)
    else:  # 2015: two quarter circles joined by a straight stretch
        r, s = f.defense_radius, f.defense_stretch / 2
        size.penalty_area_depth = round(r * MM)
        size.penalty_area_width = round((2 * r + f.defense_stretch) * MM)
        _line(size, "LeftPenaltyStretch", (-hx + r, -s), (-hx + r, s), t, "LeftPenaltyStretch")
        _line(size, "RightPenaltyStretch", (hx - r, -s), (hx - r, s), t, "RightPenaltyStretch")
        q = math.pi / 2
        _arc(size, "LeftFieldLeftPenaltyArc", (-hx, s), r, 0.0, q, t)
        _arc(size, "LeftFieldRightPenaltyArc", (-hx, -s), r, -q, 0.0, t)
        _arc(size, "RightFieldLeftPenaltyArc", (hx, -s), r, math.pi, 3 * q, t)
        _arc(size, "RightFieldRightPenaltyArc", (hx, s), r, q, math.pi, t)
    for cam in cameras(options):
        c = g.calib.add(
            camera_id=cam.id,
            focal_length=FOCAL_LENGTH,
            principal_point_x=IMAGE_SIZE[0] / 2,
            principal_point_y=IMAGE_SIZE[1] / 2,
            distortion=0.0,
            # looking straight down: a half turn about x (q0..q2 vector part, q3 scalar)
            q0=1.0,
            q1=0.0,
            q2=0.0,
            q3=0.0,
            tx=-cam.x * MM,
            ty=cam.y * MM,
            tz=cam.z * MM,
            derived_camera_world_tx=cam.x * MM,
            derived_camera_world_ty=cam.y * MM,
            derived_camera_world_tz=cam.z * MM,
            pixel_image_width=IMAGE_SIZE[0],
            pixel_image_height=IMAGE_SIZE[1],
        )
        del c
    slide, roll, switch = ball_model
    two = g.models.straight_two_phase
    two.acc_slide, two.acc_roll, two.k_switch = slide, roll, switch
    return g


class VisionEncoder:
    """Detection packets of one frame, one per camera, with a realism's noise and
    missed detections drawn from ``rng``.

    Every number a camera sends is an affine function of the world's coordinates
    (millimetres, the pinhole's pixels), the same operations in the same order as
    ``half_w + f * (x - cx) / depth``: one chain of numpy calls computes them all for
    the four cameras, as float32, into a byte store, and one gather through the
    :class:`~fkmujoco.ssl.wire.DetectionLayout` of the frame's sightings (which robots
    and whether the ball each camera sees; kept while they stay the same) gives the
    packets' bytes, the protobuf runtime's to the bit (:mod:`fkmujoco.ssl.wire`)."""

    MAX_LAYOUTS = 4096
    """Sightings kept (a few hundred in a long free-kick series)."""

    def __init__(self, options: SceneOptions, robot_height: float):
        self.options = options
        self.cameras = cameras(options)
        self.robot_height = robot_height * MM
        n_cam, n = len(self.cameras), 2 * ROBOTS_PER_TEAM
        self.n = n
        self.store = wire.Store(n_cam, n)
        self._bytes = np.zeros(self.store.size, dtype=np.uint8)
        self._bytes[self.store.constants :] = np.arange(256)
        self._values = self._bytes[: 4 * self.store.values].view("<f4")
        self._view = memoryview(self._bytes)  # for the header's bytes
        self._pack_times = struct.Struct("<dd").pack_into
        self._layouts: dict[tuple, wire.DetectionLayout] = {}
        # the source of each value: the world's numbers as [x (n), y (n), wrapped yaw
        # (n), ball x, y, z], one such row per camera when the cameras see noise apart
        self._width = 3 * n + 3
        bx, by, bz = 3 * n, 3 * n + 1, 3 * n + 2
        per = self.store.per_camera
        src = np.zeros((n_cam, per), dtype=np.intp)
        a, b, c = np.zeros((n_cam, per)), np.ones((n_cam, per)), np.ones((n_cam, per))
        d = np.full((n_cam, per), -0.0)  # x + -0.0 is x, -0.0 too
        half_w, half_h = IMAGE_SIZE[0] / 2, IMAGE_SIZE[1] / 2
        depth_robot = [cam.z - options.robot.height for cam in self.cameras]
        for k, cam in enumerate(self.cameras):
            # ball: x, y, z (mm), pixel x, pixel y (depth cam.z - ball z: per frame)
            src[k, :5] = (bx, by, bz, bx, by)
            b[k, :3] = MM
            a[k, 3:5] = (cam.x, cam.y)
            b[k, 3:5] = (FOCAL_LENGTH, -FOCAL_LENGTH)  # half_h - f * (y - cy) / depth
            d[k, 3:5] = (half_w, half_h)
            for i in range(n):
                j = 5 + 5 * i
                src[k, j : j + 5] = (i, n + i, 2 * n + i, i, n + i)
                b[k, j : j + 2] = MM
                a[k, j + 3 : j + 5] = (cam.x, cam.y)
                b[k, j + 3 : j + 5] = (FOCAL_LENGTH, -FOCAL_LENGTH)
                c[k, j + 3 : j + 5] = depth_robot[k]
                d[k, j + 3 : j + 5] = (half_w, half_h)
        self._src_shared = src.ravel()
        self._src_apart = (src + self._width * np.arange(n_cam)[:, None]).ravel()
        self._a, self._b, self._d = a.ravel(), b.ravel(), d.ravel()
        self._c = c.ravel()
        self._ball_depth = c[:, 3:5]  # a view: the ball's depth per camera, set per frame
        self._camera_z = np.array([[cam.z] for cam in self.cameras])
        self._work = np.empty(self._a.shape)
        self._signs = np.array([[[cam.sx, cam.sy]] for cam in self.cameras], dtype=float)
        self._robot_ids = tuple(i % ROBOTS_PER_TEAM for i in range(n))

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
        noisy = realism.robot_sigma > 0 or realism.heading_sigma > 0 or realism.ball_sigma > 0
        overlap = realism.camera_overlap
        n, n_cam = self.n, len(self.cameras)
        missing = realism.ball_missing
        if noisy or missing > 0:
            # per camera, in this order: robot, heading and ball noise, the missed ball
            rows, missed = [], []
            for _ in range(n_cam):
                p, b = pose, ball
                if noisy:
                    p = pose.copy()
                    p[:, :2] += rng.normal(0.0, realism.robot_sigma, size=(n, 2))
                    p[:, 2] += rng.normal(0.0, realism.heading_sigma, size=n)
                    b = ball.copy()
                    b[:2] += rng.normal(0.0, realism.ball_sigma, size=2)
                missed.append(missing > 0 and rng.random() < missing)
                rows.append((p, b))
        else:
            rows, missed = [(pose, ball)] * n_cam, [False] * n_cam
        if noisy:
            src = np.empty((n_cam, self._width))
            for k, (p, b) in enumerate(rows):
                src[k, :n], src[k, n : 2 * n], src[k, 3 * n :] = p[:, 0], p[:, 1], b
                src[k, 2 * n : 3 * n] = np.arctan2(np.sin(p[:, 2]), np.cos(p[:, 2]))
            index = self._src_apart
            xy = src[:, : 2 * n].reshape(n_cam, 2, n).transpose(0, 2, 1)
            balls = src[:, 3 * n :]
        else:
            yaw = pose[:, 2]
            src = np.concatenate(
                (pose[:, 0], pose[:, 1], np.arctan2(np.sin(yaw), np.cos(yaw)), ball)
            )
            index = self._src_shared
            xy = pose[:, :2]
            balls = ball[None, :]
        # within each camera's view along x and along y: (cameras, robots, 2), read as
        # the layout's key (the robots each camera sees follow from it and ``present``)
        inside = self._signs * xy > -overlap
        ball_seen = []
        for k, cam in enumerate(self.cameras):
            bx, by, _ = balls[k if noisy else 0].tolist()
            ball_seen.append(not missed[k] and cam.sx * bx > -overlap and cam.sy * by > -overlap)
        # the values: ((source - a) * b) / c + d, written as float32 into the store
        w = self._work
        np.subtract(self._camera_z, balls[:, 2:3], out=self._ball_depth)
        np.take(src.ravel(), index, out=w)
        np.subtract(w, self._a, out=w)
        np.multiply(w, self._b, out=w)
        np.divide(w, self._c, out=w)
        np.add(w, self._d, out=self._values)
        number = wire.varint(frame_number)
        fn = self.store.frame_number
        self._view[fn : fn + len(number)] = number
        self._pack_times(self._view, self.store.times, t_capture, t_sent)
        layout = self._layout(inside, present, tuple(ball_seen), len(number))
        raw = self._bytes[layout.index].tobytes()
        return [raw[a:b] for a, b in layout.spans]

    def _layout(self, inside: np.ndarray, present: np.ndarray, ball_seen: tuple, number: int):
        key = (inside.tobytes(), present.tobytes(), ball_seen, number)
        layout = self._layouts.get(key)
        if layout is None:
            if len(self._layouts) >= self.MAX_LAYOUTS:
                self._layouts.clear()
            seen = inside.all(axis=2) & present
            layout = wire.DetectionLayout(
                self.store,
                tuple(cam.id for cam in self.cameras),
                seen,
                ball_seen,
                number,
                self._robot_ids,
                confidence=1.0,
                robot_height=self.robot_height,
                yellow=ROBOTS_PER_TEAM,
            )
            self._layouts[key] = layout
        return layout


def geometry_packet(options: SceneOptions) -> bytes:
    """The serialized geometry-only ``SSL_WrapperPacket`` (measures the ball model on
    first use, see :func:`measured_ball_model`)."""
    w = messages.SSL_WrapperPacket()
    w.geometry.CopyFrom(geometry_message(options, measured_ball_model(options)))
    return w.SerializeToString()
