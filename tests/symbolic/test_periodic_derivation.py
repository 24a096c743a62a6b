"""The symbolic side of the periodic track: SymPy's results against the textbook formulas, as identities."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from symbogie import presets
from symbogie.numeric import lattice
from symbogie.symbolic import derive
from symbogie.symbolic import periodic as P
from symbogie.symbolic.derivation import omega


def _sym(name, **kw):
    return sp.Symbol(name, **kw)


@pytest.mark.parametrize("code", ["EB", "EBN", "T", "TN"])
def test_the_wavenumber_receptance_is_the_textbook_one(code):
    """EB: 1/(EI k^4 + N k^2 - m w^2); Timoshenko: B / ((kGA k^2 + N k^2 - m w^2) B - kGA^2 k^2).

    With B = EI k^2 + kGA - rhoI w^2.
    """
    num, den = P.wavenumber_receptance(code)
    p = {str(q): q for q in P.rail_operator(code)[2]}
    k2 = P.s
    Na = p.get("N_a", 0)
    if code.startswith("T"):
        B = p["EI"] * k2 + p["kGA"] - p["rhoI"] * omega**2
        ref = B / (((p["kGA"] + Na) * k2 - p["m1"] * omega**2) * B - p["kGA"] ** 2 * k2)
    else:
        ref = 1 / (p["EI"] * k2**2 + Na * k2 - p["m1"] * omega**2)
    assert sp.simplify(num.as_expr() / den.as_expr() - ref) == 0


def test_the_support_stiffness_is_the_series_pad_sleeper_ballast():
    """K_s = Kp (Kb - w^2 m2) / (Kp + Kb - w^2 m2); and, for three layers, the same recursion from the ground up."""
    Ks = P.support_stiffness("SMS")
    k1, c1, m2, k2, c2 = (_sym(n, positive=True) for n in ("k1", "c1", "m2", "k2", "c2"))
    names = {str(q): q for q in Ks.free_symbols}
    sub = {names[n]: v for n, v in zip(("k1", "c1", "m2", "k2", "c2"), (k1, c1, m2, k2, c2)) if n in names}
    Kp, Kb = k1 + sp.I * omega * c1, k2 + sp.I * omega * c2
    assert sp.simplify(Ks.subs(sub) - Kp * (Kb - omega**2 * m2) / (Kp + Kb - omega**2 * m2)) == 0
    K3 = P.support_stiffness("SMSMS")
    vals = dict(zip(sorted(K3.free_symbols - {omega}, key=str), [3e4, 5e4, 7e3, 2e8, 1.5e8, 9e7, 150, 400]))
    vals[omega] = 2 * sp.pi * 37
    ks = {str(k): v for k, v in vals.items()}
    K = ks["k3"] + sp.I * vals[omega] * ks["c3"]  # the recursion: ballast mass on subgrade, ballast, sleeper, pad
    for m, kk, cc in (("m3", "k2", "c2"), ("m2", "k1", "c1")):
        K = K - vals[omega] ** 2 * ks[m]
        Kt = ks[kk] + sp.I * vals[omega] * ks[cc]
        K = Kt * K / (Kt + K)
    assert abs(complex(K3.subs(vals)) / complex(K) - 1) < 1e-13


def test_the_cotangent_step_of_the_lattice_sum_is_an_identity():
    lhs, rhs, diff = P.cotangent_pair_identity()
    assert diff == 0
    kap = sp.Symbol("kappa")
    vals = {kap: 1.3 - 0.2j, P.b: 0.7, P.d: 0.6}
    assert abs(complex(lhs.subs(vals)) - complex(rhs.subs(vals))) < 1e-14


def test_the_floquet_polynomial_is_quadratic_in_cos_bd():
    Q = P.floquet_polynomial(2)
    assert Q.degree() == 2 and Q.LC() == 1


def test_the_committed_kernels_are_what_the_generator_writes():
    folder = Path(lattice.__file__).resolve().parent / "_kernels"
    for code in lattice.BUILTIN_RAILS:
        text = (folder / f"lattice_rail_{code}.py").read_text(encoding="utf-8")
        assert text == P.kernel_source("rail", code, lattice.GENERATOR_VERSION)
    for topo in lattice.BUILTIN_SUPPORTS:
        text = (folder / f"lattice_support_{topo}.py").read_text(encoding="utf-8")
        assert text == P.kernel_source("support", topo, lattice.GENERATOR_VERSION)


def test_the_kernels_evaluate_the_derived_expressions():
    t = presets.ballasted_sleepers_track()
    w = 2 * np.pi * np.array([50.0, 1200.0])
    num, den = P.wavenumber_receptance("T")
    r = t.rail
    subs = {str(q): v for q, v in zip(P.rail_operator("T")[2], (r.bending_stiffness * (1 + 0.02j), r.mass,
                                                               r.shear_stiffness, r.rotary_inertia))}
    k = 3.7
    for wi, gi in zip(w, lattice.wavenumber_receptance(t, k, w)):
        vals = {q: subs[str(q)] for q in (num.as_expr() / den.as_expr()).free_symbols if str(q) in subs}
        vals[omega], vals[P.s] = wi, k**2
        assert abs(complex((num.as_expr() / den.as_expr()).subs(vals)) / gi - 1) < 1e-13


def test_derive_takes_a_discrete_track_and_prints_every_step():
    der = derive(presets.ballasted_sleepers_track())
    assert isinstance(der, P.PeriodicDerivation)
    assert der.topology == "SMS" and der.signature == "T-S-M-S"
    tex = der.latex()
    for piece in (r"\cos", "K_s", "a_n", r"\hat{g}", "kGA"):
        assert piece in tex


def test_a_new_chain_is_generated_once_and_cached(tmp_path, monkeypatch):
    """Four layers ('SMSMSMS'): the support kernel is generated into the cache and agrees with the recursion."""
    monkeypatch.setenv("SYMBOGIE_CACHE_DIR", str(tmp_path))
    from symbogie import Mass, Rail, Spring, Track

    lattice._cached.cache_clear()
    layers = (Spring(2e8, 2e4), Mass(150.0), Spring(1e8, 4e4), Mass(300.0), Spring(8e7, 5e4), Mass(500.0),
              Spring(6e7, 6e4))
    t = Track(Rail(6.4e6, 60.0), layers, spacing=0.6)
    w = np.array([2 * np.pi * 37.0])
    Ks = lattice.support_stiffness(t, w)[0]
    assert (tmp_path / f"lattice_support_SMSMSMS_v{lattice.GENERATOR_VERSION}.py").exists()
    K = layers[-1].stiffness + 1j * w[0] * layers[-1].damping
    for m, spring in ((layers[5], layers[4]), (layers[3], layers[2]), (layers[1], layers[0])):
        K = K - w[0] ** 2 * m.mass
        Kt = spring.stiffness + 1j * w[0] * spring.damping
        K = Kt * K / (Kt + K)
    assert abs(Ks / K - 1) < 1e-13
    lattice._cached.cache_clear()
