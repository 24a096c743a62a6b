"""``symbogie simulate MODEL``: the vehicle rolling over a finite track in the time domain.

Runs :func:`symbogie.timedomain.simulate` and prints a summary table (peak and
minimum contact force per wheel, loss of contact), or the full time histories
with ``--csv`` / ``--json``; ``--plot FILE.png`` also draws the contact forces.
Excitations (``--excitation``)::

    harmonic:wavelength=0.6,amplitude=1e-5[,phase=0]
    dip:depth=1e-3,length=0.5[,position=5][,shape=cosine|joint]
    joint:depth=1e-3,length=1.0[,position=5]
    flat:depth=1e-3,length=0.05[,wheel=1][,radius=0.46][,position=5]     (wheel counted from 1)
    profile:FILE                                                           (distance [m], height [m])
    psd:a=1e-7,n0=0.05,nmin=0.1,nmax=10[,components=400][,seed=0]       (S(n) = a / (n0 + n)^2)
    spectrum:fra-6[,nmin=N1,nmax=N2][,components=400][,seed=0]           (a published track spectrum)

``spectrum:NAME`` is :func:`symbogie.timedomain.standard_psd` (``fra-1`` ... ``fra-6``,
``ore-b176-low``, ``ore-b176-high``), log-spaced over the spectrum's published band
(the FRA classes: wavelengths 1.524-304.8 m) or ``nmin``-``nmax`` [cycle/m].

Bad input raises ValueError naming the flag (printed as one line by the CLI).
"""

from __future__ import annotations

import json
import math

__all__ = ["NAME", "add_parser", "run", "parse_excitation"]

NAME = "simulate"

_EXCITATION_HELP = (
    "irregularity: harmonic:wavelength=W,amplitude=A | dip:depth=D,length=L[,position=X,shape=cosine|joint] | "
    "joint:depth=D,length=L | flat:depth=D,length=L[,wheel=I,radius=R,position=X] | profile:FILE | "
    "psd:a=A,n0=N0,nmin=N1,nmax=N2[,components=K,seed=S] (S(n) = A/(N0+n)^2 [m^2/(cycle/m)]) | "
    "spectrum:NAME[,nmin=N1,nmax=N2,components=K,seed=S] (published track spectra: fra-1..fra-6, ore-b176-low, "
    "ore-b176-high); SI units [m]; default: smooth rail"
)


def add_parser(sub, parents):
    """Add the ``simulate`` subcommand to the argparse subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The CLI's subparsers.
    parents : dict
        Shared parent parsers: ``'common'`` (--progress), ``'fmt'`` (--json/--csv), ``'out'`` (--output).
    """
    p = sub.add_parser(
        NAME,
        parents=[parents["common"], parents["fmt"], parents["out"]],
        help="time-domain simulation over a finite track (impacts, loss of contact)",
        description="Finite-element track in the fixed frame, the wheels moving at V [m/s], Newmark time "
        "integration; contact forces [N], wheel and rail displacements [m] against time [s]. Table: peak and "
        "minimum contact force and loss of contact per wheel; --csv/--json: the full time histories.",
    )
    p.add_argument("model", metavar="MODEL", help="a TOML model file or a preset name (e.g. mazilu-gheti)")
    p.add_argument("--duration", metavar="T", help="simulated time [s] (default: until every wheel has passed the dip, "
                   "or a wheel flat has struck twice, plus 0.05 s for the decay; 0.1 s without a local defect)")
    p.add_argument("--dt", default="1e-4", metavar="DT", help="time step [s] (default 1e-4)")
    p.add_argument("--element", default="0.1", metavar="H", help="rail element length [m] (default 0.1)")
    p.add_argument("--length", metavar="L", help="meshed track length [m] (default: the path plus 2 x 20 m)")
    p.add_argument("--speed", metavar="V", help="override the model's speed V [m/s]")
    p.add_argument("--excitation", "--roughness", dest="excitation", metavar="SPEC", help=_EXCITATION_HELP)
    p.add_argument("--contact", default="linear", metavar="LAW", help="linear (kH, default) or hertz")
    p.add_argument("--plot", metavar="FILE.png", help="also draw the contact forces [kN] against time [s] (PNG)")
    p.add_argument(
        "--out",
        metavar="DIR",
        help="write simulation.csv, simulation.json and contact_force.png into DIR (created; all or nothing)",
    )


def _number(flag: str, text, positive=False) -> float:
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{flag}: expected a number, got {text!r}") from None
    if not math.isfinite(v) or (positive and v <= 0):
        raise ValueError(f"{flag}: must be a finite number{' > 0' if positive else ''}, got {text!r}")
    return v


_KEYS = {
    "harmonic": ({"wavelength", "amplitude"}, {"phase"}),
    "dip": ({"depth", "length"}, {"position", "shape"}),
    "joint": ({"depth", "length"}, {"position"}),
    "flat": ({"depth", "length"}, {"wheel", "radius", "position"}),
    "psd": ({"a", "n0", "nmin", "nmax"}, {"components", "seed"}),
    "spectrum": (set(), {"nmin", "nmax", "components", "seed"}),
}


def parse_excitation(spec: str | None, n_wheels: int = 1):
    """Parse an ``--excitation`` value into a :class:`symbogie.timedomain.Excitation`.

    Parameters
    ----------
    spec : str or None
        ``KIND:key=value,...`` (see the module docstring) or ``profile:FILE``; None is a smooth rail.
    n_wheels : int
        Number of wheels (checks ``flat:wheel=I``, counted from 1).

    Returns
    -------
    Excitation
        The excitation.

    Raises
    ------
    ValueError
        Naming ``--excitation``: unknown kind, missing or unknown key, a value that is not a number.
    """
    from ... import timedomain as td  # a package apart, loaded when the subcommand runs

    flag = "--excitation"
    if spec is None:
        return td.Smooth()
    kind, _, rest = spec.partition(":")
    kind = kind.strip().lower()
    if kind == "profile":
        if not rest:
            raise ValueError(f"{flag}: profile needs a file, profile:FILE, got {spec!r}")
        try:
            return td.Profile.from_file(rest)
        except ValueError as exc:
            raise ValueError(f"{flag}: {exc}") from None
    if kind not in _KEYS:
        raise ValueError(f"{flag}: unknown kind {kind!r}; expected harmonic, dip, joint, flat, profile, psd or "
                         "spectrum")
    name, values = _key_values(spec, kind, rest)
    try:
        return _excitation(td, kind, name, values, n_wheels)
    except ValueError as exc:
        msg = str(exc)
        raise ValueError(msg if msg.startswith(flag) else f"{flag}: {kind}: {msg}") from None


def _key_values(spec: str, kind: str, rest: str):
    """``(name, {key: text})`` of ``KIND:[NAME,]key=value,...``: the keys checked against :data:`_KEYS`."""
    flag = "--excitation"
    required, optional = _KEYS[kind]
    values = {}
    items = [s.strip() for s in rest.split(",") if s.strip()]
    name = None
    if kind == "spectrum":
        if not items or "=" in items[0]:
            raise ValueError(f"{flag}: spectrum needs a name first, spectrum:NAME (e.g. spectrum:fra-6), got {spec!r}")
        name = items.pop(0)
    for item in items:
        key, eq, val = item.partition("=")
        key = key.strip().lower()
        if not eq:
            raise ValueError(f"{flag}: expected key=value, got {item!r} in {spec!r}")
        if key not in required | optional:
            raise ValueError(f"{flag}: {kind} takes {', '.join(sorted(required | optional))}; got {key!r}")
        values[key] = val.strip()
    missing = required - set(values)
    if missing:
        raise ValueError(f"{flag}: {kind} needs {', '.join(sorted(missing))}, got {spec!r}")
    return name, values


def _excitation(td, kind: str, name, values: dict, n_wheels: int):
    """The excitation of one checked ``--excitation`` kind (a ValueError names the key)."""

    def num(key, default=None):
        return _number(f"--excitation {kind}:{key}", values[key]) if key in values else default

    if kind == "harmonic":
        return td.Harmonic(num("wavelength"), num("amplitude"), num("phase", 0.0))
    if kind in ("dip", "joint"):
        shape = values.get("shape", "joint" if kind == "joint" else "cosine")
        return td.RailDip(num("depth"), num("length"), num("position", 5.0), shape=shape)
    if kind == "flat":
        wheel = num("wheel", 1.0)
        if wheel != int(wheel) or not 1 <= wheel <= n_wheels:
            raise ValueError(f"wheel: expected a wheel number 1..{n_wheels}, got {values['wheel']!r}")
        return td.WheelFlat(num("depth"), num("length"), wheel=int(wheel) - 1, wheel_radius=num("radius", 0.46),
                            position=num("position", 5.0))
    comps = num("components", 400.0)
    seed = num("seed", 0.0)
    if comps != int(comps) or seed != int(seed):
        raise ValueError(f"components/seed: expected whole numbers, got {comps!r}, {seed!r}")
    if kind == "spectrum":
        return td.RandomProfile.standard(name, num("nmin"), num("nmax"), n_components=int(comps), seed=int(seed))
    a, n0 = num("a"), num("n0")
    if a < 0 or n0 < 0:
        raise ValueError(f"a, n0: must be >= 0, got {a!r}, {n0!r}")
    return td.RandomProfile(lambda n: a / (n0 + n) ** 2, num("nmin"), num("nmax"), n_components=int(comps),
                            seed=int(seed))


def _write_dir(directory, res, excitation) -> None:
    """``--out DIR``: the CSV, the JSON and the contact-force figure, written all or nothing."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..output import AtomicFiles

    data = res.to_dict()
    data["excitation"] = excitation.describe()
    fig = res.plot().figure
    try:
        with AtomicFiles(directory, field="--out") as files:
            files.write_text("simulation.csv", res.to_csv())
            files.write_text("simulation.json", json.dumps(data, indent=1) + "\n")
            fig.savefig(files.path("contact_force.png"), format="png", dpi=120)
    finally:
        plt.close(fig)


#: API parameter -> CLI flag, for the messages of :func:`symbogie.timedomain.simulate`.
_FLAGS = (("length", "--length"), ("element_length", "--element"), ("dt", "--dt"), ("duration", "--duration"),
          ("contact", "--contact"), ("excitation", "--excitation"))


def run(args) -> str:
    """Run the simulation described by the parsed arguments and return the text for stdout.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_parser`.

    Returns
    -------
    str
        The summary table, or CSV / JSON of the time histories.

    Raises
    ------
    ValueError
        For bad input, naming the flag.
    """
    from pathlib import Path

    model, options, excitation, plot = _checked(args)
    res = _run_with_progress(args, model, options, excitation)
    if plot is not None:
        _write_plot(plot, res)
    if getattr(args, "out", None) is not None:
        _write_dir(Path(args.out), res, excitation)
    if args.json:
        out = res.to_dict()
        out["excitation"] = excitation.describe()
        return json.dumps(out, indent=1)
    if args.csv:
        return res.to_csv()
    return (_summary(res, options["duration"], options["dt"], options["default_duration"])
            + _short_note(model, excitation, options["duration"]))


def _checked(args):
    """``(model, options, excitation, plot)`` from the arguments, each bad value refused naming its flag."""
    from pathlib import Path

    from ...model.io import resolve_model
    from ..output import png_path

    model = resolve_model(args.model)
    if args.speed is not None:
        model = model.with_speed(_number("--speed", args.speed))
        if model.speed < 0:
            raise ValueError(f"--speed: the simulation runs in +x', needs V >= 0 [m/s], got {args.speed!r}")
    excitation = parse_excitation(args.excitation, model.vehicle.n_wheels)
    duration = _duration(args.duration, model, excitation)
    dt = _number("--dt", args.dt, positive=True)
    if dt > duration:
        raise ValueError(f"--dt: must not exceed --duration ({duration!r} s), got {args.dt!r}")
    options = {"duration": duration, "dt": dt, "element_length": _number("--element", args.element, positive=True),
               "length": None if args.length is None else _number("--length", args.length, positive=True),
               "default_duration": args.duration is None}
    if args.contact not in ("linear", "hertz"):
        raise ValueError(f"--contact: expected linear or hertz, got {args.contact!r}")
    options["contact"] = args.contact
    plot = png_path(getattr(args, "plot", None))
    if plot is not None:
        output = getattr(args, "output", None)
        if output is not None and (Path(output).is_dir() or not Path(output).resolve().parent.is_dir()):
            raise ValueError(f"--output: cannot write {output!r} (a directory, or its folder does not exist)")
    return model, options, excitation, plot


def _duration(text, model, excitation) -> float:
    """``--duration``, or its default (:func:`symbogie.timedomain.simulate.default_duration`)."""
    from ...timedomain.simulate import default_duration

    return default_duration(model, excitation) if text is None else _number("--duration", text, positive=True)


def _short_note(model, excitation, duration: float) -> str:
    """A line for the summary if the run stops before every wheel has passed the defect (else ``''``)."""
    from ...timedomain.simulate import default_duration, defect_passed_time

    passed = defect_passed_time(model, excitation)
    if passed is None or duration >= passed:
        return ""
    return (f"note: the run stops at {duration:g} s, before every wheel has passed the defect ({passed:.4g} s at "
            f"V = {model.speed:g} m/s); without --duration it runs {default_duration(model, excitation):.4g} s\n")


def _run_with_progress(args, model, options, excitation):
    """:func:`symbogie.timedomain.simulate` under the progress bar; its errors name the CLI's flags."""
    from ...timedomain import simulate
    from ..output import Progress

    duration, dt = options["duration"], options["dt"]
    with Progress(100, args.progress) as bar:
        state = {"done": 0}

        def progress(done, total):
            while state["done"] < done * 100 // total:
                state["done"] += 1
                bar.step(f"t = {done * dt:.4g} of {duration:g} s")

        try:
            return simulate(model, duration, dt=dt, excitation=excitation, contact=options["contact"],
                            element_length=options["element_length"], length=options["length"], progress=progress)
        except ValueError as exc:
            msg = str(exc)
            for field, flag in _FLAGS:
                if msg.startswith(field + ":"):
                    msg = flag + msg[len(field):]
                    break
            if options.get("default_duration") and msg.startswith("--duration:"):
                msg += (f" (the default --duration {duration:.4g} s covers every wheel passing the defect; "
                        "give a shorter --duration)")
            raise ValueError(msg) from None


def _write_plot(plot, res) -> None:
    """``--plot FILE.png``: the contact forces against time, written atomically."""
    import matplotlib

    matplotlib.use("Agg")
    from ..output import save_png

    save_png(res.plot().figure, plot)


def _summary(res, duration: float, dt: float, default: bool = False) -> str:
    """The table: per wheel the static load, the largest and smallest contact force, the loss of contact."""
    loss = res.contact_loss()
    how = " (the default: every wheel over the defect, plus 0.05 s)" if default else ""
    lines = [f"time-domain run: {res.contact} contact, V = {res.speed:g} m/s, {duration:.4g} s{how} in steps of "
             f"{dt:g} s, {res.track_length:g} m of track, elements {res.element_length:g} m",
             f"{'wheel':>5}  {'Q0 [kN]':>9}  {'max F [kN]':>10}  {'min F [kN]':>10}  loss of contact [s]"]
    for i in range(res.n_wheels):
        runs = ", ".join(f"{a:.5g}-{b:.5g}" for a, b in loss[i]) or "none"
        lines.append(f"{i + 1:>5}  {res.static_load[i] / 1e3:9.4g}  {res.contact_force[:, i].max() / 1e3:10.5g}  "
                     f"{res.contact_force[:, i].min() / 1e3:10.5g}  {runs}")
    return "\n".join(lines) + "\n"
