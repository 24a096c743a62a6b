"""The options of symbogie/config.py: set, restored by a ``with`` block, refused when unknown or bad, and read."""

from __future__ import annotations

import numpy as np
import pytest

import symbogie
from symbogie.config import OPTION_NAMES
from symbogie.model import presets
from symbogie.numeric import parallel
from symbogie.numeric.green import track_roots

DEFAULTS = {"fast_path": True, "auto_precision": True, "threads": None, "blas_single_thread": True}


def test_defaults_and_a_block_restores_the_old_values_also_nested_and_after_an_error():
    assert {n: symbogie.get_option(n) for n in OPTION_NAMES} == DEFAULTS
    with symbogie.options(threads=1, fast_path=False):
        assert symbogie.get_option("threads") == 1 and symbogie.get_option("fast_path") is False
        with symbogie.options(threads=2):
            assert symbogie.get_option("threads") == 2 and symbogie.get_option("fast_path") is False
        assert symbogie.get_option("threads") == 1
    assert {n: symbogie.get_option(n) for n in OPTION_NAMES} == DEFAULTS
    with pytest.raises(KeyError):
        with symbogie.options(auto_precision=False):
            raise KeyError("inside")
    assert symbogie.get_option("auto_precision") is True


def test_a_call_without_a_block_stays_set():
    try:
        symbogie.options(threads=1)
        assert symbogie.get_option("threads") == 1 and parallel.thread_count() == 1
    finally:
        symbogie.options(threads=None)
    assert symbogie.get_option("threads") is None


@pytest.mark.parametrize(
    "settings, message",
    [
        ({"fast_paht": False}, r"options: 'fast_paht' is not an option \(the options are fast_path, "),
        ({"threads": 0}, r"options\.threads: expected None or an integer >= 1, got 0"),
        ({"threads": True}, r"options\.threads: expected None or an integer >= 1, got True"),
        ({"threads": 1.5}, r"options\.threads: expected None or an integer >= 1, got 1\.5"),
        ({"fast_path": 1}, r"options\.fast_path: expected True or False, got 1"),
        ({"blas_single_thread": "no"}, r"options\.blas_single_thread: expected True or False, got 'no'"),
    ],
)
def test_an_unknown_name_or_a_bad_value_is_refused_and_changes_nothing(settings, message):
    with pytest.raises(ValueError, match=message):
        symbogie.options(**({"auto_precision": False} | settings))  # the good value is not set either
    assert {n: symbogie.get_option(n) for n in OPTION_NAMES} == DEFAULTS
    with pytest.raises(ValueError, match=r"get_option: 'thread' is not an option"):
        symbogie.get_option("thread")


def test_fast_path_off_takes_the_robust_path_and_gives_the_same_roots():
    """Every frequency of a dense grid is certified on the fast path; with the option off, every one
    comes from the eigenvalue path, and the residues agree to the roots' accuracy (1e-9 relative)."""
    track = presets.mazilu_gheti_track()
    w = 2 * np.pi * np.linspace(10.0, 300.0, 400)
    fast = track_roots(track, w, 60.0)
    with symbogie.options(fast_path=False):
        robust = track_roots(track, w, 60.0)
    assert not fast.fallback.any() and robust.fallback.all()
    key = lambda r: np.sort_complex(np.where(r.left, r.residue, 0))  # noqa: E731
    np.testing.assert_allclose(key(robust), key(fast), rtol=1e-9, atol=1e-9 * np.abs(fast.residue).max())


def test_blas_single_thread_off_leaves_the_blas_alone():
    threadpoolctl = pytest.importorskip("threadpoolctl")

    def blas():
        return [d["num_threads"] for d in threadpoolctl.threadpool_info() if d["user_api"] == "blas"]

    before = blas()
    with symbogie.options(blas_single_thread=False):
        with parallel.blas_single_thread():
            assert blas() == before and parallel._BLAS_DEPTH == 0
    with parallel.blas_single_thread():
        assert all(n == 1 for n in blas())
    assert blas() == before
