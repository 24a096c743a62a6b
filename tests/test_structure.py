"""The package's structure over its AST (issue 14).

- No private name crosses a module border: no ``from .module import _name`` and no
  ``module._name`` for a symbogie module imported by another one. What two modules share is
  public in its home module (private *modules*, such as ``symbogie.numeric._kernels``, may be
  imported: their privacy is the package's).
- No function in ``symbogie/`` longer than :data:`MAX_LINES` lines (the generated kernels in
  ``symbogie/numeric/_kernels/`` excepted).
- No module of ``symbogie/`` longer than :data:`MAX_MODULE_LINES` lines (generated modules
  excepted: those under ``_kernels/`` and any whose docstring says it is generated), and each
  module's docstring opens with one line that says its one job: one sentence, at most
  :data:`MAX_SUMMARY_CHARS` characters, not continued on the next line.

Known offenders are listed below with the reason, so that the test passes today and fails for a
new one; an entry that no longer offends gives a warning (remove it: the list only shrinks).
"""

from __future__ import annotations

import ast
import re
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PKG = ROOT / "symbogie"
MAX_LINES = 100
GENERATED = ("symbogie/numeric/_kernels/",)

#: (module, imported or accessed private name) -> why it is still there. Shrink it; never grow it.
PRIVATE_ALLOWED = {
}

#: "module.function" -> why it is still longer than MAX_LINES. Shrink it; never grow it.
LONG_ALLOWED = {
}

MAX_MODULE_LINES = 800
MAX_SUMMARY_CHARS = 120
#: "symbogie/path.py" -> why the module is still longer than MAX_MODULE_LINES. Shrink it; never grow it.
LONG_MODULES_ALLOWED = {
}
#: Abbreviations whose full stop does not end a sentence of a summary line.
ABBREVIATIONS = ("e.g.", "i.e.", "et al.", "Fig.", "Figs.", "eq.", "Eq.", "sec.", "vs.", "cf.", "approx.")


def _modules():
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(ROOT).as_posix()
        if any(rel.startswith(g) for g in GENERATED):
            continue
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        yield ".".join(parts), path, is_pkg


def _resolve(module: str, is_pkg: bool, level: int, name: str | None) -> str:
    """Absolute name of ``from <level dots><name> import ...`` inside ``module``."""
    if level == 0:
        return name or ""
    base = module.split(".")
    if not is_pkg:
        base = base[:-1]
    base = base[: len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def _is_module(dotted: str) -> bool:
    rel = Path(*dotted.split("."))
    return (ROOT / rel).with_suffix(".py").exists() or (ROOT / rel / "__init__.py").exists()


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _private_uses(module: str, path: Path, is_pkg: bool):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    aliases: dict[str, str] = {}  # local name -> symbogie module it is bound to
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            src = _resolve(module, is_pkg, node.level, node.module)
            if not src.startswith("symbogie"):
                continue
            for a in node.names:
                full = f"{src}.{a.name}"
                if _is_module(full):
                    aliases[a.asname or a.name] = full
                elif _private(a.name) and src != module:
                    found.add(full)
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("symbogie") and a.asname:
                    aliases[a.asname] = a.name
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and _private(node.attr):
            target = aliases.get(node.value.id)
            if target and target != module and not _is_module(f"{target}.{node.attr}"):
                found.add(f"{target}.{node.attr}")
    return found


def _long_functions(module: str, path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = {}

    def visit(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                name = f"{prefix}.{child.name}"
                if not isinstance(child, ast.ClassDef):
                    n = child.end_lineno - child.lineno + 1
                    if n > MAX_LINES:
                        out[name] = n
                visit(child, name)

    visit(tree, module)
    return out


MODULES = list(_modules())


def test_the_walk_sees_the_package():
    names = {m for m, _, _ in MODULES}
    assert {"symbogie.app.cli", "symbogie.analysis.resonance", "symbogie.numeric.green"} <= names
    assert not any(m.startswith("symbogie.numeric._kernels.") for m in names)


def test_the_checks_catch_what_they_look_for(tmp_path, monkeypatch):
    """The detectors on a made-up module: a private import, a private attribute, a long function."""
    src = "from .green import _horner\nfrom . import roots as rt\n\ndef f():\n    return rt._aberth\n"
    src += "def g():\n" + "    x = 1\n" * MAX_LINES + "    return x\n"
    path = tmp_path / "fake.py"
    path.write_text(src)
    uses = _private_uses("symbogie.numeric.fake", path, False)
    assert uses == {"symbogie.numeric.green._horner", "symbogie.numeric.roots._aberth"}
    assert _long_functions("symbogie.numeric.fake", path) == {"symbogie.numeric.fake.g": MAX_LINES + 2}


def test_no_private_name_crosses_a_module_border():
    offenders = set()
    for module, path, is_pkg in MODULES:
        offenders |= {(module, name) for name in _private_uses(module, path, is_pkg)}
    new = sorted(offenders - set(PRIVATE_ALLOWED))
    assert not new, "private names imported from another module (make them public in their home module):\n" + "\n".join(
        f"  {m}: {n}" for m, n in new
    )
    fixed = sorted(set(PRIVATE_ALLOWED) - offenders)
    if fixed:  # a fixed entry is good news: say so, the list should shrink
        warnings.warn("fixed, remove from PRIVATE_ALLOWED: " + ", ".join(f"{m}: {n}" for m, n in fixed), stacklevel=1)


def test_no_function_longer_than_the_limit():
    long = {}
    for module, path, _ in MODULES:
        long.update(_long_functions(module, path))
    new = {k: v for k, v in long.items() if k not in LONG_ALLOWED}
    assert not new, f"functions over {MAX_LINES} lines (split along their seams): {new}"
    fixed = sorted(set(LONG_ALLOWED) - set(long))
    if fixed:
        warnings.warn("now short enough, remove from LONG_ALLOWED: " + ", ".join(fixed), stacklevel=1)


@pytest.mark.parametrize("module", ["symbogie.app.cli", "symbogie.app.reproduce", "symbogie.app.output"])
def test_app_floor_functions_stay_under_eighty_lines(module):
    path = next(p for m, p, _ in MODULES if m == module)
    tree = ast.parse(path.read_text(encoding="utf-8"))
    sizes = {
        n.name: n.end_lineno - n.lineno + 1
        for n in ast.walk(tree)
        if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))
    }
    assert max(sizes.values()) <= 80, {k: v for k, v in sizes.items() if v > 80}


def test_one_peak_test_in_the_package():
    """Local maxima are found in one place (``numeric.peaks.local_maxima``); a second copy fails here."""
    import re

    pattern = re.compile(r"\[1:-1\]\s*[<>]=?\s*\w+\[(:-2|2:)\]")
    copies = [
        f"{path.relative_to(ROOT)}:{i}"
        for _, path, _ in _modules()
        if path.name != "peaks.py"
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if pattern.search(line)
    ]
    assert not copies, f"a local-maximum test outside symbogie/numeric/peaks.py: {copies}"


# ------------------------------------------------------------------ modules: size and one job each
def _all_modules():
    """Every module of the package with its source, the generated ones marked."""
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(ROOT).as_posix()
        text = path.read_text(encoding="utf-8")
        doc = ast.get_docstring(ast.parse(text)) or ""
        generated = "/_kernels/" in rel or ("generated" in doc.lower() and "do not edit" in doc.lower())
        yield rel, text, generated


def _summary_problems(doc: str | None) -> list:
    """What is wrong with a module docstring's first line as the statement of the module's one job."""
    if not doc or not doc.strip():
        return ["no module docstring"]
    lines = doc.strip("\n").splitlines()
    first = lines[0].strip()
    problems = []
    if not first:
        return ["the docstring's first line is empty"]
    if len(first) > MAX_SUMMARY_CHARS:
        problems.append(f"first line of {len(first)} characters (at most {MAX_SUMMARY_CHARS})")
    if len(lines) > 1 and lines[1].strip():
        problems.append("the first sentence goes on past the first line (end it there, then a blank line)")
    if not first.endswith((".", "?")):
        problems.append("the first line is not a sentence ending with a full stop")
    inner = first[:-1]
    for abbreviation in ABBREVIATIONS:
        inner = inner.replace(abbreviation, "")
    if re.search(r"[.!?]\s+[A-Z(`]", inner):
        problems.append("more than one sentence on the first line")
    return problems


def test_the_module_checks_catch_what_they_look_for():
    """The summary-line detector on made-up docstrings: a good one, then one of each fault."""
    assert _summary_problems("Finding the kernel of a support chain, generating it when needed.\n\nMore.") == []
    assert _summary_problems("The paper audit: which printed parameter gives the resonances?") == []
    assert _summary_problems("Closed forms (Jenkins et al. 1974), e.g. P2 at a dipped joint.") == []
    assert _summary_problems(None) == ["no module docstring"]
    assert _summary_problems("x" * MAX_SUMMARY_CHARS + ".")[0].startswith("first line of 121 characters")
    assert _summary_problems("Roots of many polynomials\nand their certificate.") == [
        "the first sentence goes on past the first line (end it there, then a blank line)",
        "the first line is not a sentence ending with a full stop",
    ]
    assert _summary_problems("Roots. And the receptance.") == ["more than one sentence on the first line"]


def test_no_module_longer_than_the_limit():
    """Generated modules (the kernels) aside, no module of the package is over MAX_MODULE_LINES lines."""
    long = {rel: len(text.splitlines()) for rel, text, generated in _all_modules() if not generated}
    long = {rel: n for rel, n in long.items() if n > MAX_MODULE_LINES}
    new = {k: v for k, v in long.items() if k not in LONG_MODULES_ALLOWED}
    assert not new, f"modules over {MAX_MODULE_LINES} lines (split them along their seams): {new}"
    fixed = sorted(set(LONG_MODULES_ALLOWED) - set(long))
    if fixed:
        warnings.warn("now short enough, remove from LONG_MODULES_ALLOWED: " + ", ".join(fixed), stacklevel=1)


def test_each_module_says_its_one_job_in_its_first_line():
    """Every module's docstring opens with one sentence of at most MAX_SUMMARY_CHARS characters, on one line."""
    problems = {
        rel: found
        for rel, text, generated in _all_modules()
        if not generated and (found := _summary_problems(ast.get_docstring(ast.parse(text))))
    }
    assert not problems, "module docstrings whose first line does not state the module's one job:\n" + "\n".join(
        f"  {rel}: {'; '.join(found)}" for rel, found in sorted(problems.items())
    )
