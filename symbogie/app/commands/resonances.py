"""``symbogie resonances MODEL``: the resonances and poles of the coupled wheel-track system.

Resonance frequencies [Hz] found by root finding, the poles ``f = w / 2 pi`` [Hz] with their
damping ratios and mode labels, and the poles removed by radiation
(:func:`symbogie.analysis.resonance.resonances`); a band whose search would not fit the
memory budget is refused up front (:func:`symbogie.analysis.tolerance.check_resonance_search`).
"""

from __future__ import annotations

from ..args import MODEL_HELP, SPEED_HELP, model_from_args, parse_number
from ..output import Progress, format_table, result_dict

__all__ = ["NAME", "add_parser", "run"]

NAME = "resonances"


def add_parser(sub, parents) -> None:
    """Add the ``resonances`` subcommand to the argparse subparsers ``sub``.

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
        help="resonances and poles of the coupled wheel-track system",
        description="Resonance frequencies [Hz] of the coupled system (root finding to 1e-4 Hz), its poles "
        "f = w / 2 pi [Hz] (Im > 0 decaying) and damping ratios; poles removed by radiation are reported. "
        "An imaginary part within a pole's error bound is reported as 0. A band whose search would not "
        "fit the memory budget is refused up front with the estimate.",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument(
        "--undamped",
        action="store_true",
        help="set every damping (track and suspension) to zero first; default: the model as given, damped, "
        "as symbogie.resonances(model) (the table header and the JSON field 'undamped' say which)",
    )
    p.add_argument("--fmin", default="5", metavar="F", help="lowest frequency searched [Hz] (default 5)")
    p.add_argument("--fmax", default="200", metavar="F", help="highest frequency searched [Hz] (default 200)")
    p.add_argument("--json", action="store_true", help="JSON output (full precision; complex numbers as [re, im])")
    p.add_argument("--speed", metavar="V", help=SPEED_HELP)


def run(args) -> str:
    """The resonances, poles and suppressed poles as text (or JSON).

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``undamped``, ``fmin``, ``fmax``, ``speed``, ``json``, ``progress``.

    Returns
    -------
    str
        The tables of resonances and poles with notes, or the JSON of
        :meth:`symbogie.analysis.resonance.Resonances.to_dict`.

    Raises
    ------
    ValueError
        For a bad model or flag, or a band whose search would not fit the memory budget.
    """
    from ...analysis.tolerance import check_resonance_search
    from ...face import is_discrete, resonances

    model = model_from_args(args)
    if is_discrete(model):
        resonances(model)  # refused on discrete supports, with the reason (docs/periodic.md)
    fmin = parse_number("--fmin", args.fmin)
    fmax = parse_number("--fmax", args.fmax)
    if fmin <= 0:
        raise ValueError(f"--fmin: must be > 0 [Hz], got {fmin!r}")
    if fmax <= fmin:
        raise ValueError(f"--fmax: must be > --fmin ({fmin!r} Hz), got {fmax!r}")
    check_resonance_search(model, fmin, fmax, name="--fmax")
    with Progress(1, args.progress) as bar:
        bar.step("resonances")
        res = resonances(model, undamped=args.undamped, fmax=fmax, fmin=fmin)
    if args.json:
        import json

        return json.dumps(result_dict(res), indent=1)
    given = "; the model as given, --undamped for the undamped system"
    other = "" if args.undamped else (given if not res.undamped else "; the model has no damping")
    lines = [f"Resonances of the {res.damping_label} coupled system, {fmin:g}-{fmax:g} Hz "
             f"(V = {model.speed:g} m/s{other}):"]
    if len(res.frequency_hz):
        header = f"f [Hz], {res.damping_label}"
        lines.append(format_table([header], [[f] for f in res.frequency_hz], fmt="{:.4f}").rstrip())
    else:
        lines.append("  none")
    lines += _pole_lines(model, res, args.undamped)
    for s in res.suppressed:
        p = complex(s["pole_hz"]) if not isinstance(s["pole_hz"], dict) else complex(**s["pole_hz"])
        mode = f" ({s['label']})" if s.get("label") else ""
        lines.append(f"suppressed: pole {p.real:.4f}{p.imag:+.4f}i Hz{mode}: {s['reason']}")
    return "\n".join(lines) + "\n"


def _pole_lines(model, res, undamped: bool) -> list:
    """The table of poles and damping ratios, and a note for each pole that grows beyond its error bound."""
    import numpy as np

    from ...analysis.tolerance import pole_error_hz

    lines = []
    poles = np.asarray(res.poles_hz)
    if poles.size:
        lines.append("Poles f = w / 2 pi [Hz] (Im > 0 decaying) and damping ratios:")
        labels = list(res.labels) or [""] * poles.size  # which bodies move most (modal participation)
        wide = max([len("mode")] + [len(lab) for lab in labels])
        labels = [lab.ljust(wide) for lab in labels]  # text reads left-aligned
        rows = [[p.real, p.imag, z, lab] for p, z, lab in zip(poles, np.asarray(res.damping_ratio), labels)]
        table = format_table(["Re f [Hz]", "Im f [Hz]", "damping ratio", "mode".ljust(wide)], rows, fmt="{:.6g}")
        lines += [line.rstrip() for line in table.rstrip().splitlines()]
        growing = poles.imag < 0
        if growing.any():
            m = model.without_damping() if undamped else model  # as resonances(undamped=True) searched
            err = pole_error_hz(m, poles[growing])
            for p, e in zip(poles[growing], err):
                lines.append(
                    f"note: pole {p.real:.6f}{p.imag:+.3g}i Hz grows (Im < 0) by more than its error bound {e:.2g} Hz"
                    " (symbogie.analysis.tolerance): a property of this model, not round-off"
                )
    return lines
