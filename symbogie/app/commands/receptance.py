"""``symbogie receptance MODEL``: the moving-frame rail receptance G(x) of the model's track.

The rail receptance ``G`` [m/N] at receivers ``x`` [m] for a unit harmonic load moving with
the frame at speed ``V`` [m/s] (:func:`symbogie.numeric.receptance.receptance`); a table of
magnitude and phase, or the real and imaginary parts with ``--csv`` / ``--json``, computed and
written in chunks.
"""

from __future__ import annotations

from ..args import (
    MODEL_HELP,
    SPEED_HELP,
    list_chunks,
    model_from_args,
    nonnegative,
    parse_floats,
    parse_positions,
    rows_per_chunk,
)
from ..output import Streamed, jsonable, stepped, table_chunks, write_csv_chunks, write_json_chunks

__all__ = ["NAME", "add_parser", "run"]

NAME = "receptance"


def add_parser(sub, parents) -> None:
    """Add the ``receptance`` subcommand to the argparse subparsers ``sub``.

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
        help="moving-frame rail receptance G(x) of the track",
        description="Rail receptance G [m/N] at receivers x [m] (positive ahead) for a unit harmonic load "
        "exp(i w t) at x = 0 moving with the frame at speed V [m/s]; V = 0 gives the stationary receptance.",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--freq", default="100", metavar="F,F,...", help="frequencies [Hz], 0..1e4 (default 100)")
    p.add_argument("--x", default="0", metavar="X,X,...", help="receiver positions [m] (default 0)")
    p.add_argument("--speed", metavar="V", help=SPEED_HELP)


def run(args) -> Streamed:
    """The receptance at every frequency and receiver, written chunk by chunk.

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``freq``, ``x``, ``speed``, ``json``, ``csv``, ``progress``.

    Returns
    -------
    Streamed
        Writes the table (``|G|`` [m/N], phase [deg]), the long-format CSV or the JSON.

    Raises
    ------
    ValueError
        For a bad model or flag, or a frequency or position beyond the valid range.
    """
    import numpy as np

    from ...model.validate import check_frequencies_max
    from ...numeric.receptance import as_frequencies, receptance

    model = model_from_args(args)
    f = as_frequencies(nonnegative("--freq", parse_floats("--freq", args.freq, "Hz"), "Hz"), name="--freq")
    check_frequencies_max("--freq", float(f.max()))
    x = parse_positions(args.x)
    rows = rows_per_chunk(x.size)

    def results():
        blocks = list_chunks(f, rows)
        for fs in stepped(blocks, -(-f.size // rows), args.progress, "receptance, chunk"):
            yield fs, receptance(model, fs, x)

    def write(fh):
        if args.json:
            head = {"speed_m_per_s": model.speed, "x_m": x.tolist(), "units": {"receptance": "m/N"}}
            chunks = ({"frequency_hz": fs.tolist(), "receptance": jsonable(G)} for fs, G in results())
            write_json_chunks(fh, head, chunks, ("frequency_hz", "receptance"))
            return
        blocks = (_receptance_block(fs, x, G) for fs, G in results())
        if args.csv:
            write_csv_chunks(fh, ["frequency_hz", "x_m", "receptance_re", "receptance_im"], blocks)
            return
        header = ["f [Hz]", "x [m]", "|G| [m/N]", "phase [deg]"]
        tables = (
            np.column_stack([b[:, 0], b[:, 1], np.hypot(b[:, 2], b[:, 3]), np.degrees(np.arctan2(b[:, 3], b[:, 2]))])
            for b in blocks
        )
        for text in table_chunks(header, (t.tolist() for t in tables)):
            fh.write(text)

    return Streamed(write)


def _receptance_block(fs, x, G):
    """Long-format rows ``(f, x, Re G, Im G)`` of one chunk."""
    import numpy as np

    F, X = np.meshgrid(fs, x, indexing="ij")
    return np.column_stack([F.ravel(), X.ravel(), G.real.ravel(), G.imag.ravel()])
