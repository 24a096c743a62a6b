"""The time domain on discrete supports against the frequency domain of symbogie.periodic (issue 20, item 5).

Two routes that share no formula: the fixed-frame finite elements stepped in time, and the moving-frame
periodic Green's function with harmonic balance. They are skipped while ``symbogie.periodic`` is not in
the package (it is written in parallel) and run as soon as it is.

Tolerances: the time domain's own error is mostly its time step's (the HHT scheme's period error grows as
``(w dt)^2``): against the periodic FRF of the 3-wheel bogie its contact force is 0.4 % off at 150 Hz with
dt = 1e-4 s, and at 450 Hz 2 % with dt = 1e-4 s, 0.56 % with 5e-5 s and 0.1 % with 2.5e-5 s (measured; the
quartering per halving shows the periodic result is the limit). The sidebands up to f + 3 V/d = 750 Hz need
finer still (n = +1..+3 at 450 Hz: 2.4-5.8 % off with 5e-5 s, 1.2 % and less with 2.5e-5 s), so the FRF checks
use 2.5e-5 s. In each
sideband it is ~3e-4 of the contact force; the start's transient leaves ~3e-4 of it in the 50 Hz sideband
after 0.3 s and ~8 times less after the 0.4 s used here. The rail's loss factor (0.02) is hysteretic in the
frequency domain and a stiffness-proportional damping matched at the excited frequency here; at 150 Hz the
loss factor changes the contact force by 3.8e-3 in all (and matching it at the pinned-pinned frequency
instead by 3.3e-3), so the approximation's share is a fraction of that, inside the tolerances (without
loss factor in both the moving load's a_n differ from the time domain's as much as with it, measured).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

pytest.importorskip("scipy")
periodic = pytest.importorskip(
    "symbogie.periodic", reason="symbogie.periodic (the frequency domain on discrete supports) is not merged yet"
)

from symbogie import timedomain as td  # noqa: E402
from symbogie.model import Vehicle, presets  # noqa: E402

QUICK = {"margin": 5.0, "absorber_length": 5.0}
F_TEST = [150.0, 450.0]  # [Hz], clear of the pinned-pinned resonance (~1.07 kHz) and of 0 Hz sidebands


def _common(ref_harmonics, harmonics):
    """Indices into both harmonic axes of the harmonics they share."""
    ref_harmonics, harmonics = list(np.asarray(ref_harmonics)), list(np.asarray(harmonics))
    shared = [n for n in harmonics if n in ref_harmonics]
    return [ref_harmonics.index(n) for n in shared], [harmonics.index(n) for n in shared], shared


def _compare_sidebands(est, ref, relative=0.02, floor=5e-4, big_share=0.03):
    """Each sideband within ``relative`` of the reference where it is at least ``big_share`` of the excited harmonic,
    else within ``floor`` of the excited harmonic.

    The time domain's absolute accuracy in a sideband is 2-4e-4 of the excited harmonic at dt = 2.5e-5 s
    (measured at 450 Hz, n = +2, +3 against the periodic result converged in its harmonics; halving dt
    halves it, not quarters: the element length's share), so 2 % can be checked where 2 % is at least
    twice that: sidebands of 3 % of the excited harmonic and more; the smaller ones to ``floor``.
    """
    i_ref, i_est, shared = _common(ref.harmonics, est.harmonics)
    assert {-1, 0, 1} <= set(shared)
    R = np.asarray(ref.contact_force)[..., i_ref]
    E = np.asarray(est.contact_force)[..., i_est]
    main = np.abs(R[..., [shared.index(0)]])
    big = np.abs(R) >= big_share * main
    err = np.abs(E - R)
    assert np.all(err[big] <= relative * np.abs(R[big])), (err / np.abs(R))[big]
    assert np.all(err[~big] <= (floor * main * np.ones_like(err))[~big])


@pytest.mark.slow
def test_frf_estimate_matches_the_periodic_frf_and_its_sidebands():
    """The paper's bogie on the ballasted-sleepers preset: contact force 1 % (0.01 rad), sidebands 2 %."""
    model = presets.ballasted_sleepers()
    est = td.frf_estimate(model, F_TEST, dt=2.5e-5, settle=0.4, window=0.03, **QUICK)
    ref = periodic.frf(model, F_TEST, load_position=0.0)
    ratio = est.contact_force / np.asarray(ref.contact_force)
    assert np.all(np.abs(np.abs(ratio) - 1) < 0.01), np.abs(ratio) - 1
    assert np.all(np.abs(np.angle(ratio)) < 0.01), np.angle(ratio)
    _compare_sidebands(est.sidebands, ref.sidebands)


def test_frf_estimate_matches_the_periodic_frf_at_midspan():
    """The same for one wheel starting at midspan (``load_position = d/2``)."""
    base = presets.ballasted_sleepers()
    model = replace(base, vehicle=replace(base.vehicle, axle_spacing=(), static_load=100e3))
    est = td.frf_estimate(model, F_TEST[:1], dt=2.5e-5, load_position=0.3, settle=0.4, window=0.03, **QUICK)
    ref = periodic.frf(model, F_TEST[:1], load_position=0.3)
    ratio = est.contact_force / np.asarray(ref.contact_force)
    assert np.all(np.abs(ratio - 1) < 0.01), ratio
    _compare_sidebands(est.sidebands, ref.sidebands)


def test_sleeper_passing_estimate_matches_the_periodic_sleeper_passing():
    """A smooth rail: the first harmonic of every wheel's contact force within 1 %, the mean the static load."""
    model = presets.ballasted_sleepers()
    est = td.sleeper_passing_estimate(model, harmonics=3, settle=0.3, window=0.05, **QUICK)
    ref = periodic.sleeper_passing(model, harmonics=3, load_position=0.0)
    i_ref, i_est, shared = _common(ref.harmonics, est.harmonics)
    R = np.asarray(ref.contact_force)[:, i_ref]
    E = est.contact_force[:, i_est]
    first = shared.index(1)
    assert np.all(np.abs(E[:, first] / R[:, first] - 1) < 0.01), E[:, first] / R[:, first]
    np.testing.assert_allclose(R[:, shared.index(0)].real, model.vehicle.loads, rtol=1e-9)


def test_moving_receptance_matches_a_time_domain_moving_force():
    """``a_n`` of a force moving over the sleepers against the rail's sidebands under a prescribed moving force.

    The time domain has no force without a wheel; a heavy wheel (1e7 kg) on a soft contact (1 kN/m) over a
    roughness ``r0`` is one: the contact force is ``-kH r0`` with sidebands below 2e-7 of it (the rail moves
    ~4e-9 m per N, the wheel ``F/(M w^2)``; measured), so the rail's sidebands per unit force are ``a_n``. On
    the continuous track the same emulation gives ``symbogie.receptance`` to 0.25 %
    (``test_discrete_supports.py``). Within 1 % where ``|a_n| >= 1 %`` of ``|a_0|``.
    """
    track = presets.ballasted_sleepers_track()
    V = 60.0
    force = replace(presets.ballasted_sleepers(V), vehicle=Vehicle(speed=V, wheel_mass=1e7, contact_stiffness=1e3))
    est = td.frf_estimate(force, F_TEST[:1], amplitude=1e-3, settle=0.4, window=0.03, **QUICK)
    sb = est.sidebands
    side = np.delete(sb.contact_force[0, 0], list(sb.harmonics).index(0))
    assert np.all(np.abs(side) < 1e-6 * abs(est.contact_force[0, 0]))  # a harmonic force: -kH r0
    a_td = sb.rail[0, 0] / sb.contact_force[0, 0, list(sb.harmonics).index(0)]
    ref = periodic.moving_receptance(track, F_TEST[:1], V, load_position=0.0, harmonics=3)
    i_ref, i_est, shared = _common(ref.harmonics, sb.harmonics)
    a_ref = np.asarray(ref.amplitude)[0, i_ref]
    a_td = a_td[i_est]
    big = np.abs(a_ref) >= 0.01 * abs(a_ref[shared.index(0)])
    assert np.all(np.abs(a_td[big] / a_ref[big] - 1) < 0.01), a_td / a_ref
