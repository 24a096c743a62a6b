"""``symbogie critical MODEL [--json] [--plot FILE.png]``: the critical speeds of the model's track.

The interior minima of the phase speed of each free-wave branch of the
undamped track at rest (:func:`symbogie.critical_speeds`, docs/speed.md,
:eq:`eq-critical-speed`): speed [m/s], wavenumber [1/m] and frequency [Hz] of the wave the
kinematic line ``Om = V q`` touches, and a note when a flat branch (a mass
layer without bending stiffness) makes the undamped track radiate at any
speed. ``--json`` prints :meth:`symbogie.CriticalSpeeds.to_dict`; ``--plot``
draws the dispersion branches with the kinematic lines of the critical speeds
and the phase speeds (written atomically).
"""

from __future__ import annotations

from ..args import MODEL_HELP
from ..output import Progress, format_table, jsonable, png_path

__all__ = ["NAME", "add_parser", "run"]

NAME = "critical"


def add_parser(sub, parents) -> None:
    """Add the ``critical`` subcommand to the argparse subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``symbogie`` subparsers.
    parents : dict
        Shared parent parsers of :mod:`symbogie.app.cli` (``'common'``, ``'out'`` are used).
    """
    p = sub.add_parser(
        NAME,
        parents=[parents["common"], parents["out"]],
        help="critical speeds of the track (minima of the phase speed of its free waves)",
        description="Critical speeds [m/s] of the undamped track at rest: where the kinematic line Om = V q "
        "touches a dispersion branch Om_n(q) (an interior minimum of the phase speed Om_n/q), with the "
        "wavenumber q [1/m] and frequency [Hz] of that wave. A mass layer without bending stiffness gives a "
        "flat branch: the undamped track then radiates at any speed, which is reported.",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--json", action="store_true", help="JSON output (full precision)")
    p.add_argument("--plot", metavar="FILE.png", help="draw the dispersion branches and phase speeds to FILE.png")


def run(args) -> str:
    """The critical speeds of the model's track as a table (or JSON).

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``json``, ``plot``, ``progress``.

    Returns
    -------
    str
        The table, or the JSON of :meth:`symbogie.CriticalSpeeds.to_dict`.

    Raises
    ------
    ValueError
        For a bad model, an unstable track (axial force beyond buckling), or a
        ``--plot`` path that is not a ``.png`` in an existing directory.
    """
    import json

    from ...analysis.dispersion import critical_speeds
    from ...model.io import resolve_model

    model = resolve_model(args.model)
    plot = None
    plot = png_path(getattr(args, "plot", None))
    with Progress(2 if plot else 1, args.progress) as bar:
        bar.step("critical speeds")
        c = critical_speeds(model.track)
        if plot is not None:
            bar.step("plot")
            _draw(model.track, c, plot)
    if args.json:
        return json.dumps(jsonable(c.to_dict()), indent=1)
    lines = [f"Critical speeds of the undamped track {c.signature!r} (minima of the phase speed Om_n/q):"]
    if len(c):
        rows = [[v, v * 3.6, q, f, str(int(n) + 1)] for v, q, f, n in zip(c.speed, c.wavenumber, c.frequency_hz,
                                                                          c.branch)]
        lines.append(
            format_table(["V_cr [m/s]", "V_cr [km/h]", "q [1/m]", "f [Hz]", "branch"], rows, fmt="{:.8g}").rstrip()
        )
    else:
        lines.append("  none (no branch has an interior minimum of its phase speed)")
    if c.near_tangencies:
        lines.append("Near-tangencies (shoulders of a falling phase speed; a damped track's deflection peaks near):")
        rows = [[d["speed"], d["speed"] * 3.6, d["wavenumber"], d["frequency_hz"], str(int(d["branch"]) + 1),
                 d["slope"]] for d in c.near_tangencies]
        header = ["V [m/s]", "V [km/h]", "q [1/m]", "f [Hz]", "branch", "d ln c/d ln q"]
        lines.append(format_table(header, rows, fmt="{:.6g}").rstrip())
    if c.radiates_at_any_speed:
        flat = ", ".join(str(b + 1) for b in c.flat_branches)
        lines.append(f"flat branch(es) {flat}: {c.explanation}")
    return "\n".join(lines) + "\n"


def _draw(track, c, plot) -> None:
    """Dispersion with the kinematic lines of the critical speeds, and the phase speeds, to ``plot``."""
    import matplotlib

    matplotlib.use("Agg")
    import numpy as np

    from ...analysis.dispersion import dispersion
    from ..output import save_png
    from ..plotting import critical_speeds_figure

    centre = float(np.median(c.wavenumber)) if len(c) else 1.0
    branches = dispersion(track, np.linspace(1e-3 * centre, 2.5 * centre, 500))
    phase = dispersion(track, np.logspace(np.log10(centre) - 2, np.log10(centre) + 1.5, 600))
    save_png(critical_speeds_figure(branches, c, phase), plot)
