"""Time the app in a real browser: from a change of a control to the redrawn plots.

    python3 benchmarks/bench_app.py                 # after `pip install '.[app]' playwright`; Debian's chromium
    python3 benchmarks/bench_app.py --changes 20 --write    # also rewrite the section of benchmarks/RESULTS.md

It starts ``adaptfuzz app paper --no-browser`` on a free port, opens the page in headless Chromium
(Playwright pointed at /usr/bin/chromium, or $ADAPTFUZZ_CHROMIUM) and sets gamma on the page, as
the field does, N times, alternating between two values. For each change it records in the page,
with ``performance.now()``:

- data: when the new run's curves arrived (the change event of the source of this run's curves), and
- redrawn: when the last plot that repainted after them finished its paint (every plot view's
  ``repaint`` is wrapped to note the time; two animation frames after the run's arrival, no
  paint is pending),

with the server's own figures of that run (build, simulation, and request to sent) and the bytes
the browser received over the websocket. Medians are printed with the machine's load
(``uptime``) before and after; the machine is shared, so the load is part of the figure.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import socket
import statistics
import subprocess
import sys
import time
import urllib.error
import urllib.request
from datetime import date
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from results import cpu_name, write_section  # noqa: E402

CHROMIUM = os.environ.get("ADAPTFUZZ_CHROMIUM", "/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]

#: Installed once in the page: wraps every plot view's repaint to note when it finished, and
#: returns a function that sets gamma and resolves with the times of one change.
HOOK = """() => {
    const doc = Bokeh.documents[0];
    const views = [];
    const queue = [...Bokeh.index];
    const seen = new Set();
    while (queue.length) {
        const v = queue.shift();
        if (seen.has(v)) continue;
        seen.add(v);
        if (typeof v.repaint === "function" && v.model.type !== undefined && "renderers" in v.model) views.push(v);
        queue.push(...v.children());
    }
    window.af_paint = 0;
    window.af_paints = 0;
    for (const v of views) {
        const repaint = v.repaint.bind(v);
        v.repaint = () => { repaint(); window.af_paint = performance.now(); window.af_paints += 1; };
    }
    const info = doc.get_model_by_name("run_info");
    // the sources of the runs' curves: two slots (one source of two runs, or one per curve, before)
    const runs = ["run-a", "run-b", "runs", "current-e1"].map(n => doc.get_model_by_name(n)).filter(s => s != null);
    window.af_change = async (gamma) => {
        const n = info.data.seq[0];
        let t_data = null;
        let epoch_data = null;
        const got = new Promise(resolve => {
            const on_data = () => { if (t_data === null) { t_data = performance.now(); epoch_data = Date.now(); } };
            for (const src of runs) src.properties.data.change.connect(on_data);
            const on_info = () => { if (info.data.seq[0] > n) { resolve(); } };
            info.properties.data.change.connect(on_info);
        });
        window.af_paints = 0;
        const t0 = performance.now();
        const epoch0 = Date.now();
        doc.get_model_by_name("controller.gamma").value = String(gamma);
        await got;
        const t_info = performance.now();
        await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
        const painted = window.af_paint > t0 ? window.af_paint : t_info;
        return {data: (t_data ?? t_info) - t0, info: t_info - t0, redrawn: Math.max(painted, t_info) - t0,
                paints: window.af_paints, seq: info.data.seq[0], server_ms: info.data.server_ms[0],
                build_ms: info.data.build_ms[0], core_ms: info.data.core_ms[0], draw_ms: info.data.draw_ms[0],
                to_server: "requested" in info.data ? info.data.requested[0] - epoch0 : null,
                to_page: "sent" in info.data ? (epoch_data ?? Date.now()) - info.data.sent[0] : null};
    };
    return views.length;
}"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def load() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip().split("load average:")[-1].strip()


def wait_http(url: str, proc: subprocess.Popen, timeout: float = 60.0) -> None:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if proc.poll() is not None:
            raise SystemExit(f"the app exited with {proc.returncode}: {proc.stderr.read()}")
        try:
            with urllib.request.urlopen(url, timeout=5) as r:
                if r.status == 200:
                    return
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            time.sleep(0.2)
    raise SystemExit(f"{url} did not answer within {timeout} s")


def measure(experiment: str, changes: int) -> tuple[list[dict], int]:
    from playwright.sync_api import sync_playwright

    port = free_port()
    proc = subprocess.Popen([sys.executable, "-m", "adaptfuzz", "app", experiment, "--port", str(port), "--no-browser"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    rows = []
    try:
        wait_http(f"http://127.0.0.1:{port}/", proc)
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
            page = browser.new_page(viewport={"width": 1720, "height": 1130})
            received = [0]

            def on_ws(ws):
                ws.on("framereceived", lambda payload: received.__setitem__(0, received[0] + len(payload)))

            page.on("websocket", on_ws)
            page.goto(f"http://127.0.0.1:{port}/", timeout=120000)
            page.wait_for_function("() => window.Bokeh && Bokeh.documents.length"
                                   " && Bokeh.documents[0].get_model_by_name('run_info').data.seq[0] >= 1", timeout=120000)
            page.wait_for_timeout(1000)
            plots = page.evaluate(HOOK)
            cdp = page.context.new_cdp_session(page)
            cdp.send("Performance.enable")

            def metrics():
                return {m["name"]: m["value"] for m in cdp.send("Performance.getMetrics")["metrics"]}

            for k in range(changes + 1):  # the first change warms up and is left out
                gamma = [800.0, 2500.0][k % 2] + k
                received[0] = 0
                before = metrics()
                row = page.evaluate("(g) => window.af_change(g)", gamma)
                page.wait_for_timeout(150)  # lets the frames' events reach this process
                after = metrics()
                row["bytes"] = received[0]
                # the page's main thread: its tasks, and of them scripts, style recalculation, layout (ms)
                for name in ("TaskDuration", "ScriptDuration", "RecalcStyleDuration", "LayoutDuration"):
                    row[name] = (after[name] - before[name]) * 1e3
                if k:
                    rows.append(row)
            browser.close()
    finally:
        proc.send_signal(subprocess.signal.SIGINT)
        try:
            proc.communicate(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.communicate()
    return rows, plots


def summary(rows: list[dict]) -> dict:
    med = {k: statistics.median(r[k] if r[k] is not None else math.nan for r in rows) for k in ("redrawn", "data", "server_ms", "build_ms", "core_ms",
                                                                 "draw_ms", "to_server", "to_page", "bytes", "paints", "TaskDuration", "ScriptDuration",
                                                                 "RecalcStyleDuration", "LayoutDuration")}
    med["min"] = min(r["redrawn"] for r in rows)
    med["max"] = max(r["redrawn"] for r in rows)
    return med


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--experiment", default="paper")
    ap.add_argument("--changes", type=int, default=20, help="changes of gamma timed (default 20; at least 10)")
    ap.add_argument("--write", action="store_true", help="rewrite the bench_app section of benchmarks/RESULTS.md")
    args = ap.parse_args(argv)
    if args.changes < 10:
        ap.error("--changes: at least 10, for a median")
    if not Path(CHROMIUM).exists():
        raise SystemExit(f"no Chromium at {CHROMIUM}: apt-get install -y chromium (or set ADAPTFUZZ_CHROMIUM)")
    before = load()
    rows, plots = measure(args.experiment, args.changes)
    after = load()
    m = summary(rows)
    for r in rows:
        r.update({k: math.nan for k in ("to_server", "to_page") if r[k] is None})
        print(f"  redrawn {r['redrawn']:6.0f} ms   data {r['data']:6.0f} ms   page->server {r['to_server']:4.0f} ms   "
              f"server {r['server_ms']:5.0f} ms   server->page {r['to_page']:4.0f} ms "
              f"(build {r['build_ms']:.0f}, core {r['core_ms']:.0f}, draw {r['draw_ms']:.0f})   "
              f"{r['bytes'] / 1e3:6.1f} kB   {r['paints']} paints   page tasks {r['TaskDuration']:4.0f} ms "
              f"(script {r['ScriptDuration']:.0f}, style {r['RecalcStyleDuration']:.0f}, layout {r['LayoutDuration']:.0f})")
    line = (f"{args.experiment}: change of gamma -> redrawn plots: median {m['redrawn']:.0f} ms over {len(rows)} changes "
            f"(min {m['min']:.0f}, max {m['max']:.0f}); data in the page {m['data']:.0f} ms; server {m['server_ms']:.0f} ms "
            f"(build {m['build_ms']:.1f}, core {m['core_ms']:.1f}, draw {m['draw_ms']:.1f}); page -> server {m['to_server']:.0f} ms, "
            f"server -> page {m['to_page']:.0f} ms; "
            f"{m['bytes'] / 1e3:.1f} kB received; page main thread {m['TaskDuration']:.0f} ms (script "
            f"{m['ScriptDuration']:.0f}, style {m['RecalcStyleDuration']:.0f}, layout {m['LayoutDuration']:.0f}); load average {before} before, {after} after")
    print(line)
    if args.write:
        import bokeh

        text = f"""## The app: from a change of a control to the redrawn plots

Machine: {cpu_name()}, {os.cpu_count()} cores, Python {platform.python_version()},
Bokeh {bokeh.__version__}, headless Chromium (software rendering). Date: {date.today()}. Load average (1, 5, 15 min)
{before} before and {after} after the run.

`adaptfuzz app {args.experiment}` served locally, the page open in headless Chromium; gamma set on the page
{len(rows)} times (alternating between two values, after one change to warm up). "Redrawn" is the time from the
change to the end of the last plot's repaint with the new run ({plots} plots watched), measured in the page.

| what | median | note |
|---|---|---|
| change -> plots redrawn | {m['redrawn']:.0f} ms | min {m['min']:.0f}, max {m['max']:.0f} |
| change -> new curves in the page | {m['data']:.0f} ms |  |
| page -> server: the change arrives | {m['to_server']:.0f} ms | clock times, ms resolution |
| server: request -> redraw ready to send | {m['server_ms']:.0f} ms | of which build {m['build_ms']:.1f}, core {m['core_ms']:.1f}, draw {m['draw_ms']:.1f} |
| server -> page: the redraw sent, received and applied | {m['to_page']:.0f} ms | up to the new curves' change event |
| received by the browser per change | {m['bytes'] / 1e3:.1f} kB | websocket frames |
| plots repainted per change | {m['paints']:.0f} |  |
| the page's main thread busy per change | {m['TaskDuration']:.0f} ms | script {m['ScriptDuration']:.0f}, style {m['RecalcStyleDuration']:.0f}, layout {m['LayoutDuration']:.0f} (Chrome's Performance metrics) |

Reproduce:

```
python3 -m pip install '.[app]' playwright      # and: apt-get install -y chromium
python3 benchmarks/bench_app.py --changes {len(rows)}
```
"""
        write_section("bench_app", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
