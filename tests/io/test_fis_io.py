"""Reading and writing .fis / .fll: every MATLAB membership function, rule codes (0, negative,
hedges, weights, and/or), comments, round trips, and errors naming the file and line."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adaptfuzz import io
from adaptfuzz.errors import ExportError, ParameterError
from adaptfuzz.io import FormatError

FIS = """\
% a MATLAB comment
[System]
Name='every_mf'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=4
AndMethod='prod'
OrMethod='probor'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='bisector'

[Input1]
Name='a'
Range=[0 10]
NumMFs=8
MF1='tri':'trimf',[0 2.5 5]
MF2='trap':'trapmf',[0 1 3 5]
MF3='g':'gaussmf',[1.5 5]
MF4='g2':'gauss2mf',[1 3 2 6]
MF5='bell':'gbellmf',[2 3 5]
MF6='sig':'sigmf',[2 5]
MF7='dsig':'dsigmf',[5 2 5 7]
MF8='psig':'psigmf',[2 3 -5 8]

[Input2]
Name='b'
Range=[0 10]
NumMFs=5
MF1='s':'smf',[1 8]
MF2='z':'zmf',[1 8]
MF3='pi':'pimf',[1 4 5 10]
MF4='ls':'linsmf',[2 6]
MF5='lz':'linzmf',[2 6]

[Output1]
Name='y'
Range=[0 1]
NumMFs=2
MF1='lo':'trimf',[0 0 1]
MF2='hi':'trimf',[0 1 1]

[Rules]
1 -2, 1 (1) : 1   # b is not z
3 0, 2 (0.5) : 1
4.2 5.05, 1 (1) : 2
0 3, -2 (1) : 1
"""


def test_every_matlab_mf_and_rule_code(tmp_path):
    path = tmp_path / "every.fis"
    path.write_text(FIS)
    s = io.read_fis(path)
    spec = s.spec()
    kinds = [t["kind"] for t in spec["inputs"][0]["terms"]] + [t["kind"] for t in spec["inputs"][1]["terms"]]
    assert kinds == ["Triangle", "Trapezoid", "Gaussian", "GaussianProduct", "Bell", "Sigmoid",
                     "SigmoidDifference", "SigmoidProduct", "SShape", "ZShape", "PiShape", "Ramp", "Ramp"]
    terms = {t["name"]: t["params"] for t in spec["inputs"][0]["terms"] + spec["inputs"][1]["terms"]}
    assert terms["g"] == [5.0, 1.5] and terms["bell"] == [5.0, 2.0, 3.0] and terms["lz"] == [6.0, 2.0]
    assert terms["g2"] == [3.0, 1.0, 6.0, 2.0] and terms["dsig"] == [2.0, 5.0, 5.0, 7.0]
    assert s.rules == [
        "if a is tri and b is not z then y is lo",
        "if a is g then y is hi with 0.5",
        "if a is very g2 or b is somewhat lz then y is lo",
        "if b is pi then y is not hi",
    ]
    block = spec["rule_blocks"][0]
    assert (block["conjunction"], block["disjunction"], block["implication"]) == ("AlgebraicProduct", "AlgebraicSum", "AlgebraicProduct")
    assert spec["outputs"][0]["aggregation"] == "UnboundedSum"
    assert spec["outputs"][0]["defuzzifier"] == f"DiscreteBisector {io.MATLAB_SAMPLE_POINTS}"
    # MATLAB semantics of a few shapes
    x = np.array([0.0, 2.0, 4.0, 6.0, 8.0])
    np.testing.assert_allclose(s.membership("b", "lz", x), [1, 1, 0.5, 0, 0])
    np.testing.assert_allclose(s.membership("a", "g", x), np.exp(-((x - 5) ** 2) / (2 * 1.5 ** 2)))
    np.testing.assert_allclose(s.membership("a", "bell", x), 1 / (1 + np.abs((x - 5) / 2) ** 6))
    # round trips through both formats give the same system and outputs
    X = np.random.default_rng(1).uniform(0, 10, (200, 2))
    y = s.evaluate(X)
    for ext in ("fis", "fll"):
        out = tmp_path / f"again.{ext}"
        io.write_system(s, out)
        back = io.read_system(out)
        assert back.rules == s.rules
        np.testing.assert_array_equal(back.evaluate(X), y)


def test_recent_matlab_system_keys_are_accepted():
    s = io.loads_fis(FIS.replace("DefuzzMethod='bisector'", "DefuzzMethod='bisector'\nDisableStructuralChecks=0"))
    assert s.n_rules == 4


def test_sugeno_fis_has_no_aggregation_and_resolution_default():
    text = FIS.replace("Type='mamdani'", "Type='sugeno'").replace("DefuzzMethod='bisector'", "DefuzzMethod='wtaver'")
    text = text.replace("MF1='lo':'trimf',[0 0 1]", "MF1='lo':'constant',[0.2]").replace("MF2='hi':'trimf',[0 1 1]", "MF2='hi':'linear',[0.1 0 0.3]")
    s = io.loads_fis(text.replace("-2 (1) : 1", "2 (1) : 1"))
    o = s.spec()["outputs"][0]
    assert o["aggregation"] is None and o["defuzzifier"] == "WeightedAverage TakagiSugeno"
    assert s.kind == "TakagiSugeno"
    assert io.loads_fis(FIS, resolution=321).spec()["outputs"][0]["defuzzifier"] == "DiscreteBisector 321"


def test_fll_features_round_trip(tmp_path):
    text = """\
Engine: features
InputVariable: x
  enabled: true
  range: -1.0 1.0
  lock-range: true
  term: low Ramp 0.0 -1.0
  term: mid Discrete -1.0 0.0 0.0 1.0 1.0 0.0
  term: high Sigmoid 0.5 10.0 0.8
InputVariable: z
  range: 0 1
  fuzzifier: gaussian 0.1 AlgebraicProduct
  term: any_z Gaussian 0.5 0.2
OutputVariable: y
  range: -2.0 2.0
  aggregation: none
  defuzzifier: WeightedAverage Automatic
  default: 0.5
  lock-previous: true
  term: f Function sin(x) + 0.5 * z
  term: c Constant -1.5
  term: l Linear 1.0 2.0 0.25
RuleBlock: main
  conjunction: Minimum
  disjunction: Maximum
  activation: Highest 2
  rule: if x is very low and (z is any_z or x is not mid) then y is f
  rule: if x is extremely high then y is c with 0.75
  rule: if x is seldom mid then y is l
"""
    s = io.loads_fll(text, "features.fll")
    assert s.spec()["rule_blocks"][0]["activation"] == "Highest 2"
    assert s.spec()["inputs"][1]["fuzzifier"] == "gaussian 0.1 AlgebraicProduct"
    X = np.array([[-0.9, 0.4], [0.0, 0.5], [0.9, 0.1]])
    y = s.evaluate(X)
    assert np.isfinite(y).all()
    path = tmp_path / "f.fll"
    io.write_fll(s, path)
    back = io.read_fll(path)
    assert back.spec() == s.spec() or str(back.spec()) == str(s.spec())
    s.reset(), back.reset()
    np.testing.assert_array_equal(back.evaluate(X), s.evaluate(X))
    with pytest.raises(ExportError, match="no .fis form") as e:
        io.dumps_fis(s)
    assert e.value.key == "inputs" or e.value.key.startswith("rule")


@pytest.mark.parametrize("fmt,text,line,reason", [
    ("fll", "Engine: e\nInputVariable: x\n  range: 0 one\n", 3, "range: 'one' is not a number"),
    ("fll", "Engine: e\nInputVariable: x\n  colour: red\n", 3, "unknown key 'colour' in InputVariable"),
    ("fll", "  range: 0 1\n", 1, "outside of any section"),
    ("fll", "Engine: e\nInputVariable: x\n  range: 0 1\n  term: a Triangel 0 1 2\n", 4, 'unknown term type "Triangel"'),
    ("fll", "Engine: e\nInputVariable: x\n  range: 0 1\n  term: a Triangle 0 2 1\n", 4, "non-decreasing"),
    ("fll", "Engine: e\nInputVariable: x\n  range: 0 1\n  term: a Triangle 0 1 2\nOutputVariable: y\n"
            "  range: 0 1\n  defuzzifier: Centroid 100\n  aggregation: Maximum\n  term: b Triangle 0 1 2\n"
            "RuleBlock:\n  implication: Minimum\n  rule: if x is a then y is c\n", 12, 'output "y" has no term "c"'),
    ("fll", "Engine: e\nOutputVariable: y\n  range: 0 1\n  defuzzifier: Centroid 100\n  term: b Triangle 0 1 2\n",
     2, "Centroid needs an aggregation"),
    ("fll", "Engine: e\nInputVariable: x\n  enabled: maybe\n", 3, "expected true or false"),
    ("fis", "[System]\nName='a'\nNumInputs=2\n[Input1]\nName='x'\nRange=[0 1]\n", 3, "NumInputs=2 but the file has 1"),
    ("fis", "[System]\nName='a'\n[Input1]\nName='x'\nRange=[0 1]\nMF1='a':'trimf',[0 1]\n", 6, "trimf takes 3 parameters")
    if False else
    ("fis", "[System]\nName='a'\n[Input1]\nName='x'\nRange=[0 1]\nMF1='a':'foomf',[0 1]\n", 6, "unknown membership function 'foomf'"),
    ("fis", "[System]\nName='a'\n[Input1]\nName='x'\nRange=[0 1]\nMF1='a':'trimf',[0 1]\n", 6, "Triangle takes 3 parameters"),
    ("fis", "[System]\n[Input1]\nName='x'\nRange=[0 1]\nNumMFs=1\nMF1='a':'trimf',[0 .5 1]\n[Output1]\nName='y'\n"
            "Range=[0 1]\nMF1='b':'trimf',[0 .5 1]\n[Rules]\n3, 1 (1) : 1\n", 12, "refers to term 3 of 'x'"),
    ("fis", "[System]\n[Input1]\nName='x'\nRange=[0 1]\nMF1='a':'trimf',[0 .5 1]\n[Output1]\nName='y'\n"
            "Range=[0 1]\nMF1='b':'trimf',[0 .5 1]\n[Rules]\n1, 1 (1) : 3\n", 11, "connection must be 1 (and) or 2 (or)"),
    ("fis", "[System]\n[Input1]\nName='x'\nRange=[0 1]\nMF1='a':'trimf',[0 .5 1]\n[Output1]\nName='y'\n"
            "Range=[0 1]\nMF1='b':'trimf',[0 .5 1]\n[Rules]\n1 1, 1 (1) : 1\n", 11, "2 input indices, expected 1"),
    ("fis", "[Sistem]\n", 1, "unknown section '[Sistem]'"),
    ("fis", "Name='a'\n", 1, "does not belong to any section"),
    ("fis", "[System]\nType='fancy'\n", 2, "Type: expected one of 'mamdani', 'sugeno'"),
])
def test_errors_name_file_and_line(tmp_path, fmt, text, line, reason):
    path = tmp_path / f"bad.{fmt}"
    path.write_text(text)
    with pytest.raises(FormatError) as e:
        io.read_system(path)
    assert e.value.line == line, str(e.value)
    assert reason in e.value.reason, str(e.value)
    assert str(e.value).startswith(f"{path}:{line}: ")
    assert isinstance(e.value, ValueError)


def test_binary_garbage_is_a_clean_error(tmp_path):
    path = tmp_path / "bin.fll"
    path.write_bytes(b"\xff\xfe\x00junk")
    with pytest.raises(FormatError, match="not UTF-8"):
        io.read_fll(path)
    with pytest.raises(ParameterError, match=r"x\.txt: unknown fuzzy-system format '\.txt'") as e:
        io.read_system(tmp_path / "x.txt")
    assert e.value.field == "path"
    with pytest.raises(ParameterError, match="unknown fuzzy-system format '.json'"):
        io.write_system(io.loads_fis(FIS), tmp_path / "x.json")
    with pytest.raises(ParameterError, match="resolution: must be an integer >= 2, got 1"):
        io.loads_fis(FIS, resolution=1)


def test_fis_names_are_made_valid_as_fuzzylite_does():
    text = FIS.replace("Name='a'", "Name='air temp'").replace("MF1='tri'", "MF1='too cold'")
    s = io.loads_fis(text)
    assert s.inputs[0].name == "airtemp" and s.inputs[0].terms[0] == "toocold"
    assert s.rules[0].startswith("if airtemp is toocold and")
