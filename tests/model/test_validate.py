"""Bad input: ValueError naming the field and its value (issue #2)."""

import math

import numpy as np
import pytest

from symbogie import Mass, Model, Rail, Spring, Track, Vehicle, presets, receptance


@pytest.mark.parametrize(
    "build, field, value",
    [
        (lambda: Rail(-1.0, 60.0), "rail.bending_stiffness", "-1.0"),
        (lambda: Rail(0.0, 60.0), "rail.bending_stiffness", "0.0"),
        (lambda: Rail(math.inf, 60.0), "rail.bending_stiffness", "inf"),
        (lambda: Rail(6e6, math.nan), "rail.mass", "nan"),
        (lambda: Rail(6e6, "60"), "rail.mass", "'60'"),
        (lambda: Spring(0.0), "stiffness", "0.0"),
        (lambda: Spring(1e8, -5.0), "damping", "-5.0"),
        (lambda: Spring(1e8, math.inf), "damping", "inf"),
        (lambda: Mass(-129.0), "mass", "-129.0"),
        (lambda: Mass(True), "mass", "True"),
    ],
)
def test_bad_parameters(build, field, value):
    with pytest.raises(ValueError) as err:
        build()
    msg = str(err.value)
    assert msg.startswith(field + ":") and value in msg


RAIL = Rail(6.42e6, 60.0)


@pytest.mark.parametrize(
    "layers, field",
    [
        ([], "support"),
        ([Mass(100.0)], r"support[0].kind"),
        ([Spring(1e8), Spring(1e8)], r"support[1].kind"),
        ([Spring(1e8), Mass(100.0)], r"support[1].kind"),
        ([Spring(1e8), "ballast"], r"support[1]"),
        (None, "support"),
    ],
)
def test_bad_chains(layers, field):
    with pytest.raises(ValueError) as err:
        Track(RAIL, layers)
    assert str(err.value).startswith(field)


def test_track_needs_a_rail():
    with pytest.raises(ValueError, match="^rail:"):
        Track("rail", [Spring(1e8)])


def test_damped_and_undamped_values_are_accepted():
    t = Track(RAIL, [Spring(1e8, 0.0)])
    assert t.undamped and t.topology == "S"


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"frequency_hz": [10.0, -1.0]}, "frequency_hz"),
        ({"frequency_hz": [np.nan]}, "frequency_hz"),
        ({"frequency_hz": [np.inf]}, "frequency_hz"),
        ({"frequency_hz": "ten"}, "frequency_hz"),
        ({"frequency_hz": [[1.0, 2.0]]}, "frequency_hz"),
        ({"x": [0.0, np.inf]}, "x"),
        ({"x": [np.nan]}, "x"),
        ({"speed": np.nan}, "speed"),
        ({"speed": np.inf}, "speed"),
    ],
)
def test_bad_receptance_arguments(kwargs, field):
    args = {"frequency_hz": [10.0], "x": [0.0], "speed": 10.0, **kwargs}
    with pytest.raises(ValueError) as err:
        receptance(presets.mazilu_gheti_track(), **args)
    assert str(err.value).startswith(field + ":")


def test_track_receptance_needs_a_speed():
    with pytest.raises(ValueError, match="^speed:"):
        receptance(presets.mazilu_gheti_track(), [10.0], [0.0])


def test_model_receptance_uses_vehicle_speed():
    m = presets.mazilu_gheti()
    a = receptance(m, [30.0], [1.0])
    b = receptance(m.track, [30.0], [1.0], speed=m.speed)
    assert np.array_equal(a, b)
    with pytest.raises(ValueError, match="^model:"):
        receptance("track", [10.0], [0.0], speed=1.0)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"speed": math.nan}, "vehicle.speed"),
        ({"wheel_mass": 0.0}, "vehicle.wheel_mass"),
        ({"wheel_mass": [1000.0, -1.0, 1000.0]}, "vehicle.wheel_mass[1]"),
        ({"wheel_mass": [1000.0, 1000.0]}, "vehicle.wheel_mass"),
        ({"static_load": -1.0}, "vehicle.static_load"),
        ({"static_load": [1.0] * 4}, "vehicle.static_load"),
        ({"axle_spacing": [2.1, 0.0]}, "vehicle.axle_spacing[1]"),
        ({"axle_spacing": 2.1}, "vehicle.axle_spacing"),
        ({"contact_stiffness": -1.5e9}, "vehicle.contact_stiffness"),
    ],
)
def test_bad_vehicle(kwargs, field):
    base = {"speed": 60.0, "wheel_mass": 1000.0, "axle_spacing": [2.1, 2.25], "static_load": 1e5,
            "contact_stiffness": 1.5e9}
    with pytest.raises(ValueError) as err:
        Vehicle(**{**base, **kwargs})
    assert str(err.value).startswith(field + ":")


def test_model_types():
    with pytest.raises(ValueError, match="^track:"):
        Model("t", Vehicle(60.0))
    with pytest.raises(ValueError, match="^vehicle:"):
        Model(presets.mazilu_gheti_track(), "v")
