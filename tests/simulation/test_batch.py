"""simulate_many: many experiments in parallel in the core, each equal to its simulate()."""

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz.simulation import simulate_many


def test_many_equals_one_by_one_in_order():
    base = adaptfuzz.Experiment.load("paper").with_overrides({"simulation.t_end": 6.0})
    gammas = [1.0, 3000.0, 300.0, 10.0, 1000.0, 3000.0, 50.0]
    exps = [base.with_overrides({"controller.gamma": g, "controller.theta0": "zeros"}) for g in gammas]
    seen = []
    many = simulate_many(exps, chunk=3, on_result=lambda i, r: seen.append(i))
    assert seen == list(range(len(gammas)))
    for e, r in zip(exps, many):
        one = adaptfuzz.simulate(e)
        assert r.status == one.status and r.diverged_at == one.diverged_at
        np.testing.assert_array_equal(r.x, one.x)
        np.testing.assert_array_equal(r.theta_final, one.theta_final)
        assert r.metrics == one.metrics
    assert [r.status for r in many][:2] == ["diverged", "ok"]


def test_many_keeps_nothing_when_asked_and_validates_chunk():
    exps = [adaptfuzz.Experiment.load("paper").with_overrides({"simulation.t_end": 1.0, "metrics.steady_from": 0.5})] * 3
    got = []
    assert simulate_many(exps, keep=False, on_result=lambda i, r: got.append(r.status)) == []
    assert got == ["ok"] * 3
    with pytest.raises(ValueError, match="chunk: must be >= 1, got 0"):
        simulate_many(exps, chunk=0)


def test_runs_that_reuse_freed_log_blocks_equal_one_by_one():
    # the memory of freed logs goes to the next runs: a run written into the memory of other runs
    # (here of other gammas, some diverged early) equals its own simulate
    base = adaptfuzz.Experiment.load("paper").with_overrides({"simulation.t_end": 2.0, "metrics.steady_from": 1.0})
    first = [base.with_overrides({"controller.gamma": g}) for g in (1.0, 3000.0, 1e9, 300.0)]
    simulate_many(first, chunk=2, keep=False)  # keep=False frees each chunk's logs before the next chunk
    adaptfuzz._core.simulate_batch([adaptfuzz.simulation.run_inputs(e)[0] for e in first])  # freed at once
    exps = [base.with_overrides({"controller.gamma": g}) for g in (500.0, 3000.0, 1e9, 50.0)]
    got = {}
    simulate_many(exps, chunk=2, keep=False, on_result=lambda i, r: got.setdefault(i, r))
    for i, e in enumerate(exps):
        one = adaptfuzz.simulate(e)
        r = got[i]
        assert (r.status, r.diverged_at, r.reason) == (one.status, one.diverged_at, one.reason)
        for name in ("t", "x", "x_ref", "e", "u", "u_cmd", "theta", "theta_t", "E1", "V", "theta_final", "regressor"):
            np.testing.assert_array_equal(getattr(r, name), getattr(one, name), err_msg=name)
        assert r.metrics == one.metrics


def test_batch_binding_names_the_bad_run():
    b = adaptfuzz.Experiment.load("paper").built
    good = dict(plant=b.plant.plant, controller=b.controller.controller, reference=b.reference, x0=b.x0, settings=b.settings)
    with pytest.raises(adaptfuzz.ParameterError, match=r"runs\[1\]: missing key \"settings\""):
        adaptfuzz._core.simulate_batch([good, {k: v for k, v in good.items() if k != "settings"}])
    with pytest.raises(adaptfuzz.ParameterError, match=r"runs\[0\].x0: must have 2 elements"):
        adaptfuzz._core.simulate_batch([{**good, "x0": [0.0, 0.0, 0.0]}])
