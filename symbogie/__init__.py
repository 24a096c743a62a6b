"""symbogie: vertical dynamics of a bogie moving on a railway track.

The package is layered; each floor imports only the floors below it:

1. :mod:`symbogie.model` -- the track and vehicle as data, model files, presets;
2. :mod:`symbogie.symbolic` -- the SymPy derivation and the code generator;
3. :mod:`symbogie.numeric` -- generated NumPy kernels, roots, the receptance;
4. :mod:`symbogie.analysis` -- the coupled system, resonances, audit, references;
5. this module -- the public face (:func:`frf`, :func:`receptance`, ...; :mod:`symbogie.face` sends a track
   on discrete supports to :mod:`symbogie.periodic` or refuses it, docs/periodic.md);
6. :mod:`symbogie.app` -- command line, ``reproduce``, plotting, widgets.

:mod:`symbogie.config` (floor 0) holds the package's settings (:class:`options`, docs/options.md); every floor reads it.
:mod:`symbogie.results` (floor 0) is the base of every result (the one JSON encoding, ``to_dict()`` from
declared units, one plotting function per diagram); every result type is exported here.
The numeric floors never import SymPy at module level (a new support chain's
kernel is generated once, through a lazy import).
"""

from . import periodic as periodic  # symbogie.periodic after import symbogie
from .analysis.damping import DampingStudy, damping_study
from .analysis.dispersion import CriticalSpeeds, Dispersion, SpeedSweep, critical_speeds, speed_sweep
from .analysis.frf import FRF, Deflection, deflection
from .analysis.periodic import (
    FloquetDispersion,
    MovingReceptance,
    PeriodicFRF,
    Sidebands,
    SleeperPassing,
    StationaryReceptance,
)
from .analysis.resonance import Resonances
from .config import get_option, options
from .face import dispersion, frf, receptance, resonances
from .model import presets
from .model.io import load_model, save_model
from .model.track import Mass, Rail, Spring, Track
from .model.vehicle import Body, Bogie, Model, Vehicle
from .numeric.results import Poles, Receptance

__version__ = "0.2.0"

__all__ = [
    "Body",
    "Bogie",
    "CriticalSpeeds",
    "Dispersion",
    "FRF",
    "FloquetDispersion",
    "DampingStudy",
    "Deflection",
    "Mass",
    "Model",
    "MovingReceptance",
    "PeriodicFRF",
    "Poles",
    "Rail",
    "Receptance",
    "Resonances",
    "Sidebands",
    "SleeperPassing",
    "SpeedSweep",
    "Spring",
    "StationaryReceptance",
    "Track",
    "Vehicle",
    "critical_speeds",
    "damping_study",
    "deflection",
    "dispersion",
    "frf",
    "get_option",
    "load_model",
    "options",
    "presets",
    "receptance",
    "resonances",
    "save_model",
    "speed_sweep",
]
