"""The widgets' figure as a static matplotlib picture: the FRFs of every wheel beside the pole plane.

:func:`make_axes` makes the two axes, :func:`draw` draws a :class:`~symbogie.app.widgets.state.PlotData`
on them (for the documentation, the tests and a notebook without a live kernel);
:func:`pole_limits` are the pole plane's axis limits, shared with the live figure.
"""

from __future__ import annotations

import math

import numpy as np

from .state import PlotData

__all__ = ["make_axes", "pole_limits", "draw"]

def make_axes(figsize=(10.0, 4.6)):
    """A figure with the FRF axes and the pole-plane axes side by side (constrained layout).

    A bare :class:`matplotlib.figure.Figure` (not registered with pyplot), so a notebook
    shows it only where it is displayed, never a second time at the end of the cell.

    Parameters
    ----------
    figsize : (float, float)
        Width and height [inch].

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : (Axes, Axes)
        ``(ax_frf, ax_poles)`` for :func:`draw`.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    ax_frf, ax_poles = fig.subplots(1, 2, width_ratios=[1.6, 1.0])
    return fig, (ax_frf, ax_poles)


def _remove_artists(ax) -> None:
    """Remove the plotted artists and the legend but keep the axes and their ticks."""
    for artist in [*ax.lines, *ax.collections, *ax.patches, *ax.texts]:
        artist.remove()
    if ax.get_legend() is not None:
        ax.get_legend().remove()


def pole_limits(data: PlotData):
    """Axis limits [Hz] of the pole plane that stay put while the damping slider moves.

    Parameters
    ----------
    data : PlotData
        From :func:`~symbogie.app.widgets.state.update`.

    Returns
    -------
    xlim : (float, float)
        ``Re f`` [Hz]: the poles' real parts with a margin of at least 4 Hz, on multiples of
        5 Hz, inside the band ``fmin..fmax``.
    ylim : (float, float)
        ``Im f`` [Hz]: from slightly below 0 to at least 6 Hz (an even number above the poles).
        Without poles: the band and -0.3..6 Hz.
    """
    s, p = data.state, data.poles_hz
    if p.size == 0:
        return (s.fmin, s.fmax), (-0.3, 6.0)
    lo = max(s.fmin, 5.0 * math.floor((float(np.min(p.real)) - 4.0) / 5.0))
    hi = min(s.fmax, 5.0 * math.ceil((float(np.max(p.real)) + 4.0) / 5.0))
    top = max(6.0, 2.0 * math.ceil(0.6 * float(np.max(p.imag))))
    return (lo, hi if hi > lo else s.fmax), (-0.05 * top, top)


def draw(axes, data: PlotData, trail=()) -> None:
    """Draw ``data`` on ``axes = (ax_frf, ax_poles)`` with matplotlib, replacing what was drawn before.

    Left: ``|quantity|`` of every wheel against frequency [Hz] (log scale), with the
    real parts of the poles (dotted) and the peaks (triangles) marked. Right: the poles
    in the complex frequency plane, ``Re f`` [Hz] against ``Im f`` [Hz] (``Im f > 0``
    decaying), with the damping ratio ``Im f / |f|`` in the legend. Both legends sit
    below their axes, so that they cover no curve and no pole.

    Parameters
    ----------
    axes : (Axes, Axes)
        ``(ax_frf, ax_poles)``, e.g. from :func:`make_axes`.
    data : PlotData
        From :func:`update`.
    trail : sequence of complex ndarray
        Earlier pole arrays [Hz], drawn as faint dots (the path the poles took while a
        slider moved); arrays of another shape are ignored.
    """
    ax_frf, ax_poles = axes
    _remove_artists(ax_frf)
    _remove_artists(ax_poles)
    ax_frf.set_yscale("log")
    s = data.state
    for i in range(data.magnitude.shape[1]):
        ax_frf.plot(data.frequency_hz, data.magnitude[:, i], color=f"C{i}", label=f"wheel {i + 1}", gid=f"frf-{i}")
    for p in data.poles_hz:
        ax_frf.axvline(p.real, color="0.6", lw=0.7, ls=":")
    for i, fp in enumerate(data.peaks_hz):
        yp = np.interp(fp, data.frequency_hz, data.magnitude[:, i])
        ax_frf.plot(fp, yp, "v", color=f"C{i}", ms=6, label=f"{len(fp)} peak(s), wheel {i + 1}")
    ax_frf.relim()
    ax_frf.autoscale_view()
    ax_frf.set_xlabel("frequency f [Hz]")
    ax_frf.set_ylabel(data.ylabel)
    ax_frf.set_xlim(s.fmin, s.fmax)
    ax_frf.set_title(f"damping x{s.damping_scale:.3g}, V = {s.speed:.0f} m/s")
    ax_frf.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, fontsize="small")
    ax_frf.grid(True, alpha=0.3)
    earlier = [np.asarray(t) for t in trail if np.shape(t) == data.poles_hz.shape]
    if earlier:
        pts = np.concatenate(earlier)
        ax_poles.plot(pts.real, pts.imag, ".", color="0.7", ms=4, label="earlier positions")
    for k, p in enumerate(data.poles_hz):
        ax_poles.plot(
            p.real, p.imag, "x", ms=9, mew=2, color=f"C{k % 10}", label=f"pole {k + 1}: ζ = {p.imag / abs(p):.3f}"
        )
    xlim, ylim = pole_limits(data)
    ax_poles.set_xlim(*xlim)
    ax_poles.set_ylim(*ylim)
    ax_poles.axhline(0.0, color="0.3", lw=0.8)
    ax_poles.set_xlabel("Re f [Hz]")
    ax_poles.set_ylabel("Im f [Hz] (decay rate / 2π)")
    ax_poles.set_title("poles of the coupled system")
    ax_poles.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, fontsize="small")
    ax_poles.grid(True, alpha=0.3)
