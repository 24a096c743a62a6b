"""The result store: one Zarr group, read with ``xarray.open_zarr``.

Layout (``dims`` = one dimension per grid axis, or ``sample``)::

    <axis dim> (<axis dim>)            grid values of a varied parameter; attrs units, long_name, parameter
    sample (sample), <param> (sample)  sampled studies: the sample index and each parameter's values
    frequency (frequency) [Hz]         wheel (wheel) 1..n, leading wheel first
    contact_force (*dims, frequency, wheel)  complex128 [N/m]
    wheel_displacement, rail_displacement    the same, [m/m] (quantities ``wheel`` and ``rail``)
    undamped_resonances (*dims, mode)  float64 [Hz], NaN-padded to the largest count
    resonances (*dims, damped_mode)    float64 [Hz], NaN-padded to the largest count
    peak_deflection (*dims)            float64 [m]
    error, warning (*dims)             text, "" when none; a failed model has NaN values and its error
    chunk_record (chunk, record)       the completion record: done, largest undamped and damped
                                       resonance count, failed models, per chunk

FRFs are stored as complex numbers (Zarr format 3 ``complex128``), not as
real/imaginary pairs. The store's chunks are the chunks of work: chunk ``c``
of the study (:meth:`~symbogie.sweep.study.Study.region`) is exactly one Zarr
chunk of every array, so chunks never share a file.

Writing is all-or-nothing per chunk: the arrays of a chunk are written first
(each Zarr chunk file atomically, by a temporary file and a rename), its row
of ``chunk_record`` last; a chunk without its record row counts as not done
and is computed again. The group's attribute ``symbogie_sweep`` holds the
study's hash and canonical text: :func:`open_store` refuses to resume into a
store of another study. A new store is built under a temporary name and
renamed into place, so a failed start leaves nothing behind.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
import warnings
from pathlib import Path

import numpy as np

from .study import FRF_QUANTITIES, QUANTITIES, RESONANCE_QUANTITIES, Study

__all__ = ["open_store", "Store", "FORMAT", "RECORD_FIELDS", "VARIABLES", "require_zarr"]

#: Store format version (in the group attribute ``symbogie_sweep``).
FORMAT = 1
#: Columns of ``chunk_record``.
RECORD_FIELDS = ("done", "undamped_resonances", "resonances", "failed")
#: Name of each quantity's variable in the store (``wheel`` is also the wheel dimension).
VARIABLES = {q: {"wheel": "wheel_displacement", "rail": "rail_displacement"}.get(q, q) for q in QUANTITIES}
#: Chunk length of the sampled coordinates (written once, at creation) [models].
COORD_CHUNK = 1 << 18
_MODE_DIM = {"undamped_resonances": "mode", "resonances": "damped_mode"}
_LONG = {
    "contact_force": "dynamic contact force per unit roughness amplitude, positive in compression",
    "wheel": "wheel displacement per unit roughness amplitude, positive downward",
    "rail": "rail displacement under the wheel per unit roughness amplitude, positive downward",
    "undamped_resonances": "resonance frequencies of the undamped coupled system",
    "resonances": "resonance frequencies of the damped coupled system",
    "peak_deflection": "largest dead-load rail deflection, positive downward",
}


def require_zarr():
    """Import :mod:`zarr`, or say which extra to install.

    Returns
    -------
    module
        :mod:`zarr`.

    Raises
    ------
    ImportError
        ``"symbogie sweep needs the optional extra 'sweep': pip install 'symbogie[sweep]'"``.
    """
    try:
        import zarr
    except ImportError as exc:
        raise ImportError(
            f"symbogie sweep needs the optional extra 'sweep' (missing: {exc.name}): pip install 'symbogie[sweep]'"
        ) from None
    return zarr


@contextlib.contextmanager
def _quiet():
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*[Cc]onsolidated metadata.*")
        warnings.filterwarnings("ignore", message=".*StringDType.*")
        warnings.filterwarnings("ignore", message=".*string.*dtype.*")
        yield


def _capacity(study: Study) -> int:
    return max(8, 4 * study.n_wheels)


def _create(path: Path, study: Study) -> None:
    zarr = require_zarr()
    g = zarr.open_group(str(path), mode="w", zarr_format=3)
    dims = study.dims
    chunks = study.chunk_shape
    n_f = 0 if study.frequency_hz is None else study.frequency_hz.size
    coords = []

    def array(name, data=None, *, shape=None, dtype="float64", chunk=None, dim_names, fill=np.nan, attrs=None,
              compress=True):
        if data is not None:
            data = np.asarray(data)
            shape, dtype = data.shape, data.dtype
        extra = {} if compress else {"compressors": None}
        a = g.create_array(
            name, shape=shape, dtype=dtype, chunks=chunk or shape, fill_value=fill, dimension_names=dim_names, **extra
        )
        if data is not None and data.size:
            a[...] = data
        if attrs:
            a.attrs.update(attrs)
        return a

    if study.is_grid:
        for axis in study.axes:
            p = axis.parameter
            array(axis.dim, axis.values, dim_names=(axis.dim,),
                  attrs={"units": p.units, "long_name": p.long_name, "parameter": p.path, "key": p.key})
    else:
        coord_chunk = (min(study.n_samples, COORD_CHUNK),)  # written once: big chunks, few files
        array("sample", np.arange(study.n_samples, dtype="int64"), chunk=coord_chunk, dim_names=("sample",), fill=-1,
              attrs={"long_name": f"model index of the {study.method} sample (seed {study.seed})"})
        for j, d in enumerate(study.sampling):
            p = d.parameter
            array(d.dim, study.samples[:, j], chunk=coord_chunk, dim_names=("sample",),
                  attrs={"units": p.units, "long_name": p.long_name, "parameter": p.path, "key": p.key,
                         "distribution": d.kind, "distribution_args": list(map(float, d.args))})
            coords.append(d.dim)
    if n_f:
        array("frequency", study.frequency_hz, dim_names=("frequency",),
              attrs={"units": "Hz", "long_name": "frequency"})
    array("wheel", np.arange(1, study.n_wheels + 1, dtype="int64"), dim_names=("wheel",), fill=0,
          attrs={"long_name": "wheel number, leading wheel first"})
    extra = {"coordinates": " ".join(coords)} if coords else {}
    for q in study.quantities:
        attrs = {"units": QUANTITIES[q], "long_name": _LONG[q], **extra}
        if q in FRF_QUANTITIES:
            array(VARIABLES[q], shape=study.shape + (n_f, study.n_wheels), dtype="complex128",
                  chunk=chunks + (n_f, study.n_wheels), dim_names=dims + ("frequency", "wheel"),
                  fill=complex(np.nan, np.nan), attrs=attrs, compress=False)  # FRFs barely compress
        elif q in RESONANCE_QUANTITIES:
            k = _capacity(study)
            array(q, shape=study.shape + (k,), chunk=chunks + (k,), dim_names=dims + (_MODE_DIM[q],),
                  attrs={**attrs, "padding": "NaN after the last resonance of a model"})
        else:
            array(q, shape=study.shape, chunk=chunks, dim_names=dims, attrs=attrs)
    for name, what in (("error", "error of a failed model"), ("warning", "warnings of a model")):
        array(name, shape=study.shape, dtype=str, chunk=chunks, dim_names=dims, fill="",
              attrs={"long_name": what + ' ("" when none)', **extra})
    array("chunk_record", shape=(study.n_chunks, len(RECORD_FIELDS)), dtype="int64", chunk=(1, len(RECORD_FIELDS)),
          dim_names=("chunk", "record"), fill=0,
          attrs={"long_name": "completion record of the chunks of work", "fields": list(RECORD_FIELDS)})
    g.attrs["symbogie_sweep"] = {
        "format": FORMAT,
        "study_hash": study.hash,
        "study": json.dumps(study.canonical(), sort_keys=True),
        "model": study.model_ref,
        "description": study.description,
        "n_models": study.n_models,
        "n_chunks": study.n_chunks,
        "chunk_shape": list(study.chunk_shape),
        "complete": False,
        "symbogie_version": _version(),
    }
    with _quiet():
        zarr.consolidate_metadata(str(path))


def _version() -> str:
    from .. import __version__

    return __version__


class Store:
    """An open result store of one study (use :func:`open_store`).

    Parameters
    ----------
    path : pathlib.Path
        The store's directory.
    study : Study
        The study it holds.
    """

    def __init__(self, path: Path, study: Study):
        zarr = require_zarr()
        self.path = path
        self.study = study
        with _quiet():
            self.group = zarr.open_group(str(path), mode="r+", use_consolidated=False)
        self.record = self.group["chunk_record"]

    def done(self) -> set:
        """Numbers of the finished chunks (those with a completion record).

        Returns
        -------
        set of int
        """
        rec = self.record[:, 0]
        return {int(i) for i in np.flatnonzero(rec == 1)}

    def write(self, chunk: int, result: dict) -> None:
        """Write one chunk's results into its region, then its completion record.

        Parameters
        ----------
        chunk : int
            The chunk number.
        result : dict
            From :func:`symbogie.sweep.compute.evaluate` for that chunk's models.
        """
        self.write_data(chunk, result)
        self.write_record(chunk, result)

    def write_data(self, chunk: int, result: dict) -> None:
        """Write the fixed-shape arrays of one chunk (FRFs, peak deflection, error and warning texts).

        Safe from several processes at once for different chunks (a chunk is its own files);
        a worker process that shares the file system calls it, the submitting process then
        calls :meth:`write_record`.

        Parameters
        ----------
        chunk : int
            The chunk number.
        result : dict
            From :func:`symbogie.sweep.compute.evaluate` for that chunk's models.
        """
        study = self.study
        region = study.region(chunk)
        rshape = tuple(s.stop - s.start for s in region)
        for q in study.quantities:
            if q in RESONANCE_QUANTITIES:
                continue
            a = self.group[VARIABLES[q]]
            v = np.asarray(result[q])
            a[region + (slice(None),) * (v.ndim - 1)] = v.reshape(rshape + v.shape[1:])
        for name in ("error", "warning"):
            self.group[name][region] = np.array(result[name], dtype=object).reshape(rshape)

    def write_record(self, chunk: int, result: dict) -> None:
        """Write one chunk's resonances (growing the mode axis if needed), then its completion record.

        Only the submitting process calls it (it may resize arrays).

        Parameters
        ----------
        chunk : int
            The chunk number; its :meth:`write_data` must be done.
        result : dict
            The resonance lists and ``error`` texts of the chunk's models.
        """
        study = self.study
        region = study.region(chunk)
        rshape = tuple(s.stop - s.start for s in region)
        counts = {}
        for q in study.quantities:
            if q not in RESONANCE_QUANTITIES:
                continue
            a = self.group[VARIABLES[q]]
            lists = result[q]
            top = max((len(v) for v in lists), default=0)
            counts[q] = top
            if top > a.shape[-1]:  # more resonances than room: grow the mode axis
                a.resize(a.shape[:-1] + (top,))
                self._consolidate()
            width = a.shape[-1]
            block = np.full((len(lists), width), np.nan)
            for i, v in enumerate(lists):
                block[i, : len(v)] = v
            a[region + (slice(None),)] = block.reshape(rshape + (width,))
        failed = sum(1 for e in result["error"] if e)
        row = [1, counts.get("undamped_resonances", 0), counts.get("resonances", 0), failed]
        self.record[chunk : chunk + 1, :] = np.array([row], dtype="int64")

    def _consolidate(self) -> None:
        zarr = require_zarr()
        with _quiet():
            zarr.consolidate_metadata(str(self.path))

    def failed(self) -> int:
        """Number of failed models in the finished chunks.

        Returns
        -------
        int
        """
        return int(self.record[:, 3].sum())

    def finish(self) -> bool:
        """If every chunk is done: trim the resonance axes to the largest count and mark the store complete.

        Returns
        -------
        bool
            True if the store is complete.
        """
        rec = self.record[:, :]
        complete = bool(np.all(rec[:, 0] == 1))
        if complete:
            for j, q in enumerate(("undamped_resonances", "resonances"), start=1):
                if q in self.study.quantities:
                    a = self.group[q]
                    top = int(rec[:, j].max())
                    if a.shape[-1] != top:
                        a.resize(a.shape[:-1] + (top,))
        meta = dict(self.group.attrs["symbogie_sweep"])
        meta["complete"] = complete
        self.group.attrs["symbogie_sweep"] = meta
        self._consolidate()
        return complete


def open_store(out, study: Study) -> tuple:
    """Open the store of ``study`` at ``out``, creating it if missing.

    Parameters
    ----------
    out : str or os.PathLike
        The store's directory (``RESULTS.zarr``); its parent must exist.
    study : Study
        The study.

    Returns
    -------
    store, created : Store, bool

    Raises
    ------
    ValueError
        ``--out: ...`` if ``out`` exists but is not a symbogie sweep store, holds
        another study (its hash differs: "refusing to resume"), or cannot be
        created (nothing is left behind then).
    """
    require_zarr()
    path = Path(os.fspath(out))
    if path.exists():
        meta = _meta(path)
        if meta.get("study_hash") != study.hash:
            raise ValueError(
                f"--out: {str(path)!r} holds results of a different study (stored hash "
                f"{str(meta.get('study_hash'))[:12]}, this study {study.hash[:12]}): refusing to resume into it; "
                "give another --out, or delete it to start over"
            )
        if meta.get("format") != FORMAT:
            raise ValueError(f"--out: {str(path)!r} has store format {meta.get('format')!r}, expected {FORMAT}")
        return Store(path, study), False
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise ValueError(f"--out: directory {str(parent)!r} does not exist")
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".partial", dir=parent))
    except OSError as exc:
        raise ValueError(f"--out: cannot create a store in {str(parent)!r} ({exc.strerror})") from None
    try:
        _create(tmp / "store.zarr", study)
        os.rename(tmp / "store.zarr", path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return Store(path, study), True


def _meta(path: Path) -> dict:
    zarr = require_zarr()
    try:
        with _quiet():
            g = zarr.open_group(str(path), mode="r", use_consolidated=False)
        meta = dict(g.attrs["symbogie_sweep"])
    except Exception:  # noqa: BLE001 - anything unreadable is "not a sweep store"
        raise ValueError(
            f"--out: {str(path)!r} exists and is not a symbogie sweep store; give another --out"
        ) from None
    return meta
