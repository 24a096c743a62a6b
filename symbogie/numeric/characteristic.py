"""The characteristic polynomial of a track: coefficient arrays from its kernel, its static degree, the Roots type.

Shared by :mod:`symbogie.numeric.green` (which finds the roots and builds the receptance)
and :mod:`symbogie.numeric.precision` (which recomputes the rows double precision cannot
carry). ``P(lambda) = det L(lambda; w, V)`` and the rail cofactor ``N(lambda)`` of the
moving-frame operator (docs/theory.md, the residue form) come from the track's generated
kernel (:func:`symbogie.numeric.kernels.kernel_for`) as coefficient arrays, one row per
frequency.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.track import Track
from .kernels import kernel_for

__all__ = ["Roots", "coefficient_arrays", "static_degree"]


@dataclass(frozen=True)
class Roots:
    """Roots of ``P`` and their residues for a batch of frequencies.

    Attributes
    ----------
    omega : ndarray, shape (n,)
        Circular frequencies [rad/s].
    speed : float
        ``V`` [m/s].
    lam : complex ndarray, shape (n, d)
        Roots ``lambda_j`` [1/m].
    residue : complex ndarray, shape (n, d)
        ``N(lambda_j) / P'(lambda_j)`` [m/N].
    left : bool ndarray, shape (n, d)
        True for the roots that build ``G`` ahead of the load, ``s >= 0``
        (``Re lambda < 0`` when damped); the others build it behind.
    on_axis : bool ndarray, shape (n, d)
        Roots whose side was decided by limiting absorption.
    fallback : bool ndarray, shape (n,), optional
        Frequencies whose roots came from the robust eigenvalue path rather
        than the certified fast path (:mod:`symbogie.numeric.roots`). Diagnostic only.
    """

    omega: np.ndarray
    speed: float
    lam: np.ndarray
    residue: np.ndarray
    left: np.ndarray
    on_axis: np.ndarray
    fallback: np.ndarray | None = None


def coefficient_arrays(track: Track, omega: np.ndarray, speed: float):
    """Coefficients of ``P``, ``N`` and ``dP/domega`` from the track's generated kernel.

    Parameters
    ----------
    track : Track or CustomTrack
        The track (any variant).
    omega : ndarray, shape (n,)
        Circular frequencies [rad/s], real or complex.
    speed : float
        ``V`` [m/s].

    Returns
    -------
    P, N, dP_domega : complex ndarray, each (n, degree + 1)
        Descending powers of ``lambda`` (docs/theory.md, :eq:`eq-P`, :eq:`eq-N` and :eq:`eq-drift`).
    """
    kernel = kernel_for(track)
    P, N, dP = kernel.coefficients(omega, speed, *track.parameter_values())
    return P.T, N.T, dP.T


def static_degree(track) -> int:
    """Degree of ``P`` at ``V = 0``: the number of near roots (the rest run off to infinity as ``V -> 0``).

    Parameters
    ----------
    track : Track or CustomTrack
        The track.

    Returns
    -------
    int
        ``DEGREE_P_STATIC`` of its kernel (4 for a plain Euler-Bernoulli chain).
    """
    return int(getattr(kernel_for(track), "DEGREE_P_STATIC", 4))
