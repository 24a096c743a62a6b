"""The high-precision path near and beyond a critical speed (symbogie.numeric.precision, issue 9).

Double precision loses digits in the residue sum where roots cluster (a lightly damped track near
V_cr); :func:`symbogie.numeric.precision.refine_roots` estimates the loss and recomputes those rows
in mpmath. Checked against 50-60 digit residue sums (:func:`symbogie.analysis.reference.residue_green`),
the wavenumber integral, and the characteristic polynomials assembled independently in mpmath
(:func:`symbogie.analysis.reference.polynomials`).
"""

from __future__ import annotations

import warnings

import mpmath as mp
import numpy as np
import pytest
from helpers import VARIANTS

import symbogie
from symbogie import presets
from symbogie.analysis import reference as ref
from symbogie.analysis.dispersion import critical_speeds
from symbogie.numeric import precision
from symbogie.numeric.green import green, track_roots


def _double_roots(track, omega, V):
    """track_roots without the automatic high-precision step (whether or not green.py calls it)."""
    with symbogie.options(auto_precision=False):
        return track_roots(track, omega, V)


def _errors(track, V, f=0.0, s=(0.0, 2.0, -2.0), dps=60):
    omega = 2 * np.pi * f
    R = _double_roots(track, [omega], V)
    R2, info = precision.refine_roots(track, [omega], V, R, info=True)
    exact = np.array([complex(ref.residue_green(track, omega, V, x, dps=dps)) for x in s])
    g0 = abs(exact[0])
    return (np.max(np.abs(green(R, s)[0] - exact)) / g0, np.max(np.abs(green(R2, s)[0] - exact)) / g0, info)


@pytest.mark.parametrize(
    ("name", "scale", "ratio"),
    [("one", 1e-10, 1.0), ("one", 1e-10, 1 + 1e-6), ("paper", 1e-8, 1.0), ("paper", 1e-10, 1 + 1e-6),
     ("slab", 1e-8, 1.0), ("timoshenko", 1e-10, 1.0)],
)
def test_precision_path_recovers_digits_near_vcr(name, scale, ratio):
    """Very lightly damped tracks (plain, slab, Timoshenko) at and within 1e-6 of V_cr: double precision
    misses 1e-8 |G(0)| (clustered roots), the mpmath path agrees with the 60-digit residue sum to 1e-8 |G(0)|, and
    the estimate was an upper bound of the double-precision error."""
    tracks = {"one": presets.one_layer(), "paper": presets.mazilu_gheti_track(), "slab": presets.slab_track(),
              "timoshenko": presets.timoshenko_track()}
    track = tracks[name].with_damping_scaled(scale)
    vcr = critical_speeds(track).speed[0]
    double, refined, info = _errors(track, ratio * vcr)
    assert double > 1e-8  # shown: double precision alone is not enough here
    assert refined < 1e-8
    assert info["rows"].tolist() == [0] and info["dps"][0] >= 30
    assert info["estimate"][0] / info["g0"][0] > double


@pytest.mark.parametrize("ratio", [0.9, 0.98, 0.995, 1.005, 1.02, 1.5, 2.0])
def test_damped_paper_track_near_vcr_against_mpmath(ratio):
    """Damped (0.1 x nominal) paper track, static and 50 Hz, 0.9-2 V_cr: receptance to 1e-8 |G(0)|
    of the 50-digit residues (the refinement path keeps or improves it)."""
    track = presets.mazilu_gheti_track().with_damping_scaled(0.1)
    vcr = critical_speeds(track).speed[0]
    for f in (0.0, 50.0):
        double, refined, _ = _errors(track, ratio * vcr, f=f, dps=50)
        assert refined < 1e-8 and double < 1e-8


@pytest.mark.slow
def test_near_vcr_against_the_wavenumber_integral():
    """The same at 0.98 and 1.02 V_cr against the independent wavenumber integral (mpmath quadrature)."""
    track = presets.mazilu_gheti_track()
    vcr = critical_speeds(track).speed[0]
    for ratio, offsets in ((0.98, (0.0,)), (1.02, (0.0, 1.5))):
        V = ratio * vcr
        R = precision.refine_roots(track, [0.0], V, track_roots(track, [0.0], V))
        g = green(R, offsets)[0]
        exact = np.array([complex(ref.integral_green(track, 0.0, V, x)) for x in offsets])
        assert np.max(np.abs(g - exact)) < 1e-8 * abs(exact[0])


def test_cancellation_estimate_is_cheap_and_quiet_on_ordinary_grids():
    """On the paper's preset grid nothing is refined (the fast path stays the path)."""
    track = presets.mazilu_gheti_track()
    omega = 2 * np.pi * np.linspace(10, 2000, 2000)
    R = _double_roots(track, omega, 60.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        R2, info = precision.refine_roots(track, omega, 60.0, R, info=True)
    assert info["rows"].size == 0 and R2 is R
    err, summation, g0 = precision.cancellation_error(track, omega, 60.0, R)
    assert np.all(err < 1e-11 * g0) and np.all(summation <= err)


def test_mpmath_polynomials_match_the_reference_assembly():
    """precision.polynomials_mp (wavenumber.moving_operator + Laplace) = reference.polynomials, every variant."""
    for name, track in VARIANTS.items():
        with mp.workdps(40):
            P, N = precision.polynomials_mp(track, 123.0 + 4.0j, 37.0)
            Pr, Nr = ref.polynomials(track, 123.0 + 4.0j, 37.0)
            Pr, Nr = ref._trim(Pr), ref._trim(Nr)
            assert len(P) == len(Pr) and len(N) == len(Nr), name
            scale = max(abs(c) for c in Pr)
            # both ratios N/P are the rail's entry of L^-1: compare after the same normalisation
            ratio = Pr[-1] / P[-1]
            assert max(abs(a * ratio - b) for a, b in zip(P, Pr)) < mp.mpf(10) ** -30 * scale, name
            assert max(abs(a * ratio - b) for a, b in zip(N, Nr)) < mp.mpf(10) ** -30 * max(abs(c) for c in Nr), name


def test_kernel_evaluated_in_mpmath_matches_the_assembly():
    """The fallback for tracks of the user's own equations: the generated kernel run with mpmath numbers
    gives the same P and N as the independent assembly (built-in chains and variants)."""
    for name in ("one", "paper", "three", "slab"):
        track = VARIANTS[name]
        with mp.workdps(40):
            P, N = precision.polynomials_mp(track, 77.0 + 2.0j, 45.0)
            Pk, Nk = precision._polynomials_kernel(track, 77.0 + 2.0j, 45.0)
            assert len(P) == len(Pk) and len(N) == len(Nk), name
            ratio = Pk[-1] / P[-1]
            assert max(abs(a * ratio - b) for a, b in zip(P, Pk)) < mp.mpf(10) ** -32 * max(abs(c) for c in Pk)
            assert max(abs(a * ratio - b) for a, b in zip(N, Nk)) < mp.mpf(10) ** -32 * max(abs(c) for c in Nk)


def _hooked() -> bool:
    import inspect

    from symbogie.numeric import green as green_module

    return "refine_roots" in inspect.getsource(green_module.track_roots)


@pytest.mark.skipif(not _hooked(), reason="track_roots does not call precision.refine_roots yet (hook not wired)")
def test_public_receptance_takes_the_precision_path_near_vcr():
    """With the hook in track_roots, symbogie.receptance itself is right at V_cr of a very lightly damped
    track (double precision alone misses by ~1e-6 |G(0)|, test_precision_path_recovers_digits_near_vcr)."""
    track = presets.one_layer().with_damping_scaled(1e-10)
    V = critical_speeds(track).lowest
    x = [0.0, 2.0, -2.0]
    g = symbogie.receptance(track, [0.0], x, speed=V)[0]
    exact = np.array([complex(ref.residue_green(track, 0.0, V, s, dps=60)) for s in x])
    assert np.max(np.abs(g - exact)) < 1e-8 * abs(exact[0])
    before = precision.stats()["refined"]
    symbogie.receptance(track, [0.0], x, speed=V)
    assert precision.stats()["refined"] == before + 1
