"""One streaming parallel runner, with a pluggable backend.

A study is a list of independent tasks (a kick, a learning run) and a worker
function that turns one into a result row. The backend runs them wherever it
runs them (local processes, a Ray cluster) and yields each result as it
finishes, so the caller appends it to its store at once: an interruption loses
only what was in flight. Every worker process calls ``init(*init_args)`` once
(building a simulator costs more than most kicks), then ``work`` per task.

A local worker process never outlives the run that started it: it dies with its
parent (``kill -9``, the out-of-memory killer, a second Ctrl-C), so that no orphan
keeps playing kicks, holding memory or the folder's lock (docs/robustness.md). A
worker that dies is :class:`~fkmujoco.errors.WorkerLost` (one line, its cause); an
error in ``init`` reaches the caller as the error itself, raised by the first task.
"""

from __future__ import annotations

import importlib
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol

from fkmujoco.errors import UserError, WorkerLost

BACKENDS = ("local", "ray")
CONNECT_TIMEOUT = 10.0
"""s: how long a cluster address may take to answer (``--connect-timeout``'s default;
the Ray backend's own constant, kept here so that ``--help`` imports no Ray)."""
MAX_CONNECT_TIMEOUT = 3600.0
MAX_WORKERS = 1024
"""More processes than any one machine has cores is a typo (and more than the
operating system lets one pool start)."""
IN_FLIGHT_PER_WORKER = 4
"""Tasks queued per worker: enough to keep it busy, few enough that an
interrupt leaves little in flight."""
PARENT_POLL_SECONDS = 0.5
"""How often a worker checks that its parent still runs (where the kernel cannot be
asked to signal it, and as a second line where it can)."""
PR_SET_PDEATHSIG = 1
"""Linux prctl(2) option: the signal a process gets when the thread that made it ends."""


# ---------------------------------------------------------------- worker processes
def die_with_parent(parent: int, kernel: bool = True) -> None:
    """End this process when process ``parent`` ends.

    On Linux the kernel is asked to send SIGKILL (``prctl(PR_SET_PDEATHSIG)``; it fires
    when the *thread* that started this process ends, so ``kernel`` is only for a
    process started by its parent's main thread); everywhere a daemon thread polls
    the parent id, which changes when the parent is gone (the orphan is adopted)."""
    if kernel and sys.platform.startswith("linux"):
        import ctypes

        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):
            pass  # the polling thread below still ends it
    if os.getppid() != parent:  # the parent ended before the kernel was asked
        os._exit(1)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL_SECONDS)
        os._exit(1)

    threading.Thread(target=watch, name="fkmujoco-parent-watch", daemon=True).start()


_INIT_FAILURE: list[BaseException] = []
"""The error of this worker's ``init``, raised again by its every task."""


def start_worker(parent: int, kernel: bool, init: Callable[..., None], init_args: tuple) -> None:
    """A local pool's initializer: tie the process to its parent, leave Ctrl-C and
    SIGTERM to the parent (a forked worker inherits its handlers), run ``init``.

    An error in ``init`` is kept and raised by the first task, so that the caller sees
    that error (a bad plan file is a one-line UserError) instead of the pool's
    ``BrokenProcessPool``."""
    die_with_parent(parent, kernel)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        init(*init_args)
    except Exception as exc:
        _INIT_FAILURE.append(exc)


def run_task(work: Callable[[Any], dict], task: Any) -> dict:
    """One task in a local worker (``work(task)``), or the worker's ``init`` error."""
    if _INIT_FAILURE:
        raise _INIT_FAILURE[0]
    return work(task)


def _how_it_ended(processes: Sequence[Any]) -> str:
    """Why a pool broke: the first worker that ended by itself, by signal or exit code
    (the others are stopped by the pool with SIGTERM once one has died)."""
    for p in processes:
        p.join(timeout=1.0)
    codes = [p.exitcode for p in processes if p.exitcode not in (None, 0, -signal.SIGTERM)]
    if not codes:
        return "it ended abruptly"
    code = codes[0]
    if code < 0:
        name = signal.Signals(-code).name
        why = ", as the out-of-memory killer does" if -code == signal.SIGKILL else ""
        return f"it was killed by {name}{why}"
    return f"it exited with code {code}"


class Backend(Protocol):
    def connect(self) -> None:
        """Make sure the workers can be reached, or fail in one line: called before a
        run writes anything (a local pool: nothing to check)."""
        ...

    def run(
        self,
        init: Callable[..., None],
        init_args: tuple,
        work: Callable[[Any], dict],
        tasks: Sequence[Any],
    ) -> Iterator[dict]:
        """Yield work(task) for every task, in completion order. Each worker
        process calls init(*init_args) once before its first task. init and
        work are module-level functions (picklable by reference). The workers may be
        kept for the next call with the same init and init_args."""
        ...

    def close(self) -> None:
        """Stop the workers kept between calls of ``run``."""
        ...


class LocalBackend:
    """A pool of ``workers`` processes on this machine.

    ``context`` is a multiprocessing start method (None: the platform's
    default, fork on Linux, which starts workers in milliseconds; ``"spawn"``
    for work that must not inherit the parent's threads).
    """

    def __init__(self, workers: int, context: str | None = None) -> None:
        self._pool: ProcessPoolExecutor | None = None
        self._key: tuple | None = None
        self._idle = True  # no task of a run is pending
        if isinstance(workers, bool) or not isinstance(workers, int):
            raise UserError(f"--workers {workers!r} is not a whole number")
        if not 1 <= workers <= MAX_WORKERS:
            raise UserError(f"--workers {workers!r} must be in [1, {MAX_WORKERS}]")
        self.workers = workers
        self.context = context
        self.environments: list[dict] = []
        """Where the tasks ran: none recorded, the workers are this process's forks."""

    def connect(self) -> None:
        """Nothing to reach: the workers start with the first ``run``."""

    def run(
        self,
        init: Callable[..., None],
        init_args: tuple,
        work: Callable[[Any], dict],
        tasks: Sequence[Any],
    ) -> Iterator[dict]:
        if not tasks:
            return
        pool = self._pool_for(init, init_args)
        self._idle = False
        pending: set[Future] = set()
        it = iter(tasks)
        limit = IN_FLIGHT_PER_WORKER * self.workers

        def refill() -> None:
            for task in it:
                pending.add(pool.submit(run_task, work, task))
                if len(pending) >= limit:
                    break

        finished_all = False
        try:
            refill()
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for fut in finished:
                    try:
                        result = fut.result()
                    except BrokenProcessPool:
                        how = _how_it_ended(self._processes())
                        raise WorkerLost(
                            f"a worker process died ({how}); the finished results are kept: "
                            "run the same command again to resume"
                        ) from None
                    yield result
                refill()
            finished_all = self._idle = True
        finally:  # on Ctrl-C, an error or an early close: stop the workers, do not wait
            if not finished_all:
                self.close()

    def _pool_for(self, init: Callable[..., None], init_args: tuple) -> ProcessPoolExecutor:
        """The pool of the last call if it was set up the same way (a learner calls
        ``run`` once per round of kicks: its workers keep their simulators)."""
        key = (init, init_args)
        if self._pool is not None and self._key == key:
            return self._pool
        self.close()
        mp_context = None
        if self.context is not None:
            import multiprocessing as mp

            mp_context = mp.get_context(self.context)
        # the kernel's parent-death signal only for workers started by the main thread
        # (it fires when the starting thread ends; the pool starts them in ``submit``)
        kernel = threading.current_thread() is threading.main_thread()
        self._pool = ProcessPoolExecutor(
            self.workers,
            mp_context=mp_context,
            initializer=start_worker,
            initargs=(os.getpid(), kernel, init, init_args),
        )
        self._key = key
        return self._pool

    def _processes(self) -> list[Any]:
        """The pool's worker processes (``multiprocessing.Process``), [] if unknown."""
        procs = getattr(self._pool, "_processes", None)  # no public accessor before 3.14
        return list(procs.values()) if isinstance(procs, dict) else []

    def close(self) -> None:
        """Stop the workers (they are kept between calls of ``run`` otherwise)."""
        if self._pool is not None:
            busy = not self._idle
            procs = self._processes() if busy else []
            # an idle pool is waited for (cheap): Python 3.11's exit hook would otherwise
            # race its closing wakeup pipe and print an ignored OSError's traceback; a
            # busy one (Ctrl-C, an error) is not, and its workers are stopped at once
            # (their tasks are dropped). Its futures are not cancelled: the pool fails
            # them when it sees its workers gone, and failing a cancelled one raises in
            # its thread (InvalidStateError, Python 3.11)
            self._pool.shutdown(wait=not busy, cancel_futures=not busy)
            for proc in procs:
                if proc.is_alive():
                    proc.terminate()
            self._pool = self._key = None

    def __del__(self) -> None:
        self.close()


def default_workers() -> int:
    """All cores."""
    return os.cpu_count() or 1


def make_backend(
    name: str,
    workers: int,
    address: str | None = None,
    connect_timeout: float | None = None,
    allow_mixed: bool = False,
) -> Backend:
    """The backend called ``name``: "local" (processes here) or "ray" (a cluster, joined
    within ``connect_timeout`` s, default 10; ``allow_mixed``: admit workers of other
    versions, docs/scaling.md)."""
    if name == "local":
        return LocalBackend(workers)
    if name == "ray":
        try:
            module = importlib.import_module("fkmujoco.experiments.ray_backend")
        except ModuleNotFoundError as exc:
            if exc.name not in ("fkmujoco.experiments.ray_backend", "ray"):
                raise
            raise UserError(f"backend 'ray' is not available ({exc.name} is missing)") from None
        timeout = module.CONNECT_TIMEOUT if connect_timeout is None else connect_timeout
        return module.RayBackend(workers, address, timeout, allow_mixed)
    raise UserError(f"unknown backend {name!r} (choose from {', '.join(BACKENDS)})")


def backend_option(what: str) -> Any:
    """The ``--backend`` option of a command whose ``what`` run in parallel."""
    from fkmujoco.experiments.config import TEXT, option

    return option(
        "local", TEXT, f"where {what} run: local processes or a Ray cluster (docs/scaling.md)",
        "NAME", choices=BACKENDS, record=None,
    )  # fmt: skip


def address_option() -> Any:
    """The ``--address`` option: the Ray cluster to join (with ``--backend ray``)."""
    from fkmujoco.experiments.config import TEXT, option

    return option(
        None, TEXT, "with --backend ray: the cluster to join (host:port, or auto); default: a "
        "Ray of this machine's own", "ADDR", record=None,
    )  # fmt: skip


def connect_timeout_option() -> Any:
    """The ``--connect-timeout`` option: how long a cluster address may take to answer."""
    from fkmujoco.experiments.config import NUMBER, option

    return option(
        CONNECT_TIMEOUT, NUMBER, "with --address: seconds the cluster may take to answer and "
        "join before the run stops, in one line and before anything is written", "S",
        above=0, at_most=MAX_CONNECT_TIMEOUT, record=None,
    )  # fmt: skip


def allow_mixed_option() -> Any:
    """The ``--allow-mixed`` option: admit kicks of another physics into one study (cluster
    workers of other versions or CPUs; a study resumed where it was not made)."""
    from fkmujoco.experiments.config import SWITCH, option

    return option(
        False, SWITCH, "admit kicks played under another physics than the study's: Ray "
        "workers whose versions or CPU differ from this driver's, or a study resumed under "
        "other versions or on another CPU than it was made with (refused otherwise); every "
        "such kick row then records the versions that played it", record=None,
    )  # fmt: skip


def check_address(backend: str, address: str | None) -> None:
    """An ``--address`` means a Ray cluster: refused with any other backend."""
    if address is not None and backend != "ray":
        raise UserError(f"--address {address!r} needs --backend ray")
