"""A track model as equations: the VariantSpec type, the symbols of the derivation, a user's variant stored as text.

The input of every step of :mod:`symbogie.symbolic.derivation` is a :class:`VariantSpec`
(fields, fixed-frame equations, parameters in kernel order, the loaded field). A built-in
chain's spec is written by :func:`symbogie.symbolic.derivation.builtin_spec`; a user's variant
(:mod:`symbogie.symbolic.custom`) is stored in its :class:`~symbogie.model.custom_track.CustomTrack`
as the SymPy ``srepr`` of its equations (:func:`variant_source`), from which any process
rebuilds the same spec (:func:`spec_from_source`) and its signature ``'U-<hash>'``.

Symbols: ``x`` moving-frame coordinate [m] (positive ahead), ``xp`` the fixed coordinate
``x'`` [m], ``t`` time [s], ``s`` receiver minus load position [m], ``xi`` the load's
moving-frame position [m], ``V`` speed [m/s], ``omega`` circular frequency [rad/s], ``lam``
the root variable ``lambda`` [1/m] (``d/dx -> lambda``), ``D`` stands for ``d/dx`` in printed
operators, ``F`` the moving point load's amplitude.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import cache

import sympy as sp

from ..model.track import split_signature

__all__ = ["VariantSpec", "variant_source", "variant_spec", "spec_from_source"]

x, xp, t, s, xi = sp.symbols("x x' t s xi", real=True)
V = sp.Symbol("V", real=True)
omega = sp.Symbol("omega", real=True)
lam = sp.Symbol("lambda")
D = sp.Symbol("D")  # stands for d/dx in printed operators
F = sp.Function("F")  # amplitude of the moving point load


@dataclass(frozen=True)
class VariantSpec:
    """A track model as equations: the input of every derivation step.

    Attributes
    ----------
    signature : str
        The kernel key: ``'SMS'``, ``'T-S-M-S'``, ... for built-in chains
        (:attr:`symbogie.Track.signature`), ``'U-<hash>'`` for a user's variant.
    fields : tuple of sympy.Function
        The unknown fields (undefined functions), rail displacement first for
        built-in chains; each is applied to ``(x', t)`` in the equations.
    equations : tuple of sympy.Expr
        Fixed-frame equations ``expr = 0`` in ``(xp, t)``, one per field,
        without the load.
    parameters : tuple of sympy.Symbol
        Physical parameters in kernel argument order (after ``omega, V``).
    load_field : int
        Index of the field (and equation) that carries the moving point load.
    """

    signature: str
    fields: tuple
    equations: tuple
    parameters: tuple
    load_field: int = 0

    @property
    def topology(self) -> str:
        """The chain's topology (``'SMS'``) of a built-in signature; the signature itself otherwise."""
        if self.signature.startswith("U-"):
            return self.signature
        return "".join(c[0] for c in split_signature(self.signature)[1])


def variant_source(equations, fields, parameters, load_field: int) -> str:
    """The SymPy ``srepr`` that stands for a user's variant: its signature is a hash of it, a new process rebuilds it.

    Parameters
    ----------
    equations : sequence of sympy.Expr
        Fixed-frame equations ``= 0`` in ``xp`` and ``t``, one per field.
    fields : sequence of sympy.Function
        The undefined functions, in the order of the equations.
    parameters : sequence of sympy.Symbol
        The physical parameters in kernel argument order.
    load_field : int
        Index of the field that carries the moving point load.

    Returns
    -------
    str
        ``srepr`` of ``(equations, fields applied to (x', t), parameters, load_field)``.
    """
    return sp.srepr(sp.Tuple(sp.Tuple(*equations), sp.Tuple(*[f(xp, t) for f in fields]), sp.Tuple(*parameters),
                             sp.Integer(load_field)))


def variant_spec(equations, fields, parameters, load_field: int) -> VariantSpec:
    """The :class:`VariantSpec` of a user's equations, with the signature ``'U-<hash of their source>'``.

    The equations are not checked here (:func:`symbogie.symbolic.custom.custom_spec` does).

    Parameters
    ----------
    equations : sequence of sympy.Expr
        Fixed-frame equations ``= 0`` in ``xp`` and ``t``, one per field.
    fields : sequence of sympy.Function
        The undefined functions, in the order of the equations.
    parameters : sequence of sympy.Symbol
        The physical parameters in kernel argument order.
    load_field : int
        Index of the field that carries the moving point load.

    Returns
    -------
    VariantSpec
        The spec rebuilt from :func:`variant_source` (the same one every process rebuilds).
    """
    return _spec(variant_source(equations, fields, parameters, load_field))


@cache
def _spec(source: str) -> VariantSpec:
    eqs, applied, params, load = sp.sympify(source)
    sig = "U-" + hashlib.sha256(source.encode()).hexdigest()[:16]
    return VariantSpec(
        signature=sig,
        fields=tuple(a.func for a in applied),
        equations=tuple(eqs),
        parameters=tuple(params),
        load_field=int(load),
    )


def spec_from_source(source: str) -> VariantSpec:
    """The :class:`VariantSpec` stored in a :class:`~symbogie.model.custom_track.CustomTrack`'s ``source``.

    Parameters
    ----------
    source : str
        The SymPy ``srepr`` written by :func:`variant_source`.

    Returns
    -------
    VariantSpec
        The same spec (same signature).

    Raises
    ------
    ValueError
        If ``source`` is not such a text.
    """
    try:
        return _spec(source)
    except (SyntaxError, TypeError, ValueError, sp.SympifyError) as exc:
        raise ValueError(f"source: not the srepr of a symbogie variant ({exc})") from None
