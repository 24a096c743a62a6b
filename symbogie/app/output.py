"""The application's output: a progress bar, all-or-nothing files, the JSON encoding, CSV and tables, streaming.

Shared by the subcommands (:mod:`symbogie.app.commands`), :mod:`symbogie.app.cli` and
:mod:`symbogie.app.reproduce`, which import it and never each other.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import threading
import time
from contextlib import contextmanager
from pathlib import Path

from ..results import jsonable as encode

__all__ = [
    "Progress",
    "AtomicFiles",
    "png_path",
    "save_png",
    "jsonable",
    "result_dict",
    "open_output",
    "write_json_chunks",
    "write_csv_chunks",
    "format_csv",
    "format_table",
    "table_chunks",
    "Streamed",
    "stepped",
    "SPOOL_BYTES",
    "TABLE_WIDTH",
]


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


def png_path(value, field: str = "--plot") -> Path | None:
    """The ``--plot FILE.png`` of a subcommand as a path, checked before anything is computed.

    Parameters
    ----------
    value : str or None
        The flag's value (None: no plot).
    field : str, optional
        The flag, for the messages. Default ``'--plot'``.

    Returns
    -------
    Path or None

    Raises
    ------
    ValueError
        ``"--plot: expected a .png file name, got ..."`` or ``"--plot: is a directory: ..."``.
    """
    if value is None:
        return None
    path = Path(value)
    if path.suffix.lower() != ".png":
        raise ValueError(f"{field}: expected a .png file name, got {value!r}")
    if path.is_dir():
        raise ValueError(f"{field}: is a directory: {value!r}")
    return path


def save_png(fig, path: Path, field: str = "--plot") -> None:
    """Write ``fig`` to ``path`` as PNG atomically (:class:`AtomicFiles`: nothing is left on an error) and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : Path
        From :func:`png_path`; its folder must exist.
    field : str, optional
        The flag, for the messages. Default ``'--plot'``.

    Raises
    ------
    ValueError
        If the folder does not exist or cannot be written (naming ``field``).
    """
    import matplotlib.pyplot as plt

    try:
        with AtomicFiles(path.parent if str(path.parent) else ".", field=field, create=False) as files:
            fig.savefig(files.path(path.name), format="png", dpi=120)
    finally:
        plt.close(fig)


def jsonable(obj):
    """A JSON-ready copy of ``obj``: the one JSON encoding of symbogie's results (docs/conventions.md).

    Arrays become (nested) lists, NumPy scalars Python numbers, and every complex number the pair
    ``[re, im]``, so a complex array of shape ``S`` becomes nested lists of shape ``S + (2,)``.
    The implementation is :func:`symbogie.results.jsonable` (the result family's base, so that
    the result objects' ``to_dict()`` use the same one); this name is the application's entry.

    Parameters
    ----------
    obj : object
        Nested dicts, lists, tuples, NumPy arrays and scalars.

    Returns
    -------
    object
        The same structure made of JSON types.
    """
    return encode(obj)


#: Units of the FRF's quantities, as written by :func:`result_dict`.


def result_dict(result) -> dict:
    """The JSON-ready dict of an analysis result: ``result.to_dict()`` through :func:`jsonable`.

    The single conversion the command line uses for its JSON and CSV: every result of the
    family (``FRF``, ``Resonances``, ``DampingStudy``, the array results, ...) has ``to_dict()``.

    Parameters
    ----------
    result : object
        A result with ``to_dict()``.

    Returns
    -------
    dict
        JSON types only.

    Raises
    ------
    TypeError
        For an object without ``to_dict()``.
    """
    if hasattr(result, "to_dict"):
        return jsonable(result.to_dict())
    raise TypeError(f"result: expected an analysis result with to_dict(), got {type(result).__name__}")


# -- streamed output ------------------------------------------------------------------------------
#: Bytes of output held in memory before the buffer of :func:`open_output` spills to a temporary file.
SPOOL_BYTES = 8 * 2**20


@contextmanager
def open_output(output=None, field: str = "--output"):
    """A text file to write a command's output to, all-or-nothing.

    With ``output`` a path, the file is a hidden temporary next to it (:class:`AtomicFiles`),
    renamed to ``output`` when the block ends normally; without, a buffer (in memory up to
    :data:`SPOOL_BYTES`, then a temporary file) copied to stdout at the end. Leaving the block by
    an exception writes nothing. Long outputs are thus streamed chunk by chunk with bounded memory.

    Parameters
    ----------
    output : str or os.PathLike, optional
        Target file; its directory must exist. Default: stdout.
    field : str
        Option name used in error messages.

    Yields
    ------
    file
        A writable text file (UTF-8, ``\n`` line ends).

    Raises
    ------
    ValueError
        If ``output`` is a directory or its directory does not exist or is not writable.
    """
    if output is None:
        with tempfile.SpooledTemporaryFile(max_size=SPOOL_BYTES, mode="w+", encoding="utf-8", newline="\n") as buf:
            yield buf
            buf.seek(0)
            shutil.copyfileobj(buf, sys.stdout)
            sys.stdout.flush()
        return
    p = Path(output)
    if p.is_dir():
        raise ValueError(f"{field}: is a directory: {str(p)!r}")
    with AtomicFiles(p.parent if str(p.parent) else Path("."), field=field, create=False) as files:
        with open(files.path(p.name), "w", encoding="utf-8", newline="\n") as fh:
            yield fh


def _spool():
    return tempfile.SpooledTemporaryFile(max_size=SPOOL_BYTES, mode="w+", encoding="utf-8", newline="\n")


def write_json_chunks(fh, head: dict, chunks, grid, indent: str = " ") -> None:
    """Write one JSON object whose grid arrays arrive in chunks (memory: one chunk at a time).

    Each chunk is a dict (already :func:`jsonable`) holding, for every key in ``grid``, the next
    rows of its array; its other keys are taken from the first chunk. The rows of each grid key
    go to their own spooled buffer and are joined at the end, so the text parses to the same
    object as ``json.dumps`` of the whole result.

    Parameters
    ----------
    fh : file
        Text file to write to.
    head : dict
        Leading keys and their values (written as they are).
    chunks : iterable of dict
        Successive pieces of the result.
    grid : sequence of str
        The keys whose arrays are concatenated over the chunks (along their first axis).
    indent : str, optional
        Indentation of the keys.
    """
    import json

    keys, values = list(head), dict(head)
    spools = {k: _spool() for k in grid}
    counts = dict.fromkeys(grid, 0)
    try:
        for i, chunk in enumerate(chunks):
            if i == 0:
                for k, v in chunk.items():
                    if k not in keys:
                        keys.append(k)
                    if k not in grid:
                        values.setdefault(k, v)
            for k in grid:
                for row in chunk.get(k, ()):
                    spools[k].write((",\n" if counts[k] else "\n") + indent * 2 + json.dumps(row))
                    counts[k] += 1
        fh.write("{")
        for i, k in enumerate(keys):
            fh.write(("," if i else "") + "\n" + indent + json.dumps(k) + ": ")
            if k not in spools:
                fh.write(json.dumps(values[k]))
                continue
            fh.write("[")
            spools[k].seek(0)
            shutil.copyfileobj(spools[k], fh)
            fh.write(("\n" + indent if counts[k] else "") + "]")
        fh.write("\n}\n")
    finally:
        for sp in spools.values():
            sp.close()


def write_csv_chunks(fh, header, blocks) -> None:
    """Write a CSV table whose rows arrive in blocks of floats, each value in full precision.

    Parameters
    ----------
    fh : file
        Text file to write to.
    header : sequence of str
        Column names.
    blocks : iterable of array_like, shape (n_rows, n_columns)
        Successive rows; values written with :func:`repr` (shortest text that round-trips).
    """
    import numpy as np

    fh.write(",".join(header) + "\n")
    for block in blocks:
        rows = np.asarray(block, dtype=float).tolist()
        fh.write("".join(",".join(map(repr, row)) + "\n" for row in rows))


# -- text formats ---------------------------------------------------------------------------------
def format_csv(header, rows) -> str:
    """CSV text: a header line, then one line per row, numbers in full precision (:func:`repr`).

    Parameters
    ----------
    header : sequence of str
        Column names.
    rows : iterable of sequence
        Numbers (or strings, written as they are).

    Returns
    -------
    str
    """
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")  # quotes a string cell that holds a comma or a quote
    w.writerow(header)
    for row in rows:
        w.writerow([v if isinstance(v, str) else repr(float(v)) for v in row])
    return buf.getvalue()


def format_table(header, rows, fmt="{:.6g}", width: int | None = None) -> str:
    """A plain-text table, columns right-aligned, a rule under the header.

    Parameters
    ----------
    header : sequence of str
        Column titles (with units).
    rows : iterable of sequence
        Numbers (formatted with ``fmt``) or strings.
    fmt : str, optional
        Format of the numbers. Default six significant digits.
    width : int, optional
        Fixed column width (for tables printed in chunks); default the widest cell of each column.

    Returns
    -------
    str
    """
    cells = [list(header)] + [[fmt.format(v) if not isinstance(v, str) else v for v in row] for row in rows]
    if width is None:
        widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
    else:
        widths = [max(width, len(h)) for h in header]
    lines = ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines) + "\n"


#: Column width of the tables printed chunk by chunk.
TABLE_WIDTH = 12


def table_chunks(header, blocks):
    """Table text in pieces: the header, then the rows of each block (fixed column width :data:`TABLE_WIDTH`).

    Parameters
    ----------
    header : sequence of str
        Column titles (with units).
    blocks : iterable of list of sequence
        Successive rows of the table.

    Yields
    ------
    str
        The header and the first block's rows, then each further block's rows.
    """
    first = True
    for block in blocks:
        text = format_table(header, block, width=TABLE_WIDTH)
        yield text if first else text.split("\n", 2)[2]
        first = False
    if first:
        yield format_table(header, [], width=TABLE_WIDTH)


class Streamed:
    """A command's output, written chunk by chunk by ``write(fh)`` (see :func:`open_output`).

    Parameters
    ----------
    write : callable
        ``write(fh)`` writes the whole output to the text file ``fh``.
    """

    def __init__(self, write):
        self.write = write


def stepped(items, total: int, progress, label: str):
    """``items`` with a progress bar (:class:`Progress`) stepping once per item.

    Parameters
    ----------
    items : iterable
        The chunks of a computation.
    total : int
        Their number (the length of the bar).
    progress : bool or None
        Draw the bar (``--progress``); None: only if stderr is a terminal.
    label : str
        Text before ``k/total`` on the bar.

    Yields
    ------
    object
        The items of ``items``, in order.
    """
    with Progress(max(total, 1), progress) as bar:
        for k, item in enumerate(items):
            bar.step(f"{label} {k + 1}/{total}")
            yield item
