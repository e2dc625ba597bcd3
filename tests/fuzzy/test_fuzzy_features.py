"""The fuzzy engine's terms, norms, hedges, functions and defuzzifiers beyond the common set:
Arc, SemiEllipse, scikit-fuzzy's piecewise family, heights on Discrete and Function,
NormFunction and HedgeFunction, fuzzylite's comparison functions and ``%`` by dialect, exact
defuzzification and scikit-fuzzy's operations on sampled sets.

Expected values are worked out by hand or from the peers' documented definitions; the installed
pyfuzzylite and scikit-fuzzy are a cross-check only (skipped when absent).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from adaptfuzz import fuzzy, io
from adaptfuzz.errors import AdaptfuzzError


def one_input(kind: str, params: list[float], lo: float = -5.0, hi: float = 5.0, text: str = ""):
    """A system whose input ``u`` has the one term ``t``."""
    spec = {
        "name": "t",
        "inputs": [{"name": "u", "range": (lo, hi), "terms": [{"name": "t", "kind": kind, "params": params, "text": text}]}],
        "outputs": [{"name": "y", "range": (0.0, 1.0), "defuzzifier": "WeightedAverage TakagiSugeno",
                     "terms": [{"name": "c", "kind": "Constant", "params": [1.0]}]}],
        "rule_blocks": [{"rules": ["if u is t then y is c"]}],
    }
    return fuzzy.FuzzySystem(spec)


X = np.array([-np.inf, -6.0, -2.0, -1.0, -0.5, 0.0, 0.25, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 9.0, np.inf, np.nan])


def test_arc_and_semi_ellipse_by_hand():
    # Arc 0 2: a quarter circle centred at (2, 0) of radius 2; 1 beyond its end
    arc = one_input("Arc", [0.0, 2.0])
    got = arc.membership("u", "t", [-1.0, 0.0, 1.0, 2.0, 3.0, np.inf, np.nan])
    np.testing.assert_allclose(got[:6], [0.0, 0.0, math.sqrt(3) / 2, 1.0, 1.0, 1.0], rtol=0, atol=1e-15)
    assert np.isnan(got[6])
    # SemiEllipse -1 3 at height 0.8: 0.8 sqrt(4 - (x - 1)^2) / 2
    se = one_input("SemiEllipse", [-1.0, 3.0, 0.8])
    x = np.array([-2.0, -1.0, 0.0, 1.0, 2.5, 3.0, 4.0])
    want = np.where((x >= -1) & (x <= 3), 0.8 * np.sqrt(np.clip(4 - (x - 1) ** 2, 0, None)) / 2, 0.0)
    np.testing.assert_allclose(se.membership("u", "t", x), want, rtol=0, atol=1e-15)


def test_ramp_of_equal_ends_is_nan_as_in_fuzzylite():
    assert np.isnan(one_input("Ramp", [1.0, 1.0]).membership("u", "t", [0.0, 1.0, 2.0, np.inf])).all()


def test_heights_of_discrete_and_function():
    d = one_input("Discrete", [0.0, 0.0, 2.0, 1.0, 0.5])
    np.testing.assert_allclose(d.membership("u", "t", [-1.0, 1.0, 2.0, 3.0]), [0.0, 0.25, 0.5, 0.5], rtol=0, atol=0)
    f = one_input("Function", [0.5], text="u / 10")
    np.testing.assert_allclose(f.membership("u", "t", [2.0, 4.0]), [0.1, 0.2], rtol=1e-15)
    with pytest.raises(AdaptfuzzError, match="a Function's height cannot be written in FLL"):
        io.dumps_fll(f)
    with pytest.raises(AdaptfuzzError, match=r"height must be in \[0, 1\]"):
        one_input("Discrete", [0.0, 0.0, 2.0, 1.0, 2.0])


@pytest.mark.parametrize("kind, params", [("Arc", "0 2"), ("Arc", "3 -1 0.7"), ("SemiEllipse", "-1 3 0.8"),
                                          ("Discrete", "0 0 1 1 3 0.2 0.6"), ("Ramp", "1 1"), ("Ramp", "2 -1 0.5")])
def test_terms_agree_with_pyfuzzylite(kind, params):
    fl = pytest.importorskip("fuzzylite")
    ours = one_input(kind, [float(p) for p in params.split()]).membership("u", "t", X)
    term = getattr(fl, kind)("t")
    term.configure(params)
    with np.errstate(all="ignore"):
        theirs = np.asarray(term.membership(X), dtype=float)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-15, equal_nan=True)


ARC_TSUKAMOTO = """Engine: arc
InputVariable: u
  enabled: true
  range: 0 1
  term: low Triangle 0 0 1
  term: high Triangle 0 1 1
OutputVariable: y
  enabled: true
  range: -3 3
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  term: up Arc -2 2 0.9
  term: down Arc 3 0
RuleBlock:
  conjunction: none
  implication: none
  activation: General
  rule: if u is low then y is up
  rule: if u is high then y is down
"""


def test_arc_tsukamoto_inverse():
    s = io.loads_fll(ARC_TSUKAMOTO, "arc.fll")
    u = np.linspace(0.05, 0.95, 19)
    # x = c -+ sqrt(r^2 - (w r / h)^2), c = end, r = end - start
    w1, w2 = 1 - u, u
    z1 = 2 - np.sqrt(16 - (w1 * 4 / 0.9) ** 2)
    z2 = 0 + np.sqrt(9 - (w2 * 3) ** 2)
    want = np.where(np.isnan(z1), np.nan, (w1 * z1 + w2 * z2) / (w1 + w2))
    got = s.evaluate(u[:, None])[:, 0]
    np.testing.assert_allclose(got, want, rtol=1e-13, equal_nan=True)
    fl = pytest.importorskip("fuzzylite")
    engine = fl.FllImporter().from_string(ARC_TSUKAMOTO)
    for ui, yi in zip(u, got):
        engine.input_variable("u").value = ui
        engine.process()
        assert np.asarray(engine.output_variable("y").value, dtype=float).item() == pytest.approx(yi, rel=1e-12, nan_ok=True)


@given(st.floats(0.0, 3.0), st.floats(0.05, 2.0), st.floats(0.0, 3.0), st.lists(st.floats(-10, 10), min_size=5, max_size=40))
@settings(max_examples=40, deadline=None)
def test_piecewise_family_is_scikit_fuzzy(a, w, p, xs):
    skf = pytest.importorskip("skfuzzy")
    x = np.sort(np.asarray(xs))
    abc = [a - w, a, a + p + 0.01]
    np.testing.assert_allclose(one_input("Piecewise", abc, -20, 20).membership("u", "t", x), skf.piecemf(x, abc), rtol=0, atol=1e-14)
    np.testing.assert_allclose(one_input("InversePiecewise", abc, -20, 20).membership("u", "t", x), skf.ipiecemf(x, abc), rtol=0, atol=1e-14)
    efg = [abc[2] + 1, abc[2] + 2, abc[2] + 3]
    np.testing.assert_allclose(one_input("GeneralPiecewise", abc + efg, -20, 20).membership("u", "t", x),
                               skf.gpiecemf(x, abc, efg), rtol=0, atol=1e-14)


def test_piecewise_rejects_what_scikit_fuzzy_cannot_compute():
    with pytest.raises(AdaptfuzzError, match=r"Piecewise needs a < b <= c with b >= 0 and c > 0, got \[2, 1, 4\]"):
        one_input("Piecewise", [2.0, 1.0, 4.0])


MAMDANI = """Engine: m
InputVariable: a
  enabled: true
  range: 0 1
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
InputVariable: b
  enabled: true
  range: 0 1
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
OutputVariable: y
  enabled: true
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  term: small Triangle 0 0.25 0.5
  term: big Triangle 0.5 0.75 1
RuleBlock:
  conjunction: {conj}
  disjunction: {disj}
  implication: Minimum
  activation: General
  rule: if a is {hedge} lo and b is lo then y is small
  rule: if a is hi or b is hi then y is big
"""


def test_norm_functions_in_fll_equal_the_norms_they_spell():
    rng = np.random.default_rng(7)
    X2 = rng.uniform(0, 1, (50, 2))
    named = io.loads_fll(MAMDANI.format(conj="AlgebraicProduct", disj="AlgebraicSum", hedge="very"), "n.fll")
    text = MAMDANI.format(conj="NormFunction a * b", disj="NormFunction a + b - a * b", hedge="very")
    spelt = io.loads_fll(text, "f.fll")
    np.testing.assert_array_equal(spelt.evaluate(X2), named.evaluate(X2))
    again = io.loads_fll(io.dumps_fll(spelt), "again.fll")
    assert "conjunction: NormFunction a * b" in io.dumps_fll(spelt)
    assert again.spec()["rule_blocks"][0]["disjunction"] == "NormFunction a + b - a * b"
    np.testing.assert_array_equal(again.evaluate(X2), named.evaluate(X2))
    with pytest.raises(AdaptfuzzError, match=r"unknown variable \"c\""):
        io.loads_fll(MAMDANI.format(conj="NormFunction a * c", disj="Maximum", hedge="very"), "bad.fll")
    # .fis and FCL have no NormFunction: the writers refuse rather than write another norm
    for dumps in (io.dumps_fis, io.dumps_fcl):
        with pytest.raises(AdaptfuzzError, match=r"conjunction 'NormFunction a \* b' has no (\.fis|FCL) form"):
            dumps(spelt)


def test_hedge_functions_from_python():
    spec = io.loads_fll(MAMDANI.format(conj="Minimum", disj="Maximum", hedge="very very"), "v.fll").spec()
    quartic = dict(spec, hedges={"quartic": "x ^ 4"})
    quartic["rule_blocks"] = [dict(spec["rule_blocks"][0], rules=[r.replace("very very", "quartic") for r in spec["rule_blocks"][0]["rules"]])]
    q = fuzzy.FuzzySystem(quartic)
    X2 = np.random.default_rng(3).uniform(0, 1, (40, 2))
    np.testing.assert_allclose(q.evaluate(X2), fuzzy.FuzzySystem(spec).evaluate(X2), rtol=1e-15)
    assert q.spec()["hedges"] == {"quartic": "x ^ 4"}
    with pytest.raises(AdaptfuzzError, match=r"hedge \"very\": name is a built-in hedge"):
        fuzzy.FuzzySystem(dict(spec, hedges={"very": "x"}))
    # .fll has no HedgeFunction; the writer keeps one as an Engine line of its own
    text = io.dumps_fll(q)
    assert "  hedge: quartic HedgeFunction x ^ 4" in text
    np.testing.assert_array_equal(io.loads_fll(text, "q.fll").evaluate(X2), q.evaluate(X2))
    with pytest.raises(AdaptfuzzError, match="hedge: expected 'hedge: NAME HedgeFunction EXPRESSION'"):
        io.loads_fll(text.replace("HedgeFunction", "Hedge"), "bad.fll")
    with pytest.raises(AdaptfuzzError, match=r"hedge functions \(quartic\) have no FCL form"):
        io.dumps_fcl(q)


REMAINDER = """Engine: r
InputVariable: u
  enabled: true
  range: -1 1
  term: all Rectangle -1 1
OutputVariable: y
  enabled: true
  range: -1 1
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  term: f Function {expr}
RuleBlock:
  conjunction: none
  implication: none
  activation: General
  rule: if u is all then y is f
"""


def test_remainder_by_dialect_and_comparison_functions():
    u = np.array([-0.95, -0.7, -0.3, 0.0, 0.3, 0.7, 0.95])
    text = REMAINDER.format(expr="u % 0.3")
    cpp = io.loads_fll(text, "r.fll").evaluate(u[:, None])[:, 0]
    py = io.loads_fll(text, "r.fll", dialect="pyfuzzylite").evaluate(u[:, None])[:, 0]
    np.testing.assert_allclose(cpp, np.fmod(u, 0.3), rtol=0, atol=1e-15)
    np.testing.assert_allclose(py, np.remainder(u, 0.3), rtol=0, atol=1e-15)
    cmp = io.loads_fll(REMAINDER.format(expr="ge(u, 0) - lt(u, -0.5) + eq(u, 0.3)"), "c.fll").evaluate(u[:, None])[:, 0]
    np.testing.assert_array_equal(cmp, (u >= 0) * 1.0 - (u < -0.5) + (u == 0.3))
    with pytest.raises(AdaptfuzzError, match="dialect: must be 'fuzzylite' or 'pyfuzzylite'"):
        io.loads_fll(text, "r.fll", dialect="matlab")
    fl = pytest.importorskip("fuzzylite")
    engine = fl.FllImporter().from_string(text)
    for ui, yi in zip(u, py):
        engine.input_variable("u").value = ui
        engine.process()
        assert np.asarray(engine.output_variable("y").value, dtype=float).item() == pytest.approx(yi, abs=1e-15)


def triangle_system(defuzzifier: str, a=0.0, b=2.0, c=10.0):
    """One rule at full degree: the output set is the triangle (a, b, c) on [0, 10]."""
    return fuzzy.FuzzySystem({
        "name": "tri",
        "inputs": [{"name": "u", "range": (0.0, 1.0), "terms": [{"name": "all", "kind": "Rectangle", "params": [0.0, 1.0]}]}],
        "outputs": [{"name": "y", "range": (0.0, 10.0), "aggregation": "Maximum", "defuzzifier": defuzzifier,
                     "terms": [{"name": "t", "kind": "Triangle", "params": [a, b, c]}]}],
        "rule_blocks": [{"implication": "Minimum", "rules": ["if u is all then y is t"]}],
    })


def test_exact_defuzzification_of_a_triangle_is_its_closed_form():
    # the triangle (0, 2, 10) has area 5; right of x its area is (10 - x)^2 / 16, which is 2.5
    # at x = 10 - sqrt(40)
    x = 10 - math.sqrt(40)
    ex = triangle_system("Bisector exact").evaluate([[0.5]])[0, 0]
    assert abs(ex - x) <= 1e-12 * x
    assert abs(triangle_system("Centroid exact").evaluate([[0.5]])[0, 0] - 4.0) <= 4e-12
    for d, want in [("SmallestOfMaximum", 2.0), ("LargestOfMaximum", 2.0), ("MeanOfMaximum", 2.0)]:
        assert triangle_system(f"{d} exact").evaluate([[0.5]])[0, 0] == pytest.approx(want, rel=1e-12)
    # sampled at 2^20 cells the bisector misses by about a cell; exact does not
    sampled = triangle_system(f"Bisector {2 ** 20}").evaluate([[0.5]])[0, 0]
    assert abs(sampled - x) > 1e3 * abs(ex - x)
    assert triangle_system("Centroid exact").spec()["outputs"][0]["defuzzifier"] == "Centroid exact"
    text = io.dumps_fll(triangle_system("Centroid exact"))
    assert "defuzzifier: Centroid exact" in text and io.loads_fll(text, "t.fll").evaluate([[0.5]])[0, 0] == pytest.approx(4.0, rel=1e-12)
    for dumps in (io.dumps_fis, io.dumps_fcl):
        with pytest.raises(AdaptfuzzError, match="exact defuzzification has no (.fis|FCL) form"):
            dumps(triangle_system("Centroid exact"))


@given(st.lists(st.tuples(st.floats(0, 8), st.floats(0.1, 3), st.floats(0, 2), st.floats(0.1, 3)), min_size=1, max_size=4),
       st.floats(0.0, 1.0))
@settings(max_examples=25, deadline=None)
def test_exact_is_the_limit_of_sampling(shapes, u):
    terms = [{"name": f"t{i}", "kind": "Trapezoid", "params": [a, a + w1, a + w1 + p, a + w1 + p + w2]}
             for i, (a, w1, p, w2) in enumerate(shapes)]
    ins = [{"name": "t", "kind": "Triangle", "params": [0.0, i / max(len(shapes) - 1, 1), 1.0]} for i in range(len(shapes))]

    def system(d):
        return fuzzy.FuzzySystem({
            "name": "r",
            "inputs": [{"name": "u", "range": (0.0, 1.0), "terms": [dict(t, name=f"s{i}") for i, t in enumerate(ins)]}],
            "outputs": [{"name": "y", "range": (-1.0, 16.0), "aggregation": "Maximum", "defuzzifier": d, "terms": terms}],
            "rule_blocks": [{"implication": "Minimum", "rules": [f"if u is s{i} then y is t{i}" for i in range(len(shapes))]}],
        })

    for d in ["Centroid", "Bisector"]:
        ex = system(f"{d} exact").evaluate([[u]])[0, 0]
        coarse, fine = (system(f"{d} {n}").evaluate([[u]])[0, 0] for n in (2 ** 10, 2 ** 16))
        if np.isnan(ex):
            assert np.isnan(fine)
            continue
        # the sampled value converges on the exact one
        assert abs(fine - ex) <= 17.0 / 2 ** 16 + 1e-12
        assert abs(fine - ex) <= abs(coarse - ex) + 17.0 / 2 ** 16


def test_exact_refuses_smooth_terms():
    with pytest.raises(AdaptfuzzError, match=r"Centroid exact needs piecewise-linear terms .* not Gaussian"):
        fuzzy.FuzzySystem({
            "name": "g", "inputs": [{"name": "u", "range": (0.0, 1.0), "terms": [{"name": "a", "kind": "Rectangle", "params": [0.0, 1.0]}]}],
            "outputs": [{"name": "y", "range": (0.0, 1.0), "aggregation": "Maximum", "defuzzifier": "Centroid exact",
                         "terms": [{"name": "g", "kind": "Gaussian", "params": [0.5, 0.1]}]}],
            "rule_blocks": [{"implication": "Minimum", "rules": ["if u is a then y is g"]}],
        })


# degrees in steps of 1e-3: scikit-fuzzy divides the moment by max(area, machine epsilon), which
# is off for sets of an area below 1e-16 (the engine's centroid is the true one there)
@given(st.lists(st.integers(0, 1000).map(lambda k: k / 1000), min_size=3, max_size=30), st.floats(-3, 3), st.floats(0.05, 0.95))
@settings(max_examples=60, deadline=None)
def test_sampled_set_operations_are_scikit_fuzzy(mf, x0, level):
    skf = pytest.importorskip("skfuzzy")
    mfx = np.asarray(mf)
    x = np.linspace(-2.0, 5.0, mfx.size)
    if mfx.sum() == 0:
        with pytest.raises(AdaptfuzzError, match="empty set"):
            fuzzy.defuzz(x, mfx, "centroid")
        return
    for mode in ["centroid", "bisector", "mom", "som", "lom"]:
        # a bisector where the set falls to 0 is the root of a flat quadratic: off by the square
        # root of the rounding in either
        tol = 1e-6 if mode == "bisector" else 1e-9
        assert fuzzy.defuzz(x, mfx, mode) == pytest.approx(skf.defuzz(x, mfx, mode), rel=1e-9, abs=tol), mode
    assert fuzzy.dcentroid(x, mfx, x0) == pytest.approx(skf.dcentroid(x, mfx, x0), rel=1e-9, abs=1e-9)
    np.testing.assert_array_equal(fuzzy.lambda_cut(mfx, level), skf.lambda_cut(mfx, level))
    np.testing.assert_array_equal(fuzzy.lambda_cut(mfx, 1.0), skf.lambda_cut(mfx, 1.0))


def test_lambda_cut_boundaries_by_hand():
    x = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    mfx = np.array([0.0, 0.5, 0.5, 0.25, 0.0])
    np.testing.assert_allclose(fuzzy.lambda_cut_boundaries(x, mfx, 0.25), [0.5, 3.0])
    with pytest.raises(AdaptfuzzError, match="mode: must be one of centroid, bisector, mom, som, lom"):
        fuzzy.defuzz(x, mfx, "median")
    with pytest.raises(AdaptfuzzError, match="x: must be sorted"):
        fuzzy.defuzz(x[::-1], mfx, "centroid")
