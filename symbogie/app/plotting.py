"""Figures: the paper's Fig. 2-4, the damping root locus, the audit, and the CLI's ``--plot`` figures.

Each ``*_figure`` function builds a complete figure (with :func:`matplotlib.pyplot.figure` and
constrained layout, so it shows inline in notebooks and keeps every label inside) from data
computed elsewhere, and returns it. Each diagram in them is drawn by the one plotting function
of that diagram in :mod:`symbogie.results` (:func:`~symbogie.results.plot_frf`,
:func:`~symbogie.results.plot_root_locus`, ...), the same the results' ``plot()`` methods call;
the ``plot_*`` functions here are those, taking the result objects. Nothing here computes
physics beyond taking magnitudes, and nothing here selects a matplotlib backend: the command
line selects ``Agg`` itself (:mod:`symbogie.app.cli`).

Units: positions [m], deflection shown in [mm] (positive downward, axis
inverted so the rail sags as it does), frequency [Hz], wheel and rail FRFs
[m/m], contact force FRFs [N/m] (all per unit roughness amplitude ``r0``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .. import results
from ..results import QUANTITIES, plot_deflection

__all__ = [
    "QUANTITIES",
    "plot_deflection",
    "plot_frf",
    "plot_poles",
    "plot_peak_tracks",
    "deflection_figure",
    "undamped_frf_figure",
    "damped_frf_figure",
    "root_locus_figure",
    "audit_figure",
    "critical_speeds_figure",
    "speed_sweep_figure",
    "parameter_label",
]


#: Field (last part of a dotted path) -> (engineering unit, factor from SI) for :func:`parameter_label`.
ENGINEERING_UNITS = {
    "support.stiffness": ("MN/m^2", 1e-6),
    "support.damping": ("kN s/m^2", 1e-3),
    "support.shear_stiffness": ("MN", 1e-6),
    "support.mass": ("kg/m", 1.0),
    "support.bending_stiffness": ("MN m^2", 1e-6),
    "rail.bending_stiffness": ("MN m^2", 1e-6),
    "rail.mass": ("kg/m", 1.0),
    "rail.shear_stiffness": ("MN", 1e-6),
    "rail.rotary_inertia": ("kg m", 1.0),
    "rail.axial_force": ("kN", 1e-3),
    "vehicle.wheel_mass": ("kg", 1.0),
    "vehicle.axle_spacing": ("m", 1.0),
    "vehicle.static_load": ("kN", 1e-3),
    "vehicle.contact_stiffness": ("GN/m", 1e-9),
    "vehicle.speed": ("m/s", 1.0),
}


def parameter_label(path: str, value: float, track=None, symbol: str | None = None) -> str:
    """A parameter a person reads: ``'ballast stiffness k2 = 70.2 MN/m^2'``, ``'wheel mass M = 2628 kg'``.

    Parameters
    ----------
    path : str
        Dotted field of the model file (``'support[2].stiffness'``, ``'vehicle.wheel_mass'``).
    value : float
        Its value in SI units (N/m^2, kg, m, ...).
    track : symbogie.model.Track, optional
        For the layer names (:meth:`~symbogie.model.Track.field_label`); without it, or for
        an unnamed layer, the path is shown.
    symbol : str, optional
        The paper's symbol (``'k2'``), shown after the name.

    Returns
    -------
    str
        Name, symbol, ``=``, the value in engineering units (3 significant digits, whole
        numbers from 1000 on) and the unit.
    """
    head, _, field = path.rpartition(".")
    base, field = head.split("[")[0], field.split("[")[0]  # 'support[2]' -> 'support', 'axle_spacing[0]' -> ...
    key = f"{base}.{field}"
    if base == "vehicle":
        name = field.replace("_", " ")
    else:
        name = track.field_label(path) if track is not None else path
    unit, factor = ENGINEERING_UNITS.get(key, ("", 1.0))
    v = float(value) * factor
    number = f"{v:.0f}" if abs(v) >= 1000 else f"{v:.3g}"
    sym = f" {symbol}" if symbol else ""
    return f"{name}{sym} = {number}{' ' + unit if unit else ''}"


def _human_name(name: str, labels) -> str:
    """``name``, or the human label of the candidate it names as ``'field = value'`` (value within 1 %)."""
    field, sep, number = name.partition(" = ")
    if sep:
        try:
            value = float(number)
        except ValueError:
            return name
        for path, v, label in labels:
            if field.strip() == path and abs(value - v) <= 1e-2 * abs(v):
                return label
    return name


def _figure(**kwargs):
    import matplotlib.pyplot as plt

    return plt.figure(**kwargs)


# -- axes-level: the diagrams of symbogie.results, taking the result objects ----------------------
def plot_frf(ax, frf_result, quantity: str = "wheel", wheels=None, label: str | None = None, **kwargs):
    """Magnitude of one FRF quantity for each wheel, log scale (paper Figs. 3-4).

    :func:`symbogie.results.plot_frf` of ``frf_result``'s grid and ``quantity``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    frf_result : symbogie.analysis.frf.FRF
        From :func:`symbogie.frf` (or anything with ``frequency_hz`` and the quantity).
    quantity : {'wheel', 'rail', 'contact_force'}
        ``z_i / r0`` [m/m], ``w_i / r0`` [m/m] or ``dQ_i / r0`` [N/m].
    wheels : sequence of int, optional
        Wheel indices (0 = leading); default all.
    label : str, optional
        Prefix of the legend entries.
    **kwargs
        Passed to :meth:`~matplotlib.axes.Axes.semilogy`.

    Returns
    -------
    matplotlib.axes.Axes
    """
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity: expected one of {', '.join(QUANTITIES)}, got {quantity!r}")
    return results.plot_frf(ax, frf_result.frequency_hz, getattr(frf_result, quantity), quantity, wheels=wheels,
                            label=label, **kwargs)


def plot_poles(ax, study, colorbar: bool = True):
    """The root locus of a damping study: :func:`symbogie.results.plot_root_locus` of its poles.

    Each pole is drawn as its track from the undamped system (scale 0, open
    circle) through the nominal damping (scale 1, filled square) to the
    largest scale; points are coloured by the damping scale.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    study : symbogie.analysis.damping.DampingStudy
        ``scales`` (n_scales,) and ``poles_hz`` (n_scales, n_poles), complex
        frequencies ``w / 2 pi`` [Hz] with ``Im > 0`` decaying (``exp(i w t)``).
    colorbar : bool
        Add a colour bar of the damping scale.

    Returns
    -------
    matplotlib.axes.Axes
    """
    return results.plot_root_locus(ax, study.scales, study.poles_hz, colorbar=colorbar)


def plot_peak_tracks(ax, study, band_hz=None):
    """Damped FRF peak frequencies of each wheel against the damping scale: :func:`symbogie.results.plot_peak_tracks`.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    study : symbogie.analysis.damping.DampingStudy
        ``study.peak_frequency_hz[k][i]`` are the peaks [Hz] of wheel ``i`` at
        ``study.scales[k]``.
    band_hz : tuple of float, optional
        ``(lo, hi)`` [Hz]: keep only peaks inside (e.g. the band of the coupled
        resonances; small ripples elsewhere are left out).

    Returns
    -------
    matplotlib.axes.Axes
    """
    return results.plot_peak_tracks(ax, study.scales, study.peak_frequency_hz, band_hz)


# -- figure-level -------------------------------------------------------------------------------
def deflection_figure(x, curves: Mapping, wheel_positions=None, title: str | None = None):
    """Paper Fig. 2 equivalent: rail deflection curves [mm] against x [m].

    Parameters
    ----------
    x : array_like
        Positions [m] relative to the leading wheel, positive ahead.
    curves : mapping of str to array_like
        Label -> deflection [m], positive downward.
    wheel_positions : sequence of float, optional
        Wheel positions [m], marked.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = _figure(figsize=(8, 4.5), layout="constrained")
    ax = fig.add_subplot()
    plot_deflection(ax, x, curves, wheel_positions)
    ax.set_title(title or "Rail deflection under the static wheel loads")
    return fig


def _short_label(quantity: str) -> str:
    """The y label of a zoom panel: the symbol and the unit (the full name is on the panel beside)."""
    full = QUANTITIES[quantity][0]
    return full[full.index("$"):]


def _zoom_panel(ax, frf_result, quantity: str, band, marks=(), title: str | None = None, mark_label=None):
    """The FRF of ``quantity`` over ``band`` [Hz] only, thin lines at ``marks`` [Hz], named above when titled."""
    from matplotlib.ticker import LogFormatter

    f = np.asarray(frf_result.frequency_hz)
    sel = (f >= band[0]) & (f <= band[1])
    values = getattr(frf_result, quantity)[sel]
    results.plot_frf(ax, f[sel], values, quantity, legend=False)
    ax.set_ylabel(_short_label(quantity))
    ax.set_xlim(*band)
    for axis_formatter in (ax.yaxis.set_major_formatter, ax.yaxis.set_minor_formatter):
        axis_formatter(LogFormatter(labelOnlyBase=False))  # '4', '6', '2e+09': no 4x10^0 in a narrow range
    marks = np.atleast_1d(np.asarray(marks, dtype=float))
    results.mark_frequencies(ax, marks, mark_label, color="0.25", ls=":", lw=0.8)
    if title is not None:
        close = marks.size > 1 and np.min(np.diff(np.sort(marks))) < 0.1 * (band[1] - band[0])
        for k, fm in enumerate(np.sort(marks)):
            ax.annotate(f"{fm:.2f}", (fm, 1.0), xycoords=("data", "axes fraction"), textcoords="offset points",
                        xytext=(0, 2 + 9 * (k % 2) * close), ha="center", va="bottom", fontsize="x-small",
                        color="0.25")
        ax.set_title(title, pad=(22 if close else 13) if marks.size else 6, fontsize="medium")
    return ax


def _zoom_span(ax, band) -> None:
    ax.axvspan(band[0], band[1], color="0.88", zorder=0, label=f"zoom {band[0]:g}-{band[1]:g} Hz (right)")


def undamped_frf_figure(
    frf_result, resonances_hz: Sequence[float] = (), paper_hz: Sequence[float] = (), title: str | None = None
):
    """Paper Fig. 3 equivalent: undamped wheel FRFs ``|z_i / r0|`` (log) with resonances marked.

    The resonances are marked by thin dotted lines, the paper's by dashed ones. When the
    computed resonances crowd into a narrow band (the printed set's three are 1.5 Hz apart), a
    second panel shows that band (:func:`symbogie.results.cluster_band`, about 64-76 Hz), each
    resonance named above it.

    Parameters
    ----------
    frf_result : symbogie.analysis.frf.FRF
        FRF of the undamped model.
    resonances_hz : sequence of float
        Computed resonances [Hz].
    paper_hz : sequence of float
        Resonances printed in the paper [Hz], for comparison.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        One axes, or the full range and the zoom.
    """
    f = np.asarray(frf_result.frequency_hz)
    band = results.cluster_band(resonances_hz, (float(f.min()), float(f.max())))
    fig = _figure(figsize=(11, 4.8) if band else (8, 4.5), layout="constrained")
    if band:
        ax, zoom = fig.subplots(1, 2, width_ratios=[1.6, 1.0])
    else:
        ax, zoom = fig.add_subplot(), None
    plot_frf(ax, frf_result, "wheel", legend=False)
    results.mark_frequencies(ax, resonances_hz, "computed resonances", "k", ":", 0.9)
    results.mark_frequencies(ax, paper_hz, "printed in the paper", "C3", "--", 0.9)
    if band:
        _zoom_span(ax, band)
        _zoom_panel(zoom, frf_result, "wheel", band, resonances_hz,
                    title="zoom: the computed resonances [Hz]")
    results.frf_legend_outside(ax, ncol=3)
    ax.set_title(title or "Undamped track: wheel response to unit roughness")
    return fig


def damped_frf_figure(frf_result, peaks_hz=None, title: str | None = None, poles_hz=None):
    """Paper Fig. 4 equivalent: damped FRFs of wheels, rail and contact forces (three log panels).

    When the poles (or, without them, the peaks) crowd into a narrow band, a second column
    shows that band (:func:`symbogie.results.cluster_band`) for each quantity, with the poles'
    ``Re p`` as thin dotted lines.

    Parameters
    ----------
    frf_result : symbogie.analysis.frf.FRF
    peaks_hz : list over wheels of array_like, optional
        Peak frequencies [Hz] of ``|z_i / r0|`` to mark in the wheel panels.
    title : str, optional
        Title of the top panel.
    poles_hz : array_like of complex, optional
        Poles of the damped system [Hz]: their ``Re p`` is marked in the zoom.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes, or three rows of the full range and the zoom.
    """
    f = np.asarray(frf_result.frequency_hz)
    marks = np.sort(np.asarray(poles_hz, dtype=complex).real) if poles_hz is not None else ()
    around = marks if len(marks) else ([] if peaks_hz is None else np.concatenate([np.atleast_1d(p) for p in peaks_hz]))
    band = results.cluster_band(around, (float(f.min()), float(f.max())))
    fig = _figure(figsize=(11, 10) if band else (8, 10), layout="constrained")
    grid = fig.subplots(3, 2 if band else 1, sharex="col", squeeze=False, width_ratios=[1.6, 1.0] if band else None)
    for row, quantity in enumerate(("wheel", "rail", "contact_force")):
        plot_frf(grid[row, 0], frf_result, quantity, legend=False)
        if band:
            _zoom_span(grid[row, 0], band)
            zoom_title = "zoom: Re p of the damped poles [Hz]" if len(marks) else f"zoom {band[0]:g}-{band[1]:g} Hz"
            _zoom_panel(grid[row, 1], frf_result, quantity, band, marks, title=zoom_title if row == 0 else None,
                        mark_label="Re p of the damped poles" if row == 0 and len(marks) else None)
        if row < 2:
            for a in grid[row]:
                a.set_xlabel("")
    if peaks_hz is not None:
        z = np.abs(frf_result.wheel)
        for a in grid[0]:
            for i, peaks in enumerate(peaks_hz):
                peaks = np.atleast_1d(np.asarray(peaks, dtype=float))
                a.plot(peaks, np.interp(peaks, f, z[:, i]), "kx", ms=7, label="peaks" if i == 0 else None)
    handles, labels = grid[0, 0].get_legend_handles_labels()
    if band:
        extra = [(h, lab) for h, lab in zip(*grid[0, 1].get_legend_handles_labels()) if lab not in labels]
        handles, labels = handles + [h for h, _ in extra], labels + [lab for _, lab in extra]
    fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), fontsize="small")
    grid[0, 0].set_title(title or "Damped track: response to unit roughness")
    return fig


def root_locus_figure(study, title: str | None = None):
    """Damping root locus: poles in the complex frequency plane, and FRF peaks against damping scale.

    Parameters
    ----------
    study : symbogie.analysis.damping.DampingStudy
        From :func:`symbogie.analysis.damping.damping_study`; poles [Hz].
    title : str, optional
        Title of the top panel.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = _figure(figsize=(8, 9), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1)
    plot_poles(ax1, study)
    ax1.set_title(title or "Coupled poles as all track dampings are scaled 0 -> 2x nominal")
    poles = np.asarray(study.poles_hz, dtype=complex).ravel()
    poles = poles[np.isfinite(poles)]
    band = (poles.real.min() - 10.0, poles.real.max() + 10.0) if poles.size else None
    plot_peak_tracks(ax2, study, band)
    where = f" within {band[0]:.0f}-{band[1]:.0f} Hz" if band else ""
    ax2.set_title(f"Damped wheel FRF peaks{where}: separate resonances merging")
    return fig


def audit_figure(audit: Mapping, frfs: Mapping | None = None):
    """The paper audit: resonances of the printed set and of each candidate vs the printed 43.1/44.2/44.9 Hz.

    Parameters
    ----------
    audit : dict
        The dict of :func:`symbogie.analysis.audit.audit`.
    frfs : mapping of str to FRF, optional
        Damped FRFs of the printed set and of the candidates (label -> FRF),
        drawn as ``|z_i / r0|`` in a second panel. A label ``'support[2].stiffness =
        7.02e+07'`` (a model-file field and a value within 1 % of a candidate's) is shown
        as that candidate's :func:`parameter_label`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..analysis.audit import PARAMETERS
    from ..model.presets import mazilu_gheti_track

    track = mazilu_gheti_track()
    printed = audit["printed"]
    rows = [("printed parameters", printed["resonances_hz"])]
    labels = []  # (field, value [SI], what a person reads: 'ballast stiffness k2 = 70.2 MN/m^2')
    for c in audit["candidates"]:
        label = parameter_label(c["parameter"], c["value"], track, PARAMETERS.get(c["parameter"]))
        labels.append((c["parameter"], float(c["value"]), label))
        rows.append((label, c["resonances_hz"]))
    n_panels = 2 if frfs else 1
    fig = _figure(figsize=(9, 3 + 0.5 * len(rows) + (4 if frfs else 0)), layout="constrained")
    axes = np.atleast_1d(fig.subplots(n_panels, 1, height_ratios=[1 + 0.3 * len(rows), 3][:n_panels]))
    ax = axes[0]
    for k, (_name, res) in enumerate(rows):
        ax.plot(res, [k] * len(res), "o", color="k" if k == 0 else f"C{k % 10}")
    results.mark_frequencies(ax, printed["paper_resonances_hz"], "printed in the paper", "C3", "--", 0.9)
    ax.set_yticks(range(len(rows)), [name for name, _ in rows])
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.set_xlabel("undamped resonance frequency [Hz]")
    ax.set_title("Which single parameter change gives the paper's printed resonances?")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize="small")
    if frfs:
        ax = axes[1]
        for k, (name, r) in enumerate(frfs.items()):
            for i in range(np.shape(r.wheel)[1]):
                plot_frf(ax, r, "wheel", wheels=[i], label=_human_name(name, labels), legend=False,
                         color=f"C{k % 10}", lw=1.0, ls=["-", "--", ":"][i % 3])
        results.mark_frequencies(ax, printed["paper_resonances_hz"], None, "C3", "--", 0.9)
        ax.set_title("Damped wheel FRFs (nominal damping)")
        ax.legend(fontsize="x-small", ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.14))  # below: covers no curve
    return fig


def critical_speeds_figure(branches, critical, phase_speeds=None):
    """``symbogie critical --plot``: the dispersion branches with the kinematic lines, beside the phase speeds.

    Parameters
    ----------
    branches : symbogie.analysis.dispersion.Dispersion
        The branches on a linear wavenumber grid around the critical wavenumbers.
    critical : symbogie.analysis.dispersion.CriticalSpeeds
        The critical speeds [m/s], marked on both panels.
    phase_speeds : symbogie.analysis.dispersion.Dispersion, optional
        The branches on a logarithmic grid, for the phase-speed curves.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = _figure(figsize=(13, 4.8), layout="constrained")
    a, b = fig.subplots(1, 2)
    branches.plot(ax=a, speeds=list(np.asarray(critical)))
    if len(critical):
        a.plot(critical.wavenumber, critical.frequency_hz, "o", color="C3")
    results.plot_phase_speeds(b, critical, phase_speeds)
    return fig


def speed_sweep_figure(sweep):
    """``symbogie sweep-speed --plot``: the amplification against speed (and the undamped resonances beside).

    Parameters
    ----------
    sweep : symbogie.analysis.dispersion.SpeedSweep

    Returns
    -------
    matplotlib.figure.Figure
    """
    two = sweep.resonance_hz is not None
    fig = _figure(figsize=(12, 4.8) if two else (7, 4.8), layout="constrained")
    sweep.plot(ax=list(fig.subplots(1, 2)) if two else fig.add_subplot())
    return fig
