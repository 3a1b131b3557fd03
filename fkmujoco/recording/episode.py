"""One finished episode as a Rerun recording (``.rrd``) a user opens offline.

Everything per frame goes through prebuilt chunks, one per entity, because
per-frame ``rr.log`` costs tens of milliseconds for a 600-frame episode, more
than the 5 % of an episode's wall time that recording may take (see
:mod:`fkmujoco.recording.bench`). Things that never change (field, colours,
sizes, the JSON document) are logged once, statically; what becomes true during
the episode (the plan's targets, the pass line, the outcome) is logged on the
timeline at the moment it does, so the viewer never shows the future.

What is the same in every episode (the blueprint, the field, the styles) is
turned into Rerun chunks once per process and re-sent to each file (with
fresh chunk ids): building the blueprint and the static archetypes again
for every episode cost more than half of the writer's time.
"""

from __future__ import annotations

import functools
import json
import math
import tempfile
import uuid
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from rerun.chunk import Chunk, RrdReader

from fkmujoco.constants import (
    BALL,
    FIELD_2015,
    ROBOT,
    ROBOTS_PER_TEAM,
    TEAM_RGBA,
    FieldGeometry,
)
from fkmujoco.errors import UserError
from fkmujoco.files import atomic_path
from fkmujoco.provenance import environment
from fkmujoco.recording import layout as L
from fkmujoco.recording.field import field_archetypes, rgba8
from fkmujoco.recording.labels import EYE, LABEL_Z, LOOK_AT, label_anchors, label_half_width
from fkmujoco.state import EpisodeTrace, Event

TRAIL_FRAMES = 30
"""Half a second of ball trail: enough to see a pass's direction and curve."""
BALL_RGBA = (255, 120, 0, 255)
ROLE_RGBA = {
    "goalie": (150, 60, 200, 255),
    "interceptor": (220, 40, 40, 255),
    "blocker": (255, 150, 40, 255),
    "marker": (40, 200, 220, 255),
    "kicker": (255, 255, 255, 255),
    "receiver": (255, 60, 200, 255),
    "shooter": (255, 60, 200, 255),
}
OTHER_ROLE_RGBA = (150, 150, 150, 255)
EVENT_LEVEL = {
    "save": "WARN",
    "intercepted": "WARN",
    "out": "WARN",
    "timeout": "WARN",
    "violation": "ERROR",
}
KICK_KINDS = ("kick", "pass", "shot")


def robot_name(i: int) -> str:
    """ "Y0".."Y5" for yellow, "B0".."B5" for blue: the ids SSL vision reports."""
    return f"Y{i}" if i < ROBOTS_PER_TEAM else f"B{i - ROBOTS_PER_TEAM}"


def robot_colors(n: int) -> np.ndarray:
    """(n, 4) uint8 team colours in index order (yellow first)."""
    y, b = rgba8(TEAM_RGBA["yellow"]), rgba8(TEAM_RGBA["blue"])
    return np.array([y if i < ROBOTS_PER_TEAM else b for i in range(n)], dtype=np.uint8)


def role_color(role: str) -> tuple[int, int, int, int]:
    return ROLE_RGBA.get(role.split("#")[0], OTHER_ROLE_RGBA)


def to_jsonable(obj: Any) -> Any:
    """numpy scalars/arrays and tuples as plain JSON, so ``info`` round-trips."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def info_document(kind: str, payload: dict) -> str:
    """The JSON that ``inspect`` reads back (pretty, so it also reads well in the viewer)."""
    return json.dumps({"kind": kind, "format": L.FORMAT_VERSION, **payload}, indent=2)


def open_recording(
    path: str | Path, application_id: str, blueprint: rrb.Blueprint | PrebuiltBlueprint
):
    """A stream saving to ``path``; a bad path is the user's error, not a traceback.
    The callers write to a temporary ``path`` renamed into place when the stream is
    finished (:func:`fkmujoco.files.atomic_path`)."""
    path = Path(path)
    _check_target(path)
    rec = rr.RecordingStream(application_id, recording_id=uuid.uuid4())
    # wall-clock timelines would only clutter the time panel: sim_time/frame/kick say it all
    rec.set_log_tick_enabled(False)
    rec.set_log_time_enabled(False)
    rec.save(path, default_blueprint=blueprint)
    rec.send_property(L.ENVIRONMENT_PROPERTY, environment_values())
    return rec


def _check_target(path: Path) -> None:
    if not path.parent.exists():
        raise UserError(f"cannot write recording {path}: folder {path.parent} does not exist")
    if path.is_dir():
        raise UserError(f"cannot write recording {path}: it is a folder")


@functools.cache
def environment_values() -> rr.AnyValues:
    """:func:`fkmujoco.provenance.environment` as one recording property, a string a
    field (``python``, ``cpu``, ``platform``, ``commit`` and one per package), so
    the viewer's recording panel and ``inspect`` show which build wrote the file.
    Built once per process, as the environment does not change while it runs."""
    env = environment()
    fields = {k: str(env[k]) for k in L.ENVIRONMENT_FIELDS}
    fields.update({str(name): str(v) for name, v in dict(env["packages"]).items()})  # type: ignore[call-overload]
    return rr.AnyValues(**fields)


def fresh(chunks: Iterable[Chunk]) -> list[Chunk]:
    """Copies of cached chunks with new chunk ids (row ids and data unchanged).

    Two files then never share a chunk id, as they would not had each been
    logged anew; a copy costs about a microsecond.
    """
    return [c.with_entity_path(c.entity_path) for c in chunks]


def static_chunk(entity: str, archetype: Any) -> Chunk:
    """What ``rec.log(entity, archetype, static=True)`` stores, as one ready chunk."""
    batches = archetype.as_component_batches()
    return Chunk.from_columns(entity, [], [b.partition([len(b.as_arrow_array())]) for b in batches])


class PrebuiltBlueprint:
    """A blueprint turned into its chunks once, to be sent with many recordings.

    It stands in for the blueprint where Rerun takes a ``BlueprintLike``
    (``RecordingStream.save(default_blueprint=...)``): Rerun converts a
    blueprint by calling ``to_blueprint()._log_to_stream(stream)`` on a
    fresh blueprint stream, and this one sends the chunks that the real
    blueprint logged, read back from ``Blueprint.save``, so the file holds
    the same blueprint data. Converting the real blueprint again for every
    file cost ~1.5 ms of Python per episode.
    """

    def __init__(self, blueprint: rrb.Blueprint, application_id: str = "fkmujoco") -> None:
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "blueprint.rbl"
            blueprint.save(application_id, path)
            reader = RrdReader(path)
            chunks = reader.stream(store=reader.blueprints()[0]).to_chunks()
        # the blueprint stream also stamps a wall-clock log_time the viewer never
        # reads (blueprints live on their own "blueprint" timeline): one column
        # per chunk less to encode
        self.chunks: Sequence[Chunk] = [
            Chunk.from_record_batch(c.to_record_batch().drop_columns(["log_time"]))[0]
            if "log_time" in c.timeline_names
            else c
            for c in chunks
        ]

    def to_blueprint(self) -> PrebuiltBlueprint:
        return self

    def _log_to_stream(self, stream: rr.RecordingStream) -> None:
        stream.send_chunks(fresh(self.chunks))


@functools.lru_cache(maxsize=8)
def prebuilt_blueprint(blueprint: rrb.Blueprint) -> PrebuiltBlueprint:
    """The chunks of ``blueprint`` (cached by identity, as blueprints are built once)."""
    return PrebuiltBlueprint(blueprint)


def up_to_cursor(timelines: Sequence[str] = (L.SIM_TIME, L.FRAME)) -> list[rrb.VisibleTimeRange]:
    """Everything from the start up to the time cursor, on each of ``timelines``:
    a plot then shows only what has happened by the moment on screen."""
    return [
        rrb.VisibleTimeRange(
            timeline,
            start=rrb.TimeRangeBoundary.infinite(),
            end=rrb.TimeRangeBoundary.cursor_relative(),
        )
        for timeline in timelines
    ]


@functools.cache
def episode_blueprint(playback_speed: float | None = None) -> rrb.Blueprint:
    """3D field beside the outcome (with the events so far) and the plots.

    The camera looks at the attacking half, where a free kick happens. The
    plots end at the time cursor; the outcome panel shows the Markdown summary
    (outcome first, then the events so far), not the JSON document. The
    ``/events`` text log stays in the file for a user's own views (Rerun's
    text-log view lists every row, the future ones too).
    """
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(
                origin=L.WORLD,
                name="field",
                line_grid=rrb.LineGrid3D(visible=False),
                eye_controls=rrb.EyeControls3D(position=EYE, look_target=LOOK_AT, eye_up=(0, 0, 1)),
            ),
            rrb.Vertical(
                rrb.TextDocumentView(origin=L.EPISODE_SUMMARY, name="outcome"),
                rrb.TimeSeriesView(
                    origin="/plots/ball", name="ball speed (m/s)", time_ranges=up_to_cursor()
                ),
                rrb.TimeSeriesView(
                    origin="/plots/robots", name="robot speeds (m/s)", time_ranges=up_to_cursor()
                ),
                row_shares=[4, 3, 3],
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline=L.SIM_TIME, playback_speed=playback_speed),
        collapse_panels=True,
    )


def _role_changes(roles: list[dict[int, str]]) -> list[int]:
    """Frames where any role differs from the frame before (always frame 0)."""
    out = [0]
    for k in range(1, len(roles)):
        if roles[k] != roles[k - 1]:
            out.append(k)
    return out


def event_time(trace: EpisodeTrace, *kinds: str) -> float | None:
    """When the first event of one of ``kinds`` happened (sim seconds), or None."""
    for e in trace.events:
        if e.kind in kinds:
            return float(e.t)
    return None


def _plan_moments(trace: EpisodeTrace) -> list[tuple[float, str, Any]]:
    """(sim time, entity, archetype) of the plan's marks, each at the moment it
    becomes true: the setup points at the start (the receivers' first orders),
    the targets and the moves to them once the receivers are sent on
    (``setup_reached``), the pass line once the pass is planned (``pass_planned``,
    or the pass itself in a trace without that event), to the chosen point."""
    points = trace.plan_points or {int(k): v for k, v in trace.info.get("plan_points", {}).items()}
    if not points:
        return []
    t0 = float(trace.t[0])
    ids = sorted(points)
    z = 0.01
    setup = np.array([(*points[i]["setup"], z) for i in ids], dtype=np.float32)
    target = np.array([(*points[i]["target"], z) for i in ids], dtype=np.float32)
    names = [robot_name(i) for i in ids]
    yellow = rgba8(TEAM_RGBA["yellow"])
    run = event_time(trace, "setup_reached")
    run = t0 if run is None else run
    out: list[tuple[float, str, Any]] = [
        (
            t0,
            f"{L.PLAN}/setup",
            rr.Points3D(
                setup,
                radii=0.04,
                colors=(255, 255, 255, 200),
                labels=[f"setup {n}" for n in names],
                show_labels=False,
            ),
        ),
        (
            run,
            f"{L.PLAN}/target",
            rr.Points3D(
                target,
                radii=0.05,
                colors=yellow,
                labels=[f"target {n}" for n in names],
                show_labels=False,
            ),
        ),
        (
            run,
            f"{L.PLAN}/moves",
            rr.LineStrips3D(
                np.stack([setup, target], axis=1), radii=0.008, colors=(255, 255, 255, 160)
            ),
        ),
    ]
    receiver = trace.info.get("receiver")
    ball = trace.info.get("ball")
    planned = event_time(trace, "pass_planned", "pass")
    if (
        receiver is not None
        and int(receiver) in points
        and ball is not None
        and planned is not None
    ):
        tgt = trace.info.get("pass_point") or points[int(receiver)]["target"]
        out.append(
            (
                planned,
                f"{L.PLAN}/pass",
                rr.LineStrips3D(
                    np.array([[(ball[0], ball[1], z), (tgt[0], tgt[1], z)]], dtype=np.float32),
                    radii=0.015,
                    colors=ROLE_RGBA["receiver"],
                    labels=[f"pass to {robot_name(int(receiver))}"],
                    show_labels=False,  # the outcome panel says it; clear of the robots' labels
                ),
            )
        )
    return out


def _seconds(t: float | None) -> str:
    return "?" if t is None else f"{t:.2f} s"


def event_line(e: Event) -> str:
    """One event as the log shows it: ``[kind] text (Y1)``."""
    return f"[{e.kind}] {e.text}" + (f" ({robot_name(e.robot)})" if e.robot is not None else "")


def episode_summaries(trace: EpisodeTrace) -> list[tuple[float, str]]:
    """(sim time, Markdown) of the outcome panel: what is known at each moment.

    The outcome heads it (``in play`` until it is decided), then the plan,
    defense, ball spot and seed, then every event so far, newest first, so the
    panel never shows what has not happened yet (Rerun's text-log view lists
    every row of the recording whatever the time cursor). Times are rounded to
    0.01 s; the full-precision result stays in the JSON document
    (``/episode/info``) that ``inspect`` reads.
    """
    info = trace.info
    t0, t_end = float(trace.t[0]), float(trace.t[-1])
    ball = info.get("ball")
    where = f"({float(ball[0]):.2f}, {float(ball[1]):.2f})" if ball is not None else "?"
    setting = (
        f"**{info.get('plan', '?')}** against **{info.get('defense', '?')}**, "
        f"ball at {where}, seed {info.get('seed', '?')}"
    )
    decided = info.get("outcome_time")
    decided = t_end if decided is None else min(float(decided), t_end)
    moments = sorted({t0, decided, *(float(e.t) for e in trace.events)})
    out = []
    for now in moments:
        if now >= decided and info.get("outcome") is not None:
            reward = info.get("reward")
            head = f"### {info['outcome']}, reward {reward:g}" if reward is not None else ""
            reason = info.get("reason")
            lines = [
                head or f"### {info['outcome']}",
                f"at {decided:.2f} s" + (f": {reason}" if reason else ""),
            ]
        else:
            lines = ["### in play"]
        lines += ["", setting, ""]
        so_far = [e for e in trace.events if float(e.t) <= now]
        lines += [f"- {float(e.t):.2f} s {event_line(e)}" for e in reversed(so_far)]
        out.append((now, "\n".join(lines).rstrip() + "\n"))
    return out


@functools.cache
def _static_archetypes(n: int) -> tuple[tuple[str, object], ...]:
    """Sizes, colours and series styles that never change, built once per robot count."""
    colors = robot_colors(n).astype(float)
    shade = np.array(
        [0.55 + 0.45 * (i % ROBOTS_PER_TEAM) / (ROBOTS_PER_TEAM - 1) for i in range(n)]
    )
    return (
        (L.WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP),
        (
            L.ROBOTS,
            rr.Cylinders3D(
                lengths=np.full(n, ROBOT.height),
                radii=np.full(n, ROBOT.radius),
                colors=robot_colors(n),
                fill_mode="solid",
                show_labels=False,  # drawn at /world/labels, placed apart
            ),
        ),
        (
            L.LABELS,
            rr.Points3D.from_fields(radii=0.001, colors=robot_colors(n), show_labels=True),
        ),
        (L.HEADING, rr.Arrows3D.from_fields(colors=(20, 20, 20, 255), radii=0.012)),
        (L.BALL, rr.Points3D.from_fields(radii=BALL.radius, colors=BALL_RGBA)),
        (L.TRAIL, rr.LineStrips3D.from_fields(radii=0.006, colors=(255, 160, 60, 200))),
        (
            L.ROLES,
            rr.Cylinders3D.from_fields(lengths=0.004, radii=ROBOT.radius + 0.05, fill_mode="solid"),
        ),
        (L.PLOT_BALL_SPEED, rr.SeriesLines(names="ball", colors=BALL_RGBA)),
        (
            L.PLOT_KICKS,
            rr.SeriesPoints(
                names="kick", colors=(220, 40, 40, 255), markers="diamond", marker_sizes=6
            ),
        ),
        (
            L.PLOT_ROBOT_SPEED,
            rr.SeriesLines(
                names=[robot_name(i) for i in range(n)],
                colors=np.column_stack([colors[:, :3] * shade[:, None], colors[:, 3]]).astype(
                    np.uint8
                ),
            ),
        ),
    )


@functools.cache
def _static_chunks(field: FieldGeometry, n: int) -> tuple[Chunk, ...]:
    """The field and the styles of ``n`` robots as chunks, built once per process."""
    parts = [(f"{L.FIELD}/{name}", arch) for name, arch in field_archetypes(field)]
    parts += _static_archetypes(n)
    return tuple(static_chunk(entity, arch) for entity, arch in parts)


def _frame_chunks(trace: EpisodeTrace) -> list[Chunk]:
    """All time-varying data, one chunk per entity (two for the robots: centres, labels).

    Arrays are handed over as contiguous float32, what Rerun stores, so it
    converts nothing; the time columns are built once and shared.
    """
    t = np.asarray(trace.t, dtype=float)
    n_t = len(t)
    pose = np.asarray(trace.robot_pose, dtype=float)
    n = pose.shape[1]
    frames = np.arange(n_t)
    times = [rr.TimeColumn(L.SIM_TIME, duration=t), rr.TimeColumn(L.FRAME, sequence=frames)]
    per_frame = np.full(n_t, n)
    out = []

    def add(entity, columns, indexes=times):
        out.append(Chunk.from_columns(entity, indexes, columns))

    centers = np.empty((n_t, n, 3), dtype=np.float32)
    centers[..., :2] = pose[..., :2]
    centers[..., 2] = ROBOT.height / 2
    add(L.ROBOTS, rr.Cylinders3D.columns(centers=centers.reshape(-1, 3)).partition(per_frame))

    yaw = pose[..., 2]
    origins = centers.copy()
    origins[..., 2] = ROBOT.height + 0.01
    vectors = np.zeros_like(origins)
    vectors[..., 0] = 1.4 * ROBOT.radius * np.cos(yaw)
    vectors[..., 1] = 1.4 * ROBOT.radius * np.sin(yaw)
    add(
        L.HEADING,
        rr.Arrows3D.columns(
            origins=origins.reshape(-1, 3), vectors=vectors.reshape(-1, 3)
        ).partition(per_frame),
    )

    ball = np.ascontiguousarray(trace.ball_pos, dtype=np.float32)
    add(L.BALL, rr.Points3D.columns(positions=ball))

    # fixed-length strips (early frames padded with the first position) take
    # rerun's numpy fast path; a list of ragged strips costs ~20 ms
    idx = np.maximum(frames[:, None] + np.arange(-TRAIL_FRAMES + 1, 1)[None], 0)
    add(L.TRAIL, rr.LineStrips3D.columns(strips=ball[idx]))

    vel = np.asarray(trace.ball_vel, dtype=float)
    ball_speed = np.hypot(vel[:, 0], vel[:, 1])
    add(L.PLOT_BALL_SPEED, rr.Scalars.columns(scalars=ball_speed))
    robot_speed = np.hypot(trace.robot_vel[..., 0], trace.robot_vel[..., 1])
    add(
        L.PLOT_ROBOT_SPEED,
        rr.Scalars.columns(scalars=robot_speed.reshape(-1)).partition(per_frame),
    )

    out += _role_chunks(trace, t, times, centers)
    out += _event_chunks(trace, t, ball_speed)
    return out


def _role_chunks(
    trace: EpisodeTrace, t: np.ndarray, times: list, centers: np.ndarray
) -> list[Chunk]:
    """Role discs under robots every frame; role labels only when roles change."""
    n_t, n = centers.shape[:2]
    roles = list(trace.roles[:n_t]) + [{}] * max(0, n_t - len(trace.roles))
    changes = _role_changes(roles)
    # roles hold still for long stretches: build each stretch once and repeat it
    bounds = [*changes, n_t]
    rows, cols, colors, counts = [], [], [], np.zeros(n_t, dtype=int)
    for k0, k1 in zip(bounds[:-1], bounds[1:], strict=True):
        ids = sorted(roles[k0])
        counts[k0:k1] = len(ids)
        if ids:
            rows.append(np.repeat(np.arange(k0, k1), len(ids)))
            cols.append(np.tile(ids, k1 - k0))
            stretch = np.array([role_color(roles[k0][i]) for i in ids], dtype=np.uint8)
            colors.append(np.tile(stretch, (k1 - k0, 1)))
    out = []
    if rows:
        disc = centers[np.concatenate(rows), np.concatenate(cols)]
        disc[:, 2] = 0.003
        out.append(
            Chunk.from_columns(
                L.ROLES,
                times,
                rr.Cylinders3D.columns(centers=disc, colors=np.concatenate(colors)).partition(
                    counts
                ),
            )
        )
    labels = [
        f"{robot_name(i)} {roles[k][i]}" if i in roles[k] else robot_name(i)
        for k in changes
        for i in range(n)
    ]
    change_times = [
        rr.TimeColumn(L.SIM_TIME, duration=t[changes]),
        rr.TimeColumn(L.FRAME, sequence=np.array(changes)),
    ]
    per_change = np.full(len(changes), n)
    out.append(
        Chunk.from_columns(
            L.ROBOTS, change_times, rr.Cylinders3D.columns(labels=labels).partition(per_change)
        )
    )
    out.append(
        Chunk.from_columns(
            L.LABELS, change_times, rr.Points3D.columns(labels=labels).partition(per_change)
        )
    )
    # where each label goes, every frame: apart from the other labels and robots
    widths = np.array([label_half_width(s) for s in labels]).reshape(len(changes), n)
    stretch = np.searchsorted(np.array(changes), np.arange(n_t), side="right") - 1
    anchors = np.empty((n_t, n, 3), dtype=np.float32)
    anchors[..., :2] = label_anchors(centers[..., :2], widths[stretch])
    anchors[..., 2] = LABEL_Z
    out.append(
        Chunk.from_columns(
            L.LABELS,
            times,
            rr.Points3D.columns(positions=anchors.reshape(-1, 3)).partition(np.full(n_t, n)),
        )
    )
    return out


def frame_at(t: np.ndarray, when: float | np.ndarray) -> Any:
    """The first frame at or after sim time ``when`` (the last frame if none is)."""
    return np.minimum(np.searchsorted(t, np.asarray(when) - 1e-9), len(t) - 1)


def _event_chunks(trace: EpisodeTrace, t: np.ndarray, ball_speed: np.ndarray) -> list[Chunk]:
    if not trace.events:
        return []
    ev = trace.events
    ev_t = np.array([float(e.t) for e in ev])
    ev_f = frame_at(t, ev_t)
    texts = [event_line(e) for e in ev]
    out = [
        Chunk.from_columns(
            L.EVENTS,
            [rr.TimeColumn(L.SIM_TIME, duration=ev_t), rr.TimeColumn(L.FRAME, sequence=ev_f)],
            rr.TextLog.columns(text=texts, level=[EVENT_LEVEL.get(e.kind, "INFO") for e in ev]),
        )
    ]
    kicks = [k for k, e in enumerate(ev) if e.kind in KICK_KINDS]
    if kicks:
        # the speed just after the kick: at the kick frame the ball is still at rest
        speed = [float(ball_speed[ev_f[k] : ev_f[k] + 7].max()) for k in kicks]
        out.append(
            Chunk.from_columns(
                L.PLOT_KICKS,
                [
                    rr.TimeColumn(L.SIM_TIME, duration=ev_t[kicks]),
                    rr.TimeColumn(L.FRAME, sequence=ev_f[kicks]),
                ],
                rr.Scalars.columns(scalars=speed),
            )
        )
    return out


def episode_payload(trace: EpisodeTrace, field: FieldGeometry) -> dict:
    t = np.asarray(trace.t, dtype=float)
    return {
        "duration": float(t[-1] - t[0]) if len(t) else 0.0,
        "frames": int(len(t)),
        "robots": int(trace.robot_pose.shape[1]),
        "field": field.name,
        "events": [
            {"t": float(e.t), "kind": e.kind, "text": e.text, "robot": e.robot}
            for e in trace.events
        ],
        "info": to_jsonable(trace.info),
    }


def write_episode_recording(
    trace: EpisodeTrace,
    path: str | Path,
    *,
    field: FieldGeometry = FIELD_2015,
    application_id: str = "fkmujoco",
    blueprint: rrb.Blueprint | None = None,
    durable: bool = False,
) -> None:
    """Write a finished episode to ``path`` (a ``.rrd`` file), with its default blueprint.

    Returns once the file is complete (footer written), so it can be opened
    or read back immediately. Written to a temporary file renamed into place
    (:func:`fkmujoco.files.atomic_path`; fsynced only if ``durable``: a study's
    recordings, one per kick, are not, see there), so that a killed process leaves
    the old file or none, never a file without its footer. ``blueprint`` replaces the
    default layout (:func:`episode_blueprint`).
    """
    if len(trace.t) == 0:
        raise UserError(f"cannot write recording {path}: the episode has no frames")
    _check_target(Path(path))
    with atomic_path(path, durable=durable) as tmp:
        _write_episode(trace, tmp, field, application_id, blueprint)


def _write_episode(
    trace: EpisodeTrace,
    path: Path,
    field: FieldGeometry,
    application_id: str,
    blueprint: rrb.Blueprint | None,
) -> None:
    rec = open_recording(path, application_id, prebuilt_blueprint(blueprint or episode_blueprint()))
    try:
        info = trace.info
        ball = info.get("ball")
        where = f" at ({ball[0]:g}, {ball[1]:g})" if ball is not None else ""
        rec.send_recording_name(
            f"episode {info.get('plan', '?')} vs {info.get('defense', '?')}{where}"
        )
        doc = rr.TextDocument(info_document("episode", episode_payload(trace, field)))
        # what differs per episode goes through the batcher: its conversion in
        # Rust is cheaper than building the chunks in Python
        rec.log(L.EPISODE_INFO, doc, static=True)
        t = np.asarray(trace.t, dtype=float)
        timed = [*_plan_moments(trace)]
        timed += [
            (when, L.EPISODE_SUMMARY, rr.TextDocument(text, media_type=rr.MediaType.MARKDOWN))
            for when, text in episode_summaries(trace)
        ]
        for when, entity, arch in timed:
            rec.set_time(L.SIM_TIME, duration=when)
            rec.set_time(L.FRAME, sequence=int(frame_at(t, when)))
            rec.log(entity, arch)
        rec.reset_time()
        rec.send_chunks(
            [*fresh(_static_chunks(field, trace.robot_pose.shape[1])), *_frame_chunks(trace)]
        )
    finally:
        rec.flush()
        rec.disconnect()
