"""Extension points by name: one registry type for defenses, pass scores, learners and
plan sets.

A :class:`Registry` maps names to :class:`Entry` objects. An entry's ``target`` is what
builds the thing: a callable (a class is one), or an ``"module:attr"`` string imported
when the entry is first built, as Gymnasium's ``entry_point`` is (so that listing the
names for a help text imports nothing). ``kwargs`` are given to the target before the
caller's own, as Gymnasium's ``EnvSpec.kwargs``. What the target builds is checked
against the registry's required methods and attributes, so that a user's mistake is
one line naming it, at the name, not a traceback deep in an episode.

The registries::

    fkmujoco.game.defenses.registry.DEFENSES   defenses (reset, decide, name)
    fkmujoco.game.pass_scores.PASS_SCORES      pass scores (score, start_episode, name)
    fkmujoco.learning.registry.POLICIES        learners (select, update), with metadata
    fkmujoco.game.plan_sets.PLAN_SETS          plan sets (a list of checked plans)

A user's script adds to them::

    DEFENSES.register("wall", WallDefense, description="five robots on the goal line")

Names are lower-case letters, digits, '.', '-' and '_'; a look-up ignores case and
surrounding blanks, and an unknown name is a one-line :class:`UnknownName` (a
:class:`~fkmujoco.errors.UserError`, and a ``KeyError`` so that a registry is a
read-only ``Mapping`` of name to entry). Registration order is kept: the built-ins
first. This module imports the standard library and :mod:`fkmujoco.errors` only.
"""

from __future__ import annotations

import importlib
import re
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

from fkmujoco.errors import UserError

T = TypeVar("T")

NAME = re.compile(r"[a-z0-9][a-z0-9._-]*\Z")
"""A registrable name: what a flag, a file name and a JSON field can all hold as is."""
ENTRY_POINT = re.compile(r"[A-Za-z_][\w.]*:[A-Za-z_][\w.]*\Z")
"""A lazy target: ``"package.module:attribute"`` (the attribute may be dotted)."""


class UnknownName(UserError, KeyError):
    """A name no registry entry has (a UserError for the command line, a KeyError for
    ``Mapping`` semantics: ``in``, ``get``)."""

    __str__ = Exception.__str__  # KeyError's would quote the message


def load_entry_point(target: str) -> Any:
    """The object an ``"module:attr"`` string names (Gymnasium's ``load_env_creator``);
    a module or attribute that does not exist is one line naming the string."""
    if not ENTRY_POINT.match(target):
        raise UserError(f"entry point {target!r} is not 'package.module:attribute'")
    module_name, _, attr = target.partition(":")
    try:
        obj: Any = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name is None or not module_name.startswith(exc.name):
            raise  # the module exists; something it imports does not
        raise UserError(f"entry point {target!r}: no module {exc.name!r}") from None
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise UserError(f"entry point {target!r}: {module_name} has no {attr!r}") from None
    return obj


@dataclass(frozen=True)
class Entry(Generic[T]):
    """One registered name: what builds it, and what a help text says of it.

    A registry made with its own ``entry_type`` (a subclass of this one, a frozen
    dataclass) keeps further metadata as that subclass's fields; the learners' is
    :class:`fkmujoco.learning.registry.PolicyEntry`.
    """

    name: str
    target: Callable[..., T] | str
    """A callable building the thing, or its ``"module:attr"`` import path."""
    description: str = ""
    """Shown beside the name in help texts."""
    kwargs: Mapping[str, Any] = field(default_factory=dict)
    """Keyword arguments of the target, before (and overridden by) the caller's."""

    @property
    def lazy(self) -> bool:
        """Whether the target is an import path not imported yet by this entry."""
        return isinstance(self.target, str)

    def load(self) -> Callable[..., T]:
        """The target itself (importing a lazy one's module)."""
        if isinstance(self.target, str):
            return load_entry_point(self.target)
        return self.target


class Registry(Mapping[str, Entry[T]], Generic[T]):
    """Names of one kind of extension, each with the :class:`Entry` that builds it.

    ``kind`` names the extension in messages ("defense"); ``methods`` are the callables
    and ``attributes`` the attributes (name -> type) every object it builds or is handed
    must have; ``check`` (optional) is a last say on such an object, returning it (or
    what it is made into) or raising a UserError; ``entry_type`` is the entry class
    (:class:`Entry` or a subclass holding metadata as fields).
    """

    def __init__(
        self,
        kind: str,
        *,
        methods: Sequence[str] = (),
        attributes: Mapping[str, type] | None = None,
        check: Callable[[Any, str], T] | None = None,
        entry_type: type[Entry] = Entry,
    ) -> None:
        self.kind = kind
        self.methods = tuple(methods)
        self.attributes = dict(attributes or {})
        self._check = check
        self.entry_type = entry_type
        self._entries: dict[str, Entry[T]] = {}

    # ---------------------------------------------------------------- registering
    def register(
        self,
        name: str,
        target: Callable[..., T] | str,
        *,
        description: str = "",
        kwargs: Mapping[str, Any] | None = None,
        replace: bool = False,
        **metadata: Any,
    ) -> Entry[T]:
        """Make ``target`` (a callable, or ``"module:attr"``) the one called ``name``.

        A taken name is refused unless ``replace`` (so that a script cannot shadow a
        built-in by accident); ``metadata`` are the entry type's further fields."""
        if not isinstance(name, str) or not NAME.match(name):
            raise UserError(
                f"{self.kind} name {name!r} must be lower case letters, digits, '.', '-' or '_'"
            )
        if isinstance(target, str):
            if not ENTRY_POINT.match(target):
                raise UserError(
                    f"{self.kind} {name!r}: target {target!r} is not 'package.module:attribute'"
                )
        elif not callable(target):
            raise UserError(f"{self.kind} {name!r}: target {target!r} is not callable")
        if name in self._entries and not replace:
            raise UserError(f"{self.kind} {name!r} is already registered (pass replace=True)")
        try:
            entry = self.entry_type(name, target, description, dict(kwargs or {}), **metadata)
        except TypeError as exc:
            raise UserError(f"{self.kind} {name!r}: {exc}") from None
        self._entries[name] = entry
        return entry

    def unregister(self, name: str) -> None:
        """Forget the entry called ``name`` (a script cleaning up after itself)."""
        del self._entries[self.key(name)]

    def snapshot(self) -> dict[str, Entry[T]]:
        """The entries as they are now, for :meth:`restore` (a test, a notebook)."""
        return dict(self._entries)

    def restore(self, snapshot: Mapping[str, Entry[T]]) -> None:
        """The entries of an earlier :meth:`snapshot`, in its order."""
        self._entries = dict(snapshot)

    # ---------------------------------------------------------------- looking up
    def key(self, name: object) -> str:
        """``name`` as registered (case and surrounding blanks ignored), or a one-line
        :class:`UnknownName` naming it and the known names: the one name check."""
        key = name.strip().lower() if isinstance(name, str) else None
        if key not in self._entries:
            raise UnknownName(
                f"unknown {self.kind} {name!r} (choose from {', '.join(self._entries)})"
            )
        return key

    def __getitem__(self, name: object) -> Entry[T]:
        return self._entries[self.key(name)]

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and name.strip().lower() in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(tuple(self._entries))

    def __len__(self) -> int:
        return len(self._entries)

    def names(self) -> tuple[str, ...]:
        """The registered names: the built-ins first, then in the order registered."""
        return tuple(self._entries)

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}: {', '.join(self._entries)})"

    # ---------------------------------------------------------------- building
    def build(self, name: str, *args: Any, **kwargs: Any) -> T:
        """A new object by name: the entry's target called with ``args`` and its
        ``kwargs`` updated by these, then checked (:meth:`check`)."""
        entry = self[name]
        return self.check(entry.load()(*args, **{**entry.kwargs, **kwargs}), entry.name)

    def check(self, obj: Any, name: str | None = None) -> T:
        """``obj`` if it has what every object of this kind has (else a UserError
        naming ``name`` or its ``name`` attribute and what it lacks)."""
        label = name if name is not None else getattr(obj, "name", type(obj).__name__)
        missing = [m for m in self.methods if not callable(getattr(obj, m, None))]
        missing += [
            f"a {kind.__name__} {attr}"
            for attr, kind in self.attributes.items()
            if not isinstance(getattr(obj, attr, None), kind)
        ]
        if missing:
            raise UserError(
                f"{self.kind} {label!r} ({type(obj).__name__}) has no {', '.join(missing)}"
            )
        return self._check(obj, label) if self._check is not None else obj

    def resolve(self, obj: str | T, *args: Any, **kwargs: Any) -> T:
        """A new object from a name (:meth:`build`), or the object itself, checked."""
        if isinstance(obj, str):
            return self.build(obj, *args, **kwargs)
        return self.check(obj)

    # ---------------------------------------------------------------- help
    def describe(self, descriptions: bool = True) -> str:
        """The names for a help text, "time, angle, combined, none (goalie only)" (with
        ``descriptions=False`` the names only)."""
        return ", ".join(
            f"{n} ({e.description})" if descriptions and e.description else n
            for n, e in self._entries.items()
        )
