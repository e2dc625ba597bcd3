"""Monte Carlo studies: seeded draws, SQLite rows, resume, summary, errors and the CLI."""

import json
import math
import sqlite3

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz.studies import montecarlo as mcm
from adaptfuzz.cli import main
from adaptfuzz.config import ConfigError

SHORT = {"simulation.t_end": 2.0, "metrics.steady_from": 1.0}

VARY = {
    "plant.mp": {"uniform": [0.05, 0.3]},
    "plant.friction.fc": {"scale_uniform": [0.5, 3.0]},
    "disturbance.parts[0].amplitude": {"normal": [0.5, 0.1]},
    "controller.gamma": {"choice": [1.0, 3000.0]},     # gamma = 1 lets the pendulum fall
}


def base():
    return adaptfuzz.Experiment.load("paper").with_overrides(SHORT)


def study(runs=12, seed=1, vary=VARY, **extra):
    return mcm.load(base(), study={"runs": runs, "seed": seed, "vary": vary, **extra})


def db_rows(path):
    with sqlite3.connect(path) as conn:
        return conn.execute("SELECT * FROM runs ORDER BY run").fetchall(), dict(conn.execute("SELECT key, value FROM study"))


# ---------------------------------------------------------------- reproducibility and resume

def test_same_seed_same_rows_other_seed_differs(tmp_path):
    mcm.run(study(), tmp_path / "a.db", chunk=5)
    mcm.run(study(), tmp_path / "b.db", chunk=3)
    mcm.run(study(seed=2), tmp_path / "c.db")
    a, sa = db_rows(tmp_path / "a.db")
    b, sb = db_rows(tmp_path / "b.db")
    c, _ = db_rows(tmp_path / "c.db")
    assert len(a) == 12 and a == b and sa == sb
    assert [r[1] for r in a] != [r[1] for r in c]
    _, rows = mcm.read_rows(tmp_path / "a.db")
    assert [r["run"] for r in rows] == list(range(12))
    assert {r["status"] for r in rows} == {"ok", "diverged"}          # gamma = 1 falls, 3000 holds
    for r in rows:
        assert (r["params"]["controller.gamma"] == 3000.0) == (r["status"] == "ok")
        assert (r["diverged_at"] is None) == (r["status"] == "ok")
    # a row is what simulate() gives for the run's draw
    for i in (0, 5):
        one = adaptfuzz.simulate(study().experiment(i))
        assert rows[i]["status"] == one.status and rows[i]["max_abs_u"] == one.metrics["max_abs_u"]


def test_draws_depend_on_seed_and_index_only():
    mc = study(runs=50)
    assert mc.draw(37) == study(runs=3).draw(37)                        # not on runs, nor on the runs before
    reordered = study(vary=dict(reversed(list(VARY.items()))))
    assert reordered.draw(4) == mc.draw(4)                              # not on the order of the keys
    fewer = study(vary={k: v for k, v in VARY.items() if k != "plant.mp"})
    assert fewer.draw(4)["plant.friction.fc"] == mc.draw(4)["plant.friction.fc"]   # adding a key changes no other
    # the generator is the crc32(key)-th child of the index-th child of SeedSequence(seed)
    ss = np.random.SeedSequence(1).spawn(5)[4]
    assert ss.spawn_key == (4,)
    import zlib
    g = np.random.default_rng(np.random.SeedSequence(ss.entropy, spawn_key=ss.spawn_key + (zlib.crc32(b"plant.mp"),)))
    assert mc.draw(4)["plant.mp"] == pytest.approx(g.uniform(0.05, 0.3), rel=0, abs=0)


def test_resume_after_max_runs_and_after_an_interrupt_equals_one_go(tmp_path):
    mcm.run(study(), tmp_path / "whole.db")
    whole = db_rows(tmp_path / "whole.db")

    info = mcm.run(study(), tmp_path / "part.db", max_runs=5, chunk=2)
    assert info == {"done": 0, "ran": 5, "todo": 7}
    assert len(db_rows(tmp_path / "part.db")[0]) == 5
    assert mcm.run(study(), tmp_path / "part.db", chunk=4) == {"done": 5, "ran": 7, "todo": 0}
    assert db_rows(tmp_path / "part.db") == whole
    assert mcm.run(study(), tmp_path / "part.db") == {"done": 12, "ran": 0, "todo": 0}

    seen = []

    def stop(i, r):          # Ctrl-C in the 2nd chunk: the first chunk is committed, the second is not
        seen.append(i)
        if len(seen) == 6:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        mcm.run(study(), tmp_path / "cut.db", chunk=4, on_result=stop)
    assert [r[0] for r in db_rows(tmp_path / "cut.db")[0]] == [0, 1, 2, 3]
    mcm.run(study(), tmp_path / "cut.db", chunk=4)
    assert db_rows(tmp_path / "cut.db") == whole


def test_a_study_splits_by_index(tmp_path):
    assert mcm.run(study(), tmp_path / "p.db", indices=range(3, 9)) == {"done": 0, "ran": 6, "todo": 0}
    assert [r[0] for r in db_rows(tmp_path / "p.db")[0]] == [3, 4, 5, 6, 7, 8]
    mcm.run(study(), tmp_path / "p.db")
    mcm.run(study(), tmp_path / "w.db")
    assert db_rows(tmp_path / "p.db") == db_rows(tmp_path / "w.db")
    with pytest.raises(ValueError, match=r"indices: must be run indices in \[0, 12\), got \[12\]"):
        mcm.run(study(), tmp_path / "p.db", indices=[1, 12])


def test_more_runs_extend_a_study(tmp_path):
    mcm.run(study(runs=4), tmp_path / "x.db")
    mcm.run(study(runs=8), tmp_path / "x.db")
    mcm.run(study(runs=8), tmp_path / "y.db")
    assert db_rows(tmp_path / "x.db")[0] == db_rows(tmp_path / "y.db")[0]


def test_invalid_draw_is_recorded_with_the_loader_message(tmp_path):
    mc = study(runs=10, vary={"plant.mp": {"normal": [0.0, 0.1]}})
    mcm.run(mc, tmp_path / "inv.db")
    _, rows = mcm.read_rows(tmp_path / "inv.db")
    bad = [r for r in rows if r["status"] == "invalid"]
    assert bad and all(r["params"]["plant.mp"] <= 0 for r in bad)
    assert all("plant.mp: must be > 0" in r["reason"] for r in bad)
    assert all(r["params"]["plant.mp"] > 0 for r in rows if r["status"] != "invalid")
    assert mcm.summarize(rows)["counts"]["invalid"] == len(bad)


def test_seed_flags_vary_the_noise_and_theta0_seeds(tmp_path):
    noisy = base().with_overrides({"sensor.noise_std": [1e-3, 1e-2]})
    mc = mcm.load(noisy, study={"runs": 4, "seed": 3, "vary_noise_seed": True, "vary_theta0_seed": True})
    assert mc.keys == ["sensor.seed", "controller.seed"]
    draws = [mc.draw(i) for i in range(4)]
    assert len({d["sensor.seed"] for d in draws}) == 4 and all(0 <= d["controller.seed"] < 2 ** 32 for d in draws)
    assert mc.experiment(0).config["sensor"]["seed"] == draws[0]["sensor.seed"]
    mcm.run(mc, tmp_path / "s.db")
    _, rows = mcm.read_rows(tmp_path / "s.db")
    assert len({r["rms_e1_steady"] for r in rows}) == 4


# ---------------------------------------------------------------- distributions

@pytest.mark.slow
def test_distributions_stay_within_their_bounds():
    vary = {
        "plant.mp": {"uniform": [0.05, 0.15]},
        "plant.l": {"loguniform": [0.1, 10.0]},
        "plant.mc": {"lognormal": [0.0, 0.5]},
        "controller.gamma": {"normal": [3000.0, 100.0]},
        "controller.seed": {"integers": [3, 7]},
        "controller.fuzzy.tnorm": {"choice": ["product", "minimum"]},
        "plant.friction.fc": {"scale_uniform": [0.5, 1.5]},
        "plant.friction.fv": {"scale_normal": [1.0, 0.1]},
        "plant.friction.fs": {"scale_lognormal": [0.0, 0.2]},
        "initial.x0": {"scale_uniform": [0.0, 2.0]},
        "reference.amplitude": {"scale_uniform": [0.9, 1.1]},       # "pi/6" in the file
    }
    mc = study(runs=400, vary=vary)
    d = {k: [mc.draw(i)[k] for i in range(400)] for k in vary}
    a = np.array
    assert 0.05 <= min(d["plant.mp"]) and max(d["plant.mp"]) < 0.15
    assert 0.1 <= min(d["plant.l"]) and max(d["plant.l"]) < 10.0
    assert np.mean(np.log10(d["plant.l"])) == pytest.approx(0.0, abs=0.15)
    assert min(d["plant.mc"]) > 0 and np.median(d["plant.mc"]) == pytest.approx(1.0, abs=0.1)
    assert np.mean(d["controller.gamma"]) == pytest.approx(3000.0, abs=15) and np.std(d["controller.gamma"]) == pytest.approx(100, rel=0.15)
    assert set(d["controller.seed"]) == {3, 4, 5, 6} and all(isinstance(s, int) for s in d["controller.seed"])
    assert set(d["controller.fuzzy.tnorm"]) == {"product", "minimum"}
    assert 0.005 <= min(d["plant.friction.fc"]) and max(d["plant.friction.fc"]) < 0.015
    assert np.mean(d["plant.friction.fv"]) == pytest.approx(0.005, rel=0.03)
    assert min(d["plant.friction.fs"]) > 0
    x0 = a(d["initial.x0"])
    assert x0.shape == (400, 2) and (x0[:, 1] == 0).all() and (0 <= x0[:, 0]).all() and (x0[:, 0] < 2 * math.pi / 12).all()
    amp = a(d["reference.amplitude"])
    assert (amp >= 0.9 * math.pi / 6).all() and (amp < 1.1 * math.pi / 6).all()
    exp = mc.experiment(0)
    assert exp.built.x0[0] == d["initial.x0"][0][0] and exp.config["controller"]["fuzzy"]["tnorm"] == d["controller.fuzzy.tnorm"][0]


def test_list_items_are_overridden_without_touching_the_base():
    mc = study(vary={"disturbance.parts[0].amplitude": {"uniform": [2.0, 3.0]}, "disturbance.parts[1].after": {"uniform": [4.0, 5.0]}})
    exp = mc.experiment(0)
    parts = exp.config["disturbance"]["parts"]
    assert 2.0 <= parts[0]["amplitude"] < 3.0 and 4.0 <= parts[1]["after"] < 5.0 and parts[1]["time"] == 10.0
    assert mc.base.config["disturbance"]["parts"][0]["amplitude"] == 0.5


# ---------------------------------------------------------------- summary

def _row(run, status, rms, u, **params):
    r = {"run": run, "params": params or {"plant.mp": 0.1 * run}, "status": status, "diverged_at": None if status == "ok" else 1.0 + run,
         "reason": "" if status == "ok" else "out of bounds"}
    for k in adaptfuzz.metrics.KEYS:
        r[k] = math.inf if status != "ok" and k not in ("max_abs_u",) else 1.0
    r["rms_e1_steady"] = rms if status == "ok" else math.inf
    r["max_abs_u"] = u
    return r


def test_summary_of_a_known_table():
    rows = [_row(i, "ok", float(i + 1), 10.0 * (i + 1)) for i in range(21)]        # rms 1..21, u 10..210
    rows += [_row(21, "diverged", 0, 99.0), _row(22, "diverged", 0, 5.0), _row(23, "invalid", 0, math.nan)]
    rows[22]["diverged_at"] = 0.5
    s = mcm.summarize(rows)
    assert s["runs"] == 24 and s["ok"] == 21 and s["counts"] == {"ok": 21, "diverged": 2, "invalid": 1}
    assert s["success_rate"] == pytest.approx(21 / 24)
    # numpy's linear quantiles of 1..21: 5 % -> 2, 50 % -> 11, 95 % -> 20
    assert s["quantiles"]["rms_e1_steady"] == {"5%": pytest.approx(2.0), "50%": pytest.approx(11.0), "95%": pytest.approx(20.0)}
    assert s["quantiles"]["max_abs_u"] == {"5%": pytest.approx(20.0), "50%": pytest.approx(110.0), "95%": pytest.approx(200.0)}
    assert s["worst"]["run"] == 20 and s["first_failure"]["run"] == 22
    empty = mcm.summarize([_row(0, "diverged", 0, 1.0)])
    assert empty["success_rate"] == 0 and empty["worst"] is None and math.isnan(empty["quantiles"]["iae"]["50%"])
    assert json.loads(mcm.summary_json(empty))["quantiles"]["iae"]["50%"] is None


# ---------------------------------------------------------------- errors

@pytest.mark.parametrize("vary, message", [
    ({"plant.mp": {"uniform": [0.2, 0.1]}}, "montecarlo.vary.plant.mp: uniform bounds must satisfy low < high, got [0.2, 0.1]"),
    ({"plant.mp": {"gaussian": [0.1, 0.01]}}, "montecarlo.vary.plant.mp: unknown distribution 'gaussian'; expected one of uniform"),
    ({"plant.mp": {"unifrom": [0.1, 0.2]}}, "montecarlo.vary.plant.mp: unknown distribution 'unifrom'; did you mean 'uniform'?"),
    ({"plant.mpp": {"uniform": [0.1, 0.2]}}, "montecarlo.vary.plant.mpp: the experiment has no key plant.mpp (plant.mpp: unknown key; did you mean 'mp'?)"),
    ({"plant.friction.fc[3]": {"uniform": [0.1, 0.2]}}, "montecarlo.vary.plant.friction.fc[3]: the experiment has no key plant.friction.fc[3]"),
    ({"disturbance.parts[7].amplitude": {"uniform": [0.1, 0.2]}}, "montecarlo.vary.disturbance.parts[7].amplitude: the experiment has no key"),
    ({"plant.mp": {"normal": [0.1, -0.01]}}, "montecarlo.vary.plant.mp: normal std must be > 0, got -0.01"),
    ({"plant.mp": {"lognormal": [0.1, 0]}}, "montecarlo.vary.plant.mp: lognormal sigma must be > 0, got 0"),
    ({"plant.mp": {"loguniform": [0.0, 1.0]}}, "montecarlo.vary.plant.mp: loguniform bounds must be > 0, got [0, 1]"),
    ({"plant.mp": {"uniform": [0.1]}}, "montecarlo.vary.plant.mp: uniform takes two numbers [low, high], got [0.1]"),
    ({"plant.mp": {"choice": []}}, "montecarlo.vary.plant.mp: choice needs at least one value, got []"),
    ({"plant.mp": 0.1}, "montecarlo.vary.plant.mp: must be a table with one distribution"),
    ({"plant.mp": {"uniform": [0.1, 0.2], "normal": [0, 1]}}, "montecarlo.vary.plant.mp: must be a table with one distribution"),
    ({"actuator.saturation": {"scale_uniform": [0.9, 1.1]}}, "montecarlo.vary.actuator.saturation: scale_uniform multiplies the experiment's value of actuator.saturation, but the experiment does not set actuator.saturation"),
    ({"controller.theta0": {"scale_uniform": [0.9, 1.1]}}, "montecarlo.vary.controller.theta0: scale_uniform needs a number (or a list of numbers) to scale; the experiment has controller.theta0 = 'random'"),
    ({"plant..mp": {"uniform": [0.1, 0.2]}}, "montecarlo.vary.plant..mp: not a dotted key"),
    ({"controller.seed": {"integers": [0.5, 3]}}, "montecarlo.vary.controller.seed: integers bounds must be integers, got [0.5, 3]"),
    ({}, "montecarlo.vary: varies nothing"),
])
def test_bad_vary_names_the_key(vary, message):
    with pytest.raises(ConfigError) as exc:
        study(vary=vary)
    assert message in str(exc.value)


@pytest.mark.parametrize("table, message", [
    ({"runs": 0}, "montecarlo.runs: must be an integer > 0, got 0"),
    ({"runs": -3}, "montecarlo.runs: must be an integer > 0, got -3"),
    ({"runs": 2.5}, "montecarlo.runs: must be an integer > 0, got 2.5"),
    ({"seed": -1}, "montecarlo.seed: must be a non-negative integer, got -1"),
    ({"rusn": 3}, "montecarlo.rusn: unknown key; did you mean 'runs'?"),
    ({"vary_noise_seed": "yes"}, "montecarlo.vary_noise_seed: must be true or false, got 'yes'"),
    ({"vary_theta0_seed": True, "vary": {"controller.seed": {"integers": [0, 4]}}}, "montecarlo.vary_theta0_seed: controller.seed is also in [montecarlo.vary]"),
])
def test_bad_table_names_the_key(table, message):
    t = {"runs": 4, "vary": {"plant.mp": {"uniform": [0.1, 0.2]}}, **table}
    with pytest.raises(ConfigError) as exc:
        mcm.load(base(), study=t)
    assert message in str(exc.value)


def test_a_database_of_another_study_is_refused(tmp_path):
    db = tmp_path / "s.db"
    mcm.run(study(runs=3), db)
    with pytest.raises(ConfigError, match=r"s.db: holds another study \(the seed \(1 there, 2 here\) differ\); refusing to mix rows"):
        mcm.run(study(runs=3, seed=2), db)
    with pytest.raises(ConfigError, match=r"holds another study \(the varied keys differ\)"):
        mcm.run(study(runs=3, vary={"plant.mp": {"uniform": [0.05, 0.31]}}), db)
    other = mcm.load(base().with_overrides({"controller.gamma": 500.0}), study={"runs": 3, "seed": 1, "vary": VARY})
    with pytest.raises(ConfigError, match=r"holds another study \(the base experiment differ\)"):
        mcm.run(other, db)
    assert len(db_rows(db)[0]) == 3
    junk = tmp_path / "junk.db"
    junk.write_bytes(b"this is not sqlite" * 100)
    with pytest.raises(ConfigError, match="junk.db: not a SQLite database"):
        mcm.run(study(runs=3), junk)
    foreign = tmp_path / "foreign.db"
    with sqlite3.connect(foreign) as conn:
        conn.execute("CREATE TABLE t (x)")
    conn.close()
    with pytest.raises(ConfigError, match="foreign.db: not an adaptfuzz Monte Carlo database"):
        mcm.run(study(runs=3), foreign)


def test_loading_errors(tmp_path):
    with pytest.raises(ConfigError, match=r"paper.toml: no \[montecarlo\] table: add one to the experiment or give a study file"):
        mcm.load("paper")
    f = tmp_path / "nostudy.toml"
    f.write_text("name = 'x'\n")
    with pytest.raises(ConfigError, match=r"nostudy.toml: missing \[montecarlo\] table"):
        mcm.load("paper", study=f)
    g = tmp_path / "orphan.toml"
    g.write_text("[montecarlo]\nruns = 3\n[montecarlo.vary]\n\"plant.mp\" = { uniform = [0.1, 0.2] }\n")
    with pytest.raises(ConfigError, match=r"orphan.toml: montecarlo.experiment: a study file without an experiment must name its base"):
        mcm.load(g)
    with pytest.raises(ConfigError, match="no packaged experiment, packaged study or file named 'nope'"):
        mcm.load("nope")
    with pytest.raises(ValueError, match="max_runs: must be a non-negative integer, got -1"):
        mcm.run(study(runs=3), tmp_path / "m.db", max_runs=-1)
    with pytest.raises(ValueError, match=r"chunk: must be an integer in \[1, 100000\], got 0"):
        mcm.run(study(runs=3), tmp_path / "m.db", chunk=0)


def test_study_in_the_experiment_file_and_in_a_study_file(tmp_path):
    text = adaptfuzz.Experiment.load("paper").text
    exp_file = tmp_path / "mine.toml"
    exp_file.write_text(text + "\n[montecarlo]\nruns = 3\nseed = 4\n[montecarlo.vary]\n\"plant.mp\" = { uniform = [0.1, 0.2] }\n")
    mc = mcm.load(exp_file)
    assert mc.runs == 3 and mc.seed == 4 and mc.keys == ["plant.mp"] and "montecarlo" not in mc.base.config
    assert adaptfuzz.Experiment.load(exp_file).name == "paper"          # the file still runs as an experiment
    s = tmp_path / "study.toml"
    s.write_text("[montecarlo]\nexperiment = \"mine.toml\"\nruns = 5\nseed = 4\n[montecarlo.vary]\n\"plant.mp\" = { uniform = [0.1, 0.2] }\n")
    alone = mcm.load(s)                                                 # the base named relative to the study file
    assert alone.runs == 5 and alone.draw(2) == mc.draw(2)
    assert mcm.load("paper", study=s, runs=2, seed=4).draw(2) == mc.draw(2)
    packaged = mcm.load("paper-montecarlo")
    assert packaged.runs == 200 and packaged.base.name == "paper" and "plant.mp" in packaged.keys
    assert "paper-montecarlo" in mcm.packaged_studies()


# ---------------------------------------------------------------- CLI

@pytest.mark.slow
def test_cli_writes_the_database_summary_and_figures(tmp_path, capsys):
    out = tmp_path / "mc"
    argv = ["montecarlo", "paper-montecarlo", "--runs", "6", "--out", str(out), "--quiet",
            "--set", "simulation.t_end=2", "--set", "metrics.steady_from=1"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "paper-montecarlo: 6 runs, 6 held (100.0 %)" in text and "rms_e1_steady" in text and "worst held run: #" in text
    db = out / "montecarlo.db"
    rows, st = db_rows(db)
    assert len(rows) == 6 and json.loads(st["runs"]) == 6 and json.loads(st["base"])["simulation"]["t_end"] == 2
    for name in ("montecarlo-distributions.png", "montecarlo-scatter.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert json.loads((out / "summary.json").read_text())["runs"] == 6
    assert main(argv) == 0                                               # resumed: nothing to run
    assert "ran 0 runs" in capsys.readouterr().out
    assert main(["montecarlo", "paper-montecarlo", "--runs", "6", "--db", str(db), "--seed", "9", "--quiet", "--no-figures",
                 "--set", "simulation.t_end=2", "--set", "metrics.steady_from=1"]) == 2
    assert "holds another study" in capsys.readouterr().err
    assert main(["montecarlo", "paper-montecarlo", "--runs", "0", "--quiet"]) == 2
    assert "--runs: must be > 0, got 0" in capsys.readouterr().err
    assert main(["montecarlo", "paper", "--quiet"]) == 2
    assert "no [montecarlo] table" in capsys.readouterr().err
