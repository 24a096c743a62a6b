"""Live notebooks in a real browser (issues 10 and 21): page-ready times and the latency of one update.

Usage::

    .venv/bin/python benchmarks/browser.py                    # notebook 03 in Voila, drag and flick, 12 moves
    .venv/bin/python benchmarks/browser.py --frontend voila,lab --rounds 3 --json browser.json
    .venv/bin/python benchmarks/browser.py --notebook notebooks/05_speed.ipynb --frontend lab
    .venv/bin/python benchmarks/browser.py --notebook notebooks/08_sleepers.ipynb --frontend voila,lab
    .venv/bin/python benchmarks/browser.py --tree /tmp/base --tree . --rounds 4   # A/B: two source trees
    .venv/bin/python benchmarks/browser.py --config shipped,progressive --rounds 5 --pages 2
    .venv/bin/python benchmarks/browser.py --start cold       # the first request right after Voila starts
    .venv/bin/python benchmarks/browser.py --moves 0 --pages 3   # page-ready times only

Front ends (``--frontend``, comma-separated, run interleaved):

* ``voila``: Voila serves the notebook from its directory, so it reads ``notebooks/voila.json``
  (kernel messages polled in 1 s slices, tools/nbclient_slices.py); ``--config`` names the
  configurations (see ``CONFIGS``: ``shipped`` is voila.json as it is, ``progressive`` the
  configuration before pre-heated kernels, ``plain`` Voila's defaults, ``refill4`` the shipped
  pool refilled 4 s instead of 1 s after a request).
* ``lab``: ``jupyter lab`` on a temporary copy of the notebook (JupyterLab saves the notebook
  it runs, the tree's copy stays stripped), opened as a student does: the notebook's URL,
  then "Run All Cells" from the command palette once its kernel is idle.

``--tree`` (repeatable) names source trees to compare, e.g. an export of another commit: the
notebook is taken from ``TREE/notebooks`` and the kernel imports symbogie from ``TREE``
(``PYTHONPATH``). Every (tree, front end, configuration) is one *variant*; ``--rounds`` runs
each variant that many times, in ABBA order, so the other processes' load hits all alike.
Playwright drives Debian's Chromium (``/usr/bin/chromium``), a new browser context (empty
cache) per page. What is measured:

* **page ready** (Voila): from the page request to the moment the first slider handle and the
  figure are visible and the figure is drawn (``READY_JS``: a bqplot curve of more than 1000
  path characters, i.e. a computed curve, not an empty frame; or the PNG of an ``Output``).
  Also from the moment Voila logged "Kernel started" for the kernel the page uses. With
  pre-heated kernels (``shipped``) that kernel was started, and the notebook run in it,
  *before* the request. ``--start warm`` (default) requests the first page once Voila and its
  kernels have been idle for 2 s (a server started before the lecture); ``--start cold``
  requests it as soon as the port answers and the pool's kernel has been launched (the
  browser that ``voila`` opens by itself at its start). ``--pages N`` opens N pages one after
  the other, each once the server is idle again; the moves are made on the first.
* **Run All** (JupyterLab): from the notebook's URL to its cells, and from "Run All Cells" to
  the figure drawn and to the notebook's last output.
* **latency of one update**, for each gesture of ``--gesture``: a *drag* (mouse down on the
  slider's handle, a move every 16 ms over 0.25 s, up: the updates overlap the hand's motion)
  and a *flick* (mouse down on the handle, one move, up: the whole update shows, as after a
  click on the track or a keyboard arrow). Moves alternate left and right, and the gestures
  alternate in pairs (drag left, drag right, flick left, flick right, ...). A
  ``MutationObserver`` in the page records every change inside the figure elements and a
  ``requestAnimationFrame`` after each change gives the time of the frame that shows it. The
  latency of a move is from ``mouseup`` to the last such frame, once the figure has been quiet
  for ``--quiet`` ms (0 when the figure had caught up before the release).
* **where a move's time goes**: the page's kernel websocket is recorded too (every message
  with its time of arrival or sending in the page, and the time the kernel created it, from
  its header, on the same machine's clock). For each move the script splits the latency into
  *lead* (release to the last slider value sent: negative, the value left before the
  release), *up* (sent to the kernel's "busy" for it: Jupyter server and the kernel's queue),
  *kernel* (busy to the last message the kernel created for the figure: the update itself),
  *down* (created to arrived in the page: the kernel's sending, the server, the browser's
  queue) and *render* (arrived to the last frame: the widgets and the browser's drawing).
  It counts the slider values sent and the messages received per move.

The load average of the machine is printed with the figures: on a shared 2-core machine the
other processes' load slows the kernel, the server and Chromium alike. Prints the median and
the 95th percentile (linear interpolation between order statistics) and, with ``--json``,
writes every number. Nothing here asserts a time.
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
    _wait_port(proc, port, "voila")
    return proc


def _wait_port(proc: subprocess.Popen, port: int, what: str, timeout_s: float = 90.0) -> None:
    """Until 127.0.0.1:``port`` answers; stops ``proc`` and raises if it exits or does not listen in time."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"{what} exited early with status {proc.returncode}")
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1.0):
                return
        except OSError:
            time.sleep(0.2)
    stop(proc)
    raise TimeoutError(f"{what} did not listen on 127.0.0.1:{port} within {timeout_s:.0f} s")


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


#: Voila configurations to compare: command-line settings on top of ``notebooks/voila.json``.
CONFIGS = {
    # notebooks/voila.json as it is: pre-heated kernels (the notebook runs before the request)
    "shipped": [],
    # the configuration before: a kernel per request, cells run once the page asks for them
    "progressive": ["--VoilaConfiguration.preheat_kernel=False", "--VoilaConfiguration.progressive_rendering=True"],
    # Voila's defaults (what `voila notebooks/03...` from another directory gives: no voila.json)
    "plain": ["--VoilaConfiguration.preheat_kernel=False", "--VoilaConfiguration.progressive_rendering=False"],
    # the shipped pool refilled 4 s after a request instead of Voila's 1 s (the refill's kernel
    # then runs the notebook after the first page has loaded, not while it loads)
    "refill4": ["--VoilaKernelManager.fill_delay=4"],
}

#: Text of notebook 03's last output: the moves start once the whole notebook has run.
WAIT_TEXT = "update (2000 frequencies + poles)"

#: The page is ready once this is true: a bqplot curve is drawn with its data (an FRF of
#: 2000 frequencies is a path of tens of thousands of characters; an empty line has none).
READY_JS = """() => Array.from(document.querySelectorAll('.bqplot path.line'))
  .some((p) => (p.getAttribute('d') || '').length > 1000)"""

#: The same, or a PNG in an ``Output`` widget (a matplotlib figure shown by ``interact``).
READY_ANY_JS = """() => Array.from(document.querySelectorAll('.bqplot path.line'))
  .some((p) => (p.getAttribute('d') || '').length > 1000)
  || Array.from(document.querySelectorAll('.widget-output img'))
  .some((i) => (i.getAttribute('src') || '').startsWith('data:image/png'))"""

#: What is measured in each notebook: the figure's elements, the slider moved (the first
#: slider, or the one whose description contains ``slider_text``), the text of the last output.
NOTEBOOK_SETUPS = {
    "03_resonances_merge": {"figure": ".bqplot", "slider_text": None, "wait_text": WAIT_TEXT, "ready_js": READY_JS},
    "05_speed": {
        "figure": ".bqplot, .widget-output",
        "slider_text": "V [m/s]",
        "wait_text": "estimated error",
        "ready_js": READY_ANY_JS,
    },
    # the speed slider (``--slider-text "spacing d"`` moves the spacing); moves start once the
    # sleeper-passing sweep of the first track is done (the status line says so)
    "08_sleepers": {
        "figure": ".bqplot",
        "slider_text": "speed V [m/s]",
        "wait_text": "sweep done",
        "ready_js": READY_JS,
    },
}

#: Installed in the page before any script runs: records mouseup times, figure changes and the
#: kernel's websocket messages (all on the page's clock, ``performance.now()`` [ms]; a kernel
#: message's header date is converted to it through ``performance.timeOrigin``).
OBSERVER_JS = """
() => {
  const B = (window.__bench = {release: [], frames: [], ws: [], selector: null});
  document.addEventListener('mouseup', () => B.release.push(performance.now()), true);
  const inside = (node) => {
    const el = node.nodeType === 1 ? node : node.parentElement;
    return el !== null && B.selector !== null && el.closest(B.selector) !== null;
  };
  new MutationObserver((records) => {
    if (records.some((r) => inside(r.target))) {
      requestAnimationFrame((t) => B.frames.push(t));
    }
  }).observe(document, {subtree: true, childList: true, attributes: true, characterData: true});
  const text = new TextDecoder();
  const parse = (data, protocol) => {
    if (typeof data === 'string') return JSON.parse(data);
    const buf = data instanceof ArrayBuffer ? data : data.buffer;
    const dv = new DataView(buf);
    if (protocol === 'v1.kernel.websocket.jupyter.org') {  // offsets, channel, header, parent, metadata, content
      const n = Number(dv.getBigUint64(0, true)), off = [];
      for (let i = 0; i < n; i++) off.push(Number(dv.getBigUint64(8 * (i + 1), true)));
      const part = (i) => JSON.parse(text.decode(new Uint8Array(buf, off[i], off[i + 1] - off[i])));
      return {header: part(1), parent_header: part(2), content: part(4)};
    }
    const o0 = dv.getUint32(4, true), o1 = dv.getUint32(0, true) > 1 ? dv.getUint32(8, true) : buf.byteLength;
    return JSON.parse(text.decode(new Uint8Array(buf, o0, o1 - o0)));
  };
  const record = (dir, data, protocol) => {
    const t = performance.now();
    try {
      const m = parse(data, protocol), c = m.content || {}, h = m.header || {};
      B.ws.push({t, dir, type: h.msg_type, id: h.msg_id, pid: (m.parent_header || {}).msg_id,
        date: Date.parse(h.date) - performance.timeOrigin, method: (c.data || {}).method,
        status: c.execution_state});
    } catch (e) { B.ws.push({t, dir, error: String(e)}); }
  };
  const Native = window.WebSocket;
  window.WebSocket = class extends Native {
    constructor(url, protocols) {
      super(url, protocols);
      this.__kernel = String(url).includes('/channels');
      if (this.__kernel) this.addEventListener('message', (ev) => record('in', ev.data, this.protocol));
    }
    send(data) { if (this.__kernel) record('out', data, this.protocol); return super.send(data); }
  };
}
"""

#: Logged once the pool's kernel has started: from then on a request gets it (before, a fresh kernel).
POOL_FILLED = "Kernel pool of"
STARTED = re.compile(r"Kernel started: ([0-9a-f-]{36})")
PREHEATED = re.compile(r"Using pre-heated kernel: ([0-9a-f-]{36})")
#: JupyterLab's user settings for the benchmark and the tests: no news, no update check (no network).
LAB_SETTINGS = {
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {"fetchNews": "false", "checkForUpdates": False}
}


def flick(page, handle, dx: float) -> None:
    """A flick of ``handle`` by ``dx`` pixels: mouse down on it, one move, up (the value changes once)."""
    handle.scroll_into_view_if_needed()
    box = handle.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + dx, y)
    page.mouse.up()


#: The gestures measured: name -> ``gesture(page, handle, dx)``.
GESTURES = {"drag": drag, "flick": flick}


def lab_env(tmp: Path) -> dict:
    """Environment of a JupyterLab of its own: configuration, runtime, workspaces and settings in ``tmp``."""
    settings = tmp / "lab-settings"
    for name, values in LAB_SETTINGS.items():
        path = settings / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(values))
    return {
        "JUPYTER_CONFIG_DIR": str(tmp / "jupyter-config"),
        "JUPYTER_RUNTIME_DIR": str(tmp / "jupyter-runtime"),
        "JUPYTERLAB_SETTINGS_DIR": str(settings),
        "JUPYTERLAB_WORKSPACES_DIR": str(tmp / "lab-workspaces"),
    }


def start_lab(notebook: Path, tmp: Path, port: int, log, env=None) -> tuple:
    """JupyterLab on 127.0.0.1:``port`` serving a copy of ``notebook`` in ``tmp``; returns (process, URL).

    Returns once the port answers. The copy keeps the tree's notebook stripped (JupyterLab saves
    what it runs). No token, no password: the server listens on the loopback only.
    """
    root = tmp / "lab-root"
    root.mkdir(parents=True, exist_ok=True)
    shutil.copy(notebook, root / notebook.name)
    env = {**os.environ, **lab_env(tmp), **(env or {})}
    env.pop("MPLBACKEND", None)
    args = [
        sys.executable, "-m", "jupyterlab", "--no-browser", f"--port={port}", "--ServerApp.ip=127.0.0.1",
        "--IdentityProvider.token=", "--ServerApp.password=", "--allow-root", f"--ServerApp.root_dir={root}",
        "--LabApp.news_url=None", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
    ]  # fmt: skip
    proc = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, cwd=str(root), env=env)
    _wait_port(proc, port, "jupyter lab")
    return proc, f"http://127.0.0.1:{port}/lab/tree/{notebook.name}"


#: JupyterLab's notebook has a kernel and it is idle (the toolbar's kernel status).
LAB_IDLE_JS = """() => { const s = document.querySelector('.jp-NotebookPanel:not(.lm-mod-hidden) '
  + '.jp-Notebook-ExecutionIndicator');
  return s !== null && s.getAttribute('data-status') === 'idle'; }"""


#: True once a code cell of the open notebook has been queued or run (its prompt is no longer "[ ]:").
LAB_STARTED_JS = """() => [...document.querySelectorAll('.jp-NotebookPanel:not(.lm-mod-hidden) .jp-CodeCell '
  + '.jp-InputArea-prompt')].some(p => p.textContent.replace(/\\s/g, '') !== '[]:')"""


def run_all(page, timeout_ms: float) -> None:
    """Run every cell of the open JupyterLab notebook: menu Run, "Run All Cells".

    Again until a cell is queued: on a loaded machine the command can still be disabled when the
    menu opens (the session not connected yet), and the click then does nothing.
    """
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    deadline = time.monotonic() + timeout_ms / 1e3
    while True:
        page.locator(".jp-Notebook .jp-Cell").first.click()
        page.locator(".lm-MenuBar-item").filter(has_text="Run").first.click(timeout=timeout_ms)
        page.locator(".lm-Menu-item[data-command='runmenu:run-all']").click(timeout=timeout_ms)
        try:
            page.wait_for_function(LAB_STARTED_JS, timeout=5000.0, polling=100)
            return
        except PlaywrightTimeout:
            if time.monotonic() > deadline:
                raise
            page.keyboard.press("Escape")  # the menu, if it stayed open


def notebook_setup(notebook: Path, **overrides) -> dict:
    """What is measured in ``notebook`` (:data:`NOTEBOOK_SETUPS`, default notebook 03's), with ``overrides``."""
    setup = dict(NOTEBOOK_SETUPS.get(Path(notebook).stem, NOTEBOOK_SETUPS["03_resonances_merge"]))
    setup.update({k: v for k, v in overrides.items() if v is not None})
    return setup


def slider_handle(page, slider_text: str | None):
    """The handle of the first slider, or of the first whose description contains ``slider_text``."""
    sliders = page.locator(".widget-slider")
    if slider_text:
        sliders = sliders.filter(has_text=slider_text)
    return sliders.locator(".noUi-handle").first


def breakdown(ws: list, release: float, last_frame: float | None) -> dict:
    """Where a move's latency went, from the websocket records ``ws`` of the move (module docstring) [ms].

    ``release`` and ``last_frame`` on the page's clock; None entries where a part was not seen.
    """
    out = {k: None for k in ("lead", "up", "kernel", "down", "render")}
    sent = [m for m in ws if m.get("dir") == "out" and m.get("type") == "comm_msg"]
    got = [m for m in ws if m.get("dir") == "in" and m.get("type") == "comm_msg" and m.get("method") == "update"]
    out["values_sent"], out["messages_in"] = len(sent), len(got)
    if last_frame is None or not sent:
        return out
    before = [m for m in sent if m["t"] <= last_frame]
    if not before:
        return out
    last_sent = before[-1]
    busy = next((m for m in ws if m.get("status") == "busy" and m.get("pid") == last_sent["id"]), None)
    created = [m for m in got if m["t"] <= last_frame and m["date"] >= last_sent["t"] - 5.0]
    out["lead"] = last_sent["t"] - release
    if busy is not None:
        out["up"] = busy["date"] - last_sent["t"]
    if created:
        last = created[-1]
        out["kernel"] = last["date"] - (busy["date"] if busy is not None else last_sent["t"])
        out["down"] = last["t"] - last["date"]
        out["render"] = last_frame - last["t"]
    return out


def moves(page, handle, n: int, gestures: list, dx: float, quiet_ms: float) -> list:
    """``n`` moves of ``handle``, alternating left and right and the gestures in pairs; one dict each."""
    out = []
    for k in range(n):
        gesture = gestures[(k // 2) % len(gestures)]
        n_frames, n_release, n_ws = page.evaluate(
            "() => [window.__bench.frames.length, window.__bench.release.length, window.__bench.ws.length]"
        )
        GESTURES[gesture](page, handle, -dx if k % 2 == 0 else dx)
        frames = settle(page, n_frames, quiet_ms)
        release, ws = page.evaluate(f"() => [window.__bench.release[{n_release}], window.__bench.ws.slice({n_ws})]")
        out.append(
            {
                "gesture": gesture,
                "latency_ms": max(0.0, frames[-1] - release),
                "frames": len(frames),
                "parts_ms": breakdown(ws, release, frames[-1]),
            }
        )
    return out


def _errors_on(page) -> bool:
    """Whether the page shows a traceback, an app error or stderr output."""
    text = page.inner_text("body")
    stderr = page.locator("[data-mime-type='application/vnd.jupyter.stderr']").count()
    return "Traceback" in text or "cannot update" in text or stderr > 0


def wait_ready(page, setup: dict, timeout_ms: float):
    """Wait for the slider handle and the drawn figure; returns the handle."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    handle = slider_handle(page, setup["slider_text"])
    deadline = time.monotonic() + timeout_ms / 1e3
    while True:  # JupyterLab's Run All scrolls to the last cell and stops drawing the cells out of view
        try:
            handle.wait_for(state="visible", timeout=min(2000.0, timeout_ms))
            break
        except PlaywrightTimeout:
            if time.monotonic() > deadline:
                raise
            cells = page.locator(".jp-Notebook .jp-Cell")  # none in Voila
            if handle.count():  # drawn but out of view
                handle.scroll_into_view_if_needed(timeout=timeout_ms)
            elif cells.count():  # not drawn: back to the top, towards the app
                cells.first.scroll_into_view_if_needed(timeout=timeout_ms)
    page.locator(setup["figure"]).first.wait_for(state="visible", timeout=timeout_ms)
    if setup["ready_js"]:
        page.wait_for_function(setup["ready_js"], timeout=timeout_ms, polling="raf")
    return handle


def _page(browser, url: str, frontend: str, setup: dict, opts: dict) -> dict:
    """One page of ``url``: ready times, then ``opts['moves']`` moves (see :func:`moves`)."""
    page = browser.new_page(viewport={"width": 1400, "height": 1200})  # a new context: empty cache
    errors: list = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.add_init_script(f"({OBSERVER_JS})()")
    timeout = opts["page_timeout_ms"]
    out = {"page_errors": errors}
    try:
        t0 = time.monotonic()
        page.goto(url, timeout=timeout, wait_until="commit")
        if frontend == "lab":
            page.locator(".jp-Notebook .jp-Cell").first.wait_for(state="visible", timeout=timeout)
            out["cells_visible_s"] = time.monotonic() - t0
            page.wait_for_function(LAB_IDLE_JS, timeout=timeout, polling=100)
            out["kernel_idle_s"] = time.monotonic() - t0
            t0 = time.monotonic()
            run_all(page, timeout)
        handle = wait_ready(page, setup, timeout)
        t_ready = time.monotonic()
        out["page_ready_s" if frontend == "voila" else "run_all_ready_s"] = t_ready - t0
        out["notebook_done_s"] = None
        if setup["wait_text"]:  # the later cells may still be running (or their output still arriving)
            outputs = page.locator(".jp-OutputArea-output") if frontend == "lab" else page  # not the source
            outputs.get_by_text(setup["wait_text"]).first.wait_for(state="attached", timeout=timeout)
            out["notebook_done_s"] = time.monotonic() - t0
        if frontend == "lab":
            page.wait_for_function(LAB_IDLE_JS, timeout=timeout, polling=100)
        page.evaluate(f"() => {{ window.__bench.selector = {json.dumps(setup['figure'])}; }}")
        handle.scroll_into_view_if_needed()  # the app in view, as a student has it (JupyterLab draws what is shown)
        settle(page, 0, opts["quiet_ms"], need_change=False)  # the first drawing has finished
        out["moves"] = moves(page, handle, opts["moves"], opts["gestures"], opts["dx"], opts["quiet_ms"])
        out["error_output"] = _errors_on(page)
        out["_t_request"], out["_t_ready"] = t0, t_ready
    except Exception:
        shot = Path(tempfile.mkdtemp(prefix="browser-bench-")) / "failed.png"
        page.screenshot(path=str(shot))
        print(f"  (a screenshot of the failed page: {shot})", file=sys.stderr)
        raise
    finally:
        page.context.close()
    return out


def _variant_env(tree: Path, tmp: Path) -> dict:
    """The kernel imports symbogie from ``tree``; an empty private kernel cache."""
    path = os.pathsep.join(p for p in (str(tree), os.environ.get("PYTHONPATH", "")) if p)
    return {"PYTHONPATH": path, "SYMBOGIE_CACHE_DIR": str(tmp / "cache")}


def measure(variant: dict, setup: dict, opts: dict) -> dict:
    """One server of ``variant`` (tree, front end, configuration) and its pages (see module docstring)."""
    from playwright.sync_api import sync_playwright

    exe = chromium()
    if exe is None:
        raise RuntimeError("no Chromium at /usr/bin/chromium or on PATH (Debian: apt-get install chromium)")
    notebook = Path(variant["tree"]) / "notebooks" / opts["notebook"]
    out = {**{k: str(v) for k, v in variant.items()}, "label": variant_label(variant), "pages": []}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        log_path = tmp / "server.log"
        log = open(log_path, "wb")
        port, t_launch, watcher = free_port(), time.monotonic(), None
        env = _variant_env(Path(variant["tree"]), tmp)
        if variant["frontend"] == "lab":
            proc, url = start_lab(notebook, tmp, port, log, env)
        else:
            proc = start_voila(notebook, port, log, env, CONFIGS[variant["config"]])
            url, watcher = f"http://127.0.0.1:{port}/", LogWatcher(log_path)
            if preheats(notebook, variant["config"]):
                watcher.wait_for(POOL_FILLED)  # a request before would get a fresh kernel
        load_before = os.getloadavg()
        try:
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
                try:
                    n_pages = opts["pages"] if variant["frontend"] == "voila" else 1
                    for k in range(n_pages):
                        waited = wait_idle(proc.pid) if (k > 0 or opts["start"] == "warm") else 0.0
                        page_opts = {**opts, "moves": opts["moves"] if k == 0 else 0}
                        pg = _page(browser, url, variant["frontend"], setup, page_opts)
                        pg["idle_wait_s"] = waited
                        _kernel_times(pg, watcher, t_launch)
                        out["pages"].append(pg)
                finally:
                    browser.close()
        except Exception:
            kept = Path(tempfile.mkdtemp(prefix="browser-bench-")) / "server.log"
            log.flush()
            shutil.copy(log_path, kept)
            print(f"  ({out['label']}: failed; the server's log kept in {kept})", file=sys.stderr)
            raise
        finally:
            stop(proc)
            if watcher is not None:
                watcher.close()
            log.close()
    out["load_average_1min"] = [load_before[0], os.getloadavg()[0]]
    out["error_output"] = any(pg["error_output"] for pg in out["pages"])
    out["page_errors"] = [e for pg in out["pages"] for e in pg["page_errors"]]
    return out


def _kernel_times(pg: dict, watcher, t_launch: float) -> None:
    """Voila's log: which kernel the page got and when it started, relative to the page's request."""
    t_request, t_ready = pg.pop("_t_request"), pg.pop("_t_ready")
    pg["request_after_server_launch_s"] = t_request - t_launch
    if watcher is None:
        return
    kernel = watcher.kernel_of_page(t_request)
    t_started = kernel.pop("t_started")
    pg.update(kernel)
    pg["kernel_started_after_request_s"] = None if t_started is None else t_started - t_request
    pg["ready_after_kernel_start_s"] = None if t_started is None else t_ready - t_started


def variant_label(variant: dict) -> str:
    """``tree/frontend[/config]``: the tree's folder name, the configuration for Voila only."""
    name = Path(variant["tree"]).resolve().name
    return f"{name}/{variant['frontend']}" + (f"/{variant['config']}" if variant["frontend"] == "voila" else "")


def _f(value, fmt: str = "{:.2f}") -> str:
    return "-" if value is None else fmt.format(value)


def _stats(values) -> str:
    v = [x for x in values if x is not None]
    return f"median {statistics.median(v):.0f}, p95 {percentile(v, 95):.0f}" if v else "-"


PARTS = ("lead", "up", "kernel", "down", "render")


def _parts(ms: list) -> str:
    """Median of each part of the latency over the moves ``ms`` [ms]."""
    out = []
    for p in PARTS:
        v = [m["parts_ms"][p] for m in ms if m["parts_ms"][p] is not None]
        out.append(f"{p} {statistics.median(v):.0f}" if v else f"{p} -")
    return ", ".join(out)


def report(r: dict) -> None:
    """Print one run's figures."""
    lo, hi = r["load_average_1min"]
    print(f"{r['label']} (start {r.get('start', 'warm')}), load average (1 min) {lo:.1f} before, {hi:.1f} after")
    for k, pg in enumerate(r["pages"]):
        if "run_all_ready_s" in pg:
            print(
                f"  JupyterLab: cells after {pg['cells_visible_s']:.2f} s, kernel idle after "
                f"{pg['kernel_idle_s']:.2f} s; Run All -> figure {pg['run_all_ready_s']:.2f} s, "
                f"-> last output {_f(pg['notebook_done_s'])} s"
            )
        else:
            kind = "pre-heated kernel" if pg.get("preheated") else "kernel started for the request"
            print(
                f"  page {k + 1}: ready {pg['page_ready_s']:.2f} s from the request; {kind}, started "
                f"{_f(pg.get('kernel_started_after_request_s'), '{:+.2f}')} s from the request; whole notebook "
                f"on the page {_f(pg['notebook_done_s'])} s"
            )
    mv = r["pages"][0]["moves"] if r["pages"] else []
    for g in dict.fromkeys(m["gesture"] for m in mv):
        ms = [m for m in mv if m["gesture"] == g]
        print(f"  {g:5s} {len(ms)} moves: release -> last change {_stats(m['latency_ms'] for m in ms)} ms; "
              f"median parts [ms]: {_parts(ms)}")  # fmt: skip
        lat = " ".join(f"{m['latency_ms']:.0f}" for m in ms)
        sent = " ".join(str(m["parts_ms"]["values_sent"]) for m in ms)
        got = " ".join(str(m["parts_ms"]["messages_in"]) for m in ms)
        print(f"        all [ms] {lat}; values sent {sent}; messages in {got}")
    print(f"  page errors {r['page_errors'] or 'none'}; error output: {r['error_output']}")


def summary(runs: list) -> None:
    """Medians over the runs of each variant, and each gesture's latency over all its moves."""
    med = statistics.median
    print(f"\nmedians over runs, {os.cpu_count()} CPUs (other processes' load slows every figure down):")
    for label in dict.fromkeys(r["label"] for r in runs):
        failed = sum(1 for r in runs if r["label"] == label and "failed" in r)
        rs = [r for r in runs if r["label"] == label and "failed" not in r]
        if failed:
            print(f"  {label}: {failed} run(s) failed (the page or the notebook's last output never came)")
        if not rs:
            continue
        loads = [x for r in rs for x in r["load_average_1min"]]
        first = [r["pages"][0] for r in rs]
        line = f"  {label}: {len(rs)} runs, load {min(loads):.1f}-{max(loads):.1f}"
        if "page_ready_s" in first[0]:
            line += f"; first page ready {med(pg['page_ready_s'] for pg in first):.2f} s from the request"
            later = [pg["page_ready_s"] for r in rs for pg in r["pages"][1:]]
            if later:
                line += f", later pages {med(later):.2f} s"
        else:
            line += f"; Run All -> figure {med(pg['run_all_ready_s'] for pg in first):.2f} s"
        print(line)
        for g in dict.fromkeys(m["gesture"] for pg in first for m in pg["moves"]):
            per_run = [[m["latency_ms"] for m in pg["moves"] if m["gesture"] == g] for pg in first]
            ms = [m for pg in first for m in pg["moves"] if m["gesture"] == g]
            print(
                f"    {g:5s} median of runs' medians {med(med(v) for v in per_run):.0f} ms, of their 95th "
                f"percentiles {med(percentile(v, 95) for v in per_run):.0f} ms; all {len(ms)} moves: "
                f"{_stats(m['latency_ms'] for m in ms)} ms; parts: {_parts(ms)}"
            )


def _variants(args) -> list:
    trees = args.tree or [ROOT]
    frontends = [f.strip() for f in args.frontend.split(",") if f.strip()]
    configs = [c.strip() for c in args.config.split(",") if c.strip()]
    out = []
    for tree in trees:
        for frontend in frontends:
            for config in configs if frontend == "voila" else [None]:
                out.append({"tree": Path(tree).resolve(), "frontend": frontend, "config": config})
    return out


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--notebook", type=Path, default=NOTEBOOK, help="its name is looked up in each tree's notebooks/")
    ap.add_argument("--frontend", default="voila", help="comma-separated: voila, lab")
    ap.add_argument("--gesture", default="drag,flick", help=f"comma-separated: {', '.join(GESTURES)}")
    ap.add_argument("--moves", type=int, default=12)
    ap.add_argument("--dx", type=float, default=60.0, help="pixels of each move")
    ap.add_argument(
        "--tree", type=Path, action="append", help="a source tree to measure (repeatable; default this one)"
    )
    ap.add_argument("--figure", help="CSS selector of the figure elements watched (default: the notebook's)")
    ap.add_argument("--slider-text", help="move the slider whose description contains this (default: the notebook's)")
    ap.add_argument("--wait-text", help="moves start once this text is on the page ('' for none)")
    ap.add_argument("--ready-js", help="JavaScript predicate of a drawn figure (default: the notebook's)")
    ap.add_argument("--quiet", type=float, default=600.0, help="ms without a figure change that ends a move")
    ap.add_argument("--json", type=Path, help="write every number here")
    ap.add_argument("--config", default="shipped", help=f"Voila configurations, comma-separated ({', '.join(CONFIGS)})")
    ap.add_argument("--rounds", type=int, default=1, help="runs of each variant, interleaved (ABBA)")
    ap.add_argument(
        "--start",
        choices=("warm", "cold"),
        default="warm",
        help="first Voila request once the server is idle (warm) or as soon as it answers (cold)",
    )
    ap.add_argument("--pages", type=int, default=1, help="Voila pages opened one after the other in each server")
    return ap


def main(argv=None) -> int:
    """Command line: run :func:`measure` for each variant and round and print the figures."""
    ap = _parser()
    args = ap.parse_args(argv)
    gestures = [g.strip() for g in args.gesture.split(",") if g.strip()]
    unknown = [g for g in gestures if g not in GESTURES] + [
        c for c in args.config.split(",") if c.strip() and c.strip() not in CONFIGS
    ]
    if unknown:
        ap.error(f"unknown gesture(s) or configuration(s) {unknown}")
    chosen = {"figure": args.figure, "slider_text": args.slider_text, "wait_text": args.wait_text}
    setup = notebook_setup(args.notebook, ready_js=args.ready_js, **chosen)
    opts = {"notebook": args.notebook.name, "moves": args.moves, "gestures": gestures, "dx": args.dx,
            "quiet_ms": args.quiet, "page_timeout_ms": 120_000.0, "start": args.start, "pages": args.pages}  # fmt: skip
    variants = _variants(args)
    print(f"notebook {args.notebook.name}, {args.moves} moves ({', '.join(gestures)}), {len(variants)} variant(s), "
          f"{args.rounds} round(s)")  # fmt: skip
    runs = []
    for k in range(args.rounds):
        for variant in variants if k % 2 == 0 else variants[::-1]:  # ABBA: none goes first every time
            try:
                r = measure(variant, setup, opts)
            except Exception as exc:  # a page that never got ready: counted, the other runs go on
                label = variant_label(variant)
                print(f"{label}: FAILED: {type(exc).__name__}: {str(exc).splitlines()[0]}")
                runs.append({"label": label, "failed": f"{type(exc).__name__}: {exc}"})
            else:
                r["start"] = args.start
                report(r)
                runs.append(r)
            if args.json:
                args.json.write_text(json.dumps(runs, indent=1) + "\n")
    summary(runs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
