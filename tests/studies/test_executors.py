"""Studies on executors: the same rows bit for bit whatever the executor, the chunking and the workers;
progress through a callback; workers of another version refused."""

import multiprocessing
import sqlite3
import sys
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import simulation
from adaptfuzz.config import ConfigError
from adaptfuzz.studies import montecarlo

SHORT = {"simulation.t_end": 1.0, "metrics.steady_from": 0.5}
VARY = {"plant.mp": {"uniform": [0.05, 0.3]}, "disturbance.parts[0].amplitude": {"uniform": [0.0, 3.0]},
        "controller.gamma": {"choice": [1.0, 3000.0]}, "plant.friction.fc": {"normal": [0.01, 0.02]}}


def pool():
    """A process pool of fresh interpreters: a forked child would inherit the core's thread pool without its threads."""
    return ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn"))


def study(runs=24):
    base = adaptfuzz.Experiment.load("paper").with_overrides(SHORT)
    return montecarlo.load(base, study={"runs": runs, "seed": 7, "vary": VARY, "vary_theta0_seed": True})


def rows(path):
    with sqlite3.connect(path) as conn:
        return conn.execute("SELECT * FROM runs ORDER BY run").fetchall()


@pytest.fixture(scope="module")
def local_rows(tmp_path_factory):
    db = tmp_path_factory.mktemp("local") / "mc.db"
    montecarlo.run(study(), db, chunk=5)
    out = rows(db)
    assert len(out) == 24 and {r[-14] for r in out} >= {"ok"}
    return out


@pytest.mark.slow
def test_rows_are_the_same_on_a_process_pool_and_with_any_chunking(local_rows, tmp_path):
    statuses = {r[2 + len(VARY) + 1] for r in local_rows}
    assert {"ok", "diverged"} <= statuses or {"ok", "invalid"} <= statuses, statuses  # every path is exercised
    with pool() as executor:
        montecarlo.run(study(), tmp_path / "pool.db", chunk=3, executor=executor)
    assert rows(tmp_path / "pool.db") == local_rows
    with ThreadPoolExecutor(max_workers=3) as threads:
        montecarlo.run(study(), tmp_path / "threads.db", chunk=24, executor=threads)
    assert rows(tmp_path / "threads.db") == local_rows
    montecarlo.run(study(), tmp_path / "ones.db", chunk=1)
    assert rows(tmp_path / "ones.db") == local_rows


@pytest.mark.slow
def test_rows_are_the_same_through_dask(local_rows, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        montecarlo.run(study(), tmp_path / "dask.db", chunk=4, executor=client.get_executor())
    assert rows(tmp_path / "dask.db") == local_rows


@pytest.mark.slow
def test_resume_on_an_executor_completes_a_local_share(local_rows, tmp_path):
    db = tmp_path / "mixed.db"
    montecarlo.run(study(), db, indices=range(0, 24, 3))
    with pool() as executor:
        assert montecarlo.run(study(), db, chunk=4, executor=executor) == {"done": 8, "ran": 16, "todo": 0}
    assert rows(db) == local_rows


def test_simulate_many_on_an_executor_equals_simulate():
    base = adaptfuzz.Experiment.load("paper").with_overrides(SHORT)
    exps = [base.with_overrides({"controller.gamma": g}) for g in (1.0, 500.0, 3000.0)]
    seen = []
    with pool() as executor:
        got = adaptfuzz.simulate_many(exps, chunk=1, executor=executor, on_result=lambda i, r: seen.append(i))
    assert seen == [0, 1, 2]
    for exp, r in zip(exps, got):
        one = adaptfuzz.simulate(exp)
        assert r.status == one.status and r.metrics == one.metrics
        np.testing.assert_array_equal(r.x, one.x)
        np.testing.assert_array_equal(r.theta, one.theta)


def test_progress_callback_counts_runs_rate_time_left_and_failures(tmp_path):
    seen = []
    montecarlo.run(study(), tmp_path / "p.db", chunk=10, progress=seen.append)
    assert [s["done"] for s in seen] == [10, 20, 24] and [s["ran"] for s in seen] == [10, 20, 24]
    last = seen[-1]
    assert last["total"] == 24 and last["eta"] == pytest.approx(0.0) and last["rate"] > 0
    assert seen[0]["eta"] > 0
    assert last["failures"] == 24 - last["counts"].get("ok", 0) and sum(last["counts"].values()) == 24
    assert last["failures"] > 0
    again = []
    montecarlo.run(study(30), tmp_path / "p.db", chunk=10, progress=again.append)
    assert [(s["done"], s["ran"], s["total"]) for s in again] == [(30, 6, 30)]


def test_verdicts_are_counted_when_results_carry_one():
    tracker = montecarlo.Progress()
    tracker.start(3, 0, 3)
    tracker.update(1, [{"status": "ok", "verdict": "met"}, {"status": "diverged", "verdict": "failed"}])
    assert tracker.counts == {"invalid": 1, "ok": 1, "diverged": 1} and tracker.verdicts == {"met": 1, "failed": 1}
    assert tracker.info()["failures"] == 2


class _OtherVersion(ThreadPoolExecutor):
    """An executor whose tasks report another adaptfuzz version, as a stale worker would."""

    def submit(self, fn, *args, **kwargs):
        def stale():
            _, outs = fn(*args, **kwargs)
            return "0.0.0-stale", outs
        return super().submit(stale)


def test_a_worker_of_another_version_is_refused(tmp_path):
    with _OtherVersion(max_workers=1) as stale, pytest.raises(ConfigError, match=r"a worker runs adaptfuzz 0\.0\.0-stale, "
                                                                               r"this process .*same version"):
        montecarlo.run(study(), tmp_path / "v.db", chunk=8, executor=stale)
    assert rows(tmp_path / "v.db") == []


def test_chunk_defaults_and_errors():
    assert simulation.default_chunk() >= 16
    with pytest.raises(ValueError, match="chunk: must be >= 1, got 0"):
        adaptfuzz.simulate_many(["paper"], chunk=0)


@pytest.mark.slow
def test_scheduler_without_a_reachable_scheduler_names_it():
    pytest.importorskip("dask.distributed")
    from adaptfuzz.studies.executors import dask_executor

    with pytest.raises(ConfigError, match=r"--scheduler: cannot reach the Dask scheduler at tcp://127\.0\.0\.1:9"):
        with dask_executor("tcp://127.0.0.1:9"):
            pass


def test_scheduler_without_dask_names_the_extra(monkeypatch, tmp_path, capsys):
    from adaptfuzz.cli import main

    monkeypatch.setitem(sys.modules, "dask.distributed", None)   # as if the extra were not installed
    code = main(["montecarlo", "paper-montecarlo", "--runs", "2", "--scheduler", "tcp://127.0.0.1:9", "--quiet",
                 "--no-figures", "--db", str(tmp_path / "x.db")])
    assert code != 0
    assert "--scheduler: needs dask.distributed: pip install 'adaptfuzz[dask]'" in capsys.readouterr().err
