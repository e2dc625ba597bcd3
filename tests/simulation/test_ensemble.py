"""simulate_many on the core's ensemble: each run equals the same run alone, bit for bit, and the
thinned logs of a large batch are the full logs' rows with the full logs' metrics."""

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz.errors import ConfigError

SHORT = {"simulation.t_end": 1.5, "metrics.steady_from": 0.5}

#: Paper runs that differ in what an ensemble lets differ per run (Gamma, Theta-hat(0), x0,
#: friction, noise and its seed, actuator), plus one that diverges and one of another shape.
VARIANTS = [
    {"controller.gamma": 500.0},
    {"controller.gamma": 3000.0, "controller.seed": 7},
    {"initial.x0": [0.4, 0.0], "plant.friction.fc": 0.05},
    {"controller.gamma": 1e7, "initial.x0": [1.3, 0.0]},
    {"controller.seed": 3, "plant.mp": 0.12},
    {"controller.gamma": 2000.0, "simulation.t_end": 1.0},
]

@pytest.fixture(autouse=True)
def lanes(monkeypatch):
    monkeypatch.setenv(adaptfuzz.simulation.ENSEMBLE_VARIABLE, "1")


FIELDS = ("t", "x", "x_ref", "e", "u", "u_cmd", "theta", "theta_t", "E1", "V", "theta_final")


def experiments():
    base = adaptfuzz.Experiment.load("paper").with_overrides(SHORT)
    return [base.with_overrides(v) for v in VARIANTS]


def test_each_run_of_the_batch_is_the_run_alone():
    exps = experiments()
    many = adaptfuzz.simulate_many(exps)
    assert len(many) == len(exps)
    assert any(not r.ok for r in many) and any(r.ok for r in many)
    for exp, got in zip(exps, many):
        want = adaptfuzz.simulate(exp)
        assert (got.status, got.diverged_at, got.reason) == (want.status, want.diverged_at, want.reason)
        for f in FIELDS:
            np.testing.assert_array_equal(getattr(got, f), getattr(want, f), err_msg=f)
        assert got.metrics == want.metrics


def test_thinned_logs_are_the_full_rows_with_the_full_metrics():
    exps = experiments()
    full = adaptfuzz.simulate_many(exps, full_logs=True)
    thin = adaptfuzz.simulate_many(exps, full_logs=False)
    every = adaptfuzz.simulation.THIN_EVERY
    for f, t in zip(full, thin):
        n = len(f.t)
        rows = sorted(set(range(0, n, every)) | {n - 1})
        np.testing.assert_array_equal(t.t, f.t[rows])
        np.testing.assert_array_equal(t.x, f.x[rows])
        np.testing.assert_array_equal(t.u, f.u[rows])
        assert t.metrics == f.metrics and t.verdict == f.verdict and t.status == f.status
        np.testing.assert_array_equal(t.theta_final, f.theta_final)
        assert len(t.theta_t) < len(f.theta_t) or len(f.theta_t) <= 1


def test_the_switch_reads_the_environment(monkeypatch):
    assert adaptfuzz.simulation.use_ensemble()
    monkeypatch.setenv(adaptfuzz.simulation.ENSEMBLE_VARIABLE, "0")
    assert not adaptfuzz.simulation.use_ensemble()
    monkeypatch.delenv(adaptfuzz.simulation.ENSEMBLE_VARIABLE)
    assert not adaptfuzz.simulation.use_ensemble()


def test_lanes_or_not_the_same_bits():
    runs = [adaptfuzz.simulation.run_inputs(e)[0] for e in experiments()]
    a = adaptfuzz._core.simulate_batch(runs, windows=[(0.5, 0.01)] * len(runs), lanes=True)
    b = adaptfuzz._core.simulate_batch(runs, windows=[(0.5, 0.01)] * len(runs), lanes=False)
    assert a == b


def test_full_logs_must_be_a_bool_or_none():
    with pytest.raises(ConfigError, match="full_logs: must be True, False or None, got 'yes'"):
        adaptfuzz.simulate_many(experiments()[:1], full_logs="yes")
