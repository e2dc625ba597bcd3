"""FuzzySystem from Python: evaluation shapes and errors, the grid bridge, the adaptive version,
the CLI (show / eval / convert / plot) and the plots."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adaptfuzz import _core, io
from adaptfuzz.cli import main
import adaptfuzz

LABELS = ["NL", "NS", "Z", "PS", "PL"]
TABLE1 = {"PL": "Z PL PL PL PL", "PS": "NL Z PS PL PL", "Z": "NL NS Z PS PL", "NS": "NL NL NS Z PL", "NL": "NL NL NL NL Z"}


def paper_fll(tnorm="AlgebraicProduct") -> str:
    """The paper's 25-rule system (Fig. 5 sets, Table 1) as fuzzylite text."""
    lines = ["Engine: paper"]
    for name, span in (("e1", 0.5), ("e2", 2.0)):
        b = [-span + span * 0.5 * i for i in range(5)]
        lines += [f"InputVariable: {name}", f"  range: {-span} {span}"]
        for i in range(5):
            lines.append(f"  term: {LABELS[i]} Triangle {b[max(i - 1, 0)]} {b[i]} {b[min(i + 1, 4)]}")
    lines += ["OutputVariable: u", "  range: -10 10", "  defuzzifier: WeightedAverage TakagiSugeno"]
    lines += [f"  term: {LABELS[i]} Constant {(i - 2) * 5.0}" for i in range(5)]
    lines += ["RuleBlock:", f"  conjunction: {tnorm}"]
    for row, cells in TABLE1.items():
        for col, cell in zip(LABELS, cells.split()):
            lines.append(f"  rule: if e1 is {col} and e2 is {row} then u is {cell}")
    return "\n".join(lines) + "\n"


@pytest.fixture
def paper():
    return io.loads_fll(paper_fll(), "paper.fll")


def test_evaluate_shapes_and_errors(paper):
    assert paper.kind == "TakagiSugeno" and paper.n_rules == 25
    assert [v.name for v in paper.inputs] == ["e1", "e2"] and paper.inputs[1].range == (-2.0, 2.0)
    y1 = paper.evaluate([0.1, -0.3])
    assert y1.shape == (1,)
    X = np.random.default_rng(0).uniform(-1, 1, (5000, 2))
    Y = paper.evaluate(X)
    assert Y.shape == (5000, 1)
    np.testing.assert_array_equal(Y[3], paper.evaluate(X[3]))
    np.testing.assert_array_equal(paper.evaluate(np.asfortranarray(X)), Y)  # non-contiguous input
    with pytest.raises(adaptfuzz.ParameterError, match="X: must have 2 columns"):
        paper.evaluate(np.zeros((3, 3)))
    with pytest.raises(adaptfuzz.ParameterError, match="inputs: expected 2 values, got 3"):
        paper.evaluate([1.0, 2.0, 3.0])
    assert np.isnan(paper.evaluate([np.nan, 0.0])[0])
    with pytest.raises(adaptfuzz.ParameterError, match='system: missing key "inputs"'):
        _core.FuzzySystem({"outputs": []})
    with pytest.raises(adaptfuzz.ParameterError, match='input "e1" term "NL": Triangle takes 3 parameters'):
        spec = paper.spec()
        spec["inputs"][0]["terms"][0]["params"] = [0.0]
        _core.FuzzySystem(spec)


def test_grid_bridge_and_adaptive_version(paper):
    grid, theta = paper.to_grid()
    assert grid.n_rules == 25
    X = np.random.default_rng(1).uniform([-0.5, -2], [0.5, 2], (1000, 2))
    np.testing.assert_allclose(grid.evaluate(X, theta), paper.evaluate(X)[:, 0], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(np.sort(paper.rule_constants()), np.sort(theta))
    ctl = _core.AdaptiveGeneralController(system=paper, p=[[2.0, 0.5], [0.5, 1.0]], b_hat=1.5, gamma=10.0)
    np.testing.assert_array_equal(ctl.theta, paper.rule_constants())
    e = [0.1, -0.3]
    u = ctl.step(e, ts=1e-3)
    assert u == pytest.approx(paper.evaluate(e)[0], abs=1e-12)
    psi = paper.firing(e) / paper.firing(e).sum()
    e1 = 1.5 * (0.5 * e[0] + 1.0 * e[1])
    np.testing.assert_allclose(ctl.theta, paper.rule_constants() - 10.0 * psi * e1 * 1e-3, atol=1e-15)
    mamdani = io.loads_fll(paper_fll().replace("WeightedAverage TakagiSugeno", "Centroid 100\n  aggregation: Maximum")
                           .replace("Constant -10.0", "Triangle -10 -10 -5").replace("Constant -5.0", "Triangle -10 -5 0")
                           .replace("Constant 0.0", "Triangle -5 0 5").replace("Constant 5.0", "Triangle 0 5 10")
                           .replace("Constant 10.0", "Triangle 5 10 10").replace("conjunction: AlgebraicProduct", "conjunction: AlgebraicProduct\n  implication: Minimum"))
    with pytest.raises(adaptfuzz.ParameterError, match="must use WeightedAverage"):
        mamdani.to_grid()


def test_chained_system_in_dependency_order():
    text = """\
Engine: chain
InputVariable: x
  range: 0 1
  term: low Ramp 1 0
  term: high Ramp 0 1
OutputVariable: z
  range: 0 1
  defuzzifier: WeightedAverage TakagiSugeno
  term: on Constant 1
  term: off Constant 0
OutputVariable: y
  range: 0 1
  defuzzifier: WeightedAverage TakagiSugeno
  term: a Constant 0.2
  term: b Constant 0.9
RuleBlock: second
  rule: if y is b then z is on
  rule: if y is a then z is off
RuleBlock: first
  rule: if x is low then y is a
  rule: if x is high then y is b
"""
    s = io.loads_fll(text, "chain.fll")
    z = s.evaluate([[0.25]])[0]
    # y's terms activate at 0.75 (a) and 0.25 (b): z = (0.25 * 1 + 0.75 * 0) / 1
    np.testing.assert_allclose(z, [0.25, 0.75 * 0.2 + 0.25 * 0.9], atol=1e-15)
    bad = text.replace("rule: if x is low then y is a", "rule: if z is on then y is a")
    with pytest.raises(io.FormatError, match="chain.fll:19: .*blocks 2 \\(\"first\"\\) and 1 \\(\"second\"\\) read each other's outputs"):
        io.loads_fll(bad, "chain.fll")


def test_cli(tmp_path, capsys):
    src = tmp_path / "paper.fll"
    src.write_text(paper_fll())
    assert main(["fis", "show", str(src)]) == 0
    out = capsys.readouterr().out
    assert "paper: TakagiSugeno, 2 inputs, 1 outputs, 25 rules" in out and "if e1 is NL and e2 is PL then u is Z" in out
    assert main(["fis", "eval", str(src), "--input", "0.1,-0.3", "--input", "0,0"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "e1,e2,u" and len(out) == 3
    csv = tmp_path / "rows.csv"
    csv.write_text("e1,e2\n0.1,-0.3\n0.2,0.2\n")
    assert main(["fis", "eval", str(src), "--csv", str(csv), "--out", str(tmp_path / "y.csv")]) == 0
    rows = np.loadtxt(tmp_path / "y.csv", delimiter=",", skiprows=1)
    assert rows.shape == (2, 3) and rows[0, 2] == pytest.approx(float(out[1].split(",")[2]))
    fis = tmp_path / "paper.fis"
    assert main(["fis", "convert", str(src), str(fis)]) == 0
    capsys.readouterr()
    np.testing.assert_array_equal(io.read_fis(fis).evaluate(rows[:, :2]), io.read_fll(src).evaluate(rows[:, :2]))
    assert main(["fis", "plot", str(fis), "--out", str(tmp_path / "figs"), "--points", "11"]) == 0
    files = sorted(p.name for p in (tmp_path / "figs").iterdir() if not p.name.startswith("."))   # less the folder marker
    assert files == ["coverage_u.png", "rules.png", "sets_e1.png", "sets_e2.png", "sets_u.png", "surface_u.png"]
    bad = tmp_path / "bad.fll"
    bad.write_text("Engine: x\nInputVariable: a\n  range: 0 z\n")
    assert main(["fis", "show", str(bad)]) == 2
    assert f"{bad}:3: range: 'z' is not a number" in capsys.readouterr().err
    assert main(["fis", "eval", str(src), "--input", "1"]) == 2
    assert "1 values, the system has 2 inputs" in capsys.readouterr().err


def test_plots_reject_bad_arguments(paper):
    from adaptfuzz.plotting import fuzzy as fis_plots
    with pytest.raises(ValueError, match="variable: no variable 'w'"):
        fis_plots.variable_sets(paper, "w")
    with pytest.raises(ValueError, match="inputs: two different input indices"):
        fis_plots.surface(paper, inputs=(0, 0))
    one = io.loads_fll("Engine: e\nInputVariable: a\n  range: 0 1\n  term: t Triangle 0 0.5 1\n", "one.fll")
    with pytest.raises(ValueError, match="at least 2 inputs"):
        fis_plots.surface(one)
    fig = fis_plots.variable_sets(paper, "u")
    assert fig.axes[0].get_title() == "paper: u"
    assert not math.isnan(paper.evaluate([0.0, 0.0])[0])
