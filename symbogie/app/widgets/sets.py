"""What the widgets offer: the parameter sets, the shipped poles and audit candidates, the slider map, the model.

* :func:`damping_slider_to_scale` / :func:`scale_to_damping_slider` -- slider
  position ``p`` in [0, 1] to damping scale in [0, 2] (logarithmic near 0);
* :func:`parameter_sets` -- the printed set and the audit's candidates, shipped as
  data (:data:`AUDIT_CANDIDATES`, a test checks them against a fresh audit);
* :data:`INITIAL_POLES_HZ` -- the poles of the page's first figure, shipped so that it opens
  without a pole search, and :data:`SHIPPED_POLES_HZ` -- those of every parameter set;
* :func:`build_model` -- a :class:`~symbogie.model.Model` from the widget values.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import replace

from ...analysis.audit import PARAMETERS as AUDIT_SYMBOLS
from ...analysis.audit import candidate_model
from ...model import presets
from ...model.validate import InputTypeError
from ...model.validate import check_real as _real
from ...model.vehicle import Model
from ..plotting import parameter_label

__all__ = [
    "MAX_SCALE",
    "SLIDER_DECADES",
    "QUANTITIES",
    "PRINTED",
    "AUDIT_CANDIDATES",
    "INITIAL_POLES_HZ",
    "SHIPPED_BANDS_HZ",
    "SHIPPED_POLES_HZ",
    "damping_slider_to_scale",
    "scale_to_damping_slider",
    "candidate_label",
    "parameter_sets",
    "base_model",
    "build_model",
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
#: so that the page opens without running the audit (6-15 s); ``tests/app/test_widgets.py`` checks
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
#: along a constant path) and searches afresh if that fails; ``tests/app/test_widgets.py`` checks them
#: against a fresh search.
INITIAL_POLES_HZ = (
    68.5296838819504 + 2.4412563073150535j,
    70.08367765042524 + 2.4372015864068977j,
    71.64881319350563 + 2.4396129758119725j,
)

#: Bands [Hz] ``(fmin, fmax)`` for which :data:`SHIPPED_POLES_HZ` holds all the poles: the app's
#: (40-110 Hz) and notebook 03's comparison of the parameter sets (20-110 Hz).
SHIPPED_BANDS_HZ = ((40.0, 110.0), (20.0, 110.0))

#: Poles [Hz] of every parameter set of :func:`parameter_sets` at the first widget values (nominal
#: damping, 60 m/s, three wheels, spacings 2.10 and 2.25 m), spec -> poles, all of them in each band of
#: :data:`SHIPPED_BANDS_HZ`: :func:`update` refines them by Newton on the model instead of searching
#: the complex plane (0.1-0.7 s a set), for the first figure and when the dropdown changes the set;
#: ``tests/app/test_widgets.py`` checks them against a fresh search in every band.
SHIPPED_POLES_HZ = {
    PRINTED: INITIAL_POLES_HZ,
    (AUDIT_CANDIDATES[0]["parameter"], AUDIT_CANDIDATES[0]["value"]): (
        43.098039648160686 + 0.9442397649889854j,
        44.068265538796794 + 0.938275790169267j,
        45.04701968221277 + 0.9342680143017587j,
    ),
    (AUDIT_CANDIDATES[1]["parameter"], AUDIT_CANDIDATES[1]["value"]): (
        43.922554571144836 + 6.0743422611335225j,
        44.11030479681371 + 5.201990131123119j,
        44.73721258697752 + 6.05522039072982j,
    ),
}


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
