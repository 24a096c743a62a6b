"""The ``symbogie`` command line.

Subcommands (``symbogie SUBCOMMAND --help`` for details, units included)::

    symbogie reproduce [--out DIR]                 the paper's figures, the corrected resonances, the audit
    symbogie frf MODEL [--fmin F --fmax F --n N | --freq F,F,...] [--json | --csv]
    symbogie deflection MODEL [--x X,X,...] [--speed V] [--json | --csv]
    symbogie resonances MODEL [--undamped] [--fmin F] [--fmax F] [--json]
    symbogie receptance MODEL [--freq F,F,...] [--x X,X,...] [--speed V] [--json | --csv]
    symbogie derive MODEL [--latex]
    symbogie audit [--json]

plus the subcommands in :mod:`symbogie.app.commands`. ``MODEL`` is a TOML model file (keys in
:mod:`symbogie.model.io`) or the name of a preset: ``mazilu-gheti`` (the paper's printed set),
``mazilu-gheti-one-layer``, ``mazilu-gheti-three-layer``, ``two-bogies``. An existing file of
that name wins over a preset.

Bad input never gives a traceback: one line ``symbogie: error: <field>: <message>`` on stderr
and exit status 2; a value outside its documented valid range (docs/limits.md) is refused up
front with the range. Output (stdout or ``--output FILE``) is computed and written in chunks
(:data:`CHUNK_ELEMENTS`) into a buffer or a temporary file and appears only when everything
succeeded, so an error leaves nothing half-written and memory stays bounded. Anything else that
goes wrong is a bug: one line saying so, with the version and where to report it, exit status 1;
``--debug`` adds the traceback.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import traceback
import warnings
from pathlib import Path

from .output import (
    AtomicFiles,
    Progress,
    jsonable,
    open_output,
    result_dict,
    write_csv_chunks,
    write_json_chunks,
)

__all__ = [
    "main",
    "build_parser",
    "Progress",
    "AtomicFiles",
    "CLIError",
    "parse_floats",
    "parse_number",
    "parse_count",
    "format_table",
    "format_csv",
    "MODEL_HELP",
    "CHUNK_ELEMENTS",
    "CHUNK_ROWS",
    "N_MAX",
    "BUG_REPORT",
]

PROG = "symbogie"
#: Complex values computed per chunk of a streamed output (frequencies x wheels^2, or x positions).
CHUNK_ELEMENTS = 2**18
#: Most rows (frequencies or positions) per chunk.
CHUNK_ROWS = 8192
#: Most frequencies of one ``frf`` call (about 5 GB of CSV).
N_MAX = 10_000_000
#: Where to report a bug (named by the last-resort error line).
BUG_REPORT = "the symbogie issue tracker (see README.md), with the command line and the output of --debug"


class CLIError(Exception):
    """Bad command-line input; the message is ``<field>: <problem>``."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (raised, printed by :func:`main`)."""

    def error(self, message):  # noqa: D401 - argparse API
        raise CLIError(message)


# -- argument parsing helpers ----------------------------------------------------------------------
def parse_floats(field: str, text: str, unit: str) -> list[float]:
    """Parse a comma-separated list of finite numbers: ``'1,2.5,3e2'`` -> ``[1.0, 2.5, 300.0]``.

    Parameters
    ----------
    field : str
        Option name for error messages (``--freq``).
    text : str
        The option's value.
    unit : str
        Unit named in error messages (``Hz``).

    Returns
    -------
    list of float

    Raises
    ------
    ValueError
        ``"<field>: expected comma-separated numbers [<unit>], got ..."`` or
        ``"<field>: values must be finite, ..."``.
    """
    parts = [p.strip() for p in str(text).split(",")]
    if not parts or any(p == "" for p in parts):
        raise ValueError(f"{field}: expected comma-separated numbers [{unit}], got {text!r}")
    out = []
    for p in parts:
        try:
            v = float(p)
        except ValueError:
            raise ValueError(f"{field}: expected comma-separated numbers [{unit}], got {p!r} in {text!r}") from None
        if not math.isfinite(v):
            raise ValueError(f"{field}: values must be finite, got {p!r}")
        out.append(v)
    return out


def _nonnegative(field: str, values: list[float], unit: str) -> list[float]:
    for v in values:
        if v < 0:
            raise ValueError(f"{field}: must be >= 0 [{unit}], got {v!r}")
    return values


def parse_number(field: str, text: str) -> float:
    """A finite number from an option's text.

    Parameters
    ----------
    field : str
        Option name for error messages (``--speed``).
    text : str
        The option's value.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        ``"<field>: expected a number, got ..."`` or ``"<field>: must be finite, got ..."``.
    """
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{field}: must be finite, got {text!r}")
    return v


def parse_count(field: str, text: str) -> int:
    """A whole number >= 1 from an option's text.

    Parameters
    ----------
    field : str
        Option name for error messages (``--n``).
    text : str
        The option's value.

    Returns
    -------
    int

    Raises
    ------
    ValueError
        ``"<field>: expected a whole number, got ..."`` or ``"<field>: must be >= 1, got ..."``.
    """
    try:
        n = int(text)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: expected a whole number, got {text!r}") from None
    if n < 1:
        raise ValueError(f"{field}: must be >= 1, got {n}")
    return n




def _model(args):
    """The model of ``args.model``, with ``--speed`` applied, every value checked against its valid range."""
    from ..model.io import resolve_model
    from ..numeric.limits import check_model_ranges, check_speed

    model = resolve_model(args.model)
    if getattr(args, "speed", None) is not None:
        model = model.with_speed(check_speed("--speed", parse_number("--speed", args.speed), model.track))
    try:
        check_model_ranges(model)
    except ValueError as exc:
        where = f"in {args.model}" if Path(args.model).exists() else f"preset {args.model!r}"
        raise ValueError(f"{exc} ({where})") from None
    return model


def _grid_chunks(fmin: float, fmax: float, n: int, rows: int):
    """``numpy.linspace(fmin, fmax, n)`` in pieces of ``rows`` (the same numbers, never all at once)."""
    import numpy as np

    if n == 1:
        yield np.array([fmin])
        return
    step = (fmax - fmin) / (n - 1)
    for k0 in range(0, n, rows):
        y = np.arange(k0, min(k0 + rows, n), dtype=float) * step + fmin
        if k0 + y.size == n:
            y[-1] = fmax
        yield y


def _list_chunks(values, rows: int):
    for k0 in range(0, len(values), rows):
        yield values[k0 : k0 + rows]


def _frequencies(args, default=(1.0, 200.0, 400)):
    """``(chunks, n)``: the requested frequencies [Hz] as a factory of chunk iterators, and their count."""
    from ..numeric.receptance import as_frequencies

    if args.freq is not None:
        if any(v is not None for v in (args.fmin, args.fmax, args.n)):
            raise ValueError("--freq: give either --freq or --fmin/--fmax/--n, not both")
        f = as_frequencies(_nonnegative("--freq", parse_floats("--freq", args.freq, "Hz"), "Hz"), name="--freq")
        return (lambda rows: _list_chunks(f, rows)), f.size, float(f.max())
    fmin = default[0] if args.fmin is None else parse_number("--fmin", args.fmin)
    fmax = default[1] if args.fmax is None else parse_number("--fmax", args.fmax)
    n = default[2] if args.n is None else parse_count("--n", args.n)
    if fmin < 0:
        raise ValueError(f"--fmin: must be >= 0 [Hz], got {fmin!r}")
    if fmax <= fmin:
        raise ValueError(f"--fmax: must be > --fmin ({fmin!r} Hz), got {fmax!r}")
    if n > N_MAX:
        raise ValueError(
            f"--n: {n} frequencies is more than the {N_MAX} of one call (the CSV alone would take about "
            f"{n * 350 / 1e9:.3g} GB); split the band into several calls"
        )
    return (lambda rows: _grid_chunks(fmin, fmax, n, rows)), n, fmax


# -- text formats ----------------------------------------------------------------------------------------
def format_csv(header, rows) -> str:
    """CSV text: a header line, then one line per row, numbers in full precision (:func:`repr`).

    Parameters
    ----------
    header : sequence of str
        Column names.
    rows : iterable of sequence
        Numbers (or strings, written as they are).

    Returns
    -------
    str
    """
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")  # quotes a string cell that holds a comma or a quote
    w.writerow(header)
    for row in rows:
        w.writerow([v if isinstance(v, str) else repr(float(v)) for v in row])
    return buf.getvalue()


def format_table(header, rows, fmt="{:.6g}", width: int | None = None) -> str:
    """A plain-text table, columns right-aligned, a rule under the header.

    Parameters
    ----------
    header : sequence of str
        Column titles (with units).
    rows : iterable of sequence
        Numbers (formatted with ``fmt``) or strings.
    fmt : str, optional
        Format of the numbers. Default six significant digits.
    width : int, optional
        Fixed column width (for tables printed in chunks); default the widest cell of each column.

    Returns
    -------
    str
    """
    cells = [list(header)] + [[fmt.format(v) if not isinstance(v, str) else v for v in row] for row in rows]
    if width is None:
        widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
    else:
        widths = [max(width, len(h)) for h in header]
    lines = ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines) + "\n"



#: Column width of the tables printed chunk by chunk.
TABLE_WIDTH = 12


def _table_chunks(header, blocks):
    """Table text in pieces: the header, then the rows of each block (fixed column width)."""
    first = True
    for block in blocks:
        text = format_table(header, block, width=TABLE_WIDTH)
        yield text if first else text.split("\n", 2)[2]
        first = False
    if first:
        yield format_table(header, [], width=TABLE_WIDTH)


class Streamed:
    """A command's output, written chunk by chunk by ``write(fh)`` (see :func:`symbogie.app.output.open_output`).

    Parameters
    ----------
    write : callable
        ``write(fh)`` writes the whole output to the text file ``fh``.
    """

    def __init__(self, write):
        self.write = write


# -- subcommands -------------------------------------------------------------------------------------
def _rows_per_chunk(columns: int) -> int:
    """Rows per chunk so that rows x columns stays within :data:`CHUNK_ELEMENTS`."""
    return max(1, min(CHUNK_ROWS, CHUNK_ELEMENTS // max(int(columns), 1)))


def _stepped(items, total: int, progress, label: str):
    """``items`` with a progress bar stepping once per item."""
    with Progress(max(total, 1), progress) as bar:
        for k, item in enumerate(items):
            bar.step(f"{label} {k + 1}/{total}")
            yield item


def cmd_frf(args) -> Streamed:
    import numpy as np

    from ..analysis.frf import frf
    from ..model.validate import check_frequencies_max, check_roughness_phase

    model = _model(args)
    chunks, n_f, fmax = _frequencies(args)
    check_frequencies_max("--freq" if args.freq is not None else "--fmax", fmax)
    frf(model, np.zeros(1))  # the model's own checks (V > 0), up front
    check_roughness_phase("vehicle.speed", model.speed, fmax, model.vehicle.offsets[-1])
    n = model.vehicle.n_wheels
    rows = _rows_per_chunk(n * n)
    names = ("wheel", "rail", "contact_force")

    def results():
        blocks = chunks(rows)
        return (frf(model, f) for f in _stepped(blocks, -(-n_f // rows), args.progress, "FRF, chunk"))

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
            for text in _table_chunks(header, (b.tolist() for b in blocks)):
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


def _positions(args, model):
    import numpy as np

    if args.x is not None:
        return _checked_positions(args.x)
    rear = -model.vehicle.offsets[-1]
    return np.linspace(rear - 8.0, 8.0, 161)


def _checked_positions(text):
    import numpy as np

    from ..model.validate import check_positions_max
    from ..numeric.receptance import as_positions

    x = as_positions(parse_floats("--x", text, "m"), name="--x")
    check_positions_max("--x", float(np.max(np.abs(x))))
    return x


def cmd_deflection(args) -> Streamed:
    import numpy as np

    from ..analysis.frf import deflection

    model = _model(args)
    x = _positions(args, model)
    deflection(model, x[:1])  # the model's own checks, up front
    rows = _rows_per_chunk(model.vehicle.n_wheels)

    def results():
        blocks = _list_chunks(x, rows)
        for xs in _stepped(blocks, -(-x.size // rows), args.progress, "deflection, chunk"):
            yield xs, deflection(model, xs)

    def write(fh):
        if args.json:
            chunks = ({"x_m": xs.tolist(), "deflection_m": w.tolist()} for xs, w in results())
            write_json_chunks(fh, {"speed_m_per_s": model.speed}, chunks, ("x_m", "deflection_m"))
        elif args.csv:
            write_csv_chunks(fh, ["x_m", "deflection_m"], (np.column_stack([xs, w]) for xs, w in results()))
        else:
            for text in _table_chunks(["x [m]", "w [m]"], (list(zip(xs, w)) for xs, w in results())):
                fh.write(text)

    return Streamed(write)


def cmd_receptance(args) -> Streamed:
    import numpy as np

    from ..model.validate import check_frequencies_max
    from ..numeric.receptance import as_frequencies, receptance

    model = _model(args)
    f = as_frequencies(_nonnegative("--freq", parse_floats("--freq", args.freq, "Hz"), "Hz"), name="--freq")
    check_frequencies_max("--freq", float(f.max()))
    x = _checked_positions(args.x)
    rows = _rows_per_chunk(x.size)

    def results():
        blocks = _list_chunks(f, rows)
        for fs in _stepped(blocks, -(-f.size // rows), args.progress, "receptance, chunk"):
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
        for text in _table_chunks(header, (t.tolist() for t in tables)):
            fh.write(text)

    return Streamed(write)


def _receptance_block(fs, x, G):
    """Long-format rows ``(f, x, Re G, Im G)`` of one chunk."""
    import numpy as np

    F, X = np.meshgrid(fs, x, indexing="ij")
    return np.column_stack([F.ravel(), X.ravel(), G.real.ravel(), G.imag.ravel()])


def _check_resonance_band(model, fmin: float, fmax: float) -> None:
    from ..analysis.tolerance import check_resonance_search

    check_resonance_search(model, fmin, fmax, name="--fmax")


def cmd_resonances(args) -> str:
    import numpy as np

    from ..analysis.resonance import resonances
    from ..analysis.tolerance import pole_error_hz

    model = _model(args)
    fmin = parse_number("--fmin", args.fmin)
    fmax = parse_number("--fmax", args.fmax)
    if fmin <= 0:
        raise ValueError(f"--fmin: must be > 0 [Hz], got {fmin!r}")
    if fmax <= fmin:
        raise ValueError(f"--fmax: must be > --fmin ({fmin!r} Hz), got {fmax!r}")
    _check_resonance_band(model, fmin, fmax)
    with Progress(1, args.progress) as bar:
        bar.step("resonances")
        res = resonances(model, undamped=args.undamped, fmax=fmax, fmin=fmin)
    if args.json:
        import json

        return json.dumps(result_dict(res), indent=1)
    kind = "undamped" if args.undamped else "damped"
    lines = [f"Resonances of the {kind} coupled system, {fmin:g}-{fmax:g} Hz (V = {model.speed:g} m/s):"]
    if len(res.frequency_hz):
        lines.append(format_table(["f [Hz]"], [[f] for f in res.frequency_hz], fmt="{:.4f}").rstrip())
    else:
        lines.append("  none")
    poles = np.asarray(res.poles_hz)
    if poles.size:
        lines.append("Poles f = w / 2 pi [Hz] (Im > 0 decaying) and damping ratios:")
        labels = list(res.labels) or [""] * poles.size  # which bodies move most (modal participation)
        rows = [[p.real, p.imag, z, lab] for p, z, lab in zip(poles, np.asarray(res.damping_ratio), labels)]
        lines.append(format_table(["Re f [Hz]", "Im f [Hz]", "damping ratio", "mode"], rows, fmt="{:.6g}").rstrip())
        growing = poles.imag < 0
        if growing.any():
            m = model.with_damping_scaled(0.0) if args.undamped else model
            err = pole_error_hz(m, poles[growing])
            for p, e in zip(poles[growing], err):
                lines.append(
                    f"note: pole {p.real:.6f}{p.imag:+.3g}i Hz grows (Im < 0) by more than its error bound {e:.2g} Hz"
                    " (symbogie.analysis.tolerance): a property of this model, not round-off"
                )
    for s in res.suppressed:
        p = complex(s["pole_hz"]) if not isinstance(s["pole_hz"], dict) else complex(**s["pole_hz"])
        mode = f" ({s['label']})" if s.get("label") else ""
        lines.append(f"suppressed: pole {p.real:.4f}{p.imag:+.4f}i Hz{mode}: {s['reason']}")
    return "\n".join(lines) + "\n"


def cmd_derive(args) -> str:
    from ..symbolic import derive

    model = _model(args)
    with Progress(1, args.progress) as bar:
        bar.step(f"deriving chain {model.track.topology}")
        d = derive(model.track)
    if args.latex:
        return d.latex()
    import sympy as sp

    from ..symbolic.derivation import D, lam

    L = d.operator.subs(lam, D)
    values = ", ".join(f"{s} = {v:g}" for s, v in zip(model.track.parameter_symbols(), model.track.parameter_values()))
    lines = [
        f"Support chain {d.topology!r} (S spring, M mass, from the rail down), variant {d.signature!r}; "
        f"parameters {values}",
        "Harmonic moving-frame operators L(D; omega, V), D = d/dx, fields ~ exp(i omega t):",
    ]
    for i in range(L.rows):
        for j in range(L.cols):
            lines.append(f"  L{i + 1}{j + 1} = {sp.sstr(L[i, j])}")
    lines.append(f"Characteristic polynomial P(lambda) = det L (degree {d.P.degree()} in lambda):")
    lines.append(f"  P(lambda) = {sp.sstr(d.P.as_expr())}")
    lines.append("Rail cofactor N(lambda):")
    lines.append(f"  N(lambda) = {sp.sstr(d.N.as_expr())}")
    return "\n".join(lines) + "\n"


def cmd_audit(args) -> str:
    import json

    from ..analysis.audit import audit

    with Progress(1, args.progress) as bar:
        bar.step("auditing the printed resonances")
        result = audit()
    if args.json:
        return json.dumps(result, indent=1)
    from .reproduce import format_audit

    return format_audit(result)


def cmd_reproduce(args) -> str:
    import matplotlib

    matplotlib.use("Agg")
    from .reproduce import format_summary, run

    summary = run(args.out, progress=args.progress)
    return format_summary(summary)


# -- parser --------------------------------------------------------------------------------------------
MODEL_HELP = (
    "a TOML model file (SI units; keys [rail], [[support]], [vehicle], see symbogie.model.io) "
    "or a preset name: mazilu-gheti (the paper's printed set), mazilu-gheti-one-layer, "
    "mazilu-gheti-three-layer, two-bogies"
)
SPEED_HELP = "override the model's speed V [m/s] (|V| <= twice the track's critical speed, docs/limits.md)"


def _parents() -> dict:
    """The shared parent parsers: 'common' (--progress), 'fmt' (--json/--csv), 'out' (--output)."""
    common = _Parser(add_help=False)
    common.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress bar on stderr (default: only if stderr is a terminal)",
    )
    out = _Parser(add_help=False)
    out.add_argument("--output", "-o", metavar="FILE", help="write to FILE (atomically) instead of stdout")
    fmt = _Parser(add_help=False)
    g = fmt.add_mutually_exclusive_group()
    g.add_argument("--json", action="store_true", help="JSON output (full precision; complex numbers as [re, im])")
    g.add_argument("--csv", action="store_true", help="CSV output (full precision)")
    return {"common": common, "fmt": fmt, "out": out}


def _add_reproduce(sub, parents) -> None:
    p = sub.add_parser(
        "reproduce",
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
    p.set_defaults(func=cmd_reproduce)


def _add_frf(sub, parents) -> None:
    p = sub.add_parser(
        "frf",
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
    p.set_defaults(func=cmd_frf)


def _add_deflection(sub, parents) -> None:
    p = sub.add_parser(
        "deflection",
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
    p.set_defaults(func=cmd_deflection)


def _add_resonances(sub, parents) -> None:
    p = sub.add_parser(
        "resonances",
        parents=[parents["common"], parents["out"]],
        help="resonances and poles of the coupled wheel-track system",
        description="Resonance frequencies [Hz] of the coupled system (root finding to 1e-4 Hz), its poles "
        "f = w / 2 pi [Hz] (Im > 0 decaying) and damping ratios; poles removed by radiation are reported. "
        "An imaginary part within a pole's error bound is reported as 0. A band whose search would not "
        "fit the memory budget is refused up front with the estimate.",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--undamped", action="store_true", help="set every track damping to zero first")
    p.add_argument("--fmin", default="5", metavar="F", help="lowest frequency searched [Hz] (default 5)")
    p.add_argument("--fmax", default="200", metavar="F", help="highest frequency searched [Hz] (default 200)")
    p.add_argument("--json", action="store_true", help="JSON output (full precision; complex numbers as [re, im])")
    p.add_argument("--speed", metavar="V", help=SPEED_HELP)
    p.set_defaults(func=cmd_resonances)


def _add_receptance(sub, parents) -> None:
    p = sub.add_parser(
        "receptance",
        parents=[parents["common"], parents["fmt"], parents["out"]],
        help="moving-frame rail receptance G(x) of the track",
        description="Rail receptance G [m/N] at receivers x [m] (positive ahead) for a unit harmonic load "
        "exp(i w t) at x = 0 moving with the frame at speed V [m/s]; V = 0 gives the stationary receptance.",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--freq", default="100", metavar="F,F,...", help="frequencies [Hz], 0..1e4 (default 100)")
    p.add_argument("--x", default="0", metavar="X,X,...", help="receiver positions [m] (default 0)")
    p.add_argument("--speed", metavar="V", help=SPEED_HELP)
    p.set_defaults(func=cmd_receptance)


def _add_derive(sub, parents) -> None:
    p = sub.add_parser(
        "derive",
        parents=[parents["common"]],
        help="print the symbolic operators L and P(lambda) of the model's track",
        description="SymPy derivation for the model's support chain: the operator matrix L(D; omega, V) "
        "(D = d/dx in the moving frame, omega [rad/s], V [m/s]), P(lambda) = det L and the rail "
        "cofactor N(lambda).",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--latex", action="store_true", help="every step of the derivation as LaTeX")
    p.set_defaults(func=cmd_derive)


def _add_audit(sub, parents) -> None:
    p = sub.add_parser(
        "audit",
        parents=[parents["common"], parents["out"]],
        help="which single printed parameter gives the paper's printed resonances?",
        description="The paper's printed parameters do not give its printed resonances 43.1/44.2/44.9 Hz. "
        "Lists the true resonances [Hz] of the printed set and every single-parameter change that gives "
        "the printed ones within 0.2 Hz, and whether it also gives one merged damped peak.",
    )
    p.add_argument("--json", action="store_true", help="exactly the JSON of symbogie.analysis.audit.audit()")
    p.set_defaults(func=cmd_audit)


BUILTIN = (_add_reproduce, _add_frf, _add_deflection, _add_resonances, _add_receptance, _add_derive, _add_audit)


def build_parser() -> argparse.ArgumentParser:
    """The ``symbogie`` argument parser: the built-in subcommands and those of :mod:`symbogie.app.commands`.

    Returns
    -------
    argparse.ArgumentParser
        Its errors raise :class:`CLIError` (printed as one line by :func:`main`).
    """
    from .. import __version__
    from . import commands  # subcommands in their own modules (symbogie.app.commands)

    parser = _Parser(
        prog=PROG,
        description="Vertical dynamics of a railway bogie moving on a track (moving-frame Green's functions). "
        "SI units throughout: frequencies [Hz], positions [m], speeds [m/s].",
        epilog="Run 'symbogie reproduce' to reproduce the paper; 'symbogie SUBCOMMAND --help' for details.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    parser.add_argument("--debug", action="store_true", help="on an internal error, print the traceback too")
    sub = parser.add_subparsers(dest="command", metavar="SUBCOMMAND", parser_class=_Parser)
    sub.required = True
    parents = _parents()
    for add in BUILTIN:
        add(sub, parents)
    for module in commands.modules():
        before = set(sub.choices)
        module.add_parser(sub, parents)
        for name in set(sub.choices) - before:
            sub.choices[name].set_defaults(func=module.run)
    return parser


def _one_line(message: str) -> str:
    return " ".join(str(message).split())


_VALUE_OPTIONS = ("--freq", "--x", "--speed", "--fmin", "--fmax", "--n")


def _join_negative_values(argv: list[str]) -> list[str]:
    """``['--x', '-3,1']`` -> ``['--x=-3,1']``: argparse would take ``-3,1`` for an option."""
    out, i = [], 0
    while i < len(argv):
        a = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else None
        if (
            a in _VALUE_OPTIONS
            and nxt is not None
            and len(nxt) > 1
            and nxt[0] == "-"
            and (nxt[1].isdigit() or nxt[1] in ".i")
        ):
            out.append(f"{a}={nxt}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def _emit(result, output) -> None:
    """Write a command's result (text or :class:`Streamed`) to stdout or, atomically, to ``output``."""
    with open_output(output) as fh:
        if isinstance(result, Streamed):
            result.write(fh)
        else:
            text = str(result)
            fh.write(text if text.endswith("\n") else text + "\n")


def _warn_once(caught) -> None:
    """The numerical notes of a computation, one line each (after the output, never a traceback)."""
    seen = set()
    for w in caught:
        line = f"{PROG}: warning: {_one_line(w.message)}"
        if line not in seen:
            seen.add(line)
            sys.stderr.write(line + "\n")


def _bug(exc: BaseException, debug: bool) -> int:
    """The last-resort report of an unexpected exception: one line (the traceback with ``--debug``), status 1."""
    from .. import __version__

    if debug:
        traceback.print_exception(exc, file=sys.stderr)
    where = ""
    tb = traceback.extract_tb(exc.__traceback__)
    if tb:
        where = f" at {Path(tb[-1].filename).name}:{tb[-1].lineno}"
    sys.stderr.write(
        f"{PROG}: internal error (a bug in symbogie {__version__}, Python {sys.version.split()[0]}): "
        f"{type(exc).__name__}: {_one_line(exc)}{where}; please report it to {BUG_REPORT}"
        + ("" if debug else "; rerun with --debug for the traceback")
        + "\n"
    )
    return 1


def _run(args, debug: bool) -> int:
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            _emit(args.func(args), getattr(args, "output", None))
        _warn_once(caught)
    except (ValueError, CLIError) as exc:
        sys.stderr.write(f"{PROG}: error: {_one_line(exc)}\n")
        return 2
    except BrokenPipeError:  # e.g. piped into `head`: stop quietly
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 0
    except OSError as exc:
        where = exc.filename if exc.filename else "output"
        sys.stderr.write(f"{PROG}: error: {where}: {_one_line(exc.strerror or exc)}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"{PROG}: interrupted\n")
        return 130
    except Exception as exc:  # noqa: BLE001 - the last resort: a bug, reported in one line
        return _bug(exc, debug)
    return 0


def main(argv=None) -> int:
    """Run the ``symbogie`` command line.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; default ``sys.argv[1:]``. ``--debug`` may appear
        anywhere.

    Returns
    -------
    int
        Exit status: 0 success, 2 bad input (one line ``symbogie: error: ...`` on stderr, no
        output), 1 an internal error (one line saying it is a bug, with the version and where to
        report it; the traceback too with ``--debug``), 130 interrupted.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    argv = [a for a in argv if a != "--debug"]
    try:
        parser = build_parser()
        args = parser.parse_args(_join_negative_values(argv))
    except CLIError as exc:
        sys.stderr.write(f"{PROG}: error: {_one_line(exc)}\n")
        return 2
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0)
    except Exception as exc:  # noqa: BLE001 - a subcommand module that fails to load is a bug too
        return _bug(exc, debug)
    return _run(args, debug)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
