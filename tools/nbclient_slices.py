"""Work around jupyter/nbclient#312: wait for kernel messages in 1 s slices.

With widget comm traffic jupyter_client's asynchronous
``AsyncZMQSocketChannel.get_msg(timeout=T)`` sometimes misses a reply that
has already arrived and returns only when ``T`` expires: an idle stall of the
whole cell timeout (or forever, where the caller passes no timeout, as Voila's
executor does). Polling again every second sees the pending reply; the overall
timeout is unchanged.

:func:`install` patches the channel class itself, so every client in the
process gets it: nbclient in ``tests/endtoend/test_notebooks.py``, myst-nb in
``docs/conf.py`` and Voila in ``tests/endtoend/test_browser.py``. Calling it twice is
harmless.
"""

import time
from queue import Empty


def install() -> None:
    """Patch ``AsyncZMQSocketChannel.get_msg`` to wait in 1 s slices."""
    from jupyter_client.channels import AsyncZMQSocketChannel

    if getattr(AsyncZMQSocketChannel, "_symbogie_sliced", False):
        return
    get_msg = AsyncZMQSocketChannel.get_msg

    async def sliced(self, timeout=None):
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            step = 1.0 if deadline is None else max(0.0, min(1.0, deadline - time.monotonic()))
            try:
                return await get_msg(self, timeout=step)
            except Empty:
                if deadline is not None and time.monotonic() >= deadline:
                    raise

    AsyncZMQSocketChannel.get_msg = sliced
    AsyncZMQSocketChannel._symbogie_sliced = True
