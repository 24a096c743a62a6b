"""The paper audit: which single printed parameter would give the printed resonances?

The paper (Mazilu & Gheti) prints undamped wheel resonances at 43.1, 44.2 and
44.9 Hz, but its printed parameter set (:func:`symbogie.presets.mazilu_gheti`)
gives about 68.5, 70.1 and 71.6 Hz (docs/slips.md, :ref:`slips-resonances`). :func:`audit`
computes the truth for the printed set and then, for each single printed
parameter, the value(s) that make the undamped model give all three printed
frequencies within :data:`TOLERANCE_HZ`, and whether the same change gives the
single merged damped peak the paper describes.

Method, per parameter ``q`` (value ``q0`` printed):

1. Follow the three undamped resonance poles (:mod:`symbogie.analysis.resonance`,
   zeros of ``det A``) continuously from ``q0`` along a log-spaced path of
   multipliers ``q / q0`` in :data:`RANGES` (warm-started Newton on the
   eigenvalue branches of ``A``).
2. Bracket every sign change of ``Re p_2 - 44.2 Hz`` (the middle resonance)
   and solve it by bisection on ``log q`` to 1e-10, following the poles.
3. At each root, recompute the resonances from scratch with
   :func:`symbogie.analysis.resonance.resonances` (an independent search), and accept
   the value if the resonances within 40..50 Hz are exactly three and each is
   within :data:`TOLERANCE_HZ` of the printed one.
4. For an accepted value, the damped wheel FRFs ``|z_i / r0|`` on 5..200 Hz
   (:data:`N_FREQ` points) are checked for the merged peak: every wheel has
   exactly one peak in the band around the damped poles (all poles below
   :data:`VERIFY_FMAX_HZ`, those without a peak of their own included), from 3
   half-power half-widths below the lowest to 3 above the highest
   (:func:`symbogie.analysis.peaks.peak_counts`, the one peak count of symbogie).

``Q0`` (``vehicle.static_load``) does not enter the FRF or the resonances at
all (the model is linear about the static state; ``Q0`` only sets the
dead-load deflection), so no value of it can move the resonances. The
dampings ``c1``, ``c2`` do not enter the *undamped* resonances either.
"""

from __future__ import annotations

import difflib
import math
import re
from dataclasses import replace

import numpy as np

from ..model.presets import mazilu_gheti
from ..model.track import Mass, Spring
from ..model.vehicle import Model
from .frf import frf
from .peaks import frf_peaks, peak_counts
from .poles import eigen_branches, follow_poles, newton
from .resonance import resonances

__all__ = [
    "PAPER_RESONANCES_HZ",
    "TOLERANCE_HZ",
    "PARAMETERS",
    "RANGES",
    "audit",
    "candidate_model",
    "scan",
    "damped_peaks",
    "damped_poles",
    "damped_peak_counts",
]

#: The paper's printed undamped resonances [Hz].
PAPER_RESONANCES_HZ = (43.1, 44.2, 44.9)
#: Acceptance tolerance for each resonance [Hz].
TOLERANCE_HZ = 0.2
#: Printed parameters (TOML-style names) and the paper's symbol.
PARAMETERS = {
    "vehicle.wheel_mass": "M",
    "vehicle.axle_spacing[0]": "a12",
    "vehicle.axle_spacing[1]": "a23",
    "rail.bending_stiffness": "EI",
    "rail.mass": "m1",
    "support[0].damping": "c1",
    "support[0].stiffness": "k1",
    "support[1].mass": "m2",
    "support[2].damping": "c2",
    "support[2].stiffness": "k2",
    "vehicle.contact_stiffness": "kH",
    "vehicle.speed": "V",
}
#: Scan range of the multiplier ``q / q0`` per parameter (default x0.01 .. x100).
RANGES = {
    "vehicle.axle_spacing[0]": (0.1, 10.0),  # wheels closer than ~0.2 m or farther than 21 m are not a bogie
    "vehicle.axle_spacing[1]": (0.1, 10.0),
    "vehicle.speed": (0.01, 5.0),  # 0.6 .. 300 m/s (beyond, the track's critical speed is approached)
}
DEFAULT_RANGE = (0.01, 100.0)
#: Path points per decade of the multiplier.
POINTS_PER_DECADE = 12
#: FRF points on 5..200 Hz for the merged-peak check.
N_FREQ = 2000
BAND_HZ = (5.0, 200.0)
#: Upper band edge [Hz] of the independent resonance search at a candidate value.
VERIFY_FMAX_HZ = 100.0

_INDEXED = re.compile(r"^(vehicle\.axle_spacing|support)\[(\d+)\](?:\.(\w+))?$")


def _value(model: Model, parameter: str) -> float:
    t, v = model.track, model.vehicle
    if parameter == "rail.bending_stiffness":
        return t.rail.bending_stiffness
    if parameter == "rail.mass":
        return t.rail.mass
    if parameter.startswith("vehicle."):
        name = parameter.split(".", 1)[1]
        m = _INDEXED.match(parameter)
        if m:
            return v.axle_spacing[int(m.group(2))]
        val = getattr(v, name)
        if isinstance(val, tuple):
            raise ValueError(f"parameter: {parameter!r} is a per-wheel list; audit changes one printed value")
        return float(val)
    m = _INDEXED.match(parameter)
    layer = t.support[int(m.group(2))]
    return getattr(layer, m.group(3))


def _check_parameter(parameter, known) -> None:
    """ValueError naming ``parameter`` (with the nearest valid name) unless it is in ``known``."""
    if not isinstance(parameter, str) or parameter not in known:
        near = difflib.get_close_matches(str(parameter), known, n=1)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise ValueError(f"parameter: unknown parameter {parameter!r}{hint}")


def candidate_model(parameter: str, value: float, base: Model | None = None) -> Model:
    """The printed preset (or ``base``) with the single ``parameter`` set to ``value``.

    Parameters
    ----------
    parameter : str
        A TOML-style name from :data:`PARAMETERS` or ``"vehicle.static_load"``
        (e.g. ``"vehicle.wheel_mass"``, ``"support[0].stiffness"``).
    value : float
        The new value, in the SI unit of that field ([kg], [m], [N m^2],
        [kg/m], [N/m^2], [N s/m^2], [N/m], [m/s] or [N]).
    base : Model, optional
        The model to start from; default the printed preset
        :func:`symbogie.presets.mazilu_gheti`.

    Returns
    -------
    Model
        A copy of the base model with only that field changed.

    Raises
    ------
    ValueError
        For an unknown parameter (the nearest valid name is suggested) or a bad value.
    """
    model = mazilu_gheti() if base is None else base
    _check_parameter(parameter, list(PARAMETERS) + ["vehicle.static_load"])
    t, v = model.track, model.vehicle
    if parameter == "rail.bending_stiffness":
        return replace(model, track=replace(t, rail=replace(t.rail, bending_stiffness=value)))
    if parameter == "rail.mass":
        return replace(model, track=replace(t, rail=replace(t.rail, mass=value)))
    m = _INDEXED.match(parameter)
    if parameter.startswith("vehicle.axle_spacing"):
        sp = list(v.axle_spacing)
        sp[int(m.group(2))] = value
        return replace(model, vehicle=replace(v, axle_spacing=tuple(sp)))
    if parameter.startswith("vehicle."):
        return replace(model, vehicle=replace(v, **{parameter.split(".", 1)[1]: value}))
    i, field = int(m.group(2)), m.group(3)
    layers = list(t.support)
    layer = layers[i]
    if isinstance(layer, Spring) and field in ("stiffness", "damping") or isinstance(layer, Mass) and field == "mass":
        layers[i] = replace(layer, **{field: value})
    return replace(model, track=replace(t, support=tuple(layers)))


# ------------------------------------------------------------------ pole following
def _step(a: Model, b: Model, p: np.ndarray, x: np.ndarray, vel):
    """Poles and modes of ``b`` followed from those of ``a`` (:func:`follow_poles`), and the poles of ``a`` used.

    On the real axis first; where that fails, the poles of ``a`` are first put into the complex
    plane (a Newton polish at ``a``: damping has moved them off the axis) and followed from there.
    None if neither works.
    """
    try:
        return (*follow_poles((a, b), p, x, max_depth=4, velocity_hz=vel, real_only=True, patience=8), p)
    except RuntimeError:
        pass
    pc, xc, ok = newton(a, p, modes=x)
    if not ok.all():
        return None
    try:
        return (*follow_poles((a, b), pc, xc, max_depth=4, patience=8), pc)
    except RuntimeError:
        return None


def _follow(models, start: np.ndarray, modes: np.ndarray):
    """Poles [Hz] (n_models, 3) and modes followed through ``models``; ``start`` are the poles of ``models[0]``.

    Each step from one model to the next is :func:`symbogie.analysis.poles.follow_poles`, the
    one pole tracker, predicting from the last step: on the real axis first (``real_only``: the
    undamped poles lie within ~1e-6 Hz of it), in the complex plane where that fails. Where both
    fail (poles that merge), the rest of the path is NaN; the final values are recomputed by a
    full complex search (:func:`_verify`)."""
    out = np.full((len(models), start.size), np.nan + 0j)
    out_x = np.full((len(models),) + modes.shape, np.nan + 0j)
    p, x, vel = start.astype(complex), modes.astype(complex), None
    out[0], out_x[0] = p, x
    for i in range(1, len(models)):
        step = _step(models[i - 1], models[i], p, x, vel)
        if step is None or len(set(np.round(step[0], 6))) < p.size:
            break
        p, x, before = step
        vel = p - before
        out[i], out_x[i] = p, x
    return out, out_x


def _start(model: Model):
    """Undamped resonances of ``model`` and their mode vectors (right eigenvectors of ``A``)."""
    und = model.with_damping_scaled(0.0)
    r = resonances(und, undamped=True)
    mu, _, X = eigen_branches(und, r.poles_hz)
    k = np.argmin(np.abs(mu), axis=1)
    return r, X[np.arange(len(k)), :, k] / np.linalg.norm(X[np.arange(len(k)), :, k], axis=1, keepdims=True)


def damped_poles(model: Model) -> np.ndarray:
    """The poles [Hz] of the damped model below :data:`VERIFY_FMAX_HZ`, with and without a peak of their own.

    Parameters
    ----------
    model : Model
        Track (with its damping) and vehicle; ``vehicle.speed`` must be > 0.

    Returns
    -------
    ndarray of complex
        ``p`` [Hz], sorted: the resonances' poles and the suppressed ones.
    """
    r = resonances(model, fmax=VERIFY_FMAX_HZ)
    return np.sort_complex(np.concatenate([r.poles_hz, [complex(s["pole_hz"]) for s in r.suppressed]]))


def damped_peak_counts(model: Model) -> list:
    """Peaks per wheel of the damped wheel FRFs ``|z_i / r0|`` in the band around the damped poles.

    Parameters
    ----------
    model : Model
        Track (with its damping) and vehicle; ``vehicle.speed`` must be > 0.

    Returns
    -------
    list of int
        :func:`symbogie.analysis.peaks.peak_counts` of the FRFs on :data:`N_FREQ` points of
        5..200 Hz, in the band of :func:`damped_poles` (empty if the model has no pole there).
    """
    poles = damped_poles(model)
    if poles.size == 0:
        return []
    f = np.linspace(BAND_HZ[0], BAND_HZ[1], N_FREQ)
    return peak_counts(f, frf(model, f).wheel, poles)


def _merged(model: Model) -> bool:
    """Every wheel's damped FRF ``|z_i|`` has exactly one peak in the band around the damped poles."""
    counts = damped_peak_counts(model)
    return bool(counts) and all(c == 1 for c in counts)


def damped_peaks(model: Model) -> list:
    """Peak frequencies [Hz] of the damped wheel FRFs ``|z_i / r0|`` on 5..200 Hz, per wheel.

    Parameters
    ----------
    model : Model
        Track (with its damping) and vehicle; ``vehicle.speed`` must be > 0.

    Returns
    -------
    list of ndarray
        One array per wheel, leading first: the local maxima of ``|z_i / r0|``
        [Hz] on :data:`N_FREQ` points of 5..200 Hz, refined by
        :func:`symbogie.analysis.peaks.frf_peaks`.

    Raises
    ------
    ValueError
        If ``V <= 0`` (see :func:`symbogie.analysis.frf.frf`).
    """
    f = np.linspace(BAND_HZ[0], BAND_HZ[1], N_FREQ)
    return frf_peaks(f, frf(model, f).wheel)


def _band(res_hz) -> list:
    """The model's resonances in 40..50 Hz (the printed band)."""
    return sorted(r for r in res_hz if 40.0 <= r <= 50.0)


def _deviation(res_hz) -> float:
    """Largest distance [Hz] between the printed resonances and the model's three in 40..50 Hz (inf if not three)."""
    band = _band(res_hz)
    if len(band) != 3:
        return math.inf
    return max(abs(a - b) for a, b in zip(band, PAPER_RESONANCES_HZ))


def _dev_poles(p: np.ndarray) -> float:
    if not np.all(np.isfinite(p)):
        return math.inf
    return float(np.max(np.abs(np.sort(p.real) - np.array(PAPER_RESONANCES_HZ))))


def _edge(at, inside: float, outside: float) -> float:
    """Bisection on ``log q`` for the edge where the deviation crosses TOLERANCE_HZ (``inside`` is below it).

    If the deviation at ``outside`` is still within tolerance the edge lies beyond it and
    ``outside`` is returned (a lower bound on the interval)."""
    if at(outside) <= TOLERANCE_HZ:
        return outside
    for _ in range(30):
        c = 0.5 * (inside + outside)
        if at(c) <= TOLERANCE_HZ:
            inside = c
        else:
            outside = c
    return 0.5 * (inside + outside)


def scan(parameter: str, base: Model | None = None) -> dict:
    """Values of one parameter that bring the three undamped resonances nearest the printed ones.

    Follows the three poles along the multiplier path, finds every local minimum
    of the largest deviation ``max_i |f_i - f_i,paper|`` and refines it by
    golden-section search on ``log q`` (the minimax value). A minimum with
    deviation <= :data:`TOLERANCE_HZ`, confirmed by an independent
    :func:`~symbogie.analysis.resonance.resonances` search, is a match.

    Parameters
    ----------
    parameter : str
        A TOML-style name from :data:`PARAMETERS`, e.g. ``"support[0].stiffness"``.
    base : Model, optional
        The model to start from; default the printed preset
        :func:`symbogie.presets.mazilu_gheti`.

    Returns
    -------
    dict
        ``{"parameter", "symbol", "printed_value", "range": [lo, hi] (scanned),
        "followed": [lo, hi] (values the poles could be followed to),
        "minima": [{"value", "deviation_hz", "interval", "resonances_hz", "matches",
        "merged_damped_peak"}], "middle_hz": [min, max] of the middle resonance along the path}``
        (``merged_damped_peak`` only for matches; ``interval`` [lo, hi] the values with all three
        within tolerance, from the followed poles, None if none).

    Raises
    ------
    ValueError
        For a name not in :data:`PARAMETERS` (the nearest valid name is suggested).
    """
    _check_parameter(parameter, list(PARAMETERS))
    model = mazilu_gheti() if base is None else base
    q0 = _value(model, parameter)
    lo, hi = RANGES.get(parameter, DEFAULT_RANGE)
    und = model.with_damping_scaled(0.0)
    mults, poles, modes = _path(model, und, parameter, q0, lo, hi)
    dev = np.array([_dev_poles(p) for p in poles])
    mid = np.array([np.sort(p.real)[1] for p in poles])
    minima = []
    for i in range(1, len(mults) - 1):
        if not (dev[i] <= dev[i - 1] and dev[i] < dev[i + 1]) or dev[i] > 5.0:
            continue

        def at(logm, i=i):
            pair = [candidate_model(parameter, q0 * s, und) for s in (mults[i], math.exp(logm))]
            pc, _ = _follow(pair, poles[i], modes[i])
            return _dev_poles(pc[1])

        best = _golden(at, math.log(mults[i - 1]), math.log(mults[i + 1]))
        interval = None
        if at(best) <= TOLERANCE_HZ:
            interval = sorted(
                float(q0 * math.exp(_edge(at, best, math.log(m_out)))) for m_out in (mults[i - 1], mults[i + 1])
            )
        minima.append(_verify(model, parameter, float(q0 * math.exp(best)), interval))
    return {
        "parameter": parameter,
        "symbol": PARAMETERS.get(parameter, parameter),
        "printed_value": float(q0),
        "range": [float(q0 * lo), float(q0 * hi)],
        "followed": [float(q0 * mults.min()), float(q0 * mults.max())],
        "minima": minima,
        "middle_hz": [float(np.nanmin(mid)), float(np.nanmax(mid))],
    }


def _path(model: Model, und: Model, parameter: str, q0: float, lo: float, hi: float):
    """The three undamped poles followed from the printed value down to ``lo q0`` and up to ``hi q0``.

    Returns the multipliers (ascending), the poles and the eigenvectors along the path, as far as
    the poles could be followed.
    """
    r0, x0 = _start(model)
    r0_poles = r0.poles_hz.real.astype(complex)
    mults, poles, modes = [], [], []
    for end in (lo, hi):
        n = max(2, int(math.ceil(abs(math.log10(end)) * POINTS_PER_DECADE)) + 1)
        mult = np.logspace(0.0, math.log10(end), n)
        path, px = _follow([candidate_model(parameter, q0 * s, und) for s in mult], r0_poles, x0)
        good = np.all(np.isfinite(path), axis=1)
        last = int(np.where(good)[0].max())
        sl = slice(last, 0, -1) if end == lo else slice(0, last + 1)
        mults += list(mult[sl])
        poles += list(path[sl])
        modes += list(px[sl])
    return np.array(mults), poles, modes


def _golden(f, a: float, b: float, tol: float = 1e-6) -> float:
    """The minimiser of ``f`` on ``[a, b]`` by golden-section search (to ``tol`` in the argument)."""
    inv = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - inv * (b - a), a + inv * (b - a)
    fc, fd = f(c), f(d)
    while b - a > tol:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - inv * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + inv * (b - a)
            fd = f(d)
    return 0.5 * (a + b)


def _verify(model: Model, parameter: str, value: float, interval) -> dict:
    """A minimum of the scan checked by an independent resonance search from scratch at ``value``."""
    cand = candidate_model(parameter, value, model)
    # independent search from scratch (below VERIFY_FMAX_HZ; the printed band is 43..45 Hz)
    res_hz = [float(v) for v in resonances(cand, undamped=True, fmax=VERIFY_FMAX_HZ, check=False).frequency_hz]
    deviation = _deviation(res_hz)
    ok = deviation <= TOLERANCE_HZ
    return {
        "value": value,
        "deviation_hz": deviation,
        "interval": interval,
        "resonances_hz": res_hz,
        "matches": bool(ok),
        "merged_damped_peak": bool(_merged(cand)) if ok else None,
    }


def audit(details: bool = False) -> dict:
    """The paper audit (issue 3): the printed set's resonances, and the single-parameter fixes.

    Parameters
    ----------
    details : bool, optional
        If True, add the ``"scans"`` key (one :func:`scan` result per
        parameter). Default False.

    Returns
    -------
    dict
        ``{"printed": {"parameters": {name: value}, "resonances_hz": [...],
        "paper_resonances_hz": [43.1, 44.2, 44.9], "merged_damped_peak": bool},
        "candidates": [{"parameter", "value", "resonances_hz", "merged_damped_peak"}, ...]}``.
        Frequencies [Hz], values in SI units. With ``details=True`` a third key
        ``"scans"`` holds :func:`scan` for every parameter (not part of the
        CLI's JSON).
    """
    model = mazilu_gheti()
    params = {name: float(_value(model, name)) for name in PARAMETERS}
    params["vehicle.static_load"] = float(model.vehicle.static_load)
    res = resonances(model, undamped=True, fmax=VERIFY_FMAX_HZ)
    res_hz = [float(v) for v in res.frequency_hz]
    out = {
        "printed": {
            "parameters": params,
            "resonances_hz": res_hz,
            "paper_resonances_hz": list(PAPER_RESONANCES_HZ),
            "merged_damped_peak": bool(_merged(model)),
        },
        "candidates": [],
    }
    scans = []
    for name in PARAMETERS:
        if name in ("support[0].damping", "support[2].damping"):
            # the undamped resonances do not depend on the dampings: nothing to solve
            scans.append({"parameter": name, "symbol": PARAMETERS[name], "printed_value": params[name], "minima": []})
            continue
        sc = scan(name, model)
        scans.append(sc)
        for r in sc["minima"]:
            if r["matches"]:
                out["candidates"].append(
                    {
                        "parameter": name,
                        "value": r["value"],
                        "resonances_hz": r["resonances_hz"],
                        "merged_damped_peak": bool(r["merged_damped_peak"]),
                    }
                )
    if details:
        out["scans"] = scans
    return out
