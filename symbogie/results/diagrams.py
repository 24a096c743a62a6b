"""One plotting function per diagram of the result family, with one set of axis labels and units.

Every result's ``plot()`` and every figure of :mod:`symbogie.app.plotting` draws through these:
the FRF magnitude (:func:`plot_frf`), the pole map (:func:`plot_poles`, :func:`pole_axes`), the
root locus (:func:`plot_root_locus`), the damped peaks against the damping (:func:`plot_peak_tracks`),
the dead-load deflection (:func:`plot_deflection`), the receptance (:func:`plot_receptance`),
the dispersion (:func:`plot_dispersion`), the phase speeds (:func:`plot_phase_speeds`) and the
speed sweep (:func:`plot_amplification`, :func:`plot_speed_resonances`). Each draws into the
given axes (or a new figure with constrained layout) and returns them; matplotlib is imported
only inside. Nothing here computes physics beyond magnitudes.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "axes",
    "place_legend",
    "LEGEND_DROP_IN",
    "FREQUENCY_LABEL",
    "QUANTITIES",
    "POLE_LABELS",
    "frf_legend_outside",
    "plot_frf",
    "cluster_band",
    "mark_frequencies",
    "pole_axes",
    "plot_poles",
    "plot_root_locus",
    "plot_peak_tracks",
    "plot_deflection",
    "plot_receptance",
    "plot_dispersion",
    "plot_phase_speeds",
    "plot_amplification",
    "plot_speed_resonances",
]


# ------------------------------------------------------------------ figures and axes
def axes(ax=None, figsize=None, ncols: int = 1):
    """``ax``, or the axes of a new matplotlib figure with constrained layout (matplotlib imported only here).

    The constrained layout keeps every label, title and outside legend inside the figure.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; returned as they are.
    figsize : (float, float), optional
        Size [inch] of the new figure (matplotlib's default if None).
    ncols : int
        Number of axes side by side in the new figure.

    Returns
    -------
    matplotlib.axes.Axes or list of Axes
        ``ax``, or the new figure's axes (a list when ``ncols > 1``).
    """
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=figsize, layout="constrained")
    made = fig.subplots(1, ncols, squeeze=False)[0]
    return list(made) if ncols > 1 else made[0]


def _no_offset(axis) -> None:
    """Tick labels as plain numbers: no offset (``+6.85e1``) and no ``1e-7`` multiplier."""
    from matplotlib.ticker import ScalarFormatter

    fmt = ScalarFormatter(useOffset=False)
    fmt.set_scientific(False)
    axis.set_major_formatter(fmt)


def place_legend(ax, where: str = "below", ncol: int = 1, **kwargs):
    """The legend of ``ax`` outside the axes (``'below'`` or ``'right'``), where it covers no data.

    Outside only when the figure has a layout engine (constrained or tight layout, as every
    figure symbogie makes), which keeps the legend inside the figure; on axes of a figure
    without one, matplotlib's best place inside the axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    where : {'below', 'right'}
        Side of the axes.
    ncol : int
        Columns of the legend (below).
    **kwargs
        Passed to :meth:`~matplotlib.axes.Axes.legend`.

    Returns
    -------
    matplotlib.legend.Legend
    """
    from matplotlib.transforms import ScaledTranslation

    kwargs.setdefault("fontsize", "small")
    if ax.figure.get_layout_engine() is None:
        return ax.legend(**kwargs)
    if where == "right":
        return ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), **kwargs)
    below = ax.transAxes + ScaledTranslation(0.0, -LEGEND_DROP_IN, ax.figure.dpi_scale_trans)  # under the x label
    return ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=below, ncol=ncol, **kwargs)


#: How far below its axes [inch] a legend below starts: under the tick labels and the x label.
LEGEND_DROP_IN = 0.55


#: The frequency axis of every diagram against frequency.
FREQUENCY_LABEL = "frequency f [Hz]"

#: FRF quantities: attribute of an FRF -> (axis label with units, symbol).
QUANTITIES = {
    "wheel": (r"wheel $|z_i / r_0|$ [m/m]", "z"),
    "rail": (r"rail under wheel $|w_i / r_0|$ [m/m]", "w"),
    "contact_force": (r"contact force $|\Delta Q_i / r_0|$ [N/m]", r"\Delta Q"),
}


def _check_quantity(quantity: str) -> None:
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity: expected one of {', '.join(QUANTITIES)}, got {quantity!r}")


def frf_legend_outside(ax, ncol: int = 4) -> None:
    """The legend of an FRF axes below it, where it covers no curve.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    ncol : int
        Columns of the legend.
    """
    place_legend(ax, "below", ncol=ncol)


# ------------------------------------------------------------------ FRF magnitude
def plot_frf(ax, frequency_hz, response, quantity: str = "wheel", wheels=None, label: str | None = None,
             legend: bool = True, **kwargs):
    """Magnitude of one FRF quantity for each wheel against frequency, log scale (paper Figs. 3-4).

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; a new figure's axes if None.
    frequency_hz : array_like, shape (n_freq,)
        Frequencies [Hz].
    response : array_like, shape (n_freq, n_wheels)
        ``z_i / r0`` [m/m], ``w_i / r0`` [m/m] or ``dQ_i / r0`` [N/m] (complex or magnitudes).
    quantity : {'wheel', 'rail', 'contact_force'}
        Which one ``response`` is (the y label with its unit, :data:`QUANTITIES`).
    wheels : sequence of int, optional
        Wheel indices (0 = leading); default all.
    label : str, optional
        Prefix of the legend entries (``'time domain, wheel 1'``).
    legend : bool
        Draw the legend (matplotlib's best place inside the axes).
    **kwargs
        Passed to :meth:`~matplotlib.axes.Axes.semilogy`.

    Returns
    -------
    matplotlib.axes.Axes
    """
    _check_quantity(quantity)
    ax = axes(ax)
    values = np.abs(np.asarray(response))
    f = np.asarray(frequency_hz)
    wheels = range(values.shape[1]) if wheels is None else wheels
    for i in wheels:
        name = f"wheel {i + 1}" if label is None else f"{label}, wheel {i + 1}"
        ax.semilogy(f, values[:, i], label=name, **kwargs)
    ax.set_xlabel(FREQUENCY_LABEL)
    ax.set_ylabel(QUANTITIES[quantity][0])
    ax.grid(True, which="both", alpha=0.3)
    if legend:
        ax.legend(fontsize="small")
    return ax


def cluster_band(frequencies_hz, span_hz, margin_hz: float = 4.0, share: float = 0.25):
    """The band [Hz] around close resonances that a zoom shows, or None if they are not crowded.

    Parameters
    ----------
    frequencies_hz : array_like
        The resonances (or peaks) [Hz].
    span_hz : (float, float)
        The frequency axis of the full view [Hz].
    margin_hz : float
        Room on each side of the outermost resonances [Hz]; the band is rounded out to whole Hz.
    share : float
        A zoom is worth it only if the band is at most this share of the full axis.

    Returns
    -------
    (float, float) or None
    """
    f = np.asarray(frequencies_hz, dtype=float).ravel()
    f = f[np.isfinite(f)]
    if f.size < 2:
        return None
    lo, hi = math.floor(f.min() - margin_hz), math.ceil(f.max() + margin_hz)
    if hi - lo > share * (span_hz[1] - span_hz[0]):
        return None
    return float(max(lo, span_hz[0])), float(min(hi, span_hz[1]))


def mark_frequencies(ax, frequencies_hz, label: str | None = None, color="k", ls=":", lw: float = 0.8):
    """Thin vertical lines at ``frequencies_hz`` [Hz] (resonances, poles' ``Re p``), one legend entry.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    frequencies_hz : array_like
        Where [Hz].
    label : str, optional
        The legend entry of the first line.
    color, ls, lw
        Colour, line style and width [pt] of the lines (thin and dotted by default, so that they
        hide no peak).

    Returns
    -------
    matplotlib.axes.Axes
    """
    for k, f in enumerate(np.atleast_1d(np.asarray(frequencies_hz, dtype=float))):
        ax.axvline(f, color=color, ls=ls, lw=lw, label=label if k == 0 else None)
    return ax


# ------------------------------------------------------------------ pole map
#: The axes of every pole diagram: ``p = w / 2 pi`` [Hz], ``exp(i w t)`` decays for ``Im p > 0``.
POLE_LABELS = ("Re p [Hz] (frequency)", "Im p [Hz] (decay rate / 2π; > 0 decays)")


def pole_axes(ax, poles_hz=()) -> None:
    """Label a pole diagram and give its ``Im p`` axis a scale that shows a near-zero part as such.

    Plain tick labels (no offset, no ``x 1e-7`` multiplier); the ``Im p`` range reaches at least
    2 % of the largest ``|p|`` (a damping ratio of 0.02), so ``Im p ~ 1e-7`` Hz sits on the line
    ``Im p = 0`` instead of filling the axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    poles_hz : array_like of complex
        Every pole drawn [Hz] (NaN ignored).
    """
    p = np.asarray(poles_hz, dtype=complex).ravel()
    p = p[np.isfinite(p)]
    ax.set_xlabel(POLE_LABELS[0])
    ax.set_ylabel(POLE_LABELS[1])
    _no_offset(ax.yaxis)
    _no_offset(ax.xaxis)
    if p.size:
        floor = max(0.02 * float(np.max(np.abs(p))), 1e-3)
        top = max(1.15 * float(np.max(p.imag)), floor)
        bottom = min(1.15 * float(np.min(p.imag)), -0.08 * top)
        ax.set_ylim(bottom, top)
        lo, hi = float(np.min(p.real)), float(np.max(p.real))
        pad = max(0.08 * (hi - lo), 0.5)
        ax.set_xlim(lo - pad, hi + pad)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.grid(True, alpha=0.3)


def plot_poles(ax, poles_hz, labels=None, suppressed=(), title: str | None = None):
    """The poles in the complex frequency plane, numbered, each named in the legend below the axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; a new figure's axes if None.
    poles_hz : array_like of complex
        The poles ``p = w / 2 pi`` [Hz] (``Im p > 0`` decays).
    labels : sequence of str, optional
        A name for each pole (its mode), shown in the legend with ``Re p`` and the damping ratio.
    suppressed : array_like of complex
        Poles found that show no peak [Hz], drawn in grey.
    title : str, optional
        Axes title (say whether the system is damped).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes(ax, figsize=(7.5, 5.0))
    p = np.atleast_1d(np.asarray(poles_hz, dtype=complex))
    sup = np.atleast_1d(np.asarray(suppressed, dtype=complex))
    for k, pole in enumerate(p):
        zeta = pole.imag / abs(pole) if abs(pole) > 0 else 0.0
        name = f"{k + 1}: {pole.real:.4f} Hz, ζ = {zeta:.2g}"
        if labels is not None and k < len(labels) and labels[k]:
            name += f", {labels[k]}"
        ax.plot(pole.real, pole.imag, "x", ms=8, mew=2, color=f"C{k % 10}", label=name)
        ax.annotate(str(k + 1), (pole.real, pole.imag), textcoords="offset points", xytext=(5, 5),
                    fontsize="small", color=f"C{k % 10}")
    if sup.size:
        ax.plot(sup.real, sup.imag, "+", color="0.5", ms=8, label="poles without a peak (suppressed)")
    pole_axes(ax, np.concatenate([p, sup]))
    if title:
        ax.set_title(title)
    if p.size or sup.size:
        place_legend(ax, "below")
    return ax


def plot_root_locus(ax, scales, poles_hz, colorbar: bool = True):
    """Poles in the complex frequency plane as the damping is scaled: one path per pole.

    Each pole is drawn as its path from the undamped system (scale 0, open circle) through the
    nominal damping (scale 1, filled square) to the largest scale; points coloured by the scale.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; a new figure's axes if None.
    scales : array_like, shape (n_scales,)
        Damping scale factors [-].
    poles_hz : array_like of complex, shape (n_scales, n_poles)
        The poles [Hz] at each scale (NaN where a pole was lost).
    colorbar : bool
        Add a colour bar of the damping scale.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes(ax, figsize=(7.5, 5.5))
    scales = np.asarray(scales, dtype=float)
    poles = np.asarray(poles_hz, dtype=complex)
    if poles.ndim == 1:
        poles = poles[:, None]
    sc = None
    nominal = int(np.argmin(np.abs(scales - 1.0)))
    for j in range(poles.shape[1]):
        p = poles[:, j]
        ok = np.isfinite(p)
        ax.plot(p[ok].real, p[ok].imag, color="0.5", lw=0.8, zorder=1)
        sc = ax.scatter(p[ok].real, p[ok].imag, c=scales[ok], cmap="viridis", s=12, zorder=2,
                        vmin=scales.min(), vmax=scales.max())
        if ok[0]:
            ax.plot(p[0].real, p[0].imag, "o", mfc="none", mec="k", ms=8, zorder=3,
                    label="undamped (scale 0)" if j == 0 else None)
        if ok[nominal]:
            ax.plot(p[nominal].real, p[nominal].imag, "s", color="C3", ms=7, zorder=3,
                    label=f"nominal damping (scale {scales[nominal]:g})" if j == 0 else None)
    if colorbar and sc is not None:
        ax.figure.colorbar(sc, ax=ax, label="damping scale (x nominal track damping)")
    pole_axes(ax, poles)
    # below the axes: the poles rise from the real axis into every corner of the plot
    place_legend(ax, "below", ncol=2)
    return ax


def plot_peak_tracks(ax, scales, peak_frequency_hz, band_hz=None):
    """Damped FRF peak frequencies of each wheel against the damping scale (where peaks merge).

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; a new figure's axes if None.
    scales : array_like, shape (n_scales,)
        Damping scale factors [-].
    peak_frequency_hz : list (n_scales) of list (n_wheels) of array_like
        Peaks [Hz] of wheel ``i``'s ``|z_i / r0|`` at each scale.
    band_hz : (float, float), optional
        ``(lo, hi)`` [Hz]: keep only peaks inside (small ripples elsewhere are left out).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes(ax)
    scales = np.asarray(scales, dtype=float)
    n_wheels = max((len(per) for per in peak_frequency_hz), default=0)
    markers = "o^sDvP*X"
    for i in range(n_wheels):
        xs, ys = [], []
        for k, per in enumerate(peak_frequency_hz):
            if i < len(per):
                peaks = np.atleast_1d(np.asarray(per[i], dtype=float))
                if band_hz is not None:
                    peaks = peaks[(peaks >= band_hz[0]) & (peaks <= band_hz[1])]
                xs += [scales[k]] * peaks.size
                ys += list(peaks)
        ax.plot(xs, ys, markers[i % len(markers)], ms=4, mfc="none", label=f"wheel {i + 1}")
    ax.axvline(1.0, color="C3", lw=0.8, ls="--", label="nominal damping")
    ax.set_xlabel("damping scale [-] (x nominal track damping)")
    ax.set_ylabel(r"peak frequency of $|z_i / r_0|$ [Hz]")
    _no_offset(ax.yaxis)
    ax.grid(True, alpha=0.3)
    place_legend(ax, "below", ncol=4)
    return ax


# ------------------------------------------------------------------ deflection, receptance
def plot_deflection(ax, x, curves, wheel_positions=None):
    """Rail deflection under the static loads [mm] against position [m], downward drawn down (paper Fig. 2).

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; a new figure's axes if None.
    x : array_like
        Positions [m] relative to the leading wheel, positive ahead.
    curves : mapping of str to array_like
        Label -> deflection ``w(x)`` [m], positive downward.
    wheel_positions : sequence of float, optional
        Wheel positions ``x_i = -a_i`` [m], marked.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes(ax, figsize=(8, 4.5))
    x = np.asarray(x, dtype=float)
    styles = ("-", "--", "-.", ":")
    for k, (label, w) in enumerate(curves.items()):
        ax.plot(x, 1e3 * np.asarray(w, dtype=float), ls=styles[k % len(styles)], label=label)
    if wheel_positions is not None:
        for i, xi in enumerate(np.atleast_1d(wheel_positions)):
            ax.axvline(float(xi), color="0.6", lw=0.8, ls=":", label="wheel positions" if i == 0 else None)
    if not ax.yaxis_inverted():
        ax.invert_yaxis()
    ax.set_xlabel("position x relative to the leading wheel [m] (positive ahead)")
    ax.set_ylabel("rail deflection w [mm] (positive downward)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


def plot_receptance(ax, frequency_hz, receptance, x, speed=None):
    """Magnitude of the rail receptance ``|G(x)|`` [m/N] against frequency, one line per receiver.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; a new figure's axes if None.
    frequency_hz : array_like, shape (n_freq,)
        Frequencies [Hz].
    receptance : array_like of complex, shape (n_freq, n_x)
        ``G`` [m/N].
    x : array_like, shape (n_x,)
        Receiver positions [m] relative to the load.
    speed : float, optional
        ``V`` [m/s] of the load, for the title.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes(ax)
    g = np.abs(np.asarray(receptance))
    f = np.asarray(frequency_hz, dtype=float)
    for j, xj in enumerate(np.atleast_1d(x)):
        ax.semilogy(f, g[:, j], label=f"x = {float(xj):g} m")
    ax.set_xlabel(FREQUENCY_LABEL)
    ax.set_ylabel("rail receptance |G(x)| [m/N]")
    ax.grid(True, which="both", alpha=0.3)
    if speed is not None:
        ax.set_title(f"rail receptance, load moving at V = {float(speed):g} m/s")
    if g.shape[1] > 1:
        place_legend(ax, "right")
    return ax


# ------------------------------------------------------------------ dispersion, critical speeds, speed sweep
def plot_dispersion(ax, wavenumber, frequency_hz, flat, speeds=None, signature: str | None = None):
    """The branches ``f_n(q)`` [Hz] of the undamped track and, optionally, kinematic lines ``f = V q / 2 pi``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; a new figure's axes if None.
    wavenumber : array_like, shape (n_q,)
        ``q`` [1/m].
    frequency_hz : array_like, shape (n_q, n_branches)
        ``Om_n(q) / 2 pi`` [Hz].
    flat : array_like of bool, shape (n_branches,)
        The branches that flatten.
    speeds : sequence of float, optional
        Speeds ``V`` [m/s] whose kinematic lines are drawn (e.g. the critical speeds).
    signature : str, optional
        The track's signature, for the title.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes(ax, figsize=(7, 4.5))
    q = np.asarray(wavenumber, dtype=float)
    fq = np.asarray(frequency_hz, dtype=float)
    for n in range(fq.shape[1]):
        kind = "flat branch" if flat[n] else "branch"
        ax.plot(q, fq[:, n], lw=1.4, label=f"{kind} {n + 1}")
    if speeds is not None:
        top = float(np.nanmax(fq))
        for V in np.atleast_1d(np.asarray(speeds, dtype=float)):
            ax.plot(q, V * q / (2 * np.pi), "--", lw=0.9, color="0.4")
            qt = min(float(q[-1]), 2 * np.pi * top / V) if V > 0 else float(q[-1])
            ax.annotate(f"V = {V:.0f} m/s", (qt, V * qt / (2 * np.pi)), textcoords="offset points",
                        xytext=(-4, 4), ha="right", fontsize="small", color="0.3")
        ax.set_ylim(0, 1.05 * top)
    ax.set_xlabel("wavenumber q [1/m]")
    ax.set_ylabel("frequency f [Hz]")
    ax.set_title("dispersion of the undamped track" + (f" ({signature})" if signature else ""))
    place_legend(ax, "right")
    ax.grid(True, alpha=0.3)
    return ax


def plot_phase_speeds(ax, critical, curves=None):
    """Phase speeds ``Om_n / q`` [m/s] of the branches, with the critical speeds (their minima) marked.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; a new figure's axes if None.
    critical : CriticalSpeeds
        ``speed`` [m/s], ``wavenumber`` [1/m], ``branch`` and ``near_tangencies`` (the shoulders).
    curves : Dispersion, optional
        Its ``wavenumber``, ``phase_speed`` and ``flat``: the curves (else only the points).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes(ax, figsize=(7, 4.5))
    if curves is not None:
        c = curves.phase_speed
        for n in range(c.shape[1]):
            ax.loglog(curves.wavenumber, c[:, n], lw=1.3, ls=":" if curves.flat[n] else "-",
                      label=f"{'flat ' if curves.flat[n] else ''}branch {n + 1}")
    for V, q, n in zip(np.asarray(critical.speed), critical.wavenumber, critical.branch):
        ax.plot([q], [V], "o", color="C3", label=f"critical speed, branch {n + 1}")
        ax.axhline(V, color="C3", ls="--", lw=0.8)
        ax.annotate(rf"$V_{{cr}}$ = {V:.1f} m/s (branch {n + 1})", (0.02, V), xycoords=("axes fraction", "data"),
                    textcoords="offset points", xytext=(0, 3), fontsize="small", color="C3")
    for d in critical.near_tangencies:  # left below: off the falling curve of its branch
        ax.plot([d["wavenumber"]], [d["speed"]], "s", mfc="none", color="C2")
        ax.annotate(f"shoulder {d['speed']:.0f} m/s", (d["wavenumber"], d["speed"]), textcoords="offset points",
                    xytext=(-8, -12), ha="right", fontsize="small", color="C2")
    if curves is None:  # the points alone: room around them for their names
        ax.margins(0.3)
    ax.set_xlabel("wavenumber q [1/m]")
    ax.set_ylabel(r"phase speed $\Omega_n / q$ [m/s]")
    ax.set_title("critical speeds: minima of the phase speed")
    if curves is not None:
        place_legend(ax, "right")
    ax.grid(True, which="both", alpha=0.3)
    return ax


def _mark_critical(ax, speed, critical_speeds, annotate: bool) -> None:
    """Dashed lines at the critical speeds inside the swept range; those beyond it named in the legend only."""
    v = np.asarray(speed, dtype=float)
    lo, hi = float(np.min(v)), float(np.max(v))
    inside = [V for V in np.asarray(critical_speeds, dtype=float) if lo <= V <= hi + 0.1 * (hi - lo)]
    beyond = [V for V in np.asarray(critical_speeds, dtype=float) if V not in inside]
    for k, V in enumerate(inside):
        ax.axvline(V, color="C3", ls="--", lw=0.9, label="critical speed" if k == 0 else None)
        if annotate:
            ax.annotate(rf"$V_{{cr}}$ = {V:.0f} m/s", (V, 0.0), xycoords=("data", "axes fraction"),
                        textcoords="offset points", xytext=(4, 5), ha="left", fontsize="small", color="C3")
    if beyond:
        speeds = ", ".join(f"{V:.0f}" for V in beyond)
        ax.plot([], [], ls="--", color="C3", lw=0.9, label=f"critical speed {speeds} m/s (beyond the axis)")


def plot_amplification(ax, speed, amplification, critical_speeds=()):
    """Dynamic amplification of the dead-load deflection against speed, critical speeds marked.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; a new figure's axes if None.
    speed : array_like
        ``V`` [m/s].
    amplification : array_like
        Peak deflection over the static peak [-].
    critical_speeds : array_like
        ``V_cr`` [m/s] of the track.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes(ax, figsize=(7, 4.5))
    ax.plot(speed, amplification, "-", lw=1.5, label="peak / static peak")
    _mark_critical(ax, speed, critical_speeds, annotate=True)
    ax.set_xlabel("speed V [m/s]")
    ax.set_ylabel("dynamic amplification factor [-]")
    ax.set_title("dead-load deflection against speed")
    ax.grid(True, alpha=0.3)
    place_legend(ax, "below", ncol=2)
    return ax


def plot_speed_resonances(ax, speed, resonance_hz, critical_speeds=()):
    """The undamped resonances [Hz] of the coupled system at each speed, critical speeds marked.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; a new figure's axes if None.
    speed : array_like, shape (n_V,)
        ``V`` [m/s].
    resonance_hz : sequence (n_V) of array_like
        The undamped resonances [Hz] at each speed.
    critical_speeds : array_like
        ``V_cr`` [m/s] of the track.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes(ax, figsize=(7, 4.5))
    first = True
    for V, f in zip(np.asarray(speed, dtype=float), resonance_hz):
        f = np.atleast_1d(np.asarray(f, dtype=float))
        if f.size:
            ax.plot(np.full(f.size, V), f, ".", color="C0", ms=4, label="undamped resonance" if first else None)
            first = False
    _mark_critical(ax, speed, critical_speeds, annotate=False)
    ax.set_xlabel("speed V [m/s]")
    ax.set_ylabel("undamped resonance frequency [Hz]")
    ax.set_title("undamped resonances of the coupled system")
    _no_offset(ax.yaxis)
    ax.grid(True, alpha=0.3)
    place_legend(ax, "below", ncol=2)
    return ax
