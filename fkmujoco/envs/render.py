"""What both environments share for ``render_mode``: the modes, their check, the frames.

``"rrd"``: Rerun recordings, written by each environment. ``"rgb_array"``: a
``(height, width, 3)`` uint8 frame of MuJoCo's offscreen renderer from the scene's
fixed ``broadcast`` camera (:class:`~fkmujoco.physics.render.FieldRenderer`), made on
the first :meth:`FrameSource.frame` call, so that an environment made with
``render_mode="rgb_array"`` and never rendered (stable-baselines3 makes every
environment that way) opens no OpenGL context. ``"human"`` is not native:
``gymnasium.make(..., render_mode="human")`` wraps the ``rgb_array`` frames in
Gymnasium's ``HumanRendering`` (pygame and a display), and ``"rgb_array_list"`` in
``RenderCollection``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from gymnasium import logger

from fkmujoco.constants import (
    BROADCAST_CAMERA,
    FIELD_2015,
    FRAME_HEIGHT,
    FRAME_WIDTH,
    N_ROBOTS,
    ROBOTS_PER_TEAM,
)

if TYPE_CHECKING:
    from fkmujoco.physics.render import FieldRenderer

RENDER_MODES = ["rrd", "rgb_array"]


def check_render_mode(mode: object, modes: list[str]) -> object:
    """``mode`` as given; a mode not in ``modes`` is warned about as ``gymnasium.make``
    does (and then renders nothing: ``render()`` returns None)."""
    if mode is not None and mode not in modes:
        logger.warn(
            f"render_mode={mode!r} is not one of the environment's render modes {modes}: "
            "render() will return None"
        )
    return mode


def bench_pose(field=FIELD_2015) -> np.ndarray:
    """(12, 3) poses off the field, in a row beyond the far wall facing the field (yellow on
    the left, blue on the right): where the bandit's frame shows the robots before the
    episode's first kick, when only the ball on its spot is in play."""
    y = field.half_width + field.runoff + field.wall_thickness + 0.25
    x = np.r_[-2.5 + 0.4 * np.arange(ROBOTS_PER_TEAM), 0.5 + 0.4 * np.arange(ROBOTS_PER_TEAM)]
    return np.c_[x, np.full(N_ROBOTS, y), np.full(N_ROBOTS, -math.pi / 2)]


class FrameSource:
    """An environment's ``rgb_array`` frames: the size and camera checked when the
    environment is made, the renderer opened at the first frame."""

    def __init__(
        self,
        width: int = FRAME_WIDTH,
        height: int = FRAME_HEIGHT,
        camera_name: str = BROADCAST_CAMERA,
    ) -> None:
        from fkmujoco.physics.render import check_camera, check_size  # MuJoCo: only when used

        check_size(width, height)
        self.width, self.height = int(width), int(height)  # type: ignore[arg-type]
        self.camera_name = check_camera(camera_name)
        self._renderer: FieldRenderer | None = None

    @property
    def renderer(self) -> FieldRenderer:
        if self._renderer is None:
            from fkmujoco.physics.render import FieldRenderer

            self._renderer = FieldRenderer(
                width=self.width, height=self.height, camera=self.camera_name
            )
        return self._renderer

    def frame(self, sim) -> np.ndarray:
        """The world as ``sim`` (a :class:`~fkmujoco.physics.simulator.Simulator`) holds it."""
        return self.renderer.render(sim.model, sim.data)

    def frame_of(self, robot_pose: np.ndarray, ball_pos: np.ndarray) -> np.ndarray:
        return self.renderer.render_state(robot_pose, ball_pos)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
