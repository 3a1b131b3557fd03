"""The library's own ``python -m`` tools (benchmarks, the docs' screenshots): argparse
parsers with ``--help``, and bad input refused with exit status 2."""

from __future__ import annotations

import importlib

import pytest

TOOLS = (
    "fkmujoco.envs.speed",
    "fkmujoco.physics.bench",
    "fkmujoco.recording.bench",
    "fkmujoco.recording.screenshots",
    "fkmujoco.learning.latency",
)


@pytest.mark.parametrize("name", TOOLS)
def test_every_tool_has_help_named_by_its_command(name, capsys):
    with pytest.raises(SystemExit) as e:
        importlib.import_module(name).main(["--help"])
    assert e.value.code == 0
    assert capsys.readouterr().out.startswith(f"usage: python -m {name}")


@pytest.mark.parametrize(
    "name, argv",
    [
        ("fkmujoco.envs.speed", ["0"]),
        ("fkmujoco.envs.speed", ["many"]),
        ("fkmujoco.physics.bench", ["--seconds", "0"]),
        ("fkmujoco.recording.bench", ["--frames", "1"]),
        ("fkmujoco.learning.latency", ["--plans", "x"]),
    ],
)
def test_bad_input_is_refused_before_anything_runs(name, argv, capsys):
    with pytest.raises(SystemExit) as e:
        importlib.import_module(name).main(argv)
    assert e.value.code == 2
    assert "error:" in capsys.readouterr().err
