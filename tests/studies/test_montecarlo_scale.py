"""Monte Carlo at any number of runs: indices streamed (memory does not grow with --runs),
summaries from the database equal to those of the rows, verdict counts; interruption by a full
disk, a read-only database or Ctrl-C keeps what was committed, says so, and resumes exactly."""

from __future__ import annotations

import sqlite3
import tracemalloc

import pytest

from adaptfuzz.cli import main
from adaptfuzz.studies import montecarlo as mcm

SHORT = ["simulation.t_end=0.2", "metrics.steady_from=0.1"]


def study(runs=12):
    return mcm.load("paper-montecarlo", overrides=SHORT, runs=runs)


def test_a_trillion_runs_start_at_once_in_bounded_memory(tmp_path):
    mc = study(runs=10 ** 12)
    tracemalloc.start()
    info = mcm.run(mc, tmp_path / "big.db", max_runs=8, chunk=4)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert info == {"done": 0, "ran": 8, "todo": 10 ** 12 - 8}
    assert peak < 50e6, f"peak {peak / 1e6:.1f} MB"
    info = mcm.run(mc, tmp_path / "big.db", max_runs=4, chunk=4)
    assert info == {"done": 8, "ran": 4, "todo": 10 ** 12 - 12}
    assert [r["run"] for r in mcm.read_rows(tmp_path / "big.db")[1]] == list(range(12))


def test_summary_from_the_database_equals_the_summary_of_the_rows(tmp_path):
    mc = study(runs=30)
    mcm.run(mc, tmp_path / "s.db", chunk=7)
    rows = mcm.read_rows(tmp_path / "s.db")[1]
    criteria = mc.base.built.criteria
    a, b = mcm.summarize(rows, criteria=criteria), mcm.summarize_db(tmp_path / "s.db")
    assert a == b and a["criteria"] == criteria
    assert a["verdicts"]["pass"] + a["verdicts"]["fail"] == 30
    tight = {"rms_e1_steady": sorted(r["rms_e1_steady"] for r in rows)[9]}
    assert mcm.summarize_db(tmp_path / "s.db", criteria=tight)["verdicts"] == {"pass": 10, "fail": 20}
    assert mcm.summarize(rows, criteria=tight)["verdicts"] == {"pass": 10, "fail": 20}


def test_a_database_that_cannot_be_written_says_how_many_runs_are_saved(tmp_path, monkeypatch):
    mc = study(runs=12)
    db = tmp_path / "f.db"
    mcm.run(mc, db, max_runs=4, chunk=4)
    real = sqlite3.Connection.executemany
    calls = {"n": 0}

    class Full(sqlite3.Connection):
        def executemany(self, *a, **k):
            calls["n"] += 1
            if calls["n"] >= 2:
                raise sqlite3.OperationalError("database or disk is full")
            return real(self, *a, **k)

    connect = sqlite3.connect
    monkeypatch.setattr(sqlite3, "connect", lambda *a, **k: connect(*a, factory=Full, **k))
    with pytest.raises(mcm.StudyInterrupted) as exc:
        mcm.run(mc, db, chunk=4)
    assert exc.value.saved == 8 and "8 of 12 runs are saved" in str(exc.value) and "run the same command again" in str(exc.value)
    monkeypatch.undo()
    mcm.run(mc, db, chunk=4)
    one = tmp_path / "one.db"
    mcm.run(mc, one, chunk=12)
    assert mcm.read_rows(db)[1] == mcm.read_rows(one)[1]


def test_a_read_only_database_is_refused_with_the_count(tmp_path, monkeypatch):
    mc = study(runs=6)
    db = tmp_path / "ro.db"
    mcm.run(mc, db, max_runs=3)
    # a read-only connection (file permissions do not stop root, who runs CI)
    connect = sqlite3.connect
    monkeypatch.setattr(sqlite3, "connect", lambda *a, **k: connect(f"file:{db}?mode=ro", uri=True))
    with pytest.raises(mcm.StudyInterrupted, match="cannot write to the database .*; 3 of 6 runs are saved in"):
        mcm.run(mc, db)


def test_ctrl_c_on_the_command_line_says_how_many_runs_are_saved_and_resumes(tmp_path, monkeypatch, capsys):
    from adaptfuzz import simulation

    real = simulation.run_chunk
    calls = {"n": 0}

    def interrupted(*a, **k):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(simulation, "run_chunk", interrupted)
    args = ["montecarlo", "paper-montecarlo", "--runs", "12", "--chunk", "4", "--quiet", "--no-figures",
            "--out", str(tmp_path), *sum((["--set", s] for s in SHORT), [])]
    assert main(args) == 130
    assert "interrupted: 8 of 12 runs are saved in" in capsys.readouterr().err
    monkeypatch.undo()
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "ran 4 runs" in out and "(8 already in" in out and "verdict: " in out


def test_cli_database_paths_are_named(tmp_path, capsys):
    (tmp_path / "file").write_text("")
    assert main(["montecarlo", "paper-montecarlo", "--db", str(tmp_path / "file" / "x.db"), "--quiet"]) == 2
    assert f"--db: {tmp_path / 'file'} is a file, not a folder" in capsys.readouterr().err
    assert main(["montecarlo", "paper-montecarlo", "--db", str(tmp_path), "--quiet"]) == 2
    assert f"--db: {tmp_path} is a folder" in capsys.readouterr().err
