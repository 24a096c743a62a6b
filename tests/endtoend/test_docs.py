"""The documentation site builds with warnings as errors, and its references point at real code.

``test_sphinx_build`` runs ``sphinx-build -W --keep-going -b html docs <tmp>``
in a subprocess on the notebooks of ``notebooks/`` as the notebook tests executed them
(each runs once per test run, tests/endtoend/notebook_run.py) and then
checks that the pages that must be there are there. The fast tests check that
every object the hand-written pages name (``{func}`symbogie...```) exists, so
a reader of the theory page can find each equation in the code.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
ROLE = re.compile(r"\{(func|class|meth|attr|mod|obj|data)\}`(?:[^`<]*<)?~?(symbogie[\w.]*)>?`")


def _exists(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        return False


def _resolve(target: str):
    """Import the longest module prefix of ``target`` and walk the rest as attributes."""
    parts = target.split(".")
    for i in range(len(parts), 0, -1):
        mod = ".".join(parts[:i])
        if _exists(mod):
            obj = importlib.import_module(mod)
            for attr in parts[i:]:
                obj = getattr(obj, attr)  # AttributeError: the page names something that is not there
            return obj
    raise ModuleNotFoundError(target)


def _references():
    refs = []
    for page in sorted(DOCS.glob("*.md")) + sorted(DOCS.glob("*/*.md")):
        if page.name in ("audit.md", "performance.md"):  # written by other parts, not checked here
            continue
        for m in ROLE.finditer(page.read_text(encoding="utf-8")):
            refs.append(pytest.param(m.group(2), id=f"{page.relative_to(DOCS)}:{m.group(2)}"))
    return refs


OPTIONAL_MODULES = {
    "symbogie.analysis.resonance",
    "symbogie.analysis.audit",
    "symbogie.model.io",
    "symbogie.app.cli",
    "symbogie.app.widgets",
    "symbogie.app.plotting",
    "symbogie.app.reproduce",
}


@pytest.mark.parametrize("target", _references())
def test_named_code_exists(target):
    home = next((m for m in OPTIONAL_MODULES if target == m or target.startswith(m + ".")), None)
    if home is not None and not _exists(home):
        pytest.skip(f"{home} not written yet")
    assert _resolve(target) is not None


def test_api_pages_cover_every_public_module():
    """Each public module in the package has an API page (modules absent at build time are left out)."""
    pages = {p.stem for p in (DOCS / "api").glob("symbogie*.rst")}
    modules = {"symbogie"}
    for path in (ROOT / "symbogie").rglob("*.py"):
        rel = path.relative_to(ROOT).with_suffix("")
        if any(part.startswith("_") for part in rel.parts[1:]):
            continue  # private modules and __init__ files
        modules.add(".".join(rel.parts))
    modules.discard("symbogie.symbolic")  # a package whose __init__ only re-exports derivation
    assert modules <= pages, f"API pages missing for {sorted(modules - pages)}"


def _collect_executed(folder: Path, cache: Path, shared: Path) -> Path:
    """Every notebook executed once in this run (shared with its own test), written to ``folder``.

    Those another worker is executing right now are taken last, so that both workers execute.
    """
    import notebook_run

    folder.mkdir()
    later = []
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        nb = notebook_run.shared(path, cache, shared, blocking=False)
        if nb is None:
            later.append(path)
        else:
            _write(nb, folder / path.name)
    for path in later:
        _write(notebook_run.shared(path, cache, shared), folder / path.name)
    return folder


def _write(nb, path: Path) -> None:
    """The executed notebook as the site shows it; an error output fails the build, as myst-nb's would."""
    import nbformat

    errors = [f"cell {i}: {o.get('ename')}: {o.get('evalue')}" for i, c in enumerate(nb.cells)
              for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors, f"{path.name}: " + "; ".join(errors)
    nb.metadata.pop("figure_report", None)
    nbformat.write(nb, path)


@pytest.mark.slow
def test_sphinx_build(tmp_path, _private_cache, _executed_notebooks):
    pytest.importorskip("sphinx")
    pytest.importorskip("myst_nb")
    pytest.importorskip("numpydoc")
    pytest.importorskip("nbclient")
    out = tmp_path / "html"
    env = dict(
        os.environ,
        SYMBOGIE_CACHE_DIR=str(tmp_path / "kernel-cache"),
        SYMBOGIE_DOCS_EXECUTE="off",
        SYMBOGIE_DOCS_NOTEBOOKS=str(_collect_executed(tmp_path / "executed", _private_cache, _executed_notebooks)),
        MPLBACKEND="Agg",
        PYTHONHASHSEED="0",
    )
    cmd = [
        sys.executable,
        "-m",
        "sphinx",
        "-W",
        "--keep-going",
        "-q",
        "-b",
        "html",
        "-d",
        str(tmp_path / "doctrees"),
        str(DOCS),
        str(out),
    ]
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"sphinx-build failed:\n{proc.stderr[-6000:]}\n{proc.stdout[-2000:]}"

    for page in (
        "index",
        "theory",
        "conventions",
        "slips",
        "glossary",
        "model-file",
        "cli",
        "validation",
        "api/index",
        "api/symbogie",
        "tutorials/index",
    ):
        assert (out / f"{page}.html").is_file(), page
    for optional in ("audit", "performance"):
        assert (out / f"{optional}.html").is_file() == (DOCS / f"{optional}.md").is_file(), optional
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        html = out / "tutorials" / f"{nb.stem}.html"
        assert html.is_file(), f"tutorial {nb.stem} not rendered"
        assert "cell_output" in html.read_text(encoding="utf-8"), f"tutorial {nb.stem} rendered without outputs"
    for rst in (DOCS / "api").glob("symbogie*.rst"):
        if _exists(rst.stem):
            text = (out / "api" / f"{rst.stem}.html").read_text(encoding="utf-8")
            assert f'id="{rst.stem}' in text or f"module-{rst.stem}" in text, rst.stem
    theory = (out / "theory.html").read_text(encoding="utf-8")
    link = 'href="api/symbogie.numeric.green.html#symbogie.numeric.green.green"'
    assert link in theory  # equations link to their code
    if _exists("symbogie.app.cli"):
        assert "symbogie reproduce --help" in (out / "cli.html").read_text(encoding="utf-8")
