"""The track as data: a rail on a chain of support layers.

A track is an infinite Euler-Bernoulli rail (bending stiffness ``EI`` [N m^2],
mass per length ``m1`` [kg/m]) resting on a chain of continuous support layers,
listed from the rail downward. A layer is either a :class:`Spring` (a
distributed spring-damper, stiffness [N/m^2] and viscous damping [N s/m^2]) or
a :class:`Mass` (a distributed mass [kg/m], e.g. the sleepers). The chain
alternates spring, mass, spring, ... and ends in a spring to rigid ground.

Symbols used in formulas (the paper's): the rail is node 1 (``EI``, ``m1``);
spring ``j`` (counted from the rail) has ``kj``, ``cj``; the mass layer below
spring ``j`` is node ``j+1`` with mass ``m(j+1)``. The paper's track is
``Spring(k1, c1), Mass(m2), Spring(k2, c2)``.

This module is pure Python (no SymPy, no NumPy at import).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field, replace

from .validate import check_nonnegative, check_positive

__all__ = ["Rail", "Spring", "Mass", "Track"]


@dataclass(frozen=True)
class Rail:
    """An infinite Euler-Bernoulli rail.

    Parameters
    ----------
    bending_stiffness : float
        ``EI`` [N m^2], > 0.
    mass : float
        ``m1``, mass per unit length [kg/m], > 0.
    """

    bending_stiffness: float
    mass: float

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "bending_stiffness", check_positive("rail.bending_stiffness", self.bending_stiffness)
        )
        object.__setattr__(self, "mass", check_positive("rail.mass", self.mass))


@dataclass(frozen=True)
class Spring:
    """A continuous spring-damper layer (Winkler layer with viscous damping).

    Parameters
    ----------
    stiffness : float
        ``kj``, stiffness per unit length [N/m^2], > 0.
    damping : float, optional
        ``cj``, viscous damping per unit length [N s/m^2], >= 0. Default 0.
    """

    stiffness: float
    damping: float = 0.0
    kind = "spring"

    def __post_init__(self) -> None:
        object.__setattr__(self, "stiffness", check_positive("stiffness", self.stiffness))
        object.__setattr__(self, "damping", check_nonnegative("damping", self.damping))


@dataclass(frozen=True)
class Mass:
    """A continuous inertial layer (e.g. sleepers smeared along the track).

    Parameters
    ----------
    mass : float
        ``mj``, mass per unit length [kg/m], > 0.
    """

    mass: float
    kind = "mass"

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", check_positive("mass", self.mass))


Layer = Spring | Mass


@dataclass(frozen=True)
class Track:
    """A rail on a chain of support layers, from the rail downward.

    Parameters
    ----------
    rail : Rail
        The rail.
    support : sequence of Spring or Mass
        Layers from the rail downward, alternating ``Spring``, ``Mass``,
        ``Spring``, ...; the first and last are springs (the last one is
        attached to rigid ground). At least one layer.

    Raises
    ------
    ValueError
        If a value is not finite, a stiffness, mass or bending stiffness is not
        > 0, a damping is < 0, the chain is empty, does not alternate, or does
        not end in a spring. The message names the field and its value.

    Examples
    --------
    The paper's track (railpad, sleepers, ballast):

    >>> t = Track(Rail(6.42e6, 60.0),
    ...           [Spring(400e6, 92.95e3), Mass(129.0), Spring(400e6, 92.95e3)])
    >>> t.topology
    'SMS'
    """

    rail: Rail
    support: tuple = field(default_factory=tuple)

    def __post_init__(self) -> None:
        if not isinstance(self.rail, Rail):
            raise ValueError(f"rail: expected a Rail, got {self.rail!r}")
        try:
            layers = tuple(self.support)
        except TypeError:
            raise ValueError(f"support: expected a sequence of layers, got {self.support!r}") from None
        if not layers:
            raise ValueError("support: at least one layer is required, got []")
        for i, layer in enumerate(layers):
            if not isinstance(layer, (Spring, Mass)):
                raise ValueError(f"support[{i}]: expected a Spring or a Mass, got {layer!r}")
            expected = Spring if i % 2 == 0 else Mass
            if not isinstance(layer, expected):
                raise ValueError(
                    f"support[{i}].kind: expected {expected.kind!r} (layers alternate spring, mass, "
                    f"spring, ... starting below the rail), got {layer.kind!r}"
                )
        if not isinstance(layers[-1], Spring):
            raise ValueError(
                f"support[{len(layers) - 1}].kind: the chain must end in a spring to rigid ground, "
                f"got {layers[-1].kind!r}"
            )
        object.__setattr__(self, "support", layers)

    # -- structure -----------------------------------------------------
    @property
    def topology(self) -> str:
        """The chain's structure as a string, ``'S'`` spring, ``'M'`` mass (e.g. ``'SMS'``)."""
        return "".join("S" if isinstance(layer, Spring) else "M" for layer in self.support)

    @property
    def n_masses(self) -> int:
        """Number of mass layers below the rail."""
        return sum(isinstance(layer, Mass) for layer in self.support)

    @property
    def springs(self) -> tuple[Spring, ...]:
        """The :class:`Spring` layers, from the rail downward (spring ``j`` has ``kj``, ``cj``)."""
        return tuple(layer for layer in self.support if isinstance(layer, Spring))

    @property
    def masses(self) -> tuple[Mass, ...]:
        """The :class:`Mass` layers, from the rail downward (node ``j+1`` below spring ``j``)."""
        return tuple(layer for layer in self.support if isinstance(layer, Mass))

    # -- parameters in kernel order ------------------------------------
    def parameter_symbols(self) -> tuple[str, ...]:
        """Names of the physical parameters in kernel argument order.

        ``('EI', 'm1', 'k1', 'c1', 'm2', 'k2', 'c2', ...)``: the rail, then for
        each spring ``j`` its ``kj, cj`` followed by the mass below it.
        """
        return parameter_symbols(self.topology)

    def parameter_values(self) -> tuple[float, ...]:
        """Parameter values in the order of :meth:`parameter_symbols`."""
        values = [self.rail.bending_stiffness, self.rail.mass]
        for layer in self.support:
            if isinstance(layer, Spring):
                values += [layer.stiffness, layer.damping]
            else:
                values.append(layer.mass)
        return tuple(values)

    def parameter_fields(self) -> tuple[str, ...]:
        """Public field names in the order of :meth:`parameter_symbols`."""
        names = ["rail.bending_stiffness", "rail.mass"]
        for i, layer in enumerate(self.support):
            if isinstance(layer, Spring):
                names += [f"support[{i}].stiffness", f"support[{i}].damping"]
            else:
                names.append(f"support[{i}].mass")
        return tuple(names)

    @property
    def undamped(self) -> bool:
        """True if every spring layer has zero damping."""
        return all(s.damping == 0.0 for s in self.springs)

    def with_damping_scaled(self, factor: float) -> Track:
        """A copy with every damping multiplied by ``factor``.

        Parameters
        ----------
        factor : float
            Scale applied to every spring's damping ``cj`` [-], finite and >= 0
            (0 gives the undamped track, 1 the same track).

        Returns
        -------
        Track
            The scaled copy; stiffnesses and masses are unchanged.

        Raises
        ------
        ValueError
            If ``factor`` is negative or not finite (the message names
            ``damping_scale`` and the value).
        """
        factor = check_nonnegative("damping_scale", factor)
        return replace(
            self,
            support=tuple(
                replace(layer, damping=layer.damping * factor) if isinstance(layer, Spring) else layer
                for layer in self.support
            ),
        )

    def static_stiffness(self) -> float:
        """Series stiffness of the spring layers, ``k_eq = 1 / sum(1/kj)`` [N/m^2]."""
        return 1.0 / math.fsum(1.0 / s.stiffness for s in self.springs)

    @classmethod
    def from_layers(cls, bending_stiffness: float, rail_mass: float, layers: Iterable[Layer]) -> Track:
        """Build a track from the rail's parameters and a list of layers.

        Parameters
        ----------
        bending_stiffness : float
            ``EI`` of the rail [N m^2], > 0.
        rail_mass : float
            ``m1``, rail mass per unit length [kg/m], > 0.
        layers : iterable of Spring or Mass
            Support layers from the rail downward, as for ``Track.support``.

        Returns
        -------
        Track
            ``Track(Rail(bending_stiffness, rail_mass), tuple(layers))``.

        Raises
        ------
        ValueError
            As :class:`Rail` and :class:`Track`: a non-positive or non-finite
            value, or a chain that does not alternate or end in a spring.
        """
        return cls(Rail(bending_stiffness, rail_mass), tuple(layers))


def parameter_symbols(topology: str) -> tuple[str, ...]:
    """Kernel argument names (after ``omega, V``) for a chain topology like ``'SMS'``."""
    names = ["EI", "m1"]
    spring, node = 0, 1
    for ch in topology:
        if ch == "S":
            spring += 1
            names += [f"k{spring}", f"c{spring}"]
        elif ch == "M":
            node += 1
            names.append(f"m{node}")
        else:  # pragma: no cover - guarded by Track validation
            raise ValueError(f"topology: unknown layer code {ch!r} in {topology!r}")
    return tuple(names)
