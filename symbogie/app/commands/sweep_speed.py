"""``symbogie sweep-speed MODEL``: the dead-load deflection, amplification and resonances against speed.

``symbogie sweep-speed MODEL --vmax V [--vmin V --n N] [--resonances] [--csv | --json] [--plot FILE.png]``.

Dead-load deflection of the model's vehicle against speed
(:func:`symbogie.speed_sweep`): the largest deflection [m] and where it is,
the deflection under each wheel, the dynamic amplification factor against
``V = 0`` [-], and (with ``--resonances``) the undamped resonances [Hz]
of the coupled system at each speed, with the track's critical speeds. The
plot goes to ``--plot`` (written atomically: nothing is left on an error).
"""

from __future__ import annotations

from ..args import MODEL_HELP, parse_count, parse_number
from ..output import Progress, format_csv, format_table, jsonable, png_path, save_png

__all__ = ["NAME", "add_parser", "run"]

NAME = "sweep-speed"
#: Most speeds one ``sweep-speed`` computes (a bounded run: ~10 s without resonances).
SPEEDS_MAX = 10_000


def add_parser(sub, parents) -> None:
    """Add the ``sweep-speed`` subcommand to the argparse subparsers ``sub``.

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
        help="dead-load deflection, amplification and resonances against speed",
        description="Sweep the speed V [m/s] from --vmin to --vmax (--n evenly spaced speeds): the largest "
        "dead-load rail deflection [m] and its position [m] (relative to the leading wheel, negative behind), "
        "the deflection under each wheel [m], the dynamic amplification factor against V = 0 [-] and the "
        "undamped resonances [Hz] of the coupled system; the track's critical speeds are reported. An "
        "undamped track at exactly a critical speed is refused (infinite static response).",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--vmax", required=True, metavar="V", help="highest speed [m/s]")
    p.add_argument("--vmin", default="0", metavar="V", help="lowest speed [m/s] (default 0)")
    p.add_argument("--n", default="41", metavar="N", help="number of speeds, evenly spaced (default 41)")
    p.add_argument("--fmax", default="200", metavar="F", help="highest resonance searched [Hz] (default 200)")
    p.add_argument(
        "--resonances",
        action="store_true",
        help="also the undamped resonances at each speed (slower)",
    )
    p.add_argument("--plot", metavar="FILE.png", help="draw the amplification (and resonances) to FILE.png")


def _speeds(args):
    import numpy as np

    vmin = parse_number("--vmin", args.vmin)
    vmax = parse_number("--vmax", args.vmax)
    n = parse_count("--n", args.n)
    if n > SPEEDS_MAX:
        raise ValueError(
            f"--n: {n} speeds is more than the {SPEEDS_MAX} a sweep computes in bounded time and memory "
            "(about 1 ms and 3 kB per speed); narrow --vmin..--vmax or use fewer speeds"
        )
    if vmax <= vmin:
        raise ValueError(f"--vmax: must be > --vmin ({vmin!r} m/s), got {vmax!r}")
    return np.linspace(vmin, vmax, n)


def run(args) -> str:
    """The sweep as a table, CSV or JSON; the figure to ``--plot``.

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``vmin``, ``vmax``, ``n``, ``fmax``, ``resonances``, ``plot``, ``json``, ``csv``, ``progress``.

    Returns
    -------
    str
        The table (``V``, peak, its position, DAF, resonances), the CSV of the
        same, or the JSON of :meth:`symbogie.SpeedSweep.to_dict` without the profiles.

    Raises
    ------
    ValueError
        For a bad model or option, a ``--plot`` path that is not a writable
        ``.png``, or an undamped track at exactly a critical speed.
    """
    import json

    from ...analysis.dispersion import speed_sweep
    from ...model.io import resolve_model

    model = resolve_model(args.model)
    V = _speeds(args)
    fmax = parse_number("--fmax", args.fmax)
    plot = png_path(args.plot)
    with Progress(2 if plot else 1, args.progress) as bar:
        bar.step(f"speed sweep, {V.size} speeds" + (" with resonances" if args.resonances else ""))
        s = speed_sweep(model, V, resonances=args.resonances, fmax=fmax)
        if plot is not None:
            bar.step("plot")
            import matplotlib

            matplotlib.use("Agg")
            from ..plotting import speed_sweep_figure

            save_png(speed_sweep_figure(s), plot)
    n_w = s.wheel_deflection.shape[1]
    if args.json:
        return json.dumps(jsonable(s.to_dict(profiles=False)), indent=1)
    res = s.resonance_hz
    if args.csv:
        header = ["speed_m_per_s", "peak_m", "peak_position_m", "amplification"]
        header += [f"wheel_{i + 1}_deflection_m" for i in range(n_w)]
        rows = [[v, p, x, a, *w] for v, p, x, a, w in zip(s.speed, s.peak, s.peak_position, s.amplification,
                                                          s.wheel_deflection)]
        if res is not None:
            header.append("resonances_hz")
            rows = [r + [" ".join(repr(float(f)) for f in fr)] for r, fr in zip(rows, res)]
        return format_csv(header, rows)
    crit = ", ".join(f"{v:.6g}" for v in s.critical_speeds.speed) or "none"
    lines = [f"Dead-load deflection against speed; critical speeds of the track: {crit} m/s"]
    header = ["V [m/s]", "peak [m]", "at x [m]", "DAF [-]"]
    rows = [[v, p, x, a] for v, p, x, a in zip(s.speed, s.peak, s.peak_position, s.amplification)]
    if res is not None:
        header.append("undamped resonances [Hz]")
        rows = [r + [" ".join(f"{f:.2f}" for f in fr) or "-"] for r, fr in zip(rows, res)]
    lines.append(format_table(header, rows).rstrip())
    if s.critical_speeds.radiates_at_any_speed:
        lines.append(f"note: {s.critical_speeds.explanation}")
    if plot is not None:
        lines.append(f"plot: {plot}")
    return "\n".join(lines) + "\n"
