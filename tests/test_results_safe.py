"""Nothing finished is ever lost (issue 27, item 1) and the smaller points (item 8).

Each case is one the issue reproduced: a learn run with nothing to play rewrote its
recording empty; a resumed run's recording held only the kicks after the resume; a
rerun under ``ulimit -f 4`` cut a finished results.json to invalid JSON; ``kick
--record`` and ``scene --out`` overwrote a file silently (and ``kick`` played the whole
kick before finding its folder unwritable); and the smaller points, each refused in
one line now."""

from __future__ import annotations

import contextlib
import io
import json
import os
import resource
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fkmujoco.cli import main
from fkmujoco.errors import Exit, UserError
from fkmujoco.experiments.learn import LearnConfig, load_records, run_learning
from fkmujoco.experiments.store import FolderLock, Table
from fkmujoco.experiments.truth import TruthConfig, run_truth
from fkmujoco.files import atomic_files, atomic_open, temporary_name, write_atomic
from fkmujoco.recording.reader import read_recording

ROOT = Path(__file__).resolve().parents[1]


def snapshot(folder: Path) -> dict[str, tuple[bytes, int]]:
    """Every file's bytes and mtime (ns), the lock's aside (the last run's pid)."""
    return {
        str(p.relative_to(folder)): (p.read_bytes(), p.stat().st_mtime_ns)
        for p in sorted(folder.rglob("*"))
        if p.is_file() and p.name != ".lock"
    }


def cli(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(list(args))
    return rc, out.getvalue(), err.getvalue()


def run_cli(*args: str, limit: int | None = None, env: dict | None = None, cwd=None):
    """``python -m fkmujoco ARGS`` in a process of its own (a file size limit on it)."""

    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return subprocess.run(
        [sys.executable, "-m", "fkmujoco", *args], capture_output=True, text=True,
        timeout=600, preexec_fn=None if limit is None else apply, env=env, cwd=cwd,
    )  # fmt: skip


# ------------------------------------------------------------------ the atomic writer
def test_a_write_that_fails_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "results.json"
    path.write_text('{"old": true}\n')
    with pytest.raises(RuntimeError), atomic_open(path) as fh:
        fh.write('{"new": ')
        raise RuntimeError("the disk filled up here")
    assert path.read_text() == '{"old": true}\n'
    assert [p.name for p in tmp_path.iterdir()] == ["results.json"]


def test_files_replaced_together_are_all_old_or_all_new(tmp_path):
    a, b = tmp_path / "map.csv", tmp_path / "summary.json"
    a.write_text("old map\n"), b.write_text("old summary\n")
    with pytest.raises(OSError), atomic_files() as files:
        files.path(a).write_text("new map\n")
        raise OSError(27, "File too large")  # writing the summary failed
    assert (a.read_text(), b.read_text()) == ("old map\n", "old summary\n")
    with atomic_files() as files:
        files.path(a).write_text("new map\n")
        files.path(b).write_text("new summary\n")
    assert (a.read_text(), b.read_text()) == ("new map\n", "new summary\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map.csv", "summary.json"]


def test_a_write_of_the_same_bytes_leaves_the_file_alone(tmp_path):
    path = tmp_path / "map.csv"
    assert write_atomic(path, "x,y\n1,2\n", if_changed=True)
    stamp = path.stat().st_mtime_ns, path.stat().st_ino
    assert not write_atomic(path, "x,y\n1,2\n", if_changed=True)
    assert (path.stat().st_mtime_ns, path.stat().st_ino) == stamp
    assert write_atomic(path, "x,y\n1,3\n", if_changed=True)
    assert path.read_text() == "x,y\n1,3\n" and path.stat().st_ino != stamp[1]


def test_a_clean_table_is_appended_to_and_a_torn_one_rewritten(tmp_path):
    path = tmp_path / "kicks.csv"
    table = Table(path, ("a", "b"), lambda r: {"a": int(r["a"]), "b": r["b"]})
    table.open(table.read())
    table.append({"a": 1, "b": "x"})
    table.close()
    inode = path.stat().st_ino
    table.open(table.read())  # clean: appended to in place
    table.append({"a": 2, "b": "y"})
    table.close()
    assert path.stat().st_ino == inode and table.read() == [{"a": 1, "b": "x"}, {"a": 2, "b": "y"}]
    path.write_text(path.read_text() + "3,z")  # torn: no newline
    rows = table.read()
    assert rows == [{"a": 1, "b": "x"}, {"a": 2, "b": "y"}]
    table.open(rows)  # rewritten clean, atomically, before the next row
    table.append({"a": 3, "b": "z"})
    table.close()
    assert path.stat().st_ino != inode and len(table.read()) == 3


def test_a_killed_writers_temporaries_go_when_the_folder_is_locked(tmp_path):
    stale = temporary_name(tmp_path / "map_fine.csv")
    stale.write_text("half a map")
    other = tmp_path / ".notes.tmp"  # not a name the writer makes: kept
    other.write_text("mine")
    with FolderLock(tmp_path):
        pass
    assert not stale.exists() and other.exists()


# ------------------------------------------------------------------ learn and its recording
def _learn(tmp_path: Path, *extra: str, out: str | None = "L") -> list[str]:
    args = ["learn", "--runs", "2", "--kicks", "5", "--seed", "3", "--no-progress"]
    if out:
        args += ["--out", str(tmp_path / out)]
    return [*args, *extra]


def _kicks(rrd: Path) -> tuple:
    """What a learn recording holds: runs, kicks, kicks per run, plans chosen, reward."""
    s = read_recording(rrd).document["summary"]
    return s["runs"], s["kicks"], s["kicks_per_run"], s["plan_counts"], s["mean_reward"]


def test_a_learn_run_with_nothing_to_play_changes_no_file(tmp_path):
    """Issue: `learn --out D --record F.rrd` run a second time with the same options
    rewrote F.rrd empty (inspect: runs 0, kicks 0, 10 entities, 180 KB from 312 KB)."""
    (tmp_path / "L").mkdir()
    args = _learn(tmp_path, "--record", str(tmp_path / "L" / "F.rrd"))
    assert cli(*args)[0] == 0
    assert _kicks(tmp_path / "L" / "F.rrd")[:2] == (2, 10)
    before = snapshot(tmp_path / "L")
    rc, _, err = cli(*args)
    assert rc == 0 and "nothing new to play" in err
    assert snapshot(tmp_path / "L") == before


def test_a_resumed_learn_recording_holds_every_kick(tmp_path, monkeypatch):
    """Issue: after an interrupted run, the resumed .rrd held only the kicks played after
    the resume. Interrupted at its 7th kick (Ctrl-C as the reward comes in), resumed:
    the recording is the uninterrupted run's, kick for kick."""
    from fkmujoco.learning.sources import SurrogateSource

    whole = tmp_path / "whole"
    whole.mkdir()
    assert cli(*_learn(tmp_path, "--record", str(whole / "F.rrd"), out="whole"))[0] == 0

    part = tmp_path / "part"
    part.mkdir()
    args = _learn(tmp_path, "--record", str(part / "F.rrd"), out="part")
    real, calls = SurrogateSource.__call__, []

    def interrupted(self, spot, plan, rng):
        calls.append(1)
        if len(calls) == 7:
            raise KeyboardInterrupt
        return real(self, spot, plan, rng)

    monkeypatch.setattr(SurrogateSource, "__call__", interrupted)
    assert cli(*args)[0] == 130
    assert sum(len(v) for v in load_records(part / "records.csv").values()) == 6
    assert _kicks(part / "F.rrd")[:2] == (2, 6)  # what it played, whole
    monkeypatch.setattr(SurrogateSource, "__call__", real)
    size = (part / "F.rrd").stat().st_size
    assert cli(*args)[0] == 0
    assert _kicks(part / "F.rrd") == _kicks(whole / "F.rrd")
    assert (part / "F.rrd").stat().st_size > size
    assert (part / "results.json").read_bytes() == (whole / "results.json").read_bytes()


def test_a_recording_is_never_rewritten_smaller(tmp_path):
    rrd = tmp_path / "F.rrd"
    assert cli(*_learn(tmp_path, "--record", str(rrd), out=None))[0] == 0
    before = rrd.read_bytes()
    smaller = [a if a != "2" else "1" for a in _learn(tmp_path, "--record", str(rrd), out=None)]
    rc, _, err = cli(*smaller)
    assert rc == 2 and "holds 10 kicks and this run would write 5" in err
    assert err.count("\n") == 1 and rrd.read_bytes() == before
    assert cli(*smaller, "--force")[0] == 0
    assert _kicks(rrd)[:2] == (1, 5)


def test_another_file_at_record_is_refused_unless_force(tmp_path):
    rrd = tmp_path / "notes.rrd"
    rrd.write_text("my notes, not a recording\n")
    args = _learn(tmp_path, "--record", str(rrd), out=None)
    rc, _, err = cli(*args)
    assert rc == 2 and "is not a recording this run can extend" in err and "--force" in err
    assert rrd.read_text() == "my notes, not a recording\n"
    assert cli(*_learn(tmp_path, "--record", str(rrd)))[0] == 2  # with a store: checked first
    assert not (tmp_path / "L" / "run.json").exists()
    other = _learn(tmp_path, "--record", str(rrd), "--policy", "random", out=None)
    assert cli(*other, "--force")[0] == 0  # now a random-policy experiment's
    rc, _, err = cli(*args)
    assert rc == 2 and "holds another recording (experiment random" in err
    assert cli(*args, "--force")[0] == 0 and _kicks(rrd)[:2] == (2, 10)


def test_a_finished_learn_run_under_a_file_size_limit_keeps_its_results(tmp_path):
    """Issue: with `ulimit -f 4`, a rerun that plays nothing truncated a finished
    results.json to 4096 bytes of invalid JSON."""
    args = _learn(tmp_path, "--kicks", "40")
    assert cli(*args)[0] == 0
    results = tmp_path / "L" / "results.json"
    assert results.stat().st_size > 4096
    before = snapshot(tmp_path / "L")
    done = run_cli(*args, limit=4096)
    assert done.returncode == 0, done.stderr
    assert snapshot(tmp_path / "L") == before
    json.loads(results.read_text())


def test_a_second_demo_destroys_nothing(tmp_path):
    """Issue: a second `make run` destroyed the first one's experiment.rrd while still
    printing "GP maps per kick"."""
    out = tmp_path / "demo"
    args = ["demo", "--kicks", "1", "--out", str(out), "--no-progress"]
    assert cli(*args)[0] == 0
    assert _kicks(out / "experiment.rrd")[:2] == (1, 1)
    before = snapshot(out)
    assert cli(*args)[0] == 0
    assert snapshot(out) == before


# ------------------------------------------------------------------ kick --record, scene --out
KICK = ["kick", "--plan", "fk1", "--defense", "none", "--ball", "2", "1"]


def test_kick_refuses_an_existing_recording_before_playing(tmp_path):
    rrd = tmp_path / "mine.rrd"
    rrd.write_bytes(b"someone's recording")
    rc, out, err = cli(*KICK, "--record", str(rrd))
    assert rc == 2 and out == "" and err.count("\n") == 1
    assert (
        "exists; give --force to replace it" in err and rrd.read_bytes() == b"someone's recording"
    )


def test_kick_force_replaces_the_recording(tmp_path):
    rrd = tmp_path / "mine.rrd"
    rrd.write_bytes(b"someone's recording")
    rc, out, _ = cli(*KICK, "--record", str(rrd), "--force")
    assert rc == 0 and "recording:" in out
    assert read_recording(rrd).kind == "episode"


def test_scene_refuses_an_existing_file_unless_force(tmp_path):
    xml = tmp_path / "scene.xml"
    xml.write_text("<mine/>")
    rc, _, err = cli("scene", "--out", str(xml))
    assert rc == 2 and "exists; give --force" in err and xml.read_text() == "<mine/>"
    assert cli("scene", "--out", str(xml), "--force")[0] == 0
    import mujoco

    assert mujoco.MjModel.from_xml_path(str(xml)).nbody > 12


def _read_only(folder: Path, *args: str) -> subprocess.CompletedProcess:
    """``fkmujoco ARGS`` with ``folder`` mounted read-only (a mount namespace of the
    test's own, unshare -rm: root in a container writes anywhere else)."""
    if shutil.which("unshare") is None:
        pytest.skip("unshare is not installed")
    if subprocess.run(["unshare", "-rm", "true"], capture_output=True).returncode != 0:
        pytest.skip("no user and mount namespaces here")
    script = (
        'mount --bind "$0" "$0" && mount -o remount,bind,ro "$0" && py="$1" && shift && '
        'exec "$py" -m fkmujoco "$@"'
    )
    return subprocess.run(
        ["unshare", "-rm", "sh", "-c", script, str(folder), sys.executable, *args],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip


@pytest.mark.parametrize(
    "args",
    [[*KICK, "--record", "{d}/k.rrd"], ["scene", "--out", "{d}/s.xml"]],
    ids=["kick", "scene"],
)
def test_a_read_only_folder_is_refused_before_anything_is_played(tmp_path, args):
    """Issue: a read-only folder gave tracebacks, and `kick --record` played the whole
    kick first."""
    folder = tmp_path / "ro"
    folder.mkdir()
    done = _read_only(folder, *[a.format(d=folder) for a in args])
    assert done.returncode == Exit.NOT_WRITABLE, done.stderr  # 7: fkmujoco.errors
    assert "is not writable (Read-only file system)" in done.stderr
    assert done.stderr.count("\n") == 1
    assert done.stdout == "" and not list(folder.iterdir())


# ------------------------------------------------------------------ the smaller points
@pytest.mark.parametrize("env_id", ["fkmujoco/FreeKickBandit-v0", "fkmujoco/SSLFreeKick-v0"])
@pytest.mark.parametrize("options", [{"ball": (float("nan"), 0)}, {"defense": "bogus"}, 5])
def test_reset_options_are_refused_not_ignored(env_id, options):
    """Issue: both environments silently ignored reset(options=...) while make()
    refused the same values."""
    import gymnasium as gym

    import fkmujoco.envs  # noqa: F401 (registers them)

    env = gym.make(env_id)
    with pytest.raises(UserError, match=rf"{env_id}\.reset: .*options|unknown option"):
        env.reset(options=options)
    assert env.unwrapped._sim is None  # refused before the scene was built


@pytest.mark.parametrize(
    "call, needle",
    [
        (lambda: run_learning(None), "run_learning needs a LearnConfig, not None"),
        (lambda: run_truth(None), "run_truth needs a TruthConfig, not None"),
        (lambda: TruthConfig(defense=None), "--defense is required"),
        (lambda: LearnConfig(runs="2"), "--runs '2' is not a whole number"),
        (lambda: LearnConfig(spots="x"), "unknown --spots 'x'"),
        (lambda: LearnConfig(seed=1.5), "--seed 1.5 is not a whole number"),
    ],
    ids=["run_learning", "run_truth", "truth-defense", "runs", "spots", "seed"],
)
def test_bad_library_calls_are_one_line_errors(call, needle):
    """Issue: raw TypeError/AttributeError, or a pool started that failed in the
    workers; LearnConfig(spots="x", seed=1.5) ran silently."""
    with pytest.raises(UserError, match=needle) as err:
        call()
    assert "\n" not in str(err.value)


@pytest.mark.parametrize(
    "text, needle",
    [
        ('runs = "2"\n', "runs '2' is not a whole number"),
        ("length-scale = 1.0\nlength_scale = 2.0\n", "'length-scale' and 'length_scale' are one"),
    ],
)
def test_learn_toml_mistakes_are_refused(tmp_path, text, needle):
    (tmp_path / "c.toml").write_text(text)
    rc, _, err = cli("learn", "--config", str(tmp_path / "c.toml"), "--runs", "1")
    assert rc == 2 and needle in err and err.count("\n") == 1


def test_learn_takes_a_learn_table_as_truth_takes_a_truth_table(tmp_path):
    (tmp_path / "c.toml").write_text("[learn]\nruns = 1\nkicks = 2\n[truth]\ndefense = 'time'\n")
    rc, out, _ = cli("learn", "--config", str(tmp_path / "c.toml"), "--json")
    assert rc == 0 and json.loads(out)["runs"] == 1
    assert TruthConfig.from_options({}, tmp_path / "c.toml").defense == "time"


def test_bench_refuses_a_run_too_short_to_time():
    """Issue: `bench --seconds 1e-300` gave a ZeroDivisionError."""
    rc, _, err = cli("bench", "--seconds", "1e-300", "--only", "physics")
    assert rc == 2 and "--seconds 1e-300 must be >= 0.5" in err


def test_inspect_refuses_a_fifo_at_once(tmp_path):
    """Issue: `inspect` on a FIFO hung."""
    fifo = tmp_path / "pipe.rrd"
    os.mkfifo(fifo)
    done = run_cli("inspect", str(fifo))  # hangs (until the timeout) if it opens it
    assert done.returncode == 2 and "is not a regular file" in done.stderr


def test_a_read_only_install_without_any_cache_warns_once_and_runs(tmp_path):
    """Issue: a read-only install with every cache unwritable gave numba's `cannot cache
    function` traceback. A copy of the package whose __pycache__ folders cannot be made
    (each is a file), with no cache folder in reach, imports its kernels with one
    warning and computes (a kernel compiled in memory) without a traceback."""
    copy = tmp_path / "site"
    shutil.copytree(
        ROOT / "fkmujoco", copy / "fkmujoco", ignore=shutil.ignore_patterns("__pycache__")
    )
    for folder in [copy / "fkmujoco", *(copy / "fkmujoco").rglob("*")]:
        if folder.is_dir():
            (folder / "__pycache__").write_text("")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(HOME="/dev/null", PYTHONPATH=str(copy), XDG_CACHE_HOME="/dev/null")
    code = (
        "import fkmujoco\n"
        f"assert fkmujoco.__file__.startswith({str(copy)!r}), fkmujoco.__file__\n"
        "from fkmujoco.geometry import libm_hypot\n"
        "assert libm_hypot(3.0, 4.0) == 5.0\n"
        "print('imported')\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, timeout=600, cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "imported" in done.stdout and "Traceback" not in done.stderr
    assert done.stderr.count("no writable folder for the numba kernels' cache") == 1


def test_the_committed_benchmark_says_what_measured_it():
    """Issue: the committed runs/paper/bench.json predated the versions record. It was
    measured on 2026-12-13 (git log) on a machine and versions nobody wrote down: the
    file now says so, rather than leaving the reader to assume this checkout's, until it
    is measured again on an idle machine (this one is shared by eight engineers)."""
    bench = json.loads((ROOT / "runs" / "paper" / "bench.json").read_text())
    env = bench["environment"]
    if env.get("recorded") is False:
        assert "2026-12-13" in env["note"] and "45a5fb1" in env["note"]
    else:
        assert {"python", "packages", "cpu", "commit"} <= set(env)


def test_bench_writes_its_result_with_the_environment_atomically(tmp_path):
    out = tmp_path / "bench.json"
    rc, printed, _ = cli("bench", "--only", "learner", "--out", str(out))
    assert rc == 0 and "GP-UCB decision" in printed
    result = json.loads(out.read_text())
    assert result["learner"]["policy"] == "gp-ucb"
    assert {"python", "packages", "cpu", "commit"} <= set(result["environment"])
    before = out.read_bytes()
    rc, printed, err = cli("bench", "--only", "learner", "--out", str(out))
    assert rc == 2 and printed == "" and "exists; give --force" in err  # refused before measuring
    assert out.read_bytes() == before


@pytest.mark.slow
def test_a_simulated_learn_run_interrupted_by_ctrl_c_resumes_into_one_recording(tmp_path):
    """The issue's case end to end: `learn --source sim --record F.rrd --out D`
    interrupted by a real SIGINT after two kicks, then run again: F.rrd holds every
    kick, as the uninterrupted run's does, and the kicks are the same."""
    import signal
    import time

    def args(folder: Path) -> list[str]:
        return ["learn", "--source", "sim", "--defense", "none", "--runs", "1", "--kicks", "4",
                "--seed", "1", "--out", str(folder), "--record", str(folder / "F.rrd"),
                "--no-progress"]  # fmt: skip

    whole, part = tmp_path / "whole", tmp_path / "part"
    for folder in (whole, part):
        folder.mkdir()
    done = run_cli(*args(whole))
    assert done.returncode == 0, done.stderr
    child = subprocess.Popen(
        [sys.executable, "-m", "fkmujoco", *args(part)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        # SIGINT at its default, as at a terminal (a suite started in the background
        # from a script runs with it ignored, and every child inherits that)
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 300
        records = part / "records.csv"
        while time.monotonic() < deadline and child.poll() is None:
            if records.is_file() and len(records.read_text().splitlines()) >= 3:
                break
            time.sleep(0.05)
        assert child.poll() is None, "finished before it could be interrupted"
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 130, err
    played = sum(len(v) for v in load_records(part / "records.csv").values())
    assert 2 <= played < 4
    assert _kicks(part / "F.rrd")[1] == played  # closed with what it played
    again = run_cli(*args(part))
    assert again.returncode == 0, again.stderr
    assert _kicks(part / "F.rrd") == _kicks(whole / "F.rrd")
    assert load_records(part / "records.csv") == load_records(whole / "records.csv")
