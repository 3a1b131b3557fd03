"""fkmujoco: RoboCup SSL offensive free kicks in MuJoCo, and online plan learning."""

import os as _os

# dm_control probes for an OpenGL backend at import; this package never renders
# through it, and a headless machine would print a GLFW warning otherwise.
_os.environ.setdefault("MUJOCO_GL", "disable")


def __getattr__(name: str) -> str:
    """``fkmujoco.__version__``: the installed version (pyproject.toml's, the one place it
    is written), looked up when asked for, not at every import."""
    if name == "__version__":
        from fkmujoco.provenance import package_version

        return package_version("fkmujoco")
    raise AttributeError(f"module 'fkmujoco' has no attribute {name!r}")
