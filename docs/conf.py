"""Sphinx configuration of the symbogie documentation.

Build (warnings are errors)::

    .venv/bin/python -m sphinx -W --keep-going -b html docs docs/_build/html

The site is assembled from parts that are written in parallel, so this file is
tolerant of parts that do not exist *yet* (and only of those):

* ``notebooks/*.ipynb`` are copied into ``docs/tutorials/`` (git-ignored by
  ``docs/.gitignore``) before the sources are read, and executed by myst-nb on
  every build (``SYMBOGIE_DOCS_EXECUTE=cache|off`` overrides ``force``). With
  ``SYMBOGIE_DOCS_NOTEBOOKS=<folder>`` the copies come from that folder instead (the
  same notebooks, already executed: the test suite builds with ``off`` from the
  executions of its notebook tests).
* An API page ``docs/api/<module>.rst`` is left out while ``<module>`` has no
  source file; a module that exists but fails to import is an error.
* ``audit.md`` and ``performance.md`` (written by other parts) are picked up by
  glob entries of the index toctree; the ``optdoc`` role links to a page if it
  exists and prints plain text otherwise.
* The CLI reference is generated from ``symbogie.app.cli``'s argparse parser
  when that module exists (directive ``symbogie-cli-help``).
"""

from __future__ import annotations

import filecmp
import importlib
import importlib.util
import os
import re
import shutil
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import Directive
from sphinx.util import logging

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
logger = logging.getLogger("symbogie.docs")

# -- project -----------------------------------------------------------------
project = "symbogie"
author = "symbogie contributors"
copyright = "2026, symbogie contributors"
try:
    from symbogie import __version__ as release
except Exception:  # pragma: no cover - the package is installed in the venv
    release = "0.1.0"
version = release

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
]

# -- sources -----------------------------------------------------------------
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
root_doc = "index"
exclude_patterns = ["_build", "**.ipynb_checkpoints", "Thumbs.db", ".DS_Store"]

# Tutorials: the notebooks live in notebooks/ (outputs stripped in git); copy them
# here so that myst-nb can execute and render them. Copies are refreshed only when
# the source changed (keeps incremental builds incremental); stale copies go.
TUTORIALS = HERE / "tutorials"


def _sync_notebooks() -> list[str]:
    TUTORIALS.mkdir(exist_ok=True)
    sources = {p.name: p for p in sorted((ROOT / "notebooks").glob("*.ipynb"))}
    executed = os.environ.get("SYMBOGIE_DOCS_NOTEBOOKS")  # a folder of the same notebooks, executed
    if executed:
        sources = {name: Path(executed) / name for name in sources}
    for old in TUTORIALS.glob("*.ipynb"):
        if old.name not in sources:
            old.unlink()
    for name, src in sources.items():
        dst = TUTORIALS / name
        if not dst.exists() or not filecmp.cmp(src, dst, shallow=False):
            tmp = dst.with_suffix(".ipynb.tmp")
            shutil.copyfile(src, tmp)
            os.replace(tmp, dst)
    return list(sources)


TUTORIAL_NOTEBOOKS = _sync_notebooks()

# API pages: one per module; a page whose module has no source file yet is left out.
API_DIR = HERE / "api"


def _module_exists(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:
        return False


API_MODULES = sorted(p.stem for p in API_DIR.glob("symbogie*.rst"))
ABSENT_MODULES = [m for m in API_MODULES if not _module_exists(m)]
exclude_patterns += [f"api/{m}.rst" for m in ABSENT_MODULES]

# -- MyST / myst-nb ----------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist", "substitution"]
myst_heading_anchors = 3
myst_dmath_double_inline = True

nb_execution_mode = os.environ.get("SYMBOGIE_DOCS_EXECUTE", "force")
if nb_execution_mode != "off":  # myst-nb executes with nbclient: same #312 workaround as the notebook tests
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
    import nbclient_slices

    nbclient_slices.install()
nb_execution_timeout = 120  # per cell [s] (the slowest cell takes ~15 s); a hung kernel fails the build
nb_execution_raise_on_error = True  # a failing notebook fails the build
nb_execution_in_temp = True  # notebooks write their files in a temporary directory
nb_merge_streams = True
nb_execution_show_tb = True

# -- autodoc / numpydoc --------------------------------------------------------
autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "none"  # numpydoc's Parameters sections carry the types
autodoc_preserve_defaults = True
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# -- HTML --------------------------------------------------------------------
html_theme = "sphinx_book_theme"
html_title = "symbogie"
html_theme_options = {
    "show_toc_level": 2,
    "use_download_button": True,
    "home_page_in_toc": True,
}
html_static_path: list[str] = []
# MathJax comes from its CDN. For reading a local build offline, point this at a local copy,
# e.g. SYMBOGIE_MATHJAX_PATH="file:///usr/share/javascript/mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML"
# (Debian's libjs-mathjax).
if os.environ.get("SYMBOGIE_MATHJAX_PATH"):
    mathjax_path = os.environ["SYMBOGIE_MATHJAX_PATH"]
    myst_update_mathjax = False  # MathJax 2 does not understand MyST's MathJax 3 options
pygments_style = "sphinx"
smartquotes = False  # "--help" stays two hyphens


# -- helpers -------------------------------------------------------------------
def _doc_exists(srcdir: Path, target: str) -> bool:
    return any((srcdir / f"{target}{ext}").exists() for ext in (".md", ".rst", ".ipynb"))


def optdoc_role(name, rawtext, text, lineno, inliner, options=None, content=None):
    """``{optdoc}`title <page>``` links to ``page`` if it exists, else prints ``title``."""
    m = re.fullmatch(r"\s*(.*?)\s*<([^<>]+)>\s*", text, flags=re.DOTALL)
    title, target = (m.group(1), m.group(2)) if m else (text, text)
    env = inliner.document.settings.env
    if _doc_exists(Path(env.srcdir), target):
        from sphinx.addnodes import pending_xref

        ref = pending_xref(
            rawtext, refdomain="std", reftype="doc", reftarget=target, refexplicit=True, refdoc=env.docname
        )
        ref += nodes.inline(rawtext, title, classes=["xref", "std", "std-doc"])
        return [ref], []
    return [nodes.emphasis(rawtext, title)], []


def _find_parser():
    """The argparse parser of ``symbogie.app.cli``, or None while the module is absent."""
    if not _module_exists("symbogie.app.cli"):
        return None
    cli = importlib.import_module("symbogie.app.cli")
    for attr in ("build_parser", "make_parser", "get_parser", "create_parser", "parser"):
        obj = getattr(cli, attr, None)
        if obj is None:
            continue
        parser = obj() if callable(obj) else obj
        if hasattr(parser, "format_help"):
            return parser
    raise RuntimeError("symbogie.app.cli exists but exposes no argparse parser (build_parser())")


def _subcommands(parser):
    import argparse

    for action in parser._actions:  # argparse has no public accessor for subparsers
        if isinstance(action, argparse._SubParsersAction):
            return list(action.choices.items())
    return []


class CliHelpDirective(Directive):
    """Insert ``symbogie --help`` and each ``symbogie <command> --help``, generated at build time."""

    has_content = False

    def run(self):
        parser = _find_parser()
        if parser is None:
            para = nodes.paragraph(
                text="(The generated --help texts appear here once symbogie.app.cli exists; "
                "the summary above is written from issue 3.)"
            )
            return [para]
        old = os.environ.get("COLUMNS")
        os.environ["COLUMNS"] = "100"
        try:
            out = []
            blocks = [("symbogie", parser)] + [(f"symbogie {n}", p) for n, p in _subcommands(parser)]
            for title, p in blocks:
                out.append(nodes.rubric(text=f"{title} --help"))
                text = p.format_help()
                out.append(nodes.literal_block(text, text, language="text"))
            return out
        finally:
            if old is None:
                os.environ.pop("COLUMNS", None)
            else:
                os.environ["COLUMNS"] = old


class ModuleListDirective(Directive):
    """A bullet list of the API modules documented in this build (and those still absent)."""

    has_content = False

    def run(self):
        lst = nodes.bullet_list()
        for m in API_MODULES:
            if m in ABSENT_MODULES:
                item = nodes.list_item()
                item += nodes.paragraph(text=f"{m} (not written yet)")
                lst += item
        return [lst] if len(lst) else []


class PublicNamesDirective(Directive):
    """A list of ``symbogie.__all__``, each name linked to its defining module."""

    has_content = False

    def run(self):
        import inspect

        from docutils.statemachine import StringList
        from sphinx.util.nodes import nested_parse_with_titles

        import symbogie

        lines = []
        for name in symbogie.__all__:
            obj = getattr(symbogie, name)
            if inspect.ismodule(obj):
                ref = f":py:mod:`symbogie.{name} <{obj.__name__}>`"
            else:
                role = "class" if inspect.isclass(obj) else "func"
                ref = f":py:{role}:`symbogie.{name} <{obj.__module__}.{obj.__qualname__}>`"
            doc = inspect.getdoc(obj) or ""
            summary = doc.strip().splitlines()[0] if doc.strip() else ""
            lines.append(f"* {ref} -- {summary}" if summary else f"* {ref}")
        node = nodes.container()
        nested_parse_with_titles(self.state, StringList(lines, source="symbogie.__all__"), node)
        return node.children


def _optional_toctree_class():
    from sphinx.directives.other import TocTree

    class OptionalTocTree(TocTree):
        """A toctree whose entries are dropped while their page does not exist.

        For the pages other parts write (``audit``, ``performance``): a page that
        exists is listed like in a plain toctree, so a broken one still fails.
        """

        def run(self):
            srcdir = Path(self.env.srcdir)
            self.content = type(self.content)(
                [line for line in self.content if not line.strip() or _doc_exists(srcdir, line.strip())],
                items=[
                    item
                    for line, item in zip(self.content, self.content.items)
                    if not line.strip() or _doc_exists(srcdir, line.strip())
                ],
            )
            return super().run()

    return OptionalTocTree


_LITERAL = re.compile(r"(``.+?``|:\w+:`[^`]*`|`[^`]*`_?)")


def _escape_plain_pipes(app, what, name, obj, options, lines):
    """Escape ``|`` outside literals, roles and math blocks in docstrings.

    The package's docstrings write absolute values in plain text (``|G(0)|``),
    which reStructuredText would read as substitution references (an error).
    numpydoc docstrings use no substitutions, tables or line blocks, so every
    such pipe is literal text.
    """
    math_indent = None
    for i, line in enumerate(lines):
        indent = len(line) - len(line.lstrip())
        if math_indent is not None:
            if not line.strip() or indent > math_indent:
                continue
            math_indent = None
        if re.match(r"\s*\.\. math::", line):
            math_indent = indent
            continue
        if "|" not in line:
            continue
        parts = _LITERAL.split(line)
        lines[i] = "".join(p if k % 2 else re.sub(r"(?<!\\)\|", r"\\|", p) for k, p in enumerate(parts))


def setup(app):
    app.add_role("optdoc", optdoc_role)
    app.connect("autodoc-process-docstring", _escape_plain_pipes)
    app.add_directive("symbogie-cli-help", CliHelpDirective)
    app.add_directive("symbogie-absent-modules", ModuleListDirective)
    app.add_directive("symbogie-public-names", PublicNamesDirective)
    app.add_directive("optional-toctree", _optional_toctree_class())
    if ABSENT_MODULES:
        logger.info(
            "symbogie docs: modules not written yet, their API pages are left out: %s", ", ".join(ABSENT_MODULES)
        )
    return {"parallel_read_safe": True, "parallel_write_safe": True}
