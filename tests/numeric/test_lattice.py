"""A rail on discrete supports at rest, checked independently of the closed forms.

- the lattice sum ``S(b, w)`` against a direct sum in mpmath (30 digits, tail bounded);
- the stationary receptance ``G(x, x0)`` against a finite lattice of N supports solved as a dense
  linear system with the free rail's own Green's function, written here from mpmath's roots of
  the rail's dispersion polynomial (no code of symbogie.numeric.lattice);
- the Floquet multipliers against the decay of the support displacements of that finite lattice;
- the pinned-pinned frequency against the rails' closed forms;
- the smeared limit d -> 0 against the continuous track's receptance (rate d^2).
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest

import symbogie
from symbogie import Mass, Rail, Spring, Track, presets
from symbogie.analysis.periodic import dispersion, receptance
from symbogie.numeric import lattice

CHAIN = (Spring(180e6, 18e3, name="pad"), Mass(150.0, name="sleeper"), Spring(60e6, 48e3, name="ballast"))
#: Euler-Bernoulli rail in compression with a loss factor, and the preset's Timoshenko rail.
EB = Track(Rail(6.38043e6, 60.2, axial_force=-1.5e6, loss_factor=0.03), CHAIN, spacing=0.6)
TIMO = presets.ballasted_sleepers_track()


def _ghat_mp(track, k, w):
    """The free rail's wavenumber receptance from its textbook equations (docs/periodic.md), in mpmath."""
    r = track.rail
    EI = r.bending_stiffness * (1 + 1j * r.loss_factor * mp.sign(w))
    if r.kind == "timoshenko":
        B = EI * k**2 + r.shear_stiffness - r.rotary_inertia * w**2
        A = (r.shear_stiffness + r.axial_force) * k**2 - r.mass * w**2
        return B / (A * B - r.shear_stiffness**2 * k**2)
    return 1 / (EI * k**4 + r.axial_force * k**2 - r.mass * w**2)


def _kummer(track, w):
    """``(alpha, beta4, C6)``: ghat(k) = alpha/k^2 + beta4/k^4 + O(k^-6), and a bound C6 of the k^6 remainder.

    Euler-Bernoulli: alpha = 0, beta4 = 1/EI*; the remainder is -(N k^2 - m w^2)/(EI*^2 k^6 (1 + ...)).
    Timoshenko: 1/ghat = (kGA + N) k^2 - m w^2 - kGA^2/EI* + kGA^2 beta0/(EI*^2 k^2) + ..., beta0 = kGA - rhoI w^2,
    so alpha = 1/(kGA + N), beta4 = alpha^2 (m w^2 + kGA^2/EI*). C6 is four times the next term's size (valid where
    the expansion's ratio is below 1e-3, |k| > 2000/m here).
    """
    r = track.rail
    EI = r.bending_stiffness * (1 + 1j * r.loss_factor)
    if r.kind != "timoshenko":
        return 0, 1 / EI, 4 * (abs(r.axial_force) + r.mass * w**2 / 4e6) / abs(EI) ** 2
    alpha = 1 / (r.shear_stiffness + r.axial_force)
    e1 = r.mass * w**2 + r.shear_stiffness**2 / EI
    beta0 = r.shear_stiffness - r.rotary_inertia * w**2
    C6 = 4 * (alpha**3 * abs(e1) ** 2 + alpha**2 * r.shear_stiffness**2 * abs(beta0) / abs(EI) ** 2)
    return alpha, alpha**2 * e1, C6


def _tail_bound(C6, b, d, M):
    """sum_{|n| > M} C6 / |b_n|^6 / d <= 2 C6 (d/2pi)^6 / (5 (M' - 1)^5) / d, M' = M - |b| d / 2pi."""
    m_eff = M - abs(b) * d / (2 * math.pi)
    return 2 * C6 * (d / (2 * math.pi)) ** 6 / (5 * (m_eff - 1) ** 5) / d


@pytest.mark.parametrize("track", [EB, TIMO], ids=["EB", "T"])
def test_the_closed_form_lattice_sum_equals_the_direct_sum_in_mpmath(track):
    """S = (1/d) sum_n ghat(b + 2 pi n/d): 30 digits, |n| <= 1000 after subtracting the k^-2 and k^-4 terms
    (summed in closed form), the tail bounded below 1e-14 S."""
    d = track.spacing
    f = np.array([10.0, 310.0, 1067.0, 2900.0])
    b = np.array([0.37, 5.2, math.pi / d - 1e-3, 1.1])
    S = lattice.lattice_sum(lattice.rail_poles(track, 2 * np.pi * f), b, d)
    M = 1000
    with mp.workdps(30):
        for i in range(f.size):
            w = 2 * mp.pi * f[i]
            alpha, beta4, C6 = _kummer(track, w)
            bi, dm = mp.mpf(float(b[i])), mp.mpf(d)
            bn = [bi + 2 * mp.pi * n / dm for n in range(-M, M + 1)]
            direct = mp.fsum(_ghat_mp(track, k, w) - alpha / k**2 - beta4 / k**4 for k in bn) / dm
            u = bi * dm / 2  # sum_n 1/b_n^2 = (d/2)^2 csc^2 u, sum_n 1/b_n^4 = (d/2)^4 (2 + cos 2u) / (3 sin^4 u)
            kummer = (alpha * (dm / 2) ** 2 / mp.sin(u) ** 2
                      + beta4 * (dm / 2) ** 4 * (2 + mp.cos(2 * u)) / (3 * mp.sin(u) ** 4)) / dm
            ref = complex(direct + kummer)
            assert _tail_bound(C6, b[i], d, M) < 1e-14 * abs(ref)
            assert abs(S[i] - ref) <= 1e-12 * abs(ref), (f[i], S[i], ref)


def _free_green_mp(track, w):
    """g(x) of the free rail from mpmath's roots of D(k^2) (a polynomial in k): -i sum Res exp(-i k_p |x|)."""
    r = track.rail
    EI = r.bending_stiffness * (1 + 1j * r.loss_factor)
    with mp.workdps(30):
        if r.kind == "timoshenko":
            kGA, rhoI, N, m = r.shear_stiffness, r.rotary_inertia, r.axial_force, r.mass
            # D = (kGA+N) EI k^4 + [(kGA+N)(kGA - rhoI w^2) - m w^2 EI - kGA^2] k^2 - m w^2 (kGA - rhoI w^2)
            c4 = (kGA + N) * EI
            c2 = (kGA + N) * (kGA - rhoI * w**2) - r.mass * w**2 * EI - kGA**2
            c0 = -m * w**2 * (kGA - rhoI * w**2)
        else:
            c4, c2, c0 = EI, r.axial_force, -r.mass * w**2
        roots = mp.polyroots([c4, 0, c2, 0, c0], maxsteps=200, extraprec=60)
        lower = [kp for kp in roots if mp.im(kp) < 0]
        assert len(lower) == 2
        res = [_numer(track, kp, w) / (4 * c4 * kp**3 + 2 * c2 * kp) for kp in lower]  # Res of N(k^2)/D(k^2)
        amp = [complex(-1j * rp) for rp in res]
        ks = [complex(kp) for kp in lower]
    return lambda x: sum(a * np.exp(-1j * kk * np.abs(x)) for a, kk in zip(amp, ks))


def _numer(track, k, w):
    r = track.rail
    if r.kind != "timoshenko":
        return 1
    return r.bending_stiffness * (1 + 1j * r.loss_factor) * k**2 + r.shear_stiffness - r.rotary_inertia * w**2


def _finite_lattice(track, f, x0, receivers, n_supports):
    """Rail displacement at the receivers and the support displacements of N supports (dense solve).

    ``u_j + K_s sum_l g((j - l) d) u_l = g(j d - x0)``, then ``G = g(x - x0) - K_s sum_j g(x - j d) u_j``.
    """
    w = 2 * math.pi * f
    g = _free_green_mp(track, w)
    Ks = complex(lattice.support_stiffness(track, np.array([w]))[0])
    j = np.arange(n_supports) - n_supports // 2
    xs = j * track.spacing
    toeplitz = g(np.arange(-(n_supports - 1), n_supports) * track.spacing)
    A = np.eye(n_supports) + Ks * toeplitz[j[:, None] - j[None, :] + n_supports - 1]
    u = np.linalg.solve(A, g(xs - x0))
    G = g(receivers - x0) - Ks * (g(receivers[:, None] - xs[None, :]) @ u)
    return G, u, j


def test_the_support_stiffness_of_pad_sleeper_ballast():
    w = 2 * np.pi * np.array([5.0, 130.0, 2000.0])
    Kp, Kb = 180e6 + 1j * w * 18e3, 60e6 + 1j * w * 48e3
    ref = Kp * (Kb - w**2 * 150.0) / (Kp + Kb - w**2 * 150.0)
    assert np.allclose(lattice.support_stiffness(EB, w), ref, rtol=1e-14, atol=0)


@pytest.mark.parametrize("track", [EB, TIMO], ids=["EB", "T"])
@pytest.mark.parametrize("x0", [0.0, 0.3], ids=["over-a-sleeper", "midspan"])
def test_the_stationary_receptance_equals_a_finite_lattice(track, x0):
    """G(x0, x0) and G(x0 + 3 m, x0), 10-3000 Hz, against N = 1001 supports: 1e-9 relative.

    The ends of the finite lattice are 300 m away and the least decaying wave loses at least
    0.09 Np/m (``dispersion``), so they change G by less than exp(-27) ~ 2e-12; a lattice of 701
    supports (ends at 210 m, exp(-19) ~ 6e-9) agrees with it to 1e-8 at the least damped frequency.
    """
    f = np.array([10.0, 120.0, 480.0, 1000.0, 2000.0, 3000.0])
    receivers = np.array([x0, x0 + 3.0])
    G = receptance(track, f, receivers, load_position=x0)
    assert np.asarray(dispersion(track, f).decay)[:, 0].min() > 0.09
    for i, fi in enumerate(f):
        ref, _, _ = _finite_lattice(track, fi, x0, receivers, 1001)
        if fi == 1000.0:
            coarse, _, _ = _finite_lattice(track, fi, x0, receivers, 701)
            assert np.allclose(coarse, ref, rtol=1e-8, atol=0)
        assert np.allclose(np.asarray(G)[i], ref, rtol=1e-9, atol=0), (fi, np.asarray(G)[i], ref)


def test_the_floquet_multiplier_is_the_decay_of_the_support_displacements():
    """Far from the load the support displacements of the finite lattice fall by the least decaying z_f per bay."""
    f = 700.0
    _, u, j = _finite_lattice(TIMO, f, 0.0, np.array([0.0]), 1001)
    c, z, b = lattice.floquet(TIMO, np.array([2 * np.pi * f]))
    zl = z[np.argmax(np.abs(z[:, 0])), 0]
    zo = z[np.argmin(np.abs(z[:, 0])), 0]
    i = int(np.flatnonzero(j == 60)[0])
    ratio = u[i + 1] / u[i]
    assert abs(zo / zl) ** 60 < 1e-12  # the other wave has died out by support 60
    assert abs(ratio - zl) < 1e-9 * abs(zl)
    assert b[np.argmax(np.abs(z[:, 0])), 0] == pytest.approx(1j * np.log(zl) / TIMO.spacing, rel=1e-14)


def test_the_stationary_receptance_is_reciprocal_and_periodic():
    f = [150.0, 1300.0]
    d = TIMO.spacing
    a = np.asarray(receptance(TIMO, f, [0.41, 2.0], load_position=-0.7))
    b = np.asarray(receptance(TIMO, f, [-0.7], load_position=0.41))[:, 0]
    c = np.asarray(receptance(TIMO, f, [0.41 + 3 * d, 2.0 + 3 * d], load_position=-0.7 + 3 * d))
    assert np.allclose(a[:, 0], b, rtol=1e-12, atol=0)
    assert np.allclose(a, c, rtol=1e-11, atol=0)


def test_the_pinned_pinned_frequency_of_the_rails():
    """EB: (pi / (2 d^2)) sqrt(EI/m); Timoshenko: the lower root of its dispersion relation at k = pi/d."""
    d = 0.6
    eb = Track(Rail(6.38043e6, 60.2), CHAIN, spacing=d)
    assert dispersion(eb, [100.0]).pinned_pinned_hz == pytest.approx(math.pi / (2 * d**2) * math.sqrt(6.38043e6 / 60.2),
                                                                     rel=1e-13)
    r = TIMO.rail
    k2 = (math.pi / d) ** 2
    # D = EI kGA k^4 - (EI m + kGA rhoI) w^2 k^2 - m w^2 (kGA - rhoI w^2) = 0, a quadratic in w^2
    a = r.mass * r.rotary_inertia
    bq = -(r.bending_stiffness * r.mass * k2 + r.shear_stiffness * r.rotary_inertia * k2 + r.mass * r.shear_stiffness)
    cq = r.bending_stiffness * r.shear_stiffness * k2**2
    w2 = (-bq - math.sqrt(bq * bq - 4 * a * cq)) / (2 * a)
    fpp = dispersion(TIMO, [100.0]).pinned_pinned_hz
    assert fpp == pytest.approx(math.sqrt(w2) / (2 * math.pi), rel=1e-12)
    assert fpp < math.pi / (2 * d**2) * math.sqrt(r.bending_stiffness / r.mass)


def test_the_pinned_pinned_frequency_opens_a_stop_band():
    """The undamped Euler-Bernoulli track: a stop band starts at the pinned-pinned frequency (no wave propagates)."""
    eb = Track(Rail(6.38043e6, 60.2), CHAIN, spacing=0.6)
    D = dispersion(eb, np.linspace(20.0, 2000.0, 50))
    fpp = D.pinned_pinned_hz
    band = [bnd for bnd in D.stop_bands_hz if abs(bnd[0] - fpp) < 1e-6 * fpp]
    assert band and band[0][1] > fpp * 1.01
    bare = eb.with_damping_scaled(0.0)
    inside = lattice.floquet(bare, np.array([2 * np.pi * 0.5 * (band[0][0] + band[0][1])]))[1]
    assert np.all(np.abs(inside) < 1 - 1e-3)  # every wave decays inside the band


def test_the_smeared_limit_of_the_stationary_receptance():
    """d -> 0 with the support per metre fixed: G -> the continuous track's receptance, error ~ d^2."""
    base = TIMO.smeared()
    cont = Track(Rail(6.38043e6, 60.2, kind="timoshenko", shear_stiffness=2.485e8, rotary_inertia=0.2385), base.support)
    f = np.array([50.0, 300.0, 1000.0, 2000.0])
    Gc = np.asarray(symbogie.receptance(cont, f, [0.0, 3.0], speed=0.0))
    errors = []
    for d in (0.15, 0.075, 0.0375):
        Gd = np.asarray(receptance(cont.discrete(d), f, [0.0, 3.0], load_position=0.0))
        errors.append(np.max(np.abs(Gd / Gc - 1)))
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 2e-3
    assert np.all(rates > 1.9) and np.all(rates < 2.1), rates
