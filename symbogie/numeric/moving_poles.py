"""Pole subtraction for the moving-load wavenumber integrals (NumPy only).

On each side of the break ``beta_b = -W/V`` (where ``sign(omega)`` of the rail's loss factor flips),
the integrands of :mod:`symbogie.numeric.moving` are restrictions of functions meromorphic in
``beta``, and ``K_s psi = 1 / Z`` with

    Z(beta) = 1 / K_s(W + V beta) + S(beta, W + V beta)

(docs/periodic.md, :eq:`eq-line-denominator`). Their only poles are the zeros of ``Z``, the Floquet
waves crossing the line ``omega = W + V beta``; with light damping they lie next to the real axis
and make the integrands sharply peaked. At fixed ``omega`` the zeros are ``+-b_f(omega) + 2 pi j/d``
(:func:`symbogie.numeric.lattice.floquet`); on the line they are found zone by zone from the Floquet
wave at the zone's centre, one fixed-point step, and the secant method on ``Z``.

Each zero ``p`` close to the axis is subtracted as ``R / (beta - p)`` on a *window* of two cells of
the quadrature's initial grid (its own and the neighbour nearer to it, on its own side of ``beta_b``:
at least half a cell from the window's ends, where the term left is smooth), and its integral over
the window is added back in closed form, ``R log((hi - p) / (lo - p))`` (docs/periodic.md,
:eq:`eq-pole-subtraction`). This is an identity whatever ``p`` and ``R`` are: the remainder is still
integrated by the adaptive quadrature with its error estimate, so a zero that is missed, found twice
or found inexactly costs nodes, never accuracy.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.track import Track
from . import lattice

__all__ = ["line_denominator", "ghat_at", "line_zeros", "PoleTable", "amplitude_poles", "transfer_poles"]

TWO_PI = 2.0 * math.pi
#: Zeros farther than this many cells from the real axis are left to the quadrature (smooth enough there).
KEEP_CELLS = 1.0
#: Most secant steps on ``Z``.
SECANT_STEPS = 12


def _support_values(track: Track) -> tuple:
    return tuple(v for f, v in zip(track.parameter_fields(), track.parameter_values()) if f.startswith("support"))


def line_denominator(track: Track, W, V: float, beta, side) -> tuple:
    """``Z = 1/K_s + S`` at complex ``beta`` on the line ``omega = W + V beta`` (docs/periodic.md,
    :eq:`eq-line-denominator`), with ``EI (1 + i eta side)``.

    Parameters
    ----------
    track : Track
        On discrete supports.
    W : ndarray, shape (n,)
        Load frequencies [rad/s].
    V : float
        Speed [m/s].
    beta : complex ndarray, shape (n,)
        Wavenumbers [1/m].
    side : ndarray, shape (n,)
        ``+1`` or ``-1``: the sign of ``omega`` whose continuation is taken.

    Returns
    -------
    Z : complex ndarray, shape (n,)
        [m/N].
    N, D : complex ndarray
        The rail's polynomials in ``s = k^2`` at ``omega`` (docs/periodic.md, :eq:`eq-ghat`), for :func:`ghat_at`.
    """
    r = track.rail
    d = float(track.spacing)
    om = W + V * beta
    args = list(lattice.rail_arguments(track, np.ones(1)))
    args[0] = om
    args[1] = r.bending_stiffness * (1.0 + 1j * r.loss_factor * side)
    with np.errstate(all="ignore"):
        return _denominator(track, om, beta, args, d)


def _denominator(track, om, beta, args, d):
    N, D = lattice.rail_kernel(track.rail.code).polynomials(*args)
    s = lattice.poly_roots(D)
    dD = np.stack([(D.shape[0] - 1 - i) * D[i] for i in range(D.shape[0] - 1)])
    A = lattice.polyval(N, s) / lattice.polyval(dD, s)
    kap = np.sqrt(s)
    kap = np.where(kap.imag > 0.0, -kap, kap)
    q = np.exp(-1j * d * kap)
    S = ((A * (1.0 - q * q)) / ((2j * kap) * ((1.0 + q * q) - (2.0 * np.cos(d * beta)) * q))).sum(axis=0)
    K = lattice.support_kernel(track.topology).stiffness(om + 0j, *_support_values(track))
    return 1.0 / K + S, N, D


def ghat_at(N, D, k) -> np.ndarray:
    """The free rail's ``ghat = N(k^2) / D(k^2)`` at complex wavenumbers (docs/periodic.md, :eq:`eq-ghat`).

    Parameters
    ----------
    N, D : complex ndarray, shapes (deg N + 1, n), (deg D + 1, n)
        The rail's polynomials in ``s = k^2`` at ``n`` frequencies (descending powers).
    k : complex ndarray, shape (n, J)
        Wavenumbers [1/m], ``J`` per frequency.

    Returns
    -------
    complex ndarray, shape (n, J)
        [m^2/N].
    """
    s2 = k * k
    return lattice.polyval(N[:, :, None], s2) / lattice.polyval(D[:, :, None], s2)


def _candidates(track: Track, W, V: float, B, cell):
    """Starting points: ``+-b_f + 2 pi j/d`` of the Floquet waves at each zone's centre, one fixed-point step."""
    d = float(track.spacing)
    zone = TWO_PI / d
    jmax = int(np.ceil((np.max(B) / zone) + 1.5))
    j = np.arange(-jmax, jmax + 1)
    row = np.repeat(np.arange(W.size), j.size)
    jj = np.tile(j, W.size)
    keep = np.abs(jj * zone) <= B[row] + zone
    row, jj = row[keep], jj[keep]
    beta = jj * zone
    for step in range(2):
        om = W[row] + V * beta.real
        om = np.where(np.abs(om) < 1e-6, 1e-6, om)
        b = lattice.floquet(track, om)[2]  # (P, n)
        if step == 0:
            cand = np.concatenate([jj * zone + b, jj * zone - b])  # (2P, n)
            P2 = cand.shape[0]
            row, jj = np.tile(row, P2), np.tile(jj, P2)
            beta = cand.ravel()
            ok = np.abs(beta.imag) < KEEP_CELLS * cell[row]
            row, jj, beta = row[ok], jj[ok], beta[ok]
        else:
            both = np.concatenate([jj * zone + b, jj * zone - b])
            near = np.argmin(np.abs(both - beta[None]), axis=0)
            beta = both[near, np.arange(beta.size)]
    return row, beta


def _secant(fun, x1, step):
    """Zeros of ``fun(x, index)`` by the secant method from ``x1`` and ``x1 + step`` (each point until it settles)."""
    x0 = x1 + step
    f0 = fun(x0, np.arange(x0.size))
    f1 = fun(x1, np.arange(x1.size))
    live = np.arange(x1.size)
    for _ in range(SECANT_STEPS):
        with np.errstate(all="ignore"):
            x2 = x1[live] - f1[live] * (x1[live] - x0[live]) / (f1[live] - f0[live])
        x0[live], f0[live], x1[live] = x1[live], f1[live], x2
        f1[live] = fun(x2, live)
        with np.errstate(all="ignore"):
            live = live[~(np.abs(x2 - x0[live]) <= 1e-9 * np.abs(x2.imag) + 1e-14 * np.abs(x2))]
        if live.size == 0:
            break
    return x1


def line_zeros(track: Track, W, V: float, B, cell) -> tuple:
    """The zeros of ``Z`` near the real axis within ``|Re beta| <= B`` (docs/periodic.md, :eq:`eq-line-denominator`).

    Parameters
    ----------
    track : Track
        On discrete supports.
    W : ndarray, shape (n,)
        Load frequencies [rad/s].
    V : float
        Speed [m/s], > 0.
    B : ndarray, shape (n,)
        Half-widths of the range [1/m].
    cell : ndarray, shape (n,)
        The initial grid's cell width [1/m]: zeros farther than ``KEEP_CELLS`` cells from the axis are dropped.

    Returns
    -------
    row : ndarray of int, shape (m,)
    p : complex ndarray, shape (m,)
        The zeros [1/m] (each once; a zero not found is not an error, see the module's note).
    side : ndarray, shape (m,)
        ``sign(omega)`` of the continuation each belongs to.
    dZ : complex ndarray, shape (m,)
        ``dZ/d beta`` at the zero.
    N, D : complex ndarray
        The rail's polynomials at ``omega = W + V p`` (for the residues).
    """
    W = np.atleast_1d(np.asarray(W, dtype=float))
    bb = -W / V
    row, beta = _candidates(track, W, V, B, cell)
    side = np.where(beta.real > bb[row], 1.0, -1.0)
    h = 1e-6 * TWO_PI / float(track.spacing)
    beta = _secant(lambda x, i: line_denominator(track, W[row[i]], V, x, side[i])[0], beta, 10 * h)
    Zp = line_denominator(track, W[row], V, beta + h, side)[0]
    Zm = line_denominator(track, W[row], V, beta - h, side)[0]
    Z0, N, D = line_denominator(track, W[row], V, beta, side)
    dZ = (Zp - Zm) / (2 * h)
    with np.errstate(all="ignore"):
        ok = (np.isfinite(beta) & np.isfinite(dZ) & (np.abs(Z0) <= 1e-6 * np.abs(dZ * beta.imag))
              & (np.abs(beta.imag) < KEEP_CELLS * cell[row]) & (np.abs(beta.real) <= B[row])
              & ((beta.real > bb[row]) == (side > 0)) & (beta.imag != 0.0))
    row, beta, side, dZ, N, D = row[ok], beta[ok], side[ok], dZ[ok], N[:, ok], D[:, ok]
    order = np.lexsort((beta.imag, beta.real, row))
    row, beta, side, dZ, N, D = row[order], beta[order], side[order], dZ[order], N[:, order], D[:, order]
    dup = np.r_[False, (row[1:] == row[:-1]) & (np.abs(beta[1:] - beta[:-1]) <= 1e-7 * cell[row[1:]])]
    return row[~dup], beta[~dup], side[~dup], dZ[~dup], N[:, ~dup], D[:, ~dup]


class PoleTable:
    """Zeros of ``Z`` with their residues, their windows on a grid, and the subtraction (docs/periodic.md,
    :eq:`eq-pole-subtraction`).

    Parameters
    ----------
    row : ndarray of int, shape (m,)
        The row (frequency) of each zero.
    p : complex ndarray, shape (m,)
        The zeros [1/m].
    side : ndarray, shape (m,)
        ``+1`` or ``-1``.
    residue : complex ndarray, shape (m, n_out)
        Residues of the integrand's outputs at the zeros.
    B, cell, bb : ndarray, shape (n_rows,)
        The grid ``-B + i cell`` of each row and its break ``beta_b = -W/V``.
    """

    def __init__(self, row, p, side, residue, B, cell, bb):
        self.row, self.p, self.side, self.residue = row, p, side, residue
        self.B, self.cell, self.bb = B, cell, bb
        n_rows = B.size
        self.ncell = np.maximum(2, np.round(2 * B / cell)).astype(int)
        c = self._cell(row, p.real)
        frac = (p.real + B[row]) / cell[row] - c  # where in its cell the zero lies
        c0 = np.where(frac < 0.5, c - 1, c)  # the window: its cell and the neighbour nearer to it
        lo = np.maximum(-B[row] + c0 * cell[row], -B[row])
        hi = np.minimum(-B[row] + (c0 + 2) * cell[row], B[row])
        lo = np.where(side > 0, np.maximum(lo, bb[row]), lo)
        hi = np.where(side < 0, np.minimum(hi, bb[row]), hi)
        self.lo, self.hi = lo, hi
        self.log = np.log(hi - p) - np.log(lo - p)  # int_lo^hi d beta / (beta - p), p off the axis
        # the table: for each row and cell, the zeros whose window covers it (each zero in two cells)
        wr = np.concatenate([row, row])
        wc = np.concatenate([np.maximum(c0, 0), np.minimum(c0 + 1, self.ncell[row] - 1)])
        wz = np.concatenate([np.arange(row.size)] * 2)
        uniq = np.unique(np.stack([wr, wc, wz]), axis=1) if row.size else np.zeros((3, 0), dtype=int)
        wr, wc, wz = uniq
        first = np.r_[True, (wr[1:] != wr[:-1]) | (wc[1:] != wc[:-1])] if wr.size else np.zeros(0, bool)
        start = np.maximum.accumulate(np.where(first, np.arange(wr.size), 0))
        slot = np.arange(wr.size) - start
        self.slots = int(slot.max()) + 1 if wr.size else 1
        self.table = np.full((n_rows, self.ncell.max(), self.slots), -1, dtype=int)
        self.table[wr, wc, slot] = wz

    def _cell(self, row, x):
        c = np.floor((x + self.B[row]) / self.cell[row]).astype(int)
        return np.clip(c, 0, self.ncell[row] - 1)

    def members(self, row, beta):
        """The zeros whose window holds each point (docs/periodic.md, :eq:`eq-pole-subtraction`).

        Parameters
        ----------
        row : ndarray of int, shape (n,)
            The points' rows.
        beta : ndarray, shape (n,)
            The points [1/m].

        Returns
        -------
        ndarray of int, shape (n, slots)
            Indices of the zeros, -1 for none.
        """
        idx = self.table[row, self._cell(row, beta)]
        safe = np.where(idx >= 0, idx, 0)
        b = beta[:, None]
        return np.where((idx >= 0) & (b >= self.lo[safe]) & (b <= self.hi[safe]), idx, -1)

    def _panels(self, row, beta):
        """Points in groups of 15 per panel (one row, one cell, one side of ``beta_b``): lookup once per panel."""
        n = beta.size
        m = 15 if n % 15 == 0 and np.all(row.reshape(-1, 15) == row.reshape(-1, 15)[:, :1]) else 1
        x = beta.reshape(-1, m)
        idx = self.members(row.reshape(-1, m)[:, 0], x[:, m // 2])  # (panels, slots)
        idx = idx[:, (idx >= 0).any(axis=0)]
        safe = np.where(idx >= 0, idx, 0)
        with np.errstate(all="ignore"):
            inv = np.where((idx >= 0)[:, None, :], 1.0 / (x[:, :, None] - self.p[safe][:, None, :]), 0.0)
        return idx, safe, inv  # inv: (panels, m, slots)

    def subtract(self, row, beta, f):
        """``f - sum R / (beta - p)`` over the zeros whose window holds each point (docs/periodic.md,
        :eq:`eq-pole-subtraction`).

        Points in groups of 15 of one row and one panel (:func:`symbogie.numeric.quadrature.integrate_rows`;
        a panel lies in one cell on one side of ``beta_b``) have their zeros looked up once per panel.

        Parameters
        ----------
        row : ndarray of int, shape (n,)
            The points' rows.
        beta : ndarray, shape (n,)
            The points [1/m].
        f : complex ndarray, shape (n, n_out)
            The integrand's outputs there.

        Returns
        -------
        complex ndarray, shape (n, n_out)
        """
        if beta.size == 0 or self.p.size == 0:
            return f
        idx, safe, inv = self._panels(row, beta)
        return f - np.matmul(inv, self.residue[safe]).reshape(f.shape)

    def window_sums(self, row, beta, weight) -> np.ndarray:
        """Per zero, ``sum w / (beta - p)`` over the quadrature's nodes in its window minus its exact integral.

        ``- sum_p R_p c_p`` corrects any integral of the nodes' values to the integral with the zeros
        subtracted and added back (docs/periodic.md, :eq:`eq-pole-subtraction`).

        Parameters
        ----------
        row, beta, weight : ndarray, shape (n,)
            The nodes (in groups of 15 per panel, as :meth:`symbogie.numeric.quadrature.Quadrature.nodes`).

        Returns
        -------
        complex ndarray, shape (m,)
        """
        c = -self.log.copy()
        if self.p.size == 0:
            return c
        idx, safe, inv = self._panels(row, beta)
        term = inv * weight.reshape(inv.shape[:2])[:, :, None]
        np.add.at(c, safe.ravel(), term.sum(axis=1).ravel() * (idx >= 0).ravel())
        return c

    def added(self, n_rows: int) -> np.ndarray:
        """``sum R log((hi - p)/(lo - p))`` per row: the subtracted terms' exact integrals (docs/periodic.md,
        :eq:`eq-pole-subtraction`).

        Parameters
        ----------
        n_rows : int
            Number of rows.

        Returns
        -------
        complex ndarray, shape (n_rows, n_out)
        """
        out = np.zeros((n_rows, self.residue.shape[1]), dtype=complex)
        np.add.at(out, self.row, self.residue * self.log[:, None])
        return out


def amplitude_poles(track: Track, W, V: float, B, cell, shifts) -> PoleTable:
    """The zeros of ``Z`` with the residues of the integrands of ``a_n`` (docs/periodic.md, :eq:`eq-moving-an`).

    At a zero ``p``, ``-(1/(2 pi d)) K_s psi ghat_0 ghat_n`` and ``(1/(2 pi)) ghat_0 (1 + K_s S'_0) psi`` both
    have the residue ``-ghat_0(p) ghat_n(p) / (2 pi d Z'(p))`` (``K_s psi = 1/Z``, ``Z = 0``).

    Parameters
    ----------
    track : Track
        On discrete supports.
    W : ndarray, shape (n,)
        Load frequencies [rad/s].
    V : float
        Speed [m/s], > 0.
    B, cell : ndarray, shape (n,)
        The quadrature's range and initial cell width [1/m].
    shifts : ndarray of int, shape (J,)
        The harmonics ``n``.

    Returns
    -------
    PoleTable
    """
    d = float(track.spacing)
    shifts = np.asarray(shifts)
    row, p, side, dZ, N, D = line_zeros(track, W, V, B, cell)
    g = ghat_at(N, D, p[:, None] - TWO_PI * shifts[None, :] / d)
    g0 = g[:, np.flatnonzero(shifts == 0)]  # the harmonics -H..H hold 0
    res = -g0 * g / (TWO_PI * d * dZ[:, None])
    return PoleTable(row, p, side, res, B, cell, -W / V)


def transfer_poles(track: Track, W, V: float, B, cell, shifts, s_max: float) -> PoleTable:
    """The zeros of ``Z`` with the residues of :func:`symbogie.numeric.moving.transfer_harmonics`' indicator outputs.

    The indicators are ``E_k``, ``(K_s/d) psi ghat_0 ghat_k`` (``k != 0``) and both times
    ``exp(-i beta_k s_max)``, over ``2 pi``; at a zero their residues are ``-ghat_k^2 / (2 pi d Z')`` and
    ``ghat_0 ghat_k / (2 pi d Z')`` (docs/periodic.md, :eq:`eq-harmonic-matrix`). The table also keeps
    ``ghat_k(p)`` (``.g``) and ``1 / (2 pi d Z'(p))`` (``.scale``) for the transfer matrices' corrections.

    Parameters
    ----------
    track : Track
        On discrete supports.
    W : ndarray, shape (n,)
        Output base frequencies [rad/s].
    V : float
        Speed [m/s], > 0.
    B, cell : ndarray, shape (n,)
        The quadrature's range and initial cell width [1/m].
    shifts : ndarray of int, shape (J,)
        The harmonics ``k``.
    s_max : float
        The indicators' receiver offset [m].

    Returns
    -------
    PoleTable
    """
    d = float(track.spacing)
    shifts = np.asarray(shifts)
    row, p, side, dZ, N, D = line_zeros(track, W, V, B, cell)
    g = ghat_at(N, D, p[:, None] - TWO_PI * shifts[None, :] / d)
    g0 = g[:, np.flatnonzero(shifts == 0)]
    scale = 1.0 / (TWO_PI * d * dZ)
    diag = -g * g * scale[:, None]
    off = (g0 * g * scale[:, None])[:, shifts != 0]
    phase = np.exp(-1j * (p[:, None] - TWO_PI * shifts[None, :] / d) * s_max)
    res = np.concatenate([diag, off, diag * phase, off * phase[:, shifts != 0]], axis=1)
    table = PoleTable(row, p, side, res, B, cell, -W / V)
    table.g, table.scale = g, scale
    return table
