"""Closed forms of model notes sec. 7 against the residue-form receptance (relative error <= 1e-9)."""

import numpy as np
import pytest
from helpers import hetenyi

from symbogie import Mass, Rail, Spring, Track, presets, receptance

RTOL = 1e-9  # closed forms are exact; the kernel is good to ~1e-15


def test_hetenyi_static_two_layers():
    t = presets.mazilu_gheti_track()
    xs = np.linspace(-6, 6, 25)
    exact = hetenyi(t, xs)
    got = receptance(t, 0.0, xs, speed=0.0)[0]
    assert abs(got[12] - exact[12]) / exact[12] <= RTOL
    assert np.max(np.abs(got - exact)) / exact[12] <= RTOL
    assert got[12].real == pytest.approx(4.1764e-9, rel=1e-4)  # the notes' printed value


@pytest.mark.parametrize("alpha", [0.0, 0.3, 0.7, 0.95])
def test_kenney_undamped_moving_constant_load(alpha):
    EI, m, k = 6.42e6, 60.0, 400e6
    t = Track(Rail(EI, m), [Spring(k, 0.0)])
    v_cr = (4 * k * EI / m**2) ** 0.25
    lam = (k / (4 * EI)) ** 0.25
    exact = lam / (2 * k) / np.sqrt(1 - alpha**2)
    got = receptance(t, 0.0, 0.0, speed=alpha * v_cr)[0, 0]
    assert abs(got - exact) / exact <= RTOL


@pytest.mark.parametrize(
    "frequency, mobility",
    [(20.0, 1.1289943244424486e-6), (403.682455, 1.4605552622709663e-5), (3000.0, 2.3951641710563697e-6)],
)
def test_thompson_stationary_mobility_two_layers(frequency, mobility):
    t = presets.thompson_track()
    Y = 2 * np.pi * frequency * abs(receptance(t, frequency, 0.0, speed=0.0)[0, 0])
    assert abs(Y - mobility) / mobility <= RTOL


def test_thompson_stationary_mobility_pad_only():
    th = presets.thompson_track()
    t = Track(th.rail, [th.support[0]])
    Y = 2 * np.pi * 20.0 * abs(receptance(t, 20.0, 0.0, speed=0.0)[0, 0])
    assert abs(Y - 3.887043010570021e-7) / 3.887043010570021e-7 <= RTOL


def test_hetenyi_three_layers_static():
    """Springs in series: the static three-layer track is a beam on k_eq = 1/sum(1/kj)."""
    t = presets.three_layer()
    got = receptance(t, 0.0, [0.0, 1.0], speed=0.0)[0]
    exact0, exact1 = hetenyi(t, [0.0, 1.0])
    assert abs(got[0] - exact0) / exact0 <= RTOL
    assert abs(got[1] - exact1) / exact0 <= RTOL
    assert isinstance(t.support[1], Mass)
