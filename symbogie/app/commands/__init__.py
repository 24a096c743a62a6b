"""Subcommands of the ``symbogie`` command line that live in their own modules.

Each module here defines::

    NAME = "simulate"                      # the subcommand's name
    def add_parser(sub, parents): ...      # add it to the argparse subparsers ``sub``;
                                           # ``parents`` holds the shared parent parsers
                                           # 'common' (--progress), 'fmt' (--json/--csv), 'out' (--output)
    def run(args) -> str: ...              # the text for stdout (or --output); bad input raises ValueError

:func:`symbogie.app.cli.build_parser` adds every module listed by :func:`modules`,
so a new subcommand is a new file, with no edit to ``cli.py``.
"""

from __future__ import annotations

import importlib
import pkgutil

__all__ = ["modules"]


def modules() -> list:
    """The subcommand modules of this package, sorted by name.

    Returns
    -------
    list of module
        Each with ``NAME``, ``add_parser(sub, parents)`` and ``run(args)``.
    """
    out = []
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
        if not info.name.startswith("_"):
            out.append(importlib.import_module(f"{__name__}.{info.name}"))
    return out
