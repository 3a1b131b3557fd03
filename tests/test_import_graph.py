"""The package's import graph, read from its source (ast, nothing imported): no circle,
every layer imports only the layers below it, the learner knows nothing of MuJoCo, and
no module takes another module's ``_private`` names.

The layers, bottom up (a module may import its own layer and those below)::

    base         constants, geometry, state, errors, registry, values, provenance, jit,
                 files
    physics      the MuJoCo scene, simulator, kicker
    skills       motion, ball handling, the defenders' targets
    game         plans, the attack, defenses, rules, the episode
    learning     the learners (no MuJoCo: it reaches base only)
    experiments  truth, learn, replay, backends, store, config

and at the edge, each importing what it adapts: ``recording`` (writes files; base
only), ``envs`` (Gymnasium), ``ssl`` (the league's protocols), ``commands`` and
``cli``. Every import counts, the ones inside functions too (a lazy import is still a
dependency), except those under ``if TYPE_CHECKING:`` (annotations only, never run).
"""

from __future__ import annotations

import ast
import functools
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "fkmujoco"
BASE = {
    "constants", "geometry", "state", "errors", "registry", "values", "provenance", "jit",
    "files",
}  # fmt: skip
CORE = ("physics", "skills", "game", "learning", "experiments")
ALLOWED = {
    "base": {"base"},
    "physics": {"base", "physics"},
    "skills": {"base", "physics", "skills"},
    "game": {"base", "physics", "skills", "game"},
    "learning": {"base", "learning"},
    "experiments": {"base", *CORE, "recording"},
    "recording": {"base", "recording"},
    "envs": {"base", *CORE, "recording", "envs"},
    "ssl": {"base", *CORE, "recording", "ssl"},
    "commands": {"base", *CORE, "recording", "envs", "ssl", "commands"},
    "cli": {"base", "commands", "cli"},
    "main": {"cli"},
}
"""Layer -> the layers its modules may import."""


def module_name(path: Path) -> str:
    parts = ["fkmujoco", *path.relative_to(PACKAGE).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def layer(module: str) -> str:
    parts = module.split(".")
    if len(parts) == 1:
        return "base"  # the package's __init__
    top = parts[1]
    if top == "__main__":
        return "main"
    return "base" if top in BASE else top


def owner(name: str) -> str | None:
    """The package module that ``name`` (a module, or module.attribute) is in."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _runtime_nodes(tree: ast.AST):
    """Every node except those under ``if TYPE_CHECKING:``."""
    stack = [tree]
    while stack:
        node = stack.pop()
        yield node
        for child in ast.iter_child_nodes(node):
            test = getattr(child, "test", None)
            if isinstance(child, ast.If) and ast.unparse(test).endswith("TYPE_CHECKING"):
                stack.extend(child.orelse)
                continue
            stack.append(child)


@functools.cache
def imports(module: str) -> list[tuple[str, str, int]]:
    """(imported module, name taken from it or "", line) of every fkmujoco import."""
    out = []
    for node in _runtime_nodes(ast.parse(MODULES[module].read_text())):
        if isinstance(node, ast.Import):
            out += [(a.name, "", node.lineno) for a in node.names if a.name.startswith("fkmujoco")]
        elif (
            isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("fkmujoco")
        ):
            assert node.level == 0, f"{module}:{node.lineno}: a relative import"
            out += [(node.module, a.name, node.lineno) for a in node.names]
    return out


@functools.cache
def graph() -> dict[str, dict[str, int]]:
    """Module -> {module it imports: first line}."""
    edges: dict[str, dict[str, int]] = {}
    for m in MODULES:
        out = edges.setdefault(m, {})
        for target, name, line in imports(m):
            # "from a.b import c": the submodule a.b.c if there is one, else a.b
            dest = owner(f"{target}.{name}" if name else target)
            if dest and dest != m:
                out.setdefault(dest, line)
    return edges


def cycles(edges: dict[str, dict[str, int]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in edges:
        if v not in index:
            visit(v)
    return found


def test_the_graph_is_read():
    edges = graph()
    assert len(MODULES) > 100
    assert "fkmujoco.physics.simulator" in edges["fkmujoco.game.episode"]
    assert "fkmujoco.registry" in edges["fkmujoco.game.defenses.registry"]


def test_there_is_no_import_circle():
    assert cycles(graph()) == []


def test_a_circle_is_found():
    assert cycles({"a": {"b": 1}, "b": {"c": 1}, "c": {"a": 1}, "d": {"a": 1}}) == [["a", "b", "c"]]


def test_layers_import_only_downward():
    wrong = [
        f"{m}:{line} imports {t} ({layer(m)} -> {layer(t)})"
        for m, out in graph().items()
        for t, line in out.items()
        if layer(t) not in ALLOWED[layer(m)]
    ]
    assert wrong == []


def external(module: str) -> set[str]:
    """The top-level packages outside fkmujoco that ``module`` imports."""
    out = set()
    for node in _runtime_nodes(ast.parse(MODULES[module].read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            out.add(node.module.split(".")[0])
    return out - {"fkmujoco"}


def test_the_learner_reaches_no_mujoco():
    """Nothing ``learning`` imports, through any chain, is MuJoCo or imports it."""
    edges = graph()
    seen, todo = set(), [m for m in MODULES if layer(m) == "learning"]
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(edges[m])
    assert {layer(m) for m in seen} <= {"base", "learning"}
    assert [m for m in sorted(seen) if external(m) & {"mujoco", "dm_control"}] == []
    assert external("fkmujoco.physics.simulator") & {"mujoco"}  # the check can fail


def test_importing_the_learner_loads_no_mujoco():
    code = (
        "import importlib, pkgutil, sys, fkmujoco.learning as L\n"
        "for m in pkgutil.iter_modules(L.__path__):\n"
        "    importlib.import_module('fkmujoco.learning.' + m.name)\n"
        "print(sorted(m for m in ('mujoco', 'dm_control') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_no_module_takes_another_modules_private_names():
    taken = {
        (m, target, name)
        for m in MODULES
        for target, name, _ in imports(m)
        if name.startswith("_") and not name.startswith("__") and owner(target) != m
    }
    assert not taken, taken


def test_the_studies_take_no_private_names_of_the_library():
    """The study code (``studies/``) uses the library as a user would: its public names."""
    taken = [
        f"{path.name}:{node.lineno} {node.module}.{a.name}"
        for path in sorted((PACKAGE.parent / "studies").glob("*.py"))
        for node in ast.walk(ast.parse(path.read_text()))
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("fkmujoco")
        for a in node.names
        if a.name.startswith("_") and not a.name.startswith("__")
    ]
    assert taken == []
