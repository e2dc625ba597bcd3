"""Tuning studies: parameter scales, aggregates, the search's reproducibility and resume (Ctrl-C and
kill -9), the outputs (tuned.toml reproduces the tuned metrics), the packaged paper-literal study at a
small budget, and the errors naming their key."""

import json
import math
import os
import signal
import sqlite3
import subprocess
import sys
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor
from importlib import resources

import numpy as np
import pytest

pytest.importorskip("cmaes", reason="tuning needs the cmaes package (the tune extra)")

import adaptfuzz
from adaptfuzz.cli import main
from adaptfuzz.config import ConfigError, packaged_experiments
from adaptfuzz.studies import tune as T


def packaged_table() -> dict:
    text = resources.files("adaptfuzz").joinpath("experiments", "studies", "paper-literal-tune.toml").read_text()
    return tomllib.loads(text)


def small_study(tmp_path, *, training=5, held_out=8, population=6, **extra):
    """The packaged paper-literal study with fewer scenarios and a smaller population (a fast check)."""
    cfg = packaged_table()
    cfg["tune"]["scenarios"].update(training=training, held_out=held_out)
    cfg["tune"].update(population=population, **extra)
    cfg["name"] = "small-tune"
    path = tmp_path / "small-tune.toml"
    path.write_text(T.dumps_toml(cfg))
    return path


def budget_for(generations, *, n=6, population=6):
    return 2 * n + generations * population * n       # the start and the reference, then the generations


def candidates(db):
    with sqlite3.connect(db) as conn:
        return conn.execute("SELECT * FROM candidates ORDER BY id").fetchall()


def scenarios(db):
    with sqlite3.connect(db) as conn:
        return conn.execute('SELECT * FROM scenarios ORDER BY candidate, "set", scenario').fetchall()


# ---------------------------------------------------------------- parts

def test_scales_map_the_unit_box_onto_the_bounds():
    lin = T.Parameter("a", 2.0, 6.0, "linear", 3.0)
    log = T.Parameter("b", 1e-2, 1e2, "log", 1.0)
    ints = T.Parameter("c", 3, 7, "integer", 5)
    assert (lin.value(0), lin.value(0.5), lin.value(1)) == (2.0, 4.0, 6.0)
    assert log.value(0) == pytest.approx(1e-2, rel=1e-12) and log.value(0.5) == pytest.approx(1.0, rel=1e-12)
    assert log.value(1) == pytest.approx(1e2, rel=1e-12)
    for p, v in ((lin, 3.7), (log, 0.37)):
        assert p.value(p.unit(v)) == pytest.approx(v, rel=1e-12)
    # five integers, equal cells of width 1/5, each start at its cell's centre
    xs = np.linspace(0, 1, 1001)
    counts = {k: sum(ints.value(x) == k for x in xs) for k in range(3, 8)}
    assert set(counts) == {3, 4, 5, 6, 7} and max(counts.values()) - min(counts.values()) <= 2
    assert all(ints.value(ints.unit(k)) == k for k in range(3, 8))
    assert lin.value(-0.5) == 2.0 and lin.value(1.5) == 6.0


def test_aggregates():
    v = [4.0, 1.0, 3.0, 2.0, 5.0]
    assert T.aggregate(v, "mean") == 3.0 and T.aggregate(v, "median") == 3.0
    assert T.aggregate(v, "worst") == 5.0 and T.aggregate(v, "best") == 1.0
    assert T.aggregate(v, "quantile", 0.95) == pytest.approx(np.quantile(v, 0.95), rel=0, abs=1e-15)
    assert T.aggregate(v, "quantile", 0.25) == 2.0
    assert T.aggregate([1.0, math.inf], "worst") == math.inf and T.aggregate([1.0, 2.0, math.inf], "quantile", 0.99) == math.inf
    assert T.aggregate([1.0, 2.0, math.inf], "quantile", 0.25) == 1.5


@pytest.mark.parametrize("name", packaged_experiments())
def test_toml_writer_reads_back_to_the_same_configuration(name):
    cfg = adaptfuzz.Experiment.load(name).config
    assert tomllib.loads(T.dumps_toml(cfg)) == cfg
    odd = {"a": 0.1 + 0.2, "b": [1, 2.5, "pi/6"], "c": {"d e": True, "x": [[1.0, 2.0]]}, "t": [{"k": 1}, {"k": 2, "s": {"z": -0.0}}],
           "n": math.inf}
    assert tomllib.loads(T.dumps_toml(odd)) == odd


def test_feasible_candidates_rank_before_infeasible_ones_by_violation(tmp_path):
    tn = T.load(small_study(tmp_path))
    ok = {"status": "ok", "diverged_at": None, "reason": "", **{k: 1.0 for k in adaptfuzz.metrics.KEYS}}
    bad = {**ok, "status": "diverged", "rms_e1_steady": math.inf}
    limits = [(2.0, None)]
    a = T.assess(tn, [ok] * 4, limits)
    assert a["feasible"] and a["value"] == a["objective"] == 1.0 and a["violation"] == 0
    big_u = T.assess(tn, [ok] * 3 + [{**ok, "max_abs_u": 3.0}], limits)      # worst |u| 3 > 2: 50 % over
    assert not big_u["feasible"] and big_u["violation"] == pytest.approx(0.5) and big_u["value"] == T.PENALTY * 1.5
    fell = T.assess(tn, [ok] * 3 + [bad], limits)                             # one of four scenarios diverged
    assert not fell["feasible"] and fell["violation"] == pytest.approx(0.25)
    assert a["value"] < fell["value"] < big_u["value"]


# ---------------------------------------------------------------- the search

@pytest.mark.slow
def test_same_seed_same_search_other_seed_differs_and_executor_agrees(tmp_path):
    study = small_study(tmp_path)
    b = budget_for(2)
    r1 = T.run(T.load(study, budget=b), tmp_path / "a.db")
    with ThreadPoolExecutor(2) as ex:
        r2 = T.run(T.load(study, budget=b), tmp_path / "b.db", executor=ex)
    T.run(T.load(study, budget=b, seed=7), tmp_path / "c.db")
    assert r1.evaluations == b and r1.generations == 2
    assert candidates(tmp_path / "a.db") == candidates(tmp_path / "b.db")
    assert scenarios(tmp_path / "a.db") == scenarios(tmp_path / "b.db")
    assert [c[4] for c in candidates(tmp_path / "a.db")][2:] != [c[4] for c in candidates(tmp_path / "c.db")][2:]
    # a scenario row is what simulate() gives for that candidate and draw
    tn = T.load(study, budget=b)
    c = r1.candidates[5]
    exp = adaptfuzz.Experiment(tn.configs(tn.start, c["params"], "train")[3])
    one = adaptfuzz.simulate(exp)
    with sqlite3.connect(tmp_path / "a.db") as conn:
        u, = conn.execute('SELECT max_abs_u FROM scenarios WHERE candidate = ? AND "set" = \'train\' AND scenario = 3',
                          (c["id"],)).fetchone()
    assert u == one.metrics["max_abs_u"]


@pytest.mark.slow
def test_ctrl_c_then_the_same_call_resumes_to_the_same_result(tmp_path):
    study = small_study(tmp_path)
    b = budget_for(4)
    whole = T.run(T.load(study, budget=b), tmp_path / "whole.db")
    seen = []

    def stop(info):
        seen.append(info)
        if info["generation"] == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        T.run(T.load(study, budget=b), tmp_path / "cut.db", progress=stop)
    assert {c[1] for c in candidates(tmp_path / "cut.db")} == {0, 1, 2}      # two generations committed
    again = T.run(T.load(study, budget=b), tmp_path / "cut.db")
    assert candidates(tmp_path / "cut.db") == candidates(tmp_path / "whole.db")
    assert again.best["params"] == whole.best["params"] and again.evaluations == whole.evaluations
    # a finished search re-run does nothing; a larger budget continues it as one run would
    assert T.run(T.load(study, budget=b), tmp_path / "cut.db").best["params"] == whole.best["params"]
    T.run(T.load(study, budget=budget_for(5)), tmp_path / "cut.db")
    T.run(T.load(study, budget=budget_for(5)), tmp_path / "five.db")
    assert candidates(tmp_path / "cut.db") == candidates(tmp_path / "five.db")
    # progress reports generation, evaluations, best so far and time left
    assert [i["generation"] for i in seen] == [1, 2]
    assert seen[0]["evaluations"] == budget_for(1) and seen[0]["budget"] == b and seen[0]["time_left"] > 0
    assert {"best", "feasible", "elapsed", "restart"} <= set(seen[0])


@pytest.mark.slow
def test_kill_9_then_the_same_command_resumes_to_the_same_result(tmp_path):
    study = small_study(tmp_path)
    b = budget_for(5)
    cmd = [sys.executable, "-m", "adaptfuzz", "tune", str(study), "--budget", str(b), "--quiet"]
    assert main(["tune", str(study), "--budget", str(b), "--out", str(tmp_path / "whole"), "--quiet"]) == 0
    proc = subprocess.Popen(cmd + ["--out", str(tmp_path / "cut")], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    db = tmp_path / "cut" / "tune.db"
    deadline = time.monotonic() + 120
    gens = 0
    while time.monotonic() < deadline and proc.poll() is None:
        if db.is_file():
            try:
                with sqlite3.connect(db) as conn:
                    gens = conn.execute("SELECT COALESCE(MAX(generation), 0) FROM candidates").fetchone()[0]
            except sqlite3.OperationalError:
                gens = 0
            if gens >= 2:
                break
        time.sleep(0.02)
    assert proc.poll() is None, "the search ended before it could be killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert 2 <= max(c[1] for c in candidates(db)) < 5
    r = subprocess.run(cmd + ["--out", str(tmp_path / "cut")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert candidates(db) == candidates(tmp_path / "whole" / "tune.db")
    assert scenarios(db) == scenarios(tmp_path / "whole" / "tune.db")
    assert (tmp_path / "cut" / "tuned.toml").read_text() == (tmp_path / "whole" / "tuned.toml").read_text()


# ---------------------------------------------------------------- the packaged paper-literal study, small budget

@pytest.mark.slow
def test_paper_literal_tune_improves_on_its_start_and_tuned_toml_reproduces_it(tmp_path, capsys):
    study = small_study(tmp_path)
    out = tmp_path / "out"
    b = budget_for(6)
    assert main(["tune", "paper", "--study", str(study), "--budget", str(b), "--out", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "tune.db" in text and "| tuned |" in text
    s = json.loads((out / "summary.json").read_text())
    assert s["evaluations"] == b and s["parameters"]["controller.design.q[0]"]["start"] == 1.0
    start, tuned = s["start"]["training"], s["tuned"]["training"]
    assert not start["feasible"]                     # Q = I lets the pendulum fall in a heavy draw: infeasible
    assert tuned["feasible"] and tuned["objective"] < 0.1 * start["objective"]
    ref_u = s["reference"]["training"]["constraints"]["worst max_abs_u"]
    assert tuned["constraints"]["worst max_abs_u"] <= ref_u
    held = s["held_out"]
    assert held["tuned"]["held"] == 1.0 and held["tuned"]["success_rate"] > held["start"]["success_rate"]
    assert held["start"]["held"] < 1 and held["start"]["95 % quantile of rms_e1_steady"] is None   # inf: the start falls
    assert held["tuned"]["95 % quantile of rms_e1_steady"] < 0.01
    for f in ("tuned.toml", "tune-convergence.png", "tune-heldout.png", "tune-heldout.md"):
        assert (out / f).is_file()
    assert "| start |" in (out / "tune-heldout.md").read_text()
    # tuned.toml is a complete experiment: `adaptfuzz run` accepts it, and it reproduces the tuned nominal scenario
    assert main(["run", str(out / "tuned.toml"), "--out", str(tmp_path / "run"), "--no-figures"]) == 0
    capsys.readouterr()
    m = json.loads((tmp_path / "run" / "metrics.json").read_text())["metrics"]
    with sqlite3.connect(out / "tune.db") as conn:
        row = conn.execute('SELECT rms_e1_steady, max_abs_u FROM scenarios WHERE candidate = ? AND "set" = \'train\' '
                           'AND scenario = 0', (s["tuned"]["candidate"],)).fetchone()
    assert (m["rms_e1_steady"], m["max_abs_u"]) == row
    cfg = tomllib.loads((out / "tuned.toml").read_text())
    assert cfg["controller"]["design"]["q"][0] == s["tuned"]["params"]["controller.design.q[0]"]
    assert "tune" not in cfg
    # and the Monte Carlo study runs on it as on any experiment
    assert main(["montecarlo", str(out / "tuned.toml"), "--study", "paper-montecarlo", "--runs", "2", "--seed", "5",
                 "--out", str(tmp_path / "mc"), "--no-figures", "--quiet"]) == 0


def test_the_api_without_a_folder(tmp_path):
    res = adaptfuzz.tune(str(small_study(tmp_path, held_out=0)), budget=budget_for(1))
    assert res.db is None and res.generations == 1 and res.held_out == {}
    assert res.experiment.config["controller"]["gamma"] == res.values["controller.gamma"]


def test_packaged_study_loads():
    tn = T.load("paper-literal-tune")
    assert tn.keys == ["controller.gamma", "controller.design.q[0]", "controller.fuzzy.spans[0]", "controller.fuzzy.spans[1]"]
    assert tn.start.config["controller"]["design"]["q"] == [1.0, 1.0] and tn.reference.name == "paper"
    assert tn.n_training == 32 and tn.held_out == 64
    from adaptfuzz.studies import montecarlo

    assert tn.scenarios.draw(3) == montecarlo.load("paper-montecarlo").draw(3)   # the Monte Carlo draws


# ---------------------------------------------------------------- errors

def tbl(**changes):
    t = json.loads(json.dumps(packaged_table()["tune"]))
    t.pop("experiment")
    for k, v in changes.items():
        node = t
        *path, last = k.split("/")
        for p in path:
            node = node[p]
        if v is None:
            node.pop(last)
        else:
            node[last] = v
    return t


@pytest.mark.parametrize("changes, message", [
    ({"budgett": 3}, r"tune\.budgett: unknown key; did you mean 'budget'\?"),
    ({"parameters/controller.gamma": {"bounds": [1, 10], "scale": "lg"}}, r"tune\.parameters\.controller\.gamma\.scale: must be one of linear, log, integer"),
    ({"parameters/controller.gamma": {"bounds": [0, 10], "scale": "log"}}, r"a log scale needs low > 0"),
    ({"parameters/controller.gamma": {"bounds": [10, 1]}}, r"controller\.gamma\.bounds: must be two finite numbers"),
    ({"parameters/controller.gamma": {"bounds": [1, 10]}}, r"start value 3000 of controller\.gamma lies outside the bounds \[1, 10\]"),
    ({"parameters/controller.nope": {"bounds": [1, 10]}}, r"the experiment has no key controller\.nope"),
    ({"parameters/controller.fuzzy.tnorm": {"bounds": [1, 10]}}, r"must hold a number to be tuned"),
    ({"parameters/plant.mp": {"bounds": [0.01, 1]}}, r"plant\.mp is both tuned and varied"),
    ({"objective/metric": "rms_e1"}, r"tune\.objective\.metric: unknown metric 'rms_e1'; did you mean 'rms_e1_steady'\?"),
    ({"objective/q": 1.5}, r"tune\.objective\.q: a quantile needs q in \[0, 1\]"),
    ({"objective/aggregate": "worstt"}, r"unknown aggregate 'worstt'; did you mean 'worst'\?"),
    ({"reference": None}, r"tune\.constraints\.max_abs_u: a bound \"reference\" needs tune\.reference"),
    ({"constraints/stable": False}, r"tune\.constraints\.stable: cannot be false"),
    ({"constraints/max_abs_u": {"aggregate": "worst"}}, r"give max = NUMBER or min = NUMBER"),
    ({"scenarios/vary": {"plant.mp": {"uniform": [0.1, 0.2]}}}, r"either by study = NAME or by vary"),
    ({"scenarios/study": None}, r"training = 31 and held_out = 64 draws need distributions"),
    ({"set": {"controller.design.q[4]": 1.0}}, r"tune\.set\.controller\.design\.q\[4\]: no such item"),
    ({"sigma": 2}, r"tune\.sigma: must be a number in \(0, 1\]"),
])
def test_bad_tables_name_the_key(changes, message):
    with pytest.raises(ConfigError, match=message):
        T.load("paper", study=tbl(**changes))


def test_loading_errors_and_a_database_of_another_study(tmp_path):
    with pytest.raises(ConfigError, match=r"no \[tune\] table"):
        T.load("paper")
    p = tmp_path / "s.toml"
    p.write_text("[tune]\nseed = 1\n")
    with pytest.raises(ConfigError, match=r"tune\.experiment: a study file without an experiment must name its base"):
        T.load(p)
    study = small_study(tmp_path)
    T.run(T.load(study, budget=12), tmp_path / "x.db")
    with pytest.raises(ConfigError, match=r"holds another tuning study \(optimiser differ\)"):
        T.run(T.load(study, budget=12, seed=9), tmp_path / "x.db")
    assert main(["tune", "paper", "--budget", "0"]) == 2


def test_a_tune_table_in_the_experiment_file(tmp_path):
    cfg = adaptfuzz.Experiment.load("paper").config
    cfg["tune"] = {"parameters": {"controller.gamma": {"bounds": [100.0, 1e4], "scale": "log"}},
                   "scenarios": {"vary": {"plant.mp": {"uniform": [0.05, 0.2]}}, "seed": 3, "training": 2}}
    path = tmp_path / "mine.toml"
    path.write_text(T.dumps_toml(cfg))
    tn = T.load(path)
    assert tn.keys == ["controller.gamma"] and tn.n_training == 3 and tn.reference is None
    assert tn.population == 4 and tn.objective == [T.Term("rms_e1_steady", "mean")]
    assert adaptfuzz.simulate(adaptfuzz.Experiment.load(path)).ok        # the build ignores [tune]
