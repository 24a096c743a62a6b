"""Polynomial roots for many frequencies: robust eigenvalues and a certified fast path.

Two ways to find all ``d`` roots of each row of a batch of polynomials
``P(lambda; w)`` (descending coefficients, shape ``(n, d+1)``):

* :func:`companion_roots` + :func:`polish` (the *robust* path): eigenvalues of
  a scaled companion matrix (one batched LAPACK call) and Newton polishing.
  It costs one ``d x d`` eigenvalue problem per frequency.

* :func:`continued_roots` (the *fast* path): eigenvalues only at every
  ``STRIDE``-th frequency of a sorted grid ("anchors"; the anchors themselves
  are continued from anchors of anchors, every ``COARSE_STRIDE``-th, so about
  1 in 256 frequencies needs eigenvalues). Every other frequency is seeded
  from its nearest anchor by the first-order continuation
  ``lambda(w) ~ lambda(w_a) - (dP/dw)/(dP/dlambda) (w - w_a)`` and refined by
  Newton steps. Each row is then *certified* (:func:`newton_certified`): some
  root lies within ``d |P(z)/P'(z)|`` of any ``z`` (since ``P'/P = sum 1/(z -
  zeta_k)``); if these ``d`` disks around the ``d`` iterates are pairwise
  disjoint, each holds exactly one root, so no root is missing or found twice
  (seeds that "swap" roots are harmless, seeds that converge onto the same root
  are caught), and each root is known to ``CERT_TOL`` relative (or to its
  rounding floor, at most ``LOOSE_TOL``). Clusters (two roots closer than
  ``CLUSTER_SEP``) are rejected. Rows that fail get a few Aberth-Ehrlich
  iterations (whose repulsion separates seeds stuck on one root) and a second
  certificate; rows that still fail go to the robust path.

:func:`certified` is the same test with the Weierstrass radii
``d |P(z_j) / (a_0 prod_{k != j} (z_j - z_k))|`` (Braess and Hadeler 1973;
Carstensen 1991), for checking a given set of roots. The fast path works
root-major, on ``(d, n)`` arrays, so that NumPy's loops run over frequencies.

NumPy only.
"""

from __future__ import annotations

from functools import cache

import numpy as np

__all__ = [
    "companion_roots",
    "polish",
    "certified",
    "newton_certified",
    "continued_roots",
    "continued_t",
    "horner",
    "horner_t",
    "horner_real",
    "derivative",
    "derivative_t",
]

#: Largest accepted inclusion radius of a root, relative to its modulus. Newton-polished
#: roots of well-conditioned rows reach ~1e-15; 1e-12 keeps every accepted root good to
#: ~1e-12 relative (the tests need 1e-10 of |G(0)| for G) and rejects clustered roots.
CERT_TOL = 1e-12

#: Roots whose conditioning puts the rounding floor above CERT_TOL are accepted at the floor,
#: but never above LOOSE_TOL relative.
LOOSE_TOL = 1e-10

#: Rows with two roots closer than this (relative) are clusters: robust path.
CLUSTER_SEP = 1e-3

#: Eigenvalues are computed at every STRIDE-th frequency of the sorted grid.
STRIDE = 32

#: Stride of the coarser levels: anchors are found by continuation from anchors
#: of anchors, so that eigenvalues are needed at about ``n / (STRIDE * COARSE_STRIDE**k)``
#: frequencies only (plus the rows a level cannot certify).
COARSE_STRIDE = 8

#: Fewer frequencies than this go straight to the robust path.
MIN_FAST = 48

#: Newton steps for every row from its seed, then Aberth iterations for the rows not yet
#: certified (Aberth's repulsion separates seeds that Newton sent to the same root).
NEWTON_STEPS = 3
EXTRA_ITERATIONS = 5


def _horner(coefficients, z: np.ndarray, dtype) -> np.ndarray:
    """The one Horner loop: ``coefficients`` iterates over the coefficient slices, leading first."""
    it = iter(coefficients)
    out = np.empty(z.shape, dtype=dtype)
    out[...] = next(it)
    for ck in it:
        out *= z
        out += ck
    return out


def horner(c: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Evaluate polynomials with descending coefficients ``c`` (n, d+1) at ``z`` (n, m).

    Parameters
    ----------
    c : complex ndarray, shape (n, D + 1)
        One polynomial per row, descending powers of ``lambda``.
    z : complex ndarray, shape (n, m)
        Points, ``m`` per row.

    Returns
    -------
    complex ndarray, shape (n, m)
        ``P_i(z_ij)``.
    """
    return _horner((c[:, k : k + 1] for k in range(c.shape[1])), z, complex)


def horner_real(c: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Horner for real coefficients ``c`` (n, D+1) at real points ``z`` (n, d): error bounds of the roots.

    Parameters
    ----------
    c : float ndarray, shape (n, D + 1)
        Coefficients, descending powers (e.g. ``|P|``).
    z : float ndarray, shape (n, d)
        Points (e.g. ``|lambda|``).

    Returns
    -------
    float ndarray, shape (n, d)
        ``sum_k c_k z^(D - k)``.
    """
    return _horner((c[:, k : k + 1] for k in range(c.shape[1])), z, float)


def derivative(c: np.ndarray) -> np.ndarray:
    """Coefficients of the derivative: ``c`` (n, D+1) -> (n, D), descending powers.

    Parameters
    ----------
    c : ndarray, shape (n, D + 1)
        Coefficients, descending powers of ``lambda``.

    Returns
    -------
    ndarray, shape (n, D)
        Those of ``dP/dlambda``.
    """
    d = c.shape[1] - 1
    return c[:, :-1] * np.arange(d, 0, -1)


def companion_roots(P: np.ndarray) -> np.ndarray:
    """All roots of each row of ``P`` by eigenvalues of a scaled companion matrix.

    The variable is scaled by ``beta = |a_d / a_0|^(1/d)`` so that the matrix is
    balanced; one batched :func:`numpy.linalg.eigvals` call.

    Parameters
    ----------
    P : complex ndarray, shape (n, d+1)
        Coefficients, descending powers, ``P[:, 0] != 0``.

    Returns
    -------
    complex ndarray, shape (n, d)
        The roots, in no particular order.
    """
    n, d1 = P.shape
    d = d1 - 1
    beta = np.abs(P[:, -1] / P[:, 0]) ** (1.0 / d)
    beta = np.where(np.isfinite(beta) & (beta > 0), beta, 1.0)
    powers = beta[:, None] ** np.arange(1, d + 1)
    a = P[:, 1:] / (P[:, :1] * powers)
    C = np.zeros((n, d, d), dtype=complex)
    C[:, 0, :] = -a
    idx = np.arange(d - 1)
    C[:, idx + 1, idx] = 1.0
    mu = np.linalg.eigvals(C)
    return mu * beta[:, None]


def polish(P: np.ndarray, lam: np.ndarray, steps: int = 2) -> np.ndarray:
    """Newton steps on the unscaled polynomial, each kept only where it lowers ``|P|``.

    Parameters
    ----------
    P : complex ndarray, shape (n, d+1)
        Coefficients, descending powers.
    lam : complex ndarray, shape (n, d)
        Approximate roots.
    steps : int
        Number of Newton steps.

    Returns
    -------
    complex ndarray, shape (n, d)
        The polished roots.
    """
    dP = derivative(P)
    val = horner(P, lam)
    for _ in range(steps):
        der = horner(dP, lam)
        with np.errstate(divide="ignore", invalid="ignore"):
            trial = lam - val / der
        tval = horner(P, trial)
        better = np.isfinite(trial) & (np.abs(tval) < np.abs(val))
        lam = np.where(better, trial, lam)
        val = np.where(better, tval, val)
    return lam


def _inverse_differences(z: np.ndarray) -> np.ndarray:
    """``1 / (z_j - z_k)`` (n, d, d) with zeros on the diagonal (inf where two seeds coincide)."""
    diff = z[:, :, None] - z[:, None, :]
    d = z.shape[1]
    idx = np.arange(d)
    diff[:, idx, idx] = np.inf
    with np.errstate(divide="ignore", invalid="ignore"):
        return 1.0 / diff


def aberth(P: np.ndarray, z: np.ndarray, iterations: int) -> np.ndarray:
    """Simultaneous Aberth-Ehrlich iterations for all roots of each row of ``P``.

    ``z <- z - N / (1 - N sum_{k != j} 1/(z_j - z_k))`` with ``N = P(z_j)/P'(z_j)``:
    cubically convergent for simple roots, and the repulsion term keeps two seeds
    from converging onto the same root.
    """
    dP = derivative(P)
    z = z.copy()
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(iterations):
            ratio = horner(P, z) / horner(dP, z)
            rep = _inverse_differences(z).sum(axis=2)
            step = ratio / (1.0 - ratio * rep)
            z -= np.where(np.isfinite(step), step, 0.0)
    return z


@cache
def _pairs(d: int):
    """Index arrays of the ``d(d-1)/2`` pairs ``i < j`` and, per root, the pairs it belongs to."""
    I, J = np.triu_indices(d, 1)
    member = np.array([[p for p in range(len(I)) if j in (I[p], J[p])] for j in range(d)])
    return I, J, member


def _weierstrass(P: np.ndarray, z: np.ndarray, pz: np.ndarray | None = None):
    """``|W_j| d`` (n, d), the divisor ``|a_0| prod_k |z_j - z_k| / d`` and the pair distances."""
    d = z.shape[1]
    I, J, member = _pairs(d)
    dist = np.abs(np.take(z, I, axis=1) - np.take(z, J, axis=1))  # (n, pairs)
    if pz is None:
        pz = horner(P, z)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        denom = np.abs(P[:, :1]) * np.prod(np.take(dist, member, axis=1), axis=2) / d
        r = np.abs(pz) / denom
    return np.where(np.isfinite(r), r, np.inf), denom, dist


def inclusion_radii(P: np.ndarray, z: np.ndarray) -> np.ndarray:
    """``d |W_j|``: radii of disks around ``z`` (n, d) that together hold all roots of ``P``.

    ``W_j = P(z_j) / (a_0 prod_{k != j}(z_j - z_k))`` (Weierstrass correction).
    A component of ``m`` overlapping disks holds exactly ``m`` roots.
    """
    return _weierstrass(P, z)[0]


def rounding_floor(P: np.ndarray, z: np.ndarray, denom: np.ndarray) -> np.ndarray:
    """The inclusion radius that rounding alone gives: ``|P(z)|`` is not computable below
    ``~ 2 d eps sum |a_k| |z|^k`` (Horner's error bound)."""
    d = z.shape[1]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return (4 * d * np.finfo(float).eps) * horner_real(np.abs(P), np.abs(z)) / denom


def certified(P: np.ndarray, z: np.ndarray, tol: float = CERT_TOL) -> np.ndarray:
    """Rows where ``z`` holds every root of ``P`` once, each to working accuracy (module doc).

    Uses the Weierstrass radii (:func:`inclusion_radii`); the fast path itself
    uses the cheaper Newton radii (:func:`newton_certified`). Accepted: the
    disks are pairwise disjoint, no two roots are closer than ``CLUSTER_SEP``
    relative, and every radius is below ``tol |z_j|`` or, for roots whose
    conditioning does not allow that in double precision, below twice the
    rounding floor and ``LOOSE_TOL |z_j|``.

    Parameters
    ----------
    P : complex ndarray, shape (n, d+1)
        Coefficients, descending powers.
    z : complex ndarray, shape (n, d)
        Candidate roots.
    tol : float
        Largest accepted radius relative to ``|z_j|``.

    Returns
    -------
    bool ndarray, shape (n,)
    """
    r, denom, dist = _weierstrass(P, z)
    return _accept(P, z, r, denom, dist, tol)


def _accept(P, z, r, denom, dist, tol, widen=None):
    d = z.shape[1]
    I, J, _ = _pairs(d)
    az = np.abs(z)
    bound = r if widen is None else r + widen
    good = bound <= tol * az
    if not good.all():
        rows = np.flatnonzero(~good.all(axis=1))
        fl = rounding_floor(P[rows], z[rows], denom[rows])
        good[rows] |= (r[rows] <= 2 * fl) & (bound[rows] <= LOOSE_TOL * az[rows])
    disjoint = np.all(dist > np.take(r, I, axis=1) + np.take(r, J, axis=1), axis=1)
    separated = np.all(dist > CLUSTER_SEP * np.maximum(np.take(az, I, axis=1), np.take(az, J, axis=1)), axis=1)
    return np.all(good, axis=1) & disjoint & separated & np.all(np.isfinite(z), axis=1)


def horner_t(c: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Horner in root-major layout: coefficients ``c`` (D+1, n), points ``z`` (d, n).

    The fast path keeps roots as (d, n) arrays: every NumPy loop then runs
    over the n frequencies instead of the handful of roots.

    Parameters
    ----------
    c : complex ndarray, shape (D + 1, n)
        Coefficients, descending powers, one column per frequency.
    z : complex ndarray, shape (d, n)
        Points (roots), one column per frequency.

    Returns
    -------
    complex ndarray, shape (d, n)
        The polynomials at the points.
    """
    return _horner(c, z, complex)


def derivative_t(c: np.ndarray) -> np.ndarray:
    """Coefficients of the derivative in root-major layout: ``c`` (D+1, n) -> (D, n), descending.

    Parameters
    ----------
    c : ndarray, shape (D + 1, n)
        Coefficients, descending powers of ``lambda``.

    Returns
    -------
    ndarray, shape (D, n)
        Those of ``dP/dlambda``.
    """
    D = c.shape[0] - 1
    return c[:-1] * np.arange(D, 0, -1)[:, None]


def _nearest_t(z: np.ndarray) -> np.ndarray:
    """Distance from each root to the nearest other root of its frequency, (d, n)."""
    d = z.shape[0]
    out = np.full(z.shape, np.inf)
    for i in range(d):
        for j in range(i + 1, d):
            dij = np.abs(z[i] - z[j])
            np.minimum(out[i], dij, out=out[i])
            np.minimum(out[j], dij, out=out[j])
    return out


def _newton_certified_t(P: np.ndarray, dP: np.ndarray, z: np.ndarray):
    """Root-major core of :func:`newton_certified`: P, dP (D+1, n), (D, n); z (d, n)."""
    d = z.shape[0]
    pz = horner_t(P, z)
    dpz = horner_t(dP, z)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        step = pz / dpz
    a = np.abs(step)  # nan or inf where P' vanished: those rows fail below
    az = np.abs(z)
    near = _nearest_t(z)
    # disks of radius d|step| each hold a root; radius < half the distance to the nearest
    # other centre makes them pairwise disjoint; clusters closer than CLUSTER_SEP go robust
    apart = (d * a < 0.5 * near) & (near > CLUSTER_SEP * az)
    good = (d + 1) * a <= CERT_TOL * az
    if not good.all():
        cols = np.flatnonzero(~good.all(axis=0) & apart.all(axis=0))
        if cols.size:
            zc = z[:, cols]
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                bound_p = _horner_real_t(np.abs(P[:, cols]), np.abs(zc))  # Horner's error bound / eps
                floor = (4 * d * np.finfo(float).eps) * d * bound_p / np.abs(dpz[:, cols])
            ac = a[:, cols]
            good[:, cols] |= (d * ac <= 2 * floor) & ((d + 1) * ac <= LOOSE_TOL * az[:, cols])
    ok = np.all(good & apart, axis=0)
    return z - step, ok


def _horner_real_t(c: np.ndarray, z: np.ndarray) -> np.ndarray:
    out = np.empty(z.shape)
    out[...] = c[0]
    for k in range(1, c.shape[0]):
        out *= z
        out += c[k]
    return out


def newton_certified(P: np.ndarray, z: np.ndarray, dP: np.ndarray | None = None):
    """One Newton step from ``z`` and the certificate of the stepped roots.

    Since ``P'/P (z) = sum_k 1/(z - zeta_k)``, some root ``zeta_k`` lies within
    ``d |P(z)/P'(z)|`` of ``z``: the disks ``|zeta - z_j| <= d |step_j|`` each hold a
    root. If every radius is below half the distance from ``z_j`` to the nearest
    other ``z_k`` the disks are pairwise disjoint, each holds exactly one root,
    and ``z`` has found all ``d`` roots once. The stepped value ``z - step`` is
    then within ``(d + 1) |step|`` of its root; that bound is what is tested
    against ``CERT_TOL |z|`` (or, for roots whose conditioning does not allow
    it, twice the rounding floor and ``LOOSE_TOL |z|``). Rows with two roots
    closer than ``CLUSTER_SEP`` (relative) are rejected as clusters.

    Parameters
    ----------
    P : complex ndarray, shape (n, d+1)
        Coefficients, descending powers.
    z : complex ndarray, shape (n, d)
        Current approximations of all ``d`` roots of each row.
    dP : complex ndarray, shape (n, d), optional
        Coefficients of ``P'`` if already known.

    Returns
    -------
    z_new : complex ndarray, shape (n, d)
        ``z`` after the step.
    ok : bool ndarray, shape (n,)
        Rows certified.
    """
    dPt = derivative_t(P.T) if dP is None else dP.T
    znew, ok = _newton_certified_t(np.ascontiguousarray(P.T), np.ascontiguousarray(dPt), np.ascontiguousarray(z.T))
    return znew.T.copy(), ok


def _newton_t(P: np.ndarray, dP: np.ndarray, z: np.ndarray, steps: int) -> np.ndarray:
    z = z.copy()
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(steps):
            z -= horner_t(P, z) / horner_t(dP, z)
    return z


def newton(P: np.ndarray, z: np.ndarray, steps: int) -> np.ndarray:
    """Plain Newton steps on every root of each row (no safeguard: the certificate judges)."""
    Pt = np.ascontiguousarray(P.T)
    return _newton_t(Pt, derivative_t(Pt), np.ascontiguousarray(z.T), steps).T.copy()


def _seeds(P, dPw, omega, anchor_index, anchor_lam):
    """Seeds (n, d) for every row: first-order continuation from the nearest anchor (in index).

    ``P``, ``dPw`` (n, D+1); ``anchor_lam`` (n_anchors, d). Returned as a
    transposed view of a root-major (d, n) array.
    """
    n = P.shape[0]
    A = anchor_index
    lam_a = np.ascontiguousarray(anchor_lam.T)  # (d, na)
    Pa, Wa = np.ascontiguousarray(P[A].T), np.ascontiguousarray(dPw[A].T)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        slope = -horner_t(Wa, lam_a) / horner_t(derivative_t(Pa), lam_a)
    slope[~np.isfinite(slope)] = 0.0
    if len(A) > 1:
        pos = np.arange(n)
        k = np.clip(np.searchsorted(A, pos), 1, len(A) - 1)
        k -= (pos - A[k - 1]) <= (A[k] - pos)
    else:
        k = np.zeros(n, int)
    seed = np.take(slope, k, axis=1)
    seed *= omega - omega[A][k]
    seed += np.take(lam_a, k, axis=1)
    return seed.T


def continued_roots(P: np.ndarray, dPw: np.ndarray, omega: np.ndarray, stride: int = STRIDE, seeds=None):
    """Fast roots of every row of ``P`` for a sorted real frequency grid, with a certificate.

    Parameters
    ----------
    P, dPw : complex ndarray, shape (n, d+1)
        Coefficients of ``P`` and ``dP/domega`` (descending in ``lambda``).
    omega : float ndarray, shape (n,)
        Circular frequencies [rad/s], ascending.
    stride : int
        Eigenvalues at every ``stride``-th row (and the last); the anchors
        themselves come from coarser anchors (``COARSE_STRIDE``) when there are
        at least ``MIN_FAST`` of them.
    seeds : complex ndarray, shape (n, d), optional
        Starting values instead of the continuation from anchors (for tests).

    Returns
    -------
    lam : complex ndarray, shape (n, d)
    ok : bool ndarray, shape (n,)
        Rows that passed :func:`newton_certified`; the others must be recomputed robustly.
    """
    lam_t, ok = continued_t(P, dPw, omega, stride, seeds)
    return lam_t.T, ok


def continued_t(P, dPw, omega, stride, seeds=None):
    """:func:`continued_roots` returning the roots root-major, (d, n).

    Parameters
    ----------
    P, dPw : complex ndarray, shape (n, D + 1)
        Coefficients of ``P`` and ``dP/domega``, descending, on a sorted real grid.
    omega : float ndarray, shape (n,)
        The grid [rad/s].
    stride : int
        Frequencies between eigenvalue anchors.
    seeds : optional
        Starting roots at the anchors (else companion eigenvalues).

    Returns
    -------
    lam : complex ndarray, shape (d, n)
        Roots [1/m].
    ok : bool ndarray, shape (n,)
        Rows the inclusion certificate vouches for.
    """
    n = P.shape[0]
    if seeds is None:
        A = np.unique(np.r_[np.arange(0, n, stride), n - 1])
        if A.size >= MIN_FAST:  # the anchors themselves by continuation from coarser anchors
            anchor_lam, a_ok = continued_roots(P[A], dPw[A], omega[A], stride=COARSE_STRIDE)
            anchor_lam = anchor_lam.copy()
            if not a_ok.all():
                bad = A[~a_ok]
                anchor_lam[~a_ok] = polish(P[bad], companion_roots(P[bad]))
        else:
            anchor_lam = polish(P[A], companion_roots(P[A]))
        seeds = _seeds(P, dPw, omega, A, anchor_lam)
    else:
        A = np.zeros(0, int)
    Pt = np.ascontiguousarray(P.T)
    dPt = derivative_t(Pt)
    z = _newton_t(Pt, dPt, np.ascontiguousarray(seeds.T), NEWTON_STEPS - 1)
    if A.size:
        z[:, A] = anchor_lam.T
    z, ok = _newton_certified_t(Pt, dPt, z)
    if not ok.all():
        bad = np.flatnonzero(~ok)
        rescued = aberth(P[bad], z[:, bad].T, EXTRA_ITERATIONS)
        z_bad, ok_bad = _newton_certified_t(Pt[:, bad], dPt[:, bad], np.ascontiguousarray(rescued.T))
        z[:, bad] = z_bad
        ok[bad] = ok_bad
    return z, ok
