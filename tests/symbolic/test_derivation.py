"""The SymPy derivation against equations written out by hand (paper eq 6, 9, with the notes' corrections)."""

import pytest
import sympy as sp

from symbogie.symbolic import derivation as dv
from symbogie.symbolic.derivation import D, V, lam, omega, t, x

TOPOLOGIES = ["S", "SMS", "SMSMS", "SMSMSMS"]


def test_moving_frame_matches_paper_eq6_corrected():
    p = dv.symbols_for("SMS")
    EI, m1, k1, c1, m2, k2, c2 = (p[n] for n in ("EI", "m1", "k1", "c1", "m2", "k2", "c2"))
    w1 = sp.Function("w1")(x, t)
    w2 = sp.Function("w2")(x, t)
    d = sp.diff

    def inertia(m, w):
        return m * (d(w, t, 2) - 2 * V * d(w, t, x) + V**2 * d(w, x, 2))

    def rate(w):
        return d(w, t) - V * d(w, x)

    # eq (6) of the paper, with the rail/sleeper coupling sign of the sleeper row corrected (notes sec. 1)
    rail = EI * d(w1, x, 4) + inertia(m1, w1) + c1 * (rate(w1) - rate(w2)) + k1 * (w1 - w2)
    rail -= dv.F(t) * sp.DiracDelta(x - dv.xi)
    sleeper = inertia(m2, w2) + c1 * (rate(w2) - rate(w1)) + c2 * rate(w2) + k1 * (w2 - w1) + k2 * w2
    derived = dv.moving_frame_equations("SMS")
    assert sp.simplify(derived[0] - rail) == 0
    assert sp.simplify(derived[1] - sleeper) == 0


def test_operator_matrix_matches_notes_eq9():
    p = dv.symbols_for("SMS")
    EI, m1, k1, c1, m2, k2, c2 = (p[n] for n in ("EI", "m1", "k1", "c1", "m2", "k2", "c2"))
    i = sp.I
    L11 = EI * D**4 + m1 * V**2 * D**2 - V * (c1 + 2 * i * omega * m1) * D + k1 - omega**2 * m1 + i * omega * c1
    L12 = c1 * V * D - k1 - i * omega * c1
    L22 = m2 * V**2 * D**2 - V * (c1 + c2 + 2 * i * omega * m2) * D + k1 + k2 - omega**2 * m2 + i * omega * (c1 + c2)
    L = dv.operator_matrix("SMS", D)
    assert sp.simplify(L - sp.Matrix([[L11, L12], [L12, L22]])) == sp.zeros(2, 2)
    P = dv.characteristic_polynomial("SMS").as_expr()
    assert sp.expand(P - (L11 * L22 - L12**2).subs(D, lam)) == 0
    assert sp.expand(dv.rail_cofactor("SMS").as_expr() - L22.subs(D, lam)) == 0
    # the paper's printed "L11 L22" is not the determinant
    assert sp.expand(P - (L11 * L22).subs(D, lam)) != 0


@pytest.mark.parametrize("topo", TOPOLOGIES)
def test_degrees(topo):
    n_mass = topo.count("M")
    P = dv.characteristic_polynomial(topo)
    assert P.degree() == 4 + 2 * n_mass
    assert sp.Poly(P.as_expr().subs(V, 0), lam).degree() == 4
    assert dv.rail_cofactor(topo).degree() == 2 * n_mass


def test_one_layer_operator_is_the_beam_on_winkler_foundation():
    p = dv.symbols_for("S")
    L = dv.operator_matrix("S")
    expected = p["EI"] * lam**4 + p["m1"] * (sp.I * omega - V * lam) ** 2 + p["k1"] + p["c1"] * (sp.I * omega - V * lam)
    assert sp.expand(L[0, 0] - expected) == 0


def test_residue_form_reproduces_hetenyi_symbolically():
    """Sum of N/P' e^{lambda s} over the left roots of EI lambda^4 + k = 0 is Hetenyi's static deflection."""
    EI, k = sp.symbols("EI k", positive=True)
    s = sp.Symbol("s", positive=True)
    P = EI * lam**4 + k
    beta = (k / (4 * EI)) ** sp.Rational(1, 4)
    roots = [beta * (-1 + sp.I), beta * (-1 - sp.I)]  # the left-half-plane roots
    for r in roots:
        assert sp.simplify(P.subs(lam, r)) == 0
    G = sum(sp.exp(r * s) / sp.diff(P, lam).subs(lam, r) for r in roots)
    hetenyi = beta / (2 * k) * sp.exp(-beta * s) * (sp.cos(beta * s) + sp.sin(beta * s))
    assert sp.simplify(sp.expand_complex(G - hetenyi)) == 0


def test_latex_is_printable():
    d = dv.derive("SMS")
    text = d.latex()
    assert r"\lambda" in text and "EI" in text
    assert d.degree() == 6 and d.degree(moving=False) == 4


def test_bad_chain_is_rejected():
    with pytest.raises(ValueError, match="chain"):
        dv.derive("SXS")
    with pytest.raises(ValueError, match=r"support\[1\]\.kind"):
        dv.derive("SS")
