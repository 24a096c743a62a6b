"""A harmonic load moving over discrete supports: the amplitudes a_n, checked independently.

- against an mpmath quadrature of the defining integral with the lattice sum summed directly
  (the free rail, the support stiffness and the lattice terms written here from their textbook
  forms; no code of symbogie.numeric);
- V = 0 gives the stationary receptance; V -> 0+ the Fourier coefficients over a bay of G(x, x);
- the smeared limit d -> 0: a_0 -> the continuous track's moving-frame receptance, a_n -> 0;
- bad input.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest

import symbogie
from symbogie import Mass, Rail, Spring, Track, presets
from symbogie.periodic import MAX_HARMONICS, moving_receptance, receptance

CHAIN = (Spring(180e6, 18e3, name="pad"), Mass(150.0, name="sleeper"), Spring(60e6, 48e3, name="ballast"))
EB = Track(Rail(6.38043e6, 60.2, axial_force=-1.0e6, loss_factor=0.02), CHAIN, spacing=0.6)


class _Reference:
    """a_n of docs/periodic.md by mpmath's quadrature (its float context ``fp``, 15 digits).

    The free rail (Euler-Bernoulli or Timoshenko), K_s and S = (1/d) sum_n ghat(b + 2 pi n/d) are
    written out here; the lattice sum is summed directly over |n| <= 30, and beyond by the first
    terms of ghat's expansion, alpha/k^2 + beta4/k^4 + beta6/k^6, summed with the Hurwitz zeta
    function; the remainder is O(k^-8) and below 1e-14 of S here. For n = 0 the free rail's own
    term and its support correction are integrated together, ghat_0 (1 - (K_s/d) ghat_0 psi),
    finite at ghat_0's poles.
    """

    def __init__(self, track, W, V, M=30):
        self.ctx = mp.fp
        self.r, self.d, self.W, self.V, self.M = track.rail, track.spacing, W, V, M
        ch = track.support
        self.kp, self.cp = ch[0].stiffness, ch[0].damping
        self.ms, self.kb, self.cb = ch[1].mass, ch[2].stiffness, ch[2].damping
        self.cache = {}

    def EI(self, w):
        return self.r.bending_stiffness * (1 + 1j * self.r.loss_factor * (1 if w > 0 else -1))

    def ghat(self, k, w):
        r = self.r
        if r.kind == "timoshenko":
            B = self.EI(w) * k**2 + r.shear_stiffness - r.rotary_inertia * w**2
            A = (r.shear_stiffness + r.axial_force) * k**2 - r.mass * w**2
            return B / (A * B - r.shear_stiffness**2 * k**2)
        return 1 / (self.EI(w) * k**4 + r.axial_force * k**2 - r.mass * w**2)

    def expansion(self, w):
        """ghat = alpha/k^2 + beta4/k^4 + beta6/k^6 + O(k^-8).

        Timoshenko: 1/ghat = a k^2 - e1 + e2/k^2 - ..., a = kGA + N, e1 = m w^2 + kGA^2/EI,
        e2 = kGA^2 (kGA - rhoI w^2)/EI^2, so alpha = 1/a, beta4 = e1/a^2, beta6 = e1^2/a^3 - e2/a^2.
        Euler-Bernoulli: alpha = 0, beta4 = 1/EI, beta6 = -N/EI^2.
        """
        r, EI = self.r, self.EI(w)
        if r.kind != "timoshenko":
            return 0.0, 1 / EI, -r.axial_force / EI**2
        a = r.shear_stiffness + r.axial_force
        e1 = r.mass * w**2 + r.shear_stiffness**2 / EI
        e2 = r.shear_stiffness**2 * (r.shear_stiffness - r.rotary_inertia * w**2) / EI**2
        return 1 / a, e1 / a**2, e1**2 / a**3 - e2 / a**2

    def Ks(self, w):
        Kp, Kb = self.kp + 1j * w * self.cp, self.kb + 1j * w * self.cb
        return Kp * (Kb - w**2 * self.ms) / (Kp + Kb - w**2 * self.ms)

    def S(self, b, w):
        d, c = self.d, self.ctx
        direct = c.fsum(self.ghat(b + 2 * c.pi * n / d, w) for n in range(-self.M, self.M + 1))
        a = b * d / (2 * c.pi)  # sum_{|n| > M} 1/b_n^p = (d/2pi)^p [zeta(p, M+1+a) + zeta(p, M+1-a)] (Hurwitz)
        tail = sum(coef * (d / (2 * c.pi)) ** p * (c.zeta(p, self.M + 1 + a) + c.zeta(p, self.M + 1 - a))
                   for p, coef in zip((2, 4, 6), self.expansion(w)))
        return (direct + tail) / d

    def integrand(self, n, beta, s=0.0):
        if beta not in self.cache:
            w = self.W + self.V * beta
            K = self.Ks(w)
            self.cache[beta] = (K, self.S(beta, w), w)
        K, S, w = self.cache[beta]
        g0 = self.ghat(beta, w)
        psi = 1 / (1 + K * S)
        phase = self.ctx.exp(-1j * (beta - 2 * self.ctx.pi * n / self.d) * s)  # receiver s ahead of the load
        if n == 0:
            return g0 * (1 - K / self.d * g0 * psi) * phase / (2 * self.ctx.pi)
        return -K * g0 * self.ghat(beta - 2 * self.ctx.pi * n / self.d, w) * psi * phase / (2 * self.ctx.pi * self.d)

    def a(self, n, x0, L, s=0.0):
        c, n = self.ctx, int(n)  # a Python int: mpmath's float context takes numpy complex for real
        pts = list(np.arange(-L, L + 1e-9, 0.25)) + [-self.W / self.V]
        pts = sorted(p for p in set(pts) if -L <= p <= L)
        value = c.fsum(c.quad(lambda b: self.integrand(n, b, s), [pts[i], pts[i + 1]]) for i in range(len(pts) - 1))
        if n == 0:  # the free rail beyond |beta| = L; oscillating for s != 0: by periods up to X = L + 3000,
            # beyond which |int_X^inf ghat exp(-i beta s)| <= 2 |ghat(X)| / |s| (by parts) < 1e-21 here
            free = lambda b: self.ghat(b, self.W + self.V * b) * c.exp(-1j * b * s) / (2 * c.pi)  # noqa: E731
            if s == 0:
                value += c.quad(free, [L, c.inf]) + c.quad(free, [-c.inf, -L])
            else:
                ends = np.arange(L, L + 3000.0, 2 * math.pi / abs(s))
                value += c.fsum(c.quad(free, [a, b]) + c.quad(free, [-b, -a]) for a, b in zip(ends[:-1], ends[1:]))
        return complex(value * c.exp(2j * c.pi * n * x0 / self.d))

    def tail_bound(self, L, H=2):
        """2 int_{|beta| > L} |K_s| max_{|n| <= H} |ghat(beta) ghat(beta - 2 pi n/d)| d beta / (2 pi d): |psi| <= 2."""
        c = self.ctx

        def f(b):
            w = self.W + self.V * b
            far = abs(b) - 2 * c.pi * H / self.d
            return abs(self.Ks(w)) * abs(self.ghat(b, w)) * abs(self.ghat(far, w))

        return 2 * (c.quad(f, [L, c.inf]) + c.quad(f, [-c.inf, -L])) / (2 * c.pi * self.d)


@pytest.mark.slow
@pytest.mark.parametrize("f", [120.0, 900.0])
def test_the_amplitudes_equal_an_mpmath_quadrature_with_direct_lattice_sums(f):
    """a_n, |n| <= 2, at V = 60 m/s, load at midspan: 1e-9 of max |a_n| (normwise).

    The reference integrates |beta| <= 110 with mpmath's tanh-sinh on pieces of 0.25 /m; the support
    correction beyond is bounded (``tail_bound``, with |psi| <= 2, which the reference's own values
    at |beta| = 110 confirm) below 1e-10 of |a_0|.
    """
    V, x0, L = 60.0, 0.3, 110.0
    res = moving_receptance(EB, [f], V, load_position=x0, harmonics=2, rtol=1e-11)
    ref = _Reference(EB, 2 * math.pi * f, V)
    values = np.array([ref.a(n, x0, L) for n in range(-2, 3)])
    scale = np.abs(values).max()
    for b in (L, -L):
        K, S, _ = ref.cache.get(b) or (ref.Ks(ref.W + V * b), ref.S(b, ref.W + V * b), None)
        assert abs(1 / (1 + K * S)) <= 2
    assert ref.tail_bound(L) < 1e-10 * abs(values[2])
    assert res.error[0] < 1e-10 * scale
    assert np.abs(res.amplitude[0] - values).max() <= 1e-9 * scale, (res.amplitude[0], values)


@pytest.mark.slow
def test_the_transfer_to_a_receiver_behind_the_load_equals_the_mpmath_quadrature():
    """A receiver 2.1 m behind the load (the next wheel), 900 Hz: a_n(s) of the harmonic balance, 1e-9 normwise.

    The free rail's term beyond |beta| = 110 oscillates (exp(-i beta s)): integrated period by period.
    """
    from symbogie.numeric.moving import transfer_harmonics

    f, V, s = 900.0, 60.0, -2.1
    out = transfer_harmonics(EB, np.array([2 * math.pi * f]), V, 2, np.array([s]), 1e-11)
    n = np.arange(-2, 3)
    mine = -out["Gamma"][0, 0][:, 2]  # receiver harmonic n from the source's harmonic 0, x0 = 0
    mine[2] = out["D"][0, 0, 2]
    ref = _Reference(EB, 2 * math.pi * f, V)
    values = np.array([ref.a(k, 0.0, 110.0, s) for k in n])
    assert np.abs(mine - values).max() <= 1e-9 * np.abs(values).max(), (mine, values)


@pytest.mark.slow
def test_on_a_timoshenko_rail_the_amplitudes_equal_the_mpmath_quadrature_over_the_same_range():
    """The preset's Timoshenko rail (loss factor 0.02), 500 Hz, V = 60 m/s: a_n, |n| <= 2, 1e-9 normwise.

    The support correction of a Timoshenko rail decays only like beta^-3, so both sides integrate it
    over |beta| <= 60 (``beta_max``; the free rail's term over all beta): this checks the
    integrand, the quadrature and the free rail's closed-form tail. The truncation itself is
    checked by :func:`test_the_truncation_of_a_timoshenko_rail_is_within_its_estimate`.
    """
    from symbogie.numeric.moving import moving_harmonics

    t, f, V, L = presets.ballasted_sleepers_track(), 500.0, 60.0, 60.0
    a, err = moving_harmonics(t, np.array([2 * math.pi * f]), V, 0.3, 2, 1e-11, beta_max=L)
    ref = _Reference(t, 2 * math.pi * f, V)
    values = np.array([ref.a(n, 0.3, L) for n in range(-2, 3)])
    assert np.abs(a[0] - values).max() <= 1e-9 * np.abs(values).max(), (a[0], values)


def test_the_truncation_of_a_timoshenko_rail_is_within_its_estimate():
    """a_n at rtol 1e-7 against the same with four times the range: within the reported error."""
    from symbogie.numeric.moving import moving_harmonics, truncation

    t, V = presets.ballasted_sleepers_track(), 60.0
    W = 2 * math.pi * np.array([150.0, 900.0])
    a, err = moving_harmonics(t, W, V, 0.0, 2, 1e-7)
    tol = 1e-7 * np.abs(a[:, 2])
    B = truncation(t, W, V, 2, 0.25 * tol * 2 * math.pi * t.spacing)
    wide = np.array([moving_harmonics(t, W[[i]], V, 0.0, 2, 1e-9, beta_max=4 * B[i])[0][0] for i in range(2)])
    assert np.all(np.abs(a - wide).max(axis=1) <= err), (np.abs(a - wide).max(axis=1), err)
    assert np.all(err < 2e-7 * np.abs(a[:, 2]))


def test_at_rest_the_moving_receptance_is_the_stationary_one():
    f = [40.0, 700.0]
    res = moving_receptance(EB, f, 0.0, load_position=0.17, harmonics=3)
    G = np.asarray(receptance(EB, f, [0.17], load_position=0.17))[:, 0]
    assert np.array_equal(res.harmonics, np.arange(-3, 4))
    assert np.allclose(res.amplitude[:, 3], G, rtol=1e-15, atol=0)
    assert np.all(res.amplitude[:, [0, 1, 2, 4, 5, 6]] == 0)


def test_the_load_position_enters_as_a_phase():
    """|a_n| does not depend on x0; a_n(x0) = a_n(0) exp(i 2 pi n x0 / d)."""
    a = moving_receptance(EB, [300.0], 45.0, load_position=0.0, harmonics=2, rtol=1e-9).amplitude[0]
    b = moving_receptance(EB, [300.0], 45.0, load_position=0.23, harmonics=2, rtol=1e-9).amplitude[0]
    n = np.arange(-2, 3)
    assert np.allclose(b, a * np.exp(2j * np.pi * n * 0.23 / 0.6), rtol=1e-8, atol=1e-9 * np.abs(a).max())


def test_slowly_the_amplitudes_tend_to_the_bay_fourier_coefficients_of_the_stationary_receptance():
    """V -> 0+: u(t) ~ G(x0 + V t, x0 + V t): a_n -> (1/d) int_0^d G(x, x) exp(-i 2 pi n (x - x0)/d) dx, error O(V)."""
    f, x0, d = 400.0, 0.1, EB.spacing
    xs = x0 + d * np.arange(1200) / 1200
    G = np.array([np.asarray(receptance(EB, [f], [x], load_position=x))[0, 0] for x in xs[::1]])
    n = np.arange(-2, 3)
    c = np.array([np.mean(G * np.exp(-2j * np.pi * k * (xs - x0) / d)) for k in n])  # trapezoid, periodic
    errors = []
    for V in (0.04, 0.02):
        a = moving_receptance(EB, [f], V, load_position=x0, harmonics=2, rtol=1e-10).amplitude[0]
        errors.append(np.abs(a - c).max() / np.abs(c).max())
    assert abs(c[1]) > 1e-2 * abs(c[2])  # the harmonics are not negligible: the check is not trivial
    assert errors[1] < 5e-6
    assert 1.8 < errors[0] / errors[1] < 2.2, errors  # first order in V


def test_the_smeared_limit_of_the_moving_receptance():
    """d -> 0, the support per metre fixed: a_0 -> the continuous moving-frame receptance, a_n -> 0.

    The errors fall at least like d^2 (d^4 measured, 0.6 m: 4e-3, 0.075 m: 1e-6).
    """
    base = Track(Rail(6.38043e6, 60.2), tuple(s for s in CHAIN), spacing=0.6).smeared()
    f, V = np.array([80.0, 600.0]), 40.0
    Gc = np.asarray(symbogie.receptance(base, f, [0.0], speed=V))[:, 0]
    err0, errn = [], []
    for d in (0.3, 0.15, 0.075):
        a = moving_receptance(base.discrete(d), f, V, harmonics=1, rtol=1e-9).amplitude
        err0.append(np.abs(a[:, 1] / Gc - 1).max())
        errn.append(np.abs(a[:, [0, 2]]).max() / np.abs(Gc).max())
    assert err0[-1] < 3e-3 and errn[-1] < 3e-3
    for e in (err0, errn):
        rates = np.log2(np.array(e[:-1]) / np.array(e[1:]))
        assert np.all(rates > 1.8), (e, rates)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"speed": -1.0}, r"^speed: the load moves in \+x'"),
        ({"speed": math.nan}, r"^speed: must be finite"),
        ({"speed": 1e5}, r"^speed: 100000.0 m/s is beyond the valid range"),
        ({"load_position": math.inf}, r"^load_position: must be finite"),
        ({"harmonics": -1}, r"^harmonics: expected 0 <= H <= 16"),
        ({"harmonics": MAX_HARMONICS + 1}, r"^harmonics: expected 0 <= H <= 16 \(the documented maximum\)"),
        ({"harmonics": 2.5}, r"^harmonics: expected a whole number"),
        ({"frequency_hz": [-3.0]}, r"^frequency_hz: frequencies must be finite and >= 0"),
        ({"rtol": 0.5}, r"^rtol: expected a relative tolerance"),
    ],
)
def test_bad_input_is_refused_naming_the_field(kwargs, match):
    args = {"frequency_hz": [100.0], "speed": 30.0} | kwargs
    with pytest.raises(ValueError, match=match):
        moving_receptance(EB, **args)


def test_a_continuous_track_is_refused():
    with pytest.raises(ValueError, match=r"^track.spacing: this periodic analysis needs a track on discrete"):
        moving_receptance(presets.mazilu_gheti_track(), [100.0], 30.0)
    with pytest.raises(ValueError, match=r"^frequency_hz: the receptance of a track on discrete supports"):
        moving_receptance(EB, [0.0, 10.0], 0.0)
