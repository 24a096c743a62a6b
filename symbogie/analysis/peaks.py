"""Which poles show as resonance peaks: the peak test on the gain 1/sigma_min(A), and the peaks of an FRF.

A pole of the coupled system is reported as a resonance if it shows as a peak of the gain
``1 / sigma_min(A(2 pi f))`` [N/m] on the real axis (the largest contact-force response to any
roughness pattern): the gain is sampled on ``Re p +- (2 |Im p| + MERGE_HZ)`` and one of its local
maxima there must have this pole as its nearest, or a pole coincident with it within
``MERGE_HZ + SHARE |Im p|`` (a double resonance, e.g. two decoupled bogies)
(:func:`shows_as_peak`). The FRF to one travelling roughness can merge modes that the gain
still shows apart; its own peaks are :func:`frf_peaks`.

*The* peak count of symbogie (the audit's merged-peak verdict, the widgets' status line, the
notebooks) counts the peaks of an FRF in one band around the poles of the resonance cluster,
:func:`peak_band`: from ``min(Re p - 3 h)`` to ``max(Re p + 3 h)``, with ``h = |Im p|`` the
half-power half-width of each pole (``|H|^2`` of one mode falls to half at ``Re p +- Im p``),
and at least ``PEAK_BAND_MIN_SHARE Re p`` for poles on the real axis. Three half-widths hold
every peak the poles make (there a mode's ``|H|^2`` is down to a tenth of its peak), and no
ripple of the FRF far from them (:func:`band_peaks`, :func:`peak_counts`).
"""

from __future__ import annotations

import numpy as np

from ..model.vehicle import Model
from ..numeric.peaks import local_maxima
from .poles import MERGE_HZ
from .scan import smin_at

__all__ = [
    "frf_peaks",
    "peak_band",
    "band_peaks",
    "peak_counts",
    "shows_as_peak",
    "peak_windows",
    "SHARE",
    "PEAK_BAND_WIDTHS",
    "PEAK_BAND_MIN_SHARE",
]

#: Poles closer than this fraction of their half-width ``Im p`` share one peak (a double resonance).
SHARE = 0.01
#: Half-power half-widths ``|Im p|`` on each side of the poles that bound the band where FRF peaks are counted.
PEAK_BAND_WIDTHS = 3.0
#: Least half-width of a pole in :func:`peak_band`, as a fraction of ``Re p`` [-]: an undamped pole's band
#: (``Im p`` near 0) still spans its neighbourhood (0.35 Hz at 70 Hz, so +-1 Hz).
PEAK_BAND_MIN_SHARE = 0.005


def peak_band(poles_hz, widths: float = PEAK_BAND_WIDTHS) -> tuple[float, float]:
    """The band [Hz] in which the peaks of a cluster of resonances are counted: the poles +- ``widths`` half-widths.

    ``(min(Re p - widths h), max(Re p + widths h))`` over the poles, ``h = max(|Im p|,
    PEAK_BAND_MIN_SHARE |Re p|)`` the half-power half-width of each (module docstring).

    Parameters
    ----------
    poles_hz : array_like of complex
        The poles ``p`` [Hz] of the cluster (e.g. ``Resonances.poles_hz`` with its suppressed
        poles, or the widgets' ``PlotData.poles_hz``), at least one.
    widths : float, optional
        Half-widths on each side, > 0. Default :data:`PEAK_BAND_WIDTHS` (3).

    Returns
    -------
    (float, float)
        ``(lo, hi)`` [Hz], ``lo`` at least 0.

    Raises
    ------
    ValueError
        If there is no pole, a pole is not finite, or ``widths`` is not > 0.
    """
    p = np.atleast_1d(np.asarray(poles_hz, dtype=complex))
    if p.size == 0 or not np.all(np.isfinite(p)):
        raise ValueError(f"poles_hz: expected at least one finite pole [Hz], got {poles_hz!r}")
    if not (isinstance(widths, (int, float, np.integer, np.floating)) and np.isfinite(widths) and widths > 0):
        raise ValueError(f"widths: expected a number of half-widths > 0, got {widths!r}")
    h = np.maximum(np.abs(p.imag), PEAK_BAND_MIN_SHARE * np.abs(p.real))
    return max(0.0, float(np.min(p.real - widths * h))), float(np.max(p.real + widths * h))


def band_peaks(frequency_hz, values, poles_hz, widths: float = PEAK_BAND_WIDTHS) -> list:
    """The peaks of an FRF (:func:`frf_peaks`) that lie in the band around the poles (:func:`peak_band`).

    Parameters
    ----------
    frequency_hz : array_like, shape (n,)
        Uniformly spaced frequencies [Hz]; the band should lie inside them (peaks outside the
        grid are not seen).
    values : array_like, shape (n,) or (n, n_wheels)
        FRF samples (complex or real).
    poles_hz : array_like of complex
        The poles [Hz] of the resonances whose peaks are counted.
    widths : float, optional
        Half-widths on each side of the poles (default 3).

    Returns
    -------
    list of ndarray
        For each column, the peak frequencies [Hz] inside the band, ascending.
    """
    lo, hi = peak_band(poles_hz, widths)
    return [pk[(pk >= lo) & (pk <= hi)] for pk in frf_peaks(frequency_hz, values)]


def peak_counts(frequency_hz, values, poles_hz, widths: float = PEAK_BAND_WIDTHS) -> list:
    """How many peaks each column of an FRF has in the band around the poles: *the* peak count of symbogie.

    One peak for every wheel is the "merged" peak of the paper (:func:`symbogie.analysis.audit.audit`).

    Parameters
    ----------
    frequency_hz : array_like, shape (n,)
        Uniformly spaced frequencies [Hz] covering :func:`peak_band`.
    values : array_like, shape (n,) or (n, n_wheels)
        FRF samples.
    poles_hz : array_like of complex
        The poles [Hz].
    widths : float, optional
        Half-widths on each side of the poles (default 3).

    Returns
    -------
    list of int
        The number of peaks of each column in the band.
    """
    return [int(pk.size) for pk in band_peaks(frequency_hz, values, poles_hz, widths)]


def frf_peaks(frequency_hz, values) -> list:
    """Local maxima of ``|values|`` per column, refined by parabolic interpolation.

    Parameters
    ----------
    frequency_hz : array_like, shape (n,)
        Uniformly spaced frequencies [Hz].
    values : array_like, shape (n,) or (n, n_wheels)
        FRF samples (complex or real).

    Returns
    -------
    list of ndarray
        For each column, the peak frequencies [Hz], ascending. The vertex of the
        parabola through the three samples around a maximum (of ``|values|``).
    """
    f = np.asarray(frequency_hz, dtype=float)
    v = np.abs(np.asarray(values))
    if v.ndim == 1:
        v = v[:, None]
    if v.shape[0] != f.size:
        raise ValueError(f"values: expected {f.size} rows to match frequency_hz, got shape {v.shape}")
    out = []
    for col in v.T:
        i = local_maxima(col)
        y0, y1, y2 = col[i - 1], col[i], col[i + 1]
        den = y0 - 2 * y1 + y2
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.where(den != 0, 0.5 * (y0 - y2) / den, 0.0)
        d = np.clip(d, -0.5, 0.5)
        h0 = f[i - 1]
        h1 = f[i]
        h2 = f[i + 1]
        out.append(np.where(d >= 0, h1 + d * (h2 - h1), h1 + d * (h1 - h0)))
    return out


def peak_windows(centre: np.ndarray, half: np.ndarray, n_local: int):
    """Real-axis samples [Hz] of the peak test, shared by windows that overlap.

    Pole ``k`` is sampled over ``centre_k +- half_k`` at a spacing of at most
    ``2 half_k / (n_local - 1)``. A set of overlapping windows (a cluster of nearly
    equal poles) is sampled once, on a grid over their union no coarser than the
    finest window's own spacing, when that takes fewer points than sampling each
    window apart (a window then holds ``n_local - 1`` or more of them). Returns the
    list of sample arrays (one per group) and, for each pole, its group and the
    slice of that group's samples inside its window. A window alone keeps the
    points ``centre + half * linspace(-1, 1, n_local)``.

    Parameters
    ----------
    centre : ndarray, shape (n,)
        ``Re p`` of the poles [Hz].
    half : ndarray, shape (n,)
        Half-widths of their windows [Hz].
    n_local : int
        Points of a window sampled alone (at least 2).

    Returns
    -------
    grids : list of ndarray
        The sample frequencies [Hz] of each group of overlapping windows.
    where : list of tuple
        For each pole, ``(group index, slice of that group's samples inside its window)``.
    """
    lo, hi, h = centre - half, centre + half, 2.0 * half / (n_local - 1)
    groups: list[list[int]] = []
    span: list[list[float]] = []  # [left, right, spacing, points] of each group
    for k in np.argsort(lo, kind="stable"):
        if groups and lo[k] <= span[-1][1]:
            g_lo, g_hi, g_h, g_n = span[-1]
            m_hi, m_h = max(g_hi, hi[k]), min(g_h, h[k])
            m_n = int(np.ceil((m_hi - g_lo) / m_h - 1e-9)) + 1
            if m_n <= g_n + n_local:
                groups[-1].append(int(k))
                span[-1] = [g_lo, m_hi, m_h, m_n]
                continue
        groups.append([int(k)])
        span.append([lo[k], hi[k], h[k], n_local])
    t = np.linspace(-1.0, 1.0, n_local)
    grids, where = [], [None] * centre.size
    for gi, (members, (g_lo, g_hi, _, g_n)) in enumerate(zip(groups, span)):
        if len(members) == 1:
            k = members[0]
            grids.append(centre[k] + half[k] * t)
            where[k] = (gi, slice(0, n_local))
            continue
        f = np.linspace(g_lo, g_hi, g_n)
        grids.append(f)
        for k in members:  # every sample inside the window (the union's spacing is at most the window's own)
            a = int(np.searchsorted(f, lo[k] - 1e-12 * abs(lo[k]), "left"))
            b = int(np.searchsorted(f, hi[k] + 1e-12 * abs(hi[k]), "right"))
            where[k] = (gi, slice(a, b))
    return grids, where


def shows_as_peak(model: Model, poles: np.ndarray, n_local: int = 201):
    """For each pole: does it show as a peak of the gain ``1/sigma_min(A)`` on the real axis?

    The gain is sampled over ``Re p +- (2 |Im p| + MERGE_HZ)`` at the spacing of ``n_local``
    points or finer (overlapping windows share one grid, :func:`peak_windows`);
    the pole shows if one of the local maxima there has this pole as its
    nearest (or a pole coincident with it within ``MERGE_HZ + SHARE |Im p|``).

    Parameters
    ----------
    model : Model
        Track and vehicle (as searched).
    poles : complex ndarray, shape (n,)
        The poles [Hz], with multiplicity.
    n_local : int, optional
        Samples of a window on its own. Default 201.

    Returns
    -------
    shows : bool ndarray, shape (n,)
        Whether each pole shows as a peak.
    reasons : list of str
        For each pole, why it does not show (``''`` where it does).
    """
    if poles.size == 0:
        return np.zeros(0, dtype=bool), []
    half = 2.0 * np.abs(poles.imag) + MERGE_HZ
    grids, where = peak_windows(poles.real, half, n_local)
    F = np.concatenate(grids)
    ok_f = F > 0
    gain = np.full(F.shape, np.nan)
    uniq, inverse = np.unique(F[ok_f], return_inverse=True)  # equal poles (a cluster's repeats) share samples
    gain[ok_f] = 1.0 / smin_at(model, uniq)[inverse.ravel()]
    starts = np.cumsum([0] + [g.size for g in grids])
    shows = np.zeros(poles.size, dtype=bool)
    merged_with: list = [None] * poles.size
    for k in range(poles.size):
        gi, sl = where[k]
        fk = F[starts[gi] : starts[gi + 1]][sl]
        gk = gain[starts[gi] : starts[gi + 1]][sl]
        i = local_maxima(np.nan_to_num(gk, nan=-np.inf))
        for fp in fk[i]:
            d = np.abs(poles - fp)
            j = int(np.argmin(d))
            if abs(poles[j] - poles[k]) <= MERGE_HZ + SHARE * abs(poles[j].imag):
                shows[k] = True
                break
            merged_with[k] = poles[j]
    reasons = []
    for k, p in enumerate(poles):
        zeta = p.imag / abs(p)
        if shows[k]:
            reasons.append("")
            continue
        why = f"no peak of the gain 1/sigma_min(A) [N/m] within Re p +- 2 Im p; damping ratio {zeta:.3g}"
        if merged_with[k] is not None and abs(merged_with[k] - p) < 0.5 * abs(p):
            why += (
                f"; the nearby pole at {merged_with[k].real:.4f}{merged_with[k].imag:+.4f}j Hz "
                "owns the only peak there (merged by damping/radiation)"
            )
        if zeta > 0.05:
            why += "; the pole lies far from the real axis" + (
                ": radiation of free waves into the track (undamped with V != 0: the continuous sleeper layer radiates)"
                if getattr(model.track, "undamped", False) and model.speed != 0
                else ""
            )
        reasons.append(why)
    return shows, reasons
