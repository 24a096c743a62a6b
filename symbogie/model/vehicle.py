"""A model: a track plus a vehicle (loaded wheels moving at constant speed).

Wheels are listed leading wheel first. Wheel ``i`` sits at moving-frame
position ``x_i = -a_i`` with ``a_1 = 0`` and ``a_{i+1} = a_i +
axle_spacing[i]``: the rear wheels are behind the leading one, at negative
``x`` (docs/conventions.md, :ref:`conventions-frames`; the paper's eq 2 puts them at ``+a_i``,
which contradicts its own roughness phase in eq 8: docs/slips.md, :ref:`slips-wheel-positions`).

A vehicle may carry bogie frames (:class:`Bogie`: a frame on primary springs
and dampers over some of the wheels) and a car body (:class:`Body`: on
secondary springs and dampers over the bogie centres), docs/theory.md, :ref:`theory-vehicle-kinematics`.
Wheels not in a bogie stay free unsprung masses. The vehicle's coordinates, in
this order (:meth:`Vehicle.coordinate_names`): the wheel displacements
``z_i``, then ``z_b, theta_b`` of each bogie frame, then ``z_c, theta_c`` of the
body; displacements positive downward, pitch ``theta`` such that the point at
``x`` of a frame moves ``z_b + theta_b (x - x_b)``.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field, replace

from .custom_track import CustomTrack
from .track import Track
from .validate import InputTypeError, check_nonnegative, check_positive, check_real, check_type

__all__ = ["Bogie", "Body", "Vehicle", "Model", "check_model", "prefixed_errors"]


def _per_wheel(name: str, value, n: int | None, check) -> tuple[float, ...] | float:
    if isinstance(value, (list, tuple)):
        values = tuple(check(f"{name}[{i}]", v) for i, v in enumerate(value))
        if not values:
            raise ValueError(f"{name}: expected a number or a non-empty list, got []")
        return values
    return check(name, value)


def prefixed_errors(prefix: str, make):
    """Call ``make()``; a ValueError raised there gets its field prefixed.

    A :class:`Bogie` or :class:`Body` names its fields ``bogie.mass``, ``body.pitch_inertia``; the
    model-file reader knows which table they came from (``vehicle.bogie[1]``) and puts that in
    front, so the message names the field as the file spells it.

    Parameters
    ----------
    prefix : str
        The field's place in the model file (``'vehicle.bogie[1]'``, ``'vehicle.body'``).
    make : callable
        Builds the object, no arguments.

    Returns
    -------
    object
        What ``make()`` returns.

    Raises
    ------
    ValueError
        What ``make()`` raised (the same class, so a wrong type stays an
        :class:`~symbogie.model.validate.InputTypeError`), with ``bogie.``/``body.`` replaced by ``prefix``.
    """
    try:
        return make()
    except ValueError as exc:
        msg = str(exc)
        for head in ("bogie.", "body."):
            if msg.startswith(head):
                msg = prefix + msg[len(head) - 1 :]
                break
        raise type(exc)(msg) from None


@dataclass(frozen=True)
class Bogie:
    """A bogie frame on primary springs and dampers over some of the wheels (docs/theory.md, :ref:`theory-vehicle`).

    The frame's centre ``x_b`` is the mean of its wheels' positions ``x_i``; the
    frame point above wheel ``i`` moves ``z_b + theta_b (x_i - x_b)``, and a
    primary spring and damper per wheel join it to wheel ``i``.

    Parameters
    ----------
    wheels : sequence of int
        Indices of the wheels carried (leading wheel 0), at least one, no repeats.
    frame_mass : float
        ``M_b`` [kg], > 0.
    frame_pitch_inertia : float
        ``J_b`` [kg m^2] about the bogie centre, > 0.
    primary_stiffness : float
        ``k_p`` [N/m] per wheel, > 0.
    primary_damping : float, optional
        ``c_p`` [N s/m] per wheel, >= 0 (default 0).

    Raises
    ------
    ValueError
        Naming the field (``bogie.frame_mass``; inside a vehicle
        ``vehicle.bogie[1].frame_mass``) and the value, for a non-integer, negative
        or repeated wheel index, an empty wheel list, or a value out of range.
    """

    wheels: tuple
    frame_mass: float
    frame_pitch_inertia: float
    primary_stiffness: float
    primary_damping: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.wheels, (list, tuple)):
            raise InputTypeError(
                f"bogie.wheels: "
                f"expected a list of wheel indices (leading wheel 0), got {self.wheels!r}"
            )
        if not self.wheels:
            raise ValueError("bogie.wheels: a bogie needs at least one wheel, got []")
        seen = []
        for j, w in enumerate(self.wheels):
            if isinstance(w, bool) or not isinstance(w, numbers.Integral):
                raise ValueError(f"bogie.wheels[{j}]: expected a wheel index (an integer >= 0), got {w!r}")
            if w < 0:
                raise ValueError(f"bogie.wheels[{j}]: wheel index must be >= 0 (leading wheel 0), got {w!r}")
            if int(w) in seen:
                raise ValueError(f"bogie.wheels[{j}]: wheel {int(w)} is listed twice in this bogie")
            seen.append(int(w))
        object.__setattr__(self, "wheels", tuple(seen))
        for name in ("frame_mass", "frame_pitch_inertia", "primary_stiffness"):
            object.__setattr__(self, name, check_positive(f"bogie.{name}", getattr(self, name)))
        object.__setattr__(self, "primary_damping", check_nonnegative("bogie.primary_damping", self.primary_damping))


@dataclass(frozen=True)
class Body:
    """A car body on secondary springs and dampers over the bogie centres (docs/theory.md, :ref:`theory-vehicle`).

    The body's centre ``x_c`` is the mean of the bogie centres ``x_b``; its
    point above bogie ``b`` moves ``z_c + theta_c (x_b - x_c)``, joined to the
    frame centre ``z_b`` by a secondary spring and damper per bogie.

    Parameters
    ----------
    mass : float
        ``M_c`` [kg], > 0.
    pitch_inertia : float
        ``J_c`` [kg m^2] about the body centre, > 0.
    secondary_stiffness : float
        ``k_s`` [N/m] per bogie, > 0.
    secondary_damping : float, optional
        ``c_s`` [N s/m] per bogie, >= 0 (default 0).

    Raises
    ------
    ValueError
        Naming the field (``body.mass``; inside a vehicle ``vehicle.body.mass``)
        and the value, for a value out of range.
    """

    mass: float
    pitch_inertia: float
    secondary_stiffness: float
    secondary_damping: float = 0.0

    def __post_init__(self) -> None:
        for name in ("mass", "pitch_inertia", "secondary_stiffness"):
            object.__setattr__(self, name, check_positive(f"body.{name}", getattr(self, name)))
        object.__setattr__(
            self, "secondary_damping", check_nonnegative("body.secondary_damping", self.secondary_damping)
        )


@dataclass(frozen=True)
class Vehicle:
    """Loaded wheels moving along the rail at constant speed.

    Parameters
    ----------
    speed : float
        ``V`` [m/s], finite; travel in ``+x'``. (An FRF needs ``V > 0``.)
    wheel_mass : float or sequence of float
        ``M`` [kg], > 0: one value for all wheels or one per wheel.
    axle_spacing : sequence of float
        Distances between consecutive wheels [m], > 0, leading wheel first
        (``[a12, a23]`` for a three-axle bogie, ``[]`` for one wheel).
    static_load : float or sequence of float
        ``Q0`` [N], >= 0: one value or one per wheel.
    contact_stiffness : float
        ``kH`` [N/m], > 0, linearised Hertzian contact stiffness.
    bogies : sequence of Bogie, optional
        Bogie frames (default none: every wheel a free unsprung mass). Each wheel
        in at most one bogie; wheels in no bogie stay free.
    body : Body or None, optional
        A car body on the bogie centres (needs at least one bogie). Default None.

    Raises
    ------
    ValueError
        Naming the field and the value: a bad number, per-wheel lists that do
        not fit ``axle_spacing``, a bogie wheel index out of range
        (``vehicle.bogie[1].wheels[2]``), a wheel in two bogies, a body without
        bogies, or a bogie or body that is not a :class:`Bogie` / :class:`Body`.
    """

    speed: float
    wheel_mass: float | tuple = 1000.0
    axle_spacing: tuple = field(default_factory=tuple)
    static_load: float | tuple = 0.0
    contact_stiffness: float = 1.5e9
    bogies: tuple = field(default_factory=tuple)
    body: Body | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "speed", check_real("vehicle.speed", self.speed))
        if not isinstance(self.axle_spacing, (list, tuple)):
            raise InputTypeError(f"vehicle.axle_spacing: expected a list of spacings [m], got {self.axle_spacing!r}")
        spacing = tuple(check_positive(f"vehicle.axle_spacing[{i}]", a) for i, a in enumerate(self.axle_spacing))
        object.__setattr__(self, "axle_spacing", spacing)
        n = len(spacing) + 1
        for name, check in (("wheel_mass", check_positive), ("static_load", check_nonnegative)):
            value = _per_wheel(f"vehicle.{name}", getattr(self, name), n, check)
            if isinstance(value, tuple) and len(value) != n:
                raise ValueError(
                    f"vehicle.{name}: {len(value)} values given but vehicle.axle_spacing "
                    f"{list(spacing)} describes {n} wheel(s)"
                )
            object.__setattr__(self, name, value)
        object.__setattr__(
            self, "contact_stiffness", check_positive("vehicle.contact_stiffness", self.contact_stiffness)
        )
        self._check_suspension(n)

    def _check_suspension(self, n: int) -> None:
        if isinstance(self.bogies, Bogie) or not isinstance(self.bogies, (list, tuple)):
            raise InputTypeError(f"vehicle.bogie: expected a list of Bogie, got {self.bogies!r}")
        owner: dict[int, int] = {}
        for b, bogie in enumerate(self.bogies):
            if not isinstance(bogie, Bogie):
                raise InputTypeError(f"vehicle.bogie[{b}]: expected a Bogie, got {bogie!r}")
            for j, w in enumerate(bogie.wheels):
                if w >= n:
                    raise ValueError(
                        f"vehicle.bogie[{b}].wheels[{j}]: wheel index {w} out of range: the vehicle has {n} "
                        f"wheel(s), indices 0..{n - 1} (leading wheel 0)"
                    )
                if w in owner:
                    raise ValueError(
                        f"vehicle.bogie[{b}].wheels[{j}]: wheel {w} is already in vehicle.bogie[{owner[w]}] "
                        "(a wheel can be in one bogie only)"
                    )
                owner[w] = b
        object.__setattr__(self, "bogies", tuple(self.bogies))
        if self.body is not None:
            if not isinstance(self.body, Body):
                raise InputTypeError(f"vehicle.body: expected a Body or None, got {self.body!r}")
            if not self.bogies:
                raise ValueError("vehicle.body: a car body needs at least one bogie (vehicle.bogie), got none")

    @property
    def n_wheels(self) -> int:
        """Number of wheels, ``len(axle_spacing) + 1``."""
        return len(self.axle_spacing) + 1

    @property
    def offsets(self) -> tuple[float, ...]:
        """``a_i`` [m]: distance of wheel ``i`` behind the leading wheel (``a_1 = 0``)."""
        out = [0.0]
        for a in self.axle_spacing:
            out.append(out[-1] + a)
        return tuple(out)

    @property
    def positions(self) -> tuple[float, ...]:
        """Moving-frame positions ``x_i = -a_i`` [m] of the wheels, leading first."""
        return tuple(-a for a in self.offsets)

    @property
    def masses(self) -> tuple[float, ...]:
        """Wheel masses ``M_i`` [kg], one per wheel, leading first (``wheel_mass`` spread over the wheels)."""
        m = self.wheel_mass
        return m if isinstance(m, tuple) else (m,) * self.n_wheels

    @property
    def loads(self) -> tuple[float, ...]:
        """Static loads ``Q0_i`` [N], one per wheel, leading first (``static_load`` spread over the wheels)."""
        q = self.static_load
        return q if isinstance(q, tuple) else (q,) * self.n_wheels

    @property
    def has_suspension(self) -> bool:
        """Whether any wheel is in a bogie (False: every wheel a free unsprung mass)."""
        return bool(self.bogies)

    @property
    def n_coordinates(self) -> int:
        """Number of vehicle coordinates: wheels, 2 per bogie frame, 2 for a body."""
        return self.n_wheels + 2 * len(self.bogies) + (2 if self.body is not None else 0)

    def bogie_centres(self) -> tuple[float, ...]:
        """``x_b`` [m]: moving-frame centre of each bogie, the mean of its wheels' positions."""
        x = self.positions
        return tuple(sum(x[i] for i in b.wheels) / len(b.wheels) for b in self.bogies)

    def body_centre(self) -> float | None:
        """``x_c`` [m]: the body's centre, the mean of the bogie centres (None without a body)."""
        if self.body is None:
            return None
        xb = self.bogie_centres()
        return sum(xb) / len(xb)

    def coordinate_names(self) -> tuple[str, ...]:
        """Names of the vehicle coordinates in order, counted from 1.

        Returns
        -------
        tuple of str
            ``'wheel 1'`` ... (``z_i``, leading wheel first), ``'frame 1 bounce'``,
            ``'frame 1 pitch'`` ... (``z_b``, ``theta_b``), ``'body bounce'``,
            ``'body pitch'`` (``z_c``, ``theta_c``).
        """
        names = [f"wheel {i + 1}" for i in range(self.n_wheels)]
        for b in range(len(self.bogies)):
            names += [f"frame {b + 1} bounce", f"frame {b + 1} pitch"]
        if self.body is not None:
            names += ["body bounce", "body pitch"]
        return tuple(names)

    def with_damping_scaled(self, factor: float) -> Vehicle:
        """A copy with every suspension damping (primary and secondary) multiplied by ``factor``.

        Parameters
        ----------
        factor : float
            Scale [-], finite and >= 0.

        Returns
        -------
        Vehicle
            The same vehicle with ``c_p`` and ``c_s`` scaled (unchanged if it has no bogies).

        Raises
        ------
        ValueError
            If ``factor`` is negative or not finite.
        """
        factor = check_nonnegative("factor", factor)
        if not self.bogies:
            return self
        bogies = tuple(replace(b, primary_damping=b.primary_damping * factor) for b in self.bogies)
        body = None if self.body is None else replace(self.body, secondary_damping=self.body.secondary_damping * factor)
        return replace(self, bogies=bogies, body=body)


@dataclass(frozen=True)
class Model:
    """A track and a vehicle.

    Parameters
    ----------
    track : Track
        The rail and its chain of support layers.
    vehicle : Vehicle
        The loaded wheels and their speed.

    Raises
    ------
    ValueError
        If ``track`` is not a :class:`~symbogie.model.track.Track` or ``vehicle``
        not a :class:`Vehicle`.
    """

    track: Track
    vehicle: Vehicle

    def __post_init__(self) -> None:
        if not isinstance(self.track, (Track, CustomTrack)):
            raise InputTypeError(f"track: expected a Track, got {self.track!r}")
        if not isinstance(self.vehicle, Vehicle):
            raise InputTypeError(f"vehicle: expected a Vehicle, got {self.vehicle!r}")

    @property
    def speed(self) -> float:
        """The vehicle's speed ``V`` [m/s] (``vehicle.speed``)."""
        return self.vehicle.speed

    def with_speed(self, speed: float) -> Model:
        """A copy moving at another speed.

        Parameters
        ----------
        speed : float
            New vehicle speed ``V`` [m/s], finite.

        Returns
        -------
        Model
            The same track and wheels, moving at ``speed``.

        Raises
        ------
        ValueError
            If ``speed`` is not a finite real number.
        """
        return replace(self, vehicle=replace(self.vehicle, speed=speed))

    def with_damping_scaled(self, factor: float) -> Model:
        """A copy with every track damping multiplied by ``factor``.

        Parameters
        ----------
        factor : float
            Scale applied to every spring damping ``cj`` of the track [-],
            finite and >= 0 (see :meth:`Track.with_damping_scaled`).

        Returns
        -------
        Model
            The model with the scaled track; the vehicle is unchanged.

        Raises
        ------
        ValueError
            If ``factor`` is negative or not finite.
        """
        return replace(self, track=self.track.with_damping_scaled(factor))

    def without_damping(self) -> Model:
        """A copy with every damping zero: the track's and the suspension's (primary and secondary).

        Returns
        -------
        Model
            ``with_damping_scaled(0)`` with the vehicle's ``c_p`` and ``c_s`` set to 0 too.
        """
        return replace(self, track=self.track.with_damping_scaled(0.0), vehicle=self.vehicle.with_damping_scaled(0.0))


def check_model(model, name: str = "model") -> Model:
    """``model`` if it is a :class:`Model`, else :class:`~symbogie.model.validate.InputTypeError`.

    The one model-type check of the analyses (frf, deflection, resonances, poles, speed sweeps).

    Parameters
    ----------
    model : object
        The argument to check.
    name : str, optional
        The argument's name in the message. Default ``'model'``.

    Returns
    -------
    Model
        ``model``, unchanged.

    Raises
    ------
    InputTypeError
        ``"model: expected a Model, got ..."`` (both a ``TypeError`` and a ``ValueError``).
    """
    return check_type(name, model, Model, "a Model (symbogie.Model(track, vehicle) or symbogie.load_model(path))")
