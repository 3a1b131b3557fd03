"""Read a recording back with Rerun's own reader, for ``inspect`` and the tests.

Uses ``rerun.chunk.RrdReader`` (0.41; ``rr.dataframe`` is gone), so what the
tests check is what the viewer will load. Every way a file can be unreadable
becomes a one-line :class:`~fkmujoco.errors.UserError` naming the file.
"""

from __future__ import annotations

import json
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from fkmujoco.errors import UserError
from fkmujoco.recording import layout as L

_ROW_ID = "rerun.controls.RowId"


@dataclass
class Recording:
    """What a ``.rrd`` holds: its kind, its info document and its chunks.

    ``kind`` is "episode", "experiment" or "unknown" (a Rerun file not written
    by fkmujoco). ``document`` is the recording's whole JSON document and
    ``info`` its "info" part (the episode's result dict, or the experiment's
    policy/defense/plans/grid). ``duration`` is the span of the sim_time timeline (s) and
    ``frames`` the number of distinct frames; for experiments ``kicks`` is the
    number of kicks on the kick timeline. ``environment`` is what wrote the file
    (:func:`fkmujoco.provenance.environment`'s form: python, packages, cpu,
    platform, commit), from the recording's properties; None for a file without it.
    """

    path: Path
    kind: str
    document: dict
    entities: list[str]
    timelines: list[str]
    duration: float | None
    frames: int | None
    kicks: int | None
    application_id: str | None
    environment: dict | None = None
    _chunks: list[Any] = field(default_factory=list, repr=False)

    def summary(self) -> dict:
        """Plain JSON-able facts, what ``inspect --json`` prints."""
        return {
            "path": str(self.path),
            "kind": self.kind,
            "application_id": self.application_id,
            "duration": self.duration,
            "frames": self.frames,
            "kicks": self.kicks,
            "timelines": self.timelines,
            "entities": self.entities,
            "environment": self.environment,
            "document": self.document,
        }

    @property
    def info(self) -> dict:
        return self.document.get("info", {})

    def components(self, entity: str) -> list[str]:
        """Component columns logged at ``entity`` (e.g. "Points3D:positions")."""
        out: set[str] = set()
        for c in self._chunks:
            if c.entity_path == entity:
                out.update(n for n in c.to_record_batch().schema.names if ":" in n)
        return sorted(out)

    def static(self, entity: str, component: str) -> list | None:
        """The last static value of a component, as Python lists (None if never logged)."""
        best = None  # (row id, value): the newest static write wins, as in the viewer
        for c in self._chunks:
            if c.entity_path == entity and c.is_static:
                b = c.to_record_batch()
                if component not in b.schema.names:
                    continue
                ids = b.column(_ROW_ID).to_pylist()
                for rid, v in zip(ids, b.column(component).to_pylist(), strict=True):
                    if v is not None and (best is None or rid > best[0]):
                        best = (rid, v)
        return None if best is None else best[1]

    def temporal(
        self, entity: str, component: str, timeline: str = L.FRAME
    ) -> tuple[np.ndarray, list]:
        """(times, values) of a component over ``timeline``, sorted by time.

        Each value is that row's batch as Python lists (e.g. 12 centres).
        Times are int for sequence timelines and float seconds for durations.
        """
        times: list = []
        values: list = []
        for c in self._chunks:
            if c.entity_path != entity or c.is_static or timeline not in c.timeline_names:
                continue
            b = c.to_record_batch()
            if component not in b.schema.names:
                continue
            col = b.column(component).to_pylist()
            tcol = _times(b.column(timeline))
            for tt, v in zip(tcol, col, strict=True):
                if v is not None:
                    times.append(tt)
                    values.append(v)
        order = np.argsort(np.asarray(times), kind="stable")
        return np.asarray(times)[order], [values[i] for i in order]

    def ball_positions(self) -> tuple[np.ndarray, np.ndarray]:
        """(frames, (T, 3) positions) of the ball in an episode recording."""
        frames, vals = self.temporal(L.BALL, "Points3D:positions")
        return frames, np.array([v[0] for v in vals], dtype=float).reshape(-1, 3)


def _times(col: pa.Array) -> list:
    if pa.types.is_duration(col.type):
        return (col.cast(pa.int64()).to_numpy(zero_copy_only=False) / 1e9).tolist()
    if pa.types.is_timestamp(col.type):
        return (col.cast(pa.int64()).to_numpy(zero_copy_only=False) / 1e9).tolist()
    return col.to_pylist()


def _environment(chunks: list) -> dict | None:
    """The environment property back in :func:`fkmujoco.provenance.environment`'s shape."""
    fields: dict[str, str] = {}
    for c in chunks:
        if c.entity_path != f"{L.PROPERTIES}/{L.ENVIRONMENT_PROPERTY}":
            continue
        for row in c.to_record_batch().to_pylist():
            fields.update({k: v[0] for k, v in row.items() if k != _ROW_ID and v})
    if not fields:
        return None
    env: dict = {k: fields.pop(k) for k in L.ENVIRONMENT_FIELDS if k in fields}
    env["packages"] = dict(sorted(fields.items()))
    return env


def _load_chunks(path: Path) -> tuple[list, str | None]:
    if not path.exists():
        raise UserError(f"no such recording: {path}")
    if path.is_dir():
        raise UserError(f"{path} is a folder, not a recording")
    if not path.is_file():  # a FIFO or a device would be read forever
        raise UserError(f"{path} is not a regular file, so not a recording")
    from rerun.chunk import RrdReader

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            reader = RrdReader(path)
            stores = reader.recordings()
            if not stores:
                raise UserError(f"{path} holds no Rerun recording")
            chunks = reader.stream(store=stores[0]).to_chunks()
        except UserError:
            raise
        except Exception as exc:  # the bindings raise RuntimeError/ValueError with a reason
            reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            reason = reason.replace(f"Failed to read RRD file at {path}: ", "")
            if "exceeds file size" in reason or "unexpected end" in reason.lower():
                raise UserError(f"{path} is truncated ({reason})") from None
            raise UserError(f"{path} is not a readable Rerun recording ({reason})") from None
    if any("no footer" in str(w.message) for w in caught):
        # a writer that died (or a file cut short at a message boundary) leaves no footer
        raise UserError(f"{path} is truncated (no Rerun footer): the recording was not finished")
    return chunks, stores[0].application_id


def read_recording(path: str | Path) -> Recording:
    """Load a recording and classify it; raises UserError if it cannot be read."""
    path = Path(path)
    chunks, app_id = _load_chunks(path)
    entities = sorted({c.entity_path for c in chunks if not c.entity_path.startswith(L.PROPERTIES)})
    timelines = sorted({t for c in chunks for t in c.timeline_names})
    rec = Recording(
        path=path,
        kind="unknown",
        document={},
        entities=entities,
        timelines=timelines,
        duration=None,
        frames=None,
        kicks=None,
        application_id=app_id,
        environment=_environment(chunks),
        _chunks=chunks,
    )
    for kind, entity in L.INFO_ENTITIES.items():
        texts = rec.static(entity, "TextDocument:text")
        if not texts:
            continue
        text = texts[0]
        try:
            doc = json.loads(text)
        except json.JSONDecodeError:
            raise UserError(f"{path}: the {kind} document at {entity} is not JSON") from None
        if isinstance(doc, dict) and doc.get("kind") == kind:
            rec.kind, rec.document = kind, doc
            break
    sim, frames, kicks = [], set(), set()
    for c in chunks:
        if c.is_static:
            continue
        b = c.to_record_batch()
        names = b.schema.names
        if L.SIM_TIME in names:
            sim.extend(_times(b.column(L.SIM_TIME)))
        if L.FRAME in names:
            frames.update(b.column(L.FRAME).to_pylist())
        if L.KICK in names:
            kicks.update(b.column(L.KICK).to_pylist())
    if sim:
        rec.duration = float(max(sim) - min(sim))
    if frames:
        rec.frames = len(frames)
    if kicks:
        rec.kicks = len(kicks)
    return rec
