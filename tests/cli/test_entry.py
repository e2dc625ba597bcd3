"""The command itself (`adaptfuzz.cli.entry`): BLAS on one thread unless the environment says
otherwise, and ``run`` ending its process at once without losing output, files or status."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import adaptfuzz.cli as cli


def _entry(monkeypatch, argv):
    """`cli.entry` on ``argv`` with `main` replaced: the environment main saw, and the exit status."""
    seen = {}

    def fake_main():
        seen.update({k: os.environ.get(k) for k in cli.BLAS_THREADS})
        return 3

    monkeypatch.setattr(cli, "main", fake_main)
    monkeypatch.setattr(sys, "argv", ["adaptfuzz", *argv])
    with pytest.raises(SystemExit) as stop:
        cli.entry()
    return seen, stop.value.code


def test_blas_gets_one_thread_when_the_environment_names_none(monkeypatch):
    for name in cli.BLAS_THREADS:
        monkeypatch.delenv(name, raising=False)
    seen, code = _entry(monkeypatch, ["config", "show", "paper"])
    assert seen["OPENBLAS_NUM_THREADS"] == "1" and code == 3


@pytest.mark.parametrize("name", ["OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"])
def test_a_number_of_blas_threads_in_the_environment_is_kept(monkeypatch, name):
    for other in cli.BLAS_THREADS:
        monkeypatch.delenv(other, raising=False)
    monkeypatch.setenv(name, "2")
    seen, _ = _entry(monkeypatch, ["config", "show", "paper"])
    assert seen[name] == "2"
    assert all(seen[other] is None for other in cli.BLAS_THREADS if other != name)


def _command(*args, **kwargs):
    return subprocess.run([sys.executable, "-m", "adaptfuzz", *args], capture_output=True, text=True, timeout=300,
                          **kwargs)


def test_run_ends_at_once_with_its_output_files_and_status(tmp_path):
    """The process that ends without tearing down the interpreter has said and written everything,
    with the same numbers as the command run inside this process (BLAS threads and all)."""
    done = _command("run", "paper", "--out", str(tmp_path / "cmd"))
    assert done.returncode == 0, done.stderr
    assert "verdict pass" in done.stdout and done.stdout.rstrip().endswith(str(tmp_path / "cmd" / "lyapunov.png"))
    assert cli.main(["run", "paper", "--no-figures", "--out", str(tmp_path / "here")]) == 0
    for name in ("metrics.json", "trajectory.csv"):
        assert (tmp_path / "cmd" / name).read_bytes() == (tmp_path / "here" / name).read_bytes(), name
    json.loads((tmp_path / "cmd" / "metrics.json").read_text())
    from PIL import Image

    pngs = sorted(p.name for p in (tmp_path / "cmd").glob("*.png"))
    assert pngs == ["fig6.png", "friction.png", "lyapunov.png", "membership.png", "theta.png"]
    for name in pngs:
        with Image.open(tmp_path / "cmd" / name) as im:
            im.load()   # the whole file is there: a truncated PNG fails here


def test_a_failing_run_keeps_its_status_and_message(tmp_path):
    done = _command("run", str(tmp_path / "missing.toml"), "--no-figures")
    assert done.returncode == 2
    assert done.stderr.startswith("adaptfuzz: error:") and "missing.toml" in done.stderr


def test_run_into_a_closed_pipe_says_so_once(tmp_path):
    """Output read by a consumer that has gone (``| head -0``): one line on stderr, status 2, the
    files written, and no second complaint when the process ends."""
    proc = subprocess.Popen([sys.executable, "-m", "adaptfuzz", "run", "paper", "--no-figures", "--out", str(tmp_path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 2 and err.decode() == "adaptfuzz: error: Broken pipe\n"
    assert (tmp_path / "metrics.json").exists() and (tmp_path / "trajectory.csv").exists()
