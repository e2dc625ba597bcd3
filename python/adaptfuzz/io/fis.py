"""MATLAB Fuzzy Logic Toolbox files (.fis): read and write.

Sections ``[System]``, ``[Input<i>]``, ``[Output<i>]`` and ``[Rules]`` of ``Key=Value`` lines;
``%``, ``#`` and ``//`` start comments. Membership functions map onto fuzzylite's terms as
fuzzylite's own importer does (``gaussmf [sigma c]`` -> ``Gaussian c sigma``, ``gbellmf [a b c]``
-> ``Bell c a b``, ...), with fuzzylite's extensions (``rectmf``, ``cosinemf``, ``spikemf``,
``binarymf``, ``concavemf``, ``rampmf``, ``discretemf``, ``function``) and MATLAB's ``linsmf`` /
``linzmf`` (as Ramp). Rule lines read ``i1 i2 ..., o1 ... (weight) : connection`` with
connection 1 = and, 2 = or; index 0 leaves a variable out, a negative index negates it, and
fuzzylite's fractional codes add hedges (.01 seldom, .05 somewhat, .2 very, .3 extremely,
.4 very very, .99 any).

Two readings of the same file (``semantics``):

- ``"matlab"`` (the default): MATLAB's evalfis. Integral defuzzifiers sample the output on
  ``resolution`` evenly spaced points from its minimum to its maximum, both included
  (evalfisOptions' NumSamplePoints, default :data:`MATLAB_SAMPLE_POINTS` = 101) and reduce them as
  MATLAB defines centroid, bisector, mom, som and lom (``DiscreteCentroid 101``, ...); an output
  no rule activates gives the midpoint of its range (unless the file sets ``Default``); every
  rule of positive degree fires; rules refer to terms by index, so a repeated term name is
  reached by position (``poor[2]`` in the rule text when it is not the first of that name).
- ``"fuzzylite"``: fuzzylite's importer. Integral defuzzifiers integrate by the midpoint rule on
  ``resolution`` cells (default :data:`DEFAULT_RESOLUTION` = 100); an output no rule activates
  gives NaN (unless the file sets ``Default``); a rule fires only when its degree reaches 1e-6;
  an index resolves to the first term of its name.

In both, Sugeno systems get no aggregation and no implication (each rule's consequent counts
once: MATLAB's fixed ``sum`` aggregation), and ``Type`` may be any that fuzzylite writes
(``mamdani``, ``sugeno``, ``larsen``, ``tsukamoto``, ``inverse tsukamoto``, ``hybrid``,
``unknown``): a ``wtaver`` / ``wtsum`` defuzzifier makes the outputs weighted (Takagi-Sugeno
for ``sugeno``, per term Takagi-Sugeno or Tsukamoto otherwise). Names keep only letters,
digits, ``_`` and ``.`` (as fuzzylite's importer does: ``'too cold'`` becomes ``toocold``).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

from ..errors import ExportError, ParameterError
from ._common import (FUZZYLITE_THRESHOLD, SEMANTICS, FormatError, Lines, build_system, fmt_number, no_extensions, parse_number, read_text,
                      with_no_rule_fired)

__all__ = ["read_fis", "write_fis", "loads_fis", "dumps_fis", "parse_fis", "DEFAULT_RESOLUTION",
           "MATLAB_SAMPLE_POINTS"]

#: fuzzylite's resolution of integral defuzzifiers.
DEFAULT_RESOLUTION = 100
#: evalfis's default NumSamplePoints.
MATLAB_SAMPLE_POINTS = 101
#: The Type values fuzzylite writes and reads.
_TYPES = ("mamdani", "sugeno", "larsen", "tsukamoto", "inverse tsukamoto", "hybrid", "unknown")

_TNORM = {"min": "Minimum", "prod": "AlgebraicProduct", "bounded_difference": "BoundedDifference",
          "drastic_product": "DrasticProduct", "einstein_product": "EinsteinProduct",
          "hamacher_product": "HamacherProduct", "nilpotent_minimum": "NilpotentMinimum"}
_SNORM = {"max": "Maximum", "probor": "AlgebraicSum", "bounded_sum": "BoundedSum",
          "normalized_sum": "NormalizedSum", "drastic_sum": "DrasticSum", "einstein_sum": "EinsteinSum",
          "hamacher_sum": "HamacherSum", "nilpotent_maximum": "NilpotentMaximum", "sum": "UnboundedSum"}
_DEFUZZ = {"centroid": "Centroid", "bisector": "Bisector", "lom": "LargestOfMaximum", "mom": "MeanOfMaximum",
           "som": "SmallestOfMaximum", "wtaver": "WeightedAverage", "wtsum": "WeightedSum"}
_TNORM_BACK = {v: k for k, v in _TNORM.items()}
_SNORM_BACK = {v: k for k, v in _SNORM.items()}
_DEFUZZ_BACK = {v: k for k, v in _DEFUZZ.items()}
_DEFUZZ_BACK.update({"Discrete" + v: k for k, v in _DEFUZZ.items() if not v.startswith("Weighted")})

# MATLAB name -> (fuzzylite kind, number of MATLAB parameters or None, MATLAB -> fuzzylite order)
_MF = {
    "trimf": ("Triangle", 3, None), "trapmf": ("Trapezoid", 4, None),
    "gaussmf": ("Gaussian", 2, (1, 0)), "gauss2mf": ("GaussianProduct", 4, (1, 0, 3, 2)),
    "gbellmf": ("Bell", 3, (2, 0, 1)), "sigmf": ("Sigmoid", 2, (1, 0)),
    "dsigmf": ("SigmoidDifference", 4, (1, 0, 2, 3)), "psigmf": ("SigmoidProduct", 4, (1, 0, 2, 3)),
    "smf": ("SShape", 2, None), "zmf": ("ZShape", 2, None), "pimf": ("PiShape", 4, None),
    "linsmf": ("Ramp", 2, None), "linzmf": ("Ramp", 2, (1, 0)), "rampmf": ("Ramp", 2, None),
    "rectmf": ("Rectangle", 2, None), "cosinemf": ("Cosine", 2, None), "spikemf": ("Spike", 2, None),
    "binarymf": ("Binary", 2, None), "concavemf": ("Concave", 2, None), "discretemf": ("Discrete", None, None),
    "constant": ("Constant", 1, None), "linear": ("Linear", None, None),
}
_HEDGES = {1: "seldom", 5: "somewhat", 20: "very", 30: "extremely", 40: "very very", 99: "any"}
_HEDGE_CODES = {"seldom": 0.01, "somewhat": 0.05, "very": 0.2, "extremely": 0.3, "very very": 0.4, "any": 0.99}


def _valid_name(name: str) -> str:
    """fuzzylite's rule for names read from .fis: keep letters, digits, '_' and '.'."""
    kept = "".join(c for c in name if c.isalnum() or c in "_.")
    return kept or "unnamed"


def _unquote(v: str) -> str:
    v = v.strip()
    if len(v) >= 2 and v[0] == v[-1] == "'":
        return v[1:-1]
    return v


def _numbers(text: str, lines: Lines, n: int, what: str) -> list[float]:
    t = text.strip()
    if not (t.startswith("[") and t.endswith("]")):
        raise lines.error(n, f"{what}: expected [numbers ...], got {text.strip()!r}")
    try:
        return [parse_number(p) for p in t[1:-1].replace(",", " ").split()]
    except ValueError as e:
        raise lines.error(n, f"{what}: {e}") from None


def _term(value: str, lines: Lines, n: int, key: str) -> dict:
    m = re.fullmatch(r"\s*'([^']*)'\s*:\s*'([^']*)'\s*,\s*(.*)", value)
    if not m:
        raise lines.error(n, f"{key}: expected 'name':'type',[parameters], got {value.strip()!r}")
    name, mf, rest = _valid_name(m.group(1).strip()), m.group(2).strip(), m.group(3).strip()
    if mf == "function":
        if not (rest.startswith("[") and rest.endswith("]")):
            raise lines.error(n, f"{key}: expected 'name':'function',[expression], got {value.strip()!r}")
        return {"name": name, "kind": "Function", "params": [], "text": rest[1:-1].strip()}
    if mf not in _MF:
        raise lines.error(n, f"{key}: unknown membership function {mf!r} (expected one of {', '.join(sorted(_MF))})")
    kind, count, order = _MF[mf]
    p = _numbers(rest, lines, n, key)
    height = []
    if count is not None and order is not None:
        if len(p) not in (count, count + 1):
            raise lines.error(n, f"{key}: {mf} takes {count} parameters, got {len(p)}")
        height = p[count:]
        p = [p[i] for i in order]
    return {"name": name, "kind": kind, "params": p + height, "text": ""}


def parse_fis(text: str, path: str | Path = "<string>", resolution: int | None = None, semantics: str = "matlab"):
    """Parse .fis text into a specification dict, without building the system.

    Parameters
    ----------
    text : str
        The .fis text.
    path : str or Path, default "<string>"
        The source, named in errors.
    resolution : int, optional
        Samples of the integral defuzzifiers (default `MATLAB_SAMPLE_POINTS` for "matlab",
        `DEFAULT_RESOLUTION` for "fuzzylite").
    semantics : {"matlab", "fuzzylite"}, default "matlab"
        Read the file as MATLAB's evalfis computes it, or as fuzzylite reads it (the module's text).

    Returns
    -------
    spec : dict
        The `FuzzySystem` specification.
    lines : Lines
        Where each part of it was read, so that the core's refusal names the line.

    Raises
    ------
    FormatError
        When the text is malformed, naming the line.
    ParameterError
        When ``semantics`` is neither "matlab" nor "fuzzylite", or ``resolution`` is not an
        integer >= 2.
    """
    if semantics not in SEMANTICS:
        raise ParameterError(f"semantics: must be 'matlab' or 'fuzzylite', got {semantics!r}", "semantics",
                             f"must be 'matlab' or 'fuzzylite', got {semantics!r}")
    matlab = semantics == "matlab"
    if resolution is None:
        resolution = MATLAB_SAMPLE_POINTS if matlab else DEFAULT_RESOLUTION
    if isinstance(resolution, bool) or not isinstance(resolution, int) or resolution < 2:
        raise ParameterError(f"resolution: must be an integer >= 2, got {resolution!r}", "resolution",
                             f"must be an integer >= 2, got {resolution!r}")
    lines = Lines(path)
    system: dict[str, tuple[str, int]] = {}
    inputs: list[dict] = []
    outputs: list[dict] = []
    rules: list[tuple[str, int]] = []
    section = None
    current = None
    for n, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("//", 1)[0].split("#", 1)[0].strip()
        if not line or line.startswith("%"):
            continue
        if line.startswith("["):
            m = re.fullmatch(r"\[(System|Input(\d+)|Output(\d+)|Rules)\]", line)
            if not m:
                raise lines.error(n, f"unknown section {line!r} (expected [System], [Input<i>], [Output<i>] or [Rules])")
            section = m.group(1)
            if section.startswith("Input") or section.startswith("Output"):
                idx = int(m.group(2) or m.group(3))
                group = inputs if section.startswith("Input") else outputs
                if idx != len(group) + 1:
                    raise lines.error(n, f"section {line} out of order (expected [{section.rstrip('0123456789')}{len(group) + 1}])")
                current = {"_line": n, "mfs": [], "keys": {}}
                group.append(current)
            elif section == "System" and system:
                raise lines.error(n, "a second [System] section")
            continue
        if section is None:
            raise lines.error(n, f"{line!r} does not belong to any section")
        if section == "Rules":
            rules.append((line, n))
            continue
        key, sep, value = line.partition("=")
        key = key.strip()
        if not sep:
            raise lines.error(n, f"expected Key=Value, got {line!r}")
        if section == "System":
            if key == "DisableStructuralChecks":  # written by recent MATLAB releases; no effect here
                continue
            if key not in ("Name", "Type", "Version", "NumInputs", "NumOutputs", "NumRules", "AndMethod",
                           "OrMethod", "ImpMethod", "AggMethod", "DefuzzMethod", "FiringThreshold"):
                raise lines.error(n, f"unknown key {key!r} in [System]")
            system[key] = (_unquote(value), n)
        elif key.startswith("MF") and key[2:].isdigit():
            if int(key[2:]) != len(current["mfs"]) + 1:
                raise lines.error(n, f"{key} out of order (expected MF{len(current['mfs']) + 1})")
            current["mfs"].append((_term(value, lines, n, key), n))
        elif key in ("Name", "Range", "NumMFs", "Enabled", "Default", "LockPrevious", "LockRange"):
            current["keys"][key] = (value.strip(), n)
        else:
            raise lines.error(n, f"unknown key {key!r} in [{section}]")

    def sys_key(k, default=None):
        if k in system:
            return system[k]
        return default, lines.first

    typ, tline = sys_key("Type", "mamdani")
    typ = " ".join(typ.lower().split())
    if typ not in _TYPES:
        raise lines.error(tline, f"Type: expected one of {', '.join(repr(t) for t in _TYPES)}, got {typ!r}")

    def count_check(key, actual, what):
        if key in system:
            v, ln = system[key]
            try:
                k = parse_number(v)
            except ValueError as e:
                raise lines.error(ln, f"{key}: {e}") from None
            if k != actual:
                raise lines.error(ln, f"{key}={v} but the file has {actual} {what}")

    count_check("NumInputs", len(inputs), "[Input] sections")
    count_check("NumOutputs", len(outputs), "[Output] sections")
    count_check("NumRules", len(rules), "rule lines")

    def norm(key, table, kind):
        v, ln = sys_key(key)
        if v is None or v == "" or v == "none":
            return None
        if v in table:
            return table[v]
        if v in table.values():
            return v
        raise lines.error(ln, f"{key}: unknown {kind} {v!r} (expected one of {', '.join(table)})")

    conj = norm("AndMethod", _TNORM, "t-norm")
    disj = norm("OrMethod", _SNORM, "s-norm")
    imp = norm("ImpMethod", _TNORM, "t-norm")
    agg = norm("AggMethod", _SNORM, "s-norm")
    weighted_type = typ in ("sugeno", "tsukamoto", "inverse tsukamoto")
    dv, dline = sys_key("DefuzzMethod", "wtaver" if weighted_type else "centroid")
    if dv not in _DEFUZZ and dv not in _DEFUZZ.values():
        raise lines.error(dline, f"DefuzzMethod: unknown defuzzifier {dv!r} (expected one of {', '.join(_DEFUZZ)})")
    defuzz = _DEFUZZ.get(dv, dv)
    sugeno = defuzz in ("WeightedAverage", "WeightedSum")
    if sugeno:
        defuzz_text = f"{defuzz} {'TakagiSugeno' if typ == 'sugeno' else 'Automatic'}"
        imp, agg = None, None
    elif matlab:
        defuzz_text = f"Discrete{defuzz} {resolution}"
    else:
        defuzz_text = f"{defuzz} {resolution}"

    name, _ = sys_key("Name", "")

    def variable(v: dict, kind: str, i: int) -> dict:
        keys = v["keys"]
        if "Name" not in keys:
            raise lines.error(v["_line"], f"[{kind.capitalize()}{i}] has no Name")
        vname = _valid_name(_unquote(keys["Name"][0]))
        lines.mark((kind, vname), keys["Name"][1])
        lines.mark((kind, i), v["_line"])
        if "Range" in keys:
            r = _numbers(keys["Range"][0], lines, keys["Range"][1], "Range")
            if len(r) != 2:
                raise lines.error(keys["Range"][1], f"Range: expected [min max], got {len(r)} numbers")
        else:
            raise lines.error(v["_line"], f"[{kind.capitalize()}{i}] has no Range")
        if "NumMFs" in keys:
            try:
                k = parse_number(keys["NumMFs"][0])
            except ValueError as e:
                raise lines.error(keys["NumMFs"][1], f"NumMFs: {e}") from None
            if k != len(v["mfs"]):
                raise lines.error(keys["NumMFs"][1], f"NumMFs={keys['NumMFs'][0]} but the section has {len(v['mfs'])} MF lines")
        for t, ln in v["mfs"]:
            lines.mark((kind, vname, t["name"]), ln)

        def flag(key, default):
            if key not in keys:
                return default
            try:
                return parse_number(keys[key][0]) == 1.0
            except ValueError as e:
                raise lines.error(keys[key][1], f"{key}: {e}") from None

        out = {"name": vname, "enabled": flag("Enabled", True), "range": (r[0], r[1]),
               "lock_range": flag("LockRange", False), "terms": [t for t, _ in v["mfs"]]}
        if kind == "input":
            out["fuzzifier"] = "singleton"
        else:
            default = 0.5 * (r[0] + r[1]) if matlab else math.nan
            if "Default" in keys:
                try:
                    default = parse_number(keys["Default"][0])
                except ValueError as e:
                    raise lines.error(keys["Default"][1], f"Default: {e}") from None
            out.update(aggregation=agg, defuzzifier=defuzz_text, default=default,
                       lock_previous=flag("LockPrevious", False))
        return out

    ins = [variable(v, "input", i + 1) for i, v in enumerate(inputs)]
    outs = [variable(v, "output", i + 1) for i, v in enumerate(outputs)]

    def proposition(code: float, var: dict, ln: int) -> str:
        index = int(math.floor(abs(code))) - 1
        frac = round((abs(code) - math.floor(abs(code))) * 100)
        if index >= len(var["terms"]):
            raise lines.error(ln, f"index {fmt_number(code)} refers to term {index + 1} of {var['name']!r}, "
                                  f"which has {len(var['terms'])} terms")
        words = []
        if code < 0:
            words.append("not")
        if frac:
            if frac not in _HEDGES:
                raise lines.error(ln, f"index {fmt_number(code)}: no hedge has the code .{frac:02d}")
            words.append(_HEDGES[frac])
        if index >= 0 and frac != 99:
            tname = var["terms"][index]["name"]
            first = next(k for k, t in enumerate(var["terms"]) if t["name"] == tname)
            # MATLAB refers to terms by index: a repeated name other than the first by position
            words.append(f"{tname}[{index + 1}]" if matlab and first != index else tname)
        elif frac != 99:
            raise lines.error(ln, f"index {fmt_number(code)} names no term of {var['name']!r}")
        return f"{var['name']} is {' '.join(words)}"

    texts = []
    for line, ln in rules:
        m = re.fullmatch(r"([^,]*),([^(]*)\(([^)]*)\)\s*:\s*(\S+)", line)
        if not m:
            raise lines.error(ln, f"rule {line!r} does not read 'inputs, outputs (weight) : connection'")
        try:
            icodes = [parse_number(t) for t in m.group(1).split()]
            ocodes = [parse_number(t) for t in m.group(2).split()]
            weight = parse_number(m.group(3))
            conn = parse_number(m.group(4))
        except ValueError as e:
            raise lines.error(ln, f"rule {line!r}: {e}") from None
        if len(icodes) != len(ins):
            raise lines.error(ln, f"rule has {len(icodes)} input indices, expected {len(ins)}")
        if len(ocodes) != len(outs):
            raise lines.error(ln, f"rule has {len(ocodes)} output indices, expected {len(outs)}")
        if conn not in (1.0, 2.0):
            raise lines.error(ln, f"connection must be 1 (and) or 2 (or), got {m.group(4)}")
        if not all(math.isfinite(c) for c in icodes + ocodes):
            raise lines.error(ln, "rule indices must be finite")
        ante = [proposition(c, v, ln) for c, v in zip(icodes, ins) if c != 0]
        cons = [proposition(c, v, ln) for c, v in zip(ocodes, outs) if c != 0]
        if not ante:
            raise lines.error(ln, "rule uses no input (every input index is 0)")
        if not cons:
            raise lines.error(ln, "rule sets no output (every output index is 0)")
        text = f"if {(' and ' if conn == 1.0 else ' or ').join(ante)} then {' and '.join(cons)}"
        if weight != 1.0:
            text += f" with {fmt_number(weight)}"
        texts.append(text)
        lines.mark(("rule", text), ln)
    block = {"name": "", "enabled": True, "conjunction": conj, "disjunction": disj, "implication": imp,
             "activation": "General", "rules": texts}
    threshold = 0.0 if matlab else FUZZYLITE_THRESHOLD
    if "FiringThreshold" in system:  # adaptfuzz extension, written only when not fuzzylite's 1e-6
        v, ln = system["FiringThreshold"]
        try:
            threshold = parse_number(v)
        except ValueError as e:
            raise lines.error(ln, f"FiringThreshold: {e}") from None
    spec = {"name": name, "inputs": ins, "outputs": outs, "rule_blocks": [block] if texts or rules else [],
            "firing_threshold": threshold}
    return spec, lines


def read_fis(path: str | Path, semantics: str = "matlab", resolution: int | None = None, no_rule_fired=None):
    """Read a MATLAB .fis file into a `FuzzySystem`.

    Parameters
    ----------
    path : str or Path
        The .fis file (UTF-8).
    semantics : {"matlab", "fuzzylite"}, default "matlab"
        evalfis's numbers, or fuzzylite's reading of the same file (the module's text).
    resolution : int, optional
        Samples of the integral defuzzifiers (a .fis carries none); default
        `MATLAB_SAMPLE_POINTS` (matlab) or `DEFAULT_RESOLUTION` (fuzzylite).
    no_rule_fired : str, float or dict, optional
        What an output gives when no rule activates it, instead of the semantics' ("midpoint",
        "nan", "previous", a number, or a dict from output name to one of those).

    Returns
    -------
    FuzzySystem
        The system.

    Raises
    ------
    FormatError
        When the file is not UTF-8 or is malformed, naming the file and line.
    ParameterError
        When ``semantics`` or ``no_rule_fired`` is invalid.

    Examples
    --------
    >>> from adaptfuzz import io
    >>> system = io.read_fis("tipper.fis")  # doctest: +SKIP
    >>> system.evaluate([[5.0, 5.0]])  # doctest: +SKIP
    """
    path, text = read_text(path)
    return loads_fis(text, path, semantics=semantics, resolution=resolution, no_rule_fired=no_rule_fired)


def loads_fis(text: str, path: str | Path = "<string>", semantics: str = "matlab", resolution: int | None = None,
              no_rule_fired=None):
    """A `FuzzySystem` from .fis text.

    Parameters
    ----------
    text : str
        The .fis text.
    path : str or Path, default "<string>"
        Only names the source in errors.
    semantics : {"matlab", "fuzzylite"}, default "matlab"
        As for `read_fis`.
    resolution : int, optional
        As for `read_fis`.
    no_rule_fired : str, float or dict, optional
        As for `read_fis`.

    Returns
    -------
    FuzzySystem
        The system.

    Raises
    ------
    FormatError
        When the text is malformed, naming the line.
    """
    spec, lines = parse_fis(text, path, resolution, semantics)
    return with_no_rule_fired(build_system(spec, lines), no_rule_fired)


# ---------------------------------------------------------------- writing

_MF_BACK = {"Triangle": "trimf", "Trapezoid": "trapmf", "Gaussian": "gaussmf", "GaussianProduct": "gauss2mf",
            "Bell": "gbellmf", "Sigmoid": "sigmf", "SigmoidDifference": "dsigmf", "SigmoidProduct": "psigmf",
            "SShape": "smf", "ZShape": "zmf", "PiShape": "pimf", "Ramp": "linsmf", "Rectangle": "rectmf",
            "Cosine": "cosinemf", "Spike": "spikemf", "Binary": "binarymf", "Concave": "concavemf",
            "Discrete": "discretemf", "Constant": "constant", "Linear": "linear"}
_COUNT = {"Triangle": 3, "Trapezoid": 4, "Gaussian": 2, "GaussianProduct": 4, "Bell": 3, "Sigmoid": 2,
          "SigmoidDifference": 4, "SigmoidProduct": 4, "SShape": 2, "ZShape": 2, "PiShape": 4, "Ramp": 2,
          "Rectangle": 2, "Cosine": 2, "Spike": 2, "Binary": 2, "Concave": 2, "Constant": 1}


def _mf_text(t: dict) -> str:
    kind = t["kind"]
    if kind == "Function":
        return f"'{t['name']}':'function',[{t['text']}]"
    if kind not in _MF_BACK:
        raise ExportError(f"term {t['name']!r}", f"{kind} has no .fis form")
    p = list(t["params"])
    mf = _MF_BACK[kind]
    n = _COUNT.get(kind)
    shape, height = (p[:n], p[n:]) if n is not None else (p, [])
    if kind == "Ramp" and shape[0] > shape[1]:
        mf, shape = "linzmf", [shape[1], shape[0]]
    else:
        order = _MF[mf][2]
        if order is not None:
            inv = [0] * len(order)
            for i, j in enumerate(order):
                inv[j] = i
            shape = [shape[inv[i]] for i in range(len(order))]
    return f"'{t['name']}':'{mf}',[{' '.join(fmt_number(v) for v in shape + height)}]"


_PROP = re.compile(r"(\S+) is ((?:(?:not|very|somewhat|extremely|seldom|any) )*)(\S+)?$")


def _codes(text: str, spec: dict) -> tuple[list[float], list[float], float, int]:
    body = text.split("#", 1)[0].strip()
    m = re.fullmatch(r"if (.*) then (.*?)(?: with (\S+))?", body)
    if not m:
        raise ExportError(f"rule {text!r}", "has no .fis form")
    ante, cons, w = m.group(1), m.group(2), m.group(3)
    if "(" in ante or ")" in ante:
        raise ExportError(f"rule {text!r}", "parentheses have no .fis form")
    has_and, has_or = " and " in f" {ante} ", " or " in f" {ante} "
    if has_and and has_or:
        raise ExportError(f"rule {text!r}", "mixing 'and' and 'or' has no .fis form")
    conn = 2 if has_or else 1
    parts = re.split(r" (?:and|or) ", ante)

    def fill(props, variables):
        codes = [0.0] * len(variables)
        names = [v["name"] for v in variables]
        for prop in props:
            pm = _PROP.fullmatch(prop.strip())
            if not pm or pm.group(1) not in names:
                raise ExportError(f"rule {text!r}", f"proposition {prop!r} has no .fis form")
            i = names.index(pm.group(1))
            if codes[i] != 0.0:
                raise ExportError(f"rule {text!r}", f"{pm.group(1)!r} appears twice, which has no .fis form")
            hedges = pm.group(2).split()
            neg = bool(hedges) and hedges[0] == "not"
            if neg:
                hedges = hedges[1:]
            h = " ".join(hedges)
            if h and h not in _HEDGE_CODES:
                raise ExportError(f"rule {text!r}", f"hedges {h!r} have no .fis form")
            if h == "any":
                code = _HEDGE_CODES["any"]
            else:
                tnames = [t["name"] for t in variables[i]["terms"]]
                term = pm.group(3)
                pos = re.fullmatch(r"(.*)\[(\d+)\]", term or "")
                if pos and 1 <= int(pos.group(2)) <= len(tnames) and tnames[int(pos.group(2)) - 1] == pos.group(1):
                    index = int(pos.group(2)) - 1
                elif term in tnames:
                    index = tnames.index(term)
                else:
                    raise ExportError(f"rule {text!r}", f"{pm.group(1)!r} has no term {term!r}")
                code = index + 1 + _HEDGE_CODES.get(h, 0.0)
            codes[i] = -code if neg else code
        return codes

    return fill(parts, spec["inputs"]), fill(cons.split(" and "), spec["outputs"]), float(w) if w else 1.0, conn


def dumps_fis(system) -> str:
    """The .fis text of a fuzzy system.

    Parameters
    ----------
    system : FuzzySystem or dict
        The system, or its specification dict (`FuzzySystem.spec`).

    Returns
    -------
    str
        The .fis text.

    Raises
    ------
    ExportError
        When the system has no .fis form (several rule blocks with different operators,
        parenthesised rules, outputs of both kinds), naming the part.
    """
    spec = system if isinstance(system, dict) else system.spec()
    blocks = spec.get("rule_blocks", [])
    ops = {(b.get("conjunction"), b.get("disjunction"), b.get("implication")) for b in blocks}
    if len(ops) > 1:
        raise ExportError("rule blocks", "different operators have no .fis form")
    conj, disj, imp = ops.pop() if ops else (None, None, None)
    no_extensions(spec, ".fis")
    if any(b.get("activation", "General") != "General" for b in blocks):
        raise ExportError("rule blocks", "activation methods other than General have no .fis form")
    defuzz = {(o.get("defuzzifier") or "").split()[0] if o.get("defuzzifier") else "" for o in spec["outputs"]}
    aggs = {o.get("aggregation") for o in spec["outputs"]}
    if len(defuzz) > 1 or len(aggs) > 1:
        raise ExportError("outputs", "different defuzzifiers or aggregations have no .fis form")
    d = defuzz.pop() if defuzz else "Centroid"
    agg = aggs.pop() if aggs else None
    sugeno = d in ("WeightedAverage", "WeightedSum")
    crisp = ("Constant", "Linear", "Function")
    typ = "mamdani"
    if sugeno:
        kinds = {o.get("defuzzifier", "").split()[1] if len(o.get("defuzzifier", "").split()) > 1 else "Automatic"
                 for o in spec["outputs"]}
        monotonic = any(t["kind"] not in crisp for o in spec["outputs"] for t in o["terms"])
        typ = "tsukamoto" if "Tsukamoto" in kinds or ("Automatic" in kinds and monotonic) else "sugeno"
    if any(v.get("fuzzifier", "singleton") != "singleton" for v in spec["inputs"]):
        raise ExportError("inputs", "non-singleton fuzzification has no .fis form")
    rules = [r for b in blocks for r in b["rules"]]
    out = ["[System]", f"Name='{spec.get('name', '')}'", f"Type='{typ}'",
           "Version=2.0", f"NumInputs={len(spec['inputs'])}", f"NumOutputs={len(spec['outputs'])}",
           f"NumRules={len(rules)}", f"AndMethod='{_TNORM_BACK.get(conj, 'min')}'",
           f"OrMethod='{_SNORM_BACK.get(disj, 'max')}'", f"ImpMethod='{_TNORM_BACK.get(imp, 'min')}'",
           f"AggMethod='{_SNORM_BACK.get(agg, 'max')}'", f"DefuzzMethod='{_DEFUZZ_BACK.get(d, 'centroid')}'"]
    if spec.get("firing_threshold", FUZZYLITE_THRESHOLD) != FUZZYLITE_THRESHOLD:
        out.append(f"FiringThreshold={fmt_number(spec['firing_threshold'])}")
    if sugeno and (imp is not None or agg is not None):
        raise ExportError("rule blocks", "a weighted (Sugeno) system with an implication or aggregation has no .fis form")
    if not sugeno and (imp is None or agg is None):
        raise ExportError("rule blocks", "a Mamdani system needs an implication and an aggregation in .fis")

    def var(v, kind, i):
        out.extend(["", f"[{kind}{i}]", f"Name='{v['name']}'",
                    f"Range=[{fmt_number(v['range'][0])} {fmt_number(v['range'][1])}]",
                    f"NumMFs={len(v['terms'])}"])
        out.extend(f"MF{j + 1}={_mf_text(t)}" for j, t in enumerate(v["terms"]))
        if not v.get("enabled", True):
            out.append("Enabled=0")
        if kind == "Output":
            default = v.get("default", math.nan)
            # MATLAB's own no-rule-fired value (the midpoint) needs no key for a MATLAB reader
            midpoint = default == 0.5 * (v["range"][0] + v["range"][1]) and d.startswith("Discrete")
            if not math.isnan(default) and not midpoint:
                out.append(f"Default={fmt_number(default)}")
            if v.get("lock_previous"):
                out.append("LockPrevious=1")
        if v.get("lock_range"):
            out.append("LockRange=1")

    for i, v in enumerate(spec["inputs"]):
        var(v, "Input", i + 1)
    for i, v in enumerate(spec["outputs"]):
        var(v, "Output", i + 1)
    out += ["", "[Rules]"]
    for r in rules:
        ic, oc, w, conn = _codes(r, spec)
        out.append(f"{' '.join(fmt_number(c) for c in ic)}, {' '.join(fmt_number(c) for c in oc)} "
                   f"({fmt_number(w)}) : {conn}")
    if d not in ("WeightedAverage", "WeightedSum"):
        res = {o.get("defuzzifier", "").split()[1] for o in spec["outputs"] if len(o.get("defuzzifier", "").split()) > 1}
        if len(res) > 1:
            raise ExportError("outputs", "different resolutions have no .fis form")
    return "\n".join(out) + "\n"


def write_fis(system, path: str | Path) -> None:
    """Write a fuzzy system as a MATLAB .fis file.

    The resolution of integral defuzzifiers is not part of the format: pass it again to `read_fis`.

    Parameters
    ----------
    system : FuzzySystem or dict
        The system, or its specification dict.
    path : str or Path
        The file to write (UTF-8).

    Raises
    ------
    ExportError
        When the system has no .fis form (see `dumps_fis`).
    """
    Path(path).write_text(dumps_fis(system), encoding="utf-8")
