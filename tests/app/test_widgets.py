"""The plain functions behind notebook 03 (symbogie.app.widgets).

Pole checks are independent of the tracking that produces the poles: the
argument principle (a contour integral of d log det A around a box, which
counts the zeros inside and gives their sum) and, for a single wheel, the
half-power width of the FRF peak (a pole ``f_r + i g`` gives a peak of
half-power half-width ``g``).
"""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from helpers import EXAMPLES

from symbogie.analysis.frf import frf, system_matrix
from symbogie.app import widgets as w
from symbogie.app.widgets import sets as widget_sets
from symbogie.app.widgets import state as widget_state
from symbogie.model.presets import mazilu_gheti

# ----------------------------------------------------------------- slider map


def test_slider_hits_the_ends_exactly():
    assert w.damping_slider_to_scale(0.0) == 0.0
    assert w.damping_slider_to_scale(1.0) == 2.0
    assert w.damping_slider_to_scale(0) == 0.0
    assert w.damping_slider_to_scale(1) == 2.0


def test_slider_is_strictly_increasing_and_logarithmic_near_zero():
    p = np.linspace(0.0, 1.0, 401)
    s = np.array([w.damping_slider_to_scale(x) for x in p])
    assert np.all(np.diff(s) > 0)
    # logarithmic near 0: equal slider steps multiply the scale by nearly the same factor
    low = np.array([w.damping_slider_to_scale(x) for x in (0.2, 0.3, 0.4)])
    r1, r2 = low[1] / low[0], low[2] / low[1]
    assert r1 == pytest.approx(r2, rel=0.15)
    assert r1 > 1.5
    # the first third of the slider covers small dampings, below 5 % of nominal
    assert w.damping_slider_to_scale(1.0 / 3.0) < 0.05
    # nominal damping is reachable, in the upper part of the slider
    assert 0.7 < w.scale_to_damping_slider(1.0) < 0.95


def test_slider_inverse_round_trips():
    for p in np.linspace(0.0, 1.0, 23):
        assert w.scale_to_damping_slider(w.damping_slider_to_scale(p)) == pytest.approx(p, abs=1e-12)
    for s in (0.0, 1e-4, 0.3, 1.0, 2.0):
        assert w.damping_slider_to_scale(w.scale_to_damping_slider(s)) == pytest.approx(s, rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("bad", [-0.01, 1.01, float("nan"), float("inf"), "0.5", None, True])
def test_slider_rejects_bad_positions(bad):
    with pytest.raises(ValueError, match="position"):
        w.damping_slider_to_scale(bad)


@pytest.mark.parametrize("bad", [-0.1, 2.5, float("nan")])
def test_inverse_rejects_bad_scales(bad):
    with pytest.raises(ValueError, match="damping_scale"):
        w.scale_to_damping_slider(bad)


# ----------------------------------------------------------------- build_model


def test_build_model_scales_damping_only():
    base = mazilu_gheti()
    m = w.build_model("printed", 0.5, 60.0, 3, (2.10, 2.25))
    tb, tm = base.track, m.track
    assert tm.support[0].damping == pytest.approx(0.5 * tb.support[0].damping, rel=1e-15)
    assert tm.support[2].damping == pytest.approx(0.5 * tb.support[2].damping, rel=1e-15)
    assert tm.support[0].stiffness == tb.support[0].stiffness
    assert tm.rail == tb.rail
    assert m.vehicle.axle_spacing == (2.10, 2.25)
    assert m.vehicle.masses == base.vehicle.masses


def test_build_model_wheels_speed_spacings():
    m = w.build_model("printed", 1.0, 33.0, 2, (3.0, 9.9))
    assert m.speed == 33.0
    assert m.vehicle.n_wheels == 2
    assert m.vehicle.axle_spacing == (3.0,)  # extra spacing ignored (its slider is disabled)
    m1 = w.build_model("printed", 1.0, 60.0, 1, ())
    assert m1.vehicle.n_wheels == 1
    m4 = w.build_model("printed", 1.0, 60.0, 4, (2.1, 2.25, 2.0))
    assert m4.vehicle.offsets == pytest.approx((0.0, 2.1, 4.35, 6.35))
    assert m4.vehicle.masses == (1000.0,) * 4


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(damping_scale=-1.0), "damping_scale"),
        (dict(damping_scale=2.5), "damping_scale"),
        (dict(damping_scale=float("nan")), "damping_scale"),
        (dict(speed=0.0), "speed"),
        (dict(speed=-5.0), "speed"),
        (dict(speed="fast"), "speed"),
        (dict(n_wheels=0), "n_wheels"),
        (dict(n_wheels=2.5), "n_wheels"),
        (dict(n_wheels=9), "n_wheels"),
        (dict(spacings=(2.1,)), "spacings"),
        (dict(spacings=(2.1, -1.0)), r"spacings\[1\]"),
        (dict(spacings=(0.0, 2.0)), r"spacings\[0\]"),
        (dict(spacings=5.0), "spacings"),
        (dict(parameter_set="nonsense"), "parameter_set"),
        (dict(parameter_set=42), "parameter_set"),
    ],
)
def test_build_model_rejects_bad_values_naming_the_field(kwargs, field):
    args = dict(parameter_set="printed", damping_scale=1.0, speed=60.0, n_wheels=3, spacings=(2.1, 2.25))
    args.update(kwargs)
    with pytest.raises(ValueError, match=field):
        w.build_model(**args)


def test_update_rejects_bad_state_fields():
    with pytest.raises(ValueError, match="quantity"):
        w.update(w.State(quantity="velocity"))
    with pytest.raises(ValueError, match="fmin"):
        w.update(w.State(fmin=100.0, fmax=50.0))
    with pytest.raises(ValueError, match="n_freq"):
        w.update(w.State(n_freq=1))
    with pytest.raises(ValueError, match="state"):
        w.update({"damping_scale": 1.0})


# ----------------------------------------------------------------- update: FRFs


@pytest.fixture(scope="module")
def nominal():
    return w.update(w.State(damping_scale=1.0))


def test_update_returns_every_wheel_at_n_freq(nominal):
    d = nominal
    assert d.frequency_hz.shape == (2000,)
    assert d.magnitude.shape == (2000, 3)
    assert d.poles_hz.shape == (3,)
    # the data is the FRF of the model the state describes (not a cached stand-in)
    direct = frf(w.State(damping_scale=1.0).model(), d.frequency_hz[::97])
    np.testing.assert_allclose(d.magnitude[::97], np.abs(direct.wheel), rtol=1e-10)


def test_changing_damping_changes_the_data_and_the_drawing(nominal):
    import matplotlib

    matplotlib.use("Agg", force=False)
    lighter = w.update(w.State(damping_scale=0.2), nominal)
    assert np.max(np.abs(lighter.magnitude - nominal.magnitude) / nominal.magnitude) > 0.1
    # less damping: sharper, higher peaks and smaller decay rates
    assert lighter.magnitude.max() > nominal.magnitude.max()
    assert np.all(lighter.poles_hz.imag < nominal.poles_hz.imag)

    fig, axes = w.make_axes()
    w.draw(axes, nominal)
    y_nominal = [line.get_ydata().copy() for line in axes[0].get_lines() if (line.get_gid() or "").startswith("frf-")]
    w.draw(axes, lighter)
    y_lighter = [line.get_ydata().copy() for line in axes[0].get_lines() if (line.get_gid() or "").startswith("frf-")]
    assert len(y_nominal) == len(y_lighter) == 3
    assert any(np.max(np.abs(a - b)) > 0 for a, b in zip(y_nominal, y_lighter, strict=True))
    # labels with units, legends on both plots
    assert "[Hz]" in axes[0].get_xlabel() and "[m/m]" in axes[0].get_ylabel()
    assert "[Hz]" in axes[1].get_xlabel() and "[Hz]" in axes[1].get_ylabel()
    assert axes[0].get_legend() is not None and axes[1].get_legend() is not None


def test_switching_quantity_reuses_the_frf(nominal):
    d = w.update(w.State(damping_scale=1.0, quantity="contact_force"), nominal)
    assert d.frf is nominal.frf
    np.testing.assert_array_equal(d.magnitude, np.abs(nominal.frf.contact_force))
    assert "[N/m]" in d.ylabel
    r = w.update(w.State(damping_scale=1.0, quantity="rail"), nominal)
    np.testing.assert_array_equal(r.magnitude, np.abs(nominal.frf.rail))


# ----------------------------------------------------------------- poles, checked independently


def _argument_principle(model, re_lo, re_hi, im_lo, im_hi, n_side=600):
    """Number and sum of the zeros of det A inside a box [Hz], from a contour integral of d log det A."""
    t = np.linspace(0.0, 1.0, n_side, endpoint=False)
    corners = [complex(re_lo, im_lo), complex(re_hi, im_lo), complex(re_hi, im_hi), complex(re_lo, im_hi)]
    z = np.concatenate([a + (b - a) * t for a, b in zip(corners, corners[1:] + corners[:1], strict=True)])
    F = np.linalg.det(system_matrix(model, 2 * np.pi * z) * model.vehicle.contact_stiffness)
    zc = np.append(z, z[0])
    Fc = np.append(F, F[0])
    dlog = np.log(Fc[1:] / Fc[:-1])  # small steps: principal branch is the increment
    mid = 0.5 * (zc[1:] + zc[:-1])
    count = np.sum(dlog).imag / (2 * math.pi)
    total = np.sum(mid * dlog) / (2j * math.pi)
    return count, total


@pytest.mark.parametrize("scale", [0.3, 1.0, 2.0])
def test_poles_agree_with_the_argument_principle(scale):
    state = w.State(damping_scale=scale)
    d = w.update(state)
    model = state.model()
    top = 2.0 * float(d.poles_hz.imag.max()) + 1.0
    count, total = _argument_principle(model, 60.0, 80.0, 0.05, top)
    assert count == pytest.approx(3.0, abs=1e-6)
    assert total == pytest.approx(np.sum(d.poles_hz), abs=1e-4)


def test_undamped_poles_match_the_independent_resonances():
    # model notes sec. 7: an independent computation gives 68.5, 70.1, 71.6 Hz (V = 60 m/s)
    d = w.update(w.State(damping_scale=0.0))
    np.testing.assert_allclose(d.poles_hz.real, [68.5, 70.1, 71.6], atol=0.06)
    # undamped: the only loss is radiation into the track, tiny for these parameters
    assert np.all(d.poles_hz.imag >= 0)
    assert np.all(d.poles_hz.imag < 1e-3)


def test_single_wheel_pole_gives_the_half_power_width_of_its_peak():
    state = w.State(damping_scale=0.2, n_wheels=1, spacings=(), fmin=60.0, fmax=80.0, n_freq=20001)
    d = w.update(state)
    (pole,) = d.poles_hz
    f, a = d.frequency_hz, np.abs(d.frf.contact_force[:, 0])
    k = int(np.argmax(a))
    above = f[a >= a[k] / math.sqrt(2.0)]
    half_width = 0.5 * (above.max() - above.min())
    assert f[k] == pytest.approx(pole.real, abs=0.05)
    assert half_width == pytest.approx(pole.imag, rel=0.05)


def test_tracking_is_path_independent():
    # reach the same state along two different slider histories, and from scratch
    target = w.State(damping_scale=1.4, speed=90.0, spacings=(2.4, 2.0))
    a = w.update(w.State(damping_scale=0.0))
    for s in (0.05, 0.5, 1.4):
        a = w.update(w.State(damping_scale=s), a)
    a = w.update(w.State(damping_scale=1.4, speed=90.0), a)
    a = w.update(target, a)
    b = w.update(w.State(damping_scale=2.0, speed=20.0))
    b = w.update(target, b)
    fresh = w.fresh_poles(target.model())
    np.testing.assert_allclose(a.poles_hz, fresh, atol=1e-7)
    np.testing.assert_allclose(b.poles_hz, fresh, atol=1e-7)


def test_changing_the_number_of_wheels_restarts_the_poles():
    three = w.update(w.State())
    two = w.update(w.State(n_wheels=2, spacings=(2.1,)), three)
    assert two.poles_hz.shape == (2,) and two.magnitude.shape[1] == 2
    count, total = _argument_principle(w.State(n_wheels=2, spacings=(2.1,)).model(), 60.0, 80.0, 0.05, 6.0)
    assert count == pytest.approx(2.0, abs=1e-6)
    assert total == pytest.approx(np.sum(two.poles_hz), abs=1e-4)


def test_track_poles_rejects_a_different_structure():
    m3 = w.State().model()
    m2 = w.State(n_wheels=2, spacings=(2.1,)).model()
    with pytest.raises(ValueError, match="model"):
        w.track_poles(m3, np.array([68.0, 70.0, 71.0]), m2)


def test_poles_match_the_resonance_module_if_present():
    from symbogie.analysis.pole_search import coupled_poles

    model = w.State(damping_scale=1.0).model()
    ours = w.update(w.State(damping_scale=1.0)).poles_hz
    theirs = np.asarray(coupled_poles(model, 40.0, 110.0))
    for p in ours:
        assert np.min(np.abs(theirs - p)) < 1e-3


# ----------------------------------------------------------------- parameter sets and the app


def test_parameter_sets_start_with_the_printed_set():
    sets = w.parameter_sets(include_candidates=False)
    assert list(sets.values()) == ["printed"]
    assert w.base_model("printed") == mazilu_gheti()


def test_parameter_sets_list_the_audit_candidates(monkeypatch):
    fake = (
        {"parameter": "vehicle.wheel_mass", "value": 2600.0, "resonances_hz": [43.0], "merged_damped_peak": False},
        {"parameter": "support[2].stiffness", "value": 7e7, "resonances_hz": [43.0], "merged_damped_peak": True},
    )
    monkeypatch.setattr(widget_sets, "AUDIT_CANDIDATES", fake)
    sets = w.parameter_sets()
    assert list(sets.values()) == ["printed", ("vehicle.wheel_mass", 2600.0), ("support[2].stiffness", 7e7)]
    labels = list(sets)
    assert labels[1] == "wheel mass M = 2600 kg (does not merge)"
    assert "k2 = 70 MN/m^2 (merges)" in labels[2]


def test_candidate_labels_use_layer_names_and_engineering_units():
    from dataclasses import replace

    track = mazilu_gheti().track
    named = replace(
        track, support=tuple(replace(la, name=n) for la, n in zip(track.support, ("pad", "sleepers", "ballast")))
    )
    c = {"parameter": "support[2].stiffness", "value": 70247508.80616872, "merged_damped_peak": True}
    assert w.candidate_label(c, named) == "ballast stiffness k2 = 70.2 MN/m^2 (merges)"
    c = {"parameter": "vehicle.wheel_mass", "value": 2628.056128028751, "merged_damped_peak": False}
    assert w.candidate_label(c, named) == "wheel mass M = 2628 kg (does not merge)"


def test_the_page_does_not_run_the_audit(monkeypatch):
    import symbogie.analysis.audit as audit

    def boom(*a, **k):
        raise AssertionError("the audit ran")

    monkeypatch.setattr(audit, "audit", boom)
    monkeypatch.setattr(audit, "scan", boom)
    assert len(w.parameter_sets()) == 1 + len(w.AUDIT_CANDIDATES)


@pytest.mark.slow
def test_shipped_audit_candidates_equal_a_fresh_audit():
    from symbogie.analysis.audit import audit

    fresh = audit()["candidates"]
    assert [c["parameter"] for c in fresh] == [c["parameter"] for c in w.AUDIT_CANDIDATES]
    for new, shipped in zip(fresh, w.AUDIT_CANDIDATES, strict=True):
        # the audit bisects log q to 1e-10: values agree far better than 1e-8
        assert new["value"] == pytest.approx(shipped["value"], rel=1e-8)
        np.testing.assert_allclose(new["resonances_hz"], shipped["resonances_hz"], atol=1e-6)
        assert new["merged_damped_peak"] == shipped["merged_damped_peak"]


def test_candidate_sets_build_models_and_poles_track_to_them():
    audit = pytest.importorskip("symbogie.analysis.audit", reason="symbogie.analysis.audit not written yet")
    candidate = ("vehicle.wheel_mass", 2600.0)  # an input, not a result: a heavier wheel
    m = w.build_model(candidate, 1.0, 60.0, 3, (2.10, 2.25))
    assert m.vehicle.masses == (2600.0,) * 3
    assert m.track == audit.candidate_model(*candidate).track
    # from the printed set's poles to the candidate's by continuation == from scratch
    printed = w.update(w.State())
    moved = w.update(w.State(parameter_set=candidate), printed)
    np.testing.assert_allclose(moved.poles_hz, w.fresh_poles(m), atol=1e-7)
    # a long continuation (every parameter interpolated) ends at the same poles
    continued = w.track_poles(printed.model, printed.poles_hz, m)
    np.testing.assert_allclose(continued, moved.poles_hz, atol=1e-7)
    # heavier wheels: lower resonances, roughly as 1/sqrt(M) for a stiff contact on a soft track
    ratio = moved.poles_hz.real / printed.poles_hz.real
    assert np.all(ratio < 0.8) and np.all(ratio > math.sqrt(1000.0 / 2600.0) * 0.95)


def test_make_app_redraws_when_the_damping_slider_moves():
    pytest.importorskip("ipywidgets")
    import matplotlib

    matplotlib.use("Agg", force=False)
    app = w.make_app(include_candidates=False)
    first = app.last
    assert first is not None and first.state.damping_scale == pytest.approx(1.0, rel=1e-12)
    app.controls["damping"].value = 0.3
    assert app.last is not first
    assert app.last.state.damping_scale == pytest.approx(w.damping_slider_to_scale(0.3))
    assert not np.allclose(app.last.magnitude, first.magnitude)
    assert len(app.trail) == 2  # the initial poles and the new ones
    # the browser figures hold the new data (float32 for the transfer: 7 digits)
    frf_fig, pole_fig = app.figures
    lines = next(m for m in frf_fig.marks if len(np.shape(m.y)) == 2 and np.shape(m.y)[1] == 2000)
    np.testing.assert_allclose(lines.y, app.last.magnitude.T, rtol=1e-6)
    ys = lines.scales["y"]  # whole decades around the data (kept while they fit: only the curves redraw)
    assert ys.min <= app.last.magnitude.min() and app.last.magnitude.max() <= ys.max
    assert math.log10(ys.min) == round(math.log10(ys.min)) and math.log10(ys.max) == round(math.log10(ys.max))
    crosses = next(m for m in pole_fig.marks if getattr(m, "marker", None) == "cross")
    np.testing.assert_allclose(crosses.x + 1j * crosses.y, app.last.poles_hz, rtol=1e-6)
    app.controls["quantity"].value = "contact_force"
    assert app.last.ylabel == w.QUANTITIES["contact_force"][1]
    app.controls["n_wheels"].value = 2
    assert app.last.magnitude.shape[1] == 2
    assert len(app.trail) == 1  # a different system: the trail starts again
    assert app.controls["spacings"][1].disabled and not app.controls["spacings"][0].disabled


def test_frf_peaks_finds_analytic_maxima():
    # |1 / (f0^2 - f^2 + i g f)| peaks at f = sqrt(f0^2 - g^2 / 2) (set d|.|^2/df = 0)
    f = np.linspace(40.0, 110.0, 2000)
    out = []
    for f0, g in ((60.0, 2.0), (85.0, 5.0)):
        out.append(np.abs(1.0 / (f0**2 - f**2 + 1j * g * f)))
    mag = np.stack(out, axis=1)
    peaks = w.frf_peaks(f, mag)
    assert len(peaks) == 2 and all(len(p) == 1 for p in peaks)
    assert peaks[0][0] == pytest.approx(math.sqrt(60.0**2 - 2.0**2 / 2), abs=2e-3)
    assert peaks[1][0] == pytest.approx(math.sqrt(85.0**2 - 5.0**2 / 2), abs=2e-3)


def test_widgets_and_analyses_give_the_same_poles_and_peaks():
    """The widgets share the analyses' code: no second pole tracker or peak finder in symbogie/app/widgets/."""
    from symbogie.analysis import peaks, pole_search

    assert w.frf_peaks is peaks.frf_peaks
    d = w.update(w.State(damping_scale=0.0))
    for state in (w.State(damping_scale=0.3), w.State(damping_scale=1.3, speed=80.0), w.State(spacings=(2.6, 1.9))):
        d = w.update(state, d)
        assert d.how == "followed"
        model = state.model()
        theirs = pole_search.coupled_poles(model, state.fmin, state.fmax)
        assert d.poles_hz.shape == theirs.shape
        # Newton stops at steps below 1e-9 |p|: both ends agree to far better than 1e-7 Hz
        np.testing.assert_allclose(d.poles_hz, theirs, atol=1e-7)
        direct = frf(model, d.frequency_hz)
        for ours, ref in zip(d.peaks_hz, peaks.frf_peaks(d.frequency_hz, direct.wheel), strict=True):
            np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-9)
    source = "".join(p.read_text(encoding="utf-8") for p in Path(w.__file__).parent.glob("*.py"))
    for banned in ("def _aberth", "def _newton", "np.linalg.eig(", "y[1:-1] > y[:-2]"):
        assert banned not in source


# ----------------------------------------------------------------- throttle


class _Clock:
    def __init__(self):
        self.t = 0.0
        self.timers = []

    def __call__(self):
        return self.t

    def call_later(self, delay, fn):
        self.timers.append((self.t + delay, fn))
        return object()

    def advance(self, dt):
        self.t += dt
        due = [x for x in self.timers if x[0] <= self.t]
        self.timers = [x for x in self.timers if x[0] > self.t]
        for _, fn in due:
            fn()


def test_throttle_runs_once_for_the_newest_values_of_a_burst():
    clock, seen = _Clock(), []
    th = w.Throttle(seen.append, interval=0.05, clock=clock, call_later=clock.call_later)
    th(1)  # idle: at once
    assert seen == [1]
    for v in range(2, 40):  # a drag: many values inside the interval
        clock.t += 0.001
        th(v)
    assert seen == [1] and len(clock.timers) == 1  # one trailing call scheduled, nothing queued
    clock.advance(0.05)
    assert seen == [1, 39]  # the newest value only, the others dropped
    assert th.calls == 2
    clock.advance(1.0)
    th(40)  # idle again: at once
    assert seen == [1, 39, 40]


def test_throttle_without_an_event_loop_runs_every_call():
    seen = []
    th = w.Throttle(seen.append, interval=10.0)
    th(1)
    th(2)
    assert seen == [1, 2]
    with pytest.raises(ValueError, match="interval"):
        w.Throttle(seen.append, interval=-1.0)


def test_draw_shows_the_pole_trail_only_for_matching_shapes(nominal):
    fig, axes = w.make_axes()
    earlier = [nominal.poles_hz - 1j, np.array([50.0 + 1j])]  # the second has the wrong shape: ignored
    w.draw(axes, nominal, earlier)
    trail = [line for line in axes[1].get_lines() if line.get_label() == "earlier positions"]
    assert len(trail) == 1
    np.testing.assert_allclose(trail[0].get_xdata(), nominal.poles_hz.real)
    np.testing.assert_allclose(trail[0].get_ydata(), nominal.poles_hz.imag - 1)


def test_throttle_deferred_runs_an_idle_call_from_the_loop():
    clock, seen = _Clock(), []
    th = w.Throttle(seen.append, interval=0.05, clock=clock, call_later=clock.call_later, defer=True)
    th(1)  # idle, but deferred: the caller returns first
    assert seen == [] and len(clock.timers) == 1 and clock.timers[0][0] == 0.0
    th(2)  # arrives before the loop ran the call: replaces the arguments, no second timer
    assert len(clock.timers) == 1
    clock.advance(0.0)
    assert seen == [2]
    for v in range(3, 20):  # a drag while the throttle waits: one trailing call, for the newest value
        clock.t += 0.001
        th(v)
    assert seen == [2] and len(clock.timers) == 1
    clock.advance(0.05)
    assert seen == [2, 19] and th.calls == 2


def test_throttle_rejects_a_function_that_is_not_callable():
    from symbogie.model.validate import InputTypeError

    with pytest.raises(InputTypeError, match="func"):
        w.Throttle(42)


# ----------------------------------------------------------------- the first figure: shipped poles


def test_shipped_initial_poles_equal_a_fresh_search():
    from symbogie.analysis.pole_search import coupled_poles

    state = w.State()
    fresh = np.sort_complex(coupled_poles(state.model(), state.fmin, state.fmax))
    assert fresh.shape == (len(w.INITIAL_POLES_HZ),)
    # Newton stops at steps below 1e-9 |p|; the search and the shipped values agree far better than 1e-7 Hz
    np.testing.assert_allclose(np.sort_complex(np.array(w.INITIAL_POLES_HZ)), fresh, rtol=0, atol=1e-7)


def test_the_first_update_refines_the_shipped_poles_instead_of_searching(monkeypatch):
    from symbogie.analysis.pole_search import coupled_poles

    state = w.State(damping_scale=w.damping_slider_to_scale(w.scale_to_damping_slider(1.0)))
    reference = coupled_poles(state.model(), state.fmin, state.fmax)  # before the search is forbidden below

    def no_search(*a, **k):
        raise AssertionError("searched")

    monkeypatch.setattr(widget_state, "coupled_poles", no_search)
    d = w.update(state)
    assert d.how == "refined"
    np.testing.assert_allclose(d.poles_hz, np.sort_complex(reference), rtol=0, atol=1e-7)
    monkeypatch.undo()
    assert w.update(w.State(damping_scale=0.5)).how == "fresh"  # far from State(): a search
    assert w.update(w.State(n_wheels=2, spacings=(2.1,))).how == "fresh"


@pytest.mark.parametrize("band", w.SHIPPED_BANDS_HZ, ids=lambda b: f"{b[0]:g}-{b[1]:g}Hz")
@pytest.mark.parametrize("spec", list(w.SHIPPED_POLES_HZ), ids=str)
def test_shipped_poles_of_every_set_equal_a_fresh_search(spec, band):
    from symbogie.analysis.pole_search import coupled_poles

    assert spec in w.parameter_sets().values()
    state = w.State(parameter_set=spec, fmin=band[0], fmax=band[1])
    fresh = np.sort_complex(coupled_poles(state.model(), state.fmin, state.fmax))
    shipped = np.sort_complex(np.array(w.SHIPPED_POLES_HZ[spec]))
    assert fresh.shape == shipped.shape  # all the poles of the band, none more
    np.testing.assert_allclose(shipped, fresh, rtol=0, atol=1e-7)


def test_a_candidate_set_starts_from_its_shipped_poles(monkeypatch):
    """Notebook 03's comparison of the sets (20-110 Hz, 1000 frequencies) refines instead of searching."""
    from symbogie.analysis.pole_search import coupled_poles

    spec = list(w.parameter_sets().values())[2]
    state = w.State(parameter_set=spec, fmin=20.0, fmax=110.0, n_freq=1000)
    reference = np.sort_complex(coupled_poles(state.model(), state.fmin, state.fmax))

    def no_search(*a, **k):
        raise AssertionError("searched")

    monkeypatch.setattr(widget_state, "coupled_poles", no_search)
    d = w.update(state)
    assert d.how == "refined"
    np.testing.assert_allclose(d.poles_hz, reference, rtol=0, atol=1e-7)
    chosen = w.update(w.State(parameter_set=spec), w.update(w.State()))  # the app's dropdown: another set
    assert chosen.how == "refined"
    np.testing.assert_allclose(chosen.poles_hz, reference, rtol=0, atol=1e-7)  # the same poles in 40-110 Hz
    monkeypatch.undo()
    assert w.update(replace(state, fmin=30.0)).how == "fresh"  # a band without shipped poles: a search
    assert w.update(replace(state, damping_scale=0.5)).how == "fresh"


def test_make_app_starts_from_the_shipped_poles():
    pytest.importorskip("ipywidgets")
    app = w.make_app(include_candidates=False)
    assert app.last.how == "refined" and app.last.poles_hz.shape == (3,)


# ----------------------------------------------------------------- bogie frames and a car body


def test_build_model_keeps_bogies_and_body():
    from symbogie.model import io

    model = io.resolve_model("mazilu-gheti-bogie-body")
    m = w.build_model(model, 0.5, 40.0, 6, (2.1, 2.25, 9.0, 2.1, 2.25))
    assert m.vehicle.bogies == model.vehicle.bogies and m.vehicle.body == model.vehicle.body
    assert m.speed == 40.0 and m.vehicle.axle_spacing == (2.1, 2.25, 9.0, 2.1, 2.25)
    assert m.track.support[0].damping == pytest.approx(0.5 * model.track.support[0].damping, rel=1e-15)
    again = w.State.from_model(model).model()
    va, vm = again.vehicle, model.vehicle
    assert (va.masses, va.loads, va.positions, va.speed) == (vm.masses, vm.loads, vm.positions, vm.speed)
    assert (va.bogies, va.body, va.contact_stiffness) == (vm.bogies, vm.body, vm.contact_stiffness)
    assert again.track == model.track.with_damping_scaled(1.0)
    with pytest.raises(ValueError, match="n_wheels"):  # the bogies carry six wheels
        w.build_model(model, 1.0, 60.0, 3, (2.1, 2.25))


def test_an_app_from_a_model_with_bogies_and_body_keeps_them_and_matches_resonances():
    pytest.importorskip("ipywidgets")

    import symbogie
    from symbogie.model import io

    path = EXAMPLES / "bogie_body.toml"
    model = io.resolve_model(str(path))
    app = w.make_app(w.State.from_model(model), include_candidates=False)
    assert app.controls["n_wheels"].disabled and app.controls["n_wheels"].value == 6
    assert [sl.value for sl in app.controls["spacings"]] == list(model.vehicle.axle_spacing)
    app.controls["damping"].value = 0.5  # a slider move rebuilds the vehicle
    data = app.last
    assert data.model.vehicle.bogies == model.vehicle.bogies
    assert data.model.vehicle.body == model.vehicle.body
    assert data.magnitude.shape[1] == 6
    # the same poles as the resonance analysis of the same model (peaks and suppressed poles)
    res = symbogie.resonances(data.model, undamped=False, fmin=data.state.fmin, fmax=data.state.fmax)
    theirs = np.sort_complex(np.concatenate([res.poles_hz, [s["pole_hz"] for s in res.suppressed]]))
    assert data.poles_hz.shape == theirs.shape
    np.testing.assert_allclose(np.sort_complex(data.poles_hz), theirs, rtol=0, atol=1e-6)


# ----------------------------------------------------------------- wrong types


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: w.build_model(parameter_set=42), "parameter_set"),
        (lambda: w.build_model(n_wheels=2.5), "n_wheels"),
        (lambda: w.build_model(n_wheels="3"), "n_wheels"),
        (lambda: w.build_model(spacings=5.0), "spacings"),
        (lambda: w.build_model(speed="fast"), "speed"),
        (lambda: w.update({"damping_scale": 1.0}), "state"),
        (lambda: w.update(w.State(n_freq=20.5)), "n_freq"),
        (lambda: w.track_poles("printed", [70.0], w.State().model()), "previous_model"),
        (lambda: w.State.from_model("printed"), "model"),
        (lambda: w.damping_slider_to_scale("0.5"), "position"),
    ],
)
def test_wrong_types_raise_input_type_error(call, field):
    from symbogie.model.validate import InputTypeError

    with pytest.raises(InputTypeError, match=field):
        call()


def test_make_app_rejects_a_wrong_initial_state():
    pytest.importorskip("ipywidgets")
    from symbogie.model.validate import InputTypeError

    with pytest.raises(InputTypeError, match="initial"):
        w.make_app({"damping_scale": 1.0})
    with pytest.raises(ValueError, match="speed"):
        w.make_app(w.State(speed=-1.0))


# ----------------------------------------------------------------- resonances are array-like (issue 10)


def test_numpy_asarray_of_resonances_gives_the_frequencies():
    import symbogie

    res = symbogie.resonances(mazilu_gheti(), fmin=40.0, fmax=110.0, undamped=True)
    a = np.asarray(res)
    assert a.dtype.kind == "f" and a.shape == res.frequency_hz.shape
    np.testing.assert_array_equal(a, res.frequency_hz)
    # the undamped resonances of the printed set (model notes sec. 7, an independent computation)
    np.testing.assert_allclose(a, [68.5, 70.1, 71.6], atol=0.06)


def test_update_hands_over_the_curves_before_it_follows_the_poles(nominal, monkeypatch):
    events = []

    def recording(pole_function):  # the poles are followed in one jump (newton) or along the path
        def recorded(*a, **k):
            events.append("poles")
            return pole_function(*a, **k)

        return recorded

    monkeypatch.setattr(widget_state, "follow_poles", recording(widget_state.follow_poles))
    monkeypatch.setattr(widget_state, "newton", recording(widget_state.newton))

    def on_curves(state, frequency_hz, magnitude, ylabel, peaks_hz):
        events.append(("curves", state, frequency_hz, magnitude, ylabel, peaks_hz))

    d = w.update(w.State(damping_scale=0.7), nominal, on_curves=on_curves)
    assert d.how == "followed"
    assert events[0][0] == "curves" and "poles" in events[1:]  # the curves first, then the poles
    assert sum(1 for e in events if e != "poles") == 1
    _, state, f, mag, ylabel, peaks = events[0]
    assert state == d.state and ylabel == d.ylabel
    np.testing.assert_array_equal(f, d.frequency_hz)
    np.testing.assert_array_equal(mag, d.magnitude)
    assert all(np.array_equal(a, b) for a, b in zip(peaks, d.peaks_hz, strict=True))


# ----------------------------------------------------------------- a slider move: one jump, nothing lost


@pytest.mark.parametrize(
    "target",
    [{"damping_scale": 0.0}, {"damping_scale": 2.0}, {"speed": 5.0}, {"speed": 150.0, "damping_scale": 0.3}],
    ids=["undamped", "twice-damped", "slow", "fast-light"],
)
def test_a_large_slider_move_jumps_to_the_poles_of_a_fresh_search(nominal, target, monkeypatch):
    state = w.State(**target)

    def no_path(*a, **k):
        raise AssertionError("followed along the bisected path instead of one jump")

    monkeypatch.setattr(widget_state, "follow_poles", no_path)
    d = w.update(state, nominal)
    assert d.how == "followed"
    # coupled_poles: a search of the rectangle counted by the argument principle, no following
    np.testing.assert_allclose(d.poles_hz, w.fresh_poles(state.model()), rtol=0, atol=1e-7)


def test_jump_poles_refuses_a_move_onto_another_branch_and_the_update_goes_round(nominal):
    state = w.State(spacings=(0.5, 0.5))  # the wheels' modes change completely: no safe single jump
    with pytest.raises(RuntimeError, match="jump_poles"):
        w.jump_poles(state.model(), nominal.poles_hz, nominal.modes)
    d = w.update(state, nominal)
    np.testing.assert_allclose(d.poles_hz, w.fresh_poles(state.model()), rtol=0, atol=1e-7)
    empty, _ = w.jump_poles(state.model(), np.zeros(0, complex), np.zeros((0, 3), complex))
    assert empty.size == 0


def _in_a_loop(body):
    """Run ``body()`` (a coroutine function) in a fresh asyncio loop, as a kernel runs the callbacks."""
    import asyncio

    return asyncio.run(body())


def _marks(app):
    frf_fig, pole_fig = app.figures
    lines = next(m for m in frf_fig.marks if len(np.shape(m.y)) == 2 and np.shape(m.y)[1] == 2000)
    crosses = next(m for m in pole_fig.marks if getattr(m, "marker", None) == "cross")
    return lines, crosses


def test_quick_moves_end_on_the_last_value_with_the_status_line_beside_the_poles():
    pytest.importorskip("bqplot")
    positions = np.linspace(0.88, 0.35, 15)  # a quick drag: a value every 2 ms, faster than an update

    async def body():
        import asyncio

        app = w.make_app(include_candidates=False)
        status = app.children[-1]
        lines, crosses = _marks(app)
        events = []
        crosses.observe(lambda ch: events.append("poles"), names="x")
        status.observe(lambda ch: events.append("status"), names="value")
        for p in positions:
            app.controls["damping"].value = float(p)
            await asyncio.sleep(0.002)
        for _ in range(200):  # until the trailing update for the last value has run
            await asyncio.sleep(0.02)
            if app.last.state.damping_scale == w.damping_slider_to_scale(positions[-1]):
                break
        await asyncio.sleep(0.4)  # and nothing comes after it
        return app, status, lines, crosses, events

    app, status, lines, crosses, events = _in_a_loop(body)
    last = w.State(damping_scale=w.damping_slider_to_scale(positions[-1]))
    assert app.last.state == last
    fresh = w.update(last)  # a fresh computation of the last value, without the slider's history
    np.testing.assert_allclose(lines.y, fresh.magnitude.T, rtol=1e-6)  # float32 on the way to the browser
    np.testing.assert_allclose(crosses.x + 1j * crosses.y, fresh.poles_hz, rtol=1e-6)
    assert all(f"{q.real:.2f}" in status.value and f"{abs(q.imag):.3f}" in status.value for q in fresh.poles_hz)
    # the throttle dropped values (fewer updates than moves), and each update set the status line
    # right after its pole marks: no status line of an earlier state after the figure, none later
    n = events.count("poles")
    assert 1 <= n < len(positions)
    assert events == ["poles", "status"] * n


def test_speed_app_draws_the_slider_speed():
    pytest.importorskip("bqplot")
    from symbogie.analysis.dispersion import critical_speeds, dispersion
    from symbogie.analysis.frf import deflection

    model = mazilu_gheti()
    app = w.speed_app(model)
    assert app.last["speed"] == 800.0 and app.last["damping_scale"] == 0.3
    _, middle, right = app.figures
    curve = next(m for m in middle.marks if np.shape(m.y) == (441,))
    amp = right.marks[0]
    app.controls["speed"].value = 1000.0
    x = np.linspace(-14.0, 8.0, 441)
    np.testing.assert_allclose(curve.y, 1e3 * deflection(model.with_speed(1000.0).with_damping_scaled(0.3), x),
                               rtol=1e-6)  # fmt: skip
    assert "V = 1000 m/s" in app.status.value and "V = 1000 m/s" in middle.title
    # at a speed of the sweep, the amplification of the status line is the sweep's (peak over static peak)
    app.controls["speed"].value = 800.0
    sweep = app.sweeps[0.3]
    k = int(np.argmin(np.abs(sweep.speed - 800.0)))
    assert f"amplification {sweep.amplification[k]:.3f}" in app.status.value
    app.controls["damping"].value = 1.0
    np.testing.assert_allclose(amp.y, app.sweeps[1.0].amplification, rtol=1e-6)
    # the kinematic line f = V q / 2 pi touches the upper branch at the critical speed: its slope
    # is the smallest phase speed / 2 pi of that branch (within the wavenumber grid)
    v_cr = critical_speeds(model.track).lowest
    q, f = w.speed.kinematic_line(v_cr, 6.0, 1e4)
    d = dispersion(model.track, np.linspace(0.05, 6.0, 4000))
    slope_upper = np.min(d.frequency_hz[:, -1] / d.wavenumber)
    assert (f[1] - f[0]) / (q[1] - q[0]) == pytest.approx(slope_upper, rel=1e-4)


def test_speed_app_quick_moves_end_on_the_last_speed_and_the_other_sweeps_are_prefetched():
    pytest.importorskip("bqplot")
    from symbogie.analysis.frf import deflection

    model = mazilu_gheti()
    speeds = [820.0, 860.0, 900.0, 960.0, 1020.0, 1100.0, 1200.0]

    async def body():
        import asyncio

        app = w.speed_app(model)
        for v in speeds:
            app.controls["speed"].value = v
            await asyncio.sleep(0.001)
        for _ in range(400):  # the trailing update, then the two sweeps of the other dampings
            await asyncio.sleep(0.02)
            if app.last["speed"] == speeds[-1] and 0.1 in app.sweeps and 1.0 in app.sweeps:
                break
        return app

    app = _in_a_loop(body)
    curve = next(m for m in app.figures[1].marks if np.shape(m.y) == (441,))
    x = np.linspace(-14.0, 8.0, 441)
    np.testing.assert_allclose(curve.y, 1e3 * deflection(model.with_speed(1200.0).with_damping_scaled(0.3), x),
                               rtol=1e-6)  # fmt: skip
    assert 0.1 in app.sweeps and 1.0 in app.sweeps


def test_speed_app_rejects_bad_starts():
    pytest.importorskip("bqplot")
    from symbogie.model.validate import InputTypeError

    with pytest.raises(InputTypeError, match="model"):
        w.speed_app("paper")
    with pytest.raises(ValueError, match="damping_scale"):
        w.speed_app(mazilu_gheti(), damping_scale=0.5)
    with pytest.raises(ValueError, match="speed"):
        w.speed_app(mazilu_gheti(), speed=2500.0)
    with pytest.raises(ValueError, match="speed"):
        w.speed.kinematic_line(-1.0, 6.0, 1000.0)
