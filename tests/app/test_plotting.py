"""Figure functions: they draw exactly the data they are given, with labelled axes and units.

The ``plot_*`` functions of symbogie.app.plotting are the diagrams of symbogie.results (one per
diagram, shared with the results' ``plot()``); the figures of Fig. 3 and 4 add a zoom on a
crowded cluster of resonances.
"""

import subprocess
import sys
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")  # tests only; plotting.py itself never selects a backend

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from symbogie import deflection, frf, presets
from symbogie.app import plotting  # noqa: E402


@pytest.fixture(scope="module")
def paper_frf():
    return frf(presets.mazilu_gheti(), np.linspace(5.0, 150.0, 146))


def test_importing_plotting_selects_no_backend_and_no_pyplot():
    code = "import sys, symbogie.app.plotting; print('matplotlib.pyplot' in sys.modules, 'matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "False"]


@pytest.mark.parametrize("quantity, unit", [("wheel", "[m/m]"), ("rail", "[m/m]"), ("contact_force", "[N/m]")])
def test_plot_frf_draws_the_magnitudes_per_wheel(paper_frf, quantity, unit):
    fig, ax = plt.subplots()
    plotting.plot_frf(ax, paper_frf, quantity)
    lines = ax.get_lines()
    assert len(lines) == 3
    expected = np.abs(getattr(paper_frf, quantity))
    for i, line in enumerate(lines):
        np.testing.assert_array_equal(line.get_xdata(), paper_frf.frequency_hz)
        np.testing.assert_array_equal(line.get_ydata(), expected[:, i])
        assert line.get_label() == f"wheel {i + 1}"
    assert ax.get_yscale() == "log"
    assert unit in ax.get_ylabel()
    assert ax.get_xlabel() == "frequency f [Hz]"
    assert ax.get_legend() is not None


def test_plot_frf_rejects_unknown_quantity(paper_frf):
    fig, ax = plt.subplots()
    with pytest.raises(ValueError, match="quantity: expected one of wheel, rail, contact_force, got 'force'"):
        plotting.plot_frf(ax, paper_frf, "force")


def test_plot_deflection_in_mm_with_downward_positive():
    m = presets.mazilu_gheti()
    x = np.linspace(-10, 5, 31)
    w = deflection(m, x)
    fig, ax = plt.subplots()
    plotting.plot_deflection(ax, x, {"V = 60": w}, m.vehicle.positions)
    line = ax.get_lines()[0]
    np.testing.assert_allclose(line.get_ydata(), 1e3 * w, rtol=1e-15)
    assert ax.yaxis_inverted()
    assert "[mm]" in ax.get_ylabel() and "[m]" in ax.get_xlabel()
    # three dotted wheel markers at x_i = -a_i
    marks = [ln.get_xdata()[0] for ln in ax.get_lines()[1:]]
    assert marks == pytest.approx([0.0, -2.10, -4.35])


def fake_study():
    scales = np.linspace(0.0, 2.0, 5)
    poles = np.array([[68.5 + 0.5j * s, 70.1 + 1.0j * s] for s in scales])
    peaks = [[np.array([68.5]), np.array([68.2, 73.9]), np.array([69.8 + s])] for s in scales]
    return SimpleNamespace(scales=scales, poles_hz=poles, peak_frequency_hz=peaks)


def test_plot_poles_draws_each_pole_track_in_the_complex_frequency_plane():
    study = fake_study()
    fig, ax = plt.subplots()
    plotting.plot_poles(ax, study)
    tracks = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == 5]
    assert len(tracks) == 2
    for j, ln in enumerate(tracks):
        np.testing.assert_array_equal(ln.get_xdata(), study.poles_hz[:, j].real)
        np.testing.assert_array_equal(ln.get_ydata(), study.poles_hz[:, j].imag)
    offsets = np.concatenate([c.get_offsets() for c in ax.collections])
    assert offsets.shape == (10, 2)
    assert "[Hz]" in ax.get_xlabel() and "[Hz]" in ax.get_ylabel()
    assert len(fig.axes) == 2  # the colour bar of the damping scale


def test_plot_peak_tracks_puts_every_peak_at_its_scale():
    study = fake_study()
    fig, ax = plt.subplots()
    plotting.plot_peak_tracks(ax, study)
    wheel2 = [ln for ln in ax.get_lines() if ln.get_label() == "wheel 2"][0]
    assert list(wheel2.get_xdata()) == [s for s in study.scales for _ in range(2)]
    assert list(wheel2.get_ydata()) == [68.2, 73.9] * 5
    wheel3 = [ln for ln in ax.get_lines() if ln.get_label() == "wheel 3"][0]
    np.testing.assert_allclose(wheel3.get_ydata(), 69.8 + study.scales)


def test_figures_save_as_png(tmp_path, paper_frf):
    study = fake_study()
    audit = {
        "printed": {
            "parameters": {},
            "resonances_hz": [68.5, 70.1, 71.6],
            "paper_resonances_hz": [43.1, 44.2, 44.9],
            "merged_damped_peak": False,
        },
        "candidates": [
            {
                "parameter": "vehicle.wheel_mass",
                "value": 2500.0,
                "resonances_hz": [43.1, 44.2, 44.9],
                "merged_damped_peak": True,
            }
        ],
    }
    x = np.linspace(-5, 5, 11)
    figs = {
        "defl": plotting.deflection_figure(x, {"a": x * 0.0}, [0.0]),
        "fig3": plotting.undamped_frf_figure(paper_frf, [68.5], [43.1]),
        "fig4": plotting.damped_frf_figure(paper_frf, [[68.4], [68.2, 73.9], [69.8]]),
        "locus": plotting.root_locus_figure(study),
        "audit": plotting.audit_figure(audit, {"printed": paper_frf}),
    }
    n_axes = {"defl": 1, "fig3": 1, "fig4": 6, "locus": 3, "audit": 2}  # fig4: the peaks crowd, a zoom column
    for name, fig in figs.items():
        assert len(fig.axes) == n_axes[name], name
        for ax in fig.axes:
            assert ax.get_xlabel() or ax.get_ylabel(), name
        path = tmp_path / f"{name}.png"
        fig.savefig(path)
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # Fig. 3 marks the computed and the printed resonances
    ax = figs["fig3"].axes[0]
    vlines = {ln.get_label(): ln.get_xdata()[0] for ln in ax.get_lines() if not ln.get_label().startswith("wheel")}
    assert vlines == {"computed resonances": 68.5, "printed in the paper": 43.1}


def test_audit_figure_names_candidates_in_words_whatever_the_callers_label():
    from symbogie.app import widgets

    candidates = [dict(c) for c in widgets.AUDIT_CANDIDATES]
    audit = {
        "printed": {"resonances_hz": [68.5, 70.1, 71.6], "paper_resonances_hz": [43.1, 44.2, 44.9]},
        "candidates": candidates,
    }
    r = frf(presets.mazilu_gheti(), np.linspace(30.0, 80.0, 51))
    frfs = {"printed": r}
    for c, digits in zip(candidates, (".3g", ".6g"), strict=True):
        frfs[f"{c['parameter']} = {c['value']:{digits}}"] = r  # the raw field names of a caller, any precision
    frfs["something else = 12"] = r
    fig = plotting.audit_figure(audit, frfs)
    texts = [t.get_text() for t in fig.axes[1].get_legend().get_texts()]
    assert "wheel mass M = 2628 kg, wheel 1" in texts
    assert "ballast stiffness k2 = 70.2 MN/m^2, wheel 1" in texts
    assert "something else = 12, wheel 1" in texts
    assert not any("support[" in t or "vehicle." in t for t in texts)
    ticks = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert ticks == ["printed parameters", "wheel mass M = 2628 kg", "ballast stiffness k2 = 70.2 MN/m^2"]


def _reference_lines(ax):
    """The axvline/axhline of ``ax`` (drawn in axes coordinates, not data)."""
    return [ln for ln in ax.get_lines() if ln.get_transform() != ax.transData]


def test_app_plotters_are_the_diagrams_of_the_results(paper_frf):
    from symbogie import results

    fig, (a, b) = plt.subplots(1, 2)
    plotting.plot_frf(a, paper_frf, "rail")
    results.plot_frf(b, paper_frf.frequency_hz, paper_frf.rail, "rail")
    assert [ln.get_label() for ln in a.get_lines()] == [ln.get_label() for ln in b.get_lines()]
    assert (a.get_xlabel(), a.get_ylabel()) == (b.get_xlabel(), b.get_ylabel())
    for la, lb in zip(a.get_lines(), b.get_lines()):
        np.testing.assert_array_equal(la.get_ydata(), lb.get_ydata())
    ax = paper_frf.plot(quantity="rail")  # the result's own plot: the same diagram
    assert (ax.get_xlabel(), ax.get_ylabel()) == (a.get_xlabel(), a.get_ylabel())
    fig, (c, d) = plt.subplots(1, 2)
    study = fake_study()
    plotting.plot_poles(c, study, colorbar=False)
    results.plot_poles(d, study.poles_hz[-1])
    assert (c.get_xlabel(), c.get_ylabel()) == (d.get_xlabel(), d.get_ylabel()) == results.POLE_LABELS


def test_fig3_zooms_on_crowded_resonances_with_thin_marks(paper_frf):
    res = [68.52, 70.07, 71.62]
    fig = plotting.undamped_frf_figure(paper_frf, res, [43.1, 44.2, 44.9])
    full, zoom = fig.axes
    assert zoom.get_xlim() == (64.0, 76.0)  # floor(68.52 - 4), ceil(71.62 + 4)
    for ax in (full, zoom):
        marks = [ln for ln in _reference_lines(ax) if ln.get_color() in ("k", "0.25")]
        assert sorted(ln.get_xdata()[0] for ln in marks) == res
        assert all(ln.get_linewidth() <= 1.0 and ln.get_linestyle() != "-" for ln in marks)  # no solid bars
    shown = np.concatenate([ln.get_xdata() for ln in zoom.get_lines() if ln.get_label().startswith("wheel")])
    assert shown.min() >= 64.0 and shown.max() <= 76.0
    assert [t.get_text() for t in zoom.texts] == ["68.52", "70.07", "71.62"]
    plt.close(fig)


def test_fig4_zoom_marks_the_damped_poles_and_spread_resonances_get_no_zoom(paper_frf):
    poles = np.array([68.53 + 2.4j, 70.08 + 2.4j, 71.65 + 2.4j])
    fig = plotting.damped_frf_figure(paper_frf, [[68.4], [68.2, 73.9], [69.8]], poles_hz=poles)
    assert len(fig.axes) == 6
    zooms = fig.axes[1::2]
    for ax in zooms:
        assert ax.get_xlim() == (64.0, 76.0)
        assert sorted(ln.get_xdata()[0] for ln in _reference_lines(ax)) == list(poles.real)
    assert len(fig.legends) == 1 and all(ax.get_legend() is None for ax in fig.axes)
    assert len(plotting.undamped_frf_figure(paper_frf, [20.0, 68.5, 140.0]).axes) == 1  # not crowded: one panel
