"""Symbolic equations of motion of the vehicle: wheels, bogie frames and a car body (SymPy).

Kinematics of variants notes sec. 3. Wheel ``i`` (unsprung mass ``M_i``) at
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

give ``M q'' + C q' + K q = -B dQ``; with ``exp(i w t)`` the dynamic stiffness
``D(w) = K + i w C - w^2 M`` and the wheel receptance ``H_v = B^T D^{-1} B``
(wheel ``z = -H_v dQ``; free wheels ``H_v = diag(-1/(w^2 M_i))``, model notes
sec. 6).

The numeric floor assembles the same matrices without SymPy
(:mod:`symbogie.numeric.vehicle`); the tests compare the two routes.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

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
        """``D(w) = K + i w C - w^2 M`` (variants notes sec. 3).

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
        """``H_v(w) = B^T D(w)^{-1} B``, the wheel block of ``D^{-1}`` [m/N] (variants notes sec. 3).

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
    """Derive the vehicle's equations of motion by Lagrange's equations (variants notes sec. 3).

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
        raise ValueError(f"vehicle: expected a Vehicle, got {vehicle!r}")
    nw = vehicle.n_wheels
    params: dict = {}

    def sym(name, value, **kw):
        s_ = sp.Symbol(name, positive=True, **kw) if value > 0 else sp.Symbol(name, real=True, **kw)
        params[s_] = sp.Float(value, 17) if not float(value).is_integer() else sp.Integer(int(value))
        return s_

    xs = [sp.Symbol(f"x_{i + 1}", real=True) for i in range(nw)]
    for s_, xv in zip(xs, vehicle.positions):
        params[s_] = sp.Float(xv, 17) if not float(xv).is_integer() else sp.Integer(int(xv))
    z = [sp.Function(f"z_{i + 1}", real=True)(t) for i in range(nw)]
    Mw = [sym(f"M_{i + 1}", m) for i, m in enumerate(vehicle.masses())]
    dQ = tuple(sp.Symbol(f"\\Delta Q_{i + 1}", real=True) for i in range(nw))
    coords = list(z)
    T = sum(sp.Rational(1, 2) * m * sp.diff(q, t) ** 2 for m, q in zip(Mw, z))
    V = sp.Integer(0)
    R = sp.Integer(0)
    centres, frame_z = [], []
    for b, bogie in enumerate(vehicle.bogies):
        n = b + 1
        zb = sp.Function(f"z_{{b{n}}}", real=True)(t)
        tb = sp.Function(f"\\theta_{{b{n}}}", real=True)(t)
        Mb = sym(f"M_{{b{n}}}", bogie.frame_mass)
        Jb = sym(f"J_{{b{n}}}", bogie.frame_pitch_inertia)
        kp = sym(f"k_{{p{n}}}", bogie.primary_stiffness)
        cp = sym(f"c_{{p{n}}}", bogie.primary_damping)
        xb = sum(xs[i] for i in bogie.wheels) / len(bogie.wheels)
        coords += [zb, tb]
        T += sp.Rational(1, 2) * (Mb * sp.diff(zb, t) ** 2 + Jb * sp.diff(tb, t) ** 2)
        for i in bogie.wheels:
            stretch = z[i] - (zb + tb * (xs[i] - xb))  # wheel below the frame point above it
            V += sp.Rational(1, 2) * kp * stretch**2
            R += sp.Rational(1, 2) * cp * sp.diff(stretch, t) ** 2
        centres.append(xb)
        frame_z.append(zb)
    if vehicle.body is not None:
        body = vehicle.body
        zc = sp.Function("z_c", real=True)(t)
        tc = sp.Function("\\theta_c", real=True)(t)
        Mc = sym("M_c", body.mass)
        Jc = sym("J_c", body.pitch_inertia)
        ks = sym("k_s", body.secondary_stiffness)
        cs = sym("c_s", body.secondary_damping)
        xc = sum(centres) / len(centres)
        coords += [zc, tc]
        T += sp.Rational(1, 2) * (Mc * sp.diff(zc, t) ** 2 + Jc * sp.diff(tc, t) ** 2)
        for xb, zb in zip(centres, frame_z):
            stretch = zb - (zc + tc * (xb - xc))
            V += sp.Rational(1, 2) * ks * stretch**2
            R += sp.Rational(1, 2) * cs * sp.diff(stretch, t) ** 2
    # generalized forces: -dQ_i on z_i (virtual work -sum dQ_i dz_i)
    Q = [-dQ[k] if k < nw else sp.Integer(0) for k in range(len(coords))]
    eqs = []
    for q, Qk in zip(coords, Q):
        qd = sp.diff(q, t)
        lhs = sp.diff(sp.diff(T, qd), t) - sp.diff(T, q) + sp.diff(V, q) + sp.diff(R, qd)
        eqs.append(sp.Eq(sp.expand(lhs), Qk))
    # coefficients of q'', q', q (the equations are linear in them)
    n = len(coords)
    acc = sp.symbols(f"a0:{n}")
    vel = sp.symbols(f"v0:{n}")
    pos = sp.symbols(f"u0:{n}")
    rep = {sp.diff(q, t, 2): a for q, a in zip(coords, acc)}
    rep_v = {sp.diff(q, t): v for q, v in zip(coords, vel)}
    rep_u = dict(zip(coords, pos))
    lin = [e.lhs.subs(rep).subs(rep_v).subs(rep_u) for e in eqs]
    M = sp.Matrix(n, n, lambda i, j: sp.expand(sp.diff(lin[i], acc[j])))
    C = sp.Matrix(n, n, lambda i, j: sp.expand(sp.diff(lin[i], vel[j])))
    K = sp.Matrix(n, n, lambda i, j: sp.expand(sp.diff(lin[i], pos[j])))
    return VehicleDerivation(vehicle, tuple(coords), dQ, params, T, V, R, tuple(eqs), M, C, K)
