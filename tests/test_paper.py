"""The paper's Section 4 experiment with the packaged defaults."""

import numpy as np
import pytest

import adaptfuzz


@pytest.fixture(scope="module")
def paper():
    return adaptfuzz.simulate(adaptfuzz.Experiment.load("paper"))


def test_status_and_steady_tracking(paper):
    m = paper.metrics
    assert paper.status == "ok"
    assert m["rms_e1_steady"] <= 5e-3
    assert m["max_abs_e1_steady"] <= 1e-2
    assert m["max_abs_u"] <= 30.0


def test_required_metric_keys(paper):
    for k in ("rms_e1_steady", "max_abs_e1_steady", "max_abs_u", "tv_u", "iae", "ise", "itae", "settling_time"):
        assert isinstance(paper.metrics[k], float)
    assert np.isfinite(paper.metrics["tv_u"]) and paper.metrics["tv_u"] > 0


def test_no_chattering_at_the_controller_rate(paper):
    # fraction of control periods where the increment of u reverses, over t >= 5 s
    assert paper.metrics["chatter_u"] < 0.01
    steady = paper.t >= 5
    du = np.diff(paper.u[steady])
    # largest step of u between two control periods stays small against its range
    assert np.max(np.abs(du)) < 0.02 * np.ptp(paper.u[steady])


def test_result_arrays(paper):
    n = round(20.0 / 1e-3) + 1
    assert paper.t.shape == (n,)
    assert paper.x.shape == (n, 2) and paper.x_ref.shape == (n, 2) and paper.e.shape == (n, 2)
    assert paper.theta.shape == (n, 25)
    np.testing.assert_allclose(paper.x_ref[:, 0], np.pi / 6 * np.sin(paper.t), atol=1e-12)
    np.testing.assert_allclose(paper.x_ref[:, 1], np.pi / 6 * np.cos(paper.t), atol=1e-12)
    np.testing.assert_allclose(paper.e, paper.x - paper.x_ref, atol=1e-15)
    np.testing.assert_allclose(paper.x[0], [np.pi / 12, 0.0])
    assert np.all(np.abs(paper.theta[0]) <= 0.01)


def test_reproducible():
    a = adaptfuzz.simulate("paper")
    b = adaptfuzz.simulate("paper")
    np.testing.assert_array_equal(a.u, b.u)
    c = adaptfuzz.simulate("paper", controller__seed=2)
    assert not np.array_equal(a.theta[0], c.theta[0])


def test_gamma_far_too_small_diverges_with_a_time():
    r = adaptfuzz.simulate("paper", controller__gamma=1.0, controller__theta0="zeros")
    assert r.status == "diverged"
    assert 0 < r.diverged_at < 20
    assert "exceeds its bound" in r.reason
    assert np.all(np.isfinite(r.x)) and np.all(np.isfinite(r.u))
    assert r.t[-1] < r.diverged_at <= r.t[-1] + 1e-3 + 1e-12


def test_theta_table_initialisation_runs():
    r = adaptfuzz.simulate("paper", controller__theta0="table", controller__table_scale=2.0)
    assert r.status == "ok"
    assert r.theta[0].reshape(5, 5)[0, 0] == 4.0


def test_result_repr_is_one_line(paper):
    text = repr(paper)
    assert text.startswith("Result('paper', ok, t = 0 .. 20 s, 20001 rows, rms_e1_steady=0.000816")
    assert "\n" not in text and len(text) < 200
