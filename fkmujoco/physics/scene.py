"""Compose the MuJoCo scene: field, goals, walls, ball and 6 + 6 robots.

The split follows dm_control's soccer (pitch, ball, players): the robot is
one hand-written Menagerie-style file (``fkmujoco/models/ssl_robot.xml``) attached
twelve times with PyMJCF; the field is generated from
:class:`fkmujoco.constants.FieldGeometry` so that the 2015 field and the
current Division B field come from the same code; ``fkmujoco/models/ssl_field.xml``
is the composed 2015 scene written by ``fkmujoco scene`` (a test keeps it in
step with this builder).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from dm_control import mjcf

from fkmujoco.constants import (
    BALL,
    BROADCAST_CAMERA,
    FIELD_2015,
    PHYSICS_DT,
    ROBOT,
    ROBOTS_PER_TEAM,
    TEAM_RGBA,
    TEAMS,
    BallParams,
    FieldGeometry,
    RobotParams,
)

MODELS_DIR = Path(__file__).resolve().parents[1] / "models"
ROBOT_XML = MODELS_DIR / "ssl_robot.xml"
SCENE_XML = MODELS_DIR / "ssl_field.xml"

# Contact bits (see fkmujoco/models/ssl_robot.xml): 1 static world, 2 ball-facing robot
# parts, 4 ball, 8 robot hull against robots and walls.
_WORLD, _ROBOT_BALL, _BALL, _ROBOT_HULL = 1, 2, 4, 8

_LINE_RGBA = (1.0, 1.0, 1.0, 1.0)
_WALL_RGBA = (0.1, 0.1, 0.1, 1.0)
_GOAL_RGBA = (0.85, 0.85, 0.85, 1.0)
_LINE_Z = 0.0005

# the broadcast camera (constants.BROADCAST_CAMERA): a television view from the halfway
# line, 7.4 m behind the near touch line and 5 m up, aimed at (0, 0.35, 0) with a 45 deg
# vertical field of view, so that a 16:9 picture holds the field of play, both goals and
# the run-off (its near corners just cut)
_BROADCAST_POS = (0.0, -7.4, 5.0)
_BROADCAST_TARGET = (0.0, 0.35, 0.0)


@dataclass(frozen=True)
class SceneOptions:
    field: FieldGeometry = FIELD_2015
    robot: RobotParams = ROBOT
    ball: BallParams = BALL
    timestep: float = PHYSICS_DT
    robots_per_team: int = ROBOTS_PER_TEAM
    solver: str = "CG"
    """CG: it solves the same (primal) problem as Newton, and the physics report
    comes out as Newton's to 3-4 digits, without Newton's dense 66-dof
    factorisation; with a few contacts active it converges in 1-2 iterations
    and is 10 % cheaper a step than PGS (the dual solver, used before; its
    kicks hop less but its roll-out and kick response differ from Newton's).
    The kicker tables in ``fkmujoco/data/kicker_calibration.json`` are fitted for this solver."""


def _look_at(pos, target) -> list[float]:
    """MJCF ``xyaxes`` of a camera at ``pos`` looking at ``target`` with the image's x axis
    along the field's +x (the attacked goal on the right) and no roll; ``target`` must lie
    straight ahead (the same x as ``pos``), so that the image's x axis is the field's."""
    if target[0] != pos[0]:
        raise ValueError(f"camera target {target} is not straight ahead of {pos}")
    fx, fy, fz = (t - p for t, p in zip(target, pos, strict=True))
    n = math.sqrt(fx * fx + fy * fy + fz * fz)
    fx, fy, fz = fx / n, fy / n, fz / n
    # image y = (camera's -forward) x (image x = field +x), normalised
    ux, uy, uz = 0.0, -fz, fy
    m = math.hypot(uy, uz)
    return [1.0, 0.0, 0.0, ux, round(uy / m, 6), round(uz / m, 6)]


def robot_name(team: str, index: int) -> str:
    """Namespace of robot ``index`` of ``team`` in the composed model."""
    return f"{team}{index}"


def _segment_box(p0, p1, width, z=_LINE_Z, height=0.0005):
    """Vertices (8, 3) and triangles (12, 3) of a line on the carpet from ``p0`` to ``p1``:
    a flat box ``width`` wide, its ends squared off half a width beyond the points."""
    (x0, y0), (x1, y1) = p0, p1
    length = math.hypot(x1 - x0, y1 - y0)
    ux, uy = (x1 - x0) / length, (y1 - y0) / length
    hl, hw = length / 2 + width / 2, width / 2
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    verts = []
    for zz in (z - height, z + height):
        for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            verts.append((cx + a * hl * ux - b * hw * uy, cy + a * hl * uy + b * hw * ux, zz))
    faces = [
        (0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7),  # bottom, top
        (0, 1, 5), (0, 5, 4), (1, 2, 6), (1, 6, 5),
        (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7),
    ]  # fmt: skip
    return verts, faces


def _line_segments(f: FieldGeometry) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Every straight piece of the field markings: boundary, halfway line, centre
    circle (24 chords) and the two defense-area outlines."""
    hx, hy = f.half_length, f.half_width

    def chain(points):
        return [(points[i], points[i + 1]) for i in range(len(points) - 1)]

    n = 24
    r = f.center_circle_radius
    circle = [
        (r * math.cos(2 * math.pi * i / n), r * math.sin(2 * math.pi * i / n)) for i in range(n + 1)
    ]
    segments = chain([(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy), (-hx, -hy)])
    segments.append(((0.0, -hy), (0.0, hy)))
    segments += chain(circle)
    for side in (1, -1):
        segments += chain(_defense_area_outline(f, side))
    return segments


def _add_lines(root: mjcf.RootElement, f: FieldGeometry) -> None:
    """The field markings as one static mesh just above the carpet.

    One visual geom, not a site or geom per segment: 63 line sites cost 4 %
    of a physics step in the kinematics (sites are posed every step), and
    line geoms would enter the broad phase. The mesh is written into the MJCF
    (no texture file), so the composed scene stays one self-contained file.
    """
    verts, faces = [], []
    for p0, p1 in _line_segments(f):
        v, t = _segment_box(p0, p1, f.line_width)
        faces += [tuple(len(verts) + k for k in tri) for tri in t]
        verts += v
    root.asset.add(
        "mesh",
        name="field_lines",
        vertex=[c for v in verts for c in v],
        face=[k for t in faces for k in t],
    )
    root.worldbody.add(
        "geom",
        name="field_lines",
        type="mesh",
        mesh="field_lines",
        contype=0,
        conaffinity=0,
        group=2,
        rgba=_LINE_RGBA,
    )


def _defense_area_outline(f: FieldGeometry, side: int) -> list[tuple[float, float]]:
    gx = side * f.half_length
    if f.defense_area == "quarter_circles":
        r, half = f.defense_radius, f.defense_stretch / 2
        pts = []
        n = 8
        for i in range(n + 1):  # left arc from the goal line to the front
            a = math.pi / 2 * (1 - i / n)
            pts.append((gx - side * r * math.cos(a), half + r * math.sin(a)))
        for i in range(n + 1):
            a = math.pi / 2 * i / n
            pts.append((gx - side * r * math.cos(a), -half - r * math.sin(a)))
        return pts
    d, hw = f.defense_depth, f.defense_width / 2
    return [(gx, hw), (gx - side * d, hw), (gx - side * d, -hw), (gx, -hw)]


def _build_field(root: mjcf.RootElement, f: FieldGeometry, ball: BallParams) -> None:
    wb = root.worldbody
    outer_x = f.half_length + f.runoff
    outer_y = f.half_width + f.runoff
    root.asset.add(
        "texture",
        name="carpet",
        type="2d",
        builtin="flat",
        rgb1=[0.16, 0.42, 0.16],
        width=64,
        height=64,
    )
    root.asset.add("material", name="carpet", texture="carpet")
    floor = wb.add(
        "geom",
        name="floor",
        type="plane",
        size=[outer_x, outer_y, 0.05],
        material="carpet",
        contype=0,
        conaffinity=0,
        group=0,
    )
    _add_lines(root, f)

    # boundary walls and goals: static bodies of their own, not world geoms. MuJoCo
    # pairs every collidable body with the world body without a broadphase test, so
    # world geoms go through the midphase against every robot and the ball at every
    # step; a static body's bounding box goes through sweep-and-prune instead, and a
    # wall is only tested against what is near it (11 % of a step, 31.7 -> 28.2 us).
    t, h = f.wall_thickness, f.wall_height
    for name, pos, size in (
        ("wall_north", (0, outer_y + t / 2), (outer_x + t, t / 2)),
        ("wall_south", (0, -outer_y - t / 2), (outer_x + t, t / 2)),
        ("wall_east", (outer_x + t / 2, 0), (t / 2, outer_y)),
        ("wall_west", (-outer_x - t / 2, 0), (t / 2, outer_y)),
    ):
        wb.add("body", name=name).add(
            "geom",
            name=name,
            type="box",
            size=[size[0], size[1], h / 2],
            pos=[pos[0], pos[1], h / 2],
            contype=_WORLD,
            conaffinity=0,
            rgba=_WALL_RGBA,
            group=1,
        )

    # goals: side walls (their front ends are the posts), back wall, crossbar
    gt, gd, gh = f.goal_wall_thickness, f.goal_depth, f.goal_wall_height
    gw = f.goal_width / 2
    for side, tag in ((1, "right"), (-1, "left")):
        gx = side * f.half_length
        depth_c = gx + side * (gd + gt) / 2
        goal = wb.add("body", name=f"goal_{tag}")
        for s, lr in ((1, "l"), (-1, "r")):
            goal.add(
                "geom",
                name=f"goal_{tag}_side_{lr}",
                type="box",
                size=[(gd + gt) / 2, gt / 2, gh / 2],
                pos=[depth_c, s * (gw + gt / 2), gh / 2],
                contype=_WORLD,
                conaffinity=0,
                rgba=_GOAL_RGBA,
                group=1,
            )
        goal.add(
            "geom",
            name=f"goal_{tag}_back",
            type="box",
            size=[gt / 2, gw + gt, gh / 2],
            pos=[gx + side * (gd + gt / 2), 0, gh / 2],
            contype=_WORLD,
            conaffinity=0,
            rgba=_GOAL_RGBA,
            group=1,
        )
        goal.add(
            "geom",
            name=f"goal_{tag}_crossbar",
            type="box",
            size=[gt / 2, gw + gt, 0.005],
            pos=[gx + side * gt / 2, 0, f.goal_height + 0.005],
            contype=_WORLD,
            conaffinity=0,
            rgba=_GOAL_RGBA,
            group=1,
        )

    # the ball: a free body; its carpet contact is an explicit condim-6 pair
    ball_body = wb.add("body", name="ball", pos=[0, 0, ball.radius])
    ball_body.add("freejoint", name="ball")
    inertia = ball.inertia_factor * ball.mass * ball.radius**2
    ball_body.add("inertial", pos=[0, 0, 0], mass=ball.mass, diaginertia=[inertia] * 3)
    ball_geom = ball_body.add(
        "geom",
        name="ball",
        type="sphere",
        size=[ball.radius],
        rgba=[1.0, 0.45, 0.0, 1.0],
        contype=_BALL,
        conaffinity=_WORLD | _ROBOT_BALL,
        condim=3,
        friction=list(ball.wall_friction),
        solref=list(ball.solref),
        priority=ball.priority,
        density=0,
    )
    root.contact.add(
        "pair",
        name="ball_floor",
        geom1=ball_geom,
        geom2=floor,
        condim=6,
        friction=[
            ball.sliding_friction,
            ball.sliding_friction,
            ball.torsional_friction,
            ball.rolling_friction,
            ball.rolling_friction,
        ],
        solimp=list(ball.floor_solimp),
    )


def _robot_model(team: str, index: int, robot: RobotParams) -> mjcf.RootElement:
    model = mjcf.from_path(str(ROBOT_XML))
    model.model = robot_name(team, index)
    # actuator limits come from constants, so the limits live in one place
    force = robot.wheel_force_max
    for i in range(1, len(robot.wheel_angles_deg) + 1):
        act = model.find("actuator", f"wheel{i}")
        act.kv = robot.wheel_kv
        # the firmware enforces the motor limits; these bounds only catch a runaway
        act.forcerange = [-1.5 * force, 1.5 * force]
        act.ctrlrange = [-2 * robot.wheel_speed_max, 2 * robot.wheel_speed_max]
    model.find("geom", "shell").rgba = TEAM_RGBA[team]
    return model


def build_scene(options: SceneOptions | None = None) -> mjcf.RootElement:
    """The whole world as a PyMJCF tree (call ``.to_xml_string()`` or compile)."""
    o = options or SceneOptions()
    root = mjcf.RootElement(model=f"ssl_field_{o.field.name}")
    root.compiler.angle = "degree"  # as in ssl_robot.xml; PyMJCF needs one convention
    root.option.timestep = o.timestep
    root.option.integrator = "implicitfast"
    root.option.cone = "elliptic"
    root.option.solver = o.solver
    root.option.iterations = 20
    root.option.ls_iterations = 10
    root.visual.headlight.ambient = [0.5, 0.5, 0.5]
    root.visual.__getattr__("global").offwidth = 1280
    root.visual.__getattr__("global").offheight = 720
    root.worldbody.add("light", name="sun", pos=[0, 0, 6], dir=[0, 0, -1], directional=True)
    root.worldbody.add(
        "camera", name="overview", pos=[0, -7.5, 7.0], xyaxes=[1, 0, 0, 0, 0.68, 0.73]
    )
    root.worldbody.add(
        "camera",
        name=BROADCAST_CAMERA,
        pos=list(_BROADCAST_POS),
        xyaxes=_look_at(_BROADCAST_POS, _BROADCAST_TARGET),
        fovy=45,
    )
    _build_field(root, o.field, o.ball)
    ball = root.find("geom", "ball")
    for team in TEAMS:
        for i in range(o.robots_per_team):
            robot = _robot_model(team, i, o.robot)
            root.attach(robot)
            # who touches the ball, evaluated in C at every physics step: a
            # 2 ms rebound falls between two 60 Hz frames, and scanning
            # mjData.contact from Python every substep costs a third of a step
            root.sensor.add(
                "contact",
                name=f"touch_{robot_name(team, i)}",
                subtree1=robot.find("body", "base"),
                geom2=ball,
                data="found",
                num=1,
            )
    return root


def scene_xml(options: SceneOptions | None = None) -> str:
    """The composed scene as one self-contained MJCF string (mesh inlined)."""
    return build_scene(options).to_xml_string(precision=6, zero_threshold=1e-12)
