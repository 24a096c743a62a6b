"""Every way the fast root path can be untrustworthy is detected and sent to the robust path.

The fast path (:mod:`symbogie.numeric.roots`) continues roots along a sorted frequency
grid and accepts a row only with a certificate (disjoint Newton inclusion
disks: every root found once, to working accuracy). These tests provoke each
failure mode, check that the rows concerned are flagged ``Roots.fallback``,
and check the resulting ``G`` against the independent 50-digit residues of
:func:`symbogie.analysis.reference.residue_green` at ``1e-10 |G(0)|`` (issue 2), or,
near a critical speed, at the accuracy the conditioning of the roots allows.
"""

import numpy as np
import pytest

from symbogie import presets
from symbogie.analysis import reference as ref
from symbogie.numeric import roots as rt
from symbogie.numeric.green import green, track_roots

TOL = 1e-10
PAPER = presets.mazilu_gheti_track()


def _check_against_mpmath(track, f, V, rows, xs=(-3.0, 0.0, 2.5), tol=TOL):
    """G from ``track_roots`` on the whole grid ``f`` [Hz] vs mpmath at the given rows."""
    R = track_roots(track, 2 * np.pi * np.asarray(f), V)
    g = green(R, list(xs))
    for i in rows:
        g0 = abs(g[i, list(xs).index(0.0)])
        for j, x in enumerate(xs):
            exact = complex(ref.residue_green(track, 2 * np.pi * f[i], V, x))
            assert abs(g[i, j] - exact) <= tol * g0, (f[i], V, x)
    return R


def test_fast_path_is_used_on_an_ordinary_grid():
    """Control: the preset's grid is certified almost everywhere (else the other tests prove nothing)."""
    f = np.linspace(10, 2000, 2000)
    R = _check_against_mpmath(PAPER, f, 60.0, rows=[0, 777, 1999])
    assert R.fallback.mean() < 0.02


def test_one_frequency_goes_to_the_robust_path():
    R = _check_against_mpmath(PAPER, np.array([123.4]), 60.0, rows=[0])
    assert R.fallback.all()


def test_short_grid_goes_to_the_robust_path():
    f = np.linspace(10, 500, rt.MIN_FAST - 1)
    R = _check_against_mpmath(PAPER, f, 80.0, rows=[0, 20])
    assert R.fallback.all()


def test_unsorted_frequencies_are_sorted_internally():
    """A shuffled grid is continued in sorted order; each row keeps its own frequency."""
    f = np.linspace(5, 3000, 400)
    perm = np.random.default_rng(1).permutation(f.size)
    fs = f[perm]
    R = _check_against_mpmath(PAPER, fs, 120.0, rows=[0, 1, 2, 399])
    assert R.fallback.mean() < 0.1
    assert np.array_equal(R.omega, 2 * np.pi * fs)


def test_sparse_grid_rows_that_cannot_be_certified_fall_back():
    """Three-layer track, 60 frequencies over 3 kHz: seeds 50 Hz apart are poor for some rows."""
    track = presets.three_layer()
    f = np.linspace(0, 3000, 60)
    R = track_roots(track, 2 * np.pi * f, 100.0)
    bad = np.flatnonzero(R.fallback)
    assert bad.size > 0
    _check_against_mpmath(track, f, 100.0, rows=list(bad[:3]) + [int(np.flatnonzero(~R.fallback)[0])])


def test_tiny_leading_coefficients_as_speed_goes_to_zero():
    """V = 1e-3 m/s: far roots ~1e5 times the near ones; the V -> 0 split of the robust path is used."""
    f = np.linspace(0, 3000, 200)
    R = _check_against_mpmath(PAPER, f, 1e-3, rows=[0, 50, 199])
    assert R.fallback.all()


def _check_complex(w, V=60.0):
    R = track_roots(PAPER, w, V)
    g = green(R, [0.0, 1.5, -2.0])
    for i in (0, len(w) // 2, len(w) - 1):
        for j, x in enumerate((0.0, 1.5, -2.0)):
            exact = complex(ref.residue_green(PAPER, w[i], V, x))
            assert abs(g[i, j] - exact) <= TOL * abs(g[i, 0])
    return R


def test_complex_frequencies_are_tracked_up_from_the_real_axis():
    """Damped track, complex omega: no root crosses the axis on the way up, so mpmath's sides
    (by the sign of Re lambda) are an independent check of the tracked ones."""
    w = 2 * np.pi * np.linspace(50, 150, 100) + 3.0j
    R = _check_complex(w)
    assert R.fallback.mean() < 0.1


def test_complex_frequencies_fall_back_when_roots_could_trade_places(monkeypatch):
    """If a tracked root cannot be shown to stay nearest its predecessor, eigenvalues + matching."""
    import symbogie.numeric.green as gm

    monkeypatch.setattr(gm, "_nearest_other", lambda z: np.zeros(z.shape))
    R = _check_complex(2 * np.pi * np.linspace(50, 150, 20) + 3.0j)
    assert R.fallback.all()


def test_one_complex_frequency():
    R = _check_complex(np.array([2 * np.pi * 70.0 + 20.0j]))
    assert R.lam.shape == (1, 6)


def _garbage_seeds(kind):
    def seeds(P, dPw, omega, anchor_index, anchor_lam):
        n, d = P.shape[0], P.shape[1] - 1
        if kind == "equal":  # every seed the same: Newton and Aberth cannot separate them
            return np.full((n, d), 1.0 + 1.0j)
        if kind == "collapsed":  # two seeds on the same root of the anchor
            z = anchor_lam[np.zeros(n, int)].copy()
            z[:, 1] = z[:, 0] * (1 + 1e-9)
            return z
        rng = np.random.default_rng(0)  # "random": far from every root
        return 1e3 * (rng.normal(size=(n, d)) + 1j * rng.normal(size=(n, d)))

    return seeds


@pytest.mark.parametrize("kind", ["equal", "collapsed", "random"])
def test_bad_seeds_are_caught(monkeypatch, kind):
    """Seeds that converge nowhere, or two onto one root, fail the certificate; G stays right."""
    monkeypatch.setattr(rt, "_seeds", _garbage_seeds(kind))
    f = np.linspace(20, 1500, 300)
    R = track_roots(PAPER, 2 * np.pi * f, 60.0)
    # the anchors keep their eigenvalue roots; every other row must have been caught
    assert R.fallback.mean() > (0.9 if kind == "equal" else 0.0)
    _check_against_mpmath(PAPER, f, 60.0, rows=[0, 1, 150, 299])
    # every row is either certified or recomputed: the roots are the polynomial's, each once
    assert np.all(np.isfinite(R.lam))


def test_newton_not_converged_is_caught(monkeypatch):
    """One Newton step and no Aberth rescue from seeds 1e-3 off: not certified, recomputed."""
    monkeypatch.setattr(rt, "NEWTON_STEPS", 1)
    monkeypatch.setattr(rt, "EXTRA_ITERATIONS", 0)
    original = rt._seeds

    def off(P, dPw, omega, anchor_index, anchor_lam):
        return original(P, dPw, omega, anchor_index, anchor_lam) * (1 + 1e-3)

    monkeypatch.setattr(rt, "_seeds", off)
    f = np.linspace(20, 1500, 300)
    R = track_roots(PAPER, 2 * np.pi * f, 60.0)
    assert R.fallback.mean() > 0.5
    _check_against_mpmath(PAPER, f, 60.0, rows=[1, 150, 298])


def test_swapped_seeds_are_harmless(monkeypatch):
    """Seeds permuted within a row converge to the same set of roots: certified, and G is right."""
    original = rt._seeds

    def swapped(P, dPw, omega, anchor_index, anchor_lam):
        return original(P, dPw, omega, anchor_index, anchor_lam)[:, ::-1]

    monkeypatch.setattr(rt, "_seeds", swapped)
    f = np.linspace(20, 1500, 300)
    R = _check_against_mpmath(PAPER, f, 60.0, rows=[1, 150, 298])
    assert R.fallback.mean() < 0.05


def test_near_critical_speed_clusters_are_flagged():
    """Undamped pad-only track just below its critical speed: at w = 0 two root pairs nearly
    coincide (relative separation ~2e-4 < CLUSTER_SEP). Those rows take the robust path. The
    residue form then loses digits like eps / sep^2 in *any* double-precision root method;
    the bound checked is that one, against mpmath."""
    track = presets.one_layer().with_damping_scaled(0.0)
    EI, m, k = track.rail.bending_stiffness, track.rail.mass, track.support[0].stiffness
    v_cr = (4 * k * EI / m**2) ** 0.25
    V = v_cr * (1 - 1e-8)
    f = np.linspace(0, 0.5, 60)
    R = track_roots(track, 2 * np.pi * f, V)
    lam = R.lam[0]
    sep = min(abs(a - b) for i, a in enumerate(lam) for b in lam[i + 1 :]) / np.max(np.abs(lam))
    assert sep < rt.CLUSTER_SEP
    assert R.fallback[0]
    g = green(R, [0.0, 1.0])
    for j, x in enumerate((0.0, 1.0)):
        exact = complex(ref.residue_green(track, 0.0, V, x))
        assert abs(g[0, j] - exact) <= 100 * np.finfo(float).eps / sep**2 * abs(g[0, 0])


def test_certificate_accepts_true_roots_and_rejects_a_duplicate():
    """Direct check of the inclusion test on polynomials with chosen roots (numpy.poly)."""
    roots = np.array([-3.0 + 1j, 0.5 - 2j, 2.0 + 0.1j, -0.2 - 0.3j, 7.0j, -1.0])
    P = np.poly(roots)[None, :].astype(complex)
    assert rt.certified(P, roots[None, :])[0]
    _, ok = rt.newton_certified(P, roots[None, :] * (1 + 1e-14))
    assert ok[0]
    # a last step of 1e-9 does not prove 1e-12 (the bound is (d + 1) |step|), even if it got there
    _, ok = rt.newton_certified(P, roots[None, :] * (1 + 1e-9))
    assert not ok[0]
    dup = roots.copy()
    dup[1] = dup[0] * (1 + 1e-12)  # root 0 found twice, root 1 missing
    assert not rt.certified(P, dup[None, :])[0]
    assert not rt.newton_certified(P, dup[None, :])[1][0]
    off = roots * (1 + 1e-6)  # all there but not accurate
    assert not rt.certified(P, off[None, :])[0]
