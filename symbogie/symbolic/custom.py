"""Track variants of the user's own: fixed-frame equations in SymPy in, the same pipeline out.

A researcher writes the fixed-frame equations of a track that symbogie does not
ship -- fields of ``(x', t)``, their derivatives in ``x'`` and ``t``, physical
parameters as SymPy symbols -- and names the field that carries the moving
load. :func:`custom_track` checks them, runs every step of
:mod:`symbogie.symbolic.derivation` (moving frame, operator matrix ``L``,
``P = det L``, the loaded field's cofactor ``N``), generates and caches the
NumPy kernel on first use (:func:`symbogie.numeric.kernels.get_kernel`), and
returns a :class:`symbogie.model.custom_track.CustomTrack` that the
receptance, FRF, deflection, resonances and damping study accept like a
built-in track. Example, a rail with Kelvin-Voigt bending damping on a pad
(``EI (1 + eta d/dt) w''''``)::

    import sympy as sp
    from symbogie.symbolic import custom
    from symbogie.symbolic.derivation import t, xp

    EI, m, k, c, eta = sp.symbols("EI m1 k1 c1 eta", positive=True)
    w = sp.Function("w")
    W = w(xp, t)
    rail = EI * (sp.diff(W, xp, 4) + eta * sp.diff(W, xp, 4, t)) + m * sp.diff(W, t, 2) + k * W + c * sp.diff(W, t)
    track = custom.custom_track([rail], [w], {EI: 6.4e6, m: 60.0, k: 3e8, c: 3e4, eta: 1e-4},
                                damping=[c, eta], name="Kelvin-Voigt rail")

The equations must be linear with constant coefficients (the moving-frame
harmonic substitution ``exp(lambda x + i w t)`` must leave no ``x`` or ``t``),
and the loaded field's response must decay: ``deg N < deg P``.

With ``support=`` and ``spacing=`` the equations are the **free rail's** (no support
term), held on that spring/mass chain every ``spacing`` (docs/periodic.md, section "A rail of
your own"): :mod:`symbogie.symbolic.periodic` derives its ``ghat(k, w) = N(k^2)/D(k^2)``
(:func:`symbogie.symbolic.periodic.wavenumber_receptance`, which refuses an operator that is not
a polynomial in ``k``, odd powers of ``k``, no decay, or a rail held to ground) and its lattice
kernel, and the periodic analyses take the track like a built-in one on discrete supports.
"""

from __future__ import annotations

import keyword

import sympy as sp

from ..model.custom_track import CustomTrack
from ..model.validate import InputTypeError
from . import periodic
from .derivation import characteristic_polynomial, operator_matrix, rail_cofactor
from .spec import V as _V
from .spec import VariantSpec, lam, omega, t, variant_source, variant_spec, xp

__all__ = ["custom_spec", "custom_track", "RESERVED"]

#: Names a parameter may not have (they are the kernel's own variables).
RESERVED = frozenset({"omega", "V", "P", "N", "dP", "np", "lam", "x", "t"})


def _check_parameters(parameters) -> tuple:
    params = tuple(parameters)
    if not params:
        raise ValueError("parameters: at least one physical parameter is required, got none")
    names = set()
    for p in params:
        if not isinstance(p, sp.Symbol):
            raise ValueError(f"parameters: expected SymPy symbols, got {p!r}")
        name = str(p)
        if not name.isidentifier() or keyword.iskeyword(name) or name in RESERVED or name.startswith(("x", "_")):
            raise ValueError(
                f"parameters.{name}: not usable as a kernel argument (a Python identifier, not one of "
                f"{sorted(RESERVED)}, not starting with 'x' or '_')"
            )
        if name in names:
            raise ValueError(f"parameters.{name}: given twice")
        names.add(name)
    return params


def custom_spec(equations, fields, parameters, load_field: int = 0) -> VariantSpec:
    """Check a user's fixed-frame equations and wrap them as a :class:`~symbogie.symbolic.spec.VariantSpec`.

    Parameters
    ----------
    equations : sequence of sympy.Expr
        One expression per field, each ``= 0``, in the fixed frame: functions of
        :data:`symbogie.symbolic.derivation.xp` (``x'``) and
        :data:`~symbogie.symbolic.derivation.t`, without the load.
    fields : sequence of sympy.Function
        The undefined functions (``sp.Function('w')``), in the order of the equations.
    parameters : sequence of sympy.Symbol
        The physical parameters in kernel argument order.
    load_field : int, optional
        Index of the field whose equation carries the moving point load. Default 0.

    Returns
    -------
    VariantSpec
        With signature ``'U-<hash of the equations>'``.

    Raises
    ------
    ValueError
        If the counts differ, a field is not an undefined function, a symbol
        other than the parameters, ``x'`` and ``t`` appears, the equations are
        not linear with constant coefficients, or ``deg N >= deg P``.
    """
    eqs = tuple(sp.sympify(e) for e in equations)
    fns = tuple(fields)
    params = _check_parameters(parameters)
    if not eqs or len(eqs) != len(fns):
        raise ValueError(f"equations: expected one equation per field ({len(fns)} fields), got {len(eqs)}")
    for f in fns:
        if not (isinstance(f, sp.core.function.UndefinedFunction)):
            raise ValueError(f"fields: expected undefined functions such as sp.Function('w'), got {f!r}")
    if not isinstance(load_field, int) or not 0 <= load_field < len(fns):
        raise ValueError(f"load_field: expected an index 0..{len(fns) - 1}, got {load_field!r}")
    allowed = set(params) | {xp, t}
    for i, e in enumerate(eqs):
        extra = e.free_symbols - allowed
        if extra:
            raise ValueError(
                f"equations[{i}]: symbols {sorted(map(str, extra))} are neither parameters nor x', t "
                "(declare them in parameters)"
            )
        for app in e.atoms(sp.core.function.AppliedUndef):
            if app.func not in fns:
                raise ValueError(f"equations[{i}]: {app} is not one of the fields {[str(f) for f in fns]}")
            if app.args != (xp, t):
                raise ValueError(f"equations[{i}]: field {app} must be applied to (x', t), got {app.args}")
    spec = variant_spec(eqs, fns, params, load_field)
    L = operator_matrix(spec)
    bad = L.free_symbols - set(params) - {lam, omega, _V}
    if bad:
        raise ValueError(
            "equations: not linear with constant coefficients (the harmonic substitution leaves "
            f"{sorted(map(str, bad))})"
        )
    P, N = characteristic_polynomial(spec), rail_cofactor(spec)
    if P.is_zero or N.degree() >= P.degree():
        raise ValueError(
            f"equations: the loaded field's response does not decay (deg N = {N.degree()} >= deg P = "
            f"{P.degree()}); the residue form needs deg N < deg P"
        )
    return spec


def custom_track(equations, fields, parameters: dict, load_field: int = 0, damping=(), name: str = "custom",
                 support=None, spacing=None):
    """A user's own track variant, checked and derived; its kernel is generated on first use and cached.

    Parameters
    ----------
    equations : sequence of sympy.Expr
        Fixed-frame equations ``= 0`` in ``x'`` (:data:`symbogie.symbolic.derivation.xp`)
        and ``t``, one per field, without the load (see :func:`custom_spec`).
    fields : sequence of sympy.Function
        The undefined functions, in the order of the equations.
    parameters : dict of sympy.Symbol to float
        Parameter symbols and their values (SI units); the dict's order is the
        kernel argument order.
    load_field : int, optional
        Index of the field that carries the moving point load. Default 0.
    damping : sequence of sympy.Symbol, optional
        The parameters that :meth:`CustomTrack.with_damping_scaled` scales
        (the damping study, ``undamped=True``); each in its own unit [as declared].
    name : str, optional
        A label for messages and plots.
    support : sequence of Spring or Mass, optional
        With ``spacing``: the chain under the rail at each support, values per support
        ([N/m], [N s/m], [kg]), as for a :class:`~symbogie.model.track.Track` on discrete supports.
    spacing : float, optional
        ``d`` [m]: the equations are then the **free rail's** (no support term), held on
        ``support`` at ``x' = j d`` (docs/periodic.md, section "A rail of your own"). The rail's
        operator must be a polynomial in the wavenumber ``k`` and ``omega``, its receptance
        ``ghat = N(k^2)/D(k^2)`` even in ``k`` and decaying (``deg N < deg D``).

    Returns
    -------
    CustomTrack
        Accepted by :func:`symbogie.receptance`, :class:`symbogie.Model`,
        :func:`symbogie.frf`, :func:`symbogie.resonances`, ... (continuous); with a spacing by
        :func:`symbogie.receptance`, :func:`symbogie.dispersion`, :func:`symbogie.frf` (with
        sidebands) and :mod:`symbogie.periodic` like a built-in track on discrete supports.

    Raises
    ------
    ValueError
        As :func:`custom_spec`, for a damping symbol that is not a parameter or a non-finite
        value; with a spacing, for a bad chain or spacing, a parameter named ``W``, or a rail
        whose operator is not polynomial in ``k`` (naming ``equations[i]``) or whose ``ghat`` is not
        even in ``k`` or does not decay (naming ``equations``).
    """
    if not isinstance(parameters, dict):
        raise InputTypeError(f"parameters: expected a dict of symbol -> value, got {parameters!r}")
    spec = custom_spec(equations, fields, list(parameters), load_field)
    damping = tuple(damping)
    for d in damping:
        if d not in parameters:
            raise ValueError(f"damping: {d} is not one of the parameters")
    source = variant_source(spec.equations, spec.fields, spec.parameters, spec.load_field)
    track = CustomTrack(
        name=name,
        signature=spec.signature,
        parameter_names=tuple(str(p) for p in spec.parameters),
        values=tuple(float(v) for v in parameters.values()),
        damping_parameters=tuple(str(d) for d in damping),
        source=source,
        support=() if support is None else support,
        spacing=spacing,
    )
    if spacing is not None:
        if "W" in track.parameter_names:
            raise ValueError("parameters.W: not usable for a rail on discrete supports (the moving-load kernel's "
                             "own variable W, the load's frequency)")
        periodic.wavenumber_receptance(periodic.custom_rail(track))  # polynomial, even and decaying in k
    return track
