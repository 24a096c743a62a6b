"""Notebook 08's live app (symbogie.app.widgets.sleepers): its plain functions and its callbacks.

The physics behind the figures is checked where it is computed (tests/numeric/test_lattice.py,
tests/analysis/test_periodic_*.py); here: the app draws what a fresh computation of the last
slider values gives, however quickly the sliders moved, and the two claims the notebook makes
of its figures hold against an independent route (the smeared limit of the receptance, the
sleeper-passing resonance at the smeared track's P2 frequency).
"""

import asyncio
from dataclasses import replace

import numpy as np
import pytest

from symbogie import Model, presets
from symbogie.app.widgets import sleepers as s
from symbogie.model.validate import InputTypeError
from symbogie.periodic import receptance

TRACK = presets.ballasted_sleepers_track()


def _one_wheel(track=TRACK, speed=40.0):
    v = presets.ballasted_sleepers().vehicle
    return Model(track, replace(v, axle_spacing=(), speed=speed))


def test_sleeper_track_keeps_every_value_per_support_but_the_pad_stiffness():
    t = s.sleeper_track(TRACK, 0.7, 250e6)
    assert t.spacing == 0.7 and t.support[0].stiffness == 250e6
    assert t.support[0].damping == TRACK.support[0].damping and t.support[1:] == TRACK.support[1:]
    # the smeared track: per metre, so a wider spacing is a softer support
    assert t.smeared().support[2].stiffness == pytest.approx(TRACK.support[2].stiffness / 0.7, rel=1e-15)
    sm = s.smeared_track(t)
    assert sm.spacing is None and sm.rail.loss_factor == 0.0 and sm.rail.bending_stiffness == t.rail.bending_stiffness


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: s.sleeper_track(TRACK.smeared(), 0.6, 1e8), "track"),
        (lambda: s.sleeper_track("ballast", 0.6, 1e8), "track"),
        (lambda: s.sleeper_track(TRACK, 0.6, -1e8), "pad_stiffness"),
        (lambda: s.sleeper_track(TRACK, float("nan"), 1e8), "spacing"),
        (lambda: s.sleepers_app(spacing=1.5), "spacing"),
        (lambda: s.sleepers_app(pad_stiffness=5e9), "pad_stiffness"),
        (lambda: s.sleepers_app(speed=-1.0), "speed"),
        (lambda: s.sleepers_app(load_frequency_hz=0.0), "load_frequency_hz"),
        (lambda: s.sleepers_app(model="paper"), "model"),
    ],
)
def test_bad_values_are_refused_naming_the_field(call, field):
    pytest.importorskip("bqplot")
    with pytest.raises((ValueError, InputTypeError), match=field):
        call()


def test_curves_tend_to_the_smeared_track_as_the_spacing_shrinks():
    """Over a sleeper and at midspan the receptance tends to the continuous one (per-metre support fixed).

    An independent route: the continuous track's residue Green's function against the periodic
    closed form. Both without rail damping (the continuous kernels have none); the error falls
    like d^2 (docs/periodic.md, section 9), so halving d divides it by about 4.
    """
    per_metre = s.smeared_track(TRACK)
    f = np.array([30.0, 150.0, 600.0])
    errors = []
    for d in (0.1, 0.05):
        c = s.receptance_curves(per_metre.discrete(d), f)
        errors.append(max(np.max(np.abs(c.over_sleeper / c.smeared - 1)), np.max(np.abs(c.midspan / c.smeared - 1))))
    assert errors[1] < 2e-3
    assert 3.0 < errors[0] / errors[1] < 5.0


def test_sidebands_sit_at_f0_plus_n_v_over_d_and_vanish_at_rest():
    f, a = s.sideband_lines(TRACK, 500.0, 30.0, harmonics=2)
    np.testing.assert_allclose(f, 500.0 + np.arange(-2, 3) * 30.0 / 0.6, rtol=1e-15)
    assert np.all(a > 0)
    f0, a0 = s.sideband_lines(TRACK, 500.0, 0.0, harmonics=2)
    assert np.all(a0[[0, 1, 3, 4]] == 0) and a0[2] == pytest.approx(abs(complex(
        np.asarray(receptance(TRACK, [500.0], [0.0]))[0, 0])), rel=1e-12)  # fmt: skip


def test_the_sleeper_passing_resonance_is_where_v_over_d_meets_the_p2_frequency():
    """The first harmonic's peak over speed against the P2 pole of the smeared (continuous) track.

    Two independent routes: the harmonic balance over the supports (the sweep) and the poles of
    the continuous model. A discrete track is a little softer under a wheel on average than its
    smeared equivalent (midspan is softer than over a sleeper), so the peak lies a little lower;
    within 3 % here (1 % measured), on a 0.5 m/s grid.
    """
    model = _one_wheel()
    p2 = s.p2_frequency(model)
    speeds = np.arange(22.0, 34.01, 0.5)
    first = np.array([s.passing_harmonics(model, v)[0] for v in speeds])
    peak = speeds[np.argmax(first)]
    assert 0 < np.argmax(first) < speeds.size - 1  # a peak inside the grid, not an end
    assert peak == pytest.approx(0.6 * p2, rel=0.03)


def _in_a_loop(body):
    return asyncio.run(body())


def test_quick_moves_end_on_the_last_values_and_the_sweep_of_the_last_track():
    pytest.importorskip("bqplot")
    speeds = np.arange(10.0, 50.1, 10.0)  # a short sweep: five speeds

    async def body():
        app = s.sleepers_app(speeds=speeds)
        c = app.controls
        for d, kp, v in [(0.55, 200.0, 44.0), (0.6, 240.0, 50.0), (0.65, 260.0, 58.0), (0.7, 300.0, 64.0)]:
            c["spacing"].value, c["pad"].value, c["speed"].value = d, kp, v
            await asyncio.sleep(0.002)  # faster than an update
        for _ in range(600):  # the trailing update, then the sweep of the last track
            await asyncio.sleep(0.02)
            if app.last["key"] == (0.7, 300.0) and app.last["speed"] == 64.0 and app.sweeps.complete((0.7, 300.0)):
                break
        await asyncio.sleep(0.1)
        return app

    app = _in_a_loop(body)
    track = s.sleeper_track(TRACK, 0.7, 300e6)
    left, middle, right = app.figures
    curves, pp = left.marks
    fresh = s.receptance_curves(track, np.geomspace(20.0, 3000.0, 600))
    np.testing.assert_allclose(curves.y, np.stack([fresh.over_sleeper, fresh.midspan, fresh.smeared]), rtol=1e-6)
    assert pp.x[0] == pytest.approx(fresh.pinned_pinned_hz, rel=1e-6)
    bands, amps = s.sideband_lines(track, 1000.0, 64.0)
    tops = middle.marks[1]
    np.testing.assert_allclose(tops.x, bands, rtol=1e-6)
    np.testing.assert_allclose(tops.y, amps, rtol=1e-6)
    passing, p2, now = right.marks
    assert passing.visible
    model = _one_wheel(track)
    np.testing.assert_allclose(passing.x, speeds, rtol=1e-6)
    for k in (0, 4):  # two speeds of the sweep against a fresh harmonic balance
        np.testing.assert_allclose(passing.y[:, k], 1e-3 * s.passing_harmonics(model, speeds[k]), rtol=1e-6)
    assert p2.x[0, 0] == pytest.approx(0.7 * s.p2_frequency(model), rel=1e-6)
    assert now.x[0] == 64.0
    assert "V = 64 m/s" in app.status.value and "sweep done" in app.status.value
    # the sidebands of every speed of the slider were computed in the background: a speed move is a lookup
    kept = {v for (key, v) in app.sidebands if key == (0.7, 300.0)}
    assert kept == set(np.arange(0.0, 120.1, 2.0))
    np.testing.assert_allclose(app.sidebands[((0.7, 300.0), 20.0)][1], s.sideband_lines(track, 1000.0, 20.0)[1],
                               rtol=1e-12)  # fmt: skip
