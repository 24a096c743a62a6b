"""``symbogie sweep STUDY.toml``: a parameter study (grid or Monte Carlo) on local workers or a Dask cluster.

``symbogie sweep STUDY.toml --out RESULTS.zarr [--workers N | --scheduler ADDRESS] [--write WHO]``.

Runs the study file (format in :mod:`symbogie.sweep.study`) with
:func:`symbogie.sweep.run` and prints a summary. A rerun with the same
``--out`` skips the finished chunks; a store of another study is refused. Bad
input (the study file, ``--out``, ``--workers``) is one line on stderr and exit
status 2, with nothing written. Needs the optional extra ``symbogie[sweep]``;
without it the error names the extra.
"""

from __future__ import annotations

__all__ = ["NAME", "add_parser", "run"]

NAME = "sweep"


def add_parser(sub, parents) -> None:
    """Add the ``sweep`` subcommand to the argparse subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``symbogie`` subparsers.
    parents : dict
        Shared parent parsers of :mod:`symbogie.app.cli` (``'common'`` gives ``--progress``).
    """
    p = sub.add_parser(
        NAME,
        parents=[parents["common"]],
        help="a parameter study (grid or Monte Carlo) on local workers or a Dask cluster",
        description="Evaluate every model of a study file (grid axes [[vary]] or random sampling [sample] of "
        "dotted model-file keys) and write FRFs, resonances [Hz] and peak deflections [m] to a Zarr store, "
        "read with xarray.open_zarr. Chunks of models go to local worker processes (default) or to the Dask "
        "scheduler at --scheduler; each finished chunk is written at once, and a rerun with the same --out "
        "computes only the missing chunks.",
    )
    p.add_argument("study", metavar="STUDY", help="a TOML study file (see symbogie.sweep.study)")
    p.add_argument("--out", required=True, metavar="RESULTS.zarr", help="the result store (created if missing)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", metavar="N", help="local worker processes (default: the CPU count; 1 = this process)")
    g.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="a dask.distributed scheduler, e.g. tcp://host:8786, or local-cluster (a LocalCluster started here)",
    )
    p.add_argument(
        "--write",
        choices=("driver", "workers"),
        help="who writes the FRFs into the store: 'workers' (they must see --out on a shared file system; "
        "the default for local workers) or 'driver', this process (the default with --scheduler)",
    )


def _workers(text):
    if text is None:
        return None
    try:
        n = int(text)
    except (TypeError, ValueError):
        raise ValueError(f"--workers: expected a whole number >= 1, got {text!r}") from None
    if n < 1:
        raise ValueError(f"--workers: expected a whole number >= 1, got {n}")
    return n


def run(args) -> str:
    """Run the study and return the summary text.

    Parameters
    ----------
    args : argparse.Namespace
        ``study``, ``out``, ``workers``, ``scheduler``, ``write``, ``progress``.

    Returns
    -------
    str
        What was computed, skipped and failed, the rate [models/s] and where the store is.

    Raises
    ------
    ValueError
        For a bad study file or option, a store of another study, the missing
        optional extra, or chunks that failed (a rerun retries them).
    """
    from ..output import Progress

    try:
        # symbogie.sweep is a package apart: only this entry point loads it, when the subcommand runs
        # (never at import, so that `symbogie --help` stays light)
        from ... import sweep as api
        from ...sweep.store import require_zarr

        require_zarr()
    except ImportError as exc:
        raise ValueError(f"sweep: {exc}") from None
    workers = _workers(args.workers)
    study = api.load_study(args.study)
    try:
        with Progress(study.n_chunks, args.progress) as bar:
            summary = api.run(
                study, out=args.out, scheduler=args.scheduler, workers=workers, progress=bar, write=args.write
            )
    except ImportError as exc:
        raise ValueError(f"sweep: {exc}") from None
    lines = [
        f"study {args.study}: {summary.n_models} models in {summary.n_chunks} chunks",
        (f"computed {summary.computed} chunks on {summary.executor} ({summary.rate:.3g} models/s, "
         f"{summary.elapsed:.1f} s), " if summary.computed else "computed 0 chunks, ")
        + f"skipped {summary.skipped} finished before",
        f"failed models: {summary.failed_models}" + (" (NaN values, text in the 'error' variable)"
                                                     if summary.failed_models else ""),
        f"results: {summary.out} ({'complete' if summary.complete else 'incomplete'}; "
        f"read with xarray.open_zarr({summary.out!r}))",
    ]
    if summary.failed_chunks:
        raise ValueError(
            f"--out: {len(summary.failed_chunks)} chunk(s) failed to compute ({list(summary.failed_chunks)[:10]}); "
            f"the others are in {summary.out!r}: rerun the same command to retry them"
        )
    return "\n".join(lines) + "\n"
