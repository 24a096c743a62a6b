"""Resonances of the bogie on the track: poles of the coupled system, and the damping study.

The contact forces solve ``A(w) dQ = -r`` (model notes sec. 6) with

.. math::

    A_{ij}(\\omega) = G(x_i - x_j; \\omega) + \\delta_{ij}\\left(\\frac{1}{k_H} - \\frac{1}{\\omega^2 M_i}\\right).

The resonances are the poles of ``A^{-1}``: the complex frequencies where
``det A(w) = 0``. With ``exp(i w t)`` a decaying mode has ``Im w > 0``. For
complex ``w`` the receptance ``G`` is the analytic continuation of the
real-axis one: every root of the track's characteristic polynomial keeps the
half-plane side it has on the real axis (limiting absorption for undamped
roots on the imaginary axis), see :mod:`symbogie.numeric.green` and notes sec. 5.

Method (all frequencies in Hz, ``p = w / 2 pi``):

1. *Candidates.* The smallest singular value of ``A`` on a fine real grid
   (local minima: the near-axis poles) and on a coarse grid of the complex
   search rectangle ``fmin <= Re p <= fmax``, ``-IM_BELOW <= Im p <= im_max``
   (local minima of ``sigma_min / sigma_max``: poles far from the axis).
2. *Newton on eigenvalue branches.* A pole is a zero of one eigenvalue
   ``mu_k(w)`` of ``A(w)``. Newton steps ``dp = mu_k / mu_k'`` with
   ``mu_k' = (X^{-1} A' X)_kk`` (``X`` right eigenvectors, ``A'`` by central
   differences) converge quadratically; the branch is followed by the overlap
   of eigenvectors. Nearly coincident poles (two far-apart bogies) sit on
   different branches with nearly orthogonal eigenvectors, so each is found
   separately; at every converged pole the other branches whose own Newton
   step is short are refined too, so that none of a cluster is lost.
3. *Counting.* Poles closer than ``MERGE_HZ`` are one cluster; its
   multiplicity is the number of branches of ``A`` at the cluster centre with
   ``|mu_k / mu_k'| < MERGE_HZ`` (the dimension of the near null space). The
   total is checked against the argument principle, the winding number of
   ``det A`` around the search rectangle.
4. *Peaks.* A pole is reported as a resonance if it shows as a peak of the
   gain ``1 / sigma_min(A(2 pi f))`` [N/m] on the real axis (the largest
   contact-force response to any roughness pattern): the gain is sampled on
   ``Re p +- (2 |Im p| + MERGE_HZ)`` and one of its local maxima there must
   have this pole as its nearest, or a pole coincident with it within
   ``MERGE_HZ + SHARE |Im p|`` (a double resonance, e.g. two decoupled
   bogies). Other poles are listed in ``suppressed`` with the reason. For an
   undamped track with ``V != 0`` the continuous sleeper layer radiates free
   waves; in the continued receptance these grow along the wheelbase like
   ``exp(2 pi Im p L / V)``, which gives rows of poles far from the real axis
   (about ``Im p ~ 50 Hz`` for the printed set) and no peak. The default
   search rectangle stops below them (:func:`_default_im_max`); pass
   ``im_max`` to include them.

   With damping, the gain (an envelope over all roughness patterns) still
   shows each mode of the printed set, while the FRF to one travelling
   roughness can merge them into one peak: that is what
   :func:`damping_study` reports (``peak_frequency_hz``).

Vehicles with bogie frames and a car body (variants notes sec. 3): ``diag(-1/(w^2 M_i))``
becomes the wheel receptance ``H_v(w)``, ``A = G + I/k_H + H_v``. The Newton convergence
scale uses ``|H_v,ii|`` instead of ``1/|w^2 M_i|``; the vehicle's modes with the wheels held
(zeros of ``det(K_rr + i w C_rr - w^2 M_rr)``) are added as seeds; the argument principle is
applied to ``det A det D_c`` (``D_c`` the vehicle's dynamic stiffness over the sprung wheels,
frames and body), because ``det A`` alone also has poles, the modes of the vehicle in the air.
Every pole is labelled by its modal participation (:func:`mode_participation`,
:func:`mode_label`): the shares of the vehicle's kinetic energy, ``'body bounce'``,
``'frame 1 pitch'``, ``'wheel 2 on track (P2-type)'``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from ..model.validate import check_positive
from ..model.vehicle import Model, check_model
from ..numeric.limits import MEMORY_BUDGET_BYTES
from ..numeric.parallel import (
    IN_FLIGHT,
    MIN_ELEMENTS,
    background,
    map_pieces,
    pieces,
    with_blas_single_thread,
)
from ..numeric.peaks import local_maxima
from ..numeric.results import Poles, axes
from ..numeric.vehicle import coupled_coordinates, dynamic_stiffness, vehicle_response
from .frf import frf, system_matrix
from .poles import MERGE_HZ, eigen_branches, follow_poles, newton

__all__ = [
    "Resonances",
    "DampingStudy",
    "resonances",
    "resonances_over_speeds",
    "coupled_poles",
    "damping_study",
    "frf_peaks",
    "pole_count",
    "mode_participation",
    "mode_label",
]

#: Poles closer than this fraction of their half-width ``Im p`` share one peak (a double resonance).
SHARE = 0.01
#: The search rectangle reaches this far below the real axis [Hz] (no poles there: passive system).
IM_BELOW = 0.5
#: Newton from a seed is given up once its iterate is farther outside the search rectangle than
#: ``max(BOX_MARGIN_HZ, BOX_MARGIN (fmax - fmin))`` [Hz] (a pole found there would be dropped anyway) ...
BOX_MARGIN_HZ = 5.0
BOX_MARGIN = 0.1
#: ... or when its step has not shrunk to a new minimum for this many iterations (a cycle).
NEWTON_PATIENCE = 8


def _old_positional(*names):
    """Accept the 0.1 positional order of the band arguments after the regular ones, with a warning.

    symbogie 0.1 took ``resonances(model, undamped, fmax, fmin)`` and
    ``damping_study(model, scales, fmax, n_freq, fmin)``; 0.2 has one order, ``fmin`` before
    ``fmax``, as keywords. Extra positional arguments are mapped to ``names`` (the old order) and
    a ``DeprecationWarning`` says so.
    """

    def wrap(fn):
        import functools
        import inspect

        n_regular = sum(
            1 for q in inspect.signature(fn).parameters.values() if q.kind is q.POSITIONAL_OR_KEYWORD
        )

        @functools.wraps(fn)
        def call(*args, **kwargs):
            if len(args) > n_regular:
                extra = args[n_regular:]
                if len(extra) > len(names):
                    raise TypeError(f"{fn.__name__}() takes at most {n_regular + len(names)} positional arguments")
                warnings.warn(
                    f"{fn.__name__}: positional {', '.join(names[: len(extra)])} are deprecated (0.1 order); "
                    "pass fmin=..., fmax=... by keyword",
                    DeprecationWarning,
                    stacklevel=2,
                )
                for name, value in zip(names, extra):
                    if name in kwargs:
                        raise TypeError(f"{fn.__name__}() got multiple values for argument {name!r}")
                    kwargs[name] = value
                args = args[:n_regular]
            return fn(*args, **kwargs)

        return call

    return wrap


def _check_band(fmin, fmax):
    fmin = check_positive("fmin", fmin)
    fmax = check_positive("fmax", fmax)
    if fmax <= fmin:
        raise ValueError(f"fmax: must be > fmin = {fmin!r}, got {fmax!r}")
    return fmin, fmax


# ------------------------------------------------------------------ linear algebra on A(w)
def _A(model: Model, p) -> np.ndarray:
    """``A`` at complex frequencies ``p`` [Hz], shape (n, nw, nw)."""
    return system_matrix(model, 2.0 * np.pi * np.asarray(p, dtype=complex))


def _steps_at(model: Model, p: np.ndarray):
    """Newton steps ``mu_k / mu_k'`` [Hz] of every branch at ``p``: shape (n, nw)."""
    mu, dmu, _ = eigen_branches(model, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = mu / dmu
    return np.where(np.isfinite(s), s, np.inf)


def _steps_and_modes(model: Model, p: np.ndarray):
    """Newton steps ``mu_k / mu_k'`` [Hz] (n, nw) and unit eigenvectors (n, nw, nw) of every branch at ``p``."""
    mu, dmu, X = eigen_branches(model, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = mu / dmu
    return np.where(np.isfinite(s), s, np.inf), X / np.linalg.norm(X, axis=1, keepdims=True)


#: A secondary seed whose first Newton iterate lands within this fraction of its step of a pole
#: already found, on that pole's eigenvector (overlap > 0.99), is not run: it would find that pole again.
KNOWN_REACH = 0.1


def _heads_to_known(target: complex, size: float, x: np.ndarray, known_p: np.ndarray, known_x: np.ndarray) -> bool:
    """Does a Newton step to ``target`` (length ``size`` [Hz], eigenvector ``x``) end on a pole already found?"""
    near = np.abs(known_p - target) < KNOWN_REACH * size
    return bool(near.any() and np.any(np.abs(known_x[near].conj() @ x) > 0.99))


def _smin(A: np.ndarray, normalise: bool = False) -> np.ndarray:
    sv = np.linalg.svd(A, compute_uv=False)
    return sv[:, -1] / sv[:, 0] if normalise else sv[:, -1]


#: Bytes per complex frequency of a sigma_min scan: ``A`` and ``G`` (16 n^2 each), their temporaries
#: and the track roots (measured with tracemalloc: about 1 kB + 80 n^2).
def _scan_bytes(n_wheels: int) -> float:
    return 1000.0 + 80.0 * n_wheels * n_wheels


def _budget_rows(n_wheels: int) -> int:
    """Frequencies of one piece of a sigma_min scan: its share of the memory budget (one per piece in flight)."""
    return max(64, int(MEMORY_BUDGET_BYTES / (8 * IN_FLIGHT * _scan_bytes(n_wheels))))


def _smin_at(model: Model, p, normalise: bool = False) -> np.ndarray:
    """``sigma_min(A(2 pi p))`` (or over ``sigma_max``) at frequencies ``p`` [Hz], in pieces within the budget.

    A large scan is split (:func:`symbogie.numeric.parallel.pieces`, by its size alone) and
    the pieces run on up to two threads: the values are the same with one thread or two.
    """
    p = np.asarray(p)
    nw = model.vehicle.n_wheels
    parts = pieces(p.size, _budget_rows(nw), nw * nw)
    return np.concatenate(map_pieces(lambda s: _smin(_A(model, p[s]), normalise), parts))


def _local_min_1d(y: np.ndarray) -> np.ndarray:
    return local_maxima(-np.asarray(y, dtype=float))


def _local_min_2d(g: np.ndarray):
    c = g[1:-1, 1:-1]
    ok = np.ones_like(c, dtype=bool)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di == 0 and dj == 0:
                continue
            ok &= c < g[1 + di : g.shape[0] - 1 + di, 1 + dj : g.shape[1] - 1 + dj]
    i, j = np.where(ok)
    return i + 1, j + 1


# ------------------------------------------------------------------ argument principle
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
    resonates (``det D(w) = 0``, the poles of ``H_v``, variants notes sec. 3); the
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
    rows = max(1, _budget_rows(nw) // 3)  # A at z, z + h and z - h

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
    mats = [_A(model, zz)]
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


# ------------------------------------------------------------------ poles
def _default_im_max(model: Model, fmax: float) -> float:
    """``min(0.1 fmax, Im cap)`` [Hz]: for an undamped moving track the continued receptance grows like
    ``exp(2 pi Im p L / |V|)`` over the wheelbase ``L`` (radiated free waves), and the search stops
    where that growth reaches 1e4."""
    im = 0.1 * fmax
    x = np.asarray(model.vehicle.positions)
    L = x.max() - x.min()
    if model.track.undamped and model.speed != 0 and L > 0:
        im = min(im, np.log(1e4) * abs(model.speed) / (2 * np.pi * L))
    return float(im)


def _scan_grid(fmin: float, fmax: float, df: float | None) -> np.ndarray:
    if df is None:
        df = min(0.05, (fmax - fmin) / 2000.0)
    n = int(np.ceil((fmax - fmin) / df)) + 1
    return np.linspace(fmin, fmax, n)


def _grid_seeds(model: Model, fmin, fmax, im_max, grid):
    """Seeds from local minima of sigma_min over a complex grid of spacing ``grid`` [Hz]."""
    fr = np.linspace(fmin, fmax, max(int((fmax - fmin) / grid) + 1, 3))
    fi = np.linspace(grid / 2, im_max, max(int(im_max / grid) + 1, 3))
    F = fr[None, :] + 1j * fi[:, None]
    G = _smin_at(model, F.ravel()).reshape(F.shape)
    ii, jj = _local_min_2d(G)
    p_c = F[ii, jj]
    if p_c.size == 0:
        return [], []
    st = _steps_at(model, p_c)
    return list(p_c), [int(k) for k in np.argmin(np.abs(st), axis=1)]


def _refine_seeds(model, seeds, branches, found, modes, fmin, fmax, im_max, step):
    """Newton from the seeds; add new poles (and their short-step sibling branches) to ``found``."""
    seeds_arr = np.array(seeds, dtype=complex)
    br_arr = np.array(branches, dtype=int)
    m = max(BOX_MARGIN_HZ, BOX_MARGIN * (fmax - fmin))
    box = (fmin - m, fmax + m, -IM_BELOW - m, im_max + m)
    for _round in range(4):
        if seeds_arr.size == 0:
            break
        p, x, ok = newton(model, seeds_arr, branch=br_arr, box=box, patience=NEWTON_PATIENCE)
        inside = ok & (p.real >= fmin) & (p.real <= fmax) & (p.imag >= -IM_BELOW) & (p.imag <= im_max)
        new = []
        for pi, xi in zip(p[inside], x[inside]):
            dup = any(abs(pi - q) < MERGE_HZ and abs(np.vdot(xq, xi)) > 0.99 for q, xq in zip(found, modes))
            if not dup:
                found.append(complex(pi))
                modes.append(xi)
                new.append(complex(pi))
        if not new:
            break
        # secondary seeds: other branches with a short step at each new pole
        new_arr = np.array(new)
        st, X = _steps_and_modes(model, new_arr)
        known_p, known_x = np.array(found, dtype=complex), np.array(modes, dtype=complex)
        s2, b2 = [], []
        for r, row in enumerate(st):
            k0 = int(np.argmin(np.abs(row)))
            for k in np.where(np.abs(row) < 10 * step)[0]:
                if k != k0 and not _heads_to_known(new_arr[r] - row[k], abs(row[k]), X[r, :, k], known_p, known_x):
                    s2.append(new_arr[r])
                    b2.append(int(k))
        seeds_arr = np.array(s2, dtype=complex)
        br_arr = np.array(b2, dtype=int)


#: Half-width [Hz] of the strips around cut-on frequencies left out of the argument-principle count.
CUT_GAP_HZ = 0.05


def _cut_on_frequencies(model: Model, f: np.ndarray) -> list:
    """Frequencies [Hz] on the grid ``f`` where the number of track roots on the imaginary axis changes.

    Undamped with ``V != 0``, two free-wave roots meet on the axis there (a cut-on):
    a branch point of the receptance continued to complex frequencies, with a cut
    running up the vertical continuation path. ``det A`` is not analytic across it,
    so the argument principle is applied between these frequencies only.
    """
    if not model.track.undamped:
        return []
    from ..numeric.green import track_roots

    n_ax = track_roots(model.track, 2.0 * np.pi * f, model.speed).on_axis.sum(axis=1)
    i = np.where(np.diff(n_ax) != 0)[0]
    return [float(0.5 * (f[k] + f[k + 1])) for k in i]


def _pieces(fmin, fmax, cuts):
    edges = [fmin] + [c for c in cuts if fmin < c < fmax] + [fmax]
    out = []
    for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        a2 = a + (CUT_GAP_HZ if k > 0 else 0.0)
        b2 = b - (CUT_GAP_HZ if k < len(edges) - 2 else 0.0)
        if b2 > a2:
            out.append((a2, b2))
    return out


def _piecewise_count(model, f, fmin, fmax, im_max, cuts) -> int:
    return sum(pole_count(model, a, b, im_max) for a, b in _pieces(fmin, fmax, cuts))


def _n_checked(poles, cuts) -> int:
    """Poles outside the strips around the cut-on frequencies (the ones the count covers)."""
    return int(sum(all(abs(p.real - c) > CUT_GAP_HZ for c in cuts) for p in poles))


def _rigid_track_poles(model: Model) -> np.ndarray:
    """Complex frequencies ``p`` [Hz], ``Re p > 0``, of the vehicle's frame and body modes with the wheels held.

    Zeros of ``det(K_rr + i w C_rr - w^2 M_rr)`` over the frame and body
    coordinates (variants notes sec. 3), from the companion matrix of
    ``s^2 M + s C + K`` with ``s = i w``.
    """
    v = model.vehicle
    if not v.has_suspension:
        return np.zeros(0, dtype=complex)
    from ..numeric.vehicle import matrices

    M, C, K = matrices(v)
    r = np.arange(v.n_wheels, v.n_coordinates)
    Mi = 1.0 / np.diag(M)[r]
    n = r.size
    comp = np.zeros((2 * n, 2 * n))
    comp[:n, n:] = np.eye(n)
    comp[n:, :n] = -Mi[:, None] * K[np.ix_(r, r)]
    comp[n:, n:] = -Mi[:, None] * C[np.ix_(r, r)]
    s_ = np.linalg.eigvals(comp)
    p = -1j * s_ / (2.0 * np.pi)
    return p[p.real > 0]


def _find_poles(model: Model, fmin: float, fmax: float, im_max: float, df: float | None = None, check: bool = True):
    """All poles in the search rectangle, with multiplicity; returns (poles, modes, grid, gain, count)."""
    f = _scan_grid(fmin, fmax, df)
    step = f[1] - f[0]
    cuts = _cut_on_frequencies(model, f) if check else []
    g_real = _smin_at(model, f)  # on two threads
    # the count needs neither the scan nor the poles: on a second thread it runs beside Newton (whose
    # eigendecompositions leave the interpreter free; beside the scan it starved the scan's threads)
    large = f.size * model.vehicle.n_wheels**2 >= MIN_ELEMENTS
    with background(_piecewise_count, model, f, fmin, fmax, im_max, cuts, large=large and check) as counting:
        return _search(model, f, g_real, step, cuts, counting, fmin, fmax, im_max, check)


def _search(model: Model, f, g_real, step, cuts, counting, fmin, fmax, im_max, check):
    """:func:`_find_poles` from the real-axis scan ``g_real`` on ``f``; ``counting`` gives the count."""
    seeds, branches = [], []
    # near-axis candidates: every branch with a short Newton step at a local minimum
    i_min = _local_min_1d(g_real)
    if i_min.size:
        p_c = f[i_min].astype(complex)
        st = _steps_at(model, p_c)
        for r, row in enumerate(st):
            ks = np.where(np.abs(row) < 10 * step)[0]
            if ks.size == 0:
                ks = [int(np.argmin(np.abs(row)))]
            for k in ks:
                seeds.append(p_c[r])
                branches.append(int(k))
    # the vehicle's own modes (frame and body on a rigid track) seed the poles near them: with damping
    # they need not show as minima of sigma_min on the real axis, and sit below the coarse complex grid
    for q in _rigid_track_poles(model):
        if fmin <= q.real <= fmax and -IM_BELOW <= q.imag <= im_max:
            for k in range(model.vehicle.n_wheels):
                seeds.append(q)
                branches.append(k)
    found: list[complex] = []
    modes: list[np.ndarray] = []
    _refine_seeds(model, seeds, branches, found, modes, fmin, fmax, im_max, step)
    count, clustered = None, None
    for grid in (2.0, 1.0, 0.5):  # far candidates: complex grid, refined while the count disagrees
        if im_max > grid:
            n_before = len(found)
            _refine_seeds(model, *_grid_seeds(model, fmin, fmax, im_max, grid), found, modes, fmin, fmax, im_max, step)
            clustered = None if len(found) != n_before else clustered
        if not check:
            break
        if count is None:
            try:
                count = counting.result()
            except ArithmeticError as exc:  # boundary through a pole: report, do not fail
                warnings.warn(str(exc), RuntimeWarning, stacklevel=3)
                break
        clustered = _clusters(model, found, modes) if clustered is None else clustered
        if _n_checked(clustered[0], cuts) == count:
            break
    poles, pmodes = _clusters(model, found, modes) if clustered is None else clustered
    if count is not None and count != _n_checked(poles, cuts):
        warnings.warn(
            f"resonances: found {_n_checked(poles, cuts)} poles but the argument principle counts {count} "
            f"in {fmin}..{fmax} Hz x {-IM_BELOW}..{im_max} Hz"
            + (
                f" (excluding +-{CUT_GAP_HZ} Hz around the cut-on frequencies {[round(c, 3) for c in cuts]})"
                if cuts
                else ""
            )
            + "; the winding number counts zeros minus singularities of det A, and the continued receptance"
            " is singular where a free wave ahead of the load and one behind it pinch (near cut-ons of an"
            " undamped moving track), so the poles found may still be complete",
            RuntimeWarning,
            stacklevel=3,
        )
    return poles, pmodes, f, g_real, count


def _square_count(model: Model, c: complex, r: float):
    """Poles in the square ``c +- r`` [Hz] by the argument principle, or None if its boundary meets one."""
    try:
        return pole_count(model, c.real - r, c.real + r, c.imag + r, c.imag - r)
    except ArithmeticError:
        return None


def _clusters(model: Model, found, modes):
    """Merge poles closer than MERGE_HZ; repeat each cluster by its multiplicity."""
    if not found:
        return np.zeros(0, complex), []
    order = np.argsort(np.real(found))
    found = [found[i] for i in order]
    modes = [modes[i] for i in order]
    groups: list[list[int]] = []
    for i, p in enumerate(found):
        for g in groups:
            if any(abs(p - found[j]) < MERGE_HZ for j in g):
                g.append(i)
                break
        else:
            groups.append([i])
    centres = np.array([np.mean([found[j] for j in g]) for g in groups])
    steps = np.abs(_steps_at(model, centres))
    # multiplicity of a cluster by the argument principle on a small square around it (the squares
    # are not counted on two threads: building A off the real axis holds the interpreter, no faster)
    squares = {}
    for gi, (g, c, row) in enumerate(zip(groups, centres, steps)):
        if len(g) > 1 or int(np.sum(row < 1e-3)) > 1:
            r = max(10 * MERGE_HZ, 3 * max(abs(found[j] - c) for j in g))
            # other clusters inside the same square are distinct poles already found: the count is shared
            others = sum(
                1
                for k, c2 in enumerate(centres)
                if k != gi and abs(c2.real - c.real) <= r and abs(c2.imag - c.imag) <= r
            )
            squares[gi] = (c, r, others)
    counts = {gi: _square_count(model, c, r) for gi, (c, r, _) in squares.items()}
    out, out_modes = [], []
    for gi, (g, c, row) in enumerate(zip(groups, centres, steps)):
        mult = len(g)
        if gi in squares:
            others = squares[gi][2]
            if counts[gi] is not None:
                mult = max(1, counts[gi] - others)
            else:  # the square's boundary passes through a pole: the near null space instead
                mult = max(len(g), int(np.sum(row < MERGE_HZ)) - others)
        for j in g[:mult]:
            out.append(found[j])
            out_modes.append(modes[j])
        for _ in range(mult - len(g)):
            out.append(c)
            out_modes.append(modes[g[0]])
    out = np.array(out, dtype=complex)
    order = np.lexsort((out.imag, out.real))
    return out[order], [out_modes[i] for i in order]


@with_blas_single_thread
def coupled_poles(model: Model, fmin: float = 5.0, fmax: float = 200.0, im_max: float | None = None) -> Poles:
    """Poles of the coupled bogie-track system [Hz] in the search rectangle.

    Parameters
    ----------
    model : Model
    fmin, fmax : float
        Band of ``Re p`` [Hz], ``0 < fmin < fmax``.
    im_max : float, optional
        Upper edge of the search rectangle in ``Im p`` [Hz]; default
        ``0.1 fmax``.

    Returns
    -------
    Poles
        A complex array (:class:`symbogie.numeric.results.Poles`) of the poles
        ``p = w / 2 pi`` [Hz], sorted by real part, with multiplicity; ``Im p > 0``
        decays (``exp(i w t)``). It carries ``speed``, ``band_hz`` and ``im_max_hz``
        and has ``to_dict()`` and ``plot()``.
    """
    check_model(model)
    fmin, fmax = _check_band(fmin, fmax)
    im_max = _default_im_max(model, fmax) if im_max is None else check_positive("im_max", im_max)
    poles = _find_poles(model, fmin, fmax, im_max)[0]
    return Poles(poles, speed=float(model.speed), band_hz=(float(fmin), float(fmax)), im_max_hz=float(im_max))


# ------------------------------------------------------------------ peaks
def frf_peaks(frequency_hz, values) -> list:
    """Local maxima of ``|values|`` per column, refined by parabolic interpolation.

    Parameters
    ----------
    frequency_hz : array_like, shape (n,)
        Uniformly spaced frequencies [Hz].
    values : array_like, shape (n,) or (n, n_wheels)
        FRF samples (complex or real).

    Returns
    -------
    list of ndarray
        For each column, the peak frequencies [Hz], ascending. The vertex of the
        parabola through the three samples around a maximum (of ``|values|``).
    """
    f = np.asarray(frequency_hz, dtype=float)
    v = np.abs(np.asarray(values))
    if v.ndim == 1:
        v = v[:, None]
    if v.shape[0] != f.size:
        raise ValueError(f"values: expected {f.size} rows to match frequency_hz, got shape {v.shape}")
    out = []
    for col in v.T:
        i = local_maxima(col)
        y0, y1, y2 = col[i - 1], col[i], col[i + 1]
        den = y0 - 2 * y1 + y2
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.where(den != 0, 0.5 * (y0 - y2) / den, 0.0)
        d = np.clip(d, -0.5, 0.5)
        h0 = f[i - 1]
        h1 = f[i]
        h2 = f[i + 1]
        out.append(np.where(d >= 0, h1 + d * (h2 - h1), h1 + d * (h1 - h0)))
    return out


def _peak_windows(centre: np.ndarray, half: np.ndarray, n_local: int):
    """Real-axis samples [Hz] of the peak test, shared by windows that overlap.

    Pole ``k`` is sampled over ``centre_k +- half_k`` at a spacing of at most
    ``2 half_k / (n_local - 1)``. A set of overlapping windows (a cluster of nearly
    equal poles) is sampled once, on a grid over their union no coarser than the
    finest window's own spacing, when that takes fewer points than sampling each
    window apart (a window then holds ``n_local - 1`` or more of them). Returns the
    list of sample arrays (one per group) and, for each pole, its group and the
    slice of that group's samples inside its window. A window alone keeps the
    points ``centre + half * linspace(-1, 1, n_local)``.
    """
    lo, hi, h = centre - half, centre + half, 2.0 * half / (n_local - 1)
    groups: list[list[int]] = []
    span: list[list[float]] = []  # [left, right, spacing, points] of each group
    for k in np.argsort(lo, kind="stable"):
        if groups and lo[k] <= span[-1][1]:
            g_lo, g_hi, g_h, g_n = span[-1]
            m_hi, m_h = max(g_hi, hi[k]), min(g_h, h[k])
            m_n = int(np.ceil((m_hi - g_lo) / m_h - 1e-9)) + 1
            if m_n <= g_n + n_local:
                groups[-1].append(int(k))
                span[-1] = [g_lo, m_hi, m_h, m_n]
                continue
        groups.append([int(k)])
        span.append([lo[k], hi[k], h[k], n_local])
    t = np.linspace(-1.0, 1.0, n_local)
    grids, where = [], [None] * centre.size
    for gi, (members, (g_lo, g_hi, _, g_n)) in enumerate(zip(groups, span)):
        if len(members) == 1:
            k = members[0]
            grids.append(centre[k] + half[k] * t)
            where[k] = (gi, slice(0, n_local))
            continue
        f = np.linspace(g_lo, g_hi, g_n)
        grids.append(f)
        for k in members:  # every sample inside the window (the union's spacing is at most the window's own)
            a = int(np.searchsorted(f, lo[k] - 1e-12 * abs(lo[k]), "left"))
            b = int(np.searchsorted(f, hi[k] + 1e-12 * abs(hi[k]), "right"))
            where[k] = (gi, slice(a, b))
    return grids, where


def _shows_as_peak(model: Model, poles: np.ndarray, n_local: int = 201):
    """For each pole: does it show as a peak of the gain ``1/sigma_min(A)`` on the real axis?

    The gain is sampled over ``Re p +- (2 |Im p| + MERGE_HZ)`` at the spacing of ``n_local``
    points or finer (overlapping windows share one grid, :func:`_peak_windows`);
    the pole shows if one of the local maxima there has this pole as its
    nearest (or a pole coincident with it within ``MERGE_HZ``). Returns
    ``(shows, reasons)``.
    """
    if poles.size == 0:
        return np.zeros(0, dtype=bool), []
    half = 2.0 * np.abs(poles.imag) + MERGE_HZ
    grids, where = _peak_windows(poles.real, half, n_local)
    F = np.concatenate(grids)
    ok_f = F > 0
    gain = np.full(F.shape, np.nan)
    uniq, inverse = np.unique(F[ok_f], return_inverse=True)  # equal poles (a cluster's repeats) share samples
    gain[ok_f] = 1.0 / _smin_at(model, uniq)[inverse.ravel()]
    starts = np.cumsum([0] + [g.size for g in grids])
    shows = np.zeros(poles.size, dtype=bool)
    merged_with: list = [None] * poles.size
    for k in range(poles.size):
        gi, sl = where[k]
        fk = F[starts[gi] : starts[gi + 1]][sl]
        gk = gain[starts[gi] : starts[gi + 1]][sl]
        i = local_maxima(np.nan_to_num(gk, nan=-np.inf))
        for fp in fk[i]:
            d = np.abs(poles - fp)
            j = int(np.argmin(d))
            if abs(poles[j] - poles[k]) <= MERGE_HZ + SHARE * abs(poles[j].imag):
                shows[k] = True
                break
            merged_with[k] = poles[j]
    reasons = []
    for k, p in enumerate(poles):
        zeta = p.imag / abs(p)
        if shows[k]:
            reasons.append("")
            continue
        why = f"no peak of the gain 1/sigma_min(A) [N/m] within Re p +- 2 Im p; damping ratio {zeta:.3g}"
        if merged_with[k] is not None and abs(merged_with[k] - p) < 0.5 * abs(p):
            why += (
                f"; the nearby pole at {merged_with[k].real:.4f}{merged_with[k].imag:+.4f}j Hz "
                "owns the only peak there (merged by damping/radiation)"
            )
        if zeta > 0.05:
            why += "; the pole lies far from the real axis" + (
                ": radiation of free waves into the track (undamped with V != 0: the continuous sleeper layer radiates)"
                if getattr(model.track, "undamped", False) and model.speed != 0
                else ""
            )
        reasons.append(why)
    return shows, reasons


# ------------------------------------------------------------------ modal participation
#: Coordinates whose share of the vehicle's kinetic energy is at least this fraction of the largest share
#: are named together in a mode's label.
LABEL_SHARE = 0.5


def mode_participation(model: Model, pole_hz, contact_force) -> dict:
    """Share of each vehicle coordinate in the kinetic energy of a mode of the coupled system.

    At the pole ``p`` (``w = 2 pi p``) the mode's contact forces ``dQ`` (a null
    vector of ``A(w)``) drive the vehicle: ``u = -D(w)^{-1} B dQ`` (variants notes
    sec. 3). The share of coordinate ``k`` is

    .. math::

        s_k = \\frac{M_{kk} |u_k|^2}{\\sum_l M_{ll} |u_l|^2},

    its part of the vehicle's kinetic energy (``M`` is diagonal: wheel, frame and
    body masses and pitch inertias). The track's own motion is not counted.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    pole_hz : complex
        The pole ``p = w / 2 pi`` [Hz].
    contact_force : array_like of complex, shape (n_wheels,)
        The mode's contact forces ``dQ`` (any normalisation).

    Returns
    -------
    dict
        ``{coordinate name: share}`` with the names of
        :meth:`~symbogie.model.vehicle.Vehicle.coordinate_names` (``'wheel 1'``,
        ``'frame 1 bounce'``, ``'body pitch'``, ...); the shares add up to 1.

    Raises
    ------
    ValueError
        If ``pole_hz`` is zero or not finite, or ``contact_force`` has the wrong length.
    """
    check_model(model)
    v = model.vehicle
    w = 2.0 * np.pi * complex(pole_hz)
    q = np.asarray(contact_force, dtype=complex).reshape(1, -1)
    u = vehicle_response(v, np.array([w]), q)[0]
    m = np.concatenate(
        [
            np.asarray(v.masses, dtype=float),
            np.array([x for b in v.bogies for x in (b.frame_mass, b.frame_pitch_inertia)]),
            np.array([] if v.body is None else [v.body.mass, v.body.pitch_inertia]),
        ]
    )
    e = m * np.abs(u) ** 2
    total = e.sum()
    e = e / total if total > 0 and np.isfinite(total) else np.full(e.shape, 1.0 / e.size)
    return {name: float(x) for name, x in zip(v.coordinate_names(), e)}


def mode_label(participation: dict) -> str:
    """A short name for a mode from its kinetic-energy shares (:func:`mode_participation`).

    The coordinates whose share is at least ``LABEL_SHARE`` (0.5) times the
    largest are named: wheels as ``'wheel 2 on track (P2-type)'`` or
    ``'wheels 1, 3 on track (P2-type)'`` (the unsprung mass bouncing on the track
    stiffness), frame and body coordinates by name (``'frame 1 pitch'``,
    ``'body bounce'``), joined by ``' + '``.

    Parameters
    ----------
    participation : dict
        ``{coordinate name: share}``.

    Returns
    -------
    str
        The label (``''`` for an empty dict).
    """
    if not participation:
        return ""
    top = max(participation.values())
    names = [k for k, x in participation.items() if x >= LABEL_SHARE * top]
    wheels = [k.split()[1] for k in names if k.startswith("wheel ")]
    parts = [k for k in names if not k.startswith("wheel ")]
    # the dominant group first
    lead = max(names, key=lambda k: participation[k])
    if wheels:
        w = ("wheel " if len(wheels) == 1 else "wheels ") + ", ".join(wheels) + " on track (P2-type)"
        parts = [w] + parts if lead.startswith("wheel ") else parts + [w]
    return " + ".join(parts)


def _labels(model: Model, poles, modes):
    parts, labels = [], []
    for p, x in zip(poles, modes):
        try:
            d = mode_participation(model, p, x)
        except (ValueError, np.linalg.LinAlgError):
            d = {}
        parts.append(d)
        labels.append(mode_label(d))
    return labels, parts


# ------------------------------------------------------------------ results
@dataclass(frozen=True)
class Resonances:
    """Resonances of the coupled system.

    Attributes
    ----------
    frequency_hz : ndarray
        ``Re p`` [Hz] of the poles that show as peaks, ascending (with multiplicity).
    poles_hz : complex ndarray
        Those poles ``p = w / 2 pi`` [Hz] (``Im p > 0`` decays).
    damping_ratio : ndarray
        ``Im p / |p|`` [-] of those poles.
    suppressed : list of dict
        ``{"pole_hz": complex, "reason": str}`` for poles found in the search
        rectangle that give no peak.
    count : int or None
        Poles in the search rectangle by the argument principle (None if it
        could not be evaluated).
    undamped : bool
        Whether the dampings were set to zero.
    band_hz : tuple
        ``(fmin, fmax, im_max)`` of the search rectangle [Hz].
    labels : list of str
        For each pole of ``poles_hz``, which bodies move most (:func:`mode_label`):
        ``'body bounce'``, ``'frame 1 pitch'``, ``'wheel 2 on track (P2-type)'``, ...
        (suppressed poles carry theirs under the key ``"label"``).
    participation : list of dict
        For each pole of ``poles_hz``, ``{coordinate: share of the vehicle's kinetic
        energy}`` (:func:`mode_participation`).
    """

    frequency_hz: np.ndarray
    poles_hz: np.ndarray
    damping_ratio: np.ndarray
    suppressed: list = field(default_factory=list)
    count: int | None = None
    undamped: bool = True
    band_hz: tuple = ()
    labels: list = field(default_factory=list)
    participation: list = field(default_factory=list)

    def to_dict(self) -> dict:
        """JSON-ready: complex numbers as ``[re, im]`` pairs."""
        return {
            "frequency_hz": [float(v) for v in self.frequency_hz],
            "poles_hz": [[float(p.real), float(p.imag)] for p in self.poles_hz],
            "damping_ratio": [float(z) for z in self.damping_ratio],
            "suppressed": [
                {"pole_hz": [float(s["pole_hz"].real), float(s["pole_hz"].imag)], "reason": s["reason"]}
                | ({"label": s["label"]} if "label" in s else {})
                for s in self.suppressed
            ],
            "count": self.count,
            "undamped": self.undamped,
            "band_hz": [float(b) for b in self.band_hz],
            "labels": list(self.labels),
            "participation": [{k: float(x) for k, x in d.items()} for d in self.participation],
        }

    def __array__(self, dtype=None, copy=None):
        """``numpy.asarray(resonances)``: the frequencies ``frequency_hz`` [Hz], ascending."""
        a = np.asarray(self.frequency_hz, dtype=float if dtype is None else dtype)
        return a.copy() if copy else a

    def plot(self, ax=None):
        """The poles in the complex frequency plane, each with its mode label.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
            With labelled axes and units.
        """
        ax = axes(ax)
        p = np.atleast_1d(self.poles_hz)
        ax.plot(p.real, p.imag, "o", label="resonances")
        for i, pole in enumerate(p):
            if i < len(self.labels):
                ax.annotate(self.labels[i], (pole.real, pole.imag), textcoords="offset points", xytext=(4, 4),
                            fontsize="x-small")
        sup = [s["pole_hz"] for s in self.suppressed]
        if sup:
            ax.plot(np.real(sup), np.imag(sup), "x", color="0.5", label="suppressed")
        ax.set_xlabel("Re p [Hz]")
        ax.set_ylabel("Im p [Hz] (decay rate)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small")
        return ax


@_old_positional("fmax", "fmin")
@with_blas_single_thread
def resonances(
    model: Model,
    undamped: bool = True,
    *,
    fmin: float = 5.0,
    fmax: float = 200.0,
    im_max: float | None = None,
    df: float | None = None,
    check: bool = True,
) -> Resonances:
    """Resonance frequencies of the bogie on the track, by root finding on ``det A(w) = 0``.

    Parameters
    ----------
    model : Model
        Track and vehicle (any number of wheels; any speed ``V``, including 0).
    undamped : bool
        If True (default) all dampings are set to zero first: the track's and the
        suspension's (:meth:`~symbogie.model.vehicle.Model.without_damping`).
    fmax, fmin : float
        Band [Hz] of the real parts of the poles searched, ``0 < fmin < fmax``.
    im_max : float, optional
        Upper edge [Hz] of the complex search rectangle; default ``0.1 fmax``, and for an
        undamped track with ``V != 0`` at most ``ln(1e4) |V| / (2 pi L)`` (``L`` the wheelbase).
    df : float, optional
        Spacing [Hz] of the real-axis scan; default ``min(0.05, (fmax - fmin) / 2000)``.
    check : bool
        Count the poles by the argument principle and warn on a mismatch.

    Returns
    -------
    Resonances
        ``frequency_hz`` ascending; poles to ``STEP_TOL_HZ`` (Newton), far
        better than the 1e-4 Hz asked for; each pole labelled by the bodies that
        move most (``labels``, ``participation``). With bogie frames and a body the
        poles include the vehicle's modes (body and frame bounce and pitch: pass a
        ``fmin`` below 1 Hz for the body).
    """
    check_model(model)
    fmin, fmax = _check_band(fmin, fmax)
    if df is not None:
        df = check_positive("df", df)
    m = model.without_damping() if undamped else model
    im_max = _default_im_max(m, fmax) if im_max is None else check_positive("im_max", im_max)
    from .tolerance import check_resonance_search  # issue 13 (analysis.tolerance)

    check_resonance_search(m, fmin, fmax, df)  # the memory budget and the valid band, up front
    poles, pmodes, f, gain, count = _find_poles(m, fmin, fmax, im_max, df, check)
    return _result(m, poles, pmodes, count, undamped, (fmin, fmax, im_max))


def _result(m: Model, poles, pmodes, count, undamped: bool, band: tuple) -> Resonances:
    """The Resonances of the poles found: which show as peaks, Im within its error set to 0, labels."""
    from .tolerance import zero_within_error  # issue 13 (analysis.tolerance)

    shows, reasons = _shows_as_peak(m, poles)
    kept = zero_within_error(m, poles[shows])  # an Im below the pole's error bound is 0, not a sign
    labels, parts = _labels(m, poles, pmodes)
    sup = [
        {"pole_hz": complex(p), "reason": r, "label": lab}
        for p, s, r, lab in zip(poles, shows, reasons, labels)
        if not s
    ]
    return Resonances(
        frequency_hz=kept.real.copy(),
        poles_hz=kept,
        damping_ratio=kept.imag / np.abs(kept) if kept.size else np.zeros(0),
        suppressed=sup,
        count=count,
        undamped=bool(undamped),
        band_hz=band,
        labels=[lab for lab, s in zip(labels, shows) if s],
        participation=[d for d, s in zip(parts, shows) if s],
    )


# ------------------------------------------------------------------ resonances against speed
#: Spacing [Hz] of the coarse real-axis scan that checks a set of poles continued from the previous speed.
SWEEP_REAL_STEP_HZ = 0.25
#: Spacing [Hz] of the coarse complex grid of the same check.
SWEEP_GRID_HZ = 2.0
#: A scan minimum within this many scan spacings of a pole (plus ``|Im p|`` on the real axis) is that pole's.
SWEEP_MATCH = 1.5


def _coarse_minima(m: Model, fmin, fmax, im_max):
    """Local minima of sigma_min(A) on a coarse real-axis scan and of sigma_min/sigma_max on a coarse grid."""
    n_r = max(int(np.ceil((fmax - fmin) / SWEEP_REAL_STEP_HZ)) + 1, 3)
    fr = np.linspace(fmin, fmax, n_r)
    real = fr[_local_min_1d(_smin_at(m, fr))]
    grid = np.zeros(0, complex)
    if im_max > SWEEP_GRID_HZ:
        g = SWEEP_GRID_HZ
        fc = np.linspace(fmin, fmax, max(int((fmax - fmin) / g) + 1, 3))
        fi = np.linspace(g / 2, im_max, max(int(im_max / g) + 1, 3))
        F = fc[None, :] + 1j * fi[:, None]
        ii, jj = _local_min_2d(_smin_at(m, F.ravel(), normalise=True).reshape(F.shape))
        grid = F[ii, jj]
    return real, grid, fr[1] - fr[0]


def _unexplained(m: Model, poles: np.ndarray, fmin, fmax, im_max):
    """Coarse scan minima that no pole explains, and whether every pole sits next to a minimum.

    A real-axis minimum is a pole's if the pole lies below the grid (``|Im p| <= SWEEP_GRID_HZ / 2``)
    and within ``SWEEP_MATCH`` scan spacings plus ``|Im p|`` of the minimum in ``Re p``; a grid
    minimum is a pole's if within ``SWEEP_MATCH`` grid spacings in both directions.
    """
    real, grid, hr = _coarse_minima(m, fmin, fmax, im_max)
    near = np.abs(poles.imag) <= 0.5 * SWEEP_GRID_HZ  # below the grid: the real-axis scan sees these
    reach = np.where(near, SWEEP_MATCH * hr + np.abs(poles.imag), -1.0)  # a near pole's dip on the real axis
    on_real = np.abs(poles.real[:, None] - real[None, :]) <= reach[:, None]  # (poles, real minima)
    h = SWEEP_MATCH * SWEEP_GRID_HZ
    d = poles[:, None] - grid[None, :]
    on_grid = (np.abs(d.real) <= h) & (np.abs(d.imag) <= h)  # (poles, grid minima)
    seeds = np.concatenate([real[~on_real.any(axis=0)].astype(complex), grid[~on_grid.any(axis=0)]])
    supported = bool((on_real.any(axis=1) | on_grid.any(axis=1)).all())
    return seeds, supported


def _nothing_new(m: Model, poles: np.ndarray, seeds: np.ndarray, fmin, fmax, im_max) -> bool:
    """Newton from every unexplained seed (on its shortest-step branch, as the full search's grid seeds):
    True if none converges inside the rectangle to a pole not already in ``poles``."""
    if seeds.size == 0:
        return True
    mg = max(BOX_MARGIN_HZ, BOX_MARGIN * (fmax - fmin))
    box = (fmin - mg, fmax + mg, -IM_BELOW - mg, im_max + mg)
    p, _, ok = newton(m, seeds, box=box, patience=NEWTON_PATIENCE)  # on the branch of the shortest step
    inside = ok & (p.real >= fmin) & (p.real <= fmax) & (p.imag >= -IM_BELOW) & (p.imag <= im_max)
    for q in p[inside]:
        if poles.size == 0 or np.min(np.abs(poles - q)) > 1e3 * MERGE_HZ:
            return False
    return True


def _continued(m_prev: Model, m: Model, prev_poles, prev_modes, velocity, fmin, fmax, im_max):
    """The poles of ``m`` followed from those of ``m_prev`` (:func:`~symbogie.analysis.poles.follow_poles`),
    or None where a fresh search is needed: a pole lost, or the coarse scans show something new."""
    p, x = prev_poles, prev_modes
    if p.size:
        try:
            p, x = follow_poles((m_prev, m), p, modes=x, max_depth=1, patience=NEWTON_PATIENCE,
                                velocity_hz=velocity)
        except (RuntimeError, ValueError, np.linalg.LinAlgError):
            return None
        inside = (p.real >= fmin) & (p.real <= fmax) & (p.imag >= -IM_BELOW) & (p.imag <= im_max)
        p, x = p[inside], x[inside]
    seeds, supported = _unexplained(m, p, fmin, fmax, im_max)
    if not supported or not _nothing_new(m, p, seeds, fmin, fmax, im_max):
        return None
    return _clusters(m, list(p), list(x))


@with_blas_single_thread
def resonances_over_speeds(
    model: Model,
    speeds,
    undamped: bool = True,
    *,
    fmin: float = 5.0,
    fmax: float = 200.0,
    df: float | None = None,
    info: bool = False,
):
    """:func:`resonances` at each speed of a sweep, each speed's poles followed from the previous speed's.

    At the first speed, and wherever the check below fails, the poles come from the full
    search of :func:`resonances` (``check=False``). Elsewhere the previous speed's poles are
    followed to the new speed by Newton on their eigenvalue branches
    (:func:`symbogie.analysis.poles.follow_poles`, one step, at most one bisection), and the
    result is checked against coarse scans of the search rectangle: every local minimum of
    ``sigma_min(A)`` on the real axis (spacing ``SWEEP_REAL_STEP_HZ``) lies within
    ``SWEEP_MATCH`` spacings plus ``|Im p|`` of a followed pole's ``Re p``, every local minimum
    of ``sigma_min / sigma_max`` on a complex grid (spacing ``SWEEP_GRID_HZ``) within
    ``SWEEP_MATCH`` grid spacings of one, and every followed pole next to such a minimum. A
    pole lost, a new one (through the edges of the rectangle, or from a cut-on of an
    undamped moving track) or a disagreement sends that speed to the full search. The poles
    then go through the same clustering, peak test and error bound as in :func:`resonances`.

    Parameters
    ----------
    model : Model
        Track and vehicle; its speed is replaced by each of ``speeds``.
    speeds : array_like, shape (n_V,)
        ``V`` [m/s], finite; neighbouring speeds should be close (a sweep).
    undamped : bool
        Set all dampings to zero first, as :func:`resonances`. Default True.
    fmin, fmax : float
        Band [Hz] of the real parts of the poles, ``0 < fmin < fmax``.
    df : float, optional
        Spacing [Hz] of the full search's real-axis scan (as :func:`resonances`).
    info : bool
        Also return ``{"continued": n, "searched": n, "searched_speeds": [...]}``. Default False.

    Returns
    -------
    list of Resonances or (list, dict)
        One per speed, as ``resonances(model.with_speed(V), undamped, fmin=fmin, fmax=fmax,
        check=False)`` gives (``count`` None).
    """
    check_model(model)
    fmin, fmax = _check_band(fmin, fmax)
    if df is not None:
        df = check_positive("df", df)
    from .tolerance import check_resonance_search

    check_resonance_search(model, fmin, fmax, df)
    v = np.atleast_1d(np.asarray(speeds, dtype=float))
    out, stats = [], {"continued": 0, "searched": 0, "searched_speeds": []}
    prev, velocity = None, None
    for V in v:
        m = model.with_speed(float(V))
        m = m.without_damping() if undamped else m
        im_max = _default_im_max(m, fmax)
        if velocity is not None:  # the last step's change, scaled to this step
            velocity = velocity[0] * (float(V) - prev[0].speed) / velocity[1]
        found = None if prev is None else _continued(prev[0], m, prev[1], prev[2], velocity, fmin, fmax, im_max)
        if found is None:
            found = _find_poles(m, fmin, fmax, im_max, df, check=False)[:2]
            stats["searched"] += 1
            stats["searched_speeds"].append(float(V))
        else:
            stats["continued"] += 1
        poles = np.asarray(found[0], dtype=complex)
        velocity = _velocity(prev, m, poles)
        prev = (m, poles, np.array(found[1], dtype=complex).reshape(poles.size, m.vehicle.n_wheels))
        out.append(_result(m, poles, found[1], None, undamped, (fmin, fmax, im_max)))
    return (out, stats) if info else out


def _velocity(prev, m: Model, poles: np.ndarray):
    """The change of each pole over the last speed step and that step [m/s] (same poles in order), or None."""
    if prev is None or prev[1].shape != poles.shape or not poles.size or m.speed == prev[0].speed:
        return None
    order_new, order_old = np.lexsort((poles.imag, poles.real)), np.lexsort((prev[1].imag, prev[1].real))
    if np.max(np.abs(poles[order_new] - prev[1][order_old])) > 0.05 * np.max(np.abs(poles)):
        return None  # not plainly the same poles: no prediction
    vel = np.empty_like(poles)
    vel[order_new] = poles[order_new] - prev[1][order_old]
    return vel, m.speed - prev[0].speed


# ------------------------------------------------------------------ damping study
@dataclass(frozen=True)
class DampingStudy:
    """Poles and damped FRF peaks as all track dampings are scaled.

    Attributes
    ----------
    scales : ndarray, shape (n_scales,)
        Damping scale factors [-] (1 = nominal), ascending from 0.
    poles_hz : complex ndarray, shape (n_scales, n_poles)
        Poles [Hz] tracked continuously from the undamped resonances.
    peak_frequency_hz : list (n_scales) of list (n_wheels) of ndarray
        Peak frequencies [Hz] of the wheel FRF ``|z_i / r0|`` at each scale.
    frequency_hz : ndarray
        The FRF grid [Hz].
    """

    scales: np.ndarray
    poles_hz: np.ndarray
    peak_frequency_hz: list
    frequency_hz: np.ndarray

    def to_dict(self) -> dict:
        """JSON-ready: complex poles as ``[re, im]`` [Hz]; the FRF grid as an array [Hz].

        Returns
        -------
        dict
            ``units``, ``scales``, ``poles_hz``, ``peak_frequency_hz``, ``frequency_hz``.
        """
        return {
            "units": {"scales": "-", "poles_hz": "Hz", "peak_frequency_hz": "Hz", "frequency_hz": "Hz"},
            "scales": [float(s) for s in self.scales],
            "poles_hz": [[[float(p.real), float(p.imag)] for p in row] for row in self.poles_hz],
            "peak_frequency_hz": [[[float(v) for v in w] for w in row] for row in self.peak_frequency_hz],
            "frequency_hz": [float(f) for f in self.frequency_hz],
        }

    def plot(self, ax=None):
        """The root locus: every pole's path in the complex plane as the damping grows.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
            With labelled axes and units.
        """
        ax = axes(ax)
        for k in range(self.poles_hz.shape[1]):
            path = self.poles_hz[:, k]
            ax.plot(path.real, path.imag, marker=".", label=f"pole {k + 1}")
        ax.set_xlabel("Re p [Hz]")
        ax.set_ylabel("Im p [Hz] (decay rate)")
        ax.set_title(f"damping scaled {self.scales[0]:g}..{self.scales[-1]:g} x nominal")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small")
        return ax


def _track_poles(model: Model, scales: np.ndarray, start: np.ndarray, modes: list) -> np.ndarray:
    """Follow each pole from ``start`` (at ``scales[0]``) through the damping scales.

    Each step is :func:`symbogie.analysis.poles.follow_poles` (the one pole tracker) from the
    model at one scale to the next, predicting from the last step; a pole that cannot be followed
    (all together, then alone) is NaN from there on.
    """
    out = np.full((scales.size, start.size), np.nan + 0j)
    out[0] = start
    if start.size == 0:
        return out
    p = start.astype(complex)
    x = np.array(modes, dtype=complex)
    vel = np.zeros_like(p)
    alive = np.ones(p.size, dtype=bool)
    prev = model.with_damping_scaled(float(scales[0]))
    for i in range(1, scales.size):
        m = model.with_damping_scaled(float(scales[i]))
        idx = np.where(alive)[0]
        try:
            new, xn = follow_poles((prev, m), p[idx], x[idx], velocity_hz=vel[idx], patience=8)
        except RuntimeError:
            new, xn = np.full(idx.size, np.nan + 0j), x[idx]
            for j in range(idx.size):  # one at a time: a pole lost does not take the others with it
                try:
                    one, xo = follow_poles((prev, m), p[idx[j : j + 1]], x[idx[j : j + 1]],
                                           velocity_hz=vel[idx[j : j + 1]], patience=8)
                except RuntimeError:
                    continue
                new[j], xn[j] = one[0], xo[0]
        ok = np.isfinite(new)
        vel[idx[ok]] = new[ok] - p[idx[ok]]
        p[idx[ok]], x[idx[ok]] = new[ok], xn[ok]
        alive[idx[~ok]] = False
        out[i, idx[ok]] = new[ok]
        prev = m
    return out


@_old_positional("fmax", "n_freq", "fmin")
@with_blas_single_thread
def damping_study(
    model: Model, scales=None, *, fmin: float = 5.0, fmax: float = 200.0, n_freq: int = 2000
) -> DampingStudy:
    """Poles and damped FRF peaks as every track damping is scaled from 0 to 2x nominal.

    Parameters
    ----------
    model : Model
        Track and vehicle at nominal damping; ``V > 0`` (the FRFs need it).
    scales : array_like, optional
        Damping scale factors [-], ascending, starting at 0; default
        ``linspace(0, 2, 41)``.
    fmax, fmin : float
        Band [Hz] for the undamped resonances and the FRFs.
    n_freq : int
        Number of FRF frequencies in ``[fmin, fmax]``.

    Returns
    -------
    DampingStudy
    """
    check_model(model)
    fmin, fmax = _check_band(fmin, fmax)
    if scales is None:
        scales = np.linspace(0.0, 2.0, 41)
    try:
        scales = np.asarray(scales, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"scales: expected real numbers, got {scales!r}") from None
    if scales.ndim != 1 or scales.size < 1 or not np.all(np.isfinite(scales)) or np.any(scales < 0):
        raise ValueError(f"scales: expected a 1-D array of finite values >= 0, got {scales!r}")
    if scales[0] != 0 or np.any(np.diff(scales) <= 0):
        raise ValueError(f"scales: must start at 0 and increase, got {scales!r}")
    if isinstance(n_freq, bool) or not isinstance(n_freq, (int, np.integer)) or n_freq < 3:
        raise ValueError(f"n_freq: expected an integer >= 3, got {n_freq!r}")
    if model.speed <= 0:
        raise ValueError(f"vehicle.speed: the damping study's FRFs need V > 0, got {model.speed!r}")
    m0 = model.with_damping_scaled(0.0)
    poles, modes, f, gain, _ = _find_poles(m0, fmin, fmax, _default_im_max(m0, fmax), None, check=False)
    shows, _ = _shows_as_peak(m0, poles)
    start = poles[shows]
    start_modes = [mo for mo, s in zip(modes, shows) if s]
    tracked = _track_poles(model, scales, start, start_modes)
    freq = np.linspace(fmin, fmax, int(n_freq))
    peaks = []
    for s in scales:
        r = frf(model.with_damping_scaled(float(s)), freq)
        peaks.append(frf_peaks(freq, r.wheel))
    return DampingStudy(scales, tracked, peaks, freq)
