"""``symbogie receptance MODEL``: the rail receptance G(x) of the model's track.

The rail receptance ``G`` [m/N] at receivers ``x`` [m] (:func:`symbogie.receptance`): for a
continuous track, of a unit harmonic load moving with the frame at speed ``V`` [m/s], the load at
``--load-at`` (default 0; the track is the same everywhere, so only ``x - x0`` matters); for a
track on discrete supports (a ``spacing``), the stationary receptance ``G(x, x0)`` with ``x`` and
the load's position ``x0`` (``--load-at``) from support 0 (docs/periodic.md), at rest (``--speed``
0 or not given). A table of magnitude and phase, or the real and imaginary parts with ``--csv`` /
``--json``, computed and written in chunks.
"""

from __future__ import annotations

from ..args import (
    LOAD_AT_HELP,
    MODEL_HELP,
    SPEED_HELP,
    list_chunks,
    model_from_args,
    nonnegative,
    parse_floats,
    parse_load_position,
    parse_number,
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
        help="rail receptance G(x) of the track (moving frame; at rest on discrete supports)",
        description="Rail receptance G [m/N] at receivers x [m] (positive ahead) for a unit harmonic load "
        "exp(i w t) at x0 (--load-at, default 0) moving with the frame at speed V [m/s]; V = 0 gives the "
        "stationary receptance. A continuous track is the same at every x, so G depends on x - x0 only. On a "
        "track with a spacing d (discrete supports, values per support) it is the stationary receptance "
        "G(x, x0) with x and x0 measured from support 0 (x0 = 0 over a support, d/2 at midspan; f > 0, "
        "--speed 0 or not given; a moving load: symbogie sleepers, symbogie.periodic.moving_receptance).",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--freq", default="100", metavar="F,F,...", help="frequencies [Hz], 0..1e4 (default 100)")
    p.add_argument("--x", default="0", metavar="X,X,...", help="receiver positions [m] (default 0)")
    p.add_argument("--speed", metavar="V", help=SPEED_HELP + "; on discrete supports only 0")
    p.add_argument("--load-at", dest="load_at", metavar="X0", help=LOAD_AT_HELP)


def run(args) -> Streamed:
    """The receptance at every frequency and receiver, written chunk by chunk.

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``freq``, ``x``, ``speed``, ``load_at``, ``json``, ``csv``, ``progress``.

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

    from ...face import is_discrete, receptance
    from ...model.validate import check_frequencies_max
    from ...numeric.receptance import as_frequencies

    model = model_from_args(args)
    f = as_frequencies(nonnegative("--freq", parse_floats("--freq", args.freq, "Hz"), "Hz"), name="--freq")
    check_frequencies_max("--freq", float(f.max()))
    x = parse_positions(args.x)
    x0 = parse_load_position(args)
    discrete = is_discrete(model)
    head = {"speed_m_per_s": model.speed}
    if discrete:
        _check_at_rest(args, f)
        head = {"speed_m_per_s": 0.0, "spacing_m": model.track.spacing, "load_position_m": x0}
    elif args.load_at is not None:
        head["load_position_m"] = x0
    rows = rows_per_chunk(x.size)

    def results():
        blocks = list_chunks(f, rows)
        for fs in stepped(blocks, -(-f.size // rows), args.progress, "receptance, chunk"):
            yield fs, receptance(model, fs, x, load_position=x0)

    def write(fh):
        if args.json:
            head.update({"x_m": x.tolist(), "units": {"receptance": "m/N"}})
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


def _check_at_rest(args, f) -> None:
    """A track on discrete supports: the receptance is at rest (``--speed`` 0) and ``f > 0``, else ValueError."""
    if args.speed is not None and parse_number("--speed", args.speed) != 0.0:
        raise ValueError(f"--speed: the receptance of a track on discrete supports is stationary (V = 0); for a "
                         f"moving load use symbogie sleepers or symbogie.periodic.moving_receptance, got {args.speed}")
    if (f == 0.0).any():
        raise ValueError("--freq: the receptance of a track on discrete supports is computed for f > 0 (the free "
                         "rail under a static point force has no Green's function), got 0")


def _receptance_block(fs, x, G):
    """Long-format rows ``(f, x, Re G, Im G)`` of one chunk."""
    import numpy as np

    F, X = np.meshgrid(fs, x, indexing="ij")
    return np.column_stack([F.ravel(), X.ravel(), G.real.ravel(), G.imag.ravel()])
