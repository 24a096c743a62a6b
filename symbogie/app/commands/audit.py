"""``symbogie audit``: which single printed parameter gives the paper's printed resonances?

Runs :func:`symbogie.analysis.audit.audit` (the true resonances of the printed set and every
single-parameter change that gives the printed ones) and prints its summary
(:func:`symbogie.app.reproduce.format_audit`) or, with ``--json``, exactly its JSON.
"""

from __future__ import annotations

from ..output import Progress

__all__ = ["NAME", "add_parser", "run"]

NAME = "audit"


def add_parser(sub, parents) -> None:
    """Add the ``audit`` subcommand to the argparse subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``symbogie`` subparsers.
    parents : dict
        Shared parent parsers of :mod:`symbogie.app.cli` (``'common'``, ``'out'``).
    """
    p = sub.add_parser(
        NAME,
        parents=[parents["common"], parents["out"]],
        help="which single printed parameter gives the paper's printed resonances?",
        description="The paper's printed parameters do not give its printed resonances 43.1/44.2/44.9 Hz. "
        "Lists the true resonances [Hz] of the printed set and every single-parameter change that gives "
        "the printed ones within 0.2 Hz, and whether it also gives one merged damped peak.",
    )
    p.add_argument("--json", action="store_true", help="exactly the JSON of symbogie.analysis.audit.audit()")


def run(args) -> str:
    """The audit's summary (or its JSON).

    Parameters
    ----------
    args : argparse.Namespace
        ``json``, ``progress``.

    Returns
    -------
    str
        The summary text, or ``json.dumps(audit(), indent=1)``.
    """
    import json

    from ...analysis.audit import audit

    with Progress(1, args.progress) as bar:
        bar.step("auditing the printed resonances")
        result = audit()
    if args.json:
        return json.dumps(result, indent=1)
    from ..reproduce import format_audit

    return format_audit(result)
