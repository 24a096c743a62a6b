"""symbogie.analysis.poles: following poles from known ones gives the poles a fresh search finds.

The reference is :func:`symbogie.analysis.pole_search.coupled_poles` (a search of the
complex plane from scratch, counted by the argument principle), and for one wheel the
half-power width of the FRF peak, a physical property independent of any pole code:
a pole ``f_r + i g`` [Hz] gives a peak of half-power half-width ``g``.
"""

import math

import numpy as np
import pytest

from symbogie.analysis import poles
from symbogie.analysis.frf import frf
from symbogie.analysis.pole_search import coupled_poles
from symbogie.model import presets


@pytest.fixture(scope="module")
def printed():
    return presets.mazilu_gheti()


def test_following_the_damping_from_zero_finds_the_searched_poles(printed):
    start = coupled_poles(printed.with_damping_scaled(0.0), 40.0, 110.0)
    p, x = poles.follow_poles(lambda t: printed.with_damping_scaled(t), start)
    # Newton steps below 1e-9 |p| Hz at both ends: agreement far better than 1e-7 Hz
    np.testing.assert_allclose(np.sort_complex(p), coupled_poles(printed, 40.0, 110.0), atol=1e-7)
    assert x.shape == (3, 3)
    np.testing.assert_allclose(np.linalg.norm(x, axis=1), 1.0, rtol=1e-12)


def test_following_between_two_models_by_interpolation(printed):
    a, b = printed, printed.with_speed(90.0)
    p, _ = poles.follow_poles((a, b), coupled_poles(a, 40.0, 110.0))
    np.testing.assert_allclose(np.sort_complex(p), coupled_poles(b, 40.0, 110.0), atol=1e-7)


def test_single_wheel_pole_gives_the_half_power_width(printed):
    from dataclasses import replace

    one = replace(printed, vehicle=replace(printed.vehicle, axle_spacing=())).with_damping_scaled(0.2)
    (p,) = coupled_poles(one, 60.0, 80.0)
    (q,), _, ok = poles.newton(one, [p + 0.05 + 0.05j])  # a nearby start converges to it
    assert ok.all() and abs(q - p) < 1e-7
    f = np.linspace(60.0, 80.0, 20001)
    a = np.abs(frf(one, f).contact_force[:, 0])
    above = f[a >= a.max() / math.sqrt(2.0)]
    assert 0.5 * (above.max() - above.min()) == pytest.approx(q.imag, rel=0.05)


def test_interpolate_models_mixes_numbers_and_rejects_other_differences(printed):
    mid = poles.interpolate_models(printed, printed.with_speed(80.0), 0.25)
    assert mid.speed == pytest.approx(65.0, rel=1e-15)
    assert mid.track == printed.track
    assert poles.interpolate_models(printed, printed.with_speed(80.0), 0.0) is printed
    one_layer = printed.__class__(presets.one_layer(), printed.vehicle)
    with pytest.raises(ValueError, match="model"):
        poles.interpolate_models(printed, one_layer, 0.5)


def test_bad_arguments_name_the_field(printed):
    with pytest.raises(ValueError, match="model"):
        poles.newton("model", [70.0])
    with pytest.raises(ValueError, match="branch"):
        poles.newton(printed, [70.0, 71.0], branch=[0])
    with pytest.raises(ValueError, match="modes"):
        poles.newton(printed, [70.0], modes=np.ones((1, 2)))
    with pytest.raises(ValueError, match="path"):
        poles.follow_poles(42, [70.0])


def test_following_fails_loudly_where_it_cannot_converge(printed):
    # a start nowhere near a pole at a finest subdivision of 1: Newton cannot meet the step rule
    with pytest.raises(RuntimeError, match="pole following"):
        poles.follow_poles((printed, printed.with_speed(61.0)), [120.0 + 30.0j], max_depth=0)
