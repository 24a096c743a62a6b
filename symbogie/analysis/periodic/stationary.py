"""A track on discrete supports at rest: the stationary receptance and the free (Floquet) waves.

The closed forms of docs/periodic.md (:eq:`eq-stationary`, :eq:`eq-floquet`) evaluated by
:mod:`symbogie.numeric.lattice`.
"""

from __future__ import annotations

import math

import numpy as np

from ...model.track import Track
from ...model.validate import check_frequencies_max, check_real
from ...model.vehicle import Model
from ...numeric import lattice
from ...numeric.receptance import as_frequencies, as_positions
from .results import FloquetDispersion, StationaryReceptance

__all__ = ["receptance", "dispersion", "stop_bands", "pinned_pinned_frequency", "check_frequencies",
           "discrete_track"]

TWO_PI = 2.0 * math.pi
#: Frequencies [Hz] scanned per octave for the stop bands before each edge is bisected.
SCAN_PER_OCTAVE = 60
#: Relative width to which a stop band's edges are bisected.
EDGE_RTOL = 1e-10


def discrete_track(model, name: str = "track") -> Track:
    """The track on discrete supports of a Model or a Track, else a ValueError naming ``name``.

    Parameters
    ----------
    model : Model or Track
        What to compute for.
    name : str, optional
        The field for the messages. Default ``'track'``.

    Returns
    -------
    Track
        With a spacing.

    Raises
    ------
    ValueError
        For a continuous track or another type.
    """
    track = model.track if isinstance(model, Model) else model
    return lattice.check_discrete(track, name)


def check_frequencies(frequency_hz, name: str = "frequency_hz", positive: bool = True) -> np.ndarray:
    """Frequencies [Hz] for a periodic analysis: finite, >= 0 (> 0 if ``positive``), at most the documented maximum.

    Parameters
    ----------
    frequency_hz : array_like
        Frequencies [Hz], scalar or 1-D.
    name : str, optional
        The field for the messages.
    positive : bool, optional
        Refuse ``f = 0`` (the free rail has no static Green's function). Default True.

    Returns
    -------
    float ndarray, shape (n,)

    Raises
    ------
    ValueError
        Naming ``name`` and the bad value.
    """
    f = as_frequencies(frequency_hz, name)
    if not f.size:
        raise ValueError(f"{name}: expected at least one frequency [Hz], got an empty array")
    check_frequencies_max(name, float(f.max()))
    if positive and np.any(f == 0.0):
        raise ValueError(f"{name}: the receptance of a track on discrete supports is computed for f > 0 "
                         "(the free rail under a static point force has no Green's function), got 0.0")
    return f


def receptance(model, frequency_hz, x, load_position: float = 0.0, speed=None) -> StationaryReceptance:
    """Stationary receptance ``G(x, x0)`` [m/N] of a track on discrete supports (V = 0).

    The rail at ``x`` under a unit harmonic force at ``x0``, both measured from support 0 (supports
    at ``x = j d``; ``x0 = 0`` over a support, ``d/2`` at midspan). Closed form of docs/periodic.md
    (:eq:`eq-stationary`): the support displacements are geometric in the support index, so no
    quadrature is needed; ``G(x + d, x0 + d) = G(x, x0) = G(x0, x)``.

    Parameters
    ----------
    model : Track or Model
        The track (a Model's track) on discrete supports.
    frequency_hz : array_like
        Frequencies [Hz], finite, > 0, at most ``FREQUENCY_MAX_HZ``.
    x : array_like
        Receivers [m] from support 0, finite.
    load_position : float, optional
        ``x0`` [m] from support 0, finite. Default 0 (over a support).
    speed : float, optional
        ``V`` [m/s]; only 0 (a Model's own speed is not used: a load moving over discrete
        supports has no stationary receptance, see :func:`symbogie.periodic.moving_receptance`).

    Returns
    -------
    StationaryReceptance
        Complex, shape (n_freq, n_x), with ``frequency_hz``, ``x``, ``load_position``, ``spacing``.

    Raises
    ------
    ValueError
        For a continuous track, a bad frequency, position or load position, or a speed other than 0.
    """
    track = discrete_track(model)
    if speed is not None and check_real("speed", speed) != 0.0:
        raise ValueError(f"speed: the receptance of a track on discrete supports is stationary (V = 0); for a "
                         f"moving load use symbogie.periodic.moving_receptance, got {speed!r}")
    f = check_frequencies(frequency_hz)
    xs = as_positions(x)
    x0 = check_real("load_position", load_position)
    G = lattice.stationary_receptance(track, TWO_PI * f, xs, x0)
    return StationaryReceptance(G, frequency_hz=f, x=xs, load_position=x0, spacing=float(track.spacing))


def _propagating(track: Track, f: np.ndarray) -> np.ndarray:
    """Number of propagating Floquet waves of the undamped track at each frequency [Hz]."""
    c, _, _ = lattice.floquet(track, TWO_PI * f)
    real = np.abs(c.imag) <= 1e-9 * (1.0 + np.abs(c))
    return (real & (np.abs(c.real) <= 1.0)).sum(axis=0)


def stop_bands(track: Track, fmax: float, fmin: float = 0.0) -> tuple:
    """The stop bands [Hz] of the undamped track between ``fmin`` and ``fmax``: no wave propagates.

    The number of propagating Floquet waves (a root ``c = cos(b d)`` of docs/periodic.md, :eq:`eq-floquet` real in
    ``[-1, 1]``) is scanned on a logarithmic grid (``SCAN_PER_OCTAVE`` per octave from 1 Hz) and each
    change is bisected to ``EDGE_RTOL``.

    Parameters
    ----------
    track : Track
        On discrete supports (its dampings and loss factor are set to 0).
    fmax : float
        Upper end [Hz] of the scan, > 0.
    fmin : float, optional
        Lower end [Hz]. Default 0 (the band from 0 to the first cut-on included).

    Returns
    -------
    tuple of (float, float)
        ``(f_lo, f_hi)`` [Hz] of each stop band, ascending; a band open at ``fmax`` ends there.
    """
    bare = track.with_damping_scaled(0.0)
    lo = max(fmin, 1e-3)
    n = max(16, int(SCAN_PER_OCTAVE * math.log2(max(fmax, 2.0 * lo) / lo)) + 1)
    f = np.geomspace(lo, fmax, n)
    count = _propagating(bare, f)
    edges = np.flatnonzero(np.diff(count))
    a, b = f[edges].copy(), f[edges + 1].copy()
    ca = count[edges]
    for _ in range(int(math.log2(1.0 / EDGE_RTOL)) + 2):  # bisection of every edge at once
        mid = np.sqrt(a * b)
        cm = _propagating(bare, mid) if mid.size else mid
        same = cm == ca
        a, b = np.where(same, mid, a), np.where(same, b, mid)
    edge_f = 0.5 * (a + b)
    opens = count[edges + 1] == 0  # entering a stop band
    bands, start = [], (fmin if count[0] == 0 else None)
    for fe, o in zip(edge_f, opens):
        if o:
            start = float(fe)
        elif start is not None:
            bands.append((start, float(fe)))
            start = None
    if start is not None:
        bands.append((start, float(fmax)))
    return tuple(bands)


def pinned_pinned_frequency(track: Track) -> float:
    """The pinned-pinned frequency [Hz]: the undamped free rail's lowest wave of wavenumber ``pi/d``.

    The root in ``w`` of ``D((pi/d)^2, w) = 0`` (docs/periodic.md, :eq:`eq-ghat`; the wave has nodes at every
    support, so the supports do not enter): for an Euler-Bernoulli rail without axial force
    ``(pi / (2 d^2)) sqrt(EI / m1)``; lower for a Timoshenko rail. Found on a logarithmic scan from
    1 Hz to 1 MHz and bisected to full precision.

    Parameters
    ----------
    track : Track
        On discrete supports.

    Returns
    -------
    float
        ``f_pp`` [Hz] (``nan`` if the rail has none below 1 MHz).
    """
    bare = track.with_damping_scaled(0.0)
    s_pp = (math.pi / bare.spacing) ** 2

    def D(f):
        _, Dc = lattice.rail_polynomials(bare, TWO_PI * np.atleast_1d(f))
        out = Dc[0].real.copy()
        for a in Dc[1:]:
            out = out * s_pp + a.real
        return out

    f = np.geomspace(1.0, 1e6, 4000)
    v = D(f)
    sign = np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))
    if not sign.size:
        return math.nan
    a, b = f[sign[0]], f[sign[0] + 1]
    va = v[sign[0]]
    for _ in range(80):
        m = 0.5 * (a + b)
        vm = D(m)[0]
        a, b, va = (m, b, vm) if np.sign(vm) == np.sign(va) else (a, m, va)
        if b - a <= 4e-16 * b:
            break
    return float(0.5 * (a + b))


def dispersion(track, frequency_hz) -> FloquetDispersion:
    """The free (Floquet) waves of a track on discrete supports at each frequency (docs/periodic.md, :eq:`eq-floquet`).

    A free wave has ``w(x + d) = exp(-i b d) w(x)``: ``cos(b d)`` is a root of ``1 + K_s S = 0``,
    a polynomial in ``cos(b d)`` (degree 2 for the built-in rails). Each wave's wavenumber in the
    first zone and its decay per metre; the stop bands and the pinned-pinned frequency of the
    undamped track.

    Parameters
    ----------
    track : Track or Model
        On discrete supports (a Model's track).
    frequency_hz : array_like
        Frequencies [Hz], finite, > 0, at most ``FREQUENCY_MAX_HZ``.

    Returns
    -------
    FloquetDispersion
        ``wavenumber`` [1/m], ``decay`` [Np/m] (n, n_waves), ``stop_bands_hz`` (0 to the highest
        frequency), ``pinned_pinned_hz``.

    Raises
    ------
    ValueError
        For a continuous track or a bad frequency.
    """
    track = discrete_track(track)
    f = check_frequencies(frequency_hz)
    _, _, b = lattice.floquet(track, TWO_PI * f)
    order = np.argsort(-b.imag, axis=0)  # least decaying first
    b = np.take_along_axis(b, order, axis=0).T
    return FloquetDispersion(
        frequency_hz=f, wavenumber=np.abs(b.real), decay=-b.imag, propagation_constant=b,
        stop_bands_hz=stop_bands(track, float(f.max())), pinned_pinned_hz=pinned_pinned_frequency(track),
        spacing=float(track.spacing), signature=track.signature,
    )
