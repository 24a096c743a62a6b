"""symbogie: vertical dynamics of a bogie moving on a railway track.

The numeric package. It never imports SymPy (the derivation lives in
:mod:`symbogie.symbolic`), except once to generate the kernel of a new
support chain.
"""

from . import presets
from .bogie import FRF, deflection, frf
from .io import load_model, save_model
from .model import Model, Vehicle
from .receptance import receptance
from .resonance import DampingStudy, Resonances, damping_study, resonances
from .track import Mass, Rail, Spring, Track

__version__ = "0.1.0"

__all__ = [
    "FRF",
    "DampingStudy",
    "Mass",
    "Model",
    "Rail",
    "Resonances",
    "Spring",
    "Track",
    "Vehicle",
    "damping_study",
    "deflection",
    "frf",
    "load_model",
    "presets",
    "receptance",
    "resonances",
    "save_model",
]
