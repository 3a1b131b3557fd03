"""Offscreen RGB frames of the simulated field from a fixed camera (MuJoCo's ``Renderer``).

The simulator compiles the scene lean (``compiled_model``: no robot shells, no field
markings), so frames come from a second model, the full scene of the same options,
whose joint positions are copied from the simulator's data (the joints are the same
in both models; they are matched by name) and posed with ``mj_kinematics`` and
``mj_camlight`` on the renderer's own ``MjData``. Rendering therefore never writes to
the simulator: an episode is the same bit for bit with frames taken or not.

Headless OpenGL: the package sets ``MUJOCO_GL=disable`` when the user has not chosen
a backend (dm_control would otherwise probe for a display at import), so MuJoCo's
Python renderer has no context class. :func:`offscreen_backend` gives it one the
first time a frame is asked for: the one ``MUJOCO_GL`` names if it was set before
Python imported MuJoCo, else EGL where ``libEGL`` is found (Mesa's software driver on
a machine without a GPU), else OSMesa where ``libOSMesa`` is, else a one-line
:class:`~fkmujoco.errors.UserError`.

Shadows and reflections are off: on Mesa's software rasteriser they triple a frame's
cost (about 33 against 100 ms at 640 x 360 on the project machine, at a load of 4-7:
docs/reports/rl-tools.md) and draw only the robots' small shadows.
"""

from __future__ import annotations

import ctypes.util
import functools
import os
import sys

import mujoco
import numpy as np

from fkmujoco.constants import BROADCAST_CAMERA, FRAME_HEIGHT, FRAME_WIDTH, TEAMS
from fkmujoco.errors import UserError
from fkmujoco.physics.scene import SceneOptions, robot_name, scene_xml

BACKENDS = {"egl": "EGL", "osmesa": "OSMesa"}
"""MUJOCO_GL values that render without a display, and the library each needs."""
_OFF = ("disable", "disabled", "off", "false", "0")


def _gl_module():
    """The module whose ``GLContext`` MuJoCo's ``Renderer`` instantiates."""
    return sys.modules[mujoco.Renderer.__module__].gl_context


def offscreen_backend() -> str:
    """Make sure MuJoCo's ``Renderer`` has an OpenGL context class; return its backend.

    Raises a one-line UserError when no backend can be loaded here."""
    gl = _gl_module()
    chosen = os.environ.get("MUJOCO_GL", "").strip().lower()
    if getattr(gl, "GLContext", None) is not None:
        return chosen or "glfw"  # chosen before MuJoCo was imported (MuJoCo's default: GLFW)
    platform = os.environ.get("PYOPENGL_PLATFORM", "").strip().lower()
    if platform in BACKENDS:
        order = [platform]
    elif chosen in BACKENDS:
        order = [chosen]
    else:
        order = [b for b, lib in BACKENDS.items() if ctypes.util.find_library(lib)]
    if not order:
        raise UserError(
            "rgb_array frames need offscreen OpenGL and neither libEGL nor libOSMesa is "
            "installed (Debian: apt-get install libegl1 libgl1-mesa-dri, or libosmesa6)"
        )
    backend = order[0]
    try:
        module = __import__(f"mujoco.{backend}", fromlist=["GLContext"])
    except (ImportError, OSError) as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise UserError(f"cannot load MuJoCo's {BACKENDS[backend]} backend: {first}") from None
    gl.GLContext = module.GLContext
    return backend


@functools.lru_cache(maxsize=4)
def render_model(options: SceneOptions) -> mujoco.MjModel:
    """The full scene (every visual geom) of ``options``, compiled once per process."""
    return mujoco.MjModel.from_xml_string(scene_xml(options))


def _joint_width(model: mujoco.MjModel, j: int) -> int:
    kind = model.jnt_type[j]
    if kind == mujoco.mjtJoint.mjJNT_FREE:
        return 7
    if kind == mujoco.mjtJoint.mjJNT_BALL:
        return 4
    return 1


def qpos_map(source: mujoco.MjModel, target: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """(source, target) qpos addresses of the joints the two models share, by name."""
    src, dst = [], []
    for j in range(target.njnt):
        name = target.joint(j).name
        try:
            s = source.joint(name).id
        except KeyError:
            continue
        w = _joint_width(target, j)
        src += range(source.jnt_qposadr[s], source.jnt_qposadr[s] + w)
        dst += range(target.jnt_qposadr[j], target.jnt_qposadr[j] + w)
    return np.array(src, dtype=int), np.array(dst, dtype=int)


def check_size(width: object, height: object, options: SceneOptions | None = None) -> None:
    """Frame size in pixels: whole numbers from 16 up to the scene's offscreen buffer."""
    vis = render_model(options or SceneOptions()).vis.global_
    for name, value, top in (("width", width, vis.offwidth), ("height", height, vis.offheight)):
        if (
            isinstance(value, bool)
            or not isinstance(value, int | np.integer)
            or not (16 <= value <= top)
        ):
            raise UserError(f"{name} {value!r} must be a whole number of pixels from 16 to {top}")


def check_camera(camera: object, options: SceneOptions | None = None) -> str:
    """The name of one of the scene's cameras, or a UserError naming the bad one."""
    model = render_model(options or SceneOptions())
    names = [model.camera(i).name for i in range(model.ncam)]
    if camera not in names:
        raise UserError(f"unknown camera {camera!r} (choose from {', '.join(names)})")
    return str(camera)


class FieldRenderer:
    """RGB frames, ``(height, width, 3)`` uint8, of a simulator's world from one camera.

    Made on first use by the environments (an OpenGL context costs about a second);
    :meth:`close` frees the context."""

    def __init__(
        self,
        options: SceneOptions | None = None,
        width: int = FRAME_WIDTH,
        height: int = FRAME_HEIGHT,
        camera: str = BROADCAST_CAMERA,
    ) -> None:
        self.options = options or SceneOptions()
        check_size(width, height, self.options)
        self.camera = check_camera(camera, self.options)
        self.model = render_model(self.options)
        self.backend = offscreen_backend()
        self.data = mujoco.MjData(self.model)
        try:
            self._renderer = mujoco.Renderer(self.model, height=int(height), width=int(width))
        except Exception as exc:  # the context: no display, no driver, a broken library
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise UserError(
                f"cannot open an offscreen OpenGL context with MUJOCO_GL={self.backend}: {first} "
                "(set MUJOCO_GL=egl or MUJOCO_GL=osmesa before starting Python)"
            ) from None
        self._maps: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        m = self.model
        names = [robot_name(t, i) for t in TEAMS for i in range(self.options.robots_per_team)]
        self._pose_qpos = np.array(
            [[m.jnt_qposadr[m.joint(f"{n}/{j}").id] for j in ("x", "y", "yaw")] for n in names]
        )
        self._ball_qpos = int(m.jnt_qposadr[m.joint("ball").id])

    def render(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """A frame of the world in ``data`` (a simulator's model and data; only read)."""
        key = id(model)
        if key not in self._maps:
            self._maps = {key: qpos_map(model, self.model)}
        src, dst = self._maps[key]
        self.data.qpos[dst] = data.qpos[src]
        return self._draw()

    def render_state(self, robot_pose: np.ndarray, ball_pos: np.ndarray) -> np.ndarray:
        """A frame of robots at ``robot_pose`` (12 x (x, y, yaw)) and the ball at ``ball_pos``,
        everything else at rest (kickers retracted, the ball unrotated)."""
        d, a = self.data, self._ball_qpos
        d.qpos[:] = self.model.qpos0
        d.qpos[self._pose_qpos] = robot_pose
        d.qpos[a : a + 3] = ball_pos
        d.qpos[a + 3 : a + 7] = (1.0, 0.0, 0.0, 0.0)
        return self._draw()

    def _draw(self) -> np.ndarray:
        m, d = self.model, self.data
        mujoco.mj_kinematics(m, d)
        mujoco.mj_camlight(m, d)
        r = self._renderer
        r.update_scene(d, camera=self.camera)
        r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
        return r.render()

    def close(self) -> None:
        if getattr(self, "_renderer", None) is not None:
            self._renderer.close()
            self._renderer = None
