"""The app in a real browser (headless Chromium from Debian's packages, driven by Playwright):
a change of gamma redraws the plots and the metrics with what the Python API computes for that
gamma, a bad value shows the CLI's message beside the control and the page keeps working, the
downloaded TOML runs to the same metrics, and the screenshot is a real picture.

Set ADAPTFUZZ_APP_SCREENSHOT=PATH to keep the screenshot (docs/figures/app.png is made so).
"""

from __future__ import annotations

import html
import io
import os
import shutil
import statistics
import tomllib
from pathlib import Path

import numpy as np
import pytest

from adaptfuzz import Experiment, simulate

pytest.importorskip("bokeh", reason="the app needs the 'app' extra: pip install 'adaptfuzz[app]'")
pytest.importorskip("tomli_w", reason="the app needs the 'app' extra: pip install 'adaptfuzz[app]'")

CHROMIUM = os.environ.get("ADAPTFUZZ_CHROMIUM", "/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]

if not Path(CHROMIUM).exists():
    pytest.skip(f"headless Chromium is not installed at {CHROMIUM}: apt-get install -y chromium chromium-driver",
                allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api", reason="the browser test needs Playwright: pip install playwright")

# slow: a server and a browser per test, tens of runs driven through the page
pytestmark = pytest.mark.slow

DOC = "Bokeh.documents[0]"


def model(name: str) -> str:
    return f"{DOC}.get_model_by_name({name!r})"


@pytest.fixture
def page(app_factory, tmp_path):
    app = app_factory("paper")
    with sync_api.sync_playwright() as pw:
        # a new, empty profile (Playwright passes it as --user-data-dir)
        ctx = pw.chromium.launch_persistent_context(str(tmp_path / "profile"), executable_path=CHROMIUM, args=FLAGS,
                                                    headless=True, viewport={"width": 1720, "height": 1130},
                                                    accept_downloads=True)
        try:
            pg = ctx.new_page()
            errors = []
            pg.on("pageerror", lambda e: errors.append(str(e)))
            frames = []  # the text frames the page receives over its websocket
            pg.on("websocket", lambda ws: ws.on("framereceived", lambda p: frames.append(p) if isinstance(p, str) else None))
            pg.goto(app.url, timeout=120000)
            pg.wait_for_function(f"() => window.Bokeh && Bokeh.documents.length && {model('run_info')}"
                                 f" && {model('run_info')}.data.seq[0] >= 1", timeout=120000)
            pg.app = app
            pg.errors = errors
            pg.ws_frames = frames
            yield pg
        finally:
            ctx.close()
    code, _, err = app.stop()
    assert code in (0, 130) and "Traceback" not in err, err


def run_number(pg) -> int:
    return pg.evaluate(f"{model('run_info')}.data.seq[0]")


def wait_run_after(pg, n: int) -> int:
    pg.wait_for_function(f"() => {model('run_info')}.data.seq[0] > {n}", timeout=60000)
    return run_number(pg)


def type_into(pg, css_class: str, text: str) -> None:
    """Type into a control's field as a user does, and commit with Enter."""
    box = pg.locator(f".{css_class} input").first
    box.fill(text)
    box.press("Enter")


def slot(pg, run: str = "current") -> str:
    """The name of the source of this run's curves ("current") or of the previous run's."""
    now = pg.evaluate(f"{model('run_info')}.data.current[0]")
    return now if run == "current" else {"run-a": "run-b", "run-b": "run-a"}[now]


def drawn(pg, name: str) -> np.ndarray:
    """The drawn values of a curve, "RUN-PANEL" (its source's column PANEL_y, without the NaN padding)."""
    run, panel = name.split("-", 1)
    src = slot(pg, run) if run in ("current", "previous") else run
    y = np.asarray(pg.evaluate(f"Array.from({model(src)}.data[{f'{panel}_y'!r}])"), dtype=float)
    return y[np.isfinite(y)]


def table(pg) -> dict:
    return pg.evaluate(f"(() => {{ const d = {model('metrics-table')}.data; const o = {{}}; "
                       f"for (const k of Object.keys(d)) o[k] = Array.from(d[k]); return o; }})()")


def shown_metric(pg, key: str, column: str = "current") -> str:
    t = table(pg)
    return t[column][t["metric"].index(key)]


def api(gamma) -> dict:
    return simulate(Experiment.load("paper").with_overrides([f"controller.gamma={gamma}"]))


def check_matches(pg, gamma):
    r = api(gamma)
    steady = r.t >= 5.0
    # min-max decimation keeps the extremes: the drawn curves span exactly what the run spans (in the
    # page's single precision)
    e1 = drawn(pg, "current-e1_steady")
    assert np.max(np.abs(e1)) == np.float32(np.max(np.abs(r.e[steady, 0])))
    u = drawn(pg, "current-u")
    assert (u.min(), u.max()) == (np.float32(r.u.min()), np.float32(r.u.max()))
    assert shown_metric(pg, "rms_e1_steady") == f"{r.metrics['rms_e1_steady']:.4g}"
    assert shown_metric(pg, "max_abs_u") == f"{r.metrics['max_abs_u']:.4g}"
    # ... and the table on the page shows them (not only its data)
    rows = pg.locator(".af-metrics .slick-row")
    sync_api.expect(rows.nth(1)).to_contain_text(f"{r.metrics['rms_e1_steady']:.4g}", timeout=30000)
    sync_api.expect(rows.nth(8)).to_contain_text(f"{r.metrics['max_abs_u']:.4g}", timeout=30000)
    return r


def test_tune_gamma_in_the_browser(page, tmp_path):
    pg = page
    first = check_matches(pg, 3000.0)
    assert "verdict pass" in pg.evaluate(f"{model('verdict')}.text")
    assert shown_metric(pg, "status") == "ok"

    # a change of gamma through the field: plots and metrics follow
    n = run_number(pg)
    pg.ws_frames.clear()
    type_into(pg, "af-controller-gamma", "300")
    wait_run_after(pg, n)
    r300 = check_matches(pg, 300)
    # ... in one message: the run's curves, its metrics and its counter arrive together
    ids = [pg.evaluate(f"{model(name)}.id") for name in (slot(pg), "metrics-table", "run_info")]
    carrying = [f for f in pg.ws_frames if any(f'"id": "{i}"' in f or f'"id":"{i}"' in f for i in ids)]
    assert len(carrying) == 1 and all(i in carrying[0] for i in ids), [f[:200] for f in carrying]
    assert r300.metrics["rms_e1_steady"] > 1.5 * first.metrics["rms_e1_steady"]
    prev = drawn(pg, "previous-e1_steady")  # the overlay holds the run before
    assert np.max(np.abs(prev)) == np.float32(np.max(np.abs(first.e[first.t >= 5.0, 0])))

    # a bad value: the CLI's message beside the control, the last good run stays drawn
    try:
        Experiment.load("paper").with_overrides(["controller.gamma=-1"])
    except Exception as exc:
        expected = str(exc)
    n = run_number(pg)
    type_into(pg, "af-controller-gamma", "-1")
    wait_run_after(pg, n)
    shown = pg.locator(".af-message-controller-gamma").get_by_text(expected, exact=True)
    shown.wait_for(state="visible")  # beside the control: its message box sits under the field
    box, field = shown.bounding_box(), pg.locator(".af-controller-gamma input").first.bounding_box()
    assert 0 <= box["y"] - field["y"] < 120 and abs(box["x"] - field["x"]) < 400
    assert pg.evaluate(f"{model('message:controller.gamma')}.text") == html.escape(expected)
    check_matches(pg, 300)
    # ... and a good value works again
    n = run_number(pg)
    type_into(pg, "af-controller-gamma", "1000")
    wait_run_after(pg, n)
    r1000 = check_matches(pg, 1000)
    assert not pg.evaluate(f"{model('message:controller.gamma')}.visible")

    # downloads: the settings run to the same metrics; the trajectory is the run's
    with pg.expect_download() as dl:
        pg.locator(".af-download-toml button").click()
    path = tmp_path / "downloaded.toml"
    dl.value.save_as(path)
    assert tomllib.loads(path.read_text())["controller"]["gamma"] == 1000
    again = simulate(Experiment.load(str(path)))
    assert again.metrics == r1000.metrics
    with pg.expect_download() as dl:
        pg.locator(".af-download-csv button").click()
    csv = tmp_path / "trajectory.csv"
    dl.value.save_as(csv)
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert data.shape[0] == r1000.t.size
    np.testing.assert_allclose(data[:, 5], r1000.e[:, 0], rtol=1e-8, atol=1e-12)

    # a click on the legend's "this run" hides this run's line in the first plot, and it stays hidden
    # in the next run (whose curves come in the other of the two sources)
    def x1_line_visible(run):
        return pg.evaluate(f"""(() => {{
            const src = {model(slot(pg, run))};
            const fig = [...{DOC}.all_models].find(m => m.type == "Figure" && m.title.text.endsWith("and reference"));
            return fig.renderers.find(r => r.data_source === src).visible; }})()""")
    assert x1_line_visible("current") and x1_line_visible("previous")
    pg.locator(".bk-item", has_text="this run").first.click()
    assert not x1_line_visible("current") and x1_line_visible("previous")
    n = run_number(pg)
    type_into(pg, "af-controller-gamma", "1100")
    wait_run_after(pg, n)
    assert not x1_line_visible("current") and x1_line_visible("previous")
    pg.locator(".bk-item", has_text="this run").first.click()
    assert x1_line_visible("current")

    # latency: from a change of the control to the redrawn page, median over 20 changes
    times = []
    for k in range(20):
        gamma = [800.0, 2500.0][k % 2] + k
        ms = pg.evaluate(
            """async ([gamma]) => {
                const doc = Bokeh.documents[0];
                const info = doc.get_model_by_name('run_info');
                const n = info.data.seq[0];
                const t0 = performance.now();
                doc.get_model_by_name('controller.gamma').value = String(gamma);
                while (info.data.seq[0] <= n) { await new Promise(r => requestAnimationFrame(r)); }
                await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
                return performance.now() - t0;
            }""", [gamma])
        times.append(ms)
    check_matches(pg, gamma)
    median = statistics.median(times)
    print(f"\nchange of gamma -> redrawn page: median {median:.0f} ms over 20 changes "
          f"(min {min(times):.0f}, max {max(times):.0f})")
    assert len(times) == 20 and all(t > 0 for t in times)

    # the heat map follows the time slider
    pg.evaluate(f"window.theta_end = JSON.stringify(Array.from({model('theta-grid')}.data.img[0]))")
    pg.evaluate(f"{model('time')}.value = 0.0")
    pg.wait_for_function(f"() => JSON.stringify(Array.from({model('theta-grid')}.data.img[0])) !== window.theta_end",
                         timeout=30000)
    r = api(gamma)
    img = np.asarray(pg.evaluate(f"Array.from({model('theta-grid')}.data.img[0])"))
    np.testing.assert_array_equal(np.sort(img), np.sort(r.theta[0]))
    pg.evaluate(f"{model('time')}.value = 20.0")

    # baselines overlaid
    n = run_number(pg)
    pg.locator(".af-baselines input").nth(1).check()  # lqr
    wait_run_after(pg, n)
    assert drawn(pg, "lqr-x1").size > 100
    assert shown_metric(pg, "status", "lqr") == "ok"
    from adaptfuzz.app.session import baseline_experiment
    lqr = simulate(baseline_experiment(Experiment.load("paper").with_overrides([f"controller.gamma={gamma}"]), "lqr"))
    assert shown_metric(pg, "max_abs_u", "lqr") == f"{lqr.metrics['max_abs_u']:.4g}"

    # a screenshot that is a real picture
    pg.wait_for_timeout(500)
    shot = tmp_path / "app.png"
    pg.screenshot(path=str(shot), full_page=True)
    from PIL import Image
    raw = shot.read_bytes()
    assert raw[:8] == b"\x89PNG\r\n\x1a\n" and len(raw) > 50_000
    im = Image.open(io.BytesIO(raw)).convert("RGB")
    assert im.width >= 1600 and im.height >= 1000
    colours = im.getcolors(maxcolors=1 << 20)
    assert colours is not None and len(colours) > 200
    assert max(c for c, _ in colours) < 0.95 * im.width * im.height  # not one flat colour
    keep = os.environ.get("ADAPTFUZZ_APP_SCREENSHOT")
    if keep:
        shutil.copy(shot, keep)
    assert pg.errors == []


def test_the_page_fits_a_1600_px_window(page):
    """At 1,600 px nothing of the page (panels, metric names) lies beyond the window's right edge."""
    page.set_viewport_size({"width": 1600, "height": 1000})
    page.wait_for_timeout(500)
    width = page.evaluate("() => document.documentElement.scrollWidth")
    assert width <= 1600, f"the page is {width} px wide at a 1600 px window"
    assert not page.errors, page.errors
