"""Parameter studies: grids and Monte Carlo samples of models, on one machine or a Dask cluster.

A study file (:mod:`symbogie.sweep.study`) names a base model, the quantities
to keep and either grid axes (``[[vary]]``) or a random sample (``[sample]``)
of parameters, which are dotted keys of the model file
(:mod:`symbogie.sweep.parameters`). :func:`run` evaluates the models in chunks
on local worker processes or a Dask cluster (:mod:`symbogie.sweep.runner`) and
writes a resumable Zarr store (:mod:`symbogie.sweep.store`), read with
``xarray.open_zarr``; :func:`plot` draws one quantity over one or two varied
parameters (:mod:`symbogie.sweep.plotting`)::

    import symbogie.sweep, xarray
    summary = symbogie.sweep.run("examples/study_pad_ballast.toml", out="pad_ballast.zarr", workers=2)
    ds = xarray.open_zarr("pad_ballast.zarr")

This package lies apart from the floors: it uses symbogie's public face, and
nothing in the core imports it. Its heavy dependencies (dask, distributed,
xarray, zarr) are the optional extra ``symbogie[sweep]`` and are imported only
when a study runs or is plotted.
"""

from __future__ import annotations

from .parameters import Parameter, apply_parameters, resolve_parameter
from .plotting import plot
from .runner import RunSummary, run
from .study import Study, latin_hypercube, load_study, parse_study

__all__ = [
    "Parameter",
    "RunSummary",
    "Study",
    "apply_parameters",
    "latin_hypercube",
    "load_study",
    "parse_study",
    "plot",
    "resolve_parameter",
    "run",
]
