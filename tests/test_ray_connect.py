"""Ray fails fast (issue 27, item 4): an address that does not answer as a Ray cluster
is one line and exit 8 within ``--connect-timeout``, before anything is written, for
``truth`` and for ``learn`` with any number of runs; SIGTERM stops the wait. All on the
loopback: nothing here leaves the machine."""

import http.server
import signal
import socket
import subprocess
import sys
import threading
import time

import pytest

from fkmujoco.errors import Exit

pytest.importorskip("ray")

NUMBA_NOTE = "compiling numba kernels"


def _cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "fkmujoco", *args]


def _truth(out, address: str, *extra: str) -> list[str]:
    return _cmd(
        "truth", "--defense", "none", "--kicks-per-plan", "2", "--grid", "1.0",
        "--backend", "ray", "--address", address, "--out", str(out), "--no-progress", *extra,
    )  # fmt: skip


def _one_line(r: subprocess.CompletedProcess) -> str:
    lines = [x for x in r.stderr.splitlines() if NUMBA_NOTE not in x]
    assert len(lines) == 1, r.stderr
    return lines[0]


@pytest.fixture
def http_server():
    """An HTTP server on the loopback: it answers, but not as Ray's GCS does."""
    server = http.server.HTTPServer(("127.0.0.1", 0), http.server.SimpleHTTPRequestHandler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


def _silent_socket() -> socket.socket:
    """A listening socket that never says a word (the kernel completes the handshakes)."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(8)
    return sock


@pytest.fixture
def silent_server():
    """A port that accepts connections and never says a word."""
    sock = _silent_socket()
    yield f"127.0.0.1:{sock.getsockname()[1]}"
    sock.close()


def _refused() -> str:
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    sock.close()  # nothing listens there now
    return f"127.0.0.1:{port}"


@pytest.mark.parametrize(
    "which, needle",
    [
        ("refused", "connection refused: nothing listens there"),
        ("http", "is not a Ray cluster: it answered '"),
        ("unresolvable", "cannot resolve 'no-such-host.invalid'"),
    ],
)
def test_an_address_that_is_no_ray_cluster_is_one_line_before_anything_is_written(
    which, needle, http_server, tmp_path
):
    address = {
        "refused": _refused(),
        "http": http_server,
        "unresolvable": "no-such-host.invalid:6379",
    }[which]
    out = tmp_path / "study"
    t0 = time.monotonic()
    r = subprocess.run(_truth(out, address), capture_output=True, text=True, timeout=120)
    assert r.returncode == Exit.CLUSTER
    line = _one_line(r)
    assert line.startswith(f"fkmujoco: error: --address '{address}'") and needle in line, line
    assert not out.exists()  # no truth.json, kicks.csv or .lock left behind
    assert time.monotonic() - t0 < 60  # the start of Python and Ray aside, at once


def test_an_address_that_does_not_answer_stops_within_the_timeout(silent_server, tmp_path):
    out = tmp_path / "study"
    t0 = time.monotonic()
    r = subprocess.run(
        _truth(out, silent_server, "--connect-timeout", "2"), capture_output=True, text=True,
        timeout=120,
    )  # fmt: skip
    waited = time.monotonic() - t0
    assert r.returncode == Exit.CLUSTER
    assert "no answer within 2 s (--connect-timeout)" in _one_line(r)
    assert not out.exists() and waited < 40


def test_learn_honours_the_backend_for_one_run(tmp_path):
    out = tmp_path / "learn"
    address = _refused()
    r = subprocess.run(
        _cmd("learn", "--runs", "1", "--kicks", "2", "--backend", "ray", "--address", address,
             "--out", str(out)),
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert r.returncode == Exit.CLUSTER and "connection refused" in _one_line(r)
    assert not out.exists()


def test_sigterm_stops_a_command_waiting_for_a_cluster(tmp_path):
    sock = _silent_socket()
    address = f"127.0.0.1:{sock.getsockname()[1]}"
    proc = subprocess.Popen(
        _truth(tmp_path / "study", address, "--connect-timeout", "300"),
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    with sock:
        # its probe has connected: Python started and Ray imported, however long that
        # took on a loaded machine (a fixed sleep would have to guess it), and it now
        # waits on the silent port for up to 300 s
        sock.settimeout(120)
        conn, _ = sock.accept()
        time.sleep(0.5)  # the probe's preface sent, its read begun
        assert proc.poll() is None
    proc.send_signal(signal.SIGTERM)
    t0 = time.monotonic()
    _, err = proc.communicate(timeout=30)
    assert time.monotonic() - t0 < 10
    assert proc.returncode == Exit.TERMINATED and "Traceback" not in err
    conn.close()


def test_bad_timeouts_are_refused(tmp_path):
    for extra, needle in (
        (["--connect-timeout", "0"], "--connect-timeout 0.0 must be > 0"),
        (["--connect-timeout", "x"], "--connect-timeout: 'x' is not a number"),
    ):
        r = subprocess.run(_truth(tmp_path / "s", "127.0.0.1:1", *extra), capture_output=True,
                           text=True)  # fmt: skip
        assert r.returncode == Exit.BAD_INPUT and needle in _one_line(r)
