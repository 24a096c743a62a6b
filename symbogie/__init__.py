"""symbogie: vertical dynamics of a bogie moving on a railway track.

The numeric package. It never imports SymPy (the derivation lives in
:mod:`symbogie.symbolic`), except once to generate the kernel of a new
support chain.
"""

from . import presets  # noqa: F401
from .model import Model, Vehicle  # noqa: F401
from .receptance import receptance  # noqa: F401
from .track import Mass, Rail, Spring, Track  # noqa: F401

__version__ = "0.1.0"

__all__ = ["Mass", "Model", "Rail", "Spring", "Track", "Vehicle", "presets", "receptance"]
from .bogie import FRF, deflection, frf  # noqa: E402,F401

__all__ += ["FRF", "deflection", "frf"]
