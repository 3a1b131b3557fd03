"""Two-Step Free Kick Plans: data file, validation, and points for a ball.

Schema of a plans file (TOML, read with :mod:`tomllib`)::

    schema = 1                      # optional; only 1 is known
    [[plan]]                        # one table per plan, order = arm order
    id = "fk1"                      # unique, non-empty string
    name = "near post"              # string
    description = "..."             # string, optional
    receivers = [                   # exactly RECEIVERS tables
      { setup = [2.5, 1.2], target = [3.4, 1.6] },
      ...
    ]

Points are metres in the field frame for a ball with y >= 0 and are mirrored
(y -> -y) for a ball with y < 0, the symmetry the learner assumes too.
Receivers are numbered from 1 in messages and from 0 in arrays.

Validation at load time (errors name the file, the plan, the receiver and
the field): every point two finite numbers inside the field of play, and
not inside either defense area (a plan that puts a robot there is a
mistake, not something to repair). Repairs at :meth:`Plan.for_ball`, where
they depend on the ball: a setup or target point closer than
``BALL_DISTANCE`` to the ball is pushed out radially to it, and any point closer than
``DEFENSE_AREA_CLEARANCE`` to the opponent defense area is pushed straight
out to it (so that attackers are legal at the kick); every repair is listed
in ``ConcretePlan.adjustments``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fkmujoco.constants import FIELD_2015, ROBOT, RULES, FieldGeometry
from fkmujoco.errors import UserError
from fkmujoco.game.plan_sets import PLAN_SETS, is_plan_set, packaged
from fkmujoco.geometry import distance_to_defense_area, mirror_y

try:  # Python >= 3.11
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - 3.10
    tomllib = None  # type: ignore[assignment]

RECEIVERS = 4
"""Receivers per plan: six robots minus the kicker and the goalie."""
BALL_DISTANCE = 0.6
"""m: setup points are pushed out to this distance from the ball (docs/free-kick-plans.md), and
so are targets (our addition): a receiver running to a target 0.3 m from the ball stands
in the kicker's way round the ball: in the study before targets were pushed, 80 of 17280
kicks never happened, 40 of them fk3 from (2.5, 1.0) with receiver 3's target 0.36 m from
the ball (2 in the study after). A pass over less than 0.6 m is no pass anyway."""
DEFENSE_AREA_CLEARANCE = RULES.attacker_defense_area_margin + ROBOT.radius + 0.02
"""m from the defense area to a receiver's centre: the 0.2 m rule measured from the body,
plus 2 cm for tracking error."""
FIELD_MARGIN = ROBOT.radius
"""Concrete points keep the whole robot inside the field lines."""
SCHEMA = 1


@dataclass(frozen=True)
class ConcretePlan:
    """A plan's points for one ball position, ready to drive to."""

    plan_id: str
    ball: np.ndarray
    mirrored: bool
    setups: np.ndarray
    """(RECEIVERS, 2)"""
    targets: np.ndarray
    """(RECEIVERS, 2)"""
    adjustments: list[str] = field(default_factory=list)

    def as_trace_points(self) -> dict[int, dict[str, tuple[float, float]]]:
        """Receiver index -> {"setup", "target"}, the EpisodeTrace.plan_points form."""
        return {
            k: {
                "setup": (float(self.setups[k, 0]), float(self.setups[k, 1])),
                "target": (float(self.targets[k, 0]), float(self.targets[k, 1])),
            }
            for k in range(len(self.setups))
        }


@dataclass(frozen=True)
class Plan:
    id: str
    name: str
    description: str
    setups: np.ndarray
    """(RECEIVERS, 2), for a ball with y >= 0."""
    targets: np.ndarray

    def digest(self) -> str:
        """``sha256:`` and the hex digest of the plan's definition, what decides its
        kicks: the canonical JSON of its id and its receivers' setup and target points
        (floats by value, so ``3`` and ``3.0`` are one point; the name and description
        do not count). A truth study records it per plan (``truth.json``'s
        ``plan_hashes``), so that a plan edited under a study is caught, not mixed in."""
        import hashlib
        import json

        points = [
            {"setup": [float(v) for v in s], "target": [float(v) for v in t]}
            for s, t in zip(np.asarray(self.setups), np.asarray(self.targets), strict=True)
        ]
        text = json.dumps(
            {"id": self.id, "receivers": points}, sort_keys=True, separators=(",", ":")
        )
        return "sha256:" + hashlib.sha256(text.encode()).hexdigest()

    def for_ball(self, ball_xy: np.ndarray, field: FieldGeometry = FIELD_2015) -> ConcretePlan:
        """Mirror for y < 0 and repair points that the ball position makes illegal."""
        b = np.asarray(ball_xy, dtype=float)[:2]
        mirrored = bool(b[1] < 0)
        setups = mirror_y(self.setups) if mirrored else self.setups.copy()
        targets = mirror_y(self.targets) if mirrored else self.targets.copy()
        notes: list[str] = []
        for k in range(len(setups)):
            setups[k] = _repair(setups[k], b, field, notes, f"receiver {k + 1} setup")
            targets[k] = _repair(targets[k], b, field, notes, f"receiver {k + 1} target")
        return ConcretePlan(self.id, b.copy(), mirrored, setups, targets, notes)


def push_out_of_defense_area(p: np.ndarray, field: FieldGeometry, side: int = 1) -> np.ndarray:
    """``p`` moved straight out of the defense area at ``side`` (1: the opponent's) to
    ``DEFENSE_AREA_CLEARANCE`` from it, or ``p`` itself if it is that far already: the
    repair :meth:`Plan.for_ball` makes, and the plan search's projection
    (:mod:`fkmujoco.game.plan_space`)."""
    q = np.asarray(p, dtype=float).copy()
    for _ in range(4):
        d = distance_to_defense_area(q, field, side)
        if d >= DEFENSE_AREA_CLEARANCE - 1e-9:
            break
        h = 1e-4
        g = np.array(
            [
                distance_to_defense_area(q + [h, 0], field, side)
                - distance_to_defense_area(q - [h, 0], field, side),
                distance_to_defense_area(q + [0, h], field, side)
                - distance_to_defense_area(q - [0, h], field, side),
            ]
        )
        n = float(np.hypot(*g))
        g = g / n if n > 1e-12 else np.array([-1.0, 0.0])
        q = q + g * (DEFENSE_AREA_CLEARANCE - d)
    return q


def _repair(
    p: np.ndarray,
    ball: np.ndarray,
    field: FieldGeometry,
    notes: list[str],
    what: str,
) -> np.ndarray:
    q = np.asarray(p, dtype=float).copy()
    for _ in range(4):
        q = push_out_of_defense_area(q, field)
        d = q - ball
        n = float(np.hypot(*d))
        if n < BALL_DISTANCE - 1e-9:
            u = d / n if n > 1e-9 else np.array([-1.0, 0.0])
            q = ball + u * BALL_DISTANCE
        hx, hy = field.half_length - FIELD_MARGIN, field.half_width - FIELD_MARGIN
        q = np.array([np.clip(q[0], -hx, hx), np.clip(q[1], -hy, hy)])
    if float(np.hypot(*(q - p))) > 1e-6:
        notes.append(f"{what} moved from ({p[0]:.2f}, {p[1]:.2f}) to ({q[0]:.2f}, {q[1]:.2f})")
    return q


# ----------------------------------------------------------------------
# loading
# ----------------------------------------------------------------------
def default_plans_path() -> Path:
    """The package's plan file: the set no ``plans`` means (named "default")."""
    return packaged("plans.toml")


_DEFAULT_CACHE: dict[tuple, list[Plan]] = {}


def default_plans() -> list[Plan]:
    """:func:`load_plans` of the package's file, parsed again only when the file changes
    (by size and mtime): every episode asks for it, and parsing costs ~1 ms."""
    path = default_plans_path()
    try:
        st = path.stat()
    except OSError:
        return load_plans()  # let it raise its own error
    key = (str(path), st.st_mtime_ns, st.st_size)
    hit = _DEFAULT_CACHE.get(key)
    if hit is None:
        _DEFAULT_CACHE.clear()
        _DEFAULT_CACHE[key] = hit = load_plans()
    return hit


def _point(value: object, where: str) -> np.ndarray:
    ok = (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in value)
    )
    if not ok or not all(math.isfinite(float(c)) for c in value):  # type: ignore[union-attr]
        raise UserError(f"{where}: expected [x, y] numbers, got {value!r}")
    return np.array([float(c) for c in value], dtype=float)  # type: ignore[union-attr]


def _check_point(p: np.ndarray, where: str, field: FieldGeometry) -> None:
    if abs(p[0]) > field.half_length or abs(p[1]) > field.half_width:
        raise UserError(
            f"{where}: ({p[0]:g}, {p[1]:g}) is off the field "
            f"(|x| <= {field.half_length:g}, |y| <= {field.half_width:g})"
        )
    for side, which in ((1, "opponent"), (-1, "own")):
        if distance_to_defense_area(p, field, side) < 0:
            raise UserError(f"{where}: ({p[0]:g}, {p[1]:g}) is inside the {which} defense area")


def _string(table: dict, key: str, where: str, required: bool = True) -> str:
    if key not in table:
        if required:
            raise UserError(f"{where}: missing '{key}'")
        return ""
    v = table[key]
    if not isinstance(v, str) or (required and not v.strip()):
        raise UserError(f"{where} '{key}': expected a non-empty string, got {v!r}")
    return v


def parse_plans(data: dict, source: str, field: FieldGeometry = FIELD_2015) -> list[Plan]:
    """Plans from already-parsed TOML ``data``; ``source`` names it in errors."""
    schema = data.get("schema", SCHEMA)
    if schema != SCHEMA:
        raise UserError(f"{source}: 'schema': expected {SCHEMA}, got {schema!r}")
    unknown = sorted(set(data) - {"schema", "plan"})
    if unknown:
        raise UserError(f"{source}: unknown key(s) {', '.join(unknown)} (expected schema, plan)")
    tables = data.get("plan")
    if not isinstance(tables, list) or not tables:
        raise UserError(f"{source}: expected at least one [[plan]] table")
    plans: list[Plan] = []
    seen: set[str] = set()
    for n, t in enumerate(tables, start=1):
        if not isinstance(t, dict):
            raise UserError(f"{source}: plan #{n}: expected a table, got {t!r}")
        pid = _string(t, "id", f"{source}: plan #{n}")
        where = f"{source}: plan '{pid}'"
        if pid in seen:
            raise UserError(f"{where}: duplicate id")
        seen.add(pid)
        extra = sorted(set(t) - {"id", "name", "description", "receivers"})
        if extra:
            raise UserError(f"{where}: unknown key(s) {', '.join(extra)}")
        name = _string(t, "name", where)
        desc = _string(t, "description", where, required=False)
        recs = t.get("receivers")
        if not isinstance(recs, list) or len(recs) != RECEIVERS:
            got = len(recs) if isinstance(recs, list) else repr(recs)
            raise UserError(f"{where} 'receivers': expected {RECEIVERS} receivers, got {got}")
        setups, targets = [], []
        for k, r in enumerate(recs, start=1):
            rw = f"{where} receiver {k}"
            if not isinstance(r, dict):
                raise UserError(f"{rw}: expected a table with setup and target, got {r!r}")
            bad = sorted(set(r) - {"setup", "target"})
            if bad:
                raise UserError(f"{rw}: unknown key(s) {', '.join(bad)}")
            pts = []
            for key in ("setup", "target"):
                if key not in r:
                    raise UserError(f"{rw}: missing '{key}'")
                p = _point(r[key], f"{rw} '{key}'")
                _check_point(p, f"{rw} '{key}'", field)
                pts.append(p)
            setups.append(pts[0])
            targets.append(pts[1])
        plans.append(Plan(pid, name, desc, np.array(setups), np.array(targets)))
    return plans


def load_plans(
    path: str | Path | Sequence[Plan | Mapping] | None = None, field: FieldGeometry = FIELD_2015
) -> list[Plan]:
    """A plan set, checked, in the order given: the one way to get plans.

    ``path`` is None (the package's plans.toml), the name of a plan set
    (:data:`~fkmujoco.game.plan_sets.PLAN_SETS`: "default", "principled", a script's), a
    TOML file of the schema above, or plans built in code: :class:`Plan` objects or
    tables like a file's ``[[plan]]`` (``{"id": ..., "name": ..., "receivers":
    [{"setup": [x, y], "target": [x, y]}, ...]}``), checked exactly as a file's plans
    are."""
    if is_plan_set(path):
        path = list(PLAN_SETS.build(str(path)))
    if path is not None and not isinstance(path, (str, Path)):
        return parse_plans({"plan": [_table(t) for t in path]}, "plans given in code", field)
    p = default_plans_path() if path is None else Path(path)
    source = p.name if path is None else str(path)
    if tomllib is None:  # pragma: no cover
        raise UserError("reading plans needs Python 3.11 or newer (tomllib)")
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise UserError(f"{source}: cannot read plans file ({exc.strerror or exc})") from None
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise UserError(f"{source}: not a valid TOML file ({exc})") from None
    return parse_plans(data, source, field)


def _table(plan: Plan | Mapping) -> object:
    """A plan as its ``[[plan]]`` table (a table as it is), for :func:`parse_plans`."""
    if not isinstance(plan, Plan):
        return dict(plan) if isinstance(plan, Mapping) else plan
    return {
        "id": plan.id,
        "name": plan.name,
        "description": plan.description,
        "receivers": [
            {"setup": s, "target": t}
            for s, t in zip(
                np.asarray(plan.setups, dtype=float).tolist(),
                np.asarray(plan.targets, dtype=float).tolist(),
                strict=False,
            )
        ],
    }


def get_plan(plans: list[Plan], plan_id: str) -> Plan:
    """The plan named ``plan_id``; UserError naming the choices otherwise."""
    for p in plans:
        if p.id == plan_id:
            return p
    raise UserError(f"unknown plan {plan_id!r} (choose from {', '.join(p.id for p in plans)})")


def plans_toml(plans: Sequence[Plan], header: str = "") -> str:
    """``plans`` as a plans file (the schema above) that :func:`load_plans` reads back to
    the same numbers (each written as its shortest exact decimal); ``header`` becomes
    comment lines at the top."""
    import json

    lines = [f"# {h}".rstrip() for h in header.splitlines()]
    lines += ["", f"schema = {SCHEMA}"] if lines else [f"schema = {SCHEMA}"]
    for p in plans:
        lines += ["", "[[plan]]", f"id = {json.dumps(p.id)}", f"name = {json.dumps(p.name)}"]
        if p.description:
            lines.append(f"description = {json.dumps(p.description)}")
        lines.append("receivers = [")
        for s, t in zip(np.asarray(p.setups), np.asarray(p.targets), strict=True):
            xy = [repr(float(v)) for v in (*s, *t)]
            lines.append(f"  {{ setup = [{xy[0]}, {xy[1]}], target = [{xy[2]}, {xy[3]}] }},")
        lines.append("]")
    return "\n".join(lines) + "\n"
