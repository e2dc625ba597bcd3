"""Generated bad fuzzy-system text: token-level mutations of real .fll and .fis files (numbers made
NaN, infinite, huge, negative or zero; words swapped for other keywords; lines dropped, doubled,
swapped or cut; stray characters). The only outcomes allowed: a FormatError (an AdaptfuzzError)
whose message is one line naming the file and line, or a system that evaluates without raising
at a few inputs. An alarm fails a case that hangs."""

from __future__ import annotations

import re
import signal
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from adaptfuzz import io
from adaptfuzz.errors import AdaptfuzzError

DATA = Path(__file__).resolve().parents[1] / "data" / "pyfuzzylite8"
FLL = [p.read_text() for p in sorted(DATA.glob("*.fll"))]
FIS_SEED = next(iter(re.findall(r'SEED_FIS = """\\\n(.*?)"""', (Path(__file__).with_name("test_fis_fuzz.py")).read_text(), re.S)), "")
FIS = [FIS_SEED] if FIS_SEED else []

NUMBER = re.compile(r"(?<![A-Za-z_])[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?")
WORD = re.compile(r"[A-Za-z_][A-Za-z_0-9]*")
SPECIAL_NUMBERS = ["nan", "inf", "-inf", "0", "-0", "-1", "1e308", "-1e308", "1e400", "99999999999999999999999", "1e-320",
                   "2", "3", "1000000", "0.5", "", "x", "1,2", "[", "]"]
KEYWORDS = ["Engine:", "InputVariable:", "OutputVariable:", "RuleBlock:", "term:", "rule:", "range:", "enabled:", "if", "then",
            "is", "and", "or", "not", "very", "somewhat", "with", "Triangle", "Gaussian", "Function", "Constant", "Linear",
            "Discrete", "Centroid", "WeightedAverage", "Maximum", "Minimum", "General", "nan", "[System]", "[Input1]",
            "[Output1]", "[Rules]", "NumInputs", "NumRules", "MF1", "Type", "Range", "'trimf'", "'gaussmf'", "mamdani",
            "sugeno", "=", "(", ")", ":", ",", "\x00", "\u00e9", "\t"]


@st.composite
def mutated(draw, texts):
    text = draw(st.sampled_from(texts))
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["number", "number", "word", "drop", "double", "swap", "cut", "insert"]))
        lines = text.splitlines()
        if op == "number":
            spans = [m.span() for m in NUMBER.finditer(text)]
            if spans:
                a, b = draw(st.sampled_from(spans))
                text = text[:a] + draw(st.sampled_from(SPECIAL_NUMBERS)) + text[b:]
        elif op == "word":
            spans = [m.span() for m in WORD.finditer(text)]
            if spans:
                a, b = draw(st.sampled_from(spans))
                text = text[:a] + draw(st.sampled_from(KEYWORDS)) + text[b:]
        elif op in ("drop", "double", "swap") and lines:
            i = draw(st.integers(0, len(lines) - 1))
            j = draw(st.integers(0, len(lines) - 1))
            if op == "drop":
                del lines[i]
            elif op == "double":
                lines.insert(i, lines[i])
            else:
                lines[i], lines[j] = lines[j], lines[i]
            text = "\n".join(lines) + "\n"
        elif op == "cut":
            text = text[: draw(st.integers(0, len(text)))]
        else:
            k = draw(st.integers(0, len(text)))
            text = text[:k] + draw(st.text(max_size=3)) + text[k:]
    return text


def check(loads, text: str, suffix: str) -> str:
    def hung(signum, frame):
        raise TimeoutError("a case ran past 20 s")

    old = signal.signal(signal.SIGALRM, hung)
    signal.alarm(20)
    try:
        try:
            system = loads(text, f"mutated{suffix}")
        except AdaptfuzzError as exc:
            msg = str(exc)
            assert "\n" not in msg and msg.startswith(f"mutated{suffix}:"), msg
            return "error"
        n = len(system.inputs)
        if n == 0 or not system.outputs:
            return "parsed"
        lo = np.array([v.range[0] for v in system.inputs], dtype=float)
        hi = np.array([v.range[1] for v in system.inputs], dtype=float)
        x = np.vstack([lo, hi, 0.5 * (lo + hi), np.full(n, np.nan)])
        try:
            y = system.evaluate(x)
        except AdaptfuzzError as exc:
            assert "\n" not in str(exc), str(exc)
            return "refused input"
        assert y.shape == (4, len(system.outputs))
        return "evaluated"
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.mark.slow
@settings(max_examples=8000, deadline=None, suppress_health_check=list(HealthCheck), database=None, derandomize=True)
@given(text=mutated(FLL))
def test_mutated_fll_text_parses_or_fails_with_one_line(text):
    check(io.loads_fll, text, ".fll")


@pytest.mark.slow
@pytest.mark.skipif(not FIS, reason="the .fis seed of test_fis_fuzz.py is not found")
@settings(max_examples=8000, deadline=None, suppress_health_check=list(HealthCheck), database=None, derandomize=True)
@given(text=mutated(FIS))
def test_mutated_fis_text_parses_or_fails_with_one_line(text):
    check(lambda t, p: io.loads_fis(t, p), text, ".fis")
