"""``fkmujoco --help``, ``--version`` and every ``SUB --help`` answer at once: no heavy
import."""

import subprocess
import sys

import pytest

from fkmujoco.commands import COMMANDS

HEAVY = ("numpy", "mujoco", "sklearn", "numba", "scipy", "rerun", "dm_control")
PROBE = """
import sys, time, io, contextlib
t = time.process_time()
from fkmujoco.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    code = main({argv!r})
dt = time.process_time() - t
heavy = [m for m in {heavy!r} if m in sys.modules]
print(code, dt, ",".join(heavy))
"""


@pytest.mark.parametrize("argv", [["--help"], ["--version"]] + [[c, "--help"] for c in COMMANDS])
def test_help_is_fast_and_loads_nothing_heavy(argv):
    """CPU time of the CLI's own work (imports, parser, help), interpreter start
    aside: wall time on this shared 2-core machine mostly measures the others."""
    out = subprocess.run(
        [sys.executable, "-c", PROBE.format(argv=argv, heavy=HEAVY)],
        capture_output=True, text=True, check=True,
    ).stdout.split()  # fmt: skip
    code, dt, heavy = int(out[0]), float(out[1]), out[2] if len(out) > 2 else ""
    assert code == 0 and heavy == "", (argv, heavy)
    assert dt < 0.5, f"{' '.join(argv)} took {dt:.2f} s of CPU"


def test_version_names_the_package_and_the_mujoco_it_runs_on():
    from importlib import metadata

    out = subprocess.run(
        [sys.executable, "-m", "fkmujoco", "--version"], capture_output=True, text=True, check=True
    ).stdout
    assert out == (
        f"fkmujoco {metadata.version('fkmujoco')} on MuJoCo {metadata.version('mujoco')} "
        f"(Python {sys.version.split()[0]})\n"
    )


def test_physics_help_names_the_studies():
    from fkmujoco.commands.physics import STUDY_NAMES
    from fkmujoco.physics.studies import STUDIES

    assert tuple(STUDIES) == STUDY_NAMES


def test_learn_help_names_every_policy():
    from fkmujoco.experiments.config import help_of
    from fkmujoco.experiments.learn_config import LearnConfig
    from fkmujoco.learning.registry import POLICIES

    help_ = help_of(LearnConfig.__dataclass_fields__["policy"])
    assert all(p in help_ for p in POLICIES)
    POLICIES.register("my-ucb", "fkmujoco.learning.policies:GPUCB")
    try:  # a script's learner shows too: the names are read when the parser is built
        assert "my-ucb" in help_of(LearnConfig.__dataclass_fields__["policy"])
    finally:
        POLICIES.unregister("my-ucb")
