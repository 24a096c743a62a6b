"""Finite elements of a finite stretch of track in the fixed frame.

The rail and every mass layer of the chain are continuous fields on one uniform
mesh of ``n_elements`` elements of length ``h`` [m], nodes at ``x'_n = x0 + n h``.
Each field has two degrees of freedom per node:

- an Euler-Bernoulli field (the rail, a mass layer, a slab): the value ``u`` and
  its slope ``u'``, Hermite cubic shape functions;
- a Timoshenko rail (``track.rail.kind == 'timoshenko'``): the deflection ``w``
  and the cross-section rotation ``psi``, with the interdependent interpolation
  of Friedman & Kosmatka (1993), exact for the static beam, free of shear
  locking, and equal to the Hermite cubic for ``kGA -> inf``
  (``phi = 12 EI / (kGA h^2) -> 0``).

Consistent matrices from the energies of the fixed-frame equations (docs/timedomain.md,
:eq:`eq-td-energies` and :eq:`eq-td-layer-energies`; all integrals by 6-point Gauss quadrature, exact for these
polynomials)::

    rail     T = 1/2 int m1 w_t^2 [+ rhoI psi_t^2],
             U = 1/2 int EI w''^2 + N_a w'^2        (Euler-Bernoulli)
             U = 1/2 int EI psi'^2 + kGA (w' - psi)^2 + N_a w'^2   (Timoshenko)
    spring j U = 1/2 int kj du^2 + Gj du'^2,   R = 1/2 int cj du_t^2,   du = u_above - u_below
    mass j   T = 1/2 int mj u_t^2,   U = 1/2 int EIj u''^2

(``R`` the Rayleigh dissipation function). The ends are free; optional damped
extensions (absorbers) add a mass-proportional damping ``eta(x) m`` that grows as
``eta_max s^2`` over the last ``absorber_length`` metres (``s`` from 0 to 1
towards the end), so that waves leaving the loaded stretch are not reflected.

Only :mod:`symbogie.model` is used: nothing here shares a formula with the
moving-frame residue form (the time domain is its independent check).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..model.track import Mass, Spring, Track

__all__ = ["TrackMesh", "assemble", "hermite", "timoshenko_shape", "rail_element_matrices", "rail_damping_rate"]

#: 6-point Gauss-Legendre rule on [0, 1] (exact for polynomials of degree 11).
_GX, _GW = np.polynomial.legendre.leggauss(6)
GAUSS_POINTS = 0.5 * (_GX + 1.0)
GAUSS_WEIGHTS = 0.5 * _GW


def hermite(xi, h: float):
    """Hermite cubic shape functions of a beam element and their x-derivatives.

    Element DOFs ``(u_0, u'_0, u_1, u'_1)``, ``xi = (x - x_0) / h`` in [0, 1]:
    ``H1 = 1 - 3 xi^2 + 2 xi^3``, ``H2 = h (xi - 2 xi^2 + xi^3)``,
    ``H3 = 3 xi^2 - 2 xi^3``, ``H4 = h (xi^3 - xi^2)``.

    Parameters
    ----------
    xi : array_like
        Local coordinates in [0, 1] [-].
    h : float
        Element length [m].

    Returns
    -------
    N, dN, d2N : ndarray, shape (len(xi), 4)
        Values, first and second derivatives d/dx [1/m], [1/m^2].
    """
    xi = np.atleast_1d(np.asarray(xi, dtype=float))
    N = np.stack([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3,
                  h * (xi**3 - xi**2)], axis=-1)
    dN = np.stack([(-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2, (6 * xi - 6 * xi**2) / h,
                   3 * xi**2 - 2 * xi], axis=-1)
    d2N = np.stack([(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h, (6 - 12 * xi) / h**2, (6 * xi - 2) / h], axis=-1)
    return N, dN, d2N


def timoshenko_shape(xi, h: float, phi: float):
    """Interdependent (Friedman-Kosmatka) shape functions of a Timoshenko beam element.

    Element DOFs ``(w_0, psi_0, w_1, psi_1)``, ``phi = 12 EI / (kGA h^2)``:
    ``w = Nw . d``, ``psi = Np . d`` with (Friedman & Kosmatka 1993)
    ``Nw1 = (2 xi^3 - 3 xi^2 - phi xi + 1 + phi) / (1 + phi)``,
    ``Nw2 = h (xi^3 - (2 + phi/2) xi^2 + (1 + phi/2) xi) / (1 + phi)``,
    ``Np1 = 6 (xi^2 - xi) / ((1 + phi) h)``,
    ``Np2 = (3 xi^2 - (4 + phi) xi + 1 + phi) / (1 + phi)`` and the mirrored
    ``Nw3, Nw4, Np3, Np4``; the shear strain ``w' - psi`` is constant in an
    element, and ``phi = 0`` gives the Hermite cubic with ``psi = w'``.

    Parameters
    ----------
    xi : array_like
        Local coordinates in [0, 1] [-].
    h : float
        Element length [m].
    phi : float
        Shear parameter ``12 EI / (kGA h^2)`` [-], >= 0.

    Returns
    -------
    Nw, dNw, Np, dNp : ndarray, shape (len(xi), 4)
        Deflection functions, their x-derivative [1/m], rotation functions [1/m
        for the displacement DOFs] and their x-derivative.
    """
    xi = np.atleast_1d(np.asarray(xi, dtype=float))
    c = 1.0 / (1.0 + phi)
    Nw = c * np.stack([2 * xi**3 - 3 * xi**2 - phi * xi + 1 + phi,
                       h * (xi**3 - (2 + phi / 2) * xi**2 + (1 + phi / 2) * xi),
                       -2 * xi**3 + 3 * xi**2 + phi * xi,
                       h * (xi**3 - (1 - phi / 2) * xi**2 - (phi / 2) * xi)], axis=-1)
    dNw = c * np.stack([(6 * xi**2 - 6 * xi - phi) / h,
                        3 * xi**2 - (4 + phi) * xi + (1 + phi / 2),
                        (-6 * xi**2 + 6 * xi + phi) / h,
                        3 * xi**2 - (2 - phi) * xi - phi / 2], axis=-1)
    Np = c * np.stack([6 * (xi**2 - xi) / h, 3 * xi**2 - (4 + phi) * xi + 1 + phi,
                       -6 * (xi**2 - xi) / h, 3 * xi**2 - (2 - phi) * xi], axis=-1)
    dNp = c * np.stack([6 * (2 * xi - 1) / h**2, (6 * xi - (4 + phi)) / h,
                        -6 * (2 * xi - 1) / h**2, (6 * xi - (2 - phi)) / h], axis=-1)
    return Nw, dNw, Np, dNp


@dataclass(frozen=True)
class TrackMesh:
    """The finite-element model of a finite stretch of track: mesh, DOF numbering, sparse matrices.

    Build it with :func:`assemble`. DOF ``2 (n n_fields + f) + d`` is DOF ``d``
    (0 value, 1 slope or rotation) of field ``f`` (0 the rail, ``j`` the
    ``j``-th mass layer from the top) at node ``n``: node-major, so the matrices
    are banded.

    Attributes
    ----------
    track : Track
        The track discretised.
    x0 : float
        Fixed-frame position of node 0 [m].
    element_length : float
        ``h`` [m].
    n_elements : int
        Number of elements.
    n_fields : int
        Rail plus mass layers.
    mass, damping, stiffness : scipy.sparse.csr_matrix
        ``M`` [kg], ``C`` [N s/m], ``K`` [N/m] (in the units of the DOFs).
    absorber_length : float
        Length of each damped end extension [m] (0: none).
    """

    track: Track
    x0: float
    element_length: float
    n_elements: int
    n_fields: int
    mass: object
    damping: object
    stiffness: object
    absorber_length: float = 0.0

    @property
    def n_dofs(self) -> int:
        """Total number of track DOFs, ``2 n_fields (n_elements + 1)``."""
        return 2 * self.n_fields * (self.n_elements + 1)

    @property
    def x_end(self) -> float:
        """Fixed-frame position of the last node [m]."""
        return self.x0 + self.n_elements * self.element_length

    @property
    def nodes(self) -> np.ndarray:
        """Node positions ``x'_n`` [m]."""
        return self.x0 + self.element_length * np.arange(self.n_elements + 1)

    @property
    def rail_value_dofs(self) -> np.ndarray:
        """Indices of the rail's value DOFs (the deflection ``w``) at the nodes, node 0 first."""
        return self.rail_dof(np.arange(self.n_elements + 1))

    def element_dofs(self, element: int, field: int = 0) -> np.ndarray:
        """Global indices of the four DOFs of ``field`` in ``element``.

        Parameters
        ----------
        element : int
            Element index, 0 <= element < n_elements.
        field : int
            0 the rail, ``j`` the ``j``-th mass layer.

        Returns
        -------
        ndarray of int, shape (4,)
            ``(value_0, slope_0, value_1, slope_1)``.
        """
        a = 2 * (element * self.n_fields + field)
        b = 2 * ((element + 1) * self.n_fields + field)
        return np.array([a, a + 1, b, b + 1])

    def rail_dof(self, node):
        """Index of the rail's value DOF ``w`` at ``node`` (the rotation or slope is the next one).

        Parameters
        ----------
        node : int or array_like of int
            Node indices, 0 <= node <= n_elements.

        Returns
        -------
        int or ndarray of int
            ``2 n_fields node`` (node-major numbering).
        """
        return 2 * (node * self.n_fields)

    def rail_shape(self, x):
        """Where the rail deflection at fixed positions ``x`` comes from: ``w(x) = sum N_k u[dof_k]``.

        Parameters
        ----------
        x : array_like
            Fixed-frame positions [m], inside the mesh.

        Returns
        -------
        dofs : ndarray of int, shape (len(x), 4)
            Rail DOFs of the element holding each point.
        N : ndarray, shape (len(x), 4)
            Rail deflection shape functions at the points.

        Raises
        ------
        ValueError
            If a position lies outside the mesh.
        """
        x = np.atleast_1d(np.asarray(x, dtype=float))
        h = self.element_length
        s = (x - self.x0) / h
        if np.any(s < -1e-9) or np.any(s > self.n_elements + 1e-9):
            bad = x[(s < -1e-9) | (s > self.n_elements + 1e-9)][0]
            raise ValueError(f"position: {bad!r} m lies outside the track mesh [{self.x0!r}, {self.x_end!r}] m")
        e = np.clip(np.floor(s).astype(int), 0, self.n_elements - 1)
        xi = s - e
        rail = self.track.rail
        if rail.kind == "timoshenko":
            N = timoshenko_shape(xi, h, _phi(rail, h))[0]
        else:
            N = hermite(xi, h)[0]
        a = self.rail_dof(e)
        b = self.rail_dof(e + 1)
        dofs = np.stack([a, a + 1, b, b + 1], axis=-1)
        return dofs, N

    def local_compliance(self, x) -> np.ndarray:
        """Static deflection [m/N] under a unit load at ``x`` of its element with both ends clamped.

        The shape functions interpolate the rail between the nodes; a point load
        inside an element adds the local solution of that element clamped at its
        nodes (static condensation of the element interior, on the pad below with
        the next layer held). It is computed by splitting the element at the load
        into two elements of the same kind (Hermite, or Friedman-Kosmatka for a
        Timoshenko rail, both exact for a statically loaded beam segment) and
        solving for the load point. Without the pad this is, for Euler-Bernoulli,
        ``a^3 b^3 / (3 EI h^3)`` (``a``, ``b`` the distances to the nodes,
        negligible at ``h = 0.1 m``); for a Timoshenko rail its shear
        part ``~ a b / (kGA h)`` is what keeps the deflection under a load between
        nodes from converging only as ``O(h)`` (the deflection has a kink under a
        point load when the rail deforms in shear).

        Parameters
        ----------
        x : array_like
            Fixed-frame load positions [m], inside the mesh.

        Returns
        -------
        ndarray
            ``g(x)`` [m/N], >= 0, zero at the nodes.
        """
        x = np.atleast_1d(np.asarray(x, dtype=float))
        xi = (x - self.x0) / self.element_length
        xi = xi - np.clip(np.floor(xi), 0, self.n_elements - 1)
        pad = None if self.track.is_discrete else self.track.support[0]  # point supports sit at the nodes
        return np.interp(xi, *_compliance_table(self.track.rail, self.element_length, pad))

    def rail_deflection(self, u, x) -> np.ndarray:
        """Rail deflection [m] at fixed positions ``x`` from a DOF vector ``u``.

        Parameters
        ----------
        u : array_like, shape (n_dofs,) or (n_dofs, k)
            Track DOFs.
        x : array_like
            Positions [m].

        Returns
        -------
        ndarray
            ``w(x)`` [m], positive downward.
        """
        dofs, N = self.rail_shape(x)
        u = np.asarray(u)
        return np.einsum("pk,pk...->p...", N, u[dofs])


def _phi(rail, h: float) -> float:
    return 12.0 * rail.bending_stiffness / (rail.shear_stiffness * h * h)


def rail_element_matrices(rail, h: float):
    """Consistent mass and stiffness of one rail element, and the bending part of the stiffness.

    The rail's energies of the module docstring: ``T = 1/2 int m1 w_t^2 [+ rhoI psi_t^2]``,
    ``U = 1/2 int EI w''^2 + N_a w'^2`` (Euler-Bernoulli, Hermite cubics) or
    ``U = 1/2 int EI psi'^2 + kGA (w' - psi)^2 + N_a w'^2`` (Timoshenko, Friedman-Kosmatka).

    Parameters
    ----------
    rail : Rail
        The rail.
    h : float
        Element length [m], > 0.

    Returns
    -------
    mass, stiffness, bending : ndarray, shape (4, 4)
        ``M_e`` [kg], ``K_e`` [N/m] (bending, shear and axial force), and the bending part
        alone (the ``EI`` term, which the rail loss factor damps, :func:`rail_damping_rate`).
    fields : dict
        Gauss-point values of the shape functions (``'N'``, ``'dN'``, ...).
    """
    if rail.kind == "timoshenko":
        R = _field_matrices(h, "timoshenko", _phi(rail, h))
        M = rail.mass * _integral(R["N"], R["N"], h) + rail.rotary_inertia * _integral(R["psi"], R["psi"], h)
        bending = rail.bending_stiffness * _integral(R["dpsi"], R["dpsi"], h)
        shear = R["dN"] - R["psi"]
        K = bending + rail.shear_stiffness * _integral(shear, shear, h)
    else:
        R = _field_matrices(h, "hermite")
        M = rail.mass * _integral(R["N"], R["N"], h)
        bending = rail.bending_stiffness * _integral(R["d2N"], R["d2N"], h)
        K = bending
    K = K + rail.axial_force * _integral(R["dN"], R["dN"], h)
    return M, K, bending, R


def rail_damping_rate(rail, frequency_hz) -> float:
    r"""The stiffness-proportional damping rate ``eta / w_m`` [s] that stands for the rail's loss factor.

    The loss factor is hysteretic, ``EI -> EI (1 + i eta sign(w))``, which has no exact
    time-domain form. The time domain damps the rail's bending instead with
    ``C_rail = (eta / w_m) K_EI`` (``K_EI`` the bending part of the rail's stiffness,
    :func:`rail_element_matrices`): at the fixed-frame frequency ``w_m = 2 pi f_m`` this is
    exactly the loss factor (``i w C = i eta K_EI``), below it less, above it more (docs/timedomain.md,
    :ref:`rail-loss-factor`).

    Parameters
    ----------
    rail : Rail
        The rail (``loss_factor`` ``eta`` [-]).
    frequency_hz : float or None
        The matching frequency ``f_m`` [Hz], > 0; ``math.inf`` leaves the damping out (a
        static problem). None is allowed only for a rail without loss factor.

    Returns
    -------
    float
        ``eta / (2 pi f_m)`` [s]; 0 without a loss factor.

    Raises
    ------
    ValueError
        If the rail has a loss factor and ``frequency_hz`` is None, not > 0 or not a number.
    """
    eta = rail.loss_factor
    if eta == 0.0:
        return 0.0
    if frequency_hz is None:
        raise ValueError(f"rail.loss_factor: {eta!r} has no exact time-domain form; give the frequency [Hz] at "
                         "which its stiffness-proportional stand-in matches it (loss_factor_frequency_hz)")
    f = float(frequency_hz)
    if not f > 0:
        raise ValueError(f"loss_factor_frequency_hz: must be > 0 [Hz], got {frequency_hz!r}")
    return 0.0 if math.isinf(f) else eta / (2.0 * math.pi * f)


def absorber_rate(distance, absorber_length: float, absorber_damping: float) -> np.ndarray:
    """The absorbers' mass-proportional damping rate ``eta(x) = eta_max s^2`` [1/s] at a distance from the mesh's end.

    Parameters
    ----------
    distance : array_like
        Distance [m] to the nearer end of the mesh.
    absorber_length : float
        Length of each damped end extension [m], > 0.
    absorber_damping : float
        ``eta_max`` [1/s] at the ends.

    Returns
    -------
    ndarray
        ``eta_max s^2`` with ``s = (absorber_length - distance) / absorber_length`` clipped to [0, 1].
    """
    s = np.clip((absorber_length - np.asarray(distance)) / absorber_length, 0.0, 1.0)
    return absorber_damping * s**2


def _rail_stiffness(rail, length: float, pad: Spring | None = None) -> np.ndarray:
    """4 x 4 stiffness of one rail element of the given length (bending, shear, axial force [, the pad below])."""
    if rail.kind == "timoshenko":
        R = _field_matrices(length, "timoshenko", _phi(rail, length))
        shear = R["dN"] - R["psi"]
        K = rail.bending_stiffness * _integral(R["dpsi"], R["dpsi"], length)
        K += rail.shear_stiffness * _integral(shear, shear, length)
    else:
        R = _field_matrices(length, "hermite")
        K = rail.bending_stiffness * _integral(R["d2N"], R["d2N"], length)
    K = K + rail.axial_force * _integral(R["dN"], R["dN"], length)
    if pad is not None:
        K = K + pad.stiffness * _integral(R["N"], R["N"], length)
        K = K + pad.shear_stiffness * _integral(R["dN"], R["dN"], length)
    return K


@functools.lru_cache(maxsize=32)
def _compliance_table(rail, h: float, pad: Spring):
    """``(xi, g(xi))`` on 201 points (linear interpolation: relative error ~1e-5 of g)."""
    grid = np.linspace(0.0, 1.0, 201)
    return grid, np.array([_clamped_compliance(rail, h, x, pad) for x in grid])


def _clamped_compliance(rail, h: float, xi: float, pad: Spring | None = None) -> float:
    """Deflection under a unit load at ``xi`` of a rail element of length ``h`` clamped at both nodes.

    The element rests on the first spring layer (``pad``), whose lower end is held
    at its interpolated position (the layer below carries no load inside the element).
    """
    a, b = xi * h, (1.0 - xi) * h
    if a <= 1e-9 * h or b <= 1e-9 * h:
        return 0.0
    K = _rail_stiffness(rail, a, pad)[2:, 2:] + _rail_stiffness(rail, b, pad)[:2, :2]
    return float(np.linalg.solve(K, [1.0, 0.0])[0])


def _field_matrices(h: float, kind: str, phi: float = 0.0):
    """Gauss-point values of (N, N', curvature-like) per field kind, each (n_gauss, 4)."""
    if kind == "timoshenko":
        Nw, dNw, Np, dNp = timoshenko_shape(GAUSS_POINTS, h, phi)
        return {"N": Nw, "dN": dNw, "psi": Np, "dpsi": dNp}
    N, dN, d2N = hermite(GAUSS_POINTS, h)
    return {"N": N, "dN": dN, "d2N": d2N}


def _integral(A, B, h: float, weight=None) -> np.ndarray:
    """``int_0^h A^T B dx`` from Gauss-point values (optionally times ``weight`` at the points)."""
    w = GAUSS_WEIGHTS * h if weight is None else GAUSS_WEIGHTS * h * weight
    return np.einsum("g,gi,gj->ij", w, A, B)


def assemble(track: Track, x0: float, length: float, element_length: float, absorber_length: float = 0.0,
             absorber_damping: float = 0.0, loss_factor_frequency_hz: float | None = None) -> TrackMesh:
    """Assemble the consistent mass, damping and stiffness matrices of a finite stretch of track.

    Implements the element energies of the module docstring (docs/timedomain.md,
    :eq:`eq-td-energies`), summed over a uniform mesh from ``x0`` to ``x0 + length``.

    Parameters
    ----------
    track : Track
        The rail and its support chain (every variant: Timoshenko rail, axial
        force ``N_a``, Pasternak ``Gj``, beam layers ``EIj``).
    x0 : float
        Fixed-frame position of the first node [m].
    length : float
        Length of the meshed stretch [m], > 0; rounded up to whole elements.
    element_length : float
        Target element size ``h`` [m], > 0.
    absorber_length : float, optional
        Length of each damped end extension [m], >= 0, inside ``length``.
    absorber_damping : float, optional
        ``eta_max`` [1/s] of the mass-proportional absorber damping at the ends.
    loss_factor_frequency_hz : float, optional
        Where the rail's loss factor is matched by a stiffness-proportional damping
        [Hz] (:func:`rail_damping_rate`); needed only if ``track.rail.loss_factor > 0``.

    Returns
    -------
    TrackMesh
        Mesh and matrices (``scipy.sparse`` CSR).

    Raises
    ------
    ValueError
        If ``length`` or ``element_length`` is not > 0 or the mesh has fewer
        than 2 elements, for a track on discrete supports (those are meshed by
        :func:`symbogie.timedomain.discrete.assemble_discrete`), or for a loss factor
        without ``loss_factor_frequency_hz``; ImportError if scipy is missing (``pip install
        symbogie[timedomain]``).
    """
    try:
        import scipy.sparse as sp
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("symbogie.timedomain needs scipy: pip install 'symbogie[timedomain]'") from exc
    for name, v in (("length", length), ("element_length", element_length)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name}: must be a finite number > 0 [m], got {v!r}")
    if not (math.isfinite(absorber_length) and absorber_length >= 0):
        raise ValueError(f"absorber_length: must be >= 0 [m], got {absorber_length!r}")
    if track.is_discrete:
        raise ValueError(f"spacing: a track on discrete supports (spacing = {track.spacing!r} m) is meshed by "
                         "symbogie.timedomain.discrete.assemble_discrete, not as a continuous support")
    n_el = max(int(math.ceil(length / element_length - 1e-9)), 1)
    if n_el < 2:
        raise ValueError(f"element_length: {element_length!r} m gives fewer than 2 elements on {length!r} m")
    h = float(element_length)
    Me, Ce, Ke, fields = _element_matrices(track, h, rail_damping_rate(track.rail, loss_factor_frequency_hz))
    n_fields = len(fields)
    loc = _element_dof_map(n_el, n_fields)
    n = 2 * n_fields * (n_el + 1)
    rows = np.repeat(loc, 4 * n_fields, axis=1).ravel()
    cols = np.tile(loc, (1, 4 * n_fields)).ravel()

    def glob(Ae):  # the same element matrix on every element
        vals = np.broadcast_to(Ae.ravel(), (n_el, Ae.size))
        return sp.csr_matrix((vals.ravel(), (rows, cols)), shape=(n, n))

    M = glob(Me)
    K = glob(Ke)
    C = glob(Ce)
    absorber_length = float(absorber_length)
    if absorber_length > 0 and absorber_damping > 0:
        C = C + _absorber_damping(track, fields, loc, h, absorber_length, absorber_damping, n)
    return TrackMesh(track=track, x0=float(x0), element_length=h, n_elements=n_el, n_fields=n_fields,
                     mass=M, damping=C, stiffness=K, absorber_length=absorber_length)


def _element_matrices(track: Track, h: float, rail_rate: float = 0.0):
    """Mass, damping and stiffness of one element of all fields, ``(4 n_fields)^2`` each, and the fields' shapes.

    Local DOF slots of field ``f`` are ``4f .. 4f + 3``, ordered (value0, slope0, value1, slope1).
    """
    rail = track.rail
    masses = track.masses
    n_fields = 1 + len(masses)
    nloc = 4 * n_fields
    Me = np.zeros((nloc, nloc))
    Ke = np.zeros((nloc, nloc))
    Ce = np.zeros((nloc, nloc))
    sl = [slice(4 * f, 4 * f + 4) for f in range(n_fields)]
    Mr, Kr, bending, R = rail_element_matrices(rail, h)
    Me[sl[0], sl[0]] += Mr
    Ke[sl[0], sl[0]] += Kr
    if rail_rate:
        Ce[sl[0], sl[0]] += rail_rate * bending
    fields = [R] + [_field_matrices(h, "hermite") for _ in masses]
    for f, layer in enumerate(masses, start=1):
        H = fields[f]
        Me[sl[f], sl[f]] += layer.mass * _integral(H["N"], H["N"], h)
        if layer.bending_stiffness:
            Ke[sl[f], sl[f]] += layer.bending_stiffness * _integral(H["d2N"], H["d2N"], h)
    _add_springs(track, fields, h, Ke, Ce)
    return Me, Ce, Ke, fields


def _add_springs(track: Track, fields, h: float, Ke, Ce) -> None:
    """Add the spring layers to the element matrices: spring ``j`` joins field ``j`` to ``j + 1``.

    The last spring rests on the ground.
    """
    n_fields = len(fields)
    sl = [slice(4 * f, 4 * f + 4) for f in range(n_fields)]
    springs = [layer for layer in track.support if isinstance(layer, Spring)]
    for j, spring in enumerate(springs):
        above = j
        below = j + 1 if j + 1 < n_fields else None
        pairs = [(above, above, 1.0)]
        if below is not None:
            pairs += [(above, below, -1.0), (below, above, -1.0), (below, below, 1.0)]
        for a, b, sign in pairs:
            NN = _integral(fields[a]["N"], fields[b]["N"], h)
            Ke[sl[a], sl[b]] += sign * spring.stiffness * NN
            Ce[sl[a], sl[b]] += sign * spring.damping * NN
            if spring.shear_stiffness:
                Ke[sl[a], sl[b]] += sign * spring.shear_stiffness * _integral(fields[a]["dN"], fields[b]["dN"], h)
    assert all(isinstance(layer, (Spring, Mass)) for layer in track.support)


def _element_dof_map(n_el: int, n_fields: int) -> np.ndarray:
    """Global DOF of each local slot of each element, ``(n_el, 4 n_fields)`` (node-major numbering)."""
    e = np.arange(n_el)
    loc = np.empty((n_el, 4 * n_fields), dtype=np.int64)
    for f in range(n_fields):
        a = 2 * (e * n_fields + f)
        b = 2 * ((e + 1) * n_fields + f)
        loc[:, 4 * f:4 * f + 4] = np.stack([a, a + 1, b, b + 1], axis=-1)
    return loc


def _absorber_damping(track: Track, fields, loc, h: float, absorber_length: float, absorber_damping: float, n: int):
    """The damped end extensions: ``int eta(x) m_f N^T N`` with ``eta = eta_max s^2`` over the last metres."""
    import scipy.sparse as sp

    n_el, nloc = loc.shape
    sl = [slice(4 * f, 4 * f + 4) for f in range(len(fields))]
    e = np.arange(n_el)
    total = n_el * h
    # per element, Gauss-point weights eta(x) for the mass-proportional absorber damping
    xg = (e[:, None] + GAUSS_POINTS[None, :]) * h  # (n_el, n_gauss) from node 0
    eta = absorber_rate(np.minimum(xg, total - xg), absorber_length, absorber_damping)
    active = np.flatnonzero(eta.max(axis=1) > 0)
    Ca = np.zeros((active.size, nloc, nloc))
    layer_mass = [track.rail.mass] + [m.mass for m in track.masses]
    for f in range(len(fields)):
        Nf = fields[f]["N"]
        Ca[:, sl[f], sl[f]] += layer_mass[f] * np.einsum("g,eg,gi,gj->eij", GAUSS_WEIGHTS * h, eta[active], Nf, Nf)
    r = np.repeat(loc[active], nloc, axis=1).ravel()
    c = np.tile(loc[active], (1, nloc)).ravel()
    return sp.csr_matrix((Ca.ravel(), (r, c)), shape=(n, n))
