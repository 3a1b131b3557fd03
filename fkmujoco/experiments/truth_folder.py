"""A truth study's folder, checked before a kick is added to it or a map made from it.

A folder is one study: ``truth.json`` says which (every option that decides a kick,
the seed, the plan ids and, per plan, the hash of its definition,
:meth:`~fkmujoco.game.plans.Plan.digest`), and ``kicks.csv`` holds its kicks, each
fixed by its place in the study (:func:`kick_seed`). What is refused, each with one
line naming the file and the row (issue 27, item 2):

* kicks without their study: rows in ``kicks.csv`` and no ``truth.json`` (the kicks of
  a Time study, seed 0, would otherwise become an Angle study's, seed 99);
* another plan definition: a plan whose points differ from the hash recorded (an
  edited target would mix two plans under one id);
* rows that are not the study's: a plan, spot or repetition outside it, or a seed that
  is not the one its place in the study gives (another ``--seed``);
* duplicate rows (the same kick twice) and conflicting ones (the same kick with two
  results): the map would count them twice.

``--kicks-per-plan`` may grow: more repetitions of the same seeded kicks, and
``truth.json`` then lists the earlier values in ``grown_from``. It may not shrink: the
map is made from every kick in the table, so a smaller number would be recorded while
more kicks are used; a smaller study goes in another folder.

Studies recorded before plan hashes existed (``truth.json`` without ``plan_hashes``)
are read, resumed and replayed as before. Their hashes are filled in only when the
study grows, and only after the first, middle and last kick of each plan have been
played again and came out identical with the plans as they are now
(:func:`check_recorded_before_hashes`): that is the only evidence there is that the
current definitions are the ones the kicks were played with. A finished study is left
as it is.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.experiments.store import EARLIER, Table, check_config, warn

REPRODUCED = ("reward", "outcome", "kick_time", "end_time", "receiver", "violations")
"""The kick table's fields a kick played again must reproduce exactly (as replay's)."""
GROWABLE = (
    "kicks_per_plan", "plan_hashes", "grown_from", "seed_plan_index", "taken_over", EARLIER,
)  # fmt: skip
"""truth.json's entries checked here rather than by the store's equality check."""
SEED_INDEX = "seed_plan_index"
"""truth.json's optional {plan id: index}: the plan index a plan's kick seeds are drawn
with where it is not the plan's place in ``--plans``. A study that takes over another
study's kicks of a plan (a plan set built from studied plans) keeps those kicks' seeds,
drawn with the plan's index in the other study's file; the entry says so, so the rows
pass :func:`check_rows` and new kicks of that plan continue the same seed sequence.
Written when such a folder is composed (:func:`~fkmujoco.experiments.truth_compose.
compose_truth`, or by hand before it existed); kept by every later run."""
TAKEN_OVER = "taken_over"
"""truth.json's optional {plan id: source folder}: the study whose kicks of the plan a
composed study took over (:mod:`fkmujoco.experiments.truth_compose`); kept by every
later run."""


def kick_seed(base: int, plan_index: int, spot_index: int, rep: int) -> int:
    """One seed per kick, fixed by its place in the study (so resuming repeats nothing)."""
    return int(np.random.SeedSequence([base, plan_index, spot_index, rep]).generate_state(1)[0])


def kick_key(plan: str, x: float, y: float, rep: int) -> tuple[str, float, float, int]:
    """A kick's place in a study, (plan, x, y, rep), as the resumed table is matched."""
    return (plan, round(float(x), 6), round(float(y), 6), int(rep))


def _kick(row: dict) -> str:
    return f"{row['plan']} at ({row['x']:g}, {row['y']:g}) repetition {row['rep']}"


def _text(value: object) -> str:
    """A value as the kick table writes it (None as an empty cell)."""
    return "" if value is None else str(value)


def check_record(
    path: Path, record: dict[str, Any], table: Table, rows: Sequence[dict]
) -> tuple[dict[str, Any] | None, dict[str, Any]]:
    """(the saved ``truth.json`` or None, the record to keep) for a study about to be
    run with ``record`` (its options, plan ids and hashes), whose table ``rows`` are
    those ``table`` read. A UserError naming the file and the row when the folder holds
    another study (see the module)."""
    saved = check_config(path, record, growable=GROWABLE)
    if saved is None:
        if rows:
            raise UserError(
                f"{table.path}:{table.lines[0]}: kicks without their study: {path} is "
                "missing, so which defense, seed and plans played them is unknown; "
                f"restore {path.name} or use another --out"
            )
        return None, record
    keep = dict(record)
    old_n, new_n = saved.get("kicks_per_plan"), record["kicks_per_plan"]
    if isinstance(old_n, int) and new_n < old_n:
        raise UserError(
            f"{path} records --kicks-per-plan {old_n}: {new_n} would record fewer kicks "
            f"than the map is made from; give {old_n} or more (more grows the study), or "
            "another --out"
        )
    grown = list(saved.get("grown_from") or [])
    if isinstance(old_n, int) and new_n > old_n:
        grown.append(old_n)
    if grown:
        keep["grown_from"] = grown
    if SEED_INDEX in saved:
        keep[SEED_INDEX] = seed_index(path, saved, record["plans"])
    for entry in (EARLIER, TAKEN_OVER):
        if saved.get(entry):
            keep[entry] = saved[entry]
    old_hashes = saved.get("plan_hashes")
    if isinstance(old_hashes, dict):
        for plan, digest in record["plan_hashes"].items():
            if old_hashes.get(plan) == digest:
                continue
            line = next(
                (n for n, r in zip(table.lines, rows, strict=True) if r["plan"] == plan), None
            )
            played = f"{table.path}:{line} and the other kicks of {plan}" if line else "its kicks"
            source = record.get("plans_file") or "the default plan set"
            raise UserError(
                f"{source}: plan {plan} is not the one {path} was made with (definition "
                f"{str(old_hashes.get(plan))[:19]}, now {digest[:19]}); {played} were played "
                "with the old one: restore it, or use another --out"
            )
    return saved, keep


def seed_index(path: Path, saved: dict[str, Any], plans: Sequence[str]) -> dict[str, int]:
    """The saved record's :data:`SEED_INDEX` entry, checked: plan ids of the study, each
    with a whole index >= 0 that no other plan of the study draws its seeds with."""
    entry = saved.get(SEED_INDEX) or {}
    if not isinstance(entry, dict):
        raise UserError(f"{path}: {SEED_INDEX} {entry!r} is not a {{plan: index}} table")
    taken = {p: i for i, p in enumerate(plans) if p not in entry}
    for plan, index in entry.items():
        if plan not in plans:
            raise UserError(f"{path}: {SEED_INDEX} names {plan!r}, not a plan of the study")
        if isinstance(index, bool) or not isinstance(index, int) or index < 0:
            raise UserError(f"{path}: {SEED_INDEX} of {plan} is {index!r}, not a whole index")
        if index in taken.values():
            raise UserError(
                f"{path}: {SEED_INDEX} of {plan} is {index}, the index plan "
                f"{next(p for p, i in taken.items() if i == index)} draws its seeds with"
            )
        taken[plan] = index
    return dict(entry)


def seed_indices(plans: Sequence[str], saved: dict[str, Any] | None) -> dict[str, int]:
    """{plan: the index its kick seeds are drawn with}: its place in ``plans`` unless
    the study's record (``saved``, checked by :func:`check_record`) says otherwise."""
    entry = (saved or {}).get(SEED_INDEX) or {}
    return {p: int(entry.get(p, i)) for i, p in enumerate(plans)}


def check_rows(
    table: Table,
    rows: Sequence[dict],
    seed: int,
    plans: Sequence[str],
    spots: np.ndarray,
    reps: int,
    saved: dict[str, Any] | None = None,
) -> None:
    """Every row is a kick of this study, once: its plan, spot and repetition in the
    study, its seed the one its place gives (with the plan's seed index, see
    :func:`seed_indices`), no kick twice (see the module)."""
    spot_index = {(round(float(s[0]), 6), round(float(s[1]), 6)): i for i, s in enumerate(spots)}
    plan_index = seed_indices(plans, saved)
    seen: dict[tuple, tuple[int, dict]] = {}
    for line, r in zip(table.lines, rows, strict=True):
        where = f"{table.path}:{line}"
        pi = plan_index.get(r["plan"])
        if pi is None:
            raise UserError(
                f"{where}: plan {r['plan']!r} is not one of the study's ({', '.join(plans)})"
            )
        si = spot_index.get((round(r["x"], 6), round(r["y"], 6)))
        if si is None:
            raise UserError(f"{where}: ({r['x']:g}, {r['y']:g}) is not a spot of the study's grid")
        if not 0 <= r["rep"] < reps:
            raise UserError(
                f"{where}: repetition {r['rep']} is outside the study's {reps} per spot and plan"
            )
        expected = kick_seed(seed, pi, si, r["rep"])
        if str(r["seed"]) != str(expected):
            raise UserError(
                f"{where}: seed {r['seed']} is not the study's for {_kick(r)} ({expected}): "
                "a kick of another study (another --seed?)"
            )
        key = kick_key(r["plan"], r["x"], r["y"], r["rep"])
        if key in seen:
            first_line, first = seen[key]
            differ = [f for f in REPRODUCED if _text(first[f]) != _text(r[f])]
            how = (
                f"with another result ({differ[0]} {first[differ[0]]!r} there, "
                f"{r[differ[0]]!r} here)"
                if differ
                else "(a duplicate row)"
            )
            raise UserError(f"{where}: {_kick(r)} is at line {first_line} already {how}")
        seen[key] = (line, r)


def check_recorded_before_hashes(
    path: Path,
    table: Table,
    rows: Sequence[dict],
    plans: Sequence[str],
    play: Callable[[tuple], dict],
) -> None:
    """For a study whose ``truth.json`` has no plan hashes, about to grow: play the
    first, middle and last kick of each plan in the table again (``play`` takes the
    truth worker's task and returns its row) and refuse, naming the row, when one comes
    out differently. Then the plans as they are now play the study's kicks as they were
    played (the physics too), and their hashes may be recorded. It is evidence, not
    proof: an edit to a point that none of those kicks depends on (a receiver the ball
    never goes near) is not seen; that is what the recorded hashes are for."""
    by_plan: dict[str, list[tuple[int, dict]]] = {}
    for line, r in zip(table.lines, rows, strict=True):
        by_plan.setdefault(r["plan"], []).append((line, r))
    chosen = []
    for plan in plans:
        kicks = by_plan.get(plan, [])
        picks = sorted({0, len(kicks) // 2, len(kicks) - 1}) if kicks else []
        chosen += [kicks[i] for i in picks]
    if not chosen:
        return
    warn(
        f"{path} records no plan hashes (written before they were): playing {len(chosen)} "
        "of its kicks again (the first, middle and last of each plan) before adding kicks"
    )
    for line, r in chosen:
        new = play((r["plan"], r["x"], r["y"], r["rep"], int(r["seed"])))
        differ = [f for f in REPRODUCED if _text(new[f]) != _text(r[f])]
        if differ:
            f = differ[0]
            raise UserError(
                f"{table.path}:{line}: {_kick(r)} comes out differently now ({f} "
                f"{r[f]!r} in the table, {_text(new[f])!r} now): the plans or the physics "
                f"changed since the study, which {path.name} cannot tell (no plan hashes); "
                "new kicks would be mixed with old ones, so use another --out"
            )
