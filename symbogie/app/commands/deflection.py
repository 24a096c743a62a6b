"""``symbogie deflection MODEL``: the rail's deflection under the static wheel loads.

The dead-load deflection ``w(x)`` [m], positive downward, at positions ``x`` [m] relative to
the leading wheel (:func:`symbogie.analysis.frf.deflection`), at the model's speed or
``--speed``; a table, ``--csv`` or ``--json``, computed and written in chunks.
"""

from __future__ import annotations

from ..args import MODEL_HELP, SPEED_HELP, list_chunks, model_from_args, parse_positions, rows_per_chunk
from ..output import Streamed, stepped, table_chunks, write_csv_chunks, write_json_chunks

__all__ = ["NAME", "add_parser", "run"]

NAME = "deflection"


def add_parser(sub, parents) -> None:
    """Add the ``deflection`` subcommand to the argparse subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``symbogie`` subparsers.
    parents : dict
        Shared parent parsers of :mod:`symbogie.app.cli` (``'common'``, ``'fmt'``, ``'out'``).
    """
    p = sub.add_parser(
        NAME,
        parents=[parents["common"], parents["fmt"], parents["out"]],
        help="rail deflection under the static wheel loads",
        description="Dead-load rail deflection w(x) [m], positive downward, at positions x [m] relative to "
        "the leading wheel (positive ahead), at the model's speed (or --speed).",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument(
        "--x",
        metavar="X,X,...",
        help="positions [m] relative to the leading wheel (default: 161 points from 8 m behind "
        "the last wheel to 8 m ahead)",
    )
    p.add_argument("--speed", metavar="V", help=SPEED_HELP + "; 0 = static")


def _positions(args, model):
    """``--x``, or 161 points [m] from 8 m behind the last wheel to 8 m ahead of the first."""
    import numpy as np

    if args.x is not None:
        return parse_positions(args.x)
    rear = -model.vehicle.offsets[-1]
    return np.linspace(rear - 8.0, 8.0, 161)


def run(args) -> Streamed:
    """The rail deflection at the requested positions, written chunk by chunk.

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``x``, ``speed``, ``json``, ``csv``, ``progress``.

    Returns
    -------
    Streamed
        Writes the table, the CSV or the JSON of ``x`` [m] and ``w`` [m].

    Raises
    ------
    ValueError
        For a bad model or flag, or a position beyond the valid range.
    """
    import numpy as np

    from ...analysis.frf import deflection

    model = model_from_args(args)
    x = _positions(args, model)
    deflection(model, x[:1])  # the model's own checks, up front
    rows = rows_per_chunk(model.vehicle.n_wheels)

    def results():
        blocks = list_chunks(x, rows)
        for xs in stepped(blocks, -(-x.size // rows), args.progress, "deflection, chunk"):
            yield xs, deflection(model, xs)

    def write(fh):
        if args.json:
            chunks = ({"x_m": xs.tolist(), "deflection_m": w.tolist()} for xs, w in results())
            write_json_chunks(fh, {"speed_m_per_s": model.speed}, chunks, ("x_m", "deflection_m"))
        elif args.csv:
            write_csv_chunks(fh, ["x_m", "deflection_m"], (np.column_stack([xs, w]) for xs, w in results()))
        else:
            for text in table_chunks(["x [m]", "w [m]"], (list(zip(xs, w)) for xs, w in results())):
                fh.write(text)

    return Streamed(write)
