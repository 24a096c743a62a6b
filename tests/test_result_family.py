"""Every analysis returns a result of one family (issue 14), checked over all of them at once.

For each public analysis: ``to_dict()`` is plain JSON (``json.dumps(..., allow_nan=False)`` of
finite results), complex numbers appear only as ``[re, im]`` pairs (never ``{"real", "imag"}``
or strings), grids are arrays (never ``[start, stop, n]`` triples where an array belongs), and
``plot()`` returns the matplotlib axes with both axes labelled and a unit in brackets. A new
analysis that returns a bare array or a result without these methods fails here.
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
    import matplotlib.pyplot as plt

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
    plt.close("all")


def test_array_results_stay_arrays(result):
    name, r = result
    if name in ("receptance", "deflection", "coupled_poles"):
        assert isinstance(r, np.ndarray) and type(np.asarray(r)) is np.ndarray
    if name in ("resonances", "critical_speeds"):
        a = np.asarray(r)  # the frequencies [Hz], the speeds [m/s]
        assert a.ndim == 1 and np.all(np.diff(a) >= 0) and np.isrealobj(a)
