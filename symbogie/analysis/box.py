"""The search rectangle of the pole searches: the SearchBox type, the band's check and the default height.

A search looks for poles ``p = w / 2 pi`` [Hz] with ``fmin <= Re p <= fmax`` and
``-IM_BELOW <= Im p <= im_max`` (``Im p > 0`` decays with ``exp(i w t)``; a passive system has
no pole below the real axis, so the rectangle reaches only ``IM_BELOW`` below it). Newton from a
seed is given up once it leaves the rectangle by more than a margin
(:meth:`SearchBox.newton_limits`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.validate import check_positive
from ..model.vehicle import Model

__all__ = ["SearchBox", "check_band", "default_im_max", "IM_BELOW", "BOX_MARGIN_HZ", "BOX_MARGIN"]

#: The search rectangle reaches this far below the real axis [Hz] (no poles there: passive system).
IM_BELOW = 0.5
#: Newton from a seed is given up once its iterate is farther outside the search rectangle than
#: ``max(BOX_MARGIN_HZ, BOX_MARGIN (fmax - fmin))`` [Hz] (a pole found there would be dropped anyway).
BOX_MARGIN_HZ = 5.0
BOX_MARGIN = 0.1


@dataclass(frozen=True)
class SearchBox:
    """The rectangle ``fmin <= Re p <= fmax``, ``-IM_BELOW <= Im p <= im_max`` [Hz] of a pole search.

    Built by the public functions after their checks (:func:`check_band`, ``im_max > 0``); the
    search functions below them take one box instead of the three numbers.

    Attributes
    ----------
    fmin, fmax : float
        Band of ``Re p`` [Hz], ``0 < fmin < fmax``.
    im_max : float
        Upper edge of ``Im p`` [Hz], > 0 (decaying modes).
    """

    fmin: float
    fmax: float
    im_max: float

    @property
    def band_hz(self) -> tuple:
        """``(fmin, fmax, im_max)`` [Hz], as :attr:`symbogie.analysis.resonance.Resonances.band_hz` reports it."""
        return (self.fmin, self.fmax, self.im_max)

    def contains(self, p):
        """Whether each of ``p`` lies in the rectangle (edges included).

        Parameters
        ----------
        p : complex or complex ndarray
            Complex frequencies [Hz].

        Returns
        -------
        bool or bool ndarray
            ``fmin <= Re p <= fmax`` and ``-IM_BELOW <= Im p <= im_max``, elementwise.
        """
        return (p.real >= self.fmin) & (p.real <= self.fmax) & (p.imag >= -IM_BELOW) & (p.imag <= self.im_max)

    def newton_limits(self) -> tuple:
        """The rectangle grown by the margin ``max(BOX_MARGIN_HZ, BOX_MARGIN (fmax - fmin))`` [Hz].

        Returns
        -------
        tuple of float
            ``(re_min, re_max, im_min, im_max)`` [Hz]: the ``box`` of
            :func:`symbogie.analysis.poles.newton`, outside which an iterate is given up.
        """
        m = max(BOX_MARGIN_HZ, BOX_MARGIN * (self.fmax - self.fmin))
        return (self.fmin - m, self.fmax + m, -IM_BELOW - m, self.im_max + m)


def check_band(fmin, fmax):
    """``(fmin, fmax)`` [Hz] as floats if both are finite, > 0 and ``fmin < fmax``, else ``ValueError``.

    Parameters
    ----------
    fmin, fmax : float
        Band of the real parts of the poles [Hz].

    Returns
    -------
    tuple of float
        ``(fmin, fmax)``.

    Raises
    ------
    ValueError
        Naming ``fmin`` or ``fmax`` and the value.
    """
    fmin = check_positive("fmin", fmin)
    fmax = check_positive("fmax", fmax)
    if fmax <= fmin:
        raise ValueError(f"fmax: must be > fmin = {fmin!r}, got {fmax!r}")
    return fmin, fmax


def default_im_max(model: Model, fmax: float) -> float:
    """The default upper edge ``im_max`` [Hz] of the search rectangle: ``min(0.1 fmax, Im cap)``.

    For an undamped moving track the receptance continued to complex frequencies grows like
    ``exp(2 pi Im p L / |V|)`` over the wheelbase ``L`` (radiated free waves, no peak on the real
    axis), and the search stops where that growth reaches 1e4:
    ``Im cap = ln(1e4) |V| / (2 pi L)``.

    Parameters
    ----------
    model : Model
        Track and vehicle (its speed, wheelbase and whether the track is undamped).
    fmax : float
        Upper edge of ``Re p`` [Hz].

    Returns
    -------
    float
        ``im_max`` [Hz].
    """
    im = 0.1 * fmax
    x = np.asarray(model.vehicle.positions)
    L = x.max() - x.min()
    if model.track.undamped and model.speed != 0 and L > 0:
        im = min(im, np.log(1e4) * abs(model.speed) / (2 * np.pi * L))
    return float(im)
