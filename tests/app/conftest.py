"""Fixtures of the app's tests: the app as a subprocess on a free port."""

from __future__ import annotations

import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

import pytest


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# The deadline only bounds a hung server: on 2 cores shared with other builds (load average 15) the app's start,
# Bokeh's import and the first run, took over 30 s.
def wait_http(url: str, proc: subprocess.Popen, timeout: float = 180.0) -> float:
    """Seconds until ``url`` answers 200; fails if the process ends or the time runs out."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if proc.poll() is not None:
            raise AssertionError(f"the app exited with {proc.returncode}: {proc.stderr.read()}")
        try:
            with urllib.request.urlopen(url, timeout=5) as r:
                if r.status == 200:
                    return time.monotonic() - t0
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            time.sleep(0.2)
    raise AssertionError(f"{url} did not answer within {timeout} s")


class App:
    def __init__(self, experiment: str, cwd):
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}/"
        self.proc = subprocess.Popen([sys.executable, "-m", "adaptfuzz", "app", experiment, "--port", str(self.port),
                                      "--no-browser"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=cwd)
        self.startup = wait_http(self.url, self.proc)

    def stop(self, timeout: float = 10.0) -> tuple[int, str, str]:
        """Ctrl-C, as a terminal sends it; returns (exit code, stdout, stderr)."""
        if self.proc.poll() is None:
            self.proc.send_signal(subprocess.signal.SIGINT)
        try:
            out, err = self.proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            out, err = self.proc.communicate()
            raise AssertionError(f"the app did not stop within {timeout} s of SIGINT: {err}")
        return self.proc.returncode, out, err


@pytest.fixture
def unused_port():
    return free_port


@pytest.fixture
def app_factory(tmp_path):
    apps = []

    def start(experiment: str = "paper") -> App:
        app = App(experiment, tmp_path)
        apps.append(app)
        return app

    yield start
    for a in apps:
        if a.proc.poll() is None:
            a.proc.kill()
            a.proc.communicate()
