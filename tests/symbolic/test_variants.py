"""Track variants (issue 8): Timoshenko rail, axial force, Pasternak springs, beam layers, a user's own.

Each variant is checked against routes that do not share its code:
* limits to today's kernels (symbolic identity of the coefficients, O(1/kGA) convergence);
* closed forms (static deflection of a beam with axial force on a Winkler layer);
* the mpmath references of :mod:`symbogie.analysis.reference`, whose operator matrix is written by
  hand from the fixed-frame equations (roots at high precision, and the wavenumber integral that
  inverts ``H(q, w - V q)`` at each ``q``), not taken from the SymPy derivation;
* hand-written SymPy operators against the derived ones.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
import sympy as sp
from hypothesis import example, given, settings
from hypothesis import strategies as st

import symbogie
from symbogie import Mass, Model, Rail, Spring, Track, presets, receptance
from symbogie.analysis import reference as ref
from symbogie.numeric.kernels import get_kernel
from symbogie.symbolic import custom
from symbogie.symbolic import derivation as dv

BASE = presets.mazilu_gheti_track()
PAD, SLEEPERS, BALLAST = BASE.support


def timoshenko(kga=2.5e8, rhoi=0.24, axial=0.0, support=BASE.support):
    return Track(Rail(6.42e6, 60.0, kind="timoshenko", shear_stiffness=kga, rotary_inertia=rhoi,
                      axial_force=axial), support)


VARIANTS = {
    "timoshenko": timoshenko(),
    "axial-compression": Track(Rail(6.42e6, 60.0, axial_force=-1.0e6), BASE.support),
    "pasternak": Track(BASE.rail, (Spring(400e6, 92.95e3, shear_stiffness=2e5), SLEEPERS,
                                   Spring(400e6, 92.95e3, shear_stiffness=1e6))),
    "slab": presets.slab_track(),
    "everything": timoshenko(axial=5e5, support=(Spring(300e6, 3e4, shear_stiffness=1e5),
                                                 Mass(1300.0, bending_stiffness=2.2e8),
                                                 Spring(100e6, 6e4, shear_stiffness=3e5))),
}


def rel_to_g0(track, f, x, V):
    g = receptance(track, [f], [x, 0.0], speed=V)[0]
    return g[0], abs(g[1])


# ------------------------------------------------------------------ signatures and symbolic identities
def test_signatures_name_the_variant_and_keep_todays_keys():
    assert BASE.signature == "SMS" and not BASE.is_variant
    assert VARIANTS["timoshenko"].signature == "T-S-M-S"
    assert VARIANTS["axial-compression"].signature == "EBN-S-M-S"
    assert VARIANTS["pasternak"].signature == "EB-SG-M-SG"
    assert VARIANTS["slab"].signature == "EB-S-MB-S"
    assert VARIANTS["everything"].signature == "TN-SG-MB-SG"
    assert VARIANTS["everything"].parameter_symbols() == (
        "EI", "m1", "kGA", "rhoI", "N_a", "k1", "c1", "G1", "m2", "EI2", "k2", "c2", "G2")


def test_timoshenko_operator_matrix_matches_the_hand_written_one():
    p = dv.symbols_for("T-S")
    EI, m1, kGA, rhoI, k1, c1 = (p[n] for n in ("EI", "m1", "kGA", "rhoI", "k1", "c1"))
    D, i, w, V = dv.D, sp.I, dv.omega, dv.V
    dt = i * w - V * D  # d/dt in the moving frame
    L = sp.Matrix([
        [m1 * dt**2 - kGA * D**2 + k1 + c1 * dt, kGA * D],
        [-kGA * D, rhoI * dt**2 - EI * D**2 + kGA],
    ])
    assert sp.expand(dv.operator_matrix("T-S", D) - L) == sp.zeros(2, 2)
    # rail cofactor: the rotation row alone; P = det L
    assert sp.expand(dv.rail_cofactor("T-S").as_expr() - L[1, 1].subs(D, dv.lam)) == 0
    assert sp.expand(dv.characteristic_polynomial("T-S").as_expr() - L.det().subs(D, dv.lam)) == 0


def test_pasternak_axial_and_slab_operator_matrix_matches_the_hand_written_one():
    p = dv.symbols_for("EBN-SG-MB-S")
    EI, m1, Na, k1, c1, G1, m2, EI2, k2, c2 = (p[n] for n in ("EI", "m1", "N_a", "k1", "c1", "G1", "m2", "EI2",
                                                               "k2", "c2"))
    D, i, w, V = dv.D, sp.I, dv.omega, dv.V
    dt = i * w - V * D
    z1 = k1 + c1 * dt - G1 * D**2
    z2 = k2 + c2 * dt
    L = sp.Matrix([[EI * D**4 - Na * D**2 + m1 * dt**2 + z1, -z1], [-z1, m2 * dt**2 + EI2 * D**4 + z1 + z2]])
    assert sp.expand(dv.operator_matrix("EBN-SG-MB-S", D) - L) == sp.zeros(2, 2)


@pytest.mark.parametrize(
    "signature, moving, static",
    [("SMS", 6, 4), ("T-S-M-S", 6, 4), ("T-S", 4, 4), ("EB-SG-M-S", 6, 6), ("EB-S-MB-S", 8, 8), ("EBN-S", 4, 4)],
)
def test_degrees_of_the_variants(signature, moving, static):
    d = dv.derive(signature)
    assert d.degree(moving=True) == moving and d.degree(moving=False) == static
    k = get_kernel(signature)
    assert (k.DEGREE_P, k.DEGREE_P_STATIC) == (moving, static)


def test_latex_of_every_step_names_the_new_fields():
    text = dv.derive(VARIANTS["everything"]).latex()
    assert r"\psi" in text and "N_{a}" in text and "G_{1}" in text and "EI_{2}" in text


# ------------------------------------------------------------------ limits
@pytest.mark.parametrize(
    "signature, zero",
    [("EB-SG-M-SG", {"G1": 0.0, "G2": 0.0}), ("EB-S-MB-S", {"EI2": 0.0}), ("EBN-S-M-S", {"N_a": 0.0})],
)
def test_switched_off_variant_kernels_reproduce_todays_kernel(signature, zero):
    """Shear G = 0, layer EI = 0, axial N = 0: the variant's kernel gives today's coefficients."""
    rng = np.random.default_rng(7)
    new, old = get_kernel(signature), get_kernel("SMS")
    for _ in range(5):
        vals = {n: float(rng.uniform(0.5, 2.0)) for n in new.ARGUMENTS}
        vals.update(zero)
        vals["omega"] = complex(rng.uniform(0.5, 2.0), rng.uniform(-0.2, 0.2))
        got = new.coefficients(*(vals[n] for n in new.ARGUMENTS))
        want = old.coefficients(*(vals[n] for n in old.ARGUMENTS))
        for g, w in zip(got, want):
            lead = g.shape[0] - w.shape[0]
            assert np.all(g[:lead] == 0)
            np.testing.assert_allclose(g[lead:], w, rtol=1e-14, atol=1e-14 * np.abs(w).max())


@pytest.mark.parametrize("V", [0.0, 60.0, 250.0])
def test_tiny_shear_and_slab_bending_reproduce_todays_receptance(V):
    f, x = [0.0, 80.0, 900.0], [-3.0, 0.0, 2.0]
    g0 = receptance(BASE, f, x, speed=V)
    scale = np.abs(g0[:, 1:2])
    for t in (Track(BASE.rail, (Spring(400e6, 92.95e3, shear_stiffness=1e-6), SLEEPERS, BALLAST)),
              Track(BASE.rail, (PAD, Mass(129.0, bending_stiffness=1e-6), BALLAST))):
        assert np.max(np.abs(receptance(t, f, x, speed=V) - g0) / scale) < 1e-9


def test_timoshenko_converges_to_euler_bernoulli_like_one_over_kGA():
    f, x, V = [50.0, 600.0, 2000.0], [-2.0, 0.0, 1.5], 60.0
    eb = receptance(BASE, f, x, speed=V)
    errors, gs = [], []
    kgas = (1e13, 1e14, 1e15)
    for kga in kgas:
        gs.append(receptance(timoshenko(kga=kga, rhoi=0.0), f, x, speed=V))
        errors.append(np.max(np.abs(gs[-1] - eb) / np.abs(eb[:, 1:2])))
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert all(9.0 < r < 11.0 for r in ratios), (errors, ratios)  # O(1/kGA)
    # Richardson: with g(k) = g_EB + a/k the extrapolated limit is Euler-Bernoulli's receptance
    k1, k2 = kgas[1], kgas[2]
    limit = (k2 * gs[2] - k1 * gs[1]) / (k2 - k1)
    assert np.max(np.abs(limit - eb) / np.abs(eb[:, 1:2])) < 1e-9


@pytest.mark.parametrize("axial", [-2.0e6, -5e5, 0.0, 8e5])
def test_axial_force_static_deflection_closed_form(axial):
    """One spring layer, V = 0: ``G(0) = 1 / (2 sqrt(k) sqrt(N + 2 sqrt(k EI)))``.

    From ``1/(2 pi) int dq / (EI q^4 + N q^2 + k)`` (a standard integral); ``N = 0`` is Hetenyi's
    ``beta / (2 k)``. Buckling at ``N = -2 sqrt(k EI)`` (-3.2e6 N here).
    """
    EI, k = 6.42e6, 400e6
    t = Track(Rail(EI, 60.0, axial_force=axial), (Spring(k, 0.0),))
    g = receptance(t, [0.0], [0.0], speed=0.0)[0, 0]
    expected = 1.0 / (2.0 * math.sqrt(k) * math.sqrt(axial + 2.0 * math.sqrt(k * EI)))
    assert abs(g - expected) < 1e-10 * expected


# ------------------------------------------------------------------ against the mpmath references
PINNED = [(0.0, 0.0, 0.0), (120.0, 60.0, -2.5), (3000.0, 400.0, 10.0), (0.0, 300.0, -0.5)]


@pytest.mark.parametrize("name", sorted(VARIANTS))
@pytest.mark.parametrize("f, V, x", PINNED)
def test_variant_receptance_against_high_precision_roots(name, f, V, x):
    c = ref.compare(VARIANTS[name], f, x, speed=V, dps=30, integral=False)
    assert c["rel_residue"] < 1e-10


@pytest.mark.slow
@pytest.mark.parametrize("name", ["everything", "slab"])
def test_variant_receptance_against_the_wavenumber_integral(name):
    f, V, x = 900.0, 150.0, -1.5
    c = ref.compare(VARIANTS[name], f, x, speed=V, dps=20, integral=True)
    assert c["rel_integral"] < 1e-10 and c["integral_error"] < 1e-12 * c["g0"]


@settings(max_examples=8)
@given(
    name=st.sampled_from(sorted(VARIANTS)),
    f=st.floats(0.0, 3000.0),
    V=st.floats(0.0, 400.0),
    x=st.floats(-10.0, 10.0),
)
@example(name="timoshenko", f=0.0, V=400.0, x=10.0)
@example(name="slab", f=3000.0, V=0.0, x=-10.0)
def test_variants_against_the_reference_on_random_inputs(name, f, V, x):
    c = ref.compare(VARIANTS[name], f, x, speed=V, dps=30, integral=False)
    assert c["rel_residue"] < 1e-10


# ------------------------------------------------------------------ the rest of the pipeline on variants
@pytest.mark.parametrize("name", ["timoshenko", "slab"])
def test_frf_deflection_resonances_and_damping_study_run_on_variants(name):
    m = Model(VARIANTS[name], presets.mazilu_gheti().vehicle)
    f = np.linspace(10.0, 300.0, 300)
    r = symbogie.frf(m, f)
    assert np.all(np.isfinite(r.contact_force))
    w = symbogie.deflection(m, [0.0, -2.1, 5.0])
    assert w[0] > 0 and w[1] > 0 and abs(w[2]) < 0.2 * w[0]  # down under the wheels, small (uplift) ahead
    res = symbogie.resonances(m, fmin=5.0, fmax=200.0, undamped=True)
    assert len(res.frequency_hz) >= 1
    # each (undamped, the default) resonance is a zero of det A(w) of the undamped system
    from symbogie.analysis.frf import system_matrix

    und = m.with_damping_scaled(0.0)
    for p in np.atleast_1d(res.poles_hz)[:3]:
        sv = np.linalg.svd(system_matrix(und, 2 * np.pi * np.array([p]))[0], compute_uv=False)
        assert sv[-1] < 1e-6 * sv[0]
    ds = symbogie.damping_study(m, [0.0, 1.0], fmin=20.0, fmax=150.0, n_freq=200)
    assert len(ds.scales) == 2


def test_timoshenko_frf_tends_to_euler_bernoulli():
    v = presets.mazilu_gheti().vehicle
    f = np.linspace(20.0, 500.0, 50)
    a = symbogie.frf(Model(BASE, v), f).contact_force
    err = [np.max(np.abs(symbogie.frf(Model(timoshenko(kga=k, rhoi=0.0), v), f).contact_force - a))
           for k in (1e13, 1e14)]
    assert 8.0 < err[0] / err[1] < 12.0 and err[1] < 1e-5 * np.max(np.abs(a))  # O(1/kGA), as the receptance


# ------------------------------------------------------------------ a user's own variants
xp, t = dv.xp, dv.t


def _restated_sms():
    EI, m1, k1, c1, m2, k2, c2 = sp.symbols("EI m1 k1 c1 m2 k2 c2", positive=True)
    w1, w2 = sp.Function("w1"), sp.Function("w2")
    W1, W2 = w1(xp, t), w2(xp, t)
    d = sp.diff
    spring1 = k1 * (W1 - W2) + c1 * d(W1 - W2, t)
    eqs = [EI * d(W1, xp, 4) + m1 * d(W1, t, 2) + spring1,
           m2 * d(W2, t, 2) - spring1 + k2 * W2 + c2 * d(W2, t)]
    values = dict(zip((EI, m1, k1, c1, m2, k2, c2), BASE.parameter_values(), strict=True))
    return custom.custom_track(eqs, [w1, w2], values, damping=[c1, c2], name="restated paper track")


def test_user_variant_restating_the_paper_track_gives_the_builtin_results():
    user = _restated_sms()
    assert user.signature.startswith("U-")
    f, x = [0.0, 45.0, 300.0, 2500.0], [-4.35, -2.1, 0.0, 3.0]
    for V in (0.0, 60.0, 300.0):
        a, b = receptance(user, f, x, speed=V), receptance(BASE, f, x, speed=V)
        assert np.max(np.abs(a - b)) < 1e-12 * np.abs(b).max()
    v = presets.mazilu_gheti().vehicle
    fr = np.linspace(10.0, 200.0, 100)
    a, b = symbogie.frf(Model(user, v), fr), symbogie.frf(Model(BASE, v), fr)
    assert np.max(np.abs(a.contact_force - b.contact_force)) < 1e-12 * np.abs(b.contact_force).max()
    assert user.with_damping_scaled(0.0).undamped and not user.undamped


def _kelvin_voigt(eta=2e-4):
    EI, m, k, c, e = sp.symbols("EI m1 k1 c1 eta", positive=True)
    w = sp.Function("w")
    W = w(xp, t)
    rail = EI * (sp.diff(W, xp, 4) + e * sp.diff(W, xp, 4, t)) + m * sp.diff(W, t, 2) + k * W + c * sp.diff(W, t)
    vals = {EI: 6.42e6, m: 60.0, k: 400e6, c: 3e4, e: eta}
    return custom.custom_track([rail], [w], vals, damping=[c, e], name="Kelvin-Voigt rail"), vals


@pytest.mark.parametrize("f, V, x", [(0.0, 0.0, 0.0), (200.0, 50.0, 1.0), (1500.0, 150.0, -2.0)])
def test_kelvin_voigt_rail_against_a_hand_written_residue_reference(f, V, x):
    """``P(lambda) = EI (1 + eta d_t) lambda^4 + m d_t^2 + k + c d_t``, ``d_t = i w - V lambda``, by hand."""
    track, vals = _kelvin_voigt()
    EI, m, k, c, eta = (vals[s] for s in vals)
    with mp.workdps(40):
        w = 2 * mp.pi * mp.mpf(f)
        dt = [1j * w, -mp.mpf(V)]
        # ascending coefficients: EI lam^4 (1 + eta (i w - V lam)) + m dt^2 + k + c dt
        P = [k + c * dt[0] + m * dt[0] ** 2, c * dt[1] + 2 * m * dt[0] * dt[1], m * dt[1] ** 2, 0,
             EI * (1 + eta * dt[0]), EI * eta * dt[1]]
        while P[-1] == 0:
            P.pop()
        roots = mp.polyroots(list(reversed(P)), maxsteps=200, extraprec=200)
        dP = [j * P[j] for j in range(1, len(P))]

        def g(s):
            tot = sum(1 / mp.polyval(list(reversed(dP)), r) * mp.exp(r * s) for r in roots if (r.real < 0) == (s >= 0))
            return tot if s >= 0 else -tot

        want, g0 = complex(g(mp.mpf(x))), abs(complex(g(mp.mpf(0))))
    got = receptance(track, [f], [x], speed=V)[0, 0]
    assert abs(got - want) < 1e-10 * g0


def test_kerr_foundation_static_deflection_against_the_wavenumber_integral():
    """Kerr three-parameter foundation (a rail on k_u, a massless shear layer G, k_l): not in the file format.

    Fixed frame: ``EI w'''' + m w_tt + k_u (w - u) = q`` and ``-G u'' + k_l u + k_u (u - w) = 0``.
    At rest the foundation is ``K(q) = k_u (G q^2 + k_l) / (G q^2 + k_l + k_u)``; the reference is
    ``1/(2 pi) int dq / (EI q^4 + K(q))`` by mpmath quadrature.
    """
    EI, m, ku, kl, G = sp.symbols("EI m1 ku kl G", positive=True)
    w, u = sp.Function("w"), sp.Function("u")
    W, U = w(xp, t), u(xp, t)
    eqs = [EI * sp.diff(W, xp, 4) + m * sp.diff(W, t, 2) + ku * (W - U), -G * sp.diff(U, xp, 2) + kl * U + ku * (U - W)]
    v = {EI: 6.42e6, m: 60.0, ku: 400e6, kl: 150e6, G: 2e6}
    track = custom.custom_track(eqs, [w, u], v, name="Kerr foundation")
    EIv, kuv, klv, Gv = 6.42e6, 400e6, 150e6, 2e6
    for x in (0.0, 1.3):
        with mp.workdps(25):
            def integrand(q, x=x):
                Kq = kuv * (Gv * q**2 + klv) / (Gv * q**2 + klv + kuv)
                return mp.cos(q * x) / (EIv * q**4 + Kq)

            if x == 0:
                want = float(mp.quad(integrand, [0, 1, 5, 20, mp.inf]) / mp.pi)
            else:  # oscillatory tail: mpmath's quadosc
                want = float(mp.quadosc(integrand, [0, mp.inf], omega=x) / mp.pi)
        got = receptance(track, [0.0], [x], speed=0.0)[0, 0]
        assert abs(got - want) < 1e-10 * abs(want)


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda s: ([s["rail"]], [s["w"], s["u"]]), "^equations: expected one equation per field"),
        (lambda s: ([s["rail"] + sp.Symbol("zz") * s["W"]], [s["w"]]), r"^equations\[0\]: symbols \['zz'\]"),
        (lambda s: ([s["rail"] * xp], [s["w"]]), "^equations: not linear with constant coefficients"),
        (lambda s: ([s["W"]], [s["w"]]), "^equations: the loaded field's response does not decay"),
        (lambda s: ([s["rail"]], ["w"]), "^fields: expected undefined functions"),
    ],
)
def test_bad_user_variants_are_refused_with_the_field(build, message):
    EI, m, k = sp.symbols("EI m1 k1", positive=True)
    w, u = sp.Function("w"), sp.Function("u")
    W = w(xp, t)
    s = {"w": w, "u": u, "W": W, "rail": EI * sp.diff(W, xp, 4) + m * sp.diff(W, t, 2) + k * W}
    eqs, fields = build(s)
    with pytest.raises(ValueError, match=message):
        custom.custom_track(eqs, fields, {EI: 1.0, m: 1.0, k: 1.0})


def test_user_parameter_names_that_would_clash_with_the_kernel_are_refused():
    x0 = sp.Symbol("x0", positive=True)
    w = sp.Function("w")
    with pytest.raises(ValueError, match=r"^parameters\.x0: not usable"):
        custom.custom_track([x0 * sp.diff(w(xp, t), xp, 4) + w(xp, t)], [w], {x0: 1.0})


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"shear_stiffness": 2.5e8}, r"^rail\.shear_stiffness: only for kind = 'timoshenko'"),
        ({"rotary_inertia": 0.2}, r"^rail\.rotary_inertia: only for kind = 'timoshenko'"),
        ({"kind": "timoshenko", "rotary_inertia": 0.2}, r"^rail\.shear_stiffness: required"),
        ({"kind": "timoshenko", "shear_stiffness": -1.0, "rotary_inertia": 0.2}, r"^rail\.shear_stiffness: must be >"),
        ({"kind": "timoshenko", "shear_stiffness": 1e8, "rotary_inertia": -0.2}, r"^rail\.rotary_inertia: must be >="),
        ({"kind": "timoshenco"}, r"^rail\.kind: .*did you mean 'timoshenko'"),
        ({"axial_force": math.inf}, r"^rail\.axial_force: must be finite"),
    ],
)
def test_bad_rail_variants(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Rail(6.4e6, 60.0, **kwargs)


def test_bad_layer_variants_in_a_model_file_name_the_field(tmp_path):
    from symbogie.model import io

    d = io.model_to_dict(presets.mazilu_gheti())
    d["support"][0]["shear_stiffness"] = -5.0
    with pytest.raises(ValueError, match=r"^support\[0\]\.shear_stiffness: must be >= 0, got -5.0"):
        io.model_from_dict(d)
    d["support"][0]["shear_stiffness"] = 0.0
    d["support"][1]["bending_stiffness"] = "stiff"
    with pytest.raises(ValueError, match=r"^support\[1\]\.bending_stiffness: expected a number"):
        io.model_from_dict(d)
    d["support"][1]["bending_stiffness"] = 0.0
    d["support"][1]["name"] = 3
    with pytest.raises(ValueError, match=r"^support\[1\]\.name: expected a text"):
        io.model_from_dict(d)
    d["support"][1]["name"] = "sleepers"
    d["rail"]["rotary_inertia"] = 0.24
    with pytest.raises(ValueError, match=r"^rail\.rotary_inertia: only for kind = 'timoshenko'"):
        io.model_from_dict(d)


def test_variant_model_files_round_trip_and_the_cli_refuses_bad_ones(tmp_path):
    import subprocess
    import sys

    from symbogie.model import io

    for name in ("mazilu-gheti-timoshenko", "slab-track"):
        m = io.resolve_model(name)
        assert io.loads(io.dumps(m)) == m
    bad = tmp_path / "bad.toml"
    text = io.dumps(io.resolve_model("slab-track")).replace("[rail]\n", '[rail]\nkind = "timoshenko"\n', 1)
    bad.write_text(text)
    out = tmp_path / "out.csv"
    run = subprocess.run([sys.executable, "-m", "symbogie.app.cli", "frf", str(bad), "--csv", "-o", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
    assert "rail.shear_stiffness: required for kind = 'timoshenko'" in run.stderr
    assert not out.exists()


def test_messages_use_layer_names():
    t = presets.mazilu_gheti_track()
    assert t.field_label("support[2].stiffness") == "ballast stiffness"
    assert t.field_label("rail.mass") == "rail mass"
    assert t.layer_label(1) == "sleepers"
