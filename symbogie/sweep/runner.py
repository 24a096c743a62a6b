"""Running a study: chunks of models out to workers, each finished chunk into the store.

Execution (:func:`run`):

- ``workers=1``: every chunk in this process, one after the other;
- default / ``workers=N``: ``N`` local worker processes (default: the CPU
  count) in a :class:`concurrent.futures.ProcessPoolExecutor` (no cluster needed; on this 2-core
  machine 1.7x the single-process rate, where a LocalCluster's scheduling costs reach only
  1.1-1.3x); ``scheduler="local-cluster"`` starts a :class:`dask.distributed.LocalCluster` of
  ``N`` workers instead (its dashboard, the Dask tooling);
- ``scheduler="tcp://host:8786"`` (or a :class:`distributed.Client`, or a
  cluster object such as a ``dask_jobqueue.SLURMCluster`` or a
  ``dask_kubernetes`` cluster): the chunks go to that Dask cluster. The same
  code runs everywhere; only the scheduler differs. Any
  :class:`concurrent.futures.Executor` works too (a process pool of the caller's).

At most two chunks per worker are in flight, so memory is bounded by the chunk
size whatever the study size. Local workers write the FRFs, deflections and
texts of their chunk into the store themselves (``write="workers"``); with a
remote scheduler the results come back and this process writes them
(``write="driver"``; choose ``"workers"`` when the workers share the file
system). The resonances and each chunk's completion record, last, are always
written by this process (:class:`~symbogie.sweep.store.Store`). A rerun with
the same ``out`` skips finished chunks; a worker that dies has its chunks
recomputed by the scheduler (Dask retries a task whose worker was lost); a
chunk whose task fails anyway is left out and reported, and a rerun computes it.
"""

from __future__ import annotations

import collections
import concurrent.futures as cf
import math
import os
import time
from dataclasses import dataclass, replace
from pathlib import Path

from ..model.validate import InputTypeError
from ..numeric.parallel import single_threaded
from .compute import evaluate
from .store import Store, open_store, require_zarr
from .study import RESONANCE_QUANTITIES, Study, load_study, parse_study

__all__ = ["run", "RunSummary", "evaluate_chunk"]


@dataclass(frozen=True)
class RunSummary:
    """What :func:`run` did.

    Attributes
    ----------
    out : str
        The store's path.
    n_models, n_chunks : int
        Size of the study.
    computed : int
        Chunks computed by this run.
    skipped : int
        Chunks found finished in the store and not computed again.
    failed_models : int
        Models of the whole store whose evaluation raised (NaN values, ``error`` text).
    failed_chunks : tuple of int
        Chunks whose task itself failed (not written; a rerun retries them).
    complete : bool
        True if every chunk is in the store.
    elapsed : float
        Wall time of this run's computation [s], from when the workers were up.
    rate : float
        Models computed per second by this run [1/s] (0 if none), over ``elapsed``.
    executor : str
        Where the chunks ran (``'serial'``, ``'LocalCluster(2)'``, ...).
    """

    out: str
    n_models: int
    n_chunks: int
    computed: int
    skipped: int
    failed_models: int
    failed_chunks: tuple
    complete: bool
    elapsed: float
    rate: float
    executor: str


_STORES: dict = {}


def evaluate_chunk(study: Study, values, out=None, chunk: int = 0) -> dict:
    """The task of one chunk: evaluate its models; with ``out``, also write its fixed-shape arrays there.

    Parameters
    ----------
    study : Study
        The study (without its samples: the values come in ``values``).
    values : array_like, shape (n_models, n_parameters)
        The chunk's parameter values (:meth:`~symbogie.sweep.study.Study.values`).
    out : str, optional
        The store, on a file system this process shares with the submitting one: the FRFs,
        deflections and texts are written here (:meth:`~symbogie.sweep.store.Store.write_data`)
        and only the resonances and error texts go back.
    chunk : int
        The chunk number (with ``out``).

    Returns
    -------
    dict
        The result of :func:`~symbogie.sweep.compute.evaluate`, or with ``out`` its resonance
        lists, ``error`` texts and ``"written": True``.
    """
    result = evaluate(study, values)
    if out is None:
        return result
    key = (out, study.hash)
    if key not in _STORES:
        _STORES.clear()
        _STORES[key] = Store(Path(out), study)
    _STORES[key].write_data(chunk, result)
    small = {k: result[k] for k in RESONANCE_QUANTITIES if k in result}
    return {**small, "error": result["error"], "n": result["n"], "written": True}


class _Serial:
    """An executor that runs each call at once, in this process."""

    def submit(self, fn, *args):
        f = cf.Future()
        try:
            f.set_result(fn(*args))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            if isinstance(exc, KeyboardInterrupt):
                raise
            f.set_exception(exc)
        return f

    def shutdown(self, wait=True, cancel_futures=False):
        pass


def _executor(scheduler, workers, n_todo):
    """``(executor, slots, label, closers, local)``: ``slots()`` the worker count, ``local`` if we started them."""
    if isinstance(scheduler, cf.Executor):  # a pool of the caller's (process pool, MPI pool, ...)
        n = getattr(scheduler, "_max_workers", None) or os.cpu_count() or 1
        return scheduler, lambda: n, f"{type(scheduler).__name__}({n})", [], False
    if scheduler is not None and scheduler != "local-cluster":
        try:
            import distributed
        except ImportError:
            require_zarr()
            raise ImportError(
                "symbogie sweep --scheduler needs dask.distributed: pip install 'symbogie[sweep]'"
            ) from None
        closers = []
        if isinstance(scheduler, distributed.Client):
            client = scheduler
        elif isinstance(scheduler, str):
            try:
                client = distributed.Client(scheduler, timeout="20s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise ValueError(f"--scheduler: cannot connect to {scheduler!r} ({exc})") from None
            closers.append(client.close)
        elif hasattr(scheduler, "scheduler_address"):
            client = distributed.Client(scheduler)
            closers.append(client.close)
        else:
            raise InputTypeError(
                f"scheduler: expected an address, a distributed.Client or a cluster, got {scheduler!r}"
            )
        return client.get_executor(pure=False), _ThreadCount(client), f"Dask {client.scheduler.address}", closers, False
    if workers is None:
        workers = os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"--workers: expected a whole number >= 1, got {workers!r}")
    workers = min(workers, max(n_todo, 1))
    if workers == 1:
        return _Serial(), lambda: 1, "serial", [], False
    if scheduler != "local-cluster":  # local worker processes: a plain process pool (the fastest here)
        pool = cf.ProcessPoolExecutor(max_workers=workers, initializer=single_threaded)  # a CPU each
        return pool, lambda: workers, f"ProcessPool({workers})", [lambda: pool.shutdown(cancel_futures=True)], True
    import logging

    import dask
    from distributed import Client, LocalCluster

    # The nanny's default MALLOC_TRIM_THRESHOLD_ turns off glibc's dynamic mmap threshold, and the
    # FRF temporaries (~100 kB) then cost a page-fault round trip each; memory is bounded by the chunks.
    environ = {k: v for k, v in dask.config.get("distributed.nanny.pre-spawn-environ", {}).items()
               if k != "MALLOC_TRIM_THRESHOLD_"}
    # The statistical profiler samples every worker thread each 10 ms: a cost per second of work, and no
    # dashboard is started here to show it.
    with dask.config.set({"distributed.nanny.pre-spawn-environ": environ, "distributed.worker.profile.enabled": False}):
        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
            silence_logs=logging.ERROR,
        )
    client = Client(cluster)
    closers = [client.close, cluster.close]
    return client.get_executor(pure=False), lambda: workers, f"LocalCluster({workers})", closers, True


class _ThreadCount:
    """Worker threads of a Dask cluster now (asked at most once a second: clusters scale)."""

    def __init__(self, client):
        self.client, self.t, self.n = client, -math.inf, 1

    def __call__(self) -> int:
        if time.monotonic() - self.t > 1.0:
            try:
                self.n = max(1, sum(self.client.nthreads().values()))
            except Exception:  # noqa: BLE001 - keep the last count if the scheduler is busy
                pass
            self.t = time.monotonic()
        return self.n


def _as_study(study, base_dir=None) -> Study:
    if isinstance(study, Study):
        return study
    if isinstance(study, dict):
        return parse_study(study, base_dir=base_dir)
    if isinstance(study, (str, os.PathLike)):
        return load_study(study)
    raise InputTypeError(f"study: expected a Study, a study file path or a dict, got {study!r}")


def _fmt_eta(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    seconds = int(round(seconds))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


def _report(progress, done: int, total: int, computed: int, elapsed: float) -> None:
    """Tell ``progress`` (a callback or an object with ``step``) the models done, the rate and the ETA."""
    if progress is None:
        return
    rate = computed / elapsed if elapsed > 0 else 0.0
    eta = (total - done) / rate if rate > 0 else math.inf
    if hasattr(progress, "step"):
        progress.step(f"{done}/{total} models, {rate:.3g} models/s, ETA {_fmt_eta(eta)}")
    else:
        progress(done, total, rate, eta)


def _compute(study: Study, store, todo, executor, slots, finished, workers_write: bool = False) -> list:
    """Send the chunks ``todo`` out (at most ``2 * slots()`` in flight), write each result as it arrives.

    With ``workers_write`` the workers write the fixed-shape arrays themselves and this
    process only the resonances and the completion record. Returns the chunks whose task
    failed (not recorded). ``finished(chunk)`` is called after each record.
    """
    target = str(store.path) if workers_write else None
    core = replace(study, samples=None)  # the values travel with each chunk
    queue = collections.deque(todo)
    pending = {}
    failed = []
    try:
        while queue or pending:
            window = 1 if isinstance(executor, _Serial) else 2 * slots()  # in this process: one at a time
            while queue and len(pending) < window:
                c = queue.popleft()
                try:
                    pending[executor.submit(evaluate_chunk, core, study.values(study.region(c)), target, c)] = c
                except RuntimeError:  # a broken pool (a worker process died): what is left fails, a rerun retries
                    failed += [c, *queue]
                    queue.clear()
            if not pending:
                break
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for fut in done:
                c = pending.pop(fut)
                try:
                    result = fut.result()
                except Exception:  # noqa: BLE001 - a lost chunk is retried by a rerun
                    failed.append(c)
                    continue
                if result.get("written"):
                    store.write_record(c, result)
                else:
                    store.write(c, result)
                del result
                finished(c)
    finally:
        for fut in pending:
            fut.cancel()
    return failed


def _start(study: Study, out, scheduler, workers, progress):
    """Open (or check) the store, find the chunks to do, start the workers, then create a missing store.

    Returns ``(store, done, todo, (executor, slots, label, closers, local))``; nothing is created before
    the workers are up, and nothing is started when every chunk is done.
    """
    require_zarr()
    store = open_store(out, study)[0] if os.path.exists(os.fspath(out)) else None  # refuses another study's store
    done = store.done() if store is not None else set()
    todo = [c for c in range(study.n_chunks) if c not in done]
    executor, slots, label, closers, local = None, None, "nothing to do", [], False
    if store is None:
        parent = os.path.dirname(os.fspath(out)) or "."
        if not os.path.isdir(parent):
            raise ValueError(f"--out: directory {parent!r} does not exist")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise ValueError(f"--out: directory {parent!r} is not writable")
    if todo:  # connect / start the workers before creating anything
        if hasattr(progress, "step"):
            if isinstance(getattr(progress, "total", None), int):
                progress.total = len(todo)  # a Progress bar counts the chunks of this run
            progress.step(f"starting workers for {len(todo)} chunks ({len(done)} already done)")
        executor, slots, label, closers, local = _executor(scheduler, workers, len(todo))
        try:
            if store is None:
                store = open_store(out, study)[0]
        except BaseException:
            for close in closers:
                close()
            raise
    return store, done, todo, (executor, slots, label, closers, local)


def run(study, out, scheduler=None, workers=None, progress=None, write=None) -> RunSummary:
    """Run a parameter study and write its results to a Zarr store (resumable).

    Parameters
    ----------
    study : Study or str or os.PathLike or dict
        A :class:`~symbogie.sweep.study.Study`, a study file, or its parsed TOML.
    out : str or os.PathLike
        The result store (a directory, e.g. ``results.zarr``). Missing: created.
        Holding this study: finished chunks are skipped. Holding another study:
        refused (``ValueError``).
    scheduler : str or distributed.Client or cluster or concurrent.futures.Executor, optional
        A Dask scheduler address (``'tcp://host:8786'``), a client, a cluster
        object (LocalCluster, dask-jobqueue, Kubernetes), or an executor of the
        caller's (e.g. a ``ProcessPoolExecutor``; left open); ``'local-cluster'`` for a
        ``LocalCluster`` of ``workers`` started here. Default: local worker processes.
    workers : int, optional
        Local worker processes when ``scheduler`` is None or ``'local-cluster'`` (default: the
        CPU count; 1 runs in this process).
    progress : callable or object with ``step(label)``, optional
        Called after every finished chunk: ``progress(done, total, rate, eta)``
        with models done (including skipped ones) and in total, the rate
        [models/s] and the remaining time [s]; or an
        :class:`symbogie.app.output.Progress`, whose ``step`` gets the text
        ``"120/400 models, 35.2 models/s, ETA 0:08"``.
    write : {None, 'driver', 'workers'}
        Who writes the FRFs and deflections into the store: ``'workers'`` (they must
        see ``out`` on a shared file system; the default for local workers) or
        ``'driver'``, this process (the default with ``scheduler``: remote workers
        may not see ``out``). Resonances and the completion record are always written
        here.

    Returns
    -------
    RunSummary

    Raises
    ------
    ValueError
        For a bad study, a bad ``out`` (another study's store, not a store, a
        missing parent directory), bad ``workers`` or an unreachable scheduler;
        nothing is written then.
    ImportError
        Without the optional extra ``sweep`` (the message names it).
    """
    study = _as_study(study)
    if scheduler is not None and scheduler != "local-cluster" and workers is not None:
        raise ValueError("--workers: give either --workers or --scheduler, not both")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"--workers: expected a whole number >= 1, got {workers!r}")
    if write not in (None, "driver", "workers"):
        raise ValueError(f"--write: expected 'driver' or 'workers', got {write!r}")
    store, done, todo, (executor, slots, label, closers, local) = _start(study, out, scheduler, workers, progress)
    workers_write = write == "workers" or (write is None and local)
    t0 = time.monotonic()
    sizes = [math.prod(s.stop - s.start for s in study.region(c)) for c in range(study.n_chunks)]
    counts = {"done": sum(sizes[c] for c in done), "computed": 0}

    def finished(chunk):
        counts["done"] += sizes[chunk]
        counts["computed"] += sizes[chunk]
        _report(progress, counts["done"], study.n_models, counts["computed"], time.monotonic() - t0)

    failed_chunks = []
    try:
        if todo:
            failed_chunks = _compute(study, store, todo, executor, slots, finished, workers_write and label != "serial")
    finally:
        for close in closers:
            try:
                close()
            except Exception:  # noqa: BLE001 - best effort on the way out
                pass
        complete = store.finish()
    computed_models = counts["computed"]
    elapsed = time.monotonic() - t0
    return RunSummary(
        out=str(out),
        n_models=study.n_models,
        n_chunks=study.n_chunks,
        computed=len(todo) - len(failed_chunks),
        skipped=len(done),
        failed_models=store.failed(),
        failed_chunks=tuple(sorted(failed_chunks)),
        complete=complete,
        elapsed=elapsed,
        rate=computed_models / elapsed if computed_models and elapsed > 0 else 0.0,
        executor=label,
    )
