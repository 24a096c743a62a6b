"""Mass, damping and stiffness matrices of the vehicle: free wheels, bogie frames, a car body.

Coordinates (docs/theory.md, :ref:`theory-vehicle-kinematics`), in the order of
:meth:`symbogie.model.vehicle.Vehicle.coordinate_names` when the vehicle has
bogies: the wheels ``z_i`` (leading first), then per bogie its bounce ``z_b`` and
pitch ``theta_b``, then the body's bounce ``z_c`` and pitch ``theta_c``; all
positive downward, pitch positive when the front (larger ``x``) goes down. A
primary spring-damper joins wheel ``i`` to the frame point above it,
``z_b + theta_b (x_i - x_b)``; a secondary spring-damper joins bogie centre
``z_b`` to the body point ``z_c + theta_c (x_b - x_c)``. With the relative
displacement ``d = e . q`` of each spring (``e`` its incidence vector)::

    K = sum k e e^T,   C = sum c e e^T,   M = diag(M_i, M_b, J_b, ..., M_c, J_c).

Free wheels (no bogie) are the diagonal ``M_i`` with ``K = C = 0``.
"""

from __future__ import annotations

import numpy as np

from ..model.vehicle import Vehicle

__all__ = ["vehicle_matrices"]


def vehicle_matrices(vehicle: Vehicle):
    """Vehicle mass, damping and stiffness matrices over all its coordinates.

    Implements the incidence form of the module docstring (docs/theory.md, :eq:`eq-vehicle`).

    Parameters
    ----------
    vehicle : Vehicle
        Wheels (``wheel_mass`` [kg], ``axle_spacing`` [m]) and, if present,
        ``bogies`` and ``body``.

    Returns
    -------
    M, C, K : ndarray, shape (n_c, n_c)
        [kg or kg m^2], [N s/m], [N/m]; the first ``n_wheels`` coordinates are the wheels.
    """
    nw = vehicle.n_wheels
    bogies = tuple(getattr(vehicle, "bogies", ()) or ())
    body = getattr(vehicle, "body", None)
    n = nw + 2 * len(bogies) + (2 if body is not None else 0)
    M = np.zeros((n, n))
    C = np.zeros((n, n))
    K = np.zeros((n, n))
    M[np.arange(nw), np.arange(nw)] = vehicle.masses
    x = vehicle.positions
    centres = []
    for b, bogie in enumerate(bogies):
        jb = nw + 2 * b
        M[jb, jb] = bogie.frame_mass
        M[jb + 1, jb + 1] = bogie.frame_pitch_inertia
        xb = sum(x[i] for i in bogie.wheels) / len(bogie.wheels)
        centres.append(xb)
        for i in bogie.wheels:
            e = np.zeros(n)
            e[i] = 1.0
            e[jb] = -1.0
            e[jb + 1] = -(x[i] - xb)
            K += bogie.primary_stiffness * np.outer(e, e)
            C += bogie.primary_damping * np.outer(e, e)
    if body is not None:
        jc = nw + 2 * len(bogies)
        M[jc, jc] = body.mass
        M[jc + 1, jc + 1] = body.pitch_inertia
        xc = sum(centres) / len(centres)
        for b, xb in enumerate(centres):
            e = np.zeros(n)
            e[nw + 2 * b] = 1.0
            e[jc] = -1.0
            e[jc + 1] = -(xb - xc)
            K += body.secondary_stiffness * np.outer(e, e)
            C += body.secondary_damping * np.outer(e, e)
    return M, C, K
