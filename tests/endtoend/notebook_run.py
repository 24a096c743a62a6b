"""Execute a notebook once per test run and share the result between the tests that read it.

Each notebook of ``notebooks/`` is read twice by the suite: by its own test in
tests/endtoend/test_notebooks.py and by the documentation build in tests/endtoend/test_docs.py,
which renders the executed notebooks. :func:`shared` executes a notebook the first time either
asks for it and stores the executed notebook for the rest of the run, so it runs once, not twice.
Under pytest-xdist the workers of one run share a folder (the ``_executed_notebooks`` fixture of
tests/conftest.py, in the run's temporary tree) and a lock per notebook: the second asker waits for the first
execution instead of starting another. Nothing is kept between runs.

The execution itself (:func:`execute`): a fresh ``python3`` kernel (the interpreter running the
tests, so the same editable install) started in the notebook's own folder, errors recorded as
outputs rather than raised, and the figure check of tests/endtoend/notebook_figures.py run after
every cell (its report kept in ``nb.metadata["figure_report"]``).
"""

from __future__ import annotations

import fcntl
import os
import sys
from contextlib import contextmanager
from pathlib import Path

import nbclient
import nbformat

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "tools"))
import nbclient_slices  # noqa: E402  (jupyter/nbclient#312 workaround, shared with docs/conf.py)

nbclient_slices.install()

TIMEOUT = 300  # [s] per cell
#: The first cell run in the kernel: the figure check of every cell (tests/endtoend/notebook_figures.py).
INSTALL = (f"import sys\nsys.path.insert(0, {str(HERE)!r})\nimport notebook_figures\n"
           "notebook_figures.install(get_ipython())")
#: The last cell: the problems found, one JSON line.
REPORT = "import json\nprint(notebook_figures.MARK + json.dumps(notebook_figures.PROBLEMS))"


def execute(path: Path, cache: Path):
    """The notebook executed in a fresh kernel, from its own folder (errors recorded, not raised).

    With the figure check of every cell (:data:`INSTALL`, :data:`REPORT`): the two cells are
    taken out again, the report's output kept in ``nb.metadata["figure_report"]``.
    """
    nb = nbformat.read(path, as_version=4)
    nb.cells.insert(0, nbformat.v4.new_code_cell(INSTALL))
    nb.cells.append(nbformat.v4.new_code_cell(REPORT))
    env_backup = os.environ.get("MPLBACKEND")
    os.environ.pop("MPLBACKEND", None)  # the notebook's own (inline) backend
    try:
        client = nbclient.NotebookClient(
            nb,
            timeout=TIMEOUT,
            kernel_name="python3",
            resources={"metadata": {"path": str(path.parent)}},
            allow_errors=True,
        )
        client.execute(env={**os.environ, "SYMBOGIE_CACHE_DIR": str(cache)})
    finally:
        if env_backup is not None:
            os.environ["MPLBACKEND"] = env_backup
    install, report = nb.cells.pop(0), nb.cells.pop()
    nb.metadata["figure_report"] = list(report.get("outputs", [])) + [
        o for o in install.get("outputs", []) if o.get("output_type") == "error"
    ]
    return nb


@contextmanager
def _locked(path: Path, folder: Path, blocking: bool):
    """The notebook's lock, or None at once when another worker holds it and ``blocking`` is False."""
    with open(folder / f"{path.stem}.lock", "w") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
        except BlockingIOError:
            yield None
            return
        try:
            yield handle
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def shared(path: Path, cache: Path, folder: Path, blocking: bool = True):
    """The notebook executed once in this test run (see the module docstring), kept in ``folder``
    (the ``_executed_notebooks`` fixture).

    Returns None only when ``blocking`` is False and another worker is executing it right now.
    """
    done = folder / path.name
    with _locked(path, folder, blocking) as lock:
        if lock is None:
            return None
        if not done.exists():
            nb = execute(path, cache)
            tmp = done.with_suffix(".tmp")
            nbformat.write(nb, tmp)
            os.replace(tmp, done)
    return nbformat.read(done, as_version=4)
