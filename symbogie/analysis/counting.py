"""Counting the poles in a rectangle by the argument principle: the winding number of det A along its boundary.

The number of zeros of ``det A(2 pi p)`` inside a rectangle of complex frequencies ``p`` [Hz]
(:func:`pole_count`) checks that a search found every pole
(:func:`symbogie.analysis.pole_search.find_poles`) and gives the multiplicity of a cluster of
nearly coincident poles (:func:`square_count`). For an undamped moving track the receptance
continued to complex frequencies has branch points at the cut-on frequencies
(:func:`cut_on_frequencies`); the count is then taken between them
(:func:`piecewise_count`), leaving out strips ``CUT_GAP_HZ`` wide.
"""

from __future__ import annotations

import numpy as np

from ..model.vehicle import Model, check_model
from ..numeric.green import track_roots
from ..numeric.parallel import map_pieces, pieces, with_blas_single_thread
from ..numeric.vehicle import coupled_coordinates, dynamic_stiffness
from .box import IM_BELOW, SearchBox
from .scan import budget_rows, system_matrix_hz

__all__ = [
    "pole_count",
    "piecewise_count",
    "square_count",
    "cut_on_frequencies",
    "n_checked",
    "COUNT_SPACING_HZ",
    "COUNT_MIN_SAMPLES",
    "PHASE_AGREE",
    "CUT_GAP_HZ",
]

#: Initial samples of an edge of the argument-principle contour: one per ``COUNT_SPACING_HZ``, at least
#: ``COUNT_MIN_SAMPLES``, at most 201; bisected from there until the phase is resolved (:func:`_edge_phase`).
COUNT_SPACING_HZ = 1.0
COUNT_MIN_SAMPLES = 33


def _edge_samples(model: Model, length: float) -> int:
    """Initial samples of a contour edge of ``length`` [Hz] (the adaptive refinement then resolves the phase)."""
    return int(min(201, max(COUNT_MIN_SAMPLES, np.ceil(length / COUNT_SPACING_HZ) + 1)))


@with_blas_single_thread
def pole_count(model: Model, fmin: float, fmax: float, im_max: float, im_min: float = -IM_BELOW) -> int:
    """Number of zeros of ``det A`` (poles, with multiplicity) in a rectangle, by the argument principle.

    Strictly the winding number is zeros minus singularities of ``det A``. The
    receptance continued to complex frequencies is singular where a root of the
    left half-plane set meets one of the right set (a pinch; for an undamped
    moving track near its cut-on frequencies). Damped tracks and the
    neighbourhood of the wheel resonances are free of these.

    The winding number of ``det A(p)`` along the boundary of
    ``[fmin, fmax] x [im_min, im_max]`` [Hz]. Each edge starts with one sample per
    ``COUNT_SPACING_HZ`` (33 to 201) and is bisected until on every step the phase change
    of ``det A``, and its trapezoidal prediction from the phase rate
    ``Im(tr(A^-1 dA/dp) dp)`` at both ends, are below ``pi / 4`` and agree within
    ``PHASE_AGREE`` (``pi / 8``). The rate sees a turn of ``2 pi`` or more hidden between two
    samples, which the phase alone cannot (with 48 wheels ``det A`` turns dozens of times
    along the band); the samples follow the phase instead of a fixed density per wheel:

    .. math::

        n = \\frac{1}{2\\pi} \\oint_{\\partial R} d \\arg \\det A(2 \\pi p) .

    With bogie frames or a body, ``det A`` has poles where the vehicle in the air
    resonates (``det D(w) = 0``, the poles of ``H_v``; docs/theory.md, :ref:`theory-vehicle-poles`); the
    winding number is then taken of ``det A det D_c``, with ``D_c`` the block of
    the vehicle's dynamic stiffness over the sprung wheels, frames and body,
    which is analytic there: it counts the poles of the coupled system.

    Parameters
    ----------
    model : Model
        Track and vehicle (``A`` as :func:`symbogie.analysis.frf.system_matrix`).
    fmin, fmax : float
        Real-part limits of the rectangle, ``Re p`` [Hz], ``fmin < fmax``.
    im_max : float
        Upper imaginary limit ``Im p`` [Hz] (``Im p > 0``: decaying modes).
    im_min : float, optional
        Lower imaginary limit ``Im p`` [Hz]. Default ``-IM_BELOW`` (-0.5 Hz),
        just below the real axis.

    Returns
    -------
    int
        The winding number of ``det A`` along the boundary (zeros minus
        singularities inside, with multiplicity).

    Raises
    ------
    ValueError
        If ``model`` is not a :class:`~symbogie.model.Model`.
    ArithmeticError
        If the boundary passes (numerically) through a pole, the sampling does
        not resolve the phase, or the winding number is not close to an integer.
    """
    check_model(model)
    corners = [complex(fmin, im_min), complex(fmax, im_min), complex(fmax, im_max), complex(fmin, im_max)]
    _, coords = coupled_coordinates(model.vehicle)
    nw = model.vehicle.n_wheels
    rows = max(1, budget_rows(nw) // 3)  # A at z, z + h and z - h

    def sign_rate(z):
        parts = map_pieces(lambda s: _sign_and_rate(model, z[s], coords), pieces(z.size, rows, 3 * nw * nw))
        return np.concatenate([q[0] for q in parts]), np.concatenate([q[1] for q in parts])

    total = sum(_edge_phase(sign_rate, a, b, _edge_samples(model, abs(b - a)))
                for a, b in zip(corners, corners[1:] + corners[:1]))
    n = total / (2.0 * np.pi)
    if abs(n - round(n)) > 0.1:
        raise ArithmeticError(f"pole_count: winding number {n} is not an integer")
    return int(round(n))


def _sign_and_rate(model: Model, z: np.ndarray, coords: np.ndarray):
    """``det A / |det A|`` and ``d ln det A / dp`` [1/Hz] at ``z`` [Hz] (times ``det D_c`` with bogies).

    The derivative is ``tr(A^-1 A')`` with ``A'`` a central difference of step ``1e-6 max(|p|, 1)`` Hz.
    """
    z = np.asarray(z, dtype=complex)
    n = z.size
    h = 1e-6 * np.maximum(np.abs(z), 1.0)
    zz = np.concatenate([z, z + h, z - h])
    mats = [system_matrix_hz(model, zz)]
    if coords.size:  # det A det D_c: the poles of H_v (vehicle modes in the air) cancel
        D = dynamic_stiffness(model.vehicle, 2.0 * np.pi * zz)
        mats.append(D[:, coords[:, None], coords[None, :]])
    sign, rate = np.ones(n, dtype=complex), np.zeros(n, dtype=complex)
    with np.errstate(all="ignore"):
        for M in mats:
            sign = sign * np.linalg.slogdet(M[:n])[0]
            dM = (M[n : 2 * n] - M[2 * n :]) / (2.0 * h[:, None, None])
            try:
                rate = rate + np.trace(np.linalg.solve(M[:n], dM), axis1=1, axis2=2)
            except np.linalg.LinAlgError:
                rate = np.full(n, np.nan + 0j)
    if not (np.all(np.isfinite(sign)) and np.all(np.isfinite(rate))) or np.any(sign == 0):
        raise ArithmeticError(f"pole_count: det A is singular or not finite on the boundary near {z[0]}")
    return sign, rate


#: An interval of the contour is resolved when the phase step of ``det A`` and its trapezoidal prediction
#: from the phase rate at the ends are both below ``pi / 4`` and agree within ``PHASE_AGREE`` [rad].
PHASE_AGREE = np.pi / 8


def _edge_phase(sign_rate, a: complex, b: complex, n0: int) -> float:
    """The change of ``arg det A`` [rad] from ``a`` to ``b`` [Hz], bisecting until every step is resolved.

    A step is resolved when ``|d arg| <= pi / 4``, the trapezoidal rule on the phase rate
    ``Im(d ln det A / dp (b - a))`` predicts at most ``pi / 4`` and agrees with it within
    ``PHASE_AGREE``: a turn of ``2 pi`` (or more) hidden between two samples shows in the rate.
    """
    t = np.linspace(0.0, 1.0, n0)
    sg, rt = sign_rate(a + (b - a) * t)
    for _ in range(48):
        dphi = np.angle(sg[1:] / sg[:-1])
        slope = np.imag(rt * (b - a))  # d arg / dt
        pred = 0.5 * (slope[1:] + slope[:-1]) * np.diff(t)
        bad = (np.abs(dphi) > np.pi / 4) | (np.abs(pred) > np.pi / 4) | (np.abs(dphi - pred) > PHASE_AGREE)
        if not bad.any():
            return float(dphi.sum())
        tm = 0.5 * (t[:-1] + t[1:])[bad]
        sm, rm = sign_rate(a + (b - a) * tm)
        t, sg, rt = np.concatenate([t, tm]), np.concatenate([sg, sm]), np.concatenate([rt, rm])
        order = np.argsort(t)
        t, sg, rt = t[order], sg[order], rt[order]
    raise ArithmeticError("pole_count: boundary sampling did not resolve the phase of det A")


#: Half-width [Hz] of the strips around cut-on frequencies left out of the argument-principle count.
CUT_GAP_HZ = 0.05


def cut_on_frequencies(model: Model, f: np.ndarray) -> list:
    """Frequencies [Hz] on the grid ``f`` where the number of track roots on the imaginary axis changes.

    Undamped with ``V != 0``, two free-wave roots meet on the axis there (a cut-on):
    a branch point of the receptance continued to complex frequencies, with a cut
    running up the vertical continuation path. ``det A`` is not analytic across it,
    so the argument principle is applied between these frequencies only.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    f : ndarray, shape (n,)
        Ascending real frequencies [Hz] (the search's real-axis grid).

    Returns
    -------
    list of float
        The midpoints [Hz] of the grid steps where the count changes; empty for a damped track.
    """
    if not model.track.undamped:
        return []
    n_ax = track_roots(model.track, 2.0 * np.pi * f, model.speed).on_axis.sum(axis=1)
    i = np.where(np.diff(n_ax) != 0)[0]
    return [float(0.5 * (f[k] + f[k + 1])) for k in i]


def _strips(fmin, fmax, cuts):
    """The intervals of ``fmin..fmax`` [Hz] between the cut-ons, each ``CUT_GAP_HZ`` clear of them."""
    edges = [fmin] + [c for c in cuts if fmin < c < fmax] + [fmax]
    out = []
    for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        a2 = a + (CUT_GAP_HZ if k > 0 else 0.0)
        b2 = b - (CUT_GAP_HZ if k < len(edges) - 2 else 0.0)
        if b2 > a2:
            out.append((a2, b2))
    return out


def piecewise_count(model: Model, box: SearchBox, cuts) -> int:
    """Poles in the search rectangle by the argument principle, left out ``CUT_GAP_HZ`` around each cut-on.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    box : SearchBox
        The search rectangle [Hz].
    cuts : list of float
        Cut-on frequencies [Hz] (:func:`cut_on_frequencies`).

    Returns
    -------
    int
        The sum of :func:`pole_count` over the strips between the cut-ons.

    Raises
    ------
    ArithmeticError
        As :func:`pole_count` (a boundary through a pole).
    """
    return sum(pole_count(model, a, b, box.im_max) for a, b in _strips(box.fmin, box.fmax, cuts))


def n_checked(poles, cuts) -> int:
    """Poles outside the strips around the cut-on frequencies (the ones the count covers).

    Parameters
    ----------
    poles : sequence of complex
        Poles [Hz].
    cuts : list of float
        Cut-on frequencies [Hz].

    Returns
    -------
    int
        Poles whose ``Re p`` is farther than ``CUT_GAP_HZ`` from every cut-on.
    """
    return int(sum(all(abs(p.real - c) > CUT_GAP_HZ for c in cuts) for p in poles))


def square_count(model: Model, c: complex, r: float):
    """Poles in the square ``c +- r`` [Hz] by the argument principle, or None if its boundary meets one.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    c : complex
        Centre of the square [Hz].
    r : float
        Half its side [Hz].

    Returns
    -------
    int or None
        :func:`pole_count` of the square, None where it raises ``ArithmeticError``.
    """
    try:
        return pole_count(model, c.real - r, c.real + r, c.imag + r, c.imag - r)
    except ArithmeticError:
        return None
