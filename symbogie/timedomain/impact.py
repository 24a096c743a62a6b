r"""Closed-form estimates of the impact forces at a dipped joint (P2, Jenkins et al. 1974).

The classic dipped-joint forces (Jenkins, Stephenson, Clayton, Morland & Lyon,
*The effect of track and vehicle parameters on wheel/rail vertical dynamic
forces*, Railway Engineering Journal 3(1), 1974): a wheel of unsprung mass
``Mu`` rolling at ``V`` over a joint whose two ramps meet at a total angle
``2 alpha`` must change its vertical velocity by ``2 alpha V``. The P1 force
(a fraction of a millisecond) shares that change between the wheel and the
local track mass; the P2 force is the following quarter period of the wheel
and the track mass ``Mt`` moving together on the track's stiffness ``Kt`` and
damping ``Ct``:

.. math::

    P_2 = Q + 2\alpha V \sqrt{\frac{M_u}{M_u + M_t}}
          \left[1 - \frac{\pi C_t}{4\sqrt{K_t (M_u + M_t)}}\right] \sqrt{K_t M_u}.

Derivation (which says what the formula is): momentum shared at the kink gives the
track the velocity ``v0 = 2 alpha V Mu / (Mu + Mt)``; the mass ``Mu + Mt`` on ``Kt``
reaches ``x = v0 / omega``, ``omega = sqrt(Kt / (Mu + Mt))``, a quarter period later,
and ``Kt x`` is the bracket-free term; the bracket is ``exp(-zeta pi / 2)`` to first
order in ``zeta = Ct / (2 sqrt(Kt (Mu + Mt)))``. ``Kt x`` is the force in the track
spring; the wheel/rail force at that moment is ``Mu / (Mu + Mt)`` of it (the rest
accelerates ``Mt``), and the formula assumes a rigid contact (``kH >> Kt``).

:func:`lumped_track` gives ``Kt``, ``Mt``, ``Ct`` of a rail on one spring layer from
the low-frequency expansion of the closed-form point receptance of a beam on a
Winkler foundation (docs/theory.md, :eq:`eq-hetenyi`), so that the formula can be set against
:func:`~symbogie.timedomain.simulate.simulate` on the same track.
"""

from __future__ import annotations

import math
import numbers

from ..model.track import Mass, Track
from ..model.validate import InputTypeError, check_type

__all__ = ["jenkins_p2", "lumped_track", "JENKINS_TYPICAL_TRACK"]

#: Effective track parameters usually quoted with the P2 formula for British Rail track with concrete
#: sleepers (``Mt`` [kg], ``Kt`` [N/m], ``Ct`` [N s/m]); see the docs for their provenance.
JENKINS_TYPICAL_TRACK = {"track_mass": 245.0, "track_stiffness": 150e6, "track_damping": 55.4e3}


def _positive(name: str, value, allow_zero: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputTypeError(f"{name}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise ValueError(f"{name}: must be finite and {'>= 0' if allow_zero else '> 0'}, got {value!r}")
    return v


def jenkins_p2(static_load: float, joint_angle: float, speed: float, unsprung_mass: float, track_mass: float,
               track_stiffness: float, track_damping: float) -> float:
    r"""The P2 force [N] at a dipped joint by the formula of Jenkins et al. (1974).

    ``P2 = Q + 2 alpha V sqrt(Mu / (Mu + Mt)) [1 - pi Ct / (4 sqrt(Kt (Mu + Mt)))] sqrt(Kt Mu)``
    (module docstring: what it assumes and what it neglects).

    Parameters
    ----------
    static_load : float
        ``Q`` [N], >= 0.
    joint_angle : float
        Total dip angle ``2 alpha`` [rad], >= 0 (the sum of the two ramp slopes; a
        :class:`~symbogie.timedomain.excitation.RailDip` ``shape='joint'`` of depth ``d``
        and length ``l`` has ``4 d / l``).
    speed : float
        ``V`` [m/s], >= 0.
    unsprung_mass : float
        ``Mu`` [kg], > 0.
    track_mass : float
        Effective track mass ``Mt`` [kg], >= 0.
    track_stiffness : float
        Effective track stiffness ``Kt`` [N/m], > 0.
    track_damping : float
        Effective track damping ``Ct`` [N s/m], >= 0.

    Returns
    -------
    float
        ``P2`` [N], positive in compression.

    Raises
    ------
    ValueError
        For a value out of range (the message names it); :class:`InputTypeError` for a non-number.
    """
    Q = _positive("static_load", static_load, allow_zero=True)
    a2 = _positive("joint_angle", joint_angle, allow_zero=True)
    V = _positive("speed", speed, allow_zero=True)
    Mu = _positive("unsprung_mass", unsprung_mass)
    Mt = _positive("track_mass", track_mass, allow_zero=True)
    Kt = _positive("track_stiffness", track_stiffness)
    Ct = _positive("track_damping", track_damping, allow_zero=True)
    damping = 1.0 - math.pi * Ct / (4.0 * math.sqrt(Kt * (Mu + Mt)))
    return Q + a2 * V * math.sqrt(Mu / (Mu + Mt)) * damping * math.sqrt(Kt * Mu)


def lumped_track(track: Track) -> dict:
    r"""Effective ``Kt``, ``Mt``, ``Ct`` at the load point of a rail on one spring layer (Winkler).

    The point receptance of an infinite Euler-Bernoulli rail on springs ``k``,
    dampers ``c`` and with mass ``m`` per length is
    ``1/alpha = 8 EI beta_w^3``, ``beta_w^4 = (k + i w c - m w^2) / (4 EI)``
    (docs/theory.md, :eq:`eq-hetenyi`, at ``w = 0``). To first order in ``(i w c - m w^2)/k``,
    ``1/alpha = Kt (1 + 3/4 (i w c - m w^2)/k) = Kt - w^2 Mt + i w Ct`` with

    ``Kt = 2 k / beta``, ``Mt = 3 m / (2 beta)``, ``Ct = 3 c / (2 beta)``, ``beta = (k / (4 EI))^(1/4)``.

    The next term is of relative size ``(3/32) (m w^2 / k)^2``: 3e-4 at the P2
    frequency of the paper's rail on its pad.

    Parameters
    ----------
    track : Track
        An Euler-Bernoulli rail on one spring layer over rigid ground (``presets.one_layer()``),
        no axial force, no Pasternak shear.

    Returns
    -------
    dict
        ``track_stiffness`` [N/m], ``track_mass`` [kg], ``track_damping`` [N s/m], ``beta`` [1/m].

    Raises
    ------
    ValueError
        If the track is not a plain rail on one spring layer.
    """
    check_type("track", track, Track, "a Track")
    rail = track.rail
    if len(track.support) != 1 or isinstance(track.support[0], Mass):
        raise ValueError(f"track: lumped_track needs a rail on one spring layer over rigid ground, got "
                         f"{len(track.support)} layer(s)")
    spring = track.support[0]
    if getattr(rail, "kind", "euler-bernoulli") != "euler-bernoulli" or getattr(rail, "axial_force", 0.0) \
            or getattr(spring, "shear_stiffness", 0.0):
        raise ValueError("track: lumped_track is the Winkler closed form: an Euler-Bernoulli rail without axial "
                         "force on springs without shear stiffness")
    EI, m, k, c = rail.bending_stiffness, rail.mass, spring.stiffness, spring.damping
    beta = (k / (4.0 * EI)) ** 0.25
    return {"track_stiffness": 2.0 * k / beta, "track_mass": 1.5 * m / beta, "track_damping": 1.5 * c / beta,
            "beta": beta}
