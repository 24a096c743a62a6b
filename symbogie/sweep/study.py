"""Study files: which models to evaluate and what to keep of each.

A study is a TOML file (SI units)::

    model = "mazilu-gheti"                 # a preset name or a model file (relative to the study file)
    chunk_size = 16                        # optional: models per chunk of work and of the store
    [outputs]
    frequency_hz = { start = 10.0, stop = 200.0, num = 500 }     # or a list of frequencies [Hz]
    quantities = ["contact_force", "wheel", "undamped_resonances", "peak_deflection"]
    resonance_band_hz = [5.0, 200.0]       # optional: band searched for resonances [Hz]
    deflection_x_m = { start = -12.35, stop = 8.0, num = 161 }   # optional: where peak_deflection looks [m]

    [[vary]]                               # grid axes: the study is their product
    parameter = "support[2].stiffness"     # a dotted key of the model file (layer names work too)
    values = [50e6, 100e6, 200e6, 400e6]
    [[vary]]
    parameter = "vehicle.speed"
    linspace = [20.0, 120.0, 6]            # num values from start to stop, evenly spaced
    # logspace = [1e6, 1e9, 7]             # num values from start to stop, evenly spaced in log
    # name = "speed"                       # optional: the dimension's name in the store

or, instead of ``[[vary]]``, random sampling::

    [sample]
    n = 1000                               # number of models
    seed = 1                               # the same seed gives the same models
    method = "latin-hypercube"             # or "random"
    [[sample.parameter]]
    name = "ballast.stiffness"
    distribution = "lognormal"             # X = exp(mu + sigma Z), Z standard normal
    mu = 19.8
    sigma = 0.3
    [[sample.parameter]]
    name = "vehicle.speed"
    distribution = "uniform"               # low, high
    low = 20.0
    high = 120.0
    # distribution = "normal" takes mean, std; dim = "speed" renames the coordinate in the store

Quantities: ``contact_force`` [N/m], ``wheel`` [m/m], ``rail`` [m/m] (complex
FRFs per unit roughness, :func:`symbogie.frf`), ``undamped_resonances`` and
``resonances`` [Hz] (:func:`symbogie.resonances` undamped / damped),
``peak_deflection`` [m] (the largest dead-load deflection on ``deflection_x_m``,
:func:`symbogie.deflection`).

Latin-hypercube sampling (McKay, Beckman & Conover 1979): for each parameter
independently, ``u_k = (pi_k + U_k) / n`` with ``pi`` a random permutation of
``0..n-1`` and ``U_k`` uniform on [0, 1); the value is the inverse CDF at
``u_k``, so each of the ``n`` equal-probability strata holds exactly one model.

:func:`load_study` and :func:`parse_study` check everything before anything
runs: unknown keys (nearest valid key suggested), bad parameter keys, empty or
non-positive counts, unknown distributions, and every grid value against the
model's own validation (a negative stiffness in a grid is an error here, not a
failed model later). Every error is a ``ValueError`` naming the field.

Pure Python and NumPy (no dask, xarray or zarr).
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
import numbers
import os
import re
import tomllib
from dataclasses import asdict, dataclass, field
from pathlib import Path
from statistics import NormalDist

import numpy as np

from ..model.io import read_text_file, resolve_model
from ..model.validate import InputTypeError, check_continuous, check_real
from ..model.vehicle import Model
from .parameters import Parameter, apply_parameters, resolve_parameter

__all__ = [
    "Axis",
    "Distribution",
    "Study",
    "load_study",
    "parse_study",
    "latin_hypercube",
    "QUANTITIES",
    "METHODS",
    "DISTRIBUTIONS",
]

#: Quantities a study can keep, with their unit.
QUANTITIES = {
    "contact_force": "N/m",
    "wheel": "m/m",
    "rail": "m/m",
    "undamped_resonances": "Hz",
    "resonances": "Hz",
    "peak_deflection": "m",
}
FRF_QUANTITIES = ("contact_force", "wheel", "rail")
RESONANCE_QUANTITIES = ("undamped_resonances", "resonances")
METHODS = ("latin-hypercube", "random")
#: Distributions and their keys.
DISTRIBUTIONS = {"uniform": ("low", "high"), "normal": ("mean", "std"), "lognormal": ("mu", "sigma")}

_TOP = ("model", "description", "chunk_size", "outputs", "vary", "sample")
_OUTPUTS = ("frequency_hz", "quantities", "resonance_band_hz", "deflection_x_m")
_VARY = ("parameter", "values", "linspace", "logspace", "name")
_SAMPLE = ("n", "seed", "method", "parameter")
_RESERVED = (
    "frequency", "wheel", "sample", "mode", "damped_mode", "chunk", "record", "chunk_record", "error", "warning",
    "wheel_displacement", "rail_displacement",
) + tuple(QUANTITIES)
#: Largest default chunk [models].
CHUNK_SIZE_MAX = 64


# -- small checks ----------------------------------------------------------------------------------
def _suggest(field: str, key: str, valid, what: str = "unknown key") -> ValueError:
    close = difflib.get_close_matches(str(key), list(valid), n=1, cutoff=0.6)
    close = close or [v for v in valid if str(key) and v.startswith(str(key))][:1]
    hint = f"did you mean {close[0]!r}?" if close else "valid: " + ", ".join(valid)
    return ValueError(f"{field}: {what} {key!r}; {hint}")


def _table(field: str, value, valid, required=()) -> dict:
    if not isinstance(value, dict):
        raise InputTypeError(f"{field}: expected a table, got {value!r}")
    for key in value:
        if key not in valid:
            raise _suggest(field, key, valid)
    for key in required:
        if key not in value:
            raise ValueError(f"{field}.{key}: missing key (required: {', '.join(required)})")
    return value


def _count(field: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputTypeError(f"{field}: expected a whole number, got {value!r}")
    if value <= 0:
        raise ValueError(f"{field}: must be > 0, got {value!r}")
    return int(value)


def _range(field: str, value, log: bool = False) -> np.ndarray:
    """``[start, stop, num]`` or ``{start, stop, num}`` -> the values."""
    if isinstance(value, dict):
        _table(field, value, ("start", "stop", "num"), ("start", "stop", "num"))
        start, stop, num = value["start"], value["stop"], value["num"]
        names = (f"{field}.start", f"{field}.stop", f"{field}.num")
    elif isinstance(value, list) and len(value) == 3:
        start, stop, num = value
        names = (f"{field}[0]", f"{field}[1]", f"{field}[2]")
    else:
        raise ValueError(f"{field}: expected [start, stop, num], got {value!r}")
    start, stop, num = check_real(names[0], start), check_real(names[1], stop), _count(names[2], num)
    if log:
        for name, v in zip(names, (start, stop)):
            if v <= 0:
                raise ValueError(f"{name}: a logspace needs values > 0, got {v!r}")
        return np.geomspace(start, stop, num)
    return np.linspace(start, stop, num)


def _values(field: str, value) -> np.ndarray:
    if not isinstance(value, list):
        raise InputTypeError(f"{field}: expected a list of numbers, got {value!r}")
    if not value:
        raise ValueError(f"{field}: empty axis (at least one value is required), got []")
    return np.array([check_real(f"{field}[{i}]", v) for i, v in enumerate(value)], dtype=float)


def _dim_name(key: str) -> str:
    return re.sub(r"\W+", "_", key).strip("_")


# -- parts of a study --------------------------------------------------------------------------------
@dataclass(frozen=True)
class Axis:
    """One grid axis of a study.

    Attributes
    ----------
    parameter : Parameter
        The varied parameter.
    values : ndarray
        Its values, in ``parameter.units``.
    dim : str
        The dimension's name in the result store.
    """

    parameter: Parameter
    values: np.ndarray
    dim: str


@dataclass(frozen=True)
class Distribution:
    """A sampled parameter and its distribution.

    Attributes
    ----------
    parameter : Parameter
        The sampled parameter.
    kind : str
        ``'uniform'`` (``low``, ``high``), ``'normal'`` (``mean``, ``std``) or
        ``'lognormal'`` (``mu``, ``sigma`` of ``ln X``).
    args : tuple of float
        The distribution's two numbers, in the order above.
    dim : str
        The coordinate's name in the result store.
    """

    parameter: Parameter
    kind: str
    args: tuple
    dim: str

    def ppf(self, u) -> np.ndarray:
        """Inverse cumulative distribution function.

        Parameters
        ----------
        u : array_like
            Probabilities in (0, 1).

        Returns
        -------
        ndarray
            The quantiles, in the parameter's unit.
        """
        u = np.asarray(u, dtype=float)
        a, b = self.args
        if self.kind == "uniform":
            return a + (b - a) * u
        z = _norm_ppf(u)
        return a + b * z if self.kind == "normal" else np.exp(a + b * z)

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` independent draws.

        Parameters
        ----------
        rng : numpy.random.Generator
            The random stream.
        n : int
            Number of draws.

        Returns
        -------
        ndarray, shape (n,)
        """
        a, b = self.args
        if self.kind == "uniform":
            return rng.uniform(a, b, n)
        if self.kind == "normal":
            return rng.normal(a, b, n)
        return rng.lognormal(a, b, n)


def _norm_ppf(u: np.ndarray) -> np.ndarray:
    """Standard normal quantiles by :meth:`statistics.NormalDist.inv_cdf` (the same numbers everywhere)."""
    inv = np.frompyfunc(NormalDist().inv_cdf, 1, 1)
    return np.asarray(inv(u), dtype=float)


def latin_hypercube(distributions, n: int, rng: np.random.Generator) -> np.ndarray:
    """Latin-hypercube sample: each of ``n`` equal-probability strata of every parameter once.

    ``u_k = (pi_k + U_k) / n``, ``pi`` a random permutation of ``0..n-1`` and
    ``U_k ~ U[0, 1)``, independently per parameter; the value is the
    distribution's inverse CDF at ``u_k`` (McKay, Beckman & Conover 1979).

    Parameters
    ----------
    distributions : sequence of Distribution
        One per parameter.
    n : int
        Number of models.
    rng : numpy.random.Generator
        The random stream (the same seed gives the same sample).

    Returns
    -------
    ndarray, shape (n, n_parameters)
    """
    out = np.empty((n, len(distributions)))
    for j, d in enumerate(distributions):
        u = (rng.permutation(n) + rng.uniform(0.0, 1.0, n)) / n
        u = np.clip(u, np.finfo(float).tiny, np.nextafter(1.0, 0.0))
        out[:, j] = d.ppf(u)
    return out


@dataclass(frozen=True)
class Study:
    """A checked study: the base model, the varied parameters, the outputs, the chunks.

    Build it with :func:`load_study` or :func:`parse_study`.

    Attributes
    ----------
    model : Model
        The base model.
    model_ref : str
        The ``model`` entry of the file (a preset name or a path).
    quantities : tuple of str
        What to keep (keys of :data:`QUANTITIES`).
    frequency_hz : ndarray or None
        FRF frequencies [Hz] (None without FRF quantities).
    resonance_band_hz : tuple of float
        ``(fmin, fmax)`` [Hz] searched for resonances.
    deflection_x_m : ndarray
        Positions [m] where ``peak_deflection`` looks for the largest deflection.
    axes : tuple of Axis
        Grid axes (empty for a sampled study).
    sampling : tuple of Distribution
        Sampled parameters (empty for a grid study).
    n_samples, seed, method : int, int, str
        Of a sampled study (``method`` ``'latin-hypercube'`` or ``'random'``).
    chunk_size : int
        Models per chunk (at most; grid chunks are blocks of the grid).
    samples : ndarray or None
        The sampled values, shape (n_samples, n_parameters).
    description : str
        Free text of the file.
    """

    model: Model
    model_ref: str
    quantities: tuple
    frequency_hz: np.ndarray | None
    resonance_band_hz: tuple
    deflection_x_m: np.ndarray
    axes: tuple = ()
    sampling: tuple = ()
    n_samples: int = 0
    seed: int = 0
    method: str = "latin-hypercube"
    chunk_size: int = 1
    samples: np.ndarray | None = field(default=None, repr=False)
    description: str = ""

    # -- shape ------------------------------------------------------------
    @property
    def is_grid(self) -> bool:
        """True for a grid study (``[[vary]]``), False for a sampled one (``[sample]``)."""
        return bool(self.axes)

    @property
    def parameters(self) -> tuple:
        """The varied :class:`Parameter` objects, in axis (or sampling) order."""
        return tuple(a.parameter for a in (self.axes or self.sampling))

    @property
    def dims(self) -> tuple:
        """The model dimensions of the store: one per grid axis, or ``('sample',)``."""
        return tuple(a.dim for a in self.axes) if self.is_grid else ("sample",)

    @property
    def shape(self) -> tuple:
        """Number of models along each of :attr:`dims`."""
        return tuple(a.values.size for a in self.axes) if self.is_grid else (self.n_samples,)

    @property
    def n_models(self) -> int:
        """Total number of models."""
        return int(np.prod(self.shape))

    @property
    def n_wheels(self) -> int:
        """Number of wheels of the vehicle."""
        return self.model.vehicle.n_wheels

    @property
    def chunk_shape(self) -> tuple:
        """Models per chunk along each of :attr:`dims`.

        Grid: whole trailing axes while their product fits ``chunk_size``, then
        a block of the next axis, then 1.
        """
        if not self.is_grid:
            return (min(self.chunk_size, self.n_samples),)
        out = [1] * len(self.shape)
        room = self.chunk_size
        for i in range(len(self.shape) - 1, -1, -1):
            take = min(self.shape[i], max(room, 1))
            out[i] = take
            room //= self.shape[i]
            if room < 1:
                break
        return tuple(out)

    @property
    def chunk_grid(self) -> tuple:
        """Number of chunks along each of :attr:`dims`."""
        return tuple(-(-s // c) for s, c in zip(self.shape, self.chunk_shape))

    @property
    def n_chunks(self) -> int:
        """Total number of chunks."""
        return int(np.prod(self.chunk_grid))

    def region(self, chunk: int) -> tuple:
        """The slices of chunk number ``chunk`` (C order over :attr:`chunk_grid`).

        Parameters
        ----------
        chunk : int
            0 <= chunk < :attr:`n_chunks`.

        Returns
        -------
        tuple of slice
            One per dimension of :attr:`dims`.
        """
        index = np.unravel_index(int(chunk), self.chunk_grid)
        return tuple(
            slice(int(i) * c, min((int(i) + 1) * c, s)) for i, c, s in zip(index, self.chunk_shape, self.shape)
        )

    def values(self, region) -> np.ndarray:
        """The parameter values of every model in a region, in C order.

        Parameters
        ----------
        region : tuple of slice
            From :meth:`region`.

        Returns
        -------
        ndarray, shape (n_models_in_region, n_parameters)
        """
        if not self.is_grid:
            return np.asarray(self.samples[region[0]], dtype=float)
        grids = np.meshgrid(*[a.values[s] for a, s in zip(self.axes, region)], indexing="ij")
        return np.stack([g.ravel() for g in grids], axis=1)

    def model_at(self, values) -> Model:
        """The model at one point of the study.

        Parameters
        ----------
        values : sequence of float
            One value per parameter of :attr:`parameters`, in their units.

        Returns
        -------
        Model

        Raises
        ------
        ValueError
            If the model refuses a value (naming the key and the value).
        """
        return apply_parameters(self.model, self.parameters, values)

    # -- identity -----------------------------------------------------------
    def canonical(self) -> dict:
        """Everything that determines the results, as JSON-ready data (the hash is taken of it)."""

        def floats(a):
            return None if a is None else [float(v) for v in np.asarray(a).ravel()]

        return {
            "format": 1,
            "model": _plain(asdict(self.model)),
            "quantities": list(self.quantities),
            "frequency_hz": floats(self.frequency_hz),
            "resonance_band_hz": floats(self.resonance_band_hz),
            "deflection_x_m": floats(self.deflection_x_m),
            "axes": [{"key": a.parameter.key, "path": a.parameter.path, "dim": a.dim, "values": floats(a.values)}
                     for a in self.axes],
            "sampling": [{"key": d.parameter.key, "path": d.parameter.path, "dim": d.dim, "kind": d.kind,
                          "args": floats(d.args)} for d in self.sampling],
            "n_samples": self.n_samples,
            "seed": self.seed,
            "method": self.method if self.sampling else None,
            "chunk_size": self.chunk_size,
        }

    @property
    def hash(self) -> str:
        """SHA-256 of :meth:`canonical` (hex): a changed study has another hash."""
        text = json.dumps(self.canonical(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()


def _plain(obj):
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, float):
        return repr(obj)  # exact; also keeps nan/inf JSON-safe
    return obj


# -- parsing -------------------------------------------------------------------------------------------
def load_study(path) -> Study:
    """Read and check a study file.

    Parameters
    ----------
    path : str or os.PathLike
        A TOML study file (keys in the module docstring). A relative ``model``
        path is taken relative to the study file's directory.

    Returns
    -------
    Study

    Raises
    ------
    ValueError
        If the file is missing or not valid TOML (naming the path), or any key
        or value is wrong (naming the field, the value and the path).
    """
    p, text = read_text_file(path, "study")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{p}: malformed TOML: {exc}") from None
    try:
        return parse_study(data, base_dir=p.parent)
    except ValueError as exc:
        raise ValueError(f"{exc} (in {p})") from None


def _resolve(ref: str, base_dir) -> Model:
    if base_dir is not None and not os.path.isabs(ref):
        candidate = Path(base_dir) / ref
        if candidate.exists():
            ref = str(candidate)
    try:
        model = resolve_model(ref)
    except ValueError as exc:
        raise ValueError(f"model: {exc}") from None
    check_continuous(model.track, "a sweep study (FRFs, resonances, deflections of a continuous track)")
    return model


def parse_study(data, base_dir=None) -> Study:
    """Check the parsed TOML of a study and build the :class:`Study`.

    Parameters
    ----------
    data : dict
        The study's TOML structure (module docstring). ``model`` may also be a
        :class:`~symbogie.model.vehicle.Model` (API use).
    base_dir : str or os.PathLike, optional
        Directory that relative model paths are relative to.

    Returns
    -------
    Study

    Raises
    ------
    ValueError
        Naming the field: an unknown key (nearest valid suggested), a missing
        key, an unknown parameter or quantity or distribution, an empty axis,
        a count <= 0, a grid value the model refuses, both or neither of
        ``[[vary]]`` and ``[sample]``.
    """
    _table("study", data, _TOP, ("model", "outputs"))
    ref = data["model"]
    if isinstance(ref, Model):
        model, ref = ref, "<Model>"
    elif isinstance(ref, str) and ref.strip():
        model = _resolve(ref, base_dir)
    else:
        raise InputTypeError(f"model: expected a preset name or a model file path, got {ref!r}")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ValueError(f"description: expected text, got {description!r}")

    quantities, freq, band, x = _parse_outputs(data["outputs"], model)
    needs_frf = freq is not None

    # varied parameters
    if ("vary" in data) == ("sample" in data):
        raise ValueError("study: give either grid axes [[vary]] or random sampling [sample], "
                         + ("not both" if "vary" in data else "got neither"))
    axes, sampling, n, seed, method, samples = (), (), 0, 0, "latin-hypercube", None
    if "vary" in data:
        axes = tuple(_parse_axes(data["vary"], model, needs_frf))
        dims = [a.dim for a in axes]
        n_models = int(np.prod([a.values.size for a in axes]))
    else:
        sampling, n, seed, method = _parse_sample(data["sample"], model)
        dims = [d.dim for d in sampling]
        n_models = n
    _check_dims(dims, "vary" if axes else "sample.parameter")
    keys = [p.parameter.path for p in (axes or sampling)]
    for i, k in enumerate(keys):
        if keys.index(k) != i:
            where = f"vary[{i}].parameter" if axes else f"sample.parameter[{i}].name"
            raise ValueError(f"{where}: {k!r} is varied twice")
    if "chunk_size" in data:
        chunk = _count("chunk_size", data["chunk_size"])
    else:
        chunk = max(1, min(CHUNK_SIZE_MAX, -(-n_models // 16)))
    if sampling:
        rng = np.random.default_rng(seed)
        if method == "latin-hypercube":
            samples = latin_hypercube(sampling, n, rng)
        else:
            samples = np.stack([d.draw(rng, n) for d in sampling], axis=1)
    return Study(
        model=model,
        model_ref=ref,
        quantities=quantities,
        frequency_hz=freq,
        resonance_band_hz=band,
        deflection_x_m=x,
        axes=axes,
        sampling=sampling,
        n_samples=n,
        seed=seed,
        method=method,
        chunk_size=chunk,
        samples=samples,
        description=description,
    )


def _parse_outputs(data, model: Model):
    """``(quantities, frequency_hz, (fmin, fmax), deflection_x_m)`` of the ``[outputs]`` table."""
    out = _table("outputs", data, _OUTPUTS, ("quantities",))
    quantities = out["quantities"]
    if not isinstance(quantities, list) or not quantities:
        raise ValueError(
            f"outputs.quantities: expected a non-empty list of {', '.join(QUANTITIES)}, got {quantities!r}"
        )
    for i, q in enumerate(quantities):
        if q not in QUANTITIES:
            raise _suggest(f"outputs.quantities[{i}]", q, QUANTITIES, "unknown quantity")
    if len(set(quantities)) != len(quantities):
        raise ValueError(f"outputs.quantities: a quantity is listed twice, got {quantities!r}")
    quantities = tuple(q for q in QUANTITIES if q in quantities)  # canonical order
    needs_frf = any(q in FRF_QUANTITIES for q in quantities)
    freq = None
    if "frequency_hz" in out:
        value = out["frequency_hz"]
        if isinstance(value, dict):
            freq = _range("outputs.frequency_hz", value)
        else:
            freq = _values("outputs.frequency_hz", value)
        for k, f in enumerate(freq):
            if f < 0:
                raise ValueError(f"outputs.frequency_hz: frequencies must be >= 0 [Hz], got {f!r} (entry {k})")
    elif needs_frf:
        raise ValueError("outputs.frequency_hz: missing key (required for " + ", ".join(
            q for q in quantities if q in FRF_QUANTITIES) + ")")
    if not needs_frf:
        freq = None
    band = out.get("resonance_band_hz", [5.0, 200.0])
    if not isinstance(band, list) or len(band) != 2:
        raise ValueError(f"outputs.resonance_band_hz: expected [fmin, fmax] [Hz], got {band!r}")
    fmin, fmax = (check_real(f"outputs.resonance_band_hz[{i}]", band[i]) for i in (0, 1))
    if fmin <= 0:
        raise ValueError(f"outputs.resonance_band_hz[0]: must be > 0 [Hz], got {fmin!r}")
    if fmax <= fmin:
        raise ValueError(f"outputs.resonance_band_hz[1]: must be > fmin ({fmin!r} Hz), got {fmax!r}")
    if "deflection_x_m" in out:
        value = out["deflection_x_m"]
        x = _range("outputs.deflection_x_m", value) if isinstance(value, dict) else _values("outputs.deflection_x_m",
                                                                                              value)
    else:
        rear = -model.vehicle.offsets[-1]
        x = np.linspace(rear - 8.0, 8.0, 161)

    return quantities, freq, (fmin, fmax), x


def _check_dims(dims, field):
    for i, d in enumerate(dims):
        if not d or d in _RESERVED:
            raise ValueError(f"{field}[{i}]: dimension name {d!r} is reserved or empty; give another name")
        if dims.index(d) != i:
            raise ValueError(f"{field}[{i}]: dimension name {d!r} is used twice; give another name")


def _parse_axes(vary, model: Model, needs_frf: bool):
    if not isinstance(vary, list) or not vary:
        raise InputTypeError(f"vary: expected an array of tables [[vary]], got {vary!r}")
    for i, entry in enumerate(vary):
        field = f"vary[{i}]"
        _table(field, entry, _VARY, ("parameter",))
        param = resolve_parameter(entry["parameter"], model, f"{field}.parameter")
        given = [k for k in ("values", "linspace", "logspace") if k in entry]
        if len(given) != 1:
            raise ValueError(f"{field}: give exactly one of values, linspace, logspace, got {given or 'none'}")
        how = given[0]
        if how == "values":
            values = _values(f"{field}.values", entry["values"])
        else:
            values = _range(f"{field}.{how}", entry[how], log=how == "logspace")
        for j, v in enumerate(values):
            where = f"{field}.values[{j}]" if how == "values" else f"{field}.{how} (value {j})"
            try:
                m = apply_parameters(model, [param], [v])
            except ValueError as exc:
                raise ValueError(f"{where}: {exc}") from None
            if needs_frf and m.speed <= 0:
                raise ValueError(f"{where}: an FRF needs vehicle.speed > 0 [m/s], got {m.speed!r}")
        name = entry.get("name", _dim_name(param.key))
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z_]\w*", name):
            raise ValueError(f"{field}.name: expected an identifier such as 'ballast_stiffness', got {name!r}")
        yield Axis(param, values, name)


def _parse_sample(sample, model: Model):
    _table("sample", sample, _SAMPLE, ("n", "parameter"))
    n = _count("sample.n", sample["n"])
    seed = sample.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"sample.seed: expected a whole number >= 0, got {seed!r}")
    method = sample.get("method", "latin-hypercube")
    if method not in METHODS:
        raise _suggest("sample.method", method, METHODS, "unknown method")
    params = sample["parameter"]
    if not isinstance(params, list) or not params:
        raise InputTypeError(f"sample.parameter: expected an array of tables [[sample.parameter]], got {params!r}")
    out = []
    for i, entry in enumerate(params):
        field = f"sample.parameter[{i}]"
        if not isinstance(entry, dict):
            raise InputTypeError(f"{field}: expected a table, got {entry!r}")
        kind = entry.get("distribution")
        if kind is None:
            raise ValueError(f"{field}.distribution: missing key (one of {', '.join(DISTRIBUTIONS)})")
        if kind not in DISTRIBUTIONS:
            raise _suggest(f"{field}.distribution", kind, DISTRIBUTIONS, "unknown distribution")
        keys = DISTRIBUTIONS[kind]
        _table(field, entry, ("name", "distribution", "dim") + keys, ("name", "distribution") + keys)
        param = resolve_parameter(entry["name"], model, f"{field}.name")
        a, b = (check_real(f"{field}.{k}", entry[k]) for k in keys)
        if kind == "uniform" and not b > a:
            raise ValueError(f"{field}.high: must be > low ({a!r}), got {b!r}")
        if kind != "uniform" and b <= 0:
            raise ValueError(f"{field}.{keys[1]}: must be > 0, got {b!r}")
        if kind == "lognormal" and not math.isfinite(math.exp(min(a + 40 * b, 700.0))):  # pragma: no cover
            raise ValueError(f"{field}.mu: too large, got {a!r}")
        dim = entry.get("dim", _dim_name(param.key))
        if not isinstance(dim, str) or not re.fullmatch(r"[A-Za-z_]\w*", dim):
            raise ValueError(f"{field}.dim: expected an identifier such as 'ballast_stiffness', got {dim!r}")
        out.append(Distribution(param, kind, (a, b), dim))
    return tuple(out), n, seed, method
