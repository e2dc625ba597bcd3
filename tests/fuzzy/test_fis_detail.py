"""Inference detail (``evaluate(X, detail=True)``) against independent computations from membership
calls, the rule table of ``adaptfuzz fis eval --explain``, and the rule viewer and coverage figures."""

from __future__ import annotations

import numpy as np
import pytest

from adaptfuzz import io
from adaptfuzz.cli import main
from adaptfuzz.errors import AdaptfuzzError
from adaptfuzz.plotting import fuzzy as fplot

TIPPER = """Engine: tipper
InputVariable: service
  range: 0 10
  term: poor Gaussian 0 1.5
  term: good Gaussian 5 1.5
  term: excellent Gaussian 10 1.5
InputVariable: food
  range: 0 10
  term: rancid Trapezoid 0 0 1 3
  term: delicious Trapezoid 7 9 10 10
OutputVariable: tip
  range: 0 30
  aggregation: Maximum
  defuzzifier: Centroid 200
  term: cheap Triangle 0 5 10
  term: average Triangle 10 15 20
  term: generous Triangle 20 25 30
RuleBlock:
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  rule: if service is poor or food is rancid then tip is cheap
  rule: if service is good then tip is average
  rule: if service is excellent or food is delicious then tip is generous with 0.5
"""

GAPS = """Engine: gaps
InputVariable: a
  range: 0 1
  term: low Triangle 0 0.2 0.45
  term: high Triangle 0.55 0.8 1
InputVariable: b
  range: 0 1
  term: low Triangle 0 0.25 0.5
  term: high Triangle 0.5 0.75 1
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: -1
  term: small Triangle 0 0.25 0.5
  term: large Triangle 0.5 0.75 1
RuleBlock:
  conjunction: Minimum
  implication: Minimum
  rule: if a is low and b is low then y is small
  rule: if a is high and b is high then y is large
  rule: if a is high and b is low then y is small
"""

SUGENO = """Engine: ts
InputVariable: x
  range: 0 1
  term: low Triangle 0 0 1
  term: high Triangle 0 1 1
OutputVariable: y
  range: -5 5
  defuzzifier: WeightedAverage TakagiSugeno
  term: a Linear 2 1
  term: b Constant -3
RuleBlock:
  conjunction: Minimum
  rule: if x is low then y is a
  rule: if x is very high then y is b
"""


@pytest.fixture
def tipper():
    return io.loads_fll(TIPPER, "tipper.fll")


def rows(system, n, seed=3):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(*v.range, n) for v in system.inputs])


def test_mamdani_detail_matches_membership_calls(tipper):
    X = rows(tipper, 25)
    d = tipper.evaluate(X, detail=True)
    np.testing.assert_array_equal(d["y"], tipper.evaluate(X))
    assert d["inputs"] == ["service", "food"] and d["outputs"] == ["tip"] and len(d["rules"]) == 3
    m = {(v, t): tipper.membership(v, t, X[:, k]) for k, v in enumerate(["service", "food"])
         for t in ([x.terms for x in tipper.inputs][k])}
    for k, v in enumerate(tipper.inputs):
        for j, t in enumerate(v.terms):
            np.testing.assert_allclose(d["membership"][v.name][:, j], m[(v.name, t)], rtol=0, atol=1e-15)
    # the rules, by hand: or = maximum, weight 0.5 on the third
    want = np.column_stack([np.maximum(m[("service", "poor")], m[("food", "rancid")]), m[("service", "good")],
                            0.5 * np.maximum(m[("service", "excellent")], m[("food", "delicious")])])
    np.testing.assert_allclose(d["activation"], want, rtol=0, atol=1e-15)
    # a rule fires at fuzzylite's threshold 1e-6 and above
    np.testing.assert_allclose(d["firing"], np.where(want >= 1e-6, want, 0.0), rtol=0, atol=1e-15)
    for k in range(3):
        np.testing.assert_allclose(d["firing"][k], tipper.firing(X[k]), rtol=0, atol=1e-15)
    # the aggregated set: max over rules of min(firing, consequent term), on the centroid's midpoints
    g = d["grid"]["tip"]
    np.testing.assert_allclose(g, 0.0 + (np.arange(200) + 0.5) * 30.0 / 200, rtol=0, atol=1e-12)
    terms = [tipper.membership("tip", t, g) for t in ["cheap", "average", "generous"]]
    agg = np.max([np.minimum(d["firing"][:, [r]], terms[r][None, :]) for r in range(3)], axis=0)
    np.testing.assert_allclose(d["aggregated"]["tip"], agg, rtol=0, atol=1e-15)
    np.testing.assert_allclose(d["term_degree"]["tip"], d["firing"], rtol=0, atol=1e-15)  # one rule per term
    assert np.isnan(d["term_value"]["tip"]).all()
    # the output is the centroid of that set
    np.testing.assert_allclose(d["y"][:, 0], agg @ g / agg.sum(axis=1), rtol=1e-12)
    assert not d["fell_back"].any() and d["fell_back"].dtype == bool


def test_one_row_and_errors(tipper):
    d = tipper.evaluate([3.0, 8.0], detail=True)
    assert d["y"].shape == (1, 1) and d["activation"].shape == (1, 3) and d["aggregated"]["tip"].shape == (1, 200)
    with pytest.raises(AdaptfuzzError, match="X: must have 2 columns"):
        tipper.evaluate(np.zeros((3, 3)), detail=True)
    with pytest.raises(AdaptfuzzError, match="X: must have 2 values"):
        tipper.evaluate([1.0], detail=True)


def test_sugeno_terms_and_fallback():
    s = io.loads_fll(SUGENO, "ts.fll")
    X = np.linspace(0, 1, 11)[:, None]
    d = s.evaluate(X, detail=True)
    assert d["grid"] == {} and d["aggregated"] == {}
    low, high = s.membership("x", "low", X[:, 0]), s.membership("x", "high", X[:, 0])
    np.testing.assert_allclose(d["firing"], np.column_stack([low, high ** 2]) * (np.column_stack([low, high ** 2]) > 0), atol=1e-15)
    w, z = d["term_degree"]["y"], d["term_value"]["y"]
    np.testing.assert_allclose(z[:, 0], np.where(low > 0, 2 * X[:, 0] + 1, np.nan))
    np.testing.assert_allclose(z[:, 1], np.where(high > 0, -3.0, np.nan))
    np.testing.assert_allclose(d["y"][:, 0], np.nansum(w * z, axis=1) / w.sum(axis=1), rtol=1e-12)
    # where no rule fires: the gaps system takes its default, and detail says so
    g = io.loads_fll(GAPS, "gaps.fll")
    X = rows(g, 400)
    d = g.evaluate(X, detail=True)
    _, counts = g.evaluate_counting(X)
    assert d["fell_back"][:, 0].sum() == counts[0] > 0
    assert (d["y"][d["fell_back"][:, 0], 0] == -1).all()
    assert (d["aggregated"]["y"][d["fell_back"][:, 0]] == 0).all()
    assert (d["firing"][d["fell_back"][:, 0]] == 0).all()


def test_explain_sorts_rules_and_names_the_close_ones(capsys):
    path_ok = ["fis", "eval", "-", "--input", "3,8", "--explain"]
    import tempfile, pathlib
    with tempfile.TemporaryDirectory() as tmp:
        t = pathlib.Path(tmp) / "tipper.fll"
        t.write_text(TIPPER)
        path_ok[2] = str(t)
        assert main(path_ok) == 0
        out = capsys.readouterr().out
        lines = out.splitlines()
        assert lines[0].startswith("input service = 3: poor 0.1353, good 0.4111")
        ranks = [int(ln.split()[0]) for ln in lines if ln[:4].strip().isdigit()]
        assert ranks == [2, 3, 1]  # 0.411, 0.5 x 0.5 = 0.25, 0.135
        assert "output tip = " in out
        gap = pathlib.Path(tmp) / "gaps.fll"
        gap.write_text(GAPS)
        assert main(["fis", "eval", str(gap), "--input", "0.5,0.3", "--explain"]) == 0
        out = capsys.readouterr().out
        assert "no rule fired" in out
        # a moves from 0.5 to where low or high starts (0.45 / 0.55): 0.05 + a grid step at most
        close = [ln for ln in out.splitlines() if ln.startswith("  rule")]
        assert close[0].startswith("  rule 1: fires with a = 0.44") and "rule 3: fires with a = 0.55" in close[1]
        assert "no single input moves it to fire" in close[2]
        assert main(["fis", "eval", str(gap), "--input", "0.5,0.3", "--input", "1,1", "--explain"]) == 2
        assert "--explain: give one input row" in capsys.readouterr().err


def test_rule_viewer_and_coverage_figures(tmp_path, tipper):
    fig = fplot.rule_viewer(tipper, [3.0, 8.0])
    axes = fig.get_axes()
    assert len(axes) == (3 + 1) * 3
    # the input marker of each rule row sits at the input
    lines = [ln for ln in axes[0].get_lines() if len(set(ln.get_xdata())) == 1]
    assert lines and lines[0].get_xdata()[0] == 3.0
    assert axes[-1].get_xlabel() == f"tip = {tipper.evaluate([3.0, 8.0])[0]:.4g} (unit not given)"   # a file carries no units
    g = io.loads_fll(GAPS, "gaps.fll")
    fig = fplot.coverage(g, points=41)
    assert "no rule fired on" in fig.axes[0].get_title()
    share = float(fig.axes[0].get_title().split("on ")[1].split(" %")[0])
    X = np.array([[a, b] for b in np.linspace(0, 1, 41) for a in np.linspace(0, 1, 41)])
    assert share == pytest.approx(100 * g.evaluate(X, detail=True)["fell_back"].mean(), abs=0.05)
    with pytest.raises(ValueError, match="x: 1 values"):
        fplot.rule_viewer(tipper, [1.0])
    f = tmp_path / "gaps.fll"
    f.write_text(GAPS)
    assert main(["fis", "plot", str(f), "--out", str(tmp_path / "figs"), "--input", "0.5,0.3"]) == 0
    for name in ["rules.png", "coverage_y.png", "surface_y.png"]:
        assert (tmp_path / "figs" / name).stat().st_size > 5000
    assert main(["fis", "plot", str(f), "--out", str(tmp_path / "figs"), "--input", "0.5"]) == 2
