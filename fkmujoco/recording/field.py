"""The field drawn once, statically, so every frame of a recording shows it.

Geometry comes from :class:`fkmujoco.constants.FieldGeometry` (the same
dimensions the physics scene is built from) so the drawing cannot drift from
the simulated field. The outline helpers return plain arrays and are tested
on their own.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import rerun as rr

from fkmujoco.constants import FIELD_2015, TEAM_RGBA, FieldGeometry

LINE_Z = 0.002
"""Lines sit just above the carpet so the renderer never z-fights them."""
CARPET_RGBA = (32, 110, 48, 255)
LINE_RGBA = (245, 245, 245, 255)
WALL_RGBA = (40, 40, 40, 255)


def rgba8(rgba: tuple[float, ...]) -> tuple[int, int, int, int]:
    """Float 0..1 colours (constants.TEAM_RGBA) as the 8-bit colours Rerun stores."""
    return tuple(int(round(255 * c)) for c in rgba)  # type: ignore[return-value]


def _arc(cx: float, cy: float, r: float, a0: float, a1: float, n: int = 24) -> np.ndarray:
    a = np.linspace(a0, a1, n)
    return np.stack([cx + r * np.cos(a), cy + r * np.sin(a)], axis=-1)


def defense_area_outline(field: FieldGeometry = FIELD_2015, side: int = 1) -> np.ndarray:
    """The defense-area line of the goal at ``side`` as one (N, 2) polyline.

    Runs from the goal line at y > 0 to the goal line at y < 0, following
    the same shape :func:`fkmujoco.geometry.distance_to_defense_area` tests.
    """
    gx = side * field.half_length
    if field.defense_area == "quarter_circles":
        h, r = field.defense_stretch / 2, field.defense_radius
        # drawn for the +x goal, then mirrored: the arcs bulge into the field
        upper = _arc(field.half_length, h, r, math.pi / 2, math.pi)
        lower = _arc(field.half_length, -h, r, math.pi, 1.5 * math.pi)
        outline = np.concatenate([upper, lower])
        outline[:, 0] *= side
        return outline
    w, d = field.defense_width / 2, field.defense_depth
    xin = gx - side * d
    return np.array([(gx, w), (xin, w), (xin, -w), (gx, -w)])


def field_line_strips(field: FieldGeometry = FIELD_2015) -> list[np.ndarray]:
    """Every painted line of the field as (N, 2) polylines."""
    hl, hw = field.half_length, field.half_width
    boundary = np.array([(-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw), (-hl, -hw)])
    halfway = np.array([(0.0, -hw), (0.0, hw)])
    centre = _arc(0.0, 0.0, field.center_circle_radius, 0.0, 2 * math.pi, 64)
    mark = _arc(0.0, 0.0, 0.02, 0.0, 2 * math.pi, 12)
    return [
        boundary,
        halfway,
        centre,
        mark,
        defense_area_outline(field, 1),
        defense_area_outline(field, -1),
    ]


def goal_boxes(field: FieldGeometry = FIELD_2015, side: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Centres and half-sizes (3, 3 each) of the back wall and the two side walls."""
    gx = side * field.half_length
    t, d, h = field.goal_wall_thickness, field.goal_depth, field.goal_wall_height
    hw = field.goal_width / 2
    centres = np.array(
        [
            (gx + side * (d + t / 2), 0.0, h / 2),
            (gx + side * d / 2, hw + t / 2, h / 2),
            (gx + side * d / 2, -(hw + t / 2), h / 2),
        ]
    )
    half = np.array(
        [(t / 2, hw + t, h / 2), (d / 2 + t / 2, t / 2, h / 2), (d / 2 + t / 2, t / 2, h / 2)]
    )
    return centres, half


def boundary_wall_boxes(field: FieldGeometry = FIELD_2015) -> tuple[np.ndarray, np.ndarray]:
    """Centres and half-sizes (4, 3 each) of the walls around the run-off."""
    ox = field.half_length + field.runoff
    oy = field.half_width + field.runoff
    t, h = field.wall_thickness, field.wall_height
    centres = np.array(
        [
            (ox + t / 2, 0, h / 2),
            (-(ox + t / 2), 0, h / 2),
            (0, oy + t / 2, h / 2),
            (0, -(oy + t / 2), h / 2),
        ]
    )
    half = np.array(
        [
            (t / 2, oy + t, h / 2),
            (t / 2, oy + t, h / 2),
            (ox + t, t / 2, h / 2),
            (ox + t, t / 2, h / 2),
        ]
    )
    return centres, half


@functools.cache
def field_archetypes(field: FieldGeometry = FIELD_2015) -> tuple[tuple[str, object], ...]:
    """(entity name, archetype) pairs of the field, built once per geometry.

    Cached because converting them to Arrow costs more than logging them,
    and every episode recording of a study draws the same field.
    The goal at +x (attacked by yellow) is drawn in the defending blue, the
    other in yellow, so the direction of attack reads at a glance.
    """
    ox = field.half_length + field.runoff
    oy = field.half_width + field.runoff
    parts: list[tuple[str, object]] = [
        (
            "carpet",
            rr.Boxes3D(
                centers=[(0.0, 0.0, -0.005)],
                half_sizes=[(ox, oy, 0.005)],
                colors=[CARPET_RGBA],
                fill_mode="solid",
            ),
        )
    ]
    strips = [np.column_stack([s, np.full(len(s), LINE_Z)]) for s in field_line_strips(field)]
    parts.append(("lines", rr.LineStrips3D(strips, radii=field.line_width / 2, colors=LINE_RGBA)))
    for side, team in ((1, "blue"), (-1, "yellow")):
        centres, half = goal_boxes(field, side)
        parts.append(
            (
                "goal_attacked" if side > 0 else "goal_own",
                rr.Boxes3D(
                    centers=centres,
                    half_sizes=half,
                    colors=rgba8(TEAM_RGBA[team]),
                    fill_mode="solid",
                ),
            )
        )
    centres, half = boundary_wall_boxes(field)
    parts.append(
        ("walls", rr.Boxes3D(centers=centres, half_sizes=half, colors=WALL_RGBA, fill_mode="solid"))
    )
    return tuple(parts)


def log_field(
    rec: rr.RecordingStream, field: FieldGeometry = FIELD_2015, root: str = "/world/field"
) -> None:
    """Log carpet, lines, goals and walls under ``root``, statically."""
    for name, arch in field_archetypes(field):
        rec.log(f"{root}/{name}", arch, static=True)
