"""Peak memory of the streamed command-line paths (issue 13): ``symbogie frf --n 3000000 --csv`` under 500 MB.

Runs each command in a fresh interpreter and reads its peak resident set size
(``resource.getrusage(RUSAGE_CHILDREN).ru_maxrss``, Linux: kB) and wall time; the output goes
to a temporary file that is removed afterwards. The ratio against a small baseline request of
the same command, in the same run, shows that memory does not grow with the grid.

Usage::

    .venv/bin/python benchmarks/memory.py            # the 3e6-frequency FRF (about a minute per 1e6)
    .venv/bin/python benchmarks/memory.py --quick    # 3e5 frequencies
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BUDGET_MB = 500.0
CODE = "import sys; from symbogie.app.cli import main; sys.exit(main(sys.argv[1:]))"


def peak(args: list[str]) -> tuple[float, float, int]:
    """Peak RSS [MB], wall time [s] and output size [bytes] of ``symbogie ARGS -o tmp`` in a child process."""
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "out"
        t0 = time.perf_counter()
        # a fresh child per measurement; ru_maxrss of RUSAGE_CHILDREN is the max over the children so far,
        # so each measurement runs in its own grandchild, reported by a small wrapper
        wrapper = (
            "import resource, subprocess, sys; "
            "rc = subprocess.call(sys.argv[1:]); "
            "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(rc)"
        )
        p = subprocess.run(
            [sys.executable, "-c", wrapper, sys.executable, "-c", CODE, *args, "-o", str(out)],
            capture_output=True,
            text=True,
        )
        dt = time.perf_counter() - t0
        if p.returncode != 0:
            raise SystemExit(f"symbogie {' '.join(args)} failed: {p.stderr.strip()}")
        size = out.stat().st_size
    return float(p.stdout.split()[-1]) / 1024.0, dt, size


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3e5 instead of 3e6 frequencies")
    opts = ap.parse_args()
    n = 300_000 if opts.quick else 3_000_000
    base_mb, base_t, _ = peak(["frf", "mazilu-gheti", "--n", "1000", "--csv"])
    print(f"baseline  frf --n 1000 --csv:     peak RSS {base_mb:7.1f} MB  {base_t:6.1f} s")
    rows = [("frf", "--csv"), ("frf", "--json")]
    worst = 0.0
    for cmd, fmt in rows:
        mb, t, size = peak([cmd, "mazilu-gheti", "--n", str(n), fmt])
        worst = max(worst, mb)
        print(
            f"{cmd} --n {n} {fmt:6s}: peak RSS {mb:7.1f} MB  {t:6.1f} s  output {size / 1e6:7.1f} MB  "
            f"ratio to baseline {mb / base_mb:5.2f}"
        )
    ok = worst < BUDGET_MB
    print(f"budget {BUDGET_MB:.0f} MB: {'ok' if ok else 'EXCEEDED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    os.environ.setdefault("PYTHONWARNINGS", "ignore")
    sys.exit(main())
