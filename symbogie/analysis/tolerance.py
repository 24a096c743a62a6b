"""Numbers that are zero within the method's error: poles of an undamped system on the real axis.

A pole ``p`` [Hz] of the coupled system is a zero of an eigenvalue ``mu_k(p)`` of ``A(2 pi p)``
(:func:`symbogie.analysis.frf.system_matrix`). ``A`` is evaluated with a relative error of at
most ``eps ||A||`` (the receptance agrees with the mpmath reference to ``RECEPTANCE_RTOL`` of
``|G(0)|``, docs/limits.md), so by first-order eigenvalue perturbation the pole is certain only to

.. math::

    \\delta p = \\frac{\\varepsilon \\, \\lVert A(p) \\rVert_2 \\, \\kappa_k}{|\\mathrm d\\mu_k / \\mathrm dp|},
    \\qquad \\kappa_k = \\lVert y_k \\rVert \\lVert x_k \\rVert \\;(y_k^H x_k = 1),

with ``x_k``, ``y_k`` the right and left eigenvectors of ``mu_k``. An imaginary part smaller than
``delta p`` has no certain sign: :func:`zero_within_error` reports it as 0 (a real pole, damping
ratio 0) instead of a tiny negative value that would read as a growing mode.

The module also bounds what a resonance search may cost: :func:`check_resonance_search` refuses up
front a band whose real-axis scan would not fit :data:`symbogie.numeric.limits.MEMORY_BUDGET_BYTES`,
with the estimate (instead of a ``MemoryError`` deep inside).
"""

from __future__ import annotations

import numpy as np

from ..model.validate import check_frequencies_max
from ..numeric.limits import MEMORY_BUDGET_BYTES, check_memory
from ..numeric.parallel import IN_FLIGHT
from .frf import system_matrix

__all__ = ["RECEPTANCE_RTOL", "pole_error_hz", "zero_within_error", "resonance_search_bytes", "check_resonance_search"]

#: Relative accuracy of the receptance, and so of ``A`` (measured against the mpmath reference).
RECEPTANCE_RTOL = 1e-10


def pole_error_hz(model, poles_hz, rtol: float = RECEPTANCE_RTOL) -> np.ndarray:
    """First-order error bound ``delta p`` [Hz] of each pole from the accuracy of ``A``.

    Parameters
    ----------
    model : Model
        Track and vehicle the poles belong to.
    poles_hz : array_like of complex
        Poles ``p = w / 2 pi`` [Hz], nonzero.
    rtol : float, optional
        Relative accuracy ``eps`` of ``A`` [-]. Default :data:`RECEPTANCE_RTOL`.

    Returns
    -------
    ndarray, shape (n_poles,)
        ``delta p = eps ||A||_2 kappa_k / |d mu_k / dp|`` [Hz] (module docstring), for the
        eigenvalue ``mu_k`` of ``A`` nearest zero; ``inf`` where the derivative vanishes.
    """
    p = np.atleast_1d(np.asarray(poles_hz, dtype=complex))
    if p.size == 0:
        return np.zeros(0)
    h = 1e-6 * np.maximum(np.abs(p), 1.0)
    A_all = system_matrix(model, 2.0 * np.pi * np.concatenate([p, p + h, p - h]))
    n = p.size
    A, dA = A_all[:n], (A_all[n : 2 * n] - A_all[2 * n :]) / (2.0 * h[:, None, None])
    mu, X = np.linalg.eig(A)
    Y = np.linalg.inv(X)  # rows: left eigenvectors with y_k^H x_k = 1
    k = np.argmin(np.abs(mu), axis=1)
    rows = np.arange(n)
    x = X[rows, :, k]
    y = Y[rows, k, :]
    dmu = np.einsum("ni,nij,nj->n", y, dA, x)
    kappa = np.linalg.norm(y, axis=1) * np.linalg.norm(x, axis=1)
    norm_A = np.linalg.norm(A, ord=2, axis=(1, 2))
    with np.errstate(divide="ignore"):
        return rtol * norm_A * kappa / np.abs(dmu)


def zero_within_error(model, poles_hz, rtol: float = RECEPTANCE_RTOL) -> np.ndarray:
    """The poles with every imaginary part below its error bound set to 0.

    Parameters
    ----------
    model : Model
        Track and vehicle the poles belong to.
    poles_hz : array_like of complex
        Poles ``p`` [Hz] (``Im p > 0`` decays).
    rtol : float, optional
        Relative accuracy of ``A`` [-] (:func:`pole_error_hz`).

    Returns
    -------
    complex ndarray
        A copy of ``poles_hz`` with ``Im p = 0`` where ``|Im p| <= delta p``; the real parts and
        the other poles unchanged.
    """
    p = np.array(np.atleast_1d(poles_hz), dtype=complex)
    if p.size == 0:
        return p
    err = pole_error_hz(model, p, rtol)
    small = np.abs(p.imag) <= err
    p[small] = p[small].real
    return p


def resonance_search_bytes(model, fmin: float, fmax: float, df: float | None = None) -> float:
    """Estimated peak memory [bytes] of :func:`symbogie.analysis.resonance.resonances` over ``fmin..fmax`` [Hz].

    The search scans the real axis at ``df = min(0.05, (fmax - fmin) / 2000)`` Hz (its default),
    in pieces of at most ``MEMORY_BUDGET_BYTES / (24 (1000 + 80 n^2))`` frequencies (at least 64),
    three at a time (two of the scan and one of the count beside it, :mod:`symbogie.numeric.parallel`);
    each sample of a piece holds
    the track roots and the ``n x n`` system matrix: about
    ``1000 + 50 n^2`` bytes, doubled for the temporaries (measured with :mod:`tracemalloc`: 1.5 kB
    per sample for 3 wheels, 2.8 kB for 6), and the whole scan keeps about 48 bytes per
    frequency (the grid, ``sigma_min`` and the local-minimum masks).

    Parameters
    ----------
    model : Model
        The model (its number of wheels ``n``).
    fmin, fmax : float
        The band [Hz].
    df : float, optional
        Spacing of the real-axis scan [Hz]; default as the search.

    Returns
    -------
    float
        Bytes.
    """
    n = model.vehicle.n_wheels
    if df is None:
        df = min(0.05, (fmax - fmin) / 2000.0)
    n_f = (fmax - fmin) / df + 1.0
    per = (1000.0 + 50.0 * n * n) * 2.0
    piece = max(64.0, MEMORY_BUDGET_BYTES / (8.0 * IN_FLIGHT * (1000.0 + 80.0 * n * n)))  # as resonance's scans
    # the scan's result (sigma_min per frequency, 8 bytes, and the grid) is whole; A is built in pieces
    return n_f * 48.0 + min(n_f, IN_FLIGHT * piece) * per


def check_resonance_search(model, fmin: float, fmax: float, df: float | None = None, name: str = "fmax") -> None:
    """Refuse up front a resonance search that would not fit the memory budget, or beyond the valid frequencies.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    fmin, fmax : float
        The band [Hz], ``0 < fmin < fmax``.
    df : float, optional
        Spacing of the real-axis scan [Hz].
    name : str, optional
        The argument or flag named in the message (``'fmax'``, ``'--fmax'``).

    Raises
    ------
    ValueError
        ``"<name>: a resonance search over <fmin>-<fmax> Hz (<n> wheels) needs about <GB> GB of
        memory, more than the budget of 256 MiB; narrow the band to at most <W> Hz"``, or
        ``fmax`` beyond :data:`symbogie.model.validate.FREQUENCY_MAX_HZ`.
    """
    n = model.vehicle.n_wheels
    step = 0.05 if df is None else df  # the scan's spacing of a wide band
    fixed = resonance_search_bytes(model, 0.0, 1e9 * step, step) - (1e9 + 1.0) * 48.0  # the chunk's share
    widest = max(0.0, (MEMORY_BUDGET_BYTES - fixed) / 48.0 - 1.0) * step
    check_memory(
        name,
        resonance_search_bytes(model, fmin, fmax, df),
        f"a resonance search over {fmin:g}-{fmax:g} Hz ({n} wheels)",
        hint=f"narrow the band to at most {widest:.4g} Hz",
    )
    check_frequencies_max(name, fmax)
