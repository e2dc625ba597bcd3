"""A run's figures drawn side by side by forked processes are the files drawn in one process, byte
for byte and in the same order; a failure in a drawing process reaches the caller as the same
exception, and a drawing process that dies is an error, not a hang."""

from __future__ import annotations

import os
import signal
import sys

import pytest

from adaptfuzz import simulate
from adaptfuzz.errors import ConfigError
from adaptfuzz.plotting import parallel
from adaptfuzz.plotting.experiment import write_run
from adaptfuzz.plotting.parallel import FigureProcesses, default_processes

forks = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="figures are drawn in forked processes on Linux only")


@pytest.fixture(scope="module")
def paper():
    return simulate("paper")


@pytest.mark.slow
@forks
@pytest.mark.parametrize("processes", [2, 3])
def test_side_by_side_the_files_are_those_of_one_process(paper, tmp_path, processes):
    (tmp_path / "serial").mkdir()
    (tmp_path / "side").mkdir()
    serial = write_run(paper, tmp_path / "serial")
    with FigureProcesses(processes) as drawing:
        assert drawing._process is not None and drawing._process.is_alive()
        drawing.submit(paper, tmp_path / "side")
        files = drawing.wait()
    assert [p.name for p in files] == [p.name for p in serial]
    for a, b in zip(serial, files):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_one_process_draws_in_the_caller(paper, tmp_path):
    with FigureProcesses(1) as drawing:
        assert drawing._process is None
        drawing.submit(paper, tmp_path)
        files = drawing.wait()
    assert [p.name for p in files][:2] == ["fig6.png", "membership.png"] and all(p.stat().st_size > 1000 for p in files)


@forks
def test_a_failed_drawing_raises_its_exception_in_the_caller(paper, tmp_path):
    with FigureProcesses(2) as drawing:
        drawing.submit(paper, tmp_path / "missing")     # no such folder: the first figure cannot be written
        with pytest.raises(FileNotFoundError):
            drawing.wait()


@forks
def test_a_killed_drawing_process_is_an_error(paper, tmp_path):
    with FigureProcesses(2) as drawing:
        os.kill(drawing._process.pid, signal.SIGKILL)
        drawing.submit(paper, tmp_path)
        with pytest.raises(ChildProcessError, match="ended with status -9"):
            drawing.wait()


@forks
def test_closing_without_a_run_ends_the_process():
    drawing = FigureProcesses(2)
    process = drawing._process
    drawing.close()
    assert not process.is_alive() and process.exitcode is not None


@pytest.mark.parametrize("value, expected", [("1", 1), ("3", 3), (" 2 ", 2)])
def test_the_environment_sets_the_processes(monkeypatch, value, expected):
    monkeypatch.setenv("ADAPTFUZZ_FIGURE_PROCESSES", value)
    assert default_processes() == expected


@pytest.mark.parametrize("value", ["0", "-1", "two", "1.5"])
def test_a_bad_number_of_processes_names_the_variable(monkeypatch, value):
    monkeypatch.setenv("ADAPTFUZZ_FIGURE_PROCESSES", value)
    with pytest.raises(ConfigError, match=f"ADAPTFUZZ_FIGURE_PROCESSES: must be a whole number >= 1, got '{value}'"):
        default_processes()


@pytest.mark.skipif(not hasattr(os, "sched_getaffinity"), reason="the usable cores are known on Linux")
@pytest.mark.parametrize("cores, load, expected", [(2, 0.0, 2), (2, 0.4, 2), (2, 1.0, 2), (2, 1.4, 2), (2, 1.6, 2),
                                                   (2, 9.0, 2), (6, 0.0, 4), (6, 3.6, 3), (6, 5.0, 2),
                                                   (6, 5.6, 2), (6, 12.0, 2), (1, 0.0, 1), (1, 3.0, 1)])
def test_without_the_variable_the_idle_cores_draw(monkeypatch, cores, load, expected):
    monkeypatch.delenv("ADAPTFUZZ_FIGURE_PROCESSES", raising=False)
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: set(range(cores)))
    monkeypatch.setattr(os, "getloadavg", lambda: (load, 0.0, 0.0))
    assert parallel.MAX_PROCESSES == 4 and default_processes() == expected
