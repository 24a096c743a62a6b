"""The ``symbogie`` command line.

Subcommands (``symbogie SUBCOMMAND --help`` for details, units included)::

    symbogie reproduce [--out DIR]                 the paper's figures, the corrected resonances, the audit
    symbogie frf MODEL [--fmin F --fmax F --n N | --freq F,F,...] [--json | --csv]
    symbogie deflection MODEL [--x X,X,...] [--speed V] [--json | --csv]
    symbogie resonances MODEL [--undamped] [--fmin F] [--fmax F] [--json]
    symbogie receptance MODEL [--freq F,F,...] [--x X,X,...] [--speed V] [--json | --csv]
    symbogie derive MODEL [--latex]
    symbogie audit [--json]

``MODEL`` is a TOML model file (keys in :mod:`symbogie.model.io`) or the name of a
preset: ``mazilu-gheti`` (the paper's printed set), ``mazilu-gheti-one-layer``,
``mazilu-gheti-three-layer``, ``two-bogies``. An existing file of that name
wins over a preset.

Bad input never gives a traceback: one line ``symbogie: error: <field>:
<message>`` on stderr and exit status 2. Output files (``--output FILE``,
``reproduce --out DIR``) are written under temporary names and renamed only
when everything succeeded, so an error leaves no partial files.
"""

from __future__ import annotations

import argparse
import csv
import io as _io
import json
import math
import os
import sys
import warnings
from pathlib import Path

from .output import AtomicFiles, Progress, jsonable

__all__ = ["main", "Progress", "AtomicFiles", "CLIError", "parse_floats"]

PROG = "symbogie"


class CLIError(Exception):
    """Bad command-line input; the message is ``<field>: <problem>``."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (raised, printed by :func:`main`)."""

    def error(self, message):  # noqa: D401 - argparse API
        raise CLIError(message)


def _emit(text: str, output) -> None:
    """Print ``text`` or write it atomically to ``output`` (a path)."""
    if output is None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
        return
    p = Path(output)
    if p.is_dir():
        raise ValueError(f"--output: is a directory: {str(p)!r}")
    with AtomicFiles(p.parent, field="--output", create=False) as files:
        files.write_text(p.name, text if text.endswith("\n") else text + "\n")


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


def _number(field: str, text: str) -> float:
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{field}: must be finite, got {text!r}")
    return v


def _count(field: str, text: str) -> int:
    try:
        n = int(text)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: expected a whole number, got {text!r}") from None
    if n < 1:
        raise ValueError(f"{field}: must be >= 1, got {n}")
    return n


def _model(args):
    from ..model.io import resolve_model

    model = resolve_model(args.model)
    if getattr(args, "speed", None) is not None:
        model = model.with_speed(_number("--speed", args.speed))
    return model


def _frequencies(args, default=(1.0, 200.0, 400)):
    import numpy as np

    from ..numeric.receptance import as_frequencies

    if args.freq is not None:
        if any(v is not None for v in (args.fmin, args.fmax, args.n)):
            raise ValueError("--freq: give either --freq or --fmin/--fmax/--n, not both")
        return as_frequencies(_nonnegative("--freq", parse_floats("--freq", args.freq, "Hz"), "Hz"), name="--freq")
    fmin = default[0] if args.fmin is None else _number("--fmin", args.fmin)
    fmax = default[1] if args.fmax is None else _number("--fmax", args.fmax)
    n = default[2] if args.n is None else _count("--n", args.n)
    if fmin < 0:
        raise ValueError(f"--fmin: must be >= 0 [Hz], got {fmin!r}")
    if fmax <= fmin:
        raise ValueError(f"--fmax: must be > --fmin ({fmin!r} Hz), got {fmax!r}")
    return np.linspace(fmin, fmax, n)


def _r(v) -> str:
    """Full-precision text of a float (round-trips exactly)."""
    return repr(float(v))


def _csv(header, rows) -> str:
    buf = _io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for row in rows:
        w.writerow([_r(v) if not isinstance(v, str) else v for v in row])
    return buf.getvalue()


def _table(header, rows, fmt="{:.6g}") -> str:
    cells = [[h for h in header]] + [[fmt.format(v) if not isinstance(v, str) else v for v in row] for row in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
    lines = ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines) + "\n"


def _complex_json(a) -> dict:
    import numpy as np

    a = np.asarray(a)
    return {"real": a.real.tolist(), "imag": a.imag.tolist()}


# -- subcommands -------------------------------------------------------------------------------------
def cmd_frf(args) -> str:
    import numpy as np

    from ..analysis.bogie import frf

    model = _model(args)
    f = _frequencies(args)
    with Progress(1, args.progress) as bar:
        bar.step(f"FRF at {f.size} frequencies, {model.vehicle.n_wheels} wheels")
        r = frf(model, f)
    n = model.vehicle.n_wheels
    names = ("wheel", "rail", "contact_force")
    if args.json:
        out = {
            "speed_m_per_s": model.speed,
            "n_wheels": n,
            "units": {"frequency_hz": "Hz", "wheel": "m/m", "rail": "m/m", "contact_force": "N/m"},
            "frequency_hz": r.frequency_hz.tolist(),
        }
        for q in names:
            out[q] = _complex_json(getattr(r, q))
        return json.dumps(out, indent=1)
    if args.csv:
        header = ["frequency_hz"] + [f"{q}_{i + 1}_{part}" for q in names for i in range(n) for part in ("re", "im")]
        rows = []
        for k, fk in enumerate(r.frequency_hz):
            row = [fk]
            for q in names:
                for i in range(n):
                    v = getattr(r, q)[k, i]
                    row += [v.real, v.imag]
            rows.append(row)
        return _csv(header, rows)
    header = ["f [Hz]"] + [f"|z{i + 1}/r0| [m/m]" for i in range(n)] + [f"|dQ{i + 1}/r0| [N/m]" for i in range(n)]
    rows = [[fk, *np.abs(r.wheel[k]), *np.abs(r.contact_force[k])] for k, fk in enumerate(r.frequency_hz)]
    return _table(header, rows)


def _positions(args, model):
    import numpy as np

    from ..numeric.receptance import as_positions

    if args.x is not None:
        return as_positions(parse_floats("--x", args.x, "m"), name="--x")
    rear = -model.vehicle.offsets[-1]
    return np.linspace(rear - 8.0, 8.0, 161)


def cmd_deflection(args) -> str:
    from ..analysis.bogie import deflection

    model = _model(args)
    x = _positions(args, model)
    with Progress(1, args.progress) as bar:
        bar.step("deflection")
        w = deflection(model, x)
    if args.json:
        return json.dumps(
            {"speed_m_per_s": model.speed, "x_m": x.tolist(), "deflection_m": w.tolist()},
            indent=1,
        )
    if args.csv:
        return _csv(["x_m", "deflection_m"], zip(x, w))
    return _table(["x [m]", "w [m]"], zip(x, w))


def cmd_receptance(args) -> str:

    from ..numeric.receptance import as_frequencies, as_positions, receptance

    model = _model(args)
    f = as_frequencies(_nonnegative("--freq", parse_floats("--freq", args.freq, "Hz"), "Hz"), name="--freq")
    x = as_positions(parse_floats("--x", args.x, "m"), name="--x")
    with Progress(1, args.progress) as bar:
        bar.step("receptance")
        G = receptance(model, f, x)
    if args.json:
        return json.dumps(
            {
                "speed_m_per_s": model.speed,
                "frequency_hz": f.tolist(),
                "x_m": x.tolist(),
                "units": {"receptance": "m/N"},
                "receptance": _complex_json(G),
            },
            indent=1,
        )
    rows = [(fk, xj, G[k, j].real, G[k, j].imag) for k, fk in enumerate(f) for j, xj in enumerate(x)]
    if args.csv:
        return _csv(["frequency_hz", "x_m", "receptance_re", "receptance_im"], rows)
    return _table(
        ["f [Hz]", "x [m]", "|G| [m/N]", "phase [deg]"],
        [(fk, xj, abs(complex(re, im)), math.degrees(math.atan2(im, re))) for fk, xj, re, im in rows],
    )


def cmd_resonances(args) -> str:
    import numpy as np

    from ..analysis.resonance import resonances

    model = _model(args)
    fmin = _number("--fmin", args.fmin)
    fmax = _number("--fmax", args.fmax)
    if fmin <= 0:
        raise ValueError(f"--fmin: must be > 0 [Hz], got {fmin!r}")
    if fmax <= fmin:
        raise ValueError(f"--fmax: must be > --fmin ({fmin!r} Hz), got {fmax!r}")
    with Progress(1, args.progress) as bar:
        bar.step("resonances")
        res = resonances(model, undamped=args.undamped, fmax=fmax, fmin=fmin)
    if args.json:
        return json.dumps(jsonable(res.to_dict()), indent=1)
    kind = "undamped" if args.undamped else "damped"
    lines = [f"Resonances of the {kind} coupled system, {fmin:g}-{fmax:g} Hz (V = {model.speed:g} m/s):"]
    if len(res.frequency_hz):
        lines.append(_table(["f [Hz]"], [[f] for f in res.frequency_hz], fmt="{:.4f}").rstrip())
    else:
        lines.append("  none")
    poles = np.asarray(res.poles_hz)
    if poles.size:
        lines.append("Poles f = w / 2 pi [Hz] (Im > 0 decaying) and damping ratios:")
        lines.append(
            _table(
                ["Re f [Hz]", "Im f [Hz]", "damping ratio"],
                [[p.real, p.imag, z] for p, z in zip(poles, np.asarray(res.damping_ratio))],
                fmt="{:.6g}",
            ).rstrip()
        )
    for s in res.suppressed:
        p = complex(s["pole_hz"]) if not isinstance(s["pole_hz"], dict) else complex(**s["pole_hz"])
        lines.append(f"suppressed: pole {p.real:.4f}{p.imag:+.4f}i Hz: {s['reason']}")
    return "\n".join(lines) + "\n"


def cmd_derive(args) -> str:
    from ..symbolic import derive

    model = _model(args)
    with Progress(1, args.progress) as bar:
        bar.step(f"deriving chain {model.track.topology}")
        d = derive(model.track)
        import sympy as sp

        from ..symbolic.derivation import D, lam

        if args.latex:
            return d.latex()
        L = d.operator.subs(lam, D)
        lines = [
            f"Support chain {d.topology!r} (S spring, M mass, from the rail down); parameters "
            + ", ".join(
                f"{s} = {v:g}" for s, v in zip(model.track.parameter_symbols(), model.track.parameter_values())
            ),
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


def build_parser() -> argparse.ArgumentParser:
    common = _Parser(add_help=False)
    common.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress bar on stderr (default: only if stderr is a terminal)",
    )

    out = _Parser(add_help=False)
    out.add_argument("--output", "-o", metavar="FILE", help="write to FILE (atomically) instead of stdout")

    parser = _Parser(
        prog=PROG,
        description="Vertical dynamics of a railway bogie moving on a track (moving-frame Green's functions). "
        "SI units throughout: frequencies [Hz], positions [m], speeds [m/s].",
        epilog="Run 'symbogie reproduce' to reproduce the paper; 'symbogie SUBCOMMAND --help' for details.",
    )
    from .. import __version__

    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="SUBCOMMAND", parser_class=_Parser)
    sub.required = True

    p = sub.add_parser(
        "reproduce",
        parents=[common],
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

    fmt = _Parser(add_help=False)
    g = fmt.add_mutually_exclusive_group()
    g.add_argument("--json", action="store_true", help="JSON output (full precision)")
    g.add_argument("--csv", action="store_true", help="CSV output (full precision)")

    p = sub.add_parser(
        "frf",
        parents=[common, fmt, out],
        help="FRFs of wheels, rail and contact forces to harmonic roughness",
        description="Frequency response per unit roughness amplitude r0 (phase zero at the leading wheel): "
        "wheel z_i/r0 [m/m], rail w_i/r0 [m/m], contact force dQ_i/r0 [N/m], wheels leading first. "
        "Needs speed V > 0 (a moving roughness). Table: magnitudes; --json/--csv: real and imaginary parts.",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--fmin", metavar="F", help="lowest frequency [Hz], >= 0 (default 1)")
    p.add_argument("--fmax", metavar="F", help="highest frequency [Hz] (default 200)")
    p.add_argument("--n", metavar="N", help="number of frequencies, evenly spaced (default 400)")
    p.add_argument(
        "--freq", metavar="F,F,...", help="explicit frequencies [Hz], >= 0 (use --freq=... for a leading '-')"
    )
    p.add_argument("--speed", metavar="V", help="override the model's speed V [m/s]")
    p.set_defaults(func=cmd_frf)

    p = sub.add_parser(
        "deflection",
        parents=[common, fmt, out],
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
    p.add_argument("--speed", metavar="V", help="override the model's speed V [m/s] (0 = static)")
    p.set_defaults(func=cmd_deflection)

    p = sub.add_parser(
        "resonances",
        parents=[common, out],
        help="resonances and poles of the coupled wheel-track system",
        description="Resonance frequencies [Hz] of the coupled system (root finding to 1e-4 Hz), its poles "
        "f = w / 2 pi [Hz] (Im > 0 decaying) and damping ratios; poles removed by radiation are reported.",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--undamped", action="store_true", help="set every track damping to zero first")
    p.add_argument("--fmin", default="5", metavar="F", help="lowest frequency searched [Hz] (default 5)")
    p.add_argument("--fmax", default="200", metavar="F", help="highest frequency searched [Hz] (default 200)")
    p.add_argument("--json", action="store_true", help="JSON output (full precision)")
    p.add_argument("--speed", metavar="V", help="override the model's speed V [m/s]")
    p.set_defaults(func=cmd_resonances)

    p = sub.add_parser(
        "receptance",
        parents=[common, fmt, out],
        help="moving-frame rail receptance G(x) of the track",
        description="Rail receptance G [m/N] at receivers x [m] (positive ahead) for a unit harmonic load "
        "exp(i w t) at x = 0 moving with the frame at speed V [m/s]; V = 0 gives the stationary receptance.",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--freq", default="100", metavar="F,F,...", help="frequencies [Hz], >= 0 (default 100)")
    p.add_argument("--x", default="0", metavar="X,X,...", help="receiver positions [m] (default 0)")
    p.add_argument("--speed", metavar="V", help="override the model's speed V [m/s]")
    p.set_defaults(func=cmd_receptance)

    p = sub.add_parser(
        "derive",
        parents=[common],
        help="print the symbolic operators L and P(lambda) of the model's track",
        description="SymPy derivation for the model's support chain: the operator matrix L(D; omega, V) "
        "(D = d/dx in the moving frame, omega [rad/s], V [m/s]), P(lambda) = det L and the rail "
        "cofactor N(lambda).",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--latex", action="store_true", help="every step of the derivation as LaTeX")
    p.set_defaults(func=cmd_derive)

    p = sub.add_parser(
        "audit",
        parents=[common, out],
        help="which single printed parameter gives the paper's printed resonances?",
        description="The paper's printed parameters do not give its printed resonances 43.1/44.2/44.9 Hz. "
        "Lists the true resonances [Hz] of the printed set and every single-parameter change that gives "
        "the printed ones within 0.2 Hz, and whether it also gives one merged damped peak.",
    )
    p.add_argument("--json", action="store_true", help="exactly the JSON of symbogie.analysis.audit.audit()")
    p.set_defaults(func=cmd_audit)

    from . import commands  # subcommands in their own modules (symbogie.app.commands)

    parents = {"common": common, "fmt": fmt, "out": out}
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


def main(argv=None) -> int:
    """Run the ``symbogie`` command line.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0 success, 2 bad input (one line ``symbogie: error: ...``
        on stderr, no output files), 130 interrupted.
    """
    parser = build_parser()
    argv = _join_negative_values(list(sys.argv[1:] if argv is None else argv))
    try:
        args = parser.parse_args(argv)
    except CLIError as exc:
        sys.stderr.write(f"{PROG}: error: {_one_line(exc)}\n")
        return 2
    except SystemExit as exc:  # --help
        return int(exc.code or 0)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            text = args.func(args)
        output = getattr(args, "output", None)
        _emit(text, output)
        # numerical notes of the computation, one line each (after the output, never a traceback)
        seen = set()
        for w in caught:
            line = f"{PROG}: warning: {_one_line(w.message)}"
            if line not in seen:
                seen.add(line)
                sys.stderr.write(line + "\n")
    except (ValueError, CLIError) as exc:
        sys.stderr.write(f"{PROG}: error: {_one_line(exc)}\n")
        return 2
    except OSError as exc:
        where = exc.filename if exc.filename else "output"
        sys.stderr.write(f"{PROG}: error: {where}: {_one_line(exc.strerror or exc)}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"{PROG}: interrupted\n")
        return 130
    except BrokenPipeError:  # e.g. piped into `head`: stop quietly
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 0
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
