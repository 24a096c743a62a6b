"""``symbogie frf MODEL``: the FRFs of wheels, rail and contact forces to a harmonic roughness.

Wheel ``z_i/r0`` [m/m], rail ``w_i/r0`` [m/m] and contact force ``dQ_i/r0`` [N/m] per unit
roughness amplitude (:func:`symbogie.analysis.frf.frf`), at ``--freq`` or on the grid
``--fmin``/``--fmax``/``--n``; a table of magnitudes, or the real and imaginary parts with
``--json`` / ``--csv``. Long grids are computed and written in chunks
(:func:`symbogie.app.args.rows_per_chunk`).
"""

from __future__ import annotations

from ..args import MODEL_HELP, N_MAX, SPEED_HELP, frequencies_from_args, model_from_args, rows_per_chunk
from ..output import Streamed, result_dict, stepped, table_chunks, write_csv_chunks, write_json_chunks

__all__ = ["NAME", "add_parser", "run"]

NAME = "frf"


def add_parser(sub, parents) -> None:
    """Add the ``frf`` subcommand to the argparse subparsers ``sub``.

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
        help="FRFs of wheels, rail and contact forces to harmonic roughness",
        description="Frequency response per unit roughness amplitude r0 (phase zero at the leading wheel): "
        "wheel z_i/r0 [m/m], rail w_i/r0 [m/m], contact force dQ_i/r0 [N/m], wheels leading first. "
        "Needs speed V > 0 (a moving roughness). Table: magnitudes; --json/--csv: real and imaginary parts. "
        f"Long grids are computed and written in chunks (at most {N_MAX} frequencies, f <= 1e4 Hz).",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--fmin", metavar="F", help="lowest frequency [Hz], >= 0 (default 1)")
    p.add_argument("--fmax", metavar="F", help="highest frequency [Hz], <= 1e4 (default 200)")
    p.add_argument("--n", metavar="N", help=f"number of frequencies, evenly spaced, <= {N_MAX} (default 400)")
    p.add_argument(
        "--freq", metavar="F,F,...", help="explicit frequencies [Hz], >= 0 (use --freq=... for a leading '-')"
    )
    p.add_argument("--speed", metavar="V", help=SPEED_HELP)


def run(args) -> Streamed:
    """The FRFs of the model's wheels, written chunk by chunk.

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``freq``, ``fmin``, ``fmax``, ``n``, ``speed``, ``json``, ``csv``, ``progress``.

    Returns
    -------
    Streamed
        Writes the table of magnitudes, the CSV or the JSON of the FRFs.

    Raises
    ------
    ValueError
        For a bad model or flag, a frequency beyond the valid range, or a speed at which the
        roughness phase cannot be resolved (checked up front, before any output).
    """
    import numpy as np

    from ...analysis.frf import frf
    from ...model.validate import check_frequencies_max, check_roughness_phase

    model = model_from_args(args)
    chunks, n_f, fmax = frequencies_from_args(args)
    check_frequencies_max("--freq" if args.freq is not None else "--fmax", fmax)
    frf(model, np.zeros(1))  # the model's own checks (V > 0), up front
    check_roughness_phase("vehicle.speed", model.speed, fmax, model.vehicle.offsets[-1])
    n = model.vehicle.n_wheels
    rows = rows_per_chunk(n * n)
    names = ("wheel", "rail", "contact_force")

    def results():
        blocks = chunks(rows)
        return (frf(model, f) for f in stepped(blocks, -(-n_f // rows), args.progress, "FRF, chunk"))

    def write(fh):
        if args.json:
            write_json_chunks(fh, {"speed_m_per_s": model.speed}, map(result_dict, results()), ("frequency_hz", *names))
        elif args.csv:
            header = ["frequency_hz"] + [
                f"{q}_{i + 1}_{part}" for q in names for i in range(n) for part in ("re", "im")
            ]
            blocks = (_frf_block(r, names) for r in results())
            write_csv_chunks(fh, header, blocks)
        else:
            header = (
                ["f [Hz]"] + [f"|z{i + 1}/r0| [m/m]" for i in range(n)] + [f"|dQ{i + 1}/r0| [N/m]" for i in range(n)]
            )
            blocks = (np.column_stack([r.frequency_hz, np.abs(r.wheel), np.abs(r.contact_force)]) for r in results())
            for text in table_chunks(header, (b.tolist() for b in blocks)):
                fh.write(text)

    return Streamed(write)


def _frf_block(r, names):
    """CSV rows ``frequency_hz, q_1_re, q_1_im, ...`` of one FRF chunk, from its one JSON encoding.

    The ``(n_freq, n_wheels, 2)`` arrays of :func:`symbogie.app.output.result_dict` flattened per
    row give the columns in the header's order (quantity, wheel, real/imaginary part).
    """
    import numpy as np

    d = result_dict(r)
    f = np.asarray(d["frequency_hz"], dtype=float)
    return np.hstack([f[:, None]] + [np.asarray(d[q], dtype=float).reshape(f.size, -1) for q in names])
