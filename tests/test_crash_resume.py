"""Crashes leave a resumable folder (issue 27, item 3), on the real command line.

Each case runs ``fkmujoco truth --workers 2`` in a process of its own, breaks it the
way a user's machine does (``kill -9``, SIGTERM, Ctrl-C twice, a worker killed as the
out-of-memory killer kills, a file size limit as a full disk, a read-only folder) and
checks: one line with the cause, its own exit code (fkmujoco.errors.Exit), no worker
left running, and a resume that ends with exactly the kicks of an uninterrupted run.
"""

import csv
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fkmujoco.errors import EXIT_CODES, Exit

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc, prctl")

# 2 plans x 5 spots x 2 repetitions = 20 kicks: long enough to break it in the middle
STUDY = (
    "truth", "--defense", "none", "--kicks-per-plan", "6", "--grid", "1.0",
    "--x-range", "1", "3", "--y-range", "1", "2", "--workers", "2", "--no-progress",
)  # fmt: skip
KICKS = 20
NUMBA_NOTE = "compiling numba kernels"


def _cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "fkmujoco", *args]


def _study(out: Path, plans: Path, kicks_per_plan: int = 6) -> list[str]:
    """The study's command; more kicks per plan for a test that must still find it
    running after its signals."""
    study = list(STUDY)
    study[study.index("--kicks-per-plan") + 1] = str(kicks_per_plan)
    return _cmd(*study, "--plans", str(plans), "--out", str(out))


def _lines(stderr: str) -> list[str]:
    """What the command said on stderr, the one-time numba note aside."""
    return [line for line in stderr.splitlines() if NUMBA_NOTE not in line]


def _rows(out: Path) -> int:
    table = out / "kicks.csv"
    if not table.exists():
        return 0
    return max(0, table.read_text().count("\n") - 1)


def _wait_rows(proc: subprocess.Popen, out: Path, n: int, timeout: float = 300) -> None:
    t0 = time.monotonic()
    while _rows(out) < n:
        assert proc.poll() is None, f"the run ended early: {proc.communicate()}"
        assert time.monotonic() - t0 < timeout, "no kick finished in time"
        time.sleep(0.05)


def _children(pid: int) -> list[int]:
    kids = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        kids += [int(k) for k in (task / "children").read_text().split()]
    return kids


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _still_running(pids: list[int], timeout: float = 10) -> list[int]:
    t0 = time.monotonic()
    while any(_alive(p) for p in pids) and time.monotonic() - t0 < timeout:
        time.sleep(0.05)
    return [p for p in pids if _alive(p)]


def _table(out: Path) -> list[dict]:
    with open(out / "kicks.csv", newline="") as fh:
        rows = [{k: v for k, v in r.items() if k != "wall_seconds"} for r in csv.DictReader(fh)]
    return sorted(rows, key=lambda r: (r["plan"], float(r["x"]), float(r["y"]), int(r["rep"])))


@pytest.fixture(scope="module")
def reference(two_plans_file, tmp_path_factory):
    """The study played uninterrupted, as the command plays it."""
    out = tmp_path_factory.mktemp("reference") / "study"
    subprocess.run(_study(out, two_plans_file), check=True, capture_output=True)
    rows = _table(out)
    assert len(rows) == KICKS
    return out, rows


def _ctrl_c_as_at_a_terminal() -> None:
    """SIGINT at its default in the child, as a user's shell gives it: a suite started
    in the background from a script (``nohup make test &``) runs with SIGINT ignored,
    which every child inherits, and then Ctrl-C cannot be tested."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(out: Path, plans: Path, kicks_per_plan: int = 6, **kw) -> subprocess.Popen:
    return subprocess.Popen(
        _study(out, plans, kicks_per_plan), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True, preexec_fn=kw.pop("preexec_fn", _ctrl_c_as_at_a_terminal), **kw,
    )  # fmt: skip


def _resume(out: Path, plans: Path) -> subprocess.CompletedProcess:
    return subprocess.run(_study(out, plans), capture_output=True, text=True, timeout=900)


def test_kill_9_of_the_parent_ends_its_workers_and_the_resume_takes_the_lock_over(
    reference, two_plans_file, tmp_path
):
    out = tmp_path / "study"
    proc = _start(out, two_plans_file)
    _wait_rows(proc, out, 1)
    workers = _children(proc.pid)
    assert len(workers) == 2
    proc.kill()
    proc.communicate()
    assert _still_running(workers) == []  # none keeps playing, holding memory or the lock
    again = _resume(out, two_plans_file)
    assert again.returncode == 0, again.stderr
    takeover = [line for line in _lines(again.stderr) if "takes its lock over" in line]
    assert len(takeover) == 1 and f"run {proc.pid} ended" in takeover[0]
    assert _table(out) == reference[1]


def test_sigterm_stops_a_run_like_ctrl_c_and_it_resumes(reference, two_plans_file, tmp_path):
    out = tmp_path / "study"
    proc = _start(out, two_plans_file)
    _wait_rows(proc, out, 1)
    workers = _children(proc.pid)
    proc.terminate()
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == Exit.TERMINATED
    assert _lines(err) == ["fkmujoco: terminated (SIGTERM); finished results are kept"], err
    assert _still_running(workers) == []
    again = _resume(out, two_plans_file)
    assert again.returncode == 0 and "takes its lock over" not in again.stderr
    assert _table(out) == reference[1]


def test_a_second_ctrl_c_exits_at_once(two_plans_file, tmp_path):
    out = tmp_path / "study"
    proc = _start(out, two_plans_file, kicks_per_plan=60)
    _wait_rows(proc, out, 1)
    workers = _children(proc.pid)
    proc.send_signal(signal.SIGINT)
    time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    t0 = time.monotonic()
    _, err = proc.communicate(timeout=20)
    assert time.monotonic() - t0 < 10
    # 130 from the command, or -SIGINT when the second came after it had returned
    assert proc.returncode in (Exit.INTERRUPTED, -signal.SIGINT), err
    assert "Traceback" not in err and _lines(err)[0] == "fkmujoco: interrupted"
    assert _still_running(workers) == []


def test_a_killed_worker_is_one_line_with_its_cause(reference, two_plans_file, tmp_path):
    out = tmp_path / "study"
    proc = _start(out, two_plans_file)
    _wait_rows(proc, out, 1)
    workers = _children(proc.pid)
    os.kill(workers[0], signal.SIGKILL)  # what the out-of-memory killer does
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == Exit.WORKER_LOST
    (line,) = _lines(err)
    assert line.startswith("fkmujoco: error: a worker process died (it was killed by SIGKILL")
    assert _still_running(workers) == []
    again = _resume(out, two_plans_file)
    assert again.returncode == 0, again.stderr
    assert _table(out) == reference[1]


def _file_size_limit(size: int):
    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (size, size))

    return limit


def test_a_full_disk_mid_study_is_one_line_and_loses_no_kick(reference, two_plans_file, tmp_path):
    """A file size limit (``ulimit -f``; Python ignores SIGXFSZ, so a write fails with
    EFBIG as on a full disk) that truth.json fits in and the table outgrows after a few
    kicks."""
    out = tmp_path / "study"
    # truth.json's size varies with the checkout (a dirty tree's changed files are
    # listed in it): the limit is the larger of it and half the finished table
    record, table = (len((reference[0] / n).read_bytes()) for n in ("truth.json", "kicks.csv"))
    limit = max(record, table // 2)
    assert limit < table, f"truth.json ({record} bytes) does not fit below the table's size"
    proc = _start(out, two_plans_file, preexec_fn=_file_size_limit(limit))
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == Exit.WRITE_FAILED, err
    (line,) = _lines(err)
    assert "File too large" in line and "free space and run the same command again" in line
    assert 0 < _rows(out) < KICKS
    again = _resume(out, two_plans_file)
    assert again.returncode == 0, again.stderr
    assert _table(out) == reference[1]


def _read_only(folder: Path, argv: list[str]) -> subprocess.CompletedProcess:
    """``argv`` run with ``folder`` read-only: a read-only bind mount in a mount
    namespace of its own (root), or the permission bits (anyone else)."""
    if os.geteuid() != 0:
        folder.chmod(0o555)
        try:
            return subprocess.run(argv, capture_output=True, text=True, timeout=300)
        finally:
            folder.chmod(0o755)
    script = 'mount --bind -o ro "$0" "$0" && exec "$@"'
    return subprocess.run(
        ["unshare", "-m", "sh", "-c", script, str(folder), *argv],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip


@pytest.fixture(scope="module")
def can_make_read_only(tmp_path_factory):
    d = tmp_path_factory.mktemp("ro")
    r = _read_only(d, ["touch", str(d / "x")])
    if r.returncode == 0:
        pytest.skip("no read-only folder can be made here (unshare, mount)")


def test_a_read_only_folder_is_one_line_before_anything_is_played(
    reference, two_plans_file, tmp_path, can_make_read_only
):
    ro = tmp_path / "ro"
    shutil.copytree(reference[0], ro / "study")  # a finished study, grown: --kicks-per-plan 8
    before = {p.name: p.read_bytes() for p in (ro / "study").iterdir()}
    grow = [a if a != "6" else "8" for a in STUDY]
    cases = {
        "truth": _cmd(*grow, "--plans", str(two_plans_file), "--out", str(ro / "study")),
        "learn": _cmd("learn", "--runs", "1", "--kicks", "2", "--out", str(ro / "learn")),
        "learn --record": _cmd("learn", "--runs", "1", "--kicks", "2", "--record",
                               str(ro / "x.rrd")),
        "demo": _cmd("demo", "--kicks", "1", "--out", str(ro / "study"), "--no-progress"),
        "scene": _cmd("scene", "--out", str(ro / "scene.xml")),
        "kick": _cmd("kick", "--plan", "fk1", "--defense", "none", "--ball", "2", "1",
                     "--record", str(ro / "kick.rrd")),
    }  # fmt: skip
    for what, argv in cases.items():
        r = _read_only(ro, argv)
        assert r.returncode == Exit.NOT_WRITABLE, (what, r.stderr)
        (line,) = _lines(r.stderr)
        assert line.startswith("fkmujoco: error: ") and str(ro) in line, what
        assert "Read-only file system" in line or "Permission denied" in line, what
        assert r.stdout == "", (what, r.stdout)  # nothing was played
    assert {p.name: p.read_bytes() for p in (ro / "study").iterdir()} == before


def test_replay_of_a_study_with_a_relative_plan_file_works_from_anywhere(two_plans_file, tmp_path):
    made_in, elsewhere = tmp_path / "made-in", tmp_path / "elsewhere"
    made_in.mkdir()
    elsewhere.mkdir()
    shutil.copy(two_plans_file, made_in / "plans.toml")
    small = ("truth", "--defense", "none", "--kicks-per-plan", "1", "--grid", "1.0",
             "--x-range", "2.5", "2.5", "--y-range", "1.5", "1.5", "--workers", "1",
             "--no-progress", "--plans", "plans.toml", "--out", "study")  # fmt: skip
    subprocess.run(_cmd(*small), cwd=made_in, check=True, capture_output=True)
    study = made_in / "study"
    replay = _cmd("replay", str(study), "--workers", "1", "--no-progress", "--json")
    r = subprocess.run(replay, cwd=elsewhere, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["identical"] == 2
    (made_in / "plans.toml").rename(made_in / "moved.toml")
    r = subprocess.run(replay, cwd=elsewhere, capture_output=True, text=True)
    assert r.returncode == Exit.BAD_INPUT
    (line,) = _lines(r.stderr)
    assert "its plans file 'plans.toml' is found neither in the folder it was run from" in line


def test_every_exit_code_is_in_the_one_table_and_on_the_robustness_page():
    page = (Path(__file__).resolve().parents[1] / "docs" / "robustness.md").read_text()
    for code, meaning in EXIT_CODES.items():
        assert f"| {int(code)} | {meaning} |" in page, code
    assert set(EXIT_CODES) == set(Exit)
    assert int(Exit.DIFFERS) == 1 and int(Exit.BAD_INPUT) == 2  # the contracts of before


@pytest.mark.slow
def test_kill_9_of_a_learning_run_ends_its_simulator_workers(tmp_path):
    """learn's pool (spawned, a simulator of about 300 MB each) dies with its parent."""
    out = tmp_path / "learn"
    argv = _cmd("learn", "--source", "sim", "--defense", "none", "--runs", "2", "--kicks", "4",
                "--workers", "2", "--out", str(out), "--no-progress")  # fmt: skip
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    while not (out / "records.csv").exists() or (out / "records.csv").read_text().count("\n") < 2:
        assert proc.poll() is None and time.monotonic() - t0 < 600, proc.communicate()
        time.sleep(0.1)
    workers = [p for p in _children(proc.pid) if "resource_tracker" not in _cmdline(p)]
    assert len(workers) == 2
    proc.kill()
    proc.communicate()
    assert _still_running(workers) == []
    again = subprocess.run(argv, capture_output=True, text=True, timeout=900)
    assert again.returncode == 0 and "takes its lock over" in again.stderr


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace")
    except OSError:
        return ""
