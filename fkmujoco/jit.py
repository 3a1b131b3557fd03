"""``kernel``: numba's ``njit(cache=True)`` with an on-disk cache that cannot go stale.

Numba keys its cache on the kernel's own bytecode and checks the stamp of the
kernel's own file only. A kernel also depends on what it reads at compile time
from other files: the compiled functions it calls (their code is linked into
its cached machine code) and the values of globals (frozen in as constants).
Numba's cache does not notice when those files change, so a researcher who
edits, say, a distance in ``skills/defend.py`` kept getting results computed
with the old one from kernels in ``game/`` (issue 15).

A :func:`kernel`'s cache key adds a digest of the source of every ``fkmujoco``
module its file imports, directly or through others (read from the import
statements, so it is known before anything is imported). Every value and every
compiled function a kernel can see comes from those files, so any edit to one
of them gives new keys and the kernels that could be affected compile afresh;
edits elsewhere (commands, learning, docs) leave the cache alone. Why this and
not only constants as arguments: the kernels share compiled helpers across
files (one open-goal implementation, one defense-area distance) and one
implementation of each is worth more than a tidy call graph; constants that
cross a file are still passed as arguments where the Python side may change
them, so that a value patched at run time reaches the kernel too.

The first compilation in a process prints one line to stderr (a cold cache
costs tens of seconds on a slow machine; a warm one prints nothing).
"""

from __future__ import annotations

import functools
import hashlib
import re
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba
from numba.core import event, types
from numba.core.caching import FunctionCache
from numba.core.registry import CPUDispatcher

PACKAGE = "fkmujoco"
_ROOT = Path(__file__).resolve().parent


def _module_file(name: str, root: Path = _ROOT) -> Path | None:
    """The source file of module ``name`` of the package at ``root`` (None if not one)."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = root.joinpath(*parts[1:])
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _module_name(path: Path, root: Path) -> str:
    rel = path.relative_to(root).with_suffix("")
    parts = [PACKAGE, *rel.parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


_FROM = re.compile(r"^[ \t]*from[ \t]+(\.*)([\w.]*)[ \t]+import[ \t]+(\([^)]*\)|[^\n]*)", re.M)
_IMPORT = re.compile(r"^[ \t]*import[ \t]+([^\n]+)", re.M)


@functools.cache
def _imports(path: Path, root: Path) -> frozenset[Path]:
    """Package files that ``path`` imports anywhere in its text (and their packages'
    ``__init__``), absolute or relative. Read with two regular expressions, not a parse:
    every kernel file's closure is read at import, and a line of a docstring that looks
    like an import only adds a file to the key."""
    text = path.read_text(encoding="utf-8")
    here = _module_name(path, root).split(".")
    package = here if path.name == "__init__.py" else here[:-1]
    names: set[str] = set()
    for m in _IMPORT.finditer(text):
        names.update(part.split(" as ")[0].strip() for part in m.group(1).split(","))
    for m in _FROM.finditer(text):
        dots, base = m.group(1), m.group(2)
        if dots:
            up = package[: len(package) - len(dots) + 1]
            base = ".".join([*up, base] if base else up)
        names.add(base)
        for part in m.group(3).strip("()").replace("\n", ",").split(","):
            name = part.split(" as ")[0].split("#")[0].strip()
            if name.isidentifier():
                names.add(f"{base}.{name}")  # a submodule imported by name
    found: set[Path] = set()
    for name in names:
        parts = name.split(".")
        for k in range(1, len(parts) + 1):  # importing a.b.c runs a and a.b first
            f = _module_file(".".join(parts[:k]), root)
            if f is not None:
                found.add(f)
    return frozenset(found)


@functools.cache
def source_digest(path: str | Path, root: str | Path = _ROOT) -> str:
    """sha256 over the file at ``path`` and every package file it imports, transitively.

    What a kernel defined in ``path`` can depend on; computed once per file and process
    (a few milliseconds)."""
    root = Path(root).resolve()
    start = Path(path).resolve()
    seen: set[Path] = set()
    todo = [start]
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        todo.extend(_imports(f, root) - seen)
    h = hashlib.sha256()
    for f in sorted(seen):
        h.update(f"{f.relative_to(root)}\0{_file_digest(f)}\0".encode())
    return h.hexdigest()


def _file_digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


class SourceTreeCache(FunctionCache):
    """Numba's function cache, keyed also on :func:`source_digest` of the kernel's file."""

    def __init__(self, py_func: Callable) -> None:
        super().__init__(py_func)
        self._tree = source_digest(py_func.__code__.co_filename, _package_root(py_func))

    def _index_key(self, sig: Any, codegen: Any) -> tuple:
        return (*super()._index_key(sig, codegen), self._tree)


def _package_root(py_func: Callable) -> Path:
    """The ``fkmujoco`` directory that holds ``py_func``'s file (a copy of the package,
    e.g. in a test, keys on its own files)."""
    path = Path(py_func.__code__.co_filename).resolve()
    for parent in path.parents:
        if parent.name == PACKAGE and (parent / "__init__.py").is_file():
            return parent
    raise ValueError(f"kernel {py_func.__qualname__} is not in the {PACKAGE} package: {path}")


class Kernel(CPUDispatcher):
    """Numba's CPU dispatcher with the :class:`SourceTreeCache`, and one specialisation
    per argument type when called from other kernels.

    Numba compiles a kernel called from compiled code with a constant (``side=1``,
    ``False``) once more for that literal value: a second, third or fourth copy of the
    same machine code, 1-6 s of compilation each on this machine, most of the helpers'
    cold-start cost. A kernel here sees its arguments' plain types (int64, bool) and
    compiles once per layout and dtype; the arithmetic is the same (a literal only let
    LLVM fold ``1 * x``, which is exact)."""

    def enable_caching(self) -> None:
        self._cache = SourceTreeCache(self.py_func)

    def get_call_template(self, args: tuple, kws: dict) -> Any:
        return super().get_call_template(
            tuple(types.unliteral(a) for a in args),
            {k: types.unliteral(v) for k, v in kws.items()},
        )


def kernel(fn: Callable | None = None, /, **options: Any) -> Any:
    """A :class:`Kernel`: ``numba.njit(cache=True, **options)`` that cannot go stale.

    Use as ``@kernel`` or ``@kernel(inline="always")``."""
    if "cache" in options:
        raise TypeError("kernel() always caches; do not pass cache=")

    def wrap(f: Callable) -> Any:
        if numba.config.DISABLE_JIT:
            return f
        dispatcher = Kernel(py_func=f, locals={}, targetoptions={"nopython": True, **options})
        try:
            dispatcher.enable_caching()
        except RuntimeError as exc:  # numba found no folder it may write its cache to
            if "cannot cache function" not in str(exc):
                raise
            _warn_no_cache(f)
        return dispatcher

    return wrap if fn is None else wrap(fn)


NO_CACHE_WARNING = (
    "fkmujoco: warning: no writable folder for the numba kernels' cache (beside the "
    "package, nor NUMBA_CACHE_DIR or the user's cache): they compile at every start, "
    "tens of seconds; set NUMBA_CACHE_DIR to a writable folder to keep them"
)


@functools.cache
def _warn_no_cache_once() -> None:
    print(NO_CACHE_WARNING, file=sys.stderr, flush=True)


def _warn_no_cache(f: Callable) -> None:
    """A read-only install, every cache unwritable: the kernel runs uncached (numba
    compiles it in memory), with one warning per process instead of numba's
    ``cannot cache function`` traceback at import."""
    _warn_no_cache_once()


COMPILE_NOTICE = (
    "fkmujoco: compiling numba kernels for this machine (once after an install or an "
    "edit; later runs load them from the cache)"
)


class _CompileNotice(event.Listener):
    """Prints :data:`COMPILE_NOTICE` at the first compilation of a package kernel."""

    def __init__(self) -> None:
        self.said = False

    def on_start(self, ev: event.Event) -> None:
        if self.said:
            return
        py_func = getattr(ev.data.get("dispatcher"), "py_func", None)
        if getattr(py_func, "__module__", "").startswith(PACKAGE + "."):
            self.said = True
            print(COMPILE_NOTICE, file=sys.stderr, flush=True)

    def on_end(self, ev: event.Event) -> None:
        pass


event.register("numba:compile", _CompileNotice())
