"""The figure check of tests/endtoend/test_figures.py, run inside a notebook's kernel on every figure a cell draws.

tests/endtoend/test_notebooks.py executes each notebook with a first cell (removed again from the
result) that calls :func:`install` on the kernel's IPython shell, and a last cell that prints
:data:`PROBLEMS` as one JSON line after :data:`MARK`. :func:`install` records every matplotlib
``Figure`` created while a cell runs (pyplot's, a bare ``Figure()``, an animation's), and after
the cell (IPython's ``post_run_cell`` event, whether or not the inline backend has closed the
figure) checks each as tests/endtoend/test_figures.py checks the figures of ``reproduce``: every text
inside the figure, no legend over plotted points. The figures are checked in the state the cell
left them (an animation in its last frame), in the same execution as the notebook test, so the
check costs one extra drawing per figure.

The checks are the functions of tests/endtoend/test_figures.py itself (one definition), loaded without
its module-level ``matplotlib.use("Agg")``, which would take the notebook's inline backend away.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

#: The line the last cell prints before the JSON of :data:`PROBLEMS`.
MARK = "NOTEBOOK-FIGURE-PROBLEMS:"
#: ``{"execution_count", "title", "texts_outside", "legends_over_data"}`` of every figure that fails a check.
PROBLEMS: list = []
_NEW: list = []  # figures created since the last check (strong references: a closed figure is checked too)


def _checks():
    """``(text_overflows, legend_problems)`` of tests/endtoend/test_figures.py, its ``matplotlib.use`` call skipped."""
    import matplotlib

    use = matplotlib.use
    matplotlib.use = lambda *args, **kwargs: None
    try:
        path = Path(__file__).with_name("test_figures.py")
        spec = importlib.util.spec_from_file_location("notebook_figure_checks", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    finally:
        matplotlib.use = use
    return module.text_overflows, module.legend_problems


def _title(fig) -> str:
    """The first axes title or label of ``fig``, or its suptitle: what names it in a report."""
    sup = getattr(fig, "_suptitle", None)
    if sup is not None and sup.get_text():
        return sup.get_text()
    for ax in fig.axes:
        for text in (ax.get_title(), ax.get_ylabel(), ax.get_xlabel()):
            if text:
                return text
    return "(untitled figure)"


def install(shell) -> None:
    """Record the figures each cell creates and check them after the cell (``shell`` the kernel's IPython).

    Parameters
    ----------
    shell : IPython.core.interactiveshell.InteractiveShell
        ``get_ipython()`` in the kernel.
    """
    from matplotlib.figure import Figure

    text_overflows, legend_problems = _checks()
    init = Figure.__init__

    def record(self, *args, **kwargs):
        init(self, *args, **kwargs)
        _NEW.append(self)

    Figure.__init__ = record

    def check(result) -> None:
        while _NEW:
            fig = _NEW.pop(0)
            try:
                texts, legends = text_overflows(fig), legend_problems(fig)
            except Exception as exc:  # noqa: BLE001 - a figure that cannot be drawn is a problem too
                texts, legends = [f"the check could not draw it: {exc!r}"], []
            if texts or legends:
                PROBLEMS.append({"execution_count": result.execution_count, "title": _title(fig),
                                 "texts_outside": [str(t) for t in texts],
                                 "legends_over_data": [str(g) for g in legends]})

    shell.events.register("post_run_cell", check)
