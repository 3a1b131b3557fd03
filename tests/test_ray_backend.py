"""The Ray backend on a real two-node Ray cluster on this machine (one CPU a node).

Ray starts once for the module, without dashboard or usage statistics (nothing
leaves the machine); every test's backend starts its own actors on it and closes them
(kept actors hold the cluster's two CPUs).
"""

import os
import signal
import sys
from concurrent.futures import ProcessPoolExecutor
from contextlib import closing
from pathlib import Path

import pytest

ray = pytest.importorskip("ray")

from ray.cluster_utils import Cluster  # noqa: E402

from fkmujoco.errors import UserError  # noqa: E402
from fkmujoco.experiments.ray_backend import LOOPBACK_ENV, RAY_ENV, RayBackend  # noqa: E402
from fkmujoco.experiments.truth import TruthConfig, init_worker, kick_seed, play_kick  # noqa: E402
from fkmujoco.provenance import worker_versions  # noqa: E402

# the workers unpickle this module's functions by value (tests/ is not on their path)
ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])

NODE = {"num_cpus": 1}
RAY_SLOW_START = "timed out during startup"


def _start(make, attempts: int = 3):
    """Start a Ray node, trying again when it is too slow: a raylet whose dashboard
    agent takes longer than Ray's hard-coded 15 s to write its port files exits, and
    the node never registers (ray-project/ray#65983, open). That happens on a machine
    loaded several times over its cores, never on an idle one; after ``attempts`` the
    module is skipped with that reason, as an environment Ray cannot start in."""
    for k in range(attempts):
        try:
            return make()
        except Exception as exc:  # Ray raises a bare Exception for a slow start
            if RAY_SLOW_START not in str(exc):
                raise
            if k == attempts - 1:
                pytest.skip(f"Ray nodes did not start in {attempts} tries ({RAY_SLOW_START})")


@pytest.fixture(scope="module")
def cluster():
    for k, v in RAY_ENV.items():
        os.environ.setdefault(k, v)
    c = _start(
        lambda: Cluster(initialize_head=True, head_node_args={**NODE, "include_dashboard": False})
    )
    _start(lambda: c.add_node(**NODE))
    c.wait_for_nodes()
    ray.init(address=c.address, include_dashboard=False, log_to_driver=False)
    alive = [n for n in ray.nodes() if n["Alive"]]
    assert len(alive) == 2
    assert {n["NodeManagerAddress"] for n in alive} == {"127.0.0.1"}  # loopback only
    assert c.address.startswith("127.0.0.1:")
    yield c
    ray.shutdown()
    c.shutdown()


# ------------------------------------------------------------------ cheap work
_MARKER, _KILL_AT = "FKMUJOCO_TEST_MARKER", "FKMUJOCO_TEST_KILL_AT"


def cheap_init(marker: str, kill_at: int) -> None:
    # the worker's environment, not a module global: pickled by value, init and work
    # would each carry their own copy of this module's globals
    os.environ[_MARKER], os.environ[_KILL_AT] = marker, str(kill_at)


def cheap_work(task: int) -> dict:
    """task -> its square; at task ``kill_at`` the first time, the process kills itself."""
    m = Path(os.environ[_MARKER])
    if task == int(os.environ[_KILL_AT]) and not m.exists():
        m.write_text(str(os.getpid()))
        os.kill(os.getpid(), signal.SIGKILL)
    return {"task": task, "square": task * task, "pid": os.getpid()}


def failing_work(task: int) -> dict:
    raise UserError(f"task {task} is bad")


def barrier_init(folder: str, workers: int) -> None:
    os.environ[_MARKER], os.environ[_KILL_AT] = folder, str(workers)


def _wait_for_the_workers(limit: float = 300.0) -> None:
    """Mark this worker as started and wait (at most ``limit`` s) until as many live
    workers as ``barrier_init`` was given have done so (see ``versions_work``)."""
    import time

    from fkmujoco.experiments.store import process_alive

    folder, workers = Path(os.environ[_MARKER]), int(os.environ[_KILL_AT])
    (folder / str(os.getpid())).touch()
    t0 = time.monotonic()
    while time.monotonic() - t0 < limit:
        if sum(process_alive(int(f.name)) for f in folder.iterdir()) >= workers:
            return
        time.sleep(0.05)


# ------------------------------------------------------------------ tests
def _study_tasks(two_plans_file) -> list[tuple]:
    """The first kicks of a small truth study, seeded as run_truth seeds them."""
    cfg = TruthConfig(defense="combined", kicks_per_plan=3, plans_file=str(two_plans_file))
    spots = cfg.spots()[:3]
    return [
        (p, float(s[0]), float(s[1]), 0, kick_seed(cfg.seed, pi, si, 0))
        for pi, p in enumerate(("fk1", "fk5"))
        for si, s in enumerate(spots)
    ]


def _no_wall(rows: list[dict]) -> list[dict]:
    return sorted(
        ({k: v for k, v in r.items() if k != "wall_seconds"} for r in rows),
        key=lambda r: (r["plan"], r["x"], r["y"], r["rep"]),
    )


def barrier_kick_init(folder: str, workers: int, *init_args) -> None:
    barrier_init(folder, workers)
    init_worker(*init_args)


def barrier_kick(task: tuple) -> dict:
    """``play_kick(task)``, once every worker has started a task (so that each node
    plays: a worker whose set-up is slow would otherwise find the six kicks played)."""
    _wait_for_the_workers()
    return play_kick(task)


def test_ray_kicks_equal_the_local_pools_field_for_field(cluster, two_plans_file, tmp_path):
    tasks = _study_tasks(two_plans_file)
    init_args = ("combined", str(two_plans_file), None)
    with closing(RayBackend(workers=2)) as backend:
        args = (str(tmp_path), 2, *init_args)
        on_ray = list(backend.run(barrier_kick_init, args, barrier_kick, tasks))
    with ProcessPoolExecutor(2, initializer=init_worker, initargs=init_args) as pool:
        local = list(pool.map(play_kick, tasks))
    assert len(on_ray) == len(tasks)
    assert _no_wall(on_ray) == _no_wall(local)
    assert len(set(backend.worker_pids)) == 2  # both nodes played


def test_a_killed_actor_loses_and_repeats_no_task(cluster, tmp_path):
    marker = tmp_path / "killed"
    tasks = list(range(12))
    with closing(RayBackend(workers=2)) as backend:
        out = list(backend.run(cheap_init, (str(marker), 5), cheap_work, tasks))
    assert marker.exists()  # the actor holding task 5 was killed once
    assert sorted(r["task"] for r in out) == tasks
    assert all(r["square"] == r["task"] ** 2 for r in out)
    assert backend.restarts == 1
    assert int(marker.read_text()) not in {r["pid"] for r in out if r["task"] == 5}


def test_a_task_error_ends_the_sweep_with_it(cluster):
    with closing(RayBackend(workers=2)) as backend:
        with pytest.raises(UserError, match="task 0 is bad"):
            list(backend.run(cheap_init, ("/nonexistent", -1), failing_work, [0, 1]))
        assert backend.kept_workers == 0  # an early end stops the actors


def test_actors_are_kept_between_calls_with_the_same_set_up(cluster, tmp_path):
    """A learner calls run once per round of kicks: the second round plays on the first
    round's actors (no new set-up); another set-up starts new ones; close stops them."""
    args = (str(tmp_path / "never"), -1)
    with closing(RayBackend(workers=2)) as backend:
        first = list(backend.run(cheap_init, args, cheap_work, list(range(6))))
        # an actor still setting up when the others finished every task is not kept
        n, kept = backend.actors_started, backend.kept_workers
        assert n == 2 and kept >= 1
        second = list(backend.run(cheap_init, args, cheap_work, list(range(6, 10))))
        assert backend.actors_started == n + 2 - kept
        assert {r["pid"] for r in second} & {r["pid"] for r in first}
        n = backend.actors_started
        other = list(backend.run(cheap_init, (str(tmp_path / "x"), -1), cheap_work, [1, 2]))
        assert backend.actors_started > n and len(other) == 2
    assert backend.kept_workers == 0


def test_bad_backend_options_are_refused():
    with pytest.raises(UserError, match="workers 0"):
        RayBackend(workers=0)
    with pytest.raises(UserError, match="Ray address ''"):
        RayBackend(workers=1, address="")


def _table(path: Path) -> list[dict]:
    import csv

    with path.open() as f:
        return _no_wall(list(csv.DictReader(f)))


def test_truth_on_ray_resumes_an_interrupted_sweep_like_the_local_one(
    cluster, two_plans_file, tmp_path
):
    """``fkmujoco truth --backend ray`` writes the local backend's table; a driver
    stopped mid-sweep (its table cut after some kicks, the last line torn) and
    started again loses and repeats no kick."""
    from fkmujoco.experiments.truth import run_truth

    cfg = TruthConfig(
        defense="combined",
        kicks_per_plan=2,
        grid_step=1.0,
        x_range=(1.0, 2.0),
        y_range=(1.0, 2.0),
        plans_file=str(two_plans_file),
    )
    local, on_ray = tmp_path / "local", tmp_path / "ray"
    run_truth(cfg, local, workers=2, progress=False)
    with closing(RayBackend(workers=2)) as backend:
        run_truth(cfg, on_ray, progress=False, backend=backend)
    want = _table(local / "kicks.csv")
    assert len(want) == 2 * len(cfg.spots()) * cfg.reps()
    assert _table(on_ray / "kicks.csv") == want

    table = on_ray / "kicks.csv"
    lines = table.read_text().splitlines(keepends=True)
    table.write_text("".join(lines[:2]) + lines[2][: len(lines[2]) // 2])  # killed mid-write
    with closing(RayBackend(workers=2)) as backend:
        summary = run_truth(cfg, on_ray, progress=False, backend=backend)
    assert summary["new_kicks"] == len(want) - 1
    assert _table(table) == want


# ------------------------------------------------------------------ one physics
def _other_mujoco(folder: Path, version: str = "9.9.9") -> Path:
    """A folder that, first on a worker's PYTHONPATH, makes the worker's package
    metadata report another MuJoCo: what a node started from another install reports."""
    info = folder / f"mujoco-{version}.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: mujoco\nVersion: {version}\n")
    return folder


@pytest.fixture
def mixed_node(cluster, tmp_path):
    """A third node whose workers report mujoco 9.9.9; removed after the test."""
    fake = _other_mujoco(tmp_path / "other-install")
    node = _start(lambda: cluster.add_node(num_cpus=1, env_vars={"PYTHONPATH": str(fake)}))
    cluster.wait_for_nodes()
    yield node
    cluster.remove_node(node)


def versions_work(task: int) -> dict:
    """The worker's MuJoCo, once every worker has been handed a task (so that each plays).

    The barrier counts workers that have started a task, not workers that have been set
    up: an actor is fed only once the driver has admitted it (its ``ready`` answered,
    which reads its environment after the set-up), so a barrier released at set-up let
    the first admitted actor play all 30 quick tasks while the others were still being
    admitted. Only workers that are still alive count (the cluster's nodes share this
    machine, so a PID can be checked): an actor that died, and the backend's replacement
    for it, must not let the others through without the replacement."""
    from importlib import metadata

    _wait_for_the_workers()
    return {"task": task, "mujoco": metadata.version("mujoco")}


def test_a_worker_of_another_physics_is_refused_or_recorded(mixed_node, tmp_path):
    """Three actors on three one-CPU nodes: one lands on the node that reports another
    MuJoCo. It is refused before it plays a task; with allow_mixed it plays, and every
    result names its worker's versions."""
    from fkmujoco.errors import ClusterError
    from fkmujoco.provenance import package_version

    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    args = (str(tmp_path / "a"), 3)
    with closing(RayBackend(workers=3)) as backend:
        with pytest.raises(ClusterError, match=r"runs another physics than this driver.*"
                           r"mujoco: \S+ -> 9\.9\.9.*--allow-mixed"):  # fmt: skip
            for row in backend.run(barrier_init, args, versions_work, list(range(30))):
                assert row["mujoco"] != "9.9.9"  # no task ran on the refused worker
    args = (str(tmp_path / "b"), 3)
    with closing(RayBackend(workers=3, allow_mixed=True)) as backend:
        rows = list(backend.run(barrier_init, args, versions_work, list(range(30))))
    assert sorted(r["task"] for r in rows) == list(range(30))
    for r in rows:  # each row names the versions of the worker that played it
        assert r["worker_versions"].startswith(f"mujoco={r['mujoco']} dm-control=")
    # which environments played (shown if a node played no row)
    seen = (
        backend.environments,
        sorted({(r["mujoco"], r["worker_versions"]) for r in rows}),
        f"restarts={backend.restarts} actors_started={backend.actors_started}",
    )
    assert {r["mujoco"] for r in rows} == {"9.9.9", package_version("mujoco")}, seen
    assert len(backend.environments) == 2, seen


def test_a_mixed_study_records_each_kicks_worker_versions(mixed_node, two_plans_file, tmp_path):
    import csv
    import json

    from fkmujoco.experiments.truth import run_truth

    cfg = TruthConfig(
        defense="none", kicks_per_plan=6, grid_step=1.0, x_range=(1.0, 3.0),
        y_range=(1.0, 2.0), plans_file=str(two_plans_file), backend="ray", allow_mixed=True,
    )  # fmt: skip
    with closing(RayBackend(workers=3, allow_mixed=True)) as backend:
        run_truth(cfg, tmp_path / "study", progress=False, backend=backend)
    with open(tmp_path / "study" / "kicks.csv", newline="") as fh:
        cells = {r["worker_versions"] for r in csv.DictReader(fh)}
    assert cells and all(c.startswith("mujoco=") and " cpu=" in c for c in cells)
    summary = json.loads((tmp_path / "study" / "summary.json").read_text())
    recorded = {worker_versions(e) for e in summary["worker_environments"]}
    assert cells <= recorded  # every kick's worker is one the summary lists


PRIVATE = """
import sys
if sys.argv[1] == "ray-first":
    import ray
from fkmujoco.experiments.ray_backend import RayBackend
backend = RayBackend(workers=1)
assert sorted(backend.run(int, (), abs, [-1, -2])) == [1, 2]
import ray
print(sorted({n["NodeManagerAddress"] for n in ray.nodes()}))
backend.close()
"""


@pytest.mark.parametrize("order", ["backend-first", "ray-first"])
def test_a_private_instance_takes_the_loopback_address(order):
    """``RayBackend`` without an address starts Ray on 127.0.0.1 by itself (the suite's
    own setting removed from the command's environment), not on the network interface;
    a script that imported Ray first keeps Ray's own choice, and its sweep still runs."""
    import subprocess

    env = {k: v for k, v in os.environ.items() if k not in LOOPBACK_ENV}
    r = subprocess.run(
        [sys.executable, "-c", PRIVATE, order], capture_output=True, text=True, env=env,
        timeout=300,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    if order == "backend-first":
        assert r.stdout.strip().splitlines()[-1] == "['127.0.0.1']"
