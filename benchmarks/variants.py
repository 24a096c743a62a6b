"""Benchmarks of the track variants (issue 8): each figure against a baseline measured in the same run.

Usage::

    .venv/bin/python benchmarks/variants.py            # the table
    .venv/bin/python benchmarks/variants.py --json out.json

* FRF of the paper's three-axle bogie at 10,000 frequencies on a Timoshenko rail, on slab track
  and on a track with every variant feature, as a ratio to the same FRF on today's
  Euler-Bernoulli track (the issue's target: within 2x). Interleaved, minimum over repeats.
* Generating the kernel of a new variant in a fresh process with an empty cache (SymPy
  derivation and code generation), wall time against the issue's 10 s, and the cold start of
  the same process once the kernel is cached (the numeric path without SymPy).

Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import symbogie
from symbogie import Mass, Model, Rail, Spring, Track, presets


def _interleaved(fns: dict, repeat: int) -> dict:
    for fn in fns.values():
        fn()  # warm-up: kernels generated or loaded, caches filled
    best = {k: float("inf") for k in fns}
    for _ in range(repeat):
        for k, fn in fns.items():
            t = time.perf_counter()
            fn()
            best[k] = min(best[k], time.perf_counter() - t)
    return best


def tracks() -> dict:
    base = presets.mazilu_gheti_track()
    return {
        "euler-bernoulli (baseline)": base,
        "timoshenko": presets.timoshenko_track(),
        "slab track": presets.slab_track(),
        "everything (TN-SG-MB-SG)": Track(
            Rail(6.42e6, 60.0, kind="timoshenko", shear_stiffness=2.5e8, rotary_inertia=0.24, axial_force=-5e5),
            (Spring(300e6, 3e4, shear_stiffness=1e5), Mass(1300.0, bending_stiffness=2.2e8),
             Spring(100e6, 6e4, shear_stiffness=3e5)),
        ),
    }


def frf_ratios(repeat: int, n: int = 10_000) -> list[dict]:
    vehicle = presets.mazilu_gheti().vehicle
    f = np.linspace(1.0, 2000.0, n)
    fns = {name: (lambda t=t: symbogie.frf(Model(t, vehicle), f)) for name, t in tracks().items()}
    best = _interleaved(fns, repeat)
    ref = best["euler-bernoulli (baseline)"]
    return [{"figure": f"3-wheel FRF, {n} frequencies: {k}", "seconds": v, "ratio_to_baseline": v / ref,
             "target": "<= 2x"} for k, v in best.items()]


CODE = """
import time, sys
t0 = time.perf_counter()
import symbogie
from symbogie.numeric.kernels import get_kernel
get_kernel({sig!r})
print(time.perf_counter() - t0, 'sympy' in sys.modules)
"""


def generation(signatures=("T-S-M-S", "EB-S-MB-S", "TN-SG-MB-SG")) -> list[dict]:
    rows = []
    for sig in signatures:
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, SYMBOGIE_CACHE_DIR=cache)
            out = []
            for _ in range(2):  # first: generate; second: load the cached file
                t = time.perf_counter()
                r = subprocess.run([sys.executable, "-c", CODE.format(sig=sig)], env=env, capture_output=True,
                                   text=True, check=True)
                wall = time.perf_counter() - t
                inner, sympy_loaded = r.stdout.split()
                out.append((wall, float(inner), sympy_loaded == "True"))
        rows.append({"figure": f"new variant kernel {sig}: generate (fresh process)", "seconds": out[0][0],
                     "inside_process": out[0][1], "target": "< 10 s", "imports_sympy": out[0][2]})
        rows.append({"figure": f"new variant kernel {sig}: cached (fresh process)", "seconds": out[1][0],
                     "inside_process": out[1][1], "target": "no SymPy", "imports_sympy": out[1][2]})
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--json", metavar="FILE")
    args = ap.parse_args(argv)
    rows = frf_ratios(args.repeat) + generation()
    width = max(len(r["figure"]) for r in rows)
    for r in rows:
        extra = f"ratio {r['ratio_to_baseline']:.2f}" if "ratio_to_baseline" in r else (
            f"SymPy imported: {r['imports_sympy']}")
        print(f"{r['figure']:<{width}}  {r['seconds'] * 1e3:9.1f} ms  {extra:<24} target {r['target']}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
