"""Output helpers of the application layer: a progress bar, all-or-nothing files, JSON encoding.

Shared by :mod:`symbogie.app.cli` and :mod:`symbogie.app.reproduce` (carried out of
``cli`` so that the two do not import each other).
"""

from __future__ import annotations

import os
import sys
import tempfile
import threading
import time
from pathlib import Path

__all__ = ["Progress", "AtomicFiles", "jsonable"]


# -- progress -------------------------------------------------------------------------------------
class Progress:
    """A small progress bar on stderr: ``[#####-----] 3/8 label  4.2 s``.

    Drawn by a background thread so that single long calls still show elapsed
    time; nothing is drawn for tasks that finish within ``delay`` seconds, and
    the line is erased at the end (stderr is left as it was).

    Parameters
    ----------
    total : int
        Number of steps.
    enabled : bool or None
        Draw at all; ``None`` means "if the stream is a terminal".
    stream : file, optional
        Default ``sys.stderr``.
    delay : float
        Seconds before the first draw [s].
    width : int
        Width of the bar in characters.
    """

    def __init__(self, total: int, enabled: bool | None = None, stream=None, delay: float = 0.5, width: int = 24):
        self.stream = sys.stderr if stream is None else stream
        if enabled is None:
            enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = enabled
        self.total = max(int(total), 1)
        self.done = 0
        self.label = ""
        self.delay = delay
        self.width = width
        self.drawn = False
        self._t0 = time.monotonic()
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = None

    def __enter__(self):
        self._t0 = time.monotonic()
        if self.enabled:
            self._thread = threading.Thread(target=self._run, daemon=True)
            self._thread.start()
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def step(self, label: str) -> None:
        """Start the next step (the previous one counts as done).

        Parameters
        ----------
        label : str
            Shown after the step count.
        """
        with self._lock:
            if self.label:
                self.done = min(self.done + 1, self.total)
            self.label = label

    def render(self) -> str:
        """The current bar as one line of text, without the carriage return."""
        frac = self.done / self.total
        n = int(round(frac * self.width))
        elapsed = time.monotonic() - self._t0
        return f"[{'#' * n}{'-' * (self.width - n)}] {self.done}/{self.total} {self.label}  {elapsed:4.1f} s"

    def _draw(self) -> None:
        with self._lock:
            line = self.render()
        self.stream.write("\r" + line.ljust(79)[:120])
        self.stream.flush()
        self.drawn = True

    def _run(self) -> None:
        if self._stop.wait(self.delay):
            return
        while not self._stop.is_set():
            self._draw()
            self._stop.wait(0.1)

    def close(self) -> None:
        """Stop drawing and erase the bar's line (idempotent)."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        if self.drawn:
            self.stream.write("\r" + " " * 120 + "\r")
            self.stream.flush()
            self.drawn = False


# -- atomic output ----------------------------------------------------------------------------------
def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class AtomicFiles:
    """Write several files into a directory all-or-nothing.

    :meth:`path` hands out a temporary name (a hidden file in the target
    directory); :meth:`commit` renames every temporary to its final name;
    leaving the ``with`` block by an exception removes the temporaries (and the
    directory, if this object created it and it is empty).

    Parameters
    ----------
    directory : str or os.PathLike
        Target directory.
    field : str
        Name of the option that gave it, used in error messages.
    create : bool
        Create the directory (and parents) if it does not exist; otherwise a
        missing directory is an error.
    """

    def __init__(self, directory, field: str = "--out", create: bool = True):
        self.directory = Path(directory)
        self.field = field
        self.create = create
        self.created = False
        self.pending: list[tuple[Path, Path]] = []

    def __enter__(self):
        d = self.directory
        if d.exists() and not d.is_dir():
            raise ValueError(f"{self.field}: not a directory: {str(d)!r}")
        if not d.exists() and not self.create:
            raise ValueError(f"{self.field}: directory {str(d)!r} does not exist")
        if not d.exists():
            try:
                d.mkdir(parents=True)
            except OSError as exc:
                raise ValueError(f"{self.field}: cannot create directory {str(d)!r} ({exc.strerror})") from None
            self.created = True
        if not os.access(d, os.W_OK | os.X_OK):
            raise ValueError(f"{self.field}: directory {str(d)!r} is not writable")
        return self

    def path(self, name: str) -> Path:
        """A temporary path that :meth:`commit` renames to ``directory / name``.

        Parameters
        ----------
        name : str
            Final file name inside the directory.

        Returns
        -------
        pathlib.Path
            A hidden, empty file in the directory, to be written by the caller.
        """
        fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".partial", dir=self.directory)
        os.close(fd)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file ordinary permissions
        self.pending.append((Path(tmp), self.directory / name))
        return Path(tmp)

    def write_text(self, name: str, text: str) -> None:
        """Write ``text`` (UTF-8) to a temporary that :meth:`commit` renames to ``name``.

        Parameters
        ----------
        name : str
            Final file name inside the directory.
        text : str
            Content.
        """
        self.path(name).write_text(text, encoding="utf-8")

    def commit(self) -> list[Path]:
        """Rename every temporary to its final name; returns the final paths."""
        done = []
        for tmp, final in self.pending:
            os.replace(tmp, final)
            done.append(final)
        self.pending = []
        return done

    def discard(self) -> None:
        """Remove every temporary (and the directory, if created here and left empty)."""
        for tmp, _ in self.pending:
            try:
                tmp.unlink()
            except FileNotFoundError:
                pass
        self.pending = []
        if self.created:
            try:
                self.directory.rmdir()
            except OSError:
                pass

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None:
            self.discard()
        else:
            self.commit()
        return False


def jsonable(obj):
    """A JSON-ready copy of ``obj``: arrays to lists, NumPy scalars to Python, complex to ``{"real", "imag"}``.

    Parameters
    ----------
    obj : object
        Nested dicts, lists, tuples, NumPy arrays and scalars.

    Returns
    -------
    object
        The same structure made of JSON types.
    """
    import numpy as np

    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, complex | np.complexfloating):
        return {"real": float(obj.real), "imag": float(obj.imag)}
    if isinstance(obj, np.generic):
        return obj.item()
    return obj
