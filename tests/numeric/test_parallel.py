"""Threads for batches of matrices (symbogie.numeric.parallel) and the peak test's shared windows.

The split of a batch is fixed by its size alone, so one thread and two give the same
numbers to the last bit; the shared windows of the peak test sample every pole's window at
least as finely as the pole's own ``n_local`` points would, and decide as sampling each window
apart does.
"""

from __future__ import annotations

import contextlib
import threading
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from helpers import train
from hypothesis import example, given, settings
from hypothesis import strategies as st

import symbogie
from symbogie.analysis import dispersion, pole_search
from symbogie.analysis.box import SearchBox, default_im_max
from symbogie.analysis.peaks import SHARE, peak_windows, shows_as_peak
from symbogie.analysis.poles import MERGE_HZ
from symbogie.analysis.resonance import resonances
from symbogie.analysis.scan import smin_at
from symbogie.model import presets
from symbogie.numeric import parallel
from symbogie.numeric.peaks import local_maxima


@pytest.fixture
def use_threads():
    """``use_threads(n)`` sets the option ``threads`` to ``n`` until the end of the test (``symbogie.options``)."""
    with contextlib.ExitStack() as stack:
        yield lambda n: stack.enter_context(symbogie.options(threads=n))


# ------------------------------------------------------------------ pieces and threads
@given(n=st.integers(0, 5000), max_rows=st.integers(1, 700), per_row=st.integers(1, 3000))
@example(n=1, max_rows=1, per_row=10**6)
@example(n=3901, max_rows=90, per_row=2304)  # the 48-wheel real-axis scan
@example(n=2, max_rows=1000, per_row=10**6)
@settings(max_examples=200, deadline=None)
def test_pieces_cover_the_rows_in_order_within_the_limit(n, max_rows, per_row):
    s = parallel.pieces(n, max_rows, per_row)
    covered = np.concatenate([np.arange(n)[x] for x in s]) if s else np.zeros(0, int)
    assert np.array_equal(covered, np.arange(n))
    sizes = [x.stop - x.start for x in s]
    assert all(size >= 1 for size in sizes) or n == 0
    if n > 1:
        assert max(sizes) <= max(max_rows, 1)
        assert max(sizes) - min(sizes) <= -(-n // len(s))  # equal pieces, a shorter last one
    if n >= 2 and n * per_row >= parallel.MIN_ELEMENTS:
        assert len(s) >= parallel.MAX_THREADS
    if n * per_row < parallel.MIN_ELEMENTS and n <= max_rows:
        assert len(s) == 1


def test_map_pieces_runs_the_pieces_at_once_on_two_threads(use_threads):
    """Two pieces meet at a barrier: run one after the other, the first would wait forever."""
    use_threads(2)
    barrier = threading.Barrier(2, timeout=10)

    def fn(s):
        barrier.wait()
        return threading.get_ident(), s.start

    out = parallel.map_pieces(fn, [slice(0, 1), slice(1, 2)])
    assert [o[1] for o in out] == [0, 1]  # in order
    assert out[0][0] != out[1][0]


def test_one_thread_runs_in_the_caller(use_threads):
    use_threads(1)
    me = threading.get_ident()
    assert parallel.map_pieces(lambda s: threading.get_ident(), [slice(0, 1), slice(1, 2)]) == [me, me]
    use_threads(None)
    assert 1 <= parallel.thread_count() <= parallel.MAX_THREADS


def test_scan_and_search_are_bit_identical_on_one_thread_and_two(use_threads):
    """A 12-wheel train (large enough to be split): sigma_min on 3901 frequencies and the whole
    resonance search give the same numbers to the last bit with one thread and with two."""
    model = train(12).without_damping()
    f = np.linspace(5.0, 200.0, 3901)
    out = {}
    for threads in (1, 2):
        use_threads(threads)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            out[threads] = (smin_at(model, f), resonances(train(12), undamped=True))
    assert np.array_equal(out[1][0], out[2][0])
    assert np.array_equal(out[1][1].poles_hz, out[2][1].poles_hz)
    assert out[1][1].count == out[2][1].count == out[1][1].poles_hz.size
    # Newton's eigendecompositions: 40 points of the 48-wheel train are split in two
    from symbogie.analysis.poles import eigen_branches

    m48, p = train(48).without_damping(), np.linspace(69.3, 70.8, 40) + 1e-3j
    assert len(parallel.pieces(p.size, p.size, 3 * 48 * 48)) == 2
    branches = {}
    for threads in (1, 2):
        use_threads(threads)
        branches[threads] = eigen_branches(m48, p)
    assert all(np.array_equal(a, b) for a, b in zip(branches[1], branches[2]))


def _threads_seen(model, speeds, fmin, fmax):
    return [parallel.thread_count()] * len(speeds)


def test_speed_sweep_processes_run_single_threaded(monkeypatch, use_threads):
    """The forked processes of a speed sweep already use every CPU: inside them batches are not split."""
    pytest.importorskip("multiprocessing").get_context("fork")
    use_threads(None)
    monkeypatch.setattr(dispersion, "_resonances_at", _threads_seen)
    seen = dispersion._resonances_over(presets.mazilu_gheti(), np.arange(4.0), 5.0, 200.0, 2)
    assert seen == [1, 1, 1, 1]
    assert symbogie.get_option("threads") is None  # the parent is untouched


# ------------------------------------------------------------------ the peak test's windows
def _windows_apart(model, poles, n_local=201):
    """The peak test with every window sampled apart on its own n_local points (the definition)."""
    half = 2.0 * np.abs(poles.imag) + MERGE_HZ
    t = np.linspace(-1.0, 1.0, n_local)
    shows = np.zeros(poles.size, dtype=bool)
    for k, p in enumerate(poles):
        F = p.real + half[k] * t
        gain = np.where(F > 0, 1.0 / np.where(F > 0, smin_at(model, np.abs(F)), 1.0), -np.inf)
        for fp in F[local_maxima(gain)]:
            j = int(np.argmin(np.abs(poles - fp)))
            if abs(poles[j] - p) <= MERGE_HZ + SHARE * abs(poles[j].imag):
                shows[k] = True
                break
    return shows


@given(
    centre=st.lists(st.floats(5.0, 6.0), min_size=1, max_size=12),
    half=st.lists(st.floats(1e-7, 0.3), min_size=12, max_size=12),
    n_local=st.integers(3, 301),
)
@example(centre=[69.35491425, 69.35491425 + 3e-9, 69.3549142], half=[1e-6] * 12, n_local=201)
@example(centre=[5.0, 5.1], half=[0.3, 1e-7] + [0.1] * 10, n_local=201)  # a narrow window inside a wide one
@settings(max_examples=150, deadline=None)
def test_shared_windows_sample_each_window_at_least_as_finely(centre, half, n_local):
    c = np.array(centre)
    h = np.array(half[: c.size])
    grids, where = peak_windows(c, h, n_local)
    assert sum(g.size for g in grids) <= c.size * n_local  # never more points than apart
    for k in range(c.size):
        gi, sl = where[k]
        f = grids[gi][sl]
        step = 2 * h[k] / (n_local - 1)  # the window's own spacing
        tol = 1e-12 * abs(c[k]) + 1e-15
        assert f.size >= n_local - 1  # a grid not aligned with this window: one point fewer at most
        assert f[0] >= c[k] - h[k] - tol and f[-1] <= c[k] + h[k] + tol  # inside the window
        assert f[0] - (c[k] - h[k]) <= step + tol and (c[k] + h[k]) - f[-1] <= step + tol  # up to its ends
        assert np.all(np.diff(f) <= step * (1 + 1e-9) + 4 * np.spacing(c[k]))  # no coarser than its own points
        if len([w for w in where if w[0] == gi]) == 1:  # a window alone: its own points, exactly
            assert np.array_equal(f, c[k] + h[k] * np.linspace(-1.0, 1.0, n_local))


CASES = {
    "6 wheels, undamped": (lambda: train(6).without_damping(), 5.0, 200.0, None, 0),
    "12 wheels, undamped": (lambda: train(12).without_damping(), 5.0, 200.0, None, 0),
    "paper bogie, damping x 1.5 (merged)": (lambda: presets.mazilu_gheti().with_damping_scaled(1.5), 5.0, 200.0,
                                            None, 2),
    "paper bogie, undamped, radiation": (lambda: presets.mazilu_gheti().without_damping(), 100.0, 200.0, 60.0, 3),
}


@pytest.mark.parametrize("case", list(CASES))
def test_shared_windows_decide_as_windows_sampled_apart(case):
    """The peak test on shared windows keeps and suppresses the same poles as sampling every
    window apart: clusters of nearly coincident poles (6- and 12-wheel trains), the paper bogie's
    three poles merged by damping into one peak, and radiation poles far from the axis."""
    make, fmin, fmax, im_max, n_suppressed = CASES[case]
    m = make()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        poles = pole_search.find_poles(m, SearchBox(fmin, fmax, im_max or default_im_max(m, fmax)))[0]
    shows, _ = shows_as_peak(m, poles)
    assert np.array_equal(shows, _windows_apart(m, poles))
    assert int(np.sum(~shows)) >= n_suppressed and shows.size > 0


# ------------------------------------------------------------------ the BLAS's own threads
def _blas_threads():
    from threadpoolctl import threadpool_info

    return [d["num_threads"] for d in threadpool_info() if d["user_api"] == "blas"]


def test_blas_runs_on_one_thread_inside_a_search_and_gets_its_threads_back():
    """Inside (nested too) the BLAS has one thread; afterwards its own count again, also after two
    threads were inside at once (the last to leave restores it, not the first)."""
    pytest.importorskip("threadpoolctl")
    before = _blas_threads()
    assert before  # NumPy's BLAS is seen
    barrier = threading.Barrier(2, timeout=10)
    depth = []

    def inner(_):
        with parallel.blas_single_thread():
            barrier.wait()  # both inside at once
            depth.append(parallel._BLAS_DEPTH)
            barrier.wait()

    with parallel.blas_single_thread():
        with parallel.blas_single_thread():
            assert all(n == 1 for n in _blas_threads())
        assert all(n == 1 for n in _blas_threads())
    assert _blas_threads() == before
    with ThreadPoolExecutor(2) as pool:
        list(pool.map(inner, range(2)))
    assert depth == [2, 2] and parallel._BLAS_DEPTH == 0 and parallel._BLAS_LIMIT is None
    assert _blas_threads() == before

    @parallel.with_blas_single_thread
    def search():
        return _blas_threads()

    assert search() == [1] * len(before) and _blas_threads() == before


def test_without_threadpoolctl_the_limit_is_a_no_op(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_threadpoolctl(name, *args, **kwargs):
        if name == "threadpoolctl":
            raise ImportError("no threadpoolctl")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_threadpoolctl)
    with parallel.blas_single_thread():
        assert parallel._BLAS_LIMIT is None
    assert parallel._BLAS_DEPTH == 0


# ------------------------------------------------------------------ a task beside the search
def test_background_task_runs_on_its_own_thread_and_gives_its_result(use_threads):
    use_threads(2)
    me = threading.get_ident()

    def task(x):
        return x + 1, threading.get_ident(), parallel.thread_count()

    with parallel.background(task, 41) as t:
        value, where, inner_threads = t.result()
    assert value == 42 and where != me
    assert inner_threads == 1  # the task's own batches are not split again
    assert parallel.thread_count() == 2  # the caller's are
    with parallel.background(task, 1, large=False) as t:  # a small task runs in the caller
        assert t.result()[1] == me
    use_threads(1)
    with parallel.background(task, 1) as t:  # no thread to spare
        assert t.result()[1] == me


def test_background_task_raises_in_the_caller_and_is_joined_on_leaving(use_threads):
    use_threads(2)
    started, finished = threading.Event(), threading.Event()

    def fails():
        raise ArithmeticError("boundary through a pole")

    with parallel.background(fails) as t:
        with pytest.raises(ArithmeticError, match="boundary through a pole"):
            t.result()

    def slow():
        started.set()
        finished.wait(0.2)
        finished.set()

    before = set(threading.enumerate())
    with pytest.raises(KeyError):
        with parallel.background(slow):
            started.wait(10)
            raise KeyError("the search failed")  # leaving the block waits for the task
    assert finished.is_set()
    assert set(threading.enumerate()) <= before  # the task's thread has ended


def test_count_beside_the_scan_gives_the_same_count_and_warns_the_same(monkeypatch, use_threads):
    """The 12-wheel train: the count on its own thread is the count in the caller, and a count that
    fails (a boundary through a pole) is still reported as a warning, not an error."""
    model = train(12)
    counts = {}
    for threads in (1, 2):
        use_threads(threads)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            counts[threads] = resonances(model, undamped=True).count
    assert counts[1] == counts[2] == 12

    def boundary_through_a_pole(*args):
        raise ArithmeticError("pole_count: det A is singular on the boundary")

    monkeypatch.setattr(pole_search, "piecewise_count", boundary_through_a_pole)
    use_threads(2)
    with pytest.warns(RuntimeWarning, match="singular on the boundary"):
        r = resonances(model, undamped=True)
    assert r.count is None and r.poles_hz.size == 12


@pytest.mark.slow
def test_the_memory_estimate_bounds_the_48_wheel_search_on_two_threads(use_threads):
    """Three pieces in flight (two of the scan, one of the count): the peak traced by tracemalloc over
    every thread stays below the estimate behind the up-front refusal."""
    import tracemalloc

    from symbogie.analysis.tolerance import resonance_search_bytes

    use_threads(2)
    model = train(48)
    resonances(train(12), undamped=True)  # kernels and caches outside the measurement
    tracemalloc.start()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            resonances(model, undamped=True)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    estimate = resonance_search_bytes(model, 5.0, 200.0)
    assert peak < estimate < 4 * peak, (peak, estimate)


def test_the_mpmath_fallback_gives_the_same_rows_from_two_threads_at_once():
    """Rows recomputed in mpmath (a lightly damped track at its critical speed) from two threads at
    once equal the rows computed one after the other, and mpmath's precision is left as it was.
    (mpmath's working precision is one for the process, so precision._MPMATH_LOCK lets one thread
    refine at a time; a race would need many long refined rows in both threads, which this
    case does not have: it guards the results, not the lock's timing.)"""
    import mpmath as mp

    from symbogie.analysis.dispersion import critical_speeds
    from symbogie.numeric import precision
    from symbogie.numeric.green import track_roots

    track = presets.one_layer().with_damping_scaled(1e-10)
    V = critical_speeds(track).lowest
    omegas = [np.linspace(0.0, 2.0, 5), np.linspace(0.1, 2.1, 5)]
    before = precision.stats()["refined"]
    serial = [track_roots(track, w, V) for w in omegas]
    assert precision.stats()["refined"] > before  # the fallback ran
    dps = mp.mp.dps
    for _ in range(3):
        with ThreadPoolExecutor(2) as pool:
            both = list(pool.map(lambda w: track_roots(track, w, V), omegas))
        for a, b in zip(serial, both):
            assert np.array_equal(a.lam, b.lam) and np.array_equal(a.residue, b.residue)
    assert mp.mp.dps == dps


def test_a_new_kernel_asked_for_by_two_threads_at_once_is_generated_once(monkeypatch, tmp_path):
    """The pieces of a split scan may both be the first to need a chain's kernel."""
    from symbogie.numeric import kernels
    from symbogie.symbolic import codegen

    monkeypatch.setenv("SYMBOGIE_CACHE_DIR", str(tmp_path))
    kernels.get_kernel.cache_clear()
    calls = []
    real = codegen.kernel_source

    def counted(chain, version):
        calls.append(chain)
        return real(chain, version)

    monkeypatch.setattr(codegen, "kernel_source", counted)
    barrier = threading.Barrier(2, timeout=30)

    def ask(_):
        barrier.wait()
        return kernels.get_kernel("EB-S-MB-S")

    try:
        with ThreadPoolExecutor(2) as pool:
            a, b = pool.map(ask, range(2))
    finally:
        kernels.get_kernel.cache_clear()
    assert a is b and calls == ["EB-S-MB-S"]
