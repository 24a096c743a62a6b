"""Numbers that are zero within the method's error: poles of an undamped system on the real axis.

A pole ``p`` [Hz] of the coupled system is a zero of an eigenvalue ``mu_k(p)`` of ``A(2 pi p)``
(:func:`symbogie.analysis.bogie.system_matrix`). ``A`` is evaluated with a relative error of at
most ``eps ||A||`` (the receptance agrees with the mpmath reference to ``RECEPTANCE_RTOL`` of
``|G(0)|``, docs/limits.md), so by first-order eigenvalue perturbation the pole is certain only to

.. math::

    \\delta p = \\frac{\\varepsilon \\, \\lVert A(p) \\rVert_2 \\, \\kappa_k}{|\\mathrm d\\mu_k / \\mathrm dp|},
    \\qquad \\kappa_k = \\lVert y_k \\rVert \\lVert x_k \\rVert \\;(y_k^H x_k = 1),

with ``x_k``, ``y_k`` the right and left eigenvectors of ``mu_k``. An imaginary part smaller than
``delta p`` has no certain sign: :func:`zero_within_error` reports it as 0 (a real pole, damping
ratio 0) instead of a tiny negative value that would read as a growing mode.
"""

from __future__ import annotations

import numpy as np

from .bogie import system_matrix

__all__ = ["RECEPTANCE_RTOL", "pole_error_hz", "zero_within_error"]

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
