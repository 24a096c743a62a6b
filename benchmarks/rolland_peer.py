"""Peer check against Rolland: the stationary receptance of a Timoshenko rail on discrete supports (V = 0).

Rolland (TU Berlin, PyPI ``rolland``, Python >= 3.12) computes the point receptance of a rail on
a finite row of discrete pad-sleeper-ballast supports by its analytic Timoshenko route,
``rolland.methods.TSBDiscr2L`` (Thompson 2024 after Heckl 1995: the free Timoshenko rail's Green's
function and one dense linear system for the forces of N supports). symbogie computes the same
receptance of the infinite periodic track in closed form (:func:`symbogie.periodic.receptance`,
docs/periodic.md, :eq:`eq-stationary`). This script puts the preset
:func:`symbogie.model.presets.ballasted_sleepers_track` into both and compares the receptance over
a sleeper and at midspan, 10-3000 Hz. Rolland is not a dependency of symbogie: it runs in its own
environment, called as a subprocess that reads the parameters and writes its receptances as JSON
(this same file, ``--side rolland``).

Usage::

    python3.12 -m venv /work/rolland-venv && /work/rolland-venv/bin/pip install rolland numpy scipy
    .venv/bin/python benchmarks/rolland_peer.py --rolland-python /work/rolland-venv/bin/python
    .venv/bin/python benchmarks/rolland_peer.py --rolland-python ... --supports 301 --json rolland.json

Rolland solves one dense system of the supports' size per frequency: the default (201 supports
against 401, 300 frequencies) takes about five minutes on one core.

Three comparisons (docs/validation.md reports them):

* ``matched``: the same model on both sides. Rolland's rail loss factor damps both ``E`` and
  ``G``; symbogie's damps ``EI`` only (docs/periodic.md, section 1), so Rolland is given
  ``G / (1 + i eta)``, which its ``G (1 + i eta)`` turns back into the real ``G``. Rolland's
  equivalent-sleeper factor (Kostovasilis 2017: the sleeper's rotation under two rails, which
  divides the sleeper mass and the ballast stiffness by ``f_z``) is switched off
  (``equi_sm=False``), as symbogie's preset holds a half sleeper as a point mass. The difference
  left is Rolland's finite row of supports (reflections from its ends) and rounding.
* ``rolland-damping``: Rolland's own rail damping, ``E`` and ``G`` both times ``(1 + i eta)``.
* ``ends``: Rolland with ``--supports`` against Rolland with 100 more at either end: the size of
  its end effects, the floor of the ``matched`` comparison (``matched, longer`` is symbogie against
  that longer row).

Nothing here asserts; the numbers are printed (and written with ``--json``).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

#: Rolland's rail geometry needs values symbogie does not have (they enter only its lateral and
#: torsional matrices, not the vertical route used here): those of its UIC60.
SECTION_AREA = 7.67e-3  # [m^2], UIC60
SECOND_MOMENT = 3.038e-5  # [m^4], UIC60 (symbogie's preset: EI / E, rhoI / rho)
SHEAR_COEFFICIENT = 0.4  # kappa [-], as symbogie's preset (Rolland's UIC60: 0.393)


def preset_parameters() -> dict:
    """The preset's values (per support) as plain numbers for Rolland's side."""
    from symbogie import presets

    t = presets.ballasted_sleepers_track()
    r, (pad, sleeper, ballast) = t.rail, t.support
    return {
        "EI": r.bending_stiffness, "m": r.mass, "kGA": r.shear_stiffness, "rhoI": r.rotary_inertia,
        "eta": r.loss_factor, "d": t.spacing, "kp": pad.stiffness, "cp": pad.damping, "ms": sleeper.mass,
        "kb": ballast.stiffness, "cb": ballast.damping,
    }  # fmt: skip


# --------------------------------------------------------------------------- Rolland's side


def rolland_receptance(p: dict, f: np.ndarray, supports: int, matched: bool, chunk: int = 16) -> dict:
    """Rolland's ``TSBDiscr2L`` receptance [m/N] over the middle support and at the midspan after it.

    Runs in Rolland's environment. ``matched``: the rail's shear modulus given as ``G / (1 + i eta)``
    (see the module docstring).
    """
    from dataclasses import replace

    from rolland.components import Ballast, DiscrPad, Sleeper
    from rolland.database.rail.db_rail import UIC60
    from rolland.methods import TSBDiscr2L
    from rolland.track import SimplePeriodicBallastedSingleRailTrack

    E, G = p["EI"] / SECOND_MOMENT, p["kGA"] / (SHEAR_COEFFICIENT * SECTION_AREA)
    rail = replace(UIC60, E=E, G=G / (1 + 1j * p["eta"]) if matched else G, kapz=SHEAR_COEFFICIENT,
                   Ar=SECTION_AREA, Iyr=SECOND_MOMENT, rho=p["rhoI"] / SECOND_MOMENT, mr=p["m"],
                   etar=p["eta"])  # fmt: skip
    pad = DiscrPad(sp_z=p["kp"], sp_y=p["kp"], sp_x=p["kp"], dp_z=p["cp"], dp_y=p["cp"], dp_x=p["cp"],
                   dp_xr=p["cp"], wdthp=0.15)  # fmt: skip
    sleeper = Sleeper(ms=p["ms"], Is_x=1e-3, Is_y=1e-3, Is_z=1e-3, rhos=2500.0, lengs=2.6, wdths=0.25,
                      heights=0.2, z_st=0.1, z_sb=0.1, equi_sm=False)  # fmt: skip
    ballast = Ballast(sb_z=p["kb"], sb_y=p["kb"], sb_x=p["kb"], db_z=p["cb"], db_y=p["cb"], db_x=p["cb"],
                      db_xr=p["cb"], db_yr=p["cb"], db_zr=p["cb"])  # fmt: skip
    track = SimplePeriodicBallastedSingleRailTrack(rail=rail, pad=pad, sleeper=sleeper, ballast=ballast,
                                                   distance=p["d"], num_mount=supports, z_f=0.076, y_f=0.0)  # fmt: skip
    middle = sorted(track.mount_prop)[supports // 2]
    out = {}
    for name, x0 in (("sleeper", middle), ("midspan", middle + 0.5 * p["d"])):
        parts = []
        for k in range(0, f.size, chunk):
            m = TSBDiscr2L(track=track, f=f[k : k + chunk], x_excit=x0, x=[x0], damp_type="viscous")
            parts.append(np.atleast_1d(m.receptance))
        g = np.concatenate(parts)
        out[name] = [g.real.tolist(), g.imag.tolist()]
    return out


def rolland_side() -> None:
    """Read ``{"parameters", "frequency_hz", "supports", "matched"}`` from stdin, write the receptances to stdout."""
    job = json.load(sys.stdin)
    f = np.asarray(job["frequency_hz"], dtype=float)
    json.dump(rolland_receptance(job["parameters"], f, int(job["supports"]), bool(job["matched"])), sys.stdout)


# --------------------------------------------------------------------------- symbogie's side


def run_rolland(python: str, p: dict, f: np.ndarray, supports: int, matched: bool) -> dict:
    job = {"parameters": p, "frequency_hz": f.tolist(), "supports": supports, "matched": matched}
    done = subprocess.run([python, __file__, "--side", "rolland"], input=json.dumps(job), capture_output=True,
                          text=True, check=False)  # fmt: skip
    if done.returncode != 0:
        raise SystemExit(f"Rolland's side failed ({python}):\n{done.stderr[-2000:]}")
    raw = json.loads(done.stdout)
    return {k: np.asarray(v[0]) + 1j * np.asarray(v[1]) for k, v in raw.items()}


def symbogie_receptance(f: np.ndarray) -> dict:
    from symbogie import periodic, presets

    t = presets.ballasted_sleepers_track()
    return {name: np.asarray(periodic.receptance(t, f, [x0], load_position=x0))[:, 0]
            for name, x0 in (("sleeper", 0.0), ("midspan", 0.5 * t.spacing))}  # fmt: skip


def relative(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a - b) / np.abs(b)


def compare(f: np.ndarray, ours: dict, theirs: dict) -> dict:
    """Largest and median relative difference per position, the frequency of the largest, the largest below 2 kHz."""
    out = {}
    for name in ("sleeper", "midspan"):
        e = relative(theirs[name], ours[name])
        k = int(np.argmax(e))
        out[name] = {"max": float(e[k]), "median": float(np.median(e)), "at_hz": float(f[k]),
                     "max_below_2khz": float(e[f < 2000.0].max())}  # fmt: skip
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--side", choices=("symbogie", "rolland"), default="symbogie", help=argparse.SUPPRESS)
    ap.add_argument("--rolland-python", default="python3.12", help="an interpreter with rolland installed")
    ap.add_argument("--supports", type=int, default=201, help="Rolland's number of supports (odd)")
    ap.add_argument("--frequencies", type=int, default=300, help="logarithmic over 10-3000 Hz")
    ap.add_argument("--json", type=Path, help="write the receptances and the differences here")
    args = ap.parse_args(argv)
    if args.side == "rolland":
        rolland_side()
        return
    p = preset_parameters()
    f = np.geomspace(10.0, 3000.0, args.frequencies)
    ours = symbogie_receptance(f)
    runs = {
        "matched": run_rolland(args.rolland_python, p, f, args.supports, True),
        "rolland-damping": run_rolland(args.rolland_python, p, f, args.supports, False),
        "longer row": run_rolland(args.rolland_python, p, f, args.supports + 200, True),
    }
    result = {
        "matched": compare(f, ours, runs["matched"]),
        "matched, longer": compare(f, ours, runs["longer row"]),
        "rolland-damping": compare(f, ours, runs["rolland-damping"]),
        "ends": compare(f, runs["longer row"], runs["matched"]),
    }
    print(f"Rolland TSBDiscr2L ({args.supports} supports) vs symbogie.periodic.receptance, ballasted-sleepers "
          f"preset, {f.size} frequencies 10-3000 Hz: relative difference |G_R - G_s| / |G_s|")  # fmt: skip
    for what, r in result.items():
        for name, e in r.items():
            print(f"  {what:16s} {name:8s} max {e['max']:.2e} (at {e['at_hz']:.0f} Hz), median {e['median']:.2e}, "
                  f"max below 2 kHz {e['max_below_2khz']:.2e}")
    if args.json:
        enc = {k: [v.real.tolist(), v.imag.tolist()] for k, v in ours.items()}
        args.json.write_text(json.dumps({"frequency_hz": f.tolist(), "symbogie": enc, "differences": result,
                                         "supports": args.supports}, indent=1))  # fmt: skip


if __name__ == "__main__":
    main()
