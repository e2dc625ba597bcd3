"""Baselines on the paper's pendulum: each holds it; the comparison table is reproducible; the
adaptive FLS keeps tracking (pi/6) sin t under mass +50 %, friction x3 and noise."""

import numpy as np
import pytest

from adaptfuzz import ConfigError, Experiment, _core, simulate
from adaptfuzz.studies import compare as cmp
from adaptfuzz.cli import main

ALL = ["adaptive-fuzzy", "hybrid", "pid", "lqr", "sliding-mode", "feedback-linearization", "wang"]


@pytest.fixture(scope="module")
def table():
    return cmp.compare("paper", ALL)


@pytest.mark.parametrize("name", ALL)
def test_each_baseline_holds_the_nominal_pendulum(table, name):
    rows, results = table
    r = results[("nominal", name)]
    assert r.ok, r.reason
    # (pi/6) sin t tracked to within 0.025 rad RMS in steady state (measured: 8e-4 .. 2e-2)
    assert r.metrics["rms_e1_steady"] < 0.025
    assert np.abs(r.x[:, 0]).max() < 0.6


@pytest.mark.parametrize("scenario", ["mass+50%", "friction-x3", "noise"])
def test_adaptive_fls_keeps_tracking_under_uncertainty(table, scenario):
    rows, results = table
    r = results[(scenario, "adaptive-fuzzy")]
    assert r.ok and r.metrics["rms_e1_steady"] < 2e-3   # measured 8e-4 .. 1e-3
    names = {row["controller"] for row in rows if row["scenario"] == scenario}
    assert names == set(ALL)   # its metrics stand beside each baseline's


def test_adaptive_fls_with_all_three_at_once():
    exp = Experiment.load("paper")
    cfg = cmp.scenario_config(exp, "mass+50%", cmp.controller_table(exp, "adaptive-fuzzy"))
    for k in ("fc", "fv", "fs"):
        cfg["plant"]["friction"][k] *= 3
    cfg["sensor"] = {"noise_std": [0.002, 0.02], "seed": 1}
    r = simulate(Experiment.from_dict(cfg))
    assert r.ok and r.metrics["rms_e1_steady"] < 2e-3


@pytest.mark.parametrize("name, scenario, message", [
    ("wang", "friction-x3", r"^wang.toml: --scenarios: scenario 'friction-x3' scales the friction levels fc, fv, fs of a friction "
                            r"table \(friction, wheel_friction, hinge_friction\), which the 'pendulum' plant of 'wang' does not "
                            r"have: leave the scenario out$"),
    ("theorem1", "mass+50%", r"^theorem1.toml: --scenarios: scenario 'mass\+50%' scales the pole mass mp, which the 'companion' "
                             r"plant of 'theorem1' does not have: leave the scenario out$"),
])
def test_a_scenario_that_cannot_perturb_the_plant_is_an_error(name, scenario, message):
    """A frictionless pendulum under friction-x3, a companion plant under mass+50%: no run equal to the nominal one
    under another name."""
    exp = Experiment.load(name)
    with pytest.raises(ConfigError, match=message):
        cmp.scenario_config(exp, scenario, cmp.controller_table(exp, "pid"))
    with pytest.raises(ConfigError, match=message):
        cmp.compare(exp, ["pid"], ["nominal", scenario])


def test_comparison_table_is_reproducible(tmp_path):
    argv = ["compare", "paper", "--controllers", "adaptive-fuzzy,pid,lqr", "--scenarios", "nominal,noise", "--no-figures"]
    assert main(argv + ["--out", str(tmp_path / "a")]) == 0
    assert main(argv + ["--out", str(tmp_path / "b")]) == 0
    a = (tmp_path / "a" / "metrics.csv").read_text()
    assert a == (tmp_path / "b" / "metrics.csv").read_text()
    head = a.splitlines()[0].split(",")
    assert head[:3] == ["scenario", "controller", "status"] and "control_energy" in head and "rms_e1_steady" in head
    assert len(a.splitlines()) == 1 + 2 * 3
    assert (tmp_path / "a" / "metrics.md").read_text().startswith("| scenario | controller | status |")


def test_compare_writes_overlays(tmp_path):
    assert main(["compare", "wang", "--controllers", "wang,lqr", "--scenarios", "nominal,saturation", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "overlay_nominal.png").stat().st_size > 1000
    assert (tmp_path / "overlay_saturation.png").exists()


def test_wang_benchmark_preset():
    r = simulate("wang")
    assert r.ok and r.metrics["rms_e1_steady"] < 5e-3
    assert r.x_ref[0, 0] == 0.0 and abs(r.x[0, 0] - np.pi / 60) < 1e-15


def test_pid_anti_windup_under_saturation(table):
    rows, results = table
    assert results[("saturation", "pid")].ok
    assert np.abs(results[("saturation", "pid")].u).max() <= 10.0


def test_errors_name_the_key(capsys):
    assert main(["compare", "paper", "--controllers", "pid,fuzzy-magic"]) == 2
    assert "--controllers: unknown controller 'fuzzy-magic'" in capsys.readouterr().err
    base = Experiment.load("paper").config
    for tab, msg in [
        ({"type": "lqr", "q": [1.0], "r": 0.1}, r"controller.q: expected 2 values, got 1"),
        ({"type": "lqr", "r": -1.0}, r"controller.r: must be > 0, got -1"),
        ({"type": "hybrid"}, r"controller.kp: missing"),
        ({"type": "pid", "kp": -1.0}, r"controller.kp: must be >= 0, got -1"),
        ({"type": "sliding-mode", "phi": 0.0}, r"controller.phi: must be > 0, got 0"),
        ({"type": "wang", "sets": 5, "radius": 0.0}, r"controller.radius: must be > 0, got 0"),
        ({"type": "wang", "centres": [[0.0, 1.0]]}, r"controller.widths: missing"),
        ({"type": "pidd"}, r"controller.type: unknown type 'pidd'.*did you mean 'pid'"),
    ]:
        with pytest.raises(ConfigError, match=msg):
            Experiment.from_dict({**base, "controller": tab})


def test_lqr_gains_come_from_the_riccati_equation():
    from adaptfuzz.design import linearise, lqr
    a, b = linearise(_core.Pendulum())
    np.testing.assert_allclose(a, [[0, 1], [15.77560976, 0]], atol=1e-6)
    k = lqr(a, b, [100.0, 1.0], 0.01)
    np.testing.assert_allclose(k, [111.35936369, 15.88052677], rtol=1e-6)
    assert np.all(np.linalg.eigvals(a - b @ k[None, :]).real < 0)


@pytest.mark.parametrize("name", ALL)
def test_each_baseline_runs_in_continuous_mode(name):
    # continuous time mode: controller (and PID's integral, Wang's Theta-hat) evaluated at every RK4 stage
    exp = Experiment.load("paper")
    cfg = cmp.scenario_config(exp, "nominal", cmp.controller_table(exp, name))
    cfg["simulation"] = {**cfg["simulation"], "mode": "continuous", "t_end": 10.0}
    r = simulate(Experiment.from_dict(cfg))
    assert r.ok and r.metrics["rms_e1_steady"] < 0.025


def test_hybrid_keeps_the_robust_modification():
    exp = Experiment.load("paper")
    table = cmp.controller_table(exp, "hybrid")
    table["modification"] = {"type": "projection", "radius": 5.0}
    r = simulate(exp.with_overrides({"controller": table, "simulation.t_end": 5.0, "metrics.steady_from": 1.0}))
    norms = np.linalg.norm(r.theta, axis=1)
    assert r.ok
    assert norms.max() <= 5.0 + 1e-9
    free = simulate(exp.with_overrides({"controller": cmp.controller_table(exp, "hybrid"), "simulation.t_end": 5.0,
                                        "metrics.steady_from": 1.0}))
    assert np.linalg.norm(free.theta, axis=1).max() > 5.0   # the bound is the modification's doing
