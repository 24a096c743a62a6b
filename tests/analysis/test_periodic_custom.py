"""A rail of the user's own on discrete supports (docs/periodic.md, "A rail of your own").

- the built-in Euler-Bernoulli and Timoshenko rails restated as user equations give the built-in
  results (receptance, Floquet waves, moving receptance, sleeper passing, FRF with sidebands) within 1e-12: the
  custom plumbing (derivation from equations, kernel generation, argument order);
- a rail no built-in route describes (Euler-Bernoulli with a sixth-order term and Kelvin-Voigt
  bending damping: three pole pairs) against a finite lattice of N supports solved directly with
  that rail's own free Green's function, written here from mpmath's roots of its dispersion
  polynomial (no code of symbogie.numeric.lattice), 1e-9; its pinned-pinned frequency against
  the closed form of its dispersion relation at k = pi/d;
- its derived ghat against the hand-written one (SymPy identity), the LaTeX of ``derive``;
- bad input: an operator not polynomial in k, odd in k, not decaying; a chain without spacing.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

import symbogie
from symbogie import Mass, Model, Rail, Spring, Track, presets
from symbogie.analysis import periodic
from symbogie.numeric import lattice
from symbogie.symbolic import custom, derive
from symbogie.symbolic import periodic as symbolic_periodic
from symbogie.symbolic.derivation import omega, t, xp

CHAIN = (Spring(180e6, 18e3, name="pad"), Mass(150.0, name="sleeper"), Spring(60e6, 48e3, name="ballast"))
D_SPACING = 0.6
F = np.array([50.0, 400.0, 1500.0])
EI, m1, kGA, rhoI, c6, eta = sp.symbols("EI m1 kGA rhoI c6 eta", positive=True)
w, psi = sp.Function("w"), sp.Function("psi")
W, PSI = w(xp, t), psi(xp, t)
#: The sixth-order rail's values: c6 k^6 = EI k^4 at k = 5 /m (a 1.3 m wavelength).
K6 = {EI: 6.42e6, m1: 60.0, c6: 6.42e6 / 25.0, eta: 2e-5}


def _eb(**kw):
    return custom.custom_track([EI * sp.diff(W, xp, 4) + m1 * sp.diff(W, t, 2)], [w], {EI: 6.42e6, m1: 60.0},
                               name="own EB", **kw)


def _k6():
    rail = -c6 * sp.diff(W, xp, 6) + EI * (sp.diff(W, xp, 4) + eta * sp.diff(W, xp, 4, t)) + m1 * sp.diff(W, t, 2)
    return custom.custom_track([rail], [w], K6, damping=[eta], name="sixth order", support=CHAIN, spacing=D_SPACING)


def _timoshenko(r: Rail):
    eqs = [m1 * sp.diff(W, t, 2) - kGA * (sp.diff(W, xp, 2) - sp.diff(PSI, xp)),
           rhoI * sp.diff(PSI, t, 2) - EI * sp.diff(PSI, xp, 2) - kGA * (sp.diff(W, xp) - PSI)]
    values = {EI: r.bending_stiffness, m1: r.mass, kGA: r.shear_stiffness, rhoI: r.rotary_inertia}
    return custom.custom_track(eqs, [w, psi], values, name="own T", support=CHAIN, spacing=D_SPACING)


def _close(a, b, rtol):
    a, b = np.asarray(a), np.asarray(b)
    assert np.abs(a - b).max() <= rtol * np.abs(b).max(), (a, b)


def test_a_restated_euler_bernoulli_rail_gives_the_built_in_results():
    own, ref = _eb(support=CHAIN, spacing=D_SPACING), Track(Rail(6.42e6, 60.0), CHAIN, spacing=D_SPACING)
    x = [0.0, 0.25, 1.9]
    _close(symbogie.receptance(own, F, x, load_position=0.1), symbogie.receptance(ref, F, x, load_position=0.1),
           1e-12)
    mine, theirs = symbogie.dispersion(own, frequency_hz=F), symbogie.dispersion(ref, frequency_hz=F)
    _close(mine.propagation_constant, theirs.propagation_constant, 1e-12)
    np.testing.assert_allclose(np.ravel(mine.stop_bands_hz), np.ravel(theirs.stop_bands_hz), rtol=1e-12)
    assert mine.pinned_pinned_hz == pytest.approx(theirs.pinned_pinned_hz, rel=1e-12)
    a = periodic.moving_receptance(own, F, 30.0, load_position=0.1, harmonics=2)
    b = periodic.moving_receptance(ref, F, 30.0, load_position=0.1, harmonics=2)
    _close(a.amplitude, b.amplitude, 1e-12)
    vehicle = presets.mazilu_gheti().vehicle
    pa = periodic.sleeper_passing(Model(own, vehicle), harmonics=2)
    pb = periodic.sleeper_passing(Model(ref, vehicle), harmonics=2)
    _close(pa.contact_force, pb.contact_force, 1e-12)


def test_a_restated_timoshenko_rail_gives_the_built_in_results_and_its_frf_with_sidebands():
    """The preset's Timoshenko rail without its loss factor (a hysteretic loss has no time-domain equation)."""
    r = presets.ballasted_sleepers_track().rail
    rail = Rail(r.bending_stiffness, r.mass, kind="timoshenko", shear_stiffness=r.shear_stiffness,
                rotary_inertia=r.rotary_inertia)
    own, ref = _timoshenko(rail), Track(rail, CHAIN, spacing=D_SPACING)
    _close(symbogie.receptance(own, F, [0.0, 0.3], load_position=0.3),
           symbogie.receptance(ref, F, [0.0, 0.3], load_position=0.3), 1e-12)
    _close(symbogie.dispersion(own, frequency_hz=F).propagation_constant,
           symbogie.dispersion(ref, frequency_hz=F).propagation_constant, 1e-12)
    a = periodic.moving_receptance(own, F, 40.0, harmonics=2)
    b = periodic.moving_receptance(ref, F, 40.0, harmonics=2)
    _close(a.amplitude, b.amplitude, 1e-12)
    vehicle = presets.mazilu_gheti().vehicle
    fa, fb = symbogie.frf(Model(own, vehicle), F[:2]), symbogie.frf(Model(ref, vehicle), F[:2])
    _close(fa.contact_force, fb.contact_force, 1e-12)
    _close(fa.rail, fb.rail, 1e-12)


# ------------------------------------------------------------------ a rail of the user's own
def _free_green_mp(f):
    """g(x) of the sixth-order rail from mpmath's roots of its D(k) = c6 k^6 + EI* k^4 - m1 w^2 (30 digits).

    EI* = EI (1 + i w eta) (Kelvin-Voigt); g(x) = -i sum over the roots with Im k_p < 0 of
    exp(-i k_p |x|) / D'(k_p) (docs/periodic.md, :eq:`eq-free-green`).
    """
    with mp.workdps(30):
        wm = 2 * mp.pi * mp.mpf(f)
        C6, EIs, m = mp.mpf(K6[c6]), K6[EI] * (1 + 1j * wm * K6[eta]), mp.mpf(K6[m1])
        roots = mp.polyroots([C6, 0, EIs, 0, 0, 0, -m * wm**2], maxsteps=400, extraprec=80)
        lower = [kp for kp in roots if mp.im(kp) < 0]
        assert len(lower) == 3
        amp = [complex(-1j / (6 * C6 * kp**5 + 4 * EIs * kp**3)) for kp in lower]
        ks = [complex(kp) for kp in lower]
    return lambda x: sum(a * np.exp(-1j * kk * np.abs(x)) for a, kk in zip(amp, ks))


def _finite_lattice(f, x0, receivers, n_supports):
    """The rail at the receivers over N supports (dense solve): u_j + K_s sum_l g((j - l) d) u_l = g(j d - x0)."""
    g = _free_green_mp(f)
    Kp, Kb = 180e6 + 2j * math.pi * f * 18e3, 60e6 + 2j * math.pi * f * 48e3 - (2 * math.pi * f) ** 2 * 150.0
    Ks = Kp * Kb / (Kp + Kb)  # pad on sleeper on ballast, written out
    j = np.arange(n_supports) - n_supports // 2
    xs = j * D_SPACING
    toeplitz = g(np.arange(-(n_supports - 1), n_supports) * D_SPACING)
    A = np.eye(n_supports) + Ks * toeplitz[j[:, None] - j[None, :] + n_supports - 1]
    u = np.linalg.solve(A, g(xs - x0))
    return g(receivers - x0) - Ks * (g(receivers[:, None] - xs[None, :]) @ u)


def test_a_sixth_order_rail_equals_a_finite_lattice_solved_with_its_own_green_function():
    """G(x0, x0), G(x0 + 0.2, x0), G(x0 + 2.5, x0) at rest against N = 801 supports: 1e-9 relative.

    The least decaying Floquet wave loses at least 0.14 Np/m here (``dispersion``), so the ends
    240 m away change G by less than exp(-33); 601 supports agree with 801 to 1e-9 as well.
    """
    track = _k6()
    x0 = 0.2
    receivers = np.array([x0, x0 + 0.2, x0 + 2.5])
    assert np.asarray(symbogie.dispersion(track, frequency_hz=F).decay)[:, 0].min() > 0.14
    G = np.asarray(symbogie.receptance(track, F, receivers, load_position=x0))
    for i, f in enumerate(F):
        ref = _finite_lattice(f, x0, receivers, 801)
        if i == 2:
            np.testing.assert_allclose(_finite_lattice(f, x0, receivers, 601), ref, rtol=1e-9, atol=0)
        np.testing.assert_allclose(G[i], ref, rtol=1e-9, atol=0)


def test_the_sixth_order_rail_has_three_pairs_and_its_own_pinned_pinned_frequency():
    """f_pp solves c6 k^6 + EI k^4 = m1 w^2 at k = pi/d (the undamped rail; the supports do not enter)."""
    track = _k6()
    k = math.pi / D_SPACING
    f_pp = math.sqrt((K6[c6] * k**6 + K6[EI] * k**4) / K6[m1]) / (2 * math.pi)
    disp = symbogie.dispersion(track, frequency_hz=F)
    assert disp.pinned_pinned_hz == pytest.approx(f_pp, rel=1e-12)
    assert np.asarray(disp.propagation_constant).shape == (F.size, 3)


def test_the_derived_receptance_of_the_sixth_order_rail_is_the_hand_written_one():
    spec = symbolic_periodic.custom_rail(_k6())
    num, den = symbolic_periodic.wavenumber_receptance(spec)
    s = symbolic_periodic.s
    hand = 1 / (c6 * s**3 + EI * (1 + sp.I * omega * eta) * s**2 - m1 * omega**2)
    assert sp.simplify(num.as_expr() / den.as_expr() - hand) == 0
    latex = derive(_k6()).latex()
    assert "c_{6} k^{6}" in latex and r"\cos b d" in latex and "K_s" in latex


def test_slowly_a_sixth_order_rail_gives_the_bay_fourier_coefficients_of_its_stationary_receptance():
    """V -> 0+: a_n -> (1/d) int_0^d G(x, x) exp(-i 2 pi n (x - x0)/d) dx (the closed form at rest), O(V) for n != 0.

    The moving receptance's wavenumber integrals over three pole pairs against the stationary
    geometric series; the trapezoid over 600 points of the bay is exact to far below the O(V) error.
    """
    track, f, x0 = _k6(), 1000.0, 0.1
    xs = x0 + D_SPACING * np.arange(600) / 600
    G = np.array([np.asarray(symbogie.receptance(track, [f], [x], load_position=x))[0, 0] for x in xs])
    n = np.arange(-2, 3)
    c = np.array([np.mean(G * np.exp(-2j * np.pi * k * (xs - x0) / D_SPACING)) for k in n])
    errors = []
    for V in (0.04, 0.02):
        a = periodic.moving_receptance(track, [f], V, load_position=x0, harmonics=2, rtol=1e-10).amplitude[0]
        errors.append(np.abs(a - c) / np.abs(c))  # each harmonic against its own size
    assert np.all(np.abs(c[[0, 1, 3, 4]]) > 1e-5 * abs(c[2]))  # the harmonics are there: the check is not trivial
    assert errors[1].max() < 1e-4, errors
    assert np.all((1.8 < errors[0] / errors[1])[[0, 1, 3, 4]] & (errors[0] / errors[1] < 2.2)[[0, 1, 3, 4]]), errors
    frf = symbogie.frf(Model(track, presets.mazilu_gheti().vehicle), [f])
    assert np.all(np.isfinite(np.asarray(frf.rail)))


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    ("rail", "message"),
    [
        (EI * sp.Derivative(W, (xp, c6)) + m1 * sp.diff(W, t, 2),
         r"^equations\[0\]: the rail's operator is not a polynomial in the wavenumber k"),
        (EI * sp.diff(W, xp, 4) + m1 * sp.diff(W, t, 2) + c6 * sp.diff(W, xp, 3),
         r"^equations: the free rail's ghat = N\(k\)/D\(k\) is not even in the wavenumber k"),
        (m1 * sp.diff(W, t, 2) + c6 * W, r"^equations: the free rail's ghat = N\(k\^2\)/D\(k\^2\) does not decay"),
        (EI * sp.diff(W, xp, 4) + m1 * sp.diff(W, t, 2) + c6 * sp.diff(W, t),
         r"^equations: the rail is held to ground \(D\(0, w\) = "),
    ],
    ids=["fractional-order", "odd-in-k", "no-decay", "held-to-ground"],
)
def test_a_rail_that_the_lattice_cannot_take_is_refused_naming_the_field(rail, message):
    with pytest.raises(ValueError, match=message):
        custom.custom_track([rail], [w], {EI: 6.42e6, m1: 60.0, c6: 2.0}, support=CHAIN, spacing=D_SPACING)


def test_a_chain_without_a_spacing_and_a_bad_chain_are_refused():
    with pytest.raises(ValueError, match=r"^support: a continuous variant of your own holds its support"):
        _eb(support=CHAIN)
    with pytest.raises(ValueError, match=r"^support\[1\]\.kind: expected 'mass'"):
        _eb(support=(CHAIN[0], CHAIN[0]), spacing=D_SPACING)
    with pytest.raises(ValueError, match=r"^spacing: "):
        _eb(support=CHAIN, spacing=-0.6)


def test_the_analyses_of_continuous_tracks_refuse_a_rail_of_your_own_on_sleepers_naming_the_spacing():
    model = Model(_k6(), presets.mazilu_gheti().vehicle)
    with pytest.raises(ValueError, match=r"^track\.spacing: 'sixth order' is a rail of your own on discrete supports"):
        symbogie.deflection(model, [0.0])
    with pytest.raises(ValueError, match=r"^model\.track\.spacing: resonances are not defined"):
        symbogie.resonances(model)


def test_the_undamped_copy_scales_the_rail_and_the_chain():
    bare = _k6().with_damping_scaled(0.0)
    assert bare.undamped and not _k6().undamped
    assert lattice.support_stiffness(bare, np.array([100.0]))[0].imag == 0.0


def test_the_rail_kernel_is_rebuilt_from_the_equations_the_track_carries():
    """A new process has only the CustomTrack's text: the same source gives the same kernel, a wrong key is refused."""
    track = _k6()
    first = symbolic_periodic.kernel_source("rail", track.signature, lattice.GENERATOR_VERSION, source=track.source)
    again = symbolic_periodic.kernel_source("rail", track.signature, lattice.GENERATOR_VERSION, source=track.source)
    assert first == again and "ARGUMENTS = ('omega', 'EI', 'm1', 'c6', 'eta')" in first and "DEGREE_D = 3" in first
    with pytest.raises(ValueError, match=r"^source: the equations hash to 'U-"):
        symbolic_periodic.kernel_source("rail", "U-0123456789abcdef", lattice.GENERATOR_VERSION, source=track.source)
    with pytest.raises(ValueError, match=r"^rail: the kernel of the rail of your own 'U-fedcba9876543210' is not"):
        lattice.rail_kernel("U-fedcba9876543210")
