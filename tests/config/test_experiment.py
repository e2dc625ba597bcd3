"""Experiment files: every bad input gives a clear error that names the key."""

import math

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import ConfigError, Experiment

BASE = adaptfuzz.Experiment.load("paper").config


def build(**overrides):
    return Experiment.load("paper").with_overrides(overrides)


@pytest.mark.parametrize("overrides,msg", [
    ({"plant.mp": -1.0}, r"paper.toml: plant.mp: must be > 0, got -1"),
    ({"plant.mass": 1.0}, r"plant.mass: unknown key; expected one of friction, g, l, mc, mp$"),
    ({"plant.mpp": 1.0}, r"plant.mpp: unknown key; did you mean 'mp'\?$"),
    ({"plant.mc": "heavy"}, r"plant.mc: must be a number, got str 'heavy'"),
    ({"plant.type": "segway"}, r"plant.type: unknown type 'segway'; expected one of cartpole, companion, dc-motor, duffing, flexible-joint, fmu, gymnasium, maglev, pendulum, python, python-control, rohrs, van-der-pol$"),
    ({"plant.friction.vs": 0.0}, r"plant.friction.vs: must be > 0, got 0"),
    ({"plant.friction.colomb": 1.0}, r"plant.friction.colomb: unknown key"),
    ({"controller.gamma": -5.0}, r"controller.gamma: must be > 0, got -5"),
    ({"controller.gamma": "fast"}, r"controller.gamma: expected a number, got 'fast'"),
    ({"controller.design.poles": [1.0, -5.0]}, r"controller.design.poles: must all have negative real parts"),
    ({"controller.design.poles": [-1.0]}, r"controller.design.poles: must have 2 values"),
    ({"controller.design.q": [1.0, -1.0]}, r"controller.design.q: Q must be positive definite"),
    ({"controller.design.method": "magic"}, r"controller.design.method: unknown method 'magic'"),
    ({"controller.fuzzy.sets": 1}, r"controller.fuzzy.sets: must be >= 2, got 1"),
    ({"controller.fuzzy.spans": [0.5, -2.0]}, r"controller.fuzzy.spans\[1\]: must be > 0, got -2"),
    ({"controller.fuzzy.spans": [0.5]}, r"controller.fuzzy.spans: expected 2 values, got 1"),
    ({"controller.fuzzy.tnorm": "avg"}, r"controller.fuzzy.tnorm: unknown t-norm \"avg\""),
    ({"controller.theta0": "ones"}, r"controller.theta0: must be 'zeros', 'random', 'table' or a list of 25 numbers"),
    ({"controller.theta0": [0.0, 1.0]}, r"controller.theta0: expected 25 values, got 2"),
    ({"controller.seed": -1}, r"controller.seed: must be a non-negative integer"),
    ({"controller.theta0_scale": -0.01}, r"controller.theta0_scale: must be >= 0 and finite, got -0.01"),
    ({"controller.design.q[1]": -1.0}, r"controller.design.q: Q must be positive definite"),
    ({"controller.design.q[2]": 1.0}, r"controller.design.q\[2\]: no such item: the list has 2"),
    ({"controller.gamma.x": 1.0}, r"controller.gamma: is not a table, cannot set a key inside it"),
    ({"controller.type": "magic"}, r"controller.type: unknown type 'magic'"),
    ({"controller.b_hat": 0.0}, r"controller.b_hat: must be nonzero$"),
    ({"simulation.ts": 0.0}, r"simulation.ts: must be > 0, got 0"),
    ({"simulation.substeps": 0}, r"simulation.substeps: must be >= 1, got 0"),
    ({"simulation.theta_every": 0}, r"simulation.theta_every: must be >= 1, got 0"),
    ({"simulation.theta_every": 2.5}, r"simulation.theta_every: must be an integer, got 2.5"),
    ({"simulation.theta_every": True}, r"simulation.theta_every: must be an integer, got True"),
    ({"simulation.mode": "discrete"}, r"simulation.mode: must be \"sampled\" or \"continuous\""),
    ({"simulation.t_end": -1.0}, r"simulation.t_end: must be > 0, got -1"),
    ({"simulation.step": 1.0}, r"simulation.step: unknown key"),
    ({"initial.x0": [0.0]}, r"initial.x0: expected 2 values, got 1"),
    ({"initial.x0": [0.0, "up"]}, r"initial.x0\[1\]: expected a number, got 'up'"),
    ({"reference.type": "square"}, r"reference.type: unknown type 'square'"),
    ({"reference.amplitude": "pi/"}, r"reference.amplitude: must be a number, got str 'pi/'"),
    ({"actuator.saturation": -1.0}, r"actuator.saturation: must be > 0, got -1"),
    ({"sensor.noise_std": [0.1]}, r"sensor.noise_std: must have one value per plant state \(2\), got 1"),
    ({"sensor.noise_std": [0.1, -1.0]}, r"sensor.noise_std: element 1 must be >= 0, got -1"),
    ({"metrics.steady_from": 50.0}, r"metrics.steady_from: must lie in \[0, t_end = 20\)"),
    ({"plants.mp": 1.0}, r"plants: unknown table; did you mean 'plant'\?"),
])
def test_bad_config_names_the_key(overrides, msg):
    with pytest.raises(ConfigError, match=msg):
        build(**overrides)


def test_invalid_toml_names_the_file_and_line(tmp_path):
    p = tmp_path / "broken.toml"
    p.write_text("[plant]\ntype = \"pendulum\"\nmc = = 1\n")
    with pytest.raises(ConfigError, match=r"broken.toml: invalid TOML: .*line 3"):
        Experiment.load(p)


def test_missing_tables(tmp_path):
    p = tmp_path / "empty.toml"
    p.write_text("name = 'x'\n")
    with pytest.raises(ConfigError, match=r"empty.toml: plant: missing table"):
        Experiment.load(p)


def test_unknown_experiment():
    with pytest.raises(ConfigError, match="no packaged experiment or file named 'nope'; packaged: .*paper"):
        Experiment.load("nope")


def test_number_expressions_and_overrides():
    e = Experiment.load("paper")
    assert e.built.x0[0] == pytest.approx(math.pi / 12)
    np.testing.assert_allclose(e.built.reference.value(np.pi / 2), [math.pi / 6])
    e2 = e.with_overrides(["controller.gamma=500", "plant.friction.fc=0.02", "simulation.t_end=2", "metrics.steady_from=1"])
    assert e2.config["controller"]["gamma"] == 500
    assert e2.built.settings.t_end == 2.0
    assert e.config["controller"]["gamma"] == 3000.0  # the original is untouched
    with pytest.raises(ConfigError, match="an override takes key=value"):
        e.with_overrides(["gamma"])


def test_lqr_design_in_toml():
    e = build(**{"controller.design": {"method": "lqr", "lqr_q": [400.0, 1.0], "lqr_r": 1.0, "q": [100.0, 1.0]}})
    k = e.built.controller.meta["gains"]
    assert k[0] == pytest.approx(20.0)
    r = adaptfuzz.simulate(e.with_overrides({"simulation.t_end": 3.0, "metrics.steady_from": 1.0}))
    assert r.status == "ok"
    assert r.metrics["rms_e1_steady"] < 1e-3   # measured 5.9e-4 over [1, 3] s


def test_wang_random_theta0_with_a_negative_seed_is_a_config_error():
    with pytest.raises(ConfigError, match=r"wang.toml: controller.seed: must be a non-negative integer, got -1$"):
        Experiment.load("wang").with_overrides({"controller.theta0": "random", "controller.seed": -1})


def test_b_hat_is_checked_by_the_core_and_reported_at_its_key():
    # the core's ParameterError (field b_hat), prefixed with the table: the loader does not check it itself.
    # b_hat carries the sign of the control direction: a negative one is accepted.
    assert build(**{"controller.b_hat": -1.0}).built.controller.controller.b_hat == -1.0
    with pytest.raises(ConfigError, match=r"paper.toml: controller.b_hat: must be nonzero$"):
        build(**{"controller.b_hat": 0.0})
    with pytest.raises(ConfigError, match=r"paper.toml: controller.b_hat: must be finite, got NaN$"):
        build(**{"controller.b_hat": float("nan")})


def test_breakpoints_partition():
    e = build(**{"controller.fuzzy": {"breakpoints": [[-0.5, -0.1, 0.0, 0.1, 0.5], [-2, -0.5, 0, 0.5, 2]]}})
    np.testing.assert_allclose(e.built.controller.meta["fls"].partitions[0].breakpoints, [-0.5, -0.1, 0.0, 0.1, 0.5])
    with pytest.raises(ConfigError, match=r"controller.fuzzy.breakpoints\[0\]: must be strictly increasing"):
        build(**{"controller.fuzzy": {"breakpoints": [[0.5, 0.1], [-2, 2]]}})
