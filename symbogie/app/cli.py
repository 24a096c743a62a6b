"""The ``symbogie`` command line: ``main``, the parser and what an error prints.

Subcommands (``symbogie SUBCOMMAND --help`` for details, units included)::

    symbogie reproduce [--out DIR]                 the paper's figures, the corrected resonances, the audit
    symbogie frf MODEL [--fmin F --fmax F --n N | --freq F,F,...] [--load-at X0] [--harmonics H] [--json | --csv]
    symbogie deflection MODEL [--x X,X,...] [--speed V] [--json | --csv]
    symbogie resonances MODEL [--undamped] [--fmin F] [--fmax F] [--json]
    symbogie receptance MODEL [--freq F,F,...] [--x X,X,...] [--speed V] [--load-at X0] [--json | --csv]
    symbogie sleepers MODEL [--speed V] [--harmonics H] [--load-at X0] [--json | --csv | --plot F.png]
    symbogie derive MODEL [--latex]
    symbogie audit [--json]
    symbogie critical | simulate | sweep | sweep-speed ...

Each lives in its own module of :mod:`symbogie.app.commands` (their flags are read by
:mod:`symbogie.app.args`, their output written by :mod:`symbogie.app.output`); this module
assembles the parser from them and runs one. ``MODEL`` is a TOML model file (keys in
:mod:`symbogie.model.io`) or the name of a preset: ``mazilu-gheti`` (the paper's printed set),
``mazilu-gheti-one-layer``, ``mazilu-gheti-three-layer``, ``two-bogies``, ``ballasted-sleepers``
(a track on discrete supports: ``receptance``, ``frf`` and ``sleepers`` take it, the analyses of a
continuous track refuse it naming ``track.spacing``). An existing file of that name wins over a
preset.

Bad input never gives a traceback: one line ``symbogie: error: <field>: <message>`` on stderr
and exit status 2; a value outside its documented valid range (docs/limits.md) is refused up
front with the range. Output (stdout or ``--output FILE``) is computed and written in chunks
(:data:`symbogie.app.args.CHUNK_ELEMENTS`) into a buffer or a temporary file and appears only
when everything succeeded, so an error leaves nothing half-written and memory stays bounded.
A missing optional extra (scipy for ``simulate``, dask/xarray/zarr for ``sweep``) is the user's
setup, not a bug: one line naming the extra to install (``pip install 'symbogie[timedomain]'``),
exit status 2 (:func:`symbogie.model.validate.missing_extra`). A list flag given as separate values
(``--freq 10 20 30``) is refused with the comma form to use (:func:`comma_hint`).
Anything else that goes wrong is a bug: one line saying so, with the version and where to
report it, exit status 1; ``--debug`` adds the traceback.
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
import warnings
from pathlib import Path

from ..model.validate import missing_extra
from .output import Streamed, open_output

__all__ = ["main", "build_parser", "comma_hint", "CLIError", "BUG_REPORT", "LIST_OPTIONS"]

PROG = "symbogie"
#: Where to report a bug (named by the last-resort error line).
BUG_REPORT = "the symbogie issue tracker (see README.md), with the command line and the output of --debug"


class CLIError(Exception):
    """Bad command-line input; the message is ``<field>: <problem>``."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (raised, printed by :func:`main`)."""

    def error(self, message):  # noqa: D401 - argparse API
        raise CLIError(message)


# -- parser --------------------------------------------------------------------------------------------
def _parents() -> dict:
    """The shared parent parsers: 'common' (--progress), 'fmt' (--json/--csv), 'out' (--output)."""
    common = _Parser(add_help=False)
    common.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress bar on stderr (default: only if stderr is a terminal)",
    )
    out = _Parser(add_help=False)
    out.add_argument("--output", "-o", metavar="FILE", help="write to FILE (atomically) instead of stdout")
    fmt = _Parser(add_help=False)
    g = fmt.add_mutually_exclusive_group()
    g.add_argument("--json", action="store_true", help="JSON output (full precision; complex numbers as [re, im])")
    g.add_argument("--csv", action="store_true", help="CSV output (full precision)")
    return {"common": common, "fmt": fmt, "out": out}


def build_parser() -> argparse.ArgumentParser:
    """The ``symbogie`` argument parser, with every subcommand of :mod:`symbogie.app.commands`.

    Returns
    -------
    argparse.ArgumentParser
        Its errors raise :class:`CLIError` (printed as one line by :func:`main`).
    """
    from .. import __version__
    from . import commands  # one module per subcommand

    parser = _Parser(
        prog=PROG,
        description="Vertical dynamics of a railway bogie moving on a track (moving-frame Green's functions). "
        "SI units throughout: frequencies [Hz], positions [m], speeds [m/s].",
        epilog="Run 'symbogie reproduce' to reproduce the paper; 'symbogie SUBCOMMAND --help' for details.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    parser.add_argument("--debug", action="store_true", help="on an internal error, print the traceback too")
    sub = parser.add_subparsers(dest="command", metavar="SUBCOMMAND", parser_class=_Parser)
    sub.required = True
    parents = _parents()
    for module in commands.modules():
        before = set(sub.choices)
        module.add_parser(sub, parents)
        for name in set(sub.choices) - before:
            sub.choices[name].set_defaults(func=module.run)
    return parser


def _one_line(message: str) -> str:
    return " ".join(str(message).split())


_VALUE_OPTIONS = ("--freq", "--x", "--speed", "--fmin", "--fmax", "--n")
#: Flags whose value is one comma-separated list (``--freq 10,20,30``), not several arguments.
LIST_OPTIONS = ("--freq", "--x")


def _join_negative_values(argv: list[str]) -> list[str]:
    """``['--x', '-3,1']`` -> ``['--x=-3,1']``: argparse would take ``-3,1`` for an option."""
    out, i = [], 0
    while i < len(argv):
        a = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else None
        if (
            a in _VALUE_OPTIONS
            and nxt is not None
            and len(nxt) > 1
            and nxt[0] == "-"
            and (nxt[1].isdigit() or nxt[1] in ".i")
        ):
            out.append(f"{a}={nxt}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def comma_hint(message: str, argv: list[str]) -> str:
    """``message``, or for a list flag given several values (``--freq 10 20 30``) the comma form to use instead.

    Parameters
    ----------
    message : str
        The parser's error (``"unrecognized arguments: 20 30"``).
    argv : list of str
        The arguments as parsed (negative values already joined to their flag, ``--x=-3``).

    Returns
    -------
    str
        ``"--freq: takes one comma-separated list, not separate values: --freq 10,20,30 (unrecognized
        arguments: 20 30)"``, or ``message`` unchanged where no list flag is followed by the unrecognized values.
    """
    prefix = "unrecognized arguments: "
    if not message.startswith(prefix):
        return message
    extra = set(message[len(prefix):].split())
    for i, a in enumerate(argv):
        flag, eq, value = a.partition("=")
        if flag not in LIST_OPTIONS:
            continue
        j = i + 1 if eq else i + 2
        first = value if eq else (argv[i + 1] if i + 1 < len(argv) else "")
        tail = []
        while j < len(argv) and argv[j] in extra and not argv[j].startswith("--"):
            tail.append(argv[j])
            j += 1
        if first and tail:
            return (f"{flag}: takes one comma-separated list, not separate values: {flag} {','.join([first] + tail)} "
                    f"({message})")
    return message


def _emit(result, output) -> None:
    """Write a command's result (text or :class:`Streamed`) to stdout or, atomically, to ``output``."""
    with open_output(output) as fh:
        if isinstance(result, Streamed):
            result.write(fh)
        else:
            text = str(result)
            fh.write(text if text.endswith("\n") else text + "\n")


def _warn_once(caught) -> None:
    """The numerical notes of a computation, one line each (after the output, never a traceback)."""
    seen = set()
    for w in caught:
        line = f"{PROG}: warning: {_one_line(w.message)}"
        if line not in seen:
            seen.add(line)
            sys.stderr.write(line + "\n")


def _bug(exc: BaseException, debug: bool) -> int:
    """The last-resort report of an unexpected exception: one line (the traceback with ``--debug``), status 1."""
    from .. import __version__

    if debug:
        traceback.print_exception(exc, file=sys.stderr)
    where = ""
    tb = traceback.extract_tb(exc.__traceback__)
    if tb:
        where = f" at {Path(tb[-1].filename).name}:{tb[-1].lineno}"
    sys.stderr.write(
        f"{PROG}: internal error (a bug in symbogie {__version__}, Python {sys.version.split()[0]}): "
        f"{type(exc).__name__}: {_one_line(exc)}{where}; please report it to {BUG_REPORT}"
        + ("" if debug else "; rerun with --debug for the traceback")
        + "\n"
    )
    return 1


def _run(args, debug: bool) -> int:
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            _emit(args.func(args), getattr(args, "output", None))
        _warn_once(caught)
    except (ValueError, CLIError) as exc:
        sys.stderr.write(f"{PROG}: error: {_one_line(exc)}\n")
        return 2
    except BrokenPipeError:  # e.g. piped into `head`: stop quietly
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 0
    except OSError as exc:
        where = exc.filename if exc.filename else "output"
        sys.stderr.write(f"{PROG}: error: {where}: {_one_line(exc.strerror or exc)}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"{PROG}: interrupted\n")
        return 130
    except ImportError as exc:  # a module of an optional extra not installed: the user's setup, not a bug
        missing = missing_extra(exc, f"{PROG} {args.command}")
        if missing is None:
            return _bug(exc, debug)
        sys.stderr.write(f"{PROG}: error: {_one_line(missing)}\n")
        return 2
    except Exception as exc:  # noqa: BLE001 - the last resort: a bug, reported in one line
        return _bug(exc, debug)
    return 0


def main(argv=None) -> int:
    """Run the ``symbogie`` command line.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; default ``sys.argv[1:]``. ``--debug`` may appear
        anywhere.

    Returns
    -------
    int
        Exit status: 0 success, 2 bad input or a missing optional extra (one line
        ``symbogie: error: ...`` on stderr, no output), 1 an internal error (one line saying it
        is a bug, with the version and where to report it; the traceback too with ``--debug``),
        130 interrupted.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    argv = [a for a in argv if a != "--debug"]
    joined = _join_negative_values(argv)
    try:
        parser = build_parser()
        args = parser.parse_args(joined)
    except CLIError as exc:
        sys.stderr.write(f"{PROG}: error: {_one_line(comma_hint(str(exc), joined))}\n")
        return 2
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0)
    except Exception as exc:  # noqa: BLE001 - a subcommand module that fails to load is a bug too
        return _bug(exc, debug)
    return _run(args, debug)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
