"""The live app of notebook 08: a rail on sleepers, its receptance, a moving load's sidebands, sleeper passing.

Three sliders, the support spacing ``d`` [m], the pad stiffness ``k_p`` [N/m per support]
and the speed ``V`` [m/s], move three bqplot figures:

* left, the stationary point receptance ``|G(x0, x0)|`` [m/N] over a sleeper (``x0 = 0``) and at
  midspan (``x0 = d/2``) (:func:`symbogie.periodic.receptance`, closed form) against the smeared
  continuous track with the same support per metre, and the pinned-pinned frequency
  (:func:`receptance_curves`);
* middle, the amplitudes ``|a_n|`` [m/N] of a harmonic load of frequency ``f0`` moving at ``V``
  over the supports, drawn at ``f0 + n V / d`` (:func:`sideband_lines`,
  :func:`symbogie.periodic.moving_receptance` at one frequency);
* right, the sleeper-passing force ``|P_n|`` [kN] of the leading wheel against speed
  (:func:`symbogie.periodic.sleeper_passing` over a speed grid, :class:`PassingSweeps`), the
  speeds where ``n V / d`` meets the wheel-on-track (P2) frequency of the smeared track dashed
  (:func:`p2_frequency`), the current speed marked.

What a move costs (docs/periodic.md for the methods): the receptance curves and the pinned-pinned
frequency a few milliseconds (closed form), one moving receptance about ten; these are computed
in the move's update. After the figures are drawn, the kernel's event loop computes, one piece per
turn and each kept, the sidebands at every speed of the slider (so that a move of the speed slider
is a lookup), then the sweep over speed, one harmonic balance per speed (about 15 ms for one
wheel): once per spacing and pad stiffness, so that a move back to an earlier track is a lookup.
ipywidgets and bqplot are imported only when :func:`sleepers_app` is called.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, replace

import numpy as np

from ...analysis.periodic.stationary import pinned_pinned_frequency
from ...analysis.resonance import resonances
from ...model.track import Spring, Track
from ...model.validate import InputTypeError, check_real
from ...model.vehicle import Model
from ...numeric.receptance import receptance as continuous_receptance
from ...periodic import moving_receptance, receptance, sleeper_passing
from .live import COLORS, Throttle
from .marks import linear_limits, log_limits, send_xy, set_limits

__all__ = [
    "SLEEPER_SPACINGS",
    "SLEEPER_PADS_MN",
    "SLEEPER_SPEEDS",
    "PASSING_HARMONICS",
    "PASSING_RTOL",
    "SIDEBAND_RTOL",
    "ReceptanceCurves",
    "PassingSweeps",
    "sleeper_track",
    "smeared_track",
    "receptance_curves",
    "sideband_lines",
    "p2_frequency",
    "passing_harmonics",
    "sleepers_app",
]

#: The spacing slider [m]: (min, max, step).
SLEEPER_SPACINGS = (0.4, 0.8, 0.05)
#: The pad-stiffness slider [MN/m per support]: (min, max, step).
SLEEPER_PADS_MN = (40.0, 800.0, 20.0)
#: The speed slider [m/s]: (min, max, step); the sweeps of the right figure use the same grid (V > 0).
SLEEPER_SPEEDS = (0.0, 120.0, 2.0)
#: Harmonics of the sweeps' harmonic balance and tolerance of their wavenumber integrals.
PASSING_HARMONICS, PASSING_RTOL = 2, 1e-4
#: Tolerance of the middle figure's moving receptance.
SIDEBAND_RTOL = 1e-4


def sleeper_track(track: Track, spacing: float, pad_stiffness: float) -> Track:
    """``track`` with supports every ``spacing`` and the top spring's stiffness ``pad_stiffness`` (values per support).

    Every other value per support (the pad's damping, the sleeper's mass, the ballast) is kept,
    so a wider spacing gives less support per metre.

    Parameters
    ----------
    track : Track
        On discrete supports, its chain starting with a spring (the pad).
    spacing : float
        ``d`` [m], finite, > 0.
    pad_stiffness : float
        ``k_p`` [N/m] per support, finite, > 0.

    Returns
    -------
    Track

    Raises
    ------
    InputTypeError
        If ``track`` is not a Track.
    ValueError
        For a continuous track, a chain not starting with a spring, or a bad spacing or stiffness.
    """
    if not isinstance(track, Track):
        raise InputTypeError(f"track: expected a symbogie Track, got {type(track).__name__}")
    if not track.is_discrete:
        raise ValueError("track: needs a track on discrete supports (spacing set), got a continuous one")
    pad = track.support[0]
    if not isinstance(pad, Spring):
        raise ValueError(f"track.support[0]: the pad must be a Spring, got {type(pad).__name__}")
    k = check_real("pad_stiffness", pad_stiffness)
    if not k > 0:
        raise ValueError(f"pad_stiffness: must be > 0 N/m, got {pad_stiffness!r}")
    return Track(track.rail, (replace(pad, stiffness=k), *track.support[1:]), spacing=spacing)


def smeared_track(track: Track) -> Track:
    """The continuous track with the same support per metre (:meth:`Track.smeared`), without the rail's loss factor.

    The continuous kernels have no rail loss factor (docs/periodic.md, section 1); on a
    continuous support every point of the rail is damped by the support, so it matters little.

    Parameters
    ----------
    track : Track
        On discrete supports.

    Returns
    -------
    Track
        Continuous, ``rail.loss_factor = 0``.
    """
    smeared = track.smeared()
    return replace(smeared, rail=replace(smeared.rail, loss_factor=0.0))


@dataclass(frozen=True)
class ReceptanceCurves:
    """The left figure's data: point receptances of the discrete and the smeared track.

    Attributes
    ----------
    frequency_hz : ndarray, shape (n,)
        [Hz].
    over_sleeper, midspan, smeared : ndarray, shape (n,)
        ``|G(x0, x0)|`` [m/N] at ``x0 = 0`` and ``x0 = d/2``, and ``|G(0)|`` of :func:`smeared_track`.
    pinned_pinned_hz : float
        The pinned-pinned frequency [Hz] of the discrete track.
    """

    frequency_hz: np.ndarray
    over_sleeper: np.ndarray
    midspan: np.ndarray
    smeared: np.ndarray
    pinned_pinned_hz: float


def receptance_curves(track: Track, frequency_hz) -> ReceptanceCurves:
    """``|G|`` over a sleeper, at midspan and of the smeared track, and the pinned-pinned frequency.

    :func:`symbogie.periodic.receptance` (docs/periodic.md, :eq:`eq-stationary`) at the load,
    the continuous receptance of :func:`smeared_track` at ``V = 0`` and
    :func:`symbogie.analysis.periodic.stationary.pinned_pinned_frequency`.

    Parameters
    ----------
    track : Track
        On discrete supports.
    frequency_hz : array_like
        [Hz], > 0.

    Returns
    -------
    ReceptanceCurves
    """
    f = np.asarray(frequency_hz, dtype=float)
    d = float(track.spacing)
    over = np.asarray(receptance(track, f, [0.0], load_position=0.0))[:, 0]
    mid = np.asarray(receptance(track, f, [0.5 * d], load_position=0.5 * d))[:, 0]
    cont = continuous_receptance(smeared_track(track), f, [0.0], speed=0.0)[:, 0]
    return ReceptanceCurves(f, np.abs(over), np.abs(mid), np.abs(cont), pinned_pinned_frequency(track))


def sideband_lines(track: Track, load_frequency_hz: float, speed: float, harmonics: int = 3,
                   rtol: float = SIDEBAND_RTOL):
    """Where and how strongly a moving harmonic load drives the rail under it: ``f0 + n V / d`` and ``|a_n|``.

    A force ``F exp(i 2 pi f0 t)`` at ``x' = V t`` moves the rail under it as
    ``F exp(i 2 pi f0 t) sum_n a_n exp(i 2 pi n V t / d)`` (docs/periodic.md, :eq:`eq-moving-an`;
    :func:`symbogie.periodic.moving_receptance`): harmonic ``n`` is at ``f0 + n V / d``.

    Parameters
    ----------
    track : Track
        On discrete supports.
    load_frequency_hz : float
        ``f0`` [Hz], > 0.
    speed : float
        ``V`` [m/s], >= 0.
    harmonics : int
        ``H``: ``n = -H..H``.
    rtol : float
        Tolerance of the wavenumber integrals relative to ``|G(0, 0)|`` (:data:`SIDEBAND_RTOL`:
        far below a pixel, and a third of the time of the default ``1e-6``).

    Returns
    -------
    frequency_hz : ndarray, shape (2H + 1,)
        ``f0 + n V / d`` [Hz].
    amplitude : ndarray, shape (2H + 1,)
        ``|a_n|`` [m/N] (0 for ``n != 0`` at ``V = 0``).
    """
    r = moving_receptance(track, [load_frequency_hz], speed, load_position=0.0, harmonics=harmonics, rtol=rtol)
    return load_frequency_hz + r.harmonics * speed / float(track.spacing), np.abs(r.amplitude[0])


def p2_frequency(model: Model, fmin: float = 15.0, fmax: float = 150.0) -> float:
    """The lowest wheel-on-track (P2) resonance [Hz] of ``model`` on its smeared track, at rest.

    :func:`symbogie.resonances` of the vehicle on :func:`smeared_track` (speed 0.1 m/s, damped,
    without its argument-principle check: a tenth of the time), the real part of its lowest pole: a
    sleeper-passing harmonic ``n V / d`` resonates near it (docs/periodic.md, section 6). Over the
    app's sliders the preset's wheelset has it at 34-55 Hz.

    Parameters
    ----------
    model : Model
        A vehicle on a discretely supported track.
    fmin, fmax : float
        The band [Hz] searched.

    Returns
    -------
    float
        [Hz], or nan if no resonance lies in the band.
    """
    smeared = Model(smeared_track(model.track), replace(model.vehicle, speed=0.1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        found = np.asarray(resonances(smeared, fmin=fmin, fmax=fmax, check=False), dtype=float)
    return float(found.min()) if found.size else math.nan


def passing_harmonics(model: Model, speed: float, harmonics: int = PASSING_HARMONICS,
                      rtol: float = PASSING_RTOL) -> np.ndarray:  # fmt: skip
    """``|P_n|`` [N], ``n = 1..H``, of the leading wheel's sleeper-passing force at ``speed``.

    :func:`symbogie.periodic.sleeper_passing` (docs/periodic.md, :eq:`eq-sleeper-passing`) of
    ``model`` at ``V = speed``: the contact force is ``P(t) = sum_n P_n exp(i 2 pi n V t / d)``.

    Parameters
    ----------
    model : Model
        A vehicle on a discretely supported track.
    speed : float
        ``V`` [m/s], > 0.
    harmonics : int
        ``H`` of the harmonic balance.
    rtol : float
        Tolerance of its wavenumber integrals.

    Returns
    -------
    ndarray, shape (H,)
    """
    r = sleeper_passing(model.with_speed(speed), harmonics=harmonics, rtol=rtol)
    return np.abs(r.contact_force[0, harmonics + 1:])


class PassingSweeps:
    """:func:`passing_harmonics` over a speed grid, one sweep per track, computed a speed at a time and kept.

    Parameters
    ----------
    model : Model
        The vehicle and the base track; each sweep puts the vehicle on ``track_of(key)``.
    speeds : array_like of float
        ``V`` [m/s] of every sweep, > 0.
    track_of : callable
        ``key -> Track``.
    """

    def __init__(self, model: Model, speeds, track_of):
        self.model, self.speeds, self.track_of = model, np.asarray(speeds, dtype=float), track_of
        self._values: dict = {}
        self._p2: dict = {}

    def done(self, key) -> int:
        """How many speeds of the sweep of ``key`` are computed.

        Parameters
        ----------
        key : hashable
            The track's key (the app's: ``(spacing [m], pad stiffness [MN/m])``).

        Returns
        -------
        int
        """
        return len(self._values.get(key, ()))

    def complete(self, key) -> bool:
        """The whole sweep of ``key`` is computed.

        Parameters
        ----------
        key : hashable
            The track's key.

        Returns
        -------
        bool
        """
        return self.done(key) == self.speeds.size

    def step(self, key) -> None:
        """Compute the next piece of the sweep of ``key``: the P2 frequency first, then one speed per call.

        Parameters
        ----------
        key : hashable
            The track's key.
        """
        model = Model(self.track_of(key), self.model.vehicle)
        if key not in self._p2:
            self._p2[key] = p2_frequency(model)
            self._values[key] = []
            return
        k = self.done(key)
        if k < self.speeds.size:
            self._values[key].append(passing_harmonics(model, float(self.speeds[k])))

    def sweep(self, key) -> tuple:
        """What is computed so far of the sweep of ``key``.

        Parameters
        ----------
        key : hashable
            The track's key.

        Returns
        -------
        speeds : ndarray, shape (n_done,)
            [m/s].
        force : ndarray, shape (H, n_done)
            ``|P_n|`` [N], ``n = 1..H`` (:func:`passing_harmonics`).
        p2_hz : float
            :func:`p2_frequency` [Hz] (nan until computed).
        """
        values = self._values.get(key, [])
        table = np.array(values, dtype=float).T if values else np.zeros((PASSING_HARMONICS, 0))
        return self.speeds[: len(values)], table, self._p2.get(key, math.nan)

    def fill(self, key) -> None:
        """Compute the whole sweep of ``key`` now.

        Parameters
        ----------
        key : hashable
            The track's key.
        """
        while not self.complete(key):
            self.step(key)


def _sliders(spacing: float, pad_mn: float, speed: float) -> dict:
    import ipywidgets as W

    style, layout = W.SliderStyle(description_width="11em"), W.Layout(width="34em")

    def slider(value, limits, description):
        lo, hi, step = limits
        return W.FloatSlider(value=value, min=lo, max=hi, step=step, description=description,
                             continuous_update=True, style=style, layout=layout)  # fmt: skip

    return {
        "spacing": slider(spacing, SLEEPER_SPACINGS, "spacing d [m]"),
        "pad": slider(pad_mn, SLEEPER_PADS_MN, "pad stiffness [MN/m]"),
        "speed": slider(speed, SLEEPER_SPEEDS, "speed V [m/s]"),
    }


def _figure(title, xs, ys, xlabel, ylabel, marks, width="430px"):
    import bqplot as bq
    import ipywidgets as W

    return bq.Figure(
        marks=marks, title=title, animation_duration=0, scale_x=xs, scale_y=ys,
        axes=[bq.Axis(scale=xs, label=xlabel, num_ticks=5),
              bq.Axis(scale=ys, orientation="vertical", label=ylabel, label_offset="55px", tick_format=".0e")],
        fig_margin={"top": 40, "bottom": 50, "left": 75, "right": 15}, layout=W.Layout(width=width, height="360px"),
    )  # fmt: skip


def _figures(frequency_hz: np.ndarray, load_frequency_hz: float) -> dict:
    """The three figures and the marks a move changes (see the module docstring)."""
    import bqplot as bq

    f32, unit = np.float32, bq.LinearScale(min=0.0, max=1.0)
    fs, gs = bq.LogScale(min=float(frequency_hz[0]), max=float(frequency_hz[-1])), bq.LogScale()
    curves = bq.Lines(x=frequency_hz.astype(f32), y=np.ones((3, frequency_hz.size), f32), scales={"x": fs, "y": gs},
                      colors=[COLORS[0], COLORS[1], "#555555"], line_style="solid")  # fmt: skip
    pp = bq.Lines(x=[1.0, 1.0], y=[0.0, 1.0], scales={"x": fs, "y": unit}, colors=["#d62728"], line_style="dashed")
    bs, amps = bq.LinearScale(), bq.LogScale()
    stems = bq.Lines(x=np.zeros((1, 2), f32), y=np.ones((1, 2), f32), scales={"x": bs, "y": amps}, colors=[COLORS[2]])
    tops = bq.Scatter(x=[], y=[], scales={"x": bs, "y": amps}, colors=[COLORS[2]], default_size=40)
    vs, ps = bq.LinearScale(min=0.0, max=SLEEPER_SPEEDS[1]), bq.LogScale()
    passing = bq.Lines(x=np.zeros(2, f32), y=np.ones((PASSING_HARMONICS, 2), f32), scales={"x": vs, "y": ps},
                       colors=list(COLORS[3: 3 + PASSING_HARMONICS]))  # fmt: skip
    p2 = bq.Lines(x=np.zeros((PASSING_HARMONICS, 2), f32), y=np.tile(np.array([0.0, 1.0], f32), (PASSING_HARMONICS, 1)),
                  scales={"x": vs, "y": unit}, colors=["#999999"], line_style="dashed", stroke_width=1)  # fmt: skip
    now = bq.Lines(x=[0.0, 0.0], y=[0.0, 1.0], scales={"x": vs, "y": unit}, colors=["#000000"], stroke_width=1.5)
    return {
        "figures": (
            _figure("point receptance", fs, gs, "frequency [Hz]", "|G| [m/N]", [curves, pp]),
            _figure(f"moving load at {load_frequency_hz:g} Hz", bs, amps, "frequency f0 + n V/d [Hz]",
                    "|a_n| [m/N]", [stems, tops]),
            _figure("sleeper passing, leading wheel", vs, ps, "speed V [m/s]", "|P_n| [kN]", [passing, p2, now]),
        ),
        "curves": curves, "pp": pp, "receptance_scale": gs, "stems": stems, "tops": tops,
        "band_scale": bs, "amplitude_scale": amps, "passing": passing, "passing_scale": ps, "p2": p2, "now": now,
    }  # fmt: skip


def _scale_limits(scale):
    return None if scale.min is None or scale.max is None else (scale.min, scale.max)


class _SleepersApp:
    """Callbacks of :func:`sleepers_app`: read the sliders, compute, draw; the state in ``box``."""

    def __init__(self, box, model: Model, frequency_hz, load_frequency_hz, controls, parts, sweeps):
        self.box, self.model, self.f, self.f0 = box, model, frequency_hz, load_frequency_hz
        self.controls, self.parts, self.sweeps = controls, parts, sweeps
        self.throttle = Throttle(self.refresh, 0.015, defer=True)
        self.curves_key, self.sweeping, self.drawn_sweep = None, False, None
        lo, hi, step = SLEEPER_SPEEDS
        self.slider_speeds = np.arange(lo, hi + 0.5 * step, step)
        self.sidebands: dict = {}  # (key, speed) -> (f0 + n V / d, |a_n|), kept

    def key(self) -> tuple:
        c = self.controls
        return round(float(c["spacing"].value), 6), round(float(c["pad"].value), 6)

    def track_of(self, key) -> Track:
        return sleeper_track(self.model.track, key[0], 1e6 * key[1])

    def refresh(self) -> None:
        """Update from the sliders' values and draw; an error is shown in the status line."""
        key, speed = self.key(), float(self.controls["speed"].value)
        t0 = time.perf_counter()
        try:
            track = self.track_of(key)
            curves = self.box.last["curves"] if key == self.curves_key else receptance_curves(track, self.f)
            bands, amps = self.sideband_lines(key, speed, track)
        except (ValueError, RuntimeError) as exc:  # shown, not raised inside a callback
            self.box.status.value = f"<span style='color:#a00'>cannot update: {exc}</span>"
            return
        if key != self.curves_key:
            self._draw_curves(curves)
        self._draw_sidebands(bands, amps, speed / key[0])
        send_xy(self.parts["now"], x=[speed, speed])
        self.box.last = {"key": key, "speed": speed, "curves": curves, "sidebands": (bands, amps)}
        self.curves_key = key
        self._draw_sweep()
        self._status(key, speed, curves, amps, 1e3 * (time.perf_counter() - t0))
        self._continue_sweep()

    def sideband_lines(self, key, speed: float, track: Track | None = None):
        """:func:`sideband_lines` of the track ``key`` at ``speed``, computed once and kept."""
        if (key, speed) not in self.sidebands:
            track = self.track_of(key) if track is None else track
            self.sidebands[(key, speed)] = sideband_lines(track, self.f0, speed)
        return self.sidebands[(key, speed)]

    def _missing_sideband(self, key):
        """The first speed of the slider whose sidebands on the track ``key`` are not kept yet, or None."""
        return next((float(v) for v in self.slider_speeds if (key, float(v)) not in self.sidebands), None)

    def _draw_curves(self, c: ReceptanceCurves) -> None:
        p = self.parts
        y = np.stack([c.over_sleeper, c.midspan, c.smeared])
        set_limits(p["receptance_scale"], log_limits(y, _scale_limits(p["receptance_scale"])))
        send_xy(p["curves"], y=y)
        send_xy(p["pp"], x=[c.pinned_pinned_hz, c.pinned_pinned_hz])

    def _draw_sidebands(self, bands, amps, passing_hz) -> None:
        p, shown = self.parts, amps > 0
        x, y = bands[shown], amps[shown]
        span = max(4.0 * passing_hz, 0.05 * self.f0)
        set_limits(p["band_scale"], linear_limits([self.f0 - span, self.f0 + span], _scale_limits(p["band_scale"])))
        lo, hi = log_limits(y, _scale_limits(p["amplitude_scale"]))
        lo = min(lo, 10.0 ** math.floor(math.log10(float(y.max()))) * 1e-3)  # room for weak sidebands
        set_limits(p["amplitude_scale"], (lo, hi))
        send_xy(p["stems"], x=np.repeat(x[:, None], 2, axis=1), y=np.stack([np.full_like(y, lo), y], axis=1))
        send_xy(p["tops"], x=x, y=y)

    def _draw_sweep(self) -> None:
        key, p = self.key(), self.parts
        state = (key, self.sweeps.done(key))
        if state == self.drawn_sweep:
            return
        speeds, table, p2 = self.sweeps.sweep(key)
        kn = 1e-3 * table
        if speeds.size >= 2:
            set_limits(p["passing_scale"], log_limits(kn, _scale_limits(p["passing_scale"])))
            send_xy(p["passing"], x=speeds, y=kn, visible=True)
        else:  # a new track: no curve of the last one while its own sweep starts
            send_xy(p["passing"], visible=False)
        n = np.arange(1, PASSING_HARMONICS + 1, dtype=float)
        v = key[0] * p2 / n if np.isfinite(p2) else np.zeros(n.size)
        send_xy(p["p2"], x=np.repeat(v[:, None], 2, axis=1), visible=bool(np.isfinite(p2)))
        self.drawn_sweep = state

    def _status(self, key, speed, curves, amps, ms) -> None:
        H = (amps.size - 1) // 2
        side = f"|a_±1| / |a_0| = {amps[H + 1] / amps[H]:.3f}, {amps[H - 1] / amps[H]:.3f}" if speed > 0 else "V = 0"
        done, total = self.sweeps.done(key), self.sweeps.speeds.size
        sweep = "sweep done" if done == total else f"sweep {done}/{total} speeds"
        self.box.status.value = (
            f"d = {key[0]:.2f} m, k_p = {key[1]:.0f} MN/m, V = {speed:.0f} m/s (V/d = {speed / key[0]:.1f} Hz): "
            f"pinned-pinned {curves.pinned_pinned_hz:.0f} Hz; {side}; {sweep} "
            f"<span style='color:#555'>(update {ms:.0f} ms)</span>"
        )

    def _continue_sweep(self) -> None:
        """Schedule the next piece of the current track's background work on the event loop (nothing without one).

        First the sidebands at every speed of the slider (a move of the speed slider is then a
        lookup), then the sleeper-passing sweep, one computation per turn of the loop.
        """
        later = Throttle.loop_call_later()
        key = self.key()
        if self.sweeping or later is None or (self.sweeps.complete(key) and self._missing_sideband(key) is None):
            return
        self.sweeping = True

        def next_speed():
            self.sweeping = False
            if not self.throttle.idle:  # a slider move first: it schedules the sweep again
                return
            key = self.key()
            missing = self._missing_sideband(key)
            try:
                if missing is not None:
                    self.sideband_lines(key, missing)
                else:
                    self.sweeps.step(key)
            except (ValueError, RuntimeError) as exc:
                self.box.status.value = f"<span style='color:#a00'>background: {exc}</span>"
                return
            if missing is None and (self.sweeps.complete(key) or self.sweeps.done(key) % 10 == 0):
                self._draw_sweep()
                last = self.box.last
                self._status(key, last["speed"], last["curves"], last["sidebands"][1], 0.0)
            self._continue_sweep()

        later(0.0, next_speed)


def sleepers_app(model: Model | None = None, spacing: float = 0.6, pad_stiffness: float = 180e6, speed: float = 40.0,
                 load_frequency_hz: float = 1000.0, frequency_hz=None, speeds=None):  # fmt: skip
    """The ipywidgets UI of notebook 08: three sliders and three bqplot figures (see the module docstring).

    Parameters
    ----------
    model : Model, optional
        A vehicle on a discretely supported track whose chain starts with the pad (default: one
        wheel of :func:`symbogie.presets.ballasted_sleepers`, the bogie's leading wheelset).
    spacing : float
        Starting ``d`` [m], within :data:`SLEEPER_SPACINGS`.
    pad_stiffness : float
        Starting ``k_p`` [N/m] per support, within :data:`SLEEPER_PADS_MN` (MN/m).
    speed : float
        Starting ``V`` [m/s], within :data:`SLEEPER_SPEEDS`.
    load_frequency_hz : float
        ``f0`` [Hz] of the moving harmonic load of the middle figure, > 0.
    frequency_hz : array_like, optional
        Frequencies [Hz] of the receptance (default 600 points, logarithmic over 20-3000 Hz).
    speeds : array_like, optional
        ``V`` [m/s] of the sleeper-passing sweeps, > 0 (default the speed slider's steps above 0).

    Returns
    -------
    ipywidgets.VBox
        With attributes ``controls`` (the sliders by name: spacing, pad, speed), ``figures``
        (the three bqplot Figures), ``status`` (the line under them), ``refresh()``, ``sweeps``
        (the :class:`PassingSweeps`, keyed by ``(spacing [m], pad stiffness [MN/m])``), ``sidebands``
        (:func:`sideband_lines` kept by ``(key, speed)``) and ``last`` (what was drawn: key, speed,
        curves, sidebands).

    Raises
    ------
    InputTypeError
        If ``model`` is not a Model.
    ValueError
        For a starting value outside its slider's range or a bad ``load_frequency_hz``.
    """
    import ipywidgets as W

    from ...model import presets

    if model is None:
        full = presets.ballasted_sleepers(speed=max(float(speed), 1.0))
        model = Model(full.track, replace(full.vehicle, axle_spacing=()))
    if not isinstance(model, Model):
        raise InputTypeError(f"model: expected a symbogie Model, got {type(model).__name__}")
    values = {"spacing": (spacing, SLEEPER_SPACINGS, 1.0), "pad_stiffness": (pad_stiffness, SLEEPER_PADS_MN, 1e6),
              "speed": (speed, SLEEPER_SPEEDS, 1.0)}  # fmt: skip
    for name, (value, (lo, hi, _), unit) in values.items():
        if not lo * unit <= check_real(name, value) <= hi * unit:
            raise ValueError(f"{name}: must be within {lo * unit:g}-{hi * unit:g} (the slider's range), got {value!r}")
    if not check_real("load_frequency_hz", load_frequency_hz) > 0:
        raise ValueError(f"load_frequency_hz: must be > 0 Hz, got {load_frequency_hz!r}")
    sleeper_track(model.track, spacing, pad_stiffness)  # the chain checked up front
    f = np.geomspace(20.0, 3000.0, 600) if frequency_hz is None else np.asarray(frequency_hz, dtype=float)
    controls = _sliders(float(spacing), 1e-6 * float(pad_stiffness), float(speed))
    parts = _figures(f, float(load_frequency_hz))
    lo, hi, step = SLEEPER_SPEEDS
    box = W.VBox()
    box.status, box.last = W.HTML(), None
    app = _SleepersApp(box, model, f, float(load_frequency_hz), controls, parts, None)
    grid = np.arange(lo + step, hi + 0.5 * step, step) if speeds is None else np.asarray(speeds, dtype=float)
    app.sweeps = PassingSweeps(model, grid, app.track_of)
    for widget in controls.values():
        widget.observe(lambda *_: app.throttle(), names="value")
    legend = W.HTML(
        f"<span style='color:{COLORS[0]}'>&#9632; over a sleeper</span> &nbsp; "
        f"<span style='color:{COLORS[1]}'>&#9632; midspan</span> &nbsp; <span style='color:#555'>&#9632; smeared "
        f"(continuous)</span> &nbsp; <span style='color:#d62728'>- - pinned-pinned</span> &nbsp;|&nbsp; "
        + " &nbsp; ".join(f"<span style='color:{COLORS[3 + i]}'>&#9632; |P_{i + 1}|</span>"
                          for i in range(PASSING_HARMONICS))
        + " &nbsp; <span style='color:#999'>- - n V/d = P2</span>"
    )  # fmt: skip
    row = W.HBox(list(parts["figures"]), layout=W.Layout(flex_flow="row wrap"))
    box.children = [controls["spacing"], controls["pad"], controls["speed"], row, legend, box.status]
    box.controls, box.figures, box.sweeps, box.refresh = controls, parts["figures"], app.sweeps, app.refresh
    box.sidebands = app.sidebands
    app.refresh()  # the first figure now; the sweep follows from the event loop
    return box
