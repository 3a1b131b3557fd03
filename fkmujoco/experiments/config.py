"""A command's options, declared once: the flags, the help, the TOML keys, the checks
and the record all derive from one frozen dataclass.

A config is a frozen dataclass deriving from :class:`Config` whose fields are declared
with :func:`option`. ``LearnConfig`` (:mod:`fkmujoco.experiments.learn_config`) and
``TruthConfig`` (:mod:`fkmujoco.experiments.truth`) are two; a new command's is
declared the same way, for example the coming ``fkmujoco design``::

    from dataclasses import dataclass
    from typing import ClassVar

    from fkmujoco.experiments.config import NUMBER, PATH, TEXT, WHOLE, Config, option
    from fkmujoco.game.defenses.registry import DEFENSES

    @dataclass(frozen=True)
    class DesignConfig(Config):
        SECTION: ClassVar[str] = "design"   # its [design] table in a shared config file

        defense: str = option(None, TEXT, "defense: {choices}", "D", choices=DEFENSES,
                              required=True)
        budget: int = option(200, WHOLE, "kicks the design may play", "N", at_least=1)
        spacing: float = option(0.3, NUMBER, "closest two receivers, m", above=0)
        out: str | None = option(None, PATH, "output folder", "DIR", record=None)

        def check(self) -> None:   # rules between options (each one is checked already)
            ...

and then::

    add_arguments(parser, DesignConfig)   # --config FILE.toml and one flag per option
    cfg = DesignConfig.from_args(args)    # defaults < the file < the flags
    cfg = DesignConfig(defense="time")    # from code: checked the same way
    cfg.describe()                        # what design.json records

**Checked at construction.** ``__post_init__`` checks every option's type (a string
is not a number: ``LearnConfig(runs="2")`` is a one-line UserError naming ``--runs``),
its bounds and choices, canonicalises registry names (``"TIME "`` -> ``"time"``),
then calls :meth:`Config.check` for the rules between options. What depends on the
file system (a folder that is a file, a map that does not parse) is
:meth:`Config.validate`'s, called by the run, so that a config can be made before its
output folder exists. A frozen dataclass pickles as it is: worker processes receive
the config object itself.

**Flags and help.** The flag is ``--`` and the field's name with ``-`` for ``_``
(``flag=`` gives another, ``flag=""`` none: a TOML-only table such as ``[sim]``);
``aliases`` are further spellings. The help is the declared line, with
``(default X)`` appended when there is a default, and ``{choices}`` or ``{names}``
replaced by the registry's description or its names (read when the parser is built,
so that a script's registrations show).

**Config files** (:func:`read_config`). A key is the flag's name (or an alias's)
without ``--``, written with ``_`` or ``-``, which are **one key**: giving both
spellings is refused. A file is either flat (the options at the top level) or made
of one table per command (``[truth]``, ``[learn]``, ``[design]``), for keeping a
study's commands in one file; each command reads its own table, and a table of the
file that is not an option of the command (an option may itself be a table:
learn's ``[sim]``) makes the file sectioned. **A relative path in a config file is
relative to the folder the file is in**, so a config can be moved with the results it
points to and read from any current directory; paths given as flags are relative to
the current directory, as always. Values in a file are typed as in code (``runs =
"2"`` is refused); on the command line they are text, parsed by
:mod:`fkmujoco.values`, the one number parser of every command (a config's or not).

**The record** (:meth:`Config.describe`). Each option says whether and where it is
recorded in the run's configuration file (``truth.json``, ``run.json``): at the top
level (``record=""``, the default), in a named group (``record="settings"``) or not
at all (``record=None``: where to write, how many processes, how to print). An option
added later with ``omit_default=True`` is left out while it has its default, so that
every folder written before it exists still matches its options (resumes, replays).
"""

from __future__ import annotations

import argparse
import dataclasses
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Self

from fkmujoco.errors import UserError
from fkmujoco.registry import Registry
from fkmujoco.values import bounded, number, whole

MISSING = dataclasses.MISSING


# ---------------------------------------------------------------- kinds of option
@dataclass(frozen=True)
class Kind:
    """What an option holds: how a flag's text becomes it (``from_text``) and how a
    typed value (code, TOML) is checked (``from_value``); both raise UserError."""

    what: str
    from_text: Callable[[Any], Any]
    from_value: Callable[[Any], Any]
    switch: bool = False
    nargs: int | None = None
    table: bool = False
    separator: str | None = None
    """Text holding several values joined by this (a config file's relative paths
    are then made relative to its folder one by one)."""


def _typed(types: tuple[type, ...], what: str, then: Callable[[Any], Any] = lambda v: v):
    def check(value: Any) -> Any:
        if isinstance(value, bool) and bool not in types or not isinstance(value, types):
            raise UserError(f"{value!r} is not {what}")
        return then(value)

    return check


def _pair(value: Any, parse: Callable[[Any], float]) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise UserError(f"{value!r} must be two numbers LO HI")
    return (parse(value[0]), parse(value[1]))


WHOLE = Kind("a whole number", whole, _typed((int,), "a whole number"))
NUMBER = Kind("a number", number, _typed((int, float), "a number", number))
TEXT = Kind("a string", str, _typed((str,), "a string"))
PATH = Kind("a path", str, _typed((str,), "a path"))
"""Text that is a path: relative to the config file's folder when it comes from one."""
PATHS = Kind("comma-separated paths", str, _typed((str,), "comma-separated paths"), separator=",")
"""Text that is paths joined by commas ("a,b"), each relative to the config file's folder
when it comes from one."""
SWITCH = Kind("true or false", lambda v: v, _typed((bool,), "true or false"), switch=True)
PAIR = Kind(
    "two numbers",
    lambda v: _pair(v, number),
    lambda v: _pair(v, _typed((int, float), "a number", number)),
    nargs=2,
)
TABLE = Kind("a table", lambda v: v, _typed((Mapping,), "a table", lambda v: dict(v)), table=True)


def option(
    default: Any,
    kind: Kind,
    help: str,
    metavar: str | tuple[str, ...] | None = None,
    *,
    choices: tuple[str, ...] | Registry | None = None,
    required: bool = False,
    path: bool | None = None,
    flag: str | None = None,
    aliases: tuple[str, ...] = (),
    at_least: float | None = None,
    at_most: float | None = None,
    above: float | None = None,
    record: str | None = "",
    omit_default: bool = False,
) -> Any:
    """A :class:`Config` field and everything the command line and the file need of it.

    ``choices`` is a tuple of values or a :class:`~fkmujoco.registry.Registry` (a name
    is then canonicalised; with ``path`` a value it does not know is a path, as
    ``--plans NAME|FILE``). ``required``: None is refused. ``path``: relative to the
    config file's folder when read from one (default: for ``PATH`` options).
    ``at_least``, ``at_most``, ``above``: bounds of a number. ``record``: where the
    run's configuration file records it ("" top level, a group's name, None not at
    all); ``omit_default``: not recorded while it has its default. A mutable default
    (a dict) is copied for each config."""
    meta = dict(
        kind=kind, help=help, metavar=metavar, choices=choices, required=required,
        path=kind in (PATH, PATHS) if path is None else path, flag=flag, aliases=aliases,
        bounds=dict(at_least=at_least, at_most=at_most, above=above), record=record,
        omit_default=omit_default,
    )  # fmt: skip
    if isinstance(default, (dict, list)):
        return field(default_factory=lambda: type(default)(default), metadata=meta)
    return field(default=default, metadata=meta)


def flag_of(f: dataclasses.Field) -> str:
    """The option's flag ("--kicks-per-plan"), "" if it has none."""
    given = f.metadata["flag"]
    return given if given is not None else "--" + f.name.replace("_", "-")


def label_of(f: dataclasses.Field) -> str:
    """How messages name the option: its flag, or its key for a TOML-only one."""
    return flag_of(f) or f"[{f.name}]"


def keys_of(f: dataclasses.Field) -> tuple[str, ...]:
    """The TOML keys of the option, in their ``_`` spelling."""
    flags = (flag_of(f) or f.name, *f.metadata["aliases"])
    return tuple(dict.fromkeys(x.lstrip("-").replace("-", "_") for x in flags))


def default_of(f: dataclasses.Field) -> Any:
    return f.default_factory() if f.default_factory is not MISSING else f.default


# ---------------------------------------------------------------- checking a value
def check_option(f: dataclasses.Field, value: Any, label: str | None = None) -> Any:
    """``value`` as option ``f`` holds it (typed, bounded, a canonical name), or a
    one-line UserError naming ``label`` (default: the flag) and the value."""
    m = f.metadata
    label = label or label_of(f)
    if value is None:
        if m["required"]:
            known = f" ({m['choices'].describe()})" if isinstance(m["choices"], Registry) else ""
            raise UserError(f"{label} is required{known}")
        if default_of(f) is not None:
            raise UserError(f"{label} None is not {m['kind'].what}")
        return None
    try:
        v = m["kind"].from_value(value)
    except UserError as exc:
        raise UserError(f"{label} {exc}") from None
    if any(b is not None for b in m["bounds"].values()):
        for x in v if isinstance(v, tuple) else (v,):
            bounded(x, label, **m["bounds"])
    choices = m["choices"]
    if isinstance(choices, Registry):
        if v in choices or not m["path"]:
            v = choices.key(v)
    elif choices is not None and v not in choices:
        raise UserError(f"unknown {label} {v!r} (choose from {', '.join(choices)})")
    return v


# ---------------------------------------------------------------- config files
def read_toml(path: str | Path, flag: str = "--config") -> dict[str, Any]:
    """The TOML file's table; a missing, unreadable or malformed file is one line."""
    p = Path(path)
    try:
        text = p.read_text()
    except FileNotFoundError:
        raise UserError(f"{flag} {str(path)!r}: the file does not exist") from None
    except IsADirectoryError:
        raise UserError(f"{flag} {str(path)!r} is a folder, not a TOML file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"{flag} {str(path)!r} cannot be read as text ({exc})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{flag} {str(path)!r}: not valid TOML ({exc})") from None


def config_path(config_file: str | Path, value: str) -> str:
    """A path written in ``config_file``, as a path from the current directory."""
    p = Path(value)
    return value if p.is_absolute() else str(Path(config_file).parent / p)


def read_config(cls: type[Config], path: str | Path) -> dict[str, Any]:
    """The options of ``cls`` that the config file gives, by field name: checked,
    relative paths made relative to the file's folder (see the module docstring)."""
    data = read_toml(path)
    fields = {f.name: f for f in cls.options()}
    tables = {f.name for f in fields.values() if f.metadata["kind"].table}
    sections = [k for k, v in data.items() if isinstance(v, dict) and k not in tables]
    where = f"config file {path}"
    if sections:
        if cls.SECTION not in sections:
            raise UserError(
                f"{where} has the tables [{'], ['.join(sections)}] but no [{cls.SECTION}]: "
                f"give {cls.SECTION}'s options at its top level or in [{cls.SECTION}]"
            )
        outside = [k for k in data if k not in sections]
        if outside:
            raise UserError(
                f"{where}: key {outside[0]!r} is outside the tables [{'], ['.join(sections)}]"
            )
        data, where = data[cls.SECTION], f"{where} [{cls.SECTION}]"
    by_key = {k: f for f in fields.values() for k in keys_of(f)}
    out: dict[str, Any] = {}
    spelled: dict[str, str] = {}
    for key, value in data.items():
        f = by_key.get(key.replace("-", "_"))
        if f is None:
            raise UserError(f"{where}: unknown key {key!r}")
        if f.name in spelled:
            raise UserError(
                f"{where}: {spelled[f.name]!r} and {key!r} are one option; give it once"
            )
        spelled[f.name] = key
        v = check_option(f, value, f"{where}: {key}")
        if f.metadata["path"] and isinstance(v, str) and _is_path(f, v):
            sep = f.metadata["kind"].separator
            parts = [p.strip() for p in v.split(sep)] if sep else [v]
            v = (sep or "").join(config_path(path, p) if p else p for p in parts)
        out[f.name] = v
    return out


def _is_path(f: dataclasses.Field, value: str) -> bool:
    """Whether a path option's value is a path (not a name its registry knows)."""
    choices = f.metadata["choices"]
    return not (isinstance(choices, Registry) and value in choices)


# ---------------------------------------------------------------- the base class
class Config:
    """The base of a command's options (a frozen dataclass of :func:`option` fields):
    checks at construction, reading from flags and a file, and the record."""

    SECTION: ClassVar[str] = ""
    """The command's name: its table in a sectioned config file."""

    def __post_init__(self) -> None:
        for f in self.options():
            value = check_option(f, getattr(self, f.name))
            object.__setattr__(self, f.name, value)
        self.check()

    def check(self) -> None:
        """Rules between options (each option alone is checked before this is called)."""

    def validate(self) -> None:
        """What depends on the file system; called by the run, before anything is
        written (the options themselves were checked at construction)."""

    # ------------------------------------------------------------ the declaration
    @classmethod
    def options(cls) -> tuple[dataclasses.Field, ...]:
        """The declared options, in their order (of ``--help`` and of the record)."""
        return tuple(f for f in dataclasses.fields(cls) if "kind" in f.metadata)  # type: ignore[arg-type]

    # ------------------------------------------------------------ making one
    @classmethod
    def from_options(
        cls, options: Mapping[str, Any] | None = None, config_file: str | Path | None = None
    ) -> Self:
        """Defaults < ``config_file`` (TOML) < ``options`` by field name (None: not
        given). A string (or, for a pair, a list of strings) is parsed as a flag's
        value (:func:`fkmujoco.values.whole`, :func:`~fkmujoco.values.number`); a
        table option merges the file's and the given keys."""
        given = read_config(cls, config_file) if config_file is not None else {}
        fields = {f.name: f for f in cls.options()}
        for key, value in (options or {}).items():
            f = fields.get(key)
            if f is None:
                raise UserError(f"unknown {cls.SECTION or cls.__name__} option {key!r}")
            if value is None:
                continue
            kind = f.metadata["kind"]
            if isinstance(value, str) or (
                kind.nargs and isinstance(value, list) and all(isinstance(x, str) for x in value)
            ):
                try:
                    value = kind.from_text(value)
                except UserError as exc:
                    raise UserError(f"{label_of(f)}: {exc}") from None
            if kind.table and key in given:
                value = {**given[key], **value}
            given[key] = value
        return cls(**given)

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> Self:
        """The options of a parser made by :func:`add_arguments`, with its ``--config``."""
        given = {f.name: getattr(args, f.name, None) for f in cls.options() if flag_of(f)}
        return cls.from_options(given, getattr(args, "config", None))

    def replace(self, **changes: Any) -> Self:
        """A copy with ``changes``, checked as a new config is."""
        return dataclasses.replace(self, **changes)  # type: ignore[type-var]

    def as_options(self) -> dict[str, Any]:
        """Every option by name (what ``from_options`` takes back)."""
        return {f.name: getattr(self, f.name) for f in self.options()}

    # ------------------------------------------------------------ the record
    def describe(self, **resolved: Any) -> dict[str, Any]:
        """What the run's configuration file records: every recorded option in its
        declared order, grouped by ``record``; ``resolved`` gives a value the run made
        of an option (the effective beta, the plan ids) or a further entry (at the end)."""
        out: dict[str, Any] = {}
        for f in self.options():
            group = f.metadata["record"]
            if group is None:
                continue
            value = resolved.pop(f.name) if f.name in resolved else getattr(self, f.name)
            if f.metadata["omit_default"] and value == default_of(f):
                continue
            value = list(value) if isinstance(value, tuple) else value
            (out.setdefault(group, {}) if group else out)[f.name] = value
        out.update(resolved)
        return out


# ---------------------------------------------------------------- the command line
def add_arguments(parser: argparse.ArgumentParser, cls: type[Config]) -> None:
    """``--config FILE.toml`` and a flag for every option of ``cls``, with its help.

    The flags take text (parsed by :meth:`Config.from_options`, so that a bad value is
    the same one-line error from a flag and from a file) and default to None (not
    given, so that the file and the declared defaults show through)."""
    parser.add_argument(
        "--config",
        metavar="FILE.toml",
        help="options from a TOML file (flags win; relative paths in it are relative to "
        "its folder)",
    )
    for f in cls.options():
        flag = flag_of(f)
        if not flag:
            continue
        m = f.metadata
        help_ = help_of(f)
        if m["kind"].switch:
            parser.add_argument(flag, *m["aliases"], action="store_true", default=None, help=help_)
            continue
        choices = m["choices"] if isinstance(m["choices"], tuple) else None
        parser.add_argument(
            *m["aliases"], flag, dest=f.name, default=None, metavar=m["metavar"], help=help_,
            choices=choices, nargs=m["kind"].nargs,
        )  # fmt: skip


def help_of(f: dataclasses.Field) -> str:
    """The option's help line: ``{choices}``/``{names}`` filled in, the default added."""
    m = f.metadata
    text = m["help"]
    if isinstance(m["choices"], Registry):
        text = text.format(choices=m["choices"].describe(), names=", ".join(m["choices"]))
    default = default_of(f)
    if default is None or m["kind"].switch or m["kind"].table:
        return text
    shown = " ".join(map(str, default)) if isinstance(default, tuple) else default
    return f"{text} (default {shown})"
