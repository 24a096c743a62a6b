"""The live app of notebook 03: ipywidgets sliders and dropdowns, two bqplot figures, the :class:`Throttle`.

Speed. The live figure is drawn in the browser by bqplot: a slider move sends the
new curves (float32 arrays, binary) and the browser redraws them; the kernel spends
a few tens of milliseconds on an update (FRFs of three wheels at 2000 frequencies, then
the poles in one jump, :func:`~symbogie.app.widgets.state.jump_poles`) and nothing on
drawing. The curves are sent as soon as they are known, the pole marks and the table of
poles and peaks under the figures together once the poles are. The measurement is
``benchmarks/browser.py`` (``docs/performance.md``). ipywidgets and bqplot are imported
only when :func:`make_app` is called.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ...model.validate import InputTypeError, check_type
from ...model.validate import check_real as _real
from .marks import log_limits, round_ticks, send_xy, set_limits
from .sets import QUANTITIES, damping_slider_to_scale, parameter_sets, scale_to_damping_slider
from .state import PlotData, State, check_state, update
from .static import pole_limits

__all__ = ["Throttle", "make_app", "COLORS", "APP_MAX_WHEELS"]

# --------------------------------------------------------------------------- throttling


class Throttle:
    """Call ``func`` for the newest arguments, at most once per ``interval`` after the last call ended.

    A slider with ``continuous_update`` sends a value every few milliseconds while it is
    dragged, faster than an update takes. Calling ``func`` for every value would queue a
    backlog (the picture would trail the hand by more and more). A Throttle runs ``func``
    at once when it has been idle for ``interval``; otherwise it only remembers the newest
    arguments and runs ``func`` once for them when ``interval`` has passed since the last
    call ended (a trailing call). Values overtaken meanwhile are dropped, never queued.

    Parameters
    ----------
    func : callable
        Called with the arguments of the newest call.
    interval : float
        [s] of idle time between the end of one call and the start of the next.
    clock : callable, optional
        Monotonic time [s] (default :func:`time.monotonic`).
    call_later : callable, optional
        ``call_later(delay_s, callback)`` schedules the trailing call; default the running
        asyncio loop's (a Jupyter kernel's). Without one every call runs at once.
    defer : bool
        Where there is a ``call_later``, run even a call that finds the Throttle idle from
        the loop (``call_later(0, ...)``) instead of inside the caller. In a kernel the
        caller is the handler of the slider's message: it then returns at once, the kernel
        reports itself idle, and the browser sends the next slider value while the update
        runs (ipywidgets sends a widget's next change only once the kernel has finished
        handling the previous one), so the newest value is waiting when the update ends.

    Attributes
    ----------
    calls : int
        How many times ``func`` ran.
    """

    def __init__(self, func, interval: float = 0.04, clock=time.monotonic, call_later=None, defer: bool = False):
        if not callable(func):
            raise InputTypeError(f"func: expected a callable, got {func!r}")
        interval = _real("interval", interval)
        if interval < 0:
            raise ValueError(f"interval: must be >= 0 s, got {interval!r}")
        self.func, self.interval, self.clock, self.defer = func, interval, clock, bool(defer)
        self._call_later = call_later
        self._pending = None
        self._timer = None
        self._last_end = -math.inf
        self.calls = 0

    @staticmethod
    def loop_call_later():
        """The running asyncio loop's ``call_later`` (a Jupyter kernel's), or None outside a loop."""
        import asyncio

        try:
            return asyncio.get_running_loop().call_later
        except RuntimeError:
            return None

    def __call__(self, *args) -> None:
        """Submit new arguments: run now if idle long enough, else once later for the newest ones."""
        self._pending = args
        if self._timer is not None:
            return
        later = self._call_later or self.loop_call_later()
        wait = self._last_end + self.interval - self.clock()
        if later is None or (wait <= 0 and not self.defer):
            self._run()
        else:
            self._timer = later(max(wait, 0.0), self._fire)

    @property
    def idle(self) -> bool:
        """No call waiting to run."""
        return self._timer is None and self._pending is None

    def _fire(self) -> None:
        self._timer = None
        if self._pending is not None:
            self._run()

    def _run(self) -> None:
        args, self._pending = self._pending, None
        try:
            self.func(*args)
        finally:
            self.calls += 1
            self._last_end = self.clock()


# --------------------------------------------------------------------------- the app: layout

#: Line colours of wheels 1-8 (matplotlib's C0-C7, as in :func:`draw`).
COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f")
#: Most wheels the app's slider offers (more if the starting state has more).
APP_MAX_WHEELS = 4


def _controls(state: State, sets: dict, max_wheels: int, fixed_wheels: bool) -> dict:
    """The input widgets by field name (layout only: no callbacks)."""
    import ipywidgets as W

    # one style and one layout object shared by the sliders (and one by the dropdowns): every
    # object is a widget model the browser creates before the page shows
    style = W.SliderStyle(description_width="11em")
    layout = W.Layout(width="34em")

    def slider(kind, **kw):
        return kind(continuous_update=True, style=style, layout=layout, **kw)

    spec_to_label = {repr(v): k for k, v in sets.items()}
    from ipywidgets.widgets.widget_description import DescriptionStyle

    menu_style = DescriptionStyle(description_width="11em")
    defaults = list(state.spacings) + [2.25] * max_wheels
    longest = max(6.0, math.ceil(1.2 * max(defaults)))
    return {
        "damping": slider(
            W.FloatSlider,
            value=scale_to_damping_slider(state.damping_scale),
            min=0.0,
            max=1.0,
            step=0.005,
            description="damping (slider)",
            readout=False,
        ),
        "speed": slider(W.FloatSlider, value=state.speed, min=5.0, max=150.0, step=1.0, description="speed V [m/s]"),
        "n_wheels": slider(
            W.IntSlider,
            value=state.n_wheels,
            min=1,
            max=max_wheels,
            step=1,
            description="number of wheels",
            disabled=fixed_wheels,  # bogie frames carry a given set of wheels
        ),
        "spacings": [
            slider(
                W.FloatSlider,
                value=defaults[i],
                min=0.5,
                max=longest,
                step=0.05,
                description=f"spacing a{i + 1}{i + 2} [m]",
            )
            for i in range(max_wheels - 1)
        ],
        "quantity": W.Dropdown(
            options=[(QUANTITIES[k][1].split(" |")[0], k) for k in QUANTITIES],
            value=state.quantity,
            description="quantity",
            style=menu_style,
            layout=layout,
        ),
        "parameter_set": W.Dropdown(
            options=list(sets),
            value=spec_to_label.get(repr(state.parameter_set), list(sets)[0]),
            description="parameter set",
            style=menu_style,
            layout=W.Layout(width="46em"),
        ),
    }


def _live_figures(state: State) -> dict:
    """The two bqplot figures and their marks, drawn in the browser (:func:`_draw_curves`, :func:`_draw_poles`)."""
    import bqplot as bq
    import ipywidgets as W

    xs, ys, unit = bq.LinearScale(min=state.fmin, max=state.fmax), bq.LogScale(), bq.LinearScale(min=0.0, max=1.0)
    lines = bq.Lines(
        x=np.zeros(2, np.float32), y=np.ones((1, 2), np.float32), scales={"x": xs, "y": ys}, colors=list(COLORS)
    )
    vlines = bq.Lines(
        x=np.zeros((1, 2), np.float32), y=np.array([[0.0, 1.0]], np.float32), scales={"x": xs, "y": unit},
        colors=["#999999"], line_style="dotted", stroke_width=1,
    )  # fmt: skip
    peaks = bq.Scatter(
        x=[], y=[], scales={"x": xs, "y": ys}, marker="triangle-down", colors=[COLORS[0]], default_size=48
    )
    margin = {"top": 40, "bottom": 50, "left": 90, "right": 20}
    frf_fig = bq.Figure(
        marks=[vlines, lines, peaks],
        axes=[
            bq.Axis(scale=xs, label="frequency f [Hz]", tick_values=round_ticks(state.fmin, state.fmax)),
            bq.Axis(scale=ys, orientation="vertical", label="", tick_format=".3~g", label_offset="70px"),
        ],
        fig_margin=margin, animation_duration=0, layout=W.Layout(width="640px", height="380px"),
        scale_x=xs, scale_y=unit,  # the figure's own (interaction) scales: ours, not two more models
    )  # fmt: skip
    pxs, pys = bq.LinearScale(min=60.0, max=80.0), bq.LinearScale(min=-0.3, max=6.0)
    axis0 = bq.Lines(x=[0.0, 1.0], y=[0.0, 0.0], scales={"x": unit, "y": pys}, colors=["#444"])
    trail = bq.Lines(  # one SVG path per pole: far cheaper to redraw than a marker per earlier position
        x=np.zeros((1, 2), np.float32), y=np.zeros((1, 2), np.float32), scales={"x": pxs, "y": pys},
        colors=["#aaaaaa"], stroke_width=2, visible=False,
    )  # fmt: skip
    poles = bq.Scatter(x=[], y=[], scales={"x": pxs, "y": pys}, marker="cross", colors=["#000000"], default_size=90)
    pole_fig = bq.Figure(
        marks=[axis0, trail, poles],
        axes=[
            bq.Axis(scale=pxs, label="Re f [Hz]", num_ticks=6),
            bq.Axis(scale=pys, orientation="vertical", label="Im f [Hz] (decay rate / 2π)", label_offset="45px"),
        ],
        title="poles of the coupled system", fig_margin={**margin, "left": 70}, animation_duration=0,
        layout=W.Layout(width="420px", height="380px"), scale_x=pxs, scale_y=pys,
    )  # fmt: skip
    return {
        "frf_figure": frf_fig, "pole_figure": pole_fig, "lines": lines, "vlines": vlines, "peaks": peaks,
        "y_axis": frf_fig.axes[1], "pole_scales": (pxs, pys), "trail": trail, "poles": poles,
    }  # fmt: skip


# --------------------------------------------------------------------------- the app: drawing


def _draw_curves(parts: dict, state: State, frequency_hz, magnitude, ylabel: str, peaks_hz) -> None:
    """Send the FRF curves and their peaks to the bqplot marks of :func:`_live_figures` (one message a mark)."""
    f32 = np.float32
    ys = parts["y_axis"].scale
    current = (ys.min, ys.max) if ys.min is not None and ys.max is not None else None
    set_limits(ys, log_limits(magnitude, current))
    send_xy(parts["lines"], x=frequency_hz, y=magnitude.T)  # the grid only changes with the band: not re-sent
    fp = [np.asarray(v, dtype=float) for v in peaks_hz]
    yp = [np.interp(v, frequency_hz, magnitude[:, i]) for i, v in enumerate(fp)]
    with parts["peaks"].hold_sync():  # one mark for all wheels: colours repeat per point, in wheel order
        parts["peaks"].x = np.concatenate([np.zeros(0), *fp]).astype(f32)
        parts["peaks"].y = np.concatenate([np.zeros(0), *yp]).astype(f32)
        parts["peaks"].colors = [COLORS[i % len(COLORS)] for i, v in enumerate(fp) for _ in v] or [COLORS[0]]
    parts["y_axis"].label = ylabel
    parts["frf_figure"].title = f"damping x{state.damping_scale:.3g}, V = {state.speed:.0f} m/s"


def _draw_poles(parts: dict, data: PlotData, trail=()) -> None:
    """Send the poles of ``data`` (dotted lines at their real parts, the pole plane, the trail) to the marks."""
    f32 = np.float32
    p = data.poles_hz
    vx = np.repeat(p.real[:, None], 2, axis=1).astype(f32) if p.size else np.zeros((1, 2), f32)
    old = np.asarray(parts["vlines"].x)
    if old.shape != vx.shape or np.max(np.abs(old - vx)) > 0.02:  # < 0.02 Hz: below a pixel, not re-sent
        with parts["vlines"].hold_sync():
            parts["vlines"].x = vx
            if np.shape(parts["vlines"].y) != vx.shape:
                parts["vlines"].y = np.tile(np.array([0.0, 1.0], f32), (vx.shape[0], 1))
            parts["vlines"].visible = bool(p.size)
    for scale, limits in zip(parts["pole_scales"], pole_limits(data), strict=True):
        set_limits(scale, limits)
    earlier = [np.asarray(t) for t in trail if np.shape(t) == p.shape]
    paths = np.stack(earlier + [p], axis=1) if earlier and p.size else np.zeros((1, 2), complex)  # (pole, time)
    with parts["trail"].hold_sync():
        parts["trail"].x, parts["trail"].y = paths.real.astype(f32), paths.imag.astype(f32)
        parts["trail"].visible = bool(earlier and p.size)
    with parts["poles"].hold_sync():
        parts["poles"].x, parts["poles"].y = p.real.astype(f32), p.imag.astype(f32)


def _legend_html(data: PlotData) -> str:
    """The legends as text beside the figures (a legend inside a plot would cover curves)."""
    wheels = " &nbsp; ".join(
        f"<span style='color:{COLORS[i % len(COLORS)]}'>&#9632; wheel {i + 1}</span>: {len(fp)} peak(s) "
        f"({', '.join(f'{v:.1f}' for v in fp)} Hz)"
        for i, fp in enumerate(data.peaks_hz)
    )
    rows = "".join(
        f"<tr><td>pole {k + 1}</td><td>{q.real:.2f} {'+' if q.imag >= 0 else '-'} {abs(q.imag):.3f}i Hz</td>"
        f"<td>&zeta; = {q.imag / abs(q):.4f}</td></tr>"
        for k, q in enumerate(data.poles_hz)
    )
    return (
        f"<div>{wheels} &nbsp; (&#9660; peaks, dotted lines: Re f of the poles)</div>"
        "<table style='font-size:90%'><tr><th>×</th><th>complex frequency f</th><th>damping ratio</th></tr>"
        f"{rows}</table>"
    )


# --------------------------------------------------------------------------- the app: callbacks


class _App:
    """Callbacks of :func:`make_app`: read the widgets, update, draw; state in ``box`` (the VBox)."""

    def __init__(self, box, state: State, sets: dict, controls: dict, parts: dict, html: dict, throttle_s: float):
        self.box, self.base, self.sets, self.controls, self.parts, self.html = box, state, sets, controls, parts, html
        self.throttle = Throttle(self.refresh, throttle_s, defer=True)

    def damping_scale(self) -> float:
        """The damping slider's scale; the starting damping itself while the slider is on its starting step.

        The browser rounds a slider's value to its step and sends it back when the page
        shows the slider: the starting position of a damping of 1 (0.8998) comes back as 0.9.
        That step still means the starting damping, so the page's first figure is not
        recomputed for a rounding.
        """
        slider = self.controls["damping"]
        start = scale_to_damping_slider(self.base.damping_scale)
        if abs(slider.value - start) <= 0.5 * slider.step:
            return self.base.damping_scale
        return damping_slider_to_scale(slider.value)

    def state(self) -> State:
        c, n = self.controls, self.controls["n_wheels"].value
        return State(
            parameter_set=self.sets[c["parameter_set"].value],
            damping_scale=self.damping_scale(),
            speed=c["speed"].value,
            n_wheels=n,
            spacings=tuple(sl.value for sl in c["spacings"][: n - 1]),
            quantity=c["quantity"].value,
            fmin=self.base.fmin,
            fmax=self.base.fmax,
            n_freq=self.base.n_freq,
        )

    def enable_spacings(self) -> None:
        """Enable the spacing sliders the number of wheels uses, disable the others."""
        c = self.controls
        for i, sl in enumerate(c["spacings"]):
            sl.disabled = i >= c["n_wheels"].value - 1

    def changed(self, *_) -> None:
        """Any widget moved: enable the spacings in use now, update through the throttle (if the state changed)."""
        self.enable_spacings()
        if self.box.last is not None and self.state() == self.box.last.state and self.throttle.idle:
            return  # a value the browser rounded to the slider's step, nothing to draw
        self.throttle()

    def refresh(self) -> None:
        """Update from the widgets' values and draw; an error is shown in the status line."""
        box, st = self.box, self.state()
        self.html["damping"].value = f"damping scale = <b>{st.damping_scale:.4g}</b> x nominal"
        t0 = time.perf_counter()
        try:  # the curves go to the browser as soon as they are known, the poles follow
            data = update(st, box.last, on_curves=lambda *curves: _draw_curves(self.parts, *curves))
        except (ValueError, RuntimeError) as exc:  # shown, not raised inside a callback
            self.html["status"].value = f"<span style='color:#a00'>cannot update: {exc}</span>"
            return
        t1 = time.perf_counter()
        if data.how in ("fresh", "refined"):
            box.trail = []
        _draw_poles(self.parts, data, box.trail)
        box.trail = (box.trail + [data.poles_hz])[-30:]
        box.last = data
        note = f" &nbsp;|&nbsp; <span style='color:#a60'>{data.note}</span>" if data.note else ""
        # the table of poles and peaks goes with the pole marks (one message for it and the status
        # line), so what it says is what the figure shows; its box has a fixed height, so a new
        # text does not move the page below it
        self.html["status"].value = (
            _legend_html(data)
            + f"<div style='color:#555'>poles {data.how}; update {1e3 * (t1 - t0):.0f} ms (curves sent on the way), "
            + f"poles sent in {1e3 * (time.perf_counter() - t1):.0f} ms{note}</div>"
        )


def make_app(initial: State | None = None, include_candidates: bool = True, throttle_s: float = 0.015):
    """The ipywidgets UI of notebook 03: sliders, dropdowns and two bqplot figures.

    Parameters
    ----------
    initial : State, optional
        Starting values (default :class:`State()`: printed set, nominal damping, 60 m/s, 3 wheels);
        ``State.from_model(model)`` starts from a model of one's own (bogie frames and a car
        body are kept; the number of wheels is then fixed), listed first in the parameter sets.
    include_candidates : bool
        List the audit's candidate sets in the parameter-set dropdown.
    throttle_s : float
        [s] between the end of one update and the start of the next while a slider is
        dragged (:class:`Throttle`): long enough for the kernel to read the slider values
        that queued up during an update (only the newest is used), short enough to add
        little to the response after the slider is released.

    Returns
    -------
    ipywidgets.VBox
        With attributes ``controls`` (dict of the widgets by field name), ``figures``
        (the two bqplot Figures), ``refresh()`` (update from the widgets' values now),
        ``last`` (the last :class:`PlotData`) and ``trail`` (earlier pole arrays).

    Raises
    ------
    InputTypeError
        If ``initial`` is not a :class:`State` or one of its values has the wrong type.
    ValueError
        For a bad value of ``initial``, naming the field.
    """
    import ipywidgets as W

    state = State() if initial is None else check_type("initial", initial, State, "a symbogie.app.widgets.State")
    check_state(state)
    base = state.model()  # every value checked up front, with the field's name
    sets = parameter_sets(include_candidates)
    if repr(state.parameter_set) not in {repr(v) for v in sets.values()}:
        v = base.vehicle
        parts_of = ", bogie frames" if v.bogies else ""
        parts_of += ", car body" if v.body is not None else ""
        sets = {f"the model given ({v.n_wheels} wheels{parts_of})": state.parameter_set, **sets}
    controls = _controls(state, sets, max(APP_MAX_WHEELS, state.n_wheels), bool(base.vehicle.bogies))
    parts = _live_figures(state)
    from ipywidgets.widgets.widget_string import HTMLStyle

    plain, text_style = W.Layout(), HTMLStyle()  # shared: fewer widget models to create in the browser
    rows = max(APP_MAX_WHEELS, state.n_wheels) + 4  # legend, table head, a pole per wheel, status line
    status = W.HTML(layout=W.Layout(height=f"{1.6 * rows:.1f}em", overflow="auto"), style=text_style)
    html = {"damping": W.HTML(layout=plain, style=text_style), "status": status}
    box = W.VBox(layout=plain)
    app = _App(box, state, sets, controls, parts, html, throttle_s)
    for name in ("damping", "speed", "n_wheels", "spacings", "quantity", "parameter_set"):
        for w in controls[name] if name == "spacings" else [controls[name]]:
            w.observe(app.changed, names="value")
    box.children = [
        W.HBox([controls["damping"], html["damping"]], layout=plain),
        controls["speed"],
        controls["n_wheels"],
        *controls["spacings"],
        controls["quantity"],
        controls["parameter_set"],
        W.HBox([parts["frf_figure"], parts["pole_figure"]], layout=plain),
        html["status"],
    ]
    box.controls, box.figures = controls, (parts["frf_figure"], parts["pole_figure"])
    box.last, box.trail, box.refresh = None, [], app.refresh
    app.enable_spacings()
    app.refresh()  # the first figure now, not from the loop: make_app returns a drawn app
    return box
