r"""Finite elements of a rail on discrete supports: point pads, sleepers as point masses, point ballast springs.

A track with a ``spacing`` ``d`` (:attr:`symbogie.model.track.Track.is_discrete`) holds the
rail at the points ``x'_j = j d`` (``j`` integer, support 0 at ``x' = 0``), each on the same
chain with values **per support**: pad ``k_p`` [N/m], ``c_p`` [N s/m] between the rail and the
sleeper, sleeper mass ``m_s`` [kg], ballast ``k_b`` [N/m], ``c_b`` [N s/m] to rigid ground (or
any spring/mass chain ending in a spring). The rail is the finite-element rail of
:mod:`symbogie.timedomain.fem` (Hermite Euler-Bernoulli or Friedman-Kosmatka Timoshenko, with
the axial force); a node sits at every support, so the element length divides ``d``.
Energies (docs/timedomain.md, :ref:`discrete-supports`)::

    T = 1/2 int m1 w_t^2 [+ rhoI psi_t^2] + 1/2 sum_j sum_l m_l (u_jl)_t^2
    U = U_rail + 1/2 sum_j sum_l k_l (u_j,l-1 - u_j,l)^2,    R = 1/2 sum_j sum_l c_l (...)_t^2

with ``u_j,0 = w(x'_j)`` the rail at support ``j``, ``u_j,l`` the ``l``-th mass of its chain and
``u_j,L = 0`` the ground. The DOFs are numbered node-major: at each node the rail's
``(w, w')`` or ``(w, psi)``, then at a support node the chain's masses, so the matrices stay
banded. The damped end extensions damp the rail and the sleepers in proportion to their mass,
as on a continuous track. Only :mod:`symbogie.model` is used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..model.track import Mass, Rail, Spring, Track
from .fem import (
    GAUSS_POINTS,
    GAUSS_WEIGHTS,
    TrackMesh,
    absorber_rate,
    assemble,
    rail_damping_rate,
    rail_element_matrices,
)

__all__ = ["DiscreteTrackMesh", "assemble_discrete", "element_size", "pinned_pinned_frequency", "track_mesh"]


@dataclass(frozen=True)
class DiscreteTrackMesh(TrackMesh):
    """The finite elements of a rail on discrete supports: the rail's mesh plus each support's chain.

    Build it with :func:`assemble_discrete`. ``n_fields`` is 1 (the rail); DOF
    :meth:`rail_dof` ``(n)`` is the rail's deflection at node ``n``, the next one its slope or
    rotation, and at a support node the chain's masses follow (top first).

    Attributes
    ----------
    track : Track
        The track discretised (on discrete supports).
    x0 : float
        Fixed-frame position of node 0 [m], a multiple of ``h``.
    element_length : float
        ``h`` [m], dividing ``d``.
    n_elements : int
        Number of rail elements.
    n_fields : int
        1: the rail is the only field with elements.
    mass, damping, stiffness : scipy.sparse.csr_matrix
        ``M`` [kg], ``C`` [N s/m], ``K`` [N/m] (in the units of the DOFs).
    absorber_length : float
        Length of each damped end extension [m] (0: none).
    spacing : float
        ``d`` [m], the distance between supports.
    support_index : ndarray of int
        ``j`` of each support in the mesh (at ``x' = j d``).
    support_node : ndarray of int
        The node of each support.
    support_dofs : ndarray of int, shape (n_supports, n_masses)
        The DOFs of each support's masses, top first.
    node_dofs : ndarray of int, shape (n_elements + 1,)
        The rail's first DOF at each node.
    total_dofs : int
        Number of DOFs.
    """

    spacing: float = 0.0
    support_index: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    support_node: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    support_dofs: np.ndarray = field(default_factory=lambda: np.zeros((0, 0), dtype=int))
    node_dofs: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    total_dofs: int = 0

    @property
    def n_dofs(self) -> int:
        """Total number of DOFs: two per node for the rail, one per mass of each support's chain."""
        return self.total_dofs

    @property
    def support_positions(self) -> np.ndarray:
        """Fixed-frame positions ``x'_j = j d`` [m] of the supports in the mesh."""
        return self.support_index * self.spacing

    def rail_dof(self, node):
        """Index of the rail's value DOF ``w`` at ``node`` (the slope or rotation is the next one).

        Parameters
        ----------
        node : int or array_like of int
            Node indices, 0 <= node <= n_elements.

        Returns
        -------
        int or ndarray of int
            The rail's first DOF at each node.
        """
        return self.node_dofs[node]

    def element_dofs(self, element: int, field: int = 0) -> np.ndarray:
        """Global indices of the rail's four DOFs in ``element`` (the only field with elements).

        Parameters
        ----------
        element : int
            Element index, 0 <= element < n_elements.
        field : int
            0, the rail.

        Returns
        -------
        ndarray of int, shape (4,)
            ``(value_0, slope_0, value_1, slope_1)``.

        Raises
        ------
        ValueError
            For a field other than the rail (the supports are points, not fields).
        """
        if field != 0:
            raise ValueError(f"field: a track on discrete supports has only the rail's field 0, got {field!r}")
        a, b = self.node_dofs[element], self.node_dofs[element + 1]
        return np.array([a, a + 1, b, b + 1])


def element_size(spacing: float, element_length: float) -> float:
    """The element length used on discrete supports: the largest ``d / n`` not above the request.

    A node sits at every support, so ``n = ceil(d / h)`` elements fill each bay; a request that
    divides ``d`` (to 1e-9) is kept as ``d / n``.

    Parameters
    ----------
    spacing : float
        ``d`` [m], > 0.
    element_length : float
        Requested ``h`` [m], > 0.

    Returns
    -------
    float
        ``d / ceil(d / h)`` [m].
    """
    n = max(int(math.ceil(spacing / element_length - 1e-9)), 1)
    return spacing / n


def pinned_pinned_frequency(rail: Rail, spacing: float) -> float:
    r"""The frequency [Hz] of the free rail's bending wave of wavelength ``2 d``: the pinned-pinned mode.

    The wave ``w ~ sin(pi x'/d)`` has its nodes at the supports, so the supports do not
    act on it: its frequency is the free rail's at the wavenumber ``k = pi / d``. Euler-Bernoulli
    with axial force: ``m1 w^2 = EI k^4 + N_a k^2`` (so ``f = pi / (2 d^2) sqrt(EI/m1)`` for
    ``N_a = 0``); Timoshenko: the lower root of
    ``(A - m1 w^2)(B - rhoI w^2) = kGA^2 k^2``, ``A = (kGA + N_a) k^2``, ``B = EI k^2 + kGA``
    (the free rail's equations of :class:`~symbogie.model.track.Rail`). It is the default
    frequency at which the time domain matches the rail's loss factor on discrete supports
    (:func:`~symbogie.timedomain.fem.rail_damping_rate`).

    Parameters
    ----------
    rail : Rail
        The rail.
    spacing : float
        ``d`` [m], > 0.

    Returns
    -------
    float
        ``f_pp`` [Hz].

    Raises
    ------
    ValueError
        If the rail has no bending wave at ``k = pi/d`` (compressed beyond buckling).
    """
    k = math.pi / spacing
    EI, m, N = rail.bending_stiffness, rail.mass, rail.axial_force
    if rail.kind == "timoshenko":
        kGA, rhoI = rail.shear_stiffness, rail.rotary_inertia
        A, B = (kGA + N) * k * k, EI * k * k + kGA
        c = A * B - kGA * kGA * k * k
        if rhoI == 0.0:
            w2 = c / (m * B)
        else:
            b = m * B + rhoI * A
            w2 = 2.0 * c / (b + math.sqrt(b * b - 4.0 * m * rhoI * c))  # the lower root, without cancellation
    else:
        w2 = (EI * k**4 + N * k * k) / m
    if not w2 > 0:
        raise ValueError(f"rail.axial_force: {N!r} N leaves no bending wave of wavelength 2 d = {2 * spacing:g} m "
                         "(compressed beyond buckling)")
    return math.sqrt(w2) / (2.0 * math.pi)


def track_mesh(track: Track, x0: float, length: float, element_length: float, absorber_length: float = 0.0,
               absorber_damping: float = 0.0, loss_factor_frequency_hz: float | None = None) -> TrackMesh:
    """The finite elements of either kind of track: :func:`assemble_discrete` or the continuous ``assemble``.

    Parameters
    ----------
    track : Track
        The track, continuous or on discrete supports.
    x0 : float
        Fixed-frame position of the first node [m] (moved down to a multiple of ``h`` on discrete supports).
    length : float
        Length of the meshed stretch [m], > 0.
    element_length : float
        Target element size ``h`` [m], > 0 (on discrete supports :func:`element_size`).
    absorber_length : float, optional
        Length of each damped end extension [m], >= 0.
    absorber_damping : float, optional
        ``eta_max`` [1/s] of the absorbers.
    loss_factor_frequency_hz : float, optional
        Where the rail's loss factor is matched [Hz] (:func:`~symbogie.timedomain.fem.rail_damping_rate`).

    Returns
    -------
    TrackMesh
        A :class:`DiscreteTrackMesh` for a discrete track.
    """
    build = assemble_discrete if track.is_discrete else assemble
    return build(track, x0, length, element_length, absorber_length, absorber_damping, loss_factor_frequency_hz)


def assemble_discrete(track: Track, x0: float, length: float, element_length: float, absorber_length: float = 0.0,
                      absorber_damping: float = 0.0,
                      loss_factor_frequency_hz: float | None = None) -> DiscreteTrackMesh:
    """Assemble the rail on point supports at ``x' = j d``: consistent rail elements, point chains at the nodes.

    Implements the energies of the module docstring. The first node is moved down to a multiple
    of ``h = element_size(d, element_length)`` so that every support ``x' = j d`` in the stretch
    is a node.

    Parameters
    ----------
    track : Track
        A track on discrete supports (``spacing`` set; values per support).
    x0 : float
        Fixed-frame start of the stretch [m].
    length : float
        Length of the stretch [m], > 0.
    element_length : float
        Target element size [m], > 0; the one used is :func:`element_size` (it divides ``d``).
    absorber_length : float, optional
        Length of each damped end extension [m], >= 0.
    absorber_damping : float, optional
        ``eta_max`` [1/s]: mass-proportional damping of rail and sleepers towards the ends.
    loss_factor_frequency_hz : float, optional
        Where the rail's loss factor is matched [Hz] (:func:`~symbogie.timedomain.fem.rail_damping_rate`).

    Returns
    -------
    DiscreteTrackMesh
        Mesh, DOF numbering and matrices (``scipy.sparse`` CSR).

    Raises
    ------
    ValueError
        If the track is continuous, a length is not finite and > 0, or a loss factor has no
        matching frequency.
    """
    import scipy.sparse as sp

    if not track.is_discrete:
        raise ValueError("spacing: assemble_discrete needs a track on discrete supports, got spacing = None")
    for name, v in (("length", length), ("element_length", element_length)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name}: must be a finite number > 0 [m], got {v!r}")
    d = track.spacing
    h = element_size(d, element_length)
    per_bay = int(round(d / h))
    first = int(math.floor(x0 / h + 1e-9))
    n_el = max(int(math.ceil((x0 + length - first * h) / h - 1e-9)), 2)
    node = first + np.arange(n_el + 1)  # global node numbers: supports where node % per_bay == 0
    has_support = node % per_bay == 0
    n_masses = track.n_masses
    node_dofs = np.concatenate([[0], np.cumsum(2 + n_masses * has_support)])
    total = int(node_dofs[-1])
    node_dofs = node_dofs[:-1]
    support_node = np.flatnonzero(has_support)
    support_dofs = node_dofs[support_node, None] + 2 + np.arange(n_masses)[None, :]
    rows, cols, vals = [], [], {"M": [], "C": [], "K": []}
    _rail_entries(track.rail, h, n_el, node_dofs, rail_damping_rate(track.rail, loss_factor_frequency_hz),
                  rows, cols, vals)
    _support_entries(track, node_dofs[support_node], support_dofs, rows, cols, vals)
    r, c = np.concatenate(rows), np.concatenate(cols)
    M, C, K = (sp.csr_matrix((np.concatenate(vals[k]), (r, c)), shape=(total, total)) for k in "MCK")
    absorber_length = float(absorber_length)
    if absorber_length > 0 and absorber_damping > 0:
        C = C + _absorbers(track, h, n_el, node_dofs, support_node, support_dofs, absorber_length,
                           absorber_damping, total)
    return DiscreteTrackMesh(track=track, x0=first * h, element_length=h, n_elements=n_el, n_fields=1, mass=M,
                             damping=C, stiffness=K, absorber_length=absorber_length, spacing=float(d),
                             support_index=node[support_node] // per_bay, support_node=support_node,
                             support_dofs=support_dofs, node_dofs=node_dofs, total_dofs=total)


def _rail_entries(rail: Rail, h: float, n_el: int, node_dofs, rate: float, rows, cols, vals) -> None:
    """COO entries of the rail's elements (the same 4 x 4 matrices on every element)."""
    Me, Ke, bending, _ = rail_element_matrices(rail, h)
    e = np.arange(n_el)
    loc = np.stack([node_dofs[e], node_dofs[e] + 1, node_dofs[e + 1], node_dofs[e + 1] + 1], axis=-1)
    rows.append(np.repeat(loc, 4, axis=1).ravel())
    cols.append(np.tile(loc, (1, 4)).ravel())
    for key, Ae in (("M", Me), ("C", rate * bending), ("K", Ke)):
        vals[key].append(np.broadcast_to(Ae.ravel(), (n_el, 16)).ravel())


def _support_entries(track: Track, rail_dofs, support_dofs, rows, cols, vals) -> None:
    """COO entries of the point chains: masses on the diagonal, each spring between its two points."""
    points = np.column_stack([rail_dofs, support_dofs])  # chain points, the rail first
    n_sup = points.shape[0]
    springs = [layer for layer in track.support if isinstance(layer, Spring)]
    masses = [layer for layer in track.support if isinstance(layer, Mass)]
    for level, mass in enumerate(masses, start=1):
        p = points[:, level]
        rows.append(p), cols.append(p)
        vals["M"].append(np.full(n_sup, mass.mass)), vals["C"].append(np.zeros(n_sup))
        vals["K"].append(np.zeros(n_sup))
    for level, spring in enumerate(springs):
        top = points[:, level]
        pairs = [(top, top, 1.0)]
        if level + 1 < points.shape[1]:  # the last spring rests on the ground
            bottom = points[:, level + 1]
            pairs += [(top, bottom, -1.0), (bottom, top, -1.0), (bottom, bottom, 1.0)]
        for a, b, sign in pairs:
            rows.append(a), cols.append(b)
            vals["M"].append(np.zeros(n_sup))
            vals["C"].append(np.full(n_sup, sign * spring.damping))
            vals["K"].append(np.full(n_sup, sign * spring.stiffness))


def _absorbers(track: Track, h, n_el, node_dofs, support_node, support_dofs, absorber_length, absorber_damping,
               total):
    """Mass-proportional damping ``eta(x) m`` of rail (Gauss points) and sleepers (at the supports) near the ends."""
    import scipy.sparse as sp

    rail = track.rail
    length = n_el * h
    e = np.arange(n_el)
    xg = (e[:, None] + GAUSS_POINTS[None, :]) * h
    eta = absorber_rate(np.minimum(xg, length - xg), absorber_length, absorber_damping)
    active = np.flatnonzero(eta.max(axis=1) > 0)
    N = rail_element_matrices(rail, h)[3]["N"]  # the rail's deflection shape functions at the Gauss points
    Ce = rail.mass * np.einsum("g,eg,gi,gj->eij", GAUSS_WEIGHTS * h, eta[active], N, N)
    loc = np.stack([node_dofs[active], node_dofs[active] + 1, node_dofs[active + 1], node_dofs[active + 1] + 1],
                   axis=-1)
    r = [np.repeat(loc, 4, axis=1).ravel()]
    c = [np.tile(loc, (1, 4)).ravel()]
    v = [Ce.ravel()]
    xs = support_node * h
    eta_s = absorber_rate(np.minimum(xs, length - xs), absorber_length, absorber_damping)
    for level, mass in enumerate(track.masses):
        r.append(support_dofs[:, level]), c.append(support_dofs[:, level]), v.append(eta_s * mass.mass)
    return sp.csr_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))), shape=(total, total))
