"""``symbogie sleepers MODEL``: sleeper passing, the pinned-pinned frequency and the stop bands of a discrete track.

For a vehicle on a track on discrete supports (a ``spacing`` ``d``; values per support): the
contact-force harmonics of each wheel on a smooth rail (:func:`symbogie.periodic.sleeper_passing`,
docs/periodic.md, :eq:`eq-sleeper-passing`), at the sleeper-passing frequency ``V/d`` and its
multiples, with the mean power each wheel feeds into the track; and the track's pinned-pinned
frequency and stop bands (:func:`symbogie.periodic.dispersion`). A table (the harmonics one-sided:
``P(t) = P_0 + sum_{n >= 1} 2 |P_n| cos(2 pi n V t / d + phase_n)``), ``--json``
(:meth:`symbogie.SleeperPassing.to_dict` with the track's frequencies), ``--csv`` (the two-sided
harmonics ``P_n``, ``n = -H..H``) or ``--plot FILE.png``.
"""

from __future__ import annotations

import math

from ..args import LOAD_AT_HELP, MODEL_HELP, SPEED_HELP, model_from_args, parse_harmonics, parse_load_position
from ..output import Progress, format_csv, format_table, jsonable, png_path

__all__ = ["NAME", "add_parser", "run", "DEFAULT_HARMONICS", "STOP_BAND_SPAN"]

NAME = "sleepers"
#: Harmonics ``H`` by default (as :func:`symbogie.periodic.sleeper_passing`).
DEFAULT_HARMONICS = 3
#: The stop bands are listed from 0 to this multiple of the pinned-pinned frequency.
STOP_BAND_SPAN = 2.0
#: Upper end [Hz] of the stop-band scan when the rail has no pinned-pinned frequency below 1 MHz.
STOP_BAND_FALLBACK_HZ = 3000.0


def add_parser(sub, parents) -> None:
    """Add the ``sleepers`` subcommand to the argparse subparsers ``sub``.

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
        help="sleeper passing on a track with discrete supports: contact-force harmonics, pinned-pinned, stop bands",
        description="For a track on discrete supports (spacing d in [track]; the support values are per support: "
        "stiffness [N/m], damping [N s/m], mass [kg]): the contact-force harmonics of each wheel rolling at "
        "V [m/s] over a smooth rail (parametric excitation at the sleeper-passing frequency V/d [Hz] and its "
        "multiples, by harmonic balance over n = -H..H), the mean power each wheel feeds into the track, and the "
        "track's pinned-pinned frequency and stop bands (undamped, from 0 to twice the pinned-pinned frequency). "
        "Table: one-sided amplitudes 2|P_n| [N] and phases; --csv: the two-sided P_n [N]; --json: everything.",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--speed", metavar="V", help=SPEED_HELP + "; > 0")
    p.add_argument("--harmonics", metavar="H", help=f"harmonics n = -H..H, 1 <= H <= 16 (default {DEFAULT_HARMONICS})")
    p.add_argument("--load-at", dest="load_at", metavar="X0", help=LOAD_AT_HELP)
    p.add_argument("--plot", metavar="FILE.png", help="draw the harmonics and the rail deflection over a bay (PNG)")


def run(args) -> str:
    """The sleeper-passing harmonics and the track's frequencies, as a table, CSV or JSON.

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``speed``, ``harmonics``, ``load_at``, ``json``, ``csv``, ``plot``, ``progress``.

    Returns
    -------
    str
        The table, the CSV of the two-sided harmonics, or the JSON.

    Raises
    ------
    ValueError
        For a continuous track, ``V <= 0`` or beyond the speed limit, a bad ``--harmonics``, ``--load-at``
        or ``--plot``, naming the flag (checked before anything is computed or written).
    """
    import json

    from ...analysis.periodic.stationary import pinned_pinned_frequency, stop_bands
    from ...face import is_discrete
    from ...periodic import sleeper_passing

    model = model_from_args(args)
    if not is_discrete(model):
        raise ValueError(f"MODEL: sleeper passing needs a track on discrete supports (spacing = d in [track], e.g. the "
                         f"preset ballasted-sleepers); {args.model} is continuous")
    if model.speed <= 0:
        field = "--speed" if args.speed is not None else "vehicle.speed"
        raise ValueError(f"{field}: sleeper passing needs a moving vehicle (V > 0 [m/s], travel in +x), "
                         f"got {model.speed!r}")
    H = DEFAULT_HARMONICS if args.harmonics is None else parse_harmonics(args.harmonics)
    x0 = parse_load_position(args)
    plot = png_path(args.plot)
    with Progress(3 if plot else 2, args.progress) as bar:
        bar.step("sleeper passing")
        r = sleeper_passing(model, harmonics=H, load_position=x0)
        bar.step("pinned-pinned frequency, stop bands")
        f_pp = pinned_pinned_frequency(model.track)
        fmax = STOP_BAND_SPAN * f_pp if math.isfinite(f_pp) else STOP_BAND_FALLBACK_HZ
        bands = stop_bands(model.track, fmax)
        if plot is not None:
            bar.step("plot")
            _draw(r, f_pp, plot)
    f_d = model.speed / model.track.spacing
    if args.json:
        out = {"model": args.model, "sleeper_passing_frequency_hz": f_d, "pinned_pinned_hz": f_pp,
               "stop_bands_hz": [list(b) for b in bands], "stop_bands_up_to_hz": fmax}
        out.update(r.to_dict())
        return json.dumps(jsonable(out), indent=1) + "\n"
    if args.csv:
        return _csv(r)
    return _table(args.model, r, f_d, f_pp, bands, fmax)


def _csv(r) -> str:
    """The two-sided harmonics: ``n, frequency_hz``, then each wheel's contact force and rail displacement."""
    nw = r.contact_force.shape[0]
    header = ["n", "frequency_hz"]
    header += [f"contact_force_{i + 1}_{p}" for i in range(nw) for p in ("re", "im")]
    header += [f"rail_{i + 1}_{p}" for i in range(nw) for p in ("re", "im")]
    rows = []
    for j, n in enumerate(r.harmonics):
        row = [str(int(n)), float(r.frequency_hz[j])]
        row += [v for i in range(nw) for v in (r.contact_force[i, j].real, r.contact_force[i, j].imag)]
        row += [v for i in range(nw) for v in (r.rail[i, j].real, r.rail[i, j].imag)]
        rows.append(row)
    return format_csv(header, rows)


def _table(name, r, f_d, f_pp, bands, fmax) -> str:
    """The text report: the track's frequencies, then the one-sided harmonics per wheel and the mean power."""
    import numpy as np

    H = (len(r.harmonics) - 1) // 2
    nw = r.contact_force.shape[0]
    band_text = ", ".join(f"{a:.6g}-{b:.6g}" for a, b in bands) or "none"
    lines = [
        f"Sleeper passing of {name}: V = {r.speed:g} m/s over supports every {r.spacing:g} m (values per support), "
        f"leading wheel at x0 = {r.load_position:g} m at t = 0",
        f"  sleeper-passing frequency V/d = {f_d:.6g} Hz",
        f"  pinned-pinned frequency {f_pp:.6g} Hz",
        f"  stop bands of the undamped track [Hz] (up to {fmax:.6g} Hz): {band_text}",
        f"  harmonic balance, n = -{H}..{H} reported; change with one harmonic fewer: {r.truncation_change:.2g}",
        "Contact force P_i(t) = P_i0 + sum_{n>=1} 2|P_in| cos(2 pi n V t/d + phase_in) (n = 0: the static load):",
    ]
    header = ["n", "f [Hz]"] + [h for i in range(nw) for h in (f"2|P{i + 1}n| [N]", f"phase{i + 1} [deg]")]
    rows = []
    for n in range(H + 1):
        P = r.contact_force[:, H + n]
        amp = np.abs(P) if n == 0 else 2.0 * np.abs(P)
        rows.append([str(n), n * f_d] + [v for i in range(nw) for v in (amp[i], np.degrees(np.angle(P[i])))])
    lines.append(format_table(header, rows, fmt="{:.6g}").rstrip())
    power = ", ".join(f"wheel {i + 1} {p:.6g}" for i, p in enumerate(r.mean_power))
    lines.append(f"Mean power into the track [W]: {power}; total {float(np.sum(r.mean_power)):.6g}")
    return "\n".join(lines) + "\n"


def _draw(r, f_pp, plot) -> None:
    """The one-sided contact-force harmonics per wheel, and the rail deflection over one bay, to ``plot``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from ..output import save_png

    H = (len(r.harmonics) - 1) // 2
    nw = r.contact_force.shape[0]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
    n = np.arange(1, H + 1)
    width = 0.8 / nw
    for i in range(nw):
        a1.bar(n + (i - (nw - 1) / 2) * width, 2.0 * np.abs(r.contact_force[i, H + 1:]), width, label=f"wheel {i + 1}")
    a1.set_yscale("log")
    a1.set_xticks(n, [f"{k}\n{k * r.speed / r.spacing:.4g} Hz" for k in n])
    a1.set_xlabel("harmonic n, frequency n V/d")
    a1.set_ylabel("contact force amplitude 2|P_n| [N]")
    a1.set_title(f"sleeper passing, V = {r.speed:g} m/s, d = {r.spacing:g} m (pinned-pinned {f_pp:.4g} Hz)")
    a1.legend(loc="best", fontsize="small")
    r.plot(ax=a2)
    save_png(fig, plot)
