"""The paper audit: its claims checked against finely sampled FRFs (no pole finding)."""

import json

import numpy as np
import pytest

from symbogie import presets
from symbogie.analysis.audit import PAPER_RESONANCES_HZ, TOLERANCE_HZ, audit, candidate_model, scan
from symbogie.analysis.frf import frf
from symbogie.analysis.peaks import frf_peaks


@pytest.fixture(scope="module")
def result():
    return audit()


def _undamped_peaks(model, lo=40.0, hi=50.0, df=1e-3):
    """Distinct resonant peak frequencies of the undamped wheel FRFs in [lo, hi] (union over wheels).

    Resonant: higher than 20x the wheel's median |z| over the band. A pole with
    Im p << df gives a sampled peak of order |residue| / df, far above the
    smooth background; a shallow local maximum without a pole (the M candidate
    has one at 45.62 Hz, 1.6 % above its surroundings) is not a resonance.
    """
    f = np.arange(lo, hi, df)
    H = np.abs(frf(model.with_damping_scaled(0.0), f).wheel)
    pk = []
    for col, peaks in zip(H.T, frf_peaks(f, H)):
        height = np.interp(peaks, f, col)
        pk += list(peaks[height > 20 * np.median(col)])
    pk = np.sort(pk)
    out = []
    for p in pk:
        if not out or p - out[-1] > 5 * df:
            out.append(p)
    return np.array(out)


def _damped_peaks(model, lo, hi, df=1e-2):
    f = np.arange(5.0, 200.0, df)
    return [pk[(pk >= lo) & (pk <= hi)] for pk in frf_peaks(f, frf(model, f).wheel)]


def test_structure_is_the_contract(result):
    assert set(result) == {"printed", "candidates"}
    assert set(result["printed"]) == {"parameters", "resonances_hz", "paper_resonances_hz", "merged_damped_peak"}
    assert result["printed"]["paper_resonances_hz"] == [43.1, 44.2, 44.9]
    for c in result["candidates"]:
        assert set(c) == {"parameter", "value", "resonances_hz", "merged_damped_peak"}
    json.loads(json.dumps(result))  # JSON-ready


def test_printed_set_truth(result):
    pr = result["printed"]
    model = presets.mazilu_gheti()
    assert pr["parameters"]["vehicle.wheel_mass"] == 1000.0
    assert pr["parameters"]["support[2].stiffness"] == 400e6
    assert pr["parameters"]["vehicle.static_load"] == 1e5
    # the notes' independent values, and the finely sampled undamped FRF (1e-3 Hz grid)
    assert np.allclose(pr["resonances_hz"], [68.5, 70.1, 71.6], atol=0.06)
    assert np.allclose(_undamped_peaks(model, 60.0, 80.0), pr["resonances_hz"], atol=2e-3)
    # damped: wheel 2 keeps a second peak in [0.8 f1, 1.2 f3], so no single merged peak
    lo, hi = 0.8 * min(pr["resonances_hz"]), 1.2 * max(pr["resonances_hz"])
    counts = [p.size for p in _damped_peaks(model, lo, hi)]
    assert counts == [1, 2, 1]
    assert pr["merged_damped_peak"] is False


def test_every_candidate_gives_the_printed_resonances(result):
    assert result["candidates"], "the audit found no single-parameter explanation"
    for c in result["candidates"]:
        model = candidate_model(c["parameter"], c["value"])
        peaks = _undamped_peaks(model)
        assert peaks.size == 3
        assert np.all(np.abs(peaks - np.array(PAPER_RESONANCES_HZ)) <= TOLERANCE_HZ)
        band = [r for r in c["resonances_hz"] if 40 <= r <= 50]
        assert np.allclose(peaks, band, atol=2e-3)
        lo, hi = 0.8 * band[0], 1.2 * band[-1]
        merged = all(p.size == 1 for p in _damped_peaks(model, lo, hi))
        assert merged == c["merged_damped_peak"]


@pytest.mark.parametrize("parameter", ["vehicle.contact_stiffness", "support[0].stiffness"])
def test_near_misses_really_miss(parameter):
    """kH and k1 bring the middle resonance to 44.2 Hz but not all three within 0.2 Hz:
    checked on the FRF around the audit's best value (+-10 %)."""
    sc = scan(parameter)
    best = min(sc["minima"], key=lambda m: m["deviation_hz"])
    assert best["deviation_hz"] > TOLERANCE_HZ and not best["matches"]
    for scale in np.linspace(0.9, 1.1, 9):
        peaks = _undamped_peaks(candidate_model(parameter, best["value"] * scale), 38.0, 52.0, df=2e-3)
        if peaks.size == 3:
            assert np.max(np.abs(peaks - np.array(PAPER_RESONANCES_HZ))) > TOLERANCE_HZ


def test_candidate_model_changes_exactly_one_parameter():
    base = presets.mazilu_gheti()
    for name, value in [
        ("support[2].stiffness", 7e7),
        ("vehicle.wheel_mass", 2600.0),
        ("vehicle.axle_spacing[1]", 3.0),
        ("rail.mass", 55.0),
    ]:
        m = candidate_model(name, value)
        before = base.track.parameter_values() + (base.vehicle.wheel_mass, *base.vehicle.axle_spacing)
        after = m.track.parameter_values() + (m.vehicle.wheel_mass, *m.vehicle.axle_spacing)
        assert sum(a != b for a, b in zip(before, after)) == 1
        assert value in after


def test_static_load_does_not_enter_the_frf():
    f = np.linspace(1.0, 300.0, 50)
    a = frf(presets.mazilu_gheti(), f)
    b = frf(candidate_model("vehicle.static_load", 3.7e5), f)
    assert np.array_equal(a.contact_force, b.contact_force)
    assert np.array_equal(a.wheel, b.wheel)


def test_unknown_parameter_suggests_the_nearest():
    with pytest.raises(ValueError, match=r"did you mean 'vehicle\.wheel_mass'"):
        candidate_model("vehicle.wheel_mas", 1.0)
    with pytest.raises(ValueError, match="vehicle.wheel_mass"):
        candidate_model("vehicle.wheel_mass", -1.0)
    with pytest.raises(ValueError, match=r"^parameter: .*did you mean 'support\[0\]\.stiffness'"):
        scan("support[0].stifness")


def test_scan_is_reproducible():
    assert scan("vehicle.wheel_mass") == scan("vehicle.wheel_mass")
