"""``symbogie reproduce``: the paper's figures, the corrected resonances and the audit, into one directory.

Runs :func:`symbogie.app.reproduce.run` with the paper's printed parameter set (PNG figures
plus their CSV/JSON data, written all or nothing) and prints its summary table
(:func:`symbogie.app.reproduce.format_summary`).
"""

from __future__ import annotations

__all__ = ["NAME", "add_parser", "run"]

NAME = "reproduce"


def add_parser(sub, parents) -> None:
    """Add the ``reproduce`` subcommand to the argparse subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``symbogie`` subparsers.
    parents : dict
        Shared parent parsers of :mod:`symbogie.app.cli` (``'common'``).
    """
    p = sub.add_parser(
        NAME,
        parents=[parents["common"]],
        help="the paper's figures, the corrected resonances and the audit",
        description="Reproduce the paper with its printed parameter set: Fig. 2 (rail deflection at "
        "V = 60 m/s, V = 0, single wheel), Fig. 3 (undamped wheel FRFs), Fig. 4 (damped FRFs of wheels, "
        "rail and contact forces), the damping root locus and the audit of the printed resonances, as PNG "
        "plus CSV/JSON data in DIR; prints a summary table. Files appear only when all succeeded.",
    )
    p.add_argument(
        "--out",
        default="symbogie-output",
        metavar="DIR",
        help="output directory (created if missing; default: symbogie-output)",
    )


def run(args) -> str:
    """Write the paper's figures and data into ``--out`` and return the summary.

    Parameters
    ----------
    args : argparse.Namespace
        ``out``, ``progress``.

    Returns
    -------
    str
        The summary table of :func:`symbogie.app.reproduce.format_summary`.

    Raises
    ------
    ValueError
        If ``--out`` is not a writable directory (nothing is written then).
    """
    import matplotlib

    matplotlib.use("Agg")
    from .. import reproduce

    summary = reproduce.run(args.out, progress=args.progress)
    return reproduce.format_summary(summary)
