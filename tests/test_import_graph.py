"""Import-graph rules of the package, checked by an AST walk over lagrangian_zoo/.

Rules:
  (a) the generic core (every module outside ``lagrangian_zoo.mechanisms``) never imports a
      mechanism module ``lagrangian_zoo.mechanisms.<name>``, neither at module level nor inside a
      function. The registry ``lagrangian_zoo.mechanisms`` (its ``__init__.py``) is not core: it
      may import its mechanisms, and core modules may import the registry, which names none.
  (b) no circle, in two graphs: the module-level imports (anything outside a ``def``;
      ``if TYPE_CHECKING:`` blocks are skipped, they never run), whose circles would break at import
      time, and the full graph, which adds the imports inside functions and the PEP 562 lazy
      re-exports (``lazy_exports(__name__, {"name": ".submodule"})``): deferred imports do not fail,
      but a circle there still means two modules that need each other (the three circles issue 23
      names all ran through function-level imports). The three named circles are also checked by
      name, so that the failure says which came back.
  An edge goes to the module an import names: ``from pkg import sub`` to ``pkg.sub``, ``from mod
  import name`` to ``mod``. The parent package's ``__init__``, which Python runs before any of its
  submodules, is not an edge of ``from . import sub``; the package's own imports are its edges.
"""

from __future__ import annotations

import ast
from pathlib import Path

PKG = "lagrangian_zoo"
ROOT = Path(__file__).resolve().parents[1] / PKG


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in ROOT.rglob("*.py")}


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING"
    )


def _resolve(name: str, mods: dict[str, Path]) -> str | None:
    """The longest existing package module that ``name`` names (``a.b.func`` -> ``a.b``)."""
    while name:
        if name in mods:
            return name
        name = name.rpartition(".")[0]
    return None


def _targets(node: ast.AST, here: str, is_pkg: bool, mods: dict[str, Path]) -> set[str]:
    """Package modules imported by one Import/ImportFrom node of module ``here``."""
    names: list[str] = []
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    elif isinstance(node, ast.ImportFrom):
        if node.level:
            base = here.split(".") if is_pkg else here.split(".")[:-1]
            base = base[: len(base) - (node.level - 1)]
            mod = ".".join(base + ([node.module] if node.module else []))
        else:
            mod = node.module or ""
        # ``from pkg import sub`` imports the submodule; ``from mod import name`` the module itself
        names = [f"{mod}.{a.name}" if f"{mod}.{a.name}" in mods else mod for a in node.names]
    found = {_resolve(n, mods) for n in names if n.split(".")[0] == PKG}
    return {f for f in found if f and f != here}


def _walk(tree: ast.AST, in_function: bool, out: list[tuple[ast.AST, bool]]) -> None:
    for child in ast.iter_child_nodes(tree):
        if isinstance(child, ast.If) and _is_type_checking(child):
            continue
        if isinstance(child, (ast.Import, ast.ImportFrom)):
            out.append((child, in_function))
        inner = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
        _walk(child, inner, out)


def _lazy_targets(tree: ast.AST, here: str, mods: dict[str, Path]) -> set[str]:
    """Submodules named in the ``{"name": ".submodule"}`` dicts of a package using ``lazy_exports``."""
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict) and node.values and all(
            isinstance(v, ast.Constant) and isinstance(v.value, str) and v.value.startswith(".")
            for v in node.values
        ):
            found |= {_resolve(here + v.value, mods) for v in node.values}
    return {f for f in found if f and f != here}


def import_graphs() -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    """(module-level graph, full graph including imports inside functions)."""
    mods = _modules()
    top: dict[str, set[str]] = {m: set() for m in mods}
    full: dict[str, set[str]] = {m: set() for m in mods}
    for mod, path in mods.items():
        nodes: list[tuple[ast.AST, bool]] = []
        tree = ast.parse(path.read_text(), str(path))
        _walk(tree, False, nodes)
        if path.name == "__init__.py" and "lazy_exports" in path.read_text():
            full[mod] |= _lazy_targets(tree, mod, mods)
        for node, in_function in nodes:
            t = _targets(node, mod, path.name == "__init__.py", mods)
            full[mod] |= t
            if not in_function:
                top[mod] |= t
    return top, full


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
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
                out.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return out


MECH = f"{PKG}.mechanisms"

# The circles issue 23 names: modules that must not all sit in one strongly connected component.
NAMED_CIRCLES = [
    {f"{PKG}.mechanism", f"{PKG}.mjcf", f"{PKG}.run"},
    {f"{PKG}.simulate", f"{PKG}.kernel"},
    {f"{PKG}.kernel", f"{PKG}.batch"},
    {f"{PKG}.crosscheck", f"{PKG}.crosscheck.errata", f"{PKG}.model_card"},
]


def test_walk_sees_known_edges():
    """The walker resolves relative (``from .errors``, ``from ..mechanisms``), function-level and
    lazy imports: a blind walk would pass the rules below vacuously."""
    top, full = import_graphs()
    assert f"{PKG}.errors" in top[f"{PKG}.mechanism"]                       # from .errors import ...
    assert MECH in top[f"{PKG}.mechanism"]                                 # from .mechanisms import ...
    assert f"{PKG}.crosscheck.check" in full[f"{PKG}.crosscheck"]           # lazy re-export
    assert f"{PKG}.crosscheck.check" not in top[f"{PKG}.crosscheck"]
    assert not any(t.startswith(MECH + ".") for t in full[MECH])           # registry: by name only
    assert sum(map(len, full.values())) > sum(map(len, top.values()))      # function-level imports seen


def test_core_never_imports_a_mechanism_module():
    _, full = import_graphs()
    bad = sorted(
        f"{m} -> {t}"
        for m, ts in full.items()
        if not (m == MECH or m.startswith(MECH + "."))
        for t in ts
        if t.startswith(MECH + ".")
    )
    assert not bad, "core imports mechanism modules:\n" + "\n".join(bad)


def test_module_level_import_graph_is_acyclic():
    top, _ = import_graphs()
    assert cycles(top) == []


def test_full_import_graph_is_acyclic():
    """With function-level and lazy imports counted too."""
    _, full = import_graphs()
    assert cycles(full) == []


def test_named_circles_are_gone_in_both_graphs():
    for graph in import_graphs():
        closed = [sorted(c) for c in NAMED_CIRCLES if any(c <= set(comp) for comp in cycles(graph))]
        assert not closed, f"circles still closed: {closed}"
