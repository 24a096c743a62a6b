"""The subcommands of the ``symbogie`` command line, one module each.

Each module here defines::

    NAME = "simulate"                      # the subcommand's name
    def add_parser(sub, parents): ...      # add it to the argparse subparsers ``sub``;
                                           # ``parents`` holds the shared parent parsers
                                           # 'common' (--progress), 'fmt' (--json/--csv), 'out' (--output)
    def run(args) -> str: ...              # the text for stdout (or --output), or a
                                           # symbogie.app.output.Streamed; bad input raises ValueError

:func:`symbogie.app.cli.build_parser` adds every module listed by :func:`modules`, so a new
subcommand is a new file, with no edit to ``cli.py``. A subcommand reads its flags with
:mod:`symbogie.app.args` and writes with :mod:`symbogie.app.output`; it never imports
:mod:`symbogie.app.cli` (tests/test_boundaries.py checks it), which imports it.
"""

from __future__ import annotations

import importlib
import pkgutil

__all__ = ["ORDER", "modules"]

#: Module names in the order of ``symbogie --help``: the paper's workflow, then the studies. A module
#: not listed here (a new subcommand) follows them, by name.
ORDER = (
    "reproduce",
    "frf",
    "deflection",
    "resonances",
    "receptance",
    "derive",
    "audit",
    "critical",
    "sleepers",
    "simulate",
    "sweep",
    "sweep_speed",
)


def modules() -> list:
    """The subcommand modules of this package, in the order of :data:`ORDER`, then by name.

    Returns
    -------
    list of module
        Each with ``NAME``, ``add_parser(sub, parents)`` and ``run(args)``.
    """
    names = [info.name for info in pkgutil.iter_modules(__path__) if not info.name.startswith("_")]
    rank = {name: i for i, name in enumerate(ORDER)}
    names.sort(key=lambda n: (rank.get(n, len(ORDER)), n))
    return [importlib.import_module(f"{__name__}.{name}") for name in names]
