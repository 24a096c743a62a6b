"""Benchmarks of issue 5: every figure as a ratio against a baseline measured in the same run.

Usage::

    .venv/bin/python benchmarks/run.py                 # all figures, printed as a table
    .venv/bin/python benchmarks/run.py --quick         # fewer repeats, growth up to 1e5
    .venv/bin/python benchmarks/run.py --plots docs/_static --json results.json

The baseline (``benchmarks/baseline.py``) is the straightforward vectorised
implementation of issue 5: companion matrices of ``P`` for all frequencies,
one batched ``numpy.linalg.eigvals``, residues, ``exp`` for every root and
offset, batched solve. For figures whose code has no frozen copy (poles,
widget update) the baseline is the same symbogie code with the fast root path
switched off (``symbogie.options(fast_path=False)``: eigenvalues at every
frequency, as the baseline). Times are the minimum over repeats, baseline and
symbogie runs interleaved so that load from other processes hits both alike.
Fresh-process figures (cold start, code generation) are wall times of a
subprocess, with its CPU time alongside, compared with the issue's targets.

The environment is measured as it is (``OPENBLAS_CORETYPE`` etc. are printed,
not changed). Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import baseline  # noqa: E402

import symbogie  # noqa: E402
from symbogie import Model, Vehicle, presets  # noqa: E402
from symbogie.analysis.frf import frf  # noqa: E402


def _min_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def compare(fast, base, repeat):
    """Interleaved timing: (fast seconds, baseline seconds), each the minimum over ``repeat``."""
    fast()
    base()  # warm-up (imports, caches)
    tf, tb = [], []
    for _ in range(repeat):
        tb.append(_min_time(base, 1))
        tf.append(_min_time(fast, 1))
    return min(tf), min(tb)


def with_robust_roots(fn):
    """``fn`` with the fast root path switched off (the eigenvalue baseline inside symbogie)."""

    def run():
        with symbogie.options(fast_path=False):
            return fn()

    return run


def train(n_wheels: int, speed: float = 60.0) -> Model:
    """A train of four-axle cars: bogie wheelbase 2.5 m, bogie centres 17.5 m, cars 25 m long."""
    pattern = [2.5, 15.0, 2.5, 5.0]
    spacing = tuple(pattern[i % 4] for i in range(n_wheels - 1))
    p = presets.mazilu_gheti(speed)
    v = p.vehicle
    return Model(
        p.track,
        Vehicle(speed=speed, wheel_mass=v.wheel_mass, axle_spacing=spacing, static_load=v.static_load,
                contact_stiffness=v.contact_stiffness),
    )


def fresh_process(code: str, env=None):
    """Wall and CPU time [s] of ``python -c code`` in a new process, and its stdout."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, out.stdout.strip()


COLD_START = """
import time; t0 = time.perf_counter()
import numpy as np
import symbogie
r = symbogie.frf(symbogie.presets.mazilu_gheti(), np.linspace(10, 2000, 2000))
print(time.perf_counter() - t0)
"""

CODEGEN = """
import time; t0 = time.perf_counter()
import numpy as np
import symbogie.numeric.kernels as k
k.BUILTIN = {}  # treat the three-layer chain as new: derive, generate, cache, load
k.get_kernel.cache_clear()
from symbogie import presets, receptance
g = receptance(presets.three_layer(), np.linspace(0, 3000, 100), [0.0], speed=50.0)
assert "sympy" in __import__("sys").modules and np.all(np.isfinite(g))
print(time.perf_counter() - t0)
"""

MEMORY = """
import resource, time
import numpy as np
import symbogie
f = np.linspace(10, 2000, {n})
t = time.perf_counter()
r = symbogie.frf(symbogie.presets.mazilu_gheti(), f)
print(time.perf_counter() - t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""


def environment() -> dict:
    info = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
        "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE", "(unset)"),
        "OPENBLAS_L2_SIZE": os.environ.get("OPENBLAS_L2_SIZE", "(unset)"),
        "load_average": os.getloadavg(),
    }
    try:
        from threadpoolctl import threadpool_info

        info["blas"] = [
            {k: d.get(k) for k in ("internal_api", "version", "architecture", "num_threads")} for d in threadpool_info()
        ]
    except ImportError:
        info["blas"] = "threadpoolctl not installed"
    return info


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats; growth up to 1e5 frequencies")
    ap.add_argument("--plots", metavar="DIR", help="write perf_frequencies.png and perf_wheels.png here")
    ap.add_argument("--json", metavar="FILE", help="write all results as JSON")
    ap.add_argument("--markdown", metavar="FILE", help="write the results table as Markdown (for docs/performance.md)")
    args = ap.parse_args(argv)
    repeat = 3 if args.quick else 7

    env = environment()
    print("environment:", json.dumps(env))
    rows = []

    def row(name, t_fast, t_base=None, target=None, note=""):
        ratio = None if t_base is None else t_base / t_fast
        if target is None:
            met = None
        elif target[0] == "ratio":
            met = ratio >= target[1]
        else:
            met = t_fast <= target[1]
        rows.append(
            dict(name=name, symbogie_s=t_fast, baseline_s=t_base, ratio=ratio, target=target, met=met, note=note)
        )
        tb = "" if t_base is None else f"{t_base:9.4f}"
        rt = "" if ratio is None else f"{ratio:6.1f}x"
        tg = "" if target is None else (f">= {target[1]:g}x" if target[0] == "ratio" else f"<= {target[1]:g} s")
        verdict = "" if met is None else ("met" if met else "MISSED")
        print(f"{name:44s} {t_fast:9.4f} {tb:>9s} {rt:>7s}  {tg:>9s} {verdict} {note}")
        sys.stdout.flush()

    print(f"{'figure':44s} {'symbogie':>9s} {'baseline':>9s} {'ratio':>7s}  {'target':>9s}")
    model = presets.mazilu_gheti()
    f10k = np.linspace(10, 2000, 10_000)

    # 1. 3-wheel FRF, 10,000 frequencies
    tf, tb = compare(lambda: frf(model, f10k), lambda: baseline.frf(model, f10k), repeat)
    row("3-wheel FRF, 10,000 freq (10-2000 Hz)", tf, tb, ("ratio", 5))

    # 2. receptance 10,000 x 50
    xs = np.linspace(-10, 10, 50)
    tf, tb = compare(
        lambda: symbogie.receptance(model, f10k, xs),
        lambda: baseline.receptance(model.track, f10k, xs, model.speed),
        repeat,
    )
    row("receptance, 10,000 freq x 50 positions", tf, tb)

    # 3. undamped resonances
    try:
        from symbogie.analysis.resonance import resonances
    except ImportError:
        print("resonances: symbogie.analysis.resonance.resonances not available, skipped")
    else:
        fn = lambda: resonances(model, undamped=True)  # noqa: E731
        tf, tb = compare(fn, with_robust_roots(fn), max(2, repeat // 2))
        row("undamped resonances (poles 5-200 Hz)", tf, tb, note="baseline: fast_path off")

    # 4. 48-wheel train
    t48 = train(48)
    f2k = np.linspace(10, 2000, 2000)
    tf, tb = compare(lambda: frf(t48, f2k), lambda: baseline.frf(t48, f2k), max(2, repeat // 2))
    row("48-wheel train FRF, 2,000 freq", tf, tb)

    # 5. notebook-03 widget update (a damping-slider step: FRF at 2,000 points + pole tracking)
    try:
        from symbogie.app import widgets
    except ImportError:
        print("widget update: symbogie.app.widgets not available, skipped")
    else:
        start = widgets.update(widgets.State(damping_scale=1.0))
        scales = iter(np.linspace(0.99, 0.01, 1000))

        def step():
            return widgets.update(widgets.State(damping_scale=float(next(scales))), start)

        tf, tb = compare(step, with_robust_roots(step), repeat)
        row("widget update (notebook 03), 2,000 points", tf, tb, ("time", 0.05), note="baseline: fast_path off")

    # 6. cold start
    walls = [fresh_process(COLD_START) for _ in range(3)]
    wall, cpu, _ = min(walls)
    row("cold start: import + first FRF (fresh proc)", wall, None, ("time", 1.5), note=f"cpu {cpu:.2f} s")

    # 7. derivation + code generation of a three-layer chain, empty cache
    runs = []
    for _ in range(3):  # each in a fresh process with a fresh, empty cache
        with tempfile.TemporaryDirectory() as tmp:
            runs.append(fresh_process(CODEGEN, dict(os.environ, SYMBOGIE_CACHE_DIR=tmp)))
    wall, cpu, _ = min(runs)
    row("derive + codegen 3-layer chain (fresh, empty cache)", wall, None, ("time", 5.0), note=f"cpu {cpu:.2f} s")

    # 8. growth with the number of frequencies
    sizes = [100, 300, 1000, 3000, 10_000, 30_000, 100_000] + ([] if args.quick else [300_000, 1_000_000])
    growth_f = []
    for n in sizes:
        f = np.linspace(10, 2000, n)
        r = max(2, min(repeat, int(3e5 // n)))
        if n <= (30_000 if args.quick else 100_000):
            t_fast, t_base = compare(lambda f=f: frf(model, f), lambda f=f: baseline.frf(model, f), r)
        else:
            t_fast, t_base = _min_time(lambda f=f: frf(model, f), r), None
        growth_f.append(dict(n=n, symbogie_s=t_fast, baseline_s=t_base))
        base = "" if t_base is None else f", baseline {t_base:.4f} s"
        print(f"  growth n_freq={n:>8d}: symbogie {t_fast:.4f} s{base}")
    n_mem = 100_000 if args.quick else 1_000_000
    wall, cpu, out = fresh_process(MEMORY.format(n=n_mem))
    t_mem, rss = (float(v) for v in out.split())
    print(f"  {n_mem} frequencies in a fresh process: frf {t_mem:.2f} s, peak RSS {rss:.0f} MiB")

    # 9. growth with the number of wheels
    growth_w = []
    for nw in [1, 2, 3, 6, 12, 24, 48]:
        m = train(nw) if nw != 3 else model
        t_fast, t_base = compare(lambda m=m: frf(m, f2k), lambda m=m: baseline.frf(m, f2k), max(2, repeat // 2))
        growth_w.append(dict(n_wheels=nw, symbogie_s=t_fast, baseline_s=t_base))
        print(f"  growth n_wheels={nw:>3d}: symbogie {t_fast:.4f} s, baseline {t_base:.4f} s")

    results = dict(environment=env, figures=rows, growth_frequencies=growth_f, growth_wheels=growth_w,
                   memory=dict(n_freq=n_mem, seconds=t_mem, peak_rss_mib=rss))
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1, default=float))
    if args.plots:
        plot(results, Path(args.plots))
    if args.markdown:
        Path(args.markdown).write_text(markdown(results))
    return 0


def markdown(results: dict) -> str:
    """The figures, growth and environment as Markdown tables."""
    env = results["environment"]
    out = [
        f"Run on {env['machine']}, {env['cpus']} CPUs (shared), Python {env['python']}, NumPy {env['numpy']}, "
        f"OPENBLAS_CORETYPE {env['OPENBLAS_CORETYPE']}, load average at start "
        f"{', '.join(f'{x:.1f}' for x in env['load_average'])}.",
        "",
        "| figure | symbogie | baseline | ratio | target |",
        "|---|---:|---:|---:|---|",
    ]
    for r in results["figures"]:
        t = r["target"]
        tgt = "" if t is None else (f">= {t[1]:g}x" if t[0] == "ratio" else f"<= {t[1]:g} s")
        if r["met"] is not None:
            tgt += " (met)" if r["met"] else " (**missed**)"
        base = "" if r["baseline_s"] is None else f"{r['baseline_s'] * 1e3:.1f} ms"
        ratio = "" if r["ratio"] is None else f"{r['ratio']:.1f}x"
        note = f" ({r['note']})" if r["note"] else ""
        out.append(f"| {r['name']}{note} | {r['symbogie_s'] * 1e3:.1f} ms | {base} | {ratio} | {tgt} |")
    out += ["", "| frequencies | symbogie | baseline | ratio |", "|---:|---:|---:|---:|"]
    for r in results["growth_frequencies"]:
        b, t = r["baseline_s"], r["symbogie_s"]
        base = "" if b is None else f"{b * 1e3:.1f} ms"
        ratio = "" if b is None else f"{b / t:.1f}x"
        out.append(f"| {r['n']:,} | {t * 1e3:.1f} ms | {base} | {ratio} |")
    mem = results["memory"]
    out += ["", f"{mem['n_freq']:,} frequencies in a fresh process: {mem['seconds']:.2f} s, "
                f"peak resident memory {mem['peak_rss_mib']:.0f} MiB.", ""]
    out += ["| wheels (2,000 frequencies) | symbogie | baseline | ratio |", "|---:|---:|---:|---:|"]
    for r in results["growth_wheels"]:
        out.append(f"| {r['n_wheels']} | {r['symbogie_s'] * 1e3:.1f} ms | {r['baseline_s'] * 1e3:.1f} ms | "
                   f"{r['baseline_s'] / r['symbogie_s']:.1f}x |")
    return "\n".join(out) + "\n"


def plot(results: dict, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    g = results["growth_frequencies"]
    n = np.array([r["n"] for r in g], float)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.loglog(n, [r["symbogie_s"] for r in g], "o-", label="symbogie (certified fast path)")
    nb = [r["n"] for r in g if r["baseline_s"] is not None]
    tb = [r["baseline_s"] for r in g if r["baseline_s"] is not None]
    ax.loglog(nb, tb, "s--", label="baseline (eigvals everywhere)")
    ax.loglog(n, g[-1]["symbogie_s"] * n / n[-1], ":", color="grey", label="linear")
    ax.set_xlabel("number of frequencies")
    ax.set_ylabel("3-wheel FRF time [s]")
    ax.set_title("Cost against number of frequencies")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "perf_frequencies.png", dpi=110)
    plt.close(fig)

    g = results["growth_wheels"]
    nw = [r["n_wheels"] for r in g]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.loglog(nw, [r["symbogie_s"] for r in g], "o-", label="symbogie")
    ax.loglog(nw, [r["baseline_s"] for r in g], "s--", label="baseline")
    ax.set_xlabel("number of wheels")
    ax.set_ylabel("FRF time at 2,000 frequencies [s]")
    ax.set_title("Cost against number of wheels")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "perf_wheels.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
