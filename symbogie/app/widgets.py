"""The logic behind notebook ``03_resonances_merge``: plain functions, then a thin ipywidgets app.

A student moves sliders (damping scale, speed, number of wheels, axle
spacings), picks a quantity (wheel, rail or contact force) and a parameter set
(the paper's printed set or one of the audit's candidate sets), and sees the
FRF of every wheel and the poles of the coupled wheel-track system in the
complex frequency plane.

Everything a callback does is a plain function here with a unit test:

* :func:`damping_slider_to_scale` / :func:`scale_to_damping_slider` -- slider
  position ``p`` in [0, 1] to damping scale in [0, 2] (logarithmic near 0);
* :func:`build_model` -- a :class:`~symbogie.model.Model` from the widget values;
* :func:`update` -- FRFs at ``n_freq`` frequencies and the tracked poles;
* :func:`draw` -- the two plots from that data;
* :func:`make_app` -- the ipywidgets UI wiring them together (imports
  ipywidgets only when called).

Poles. A pole is a complex frequency ``f = w / (2 pi)`` [Hz] where the
coupled system matrix ``A(w) = G(w) + diag(G_H + G_w,i)`` (model notes sec. 6,
:func:`symbogie.analysis.bogie.system_matrix`) is singular; ``Im f > 0`` is a decaying
mode for ``exp(i w t)``. There is one wheel-on-track pole per wheel in the
band of the wheel resonances. :func:`update` does not search the plane each
time: it *tracks* the poles from the previous update by Aberth-Newton steps on
``det A`` (a few evaluations of ``A`` at complex frequencies), continuing from
the previous model to the new one in sub-steps when the change is large. A
fresh start (no previous poles, a different number of wheels or parameter
set, or a continuation that would need many sub-steps) begins at the peaks of
the undamped FRF and continues in damping from zero.

Timing: an update (FRFs of three wheels at 2000 frequencies plus the poles)
takes a few tens of milliseconds on a 2-core machine; the notebook prints a
measurement. Drawing and PNG encoding by matplotlib take longer than the
update itself.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np

from ..analysis.bogie import FRF, frf, system_matrix
from ..model import presets
from ..model.track import Mass, Rail, Spring, Track
from ..model.validate import check_real as _real
from ..model.vehicle import Model, Vehicle

__all__ = [
    "MAX_SCALE",
    "QUANTITIES",
    "State",
    "PlotData",
    "damping_slider_to_scale",
    "scale_to_damping_slider",
    "parameter_sets",
    "candidate_label",
    "base_model",
    "build_model",
    "track_poles",
    "fresh_poles",
    "update",
    "frf_peaks",
    "make_axes",
    "draw",
    "make_app",
]

#: Largest damping scale of the slider (times the parameter set's damping).
MAX_SCALE = 2.0
#: Sharpness of the logarithmic part of the slider map (see :func:`damping_slider_to_scale`).
SLIDER_DECADES = 3.0

#: Selectable quantities: key -> (FRF attribute, axis label with unit).
QUANTITIES = {
    "wheel": ("wheel", "wheel |z_i / r0| [m/m]"),
    "rail": ("rail", "rail under wheel |w_i / r0| [m/m]"),
    "contact_force": ("contact_force", "contact force |ΔQ_i / r0| [N/m]"),
}

PRINTED = "printed"


# --------------------------------------------------------------------------- slider map


def damping_slider_to_scale(position) -> float:
    """Damping scale for a slider position: logarithmic near 0, reaching 0 and ``MAX_SCALE`` exactly.

    ``scale(p) = MAX_SCALE * (10**(d p) - 1) / (10**d - 1)`` with ``d =
    SLIDER_DECADES`` = 3: ``scale(0) = 0``, ``scale(1) = 2``, strictly
    increasing. Over most of the slider equal steps multiply the scale by the
    same factor (the position is logarithmic in the scale), so small dampings
    get room: ``scale(1/3) ~ 0.018``, ``scale(2/3) ~ 0.20``, nominal damping
    (scale 1) at ``p ~ 0.90``. Only the first few percent, where the ``- 1``
    matters, are close to linear, which lets the slider reach the undamped
    limit 0.

    Parameters
    ----------
    position : float
        Slider position ``p`` in [0, 1] [-].

    Returns
    -------
    float
        Damping scale [-], a factor on every track damping of the parameter set.

    Raises
    ------
    ValueError
        If ``position`` is not a finite number in [0, 1] (message names ``position``).
    """
    p = _real("position", position)
    if not 0.0 <= p <= 1.0:
        raise ValueError(f"position: must be in [0, 1], got {position!r}")
    if p == 1.0:
        return MAX_SCALE
    b = 10.0**SLIDER_DECADES
    return MAX_SCALE * math.expm1(p * SLIDER_DECADES * math.log(10.0)) / (b - 1.0)


def scale_to_damping_slider(scale) -> float:
    """Inverse of :func:`damping_slider_to_scale`: the slider position for a damping scale.

    Parameters
    ----------
    scale : float
        Damping scale [-] in [0, ``MAX_SCALE``].

    Returns
    -------
    float
        Slider position [-] in [0, 1].

    Raises
    ------
    ValueError
        If ``scale`` is outside [0, ``MAX_SCALE``] or not a finite number (names ``damping_scale``).
    """
    s = _real("damping_scale", scale)
    if not 0.0 <= s <= MAX_SCALE:
        raise ValueError(f"damping_scale: must be in [0, {MAX_SCALE}], got {scale!r}")
    b = 10.0**SLIDER_DECADES
    return math.log1p(s / MAX_SCALE * (b - 1.0)) / (SLIDER_DECADES * math.log(10.0))


# --------------------------------------------------------------------------- parameter sets


def _audit_candidates() -> list[dict]:
    """The audit's candidate sets, or [] when :mod:`symbogie.analysis.audit` is not available."""
    try:
        return list(_audit_result()["candidates"])
    except ImportError:
        return []


@lru_cache(maxsize=1)
def _audit_result() -> dict:
    from ..analysis.audit import audit

    return audit()


def candidate_label(candidate: dict) -> str:
    """Dropdown label of an audit candidate, e.g. ``'vehicle.wheel_mass = 2628 (does not merge)'``.

    Parameters
    ----------
    candidate : dict
        One entry of ``symbogie.analysis.audit.audit()["candidates"]`` (keys ``parameter``,
        ``value``, ``merged_damped_peak``).
    """
    merged = "merges" if candidate.get("merged_damped_peak") else "does not merge"
    return f"{candidate['parameter']} = {candidate['value']:.4g} ({merged})"


def parameter_sets(include_candidates: bool = True) -> dict:
    """Parameter sets for the dropdown: label -> spec accepted by :func:`base_model`.

    The first entry is the paper's printed set (spec ``'printed'``); then one
    entry per candidate of :func:`symbogie.analysis.audit.audit` (spec ``(parameter,
    value)``) when that module is available.

    Parameters
    ----------
    include_candidates : bool
        Add the audit's candidates (runs the audit once per process, a few seconds).

    Returns
    -------
    dict
        Label [str] -> spec.
    """
    out = {"printed (paper, as printed)": PRINTED}
    if include_candidates:
        for c in _audit_candidates():
            out[candidate_label(c)] = (c["parameter"], float(c["value"]))
    return out


def base_model(parameter_set=PRINTED) -> Model:
    """The model of a parameter set at its own speed and damping.

    Parameters
    ----------
    parameter_set : 'printed', (parameter, value), dict or Model
        ``'printed'`` is :func:`symbogie.presets.mazilu_gheti`; a pair or an audit
        candidate dict (keys ``parameter``, ``value``) is
        :func:`symbogie.analysis.audit.candidate_model`; a :class:`Model` is used as is.

    Raises
    ------
    ValueError
        For anything else (message names ``parameter_set``).
    """
    if isinstance(parameter_set, Model):
        return parameter_set
    if isinstance(parameter_set, str):
        if parameter_set == PRINTED:
            return presets.mazilu_gheti()
        raise ValueError(
            f"parameter_set: expected 'printed', a (parameter, value) pair or a Model, got {parameter_set!r}"
        )
    if isinstance(parameter_set, dict) and {"parameter", "value"} <= set(parameter_set):
        parameter_set = (parameter_set["parameter"], parameter_set["value"])
    if isinstance(parameter_set, tuple) and len(parameter_set) == 2 and isinstance(parameter_set[0], str):
        try:
            from ..analysis.audit import candidate_model
        except ImportError:
            raise ValueError(
                f"parameter_set: candidate sets need symbogie.analysis.audit, which is not available; "
                f"got {parameter_set!r}"
            ) from None
        return candidate_model(parameter_set[0], _real("parameter_set value", parameter_set[1]))
    raise ValueError(f"parameter_set: expected 'printed', a (parameter, value) pair or a Model, got {parameter_set!r}")


def _per_wheel(values: tuple, n: int) -> tuple:
    return tuple(values[i] if i < len(values) else values[-1] for i in range(n))


def build_model(parameter_set=PRINTED, damping_scale=1.0, speed=60.0, n_wheels=3, spacings=(2.10, 2.25)) -> Model:
    """The model the widgets describe.

    Parameters
    ----------
    parameter_set : 'printed', (parameter, value), dict or Model
        See :func:`base_model`.
    damping_scale : float
        Factor on every track damping of the parameter set [-], in [0, ``MAX_SCALE``].
    speed : float
        ``V`` [m/s], > 0 (an FRF to moving roughness needs motion).
    n_wheels : int
        Number of wheels, 1 to 8.
    spacings : sequence of float
        Axle spacings [m], > 0, leading pair first; at least ``n_wheels - 1``
        values (extra ones are ignored, as the disabled sliders are).

    Returns
    -------
    Model
        Wheel masses and static loads per wheel come from the parameter set
        (the last wheel's value repeated for added wheels).

    Raises
    ------
    ValueError
        Naming the field (``damping_scale``, ``speed``, ``n_wheels``,
        ``spacings``, ``parameter_set``) and its value.
    """
    base = base_model(parameter_set)
    scale = _real("damping_scale", damping_scale)
    if not 0.0 <= scale <= MAX_SCALE:
        raise ValueError(f"damping_scale: must be in [0, {MAX_SCALE}], got {damping_scale!r}")
    V = _real("speed", speed)
    if V <= 0.0:
        raise ValueError(f"speed: must be > 0 m/s (moving roughness), got {speed!r}")
    if isinstance(n_wheels, bool) or not isinstance(n_wheels, numbers.Integral) or not 1 <= n_wheels <= 8:
        raise ValueError(f"n_wheels: expected an integer from 1 to 8, got {n_wheels!r}")
    n = int(n_wheels)
    try:
        spacing = tuple(spacings)
    except TypeError:
        raise ValueError(f"spacings: expected a list of axle spacings [m], got {spacings!r}") from None
    if len(spacing) < n - 1:
        raise ValueError(f"spacings: {n} wheels need {n - 1} spacing(s), got {list(spacing)!r}")
    spacing = spacing[: n - 1]
    for i, a in enumerate(spacing):
        a = _real(f"spacings[{i}]", a)
        if a <= 0.0:
            raise ValueError(f"spacings[{i}]: must be > 0 m, got {a!r}")
    v = base.vehicle
    vehicle = Vehicle(
        speed=V,
        wheel_mass=_per_wheel(v.masses(), n),
        axle_spacing=tuple(float(a) for a in spacing),
        static_load=_per_wheel(v.loads(), n),
        contact_stiffness=v.contact_stiffness,
    )
    return Model(base.track.with_damping_scaled(scale), vehicle)


# --------------------------------------------------------------------------- poles


def _det(model: Model, f_hz: np.ndarray) -> np.ndarray:
    """``det(kH A(2 pi f))`` [-] (scaled to O(1)) at complex frequencies ``f`` [Hz]."""
    A = system_matrix(model, 2.0 * np.pi * np.asarray(f_hz, dtype=complex))
    return np.linalg.det(A * model.vehicle.contact_stiffness)


def _aberth(model: Model, guess: np.ndarray, max_iter: int = 8, tol: float = 1e-9):
    """Simultaneous Newton (Aberth) iteration for zeros of ``det A``; returns (poles, converged, moved).

    The derivative is a central complex difference (``det A`` is analytic in
    ``f`` away from the real axis' branch structure, which the continuation of
    root sides preserves). The Aberth correction keeps the iterates apart, so
    two starting points cannot collapse onto one pole.
    """
    z = np.asarray(guess, dtype=complex).copy()
    n = z.size
    start = z.copy()
    for _ in range(max_iter):
        h = 1e-4 * np.maximum(np.abs(z), 1.0)
        vals = _det(model, np.concatenate([z, z + h, z - h]))
        F, Fp, Fm = vals[:n], vals[n : 2 * n], vals[2 * n :]
        dF = (Fp - Fm) / (2.0 * h)
        with np.errstate(all="ignore"):
            ratio = F / dF
            diff = z[:, None] - z[None, :]
            np.fill_diagonal(diff, np.inf)
            sigma = np.sum(1.0 / diff, axis=1)
            step = ratio / (1.0 - ratio * sigma)
        if not np.all(np.isfinite(step)):
            return z, False, np.abs(z - start)
        z = z - step
        if np.max(np.abs(step)) <= tol * np.max(np.abs(z)):
            return z, True, np.abs(z - start)
    return z, False, np.abs(z - start)


def _lerp_model(a: Model, b: Model, t: float) -> Model:
    """Linear interpolation of every parameter between two models of equal structure."""

    def mix(x, y):
        return (1.0 - t) * x + t * y

    layers = []
    for la, lb in zip(a.track.support, b.track.support, strict=True):
        if isinstance(la, Spring):
            layers.append(Spring(mix(la.stiffness, lb.stiffness), mix(la.damping, lb.damping)))
        else:
            layers.append(Mass(mix(la.mass, lb.mass)))
    track = Track(
        Rail(
            mix(a.track.rail.bending_stiffness, b.track.rail.bending_stiffness),
            mix(a.track.rail.mass, b.track.rail.mass),
        ),
        tuple(layers),
    )
    va, vb = a.vehicle, b.vehicle
    vehicle = Vehicle(
        speed=mix(va.speed, vb.speed),
        wheel_mass=tuple(mix(x, y) for x, y in zip(va.masses(), vb.masses(), strict=True)),
        axle_spacing=tuple(mix(x, y) for x, y in zip(va.axle_spacing, vb.axle_spacing, strict=True)),
        static_load=tuple(mix(x, y) for x, y in zip(va.loads(), vb.loads(), strict=True)),
        contact_stiffness=mix(va.contact_stiffness, vb.contact_stiffness),
    )
    return Model(track, vehicle)


def _compatible(a: Model, b: Model) -> bool:
    return a.track.topology == b.track.topology and a.vehicle.n_wheels == b.vehicle.n_wheels


def _separation(z: np.ndarray) -> float:
    if z.size < 2:
        return np.inf
    d = np.abs(z[:, None] - z[None, :])
    np.fill_diagonal(d, np.inf)
    return float(d.min())


def _model_at(a: Model, b: Model, t: float) -> Model:
    return a if t == 0.0 else b if t == 1.0 else _lerp_model(a, b, t)


def track_poles(previous_model: Model, previous_poles, model: Model, max_depth: int = 7) -> np.ndarray:
    """Carry poles [Hz] of ``previous_model`` over to ``model`` (same structure).

    Predictor-corrector continuation along the path from the previous model
    to the new one (every parameter interpolated linearly, ``t`` from 0 to 1):
    an Euler step ``z - (dF/dt) / (dF/dz)`` with ``F = det A`` predicts the
    poles, Aberth steps correct them. A segment whose corrector does not
    converge, or lands farther from the prediction than a quarter of the poles'
    spacing, is bisected, down to ``2**-max_depth`` of the path.

    Parameters
    ----------
    previous_model : Model
        The model whose poles are known.
    previous_poles : array_like of complex
        Its poles [Hz], one per wheel.
    model : Model
        The new model: same support chain and number of wheels.
    max_depth : int
        Largest number of bisections of the path.

    Returns
    -------
    complex ndarray, shape (n_wheels,)
        Poles sorted by real part [Hz].

    Raises
    ------
    ValueError
        If the two models differ in support chain or number of wheels.
    RuntimeError
        If the tracking does not converge even with the finest sub-steps.
    """
    if not _compatible(previous_model, model):
        raise ValueError("model: tracking needs the same support chain and number of wheels as previous_model")
    z = np.asarray(previous_poles, dtype=complex)
    n = z.size

    def walk(z0, t0, t1, depth):
        start = _model_at(previous_model, model, t0)
        delta = 1e-3 * (t1 - t0)
        nudged = _model_at(previous_model, model, t0 + delta)
        h = 1e-4 * np.maximum(np.abs(z0), 1.0)
        F = _det(start, np.concatenate([z0, z0 + h, z0 - h]))
        dFdz = (F[n : 2 * n] - F[2 * n :]) / (2.0 * h)
        dFdt = (_det(nudged, z0) - F[:n]) / 1e-3  # per unit of this segment
        with np.errstate(all="ignore"):
            guess = z0 - dFdt / dFdz
        if not np.all(np.isfinite(guess)):
            guess = z0
        z1, ok, _ = _aberth(_model_at(previous_model, model, t1), guess)
        limit = 0.25 * min(_separation(z0), 0.2 * float(np.min(np.abs(z0))))
        if ok and np.max(np.abs(z1 - guess)) <= limit:
            return z1
        if depth >= max_depth:
            raise RuntimeError(f"pole tracking did not converge between t={t0} and t={t1}")
        tm = 0.5 * (t0 + t1)
        return walk(walk(z0, t0, tm, depth + 1), tm, t1, depth + 1)

    out = walk(z, 0.0, 1.0, 0)
    return out[np.argsort(out.real)]


def _undamped_peak_guesses(model: Model, fmin: float, fmax: float, n_freq: int = 4000) -> np.ndarray:
    """``n_wheels`` starting guesses [Hz]: peaks of the undamped wheel FRFs, strongest first."""
    f = np.linspace(fmin, fmax, n_freq)
    mag = np.abs(frf(model, f).wheel)
    peaks: list[tuple[float, float]] = []
    for i in range(mag.shape[1]):
        a = mag[:, i]
        idx = np.nonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:]))[0] + 1
        peaks += [(float(a[j]), float(f[j])) for j in idx]
    freqs: list[float] = []
    df = f[1] - f[0]
    for _, fp in sorted(peaks, reverse=True):
        if all(abs(fp - q) > 2 * df for q in freqs):
            freqs.append(fp)
    n = model.vehicle.n_wheels
    freqs = sorted(freqs[:n]) or [0.5 * (fmin + fmax)]
    while len(freqs) < n:  # coincident peaks: split the last guess, Aberth separates them
        freqs.append(freqs[-1] * (1.0 + 0.003 * len(freqs)))
    return np.asarray(freqs, dtype=complex) + 1e-6j


def fresh_poles(model: Model, fmin: float = 5.0, fmax: float = 200.0) -> np.ndarray:
    """The wheel-on-track poles [Hz] of ``model`` without a previous state.

    Starts at the peaks of the undamped FRFs (limiting absorption: the
    undamped poles sit just above the real axis, radiation being the only loss)
    and continues in damping from 0 to the model's damping with
    :func:`track_poles`.

    Parameters
    ----------
    model : Model
        Track and vehicle (``speed`` > 0).
    fmin, fmax : float
        Band [Hz] searched for the undamped peaks.

    Returns
    -------
    complex ndarray, shape (n_wheels,)
        Poles [Hz] sorted by real part, ``Im > 0`` decaying.
    """
    undamped = replace(model, track=model.track.with_damping_scaled(0.0))
    z0, _, _ = _aberth(undamped, _undamped_peak_guesses(undamped, fmin, fmax), max_iter=20)
    return track_poles(undamped, z0, model)


# --------------------------------------------------------------------------- update


@dataclass(frozen=True)
class State:
    """The values of the widgets.

    Attributes
    ----------
    parameter_set : 'printed', (parameter, value) or Model
    damping_scale : float
        [-], 0 to ``MAX_SCALE``.
    speed : float
        ``V`` [m/s], > 0.
    n_wheels : int
    spacings : tuple of float
        Axle spacings [m].
    quantity : str
        One of :data:`QUANTITIES`.
    fmin, fmax : float
        Frequency band [Hz], 0 < fmin < fmax.
    n_freq : int
        Number of frequencies (2000 in the notebook).
    """

    parameter_set: object = PRINTED
    damping_scale: float = 1.0
    speed: float = 60.0
    n_wheels: int = 3
    spacings: tuple = (2.10, 2.25)
    quantity: str = "wheel"
    fmin: float = 40.0
    fmax: float = 110.0
    n_freq: int = 2000

    def model(self) -> Model:
        """The model of these widget values (:func:`build_model`)."""
        return build_model(self.parameter_set, self.damping_scale, self.speed, self.n_wheels, self.spacings)


@dataclass(frozen=True)
class PlotData:
    """What :func:`draw` shows.

    Attributes
    ----------
    state : State
    model : Model
    frequency_hz : ndarray, shape (n_freq,)
        [Hz].
    magnitude : ndarray, shape (n_freq, n_wheels)
        ``|quantity|`` per wheel, unit in :attr:`ylabel`.
    ylabel : str
    poles_hz : complex ndarray, shape (n_wheels,)
        Wheel-on-track poles [Hz], ``Im > 0`` decaying.
    frf : FRF
        All three quantities (switching the quantity reuses them).
    """

    state: State
    model: Model
    frequency_hz: np.ndarray
    magnitude: np.ndarray
    ylabel: str
    poles_hz: np.ndarray
    frf: FRF = field(repr=False)


def _check_state(state: State) -> None:
    if not isinstance(state, State):
        raise ValueError(f"state: expected a symbogie.app.widgets.State, got {state!r}")
    if state.quantity not in QUANTITIES:
        raise ValueError(f"quantity: expected one of {sorted(QUANTITIES)}, got {state.quantity!r}")
    fmin, fmax = _real("fmin", state.fmin), _real("fmax", state.fmax)
    if not 0.0 < fmin < fmax:
        raise ValueError(f"fmin: need 0 < fmin < fmax, got fmin={state.fmin!r}, fmax={state.fmax!r}")
    n = state.n_freq
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 2:
        raise ValueError(f"n_freq: expected an integer >= 2, got {n!r}")


def _same_physics(a: State, b: State) -> bool:
    return replace(a, quantity="wheel") == replace(b, quantity="wheel")


def update(state: State, previous: PlotData | None = None) -> PlotData:
    """The data for the plots: FRFs of every wheel and the coupled system's poles.

    Parameters
    ----------
    state : State
        The widget values.
    previous : PlotData, optional
        The last update. Its poles are the starting point of the tracking
        (same parameter set and structure; if the continuation needs more
        than ``2**3`` sub-steps, or the set changed, the poles are found
        afresh with :func:`fresh_poles`); when only the quantity changed its
        FRFs are reused.

    Returns
    -------
    PlotData

    Raises
    ------
    ValueError
        For a bad widget value, naming the field.
    """
    _check_state(state)
    model = state.model()
    attr, ylabel = QUANTITIES[state.quantity]
    if previous is not None and _same_physics(previous.state, state):
        result, poles = previous.frf, previous.poles_hz
    else:
        f = np.linspace(state.fmin, state.fmax, int(state.n_freq))
        result = frf(model, f)
        poles = None
        if (
            previous is not None
            and _compatible(previous.model, model)
            and previous.state.parameter_set == state.parameter_set
        ):
            try:  # a few continuation sub-steps at most; a long way round is slower than a fresh start
                poles = track_poles(previous.model, previous.poles_hz, model, max_depth=3)
            except RuntimeError:
                poles = None
        if poles is None:
            poles = fresh_poles(model)
    return PlotData(
        state=state,
        model=model,
        frequency_hz=result.frequency_hz,
        magnitude=np.abs(getattr(result, attr)),
        ylabel=ylabel,
        poles_hz=poles,
        frf=result,
    )


# --------------------------------------------------------------------------- drawing


def make_axes(figsize=(10.0, 4.0)):
    """A figure with the FRF axes and the pole-plane axes side by side.

    A bare :class:`matplotlib.figure.Figure` (not registered with pyplot), so
    a notebook shows it only where :func:`make_app` displays it (inside its
    Output), never a second time at the end of the cell.

    Parameters
    ----------
    figsize : (float, float)
        Width and height [inch].

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : (Axes, Axes)
        ``(ax_frf, ax_poles)`` for :func:`draw`.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    ax_frf, ax_poles = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.6, 1.0]})
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.13, top=0.92, wspace=0.28)  # fixed: no layout pass per redraw
    return fig, (ax_frf, ax_poles)


def frf_peaks(frequency_hz, magnitude) -> list:
    """Local maxima of ``magnitude`` per wheel, refined by a parabola in frequency.

    Parameters
    ----------
    frequency_hz : array_like, shape (n_freq,)
        Equally spaced frequencies [Hz].
    magnitude : array_like, shape (n_freq, n_wheels)
        FRF values (complex or magnitudes; ``|.|`` is taken).

    Returns
    -------
    list of ndarray
        Peak frequencies [Hz] of each wheel. Uses
        :func:`symbogie.analysis.resonance.frf_peaks` when that module is available.
    """
    try:
        from ..analysis.resonance import frf_peaks as peaks
    except ImportError:
        peaks = None
    if peaks is not None:
        return [np.asarray(p, dtype=float) for p in peaks(frequency_hz, magnitude)]
    f = np.asarray(frequency_hz, dtype=float)
    a = np.abs(np.asarray(magnitude))
    out = []
    for i in range(a.shape[1]):
        y = a[:, i]
        k = np.nonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:]))[0] + 1
        y0, y1, y2 = y[k - 1], y[k], y[k + 1]
        denom = y0 - 2.0 * y1 + y2
        shift = np.where(denom != 0, 0.5 * (y0 - y2) / np.where(denom != 0, denom, 1.0), 0.0)
        out.append(f[k] + shift * (f[1] - f[0]))
    return out


def _remove_artists(ax) -> None:
    """Remove the plotted artists and the legend but keep the axes and their ticks.

    ``Axes.clear`` would also rebuild every tick on the next draw, which is most
    of a redraw's cost (~60 ms of ~130 ms for the two panels).
    """
    for artist in [*ax.lines, *ax.collections, *ax.patches, *ax.texts]:
        artist.remove()
    if ax.get_legend() is not None:
        ax.get_legend().remove()


def draw(axes, data: PlotData, trail=()) -> None:
    """Draw ``data`` on ``axes = (ax_frf, ax_poles)``, replacing what was drawn before.

    Left: ``|quantity|`` of every wheel against frequency [Hz] (log scale),
    with the real parts of the poles marked. Right: the poles in the complex
    frequency plane, ``Re f`` [Hz] against ``Im f`` [Hz] (``Im f > 0``
    decaying), with the damping ratio ``Im f / |f|`` in the legend. Labels
    are plain text (no mathtext: it would be parsed again on every redraw).

    Parameters
    ----------
    axes : (Axes, Axes)
        ``(ax_frf, ax_poles)``, e.g. from :func:`make_axes`.
    data : PlotData
        From :func:`update`.
    trail : sequence of complex ndarray
        Earlier pole arrays [Hz], drawn as faint dots (the path the poles
        took while a slider moved); arrays of another shape are ignored.
    """
    ax_frf, ax_poles = axes
    _remove_artists(ax_frf)
    _remove_artists(ax_poles)
    if ax_frf.get_yscale() != "log":
        ax_frf.set_yscale("log")
    s = data.state
    colors = [f"C{i}" for i in range(data.magnitude.shape[1])]
    for i in range(data.magnitude.shape[1]):
        ax_frf.plot(data.frequency_hz, data.magnitude[:, i], color=colors[i], label=f"wheel {i + 1}", gid=f"frf-{i}")
    for p in data.poles_hz:
        ax_frf.axvline(p.real, color="0.6", lw=0.7, ls=":")
    for i, fp in enumerate(frf_peaks(data.frequency_hz, data.magnitude)):
        yp = np.interp(fp, data.frequency_hz, data.magnitude[:, i])
        ax_frf.plot(fp, yp, "v", color=colors[i], ms=6, label=f"{len(fp)} peak(s) of wheel {i + 1}")
    ax_frf.relim()
    ax_frf.autoscale_view()
    ax_frf.set_xlabel("frequency f [Hz]")
    ax_frf.set_ylabel(data.ylabel)
    ax_frf.set_xlim(s.fmin, s.fmax)
    ax_frf.set_title(f"damping x{s.damping_scale:.3g}, V = {s.speed:.0f} m/s", y=1.0)  # fixed y: no title auto-layout
    ax_frf.legend(loc="upper right", fontsize="small")
    ax_frf.grid(True, alpha=0.3)
    earlier = [np.asarray(t) for t in trail if np.shape(t) == data.poles_hz.shape]
    if earlier:
        pts = np.concatenate(earlier)
        ax_poles.plot(pts.real, pts.imag, ".", color="0.7", ms=4, label="earlier positions")
    for k, p in enumerate(data.poles_hz):
        zeta = p.imag / abs(p)
        ax_poles.plot(p.real, p.imag, "x", ms=9, mew=2, color=f"C{k}", label=f"pole {k + 1}: zeta = {zeta:.3f}")
    # limits that stay put while the damping slider moves (the real parts hardly change)
    lo = max(s.fmin, 5.0 * math.floor((float(np.min(data.poles_hz.real)) - 4.0) / 5.0))
    hi = min(s.fmax, 5.0 * math.ceil((float(np.max(data.poles_hz.real)) + 4.0) / 5.0))
    ax_poles.set_xlim(lo, hi if hi > lo else s.fmax)
    top = max(6.0, 2.0 * math.ceil(0.6 * float(np.max(data.poles_hz.imag))))
    ax_poles.set_ylim(-0.05 * top, top)
    ax_poles.axhline(0.0, color="0.3", lw=0.8)
    ax_poles.set_xlabel("Re f [Hz]")
    ax_poles.set_ylabel("Im f [Hz]  (decay rate / 2π)")
    ax_poles.set_title("poles of the coupled system", y=1.0)
    ax_poles.legend(loc="upper left", fontsize="small")
    ax_poles.grid(True, alpha=0.3)


# --------------------------------------------------------------------------- the app


def make_app(initial: State | None = None, include_candidates: bool = True):
    """The ipywidgets UI of notebook 03: sliders, dropdowns, and the figure in an Output.

    Parameters
    ----------
    initial : State, optional
        Starting values (default :class:`State()`: printed set, nominal damping, 60 m/s, 3 wheels).
    include_candidates : bool
        List the audit's candidate sets in the parameter-set dropdown.

    Returns
    -------
    ipywidgets.VBox
        With attributes ``controls`` (dict of the widgets by field name),
        ``output`` (the Output holding the figure) and ``refresh()`` (redraw
        from the widgets' values); ``last`` holds the last :class:`PlotData`.
    """
    import io

    import ipywidgets as W
    from IPython.display import Image, display

    state = initial or State()
    sets = parameter_sets(include_candidates)
    set_labels = list(sets)
    spec_to_label = {repr(v): k for k, v in sets.items()}
    style = {"description_width": "11em"}
    layout = W.Layout(width="34em")
    damping = W.FloatSlider(
        value=scale_to_damping_slider(state.damping_scale),
        min=0.0,
        max=1.0,
        step=0.005,
        description="damping (slider)",
        readout=False,
        continuous_update=False,
        style=style,
        layout=layout,
    )
    damping_label = W.HTML()
    speed = W.FloatSlider(
        value=state.speed,
        min=5.0,
        max=150.0,
        step=1.0,
        description="speed V [m/s]",
        continuous_update=False,
        style=style,
        layout=layout,
    )
    wheels = W.IntSlider(
        value=state.n_wheels,
        min=1,
        max=4,
        step=1,
        description="number of wheels",
        continuous_update=False,
        style=style,
        layout=layout,
    )
    defaults = list(state.spacings) + [2.25] * 3
    spacing = [
        W.FloatSlider(
            value=defaults[i],
            min=0.5,
            max=6.0,
            step=0.05,
            description=f"spacing a{i + 1}{i + 2} [m]",
            continuous_update=False,
            style=style,
            layout=layout,
        )
        for i in range(3)
    ]
    quantity = W.Dropdown(
        options=[(QUANTITIES[k][1].split(" |")[0], k) for k in QUANTITIES],
        value=state.quantity,
        description="quantity",
        style=style,
        layout=layout,
    )
    pset = W.Dropdown(
        options=set_labels,
        value=spec_to_label.get(repr(state.parameter_set), set_labels[0]),
        description="parameter set",
        style=style,
        layout=W.Layout(width="46em"),
    )
    status = W.HTML()
    output = W.Output()

    fig, axes = make_axes()

    app = W.VBox()

    def current_state() -> State:
        n = wheels.value
        return State(
            parameter_set=sets[pset.value],
            damping_scale=damping_slider_to_scale(damping.value),
            speed=speed.value,
            n_wheels=n,
            spacings=tuple(sl.value for sl in spacing[: n - 1]),
            quantity=quantity.value,
            fmin=state.fmin,
            fmax=state.fmax,
            n_freq=state.n_freq,
        )

    def refresh(*_):
        import time

        for i, sl in enumerate(spacing):
            sl.disabled = i >= wheels.value - 1
        st = current_state()
        damping_label.value = f"damping scale = <b>{st.damping_scale:.4g}</b> x nominal"
        t0 = time.perf_counter()
        try:
            data = update(st, app.last)
        except (ValueError, RuntimeError) as exc:  # shown, not raised inside a callback
            status.value = f"<span style='color:#a00'>cannot update: {exc}</span>"
            return
        t1 = time.perf_counter()
        if (
            app.last is None
            or not _compatible(app.last.model, data.model)
            or (app.last.state.parameter_set != data.state.parameter_set)
        ):
            app.trail = []
        draw(axes, data, app.trail)
        app.trail = (app.trail + [data.poles_hz])[-60:]
        peaks = frf_peaks(data.frequency_hz, data.magnitude)
        png = io.BytesIO()
        # a PNG for any front end (shown as <img src="data:...">); zlib level 1 encodes in ~10 ms
        # instead of ~60 ms at the default level, for a file ~20 % larger
        fig.savefig(png, format="png", dpi=90, pil_kwargs={"compress_level": 1})
        output.clear_output(wait=True)
        with output:
            display(Image(data=png.getvalue(), format="png"))
        app.last = data
        counts = ", ".join(f"wheel {i + 1}: {len(p)}" for i, p in enumerate(peaks))
        status.value = (
            f"peaks per wheel: {counts} &nbsp;|&nbsp; update {1e3 * (t1 - t0):.0f} ms, "
            f"draw {1e3 * (time.perf_counter() - t1):.0f} ms"
        )

    for w in [damping, speed, wheels, quantity, pset, *spacing]:
        w.observe(refresh, names="value")

    app.children = [
        W.HBox([damping, damping_label]),
        speed,
        wheels,
        *spacing,
        quantity,
        pset,
        status,
        output,
    ]
    app.controls = {
        "damping": damping,
        "speed": speed,
        "n_wheels": wheels,
        "spacings": spacing,
        "quantity": quantity,
        "parameter_set": pset,
    }
    app.output = output
    app.figure = fig
    app.last = None
    app.trail = []
    app.refresh = refresh
    refresh()
    return app
