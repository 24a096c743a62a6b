"""Wheels on the track: frequency response to harmonic roughness, and dead-load deflection.

Coupled system (docs/theory.md, :eq:`eq-bogie` and :eq:`eq-frf`; paper eqs 11-13 with corrected signs).
With ``G_ij = G(x_i - x_j)`` (receiver ``i``, source ``j``), ``G_H = 1/kH`` and
``G_w,i = -1/(w^2 M_i)``:

.. math::

    \\sum_j \\left[G_{ij} + \\delta_{ij}(G_H + G_{w,i})\\right] \\Delta Q_j = -r_i, \\qquad
    r_i = e^{-i w a_i / V},

rail at the contact ``w_i = sum_j G_ij dQ_j`` and wheel ``z_i = dQ_i / (w^2
M_i) = -G_w,i dQ_i`` (the paper prints ``+G_w``: a sign slip). Everything is
per unit roughness amplitude ``r0`` with phase zero at the leading wheel.

A vehicle with bogie frames and a car body (docs/theory.md, :ref:`theory-vehicle`) replaces
``diag(G_w,i)`` by its wheel receptance matrix ``H_v(w)``
(:func:`symbogie.numeric.vehicle.wheel_receptance`):

.. math::

    (G + I/k_H + H_v)\\,\\Delta Q = -r, \\qquad z = -H_v \\Delta Q, \\qquad w = G \\Delta Q .

Free wheels (no bogies) give exactly today's ``H_v = diag(-1/(w^2 M_i))``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..model.vehicle import Model, check_model
from ..numeric.green import green, track_roots
from ..numeric.limits import check_limits
from ..numeric.receptance import as_frequencies, as_positions
from ..numeric.vehicle import wheel_receptance
from ..results import QUANTITIES, ArrayResult, Result, frf_legend_outside, plot_deflection, plot_frf

__all__ = [
    "FRF",
    "Deflection",
    "frf",
    "deflection",
    "system_matrix",
    "receptance_matrix",
    "vehicle_receptance",
    "roughness_phase",
]


@dataclass(frozen=True)
class FRF(Result):
    """Frequency response functions of the wheels per unit roughness amplitude.

    A record of the result family (:class:`symbogie.results.Result`): ``to_dict()`` with units,
    ``plot()``; it unpacks as ``f, contact_force, wheel, rail = frf(...)``.

    Attributes
    ----------
    frequency_hz : ndarray, shape (n_freq,)
        Frequencies [Hz].
    contact_force : complex ndarray, shape (n_freq, n_wheels)
        ``dQ_i / r0`` [N/m], positive in compression.
    wheel : complex ndarray, shape (n_freq, n_wheels)
        ``z_i / r0`` [m/m], wheel displacement, positive downward.
    rail : complex ndarray, shape (n_freq, n_wheels)
        ``w_i / r0`` [m/m], rail displacement under wheel ``i``.
    speed : float or None
        ``V`` [m/s] of the vehicle (None when not known).
    """

    frequency_hz: np.ndarray
    contact_force: np.ndarray
    wheel: np.ndarray
    rail: np.ndarray
    speed: float | None = None

    #: Units of the fields, written in ``to_dict()["units"]``.
    UNITS: ClassVar[dict] = {"frequency_hz": "Hz", "wheel": "m/m", "rail": "m/m", "contact_force": "N/m"}
    #: ``to_dict()``: ``n_wheels``, ``units``, ``speed_m_per_s`` (if known), the grid and the responses
    #: (each ``(n_freq, n_wheels, 2)``); the same document as the CLI's ``frf --json``.
    FIELDS: ClassVar[tuple] = ("n_wheels", "units", "speed", "frequency_hz", "wheel", "rail", "contact_force")
    KEYS: ClassVar[dict] = {"speed": "speed_m_per_s"}
    OPTIONAL: ClassVar[tuple] = ("speed",)

    @property
    def n_wheels(self) -> int:
        """Number of wheels (columns of each response array)."""
        return self.contact_force.shape[1]

    def __iter__(self):
        """``f, contact_force, wheel, rail = frf(...)``: the fields in that order."""
        return iter((self.frequency_hz, self.contact_force, self.wheel, self.rail))

    def plot(self, ax=None, quantity: str = "contact_force"):
        """Magnitude of one response against frequency, one line per wheel (:func:`symbogie.results.plot_frf`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.
        quantity : str, optional
            ``'contact_force'`` [N/m] (default), ``'wheel'`` or ``'rail'`` [m/m].

        Returns
        -------
        matplotlib.axes.Axes
            With labelled axes and units.

        Raises
        ------
        ValueError
            For an unknown ``quantity``.
        """
        if quantity not in QUANTITIES:
            raise ValueError(f"quantity: expected 'contact_force', 'wheel' or 'rail', got {quantity!r}")
        ax = plot_frf(ax, self.frequency_hz, getattr(self, quantity), quantity, legend=False)
        frf_legend_outside(ax, ncol=min(self.n_wheels, 4))
        if self.speed is not None:
            ax.set_title(f"response to unit roughness, V = {float(self.speed):g} m/s")
        return ax


class Deflection(ArrayResult):
    """The dead-load rail deflection [m] at positions ``x``, with the wheels that cause it.

    Parameters
    ----------
    values : array_like
        Deflection [m], shape (n_x,), positive downward.
    x, wheel_positions, static_load, speed
        As below (positional after ``values``, or by keyword).

    Attributes
    ----------
    x : ndarray, shape (n_x,)
        Positions [m] relative to the leading wheel, positive ahead.
    wheel_positions : ndarray, shape (n_wheels,)
        ``x_i = -a_i`` [m].
    static_load : ndarray, shape (n_wheels,)
        ``Q0_i`` [N].
    speed : float
        ``V`` [m/s].
    """

    VALUES = "deflection"
    META = ("x", "wheel_positions", "static_load", "speed")
    UNITS = {"deflection": "m"}
    KEYS = {"x": "x_m", "wheel_positions": "wheel_positions_m", "static_load": "static_load_n",
            "speed": "speed_m_per_s"}

    def plot(self, ax=None):
        """The deflection against position, downward drawn down, the wheels marked.

        Drawn by :func:`symbogie.results.plot_deflection`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
            With labelled axes and units.
        """
        ax = plot_deflection(ax, self.x, {f"V = {float(self.speed):g} m/s": np.asarray(self)},
                             self.wheel_positions)
        ax.set_title("rail deflection under the static wheel loads")
        return ax


def _offsets(model: Model):
    """Unique ``s = x_i - x_j`` and the index map (n_wheels, n_wheels) into them."""
    x = np.asarray(model.vehicle.positions)
    s = x[:, None] - x[None, :]
    uniq, inverse = np.unique(np.round(s, 12), return_inverse=True)
    return uniq, inverse.reshape(s.shape)


def receptance_matrix(model: Model, omega) -> np.ndarray:
    """``G_ij(w) = G(x_i - x_j)`` [m/N] for every frequency: shape (n, n_wheels, n_wheels).

    Receiver ``i``, source ``j``, wheel positions ``x_i = -a_i`` (docs/theory.md,
    :eq:`eq-bogie`); ``G`` is the moving-frame rail receptance of docs/theory.md, :eq:`eq-residue`.
    ``omega`` may be complex (poles); then the roots' sides are continued from
    the real axis (:func:`symbogie.numeric.green.track_roots`).

    Parameters
    ----------
    model : Model
        Track, wheel positions and speed ``V``.
    omega : complex or array_like of complex
        Angular frequencies ``w`` [rad/s], real or complex (``Im w > 0`` is a
        decaying ``exp(i w t)``).

    Returns
    -------
    complex ndarray, shape (n_omega, n_wheels, n_wheels)
        ``G(x_i - x_j)`` [m/N] for each frequency.
    """
    omega = np.atleast_1d(np.asarray(omega))
    uniq, index = _offsets(model)
    g = green(track_roots(model.track, omega, model.speed), uniq)
    return g[:, index]


def vehicle_receptance(model: Model, omega) -> np.ndarray:
    """The vehicle's wheel receptance ``H_v(w)`` [m/N], shape (n, n_wheels, n_wheels).

    ``diag(-1/(w^2 M_i))`` for free wheels (docs/theory.md, :eq:`eq-bogie`); the wheel block
    of ``D(w)^{-1}`` with bogie frames and a body (docs/theory.md, :eq:`eq-hv`, see
    :func:`symbogie.numeric.vehicle.wheel_receptance`). Wheel ``z = -H_v dQ``.

    Parameters
    ----------
    model : Model
        The vehicle's wheels, bogies and body (the track is not used).
    omega : complex or array_like of complex
        Angular frequencies ``w`` [rad/s], finite and nonzero; may be complex.

    Returns
    -------
    complex ndarray, shape (n_omega, n_wheels, n_wheels)
        ``H_v(w)`` [m/N].

    Raises
    ------
    ValueError
        If ``model`` is not a Model or an ``omega`` is zero or not finite.
    """
    check_model(model)
    return wheel_receptance(model.vehicle, omega)


def system_matrix(model: Model, omega) -> np.ndarray:
    """``A(w) = G + I/kH + H_v`` [m/N], shape (n, n_wheels, n_wheels); ``A dQ = -r``.

    The coupled wheel-rail system of docs/theory.md, :eq:`eq-bogie` (paper eqs 11-13 with
    corrected signs), with free wheels:

    .. math::

        A_{ij}(\\omega) = G(x_i - x_j) + \\delta_{ij}\\left(\\frac{1}{k_H} - \\frac{1}{\\omega^2 M_i}\\right),
        \\qquad \\sum_j A_{ij}\\,\\Delta Q_j = -r_i ;

    with bogie frames and a body ``diag(-1/(w^2 M_i))`` is replaced by the
    vehicle's wheel receptance ``H_v(w)`` (docs/theory.md, :eq:`eq-coupled-vehicle`,
    :func:`vehicle_receptance`): ``A = G + I/k_H + H_v``.
    The zeros of ``det A`` in complex ``omega`` are the poles of the coupled
    system (with bogies, ``det A`` also has poles: the modes of the vehicle in
    the air, where ``det D(w) = 0``).

    Parameters
    ----------
    model : Model
        Track, wheel masses ``M_i``, contact stiffness ``kH`` and speed ``V``.
    omega : complex or array_like of complex
        Angular frequencies ``w`` [rad/s], nonzero (``G_w = -1/(w^2 M)``);
        may be complex, with root sides continued from the real axis.

    Returns
    -------
    complex ndarray, shape (n_omega, n_wheels, n_wheels)
        ``A(w)`` [m/N].

    Raises
    ------
    ValueError
        If an ``omega`` is zero or not finite (the wheel receptance is infinite at ``w = 0``).
    """
    omega = np.atleast_1d(np.asarray(omega))
    bad = (omega == 0) | ~np.isfinite(omega)
    if bad.any():
        raise ValueError(f"omega: must be finite and nonzero, got {omega[bad][0]!r}")
    A = receptance_matrix(model, omega)  # a fresh array: the vehicle's terms are added in place
    _add_vehicle(model, omega, A)
    return A


def _add_vehicle(model: Model, omega: np.ndarray, A: np.ndarray) -> None:
    """``A += I/kH + H_v`` in place (free wheels: the same arithmetic as ``1/kH - 1/(w^2 M_i)``)."""
    v = model.vehicle
    M = np.asarray(v.masses)
    idx = np.arange(len(M))
    if not v.has_suspension:
        A[:, idx, idx] += 1.0 / v.contact_stiffness - 1.0 / (omega[:, None] ** 2 * M[None, :])
        return
    A += wheel_receptance(v, omega)
    A[:, idx, idx] += 1.0 / v.contact_stiffness


def roughness_phase(model: Model, omega) -> np.ndarray:
    """``r_i / r0 = exp(-i w a_i / V)``, shape (n, n_wheels): the roughness seen by each wheel.

    Harmonic roughness ``r(x') = r0 exp(i w x' / V)`` under wheel ``i`` at ``x'_i = V t - a_i``
    (docs/theory.md, :eq:`eq-roughness`; the phase is zero at the leading wheel).

    Parameters
    ----------
    model : Model
        The wheel offsets ``a_i`` [m] and the speed ``V`` [m/s] (> 0).
    omega : array_like
        Circular frequencies ``w`` [rad/s].

    Returns
    -------
    complex ndarray, shape (n, n_wheels)
        ``exp(-i w a_i / V)``.
    """
    a = np.asarray(model.vehicle.offsets)
    return np.exp(-1j * np.atleast_1d(omega)[:, None] * a[None, :] / model.speed)


def _require_moving(model: Model) -> None:
    check_model(model)
    if model.speed <= 0:
        raise ValueError(
            f"vehicle.speed: an FRF to moving roughness needs V > 0 (travel in +x), got {model.speed!r}"
        )


def frf(model: Model, frequency_hz) -> FRF:
    """Frequency response of wheels, rail and contact forces to harmonic roughness.

    Roughness ``r(x') = r0 exp(i w x'/V)`` (wavelength ``2 pi V / w``): wheel
    ``i`` sees ``r0 exp(i w t) exp(-i w a_i / V)`` (docs/theory.md, :eq:`eq-roughness`). At
    ``f = 0`` the limit is taken: the wheels follow the roughness, no dynamic
    force. With bogie frames and a body the wheel is ``z = -H_v dQ`` (docs/theory.md,
    :eq:`eq-coupled-vehicle`); free wheels ``z_i = dQ_i / (w^2 M_i)`` (:eq:`eq-frf`).

    Parameters
    ----------
    model : Model
        Track and vehicle; ``vehicle.speed`` must be > 0.
    frequency_hz : array_like
        Frequencies [Hz], finite, >= 0.

    Returns
    -------
    FRF
        ``contact_force`` [N/m], ``wheel`` and ``rail`` [m/m], each (n_freq, n_wheels).

    Raises
    ------
    ValueError
        If ``V <= 0`` or a frequency is negative or not finite.
    """
    _require_moving(model)
    f = as_frequencies(frequency_hz)
    check_limits(model.track, model.speed, f, speed_name="vehicle.speed")  # the documented valid range, up front
    omega = 2.0 * np.pi * f
    n_w = model.vehicle.n_wheels
    dQ = np.zeros((f.size, n_w), dtype=complex)
    wheel = np.zeros_like(dQ)
    rail = np.zeros_like(dQ)
    moving = omega > 0
    r = roughness_phase(model, omega)
    wheel[~moving] = r[~moving]
    M = np.asarray(model.vehicle.masses)
    rows = np.flatnonzero(moving)
    sprung = model.vehicle.has_suspension
    for start in range(0, rows.size, FRF_CHUNK):  # memory stays bounded for long grids
        idx = rows[start : start + FRF_CHUNK]
        w = omega[idx]
        if sprung:  # A = G + I/kH + H_v (docs/theory.md, :eq:`eq-coupled-vehicle`); wheel z = -H_v dQ
            G = receptance_matrix(model, w)
            H = wheel_receptance(model.vehicle, w)
            A = G + H
            k = np.arange(n_w)
            A[:, k, k] += 1.0 / model.vehicle.contact_stiffness
            q = _solve(A, -r[idx])
            dQ[idx] = q
            rail[idx] = np.matmul(G, q[:, :, None])[:, :, 0]
            wheel[idx] = -np.matmul(H, q[:, :, None])[:, :, 0]
            continue
        # A = G + diag(G_H + G_w) built in place (no copy of G): only the diagonal differs
        A = receptance_matrix(model, w)
        k = np.arange(n_w)
        G_diag = A[:, k, k].copy()
        A[:, k, k] += 1.0 / model.vehicle.contact_stiffness - 1.0 / (w[:, None] ** 2 * M[None, :])
        q = _solve(A, -r[idx])
        A[:, k, k] = G_diag  # back to G
        dQ[idx] = q
        rail[idx] = np.matmul(A, q[:, :, None])[:, :, 0]
        wheel[idx] = q / (w[:, None] ** 2 * M[None, :])
    return FRF(f, dQ, wheel, rail, speed=float(model.speed))


#: Frequencies per block in :func:`frf` (bounds the (n, n_wheels, n_wheels) temporaries).
FRF_CHUNK = 16384


def _solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``x`` with ``A x = b`` for a batch (n, m, m), (n, m).

    Gaussian elimination with partial pivoting (as LAPACK ``zgesv``), written
    out over the batch for ``m <= 4``, where a per-matrix LAPACK call costs more
    than the arithmetic; :func:`numpy.linalg.solve` otherwise.
    """
    n, m = b.shape
    if m > 4:
        return np.linalg.solve(A, b[:, :, None])[:, :, 0]
    U = np.concatenate([A, b[:, :, None]], axis=2)  # augmented, (n, m, m+1)
    rows = np.arange(n)
    for k in range(m):
        mag = np.abs(U[:, k:, k].real) + np.abs(U[:, k:, k].imag)
        p = k + np.argmax(mag, axis=1)
        if np.any(p != k):
            top = U[rows, k].copy()
            U[rows, k] = U[rows, p]
            U[rows, p] = top
        piv = U[:, k, k]
        if k + 1 < m:
            factor = U[:, k + 1 :, k] / piv[:, None]
            U[:, k + 1 :, k:] -= factor[:, :, None] * U[:, None, k, k:]
    x = np.empty((n, m), dtype=U.dtype)
    for k in range(m - 1, -1, -1):
        acc = U[:, k, m] - np.einsum("nj,nj->n", U[:, k, k + 1 : m], x[:, k + 1 :]) if k + 1 < m else U[:, k, m]
        x[:, k] = acc / U[:, k, k]
    return x


def deflection(model: Model, x) -> np.ndarray:
    """Rail deflection [m] under the static wheel loads, at the model's speed.

    ``w(x) = sum_j Q0_j G(x - x_j; w = 0)`` with ``x_j = -a_j`` (docs/theory.md, :eq:`eq-deflection`).

    Parameters
    ----------
    model : Model
        Track, static wheel loads ``Q0_j`` and speed ``V`` (``V = 0``: static).
    x : array_like
        Positions [m] relative to the leading wheel, positive ahead.

    Returns
    -------
    Deflection
        A real ndarray, shape (n_x,), of the deflection [m], positive downward (real up to
        round-off), that also carries ``x``, ``wheel_positions``, ``static_load`` and
        ``speed`` and has ``to_dict()`` and ``plot()``.
    """
    check_model(model)
    xs = as_positions(x)
    check_limits(model.track, model.speed, None, speed_name="vehicle.speed")  # the documented valid range
    xw = np.asarray(model.vehicle.positions)
    Q = np.asarray(model.vehicle.loads)
    roots = track_roots(model.track, np.array([0.0]), model.speed)
    g = green(roots, (xs[:, None] - xw[None, :]).ravel())[0].reshape(xs.size, xw.size)
    return Deflection((g @ Q).real, x=xs, wheel_positions=xw, static_load=Q, speed=float(model.speed))
