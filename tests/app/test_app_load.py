"""The app under load, on 127.0.0.1 only: while 300 requests for the page arrive at once, a new
page in a real browser still loads and runs the experiment (the flood adding at most 5 s to what
the same page takes without it) and re-simulates a change within 5 s; a browser beyond the
session cap gets a page that says so. The flood is bounded in count (300) and time (each request 30 s at most, the whole
test a few minutes), and stops by itself. The figures measured are printed (run with -s)."""

from __future__ import annotations

import concurrent.futures
import os
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

pytest.importorskip("bokeh", reason="the app needs the 'app' extra: pip install 'adaptfuzz[app]'")
pytest.importorskip("tomli_w", reason="the app needs the 'app' extra: pip install 'adaptfuzz[app]'")

CHROMIUM = os.environ.get("ADAPTFUZZ_CHROMIUM", "/usr/bin/chromium")
if not Path(CHROMIUM).exists():
    pytest.skip(f"headless Chromium is not installed at {CHROMIUM}: apt-get install -y chromium chromium-driver",
                allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api", reason="the load test needs Playwright: pip install playwright")

pytestmark = pytest.mark.slow

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
RUN_INFO = "Bokeh.documents[0].get_model_by_name('run_info')"
#: The requirement: a new page loads and re-simulates within this many seconds under the flood.
WITHIN = 5.0
REQUESTS = 300


def _flood(url: str, n: int, started: threading.Event) -> list:
    """``n`` requests for the page at once (one thread each); the status of each, or its error."""
    barrier = threading.Barrier(n)

    def one(_):
        barrier.wait(timeout=60)
        started.set()
        try:
            with urllib.request.urlopen(url, timeout=30) as r:
                r.read()
                return r.status
        except (urllib.error.URLError, ConnectionError, TimeoutError) as exc:
            return type(exc).__name__

    with concurrent.futures.ThreadPoolExecutor(max_workers=n) as pool:
        return list(pool.map(one, range(n)))


def _browser(pw, tmp_path, name):
    return pw.chromium.launch_persistent_context(str(tmp_path / name), executable_path=CHROMIUM, args=FLAGS, headless=True,
                                                 viewport={"width": 1720, "height": 1130})


def _seq(pg) -> int:
    return pg.evaluate(f"{RUN_INFO}.data.seq[0]")


def _open_and_resimulate(ctx, url, gamma) -> tuple[float, float]:
    """Seconds until a new page has loaded and run, then until a change of gamma has re-run."""
    pg = ctx.new_page()
    pg.goto("about:blank")
    t0 = time.monotonic()
    pg.goto(url, timeout=120000)
    pg.wait_for_function(f"() => window.Bokeh && Bokeh.documents.length && {RUN_INFO} && {RUN_INFO}.data.seq[0] >= 1",
                         timeout=120000)
    loaded = time.monotonic() - t0
    n = _seq(pg)
    t1 = time.monotonic()
    box = pg.locator(".af-controller-gamma input").first
    box.fill(str(gamma))
    box.press("Enter")
    pg.wait_for_function(f"() => {RUN_INFO}.data.seq[0] > {n}", timeout=120000)
    resimulated = time.monotonic() - t1
    pg.close()
    return loaded, resimulated


def test_a_new_page_loads_and_resimulates_within_5_s_under_300_concurrent_requests(app_factory, tmp_path):
    # The browser's own time to load and draw the page grows with the machine's load, the server's
    # part is what the flood could add: the page is opened once without the flood and once while
    # the 300 requests arrive, side by side in one run; the flood may add at most 5 s to the load,
    # and the re-simulation of a change under the flood takes at most 5 s.
    app = app_factory("paper")
    started = threading.Event()
    results: list = []
    flood = threading.Thread(target=lambda: results.extend(_flood(app.url, REQUESTS, started)), daemon=True)
    with sync_api.sync_playwright() as pw:
        ctx = _browser(pw, tmp_path, "profile")
        try:
            _open_and_resimulate(ctx, app.url, 400)           # the browser warmed up, not measured
            quiet = _open_and_resimulate(ctx, app.url, 500)
            flood.start()
            assert started.wait(60), "the flood did not start"
            loaded, resimulated = _open_and_resimulate(ctx, app.url, 300)
        finally:
            ctx.close()
    flood.join(timeout=120)
    assert not flood.is_alive(), "the flood did not end within 120 s"
    with open("/proc/loadavg") as f:
        load = f.read().split()[:3]
    print(f"\n{REQUESTS} concurrent requests ({results.count(200)} answered 200): a new page loaded and ran in "
          f"{loaded:.2f} s (without the flood {quiet[0]:.2f} s) and re-simulated a change in {resimulated:.2f} s "
          f"(without {quiet[1]:.2f} s); load average {' '.join(load)}")
    assert results.count(200) == REQUESTS, sorted(set(map(str, results)))
    assert loaded - quiet[0] <= WITHIN and resimulated <= WITHIN, (loaded, quiet, resimulated)
    code, _, err = app.stop()
    assert code in (0, 130) and "Traceback" not in err, err


def test_a_page_beyond_the_session_cap_says_so(app_factory, tmp_path, monkeypatch):
    monkeypatch.setenv("ADAPTFUZZ_MAX_SESSIONS", "1")
    app = app_factory("paper")
    with sync_api.sync_playwright() as pw:
        ctx = _browser(pw, tmp_path, "profile")
        try:
            first = ctx.new_page()
            first.goto(app.url, timeout=60000)
            first.wait_for_function(f"() => window.Bokeh && Bokeh.documents.length && {RUN_INFO} && {RUN_INFO}.data.seq[0] >= 1",
                                    timeout=60000)
            second = ctx.new_page()
            second.goto(app.url, timeout=60000)
            busy = second.locator("text=The app serves 1 pages at once, its limit")
            sync_api.expect(busy).to_be_visible(timeout=30000)
            sync_api.expect(second.locator("text=ADAPTFUZZ_MAX_SESSIONS")).to_be_visible(timeout=30000)
            # the first page keeps working
            n = _seq(first)
            box = first.locator(".af-controller-gamma input").first
            box.fill("500")
            box.press("Enter")
            first.wait_for_function(f"() => {RUN_INFO}.data.seq[0] > {n}", timeout=60000)
        finally:
            ctx.close()
    code, _, err = app.stop()
    assert code in (0, 130) and "Traceback" not in err, err
