"""Resonances (poles of det A) against independent evidence.

* finely sampled undamped FRFs (np.linalg.solve on the real axis, no pole finding);
* mpmath: the one-wheel characteristic equation solved by mp.findroot on mpmath receptances;
* the argument principle (winding number of det A) for the pole count;
* the notes' independent values (68.5 / 70.1 / 71.6 Hz for the printed set).
"""

import warnings

import mpmath as mp
import numpy as np
import pytest
from helpers import one_wheel, train

from symbogie import Model, Vehicle, presets
from symbogie.analysis.counting import pole_count
from symbogie.analysis.damping import damping_study
from symbogie.analysis.frf import frf
from symbogie.analysis.peaks import frf_peaks
from symbogie.analysis.pole_search import coupled_poles
from symbogie.analysis.reference import residue_green
from symbogie.analysis.resonance import resonances


@pytest.fixture(scope="module")
def preset():
    return presets.mazilu_gheti()


@pytest.fixture(scope="module")
def undamped_res(preset):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a count mismatch would warn
        return resonances(preset, undamped=True)


def _bogies(gap, V=60.0):
    return Model(presets.mazilu_gheti_track(), Vehicle(V, 1000.0, (2.10, 2.25, gap, 2.10, 2.25), 1e5, 1.5e9))


def test_printed_set_has_three_undamped_resonances(undamped_res):
    r = undamped_res
    assert r.frequency_hz.shape == (3,)
    assert np.all(np.diff(r.frequency_hz) > 0)
    # the notes' independent computation: ~68.5, 70.1, 71.6 Hz (rounded to 0.1 Hz there)
    assert np.allclose(r.frequency_hz, [68.5, 70.1, 71.6], atol=0.06)
    # undamped, V > 0: only the sleeper layer's radiation damps the poles, and it is tiny here
    assert np.all(r.poles_hz.imag > 0)
    assert np.all(r.damping_ratio < 1e-7)
    assert r.count == 3
    assert r.suppressed == []


def test_resonances_match_finely_sampled_undamped_frf(preset, undamped_res):
    """Peaks of |z_i / r0| on a 5e-3 Hz grid over 5..200 Hz, then on a 1e-6 Hz grid around each.

    The poles' Im p is below 1e-6 Hz, so the peak of |H| sits at Re p to
    O(Im^2 / Re) and the sampled maximum is within one grid step of it
    (parabolic refinement stays inside the bracketing interval).
    """
    und = preset.with_damping_scaled(0.0)
    f = np.arange(5.0, 200.0, 5e-3)
    r = frf(und, f)
    peaks = np.concatenate(frf_peaks(f, r.wheel))
    res = undamped_res.frequency_hz
    # every peak of every wheel is one of the resonances, and every resonance is seen
    assert np.all(np.min(np.abs(peaks[:, None] - res[None, :]), axis=1) <= 5e-3)
    assert all(np.any(np.abs(peaks - fr) <= 5e-3) for fr in res)
    for fr in res:
        fl = np.linspace(fr - 1e-4, fr + 1e-4, 201)
        pk = frf_peaks(fl, frf(und, fl).wheel)
        for wheel_peaks in pk:
            assert wheel_peaks.size == 1
            assert abs(wheel_peaks[0] - fr) <= 1e-6


def test_one_wheel_resonance_against_mpmath_findroot():
    """One wheel at rest on the undamped track: G(0; w) + 1/kH - 1/(w^2 M) = 0 has a real root.

    Solved with mp.findroot on the mpmath residue receptance; below the track's
    cut-on there is no radiation at V = 0, so the pole is on the real axis.
    """
    track = presets.mazilu_gheti_track().with_damping_scaled(0.0)
    model = one_wheel(track, speed=0.0)
    r = resonances(model, undamped=True)
    assert r.frequency_hz.shape == (1,)

    def h(f):
        w = 2 * mp.pi * f
        return residue_green(track, w, 0.0, 0, dps=30).real + mp.mpf(1) / 1.5e9 - 1 / (w**2 * 1000)

    with mp.workdps(30):
        root = float(mp.findroot(h, r.frequency_hz[0] + 0.3))
    assert abs(r.frequency_hz[0] - root) <= 1e-6
    assert abs(r.poles_hz[0].imag) <= 1e-9


def test_no_radiation_at_rest_but_radiation_when_moving(preset):
    """Undamped at V = 0: poles on the real axis. Moving: the sleeper layer radiates, Im p > 0."""
    still = resonances(preset.with_speed(0.0), undamped=True)
    assert still.frequency_hz.size == 3
    assert np.all(np.abs(still.poles_hz.imag) <= 1e-9)
    moving = resonances(preset.with_speed(120.0), undamped=True)
    assert np.all(moving.poles_hz.imag > 1e-9)


def test_radiation_poles_far_from_axis_are_suppressed():
    """With the search rectangle raised to Im p = 60 Hz, the undamped moving preset has a row of
    poles near Im p ~ 50 Hz (free waves radiated by the sleeper layer, growing along the wheelbase
    in the continued receptance). They give no FRF peak and are listed in ``suppressed``."""
    model = presets.mazilu_gheti()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = resonances(model, fmin=100.0, fmax=200.0, im_max=60.0, undamped=True)
    assert r.frequency_hz.size == 0 or np.all(r.damping_ratio > 0.2)
    sup = [s["pole_hz"] for s in r.suppressed]
    assert len(sup) >= 3
    assert all(p.imag > 40 for p in sup)
    assert all("radiat" in s["reason"] for s in r.suppressed)
    # independent: the undamped FRF has no peak in 100..190 Hz
    f = np.linspace(100.0, 190.0, 901)
    peaks = np.concatenate(frf_peaks(f, frf(model.with_damping_scaled(0.0), f).wheel))
    assert peaks.size == 0


def test_two_far_apart_bogies_give_pairs_not_lost_nor_duplicated():
    """Two identical bogies 8 m apart: each single-bogie resonance splits into a close pair.

    Count by the argument principle (6), pairs straddling the single-bogie
    poles, and both members of each pair resolved as separate peaks of the
    finely sampled undamped FRF.
    """
    single = resonances(presets.mazilu_gheti(), undamped=True).frequency_hz
    model = _bogies(8.0)
    r = resonances(model, undamped=True)
    assert r.frequency_hz.size == 6
    assert pole_count(model.with_damping_scaled(0.0), 67.0, 73.0, 0.5) == 6
    pairs = r.frequency_hz.reshape(3, 2)
    split = pairs[:, 1] - pairs[:, 0]
    assert np.all(split > 1e-6) and np.all(split < 1e-3)
    assert np.all(np.abs(pairs.mean(axis=1) - single) < 1e-3)
    und = model.with_damping_scaled(0.0)
    for lo, hi in pairs:
        pad = 0.5 * (hi - lo)
        fl = np.linspace(lo - pad, hi + pad, 801)
        pk = frf_peaks(fl, frf(und, fl).wheel)
        seen = np.unique(np.round(np.concatenate(pk), 7))
        for target in (lo, hi):
            assert np.min(np.abs(seen - target)) <= 2 * (fl[1] - fl[0])


def test_very_far_apart_damped_bogies_give_double_poles():
    """20 m apart and damped: the bogies decouple, the poles coincide within 1e-6 Hz and are
    reported twice each (multiplicity from the winding number), never three times or once."""
    single = resonances(presets.mazilu_gheti(), undamped=False)
    model = _bogies(20.0)
    r = resonances(model, undamped=False)
    assert r.poles_hz.size == 6
    assert pole_count(model, 67.0, 73.0, 5.0) == 6
    assert np.max(np.abs(r.poles_hz.reshape(3, 2) - single.poles_hz[:, None])) <= 1e-5


def test_damped_poles_are_zeros_of_det_A(preset):
    r = resonances(preset, undamped=False)
    assert r.poles_hz.size == 3
    assert np.all(r.damping_ratio > 0.01)
    from symbogie.analysis.frf import system_matrix

    for p in r.poles_hz:
        for d in (0.0, 1e-3):
            A = system_matrix(preset, 2 * np.pi * np.array([p + d]))[0]
            s = np.linalg.svd(A, compute_uv=False)
            if d == 0:
                at_pole = s[-1] / s[0]
            else:
                off = s[-1] / s[0]
        assert at_pole <= 1e-6 * off
    assert coupled_poles(preset, 5.0, 200.0).size == 3


def test_damping_study(preset, undamped_res):
    st = damping_study(preset)
    assert st.scales[0] == 0 and st.scales[-1] == 2 and st.scales.size == 41
    assert st.poles_hz.shape == (41, 3)
    assert np.all(np.isfinite(st.poles_hz))
    # tracked from the undamped poles, continuously (no jumps between neighbouring scales)
    assert np.max(np.abs(st.poles_hz[0] - undamped_res.poles_hz)) <= 1e-8
    assert np.max(np.abs(np.diff(st.poles_hz, axis=0))) < 0.2
    assert np.all(np.diff(st.poles_hz.imag, axis=0) > 0)
    # at nominal damping the tracked poles equal an independent search from scratch
    i1 = int(np.argmin(np.abs(st.scales - 1.0)))
    nominal = resonances(preset, undamped=False).poles_hz
    assert np.max(np.abs(st.poles_hz[i1] - nominal)) <= 1e-6
    band = lambda pk: pk[(pk > 55.0) & (pk < 90.0)]  # noqa: E731
    # undamped: three peaks per wheel
    assert [band(pk).size for pk in st.peak_frequency_hz[0]] == [3, 3, 3]
    # nominal: wheels 1 and 3 one peak, wheel 2 keeps a second damped peak
    nom = [band(pk) for pk in st.peak_frequency_hz[i1]]
    assert [p.size for p in nom] == [1, 2, 1]
    # the study's peaks against a 1e-3 Hz FRF grid (parabolic refinement on a 0.1 Hz grid)
    f = np.arange(55.0, 90.0, 1e-3)
    fine = [band(pk) for pk in frf_peaks(f, frf(preset, f).wheel)]
    for a, b in zip(nom, fine):
        assert np.allclose(a, b, atol=0.02)
    assert st.to_dict()["poles_hz"][0][0][0] == pytest.approx(undamped_res.poles_hz[0].real)


def test_travel_reversal_leaves_the_poles_unchanged(preset, undamped_res):
    """Mirror the vehicle and negate V: the system matrix is the original one with rows and
    columns reversed (G(s; V) = G(-s; -V)), so det A and its zeros are the same."""
    v = preset.vehicle
    mirror = Model(preset.track, Vehicle(-v.speed, v.wheel_mass, tuple(reversed(v.axle_spacing)), 1e5, 1.5e9))
    r = resonances(mirror, undamped=True)
    assert np.max(np.abs(r.poles_hz - undamped_res.poles_hz)) <= 1e-8
    d = resonances(mirror, undamped=False).poles_hz
    assert np.max(np.abs(d - resonances(preset, undamped=False).poles_hz)) <= 1e-8


def test_ten_wheels_count_matches_and_every_pole_shows_in_the_frf():
    """Ten wheels 2.5 m apart, undamped: ten poles in 68..72 Hz, as many as the winding number
    counts (no warning), each one a peak of the finely sampled FRF of some wheel."""
    model = Model(presets.mazilu_gheti_track(), Vehicle(60.0, 1000.0, (2.5,) * 9, 1e5, 1.5e9))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = resonances(model, undamped=True)
    assert r.frequency_hz.size == 10 and r.count == 10
    und = model.with_damping_scaled(0.0)
    for fr in r.frequency_hz:
        fl = np.linspace(fr - 1e-4, fr + 1e-4, 201)
        peaks = np.concatenate(frf_peaks(fl, frf(und, fl).wheel))
        assert peaks.size >= 1 and np.min(np.abs(peaks - fr)) <= 2e-6


def test_resolution_does_not_change_the_poles(preset, undamped_res):
    """Newton converges to the same poles from a coarser real-axis scan (1e-4 Hz asked; ~1e-9 obtained)."""
    coarse = resonances(preset, df=0.2, undamped=True)
    assert np.max(np.abs(coarse.poles_hz - undamped_res.poles_hz)) <= 1e-7


def test_frf_peaks_parabolic_refinement_is_exact_for_parabolas():
    f = np.arange(0.0, 10.0, 0.5)
    y = np.stack([10 - (f - 3.3) ** 2, 10 - (f - 7.1) ** 2, 1.0 + 0 * f], axis=1)
    pk = frf_peaks(f, y)
    assert pk[0] == pytest.approx([3.3], abs=1e-12)
    assert pk[1] == pytest.approx([7.1], abs=1e-12)
    assert pk[2].size == 0
    with pytest.raises(ValueError, match="values"):
        frf_peaks(f, y[:-1])


def test_to_dict_is_json_ready(undamped_res):
    import json

    d = json.loads(json.dumps(undamped_res.to_dict()))
    assert d["frequency_hz"] == pytest.approx(list(undamped_res.frequency_hz))
    assert len(d["poles_hz"]) == 3 and d["suppressed"] == []


def test_bad_input(preset):
    with pytest.raises(ValueError, match="model"):
        resonances("preset", undamped=True)
    with pytest.raises(ValueError, match="fmax"):
        resonances(preset, fmax=4.0, undamped=True)
    with pytest.raises(ValueError, match="fmin"):
        resonances(preset, fmin=-1.0, undamped=True)
    with pytest.raises(ValueError, match="fmax"):
        resonances(preset, fmax=float("nan"), undamped=True)
    with pytest.raises(ValueError, match=r"vehicle\.speed"):
        damping_study(preset.with_speed(0.0))
    with pytest.raises(ValueError, match="scales"):
        damping_study(preset, scales=[0.5, 1.0])
    with pytest.raises(ValueError, match="scales"):
        damping_study(preset, scales=[0.0, -1.0])
    with pytest.raises(ValueError, match="n_freq"):
        damping_study(preset, n_freq=2)


def test_bogies_whose_pair_split_is_below_the_merge_radius_are_not_duplicated():
    """10 m apart (the example file): pairs split by ~1.5e-6 Hz, closer than the cluster square.

    Each pole is found once; the winding number on the square around one pole
    also counts its partner, which must not be added as a third copy.
    """
    model = _bogies(10.0)
    r = resonances(model, undamped=True)
    assert r.poles_hz.size == 6
    pairs = np.sort_complex(r.poles_hz).reshape(3, 2)
    assert np.all(np.abs(pairs[:, 0] - pairs[:, 1]) > 0)  # two distinct poles, not one repeated
    assert pole_count(model.with_damping_scaled(0.0), 67.0, 73.0, 0.5) == 6


@pytest.mark.slow
def test_48_wheel_poles_are_zeros_of_det_A_and_independent_of_the_chunk_size(monkeypatch):
    """Issue 10: the 48-wheel train's default search. Every pole is a zero of det A (sigma_min / sigma_max
    at the pole is below 1e-6 of its value 0.5 Hz away, outside the clusters of 24 nearly coincident
    poles 10 mHz wide), the argument principle counts as many, and
    scanning A in chunks of 64 frequencies instead of the memory budget's gives the same poles (within
    the Newton tolerance, 1e-9 |p|, and the conditioning of the clusters)."""
    from symbogie.analysis import scan
    from symbogie.analysis.frf import system_matrix

    model = train(48)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = resonances(model, undamped=True)
    assert r.poles_hz.size == 48 and r.count == 48
    und = model.without_damping()
    for p in np.unique(r.poles_hz):
        s0, s1 = (np.linalg.svd(system_matrix(und, 2 * np.pi * np.array([p + d]))[0], compute_uv=False)
                  for d in (0.0, 0.5))
        assert s0[-1] / s0[0] <= 1e-6 * s1[-1] / s1[0]
    monkeypatch.setattr(scan, "MEMORY_BUDGET_BYTES", 1)  # chunks of 64 frequencies
    small = resonances(model, undamped=True)
    assert small.count == 48 and small.poles_hz.size == 48
    assert np.max(np.abs(small.poles_hz - r.poles_hz)) <= 1e-9 * 200.0  # Newton: 1e-9 |p|


def test_count_with_33_samples_per_edge_is_the_number_of_poles(monkeypatch):
    """The contour's bisection is driven by the phase rate tr(A^-1 A'): from 33 samples per edge
    (COUNT_SPACING_HZ huge) the winding number of ten wheels and of a 12-wheel train, damped, is
    still the number of poles Newton finds (an independent method), as with the default sampling."""
    from symbogie.analysis import counting

    ten = Model(presets.mazilu_gheti_track(), Vehicle(60.0, 1000.0, (2.5,) * 9, 1e5, 1.5e9))
    twelve = train(12)
    n_ten = resonances(ten, check=False, undamped=True).poles_hz.size
    n_twelve = coupled_poles(twelve, 5.0, 200.0).size
    assert (n_ten, n_twelve) == (10, 12)
    monkeypatch.setattr(counting, "COUNT_SPACING_HZ", 1e4)
    assert pole_count(ten.with_damping_scaled(0.0), 5.0, 200.0, 0.5) == n_ten
    assert pole_count(twelve, 5.0, 200.0, 20.0) == n_twelve
