"""Finding the NumPy kernel of a support chain, generating it when needed.

Built-in chains (one layer ``'S'``, the paper's ``'SMS'``, three layers
``'SMSMS'``) have kernels committed in :mod:`symbogie.numeric._kernels`; loading them
imports NumPy only. Any other chain is generated on first use by
:mod:`symbogie.symbolic.codegen` (which imports SymPy, once) and cached as a
Python file under the cache directory, keyed by a hash of the chain's topology
and of the generator's version; later processes load the cached file without
SymPy.

The cache directory is ``$SYMBOGIE_CACHE_DIR`` if set, else
``$XDG_CACHE_HOME/symbogie`` or ``~/.cache/symbogie``.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import os
import tempfile
from functools import cache
from pathlib import Path
from types import ModuleType

from ._kernels import BUILTIN, GENERATOR_VERSION

__all__ = ["get_kernel", "cache_dir", "cache_key"]


def cache_dir() -> Path:
    """The directory where generated kernels of non-built-in chains are kept."""
    env = os.environ.get("SYMBOGIE_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "symbogie"


def cache_key(topology: str) -> str:
    """Hash of the chain topology and the generator version (16 hex digits).

    Parameters
    ----------
    topology : str
        Chain code such as ``'SMS'`` (:attr:`symbogie.Track.topology`).

    Returns
    -------
    str
        The first 16 hex digits of the SHA-256 of ``'<topology>|<GENERATOR_VERSION>'``;
        part of the cached kernel's file name, so a new generator version
        never loads a stale kernel.
    """
    return hashlib.sha256(f"{topology}|{GENERATOR_VERSION}".encode()).hexdigest()[:16]


def _load_file(path: Path, name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


@cache
def get_kernel(topology: str) -> ModuleType:
    """The kernel module for a chain topology such as ``'SMS'``.

    Parameters
    ----------
    topology : str
        ``'S'`` for springs and ``'M'`` for masses, from the rail downward
        (:attr:`symbogie.Track.topology`).

    Returns
    -------
    module
        With ``coefficients(omega, V, *parameters)``, ``ARGUMENTS``,
        ``DEGREE_P`` and ``DEGREE_N``.
    """
    if topology in BUILTIN:
        return importlib.import_module(f"symbogie.numeric._kernels.{BUILTIN[topology]}")
    key = cache_key(topology)
    path = cache_dir() / f"chain_{topology}_{key}.py"
    name = f"symbogie_kernel_{topology}_{key}"
    if path.exists():
        module = _load_file(path, name)
        if getattr(module, "GENERATOR_VERSION", None) == GENERATOR_VERSION and module.TOPOLOGY == topology:
            return module
    from ..symbolic.codegen import kernel_source  # imports SymPy: only for a new chain

    _write_atomic(path, kernel_source(topology))
    return _load_file(path, name)
