"""Throughput of parameter studies (symbogie.sweep): models per second on 1 and on 2 workers, as a ratio.

Usage::

    .venv/bin/python benchmarks/sweep.py             # 384 models, 500 frequencies (the issue's case)
    .venv/bin/python benchmarks/sweep.py --quick     # 96 models
    .venv/bin/python benchmarks/sweep.py --json results.json

The study is the paper's preset (``mazilu-gheti``) with FRFs of contact force,
wheel and rail at 500 frequencies, on a grid of ballast stiffness x speed,
chunks of 16 models. Each configuration writes a fresh Zarr store; the rate is
models / wall time of :func:`symbogie.sweep.run`, store writes included:

- ``1 worker``: ``workers=1``, every chunk in this process (the baseline);
- ``2 workers``: a ``LocalCluster`` of 2 single-threaded worker processes,
  started before the clock (its start-up is reported on its own line), passed
  as ``scheduler``, the workers writing the FRFs (``write="workers"``, the
  default of local workers) or sending them back to be written here
  (``write="driver"``, the default with a remote scheduler);
- ``ProcessPoolExecutor``: a warm pool of 2 processes passed as ``scheduler``
  (no Dask), the workers writing;
- ``2 workers, cold``: ``workers=2``, cluster start-up included;

and the peak memory of a fresh process running a small and an 8 x larger study
in itself (memory bounded by the chunk size, not the study size).

Runs are interleaved (1, 2, 1, 2, ...) and the best of ``--repeat`` is kept,
so that load from other processes hits both alike. The ratio is the figure;
the issue asks for >= 1.6 on a 2-core machine. CPU time per model (this
process plus the workers) is printed too: it does not depend on the load of
the machine, and 2 x (serial CPU / parallel CPU) bounds the ratio that 2 idle
cores can give. Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

import symbogie.sweep as sweep


def study(n_models: int, n_freq: int = 500, chunk: int = 16):
    n_speed = 8
    n_k = max(1, n_models // n_speed)
    return sweep.parse_study({
        "model": "mazilu-gheti",
        "chunk_size": chunk,
        "outputs": {"frequency_hz": {"start": 10.0, "stop": 200.0, "num": n_freq},
                    "quantities": ["contact_force", "wheel", "rail"]},
        "vary": [
            {"parameter": "ballast.stiffness", "logspace": [50e6, 800e6, n_k]},
            {"parameter": "vehicle.speed", "linspace": [20.0, 120.0, n_speed]},
        ],
    })


def _cpu_seconds() -> float:
    return time.process_time()


def timed_run(st, tmp: Path, client=None, executor=None, **kw) -> tuple:
    """``(wall, cpu)`` [s] of one run; ``cpu`` sums this process and, with a client, its workers
    (with an ``executor`` only this process: a pool's workers are not measured)."""
    out = tmp / f"run-{time.monotonic_ns()}.zarr"
    before = sum(client.run(_cpu_seconds).values()) if client is not None else 0.0
    c = time.process_time()
    t = time.perf_counter()
    s = sweep.run(st, out=out, scheduler=client if executor is None else executor, **kw)
    wall = time.perf_counter() - t
    cpu = time.process_time() - c
    if client is not None:
        cpu += sum(client.run(_cpu_seconds).values()) - before
    assert s.complete and s.computed == st.n_chunks and s.failed_models == 0
    shutil.rmtree(out)
    return wall, cpu


_MEMORY_CHILD = """
import resource, sys, tempfile
sys.path.insert(0, {here!r})
import sweep as bench
import symbogie.sweep as sweep
st = bench.study({n})
with tempfile.TemporaryDirectory() as d:
    sweep.run(st, out=d + "/m.zarr", workers=1)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def peak_memory_mb(n_models: int) -> float:
    """Peak resident memory [MB] of a fresh process running a study of ``n_models`` in this process."""
    import subprocess

    code = _MEMORY_CHILD.format(here=str(Path(__file__).resolve().parent), n=n_models)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return int(out.split()[-1]) / 1024.0  # ru_maxrss is in kB on Linux


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="96 models instead of 384")
    ap.add_argument("--repeat", type=int, default=3, help="interleaved repeats (best kept), default 3")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    args = ap.parse_args(argv)

    import logging

    from distributed import Client, LocalCluster

    st = study(96 if args.quick else 384)
    print(f"python {platform.python_version()}, {os.cpu_count()} CPUs, numpy {np.__version__}; "
          f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}, OPENBLAS_NUM_THREADS="
          f"{os.environ.get('OPENBLAS_NUM_THREADS')}")
    print(f"study: {st.n_models} models x {st.frequency_hz.size} frequencies x {st.n_wheels} wheels, "
          f"{st.n_chunks} chunks of {st.chunk_size}")
    serial, parallel, driver, pooled = [], [], [], []
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        t = time.perf_counter()
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=logging.ERROR)
        client = Client(cluster)
        startup = time.perf_counter() - t
        pool = ProcessPoolExecutor(max_workers=2)
        timed_run(st, tmp, executor=pool, write="workers")  # start and warm the pool's processes
        try:
            timed_run(st, tmp, client=client)  # warm the workers (imports, kernels)
            timed_run(st, tmp, workers=1)
            for _ in range(args.repeat):
                serial.append(timed_run(st, tmp, workers=1))
                parallel.append(timed_run(st, tmp, client=client, write="workers"))
                driver.append(timed_run(st, tmp, client=client, write="driver"))
                pooled.append(timed_run(st, tmp, executor=pool, write="workers"))
        finally:
            client.close()
            cluster.close()
            pool.shutdown()
        cold = timed_run(st, tmp, workers=2)[0]
    n = st.n_models
    (w1, c1), (w2, c2), (w3, c3), (w4, _) = min(serial), min(parallel), min(driver), min(pooled)
    r1, r2, r3, r4, rc = n / w1, n / w2, n / w3, n / w4, n / cold
    rows = [
        ("1 worker (this process)", r1, 1.0, 1e3 * c1 / n),
        ("2 workers, workers write (LocalCluster)", r2, r2 / r1, 1e3 * c2 / n),
        ("2 workers, this process writes", r3, r3 / r1, 1e3 * c3 / n),
        ("2 workers, ProcessPoolExecutor (warm)", r4, r4 / r1, float("nan")),
        ("2 workers, workers=2 (start-up included)", rc, rc / r1, float("nan")),
    ]
    print(f"{'configuration':44s} {'models/s':>10s} {'ratio':>7s} {'CPU ms/model':>13s}")
    for name, rate, ratio, cpu in rows:
        print(f"{name:44s} {rate:10.1f} {ratio:7.2f} {cpu:13.2f}")
    # On idle cores the 2 workers would run at 2 x (serial CPU / parallel CPU) the serial rate at best:
    print(f"CPU per model, 1 worker / 2 workers writing: {c1 / c2:.2f} (the ratio on 2 idle cores is at most "
          f"{2 * c1 / c2:.2f}); load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    print(f"LocalCluster start-up: {startup:.2f} s")
    sizes = (96, 768) if args.quick else (192, 1536)
    mem = [peak_memory_mb(k) for k in sizes]
    print(f"peak memory of one process running the study: {sizes[0]} models {mem[0]:.0f} MB, "
          f"{sizes[1]} models {mem[1]:.0f} MB (chunks of 16: bounded by the chunk, not the study)")
    if args.json:
        Path(args.json).write_text(json.dumps({
            "n_models": n, "n_frequencies": int(st.frequency_hz.size), "chunk_size": st.chunk_size,
            "models_per_s_1_worker": r1, "models_per_s_2_workers": r2, "models_per_s_2_workers_cold": rc,
            "ratio_2_over_1": r2 / r1, "models_per_s_2_workers_driver_writes": r3, "cluster_startup_s": startup,
            "models_per_s_process_pool_2": r4, "ratio_process_pool_2_over_1": r4 / r1,
            "cpu_ms_per_model_1_worker": 1e3 * c1 / n, "cpu_ms_per_model_2_workers": 1e3 * c2 / n,
            "load_average": os.getloadavg()[0], "peak_memory_mb": dict(zip(map(str, sizes), mem)),
        }, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
