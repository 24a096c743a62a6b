"""Interior local maxima of a sampled curve: the one peak finder of the package.

FRF peaks (:func:`symbogie.analysis.peaks.frf_peaks`), the peaks of the gain
``1/sigma_min(A)`` that decide whether a pole shows, the minima of ``sigma_min`` that seed the
pole search (``local_maxima(-y)``), the shoulders of the dispersion branches
(:mod:`symbogie.numeric.wavenumber`) and the widgets all use :func:`local_maxima`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["local_maxima"]


def local_maxima(values) -> np.ndarray:
    """Indices ``i`` of the interior local maxima of a sampled curve: ``y[i-1] < y[i] >= y[i+1]``.

    Parameters
    ----------
    values : array_like, shape (n,)
        Samples of a real curve (NaN samples are never maxima, nor neighbours that make one).

    Returns
    -------
    ndarray of int
        Ascending indices in ``1 .. n - 2``; a plateau counts once, at its first sample.

    Raises
    ------
    ValueError
        If ``values`` is not one-dimensional.
    """
    y = np.asarray(values, dtype=float)
    if y.ndim != 1:
        raise ValueError(f"values: expected a 1-D array, got shape {y.shape}")
    return np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:])) + 1
