"""Near and beyond a critical speed: estimate what double precision loses in the residue sum, and recover it.

The residue form (docs/theory.md, :eq:`eq-residue`)

.. math::

    G(s) = \\pm \\sum_j r_j\\, e^{\\lambda_j s}, \\qquad r_j = \\frac{N(\\lambda_j)}{P'(\\lambda_j)},

loses digits when roots cluster (near a critical speed two root pairs nearly
coincide; their residues grow like ``1/delta`` and cancel) and when a
supercritical, lightly damped track has large residues of opposite sign.
In double precision (unit roundoff ``eps``) a root is found with an error
``delta lambda_j ~ eps kappa_j``, ``kappa_j = sum_k |a_k| |lambda_j|^k /
|P'(lambda_j)|`` (its condition number for the coefficients ``a_k`` of
``P``), whatever the root method; the residue then errs by
``|dr_j/dlambda| delta lambda_j`` with ``dr/dlambda = (N' - r P'')/P'``. The
estimate of the error of ``G`` on one side of the load, for offsets up to
``reach``,

.. math::

    E = \\sum_j \\left( \\left|\\frac{dr_j}{d\\lambda}\\right| \\delta\\lambda_j
        + |r_j|\\,\\mathrm{reach}\\;\\delta\\lambda_j \\right)
        + \\varepsilon \\sum_j |r_j| \\,(1 + |\\lambda_j|\\,\\mathrm{reach}),

(:func:`cancellation_error`) is compared with ``|G(0)|``. Rows where it
exceeds ``tol |G(0)|`` (``tol = 1e-8`` by default, with a safety factor) are
recomputed by :func:`refine_roots`: the coefficients of ``P`` and ``N`` are
evaluated *in mpmath* from the exact inputs (the moving-frame operator of
:func:`symbogie.numeric.wavenumber.moving_operator` with mpmath numbers, and
its determinant and rail cofactor by Laplace expansion: independent of the
generated kernels, and valid for every track variant; for a track of the
user's own equations, the generated kernel evaluated with mpmath numbers), the roots by
:func:`mpmath.polyroots` at the number of digits the estimate asks for, the
residues ``N/P'`` at that precision, and rounded back to double.

What this cannot recover: the last term of ``E``, the rounding of the large
residues themselves to double and the double-precision sum in
:func:`symbogie.numeric.green.green` (``eps sum |r_j|``). When that term
alone exceeds the tolerance, :func:`refine_roots` warns (``RuntimeWarning``)
with the attainable accuracy. For the damped tracks of the tests it stays far
below ``1e-8 |G(0)|``.

Undamped, at exactly a critical speed, the static (``w = 0``) response is
infinite (a double root on the imaginary axis): :func:`refine_roots` raises a
``ValueError`` naming the speed and ``V_cr``.
"""

from __future__ import annotations

import math
import threading
import time
import warnings
from dataclasses import replace

import numpy as np

from ..config import get_option
from ..model.track import Track
from . import roots as _rt
from .characteristic import Roots, coefficient_arrays
from .wavenumber import moving_operator, phase_speed_minima

__all__ = ["cancellation_error", "refine_roots", "polynomials_mp", "stats", "TOL", "SAFETY", "AT_CRITICAL_RTOL"]

#: Target accuracy of ``G`` relative to ``|G(0)|``.
TOL = 1e-8
#: The estimate must be below ``TOL / SAFETY`` for a row to keep its double-precision roots.
SAFETY = 10.0
#: Relative distance to a critical speed at which the undamped static response is refused.
AT_CRITICAL_RTOL = 1e-10

_EPS = np.finfo(float).eps

#: Running totals of :func:`refine_roots` in this process (see :func:`stats`).
_STATS = {"calls": 0, "frequencies": 0, "refined": 0, "seconds": 0.0}
#: Held while rows are recomputed in mpmath: ``mp.workdps`` sets the precision of the whole process,
#: so two threads refining at once (the pieces of a split scan) would change each other's digits.
_MPMATH_LOCK = threading.Lock()


def stats(reset: bool = False) -> dict:
    """What the high-precision path has cost in this process so far.

    Parameters
    ----------
    reset : bool, optional
        Set the totals back to zero after reading them. Default False.

    Returns
    -------
    dict
        ``calls`` of :func:`refine_roots`, ``frequencies`` screened,
        ``refined`` (recomputed in mpmath) and ``seconds`` spent recomputing them [s].
    """
    with _MPMATH_LOCK:
        out = dict(_STATS)
        if reset:
            _STATS.update(calls=0, frequencies=0, refined=0, seconds=0.0)
    return out


def _strip(P: np.ndarray, d: int) -> np.ndarray:
    """The last ``d + 1`` columns (descending coefficients of degree ``d``) of ``P``."""
    return P[:, P.shape[1] - d - 1 :]


def cancellation_error(track: Track, omega, speed: float, roots: Roots, reach: float = 10.0):
    """Estimated absolute error [m/N] of the double-precision residue sum ``G(s)``, and ``|G(0)|``.

    The estimate of the module docstring: root errors ``eps kappa_j``
    propagated into the residues and into ``exp(lambda_j s)`` for
    ``|s| <= reach``, plus the rounding of the sum ``eps sum |r_j| (1 +
    |lambda_j| reach)``; the worse of the two sides of the load.

    Parameters
    ----------
    track : Track
        The track the roots belong to.
    omega : array_like, shape (n,)
        Circular frequencies ``w`` [rad/s] of ``roots``.
    speed : float
        ``V`` [m/s].
    roots : Roots
        From :func:`symbogie.numeric.green.track_roots` at ``omega``, ``speed``.
    reach : float, optional
        Largest offset ``|s|`` [m] the estimate covers. Default 10.

    Returns
    -------
    error : ndarray, shape (n,)
        Estimated error of ``G(s)`` [m/N] from the roots and residues (recoverable by
        :func:`refine_roots`) plus the summation.
    summation : ndarray, shape (n,)
        The part that higher-precision roots cannot recover, ``eps sum |r_j|
        (1 + |lambda_j| reach)`` [m/N].
    g0 : ndarray, shape (n,)
        ``|G(0)|`` [m/N] from the same roots.
    """
    omega = np.atleast_1d(np.asarray(omega))
    P, N, _ = coefficient_arrays(track, omega, speed)
    lam, res = roots.lam, roots.residue
    d = lam.shape[1]
    P = _strip(P, d)
    used = np.isfinite(lam) & (res != 0) & np.isfinite(res)
    z = np.where(used, lam, 0.0)
    r = np.where(used, res, 0.0)
    dP = _rt.derivative(P)
    d2P = _rt.derivative(dP) if d >= 2 else np.zeros((P.shape[0], 1), complex)
    dN = _rt.derivative(N) if N.shape[1] > 1 else np.zeros((N.shape[0], 1), complex)
    with np.errstate(all="ignore"):
        rho = np.abs(z)
        size = _rt.horner_real(np.abs(P), rho)  # sum |a_k| |lambda|^k
        p1 = _rt.horner(dP, z)
        kappa = size / np.abs(p1)
        dlam = _EPS * kappa
        drdl = np.abs((_rt.horner(dN, z) - r * _rt.horner(d2P, z)) / p1)
        root_part = np.where(used, drdl * dlam + np.abs(r) * reach * dlam, 0.0)
        sum_part = np.where(used, _EPS * np.abs(r) * (1.0 + rho * reach), 0.0)
    left = roots.left
    total = root_part + sum_part
    err = np.maximum((total * left).sum(axis=1), (total * ~left).sum(axis=1))
    summation = np.maximum((sum_part * left).sum(axis=1), (sum_part * ~left).sum(axis=1))
    g0 = np.abs(np.where(left, r, 0.0).sum(axis=1))
    err = np.where(np.isfinite(err), err, np.inf)
    return err, summation, g0


#: Rows whose roots are all farther apart than this (relative to their own size) and whose residues
#: sum to no more than ``SCREEN_SUM`` times ``|G(0)|`` skip the full estimate (it stays far below the
#: tolerance there: the fast path's 1e-10 accuracy is checked over its whole test box).
SCREEN_SEP = 0.05
SCREEN_SUM = 1e4


def _screened_estimate(track: Track, omega, speed, roots: Roots, reach: float):
    """:func:`cancellation_error` on the rows a cheap screen (root separation, residue sum) flags; 0 elsewhere."""
    lam, res = roots.lam, roots.residue
    n, d = lam.shape
    # root-major and contiguous (the fast path's roots are (d, n) underneath): every loop runs over n
    L, R = np.ascontiguousarray(lam.T), np.ascontiguousarray(res.T)
    used = np.isfinite(L) & (R != 0) & np.isfinite(R)
    with np.errstate(all="ignore"):
        size2 = L.real**2 + L.imag**2
        nearest = np.full(L.shape, np.inf)  # squared distance to the nearest other root
        for i in range(d):
            for j in range(i + 1, d):
                diff = L[i] - L[j]
                d2 = diff.real**2 + diff.imag**2
                np.minimum(nearest[i], d2, out=nearest[i])
                np.minimum(nearest[j], d2, out=nearest[j])
        close = (np.where(used, nearest / size2, np.inf) < SCREEN_SEP**2).any(axis=0)
        r = np.where(used, np.abs(R), 0.0)
        g0 = np.abs(np.where(roots.left.T & used, R, 0.0).sum(axis=0))
        rsum = r.sum(axis=0)
        flagged = close | ~(rsum <= SCREEN_SUM * g0)
    err = np.zeros(n)
    summation = _EPS * (rsum + reach * (r * np.sqrt(np.where(used, size2, 0.0))).sum(axis=0))
    rows = np.flatnonzero(flagged)
    if rows.size:
        sub = replace(roots, omega=np.asarray(roots.omega)[rows], lam=lam[rows], residue=res[rows],
                      left=roots.left[rows], on_axis=roots.on_axis[rows],
                      fallback=None if roots.fallback is None else roots.fallback[rows])
        e, sm, g = cancellation_error(track, np.atleast_1d(np.asarray(omega))[rows], speed, sub, reach)
        err[rows], summation[rows], g0[rows] = e, sm, g
    unflagged = ~flagged
    err[unflagged] = summation[unflagged]
    return err, summation, g0


# ---------------------------------------------------------------- mpmath polynomials
def _pmul(a, b):
    if not a or not b:
        return []
    out = [0] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        if x == 0:
            continue
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def _padd(a, b, sign=1):
    n = max(len(a), len(b))
    return [(a[i] if i < len(a) else 0) + sign * (b[i] if i < len(b) else 0) for i in range(n)]


def _det(L, rows, cols, memo):
    """Determinant of the polynomial matrix ``L`` restricted to ``rows`` x ``cols`` (Laplace, first row)."""
    if not rows:
        return [1]
    key = (rows, cols)
    if key in memo:
        return memo[key]
    i, rest = rows[0], rows[1:]
    total = []
    for pos, j in enumerate(cols):
        entry = L[i][j]
        if not entry or all(c == 0 for c in entry):
            continue
        minor = _det(L, rest, cols[:pos] + cols[pos + 1 :], memo)
        total = _padd(total, _pmul(entry, minor), -1 if pos % 2 else 1)
    memo[key] = total
    return total


def polynomials_mp(track: Track, omega, speed):
    """``P = det L`` and the rail cofactor ``N`` as ascending mpmath coefficient lists, at the current precision.

    ``L(lambda; w, V)`` from :func:`symbogie.numeric.wavenumber.moving_operator`
    with mpmath numbers (every variant); ``det`` and the cofactor of the
    rail's ``(0, 0)`` entry by Laplace expansion, exactly as polynomials:
    ``G = N / P`` is the rail's entry of ``L^-1`` (docs/theory.md, :eq:`eq-N`, Cramer).
    Leading zero coefficients are removed.

    Parameters
    ----------
    track : Track
        The track.
    omega : number
        Circular frequency ``w`` [rad/s] (may be complex).
    speed : number
        ``V`` [m/s].

    Returns
    -------
    P, N : list of mpmath.mpc
        Ascending coefficients in ``lambda``.
    """
    import mpmath as mp

    L = moving_operator(track, mp.mpc(omega), mp.mpf(speed), one=mp.mpf(1))
    n = len(L)
    memo: dict = {}
    P = _det(L, tuple(range(n)), tuple(range(n)), memo)
    N = _det(L, tuple(range(1, n)), tuple(range(1, n)), memo) if n > 1 else [1]
    P = [mp.mpc(c) for c in P]
    N = [mp.mpc(c) for c in N]
    while len(P) > 1 and P[-1] == 0:
        P.pop()
    while len(N) > 1 and N[-1] == 0:
        N.pop()
    return P, N


def _polynomials_kernel(track, omega, speed):
    """``P``, ``N`` (ascending, mpmath) from the track's generated kernel evaluated with mpmath numbers.

    For tracks that :func:`polynomials_mp` cannot assemble (a
    :class:`symbogie.model.custom_track.CustomTrack` of the user's own equations):
    the kernels are plain arithmetic, so mpmath scalars pass through them and
    every coefficient is computed at mpmath's precision from the exact inputs.
    """
    import mpmath as mp

    from .kernels import kernel_for

    kernel = kernel_for(track)
    P, N, _ = kernel.coefficients(mp.mpc(omega), mp.mpf(speed), *[mp.mpf(v) for v in track.parameter_values()])
    P = [mp.mpc(c) for c in reversed(list(P))]
    N = [mp.mpc(c) for c in reversed(list(N))]
    while len(P) > 1 and P[-1] == 0:
        P.pop()
    while len(N) > 1 and N[-1] == 0:
        N.pop()
    return P, N


def _peval(c, z):
    acc = 0
    for a in reversed(c):
        acc = acc * z + a
    return acc


def _pder(c):
    return [k * c[k] for k in range(1, len(c))]


def _critical_near(track: Track, speed: float):
    """The critical speed of the undamped ``track`` that ``|speed|`` sits on (to ``AT_CRITICAL_RTOL``), or None."""
    for d in phase_speed_minima(track):
        if abs(abs(speed) - d["speed"]) <= AT_CRITICAL_RTOL * d["speed"]:
            return d["speed"]
    return None


def _match(new: np.ndarray, old: np.ndarray) -> np.ndarray:
    """Index into ``old`` for each of ``new`` (greedy on the smallest distances, one to one)."""
    dist = np.abs(new[:, None] - old[None, :])
    out = np.full(new.size, -1)
    taken = np.zeros(old.size, bool)
    for flat in np.argsort(dist, axis=None):
        i, j = divmod(int(flat), old.size)
        if out[i] < 0 and not taken[j]:
            out[i], taken[j] = j, True
    return out


def _row(track, w, V, old_lam, old_left, dps, complex_omega):
    """Roots, residues and sides of one row in mpmath at ``dps`` digits, rounded to double."""
    import mpmath as mp

    with mp.workdps(dps):
        P, N = polynomials_mp(track, w, V) if isinstance(track, Track) else _polynomials_kernel(track, w, V)
        if len(P) - 1 != old_lam.size:
            return None
        dP = _pder(P)
        steps = 100 + 20 * dps
        lam, err = mp.polyroots(list(reversed(P)), maxsteps=steps, extraprec=2 * mp.mp.prec, error=True)
        lam = list(lam)
        res = [_peval(N, z) / _peval(dP, z) for z in lam]
        scale = max(abs(z) for z in lam)
        axis_tol = mp.mpf(10) ** (-(dps // 2)) * scale
        lam_d = np.array([complex(z) for z in lam])
        res_d = np.array([complex(r) for r in res])
        idx = _match(lam_d, old_lam)
        left = np.empty(lam_d.size, bool)
        on_axis = np.zeros(lam_d.size, bool)
        for j, z in enumerate(lam):
            if complex_omega or abs(z.real) <= axis_tol:
                left[j] = old_left[idx[j]]  # the side the double-precision path decided (continuation, absorption)
                on_axis[j] = not complex_omega
            else:
                left[j] = z.real < 0
        return lam_d, res_d, left, on_axis, float(err)


def _refuse_at_critical(track, omega: np.ndarray, speed: float) -> None:
    """``ValueError`` for the static response of an undamped track at exactly a critical speed (it is infinite)."""
    if isinstance(track, Track) and track.undamped and np.any(omega == 0):
        v_cr = _critical_near(track, speed)
        if v_cr is not None:
            raise ValueError(
                f"speed: V = {speed!r} m/s is the critical speed V_cr = {v_cr!r} m/s of the undamped track: "
                "the static (omega = 0) response is infinite there (a double root on the imaginary axis); "
                "add damping or move off V_cr"
            )


def _refine_rows(track, omega, speed, roots, rows, err, g0, report, tol, safety, reach, max_dps):
    """The roots, residues and sides with ``rows`` recomputed in mpmath (the loop of :func:`refine_roots`)."""
    lam, res = roots.lam.copy(), roots.residue.copy()
    left, on_axis = roots.left.copy(), roots.on_axis.copy()
    complex_omega = np.iscomplexobj(omega) and np.any(omega.imag != 0)
    for k, i in enumerate(rows):
        ratio = safety * err[i] / (_EPS * tol * g0[i]) if g0[i] > 0 and np.isfinite(err[i]) else 10.0**60
        dps = int(min(max_dps, max(30, math.ceil(math.log10(max(ratio, 1.0))) + 12)))
        report["dps"][k] = dps
        w = omega[i]
        out = _row(track, w, speed, roots.lam[i], roots.left[i], dps, bool(complex_omega and w.imag != 0))
        if out is None:
            warnings.warn(
                f"refine_roots: degree of P differs from the double-precision roots at omega = {w!r} rad/s; "
                "row left as it was",
                RuntimeWarning,
                stacklevel=3,
            )
            continue
        lam[i], res[i], left[i], on_axis[i], _ = out
        g0_new = abs(res[i][left[i]].sum())
        floor = _EPS * np.sum(np.abs(res[i]) * (1.0 + np.abs(lam[i]) * reach))
        if floor > tol * g0_new:
            warnings.warn(
                f"refine_roots: at omega = {w!r} rad/s, V = {speed!r} m/s the residues are "
                f"{np.abs(res[i]).sum() / g0_new:.3g} |G(0)| in sum: the double-precision residue sum is "
                f"accurate to about {floor / g0_new:.2g} |G(0)| only",
                RuntimeWarning,
                stacklevel=3,
            )
    return lam, res, left, on_axis


def refine_roots(
    track: Track,
    omega,
    speed: float,
    roots: Roots,
    *,
    tol: float = TOL,
    safety: float = SAFETY,
    reach: float = 10.0,
    max_dps: int = 400,
    info: bool = False,
    auto: bool = False,
):
    """``roots`` with the rows that double precision cannot carry recomputed in mpmath.

    For each frequency, :func:`cancellation_error` estimates the error ``E``
    of the residue sum (docs/theory.md, :eq:`eq-residue`); where ``E > tol |G(0)| /
    safety`` the roots of ``P`` and the residues ``N/P'`` are recomputed with
    mpmath from the exact inputs (:func:`polynomials_mp`, :func:`mpmath.polyroots`)
    at ``dps = log10(safety E / (eps tol |G(0)|)) + 12`` digits (at least 30),
    the precision at which the same estimate falls below the tolerance.
    Sides: by the sign of ``Re lambda`` for roots off the imaginary axis at
    a real frequency; otherwise that of the matching double-precision root
    (limiting absorption, or continuation for complex frequencies).

    Parameters
    ----------
    track : Track
        The track.
    omega : array_like, shape (n,)
        Circular frequencies ``w`` [rad/s] of ``roots``.
    speed : float
        ``V`` [m/s].
    roots : Roots
        From :func:`symbogie.numeric.green.track_roots` (double precision).
    tol : float, optional
        Target accuracy relative to ``|G(0)|``. Default ``1e-8``.
    safety : float, optional
        Factor between the estimate and the tolerance. Default 10.
    reach : float, optional
        Largest offset ``|s|`` [m] the estimate covers. Default 10.
    max_dps : int, optional
        Most digits used. Default 400.
    info : bool, optional
        Also return a dict ``{"rows", "dps", "estimate", "summation", "g0", "seconds"}``:
        the rows recomputed, their digits, the estimates before, and the time
        spent recomputing [s].
    auto : bool, optional
        True for the automatic call from :func:`symbogie.numeric.green.track_roots`:
        then nothing is done while the option ``auto_precision`` is False
        (``symbogie.options(auto_precision=False)``, :mod:`symbogie.config`). Default False.

    Returns
    -------
    Roots or (Roots, dict)
        The same roots where double precision suffices, the mpmath ones
        (rounded to double) where it does not.

    Raises
    ------
    ValueError
        For an undamped track at exactly a critical speed with ``w = 0``
        (infinite static response), naming the speed and ``V_cr``.

    Warns
    -----
    RuntimeWarning
        If the rounding of the residues to double alone (``eps sum |r_j|``)
        exceeds ``tol |G(0)|`` on a row: the result is then accurate to that
        level only.
    """
    omega = np.atleast_1d(np.asarray(omega))
    if auto and not get_option("auto_precision"):
        return (roots, None) if info else roots
    _refuse_at_critical(track, omega, speed)
    err, summation, g0 = _screened_estimate(track, omega, speed, roots, reach)
    need = ~(err <= tol * g0 / safety)
    rows = np.flatnonzero(need)
    report = {"rows": rows, "dps": np.zeros(rows.size, int), "estimate": err, "summation": summation, "g0": g0,
              "seconds": 0.0}
    with _MPMATH_LOCK:
        _STATS["calls"] += 1
        _STATS["frequencies"] += int(omega.size)
    if rows.size == 0:
        return (roots, report) if info else roots
    with _MPMATH_LOCK:  # mpmath's working precision is one for the process: one thread at a time
        t0 = time.perf_counter()
        lam, res, left, on_axis = _refine_rows(track, omega, speed, roots, rows, err, g0, report, tol, safety,
                                               reach, max_dps)
        report["seconds"] = time.perf_counter() - t0
        _STATS["refined"] += int(rows.size)
        _STATS["seconds"] += report["seconds"]
    new = replace(roots, lam=lam, residue=res, left=left, on_axis=on_axis)
    return (new, report) if info else new
