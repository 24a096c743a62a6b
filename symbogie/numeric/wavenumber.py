"""The track in the wavenumber domain, fixed frame: ``K(q)``, ``C``, ``M`` and the free-wave branches (NumPy only).

Assembled directly from the track's data, independently of the SymPy
derivation and of the generated kernels. For waves ``u exp(i (q x' + Om t))``
(docs/speed.md, :eq:`eq-wave-matrix`; the pieces are docs/variants.md, :eq:`eq-layer-stiffness`)
the equations of motion of every variant read

.. math::

    \\left[\\mathbf K(q) + i\\Omega\\,\\mathbf C - \\Omega^2 \\mathbf M\\right] \\mathbf u = \\mathbf f ,

with the fields, in order: the rail deflection ``w``, for a Timoshenko rail
its cross-section rotation ``psi``, then the mass layers from the top. The
pieces:

* Euler-Bernoulli rail: ``K_ww += EI q^4 + N q^2``, ``M_ww = m1``
  (``m w_tt + EI w'''' - N w'' = q``, tension ``N > 0``);
* Timoshenko rail (``m w_tt - kGA (w'' - psi') - N w'' = q``,
  ``rhoI psi_tt - EI psi'' - kGA (w' - psi) = 0``):
  ``K_ww += (kGA + N) q^2``, ``K_w,psi = i q kGA``, ``K_psi,w = -i q kGA``,
  ``K_psi,psi = EI q^2 + kGA``, ``M_psi,psi = rhoI``;
* spring ``j`` between node ``a`` above and ``b`` below (ground for the last
  one): stiffness ``k + G q^2`` and damping ``c`` on ``(a, a)`` and ``(b, b)``,
  minus them on ``(a, b)`` and ``(b, a)`` (``k du + c du_t - G du_x'x'``);
* mass layer ``j``: ``K_jj += EI_j q^4``, ``M_jj = m_j``.

``K(q)`` is Hermitian (real symmetric for an Euler-Bernoulli rail), ``C`` and
``M`` real symmetric. The undamped track at rest carries free waves where
``K(q) u = Om^2 M u`` (:func:`branches`); a load moving at ``V`` resonates
where the kinematic line ``Om = V q`` touches a branch, at the interior minima
of the phase speed ``Om_n(q)/q`` (:func:`phase_speed_minima`; docs/speed.md,
:eq:`eq-critical-speed`).

The moving-frame operator of the same equations, with ``x = x' - V t``,
``d/dx -> lambda`` (so ``q = -i lambda`` and ``Om = w + i V lambda``), is
:func:`moving_operator`: a matrix of polynomials in ``lambda`` built with
plain arithmetic, so that it works with Python floats or with mpmath numbers
(:mod:`symbogie.numeric.precision` uses it at high precision).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.track import Mass, Spring, Track
from .peaks import local_maxima

__all__ = [
    "field_labels",
    "matrices",
    "stiffness_derivative",
    "dynamic_stiffness",
    "branches",
    "flat_branch_count",
    "phase_speed_minima",
    "phase_speed_shoulders",
    "moving_operator",
]


def _layout(track: Track):
    """Field indices: rail ``w`` 0, ``psi`` 1 for Timoshenko, then one per mass layer."""
    timoshenko = track.rail.kind == "timoshenko"
    first = 2 if timoshenko else 1
    n = first + track.n_masses
    return timoshenko, first, n


def field_labels(track: Track) -> tuple[str, ...]:
    """Names of the fields in the order of the matrices' rows.

    Parameters
    ----------
    track : Track
        The track.

    Returns
    -------
    tuple of str
        ``'rail'``, then ``'rail rotation'`` for a Timoshenko rail, then each
        mass layer's ``name`` (or ``'support[i]'``), from the top.
    """
    timoshenko, _, _ = _layout(track)
    labels = ["rail"] + (["rail rotation"] if timoshenko else [])
    labels += [track.layer_label(i) for i, layer in enumerate(track.support) if isinstance(layer, Mass)]
    return tuple(labels)


def _springs_between(track: Track):
    """``(spring, node above, node below or None for ground)`` for every spring layer."""
    _, first, _ = _layout(track)
    out = []
    above = 0  # the rail deflection w
    mass_index = 0
    for layer in track.support:
        if isinstance(layer, Spring):
            below = first + mass_index if mass_index < track.n_masses else None
            out.append((layer, above, below))
        else:
            above = first + mass_index
            mass_index += 1
    return out


def _as_wavenumbers(wavenumber) -> np.ndarray:
    try:
        q = np.asarray(wavenumber, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"wavenumber: expected real numbers [1/m], got {wavenumber!r}") from None
    if not np.all(np.isfinite(q)):
        raise ValueError(f"wavenumber: must be finite [1/m], got {q[~np.isfinite(q)].ravel()[0]!r}")
    return q


def matrices(track: Track, wavenumber):
    """Fixed-frame wavenumber-domain stiffness ``K(q)``, damping ``C`` and mass ``M``.

    For waves ``exp(i (q x' + Om t))`` (docs/speed.md, :eq:`eq-wave-matrix`; the pieces
    are listed in the module docstring):

    .. math::

        \\mathbf D(q, \\Omega) = \\mathbf K(q) + i\\Omega\\,\\mathbf C - \\Omega^2\\mathbf M .

    Parameters
    ----------
    track : Track
        Any variant: Euler-Bernoulli or Timoshenko rail, axial force,
        Pasternak springs, beam layers.
    wavenumber : array_like
        ``q`` [1/m] (angular: ``2 pi / wavelength``), any shape, finite.

    Returns
    -------
    K : complex ndarray, shape q.shape + (n, n)
        Stiffness [N/m^2 per field] at each ``q``; Hermitian.
    C : float ndarray, shape (n, n)
        Damping [N s/m^2]; does not depend on ``q``.
    M : float ndarray, shape (n, n)
        Mass [kg/m] (``rhoI`` [kg m] on the rotation row), diagonal.

    Raises
    ------
    ValueError
        If a wavenumber is not a finite real number.
    """
    q = _as_wavenumbers(wavenumber)
    timoshenko, first, n = _layout(track)
    rail = track.rail
    K = np.zeros(q.shape + (n, n), dtype=complex)
    C = np.zeros((n, n))
    M = np.zeros((n, n))
    q2, q4 = q**2, q**4
    if timoshenko:
        kGA = rail.shear_stiffness
        K[..., 0, 0] += (kGA + rail.axial_force) * q2
        K[..., 0, 1] += 1j * q * kGA
        K[..., 1, 0] += -1j * q * kGA
        K[..., 1, 1] += rail.bending_stiffness * q2 + kGA
        M[1, 1] = rail.rotary_inertia
    else:
        K[..., 0, 0] += rail.bending_stiffness * q4 + rail.axial_force * q2
    M[0, 0] = rail.mass
    for j, layer in enumerate(track.masses):
        K[..., first + j, first + j] += layer.bending_stiffness * q4
        M[first + j, first + j] = layer.mass
    for spring, a, b in _springs_between(track):
        s = spring.stiffness + spring.shear_stiffness * q2
        nodes = (a,) if b is None else (a, b)
        for i in nodes:
            K[..., i, i] += s
            C[i, i] += spring.damping
        if b is not None:
            K[..., a, b] -= s
            K[..., b, a] -= s
            C[a, b] -= spring.damping
            C[b, a] -= spring.damping
    return K, C, M


def stiffness_derivative(track: Track, wavenumber) -> np.ndarray:
    """``dK/dq`` [N/m per field]: the derivative of :func:`matrices`' ``K(q)``, term by term.

    Parameters
    ----------
    track : Track
        The track.
    wavenumber : array_like
        ``q`` [1/m], finite.

    Returns
    -------
    complex ndarray, shape q.shape + (n, n)
        Hermitian; used for the group velocity by the Hellmann-Feynman rule
        ``d(Om^2)/dq = u^H K'(q) u / u^H M u``.
    """
    q = _as_wavenumbers(wavenumber)
    timoshenko, first, n = _layout(track)
    rail = track.rail
    dK = np.zeros(q.shape + (n, n), dtype=complex)
    if timoshenko:
        kGA = rail.shear_stiffness
        dK[..., 0, 0] += 2 * (kGA + rail.axial_force) * q
        dK[..., 0, 1] += 1j * kGA
        dK[..., 1, 0] += -1j * kGA
        dK[..., 1, 1] += 2 * rail.bending_stiffness * q
    else:
        dK[..., 0, 0] += 4 * rail.bending_stiffness * q**3 + 2 * rail.axial_force * q
    for j, layer in enumerate(track.masses):
        dK[..., first + j, first + j] += 4 * layer.bending_stiffness * q**3
    for spring, a, b in _springs_between(track):
        ds = 2 * spring.shear_stiffness * q
        for i in (a,) if b is None else (a, b):
            dK[..., i, i] += ds
        if b is not None:
            dK[..., a, b] -= ds
            dK[..., b, a] -= ds
    return dK


def dynamic_stiffness(track: Track, wavenumber, frequency) -> np.ndarray:
    """``D(q, Om) = K(q) + i Om C - Om^2 M`` for waves ``exp(i (q x' + Om t))``.

    Parameters
    ----------
    track : Track
        The track.
    wavenumber : array_like
        ``q`` [1/m].
    frequency : array_like
        ``Om`` [rad/s], fixed-frame circular frequency, broadcast with ``q``.

    Returns
    -------
    complex ndarray, shape broadcast(q, Om).shape + (n, n)
        The dynamic stiffness (docs/variants.md, :eq:`eq-layer-stiffness`: spring
        ``k + i Om c + G q^2``, mass ``EI_j q^4 - m_j Om^2``).
    """
    q, Om = np.broadcast_arrays(_as_wavenumbers(wavenumber), np.asarray(frequency))
    K, C, M = matrices(track, q)
    Om = Om[..., None, None]
    return K + 1j * Om * C - Om**2 * M


def flat_branch_count(track: Track) -> int:
    """How many branches flatten (``Om -> const``, phase speed ``-> 0`` as ``q -> inf``).

    A mass layer without bending stiffness whose springs above and below have
    no Pasternak shear stiffness is a continuum of uncoupled oscillators: its
    branch tends to ``sqrt((k_above + k_below)/m_j)`` (docs/speed.md, :ref:`speed-flat-branch`).
    With bending stiffness the branch grows like ``q^2``; with a Pasternak
    spring next to it like ``q``. The flat branches are the lowest ones at
    large ``q``.

    Parameters
    ----------
    track : Track
        The track.

    Returns
    -------
    int
        The number of such mass layers.
    """
    count = 0
    layers = track.support
    for i, layer in enumerate(layers):
        if isinstance(layer, Mass) and layer.bending_stiffness == 0.0:
            if layers[i - 1].shear_stiffness == 0.0 and layers[i + 1].shear_stiffness == 0.0:
                count += 1
    return count


def _massive(M: np.ndarray) -> np.ndarray:
    return np.diag(M) > 0


def branches(track: Track, wavenumber, vectors: bool = False):
    """Free-wave circular frequencies ``Om_n(q)`` [rad/s] of the undamped track at rest, ascending.

    Solves the Hermitian generalised eigenproblem ``K(q) u = Om^2 M u``
    (docs/speed.md, :eq:`eq-dispersion`). Fields without inertia (a Timoshenko rail with
    ``rhoI = 0``) are condensed out statically (Schur complement), so there is
    one branch per field with mass.

    Parameters
    ----------
    track : Track
        The track (its dampings are ignored).
    wavenumber : array_like, shape (n_q,)
        ``q`` [1/m], finite.
    vectors : bool, optional
        Also return the mode shapes and the group velocities. Default False.

    Returns
    -------
    omega : float ndarray, shape (n_q, n_branches)
        ``Om_n(q)`` [rad/s], ascending in ``n``.
    modes : complex ndarray, shape (n_q, n_fields, n_branches)
        Only with ``vectors=True``: ``u`` with ``u^H M u = 1`` (massless
        fields filled in by the condensation).
    group_velocity : float ndarray, shape (n_q, n_branches)
        Only with ``vectors=True``: ``dOm/dq`` [m/s] by Hellmann-Feynman,
        ``d(Om^2)/dq = u^H K'(q) u``.

    Raises
    ------
    ValueError
        If a wavenumber is not finite, or the track is unstable at some ``q``
        (``Om^2 < 0``: a compressive ``rail.axial_force`` beyond buckling).
    """
    q = np.atleast_1d(_as_wavenumbers(wavenumber))
    K, _, M = matrices(track, q)
    a = _massive(M)
    b = ~a
    Kaa = K[:, a][:, :, a]
    if b.any():  # static condensation of the massless fields
        Kab, Kba, Kbb = K[:, a][:, :, b], K[:, b][:, :, a], K[:, b][:, :, b]
        X = np.linalg.solve(Kbb, Kba)
        Kaa = Kaa - Kab @ X
    s = 1.0 / np.sqrt(np.diag(M)[a])
    A = Kaa * s[None, :, None] * s[None, None, :]
    A = 0.5 * (A + np.conj(np.swapaxes(A, 1, 2)))
    if not vectors:
        lam = np.linalg.eigvalsh(A)
    else:
        lam, Y = np.linalg.eigh(A)
    tol = 1e-12 * np.max(np.abs(lam), axis=1, keepdims=True)
    if np.any(lam < -tol):
        i, n = np.argwhere(lam < -tol)[0]
        raise ValueError(
            f"rail.axial_force: the track is unstable (buckles) at wavenumber {q[i]!r} 1/m: "
            f"Om^2 = {lam[i, n]!r} < 0 with axial force {track.rail.axial_force!r} N"
        )
    omega = np.sqrt(np.maximum(lam, 0.0))
    if not vectors:
        return omega
    n_q, n_b = omega.shape
    U = np.zeros((n_q, M.shape[0], n_b), dtype=complex)
    U[:, a] = Y * s[None, :, None]
    if b.any():
        U[:, b] = -X @ U[:, a]
    dK = stiffness_derivative(track, q)
    dlam = np.einsum("qin,qij,qjn->qn", U.conj(), dK, U).real
    with np.errstate(divide="ignore", invalid="ignore"):
        cg = np.where(omega > 0, dlam / (2 * omega), 0.0)
    return omega, U, cg


def _scales(track: Track) -> tuple[float, float]:
    """A wavenumber range [1/m] that holds every feature of the branches."""
    r = track.rail
    ks = [s.stiffness for s in track.springs]
    benders = [r.bending_stiffness] + [m.bending_stiffness for m in track.masses if m.bending_stiffness > 0]
    qs = [(k / ei) ** 0.25 for k in ks for ei in benders]
    if r.kind == "timoshenko":
        qs.append(math.sqrt(r.shear_stiffness / r.bending_stiffness))
    if r.axial_force != 0.0:
        qs.append(math.sqrt(abs(r.axial_force) / r.bending_stiffness))
    for s in track.springs:
        if s.shear_stiffness > 0:
            qs += [math.sqrt(s.stiffness / s.shear_stiffness)]
    return min(qs), max(qs)


#: Grid of the search for phase-speed minima: points per decade of ``q`` and decades beyond the scales.
GRID_PER_DECADE = 80
GRID_MARGIN_DECADES = 3.0


def _tangency(track: Track, q: np.ndarray):
    """``h_n(q) = q dOm_n/dq - Om_n`` (``d(Om/q)/dq = h / q^2``) and ``Om_n`` on a grid."""
    omega, _, cg = branches(track, q, vectors=True)
    return q[:, None] * cg - omega, omega


def _refine(track: Track, n: int, lo: float, hi: float, h_lo: float, h_hi: float, rtol: float = 1e-15):
    """Zero of ``h_n`` between ``lo`` and ``hi`` (a sign change - to +) by Illinois regula falsi, in ``log q``."""
    a, b = math.log(lo), math.log(hi)
    fa, fb = h_lo, h_hi
    side = 0
    for _ in range(200):
        c = (a * fb - b * fa) / (fb - fa) if fb != fa else 0.5 * (a + b)
        if not (min(a, b) < c < max(a, b)):
            c = 0.5 * (a + b)
        fc = float(_tangency(track, np.array([math.exp(c)]))[0][0, n])
        if fc == 0.0:
            a = b = c
            break
        if (fc < 0) == (fa < 0):
            a, fa = c, fc
            if side == -1:
                fb *= 0.5
            side = -1
        else:
            b, fb = c, fc
            if side == 1:
                fa *= 0.5
            side = 1
        if abs(b - a) <= rtol * max(1.0, abs(a)):
            break
    return math.exp(0.5 * (a + b))


def phase_speed_minima(track: Track):
    """Interior local minima over ``q > 0`` of every branch's phase speed ``Om_n(q)/q``.

    A constant load moving at ``V`` resonates where the kinematic line
    ``Om = V q`` touches a branch (docs/speed.md, :eq:`eq-critical-speed`): there
    ``Om_n(q*) = V q*`` and ``dOm_n/dq (q*) = V``, i.e. the tangency function
    ``h_n(q) = q dOm_n/dq - Om_n`` vanishes, going from negative to positive.
    Candidates come from the sign changes of ``h_n`` on a logarithmic grid
    spanning every stiffness scale of the track by ``GRID_MARGIN_DECADES``
    decades; each is refined by regula falsi (Illinois) on ``h_n`` in ``log q``,
    with ``dOm/dq`` from Hellmann-Feynman, to about ``1e-15`` in ``log q``
    (the speed, a minimum value, is then exact to round-off), and kept if the
    phase speed is larger at ``q* (1 +- 1e-3)`` (a sign change of ``h`` from
    round-off at a flat inflection is not a minimum).

    Parameters
    ----------
    track : Track
        The track (dampings ignored).

    Returns
    -------
    list of dict
        One per minimum: ``speed`` [m/s], ``wavenumber`` [1/m],
        ``omega`` [rad/s], ``branch`` (index, ascending), sorted by speed.
        Points where two sorted branches cross (a kink, not a tangency) are
        left out.
    """
    q = _grid(track)
    h, omega = _tangency(track, q)
    out = []
    for n in range(h.shape[1]):
        idx = np.flatnonzero((h[:-1, n] < 0) & (h[1:, n] >= 0))
        for i in idx:
            qs = _refine(track, n, q[i], q[i + 1], h[i, n], h[i + 1, n])
            probe = np.array([qs, qs * (1 - 1e-3), qs * (1 + 1e-3)])
            hs, om = _tangency(track, probe)
            w = float(om[0, n])
            if abs(hs[0, n]) > 1e-6 * w:  # a kink where sorted branches cross
                continue
            c = om[:, n] / probe
            if not (c[1] > c[0] and c[2] > c[0]):  # round-off sign changes of h at a flat inflection
                continue
            out.append({"speed": w / qs, "wavenumber": qs, "omega": w, "branch": n})
    out.sort(key=lambda d: d["speed"])
    return out


def _grid(track: Track) -> np.ndarray:
    q_lo, q_hi = _scales(track)
    lo = math.log10(q_lo) - GRID_MARGIN_DECADES
    hi = math.log10(q_hi) + GRID_MARGIN_DECADES
    return np.logspace(lo, hi, int(math.ceil((hi - lo) * GRID_PER_DECADE)) + 1)


#: Shoulders with a log-slope up to this (not only < 0) are kept: round-off makes a flat inflection
#: (slope ~0, a degenerate tangency) look slightly positive. Minima found by phase_speed_minima are not repeated.
FLAT_SLOPE = 1e-6


def phase_speed_shoulders(track: Track, min_slope: float = -0.5):
    """Near-tangencies: where a branch's phase speed, falling, is flattest (``d ln c / d ln q`` locally largest).

    A branch whose phase speed ``c_n = Om_n/q`` has no interior minimum may
    still nearly level off: at a local maximum of the log-slope
    ``s_n = d ln c_n / d ln q = h_n / Om_n < 0`` the kinematic line ``Om = V q``
    with ``V = c_n`` crosses the branch at a grazing angle. The undamped static
    response stays finite there, but a damped track's deflection peaks near
    such a speed (for the paper's track the sleeper branch has one near
    730 m/s, well below the critical speed of 1378 m/s). Local maxima of
    ``s_n`` on the grid of :func:`phase_speed_minima` between ``min_slope``
    and 0 are refined by golden section in ``log q``.

    Parameters
    ----------
    track : Track
        The track (dampings ignored).
    min_slope : float, optional
        Only shoulders with ``min_slope < s_n < FLAT_SLOPE`` [-] (a flat branch
        falls like ``s_n = -1``; a true minimum has a sign change of ``s_n``
        and is reported by :func:`phase_speed_minima` instead). Default -0.5.

    Returns
    -------
    list of dict
        ``speed`` [m/s], ``wavenumber`` [1/m], ``omega`` [rad/s], ``branch``,
        ``slope`` (``s_n`` there, [-]), sorted by speed.
    """
    q = _grid(track)
    h, omega = _tangency(track, q)
    slope = h / omega
    minima = phase_speed_minima(track)

    def s_at(x, n):
        hh, om = _tangency(track, np.array([math.exp(x)]))
        return float(hh[0, n] / om[0, n])

    out = []
    g = (math.sqrt(5.0) - 1.0) / 2.0
    for n in range(slope.shape[1]):
        s = slope[:, n]
        idx = local_maxima(s)
        idx = idx[(s[idx] < FLAT_SLOPE) & (s[idx] > min_slope)]
        for i in idx:
            a, b = math.log(q[i - 1]), math.log(q[i + 1])
            c, d = b - g * (b - a), a + g * (b - a)
            fc, fd = s_at(c, n), s_at(d, n)
            while b - a > 1e-9:
                if fc > fd:
                    b, d, fd = d, c, fc
                    c = b - g * (b - a)
                    fc = s_at(c, n)
                else:
                    a, c, fc = c, d, fd
                    d = a + g * (b - a)
                    fd = s_at(d, n)
            qs = math.exp(0.5 * (a + b))
            _, om = _tangency(track, np.array([qs]))
            val = s_at(math.log(qs), n)
            if min_slope < val < FLAT_SLOPE and not any(
                d["branch"] == n and abs(d["wavenumber"] / qs - 1) < 1e-2 for d in minima
            ):
                w = float(om[0, n])
                out.append({"speed": w / qs, "wavenumber": qs, "omega": w, "branch": n, "slope": val})
    out.sort(key=lambda d: d["speed"])
    return out


# ---------------------------------------------------------------- moving frame, any arithmetic
def _padd(a, b):
    n = max(len(a), len(b))
    return [(a[i] if i < len(a) else 0) + (b[i] if i < len(b) else 0) for i in range(n)]


def moving_operator(track: Track, omega, speed, one=1.0):
    """The moving-frame operator ``L(lambda; w, V)`` as a matrix of ascending coefficient lists.

    The fixed-frame ``D(q, Om)`` of :func:`matrices` with ``q = -i lambda`` and
    ``Om = w + i V lambda`` (``x = x' - V t``, ``d/dx -> lambda``, docs/theory.md,
    :eq:`eq-moving`): ``q^2 = -lambda^2``, ``q^4 = lambda^4``, ``i q = lambda``,
    ``i Om = i w - V lambda``. Plain arithmetic only, so ``one`` may be an
    mpmath number (``mpmath.mpf(1)``) and every coefficient is then computed
    at mpmath's precision from the exact inputs.

    Parameters
    ----------
    track : Track
        The track (any variant).
    omega : number
        Moving-frame circular frequency ``w`` [rad/s] (may be complex).
    speed : number
        ``V`` [m/s].
    one : number, optional
        The unit of the arithmetic (``1.0``, or ``mpmath.mpf(1)``).

    Returns
    -------
    list of list of list
        ``L[i][j]`` = ascending coefficients of the ``(i, j)`` entry in
        ``lambda`` (``[]`` for a zero entry); fields ordered as :func:`field_labels`.
    """
    timoshenko, first, n = _layout(track)
    w = omega * one
    V = speed * one
    iw = 1j * w
    dt = [iw, -V]  # i Om = i w - V lambda
    dt2 = [iw * iw, -2 * iw * V, V * V]  # (i Om)^2 = -Om^2
    L = [[[] for _ in range(n)] for _ in range(n)]

    def add(i, j, poly):
        L[i][j] = _padd(L[i][j], poly)

    rail = track.rail
    EI = rail.bending_stiffness * one
    Na = rail.axial_force * one
    add(0, 0, [rail.mass * one * c for c in dt2])
    if timoshenko:
        kGA = rail.shear_stiffness * one
        add(0, 0, [0, 0, -(kGA + Na)])  # (kGA + N) q^2
        add(0, 1, [0, kGA])  # i q kGA
        add(1, 0, [0, -kGA])
        add(1, 1, [kGA, 0, -EI])  # EI q^2 + kGA
        add(1, 1, [rail.rotary_inertia * one * c for c in dt2])
    else:
        add(0, 0, [0, 0, -Na, 0, EI])  # EI q^4 + N q^2
    for j, layer in enumerate(track.masses):
        i = first + j
        add(i, i, [layer.mass * one * c for c in dt2])
        if layer.bending_stiffness != 0.0:
            add(i, i, [0, 0, 0, 0, layer.bending_stiffness * one])
    for spring, a, b in _springs_between(track):
        k = spring.stiffness * one
        c = spring.damping * one
        G = spring.shear_stiffness * one
        s = _padd([k], [c * dt[0], c * dt[1]])  # k + i Om c
        if spring.shear_stiffness != 0.0:
            s = _padd(s, [0, 0, -G])  # + G q^2
        for i in (a,) if b is None else (a, b):
            add(i, i, s)
        if b is not None:
            add(a, b, [-x for x in s])
            add(b, a, [-x for x in s])
    return L
