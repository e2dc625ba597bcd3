"""The metrics computed in the core equal numpy's formulas bit for bit, and studies keep them
without logs."""

import math

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import _core, metrics
from adaptfuzz.config import Experiment
from adaptfuzz.metrics import KEYS


def numpy_metrics(t, e, u, steady_from, settling_band):
    """The metrics written with numpy (its pairwise sums): what the core must reproduce."""
    e1 = e[:, 0]
    a1 = np.abs(e1)
    steady = t >= steady_from
    out = {}
    if steady.any():
        out["rms_e1_steady"] = float(np.sqrt(np.mean(e1[steady] ** 2)))
        out["max_abs_e1_steady"] = float(np.max(a1[steady]))
        out["rms_e2_steady"] = float(np.sqrt(np.mean(e[steady, 1] ** 2))) if e.shape[1] > 1 else math.nan
    else:
        out["rms_e1_steady"] = out["max_abs_e1_steady"] = out["rms_e2_steady"] = math.inf

    def trapz(y):
        return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t))) if t.size > 1 else 0.0

    out["iae"], out["ise"], out["itae"] = trapz(a1), trapz(e1 ** 2), trapz(t * a1)
    outside = np.nonzero(a1 > settling_band)[0]
    if outside.size == 0:
        out["settling_time"] = float(t[0]) if t.size else 0.0
    elif outside[-1] == t.size - 1:
        out["settling_time"] = math.inf
    else:
        out["settling_time"] = float(t[outside[-1] + 1])
    out["max_abs_u"] = float(np.max(np.abs(u))) if u.size else 0.0
    out["u2_integral"] = trapz(u ** 2)
    out["tv_u"] = float(np.sum(np.abs(np.diff(u))))
    du = np.diff(u[steady]) if steady.sum() > 2 else np.array([])
    s = np.sign(du)
    out["chatter_u"] = float(np.mean(s[1:] * s[:-1] < 0)) if du.size > 1 else 0.0
    return out


def same(a, b):
    return np.float64(a).tobytes() == np.float64(b).tobytes() or (math.isnan(a) and math.isnan(b))


@pytest.mark.parametrize("seed", range(40))
def test_core_metrics_equal_numpy_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(0, 200)) if seed % 4 == 0 else int(rng.integers(200, 30000))
    t = np.cumsum(rng.uniform(5e-4, 1.5e-3, n))
    e = rng.normal(size=(n, int(rng.integers(1, 4)))) * rng.uniform(1e-3, 1.0)
    u = rng.normal(size=n) * 30
    if n and seed % 5 == 1:
        u[: n // 2] = np.round(u[: n // 2])  # repeated values: zero increments in the chatter measure
    steady_from = float(rng.uniform(0.0, t[-1] if n else 1.0))
    want = numpy_metrics(t, e, u, steady_from, 0.5)
    got = metrics.compute(t, e, u, steady_from=steady_from, settling_band=0.5)
    assert list(got) == list(KEYS)
    bad = {k: (want[k], got[k]) for k in KEYS if not same(want[k], got[k])}
    assert not bad


def test_a_study_chunk_keeps_the_metrics_of_the_full_logs():
    from adaptfuzz.simulation import run_chunk, run_inputs, summary

    exps = [Experiment.load("paper").with_overrides({"controller.gamma": g, "simulation.t_end": 6.0})
            for g in (300.0, 3000.0, 1e12)]
    inputs = [run_inputs(e, thin=True) for e in exps]
    _, found = run_chunk([a for a, _ in inputs], [w for _, w in inputs])
    for exp, f in zip(exps, found):
        r = adaptfuzz.simulate(exp)
        s = summary(r)
        assert (f["status"], f["diverged_at"], f["reason"], f["verdict"]) == (s["status"], s["diverged_at"], s["reason"], s["verdict"])
        assert all(same(f["metrics"][k], s["metrics"][k]) for k in KEYS), (f["metrics"], s["metrics"])
    assert {f["status"] for f in found} == {"ok", "diverged"}


def test_bad_shapes_are_named():
    with pytest.raises(ValueError, match="as many rows"):
        _core.metrics([0.0, 1.0], [[0.0], [1.0], [2.0]], [0.0, 1.0])
