"""The package's settings in one place: :class:`options` sets them (also in a ``with`` block), :func:`get_option` reads.

Pure Python, imported by every floor of the package (floor 0): the numeric code reads a
setting from here each time it needs it, so a change takes effect at once and a ``with``
block restores the old values on leaving, as xarray's ``set_options`` does::

    import symbogie

    with symbogie.options(fast_path=False, threads=1):
        r = symbogie.resonances(model)  # the robust root path, one thread

    symbogie.options(blas_single_thread=False)  # from now on, for the whole process

The settings (defaults in brackets; see docs/options.md):

``fast_path`` [True]
    The roots of the characteristic polynomial on a real frequency grid come from the
    certified continuation along frequency (:mod:`symbogie.numeric.roots`); False takes the
    robust path (companion eigenvalues and Newton at every frequency) everywhere, for
    benchmarks and diagnosis. The results agree to the roots' accuracy, not to the bit.
``auto_precision`` [True]
    :func:`symbogie.numeric.green.track_roots` recomputes in mpmath the frequencies whose
    residue sum double precision cannot carry (near a critical speed,
    :func:`symbogie.numeric.precision.refine_roots`); False keeps double precision only, e.g.
    to show what it loses.
``threads`` [None]
    Threads a large batch of matrices is split over (:mod:`symbogie.numeric.parallel`):
    None is one per CPU, at most two; an integer >= 1 fixes it. The results are the same to
    the last bit with any value.
``blas_single_thread`` [True]
    The resonance searches limit the BLAS (OpenBLAS, MKL) to one thread while they run (with
    ``threadpoolctl``) and give its threads back afterwards; False leaves the BLAS alone.

The settings are one set for the process (not per thread): change them from the main
thread, not while a computation runs on another.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

__all__ = ["options", "get_option", "OPTION_NAMES"]


def _boolean(value) -> bool:
    return isinstance(value, bool)


def _thread_count(value) -> bool:
    return value is None or (isinstance(value, int) and not isinstance(value, bool) and value >= 1)


#: Every option: name -> (default, test of a valid value, what a valid value is).
_SPEC: dict[str, tuple[object, Callable[[object], bool], str]] = {
    "fast_path": (True, _boolean, "True or False"),
    "auto_precision": (True, _boolean, "True or False"),
    "threads": (None, _thread_count, "None or an integer >= 1"),
    "blas_single_thread": (True, _boolean, "True or False"),
}
#: The names of the options, in the order of the documentation.
OPTION_NAMES = tuple(_SPEC)

_VALUES = {name: spec[0] for name, spec in _SPEC.items()}
_LOCK = threading.Lock()


def _checked(settings: dict) -> dict:
    for name, value in settings.items():
        if name not in _SPEC:
            raise ValueError(f"options: {name!r} is not an option (the options are {', '.join(OPTION_NAMES)})")
        _, valid, what = _SPEC[name]
        if not valid(value):
            raise ValueError(f"options.{name}: expected {what}, got {value!r}")
    return settings


class options:  # lower case: the user calls it like a function, ``symbogie.options(...)``
    """Set package options; as a context manager, restore the previous values on leaving the block.

    Every value is checked before any is set, so a bad call changes nothing.

    Parameters
    ----------
    **settings
        ``name=value`` pairs: ``fast_path`` (bool), ``auto_precision`` (bool),
        ``threads`` (None or int >= 1), ``blas_single_thread`` (bool); see the module
        docstring and docs/options.md.

    Raises
    ------
    ValueError
        For an unknown option or a value it does not accept, naming the option and the value.

    Examples
    --------
    >>> import symbogie
    >>> with symbogie.options(threads=1):
    ...     symbogie.get_option("threads")
    1
    >>> symbogie.get_option("threads") is None
    True
    """

    def __init__(self, **settings) -> None:
        new = _checked(settings)
        with _LOCK:
            self._old = {name: _VALUES[name] for name in new}
            _VALUES.update(new)

    def __enter__(self) -> options:
        return self

    def __exit__(self, *exc) -> bool:
        with _LOCK:
            _VALUES.update(self._old)
        return False


def get_option(name: str):
    """The current value of the option ``name``.

    Parameters
    ----------
    name : str
        One of :data:`OPTION_NAMES`.

    Returns
    -------
    object
        Its value (see :class:`options`).

    Raises
    ------
    ValueError
        If ``name`` is not an option.
    """
    try:
        return _VALUES[name]
    except (KeyError, TypeError):
        raise ValueError(f"get_option: {name!r} is not an option (the options are {', '.join(OPTION_NAMES)})") from None
