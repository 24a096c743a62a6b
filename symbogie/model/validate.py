"""Input checks of values and the documented valid ranges of the model's data (docs/limits.md).

Every message names the field and its value; a value outside its valid range also gets the range
and why it ends there. The ranges are where the method is checked against the mpmath reference
(:func:`symbogie.analysis.reference.compare`), not where it overflows. The limits that need the
numerics (the speed limit at twice the track's critical speed, the memory budget) live with them,
in :mod:`symbogie.numeric.limits`.
"""

from __future__ import annotations

import math
import numbers

__all__ = [
    "InputTypeError",
    "MissingExtraError",
    "EXTRAS",
    "COURSE_EXTRAS",
    "missing_extra",
    "require_extra",
    "check_type",
    "check_real",
    "check_positive",
    "check_nonnegative",
    "check_range",
    "check_frequencies_max",
    "check_field_ranges",
    "FIELD_RANGES",
    "FREQUENCY_MAX_HZ",
    "WHEELS_MAX",
    "LAYERS_MAX",
    "WHEELBASE_MAX_M",
    "POSITION_MAX_M",
    "LIMITS_DOC",
    "check_positions_max",
    "check_roughness_phase",
    "check_continuous",
]


class InputTypeError(TypeError, ValueError):
    """A value of the wrong type: both a ``TypeError`` and a ``ValueError``.

    Python users expect ``TypeError`` for a wrong type; symbogie's API documents ``ValueError``
    for every refusal, and the CLI turns a ``ValueError`` into one line and exit status 2. This
    class is both, as ``numpy.exceptions.AxisError`` is both a ``ValueError`` and an
    ``IndexError``, so ``except TypeError`` and ``except ValueError`` each catch it.
    """


#: The optional extras of symbogie (pyproject.toml) and the top-level modules each brings.
EXTRAS = {
    "timedomain": ("scipy",),
    "sweep": ("dask", "distributed", "xarray", "zarr"),
    "notebooks": ("ipywidgets", "bqplot", "ipykernel", "nbclient", "nbformat", "jupyter", "voila"),
    "docs": ("sphinx", "myst_nb", "numpydoc", "sphinx_book_theme"),
    "browser": ("playwright",),
}
#: The extras that the extra ``course`` (one install that runs every notebook) brings together.
COURSE_EXTRAS = ("notebooks", "timedomain")


class MissingExtraError(ModuleNotFoundError, ValueError):
    """An optional dependency is not installed: a user's setup, not a bug; the message names the extra.

    Both a ``ModuleNotFoundError`` (what Python raises for a missing module, with its ``name``)
    and a ``ValueError`` (symbogie's refusal, as :class:`InputTypeError`), so the command line
    prints it as one line with exit status 2.
    """


def missing_extra(exc: ImportError, needed_by: str) -> MissingExtraError | None:
    """The :class:`MissingExtraError` for an ``ImportError`` of a module of an optional extra, else None.

    Parameters
    ----------
    exc : ImportError
        The failed import (its ``name`` is the missing module, e.g. ``'scipy.sparse'``).
    needed_by : str
        What needs the module, for the message (``'symbogie simulate'``).

    Returns
    -------
    MissingExtraError or None
        ``"<needed_by> needs the optional extra '<extra>' (missing: <module>): pip install
        'symbogie[<extra>]'"`` (and the ``course`` extra where it brings that extra too); None if the
        module belongs to no extra (then the failure is not a missing optional dependency).
    """
    if isinstance(exc, MissingExtraError):
        return exc
    name = getattr(exc, "name", None) or ""
    top = name.split(".")[0]
    extra = next((e for e, modules in EXTRAS.items() if top in modules), None)
    if extra is None:
        return None
    course = " (or 'symbogie[course]', every extra a class needs)" if extra in COURSE_EXTRAS else ""
    return MissingExtraError(
        f"{needed_by} needs the optional extra '{extra}' (missing: {top}): pip install 'symbogie[{extra}]'{course}",
        name=top,
    )


def require_extra(module: str, needed_by: str):
    """Import ``module``, or raise :class:`MissingExtraError` naming the optional extra that brings it.

    Parameters
    ----------
    module : str
        A module of one of :data:`EXTRAS` (``'scipy.sparse'``, ``'ipywidgets'``).
    needed_by : str
        What needs it, for the message (``'symbogie.timedomain.simulate'``).

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    MissingExtraError
        If it cannot be imported (a ``ModuleNotFoundError`` and a ``ValueError``).
    """
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        err = missing_extra(exc, needed_by)
        if err is None:
            raise
        raise err from None


def check_type(name: str, value, types, what: str):
    """Return ``value`` if it is an instance of ``types``, else raise :class:`InputTypeError`.

    Parameters
    ----------
    name : str
        The field or argument, used in the message (``'model'``).
    value : object
        The value to check.
    types : type or tuple of type
        The accepted types.
    what : str
        What was expected, in words (``'a Model'``).

    Returns
    -------
    object
        ``value``, unchanged.

    Raises
    ------
    InputTypeError
        If ``value`` is not an instance of ``types``; the message names ``name``, ``what`` and the value.
    """
    if not isinstance(value, types):
        raise InputTypeError(f"{name}: expected {what}, got {value!r}")
    return value


def check_real(name: str, value) -> float:
    """Return ``value`` as a finite float or raise ``ValueError`` naming ``name``.

    Parameters
    ----------
    name : str
        The field's name, used in the message (``'rail.mass'``).
    value : object
        The value to check: a real number (not a bool).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    InputTypeError
        If ``value`` is not a real number (both a ``TypeError`` and a ``ValueError``).
    ValueError
        If it is not finite.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputTypeError(f"{name}: expected a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    return value


def check_continuous(track, what: str = "this analysis of a continuously supported track") -> None:
    """Refuse a track on discrete supports for an analysis of continuously supported tracks.

    Parameters
    ----------
    track : Track or CustomTrack
        The track (or anything with a ``spacing`` attribute; None or absent: continuous).
    what : str, optional
        The analysis, for the message.

    Raises
    ------
    ValueError
        ``"track.spacing: <what> cannot take a track on discrete supports ..."`` with the spacing and
        the two ways out: ``track.smeared()`` (the continuous track with the same support per metre)
        and the periodic analyses of :mod:`symbogie.periodic` (docs/periodic.md).
    """
    spacing = getattr(track, "spacing", None)
    if spacing is not None:
        raise ValueError(
            f"track.spacing: {what} cannot take a track on discrete supports (spacing = {spacing:g} m, values "
            "per support); use track.smeared() for the continuous track with the same support per metre, or "
            "the periodic analyses (symbogie.periodic, docs/periodic.md)"
        )


def check_positive(name: str, value) -> float:
    """``value`` as a float if it is finite and > 0, else ``ValueError`` naming ``name``.

    Parameters
    ----------
    name : str
        The field's name, used in the message.
    value : object
        The value to check.

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        If ``value`` is not a real number, not finite, or out of range.
    """
    value = check_real(name, value)
    if value <= 0.0:
        raise ValueError(f"{name}: must be > 0, got {value!r}")
    return value


def check_nonnegative(name: str, value) -> float:
    """``value`` as a float if it is finite and >= 0, else ``ValueError`` naming ``name``.

    Parameters
    ----------
    name : str
        The field's name, used in the message.
    value : object
        The value to check.

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        If ``value`` is not a real number, not finite, or out of range.
    """
    value = check_real(name, value)
    if value < 0.0:
        raise ValueError(f"{name}: must be >= 0, got {value!r}")
    return value


# -- documented valid ranges (docs/limits.md) -------------------------------------------------------
#: Highest frequency [Hz] any computation accepts. Up to here the fast receptance agrees with the
#: mpmath residue reference to 1e-13 of |G(0)| on the presets (tests/numeric/test_limits.py); above it
#: the reference itself stops converging for the three-layer track.
FREQUENCY_MAX_HZ = 1.0e4
#: Most wheels in a vehicle (the coupled system is a dense n x n matrix per frequency).
WHEELS_MAX = 32
#: Most support layers under the rail (the kernel of a new chain is derived with SymPy on first use).
LAYERS_MAX = 7
#: Longest vehicle [m]: distance from the leading to the last wheel.
WHEELBASE_MAX_M = 1000.0
#: Farthest receiver from a load [m]: beyond it the phase ``lambda x`` of a travelling wave loses its digits.
POSITION_MAX_M = 1.0e4
#: Relative rounding of a phase [rad] that still counts as accurate (the roughness phase ``w a_i / V``).
PHASE_RTOL = 1e-8

#: Valid range ``(low, high, unit)`` of every model-file value, by its field name (the model-file keys).
#: Wide enough for every railway track and vehicle (several decades around the usual values);
#: at each edge the receptance is checked against the mpmath reference (tests/numeric/test_limits.py).
FIELD_RANGES = {
    "rail.bending_stiffness": (1e4, 1e9, "N m^2"),
    "rail.mass": (1.0, 1e4, "kg/m"),
    "rail.shear_stiffness": (1e7, 1e12, "N"),
    "rail.rotary_inertia": (0.0, 10.0, "kg m"),
    "rail.axial_force": (-1e8, 1e8, "N"),
    "spring.stiffness": (1e5, 1e11, "N/m^2"),
    "spring.damping": (0.0, 1e7, "N s/m^2"),
    "spring.shear_stiffness": (0.0, 1e9, "N"),
    "mass.mass": (1.0, 1e5, "kg/m"),
    "mass.bending_stiffness": (0.0, 1e10, "N m^2"),
    "vehicle.wheel_mass": (1.0, 1e5, "kg"),
    "vehicle.axle_spacing": (0.1, 1e3, "m"),
    "vehicle.static_load": (0.0, 1e7, "N"),
    "vehicle.contact_stiffness": (1e6, 1e12, "N/m"),
    # bogie frames and car body: magnitudes of real vehicles (they do not enter the receptance)
    "bogie.frame_mass": (1.0, 1e6, "kg"),
    "bogie.frame_pitch_inertia": (1e-3, 1e8, "kg m^2"),
    "bogie.primary_stiffness": (1e2, 1e11, "N/m"),
    "bogie.primary_damping": (0.0, 1e9, "N s/m"),
    "body.mass": (1.0, 1e7, "kg"),
    "body.pitch_inertia": (1e-3, 1e10, "kg m^2"),
    "body.secondary_stiffness": (1e2, 1e11, "N/m"),
    "body.secondary_damping": (0.0, 1e9, "N s/m"),
}

#: Where the messages send the reader for the valid ranges.
LIMITS_DOC = "see docs/limits.md"


def check_range(name: str, value, low: float, high: float, unit: str = "", reason: str = "") -> float:
    """``value`` as a float if it is finite and ``low <= value <= high``, else ``ValueError`` naming ``name``.

    Parameters
    ----------
    name : str
        The field's name, used in the message (``'support[0].stiffness'``).
    value : object
        The value to check: a real number.
    low, high : float
        The valid range, both ends included [``unit``].
    unit : str, optional
        Unit shown in the message (``'N/m^2'``).
    reason : str, optional
        Why the range ends there; default: a pointer to the limits page.

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        ``"<name>: <value> is outside the valid range <low>..<high> [<unit>] (<reason>)"``.
    """
    value = check_real(name, value)
    if not low <= value <= high:
        u = f" [{unit}]" if unit else ""
        raise ValueError(
            f"{name}: {value!r} is outside the valid range {low:g}..{high:g}{u} ({reason or LIMITS_DOC})"
        )
    return value


def check_frequencies_max(name: str, fmax) -> float:
    """``fmax`` [Hz] if it is at most :data:`FREQUENCY_MAX_HZ`, else ``ValueError`` naming ``name``.

    Parameters
    ----------
    name : str
        The field or flag (``'frequency_hz'``, ``'--fmax'``).
    fmax : float
        Highest frequency requested [Hz].

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If ``fmax > FREQUENCY_MAX_HZ``.
    """
    fmax = check_real(name, fmax)
    if fmax > FREQUENCY_MAX_HZ:
        raise ValueError(
            f"{name}: {fmax!r} Hz is beyond the valid range f <= {FREQUENCY_MAX_HZ:g} Hz "
            f"(where the receptance is checked against the mpmath reference; {LIMITS_DOC})"
        )
    return fmax


def _layer_fields(i: int, layer) -> list:
    kind = getattr(layer, "kind", "spring")
    keys = ("stiffness", "damping", "shear_stiffness") if kind == "spring" else ("mass", "bending_stiffness")
    return [(f"support[{i}].{k}", f"{kind}.{k}", getattr(layer, k, None)) for k in keys]


def check_field_ranges(model):
    """``model`` if every value of its model file lies in its range (:data:`FIELD_RANGES`), else ``ValueError``.

    Checks the rail, every support layer, the vehicle's per-wheel values, the number of wheels
    (<= :data:`WHEELS_MAX`), the number of layers (<= :data:`LAYERS_MAX`) and the wheelbase
    (<= :data:`WHEELBASE_MAX_M`). The speed's limit depends on the track's critical speed, a
    number of the numeric floor: :func:`symbogie.numeric.limits.check_model_ranges` checks
    both.

    Parameters
    ----------
    model : Model
        Track and vehicle.

    Returns
    -------
    Model
        ``model`` unchanged.

    Raises
    ------
    ValueError
        Naming the model-file field (``support[0].stiffness``, ``vehicle.wheel_mass[2]``), the
        value and the range.
    """
    track, vehicle = model.track, model.vehicle
    fields = _track_fields(track) + _vehicle_fields(vehicle)
    for name, key, value in fields:
        if value is not None and key in FIELD_RANGES:
            check_range(name, value, *FIELD_RANGES[key])
    span = sum(vehicle.axle_spacing)
    if span > WHEELBASE_MAX_M:
        raise ValueError(
            f"vehicle.axle_spacing: the wheels span {span:g} m, more than the {WHEELBASE_MAX_M:g} m supported "
            f"({LIMITS_DOC})"
        )
    return model


def _track_fields(track) -> list:
    if not hasattr(track, "rail") or not hasattr(track, "support"):
        return []  # a track of user equations: only its speed is checked
    if len(track.support) > LAYERS_MAX:
        raise ValueError(
            f"support: {len(track.support)} layers is more than the {LAYERS_MAX} supported "
            f"(each new chain's kernel is derived symbolically; {LIMITS_DOC})"
        )
    fields = [(f"rail.{k}", f"rail.{k}", getattr(track.rail, k, None)) for k in
              ("bending_stiffness", "mass", "shear_stiffness", "rotary_inertia", "axial_force")]
    for i, layer in enumerate(track.support):
        fields += _layer_fields(i, layer)
    return fields


def _vehicle_fields(vehicle) -> list:
    fields = []
    n = vehicle.n_wheels
    if n > WHEELS_MAX:
        raise ValueError(f"vehicle.axle_spacing: {n} wheels is more than the {WHEELS_MAX} supported ({LIMITS_DOC})")
    for key in ("wheel_mass", "static_load"):
        value = getattr(vehicle, key)
        if isinstance(value, tuple):
            fields += [(f"vehicle.{key}[{i}]", f"vehicle.{key}", v) for i, v in enumerate(value)]
        else:
            fields.append((f"vehicle.{key}", f"vehicle.{key}", value))
    fields += [(f"vehicle.axle_spacing[{i}]", "vehicle.axle_spacing", a) for i, a in enumerate(vehicle.axle_spacing)]
    fields.append(("vehicle.contact_stiffness", "vehicle.contact_stiffness", vehicle.contact_stiffness))
    for b, bogie in enumerate(getattr(vehicle, "bogies", ()) or ()):
        for k in ("frame_mass", "frame_pitch_inertia", "primary_stiffness", "primary_damping"):
            fields.append((f"vehicle.bogie[{b}].{k}", f"bogie.{k}", getattr(bogie, k, None)))
    body = getattr(vehicle, "body", None)
    if body is not None:
        for k in ("mass", "pitch_inertia", "secondary_stiffness", "secondary_damping"):
            fields.append((f"vehicle.body.{k}", f"body.{k}", getattr(body, k, None)))
    return fields


def check_positions_max(name: str, xmax) -> float:
    """``xmax`` [m] if at most :data:`POSITION_MAX_M`, else ``ValueError`` naming ``name``.

    Parameters
    ----------
    name : str
        The field or flag (``'x'``, ``'--x'``).
    xmax : float
        Largest ``|x|`` requested [m].

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If ``xmax > POSITION_MAX_M``.
    """
    xmax = check_real(name, xmax)
    if xmax > POSITION_MAX_M:
        raise ValueError(
            f"{name}: |x| = {xmax!r} m is beyond the valid range |x| <= {POSITION_MAX_M:g} m (farther out the "
            f"phase of a travelling wave, lambda x, loses its digits; {LIMITS_DOC})"
        )
    return xmax


def check_roughness_phase(name: str, speed: float, fmax: float, wheelbase: float) -> float:
    """``speed`` if the roughness phase ``w a_i / V`` of an FRF up to ``fmax`` keeps its digits.

    The phase ``2 pi fmax L / V`` [rad] over the wheelbase ``L`` carries a rounding error of
    about ``1e-16`` of itself; it must stay below :data:`PHASE_RTOL` rad, so
    ``V >= 2 pi fmax L 1e-16 / PHASE_RTOL``.

    Parameters
    ----------
    name : str
        The field or flag (``'vehicle.speed'``).
    speed : float
        ``V`` [m/s], > 0.
    fmax : float
        Highest frequency [Hz].
    wheelbase : float
        Distance from the leading to the last wheel [m].

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If ``V`` is too slow for the phase to be computed.
    """
    phase = 2.0 * math.pi * fmax * wheelbase / speed
    if phase * 2.2e-16 > PHASE_RTOL:
        need = 2.0 * math.pi * fmax * wheelbase * 2.2e-16 / PHASE_RTOL
        raise ValueError(
            f"{name}: V = {speed!r} m/s is too slow for an FRF up to {fmax:g} Hz over a {wheelbase:g} m wheelbase: "
            f"the roughness phase w a / V = {phase:.3g} rad loses its digits (needs V >= {need:.3g} m/s; {LIMITS_DOC})"
        )
    return speed
