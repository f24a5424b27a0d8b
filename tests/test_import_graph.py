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
  (c) the mechanism package layout (issue 23): every mechanism under ``lagrangian_zoo/mechanisms/``
      is a package with ``__init__.py`` (``__all__ = ["SPEC"]``, it builds ``SPEC``), ``model.py``,
      ``paper.py`` and ``scenarios.py``; one test ID per mechanism.
  (d) no module of a mechanism package imports its own package's ``__init__`` (``from . import
      SPEC``) or the registry ``lagrangian_zoo.mechanisms``: ``__init__`` imports its siblings to
      build SPEC, and the registry imports every package, so either edge is a circle through SPEC.
  (e) no mechanism imports another mechanism: what two mechanisms share belongs in the core.
  An edge goes to the module an import names: ``from pkg import sub`` to ``pkg.sub``, ``from mod
  import name`` to ``mod``. The parent package's ``__init__``, which Python runs before any of its
  submodules, is not an edge of ``from . import sub``; the package's own imports are its edges.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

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


# ---- the mechanism package layout (issue 23) ----------------------------------------------------------

MECH_DIR = ROOT / "mechanisms"
REQUIRED = ("__init__.py", "model.py", "paper.py", "scenarios.py")


def _mechanism_entries() -> list[str]:
    """Every mechanism in lagrangian_zoo/mechanisms/: a package folder or (not yet converted) a module."""
    folders = {p.name for p in MECH_DIR.iterdir() if p.is_dir() and not p.name.startswith(("_", "."))}
    modules = {p.stem for p in MECH_DIR.glob("*.py") if not p.name.startswith("_")}
    return sorted(folders | modules)


def _mechanism_of(module: str) -> str | None:
    """The mechanism a module belongs to (``lagrangian_zoo.mechanisms.twip.model`` -> ``twip``)."""
    if not module.startswith(MECH + "."):
        return None
    return module[len(MECH) + 1:].split(".")[0]


def sibling_imports_of_init(graph: dict[str, set[str]]) -> list[str]:
    """Edges from a module of a mechanism to its own package (``__init__``) or to the registry."""
    bad = []
    for m, targets in graph.items():
        mech = _mechanism_of(m)
        if mech is None:
            continue
        package = f"{MECH}.{mech}"
        forbidden = {MECH} | ({package} if m != package else set())
        bad += [f"{m} -> {t}" for t in sorted(targets & forbidden)]
    return bad


def cross_mechanism_imports(graph: dict[str, set[str]]) -> list[str]:
    """Edges from a module of one mechanism to a module of another."""
    return [f"{m} -> {t}" for m, targets in graph.items() for t in sorted(targets)
            if _mechanism_of(m) and _mechanism_of(t) and _mechanism_of(m) != _mechanism_of(t)]


@pytest.mark.parametrize("name", _mechanism_entries())
def test_mechanism_is_a_package_with_the_standard_files(name):
    """Fails for a mechanism still a single module (the other mechanisms until their package
    branches are merged)."""
    folder = MECH_DIR / name
    assert folder.is_dir(), f"{name}: lagrangian_zoo/mechanisms/{name}.py is a module, not a package {name}/"
    missing = [f for f in REQUIRED if not (folder / f).is_file()]
    assert not missing, f"{name}: the package lacks {', '.join(missing)}"
    tree = ast.parse((folder / "__init__.py").read_text())
    assigned = {t.id for node in tree.body if isinstance(node, ast.Assign) for t in node.targets
                if isinstance(t, ast.Name)}
    assert "SPEC" in assigned, f"{name}/__init__.py does not build SPEC"
    exported = [ast.literal_eval(node.value) for node in tree.body if isinstance(node, ast.Assign)
                and any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets)]
    assert exported == [["SPEC"]], f"{name}/__init__.py: __all__ must be ['SPEC'], not {exported}"
    extra = sorted(assigned - {"SPEC", "__all__"})
    assert not extra, f"{name}/__init__.py defines {extra}: only SPEC belongs there (the rest in its siblings)"


def test_no_mechanism_module_imports_its_package_init_or_the_registry():
    _, full = import_graphs()
    bad = sibling_imports_of_init(full)
    assert not bad, "circles through SPEC:\n" + "\n".join(bad)


def test_no_mechanism_imports_another():
    _, full = import_graphs()
    bad = cross_mechanism_imports(full)
    assert not bad, "mechanisms importing each other:\n" + "\n".join(bad)


def test_layout_rules_see_violations():
    """The two edge rules on the real graph plus one planted edge each: a rule that cannot fail
    would pass vacuously (the real graph is clean)."""
    _, full = import_graphs()
    packages = sorted(m for m in full if _mechanism_of(m) and m.count(".") == 2 and
                      any(o.startswith(m + ".") for o in full))
    assert packages, "no mechanism package found: the walk or the layout changed"
    pkg = packages[0]
    sibling = next(o for o in sorted(full) if o.startswith(pkg + "."))
    planted = {k: set(v) for k, v in full.items()}
    planted[sibling] |= {pkg}
    assert sibling_imports_of_init(planted) == [f"{sibling} -> {pkg}"]
    planted = {k: set(v) for k, v in full.items()}
    other = next(m for m in sorted(full) if _mechanism_of(m) and _mechanism_of(m) != _mechanism_of(pkg))
    planted[sibling] |= {other}
    assert cross_mechanism_imports(planted) == [f"{sibling} -> {other}"]
