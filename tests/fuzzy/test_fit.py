"""Fuzzy systems from data: fuzzy c-means, grid and cluster initial systems, least squares (exact for
the right structure), membership parameters fitted by CMA-ES (ordered, inside the range), and
``adaptfuzz fis fit``."""

import numpy as np
import pytest

from adaptfuzz import FuzzySystem, fit, io
from adaptfuzz.errors import ParameterError
from adaptfuzz.cli import main


def known_system(rng, X, order=1, sets=3):
    """A first-order (or constant) Takagi-Sugeno system on a Gaussian grid, random consequents."""
    s = fit.grid_system(X, np.zeros(len(X)), sets=sets, kind="Gaussian", order=order)
    spec = s.spec()
    for t in spec["outputs"][0]["terms"]:
        t["params"] = list(rng.uniform(-3, 3, len(t["params"])))
    spec["outputs"][0]["range"] = (-30.0, 30.0)
    return FuzzySystem(spec)


def out(system, X):
    return np.asarray(system.evaluate(X), dtype=float).reshape(-1)


@pytest.mark.parametrize("order", [0, 1])
def test_least_squares_recovers_a_known_takagi_sugeno_system(order):
    rng = np.random.default_rng(0)
    X = rng.uniform(1, 3, (300, 2))
    true = known_system(rng, X, order)
    fitted = fit.least_squares(true, X, out(true, X), order=order)
    a = np.array([t["params"] for t in true.spec()["outputs"][0]["terms"]])
    b = np.array([t["params"] for t in fitted.spec()["outputs"][0]["terms"]])
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-9)
    Xh = rng.uniform(1, 3, (200, 2))
    np.testing.assert_allclose(out(fitted, Xh), out(true, Xh), rtol=0, atol=1e-9)
    # the regressor reproduces the engine's output with the true consequents
    np.testing.assert_allclose(fit.regressor(true, Xh, order) @ a.reshape(-1), out(true, Xh), rtol=0, atol=1e-12)


def test_memberships_fitted_from_20_percent_perturbed_parameters_reach_1_percent_of_the_range():
    rng = np.random.default_rng(1)
    X, Xh = rng.uniform(1, 3, (300, 2)), rng.uniform(1, 3, (300, 2))
    true = known_system(rng, X)
    y, yh = out(true, X), out(true, Xh)
    spec = true.spec()
    for v in spec["inputs"]:
        for t in v["terms"]:
            t["params"] = [q * (1 + 0.2 * rng.choice([-1, 1])) for q in t["params"]]
    perturbed = FuzzySystem(spec)
    span = np.ptp(yh)
    start = fit.least_squares(perturbed, X, y)
    assert fit.rms(start, Xh, yh) > 0.01 * span          # least squares alone does not get there
    fitted = fit.fit_memberships(perturbed, X, y, budget=600, seed=0)
    assert fit.rms(fitted, Xh, yh) < 0.01 * span
    assert fit.rms(fitted, X, y) < fit.rms(start, X, y)


def test_fitted_triangles_stay_ordered_and_inside_the_range():
    rng = np.random.default_rng(2)
    X = rng.uniform(-1, 1, (200, 1))
    y = np.tanh(3 * X[:, 0]) + 0.1 * X[:, 0]
    start = fit.grid_system(X, y, sets=4, kind="Triangle", order=1)
    fitted = fit.fit_memberships(start, X, y, budget=300, seed=3)
    assert fit.rms(fitted, X, y) <= fit.rms(start, X, y)
    v = fitted.spec()["inputs"][0]
    lo, hi = v["range"]
    moved = False
    for t, t0 in zip(v["terms"], start.spec()["inputs"][0]["terms"]):
        p = t["params"]
        assert p == sorted(p) and lo <= p[0] and p[-1] <= hi
        moved |= p != t0["params"]
    assert moved


def test_fuzzy_c_means_finds_separated_clusters():
    rng = np.random.default_rng(4)
    centres = np.array([[0.0, 0.0], [5.0, 5.0], [0.0, 5.0]])
    data = np.vstack([c + 0.1 * rng.standard_normal((50, 2)) for c in centres])
    v, u = fit.fcm(data, 3, seed=1)
    np.testing.assert_allclose(u.sum(axis=0), 1.0, rtol=0, atol=1e-12)
    found = v[np.argsort(v[:, 0] * 10 + v[:, 1])]
    np.testing.assert_allclose(found, centres[np.argsort(centres[:, 0] * 10 + centres[:, 1])], rtol=0, atol=0.05)
    assert (u.argmax(axis=0).reshape(3, 50) == u.argmax(axis=0).reshape(3, 50)[:, :1]).all()   # each blob one cluster
    with pytest.raises(ParameterError, match=r"clusters: must lie in \[2, 150\]"):
        fit.fcm(data, 1)
    with pytest.raises(ParameterError, match=r"m: the fuzzifier must be > 1"):
        fit.fcm(data, 2, m=1.0)


def test_initial_systems_from_data():
    rng = np.random.default_rng(5)
    X = rng.uniform(-2, 2, (400, 2))
    y = np.sin(X[:, 0]) * np.cos(0.7 * X[:, 1]) + 0.3 * X[:, 1]
    span = np.ptp(y)
    g = fit.grid_system(X, y, sets=[3, 4])
    assert g.n_rules == 12 and fit.rms(g, X, y) < 0.02 * span
    c = fit.cluster_system(X, y, clusters=6, seed=0)
    assert c.n_rules == 6 and fit.rms(c, X, y) < 0.06 * span
    with pytest.raises(ParameterError, match=r"order: 0 \(constant\) or 1 \(linear\)"):
        fit.least_squares(g, X, y, order=2)
    with pytest.raises(ParameterError, match=r"sets: at least 2 per input"):
        fit.grid_system(X, y, sets=[3])
    with pytest.raises(ParameterError, match=r"X has 400 rows, y has 3 values"):
        fit.grid_system(X, y[:3])


def test_cli_fis_fit_writes_the_system_and_its_report(tmp_path, capsys):
    rng = np.random.default_rng(6)
    X = rng.uniform(-2, 2, (200, 2))
    y = np.sin(X[:, 0]) + 0.3 * X[:, 1] ** 2
    data = tmp_path / "data.csv"
    np.savetxt(data, np.column_stack([X, y]), delimiter=",", header="a,b,y", comments="")
    for init, target in (("grid:3", "g.fis"), ("fcm:4", "c.fll")):
        assert main(["fis", "fit", str(data), "--init", init, "--out", str(tmp_path / target), "--budget", "60"]) == 0
        text = capsys.readouterr().out
        assert "fitted: training RMS" in text and "held-out RMS" in text
        assert (tmp_path / target).is_file() and (tmp_path / (target.split(".")[0] + "-fit.png")).is_file()
    # the written file reads back to the system that was fitted
    back = io.read_system(tmp_path / "g.fis")
    assert back.kind == "TakagiSugeno" and back.n_rules == 9
    assert [v.name for v in back.inputs] == ["a", "b"] and back.outputs[0].name == "y"      # the header's names
    # a file as the start: its inputs and antecedents, consequents refitted
    assert main(["fis", "fit", str(data), "--init", str(tmp_path / "c.fll"), "--out", str(tmp_path / "again.fll"), "--budget", "0"]) == 0
    assert "start (least squares)" in capsys.readouterr().out
    again, c = io.read_system(tmp_path / "again.fll"), io.read_system(tmp_path / "c.fll")
    np.testing.assert_allclose(out(again, X), out(c, X), rtol=0, atol=1e-6)
    assert main(["fis", "fit", str(data), "--init", "grid:1"]) == 2
    assert "--init grid:1: sets: at least 2 per input" in capsys.readouterr().err
    one = tmp_path / "one.csv"
    np.savetxt(one, np.column_stack([X[:, 0], y]), delimiter=",")
    assert main(["fis", "fit", str(one), "--init", str(tmp_path / "g.fis")]) == 2
    assert "2 inputs, the data has 1 input columns" in capsys.readouterr().err


def test_every_tunable_kind_is_fitted_and_stays_valid():
    rng = np.random.default_rng(7)
    X = rng.uniform(0, 4, (150, 1))
    y = np.sin(1.5 * X[:, 0])
    spec = fit.grid_system(X, y, sets=3, kind="Triangle").spec()
    lo, hi = spec["inputs"][0]["range"]
    spec["inputs"][0]["terms"] = [
        {"name": "t", "kind": "Trapezoid", "params": [lo, lo, 1.0, 2.0]},
        {"name": "g", "kind": "Gaussian", "params": [2.0, 0.6]},
        {"name": "b", "kind": "Bell", "params": [3.0, 0.8, 2.0]},
    ]
    spec["rule_blocks"][0]["rules"] = [f"if x1 is {t} then y is r{l}" for l, t in enumerate("tgb")]
    spec["outputs"][0]["terms"] = spec["outputs"][0]["terms"][:3]
    start = fit.least_squares(FuzzySystem(spec), X, y)
    fitted = fit.fit_memberships(start, X, y, budget=200, seed=1)
    assert fit.rms(fitted, X, y) < fit.rms(start, X, y)
    t, g, b = fitted.spec()["inputs"][0]["terms"]
    assert t["params"][:2] == [lo, lo] and t["params"] == sorted(t["params"]) and t["params"][-1] <= hi   # shoulder kept
    assert lo <= g["params"][0] <= hi and 0 < g["params"][1] <= hi - lo
    assert lo <= b["params"][0] <= hi and 0 < b["params"][1] <= hi - lo and 0.5 <= b["params"][2] <= 20
