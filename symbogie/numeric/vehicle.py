"""The vehicle's mass, damping and stiffness matrices and its wheel receptance, in NumPy.

Kinematics of docs/theory.md, :ref:`theory-vehicle-kinematics`. Coordinates ``u`` (the order of
:meth:`symbogie.model.vehicle.Vehicle.coordinate_names`): wheel displacements
``z_i``, then ``z_b, theta_b`` per bogie frame, then ``z_c, theta_c`` of the body;
positive downward. Each spring (stiffness ``k``, damper ``c``) stretches by
``e . u`` for a constant vector ``e``:

.. math::

    \\text{primary, wheel } i \\text{ in bogie } b: \\quad e\\cdot u = z_i - z_b - \\theta_b (x_i - x_b), \\qquad
    \\text{secondary, bogie } b: \\quad e\\cdot u = z_b - z_c - \\theta_c (x_b - x_c),

so ``T = 1/2 u_t^T M u_t`` with ``M = diag(M_i, M_b, J_b, M_c, J_c)``,
``V = 1/2 u^T K u``, ``R = 1/2 u_t^T C u_t`` with ``K = sum k e e^T``,
``C = sum c e e^T``, and Lagrange's equations give

.. math::

    M \\ddot u + C \\dot u + K u = -B\\,\\Delta Q, \\qquad
    D(\\omega) = K + i\\omega C - \\omega^2 M, \\qquad
    H_v(\\omega) = B^T D(\\omega)^{-1} B,

with ``B`` the (n_coordinates, n_wheels) selection of the wheel coordinates: the
contact force ``dQ_i`` (compression positive) pushes wheel ``i`` upward, and
the wheel displacement is ``z = -H_v dQ``. A free wheel has ``D = -w^2 M_i`` and
``H_v,ii = -1/(w^2 M_i)`` (``G_w,i`` of docs/theory.md, :eq:`eq-bogie`), which this module returns exactly.

The matrices are assembled here independently of SymPy
(:mod:`symbogie.symbolic.vehicle` derives them by Lagrange's equations; the
tests compare both).
"""

from __future__ import annotations

import numpy as np

from ..model.validate import InputTypeError
from ..model.vehicle import Vehicle

__all__ = [
    "matrices",
    "dynamic_stiffness",
    "wheel_receptance",
    "vehicle_response",
    "rigid_track_frequencies",
    "coupled_coordinates",
]


def _check(vehicle) -> Vehicle:
    if not isinstance(vehicle, Vehicle):
        raise InputTypeError(f"vehicle: expected a Vehicle, got {vehicle!r}")
    return vehicle


def _springs(vehicle: Vehicle):
    """``(e, k, c)`` per spring: the stretch vector over the coordinates, stiffness and damping."""
    n = vehicle.n_coordinates
    nw = vehicle.n_wheels
    x = vehicle.positions
    xb = vehicle.bogie_centres()
    out = []
    for b, bogie in enumerate(vehicle.bogies):
        zb, tb = nw + 2 * b, nw + 2 * b + 1
        for i in bogie.wheels:
            e = np.zeros(n)
            e[i] = 1.0
            e[zb] = -1.0
            e[tb] = -(x[i] - xb[b])
            out.append((e, bogie.primary_stiffness, bogie.primary_damping))
    if vehicle.body is not None:
        xc = vehicle.body_centre()
        zc, tc = n - 2, n - 1
        for b in range(len(vehicle.bogies)):
            e = np.zeros(n)
            e[nw + 2 * b] = 1.0
            e[zc] = -1.0
            e[tc] = -(xb[b] - xc)
            out.append((e, vehicle.body.secondary_stiffness, vehicle.body.secondary_damping))
    return out


def matrices(vehicle: Vehicle):
    """Mass, damping and stiffness matrices of the vehicle over all its coordinates.

    Assembled from the energies of docs/theory.md, :eq:`eq-vehicle-kinetic` and :eq:`eq-vehicle-potential`
    (module docstring):
    ``M = diag(M_i, M_b, J_b, ..., M_c, J_c)``, ``K = sum_springs k e e^T``,
    ``C = sum_springs c e e^T``.

    Parameters
    ----------
    vehicle : Vehicle
        Wheels, bogie frames and body.

    Returns
    -------
    M, C, K : float ndarray, shape (n_coordinates, n_coordinates)
        ``M`` [kg, kg m^2], ``C`` [N s/m, N s m/rad, ...], ``K`` [N/m, N m/rad, ...],
        symmetric, in the order of :meth:`Vehicle.coordinate_names`.

    Raises
    ------
    ValueError
        If ``vehicle`` is not a :class:`~symbogie.model.vehicle.Vehicle`.
    """
    _check(vehicle)
    n = vehicle.n_coordinates
    m = list(vehicle.masses)
    for bogie in vehicle.bogies:
        m += [bogie.frame_mass, bogie.frame_pitch_inertia]
    if vehicle.body is not None:
        m += [vehicle.body.mass, vehicle.body.pitch_inertia]
    M = np.diag(np.asarray(m, dtype=float))
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    for e, k, c in _springs(vehicle):
        ee = np.outer(e, e)
        K += k * ee
        C += c * ee
    return M, C, K


def coupled_coordinates(vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the sprung wheels and of all coordinates coupled to them.

    Parameters
    ----------
    vehicle : Vehicle
        Wheels, bogie frames and body.

    Returns
    -------
    wheels : int ndarray
        The wheels that sit in a bogie (ascending).
    coords : int ndarray
        Those wheels, then every frame and body coordinate: the block of ``D``
        that must be solved (free wheels are diagonal, ``-w^2 M_i``).
    """
    _check(vehicle)
    sprung = np.array(sorted(i for b in vehicle.bogies for i in b.wheels), dtype=int)
    rest = np.arange(vehicle.n_wheels, vehicle.n_coordinates, dtype=int)
    return sprung, np.concatenate([sprung, rest])


def dynamic_stiffness(vehicle: Vehicle, omega) -> np.ndarray:
    """``D(w) = K + i w C - w^2 M`` [N/m, ...] for each frequency, shape (n_omega, n_c, n_c).

    Parameters
    ----------
    vehicle : Vehicle
        Wheels, bogie frames and body.
    omega : complex or array_like of complex
        Angular frequencies ``w`` [rad/s], real or complex.

    Returns
    -------
    complex ndarray, shape (n_omega, n_coordinates, n_coordinates)
        The dynamic stiffness of docs/theory.md, :eq:`eq-dynamic-stiffness` (module docstring).
    """
    M, C, K = matrices(vehicle)
    w = np.atleast_1d(np.asarray(omega, dtype=complex))[:, None, None]
    return K[None] + 1j * w * C[None] - w**2 * M[None]


def wheel_receptance(vehicle: Vehicle, omega) -> np.ndarray:
    """The vehicle's wheel receptance ``H_v(w)`` [m/N], shape (n_omega, n_wheels, n_wheels).

    ``H_v = B^T D(w)^{-1} B``, the wheel block of ``D^{-1}`` (docs/theory.md, :eq:`eq-hv`):
    wheel ``z = -H_v dQ`` under contact forces ``dQ`` (compression positive).
    Free wheels (in no bogie) give ``-1/(w^2 M_i)`` on the diagonal exactly, as
    ``G_w,i`` of docs/theory.md, :eq:`eq-bogie`; the sprung block is solved in a batch.

    Parameters
    ----------
    vehicle : Vehicle
        Wheels, bogie frames and body.
    omega : complex or array_like of complex
        Angular frequencies ``w`` [rad/s], nonzero (a free vehicle has rigid-body
        modes at ``w = 0``); may be complex (poles of the coupled system).

    Returns
    -------
    complex ndarray, shape (n_omega, n_wheels, n_wheels)
        ``H_v(w)`` [m/N], symmetric.

    Raises
    ------
    ValueError
        If ``vehicle`` is not a Vehicle or an ``omega`` is zero or not finite.
    """
    _check(vehicle)
    w = np.atleast_1d(np.asarray(omega))
    bad = (w == 0) | ~np.isfinite(w)
    if bad.any():
        raise ValueError(f"omega: must be finite and nonzero, got {w[bad][0]!r}")
    w = w.astype(complex)
    nw = vehicle.n_wheels
    H = np.zeros((w.size, nw, nw), dtype=complex)
    M = np.asarray(vehicle.masses, dtype=float)
    idx = np.arange(nw)
    H[:, idx, idx] = -1.0 / (w[:, None] ** 2 * M[None, :])
    if not vehicle.bogies:
        return H
    sprung, coords = coupled_coordinates(vehicle)
    D = dynamic_stiffness(vehicle, w)[:, coords[:, None], coords[None, :]]
    ns = sprung.size
    rhs = np.zeros((w.size, coords.size, ns), dtype=complex)
    rhs[:, np.arange(ns), np.arange(ns)] = 1.0
    X = np.linalg.solve(D, rhs)
    H[:, sprung[:, None], sprung[None, :]] = X[:, :ns, :]
    return H


def vehicle_response(vehicle: Vehicle, omega, contact_force) -> np.ndarray:
    """All vehicle coordinates under given contact forces: ``u = -D(w)^{-1} B dQ``.

    Parameters
    ----------
    vehicle : Vehicle
        Wheels, bogie frames and body.
    omega : complex or array_like of complex
        Angular frequencies ``w`` [rad/s], nonzero, shape (n,).
    contact_force : array_like of complex, shape (n, n_wheels)
        ``dQ`` [N], compression positive.

    Returns
    -------
    complex ndarray, shape (n, n_coordinates)
        ``u`` [m, rad] in the order of :meth:`Vehicle.coordinate_names`
        (docs/theory.md, :eq:`eq-dynamic-stiffness`).

    Raises
    ------
    ValueError
        If an ``omega`` is zero or not finite, or ``contact_force`` has the wrong shape.
    """
    _check(vehicle)
    w = np.atleast_1d(np.asarray(omega)).astype(complex)
    if np.any((w == 0) | ~np.isfinite(w)):
        raise ValueError(f"omega: must be finite and nonzero, got {omega!r}")
    q = np.asarray(contact_force, dtype=complex).reshape(w.size, -1)
    if q.shape[1] != vehicle.n_wheels:
        raise ValueError(f"contact_force: expected shape ({w.size}, {vehicle.n_wheels}), got {q.shape}")
    f = np.zeros((w.size, vehicle.n_coordinates), dtype=complex)
    f[:, : vehicle.n_wheels] = -q
    return np.linalg.solve(dynamic_stiffness(vehicle, w), f[:, :, None])[:, :, 0]


def rigid_track_frequencies(vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequencies of the vehicle on a rigid track (every wheel held, ``z_i = 0``).

    The generalized eigenproblem ``K_rr phi = w^2 M_rr phi`` over the frame and
    body coordinates (docs/theory.md, :eq:`eq-rigid-track`), solved as the symmetric problem of
    ``M_rr^{-1/2} K_rr M_rr^{-1/2}`` (``M`` is diagonal).

    Parameters
    ----------
    vehicle : Vehicle
        Wheels, bogie frames and body.

    Returns
    -------
    frequency_hz : ndarray, shape (n_coordinates - n_wheels,)
        ``w / 2 pi`` [Hz], ascending.
    shapes : ndarray, shape (n_coordinates - n_wheels, n_coordinates - n_wheels)
        Mode shapes (columns, mass-normalised) over the frame and body coordinates.
    """
    M, _, K = matrices(vehicle)
    r = np.arange(vehicle.n_wheels, vehicle.n_coordinates)
    if r.size == 0:
        return np.zeros(0), np.zeros((0, 0))
    m = np.diag(M)[r]
    s = 1.0 / np.sqrt(m)
    lam, phi = np.linalg.eigh(s[:, None] * K[np.ix_(r, r)] * s[None, :])
    return np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * np.pi), s[:, None] * phi
