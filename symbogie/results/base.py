"""The result family's base: the one JSON encoding, and ``to_dict()`` built from declared fields and units.

:func:`jsonable` is the one JSON encoding of symbogie's results (docs: conventions): arrays
become nested lists, every complex number the pair ``[re, im]`` (a complex array of shape ``S``
becomes nested lists of shape ``S + (2,)``). :class:`Result` is the mixin of every result: it
builds ``to_dict()`` from the fields and the units each result type declares, so that every key
carries its unit (in its name, ``x_m``, or in the ``units`` table). :class:`ArrayResult` is the
one array-like protocol: an array result *is* a NumPy array of its values that carries its grid
and metadata. NumPy only.
"""

from __future__ import annotations

import copy
from typing import ClassVar

import numpy as np

__all__ = ["jsonable", "Result", "ArrayResult"]


# ------------------------------------------------------------------ the one JSON encoding
def jsonable(obj):
    """A JSON-ready copy of ``obj``: the one JSON encoding of symbogie's results.

    Arrays become (nested) lists, NumPy scalars Python numbers, and every complex number the pair
    ``[re, im]``, so a complex array of shape ``S`` becomes nested lists of shape ``S + (2,)``.

    Parameters
    ----------
    obj : object
        Nested dicts, lists, tuples, NumPy arrays and scalars.

    Returns
    -------
    object
        The same structure made of JSON types.
    """
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        a = np.asarray(obj)
        if np.iscomplexobj(a):
            return np.stack([a.real, a.imag], axis=-1).tolist()
        return a.tolist()
    if isinstance(obj, complex | np.complexfloating):
        return [float(obj.real), float(obj.imag)]
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


# ------------------------------------------------------------------ the base of every result
class Result:
    """Mixin of every result: ``to_dict()`` built from the declared fields and units.

    A result class declares, as class attributes:

    * :attr:`FIELDS` -- the attributes ``to_dict()`` writes, in order; the entry ``"units"``
      marks where the units table goes (every result writes one);
    * :attr:`UNITS` -- the units table, ``{key: unit}`` (``"-"`` for a ratio);
    * :attr:`KEYS` -- JSON keys that differ from the attribute, with the unit in the name
      (``{"speed": "speed_m_per_s"}``);
    * :attr:`OPTIONAL` -- attributes left out when they are None;
    * :attr:`NESTED` -- attributes that are results themselves, written as their own
      ``to_dict()`` (with their own units).

    Every other value goes through :func:`jsonable` (an array result among them as its bare
    array).
    """

    FIELDS: ClassVar[tuple] = ()
    UNITS: ClassVar[dict] = {}
    KEYS: ClassVar[dict] = {}
    OPTIONAL: ClassVar[tuple] = ()
    NESTED: ClassVar[tuple] = ()

    def __init_subclass__(cls, **kwargs) -> None:
        super().__init_subclass__(**kwargs)
        if cls.FIELDS and "units" not in cls.FIELDS:
            raise TypeError(f"{cls.__name__}.FIELDS: every result writes its units table; add 'units'")

    @property
    def units(self) -> dict:
        """The units table of ``to_dict()``: ``{key: unit}``."""
        return dict(self.UNITS)

    def field_value(self, name: str):
        """The value ``to_dict()`` writes for the attribute ``name`` (before encoding).

        Parameters
        ----------
        name : str
            An entry of :attr:`FIELDS`.

        Returns
        -------
        object
            ``getattr(self, name)``.
        """
        return getattr(self, name)

    def to_dict(self) -> dict:
        """JSON-ready: the declared fields (unit in the key or in ``units``), complex as ``[re, im]``.

        The same document the command line writes with ``--json``.

        Returns
        -------
        dict
            JSON types only, in the order of :attr:`FIELDS`.
        """
        out = {}
        for name in self.FIELDS:
            if name == "units":
                out["units"] = self.units
                continue
            value = self.field_value(name)
            if value is None and name in self.OPTIONAL:
                continue
            out[self.KEYS.get(name, name)] = value.to_dict() if name in self.NESTED else jsonable(value)
        return out


class ArrayResult(Result, np.ndarray):
    """An array that knows what it is: its values, plus named metadata with units.

    Subclasses set :attr:`VALUES` (the name of the values: their key in ``to_dict()`` and the
    first argument of the constructor), :attr:`META` (the metadata names, the further
    arguments, positional or by keyword), :attr:`DEFAULTS` (of metadata not given; else None),
    and the :class:`Result` declarations (``FIELDS`` defaults to the metadata, ``units``, the
    values). Slicing keeps the metadata (it describes the full result); arithmetic returns the
    same class, ``numpy.asarray`` the bare array; pickling keeps the metadata.

    Parameters
    ----------
    values : array_like
        The values (also by the keyword :attr:`VALUES`).
    *meta, **meta
        The metadata named in :attr:`META`, in that order or by name.
    """

    VALUES: ClassVar[str] = "values"
    META: ClassVar[tuple] = ()
    DEFAULTS: ClassVar[dict] = {}

    def __init_subclass__(cls, **kwargs) -> None:
        if "FIELDS" not in cls.__dict__:
            cls.FIELDS = (*cls.META, "units", cls.VALUES)
        super().__init_subclass__(**kwargs)

    def __new__(cls, *args, **kwargs):
        names = (cls.VALUES, *cls.META)
        if len(args) > len(names):
            raise TypeError(f"{cls.__name__}: takes at most {len(names)} arguments ({', '.join(names)})")
        given = dict(zip(names, args))
        for name, value in kwargs.items():
            if name not in names:
                raise TypeError(f"{cls.__name__}: unexpected argument {name!r} (expected {', '.join(names)})")
            if name in given:
                raise TypeError(f"{cls.__name__}: argument {name!r} given twice")
            given[name] = value
        if cls.VALUES not in given:
            raise TypeError(f"{cls.__name__}: missing the values {cls.VALUES!r}")
        obj = np.asarray(given[cls.VALUES]).view(cls)
        for name in cls.META:
            setattr(obj, name, given[name] if name in given else copy.copy(cls.DEFAULTS.get(name)))
        return obj

    def __array_finalize__(self, obj) -> None:
        for name in self.META:
            setattr(self, name, getattr(obj, name, None))

    def __array_wrap__(self, obj, context=None, return_scalar=False):
        """A 0-d result of a ufunc or reduction (``res.max()``) is a NumPy scalar, not a result."""
        if np.ndim(obj) == 0:
            return np.asarray(obj)[()]
        return super().__array_wrap__(obj, context, return_scalar)

    def __reduce__(self):  # pickling (worker processes) keeps the metadata
        base = super().__reduce__()
        return base[0], base[1], (base[2], {n: getattr(self, n) for n in self.META})

    def __setstate__(self, state) -> None:
        nd_state, meta = state
        super().__setstate__(nd_state)
        for name, value in meta.items():
            setattr(self, name, value)

    @property
    def values(self) -> np.ndarray:
        """The bare array (``numpy.asarray(self)``)."""
        return np.asarray(self)

    def field_value(self, name: str):
        """The bare values for :attr:`VALUES`, else the attribute ``name``.

        Parameters
        ----------
        name : str
            An entry of :attr:`FIELDS`.

        Returns
        -------
        object
            ``numpy.asarray(self)`` or ``getattr(self, name)``.
        """
        return np.asarray(self) if name == self.VALUES else getattr(self, name)
