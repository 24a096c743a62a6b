"""The live app of notebook 05: the kinematic line on the dispersion branches, the deflection, the amplification.

Three bqplot figures follow two sliders, the bogie's speed ``V`` [m/s] and a factor on
the track's damping:

* left, the branches of the undamped track's dispersion ``f_n(q)`` [Hz]
  (:func:`symbogie.dispersion`) and the kinematic line ``f = V q / 2 pi``
  (:func:`kinematic_line`): it touches the upper branch at the critical speed;
* middle, the dead-load deflection of the rail under the bogie at ``V``
  (:func:`symbogie.analysis.frf.deflection`, drawn downwards);
* right, the dynamic amplification (peak deflection over the static peak) against speed
  (:func:`symbogie.speed_sweep`, one sweep per damping, computed once and kept), the
  current speed and the critical speeds and near-tangencies marked.

A move of the speed slider costs one deflection (about a millisecond at 441 points, up to
tens of milliseconds near the critical speed) and sends the kinematic line, the deflection
curve and the speed marker; the branches and the sweep are sent only when they change.
The sweeps of the other dampings are computed from the kernel's loop after the first
figure (:meth:`SpeedSweeps.prefetch`), so that switching the damping is a lookup.
ipywidgets and bqplot are imported only when :func:`speed_app` is called.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ...analysis.dispersion import dispersion, speed_sweep
from ...analysis.frf import deflection
from ...model.validate import InputTypeError, check_real
from ...model.vehicle import Model
from .live import COLORS, Throttle
from .marks import linear_limits, send_xy, set_limits

__all__ = ["kinematic_line", "SpeedSweeps", "speed_app", "SPEED_DAMPINGS"]

#: The damping factors the app's second slider offers (times the model's track damping).
SPEED_DAMPINGS = (0.1, 0.3, 1.0)


def kinematic_line(speed: float, q_max: float, f_max: float) -> tuple[np.ndarray, np.ndarray]:
    """The kinematic line ``f = V q / 2 pi`` [Hz] from ``q = 0``, cut where it leaves ``q_max`` or ``f_max``.

    A free wave ``exp(i(q x' + Om t))`` of the track is excited by a load moving at ``V``
    where its frequency in the moving frame vanishes, ``Om = V q`` (``docs/speed.md``).

    Parameters
    ----------
    speed : float
        ``V`` [m/s], >= 0.
    q_max : float
        Largest wavenumber drawn [1/m], > 0.
    f_max : float
        Top of the frequency axis [Hz], > 0.

    Returns
    -------
    q : ndarray, shape (2,)
        [1/m] of the two ends.
    f : ndarray, shape (2,)
        [Hz] of the two ends.

    Raises
    ------
    ValueError
        For a negative or non-finite speed or non-positive limits, naming the argument.
    """
    v, q_max, f_max = check_real("speed", speed), check_real("q_max", q_max), check_real("f_max", f_max)
    if v < 0:
        raise ValueError(f"speed: must be >= 0 m/s, got {speed!r}")
    if q_max <= 0 or f_max <= 0:
        raise ValueError(f"q_max, f_max: must be > 0, got {q_max!r}, {f_max!r}")
    q_end = q_max if v == 0 else min(q_max, 2.0 * math.pi * f_max / v)
    return np.array([0.0, q_end]), np.array([0.0, v * q_end / (2.0 * math.pi)])


class SpeedSweeps:
    """:func:`symbogie.speed_sweep` of a model with its track damping scaled, one per factor, each computed once.

    Parameters
    ----------
    model : Model
        Track and vehicle (static loads on the wheels).
    speeds : array_like of float
        ``V`` [m/s] of every sweep.
    x : array_like of float
        Positions [m] of the deflection.
    """

    def __init__(self, model: Model, speeds, x):
        if not isinstance(model, Model):
            raise InputTypeError(f"model: expected a symbogie Model, got {type(model).__name__}")
        self.model, self.speeds, self.x = model, np.asarray(speeds, dtype=float), np.asarray(x, dtype=float)
        self._done: dict = {}

    def __contains__(self, damping_scale) -> bool:
        return float(damping_scale) in self._done

    def __getitem__(self, damping_scale):
        """The :class:`~symbogie.analysis.dispersion.SpeedSweep` for ``damping_scale`` [-] (computed now if needed)."""
        key = float(damping_scale)
        if key not in self._done:
            self._done[key] = speed_sweep(self.model.with_damping_scaled(key), self.speeds, x=self.x, resonances=False)
        return self._done[key]

    def prefetch(self, damping_scales, delay: float = 0.5) -> None:
        """Compute the sweeps of ``damping_scales`` later, one per turn of the running event loop.

        Without an event loop nothing is done (they are computed when first asked for).

        Parameters
        ----------
        damping_scales : iterable of float
            The damping factors [-].
        delay : float
            [s] before each sweep, after the previous one.
        """
        later = Throttle.loop_call_later()
        todo = [float(d) for d in damping_scales if float(d) not in self._done]
        if later is None or not todo:
            return

        def next_one():
            self[todo.pop(0)]
            if todo:
                later(delay, next_one)

        later(delay, next_one)


def _slider_parts(speed: float, damping_scale: float, dampings) -> dict:
    import ipywidgets as W

    style, layout = W.SliderStyle(description_width="8em"), W.Layout(width="34em")
    return {
        "speed": W.FloatSlider(
            value=speed, min=0.0, max=2000.0, step=20.0, description="V [m/s]", continuous_update=True,
            style=style, layout=layout,
        ),
        "damping": W.SelectionSlider(
            options=list(dampings), value=damping_scale, description="damping x", continuous_update=True,
            style=style, layout=layout,
        ),
    }  # fmt: skip


def _axes_figure(title: str, xs, ys, xlabel: str, ylabel: str, marks: list, width: str = "430px"):
    import bqplot as bq
    import ipywidgets as W

    return bq.Figure(
        marks=marks, title=title, animation_duration=0, scale_x=xs, scale_y=ys,
        axes=[bq.Axis(scale=xs, label=xlabel, num_ticks=5),
              bq.Axis(scale=ys, orientation="vertical", label=ylabel, label_offset="45px", num_ticks=6)],
        fig_margin={"top": 40, "bottom": 50, "left": 65, "right": 15},
        layout=W.Layout(width=width, height="360px"),
    )  # fmt: skip


def _speed_figures(disp, model: Model, x: np.ndarray, f_max: float) -> dict:
    """The three figures and the marks a move changes (see the module docstring)."""
    import bqplot as bq

    qs, fs = bq.LinearScale(min=0.0, max=float(disp.wavenumber[-1])), bq.LinearScale(min=0.0, max=f_max)
    unit = bq.LinearScale(min=0.0, max=1.0)  # for vertical lines across a figure
    names = [f"{'flat branch' if disp.flat[n] else 'branch'} {n + 1}" for n in range(disp.n_branches)]
    branches = bq.Lines(
        x=disp.wavenumber.astype(np.float32), y=disp.frequency_hz.T.astype(np.float32), scales={"x": qs, "y": fs},
        colors=list(COLORS[: disp.n_branches]), labels=names, display_legend=False,
    )  # fmt: skip
    line = bq.Lines(x=[0.0, 1.0], y=[0.0, 0.0], scales={"x": qs, "y": fs}, colors=["#666666"], line_style="dashed")
    xs, ws = bq.LinearScale(min=float(x[0]), max=float(x[-1])), bq.LinearScale(reverse=True)
    wheels = np.asarray(model.vehicle.positions, dtype=np.float32)
    axles = bq.Lines(
        x=np.repeat(wheels[:, None], 2, axis=1), y=np.tile(np.array([0.0, 1.0], np.float32), (wheels.size, 1)),
        scales={"x": xs, "y": unit}, colors=["#999999"], stroke_width=1,
    )  # fmt: skip
    curve = bq.Lines(x=x.astype(np.float32), y=np.zeros_like(x, dtype=np.float32), scales={"x": xs, "y": ws})
    vs, amps = bq.LinearScale(min=0.0, max=2000.0), bq.LinearScale(min=0.0)
    amp = bq.Lines(x=[0.0, 1.0], y=[1.0, 1.0], scales={"x": vs, "y": amps}, colors=[COLORS[0]])
    marks = bq.Lines(
        x=np.zeros((1, 2), np.float32), y=np.array([[0.0, 1.0]], np.float32), scales={"x": vs, "y": unit},
        colors=["#d62728"], line_style="dashed", stroke_width=1,
    )  # fmt: skip
    now = bq.Lines(x=[800.0, 800.0], y=[0.0, 1.0], scales={"x": vs, "y": unit}, colors=["#000000"], stroke_width=1.5)
    return {
        "figures": (
            _axes_figure("dispersion and kinematic line", qs, fs, "wavenumber q [1/m]", "frequency [Hz]",
                         [branches, line]),
            _axes_figure("", xs, ws, "x relative to the leading wheel [m]", "rail deflection [mm] (down)",
                         [axles, curve]),
            _axes_figure("", vs, amps, "speed V [m/s]", "dynamic amplification [-]", [amp, marks, now]),
        ),
        "line": line, "curve": curve, "deflection_scale": ws, "amplification": amp, "amplification_scale": amps,
        "critical": marks, "now": now,
    }  # fmt: skip


def _limits_of(scale):
    """``(min, max)`` of a bqplot scale, or None while either is unset."""
    return None if scale.min is None or scale.max is None else (scale.min, scale.max)


class _SpeedApp:
    """Callbacks of :func:`speed_app`: read the sliders, compute, draw (the state in ``box``)."""

    def __init__(self, box, model: Model, x, sweeps: SpeedSweeps, controls: dict, parts: dict, q_max, f_max):
        self.box, self.model, self.x, self.sweeps = box, model, x, sweeps
        self.controls, self.parts, self.q_max, self.f_max = controls, parts, q_max, f_max
        self.throttle = Throttle(self.refresh, 0.015, defer=True)
        self.drawn_sweep = None

    def refresh(self) -> None:
        """Update from the sliders' values and draw; an error is shown in the status line."""
        speed, damping = float(self.controls["speed"].value), float(self.controls["damping"].value)
        t0 = time.perf_counter()
        try:
            sweep = self.sweeps[damping]
            w = deflection(self.model.with_speed(speed).with_damping_scaled(damping), self.x)
        except (ValueError, RuntimeError) as exc:  # shown, not raised inside a callback
            self.box.status.value = f"<span style='color:#a00'>cannot update: {exc}</span>"
            return
        p = self.parts
        q, f = kinematic_line(speed, self.q_max, self.f_max)
        send_xy(p["line"], x=q, y=f)
        mm = 1e3 * w
        set_limits(p["deflection_scale"], linear_limits(mm, _limits_of(p["deflection_scale"]), include_zero=True))
        send_xy(p["curve"], y=mm)
        if sweep is not self.drawn_sweep:
            self._draw_sweep(sweep)
        send_xy(p["now"], x=[speed, speed])
        self.box.figures[1].title = f"V = {speed:.0f} m/s, damping x{damping:g}"
        self.box.status.value = (
            f"V = {speed:.0f} m/s, damping x{damping:g}: largest deflection {mm.max():.3f} mm at x = "
            f"{self.x[int(np.argmax(w))]:.2f} m, amplification {float(w.max()) / sweep.static_peak:.3f} "
            f"<span style='color:#555'>(update {1e3 * (time.perf_counter() - t0):.0f} ms)</span>"
        )
        self.box.last = {"speed": speed, "damping_scale": damping, "deflection": w, "sweep": sweep}

    def _draw_sweep(self, sweep) -> None:
        p = self.parts
        set_limits(p["amplification_scale"], linear_limits(sweep.amplification, include_zero=True))
        send_xy(p["amplification"], x=sweep.speed, y=sweep.amplification)
        lines = [*sweep.critical_speeds.speed, *(s["speed"] for s in sweep.critical_speeds.near_tangencies)]
        n_crit = len(sweep.critical_speeds.speed)
        colors = ["#d62728"] * n_crit + ["#2ca02c"] * (len(lines) - n_crit)
        xs = np.repeat(np.asarray(lines or [0.0], dtype=float)[:, None], 2, axis=1)
        send_xy(p["critical"], x=xs, y=np.tile([0.0, 1.0], (xs.shape[0], 1)), colors=colors or ["#d62728"],
                visible=bool(lines))  # fmt: skip
        self.drawn_sweep = sweep


def speed_app(model: Model, speed: float = 800.0, damping_scale: float = 0.3, dampings=SPEED_DAMPINGS,
              wavenumber=None, x=None, speeds=None, f_max: float = 1100.0):  # fmt: skip
    """The ipywidgets UI of notebook 05: two sliders and three bqplot figures (see the module docstring).

    Parameters
    ----------
    model : Model
        Track and vehicle (e.g. :func:`symbogie.presets.mazilu_gheti`).
    speed : float
        Starting ``V`` [m/s], 0 to 2000 (the slider's range, steps of 20).
    damping_scale : float
        Starting damping factor, one of ``dampings``.
    dampings : sequence of float
        The damping factors the second slider offers.
    wavenumber : array_like of float, optional
        ``q`` [1/m] of the dispersion branches (default 400 points over 0.001-6 1/m).
    x : array_like of float, optional
        Positions [m] of the deflection (default 441 points over -14..8 m).
    speeds : array_like of float, optional
        ``V`` [m/s] of the amplification curve (default 81 points over 0-2000 m/s).
    f_max : float
        Top of the dispersion figure [Hz].

    Returns
    -------
    ipywidgets.VBox
        With attributes ``controls`` (the two sliders by name), ``figures`` (the three bqplot
        Figures), ``status`` (the line under them), ``refresh()`` (update now), ``sweeps``
        (the :class:`SpeedSweeps`) and ``last`` (what was drawn: speed, damping, deflection, sweep).

    Raises
    ------
    InputTypeError
        If ``model`` is not a Model.
    ValueError
        For a starting damping not among ``dampings`` or a speed outside 0-2000 m/s.
    """
    import ipywidgets as W

    if not isinstance(model, Model):
        raise InputTypeError(f"model: expected a symbogie Model, got {type(model).__name__}")
    dampings = tuple(float(d) for d in dampings)
    if float(damping_scale) not in dampings:
        raise ValueError(f"damping_scale: expected one of {dampings}, got {damping_scale!r}")
    if not 0.0 <= check_real("speed", speed) <= 2000.0:
        raise ValueError(f"speed: must be within 0-2000 m/s (the slider's range), got {speed!r}")
    q = np.linspace(1e-3, 6.0, 400) if wavenumber is None else np.asarray(wavenumber, dtype=float)
    x = np.linspace(-14.0, 8.0, 441) if x is None else np.asarray(x, dtype=float)
    sweeps = SpeedSweeps(model, np.linspace(0.0, 2000.0, 81) if speeds is None else speeds, x)
    controls = _slider_parts(float(speed), float(damping_scale), dampings)
    parts = _speed_figures(dispersion(model.track, q), model, x, f_max)
    box = W.VBox()
    box.controls, box.figures, box.sweeps, box.last = controls, parts["figures"], sweeps, None
    box.status = W.HTML()
    app = _SpeedApp(box, model, x, sweeps, controls, parts, float(q[-1]), f_max)
    for widget in controls.values():
        widget.observe(lambda *_: app.throttle(), names="value")
    row = W.HBox(list(parts["figures"]), layout=W.Layout(flex_flow="row wrap"))
    box.children = [controls["speed"], controls["damping"], row, box.status]
    box.refresh = app.refresh
    app.refresh()  # the first figure now: speed_app returns a drawn app
    sweeps.prefetch(d for d in dampings if d != float(damping_scale))
    return box
