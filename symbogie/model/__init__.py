"""Floor 1, the model: the track and the vehicle as validated data, model files and presets.

Pure Python (no NumPy or SymPy at import). Everything above builds on these
dataclasses.
"""

from . import presets
from .io import load_model, save_model
from .track import Mass, Rail, Spring, Track
from .vehicle import Body, Bogie, Model, Vehicle

__all__ = [
    "Body",
    "Bogie",
    "Mass",
    "Model",
    "Rail",
    "Spring",
    "Track",
    "Vehicle",
    "load_model",
    "presets",
    "save_model",
]
