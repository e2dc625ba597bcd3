"""A study on a real Dask cluster on 127.0.0.1: a scheduler and two workers as separate processes (the
``dask scheduler`` and ``dask worker`` commands). A worker killed mid-study loses no row and doubles
none; a driver killed with SIGKILL resumes; workers without adaptfuzz or of another version are
refused before any run is sent."""

import os
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

distributed = pytest.importorskip("dask.distributed")

import adaptfuzz  # noqa: E402
from adaptfuzz.config import ConfigError  # noqa: E402
from adaptfuzz.studies import montecarlo  # noqa: E402
from adaptfuzz.studies.executors import dask_executor  # noqa: E402

pytestmark = pytest.mark.slow

# the `dask` command of this interpreter's installation (beside it in a virtual environment, else on PATH)
DASK = str(Path(sys.executable).with_name("dask")) if Path(sys.executable).with_name("dask").is_file() else shutil.which("dask")
if DASK is None:
    pytest.skip("the dask command is not installed (pip install 'adaptfuzz[dask]')", allow_module_level=True)
SHORT = {"simulation.t_end": 2.0, "metrics.steady_from": 1.0}
VARY = {"plant.mp": {"uniform": [0.05, 0.5]}, "disturbance.parts[0].amplitude": {"uniform": [0.0, 3.0]},
        "controller.gamma": {"choice": [1.0, 3000.0]}}
STUDY = """name = "cluster"
[montecarlo]
experiment = "paper"
seed = 5
vary_theta0_seed = true
[montecarlo.vary]
"plant.mp" = { uniform = [0.05, 0.5] }
"disturbance.parts[0].amplitude" = { uniform = [0.0, 3.0] }
"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Cluster:
    """A scheduler and workers started as processes, each stopped by its own process id."""

    def __init__(self, tmp: Path):
        self.tmp, self.procs, self.workers = tmp, [], []
        self.address = f"tcp://127.0.0.1:{free_port()}"
        self._start([DASK, "scheduler", "--host", "127.0.0.1", "--port", self.address.rsplit(":", 1)[1],
                     "--no-dashboard"], "scheduler")

    def _start(self, cmd, name, env=None):
        log = open(self.tmp / f"{name}-{len(self.procs)}.log", "w")
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=self.tmp)
        self.procs.append(p)
        return p

    def worker(self, pythonpath: Path | None = None):
        env = dict(os.environ)
        if pythonpath is not None:
            env["PYTHONPATH"] = str(pythonpath)
        p = self._start([DASK, "worker", self.address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                         "--host", "127.0.0.1"], "worker", env)
        self.workers.append(p)
        return p

    def wait_for_workers(self, n):
        with distributed.Client(self.address, timeout="30s") as client:
            client.wait_for_workers(n, timeout=60)

    def stop(self):
        for p in self.procs:
            if p.poll() is None:
                p.kill()
        for p in self.procs:
            p.wait(timeout=30)


@pytest.fixture
def cluster(tmp_path):
    c = Cluster(tmp_path)
    try:
        c.worker()
        c.worker()
        c.wait_for_workers(2)
        yield c
    finally:
        c.stop()


def study(runs):
    base = adaptfuzz.Experiment.load("paper").with_overrides(SHORT)
    return montecarlo.load(base, study={"runs": runs, "seed": 3, "vary": VARY, "vary_theta0_seed": True})


def rows(path):
    with sqlite3.connect(path) as conn:
        return conn.execute("SELECT * FROM runs ORDER BY run").fetchall()


def test_a_worker_killed_mid_study_loses_and_doubles_no_row(cluster, tmp_path):
    runs = 48
    montecarlo.run(study(runs), tmp_path / "local.db", chunk=3)
    killed = []

    def kill_after_the_first_chunk(info):
        if not killed:
            cluster.workers[0].send_signal(signal.SIGKILL)
            cluster.workers[0].wait(timeout=30)
            killed.append(info["done"])

    with dask_executor(cluster.address) as executor:
        assert montecarlo.run(study(runs), tmp_path / "dask.db", chunk=3, executor=executor,
                              progress=kill_after_the_first_chunk) == {"done": 0, "ran": runs, "todo": 0}
    assert killed and killed[0] < runs and cluster.workers[0].returncode == -signal.SIGKILL
    got = rows(tmp_path / "dask.db")
    assert [r[0] for r in got] == list(range(runs))
    assert got == rows(tmp_path / "local.db")


def test_a_killed_driver_resumes(cluster, tmp_path):
    (tmp_path / "study.toml").write_text(STUDY)
    cli = [sys.executable, "-m", "adaptfuzz", "montecarlo", str(tmp_path / "study.toml"), "--runs", "60", "--chunk", "2",
           "--set", "simulation.t_end=2", "--set", "metrics.steady_from=1", "--quiet", "--no-figures"]
    subprocess.run([*cli, "--db", str(tmp_path / "local.db"), "--out", str(tmp_path / "local")], check=True,
                   capture_output=True, timeout=120)
    db = tmp_path / "cluster.db"
    on_cluster = [*cli, "--db", str(db), "--out", str(tmp_path / "out"), "--scheduler", cluster.address]
    driver = subprocess.Popen(on_cluster, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 60
        committed = 0
        while time.monotonic() < deadline and driver.poll() is None:
            if db.is_file():
                try:
                    committed = len(rows(db))
                except sqlite3.OperationalError:   # the schema is being written
                    committed = 0
                if committed:
                    break
            time.sleep(0.02)
        driver.send_signal(signal.SIGKILL)
        driver.wait(timeout=30)
    finally:
        if driver.poll() is None:
            driver.kill()
    assert driver.returncode == -signal.SIGKILL, driver.stderr.read().decode()
    partial = rows(db)
    assert 0 < len(partial) < 60
    out = subprocess.run(on_cluster, check=True, capture_output=True, text=True, timeout=120)
    assert f"({len(partial)} already in" in out.stdout
    assert rows(db) == rows(tmp_path / "local.db")
    assert len(rows(db)) == 60


def test_workers_without_adaptfuzz_or_of_another_version_are_refused(tmp_path):
    other = tmp_path / "other" / "adaptfuzz"
    other.mkdir(parents=True)
    (other / "__init__.py").write_text('__version__ = "9.9.9"\n')
    (other / "version.py").write_text('__version__ = "9.9.9"\n')
    (other / "_core.py").write_text("")
    broken = tmp_path / "broken" / "adaptfuzz"
    broken.mkdir(parents=True)
    (broken / "__init__.py").write_text("")        # a source tree without the compiled core
    c = Cluster(tmp_path)
    try:
        c.worker(other.parent)
        c.worker(broken.parent)
        c.wait_for_workers(2)
        with pytest.raises(ConfigError) as info:
            with dask_executor(c.address):
                pass
        msg = str(info.value)
        assert msg.startswith(f"--scheduler: workers must run adaptfuzz {adaptfuzz.__version__} like this process: ")
        assert ": 9.9.9" in msg
        assert "cannot import adaptfuzz (ModuleNotFoundError: No module named 'adaptfuzz._core')" in msg
        out = subprocess.run([sys.executable, "-m", "adaptfuzz", "montecarlo", "paper-montecarlo", "--runs", "2",
                              "--scheduler", c.address, "--db", str(tmp_path / "x.db"), "--quiet", "--no-figures"],
                             capture_output=True, text=True, timeout=120)
        assert out.returncode != 0 and "workers must run adaptfuzz" in out.stderr and "Traceback" not in out.stderr
        assert not (tmp_path / "x.db").exists() or rows(tmp_path / "x.db") == []
    finally:
        c.stop()


def test_tune_on_the_cluster_equals_tune_here(cluster, tmp_path):
    pytest.importorskip("cmaes", reason="tuning needs the cmaes package (the tune extra)")
    from test_tune import budget_for, candidates, scenarios, small_study

    study = small_study(tmp_path, training=3, held_out=2, population=4)
    cli = [sys.executable, "-m", "adaptfuzz", "tune", str(study), "--budget", str(budget_for(2, n=3, population=4)),
           "--quiet"]
    subprocess.run([*cli, "--out", str(tmp_path / "here")], check=True, capture_output=True, timeout=300)
    out = subprocess.run([*cli, "--out", str(tmp_path / "there"), "--scheduler", cluster.address], capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    here, there = tmp_path / "here" / "tune.db", tmp_path / "there" / "tune.db"
    assert candidates(there) == candidates(here) and scenarios(there) == scenarios(here)
    assert len(scenarios(here)) >= 3 * 4
