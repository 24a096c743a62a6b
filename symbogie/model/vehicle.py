"""A model: a track plus a vehicle (loaded wheels moving at constant speed).

Wheels are listed leading wheel first. Wheel ``i`` sits at moving-frame
position ``x_i = -a_i`` with ``a_1 = 0`` and ``a_{i+1} = a_i +
axle_spacing[i]``: the rear wheels are behind the leading one, at negative
``x`` (model notes sec. 2; the paper's eq 2 puts them at ``+a_i``, which
contradicts its own roughness phase in eq 8).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from .track import Track
from .validate import check_nonnegative, check_positive, check_real

__all__ = ["Vehicle", "Model"]


def _per_wheel(name: str, value, n: int | None, check) -> tuple[float, ...] | float:
    if isinstance(value, (list, tuple)):
        values = tuple(check(f"{name}[{i}]", v) for i, v in enumerate(value))
        if not values:
            raise ValueError(f"{name}: expected a number or a non-empty list, got []")
        return values
    return check(name, value)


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
    """

    speed: float
    wheel_mass: float | tuple = 1000.0
    axle_spacing: tuple = field(default_factory=tuple)
    static_load: float | tuple = 0.0
    contact_stiffness: float = 1.5e9

    def __post_init__(self) -> None:
        object.__setattr__(self, "speed", check_real("vehicle.speed", self.speed))
        if not isinstance(self.axle_spacing, (list, tuple)):
            raise ValueError(f"vehicle.axle_spacing: expected a list of spacings [m], got {self.axle_spacing!r}")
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

    def masses(self) -> tuple[float, ...]:
        """Wheel masses [kg], one per wheel."""
        m = self.wheel_mass
        return m if isinstance(m, tuple) else (m,) * self.n_wheels

    def loads(self) -> tuple[float, ...]:
        """Static loads [N], one per wheel."""
        q = self.static_load
        return q if isinstance(q, tuple) else (q,) * self.n_wheels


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
        if not isinstance(self.track, Track):
            raise ValueError(f"track: expected a Track, got {self.track!r}")
        if not isinstance(self.vehicle, Vehicle):
            raise ValueError(f"vehicle: expected a Vehicle, got {self.vehicle!r}")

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
