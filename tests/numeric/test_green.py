"""The fast residue-form Green's function against mpmath (roots at 50 digits; the wavenumber integral).

Tolerance: 1e-10 x |G(0)| at the same frequency and speed (issue #2). The
kernel works in double precision with Newton-polished roots; its observed
error is ~1e-15 |G(0)|, so 1e-10 leaves room for ill-conditioned corners
without hiding a wrong root, side or residue (those give O(1) errors).
"""

import mpmath as mp
import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import settings as hsettings
from hypothesis import strategies as st

from symbogie import presets, receptance
from symbogie.analysis import reference as ref
from symbogie.numeric.green import green, track_roots

TOL = 1e-10
TRACKS = {"one": presets.one_layer(), "paper": presets.mazilu_gheti_track(), "three": presets.three_layer()}

frequencies = st.floats(0.0, 3000.0)
speeds = st.one_of(st.just(0.0), st.floats(1e-3, 400.0))  # V -> 0 below 1e-3: see the continuity test
positions = st.floats(-10.0, 10.0)
damping = st.sampled_from([1.0, 0.05, 2.0])
track_names = st.sampled_from(sorted(TRACKS))


def _fast(track, f, V, x):
    g = receptance(track, [f], [x, 0.0], speed=V)[0]
    return g[0], abs(g[1])


@hsettings(max_examples=60)
@given(name=track_names, scale=damping, f=frequencies, V=speeds, x=positions)
@example(name="paper", scale=1.0, f=0.0, V=60.0, x=0.0)
@example(name="paper", scale=1.0, f=100.0, V=0.0, x=0.0)
@example(name="paper", scale=1.0, f=0.0, V=0.0, x=-3.0)
@example(name="paper", scale=1.0, f=3000.0, V=400.0, x=-10.0)
@example(name="three", scale=0.05, f=3000.0, V=400.0, x=10.0)
@example(name="one", scale=1.0, f=1e-9, V=1e-9, x=1e-9)
@example(name="paper", scale=1.0, f=50.0, V=1e-3, x=0.5)
def test_fast_kernel_matches_mpmath_residues(name, scale, f, V, x):
    track = TRACKS[name].with_damping_scaled(scale)
    g, g0 = _fast(track, f, V, x)
    exact = complex(ref.residue_green(track, 2 * np.pi * f, V, x))
    assert abs(g - exact) <= TOL * g0


@pytest.mark.slow
@hsettings(max_examples=4)  # each example is an mpmath quadrature of ~15 s; the pinned ones cover the edges
@given(name=track_names, f=frequencies, V=speeds, x=positions)
@example(name="paper", f=1000.0, V=300.0, x=3.0)
@example(name="paper", f=3000.0, V=0.0, x=10.0)
@example(name="three", f=1500.0, V=200.0, x=-7.0)
def test_fast_kernel_matches_wavenumber_integral(name, f, V, x):
    track = TRACKS[name]
    g, g0 = _fast(track, f, V, x)
    value, err = ref.integral_green(track, 2 * np.pi * f, V, x, error=True)
    assert err <= 0.1 * TOL * g0  # the quadrature's own estimate lies inside the tolerance
    assert abs(g - complex(value)) <= TOL * g0


def test_reference_roots_are_stable_under_doubled_precision():
    track = TRACKS["paper"]
    with mp.workdps(30):
        a = ref.reference_roots(track, 2 * np.pi * 200, 80.0, dps=30)
    with mp.workdps(60):
        b = ref.reference_roots(track, 2 * np.pi * 200, 80.0, dps=60)
    for r in a.lam:
        assert min(abs(r - q) for q in b.lam) <= max(a.error, mp.mpf(10) ** -25) * (1 + abs(r))


@pytest.mark.parametrize("name", sorted(TRACKS))
def test_travel_reversal_symmetry(name):
    """G(s; V) = G(-s; -V)."""
    f = np.array([0.0, 30.0, 400.0, 2500.0])
    xs = np.linspace(-8, 8, 17)
    a = receptance(TRACKS[name], f, xs, speed=120.0)
    b = receptance(TRACKS[name], f, -xs, speed=-120.0)
    assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(a))


def test_not_symmetric_when_moving():
    g = receptance(TRACKS["paper"], [200.0], [-1.0, 1.0], speed=120.0)[0]
    assert abs(g[0] - g[1]) > 1e-3 * abs(g[0])


@pytest.mark.parametrize("name", sorted(TRACKS))
def test_continuity_at_the_load(name):
    f = np.array([0.0, 60.0, 900.0])
    g = receptance(TRACKS[name], f, [-1e-9, 0.0, 1e-9], speed=150.0)
    assert np.max(np.abs(g[:, 0] - g[:, 2]) / np.abs(g[:, 1])) <= 1e-8


@pytest.mark.parametrize("name", sorted(TRACKS))
def test_continuity_as_speed_goes_to_zero(name):
    f = np.array([0.0, 60.0, 900.0])
    xs = np.array([-2.0, 0.0, 1.5])
    g0 = receptance(TRACKS[name], f, xs, speed=0.0)
    for V in (1e-3, 1e-6, 1e-9, 1e-30, 1e-300):
        g = receptance(TRACKS[name], f, xs, speed=V)
        # dG/dV is O(|G| / v_cr) with v_cr ~ 600 m/s; 10 V / v_cr bounds the change
        assert np.max(np.abs(g - g0) / np.abs(g0[:, 1:2])) <= max(10 * V / 100.0, 1e-12)


def test_damped_track_has_no_root_on_the_axis():
    R = track_roots(TRACKS["paper"], 2 * np.pi * np.linspace(0, 3000, 301), 200.0)
    assert not R.on_axis.any()
    assert np.array_equal(R.left, R.lam.real < 0)


@hsettings(max_examples=25)
@given(f=st.floats(1.0, 3000.0), V=st.floats(1.0, 400.0), x=positions)
@example(f=70.0, V=60.0, x=0.0)
def test_undamped_limiting_absorption_matches_mpmath(f, V, x):
    """Undamped, V > 0: the sleeper layer has roots on the axis; fast (d lambda/d eps) and mpmath
    (roots recomputed at w(1 - i eps)) decide their sides independently."""
    track = TRACKS["paper"].with_damping_scaled(0.0)
    R = track_roots(track, [2 * np.pi * f], V)
    assert R.on_axis.any()
    g, g0 = _fast(track, f, V, x)
    exact = complex(ref.residue_green(track, 2 * np.pi * f, V, x))
    assert abs(g - exact) <= TOL * g0


def test_undamped_is_the_limit_of_vanishing_damping():
    """Limiting absorption agrees with real pad/ballast damping taken to zero."""
    base = TRACKS["paper"]
    f = np.array([20.0, 70.0, 500.0])
    xs = np.array([-4.35, -2.1, 0.0, 2.0])
    g_undamped = receptance(base.with_damping_scaled(0.0), f, xs, speed=60.0)
    g_tiny = receptance(base.with_damping_scaled(1e-7), f, xs, speed=60.0)
    assert np.max(np.abs(g_undamped - g_tiny) / np.abs(g_undamped[:, 2:3])) <= 1e-5


def test_complex_frequency_continues_sides_from_real_axis():
    """Above the real axis an on-axis root of the undamped track may cross; its side is carried along."""
    track = TRACKS["paper"].with_damping_scaled(0.0)
    w = 2 * np.pi * 70.0
    real = track_roots(track, [w], 60.0)
    up = track_roots(track, [w + 2j], 60.0)
    naive = track_roots(track, [w + 2j], 60.0, continue_from_real=False)
    # the continued roots stay close to the real-axis ones and keep their sides
    for lam, left in zip(real.lam[0], real.left[0]):
        j = np.argmin(np.abs(up.lam[0] - lam))
        assert up.left[0, j] == left
    assert not np.array_equal(np.sort_complex(up.lam[0][up.left[0]]), np.sort_complex(naive.lam[0][naive.left[0]]))
    # and G is analytic in omega: a small step gives a difference quotient close to the derivative
    g = [green(track_roots(track, [w + 2j + h], 60.0), [0.0])[0, 0] for h in (0, 1e-3, 1e-3j)]
    assert abs((g[1] - g[0]) / 1e-3 - (g[2] - g[0]) / 1e-3j) <= 1e-4 * abs((g[1] - g[0]) / 1e-3)


def test_compare_reports_both_references():
    out = ref.compare(presets.mazilu_gheti(), 120.0, -2.1)
    assert out["rel_residue"] <= TOL and out["rel_integral"] <= TOL
    assert out["integral_error"] <= 0.1 * TOL * out["g0"]
    undamped = ref.compare(TRACKS["paper"].with_damping_scaled(0.0), 70.0, 1.0, speed=60.0)
    assert undamped["integral"] is None and undamped["rel_residue"] <= TOL
    with pytest.raises(ValueError, match="^frequency_hz:"):
        ref.compare(presets.mazilu_gheti(), -1.0, 0.0)
