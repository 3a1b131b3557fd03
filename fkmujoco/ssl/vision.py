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

    A camera's packet is written byte by byte (:mod:`fkmujoco.ssl.wire`): a ``struct``
    call per detection, the numbers computed as the protobuf runtime's setters would
    have been given them (``half_w + f * (x - cx) / depth``, rounded to float32 by
    the packing as by the runtime). A test holds the bytes to the runtime's."""

    def __init__(self, options: SceneOptions, robot_height: float):
        self.options = options
        self.cameras = cameras(options)
        self.robot_height = robot_height * MM
        n = 2 * ROBOTS_PER_TEAM
        self._robot_prefix = [
            wire.robot_prefix(6 if i < ROBOTS_PER_TEAM else 7, i % ROBOTS_PER_TEAM, 1.0)
            for i in range(n)
        ]
        self._robot_suffix = wire.robot_suffix(self.robot_height)
        self._ball_prefix = wire.ball_prefix(1.0)
        self._camera_fields = [wire.camera_field(cam.id) for cam in self.cameras]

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
        lo = -overlap
        top = self.options.robot.height
        n = len(pose)
        start = wire.frame_start(frame_number, t_capture, t_sent)
        robot, prefix, suffix = wire.ROBOT.pack, self._robot_prefix, self._robot_suffix
        ball_entry, ball_prefix, Z = wire.BALL.pack, self._ball_prefix, wire.TAG_Z
        Y, YAW, PX, PY = wire.TAG_Y, wire.TAG_ORIENTATION, wire.TAG_PIXEL_X, wire.TAG_PIXEL_Y
        half_w, half_h, f = IMAGE_SIZE[0] / 2, IMAGE_SIZE[1] / 2, FOCAL_LENGTH
        alive = present.tolist()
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
            missed = realism.ball_missing > 0 and rng.random() < realism.ball_missing
            sx, sy, cx, cy = cam.sx, cam.sy, cam.x, cam.y
            parts = [start, self._camera_fields[k]]
            if not missed and sx * bx > -overlap and sy * by > -overlap:
                depth = cam.z - bz
                px, py = half_w + f * (bx - cx) / depth, half_h - f * (by - cy) / depth
                parts.append(
                    ball_entry(ball_prefix, bx * MM, Y, by * MM, Z, bz * MM, PX, px, PY, py)
                )
            depth = cam.z - top
            for i in range(n):
                xi = x[i]
                yi = y[i]
                if alive[i] and sx * xi > lo and sy * yi > lo:
                    parts.append(
                        robot(
                            prefix[i],
                            xi * MM,
                            Y,
                            yi * MM,
                            YAW,
                            yaw[i],
                            PX,
                            half_w + f * (xi - cx) / depth,
                            PY,
                            half_h - f * (yi - cy) / depth,
                            suffix,
                        )
                    )
            out.append(wire.wrapper_detection(b"".join(parts)))
        return out


def geometry_packet(options: SceneOptions) -> bytes:
    """The serialized geometry-only ``SSL_WrapperPacket`` (measures the ball model on
    first use, see :func:`measured_ball_model`)."""
    w = messages.SSL_WrapperPacket()
    w.geometry.CopyFrom(geometry_message(options, measured_ball_model(options)))
    return w.SerializeToString()
