r"""Steady states fitted to time-domain runs: the FRF per unit roughness, its sidebands, sleeper passing.

:func:`frf_estimate` runs :func:`~symbogie.timedomain.simulate.simulate` under a harmonic
roughness and fits the steady state, the time-domain counterpart of :func:`symbogie.frf`. On
discrete supports (a track with a ``spacing`` ``d``) the steady state is not harmonic: the
wheel sees the support stiffness vary with the period ``d/V``, so the response to a roughness
``r0 exp(i W t)`` is ``X(t) = r0 exp(i W t) sum_n X_n exp(i n w_d t)``, ``w_d = 2 pi V/d``
(docs/timedomain.md, :ref:`td-sidebands`). Two runs, under ``r0 cos`` and ``r0 sin``, give the
complex response ``X = X_cos + i X_sin``; ``X(t) exp(-i W t)`` is ``d/V``-periodic, and its
Fourier coefficients, fitted by least squares over whole periods, are the ``X_n``.
:func:`sleeper_passing_estimate` fits the same harmonics to the contact force of a smooth
rail under the static loads alone (the parametric excitation).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..model.validate import InputTypeError
from ..model.vehicle import Model
from .excitation import Harmonic, Smooth
from .results import FRFEstimate, Sidebands, SleeperPassingEstimate
from .simulate import check_number, float_array, require_model, simulate

__all__ = ["frf_estimate", "sleeper_passing_estimate", "MAX_HARMONICS"]

#: Largest number of harmonics ``H`` of the sidebands and of sleeper passing.
MAX_HARMONICS = 20
#: Harmonics fitted beyond ``H`` (and dropped), so that the truncation does not leak into ``|n| <= H``.
EXTRA_HARMONICS = 4


def _harmonic_fit(time, series, frequency_hz: float, settle: float) -> np.ndarray:
    """Least-squares ``c + p cos(w t) + s sin(w t)`` over ``t >= settle``; the complex amplitude ``p - i s``."""
    sel = time >= settle - 1e-12
    wt = 2 * np.pi * frequency_hz * time[sel]
    basis = np.column_stack([np.ones_like(wt), np.cos(wt), np.sin(wt)])
    coef, *_ = np.linalg.lstsq(basis, series[sel], rcond=None)
    return coef[1] - 1j * coef[2]


def _periodic_fit(time, series, settle: float, window: float, base_hz: float, passing_hz: float,
                  harmonics: int) -> np.ndarray:
    """Fourier coefficients ``c_n``, ``n = -H..H``, of ``series(t) exp(-i 2 pi base t)`` over the window.

    Least squares on ``exp(i 2 pi n passing t)``, ``|n| <= H +`` :data:`EXTRA_HARMONICS`, over the
    ``round(window / dt)`` samples from ``settle`` (whole periods: the basis is orthogonal there);
    shape ``(2H+1,) + series.shape[1:]``. With a ``base_hz``, what of ``series`` does not follow the
    excitation is fitted too and dropped: its components at the passing harmonics themselves,
    ``m passing`` [Hz] (``exp(i 2 pi (m passing - base) t)`` after demodulation; ``m = 0`` is a
    constant, as the continuous fit's ``c``, an undamped drift), each where no fitted sideband
    meets it within one cycle of the window. They are the same in the cosine and the sine run, so
    the complex response keeps them; a window that is not a whole number of periods of ``base``
    would otherwise leak them into the sidebands.
    """
    dt = time[1] - time[0]
    i0 = int(round(settle / dt))
    sel = slice(i0, i0 + int(round(window / dt)))
    t = time[sel]
    n = np.arange(-harmonics - EXTRA_HARMONICS, harmonics + EXTRA_HARMONICS + 1)
    basis = np.exp(2j * np.pi * passing_hz * np.outer(t, n))
    if base_hz:
        offset = np.abs(base_hz + (n[None, :] - n[:, None]) * passing_hz)  # [m, n]: m passing vs base + n passing
        m = n[np.min(offset, axis=1) * window >= 1.0]
        basis = np.column_stack([basis, np.exp(2j * np.pi * np.outer(t, m * passing_hz - base_hz))])
    data = series[sel] * np.exp(-2j * np.pi * base_hz * t).reshape((-1,) + (1,) * (series.ndim - 1))
    coef, *_ = np.linalg.lstsq(basis, data, rcond=None)
    return coef[EXTRA_HARMONICS:EXTRA_HARMONICS + 2 * harmonics + 1]


def _check_harmonics(harmonics, passing_hz: float, dt: float) -> int:
    """``H`` as an int in ``[0, MAX_HARMONICS]`` whose fitted harmonics ``dt`` resolves, or a ValueError naming it."""
    if isinstance(harmonics, bool) or not isinstance(harmonics, (int, np.integer)):
        raise InputTypeError(f"harmonics: expected an integer 0 .. {MAX_HARMONICS}, got {harmonics!r}")
    if not 0 <= harmonics <= MAX_HARMONICS:
        raise ValueError(f"harmonics: expected 0 .. {MAX_HARMONICS}, got {harmonics!r}")
    top = (harmonics + EXTRA_HARMONICS) * passing_hz
    if top >= 0.5 / dt:
        raise ValueError(f"harmonics: {harmonics!r} (fitted up to {harmonics + EXTRA_HARMONICS} x V/d = {top:.4g} Hz) "
                         f"is beyond what dt = {dt!r} s resolves (Nyquist {0.5 / dt:.4g} Hz)")
    return int(harmonics)


def _whole_periods(window: float, period: float) -> float:
    """``window`` rounded up to a whole number of periods (at least one) [s]."""
    return period * max(int(np.ceil(window / period - 1e-9)), 1)


def _load_position(load_position, kwargs) -> float:
    """``load_position`` [m], or the older keyword ``start`` of :func:`simulate` (not both)."""
    x0 = check_number("load_position", load_position)
    if "start" in kwargs:
        start = check_number("start", kwargs.pop("start"))
        if x0 != 0.0:
            raise ValueError(f"start: give the leading wheel's position once, as load_position (got start={start!r} "
                             f"and load_position={load_position!r})")
        x0 = start
    return x0


def frf_estimate(model: Model, frequency_hz, dt: float = 1e-4, element_length: float = 0.1,
                 settle: float = 0.3, window: float | None = None, amplitude: float = 1e-6,
                 load_position: float = 0.0, harmonics: int = 3, loss_factor_frequency_hz: float | None = None,
                 **kwargs) -> FRFEstimate:
    """The FRF per unit roughness from time-domain runs (linear contact, harmonic roughness); sidebands on sleepers.

    One run per frequency: the rail carries the harmonic roughness
    ``r = r0 cos(k (x' - x'_0))``, ``k = 2 pi f / V`` (docs/theory.md, :eq:`eq-roughness`, so the
    leading wheel, at ``x'_0 = load_position`` at ``t = 0``, meets ``r0 cos(w t)``); the
    static loads are set to zero (the system is linear), and after ``settle`` seconds the
    histories are fitted by least squares with ``c + p cos w t + s sin w t``: the complex
    amplitude ``H = (p - i s) / r0`` is the estimate of the frequency-domain ``H exp(i w t)``.

    On discrete supports two runs per frequency (``r0 cos`` and ``r0 sin``) give the complex
    response, whose demodulated ``X(t) exp(-i w t)`` is ``d/V``-periodic (module docstring); its
    Fourier coefficients at ``n V/d``, ``n = -H..H``, over a window of whole periods are
    :attr:`FRFEstimate.sidebands`, and ``n = 0`` is the FRF itself
    (docs/timedomain.md, :ref:`td-sidebands`).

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
    load_position : float, optional
        ``x'_0`` [m], the leading wheel's fixed-frame position at ``t = 0`` (default 0: on
        discrete supports above support 0; ``d/2`` is midspan). Also accepted as ``start``.
    harmonics : int, optional
        ``H``, the sidebands ``n = -H..H`` on discrete supports (default 3, at most
        :data:`MAX_HARMONICS`); unused on a continuous track.
    loss_factor_frequency_hz : float, optional
        Where the rail's loss factor is matched by a stiffness-proportional damping [Hz]
        (:func:`~symbogie.timedomain.fem.rail_damping_rate`); default each run's own frequency.
    **kwargs
        Passed to :func:`simulate` (``margin``, ``absorber_length``, ``alpha``, ...).

    Returns
    -------
    FRFEstimate
        ``contact_force`` [N/m], ``wheel`` and ``rail`` [m/m], each (n_freq, n_wheels); on
        discrete supports ``sidebands`` (n_freq, n_wheels, 2H+1), the window rounded up to whole
        periods ``d/V``, and ``results`` holding the (cosine, sine) pair of runs per frequency.

    Raises
    ------
    ValueError
        If ``V <= 0``, a frequency is not > 0, frequencies repeat, or ``dt``, ``element_length``,
        ``window``, ``amplitude`` are not > 0 or ``settle`` is negative, ``harmonics`` is out of
        range (each naming the parameter).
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
    start = _load_position(load_position, kwargs)
    if loss_factor_frequency_hz is not None:
        loss_factor_frequency_hz = check_number("loss_factor_frequency_hz", loss_factor_frequency_hz, positive=True)
    quiet = replace(model, vehicle=replace(model.vehicle, static_load=0.0))
    if model.track.is_discrete:
        H = _check_harmonics(harmonics, V / model.track.spacing, dt)
        return _frf_on_supports(quiet, f, dt, element_length, settle, window, amplitude, start, H,
                                loss_factor_frequency_hz, kwargs)
    out = {name: np.zeros((f.size, model.vehicle.n_wheels), dtype=complex) for name in ("contact_force", "wheel",
                                                                                         "rail")}
    results, windows = [], []
    for k, fk in enumerate(f):
        win = max(0.1, 4.0 / fk) if window is None else window
        windows.append(win)
        lam = V / fk
        exc = Harmonic(lam, amplitude, phase=-2 * np.pi * start / lam)
        res = simulate(quiet, settle + win, dt=dt, excitation=exc, contact="linear", element_length=element_length,
                       start=start, loss_factor_frequency_hz=loss_factor_frequency_hz or fk, **kwargs)
        results.append(res)
        for name, series in (("contact_force", res.contact_force), ("wheel", res.wheel_displacement),
                             ("rail", res.rail_displacement)):
            out[name][k] = _harmonic_fit(res.time, series, fk, settle) / amplitude
    return FRFEstimate(frequency_hz=f, results=tuple(results), speed=float(V), dt=float(dt),
                       element_length=float(element_length), settle=float(settle), window=np.asarray(windows),
                       amplitude=float(amplitude), load_position=float(start), **out)


def _frf_on_supports(quiet: Model, f, dt, element_length, settle, window, amplitude, start, H, loss_hz,
                     kwargs) -> FRFEstimate:
    """:func:`frf_estimate` on discrete supports: a cosine and a sine run per frequency, demodulated and fitted."""
    V, d = quiet.speed, quiet.track.spacing
    passing = V / d
    nw = quiet.vehicle.n_wheels
    side = {name: np.zeros((f.size, nw, 2 * H + 1), dtype=complex) for name in ("contact_force", "wheel", "rail")}
    results, windows = [], []
    for k, fk in enumerate(f):
        win = _whole_periods(max(0.1, 4.0 / fk) if window is None else window, 1.0 / passing)
        windows.append(win)
        lam = V / fk
        pair = tuple(simulate(quiet, settle + win, dt=dt, excitation=Harmonic(lam, amplitude, phase=phase),
                              contact="linear", element_length=element_length, start=start,
                              loss_factor_frequency_hz=loss_hz or fk, **kwargs)
                     for phase in (-2 * np.pi * start / lam, -2 * np.pi * start / lam - np.pi / 2))
        results.append(pair)
        cos, sin = pair
        for name, attr in (("contact_force", "contact_force"), ("wheel", "wheel_displacement"),
                           ("rail", "rail_displacement")):
            z = getattr(cos, attr) + 1j * getattr(sin, attr)  # the response to r0 exp(i w t)
            side[name][k] = np.moveaxis(_periodic_fit(cos.time, z, settle, win, fk, passing, H), 0, -1) / amplitude
    harmonics = np.arange(-H, H + 1)
    sidebands = Sidebands(harmonics=harmonics, frequency_hz=f,
                          speed=float(V), spacing=float(d), **side)
    return FRFEstimate(frequency_hz=f, results=tuple(results), speed=float(V), dt=float(dt),
                       element_length=float(results[0][0].element_length), settle=float(settle),
                       window=np.asarray(windows), amplitude=float(amplitude), sidebands=sidebands,
                       load_position=float(start), **{name: side[name][..., H] for name in side})


def sleeper_passing_estimate(model: Model, harmonics: int = 3, dt: float = 1e-4, element_length: float = 0.1,
                             settle: float = 0.3, window: float | None = None, load_position: float = 0.0,
                             loss_factor_frequency_hz: float | None = None, **kwargs) -> SleeperPassingEstimate:
    """The contact-force harmonics of a smooth rail on discrete supports (sleeper passing), from one run.

    The vehicle rolls under its static loads over a smooth rail (linear contact); in the steady
    state every quantity is ``d/V``-periodic and the contact force of wheel ``i`` is
    ``P_i(t) = sum_n P_i,n exp(i 2 pi n V t / d)``, two-sided, ``P_i,-n = conj(P_i,n)``,
    ``P_i,0 = Q0_i`` (docs/timedomain.md, :ref:`td-sleeper-passing`), with ``t = 0`` when the
    leading wheel is at ``x'_0 = load_position``. The ``P_i,n`` are the least-squares Fourier
    coefficients over a window of whole periods after ``settle``.

    Parameters
    ----------
    model : Model
        A track on discrete supports and the vehicle, ``speed`` [m/s] > 0.
    harmonics : int, optional
        ``H``: ``n = -H..H`` (default 3, at most :data:`MAX_HARMONICS`).
    dt : float, optional
        Time step [s] (default 1e-4).
    element_length : float, optional
        ``h`` [m] (default 0.1; the one used divides ``d``).
    settle : float, optional
        Time [s] before the fit window (the start's transient decays), default 0.3.
    window : float, optional
        Fit window [s], rounded up to whole periods ``d/V``; default the larger of 0.1 s and one period.
    load_position : float, optional
        ``x'_0`` [m], the leading wheel at ``t = 0`` (default 0, above support 0).
    loss_factor_frequency_hz : float, optional
        Where the rail's loss factor is matched [Hz] (:func:`~symbogie.timedomain.fem.rail_damping_rate`);
        default the passing frequency ``V/d``.
    **kwargs
        Passed to :func:`simulate` (``margin``, ``absorber_length``, ``alpha``, ...).

    Returns
    -------
    SleeperPassingEstimate
        ``contact_force`` [N] (n_wheels, 2H+1), the wheel and rail harmonics [m], and the run.

    Raises
    ------
    ValueError
        If the track is continuous, ``V <= 0``, ``harmonics`` is out of range, or a number is
        out of range (each naming the parameter).
    """
    require_model(model)
    if not model.track.is_discrete:
        raise ValueError("spacing: sleeper passing needs a track on discrete supports (spacing = d), got None")
    V, d = model.speed, model.track.spacing
    if not V > 0:
        raise ValueError(f"vehicle.speed: sleeper passing needs V > 0 [m/s], got {V!r}")
    dt = check_number("dt", dt, positive=True)
    settle = check_number("settle", settle, nonnegative=True)
    H = _check_harmonics(harmonics, V / d, dt)
    window = _whole_periods(0.1 if window is None else check_number("window", window, positive=True), d / V)
    start = _load_position(load_position, kwargs)
    loss_hz = V / d if loss_factor_frequency_hz is None else loss_factor_frequency_hz
    res = simulate(model, settle + window, dt=dt, excitation=Smooth(), contact="linear",
                   element_length=element_length, start=start, loss_factor_frequency_hz=loss_hz, **kwargs)
    fit = {name: _periodic_fit(res.time, getattr(res, attr), settle, window, 0.0, V / d, H).T
           for name, attr in (("contact_force", "contact_force"), ("wheel", "wheel_displacement"),
                              ("rail", "rail_displacement"))}
    harmonics = np.arange(-H, H + 1)
    return SleeperPassingEstimate(harmonics=harmonics, frequency_hz=harmonics * (V / d),
                                  static_load=res.static_load, speed=float(V), spacing=float(d),
                                  load_position=float(start), dt=float(dt), element_length=res.element_length,
                                  settle=float(settle), window=float(window), result=res, **fit)
