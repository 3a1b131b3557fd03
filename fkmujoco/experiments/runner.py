"""One streaming parallel runner, with a pluggable backend.

A study is a list of independent tasks (a kick, a learning run) and a worker
function that turns one into a result row. The backend runs them wherever it
runs them (local processes, a Ray cluster) and yields each result as it
finishes, so the caller appends it to its store at once: an interruption loses
only what was in flight. Every worker process calls ``init(*init_args)`` once
(building a simulator costs more than most kicks), then ``work`` per task.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any, Protocol

from fkmujoco.errors import UserError

BACKENDS = ("local", "ray")
MAX_WORKERS = 1024
"""More processes than any one machine has cores is a typo (and more than the
operating system lets one pool start)."""
IN_FLIGHT_PER_WORKER = 4
"""Tasks queued per worker: enough to keep it busy, few enough that an
interrupt leaves little in flight."""


class Backend(Protocol):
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
                pending.add(pool.submit(work, task))
                if len(pending) >= limit:
                    break

        finished_all = False
        try:
            refill()
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for fut in finished:
                    yield fut.result()
                refill()
            finished_all = self._idle = True
        finally:  # on Ctrl-C, an error or an early close: drop what is queued, do not wait
            if not finished_all:
                for fut in pending:
                    fut.cancel()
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
        self._pool = ProcessPoolExecutor(
            self.workers, mp_context=mp_context, initializer=init, initargs=init_args
        )
        self._key = key
        return self._pool

    def close(self) -> None:
        """Stop the workers (they are kept between calls of ``run`` otherwise)."""
        if self._pool is not None:
            # an idle pool is waited for (cheap): Python 3.11's exit hook would otherwise
            # race its closing wakeup pipe and print an ignored OSError's traceback; a
            # busy one (Ctrl-C, an error) is not, so that an interrupt stops at once
            self._pool.shutdown(wait=self._idle, cancel_futures=True)
            self._pool = self._key = None

    def __del__(self) -> None:
        self.close()


def default_workers() -> int:
    """All cores."""
    return os.cpu_count() or 1


def make_backend(name: str, workers: int, address: str | None = None) -> Backend:
    """The backend called ``name``: "local" (processes here) or "ray" (a cluster)."""
    if name == "local":
        return LocalBackend(workers)
    if name == "ray":
        try:
            module = importlib.import_module("fkmujoco.experiments.ray_backend")
        except ModuleNotFoundError as exc:
            if exc.name not in ("fkmujoco.experiments.ray_backend", "ray"):
                raise
            raise UserError(f"backend 'ray' is not available ({exc.name} is missing)") from None
        return module.RayBackend(workers, address)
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


def check_address(backend: str, address: str | None) -> None:
    """An ``--address`` means a Ray cluster: refused with any other backend."""
    if address is not None and backend != "ray":
        raise UserError(f"--address {address!r} needs --backend ray")
