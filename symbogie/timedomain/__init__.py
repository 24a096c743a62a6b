"""Time-domain simulation: the vehicle rolling over a finite stretch of track in the fixed frame.

A package apart from the floors: it imports only :mod:`symbogie.model` and never
the moving-frame residue path, so that it is an independent check of the
frequency domain (``symbogie.frf``, ``symbogie.deflection``). Needs scipy
(``pip install 'symbogie[timedomain]'``).

- :mod:`symbogie.timedomain.fem`: finite elements of the rail (Hermite cubic
  Euler-Bernoulli, Timoshenko) and of the support layers, damped end extensions;
- :mod:`symbogie.timedomain.vehicle`: the vehicle's matrices (free wheels, bogies, body);
- :mod:`symbogie.timedomain.excitation`: roughness, profiles and defects;
- :mod:`symbogie.timedomain.simulate`: Newmark / HHT-alpha with moving contacts,
  linear or Hertzian contact, the steady-state FRF estimate.
"""

from .excitation import Excitation, Harmonic, Profile, RailDip, RandomProfile, Smooth, WheelFlat
from .simulate import FRFEstimate, SimulationResult, frf_estimate, hertz_constant, simulate, static_deflection

__all__ = [
    "Excitation",
    "FRFEstimate",
    "Harmonic",
    "Profile",
    "RailDip",
    "RandomProfile",
    "SimulationResult",
    "Smooth",
    "WheelFlat",
    "frf_estimate",
    "hertz_constant",
    "simulate",
    "static_deflection",
]
