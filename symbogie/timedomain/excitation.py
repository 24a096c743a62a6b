"""Excitations of the time-domain simulation: rail roughness, measured and random profiles, defects.

Every excitation gives the irregularity ``r`` [m] that wheel ``i`` meets at the
fixed-frame position ``x'`` of its contact point, positive downward (a dip, as
in docs/conventions.md, :ref:`conventions-signs`: the contact compression is ``delta = z - w(x') - r``).
Rail irregularities depend on ``x'`` only; a wheel flat depends on the wheel
and on how far it has rolled. Excitations add: ``a + b`` is an excitation.

- :class:`Harmonic`: ``r = a cos(2 pi x' / lambda + phase)`` (docs/theory.md, :eq:`eq-roughness`,
  the real part of ``r0 exp(i k_r x')``).
- :class:`Profile`: a measured profile (distance [m], height [m]), linearly
  interpolated; :meth:`Profile.from_file` reads two columns.
- :class:`RandomProfile`: a random profile from a one-sided PSD ``S(n)``
  [m^2/(cycle/m)] of the wavenumber ``n`` [cycle/m], as the sum of cosines
  ``r = sum_k a_k cos(2 pi n_k x' + theta_k)`` with independent uniform phases and
  ``a_k^2 / 2 = int_bin k S(n) dn``, whose variance is ``int S(n) dn`` over the band;
  :func:`standard_psd` gives published track spectra (FRA classes 1-6, ORE B176
  low and high levels).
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

from ..model.validate import InputTypeError, check_type

__all__ = ["Excitation", "Harmonic", "Profile", "RandomProfile", "RailDip", "WheelFlat", "Smooth", "STANDARD_SPECTRA",
           "StandardPSD", "standard_psd"]


def _finite(name: str, value, positive: bool = False, nonnegative: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise InputTypeError(f"{name}: expected a number, got {value!r}")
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
    """Harmonic rail roughness ``r = amplitude cos(2 pi x' / wavelength + phase)`` (docs/theory.md, :eq:`eq-roughness`).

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


#: Gauss-Legendre nodes and weights on [0, 1] for the band integral of each component (8 points: exact
#: to ~1e-12 for the smooth spectra here, whatever the number of components).
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
_GL_X, _GL_W = 0.5 * (_GL_X + 1.0), 0.5 * _GL_W


class RandomProfile(Excitation):
    """A random rail profile with a given one-sided PSD, as a sum of cosines with random phases.

    ``r(x') = sum_k a_k cos(2 pi n_k x' + theta_k)``: the band from
    ``wavenumber_min`` to ``wavenumber_max`` is cut into ``n_components`` bins
    (equal widths for ``spacing='linear'``, equal ratios for ``spacing='log'``),
    ``n_k`` is the middle of bin ``k`` (arithmetic or geometric), and
    ``a_k^2 / 2 = int_bin S(n) dn`` (8-point Gauss-Legendre in each bin), so the
    mean-square value of the profile is ``sum_k a_k^2 / 2 = int_band S(n) dn``.
    The phases ``theta_k`` are independent and uniform on [0, 2 pi). A steep
    spectrum (a standard track spectrum falls as ``n^-2`` to ``n^-4``) wants
    ``spacing='log'``: equal bins in ``n`` would give the long waves a handful of
    components.

    Parameters
    ----------
    psd : callable
        ``S(n)`` [m^2/(cycle/m)] of the wavenumber ``n`` [cycle/m] (array in, array out), >= 0;
        for example :func:`standard_psd`.
    wavenumber_min, wavenumber_max : float
        Band [cycle/m], 0 < min < max (wavelengths ``1/n``).
    n_components : int, optional
        Number of cosines, 1 to 100000 (default 400).
    seed : int, optional
        Seed of the phases (reproducible profiles).
    spacing : str, optional
        ``'linear'`` (default) or ``'log'``.
    """

    def __init__(self, psd, wavenumber_min: float, wavenumber_max: float, n_components: int = 400, seed=None,
                 spacing: str = "linear"):
        if not callable(psd):
            raise InputTypeError(f"psd: expected a function S(n) [m^2/(cycle/m)], got {psd!r}")
        lo = _finite("wavenumber_min", wavenumber_min, positive=True)
        hi = _finite("wavenumber_max", wavenumber_max, positive=True)
        if hi <= lo:
            raise ValueError(f"wavenumber_max: must be > wavenumber_min ({lo!r} cycle/m), got {hi!r}")
        if isinstance(n_components, bool) or not isinstance(n_components, (int, np.integer)):
            raise InputTypeError(f"n_components: expected a whole number from 1 to 100000, got {n_components!r}")
        if not 1 <= n_components <= 100_000:
            raise ValueError(f"n_components: expected a whole number from 1 to 100000, got {n_components!r}")
        check_type("spacing", spacing, str, "'linear' or 'log'")
        if spacing not in ("linear", "log"):
            raise ValueError(f"spacing: expected 'linear' or 'log', got {spacing!r}")
        edges = (np.linspace(lo, hi, int(n_components) + 1) if spacing == "linear"
                 else np.geomspace(lo, hi, int(n_components) + 1))
        a, b = edges[:-1], edges[1:]
        n = 0.5 * (a + b) if spacing == "linear" else np.sqrt(a * b)
        nodes = a[:, None] + (b - a)[:, None] * _GL_X[None, :]
        with np.errstate(all="ignore"):
            S = np.asarray(psd(nodes.ravel()), dtype=float) * np.ones(nodes.size)
            band = (b - a) * (S.reshape(nodes.shape) @ _GL_W)  # int_bin S dn
            amplitude = np.sqrt(2.0 * band)
        if not np.all(np.isfinite(S)) or np.any(S < 0) or not np.all(np.isfinite(amplitude)):
            raise ValueError("psd: S(n) must be finite and >= 0 over the band")
        rng = np.random.default_rng(seed)
        self.wavenumber = n
        self.amplitude = amplitude
        self.phase = rng.uniform(0.0, 2.0 * np.pi, n.size)
        self.band = (lo, hi)
        self.seed = seed
        self.spacing = spacing
        self.spectrum = getattr(psd, "name", None)

    @classmethod
    def standard(cls, name: str, wavenumber_min: float | None = None, wavenumber_max: float | None = None,
                 n_components: int = 400, seed=None) -> RandomProfile:
        """A random profile from a published track spectrum (:func:`standard_psd`), log-spaced.

        Parameters
        ----------
        name : str
            Spectrum name, see :data:`STANDARD_SPECTRA` (``'fra-1'`` ... ``'fra-6'``,
            ``'ore-b176-low'``, ``'ore-b176-high'``).
        wavenumber_min, wavenumber_max : float, optional
            Band [cycle/m]; default the spectrum's published wavelength range
            (the FRA spectra: 1.524-304.8 m); the ORE B176 spectra have none here, give one.
        n_components : int, optional
            Number of cosines (default 400).
        seed : int, optional
            Seed of the phases.

        Returns
        -------
        RandomProfile
            ``spacing='log'``.

        Raises
        ------
        ValueError
            For an unknown name, or a spectrum without a published band and no band given.
        """
        psd = standard_psd(name)
        default = psd.wavenumber_range
        if (wavenumber_min is None or wavenumber_max is None) and default is None:
            raise ValueError(f"wavenumber_min: the spectrum {psd.name!r} has no published wavelength range here; "
                             "give wavenumber_min and wavenumber_max [cycle/m]")
        lo = default[0] if wavenumber_min is None else wavenumber_min
        hi = default[1] if wavenumber_max is None else wavenumber_max
        return cls(psd, lo, hi, n_components=n_components, seed=seed, spacing="log")

    @property
    def variance(self) -> float:
        """The profile's mean-square value ``sum_k a_k^2 / 2 = int_band S(n) dn`` [m^2]."""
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
        d = {"kind": "psd", "wavenumber_band_cycle_per_m": list(self.band), "n_components": int(self.wavenumber.size),
             "spacing": self.spacing, "seed": self.seed, "rms_m": math.sqrt(self.variance)}
        if self.spectrum is not None:
            d["spectrum"] = self.spectrum
        return d


#: Published one-sided spectra of the vertical track profile (``S(Omega)`` in m^2/(rad/m), ``Omega`` in rad/m).
#: ``fra-1`` ... ``fra-6``: the US FRA track classes, ``S = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2))``,
#: ``k = 0.25``, ``Omega_c = 0.8245`` rad/m, ``A_v`` [m^2 rad/m] (the table's cm^2 rad/m times 1e-4), wavelengths
#: 1.524-304.8 m (5-1000 ft). ``ore-b176-low``/``-high``: the ORE B176 (ERRI) low and high levels, the "German"
#: low- and high-disturbance spectra, ``S = A Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2))``,
#: ``Omega_c = 0.8246``, ``Omega_r = 0.0206`` rad/m, ``A`` [m^2 rad/m]. Sources: see :func:`standard_psd`.
STANDARD_SPECTRA: dict[str, dict] = {
    **{f"fra-{c}": {"form": "fra", "A": a * 1e-4, "k": 0.25, "omega_c": 0.8245, "wavelength_m": (1.524, 304.8),
                    "label": f"FRA track class {c}, vertical profile"}
       for c, a in zip(range(1, 7), (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339))},
    "ore-b176-low": {"form": "ore", "A": 4.032e-7, "omega_c": 0.8246, "omega_r": 0.0206, "wavelength_m": None,
                     "label": "ORE B176 low level (German low disturbance), vertical profile"},
    "ore-b176-high": {"form": "ore", "A": 1.080e-6, "omega_c": 0.8246, "omega_r": 0.0206, "wavelength_m": None,
                      "label": "ORE B176 high level (German high disturbance), vertical profile"},
}


class StandardPSD:
    """A published track spectrum as a function ``S(n)`` [m^2/(cycle/m)] of ``n`` [cycle/m] (see :func:`standard_psd`).

    Parameters
    ----------
    name : str
        A key of :data:`STANDARD_SPECTRA`.
    """

    def __init__(self, name: str):
        self.name = name
        p = STANDARD_SPECTRA[name]
        self.parameters = {k: v for k, v in p.items() if k not in ("form", "label", "wavelength_m")}
        self.label = p["label"]
        self._form = p["form"]
        wl = p["wavelength_m"]
        self.wavenumber_range = None if wl is None else (1.0 / wl[1], 1.0 / wl[0])

    def angular(self, omega):
        """The published ``S(Omega)`` [m^2/(rad/m)] at ``Omega`` [rad/m] (one-sided).

        Parameters
        ----------
        omega : array_like
            Spatial angular frequency ``Omega = 2 pi n`` [rad/m], > 0.

        Returns
        -------
        ndarray
            ``S(Omega)`` [m^2/(rad/m)].
        """
        w2 = np.asarray(omega, dtype=float) ** 2
        p = self.parameters
        c2 = p["omega_c"] ** 2
        if self._form == "fra":
            return p["k"] * p["A"] * c2 / (w2 * (w2 + c2))
        return p["A"] * c2 / ((w2 + p["omega_r"] ** 2) * (w2 + c2))

    def __call__(self, n):
        """``S(n) = 2 pi S(Omega = 2 pi n)`` [m^2/(cycle/m)] (the same variance per band).

        Parameters
        ----------
        n : array_like
            Wavenumber [cycle/m], > 0.

        Returns
        -------
        ndarray
            ``S(n)`` [m^2/(cycle/m)].
        """
        return 2.0 * np.pi * self.angular(2.0 * np.pi * np.asarray(n, dtype=float))

    def __repr__(self):
        return f"standard_psd({self.name!r})"


def standard_psd(name: str) -> StandardPSD:
    r"""A published one-sided spectrum of the vertical track profile, as ``S(n)`` [m^2/(cycle/m)].

    The spectra are published in the spatial angular frequency ``Omega`` [rad/m]
    as ``S(Omega)`` [m^2/(rad/m)]; the function returned takes the wavenumber
    ``n = Omega / (2 pi)`` [cycle/m] and returns ``S(n) = 2 pi S(2 pi n)``, so
    that ``int S(n) dn = int S(Omega) dOmega`` (the variance) over the same band;
    ``.angular(Omega)`` gives the published form.

    - ``'fra-1'`` ... ``'fra-6'``: US Federal Railroad Administration track classes
      1-6, ``S(Omega) = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2))``,
      ``k = 0.25``, ``Omega_c = 0.8245`` rad/m, ``A_v`` = 1.2107, 1.0181, 0.6816,
      0.5376, 0.2095, 0.0339 cm^2 rad/m, wavelengths 1.524-304.8 m. The spectra
      come from the FRA report of Hamid, Rasmussen, Baluja & Yang, *Analytical
      descriptions of track geometry variations* (FRA, 1983: PSDs per FRA track
      class); formula and constants as tabulated in D. Cantero's TTB-2D
      (SoftwareX 20, 2022; its "FRA version 2" after A. R. B. Berawi's thesis),
      the form usually cited from Garg & Dukkipati, *Dynamics of Railway Vehicle
      Systems* (1984).
    - ``'ore-b176-low'``, ``'ore-b176-high'``: the ORE B176 spectra (ORE B176,
      Report RP1, Utrecht 1989; the "German" low- and high-disturbance track
      spectra), ``S(Omega) = A Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 +
      Omega_c^2))``, ``Omega_c = 0.8246``, ``Omega_r = 0.0206`` rad/m,
      ``A = 4.032e-7`` (low) and ``1.080e-6`` (high) m^2 rad/m. The high level
      reproduces to 4 digits the "ORE B176 high level" vertical PSD [m^2/(1/m)]
      tabulated in the GENSYS manual of program TRC_IPSD (1.0863e-5 at 0.1 cycle/m,
      1.2931e-6 at 0.2 cycle/m).

    Parameters
    ----------
    name : str
        ``'fra-1'`` ... ``'fra-6'``, ``'ore-b176-low'`` or ``'ore-b176-high'`` (case-insensitive).

    Returns
    -------
    StandardPSD
        Callable ``S(n)`` [m^2/(cycle/m)], with ``.angular(Omega)``, ``.parameters``,
        ``.label`` and ``.wavenumber_range`` (cycle/m, or None when no band is published here).

    Raises
    ------
    ValueError
        For an unknown name (the message lists the known ones).
    """
    check_type("name", name, str, "a spectrum name such as 'fra-6'")
    key = name.strip().lower()
    if key not in STANDARD_SPECTRA:
        raise ValueError(f"name: unknown track spectrum {name!r}; expected one of {', '.join(STANDARD_SPECTRA)}")
    return StandardPSD(key)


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
        check_type("shape", shape, str, "'cosine' or 'joint'")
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
        if isinstance(wheel, bool) or not isinstance(wheel, (int, np.integer)):
            raise InputTypeError(f"wheel: expected a wheel index >= 0, got {wheel!r}")
        if wheel < 0:
            raise ValueError(f"wheel: expected a wheel index >= 0, got {wheel!r}")
        self.wheel = int(wheel)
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
