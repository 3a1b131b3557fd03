"""``fkmujoco/FreeKickBandit-v0``: the paper's decision problem as a Gymnasium env.

Observation: the free kick's ball position (metres, field frame), a ``Box`` over the
spot range (default the truth study's quadrant). Action: ``Discrete(len(plans))``,
the index of the plan to run. One :meth:`step` plays one full simulated free kick
with that plan against the configured defense (:func:`fkmujoco.game.episode.run_episode`
on one warmed :class:`~fkmujoco.physics.simulator.Simulator`), rewards 1 for a goal
within the rules' 10 s and returns the kick's JSON fields in ``info`` (all but
``wall_seconds``, so that ``info`` too is fixed by the seed). An episode is
``kicks`` free kicks from spots drawn by the env's seeded generator; each kick's
episode seed comes from the same generator, so ``reset(seed=s)`` fixes the whole
episode. ``render_mode="rrd"`` writes every kick as a Rerun recording;
``render_mode="rgb_array"`` renders the field at the end of the last kick (before an
episode's first kick: the ball on its spot, the robots in a row beyond the far wall),
one frame a kick (``render_fps`` 1: a video shows each kick's end for a second).
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from fkmujoco.constants import BALL, BROADCAST_CAMERA, FRAME_HEIGHT, FRAME_WIDTH
from fkmujoco.envs.options import (
    QUADRANT_X,
    QUADRANT_Y,
    QuadrantSpots,
    check_count,
    check_defense,
    check_reset_options,
    resolve_plans,
)
from fkmujoco.envs.render import RENDER_MODES, FrameSource, bench_pose, check_render_mode
from fkmujoco.errors import UserError

DEFAULT_KICKS = 40
"""Free kicks per episode (the issue's default; the paper's runs are longer)."""
SEED_HIGH = 2**31 - 1
"""Episode seeds are drawn from [0, SEED_HIGH), as the learner's sim source does."""


class FreeKickBanditEnv(gym.Env):
    """One step, one simulated free kick; see the module docstring."""

    metadata = {"render_modes": RENDER_MODES, "render_fps": 1}

    def __init__(
        self,
        defense: str = "combined",
        plans: object = None,
        kicks: int = DEFAULT_KICKS,
        x_range: object = QUADRANT_X,
        y_range: object = QUADRANT_Y,
        vision_noise: float = 0.0,
        render_mode: str | None = None,
        record_dir: str | Path | None = None,
        width: int = FRAME_WIDTH,
        height: int = FRAME_HEIGHT,
        camera_name: str = BROADCAST_CAMERA,
    ) -> None:
        self.defense = check_defense(defense)
        self.plans = resolve_plans(plans)
        self.plan_ids = [p.id for p in self.plans]
        self.kicks = check_count("kicks", kicks)
        self.spots = QuadrantSpots(x_range, y_range)
        if not isinstance(vision_noise, int | float) or not vision_noise >= 0:
            raise UserError(f"vision_noise {vision_noise!r} must be a number >= 0")
        self.vision_noise = float(vision_noise)
        self.render_mode = check_render_mode(render_mode, self.metadata["render_modes"])
        self.record_dir = None if record_dir is None else Path(record_dir)
        self._frame_source = (
            FrameSource(width, height, camera_name) if render_mode == "rgb_array" else None
        )
        self.observation_space = spaces.Box(self.spots.low, self.spots.high, dtype=np.float64)
        self.action_space = spaces.Discrete(len(self.plans))
        self._sim = None  # made on the first reset: compiling the scene is the costly part
        self._spot = self.spots.low.copy()
        self._kick = 0
        self.last_recording: Path | None = None
        self.last_wall_seconds: float | None = None
        """Wall time of the last kick (kept out of ``info``, which the seed fixes)."""

    # ------------------------------------------------------------------ API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict]:
        check_reset_options("fkmujoco/FreeKickBandit-v0", options)
        super().reset(seed=seed)
        if self._sim is None:
            from fkmujoco.physics.simulator import Simulator

            self._sim = Simulator()
        self._kick = 0
        self._spot = self.spots(self.np_random)
        return self._spot.copy(), {"kick": 0}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        from fkmujoco.game.episode import run_episode

        if self._sim is None:
            raise UserError("call reset() before step()")
        if self._kick >= self.kicks:
            raise UserError(f"the episode's {self.kicks} kicks are played; call reset()")
        if not self.action_space.contains(action):
            raise UserError(f"action {action!r} is not a plan index 0..{len(self.plans) - 1}")
        plan = self.plans[int(action)]
        seed = int(self.np_random.integers(SEED_HIGH))
        record = self.render_mode == "rrd"
        res = run_episode(
            plan,
            self.defense,
            (float(self._spot[0]), float(self._spot[1])),
            seed,
            plans=self.plans,
            record=record,
            vision_noise=self.vision_noise,
            sim=self._sim,
        )
        # every field of the kick's JSON but its wall time: info is a function of the seed
        info = {k: v for k, v in res.info.items() if k != "wall_seconds"}
        info["kick"] = self._kick
        self.last_wall_seconds = float(res.info["wall_seconds"])
        if record:
            from fkmujoco.recording.episode import write_episode_recording

            if self.record_dir is None:
                self.record_dir = Path(tempfile.mkdtemp(prefix="fkmujoco-bandit-"))
            self.record_dir.mkdir(parents=True, exist_ok=True)
            path = self.record_dir / f"kick_{self._kick:04d}.rrd"
            write_episode_recording(res.trace, path)
            self.last_recording = path
            info["recording"] = str(path)
        self._kick += 1
        terminated = self._kick >= self.kicks
        if not terminated:
            self._spot = self.spots(self.np_random)
        return self._spot.copy(), float(res.info["reward"]), terminated, False, info

    def render(self) -> np.ndarray | str | None:
        """``"rgb_array"``: the field at the end of the last kick (see the module docstring);
        ``"rrd"``: the path of the last kick's recording."""
        if self.render_mode == "rgb_array":
            if self._sim is None:
                raise UserError("call reset() before render()")
            if self._kick == 0:
                ball = np.array([self._spot[0], self._spot[1], BALL.radius])
                return self._frame_source.frame_of(bench_pose(), ball)
            return self._frame_source.frame(self._sim)
        if self.render_mode != "rrd" or self.last_recording is None:
            return None
        return str(self.last_recording)

    def close(self) -> None:
        """Free the OpenGL context of ``"rgb_array"`` frames."""
        if self._frame_source is not None:
            self._frame_source.close()
