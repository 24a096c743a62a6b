"""The numeric floor's array results: the receptance and the coupled poles, on the family's base.

Both are NumPy arrays (:class:`symbogie.results.ArrayResult`) that carry their grid:
``numpy.asarray(result)``, arithmetic, indexing and unpacking work as on the bare array, and
``to_dict()`` / ``plot()`` are the family's (:mod:`symbogie.results`). :func:`jsonable`,
:class:`ArrayResult` and :func:`axes` are :mod:`symbogie.results`' own, importable from here too.
"""

from __future__ import annotations

import numpy as np

from ..results import ArrayResult, axes, jsonable, plot_poles, plot_receptance

__all__ = ["jsonable", "axes", "Receptance", "Poles"]  # ArrayResult is documented in symbogie.results


class Receptance(ArrayResult):
    """The moving-frame rail receptance ``G(x)`` [m/N], shape (n_freq, n_x), with its grid.

    Parameters
    ----------
    values : array_like
        ``G`` [m/N], shape (n_freq, n_x).
    frequency_hz, x, speed
        As below (positional after ``values``, or by keyword).

    Attributes
    ----------
    frequency_hz : ndarray, shape (n_freq,)
        Frequencies [Hz].
    x : ndarray, shape (n_x,)
        Receiver positions [m] relative to the load, positive ahead.
    speed : float
        ``V`` [m/s] of the load and the frame.
    """

    VALUES = "receptance"
    META = ("frequency_hz", "x", "speed")
    UNITS = {"receptance": "m/N"}
    KEYS = {"x": "x_m", "speed": "speed_m_per_s"}

    def plot(self, ax=None):
        """Magnitude of the receptance against frequency, one line per receiver.

        Drawn by :func:`symbogie.results.plot_receptance`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
            With labelled axes and units.
        """
        return plot_receptance(ax, self.frequency_hz, np.asarray(self), self.x, self.speed)


class Poles(ArrayResult):
    """Poles ``p = w / 2 pi`` [Hz] of the coupled system, complex, with the search that found them.

    ``Im p > 0`` decays (``exp(i w t)``, docs: conventions). The array is the poles, sorted by real
    part, with multiplicity: ``numpy.asarray(poles)``, ``poles.size`` and ``numpy.sort_complex`` work
    as on the bare array.

    Parameters
    ----------
    values : array_like of complex
        The poles [Hz].
    speed, band_hz, im_max_hz, undamped
        As below (positional after ``values``, or by keyword).

    Attributes
    ----------
    speed : float
        ``V`` [m/s] of the model.
    band_hz : tuple of float
        ``(fmin, fmax)`` [Hz], the band of ``Re p`` searched.
    im_max_hz : float
        Upper edge of the search rectangle in ``Im p`` [Hz].
    undamped : bool or None
        Whether the model has no damping at all (None if not known).
    """

    VALUES = "poles_hz"
    META = ("speed", "band_hz", "im_max_hz", "undamped")
    UNITS = {"poles_hz": "Hz"}
    KEYS = {"speed": "speed_m_per_s"}

    @property
    def frequency_hz(self) -> np.ndarray:
        """``Re p`` [Hz], the frequencies of the modes."""
        return np.asarray(self).real.copy()

    @property
    def damping_ratio(self) -> np.ndarray:
        """``zeta = Im p / |p|`` [-] of each pole (0 for an undamped one)."""
        p = np.asarray(self)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(np.abs(p) > 0, p.imag / np.abs(p), 0.0)

    def plot(self, ax=None):
        """The poles in the complex frequency plane (:func:`symbogie.results.plot_poles`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
            With labelled axes and units; the title says whether the system is damped.
        """
        kind = {True: "undamped ", False: "damped "}.get(self.undamped, "")
        title = f"poles of the {kind}coupled system"
        if self.speed is not None:
            title += f", V = {float(self.speed):g} m/s"
        return plot_poles(ax, np.asarray(self), title=title)
