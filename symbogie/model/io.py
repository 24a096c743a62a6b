"""Model files: a track and a vehicle as TOML (SI units).

A model file has exactly these keys (unknown keys are errors, with the
nearest valid key suggested)::

    [rail]
    kind = "euler-bernoulli"        # optional; or "timoshenko" (then shear_stiffness, rotary_inertia)
    bending_stiffness = 6.42e6      # EI [N m^2]
    mass = 60.0                     # m1 [kg/m]
    # shear_stiffness = 2.5e8       # kGA [N]     (timoshenko only)
    # rotary_inertia = 0.24         # rhoI [kg m] (timoshenko only)
    # axial_force = -1.0e6          # N [N], tension positive (optional, default 0)
    # loss_factor = 0.02            # eta [-], rail damping (optional, default 0; discrete supports only)
    # [track]                       # optional
    # spacing = 0.6                 # d [m]: the chain below is a discrete support every d (values per support)
    [[support]]                     # layers from the rail downward
    kind = "spring"
    name = "pad"                    # optional label used in messages, plots, the audit
    stiffness = 400e6               # k1 [N/m^2]
    damping = 92.95e3               # c1 [N s/m^2] (optional, default 0)
    # shear_stiffness = 0.0         # G [N], Pasternak (optional, default 0)
    [[support]]
    kind = "mass"
    name = "sleepers"
    mass = 129.0                    # m2 [kg/m]
    # bending_stiffness = 0.0       # EIj [N m^2]: > 0 a beam layer, e.g. a slab (optional)
    [[support]]
    kind = "spring"                 # ballast, to rigid ground
    stiffness = 400e6
    damping = 92.95e3
    [vehicle]
    speed = 60.0                    # V [m/s]
    wheel_mass = 1000.0             # M [kg]: one value, or one per wheel
    axle_spacing = [2.10, 2.25]     # [m], leading wheel first; [] for one wheel
    static_load = 100e3             # Q0 [N]: one value, or one per wheel
    contact_stiffness = 1.5e9       # kH [N/m]
    [[vehicle.bogie]]               # optional, any number; each wheel in at most one bogie
    wheels = [0, 1, 2]              # indices, leading wheel 0
    frame_mass = 3000.0             # M_b [kg]
    frame_pitch_inertia = 4000.0    # J_b [kg m^2] about the bogie centre
    primary_stiffness = 1.5e6       # k_p [N/m] per wheel
    primary_damping = 2.0e4         # c_p [N s/m] per wheel (optional, default 0)
    [vehicle.body]                  # optional; needs at least one bogie
    mass = 38e3                     # M_c [kg]
    pitch_inertia = 1.9e6           # J_c [kg m^2] about the body centre
    secondary_stiffness = 0.55e6    # k_s [N/m] per bogie
    secondary_damping = 3.0e4       # c_s [N s/m] per bogie (optional, default 0)

With ``[track] spacing`` the support values are per support: a spring's ``stiffness`` [N/m]
and ``damping`` [N s/m], a mass layer's ``mass`` [kg]; a discrete chain has no
``shear_stiffness`` and no ``bending_stiffness``.

Every error is a :class:`ValueError` whose message starts with the dotted
field (``support[0].stiffness``, ``vehicle.wheel_mass[2]``) and shows the
offending value; errors of a file also name the file.

Reading uses :mod:`tomllib`; writing uses the small writer below (the schema
only has numbers, strings and lists of numbers), atomically (a temporary file
in the target directory, then :func:`os.replace`).

Named presets (:data:`PRESETS`) can stand in for a file wherever the command
line takes ``MODEL``: see :func:`resolve_model`.
"""

from __future__ import annotations

import difflib
import math
import os
import tempfile
import tomllib
from pathlib import Path

from .track import Mass, Rail, Spring, Track
from .validate import InputTypeError
from .validate import check_real as _number
from .vehicle import Body, Bogie, Model, Vehicle, check_model, prefixed_errors

__all__ = [
    "load_model",
    "save_model",
    "model_to_dict",
    "model_from_dict",
    "dumps",
    "loads",
    "resolve_model",
    "read_text_file",
    "PRESETS",
]

_TOP = ("rail", "support", "vehicle", "track")
_REQUIRED_TOP = ("rail", "support", "vehicle")
_TRACK = ("spacing",)
_RAIL = ("kind", "bending_stiffness", "mass", "shear_stiffness", "rotary_inertia", "axial_force", "loss_factor")
_SPRING = ("kind", "name", "stiffness", "damping", "shear_stiffness")
_MASS = ("kind", "name", "mass", "bending_stiffness")
_VEHICLE_REQUIRED = ("speed", "wheel_mass", "axle_spacing", "static_load", "contact_stiffness")
_VEHICLE = _VEHICLE_REQUIRED + ("bogie", "body")
_BOGIE = ("wheels", "frame_mass", "frame_pitch_inertia", "primary_stiffness", "primary_damping")
_BODY = ("mass", "pitch_inertia", "secondary_stiffness", "secondary_damping")
_KINDS = ("spring", "mass")


def _presets() -> dict:
    from . import presets

    def with_track(track):
        def make():
            m = presets.mazilu_gheti()
            return Model(track(), m.vehicle)

        return make

    def two_bogies():
        m = presets.mazilu_gheti()
        return Model(
            m.track,
            Vehicle(
                speed=m.speed,
                wheel_mass=1000.0,
                axle_spacing=(2.10, 2.25, 10.0, 2.10, 2.25),
                static_load=100e3,
                contact_stiffness=1.5e9,
            ),
        )

    return {
        "mazilu-gheti": presets.mazilu_gheti,
        "mazilu-gheti-one-layer": with_track(presets.one_layer),
        "mazilu-gheti-three-layer": with_track(presets.three_layer),
        "two-bogies": two_bogies,
        "mazilu-gheti-bogie-body": presets.mazilu_gheti_bogie_body,
        "mazilu-gheti-timoshenko": with_track(presets.timoshenko_track),
        "slab-track": with_track(presets.slab_track),
        "ballasted-sleepers": presets.ballasted_sleepers,
    }


#: Names accepted for ``MODEL`` on the command line, and what they are.
PRESETS = {
    "mazilu-gheti": "the paper's printed parameter set (three-axle bogie, V = 60 m/s)",
    "mazilu-gheti-one-layer": "the paper's bogie on its rail and railpad over rigid ground",
    "mazilu-gheti-three-layer": "the paper's bogie on a three-layer track (ballast mass, subgrade)",
    "two-bogies": "two of the paper's bogies, 10 m apart (6 wheels)",
    "mazilu-gheti-bogie-body": "two of the paper's bogies with frames, primary suspension and a car body (6 wheels)",
    "ballasted-sleepers": "the paper's bogie on a ballasted track with sleepers every 0.6 m (values per support)",
}


# -- validation helpers ---------------------------------------------------------------------------
def _unknown(field: str, key: str, valid) -> ValueError:
    name = f"{field}.{key}" if field else key
    close = difflib.get_close_matches(key, list(valid), n=1, cutoff=0.6)
    hint = f"did you mean {close[0]!r}?" if close else "valid keys: " + ", ".join(valid)
    return ValueError(f"{name}: unknown key; {hint}")


def _table(field: str, value, valid, required) -> dict:
    if not isinstance(value, dict):
        raise InputTypeError(f"{field}: expected a table, got {value!r}")
    for key in value:
        if key not in valid:
            raise _unknown(field, key, valid)
    for key in required:
        if key not in value:
            raise ValueError(f"{field}.{key}: missing key (required: {', '.join(required)})")
    return value


def _number_or_list(field: str, value):
    if isinstance(value, (list, tuple)):
        return tuple(_number(f"{field}[{i}]", v) for i, v in enumerate(value))
    return _number(field, value)


def _relabel(prefix: str, make):
    """Call ``make()``, prefixing the field of any ValueError it raises with ``prefix`` (its class kept)."""
    try:
        return make()
    except ValueError as exc:
        raise type(exc)(f"{prefix}{exc}") from None  # the same class: a wrong type stays an InputTypeError


def _text(field: str, value) -> str:
    if not isinstance(value, str):
        raise InputTypeError(f"{field}: expected a text in quotes, got {value!r}")
    return value


def _rail_from(rail: dict) -> Rail:
    """A :class:`Rail` from its table; the timoshenko keys only with ``kind = 'timoshenko'``."""
    kind = _text("rail.kind", rail.get("kind", "euler-bernoulli"))
    opt = {}
    for key in ("shear_stiffness", "rotary_inertia"):
        if key in rail:
            opt[key] = _number(f"rail.{key}", rail[key])
    return Rail(
        bending_stiffness=_number("rail.bending_stiffness", rail["bending_stiffness"]),
        mass=_number("rail.mass", rail["mass"]),
        kind=kind,
        axial_force=_number("rail.axial_force", rail.get("axial_force", 0.0)),
        loss_factor=_number("rail.loss_factor", rail.get("loss_factor", 0.0)),
        **opt,
    )


def _layer_from(i: int, layer) -> Spring | Mass:
    field = f"support[{i}]"
    if not isinstance(layer, dict):
        raise InputTypeError(f"{field}: expected a table, got {layer!r}")
    if "kind" not in layer:
        raise ValueError(f"{field}.kind: missing key (one of {', '.join(map(repr, _KINDS))})")
    kind = layer["kind"]
    if kind not in _KINDS:
        close = difflib.get_close_matches(str(kind), _KINDS, n=1, cutoff=0.6)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ValueError(f"{field}.kind: expected 'spring' or 'mass', got {kind!r}{hint}")
    name = _text(f"{field}.name", layer["name"]) if "name" in layer else None
    if kind == "spring":
        _table(field, layer, _SPRING, ("kind", "stiffness"))
        k = _number(f"{field}.stiffness", layer["stiffness"])
        c = _number(f"{field}.damping", layer.get("damping", 0.0))
        g = _number(f"{field}.shear_stiffness", layer.get("shear_stiffness", 0.0))
        return _relabel(f"{field}.", lambda: Spring(stiffness=k, damping=c, shear_stiffness=g, name=name))
    if "stiffness" in layer or "damping" in layer:
        key = "stiffness" if "stiffness" in layer else "damping"
        raise ValueError(
            f"{field}.{key}: unknown key (a mass layer has no {key}: that is a spring layer's); "
            f"valid keys: {', '.join(_MASS)}"
        )
    _table(field, layer, _MASS, ("kind", "mass"))
    m = _number(f"{field}.mass", layer["mass"])
    e = _number(f"{field}.bending_stiffness", layer.get("bending_stiffness", 0.0))
    return _relabel(f"{field}.", lambda: Mass(mass=m, bending_stiffness=e, name=name))


def _track_to_dict(track: Track) -> tuple[dict, list]:
    """The ``[rail]`` table and the ``[[support]]`` list of ``track``; optional keys only when set."""
    r = track.rail
    rail = {"bending_stiffness": r.bending_stiffness, "mass": r.mass}
    if r.kind != "euler-bernoulli":
        rail = {"kind": r.kind, **rail, "shear_stiffness": r.shear_stiffness, "rotary_inertia": r.rotary_inertia}
    if r.axial_force != 0.0:
        rail["axial_force"] = r.axial_force
    if r.loss_factor != 0.0:
        rail["loss_factor"] = r.loss_factor
    support = []
    for layer in track.support:
        d = {"kind": layer.kind}
        if layer.name:
            d["name"] = layer.name
        if isinstance(layer, Spring):
            d.update(stiffness=layer.stiffness, damping=layer.damping)
            if layer.shear_stiffness != 0.0:
                d["shear_stiffness"] = layer.shear_stiffness
        else:
            d["mass"] = layer.mass
            if layer.bending_stiffness != 0.0:
                d["bending_stiffness"] = layer.bending_stiffness
        support.append(d)
    return rail, support


# -- dict <-> Model -------------------------------------------------------------------------------
def model_from_dict(data) -> Model:
    """Build a :class:`~symbogie.model.Model` from the parsed TOML structure.

    Parameters
    ----------
    data : dict
        ``{"rail": {...}, "support": [{...}, ...], "vehicle": {...}}`` and an
        optional ``"track": {"spacing": d}``, with the keys of the module
        docstring; numbers in SI units.

    Returns
    -------
    Model

    Raises
    ------
    ValueError
        For an unknown key (the nearest valid key suggested), a missing key, a
        wrong type, a non-finite or out-of-range value, or per-wheel lists that
        do not fit ``vehicle.axle_spacing``. The message starts with the dotted
        field name and shows the value.
    """
    if not isinstance(data, dict):
        raise InputTypeError(f"model: expected a table with keys {', '.join(_TOP)}, got {data!r}")
    for key in data:
        if key not in _TOP:
            raise _unknown("", key, _TOP)
    for key in _REQUIRED_TOP:
        if key not in data:
            raise ValueError(
                f"{key}: missing {'array of tables [[' if key == 'support' else 'table ['}{key}"
                f"{']]' if key == 'support' else ']'}"
            )
    rail = _table("rail", data["rail"], _RAIL, ("bending_stiffness", "mass"))
    rail = _relabel("", lambda: _rail_from(rail))

    support = data["support"]
    if not isinstance(support, list):
        raise InputTypeError(f"support: expected an array of tables ([[support]]), got {support!r}")
    if not support:
        raise ValueError("support: at least one layer is required, got []")
    layers = [_layer_from(i, layer) for i, layer in enumerate(support)]
    spacing = None
    if "track" in data:
        spacing = _table("track", data["track"], _TRACK, ()).get("spacing")
        spacing = None if spacing is None else _number("track.spacing", spacing)
    track = _relabel("", lambda: Track(rail, tuple(layers), spacing=spacing))

    veh = _table("vehicle", data["vehicle"], _VEHICLE, _VEHICLE_REQUIRED)
    spacing = veh["axle_spacing"]
    if not isinstance(spacing, list):
        raise InputTypeError(
            f"vehicle.axle_spacing: "
            f"expected a list of spacings [m] ([] for one wheel), got {spacing!r}"
        )
    vehicle = Vehicle(
        speed=_number("vehicle.speed", veh["speed"]),
        wheel_mass=_number_or_list("vehicle.wheel_mass", veh["wheel_mass"]),
        axle_spacing=tuple(_number(f"vehicle.axle_spacing[{i}]", a) for i, a in enumerate(spacing)),
        static_load=_number_or_list("vehicle.static_load", veh["static_load"]),
        contact_stiffness=_number("vehicle.contact_stiffness", veh["contact_stiffness"]),
        **_suspension_from(veh),
    )
    return Model(track, vehicle)


def _suspension_from(veh: dict) -> dict:
    """``bogies`` and ``body`` from the ``[[vehicle.bogie]]`` and ``[vehicle.body]`` tables.

    Keys: docs/model-file.md, :ref:`model-file-vehicle`.
    """
    out: dict = {}
    if "bogie" in veh:
        tables = veh["bogie"]
        if not isinstance(tables, list):
            raise InputTypeError(f"vehicle.bogie: expected an array of tables ([[vehicle.bogie]]), got {tables!r}")
        bogies = []
        for b, tbl in enumerate(tables):
            field = f"vehicle.bogie[{b}]"
            _table(field, tbl, _BOGIE, _BOGIE[:4])
            wheels = tbl["wheels"]
            if not isinstance(wheels, list):
                raise InputTypeError(
                    f"{field}.wheels: "
                    f"expected a list of wheel indices (leading wheel 0), got {wheels!r}"
                )
            kw = {k: _number(f"{field}.{k}", tbl[k]) for k in _BOGIE[1:] if k in tbl}
            bogies.append(prefixed_errors(field, lambda kw=kw, wheels=wheels: Bogie(wheels=tuple(wheels), **kw)))
        out["bogies"] = tuple(bogies)
    if "body" in veh:
        tbl = veh["body"]
        if not isinstance(tbl, dict):
            raise InputTypeError(f"vehicle.body: expected a table ([vehicle.body]), got {tbl!r}")
        _table("vehicle.body", tbl, _BODY, _BODY[:3])
        kw = {k: _number(f"vehicle.body.{k}", tbl[k]) for k in _BODY if k in tbl}
        out["body"] = prefixed_errors("vehicle.body", lambda: Body(**kw))
    return out


def _suspension_to(v: Vehicle) -> dict:
    """The ``bogie`` and ``body`` entries of the vehicle table (none for free wheels)."""
    out: dict = {}
    if v.bogies:
        out["bogie"] = [
            {
                "wheels": list(b.wheels),
                "frame_mass": b.frame_mass,
                "frame_pitch_inertia": b.frame_pitch_inertia,
                "primary_stiffness": b.primary_stiffness,
                "primary_damping": b.primary_damping,
            }
            for b in v.bogies
        ]
    if v.body is not None:
        out["body"] = {
            "mass": v.body.mass,
            "pitch_inertia": v.body.pitch_inertia,
            "secondary_stiffness": v.body.secondary_stiffness,
            "secondary_damping": v.body.secondary_damping,
        }
    return out


_SUSPENSION_UNITS = {
    "wheels": "indices, leading wheel 0",
    "frame_mass": "M_b [kg]",
    "frame_pitch_inertia": "J_b [kg m^2] about the bogie centre",
    "primary_stiffness": "k_p [N/m] per wheel",
    "primary_damping": "c_p [N s/m] per wheel",
    "mass": "M_c [kg]",
    "pitch_inertia": "J_c [kg m^2] about the body centre",
    "secondary_stiffness": "k_s [N/m] per bogie",
    "secondary_damping": "c_s [N s/m] per bogie",
}


def _suspension_lines(d: dict) -> list:
    """TOML lines of the ``[[vehicle.bogie]]`` and ``[vehicle.body]`` tables."""
    lines: list = []
    for b in d.get("bogie", []):
        lines += ["", "[[vehicle.bogie]]"]
        lines += [
            f"{k} = {'[' + ', '.join(str(int(i)) for i in x) + ']' if k == 'wheels' else _fmt(x)}"
            f"  # {_SUSPENSION_UNITS[k]}"
            for k, x in b.items()
        ]
    if "body" in d:
        lines += ["", "[vehicle.body]"]
        lines += [f"{k} = {_fmt(x)}  # {_SUSPENSION_UNITS[k]}" for k, x in d["body"].items()]
    return lines


def model_to_dict(model: Model) -> dict:
    """The TOML structure of ``model`` (inverse of :func:`model_from_dict`).

    Parameters
    ----------
    model : Model
        Track and vehicle.

    Returns
    -------
    dict
        ``{"rail": {...}, "support": [...], "vehicle": {...}}`` with the keys of
        the module docstring, SI units; per-wheel values stay lists, common
        values stay numbers.
    """
    check_model(model)
    rail, support = _track_to_dict(model.track)
    v = model.vehicle

    def scalar_or_list(value):
        return list(value) if isinstance(value, tuple) else value

    track = {} if model.track.spacing is None else {"track": {"spacing": model.track.spacing}}
    return track | {
        "rail": rail,
        "support": support,
        "vehicle": {
            "speed": v.speed,
            "wheel_mass": scalar_or_list(v.wheel_mass),
            "axle_spacing": list(v.axle_spacing),
            "static_load": scalar_or_list(v.static_load),
            "contact_stiffness": v.contact_stiffness,
        }
        | _suspension_to(v),
    }


# -- text <-> Model -------------------------------------------------------------------------------
_UNITS = {
    "bending_stiffness": "EI [N m^2]",
    "rail.mass": "m1 [kg/m]",
    "stiffness": "[N/m^2]",
    "damping": "[N s/m^2]",
    "layer.mass": "[kg/m]",
    "layer.bending_stiffness": "EIj [N m^2] (beam layer)",
    "rail.shear_stiffness": "kGA [N] (timoshenko)",
    "rail.rotary_inertia": "rhoI [kg m] (timoshenko)",
    "rail.axial_force": "N [N], tension positive",
    "rail.loss_factor": "eta [-], rail loss factor",
    "spacing": "d [m], one support every d",
    "shear_stiffness": "G [N] (Pasternak)",
    "speed": "V [m/s]",
    "wheel_mass": "M [kg]",
    "axle_spacing": "[m], leading wheel first",
    "static_load": "Q0 [N]",
    "contact_stiffness": "kH [N/m]",
}


#: Units of the support values of a discrete track (per support).
_DISCRETE_UNITS = {"stiffness": "[N/m] per support", "damping": "[N s/m] per support",
                   "mass": "[kg] per support"}


def _fmt(value) -> str:
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    value = float(value)
    if not math.isfinite(value):  # pragma: no cover - models only hold finite values
        raise ValueError(f"value: cannot write a non-finite number to a model file, got {value!r}")
    return repr(value)  # shortest round-trip repr is valid TOML (e.g. 60.0, 400000000.0, 1e-05)


def dumps(model: Model) -> str:
    """The TOML text of ``model`` (SI units, each value commented with its unit).

    Parameters
    ----------
    model : Model
        Track and vehicle.

    Returns
    -------
    str
        TOML; :func:`loads` gives back an equal model (floats are written with
        their shortest round-trip representation).
    """
    d = model_to_dict(model)
    lines = ["# symbogie model file (SI units)", "[rail]"]
    for key, value in d["rail"].items():
        unit = _UNITS.get(f"rail.{key}", _UNITS.get(key))
        lines.append(f"{key} = {_fmt(value)}" + (f"  # {unit}" if unit else ""))
    if "track" in d:
        lines += ["", "[track]", f"spacing = {_fmt(d['track']['spacing'])}  # {_UNITS['spacing']}"]
    units = _DISCRETE_UNITS if "track" in d else {}
    for layer in d["support"]:
        lines += ["", "[[support]]"]
        for key, value in layer.items():
            unit = units.get(key, _UNITS.get(f"layer.{key}", _UNITS.get(key)))
            lines.append(f"{key} = {_fmt(value)}" + (f"  # {unit}" if unit else ""))
    lines += ["", "[vehicle]"]
    for key, value in d["vehicle"].items():
        if key not in ("bogie", "body"):
            lines.append(f"{key} = {_fmt(value)}  # {_UNITS[key]}")
    lines += _suspension_lines(d["vehicle"])
    return "\n".join(lines) + "\n"


def loads(text: str, source: str = "<string>") -> Model:
    """Parse TOML text into a Model.

    Parameters
    ----------
    text : str
        TOML with the keys of the module docstring.
    source : str
        Where the text came from (a path), named in error messages.

    Returns
    -------
    Model

    Raises
    ------
    ValueError
        ``"<source>: malformed TOML: ..."``, or the error of
        :func:`model_from_dict` followed by ``(in <source>)``.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{source}: malformed TOML: {exc}") from None
    try:
        return model_from_dict(data)
    except ValueError as exc:
        raise ValueError(f"{exc} (in {source})") from None


def load_model(path) -> Model:
    """Read a model file.

    Parameters
    ----------
    path : str or os.PathLike
        A TOML file with the keys of the module docstring.

    Returns
    -------
    Model

    Raises
    ------
    ValueError
        If the file is missing, unreadable, not UTF-8 or not valid TOML (the
        message names the path), or a key or value is wrong (the message names
        the dotted field, the value and the path).
    """
    p, text = read_text_file(path, "model")
    return loads(text, source=str(p))


def read_text_file(path, kind: str) -> tuple[Path, str]:
    """The UTF-8 text of a ``kind`` file (``'model'``, ``'study'``), or a ValueError naming the path.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    kind : str
        What the file is, for the messages (``'<path>: no such model file'``).

    Returns
    -------
    path, text : pathlib.Path, str

    Raises
    ------
    ValueError
        If ``path`` is not a path, or the file is missing, a directory, unreadable or not UTF-8.
    """
    try:
        p = Path(os.fspath(path))
    except TypeError:
        raise InputTypeError(f"path: expected a file path, got {path!r}") from None
    try:
        return p, p.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise ValueError(f"{p}: no such {kind} file") from None
    except IsADirectoryError:
        raise ValueError(f"{p}: is a directory, not a {kind} file") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{p}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise ValueError(f"{p}: cannot read {kind} file ({exc.strerror})") from None


def write_text_atomic(path, text: str) -> None:
    """Write ``text`` to ``path`` via a temporary file in the same directory and :func:`os.replace`.

    Either the complete file appears under ``path`` or nothing changes.

    Parameters
    ----------
    path : str or os.PathLike
        Target file; its directory must exist.
    text : str
        Content, written as UTF-8 with ``\\n`` line ends.
    """
    p = Path(os.fspath(path))
    directory = p.parent if str(p.parent) else Path(".")
    if not directory.is_dir():
        raise ValueError(f"{p}: directory {str(directory)!r} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def save_model(model: Model, path) -> None:
    """Write ``model`` to a TOML file, atomically (temporary file, then :func:`os.replace`).

    Parameters
    ----------
    model : Model
        Track and vehicle.
    path : str or os.PathLike
        Target file; its directory must exist. An existing file is replaced.
        ``load_model(path)`` gives back an equal model.

    Raises
    ------
    ValueError
        If the directory does not exist or the file cannot be written (nothing
        is written then).
    """
    text = dumps(model)
    try:
        write_text_atomic(path, text)
    except OSError as exc:
        raise ValueError(f"{path}: cannot write model file ({exc.strerror})") from None


def resolve_model(name_or_path) -> Model:
    """A model from a file path or a preset name (see :data:`PRESETS`).

    Parameters
    ----------
    name_or_path : str or os.PathLike
        A TOML model file, or one of ``mazilu-gheti``, ``mazilu-gheti-one-layer``,
        ``mazilu-gheti-three-layer``, ``two-bogies``, ``mazilu-gheti-bogie-body``, ...
        (:data:`PRESETS`). An existing file wins over
        a preset of the same name.

    Returns
    -------
    Model

    Raises
    ------
    ValueError
        Naming ``MODEL`` (with the nearest preset suggested) if neither a file
        nor a preset of that name exists, or the error of :func:`load_model`.
    """
    text = os.fspath(name_or_path)
    p = Path(text)
    if p.exists():
        return load_model(p)
    presets = _presets()
    if text in presets:
        return presets[text]()
    if p.suffix.lower() == ".toml" or os.sep in text:
        return load_model(p)  # raises "no such model file"
    close = difflib.get_close_matches(text, list(presets), n=1, cutoff=0.6)
    hint = f"did you mean {close[0]!r}? " if close else ""
    raise ValueError(f"MODEL: no model file or preset named {text!r}; {hint}presets: {', '.join(presets)}")
