"""One peak count (symbogie.analysis.peaks, issue 22): which poles show as peaks, and how many peaks a wheel's FRF has.

The peak band is checked against half-power points measured on a fine FRF grid, the poles the
search finds against the poles followed from the undamped system through the damping scales.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from helpers import one_wheel

import symbogie
from symbogie import presets
from symbogie.analysis.audit import candidate_model, damped_peak_counts
from symbogie.analysis.frf import frf
from symbogie.analysis.peaks import PEAK_BAND_WIDTHS, band_peaks, frf_peaks, peak_band, peak_counts
from symbogie.app import widgets

PAPER = presets.mazilu_gheti()


def test_the_peak_band_holds_the_half_power_points_measured_on_the_frf():
    """One wheel: its pole's half-power points (measured on a fine grid of the contact-force FRF) lie in the band."""
    one = one_wheel(PAPER)
    (pole,) = symbogie.resonances(one).poles_hz
    lo, hi = peak_band([pole])
    assert (lo, hi) == pytest.approx((pole.real - 3 * pole.imag, pole.real + 3 * pole.imag), abs=1e-12)
    f = np.linspace(lo, hi, 6001)
    a = np.abs(frf(one, f).contact_force[:, 0])
    above = f[a >= a.max() / np.sqrt(2.0)]
    assert lo < above[0] and above[-1] < hi  # the whole half-power band is inside
    assert peak_counts(f, a, [pole]) == [1]
    # an undamped pole still gets a band: 3 x 0.5 % of its frequency on each side
    u = 70.0 + 0j
    assert peak_band([u]) == pytest.approx((70.0 * (1 - 0.015), 70.0 * (1 + 0.015)))


def test_one_peak_count_for_the_printed_set_and_the_audit_candidates():
    f = np.linspace(20.0, 110.0, 2001)
    printed = symbogie.resonances(PAPER)
    assert peak_counts(f, frf(PAPER, f).wheel, printed.poles_hz) == [1, 2, 1]  # wheel 2 keeps its second peak
    assert damped_peak_counts(PAPER) == [1, 2, 1]
    for c in widgets.AUDIT_CANDIDATES:  # the audit's verdict, shipped with the widgets
        counts = damped_peak_counts(candidate_model(c["parameter"], c["value"]))
        assert all(n == 1 for n in counts) == c["merged_damped_peak"], (c["parameter"], counts)


def test_the_soft_ballast_ripples_far_from_the_poles_are_not_counted_and_all_three_poles_are_found():
    c = next(c for c in widgets.AUDIT_CANDIDATES if c["parameter"] == "support[2].stiffness")
    m = candidate_model(c["parameter"], c["value"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the search's count now agrees with the argument principle
        r = symbogie.resonances(m, fmin=20.0, fmax=110.0)
    poles = np.sort_complex(np.concatenate([r.poles_hz, [s["pole_hz"] for s in r.suppressed]]))
    assert poles.size == 3
    # independent: the three undamped poles followed through the damping scales to the nominal damping
    followed = np.sort_complex(symbogie.damping_study(m, scales=np.linspace(0, 1, 11), fmin=20.0, fmax=110.0,
                                                      n_freq=50).poles_hz[-1])
    np.testing.assert_allclose(poles, followed, atol=1e-6)
    f = np.linspace(20.0, 110.0, 1000)
    wheel = frf(m, f).wheel
    assert any(np.any(pk > 80.0) for pk in frf_peaks(f, wheel))  # the ripples of notebook 03's old count
    lo, hi = peak_band(poles)
    assert hi < 65.0 and lo > 20.0
    assert peak_counts(f, wheel, poles) == [1, 1, 1]
    assert all(np.all((pk >= lo) & (pk <= hi)) for pk in band_peaks(f, wheel, poles))
    assert PEAK_BAND_WIDTHS == 3.0


def test_the_peak_band_refuses_no_poles_and_a_bad_width():
    with pytest.raises(ValueError, match="poles_hz"):
        peak_band([])
    with pytest.raises(ValueError, match="widths"):
        peak_band([70.0 + 1j], widths=0.0)
