"""A harmonic load moving over a rail on discrete supports: the amplitudes ``a_n`` (docs/periodic.md).

For a force ``F exp(i 2 pi f t)`` at ``x' = x0 + V t`` (``x0`` from support 0 at ``t = 0``), the rail
under the load moves ``u(t) = F exp(i 2 pi f t) sum_n a_n exp(i 2 pi n V t / d)`` (:eq:`eq-moving-an`).
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from ...model.custom_track import CustomTrack
from ...model.validate import InputTypeError, check_real
from ...numeric import lattice
from ...numeric.limits import check_speed
from ...numeric.moving import moving_harmonics
from .results import MovingReceptance
from .stationary import check_frequencies, discrete_track

__all__ = ["moving_receptance", "check_harmonics", "check_rtol", "check_method", "check_speed_on_sleepers",
           "MAX_HARMONICS", "DEFAULT_RTOL", "METHODS"]

TWO_PI = 2.0 * math.pi
#: Most sleeper-passing harmonics ``H`` (``n = -H..H``) a computation accepts: the harmonics fall by
#: about a decade each on ballasted track, so 16 is far beyond what any result needs.
MAX_HARMONICS = 16
#: Default tolerance of the wavenumber integrals, relative to ``|G(x0, x0)|`` at rest.
DEFAULT_RTOL = 1e-6
#: Methods of the wavenumber integrals: the Floquet zeros subtracted (default), or the plain adaptive quadrature.
METHODS = ("poles", "quadrature")


def check_harmonics(name: str, value, minimum: int = 0) -> int:
    """``value`` as an int in ``[minimum, MAX_HARMONICS]``, else a ValueError naming ``name``.

    Parameters
    ----------
    name : str
        The field (``'harmonics'``).
    value : object
        The number of harmonics ``H``.
    minimum : int, optional
        The smallest accepted value. Default 0.

    Returns
    -------
    int

    Raises
    ------
    ValueError
        For a non-integer (InputTypeError), a negative value or one above ``MAX_HARMONICS``.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputTypeError(f"{name}: expected a whole number of harmonics, got {value!r}")
    if not minimum <= int(value) <= MAX_HARMONICS:
        raise ValueError(f"{name}: expected {minimum} <= H <= {MAX_HARMONICS} (the documented maximum), got {value!r}")
    return int(value)


def check_rtol(name: str, value) -> float:
    """A relative tolerance in ``[1e-12, 1e-2]``, else a ValueError naming ``name``.

    Parameters
    ----------
    name : str
        The field.
    value : object
        The tolerance.

    Returns
    -------
    float
    """
    v = check_real(name, value)
    if not 1e-12 <= v <= 1e-2:
        raise ValueError(f"{name}: expected a relative tolerance in [1e-12, 1e-2], got {value!r}")
    return v


def check_method(name: str, value) -> str:
    """``value`` if it is one of ``METHODS``, else a ValueError naming ``name``.

    Parameters
    ----------
    name : str
        The field (``'method'``).
    value : object
        ``'poles'`` or ``'quadrature'`` (docs/periodic.md, numerics).

    Returns
    -------
    str
    """
    if value not in METHODS:
        raise ValueError(f"{name}: expected one of {', '.join(METHODS)}, got {value!r}")
    return value


def check_speed_on_sleepers(name: str, speed, track) -> float:
    """``V`` [m/s] for a track on discrete supports: finite, >= 0, within the smeared track's speed limit.

    The limit is the one of :func:`symbogie.numeric.limits.check_speed` for ``track.smeared()`` (twice
    its lowest critical speed, at most a Timoshenko rail's wave speeds). A rail of the user's own
    (a :class:`~symbogie.model.custom_track.CustomTrack`) is not range-checked, as a continuous
    variant of the user's own is not (docs/variants.md).

    Parameters
    ----------
    name : str
        The field (``'speed'``, ``'vehicle.speed'``).
    speed : object
        The speed ``V`` [m/s].
    track : Track or CustomTrack
        On discrete supports.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        For a negative or non-finite speed or one beyond the limit.
    """
    V = check_real(name, speed)
    if V < 0:
        raise ValueError(f"{name}: the load moves in +x' (V >= 0), got {speed!r}")
    if isinstance(track, CustomTrack):  # a rail of the user's own has no critical speed here: not range-checked
        return V
    return check_speed(name, V, track.smeared())


def moving_receptance(track, frequency_hz, speed, load_position=0.0, harmonics=3, *,
                      rtol=DEFAULT_RTOL, method="poles") -> MovingReceptance:
    """The rail under a harmonic load moving over discrete supports: the amplitudes ``a_n`` [m/N].

    For a force ``F exp(i 2 pi f t)`` at ``x' = x0 + V t`` (``x0 = load_position`` from support 0 at
    ``t = 0``), the rail under the load moves ``u(t) = F exp(i 2 pi f t) sum_n a_n exp(i 2 pi n V t / d)``
    (docs/periodic.md, :eq:`eq-moving-an`): ``|a_n|`` does not depend on ``x0``, which enters as the
    phase ``exp(+i 2 pi n x0 / d)``. At ``V = 0``, ``a_0 = G(x0, x0)`` (the stationary receptance) and
    ``a_n = 0`` for ``n != 0``; as ``V -> 0+`` the ``a_n`` tend instead to the Fourier coefficients of
    ``G(x, x)`` over a bay (the load passes the supports slowly), see the docs.

    Parameters
    ----------
    track : Track or Model
        On discrete supports (a Model's track).
    frequency_hz : array_like
        The load's frequency ``f`` [Hz], finite, >= 0 (> 0 at ``V = 0``), at most ``FREQUENCY_MAX_HZ``.
    speed : float
        ``V`` [m/s], finite, >= 0, within the smeared track's speed limit.
    load_position : float, optional
        ``x0`` [m] from support 0, finite. Default 0 (over a support).
    harmonics : int, optional
        ``H``: the result holds ``n = -H..H``; ``0 <= H <= MAX_HARMONICS``. Default 3.
    rtol : float, optional
        Tolerance of the wavenumber integrals relative to ``|G(x0, x0)|`` at rest, in
        ``[1e-12, 1e-2]``. Default ``DEFAULT_RTOL``.
    method : str, optional
        ``'poles'`` (default): the Floquet zeros near the real axis subtracted in closed form, the
        rest by adaptive quadrature; ``'quadrature'``: the adaptive quadrature alone (slower; the
        independent reference). Both meet ``rtol`` (docs/periodic.md, numerics).

    Returns
    -------
    MovingReceptance
        ``harmonics`` (-H..H), ``frequency_hz``, ``amplitude`` (n, 2H + 1) [m/N], ``error`` [m/N].

    Raises
    ------
    ValueError
        For a continuous track, a bad frequency, speed, load position, number of harmonics,
        tolerance or method, naming the field.
    """
    tr = discrete_track(track)
    V = check_speed_on_sleepers("speed", speed, tr)
    f = check_frequencies(frequency_hz, positive=(V == 0.0))
    x0 = check_real("load_position", load_position)
    H = check_harmonics("harmonics", harmonics)
    rt = check_rtol("rtol", rtol)
    how = check_method("method", method)
    n = np.arange(-H, H + 1)
    if V == 0.0:
        amp = np.zeros((f.size, n.size), dtype=complex)
        amp[:, H] = lattice.stationary_receptance(tr, TWO_PI * f, np.array([x0]), x0)[:, 0]
        err = np.zeros(f.size)
    else:
        amp, err = moving_harmonics(tr, TWO_PI * f, V, x0, H, rt, method=how)
    return MovingReceptance(frequency_hz=f, harmonics=n, amplitude=amp, speed=V, load_position=x0,
                            spacing=float(tr.spacing), error=err)
