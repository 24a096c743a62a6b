"""Speed sweeps: the speed limit is twice the true critical speed, and the swept poles are the searched ones.

* The valid range of the speed (docs/limits.md) ends at ``2 V_cr`` with ``V_cr`` the track's lowest
  critical speed (:func:`symbogie.critical_speeds`), not Kenney's formula for the rail on its top
  spring; at that edge the fast receptance still agrees with the 30-digit residue reference of
  :func:`symbogie.analysis.reference.compare` to 1e-10 of ``|G(0)|`` (the limits page's
  tolerance), and a speed just beyond it is refused with the field and the limit.
* :func:`symbogie.analysis.resonance.resonances_over_speeds` follows the poles from speed to speed
  (and searches afresh where a check fails): at every speed of a sweep its poles equal those of an
  independent full search (:func:`symbogie.resonances` at that speed), and they are zeros of
  ``det A`` (``sigma_min / sigma_max`` at the pole far below its value 1e-3 Hz away).
"""

import math
import warnings

import numpy as np
import pytest

import symbogie
from symbogie import presets
from symbogie.analysis.reference import compare
from symbogie.analysis.resonance import resonances, resonances_over_speeds
from symbogie.model.validate import InputTypeError
from symbogie.numeric import limits

TRACKS = {
    "paper": presets.mazilu_gheti_track(),
    "slab": presets.slab_track(),
    "timoshenko": presets.timoshenko_track(),
}


def _expected_limit(track):
    """``2 max(V_cr, V_Kenney)``, V_cr from the critical-speed search, V_Kenney the closed form
    ``sqrt(2 sqrt(k1 EI) / m1)`` of the rail on its top spring; a Timoshenko rail is also capped at its
    wave speeds."""
    r = track.rail
    kenney = math.sqrt(2.0 * math.sqrt(track.support[0].stiffness * r.bending_stiffness) / r.mass)
    limit = 2.0 * max(symbogie.critical_speeds(track).speed[0], kenney)
    if r.kind == "timoshenko":  # docs/limits.md: beyond them a soft rail drifts to 8e-10 of |G(0)|
        limit = min(limit, math.sqrt(r.shear_stiffness / r.mass), math.sqrt(r.bending_stiffness / r.rotary_inertia))
    return limit


@pytest.mark.parametrize("name", sorted(TRACKS))
def test_the_speed_limit_is_twice_the_critical_speed(name):
    track = TRACKS[name]
    assert limits.critical_speed(track) == symbogie.critical_speeds(track).speed[0]
    assert limits.speed_limit(track) == pytest.approx(_expected_limit(track), rel=1e-14)
    # the dampings do not enter: a scaled track has the same limit
    assert limits.speed_limit(track.with_damping_scaled(0.3)) == limits.speed_limit(track)


def test_kenney_is_the_one_layer_value_and_below_the_paper_tracks():
    one = presets.one_layer()
    assert limits.critical_speed(one) == pytest.approx(limits.kenney_critical_speed(one), rel=1e-12)
    paper = TRACKS["paper"]
    assert limits.kenney_critical_speed(paper) == pytest.approx(1299.685, abs=1e-3)
    assert limits.critical_speed(paper) == pytest.approx(1377.820, abs=1e-3)  # pads, sleepers and ballast
    assert limits.critical_speed(TRACKS["slab"]) < 0.5 * limits.kenney_critical_speed(TRACKS["slab"])


@pytest.mark.parametrize("name, inside", [("paper", 1e-9), ("slab", 1e-9), ("timoshenko", 1e-6)])
def test_receptance_just_inside_the_limit_agrees_with_mpmath(name, inside):
    """The range is honest: at ``(1 - inside)`` times the limit, static and at 50 Hz, 1e-10 of |G(0)|.

    The Timoshenko rail's limit is its shear wave speed, where the leading coefficient of ``P``
    (``kGA - m V^2``) vanishes: within 1e-7 of it the static residue sum loses digits
    (docs/limits.md), so that track is checked 1e-6 inside.
    """
    track = TRACKS[name]
    V = limits.speed_limit(track) * (1.0 - inside)
    worst = 0.0
    for f in (0.0, 50.0):
        for x in (-3.0, 0.0, 3.0):
            worst = max(worst, compare(track, f, x, speed=V, dps=40, integral=False)["rel_residue"])
    assert worst < 1e-10, worst


@pytest.mark.parametrize("name", sorted(TRACKS))
def test_a_speed_just_outside_the_limit_is_refused_with_the_field_and_the_limit(name):
    track = TRACKS[name]
    limit = limits.speed_limit(track)
    with pytest.raises(ValueError, match=rf"^speed: .* m/s is beyond the valid range \|V\| <= {limit:.6g} m/s"):
        symbogie.receptance(track, [50.0], [0.0], speed=limit * (1.0 + 1e-9))
    model = symbogie.Model(track, presets.mazilu_gheti().vehicle)
    with pytest.raises(ValueError, match=r"^vehicle\.speed: .*\(twice the critical speed"):
        symbogie.frf(model.with_speed(limit * (1.0 + 1e-9)), [50.0])
    with pytest.raises(ValueError, match=rf"^vehicle\.speed: .*\|V\| <= {limit:.6g} m/s"):
        symbogie.deflection(model.with_speed(-limit * (1.0 + 1e-9)), [0.0])  # either direction of travel


def test_the_issue_sweep_from_0_to_twice_the_critical_speed_is_accepted():
    """Issue 9: ``speed_sweep(mazilu_gheti(), linspace(0, 2 V_cr, 200))`` (Kenney's limit refused it)."""
    model = presets.mazilu_gheti()
    crit = symbogie.critical_speeds(model.track)
    vcr = crit.speed[0]
    s = symbogie.speed_sweep(model, np.linspace(0.0, 2.0 * vcr, 200), resonances=False)
    assert s.speed[-1] == 2.0 * vcr
    k = int(np.argmax(s.amplification))
    shoulder = crit.near_tangencies[0]["speed"]  # the sleeper branch levels off near 733 m/s (docs/speed.md)
    assert 0.9 * shoulder < s.speed[k] < 1.1 * shoulder and s.amplification[k] > 1.0
    assert np.all(np.isfinite(s.deflection))


# -- resonances against speed -------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def swept():
    """A sweep through the speeds where a fourth pole enters at 198 Hz and the wheel poles move (the paper's bogie)."""
    model = presets.mazilu_gheti()
    speeds = np.linspace(200.0, 420.0, 12)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        out, stats = resonances_over_speeds(model, speeds, fmin=5.0, fmax=200.0, info=True, undamped=True)
    return model, speeds, out, stats


def test_the_sweep_follows_most_speeds(swept):
    _, speeds, out, stats = swept
    assert len(out) == speeds.size
    assert stats["continued"] + stats["searched"] == speeds.size
    assert stats["continued"] >= speeds.size // 2  # else the test below would not test the continuation


def test_swept_poles_equal_an_independent_search_at_every_speed(swept):
    model, speeds, out, _ = swept
    for V, r in zip(speeds, out):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ref = resonances(model.with_speed(float(V)), fmin=5.0, fmax=200.0, check=False, undamped=True)
        assert r.poles_hz.shape == ref.poles_hz.shape, V
        # both polished by Newton to 1e-9 |p| Hz
        np.testing.assert_allclose(r.poles_hz, ref.poles_hz, atol=1e-7, err_msg=f"V = {V}")
        assert len(r.suppressed) == len(ref.suppressed)


def test_swept_poles_are_zeros_of_det_A(swept):
    from symbogie.analysis.frf import system_matrix

    model, speeds, out, _ = swept
    for V, r in list(zip(speeds, out))[::3]:
        m = model.with_speed(float(V)).without_damping()
        for p in r.poles_hz:
            ratio = []
            for d in (0.0, 1e-3):
                s = np.linalg.svd(system_matrix(m, 2 * np.pi * np.array([p + d]))[0], compute_uv=False)
                ratio.append(s[-1] / s[0])
            assert ratio[0] <= 1e-5 * ratio[1], (V, p, ratio)


# -- wrong types -----------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "call",
    [
        lambda: symbogie.speed_sweep(model="x", speeds=[0.0]),
        lambda: symbogie.speed_sweep(presets.mazilu_gheti(), speeds="fast"),
        lambda: symbogie.critical_speeds("x"),
        lambda: symbogie.dispersion(42, [1.0]),
        lambda: resonances_over_speeds("x", [0.0], undamped=True),
        lambda: symbogie.resonances("x", undamped=True),
        lambda: symbogie.receptance("x", [1.0], [0.0]),
    ],
    ids=["speed_sweep model", "speed_sweep speeds", "critical_speeds", "dispersion", "over_speeds", "resonances",
         "receptance"],
)
def test_wrong_types_raise_input_type_error(call):
    with pytest.raises(InputTypeError) as info:
        call()
    assert isinstance(info.value, TypeError) and isinstance(info.value, ValueError)


def test_the_sweep_in_worker_processes_equals_the_sweep_in_this_one():
    """``workers`` only splits the independent per-speed searches: the same numbers, bit for bit."""
    model = presets.mazilu_gheti()
    speeds = np.linspace(0.0, 1800.0, 7)
    one = symbogie.speed_sweep(model, speeds, workers=1)
    two = symbogie.speed_sweep(model, speeds, workers=2)
    assert len(one.resonance_hz) == len(two.resonance_hz) == speeds.size
    for a, b in zip(one.resonance_hz, two.resonance_hz):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(one.deflection, two.deflection)


@pytest.mark.parametrize("workers, error", [(0, ValueError), (-2, ValueError), (1.5, TypeError), ("2", TypeError),
                                            (True, TypeError)])
def test_bad_workers_are_refused_naming_the_argument(workers, error):
    with pytest.raises(error, match="^workers: expected a whole number >= 1"):
        symbogie.speed_sweep(presets.mazilu_gheti(), [0.0, 10.0], workers=workers)
