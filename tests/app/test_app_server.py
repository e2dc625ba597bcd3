"""`adaptfuzz app` as a user starts and stops it: served on 127.0.0.1 within 30 s, stopped by
Ctrl-C with exit code 0 and no traceback; a taken port or a bad experiment is a clean error."""

from __future__ import annotations

import socket
import subprocess
import sys
import time
import urllib.request

import pytest

# slow: each test starts the app's server (Bokeh's import and a first run): tens of seconds on a loaded machine
pytestmark = pytest.mark.slow

pytest.importorskip("bokeh", reason="the app needs the 'app' extra: pip install 'adaptfuzz[app]'")
pytest.importorskip("tomli_w", reason="the app needs the 'app' extra: pip install 'adaptfuzz[app]'")


def test_serves_and_stops_cleanly_on_ctrl_c(app_factory):
    app = app_factory("paper")
    assert app.startup < 30.0
    with urllib.request.urlopen(app.url, timeout=10) as r:
        page = r.read().decode()
    assert "adaptfuzz app: paper" in page  # the document's title
    # the page's session runs the experiment; the server keeps serving
    time.sleep(1.0)
    with urllib.request.urlopen(app.url, timeout=10) as r:
        assert r.status == 200
    t0 = time.monotonic()
    code, out, err = app.stop()
    assert time.monotonic() - t0 < 5.0
    assert code in (0, 130), err
    assert "Traceback" not in err, err
    assert f"http://127.0.0.1:{app.port}/" in out and "stopped" in out


def test_listens_on_loopback_only(app_factory):
    app = app_factory("paper")
    host = socket.gethostbyname(socket.gethostname())
    if host.startswith("127."):
        return  # no other address to try on this machine
    with socket.socket() as s:
        s.settimeout(2)
        assert s.connect_ex((host, app.port)) != 0


def test_taken_port_and_bad_experiment_are_clean_errors(tmp_path, unused_port):
    port = unused_port()
    with socket.socket() as s:
        s.bind(("127.0.0.1", port))
        s.listen()
        r = subprocess.run([sys.executable, "-m", "adaptfuzz", "app", "paper", "--port", str(port), "--no-browser"],
                           capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert r.stderr.strip() == f"adaptfuzz: error: --port: 127.0.0.1:{port} is in use; choose another port with --port N"
    r = subprocess.run([sys.executable, "-m", "adaptfuzz", "app", str(tmp_path / "missing.toml"), "--no-browser"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "no packaged experiment or file named" in r.stderr and "Traceback" not in r.stderr


class _NoRuns:
    """An executor that fails the test if a run is submitted."""

    def submit(self, *args, **kwargs):
        raise AssertionError("a request that never showed its page started a run")


def test_a_request_costs_a_placeholder_and_a_page_past_the_cap_says_so():
    from bokeh.document import Document

    from adaptfuzz import Experiment
    from adaptfuzz.app.server import Pages
    views = {}
    pages = Pages(Experiment.load("paper"), _NoRuns(), views, cap=0)
    docs = [Document() for _ in range(50)]
    for doc in docs:                        # requests whose browser never shows the page
        pages.placeholder(doc)
    assert views == {} and all([r.name for r in d.roots] == ["placeholder"] for d in docs)
    assert docs[0].title == "adaptfuzz app: paper"
    pages.open(docs[0])                     # shown, but the cap (0 here) is reached
    assert [r.name for r in docs[0].roots] == ["busy"] and pages.refused == 1 and views == {}
    assert "The app serves 0 pages at once, its limit" in docs[0].roots[0].text
    pages.open(docs[0])                     # a second ready event of the same page changes nothing
    assert pages.refused == 1
