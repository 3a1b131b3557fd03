"""Sweeps of independent kicks on a Ray cluster (``--backend ray``), with the local
pool's interface and results.

Every worker is a Ray actor that runs the study's set-up once (``init(*init_args)``:
the scene compiled, the kernels loaded, the plans read, as a local pool process
does) and then plays task after task with ``work``. Kicks are seeded per task, not
per worker, so the results do not depend on which actor plays which kick: they are
the local backend's, field for field (tested). Results are yielded as they complete.

The actors outlive a call of ``run``: the next call with the same ``init`` and
``init_args`` (a learner calls ``run`` once per round of kicks) plays on them, as the
local pool keeps its processes; ``close()`` stops them (and a Ray instance this backend
started). A sweep that ends early (an error, Ctrl-C) stops its actors at once.

Losing a worker loses no task: when an actor dies (its process killed, its node
gone) the tasks it held go back to the queue and a replacement actor is started;
the sweep goes on with the actors that remain while the replacement waits for a
free CPU anywhere in the cluster (it may never get one if its node is gone for
good: the sweep then ends on the others). A task that raises ends the sweep with
its error, as the local pool does.

``address=None`` starts a private single-machine Ray instance with ``workers``
CPUs, without dashboard or usage statistics, listening on 127.0.0.1 only
(:data:`LOOPBACK_ENV`: nothing leaves the machine), and shuts it down
at the end; an address joins an existing cluster (``ray start --head`` on
one machine, ``ray start --address HEAD:6379`` on the others) and leaves it running.
Ray is imported here only, so the package runs without it.

**Failing fast.** An address is checked before anything is written
(:meth:`RayBackend.connect`): the name must resolve, the port must answer, and answer
as a gRPC server (Ray's GCS) does, each within ``connect_timeout`` seconds, and Ray
must then join within it too; otherwise one line
(:class:`~fkmujoco.errors.ClusterError`). A cluster is joined from a helper thread, so
that Ctrl-C and SIGTERM stop a command that waits for it; a private instance is started
in the calling thread (its processes die with the thread that started them).

**One physics.** Every actor reports its environment (package versions, CPU,
:func:`~fkmujoco.provenance.environment`) when its set-up is done, before its first
task. An actor whose environment differs from the driver's
(:func:`~fkmujoco.provenance.same_physics`) stops the sweep with one line naming its
node and what differs, unless ``allow_mixed``: then every result carries
``worker_versions``, that actor's versions and CPU, which the kick tables record.
"""

from __future__ import annotations

import logging
import os
import socket
import sys
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from fkmujoco.errors import ClusterError, UserError, WorkerLost
from fkmujoco.experiments.runner import CONNECT_TIMEOUT
from fkmujoco.provenance import differences, environment, same_physics, worker_versions

IN_FLIGHT_PER_WORKER = 2
"""Tasks queued at each actor: one playing, one waiting, so an actor never idles on
the driver's round trip, and an interrupted sweep leaves little in flight."""
START_TIMEOUT = 600.0
"""s to wait for a worker to start when no other worker is playing: past it the cluster
has no free CPU (or cannot start workers) and the sweep stops with an error."""
RAY_ENV = {"RAY_USAGE_STATS_ENABLED": "0", "RAY_DISABLE_DOCKER_CPU_WARNING": "1"}
"""Set before Ray starts: no usage statistics (no network), no container warning."""
LOOPBACK_ENV = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}
"""Set for a private instance when Ray is not yet imported: its nodes then take the loopback
address for their own (``ray._private.services.get_node_ip_address``), so a
single-machine instance listens on 127.0.0.1 only, not on the machine's network
interface. (Ray reads it as "no multi-machine cluster here", which a private instance
is; ``_node_ip_address="127.0.0.1"`` is no way to ask, since Ray turns a loopback
address into the network one.) Not set when joining a cluster, whose nodes must reach
the driver."""
HTTP2_PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + b"\x00\x00\x00\x04\x00\x00\x00\x00\x00"
"""What a gRPC client sends first (RFC 9113 3.4: the preface and an empty SETTINGS
frame); a gRPC server, as Ray's GCS is, answers with a SETTINGS frame (type 4)."""
SETTINGS_FRAME = 4


class _Worker:
    """A Ray actor: the study's set-up once, then one task per call."""

    def __init__(self, init: Callable[..., None], init_args: tuple) -> None:
        init(*init_args)

    def ready(self) -> tuple[int, str, dict]:
        """Its process id, node address and environment, once the set-up is done."""
        import ray

        return os.getpid(), ray.util.get_node_ip_address(), environment()

    def run(self, work: Callable[[Any], dict], task: Any) -> dict:
        return work(task)


def _host_port(address: str) -> tuple[str, int]:
    """``host:port`` of a cluster address ("ray://" and "auto" resolved as Ray does)."""
    text = address.strip()
    if text.startswith("ray://"):
        text = text[len("ray://") :]
    if text == "auto":
        try:
            from ray._private.services import canonicalize_bootstrap_address

            found = canonicalize_bootstrap_address("auto")
        except Exception:  # Ray's own lookup: a missing or stale cluster file
            found = None
        if not found:
            raise ClusterError("--address auto: no Ray cluster was started on this machine")
        text = found
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise UserError(f"--address {address!r} is not host:port (or auto)")
    return host.strip("[]"), int(port)


def _in_time(what: Callable[[], Any], timeout: float | None) -> tuple[bool, Any]:
    """Run ``what`` in a helper thread, waiting at most ``timeout`` s (None: as long as
    it takes) in a way Ctrl-C and SIGTERM interrupt; (finished, its value). Its error is
    raised here."""
    box: dict[str, Any] = {}

    def target() -> None:
        try:
            box["value"] = what()
        except BaseException as exc:  # handed to the waiting thread
            box["error"] = exc

    thread = threading.Thread(target=target, name="fkmujoco-ray-connect", daemon=True)
    thread.start()
    thread.join(timeout)
    if thread.is_alive():
        return False, None
    if "error" in box:
        raise box["error"]
    return True, box.get("value")


def probe(address: str, timeout: float = CONNECT_TIMEOUT) -> None:
    """Check that a gRPC server (a Ray cluster's GCS) answers at ``address`` within
    ``timeout`` s, without Ray: a ClusterError naming what failed otherwise."""
    host, port = _host_port(address)
    deadline = time.monotonic() + timeout
    try:
        done, infos = _in_time(
            lambda: socket.getaddrinfo(host, port, type=socket.SOCK_STREAM), timeout
        )
    except socket.gaierror as exc:
        raise ClusterError(
            f"--address {address!r}: cannot resolve {host!r} ({exc.strerror})"
        ) from None
    if not done:
        raise ClusterError(f"--address {address!r}: {host!r} did not resolve in {timeout:g} s")
    last = "no address"
    for family, kind, proto, _, where in infos:
        left = deadline - time.monotonic()
        if left <= 0:
            break
        try:
            with socket.socket(family, kind, proto) as sock:
                sock.settimeout(left)
                sock.connect(where)
                sock.sendall(HTTP2_PREFACE)
                head = b""
                while len(head) < 9:
                    chunk = sock.recv(9 - len(head))
                    if not chunk:
                        break
                    head += chunk
        except ConnectionRefusedError:
            last = "connection refused: nothing listens there"
            continue
        except TimeoutError:
            last = f"no answer within {timeout:g} s (--connect-timeout)"
            continue
        except OSError as exc:
            last = exc.strerror or str(exc)
            continue
        if len(head) == 9 and head[3] == SETTINGS_FRAME:
            return
        shown = head[:16].decode("latin-1").splitlines()[0] if head else "nothing"
        raise ClusterError(
            f"--address {address!r} is not a Ray cluster: it answered {shown!r}, not gRPC "
            "(give the head's GCS address, printed by ray start --head, port 6379 by default)"
        )
    raise ClusterError(f"--address {address!r}: {last}")


class _NoThreadWarning(logging.Filter):
    """Ray's warning that a driver joined from a helper thread sets no SIGTERM handler:
    fkmujoco's own handler stops it (docs/robustness.md)."""

    def filter(self, record: logging.LogRecord) -> bool:
        return "SIGTERM handler is not set" not in record.getMessage()


class RayBackend:
    """``run(init, init_args, work, tasks)`` over ``workers`` Ray actors."""

    def __init__(
        self,
        workers: int,
        address: str | None = None,
        connect_timeout: float = CONNECT_TIMEOUT,
        allow_mixed: bool = False,
    ) -> None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise UserError(f"workers {workers!r} must be a whole number >= 1")
        if address is not None and (not isinstance(address, str) or not address.strip()):
            raise UserError(f"Ray address {address!r} must be host:port or 'auto'")
        if isinstance(connect_timeout, bool) or not isinstance(connect_timeout, (int, float)):
            raise UserError(f"--connect-timeout {connect_timeout!r} is not a number")
        if not connect_timeout > 0:
            raise UserError(f"--connect-timeout {connect_timeout!r} must be > 0")
        self.workers = workers
        self.address = address
        self.connect_timeout = float(connect_timeout)
        self.allow_mixed = allow_mixed
        self.environments: list[dict] = []
        """The distinct environments of the actors that played (what actually ran)."""
        self.restarts = 0
        """Actors replaced after dying, over this backend's sweeps."""
        self.worker_pids: list[int] = []
        """Process ids of the actors of the running sweep (set-up finished)."""
        self.actors_started = 0
        """Actors started over this backend's sweeps (kept ones are not started again)."""
        self._kept: list[Any] = []  # ready actors kept from the last sweep
        self._key: tuple | None = None  # (init, init_args) they were set up with
        self._started = False  # whether this backend started the Ray instance

    # ------------------------------------------------------------------ ray
    def connect(self) -> None:
        """Join the cluster at ``address`` now, or fail in one line within
        ``connect_timeout`` (called before a run writes anything). A private Ray
        instance (no address) is started by the first sweep instead."""
        if self.address is not None:
            self._connect()

    def _connect(self):
        """Ray, initialised; whether this backend started it (and must shut it down)."""
        # only before Ray's constants are read: a driver that imported Ray itself keeps
        # Ray's default address, since its own nodes would otherwise take another one
        # than the driver and never find its GCS
        fresh = "ray._private.ray_constants" not in sys.modules
        private = LOOPBACK_ENV if self.address is None and fresh else {}
        for k, v in {**RAY_ENV, **private}.items():
            os.environ.setdefault(k, v)
        try:
            import ray
        except ImportError:
            raise UserError("--backend ray needs Ray: pip install 'ray>=2.40'") from None
        if ray.is_initialized():
            return ray
        if self.address is not None:
            probe(self.address, self.connect_timeout)
        kw: dict[str, Any] = dict(include_dashboard=False, log_to_driver=False)
        if self.address is None:
            # "local": a new instance even where a cluster started on this machine has
            # left its address file (ray.init would join that one, and refuse num_cpus)
            kw["address"], kw["num_cpus"] = "local", self.workers
        else:
            kw["address"] = self.address
        quiet = _NoThreadWarning()
        ray_log = logging.getLogger("ray._private.worker")
        ray_log.addFilter(quiet)
        try:
            if self.address is None:
                # in this thread: Ray starts its GCS and raylet with PR_SET_PDEATHSIG, which
                # Linux fires when the *thread* that started them ends, so a helper thread's
                # end would kill the private instance a minute before its driver noticed
                ray.init(**kw)
                done = True
            else:
                done, _ = _in_time(lambda: ray.init(**kw), self.connect_timeout)
        except Exception as exc:  # Ray raises bare Exceptions (a node too slow to start)
            where = "a local Ray instance" if self.address is None else self.address
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise ClusterError(f"cannot start or join Ray at {where}: {first}") from None
        finally:
            ray_log.removeFilter(quiet)
        if not done:
            raise ClusterError(
                f"--address {self.address!r} answered but Ray did not join it within "
                f"{self.connect_timeout:g} s (--connect-timeout)"
            )
        self._started = True
        return ray

    @property
    def kept_workers(self) -> int:
        """Actors kept, set up, from the last finished sweep (the next call's warm ones)."""
        return len(self._kept)

    def close(self) -> None:
        """Stop the kept actors, and the Ray instance if this backend started it."""
        kept, self._kept, self._key = self._kept, [], None
        if not kept and not self._started:
            return
        import ray

        if ray.is_initialized():
            for a in kept:
                ray.kill(a, no_restart=True)
            if self._started:
                ray.shutdown()
        self._started = False

    def _admit(self, node: str, env: dict) -> str:
        """Check a ready actor's environment against the driver's (see the module);
        its ``worker_versions`` cell."""
        if env not in self.environments:
            self.environments.append(env)
        if not same_physics(env):
            diff = "; ".join(differences(environment(), env)) or "another environment"
            if not self.allow_mixed:
                raise ClusterError(
                    f"the Ray worker on node {node} runs another physics than this driver "
                    f"({diff}); its kicks would not be this study's: install the same "
                    "versions there, or give --allow-mixed (every kick row then records "
                    "its worker's versions)"
                )
        return worker_versions(env)

    # ------------------------------------------------------------------ run
    def run(
        self,
        init: Callable[..., None],
        init_args: tuple,
        work: Callable[[Any], dict],
        tasks: Sequence[Any],
    ) -> Iterator[dict]:
        """Yield ``work(task)`` for every task, in completion order (see the module)."""
        queue: deque[Any] = deque(tasks)
        if not queue:
            return
        ray = self._connect()
        remote_worker = ray.remote(num_cpus=1, max_restarts=0, max_task_retries=0)(_Worker)
        actors: dict[Any, Any] = {}  # actor handle -> its ready ref (None once ready)
        pending: dict[Any, tuple[Any, Any]] = {}  # task ref -> (actor, task)
        booting: dict[Any, Any] = {}  # ready ref -> actor
        load: dict[Any, int] = {}
        tags: dict[Any, str] = {}  # actor -> its worker_versions (with allow_mixed)
        deaths = 0  # actors lost since the last finished task
        key = (init, init_args)
        if self._key == key:  # the last sweep's actors, already set up the same way
            for a in self._kept:
                actors[a], load[a] = None, 0
        else:
            for a in self._kept:
                ray.kill(a, no_restart=True)
            self.worker_pids = []
        self._kept, self._key = [], key

        def start_actor() -> None:
            a = remote_worker.remote(init, init_args)
            ref = a.ready.remote()
            actors[a], booting[ref], load[a] = ref, a, 0
            self.actors_started += 1

        def feed() -> None:
            for a in list(actors):
                while queue and actors[a] is None and load[a] < IN_FLIGHT_PER_WORKER:
                    task = queue.popleft()
                    pending[a.run.remote(work, task)] = (a, task)
                    load[a] += 1

        def lose(a) -> None:
            """Actor ``a`` died: its tasks back to the queue (in order), a replacement."""
            nonlocal deaths
            if a not in actors:
                return
            deaths += 1
            if deaths > 2 * self.workers + 2:
                raise WorkerLost(
                    f"{deaths} Ray workers died in a row without finishing a task; "
                    "see the Ray logs (ray status, /tmp/ray/session_latest/logs)"
                )
            back = [(r, t) for r, (b, t) in pending.items() if b is a]
            for r, _ in back:
                del pending[r]
            queue.extendleft(t for _, t in reversed(back))
            for r, b in list(booting.items()):
                if b is a:
                    del booting[r]
            del actors[a], load[a]
            ray.kill(a, no_restart=True)
            self.restarts += 1
            start_actor()

        finished = False
        try:
            for _ in range(min(self.workers, len(queue)) - len(actors)):
                start_actor()
            while queue or pending:
                feed()
                # actors that finished booting first: ray.wait answers in the list's
                # order, so with quick tasks a busy actor's results would otherwise
                # keep the others from ever being admitted and fed
                waiting = list(booting) + list(pending)
                timeout = None if pending else START_TIMEOUT
                done, _ = ray.wait(waiting, num_returns=1, timeout=timeout)
                if not done:
                    raise UserError(
                        f"no Ray worker started within {START_TIMEOUT:g} s: the cluster has "
                        "no free CPU for one (ray status shows its resources)"
                    )
                ref = done[0]
                if ref in booting:
                    a = booting.pop(ref)
                    try:
                        pid, node, env = ray.get(ref)
                    except ray.exceptions.RayActorError:
                        lose(a)
                        continue
                    except ray.exceptions.RayTaskError as exc:
                        raise _cause(exc) from None  # init itself failed: as locally
                    tags[a] = self._admit(node, env)
                    actors[a] = None
                    self.worker_pids.append(pid)
                    continue
                a, task = pending.pop(ref)
                try:
                    result = ray.get(ref)
                except ray.exceptions.RayActorError:
                    pending[ref] = (a, task)  # lose() gives it back to the queue
                    lose(a)
                    continue
                except ray.exceptions.RayTaskError as exc:
                    raise _cause(exc) from None
                load[a] -= 1
                deaths = 0
                if self.allow_mixed and isinstance(result, dict):
                    result = {**result, "worker_versions": tags.get(a, "")}
                yield result
            finished = True
        finally:
            # a finished sweep keeps its set-up actors for the next call; an early end
            # (an error, Ctrl-C, the caller stopping) stops them with their queued tasks
            for a in list(actors):
                if finished and actors[a] is None:
                    self._kept.append(a)
                else:
                    ray.kill(a, no_restart=True)
            if not finished:
                self._key = None


def _cause(exc: Exception) -> BaseException:
    """The worker's own exception (a UserError stays one), else Ray's."""
    cause = getattr(exc, "cause", None)
    return cause if isinstance(cause, BaseException) else exc
