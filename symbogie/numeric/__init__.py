"""Floor 3, the numerics: generated kernels, polynomial roots and the residue-form receptance.

Imports NumPy and the model floor only; never SymPy at module level (a kernel
that is not shipped or cached is generated once by :mod:`symbogie.symbolic`,
imported lazily).
"""
