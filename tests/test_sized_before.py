"""Work that grows with an input is sized before it starts: the core constructors refuse, before
any allocation, a delay line, a plant dimension, a design order (tests/test_design.py), a
partition span or an output range beyond what they can hold, with a message saying what would be
needed; the fuzzy-system readers read at most their file budget, so an endless file is refused."""

from __future__ import annotations

import math
import os
import sys

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from adaptfuzz import _core, io
from adaptfuzz.errors import FormatError, ParameterError

LARGEST = sys.float_info.max


@pytest.mark.parametrize("delay", [10 ** 7 + 1, 10 ** 9, 2 ** 63, 2 ** 64 - 1])
def test_a_delay_line_beyond_the_budget_is_refused_before_it_is_allocated(delay):
    with pytest.raises(ParameterError, match=r"^delay: a delay line of \d+ control periods would take \d+ MB, over the budget "
                                             r"of 10000000 periods \(80 MB\)$"):
        _core.Actuator(delay=delay)
    assert _core.Actuator(delay=1000).delay == 1000


@pytest.mark.parametrize("dim", [100_001, 10 ** 9, 2 ** 63])
def test_a_python_plant_dimension_beyond_the_budget_is_refused(dim):
    with pytest.raises(ParameterError, match=r"^dim: \d+ states are over the budget of 100000: the loop holds about 10 vectors"):
        _core.PythonPlant(lambda t, x, u, d: x, dim=dim)


@settings(max_examples=60, deadline=None)
@given(sets=st.integers(2, 50), span=st.floats(1e-300, LARGEST))
def test_a_uniform_partition_has_finite_breakpoints_or_is_refused(sets, span):
    try:
        p = _core.TriangularPartition.uniform(sets, span)
    except ParameterError as exc:
        assert str(exc).startswith("span: the width 2 span = inf overflows a double: at most 8.988465674311579e307")
        assert 2 * span == math.inf
        return
    b = p.breakpoints
    assert np.all(np.isfinite(b)) and np.all(np.diff(b) > 0) and b[0] == -span and b[-1] == span
    for x in (-span, 0.0, span / 3, span):
        assert np.all(np.isfinite([p.membership(j, [x])[0] for j in range(sets)]))


def test_breakpoints_whose_cell_overflows_are_refused():
    with pytest.raises(ParameterError, match=r"^breakpoints: the cell from element 0 to element 1 is wider than a double holds"):
        _core.TriangularPartition([-LARGEST, LARGEST])
    _core.TriangularPartition([-LARGEST / 2, 0.0, LARGEST / 2])   # each cell fits


def _fis(lo, hi, defuzzifier):
    terms = [{"name": n, "kind": "Triangle", "params": p} for n, p in
             [("N", [-2.0, -1.0, 0.0]), ("Z", [-1.0, 0.0, 1.0]), ("P", [0.0, 1.0, 2.0])]]
    half = hi / 2                           # output sets spread over the range, so that samples meet them
    out = [{"name": c, "kind": "Triangle", "params": [(v - 1.0) * half, v * half, (v + 1.0) * half]}
           for c, v in [("a", -1.0), ("b", 0.0), ("c", 1.0)]]
    return _core.FuzzySystem({
        "name": "wide", "inputs": [{"name": "e", "range": (-1.0, 1.0), "terms": terms}],
        "outputs": [{"name": "u", "range": (lo, hi), "defuzzifier": defuzzifier, "aggregation": "Maximum", "terms": out}],
        "rule_blocks": [{"implication": "Minimum", "rules": ["if e is N then u is a", "if e is Z then u is b", "if e is P then u is c"]}],
    })


@pytest.mark.parametrize("defuzzifier", ["Centroid", "Bisector", "MeanOfMaximum"])
@pytest.mark.parametrize(("hi", "text"), [(1.7e308, "1.7e308"), (8e307, "8e307"), (1e306, "1e306")])
def test_an_output_range_whose_sums_overflow_is_refused_not_nan(defuzzifier, hi, text):
    with pytest.raises(ParameterError, match=rf"^output \"u\": {defuzzifier} sums 100 samples of the range \[-{text}, {text}\], "
                                             r"which overflows a double: use a range within \+-8.988e305$"):
        _fis(-hi, hi, defuzzifier)


@pytest.mark.parametrize("defuzzifier", ["Centroid", "Bisector", "MeanOfMaximum"])
def test_the_largest_output_range_that_fits_gives_a_number(defuzzifier):
    y = _fis(-8.9e305, 8.9e305, defuzzifier).evaluate([0.3])
    assert np.all(np.isfinite(y))


FIS = """[System]
Name='one'
Type='sugeno'
NumInputs=1
NumOutputs=1
NumRules=1
AndMethod='prod'
OrMethod='probor'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtaver'

[Input1]
Name='e'
Range=[-1 1]
NumMFs=1
MF1='z':'trimf',[-1 0 1]

[Output1]
Name='u'
Range=[-1 1]
NumMFs=1
MF1='c':'constant',[0.5]

[Rules]
1, 1 (1) : 1
"""


def test_a_reader_reads_at_most_its_file_budget(tmp_path, monkeypatch):
    f = tmp_path / "one.fis"
    f.write_text(FIS)
    assert io.read_fis(f).evaluate([0.0]) == pytest.approx(0.5)
    f.write_bytes(FIS.replace("\n", "\r\n").encode())          # Windows newlines read as before
    assert io.read_fis(f).evaluate([0.0]) == pytest.approx(0.5)
    monkeypatch.setenv("ADAPTFUZZ_MAX_FILE_BYTES", "100")
    with pytest.raises(FormatError, match=r"the file is larger than the budget of 100 bytes .* Raise ADAPTFUZZ_MAX_FILE_BYTES"):
        io.read_fis(f)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero, an endless file")
@pytest.mark.parametrize("reader", ["read_fis", "read_fll", "read_fcl"])
def test_an_endless_file_is_refused_after_the_budget(reader, monkeypatch):
    monkeypatch.setenv("ADAPTFUZZ_MAX_FILE_BYTES", "4096")
    with pytest.raises(FormatError, match=r"the file is larger than the budget of 4,096 bytes"):
        getattr(io, reader)("/dev/zero")
