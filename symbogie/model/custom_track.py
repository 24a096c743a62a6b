"""A track variant of the user's own, as data: continuous equations, or a rail of its own on discrete supports.

:class:`CustomTrack` is what :func:`symbogie.symbolic.custom.custom_track` returns: the user's
fixed-frame equations as text (``source``, a SymPy ``srepr``), their parameter values and the
kernel key ``'U-<hash>'``. Without a ``spacing`` the equations hold the whole track (rail and
foundation, continuous; docs/variants.md, section "Variants of your own"). With a ``spacing``
``d`` [m] they hold the free rail only, and ``support`` is the spring/mass chain repeated at
``x' = j d`` with values per support, as in a :class:`~symbogie.model.track.Track` on discrete
supports (docs/periodic.md, section "A rail of your own"); :attr:`CustomTrack.rail` is then the
:class:`CustomRail` the periodic kernels take.

This module is pure Python (no SymPy, no NumPy at import).
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass, replace

from .track import Spring, check_chain, check_discrete_chain, parameter_symbols
from .validate import check_nonnegative, check_positive, check_real

__all__ = ["CustomTrack", "CustomRail"]


@dataclass(frozen=True)
class CustomRail:
    """The rail of a :class:`CustomTrack` on discrete supports, as the periodic kernels see it.

    Its wavenumber receptance ``ghat(k, w) = N(k^2, w) / D(k^2, w)`` is derived from the user's
    equations (docs/periodic.md, :eq:`eq-ghat`); damping is part of those equations, so there is no
    separate loss factor.

    Parameters
    ----------
    code : str
        The kernel key, the track's ``'U-<hash>'`` signature.
    source : str
        ``srepr`` of the rail's equations (the kernel is regenerated from it).
    bending_stiffness : float
        The value of the rail's first parameter: the kernel's first rail argument, the slot in
        which a built-in rail takes ``EI`` [N m^2] (the moving-load code replaces that slot by
        ``EI (1 + i eta sign w)``, which with ``loss_factor = 0`` leaves it unchanged).
    loss_factor : float, optional
        Always 0 [-] (damping is in the equations).
    """

    code: str
    source: str
    bending_stiffness: float
    loss_factor: float = 0.0
    kind = "custom"


@dataclass(frozen=True)
class CustomTrack:
    """A track variant of the user's own, as data: what the numerics need of it.

    Made by :func:`symbogie.symbolic.custom.custom_track` from fixed-frame
    equations written in SymPy; it stands wherever a :class:`~symbogie.model.track.Track` does
    in the receptance, the FRF, the dead-load deflection, the resonances and the
    damping study (continuous), or, with a ``spacing``, in the periodic analyses (receptance,
    dispersion, moving receptance, FRF with sidebands; docs/periodic.md). It holds no SymPy
    object: ``source`` is the SymPy ``srepr`` of the equations, so a new process regenerates
    the kernel if the cache lacks it.

    Parameters
    ----------
    name : str
        A label for messages and plots.
    signature : str
        ``'U-<16 hex digits>'``, a hash of ``source``: the kernel key.
    parameter_names : tuple of str
        The physical parameters in kernel argument order.
    values : tuple of float
        Their values, SI units, finite.
    damping_parameters : tuple of str
        Names among ``parameter_names`` that :meth:`with_damping_scaled` scales.
    source : str
        ``srepr`` of the equations (see :mod:`symbogie.symbolic.custom`).
    support : tuple of Spring or Mass, optional
        With ``spacing``: the chain at each support, values per support ([N/m], [N s/m], [kg]).
    spacing : float, optional
        ``d`` [m], > 0: the equations are the free rail's and ``support`` is repeated at
        ``x' = j d``. Default None: the equations hold the whole, continuous track.

    Raises
    ------
    ValueError
        For a bad signature or value, a ``support`` without ``spacing`` (or the reverse), or a
        chain that does not alternate, end in a spring, or couples neighbouring supports.
    """

    name: str
    signature: str
    parameter_names: tuple
    values: tuple
    damping_parameters: tuple = ()
    source: str = ""
    support: tuple = ()
    spacing: float | None = None

    def __post_init__(self) -> None:
        if not re.fullmatch(r"U-[0-9a-f]{16}", str(self.signature)):
            raise ValueError(f"signature: expected 'U-' and 16 hex digits, got {self.signature!r}")
        names = tuple(self.parameter_names)
        values = tuple(check_real(f"parameters.{n}", v) for n, v in zip(names, self.values, strict=True))
        for d in self.damping_parameters:
            if d not in names:
                raise ValueError(f"damping_parameters: {d!r} is not one of the parameters {list(names)}")
        object.__setattr__(self, "parameter_names", names)
        object.__setattr__(self, "values", values)
        object.__setattr__(self, "damping_parameters", tuple(self.damping_parameters))
        if self.spacing is None:
            if tuple(self.support):
                raise ValueError("support: a continuous variant of your own holds its support in its equations; "
                                 "a support chain needs a spacing (discrete supports), got spacing = None")
            object.__setattr__(self, "support", ())
            return
        object.__setattr__(self, "spacing", check_positive("spacing", self.spacing))
        layers = check_chain(self.support)
        check_discrete_chain(layers, self.spacing)
        object.__setattr__(self, "support", layers)

    @property
    def is_discrete(self) -> bool:
        """True for a rail of the user's own on discrete supports (:attr:`spacing` set)."""
        return self.spacing is not None

    def smeared(self):
        """Refused: a rail of the user's own has no continuous counterpart here.

        Raises
        ------
        ValueError
            Always, naming ``track.spacing``: the analyses of continuously supported tracks
            (deflection, critical speeds, ...) do not take it; write the continuous track as
            equations with the foundation (docs/variants.md), or use the periodic analyses
            (docs/periodic.md).
        """
        raise ValueError(
            f"track.spacing: {self.name!r} is a rail of your own on discrete supports (spacing = {self.spacing!r} m); "
            "it has no smeared continuous track: write the continuous track as equations with its foundation "
            "(custom_track without spacing, docs/variants.md), or use the periodic analyses (docs/periodic.md)")

    @property
    def topology(self) -> str:
        """The support chain's topology (``'SMS'``) on discrete supports, else the signature."""
        if self.spacing is None:
            return self.signature
        return "".join("S" if isinstance(layer, Spring) else "M" for layer in self.support)

    @property
    def rail(self) -> CustomRail:
        """The :class:`CustomRail` of a track on discrete supports (AttributeError if continuous)."""
        if self.spacing is None:
            raise AttributeError("rail: a continuous variant of your own has no separate rail")
        return CustomRail(code=self.signature, source=self.source, bending_stiffness=self.values[0])

    @property
    def springs(self) -> tuple:
        """The :class:`~symbogie.model.track.Spring` layers of the support chain (none if continuous)."""
        return tuple(layer for layer in self.support if isinstance(layer, Spring))

    @property
    def is_variant(self) -> bool:
        """Always True."""
        return True

    def _chain_fields(self) -> tuple:
        names = []
        for i, layer in enumerate(self.support):
            names += [f"support[{i}].stiffness", f"support[{i}].damping"] if isinstance(layer, Spring) else \
                [f"support[{i}].mass"]
        return tuple(names)

    def parameter_symbols(self) -> tuple[str, ...]:
        """The parameter names in kernel argument order (then the chain's ``k1, c1, m2, ...`` if discrete)."""
        if self.spacing is None:
            return self.parameter_names
        return self.parameter_names + parameter_symbols(self.topology)[2:]

    def parameter_values(self) -> tuple[float, ...]:
        """The parameter values in the order of :meth:`parameter_symbols`."""
        chain = []
        for layer in self.support:
            chain += [layer.stiffness, layer.damping] if isinstance(layer, Spring) else [layer.mass]
        return self.values + tuple(chain)

    def parameter_fields(self) -> tuple[str, ...]:
        """``parameters.<name>`` for each parameter (then ``support[i].stiffness``, ... if discrete)."""
        return tuple(f"parameters.{n}" for n in self.parameter_names) + self._chain_fields()

    def field_label(self, path: str) -> str:
        """The parameter's name for ``parameters.<name>``; a named layer's ``'pad stiffness'``.

        Parameters
        ----------
        path : str
            ``parameters.<name>`` or ``support[i].<field>``.

        Returns
        -------
        str
            ``<name>``, ``'<layer name> <field>'``, or the path itself.
        """
        if path.startswith("parameters."):
            return path.split(".", 1)[1]
        m = re.fullmatch(r"support\[(\d+)\]\.(\w+)", path)
        if m and int(m.group(1)) < len(self.support) and self.support[int(m.group(1))].name:
            return f"{self.support[int(m.group(1))].name} {m.group(2).replace('_', ' ')}"
        return path

    @property
    def undamped(self) -> bool:
        """True if every damping parameter (and every support spring's damping) is zero."""
        return (all(self.values[self.parameter_names.index(d)] == 0.0 for d in self.damping_parameters)
                and all(s.damping == 0.0 for s in self.springs))

    def with_values(self, **values) -> CustomTrack:
        """A copy with some parameter values changed.

        Parameters
        ----------
        **values : float
            New values by parameter name (SI units).

        Returns
        -------
        CustomTrack
            The copy.

        Raises
        ------
        ValueError
            For an unknown parameter name or a non-finite value.
        """
        new = list(self.values)
        for k, v in values.items():
            if k not in self.parameter_names:
                close = difflib.get_close_matches(k, self.parameter_names, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise ValueError(f"parameters.{k}: not a parameter of {self.name!r}{hint}")
            new[self.parameter_names.index(k)] = v
        return replace(self, values=tuple(new))

    def with_damping_scaled(self, factor: float) -> CustomTrack:
        """A copy with every damping parameter (and every support spring's damping) multiplied by ``factor``.

        Parameters
        ----------
        factor : float
            Scale [-], finite and >= 0.

        Returns
        -------
        CustomTrack
            The scaled copy.

        Raises
        ------
        ValueError
            If ``factor`` is negative or not finite.
        """
        factor = check_nonnegative("damping_scale", factor)
        out = self.with_values(**{d: self.values[self.parameter_names.index(d)] * factor
                                  for d in self.damping_parameters})
        if not self.support:
            return out
        return replace(out, support=tuple(replace(layer, damping=layer.damping * factor)
                                          if isinstance(layer, Spring) else layer for layer in self.support))

