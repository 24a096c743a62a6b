"""The logic behind notebook ``03_resonances_merge``: plain functions, then a thin ipywidgets app.

A student moves sliders (damping scale, speed, number of wheels, axle
spacings), picks a quantity (wheel, rail or contact force) and a parameter set
(the paper's printed set or one of the audit's candidate sets), and sees the
FRF of every wheel and the poles of the coupled wheel-track system in the
complex frequency plane.

Everything a callback does is a plain function here with a unit test:

* :func:`damping_slider_to_scale` / :func:`scale_to_damping_slider` -- slider
  position ``p`` in [0, 1] to damping scale in [0, 2] (logarithmic near 0);
* :func:`parameter_sets` -- the printed set and the audit's candidates, shipped as
  data (:data:`AUDIT_CANDIDATES`, a test checks them against a fresh audit);
* :func:`build_model` -- a :class:`~symbogie.model.Model` from the widget values;
* :func:`update` -- FRFs at ``n_freq`` frequencies and the poles;
* :func:`draw` -- the two plots from that data with matplotlib (static pictures);
* :class:`Throttle` -- at most one update at a time, always for the newest values;
* :func:`make_app` -- the ipywidgets UI (imports ipywidgets and bqplot only when called).

Poles. A pole is a complex frequency ``f = w / (2 pi)`` [Hz] where the
coupled system matrix ``A(w) = G(w) + diag(G_H + G_w,i)`` (model notes sec. 6,
:func:`symbogie.analysis.frf.system_matrix`) is singular; ``Im f > 0`` is a decaying
mode for ``exp(i w t)``. The widgets compute no pole of their own: a fresh start is
:func:`symbogie.analysis.pole_search.coupled_poles` over the frequency band, and a slider
move follows the previous poles with :func:`symbogie.analysis.poles.follow_poles` (Newton
on the eigenvalue branches of ``A``, as the resonance search does), along the straight
path between the old and the new widget values, bisected where a step is not safe. The
peaks are :func:`symbogie.analysis.peaks.frf_peaks`.

Speed. The live figure is drawn in the browser by bqplot: a slider move sends the
new curves (float32 arrays, binary) and the browser redraws them; the kernel spends
a few tens of milliseconds on an update (FRFs of three wheels at 2000 frequencies plus
the poles) and nothing on drawing. The measurement is ``benchmarks/browser.py``
(``docs/performance.md``).
"""

from __future__ import annotations

import math
import numbers
import time
import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from ..analysis.audit import PARAMETERS as AUDIT_SYMBOLS
from ..analysis.audit import candidate_model
from ..analysis.frf import FRF, frf
from ..analysis.peaks import frf_peaks
from ..analysis.pole_search import coupled_poles
from ..analysis.poles import follow_poles, pole_modes
from ..model import presets
from ..model.validate import InputTypeError, check_type
from ..model.validate import check_real as _real
from ..model.vehicle import Model
from .plotting import parameter_label

__all__ = [
    "MAX_SCALE",
    "QUANTITIES",
    "AUDIT_CANDIDATES",
    "INITIAL_POLES_HZ",
    "State",
    "PlotData",
    "Throttle",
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

#: The candidate sets of :func:`symbogie.analysis.audit.audit` (``audit()["candidates"]``), shipped
#: so that the page opens without running the audit (6-15 s); ``tests/test_widgets.py`` checks
#: them against a fresh audit. Values in SI units, resonances [Hz].
AUDIT_CANDIDATES = (
    {
        "parameter": "vehicle.wheel_mass",
        "value": 2628.056128028751,
        "resonances_hz": [43.09173319519147, 44.0611438161528, 45.038857468303924],
        "merged_damped_peak": False,
    },
    {
        "parameter": "support[2].stiffness",
        "value": 70247508.80616872,
        "resonances_hz": [43.17735757022963, 44.12264677470334, 44.95909683860196],
        "merged_damped_peak": True,
    },
)


#: Poles [Hz] of the page's first figure, :class:`State()` (the printed set, nominal damping, 60 m/s,
#: three wheels, 40-110 Hz), shipped so that the page opens without a pole search (0.1-0.3 s):
#: :func:`update` refines them by Newton on the model itself (:func:`symbogie.analysis.poles.follow_poles`
#: along a constant path) and searches afresh if that fails; ``tests/test_widgets.py`` checks them
#: against a fresh search.
INITIAL_POLES_HZ = (
    68.5296838819504 + 2.4412563073150535j,
    70.08367765042524 + 2.4372015864068977j,
    71.64881319350563 + 2.4396129758119725j,
)


def candidate_label(candidate: dict, track=None) -> str:
    """Dropdown label of an audit candidate, e.g. ``'ballast stiffness k2 = 70.2 MN/m^2 (merges)'``.

    Parameters
    ----------
    candidate : dict
        One entry of :data:`AUDIT_CANDIDATES` (keys ``parameter``, ``value`` [SI],
        ``merged_damped_peak``).
    track : symbogie.model.Track, optional
        The track whose layer names label the parameter (default: the printed set's,
        :func:`symbogie.presets.mazilu_gheti_track`).

    Returns
    -------
    str
        Human name, the paper's symbol, the value in engineering units
        (:func:`symbogie.app.plotting.parameter_label`) and whether the damped peaks merge.
    """
    track = presets.mazilu_gheti_track() if track is None else track
    merged = "merges" if candidate.get("merged_damped_peak") else "does not merge"
    name = parameter_label(candidate["parameter"], candidate["value"], track, AUDIT_SYMBOLS.get(candidate["parameter"]))
    return f"{name} ({merged})"


def parameter_sets(include_candidates: bool = True) -> dict:
    """Parameter sets for the dropdown: label -> spec accepted by :func:`base_model`.

    The first entry is the paper's printed set (spec ``'printed'``); then one entry per
    audit candidate of :data:`AUDIT_CANDIDATES` (spec ``(parameter, value)``).

    Parameters
    ----------
    include_candidates : bool
        Add the audit's candidates.

    Returns
    -------
    dict
        Label [str] -> spec.
    """
    out = {"printed (paper, as printed)": PRINTED}
    if include_candidates:
        track = presets.mazilu_gheti_track()
        for c in AUDIT_CANDIDATES:
            out[candidate_label(c, track)] = (c["parameter"], float(c["value"]))
    return out


def base_model(parameter_set=PRINTED) -> Model:
    """The model of a parameter set at its own speed and damping.

    Parameters
    ----------
    parameter_set : 'printed', (parameter, value), dict or Model
        ``'printed'`` is :func:`symbogie.presets.mazilu_gheti`; a pair or an audit
        candidate dict (keys ``parameter``, ``value``) is
        :func:`symbogie.analysis.audit.candidate_model`; a :class:`Model` is used as is.

    Returns
    -------
    Model

    Raises
    ------
    InputTypeError
        For a value of another type (message names ``parameter_set``).
    ValueError
        For an unknown name (message names ``parameter_set``).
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
        return candidate_model(parameter_set[0], _real("parameter_set value", parameter_set[1]))
    raise InputTypeError(
        f"parameter_set: expected 'printed', a (parameter, value) pair or a Model, got {parameter_set!r}"
    )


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
        (the last wheel's value repeated for added wheels); its bogie frames and car
        body (``vehicle.bogies``, ``vehicle.body``) are kept, which needs the parameter
        set's number of wheels.

    Raises
    ------
    ValueError
        Naming the field (``damping_scale``, ``speed``, ``n_wheels``,
        ``spacings``, ``parameter_set``) and its value; ``n_wheels`` also when the
        parameter set has bogie frames and ``n_wheels`` is not its number of wheels.
    """
    base = base_model(parameter_set)
    scale = _real("damping_scale", damping_scale)
    if not 0.0 <= scale <= MAX_SCALE:
        raise ValueError(f"damping_scale: must be in [0, {MAX_SCALE}], got {damping_scale!r}")
    V = _real("speed", speed)
    if V <= 0.0:
        raise ValueError(f"speed: must be > 0 m/s (moving roughness), got {speed!r}")
    if isinstance(n_wheels, bool) or not isinstance(n_wheels, numbers.Integral):
        raise InputTypeError(f"n_wheels: expected an integer from 1 to 8, got {n_wheels!r}")
    if not 1 <= n_wheels <= 8:
        raise ValueError(f"n_wheels: expected an integer from 1 to 8, got {n_wheels!r}")
    n = int(n_wheels)
    try:
        spacing = tuple(spacings)
    except TypeError:
        raise InputTypeError(f"spacings: expected a list of axle spacings [m], got {spacings!r}") from None
    if len(spacing) < n - 1:
        raise ValueError(f"spacings: {n} wheels need {n - 1} spacing(s), got {list(spacing)!r}")
    spacing = spacing[: n - 1]
    for i, a in enumerate(spacing):
        a = _real(f"spacings[{i}]", a)
        if a <= 0.0:
            raise ValueError(f"spacings[{i}]: must be > 0 m, got {a!r}")
    v = base.vehicle
    if v.bogies and n != v.n_wheels:
        raise ValueError(f"n_wheels: the parameter set's bogie frames carry {v.n_wheels} wheels, got {n_wheels!r}")
    vehicle = replace(  # bogies, body and any other field of the vehicle are kept
        v,
        speed=V,
        wheel_mass=_per_wheel(v.masses, n),
        axle_spacing=tuple(float(a) for a in spacing),
        static_load=_per_wheel(v.loads, n),
    )
    return Model(base.track.with_damping_scaled(scale), vehicle)


# --------------------------------------------------------------------------- poles


def _quiet_poles(model: Model, fmin: float, fmax: float) -> tuple[np.ndarray, str]:
    """:func:`~symbogie.analysis.pole_search.coupled_poles` with its warnings returned as text (not printed)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        poles = coupled_poles(model, fmin, fmax)
    return poles, "; ".join(str(c.message) for c in caught)


def fresh_poles(model: Model, fmin: float = 40.0, fmax: float = 110.0) -> np.ndarray:
    """The poles [Hz] of ``model`` with ``fmin <= Re f <= fmax``, without a previous state.

    This is :func:`symbogie.analysis.pole_search.coupled_poles` (search rectangle
    ``fmin..fmax`` by ``-0.5 Hz..0.1 fmax``, or lower for an undamped moving track),
    with its warnings silenced; the app shows them in its status line instead.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    fmin, fmax : float
        Band [Hz] of the real parts, ``0 < fmin < fmax``.

    Returns
    -------
    complex ndarray
        Poles [Hz] sorted by real part, ``Im > 0`` decaying.
    """
    return _quiet_poles(model, fmin, fmax)[0]


def track_poles(previous_model: Model, previous_poles, model: Model, max_depth: int = 7) -> np.ndarray:
    """Carry poles [Hz] of ``previous_model`` over to ``model`` (same structure).

    :func:`symbogie.analysis.poles.follow_poles` along the straight path between the two
    models (every parameter interpolated linearly,
    :func:`symbogie.analysis.poles.interpolate_models`).

    Parameters
    ----------
    previous_model : Model
        The model whose poles are known.
    previous_poles : array_like of complex
        Its poles [Hz].
    model : Model
        The new model: same support chain and number of wheels.
    max_depth : int
        Largest number of bisections of the path.

    Returns
    -------
    complex ndarray
        Poles sorted by real part [Hz].

    Raises
    ------
    InputTypeError
        If a model is not a :class:`~symbogie.model.Model`.
    ValueError
        If the two models differ in support chain or number of wheels.
    RuntimeError
        If the following does not converge even with the finest sub-steps.
    """
    check_type("previous_model", previous_model, Model, "a symbogie Model")
    check_type("model", model, Model, "a symbogie Model")
    if not _compatible(previous_model, model):
        raise ValueError("model: tracking needs the same support chain and number of wheels as previous_model")
    out, _ = follow_poles((previous_model, model), previous_poles, max_depth=max_depth)
    return np.sort_complex(out)


def _compatible(a: Model, b: Model) -> bool:
    return a.track.signature == b.track.signature and a.vehicle.n_wheels == b.vehicle.n_wheels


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

    @classmethod
    def from_model(cls, model: Model, **values) -> State:
        """The widget values of ``model`` itself: its speed, wheels and spacings, nominal damping.

        Parameters
        ----------
        model : Model
            Track and vehicle (bogie frames and a car body included), e.g. from
            :func:`symbogie.model.io.resolve_model`.
        **values
            Other fields of :class:`State` (``fmin``, ``quantity``, ...).

        Returns
        -------
        State
            With ``parameter_set=model``: ``State.from_model(m).model()`` is ``m`` again (the
            same track, wheels, spacings, bogie frames and body).

        Raises
        ------
        InputTypeError
            If ``model`` is not a :class:`~symbogie.model.Model`.
        """
        check_type("model", model, Model, "a symbogie Model")
        v = model.vehicle
        base = dict(parameter_set=model, speed=v.speed, n_wheels=v.n_wheels, spacings=tuple(v.axle_spacing))
        return cls(**{**base, **values})


@dataclass(frozen=True)
class PlotData:
    """What :func:`draw` and the app show.

    Attributes
    ----------
    state : State
    model : Model
    frequency_hz : ndarray, shape (n_freq,)
        [Hz].
    magnitude : ndarray, shape (n_freq, n_wheels)
        ``|quantity|`` per wheel, unit in :attr:`ylabel`.
    ylabel : str
    poles_hz : complex ndarray, shape (n_poles,)
        Poles [Hz] with ``fmin <= Re f <= fmax``, ``Im > 0`` decaying, by real part.
    frf : FRF
        All three quantities (switching the quantity reuses them).
    peaks_hz : list of ndarray
        Peak frequencies [Hz] of ``magnitude``, per wheel
        (:func:`symbogie.analysis.peaks.frf_peaks`).
    modes : complex ndarray, shape (n_poles, n_wheels)
        Eigenvectors of ``A`` at the poles (where the next update starts from).
    how : str
        ``'fresh'`` (a search), ``'followed'`` (from the previous update), ``'reused'`` or
        ``'refined'`` (:data:`INITIAL_POLES_HZ`, refined by Newton: the first figure of the page).
    note : str
        Warnings of the pole search, if any.
    """

    state: State
    model: Model
    frequency_hz: np.ndarray
    magnitude: np.ndarray
    ylabel: str
    poles_hz: np.ndarray
    frf: FRF = field(repr=False)
    peaks_hz: list = field(default_factory=list, repr=False)
    modes: np.ndarray | None = field(default=None, repr=False)
    how: str = "fresh"
    note: str = ""


def _check_state(state: State) -> None:
    check_type("state", state, State, "a symbogie.app.widgets.State")
    if state.quantity not in QUANTITIES:
        raise ValueError(f"quantity: expected one of {sorted(QUANTITIES)}, got {state.quantity!r}")
    fmin, fmax = _real("fmin", state.fmin), _real("fmax", state.fmax)
    if not 0.0 < fmin < fmax:
        raise ValueError(f"fmin: need 0 < fmin < fmax, got fmin={state.fmin!r}, fmax={state.fmax!r}")
    n = state.n_freq
    if isinstance(n, bool) or not isinstance(n, numbers.Integral):
        raise InputTypeError(f"n_freq: expected an integer >= 2, got {n!r}")
    if n < 2:
        raise ValueError(f"n_freq: expected an integer >= 2, got {n!r}")


def _same_physics(a: State, b: State) -> bool:
    return replace(a, quantity="wheel") == replace(b, quantity="wheel")


def _followable(a: State, b: State) -> bool:
    """Same parameter set, wheels and band: the poles can be followed from ``a`` to ``b``."""
    return (a.parameter_set, a.n_wheels, a.fmin, a.fmax) == (b.parameter_set, b.n_wheels, b.fmin, b.fmax)


def _state_path(a: State, b: State):
    """``t -> Model`` on the straight line between the widget values of ``a`` and ``b``."""
    sa, sb = np.asarray(a.spacings, dtype=float), np.asarray(b.spacings, dtype=float)

    def model(t: float) -> Model:
        if t == 0.0:
            return a.model()
        if t == 1.0:
            return b.model()
        return build_model(
            a.parameter_set,
            (1 - t) * a.damping_scale + t * b.damping_scale,
            (1 - t) * a.speed + t * b.speed,
            a.n_wheels,
            tuple((1 - t) * sa + t * sb),
        )

    return model


def _shipped_poles(state: State):
    """:data:`INITIAL_POLES_HZ` followed from ``State()`` to ``state`` (a slider move away at most), or None.

    Only for the printed set with the default wheels and band, within 10 % of the default
    damping and speed and 0.1 m of the default spacings (the app's first state, whose
    damping the slider's step rounds): as close as one slider move, so that the same
    checks as for a move apply.
    """
    start = State()
    near = (
        _followable(start, state)
        and abs(state.damping_scale - start.damping_scale) <= 0.1 * start.damping_scale
        and abs(state.speed - start.speed) <= 0.1 * start.speed
        and np.allclose(state.spacings, start.spacings, rtol=0.0, atol=0.1)
    )
    if not near:
        return None
    try:
        p, x = follow_poles(_state_path(start, state), INITIAL_POLES_HZ, max_depth=3)
    except RuntimeError:
        return None
    return (p, x) if np.all((p.real >= state.fmin) & (p.real <= state.fmax)) else None


def _poles(state: State, model: Model, previous: PlotData | None):
    """(poles, modes, how, note): followed from ``previous`` where that is safe, else a fresh search."""
    shipped = _shipped_poles(state) if previous is None else None
    if shipped is not None:
        order = np.argsort(shipped[0].real)
        return shipped[0][order], shipped[1][order], "refined", ""
    followable = previous is not None and previous.modes is not None and previous.poles_hz.size > 0
    if followable and _followable(previous.state, state):
        try:  # a few sub-steps at most; a long way round is slower than a fresh search
            p, x = follow_poles(_state_path(previous.state, state), previous.poles_hz, previous.modes, max_depth=3)
        except RuntimeError:
            p = None
        if p is not None and np.all((p.real >= state.fmin) & (p.real <= state.fmax)):
            order = np.argsort(p.real)
            return p[order], x[order], "followed", ""
    p, note = _quiet_poles(model, state.fmin, state.fmax)
    return p, pole_modes(model, p), "fresh", note


def update(state: State, previous: PlotData | None = None, on_curves=None) -> PlotData:
    """The data for the plots: FRFs of every wheel, their peaks and the coupled system's poles.

    Parameters
    ----------
    state : State
        The widget values.
    previous : PlotData, optional
        The last update. With the same parameter set, number of wheels and band its poles
        are followed to the new values (:func:`symbogie.analysis.poles.follow_poles`, at most
        ``2**3`` sub-steps); otherwise, or if that fails or a pole leaves the band, they
        are searched afresh (:func:`fresh_poles`). When only the quantity changed its
        FRFs and poles are reused. Without ``previous``, the poles of ``State()`` start
        from :data:`INITIAL_POLES_HZ` (Newton on the model) instead of a search.
    on_curves : callable, optional
        Called as ``on_curves(state, frequency_hz, magnitude, ylabel, peaks_hz)`` (the fields
        of :class:`PlotData`) once the FRFs and their peaks are known, before the poles are
        computed: the app sends the curves to the browser then, which draws them while the
        kernel follows the poles.

    Returns
    -------
    PlotData

    Raises
    ------
    InputTypeError
        For a widget value of the wrong type (or ``state`` not a :class:`State`), naming the field.
    ValueError
        For a bad widget value, naming the field.
    """
    _check_state(state)
    model = state.model()
    attr, ylabel = QUANTITIES[state.quantity]
    reuse = previous is not None and _same_physics(previous.state, state)
    if reuse:
        result = previous.frf
    else:
        result = frf(model, np.linspace(state.fmin, state.fmax, int(state.n_freq)))
    magnitude = np.abs(getattr(result, attr))
    peaks = frf_peaks(result.frequency_hz, magnitude)
    if on_curves is not None:
        on_curves(state, result.frequency_hz, magnitude, ylabel, peaks)
    if reuse:
        poles, modes, how, note = previous.poles_hz, previous.modes, "reused", previous.note
    else:
        poles, modes, how, note = _poles(state, model, previous)
    return PlotData(
        state=state,
        model=model,
        frequency_hz=result.frequency_hz,
        magnitude=magnitude,
        ylabel=ylabel,
        poles_hz=poles,
        frf=result,
        peaks_hz=peaks,
        modes=modes,
        how=how,
        note=note,
    )


# --------------------------------------------------------------------------- drawing (matplotlib, static)


def make_axes(figsize=(10.0, 4.6)):
    """A figure with the FRF axes and the pole-plane axes side by side (constrained layout).

    A bare :class:`matplotlib.figure.Figure` (not registered with pyplot), so a notebook
    shows it only where it is displayed, never a second time at the end of the cell.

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

    fig = Figure(figsize=figsize, layout="constrained")
    ax_frf, ax_poles = fig.subplots(1, 2, width_ratios=[1.6, 1.0])
    return fig, (ax_frf, ax_poles)


def _remove_artists(ax) -> None:
    """Remove the plotted artists and the legend but keep the axes and their ticks."""
    for artist in [*ax.lines, *ax.collections, *ax.patches, *ax.texts]:
        artist.remove()
    if ax.get_legend() is not None:
        ax.get_legend().remove()


def _pole_limits(data: PlotData):
    """Axis limits [Hz] of the pole plane that stay put while the damping slider moves."""
    s, p = data.state, data.poles_hz
    if p.size == 0:
        return (s.fmin, s.fmax), (-0.3, 6.0)
    lo = max(s.fmin, 5.0 * math.floor((float(np.min(p.real)) - 4.0) / 5.0))
    hi = min(s.fmax, 5.0 * math.ceil((float(np.max(p.real)) + 4.0) / 5.0))
    top = max(6.0, 2.0 * math.ceil(0.6 * float(np.max(p.imag))))
    return (lo, hi if hi > lo else s.fmax), (-0.05 * top, top)


def draw(axes, data: PlotData, trail=()) -> None:
    """Draw ``data`` on ``axes = (ax_frf, ax_poles)`` with matplotlib, replacing what was drawn before.

    Left: ``|quantity|`` of every wheel against frequency [Hz] (log scale), with the
    real parts of the poles (dotted) and the peaks (triangles) marked. Right: the poles
    in the complex frequency plane, ``Re f`` [Hz] against ``Im f`` [Hz] (``Im f > 0``
    decaying), with the damping ratio ``Im f / |f|`` in the legend. Both legends sit
    below their axes, so that they cover no curve and no pole.

    Parameters
    ----------
    axes : (Axes, Axes)
        ``(ax_frf, ax_poles)``, e.g. from :func:`make_axes`.
    data : PlotData
        From :func:`update`.
    trail : sequence of complex ndarray
        Earlier pole arrays [Hz], drawn as faint dots (the path the poles took while a
        slider moved); arrays of another shape are ignored.
    """
    ax_frf, ax_poles = axes
    _remove_artists(ax_frf)
    _remove_artists(ax_poles)
    ax_frf.set_yscale("log")
    s = data.state
    for i in range(data.magnitude.shape[1]):
        ax_frf.plot(data.frequency_hz, data.magnitude[:, i], color=f"C{i}", label=f"wheel {i + 1}", gid=f"frf-{i}")
    for p in data.poles_hz:
        ax_frf.axvline(p.real, color="0.6", lw=0.7, ls=":")
    for i, fp in enumerate(data.peaks_hz):
        yp = np.interp(fp, data.frequency_hz, data.magnitude[:, i])
        ax_frf.plot(fp, yp, "v", color=f"C{i}", ms=6, label=f"{len(fp)} peak(s), wheel {i + 1}")
    ax_frf.relim()
    ax_frf.autoscale_view()
    ax_frf.set_xlabel("frequency f [Hz]")
    ax_frf.set_ylabel(data.ylabel)
    ax_frf.set_xlim(s.fmin, s.fmax)
    ax_frf.set_title(f"damping x{s.damping_scale:.3g}, V = {s.speed:.0f} m/s")
    ax_frf.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, fontsize="small")
    ax_frf.grid(True, alpha=0.3)
    earlier = [np.asarray(t) for t in trail if np.shape(t) == data.poles_hz.shape]
    if earlier:
        pts = np.concatenate(earlier)
        ax_poles.plot(pts.real, pts.imag, ".", color="0.7", ms=4, label="earlier positions")
    for k, p in enumerate(data.poles_hz):
        ax_poles.plot(
            p.real, p.imag, "x", ms=9, mew=2, color=f"C{k % 10}", label=f"pole {k + 1}: ζ = {p.imag / abs(p):.3f}"
        )
    xlim, ylim = _pole_limits(data)
    ax_poles.set_xlim(*xlim)
    ax_poles.set_ylim(*ylim)
    ax_poles.axhline(0.0, color="0.3", lw=0.8)
    ax_poles.set_xlabel("Re f [Hz]")
    ax_poles.set_ylabel("Im f [Hz] (decay rate / 2π)")
    ax_poles.set_title("poles of the coupled system")
    ax_poles.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, fontsize="small")
    ax_poles.grid(True, alpha=0.3)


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
    def _loop_call_later():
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
        later = self._call_later or self._loop_call_later()
        wait = self._last_end + self.interval - self.clock()
        if later is None or (wait <= 0 and not self.defer):
            self._run()
        else:
            self._timer = later(max(wait, 0.0), self._fire)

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
#: [s] the sliders rest before the table of poles and peaks under the figures is rewritten.
TEXT_DEBOUNCE_S = 0.25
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


def _round_ticks(lo: float, hi: float) -> np.ndarray:
    """Tick positions [Hz] at round numbers (1, 2 or 5 times a power of ten) inside ``[lo, hi]``, at most 10."""
    for step in (10.0 ** k * m for k in range(-3, 6) for m in (1.0, 2.0, 5.0)):
        ticks = np.arange(math.ceil(lo / step) * step, hi + 1e-9 * step, step)
        if ticks.size <= 10:
            return ticks
    return np.array([lo, hi])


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
            bq.Axis(scale=xs, label="frequency f [Hz]", tick_values=_round_ticks(state.fmin, state.fmax)),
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


def _log_limits(values, current=None) -> tuple:
    """Whole-decade limits of a log axis for positive ``values``; ``current`` kept while it still fits.

    Keeping the limits while a slider moves means the browser redraws only the curves, not
    the axis and every mark on it. The limits change when the data leave them or when they
    are more than one decade too wide on either side.
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    if v.size == 0:
        return current if current is not None else (1.0, 10.0)
    lo, hi = float(v.min()), float(v.max())
    if current is not None:
        clo, chi = current
        if clo <= lo and hi <= chi and lo < 10.0 * clo and chi < 10.0 * hi:
            return current
    return 10.0 ** math.floor(math.log10(lo)), 10.0 ** math.ceil(math.log10(hi))


def _draw_curves(parts: dict, state: State, frequency_hz, magnitude, ylabel: str, peaks_hz) -> None:
    """Send the FRF curves and their peaks to the bqplot marks of :func:`_live_figures` (one message a mark)."""
    f32 = np.float32
    ys = parts["y_axis"].scale
    current = (ys.min, ys.max) if ys.min is not None and ys.max is not None else None
    lo, hi = _log_limits(magnitude, current)
    if (lo, hi) != current:
        with ys.hold_sync():
            ys.min, ys.max = float(lo), float(hi)
    x = frequency_hz.astype(f32)
    with parts["lines"].hold_sync():
        if np.shape(parts["lines"].x) != x.shape or not np.array_equal(parts["lines"].x, x):
            parts["lines"].x = x  # the grid only changes with the band: not sent again per move
        parts["lines"].y = magnitude.T.astype(f32)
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
    (xlo, xhi), (ylo, yhi) = _pole_limits(data)
    pxs, pys = parts["pole_scales"]
    with pxs.hold_sync():
        pxs.min, pxs.max = float(xlo), float(xhi)
    with pys.hold_sync():
        pys.min, pys.max = float(ylo), float(yhi)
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
        self._text_timer = None

    def state(self) -> State:
        c, n = self.controls, self.controls["n_wheels"].value
        return State(
            parameter_set=self.sets[c["parameter_set"].value],
            damping_scale=damping_slider_to_scale(c["damping"].value),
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
        """Any widget moved: enable the spacings in use now, update through the throttle."""
        self.enable_spacings()
        self.throttle()

    def refresh(self) -> None:
        """Update from the widgets' values and draw; an error is shown in the status line."""
        box, st = self.box, self.state()
        self.html["damping"].value = f"damping scale = <b>{st.damping_scale:.4g}</b> x nominal"
        t0 = time.perf_counter()
        try:  # the curves go to the browser as soon as they are known, the poles follow
            data = update(st, box.last, on_curves=lambda *curves: _draw_curves(self.parts, *curves))
        except (ValueError, RuntimeError) as exc:  # shown, not raised inside a callback
            self._show_text(f"<span style='color:#a00'>cannot update: {exc}</span>", 0.0)
            return
        t1 = time.perf_counter()
        if data.how in ("fresh", "refined"):
            box.trail = []
        _draw_poles(self.parts, data, box.trail)
        box.trail = (box.trail + [data.poles_hz])[-30:]
        box.last = data
        note = f" &nbsp;|&nbsp; <span style='color:#a60'>{data.note}</span>" if data.note else ""
        text = (  # one message for the legend and the status line
            _legend_html(data)
            + f"<div style='color:#555'>poles {data.how}; update {1e3 * (t1 - t0):.0f} ms (curves sent on the way), "
            + f"poles sent in {1e3 * (time.perf_counter() - t1):.0f} ms{note}</div>"
        )
        self._show_text(text, TEXT_DEBOUNCE_S)

    def _show_text(self, text: str, delay: float) -> None:
        """The table of poles and peaks under the figures, once the slider has rested ``delay`` [s].

        Numbers that change on every move of a drag cannot be read anyway, and re-laying
        out the page for them takes the browser time the figures need. Without an event
        loop (tests, plain Python) the text is set at once.
        """
        if self._text_timer is not None:
            self._text_timer.cancel()
            self._text_timer = None
        later = Throttle._loop_call_later() if delay > 0 else None

        def show():
            self._text_timer = None
            self.html["status"].value = text

        if later is None:
            show()
        else:
            self._text_timer = later(delay, show)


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
    _check_state(state)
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
    html = {"damping": W.HTML(layout=plain, style=text_style), "status": W.HTML(layout=plain, style=text_style)}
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
