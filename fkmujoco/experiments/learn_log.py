"""An online-learning experiment as a Rerun recording (``learn --record FILE.rrd``).

Every kick of every run; after each kick of run 0, the learner's GP mean and
sigma per plan on the fine grid; at the end, the regret curve. The GP maps come
from the log's own copy of run 0's policy, fed the same kicks: a policy's state
is a function of the kicks it was told (the resume relies on this too), so the
maps are the learner's own wherever run 0 was played, in this process or in a
worker (with ``--workers`` > 1 they were once silently missing).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from fkmujoco.constants import RULES, FieldGeometry
from fkmujoco.experiments.grids import image_grid
from fkmujoco.learning.loop import KickRecord


class ExperimentLog:
    """Streams kicks (and run 0's GP maps after each kick) into an experiment .rrd."""

    def __init__(
        self,
        path: str,
        policy: str,
        defense: str | None,
        built: Any,
        field: FieldGeometry,
        study: dict[str, Any] | None = None,
        floor: int = 0,
    ):
        from fkmujoco.recording.experiment import ExperimentRecorder

        self.grid = image_grid(field=field, rules=RULES)
        self.plans = list(built.plans)
        self.policy = built.factory()
        self.logged = 0
        self.floor = floor
        """Kicks the file at ``path`` holds now: an interrupted log replaces it only if
        it holds no fewer (a recording is never rewritten smaller)."""
        self.rec = ExperimentRecorder(
            path,
            policy=policy,
            defense=defense or "",
            plans=self.plans,
            grid_x=self.grid.xs,
            grid_y=self.grid.ys,
            field=field,
            study=study,
        )

    def __call__(self, rec: KickRecord) -> None:
        """One kick, played now or saved by an earlier run (a resume logs every saved
        kick first, so that the rebuilt file holds every kick of the experiment)."""
        self.logged += 1
        self.rec.log_kick(rec.kick, rec.run, (rec.x, rec.y), rec.plan, rec.reward, rec.regret)
        if rec.run != 0:
            return
        self.policy.update((rec.x, rec.y), rec.plan, rec.reward)
        bank = getattr(self.policy, "bank", None)
        if bank is None:
            return
        g = self.grid
        mu, sd = bank.predict(g.points[g.legal])
        means, sigmas = {}, {}
        for j, p in enumerate(self.plans):
            m = np.full(len(g.points), np.nan)
            v = np.full(len(g.points), np.nan)
            m[g.legal], v[g.legal] = mu[:, j], sd[:, j]
            means[p], sigmas[p] = m.reshape(g.shape), v.reshape(g.shape)
        self.rec.log_gp_maps(rec.kick, means, sigmas)

    def finish(self, result: dict[str, Any]) -> None:
        """The regret curve, then the file in its place."""
        if result.get("regret_mean") and result["regret_mean"][0] is not None:
            self.rec.log_regret_curve(
                result["policy"], result["regret_mean"], result["regret_ci95"]
            )
        self.rec.close()

    def abort(self) -> None:
        """An interrupted run: the file holds every kick logged so far (saved ones
        first), so it replaces the old one if that held no more kicks; else the old one
        stays."""
        if self.logged >= self.floor:
            self.rec.close()
        else:
            self.rec.discard()
