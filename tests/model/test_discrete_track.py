"""A track on discrete supports as data: spacing, per-support values, smeared and discrete forms, model files."""

from __future__ import annotations

import math

import pytest

from symbogie import Mass, Rail, Spring, Track, presets
from symbogie.model.io import dumps, loads, model_from_dict, model_to_dict

RAIL = Rail(6.42e6, 60.0)
CHAIN = (Spring(180e6, 18e3, name="pad"), Mass(150.0, name="sleeper"), Spring(60e6, 48e3, name="ballast"))


def test_smeared_divides_every_support_value_by_the_spacing_and_discrete_multiplies_back():
    d = 0.65
    t = Track(RAIL, CHAIN, spacing=d)
    s = t.smeared()
    assert s.spacing is None and not s.is_discrete and t.is_discrete
    assert s.support[0].stiffness == pytest.approx(180e6 / d, rel=1e-15)
    assert s.support[0].damping == pytest.approx(18e3 / d, rel=1e-15)
    assert s.support[1].mass == pytest.approx(150.0 / d, rel=1e-15)
    assert s.support[2].stiffness == pytest.approx(60e6 / d, rel=1e-15)
    back = s.discrete(d)
    for a, b in zip(back.parameter_values(), t.parameter_values(), strict=True):
        assert a == pytest.approx(b, rel=4e-16)
    assert back.spacing == d and back.rail == t.rail


@pytest.mark.parametrize("spacing", [0.0, -0.6, math.inf, math.nan])
def test_a_spacing_must_be_finite_and_positive(spacing):
    with pytest.raises(ValueError, match=r"^spacing: must be"):
        Track(RAIL, CHAIN, spacing=spacing)


def test_a_spacing_of_the_wrong_type_is_both_a_type_and_a_value_error():
    with pytest.raises(TypeError, match=r"^spacing: expected a number"):
        Track(RAIL, CHAIN, spacing="0.6")


def test_a_discrete_chain_refuses_beam_layers_and_pasternak_shear():
    with pytest.raises(ValueError, match=r"support\[1\]\.bending_stiffness: a beam layer .*spacing = 0\.6 m"):
        Track(RAIL, (Spring(1e8), Mass(100.0, bending_stiffness=1e6), Spring(1e8)), spacing=0.6)
    with pytest.raises(ValueError, match=r"support\[0\]\.shear_stiffness: a Pasternak"):
        Track(RAIL, (Spring(1e8, shear_stiffness=1e5),), spacing=0.6)
    with pytest.raises(ValueError, match=r"support\[2\]\.shear_stiffness"):
        Track(RAIL, (Spring(1e8), Mass(10.0), Spring(1e8, shear_stiffness=3.0)), spacing=0.6).smeared()
    with pytest.raises(ValueError, match=r"support\[2\]\.shear_stiffness"):
        Track(RAIL, (Spring(1e8), Mass(10.0), Spring(1e8, shear_stiffness=3.0))).discrete(0.6)


def test_smeared_and_discrete_refuse_a_track_already_of_that_kind():
    with pytest.raises(ValueError, match=r"^spacing: smeared\(\) needs a track on discrete supports"):
        Track(RAIL, CHAIN).smeared()
    with pytest.raises(ValueError, match=r"^spacing: discrete\(\) needs a continuous track"):
        Track(RAIL, CHAIN, spacing=0.6).discrete(0.5)


@pytest.mark.parametrize("eta", [-0.01, math.nan])
def test_the_rail_loss_factor_is_finite_and_nonnegative(eta):
    with pytest.raises(ValueError, match=r"^rail\.loss_factor: must"):
        Rail(6.42e6, 60.0, loss_factor=eta)


def test_damping_scale_scales_the_loss_factor_and_undamped_counts_it():
    t = Track(Rail(6.42e6, 60.0, loss_factor=0.02), CHAIN, spacing=0.6)
    assert not t.undamped
    half = t.with_damping_scaled(0.5)
    assert half.rail.loss_factor == pytest.approx(0.01, rel=1e-15)
    assert half.support[0].damping == pytest.approx(9e3, rel=1e-15)
    assert t.with_damping_scaled(0.0).undamped


def test_a_continuous_analysis_refuses_a_discrete_track_or_a_rail_loss_factor():
    from symbogie.numeric.receptance import receptance  # the continuous analysis (symbogie.receptance dispatches)

    with pytest.raises(ValueError, match=r"^track\.spacing: this analysis of a continuously supported track"):
        receptance(Track(RAIL, CHAIN, spacing=0.6), [10.0], [0.0], speed=0.0)
    with pytest.raises(ValueError, match=r"^rail\.loss_factor: a rail loss factor"):
        receptance(Track(Rail(6.42e6, 60.0, loss_factor=0.01), CHAIN), [10.0], [0.0], speed=0.0)


def test_the_model_file_holds_the_spacing_in_a_track_table_and_says_per_support():
    m = presets.ballasted_sleepers()
    text = dumps(m)
    assert "[track]\nspacing = 0.6" in text
    assert "stiffness = 180000000.0  # [N/m] per support" in text
    assert "mass = 150.0  # [kg] per support" in text
    assert "loss_factor = 0.02" in text
    assert loads(text) == m
    d = model_to_dict(m)
    d["track"] = {"spacing": 0.0}
    with pytest.raises(ValueError, match=r"^spacing: must be > 0, got 0.0"):
        model_from_dict(d)
    d["track"] = {"spaceing": 0.6}
    with pytest.raises(ValueError, match=r"^track\.spaceing: unknown key; did you mean 'spacing'"):
        model_from_dict(d)


def test_the_ballasted_sleepers_preset_is_the_thompson_track_per_support():
    t = presets.ballasted_sleepers_track()
    ref = presets.thompson_track()
    s = t.smeared()
    for a, b in zip(s.support, ref.support, strict=True):
        if isinstance(a, Spring):
            assert a.stiffness == pytest.approx(b.stiffness, rel=1e-14)
            assert a.damping == pytest.approx(b.damping, rel=1e-14)
        else:
            assert a.mass == pytest.approx(b.mass, rel=1e-14)
    assert t.rail.bending_stiffness == ref.rail.bending_stiffness and t.rail.mass == ref.rail.mass
    assert t.spacing == 0.6 and t.rail.kind == "timoshenko"
