"""Time-domain simulation: the vehicle rolling over a finite stretch of track in the fixed frame.

A package apart from the floors: it imports only :mod:`symbogie.model` and never
the moving-frame residue path, so that it is an independent check of the
frequency domain (``symbogie.frf``, ``symbogie.deflection``). Needs scipy
(``pip install 'symbogie[timedomain]'``).

- :mod:`symbogie.timedomain.fem`: finite elements of the rail (Hermite cubic
  Euler-Bernoulli, Timoshenko) and of the support layers, damped end extensions;
- :mod:`symbogie.timedomain.discrete`: the rail on discrete supports (point pads,
  sleepers as point masses, point ballast) at ``x' = j d``;
- :mod:`symbogie.timedomain.vehicle`: the vehicle's matrices (free wheels, bogies, body);
- :mod:`symbogie.timedomain.excitation`: roughness, profiles and defects;
- :mod:`symbogie.timedomain.simulate`: the run (inputs checked, mesh laid out, static
  state), :func:`simulate` and :func:`static_deflection`;
- :mod:`symbogie.timedomain.integrator`: Newmark / HHT-alpha with the moving contacts as a
  Schur complement, linear or Hertzian contact;
- :mod:`symbogie.timedomain.steady_state`: steady states fitted to runs, the FRF estimate
  (with its sidebands on discrete supports) and the sleeper-passing harmonics;
- :mod:`symbogie.timedomain.results`: the result types (time histories, estimates);
- :mod:`symbogie.timedomain.impact`: the P2 formula of Jenkins et al. (1974) and the
  lumped track it needs, for comparison with a simulated dipped joint.
"""

from .excitation import (
    STANDARD_SPECTRA,
    Excitation,
    Harmonic,
    Profile,
    RailDip,
    RandomProfile,
    Smooth,
    StandardPSD,
    WheelFlat,
    standard_psd,
)
from .impact import JENKINS_TYPICAL_TRACK, jenkins_p2, lumped_track
from .results import FRFEstimate, Sidebands, SimulationResult, SleeperPassingEstimate
from .simulate import hertz_constant, simulate, static_deflection
from .steady_state import frf_estimate, sleeper_passing_estimate

__all__ = [
    "JENKINS_TYPICAL_TRACK",
    "STANDARD_SPECTRA",
    "Excitation",
    "FRFEstimate",
    "Harmonic",
    "Profile",
    "RailDip",
    "RandomProfile",
    "Sidebands",
    "SimulationResult",
    "SleeperPassingEstimate",
    "Smooth",
    "StandardPSD",
    "WheelFlat",
    "frf_estimate",
    "hertz_constant",
    "jenkins_p2",
    "lumped_track",
    "simulate",
    "sleeper_passing_estimate",
    "standard_psd",
    "static_deflection",
]
