"""Named parameter sets.

:func:`mazilu_gheti` is the parameter set printed in the paper (docs/theory.md,
:ref:`theory-parameters`), unchanged: nothing in symbogie is tuned to the paper's printed
resonance frequencies.
"""

from __future__ import annotations

from .track import Mass, Rail, Spring, Track
from .vehicle import Body, Bogie, Model, Vehicle

__all__ = [
    "mazilu_gheti",
    "mazilu_gheti_track",
    "thompson_track",
    "one_layer",
    "three_layer",
    "timoshenko_track",
    "slab_track",
    "mazilu_gheti_bogie_body",
    "ballasted_sleepers_track",
    "ballasted_sleepers",
]


def mazilu_gheti_track() -> Track:
    """The paper's track: rail on railpad, sleeper layer, ballast.

    EI = 6.42e6 N m^2, m1 = 60 kg/m, k1 = 400e6 N/m^2, c1 = 92.95e3 N s/m^2,
    m2 = 129 kg/m, k2 = 400e6 N/m^2, c2 = 92.95e3 N s/m^2.
    """
    return Track(
        Rail(bending_stiffness=6.42e6, mass=60.0),
        (
            Spring(stiffness=400e6, damping=92.95e3, name="pad"),
            Mass(mass=129.0, name="sleepers"),
            Spring(stiffness=400e6, damping=92.95e3, name="ballast"),
        ),
    )


def mazilu_gheti(speed: float = 60.0) -> Model:
    """The paper's three-axle bogie on its track, as printed.

    M = 1000 kg, a12 = 2.10 m, a23 = 2.25 m, Q0 = 100 kN, kH = 1.5 GN/m,
    V = 60 m/s (default); track as :func:`mazilu_gheti_track` (docs/theory.md,
    :ref:`theory-parameters`).

    Parameters
    ----------
    speed : float, optional
        Vehicle speed ``V`` [m/s], finite. Default 60 (the paper's value).

    Returns
    -------
    Model
        The bogie (three wheels, leading first) on the paper's track.

    Raises
    ------
    ValueError
        If ``speed`` is not a finite real number.
    """
    return Model(
        mazilu_gheti_track(),
        Vehicle(speed=speed, wheel_mass=1000.0, axle_spacing=(2.10, 2.25), static_load=100e3, contact_stiffness=1.5e9),
    )


def thompson_track() -> Track:
    """Ballasted track of Thompson, *Railway Noise and Vibration* (2nd ed.), sec. 3.2-3.3.

    EI = 6.38043e6 N m^2, m1 = 60.2 kg/m, k1 = 300e6 N/m^2, c1 = 3e4 N s/m^2,
    m2 = 250 kg/m, k2 = 100e6 N/m^2, c2 = 8e4 N s/m^2.
    """
    return Track(
        Rail(6.38043e6, 60.2),
        (Spring(300e6, 3e4, name="pad"), Mass(250.0, name="sleepers"), Spring(100e6, 8e4, name="ballast")),
    )


def one_layer() -> Track:
    """The paper's rail on its railpad over rigid ground (one layer)."""
    t = mazilu_gheti_track()
    return Track(t.rail, (t.support[0],))


def three_layer() -> Track:
    """A three-layer track: railpad, sleepers, ballast, ballast mass, subgrade.

    Paper values for the upper layers; ballast mass 400 kg/m, subgrade
    80e6 N/m^2 with 60e3 N s/m^2 (illustrative values).
    """
    t = mazilu_gheti_track()
    return Track(t.rail, t.support + (Mass(400.0, name="ballast mass"), Spring(80e6, 60e3, name="subgrade")))


def timoshenko_track() -> Track:
    """The paper's track under a Timoshenko rail (shear and rotary inertia of a UIC60-like rail).

    ``kGA = 2.5e8`` N (kappa ~ 0.4, G = 81 GPa, A = 7.7e-3 m^2), ``rhoI = 0.24``
    kg m (7850 kg/m^3 x 3.06e-5 m^4); the rest as :func:`mazilu_gheti_track`
    (docs/model-file.md, :ref:`model-file-examples`).
    """
    t = mazilu_gheti_track()
    r = t.rail
    return Track(
        Rail(r.bending_stiffness, r.mass, kind="timoshenko", shear_stiffness=2.5e8, rotary_inertia=0.24), t.support
    )


def slab_track() -> Track:
    """Slab track: rail, pad, a concrete slab (a beam layer), subgrade (illustrative values).

    Pad 300e6 N/m^2 with 3e4 N s/m^2; slab 1300 kg/m with ``EI = 2.2e8`` N m^2
    per rail; subgrade 100e6 N/m^2 with 6e4 N s/m^2 (docs/model-file.md, :ref:`model-file-examples`).
    """
    return Track(
        Rail(6.42e6, 60.0),
        (
            Spring(300e6, 3e4, name="pad"),
            Mass(1300.0, bending_stiffness=2.2e8, name="slab"),
            Spring(100e6, 6e4, name="subgrade"),
        ),
    )


def mazilu_gheti_bogie_body(speed: float = 60.0) -> Model:
    """Two of the paper's three-axle bogies with frames, primary suspension and a car body, on the paper's track.

    Wheels as in the paper (M = 1000 kg, a12 = 2.10 m, a23 = 2.25 m, Q0 =
    100 kN, kH = 1.5 GN/m), a second bogie 10 m behind the first (six wheels).
    Each bogie (wheels 0-2 and 3-5): frame ``M_b = 3000`` kg, ``J_b = 4000`` kg
    m^2, primary ``k_p = 1.5e6`` N/m and ``c_p = 2.0e4`` N s/m per wheel; body
    ``M_c = 38e3`` kg, ``J_c = 1.9e6`` kg m^2, secondary ``k_s = 0.55e6`` N/m and
    ``c_s = 3.0e4`` N s/m per bogie (illustrative values; docs/model-file.md, :ref:`model-file-vehicle`).

    Parameters
    ----------
    speed : float, optional
        Vehicle speed ``V`` [m/s], finite. Default 60.

    Returns
    -------
    Model
        The vehicle on :func:`mazilu_gheti_track`.

    Raises
    ------
    ValueError
        If ``speed`` is not a finite real number.
    """
    bogies = tuple(
        Bogie(wheels=w, frame_mass=3000.0, frame_pitch_inertia=4000.0, primary_stiffness=1.5e6, primary_damping=2.0e4)
        for w in ((0, 1, 2), (3, 4, 5))
    )
    body = Body(mass=38e3, pitch_inertia=1.9e6, secondary_stiffness=0.55e6, secondary_damping=3.0e4)
    return Model(
        mazilu_gheti_track(),
        Vehicle(
            speed=speed,
            wheel_mass=1000.0,
            axle_spacing=(2.10, 2.25, 10.0, 2.10, 2.25),
            static_load=100e3,
            contact_stiffness=1.5e9,
            bogies=bogies,
            body=body,
        ),
    )


def ballasted_sleepers_track() -> Track:
    """A ballasted track on sleepers every 0.6 m: UIC60 Timoshenko rail, pad, half sleeper, ballast (per support).

    Typical values of the literature for one rail (D.J. Thompson, *Railway Noise
    and Vibration*, Elsevier 2009, ch. 3; the same per-metre support as
    :func:`thompson_track`, held at discrete supports):

    - rail UIC60: ``EI = 6.38043e6`` N m^2, ``m1 = 60.2`` kg/m, Timoshenko
      ``kGA = 2.485e8`` N (kappa 0.4, G = 81 GPa, A = 7.67e-3 m^2),
      ``rhoI = 0.2385`` kg m (7850 kg/m^3 x 3.038e-5 m^4), loss factor 0.02;
    - spacing ``d = 0.6`` m;
    - pad ``k_p = 180e6`` N/m, ``c_p = 18e3`` N s/m; half sleeper ``m_s = 150`` kg;
      ballast ``k_b = 60e6`` N/m, ``c_b = 48e3`` N s/m (per support: the
      per-metre values of :func:`thompson_track` times 0.6 m).
    """
    rail = Rail(6.38043e6, 60.2, kind="timoshenko", shear_stiffness=2.485e8, rotary_inertia=0.2385,
                loss_factor=0.02)
    return Track(
        rail,
        (Spring(180e6, 18e3, name="pad"), Mass(150.0, name="sleeper"), Spring(60e6, 48e3, name="ballast")),
        spacing=0.6,
    )


def ballasted_sleepers(speed: float = 60.0) -> Model:
    """The paper's three-axle bogie on :func:`ballasted_sleepers_track` (sleepers every 0.6 m).

    Parameters
    ----------
    speed : float, optional
        Vehicle speed ``V`` [m/s], finite. Default 60.

    Returns
    -------
    Model
        The paper's bogie (``M = 1000`` kg, ``a12 = 2.10`` m, ``a23 = 2.25`` m,
        ``Q0 = 100`` kN, ``kH = 1.5`` GN/m) on the discretely supported track.

    Raises
    ------
    ValueError
        If ``speed`` is not a finite real number.
    """
    return Model(ballasted_sleepers_track(), mazilu_gheti(speed).vehicle)
