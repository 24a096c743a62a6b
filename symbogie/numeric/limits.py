"""The method's numeric limits: the speed limit (twice the lowest critical speed), the memory budget, the checks.

Where the residue method is checked against the mpmath reference (docs/limits.md) and what
one computation may hold in memory; every entry point refuses a request beyond them up front,
with a message naming the field, the value and the range:

* the speed: ``|V| <= SPEED_MAX_CRITICAL max(V_cr, V_Kenney)`` (:func:`speed_limit`), ``V_cr``
  the track's lowest critical speed (:func:`critical_speed`, from the free-wave branches of
  :mod:`symbogie.numeric.wavenumber`), and at most the wave speeds of a Timoshenko rail;
* the memory: :data:`MEMORY_BUDGET_BYTES` for one computation's arrays (:func:`check_memory`);
* a request of frequencies at a speed (:func:`check_limits`) and a whole model
  (:func:`check_model_ranges`: the field ranges of :mod:`symbogie.model.validate` and the speed).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.track import Spring, Track
from ..model.validate import LIMITS_DOC, check_field_ranges, check_frequencies_max, check_real
from .wavenumber import phase_speed_minima

__all__ = [
    "SPEED_MAX_CRITICAL",
    "SPEED_LIMIT_RTOL",
    "MEMORY_BUDGET_BYTES",
    "LOWEST_CACHE_SIZE",
    "kenney_critical_speed",
    "lowest_critical_speed",
    "critical_speed",
    "speed_limit",
    "check_speed",
    "check_memory",
    "check_limits",
    "check_model_ranges",
]

#: Speed limit as a multiple of the track's lowest critical speed ``V_cr`` (:func:`critical_speed`:
#: the lowest interior minimum of a branch's phase speed). Up to ``2 V_cr`` the receptance agrees
#: with the mpmath reference to 1e-10 of |G(0)| over the documented parameter ranges
#: (tests/numeric/test_limits.py, tests/analysis/test_speed_sweep.py); at 1e6 m/s the root finder fails.
SPEED_MAX_CRITICAL = 2.0
#: Relative round-off allowed at the speed limit: the numerical ``V_cr`` and a closed form (Kenney's,
#: for one layer) agree to a few units in the last place, and ``2 V_cr`` from either is accepted.
SPEED_LIMIT_RTOL = 1e-12
#: Memory budget [bytes] of one computation's arrays; longer requests are computed in chunks or refused.
MEMORY_BUDGET_BYTES = 256 * 2**20

#: Lowest critical speeds [m/s] already computed, by the track's undamped data (see :func:`lowest_critical_speed`).
_LOWEST: dict = {}
#: Most entries kept in that cache (it is emptied when full).
LOWEST_CACHE_SIZE = 4096


def _undamped_key(track: Track):
    """What the branches depend on: the rail and every layer but its damping."""
    layers = tuple(
        ("spring", x.stiffness, x.shear_stiffness) if isinstance(x, Spring) else ("mass", x.mass, x.bending_stiffness)
        for x in track.support
    )
    return (track.rail, layers)


def lowest_critical_speed(track: Track) -> float:
    """The lowest critical speed ``V_cr`` [m/s] of the undamped track: the speed limit's reference.

    The smallest ``speed`` of :func:`symbogie.numeric.wavenumber.phase_speed_minima` (the same number as
    ``symbogie.critical_speeds(track).speed[0]``), cached per track: the dampings do not
    enter, so a track with its dampings scaled (a slider of notebook 03) costs a dictionary
    look-up, and a new track about 3 ms. Without an interior minimum (none of the variants
    of the presets; a soft Timoshenko rail, whose phase speed falls to its shear wave speed,
    which :func:`speed_limit` caps separately), or for a track that buckles under a
    compressive axial force (:func:`symbogie.numeric.wavenumber.branches` refuses it),
    Kenney's ``(4 k1 EI / m1^2)^(1/4)`` of the rail on its top spring
    (:func:`kenney_critical_speed`).

    Parameters
    ----------
    track : Track
        The track (dampings ignored).

    Returns
    -------
    float
        ``V_cr`` [m/s].
    """
    key = _undamped_key(track)
    speed = _LOWEST.get(key)
    if speed is None:
        try:
            found = phase_speed_minima(track)
        except ValueError:  # unstable (buckles): no free waves to match, the receptance is still defined
            found = []
        speed = found[0]["speed"] if found else kenney_critical_speed(track)
        if len(_LOWEST) >= LOWEST_CACHE_SIZE:
            _LOWEST.clear()
        _LOWEST[key] = speed
    return speed


def _rail_on_springs(track) -> bool:
    try:
        track.support[0].stiffness, track.rail.bending_stiffness, track.rail.mass  # noqa: B018
    except (AttributeError, IndexError, TypeError):  # a track of user equations: no rail on a spring
        return False
    return True


def kenney_critical_speed(track) -> float:
    """Kenney's critical speed ``v_cr = (4 k1 EI / m1^2)^(1/4)`` [m/s] of the rail on its top spring alone.

    The closed form for one spring layer under an Euler-Bernoulli rail without axial force
    (Kenney, 1954). For the paper's track it is 1299.7 m/s, below the true 1377.8 m/s of the
    rail on pads, sleepers and ballast (:func:`critical_speed`).

    Parameters
    ----------
    track : Track
        Uses the rail's ``EI`` [N m^2], ``m1`` [kg/m] and the first support spring's ``k1`` [N/m^2].

    Returns
    -------
    float
        ``v_cr`` [m/s]; ``inf`` for a track without a rail on a spring (user equations).
    """
    if not _rail_on_springs(track):
        return math.inf
    k1 = float(track.support[0].stiffness)
    EI = float(track.rail.bending_stiffness)
    m1 = float(track.rail.mass)
    return math.sqrt(2.0 * math.sqrt(k1 * EI) / m1)  # = (4 k1 EI / m1^2)^(1/4), without overflow


def critical_speed(track) -> float:
    """The track's lowest critical speed ``V_cr`` [m/s]: the reference of the speed limit.

    The lowest interior minimum over ``q > 0`` of a dispersion branch's phase speed
    ``Om_n(q)/q`` of the undamped track at rest (docs/speed.md, :eq:`eq-critical-speed`;
    :func:`lowest_critical_speed`, the same number as
    ``symbogie.critical_speeds(track).speed[0]``), cached per track. For one spring layer it is
    Kenney's ``(4 k1 EI / m1^2)^(1/4)`` (:func:`kenney_critical_speed`).

    Parameters
    ----------
    track : Track
        The track (its dampings do not matter).

    Returns
    -------
    float
        ``V_cr`` [m/s]; ``inf`` for a track without a rail on a spring (user equations), which
        is then not range-checked.
    """
    if not _rail_on_springs(track):
        return math.inf
    return float(lowest_critical_speed(track))


def _continuous(track):
    """``track.smeared()`` for a track on discrete supports (per-support values), else ``track``."""
    return track.smeared() if getattr(track, "spacing", None) is not None else track


def speed_limit(track) -> float:
    """Largest ``|V|`` [m/s] the receptance is valid for: ``2 V_cr``, and the Timoshenko rail's wave speeds.

    ``SPEED_MAX_CRITICAL`` times the larger of the track's lowest critical speed ``V_cr``
    (:func:`critical_speed`) and Kenney's critical speed of the rail on its top spring
    (:func:`kenney_critical_speed`) and, for a Timoshenko rail, at most the shear and rotation
    wave speeds ``sqrt(kGA / m1)`` and ``sqrt(EI / rhoI)`` (beyond them the receptance drifts
    from the mpmath reference by 1e-7). The larger of the two: the whole range from 0 to
    ``2 V_cr`` is covered (the paper's track: 2755.6 m/s), and a track whose lowest critical
    speed comes from a nearly flat branch (a mass layer with a tiny bending stiffness: a minimum
    of the phase speed at millimetre wavelengths) keeps the range of the track without it, where
    the damped receptance is checked against mpmath just as well.

    Parameters
    ----------
    track : Track
        The track (a track on discrete supports: its smeared track, ``track.smeared()``).

    Returns
    -------
    float
        ``min(2 max(V_cr, V_Kenney), sqrt(kGA / m1), sqrt(EI / rhoI))`` [m/s].
    """
    track = _continuous(track)
    limit = SPEED_MAX_CRITICAL * max(critical_speed(track), kenney_critical_speed(track))
    rail = getattr(track, "rail", None)
    if getattr(rail, "kind", None) == "timoshenko":
        limit = min(limit, math.sqrt(rail.shear_stiffness / rail.mass))
        if rail.rotary_inertia:
            limit = min(limit, math.sqrt(rail.bending_stiffness / rail.rotary_inertia))
    return limit


def check_speed(name: str, speed, track) -> float:
    """``speed`` [m/s] as a float if ``|V| <= speed_limit(track)`` (``2 V_cr``), else ``ValueError`` naming ``name``.

    Parameters
    ----------
    name : str
        The field or flag (``'vehicle.speed'``, ``'--speed'``).
    speed : object
        ``V`` [m/s].
    track : Track
        The track, for its lowest critical speed (:func:`critical_speed`); a track on discrete
        supports is checked as its smeared track (``track.smeared()``, the same support per metre).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If ``speed`` is not a finite number or ``|V| > speed_limit(track) (1 + SPEED_LIMIT_RTOL)``.
    """
    V = check_real(name, speed)
    track = _continuous(track)
    limit = speed_limit(track)
    if abs(V) > limit * (1.0 + SPEED_LIMIT_RTOL):
        raise ValueError(
            f"{name}: {V!r} m/s is beyond the valid range |V| <= {limit:.6g} m/s "
            f"(twice the critical speed {max(critical_speed(track), kenney_critical_speed(track)):.6g} m/s of this "
            "track, at most the wave speeds of a Timoshenko rail; up to there the receptance is checked against "
            f"mpmath; {LIMITS_DOC})"
        )
    return V


def check_memory(name: str, n_bytes: float, what: str, hint: str = "") -> None:
    """Refuse up front a request whose arrays would not fit :data:`MEMORY_BUDGET_BYTES`.

    Parameters
    ----------
    name : str
        The flag or argument that made the request that large (``'--fmax'``).
    n_bytes : float
        Estimated memory [bytes].
    what : str
        What needs it (``'a resonance search over 5-1e9 Hz'``).
    hint : str, optional
        What to change, appended to the message.

    Raises
    ------
    ValueError
        ``"<name>: <what> needs about <GB> GB, more than the budget of <MB> MB; <hint>"``.
    """
    if not n_bytes <= MEMORY_BUDGET_BYTES:
        raise ValueError(
            f"{name}: {what} needs about {n_bytes / 1e9:.3g} GB of memory, more than the budget of "
            f"{MEMORY_BUDGET_BYTES / 2**20:.0f} MiB" + (f"; {hint}" if hint else "")
        )


def check_limits(
    track, speed: float, frequency_hz=None, speed_name: str = "speed", frequency_name: str = "frequency_hz"
):
    """Refuse up front a speed or frequency outside the documented valid range (docs/limits.md).

    ``|V| <= 2 V_cr`` (:func:`check_speed`, :func:`speed_limit`) and ``f <= FREQUENCY_MAX_HZ``
    [Hz] (:func:`symbogie.model.validate.check_frequencies_max`): where the receptance is
    checked against the mpmath reference, instead of an overflow or a failed root search deep
    inside.

    Parameters
    ----------
    track : Track
        The track.
    speed : float
        ``V`` [m/s].
    frequency_hz : array_like, optional
        Frequencies [Hz] (already validated as finite and >= 0).
    speed_name, frequency_name : str, optional
        Field names used in the messages.

    Raises
    ------
    ValueError
        Naming the field, the value and the valid range (or an empty frequency array).
    """
    check_speed(speed_name, speed, track)
    if frequency_hz is not None:
        if not np.size(frequency_hz):
            raise ValueError(f"{frequency_name}: expected at least one frequency [Hz], got an empty array")
        check_frequencies_max(frequency_name, float(np.max(frequency_hz)))


def check_model_ranges(model):
    """``model`` if every value lies in its documented range and its speed within the speed limit, else ``ValueError``.

    The model file's fields, the number of wheels and layers and the wheelbase
    (:func:`symbogie.model.validate.check_field_ranges`), then the speed (``|V| <= 2 V_cr``,
    :func:`check_speed`).

    Parameters
    ----------
    model : Model
        Track and vehicle.

    Returns
    -------
    Model
        ``model`` unchanged.

    Raises
    ------
    ValueError
        Naming the model-file field (``support[0].stiffness``, ``vehicle.wheel_mass[2]``,
        ``vehicle.speed``), the value and the range.
    """
    check_field_ranges(model)
    check_speed("vehicle.speed", model.vehicle.speed, model.track)
    return model
