"""Every analysis returns a result of one family (issue 14), checked over all of them at once.

For each public analysis: ``to_dict()`` is plain JSON (``json.dumps(..., allow_nan=False)`` of
finite results), complex numbers appear only as ``[re, im]`` pairs (never ``{"real", "imag"}``
or strings), grids are arrays (never ``[start, stop, n]`` triples where an array belongs), and
``plot()`` returns the matplotlib axes with both axes labelled and a unit in brackets. A new
analysis that returns a bare array or a result without these methods fails here.

The results on the family's base (:mod:`symbogie.results`: every type but the time domain's,
which joins it separately) are also checked for the base's contract: ``to_dict()`` is built
from the declared fields in their order, carries a ``units`` table, and every number in it has
its unit (in the key's name or in the table); an array result is a NumPy array of its values
(one array-like protocol), a record is not an array; and every type is exported from
``symbogie``.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import symbogie
from symbogie import presets

UNIT = re.compile(r"\[[^\]]*\]")
PAPER = presets.mazilu_gheti()
ONE = presets.one_layer() if hasattr(presets, "one_layer") else None


def _simulate():
    from symbogie.timedomain import simulate

    return simulate(PAPER, duration=0.01)


def _frf_estimate():
    from symbogie.timedomain import frf_estimate

    return frf_estimate(PAPER, [100.0], settle=0.05, window=0.05)


RESULTS = {
    "frf": lambda: symbogie.frf(PAPER, np.linspace(20.0, 120.0, 41)),
    "resonances_damped": lambda: symbogie.resonances(PAPER, False, fmin=40.0, fmax=110.0),
    "receptance": lambda: symbogie.receptance(PAPER, [50.0, 500.0], [-1.0, 0.0, 1.0]),
    "deflection": lambda: symbogie.deflection(PAPER, np.linspace(-8.0, 4.0, 25)),
    "resonances": lambda: symbogie.resonances(PAPER, fmin=40.0, fmax=110.0, undamped=True),
    "coupled_poles": lambda: symbogie.analysis.pole_search.coupled_poles(PAPER, 40.0, 110.0),
    "damping_study": lambda: symbogie.damping_study(PAPER, [0.0, 1.0], fmin=40.0, fmax=110.0, n_freq=200),
    "dispersion": lambda: symbogie.dispersion(PAPER.track, np.linspace(0.0, 3.0, 31)),
    "critical_speeds": lambda: symbogie.critical_speeds(PAPER.track),
    "speed_sweep": lambda: symbogie.speed_sweep(PAPER, [0.0, 100.0, 200.0], resonances=False),
    "simulate": _simulate,
    "frf_estimate": _frf_estimate,
}


@pytest.fixture(scope="module", params=sorted(RESULTS))
def result(request):
    return request.param, RESULTS[request.param]()


def _walk(obj, path="$"):
    if isinstance(obj, dict):
        assert not ({"real", "imag"} <= set(obj)), f"{path}: a complex number as {{real, imag}}"
        for k, v in obj.items():
            assert isinstance(k, str), f"{path}: key {k!r} is not a string"
            yield from _walk(v, f"{path}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _walk(v, f"{path}[{i}]")
    else:
        assert obj is None or isinstance(obj, (bool, int, float, str)), f"{path}: {type(obj).__name__}"
        assert not (isinstance(obj, str) and re.fullmatch(r"\(?[-+0-9.e]+[-+][0-9.e]+j\)?", obj)), (
            f"{path}: a complex number as a string {obj!r}"
        )
        yield path, obj


def test_to_dict_is_plain_json_with_one_complex_encoding(result):
    name, r = result
    assert hasattr(r, "to_dict"), f"{name}: returns {type(r).__name__} without to_dict()"
    d = r.to_dict()
    text = json.dumps(d, allow_nan=False)  # finite results: no NaN, no inf, nothing Python-only
    assert json.loads(text) == d
    leaves = list(_walk(d))
    assert leaves, f"{name}: empty to_dict()"


def test_grids_are_arrays_not_start_stop_count(result):
    name, r = result
    for key, value in r.to_dict().items():
        if key.endswith("_hz") or key.endswith("_m") or key in ("frequency", "wavenumber"):
            if isinstance(value, list) and len(value) == 3 and key.startswith(("frequency", "x", "grid")):
                assert not (isinstance(value[2], int) and value[2] > 3), f"{name}.{key} = {value}: a [start, stop, n]"


def test_plot_returns_axes_with_labels_and_units(result):
    import matplotlib

    matplotlib.use("Agg")

    name, r = result
    assert hasattr(r, "plot"), f"{name}: returns {type(r).__name__} without plot()"
    out = r.plot()
    axes = out if isinstance(out, (list, tuple, np.ndarray)) else [out]
    axes = list(np.ravel(axes))
    assert axes and all(isinstance(a, matplotlib.axes.Axes) for a in axes), f"{name}: plot() returned {out!r}"
    for a in axes:
        assert UNIT.search(a.get_xlabel()), f"{name}: x label {a.get_xlabel()!r} has no [unit]"
        assert UNIT.search(a.get_ylabel()), f"{name}: y label {a.get_ylabel()!r} has no [unit]"
        assert a.has_data(), f"{name}: plot() drew nothing"


def test_array_results_stay_arrays(result):
    name, r = result
    if name in ("receptance", "deflection", "coupled_poles"):
        assert isinstance(r, np.ndarray) and type(np.asarray(r)) is np.ndarray
    if name in ("resonances", "critical_speeds"):
        a = np.asarray(r)  # the frequencies [Hz], the speeds [m/s]
        assert a.ndim == 1 and np.all(np.diff(a) >= 0) and np.isrealobj(a)


#: The results on the family's base (the time domain's join it separately).
BASED = sorted(set(RESULTS) - {"simulate", "frf_estimate"})
#: Array results: NumPy arrays of their values; the others are records.
ARRAYS = {"receptance", "deflection", "coupled_poles", "resonances", "resonances_damped", "critical_speeds"}
#: Key suffixes that name a unit.
UNIT_SUFFIXES = ("_hz", "_m", "_n", "_s", "_m_per_s")
#: Keys whose numbers are counts or indices, without a unit.
COUNTS = {"n_wheels", "count", "branch", "flat_branches"}


@pytest.fixture(scope="module", params=BASED)
def based(request):
    return request.param, RESULTS[request.param]()


def _has_numbers(value) -> bool:
    if isinstance(value, dict):
        return any(_has_numbers(v) for v in value.values())
    if isinstance(value, list):
        return any(_has_numbers(v) for v in value)
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def test_to_dict_is_built_from_the_declared_fields_with_units(based):
    from symbogie.results import Result

    name, r = based
    assert isinstance(r, Result), f"{name}: {type(r).__name__} is not on the family's base"
    d = r.to_dict()
    expected = [r.KEYS.get(f, f) for f in r.FIELDS if not (f in r.OPTIONAL and getattr(r, f) is None)]
    assert list(d) == expected
    assert d["units"] == r.units and d["units"], f"{name}: no units table"
    _check_units(name, d, d["units"], r.NESTED)


def _check_units(name, d, units, nested=()):
    """Every key of ``d`` with numbers has a unit; so has every key of a list of records in it."""
    for key, value in d.items():
        if key == "units" or key in COUNTS or key in nested or key in units or key.endswith(UNIT_SUFFIXES):
            continue
        if not _has_numbers(value):
            continue
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for v in value:
                _check_units(f"{name}.{key}[]", v, units)
            continue
        raise AssertionError(f"{name}.{key}: a number without a unit")


def test_one_array_protocol_and_every_type_exported(based):
    from symbogie.results import ArrayResult

    name, r = based
    assert type(r).__name__ in symbogie.__all__ and getattr(symbogie, type(r).__name__) is type(r)
    if name in ARRAYS:
        assert isinstance(r, ArrayResult) and isinstance(r, np.ndarray)
        bare = np.asarray(r)
        assert type(bare) is np.ndarray and np.array_equal(bare, r.values)
        assert np.array_equal(np.asarray(r.to_dict()[r.KEYS.get(r.VALUES, r.VALUES)]).shape[: bare.ndim], bare.shape)
    else:
        assert not isinstance(r, np.ndarray) and not hasattr(r, "__array__")


def test_array_results_keep_their_metadata_through_pickling_and_slicing(based):
    import pickle

    name, r = based
    if name not in ARRAYS:
        return
    back = pickle.loads(pickle.dumps(r))
    assert type(back) is type(r) and np.array_equal(np.asarray(back), np.asarray(r))
    assert json.dumps(back.to_dict()) == json.dumps(r.to_dict())
    part = r[:1]
    assert all(getattr(part, m) is getattr(r, m) for m in r.META)


def test_resonance_results_say_whether_damped_when_printed_and_plotted(based):
    import matplotlib

    matplotlib.use("Agg")

    name, r = based
    if name not in ("resonances", "resonances_damped", "coupled_poles"):
        return
    kind = "damped" if name != "resonances" else "undamped"
    ax = r.plot()
    assert f"{kind} coupled system" in ax.get_title()
    if name != "coupled_poles":
        assert repr(r).startswith(f"Resonances({kind}") and str(r) == repr(r)


def test_the_base_refuses_a_result_without_units():
    from symbogie.results import Result

    with pytest.raises(TypeError, match="units"):
        type("NoUnits", (Result,), {"FIELDS": ("x",)})
