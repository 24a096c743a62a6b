"""Symbolic derivation for a rail on discrete supports (SymPy): the periodic track of docs/periodic.md.

Every step is a function that returns SymPy objects, printable with :func:`sympy.latex`
(:meth:`PeriodicDerivation.latex` collects them); :func:`kernel_source` turns the first two into
the NumPy kernels that :mod:`symbogie.numeric.lattice` evaluates.

1. :func:`rail_operator` -- the free rail's fixed-frame equations (the rail's part of
   :func:`symbogie.symbolic.derivation.builtin_spec`, no support) and, with fields
   ``~ exp(i (w t - k x'))``, its operator matrix ``L(k, w)``;
2. :func:`wavenumber_receptance` -- ``ghat(k, w) = adj(L)_00 / det L``, a ratio of polynomials in
   ``s = k^2`` (docs/periodic.md, :eq:`eq-ghat`);
3. :func:`support_stiffness` -- the dynamic stiffness ``K_s(w)`` at the top of one support's
   spring/mass chain, by elimination of its masses (:eq:`eq-support-stiffness`);
4. :func:`lattice_sum` -- the Poisson lattice sum ``S(b, w) = (1/d) sum_n ghat(b + 2 pi n/d, w)`` in
   closed form: partial fractions of ``ghat`` in ``s`` and the cotangent sum
   ``sum_n 1/(z + n pi) = cot z`` (docs/periodic.md, :eq:`eq-lattice-sum`); :func:`cotangent_pair_identity` is the
   trigonometric step, which SymPy proves;
5. :func:`floquet_polynomial` -- ``1 + K_s S = 0`` as a polynomial in ``c = cos(b d)``
   (:eq:`eq-floquet`);
6. :func:`moving_load_harmonic` -- the moving-load amplitude ``a_n`` as an integral over the
   wavenumber ``beta`` (:eq:`eq-moving-an`).

Symbols: ``k`` wavenumber [1/m], ``s = k^2``, ``b`` Floquet (Bloch) wavenumber [1/m], ``beta`` the
moving load's wavenumber [1/m], ``d`` spacing [m], ``omega`` circular frequency [rad/s] (fixed
frame), ``W`` the load's own frequency, ``V`` its speed, ``x0`` its position at ``t = 0``; the
rail's ``EI``, ``m1`` (``kGA``, ``rhoI``, ``N_a``) and the chain's ``k1, c1, m2, k2, c2, ...``
(values per support: [N/m], [N s/m], [kg]). The loss factor enters as a complex ``EI``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from ..model.custom_track import CustomTrack
from ..model.track import Track, split_signature
from ..model.validate import InputTypeError
from .derivation import builtin_spec, omega, t, xp
from .spec import VariantSpec, spec_from_source

__all__ = [
    "PeriodicDerivation",
    "derive_periodic",
    "rail_operator",
    "wavenumber_receptance",
    "support_stiffness",
    "lattice_sum",
    "cotangent_pair_identity",
    "floquet_polynomial",
    "moving_load_harmonic",
    "kernel_source",
    "custom_rail",
    "k",
    "s",
    "b",
    "beta",
    "d",
    "c",
]

k = sp.Symbol("k", real=True)
s = sp.Symbol("s")
b = sp.Symbol("b", real=True)
beta = sp.Symbol("beta", real=True)
d = sp.Symbol("d", positive=True)
c = sp.Symbol("c")
W = sp.Symbol("W", real=True)
V = sp.Symbol("V", nonnegative=True)
x0 = sp.Symbol("x_0", real=True)
n = sp.Symbol("n", integer=True)

RAIL_CODES = ("EB", "EBN", "T", "TN")


def _rail_code(rail) -> str:
    code = rail.code if hasattr(rail, "code") else rail
    if code not in RAIL_CODES:
        raise ValueError(f"rail: expected a Rail or one of {list(RAIL_CODES)}, got {rail!r}")
    return code


def _topology(chain) -> str:
    topo = chain.topology if isinstance(chain, (Track, CustomTrack)) else chain
    if not isinstance(topo, str) or not topo or set(topo) - {"S", "M"}:
        raise InputTypeError(f"chain: expected a Track or a topology string like 'SMS', got {chain!r}")
    builtin_spec(topo)  # alternation and the final spring, with the model's messages
    return topo


def _harmonic(expr, fields, amps, phase):
    for f, a in zip(fields, amps):
        expr = expr.subs(f(xp, t), a * phase)
    out = sp.expand(expr.doit() / phase)  # every term carries the phase: it cancels as it is built
    return sp.expand(sp.powsimp(out)) if out.has(sp.exp) else out


def _check_polynomial(L, rows, amps) -> None:
    """ValueError naming ``equations[i]`` if a user's operator row is not polynomial in ``k`` and ``omega``."""
    for i in range(L.shape[0]):
        if sp.expand(rows[i] - sum(L[i, j] * a for j, a in enumerate(amps))) != 0:
            raise ValueError(
                f"equations[{i}]: the rail's operator is not a polynomial in the wavenumber k and omega, linear in "
                f"the fields (with every field ~ A exp(i (w t - k x')) the row is {rows[i]}); a rail on discrete "
                "supports needs ghat(k, w) = N/D with N, D polynomials (docs/periodic.md)")
        for j in range(L.shape[1]):
            if not L[i, j].is_polynomial(k, omega):
                raise ValueError(
                    f"equations[{i}]: the rail's operator is not a polynomial in the wavenumber k and omega (entry "
                    f"L[{i}, {j}] = {L[i, j]}); a rail on discrete supports needs ghat(k, w) = N/D with N, D "
                    "polynomials (docs/periodic.md)")


def _check_even(num: sp.Poly, den: sp.Poly) -> None:
    """ValueError naming ``equations`` if a user's ``N(k)`` or ``D(k)`` has odd powers of ``k``."""
    for poly, label in ((num, "N"), (den, "D")):
        odd = [sp.Mul(c, k**m[0]) for m, c in poly.terms() if m[0] % 2]
        if odd:
            raise ValueError(
                f"equations: the free rail's ghat = N(k)/D(k) is not even in the wavenumber k: {label} has the odd "
                f"terms {sp.Add(*odd)}; the lattice sums of a rail on discrete supports need ghat(-k) = ghat(k) "
                "(a rail symmetric under x' -> -x', docs/periodic.md)")


def _check_free(num: sp.Poly, den: sp.Poly) -> None:
    """ValueError naming ``equations`` if a user's ghat does not decay or the rail is held to ground."""
    if num.degree() >= den.degree():
        raise ValueError(f"equations: the free rail's ghat = N(k^2)/D(k^2) does not decay in k (deg N = "
                         f"{num.degree()} >= deg D = {den.degree()} in k^2); the lattice sums need ghat ~ k^-2 or "
                         "faster")
    d0 = sp.expand(den.as_expr().subs(s, 0))
    if d0.subs(omega, 0) != 0 or sp.diff(d0, omega).subs(omega, 0) != 0:
        raise ValueError(
            f"equations: the rail is held to ground (D(0, w) = {d0} has a term in w^0 or w^1): on discrete supports "
            "the equations are the free rail's, without support; the support chain goes into support")


def custom_rail(track) -> VariantSpec:
    """The free rail of the user's own of a :class:`~symbogie.model.custom_track.CustomTrack` on discrete supports.

    Parameters
    ----------
    track : CustomTrack or str
        A user's track with a spacing, or its ``source`` (the ``srepr`` of its rail's equations).

    Returns
    -------
    VariantSpec
        Fields, fixed-frame equations and parameters of the rail, for :func:`rail_operator`,
        :func:`wavenumber_receptance` and :func:`kernel_source` (docs/periodic.md, :eq:`eq-ghat`).

    Raises
    ------
    ValueError
        If ``track`` is a continuous CustomTrack or ``source`` is not a variant's text.
    """
    if isinstance(track, CustomTrack):
        if track.spacing is None:
            raise ValueError(f"track.spacing: {track.name!r} is a continuous variant of your own (spacing None); "
                             "its rail on discrete supports needs a spacing")
        return spec_from_source(track.source)
    return spec_from_source(track)


@cache
def rail_operator(rail) -> tuple:
    """The free rail's fixed-frame equations and its operator matrix ``L(k, w)`` (no support).

    The rail's equations of :func:`symbogie.symbolic.derivation.builtin_spec` with the
    support spring removed (docs/periodic.md, :eq:`eq-ghat`): Euler-Bernoulli
    ``m1 w_tt + EI w'''' - N_a w'' = q``; Timoshenko ``m1 w_tt - kGA (w'' - psi') - N_a w'' = q``,
    ``rhoI psi_tt - EI psi'' - kGA (w' - psi) = 0``. With every field ``~ exp(i (w t - k x'))``
    they become ``L(k, w) A = (Q, 0, ...)``.

    Parameters
    ----------
    rail : Rail or str or VariantSpec
        The rail, or its code ``'EB'``, ``'EBN'``, ``'T'``, ``'TN'`` (``N``: axial force), or the
        free rail of the user's own (:func:`custom_rail`: its fields, equations and parameters).

    Returns
    -------
    equations : tuple of sympy.Expr
        The fixed-frame equations ``expr = 0`` in ``(x', t)``, without the load.
    L : sympy.Matrix
        The operator matrix, polynomial in ``k`` and ``omega``.
    parameters : tuple of sympy.Symbol
        ``EI, m1`` [, ``kGA, rhoI``] [, ``N_a``], in kernel argument order (a user's rail: its own).

    Raises
    ------
    ValueError
        For an unknown rail code, or a user's rail whose operator is not a polynomial in ``k`` and
        ``omega`` (the message names ``equations[i]``).
    """
    if isinstance(rail, VariantSpec):
        spec, eqs, params = rail, tuple(sp.expand(e) for e in rail.equations), tuple(rail.parameters)
    else:
        code = _rail_code(rail)
        spec = builtin_spec(f"{code}-S")
        named = {str(p): p for p in spec.parameters}
        eqs = tuple(sp.expand(e.subs({named["k1"]: 0, named["c1"]: 0})) for e in spec.equations)
        params = tuple(p for p in spec.parameters if str(p) not in ("k1", "c1"))
    amps = sp.symbols(f"A1:{len(eqs) + 1}")
    phase = sp.exp(sp.I * (omega * t - k * xp))
    rows = [_harmonic(e, spec.fields, amps, phase) for e in eqs]
    L = sp.Matrix([[sp.expand(r.coeff(a)) for a in amps] for r in rows])
    if isinstance(rail, VariantSpec):
        _check_polynomial(L, rows, amps)
    return eqs, L, params


@cache
def wavenumber_receptance(rail) -> tuple:
    """The free rail's wavenumber receptance ``ghat(k, w) = N(s) / D(s)``, ``s = k^2`` (docs/periodic.md,
    :eq:`eq-ghat`).

    Cramer's rule on :func:`rail_operator`: ``ghat = adj(L)_00 / det L``. Euler-Bernoulli:
    ``ghat = 1 / (EI k^4 + N_a k^2 - m1 w^2)``; Timoshenko ``ghat = B / ((kGA k^2 + N_a k^2 - m1 w^2) B
    - kGA^2 k^2)`` with ``B = EI k^2 + kGA - rhoI w^2``. Both are even in ``k``, so polynomials in
    ``s``; the loss factor enters through a complex ``EI``.

    A user's rail (a :class:`~symbogie.symbolic.spec.VariantSpec`): the cofactor of its loaded
    field, which must be even in ``k`` and decay (``deg N < deg D`` in ``s``), and the rail free
    (``D(0, w) = O(w^2)``: no stiffness or dashpot to ground; the supports are the chain's).

    Parameters
    ----------
    rail : Rail or str or VariantSpec
        The rail or its code, or a user's free rail (:func:`custom_rail`).

    Returns
    -------
    numerator, denominator : sympy.Poly
        ``N(s)`` and ``D(s)``, polynomials in :data:`s` with coefficients in ``omega`` and the
        rail's parameters.

    Raises
    ------
    ValueError
        For a user's rail whose ``N`` or ``D`` has odd powers of ``k``, that does not decay or is
        held to ground (the message names ``equations``).
    """
    _, L, _ = rail_operator(rail)
    load = rail.load_field if isinstance(rail, VariantSpec) else 0
    det = sp.expand(L.det())
    rest = [i for i in range(L.shape[0]) if i != load]
    adj = sp.expand(L.extract(rest, rest).det()) if rest else sp.Integer(1)
    num, den = (sp.Poly(sp.expand(e), k) for e in (adj, det))
    if isinstance(rail, VariantSpec):
        _check_even(num, den)
    num, den = (sp.expand(p.as_expr().subs(k, sp.sqrt(s))) for p in (num, den))
    if num.has(sp.sqrt(s)) or den.has(sp.sqrt(s)):  # pragma: no cover - the built-in rails are even in k
        raise ValueError(f"rail: the operator of {rail!r} is not even in the wavenumber")
    num, den = sp.Poly(num, s), sp.Poly(den, s)
    if isinstance(rail, VariantSpec):
        _check_free(num, den)
    return num, den


@cache
def support_stiffness(chain) -> sp.Expr:
    """Dynamic stiffness ``K_s(w)`` [N/m] at the top of one support's chain, by elimination of its masses.

    The chain's equations of :func:`symbogie.symbolic.derivation.builtin_spec` at one point (no
    ``x'`` dependence, no rail): spring ``j`` (``kj`` [N/m], ``cj`` [N s/m]) between node ``j`` and
    node ``j+1``, point mass ``m(j+1)`` [kg], the last spring to rigid ground. With ``exp(i w t)``
    the force needed at the top is ``K_s`` times its displacement (docs/periodic.md, :eq:`eq-support-stiffness`):
    for ``'SMS'``, ``K_s = Kp (Kb - w^2 m2) / (Kp + Kb - w^2 m2)``, ``Kp = k1 + i w c1``,
    ``Kb = k2 + i w c2``.

    Parameters
    ----------
    chain : Track or str
        A track (its :attr:`~symbogie.Track.topology`) or a topology such as ``'SMS'``.

    Returns
    -------
    sympy.Expr
        ``K_s`` as a ratio of polynomials in ``omega`` and the chain's parameters.

    Raises
    ------
    ValueError
        For a topology that does not alternate or end in a spring.
    """
    topo = _topology(chain)
    spec = builtin_spec(topo)
    p = {str(q): q for q in spec.parameters}
    eqs = [e.subs({p["EI"]: 0, p["m1"]: 0}) for e in spec.equations]
    amps = sp.symbols(f"A1:{len(eqs) + 1}")
    phase = sp.exp(sp.I * omega * t)
    L = sp.Matrix([[sp.expand(_harmonic(e, spec.fields, amps, phase).coeff(a)) for a in amps] for e in eqs])
    if L.shape[0] == 1:
        return sp.expand(L[0, 0])
    rest = L.extract(list(range(1, L.shape[0])), list(range(1, L.shape[0])))
    return sp.expand(L.det(method="berkowitz")) / sp.expand(rest.det(method="berkowitz"))  # the Schur complement


def lattice_sum(rail=None) -> sp.Expr:
    """The Poisson lattice sum ``S(b, w) = (1/d) sum_n ghat(b + 2 pi n / d, w)`` in closed form (docs/periodic.md,
    :eq:`eq-lattice-sum`).

    With partial fractions of ``ghat`` in ``s = k^2``, ``ghat = sum_p A_p / (k^2 - s_p)`` over the
    roots ``s_p`` of ``D(s)`` (``A_p = N(s_p) / D'(s_p)``), and per pair ``kappa_p = sqrt(s_p)``,
    ``1/(k^2 - kappa^2) = (1/(2 kappa)) (1/(k - kappa) - 1/(k + kappa))`` and the cotangent sum
    ``sum_n 1/(z + n pi) = cot z`` give

    .. math::

        S(b,\\omega) = \\sum_p \\frac{A_p \\sin(\\kappa_p d)}{2\\kappa_p\\,(\\cos\\kappa_p d - \\cos b d)} .

    Parameters
    ----------
    rail : Rail or str or VariantSpec, optional
        With a rail, the pairs are its: the Euler-Bernoulli rail has two (``s = +-sqrt(m1 w^2 / EI)``
        without axial force), the Timoshenko rail two as well. Without (or for a user's rail with
        more than two pairs), the formula over abstract pairs ``p = 1..P``.

    Returns
    -------
    sympy.Expr
        ``S`` as a sum over the pairs (an unevaluated :class:`sympy.Sum` without a rail).
    """
    if rail is None:
        pp = sp.Symbol("p", integer=True)
        P = sp.Symbol("P", integer=True, positive=True)
        Ap = sp.Indexed(sp.IndexedBase("A"), pp)
        kp = sp.Indexed(sp.IndexedBase(r"\kappa"), pp)
        return sp.Sum(Ap * sp.sin(kp * d) / (2 * kp * (sp.cos(kp * d) - sp.cos(b * d))), (pp, 1, P))
    num, den = wavenumber_receptance(rail)
    roots = sp.roots(den, s) if den.degree() <= 2 else {}
    if sum(roots.values()) != den.degree():  # a user's rail of more pairs: the formula over its pairs
        return lattice_sum()
    terms = []
    for root, mult in roots.items():
        if mult != 1:  # pragma: no cover - the built-in rails have simple roots for w != 0
            raise ValueError("rail: repeated roots of D(s) have no simple pair formula")
        A = num.as_expr().subs(s, root) / sp.diff(den.as_expr(), s).subs(s, root)
        kap = sp.sqrt(root)
        terms.append(A * sp.sin(kap * d) / (2 * kap * (sp.cos(kap * d) - sp.cos(b * d))))
    return sp.Add(*terms)


def cotangent_pair_identity() -> tuple:
    """The trigonometric step of :func:`lattice_sum`, and SymPy's proof that it holds.

    ``(1/d) sum_n 1/((b_n)^2 - kappa^2)`` with ``b_n = b + 2 pi n/d`` is, by the cotangent sum,
    ``(1/(4 kappa)) [cot((b - kappa) d/2) - cot((b + kappa) d/2)]``; this equals
    ``sin(kappa d) / (2 kappa (cos kappa d - cos b d))`` (docs/periodic.md, :eq:`eq-lattice-sum`).

    Returns
    -------
    lhs, rhs : sympy.Expr
        The cotangent form and the closed form.
    difference : sympy.Expr
        ``lhs - rhs`` after :func:`sympy.simplify` of its rewrite in exponentials: ``0``.
    """
    kap = sp.Symbol("kappa")
    lhs = (sp.cot((b - kap) * d / 2) - sp.cot((b + kap) * d / 2)) / (4 * kap)
    rhs = sp.sin(kap * d) / (2 * kap * (sp.cos(kap * d) - sp.cos(b * d)))
    diff = sp.simplify((lhs - rhs).rewrite(sp.exp))
    return lhs, rhs, diff


def floquet_polynomial(n_pairs: int = 2) -> sp.Expr:
    """``1 + K_s S = 0`` multiplied out: a polynomial of degree ``P`` in ``c = cos(b d)`` (docs/periodic.md,
    :eq:`eq-floquet`).

    With ``alpha_p = A_p sin(kappa_p d) / (2 kappa_p)`` and ``gamma_p = cos(kappa_p d)``,
    ``S = sum_p alpha_p / (gamma_p - c)``, so the free waves of the periodic track solve

    .. math::

        Q(c) = \\prod_p (\\gamma_p - c) + K_s \\sum_p \\alpha_p \\prod_{q \\ne p} (\\gamma_q - c) = 0 .

    Parameters
    ----------
    n_pairs : int, optional
        ``P``, the number of pairs of the free rail (2 for the built-in rails). Default 2.

    Returns
    -------
    sympy.Poly
        ``Q(c)`` over symbols ``alpha_p``, ``gamma_p``, ``K_s``.
    """
    alphas = sp.symbols(f"alpha1:{n_pairs + 1}")
    gammas = sp.symbols(f"gamma1:{n_pairs + 1}")
    Ks = sp.Symbol("K_s")
    Q = sp.Mul(*[g - c for g in gammas])
    for i, a in enumerate(alphas):
        Q += Ks * a * sp.Mul(*[g - c for j, g in enumerate(gammas) if j != i])
    return sp.Poly(sp.expand(Q), c)


def moving_load_harmonic() -> sp.Expr:
    """The amplitude ``a_n`` of a moving harmonic load as an integral over ``beta`` (docs/periodic.md,
    :eq:`eq-moving-an`).

    A force ``F exp(i W t)`` at ``x' = x0 + V t`` makes the rail under it move
    ``u(t) = F exp(i W t) sum_n a_n exp(i 2 pi n V t / d)`` with

    .. math::

        a_n = \\delta_{n0}\\,\\frac{1}{2\\pi}\\int \\hat g(\\beta, \\omega)\\,d\\beta
        - \\frac{e^{i 2\\pi n x_0/d}}{2\\pi d} \\int \\frac{K_s(\\omega)\\,\\hat g(\\beta,\\omega)\\,
        \\hat g(\\beta - 2\\pi n/d,\\omega)}{1 + K_s(\\omega)\\,S(\\beta,\\omega)}\\,d\\beta,
        \\qquad \\omega = W + V\\beta .

    Returns
    -------
    sympy.Expr
        ``a_n`` with ``ghat``, ``K_s`` and ``S`` as undefined functions, integrals unevaluated.
    """
    g = sp.Function(r"\hat{g}")
    Ks = sp.Function("K_s")
    S = sp.Function("S")
    w = W + V * beta
    free = sp.KroneckerDelta(n, 0) * sp.Integral(g(beta, w), (beta, -sp.oo, sp.oo)) / (2 * sp.pi)
    support = sp.Integral(Ks(w) * g(beta, w) * g(beta - 2 * sp.pi * n / d, w) / (1 + Ks(w) * S(beta, w)),
                          (beta, -sp.oo, sp.oo))
    return free - sp.exp(sp.I * 2 * sp.pi * n * x0 / d) * support / (2 * sp.pi * d)


@dataclass(frozen=True)
class PeriodicDerivation:
    """Every step of the derivation for a track on discrete supports, printable with :meth:`latex`.

    Built by :func:`derive_periodic` (and :func:`symbogie.symbolic.derive` for a
    discrete track).

    Attributes
    ----------
    signature : str
        The track's :attr:`~symbogie.Track.signature` (rail and chain).
    spacing : float
        ``d`` [m].
    rail_equations : tuple of sympy.Expr
        The free rail's fixed-frame equations (:func:`rail_operator`).
    operator : sympy.Matrix
        ``L(k, w)`` of the free rail.
    receptance : tuple of sympy.Poly
        ``(N(s), D(s))`` of :func:`wavenumber_receptance`.
    support_stiffness : sympy.Expr
        ``K_s(w)`` of :func:`support_stiffness`.
    lattice_sum : sympy.Expr
        The closed form of :func:`lattice_sum` for this rail.
    floquet : sympy.Poly
        :func:`floquet_polynomial`.
    moving_load : sympy.Expr
        :func:`moving_load_harmonic`.
    chain : str, optional
        The support chain's topology when the signature does not carry it (a rail of the user's
        own, ``'U-<hash>'``).
    """

    signature: str
    spacing: float
    rail_equations: tuple
    operator: sp.Matrix
    receptance: tuple
    support_stiffness: sp.Expr
    lattice_sum: sp.Expr
    floquet: sp.Poly
    moving_load: sp.Expr
    chain: str = ""

    @property
    def topology(self) -> str:
        """The support chain's topology (``'SMS'``)."""
        if self.chain:
            return self.chain
        return "".join(code[0] for code in split_signature(self.signature)[1])

    def latex(self) -> str:
        """A LaTeX fragment with every step."""
        num, den = self.receptance
        ghat = sp.Function(r"\hat{g}")(k, omega)
        parts = [rf"\textbf{{Free rail, fixed frame (supports every }} d = {self.spacing:g}\text{{ m}}):"]
        parts += [sp.latex(sp.Eq(e, 0)) for e in self.rail_equations]
        parts += [r"\textbf{Operator } L(k,\omega):", "L = " + sp.latex(self.operator)]
        parts += [r"\textbf{Wavenumber receptance } (s = k^2):",
                  sp.latex(ghat) + " = " + sp.latex(num.as_expr() / den.as_expr())]
        parts += [r"\textbf{Support stiffness:}", "K_s = " + sp.latex(self.support_stiffness)]
        parts += [r"\textbf{Lattice sum:}", r"S(b,\omega) = " + sp.latex(lattice_sum())]
        parts += [r"\textbf{Floquet waves } (c = \cos b d):", "0 = " + sp.latex(self.floquet.as_expr())]
        parts += [r"\textbf{Moving harmonic load:}", "a_n = " + sp.latex(self.moving_load)]
        return "\n\n".join(parts)


def derive_periodic(track: Track) -> PeriodicDerivation:
    """Run every step of the periodic derivation for a track on discrete supports.

    Parameters
    ----------
    track : Track or CustomTrack
        A track with a :attr:`~symbogie.Track.spacing`: a built-in rail, or a rail of the user's own
        (its equations, :func:`custom_rail`) on discrete supports.

    Returns
    -------
    PeriodicDerivation
        Rail equations, operator, ``ghat``, ``K_s``, lattice sum, Floquet polynomial, ``a_n``.

    Raises
    ------
    ValueError
        If ``track`` is not a Track on discrete supports.
    """
    if not isinstance(track, (Track, CustomTrack)) or track.spacing is None:
        raise ValueError(f"track: expected a Track on discrete supports (with a spacing), got {track!r}")
    rail = custom_rail(track) if isinstance(track, CustomTrack) else track.rail
    eqs, L, _ = rail_operator(rail)
    receptance = wavenumber_receptance(rail)
    return PeriodicDerivation(
        signature=track.signature,
        spacing=float(track.spacing),
        rail_equations=eqs,
        operator=L,
        receptance=receptance,
        support_stiffness=support_stiffness(track.topology),
        lattice_sum=lattice_sum(rail),
        floquet=floquet_polynomial(receptance[1].degree()),
        moving_load=moving_load_harmonic(),
        chain=track.topology,
    )


# ------------------------------------------------------------------ code generation
def _kernel_rail(key: str, source: str):
    """The rail a kernel key stands for: a built-in code, or a user's rail rebuilt from its source."""
    if not key.startswith("U-"):
        return key
    spec = custom_rail(source)
    if spec.signature != key:
        raise ValueError(f"source: the equations hash to {spec.signature!r}, not to the key {key!r}")
    return spec


class _Printer(PythonCodePrinter):
    def _print_ImaginaryUnit(self, expr):  # noqa: N802 - SymPy's naming
        return "1j"


def _function(signature: str, doc: list, assignments, returns: str) -> str:
    lines = ["", f"def {signature}:", '    """' + doc[0]] + [f"    {line}" if line else "" for line in doc[1:]]
    lines += ['    """']
    lines += [f"    {sym} = {expr}" for sym, expr in assignments]
    lines += [f"    return {returns}", ""]
    return "\n".join(lines)


def _module(header: str, constants: dict, signature: str, doc: list, assignments, returns: str) -> str:
    lines = [f'"""{header} Generated by symbogie.symbolic.periodic; do not edit."""', "", "import numpy as np", ""]
    lines += [f"{name} = {value!r}" for name, value in constants.items()]
    return "\n".join(lines) + "\n\n" + _function(signature, doc, assignments, returns)


def _stacked(printer, names, groups, labels):
    """Assignments that stack each group of coefficient expressions (after CSE) into an array, and the return."""
    exprs = [sp.expand(e) for g in groups for e in g]
    repl, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), optimizations="basic")
    out = [printer.doprint(e) for e in reduced]
    zero = f"np.zeros(np.broadcast({', '.join(names)}).shape, dtype=complex)"
    assign = [(str(a), printer.doprint(e)) for a, e in repl] + [("_zero", zero)]
    start = 0
    for g, label in zip(groups, labels):
        assign.append((label, "np.stack((" + ", ".join(f"_zero + ({o})" for o in out[start:start + len(g)]) + ",))"))
        start += len(g)
    return assign, ", ".join(labels)


def kernel_source(kind: str, key: str, generator_version: str, source: str = "") -> str:
    """Python source of a NumPy kernel of the periodic track: a free rail or a support chain.

    Parameters
    ----------
    kind : str
        ``'rail'`` (``key`` a rail code: ``'EB'``, ``'EBN'``, ``'T'``, ``'TN'``) or ``'support'``
        (``key`` a topology such as ``'SMS'``).
    key : str
        See ``kind``.
    generator_version : str
        Written into the module; the numeric floor loads a kernel only if it equals its own.
    source : str, optional
        For a rail of the user's own (``key`` its ``'U-<hash>'``): the ``srepr`` of its equations
        (:attr:`~symbogie.model.custom_track.CustomTrack.source`).

    Returns
    -------
    str
        A module with ``polynomials(omega, EI, m1, ...)`` returning the coefficients of ``N(s)`` and
        ``D(s)`` in descending powers of ``s`` (rail), or ``stiffness(omega, k1, c1, ...)`` returning
        ``K_s`` (support). Deterministic.

    Raises
    ------
    ValueError
        For an unknown ``kind`` or ``key``.
    """
    printer = _Printer({"fully_qualified_modules": False})
    if kind == "rail":
        rail = _kernel_rail(key, source)
        num, den = wavenumber_receptance(rail)
        names = ("omega",) + tuple(str(p) for p in rail_operator(rail)[2])
        consts = {"RAIL": key, "GENERATOR_VERSION": generator_version, "ARGUMENTS": names,
                  "DEGREE_N": num.degree(), "DEGREE_D": den.degree()}
        first = _module(f"NumPy kernel of the free rail {key!r}: ghat(k, omega) = N(k^2) / D(k^2).", consts,
                        f"polynomials({', '.join(names)})",
                        [f"Coefficients of N(s) and D(s), ghat = N/D, s = k^2, descending powers (rail {key!r}).", "",
                         f"Arguments: {', '.join(names)} (EI may be complex: EI (1 + i eta sign(omega))).", ""],
                        *_stacked(printer, names, [num.all_coeffs(), den.all_coeffs()], ("N", "D")))
        wnames = ("W", "V") + names[1:]
        line = [sp.Poly(sp.expand(e.as_expr().subs({s: beta**2, omega: W + V * beta})), beta) for e in (num, den)]
        second = _function(f"moving({', '.join(wnames)})",
                           ["N(beta^2, W + V beta) and D(beta^2, W + V beta) in descending powers of beta.", "",
                            "The free rail on the line omega = W + V beta of a moving load (EI fixed on each side",
                            "of beta = -W/V).", ""],
                           *_stacked(printer, wnames, [line[0].all_coeffs(), line[1].all_coeffs()], ("N", "D")))
        return first + "\n" + second
    if kind == "support":
        Ks = support_stiffness(key)
        names = ("omega",) + tuple(str(p) for p in builtin_spec(key).parameters if str(p) not in ("EI", "m1"))
        numer, denom = sp.fraction(sp.together(Ks))
        repl, reduced = sp.cse([sp.expand(numer), sp.expand(denom)], symbols=sp.numbered_symbols("x"),
                               optimizations="basic")
        assign = [(str(a), printer.doprint(e)) for a, e in repl]
        assign += [("top", printer.doprint(reduced[0])), ("bottom", printer.doprint(reduced[1]))]
        doc = [f"Dynamic stiffness K_s(omega) [N/m] at the top of one support {key!r}.", "",
               f"Arguments: {', '.join(names)} (values per support: [N/m], [N s/m], [kg]).", ""]
        consts = {"TOPOLOGY": key, "GENERATOR_VERSION": generator_version, "ARGUMENTS": names}
        return _module(f"NumPy kernel of the support chain {key!r}: K_s(omega).", consts,
                       f"stiffness({', '.join(names)})", doc, assign, "top / bottom")
    raise ValueError(f"kind: expected 'rail' or 'support', got {kind!r}")
