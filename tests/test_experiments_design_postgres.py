"""The design search on a real PostgreSQL server (the shared store of several machines):
a server of the test's own on 127.0.0.1, started from the installed PostgreSQL and
stopped at the end; skipped where PostgreSQL is not installed."""

import glob
import os
import pwd
import shutil
import socket
import subprocess
import tempfile

import optuna
import pytest

from fkmujoco.errors import UserError
from fkmujoco.experiments.design import run_design
from fkmujoco.experiments.design_config import DesignConfig
from fkmujoco.experiments.design_store import SETTINGS_ATTR


def _bin(name):
    found = shutil.which(name) or next(
        iter(sorted(glob.glob(f"/usr/lib/postgresql/*/bin/{name}"))), None
    )
    return found


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server():
    initdb, pg_ctl = _bin("initdb"), _bin("pg_ctl")
    if not initdb or not pg_ctl:
        pytest.skip("PostgreSQL is not installed (apt-get install postgresql)")
    pytest.importorskip("psycopg")
    as_user: list[str] = []
    # a folder of its own outside pytest's (whose parents only root may enter)
    home = tempfile.mkdtemp(prefix="fkmujoco-pg-")
    data = os.path.join(home, "data")
    if os.geteuid() == 0:  # PostgreSQL refuses to run as root: run it as its own user
        try:
            user = pwd.getpwnam("postgres")
        except KeyError:
            pytest.skip("running as root without a postgres user")
        as_user = ["runuser", "-u", "postgres", "--"]
        os.chown(home, user.pw_uid, user.pw_gid)
    run = dict(check=True, capture_output=True, timeout=120)
    subprocess.run([*as_user, initdb, "-D", data, "-U", "fk", "--auth=trust", "-E", "UTF8"],
                   **run)  # fmt: skip
    port = _free_port()
    opts = f"-c listen_addresses=127.0.0.1 -p {port} -k {data} -c fsync=off"
    subprocess.run([*as_user, pg_ctl, "-D", data, "-o", opts, "-w", "-t", "60",
                    "-l", os.path.join(home, "log"), "start"], **run)  # fmt: skip
    try:
        subprocess.run(
            [*as_user, _bin("createdb") or "createdb", "-h", "127.0.0.1", "-p", str(port),
             "-U", "fk", "design"], **run,
        )  # fmt: skip
        yield f"postgresql+psycopg://fk@127.0.0.1:{port}/design"
    finally:
        subprocess.run([*as_user, pg_ctl, "-D", data, "-m", "fast", "-w", "stop"],
                       capture_output=True, timeout=60)  # fmt: skip
        shutil.rmtree(home, ignore_errors=True)


def test_search_stores_and_resumes_on_postgresql(server, tmp_path):
    cfg = DesignConfig(
        defense="none", base="fk1", kicks=2, trials=3, popsize=4, workers=1, parallel=1,
        storage=server, study_name="shared", out=str(tmp_path / "a"),
    )  # fmt: skip
    report = run_design(cfg, progress=False)
    assert report["trials"]["complete"] == 3 and report["storage"] == server
    study = optuna.load_study(study_name="shared", storage=server)
    assert study.user_attrs[SETTINGS_ATTR]["kicks"] == 2
    assert len(study.get_trials(states=(optuna.trial.TrialState.COMPLETE,))) == 3
    # a second machine (another folder) joins the same study and extends it
    more = run_design(cfg.replace(trials=4, out=str(tmp_path / "b")), progress=False)
    assert more["trials"]["complete"] == 4 and more["kicks"] == 8
    with pytest.raises(UserError, match="made with other settings: reach was 1.0, now 0.5"):
        run_design(cfg.replace(reach=0.5, out=str(tmp_path / "c")), progress=False)
    assert not (tmp_path / "c").exists()
    with pytest.raises(UserError, match="cannot be opened"):
        run_design(cfg.replace(storage=server.rsplit("/", 1)[0] + "/nodb",
                               out=str(tmp_path / "d")), progress=False)  # fmt: skip
    assert not (tmp_path / "d").exists()
