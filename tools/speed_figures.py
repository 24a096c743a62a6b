"""Figures of docs/speed.md: ``python tools/speed_figures.py [OUTDIR]`` (default docs/_static).

Writes speed_dispersion.png, speed_daf.png, speed_shapes.png and speed_precision.png.
Takes about half a minute (the precision figure evaluates 50-digit references).
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import symbogie  # noqa: E402
from symbogie import Model, Vehicle, presets  # noqa: E402
from symbogie.analysis import reference as ref  # noqa: E402
from symbogie.numeric import precision  # noqa: E402
from symbogie.numeric.green import green, track_roots  # noqa: E402


def dispersion_figure(out: Path) -> None:
    track = presets.mazilu_gheti_track()
    crit = symbogie.critical_speeds(track)
    q = np.linspace(1e-3, 6.0, 800)
    d = symbogie.dispersion(track, q)
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.5))
    d.plot(ax=a, speeds=[60.0, 800.0, crit.lowest])
    a.plot(crit.wavenumber, crit.frequency_hz, "o", color="C3")
    a.set_ylim(0, 1100)
    ql = np.logspace(-2, 2, 800)
    crit.plot(ax=b, track=track, wavenumber=ql)
    b.axhline(800.0, color="0.5", ls=":", lw=0.9)
    fig.tight_layout()
    fig.savefig(out / "speed_dispersion.png", dpi=110)
    plt.close(fig)


def daf_figure(out: Path) -> None:
    base = presets.one_layer()
    vcr = symbogie.critical_speeds(base).lowest
    V = np.linspace(0.0, 2.0, 201) * vcr
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.5))
    alpha = V[V < vcr] / vcr
    a.plot(alpha, 1 / np.sqrt(1 - alpha**2), "k--", lw=1, label="Kenney, undamped: 1/sqrt(1 - alpha^2)")
    for scale in (0.03, 0.1, 0.3, 1.0):
        t = base.with_damping_scaled(scale)
        zeta = t.support[0].damping / (2 * np.sqrt(t.support[0].stiffness * t.rail.mass))
        s = symbogie.speed_sweep(Model(t, Vehicle(speed=0.0, static_load=1e5)), V, resonances=False)
        a.plot(V / vcr, s.amplification, label=f"damping ratio {zeta:.3g}")
    a.set_ylim(0, 8)
    a.set_xlabel("alpha = V / V_cr [-]")
    a.set_ylabel("dynamic amplification factor [-]")
    a.set_title(f"one wheel, rail on pads over rigid ground (V_cr = {vcr:.0f} m/s)")
    a.legend(fontsize="small")
    a.grid(True, alpha=0.3)
    model = presets.mazilu_gheti()
    for scale in (0.1, 0.3, 1.0):
        s = symbogie.speed_sweep(model.with_damping_scaled(scale), np.linspace(0, 2000, 101), resonances=False)
        b.plot(s.speed, s.amplification, label=f"track damping x{scale:g}")
    for v in s.critical_speeds.speed:
        b.axvline(v, color="C3", ls="--", lw=0.9, label=f"V_cr = {v:.0f} m/s")
    b.set_xlabel("speed V [m/s]")
    b.set_ylabel("peak deflection / static peak [-]")
    b.set_title("the paper's bogie on its track")
    b.legend(fontsize="small")
    b.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "speed_daf.png", dpi=110)
    plt.close(fig)


def shapes_figure(out: Path) -> None:
    t = presets.one_layer().with_damping_scaled(0.1)
    vcr = symbogie.critical_speeds(t).lowest
    x = np.linspace(-12, 6, 1201)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    m = Model(t, Vehicle(speed=0.0, static_load=1e5))
    for ratio in (0.0, 0.8, 0.98, 1.3, 2.0):
        s = symbogie.speed_sweep(m, [ratio * vcr], x=x, resonances=False)
        ax.plot(x, 1e3 * s.deflection[0], label=f"V = {ratio:g} V_cr")
    ax.invert_yaxis()
    ax.set_xlabel("x relative to the load [m] (positive ahead; travel to the right)")
    ax.set_ylabel("rail deflection [mm] (down)")
    ax.set_title("dead-load deflection: the bow wave ahead, the trailing waves behind a supercritical load")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "speed_shapes.png", dpi=110)
    plt.close(fig)


def precision_figure(out: Path) -> None:
    track = presets.one_layer().with_damping_scaled(1e-10)
    vcr = symbogie.critical_speeds(track).lowest
    ratios = 1 + np.array([-1e-4, -1e-5, -1e-6, -1e-7, 0.0, 1e-7, 1e-6, 1e-5, 1e-4])
    s = [0.0, 2.0, -2.0]
    dbl, fixed, est = [], [], []
    for r in ratios:
        V = r * vcr
        with symbogie.options(auto_precision=False):  # double precision only (track_roots may refine itself)
            R = track_roots(track, [0.0], V)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            R2, info = precision.refine_roots(track, [0.0], V, R, info=True)
        exact = np.array([complex(ref.residue_green(track, 0.0, V, x, dps=60)) for x in s])
        g0 = abs(exact[0])
        dbl.append(np.max(np.abs(green(R, s)[0] - exact)) / g0)
        fixed.append(max(np.max(np.abs(green(R2, s)[0] - exact)) / g0, 1e-17))
        est.append(info["estimate"][0] / info["g0"][0])
    fig, ax = plt.subplots(figsize=(8, 4.5))
    xs = np.arange(ratios.size)
    ax.semilogy(xs, dbl, "o-", label="double precision")
    ax.semilogy(xs, est, "s:", label="estimate (cancellation_error)")
    ax.semilogy(xs, fixed, "^-", label="with refine_roots (mpmath where needed)")
    ax.axhline(1e-8, color="C3", ls="--", lw=0.9, label="1e-8 |G(0)|")
    ax.set_xticks(xs, [f"{r - 1:+.0e}" if r != 1 else "0" for r in ratios], rotation=30)
    ax.set_xlabel("V / V_cr - 1")
    ax.set_ylabel("|G - G_ref| / |G(0)|, static, s = 0, +-2 m")
    ax.set_title("one layer, damping ratio 3e-11: error against 60-digit residues")
    ax.legend(fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "speed_precision.png", dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent.parent / "docs" / "_static"
    out.mkdir(parents=True, exist_ok=True)
    for make in (dispersion_figure, daf_figure, shapes_figure, precision_figure):
        make(out)
        print(f"{make.__name__}: done")
    return 0


if __name__ == "__main__":
    sys.exit(main())
