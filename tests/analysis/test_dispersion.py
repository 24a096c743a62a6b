"""Dispersion, critical speeds, the speed sweep and the high-precision path near V_cr (issue 9).

Every check is against something the code under test does not compute: closed forms
(single-layer dispersion, Kenney's critical speed and moving-load deflection, the flat
branch's asymptote), characteristic polynomials written out here or assembled independently
in mpmath (:func:`symbogie.analysis.reference.polynomials`), brute-force searches on fine
grids with a golden-section refinement, finite differences, and 50-60 digit residue sums
(:func:`symbogie.analysis.reference.residue_green`) or the wavenumber integral.

The high-precision path itself (:mod:`symbogie.numeric.precision`) is checked in
tests/numeric/test_precision.py.
"""

from __future__ import annotations

import json
import math

import mpmath as mp
import numpy as np
import pytest
from helpers import EI, K1, K2, M1, M2, VARIANTS, one_layer_track, one_wheel
from hypothesis import given, settings
from hypothesis import strategies as st

import symbogie
from symbogie import Mass, Rail, Spring, Track, presets
from symbogie.analysis import reference as ref
from symbogie.analysis.dispersion import critical_speeds, dispersion, speed_sweep
from symbogie.numeric import precision
from symbogie.numeric import wavenumber as wn
from symbogie.numeric.green import track_roots


def kenney(track):
    r, s = track.rail, track.support[0]
    return math.sqrt((2 * math.sqrt(s.stiffness * r.bending_stiffness) + r.axial_force + s.shear_stiffness) / r.mass)


# ------------------------------------------------------------------ dispersion
@pytest.mark.parametrize(("N", "G"), [(0.0, 0.0), (-2e6, 0.0), (3e6, 0.0), (0.0, 5e6)])
def test_one_layer_dispersion_closed_form(N, G):
    """Om^2 = (EI q^4 + (N + G) q^2 + k) / m: one branch, to round-off."""
    q = np.linspace(0.0, 12.0, 241)
    d = dispersion(one_layer_track(N, G), q)
    exact = np.sqrt((EI * q**4 + (N + G) * q**2 + K1) / M1) / (2 * np.pi)
    assert d.frequency_hz.shape == (q.size, 1)
    np.testing.assert_allclose(d.frequency_hz[:, 0], exact, rtol=1e-13)


def test_two_layer_dispersion_closed_form_and_ascending():
    """Paper track: W = Om^2 solves (EI q^4 + k1 - m1 W)(k1 + k2 - m2 W) - k1^2 = 0 (quadratic)."""
    q = np.logspace(-2, 1.5, 200)
    d = dispersion(presets.mazilu_gheti_track(), q)
    a = M1 * M2
    b = -(M1 * (K1 + K2) + M2 * (EI * q**4 + K1))
    c = (EI * q**4 + K1) * (K1 + K2) - K1**2
    disc = np.sqrt(b**2 - 4 * a * c)
    W = np.stack([(-b - disc) / (2 * a), (-b + disc) / (2 * a)], axis=1)
    np.testing.assert_allclose(d.frequency_hz, np.sqrt(W) / (2 * np.pi), rtol=1e-10)
    assert np.all(np.diff(d.frequency_hz, axis=1) >= 0)


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_branches_are_roots_of_P_at_rest(name):
    """Every branch frequency is a root of P(lambda = i q; w = Om, V = 0) of the independent mpmath
    assembly (reference.polynomials): the Newton correction |P / (dP/dOm)| (derivative by a central
    difference at 30 digits) is below 1e-12 Om (the eigenvalues carry ~1e-15)."""
    track = VARIANTS[name].with_damping_scaled(0.0)
    q = np.array([0.05, 0.7, 2.5, 9.0])
    om = wn.branches(track, q)

    def P_at(qq, w):
        P, _ = ref.polynomials(track, w, 0.0)
        z = mp.mpc(0, qq)
        return mp.fsum(c * z**k for k, c in enumerate(P))

    with mp.workdps(30):
        for i, qq in enumerate(q):
            for n in range(om.shape[1]):
                w = mp.mpf(float(om[i, n]))
                h = w * mp.mpf(10) ** -8
                slope = (P_at(qq, w + h) - P_at(qq, w - h)) / (2 * h)
                assert abs(P_at(qq, w) / slope) <= 1e-12 * w, (name, qq, n)


@pytest.mark.parametrize("name", ["one", "paper", "three"])
def test_branches_are_roots_of_the_generated_kernel_at_rest(name):
    """The same with the SymPy-generated kernel's P and dP/dw (built-in chains), in double precision:
    the Newton correction |P / (dP/dw)| at lambda = i q, w = Om is below 1e-9 Om."""
    from symbogie.numeric.characteristic import coefficient_arrays

    track = VARIANTS[name].with_damping_scaled(0.0)
    q = np.array([0.05, 0.7, 2.5, 9.0])
    om = wn.branches(track, q)
    for n in range(om.shape[1]):
        P, _, dP = coefficient_arrays(track, om[:, n].astype(complex), 0.0)
        powers = (1j * q)[:, None] ** np.arange(P.shape[1] - 1, -1, -1)[None, :]
        step = (P * powers).sum(axis=1) / (dP * powers).sum(axis=1)
        assert np.all(np.abs(step) <= 1e-9 * om[:, n]), (name, n, np.abs(step) / om[:, n])


def test_timoshenko_tends_to_euler_bernoulli():
    """kGA -> inf, rhoI -> 0: the Timoshenko branches approach the Euler-Bernoulli ones, O(1/kGA)."""
    q = np.array([0.3, 1.0, 3.0])
    eb = dispersion(presets.mazilu_gheti_track(), q).frequency_hz
    errs = []
    for kGA in (1e10, 1e11):
        t = Track(Rail(EI, M1, kind="timoshenko", shear_stiffness=kGA, rotary_inertia=0.0),
                  presets.mazilu_gheti_track().support)
        errs.append(np.max(np.abs(dispersion(t, q).frequency_hz / eb - 1)))
    # relative error ~ EI q^2 / kGA: 6.4e6 * 9 / 1e10 ~ 6e-3 at most
    assert errs[0] < 1e-2 and 8 < errs[0] / errs[1] < 12


def test_timoshenko_coupling_signs_against_scalar_frequency_equation():
    """Timoshenko rail on one spring: ((kGA + N) q^2 + k - m W)(EI q^2 + kGA - rhoI W) - kGA^2 q^2 = 0,
    the classical frequency equation (written out here), both roots W = Om^2."""
    kGA, rhoI, N = 2.5e8, 0.24, 1e6
    t = Track(Rail(EI, M1, kind="timoshenko", shear_stiffness=kGA, rotary_inertia=rhoI, axial_force=N), (Spring(K1),))
    q = np.array([0.1, 1.0, 5.0, 20.0])
    W = (2 * np.pi * dispersion(t, q).frequency_hz) ** 2
    A, B, C = (kGA + N) * q**2 + K1, EI * q**2 + kGA, kGA**2 * q**2
    # M1 rhoI W^2 - (A rhoI + B M1) W + A B - C = 0
    a, b, c = M1 * rhoI, -(A * rhoI + B * M1), A * B - C
    disc = np.sqrt(b**2 - 4 * a * c)
    exact = np.stack([(-b - disc) / (2 * a), (-b + disc) / (2 * a)], axis=1)
    np.testing.assert_allclose(W, exact, rtol=1e-9)


def test_dispersion_result_object():
    d = dispersion(presets.mazilu_gheti_track(), [0.5, 1.0])
    data = json.loads(json.dumps(d.to_dict()))
    assert data["units"]["frequency_hz"] == "Hz" and data["units"]["wavenumber"] == "1/m"
    assert data["fields"] == ["rail", presets.mazilu_gheti_track().layer_label(1)] and data["flat"] == [True, False]
    np.testing.assert_allclose(d.phase_speed, 2 * np.pi * d.frequency_hz / d.wavenumber[:, None])
    with pytest.raises(ValueError, match="wavenumber"):
        dispersion(presets.one_layer(), [1.0, float("nan")])
    with pytest.raises(ValueError, match="track"):
        dispersion("rail", [1.0])
    with pytest.raises(ValueError, match="axial_force"):  # beyond buckling, N < -2 sqrt(k EI)
        dispersion(one_layer_track(N=-2.1 * math.sqrt(K1 * EI)), np.linspace(0.1, 10, 50))


# ------------------------------------------------------------------ critical speeds
@pytest.mark.parametrize(("N", "G"), [(0.0, 0.0), (-1.0e6, 0.0), (2.5e6, 0.0), (0.0, 4e6), (-5e5, 1e6)])
def test_one_layer_critical_speed_closed_form(N, G):
    """V_cr = sqrt((2 sqrt(k EI) + N + G)/m) (variants notes sec. 1; N = G = 0: Kenney), to 1e-10."""
    c = critical_speeds(one_layer_track(N, G))
    assert len(c) == 1 and not c.radiates_at_any_speed
    assert abs(c.speed[0] / kenney(one_layer_track(N, G)) - 1) < 1e-10
    q_star = (K1 / EI) ** 0.25  # the tangency point, q*^2 = sqrt(k/EI)
    assert abs(c.wavenumber[0] / q_star - 1) < 1e-7
    if N == 0 and G == 0:
        assert abs(c.speed[0] / (4 * K1 * EI / M1**2) ** 0.25 - 1) < 1e-10


def _golden(f, a, b, tol=1e-12):
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    while abs(b - a) > tol * abs(b):
        if f(c) < f(d):
            b, d = d, c
            c = b - g * (b - a)
        else:
            a, c = c, d
            d = a + g * (b - a)
    return 0.5 * (a + b)


def _brute_force_minima(branch_speed, n_branches, q):
    """Interior minima of each branch's phase speed on a fine grid, refined by golden section."""
    out = []
    for n in range(n_branches):
        c = np.array([branch_speed(qq)[n] for qq in q])
        for i in np.flatnonzero((c[1:-1] < c[:-2]) & (c[1:-1] < c[2:])) + 1:
            qs = _golden(lambda x, n=n: branch_speed(x)[n], q[i - 1], q[i + 1])
            out.append((branch_speed(qs)[n], qs, n))
    return sorted(out)


def _own_branches(K, M):
    """Branches from a test-side K(q), M: numpy's eigvals of M^-1 K (not the code under test)."""
    def speeds(q):
        W = np.sort(np.linalg.eigvals(np.linalg.solve(M, K(q))).real)
        return np.sqrt(W) / q
    return speeds


def _K_paper(q):
    return np.array([[EI * q**4 + K1, -K1], [-K1, K1 + K2]])


def _K_three(q):
    k3 = 80e6
    return np.array([[EI * q**4 + K1, -K1, 0], [-K1, K1 + K2, -K2], [0, -K2, K2 + k3]])


KGA, RHOI = 2.5e8, 0.24


def _K_timoshenko(q):
    # fields w, psi, sleepers; the psi row written as the Hermitian form's real equivalent: the phase
    # i on psi is absorbed by psi -> i psi (a unitary change that leaves the eigenvalues alone)
    return np.array([[(KGA + 1e6) * q**2 + K1, -q * KGA, -K1], [-q * KGA, EI * q**2 + KGA, 0], [-K1, 0, K1 + K2]])


@pytest.mark.parametrize(
    ("name", "K", "M"),
    [
        ("paper", _K_paper, np.diag([M1, M2])),
        ("three", _K_three, np.diag([M1, M2, 400.0])),
        ("timoshenko", _K_timoshenko, np.diag([M1, RHOI, M2])),
    ],
)
def test_critical_speeds_against_brute_force(name, K, M):
    """Two and three layers and a Timoshenko rail: every interior phase-speed minimum of a
    grid search (3000 points) refined by golden section on the test's own eigenvalues."""
    c = critical_speeds(VARIANTS[name])
    brute = _brute_force_minima(_own_branches(K, M), M.shape[0], np.logspace(-2, 2, 3000))
    assert len(c) == len(brute) >= 1
    for (v, q, n), vs, qs, ns in zip(brute, c.speed, c.wavenumber, c.branch):
        assert n == ns
        assert abs(vs / v - 1) < 1e-10  # a minimum value: the golden section's 1e-12 in q gives ~1e-16
        assert abs(qs / q - 1) < 1e-5  # the location of a minimum only to ~sqrt(tol)


def test_two_layer_kinematic_line_touches_the_branch():
    """Paper track: Om_n(q*) = V q* and dOm_n/dq (q*) = V (central difference, not Hellmann-Feynman)."""
    c = critical_speeds(presets.mazilu_gheti_track())
    V, q, n = c.speed[0], c.wavenumber[0], c.branch[0]
    om = 2 * np.pi * dispersion(presets.mazilu_gheti_track(), [q * (1 - 1e-5), q, q * (1 + 1e-5)]).frequency_hz[:, n]
    assert abs(om[1] / (V * q) - 1) < 1e-13
    slope = (om[2] - om[0]) / (2e-5 * q)
    assert abs(slope / V - 1) < 1e-8  # central difference error ~ (1e-5)^2 and round-off 1e-16/1e-5
    assert abs(c.frequency_hz[0] - om[1] / (2 * np.pi)) < 1e-9 * om[1]


def test_flat_branch_flagged_for_the_papers_track():
    """The sleeper layer has no bending stiffness: the lower branch tends to sqrt((k1 + k2)/m2)."""
    t = presets.mazilu_gheti_track()
    c = critical_speeds(t)
    assert c.radiates_at_any_speed and c.flat_branches == (0,)
    assert "any speed" in c.explanation.lower() and repr(t.layer_label(1)) in c.explanation
    assert 0 not in set(c.branch)  # no critical speed of its own
    q = np.array([30.0, 100.0])
    d = dispersion(t, q)
    asym = np.sqrt((K1 + K2) / M2) / (2 * np.pi)
    # correction: the rail's stiffness EI q^4 >> k1 leaves the sleeper on k1 + k2 - k1^2/(EI q^4)
    exact = np.sqrt((K1 + K2 - K1**2 / (EI * q**4 + K1)) / M2) / (2 * np.pi)
    assert d.flat[0] and not d.flat[1]
    np.testing.assert_allclose(d.frequency_hz[:, 0], exact, rtol=1e-6)
    assert abs(d.frequency_hz[-1, 0] / asym - 1) < 1e-6
    assert np.all(np.diff(d.phase_speed[:, 0]) < 0)
    # a beam layer does not flatten, the three-layer track has two flat branches
    assert not critical_speeds(VARIANTS["slab"]).radiates_at_any_speed
    assert critical_speeds(presets.three_layer()).flat_branches == (0, 1)


def test_critical_speeds_is_array_like_and_serialises():
    c = critical_speeds(VARIANTS["slab"])
    assert len(c) == 2 and list(c) == list(c.speed) and np.asarray(c).shape == (2,)
    assert np.all(np.diff(np.asarray(c)) > 0) and c.lowest == c[0]
    data = json.loads(json.dumps(c.to_dict()))
    assert data["units"]["speed"] == "m/s" and len(data["wavenumber"]) == 2


# ------------------------------------------------------------------ speed sweep
def test_speed_sweep_daf_against_kenney():
    """One wheel on one lightly damped layer, below V_cr: w(0) = (P lambda / 2k)/sqrt(1 - alpha^2).
    Damping changes w(0) at second order (the damping term of 1/P is odd in q): the deviation
    must be below 2 zeta^2 / (1 - alpha^2)^2 and fall by 4 when zeta halves."""
    track = presets.one_layer().with_damping_scaled(0.01)
    zeta = track.support[0].damping / (2 * math.sqrt(K1 * M1))
    vcr = kenney(track)
    alpha = np.array([0.3, 0.6, 0.9, 0.95])
    s = speed_sweep(one_wheel(track, speed=0.0), alpha * vcr, resonances=False)
    lam = (K1 / (4 * EI)) ** 0.25
    assert abs(s.static_wheel_deflection[0] / (1e5 * lam / (2 * K1)) - 1) < 1e-12
    dev = np.abs(s.wheel_amplification[:, 0] * np.sqrt(1 - alpha**2) - 1)
    assert np.all(dev < 2 * zeta**2 / (1 - alpha**2) ** 2)
    lighter = one_wheel(presets.one_layer().with_damping_scaled(0.005), speed=0.0)
    s2 = speed_sweep(lighter, alpha * vcr, resonances=False)
    dev2 = np.abs(s2.wheel_amplification[:, 0] * np.sqrt(1 - alpha**2) - 1)
    np.testing.assert_allclose(dev / dev2, 4.0, rtol=0.05)


def test_speed_sweep_peak_grows_to_vcr_falls_beyond_and_lags():
    track = presets.one_layer().with_damping_scaled(0.1)
    vcr = kenney(track)
    V = vcr * np.array([0.0, 0.5, 0.9, 0.98, 1.0, 1.2, 1.5, 2.0])
    s = speed_sweep(one_wheel(track, speed=0.0), V, x=np.linspace(-6, 6, 1201), resonances=False)
    i_max = int(np.argmax(s.peak))
    assert 3 <= i_max <= 5  # the largest deflection within 0.98-1.2 V_cr
    assert np.all(np.diff(s.peak[: i_max + 1]) > 0) and np.all(np.diff(s.peak[i_max:]) < 0)
    assert s.amplification[0] == 1.0 and s.peak_position[0] == 0.0
    assert np.all(s.peak_position[1:] < 0)  # damping: the peak lags behind the load
    more = speed_sweep(one_wheel(presets.one_layer().with_damping_scaled(0.3), speed=0.0), [0.9 * vcr],
                       x=np.linspace(-6, 6, 1201), resonances=False)
    assert more.peak_position[0] < s.peak_position[2]  # more damping, more lag
    # travel reversal mirrors the shape: w(x; -V) = w(-x; V)  (G(s; V) = G(-s; -V))
    x = np.linspace(-5, 5, 201)
    a = speed_sweep(one_wheel(track, speed=0.0), [0.7 * vcr], x=x, resonances=False).deflection[0]
    b = speed_sweep(one_wheel(track, speed=0.0), [-0.7 * vcr], x=-x, resonances=False).deflection[0]
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.max(np.abs(a)))


def test_speed_sweep_with_resonances_and_result():
    model = presets.mazilu_gheti()
    s = speed_sweep(model, [0.0, 60.0], resonances=True)
    assert len(s.resonance_hz) == 2
    direct = symbogie.resonances(model.with_speed(60.0), undamped=True)
    np.testing.assert_allclose(s.resonance_hz[1], direct.frequency_hz, atol=1e-4)
    assert s.wheel_deflection.shape == (2, 3) and s.deflection.shape == (2, 400)
    data = json.loads(json.dumps(s.to_dict()))
    assert data["units"]["amplification"] == "-" and data["critical_speeds"]["speed"][0] > 1000
    with pytest.raises(ValueError, match="speeds"):
        speed_sweep(model, [float("inf")])
    with pytest.raises(ValueError, match="model"):
        speed_sweep(model.track, [1.0])


def test_undamped_at_exactly_vcr_refuses():
    """The undamped static response at V_cr is infinite: an error naming the speed and V_cr."""
    track = presets.one_layer().with_damping_scaled(0.0)
    vcr = critical_speeds(track).speed[0]
    with pytest.raises(ValueError, match="V_cr"):
        speed_sweep(one_wheel(track, speed=0.0), [0.5 * vcr, vcr], resonances=False)
    with pytest.raises(ValueError, match=r"V = .* m/s is the critical speed V_cr"):
        R = track_roots(track, [0.0], vcr)  # raises here once track_roots calls refine_roots itself
        precision.refine_roots(track, [0.0], vcr, R)
    # just off it the undamped response is finite and is computed
    s = speed_sweep(one_wheel(track, speed=0.0), [0.9 * vcr], resonances=False)
    assert np.isfinite(s.peak[0]) and abs(s.wheel_amplification[0, 0] - 1 / math.sqrt(1 - 0.81)) < 1e-9


# ------------------------------------------------------------------ command line
def test_cli_critical(capsys, tmp_path):
    from symbogie.app.cli import main

    assert main(["critical", "mazilu-gheti-one-layer", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert abs(data["speed"][0] / kenney(presets.one_layer()) - 1) < 1e-10
    assert main(["critical", "mazilu-gheti"]) == 0
    out = capsys.readouterr().out
    assert "1377.82" in out and "any speed" in out.lower()
    png = tmp_path / "crit.png"
    assert main(["critical", "mazilu-gheti", "--plot", str(png)]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    capsys.readouterr()
    assert main(["critical", "no-such-model"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("symbogie: error:") and err.count("\n") == 1


def test_cli_sweep_speed(capsys, tmp_path):
    from symbogie.app.cli import main

    png = tmp_path / "sweep.png"
    assert main(["sweep-speed", "mazilu-gheti-one-layer", "--vmax", "1000", "--n", "3", "--csv", "--plot",
                 str(png)]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith("speed_m_per_s,peak_m,peak_position_m,amplification") and len(lines) == 4
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    v, peak, _, daf = (float(c) for c in lines[2].split(",")[:4])
    direct = speed_sweep(_cli_model("mazilu-gheti-one-layer"), [v], resonances=False)
    assert peak == direct.peak[0] and daf == direct.amplification[0]
    assert main(["sweep-speed", "mazilu-gheti", "--vmax", "100", "--n", "2", "--json", "--resonances"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["resonance_hz"]) == 2 and data["units"]["speed"] == "m/s"
    # bad input: one line, exit 2, no file
    bad = tmp_path / "bad.png"
    assert main(["sweep-speed", "mazilu-gheti", "--vmax", "-5", "--plot", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "--vmax" in err and err.count("\n") == 1 and not bad.exists()
    assert main(["sweep-speed", "mazilu-gheti", "--vmax", "10", "--plot", str(tmp_path / "x.txt")]) == 2
    assert "--plot" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == [png]


def _cli_model(name):
    from symbogie.model.io import resolve_model

    return resolve_model(name)


def test_near_tangency_of_the_papers_sleeper_branch():
    """The flat branch has no minimum but a shoulder: the log-slope of its phase speed (from the
    closed-form quadratic, by central differences on a fine grid here) peaks near 733 m/s; a
    lightly damped track's deflection peaks there too (within 5 %), far below V_cr."""
    t = presets.mazilu_gheti_track()
    c = critical_speeds(t)
    (sh,) = c.near_tangencies
    q = np.logspace(0, 0.7, 20001)
    a = M1 * M2
    b = -(M1 * (K1 + K2) + M2 * (EI * q**4 + K1))
    cc = (EI * q**4 + K1) * (K1 + K2) - K1**2
    low = np.sqrt((-b - np.sqrt(b**2 - 4 * a * cc)) / (2 * a)) / q
    slope = np.gradient(np.log(low), np.log(q))
    i = int(np.argmax(slope))
    assert sh["branch"] == 0 and abs(sh["slope"] - slope[i]) < 1e-6
    # a flat maximum: its location only to ~1e-3 on this grid, the speed there to |slope| times that
    assert abs(sh["wavenumber"] / q[i] - 1) < 1e-3 and abs(sh["speed"] / low[i] - 1) < 0.35e-3
    model = one_wheel(t.with_damping_scaled(0.1), speed=0.0)
    V = np.linspace(500.0, 1000.0, 101)
    s = speed_sweep(model, V, resonances=False)
    assert abs(V[np.argmax(s.peak)] / sh["speed"] - 1) < 0.05
    assert sh["speed"] < 0.6 * c.lowest


@pytest.mark.parametrize("ratio", [0.98, 1.02])
def test_bogie_deflection_near_vcr_against_mpmath(ratio):
    """The speed sweep's deflection of the paper's bogie (damping 0.1 x nominal) near V_cr against
    sum_j Q0_j G(x - x_j) from the 50-digit residues: 1e-8 of the static peak."""
    model = presets.mazilu_gheti().with_damping_scaled(0.1)
    vcr = critical_speeds(model.track).lowest
    x = np.array([-4.35, 1.0])
    s = speed_sweep(model, [ratio * vcr], x=x, resonances=False)
    xw, Q = model.vehicle.positions, model.vehicle.loads
    exact = [sum(q * complex(ref.residue_green(model.track, 0.0, ratio * vcr, xi - xj)).real for q, xj in zip(Q, xw))
             for xi in x]
    np.testing.assert_allclose(s.deflection[0], exact, rtol=0, atol=1e-8 * s.static_peak)


@settings(max_examples=25, deadline=None)
@given(
    EI_=st.floats(1e5, 1e9),
    m=st.floats(10.0, 2000.0),
    k=st.floats(1e6, 1e10),
    n_frac=st.floats(-0.95, 3.0),
    g_frac=st.floats(0.0, 2.0),
)
def test_one_layer_critical_speed_over_parameter_scales(EI_, m, k, n_frac, g_frac):
    """Kenney with axial force and Pasternak shear over five decades of every parameter, to 1e-10:
    the search grid follows the track's own scales."""
    base = 2 * math.sqrt(k * EI_)
    t = Track(Rail(EI_, m, axial_force=n_frac * base), (Spring(k, shear_stiffness=g_frac * base),))
    c = critical_speeds(t)
    exact = math.sqrt((base + (n_frac + g_frac) * base) / m)
    assert len(c) == 1 and abs(c.speed[0] / exact - 1) < 1e-10


def _two_layer_speeds(EI_, m1, k1, m2, k2, q):
    """Both branches' phase speeds of a rail-pad-sleeper-ballast track from the quadratic (test-side)."""
    a = m1 * m2
    b = -(m1 * (k1 + k2) + m2 * (EI_ * q**4 + k1))
    c = (EI_ * q**4 + k1) * (k1 + k2) - k1**2
    disc = np.sqrt(b**2 - 4 * a * c)
    # the smaller root by Vieta (no cancellation at large q)
    w_hi = (-b + disc) / (2 * a)
    w_lo = c / (a * w_hi)
    return np.stack([np.sqrt(w_lo), np.sqrt(w_hi)], axis=-1) / np.asarray(q)[..., None]


@settings(max_examples=15, deadline=None)
@given(
    EI_=st.floats(1e5, 1e9),
    m1=st.floats(10.0, 200.0),
    k1=st.floats(1e7, 1e10),
    m2=st.floats(50.0, 2000.0),
    k2=st.floats(1e7, 1e10),
)
def test_two_layer_critical_speeds_over_parameter_scales(EI_, m1, k1, m2, k2):
    """Random two-layer tracks: every interior phase-speed minimum from a 20000-point grid of the
    closed-form branches, refined by golden section, is found, to 1e-10."""
    t = Track(Rail(EI_, m1), (Spring(k1), Mass(m2), Spring(k2)))
    c = critical_speeds(t)
    qs = (k1 / EI_) ** 0.25
    q = np.logspace(math.log10(qs) - 4, math.log10(qs) + 4, 20001)
    brute = []
    cs = _two_layer_speeds(EI_, m1, k1, m2, k2, q)
    for n in range(2):
        for i in np.flatnonzero((cs[1:-1, n] < cs[:-2, n]) & (cs[1:-1, n] < cs[2:, n])) + 1:
            x = _golden(lambda z, n=n: float(_two_layer_speeds(EI_, m1, k1, m2, k2, np.array([z]))[0, n]),
                        q[i - 1], q[i + 1])
            brute.append((float(_two_layer_speeds(EI_, m1, k1, m2, k2, np.array([x]))[0, n]), n))
    brute.sort()
    assert [n for _, n in brute] == list(c.branch)
    for (v, _), vs in zip(brute, c.speed):
        assert abs(vs / v - 1) < 1e-10
