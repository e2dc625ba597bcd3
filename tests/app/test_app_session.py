"""The app's logic without a browser: edits read as --set reads them, the TOML it writes runs to
the same numbers, decimation keeps extremes, the controls name keys that exist."""

from __future__ import annotations

import io
import math
import subprocess
import sys
import tomllib

import numpy as np
import pytest

pytest.importorskip("bokeh", reason="the app needs the 'app' extra: pip install 'adaptfuzz[app]'")
pytest.importorskip("tomli_w", reason="the app needs the 'app' extra: pip install 'adaptfuzz[app]'")

import adaptfuzz  # noqa: E402
from adaptfuzz import ConfigError, Experiment, simulate
from adaptfuzz.config import packaged_experiments
from adaptfuzz.app.controls import controls_for, lookup, value_text
from adaptfuzz.app.session import (BASELINES, Edits, baseline_experiment, decimate, experiment_toml, minmax_indices,
                                   run_experiment, trajectory_csv, verdict)


def short(name="paper"):
    return Experiment.load(name).with_overrides({"simulation.t_end": 6.0, "metrics.steady_from": 3.0})


def test_minmax_decimation_keeps_extremes_and_order():
    rng = np.random.default_rng(0)
    y = np.cumsum(rng.normal(size=20001))
    y[12345] = 1e3
    y[777] = -1e3
    i = minmax_indices(y, 2000)
    assert 1000 <= i.size <= 2002
    assert np.all(np.diff(i) > 0) and i[0] == 0 and i[-1] == y.size - 1
    assert {777, 12345} <= set(i.tolist())
    # every bucket's extremes are kept: the decimated curve spans what the full one spans, bucket by bucket
    edges = np.linspace(0, y.size, 1001).astype(int)
    for a, b in zip(edges[:-1], edges[1:]):
        kept = i[(i >= a) & (i < b)]
        assert y[kept].max() == y[a:b].max() and y[kept].min() == y[a:b].min()
    t, yd = decimate(np.arange(5.0), np.array([1.0, np.nan, 3.0, 2.0, 0.0]), 2000)
    assert t.size == 5 and np.isnan(yd[1])  # short series are kept whole
    y2 = np.full(5000, np.nan)
    y2[10] = 1.0
    assert 10 in minmax_indices(y2, 100)


def test_edits_read_as_the_command_line_reads_them():
    base = short()
    e = Edits(base)
    e.set("controller.gamma", "500")
    e.set("reference.amplitude", "pi/8")
    e.set_free("# a comment\ncontroller.design.q = [10.0, 1.0]\n\n")
    exp = e.build()
    assert exp.config["controller"]["gamma"] == 500 and exp.config["reference"]["amplitude"] == "pi/8"
    assert exp.config["controller"]["design"]["q"] == [10.0, 1.0]
    cli = base.with_overrides(["controller.gamma=500", "reference.amplitude=pi/8", "controller.design.q=[10.0, 1.0]"])
    assert exp.config == cli.config
    e.set("controller.gamma", "  ")  # empty: back to the experiment's value
    assert e.build().config["controller"]["gamma"] == base.config["controller"]["gamma"]
    e.set("controller.design.q", "[1.0, 1.0]")  # a control takes a key over from the free lines
    assert e.free == [] and e.build().config["controller"]["design"]["q"] == [1.0, 1.0]


@pytest.mark.parametrize("value", ["-1", "abc", "[1, 2, 3]"])
def test_a_bad_value_fails_with_the_cli_message(value, tmp_path):
    e = Edits(Experiment.load("paper"))
    e.set("controller.gamma", value)
    with pytest.raises(ConfigError) as info:
        e.build()
    assert info.value.key.startswith("controller.gamma")
    r = subprocess.run([sys.executable, "-m", "adaptfuzz", "run", "paper", "--set", f"controller.gamma={value}",
                        "--no-figures", "--out", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip() == f"adaptfuzz: error: {info.value}"


def test_settle_keeps_a_table_and_a_key_inside_it_in_agreement():
    e = Edits(short())
    e.set("reference", '{type = "sine", amplitude = 0.3, omega = 2.0}')
    e.set("reference.amplitude", "0.2")
    exp = e.build()
    e.settle(exp)
    assert tomllib.loads("v = " + e.assigned["reference"])["v"] == {"type": "sine", "amplitude": 0.2, "omega": 2.0}
    assert e.build().config == exp.config
    e.set("reference.amplitude", value_text(short().config["reference"]["amplitude"]))
    e.set("reference", value_text(short().config["reference"]))
    e.settle(e.build())
    assert e.assigned == {}  # back at the experiment's values: no edits left


@pytest.mark.parametrize("name", packaged_experiments())
def test_toml_round_trip_of_every_packaged_experiment(name):
    exp = Experiment.load(name)
    text = experiment_toml(exp, ["controller.gamma=1"])
    back = tomllib.loads(text)
    assert back == exp.config
    assert text.startswith(f"# {name}: written by `adaptfuzz app`")


def test_downloaded_toml_runs_to_the_same_metrics(tmp_path):
    e = Edits(short())
    e.set("controller.gamma", "1234.5")
    e.set("plant.friction.fc", "0.02")
    e.set("disturbance", '{type = "sine", amplitude = 0.3, omega = 3.0}')
    run = run_experiment(e, ["pid", "lqr"])
    path = tmp_path / "mine.toml"
    path.write_text(experiment_toml(run.experiment, run.edits))
    again = simulate(Experiment.load(str(path)))
    assert again.metrics == run.result.metrics
    np.testing.assert_array_equal(again.u, run.result.u)
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "adaptfuzz", "run", str(path), "--no-figures", "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    import json
    m = json.loads((out / "metrics.json").read_text())["metrics"]
    for k, v in run.result.metrics.items():
        assert m[k] == (v if math.isfinite(v) else None), k
    assert set(run.baselines) == {"pid", "lqr"} and all(tr.status == "ok" for tr in run.baselines.values())


def test_trajectory_csv_holds_the_run():
    run = run_experiment(Edits(short()), [])
    text = trajectory_csv(run.result)
    head = text.splitlines()[0].split(",")
    assert head == ["t", "x1", "x2", "x1_ref", "x2_ref", "e1", "e2", "u", "u_cmd", "E1", "V"]
    data = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1)
    assert data.shape == (run.result.t.size, 11)
    np.testing.assert_allclose(data[:, 5], run.result.e[:, 0], rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(data[:, 7], run.result.u, rtol=1e-8, atol=1e-9)


def test_verdict_is_the_command_lines():
    r = simulate(short())
    ok, text = verdict(r)
    assert ok == (r.verdict == "pass") and text.startswith(f"verdict {r.verdict}")
    strict = simulate(short().with_overrides({"metrics.max_abs_e1_steady": 1e-9}))
    ok, text = verdict(strict)
    assert strict.verdict == "fail" and not ok and text.startswith("verdict fail: the loop holds, but ")
    assert strict.verdict_reasons[0] in text
    ok, text = verdict(simulate(short().with_overrides({"controller.gamma": 1e-3, "controller.theta0": "zeros"})))
    assert not ok and text.startswith("verdict fail: diverged at t = ")


def test_baselines_run_on_the_experiments_plant_and_signals():
    exp = short()
    for name in BASELINES:
        b = baseline_experiment(exp, name)
        assert b.config["plant"] == exp.config["plant"] and b.config["reference"] == exp.config["reference"]
        assert b.config["controller"]["type"] == name
        assert simulate(b).status == "ok", name
    wang = Experiment.load("wang")
    assert baseline_experiment(wang, "wang").config["controller"] == wang.config["controller"]


@pytest.mark.parametrize("name", packaged_experiments())
def test_every_control_names_a_key_that_round_trips(name):
    exp = Experiment.load(name)
    b = exp.built.plant
    ctls = controls_for(exp.config, b.state_units, b.input_unit)
    keys = [c.key for c in ctls]
    assert len(keys) == len(set(keys))
    assert "simulation.ts" in keys and "actuator.saturation" in keys and "disturbance" in keys
    for c in ctls:
        v = lookup(exp.config, c.key)
        if v is None:
            continue
        assert exp.with_overrides([f"{c.key}={value_text(v)}"]).config == exp.config, c.key
        if c.kind == "choice":
            assert v in c.options, c.key
        if c.low is not None and isinstance(v, (int, float)):
            assert c.low <= v <= c.high, (c.key, v)


def test_paper_controls_cover_the_keys_that_matter():
    exp = Experiment.load("paper")
    keys = {c.key for c in controls_for(exp.config, ["rad", "rad/s"], "N")}
    assert {"controller.gamma", "controller.b_hat", "controller.design.poles", "controller.design.q",
            "controller.fuzzy.sets", "controller.fuzzy.spans", "controller.fuzzy.tnorm", "controller.theta0",
            "controller.modification", "plant.friction.fc", "plant.friction.fv", "plant.friction.fs", "plant.friction.vs",
            "disturbance", "reference.amplitude", "sensor.noise_std", "actuator.saturation", "actuator.delay",
            "simulation.ts"} <= keys
    lqr = exp.with_overrides({"controller.design": {"lqr_q": [100.0, 1.0], "lqr_r": 0.1}})
    keys = {c.key for c in controls_for(lqr.config, ["rad", "rad/s"], "N")}
    assert {"controller.design.lqr_q", "controller.design.lqr_r"} <= keys and "controller.design.poles" not in keys


def test_modification_templates_build():
    from adaptfuzz.app.controls import MODIFICATION_TEMPLATES
    for name, text in MODIFICATION_TEMPLATES.items():
        e = Edits(short())
        e.set("controller.modification", text)
        assert simulate(e.build()).status == "ok", name


def test_app_package_needs_only_the_extra():
    import adaptfuzz.app
    assert callable(adaptfuzz.app.serve)
    assert adaptfuzz.__version__
