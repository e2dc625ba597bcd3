"""Position-only measurement: ``[controller.estimator]`` and ``[sensor] measured`` in experiment
files, their errors, and the packaged encoder experiment against the full-state paper run."""

import math
import pickle

import numpy as np
import pytest

from adaptfuzz import ConfigError, Experiment, ParameterError, simulate
from adaptfuzz.controllers import Estimator


def encoder(**overrides):
    return Experiment.load("paper-encoder").with_overrides(overrides)


@pytest.mark.parametrize("overrides,msg", [
    ({"controller.estimator.type": "kalman"}, r"controller.estimator.type: unknown type 'kalman'; expected one of difference, high-gain"),
    ({"controller.estimator.tau": -0.01}, r"paper-encoder.toml: controller.estimator.tau: must be >= 0, got -0.01"),
    ({"controller.estimator.epsilon": 0.01}, r"controller.estimator.epsilon: unknown key"),
    ({"controller.estimator": {"type": "high-gain", "epsilon": 0.0}}, r"controller.estimator.epsilon: must be > 0, got 0"),
    ({"controller.estimator": {"type": "high-gain", "epsilon": 0.001}},
     r"controller.estimator.epsilon: must exceed simulation.ts = 0.001 s \(the observer's Euler step\), got 0.001"),
    ({"controller.estimator": {"type": "high-gain", "epsilon": 0.01, "alpha": [1.0]}},
     r"controller.estimator.alpha: must have 2 elements \(one per tracked state\), got 1"),
    ({"controller.estimator": {"type": "high-gain", "epsilon": 0.01, "alpha": [2.0, -1.0]}},
     r"controller.estimator.alpha: element 1 must be > 0, got -1"),
    ({"simulation.mode": "continuous"}, r"controller.estimator: estimates the error once per control period: use simulation.mode = \"sampled\""),
    ({"sensor.measured": [1]}, r"sensor.measured: must include the first tracked state 0 \(the error e_1 is measured\)"),
    ({"sensor.measured": [0, 2]}, r"sensor.measured: state index 2 is out of range for a plant of dimension 2"),
    ({"sensor.measured": [0, 0]}, r"sensor.measured: lists a state twice: \[0, 0\]"),
    ({"sensor.measured": 0}, r"sensor.measured: must be a non-empty list of plant state indices, got 0"),
    ({"sensor.measured": []}, r"sensor.measured: must be a non-empty list of plant state indices, got \[\]"),
    ({"controller.type": "hybrid", "controller.kp": 1.0},
     r"controller.estimator: the hybrid's linear term reads the measured state; use type = \"adaptive-fuzzy\" with an estimator"),
])
def test_bad_estimator_or_measurement_names_the_key(overrides, msg):
    with pytest.raises(ConfigError, match=msg):
        encoder(**overrides)


def test_unmeasured_velocity_needs_an_estimator():
    with pytest.raises(ConfigError, match=r"paper.toml: sensor.measured: tracked state 1 is not measured: give \[controller.estimator\]"):
        Experiment.load("paper").with_overrides({"sensor.measured": [0]})


def test_the_tables_reach_the_core():
    b = encoder().built
    est = b.controller.controller.estimator
    assert (est.kind, dict(est.settings)) == ("difference", {"tau": 0.01})
    assert b.measured == (0,)
    assert Experiment.load("paper").built.measured == (0, 1)
    hg = encoder(**{"controller.estimator": {"type": "high-gain", "epsilon": 0.01}}).built.controller.controller
    assert hg.estimator.kind == "high-gain"
    np.testing.assert_array_equal(hg.estimator_gains, [2.0 / 0.01, 1.0 / 0.01 ** 2])
    assert Experiment.load("paper").built.controller.controller.estimator is None


def test_estimator_factories_validate_and_pickle():
    with pytest.raises(ParameterError, match=r"tau: must be >= 0, got -1"):
        Estimator.difference(tau=-1.0)
    with pytest.raises(ParameterError, match=r"epsilon: must be > 0, got NaN"):
        Estimator.high_gain(epsilon=math.nan)
    c = encoder().built.controller.controller
    c2 = pickle.loads(pickle.dumps(c))
    assert c2 == c and c2.estimator == c.estimator
    assert c != Experiment.load("paper").built.controller.controller


def test_controller_with_estimator_reads_only_e1():
    # the same sequence of e1 with any e2 (even NaN) gives the same u: e2 is estimated inside
    c = encoder().built.controller.controller
    a, b = pickle.loads(pickle.dumps(c)), pickle.loads(pickle.dumps(c))
    for k, e1 in enumerate(0.1 * np.sin(0.01 * np.arange(50))):
        assert a.step([e1, math.nan], ts=1e-3) == b.step([e1, 100.0 * k], ts=1e-3)
    np.testing.assert_array_equal(a.theta, b.theta)


def test_paper_encoder_run_against_the_full_state_run():
    """docs/theory.md, "Position-only measurement": the figures of the packaged encoder run.

    From the quantised angle alone the paper's controller still tracks: steady RMS |e1| within
    10 % of the full-state run's (8.96e-4 against 8.16e-4 rad), max |u| no larger (22.9 against
    23.9 N); the price is a rougher command: its total variation is about 110 times the
    full-state run's and its increment changes sign in about 45 % of the steady periods.
    """
    full = simulate(Experiment.load("paper")).metrics
    enc_r = simulate(Experiment.load("paper-encoder"))
    assert enc_r.status == "ok"
    enc = enc_r.metrics
    assert full["rms_e1_steady"] == pytest.approx(8.16e-4, rel=2e-3)
    assert enc["rms_e1_steady"] == pytest.approx(8.96e-4, rel=1e-2)
    assert enc["rms_e1_steady"] < 1.1 * full["rms_e1_steady"]
    assert enc["max_abs_u"] == pytest.approx(22.86, abs=0.05)
    assert full["max_abs_u"] == pytest.approx(23.90, abs=0.05)
    assert 100 < enc["tv_u"] / full["tv_u"] < 120
    assert 0.44 < enc["chatter_u"] < 0.46 and full["chatter_u"] < 0.003
