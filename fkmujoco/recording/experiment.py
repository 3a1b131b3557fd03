"""A learning experiment as a Rerun recording: kicks, GP maps, regret curves.

Kicks arrive one at a time from the learner, seconds apart, so plain
``rr.log`` per kick is cheap enough here; only the finished regret curves go
through ``send_columns``. Everything is on the "kick" sequence timeline, so
scrubbing it replays how the GP's mean and sigma maps of each plan evolve.
"""

from __future__ import annotations

import colorsys
from collections import Counter, defaultdict
from collections.abc import Mapping
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from fkmujoco.constants import FIELD_2015, FieldGeometry
from fkmujoco.errors import UserError
from fkmujoco.files import discard as discard_file
from fkmujoco.files import replace_with, temporary_name
from fkmujoco.recording import layout as L
from fkmujoco.recording.episode import info_document, open_recording, to_jsonable, up_to_cursor
from fkmujoco.recording.field import log_field


def plan_colors(plans: list[str]) -> dict[str, tuple[int, int, int, int]]:
    """Evenly spaced hues, stable for a given plan order."""
    out = {}
    for i, p in enumerate(plans):
        r, g, b = colorsys.hsv_to_rgb(i / max(len(plans), 1), 0.75, 0.95)
        out[p] = (int(255 * r), int(255 * g), int(255 * b), 255)
    return out


def gp_image(values: np.ndarray) -> np.ndarray:
    """(ny, nx) over increasing y -> image rows with +y at the top, as on a field map."""
    return np.flipud(np.asarray(values, dtype=np.float32))


def experiment_blueprint(plans: list[str]) -> rrb.Blueprint:
    """Field with the kick spots and the learning curves (up to the kick on screen)
    beside a grid of GP maps."""
    maps = []
    for p in plans:
        maps.append(rrb.Spatial2DView(origin=f"{L.GP}/{p}/mean", name=f"{p}: mean"))
        maps.append(rrb.Spatial2DView(origin=f"{L.GP}/{p}/sigma", name=f"{p}: sigma"))
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial3DView(
                    origin=L.WORLD,
                    name="kick spots",
                    line_grid=rrb.LineGrid3D(visible=False),
                    eye_controls=rrb.EyeControls3D(
                        position=(2.4, -1.2, 5.5), look_target=(2.4, 1.2, 0.0), eye_up=(0, 0, 1)
                    ),
                ),
                rrb.TimeSeriesView(
                    origin=L.CUM_REGRET,
                    name="cumulative regret per run",
                    time_ranges=up_to_cursor([L.KICK]),
                ),
                rrb.TimeSeriesView(
                    origin=L.REGRET_CURVES,
                    name="regret curves (mean, 95% CI)",
                    time_ranges=up_to_cursor([L.KICK]),
                ),
                rrb.TextLogView(origin="/kicks", name="kicks"),
                row_shares=[6, 2, 2, 2],
            ),
            rrb.Grid(*maps, grid_columns=2, name="GP maps"),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline=L.KICK),
        collapse_panels=True,
    )


class ExperimentRecorder:
    """Writes one experiment's recording as it runs; ``close()`` finishes the file.

    ``grid_x``/``grid_y`` are the cell centres of the GP maps (field
    coordinates, increasing), kept in the info document so a reader can put
    map pixels back on the field.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        policy: str,
        defense: str,
        plans: list[str],
        grid_x: np.ndarray | list[float],
        grid_y: np.ndarray | list[float],
        field: FieldGeometry = FIELD_2015,
        mean_range: tuple[float, float] = (0.0, 1.0),
        sigma_range: tuple[float, float] | None = None,
        application_id: str = "fkmujoco",
        study: Mapping[str, Any] | None = None,
    ) -> None:
        if not plans:
            raise UserError("an experiment recording needs at least one plan")
        self.path = Path(path)
        self.study = None if study is None else dict(study)
        """The experiment's record (``run.json``'s options), kept in the info document so
        that a later run can tell its own recording from another's."""
        # written beside the file and renamed over it by close(): whole or not at all
        self._tmp = temporary_name(self.path)
        self.policy, self.defense, self.plans = policy, defense, list(plans)
        self.grid_x = np.asarray(grid_x, dtype=float)
        self.grid_y = np.asarray(grid_y, dtype=float)
        self.field = field
        self.mean_range = mean_range
        self.sigma_range = sigma_range
        self.colors = plan_colors(self.plans)
        self._spots: dict[int, list[tuple[float, float, str, float]]] = defaultdict(list)
        self._cum_regret: dict[int, float] = defaultdict(float)
        self._rewards: list[float] = []
        self._plan_counts: Counter[str] = Counter()
        self._curves: dict[str, dict] = {}
        self._maps_logged = 0
        self._closed = False
        if not self.path.parent.is_dir():
            raise UserError(
                f"cannot write recording {self.path}: folder {self.path.parent} does not exist"
            )
        self._rec = open_recording(self._tmp, application_id, experiment_blueprint(self.plans))
        self._rec.send_recording_name(f"experiment {policy} vs {defense}")
        self._rec.log(L.WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        log_field(self._rec, field, L.FIELD)
        self._write_info()

    # -- the file's JSON document -------------------------------------------------
    def _info(self) -> dict:
        return {
            "policy": self.policy,
            "defense": self.defense,
            "plans": self.plans,
            "grid_x": self.grid_x.tolist(),
            "grid_y": self.grid_y.tolist(),
            "field": self.field.name,
            "gp_image_rows": "row 0 is the largest grid_y (field map orientation)",
            **({} if self.study is None else {"study": self.study}),
        }

    def summary(self) -> dict:
        """Counts and totals so far: what ``inspect`` reports for an experiment."""
        runs = sorted(self._spots)
        return {
            "runs": len(runs),
            "kicks": sum(len(v) for v in self._spots.values()),
            "kicks_per_run": {str(r): len(self._spots[r]) for r in runs},
            "plan_counts": dict(self._plan_counts),
            "mean_reward": float(np.mean(self._rewards)) if self._rewards else None,
            "cumulative_regret": {str(r): self._cum_regret[r] for r in runs},
            "gp_map_updates": self._maps_logged,
            "regret_curves": self._curves,
        }

    def _write_info(self) -> None:
        doc = info_document(
            "experiment", {"info": self._info(), "summary": to_jsonable(self.summary())}
        )
        self._rec.log(L.EXPERIMENT_INFO, rr.TextDocument(doc), static=True)

    # -- per kick ---------------------------------------------------------------------
    def log_kick(
        self,
        k: int,
        run: int,
        spot: tuple[float, float],
        plan: str,
        reward: float,
        regret: float | None,
    ) -> None:
        """One free kick of run ``run`` (kick ``k`` of that run); ``regret`` is None
        without a true map (learning from the simulator alone)."""
        rec = self._rec
        rec.set_time(L.KICK, sequence=int(k))
        x, y = float(spot[0]), float(spot[1])
        self._spots[run].append((x, y, plan, float(reward)))
        self._cum_regret[run] += float(regret or 0.0)
        self._rewards.append(float(reward))
        self._plan_counts[plan] += 1
        hist = self._spots[run]
        rec.log(
            f"{L.SPOTS}/run{run}",
            rr.Points3D(
                [(px, py, 0.02) for px, py, _, _ in hist],
                colors=[self.colors.get(p, (200, 200, 200, 255)) for _, _, p, _ in hist],
                radii=[0.07 if r > 0 else 0.035 for _, _, _, r in hist],
            ),
        )
        rec.log(
            f"{L.SPOTS}/latest",
            rr.Points3D(
                [(x, y, 0.03)],
                colors=[self.colors.get(plan, (200, 200, 200, 255))],
                radii=0.1,
                labels=[f"{plan}: {reward:g}"],
                show_labels=True,
            ),
        )
        rec.log(f"{L.REWARDS}/run{run}", rr.Scalars(float(reward)))
        if regret is not None:
            rec.log(f"{L.REGRET}/run{run}", rr.Scalars(float(regret)))
            rec.log(f"{L.CUM_REGRET}/run{run}", rr.Scalars(self._cum_regret[run]))
        shown = "n/a" if regret is None else f"{regret:.3f}"
        rec.log(
            L.KICK_LOG,
            rr.TextLog(
                f"run {run} kick {k}: {plan} at ({x:.2f}, {y:.2f}) "
                f"reward {reward:g} regret {shown}",
                level="INFO" if reward > 0 else "DEBUG",
            ),
        )

    def log_gp_maps(
        self, k: int, means: dict[str, np.ndarray], sigmas: dict[str, np.ndarray]
    ) -> None:
        """Each plan's GP mean and sigma over the grid, (ny, nx), after kick ``k``.

        Logged as depth images with a fixed colour range so colours compare
        across kicks; hovering a pixel shows the value.
        """
        rec = self._rec
        rec.set_time(L.KICK, sequence=int(k))
        shape = (len(self.grid_y), len(self.grid_x))
        for plan in self.plans:
            for name, maps, rng in (
                ("mean", means, self.mean_range),
                ("sigma", sigmas, self.sigma_range),
            ):
                if plan not in maps:
                    continue
                img = gp_image(maps[plan])
                if img.shape != shape:
                    raise ValueError(
                        f"GP {name} map of {plan} has shape {img.shape}, grid is {shape}"
                    )
                if rng is None:  # the prior's sigma is the largest the map will show
                    rng = self.sigma_range = (0.0, float(np.nanmax(img)) or 1.0)
                rec.log(
                    f"{L.GP}/{plan}/{name}",
                    rr.DepthImage(img, meter=1.0, colormap="viridis", depth_range=rng),
                )
        self._maps_logged += 1

    def log_regret_curve(
        self, policy: str, regret_mean: np.ndarray, regret_ci95: np.ndarray
    ) -> None:
        """Mean cumulative regret over kicks and its 95 % half-width, one policy."""
        mean = np.asarray(regret_mean, dtype=float)
        ci = np.asarray(regret_ci95, dtype=float)
        if ci.shape != mean.shape:
            raise ValueError(f"regret_ci95 has shape {ci.shape}, regret_mean {mean.shape}")
        kicks = [rr.TimeColumn(L.KICK, sequence=np.arange(len(mean)))]
        base = f"{L.REGRET_CURVES}/{policy}"
        color = plan_colors([policy, *self.plans])[policy]
        faint = (*color[:3], 110)
        self._rec.log(
            f"{base}/mean", rr.SeriesLines(names=policy, colors=color, widths=2), static=True
        )
        for part, values in (("ci_low", mean - ci), ("ci_high", mean + ci)):
            self._rec.log(
                f"{base}/{part}",
                rr.SeriesLines(names=f"{policy} {part}", colors=faint, widths=1),
                static=True,
            )
            self._rec.send_columns(f"{base}/{part}", kicks, rr.Scalars.columns(scalars=values))
        self._rec.send_columns(f"{base}/mean", kicks, rr.Scalars.columns(scalars=mean))
        self._curves[policy] = {
            "kicks": int(len(mean)),
            "final_mean": float(mean[-1]) if len(mean) else None,
            "final_ci95": float(ci[-1]) if len(ci) else None,
        }

    # -- finishing -----------------------------------------------------------------------
    def close(self) -> None:
        """Write the final summary and the file's footer, then put the file in its place
        (a temporary file until now: a run killed before this leaves the old file as it
        was); safe to call twice."""
        if self._closed:
            return
        self._closed = True
        try:
            self._write_info()
            self._rec.flush()
            self._rec.disconnect()
            replace_with(self._tmp, self.path)
        except BaseException:
            discard_file(self._tmp)
            raise

    def discard(self) -> None:
        """Stop writing and leave the file at ``path`` as it was (an aborted recording)."""
        if self._closed:
            return
        self._closed = True
        try:
            self._rec.disconnect()
        finally:
            discard_file(self._tmp)

    def __enter__(self) -> ExperimentRecorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if exc_type is None:
            self.close()
        else:
            self.discard()
