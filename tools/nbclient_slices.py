"""Work around jupyter/nbclient#312: wait for a cell's shell reply in 1 s slices.

With widget comm traffic the asynchronous ``shell_channel.get_msg(timeout=T)``
sometimes misses an execute reply that has already arrived and returns only
when ``T`` expires: an idle stall of the whole cell timeout. Polling again
every second sees the pending reply; the overall per-cell timeout is unchanged.

Used by ``tests/test_notebooks.py`` and by ``docs/conf.py`` (myst-nb executes
the notebooks with nbclient too). :func:`install` patches
:class:`nbclient.NotebookClient` in place; calling it twice is harmless.
"""

import time
from queue import Empty


def _sliced(get_msg):
    async def sliced(timeout=None):
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            step = 1.0 if deadline is None else max(0.0, min(1.0, deadline - time.monotonic()))
            try:
                return await get_msg(timeout=step)
            except Empty:
                if deadline is not None and time.monotonic() >= deadline:
                    raise

    return sliced


def install() -> None:
    """Patch ``NotebookClient.async_start_new_kernel_client`` to slice the shell-reply wait."""
    import nbclient

    cls = nbclient.NotebookClient
    if getattr(cls, "_symbogie_sliced", False):
        return
    original = cls.async_start_new_kernel_client

    async def start(self, **kwargs):
        out = await original(self, **kwargs)
        channel = self.kc.shell_channel
        channel.get_msg = _sliced(channel.get_msg)
        return out

    cls.async_start_new_kernel_client = start
    cls._symbogie_sliced = True
