"""A truth study started from the kicks other studies played of its plans.

A plan set built from studied plans (a designed set beside hand-drawn plans,
docs/design.md) need not play again the kicks its hand-drawn plans already have: the
same game, grid and seed give the same seeded kicks, so a new study may take those rows
over and play only the rest. :func:`compose_truth` writes such a study's first
``kicks.csv`` and ``truth.json``; ``fkmujoco truth`` with the same options then resumes
it. Everything is checked before anything is written, each refusal in one line naming
the file:

* the source is the same game: every option that decides a kick (defense, grid, seed,
  pass score, ...) as the new study's;
* the plan is the same plan: its definition hash in the source's ``truth.json``
  equals the plan's now; a source recorded before hashes is checked as a study that
  grows is (:func:`~fkmujoco.experiments.truth_folder.check_recorded_before_hashes`:
  its first, middle and last kick of the plan played again, identical);
* the kicks are this physics' (:func:`~fkmujoco.experiments.store.check_physics`): a
  source made under other versions or on another CPU is refused, unless
  ``allow_mixed``, and then each row taken over records the versions that played it
  (``worker_versions``) and a plan recorded before hashes cannot be checked (a warning
  says so);
* the rows keep their seeds, drawn with the plan's index in the source's file; the new
  record's ``seed_plan_index`` says so where that index is not the plan's place in the
  new set (a plan played here whose place a taken plan's index holds draws its seeds
  with the next index no plan uses), and ``taken_over`` names each plan's source.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import SimpleNamespace
from typing import Any

from fkmujoco.errors import UserError
from fkmujoco.experiments.store import (
    EARLIER,
    FolderLock,
    check_clean_tree,
    check_physics,
    prepare_folder,
    warn,
    write_config,
)
from fkmujoco.experiments.truth import kick_result, kick_table, study_config
from fkmujoco.experiments.truth_config import TruthConfig
from fkmujoco.experiments.truth_folder import (
    SEED_INDEX,
    TAKEN_OVER,
    check_recorded_before_hashes,
    check_rows,
    seed_index,
    seed_indices,
)
from fkmujoco.provenance import worker_versions

NOT_THE_GAME = (
    "plans", "plan_hashes", "plans_file", "kicks_per_plan", "grown_from", SEED_INDEX,
    TAKEN_OVER, EARLIER, "environment",
)  # fmt: skip
"""truth.json's entries that do not decide how a plan's kick is played."""


def _record(path: Path) -> dict[str, Any]:
    try:
        saved = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise UserError(f"{path}: not a truth study's record ({exc})") from None
    if not isinstance(saved, dict) or not isinstance(saved.get("plans"), list):
        raise UserError(f"{path}: not a truth study's record (no plan list)")
    return saved


def _replay_unhashed(
    cfg: TruthConfig,
    plan_set: list,
    path: Path,
    table: Any,
    rows: list[dict],
    plans: list[str],
) -> None:
    """Play the first, middle and last kick of each of ``plans`` in a source recorded
    before plan hashes again: refused unless each comes out identical (the plans as
    they are here are those its kicks were played with)."""
    from fkmujoco.physics.simulator import Simulator

    sim = Simulator()
    picked = [(n, r) for n, r in zip(table.lines, rows, strict=True) if r["plan"] in plans]
    view = SimpleNamespace(path=table.path, lines=[n for n, _ in picked])

    def again(task: tuple) -> dict:
        return kick_result(task, cfg.defense, plan_set, sim, None, cfg.pass_score)

    check_recorded_before_hashes(path, view, [r for _, r in picked], plans, again)  # type: ignore[arg-type]


def compose_truth(
    cfg: TruthConfig,
    out: str | Path,
    sources: Sequence[str | Path],
    *,
    allow_mixed: bool | None = None,
) -> dict[str, Any]:
    """Start the study ``cfg`` in ``out`` (a folder without a study) with the kicks of
    its plans that the truth studies ``sources`` hold (the first source holding a plan
    gives it); ``fkmujoco truth`` with the same options plays the rest. Returns
    ``{"taken": {plan: {"from": source, "kicks": n}}, "out": out}``. ``allow_mixed``
    (default ``cfg.allow_mixed``): admit a source of another physics (see the module).
    """
    from fkmujoco.game.plans import load_plans

    if not isinstance(cfg, TruthConfig):
        raise UserError(f"compose_truth needs a TruthConfig, not {cfg!r}")
    cfg.validate()
    mixed_ok = cfg.allow_mixed if allow_mixed is None else allow_mixed
    out = Path(out)
    if (out / "truth.json").exists() or (out / "kicks.csv").exists():
        raise UserError(
            f"{out} holds a study already: composing starts a new one (resume that one "
            "with fkmujoco truth)"
        )
    if not sources:
        raise UserError("no source study to take kicks from")
    plan_set = load_plans(cfg.plans_file)
    ids = [p.id for p in plan_set]
    reps = cfg.reps()
    changes = check_clean_tree(cfg.allow_dirty, [out], "a truth study")
    record = study_config(cfg, plan_set, changes)
    game = {k: v for k, v in json.loads(json.dumps(record)).items() if k not in NOT_THE_GAME}

    taken: dict[str, dict[str, Any]] = {}
    rows: list[dict] = []
    index: dict[str, int] = {}
    for source in sources:
        folder = Path(source)
        path = folder / "truth.json"
        saved = _record(path)
        theirs = {k: v for k, v in saved.items() if k not in NOT_THE_GAME}
        for key in sorted(set(game) | set(theirs)):
            if game.get(key, "<missing>") != theirs.get(key, "<missing>"):
                raise UserError(
                    f"{path}: {key} is {theirs.get(key, '<missing>')!r}, this study's is "
                    f"{game.get(key, '<missing>')!r}: its kicks are another game's"
                )
        mixed = check_physics(path, saved, mixed_ok)
        if mixed:  # the rows taken over say what played them: the source's physics
            mixed = worker_versions(saved["environment"])
        wanted = [p for p in plan_set if p.id in saved["plans"] and p.id not in taken]
        if not wanted:
            continue
        table = kick_table(folder / "kicks.csv")
        all_rows = table.read()
        hashes = saved.get("plan_hashes")
        unhashed = []
        for plan in wanted:
            if isinstance(hashes, Mapping) and plan.id in hashes:
                if hashes[plan.id] != plan.digest():
                    raise UserError(
                        f"{path}: plan {plan.id} there is not this study's (definition "
                        f"{str(hashes[plan.id])[:19]}, here {plan.digest()[:19]})"
                    )
            else:
                unhashed.append(plan.id)
        if unhashed and mixed:
            warn(
                f"{path} records no plan hashes and was made under another physics: "
                f"{', '.join(unhashed)} cannot be checked to be this study's plans"
            )
        elif unhashed:
            _replay_unhashed(cfg, plan_set, path, table, all_rows, unhashed)
        theirs_index = seed_indices(saved["plans"], saved)
        for plan in wanted:
            kept = [r for r in all_rows if r["plan"] == plan.id and r["rep"] < reps]
            if mixed:
                kept = [{**r, "worker_versions": r.get("worker_versions") or mixed} for r in kept]
            rows += kept
            index[plan.id] = theirs_index[plan.id]
            taken[plan.id] = {"from": str(folder), "kicks": len(kept)}
    if not taken:
        raise UserError(
            f"none of the study's plans ({', '.join(ids)}) is in "
            f"{', '.join(str(s) for s in sources)}"
        )
    # the plans played here keep their place as their seed index, unless a plan taken
    # over draws its seeds with it: then the next index no plan uses
    used = set(index.values())
    keep = {p: i for i, p in enumerate(ids) if p not in index and i not in used}
    fresh = max([*used, *keep.values(), -1]) + 1
    for p in ids:
        if p not in index:
            if p not in keep:
                keep[p], fresh = fresh, fresh + 1
            index[p] = keep[p]
    entry = {p: i for p, i in index.items() if i != ids.index(p)}
    if entry:
        record[SEED_INDEX] = entry
    record[TAKEN_OVER] = {p: t["from"] for p, t in taken.items()}
    seed_index(Path(out) / "truth.json", record, ids)  # no two plans on one seed index
    rows.sort(key=lambda r: (r["rep"], ids.index(r["plan"]), r["x"], r["y"]))
    out = prepare_folder(out)
    with FolderLock(out):
        table = kick_table(out / "kicks.csv")
        table.open(rows)
        table.close()
        try:
            check_rows(table, table.read(), cfg.seed, ids, cfg.spots(), reps, record)
        except UserError:
            (out / "kicks.csv").unlink()
            raise
        write_config(out / "truth.json", record)
    return {"taken": taken, "out": str(out)}


def compose_once(
    cfg: TruthConfig, out: str | Path, sources: Sequence[str | Path]
) -> dict[str, Any] | None:
    """``truth --take-over``: compose the study in ``out`` from ``sources`` when it has
    none yet (:func:`compose_truth`'s answer); None when ``out`` holds the study composed
    from those sources already (to be resumed as any study is). A study there composed
    from other sources, or not composed, is refused in one line."""
    path = Path(out) / "truth.json"
    if not path.exists():
        return compose_truth(cfg, out, sources)
    recorded = _record(path).get(TAKEN_OVER) or {}
    given = {str(Path(s)) for s in sources}
    if not isinstance(recorded, Mapping) or not recorded or not set(recorded.values()) <= given:
        was = ", ".join(sorted(set(recorded.values()))) if isinstance(recorded, Mapping) else ""
        raise UserError(
            f"{path}: the study there was not composed from "
            f"{', '.join(sorted(given))} (taken over from: {was or 'none'}); resume it "
            "without --take-over, or use another --out"
        )
    return None
