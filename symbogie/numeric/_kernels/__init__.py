"""Generated NumPy kernels, one module per support-chain topology.

The built-in chains ('S', 'SMS', 'SMSMS') are committed here; see
:mod:`symbogie.kernels` for how other chains are generated and cached.
This package never imports SymPy.
"""

#: Bumped whenever the generator's output changes; part of the cache key.
GENERATOR_VERSION = "1"

BUILTIN = {"S": "chain_S", "SMS": "chain_SMS", "SMSMS": "chain_SMSMS"}
