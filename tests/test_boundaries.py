"""Architecture: the numeric package does not import SymPy; the code is lint-clean."""

import ast
import shutil
import subprocess
import sys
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
FLOORS = {"config": 0, "model": 1, "symbolic": 2, "numeric": 3, "analysis": 4, "": 5, "app": 6}
#: Packages apart from the floors, and the floor each may import up to.
APART = {"timedomain": 1, "sweep": 5}
#: Upward imports allowed inside a function: result objects draw themselves through the plotting module.
LAZY_UP = {"symbogie.app.plotting"}


def _floor_of(module: str):
    parts = module.split(".")
    top = parts[1] if len(parts) > 1 else ""
    if top in APART:
        return top, None
    if top.startswith("_"):  # symbogie._compat and the like sit with the package's face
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
    for module, target, top_level in _imports_of(path):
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
        if not top_level and any(target == m or target.startswith(m + ".") for m in LAZY_UP):
            continue
        assert dst_floor <= src_floor, f"{module} (floor {src_floor}) imports {target} (floor {dst_floor})"


def test_no_module_imports_itself_in_a_circle():
    """Module-level imports between the package's modules form no cycle."""
    graph = {}
    for path in PKG.rglob("*.py"):
        for module, target, top_level in _imports_of(path):
            if top_level and target.startswith("symbogie"):
                graph.setdefault(module, set()).add(target)
    modules = set(graph)

    def resolve(t):  # 'symbogie.model.presets' may be a name inside a package __init__
        while t and t not in modules and "." in t:
            t = t.rsplit(".", 1)[0]
        return t if t in modules else None

    state = {}

    def visit(m, stack):
        state[m] = 1
        for t in graph.get(m, ()):
            t = resolve(t)
            if t is None or t == m or m.startswith(t + ".") or t.startswith(m + "."):
                continue  # a package and its own modules
            if state.get(t) == 1:
                raise AssertionError("import circle: " + " -> ".join(stack + [t]))
            if t not in state:
                visit(t, stack + [t])
        state[m] = 2

    for m in sorted(modules):
        if m not in state:
            visit(m, [m])
