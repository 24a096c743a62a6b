"""End to end in a real browser: notebooks 03 and 05 in Voila and in JupyterLab, driven by headless Chromium.

Voila runs the notebook in a kernel and serves its widgets on 127.0.0.1 (a
free port) from ``notebooks/``, so with ``notebooks/voila.json``: pre-heated
kernels, the notebook run in a kernel of the pool before the page is requested
(here the page is requested as soon as Voila has launched the pool's kernel, so it
waits for that run); Playwright for Python drives Debian's Chromium
(``/usr/bin/chromium``, not a Playwright download).

* Notebook 03 in Voila: the test waits for the widgets and the bqplot figures, drags the damping
  slider three times with the latency measurement of ``benchmarks/browser.py`` running (its
  numbers are checked to exist, not timed: speed is the benchmark's business), and asserts
  that the curves changed, that every text of the figures lies inside them and that the
  page shows no error output. Voila's log must show that the page got a pre-heated kernel
  (voila.json is in effect), and a second page, opened after the drags, gets the kernel the
  pool was refilled with and draws the figure too. On that page the speed slider is flicked
  five times in quick succession, without waiting for the figure: the figure's title and the
  table of poles under it must then show a fresh computation of the last speed (no update lost).
* Notebook 03 in JupyterLab, as a student opens it: the notebook's URL, "Run All Cells" from the
  Run menu, then a flick and a drag of the damping slider: the curves change, and no cell shows
  error output.
* Notebook 05 in Voila: the test drags the speed slider (description "V") of the kinematic-line
  app, with the same observer, and asserts that its figures (bqplot) changed and that the page
  shows no error output.

They are skipped, with the reason, when Chromium, Playwright, Voila or JupyterLab is missing.
"""

import contextlib
import functools
import importlib.util
import math
import subprocess
import time
from pathlib import Path

import pytest

CHROMIUM = "/usr/bin/chromium"
NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"
NOTEBOOK = NOTEBOOKS / "03_resonances_merge.ipynb"
SPEED_NOTEBOOK = NOTEBOOKS / "05_speed.ipynb"
SERVER_TIMEOUT = 90.0  # [s] until Voila answers
PAGE_TIMEOUT_MS = 120_000  # the page waits for the kernel to run the whole notebook
STEP_TIMEOUT_MS = 30_000


def _requirements(lab: bool = False):
    if _benchmark().chromium() is None:
        pytest.skip(f"no Chromium at {CHROMIUM} or on PATH (Debian: apt-get install chromium); browser test not run")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        pytest.skip("Playwright for Python is not installed (pip install playwright); browser test not run")
    try:
        import voila  # noqa: F401
    except ImportError:
        pytest.skip("Voila is not installed (pip install voila); browser test not run")
    if lab and importlib.util.find_spec("jupyterlab") is None:
        pytest.skip("JupyterLab is not installed (pip install jupyterlab); browser test not run")


def _wait_for_pool(log: Path, proc: subprocess.Popen, timeout: float) -> None:
    """Until Voila has launched the pool's kernel: a page requested before would get a fresh kernel."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"voila exited early with status {proc.returncode}")
        if "Kernel pool of" in log.read_text(errors="replace"):
            return
        time.sleep(0.1)
    raise TimeoutError(f"voila did not start its pool's kernel within {timeout} s")


@contextlib.contextmanager
def _serve(notebook: Path, tmp_path: Path, cache: Path):
    """Voila serving ``notebook`` on a free port of 127.0.0.1: yields the page's URL."""
    _requirements()
    bench = _benchmark()  # its launcher: Voila with kernel messages polled in 1 s slices (tools/nbclient_slices.py)
    port = bench.free_port()
    log = open(tmp_path / f"voila-{notebook.stem}.log", "wb")
    env = {"SYMBOGIE_CACHE_DIR": str(cache)}  # on top of os.environ, without MPLBACKEND (start_voila)
    proc = bench.start_voila(notebook, port, log, env=env)  # returns once the port answers (or raises)
    url = f"http://127.0.0.1:{port}/"
    try:
        if bench.preheats(notebook, "shipped"):
            _wait_for_pool(tmp_path / f"voila-{notebook.stem}.log", proc, SERVER_TIMEOUT)
        yield url
    finally:
        bench.stop(proc)  # by its pid; voila shuts down the kernels it started
        log.close()


@pytest.fixture
def voila_server(tmp_path, _private_cache):
    with _serve(NOTEBOOK, tmp_path, _private_cache) as url:
        yield url


@pytest.fixture
def speed_server(tmp_path, _private_cache):
    with _serve(SPEED_NOTEBOOK, tmp_path, _private_cache) as url:
        yield url


@pytest.fixture
def lab_server(tmp_path, _private_cache):
    """JupyterLab on a free port of 127.0.0.1, serving a copy of notebook 03: yields the notebook's URL."""
    _requirements(lab=True)
    bench = _benchmark()
    log = open(tmp_path / "lab.log", "wb")
    proc, url = bench.start_lab(NOTEBOOK, tmp_path, bench.free_port(), log, {"SYMBOGIE_CACHE_DIR": str(_private_cache)})
    try:
        yield url
    finally:
        bench.stop(proc)  # by its pid; the server shuts down the kernel it started
        log.close()


@contextlib.contextmanager
def _browser(bench):
    """Headless Chromium (the benchmark's binary and flags), closed on leaving."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=bench.chromium(), args=bench.CHROMIUM_ARGS, timeout=STEP_TIMEOUT_MS)
        try:
            yield browser
        finally:
            browser.close()


def _open(browser, bench, url: str, observe: bool = True):
    """A page of ``url`` (with the benchmark's page observer): returns the page and its JavaScript errors."""
    page = browser.new_page(viewport={"width": 1400, "height": 1200})
    errors: list = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    if observe:
        page.add_init_script(f"({bench.OBSERVER_JS})()")
    page.goto(url, timeout=PAGE_TIMEOUT_MS)
    return page, errors


@functools.cache
def _benchmark():
    """benchmarks/browser.py as a module (its page observer, drag and settle)."""
    path = Path(__file__).resolve().parents[2] / "benchmarks" / "browser.py"
    spec = importlib.util.spec_from_file_location("symbogie_browser_benchmark", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


#: Texts of the bqplot figures whose box leaves their SVG (hidden texts have an empty box).
TEXT_OVERFLOW_JS = """() => {
  const out = [];
  for (const fig of document.querySelectorAll('.bqplot')) {
    const svg = fig.querySelector('svg');
    if (svg === null) continue;
    const r = svg.getBoundingClientRect();
    for (const t of svg.querySelectorAll('text')) {
      const b = t.getBoundingClientRect();
      if (!t.textContent.trim() || b.width === 0 || b.height === 0) continue;
      if (b.left < r.left - 1 || b.right > r.right + 1 || b.top < r.top - 1 || b.bottom > r.bottom + 1)
        out.push(t.textContent);
    }
  }
  return out;
}"""


#: The longest curve of the figures: an FRF line of 2000 frequencies.
CURVE_JS = """() => Array.from(document.querySelectorAll('.bqplot path.line'))
  .map((p) => p.getAttribute('d') || '').reduce((a, b) => (b.length > a.length ? b : a), '')"""


def _curve(page) -> str:
    return page.evaluate(CURVE_JS)


@pytest.mark.slow
def test_dragging_the_damping_slider_redraws_the_figure(voila_server, tmp_path):
    bench = _benchmark()
    with _browser(bench) as browser:
        page, console_errors = _open(browser, bench, voila_server)

        handle = page.locator(".widget-slider .noUi-handle").first
        handle.wait_for(state="visible", timeout=PAGE_TIMEOUT_MS)
        page.locator(".bqplot path.line").first.wait_for(state="attached", timeout=PAGE_TIMEOUT_MS)
        page.wait_for_function(f"({CURVE_JS})().length > 1000", timeout=STEP_TIMEOUT_MS)  # 2000 frequencies
        # the moves start once the whole notebook has run (the kernel would handle the drags only
        # after the later cells) and the first drawing is over
        page.get_by_text(bench.WAIT_TEXT).first.wait_for(state="attached", timeout=PAGE_TIMEOUT_MS)
        page.evaluate("() => { window.__bench.selector = '.bqplot'; }")
        bench.settle(page, 0, 600.0, timeout_ms=STEP_TIMEOUT_MS, need_change=False)
        before = _curve(page)
        label_before = page.locator("text=damping scale =").first.inner_text(timeout=STEP_TIMEOUT_MS)

        latencies = []
        for k in range(3):  # left (less damping), right, left
            n_frames = page.evaluate("() => window.__bench.frames.length")
            n_release = page.evaluate("() => window.__bench.release.length")
            pressed = page.evaluate("() => performance.now()")
            bench.drag(page, handle, -80.0 if k % 2 == 0 else 40.0)
            frames = bench.settle(page, n_frames, 600.0, timeout_ms=STEP_TIMEOUT_MS)
            release = page.evaluate(f"() => window.__bench.release[{n_release}]")
            assert frames, "the figure did not change after a drag"
            assert release is not None, "the page recorded no mouseup: the latency was not measured"
            assert frames[-1] > pressed, "the last change of the figure came before the drag"
            # as the benchmark counts it: 0 when the figure had caught up before the release
            latencies.append(max(0.0, frames[-1] - release))
        # the measurement ran: one latency per drag
        assert len(latencies) == 3 and all(math.isfinite(v) and v >= 0 for v in latencies), latencies

        after = _curve(page)
        assert after != before
        label_after = page.locator("text=damping scale =").first.inner_text(timeout=STEP_TIMEOUT_MS)
        assert label_after != label_before
        assert page.evaluate(TEXT_OVERFLOW_JS) == []

        text = page.inner_text("body", timeout=STEP_TIMEOUT_MS)
        page.screenshot(path=str(tmp_path / "voila.png"))
        assert "poles followed" in text or "poles fresh" in text
        _no_error_output(page, console_errors)

        # a second student: the kernel the pool was refilled with (its notebook has run or is running)
        second, second_errors = _open(browser, bench, voila_server, observe=False)
        second.locator(".widget-slider .noUi-handle").first.wait_for(state="visible", timeout=PAGE_TIMEOUT_MS)
        second.wait_for_function(f"({CURVE_JS})().length > 1000", timeout=PAGE_TIMEOUT_MS)
        second.get_by_text(bench.WAIT_TEXT).first.wait_for(state="attached", timeout=PAGE_TIMEOUT_MS)
        _no_error_output(second, second_errors)
        _quick_flicks_end_on_a_fresh_computation(second, bench)
        _no_error_output(second, second_errors)
    log = (tmp_path / f"voila-{NOTEBOOK.stem}.log").read_text(errors="replace")
    used = bench.PREHEATED.findall(log)
    assert len(used) == 2 and used[0] != used[1], f"each page should get its own pre-heated kernel: {used}"


def _pole_text(q: complex) -> str:
    """A pole as the table under the figures writes it."""
    return f"{q.real:.2f} {'+' if q.imag >= 0 else '-'} {abs(q.imag):.3f}i Hz"


def _quick_flicks_end_on_a_fresh_computation(page, bench) -> None:
    """Five flicks of the speed slider, 30 ms apart: the figure ends on a fresh update of the last speed."""
    from symbogie.app import widgets as w

    slider = page.locator(".widget-slider").filter(has_text="speed V").first
    handle = slider.locator(".noUi-handle").first
    before = slider.locator(".widget-readout").first.inner_text(timeout=STEP_TIMEOUT_MS)
    for dx in (40.0, -15.0, 30.0, -25.0, 20.0):
        bench.flick(page, handle, dx)
        page.wait_for_timeout(30)
    speed = float(slider.locator(".widget-readout").first.inner_text(timeout=STEP_TIMEOUT_MS))
    assert speed != float(before)
    # the page's own damping slider sits at nominal damping (its position rounded to the slider's float)
    fresh = w.update(w.State(speed=speed, damping_scale=w.damping_slider_to_scale(w.scale_to_damping_slider(1.0))))
    title = f"damping x1, V = {speed:.0f} m/s"
    page.wait_for_function(
        f"() => Array.from(document.querySelectorAll('.bqplot .mainheading')).some((t) => t.textContent === {title!r})",
        timeout=STEP_TIMEOUT_MS,
    )
    page.wait_for_timeout(1000)  # nothing for an earlier value may come after it
    titles = page.locator(".bqplot .mainheading").all_text_contents()  # SVG text: no inner text
    assert title in titles, titles
    text = page.inner_text("body", timeout=STEP_TIMEOUT_MS)
    missing = [_pole_text(q) for q in fresh.poles_hz if _pole_text(q) not in text]
    assert not missing, (missing, text[text.find("pole 1") - 300 : text.find("pole 1") + 500])


def _no_error_output(page, console_errors) -> None:
    """The page shows no traceback, no stderr output and no JavaScript error."""
    text = page.inner_text("body", timeout=STEP_TIMEOUT_MS)
    assert "Traceback" not in text and "cannot update" not in text, text[:2000]
    assert page.locator("[data-mime-type='application/vnd.jupyter.stderr']").count() == 0
    assert page.locator(".jp-OutputArea-output .ansi-red-fg").count() == 0
    assert not console_errors, console_errors


#: Every curve of notebook 05's bqplot figures, joined: changes when any of them is redrawn.
SPEED_FIGURE_JS = """() => Array.from(document.querySelectorAll('.bqplot path.line'))
  .map((p) => p.getAttribute('d') || '').join('|')"""


@pytest.mark.slow
def test_dragging_the_speed_slider_of_notebook_05_redraws_its_figure(speed_server, tmp_path):
    bench = _benchmark()
    with _browser(bench) as browser:
        page, console_errors = _open(browser, bench, speed_server)

        slider = page.locator(".widget-slider").filter(has_text="V [m/s]").first
        handle = slider.locator(".noUi-handle").first
        handle.wait_for(state="visible", timeout=PAGE_TIMEOUT_MS)
        page.wait_for_function(bench.READY_JS, timeout=PAGE_TIMEOUT_MS)  # the branches and the deflection drawn
        page.get_by_text("estimated error").first.wait_for(state="attached", timeout=PAGE_TIMEOUT_MS)
        page.evaluate("() => { window.__bench.selector = '.bqplot'; }")
        bench.settle(page, 0, 600.0, timeout_ms=STEP_TIMEOUT_MS, need_change=False)
        before = page.evaluate(SPEED_FIGURE_JS)
        readout_before = slider.locator(".widget-readout").first.inner_text(timeout=STEP_TIMEOUT_MS)

        n_frames = page.evaluate("() => window.__bench.frames.length")
        n_release = page.evaluate("() => window.__bench.release.length")
        bench.drag(page, handle, 80.0)  # faster: the bow wave and the amplification move
        page.wait_for_function(f"({SPEED_FIGURE_JS})() !== {before!r}", timeout=PAGE_TIMEOUT_MS)
        frames = bench.settle(page, n_frames, 600.0, timeout_ms=STEP_TIMEOUT_MS)
        release = page.evaluate(f"() => window.__bench.release[{n_release}]")
        assert frames and release is not None and frames[-1] > release  # the latency was measured

        readout_after = slider.locator(".widget-readout").first.inner_text(timeout=STEP_TIMEOUT_MS)
        assert readout_after != readout_before
        assert float(readout_after) > float(readout_before)
        assert f"V = {float(readout_after):.0f} m/s" in page.inner_text("body", timeout=STEP_TIMEOUT_MS)
        page.screenshot(path=str(tmp_path / "voila-05.png"))
        _no_error_output(page, console_errors)


@pytest.mark.slow
def test_jupyterlab_run_all_then_moving_the_damping_slider_redraws_the_figure(lab_server, tmp_path):
    bench = _benchmark()
    setup = bench.notebook_setup(NOTEBOOK)
    with _browser(bench) as browser:
        page, console_errors = _open(browser, bench, lab_server)
        page.locator(".jp-Notebook .jp-Cell").first.wait_for(state="visible", timeout=PAGE_TIMEOUT_MS)
        page.wait_for_function(bench.LAB_IDLE_JS, timeout=PAGE_TIMEOUT_MS, polling=100)  # the kernel is ready
        bench.run_all(page, STEP_TIMEOUT_MS)
        handle = bench.wait_ready(page, setup, PAGE_TIMEOUT_MS)  # the slider and a drawn FRF
        outputs = page.locator(".jp-OutputArea-output")  # the last cell's output, not its source
        outputs.get_by_text(bench.WAIT_TEXT).first.wait_for(state="attached", timeout=PAGE_TIMEOUT_MS)
        page.wait_for_function(bench.LAB_IDLE_JS, timeout=PAGE_TIMEOUT_MS, polling=100)  # every cell has run
        page.evaluate("() => { window.__bench.selector = '.bqplot'; }")
        bench.settle(page, 0, 600.0, timeout_ms=STEP_TIMEOUT_MS, need_change=False)
        before = _curve(page)
        for gesture, dx in (("flick", -60.0), ("drag", 40.0)):
            n_frames = page.evaluate("() => window.__bench.frames.length")
            bench.GESTURES[gesture](page, handle, dx)
            frames = bench.settle(page, n_frames, 600.0, timeout_ms=STEP_TIMEOUT_MS)
            assert frames, f"the figure did not change after a {gesture}"
        after = _curve(page)
        assert len(after) > 1000 and after != before
        assert "poles followed" in page.inner_text("body", timeout=STEP_TIMEOUT_MS)  # the status line, updated
        page.screenshot(path=str(tmp_path / "lab.png"))
        _no_error_output(page, console_errors)
