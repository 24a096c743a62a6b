"""``symbogie frf MODEL``: the FRFs of wheels, rail and contact forces to a harmonic roughness.

Wheel ``z_i/r0`` [m/m], rail ``w_i/r0`` [m/m] and contact force ``dQ_i/r0`` [N/m] per unit
roughness amplitude (:func:`symbogie.analysis.frf.frf`), at ``--freq`` or on the grid
``--fmin``/``--fmax``/``--n``; a table of magnitudes, or the real and imaginary parts with
``--json`` / ``--csv``. Long grids are computed and written in chunks
(:func:`symbogie.app.args.rows_per_chunk`).

On a track on discrete supports (a ``spacing``) the FRF is the harmonic balance of
:func:`symbogie.periodic.frf` (docs/periodic.md): the columns keep their meaning at the excited
frequency, the JSON adds ``sidebands`` (every ``f + n V/d``, as
:meth:`symbogie.PeriodicFRF.to_dict`), the CSV the contact forces at the sidebands, the table a line
with the truncation. ``--load-at`` places the leading wheel at ``t = 0``, ``--harmonics`` fixes
the truncation. It is computed in one piece, at most :data:`DISCRETE_N_MAX` frequencies.
"""

from __future__ import annotations

from ..args import (
    LOAD_AT_HELP,
    MODEL_HELP,
    N_MAX,
    SPEED_HELP,
    frequencies_from_args,
    model_from_args,
    parse_harmonics,
    parse_load_position,
    rows_per_chunk,
)
from ..output import Streamed, result_dict, stepped, table_chunks, write_csv_chunks, write_json_chunks

__all__ = ["NAME", "add_parser", "run", "DISCRETE_N_MAX"]

NAME = "frf"
#: Most frequencies of one ``frf`` on a track on discrete supports (computed in one piece, about 3 ms
#: per 10 frequencies: a minute).
DISCRETE_N_MAX = 20_000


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
        f"Long grids are computed and written in chunks (at most {N_MAX} frequencies, f <= 1e4 Hz). On a track "
        "with a spacing d (discrete supports, values per support): harmonic balance over the sleeper-passing "
        "harmonics f + n V/d; the columns are the excited frequency, --json adds the sidebands, --csv the "
        f"sideband contact forces (at most {DISCRETE_N_MAX} frequencies).",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--fmin", metavar="F", help="lowest frequency [Hz], >= 0 (default 1)")
    p.add_argument("--fmax", metavar="F", help="highest frequency [Hz], <= 1e4 (default 200)")
    p.add_argument("--n", metavar="N", help=f"number of frequencies, evenly spaced, <= {N_MAX} (default 400)")
    p.add_argument(
        "--freq", metavar="F,F,...", help="explicit frequencies [Hz], >= 0 (use --freq=... for a leading '-')"
    )
    p.add_argument("--speed", metavar="V", help=SPEED_HELP)
    p.add_argument("--load-at", dest="load_at", metavar="X0", help=LOAD_AT_HELP + "; no effect on a continuous track")
    p.add_argument("--harmonics", metavar="H", help="discrete supports: a fixed truncation, sidebands n = -H..H, "
                   "1 <= H <= 16 (default: raised from 3 until converged)")


def run(args) -> Streamed:
    """The FRFs of the model's wheels, written chunk by chunk.

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``freq``, ``fmin``, ``fmax``, ``n``, ``speed``, ``load_at``, ``harmonics``, ``json``,
        ``csv``, ``progress``.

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
    from ...face import is_discrete
    from ...model.validate import check_frequencies_max, check_roughness_phase

    model = model_from_args(args)
    chunks, n_f, fmax = frequencies_from_args(args)
    check_frequencies_max("--freq" if args.freq is not None else "--fmax", fmax)
    x0 = parse_load_position(args)
    harmonics = None if args.harmonics is None else parse_harmonics(args.harmonics)
    if is_discrete(model):
        return _discrete(args, model, chunks, n_f, fmax, x0, harmonics)
    if harmonics is not None:
        raise ValueError(f"--harmonics: only a track on discrete supports (a spacing) has sleeper-passing harmonics; "
                         f"{args.model} is continuous, got {args.harmonics}")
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


def _discrete(args, model, chunks, n_f, fmax, x0, harmonics) -> Streamed:
    """The harmonic-balance FRF of a vehicle on discrete supports, in one piece, with its sidebands."""
    import numpy as np

    from ...face import frf
    from ...model.validate import check_roughness_phase

    if n_f > DISCRETE_N_MAX:
        raise ValueError(f"--n: {n_f} frequencies is more than the {DISCRETE_N_MAX} of one frf on discrete supports "
                         "(computed in one piece); split the band into several calls")
    frf(model, np.zeros(1), x0)  # the model's own checks (V > 0, the speed limit), up front
    check_roughness_phase("vehicle.speed", model.speed, fmax, model.vehicle.offsets[-1])
    f = np.concatenate(list(chunks(n_f)))
    n = model.vehicle.n_wheels
    names = ("wheel", "rail", "contact_force")
    d = float(model.track.spacing)

    def write(fh):
        for _ in stepped([None], 1, args.progress, "FRF with sidebands"):
            r = frf(model, f, x0, harmonics=harmonics)
        sb = r.sidebands
        if args.json:
            head = {"speed_m_per_s": model.speed, "spacing_m": d, "load_position_m": x0,
                    "sleeper_passing_frequency_hz": model.speed / d}
            write_json_chunks(fh, head, [result_dict(r)], ("frequency_hz", *names))
        elif args.csv:
            h = [int(k) for k in sb.harmonics if k != 0]
            parts = ("re", "im")
            header = ["frequency_hz"] + [f"{q}_{i + 1}_{p}" for q in names for i in range(n) for p in parts]
            header += [f"contact_force_{i + 1}_n{k:+d}_{p}" for i in range(n) for k in h for p in parts]
            cols = np.flatnonzero(sb.harmonics != 0)
            side = sb.contact_force[:, :, cols]
            side = np.stack([side.real, side.imag], axis=-1).reshape(f.size, -1)
            write_csv_chunks(fh, header, [np.hstack([_frf_block(r, names), side])])
        else:
            fh.write(f"# discrete supports every {d:g} m, V = {model.speed:g} m/s: sleeper passing at V/d = "
                     f"{model.speed / d:.6g} Hz; harmonic balance over n = -{r.harmonics_used}..{r.harmonics_used} "
                     f"(change with one harmonic fewer: {r.truncation_change:.2g}); the excited frequency below, "
                     "the sidebands f + n V/d with --json or --csv\n")
            header = (
                ["f [Hz]"] + [f"|z{i + 1}/r0| [m/m]" for i in range(n)] + [f"|dQ{i + 1}/r0| [N/m]" for i in range(n)]
            )
            block = np.column_stack([r.frequency_hz, np.abs(r.wheel), np.abs(r.contact_force)])
            for text in table_chunks(header, [block.tolist()]):
                fh.write(text)

    return Streamed(write)
