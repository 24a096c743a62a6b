"""A vehicle on discrete supports: the harmonic-balance FRF and the sleeper-passing steady state.

- the smeared limit d -> 0 against the continuous FRF (``symbogie.frf`` of the smeared model), rate;
- convergence in the number of harmonics H (the changes shown fall);
- sleeper passing: two-sided force spectra, P_0 the static load, positive mean power into a
  damped track, the first harmonic's resonance where V/d meets the wheel-on-track frequency;
- resonances refused, bad input refused naming the field.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import symbogie
from symbogie import Mass, Model, Rail, Spring, Track, Vehicle, presets
from symbogie.periodic import MAX_HARMONICS, frf, resonances, sleeper_passing

CHAIN = (Spring(180e6, 18e3, name="pad"), Mass(150.0, name="sleeper"), Spring(60e6, 48e3, name="ballast"))
RAIL = Rail(6.38043e6, 60.2)
EB = Track(Rail(6.38043e6, 60.2, loss_factor=0.02), CHAIN, spacing=0.6)
BOGIE = presets.mazilu_gheti().vehicle
ONE = Vehicle(speed=50.0, wheel_mass=600.0, axle_spacing=(), static_load=80e3, contact_stiffness=1.2e9)


def test_the_frf_tends_to_the_continuous_one_as_the_supports_close_up():
    """d -> 0, the support per metre fixed, no rail loss factor: the excited contact forces of the 3-wheel
    bogie -> symbogie.frf of the smeared model; the error falls at least like d^2 (d^4 measured)."""
    cont = Model(Track(RAIL, CHAIN, spacing=0.6).smeared(), BOGIE)
    f = np.array([40.0, 160.0, 700.0])
    ref = symbogie.frf(cont, f).contact_force
    errors = []
    for d in (0.3, 0.15, 0.075):
        r = frf(Model(cont.track.discrete(d), BOGIE), f, rtol=1e-9)
        errors.append(np.abs(r.contact_force - ref).max() / np.abs(ref).max())
        sb = r.sidebands
        assert np.array_equal(sb.contact_force[:, :, r.harmonics_used], r.contact_force)
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 1e-3
    assert np.all(rates > 1.8), (errors, rates)


def test_the_harmonic_balance_converges_with_the_number_of_harmonics():
    """The excited contact force for H = 1..4: the successive changes fall by an order each step or better."""
    m = Model(EB, BOGIE)
    f = np.array([95.0, 450.0])
    forces = [frf(m, f, harmonics=H, rtol=1e-9, guard_harmonics=0).contact_force for H in (1, 2, 3, 4)]
    changes = [np.abs(b - a).max() / np.abs(b).max() for a, b in zip(forces[:-1], forces[1:])]
    assert changes[-1] < 1e-5
    assert changes[1] < 0.3 * changes[0] and changes[2] < 0.3 * changes[1], changes
    auto = frf(m, f, rtol=1e-9)
    assert auto.truncation_change <= 1e-4 and auto.harmonics_used >= 3
    assert np.allclose(auto.contact_force, forces[-1], rtol=1e-4)


def test_the_reported_sidebands_are_converged_to_their_outermost():
    """With the guard, n = -3..3 of H = 3 equal those of a balance of 12 harmonics to 2e-3 of each sideband
    (a bare H = 3 is 4-7 % off in n = +-3 on the preset at 450 Hz)."""
    m = presets.ballasted_sleepers()
    f = [450.0]
    ref = frf(m, f, harmonics=3, guard_harmonics=9).sidebands.contact_force
    got = frf(m, f, harmonics=3).sidebands.contact_force
    bare = frf(m, f, harmonics=3, guard_harmonics=0).sidebands.contact_force
    assert np.all(np.abs(got - ref) <= 2e-3 * np.abs(ref)), np.abs(got / ref - 1)
    assert np.max(np.abs(bare[..., [0, -1]] / ref[..., [0, -1]] - 1)) > 0.01  # the guard matters


def test_the_frf_fields_and_the_zero_frequency_limit():
    m = Model(EB, BOGIE)
    r = frf(m, [0.0, 210.0], load_position=0.25, harmonics=2, rtol=1e-8)
    assert r.contact_force.shape == (2, 3) and r.sidebands.contact_force.shape == (2, 3, 5)
    assert np.array_equal(r.sidebands.harmonics, np.arange(-2, 3))
    assert np.all(r.contact_force[0] == 0) and np.allclose(r.wheel[0], 1.0)
    assert np.allclose(r.sidebands.sideband_frequency_hz[1], 210.0 + np.arange(-2, 3) * 60.0 / 0.6)
    doc = r.to_dict()
    assert doc["sidebands"]["units"]["contact_force"] == "N/m" and doc["harmonics_used"] == 2
    assert np.asarray(doc["sidebands"]["contact_force"]).shape == (2, 3, 5, 2)


def test_sleeper_passing_is_two_sided_about_the_static_load_and_converges():
    res = {H: sleeper_passing(Model(EB, BOGIE), harmonics=H, rtol=1e-9, guard_harmonics=0) for H in (2, 3, 4)}
    P = res[4].contact_force
    assert np.allclose(P[:, 4], BOGIE.loads, rtol=0, atol=0)  # P_0 = the static load
    assert np.allclose(P[:, 3::-1], np.conj(P[:, 5:]), rtol=1e-6, atol=1e-6 * np.abs(P[:, 5]).max())
    assert np.allclose(res[4].frequency_hz, np.arange(-4, 5) * 60.0 / 0.6)
    first = [r.contact_force[:, r.harmonics.size // 2 + 1] for r in res.values()]  # P_1 for H = 2, 3, 4
    assert np.abs(first[2] - first[1]).max() < 0.1 * np.abs(first[1] - first[0]).max()
    assert np.abs(first[2] - first[1]).max() < 1e-5 * np.abs(first[2]).max()
    assert res[4].truncation_change < 5e-3  # the harmonics |n| <= 3 when the fourth is added
    assert res[4].rail_deflection.shape == (3, 121) and 5e-4 < res[4].rail_deflection.mean() < 2e-3


def test_the_guard_makes_the_reported_sleeper_passing_harmonics_those_of_a_larger_balance():
    """H = 3 with the guard against a bare H = 12 balance: every reported harmonic to 1e-4 of the first."""
    m = Model(EB, BOGIE)
    got = sleeper_passing(m, harmonics=3, rtol=1e-9).contact_force
    big = sleeper_passing(m, harmonics=12, rtol=1e-9, guard_harmonics=0).contact_force[:, 9:16]
    assert np.abs(got - big).max() < 1e-4 * np.abs(big[:, 4]).max()


def test_the_mean_power_into_a_damped_track_is_positive():
    """One wheel and the 3-wheel bogie: the power P(t) times the rail velocity under the wheel, averaged."""
    one = sleeper_passing(Model(EB, ONE), harmonics=3, rtol=1e-9)
    bogie = sleeper_passing(Model(EB, BOGIE), harmonics=3, rtol=1e-9)
    assert one.mean_power[0] > 0
    assert bogie.mean_power.sum() > 0


def test_sleeper_passing_resonates_where_the_passing_frequency_meets_the_wheel_on_track_frequency():
    """A light wheel on a soft pad: |P_1| against V peaks where V/d meets the wheel-on-track (P2) resonance.

    That resonance is taken from the continuous (smeared) track's coupled poles (symbogie.resonances,
    a different method); the peak of the scan (steps of 2 m/s, 3.3 Hz) lies within 6 % of it.
    """
    soft = Track(RAIL, (Spring(60e6, 12e3), Mass(150.0), Spring(60e6, 48e3)), spacing=0.6)

    def wheel(V):
        return Vehicle(speed=V, wheel_mass=600.0, axle_spacing=(), static_load=80e3, contact_stiffness=1.2e9)

    p2 = symbogie.resonances(Model(soft.smeared(), wheel(30.0)), fmin=40.0, fmax=70.0).frequency_hz[0]
    speeds = np.arange(24.0, 42.0, 2.0)
    p1 = np.array([abs(sleeper_passing(Model(soft, wheel(V)), harmonics=2, rtol=1e-7).contact_force[0, 3])
                   for V in speeds])
    peak = int(np.argmax(p1))
    assert 0 < peak < speeds.size - 1, p1  # an interior maximum: a resonance, not a trend
    assert abs(speeds[peak] / 0.6 - p2) < 0.06 * p2, (speeds[peak] / 0.6, p2)


def test_resonances_on_discrete_supports_are_refused_with_the_reason():
    with pytest.raises(ValueError, match=r"^model.track.spacing: resonances are not defined .* periodic in time"):
        resonances(Model(EB, BOGIE), 5.0, 200.0)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda m: frf(m, [10.0], load_position=math.nan), r"^load_position: must be finite"),
        (lambda m: frf(m, [10.0], harmonics=0), r"^harmonics: expected 1 <= H <= 16"),
        (lambda m: frf(m, [10.0], harmonics=MAX_HARMONICS + 1), r"^harmonics: expected 1 <= H"),
        (lambda m: frf(m.with_speed(0.0), [10.0]), r"^vehicle.speed: an FRF to moving roughness needs V > 0"),
        (lambda m: frf(m.with_speed(1e5), [10.0]), r"^vehicle.speed: 100000.0 m/s is beyond the valid range"),
        (lambda m: sleeper_passing(m, harmonics=-2), r"^harmonics: expected 1 <= H"),
        (lambda m: sleeper_passing(m, load_position=math.inf), r"^load_position: must be finite"),
        (lambda m: sleeper_passing(m.with_speed(0.0)), r"^vehicle.speed: sleeper passing needs a moving vehicle"),
        (lambda m: frf(presets.mazilu_gheti(), [10.0]), r"^model.track.spacing: this periodic analysis needs"),
    ],
)
def test_bad_input_is_refused_naming_the_field(call, match):
    with pytest.raises(ValueError, match=match):
        call(Model(EB, BOGIE))
