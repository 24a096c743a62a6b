"""High-precision references with mpmath, independent of SymPy and of the kernels.

Nothing here uses the generated kernels or the SymPy derivation. The operator
matrix is assembled directly from the fixed-frame equations of the chain and
its variant (Timoshenko rail, axial force, Pasternak springs, beam layers;
docs/variants.md, :eq:`eq-timoshenko`, :eq:`eq-pasternak` and :eq:`eq-mass-layer`) as a
matrix of polynomials in ``lambda`` (the moving-frame time derivative is
``d/dt -> i w - V lambda``):

* rail: ``EI lambda^4 - N_a lambda^2 + m1 (i w - V lambda)^2`` plus the spring below
  (Timoshenko: two rows, for ``w`` and the rotation ``psi``)
* node ``j``: ``mj (i w - V lambda)^2 + EIj lambda^4`` plus the springs above and below
* spring ``j``: ``zj = kj + cj (i w - V lambda) - Gj lambda^2``, off-diagonal ``-zj``

``P`` is its determinant and ``N`` the determinant without the rail, by
cofactor expansion, in mpmath arithmetic. The wavenumber integral takes the
rail's entry of ``H(q, w - V q)^-1``, the fixed-frame dynamic stiffness
(:func:`fixed_frame_matrix`) inverted by :func:`mpmath.lu_solve` at each ``q``.

Two independent evaluations of ``G(s)`` are offered:

* :func:`residue_green`: roots by :func:`mpmath.polyroots` (with its error
  estimate, recomputed at doubled precision), residues ``N/P'``, sides by the
  sign of ``Re lambda`` (or, undamped, by computing the roots again at
  ``w (1 - i eps)`` and following them);
* :func:`integral_green`: the wavenumber integral
  ``G(s) = 1/(2 pi) int N(ik)/P(ik) exp(iks) dk`` by mpmath quadrature
  (damped tracks only: poles must be off the real ``k`` axis).
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath as mp

from ..model.track import Mass, Track

__all__ = [
    "polynomials",
    "fixed_frame_matrix",
    "residue_green",
    "integral_green",
    "ReferenceRoots",
    "reference_roots",
    "green_from_roots",
    "compare",
]


# ---------------------------------------------------------------- polynomials
def _padd(a, b):
    n = max(len(a), len(b))
    return [(a[i] if i < len(a) else 0) + (b[i] if i < len(b) else 0) for i in range(n)]


def _pmul(a, b):
    out = [mp.mpc(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def _pscale(a, c):
    return [c * x for x in a]


def _layer_matrix(track: Track, dt, lam_poly):
    """The operator matrix ``L`` as polynomials in ``lambda`` (ascending lists), by hand from the fixed frame.

    ``dt`` is ``d/dt`` (a polynomial), ``lam_poly`` is ``d/dx`` (``[0, 1]``).
    Fields: rail ``w``, [rail rotation ``psi``], mass layers from the top.
    """
    r = track.rail
    l2 = _pmul(lam_poly, lam_poly)
    l4 = _pmul(l2, l2)
    dt2 = _pmul(dt, dt)
    timo = r.kind == "timoshenko"
    n_mass = sum(isinstance(layer, Mass) for layer in track.support)
    n = 1 + (1 if timo else 0) + n_mass
    zero = [mp.mpc(0)]
    L = [[list(zero) for _ in range(n)] for _ in range(n)]
    N_a = mp.mpf(r.axial_force)
    if timo:
        kga, rhoi = mp.mpf(r.shear_stiffness), mp.mpf(r.rotary_inertia)
        # m w_tt - kGA (w'' - psi') - N w'' ;  rhoI psi_tt - EI psi'' - kGA (w' - psi)
        L[0][0] = _padd(_pscale(dt2, mp.mpf(r.mass)), _pscale(l2, -(kga + N_a)))
        L[0][1] = _pscale(lam_poly, kga)
        L[1][0] = _pscale(lam_poly, -kga)
        L[1][1] = _padd(_padd(_pscale(dt2, rhoi), _pscale(l2, -mp.mpf(r.bending_stiffness))), [kga])
    else:
        L[0][0] = _padd(_padd(_pscale(l4, mp.mpf(r.bending_stiffness)), _pscale(dt2, mp.mpf(r.mass))),
                        _pscale(l2, -N_a))
    node_index = [0]  # matrix index of each displacement node (rail, then the mass layers)
    k = 2 if timo else 1
    for layer in track.support:
        if isinstance(layer, Mass):
            node_index.append(k)
            L[k][k] = _padd(_pscale(dt2, mp.mpf(layer.mass)), _pscale(l4, mp.mpf(layer.bending_stiffness)))
            k += 1
    node = 0
    for layer in track.support:
        if isinstance(layer, Mass):
            node += 1
            continue
        # force density on the node above: k du + c du_t - G du''
        z = _padd(_padd([mp.mpf(layer.stiffness)], _pscale(dt, mp.mpf(layer.damping))),
                  _pscale(l2, -mp.mpf(layer.shear_stiffness)))
        a = node_index[node]
        L[a][a] = _padd(L[a][a], z)
        if node + 1 < len(node_index):
            b = node_index[node + 1]
            L[b][b] = _padd(L[b][b], z)
            L[a][b] = _padd(L[a][b], _pscale(z, -1))
            L[b][a] = _padd(L[b][a], _pscale(z, -1))
    return L


def _pdet(M):
    """Determinant of a small matrix of polynomials by cofactor expansion along the first row."""
    n = len(M)
    if n == 1:
        return M[0][0]
    total = [mp.mpc(0)]
    for j in range(n):
        if all(c == 0 for c in M[0][j]):
            continue
        minor = [[M[i][c] for c in range(n) if c != j] for i in range(1, n)]
        term = _pmul(M[0][j], _pdet(minor))
        total = _padd(total, term if j % 2 == 0 else _pscale(term, -1))
    return total


def polynomials(track: Track, omega, speed):
    """``P`` and ``N`` as ascending coefficient lists (mpmath numbers) at the current precision.

    ``P(lambda) = det L`` and ``N(lambda)`` = the rail cofactor of ``L`` (the
    determinant with the rail's row and column removed), with ``D -> lambda``:
    docs/theory.md, :eq:`eq-L-general` and :eq:`eq-P` (paper eq 9 corrected: ``det L = L11 L22 - L12 L21``)
    generalised to any chain and variant. ``L`` is written here by hand from
    the fixed-frame equations (docs/variants.md, :eq:`eq-timoshenko` and :eq:`eq-pasternak`), with ``d/dx ->
    lambda`` and ``d/dt -> d_t = i w - V lambda`` (paper eq 5), not from the
    SymPy derivation:

    .. math::

        L_{11} = EI\\,\\lambda^4 - N_a \\lambda^2 + m_1 d_t^2 + z_1, \\qquad
        z_j = k_j + c_j d_t - G_j \\lambda^2, \\qquad L_{j,j+1} = L_{j+1,j} = -z_j,

    a mass node has ``m_j d_t^2 + EI_j lambda^4`` plus the ``z`` of the springs
    above and below it, and a Timoshenko rail has the rows
    ``(m_1 d_t^2 - (kGA + N_a) lambda^2 + z_1, kGA lambda)`` and
    ``(-kGA lambda, rhoI d_t^2 - EI lambda^2 + kGA)``. Both determinants by
    cofactor expansion of the matrix of polynomials. For a single spring
    layer under an Euler-Bernoulli rail ``N = 1``.

    Parameters
    ----------
    track : Track
        The rail and its support chain (any built-in variant).
    omega : number
        Circular frequency ``w`` [rad/s] (may be complex).
    speed : number
        ``V`` [m/s].

    Returns
    -------
    P, N : list of mpmath.mpc
        Coefficients in ascending powers of ``lambda``; ``P`` has degree 6 for
        the paper's chain at ``V != 0`` (4 at ``V = 0``; untrimmed, so leading
        zeros may remain).
    """
    w = mp.mpc(omega)
    V = mp.mpf(speed)
    dt = [1j * w, -V]  # d/dt in the moving frame, as a polynomial in lambda
    L = _layer_matrix(track, dt, [mp.mpc(0), mp.mpc(1)])
    P = _pdet(L)
    if len(L) == 1:
        return P, [mp.mpc(1)]
    return P, _pdet([row[1:] for row in L[1:]])


def fixed_frame_matrix(track: Track, q, Omega):
    """The track's dynamic stiffness in the fixed frame for a wave ``exp(i (q x' + Omega t))``.

    The matrix of :func:`polynomials` evaluated with ``d/dx' -> i q`` and
    ``d/dt -> i Omega`` (docs/variants.md, :eq:`eq-layer-stiffness`: spring ``k + i Omega c + G q^2``,
    mass ``EI_j q^4 - m_j Omega^2``): a number matrix, rail first.

    Parameters
    ----------
    track : Track
        The rail and its support chain.
    q : number
        Wavenumber [1/m].
    Omega : number
        Fixed-frame circular frequency [rad/s].

    Returns
    -------
    mpmath.matrix
        ``H(q, Omega)``, square; the rail's receptance is ``(H^-1)_{11}``.
    """
    L = _layer_matrix(track, [1j * mp.mpc(Omega)], [1j * mp.mpc(q)])
    n = len(L)
    return mp.matrix([[mp.mpc(sum(L[i][j])) for j in range(n)] for i in range(n)])


def _trim(c):
    c = list(c)
    while len(c) > 1 and c[-1] == 0:
        c.pop()
    return c


def _peval(c, z):
    return mp.polyval(list(reversed(c)), z)


def _pder(c):
    return [k * c[k] for k in range(1, len(c))]


# ---------------------------------------------------------------- roots
@dataclass
class ReferenceRoots:
    """Roots, residues and sides at high precision; ``error`` is polyroots' estimate.

    Returned by :func:`reference_roots`; the lists are aligned (entry ``j``
    of each belongs to root ``lambda_j``).

    Attributes
    ----------
    lam : list of mpmath.mpc
        Roots ``lambda_j`` of ``P`` [1/m] (wavenumber-like, ``exp(lambda s)``).
    residue : list of mpmath.mpc
        ``N(lambda_j) / P'(lambda_j)`` [m/N], the residue weights of
        docs/theory.md, :eq:`eq-residue`.
    left : list of bool
        True if root ``j`` belongs to the left half-plane (contributes for
        ``s >= 0``); decided by ``Re lambda_j``, or, for a root on the
        imaginary axis, by limiting absorption ``w -> w (1 - i eps)``.
    error : mpmath.mpf
        :func:`mpmath.polyroots`' error estimate of the roots.
    """

    lam: list
    residue: list
    left: list
    error: object


def _roots(track, omega, speed):
    P, N = polynomials(track, omega, speed)
    P = _trim(P)
    roots, err = mp.polyroots(list(reversed(P)), maxsteps=400, extraprec=4 * mp.mp.prec, error=True)
    dP = _pder(P)
    res = [_peval(N, r) / _peval(dP, r) for r in roots]
    return list(roots), res, err


def reference_roots(track: Track, omega, speed, dps: int = 50) -> ReferenceRoots:
    """Roots and residues of ``P`` at ``dps`` digits, checked at ``2 dps``.

    Roots of ``P`` from :func:`polynomials` by :func:`mpmath.polyroots`,
    residues ``N / P'`` (docs/theory.md, :eq:`eq-residue`). A root with ``|Re lambda|`` below
    ``10^(-dps/2)`` times the largest ``|lambda|`` (on the imaginary axis)
    gets its side by limiting absorption: the roots are recomputed at
    ``w (1 - i eps)``, ``eps = 10^(-dps/3)`` (at ``w = 0``: ``-i eps``), and
    the nearest one's ``Re`` decides.

    Parameters
    ----------
    track : Track
        The rail and its support chain.
    omega : number
        Circular frequency ``w`` [rad/s] (may be complex).
    speed : number
        ``V`` [m/s].
    dps : int, optional
        Working precision in decimal digits. Default 50.

    Returns
    -------
    ReferenceRoots
        Roots, residues, sides and polyroots' error estimate.

    Raises
    ------
    ArithmeticError
        If the roots recomputed at doubled precision differ from the first
        ones by more than polyroots' own error estimate.
    """
    with mp.workdps(dps):
        lam, res, err = _roots(track, omega, speed)
        with mp.workdps(2 * dps):
            lam2, _, _ = _roots(track, omega, speed)
        for r in lam:
            if min(abs(r - q) for q in lam2) > max(err, mp.mpf(10) ** (-dps + 5)) * (1 + abs(r)):
                raise ArithmeticError(f"polyroots did not converge for omega={omega}, V={speed}")
        scale = max(abs(r) for r in lam)
        left = []
        shifted = None
        for r in lam:
            if abs(r.real) > mp.mpf(10) ** (-dps // 2) * scale:
                left.append(r.real < 0)
                continue
            if shifted is None:  # limiting absorption: omega -> omega (1 - i eps)
                eps = mp.mpf(10) ** (-dps // 3)
                w = mp.mpc(omega) * (1 - 1j * eps) if omega != 0 else mp.mpc(0, -eps)
                shifted, _, _ = _roots(track, w, speed)
            q = min(shifted, key=lambda z: abs(z - r))
            left.append(q.real < 0)
        return ReferenceRoots(lam, res, left, err)


def residue_green(track: Track, omega, speed, s, dps: int = 50):
    """``G(s)`` [m/N] from high-precision roots and residues (an mpmath number).

    Residue form of docs/theory.md, :eq:`eq-residue`:

    .. math::

        G(s) = \\sum_{\\operatorname{Re}\\lambda_j < 0} \\frac{N(\\lambda_j)}{P'(\\lambda_j)} e^{\\lambda_j s}
        \\quad (s \\ge 0), \\qquad
        G(s) = -\\sum_{\\operatorname{Re}\\lambda_j > 0} \\frac{N(\\lambda_j)}{P'(\\lambda_j)} e^{\\lambda_j s}
        \\quad (s < 0),

    with the sides of :func:`reference_roots` (limiting absorption for roots
    on the imaginary axis).

    Parameters
    ----------
    track : Track
        The rail and its support chain.
    omega : number
        Circular frequency ``w`` [rad/s] of the load (may be complex).
    speed : number
        ``V`` [m/s] of the load (and of the frame).
    s : number
        Receiver minus source position ``x - xi`` [m] in the moving frame.
    dps : int, optional
        Working precision in decimal digits. Default 50.

    Returns
    -------
    mpmath.mpc
        Receptance ``G(s)`` [m/N].

    Raises
    ------
    ArithmeticError
        If :func:`reference_roots` finds the roots did not converge.
    """
    with mp.workdps(dps):
        return green_from_roots(reference_roots(track, omega, speed, dps), s)


def green_from_roots(ref: ReferenceRoots, s):
    """The residue sum of docs/theory.md, :eq:`eq-residue` over the side of ``ref``'s roots that ``s`` selects.

    ``G(s) = sum_{left} r_j e^{lambda_j s}`` for ``s >= 0`` and
    ``-sum_{right} r_j e^{lambda_j s}`` for ``s < 0``, at the current mpmath precision.

    Parameters
    ----------
    ref : ReferenceRoots
        From :func:`reference_roots`.
    s : number
        Receiver minus source position [m].

    Returns
    -------
    mpmath.mpc
        Receptance ``G(s)`` [m/N].
    """
    s = mp.mpf(s)
    total = mp.mpc(0)
    for r, c, left in zip(ref.lam, ref.residue, ref.left):
        if (s >= 0) == left:
            total += c * mp.exp(r * s)
    return total if s >= 0 else -total


def _taylor_at(c_asc, z0, scale, n):
    """Taylor coefficients in ``h`` of ``p(z0 + scale*h)`` up to ``h^n`` (ascending ``c_asc``)."""
    b = list(c_asc)
    out = []
    for _ in range(min(n + 1, len(b))):  # repeated synthetic division by (z - z0)
        acc = mp.mpc(0)
        quo = [mp.mpc(0)] * (len(b) - 1)
        for j in range(len(b) - 1, -1, -1):
            acc = acc * z0 + b[j]
            if j > 0:
                quo[j - 1] = acc
        out.append(acc)
        b = quo
    out += [mp.mpc(0)] * (n + 1 - len(out))
    return [c * scale**j for j, c in enumerate(out)]


def _tail(N, P, K, s, sign, terms=40):
    """``int_K^inf g(sign k) e^{i sign k s} dk`` by repeated integration by parts, ``g = N(ik)/P(ik)``.

    ``= -e^{i sign K s} sum_n (-1)^n g_n^{(n)}(K) / (i sign s)^{n+1}``, an
    asymptotic series in ``1/(K s)``; summed while its terms decrease.
    Returns ``(value, size of the last term used)``.
    """
    z0, scale = sign * 1j * K, sign * 1j
    tn = _taylor_at(N, z0, scale, terms)
    tp = _taylor_at(P, z0, scale, terms)
    q = []
    for n in range(terms + 1):  # series division N/P
        q.append((tn[n] - mp.fsum(tp[j] * q[n - j] for j in range(1, n + 1))) / tp[0])
    a = 1j * sign * s
    total, last, fact = mp.mpc(0), None, mp.mpf(1)
    for n in range(terms + 1):
        term = (-1) ** n * fact * q[n] / a ** (n + 1)
        if last is not None and abs(term) > last:
            break
        total += term
        last = abs(term)
        fact *= n + 1
    return -mp.exp(1j * sign * K * s) * total, last


def integral_green(track: Track, omega, speed, s, dps: int = 20, error: bool = False):
    """``G(s)`` [m/N] as the wavenumber integral ``1/(2 pi) int H(k, w - V k)^-1_{11} e^{iks} dk``.

    Damped tracks only (the integrand must have no pole on the real axis).
    The integrand is folded onto ``k >= 0``. ``[0, K]`` (``K`` beyond every
    pole that carries weight, and with ``K |s| >= 400``) is split at the real
    parts of the poles ``k_j = -i lambda_j`` and into pieces of at most two
    periods ``4 pi/|s|``, integrated by :func:`mpmath.quad`; the tail
    ``[K, inf)`` by repeated integration by parts (an asymptotic series in
    ``1/(K s)`` whose Taylor coefficients come exactly from ``N`` and ``P``),
    or by :func:`mpmath.quad` when ``|s| K < 1`` (``s = 0`` included). Poles with negligible residue (the
    near-cancelling pole-zero pairs of the sleeper layers at low speed) do not
    set ``K``. With ``error=True`` returns ``(value, error estimate)``.

    This is the independent check of the residue form (docs/theory.md, :eq:`eq-integral`):

    .. math::

        G(s) = \\frac{1}{2\\pi} \\int_{-\\infty}^{\\infty} \\left[H(k, \\omega - V k)^{-1}\\right]_{11} e^{iks}\\, dk
        = \\frac{1}{2\\pi} \\int_{-\\infty}^{\\infty} \\frac{N(ik)}{P(ik)}\\, e^{iks}\\, dk .

    Parameters
    ----------
    track : Track
        The rail and its support chain; must be damped.
    omega : number
        Circular frequency ``w`` [rad/s] of the load.
    speed : number
        ``V`` [m/s] of the load (and of the frame).
    s : number
        Receiver minus source position ``x - xi`` [m] in the moving frame.
    dps : int, optional
        Working precision in decimal digits. Default 20.
    error : bool, optional
        If True, also return the quadrature error estimate. Default False.

    Returns
    -------
    mpmath.mpc or (mpmath.mpc, mpmath.mpf)
        ``G(s)`` [m/N], or ``(G(s), error estimate [m/N])`` with ``error=True``.
    """
    with mp.workdps(dps):
        P, N = polynomials(track, omega, speed)
        P = _trim(P)
        roots = mp.polyroots(list(reversed(P)), maxsteps=400, extraprec=4 * mp.mp.prec)
        dP = _pder(P)
        weight = [abs(_peval(N, r) / _peval(dP, r)) for r in roots]
        big = max(weight)
        active = [r for r, c in zip(roots, weight) if c > big * mp.mpf(10) ** (-dps)]
        s = mp.mpf(s)
        K = 4 * max(abs(r) for r in active) + 1
        oscillatory = abs(s) * K >= 1  # below, e^{iks} barely turns before the integrand has decayed
        if oscillatory:
            K = max(K, 400 / abs(s))
        marks = {abs(r.imag) for r in active} | {abs(r.imag) + d * abs(r.real) for r in active for d in (-2, 2)}

        e0 = mp.matrix([1] + [0] * (len(fixed_frame_matrix(track, 0, omega)) - 1))

        def f(k):  # the rail's entry of H(q, w - V q)^-1 (fixed frame: the wave's frequency is w - V q)
            try:
                h = mp.lu_solve(fixed_frame_matrix(track, k, mp.mpc(omega) - mp.mpf(speed) * k), e0)[0]
            except ZeroDivisionError:  # far out on the tail (|k| ~ 1e10): LU loses the small entries
                h = _peval(N, 1j * k) / _peval(P, 1j * k)
            return h * mp.exp(1j * k * s)

        def folded(k):
            return f(k) + f(-k)

        pts = sorted({mp.mpf(0), K, *[k for k in marks if 0 < k < K]})
        piece = 4 * mp.pi / abs(s) if oscillatory else K
        fine = [pts[0]]
        for a, b in zip(pts[:-1], pts[1:]):
            m = int(mp.ceil((b - a) / piece))
            fine += [a + (b - a) * i / m for i in range(1, m + 1)]
        total, err = mp.quad(folded, fine, error=True)
        if not oscillatory:
            tail, terr = mp.quad(folded, [K, mp.inf], error=True)
        else:
            t1, e1 = _tail(N, P, K, s, +1)
            t2, e2 = _tail(N, P, K, s, -1)
            tail, terr = t1 + t2, e1 + e2
        value = (total + tail) / (2 * mp.pi)
        return (value, (err + terr) / (2 * mp.pi)) if error else value


def compare(model, frequency_hz, x, speed=None, dps: int = 50, integral: bool = True) -> dict:
    """Fast kernel against both high-precision routes at one frequency and position.

    The fast value comes from :func:`symbogie.receptance` (generated kernel,
    double precision); the references from :func:`residue_green` (roots at
    ``dps`` digits, checked at ``2 dps``) and, for a damped track,
    :func:`integral_green` (the wavenumber integral). Differences are
    reported relative to ``|G(0)|`` at the same frequency and speed, the
    scale the tests hold to 1e-10 (issue #2).

    Parameters
    ----------
    model : Model or Track
        The track (and, for a Model, its speed).
    frequency_hz : float
        Frequency ``f`` [Hz], >= 0.
    x : float
        Receiver position ``s`` [m] relative to the load (positive ahead).
    speed : float, optional
        ``V`` [m/s]; required for a Track, overrides a Model's speed.
    dps : int, optional
        Digits for the residue reference. Default 50.
    integral : bool, optional
        Also evaluate the wavenumber integral (skipped for an undamped track,
        whose integrand has poles on the real axis). Default True.

    Returns
    -------
    dict
        ``{"fast", "residue", "integral", "integral_error"}`` as complex [m/N]
        (``integral`` entries None when skipped), ``"g0"`` ``|G(0)|`` [m/N]
        from the residue reference, and ``"rel_residue"``, ``"rel_integral"``:
        ``|fast - reference| / |G(0)|``.

    Raises
    ------
    ValueError
        For a bad model, frequency, position or speed (from :func:`symbogie.receptance`).
    """
    from ..numeric.receptance import receptance, track_and_speed  # the fast path, imported only here

    track, V = track_and_speed(model, speed)
    fast = complex(receptance(track, [frequency_hz], [x], speed=V)[0, 0])
    omega = 2 * mp.pi * mp.mpf(frequency_hz)
    with mp.workdps(dps):
        roots = reference_roots(track, omega, V, dps)  # once, for G(x) and G(0)
        res = complex(green_from_roots(roots, x))
        g0 = abs(complex(green_from_roots(roots, 0.0)))
    out = {"fast": fast, "residue": res, "g0": g0, "rel_residue": abs(fast - res) / g0,
           "integral": None, "integral_error": None, "rel_integral": None}
    if integral and not track.undamped:
        value, err = integral_green(track, omega, V, x, error=True)
        out.update(integral=complex(value), integral_error=float(err), rel_integral=abs(fast - complex(value)) / g0)
    return out
