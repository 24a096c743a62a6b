"""The command line's flags read into checked values: numbers, lists, the model, the grids in chunks.

Every subcommand of :mod:`symbogie.app.commands` reads its flags with these functions, so
that a flag means the same and is refused with the same message everywhere. Bad input
raises ValueError ``"<flag>: <problem>"`` (printed as one line by :mod:`symbogie.app.cli`,
exit status 2); a value outside its documented valid range (docs/limits.md) is refused up
front with the range.

Long requests are computed in chunks of at most :data:`CHUNK_ELEMENTS` complex values
(:func:`rows_per_chunk`), so that memory stays bounded whatever the grid:
:func:`grid_chunks` gives ``numpy.linspace(fmin, fmax, n)`` in pieces, the same numbers,
never all at once.
"""

from __future__ import annotations

import math
from pathlib import Path

__all__ = [
    "parse_floats",
    "parse_number",
    "parse_count",
    "parse_harmonics",
    "parse_load_position",
    "nonnegative",
    "parse_positions",
    "model_from_args",
    "frequencies_from_args",
    "grid_chunks",
    "list_chunks",
    "rows_per_chunk",
    "MODEL_HELP",
    "SPEED_HELP",
    "LOAD_AT_HELP",
    "CHUNK_ELEMENTS",
    "CHUNK_ROWS",
    "N_MAX",
]

#: Complex values computed per chunk of a streamed output (frequencies x wheels^2, or x positions).
CHUNK_ELEMENTS = 2**18
#: Most rows (frequencies or positions) per chunk.
CHUNK_ROWS = 8192
#: Most frequencies of one ``frf`` call (about 5 GB of CSV).
N_MAX = 10_000_000

#: Help text of the ``MODEL`` argument.
MODEL_HELP = (
    "a TOML model file (SI units; keys [rail], [[support]], [vehicle], see symbogie.model.io) "
    "or a preset name: mazilu-gheti (the paper's printed set), mazilu-gheti-one-layer, "
    "mazilu-gheti-three-layer, two-bogies, ballasted-sleepers (sleepers every 0.6 m). With a support spacing "
    "(spacing = d in [track]) the track sits on discrete supports and the support values are per support "
    "(stiffness [N/m], damping [N s/m], mass [kg])"
)
#: Help text of ``--load-at``.
LOAD_AT_HELP = (
    "position x0 [m] of the load (the leading wheel at t = 0) from support 0 on a track with a spacing "
    "(0 = over a support, d/2 = midspan; default 0)"
)
#: Help text of ``--speed``.
SPEED_HELP = "override the model's speed V [m/s] (|V| <= twice the track's critical speed, docs/limits.md)"


# -- numbers and lists -----------------------------------------------------------------------------
def parse_floats(field: str, text: str, unit: str) -> list[float]:
    """Parse a comma-separated list of finite numbers: ``'1,2.5,3e2'`` -> ``[1.0, 2.5, 300.0]``.

    Parameters
    ----------
    field : str
        Option name for error messages (``--freq``).
    text : str
        The option's value.
    unit : str
        Unit named in error messages (``Hz``).

    Returns
    -------
    list of float

    Raises
    ------
    ValueError
        ``"<field>: expected comma-separated numbers [<unit>], got ..."`` or
        ``"<field>: values must be finite, ..."``.
    """
    parts = [p.strip() for p in str(text).split(",")]
    if not parts or any(p == "" for p in parts):
        raise ValueError(f"{field}: expected comma-separated numbers [{unit}], got {text!r}")
    out = []
    for p in parts:
        try:
            v = float(p)
        except ValueError:
            raise ValueError(f"{field}: expected comma-separated numbers [{unit}], got {p!r} in {text!r}") from None
        if not math.isfinite(v):
            raise ValueError(f"{field}: values must be finite, got {p!r}")
        out.append(v)
    return out


def nonnegative(field: str, values: list[float], unit: str) -> list[float]:
    """``values`` unchanged if none is negative.

    Parameters
    ----------
    field : str
        Option name for error messages (``--freq``).
    values : list of float
        The parsed values.
    unit : str
        Unit named in error messages (``Hz``).

    Returns
    -------
    list of float
        ``values`` itself.

    Raises
    ------
    ValueError
        ``"<field>: must be >= 0 [<unit>], got ..."`` for the first negative value.
    """
    for v in values:
        if v < 0:
            raise ValueError(f"{field}: must be >= 0 [{unit}], got {v!r}")
    return values


def parse_number(field: str, text: str) -> float:
    """A finite number from an option's text.

    Parameters
    ----------
    field : str
        Option name for error messages (``--speed``).
    text : str
        The option's value.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        ``"<field>: expected a number, got ..."`` or ``"<field>: must be finite, got ..."``.
    """
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{field}: must be finite, got {text!r}")
    return v


def parse_count(field: str, text: str) -> int:
    """A whole number >= 1 from an option's text.

    Parameters
    ----------
    field : str
        Option name for error messages (``--n``).
    text : str
        The option's value.

    Returns
    -------
    int

    Raises
    ------
    ValueError
        ``"<field>: expected a whole number, got ..."`` or ``"<field>: must be >= 1, got ..."``.
    """
    try:
        n = int(text)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: expected a whole number, got {text!r}") from None
    if n < 1:
        raise ValueError(f"{field}: must be >= 1, got {n}")
    return n


def parse_harmonics(text: str, minimum: int = 1, field: str = "--harmonics") -> int:
    """The number of sleeper-passing harmonics ``H`` of ``--harmonics``: a whole number in ``[minimum, MAX]``.

    Parameters
    ----------
    text : str
        The option's value.
    minimum : int, optional
        The smallest accepted ``H``. Default 1.
    field : str, optional
        Option name for error messages. Default ``'--harmonics'``.

    Returns
    -------
    int

    Raises
    ------
    ValueError
        ``"--harmonics: ..."`` for a value that is not a whole number or lies outside
        ``[minimum, symbogie.periodic.MAX_HARMONICS]`` (the documented maximum).
    """
    from ..analysis.periodic.moving import check_harmonics

    try:
        n = int(text)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: expected a whole number of harmonics, got {text!r}") from None
    return check_harmonics(field, n, minimum=minimum)  # the API's own range check


def parse_load_position(args) -> float:
    """``--load-at`` [m] (default 0): the load's position ``x0`` from support 0, finite.

    Parameters
    ----------
    args : argparse.Namespace
        ``load_at`` (text or None).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        ``"--load-at: ..."`` for a value that is not a finite number or lies beyond the valid range
        (``|x0| <= POSITION_MAX_M``).
    """
    from ..model.validate import check_positions_max

    if getattr(args, "load_at", None) is None:
        return 0.0
    x0 = parse_number("--load-at", args.load_at)
    check_positions_max("--load-at", abs(x0))
    return x0


def parse_positions(text: str):
    """The positions [m] of ``--x``, each within the valid range.

    Parameters
    ----------
    text : str
        Comma-separated positions [m] relative to the leading wheel (positive ahead).

    Returns
    -------
    ndarray
        The positions [m], as :func:`symbogie.numeric.receptance.as_positions` gives them.

    Raises
    ------
    ValueError
        Naming ``--x``: not numbers, not finite, or beyond the valid range (docs/limits.md).
    """
    import numpy as np

    from ..model.validate import check_positions_max
    from ..numeric.receptance import as_positions

    x = as_positions(parse_floats("--x", text, "m"), name="--x")
    check_positions_max("--x", float(np.max(np.abs(x))))
    return x


# -- the model -------------------------------------------------------------------------------------
def model_from_args(args):
    """The model of ``args.model``, with ``--speed`` applied, every value checked against its valid range.

    Parameters
    ----------
    args : argparse.Namespace
        ``model`` (a model file or a preset name) and, if the subcommand has it, ``speed``
        (text, [m/s]).

    Returns
    -------
    symbogie.model.Model

    Raises
    ------
    ValueError
        For an unknown model, a bad ``--speed`` or a value outside its valid range (the
        message says in which file or preset).
    """
    from ..model.io import resolve_model
    from ..numeric.limits import check_model_ranges, check_speed

    model = resolve_model(args.model)
    if getattr(args, "speed", None) is not None:
        model = model.with_speed(check_speed("--speed", parse_number("--speed", args.speed), model.track))
    try:
        check_model_ranges(model)
    except ValueError as exc:
        where = f"in {args.model}" if Path(args.model).exists() else f"preset {args.model!r}"
        raise ValueError(f"{exc} ({where})") from None
    return model


# -- grids in chunks -------------------------------------------------------------------------------
def rows_per_chunk(columns: int) -> int:
    """Rows per chunk so that rows x columns stays within :data:`CHUNK_ELEMENTS`.

    Parameters
    ----------
    columns : int
        Complex values per row (wheels squared for an FRF, positions for a receptance).

    Returns
    -------
    int
        At least 1, at most :data:`CHUNK_ROWS`.
    """
    return max(1, min(CHUNK_ROWS, CHUNK_ELEMENTS // max(int(columns), 1)))


def grid_chunks(fmin: float, fmax: float, n: int, rows: int):
    """``numpy.linspace(fmin, fmax, n)`` in pieces of ``rows`` (the same numbers, never all at once).

    Parameters
    ----------
    fmin, fmax : float
        First and last value of the grid (frequencies [Hz]).
    n : int
        Number of values, >= 1.
    rows : int
        Values per piece, >= 1.

    Yields
    ------
    ndarray
        The next piece of the grid.
    """
    import numpy as np

    if n == 1:
        yield np.array([fmin])
        return
    step = (fmax - fmin) / (n - 1)
    for k0 in range(0, n, rows):
        y = np.arange(k0, min(k0 + rows, n), dtype=float) * step + fmin
        if k0 + y.size == n:
            y[-1] = fmax
        yield y


def list_chunks(values, rows: int):
    """``values`` in consecutive pieces of ``rows``.

    Parameters
    ----------
    values : sequence
        An array or a list.
    rows : int
        Values per piece, >= 1.

    Yields
    ------
    sequence
        The next piece (a slice of ``values``).
    """
    for k0 in range(0, len(values), rows):
        yield values[k0 : k0 + rows]


def frequencies_from_args(args, default=(1.0, 200.0, 400)):
    """The requested frequencies [Hz]: ``--freq`` or the grid ``--fmin``/``--fmax``/``--n``.

    Parameters
    ----------
    args : argparse.Namespace
        ``freq``, ``fmin``, ``fmax``, ``n`` (text or None).
    default : (float, float, int)
        ``(fmin, fmax, n)`` of the grid where a flag is not given.

    Returns
    -------
    chunks : callable
        ``chunks(rows)`` is an iterator over the frequencies [Hz] in pieces of ``rows``.
    n : int
        Number of frequencies.
    fmax : float
        Highest frequency [Hz].

    Raises
    ------
    ValueError
        Naming the flag: both forms given, a negative frequency, ``fmax <= fmin`` or more than
        :data:`N_MAX` frequencies.
    """
    from ..numeric.receptance import as_frequencies

    if args.freq is not None:
        if any(v is not None for v in (args.fmin, args.fmax, args.n)):
            raise ValueError("--freq: give either --freq or --fmin/--fmax/--n, not both")
        f = as_frequencies(nonnegative("--freq", parse_floats("--freq", args.freq, "Hz"), "Hz"), name="--freq")
        return (lambda rows: list_chunks(f, rows)), f.size, float(f.max())
    fmin = default[0] if args.fmin is None else parse_number("--fmin", args.fmin)
    fmax = default[1] if args.fmax is None else parse_number("--fmax", args.fmax)
    n = default[2] if args.n is None else parse_count("--n", args.n)
    if fmin < 0:
        raise ValueError(f"--fmin: must be >= 0 [Hz], got {fmin!r}")
    if fmax <= fmin:
        raise ValueError(f"--fmax: must be > --fmin ({fmin!r} Hz), got {fmax!r}")
    if n > N_MAX:
        raise ValueError(
            f"--n: {n} frequencies is more than the {N_MAX} of one call (the CSV alone would take about "
            f"{n * 350 / 1e9:.3g} GB); split the band into several calls"
        )
    return (lambda rows: grid_chunks(fmin, fmax, n, rows)), n, fmax
