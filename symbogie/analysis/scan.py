"""The A(w) scan: sigma_min of the coupled system's matrix over a grid of frequencies, within the memory budget.

The contact forces solve ``A(w) dQ = -r`` (:func:`symbogie.analysis.frf.system_matrix`); the
poles of the coupled system are where ``A`` is singular. The smallest singular value
``sigma_min(A(2 pi p))`` on a grid of frequencies ``p`` [Hz] shows them: its local minima on
the real axis (near-axis poles) and those of ``sigma_min / sigma_max`` on a complex grid (poles
far from the axis) seed the search (:mod:`symbogie.analysis.pole_search`), and
``1 / sigma_min`` on the real axis is the gain of the peak test (:mod:`symbogie.analysis.peaks`).
A large scan is computed in pieces that fit the memory budget
(:data:`symbogie.numeric.limits.MEMORY_BUDGET_BYTES`), on up to two threads, with the same
values whatever the number of threads.
"""

from __future__ import annotations

import numpy as np

from ..model.vehicle import Model
from ..numeric.limits import MEMORY_BUDGET_BYTES
from ..numeric.parallel import IN_FLIGHT, map_pieces, pieces
from ..numeric.peaks import local_maxima
from .frf import system_matrix

__all__ = [
    "system_matrix_hz",
    "smin",
    "smin_at",
    "scan_bytes",
    "budget_rows",
    "scan_grid",
    "local_minima_1d",
    "local_minima_2d",
]


def system_matrix_hz(model: Model, p) -> np.ndarray:
    """``A(2 pi p)`` at complex frequencies ``p`` [Hz] (:func:`symbogie.analysis.frf.system_matrix`).

    Parameters
    ----------
    model : Model
        Track and vehicle.
    p : array_like of complex, shape (n,)
        Frequencies ``p = w / 2 pi`` [Hz].

    Returns
    -------
    complex ndarray, shape (n, n_wheels, n_wheels)
        ``A`` [m/N] at each frequency.
    """
    return system_matrix(model, 2.0 * np.pi * np.asarray(p, dtype=complex))


def smin(A: np.ndarray, normalise: bool = False) -> np.ndarray:
    """The smallest singular value of each matrix of a batch, or its ratio to the largest.

    Parameters
    ----------
    A : ndarray, shape (n, m, m)
        The matrices.
    normalise : bool, optional
        Return ``sigma_min / sigma_max`` instead of ``sigma_min``. Default False.

    Returns
    -------
    ndarray, shape (n,)
        ``sigma_min`` (in the unit of ``A``) or ``sigma_min / sigma_max`` [-].
    """
    sv = np.linalg.svd(A, compute_uv=False)
    return sv[:, -1] / sv[:, 0] if normalise else sv[:, -1]


def scan_bytes(n_wheels: int) -> float:
    """Bytes per complex frequency of a sigma_min scan with ``n_wheels`` wheels.

    ``A`` and ``G`` (16 n^2 each), their temporaries and the track roots (measured with
    tracemalloc: about 1 kB + 80 n^2).

    Parameters
    ----------
    n_wheels : int
        Wheels of the vehicle (``A`` is ``n_wheels x n_wheels``).

    Returns
    -------
    float
        ``1000 + 80 n_wheels^2`` [bytes].
    """
    return 1000.0 + 80.0 * n_wheels * n_wheels


def budget_rows(n_wheels: int) -> int:
    """Frequencies of one piece of a sigma_min scan: its share of the memory budget (one per piece in flight).

    Parameters
    ----------
    n_wheels : int
        Wheels of the vehicle.

    Returns
    -------
    int
        ``MEMORY_BUDGET_BYTES / (8 IN_FLIGHT scan_bytes(n_wheels))``, at least 64.
    """
    return max(64, int(MEMORY_BUDGET_BYTES / (8 * IN_FLIGHT * scan_bytes(n_wheels))))


def smin_at(model: Model, p, normalise: bool = False) -> np.ndarray:
    """``sigma_min(A(2 pi p))`` (or over ``sigma_max``) at frequencies ``p`` [Hz], in pieces within the budget.

    A large scan is split (:func:`symbogie.numeric.parallel.pieces`, by its size alone) and
    the pieces run on up to two threads: the values are the same with one thread or two.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    p : array_like of complex, shape (n,)
        Frequencies [Hz].
    normalise : bool, optional
        Return ``sigma_min / sigma_max`` [-] instead of ``sigma_min`` [m/N]. Default False.

    Returns
    -------
    ndarray, shape (n,)
        ``sigma_min(A(2 pi p))`` [m/N] (or the ratio).
    """
    p = np.asarray(p)
    nw = model.vehicle.n_wheels
    parts = pieces(p.size, budget_rows(nw), nw * nw)
    return np.concatenate(map_pieces(lambda s: smin(system_matrix_hz(model, p[s]), normalise), parts))


def scan_grid(fmin: float, fmax: float, df: float | None) -> np.ndarray:
    """The real-axis grid of a resonance search: ``fmin..fmax`` [Hz] at a spacing of at most ``df``.

    Parameters
    ----------
    fmin, fmax : float
        The band [Hz].
    df : float or None
        Largest spacing [Hz]; None is ``min(0.05, (fmax - fmin) / 2000)``.

    Returns
    -------
    ndarray
        Equally spaced frequencies [Hz] from ``fmin`` to ``fmax``.
    """
    if df is None:
        df = min(0.05, (fmax - fmin) / 2000.0)
    n = int(np.ceil((fmax - fmin) / df)) + 1
    return np.linspace(fmin, fmax, n)


def local_minima_1d(y: np.ndarray) -> np.ndarray:
    """Indices of the strict interior local minima of ``y`` (:func:`symbogie.numeric.peaks.local_maxima` of ``-y``).

    Parameters
    ----------
    y : array_like, shape (n,)
        Real samples.

    Returns
    -------
    int ndarray
        Indices, ascending.
    """
    return local_maxima(-np.asarray(y, dtype=float))


def local_minima_2d(g: np.ndarray):
    """Interior points of a 2-D grid below all eight neighbours.

    Parameters
    ----------
    g : ndarray, shape (m, n)
        Real samples.

    Returns
    -------
    i, j : int ndarray
        Row and column indices of the minima.
    """
    c = g[1:-1, 1:-1]
    ok = np.ones_like(c, dtype=bool)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di == 0 and dj == 0:
                continue
            ok &= c < g[1 + di : g.shape[0] - 1 + di, 1 + dj : g.shape[1] - 1 + dj]
    i, j = np.where(ok)
    return i + 1, j + 1
