"""A command imports what it uses: ``run --no-figures`` never imports matplotlib, and ``run`` draws
its figures in forked processes, so that the command's own process does not import it either."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from adaptfuzz.cli.common import MARKER
from adaptfuzz.cli.run import write_csv

#: Runs the command line in a fresh interpreter and prints the heavy packages it imported.
PROBE = """
import json, sys
from adaptfuzz.cli import main
code = main(sys.argv[1:])
print(json.dumps({"code": code, "imported": sorted(m for m in ("matplotlib", "adaptfuzz.plotting.experiment", "adaptfuzz.studies.tune",
                                                             "adaptfuzz.analysis.excitation") if m in sys.modules)}))
"""


def _probe(*args, env=None):
    done = subprocess.run([sys.executable, "-c", PROBE, *args], capture_output=True, text=True, timeout=300,
                          env={**os.environ, **(env or {})})
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_run_without_figures_does_not_import_matplotlib(tmp_path):
    got = _probe("run", "paper", "--no-figures", "--out", str(tmp_path))
    assert got == {"code": 0, "imported": []}
    assert sorted(p.name for p in tmp_path.iterdir()) == [MARKER, "metrics.json", "trajectory.csv"]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="figures are drawn in forked processes on Linux only")
def test_run_draws_its_figures_in_other_processes(tmp_path):
    got = _probe("run", "paper", "--out", str(tmp_path), env={"ADAPTFUZZ_FIGURE_PROCESSES": "2"})
    assert got == {"code": 0, "imported": []}
    assert {"fig6.png", "membership.png", "friction.png", "theta.png", "lyapunov.png"} <= {p.name for p in tmp_path.iterdir()}


def test_a_bad_number_of_figure_processes_is_one_line(tmp_path):
    done = subprocess.run([sys.executable, "-m", "adaptfuzz", "run", "paper", "--out", str(tmp_path)], capture_output=True,
                          text=True, timeout=300, env={**os.environ, "ADAPTFUZZ_FIGURE_PROCESSES": "0"})
    assert done.returncode == 2
    assert done.stderr == "adaptfuzz: error: ADAPTFUZZ_FIGURE_PROCESSES: must be a whole number >= 1, got '0'\n"


def test_the_trajectory_is_written_as_numpy_writes_it(tmp_path):
    rng = np.random.default_rng(5)
    data = rng.standard_normal((9_000, 7)) * 10.0 ** rng.integers(-300, 300, (9_000, 7))
    data[::97, 1] = np.nan
    data[5, :] = [np.inf, -np.inf, -0.0, 0.0, 1e-320, 123456789.0, -1.5]
    header = [f"c{j}" for j in range(7)]
    write_csv(tmp_path / "a.csv", data, header, rows=1000)
    np.savetxt(tmp_path / "b.csv", data, delimiter=",", header=",".join(header), comments="", fmt="%.9g")
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()


#: Runs the command line in a fresh interpreter and prints what was imported when the figure processes started.
EARLY = """
import json, sys
from adaptfuzz.plotting import parallel
seen = []
start = parallel.FigureProcesses.__init__
def record(self, *args, **kwargs):
    seen.append(sorted(m for m in ("numpy", "scipy", "matplotlib", "adaptfuzz.cli.run", "adaptfuzz.cli.montecarlo") if m in sys.modules))
    start(self, *args, **kwargs)
parallel.FigureProcesses.__init__ = record
from adaptfuzz.cli import main
code = main(sys.argv[1:])
print(json.dumps({"code": code, "seen": seen}))
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="figures are drawn in forked processes on Linux only")
def test_run_starts_its_figure_processes_before_importing_numpy_or_the_command(tmp_path):
    done = subprocess.run([sys.executable, "-c", EARLY, "run", "paper", "--out", str(tmp_path)], capture_output=True,
                          text=True, timeout=300, env={**os.environ, "ADAPTFUZZ_FIGURE_PROCESSES": "2"})
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout.strip().splitlines()[-1]) == {"code": 0, "seen": [[]]}
    assert {"fig6.png", "membership.png", "friction.png", "theta.png", "lyapunov.png"} <= {p.name for p in tmp_path.iterdir()}


def test_an_abbreviated_no_figures_ends_the_processes_started_ahead(tmp_path):
    done = subprocess.run([sys.executable, "-c", EARLY, "run", "paper", "--no-fig", "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=300, env={**os.environ, "ADAPTFUZZ_FIGURE_PROCESSES": "2"})
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout.strip().splitlines()[-1]) == {"code": 0, "seen": [[]]}
    assert sorted(p.name for p in tmp_path.iterdir()) == [MARKER, "metrics.json", "trajectory.csv"]
