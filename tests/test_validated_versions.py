"""One physics (issue 27, item 5): the versions the package was validated on ship with
it, equal to the lock, and every command says in one line when the installed ones
differ; what ran is recorded."""

import json
import os
import subprocess
import sys
from pathlib import Path

from fkmujoco.provenance import (
    VALIDATED_PACKAGES,
    VALIDATING_ENV,
    environment,
    same_physics,
    shipped_validated,
    unvalidated,
    validated,
    validated_from_lock,
    write_installed,
    write_validated,
)

ROOT = Path(__file__).resolve().parents[1]


def test_the_shipped_validated_versions_are_the_locks():
    assert shipped_validated() == validated_from_lock((ROOT / "uv.lock").read_text())
    assert tuple(shipped_validated()) == VALIDATED_PACKAGES == ("mujoco", "dm-control", "numba")


def test_a_run_that_validates_other_versions_names_them(tmp_path, monkeypatch):
    """make test-latest validates the newest releases: FKMUJOCO_VALIDATING names the
    versions it installed, so that commands warn about none of them there, and about a
    version that differs from that file's."""
    monkeypatch.delenv(VALIDATING_ENV, raising=False)
    installed = write_installed(tmp_path / "installed.json")
    monkeypatch.setenv(VALIDATING_ENV, str(installed))
    assert unvalidated() == []
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"packages": {**validated(), "mujoco": "9.9.9"}}))
    monkeypatch.setenv(VALIDATING_ENV, str(other))
    assert validated()["mujoco"] == "9.9.9" and shipped_validated()["mujoco"] != "9.9.9"
    argv = [sys.executable, "-m", "fkmujoco", "scene", "--out", str(tmp_path / "s.xml")]
    r = subprocess.run(argv, capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0 and "(validated on 9.9.9)" in r.stderr, r.stderr
    monkeypatch.setenv(VALIDATING_ENV, str(tmp_path / "missing.json"))
    r = subprocess.run([*argv[:-1], str(tmp_path / "t.xml")], capture_output=True, text=True,
                       cwd=ROOT)  # fmt: skip
    assert r.returncode == 0 and r.stderr.splitlines() == [
        f"fkmujoco: warning: {VALIDATING_ENV}={str(tmp_path / 'missing.json')!r} is not a "
        "readable validated.json (FileNotFoundError); versions not checked"
    ]


def test_write_validated_derives_the_file_from_a_lock(tmp_path):
    lock = tmp_path / "uv.lock"
    lock.write_text(
        'version = 1\n[[package]]\nname = "mujoco"\nversion = "4.2.0"\n'
        '[[package]]\nname = "dm-control"\nversion = "1.0.53"\n'
        '[[package]]\nname = "numba"\nversion = "0.68.1"\n'
        '[[package]]\nname = "numpy"\nversion = "2.4.6"\n'
    )
    out = write_validated(lock, tmp_path / "validated.json")
    assert json.loads(out.read_text()) == {
        "packages": {"mujoco": "4.2.0", "dm-control": "1.0.53", "numba": "0.68.1"}
    }


def test_unvalidated_names_each_version_that_differs():
    here = {n: v for n, v in validated().items()}
    assert unvalidated(here) == []
    other = {**here, "mujoco": "9.9.9"}
    assert unvalidated(other) == [f"mujoco 9.9.9 (validated on {validated()['mujoco']})"]


def test_every_command_says_in_one_line_when_the_installed_physics_is_not_validated(tmp_path):
    """A MuJoCo of another version first on the path (its package metadata, what an
    install of another mujoco beside the lock's shows)."""
    info = tmp_path / "site" / "mujoco-9.9.9.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: mujoco\nVersion: 9.9.9\n")
    env = {"PYTHONPATH": str(tmp_path / "site"), "PATH": "/usr/bin:/bin"}
    if VALIDATING_ENV in os.environ:  # make test-latest: the versions it validates
        env[VALIDATING_ENV] = os.environ[VALIDATING_ENV]
    argv = [sys.executable, "-m", "fkmujoco", "scene", "--out", str(tmp_path / "s.xml")]
    r = subprocess.run(argv, capture_output=True, text=True, env=env, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert r.stderr.splitlines() == [
        f"fkmujoco: warning: installed mujoco 9.9.9 (validated on {validated()['mujoco']}): "
        "episodes may differ from the validated ones and the committed studies "
        "(docs/robustness.md)"
    ]
    r = subprocess.run([*argv[:-1], str(tmp_path / "t.xml")], capture_output=True, text=True,
                       cwd=ROOT)  # fmt: skip
    assert r.returncode == 0 and r.stderr == ""  # the validated versions: nothing said


def test_same_physics_is_the_cpu_the_versions_and_the_c_library():
    here = environment()
    assert same_physics(here)
    assert not same_physics({**here, "cpu": "Intel(R) Xeon(R) Processor @ 2.00GHz"})
    assert not same_physics({**here, "packages": {**here["packages"], "mujoco": "9.9.9"}})
    kernel = here["platform"].replace("Linux-", "Linux-0.0.0-other-", 1)
    assert same_physics({**here, "platform": kernel, "commit": "another"})
    assert not same_physics({**here, "platform": here["platform"] + "-with-musl1.2"})
