"""Figures: the paper's Fig. 2-4, the damping root locus and the audit.

Each ``plot_*`` function draws into a given matplotlib ``Axes`` and returns it;
each ``*_figure`` function builds a complete figure (with
:func:`matplotlib.pyplot.figure`, so it shows inline in notebooks) from data
computed elsewhere, and returns it. Nothing here computes physics beyond
taking magnitudes, and nothing here selects a matplotlib backend: the command
line selects ``Agg`` itself (:mod:`symbogie.app.cli`).

Units: positions [m], deflection shown in [mm] (positive downward, axis
inverted so the rail sags as it does), frequency [Hz], wheel and rail FRFs
[m/m], contact force FRFs [N/m] (all per unit roughness amplitude ``r0``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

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
    "parameter_label",
]

#: FRF quantities: attribute of :class:`symbogie.analysis.frf.FRF` -> (axis label with units, symbol).
QUANTITIES = {
    "wheel": (r"wheel $|z_i / r_0|$ [m/m]", "z"),
    "rail": (r"rail under wheel $|w_i / r_0|$ [m/m]", "w"),
    "contact_force": (r"contact force $|\Delta Q_i / r_0|$ [N/m]", r"\Delta Q"),
}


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


def _check_quantity(quantity: str) -> None:
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity: expected one of {', '.join(QUANTITIES)}, got {quantity!r}")


# -- axes-level ---------------------------------------------------------------------------------
def plot_deflection(ax, x, curves, wheel_positions=None):
    """Rail deflection under the static loads (paper Fig. 2).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x : array_like
        Positions [m] relative to the leading wheel, positive ahead.
    curves : mapping of str to array_like
        Label -> deflection ``w(x)`` [m], positive downward.
    wheel_positions : sequence of float, optional
        Wheel positions ``x_i = -a_i`` [m], marked on the axis.
    """
    x = np.asarray(x, dtype=float)
    styles = ("-", "--", "-.", ":")
    for k, (label, w) in enumerate(curves.items()):
        ax.plot(x, 1e3 * np.asarray(w, dtype=float), ls=styles[k % len(styles)], label=label)
    if wheel_positions is not None:
        for i, xi in enumerate(wheel_positions):
            ax.axvline(xi, color="0.6", lw=0.8, ls=":", label="wheel positions" if i == 0 else None)
    if not ax.yaxis_inverted():
        ax.invert_yaxis()
    ax.set_xlabel("position x relative to the leading wheel [m] (positive ahead)")
    ax.set_ylabel("rail deflection w [mm] (positive downward)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


def plot_frf(ax, frf_result, quantity: str = "wheel", wheels=None, label: str | None = None, **kwargs):
    """Magnitude of one FRF quantity for each wheel, log scale (paper Figs. 3-4).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    frf_result : symbogie.analysis.frf.FRF
        From :func:`symbogie.frf`.
    quantity : {'wheel', 'rail', 'contact_force'}
        ``z_i / r0`` [m/m], ``w_i / r0`` [m/m] or ``dQ_i / r0`` [N/m].
    wheels : sequence of int, optional
        Wheel indices (0 = leading); default all.
    label : str, optional
        Prefix of the legend entries.
    **kwargs
        Passed to :meth:`~matplotlib.axes.Axes.semilogy`.
    """
    _check_quantity(quantity)
    values = np.abs(getattr(frf_result, quantity))
    f = np.asarray(frf_result.frequency_hz)
    wheels = range(values.shape[1]) if wheels is None else wheels
    for i in wheels:
        name = f"wheel {i + 1}" if label is None else f"{label}, wheel {i + 1}"
        ax.semilogy(f, values[:, i], label=name, **kwargs)
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel(QUANTITIES[quantity][0])
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_poles(ax, study, colorbar: bool = True):
    """Poles of the coupled system in the complex frequency plane as damping is scaled.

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
    """
    scales = np.asarray(study.scales, dtype=float)
    poles = np.asarray(study.poles_hz, dtype=complex)
    if poles.ndim == 1:
        poles = poles[:, None]
    sc = None
    nominal = int(np.argmin(np.abs(scales - 1.0)))
    for j in range(poles.shape[1]):
        p = poles[:, j]
        ok = np.isfinite(p)
        ax.plot(p[ok].real, p[ok].imag, color="0.5", lw=0.8, zorder=1)
        sc = ax.scatter(
            p[ok].real, p[ok].imag, c=scales[ok], cmap="viridis", s=12, zorder=2, vmin=scales.min(), vmax=scales.max()
        )
        if ok[0]:
            ax.plot(
                p[0].real,
                p[0].imag,
                "o",
                mfc="none",
                mec="k",
                ms=8,
                zorder=3,
                label="undamped (scale 0)" if j == 0 else None,
            )
        if ok[nominal]:
            ax.plot(
                p[nominal].real,
                p[nominal].imag,
                "s",
                color="C3",
                ms=7,
                zorder=3,
                label=f"nominal damping (scale {scales[nominal]:g})" if j == 0 else None,
            )
    if colorbar and sc is not None:
        ax.figure.colorbar(sc, ax=ax, label="damping scale (x nominal track damping)")
    ax.set_xlabel("Re f_pole [Hz] (oscillation frequency)")
    ax.set_ylabel("Im f_pole [Hz] (decay rate, > 0 decaying)")
    ax.grid(True, alpha=0.3)
    # below the axes: the poles rise from the real axis into every corner of the plot
    ax.legend(fontsize="small", loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    return ax


def plot_peak_tracks(ax, study, band_hz=None):
    """Damped FRF peak frequencies of each wheel against the damping scale.

    Shows where separate resonance peaks merge into one as damping grows.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    study : symbogie.analysis.damping.DampingStudy
        ``study.peak_frequency_hz[k][i]`` are the peaks [Hz] of wheel ``i`` at
        ``study.scales[k]``.
    band_hz : tuple of float, optional
        ``(lo, hi)`` [Hz]: keep only peaks inside (e.g. the band of the coupled
        resonances; small ripples elsewhere are left out).
    """
    scales = np.asarray(study.scales, dtype=float)
    n_wheels = max((len(per) for per in study.peak_frequency_hz), default=0)
    markers = "o^sDvP*X"
    for i in range(n_wheels):
        xs, ys = [], []
        for k, per in enumerate(study.peak_frequency_hz):
            if i < len(per):
                peaks = np.atleast_1d(np.asarray(per[i], dtype=float))
                if band_hz is not None:
                    peaks = peaks[(peaks >= band_hz[0]) & (peaks <= band_hz[1])]
                xs += [scales[k]] * peaks.size
                ys += list(peaks)
        ax.plot(xs, ys, markers[i % len(markers)], ms=4, mfc="none", label=f"wheel {i + 1}")
    ax.axvline(1.0, color="C3", lw=0.8, ls="--", label="nominal damping")
    ax.set_xlabel("damping scale (x nominal track damping)")
    ax.set_ylabel("peak frequency of |z_i / r0| [Hz]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=4)  # below: covers no peak
    return ax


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


def _mark(ax, freqs, color, ls, label):
    for k, f in enumerate(freqs):
        ax.axvline(f, color=color, ls=ls, lw=0.9, label=label if k == 0 else None)


def undamped_frf_figure(
    frf_result, resonances_hz: Sequence[float] = (), paper_hz: Sequence[float] = (), title: str | None = None
):
    """Paper Fig. 3 equivalent: undamped wheel FRFs ``|z_i / r0|`` (log) with resonances marked.

    Parameters
    ----------
    frf_result : symbogie.analysis.frf.FRF
        FRF of the undamped model.
    resonances_hz : sequence of float
        Computed resonances [Hz] (solid lines).
    paper_hz : sequence of float
        Resonances printed in the paper [Hz] (dashed lines), for comparison.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = _figure(figsize=(8, 4.5), layout="constrained")
    ax = fig.add_subplot()
    plot_frf(ax, frf_result, "wheel")
    _mark(ax, resonances_hz, "k", "-", "computed resonances")
    _mark(ax, paper_hz, "C3", "--", "printed in the paper")
    ax.legend(fontsize="small")
    ax.set_title(title or "Undamped track: wheel response to unit roughness")
    return fig


def damped_frf_figure(frf_result, peaks_hz=None, title: str | None = None):
    """Paper Fig. 4 equivalent: damped FRFs of wheels, rail and contact forces (three log panels).

    Parameters
    ----------
    frf_result : symbogie.analysis.frf.FRF
    peaks_hz : list over wheels of array_like, optional
        Peak frequencies [Hz] of ``|z_i / r0|`` to mark in the wheel panel.
    title : str, optional
        Title of the top panel.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = _figure(figsize=(8, 10), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    for ax, quantity in zip(axes, ("wheel", "rail", "contact_force")):
        plot_frf(ax, frf_result, quantity)
        if ax is not axes[-1]:
            ax.set_xlabel("")
    if peaks_hz is not None:
        z = np.abs(frf_result.wheel)
        f = np.asarray(frf_result.frequency_hz)
        for i, peaks in enumerate(peaks_hz):
            peaks = np.atleast_1d(np.asarray(peaks, dtype=float))
            axes[0].plot(peaks, np.interp(peaks, f, z[:, i]), "kx", ms=7, label="peaks" if i == 0 else None)
        axes[0].legend(fontsize="small")
    axes[0].set_title(title or "Damped track: response to unit roughness")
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
    _mark(ax, printed["paper_resonances_hz"], "C3", "--", "printed in the paper")
    ax.set_yticks(range(len(rows)), [name for name, _ in rows])
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.set_xlabel("undamped resonance frequency [Hz]")
    ax.set_title("Which single parameter change gives the paper's printed resonances?")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize="small")
    if frfs:
        ax = axes[1]
        for k, (name, r) in enumerate(frfs.items()):
            z = np.abs(r.wheel)
            for i in range(z.shape[1]):
                ax.semilogy(
                    r.frequency_hz,
                    z[:, i],
                    color=f"C{k % 10}",
                    lw=1.0,
                    ls=["-", "--", ":"][i % 3],
                    label=f"{_human_name(name, labels)}, wheel {i + 1}",
                )
        _mark(ax, printed["paper_resonances_hz"], "C3", "--", None)
        ax.set_xlabel("frequency f [Hz]")
        ax.set_ylabel(QUANTITIES["wheel"][0])
        ax.set_title("Damped wheel FRFs (nominal damping)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="x-small", ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.14))  # below: covers no curve
    return fig
