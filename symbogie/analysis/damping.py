"""The damping study: the poles and the damped FRF peaks as every track damping is scaled from 0.

The undamped resonances (the poles that show as peaks, :mod:`symbogie.analysis.peaks`) are
followed through the damping scales by :func:`symbogie.analysis.poles.follow_poles`, and the
wheel FRFs at each scale give the peaks one travelling roughness shows (the gain still shows
each mode; the FRF can merge them into one peak).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..model.vehicle import Model, check_model
from ..numeric.parallel import with_blas_single_thread
from ..results import Result, plot_root_locus
from .box import SearchBox, check_band, default_im_max
from .frf import frf
from .peaks import frf_peaks, shows_as_peak
from .pole_search import find_poles
from .poles import follow_poles

__all__ = ["DampingStudy", "damping_study"]


@dataclass(frozen=True)
class DampingStudy(Result):
    """Poles and damped FRF peaks as all track dampings are scaled.

    A record of the result family (:class:`symbogie.results.Result`): ``to_dict()`` with units
    (complex poles as ``[re, im]``, the FRF grid as an array), ``plot()`` the root locus.

    Attributes
    ----------
    scales : ndarray, shape (n_scales,)
        Damping scale factors [-] (1 = nominal), ascending from 0.
    poles_hz : complex ndarray, shape (n_scales, n_poles)
        Poles [Hz] tracked continuously from the undamped resonances.
    peak_frequency_hz : list (n_scales) of list (n_wheels) of ndarray
        Peak frequencies [Hz] of the wheel FRF ``|z_i / r0|`` at each scale.
    frequency_hz : ndarray
        The FRF grid [Hz].
    """

    scales: np.ndarray
    poles_hz: np.ndarray
    peak_frequency_hz: list
    frequency_hz: np.ndarray

    FIELDS: ClassVar[tuple] = ("units", "scales", "poles_hz", "peak_frequency_hz", "frequency_hz")
    UNITS: ClassVar[dict] = {"scales": "-", "poles_hz": "Hz", "peak_frequency_hz": "Hz", "frequency_hz": "Hz"}

    def plot(self, ax=None):
        """The root locus: every pole's path in the complex plane as the damping grows.

        Drawn by :func:`symbogie.results.plot_root_locus` (points coloured by the damping scale).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
            With labelled axes and units.
        """
        ax = plot_root_locus(ax, self.scales, self.poles_hz)
        ax.set_title(f"poles as the track damping is scaled {self.scales[0]:g}..{self.scales[-1]:g} x nominal")
        return ax


def _track_poles(model: Model, scales: np.ndarray, start: np.ndarray, modes: list) -> np.ndarray:
    """Follow each pole from ``start`` (at ``scales[0]``) through the damping scales.

    Each step is :func:`symbogie.analysis.poles.follow_poles` (the one pole tracker) from the
    model at one scale to the next, predicting from the last step; a pole that cannot be followed
    (all together, then alone) is NaN from there on.
    """
    out = np.full((scales.size, start.size), np.nan + 0j)
    out[0] = start
    if start.size == 0:
        return out
    p = start.astype(complex)
    x = np.array(modes, dtype=complex)
    vel = np.zeros_like(p)
    alive = np.ones(p.size, dtype=bool)
    prev = model.with_damping_scaled(float(scales[0]))
    for i in range(1, scales.size):
        m = model.with_damping_scaled(float(scales[i]))
        idx = np.where(alive)[0]
        try:
            new, xn = follow_poles((prev, m), p[idx], x[idx], velocity_hz=vel[idx], patience=8)
        except RuntimeError:
            new, xn = np.full(idx.size, np.nan + 0j), x[idx]
            for j in range(idx.size):  # one at a time: a pole lost does not take the others with it
                try:
                    one, xo = follow_poles((prev, m), p[idx[j : j + 1]], x[idx[j : j + 1]],
                                           velocity_hz=vel[idx[j : j + 1]], patience=8)
                except RuntimeError:
                    continue
                new[j], xn[j] = one[0], xo[0]
        ok = np.isfinite(new)
        vel[idx[ok]] = new[ok] - p[idx[ok]]
        p[idx[ok]], x[idx[ok]] = new[ok], xn[ok]
        alive[idx[~ok]] = False
        out[i, idx[ok]] = new[ok]
        prev = m
    return out


@with_blas_single_thread
def damping_study(
    model: Model, scales=None, *, fmin: float = 5.0, fmax: float = 200.0, n_freq: int = 2000
) -> DampingStudy:
    """Poles and damped FRF peaks as every track damping is scaled from 0 to 2x nominal.

    Parameters
    ----------
    model : Model
        Track and vehicle at nominal damping; ``V > 0`` (the FRFs need it).
    scales : array_like, optional
        Damping scale factors [-], ascending, starting at 0; default
        ``linspace(0, 2, 41)``.
    fmin, fmax : float
        Band [Hz] for the undamped resonances and the FRFs, ``0 < fmin < fmax``.
    n_freq : int
        Number of FRF frequencies in ``[fmin, fmax]``.

    Returns
    -------
    DampingStudy
    """
    check_model(model)
    fmin, fmax = check_band(fmin, fmax)
    if scales is None:
        scales = np.linspace(0.0, 2.0, 41)
    try:
        scales = np.asarray(scales, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"scales: expected real numbers, got {scales!r}") from None
    if scales.ndim != 1 or scales.size < 1 or not np.all(np.isfinite(scales)) or np.any(scales < 0):
        raise ValueError(f"scales: expected a 1-D array of finite values >= 0, got {scales!r}")
    if scales[0] != 0 or np.any(np.diff(scales) <= 0):
        raise ValueError(f"scales: must start at 0 and increase, got {scales!r}")
    if isinstance(n_freq, bool) or not isinstance(n_freq, (int, np.integer)) or n_freq < 3:
        raise ValueError(f"n_freq: expected an integer >= 3, got {n_freq!r}")
    if model.speed <= 0:
        raise ValueError(f"vehicle.speed: the damping study's FRFs need V > 0, got {model.speed!r}")
    m0 = model.with_damping_scaled(0.0)
    poles, modes, f, gain, _ = find_poles(m0, SearchBox(fmin, fmax, default_im_max(m0, fmax)), None, check=False)
    shows, _ = shows_as_peak(m0, poles)
    start = poles[shows]
    start_modes = [mo for mo, s in zip(modes, shows) if s]
    tracked = _track_poles(model, scales, start, start_modes)
    freq = np.linspace(fmin, fmax, int(n_freq))
    peaks = []
    for s in scales:
        r = frf(model.with_damping_scaled(float(s)), freq)
        peaks.append(frf_peaks(freq, r.wheel))
    return DampingStudy(scales, tracked, peaks, freq)
