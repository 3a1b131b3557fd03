"""The one result store and the runner: torn lines, named differences, the lock."""

import json
import os
import signal
import subprocess
import sys

import pytest

from fkmujoco.errors import UserError
from fkmujoco.experiments.runner import LocalBackend, make_backend
from fkmujoco.experiments.store import FolderLock, Table, check_config, write_config


def _parse(row):
    return {"a": int(row["a"]), "b": float(row["b"])}


def test_torn_last_line_dropped_other_damage_named(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("a,b\r\n1,0.5\r\n2,0.2")  # the last line lost its end: torn
    t = Table(p, ("a", "b"), _parse)
    assert t.read() == [{"a": 1, "b": 0.5}]
    t.open(t.read())
    t.append({"a": 3, "b": 0.25})
    t.close()
    assert t.read() == [{"a": 1, "b": 0.5}, {"a": 3, "b": 0.25}]
    p.write_text("a,b\r\n1,x\r\n2,0.2\r\n")
    with pytest.raises(UserError, match="t.csv:2"):
        t.read()
    p.write_text("a,c\r\n")
    with pytest.raises(UserError, match="header"):
        t.read()


def test_config_check_names_the_option_and_ignores_the_environment(tmp_path, capsys):
    p = tmp_path / "run.json"
    write_config(p, {"runs": 2, "kicks": 5, "environment": {"python": "3.0"}})
    with pytest.raises(UserError, match="kicks was 5, now 6"):
        check_config(p, {"runs": 2, "kicks": 6, "environment": {"python": "3.1"}})
    assert check_config(p, {"runs": 2, "kicks": 6}, growable=("kicks",))["runs"] == 2
    check_config(p, {"runs": 2, "kicks": 5, "environment": {"python": "3.1"}})
    assert "python: 3.0 -> 3.1" in capsys.readouterr().err


def test_a_second_run_into_a_locked_folder_is_refused(tmp_path):
    with FolderLock(tmp_path):
        code = (
            "import sys; from fkmujoco.experiments.store import FolderLock\n"
            f"try:\n    FolderLock({str(tmp_path)!r}).__enter__()\n"
            "except Exception as e:\n    print(e); sys.exit(2)\n"
        )
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        assert r.returncode == 2 and "in use by another run" in r.stdout
    with FolderLock(tmp_path):  # released
        pass


def _square(task):
    return {"task": task, "square": task * task}


def _init(tag):
    assert tag == "ok"


def test_local_backend_yields_every_result_and_ray_is_named():
    got = list(LocalBackend(2).run(_init, ("ok",), _square, list(range(20))))
    assert sorted(r["square"] for r in got) == [i * i for i in range(20)]
    with pytest.raises(UserError, match="workers"):
        LocalBackend(0)
    with pytest.raises(UserError, match="unknown backend"):
        make_backend("slurm", 1)


def test_config_json_roundtrip(tmp_path):
    p = tmp_path / "c.json"
    write_config(p, {"x": (1, 2)})
    assert json.loads(p.read_text()) == {"x": [1, 2]}
    check_config(p, {"x": (1, 2)})


def test_a_forked_child_does_not_keep_the_folder_locked_and_a_stale_lock_is_taken_over(
    tmp_path, capsys
):
    """A run killed with its pool workers still alive (an older fkmujoco's orphans, or
    any forked child) must not leave the folder locked: the child closes the lock it
    inherited, and the next run takes the lock over, saying so in one line."""
    code = (
        "import os, sys, time\n"
        "from fkmujoco.experiments.store import FolderLock\n"
        f"FolderLock({str(tmp_path)!r}).__enter__()\n"
        "child = os.fork()\n"
        "if child == 0:\n"
        "    time.sleep(60); os._exit(0)\n"
        "print(os.getpid(), child, flush=True)\n"
        "os._exit(0)  # killed: no clean release\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    dead, child = map(int, run.stdout.split())
    try:
        assert os.path.exists(f"/proc/{child}") or sys.platform != "linux"  # still running
        with FolderLock(tmp_path):
            pass
        err = capsys.readouterr().err.splitlines()
        assert err == [
            f"fkmujoco: warning: {tmp_path}: run {dead} ended without releasing it (killed or "
            "crashed); this run takes its lock over"
        ]
        with FolderLock(tmp_path):  # a clean release names no owner
            pass
        assert capsys.readouterr().err == ""
    finally:
        os.kill(child, signal.SIGKILL)
