"""Benchmarks of the periodic (sleeper) analyses (issue 20): each against a baseline in the same run.

Usage::

    .venv/bin/python benchmarks/periodic.py                 # the table
    .venv/bin/python benchmarks/periodic.py --repeat 5 --json out.json

* ``moving_receptance`` at 1000 frequencies and 7 harmonics (H = 3), and the 3-wheel FRF with its
  sidebands at 1000 frequencies, on the ballasted-sleepers track (Timoshenko rail, loss factor
  0.02, d = 0.6 m) and on the same track under an Euler-Bernoulli rail, each at the default
  tolerance and at 1e-6; the baseline is the continuous FRF of the paper's bogie on the smeared
  track (``symbogie.frf``) at the same 1000 frequencies (the issue's target: within 20x).
  Each periodic figure with the default ``method='poles'`` (the Floquet zeros subtracted) and with
  ``method='quadrature'`` (the plain adaptive quadrature, the method before), in the same run
  (``--method`` for one of them). Interleaved, minimum over repeats.

Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

import symbogie
from symbogie import Model, Rail, Track, presets
from symbogie.analysis.periodic.moving import METHODS
from symbogie.periodic import DEFAULT_RTOL, frf, moving_receptance


def _interleaved(fns: dict, repeat: int) -> dict:
    for fn in fns.values():
        fn()  # warm-up: kernels loaded, caches filled
    best = {k: float("inf") for k in fns}
    for _ in range(repeat):
        for k, fn in fns.items():
            t = time.perf_counter()
            fn()
            best[k] = min(best[k], time.perf_counter() - t)
    return best


def tracks() -> dict:
    t = presets.ballasted_sleepers_track()
    eb = Track(Rail(t.rail.bending_stiffness, t.rail.mass, loss_factor=t.rail.loss_factor), t.support,
               spacing=t.spacing)
    return {"timoshenko": t, "euler-bernoulli": eb}


def figures(repeat: int, n: int = 1000, V: float = 60.0, names=None, methods=METHODS) -> list[dict]:
    vehicle = presets.mazilu_gheti(V).vehicle
    f = np.linspace(10.0, 2000.0, n)
    t = tracks()["timoshenko"]
    r = t.rail
    smeared = Track(Rail(r.bending_stiffness, r.mass, kind="timoshenko", shear_stiffness=r.shear_stiffness,
                         rotary_inertia=r.rotary_inertia), t.smeared().support)
    fns = {"baseline: continuous 3-wheel FRF, smeared track": lambda: symbogie.frf(Model(smeared, vehicle), f)}
    for name, track in tracks().items():
        if names and name not in names:
            continue
        for rtol in sorted({DEFAULT_RTOL, 1e-6}, reverse=True):  # one row when the default is 1e-6
            for m in methods:
                tag = f"{name}, rtol {rtol:g}, {m}"
                fns[f"moving_receptance, H = 3, {tag}"] = (
                    lambda tr=track, r=rtol, m=m: moving_receptance(tr, f, V, harmonics=3, rtol=r, method=m))
                fns[f"3-wheel FRF with sidebands, {tag}"] = (
                    lambda tr=track, r=rtol, m=m: frf(Model(tr, vehicle), f, rtol=r, method=m))
    best = _interleaved(fns, repeat)
    ref = best["baseline: continuous 3-wheel FRF, smeared track"]
    return [{"figure": f"{k} ({n} frequencies)", "seconds": v, "ratio_to_baseline": v / ref, "target": "<= 20x"}
            for k, v in best.items()]


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--json", help="write the rows to this file")
    p.add_argument("--n", type=int, default=1000, help="frequencies (the issue's figure: 1000)")
    p.add_argument("--track", action="append", choices=sorted(tracks()), help="only this rail (repeatable)")
    p.add_argument("--method", action="append", choices=METHODS, help="only this method (repeatable)")
    args = p.parse_args(argv)
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    rows = figures(args.repeat, args.n, names=args.track, methods=tuple(args.method or METHODS))
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    for r in rows:
        print(f"{r['figure']:<90} {r['seconds']:9.3f} s  {r['ratio_to_baseline']:8.1f}x  (target {r['target']})")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()
