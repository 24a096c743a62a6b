"""The periodic results belong to the result family: JSON-ready to_dict() with units, plot() with labelled axes."""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import pytest

from symbogie import Model, presets
from symbogie.periodic import dispersion, frf, moving_receptance, receptance, sleeper_passing

matplotlib.use("Agg")

TRACK = presets.ballasted_sleepers_track()
MODEL = Model(TRACK, presets.mazilu_gheti().vehicle)


@pytest.fixture(scope="module")
def results():
    return {
        "receptance": receptance(TRACK, [100.0, 900.0], [0.0, 0.3]),
        "dispersion": dispersion(TRACK, [100.0, 900.0, 1500.0]),
        "moving": moving_receptance(TRACK, [100.0, 900.0], 40.0, harmonics=1),
        "frf": frf(MODEL, [100.0, 400.0], harmonics=1),
        "passing": sleeper_passing(MODEL, harmonics=1),
    }


@pytest.mark.parametrize("name", ["receptance", "dispersion", "moving", "frf", "passing"])
def test_to_dict_is_json_with_units_and_plot_labels_its_axes(results, name):
    r = results[name]
    doc = r.to_dict()
    json.dumps(doc)
    assert "units" in doc
    ax = r.plot() if name != "frf" else r.sidebands.plot()
    assert ax.get_xlabel() and ax.get_ylabel()
    import matplotlib.pyplot as plt

    plt.close("all")


def test_the_dispersion_fields(results):
    D = results["dispersion"]
    assert D.wavenumber.shape == D.decay.shape == (3, 2)
    assert np.all(D.wavenumber <= np.pi / TRACK.spacing + 1e-12) and np.all(D.decay >= 0)
    assert np.all(np.diff(D.decay, axis=1) >= 0)  # least decaying first
    assert np.allclose(D.decay_db_per_m, 20 / np.log(10) * D.decay)
