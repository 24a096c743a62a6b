"""The track as data: a rail on a chain of support layers.

A track is an infinite rail (bending stiffness ``EI`` [N m^2], mass per length
``m1`` [kg/m]; Euler-Bernoulli or Timoshenko, optionally under an axial force)
resting on a chain of continuous support layers, listed from the rail
downward. A layer is either a :class:`Spring` (a distributed spring-damper:
stiffness [N/m^2], viscous damping [N s/m^2], optional Pasternak shear
stiffness [N]) or a :class:`Mass` (a distributed mass [kg/m], e.g. the
sleepers; with a bending stiffness [N m^2] a beam layer such as a slab). The
chain alternates spring, mass, spring, ... and ends in a spring to rigid
ground. Equations: docs/theory.md, :eq:`eq-fixed`, and docs/variants.md, :eq:`eq-eb-axial`,
:eq:`eq-timoshenko`, :eq:`eq-pasternak` and :eq:`eq-mass-layer`.

With a ``spacing`` ``d`` [m] the support chain is not continuous but repeated at
the discrete points ``x' = j d`` (``j`` integer; support 0 at ``x' = 0``): rail
pads, sleepers and ballast under each sleeper. Its values are then **per
support**: a spring's stiffness [N/m] and damping [N s/m], a mass [kg]; see
:meth:`Track.smeared` and :meth:`Track.discrete` for the continuous track with
the same support per metre, and the docs' theory page on discrete supports.

Every variant has a :attr:`Track.signature`, the key of its generated kernel:
a plain Euler-Bernoulli rail on Winkler springs and point-mass layers keeps the
chain's :attr:`Track.topology` (``'SMS'``), as in symbogie 0.1; a variant is
written with codes, ``'T'`` Timoshenko rail, ``'N'`` axial force, ``'SG'`` a
Pasternak spring, ``'MB'`` a beam layer: e.g. ``'TN-SG-MB-S'``.

Symbols used in formulas (the paper's): the rail is node 1 (``EI``, ``m1``;
Timoshenko ``kGA``, ``rhoI``; axial force ``N_a``); spring ``j`` (counted from
the rail) has ``kj``, ``cj`` and Pasternak ``Gj``; the mass layer below spring
``j`` is node ``j+1`` with ``m(j+1)`` and bending stiffness ``EI(j+1)``. The
paper's track is ``Spring(k1, c1), Mass(m2), Spring(k2, c2)``.

This module is pure Python (no SymPy, no NumPy at import).
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Iterable
from dataclasses import dataclass, field, replace

from .validate import InputTypeError, check_nonnegative, check_positive, check_real

__all__ = ["Rail", "Spring", "Mass", "Track", "parameter_symbols", "split_signature", "getattr_path", "check_chain",
           "check_discrete_chain"]


RAIL_KINDS = ("euler-bernoulli", "timoshenko")


def _check_name(field: str, name):
    if name is None:
        return None
    if not isinstance(name, str) or not name.strip() or len(name) > 64:
        raise ValueError(f"{field}: expected a short text label such as 'pad', got {name!r}")
    return name.strip()


@dataclass(frozen=True)
class Rail:
    """An infinite rail: Euler-Bernoulli (default) or Timoshenko, optionally under an axial force.

    Fixed-frame equations (docs/variants.md, :eq:`eq-eb-axial` and :eq:`eq-timoshenko`), load ``q``, support force
    density ``s``, primes ``d/dx'``. Euler-Bernoulli:
    ``m w_tt + EI w'''' - N w'' + s = q``. Timoshenko (rotation ``psi``):
    ``m w_tt - kGA (w'' - psi') - N w'' + s = q`` and
    ``rhoI psi_tt - EI psi'' - kGA (w' - psi) = 0``.

    Parameters
    ----------
    bending_stiffness : float
        ``EI`` [N m^2], > 0.
    mass : float
        ``m1``, mass per unit length [kg/m], > 0.
    kind : str, optional
        ``'euler-bernoulli'`` (default) or ``'timoshenko'``.
    shear_stiffness : float, optional
        ``kGA``, shear stiffness kappa G A [N], > 0; Timoshenko only (required there).
    rotary_inertia : float, optional
        ``rhoI``, rotary inertia per length [kg m], >= 0; Timoshenko only (required there).
    axial_force : float, optional
        ``N_a`` [N], tension positive (thermal compression is negative). Default 0.
    loss_factor : float, optional
        ``eta`` [-], >= 0: hysteretic rail damping, ``EI -> EI (1 + i eta sign(w))``
        at the fixed-frame frequency ``w``. Default 0 (no rail damping). On
        discrete supports the pinned-pinned wave has nodes at the supports, so
        only the rail's own damping limits its resonance.
    """

    bending_stiffness: float
    mass: float
    kind: str = "euler-bernoulli"
    shear_stiffness: float | None = None
    rotary_inertia: float | None = None
    axial_force: float = 0.0
    loss_factor: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "bending_stiffness", check_positive("rail.bending_stiffness", self.bending_stiffness)
        )
        object.__setattr__(self, "mass", check_positive("rail.mass", self.mass))
        if self.kind not in RAIL_KINDS:
            close = difflib.get_close_matches(str(self.kind), RAIL_KINDS, n=1, cutoff=0.5)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ValueError(f"rail.kind: expected 'euler-bernoulli' or 'timoshenko', got {self.kind!r}{hint}")
        if self.kind == "timoshenko":
            for name in ("shear_stiffness", "rotary_inertia"):
                if getattr(self, name) is None:
                    raise ValueError(f"rail.{name}: required for kind = 'timoshenko', got None")
            object.__setattr__(self, "shear_stiffness", check_positive("rail.shear_stiffness", self.shear_stiffness))
            object.__setattr__(
                self, "rotary_inertia", check_nonnegative("rail.rotary_inertia", self.rotary_inertia)
            )
        else:
            for name in ("shear_stiffness", "rotary_inertia"):
                if getattr(self, name) is not None:
                    raise ValueError(
                        f"rail.{name}: only for kind = 'timoshenko' (this rail is {self.kind!r}), "
                        f"got {getattr(self, name)!r}"
                    )
        object.__setattr__(self, "axial_force", check_real("rail.axial_force", self.axial_force))
        object.__setattr__(self, "loss_factor", check_nonnegative("rail.loss_factor", self.loss_factor))

    @property
    def code(self) -> str:
        """The rail's part of :attr:`Track.signature`: ``'EB'`` or ``'T'``, plus ``'N'`` with an axial force."""
        return ("T" if self.kind == "timoshenko" else "EB") + ("N" if self.axial_force != 0.0 else "")


@dataclass(frozen=True)
class Spring:
    """A continuous spring-damper layer (Winkler, or Pasternak with a shear stiffness).

    Force density on the node above (docs/variants.md, :eq:`eq-pasternak`), ``du = u_above -
    u_below``: ``k du + c du_t - G du_x'x'``.

    Parameters
    ----------
    stiffness : float
        ``kj``, stiffness per unit length [N/m^2], > 0.
    damping : float, optional
        ``cj``, viscous damping per unit length [N s/m^2], >= 0. Default 0.
    shear_stiffness : float, optional
        ``Gj``, Pasternak shear stiffness [N], >= 0. Default 0 (Winkler).
    name : str, optional
        A label (``'pad'``, ``'ballast'``) used in messages, plots and the audit.
    """

    stiffness: float
    damping: float = 0.0
    shear_stiffness: float = 0.0
    name: str | None = None
    kind = "spring"

    def __post_init__(self) -> None:
        object.__setattr__(self, "stiffness", check_positive("stiffness", self.stiffness))
        object.__setattr__(self, "damping", check_nonnegative("damping", self.damping))
        object.__setattr__(self, "shear_stiffness", check_nonnegative("shear_stiffness", self.shear_stiffness))
        object.__setattr__(self, "name", _check_name("name", self.name))

    @property
    def code(self) -> str:
        """``'S'``, or ``'SG'`` with a Pasternak shear stiffness."""
        return "SG" if self.shear_stiffness != 0.0 else "S"


@dataclass(frozen=True)
class Mass:
    """A continuous inertial layer: sleepers smeared along the track, or with bending stiffness a beam (slab).

    ``m_j u_tt + EI_j u_x'x'x'x' + (springs) = 0`` (docs/variants.md, :eq:`eq-mass-layer`).

    Parameters
    ----------
    mass : float
        ``mj``, mass per unit length [kg/m], > 0.
    bending_stiffness : float, optional
        ``EIj`` [N m^2], >= 0. Default 0 (no bending: sleepers); > 0 a slab or a
        continuous sleeper beam.
    name : str, optional
        A label (``'sleepers'``, ``'slab'``) used in messages, plots and the audit.
    """

    mass: float
    bending_stiffness: float = 0.0
    name: str | None = None
    kind = "mass"

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", check_positive("mass", self.mass))
        object.__setattr__(
            self, "bending_stiffness", check_nonnegative("bending_stiffness", self.bending_stiffness)
        )
        object.__setattr__(self, "name", _check_name("name", self.name))

    @property
    def code(self) -> str:
        """``'M'``, or ``'MB'`` with a bending stiffness (a beam layer)."""
        return "MB" if self.bending_stiffness != 0.0 else "M"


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
    spacing : float, optional
        ``d`` [m], > 0: the chain is a discrete support repeated at ``x' = j d``
        (support 0 at ``x' = 0``), and its values are per support (spring
        stiffness [N/m], damping [N s/m], mass [kg]). Default None: a
        continuous support, values per metre of track ([N/m^2], [N s/m^2],
        [kg/m]).

    Raises
    ------
    ValueError
        If a value is not finite, a stiffness, mass or bending stiffness is not
        > 0, a damping is < 0, the chain is empty, does not alternate, or does
        not end in a spring; if ``spacing`` is not finite and > 0, or a discrete
        chain holds a beam layer or a Pasternak shear stiffness (both couple
        neighbouring points of a continuous layer). The message names the field
        and its value.

    Examples
    --------
    The paper's track (railpad, sleepers, ballast):

    >>> t = Track(Rail(6.42e6, 60.0),
    ...           [Spring(400e6, 92.95e3), Mass(129.0), Spring(400e6, 92.95e3)])
    >>> t.topology
    'SMS'

    The same chain under sleepers every 0.6 m (values per support):

    >>> d = Track(Rail(6.42e6, 60.0),
    ...           [Spring(180e6, 18e3), Mass(150.0), Spring(60e6, 48e3)], spacing=0.6)
    >>> round(d.smeared().support[1].mass, 6)
    250.0
    """

    rail: Rail
    support: tuple = field(default_factory=tuple)
    spacing: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.rail, Rail):
            raise InputTypeError(f"rail: expected a Rail, got {self.rail!r}")
        layers = check_chain(self.support)
        object.__setattr__(self, "support", layers)
        if self.spacing is not None:
            object.__setattr__(self, "spacing", check_positive("spacing", self.spacing))
            check_discrete_chain(layers, self.spacing)

    # -- structure -----------------------------------------------------
    @property
    def is_discrete(self) -> bool:
        """True if the chain is repeated at discrete supports (:attr:`spacing` set)."""
        return self.spacing is not None

    def smeared(self) -> Track:
        """The continuous track with the same support per metre: every value divided by :attr:`spacing`.

        Returns
        -------
        Track
            Spring stiffness ``k/d`` [N/m^2], damping ``c/d`` [N s/m^2], mass ``m/d``
            [kg/m]; the same rail; no spacing.

        Raises
        ------
        ValueError
            If the track is continuous already (``spacing`` is None).
        """
        if self.spacing is None:
            raise ValueError("spacing: smeared() needs a track on discrete supports, got None (already continuous)")
        return replace(self, support=_scaled_chain(self.support, 1.0 / self.spacing), spacing=None)

    def discrete(self, spacing: float) -> Track:
        """The same support per metre held at discrete supports every ``spacing``: values times ``spacing``.

        Parameters
        ----------
        spacing : float
            ``d`` [m], finite and > 0.

        Returns
        -------
        Track
            Spring stiffness ``k d`` [N/m], damping ``c d`` [N s/m], mass ``m d``
            [kg] per support; the same rail. ``t.discrete(d).smeared()`` equals ``t``
            up to rounding.

        Raises
        ------
        ValueError
            If the track is discrete already, ``spacing`` is not finite and > 0, or
            the chain holds a beam layer or a Pasternak shear stiffness.
        """
        if self.spacing is not None:
            raise ValueError(
                f"spacing: discrete() needs a continuous track, this one has spacing = {self.spacing!r} m "
                "(use smeared() first)"
            )
        d = check_positive("spacing", spacing)
        check_discrete_chain(self.support, d)
        return replace(self, support=_scaled_chain(self.support, d), spacing=d)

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
    @property
    def signature(self) -> str:
        """The variant's kernel key: the :attr:`topology` for a plain Euler-Bernoulli track, else codes.

        ``'SMS'`` for the paper's track; ``'<rail>-<layer>-...'`` when any
        variant feature is present, with rail ``EB``/``T`` (+ ``N`` for an
        axial force) and layers ``S``/``SG`` (Pasternak) and ``M``/``MB``
        (beam), e.g. ``'T-S-M-S'`` or ``'EB-S-MB-S'``.
        """
        codes = [layer.code for layer in self.support]
        if self.rail.code == "EB" and all(len(c) == 1 for c in codes):
            return self.topology
        return "-".join([self.rail.code] + codes)

    @property
    def is_variant(self) -> bool:
        """True if the track uses any variant feature (its signature is not the bare topology)."""
        return self.signature != self.topology

    def layer_label(self, index: int) -> str:
        """A human name of layer ``index``: its ``name``, else ``'support[i]'``.

        Parameters
        ----------
        index : int
            Position of the layer in :attr:`support` (0 = just below the rail).

        Returns
        -------
        str
            ``'pad'``, ``'ballast'``, ... or ``'support[2]'`` for an unnamed layer.
        """
        name = self.support[index].name
        return name if name else f"support[{index}]"

    def field_label(self, path: str) -> str:
        """A human name for a dotted field: ``'support[2].stiffness'`` -> ``'ballast stiffness'``.

        Parameters
        ----------
        path : str
            A dotted field of the model file (``rail.mass``, ``support[0].damping``).

        Returns
        -------
        str
            With the layer's ``name`` when it has one (``'pad damping'``),
            ``'rail mass'`` for the rail, else the path itself.
        """
        m = re.fullmatch(r"support\[(\d+)\]\.(\w+)", path)
        if m and int(m.group(1)) < len(self.support) and self.support[int(m.group(1))].name:
            return f"{self.support[int(m.group(1))].name} {m.group(2).replace('_', ' ')}"
        m = re.fullmatch(r"rail\.(\w+)", path)
        if m:
            return f"rail {m.group(1).replace('_', ' ')}"
        if path == "spacing":
            return "support spacing"
        return path

    # -- parameters in kernel order ------------------------------------
    def parameter_symbols(self) -> tuple[str, ...]:
        """Names of the physical parameters in kernel argument order.

        ``('EI', 'm1', 'k1', 'c1', 'm2', 'k2', 'c2', ...)``: the rail (then
        ``kGA, rhoI`` for a Timoshenko rail and ``N_a`` for an axial force),
        then for each spring ``j`` its ``kj, cj`` (and ``Gj``, Pasternak)
        followed by the mass below it (``mj``, and ``EIj`` for a beam layer).
        """
        return parameter_symbols(self.signature)

    def parameter_values(self) -> tuple[float, ...]:
        """Parameter values in the order of :meth:`parameter_symbols`."""
        return tuple(getattr_path(self, f) for f in self.parameter_fields())

    def parameter_fields(self) -> tuple[str, ...]:
        """Public field names (dotted paths) in the order of :meth:`parameter_symbols`."""
        r = self.rail
        names = ["rail.bending_stiffness", "rail.mass"]
        if r.kind == "timoshenko":
            names += ["rail.shear_stiffness", "rail.rotary_inertia"]
        if r.axial_force != 0.0:
            names.append("rail.axial_force")
        for i, layer in enumerate(self.support):
            if isinstance(layer, Spring):
                names += [f"support[{i}].stiffness", f"support[{i}].damping"]
                if layer.shear_stiffness != 0.0:
                    names.append(f"support[{i}].shear_stiffness")
            else:
                names.append(f"support[{i}].mass")
                if layer.bending_stiffness != 0.0:
                    names.append(f"support[{i}].bending_stiffness")
        return tuple(names)

    @property
    def undamped(self) -> bool:
        """True if every spring layer has zero damping and the rail has no loss factor."""
        return all(s.damping == 0.0 for s in self.springs) and self.rail.loss_factor == 0.0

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
            The scaled copy (the rail's loss factor scaled too); stiffnesses and
            masses are unchanged.

        Raises
        ------
        ValueError
            If ``factor`` is negative or not finite (the message names
            ``damping_scale`` and the value).
        """
        factor = check_nonnegative("damping_scale", factor)
        rail = self.rail if self.rail.loss_factor == 0.0 else replace(self.rail,
                                                                    loss_factor=self.rail.loss_factor * factor)
        return replace(
            self,
            rail=rail,
            support=tuple(
                replace(layer, damping=layer.damping * factor) if isinstance(layer, Spring) else layer
                for layer in self.support
            ),
        )

    def static_stiffness(self) -> float:
        """Series stiffness of the spring layers, ``k_eq = 1 / sum(1/kj)`` [N/m^2] ([N/m] per support if discrete)."""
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


def check_chain(support) -> tuple:
    """The support layers as a tuple if they form a valid chain, else an error naming ``support[i]``.

    Parameters
    ----------
    support : sequence of Spring or Mass
        Layers from the rail downward: ``Spring``, ``Mass``, ``Spring``, ..., ending in a spring.

    Returns
    -------
    tuple of Spring or Mass

    Raises
    ------
    ValueError
        For an empty chain, one that does not alternate or does not end in a spring
        (:class:`~symbogie.model.validate.InputTypeError` for a layer of another type).
    """
    try:
        layers = tuple(support)
    except TypeError:
        raise InputTypeError(f"support: expected a sequence of layers, got {support!r}") from None
    if not layers:
        raise ValueError("support: at least one layer is required, got []")
    for i, layer in enumerate(layers):
        if not isinstance(layer, (Spring, Mass)):
            raise InputTypeError(f"support[{i}]: expected a Spring or a Mass, got {layer!r}")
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
    return layers


def check_discrete_chain(layers, spacing: float) -> None:
    """ValueError if a layer of a discrete chain couples neighbouring points (a beam layer, Pasternak shear).

    Parameters
    ----------
    layers : tuple of Spring or Mass
        The chain (:func:`check_chain`).
    spacing : float
        ``d`` [m], for the message.

    Raises
    ------
    ValueError
        Naming ``support[i].shear_stiffness`` or ``support[i].bending_stiffness``.
    """
    for i, layer in enumerate(layers):
        if isinstance(layer, Spring) and layer.shear_stiffness != 0.0:
            raise ValueError(
                f"support[{i}].shear_stiffness: a Pasternak shear layer is continuous and cannot sit on discrete "
                f"supports (spacing = {spacing:g} m), got {layer.shear_stiffness!r}"
            )
        if isinstance(layer, Mass) and layer.bending_stiffness != 0.0:
            raise ValueError(
                f"support[{i}].bending_stiffness: a beam layer (a slab) is continuous and cannot sit on discrete "
                f"supports (spacing = {spacing:g} m), got {layer.bending_stiffness!r}"
            )


def _scaled_chain(layers, factor: float) -> tuple:
    """The chain with every stiffness, damping and mass multiplied by ``factor``."""
    return tuple(
        replace(layer, stiffness=layer.stiffness * factor, damping=layer.damping * factor)
        if isinstance(layer, Spring) else replace(layer, mass=layer.mass * factor)
        for layer in layers
    )


def getattr_path(obj, path: str):
    """The value at a dotted field path such as ``'support[2].stiffness'`` or ``'rail.mass'``.

    Parameters
    ----------
    obj : Track
        Where to look (``rail``, ``support[i]`` and their attributes).
    path : str
        The dotted path.

    Returns
    -------
    object
        The value.
    """
    for part in path.split("."):
        m = re.fullmatch(r"(\w+)\[(\d+)\]", part)
        obj = getattr(obj, m.group(1))[int(m.group(2))] if m else getattr(obj, part)
    return obj


def split_signature(signature: str) -> tuple[str, tuple[str, ...]]:
    """``'T-S-M-S'`` -> ``('T', ('S', 'M', 'S'))``; a bare topology ``'SMS'`` -> ``('EB', ('S', 'M', 'S'))``.

    Parameters
    ----------
    signature : str
        A :attr:`Track.signature`.

    Returns
    -------
    rail_code, layer_codes : str, tuple of str
        ``'EB'``, ``'EBN'``, ``'T'`` or ``'TN'``, and one code per layer.

    Raises
    ------
    ValueError
        If the signature has an unknown code.
    """
    if "-" in signature:
        rail, *layers = signature.split("-")
    else:
        rail, layers = "EB", list(signature)
    if rail not in ("EB", "EBN", "T", "TN") or not layers or any(c not in ("S", "SG", "M", "MB") for c in layers):
        raise ValueError(f"signature: expected e.g. 'SMS' or 'T-S-MB-SG', got {signature!r}")
    return rail, tuple(layers)


def parameter_symbols(signature: str) -> tuple[str, ...]:
    """Kernel argument names (after ``omega, V``) for a signature like ``'SMS'`` or ``'TN-SG-MB-S'``.

    Parameters
    ----------
    signature : str
        A :attr:`Track.signature` (a bare topology is a plain Euler-Bernoulli track).

    Returns
    -------
    tuple of str
        ``EI, m1`` [, ``kGA, rhoI``] [, ``N_a``], then per spring ``kj, cj``
        [, ``Gj``] and per mass layer ``mj`` [, ``EIj``].

    Raises
    ------
    ValueError
        If the signature has an unknown code.
    """
    rail, layers = split_signature(signature)
    names = ["EI", "m1"]
    if rail.startswith("T"):
        names += ["kGA", "rhoI"]
    if rail.endswith("N"):
        names.append("N_a")
    spring, node = 0, 1
    for code in layers:
        if code.startswith("S"):
            spring += 1
            names += [f"k{spring}", f"c{spring}"] + ([f"G{spring}"] if code == "SG" else [])
        else:
            node += 1
            names += [f"m{node}"] + ([f"EI{node}"] if code == "MB" else [])
    return tuple(names)
