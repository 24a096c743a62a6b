"""Architecture: each floor imports only downward, no import circle, no SymPy on the numeric path, lint-clean.

The floors are listed in :data:`FLOORS` (docs: the layout of the README). The packages apart
(:data:`APART`: ``symbogie.timedomain``, ``symbogie.sweep``) are imported by nobody but the
application floor ``symbogie.app``, whose subcommands ``simulate`` and ``sweep`` are their
command-line entry points; it imports them with plain import statements (inside the function
that needs them, so that ``symbogie --help`` stays light), never through ``importlib``, so
that these tests see every edge.
"""

import ast
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "symbogie"


def _top_level_imports(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in tree.body:  # module level only: lazy imports inside functions are allowed
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = "." * node.level + (node.module or "")
            yield base


@pytest.mark.parametrize(
    "path", sorted(p for p in PKG.rglob("*.py") if "symbolic" not in p.relative_to(PKG).parts), ids=str
)
def test_numeric_modules_do_not_import_sympy_or_the_symbolic_package(path):
    for name in _top_level_imports(path):
        assert not name.startswith("sympy"), f"{path.name} imports {name}"
        assert "symbolic" not in name, f"{path.name} imports {name} at module level"


def test_ruff_is_clean():
    ruff = shutil.which("ruff") or str(Path(sys.executable).with_name("ruff"))
    if not Path(ruff).exists():
        pytest.skip("ruff is not installed (it is in the dev extra)")
    out = subprocess.run([ruff, "check", "symbogie", "tests", "benchmarks"], cwd=PKG.parent, capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stdout + out.stderr


#: The floors of the package (docs: the layout); a module imports only from its own floor or below.
FLOORS = {"config": 0, "results": 0, "model": 1, "symbolic": 2, "numeric": 3, "analysis": 4, "": 5, "app": 6}
#: Packages apart from the floors, and the floor each may import up to. Only the application floor
#: imports them (the rule stated in the module docstring).
APART = {"timedomain": 1, "sweep": 5}


def _floor_of(module: str):
    parts = module.split(".")
    top = parts[1] if len(parts) > 1 else ""
    if top in APART:
        return top, None
    if top.startswith("_"):  # private top-level modules sit with the package's face
        top = ""
    return top, FLOORS.get(top, FLOORS[""])


def _imports_of(path: Path):
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = list(rel.parts)
    package = parts[:-1] if parts[-1] != "__init__" else parts[:-1]
    if parts[-1] == "__init__":
        parts = parts[:-1]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    top_level = {id(n) for n in tree.body}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package[: len(package) - node.level + 1]
            target = ".".join(base + ([node.module] if node.module else []))
            names = [target + "." + a.name for a in node.names] if not node.module else [target]
            for name in names:
                yield ".".join(parts), name, id(node) in top_level
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("symbogie"):
            yield ".".join(parts), node.module, id(node) in top_level
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("symbogie"):
                    yield ".".join(parts), a.name, id(node) in top_level


@pytest.mark.parametrize("path", sorted(PKG.rglob("*.py")), ids=lambda p: str(p.relative_to(PKG)))
def test_each_floor_imports_only_downward(path):
    for module, target, _ in _imports_of(path):
        if not target.startswith("symbogie"):
            continue
        src_top, src_floor = _floor_of(module)
        dst_top, dst_floor = _floor_of(target)
        if src_top == dst_top:
            continue
        if src_floor is None:  # a package apart: up to its ceiling
            assert dst_floor is not None and dst_floor <= APART[src_top], f"{module} imports {target}"
            continue
        if dst_floor is None:  # the packages apart are imported by nobody but the application floor
            assert src_floor == FLOORS["app"], f"{module} imports {target}: only symbogie.app may"
            continue
        assert dst_floor <= src_floor, f"{module} (floor {src_floor}) imports {target} (floor {dst_floor})"


#: Import edges (importer, imported) that still close a circle, each with why it is still there. The
#: circle test leaves them out, so it fails for any new circle. Shrink it; never grow it.
CIRCLE_ALLOWED: dict = {
}


def _module_of(path: Path) -> str:
    """``symbogie/app/cli.py`` -> ``'symbogie.app.cli'``; a package's ``__init__.py`` -> the package."""
    parts = list(path.relative_to(PKG.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _import_graph() -> dict:
    """``module -> set of modules it imports``: every import of the package's own modules, inside functions too."""
    edges = {}
    for path in PKG.rglob("*.py"):
        for module, target, _ in _imports_of(path):
            if target.startswith("symbogie"):
                edges.setdefault(module, set()).add(target)
    modules = set(edges) | {_module_of(path) for path in PKG.rglob("*.py")}

    def resolve(t):  # 'symbogie.model.presets' may be a name inside a package __init__
        while t and t not in modules and "." in t:
            t = t.rsplit(".", 1)[0]
        return t if t in modules else None

    graph = {m: set() for m in modules}
    for m, targets in edges.items():
        for t in map(resolve, targets):
            if t is None or t == m or m.startswith(t + ".") or t.startswith(m + "."):
                continue  # a package and its own modules
            graph[m].add(t)
    return graph


def _circles(graph: dict) -> list:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _a_circle_through(graph: dict, component: list) -> list:
    """One circle inside ``component``, as a path ``[m0, m1, ..., m0]``."""
    inside = set(component)
    path, seen, m = [component[0]], {component[0]}, component[0]
    while True:
        m = min(t for t in graph[m] if t in inside)
        if m in seen:
            return path[path.index(m):] + [m]
        path.append(m)
        seen.add(m)


def test_the_circle_finder_finds_circles():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set(), "e": {"d"}}
    assert _circles(graph) == [["a", "b", "c"]]
    assert _a_circle_through(graph, ["a", "b", "c"]) == ["a", "b", "c", "a"]
    assert _circles({"a": {"b"}, "b": set()}) == []


def test_no_module_imports_itself_in_a_circle():
    """The imports between the package's modules, inside functions too, form no circle (but the listed edges)."""
    graph = _import_graph()
    assert {"symbogie.app.cli", "symbogie.numeric.green", "symbogie.app.widgets.live"} <= set(graph)
    full = _circles(graph)
    for a, b in CIRCLE_ALLOWED:
        graph.get(a, set()).discard(b)
    found = _circles(graph)
    assert not found, "import circles (give what two modules share a module below both):\n" + "\n".join(
        "  " + " -> ".join(_a_circle_through(graph, c)) for c in found
    )
    fixed = [e for e in CIRCLE_ALLOWED if not any(set(e) <= set(c) for c in full)]
    if fixed:  # a fixed entry is good news: say so, the list should shrink
        warnings.warn(f"no longer a circle, remove from CIRCLE_ALLOWED: {fixed}", stacklevel=1)


def test_the_subcommands_never_import_the_command_line_module():
    """``cli`` finds the subcommands through ``importlib`` (a new file is a new subcommand), an edge the circle
    test cannot see: so a subcommand importing ``cli`` back would close an unseen circle."""
    for path in sorted((PKG / "app" / "commands").glob("*.py")):
        for module, target, _ in _imports_of(path):
            assert not (target == "symbogie.app.cli" or target.startswith("symbogie.app.cli.")), (
                f"{module} imports {target}: import symbogie.app.args / symbogie.app.output instead"
            )


@pytest.mark.parametrize("path", sorted(PKG.rglob("*.py")), ids=lambda p: str(p.relative_to(PKG)))
def test_no_module_of_the_package_is_imported_by_a_literal_name_through_importlib(path):
    """``importlib.import_module("symbogie.x")`` hides an edge from the tests above: write the import statement.

    Names computed at run time (subcommand discovery, generated kernels) are what importlib is for.
    """
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr == "import_module"
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and str(node.args[0].value).startswith(("symbogie", "."))  # the package's own, or relative
        ):
            raise AssertionError(f"{path.relative_to(PKG)}:{node.lineno} imports {node.args[0].value!r} by name")
