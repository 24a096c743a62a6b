"""A harmonic load moving over a rail on discrete supports: the harmonic transfer integrals (NumPy only).

A force ``F exp(i W t)`` at ``x' = x0 + V t`` makes a receiver riding at offset ``s`` from it move
``F exp(i W t) sum_n a_n(s) exp(i n w_d t)``, ``w_d = 2 pi V / d`` (docs/periodic.md, :eq:`eq-moving-an`):

    a_n(s) = delta_n0 g_mov(s) - exp(i 2 pi n x0 / d) / (2 pi d) int K_s ghat(beta) ghat(beta - 2 pi n/d)
             exp(-i (beta - 2 pi n/d) s) / (1 + K_s S(beta)) d beta,        omega = W + V beta .

A force harmonic ``m`` (frequency ``W + m w_d``) shifts ``beta`` by ``2 pi m / d``, and ``S`` is periodic
in ``beta`` at fixed ``omega``, so every entry of the harmonic-balance matrix at output frequency
``W`` is an integral over ONE ``beta`` line with one denominator (docs/periodic.md, :eq:`eq-harmonic-matrix`):

    T_km(s) = delta_km D_k(s) - (1 - delta_km) exp(i 2 pi (k - m) x0 / d) Gamma_km(s),
    Gamma_km(s) = (1 / (2 pi d)) int K_s psi ghat_m ghat_k exp(-i beta_k s) d beta,
    D_k(s) = (1 / 2 pi) int ghat_k (1 + K_s S'_k) psi exp(-i beta_k s) d beta,

with ``beta_k = beta - 2 pi k / d``, ``ghat_k = ghat(beta_k, omega)``, ``psi = 1 / (1 + K_s S)`` and
``S'_k = S - ghat_k / d`` (the free rail's own term and its support correction combined: finite where
``ghat_k`` has a pole). The integrals run over ``|beta| <= B`` by adaptive Gauss-Kronrod
quadrature (:mod:`symbogie.numeric.quadrature`), by default (``method='poles'``) with the Floquet zeros
near the axis subtracted and added back in closed form (:mod:`symbogie.numeric.moving_poles`,
docs/periodic.md, :eq:`eq-pole-subtraction`); beyond, the free term ``ghat_k`` is integrated in
closed form (partial fractions on the line ``omega = W + V beta``, logarithms for ``s = 0`` and
exponential integrals otherwise) and the support correction, which decays like ``K_s ghat^2``, is
estimated and kept below the tolerance by the choice of ``B``.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.track import Track
from . import lattice, moving_poles
from .quadrature import integrate_rows

__all__ = ["FLAG", "node_values", "lattice_sum_without", "free_tail", "expint_e1", "truncation",
           "initial_panels", "moving_harmonics", "transfer_harmonics"]

TWO_PI = 2.0 * math.pi
#: Above this ``|K_s ghat_k / d|`` (digits lost by ``S - ghat_k/d``), ``S'_k`` is summed without the term.
FLAG = 1e3
EULER_GAMMA = 0.57721566490153286061
#: Candidate truncations, in zones ``2 pi / d`` beyond the outermost shifted centre.
_B_ZONES = (1.5, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512)


# ------------------------------------------------------------------ node values
def _cot(z):
    """cot z without overflow for large |Im z|."""
    up = z.imag >= 0
    e = np.exp(np.where(up, 2j * z, -2j * z))
    return np.where(up, 1j * (e + 1.0) / (e - 1.0), 1j * (1.0 + e) / (1.0 - e))


def _phi(v):
    """cot v - 1/v, regular at v = 0 (its series for |v| < 0.1)."""
    small = np.abs(v) < 0.1
    vs = np.where(small, v, 0.0)
    v2 = vs * vs
    series = -vs * (1 / 3 + v2 * (1 / 45 + v2 * (2 / 945 + v2 * (1 / 4725 + v2 * 2 / 93555))))
    vb = np.where(small, 1.0, v)
    return np.where(small, series, _cot(vb) - 1.0 / vb)


def lattice_sum_without(poles: lattice.RailPoles, beta, spacing: float, k: int) -> np.ndarray:
    """``S(beta) - ghat(beta - 2 pi k/d) / d`` without cancellation when that term is near its pole.

    Per pair, ``(A_p / (4 kappa_p)) [phi(u_- - k pi) - phi(u_+ - k pi)]`` with ``u_-+ = (beta -+ kappa_p) d/2``
    and ``phi(v) = cot v - 1/v`` (the cotangent sum of docs/periodic.md, :eq:`eq-lattice-sum` without its ``k``-th
    term).

    Parameters
    ----------
    poles : RailPoles
        At ``n`` frequencies.
    beta : ndarray, shape (n,)
        Wavenumbers [1/m].
    spacing : float
        ``d`` [m].
    k : int
        The lattice term left out, ``ghat(beta - 2 pi k / d)``.

    Returns
    -------
    complex ndarray, shape (n,)
    """
    kap = poles.kappa
    um = (beta[None] - kap) * spacing / 2 - k * math.pi
    up = (beta[None] + kap) * spacing / 2 - k * math.pi
    return (poles.A / (4.0 * kap) * (_phi(um) - _phi(up))).sum(axis=0)


def node_values(track: Track, omega, beta, shifts) -> tuple:
    """The integrands' factors at points ``(beta, omega)`` of the moving-load line (docs/periodic.md,
    :eq:`eq-harmonic-matrix`).

    Parameters
    ----------
    track : Track
        On discrete supports.
    omega : ndarray, shape (n,)
        ``w = W + V beta`` [rad/s], real, nonzero.
    beta : ndarray, shape (n,)
        ``beta`` [1/m].
    shifts : ndarray of int, shape (J,)
        The harmonics ``k``.

    Returns
    -------
    K : complex ndarray, shape (n,)
        ``K_s(w)`` [N/m].
    g : complex ndarray, shape (n, J)
        ``ghat_k = ghat(beta - 2 pi k/d, w)``.
    pg : complex ndarray, shape (n, J)
        ``psi ghat_k = 1 / (h_k (1 + K_s S'_k) + K_s/d)``, ``h_k = 1/ghat_k`` (finite at ``ghat_k``'s poles).
    E : complex ndarray, shape (n, J)
        ``ghat_k (1 + K_s S'_k) psi``.
    """
    d = float(track.spacing)
    poles = lattice.rail_poles(track, omega, outgoing=False)
    K = lattice.support_stiffness(track, omega)
    S = lattice.lattice_sum(poles, beta, d)
    s2 = (beta[:, None] - TWO_PI * shifts[None, :] / d) ** 2
    Nv = _horner(poles.N, s2)
    Dv = _horner(poles.D, s2)
    g = Nv / Dv
    Sp = S[:, None] - g / d
    bad = np.abs(K[:, None] * g) > FLAG * d
    for j in np.flatnonzero(bad.any(axis=0)):
        idx = np.flatnonzero(bad[:, j])
        Sp[idx, j] = lattice_sum_without(poles.select(idx), beta[idx], d, int(shifts[j]))
    X = 1.0 + K[:, None] * Sp
    pg = Nv / (Dv * X + (K / d)[:, None] * Nv)
    return K, g, pg, X * pg


def _horner(coeffs, s2):
    """Polynomials (deg + 1, n) at points s2 (n, J)."""
    out = np.broadcast_to(coeffs[0][:, None], s2.shape).astype(complex)
    for c in coeffs[1:]:
        out = out * s2 + c[:, None]
    return out


# ------------------------------------------------------------------ the free rail on the moving line
def _line_poles(track: Track, W, V, side: float):
    """ghat(beta, W + V beta) with EI (1 + i eta side) in partial fractions of beta.

    Returns ``(r, c, a2, a1)``: simple poles ``r`` and residues ``c`` (deg D, n), and, for rows with
    ``W = 0`` (where ``D(beta^2, V beta)`` has the factor ``beta^2``: the free rail's rigid motion), the
    coefficients of ``a2 / beta^2 + a1 / beta`` (0 elsewhere; the two places of ``r`` left are dummies
    with ``c = 0``).
    """
    r = track.rail
    args = list(lattice.rail_arguments(track, np.ones(1)))
    args[1] = r.bending_stiffness * (1.0 + 1j * r.loss_factor * side)
    W = np.atleast_1d(np.asarray(W, dtype=float))
    Nb, Db = lattice.rail_kernel(r.code).moving(W, V, *args[1:])
    deg = Db.shape[0] - 1
    roots = np.zeros((deg, W.size), dtype=complex)
    res = np.zeros((deg, W.size), dtype=complex)
    a2 = np.zeros(W.size, dtype=complex)
    a1 = np.zeros(W.size, dtype=complex)
    zero = W == 0.0
    nz = ~zero
    if nz.any():
        rr = lattice.poly_roots(Db[:, nz])
        dD = np.stack([(deg - i) * Db[i, nz] for i in range(deg)])
        roots[:, nz], res[:, nz] = rr, _at(Nb[:, nz], rr) / _at(dD, rr)
    if zero.any():  # D = beta^2 D2: the rigid motion of the free rail under a constant moving force
        D2, N = Db[:-2, zero], Nb[:, zero]
        rr = lattice.poly_roots(D2)
        dD2 = np.stack([(deg - 2 - i) * D2[i] for i in range(deg - 2)])
        roots[: deg - 2, zero], res[: deg - 2, zero] = rr, _at(N, rr) / (rr**2 * _at(dD2, rr))
        n0, n1 = N[-1], (N[-2] if N.shape[0] > 1 else 0.0 * N[-1])
        d0, d1 = D2[-1], D2[-2]
        a2[zero], a1[zero] = n0 / d0, (n1 * d0 - n0 * d1) / d0**2
    return roots, res, a2, a1


def _at(coeffs, x):
    """Polynomials (deg + 1, n) at points x (m, n)."""
    out = np.broadcast_to(coeffs[0][None], x.shape).astype(complex)
    for c in coeffs[1:]:
        out = out * x + c[None]
    return out


def expint_e1(z) -> np.ndarray:
    """The exponential integral ``E1(z) = int_z^inf exp(-u)/u du`` (principal branch) for complex ``z``.

    The power series for ``|z| < 1.5``, else the continued fraction (modified Lentz, to full precision).

    Parameters
    ----------
    z : array_like of complex
        Arguments, not 0 and not on the negative real axis.

    Returns
    -------
    complex ndarray
    """
    z = np.asarray(z, dtype=complex)
    small = np.abs(z) < 1.5
    zs = np.where(small, z, 1.0)
    term = np.ones_like(zs)
    acc = np.zeros_like(zs)
    for k in range(1, 40):
        term = term * (-zs) / k
        acc = acc + term / k
    series = -EULER_GAMMA - np.log(zs) - acc
    zb = np.where(small, 20j, z)  # a placeholder where the series is used: the fraction converges fast there
    b = zb + 1.0
    c = np.full_like(zb, 1e300)
    dd = 1.0 / b
    h = dd
    for i in range(1, 200):  # modified Lentz; converges in a few terms for large |z|
        an = -float(i * i)
        b = b + 2.0
        dd = 1.0 / (an * dd + b)
        c = b + an / c
        step = c * dd
        h = h * step
        if np.all(np.abs(step - 1.0) < 1e-15):
            break
    return np.where(small, series, h * np.exp(-zb))


def _ray(line, a, s, right: bool, slope: bool):
    """Over the ray [a, inf) (right) or (-inf, a]: int exp(-i beta s) (-i beta)^slope ghat d beta, summed over poles.

    ``line`` is :func:`_line_poles`'s output. For ``s = 0`` the logarithms' far ends, ``c log L``, cancel
    between the two rays pole by pole; with the slope factor, ``-i beta c / (beta - r) = -i c - i c r /
    (beta - r)`` and the constants ``-i c`` sum to 0 (``deg N <= deg D - 2``).
    """
    r, c, a2, a1 = line
    if slope:
        c, a2, a1 = -1j * c * r, 0.0 * a2, -1j * a2
    a2d = a[None]
    sg = 1.0 if right else -1.0
    if np.all(s == 0.0):
        simple = (-c * np.log(a2d - r)).sum(axis=0) if right else (c * np.log(r - a2d)).sum(axis=0)
        with np.errstate(divide="ignore", invalid="ignore"):
            rigid = sg * a2 / a - sg * a1 * np.log(sg * a + 0j)
        return simple + np.where((a2 == 0) & (a1 == 0), 0.0, rigid)
    if right:
        simple = (c * np.exp(-1j * r * s) * expint_e1(1j * s * (a2d - r))).sum(axis=0)
    else:
        simple = (-c * np.exp(-1j * r * s) * expint_e1(-1j * s * (r - a2d))).sum(axis=0)
    if np.all(a2 == 0) and np.all(a1 == 0):
        return simple
    ua, ss = np.abs(a), s[0]
    e1 = expint_e1(1j * sg * ss * ua)  # int_{|a|}^inf exp(-i sg s u) / u du
    two = np.exp(-1j * sg * ss * ua) / ua - 1j * sg * ss * e1  # the same with 1/u^2
    return simple + np.where(a2 == 0, 0.0, a2 * two) + np.where(a1 == 0, 0.0, sg * a1 * e1)


def free_tail(track: Track, W, V: float, lo, hi, s=0.0, slope: bool = False) -> np.ndarray:
    """``int_{beta <= lo or beta >= hi} ghat(beta, W + V beta) exp(-i beta s) (-i beta)^slope d beta`` in closed form.

    Partial fractions of the free rail on the line ``omega = W + V beta`` (the kernel's ``moving``
    polynomials), with ``EI (1 + i eta sign(omega))`` on each side of ``beta = -W/V``; per pole a
    logarithm (``s = 0``) or an exponential integral. Every pole must have ``lo < Re r < hi``; the
    two rays are taken together (their far ends' divergent constants cancel).

    Parameters
    ----------
    track : Track
        On discrete supports.
    W : ndarray, shape (n,)
        Load frequencies [rad/s].
    V : float
        Speed [m/s], > 0.
    lo, hi : ndarray, shape (n,)
        The inner ends of the two rays [1/m].
    s : float or ndarray, optional
        Receiver offset [m] ahead of the load. Default 0.
    slope : bool, optional
        With the factor ``-i beta``: the ``s``-derivative (the rail's slope). Default False.

    Returns
    -------
    complex ndarray, shape (n,)
    """
    W, lo, hi = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (W, lo, hi))
    s = np.broadcast_to(np.asarray(s, dtype=float), W.shape)[None]
    return _tails((_line_poles(track, W, V, 1.0), _line_poles(track, W, V, -1.0)), W, V, lo, hi, s, slope)


def _tails(lines, W, V, lo, hi, s, slope):
    """:func:`free_tail` for given line poles (``plus``, ``minus``), offsets ``s`` (1, n)."""
    plus, minus = lines
    bb = -W / V
    mid_r, mid_l = np.maximum(bb, hi), np.minimum(bb, lo)
    right = _ray(plus, mid_r, s, True, slope)  # beyond -W/V (if it lies on the ray) omega > 0
    inner = bb > hi  # the segment [hi, -W/V] has omega < 0
    if inner.any():
        seg = _ray(minus, hi, s, True, slope) - _ray(minus, mid_r, s, True, slope)
        right = right + np.where(inner, seg, 0.0)
    left = _ray(minus, mid_l, s, False, slope)
    inner = bb < lo
    if inner.any():
        seg = _ray(plus, lo, s, False, slope) - _ray(plus, mid_l, s, False, slope)
        left = left + np.where(inner, seg, 0.0)
    return right + left


# ------------------------------------------------------------------ the amplitudes a_n
#: The initial panels' width in zones ``2 pi / d`` with the poles subtracted (the remainder is smooth).
POLE_ZONES = 2.0
#: With the poles subtracted, the transfer integrals' panels turn ``exp(-i beta s_max)`` by at most this [rad].
OSCILLATION = 8.0
#: Rows (frequencies) integrated together: bounds the arrays of one adaptive quadrature.
ROW_CHUNK = 64


def _scale(track: Track, W, x0: float) -> np.ndarray:
    """|G(x0, x0)| at rest [m/N] at |W| (1 Hz at least): the size of a_0, for relative tolerances."""
    w = np.maximum(np.abs(W), TWO_PI)
    return np.abs(lattice.stationary_receptance(track, w, np.array([x0]), x0)[:, 0])


def moving_harmonics(track: Track, W, V: float, x0: float, H: int, rtol: float, beta_max=None,
                     method: str = "poles") -> tuple:
    """``a_n``, ``n = -H..H``, of a unit force ``exp(i W t)`` at ``x' = x0 + V t`` (docs/periodic.md,
    :eq:`eq-moving-an`), ``V > 0``.

    Parameters
    ----------
    track : Track
        On discrete supports.
    W : ndarray, shape (n,)
        Load frequencies [rad/s], >= 0.
    V : float
        Speed [m/s], > 0.
    x0 : float
        Load position [m] at ``t = 0`` from support 0.
    H : int
        Highest harmonic, >= 0.
    rtol : float
        Tolerance relative to ``|G(x0, x0)|`` at rest.
    beta_max : float, optional
        Integrate the support correction over ``|beta| <= beta_max`` [1/m] only (the free rail's
        term still over all ``beta``), instead of the automatic truncation: for checks.
    method : str, optional
        ``'poles'`` (default): the Floquet zeros near the axis subtracted in closed form
        (:mod:`symbogie.numeric.moving_poles`), the remainder by the adaptive quadrature;
        ``'quadrature'``: the adaptive quadrature of the integrand itself (the reference).

    Returns
    -------
    a : complex ndarray, shape (n, 2H + 1)
        ``a_n`` [m/N].
    error : ndarray, shape (n,)
        Estimated absolute error [m/N].
    """
    W = np.atleast_1d(np.asarray(W, dtype=float))
    d = float(track.spacing)
    shifts = np.arange(-H, H + 1)
    amp = np.zeros((W.size, shifts.size), dtype=complex)
    error = np.zeros(W.size)
    for start in range(0, W.size, ROW_CHUNK):
        Wc = W[start:start + ROW_CHUNK]
        tol = rtol * _scale(track, Wc, x0)
        B = truncation(track, Wc, V, H, 0.25 * tol * TWO_PI * d) if beta_max is None else np.full(Wc.size, beta_max)
        zones = POLE_ZONES if method == "poles" else 0.5
        row, a, b = initial_panels(Wc, V, B, d, zones)
        table = _poles(method, track, Wc, V, B, d, shifts, zones)

        def evaluate(r, beta, Wc=Wc, table=table):
            K, g, pg, E = node_values(track, Wc[r] + V * beta, beta, shifts)
            out = -(K / d)[:, None] * pg[:, [H]] * g / TWO_PI  # -(1/(2 pi d)) K psi ghat_0 ghat_n
            out[:, H] = E[:, H] / TWO_PI
            return out if table is None else table.subtract(r, beta, out)

        q = integrate_rows(evaluate, row, a, b, Wc.size, rtol=0.0, atol=0.5 * tol)
        if table is not None:
            q.integral += table.added(Wc.size)
        q.integral[:, H] += free_tail(track, Wc, V, -B, B) / TWO_PI
        amp[start:start + ROW_CHUNK] = q.integral * np.exp(1j * TWO_PI * shifts * x0 / d)[None, :]
        error[start:start + ROW_CHUNK] = q.error + 0.25 * tol
    return amp, error


def _poles(method, track, W, V, B, d, shifts, zones, s_max=None):
    """The pole table of :mod:`symbogie.numeric.moving_poles` for ``method='poles'``, None for ``'quadrature'``."""
    if method == "quadrature":
        return None
    if method != "poles":
        raise ValueError(f"method: expected 'poles' or 'quadrature', got {method!r}")
    cell = 2 * B / np.maximum(2, np.ceil(2 * B / (zones * TWO_PI / d)))  # initial_panels' grid (before its break)
    if s_max is None:
        return moving_poles.amplitude_poles(track, W, V, B, cell, shifts)
    return moving_poles.transfer_poles(track, W, V, B, cell, shifts, s_max)


def _subtract_poles(part, table, shifts, offsets, d, q, slopes):
    """Turn the nodes' sums of :func:`_assemble` into integrals with the zeros subtracted and added back.

    Each D_k(s), Gamma_km(s) loses ``sum_p c_p R_p`` (:meth:`PoleTable.window_sums`), ``R_p`` its residue
    at the zero ``p``: ``-ghat_k^2 exp(-i p_k s) / (2 pi d Z')`` and ``ghat_k ghat_m exp(-i p_k s) / (2 pi d Z')``
    (times ``-i p_k`` for the slopes), a rank-one product per zero (docs/periodic.md, :eq:`eq-pole-subtraction`).
    """
    if table.p.size == 0:
        return
    c = table.window_sums(*q.nodes()) * table.scale
    pk = table.p[:, None] - TWO_PI * shifts[None, :] / d  # (m, J)
    ph = np.exp(-1j * pk[:, None, :] * offsets[None, :, None])  # exp(-i p_k s), (m, n_s, J)
    keys = (("D", "Gamma", ph),) + ((("dD", "dGamma", ph * (-1j * pk)[:, None, :]),) if slopes else ())
    first = np.flatnonzero(np.r_[True, table.row[1:] != table.row[:-1]])
    ends = np.r_[first[1:], table.row.size]
    J, ns = shifts.size, offsets.size
    for dkey, gkey, weight in keys:
        u = weight * table.g[:, None, :]  # (m, n_s, J): ghat_k exp(-i p_k s) [(-i p_k)]
        dterm = -(c[:, None, None] * u * table.g[:, None, :])
        acc = np.zeros((ns, part[dkey].shape[1], J), dtype=complex)
        np.add.at(acc, (slice(None), table.row), np.moveaxis(dterm, 0, 1))
        part[dkey] -= acc
        left = (c[:, None, None] * u).reshape(-1, ns * J)
        for a0, a1 in zip(first, ends):
            part[gkey][:, table.row[a0]] -= (left[a0:a1].T @ table.g[a0:a1]).reshape(ns, J, J)
        part[gkey][..., np.arange(J), np.arange(J)] = 0.0


def transfer_harmonics(track: Track, W, V: float, H: int, offsets, rtol: float, slopes: bool = False,
                       method: str = "poles") -> dict:
    """The transfer integrals ``D_k(s)``, ``Gamma_km(s)`` for receiver offsets ``s`` (docs/periodic.md,
    :eq:`eq-harmonic-matrix`).

    Parameters
    ----------
    track : Track
        On discrete supports.
    W : ndarray, shape (n,)
        Output base frequencies [rad/s].
    V : float
        Speed [m/s], > 0.
    H : int
        Harmonics ``k, m = -H..H``.
    offsets : ndarray, shape (n_s,)
        Receiver offsets ``s`` [m] ahead of the source.
    rtol : float
        Tolerance relative to ``|G(0, 0)|`` at rest.
    slopes : bool, optional
        Also the ``s``-derivatives (the rail's slope at the receiver). Default False.
    method : str, optional
        ``'poles'`` (default) or ``'quadrature'``, as in :func:`moving_harmonics`.

    Returns
    -------
    dict
        ``'D'`` (n_s, n, J) and ``'Gamma'`` (n_s, n, J, J) [m/N] (receiver harmonic ``k``, source
        ``m``; the diagonal of Gamma unused), with ``slopes`` also ``'dD'`` and ``'dGamma'`` [1/N];
        ``'error'`` (n,) the estimated absolute error [m/N].
    """
    W = np.atleast_1d(np.asarray(W, dtype=float))
    offsets = np.atleast_1d(np.asarray(offsets, dtype=float))
    J = 2 * H + 1
    out = {"D": np.zeros((offsets.size, W.size, J), dtype=complex),
           "Gamma": np.zeros((offsets.size, W.size, J, J), dtype=complex), "error": np.zeros(W.size)}
    if slopes:
        out["dD"], out["dGamma"] = np.zeros_like(out["D"]), np.zeros_like(out["Gamma"])
    for start in range(0, W.size, ROW_CHUNK):
        sl = slice(start, start + ROW_CHUNK)
        part = _transfer_chunk(track, W[sl], V, H, offsets, rtol, slopes, method)
        for key, value in part.items():
            if key == "error":
                out[key][sl] = value
            else:
                out[key][:, sl] = value
    return out


def _transfer_chunk(track: Track, W, V, H, offsets, rtol, slopes, method):
    d = float(track.spacing)
    shifts = np.arange(-H, H + 1)
    tol = rtol * _scale(track, W, 0.0)
    B = truncation(track, W, V, H, 0.25 * tol * TWO_PI * d)
    smax = offsets[np.argmax(np.abs(offsets))]
    zones = 0.5
    if method == "poles":  # panels over which exp(-i beta s_max) turns by at most OSCILLATION radians
        zones = min(POLE_ZONES, OSCILLATION / (TWO_PI / d * max(abs(float(smax)), 1e-12)))
    row, a, b = initial_panels(W, V, B, d, zones)
    table = _poles(method, track, W, V, B, d, shifts, zones, smax)

    others = np.flatnonzero(shifts != 0)
    shift_phase = np.exp(1j * TWO_PI * shifts * smax / d)

    def indicators(r, beta):  # every diagonal term and the source harmonic 0's row (its diagonal is E)
        K, g, pg, E = node_values(track, W[r] + V * beta, beta, shifts)
        off = (K / d)[:, None] * pg[:, [H]] * g[:, others]
        phase = np.exp(-1j * smax * beta)[:, None] * shift_phase[None, :]  # exp(-i beta_k s_max)
        f = np.concatenate([E, off, E * phase, off * phase[:, others]], axis=1) / TWO_PI
        if table is not None:
            f = table.subtract(r, beta, f)
        return f, np.concatenate([K[:, None], g, pg, E], axis=1)

    q = integrate_rows(indicators, row, a, b, W.size, rtol=0.0, atol=0.5 * tol, store=True)
    part = _assemble(track, W, V, shifts, offsets, q, B, slopes)
    if table is not None:
        _subtract_poles(part, table, shifts, offsets, d, q, slopes)
    part["error"] = q.error + 0.25 * tol
    return part


def _assemble(track: Track, W, V, shifts, offsets, q, B, slopes):
    """Every D_k(s), Gamma_km(s) (and their s-derivatives) from the final nodes' stored values."""
    d = float(track.spacing)
    J = shifts.size
    r, x, w = q.nodes()
    order = np.argsort(r, kind="stable")
    r, x, w, data = r[order], x[order], w[order], q.data[order]
    names = ["D", "Gamma"] + (["dD", "dGamma"] if slopes else [])
    out = {n: np.zeros((offsets.size, W.size) + ((J,) if n.endswith("D") else (J, J)), dtype=complex)
           for n in names}
    chunk = 20000
    ns = offsets.size
    kphase = np.exp(1j * TWO_PI * shifts[None, :] * offsets[:, None] / d)  # exp(+i 2 pi k s/d), (n_s, J)
    for start in range(0, x.size, chunk):
        sl = slice(start, start + chunk)
        rr, xx, ww, dd = r[sl], x[sl], w[sl], data[sl]
        K, g, pg, E = dd[:, 0], dd[:, 1:J + 1], dd[:, J + 1:2 * J + 1], dd[:, 2 * J + 1:]
        ph = np.exp(-1j * xx[:, None] * offsets[None, :])[:, :, None] * kphase[None]  # exp(-i beta_k s), (n, n_s, J)
        bk = xx[:, None] - TWO_PI * shifts[None, :] / d
        first = np.flatnonzero(np.r_[True, rr[1:] != rr[:-1]])
        ends = np.r_[first[1:], rr.size]
        terms = (("D", "Gamma", ph),) + ((("dD", "dGamma", ph * (-1j * bk)[:, None, :]),) if slopes else ())
        for dkey, gkey, weight in terms:
            out[dkey][:, rr[first]] += np.moveaxis(np.add.reduceat((ww[:, None, None] * E[:, None, :]) * weight,
                                                                   first, axis=0), 1, 0) / TWO_PI
            left = ((ww * K / (TWO_PI * d))[:, None, None] * g[:, None, :] * weight).reshape(rr.size, ns * J)
            for a0, a1, row_id in zip(first, ends, rr[first]):  # receiver harmonic k, source m: BLAS per row
                out[gkey][:, row_id] += (left[a0:a1].T @ pg[a0:a1]).reshape(ns, J, J)
    for key in ("Gamma", "dGamma") if slopes else ("Gamma",):
        out[key][..., np.arange(J), np.arange(J)] = 0.0  # K psi ghat_k^2 is singular at ghat_k's poles; unused
    for j, k in enumerate(shifts):  # the free rail beyond the quadrature, each shift's poles once
        Wk, lo, hi = W + k * V * TWO_PI / d, -B - TWO_PI * k / d, B - TWO_PI * k / d
        lines = (_line_poles(track, Wk, V, 1.0), _line_poles(track, Wk, V, -1.0))
        for i, s in enumerate(offsets):
            sa = np.full((1, W.size), s)
            out["D"][i, :, j] += _tails(lines, Wk, V, lo, hi, sa, False) / TWO_PI
            if slopes:
                out["dD"][i, :, j] += _tails(lines, Wk, V, lo, hi, sa, True) / TWO_PI
    return out


def truncation(track: Track, W, V: float, H: int, tol) -> np.ndarray:
    """Half-width ``B`` [1/m] of the quadrature per row: the support correction beyond it is below ``tol``.

    The correction's integrand is bounded by ``|K_s| |ghat_k ghat_m| / (2 pi d)``; beyond the outermost
    shifted centre ``2 pi H / d`` it is estimated by ``|K_s(W + V beta)| |ghat(beta - 2 pi H/d)|^2`` on both
    sides (trapezoid in ``log beta``, four times for safety), and ``B`` is the smallest of ``_B_ZONES``
    zones with an estimate below ``tol``. ``B`` also covers every pole of the free rail on the line.

    Parameters
    ----------
    track : Track
        On discrete supports.
    W : ndarray, shape (n,)
        Load frequencies [rad/s].
    V : float
        Speed [m/s].
    H : int
        The outermost harmonic.
    tol : ndarray, shape (n,)
        Absolute tolerance [m/N] per row.

    Returns
    -------
    ndarray, shape (n,)
    """
    d = float(track.spacing)
    zone = TWO_PI / d
    centre = zone * H
    W = np.atleast_1d(W)
    grid = np.geomspace(zone, 2e4 * zone, 240)  # distance beyond the centre
    est = np.zeros((W.size, grid.size))
    for sign in (1.0, -1.0):
        beta = sign * (centre + grid)
        om = W[:, None] + V * beta[None, :]
        om = np.where(om == 0.0, 1e-9, om)
        K = lattice.support_stiffness(track, om)
        g = lattice.wavenumber_receptance(track, np.broadcast_to(grid, om.shape), om)
        fb = np.abs(K) * np.abs(g) ** 2 / (TWO_PI * d) * grid[None, :]  # int f d beta = int f beta d log beta
        seg = 0.5 * (fb[:, 1:] + fb[:, :-1]) * np.diff(np.log(grid))[None, :]
        est += 4.0 * np.concatenate([np.cumsum(seg[:, ::-1], axis=1)[:, ::-1], np.zeros((W.size, 1))], axis=1)
    cands = np.array(_B_ZONES) * zone
    at = np.interp(cands, grid, np.arange(grid.size)).astype(int)
    ok = est[:, at] < np.asarray(tol)[:, None]
    first = np.where(ok.any(axis=1), ok.argmax(axis=1), len(cands) - 1)
    B = centre + cands[first]
    poles = np.concatenate([_line_poles(track, W + k * V * zone, V, side)[0] - k * zone
                            for k in (-H, H) for side in (1.0, -1.0)])
    return np.maximum(B, np.abs(poles.real).max(axis=0) + zone)


def initial_panels(W, V: float, B, spacing: float, zones: float = 0.5):
    """Panels of ``zones`` zones (at most) over ``[-B, B]`` per row, with a break at ``beta = -W/V`` (``sign(omega)``).

    Parameters
    ----------
    W : ndarray, shape (n,)
        Load frequencies [rad/s].
    V : float
        Speed [m/s], > 0.
    B : ndarray, shape (n,)
        Half-widths [1/m].
    spacing : float
        ``d`` [m].
    zones : float, optional
        The panels' width, in zones ``2 pi / d``. Default 0.5.

    Returns
    -------
    row, a, b : ndarray
        Flat panel arrays for :func:`symbogie.numeric.quadrature.integrate_rows`.
    """
    h = zones * TWO_PI / spacing
    rows, lo, hi = [], [], []
    for i, (w, bi) in enumerate(zip(np.atleast_1d(W), np.atleast_1d(B))):
        n = max(2, int(math.ceil(2 * bi / h)))
        edges = np.linspace(-bi, bi, n + 1)
        bb = -w / V
        if -bi < bb < bi:
            edges = np.unique(np.concatenate([edges, [bb]]))
            gap = np.diff(edges)
            edges = np.delete(edges, np.flatnonzero(gap < 1e-9 * h) + 1)
        rows.append(np.full(edges.size - 1, i))
        lo.append(edges[:-1])
        hi.append(edges[1:])
    return np.concatenate(rows), np.concatenate(lo), np.concatenate(hi)
