"""Sub-commands of the ``fkmujoco`` command line, one module each.

Each module has ``register(subparsers)``, which adds its parser and sets
``func`` to a callable taking the parsed arguments and returning an exit code.
"""

COMMANDS = (
    "demo", "scene", "physics", "bench", "kick", "truth", "replay", "learn", "inspect",
    "serve", "view", "design",
)  # fmt: skip
