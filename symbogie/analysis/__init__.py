"""Floor 4, the analyses: the coupled wheel-track system, resonances, the audit, references.

Builds on :mod:`symbogie.numeric` and :mod:`symbogie.model`.
"""
