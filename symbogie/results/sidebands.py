"""The sidebands of a response on discrete supports: one result type for the frequency and the time domain.

Roughness at ``f`` met by a wheel rolling over supports every ``d`` makes every response move at
``f + n V/d`` too (docs/periodic.md, :eq:`eq-harmonic-balance`; the time domain's estimate:
docs/timedomain.md, :ref:`td-sidebands`). :func:`symbogie.frf` on a discrete track and
:func:`symbogie.timedomain.frf_estimate` both return their harmonics as a :class:`Sidebands`, so
the two can be compared field by field.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import Result
from .diagrams import axes

__all__ = ["Sidebands"]

#: The responses a :class:`Sidebands` holds, with their units.
QUANTITY_UNITS = {"contact_force": "N/m", "wheel": "m/m", "rail": "m/m"}


@dataclass(frozen=True)
class Sidebands(Result):
    """The harmonics of the wheel/rail response to harmonic roughness on discrete supports.

    For a roughness ``r0 exp(i 2 pi f t)`` met by the leading wheel, each response is
    ``X(t) = r0 exp(i 2 pi f t) sum_n X_n exp(i 2 pi n V t / d)``; ``X_n`` is stored at index
    ``n + H`` of the last axis.

    Attributes
    ----------
    frequency_hz : ndarray, shape (n,)
        The roughness frequency ``f`` [Hz] (the excited one).
    harmonics : ndarray of int, shape (2H + 1,)
        ``n = -H..H``, ascending.
    contact_force : complex ndarray, shape (n, n_wheels, 2H + 1)
        Contact force at ``f + n V/d`` per unit roughness amplitude [N/m], positive in compression.
    wheel : complex ndarray, shape (n, n_wheels, 2H + 1)
        Wheel displacement per unit roughness [m/m].
    rail : complex ndarray, shape (n, n_wheels, 2H + 1)
        Rail displacement under each wheel per unit roughness [m/m].
    speed : float
        ``V`` [m/s].
    spacing : float
        ``d`` [m].
    """

    frequency_hz: np.ndarray
    harmonics: np.ndarray
    contact_force: np.ndarray
    wheel: np.ndarray
    rail: np.ndarray
    speed: float
    spacing: float

    UNITS = {"frequency_hz": "Hz", **QUANTITY_UNITS, "speed": "m/s", "spacing": "m"}
    #: ``to_dict()``: the three responses (n, n_wheels, 2H+1, 2), complex as ``[re, im]``.
    FIELDS = ("units", "speed", "spacing", "harmonics", "frequency_hz", "contact_force", "wheel", "rail")
    KEYS = {"speed": "speed_m_per_s", "spacing": "spacing_m"}

    @property
    def passing_frequency_hz(self) -> float:
        """The sleeper-passing frequency ``V/d`` [Hz]."""
        return self.speed / self.spacing

    @property
    def sideband_frequency_hz(self) -> np.ndarray:
        """``f + n V / d`` [Hz], shape (n, 2H + 1): the fixed-frame frequency of each harmonic."""
        return np.asarray(self.frequency_hz)[:, None] + np.asarray(self.harmonics)[None, :] * self.passing_frequency_hz

    def plot(self, ax=None, quantity: str = "contact_force", wheel: int = 0):
        """Magnitude of each harmonic of one wheel's response against the excited frequency, one line per ``n``.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.
        quantity : str, optional
            ``'contact_force'`` [N/m] (default), ``'wheel'`` or ``'rail'`` [m/m].
        wheel : int, optional
            Which wheel (0 = leading).

        Returns
        -------
        matplotlib.axes.Axes
            With labelled axes and units.

        Raises
        ------
        ValueError
            For an unknown ``quantity`` or a wheel out of range.
        """
        if quantity not in QUANTITY_UNITS:
            raise ValueError(f"quantity: expected 'contact_force', 'wheel' or 'rail', got {quantity!r}")
        values = np.abs(getattr(self, quantity))
        if not (isinstance(wheel, (int, np.integer)) and 0 <= wheel < values.shape[1]):
            raise ValueError(f"wheel: expected 0 .. {values.shape[1] - 1}, got {wheel!r}")
        ax = axes(ax, figsize=(7, 3.5))
        for k, n in enumerate(self.harmonics):
            ax.semilogy(self.frequency_hz, values[:, wheel, k], "o-", ms=3, lw=1, label=f"n = {int(n):+d}" if n
            else "n = 0")
        ax.set_xlabel("excited frequency f [Hz]")
        ax.set_ylabel(f"|{quantity} at f + n V/d| [{QUANTITY_UNITS[quantity]}]")
        ax.set_title(f"wheel {wheel + 1}, V/d = {self.passing_frequency_hz:.4g} Hz, supports every {self.spacing:g} m")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")  # beside: covers no data
        return ax
