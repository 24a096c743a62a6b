"""Small input checks shared by the public API. Every message names the field and its value."""

from __future__ import annotations

import math
import numbers

__all__ = ["check_real", "check_positive", "check_nonnegative"]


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
    ValueError
        If ``value`` is not a real number or not finite.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name}: expected a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    return value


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
