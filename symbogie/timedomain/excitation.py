"""Excitations of the time-domain simulation: rail roughness, measured and random profiles, defects.

Every excitation gives the irregularity ``r`` [m] that wheel ``i`` meets at the
fixed-frame position ``x'`` of its contact point, positive downward (a dip, as
in model notes sec. 1: the contact compression is ``delta = z - w(x') - r``).
Rail irregularities depend on ``x'`` only; a wheel flat depends on the wheel
and on how far it has rolled. Excitations add: ``a + b`` is an excitation.

- :class:`Harmonic`: ``r = a cos(2 pi x' / lambda + phase)`` (model notes sec. 3,
  the real part of ``r0 exp(i k_r x')``).
- :class:`Profile`: a measured profile (distance [m], height [m]), linearly
  interpolated; :meth:`Profile.from_file` reads two columns.
- :class:`RandomProfile`: a random profile from a one-sided PSD ``S(n)``
  [m^2/(cycle/m)] of the wavenumber ``n`` [cycle/m], as the sum of cosines
  ``r = sum_k sqrt(2 S(n_k) dn) cos(2 pi n_k x' + theta_k)`` with independent
  uniform phases, whose variance is ``int S(n) dn``.
- :class:`RailDip`: a dip of given depth and length, ``shape='cosine'``
  ``r = d/2 (1 - cos(2 pi s / l))``, or ``shape='joint'`` (a dipped joint,
  two straight ramps meeting at the depth ``d`` at mid-length), ``s = x' - x'_0``.
- :class:`WheelFlat`: a rounded flat of given length ``l`` and depth ``d`` on
  wheel ``i``, ``r = d/2 (1 - cos(2 pi s / l))`` while ``s``, the rolled
  distance modulo the circumference ``2 pi R``, is in ``[0, l]`` (the
  rounded-flat shape of Newton & Clark 1979).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["Excitation", "Harmonic", "Profile", "RandomProfile", "RailDip", "WheelFlat", "Smooth"]


def _finite(name: str, value, positive: bool = False, nonnegative: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise ValueError(f"{name}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    if positive and v <= 0:
        raise ValueError(f"{name}: must be > 0, got {value!r}")
    if nonnegative and v < 0:
        raise ValueError(f"{name}: must be >= 0, got {value!r}")
    return v


class Excitation:
    """Base of the excitations: ``irregularity(wheel, x)`` [m]; ``a + b`` sums two."""

    def irregularity(self, wheel: int, x) -> np.ndarray:
        """The irregularity [m] (positive downward) met by ``wheel`` at fixed positions ``x``.

        Parameters
        ----------
        wheel : int
            Wheel index (0 = leading).
        x : array_like
            Fixed-frame contact positions [m]; for a wheel that rolls without
            slip this is also its rolled distance (plus a constant).

        Returns
        -------
        ndarray
            ``r`` [m], the shape of ``x``.
        """
        raise NotImplementedError

    def __add__(self, other):
        if not isinstance(other, Excitation):
            return NotImplemented
        return _Sum((self, other))

    def describe(self) -> dict:
        """A JSON-able description (kind and parameters).

        Returns
        -------
        dict
            ``{'kind': ..., <parameters>}``.
        """
        return {"kind": type(self).__name__.lower()}


class _Sum(Excitation):
    def __init__(self, parts):
        self.parts = tuple(p for part in parts for p in (part.parts if isinstance(part, _Sum) else (part,)))

    def irregularity(self, wheel, x):
        x = np.asarray(x, dtype=float)
        return sum((p.irregularity(wheel, x) for p in self.parts), np.zeros_like(x))

    def describe(self):
        return {"kind": "sum", "parts": [p.describe() for p in self.parts]}


class Smooth(Excitation):
    """A perfectly smooth rail and wheels, ``r = 0`` (the moving constant load)."""

    def irregularity(self, wheel, x):
        """``r = 0`` [m].

        Parameters
        ----------
        wheel : int
            Wheel index.
        x : array_like
            Positions [m].

        Returns
        -------
        ndarray
            Zeros, the shape of ``x``.
        """
        return np.zeros_like(np.asarray(x, dtype=float))


class Harmonic(Excitation):
    """Harmonic rail roughness ``r = amplitude cos(2 pi x' / wavelength + phase)`` (model notes sec. 3).

    Parameters
    ----------
    wavelength : float
        ``lambda`` [m], > 0. A wheel at speed ``V`` meets it at ``f = V / lambda`` [Hz].
    amplitude : float
        ``r0`` [m], >= 0.
    phase : float, optional
        [rad] at ``x' = 0``.
    """

    def __init__(self, wavelength: float, amplitude: float, phase: float = 0.0):
        self.wavelength = _finite("wavelength", wavelength, positive=True)
        self.amplitude = _finite("amplitude", amplitude, nonnegative=True)
        self.phase = _finite("phase", phase)

    def irregularity(self, wheel, x):
        """``r0 cos(2 pi x / lambda + phase)`` [m].

        Parameters
        ----------
        wheel : int
            Wheel index (unused: a rail roughness).
        x : array_like
            Positions [m].

        Returns
        -------
        ndarray
            ``r`` [m].
        """
        x = np.asarray(x, dtype=float)
        return self.amplitude * np.cos(2.0 * np.pi * x / self.wavelength + self.phase)

    def describe(self):
        return {"kind": "harmonic", "wavelength_m": self.wavelength, "amplitude_m": self.amplitude,
                "phase_rad": self.phase}


class Profile(Excitation):
    """A measured rail profile (distance [m], height [m]), linearly interpolated.

    Outside the measured range the end heights are held. Heights are positive
    downward (a dip), as every irregularity here.

    Parameters
    ----------
    distance : array_like
        Positions ``x'`` [m], strictly increasing, at least 2.
    height : array_like
        ``r`` [m] at those positions, finite.
    """

    def __init__(self, distance, height):
        d = np.asarray(distance, dtype=float).ravel()
        z = np.asarray(height, dtype=float).ravel()
        if d.size < 2 or d.size != z.size:
            raise ValueError(f"profile: expected two columns of equal length >= 2, got {d.size} and {z.size} values")
        if not (np.all(np.isfinite(d)) and np.all(np.isfinite(z))):
            raise ValueError("profile: distances and heights must be finite")
        if np.any(np.diff(d) <= 0):
            i = int(np.flatnonzero(np.diff(d) <= 0)[0])
            raise ValueError(f"profile: distance must increase strictly, got {d[i]!r} then {d[i + 1]!r} m")
        self.distance = d
        self.height = z

    @classmethod
    def from_file(cls, path) -> Profile:
        """Read a profile from a text file of two columns: distance [m], height [m].

        Comma, semicolon or whitespace separated; lines starting with ``#`` and one
        non-numeric header line (the first) are skipped.

        Parameters
        ----------
        path : str or os.PathLike
            The file.

        Returns
        -------
        Profile
            The profile.

        Raises
        ------
        ValueError
            If the file is missing or unreadable, or a line does not hold two numbers.
        """
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as exc:
            raise ValueError(f"profile: cannot read {str(p)!r} ({exc.strerror or exc})") from None
        rows = []
        first = True
        for k, line in enumerate(text.splitlines(), start=1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            parts = line.replace(",", " ").replace(";", " ").split()
            try:
                vals = [float(v) for v in parts]
            except ValueError:
                if first:
                    first = False
                    continue  # one header line
                raise ValueError(f"profile: {str(p)!r} line {k}: expected two numbers, got {line!r}") from None
            first = False
            if len(vals) != 2:
                raise ValueError(f"profile: {str(p)!r} line {k}: expected two numbers, got {line!r}")
            rows.append(vals)
        if len(rows) < 2:
            raise ValueError(f"profile: {str(p)!r} holds fewer than 2 points")
        a = np.asarray(rows)
        return cls(a[:, 0], a[:, 1])

    def irregularity(self, wheel, x):
        """The interpolated height [m] at ``x``.

        Parameters
        ----------
        wheel : int
            Wheel index (unused).
        x : array_like
            Positions [m].

        Returns
        -------
        ndarray
            ``r`` [m].
        """
        return np.interp(np.asarray(x, dtype=float), self.distance, self.height)

    def describe(self):
        return {"kind": "profile", "n_points": int(self.distance.size),
                "range_m": [float(self.distance[0]), float(self.distance[-1])]}


class RandomProfile(Excitation):
    """A random rail profile with a given one-sided PSD, as a sum of cosines with random phases.

    ``r(x') = sum_k sqrt(2 S(n_k) dn) cos(2 pi n_k x' + theta_k)``, ``n_k`` the
    midpoints of ``n_components`` equal bands of width ``dn`` between
    ``wavenumber_min`` and ``wavenumber_max``, ``theta_k`` uniform on [0, 2 pi):
    its mean-square value is ``sum_k S(n_k) dn ~ int S(n) dn``.

    Parameters
    ----------
    psd : callable
        ``S(n)`` [m^2/(cycle/m)] of the wavenumber ``n`` [cycle/m] (array in, array out), >= 0.
    wavenumber_min, wavenumber_max : float
        Band [cycle/m], 0 < min < max (wavelengths ``1/n``).
    n_components : int, optional
        Number of cosines, 1 to 100000 (default 400).
    seed : int, optional
        Seed of the phases (reproducible profiles).
    """

    def __init__(self, psd, wavenumber_min: float, wavenumber_max: float, n_components: int = 400, seed=None):
        if not callable(psd):
            raise ValueError(f"psd: expected a function S(n) [m^2/(cycle/m)], got {psd!r}")
        lo = _finite("wavenumber_min", wavenumber_min, positive=True)
        hi = _finite("wavenumber_max", wavenumber_max, positive=True)
        if hi <= lo:
            raise ValueError(f"wavenumber_max: must be > wavenumber_min ({lo!r} cycle/m), got {hi!r}")
        if isinstance(n_components, bool) or not isinstance(n_components, int) or not 1 <= n_components <= 100_000:
            raise ValueError(f"n_components: expected a whole number from 1 to 100000, got {n_components!r}")
        dn = (hi - lo) / n_components
        n = lo + dn * (np.arange(n_components) + 0.5)
        with np.errstate(all="ignore"):
            S = np.asarray(psd(n), dtype=float) * np.ones_like(n)
            amplitude = np.sqrt(2.0 * S * dn)
        if not np.all(np.isfinite(S)) or np.any(S < 0) or not np.all(np.isfinite(amplitude)):
            raise ValueError("psd: S(n) must be finite and >= 0 over the band")
        rng = np.random.default_rng(seed)
        self.wavenumber = n
        self.amplitude = amplitude
        self.phase = rng.uniform(0.0, 2.0 * np.pi, n.size)
        self.band = (lo, hi)
        self.seed = seed

    @property
    def variance(self) -> float:
        """The profile's mean-square value ``sum_k a_k^2 / 2 = sum_k S(n_k) dn`` [m^2]."""
        return float(0.5 * np.sum(self.amplitude**2))

    def irregularity(self, wheel, x):
        """The random profile [m] at ``x``.

        Parameters
        ----------
        wheel : int
            Wheel index (unused).
        x : array_like
            Positions [m].

        Returns
        -------
        ndarray
            ``r`` [m].
        """
        x = np.asarray(x, dtype=float)
        out = np.zeros(x.size)
        flat = x.ravel()
        for start in range(0, self.wavenumber.size, 64):  # bounded memory
            k = slice(start, start + 64)
            out += np.cos(2 * np.pi * np.outer(flat, self.wavenumber[k]) + self.phase[k]) @ self.amplitude[k]
        return out.reshape(x.shape)

    def describe(self):
        return {"kind": "psd", "wavenumber_band_cycle_per_m": list(self.band),
                "n_components": int(self.wavenumber.size), "seed": self.seed, "rms_m": math.sqrt(self.variance)}


class RailDip(Excitation):
    """A local rail dip (``shape='cosine'``) or dipped joint (``shape='joint'``) of given depth and length.

    ``s = x' - position`` in ``[0, length]``: cosine ``r = d/2 (1 - cos(2 pi s / l))``;
    joint ``r = d (1 - |2 s / l - 1|)`` (straight ramps, a kink of total angle
    ``4 d / l`` at the bottom). Zero elsewhere.

    Parameters
    ----------
    depth : float
        ``d`` [m], >= 0.
    length : float
        ``l`` [m], > 0.
    position : float, optional
        Start of the dip ``x'_0`` [m] (default 5).
    shape : str, optional
        ``'cosine'`` (default) or ``'joint'``.
    """

    def __init__(self, depth: float, length: float, position: float = 5.0, shape: str = "cosine"):
        self.depth = _finite("depth", depth, nonnegative=True)
        self.length = _finite("length", length, positive=True)
        self.position = _finite("position", position)
        if shape not in ("cosine", "joint"):
            raise ValueError(f"shape: expected 'cosine' or 'joint', got {shape!r}")
        self.shape = shape

    def irregularity(self, wheel, x):
        """The dip's depth profile [m] at ``x``.

        Parameters
        ----------
        wheel : int
            Wheel index (unused).
        x : array_like
            Positions [m].

        Returns
        -------
        ndarray
            ``r`` [m], >= 0.
        """
        s = (np.asarray(x, dtype=float) - self.position) / self.length
        inside = (s >= 0) & (s <= 1)
        if self.shape == "cosine":
            r = 0.5 * self.depth * (1 - np.cos(2 * np.pi * s))
        else:
            r = self.depth * (1 - np.abs(2 * s - 1))
        return np.where(inside, r, 0.0)

    def describe(self):
        return {"kind": "dip", "depth_m": self.depth, "length_m": self.length, "position_m": self.position,
                "shape": self.shape}


class WheelFlat(Excitation):
    """A rounded wheel flat of given length and depth on one wheel (Newton & Clark 1979 shape).

    ``s`` = (rolled distance - ``position``) modulo ``2 pi R``;
    ``r = d/2 (1 - cos(2 pi s / l))`` for ``0 <= s <= l``, else 0. A fresh
    (sharp) flat of length ``l`` has depth ``l^2 / (16 R)``; worn (rounded)
    flats are shallower.

    Parameters
    ----------
    depth : float
        ``d`` [m], >= 0.
    length : float
        ``l`` [m], > 0, shorter than the circumference.
    wheel : int, optional
        Index of the wheel that carries the flat (default 0, the leading wheel).
    wheel_radius : float, optional
        ``R`` [m], > 0 (default 0.46).
    position : float, optional
        Fixed-frame position [m] where the flat first touches the rail (default 5).
    """

    def __init__(self, depth: float, length: float, wheel: int = 0, wheel_radius: float = 0.46,
                 position: float = 5.0):
        self.depth = _finite("depth", depth, nonnegative=True)
        self.length = _finite("length", length, positive=True)
        self.wheel_radius = _finite("wheel_radius", wheel_radius, positive=True)
        if self.length >= 2 * math.pi * self.wheel_radius:
            raise ValueError(f"length: the flat must be shorter than the wheel circumference "
                             f"{2 * math.pi * self.wheel_radius!r} m, got {length!r}")
        if isinstance(wheel, bool) or not isinstance(wheel, int) or wheel < 0:
            raise ValueError(f"wheel: expected a wheel index >= 0, got {wheel!r}")
        self.wheel = wheel
        self.position = _finite("position", position)

    def irregularity(self, wheel, x):
        """The flat's effective irregularity [m] for ``wheel`` at contact positions ``x``.

        Parameters
        ----------
        wheel : int
            Wheel index; zero unless it is the wheel with the flat.
        x : array_like
            Contact positions [m] (the wheel rolls without slip).

        Returns
        -------
        ndarray
            ``r`` [m], >= 0.
        """
        x = np.asarray(x, dtype=float)
        if wheel != self.wheel:
            return np.zeros_like(x)
        s = np.mod(x - self.position, 2 * math.pi * self.wheel_radius) / self.length
        return np.where(s <= 1.0, 0.5 * self.depth * (1 - np.cos(2 * np.pi * s)), 0.0)

    def describe(self):
        return {"kind": "flat", "depth_m": self.depth, "length_m": self.length, "wheel": self.wheel,
                "wheel_radius_m": self.wheel_radius, "position_m": self.position}
