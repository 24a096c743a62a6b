"""The widgets' state and what it shows: :class:`State`, :class:`PlotData`, :func:`update` and the pole tracking.

Poles. A pole is a complex frequency ``f = w / (2 pi)`` [Hz] where the
coupled system matrix ``A(w) = G(w) + diag(G_H + G_w,i)`` (docs/theory.md, :eq:`eq-poles`,
:func:`symbogie.analysis.frf.system_matrix`) is singular; ``Im f > 0`` is a decaying
mode for ``exp(i w t)``. The widgets compute no pole of their own: a fresh start is
:func:`symbogie.analysis.pole_search.coupled_poles` over the frequency band, and a slider
move carries the previous poles over by Newton on the eigenvalue branches of ``A``
(:func:`symbogie.analysis.poles.newton`, as the resonance search does): in one
predictor-corrector jump where that is safe (:func:`jump_poles`, two or three evaluations
of ``A``, however far the slider moved), else with
:func:`symbogie.analysis.poles.follow_poles` along the straight path between the old and
the new widget values, bisected where a step is not safe. The peaks are
:func:`symbogie.analysis.peaks.frf_peaks`.
"""

from __future__ import annotations

import numbers
import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from ...analysis.frf import FRF, frf
from ...analysis.peaks import frf_peaks
from ...analysis.pole_search import coupled_poles
from ...analysis.poles import MERGE_HZ, STEP_TOL_HZ, follow_poles, newton, pole_modes
from ...model.validate import InputTypeError, check_type
from ...model.validate import check_real as _real
from ...model.vehicle import Model
from ...numeric.parallel import blas_single_thread
from .sets import PRINTED, QUANTITIES, SHIPPED_BANDS_HZ, SHIPPED_POLES_HZ, build_model

__all__ = ["State", "PlotData", "check_state", "fresh_poles", "track_poles", "jump_poles", "update"]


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


def _nearest_other(p: np.ndarray) -> np.ndarray:
    """Distance [Hz] from each pole to its nearest other one (inf for a single pole)."""
    if p.size < 2:
        return np.full(p.size, np.inf)
    d = np.abs(p[:, None] - p[None, :])
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1)


def jump_poles(model: Model, poles_hz, modes, maxit: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """Poles [Hz] of ``model`` by Newton straight from known poles of a nearby model, in one jump.

    A predictor-corrector step: the first Newton step on ``model`` from each known pole
    (:func:`symbogie.analysis.poles.newton`, on the eigenvalue branch whose eigenvector
    overlaps most with ``modes``) is the first-order prediction of where it moved; Newton then
    corrects it. The jump is accepted when every corrector converged and moved each pole by
    less than half the distance to its nearest other pole (and less than 20 % of its ``|p|``),
    and no two poles fell onto one (:data:`~symbogie.analysis.poles.MERGE_HZ`): then no
    corrector can have crossed over to a neighbour's branch. A slider move of the app that
    passes costs two or three evaluations of ``A``; :func:`track_poles` bisects the path of the
    parameters instead (a sub-step wherever a pole moves farther than half its distance to its
    neighbour, each converged to the full tolerance), which for a large move of the damping
    slider takes seven times as many. A small move costs two evaluations (the corrector stops
    on the contraction of its first step, as :func:`~symbogie.analysis.poles.newton` does).

    Parameters
    ----------
    model : Model
        The new model (same support chain and number of wheels as the one whose poles are known).
    poles_hz : array_like of complex, shape (n,)
        The known poles [Hz].
    modes : array_like of complex, shape (n, n_wheels)
        Their eigenvectors (:attr:`PlotData.modes`).
    maxit : int
        Largest number of corrector steps.

    Returns
    -------
    poles : complex ndarray, shape (n,)
        [Hz], in the order of ``poles_hz``.
    modes : complex ndarray, shape (n, n_wheels)

    Raises
    ------
    RuntimeError
        If the jump is not accepted (the caller follows the path in sub-steps instead).
    """
    p0 = np.atleast_1d(np.asarray(poles_hz, dtype=complex))
    if p0.size == 0:
        return p0.copy(), np.asarray(modes, dtype=complex)
    p, x, predicted = _corrector_steps(model, p0, np.asarray(modes, dtype=complex), maxit)
    gap = _nearest_other(p)
    if np.any(gap < MERGE_HZ) and not np.any(_nearest_other(p0) < MERGE_HZ):
        raise RuntimeError("jump_poles: two poles fell onto one")
    if np.any(np.abs(p - predicted) > np.minimum(0.5 * gap, 0.2 * np.abs(p))):
        raise RuntimeError("jump_poles: a corrector moved a pole towards its neighbour")
    return p, x


def _corrector_steps(model: Model, p0: np.ndarray, x0: np.ndarray, maxit: int):
    """Newton from ``p0`` one step per :func:`~symbogie.analysis.poles.newton` call: (poles, modes, first iterates).

    Each pole stops as :func:`~symbogie.analysis.poles.newton` with ``quadratic=True`` stops
    it (a step below the tolerance, or a quadratically contracting one whose error left,
    ``|s_k|^3 / |s_(k-1)|^2``, is), so a small move costs two evaluations of ``A`` and a large
    one three; the first iterates are the predictions :func:`jump_poles` checks against.
    """
    p, x = p0.copy(), x0.copy()
    done, last, predicted = np.zeros(p.size, dtype=bool), np.full(p.size, np.inf), None
    for _ in range(maxit):
        idx = np.where(~done)[0]
        if idx.size == 0:
            break
        q, xq, converged = newton(model, p[idx], modes=x[idx], maxit=1)
        step, b = np.abs(q - p[idx]), last[idx]
        limit = STEP_TOL_HZ * np.maximum(1.0, np.abs(q))
        with np.errstate(invalid="ignore"):
            contracted = np.isfinite(b) & (step < 0.01 * b) & (step**3 < limit * b**2)
        p[idx], x[idx], last[idx] = q, xq, step
        done[idx] = converged | contracted
        if predicted is None:
            predicted = p.copy()
    if not np.all(done):
        raise RuntimeError("jump_poles: the corrector did not converge")
    return p, x, predicted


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
        ``'refined'`` (:data:`SHIPPED_POLES_HZ`, refined by Newton: the first figure of the page or
        of a parameter set).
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


def check_state(state: State) -> None:
    """Check the values of ``state`` that :func:`build_model` does not: the type, quantity, band and grid.

    Parameters
    ----------
    state : State
        The widget values.

    Raises
    ------
    InputTypeError
        If ``state`` is not a :class:`State` or ``n_freq`` is not an integer.
    ValueError
        For an unknown ``quantity``, a band without ``0 < fmin < fmax`` [Hz] or ``n_freq < 2``,
        naming the field.
    """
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
    """:data:`SHIPPED_POLES_HZ` of the state's set followed to ``state`` (a slider move away at most), or None.

    Only for a parameter set of :func:`parameter_sets` with the default wheels, in a band of
    :data:`SHIPPED_BANDS_HZ`, within 10 % of the default damping and speed and 0.1 m of the
    default spacings (the app's first state, whose damping the slider's step rounds): as
    close as one slider move, so that the same checks as for a move apply.
    """
    spec = state.parameter_set
    shipped = SHIPPED_POLES_HZ.get(spec) if isinstance(spec, (str, tuple)) else None
    if shipped is None or (state.fmin, state.fmax) not in SHIPPED_BANDS_HZ:
        return None
    start = replace(State(), parameter_set=spec, fmin=state.fmin, fmax=state.fmax)
    near = (
        _followable(start, state)
        and abs(state.damping_scale - start.damping_scale) <= 0.1 * start.damping_scale
        and abs(state.speed - start.speed) <= 0.1 * start.speed
        and np.allclose(state.spacings, start.spacings, rtol=0.0, atol=0.1)
    )
    if not near:
        return None
    try:
        p, x = follow_poles(_state_path(start, state), shipped, max_depth=3)
    except RuntimeError:
        return None
    return (p, x) if np.all((p.real >= state.fmin) & (p.real <= state.fmax)) else None


def _followed(previous: PlotData, state: State, model: Model):
    """(poles, modes) of ``state`` from those of ``previous``: one jump, else the path in sub-steps, else None."""
    try:
        return jump_poles(model, previous.poles_hz, previous.modes)
    except RuntimeError:
        pass
    try:  # a few sub-steps at most; a long way round is slower than a fresh search
        return follow_poles(_state_path(previous.state, state), previous.poles_hz, previous.modes, max_depth=3)
    except RuntimeError:
        return None


def _poles(state: State, model: Model, previous: PlotData | None):
    """(poles, modes, how, note): followed from ``previous`` where that is safe, else shipped, else a fresh search."""
    followable = previous is not None and previous.modes is not None and previous.poles_hz.size > 0
    if followable and _followable(previous.state, state):
        p = _followed(previous, state, model)
        if p is not None and np.all((p[0].real >= state.fmin) & (p[0].real <= state.fmax)):
            order = np.argsort(p[0].real)
            return p[0][order], p[1][order], "followed", ""
    shipped = _shipped_poles(state)  # the first figure, or another parameter set chosen
    if shipped is not None:
        order = np.argsort(shipped[0].real)
        return shipped[0][order], shipped[1][order], "refined", ""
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
        FRFs and poles are reused. Poles that cannot be followed (no ``previous``, or
        another parameter set) start from :data:`SHIPPED_POLES_HZ` (Newton on the model)
        instead of a search where the set's first widget values are within a slider move.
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
    check_state(state)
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
        with blas_single_thread():  # one BLAS limit for all the Newton calls inside (each would set its own)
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
