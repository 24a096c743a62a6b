"""Vectorised adaptive Gauss-Kronrod quadrature over many rows at once (NumPy only).

Each *row* (one output frequency, say) has its own integrand, a vector of ``n_out`` complex
values per point, over a union of panels. All panels of all rows are evaluated together as one
flat batch of 15-point Kronrod nodes (the 7-point Gauss rule is embedded); in every row that misses
its tolerance ``max(atol, rtol * max_j |I_j|)`` the worst panels, the fewest whose errors add up to
the excess, are bisected, until every row meets it or a limit is hit. The error estimate of a panel is
QUADPACK's (Piessens et al., *QUADPACK*, Springer 1983, sec. 2.2.3): ``|K15 - G7|`` scaled as
``resasc min(1, (200 |K15 - G7| / resasc)^1.5)``, taken over the largest output.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["KRONROD_NODES", "KRONROD_WEIGHTS", "GAUSS_WEIGHTS", "Quadrature", "integrate_rows"]

_XK = np.array([0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                0.207784955007898467600689403773245, 0.0])
_WK = np.array([0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                0.204432940075298892414161999234649, 0.209482141084727828012999174891714])
_WG = np.array([0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                0.381830050505118944950369775488975, 0.417959183673469387755102040816327])

#: The 15 Kronrod nodes on [-1, 1], ascending, and their weights; the 7 Gauss weights at the odd ones.
KRONROD_NODES = np.concatenate([-_XK[:-1], _XK[::-1]])
KRONROD_WEIGHTS = np.concatenate([_WK[:-1], _WK[::-1]])
GAUSS_WEIGHTS = np.zeros(15)
GAUSS_WEIGHTS[1::2] = [_WG[0], _WG[1], _WG[2], _WG[3], _WG[2], _WG[1], _WG[0]]


@dataclass
class Quadrature:
    """The result of :func:`integrate_rows`.

    Attributes
    ----------
    integral : complex ndarray, shape (n_rows, n_out)
        The integrals.
    error : ndarray, shape (n_rows,)
        Estimated absolute error of each row (largest output).
    converged : ndarray of bool, shape (n_rows,)
        Whether the row met its tolerance.
    panels : tuple of ndarray
        ``(row, a, b)`` of the final panels (each row's union), for re-use of the nodes.
    data : ndarray or None
        With ``store``: what ``evaluate`` returned beside the integrand at the final panels' nodes,
        shape (15 n_panels, ...), in the order of :meth:`nodes`.
    """

    integral: np.ndarray
    error: np.ndarray
    converged: np.ndarray
    panels: tuple
    data: np.ndarray | None = None

    def nodes(self):
        """The final Kronrod nodes: ``(row, x, weight)`` flat arrays (15 per panel)."""
        row, a, b = self.panels
        half = 0.5 * (b - a)
        x = (0.5 * (a + b))[:, None] + half[:, None] * KRONROD_NODES[None, :]
        w = half[:, None] * KRONROD_WEIGHTS[None, :]
        return np.repeat(row, 15), x.ravel(), w.ravel()


def integrate_rows(evaluate, row, a, b, n_rows: int, rtol: float, atol=0.0, max_iter: int = 60,
                   max_panels: int = 200_000, store: bool = False) -> Quadrature:
    """Integrate vector-valued integrands of many rows over their panels, adaptively and all at once.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(row, x) -> (n, n_out) complex``: the integrand at points ``x`` (n,) of rows ``row`` (n,).
    row, a, b : ndarray, shape (n_panels,)
        The initial panels ``[a, b]`` and the row each belongs to (every row needs at least one).
    n_rows : int
        Number of rows.
    rtol : float
        Relative tolerance against the largest output's integral of the row.
    atol : float or ndarray, optional
        Absolute tolerance (per row if an array). Default 0.
    max_iter : int, optional
        Most bisection rounds. Default 60.
    max_panels : int, optional
        Most panels in flight at once; beyond, refinement stops (the rows are reported unconverged).
    store : bool, optional
        ``evaluate`` returns ``(f, data)``: per-point data (n, ...) kept for the final panels'
        nodes (:attr:`Quadrature.data`), so that they need not be evaluated again. Default False.

    Returns
    -------
    Quadrature
    """
    row = np.asarray(row, dtype=int)
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    atol = np.broadcast_to(np.asarray(atol, dtype=float), (n_rows,))
    done_I = None
    done_E = np.zeros(n_rows)
    kept = [[], [], []]
    kept_data = []
    converged = np.zeros(n_rows, dtype=bool)
    for it in range(max_iter):
        K, G, scale, data = _panel_rules(evaluate, row, a, b, store)
        if done_I is None:
            done_I = np.zeros((n_rows, K.shape[1]), dtype=complex)
        diff = np.abs(K - G).max(axis=1)
        err = np.where(scale > 0, scale * np.minimum(1.0, (200.0 * diff / np.where(scale > 0, scale, 1.0)) ** 1.5),
                       diff)
        total_I = done_I.copy()
        np.add.at(total_I, row, K)
        total_E = done_E.copy()
        np.add.at(total_E, row, err)
        tol = np.maximum(atol, rtol * np.abs(total_I).max(axis=1))
        converged = total_E <= tol
        split = _worst(row, err, total_E, tol, converged)
        if not split.any() or row.size + split.sum() > max_panels or it == max_iter - 1:
            break
        keep = ~split
        np.add.at(done_I, row[keep], K[keep])
        np.add.at(done_E, row[keep], err[keep])
        for lst, arr in zip(kept, (row[keep], a[keep], b[keep])):
            lst.append(arr)
        if store:
            kept_data.append(data[keep].reshape((-1,) + data.shape[2:]))
        mid = 0.5 * (a[split] + b[split])
        row = np.concatenate([row[split], row[split]])
        a, b = np.concatenate([a[split], mid]), np.concatenate([mid, b[split]])
    for lst, arr in zip(kept, (row, a, b)):
        lst.append(arr)
    panels = tuple(np.concatenate(lst) for lst in kept)
    if store:
        kept_data.append(data.reshape((-1,) + data.shape[2:]))
    return Quadrature(total_I, total_E, converged, panels, np.concatenate(kept_data) if store else None)


def _worst(row, err, total_E, tol, converged):
    """In each unconverged row, the fewest panels (the worst first) whose errors add up to the row's excess.

    Their bisection is expected to remove their error (a Kronrod panel's error falls by orders of
    magnitude when halved), so the row's estimate then falls below half its tolerance.
    """
    order = np.lexsort((-err, row))  # by row, then by error descending
    r, e = row[order], err[order]
    first = np.r_[0, np.flatnonzero(r[1:] != r[:-1]) + 1]
    csum = np.cumsum(e)
    before = np.repeat(csum[first] - e[first], np.diff(np.r_[first, r.size]))  # sum before each row's start
    running = csum - before - e  # the row's error in the panels ranked above this one
    excess = total_E[r] - 0.5 * tol[r]
    pick = (~converged[r]) & (running < excess) & (e > 0)
    out = np.zeros(row.size, dtype=bool)
    out[order] = pick
    return out


def _panel_rules(evaluate, row, a, b, store):
    """The 15-point Kronrod and 7-point Gauss integrals of every panel, QUADPACK's resasc, the stored data."""
    half = 0.5 * (b - a)
    x = (0.5 * (a + b))[:, None] + half[:, None] * KRONROD_NODES[None, :]
    f = evaluate(np.repeat(row, 15), x.ravel())
    data = None
    if store:
        f, data = f
        data = data.reshape((row.size, 15) + data.shape[1:])
    f = f.reshape(row.size, 15, -1)
    K = np.einsum("pjk,j->pk", f, KRONROD_WEIGHTS) * half[:, None]
    G = np.einsum("pjk,j->pk", f, GAUSS_WEIGHTS) * half[:, None]
    mean = K / np.where(half == 0, 1.0, 2.0 * half)[:, None]
    resasc = np.einsum("pjk,j->pk", np.abs(f - mean[:, None, :]), KRONROD_WEIGHTS) * half[:, None]
    return K, G, resasc.max(axis=1), data
