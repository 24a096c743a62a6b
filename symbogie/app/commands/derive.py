"""``symbogie derive MODEL``: the symbolic operators L and P(lambda) of the model's track.

The SymPy derivation of the model's support chain (:func:`symbogie.symbolic.derive`): the
operator matrix ``L(D; omega, V)`` in the moving frame, the characteristic polynomial
``P(lambda) = det L`` and the rail cofactor ``N(lambda)``, as text or, with ``--latex``, every
step as LaTeX. The only subcommand that imports SymPy (when it runs).
"""

from __future__ import annotations

from ..args import MODEL_HELP, model_from_args
from ..output import Progress

__all__ = ["NAME", "add_parser", "run"]

NAME = "derive"


def add_parser(sub, parents) -> None:
    """Add the ``derive`` subcommand to the argparse subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``symbogie`` subparsers.
    parents : dict
        Shared parent parsers of :mod:`symbogie.app.cli` (``'common'``).
    """
    p = sub.add_parser(
        NAME,
        parents=[parents["common"]],
        help="print the symbolic operators L and P(lambda) of the model's track",
        description="SymPy derivation for the model's support chain: the operator matrix L(D; omega, V) "
        "(D = d/dx in the moving frame, omega [rad/s], V [m/s]), P(lambda) = det L and the rail "
        "cofactor N(lambda).",
    )
    p.add_argument("model", metavar="MODEL", help=MODEL_HELP)
    p.add_argument("--latex", action="store_true", help="every step of the derivation as LaTeX")


def run(args) -> str:
    """The operators of the model's track as text (or LaTeX).

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``latex``, ``progress``.

    Returns
    -------
    str
        ``L``, ``P(lambda)`` and ``N(lambda)`` in SymPy's plain text, or every step as LaTeX; for a
        track on discrete supports the steps of docs/periodic.md (free rail, ``ghat``, ``K_s``, the
        lattice sum, the Floquet polynomial, ``a_n``).

    Raises
    ------
    ValueError
        For a bad model.
    """
    from ...symbolic import derive

    model = model_from_args(args)
    with Progress(1, args.progress) as bar:
        bar.step(f"deriving chain {model.track.topology}")
        d = derive(model.track)
    if args.latex:
        return d.latex()
    import sympy as sp

    from ...symbolic.derivation import D, lam

    values = ", ".join(f"{s} = {v:g}" for s, v in zip(model.track.parameter_symbols(), model.track.parameter_values()))
    if model.track.is_discrete:
        return _periodic_text(d, values)
    L = d.operator.subs(lam, D)
    lines = [
        f"Support chain {d.topology!r} (S spring, M mass, from the rail down), variant {d.signature!r}; "
        f"parameters {values}",
        "Harmonic moving-frame operators L(D; omega, V), D = d/dx, fields ~ exp(i omega t):",
    ]
    for i in range(L.rows):
        for j in range(L.cols):
            lines.append(f"  L{i + 1}{j + 1} = {sp.sstr(L[i, j])}")
    lines.append(f"Characteristic polynomial P(lambda) = det L (degree {d.P.degree()} in lambda):")
    lines.append(f"  P(lambda) = {sp.sstr(d.P.as_expr())}")
    lines.append("Rail cofactor N(lambda):")
    lines.append(f"  N(lambda) = {sp.sstr(d.N.as_expr())}")
    return "\n".join(lines) + "\n"


def _periodic_text(d, values: str) -> str:
    """The periodic derivation (docs/periodic.md) in SymPy's plain text."""
    import sympy as sp

    num, den = d.receptance
    lines = [
        f"Track on discrete supports every d = {d.spacing:g} m (values per support), chain {d.topology!r} (S spring, "
        f"M mass, from the rail down), variant {d.signature!r}; parameters {values}",
        "Free rail, fixed frame, fields ~ exp(i (omega t - k x)):",
        *(f"  0 = {sp.sstr(e)}" for e in d.rail_equations),
        "Wavenumber receptance ghat(k, omega) = N(s) / D(s), s = k^2:",
        f"  N(s) = {sp.sstr(num.as_expr())}",
        f"  D(s) = {sp.sstr(den.as_expr())}",
        f"Support dynamic stiffness K_s(omega) = {sp.sstr(d.support_stiffness)}",
        f"Lattice sum S(b, omega) = {sp.sstr(d.lattice_sum)}",
        f"Floquet waves, c = cos(b d): 0 = {sp.sstr(d.floquet.as_expr())}",
        f"Moving harmonic load: a_n = {sp.sstr(d.moving_load)}",
    ]
    return "\n".join(lines) + "\n"
