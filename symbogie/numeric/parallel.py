"""Threads for large batches of small dense matrices (the 48-wheel resonance search).

NumPy's batched LAPACK calls (``svd``, ``eig``, ``solve``, ``slogdet``) release the GIL,
so two threads decompose two halves of a batch of ``48 x 48`` matrices at once. The split
is fixed by the size of the work alone (:func:`pieces`), never by the number of threads
that run it: every matrix is built and decomposed with the same neighbours whatever the
option ``threads`` is (``symbogie.options(threads=...)``, :mod:`symbogie.config`), and the
results are bit-identical with one thread or two.

Processes that already use every CPU (the forked workers of a speed sweep or of a
parameter study) set ``threads`` to 1 (:func:`single_threaded`).

OpenBLAS runs some of LAPACK's routines (``eig``: the Hessenberg reduction) on its own
pool of threads even for ``48 x 48`` matrices. That doubles the CPU time for no gain in
wall time on a quiet machine, and under load its spinning threads made a batch of 160
eigendecompositions 6x slower (1.43 s against 0.25 s with one BLAS thread). A search
therefore runs inside :func:`blas_single_thread`, which limits the BLAS to one thread
for its duration (with ``threadpoolctl``) and gives the threads back afterwards, unless
the option ``blas_single_thread`` is False.
"""

from __future__ import annotations

import contextlib
import functools
import os
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

from ..config import get_option, options

__all__ = [
    "MAX_THREADS",
    "MIN_ELEMENTS",
    "pieces",
    "map_pieces",
    "thread_count",
    "single_threaded",
    "blas_single_thread",
    "with_blas_single_thread",
    "background",
    "IN_FLIGHT",
]

#: The most threads a batch is split over; each piece gets this share of a memory budget.
MAX_THREADS = 2
#: Pieces a search holds at once: :data:`MAX_THREADS` of a split batch and one of a task run
#: beside it (:func:`background`); each piece gets this share of a memory budget.
IN_FLIGHT = MAX_THREADS + 1
#: A batch of fewer matrix elements than this (rows x n x n) is one piece: splitting a small
#: batch costs more in thread start-up than it saves.
MIN_ELEMENTS = 200_000


_LOCAL = threading.local()


def thread_count() -> int:
    """The threads :func:`map_pieces` uses now: the option ``threads``, or one per CPU up to
    :data:`MAX_THREADS` when it is None (one inside a task run by :func:`background`)."""
    if getattr(_LOCAL, "serial", False):
        return 1
    threads = get_option("threads")
    if threads is not None:
        return max(1, int(threads))
    return max(1, min(MAX_THREADS, os.cpu_count() or 1))


def single_threaded() -> None:
    """Run every later batch in the calling thread (for worker processes that share the CPUs).

    Sets the option ``threads`` to 1 for the rest of the process (``symbogie.options(threads=1)``).
    """
    options(threads=1)


def pieces(n_rows: int, max_rows: int, elements_per_row: int) -> list[slice]:
    """Split ``n_rows`` into equal slices of at most ``max_rows``, and into at least
    :data:`MAX_THREADS` when the batch has :data:`MIN_ELEMENTS` or more elements.

    The split depends on the sizes only, so the pieces (and every value computed from
    them) are the same whatever the number of threads that run them.

    Parameters
    ----------
    n_rows : int
        Rows of the batch (frequencies).
    max_rows : int
        Largest piece (rows within a piece's share of the memory budget), >= 1.
    elements_per_row : int
        Matrix elements per row (``n_wheels ** 2``).

    Returns
    -------
    list of slice
        Consecutive slices covering ``range(n_rows)``; one slice when ``n_rows <= 1``.
    """
    if n_rows <= 1:
        return [slice(0, n_rows)]
    k = -(-n_rows // max(1, int(max_rows)))
    if n_rows * elements_per_row >= MIN_ELEMENTS:
        k = max(k, MAX_THREADS)
    k = min(k, n_rows)
    size = -(-n_rows // k)
    return [slice(i, min(i + size, n_rows)) for i in range(0, n_rows, size)]


def map_pieces(fn: Callable[[slice], object], slices: list[slice]) -> list:
    """``[fn(s) for s in slices]``, over :func:`thread_count` threads when there are several slices.

    The threads live only for the call, so a process forked later has none left over.

    Parameters
    ----------
    fn : callable
        Called once per slice, ``fn(s)``; it must release the interpreter to gain from threads
        (NumPy's batched LAPACK calls do).
    slices : list of slice
        The pieces of the batch, in order.

    Returns
    -------
    list
        ``fn(s)`` for every slice, in the order of ``slices``.
    """
    threads = min(thread_count(), len(slices))
    if threads <= 1:
        return [fn(s) for s in slices]
    with ThreadPoolExecutor(threads) as pool:
        return list(pool.map(fn, slices))


_BLAS_LOCK = threading.Lock()
_BLAS_DEPTH = 0
_BLAS_LIMIT = None


def _enter_blas_limit() -> None:
    global _BLAS_DEPTH, _BLAS_LIMIT
    with _BLAS_LOCK:
        _BLAS_DEPTH += 1
        if _BLAS_DEPTH == 1:
            try:
                from threadpoolctl import threadpool_limits
            except ImportError:  # without threadpoolctl the BLAS keeps its threads
                _BLAS_LIMIT = None
            else:
                _BLAS_LIMIT = threadpool_limits(limits=1, user_api="blas")


def _exit_blas_limit() -> None:
    global _BLAS_DEPTH, _BLAS_LIMIT
    with _BLAS_LOCK:
        _BLAS_DEPTH -= 1
        if _BLAS_DEPTH == 0 and _BLAS_LIMIT is not None:
            _BLAS_LIMIT.restore_original_limits()
            _BLAS_LIMIT = None


@contextlib.contextmanager
def blas_single_thread():
    """Limit the BLAS (OpenBLAS, MKL, ...) to one thread while the block runs.

    Nested and concurrent uses share one limit: it is set when the first enters
    and the BLAS's own thread count is restored when the last leaves. With the option
    ``blas_single_thread`` False (``symbogie.options(blas_single_thread=False)``) the block
    runs with the BLAS as it is.
    """
    if not get_option("blas_single_thread"):
        yield
        return
    _enter_blas_limit()
    try:
        yield
    finally:
        _exit_blas_limit()


def with_blas_single_thread(fn: Callable) -> Callable:
    """Decorator: run ``fn`` inside :func:`blas_single_thread`.

    Parameters
    ----------
    fn : callable
        The function to wrap.

    Returns
    -------
    callable
        ``fn`` with the BLAS limited to one thread for the duration of each call.
    """

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with blas_single_thread():
            return fn(*args, **kwargs)

    return wrapper


class _Done:
    """A task run in the calling thread when its result is asked for, with the interface of :class:`_Task`."""

    def __init__(self, fn: Callable, args: tuple):
        self._fn, self._args = fn, args

    def result(self):
        return self._fn(*self._args)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


class _Task:
    """A task on its own thread; :meth:`result` waits for it (and raises what it raised).

    As a context manager the thread is joined on leaving, whether or not the result was used.
    """

    def __init__(self, fn: Callable, args: tuple):
        self._pool = ThreadPoolExecutor(1)
        self._future = self._pool.submit(_serially, fn, args)

    def result(self):
        return self._future.result()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._pool.shutdown(wait=True)
        return False


def _serially(fn: Callable, args: tuple):
    _LOCAL.serial = True  # the task's own batches are not split again: its thread is the second CPU's
    try:
        with blas_single_thread():
            return fn(*args)
    finally:
        _LOCAL.serial = False


def background(fn: Callable, *args, large: bool = True):
    """Start ``fn(*args)`` on a thread of its own when there are threads to spare and the task is ``large``.

    Use as a context manager: ``with background(f, x) as task: ... task.result() ...``.
    ``result()`` gives ``fn``'s value (or raises its exception); without spare threads
    ``fn`` runs in the caller when ``result()`` is called. Leaving the block joins the
    thread. Inside the task, batches are not split over further threads
    (:func:`thread_count` is 1 there).

    Parameters
    ----------
    fn : callable
        The task.
    *args
        Its arguments.
    large : bool
        Worth a thread (a small task runs in the caller).

    Returns
    -------
    object
        A context manager with ``result()``.
    """
    if not large or thread_count() < 2:
        return _Done(fn, args)
    return _Task(fn, args)

