"""Shared fixtures: reset mpmath precision, close figures, keep the kernel cache private."""

import mpmath
import pytest
from hypothesis import settings

settings.register_profile("default", deadline=None, derandomize=True, print_blob=True)
settings.load_profile("default")


@pytest.fixture(autouse=True)
def _reset_mpmath():
    dps = mpmath.mp.dps
    yield
    mpmath.mp.dps = dps


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import sys

    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")


@pytest.fixture(autouse=True, scope="session")
def _private_cache(tmp_path_factory):
    import os

    path = tmp_path_factory.mktemp("kernel-cache")
    old = os.environ.get("SYMBOGIE_CACHE_DIR")
    os.environ["SYMBOGIE_CACHE_DIR"] = str(path)
    yield path
    if old is None:
        os.environ.pop("SYMBOGIE_CACHE_DIR", None)
    else:
        os.environ["SYMBOGIE_CACHE_DIR"] = old


@pytest.fixture(scope="session")
def _executed_notebooks(tmp_path_factory):
    """The folder where this run keeps each notebook's one execution (tests/endtoend/notebook_run.py).

    Inside pytest's temporary tree, which pytest cleans up: under pytest-xdist each worker has its own
    base (``.../pytest-N/popen-gwK``) and the workers share their parent, the run's.
    """
    import os

    base = tmp_path_factory.getbasetemp()
    folder = (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / "executed-notebooks"
    folder.mkdir(exist_ok=True)
    return folder
