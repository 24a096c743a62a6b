"""Speed sweeps (issue 9) and the 48-wheel resonance search (issue 10), against the per-speed path in the same run.

Usage::

    .venv/bin/python benchmarks/speed.py            # the 200-speed sweep, new path and the per-speed path
    .venv/bin/python benchmarks/speed.py --train    # also resonances() of the 48-wheel train
                                                     # (default threads against one, interleaved)
    .venv/bin/python benchmarks/speed.py --train-only --repeat 5
    .venv/bin/python benchmarks/speed.py --baseline e80b5e1 --repeat 3 [--train]
                                                     # against the code of an earlier commit, interleaved

Rows:

1. ``speed_sweep(mazilu_gheti(), linspace(0, 2 V_cr, 200))``: the dead-load deflection on 400 points
   and the undamped resonances at every speed (a full search per speed; by default in one forked
   process per CPU, and with ``workers=1`` in this process, whose results must be equal), and the same resonances
   with the poles followed from speed to speed
   (:func:`symbogie.analysis.resonance.resonances_over_speeds`);
2. the per-speed path written out: ``deflection`` and ``resonances(..., check=False)`` at each
   speed; the ratio, and whether the poles of the followed path agree;
3. the high-precision fallback (:mod:`symbogie.numeric.precision`): how many frequencies each path
   recomputed in mpmath, and the seconds that took (``precision.stats``);
4. with ``--baseline REV``: the sweep (and with ``--train`` the 48-wheel search) timed in fresh
   processes, alternately with this tree's ``symbogie`` and with the one of commit ``REV``
   (``git archive`` into a temporary directory, first on ``sys.path``), ``--repeat`` times each:
   best and median of each, their ratio, and whether the resonances are the same.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

import symbogie
from symbogie.analysis.dispersion import SWEEP_WORKERS_MAX
from symbogie.analysis.frf import deflection
from symbogie.analysis.resonance import resonances, resonances_over_speeds
from symbogie.model import presets
from symbogie.numeric import precision


def per_speed(model, speeds, x):
    """The sweep's numbers the old way: a full resonance search at every speed."""
    out = []
    for V in speeds:
        m = model.with_speed(float(V))
        deflection(m, x)
        out.append(resonances(m, undamped=True, check=False))
    return out


def timed(fn):
    precision.stats(reset=True)
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t, precision.stats(reset=True)


#: Timed in a fresh process with the ``symbogie`` found first on ``sys.path`` (argv: package dir, what).
CHILD = r"""
import json, sys, time, warnings
sys.path.insert(0, sys.argv[1])
import numpy as np
import symbogie
from symbogie.model import presets
warnings.simplefilter("ignore")
out = {"package": symbogie.__file__}
if sys.argv[2] == "sweep":
    model = presets.mazilu_gheti()
    speeds = np.linspace(0.0, 2.0 * symbogie.critical_speeds(model.track).speed[0], 200)
    symbogie.speed_sweep(model, speeds[:3])
    t = time.perf_counter()
    s = symbogie.speed_sweep(model, speeds)
    out["seconds"] = time.perf_counter() - t
    out["result"] = [[float(f) for f in r] for r in s.resonance_hz]
else:
    sys.path.insert(0, sys.argv[3])
    from run import train
    from symbogie.analysis.resonance import resonances
    m = train(48)
    resonances(presets.mazilu_gheti(), undamped=True)
    t = time.perf_counter()
    r = resonances(m, undamped=True)
    out["seconds"] = time.perf_counter() - t
    out["result"] = [[p.real, p.imag] for p in np.sort_complex(r.poles_hz)] + [[float(r.count or -1), 0.0]]
print(json.dumps(out))
"""


def child(package: str, what: str) -> dict:
    """Seconds and result of ``what`` ('sweep' or 'train') in a fresh process with ``package`` first."""
    run = subprocess.run([sys.executable, "-c", CHILD, package, what, str(Path(__file__).parent)],
                         capture_output=True, text=True, check=True)
    return json.loads(run.stdout.strip().splitlines()[-1])


def against_baseline(rev: str, repeat: int, what: list) -> None:
    """Row 4: this tree against commit ``rev``, interleaved runs in fresh processes."""
    here = str(Path(__file__).resolve().parent.parent)
    with tempfile.TemporaryDirectory() as tmp:
        archive = subprocess.run(["git", "-C", here, "archive", rev, "symbogie"], capture_output=True, check=True)
        subprocess.run(["tar", "-x", "-C", tmp], input=archive.stdout, check=True)
        for w in what:
            runs = {"new": [], "old": []}
            for _ in range(repeat):
                runs["new"].append(child(here, w))
                runs["old"].append(child(tmp, w))
            t = {k: np.array([r["seconds"] for r in v]) for k, v in runs.items()}
            same = _same(runs["new"][0]["result"], runs["old"][0]["result"])
            print(f"{w:6s} vs {rev}: new best {t['new'].min():6.2f} s median {np.median(t['new']):6.2f} s | "
                  f"old best {t['old'].min():6.2f} s median {np.median(t['old']):6.2f} s | "
                  f"ratio (best) {t['old'].min() / t['new'].min():5.2f}x | results equal: {same}")


def _same(x: list, y: list) -> str:
    """'yes' if equal, else the largest difference [Hz] (or 'shapes differ')."""
    if len(x) != len(y) or any(len(u) != len(v) for u, v in zip(x, y)):
        return "shapes differ"
    d = max((abs(a - b) for u, v in zip(x, y) for a, b in zip(u, v)), default=0.0)
    return "yes" if d == 0 else f"to {d:.1e} Hz"


def train_search(t48, repeat: int) -> None:
    """``resonances(t48)`` with the default threads and on one thread, interleaved ``repeat`` times each."""
    from symbogie.numeric import parallel

    times: dict = {None: [], 1: []}
    cpu: dict = {None: [], 1: []}
    out: dict = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        resonances(t48, undamped=True)  # caches outside the measurement
        for _ in range(repeat):
            for threads in (None, 1):
                with symbogie.options(threads=threads):
                    c = time.process_time()
                    out[threads], t, st = timed(lambda: resonances(t48, undamped=True))
                    times[threads].append(t)
                    cpu[threads].append(time.process_time() - c)
    r = out[None]
    equal = np.array_equal(r.poles_hz, out[1].poles_hz) and r.count == out[1].count
    med = float(np.median(times[None]))
    print(f"48-wheel train, resonances() default 5-200 Hz: {r.poles_hz.size} poles, count {r.count}, "
          f"fallback {st['refined']} frequencies; load {os.getloadavg()[0]:.2f}")
    print(f"  default ({parallel.thread_count()} threads) best {min(times[None]):.2f} s, median {med:.2f} s, "
          f"CPU {np.median(cpu[None]):.2f} s   (target < 2 s: {'met' if med < 2 else 'MISSED'})")
    print(f"  one thread                best {min(times[1]):.2f} s, median {np.median(times[1]):.2f} s, "
          f"CPU {np.median(cpu[1]):.2f} s   ratio {np.median(times[1]) / med:.2f}x   equal: {equal}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200, help="number of speeds (default 200)")
    ap.add_argument("--train", action="store_true", help="also resonances() of the 48-wheel train")
    ap.add_argument("--train-only", action="store_true", help="only the 48-wheel search")
    ap.add_argument("--baseline", metavar="REV", help="time against the symbogie of git commit REV (fresh processes)")
    ap.add_argument("--repeat", type=int, default=3,
                    help="runs of each side with --baseline, and of the 48-wheel search (default 3)")
    args = ap.parse_args(argv)
    if args.baseline:
        what = ["train"] if args.train_only else ["sweep"] + (["train"] if args.train else [])
        against_baseline(args.baseline, args.repeat, what)
        return 0
    if args.train_only:
        sys.path.insert(0, str(Path(__file__).parent))
        from run import train

        train_search(train(48), args.repeat)
        return 0
    model = presets.mazilu_gheti()
    vcr = symbogie.critical_speeds(model.track).speed[0]
    speeds = np.linspace(0.0, 2.0 * vcr, args.n)
    xw = np.asarray(model.vehicle.positions)
    x = np.concatenate([np.linspace(xw.min() - 10.0, 10.0, 400), xw])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        symbogie.speed_sweep(model, speeds[:3])  # kernels and caches outside the measurement
        sweep, t_new, _ = timed(lambda: symbogie.speed_sweep(model, speeds))  # default: a process per CPU
        serial, t_ser, st_new = timed(lambda: symbogie.speed_sweep(model, speeds, workers=1))
        _, t_res, _ = timed(lambda: resonances_over_speeds(model, speeds, undamped=True))
        old, t_old, st_old = timed(lambda: per_speed(model, speeds, x))
        followed, info = resonances_over_speeds(model, speeds, undamped=True, info=True)
    same = all(
        a.poles_hz.shape == b.poles_hz.shape and np.allclose(a.poles_hz, b.poles_hz, atol=1e-7)
        for a, b in zip(followed, old)
    )
    print(f"speed sweep, {args.n} speeds 0..2 V_cr = {2 * vcr:.1f} m/s (400 points + undamped resonances)")
    n_proc = min(SWEEP_WORKERS_MAX, os.cpu_count() or 1)  # what the default chose (Linux: fork)
    equal = all(np.array_equal(a, b) for a, b in zip(sweep.resonance_hz, serial.resonance_hz))
    print(f"  speed_sweep (default, {n_proc} processes) {t_new:6.2f} s   equal to workers=1: {equal}")
    print(f"  speed_sweep(workers=1)            {t_ser:8.2f} s   (poles followed instead: {t_res:.2f} s)")
    print(f"  per-speed full searches           {t_old:8.2f} s   ratio {t_old / t_new:5.2f}x   target < 10 s: "
          f"{'met' if t_new < 10 else 'MISSED'}")
    print(f"  followed: speeds followed / searched afresh {info['continued']} / {info['searched']}; "
          f"poles equal to the full searches: {same}")
    for name, st in (("speed_sweep(workers=1)", st_new), ("per-speed", st_old)):
        print(f"  high-precision fallback ({name}): {st['refined']} of {st['frequencies']} frequencies in "
              f"{st['calls']} calls, {st['seconds']:.3f} s")
    if args.train:
        sys.path.insert(0, str(Path(__file__).parent))
        from run import train

        train_search(train(48), args.repeat)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
