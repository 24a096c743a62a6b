"""Tracks on discrete supports (sleepers): the public face of the periodic analyses.

A :class:`symbogie.Track` with a ``spacing`` holds its support chain at ``x' = j d``; values per
support. Theory, definitions and checks: the docs' page on discrete supports (docs/periodic.md).

- :func:`receptance` -- the stationary receptance ``G(x, x0)`` (V = 0);
- :func:`dispersion` -- the free (Floquet) waves, stop bands, the pinned-pinned frequency;
- :func:`moving_receptance` -- a harmonic load moving over the supports: the amplitudes ``a_n``;
- :func:`frf` -- the vehicle's response to harmonic roughness, with its sidebands ``f + n V/d``;
- :func:`sleeper_passing` -- the parametric excitation of a smooth rail;
- :func:`resonances` -- refused, with the reason.
"""

from .analysis.periodic import (
    FloquetDispersion,
    MovingReceptance,
    PeriodicFRF,
    Sidebands,
    SleeperPassing,
    StationaryReceptance,
    dispersion,
    frf,
    moving_receptance,
    receptance,
    resonances,
    sleeper_passing,
)
from .analysis.periodic.moving import DEFAULT_RTOL, MAX_HARMONICS

__all__ = [
    "DEFAULT_RTOL",
    "FloquetDispersion",
    "MAX_HARMONICS",
    "MovingReceptance",
    "PeriodicFRF",
    "Sidebands",
    "SleeperPassing",
    "StationaryReceptance",
    "dispersion",
    "frf",
    "moving_receptance",
    "receptance",
    "resonances",
    "sleeper_passing",
]
