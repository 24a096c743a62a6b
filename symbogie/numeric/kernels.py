"""Finding the NumPy kernel of a support chain or variant, generating it when needed.

Built-in chains (one layer ``'S'``, the paper's ``'SMS'``, three layers
``'SMSMS'``) have kernels committed in :mod:`symbogie.numeric._kernels`; loading them
imports NumPy only. Any other chain or variant (``'T-S-M-S'``, a user's
``'U-...'``) is generated on first use by :mod:`symbogie.symbolic.codegen`
(which imports SymPy, once) and cached as a Python file under the cache
directory, keyed by a hash of the variant's signature and of the generator's
version; later processes load the cached file without SymPy.

``python -m symbogie.numeric.kernels`` rewrites the committed kernels.

The cache directory is ``$SYMBOGIE_CACHE_DIR`` if set, else
``$XDG_CACHE_HOME/symbogie`` or ``~/.cache/symbogie``.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import os
import tempfile
import threading
from functools import cache
from pathlib import Path
from types import ModuleType

from ..model.validate import check_continuous
from ._kernels import BUILTIN, GENERATOR_VERSION

__all__ = ["get_kernel", "kernel_for", "cache_dir", "cache_key", "builtin_path", "regenerate_builtin"]


def cache_dir() -> Path:
    """The directory where generated kernels of non-built-in chains are kept."""
    env = os.environ.get("SYMBOGIE_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "symbogie"


def cache_key(topology: str) -> str:
    """Hash of the variant's signature and the generator version (16 hex digits).

    Parameters
    ----------
    topology : str
        The signature, such as ``'SMS'`` or ``'T-S-M-S'`` (:attr:`symbogie.Track.signature`).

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


#: Held while a kernel is looked up, loaded or generated: the pieces of a split scan run on two
#: threads, and both may ask for a kernel that is not loaded yet (generated once, not twice).
_KERNEL_LOCK = threading.RLock()


def get_kernel(topology: str, source: str | None = None) -> ModuleType:
    """The kernel module for a signature such as ``'SMS'`` or ``'T-S-M-S'``.

    Parameters
    ----------
    topology : str
        The variant's signature (:attr:`symbogie.Track.signature`): ``'S'`` for
        springs and ``'M'`` for masses, from the rail downward, for a plain
        chain; codes joined by ``-`` for a variant; ``'U-<hash>'`` for a user's.
    source : str, optional
        For a user's variant (``'U-...'``): the ``srepr`` of its equations
        (:attr:`symbogie.model.custom_track.CustomTrack.source`), used when the cache
        lacks the kernel.

    Returns
    -------
    module
        With ``coefficients(omega, V, *parameters)``, ``ARGUMENTS``,
        ``DEGREE_P``, ``DEGREE_N`` and ``DEGREE_P_STATIC``.

    Raises
    ------
    ValueError
        If a user's kernel is not cached and no ``source`` is given.
    """
    with _KERNEL_LOCK:
        return _kernel(topology, source)


@cache
def _kernel(topology: str, source: str | None) -> ModuleType:
    """:func:`get_kernel`, cached (called under its lock)."""
    if topology in BUILTIN:
        return importlib.import_module(f"symbogie.numeric._kernels.{BUILTIN[topology]}")
    key = cache_key(topology)
    path = cache_dir() / f"chain_{topology}_{key}.py"
    name = f"symbogie_kernel_{topology.replace('-', '_')}_{key}"
    if path.exists():
        module = _load_file(path, name)
        if getattr(module, "GENERATOR_VERSION", None) == GENERATOR_VERSION and module.TOPOLOGY == topology:
            return module
    if topology.startswith("U-"):
        if not source:
            raise ValueError(f"signature: no cached kernel for the user variant {topology!r} and no source given")
        from ..symbolic.spec import spec_from_source  # imports SymPy: only for a new variant

        chain = spec_from_source(source)
    else:
        chain = topology
    from ..symbolic.codegen import kernel_source  # imports SymPy: only for a new chain

    _write_atomic(path, kernel_source(chain, GENERATOR_VERSION))
    return _load_file(path, name)


get_kernel.cache_clear = _kernel.cache_clear  # as with functools.cache


def kernel_for(track) -> ModuleType:
    """The kernel of a :class:`~symbogie.model.track.Track` or a :class:`~symbogie.model.custom_track.CustomTrack`.

    Parameters
    ----------
    track : Track or CustomTrack
        The track.

    Returns
    -------
    module
        As :func:`get_kernel`.

    Raises
    ------
    ValueError
        For a track on discrete supports (its per-support values have no continuous
        kernel: see :mod:`symbogie.periodic`), or a rail with a loss factor (defined at
        fixed-frame frequencies, which a moving-frame kernel does not have).
    """
    check_continuous(track)
    rail = getattr(track, "rail", None)
    if rail is not None and rail.loss_factor != 0.0:
        raise ValueError(
            f"rail.loss_factor: a rail loss factor is defined for tracks on discrete supports only, "
            f"got {rail.loss_factor!r} on a continuous track"
        )
    return get_kernel(track.signature, getattr(track, "source", None))


def builtin_path(topology: str) -> Path:
    """Path of the committed kernel module of a built-in chain.

    Parameters
    ----------
    topology : str
        A key of ``BUILTIN`` (``'S'``, ``'SMS'``, ``'SMSMS'``).

    Returns
    -------
    pathlib.Path
        ``symbogie/numeric/_kernels/chain_<topology>.py``.
    """
    return Path(__file__).resolve().parent / "_kernels" / f"{BUILTIN[topology]}.py"


def regenerate_builtin() -> None:
    """Rewrite the committed kernels of the built-in chains (imports SymPy)."""
    from ..symbolic.codegen import kernel_source

    for topology in BUILTIN:
        builtin_path(topology).write_text(kernel_source(topology, GENERATOR_VERSION), encoding="utf-8")


if __name__ == "__main__":  # python -m symbogie.numeric.kernels
    regenerate_builtin()
