"""Result objects of the periodic (sleeper) analyses: named fields with units, ``to_dict()``, ``plot()``.

The family of :mod:`symbogie.numeric.results`: ``to_dict()`` is JSON-ready (complex numbers as
``[re, im]``, units in the keys or in a ``units`` table), ``plot(ax=None)`` draws with labelled
axes (matplotlib is imported only then). Definitions: docs/periodic.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...results import ArrayResult, Result, axes
from ...results.sidebands import Sidebands
from ..frf import FRF

__all__ = ["StationaryReceptance", "FloquetDispersion", "MovingReceptance", "PeriodicFRF",
           "SleeperPassing"]

NEPER_TO_DB = 20.0 / np.log(10.0)


class StationaryReceptance(ArrayResult):
    """``G(x, x0)`` [m/N] of a track on discrete supports at rest, shape (n_freq, n_x), with its grid.

    Parameters
    ----------
    values : array_like
        ``G`` [m/N], shape (n_freq, n_x).
    **meta
        ``frequency_hz``, ``x``, ``load_position``, ``spacing`` as below.

    Attributes
    ----------
    frequency_hz : ndarray, shape (n_freq,)
        Frequencies [Hz].
    x : ndarray, shape (n_x,)
        Receivers [m], measured from support 0 (supports at ``x = j d``).
    load_position : float
        ``x0`` [m] of the unit harmonic force, from support 0.
    spacing : float
        ``d`` [m].
    """

    KIND = "receptance"
    UNIT = "m/N"
    META = ("frequency_hz", "x", "load_position", "spacing")
    META_KEYS = {"x": "x_m", "load_position": "load_position_m", "spacing": "spacing_m"}

    def plot(self, ax=None):
        """``|G(x, x0)|`` against frequency, one line per receiver.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
        """
        ax = axes(ax)
        g = np.abs(np.asarray(self))
        for j, xj in enumerate(np.atleast_1d(self.x)):
            ax.semilogy(self.frequency_hz, g[:, j], label=f"x = {float(xj):g} m")
        ax.set_xlabel("frequency f [Hz]")
        ax.set_ylabel("|G(x, x0)| [m/N]")
        ax.set_title(f"rail on supports every {float(self.spacing):g} m, load at x0 = {float(self.load_position):g} m")
        ax.legend(loc="best", fontsize="small")
        return ax


@dataclass(frozen=True)
class FloquetDispersion(Result):
    """The free (Floquet) waves of a track on discrete supports, per frequency (docs/periodic.md).

    A free wave ``w(x + d) = exp(-i b d) w(x)`` has the propagation constant ``b`` [1/m]; its real
    part, folded into the first zone ``[0, pi/d]``, is the wavenumber, ``-Im b`` its decay per metre.

    Attributes
    ----------
    frequency_hz : ndarray, shape (n,)
        Frequencies [Hz].
    wavenumber : ndarray, shape (n, n_waves)
        ``|Re b|`` [1/m] in ``[0, pi/d]``, waves sorted by decay (least decaying first).
    decay : ndarray, shape (n, n_waves)
        ``-Im b`` [Np/m] (nepers per metre; :attr:`decay_db_per_m` in dB/m).
    propagation_constant : ndarray, shape (n, n_waves)
        ``b`` [1/m], complex, ``Re b`` in ``(-pi/d, pi/d]``, ``Im b <= 0``.
    stop_bands_hz : tuple of (float, float)
        Frequency bands [Hz] of the undamped track in which no wave propagates, within the range
        scanned (0 to the highest requested frequency).
    pinned_pinned_hz : float
        The pinned-pinned frequency [Hz]: the undamped free rail's bending wave with nodes at the
        supports (wavenumber ``pi/d``), computed from the track.
    spacing : float
        ``d`` [m].
    signature : str
        The track's signature.
    """

    frequency_hz: np.ndarray
    wavenumber: np.ndarray
    decay: np.ndarray
    propagation_constant: np.ndarray
    stop_bands_hz: tuple
    pinned_pinned_hz: float
    spacing: float
    signature: str

    UNITS = {"frequency_hz": "Hz", "wavenumber": "1/m", "decay": "Np/m", "stop_bands_hz": "Hz",
             "pinned_pinned_hz": "Hz", "spacing": "m"}
    #: ``to_dict()``: ``propagation_constant`` as ``[re, im]`` pairs.
    FIELDS = ("signature", "units", "spacing", "pinned_pinned_hz", "stop_bands_hz", "frequency_hz", "wavenumber",
              "decay", "propagation_constant")
    KEYS = {"spacing": "spacing_m"}

    @property
    def decay_db_per_m(self) -> np.ndarray:
        """``decay`` in dB/m (``20 log10(e) = 8.686`` dB per neper)."""
        return NEPER_TO_DB * self.decay

    def plot(self, ax=None):
        """Wavenumber of each wave against frequency (faint where it decays fast), stop bands shaded.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
        """
        ax = axes(ax)
        f = np.asarray(self.frequency_hz)
        for i in range(self.wavenumber.shape[1]):
            ax.plot(f, self.wavenumber[:, i] * self.spacing / np.pi, lw=1.2, label=f"wave {i + 1}")
        for lo, hi in self.stop_bands_hz:
            ax.axvspan(lo, hi, color="0.85", lw=0)
        ax.axvline(self.pinned_pinned_hz, color="0.3", ls=":", lw=1.0, label="pinned-pinned")
        ax.set_xlabel("frequency f [Hz]")
        ax.set_ylabel("wavenumber Re b d / pi [-]")
        ax.set_title(f"free waves, supports every {self.spacing:g} m (stop bands shaded)")
        ax.legend(loc="best", fontsize="small")
        return ax


@dataclass(frozen=True)
class MovingReceptance(Result):
    """The rail under a moving harmonic load on discrete supports: the amplitudes ``a_n`` [m/N].

    For a force ``F exp(i 2 pi f t)`` at ``x' = x0 + V t``, the rail under it moves
    ``u(t) = F exp(i 2 pi f t) sum_n a_n exp(i 2 pi n V t / d)`` (docs/periodic.md).

    Attributes
    ----------
    frequency_hz : ndarray, shape (n,)
        The load's frequency ``f`` [Hz].
    harmonics : ndarray of int, shape (2H + 1,)
        ``n = -H..H``, ascending.
    amplitude : complex ndarray, shape (n, 2H + 1)
        ``a_n`` [m/N].
    speed : float
        ``V`` [m/s].
    load_position : float
        ``x0`` [m], the load's position at ``t = 0`` from support 0.
    spacing : float
        ``d`` [m].
    error : ndarray, shape (n,)
        Estimated absolute error of each row [m/N] (quadrature and truncation; 0 at ``V = 0``).
    """

    frequency_hz: np.ndarray
    harmonics: np.ndarray
    amplitude: np.ndarray
    speed: float
    load_position: float
    spacing: float
    error: np.ndarray = field(default=None)

    UNITS = {"frequency_hz": "Hz", "amplitude": "m/N", "speed": "m/s", "load_position": "m", "spacing": "m",
             "error": "m/N"}
    #: ``to_dict()``: ``amplitude`` (n, 2H+1, 2), complex as ``[re, im]``.
    FIELDS = ("units", "speed", "load_position", "spacing", "harmonics", "frequency_hz", "amplitude", "error")
    KEYS = {"speed": "speed_m_per_s", "load_position": "load_position_m", "spacing": "spacing_m"}

    def field_value(self, name: str):
        """What ``to_dict()`` writes for ``name``: ``error`` is zeros where none was estimated.

        Parameters
        ----------
        name : str
            An entry of :attr:`FIELDS`.

        Returns
        -------
        object
            The attribute's value.
        """
        if name == "error" and self.error is None:
            return np.zeros(len(self.frequency_hz))
        return getattr(self, name)

    @property
    def sideband_frequency_hz(self) -> np.ndarray:
        """``f + n V / d`` [Hz], shape (n, 2H + 1): the fixed-frame frequency of each harmonic of ``u(t)``."""
        return self.frequency_hz[:, None] + self.harmonics[None, :] * self.speed / self.spacing

    def plot(self, ax=None):
        """``|a_n|`` against the load's frequency, one line per harmonic.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
        """
        ax = axes(ax)
        mag = np.abs(self.amplitude)
        for j, h in enumerate(self.harmonics):
            if np.any(mag[:, j] > 0):
                ax.semilogy(self.frequency_hz, mag[:, j], label=f"n = {int(h)}")
        ax.set_xlabel("load frequency f [Hz]")
        ax.set_ylabel("|a_n| [m/N]")
        ax.set_title(f"moving harmonic load, V = {self.speed:g} m/s, supports every {self.spacing:g} m")
        ax.legend(loc="best", fontsize="small")
        return ax


@dataclass(frozen=True)
class PeriodicFRF(FRF):
    """The FRF of a vehicle on discrete supports: the excited harmonic, plus :attr:`sidebands`.

    The fields of :class:`symbogie.analysis.frf.FRF` keep their meaning at the excited frequency
    (the ``n = 0`` harmonic of :attr:`sidebands`).

    Attributes
    ----------
    frequency_hz : ndarray, shape (n_freq,)
        Frequencies [Hz].
    contact_force : complex ndarray, shape (n_freq, n_wheels)
        ``dQ_i / r0`` [N/m] at the excited frequency.
    wheel : complex ndarray, shape (n_freq, n_wheels)
        ``z_i / r0`` [m/m].
    rail : complex ndarray, shape (n_freq, n_wheels)
        ``w_i / r0`` [m/m].
    speed : float or None
        ``V`` [m/s].
    sidebands : Sidebands
        Every harmonic ``f + n V/d``, ``|n| <= H``.
    harmonics_used : int
        ``H``, the harmonics reported (the balance is solved with ``GUARD_HARMONICS`` more,
        :data:`symbogie.analysis.periodic.harmonic_balance.GUARD_HARMONICS`).
    truncation_change : float
        Largest change of the excited contact forces [N/m], relative to their largest value, between
        the balance's truncation and one harmonic fewer: how well the truncation has converged.
    """

    sidebands: Sidebands = None
    harmonics_used: int = 0
    truncation_change: float = 0.0

    def to_dict(self) -> dict:
        """JSON-ready: the FRF's fields and ``sidebands`` (:meth:`Sidebands.to_dict`), the truncation."""
        out = super().to_dict()
        out["sidebands"] = self.sidebands.to_dict()
        out["harmonics_used"] = int(self.harmonics_used)
        out["truncation_change"] = float(self.truncation_change)
        return out


@dataclass(frozen=True)
class SleeperPassing(Result):
    """The steady state of a vehicle on a smooth rail over discrete supports: the parametric excitation.

    Contact force of wheel ``i``: ``P_i(t) = sum_n P_{i,n} exp(i 2 pi n V t / d)``, two-sided,
    ``P_{i,-n} = conj(P_{i,n})``, ``P_{i,0}`` the static load (docs/periodic.md).

    Attributes
    ----------
    harmonics : ndarray of int, shape (2H + 1,)
        ``n = -H..H``.
    frequency_hz : ndarray, shape (2H + 1,)
        ``n V / d`` [Hz].
    contact_force : complex ndarray, shape (n_wheels, 2H + 1)
        ``P_{i,n}`` [N].
    rail : complex ndarray, shape (n_wheels, 2H + 1)
        Harmonics of the rail displacement under each wheel [m].
    wheel : complex ndarray, shape (n_wheels, 2H + 1)
        Harmonics of each wheel's displacement [m].
    position : ndarray, shape (n_pos,)
        Positions [m] of the leading wheel over one bay, from ``load_position`` on.
    rail_deflection : ndarray, shape (n_wheels, n_pos)
        The rail deflection under each wheel [m] (down) while the leading wheel is at ``position``.
    speed : float
        ``V`` [m/s].
    spacing : float
        ``d`` [m].
    load_position : float
        Leading wheel's position at ``t = 0`` [m] from support 0.
    mean_power : ndarray, shape (n_wheels,)
        Mean power [W] each contact force feeds into the track (``> 0`` into a damped track).
    truncation_change : float
        Largest change of ``P_{i,n}``, ``0 < |n| <= H - 1``, between ``H - 1`` and ``H`` harmonics,
        relative to the largest of them.
    """

    harmonics: np.ndarray
    frequency_hz: np.ndarray
    contact_force: np.ndarray
    rail: np.ndarray
    wheel: np.ndarray
    position: np.ndarray
    rail_deflection: np.ndarray
    speed: float
    spacing: float
    load_position: float
    mean_power: np.ndarray
    truncation_change: float = 0.0

    UNITS = {"frequency_hz": "Hz", "contact_force": "N", "rail": "m", "wheel": "m", "position": "m",
             "rail_deflection": "m", "speed": "m/s", "spacing": "m", "load_position": "m", "mean_power": "W"}
    #: ``to_dict()``: forces and displacements, complex as ``[re, im]``.
    FIELDS = ("units", "speed", "spacing", "load_position", "harmonics", "truncation_change", "frequency_hz",
              "contact_force", "rail", "wheel", "position", "rail_deflection", "mean_power")
    KEYS = {"speed": "speed_m_per_s", "spacing": "spacing_m", "load_position": "load_position_m"}

    def plot(self, ax=None):
        """The rail deflection under each wheel over one bay (down drawn down), supports marked.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
        """
        ax = axes(ax)
        for i in range(self.rail_deflection.shape[0]):
            ax.plot(self.position, 1e3 * self.rail_deflection[i], label=f"wheel {i + 1}")
        lo, hi = float(self.position[0]), float(self.position[-1])
        for j in range(int(np.ceil(lo / self.spacing)), int(np.floor(hi / self.spacing)) + 1):
            ax.axvline(j * self.spacing, color="0.6", lw=0.8, ls=":")
        ax.invert_yaxis()
        ax.set_xlabel("leading wheel position x' [m] from support 0")
        ax.set_ylabel("rail deflection under the wheel [mm] (down)")
        ax.set_title(f"sleeper passing, V = {self.speed:g} m/s ({self.speed / self.spacing:g} Hz)")
        ax.legend(loc="best", fontsize="small")
        return ax
