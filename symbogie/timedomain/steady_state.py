"""Steady states fitted to time-domain runs: the FRF per unit roughness and its estimate's fit.

:func:`frf_estimate` runs :func:`~symbogie.timedomain.simulate.simulate` under a harmonic
roughness and fits the steady state, the time-domain counterpart of :func:`symbogie.frf`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..model.vehicle import Model
from .excitation import Harmonic
from .results import FRFEstimate
from .simulate import check_number, float_array, require_model, simulate

__all__ = ["frf_estimate"]


def _harmonic_fit(time, series, frequency_hz: float, settle: float) -> np.ndarray:
    """Least-squares ``c + p cos(w t) + s sin(w t)`` over ``t >= settle``; the complex amplitude ``p - i s``."""
    sel = time >= settle - 1e-12
    wt = 2 * np.pi * frequency_hz * time[sel]
    basis = np.column_stack([np.ones_like(wt), np.cos(wt), np.sin(wt)])
    coef, *_ = np.linalg.lstsq(basis, series[sel], rcond=None)
    return coef[1] - 1j * coef[2]


def frf_estimate(model: Model, frequency_hz, dt: float = 1e-4, element_length: float = 0.1,
                 settle: float = 0.3, window: float | None = None, amplitude: float = 1e-6,
                 **kwargs) -> FRFEstimate:
    """The FRF per unit roughness from one time-domain run (linear contact, harmonic roughness).

    One run per frequency: the rail carries the harmonic roughness
    ``r = r0 cos(k (x' - x'_s))``, ``k = 2 pi f / V`` (model notes sec. 3, so the
    leading wheel meets ``r0 cos(w t)``); the static loads are set to zero (the
    system is linear), and after ``settle`` seconds the histories are fitted by
    least squares with ``c + p cos w t + s sin w t``: the complex amplitude
    ``H = (p - i s) / r0`` is the estimate of the frequency-domain ``H exp(i w t)``.

    Parameters
    ----------
    model : Model
        Track and vehicle, ``speed`` [m/s] > 0.
    frequency_hz : array_like
        Distinct frequencies [Hz], > 0.
    dt : float, optional
        Time step [s] (default 1e-4).
    element_length : float, optional
        ``h`` [m] (default 0.1).
    settle : float, optional
        Time [s] before the fit window (transient decay), default 0.3.
    window : float, optional
        Fit window [s]; default the larger of 0.1 s and 4 periods.
    amplitude : float, optional
        ``r0`` [m] of each harmonic (default 1e-6; the result is per unit ``r0``).
    **kwargs
        Passed to :func:`simulate` (``margin``, ``absorber_length``, ``alpha``, ...).

    Returns
    -------
    FRFEstimate
        ``contact_force`` [N/m], ``wheel`` and ``rail`` [m/m], each (n_freq, n_wheels).

    Raises
    ------
    ValueError
        If ``V <= 0``, a frequency is not > 0, frequencies repeat, or ``dt``, ``element_length``,
        ``window``, ``amplitude`` are not > 0 or ``settle`` is negative (each naming the parameter).
    """
    require_model(model)
    V = model.speed
    if not V > 0:
        raise ValueError(f"vehicle.speed: an FRF to moving roughness needs V > 0 [m/s], got {V!r}")
    f = np.atleast_1d(float_array("frequency_hz", frequency_hz))
    if f.size == 0 or np.any(~np.isfinite(f)) or np.any(f <= 0):
        raise ValueError(f"frequency_hz: expected finite frequencies > 0 [Hz], got {frequency_hz!r}")
    if np.unique(f).size != f.size:
        raise ValueError(f"frequency_hz: frequencies must be distinct, got {frequency_hz!r}")
    dt = check_number("dt", dt, positive=True)
    element_length = check_number("element_length", element_length, positive=True)
    settle = check_number("settle", settle, nonnegative=True)
    window = None if window is None else check_number("window", window, positive=True)
    amplitude = check_number("amplitude", amplitude, positive=True)
    start = kwargs.pop("start", 0.0)
    quiet = replace(model, vehicle=replace(model.vehicle, static_load=0.0))
    out = {name: np.zeros((f.size, model.vehicle.n_wheels), dtype=complex) for name in ("contact_force", "wheel",
                                                                                         "rail")}
    results, windows = [], []
    for k, fk in enumerate(f):
        win = max(0.1, 4.0 / fk) if window is None else window
        windows.append(win)
        lam = V / fk
        exc = Harmonic(lam, amplitude, phase=-2 * np.pi * start / lam)
        res = simulate(quiet, settle + win, dt=dt, excitation=exc, contact="linear", element_length=element_length,
                       start=start, **kwargs)
        results.append(res)
        for name, series in (("contact_force", res.contact_force), ("wheel", res.wheel_displacement),
                             ("rail", res.rail_displacement)):
            out[name][k] = _harmonic_fit(res.time, series, fk, settle) / amplitude
    return FRFEstimate(frequency_hz=f, results=tuple(results), speed=float(V), dt=float(dt),
                       element_length=float(element_length), settle=float(settle), window=np.asarray(windows),
                       amplitude=float(amplitude), **out)
