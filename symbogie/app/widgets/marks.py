"""Sending data to bqplot marks cheaply: what the live apps (notebooks 03 and 05) share.

A slider move of a live app sends new arrays to the browser, which redraws the marks that
changed. What each message costs the browser is what these helpers keep small:

* :func:`send_xy` -- the arrays as float32 (half the bytes of float64, binary, 7 digits:
  far below a pixel), one message per mark, and an array that has not changed is not sent
  again (a mark redraws on any change of its data);
* :func:`log_limits` and :func:`linear_limits` -- axis limits that stay put while the data
  still fit them well, so that a move redraws the curves, not the axis and every mark on its
  scale; :func:`round_ticks` -- tick positions at round numbers.

ipywidgets and bqplot are not imported here: the helpers take the marks they are given.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["send_xy", "log_limits", "linear_limits", "round_ticks", "set_limits"]


def _same(old, new: np.ndarray) -> bool:
    return old is not None and np.shape(old) == new.shape and np.array_equal(old, new)


def send_xy(mark, x=None, y=None, **attributes) -> None:
    """Set ``x`` and ``y`` of a bqplot ``mark`` as float32, and other ``attributes``, in one message.

    What equals what the mark holds is left out (not sent again); nothing is sent when
    nothing changed.

    Parameters
    ----------
    mark : bqplot.Mark
    x, y : array_like of float, optional
        The mark's data [its scales' units], sent as float32.
    **attributes
        Other attributes (colours, visibility, ...), set as given.
    """
    changes = {}
    for name, value in (("x", x), ("y", y)):
        if value is not None:
            value = np.asarray(value, dtype=np.float32)
            if not _same(getattr(mark, name), value):
                changes[name] = value
    for name, value in attributes.items():
        if getattr(mark, name) != value:
            changes[name] = value
    if not changes:
        return
    with mark.hold_sync():
        for name, value in changes.items():
            setattr(mark, name, value)


def set_limits(scale, limits) -> None:
    """Set ``scale.min, scale.max = limits`` in one message, if they changed.

    Parameters
    ----------
    scale : bqplot.Scale
    limits : (float, float)
        ``(min, max)`` [the scale's unit].
    """
    lo, hi = float(limits[0]), float(limits[1])
    if (scale.min, scale.max) != (lo, hi):
        with scale.hold_sync():
            scale.min, scale.max = lo, hi


def log_limits(values, current=None) -> tuple:
    """Whole-decade limits of a log axis for positive ``values``; ``current`` kept while it still fits.

    Keeping the limits while a slider moves means the browser redraws only the curves, not
    the axis and every mark on it. The limits change when the data leave them or when they
    are more than one decade too wide on either side.

    Parameters
    ----------
    values : array_like of float
        The data [any unit]; non-positive and non-finite values are ignored.
    current : (float, float), optional
        The limits now.

    Returns
    -------
    (float, float)
        Powers of ten (``current`` if it still fits; ``(1, 10)`` without positive data).
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    if v.size == 0:
        return current if current is not None else (1.0, 10.0)
    lo, hi = float(v.min()), float(v.max())
    if current is not None:
        clo, chi = current
        if clo <= lo and hi <= chi and lo < 10.0 * clo and chi < 10.0 * hi:
            return current
    return 10.0 ** math.floor(math.log10(lo)), 10.0 ** math.ceil(math.log10(hi))


def _nice_step(span: float) -> float:
    """A step of 1, 2 or 5 times a power of ten giving 4-10 intervals over ``span``."""
    raw = span / 5.0
    power = 10.0 ** math.floor(math.log10(raw))
    return next(m * power for m in (1.0, 2.0, 5.0, 10.0) if m * power >= raw)


def linear_limits(values, current=None, include_zero: bool = False) -> tuple:
    """Limits of a linear axis at round numbers around ``values``; ``current`` kept while it still fits.

    The limits change when the data leave them or fill less than half of them.

    Parameters
    ----------
    values : array_like of float
        The data [any unit]; non-finite values are ignored.
    current : (float, float), optional
        The limits now.
    include_zero : bool
        Keep 0 inside the limits.

    Returns
    -------
    (float, float)
        ``lo < hi``, multiples of a step of 1, 2 or 5 times a power of ten.
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return current if current is not None else (0.0, 1.0)
    lo, hi = float(v.min()), float(v.max())
    if include_zero:
        lo, hi = min(lo, 0.0), max(hi, 0.0)
    if current is not None:
        clo, chi = current
        if clo <= lo and hi <= chi and (hi - lo) >= 0.5 * (chi - clo):
            return current
    if hi - lo <= 1e-300 * max(1.0, abs(hi)):
        lo, hi = lo - max(1.0, abs(lo)) * 0.5, hi + max(1.0, abs(hi)) * 0.5
    step = _nice_step(hi - lo)
    return math.floor(lo / step) * step, math.ceil(hi / step) * step


def round_ticks(lo: float, hi: float) -> np.ndarray:
    """Tick positions at round numbers (1, 2 or 5 times a power of ten) inside ``[lo, hi]``, at most 10.

    Parameters
    ----------
    lo, hi : float
        The axis limits [any unit], ``lo < hi``.

    Returns
    -------
    ndarray of float
    """
    for step in (10.0**k * m for k in range(-3, 6) for m in (1.0, 2.0, 5.0)):
        ticks = np.arange(math.ceil(lo / step) * step, hi + 1e-9 * step, step)
        if ticks.size <= 10:
            return ticks
    return np.array([lo, hi])
