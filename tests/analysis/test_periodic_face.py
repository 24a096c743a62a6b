"""The public face on discrete supports: symbogie.receptance/dispersion/frf/resonances dispatch on
``track.spacing``, every continuous-only analysis refuses a discrete track, bad input is refused by name.

The periodic numbers themselves are checked against independent references in the other
tests/analysis/test_periodic_*.py; here the dispatch (the same arrays as the periodic functions), the
continuous path (bit-identical to the continuous functions) and two independent physics checks of
what the face returns (reciprocity of G(x, x0), the Euler-Bernoulli pinned-pinned closed form, the
stop bands against the decay of the Floquet waves).
"""

import math

import numpy as np
import pytest

import symbogie
from symbogie import Mass, Rail, Spring, Track, periodic, presets
from symbogie.analysis.dispersion import dispersion as continuous_dispersion
from symbogie.analysis.frf import frf as continuous_frf
from symbogie.numeric.receptance import receptance as continuous_receptance

EB = Rail(6.42e6, 60.0, loss_factor=0.02)
CHAIN = [Spring(180e6, 18e3, name="pad"), Mass(150.0, name="sleeper"), Spring(60e6, 48e3, name="ballast")]
SLEEPERS = Track(EB, CHAIN, spacing=0.6)
MODEL = presets.ballasted_sleepers()
PAPER = presets.mazilu_gheti()


# -- dispatch -----------------------------------------------------------------------------------
def test_receptance_of_a_discrete_track_is_the_stationary_one_and_reciprocal():
    f, x = np.array([80.0, 950.0]), np.array([0.0, 0.3, 1.7])
    G = symbogie.receptance(SLEEPERS, f, x, load_position=0.3)
    ref = periodic.receptance(SLEEPERS, f, x, load_position=0.3)
    assert isinstance(G, symbogie.StationaryReceptance) and G.load_position == 0.3
    np.testing.assert_array_equal(np.asarray(G), np.asarray(ref))
    # reciprocity G(x, x0) = G(x0, x): an independent property of the closed form (eq-stationary)
    for j, xj in enumerate(x):
        back = symbogie.receptance(SLEEPERS, f, [0.3], load_position=float(xj))
        np.testing.assert_allclose(np.asarray(back)[:, 0], np.asarray(G)[:, j], rtol=1e-9, atol=0)
    # a Model's own speed is not used: the receptance at rest; a moving load is refused by name
    np.testing.assert_array_equal(np.asarray(symbogie.receptance(MODEL, f, x)),
                                  np.asarray(periodic.receptance(MODEL.track, f, x)))
    with pytest.raises(ValueError, match=r"^speed: the receptance of a track on discrete supports is stationary"):
        symbogie.receptance(SLEEPERS, f, x, speed=30.0)


def test_receptance_of_a_continuous_track_is_unchanged_and_load_position_shifts_x():
    f, x = np.array([0.0, 45.0, 300.0]), np.array([-2.0, 0.0, 1.25])
    a = symbogie.receptance(PAPER, f, x)
    b = continuous_receptance(PAPER, f, x)
    np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    assert a.x is not None and np.array_equal(a.x, x)
    shifted = symbogie.receptance(PAPER, f, x, load_position=0.75)
    np.testing.assert_array_equal(np.asarray(shifted), np.asarray(continuous_receptance(PAPER, f, x - 0.75)))
    np.testing.assert_array_equal(shifted.x, x - 0.75)  # relative to the load, as Receptance defines x
    with pytest.raises(ValueError, match=r"^load_position: must be finite"):
        symbogie.receptance(PAPER, f, x, load_position=math.inf)


def test_dispersion_of_a_discrete_track_pinned_pinned_closed_form_and_stop_bands():
    bare = SLEEPERS.with_damping_scaled(0.0)  # undamped: the stop bands are sharp
    f = np.array([50.0, 500.0, 1500.0])
    r = symbogie.dispersion(bare, frequency_hz=f)
    assert isinstance(r, symbogie.FloquetDispersion)
    d = 0.6
    closed = math.pi / (2.0 * d * d) * math.sqrt(6.42e6 / 60.0)  # EB rail, no axial force: (pi/2d^2) sqrt(EI/m)
    assert r.pinned_pinned_hz == pytest.approx(closed, rel=1e-12)
    bands = r.stop_bands_hz
    assert bands and bands[-1][1] == pytest.approx(1500.0)
    assert any(lo == pytest.approx(closed, rel=1e-9) for lo, _ in bands)  # the pinned-pinned band opens at f_pp
    # inside each band every Floquet wave decays; between two bands one propagates (decay 0)
    inside = np.array([0.5 * (lo + hi) for lo, hi in bands if hi > lo * 1.001])
    between = np.array([0.5 * (bands[i][1] + bands[i + 1][0]) for i in range(len(bands) - 1)])
    assert symbogie.dispersion(bare, frequency_hz=inside).decay.min() > 1e-6
    assert np.abs(symbogie.dispersion(bare, frequency_hz=between).decay).min(axis=1).max() < 1e-9


def test_dispersion_takes_the_grid_of_its_track():
    q = np.linspace(0.1, 3.0, 5)
    np.testing.assert_array_equal(symbogie.dispersion(PAPER.track, q).frequency_hz,
                                  continuous_dispersion(PAPER.track, q).frequency_hz)
    with pytest.raises(ValueError, match=r"^wavenumber: a track on discrete supports .* give frequency_hz"):
        symbogie.dispersion(SLEEPERS, q)
    with pytest.raises(ValueError, match=r"^frequency_hz: a continuous track's branches are computed per wavenumber"):
        symbogie.dispersion(PAPER.track, frequency_hz=[100.0])
    with pytest.raises(ValueError, match=r"^frequency_hz: required"):
        symbogie.dispersion(SLEEPERS)


def test_frf_of_a_discrete_model_has_sidebands_and_the_continuous_one_is_unchanged():
    f = np.array([20.0, 110.0])
    r = symbogie.frf(MODEL, f, load_position=0.3, harmonics=2)
    assert isinstance(r, symbogie.PeriodicFRF)
    ref = periodic.frf(MODEL, f, 0.3, harmonics=2)
    np.testing.assert_array_equal(r.contact_force, ref.contact_force)
    assert list(r.sidebands.harmonics) == [-2, -1, 0, 1, 2]
    np.testing.assert_array_equal(r.sidebands.contact_force[:, :, 2], r.contact_force)  # n = 0 is the FRF's own
    fc = np.array([0.0, 12.5, 68.5])
    c = symbogie.frf(PAPER, fc, load_position=4.2)  # a continuous track: the position does not matter
    ref_c = continuous_frf(PAPER, fc)
    for q in ("contact_force", "wheel", "rail"):
        np.testing.assert_array_equal(getattr(c, q), getattr(ref_c, q))
    with pytest.raises(ValueError, match=r"^harmonics: only a track on discrete supports"):
        symbogie.frf(PAPER, fc, harmonics=3)


def test_resonances_of_a_discrete_model_are_refused_with_the_reason():
    with pytest.raises(ValueError, match=r"track\.spacing: resonances are not defined .* periodic in time"):
        symbogie.resonances(MODEL)


# -- the continuous-only analyses refuse a discrete track ----------------------------------------
def _sweep_study(tmp_path):
    from symbogie.model.io import save_model
    from symbogie.sweep.study import load_study

    save_model(MODEL, tmp_path / "sleepers.toml")
    (tmp_path / "study.toml").write_text('model = "sleepers.toml"\n[vary]\nparameter = "support[0].stiffness"\n'
                                         'values = [1e8, 2e8]\n[outputs]\nfrf = { fmin = 1, fmax = 10, n = 3 }\n')
    return load_study(tmp_path / "study.toml")


REFUSING = {
    "deflection": lambda tmp: symbogie.deflection(MODEL, [0.0]),
    "critical_speeds": lambda tmp: symbogie.critical_speeds(MODEL.track),
    "speed_sweep": lambda tmp: symbogie.speed_sweep(MODEL, [10.0, 20.0], resonances=False),
    "damping_study": lambda tmp: symbogie.damping_study(MODEL),
    "continuous dispersion": lambda tmp: continuous_dispersion(MODEL.track, [1.0]),
    "audit scan": lambda tmp: __import__("symbogie.analysis.audit", fromlist=["scan"]).scan("support[0].stiffness",
                                                                                           base=MODEL),
    "sweep study": _sweep_study,
}


@pytest.mark.parametrize("name", sorted(REFUSING))
def test_a_continuous_analysis_refuses_a_discrete_track_naming_spacing_and_smeared(name, tmp_path):
    with pytest.raises(ValueError, match=r"track\.spacing: .*cannot take a track on discrete supports "
                                         r"\(spacing = 0\.6 m, values per support\); use track\.smeared\(\)"):
        REFUSING[name](tmp_path)


# -- bad input, named ---------------------------------------------------------------------------
@pytest.mark.parametrize("spacing", [0.0, -0.6, math.inf, math.nan])
def test_a_spacing_must_be_finite_and_positive(spacing):
    with pytest.raises(ValueError, match=r"^spacing: must be"):
        Track(EB, CHAIN, spacing=spacing)


def test_a_discrete_chain_refuses_a_beam_layer():
    with pytest.raises(ValueError, match=r"^support\[1\]\.bending_stiffness: a beam layer .* discrete"):
        Track(EB, [Spring(180e6, 18e3), Mass(150.0, bending_stiffness=1e7), Spring(60e6, 48e3)], spacing=0.6)


@pytest.mark.parametrize("call, field", [
    (lambda: symbogie.receptance(SLEEPERS, [100.0], [0.0], load_position=math.nan), "load_position"),
    (lambda: symbogie.frf(MODEL, [100.0], load_position=math.inf), "load_position"),
    (lambda: symbogie.frf(MODEL, [100.0], harmonics=periodic.MAX_HARMONICS + 1), "harmonics"),
    (lambda: periodic.moving_receptance(SLEEPERS, [100.0], 30.0, harmonics=-1), "harmonics"),
    (lambda: periodic.sleeper_passing(MODEL, harmonics=0), "harmonics"),
    (lambda: symbogie.frf(MODEL.with_speed(1e5), [100.0]), "vehicle.speed"),
    (lambda: symbogie.frf(MODEL.with_speed(0.0), [100.0]), "vehicle.speed"),
    (lambda: periodic.moving_receptance(SLEEPERS, [100.0], -1.0), "speed"),
])
def test_bad_input_on_discrete_supports_is_refused_naming_the_field(call, field):
    with pytest.raises(ValueError, match=rf"^{field.replace('.', '[.]')}: "):
        call()


def test_a_variant_of_your_own_is_continuous_and_the_periodic_analyses_say_so():
    import sympy as sp

    from symbogie.model.validate import InputTypeError
    from symbogie.symbolic import custom
    from symbogie.symbolic.derivation import t, xp

    EI, m, k, c = sp.symbols("EI m1 k1 c1", positive=True)
    w = sp.Function("w")
    W = w(xp, t)
    own = custom.custom_track([EI * sp.diff(W, xp, 4) + m * sp.diff(W, t, 2) + k * W + c * sp.diff(W, t)], [w],
                              {EI: 6.42e6, m: 60.0, k: 400e6, c: 3e4}, name="own rail")
    with pytest.raises(InputTypeError, match=r"^track: a track variant of your own \('own rail', a CustomTrack\) "
                                             r"is continuously supported"):
        periodic.moving_receptance(own, [100.0], 30.0)
    # the public face takes it as the continuous track it is: the receptance of a load at x0 is G(x - x0)
    np.testing.assert_array_equal(np.asarray(symbogie.receptance(own, [100.0], [0.5], speed=0.0, load_position=0.5)),
                                  np.asarray(continuous_receptance(own, [100.0], [0.0], speed=0.0)))
