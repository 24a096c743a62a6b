"""A rail on discrete supports (sleepers): stationary and moving receptances, free waves, the vehicle.

The periodic track of docs/periodic.md. Modules: :mod:`.results` (the result objects),
:mod:`.stationary` (the stationary receptance and the Floquet waves), :mod:`.moving` (a moving
harmonic load), :mod:`.harmonic_balance` (the vehicle: FRF with sidebands, sleeper passing).
"""

from .harmonic_balance import frf, resonances, sleeper_passing
from .moving import moving_receptance
from .results import FloquetDispersion, MovingReceptance, PeriodicFRF, Sidebands, SleeperPassing, StationaryReceptance
from .stationary import dispersion, receptance

__all__ = [
    "FloquetDispersion",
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
