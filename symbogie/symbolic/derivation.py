"""Symbolic derivation of the moving-frame track model (SymPy).

Every step of the path from the fixed-frame equations to the residue-form
Green's function is a function here, returns SymPy objects, and can be printed
as LaTeX (:func:`sympy.latex`). The chain of support layers is data (a
topology string such as ``'SMS'`` or a :class:`symbogie.Track`), so one, two,
three or any number of layers go through the same code.

Steps (docs/theory.md, :ref:`theory-fixed-frame` to :ref:`theory-residue`; paper eqs 2, 5, 6, 9, 10):

1. :func:`fixed_frame_equations` -- the PDEs in ``(x', t)``, paper eq (2).
2. :func:`moving_frame_equations` -- the substitution ``x' = x + V t``
   performed by SymPy's chain rule, paper eqs (5)-(6).
3. :func:`operator_matrix` -- harmonic substitution ``exp(i w t)``: the operator
   matrix ``L(D; w, V)``, paper eq (9) as corrected in docs/slips.md, :ref:`slips-determinant` and
   :ref:`slips-damping-symbol`.
4. :func:`characteristic_polynomial`, :func:`rail_cofactor` -- ``P(lambda) =
   det L`` and the rail cofactor ``N(lambda)``.
5. :func:`greens_function` -- the residue form
   ``G(s) = +- sum N(lambda_j) exp(lambda_j s) / P'(lambda_j)``.

Variants (docs/variants.md, :ref:`variants-rail` and :ref:`variants-supports`): a Timoshenko
rail adds the rotation field ``psi`` (``kGA``, ``rhoI``), an axial force ``N_a`` adds
``-N_a w_x'x'`` to the rail, a Pasternak spring ``Gj`` adds ``-Gj du_x'x'`` to its force, a beam layer
``EIj u_x'x'x'x'``. Every chain is first written as a :class:`VariantSpec`
(fields, fixed-frame equations, parameters in kernel order, the loaded field;
:mod:`symbogie.symbolic.spec`); a user's own variant is a ``VariantSpec`` written by hand
(:mod:`symbogie.symbolic.custom`) and goes through the same steps.

Symbols: ``x`` moving-frame coordinate [m] (positive ahead), ``xp`` the fixed
coordinate ``x'``, ``t`` time [s], ``V`` speed [m/s], ``omega`` circular
frequency [rad/s], ``lam`` the wavenumber-like root variable ``lambda`` [1/m]
(``d/dx -> lambda``), ``EI``, ``m1`` the rail, ``kj, cj`` spring ``j``,
``mj`` mass layer (node) ``j``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from ..model.custom_track import CustomTrack
from ..model.track import Track, parameter_symbols, split_signature
from ..model.validate import InputTypeError
from .spec import D, F, V, VariantSpec, lam, omega, s, spec_from_source, t, x, xi, xp

__all__ = [
    "Derivation",
    "derive",
    "symbols_for",
    "fixed_frame_equations",
    "moving_frame_equations",
    "operator_matrix",
    "characteristic_polynomial",
    "rail_cofactor",
    "greens_function",
    "VariantSpec",
    "builtin_spec",
    "resolve_chain",
    "unknowns",
]


def resolve_chain(chain) -> VariantSpec:
    """The :class:`VariantSpec` of a chain given in any accepted form.

    Parameters
    ----------
    chain : Track or CustomTrack or str or VariantSpec
        A track, a user's variant, a signature (``'SMS'``, ``'T-S-M-S'``) or a spec.

    Returns
    -------
    VariantSpec
        Its fields, equations, parameters and loaded field.

    Raises
    ------
    ValueError
        For anything else (the message names ``chain``) or an invalid signature.
    """
    if isinstance(chain, VariantSpec):
        return chain
    if isinstance(chain, CustomTrack):
        return spec_from_source(chain.source)
    if isinstance(chain, Track):
        return builtin_spec(chain.signature)
    if isinstance(chain, str) and chain:
        if "-" not in chain and not set(chain) <= {"S", "M"}:
            raise ValueError(f"chain: expected a Track or a topology string like 'SMS', got {chain!r}")
        return builtin_spec(chain)
    raise InputTypeError(f"chain: expected a Track or a topology string like 'SMS', got {chain!r}")


def symbols_for(chain) -> dict[str, sp.Symbol]:
    """The physical-parameter symbols of a chain, keyed by name (``EI``, ``m1``, ``k1`` ...).

    All are declared positive, except dampings, Pasternak shear stiffnesses,
    beam-layer bending stiffnesses and the rotary inertia (nonnegative) and the
    axial force ``N_a`` (real, tension positive).

    Parameters
    ----------
    chain : Track or str or VariantSpec
        The support chain: a :class:`symbogie.Track`, its signature
        (``'SMS'``, ``'T-S-M-S'``; a bare topology of ``'S'`` spring and ``'M'``
        mass, from the rail down, is a plain Euler-Bernoulli chain), or a
        :class:`VariantSpec`.

    Returns
    -------
    dict of str to sympy.Symbol
        ``EI`` [N m^2], ``m1`` [kg/m], [``kGA`` [N], ``rhoI`` [kg m]],
        [``N_a`` [N]], then per spring ``kj`` [N/m^2], ``cj`` [N s/m^2],
        [``Gj`` [N]] and per mass layer ``mj`` [kg/m], [``EIj`` [N m^2]], in
        kernel argument order.

    Raises
    ------
    ValueError
        If ``chain`` is not a Track, a VariantSpec or a valid signature (the
        message names ``chain``, ``signature`` or ``support[i].kind``).
    """
    return {str(p): p for p in resolve_chain(chain).parameters}


def _symbols(names) -> dict[str, sp.Symbol]:
    out = {}
    for name in names:
        if name == "N_a":
            out[name] = sp.Symbol(name, real=True)
        elif name.startswith(("c", "G", "rhoI")) or (name.startswith("EI") and name != "EI"):
            out[name] = sp.Symbol(name, nonnegative=True, real=True)
        else:
            out[name] = sp.Symbol(name, positive=True)
    return out


def _check_chain(sig: str) -> None:
    """Alternation and the final spring, with the messages of :class:`symbogie.Track`."""
    _, layers = split_signature(sig)
    kind = {"S": "spring", "M": "mass"}
    for i, code in enumerate(layers):
        expected = "S" if i % 2 == 0 else "M"
        if code[0] != expected:
            raise ValueError(
                f"support[{i}].kind: expected {kind[expected]!r} (layers alternate spring, mass, "
                f"spring, ... starting below the rail), got {kind[code[0]]!r}"
            )
    if layers[-1][0] != "S":
        raise ValueError(
            f"support[{len(layers) - 1}].kind: the chain must end in a spring to rigid ground, got 'mass'"
        )


@cache
def builtin_spec(signature: str) -> VariantSpec:
    """The fixed-frame equations of a built-in chain (docs/theory.md, :eq:`eq-fixed`; docs/variants.md).

    Node 1 is the rail (``w1``; a Timoshenko rail adds its rotation ``psi``),
    node ``j+1`` the ``j``-th mass layer; spring ``j`` joins node ``j`` to
    node ``j+1`` (the last spring to rigid ground) with the force density
    ``kj du + cj du_t - Gj du_x'x'`` on the node above, ``du = u_above - u_below``:

    .. math::

        \\text{EB: } m_1 \\ddot w_1 + EI\\,w_1'''' - N_a w_1'' + s_1 = q,

        \\text{T: } m_1 \\ddot w_1 - kGA\\,(w_1'' - \\psi') - N_a w_1'' + s_1 = q, \\quad
        \\rho I\\,\\ddot\\psi - EI\\,\\psi'' - kGA\\,(w_1' - \\psi) = 0,

        m_j \\ddot w_j + EI_j w_j'''' + s_j - s_{j-1} = 0 .

    Parameters
    ----------
    signature : str
        A :attr:`symbogie.Track.signature` (``'SMS'``, ``'T-S-M-S'``, ...).

    Returns
    -------
    VariantSpec
        Fields, equations without the load, parameters in kernel order, load on field 0.

    Raises
    ------
    ValueError
        For an unknown signature or a chain that does not alternate or end in a spring.
    """
    _check_chain(signature)
    rail, layers = split_signature(signature)
    p = _symbols(parameter_symbols(signature))
    n_nodes = 1 + sum(c.startswith("M") for c in layers)
    w = [sp.Function(f"w{j}") for j in range(1, n_nodes + 1)]
    W = [f(xp, t) for f in w]
    fields = [w[0]]
    Na = p.get("N_a", sp.Integer(0))
    rail_eq = p["m1"] * sp.diff(W[0], t, 2) - Na * sp.diff(W[0], xp, 2)
    if rail.startswith("T"):
        psi = sp.Function("psi")
        Psi = psi(xp, t)
        fields.append(psi)
        rail_eq += -p["kGA"] * (sp.diff(W[0], xp, 2) - sp.diff(Psi, xp))
        rot = p["rhoI"] * sp.diff(Psi, t, 2) - p["EI"] * sp.diff(Psi, xp, 2) - p["kGA"] * (sp.diff(W[0], xp) - Psi)
        eqs = [rail_eq, rot]
    else:
        eqs = [rail_eq + p["EI"] * sp.diff(W[0], xp, 4)]
    node_eq = {0: 0}  # node -> index of its equation
    node = 0
    for code in layers:
        if code.startswith("M"):
            node += 1
            fields.append(w[node])
            node_eq[node] = len(eqs)
            e = p[f"m{node + 1}"] * sp.diff(W[node], t, 2)
            if code == "MB":
                e += p[f"EI{node + 1}"] * sp.diff(W[node], xp, 4)
            eqs.append(e)
    node, spring = 0, 0
    for code in layers:
        if code.startswith("M"):
            node += 1
            continue
        spring += 1
        du = W[node] - (W[node + 1] if node + 1 < n_nodes else sp.Integer(0))  # the last spring: rigid ground
        force = p[f"k{spring}"] * du + p[f"c{spring}"] * sp.diff(du, t)
        if code == "SG":
            force -= p[f"G{spring}"] * sp.diff(du, xp, 2)
        eqs[node_eq[node]] += force
        if node + 1 < n_nodes:
            eqs[node_eq[node + 1]] -= force
    return VariantSpec(
        signature=signature,
        fields=tuple(fields),
        equations=tuple(sp.expand(e) for e in eqs),
        parameters=tuple(p[n] for n in parameter_symbols(signature)),
        load_field=0,
    )


def fixed_frame_equations(chain) -> list[sp.Expr]:
    """Step 1: the equations of motion in the fixed frame ``(x', t)``.

    Node 1 is the rail, node ``j+1`` the ``j``-th mass layer; spring ``j``
    joins node ``j`` to node ``j+1`` (the last spring to rigid ground). Each
    returned expression equals zero; the loaded field's equation carries the
    moving point load ``F(t) delta(x' - V t - xi)`` (a load at moving-frame
    position ``xi``). These are the track equations of docs/theory.md, :eq:`eq-fixed`
    (paper eq 2), generalised to any chain and to the variants of
    :func:`builtin_spec`; for the paper's ``'SMS'`` chain

    .. math::

        EI\\,\\partial_{x'}^4 w_1 + m_1 \\ddot w_1 + c_1(\\dot w_1 - \\dot w_2) + k_1(w_1 - w_2)
        = F(t)\\,\\delta(x' - Vt - \\xi),

        m_2 \\ddot w_2 + c_1(\\dot w_2 - \\dot w_1) + c_2 \\dot w_2 + k_1(w_2 - w_1) + k_2 w_2 = 0,

    displacements positive downward.

    Parameters
    ----------
    chain : Track or str or VariantSpec
        The support chain: a :class:`symbogie.Track`, its signature (``'SMS'``,
        ``'T-S-M-S'``; a bare topology of ``'S'`` spring and ``'M'`` mass, from
        the rail down) or a :class:`VariantSpec`.

    Returns
    -------
    list of sympy.Expr
        ``lhs - rhs`` of each equation, loaded field first for built-in chains,
        unknowns ``w1(x', t)``, ...

    Raises
    ------
    ValueError
        If ``chain`` is not a Track, a VariantSpec or a valid signature (the
        message names ``chain``, ``signature`` or ``support[i].kind``).
    """
    spec = resolve_chain(chain)
    eqs = list(spec.equations)
    eqs[spec.load_field] -= F(t) * sp.DiracDelta(xp - V * t - xi)
    return [sp.expand(e) for e in eqs]


def unknowns(chain, frame: str = "moving") -> list[sp.Expr]:
    """The fields ``w_j(x', t)`` (``frame='fixed'``) or ``w_j(x, t)`` (moving), in equation order.

    Parameters
    ----------
    chain : Track or str or VariantSpec
        The support chain (as for :func:`fixed_frame_equations`).
    frame : str, optional
        ``'moving'`` (default) or ``'fixed'``.

    Returns
    -------
    list of sympy.Expr
        The applied field functions.
    """
    arg = xp if frame == "fixed" else x
    return [f(arg, t) for f in resolve_chain(chain).fields]


def moving_frame_equations(chain) -> list[sp.Expr]:
    """Step 2: the equations in the frame moving with the load, ``x = x' - V t``.

    Each fixed-frame unknown ``w_j(x', t)`` is replaced by ``w_j(x' - V t, t)``
    and the derivatives are expanded by SymPy's chain rule, then ``x' = x + V t``:
    ``d/dx' -> d/dx``, ``d/dt -> d/dt - V d/dx`` (paper eq 5, docs/theory.md, :eq:`eq-moving`).
    The moving point load becomes ``F(t) delta(x - xi)`` (paper eq 6, docs/theory.md, :eq:`eq-moving-rail`).

    Parameters
    ----------
    chain : Track or str or VariantSpec
        The support chain: a :class:`symbogie.Track`, its signature (``'SMS'``,
        ``'T-S-M-S'``; a bare topology of ``'S'`` spring and ``'M'`` mass, from
        the rail down) or a :class:`VariantSpec`.

    Returns
    -------
    list of sympy.Expr
        ``lhs - rhs`` of each equation, rail first, unknowns ``w1(x, t)``, ...

    Raises
    ------
    ValueError
        If ``chain`` is neither a Track nor a topology string of ``'S'`` and
        ``'M'`` (the message names ``chain``), or the string does not
        alternate or end in a spring (the message names ``support[i].kind``).
    """
    fixed = fixed_frame_equations(chain)
    u = resolve_chain(chain).fields
    n = len(u)
    out = []
    for e in fixed:
        for j in range(n):
            e = e.subs(u[j](xp, t), u[j](xp - V * t, t))
        e = e.doit().subs(xp, x + V * t).doit()
        out.append(sp.expand(e))
    return out


def _harmonic_rows(chain) -> sp.Matrix:
    """Apply ``w_j(x, t) = A_j exp(lam x + i w t)`` to the moving-frame equations."""
    eqs = moving_frame_equations(chain)
    n = len(eqs)
    amps = sp.symbols(f"A1:{n + 1}")
    ws = unknowns(chain)
    phase = sp.exp(lam * x + sp.I * omega * t)
    rows = []
    for e in eqs:
        e = e.subs(F(t), 0).subs(sp.DiracDelta(x - xi), 0)  # homogeneous part
        for j in range(n):
            e = e.subs(ws[j], amps[j] * phase)
        e = sp.expand(e.doit() / phase)  # every term carries the same exp(...): it cancels as it is built
        if e.has(sp.exp):  # pragma: no cover - a user's equations with another exponential
            e = sp.expand(sp.simplify(e))
        rows.append([sp.expand(e.coeff(amps[j])) for j in range(n)])
    return sp.Matrix(rows)


@cache
def _operator_matrix_cached(spec: VariantSpec) -> sp.Matrix:
    return _harmonic_rows(spec)


def operator_matrix(chain, variable: sp.Symbol = lam) -> sp.Matrix:
    """Step 3: the harmonic operator matrix ``L`` (paper eq 9, corrected).

    With all fields ``~ exp(i w t)`` the moving-frame equations become
    ``L(d/dx; w, V) W = [delta(x - xi), 0, ...]^T``. Returned as a matrix of
    polynomials in ``variable``: pass :data:`lam` (default) for the symbol of
    the operator (``d/dx -> lambda``, i.e. ``W ~ exp(lambda x)``) or :data:`D`
    to print it as an operator in ``D = d/dx``. For the paper's chain
    (docs/theory.md, :eq:`eq-L`; any chain: :eq:`eq-L-general`):

    .. math::

        L_{11} = EI D^4 + m_1 V^2 D^2 - V(c_1 + 2 i \\omega m_1) D + k_1 - \\omega^2 m_1 + i \\omega c_1,

        L_{12} = L_{21} = c_1 V D - k_1 - i \\omega c_1,

        L_{22} = m_2 V^2 D^2 - V(c_1 + c_2 + 2 i \\omega m_2) D + k_1 + k_2 - \\omega^2 m_2 + i \\omega (c_1 + c_2).

    Parameters
    ----------
    chain : Track or str or VariantSpec
        The support chain: a :class:`symbogie.Track`, its signature (``'SMS'``,
        ``'T-S-M-S'``; a bare topology of ``'S'`` spring and ``'M'`` mass, from
        the rail down) or a :class:`VariantSpec`.
    variable : sympy.Symbol, optional
        The symbol that stands for ``d/dx`` in the result: :data:`lam`
        (default) or :data:`D`.

    Returns
    -------
    sympy.Matrix
        ``L``, square of size ``1 + (number of mass layers)``, rail first;
        tridiagonal.

    Raises
    ------
    ValueError
        If ``chain`` is neither a Track nor a topology string of ``'S'`` and
        ``'M'`` (the message names ``chain``), or the string does not
        alternate or end in a spring (the message names ``support[i].kind``).
    """
    L = _operator_matrix_cached(resolve_chain(chain))
    return L if variable is lam else L.subs(lam, variable)


def _det_poly(L: sp.Matrix) -> sp.Poly:
    """``det L`` as a polynomial in ``lambda``, by cofactor expansion in a sparse polynomial ring.

    The same determinant as ``L.det()``, but every product is a product of
    :class:`sympy.Poly` in all the symbols (``lambda``, ``omega``, ``V`` and the
    parameters, Gaussian rationals), which is much faster than expanding the
    expression; the result is regrouped by powers of ``lambda``.
    """
    gens = sorted(L.free_symbols - {lam}, key=str)
    ring = [[sp.Poly(e, lam, *gens, domain="QQ_I") for e in row] for row in L.tolist()]

    def det(M):
        if len(M) == 1:
            return M[0][0]
        total = None
        for j, a in enumerate(M[0]):
            if a.is_zero:
                continue
            term = a * det([row[:j] + row[j + 1 :] for row in M[1:]])
            total = (term if j % 2 == 0 else -term) if total is None else (total + term if j % 2 == 0 else total - term)
        return total if total is not None else sp.Poly(0, lam, *gens, domain="QQ_I")

    return sp.Poly(det(ring).as_expr(), lam)


def characteristic_polynomial(chain) -> sp.Poly:
    """Step 4: ``P(lambda) = det L(lambda)`` as a polynomial in ``lambda``.

    Its coefficients are expressions in ``omega``, ``V`` and the parameters.
    Degree ``4 + 2 * (number of mass layers)`` for ``V != 0``, 4 for ``V = 0``.
    (The paper writes ``L11 L22``; the determinant ``L11 L22 - L12 L21`` is
    right, docs/theory.md, :eq:`eq-P`.)

    Parameters
    ----------
    chain : Track or str or VariantSpec
        The support chain: a :class:`symbogie.Track`, its signature (``'SMS'``,
        ``'T-S-M-S'``; a bare topology of ``'S'`` spring and ``'M'`` mass, from
        the rail down) or a :class:`VariantSpec`.

    Returns
    -------
    sympy.Poly
        ``P`` in the generator ``lambda``.

    Raises
    ------
    ValueError
        If ``chain`` is neither a Track nor a topology string of ``'S'`` and
        ``'M'`` (the message names ``chain``), or the string does not
        alternate or end in a spring (the message names ``support[i].kind``).
    """
    L = operator_matrix(chain)
    return _det_poly(L)


def rail_cofactor(chain) -> sp.Poly:
    """Step 4: the rail cofactor ``N(lambda)`` (Cramer's rule: ``W1 = N / P``).

    The determinant of ``L`` without the rail's row and column; ``1`` for a
    single pad on rigid ground. By Cramer's rule the rail responds through it
    (docs/theory.md, :eq:`eq-N`); for the paper's chain ``N = L22``:

    .. math::

        N(\\lambda) = m_2 V^2 \\lambda^2 - V(c_1 + c_2 + 2 i \\omega m_2)\\lambda
        + k_1 + k_2 - \\omega^2 m_2 + i \\omega (c_1 + c_2).

    Parameters
    ----------
    chain : Track or str or VariantSpec
        The support chain: a :class:`symbogie.Track`, its signature (``'SMS'``,
        ``'T-S-M-S'``; a bare topology of ``'S'`` spring and ``'M'`` mass, from
        the rail down) or a :class:`VariantSpec`.

    Returns
    -------
    sympy.Poly
        ``N`` in the generator ``lambda``.

    Raises
    ------
    ValueError
        If ``chain`` is neither a Track nor a topology string of ``'S'`` and
        ``'M'`` (the message names ``chain``), or the string does not
        alternate or end in a spring (the message names ``support[i].kind``).
    """
    L = operator_matrix(chain)
    if L.shape[0] == 1:
        return sp.Poly(sp.Integer(1), lam)
    k = resolve_chain(chain).load_field
    keep = [i for i in range(L.shape[0]) if i != k]
    return _det_poly(L.extract(keep, keep))


def greens_function(chain) -> sp.Expr:
    """Step 5: the residue form of the rail's Green's function (a SymPy template).

    ``G(s) = sum_{Re lambda_j < 0} N(lambda_j) e^{lambda_j s} / P'(lambda_j)``
    for ``s = x - xi > 0`` and ``-sum_{Re lambda_j > 0} (...)`` for ``s < 0``,
    where ``lambda_j`` are the roots of ``P``. Returned as a
    :class:`sympy.Piecewise` over abstract roots, for printing; numbers come
    from :mod:`symbogie.numeric.green`. docs/theory.md, :eq:`eq-residue`:

    .. math::

        G(s) = \\begin{cases}
        \\sum_{\\operatorname{Re}\\lambda_j < 0} N(\\lambda_j) e^{\\lambda_j s} / P'(\\lambda_j), & s \\ge 0, \\\\
        -\\sum_{\\operatorname{Re}\\lambda_j > 0} N(\\lambda_j) e^{\\lambda_j s} / P'(\\lambda_j), & s < 0.
        \\end{cases}

    Undamped roots on ``Re lambda = 0`` get their side by limiting absorption
    in the numerics (:mod:`symbogie.numeric.green`), not here.

    Parameters
    ----------
    chain : Track or str
        The support chain. Accepted for a uniform API; the template is the
        same for every chain (it is not validated here).

    Returns
    -------
    sympy.Piecewise
        ``G(s)`` over abstract roots ``lambda_j``: ``n_-`` left ones for
        ``s >= 0``, ``n_+`` right ones otherwise.
    """
    j = sp.Symbol("j", integer=True)
    lj = sp.Indexed(sp.IndexedBase(r"\lambda"), j)
    Pn = sp.Function("P")
    Nn = sp.Function("N")
    term = Nn(lj) * sp.exp(lj * s) / sp.Subs(sp.Derivative(Pn(lam), lam), lam, lj)
    left = sp.Sum(term, (j, 1, sp.Symbol(r"n_{-}", integer=True)))
    right = -sp.Sum(term, (j, 1, sp.Symbol(r"n_{+}", integer=True)))
    return sp.Piecewise((left, s >= 0), (right, True))


@dataclass(frozen=True)
class Derivation:
    """All steps of the derivation for one chain, each printable with :meth:`latex`.

    Built by :func:`derive`.

    Attributes
    ----------
    topology : str
        The chain's topology, e.g. ``'SMS'``.
    signature : str
        The variant's signature (its kernel key), e.g. ``'SMS'`` or ``'T-S-M-S'``.
    fixed_frame : tuple of sympy.Expr
        Step 1, :func:`fixed_frame_equations` (docs/theory.md, :eq:`eq-fixed`).
    moving_frame : tuple of sympy.Expr
        Step 2, :func:`moving_frame_equations` (paper eqs 5-6).
    operator : sympy.Matrix
        Step 3, :func:`operator_matrix` in ``lambda`` (docs/theory.md, :eq:`eq-L-general`).
    P : sympy.Poly
        Step 4, :func:`characteristic_polynomial`, ``det L``.
    N : sympy.Poly
        Step 4, :func:`rail_cofactor`.
    """

    topology: str
    signature: str
    fixed_frame: tuple
    moving_frame: tuple
    operator: sp.Matrix
    P: sp.Poly
    N: sp.Poly

    def degree(self, moving: bool = True) -> int:
        """Degree of ``P`` in ``lambda`` for ``V != 0`` (``moving=True``) or ``V = 0``.

        Parameters
        ----------
        moving : bool, optional
            True (default) for a moving load, ``V != 0``; False for ``V = 0``.

        Returns
        -------
        int
            ``4 + 2 * (number of mass layers)`` if moving, else 4.
        """
        if moving:
            return self.P.degree()
        return sp.Poly(self.P.as_expr().subs(V, 0), lam).degree()

    def latex(self) -> str:
        """A LaTeX document fragment with every step."""
        parts = [r"\textbf{Fixed frame } (x', t):"]
        parts += [sp.latex(sp.Eq(e, 0)) for e in self.fixed_frame]
        parts += [r"\textbf{Moving frame } x = x' - V t:"]
        parts += [sp.latex(sp.Eq(e, 0)) for e in self.moving_frame]
        parts += [r"\textbf{Operator } L(D;\omega,V):", r"L = " + sp.latex(self.operator.subs(lam, D))]
        parts += [r"\textbf{Characteristic polynomial:}", r"P(\lambda) = " + sp.latex(self.P.as_expr())]
        parts += [r"\textbf{Rail cofactor:}", r"N(\lambda) = " + sp.latex(self.N.as_expr())]
        parts += [r"\textbf{Green's function:}", r"G(s) = " + sp.latex(greens_function(self.signature))]
        return "\n\n".join(parts)


def derive(chain) -> Derivation:
    """Run every step for ``chain`` (a :class:`symbogie.Track` or topology like ``'SMS'``).

    Parameters
    ----------
    chain : Track or str or VariantSpec
        The support chain: a :class:`symbogie.Track`, its signature (``'SMS'``,
        ``'T-S-M-S'``; a bare topology of ``'S'`` spring and ``'M'`` mass, from
        the rail down) or a :class:`VariantSpec`.

    Returns
    -------
    Derivation
        Fixed- and moving-frame equations, operator matrix, ``P`` and ``N``.

    Raises
    ------
    ValueError
        If ``chain`` is neither a Track nor a topology string of ``'S'`` and
        ``'M'`` (the message names ``chain``), or the string does not
        alternate or end in a spring (the message names ``support[i].kind``).
    """
    if isinstance(chain, (Track, CustomTrack)) and chain.is_discrete:
        raise ValueError(
            f"track.spacing: {chain.spacing!r} m makes the supports discrete; their derivation is "
            "symbogie.symbolic.derive (which dispatches to symbogie.symbolic.periodic.derive_periodic)"
        )
    spec = resolve_chain(chain)
    return Derivation(
        topology=spec.topology,
        signature=spec.signature,
        fixed_frame=tuple(fixed_frame_equations(spec)),
        moving_frame=tuple(moving_frame_equations(spec)),
        operator=operator_matrix(spec),
        P=characteristic_polynomial(spec),
        N=rail_cofactor(spec),
    )
