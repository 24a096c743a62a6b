"""Speed as a subject: dispersion branches, critical speeds, and the response as the speed is swept.

Free waves of the undamped track at rest, ``u exp(i (q x' + Om t))``, satisfy
the Hermitian generalised eigenproblem (docs/speed.md, :eq:`eq-dispersion`)

.. math::

    \\mathbf K(q)\\,\\mathbf u = \\Omega^2\\,\\mathbf M\\,\\mathbf u ,

assembled in the fixed frame by :mod:`symbogie.numeric.wavenumber` for every
track variant. Its solutions ``Om_n(q)`` are the dispersion branches. A
constant load moving at ``V`` excites, in the frame of the load, the waves
with ``Om = V q`` (the kinematic line); it resonates where the line touches
a branch,

.. math::

    \\Omega_n(q^*) = V q^*, \\qquad \\frac{d\\Omega_n}{dq}(q^*) = V ,

(docs/speed.md, :eq:`eq-critical-speed`), i.e. at the interior minima of the phase speed
``Om_n(q)/q``: the critical speeds. For one spring layer under an Euler-Bernoulli rail with axial force
``N`` this is ``V_cr = sqrt((2 sqrt(k EI) + N)/m)`` (Kenney 1954 for
``N = 0``: ``(4 k EI / m^2)^(1/4)``). A mass layer without bending stiffness
gives a *flat* branch (``Om -> sqrt((k_above + k_below)/m_j)``, phase speed
``-> 0``): an undamped track radiates into it at any speed, and that branch
has no critical speed of its own.

:func:`speed_sweep` follows the dead-load deflection of a vehicle (docs/theory.md,
:eq:`eq-deflection`, ``w(x) = sum_j Q0_j G(x - x_j; w = 0)``) and the undamped
resonances of the coupled system over a range of speeds.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..model.track import Track
from ..model.validate import InputTypeError, check_continuous, check_positive
from ..model.vehicle import Model, check_model
from ..numeric import wavenumber as _wn
from ..numeric.receptance import as_positions, as_real_1d
from ..results import (
    ArrayResult,
    Result,
    plot_amplification,
    plot_dispersion,
    plot_phase_speeds,
    plot_speed_resonances,
)
from ..results import axes as results_axes
from .frf import deflection
from .resonance import resonances as _resonances

__all__ = [
    "Dispersion",
    "CriticalSpeeds",
    "SpeedSweep",
    "dispersion",
    "critical_speeds",
    "speed_sweep",
]

TWO_PI = 2.0 * math.pi

FLAT_EXPLANATION = (
    "{names} {verb} no bending stiffness: {pron} a continuum of uncoupled oscillators, so {branches} "
    "flatten{s} to a constant frequency and {its} phase speed falls to 0 as the wavenumber grows. "
    "Undamped, the track radiates waves into {them} at ANY speed V > 0 (roots of P(lambda) on the "
    "imaginary axis); {pron2} no critical speed of {its} own. Damping or bending stiffness in the layer "
    "removes this."
)


def _check_track(track, what: str = "the continuous track's free waves") -> Track:
    if isinstance(track, Model):
        track = track.track
    if not isinstance(track, Track):
        raise InputTypeError(f"track: expected a Track (or a Model), got {track!r}")
    check_continuous(track, what)
    return track


def _flat_layers(track: Track) -> list[str]:
    names = []
    layers = track.support
    for i, layer in enumerate(layers):
        if layer.kind == "mass" and layer.bending_stiffness == 0.0:
            if layers[i - 1].shear_stiffness == 0.0 and layers[i + 1].shear_stiffness == 0.0:
                names.append(track.layer_label(i))
    return names


def _flat_explanation(track: Track) -> str:
    names = _flat_layers(track)
    if not names:
        return ""
    many = len(names) > 1
    return FLAT_EXPLANATION.format(
        names=("the mass layers " + ", ".join(repr(n) for n in names)) if many else f"the mass layer {names[0]!r}",
        verb="have" if many else "has",
        pron="they are each" if many else "it is",
        branches="their branches" if many else "its branch",
        s="" if many else "s",
        its="their" if many else "its",
        them="them" if many else "it",
        pron2="they have" if many else "it has",
    )


# ------------------------------------------------------------------ dispersion
@dataclass(frozen=True)
class Dispersion(Result):
    """Dispersion branches of the undamped track at rest.

    A record of the result family (:class:`symbogie.results.Result`).

    Attributes
    ----------
    wavenumber : ndarray, shape (n_q,)
        ``q`` [1/m] (angular wavenumber, ``2 pi / wavelength``).
    frequency_hz : ndarray, shape (n_q, n_branches)
        ``Om_n(q) / 2 pi`` [Hz], ascending along each row.
    fields : tuple of str
        The track's fields (``'rail'``, ``'rail rotation'``, the mass layers).
    flat : ndarray of bool, shape (n_branches,)
        True for the branches that flatten (a mass layer without bending).
    signature : str
        The track's :attr:`symbogie.Track.signature`.
    explanation : str
        Why the flat branches flatten and what it means ('' if none).
    """

    wavenumber: np.ndarray
    frequency_hz: np.ndarray
    fields: tuple
    flat: np.ndarray
    signature: str
    explanation: str = ""

    #: ``to_dict()``: ``wavenumber`` [1/m], ``frequency_hz`` [Hz] (rows per wavenumber), units and flags.
    FIELDS: ClassVar[tuple] = ("signature", "fields", "units", "wavenumber", "frequency_hz", "flat", "explanation")
    UNITS: ClassVar[dict] = {"wavenumber": "1/m", "frequency_hz": "Hz", "phase_speed": "m/s"}

    @property
    def n_branches(self) -> int:
        """Number of branches (one per field with mass)."""
        return self.frequency_hz.shape[1]

    @property
    def phase_speed(self) -> np.ndarray:
        """``Om_n(q) / q`` [m/s], shape (n_q, n_branches) (inf at ``q = 0``)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return TWO_PI * self.frequency_hz / np.abs(self.wavenumber)[:, None]

    def plot(self, ax=None, speeds=None):
        """Draw the branches ``f_n(q)`` [Hz] and, optionally, kinematic lines ``Om = V q``.

        Drawn by :func:`symbogie.results.plot_dispersion`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure if None.
        speeds : sequence of float, optional
            Speeds ``V`` [m/s] whose kinematic lines ``f = V q / 2 pi`` are drawn
            (e.g. a :class:`CriticalSpeeds`).

        Returns
        -------
        matplotlib.axes.Axes
        """
        return plot_dispersion(ax, self.wavenumber, self.frequency_hz, self.flat, speeds, self.signature)


def _as_wavenumbers(wavenumber) -> np.ndarray:
    return as_real_1d(wavenumber, "wavenumber", "[1/m]", "wavenumbers must be finite")


def dispersion(track, wavenumber) -> Dispersion:
    """Branch frequencies [Hz] of the undamped track at rest at each wavenumber, ascending.

    Solves ``K(q) u = Om^2 M u`` (Hermitian, fixed frame; docs/speed.md,
    :eq:`eq-dispersion`) for every track variant, ``K``, ``M`` from
    :func:`symbogie.numeric.wavenumber.matrices`. For one spring layer under
    an Euler-Bernoulli rail: ``Om^2 = (EI q^4 + N q^2 + k) / m``.

    Parameters
    ----------
    track : Track or Model
        The track (a Model's track); dampings are ignored.
    wavenumber : array_like, shape (n_q,)
        ``q`` [1/m], finite (the branches are even in ``q``).

    Returns
    -------
    Dispersion
        ``frequency_hz`` (n_q, n_branches) [Hz], ascending per wavenumber.

    Raises
    ------
    ValueError
        For a bad track or wavenumber, or an unstable track (compressive
        ``rail.axial_force`` beyond buckling), naming the field and value.
    """
    track = _check_track(track)
    q = _as_wavenumbers(wavenumber)
    omega = _wn.branches(track, q)
    n_flat = _wn.flat_branch_count(track)
    flat = np.arange(omega.shape[1]) < n_flat
    return Dispersion(q, omega / TWO_PI, _wn.field_labels(track), flat, track.signature, _flat_explanation(track))


# ------------------------------------------------------------------ critical speeds
class CriticalSpeeds(ArrayResult):
    """Critical speeds of the undamped track: an array of the speeds [m/s] that carries their waves.

    An array result (:class:`symbogie.results.ArrayResult`): ``numpy.asarray(critical)``,
    ``len``, indexing and iteration are over ``speed``.

    Parameters
    ----------
    speed : array_like
        The values, as below.
    wavenumber, frequency_hz, branch, flat_branches, radiates_at_any_speed, explanation, signature, near_tangencies
        As below (positional after ``speed``, or by keyword).

    Attributes
    ----------
    speed : ndarray, shape (n,)
        Critical speeds ``V_cr`` [m/s], ascending.
    wavenumber : ndarray, shape (n,)
        ``q*`` [1/m] where the kinematic line ``Om = V_cr q`` touches the branch.
    frequency_hz : ndarray, shape (n,)
        ``Om_n(q*) / 2 pi`` [Hz], the fixed-frame frequency of that wave.
    branch : ndarray of int, shape (n,)
        Index of the branch (0 = lowest).
    flat_branches : tuple of int
        Indices of the branches that flatten (no critical speed of their own).
    radiates_at_any_speed : bool
        True if a flat branch exists: undamped, the track radiates at every ``V > 0``.
    explanation : str
        Why (empty when no branch is flat).
    signature : str
        The track's :attr:`symbogie.Track.signature`.
    near_tangencies : tuple of dict
        Shoulders of branches without a minimum there: ``{"speed" [m/s],
        "wavenumber" [1/m], "frequency_hz" [Hz], "branch", "slope"}`` where the
        falling phase speed is flattest (log-slope ``slope`` [-] locally
        largest, :func:`symbogie.numeric.wavenumber.phase_speed_shoulders`).
        Not critical speeds (the undamped static response stays finite), but a
        damped track's deflection peaks near them.
    """

    VALUES = "speed"
    META = ("wavenumber", "frequency_hz", "branch", "flat_branches", "radiates_at_any_speed", "explanation",
            "signature", "near_tangencies")
    DEFAULTS = {"flat_branches": (), "radiates_at_any_speed": False, "explanation": "", "signature": "",
                "near_tangencies": ()}
    #: ``to_dict()``: lists of ``speed`` [m/s], ``wavenumber`` [1/m], ``frequency_hz`` [Hz], ``branch``, flags.
    FIELDS = ("signature", "units", "speed", "wavenumber", "frequency_hz", "branch", "flat_branches",
              "radiates_at_any_speed", "explanation", "near_tangencies")
    UNITS = {"speed": "m/s", "wavenumber": "1/m", "frequency_hz": "Hz", "slope": "-"}

    @property
    def speed(self) -> np.ndarray:
        """The critical speeds [m/s], ascending: the bare array (``numpy.asarray(self)``)."""
        return np.asarray(self)

    @property
    def lowest(self) -> float:
        """The lowest critical speed [m/s] (``nan`` if there is none)."""
        return float(self.speed[0]) if len(self.speed) else math.nan

    def plot(self, ax=None, track=None, wavenumber=None):
        """Phase speeds ``Om_n/q`` [m/s] of the branches with the critical speeds marked.

        Drawn by :func:`symbogie.results.plot_phase_speeds`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure if None.
        track : Track, optional
            Draw its phase-speed curves too (else only the points).
        wavenumber : array_like, optional
            ``q`` [1/m] for the curves; default a logarithmic range around the points.

        Returns
        -------
        matplotlib.axes.Axes
        """
        curves = None
        if track is not None:
            if wavenumber is None:
                centre = float(np.median(self.wavenumber)) if len(self.wavenumber) else 1.0
                wavenumber = np.logspace(math.log10(centre) - 2, math.log10(centre) + 1.5, 600)
            curves = dispersion(track, wavenumber)
        return plot_phase_speeds(ax, self, curves)


def critical_speeds(track) -> CriticalSpeeds:
    """Critical speeds [m/s] of the undamped track, ascending, with their wavenumbers and frequencies.

    The interior local minima over ``q > 0`` of each branch's phase speed
    ``Om_n(q)/q`` (docs/speed.md, :eq:`eq-critical-speed`): where the kinematic line
    ``Om = V q`` is tangent to a branch, ``Om_n(q*) = V q*`` and
    ``dOm_n/dq (q*) = V``. Found on a logarithmic wavenumber grid and refined
    on the tangency condition with the group velocity from Hellmann-Feynman
    (:func:`symbogie.numeric.wavenumber.phase_speed_minima`), to about
    ``1e-15`` relative. One spring layer: ``V_cr = sqrt((2 sqrt(k EI) + N)/m)``.

    Parameters
    ----------
    track : Track or Model
        The track (a Model's track); dampings are ignored.

    Returns
    -------
    CriticalSpeeds
        Array-like over the speeds; ``radiates_at_any_speed`` and
        ``explanation`` say whether a flat branch (a mass layer without
        bending stiffness) makes the undamped track radiate at every speed;
        ``near_tangencies`` lists the shoulders of the branches (where a damped
        track's deflection also peaks).

    Raises
    ------
    ValueError
        For a bad track, or an unstable one (compressive axial force beyond buckling).
    """
    track = _check_track(track, "critical speeds (minima of the continuous track's phase speed)")
    found = _wn.phase_speed_minima(track)
    n_flat = _wn.flat_branch_count(track)
    return CriticalSpeeds(
        speed=np.array([d["speed"] for d in found]),
        wavenumber=np.array([d["wavenumber"] for d in found]),
        frequency_hz=np.array([d["omega"] / TWO_PI for d in found]),
        branch=np.array([d["branch"] for d in found], dtype=int),
        flat_branches=tuple(range(n_flat)),
        radiates_at_any_speed=n_flat > 0,
        explanation=_flat_explanation(track),
        signature=track.signature,
        near_tangencies=tuple(
            {"speed": d["speed"], "wavenumber": d["wavenumber"], "frequency_hz": d["omega"] / TWO_PI,
             "branch": d["branch"], "slope": d["slope"]}
            for d in _wn.phase_speed_shoulders(track)
        ),
    )


# ------------------------------------------------------------------ speed sweep
@dataclass(frozen=True)
class SpeedSweep(Result):
    """Dead-load deflection and undamped resonances of a vehicle at a range of speeds.

    A record of the result family (:class:`symbogie.results.Result`).

    Attributes
    ----------
    speed : ndarray, shape (n_V,)
        Speeds ``V`` [m/s].
    x : ndarray, shape (n_x,)
        Positions [m] relative to the leading wheel (positive ahead).
    deflection : ndarray, shape (n_V, n_x)
        Rail deflection [m] (positive downward) under the static wheel loads.
    wheel_deflection : ndarray, shape (n_V, n_wheels)
        Deflection [m] under each wheel.
    peak : ndarray, shape (n_V,)
        Largest deflection over ``x`` [m].
    peak_position : ndarray, shape (n_V,)
        Where it is [m] (behind the leading wheel when negative: the lag).
    static_peak : float
        The largest deflection at ``V = 0`` [m].
    static_wheel_deflection : ndarray, shape (n_wheels,)
        Deflection under each wheel at ``V = 0`` [m].
    amplification : ndarray, shape (n_V,)
        Dynamic amplification factor ``peak / static_peak`` [-].
    wheel_amplification : ndarray, shape (n_V, n_wheels)
        ``wheel_deflection / static_wheel_deflection`` [-].
    critical_speeds : CriticalSpeeds
        Of the model's track.
    resonance_hz : list of ndarray or None
        Undamped resonances [Hz] of the coupled system at each speed
        (:func:`symbogie.resonances`, ``undamped=True``); None if not computed.
    band_hz : tuple
        ``(fmin, fmax)`` [Hz] of the resonance search.
    """

    speed: np.ndarray
    x: np.ndarray
    deflection: np.ndarray
    wheel_deflection: np.ndarray
    peak: np.ndarray
    peak_position: np.ndarray
    static_peak: float
    static_wheel_deflection: np.ndarray
    amplification: np.ndarray
    wheel_amplification: np.ndarray
    critical_speeds: CriticalSpeeds
    resonance_hz: list | None = None
    band_hz: tuple = field(default_factory=tuple)

    #: ``to_dict()``: the sweep, the track's critical speeds (their own document) and, last, the profiles.
    FIELDS: ClassVar[tuple] = (
        "units", "speed", "peak", "peak_position", "amplification", "wheel_deflection", "wheel_amplification",
        "static_peak", "static_wheel_deflection", "critical_speeds", "resonance_hz", "band_hz", "x", "deflection",
    )
    NESTED: ClassVar[tuple] = ("critical_speeds",)
    UNITS: ClassVar[dict] = {
        "speed": "m/s",
        "x": "m",
        "deflection": "m",
        "wheel_deflection": "m",
        "peak": "m",
        "peak_position": "m",
        "static_peak": "m",
        "static_wheel_deflection": "m",
        "amplification": "-",
        "wheel_amplification": "-",
        "resonance_hz": "Hz",
    }

    def to_dict(self, profiles: bool = True) -> dict:
        """JSON-ready dictionary of the sweep (units under ``'units'``).

        Parameters
        ----------
        profiles : bool, optional
            Include the full deflection profiles ``deflection`` (n_V x n_x) and their ``x``. Default True.

        Returns
        -------
        dict
        """
        out = super().to_dict()
        if not profiles:
            del out["x"], out["deflection"]
        return out

    def plot(self, ax=None):
        """Amplification factor against speed (and the undamped resonances on a second panel if computed).

        Drawn by :func:`symbogie.results.plot_amplification` and
        :func:`symbogie.results.plot_speed_resonances`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes or sequence of two, optional
            Where to draw; a new figure if None (two panels when resonances
            were computed).

        Returns
        -------
        matplotlib.axes.Axes or list of Axes
        """
        two = self.resonance_hz is not None
        if ax is None:
            axes = results_axes(None, figsize=(12 if two else 7, 4.5), ncols=2 if two else 1)
            axes = axes if two else [axes]
        else:
            axes = list(ax) if isinstance(ax, (list, tuple, np.ndarray)) else [ax]
        crit = np.asarray(self.critical_speeds.speed)
        plot_amplification(axes[0], self.speed, self.amplification, crit)
        if two and len(axes) > 1:
            plot_speed_resonances(axes[1], self.speed, self.resonance_hz, crit)
        return axes if len(axes) > 1 else axes[0]


#: Relative distance to a critical speed within which an undamped static response is refused.
AT_CRITICAL_RTOL = 1e-10


def check_not_critical(track: Track, speeds, crit: CriticalSpeeds | None = None) -> None:
    """Refuse speeds at a critical speed of an undamped track (the static response is infinite).

    Parameters
    ----------
    track : Track
        The track.
    speeds : array_like
        ``V`` [m/s].
    crit : CriticalSpeeds, optional
        The track's critical speeds, if already known.

    Raises
    ------
    ValueError
        If the track is undamped and ``|V| = V_cr`` to ``AT_CRITICAL_RTOL``
        (relative), naming the speed and ``V_cr``.
    """
    if not track.undamped:
        return
    crit = critical_speeds(track) if crit is None else crit
    for V in np.atleast_1d(np.asarray(speeds, dtype=float)):
        for vc in crit.speed:
            if abs(abs(V) - vc) <= AT_CRITICAL_RTOL * vc:
                raise ValueError(
                    f"speed: V = {V!r} m/s is the critical speed V_cr = {vc!r} m/s of the undamped track: "
                    "the static response is infinite there (add damping, or move off V_cr)"
                )


def _as_speeds(speeds) -> np.ndarray:
    try:
        v = np.atleast_1d(np.asarray(speeds, dtype=float))
    except (TypeError, ValueError):
        raise InputTypeError(f"speeds: expected real numbers [m/s], got {speeds!r}") from None
    if v.ndim != 1 or v.size == 0:
        raise ValueError(f"speeds: expected a non-empty 1-D array [m/s], got shape {v.shape}")
    bad = ~np.isfinite(v)
    if bad.any():
        raise ValueError(f"speeds: must be finite [m/s], got {v[bad][0]!r}")
    return v


#: Most worker processes :func:`speed_sweep` starts by default.
SWEEP_WORKERS_MAX = 4
#: Fewer speeds than this are searched in this process (a pool costs ~0.1 s to start).
PARALLEL_MIN_SPEEDS = 40


def _worker_count(workers, n_speeds: int) -> int:
    """The processes for ``n_speeds`` resonance searches: ``workers`` checked, or the default."""
    import multiprocessing as mp
    import os

    if workers is None:
        forkable = "fork" in mp.get_all_start_methods()
        if not forkable or n_speeds < PARALLEL_MIN_SPEEDS:
            return 1
        return max(1, min(SWEEP_WORKERS_MAX, os.cpu_count() or 1))
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)):
        raise InputTypeError(f"workers: expected a whole number >= 1, got {workers!r}")
    if workers < 1:
        raise ValueError(f"workers: expected a whole number >= 1, got {workers!r}")
    return int(min(workers, n_speeds))


def _resonances_at(model: Model, speeds, fmin: float, fmax: float) -> list:
    """The undamped resonance frequencies [Hz] at each of ``speeds`` (one worker's share)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return [
            np.asarray(_resonances(model.with_speed(float(V)), undamped=True, fmin=fmin, fmax=fmax,
                                   check=False).frequency_hz, dtype=float)
            for V in speeds
        ]


def _resonances_over(model: Model, v: np.ndarray, fmin: float, fmax: float, n_workers: int) -> list:
    """:func:`_resonances_at` over ``v``, in ``n_workers`` forked processes (interleaved speeds) when > 1."""
    if n_workers <= 1:
        return _resonances_at(model, v, fmin, fmax)
    import concurrent.futures as cf
    import multiprocessing as mp

    out: list = [None] * v.size
    from ..numeric.parallel import single_threaded  # each process has a CPU: no threads inside

    with cf.ProcessPoolExecutor(max_workers=n_workers, mp_context=mp.get_context("fork"),
                                initializer=single_threaded) as pool:
        parts = {pool.submit(_resonances_at, model, v[k::n_workers], fmin, fmax): k for k in range(n_workers)}
        for fut in cf.as_completed(parts):
            k = parts[fut]
            out[k::n_workers] = fut.result()
    return out


def speed_sweep(
    model: Model,
    speeds,
    x=None,
    *,
    resonances: bool = True,
    fmin: float = 5.0,
    fmax: float = 200.0,
    workers: int | None = None,
) -> SpeedSweep:
    """Dead-load deflection, its peak and the amplification factor, and the undamped resonances, against speed.

    At each speed ``V`` the deflection ``w(x) = sum_j Q0_j G(x - x_j; w = 0, V)``
    (docs/theory.md, :eq:`eq-deflection`, :func:`symbogie.analysis.frf.deflection`), its peak
    over ``x`` and the dynamic amplification factor against the static
    (``V = 0``) peak; for one wheel on one undamped spring layer below the
    critical speed, Kenney's ``w(0) = (P lambda / 2k) / sqrt(1 - alpha^2)``,
    ``alpha = V / V_cr``. With ``resonances=True`` also the resonances of the
    coupled system with the track's dampings set to zero,
    :func:`symbogie.analysis.resonance.resonances` (``undamped=True``, without
    the argument-principle count, for speed).

    Parameters
    ----------
    model : Model
        Track and vehicle (static loads ``Q0`` on the wheels).
    speeds : array_like, shape (n_V,)
        ``V`` [m/s], finite, sub- and supercritical; the sign is the travel direction.
    x : array_like, optional
        Positions [m] relative to the leading wheel; default 400 points from
        10 m behind the last wheel to 10 m ahead.
    resonances : bool, optional
        Also compute the undamped resonances at each speed (slower). Default True.
    fmin, fmax : float, optional
        Band [Hz] of the resonance search. Default 5-200 Hz.
    workers : int, optional
        Processes for the resonance searches (the speeds are independent). Default None: one
        per CPU, at most :data:`SWEEP_WORKERS_MAX`, where processes can be forked (Linux) and
        there are at least :data:`PARALLEL_MIN_SPEEDS` speeds, else 1 (this process). The
        results do not depend on it.

    Returns
    -------
    SpeedSweep

    Raises
    ------
    ValueError
        For a bad model, speed or position; or for an undamped track at
        exactly a critical speed (the static response is infinite), naming
        the speed and ``V_cr``.
    """
    check_model(model)
    check_continuous(model.track, "a speed sweep (of the continuous track's moving-frame receptance)")
    v = _as_speeds(speeds)
    xw = np.asarray(model.vehicle.positions, dtype=float)
    if x is None:
        xs = np.linspace(xw.min() - 10.0, 10.0, 400)
    else:
        xs = as_positions(x)
    if resonances:
        fmin = check_positive("fmin", fmin)
        fmax = check_positive("fmax", fmax)
        if fmax <= fmin:
            raise ValueError(f"fmax: must be > fmin ({fmin!r} Hz), got {fmax!r}")
    n_workers = _worker_count(workers, v.size)
    crit = critical_speeds(model.track)
    check_not_critical(model.track, v, crit)
    pts = np.concatenate([xs, xw])
    w0 = deflection(model.with_speed(0.0), pts)
    static_peak = float(w0[: xs.size].max())
    static_wheels = w0[xs.size :]
    W = np.empty((v.size, pts.size))
    for i, V in enumerate(v):
        W[i] = w0 if V == 0 else deflection(model.with_speed(float(V)), pts)
    res = None
    if resonances:  # a full search at each speed: measured faster here than following the poles (docs/speed.md)
        res = _resonances_over(model, v, fmin, fmax, n_workers)
    prof = W[:, : xs.size]
    wheels = W[:, xs.size :]
    k = np.argmax(prof, axis=1)
    peak = prof[np.arange(v.size), k]
    with np.errstate(divide="ignore", invalid="ignore"):
        amp = peak / static_peak
        wamp = wheels / static_wheels[None, :]
    return SpeedSweep(
        speed=v,
        x=xs,
        deflection=prof,
        wheel_deflection=wheels,
        peak=peak,
        peak_position=xs[k],
        static_peak=static_peak,
        static_wheel_deflection=static_wheels,
        amplification=amp,
        wheel_amplification=wamp,
        critical_speeds=crit,
        resonance_hz=res,
        band_hz=(fmin, fmax) if resonances else (),
    )
