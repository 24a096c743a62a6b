"""The moving-frame Green's function of the rail, in residue form (NumPy only).

For a unit harmonic load ``exp(i w t)`` at moving-frame position ``xi`` and a
receiver at ``x``, ``s = x - xi`` (docs/theory.md, :eq:`eq-residue`):

.. math::

    G(s) = \\sum_{\\mathrm{Re}\\,\\lambda_j<0} \\frac{N(\\lambda_j)}{P'(\\lambda_j)} e^{\\lambda_j s}
    \\quad (s \\ge 0), \\qquad
    G(s) = -\\sum_{\\mathrm{Re}\\,\\lambda_j>0} \\frac{N(\\lambda_j)}{P'(\\lambda_j)} e^{\\lambda_j s}
    \\quad (s < 0),

where ``lambda_j`` are the roots of the characteristic polynomial
``P(lambda) = det L(lambda; w, V)`` and ``N`` is the rail cofactor. It is the
inverse Fourier transform ``(1/2 pi) int N(ik)/P(ik) exp(iks) dk`` evaluated
by residues.

Half-plane assignment. A damped track has no root on ``Re lambda = 0``. An
undamped one can (free waves; the continuous sleeper layer gives such roots at
any speed when ``V != 0``). Their side follows from *limiting absorption*:
the frequency is given a vanishing negative imaginary part, ``w -> w - i eps``
(causality for ``exp(i w t)``; the same as a vanishing mass-proportional
damping), and each root goes to the side it moves to,
``d lambda / d eps = i (dP/dw) / (dP/d lambda)``. For complex frequencies the
sides are continued along a path from the real axis (:func:`track_roots` with
``continue_from_real=True``), not re-decided by the sign of ``Re lambda``.

Numerics. On a real frequency grid the roots come from certified
continuation along frequency (:mod:`symbogie.numeric.roots`): eigenvalues of the
companion matrix at a few anchors, Newton from there, and a root-inclusion
certificate for every frequency; frequencies the certificate cannot vouch for
(clustered roots, tiny leading coefficients as ``V -> 0``, sparse grids, too
few frequencies) are computed by the robust path, companion eigenvalues plus
Newton polishing at that frequency. Unsorted grids are sorted internally.
``Roots.fallback`` marks the frequencies that took the robust path. Complex
frequencies follow each root up from the real axis the same way, with
eigenvalue matching as the fallback. ``symbogie.options(fast_path=False)``
(:mod:`symbogie.config`) takes the robust path everywhere. See ``docs/performance.md``.
"""

from __future__ import annotations

import numpy as np

from ..config import get_option
from ..model.track import Track
from . import roots as _rt
from .characteristic import Roots, coefficient_arrays, static_degree
from .precision import refine_roots

__all__ = ["track_roots", "green", "AXIS_TOL"]

#: Roots with ``|Re lambda| <= AXIS_TOL * |lambda|`` are treated as lying on the
#: imaginary axis; their side is decided by limiting absorption.
AXIS_TOL = 1e-9


def _strip_leading_zeros(P: np.ndarray, dP: np.ndarray):
    lead = 0
    while lead < P.shape[1] - 1 and not np.any(P[:, lead]):
        lead += 1
    return P[:, lead:], dP[:, lead:]


def _sides(lam, P, dPw):
    """Left/right assignment with limiting absorption for roots on the axis."""
    on_axis = np.abs(lam.real) <= AXIS_TOL * np.abs(lam)
    left = lam.real < 0
    rows = np.flatnonzero(on_axis.any(axis=1))
    if rows.size:  # d lambda / d eps only where a root is on the axis
        z = lam[rows]
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            drift = 1j * _rt.horner(dPw[rows], z) / _rt.horner(_rt.derivative(P[rows]), z)
        left[rows] = np.where(on_axis[rows], drift.real < 0, left[rows])
    return left, on_axis


#: Below this ratio of the far roots' magnitude to the near roots' (both
#: estimated from the coefficients), all roots come from one companion matrix.
#: Above it (``V -> 0``: the leading coefficients vanish like powers of ``V``)
#: the near roots come from the degree-4 tail of ``P`` and the far roots, whose
#: residues are smaller than ``|G(0)|`` by more than ``SPLIT_RATIO**-4``, from
#: the leading part, and their residues are set to zero.
SPLIT_RATIO = 1e5


def _far_ratio(P: np.ndarray, d0: int = 4) -> np.ndarray:
    """Estimated ratio of the smallest far root to the near-root scale, per row (``d0`` near roots)."""
    d = P.shape[1] - 1
    if d <= d0:
        return np.zeros(P.shape[0])
    a = np.abs(P)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        beta = (a[:, -1] / a[:, -(d0 + 1)]) ** (1.0 / d0)  # near-root scale from the V = 0 part
        ref = a[:, -(d0 + 1)] * beta**d0
        est = np.full(P.shape[0], np.inf)
        for j in range(d - d0):
            cj = a[:, j] * beta ** (d - j)
            est = np.minimum(est, np.where(cj > 0, (ref / cj) ** (1.0 / (d - d0 - j)), np.inf))
    return np.where(np.isfinite(beta) & (beta > 0), est, 0.0)


def _robust(P: np.ndarray, d0: int = 4):
    """All roots by companion eigenvalues + Newton; the V -> 0 split. Returns lam, far."""
    d = P.shape[1] - 1
    split = _far_ratio(P, d0) > SPLIT_RATIO
    lam = np.empty((P.shape[0], d), dtype=complex)
    far = np.zeros(lam.shape, dtype=bool)
    if (~split).any():
        lam[~split] = _rt.polish(P[~split], _rt.companion_roots(P[~split]))
    if split.any():
        Ps = P[split]
        near = _rt.polish(Ps, _rt.companion_roots(Ps[:, -(d0 + 1) :]))
        with np.errstate(over="ignore", invalid="ignore"):
            lam[split] = np.concatenate([near, _rt.companion_roots(Ps[:, : d - d0 + 1])], axis=1)
        far[split, d0:] = True
    return lam, far


#: Frequencies are processed in chunks of this many rows (memory stays bounded for 1e6).
CHUNK = 16384


def _fast(P: np.ndarray, dPw: np.ndarray, omega: np.ndarray, d0: int = 4):
    """Certified fast roots on a real grid, robust path for the rows it cannot certify.

    Returns lam, far (both root-major, (d, n)) and fallback (n,): the rows
    computed by the robust path.
    """
    n, d = P.shape[0], P.shape[1] - 1
    lam = np.empty((d, n), dtype=complex)
    far = np.zeros((d, n), dtype=bool)
    fallback = np.ones(n, dtype=bool)
    # tiny leading coefficients (V -> 0: far roots) and too few frequencies: robust
    fast = ~(_far_ratio(P, d0) > SPLIT_RATIO)
    if get_option("fast_path") and fast.sum() >= _rt.MIN_FAST:
        rows = np.flatnonzero(fast)
        order = rows[np.argsort(omega[rows], kind="stable")]  # unsorted input: sort, then continue
        in_order = order.size == n and np.all(order[1:] > order[:-1])
        for start in range(0, order.size, CHUNK):
            idx = order[start : start + CHUNK]
            if idx.size < _rt.MIN_FAST:  # too short a tail to share anchors
                break
            sel = slice(start, start + idx.size) if in_order else idx  # views when already sorted
            lam_c, ok = _rt.continued_t(P[sel], dPw[sel], omega[sel], _rt.STRIDE)
            if ok.all():
                lam[:, idx] = lam_c
            else:
                lam[:, idx[ok]] = lam_c[:, ok]
            fallback[idx[ok]] = False
    if fallback.any():
        lam_r, far_r = _robust(P[fallback], d0)
        lam[:, fallback], far[:, fallback] = lam_r.T, far_r.T
    return lam, far, fallback


def _roots_real(track: Track, omega: np.ndarray, speed: float):
    """P, dP/dw (n, D+1), roots, residues, far flags (n, d) and the fallback rows (n,)."""
    P, N, dPw = coefficient_arrays(track, omega, speed)
    P, dPw = _strip_leading_zeros(P, dPw)
    d0 = static_degree(track)
    if np.iscomplexobj(omega) and np.any(omega.imag != 0):
        lam, far = _robust(P, d0)  # complex frequencies: no continuation grid
        lam, far = lam.T.copy(), far.T.copy()
        fallback = np.ones(P.shape[0], dtype=bool)
    else:
        lam, far, fallback = _fast(P, dPw, np.real(omega).astype(float), d0)
    # residues N / P' root-major: NumPy's loops then run over the frequencies
    Pt, Nt = np.ascontiguousarray(P.T), np.ascontiguousarray(N.T)
    with np.errstate(over="ignore", invalid="ignore"):
        res = _rt.horner_t(Nt, lam) / _rt.horner_t(_rt.derivative_t(Pt), lam)
    if far.any():
        res[far] = 0.0
    return P, dPw, lam.T, res.T, far.T, fallback


def track_roots(track: Track, omega, speed: float, *, continue_from_real: bool = True) -> Roots:
    """Roots, residues and half-plane sides of ``P`` for many frequencies at once.

    Parameters
    ----------
    track : Track
        The track.
    omega : array_like, shape (n,)
        Circular frequencies [rad/s]; real, or complex for poles of a coupled system.
    speed : float
        ``V`` [m/s] (any sign; ``V > 0`` is travel in ``+x``).
    continue_from_real : bool
        For complex ``omega``: carry each root's side from ``Re omega`` along
        the vertical path (docs/theory.md, :ref:`theory-continuation`). If False, sides are decided at
        ``omega`` itself.

    Returns
    -------
    Roots
        :class:`symbogie.numeric.characteristic.Roots`; near a critical speed the rows double
        precision cannot carry are recomputed in mpmath
        (:func:`symbogie.numeric.precision.refine_roots`, option ``auto_precision``).
    """
    omega = np.atleast_1d(np.asarray(omega))
    if np.iscomplexobj(omega) and np.any(omega.imag != 0) and continue_from_real:
        return _continued(track, omega, speed)
    P, dPw, lam, res, far, fallback = _roots_real(track, omega, speed)
    left, on_axis = _sides(lam, P, dPw)
    left = np.where(far, lam.real < 0, left)
    on_axis &= ~far
    roots = Roots(omega, speed, lam, res, left, on_axis, fallback)
    return refine_roots(track, omega, speed, roots, auto=True)  # near V_cr: mpmath for the rows double cannot carry


def _match(prev: np.ndarray, new: np.ndarray):
    """Permutation of ``new`` nearest to ``prev`` row by row; ok flags where unambiguous."""
    dist = np.abs(prev[:, :, None] - new[:, None, :])
    perm = np.argmin(dist, axis=2)
    ok = np.all(np.sort(perm, axis=1) == np.arange(prev.shape[1]), axis=1)
    return perm, ok


def _continued(track: Track, omega: np.ndarray, speed: float) -> Roots:
    """Roots at complex ``omega`` with sides carried up the vertical path from ``Re omega``.

    Fast path: each root is followed by predictor (``d lambda / d omega``) and
    Newton steps in four steps of ``Im omega``, certified at every step and
    required to stay nearer its own predecessor than half the distance to any
    other, so that no two roots can trade places (and sides). Rows that fail
    this take the robust path: eigenvalues at every step and nearest-neighbour
    matching, with the steps refined until the matching is unambiguous.
    """
    re_u, inv = np.unique(omega.real.astype(float), return_inverse=True)  # a grid column shares its real axis
    base = track_roots(track, re_u, speed)
    inv = inv.ravel()
    base_lam, base_left = base.lam[inv], base.left[inv]
    lam, left = base_lam.copy(), base_left.copy()
    fast_path = get_option("fast_path")
    ok, top = _track_vertically(track, omega, speed, lam) if fast_path else (np.zeros(len(omega), bool), None)
    bad = np.flatnonzero(~ok)
    if bad.size and fast_path:  # the same path in finer steps before the eigenvalue matching
        lam_b = base_lam[bad].copy()
        ok_b, _ = _track_vertically(track, omega[bad], speed, lam_b, RETRY_STEPS)
        lam[bad[ok_b]], ok[bad[ok_b]] = lam_b[ok_b], True
        bad = bad[~ok_b]
    if bad.size:
        lam[bad], left[bad] = _continued_robust(track, omega[bad], speed, base_lam[bad], base_left[bad])
    P, N, dPw = coefficient_arrays(track, omega, speed) if top is None else top
    P, _ = _strip_leading_zeros(P, dPw)
    res = _rt.horner(N, lam) / _rt.horner(_rt.derivative(P), lam)
    return Roots(omega, speed, lam, res, left, np.zeros_like(left), ~ok)


VERTICAL_STEPS = 4
#: Rows the four steps cannot follow safely are tried again in this many, before the robust path.
RETRY_STEPS = 16


def _nearest_other(z: np.ndarray) -> np.ndarray:
    """Distance from each root to the nearest other root of its row, (n, d)."""
    d = z.shape[1]
    D = np.abs(z[:, :, None] - z[:, None, :])
    D[:, np.arange(d), np.arange(d)] = np.inf
    return D.min(axis=2)


def _track_vertically(track: Track, omega: np.ndarray, speed: float, lam: np.ndarray, steps: int = VERTICAL_STEPS):
    """Follow ``lam`` (updated in place) from ``Re omega`` to ``omega`` in ``steps``; rows followed safely.

    Returns ``(ok, top)``: ``top`` is ``(P, N, dP/dw)`` at ``omega`` itself (the coefficients of all
    ``steps + 1`` levels come from one kernel call).
    """
    n = len(omega)
    ok = np.ones(n, bool)
    levels = [omega.real + 1j * omega.imag * (k / steps) for k in range(steps + 1)]
    levels[0] = omega.real.astype(complex)
    P_all, N_all, dPw_all = coefficient_arrays(track, np.concatenate(levels), speed)
    coef = [(P_all[k * n : (k + 1) * n], dPw_all[k * n : (k + 1) * n]) for k in range(steps + 1)]
    top = (P_all[-n:], N_all[-n:], dPw_all[-n:])
    P, dPw = _strip_leading_zeros(*coef[0])
    if P.shape[1] - 1 != lam.shape[1]:
        return np.zeros(n, bool), top
    ok &= ~(_far_ratio(P, static_degree(track)) > SPLIT_RATIO)
    cur = lam.copy()
    for k in range(1, steps + 1):
        w, w_prev = levels[k], levels[k - 1]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            slope = -_rt.horner(dPw, cur) / _rt.horner(_rt.derivative(P), cur)
        seed = cur + np.where(np.isfinite(slope), slope, 0.0) * (w - w_prev)[:, None]
        P, dPw = _strip_leading_zeros(*coef[k])
        z, cert = _rt.newton_certified(P, _rt.newton(P, seed, _rt.NEWTON_STEPS))
        same = np.all(np.abs(z - cur) < 0.5 * _nearest_other(cur), axis=1)
        ok &= cert & same
        cur = z
    lam[:] = cur
    return ok, top


def _continued_robust(track: Track, omega: np.ndarray, speed: float, lam: np.ndarray, left: np.ndarray):
    n_steps = 4
    while True:
        cur_lam, cur_left, ok_all = lam, left, np.ones(len(omega), bool)
        for k in range(1, n_steps + 1):
            w = omega.real + 1j * omega.imag * (k / n_steps)
            _, _, new, _, _, _ = _roots_real(track, w, speed)
            perm, ok = _match(cur_lam, new)
            ok_all &= ok
            inv = np.argsort(perm, axis=1)
            # new root new[:, q] inherits the side of cur_lam[:, p] with perm[p] == q
            cur_left = np.take_along_axis(cur_left, inv, axis=1)
            cur_lam = new
        if ok_all.all() or n_steps >= 256:
            break
        n_steps *= 4
    return cur_lam, cur_left


def green(roots: Roots, s) -> np.ndarray:
    """``G(s)`` [m/N] for every frequency of ``roots`` and every offset ``s`` [m].

    Residue form of docs/theory.md, :eq:`eq-residue`: ``G(s) = sum N(lambda_j)/P'(lambda_j)
    exp(lambda_j s)`` over the roots of the side that the sign of ``s`` selects
    (``Roots.left`` for ``s >= 0``, the others with a minus sign for ``s < 0``).
    ``exp(lambda_j s)`` is evaluated once per root used and per offset.

    Parameters
    ----------
    roots : Roots
        From :func:`track_roots`.
    s : array_like, shape (m,)
        Receiver minus source position [m] (positive: receiver ahead).

    Returns
    -------
    complex ndarray, shape (n, m)
    """
    s = np.atleast_1d(np.asarray(s, dtype=float))
    n = roots.lam.shape[0]
    out = np.empty((n, s.size), dtype=complex)
    ahead = s >= 0
    for mask_s, use, sign in ((ahead, roots.left, 1.0), (~ahead, ~roots.left, -1.0)):
        if not mask_s.any():
            continue
        lam, r = _side_terms(roots, use)  # (k, n)
        r = sign * r
        cols = np.flatnonzero(mask_s)
        sc = s[cols][None, :, None]
        for start in range(0, n, GREEN_CHUNK):
            sl = slice(start, start + GREEN_CHUNK)
            # exp(lambda_j s) once per root used on this side and per unique offset: (k, m, rows)
            e = np.exp(lam[:, None, sl] * sc)
            e *= r[:, None, sl]
            g = e.sum(axis=0).T
            if cols.size == s.size:
                out[sl] = g
            else:
                out[sl, cols] = g
    return out


#: Frequencies of ``green`` evaluated at once (bounds the (roots, offsets, rows) temporary).
GREEN_CHUNK = 8192


def _side_terms(roots: Roots, use: np.ndarray):
    """The roots of one side and their residues, root-major (k, n), k = the largest count.

    Rows with fewer roots on that side are padded with ``lambda = 0``, residue 0.
    """
    use = use & (roots.residue != 0)
    count = use.sum(axis=1)
    k = int(count.max()) if use.size else 0
    if use.size and count.min() == k:  # the same number of roots on this side in every row
        lam = roots.lam[use].reshape(-1, k)
        r = roots.residue[use].reshape(-1, k)
    else:
        order = np.argsort(~use, axis=1, kind="stable")[:, :k]
        used = np.take_along_axis(use, order, axis=1)
        lam = np.where(used, np.take_along_axis(roots.lam, order, axis=1), 0.0)
        r = np.where(used, np.take_along_axis(roots.residue, order, axis=1), 0.0)
    return np.ascontiguousarray(lam.T), np.ascontiguousarray(r.T)
