"""Every figure symbogie draws reads cleanly: no text cut off, no legend over the data (issues 10, 22).

The figures checked: each figure of ``symbogie reproduce`` (symbogie.app.reproduce.make_figures,
from the same computations reproduce makes, on coarser grids), each figure the CLI's ``--plot``
writes (``critical``, ``sweep-speed``; ``simulate --plot`` is the time domain's), the ``plot()``
of every result type on the family's base (in a figure of its own, and for the ones that take
options, with them), and the widget figure (symbogie.app.widgets.draw). Each is rendered with Agg.
Then

* every visible text (titles, axis labels, tick labels, legend entries, colour-bar label)
  has its bounding box inside the figure (1 px slack for antialiasing);
* every legend (of an axes or of the figure) either lies outside the axes, or contains none of
  the plotted points of that axes (the vertices of its data lines and the offsets of its
  scatter collections, in display coordinates). Reference lines spanning the axes
  (``axvline``/``axhline``, drawn in axes coordinates) are not data points.
"""

import matplotlib

matplotlib.use("Agg")  # tests only

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.collections import PathCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.text import Text  # noqa: E402

import symbogie  # noqa: E402
from symbogie.analysis.audit import candidate_model  # noqa: E402
from symbogie.analysis.damping import damping_study  # noqa: E402
from symbogie.analysis.frf import deflection, frf  # noqa: E402
from symbogie.analysis.peaks import frf_peaks  # noqa: E402
from symbogie.analysis.pole_search import coupled_poles  # noqa: E402
from symbogie.analysis.resonance import resonances  # noqa: E402
from symbogie.app import plotting, reproduce, widgets  # noqa: E402
from symbogie.app.reproduce import single_wheel  # noqa: E402
from symbogie.model import presets  # noqa: E402

SLACK_PX = 1.0


def _agg(fig):
    """A bare matplotlib Figure (as widgets.make_axes makes) gets an Agg canvas to render on."""
    if not hasattr(fig.canvas, "get_renderer"):
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        FigureCanvasAgg(fig)
    return fig


def _drawn_texts(fig) -> list:
    """The Text artists matplotlib actually draws (tick labels beyond the view limits are not)."""
    _agg(fig)
    drawn = []
    original = Text.draw

    def record(self, renderer):
        drawn.append(self)
        return original(self, renderer)

    Text.draw = record
    try:
        fig.canvas.draw()
    finally:
        Text.draw = original
    return drawn


def text_overflows(fig) -> list:
    """Drawn, non-empty texts whose bounding box leaves the figure: [(text, extents)]."""
    texts = _drawn_texts(fig)
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    out = []
    for t in texts:
        if not (t.get_visible() and t.get_text().strip()):
            continue
        bb = t.get_window_extent(renderer)
        if (
            bb.x0 < box.x0 - SLACK_PX
            or bb.y0 < box.y0 - SLACK_PX
            or bb.x1 > box.x1 + SLACK_PX
            or bb.y1 > box.y1 + SLACK_PX
        ):
            out.append((t.get_text(), tuple(round(float(v), 1) for v in bb.extents)))
    return out


def _data_points(ax) -> np.ndarray:
    """Display coordinates of the plotted points of ``ax`` (data lines and scatter offsets)."""
    pts = []
    for line in ax.get_lines():
        if not line.get_visible() or line.get_transform() != ax.transData:
            continue  # axvline / axhline: blended axes coordinates, a reference line, not data
        xy = np.column_stack([np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)])
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if xy.size:
            pts.append(ax.transData.transform(xy))
    for coll in ax.collections:
        if isinstance(coll, PathCollection) and coll.get_visible():
            off = np.asarray(coll.get_offsets(), float)
            off = off[np.all(np.isfinite(off), axis=1)] if off.size else off
            if off.size:
                pts.append(coll.get_offset_transform().transform(off))
    if not pts:
        return np.zeros((0, 2))
    pts = np.concatenate(pts)
    inside = ax.bbox
    keep = (pts[:, 0] >= inside.x0) & (pts[:, 0] <= inside.x1) & (pts[:, 1] >= inside.y0) & (pts[:, 1] <= inside.y1)
    return pts[keep]


def legend_problems(fig) -> list:
    """Legends (of an axes, or of the figure) that cover plotted points of an axes: [(axes title, n covered)]."""
    _agg(fig).canvas.draw()
    renderer = fig.canvas.get_renderer()
    out = []
    for ax in fig.axes:
        legends = [ax.get_legend(), *fig.legends]
        for leg in legends:
            if leg is None or not leg.get_visible():
                continue
            lb = leg.get_window_extent(renderer)
            ab = ax.bbox
            overlaps = lb.x0 < ab.x1 and lb.x1 > ab.x0 and lb.y0 < ab.y1 and lb.y1 > ab.y0
            if not overlaps:
                continue  # outside the axes: covers nothing
            pts = _data_points(ax)
            covered = (pts[:, 0] >= lb.x0) & (pts[:, 0] <= lb.x1) & (pts[:, 1] >= lb.y0) & (pts[:, 1] <= lb.y1)
            if covered.any():
                out.append((ax.get_title() or ax.get_ylabel(), int(covered.sum())))
    return out


# ----------------------------------------------------------------- the figures, from real computations


@pytest.fixture(scope="module")
def computed():
    model = presets.mazilu_gheti()
    f = np.linspace(1.0, 150.0, 745)
    x = np.linspace(-12.0, 8.0, 201)
    undamped = model.with_damping_scaled(0.0)
    res = resonances(model, undamped=True, fmax=200.0, fmin=5.0)
    r0, r1 = frf(undamped, f), frf(model, f)
    study = damping_study(model, scales=np.linspace(0.0, 2.0, 11), fmax=200.0, n_freq=800)
    candidates = [dict(c) for c in widgets.AUDIT_CANDIDATES]
    audit = {
        "printed": {
            "parameters": {},
            "resonances_hz": [float(v) for v in res.frequency_hz],
            "paper_resonances_hz": [43.1, 44.2, 44.9],
            "merged_damped_peak": False,
        },
        "candidates": candidates,
    }
    audit_frfs = {"printed": r1}
    for c in candidates:
        audit_frfs[f"{c['parameter']} = {c['value']:.6g}"] = frf(candidate_model(c["parameter"], c["value"]), f)
    curves = {
        "3 wheels, V = 60 m/s": deflection(model, x),
        "3 wheels, V = 0": deflection(model.with_speed(0.0), x),
        "single wheel, V = 60 m/s": deflection(single_wheel(model), x),
    }
    return dict(
        model=model, f=f, x=x, res=res, r0=r0, r1=r1, study=study, audit=audit, audit_frfs=audit_frfs, curves=curves
    )


def _reproduce_figures(c):
    """The figures of symbogie.app.reproduce.run: its own figure function, on the fixture's data."""
    return reproduce.make_figures(
        c["model"], c["curves"], c["r0"], c["res"], c["audit"]["printed"]["paper_resonances_hz"], c["r1"],
        frf_peaks(c["f"], c["r1"].wheel), c["study"], c["audit"], c["audit_frfs"], positions_m=c["x"],
    )


NAMES = ["fig2_deflection", "fig3_undamped_frf", "fig4_damped_frf", "root_locus", "audit"]


def test_reproduce_draws_these_figures(computed):
    assert sorted(_reproduce_figures(computed)) == sorted(f"{n}.png" for n in NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_reproduce_figure_text_inside_the_figure(computed, name):
    fig = _reproduce_figures(computed)[f"{name}.png"]
    assert text_overflows(fig) == []


@pytest.mark.parametrize("name", NAMES)
def test_reproduce_figure_legends_cover_no_data(computed, name):
    fig = _reproduce_figures(computed)[f"{name}.png"]
    assert legend_problems(fig) == []


@pytest.fixture(scope="module")
def widget_data():
    d = widgets.update(widgets.State(damping_scale=0.0))
    trail = [d.poles_hz]
    for s in (0.3, 1.0):
        d = widgets.update(widgets.State(damping_scale=s), d)
        trail.append(d.poles_hz)
    return d, trail


@pytest.mark.parametrize("quantity", ["wheel", "rail", "contact_force"])
def test_widget_figure_reads_cleanly(widget_data, quantity):
    d, trail = widget_data
    d = widgets.update(widgets.State(damping_scale=1.0, quantity=quantity), d)
    fig, axes = widgets.make_axes()
    widgets.draw(axes, d, trail)
    assert text_overflows(fig) == []
    assert legend_problems(fig) == []


# ----------------------------------------------------------------- the checks can fail


def test_the_checks_catch_a_cut_off_label_and_a_covering_legend():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4, 3))
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))  # no room for tick labels or axis labels
    ax.plot(np.linspace(0, 1, 50), np.linspace(0, 1, 50), "o", label="points")
    ax.set_ylabel("a y label with units [m]")
    ax.legend(loc="center")  # right over the diagonal of points
    assert any("y label" in text for text, _ in text_overflows(fig))
    assert legend_problems(fig) and legend_problems(fig)[0][1] > 0
    ax.get_legend().remove()
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))  # outside the axes
    assert legend_problems(fig) == []
    assert isinstance(ax.get_lines()[0], Line2D)


@pytest.mark.parametrize("index", range(len(widgets.AUDIT_CANDIDATES)))
def test_notebook_02_candidate_figure_reads_cleanly(index):
    """Notebook 02's audit-candidate dropdown draws plotting.undamped_frf_figure of the candidate."""
    c = widgets.AUDIT_CANDIDATES[index]
    m = candidate_model(c["parameter"], c["value"])
    f = np.linspace(1.0, 150.0, 745)
    res = resonances(m, undamped=True, fmin=5.0, fmax=150.0)
    label = widgets.candidate_label(c)
    fig = plotting.undamped_frf_figure(
        frf(m.with_damping_scaled(0.0), f), res.frequency_hz, [43.1, 44.2, 44.9], title=f"{label}: undamped wheel FRFs"
    )
    assert text_overflows(fig) == []
    assert legend_problems(fig) == []


# ----------------------------------------------------------------- the CLI's --plot figures


@pytest.fixture
def cli_figures(monkeypatch):
    """Run the CLI and keep the figures its ``--plot`` would write (the drawing is the command's own)."""
    from symbogie.app import cli, output
    from symbogie.app.commands import sweep_speed

    kept = []
    monkeypatch.setattr(output, "save_png", lambda fig, path, field="--plot": kept.append(fig))
    monkeypatch.setattr(sweep_speed, "save_png", lambda fig, path, field="--plot": kept.append(fig))

    def run(*args):
        assert cli.main([*args, "--plot", "unused.png"]) == 0
        assert len(kept) == 1
        return kept.pop()

    return run


@pytest.mark.parametrize(
    "args",
    [
        ("critical", "mazilu-gheti"),
        ("critical", "mazilu-gheti-one-layer"),
        ("sweep-speed", "mazilu-gheti-one-layer", "--vmax", "300", "--n", "7"),
        ("sweep-speed", "mazilu-gheti-one-layer", "--vmax", "1600", "--n", "9"),
        ("sweep-speed", "mazilu-gheti-one-layer", "--vmax", "300", "--n", "3", "--resonances", "--fmax", "120"),
    ],
    ids=lambda a: " ".join(a),
)
def test_cli_plot_figures_read_cleanly(cli_figures, args, capsys):
    fig = cli_figures(*args)
    capsys.readouterr()
    assert text_overflows(fig) == []
    assert legend_problems(fig) == []


# ----------------------------------------------------------------- every result's plot()

PAPER = presets.mazilu_gheti()
PLOTS = {
    "frf": lambda: symbogie.frf(PAPER, np.linspace(20.0, 120.0, 201)).plot(),
    "frf wheel": lambda: symbogie.frf(PAPER, np.linspace(20.0, 120.0, 201)).plot(quantity="wheel"),
    "receptance": lambda: symbogie.receptance(PAPER, np.linspace(10.0, 500.0, 50), [-1.0, 0.0, 1.0]).plot(),
    "receptance one x": lambda: symbogie.receptance(PAPER, np.linspace(10.0, 500.0, 50), [0.0]).plot(),
    "deflection": lambda: symbogie.deflection(PAPER, np.linspace(-8.0, 4.0, 61)).plot(),
    "resonances": lambda: symbogie.resonances(PAPER, fmin=40.0, fmax=110.0).plot(),
    "resonances damped": lambda: symbogie.resonances(PAPER, False, fmin=40.0, fmax=110.0).plot(),
    "coupled_poles": lambda: coupled_poles(PAPER, 40.0, 110.0).plot(),
    "damping_study": lambda: symbogie.damping_study(PAPER, [0.0, 0.5, 1.0], fmin=40.0, fmax=110.0, n_freq=100).plot(),
    "dispersion": lambda: symbogie.dispersion(PAPER.track, np.linspace(0.0, 3.0, 31)).plot(),
    "dispersion speeds": lambda: symbogie.dispersion(PAPER.track, np.linspace(0.0, 3.0, 31)).plot(speeds=[60, 1378]),
    "critical_speeds": lambda: symbogie.critical_speeds(PAPER.track).plot(),
    "critical_speeds track": lambda: symbogie.critical_speeds(PAPER.track).plot(track=PAPER.track),
    "speed_sweep": lambda: symbogie.speed_sweep(PAPER, [0.0, 100.0, 200.0], resonances=False).plot(),
    "speed_sweep resonances": lambda: symbogie.speed_sweep(PAPER, [0.0, 200.0], resonances=True, fmax=120.0).plot(),
}


@pytest.mark.parametrize("name", sorted(PLOTS))
def test_every_result_plot_reads_cleanly(name):
    import matplotlib.pyplot as plt

    out = PLOTS[name]()
    fig = (out[0] if isinstance(out, list) else out).figure
    assert text_overflows(fig) == []
    assert legend_problems(fig) == []
    plt.close(fig)
