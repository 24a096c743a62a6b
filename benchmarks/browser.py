"""Notebook 03 in a real browser (issue 10): page-ready time and release-to-last-visual-change latency.

Usage::

    .venv/bin/python benchmarks/browser.py                   # notebook 03, 12 moves of the damping slider
    .venv/bin/python benchmarks/browser.py --moves 20 --json browser.json
    .venv/bin/python benchmarks/browser.py --config shipped,progressive --rounds 5 --pages 2
    .venv/bin/python benchmarks/browser.py --start cold      # the first request right after Voila starts
    .venv/bin/python benchmarks/browser.py --notebook OTHER.ipynb --figure ".widget-output"

Voila serves the notebook from its directory, so it reads ``notebooks/voila.json`` (kernel
messages polled in 1 s slices, tools/nbclient_slices.py); ``--config`` names the
configurations to run, interleaved run for run (see ``CONFIGS``: ``shipped`` is voila.json
as it is, ``progressive`` the configuration before pre-heated kernels, ``plain`` Voila's
defaults). Playwright drives Debian's Chromium (``/usr/bin/chromium``), a new browser
context (empty cache) per page. Two figures are measured:

* **page ready**: from the page request to the moment the first slider handle and the
  figure are visible and the figure is drawn (``--ready-js``; for bqplot by default: a curve
  of more than 1000 path characters, i.e. the FRF of 2000 frequencies, not an empty frame).
  This is what a student waits. Also from the moment Voila logged "Kernel started" for the
  kernel the page uses (the log is polled every 10 ms). With pre-heated kernels
  (``shipped``) that kernel was started, and the notebook run in it, *before* the request:
  at Voila's start for the first page, as the pool's refill after the previous page for
  later ones; its start is then not on the student's path, and the script prints how long
  before the request it was. ``--start warm`` (default) requests the first page once Voila
  and its kernels have been idle for 2 s (the pre-heated notebook has run: a server started
  before the lecture); ``--start cold`` requests it as soon as the port answers and the
  pool's kernel has been launched (it is still starting and running the notebook: the
  browser that ``voila`` opens by itself at its start). ``--pages N`` opens N pages one
  after the other in the same server, each once the server is idle again (the pool has
  been refilled); the moves are made on the first.
* **latency**: the damping slider is dragged like a hand does (mouse down, moves every
  16 ms over 0.25 s, up). A ``MutationObserver`` in the page records every change inside
  the figure elements (``--figure``, a CSS selector: bqplot's ``.bqplot`` by default) and a
  ``requestAnimationFrame`` after each change gives the time the frame with it was
  painted. The latency of a move is from ``mouseup`` (``performance.now()`` in the page)
  to the last such frame, once the figure has been quiet for ``--quiet`` ms. Moves go
  left and right in turn so the slider stays inside its range. They start once
  ``--wait-text`` (notebook 03's last output) is on the page.

The load average of the machine is printed with the figures: on a shared 2-core machine the
other processes' load slows the kernel, Voila and Chromium alike. Prints the median and the
95th percentile (linear interpolation between order statistics) and, with ``--json``, writes
every number. Nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK = ROOT / "notebooks" / "03_resonances_merge.ipynb"
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
VOILA_LAUNCHER = f"""
import sys
sys.path.insert(0, {str(ROOT / "tools")!r})
import nbclient_slices
nbclient_slices.install()
from voila.app import main
sys.argv = ["voila"] + sys.argv[1:]
sys.exit(main())
"""

#: Voila configurations to compare: command-line settings on top of ``notebooks/voila.json``.
CONFIGS = {
    # notebooks/voila.json as it is: pre-heated kernels (the notebook runs before the request)
    "shipped": [],
    # the configuration before: a kernel per request, cells run once the page asks for them
    "progressive": ["--VoilaConfiguration.preheat_kernel=False", "--VoilaConfiguration.progressive_rendering=True"],
    # Voila's defaults (what `voila notebooks/03...` from another directory gives: no voila.json)
    "plain": ["--VoilaConfiguration.preheat_kernel=False", "--VoilaConfiguration.progressive_rendering=False"],
}

#: Text of notebook 03's last output: the moves start once the whole notebook has run.
WAIT_TEXT = "update (2000 frequencies + poles)"

#: The page is ready once this is true: a bqplot curve is drawn with its data (an FRF of
#: 2000 frequencies is a path of tens of thousands of characters; an empty line has none).
READY_JS = """() => Array.from(document.querySelectorAll('.bqplot path.line'))
  .some((p) => (p.getAttribute('d') || '').length > 1000)"""

#: Installed in the page before any script runs: records mouseup times and figure changes.
OBSERVER_JS = """
() => {
  window.__bench = {release: [], frames: [], selector: null};
  document.addEventListener('mouseup', () => window.__bench.release.push(performance.now()), true);
  const inside = (node) => {
    const el = node.nodeType === 1 ? node : node.parentElement;
    return el !== null && window.__bench.selector !== null && el.closest(window.__bench.selector) !== null;
  };
  new MutationObserver((records) => {
    if (records.some((r) => inside(r.target))) {
      requestAnimationFrame((t) => window.__bench.frames.push(t));
    }
  }).observe(document, {subtree: true, childList: true, attributes: true, characterData: true});
}
"""

#: Logged once the pool's kernel has started: from then on a request gets it (before, a fresh kernel).
POOL_FILLED = "Kernel pool of"
STARTED = re.compile(r"Kernel started: ([0-9a-f-]{36})")
PREHEATED = re.compile(r"Using pre-heated kernel: ([0-9a-f-]{36})")


def preheats(notebook: Path, config: str) -> bool:
    """Whether Voila serving ``notebook`` with ``config`` keeps a pool of pre-heated kernels."""
    args = CONFIGS[config]
    if "--VoilaConfiguration.preheat_kernel=False" in args:
        return False
    if "--VoilaConfiguration.preheat_kernel=True" in args:
        return True
    path = Path(notebook).parent / "voila.json"
    conf = json.loads(path.read_text()) if path.exists() else {}
    return bool(conf.get("VoilaConfiguration", {}).get("preheat_kernel", False))


def chromium() -> str | None:
    """Debian's Chromium: /usr/bin/chromium, else ``chromium`` on PATH."""
    return "/usr/bin/chromium" if os.path.exists("/usr/bin/chromium") else shutil.which("chromium")


def free_port() -> int:
    """A free TCP port on 127.0.0.1."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_voila(notebook: Path, port: int, log, env=None, extra_args=()) -> subprocess.Popen:
    """Voila serving ``notebook`` on 127.0.0.1:``port`` from its directory; returns once the port answers."""
    env = {**os.environ, **(env or {})}
    env.pop("MPLBACKEND", None)
    proc = subprocess.Popen(
        [
            sys.executable,
            "-c",
            VOILA_LAUNCHER,
            str(notebook),
            "--no-browser",
            f"--port={port}",
            "--Voila.ip=127.0.0.1",
            *extra_args,
        ],
        stdout=log,
        stderr=subprocess.STDOUT,
        cwd=str(notebook.parent),
        env=env,
    )
    deadline = time.monotonic() + 90.0
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"voila exited early with status {proc.returncode}")
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1.0):
                return proc
        except OSError:
            time.sleep(0.2)
    stop(proc)
    raise TimeoutError(f"voila did not listen on 127.0.0.1:{port} within 90 s")


def stop(proc: subprocess.Popen) -> None:
    """Stop Voila by its own process id (it shuts down the kernels it started)."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=5)


def _cpu_seconds(pid: int) -> float:
    """User + system CPU time [s] of process ``pid`` and all its descendants (Voila and its kernels)."""
    import psutil  # ipykernel's dependency

    try:
        root = psutil.Process(pid)
        procs = [root, *root.children(recursive=True)]
    except psutil.Error:
        return 0.0
    total = 0.0
    for proc in procs:
        try:
            t = proc.cpu_times()
            total += t.user + t.system
        except psutil.Error:
            pass
    return total


def wait_idle(pid: int, quiet_s: float = 2.0, timeout_s: float = 180.0) -> float:
    """Wait until Voila and its kernels used under 2 % of a CPU for ``quiet_s``; the wait [s].

    ``quiet_s`` is longer than Voila's pool refill delay (1 s), so a refill that has not
    started yet is not taken for an idle server.
    """
    t0 = time.monotonic()
    last, since = _cpu_seconds(pid), time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        time.sleep(0.25)
        now, cpu = time.monotonic(), _cpu_seconds(pid)
        if cpu - last > 0.02 * 0.25:
            since = now
        last = cpu
        if now - since >= quiet_s:
            return now - t0
    raise TimeoutError(f"voila did not go idle within {timeout_s} s")


class LogWatcher:
    """Polls Voila's log every 10 ms and keeps the ``time.monotonic()`` at which each line appeared."""

    def __init__(self, path: Path):
        self.path, self.lines, self._pos, self._rest = path, [], 0, b""
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop.is_set():
            self.poll()
            time.sleep(0.01)

    def poll(self):
        try:
            with open(self.path, "rb") as f:
                f.seek(self._pos)
                data = f.read()
        except OSError:
            return
        self._pos += len(data)
        now = time.monotonic()
        *complete, self._rest = (self._rest + data).split(b"\n")
        self.lines.extend((now, line.decode(errors="replace")) for line in complete)

    def close(self):
        self._stop.set()
        self._thread.join(timeout=1.0)
        self.poll()

    def wait_for(self, text: str, timeout_s: float = 90.0) -> float:
        """Wait until a line containing ``text`` has appeared; the time it appeared."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            hit = next((t for t, line in list(self.lines) if text in line), None)
            if hit is not None:
                return hit
            time.sleep(0.01)
        raise TimeoutError(f"voila did not log {text!r} within {timeout_s} s")

    def kernel_of_page(self, t_request: float) -> dict:
        """The kernel a page requested at ``t_request`` got: its id, pre-heated or not, and when it started."""
        lines = list(self.lines)
        kernel_id, preheated = None, False
        for t, line in lines:
            if t < t_request:
                continue
            m = PREHEATED.search(line)
            if m:
                kernel_id, preheated = m.group(1), True
                break
        if kernel_id is None:  # a kernel started for this request
            for t, line in lines:
                m = STARTED.search(line)
                if t >= t_request and m:
                    kernel_id = m.group(1)
                    break
        started = next((t for t, line in lines if kernel_id and f"Kernel started: {kernel_id}" in line), None)
        return {"kernel_id": kernel_id, "preheated": preheated, "t_started": started}


def percentile(values, q: float) -> float:
    """The ``q``-th percentile [same unit] by linear interpolation between order statistics."""
    return float(np.percentile(np.asarray(values, dtype=float), q))


def drag(page, handle, dx: float, duration_ms: float = 250.0, dt_ms: float = 16.0) -> None:
    """Drag ``handle`` by ``dx`` pixels as a hand does: a move every ``dt_ms`` over ``duration_ms``.

    The handle is scrolled into view first (the mouse reaches only what the viewport shows).
    """
    handle.scroll_into_view_if_needed()
    box = handle.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    n = max(1, int(duration_ms / dt_ms))
    for k in range(1, n + 1):
        page.mouse.move(x + dx * k / n, y)
        page.wait_for_timeout(dt_ms)
    page.mouse.up()


def settle(page, since: int, quiet_ms: float, timeout_ms: float = 10_000.0, need_change: bool = True) -> list:
    """Wait until no figure frame came for ``quiet_ms``; the frame times [ms] after index ``since``.

    With ``need_change`` at least one frame must have come after ``since``.
    """
    t0 = time.monotonic()
    while (time.monotonic() - t0) * 1e3 < timeout_ms:
        page.wait_for_timeout(quiet_ms / 2)
        frames, now = page.evaluate("() => [window.__bench.frames, performance.now()]")
        new = frames[since:]
        if (new or not need_change) and now - (new[-1] if new else 0.0) >= quiet_ms:
            return new
    raise TimeoutError(f"the figure did not settle within {timeout_ms} ms")


def measure(
    notebook: Path = NOTEBOOK,
    moves: int = 12,
    figure: str = ".bqplot",
    slider: str = ".widget-slider .noUi-handle",
    dx: float = 60.0,
    quiet_ms: float = 600.0,
    page_timeout_ms: float = 120_000.0,
    wait_text: str | None = WAIT_TEXT,
    ready_js: str | None = READY_JS,
    config: str = "shipped",
    start: str = "warm",
    pages: int = 1,
) -> dict:
    """Page-ready times [s] and per-move latencies [ms] of ``notebook`` in Chromium (see module docstring).

    One Voila server with configuration ``config`` (a key of ``CONFIGS``); ``pages`` pages
    opened one after the other (the first ``start``: "warm" or "cold"), the moves on the first.
    """
    from playwright.sync_api import sync_playwright

    exe = chromium()
    if exe is None:
        raise RuntimeError("no Chromium at /usr/bin/chromium or on PATH (Debian: apt-get install chromium)")
    with tempfile.TemporaryDirectory() as tmp:
        log_path = Path(tmp) / "voila.log"
        log = open(log_path, "wb")
        port = free_port()
        t_launch = time.monotonic()
        proc = start_voila(Path(notebook), port, log, {"SYMBOGIE_CACHE_DIR": str(Path(tmp) / "cache")}, CONFIGS[config])
        watcher = LogWatcher(log_path)
        if preheats(notebook, config):
            # a request before the pool's kernel has started would get a fresh kernel (Voila checks
            # the pool's notebook data, filled once that kernel is launched, ~0.3 s after the start)
            watcher.wait_for(POOL_FILLED)
        url = f"http://127.0.0.1:{port}/"
        load_before = os.getloadavg()
        out = {"config": config, "start": start, "url": url, "figure_selector": figure, "pages": []}
        try:
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
                try:
                    for k in range(pages):
                        waited = wait_idle(proc.pid) if (k > 0 or start == "warm") else 0.0
                        page_out = _run(
                            browser,
                            url,
                            moves if k == 0 else 0,
                            figure,
                            slider,
                            dx,
                            quiet_ms,
                            page_timeout_ms,
                            wait_text,
                            ready_js,
                        )
                        t_request, t_ready = page_out.pop("_t_request"), page_out.pop("_t_ready")
                        kernel = watcher.kernel_of_page(t_request)
                        t_started = kernel.pop("t_started")
                        page_out.update(kernel)
                        page_out["idle_wait_s"] = waited
                        page_out["request_after_voila_launch_s"] = t_request - t_launch
                        page_out["kernel_started_after_request_s"] = (
                            None if t_started is None else t_started - t_request
                        )
                        page_out["ready_after_kernel_start_s"] = None if t_started is None else t_ready - t_started
                        out["pages"].append(page_out)
                finally:
                    browser.close()
        except Exception:
            kept = Path(tempfile.mkdtemp(prefix="browser-bench-")) / "voila.log"
            log.flush()
            shutil.copy(log_path, kept)
            print(f"  ({config}: failed; Voila's log kept in {kept})", file=sys.stderr)
            raise
        finally:
            stop(proc)
            watcher.close()
            log.close()
        first = out["pages"][0]
        for key in ("page_ready_s", "ready_after_kernel_start_s", "notebook_done_s", "latency_ms", "frames_per_move"):
            out[key] = first[key]
        out["median_ms"] = statistics.median(first["latency_ms"]) if first["latency_ms"] else None
        out["p95_ms"] = percentile(first["latency_ms"], 95) if first["latency_ms"] else None
        out["page_errors"] = [e for pg in out["pages"] for e in pg["page_errors"]]
        out["error_output"] = any(pg["error_output"] for pg in out["pages"])
        out["load_average_1min"] = [load_before[0], os.getloadavg()[0]]
        return out


def _run(browser, url, moves, figure, slider, dx, quiet_ms, page_timeout_ms, wait_text, ready_js) -> dict:
    page = browser.new_page(viewport={"width": 1400, "height": 1200})  # a new context: empty cache
    errors: list = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.add_init_script(f"({OBSERVER_JS})()")
    try:
        t0 = time.monotonic()
        page.goto(url, timeout=page_timeout_ms, wait_until="commit")
        handle = page.locator(slider).first
        handle.wait_for(state="visible", timeout=page_timeout_ms)
        page.locator(figure).first.wait_for(state="visible", timeout=page_timeout_ms)
        if ready_js:
            page.wait_for_function(ready_js, timeout=page_timeout_ms, polling="raf")
        t_ready = time.monotonic()
        done_s = None
        if wait_text:  # the later cells may still be running (or their output still arriving)
            page.get_by_text(wait_text).first.wait_for(state="attached", timeout=page_timeout_ms)
            done_s = time.monotonic() - t0
        page.evaluate(f"() => {{ window.__bench.selector = {json.dumps(figure)}; }}")
        settle(page, 0, quiet_ms, need_change=False)  # the first drawing has finished
        latencies, changed = [], []
        for k in range(moves):
            n_frames = page.evaluate("() => window.__bench.frames.length")
            n_release = page.evaluate("() => window.__bench.release.length")
            drag(page, handle, -dx if k % 2 == 0 else dx)
            frames = settle(page, n_frames, quiet_ms)
            release = page.evaluate(f"() => window.__bench.release[{n_release}]")
            latencies.append(max(0.0, frames[-1] - release))
            changed.append(len(frames))
        text = page.inner_text("body")
    finally:
        page.context.close()
    return {
        "page_ready_s": t_ready - t0,
        "notebook_done_s": done_s,
        "_t_request": t0,
        "_t_ready": t_ready,
        "latency_ms": latencies,
        "frames_per_move": changed,
        "page_errors": errors,
        "error_output": "Traceback" in text or "cannot update" in text,
    }


def _f(value, fmt: str = "{:.2f}") -> str:
    return "-" if value is None else fmt.format(value)


def report(r: dict) -> None:
    """Print one run's figures."""
    print(
        f"config {r['config']} (start {r['start']}), load average (1 min) "
        f"{r['load_average_1min'][0]:.1f} before, {r['load_average_1min'][1]:.1f} after"
    )
    for k, pg in enumerate(r["pages"]):
        kind = "pre-heated kernel" if pg["preheated"] else "kernel started for the request"
        print(
            f"  page {k + 1}: ready {pg['page_ready_s']:.2f} s from the request; {kind}, started "
            f"{_f(pg['kernel_started_after_request_s'], '{:+.2f}')} s from the request, ready "
            f"{_f(pg['ready_after_kernel_start_s'])} s after it; whole notebook on the page "
            f"{_f(pg['notebook_done_s'])} s"
        )
    if r["latency_ms"]:
        print(
            f"  release -> last visual change over {len(r['latency_ms'])} moves: median {r['median_ms']:.0f} ms, "
            f"95th percentile {r['p95_ms']:.0f} ms"
        )
        print(f"    all [ms]        {' '.join(f'{v:.0f}' for v in r['latency_ms'])}")
        print(f"    frames per move {' '.join(str(v) for v in r['frames_per_move'])}")
    print(f"  page errors {r['page_errors'] or 'none'}; error output: {r['error_output']}")


def summary(runs: list) -> None:
    """Medians over the runs of each configuration."""
    med = statistics.median
    print(f"\nmedians over runs, {os.cpu_count()} CPUs (other processes' load slows every figure down):")
    for config in dict.fromkeys(r["config"] for r in runs):
        failed = sum(1 for r in runs if r["config"] == config and "failed" in r)
        rs = [r for r in runs if r["config"] == config and "failed" not in r]
        if failed:
            print(f"  {config:12s} {failed} run(s) failed (the page or the notebook's last output never came)")
        if not rs:
            continue
        loads = [x for r in rs for x in r["load_average_1min"]]
        line = (
            f"  {config:12s} {len(rs)} runs, load {min(loads):.1f}-{max(loads):.1f}: first page ready "
            f"{med(r['page_ready_s'] for r in rs):.2f} s from the request"
        )
        after = [r["ready_after_kernel_start_s"] for r in rs if r["ready_after_kernel_start_s"] is not None]
        if after:
            line += f", {med(after):.2f} s after its kernel's start"
        later = [pg["page_ready_s"] for r in rs for pg in r["pages"][1:]]
        if later:
            line += f"; later pages {med(later):.2f} s"
        if rs[0]["latency_ms"]:
            line += (
                f"; latency median {med(r['median_ms'] for r in rs):.0f} ms, "
                f"95th percentile {med(r['p95_ms'] for r in rs):.0f} ms"
            )
        print(line)


def main(argv=None) -> int:
    """Command line: run :func:`measure` for each configuration and round and print the figures."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--notebook", type=Path, default=NOTEBOOK)
    ap.add_argument("--moves", type=int, default=12)
    ap.add_argument("--figure", default=".bqplot", help="CSS selector of the figure elements watched")
    ap.add_argument("--quiet", type=float, default=600.0, help="ms without a figure change that ends a move")
    ap.add_argument("--json", type=Path, help="write every number here")
    ap.add_argument("--wait-text", default=WAIT_TEXT, help="moves start once this text is on the page ('' for none)")
    ap.add_argument(
        "--ready-js",
        default=None,
        help="JavaScript predicate of a drawn figure (default: a bqplot curve with data for --figure .bqplot, "
        "else none)",
    )
    ap.add_argument(
        "--config", default="shipped", help=f"comma-separated configurations, run interleaved ({', '.join(CONFIGS)})"
    )
    ap.add_argument("--rounds", type=int, default=1, help="runs of each configuration, interleaved")
    ap.add_argument(
        "--start",
        choices=("warm", "cold"),
        default="warm",
        help="first request once Voila is idle (warm) or as soon as its port answers (cold)",
    )
    ap.add_argument("--pages", type=int, default=1, help="pages opened one after the other in each server")
    args = ap.parse_args(argv)
    configs = [c.strip() for c in args.config.split(",") if c.strip()]
    unknown = [c for c in configs if c not in CONFIGS]
    if unknown:
        ap.error(f"unknown configuration(s) {unknown}; known: {list(CONFIGS)}")
    ready_js = args.ready_js if args.ready_js is not None else (READY_JS if args.figure == ".bqplot" else None)
    print(f"notebook {args.notebook.name}, {args.moves} moves, configurations {configs}, {args.rounds} round(s)")
    runs = []
    for k in range(args.rounds):
        order = configs if k % 2 == 0 else configs[::-1]  # ABBA: neither goes first every time
        for config in order:
            try:
                r = measure(
                    args.notebook,
                    args.moves,
                    args.figure,
                    quiet_ms=args.quiet,
                    wait_text=args.wait_text or None,
                    ready_js=ready_js or None,
                    config=config,
                    start=args.start,
                    pages=args.pages,
                )
            except Exception as exc:  # a page that never got ready: counted, the other runs go on
                print(f"config {config}: FAILED: {type(exc).__name__}: {str(exc).splitlines()[0]}")
                runs.append({"config": config, "failed": f"{type(exc).__name__}: {exc}"})
            else:
                report(r)
                runs.append(r)
            if args.json:
                args.json.write_text(json.dumps(runs, indent=1) + "\n")
    summary(runs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
