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
