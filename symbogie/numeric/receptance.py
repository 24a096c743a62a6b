"""The public receptance of the rail in the frame moving with the load, and the checks of its inputs."""

from __future__ import annotations

import numpy as np

from ..model.custom_track import CustomTrack
from ..model.track import Track
from ..model.validate import InputTypeError, check_real
from ..model.vehicle import Model
from .green import green, track_roots
from .limits import check_limits
from .results import Receptance

__all__ = ["receptance", "as_frequencies", "as_positions", "as_real_1d", "track_and_speed"]


def as_frequencies(frequency_hz, name: str = "frequency_hz") -> np.ndarray:
    """Validate frequencies [Hz]: a finite, >= 0, real 1-D array (a scalar becomes length 1).

    Parameters
    ----------
    frequency_hz : array_like
        Frequencies ``f = w / 2 pi`` [Hz], scalar or 1-D, finite and >= 0.
    name : str, optional
        Field name used in error messages. Default ``'frequency_hz'``.

    Returns
    -------
    float ndarray, shape (n_freq,)
        The frequencies [Hz].

    Raises
    ------
    ValueError
        If the input is not real, not 1-D, or has a non-finite or negative
        entry; the message names ``name`` and the offending value.
    """
    return as_real_1d(frequency_hz, name, "[Hz]", "frequencies must be finite and >= 0", nonnegative=True)


def as_real_1d(value, name: str, unit: str, rule: str, nonnegative: bool = False) -> np.ndarray:
    """A finite real 1-D float array from ``value``, or ValueError naming ``name`` and the bad entry.

    The one validator behind :func:`as_frequencies`, :func:`as_positions` and the other grids
    (wavenumbers, speeds).

    Parameters
    ----------
    value : array_like
        Scalar or 1-D.
    name : str
        The field, for the messages.
    unit : str
        Its unit in brackets (``'[Hz]'``), for the messages.
    rule : str
        What a bad entry breaks (``'frequencies must be finite and >= 0'``).
    nonnegative : bool, optional
        Also refuse negative entries. Default False.

    Returns
    -------
    float ndarray, shape (n,)

    Raises
    ------
    ValueError
        If ``value`` is not real, not 1-D, or has a non-finite (or negative) entry.
    """
    try:
        a = np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected real numbers {unit}, got {value!r}") from None
    if a.ndim != 1:
        raise ValueError(f"{name}: expected a 1-D array, got shape {a.shape}")
    bad = ~np.isfinite(a)
    if nonnegative:
        bad |= a < 0
    if bad.any():
        raise ValueError(f"{name}: {rule}, got {a[bad][0]!r}")
    return a


def as_positions(x, name: str = "x") -> np.ndarray:
    """Validate positions [m]: a finite real 1-D array (a scalar becomes length 1).

    Parameters
    ----------
    x : array_like
        Positions [m], scalar or 1-D, finite.
    name : str, optional
        Field name used in error messages. Default ``'x'``.

    Returns
    -------
    float ndarray, shape (n_x,)
        The positions [m].

    Raises
    ------
    ValueError
        If the input is not real, not 1-D, or has a non-finite entry; the
        message names ``name`` and the offending value.
    """
    return as_real_1d(x, name, "[m]", "positions must be finite", nonnegative=False)


def track_and_speed(model, speed):
    """The track and the speed [m/s] of a Model (its own speed unless ``speed`` is given) or a Track.

    Parameters
    ----------
    model : Model or Track or CustomTrack
        What to compute for.
    speed : float or None
        ``V`` [m/s]; required for a track.

    Returns
    -------
    track, speed : Track or CustomTrack, float

    Raises
    ------
    ValueError
        For a track without a speed, a non-finite speed, or another type of ``model``.
    """
    if isinstance(model, Model):
        track = model.track
        speed = model.speed if speed is None else speed
    elif isinstance(model, (Track, CustomTrack)):
        track = model
        if speed is None:
            raise ValueError("speed: required when a Track (not a Model) is given, got None")
    else:
        raise InputTypeError(f"model: expected a Model or a Track, got {model!r}")
    return track, check_real("speed", speed)


def receptance(model, frequency_hz, x, speed=None) -> np.ndarray:
    """Moving-frame rail receptance ``G(x)`` [m/N] for a unit harmonic load at ``x = 0``.

    The load ``exp(i w t)`` moves with the frame at speed ``V``; receivers
    ride along at ``x`` (positive ahead of the load, travel in ``+x``). Residue
    form of docs/theory.md, :eq:`eq-residue`: ``G(s) = sum N(lambda_j) e^{lambda_j s} /
    P'(lambda_j)`` over the roots of the half-plane that ``s`` selects.
    ``V = 0`` gives the stationary receptance. An undamped track is handled by
    limiting absorption (:mod:`symbogie.numeric.green`).

    Parameters
    ----------
    model : Model or Track
        The track (and, for a Model, its vehicle's speed).
    frequency_hz : array_like
        Frequencies ``f = w / 2 pi`` [Hz], finite, >= 0.
    x : array_like
        Receiver positions [m], finite.
    speed : float, optional
        ``V`` [m/s]; required for a Track, overrides the Model's speed.

    Returns
    -------
    Receptance
        A complex ndarray, shape (n_freq, n_x), of the receptance [m/N] that also carries
        ``frequency_hz``, ``x`` and ``speed`` and has ``to_dict()`` and ``plot()``
        (:class:`symbogie.numeric.results.Receptance`).

    Raises
    ------
    ValueError
        For a bad frequency, position, speed or model, naming it.
    """
    track, V = track_and_speed(model, speed)
    f = as_frequencies(frequency_hz)
    check_limits(track, V, f)
    xs = as_positions(x)
    roots = track_roots(track, 2.0 * np.pi * f, V)
    return Receptance(green(roots, xs), frequency_hz=f, x=xs, speed=V)
