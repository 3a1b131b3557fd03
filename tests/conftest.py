"""Fixtures shared by several test modules."""

import os

import pytest

from fkmujoco.experiments.ray_backend import LOOPBACK_ENV  # imports no Ray

# The suite's studies are throwaway, and a checkout being edited is dirty: the studies
# it starts (in this process and in the commands it runs) do not refuse a dirty tree.
# tests/test_robustness_dirty.py unsets it to test the refusal.
os.environ["FKMUJOCO_ALLOW_DIRTY"] = "1"
# Every Ray process the suite starts (the test cluster's nodes, private instances, the
# commands' drivers) takes the loopback address for its node: tests talk to 127.0.0.1
# only (fkmujoco.experiments.ray_backend.LOOPBACK_ENV says how; test_ray_backend.py
# checks the nodes' addresses).
for _key, _value in LOOPBACK_ENV.items():
    os.environ.setdefault(_key, _value)

TWO_PLANS = """
schema = 1
[[plan]]
id = "fk1"
name = "near post"
description = "short runs"
receivers = [
  { setup = [2.5, 1.2], target = [3.4, 1.6] },
  { setup = [2.4, 0.3], target = [3.2, 0.9] },
  { setup = [2.0, -0.6], target = [2.7, 0.1] },
  { setup = [1.8, 1.9], target = [2.6, 2.3] },
]
[[plan]]
id = "fk5"
name = "midfield charge"
description = "spread at midfield, then charge"
receivers = [
  { setup = [0.3, 2.2], target = [3.0, 1.6] },
  { setup = [0.0, 0.8], target = [3.1, 0.5] },
  { setup = [0.0, -0.8], target = [3.1, -0.6] },
  { setup = [0.3, -2.2], target = [3.0, -1.7] },
]
"""


@pytest.fixture(scope="session")
def two_plans_file(tmp_path_factory):
    """A plan file of two plans, for studies small enough for a test."""
    path = tmp_path_factory.mktemp("plans") / "two.toml"
    path.write_text(TWO_PLANS)
    return path


@pytest.fixture(scope="session")
def folder_bytes():
    """Read a study folder's files as {relative path: bytes} (its ``.lock`` left out), to
    compare before and after a run that must write nothing."""

    def read(folder):
        return {
            str(p.relative_to(folder)): p.read_bytes()
            for p in sorted(folder.rglob("*"))
            if p.is_file() and p.name != ".lock"
        }

    return read


@pytest.fixture
def one_line_error(capsys):
    """Call a study's ``main(argv)`` that must refuse its input: exit status 2 and one
    line on stderr (no traceback), which is returned."""

    def call(main, argv):
        status = main(argv)
        err = capsys.readouterr().err
        assert status == 2 and err.count("\n") == 1 and "Traceback" not in err, err
        return err

    return call
