"""The documented valid ranges (docs/limits.md) are honest, and the Python API keeps to them (issue 13).

- At the edge of each range of the model's fields (``symbogie.model.validate.FIELD_RANGES``), at the
  highest valid frequency and the speed limit (:func:`symbogie.numeric.limits.speed_limit`), the fast
  receptance agrees with the mpmath residue reference (:func:`symbogie.analysis.reference.compare`)
  to 1e-10 of ``|G(0)|``, and the coupled FRF at each vehicle range's edge with the mpmath FRF
  (``helpers.frf_mpmath``) to 1e-9 of ``max |dQ|``.
- Requests outside the ranges are refused up front with the field and the range, and nothing the
  project ships lies outside them.
- Hypothesis fuzz of the Python functions the ranges guard: a finite result or a ValueError naming
  the field.
"""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import pytest
from helpers import FUZZ, ROOT, frf_mpmath
from hypothesis import example, given
from hypothesis import strategies as st

import symbogie
from symbogie.model import io, presets
from symbogie.model import validate as v
from symbogie.numeric import limits

PAPER = presets.mazilu_gheti()


# -- public API refusals ----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "call, pattern",
    [
        (lambda: symbogie.receptance(PAPER, [2e4], [0.0]), r"frequency_hz: 20000\.0 Hz is beyond .* f <= 10000 Hz"),
        (lambda: symbogie.receptance(PAPER.track, [50.0], [0.0], speed=1e300), r"speed: 1e\+300 m/s is beyond"),
        (lambda: symbogie.receptance(PAPER.track, [50.0], [0.0], speed=-1e6), r"speed: -1000000\.0 m/s"),
        (lambda: limits.check_model_ranges(PAPER.with_speed(1e4)), r"vehicle\.speed: 10000\.0 m/s is beyond"),
        (lambda: symbogie.resonances(PAPER, fmin=5.0, fmax=1e9), r"fmax: a resonance search over 5-1e\+09 Hz"),
        (lambda: symbogie.resonances(PAPER, fmin=5.0, fmax=2e4, df=1.0), r"fmax: 20000\.0 Hz is beyond"),
        (lambda: v.check_positions_max("x", 1e300), r"x: \|x\| = 1e\+300 m is beyond"),
        (lambda: v.check_roughness_phase("vehicle.speed", 1e-300, 200.0, 4.35), r"vehicle\.speed: V = 1e-300 m/s"),
    ],
)
def test_public_checks_refuse_with_the_range(call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call()


# -- the ranges are honest: the edges against the mpmath reference -------------------------------------------------
def _edge_tracks():
    base = presets.mazilu_gheti_track()

    def rail(track, **kw):
        return replace(track, rail=replace(track.rail, **kw))

    def layer(track, i, **kw):
        s = list(track.support)
        s[i] = replace(s[i], **kw)
        return replace(track, support=tuple(s))

    R = v.FIELD_RANGES
    tim = presets.timoshenko_track()
    out = {}
    for end, k in (("low", 0), ("high", 1)):
        out[f"rail.bending_stiffness {end}"] = rail(base, bending_stiffness=R["rail.bending_stiffness"][k])
        out[f"rail.mass {end}"] = rail(base, mass=R["rail.mass"][k])
        out[f"spring.stiffness {end} (pad)"] = layer(base, 0, stiffness=R["spring.stiffness"][k])
        out[f"spring.stiffness {end} (ballast)"] = layer(base, 2, stiffness=R["spring.stiffness"][k])
        out[f"spring.damping {end}"] = layer(base, 0, damping=R["spring.damping"][k])
        out[f"mass.mass {end}"] = layer(base, 1, mass=R["mass.mass"][k])
        out[f"rail.shear_stiffness {end}"] = rail(tim, shear_stiffness=R["rail.shear_stiffness"][k])
        out[f"rail.axial_force {end}"] = rail(base, axial_force=R["rail.axial_force"][k])
    out["rail.rotary_inertia high"] = rail(tim, rotary_inertia=R["rail.rotary_inertia"][1])
    out["spring.shear_stiffness high"] = layer(base, 0, shear_stiffness=R["spring.shear_stiffness"][1])
    slab = presets.slab_track()
    out["mass.bending_stiffness high"] = layer(slab, 1, bending_stiffness=R["mass.bending_stiffness"][1])
    return out


EDGES = _edge_tracks()


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(EDGES))
def test_receptance_at_the_edges_of_the_ranges_agrees_with_mpmath(name):
    """Each documented range's edge, at the highest valid frequency and the speed limit: 1e-10 of |G(0)|."""
    from symbogie.analysis.reference import compare

    track = EDGES[name]
    limit = limits.speed_limit(track)
    worst = 0.0
    for V, f in ((0.0, v.FREQUENCY_MAX_HZ), (limit, 2000.0), (limit, v.FREQUENCY_MAX_HZ), (-limit, 1.0)):
        for x in (-3.0, 0.0, 3.0):
            try:
                r = compare(track, f, x, speed=V, dps=30, integral=False)
            except ArithmeticError:  # the reference's own root finder needs more digits there
                r = compare(track, f, x, speed=V, dps=50, integral=False)
            worst = max(worst, r["rel_residue"])
    assert worst < 1e-10, worst


# -- the Python API refuses out-of-range requests up front, as the CLI does ------------------------------------------
@pytest.mark.parametrize(
    "call",
    [
        lambda: symbogie.frf(PAPER.with_speed(1e300), [50.0]),
        lambda: symbogie.deflection(PAPER.with_speed(1e6), [0.0]),
        lambda: symbogie.frf(PAPER, [2e4]),
    ],
    ids=["frf V=1e300", "deflection V=1e6", "frf f=2e4"],
)
def test_python_api_refuses_out_of_range_requests_up_front(call):
    try:
        call()
    except ValueError as exc:
        assert "beyond the valid range" in str(exc)
    else:
        raise AssertionError("computed a result outside the documented range instead of refusing")


def _vehicle_edges():
    R = v.FIELD_RANGES
    veh = PAPER.vehicle
    out = {}
    for end, k in (("low", 0), ("high", 1)):
        out[f"vehicle.wheel_mass {end}"] = replace(veh, wheel_mass=R["vehicle.wheel_mass"][k])
        out[f"vehicle.contact_stiffness {end}"] = replace(veh, contact_stiffness=R["vehicle.contact_stiffness"][k])
        out[f"vehicle.axle_spacing {end}"] = replace(veh, axle_spacing=(R["vehicle.axle_spacing"][k],) * 2)
    out["speed at the limit"] = replace(veh, speed=limits.speed_limit(PAPER.track))
    return out


VEHICLE_EDGES = _vehicle_edges()


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(VEHICLE_EDGES))
def test_frf_at_the_edges_of_the_vehicle_ranges_agrees_with_mpmath(name):
    """The coupled FRF at each vehicle range's edge: fast path against A and r built in mpmath, 1e-9 of max |dQ|."""
    model = replace(PAPER, vehicle=VEHICLE_EDGES[name])
    for f in (50.0, 2000.0, v.FREQUENCY_MAX_HZ):
        fast = symbogie.frf(model, [f]).contact_force[0]
        ref = frf_mpmath(model, f)[0]
        assert np.max(np.abs(fast - ref)) < 1e-9 * np.max(np.abs(ref)), (f, fast, ref)


def test_every_shipped_model_lies_inside_the_ranges():
    """The ranges refuse nothing the project ships: presets, example files, preset tracks under the paper's bogie."""
    models = {name: io.resolve_model(name) for name in io.PRESETS}
    for path in sorted((ROOT / "examples").glob("*.toml")):
        try:
            models[path.name] = io.load_model(path)
        except ValueError:  # not a model file (a study file for `symbogie sweep`)
            assert "study" in path.read_text() or "[rail]" not in path.read_text(), path
    for name in ("thompson_track", "one_layer", "three_layer", "timoshenko_track", "slab_track"):
        models[name] = replace(PAPER, track=getattr(presets, name)())
    assert len(models) >= 12
    for name, model in models.items():
        assert limits.check_model_ranges(model) is model, name


# -- fuzz: the Python functions the ranges guard -----------------------------------------------------------------
ODD = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 1e300, 5e-324, 1e4, 2e4, 2599.0, 2600.0]),
    st.integers(-(10**30), 10**30),
    st.text(max_size=5),
    st.none(),
    st.booleans(),
    st.complex_numbers(max_magnitude=1e3),
)
ARRAYS = st.one_of(ODD, st.lists(ODD, max_size=6), st.lists(st.lists(st.floats(0, 100), max_size=3), max_size=3))


@FUZZ
@given(f=ARRAYS, x=ARRAYS, speed=st.one_of(st.none(), ODD))
@example(f=[50.0], x=[0.0], speed=1e300)
@example(f=[2e4], x=[0.0], speed=60.0)
@example(f=[1e4], x=[-1e4, 1e4], speed=-2599.0)
def test_fuzzed_receptance_gives_finite_values_or_a_value_error(f, x, speed):
    try:
        G = symbogie.receptance(PAPER, f, x, speed=speed)
    except (ValueError, TypeError) as exc:
        assert re.match(r"[\w.\[\]-]+: ", str(exc)), exc  # names the field first
        return
    assert np.all(np.isfinite(G))


DICTS = st.recursive(
    ODD | st.lists(ODD, max_size=3),
    lambda inner: st.dictionaries(st.sampled_from(["rail", "support", "vehicle", "kind", "mass", "speed", "x"]), inner)
    | st.lists(inner, max_size=3),
    max_leaves=12,
)


@FUZZ
@given(data=DICTS)
def test_fuzzed_model_dicts_give_a_model_or_a_value_error(data):
    try:
        model = io.model_from_dict(data)
    except (ValueError, TypeError) as exc:
        assert str(exc)
        return
    assert model.vehicle.n_wheels >= 1
