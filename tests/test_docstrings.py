"""Every public function and class of the package has a numpydoc docstring, and every citation leads to a page.

In the style of python-control's ``docstrings_test.py``: for each public item
(``symbogie.__all__`` and the public names of every public module under
``symbogie/``, found by walking the package) the docstring parses with
:mod:`numpydoc.docscrape`, every parameter of the signature is documented in
its Parameters section (for classes: Parameters or Attributes), no documented
parameter is missing from the signature, and the parameters that carry a
physical quantity state their unit in brackets (``[m/s]``, ``[Hz]``, ...).
Functions that implement an equation of the theory page cite it (paper eq, a
label of docs/, or a math block). One test per item, so a failure names the item.

Citations (CONTRIBUTING.md, "Citing the theory"): the code cites an equation of
docs/ as ``docs/theory.md, :eq:`eq-residue``` and a section as
``docs/model-file.md, :ref:`model-file-keys```; the pages cite each other with
MyST's ``{eq}`` and ``{ref}``. The labels are parsed from the docs sources
(``$$ ... $$ (label)``, ``:label:`` of a ``{math}`` block, ``(label)=`` before a
heading), and every cited label must exist, on the page the citation names.
Nothing may cite a document that does not ship (the developers' own notes).
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import json
import re
import warnings
from pathlib import Path

import pytest

numpydoc_docscrape = pytest.importorskip("numpydoc.docscrape")

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "symbogie"


def _package_modules() -> list[str]:
    """Every public module under ``symbogie/``: no path component starts with ``_`` (``_kernels``, ``__main__``)."""
    names = []
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if any(part.startswith("_") for part in parts):
            continue
        names.append(".".join(parts))
    return names


#: The modules checked: discovered from the package, so that a new module is checked the day it is written.
MODULES = _package_modules()

#: Parameter names that carry a physical quantity: the documentation must give
#: the unit in brackets. (Names ending in ``_hz`` are added by rule.)
PHYSICAL = {
    "bending_stiffness",
    "mass",
    "rail_mass",
    "stiffness",
    "damping",
    "speed",
    "wheel_mass",
    "axle_spacing",
    "static_load",
    "contact_stiffness",
    "frequency_hz",
    "omega",
    "x",
    "s",
    "fmin",
    "fmax",
    "V",
}

#: Functions that implement an equation of the theory page must cite it.
IMPLEMENTS_EQUATION = [
    "symbogie.numeric.receptance.receptance",
    "symbogie.numeric.green.track_roots",
    "symbogie.numeric.green.green",
    "symbogie.analysis.frf.frf",
    "symbogie.analysis.frf.deflection",
    "symbogie.analysis.frf.system_matrix",
    "symbogie.symbolic.derivation.fixed_frame_equations",
    "symbogie.symbolic.derivation.moving_frame_equations",
    "symbogie.symbolic.derivation.operator_matrix",
    "symbogie.symbolic.derivation.characteristic_polynomial",
    "symbogie.symbolic.derivation.rail_cofactor",
    "symbogie.symbolic.derivation.greens_function",
    "symbogie.analysis.reference.polynomials",
    "symbogie.analysis.reference.integral_green",
    "symbogie.analysis.reference.residue_green",
    "symbogie.numeric.wavenumber.matrices",
    "symbogie.numeric.wavenumber.branches",
    "symbogie.numeric.wavenumber.phase_speed_minima",
    "symbogie.numeric.precision.refine_roots",
    "symbogie.analysis.dispersion.dispersion",
    "symbogie.analysis.dispersion.critical_speeds",
    "symbogie.analysis.dispersion.speed_sweep",
    "symbogie.analysis.periodic.stationary.receptance",
    "symbogie.analysis.periodic.stationary.dispersion",
    "symbogie.analysis.periodic.moving.moving_receptance",
    "symbogie.analysis.periodic.harmonic_balance.frf",
    "symbogie.analysis.periodic.harmonic_balance.sleeper_passing",
    "symbogie.numeric.lattice.lattice_sum",
    "symbogie.numeric.lattice.stationary_receptance",
    "symbogie.numeric.lattice.floquet",
    "symbogie.numeric.moving.transfer_harmonics",
    "symbogie.symbolic.periodic.wavenumber_receptance",
    "symbogie.symbolic.periodic.lattice_sum",
]
CITATION = re.compile(r"\beqs?\b\.?\s*\(?\d|notes sec|\bsec\.\s*\d|\.\. math::|:math:|:eq:`|:ref:`")

#: Items known to be incomplete while their owners are still writing them, with
#: the reason. Each is an expected failure (strict: once fixed, the entry must go).
ALLOWLIST: dict[str, str] = {}


def _exists(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:
        return False


def _public_items(modname: str):
    """``(qualified name, object)`` of the public functions and classes of a module."""
    mod = importlib.import_module(modname)
    names = getattr(mod, "__all__", None)
    out = []
    if names is None:
        names = [n for n in vars(mod) if not n.startswith("_")]
        own = True
    else:
        own = False
    for n in names:
        obj = getattr(mod, n)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        if own and getattr(obj, "__module__", None) != modname:
            continue  # imported helpers are checked where they are defined
        kind = "class" if inspect.isclass(obj) else "function"
        if modname == "symbogie":
            out.append((f"symbogie.{n}", obj, kind))
            continue
        out.append((f"{modname}.{n}", obj, kind))
        if inspect.isclass(obj):
            for m, member in vars(obj).items():
                if m.startswith("_"):
                    continue
                if isinstance(member, property):
                    out.append((f"{modname}.{n}.{m}", member, "property"))
                elif isinstance(member, staticmethod):
                    out.append((f"{modname}.{n}.{m}", member.__func__, "function"))
                elif isinstance(member, classmethod) or inspect.isfunction(member):
                    out.append((f"{modname}.{n}.{m}", getattr(member, "__func__", member), "method"))
    return out


def _collect():
    params = []
    for modname in MODULES:
        try:
            items = _public_items(modname)
        except ModuleNotFoundError as exc:
            if exc.name and (exc.name == "symbogie" or exc.name.startswith("symbogie.")):
                raise  # a module of the package that does not import is an error, not a skip
            reason = f"{modname} needs {exc.name}, an optional dependency that is not installed"
            params.append(pytest.param(modname, None, None, id=modname, marks=pytest.mark.skip(reason=reason)))
            continue
        for qual, obj, kind in items:
            marks = []
            if qual in ALLOWLIST:
                marks.append(pytest.mark.xfail(reason=ALLOWLIST[qual], strict=True))
            params.append(pytest.param(qual, obj, kind, marks=marks, id=qual))
    return params


ITEMS = _collect()


def _parse(obj, qualname):
    doc = inspect.getdoc(obj)
    assert doc and doc.strip(), f"{qualname}: no docstring"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpydoc warns on unknown sections and malformed headers
        return numpydoc_docscrape.NumpyDocString(doc), doc


def _documented(entries):
    out = {}
    for p in entries:
        for name in p.name.split(","):
            name = name.strip().lstrip("*")
            if name:
                out[name] = (p.type + " " + " ".join(p.desc)).strip()
    return out


def _signature_params(obj, is_method):
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    names = [p.name for p in sig.parameters.values()]
    if is_method and names and names[0] in ("self", "cls"):
        names = names[1:]
    return names


def _needs_unit(name):
    return name in PHYSICAL or name.endswith("_hz")


@pytest.mark.parametrize(("qualname", "obj", "kind"), ITEMS)
def test_public_item_has_numpydoc_docstring(qualname, obj, kind):
    target = obj.fget if kind == "property" else obj
    parsed, doc = _parse(target, qualname)
    assert parsed["Summary"] and parsed["Summary"][0].strip(), f"{qualname}: no one-line summary"
    if kind == "property":
        return
    is_class = kind == "class"
    params = _signature_params(obj, kind == "method")
    if is_class:
        params = [p for p in params if p not in ("args", "kwargs")]
        documented = _documented(parsed["Parameters"]) | _documented(parsed["Attributes"])
        where = "Parameters or Attributes"
    else:
        documented = _documented(parsed["Parameters"]) | _documented(parsed["Other Parameters"])
        where = "Parameters"
    missing = [p for p in params if p not in documented]
    assert not missing, f"{qualname}: parameters {missing} not documented in its {where} section"
    if not is_class:
        extra = [p for p in _documented(parsed["Parameters"]) if p not in params]
        assert not extra, f"{qualname}: documents {extra}, which are not in its signature {params}"
    no_unit = [p for p in params if _needs_unit(p) and not re.search(r"\[[^\]]+\]", documented[p])]
    assert not no_unit, f"{qualname}: physical parameters {no_unit} have no unit in brackets"


@pytest.mark.parametrize("qualname", IMPLEMENTS_EQUATION)
def test_equation_is_cited(qualname):
    modname, name = qualname.rsplit(".", 1)
    assert _exists(modname), f"{qualname}: module {modname} does not exist (renamed? update IMPLEMENTS_EQUATION)"
    obj = getattr(importlib.import_module(modname), name)
    doc = inspect.getdoc(obj) or ""
    assert CITATION.search(doc), f"{qualname}: the docstring does not name the equation it implements"


def test_checker_catches_an_undocumented_parameter():
    """The checker itself: a function with an undocumented parameter and a unitless speed fails."""

    def bad(model, speed, extra):
        """Do something.

        Parameters
        ----------
        model : Model
            The model.
        speed : float
            The speed.
        """

    with pytest.raises(AssertionError, match=r"\['extra'\] not documented"):
        test_public_item_has_numpydoc_docstring("symbogie.fake.bad", bad, "function")

    def unitless(speed):
        """Do something.

        Parameters
        ----------
        speed : float
            The speed.
        """

    with pytest.raises(AssertionError, match=r"\['speed'\] have no unit"):
        test_public_item_has_numpydoc_docstring("symbogie.fake.unitless", unitless, "function")


def test_citation_pattern_needs_a_reference():
    assert CITATION.search("The rail cofactor (paper eq 10).")
    assert CITATION.search("Residue form, model notes sec. 5.")
    assert not CITATION.search("Compute the rail cofactor of the equations.")


def test_every_module_of_symbogie_all_is_covered():
    """Every module behind ``symbogie.__all__`` is in MODULES (so nothing public escapes the check)."""
    import symbogie

    homes = set()
    for n in symbogie.__all__:
        obj = getattr(symbogie, n)
        homes.add(obj.__name__ if inspect.ismodule(obj) else obj.__module__)
    assert homes <= set(MODULES), sorted(homes - set(MODULES))


def test_the_walk_sees_the_package():
    """The discovery finds the package's modules, and none of the private ones."""
    assert {"symbogie", "symbogie.analysis.frf", "symbogie.numeric.green", "symbogie.app.cli"} <= set(MODULES)
    assert not [m for m in MODULES if any(part.startswith("_") for part in m.split("."))]
    files = [p for p in PACKAGE.rglob("*.py") if "_kernels" not in p.parts and p.name != "__main__.py"]
    assert len(MODULES) == len(files)


# -- citations -------------------------------------------------------------------------------------

DOCS = ROOT / "docs"
#: Where citations are looked for (``docs/_build`` and the copies of the notebooks in
#: ``docs/tutorials`` are generated; ``tests/`` are for developers and not published).
CITING = ("symbogie", "docs", "examples", "notebooks", "README.md", "CONTRIBUTING.md")
SUFFIXES = {".py", ".md", ".rst", ".toml", ".ipynb", ".txt"}

#: A citation of a document that does not ship: the developers' notes (model, variants, ...).
UNSHIPPED = re.compile(
    r"\b(?:model|variants|periodic|layout)\s+notes\b|\bnotes,?\s+(?:sec(?:tions?|s)?\b\.?|§)|\bthe\s+notes'|shared/notes",
    re.IGNORECASE,
)

#: Files that still cite the developers' notes, with the count: files other parts are rewriting
#: while this check is introduced. Shrink never grow: a count may only go down (then lower it
#: here), a file may only leave. The merge of those parts empties this table.
KNOWN_UNSHIPPED: dict[str, int] = {
}

TARGET = re.compile(r"^\(([A-Za-z0-9_.:-]+)\)=\s*$")
RST_TARGET = re.compile(r"^\.\. _([A-Za-z0-9_.:-]+):\s*$")
MATH_LABEL = re.compile(r"^\s*\$\$.*\(([A-Za-z0-9_.:-]+)\)\s*$")
LABEL_OPTION = re.compile(r"^\s*:label:\s*([A-Za-z0-9_.:-]+)\s*$")
FENCE = re.compile(r"^\s*(`{3,}|~{3,}|:{3,})\s*(\S*)")
#: Directives whose body is code, not MyST (as is a fence with a language or none): no label inside.
CODE_DIRECTIVES = {"{code-block}", "{code}", "{code-cell}", "{literalinclude}"}
#: ``:eq:`x``` (reST, docstrings) and ``{eq}`x``` (MyST); ``:ref:`x``` or ``:ref:`title <x>```.
ROLE = re.compile(r"(?::(eq|ref|numref):|\{(eq|ref|numref)\})`([^`]*)`")
PAGE = re.compile(r"\bdocs/([A-Za-z0-9_/-]+)\.md\b")


def _text(path: Path) -> str:
    """The text of a source; for a notebook the sources of its cells, one after the other."""
    text = path.read_text(encoding="utf-8")
    if path.suffix == ".ipynb":
        return "\n".join("".join(c.get("source", "")) for c in json.loads(text)["cells"])
    return text


def _citing_files() -> list[Path]:
    out = []
    for name in CITING:
        base = ROOT / name
        paths = [base] if base.is_file() else sorted(base.rglob("*")) if base.is_dir() else []
        for path in paths:
            rel = path.relative_to(ROOT).parts
            generated = {"_build", "_kernels", ".ipynb_checkpoints"} & set(rel)
            if path.is_file() and path.suffix in SUFFIXES and not generated:
                if rel[:2] == ("docs", "tutorials") and path.suffix == ".ipynb":
                    continue  # copies of notebooks/
                out.append(path)
    return out


def _rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


def parse_labels(text: str, page: str) -> dict[str, dict]:
    """The labels a docs source defines: ``{label: {"kind": "math"|"target", "page": ..., "titled": bool}}``.

    Math labels: ``$$ ... $$ (label)`` and ``:label:`` of a ``{math}`` block (or of a reST
    ``.. math::``). Targets: ``(label)=`` (MyST) or ``.. _label:`` (reST); ``titled`` when a
    heading follows, which ``:ref:`label``` without an explicit title needs. Nothing inside a
    code block counts; the body of another directive (``{list-table}``, ``{note}``) is MyST.
    """
    labels: dict[str, dict] = {}
    lines = text.splitlines()
    fence = None  # (marker, info string) of the open fence
    for i, line in enumerate(lines):
        m = FENCE.match(line)
        if fence is not None and m and m.group(1)[0] == fence[0][0] and len(m.group(1)) >= len(fence[0]):
            if not m.group(2):
                fence = None  # the closing fence
                continue
        if fence is None and m:
            fence = (m.group(1), m.group(2))
            continue
        if fence is not None and fence[1] == "{math}":
            if label := LABEL_OPTION.match(line):
                labels[label.group(1)] = {"kind": "math", "page": page, "titled": False}
            continue
        if fence is not None and (not fence[1].startswith("{") or fence[1] in CODE_DIRECTIVES):
            continue
        if target := TARGET.match(line) or RST_TARGET.match(line):
            rest = (j for j in range(i + 1, len(lines)) if lines[j].strip() and not TARGET.match(lines[j]))
            following = next(rest, None)
            titled = following is not None and _is_heading(lines, following)
            labels[target.group(1)] = {"kind": "target", "page": page, "titled": titled}
        elif label := MATH_LABEL.match(line) or LABEL_OPTION.match(line):
            labels[label.group(1)] = {"kind": "math", "page": page, "titled": False}
    return labels


def _is_heading(lines: list[str], i: int) -> bool:
    """``lines[i]`` is a MyST heading (``## ...``) or a reST title (underlined)."""
    if lines[i].startswith("#"):
        return True
    under = lines[i + 1].strip() if i + 1 < len(lines) else ""
    return len(under) >= len(lines[i].strip()) > 0 and len(set(under)) == 1 and under[0] in "=-~^*#"


def _doc_sources() -> list[Path]:
    sources = [p for p in sorted(DOCS.rglob("*")) if p.suffix in (".md", ".rst") and "_build" not in p.parts]
    return sources + sorted((ROOT / "notebooks").glob("*.ipynb"))  # the tutorials are pages of the site


def _page_of(path: Path) -> str:
    """A page's name: ``theory`` for docs/theory.md, ``tutorials/01_derivation`` for a notebook."""
    if path.suffix == ".ipynb":
        return f"tutorials/{path.stem}"
    return path.relative_to(DOCS).with_suffix("").as_posix()


def _all_labels() -> dict[str, dict]:
    labels: dict[str, dict] = {}
    for path in _doc_sources():
        for label, info in parse_labels(_text(path), _page_of(path)).items():
            assert label not in labels, f"label {label!r} defined twice: {labels[label]['page']} and {_page_of(path)}"
            labels[label] = info
    return labels


LABELS = _all_labels()


def check_citations(text: str, labels: dict[str, dict], in_code: bool) -> list[str]:
    """What is wrong with the citations of ``text``: one message per problem.

    Every ``eq`` role names a math label, every ``ref`` a target (titled, unless the role gives its
    own title). In code (``in_code``: a module, a comment, a model file), a citation names its page
    first, ``docs/<page>.md, :eq:`label```, and the label must be on that page; MyST's
    ``{eq}`` does not render in a docstring.
    """
    problems = []
    for m in ROLE.finditer(text):
        role = m.group(1) or m.group(2)
        body = m.group(3)
        explicit = re.fullmatch(r"(.*\S)\s*<([^<>]+)>", body, flags=re.DOTALL)
        label = explicit.group(2) if explicit else body.strip()
        info = labels.get(label)
        where = f"{m.group(0)!r}"
        if info is None:
            problems.append(f"{where}: no label {label!r} in docs/")
            continue
        if role == "eq" and info["kind"] != "math":
            problems.append(f"{where}: {label!r} is not an equation label (``$$ ... $$ ({label})``); use :ref:")
        if role in ("ref", "numref") and info["kind"] != "target":
            problems.append(f"{where}: {label!r} labels an equation; cite it with :eq:")
        if role == "ref" and info["kind"] == "target" and not explicit and not info["titled"]:
            problems.append(f"{where}: the target {label!r} is not before a heading; give the role a title")
        if in_code:
            if m.group(2):
                problems.append(f"{where}: MyST's {{{role}}} in code; write :{role}:`{label}`")
            pages = list(PAGE.finditer(text, max(0, m.start() - 400), m.start()))
            if not pages:
                problems.append(f"{where}: name the page first, docs/{info['page']}.md, {m.group(0)}")
            elif pages[-1].group(1) != info["page"]:
                problems.append(f"{where}: the label is on docs/{info['page']}.md, not docs/{pages[-1].group(1)}.md")
    if in_code:
        for m in PAGE.finditer(text):
            if not (DOCS / f"{m.group(1)}.md").exists():
                problems.append(f"{m.group(0)!r}: no such page")
    return problems


CITING_FILES = _citing_files()


@pytest.mark.parametrize("path", CITING_FILES, ids=_rel)
def test_cited_labels_exist(path):
    """Every equation or section a file cites exists in docs/ (on the page the citation names)."""
    in_code = path.suffix not in (".md", ".rst", ".ipynb")  # a module, a comment, a model file
    problems = check_citations(_text(path), LABELS, in_code)
    assert not problems, f"{_rel(path)}:\n  " + "\n  ".join(problems)


@pytest.mark.parametrize("path", CITING_FILES, ids=_rel)
def test_no_citation_of_unshipped_documents(path):
    """Nothing cites the developers' notes: users do not have them (cite a docs/ page or label)."""
    found = [m.group(0) for m in UNSHIPPED.finditer(_text(path))]
    known = KNOWN_UNSHIPPED.get(_rel(path), 0)
    assert len(found) <= known, f"{_rel(path)} cites documents that do not ship: {found}; cite docs/ instead"
    assert len(found) == known, f"{_rel(path)}: {len(found)} left, lower KNOWN_UNSHIPPED[{_rel(path)!r}] to it"


def test_known_unshipped_files_exist():
    """The allowance names real files (a renamed file must not keep an allowance no one checks)."""
    missing = [f for f in KNOWN_UNSHIPPED if not (ROOT / f).exists()]
    assert not missing, missing


def test_the_label_parser_reads_every_form():
    """The parser on made-up pages: each label form, targets with and without a heading, code blocks ignored."""
    page = (
        "(sec-a)=\n## A\n\n$$\nx = 1\n$$ (eq-a)\n\n$$ y = 2 $$ (eq-b)\n\n```{math}\n:label: eq-c\nz = 3\n```\n\n"
        "(eq-d)=\n$$\nw = 4\n$$\n\n```python\n(not-a-label)=\n$$ (not-either)\n```\n"
    )
    labels = parse_labels(page, "made-up")
    assert labels == {
        "sec-a": {"kind": "target", "page": "made-up", "titled": True},
        "eq-a": {"kind": "math", "page": "made-up", "titled": False},
        "eq-b": {"kind": "math", "page": "made-up", "titled": False},
        "eq-c": {"kind": "math", "page": "made-up", "titled": False},
        "eq-d": {"kind": "target", "page": "made-up", "titled": False},
    }


def test_the_citation_checker_catches_what_it_looks_for():
    """Unknown labels, a role of the wrong kind, a wrong or missing page, MyST roles in code, an untitled target."""
    labels = {
        "eq-residue": {"kind": "math", "page": "theory", "titled": False},
        "theory-residue": {"kind": "target", "page": "theory", "titled": True},
        "eq-plain": {"kind": "target", "page": "theory", "titled": False},
    }
    good = "Residue form (docs/theory.md, :eq:`eq-residue`; the section: :ref:`theory-residue`)."
    assert check_citations(good, labels, in_code=True) == []
    assert check_citations("see {eq}`eq-residue` and {ref}`theory-residue`", labels, in_code=False) == []
    assert check_citations("docs/theory.md, :ref:`that one <eq-plain>`", labels, in_code=True) == []
    cases = {
        "docs/theory.md, :eq:`eq-nowhere`": "no label 'eq-nowhere'",
        "docs/theory.md, :eq:`theory-residue`": "not an equation label",
        "docs/theory.md, :ref:`eq-residue`": "labels an equation",
        "docs/theory.md, :ref:`eq-plain`": "not before a heading",
        "docs/speed.md, :eq:`eq-residue`": "is on docs/theory.md, not docs/speed.md",
        "Residue form (:eq:`eq-residue`).": "name the page first",
        "docs/theory.md, {eq}`eq-residue`": "MyST's {eq} in code",
        "docs/no-such-page.md, :eq:`eq-residue`": "'docs/no-such-page.md': no such page",
    }
    for text, message in cases.items():
        problems = check_citations(text, labels, in_code=True)
        assert any(message in p for p in problems), (text, problems)


def test_unshipped_pattern():
    cited = ("Residue form, model notes sec. 5.", "(variants notes\n    sec. 3)", "notes sec. 6", "the notes' values")
    for text in cited:
        assert UNSHIPPED.search(text), text
    for text in ("The numerical notes of a computation", "docs/theory.md, :eq:`eq-residue`", "with notes"):
        assert not UNSHIPPED.search(text), text


def test_the_docs_define_the_labels_the_code_relies_on():
    """The labels are found at all (a parser that finds none would let every check pass)."""
    assert {"eq-residue", "eq-bogie", "eq-timoshenko", "theory-parameters", "model-file-keys"} <= set(LABELS)
    assert LABELS["eq-residue"]["page"] == "theory" and LABELS["eq-residue"]["kind"] == "math"
    assert LABELS["theory-residue"]["titled"]
