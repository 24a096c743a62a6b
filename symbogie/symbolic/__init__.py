"""The symbolic side of symbogie (SymPy): derivation and code generation.

Importing this package imports SymPy. The numeric package :mod:`symbogie`
never does, except to generate the kernel of a chain that has none yet.
"""

from .derivation import (  # noqa: F401
    Derivation,
    characteristic_polynomial,
    fixed_frame_equations,
    greens_function,
    moving_frame_equations,
    operator_matrix,
    rail_cofactor,
    symbols_for,
)
from .dispatch import derive  # noqa: F401
