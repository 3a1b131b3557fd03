"""``fkmujoco view FILE.rrd --web``: Rerun's web viewer, headless on loopback, serves the page,
its WebAssembly and the recording; bad input is one line; Ctrl-C/SIGTERM stops the viewer."""

from __future__ import annotations

import http.client
import os
import signal
import socket
import subprocess
import sys
import time
from urllib.parse import unquote

import pytest

from fkmujoco.cli import main
from fkmujoco.recording.episode import write_episode_recording
from fkmujoco.recording.reader import read_recording
from fkmujoco.recording.synthetic import synthetic_trace
from fkmujoco.recording.viewer import check_port, web_url

READ_MESSAGES = "/rerun.sdk_comms.v1alpha1.MessageProxyService/ReadMessages"
"""The gRPC method the web viewer reads the recording with (gRPC-web over HTTP/1.1)."""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def episode(tmp_path_factory):
    path = tmp_path_factory.mktemp("view") / "episode.rrd"
    write_episode_recording(synthetic_trace(120), path)
    return path


def _get(port: int, path: str, limit: int | None = None) -> tuple[int, str, bytes]:
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=20)
    try:
        c.request("GET", path)
        r = c.getresponse()
        return r.status, r.getheader("content-type", ""), r.read(limit) if limit else r.read()
    finally:
        c.close()


def _stream(port: int, wanted: list[bytes], timeout: float = 60.0) -> bytes:
    """What the gRPC server streams to a viewer (a gRPC-web call, as the browser makes it),
    read until every one of ``wanted`` has been seen or ``timeout`` s have passed."""
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
    headers = {"content-type": "application/grpc-web+proto", "x-grpc-web": "1"}
    c.request("POST", READ_MESSAGES, body=b"\x00\x00\x00\x00\x00", headers=headers)
    r = c.getresponse()
    assert r.status == 200 and r.getheader("content-type") == "application/grpc-web+proto"
    data, deadline = b"", time.monotonic() + timeout
    try:
        while time.monotonic() < deadline and not all(w in data for w in wanted):
            try:
                chunk = r.read1(1 << 16)
            except TimeoutError:
                continue
            if not chunk:
                break
            data += chunk
    finally:
        c.close()
    return data


def test_web_viewer_serves_the_page_and_the_recording(episode, tmp_path):
    web, grpc = _free_port(), _free_port()
    # the viewer's settings and analytics stay out of the user's home folder
    env = dict(os.environ, XDG_CONFIG_HOME=str(tmp_path), XDG_DATA_HOME=str(tmp_path))
    env["XDG_CACHE_HOME"] = str(tmp_path)
    cmd = [sys.executable, "-m", "fkmujoco", "view", str(episode), "--web"]
    cmd += ["--web-port", str(web), "--grpc-port", str(grpc)]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        first = proc.stdout.readline().decode()
        assert first.startswith(f"serving {episode}: open http://localhost:{web}/?url="), first
        url = first.split("open ", 1)[1].strip()
        assert url == web_url("127.0.0.1", web, grpc)
        assert unquote(url).endswith(f"?url=rerun+http://localhost:{grpc}/proxy")
        deadline = time.monotonic() + 90
        while True:
            try:
                status, kind, page = _get(web, "/")
                break
            except OSError:
                assert proc.poll() is None, "the viewer exited"
                assert time.monotonic() < deadline, "the web viewer never answered"
                time.sleep(0.5)
        assert status == 200 and kind.startswith("text/html")
        assert b"Rerun Viewer" in page and b"re_viewer_bg.wasm" in page
        status, kind, head = _get(web, "/re_viewer_bg.wasm", limit=4)
        assert status == 200 and kind == "application/wasm" and head == b"\x00asm"
        rec = read_recording(episode)
        from rerun.chunk import RrdReader

        (store,) = RrdReader(episode).recordings()
        wanted = [store.recording_id.encode(), b"/episode/info", b"/world/robots"]
        data = _stream(grpc, wanted)
        for w in wanted:
            assert w in data, (w, len(data))
        assert rec.kind == "episode"  # what was served is an episode the reader knows
    finally:
        proc.send_signal(signal.SIGTERM)
        code = proc.wait(timeout=30)
        proc.stdout.close()
    assert code == 128 + signal.SIGTERM
    # the viewer went with the command: both ports are free again
    deadline = time.monotonic() + 20
    while True:
        try:
            check_port("--web-port", web)
            check_port("--grpc-port", grpc)
            break
        except Exception:
            assert time.monotonic() < deadline, "the viewer outlived the command"
            time.sleep(0.5)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["/no/such.rrd", "--web"], "no such recording"),
        (["{ep}", "--web", "--web-port", "0"], "--web-port 0 must be a port number"),
        (["{ep}", "--web", "--grpc-port", "70000"], "--grpc-port 70000 must be"),
        (["{ep}", "--web", "--web-port", "{busy}"], "is taken"),
    ],
)
def test_view_refuses_bad_input_in_one_line(args, message, episode, capsys):
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        argv = [a.format(ep=episode, busy=port) for a in args]
        assert main(["view", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_view_without_a_display_says_use_web(episode, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    if not sys.platform.startswith("linux"):
        pytest.skip("the display check is Linux's")
    assert main(["view", str(episode)]) == 2
    assert "use --web" in capsys.readouterr().err
