"""The fast path keeps issue 2's accuracy over its whole test box (no timing here: see benchmarks/).

``tests/numeric/test_green.py`` evaluates one frequency per call, which takes the
robust path. Here whole grids go through the certified fast path
(:mod:`symbogie.numeric.roots`), and rows of each grid are checked against the
independent 50-digit residues of :func:`symbogie.analysis.reference.residue_green`:
``|G - G_ref| <= 1e-10 |G(0)|`` for damped tracks, 0-3000 Hz, 0-400 m/s,
``|x| <= 10 m``. The bogie FRF built on it is checked against a solve of the
coupled system with mpmath Green's functions.
"""

import mpmath as mp
import numpy as np
from helpers import frf_mpmath
from hypothesis import example, given
from hypothesis import settings as hsettings
from hypothesis import strategies as st

from symbogie import frf, presets, receptance
from symbogie.analysis import reference as ref
from symbogie.analysis.frf import _solve
from symbogie.numeric.green import track_roots

TOL = 1e-10
TRACKS = {"one": presets.one_layer(), "paper": presets.mazilu_gheti_track(), "three": presets.three_layer()}


@hsettings(max_examples=40)
@given(
    name=st.sampled_from(sorted(TRACKS)),
    scale=st.sampled_from([1.0, 0.05, 2.0]),
    V=st.one_of(st.just(0.0), st.floats(1e-3, 400.0)),
    f0=st.floats(0.0, 2900.0),
    span=st.floats(1.0, 3000.0),
    n=st.integers(48, 600),
    x=st.floats(-10.0, 10.0),
    pick=st.floats(0.0, 1.0),
)
@example(name="paper", scale=1.0, V=60.0, f0=10.0, span=1990.0, n=600, x=-4.35, pick=0.5)
@example(name="three", scale=0.05, V=400.0, f0=0.0, span=3000.0, n=100, x=10.0, pick=0.99)
@example(name="one", scale=1.0, V=0.0, f0=0.0, span=3000.0, n=64, x=-10.0, pick=0.3)
def test_fast_grid_matches_mpmath(name, scale, V, f0, span, n, x, pick):
    track = TRACKS[name].with_damping_scaled(scale)
    f = np.linspace(f0, min(f0 + span, 3000.0), n)
    g = receptance(track, f, [x, 0.0], speed=V)
    for i in sorted({0, int(pick * (n - 1)), n - 1}):
        exact = complex(ref.residue_green(track, 2 * np.pi * f[i], V, x))
        assert abs(g[i, 0] - exact) <= TOL * abs(g[i, 1])


def test_preset_grid_is_certified_not_recomputed():
    """The benchmark's grid: the fast path must serve it (a regression here costs the speed-up)."""
    track = TRACKS["paper"]
    R = track_roots(track, 2 * np.pi * np.linspace(10, 2000, 10_000), 60.0)
    assert R.fallback.mean() < 0.02


def test_undamped_grid_with_limiting_absorption_matches_mpmath():
    track = TRACKS["paper"].with_damping_scaled(0.0)
    f = np.linspace(1.0, 3000.0, 500)
    g = receptance(track, f, [-2.1, 0.0, 3.0], speed=60.0)
    for i in (0, 17, 250, 499):
        for j, x in enumerate((-2.1, 0.0, 3.0)):
            exact = complex(ref.residue_green(track, 2 * np.pi * f[i], 60.0, x))
            assert abs(g[i, j] - exact) <= TOL * abs(g[i, 1])


def test_bogie_frf_on_the_fast_path_matches_mpmath():
    """Including the resonance region, where A is worst conditioned: relative 1e-8 of max |dQ|."""
    model = presets.mazilu_gheti()
    f = np.linspace(10, 2000, 2000)
    res = frf(model, f)
    for i in (0, int(np.argmax(np.abs(res.contact_force[:, 0]))), 1999):
        exact = frf_mpmath(model, f[i])[0]
        assert np.max(np.abs(res.contact_force[i] - exact)) <= 1e-8 * np.max(np.abs(exact))


def test_batched_small_solve_matches_mpmath():
    """The pivoting elimination used for <= 4 wheels, on matrices that need row swaps."""
    rng = np.random.default_rng(3)
    for m in (1, 2, 3, 4):
        A = rng.normal(size=(20, m, m)) + 1j * rng.normal(size=(20, m, m))
        A[:, 0, 0] = 1e-12  # the first pivot must come from another row
        b = rng.normal(size=(20, m)) + 1j * rng.normal(size=(20, m))
        x = _solve(A, b)
        for k in (0, 7, 19):
            exact = mp.lu_solve(mp.matrix(A[k].tolist()), mp.matrix(b[k].tolist()))
            exact = np.array([complex(v) for v in exact])
            assert np.max(np.abs(x[k] - exact)) <= 1e-12 * np.max(np.abs(exact)) * np.linalg.cond(A[k])
