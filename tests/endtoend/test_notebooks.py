"""Every notebook under notebooks/ executes without an error output (nbclient, kernel python3).

The kernel is the interpreter running the tests (jupyter_client's native
``python3`` kernel), so it sees the same editable install of symbogie. Kernel
caches go to a private directory. Notebooks are committed without outputs;
that is checked too.

Every figure a notebook draws is checked in the same execution, as tests/endtoend/test_figures.py checks
the figures of ``reproduce`` (every text inside the figure, no legend over plotted points):
a first cell installs the check in the kernel (tests/endtoend/notebook_figures.py), which runs after
every cell on the figures that cell created; a last cell reports the problems. Both cells are
removed from the executed notebook before its outputs are read. Each notebook runs once per test
run: the documentation build renders the same execution (tests/endtoend/notebook_run.py).

The notebooks are course material: each opens with its learning objectives,
prerequisites and an estimated time and ends with two to four exercises that
say what to hand in. Their worked solutions, ``notebooks/solutions/NN_name_solutions.ipynb``
(one per notebook), compute the answers with symbogie and check them with
``assert``: executing them here makes them tests, so an answer that stops
being true fails the suite.
"""

import json
import re
import sys
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed (extra 'notebooks')")
nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed (extra 'notebooks')")
pytest.importorskip("ipykernel", reason="ipykernel is not installed (extra 'notebooks')")

NOTEBOOKS = sorted((Path(__file__).resolve().parents[2] / "notebooks").glob("*.ipynb"))
SOLUTIONS = sorted((Path(__file__).resolve().parents[2] / "notebooks" / "solutions").glob("*.ipynb"))
EXPECTED = {"01_derivation", "02_paper", "03_resonances_merge", "04_model_variants", "05_speed", "06_timedomain",
            "07_vehicle", "08_sleepers"}


def test_all_notebooks_present():
    assert {p.stem for p in NOTEBOOKS} == EXPECTED


def test_every_notebook_has_its_solutions():
    assert {p.stem for p in SOLUTIONS} == {f"{stem}_solutions" for stem in EXPECTED}


@pytest.mark.parametrize("path", NOTEBOOKS + SOLUTIONS, ids=[p.stem for p in NOTEBOOKS + SOLUTIONS])
def test_notebook_is_stripped(path):
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{path.name}: outputs committed (run tools/strip_notebooks.py)"
            assert cell.execution_count is None, f"{path.name}: execution counts committed"


#: An exercise in the last cell of a notebook: "**1. Title.**", its text, then "*Hand in:* ...".
EXERCISE = re.compile(r"^\*\*(\d)\. (.+?)\*\*$(.*?)^\*Hand in:\* \S", re.MULTILINE | re.DOTALL)


def _exercises(nb) -> list[str]:
    last = [c for c in nb.cells if c.cell_type == "markdown"][-1].source
    assert last.startswith("## Exercises\n"), "the last markdown cell is not the exercises"
    found = EXERCISE.findall(last)
    assert [int(k) for k, _, _ in found] == list(range(1, len(found) + 1)), "exercises not numbered 1, 2, ..."
    assert last.count("*Hand in:*") == len(found), "an exercise without its hand-in, or a stray one"
    return [title for _, title, _ in found]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_is_course_material(path):
    """Objectives, prerequisites and time in the first cell; two to four exercises at the end."""
    nb = nbformat.read(path, as_version=4)
    first = nb.cells[0]
    assert first.cell_type == "markdown" and first.source.startswith("# "), f"{path.name}: no title first"
    for part in ("**Learning objectives.**", "**Prerequisites.**", "**Estimated time.**"):
        assert part in first.source, f"{path.name}: the first cell has no {part}"
    assert re.search(r"\*\*Estimated time\.\*\* \d+ min", first.source), f"{path.name}: no time in minutes"
    assert 2 <= len(_exercises(nb)) <= 4, f"{path.name}: not two to four exercises"


@pytest.mark.parametrize("path", SOLUTIONS, ids=[p.stem for p in SOLUTIONS])
def test_solutions_answer_every_exercise_with_a_check(path):
    """One section '## k. Title' per exercise, in order, and each checks its answer with an assert."""
    exercises = _exercises(nbformat.read(path.parent.parent / path.name.replace("_solutions", ""), as_version=4))
    nb = nbformat.read(path, as_version=4)
    sections = {}  # exercise number -> the code of its section
    current = None
    for cell in nb.cells:
        m = re.match(r"## (\d)\. ", cell.source) if cell.cell_type == "markdown" else None
        if m:
            current = int(m.group(1))
            sections[current] = ""
        elif cell.cell_type == "code" and current is not None:
            sections[current] += cell.source + "\n"
    assert list(sections) == list(range(1, len(exercises) + 1)), f"{path.name}: sections {list(sections)}"
    for k, code in sections.items():
        assert re.search(r"^\s*assert ", code, re.MULTILINE), f"{path.name}: exercise {k} is not checked"


sys.path.insert(0, str(Path(__file__).resolve().parent))
import notebook_figures  # noqa: E402  (the figure check run in the kernel; its MARK is read here)
import notebook_run  # noqa: E402  (one execution per notebook and run, shared with the docs build)


def _errors(nb) -> list[str]:
    out = []
    for i, cell in enumerate(nb.cells):
        for o in cell.get("outputs", []):
            if o.get("output_type") == "error":
                out.append(f"cell {i}: {o.get('ename')}: {o.get('evalue')}")
            elif o.get("output_type") == "stream" and o.get("name") == "stderr":
                text = o.get("text", "")
                if "Traceback" in text or "Error" in text:
                    out.append(f"cell {i} stderr: {text[:500]}")
    return out


def figure_problems(nb) -> list[str]:
    """The figure problems the kernel reported (:data:`notebook_run.REPORT`'s line), each naming its cell of ``nb``."""
    found = None
    for o in nb.metadata.get("figure_report", []):
        for line in o.get("text", "").splitlines():
            if line.startswith(notebook_figures.MARK):
                found = json.loads(line[len(notebook_figures.MARK):])
    if found is None:
        return ["the figure check did not report (its first or last cell failed)"]
    cell_of = {c.get("execution_count"): i for i, c in enumerate(nb.cells) if c.cell_type == "code"}
    return [
        f"cell {cell_of.get(p['execution_count'], '?')}: figure {p['title']!r}: texts outside the figure "
        f"{p['texts_outside']}, legends over data {p['legends_over_data']}"
        for p in found
    ]


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_executes(path, tmp_path, _private_cache, _executed_notebooks):
    nb = notebook_run.shared(path, _private_cache, _executed_notebooks)
    errors = _errors(nb)
    assert not errors, "\n".join(errors)
    # figures are shown with the notebook's default backend (none forced): some cell displays a PNG
    kinds = {k for cell in nb.cells for o in cell.get("outputs", []) for k in o.get("data", {})}
    assert "image/png" in kinds, f"{path.name}: no figure was displayed"
    problems = figure_problems(nb)
    assert not problems, f"{path.name}: " + "\n".join(problems)


@pytest.mark.slow
@pytest.mark.parametrize("path", SOLUTIONS, ids=[p.stem for p in SOLUTIONS])
def test_solutions_execute_and_their_checks_hold(path, _private_cache):
    """A failed assert of a worked solution is an error output of its cell."""
    nb = notebook_run.execute(path, _private_cache)
    errors = _errors(nb)
    assert not errors, "\n".join(errors)
    problems = figure_problems(nb)
    assert not problems, f"{path.name}: " + "\n".join(problems)


@pytest.mark.slow
def test_the_figure_check_in_the_kernel_finds_a_cut_label_and_a_covering_legend(tmp_path, _private_cache):
    """The check can fail: one cell draws a figure with no room for its labels and a legend over its points."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell("import matplotlib.pyplot as plt\nimport numpy as np"),
        nbformat.v4.new_code_cell(
            "fig = plt.figure(figsize=(4, 3))\nax = fig.add_axes((0.0, 0.0, 1.0, 1.0))\n"
            "ax.plot(np.linspace(0, 1, 50), np.linspace(0, 1, 50), 'o', label='points')\n"
            "ax.set_ylabel('a y label with units [m]')\nax.legend(loc='center')\nplt.show()"
        ),
        nbformat.v4.new_code_cell("fig, ax = plt.subplots(layout='constrained')\nax.plot([0, 1], [0, 1])\n"
                                  "ax.set_xlabel('x [m]')\nplt.show()"),
    ]
    path = tmp_path / "bad_figure.ipynb"
    nbformat.write(nb, path)
    problems = figure_problems(notebook_run.execute(path, _private_cache))
    assert len(problems) == 1 and problems[0].startswith("cell 1: "), problems  # the second figure is clean
    assert "a y label with units [m]" in problems[0] and "legends over data []" not in problems[0]
