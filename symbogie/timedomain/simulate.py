r"""The time-domain run: its checked inputs, the layout of the mesh, :func:`simulate` and :func:`static_deflection`.

:func:`simulate` checks its arguments (every ``ValueError`` names the parameter and the
limit), lays out the meshed stretch around the wheels' path, builds the track's finite
elements (:mod:`symbogie.timedomain.fem`, or :mod:`symbogie.timedomain.discrete` for a
track on discrete supports), the wheels' path over it and the static state at ``t = 0``,
and hands them to the stepper of :mod:`symbogie.timedomain.integrator`. Wheel ``i`` is at
``x'_i(t) = x'_s - a_i + V t`` (``x'_s`` = ``start``, the leading wheel at ``t = 0``; on
discrete supports measured from support 0, docs/timedomain.md, :ref:`td-time-origin`).
The state at ``t = 0`` is static under the static loads (``K u = B Q0``, the wheels resting
on the rail with ``F_i = Q0_i``).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.validate import InputTypeError, check_type, require_extra
from ..model.vehicle import Model
from .discrete import element_size, pinned_pinned_frequency, track_mesh
from .excitation import Excitation, Harmonic, RailDip, Smooth, WheelFlat
from .fem import TrackMesh
from .integrator import ContactPath, Histories, Run, Scheme, integrate, scheme, static_state
from .results import SimulationResult

__all__ = ["simulate", "hertz_constant", "static_deflection", "default_duration", "defect_passed_time",
           "DEFAULT_DURATION_S", "SETTLE_TIME_S"]

CONTACTS = ("linear", "hertz")
#: Largest run accepted: wheels x time steps (the time histories need ~112 bytes each).
MAX_WHEEL_STEPS = 5_000_000
#: Largest mesh accepted (elements of the meshed stretch).
MAX_ELEMENTS = 200_000
#: Largest irregularity accepted [m].
MAX_IRREGULARITY = 0.1
#: [s] Simulated time without a local defect (a smooth rail, harmonic or random roughness, a profile),
#: and the least default duration.
DEFAULT_DURATION_S = 0.1
#: [s] Simulated after the last wheel has left the last local defect (:func:`default_duration`): about
#: three periods of the P2 resonance (50-100 Hz) and one decay time ``1 / (zeta w)`` of its few per cent
#: damping, so that the impact and the first oscillations after it are in the run.
SETTLE_TIME_S = 0.05


def hertz_constant(contact_stiffness, static_load):
    """The Hertz constant whose linearisation at the static load is ``kH``.

    ``F = C_H delta^(3/2)`` linearised at ``F = Q0`` gives
    ``kH = 3/2 C_H^(2/3) Q0^(1/3)``, so ``C_H = (kH / (1.5 Q0^(1/3)))^(3/2)``.

    Parameters
    ----------
    contact_stiffness : float or array_like
        ``kH`` [N/m], > 0.
    static_load : float or array_like
        ``Q0`` [N], > 0.

    Returns
    -------
    float or ndarray
        ``C_H`` [N/m^(3/2)].

    Raises
    ------
    ValueError
        If a static load is not > 0 (a Hertz contact without load has no linearisation).
    """
    q = float_array("static_load", static_load)
    k = float_array("contact_stiffness", contact_stiffness)
    if np.any(~(q > 0)):
        raise ValueError(f"static_load: Hertz contact from kH needs Q0 > 0 [N], got {static_load!r}")
    if np.any(~(k > 0)) or not np.all(np.isfinite(k)):
        raise ValueError(f"contact_stiffness: kH must be finite and > 0 [N/m], got {contact_stiffness!r}")
    return (k / (1.5 * np.cbrt(q))) ** 1.5


def float_array(name: str, value) -> np.ndarray:
    """``value`` as a float array, or :class:`InputTypeError` naming ``name`` (strings, None, objects)."""
    if isinstance(value, (str, bytes)) or value is None:
        raise InputTypeError(f"{name}: expected a number or an array of numbers, got {value!r}")
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputTypeError(f"{name}: expected a number or an array of numbers, got {value!r}") from None


def check_number(name, value, positive=False, nonnegative=False):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputTypeError(f"{name}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v) or (positive and v <= 0) or (nonnegative and v < 0):
        req = "> 0" if positive else ">= 0" if nonnegative else "finite"
        raise ValueError(f"{name}: must be finite and {req}, got {value!r}")
    return v


def require_model(model: Model) -> None:
    check_type("model", model, Model, "a Model (symbogie.presets.mazilu_gheti() or a model file)")


def layout(model: Model, duration, length, margin, absorber_length, start):
    """Fixed-frame extent of the mesh: ``(x0, total_length)``."""
    V = model.speed
    a_last = model.vehicle.offsets[-1]
    lo = start - a_last
    hi = start + max(V, 0.0) * duration
    lo = min(lo, start - a_last + min(V, 0.0) * duration)
    span = hi - lo
    if length is None:
        total = span + 2 * (margin + absorber_length)
        return lo - margin - absorber_length, total
    length = check_number("length", length, positive=True)
    room = (length - span) / 2 - absorber_length
    if room < 0.5 * margin:
        need = span + 2 * absorber_length + margin
        raise ValueError(
            f"length: {length!r} m is too short for the wheels' path ({span:.3g} m: bogie plus V x duration) "
            f"plus, at each end, a margin of at least {0.5 * margin:g} m and an absorber of {absorber_length:g} m: "
            f"need at least {need:.6g} m"
        )
    return lo - room - absorber_length, length


def defect_passed_time(model: Model, excitation: Excitation | None, start: float = 0.0) -> float | None:
    """Time [s] at which every wheel has passed every local defect of ``excitation``, or None without one.

    Wheel ``i`` is at ``x'_i(t) = start - a_i + V t``. A :class:`~symbogie.timedomain.RailDip` from
    ``position`` to ``position + length`` is passed by every wheel when the last wheel leaves it,
    ``t = (position + length - start + a_last) / V``; a :class:`~symbogie.timedomain.WheelFlat` of
    wheel ``i`` strikes the rail once a revolution, and two strikes are passed at
    ``t = (position + 2 pi R + length - start + a_i) / V`` (``R`` the wheel radius). A sum of
    excitations takes the latest of its defects; a defect already behind the last wheel at
    ``t = 0`` counts as passed at 0.

    Parameters
    ----------
    model : Model
        Track and vehicle (``speed`` [m/s], ``axle_spacing`` [m]).
    excitation : Excitation or None
        The irregularity; None is a smooth rail.
    start : float, optional
        Fixed-frame position of the leading wheel at ``t = 0`` [m] (default 0).

    Returns
    -------
    float or None
        ``t`` [s]; None without a rail dip or a wheel flat, or for ``V <= 0`` (the wheels never reach it).
    """
    parts = getattr(excitation, "parts", (excitation,))
    offsets = np.asarray(model.vehicle.offsets, dtype=float)
    ends = []  # (fixed-frame end of the defect [m], offset of the wheel that must pass it [m])
    for e in parts:
        if isinstance(e, RailDip):
            ends.append((e.position + e.length, float(offsets[-1])))
        elif isinstance(e, WheelFlat) and e.wheel < offsets.size:
            ends.append((e.position + 2.0 * math.pi * e.wheel_radius + e.length, float(offsets[e.wheel])))
    V = float(model.speed)
    if not ends or not V > 0:
        return None
    return max(0.0, max((end - start + a) / V for end, a in ends))


def default_duration(model: Model, excitation: Excitation | None = None, start: float = 0.0) -> float:
    """The simulated time [s] when none is given: every wheel over every local defect, and the decay after it.

    ``max(DEFAULT_DURATION_S, t_passed + SETTLE_TIME_S)`` with ``t_passed`` from
    :func:`defect_passed_time` (the last wheel off a rail dip, or two strikes of a wheel flat);
    :data:`DEFAULT_DURATION_S` (0.1 s) without a local defect or for ``V <= 0``. The paper's bogie
    (wheelbase 4.35 m) at 60 m/s over a dip at 5 m of 0.3 m: ``(5.3 + 4.35) / 60 + 0.05 = 0.211 s``.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    excitation : Excitation or None
        The irregularity; None is a smooth rail.
    start : float, optional
        Fixed-frame position of the leading wheel at ``t = 0`` [m] (default 0).

    Returns
    -------
    float
        The duration [s].
    """
    t = defect_passed_time(model, excitation, start)
    return DEFAULT_DURATION_S if t is None else max(DEFAULT_DURATION_S, t + SETTLE_TIME_S)


def static_deflection(model: Model, x, element_length: float = 0.1, margin: float = 20.0,
                      load_position: float = 0.0):
    """Rail deflection [m] under the static wheel loads at rest, by the finite elements.

    Solves ``K u = B Q0`` with the wheels at ``x'_i = x'_0 - a_i`` (``x'_0`` =
    ``load_position``) on a stretch that extends ``margin`` beyond the wheels (free ends;
    on discrete supports the supports at ``x' = j d`` inside it); implements the static
    limit of the fixed-frame equations of docs/theory.md, :eq:`eq-fixed`. At a wheel's own
    position the clamped-element compliance ``g Q0`` is added
    (:meth:`~symbogie.timedomain.fem.TrackMesh.local_compliance`).

    Parameters
    ----------
    model : Model
        Track and wheels (``static_load`` [N], ``axle_spacing`` [m]).
    x : array_like
        Positions [m] relative to the leading wheel (positive ahead).
    element_length : float, optional
        ``h`` [m] (default 0.1).
    margin : float, optional
        Track beyond the first and last wheel [m] (default 20).
    load_position : float, optional
        ``x'_0``, fixed-frame position of the leading wheel [m] (default 0): on discrete
        supports 0 is above support 0 and ``d/2`` at midspan; on a continuous track it
        changes nothing.

    Returns
    -------
    ndarray
        ``w(x)`` [m], positive downward.

    Raises
    ------
    MissingExtraError
        Without scipy (the optional extra ``timedomain``): a ``ModuleNotFoundError`` and a ``ValueError``.
    """
    spl = require_extra("scipy.sparse.linalg", "symbogie.timedomain.static_deflection")
    require_model(model)
    element_length = check_number("element_length", element_length, positive=True)
    margin = check_number("margin", margin, nonnegative=True)
    x0 = check_number("load_position", load_position)
    x = np.atleast_1d(np.asarray(x, dtype=float))
    a_last = model.vehicle.offsets[-1]
    lo = min(-a_last, float(x.min())) - margin
    hi = max(0.0, float(x.max())) + margin
    # statics: the rail's loss factor (a damping) plays no part
    mesh = track_mesh(model.track, lo + x0, hi - lo, element_length, loss_factor_frequency_hz=math.inf)
    f = np.zeros(mesh.n_dofs)
    dofs, N = mesh.rail_shape(x0 + np.asarray(model.vehicle.positions))
    np.add.at(f, dofs, N * np.asarray(model.vehicle.loads)[:, None])
    u = spl.spsolve(mesh.stiffness.tocsc(), f)
    w = mesh.rail_deflection(u, x0 + x)
    xw = np.asarray(model.vehicle.positions)
    g = mesh.local_compliance(x0 + xw) * np.asarray(model.vehicle.loads)
    for i, xi in enumerate(xw):  # under a load between nodes: plus the loaded element's own local solution
        w[np.abs(x - xi) < 1e-12] += g[i]
    return w


def _count(n) -> str:
    """A count for a message: exact when small, ``5e+297`` when huge (never a 300-digit integer)."""
    if not math.isfinite(n):
        return "more than 1e308"
    return f"{n:d}" if abs(n) < 10**7 else f"{float(n):.3g}"


def _check_run(model, duration, dt, excitation, contact, element_length, margin, absorber_length,
               absorber_damping, start, alpha, hertz, snapshots, energy, progress,
               loss_factor_frequency_hz=None) -> Run:
    """The arguments of :func:`simulate`, checked; each ValueError names its parameter and the limit."""
    require_model(model)
    duration = check_number("duration", duration, positive=True)
    dt = check_number("dt", dt, positive=True)
    if dt > duration:
        raise ValueError(f"dt: must not exceed duration ({duration!r} s), got {dt!r}")
    element_length = check_number("element_length", element_length, positive=True)
    margin = check_number("margin", margin, nonnegative=True)
    absorber_length = check_number("absorber_length", absorber_length, nonnegative=True)
    absorber_damping = check_number("absorber_damping", absorber_damping, nonnegative=True)
    start = check_number("start", start)
    alpha = check_number("alpha", alpha, nonnegative=True)
    if alpha > 1.0 / 3.0 + 1e-12:
        raise ValueError(f"alpha: HHT needs 0 <= alpha <= 1/3, got {alpha!r}")
    check_type("energy", energy, (bool, np.bool_), "True or False")
    if progress is not None and not callable(progress):
        raise InputTypeError(f"progress: expected a function progress(done, total) or None, got {progress!r}")
    if energy and alpha != 0.0:
        raise ValueError(f"energy: the energy balance is recorded for alpha = 0 (Newmark) only, got alpha={alpha!r}")
    check_type("contact", contact, str, "'linear' or 'hertz'")
    if contact not in CONTACTS:
        raise ValueError(f"contact: expected 'linear' or 'hertz', got {contact!r}")
    if model.speed < 0:
        raise ValueError(f"vehicle.speed: the simulation runs in +x', needs V >= 0 [m/s], got {model.speed!r}")
    excitation = Smooth() if excitation is None else excitation
    check_type("excitation", excitation, Excitation, "an Excitation (symbogie.timedomain.RailDip(...), ...)")
    if isinstance(excitation, Harmonic) and 2 * model.speed * dt > excitation.wavelength:
        raise ValueError(f"excitation: a wavelength of {excitation.wavelength!r} m at V = {model.speed:g} m/s is "
                         f"{model.speed / excitation.wavelength:.4g} Hz, faster than dt = {dt!r} s resolves (fewer "
                         f"than 2 steps per period); needs dt < {excitation.wavelength / (2 * model.speed):.3g} s")
    CH = _hertz_constants(model.vehicle, hertz) if contact == "hertz" else None
    n_steps = _step_count(duration, dt, model.vehicle.n_wheels)
    return Run(duration=duration, dt=dt, n_steps=n_steps, excitation=excitation, contact=contact,
                element_length=element_length, margin=margin, absorber_length=absorber_length,
                absorber_damping=absorber_damping, start=start, alpha=alpha, hertz=CH,
                snapshot_steps=_snapshot_steps(snapshots, duration, dt), energy=bool(energy), progress=progress,
                loss_factor_frequency_hz=_loss_factor_frequency(model.track, loss_factor_frequency_hz))


def _loss_factor_frequency(track, value) -> float | None:
    """Where the rail's loss factor is matched [Hz]: given, or the pinned-pinned frequency on discrete supports."""
    if value is not None:
        value = check_number("loss_factor_frequency_hz", value, positive=True)
    if track.rail.loss_factor == 0.0:
        return value
    if value is None and track.is_discrete:
        return pinned_pinned_frequency(track.rail, track.spacing)
    if value is None:
        raise ValueError(f"rail.loss_factor: {track.rail.loss_factor!r} has no exact time-domain form; on a "
                         "continuous track give loss_factor_frequency_hz, the frequency [Hz] at which its "
                         "stiffness-proportional stand-in matches it (docs: the time domain, rail loss factor)")
    return value


def _hertz_constants(vehicle, hertz) -> np.ndarray:
    """``C_H`` per wheel: given (one value or one per wheel), or from ``kH`` and ``Q0``."""
    nw = vehicle.n_wheels
    if hertz is None:
        return hertz_constant(float(vehicle.contact_stiffness), np.asarray(vehicle.loads, dtype=float)) * np.ones(nw)
    try:
        CH = np.asarray(hertz, dtype=float) * np.ones(nw)
    except (TypeError, ValueError):
        CH = np.zeros(0)
    if CH.shape != (nw,) or np.any(~(CH > 0)) or not np.all(np.isfinite(CH)):
        raise ValueError(f"hertz: expected C_H > 0 [N/m^1.5], one value or one per wheel, got {hertz!r}")
    return CH


def _step_count(duration: float, dt: float, n_wheels: int) -> int:
    """``round(duration / dt)``, refused beyond :data:`MAX_WHEEL_STEPS` wheel-steps (memory of the histories)."""
    steps = duration / dt
    n = round(steps) if math.isfinite(steps) else math.inf  # 1e300 / 1e-300 overflows to inf
    if n * n_wheels > MAX_WHEEL_STEPS:  # the histories take ~112 bytes per wheel and step
        raise ValueError(
            f"duration: {duration!r} s in steps of dt = {dt!r} s is {_count(n)} steps x {n_wheels} wheel(s) = "
            f"{_count(n * n_wheels)} wheel-steps, more than the {MAX_WHEEL_STEPS:,} allowed "
            f"(~{MAX_WHEEL_STEPS * 112 / 1e9:.1f} GB of histories): shorten the run or use a larger dt")
    return int(n)


def _too_many_elements(model: Model, run: Run, length, total: float) -> str:
    """The message refusing a mesh of more than :data:`MAX_ELEMENTS` elements, naming what made it long."""
    h = run.element_length
    tail = f"is {_count(math.ceil(total / h))} elements of {h!r} m, more than the {MAX_ELEMENTS:,} allowed"
    if length is not None:
        return f"length: {length!r} m of track {tail}: shorten the track or use longer elements"
    path = model.speed * run.duration
    if path > total / 2:  # the wheels' path is most of the track
        return (f"duration: the wheels' path V x duration = {model.speed:g} m/s x {run.duration:g} s = {path:.3g} m "
                f"needs {total:.6g} m of track, which {tail}: shorten the run, lower V or use longer elements")
    return (f"length: {total:.6g} m of track (the default: the wheels' path plus a margin and an absorber at each "
            f"end) {tail}: use longer elements (element_length) or shorten the run")


def _snapshot_steps(snapshots, duration: float, dt: float) -> list:
    """Sorted distinct step numbers of the snapshot times (``[]`` for None)."""
    if snapshots is None:
        return []
    st = np.atleast_1d(float_array("snapshots", snapshots))
    if np.any(~np.isfinite(st)) or np.any(st < 0) or np.any(st > duration + 1e-12):
        raise ValueError(f"snapshots: times must lie in [0, duration = {duration!r}] s, got {snapshots!r}")
    return sorted(set(int(round(s / dt)) for s in st))


def _mesh(model: Model, run: Run, length) -> TrackMesh:
    """The finite elements of the meshed stretch (:func:`layout`), refused beyond :data:`MAX_ELEMENTS`."""
    x0, total = layout(model, run.duration, length, run.margin, run.absorber_length, run.start)
    h = element_size(model.track.spacing, run.element_length) if model.track.is_discrete else run.element_length
    if total / h > MAX_ELEMENTS:
        raise ValueError(_too_many_elements(model, run, length, total))
    return track_mesh(model.track, x0, total, run.element_length, run.absorber_length, run.absorber_damping,
                      run.loss_factor_frequency_hz)


def _contact_path(model: Model, run: Run, mesh: TrackMesh) -> ContactPath:
    """``x'_i(t) = x'_s - a_i + V t``, ``r_i(t)`` and the shape functions and compliance under each wheel."""
    nw, n_steps = model.vehicle.n_wheels, run.n_steps
    t = run.dt * np.arange(n_steps + 1)
    offsets = np.asarray(model.vehicle.offsets)
    X = run.start - offsets[None, :] + model.speed * t[:, None]
    r = np.column_stack([np.asarray(run.excitation.irregularity(i, X[:, i]), dtype=float) for i in range(nw)])
    if r.shape != X.shape or not np.all(np.isfinite(r)):
        raise ValueError("excitation: the irregularity must be finite at every contact point")
    if np.max(np.abs(r)) >= MAX_IRREGULARITY:
        raise ValueError(f"excitation: the irregularity reaches {np.max(np.abs(r)):.3g} m; it must stay below "
                         f"{MAX_IRREGULARITY:g} m (a rail defect, not a landscape)")
    dofs_all, N_all = mesh.rail_shape(X.ravel())
    g_all = mesh.local_compliance(X.ravel()).reshape(n_steps + 1, nw)  # the element interior under the load
    return ContactPath(time=t, X=X, r=r, dofs=dofs_all.reshape(n_steps + 1, nw, 4), N=N_all.reshape(n_steps + 1, nw, 4),
                 g=g_all)


def simulate(model: Model, duration: float | None = None, dt: float = 1e-4, excitation: Excitation | None = None,
             contact: str = "linear", element_length: float = 0.1, length: float | None = None,
             margin: float = 10.0, absorber_length: float = 10.0, absorber_damping: float = 2.0e4,
             start: float = 0.0, alpha: float = 0.0, hertz: float | None = None, snapshots=None,
             energy: bool = False, progress=None,
             loss_factor_frequency_hz: float | None = None) -> SimulationResult:
    """Simulate the vehicle rolling at ``V`` over the track in the fixed frame (Newmark / HHT-alpha).

    Implements the scheme of the module docstring: finite elements for the
    track (docs/theory.md, :eq:`eq-fixed`; docs/timedomain.md, :eq:`eq-td-energies`), the moving contacts as a
    low-rank update per step, linear or Hertzian contact with loss of contact.

    Parameters
    ----------
    model : Model
        Track and vehicle (``speed`` [m/s] >= 0, wheels, static loads, ``kH``);
        bogie frames and a body are included when the vehicle has them.
    duration : float, optional
        Simulated time [s], > 0. Default :func:`default_duration`: until every wheel has passed
        every rail dip (or a wheel flat has struck twice), plus :data:`SETTLE_TIME_S`; 0.1 s
        without a local defect.
    dt : float, optional
        Time step [s], > 0 (default 1e-4).
    excitation : Excitation, optional
        Irregularities (default: a smooth rail, the moving constant loads).
    contact : str, optional
        ``'linear'`` (``F = kH delta``; may pull) or ``'hertz'`` (``F = C_H
        delta^(3/2)``, ``F = 0`` for ``delta <= 0``).
    element_length : float, optional
        ``h`` [m], > 0 (default 0.1).
    length : float, optional
        Meshed length [m]; default: the wheels' path plus ``2 (margin + absorber_length)``.
    margin : float, optional
        Undamped track between the wheels' path and each absorber [m] (default 10).
    absorber_length : float, optional
        Length of each damped end extension [m], >= 0 (default 10).
    absorber_damping : float, optional
        Its largest mass-proportional damping ``eta_max`` [1/s], >= 0 (default 2e4).
    start : float, optional
        Fixed-frame position of the leading wheel at ``t = 0`` [m] (default 0). On
        discrete supports this is the ``load_position`` of the frequency domain: the
        supports are at ``x' = j d``, so 0 starts above support 0 and ``d/2`` at midspan.
    alpha : float, optional
        HHT parameter in [0, 1/3] [-]; 0 (default) is Newmark average acceleration.
    hertz : float or sequence of float, optional
        ``C_H`` [N/m^(3/2)] per wheel; default from ``kH`` and ``Q0`` by
        :func:`hertz_constant` (same linearisation as the linear contact).
    snapshots : array_like, optional
        Times [s] at which the rail deflection along the whole mesh is stored.
    energy : bool, optional
        Record the energy balance (Newmark only, ``alpha = 0``).
    progress : callable, optional
        ``progress(done, total)`` called about 100 times (steps done, steps in all).
    loss_factor_frequency_hz : float, optional
        Frequency [Hz] at which the stiffness-proportional damping that stands for the
        rail's loss factor matches it (:func:`~symbogie.timedomain.fem.rail_damping_rate`);
        default on discrete supports the pinned-pinned frequency
        (:func:`~symbogie.timedomain.discrete.pinned_pinned_frequency`); on a continuous
        track with a loss factor it must be given. Unused without a loss factor.

    Returns
    -------
    SimulationResult
        Time histories of the contact forces, wheels and rail under the wheels.

    Raises
    ------
    ValueError
        For a bad number (the message names the parameter), an unknown contact
        law, a vehicle moving backwards, a mesh too short, a Hertz contact
        without a constant, a Newton iteration that does not converge, or a rail
        loss factor on a continuous track without ``loss_factor_frequency_hz``.
    MissingExtraError
        Without scipy (the optional extra ``timedomain``): a ``ModuleNotFoundError`` and a ``ValueError``.
    """
    require_extra("scipy.sparse", "symbogie.timedomain.simulate")
    if duration is None:
        require_model(model)
        duration = default_duration(model, excitation, check_number("start", start))
    run = _check_run(model, duration, dt, excitation, contact, element_length, margin, absorber_length,
                     absorber_damping, start, alpha, hertz, snapshots, energy, progress, loss_factor_frequency_hz)
    sc = scheme(model, run, _mesh(model, run, length))
    path = _contact_path(model, run, sc.mesh)
    state, delta0 = static_state(model, run, sc, path)
    return _result(model, run, sc, path, integrate(model, run, sc, path, state, delta0))


def _result(model: Model, run: Run, sc: Scheme, path: ContactPath, out: Histories) -> SimulationResult:
    """The :class:`SimulationResult` of a run."""
    mesh = sc.mesh
    return SimulationResult(
        time=path.time, contact_force=out.F, wheel_displacement=out.z, rail_displacement=out.w,
        wheel_position=path.X, irregularity=path.r, static_load=np.asarray(model.vehicle.loads, dtype=float),
        speed=float(model.speed), dt=run.dt, element_length=mesh.element_length, contact=run.contact,
        track_length=mesh.n_elements * mesh.element_length,
        snapshot_time=run.dt * np.asarray(run.snapshot_steps, dtype=float), snapshot_x=mesh.nodes,
        snapshot_deflection=np.asarray(out.snaps).reshape(len(out.snaps), mesh.n_elements + 1),
        energy=out.energy,
    )
