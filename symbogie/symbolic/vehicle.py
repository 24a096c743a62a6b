"""Symbolic equations of motion of the vehicle: wheels, bogie frames and a car body (SymPy).

Kinematics of docs/theory.md, :ref:`theory-vehicle-kinematics`. Wheel ``i`` (unsprung mass ``M_i``) at
``x_i = -a_i``; bogie ``b`` with centre ``x_b`` (mean of its wheels' ``x_i``), frame
bounce ``z_b`` and pitch ``theta_b``, so that the frame point above wheel ``i``
moves ``z_b + theta_b (x_i - x_b)``; a body with centre ``x_c`` (mean of the
``x_b``), bounce ``z_c`` and pitch ``theta_c``, whose point above bogie ``b`` moves
``z_c + theta_c (x_b - x_c)``. Displacements positive downward. Energies

.. math::

    T = \\tfrac12 \\sum_i M_i \\dot z_i^2 + \\tfrac12 \\sum_b (M_b \\dot z_b^2 + J_b \\dot\\theta_b^2)
        + \\tfrac12 (M_c \\dot z_c^2 + J_c \\dot\\theta_c^2),

    V = \\tfrac12 \\sum_b \\sum_{i \\in b} k_{p} (z_i - z_b - \\theta_b (x_i - x_b))^2
        + \\tfrac12 \\sum_b k_{s} (z_b - z_c - \\theta_c (x_b - x_c))^2,

and the dissipation function ``R`` of the same form with ``c_p``, ``c_s`` and
velocities. The contact force ``dQ_i`` (compression positive) pushes wheel ``i``
up: its generalized force is ``-dQ_i`` on ``z_i``. Lagrange's equations

.. math::

    \\frac{d}{dt}\\frac{\\partial T}{\\partial \\dot q_k} - \\frac{\\partial T}{\\partial q_k}
    + \\frac{\\partial V}{\\partial q_k} + \\frac{\\partial R}{\\partial \\dot q_k} = Q_k

give ``M q'' + C q' + K q = -B dQ``: ``T`` is quadratic in the velocities with
constant coefficients and ``V``, ``R`` are quadratic, so ``M``, ``C``, ``K`` are the
Hessians of ``T``, ``R`` and ``V``; with ``exp(i w t)`` the dynamic stiffness
``D(w) = K + i w C - w^2 M`` and the wheel receptance ``H_v = B^T D^{-1} B``
(wheel ``z = -H_v dQ``; free wheels ``H_v = diag(-1/(w^2 M_i))``, ``G_w,i`` of docs/theory.md,
:eq:`eq-bogie`).

The numeric floor assembles the same matrices without SymPy
(:mod:`symbogie.numeric.vehicle`); the tests compare the two routes.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..model.validate import InputTypeError
from ..model.vehicle import Vehicle

__all__ = ["VehicleDerivation", "derive_vehicle", "t", "omega"]

t = sp.Symbol("t", real=True)
omega = sp.Symbol("omega")


@dataclass(frozen=True)
class VehicleDerivation:
    """The vehicle's derivation: coordinates, energies, Lagrange equations and matrices.

    Attributes
    ----------
    vehicle : Vehicle
        The vehicle derived.
    coordinates : tuple of sympy.Expr
        ``z_i(t)``, then ``z_b(t), theta_b(t)`` per bogie, then ``z_c(t), theta_c(t)``.
    contact_forces : tuple of sympy.Symbol
        ``dQ_i`` [N], one per wheel.
    parameters : dict
        ``{symbol: value}``: masses [kg], inertias [kg m^2], stiffnesses [N/m],
        dampings [N s/m] and wheel positions ``x_i`` [m] of ``vehicle``.
    kinetic, potential, dissipation : sympy.Expr
        ``T``, ``V`` and Rayleigh's ``R``.
    equations : tuple of sympy.Eq
        Lagrange's equations, one per coordinate.
    M, C, K : sympy.Matrix
        Mass, damping and stiffness matrices (coefficients of ``q''``, ``q'``,
        ``q`` in the equations).
    """

    vehicle: Vehicle
    coordinates: tuple
    contact_forces: tuple
    parameters: dict
    kinetic: sp.Expr
    potential: sp.Expr
    dissipation: sp.Expr
    equations: tuple
    M: sp.Matrix
    C: sp.Matrix
    K: sp.Matrix

    def dynamic_stiffness(self, w=omega) -> sp.Matrix:
        """``D(w) = K + i w C - w^2 M`` (docs/theory.md, :eq:`eq-dynamic-stiffness`).

        Parameters
        ----------
        w : sympy.Expr or complex, optional
            Angular frequency ``w`` [rad/s]; default the symbol ``omega``.

        Returns
        -------
        sympy.Matrix
            ``D``, symbolic in the parameters.
        """
        return self.K + sp.I * w * self.C - w**2 * self.M

    def wheel_receptance(self, w=omega, numeric: bool = False) -> sp.Matrix:
        """``H_v(w) = B^T D(w)^{-1} B``, the wheel block of ``D^{-1}`` [m/N] (docs/theory.md, :eq:`eq-hv`).

        Parameters
        ----------
        w : sympy.Expr or complex, optional
            Angular frequency ``w`` [rad/s]; default the symbol ``omega``.
        numeric : bool, optional
            Substitute the vehicle's parameter values first (default False:
            symbolic in the parameters; fine for a few coordinates, slow for many).

        Returns
        -------
        sympy.Matrix, shape (n_wheels, n_wheels)
            ``H_v``; wheel displacement ``z = -H_v dQ``.
        """
        nw = self.vehicle.n_wheels
        D = self.dynamic_stiffness(w)
        if numeric and D.subs(self.parameters).free_symbols == set():
            # all numbers: solve in mpmath at 30 digits (SymPy's exact LU swells on complex floats)
            import mpmath

            with mpmath.workdps(30):
                Dm = mpmath.matrix(D.subs(self.parameters).evalf(30).tolist())
                cols = []
                for i in range(nw):
                    e = mpmath.matrix(D.shape[0], 1)
                    e[i] = 1
                    cols.append(mpmath.lu_solve(Dm, e))
                rows = [[sp.Float(cols[j][i].real, 30) + sp.I * sp.Float(cols[j][i].imag, 30) for j in range(nw)]
                        for i in range(nw)]
            return sp.Matrix(rows)
        if numeric:
            D = D.subs(self.parameters)
        B = sp.zeros(D.shape[0], nw)
        for i in range(nw):
            B[i, i] = 1
        X = D.LUsolve(B)
        return sp.Matrix(X[:nw, :])

    def numeric_matrices(self):
        """``M, C, K`` with the vehicle's values substituted, as nested lists of floats.

        Returns
        -------
        tuple of list of list of float
            ``M`` [kg, kg m^2], ``C`` [N s/m, ...], ``K`` [N/m, ...].
        """
        out = []
        for A in (self.M, self.C, self.K):
            B = A.subs(self.parameters)
            out.append([[float(B[i, j]) for j in range(B.shape[1])] for i in range(B.shape[0])])
        return tuple(out)

    def latex(self) -> str:
        """A LaTeX fragment: kinematics, energies, Lagrange's equations and ``M``, ``C``, ``K``."""
        parts = [r"\textbf{Coordinates: } " + sp.latex(sp.Matrix(self.coordinates).T)]
        parts += [r"\textbf{Kinetic energy:}", "T = " + sp.latex(self.kinetic)]
        parts += [r"\textbf{Potential energy:}", "V = " + sp.latex(self.potential)]
        parts += [r"\textbf{Dissipation function:}", "R = " + sp.latex(self.dissipation)]
        parts += [r"\textbf{Equations of motion (Lagrange):}"]
        parts += [sp.latex(e) for e in self.equations]
        parts += [r"\textbf{Matrices:}"]
        parts += [f"{n} = " + sp.latex(A) for n, A in (("M", self.M), ("C", self.C), ("K", self.K))]
        parts += [r"\textbf{Wheel receptance:}", r"H_v(\omega) = B^T \left(K + i\omega C - \omega^2 M\right)^{-1} B"]
        return "\n\n".join(parts)


def derive_vehicle(vehicle: Vehicle) -> VehicleDerivation:
    """Derive the vehicle's equations of motion by Lagrange's equations (docs/theory.md, :eq:`eq-vehicle`).

    Parameters
    ----------
    vehicle : Vehicle
        Wheels, bogie frames and body (free wheels when it has no bogies).

    Returns
    -------
    VehicleDerivation
        Energies, equations and the matrices ``M``, ``C``, ``K`` over
        :meth:`~symbogie.model.vehicle.Vehicle.coordinate_names`.

    Raises
    ------
    ValueError
        If ``vehicle`` is not a :class:`~symbogie.model.vehicle.Vehicle`.
    """
    if not isinstance(vehicle, Vehicle):
        raise InputTypeError(f"vehicle: expected a Vehicle, got {vehicle!r}")
    nw = vehicle.n_wheels
    params: dict = {}

    def sym(name, value, **kw):
        s_ = sp.Symbol(name, positive=True, **kw) if value > 0 else sp.Symbol(name, real=True, **kw)
        params[s_] = sp.Float(value, 17) if not float(value).is_integer() else sp.Integer(int(value))
        return s_

    xs = [sp.Symbol(f"x_{i + 1}", real=True) for i in range(nw)]
    for s_, xv in zip(xs, vehicle.positions):
        params[s_] = sp.Float(xv, 17) if not float(xv).is_integer() else sp.Integer(int(xv))
    names = [f"z_{{{i + 1}}}" for i in range(nw)]
    for b in range(len(vehicle.bogies)):
        names += [f"z_{{b{b + 1}}}", f"\\theta_{{b{b + 1}}}"]
    if vehicle.body is not None:
        names += ["z_{c}", "\\theta_{c}"]
    q = [sp.Symbol(n, real=True) for n in names]  # displacements
    qd = [sp.Symbol(f"\\dot{{{n}}}", real=True) for n in names]  # velocities
    Mw = [sym(f"M_{i + 1}", m) for i, m in enumerate(vehicle.masses)]
    dQ = tuple(sp.Symbol(f"\\Delta Q_{i + 1}", real=True) for i in range(nw))
    T = sum(sp.Rational(1, 2) * m * qd[i] ** 2 for i, m in enumerate(Mw))
    V = sp.Integer(0)
    R = sp.Integer(0)
    centres = []
    for b, bogie in enumerate(vehicle.bogies):
        n = b + 1
        kb, kt = nw + 2 * b, nw + 2 * b + 1
        Mb = sym(f"M_{{b{n}}}", bogie.frame_mass)
        Jb = sym(f"J_{{b{n}}}", bogie.frame_pitch_inertia)
        kp = sym(f"k_{{p{n}}}", bogie.primary_stiffness)
        cp = sym(f"c_{{p{n}}}", bogie.primary_damping)
        xb = sum(xs[i] for i in bogie.wheels) / len(bogie.wheels)
        T += sp.Rational(1, 2) * (Mb * qd[kb] ** 2 + Jb * qd[kt] ** 2)
        for i in bogie.wheels:  # wheel i below the frame point above it
            V += sp.Rational(1, 2) * kp * (q[i] - (q[kb] + q[kt] * (xs[i] - xb))) ** 2
            R += sp.Rational(1, 2) * cp * (qd[i] - (qd[kb] + qd[kt] * (xs[i] - xb))) ** 2
        centres.append(xb)
    if vehicle.body is not None:
        body = vehicle.body
        kc, kt = len(q) - 2, len(q) - 1
        Mc = sym("M_c", body.mass)
        Jc = sym("J_c", body.pitch_inertia)
        ks = sym("k_s", body.secondary_stiffness)
        cs = sym("c_s", body.secondary_damping)
        xc = sum(centres) / len(centres)
        T += sp.Rational(1, 2) * (Mc * qd[kc] ** 2 + Jc * qd[kt] ** 2)
        for b, xb in enumerate(centres):
            kb = nw + 2 * b
            V += sp.Rational(1, 2) * ks * (q[kb] - (q[kc] + q[kt] * (xb - xc))) ** 2
            R += sp.Rational(1, 2) * cs * (qd[kb] - (qd[kc] + qd[kt] * (xb - xc))) ** 2
    # Lagrange: T = T(qd) with constant coefficients, so d/dt dT/dqd_k = sum_l d2T/dqd_k dqd_l qdd_l,
    # dT/dq_k = 0, and dV/dq_k, dR/dqd_k are linear: the matrices are the Hessians
    n = len(q)
    M = sp.Matrix(n, n, lambda i, j: sp.expand(sp.diff(T, qd[i], qd[j])))
    C = sp.Matrix(n, n, lambda i, j: sp.expand(sp.diff(R, qd[i], qd[j])))
    K = sp.Matrix(n, n, lambda i, j: sp.expand(sp.diff(V, q[i], q[j])))
    # the equations, in functions of t for display
    funcs = [sp.Function(nm, real=True)(t) for nm in names]
    Q = [-dQ[k] if k < nw else sp.Integer(0) for k in range(n)]
    eqs = []
    for k in range(n):
        lhs = sum(
            M[k, j] * sp.Derivative(funcs[j], (t, 2)) + C[k, j] * sp.Derivative(funcs[j], t) + K[k, j] * funcs[j]
            for j in range(n)
            if M[k, j] != 0 or C[k, j] != 0 or K[k, j] != 0
        )
        eqs.append(sp.Eq(lhs, Q[k]))
    return VehicleDerivation(vehicle, tuple(funcs), dQ, params, T, V, R, tuple(eqs), M, C, K)
