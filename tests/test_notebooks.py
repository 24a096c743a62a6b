"""Every notebook under notebooks/ executes without an error output (nbclient, kernel python3).

The kernel is the interpreter running the tests (jupyter_client's native
``python3`` kernel), so it sees the same editable install of symbogie. Kernel
caches go to a private directory. Notebooks are committed without outputs;
that is checked too.
"""

import os
import time
from pathlib import Path
from queue import Empty

import pytest

nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed (extra 'notebooks')")
nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed (extra 'notebooks')")
pytest.importorskip("ipykernel", reason="ipykernel is not installed (extra 'notebooks')")

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))
EXPECTED = {"01_derivation", "02_paper", "03_resonances_merge", "04_model_variants", "05_speed"}
TIMEOUT = 300  # [s] per cell


def test_all_notebooks_present():
    assert {p.stem for p in NOTEBOOKS} == EXPECTED


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_is_stripped(path):
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{path.name}: outputs committed (run tools/strip_notebooks.py)"
            assert cell.execution_count is None, f"{path.name}: execution counts committed"


class _Client(nbclient.NotebookClient):
    """NotebookClient that waits for the shell reply in 1 s slices.

    With widget comm traffic the asynchronous ``shell_channel.get_msg(timeout=T)``
    sometimes misses the execute reply that has already arrived and returns only
    when ``T`` expires (jupyter/nbclient#312): an idle 300 s stall. Polling again
    every second sees the pending reply; the overall per-cell timeout is unchanged.
    """

    async def async_start_new_kernel_client(self, **kwargs):
        out = await super().async_start_new_kernel_client(**kwargs)
        channel = self.kc.shell_channel
        get_msg = channel.get_msg

        async def sliced(timeout=None):
            deadline = None if timeout is None else time.monotonic() + timeout
            while True:
                step = 1.0 if deadline is None else max(0.0, min(1.0, deadline - time.monotonic()))
                try:
                    return await get_msg(timeout=step)
                except Empty:
                    if deadline is not None and time.monotonic() >= deadline:
                        raise

        channel.get_msg = sliced
        return out


def _errors(nb) -> list[str]:
    out = []
    for i, cell in enumerate(nb.cells):
        for o in cell.get("outputs", []):
            if o.get("output_type") == "error":
                out.append(f"cell {i}: {o.get('ename')}: {o.get('evalue')}")
            elif o.get("output_type") == "stream" and o.get("name") == "stderr":
                text = o.get("text", "")
                if "Traceback" in text or "Error" in text:
                    out.append(f"cell {i} stderr: {text[:500]}")
    return out


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_executes(path, tmp_path, _private_cache):
    nb = nbformat.read(path, as_version=4)
    env_backup = os.environ.get("MPLBACKEND")
    os.environ.pop("MPLBACKEND", None)  # the notebook's own (inline) backend
    try:
        client = _Client(
            nb,
            timeout=TIMEOUT,
            kernel_name="python3",
            resources={"metadata": {"path": str(path.parent)}},
            allow_errors=True,
        )
        client.execute(env={**os.environ, "SYMBOGIE_CACHE_DIR": str(_private_cache)})
    finally:
        if env_backup is not None:
            os.environ["MPLBACKEND"] = env_backup
    errors = _errors(nb)
    assert not errors, "\n".join(errors)
    # figures are shown with the notebook's default backend (none forced): some cell displays a PNG
    kinds = {k for cell in nb.cells for o in cell.get("outputs", []) for k in o.get("data", {})}
    assert "image/png" in kinds, f"{path.name}: no figure was displayed"
