"""fkmujoco: RoboCup SSL offensive free kicks in MuJoCo, and online plan learning."""

import os as _os

# dm_control probes for an OpenGL backend at import; this package never renders
# through it, and a headless machine would print a GLFW warning otherwise.
_os.environ.setdefault("MUJOCO_GL", "disable")

__version__ = "0.1.0"
