"""Generated NumPy kernels, one module per support-chain topology.

The built-in chains ('S', 'SMS', 'SMSMS') are committed here (rewrite them with
``python -m symbogie.numeric.kernels``); see :mod:`symbogie.numeric.kernels` for
how other chains and variants are generated and cached.
This package never imports SymPy.
"""

#: Bumped whenever the generator's output changes; part of the cache key.
GENERATOR_VERSION = "2"

BUILTIN = {"S": "chain_S", "SMS": "chain_SMS", "SMSMS": "chain_SMSMS"}
