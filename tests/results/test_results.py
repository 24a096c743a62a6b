"""The family of result objects (issue 14): to_dict() is JSON with one encoding, plot() labels its axes.

The round trip of every result type through ``json`` and the CLI's ``--json`` output of the same
computation; ``plot()`` returns the axes with labelled axes and units in brackets; results that
are arrays keep behaving as arrays.
"""

from __future__ import annotations

import json
import pickle
import re

import numpy as np
import pytest

import symbogie
from symbogie import presets
from symbogie.numeric.results import Receptance, jsonable

UNIT = re.compile(r"\[[^\]]+\]")


def test_jsonable_encodes_complex_numbers_as_pairs_everywhere():
    assert jsonable(1 + 2j) == [1.0, 2.0]
    assert jsonable(np.array([1 + 2j, 3j])) == [[1.0, 2.0], [0.0, 3.0]]
    assert jsonable({"a": (np.float64(1.5), np.int64(2))}) == {"a": [1.5, 2]}


def test_receptance_is_an_array_with_its_grid():
    f, x = [10.0, 50.0, 300.0], [-1.0, 0.0, 2.0]
    g = symbogie.receptance(presets.mazilu_gheti(), f, x)
    assert isinstance(g, Receptance) and isinstance(g, np.ndarray) and g.shape == (3, 3)
    assert list(g.frequency_hz) == f and list(g.x) == x and g.speed == 60.0
    plain = np.asarray(g)
    assert type(plain) is np.ndarray and np.array_equal(plain, g)
    row, *_ = g  # unpacking
    assert np.array_equal(row, plain[0])
    h = pickle.loads(pickle.dumps(g))
    assert h.speed == 60.0 and np.array_equal(h, g)


def test_receptance_to_dict_round_trips_through_json_and_matches_the_cli(tmp_path):
    from symbogie.app import cli

    g = symbogie.receptance(presets.mazilu_gheti(), [50.0, 500.0], [-2.0, 0.0, 2.0])
    d = json.loads(json.dumps(g.to_dict()))
    assert d["units"] == {"receptance": "m/N"} and d["x_m"] == [-2.0, 0.0, 2.0] and d["speed_m_per_s"] == 60.0
    values = np.array(d["receptance"])
    np.testing.assert_array_equal(values[..., 0] + 1j * values[..., 1], np.asarray(g))
    out = tmp_path / "g.json"
    assert cli.main(["receptance", "mazilu-gheti", "--freq", "50,500", "--x=-2,0,2", "--json", "-o", str(out)]) == 0
    assert json.loads(out.read_text()) == d  # the CLI writes the same document


def test_receptance_plot_labels_axes_with_units():
    g = symbogie.receptance(presets.mazilu_gheti(), np.linspace(10, 500, 50), [0.0, 2.0])
    ax = g.plot()
    assert UNIT.search(ax.get_xlabel()) and UNIT.search(ax.get_ylabel())
    assert len(ax.get_lines()) == 2


@pytest.mark.parametrize("name", ["dispersion", "critical_speeds"])
def test_speed_results_round_trip_and_plot(name):
    track = presets.one_layer()
    res = symbogie.dispersion(track, np.linspace(0.1, 5.0, 20)) if name == "dispersion" else (
        symbogie.critical_speeds(track))
    json.dumps(res.to_dict())
    ax = res.plot()
    assert UNIT.search(ax.get_xlabel()) and UNIT.search(ax.get_ylabel())


def _cli_json(tmp_path, *args):
    from symbogie.app import cli

    out = tmp_path / "out.json"
    assert cli.main([*args, "--json", "-o", str(out)]) == 0
    return json.loads(out.read_text())


def test_frf_to_dict_equals_the_cli_json_and_unpacks(tmp_path):
    m = presets.mazilu_gheti()
    f = np.linspace(10.0, 200.0, 7)
    r = symbogie.frf(m, f)
    d = json.loads(json.dumps(r.to_dict()))
    assert d == _cli_json(tmp_path, "frf", "mazilu-gheti", "--fmin", "10", "--fmax", "200", "--n", "7")
    a = np.asarray(d["contact_force"])
    np.testing.assert_array_equal(a[..., 0] + 1j * a[..., 1], r.contact_force)
    freq, force, wheel, rail = r
    assert force is r.contact_force and freq is r.frequency_hz
    ax = r.plot(quantity="wheel")
    assert UNIT.search(ax.get_xlabel()) and UNIT.search(ax.get_ylabel()) and len(ax.get_lines()) == 3


def test_resonances_to_dict_equals_the_cli_json_and_plots(tmp_path):
    m = presets.mazilu_gheti()
    res = symbogie.resonances(m, fmin=5.0, fmax=200.0, undamped=True)
    d = json.loads(json.dumps(res.to_dict()))
    cli = _cli_json(tmp_path, "resonances", "mazilu-gheti", "--undamped")
    np.testing.assert_allclose(cli["frequency_hz"], d["frequency_hz"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(cli["poles_hz"], d["poles_hz"], rtol=0, atol=1e-9)
    ax = res.plot()
    assert UNIT.search(ax.get_xlabel()) and UNIT.search(ax.get_ylabel())


def test_deflection_is_an_array_with_its_wheels():
    m = presets.mazilu_gheti()
    w = symbogie.deflection(m, [-6.0, -2.1, 0.0, 3.0])
    assert isinstance(w, np.ndarray) and w.shape == (4,) and w.speed == 60.0
    assert list(w.wheel_positions) == list(m.vehicle.positions)
    d = json.loads(json.dumps(w.to_dict()))
    assert d["deflection"] == np.asarray(w).tolist() and d["units"] == {"deflection": "m"}
    ax = w.plot()
    assert UNIT.search(ax.get_xlabel()) and UNIT.search(ax.get_ylabel())


def test_damping_study_writes_its_grid_as_an_array_and_plots_the_root_locus():
    ds = symbogie.damping_study(presets.mazilu_gheti(), [0.0, 0.5, 1.0], fmin=20.0, fmax=120.0, n_freq=50)
    d = json.loads(json.dumps(ds.to_dict()))
    assert d["frequency_hz"] == pytest.approx(list(np.asarray(ds.frequency_hz)), abs=0) and len(d["frequency_hz"]) == 50
    ax = ds.plot()
    assert UNIT.search(ax.get_xlabel()) and UNIT.search(ax.get_ylabel())


def test_band_arguments_are_fmin_then_fmax_by_keyword_only():
    import inspect

    m = presets.mazilu_gheti()
    for fn in (symbogie.resonances, symbogie.damping_study):
        params = inspect.signature(fn).parameters
        names = list(params)
        assert names.index("fmin") < names.index("fmax")
        assert params["fmin"].kind is params["fmax"].kind is inspect.Parameter.KEYWORD_ONLY
    with pytest.raises(TypeError):
        symbogie.resonances(m, True, 100.0, 20.0)  # the order of 0.1, (model, undamped, fmax, fmin): gone


def test_one_encoder_for_every_floor():
    import symbogie.results as base
    from symbogie.app import output
    from symbogie.numeric import results as numeric_results

    assert numeric_results.jsonable is base.jsonable and numeric_results.ArrayResult is base.ArrayResult
    data = {"z": np.array([1 + 2j]), "n": np.int64(3)}
    assert output.jsonable(data) == base.jsonable(data) == {"z": [[1.0, 2.0]], "n": 3}


def test_resonances_plot_shows_a_near_zero_imaginary_part_as_zero():
    """Undamped, Im p ~ 1e-7 Hz (round-off): no offset on the axis, every pole on the line Im p = 0."""
    import matplotlib

    matplotlib.use("Agg")

    res = symbogie.resonances(presets.mazilu_gheti(), undamped=True, fmin=40.0, fmax=110.0)
    p = np.asarray(res.poles_hz)
    assert np.max(np.abs(p.imag)) < 1e-5  # the case of the issue: nearly, not exactly, zero
    ax = res.plot()
    ax.figure.canvas.draw()
    lo, hi = ax.get_ylim()
    assert hi >= 0.02 * np.max(np.abs(p))  # a damping ratio of 2 % fits: 1e-7 Hz looks like 0
    assert np.all(np.abs(p.imag - 0.0) < 0.01 * (hi - lo))
    assert ax.yaxis.get_offset_text().get_text() == "" and ax.xaxis.get_offset_text().get_text() == ""
    ticks = [t.get_text() for t in ax.get_yticklabels() if t.get_text()]
    assert ticks and not any("e" in t or "×" in t for t in ticks)
    assert "undamped" in ax.get_title()
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert len(legend) == p.size and all(lab in text for lab, text in zip(res.labels, legend))


def test_resonances_are_an_array_of_frequencies_that_says_whether_damped():
    m = presets.mazilu_gheti()
    und = symbogie.resonances(m, undamped=True, fmin=40.0, fmax=110.0)
    dam = symbogie.resonances(m, fmin=40.0, fmax=110.0)  # the default: the model as given, damped
    assert isinstance(und, np.ndarray) and und.shape == (3,) and und.frequency_hz is not None
    np.testing.assert_array_equal(np.asarray(und), und.frequency_hz)
    assert repr(und).startswith("Resonances(undamped, 40-110 Hz: [68.5184, ") and "damped" in str(dam)
    assert not str(dam).startswith("Resonances(undamped") and dam.kind == "damped" and und.kind == "undamped"
    d = dam.to_dict()
    assert d["units"]["frequency_hz"] == "Hz" and d["units"]["damping_ratio"] == "-"
    assert np.all(np.asarray(d["poles_hz"])[:, 1] > 1.0)  # damped: Im p of a few Hz


def test_critical_speeds_are_an_array_of_speeds():
    c = symbogie.critical_speeds(presets.mazilu_gheti().track)
    assert isinstance(c, np.ndarray) and len(c) == c.speed.size and list(c) == list(c.speed)
    assert c.lowest == c[0] and c.to_dict()["units"]["speed"] == "m/s"


def test_a_single_number_from_an_array_result_is_a_scalar():
    res = symbogie.resonances(presets.mazilu_gheti(), undamped=True, fmin=40.0, fmax=110.0)
    assert type(res.max()) is np.float64 and res.max() == np.asarray(res).max()
    g = symbogie.receptance(presets.mazilu_gheti(), [50.0, 60.0], [0.0, 1.0])
    assert type(abs(g).max()) is np.float64
    assert type(g.sum(axis=0)) is type(g) and list(g.sum(axis=0).x) == [0.0, 1.0]  # arrays keep their metadata
