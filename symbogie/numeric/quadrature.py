"""Vectorised adaptive Gauss-Kronrod quadrature over many rows at once (NumPy only).

Each *row* (one output frequency, say) has its own integrand, a vector of ``n_out`` complex
values per point, over a union of panels. All panels of all rows are evaluated together as one
flat batch of 15-point Kronrod nodes (the 7-point Gauss rule is embedded); a panel whose error
estimate exceeds its share of the row's tolerance is bisected, the others are kept, until every
row meets ``max(atol, rtol * max_j |I_j|)`` or a limit is hit. The error estimate of a panel is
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
    """

    integral: np.ndarray
    error: np.ndarray
    converged: np.ndarray
    panels: tuple

    def nodes(self):
        """The final Kronrod nodes: ``(row, x, weight)`` flat arrays (15 per panel)."""
        row, a, b = self.panels
        half = 0.5 * (b - a)
        x = (0.5 * (a + b))[:, None] + half[:, None] * KRONROD_NODES[None, :]
        w = half[:, None] * KRONROD_WEIGHTS[None, :]
        return np.repeat(row, 15), x.ravel(), w.ravel()


def integrate_rows(evaluate, row, a, b, n_rows: int, rtol: float, atol=0.0, max_iter: int = 60,
                   max_panels: int = 200_000) -> Quadrature:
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
    converged = np.zeros(n_rows, dtype=bool)
    for it in range(max_iter):
        K, G, scale = _panel_rules(evaluate, row, a, b)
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
        width = b - a
        row_width = np.zeros(n_rows)
        np.add.at(row_width, row, width)
        share = tol[row] * width / np.maximum(row_width[row], 1e-300)
        split = (~converged[row]) & (err > 0.5 * share)
        if not split.any() or row.size + split.sum() > max_panels or it == max_iter - 1:
            break
        keep = ~split
        np.add.at(done_I, row[keep], K[keep])
        np.add.at(done_E, row[keep], err[keep])
        for lst, arr in zip(kept, (row[keep], a[keep], b[keep])):
            lst.append(arr)
        mid = 0.5 * (a[split] + b[split])
        row = np.concatenate([row[split], row[split]])
        a, b = np.concatenate([a[split], mid]), np.concatenate([mid, b[split]])
    for lst, arr in zip(kept, (row, a, b)):
        lst.append(arr)
    panels = tuple(np.concatenate(lst) for lst in kept)
    return Quadrature(total_I, total_E, converged, panels)


def _panel_rules(evaluate, row, a, b):
    """The 15-point Kronrod and 7-point Gauss integrals of every panel, and QUADPACK's resasc."""
    half = 0.5 * (b - a)
    x = (0.5 * (a + b))[:, None] + half[:, None] * KRONROD_NODES[None, :]
    f = evaluate(np.repeat(row, 15), x.ravel()).reshape(row.size, 15, -1)
    K = np.einsum("pjk,j->pk", f, KRONROD_WEIGHTS) * half[:, None]
    G = np.einsum("pjk,j->pk", f, GAUSS_WEIGHTS) * half[:, None]
    mean = K / np.where(half == 0, 1.0, 2.0 * half)[:, None]
    resasc = np.einsum("pjk,j->pk", np.abs(f - mean[:, None, :]), KRONROD_WEIGHTS) * half[:, None]
    return K, G, resasc.max(axis=1)
