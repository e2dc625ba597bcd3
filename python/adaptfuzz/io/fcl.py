"""IEC 61131-7 Fuzzy Control Language (.fcl): read and write, with fuzzylite's extensions.

A ``FUNCTION_BLOCK`` declares its variables in ``VAR_INPUT`` / ``VAR_OUTPUT`` (``name : REAL;``)
and describes them in blocks::

    FUZZIFY service                       (* an input *)
      RANGE := (0.0 .. 10.0);
      TERM poor := (0, 1) (4, 0);         (* points: a piecewise-linear set *)
      TERM good := Triangle 2 5 8;        (* fuzzylite: any of its terms by class name *)
    END_FUZZIFY
    DEFUZZIFY tip                         (* an output *)
      RANGE := (0 .. 30);
      TERM cheap := 5;                    (* a number: a singleton (Constant) *)
      METHOD : COGS;                      (* COG, COA, LM, RM, MM (fuzzylite), COGS, COGSS *)
      ACCU : MAX;
      DEFAULT := 15 | NC;                 (* NC: keep the previous value *)
      LOCK : RANGE;
    END_DEFUZZIFY
    RULEBLOCK No1
      AND : MIN;  OR : MAX;  ACT : MIN;   (* ACT: the implication; ACCU may stand here too *)
      RULE 1 : IF service IS poor THEN tip IS cheap WITH 0.5;
    END_RULEBLOCK
    END_FUNCTION_BLOCK

Comments are ``(* ... *)`` (over lines), ``//`` and ``#`` (to the end of the line). Keywords are
read in any case. Norms: ``MIN PROD BDIF DPROD EPROD HPROD NMIN`` and ``MAX ASUM BSUM NSUM DSUM
ESUM HSUM NMAX SUM`` or fuzzylite's class names. fuzzylite's extensions read here: ``ENABLED``,
``LOCK : PREVIOUS | VALID | RANGE`` (VALID is fuzzylite 5's PREVIOUS), terms by class name,
``RANGE`` in ``FUZZIFY``, ``ACCU`` in ``DEFUZZIFY``, hedges and ``any`` in rules. adaptfuzz's own,
written only when needed: ``RESOLUTION := n;`` (samples of an integral defuzzifier other than
100), ``SAMPLES := n;`` (MATLAB's discrete defuzzification on n points, both ends included),
``ACTIVATION : <fuzzylite activation>;`` and ``FIRING_THRESHOLD := t;``.

As in fuzzylite, a rule fires when its degree reaches 1e-6, an input without ``RANGE`` ranges
over (-inf, inf), an output with no default gives NaN, and a repeated term name refers to the
first term of that name.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

from ..errors import ExportError, ParameterError
from ._common import FUZZYLITE_THRESHOLD, FormatError, Lines, build_system, fmt_number, no_extensions, parse_number, read_text, with_no_rule_fired

__all__ = ["read_fcl", "write_fcl", "loads_fcl", "dumps_fcl", "parse_fcl"]

DEFAULT_RESOLUTION = 100

_TNORM = {"MIN": "Minimum", "PROD": "AlgebraicProduct", "BDIF": "BoundedDifference", "DPROD": "DrasticProduct",
          "EPROD": "EinsteinProduct", "HPROD": "HamacherProduct", "NMIN": "NilpotentMinimum"}
_SNORM = {"MAX": "Maximum", "ASUM": "AlgebraicSum", "BSUM": "BoundedSum", "NSUM": "NormalizedSum",
          "DSUM": "DrasticSum", "ESUM": "EinsteinSum", "HSUM": "HamacherSum", "NMAX": "NilpotentMaximum",
          "SUM": "UnboundedSum"}
_DEFUZZ = {"COG": "Centroid", "COA": "Bisector", "LM": "SmallestOfMaximum", "RM": "LargestOfMaximum",
           "MM": "MeanOfMaximum", "COGS": "WeightedAverage", "COGSS": "WeightedSum",
           "BIS": "Bisector", "SOM": "SmallestOfMaximum", "LOM": "LargestOfMaximum", "MOM": "MeanOfMaximum"}
_TNORM_BACK = {v: k for k, v in _TNORM.items()}
_SNORM_BACK = {v: k for k, v in _SNORM.items()}
_DEFUZZ_BACK = {"Centroid": "COG", "Bisector": "COA", "SmallestOfMaximum": "LM", "LargestOfMaximum": "RM",
                "MeanOfMaximum": "MM", "WeightedAverage": "COGS", "WeightedSum": "COGSS"}
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*$")


def _strip_comments(text: str, lines: Lines) -> list[tuple[int, str]]:
    """(line number, code) pairs with comments removed; ``(* *)`` may span lines."""
    out = []
    depth_start = None
    for n, raw in enumerate(text.splitlines(), start=1):
        code = []
        i = 0
        while i < len(raw):
            if depth_start is not None:
                j = raw.find("*)", i)
                if j < 0:
                    i = len(raw)
                    continue
                depth_start, i = None, j + 2
                continue
            if raw.startswith("(*", i):
                depth_start, i = n, i + 2
                continue
            if raw.startswith("//", i) or raw[i] == "#":
                break
            code.append(raw[i])
            i += 1
        out.append((n, "".join(code).strip()))
    if depth_start is not None:
        raise lines.error(depth_start, "comment '(*' is not closed by '*)'")
    return out


def _statements(code: list[tuple[int, str]]):
    """(line number, statement) pairs: a line holds one statement or several ended by ';'
    (fuzzylite writes a RULE without its ';')."""
    for n, line in code:
        for stmt in line.split(";"):
            if stmt.strip():
                yield n, stmt.strip()


def _norm(value: str, table: dict, kind: str, lines: Lines, n: int, key: str) -> str | None:
    v = value.strip()
    if v.upper() in ("", "NONE"):
        return None
    if v.upper() in table:
        return table[v.upper()]
    if v in table.values():
        return v
    raise lines.error(n, f"{key}: unknown {kind} {v!r} (expected one of {', '.join(table)})")


def _term(name: str, value: str, lines: Lines, n: int) -> dict:
    v = value.strip()
    if not _NAME.match(name):
        raise lines.error(n, f"TERM: {name!r} is not a name")
    if v.startswith("("):
        points = re.findall(r"\(\s*([^,()]+?)\s*,\s*([^,()]+?)\s*\)", v)
        if not points or re.sub(r"\(\s*[^,()]+?\s*,\s*[^,()]+?\s*\)", "", v).strip():
            raise lines.error(n, f"TERM {name}: expected points '(x, y) (x, y) ...', got {v!r}")
        try:
            params = [parse_number(p) for xy in points for p in xy]
        except ValueError as e:
            raise lines.error(n, f"TERM {name}: {e}") from None
        return {"name": name, "kind": "Discrete", "params": params, "text": ""}
    try:
        return {"name": name, "kind": "Constant", "params": [parse_number(v)], "text": ""}
    except ValueError:
        pass
    parts = v.split(None, 1)
    if not parts:
        raise lines.error(n, f"TERM {name}: no value")
    kind, rest = parts[0], parts[1] if len(parts) > 1 else ""
    if kind == "Function":
        return {"name": name, "kind": kind, "params": [], "text": rest.strip()}
    try:
        params = [parse_number(p) for p in rest.split()]
    except ValueError as e:
        raise lines.error(n, f"TERM {name}: parameter {e}") from None
    return {"name": name, "kind": kind, "params": params, "text": ""}


_KEYWORD = re.compile(r"(?<![\w.])(IF|THEN|IS|AND|OR|NOT|WITH|ANY)(?![\w.])", re.I)


def _rule_text(text: str) -> str:
    """fuzzylite's rule text: keywords in lower case."""
    return _KEYWORD.sub(lambda m: m.group(1).lower(), text.strip())


def parse_fcl(text: str, path: str | Path = "<string>", resolution: int | None = None):
    """Parse FCL text into a specification dict, without building the system.

    Parameters
    ----------
    text : str
        The FCL text.
    path : str or Path, default "<string>"
        The source, named in errors.
    resolution : int, optional
        Samples of the integral defuzzifiers, over the file's (``RESOLUTION``, ``SAMPLES``; else 100).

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
        When ``resolution`` is not an integer >= 2.
    """
    if resolution is not None and (isinstance(resolution, bool) or not isinstance(resolution, int) or resolution < 2):
        raise ParameterError(f"resolution: must be an integer >= 2, got {resolution!r}", "resolution",
                             f"must be an integer >= 2, got {resolution!r}")
    lines = Lines(path)
    spec: dict = {"name": "", "inputs": [], "outputs": [], "rule_blocks": [], "firing_threshold": FUZZYLITE_THRESHOLD}
    declared: dict[str, tuple[str, int]] = {}
    block = None       # FUNCTION_BLOCK, VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK
    current: dict | None = None
    samples: dict[int, tuple[str, int, int]] = {}
    seen_fb = ended = False
    block_accu: list[tuple[str | None, int]] = []

    def open_variable(kind: str, name: str, n: int) -> dict:
        if name not in declared:
            raise lines.error(n, f"{kind} {name}: not declared in VAR_{'INPUT' if kind == 'FUZZIFY' else 'OUTPUT'}")
        want = "input" if kind == "FUZZIFY" else "output"
        if declared[name][0] != want:
            raise lines.error(n, f"{kind} {name}: {name} is declared as an {declared[name][0]}")
        group = spec["inputs"] if want == "input" else spec["outputs"]
        if any(v["name"] == name for v in group):
            raise lines.error(n, f"{kind} {name}: a second {kind} block for {name}")
        if want == "input":
            v = {"name": name, "enabled": True, "range": (-math.inf, math.inf), "lock_range": False,
                 "fuzzifier": "singleton", "terms": []}
        else:
            v = {"name": name, "enabled": True, "range": (-math.inf, math.inf), "lock_range": False,
                 "aggregation": None, "defuzzifier": None, "default": math.nan, "lock_previous": False, "terms": []}
        group.append(v)
        lines.mark((want, name), n)
        lines.mark((want, len(group)), n)
        return v

    for n, stmt in _statements(_strip_comments(text, lines)):
        if not stmt:
            continue
        words = stmt.split()
        head = words[0].upper()
        if ended:
            raise lines.error(n, f"{stmt!r} after END_FUNCTION_BLOCK")
        if head == "FUNCTION_BLOCK":
            if seen_fb:
                raise lines.error(n, "a second FUNCTION_BLOCK")
            seen_fb, block = True, "FUNCTION_BLOCK"
            spec["name"] = " ".join(words[1:])
            lines.first = n
            continue
        if not seen_fb:
            raise lines.error(n, f"expected FUNCTION_BLOCK, got {stmt!r}")
        if head == "END_FUNCTION_BLOCK":
            if block != "FUNCTION_BLOCK":
                raise lines.error(n, f"END_FUNCTION_BLOCK inside {block} (missing its END_)")
            ended = True
            continue
        if block == "FUNCTION_BLOCK":
            if head in ("VAR_INPUT", "VAR_OUTPUT"):
                block = head
            elif head in ("FUZZIFY", "DEFUZZIFY"):
                if len(words) != 2:
                    raise lines.error(n, f"{head}: expected '{head} <variable>', got {stmt!r}")
                block, current = head, open_variable(head, words[1], n)
            elif head == "RULEBLOCK":
                block = head
                current = {"name": " ".join(words[1:]), "enabled": True, "conjunction": None, "disjunction": None,
                           "implication": None, "activation": "General", "rules": []}
                spec["rule_blocks"].append(current)
                lines.mark(("rule block", len(spec["rule_blocks"])), n)
            elif head == "FIRING_THRESHOLD":
                m = re.fullmatch(r"FIRING_THRESHOLD\s*:=\s*(\S+)", stmt, re.I)
                try:
                    spec["firing_threshold"] = parse_number(m.group(1) if m else "")
                except ValueError as e:
                    raise lines.error(n, f"FIRING_THRESHOLD: {e}") from None
            else:
                raise lines.error(n, f"unexpected {stmt!r} (expected VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, "
                                     "RULEBLOCK or END_FUNCTION_BLOCK)")
            continue
        if head == "END_VAR":
            if block not in ("VAR_INPUT", "VAR_OUTPUT"):
                raise lines.error(n, f"END_VAR inside {block}")
            block = "FUNCTION_BLOCK"
            continue
        if block in ("VAR_INPUT", "VAR_OUTPUT"):
            m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_.]*)\s*:\s*REAL", stmt, re.I)
            if not m:
                raise lines.error(n, f"{block}: expected 'name : REAL;', got {stmt!r}")
            if m.group(1) in declared:
                raise lines.error(n, f"{block}: {m.group(1)} is declared twice")
            declared[m.group(1)] = ("input" if block == "VAR_INPUT" else "output", n)
            continue
        end = {"FUZZIFY": "END_FUZZIFY", "DEFUZZIFY": "END_DEFUZZIFY", "RULEBLOCK": "END_RULEBLOCK"}[block]
        if head == end:
            block, current = "FUNCTION_BLOCK", None
            continue
        if head.startswith("END_"):
            raise lines.error(n, f"{head} inside {block} (expected {end})")
        if block == "RULEBLOCK":
            m = re.fullmatch(r"RULE\s*([^:]*?)\s*:\s*(.*)", stmt, re.I | re.S)
            if head.startswith("RULE") and m:
                rule = _rule_text(m.group(2))
                current["rules"].append(rule)
                lines.mark(("rule", rule), n)
                continue
            key, sep, value = stmt.partition(":")
            key = key.strip().upper()
            if not sep:
                raise lines.error(n, f"RULEBLOCK: expected 'KEY : value;' or 'RULE n : IF ...', got {stmt!r}")
            if key == "AND":
                current["conjunction"] = _norm(value, _TNORM, "t-norm", lines, n, key)
            elif key == "OR":
                current["disjunction"] = _norm(value, _SNORM, "s-norm", lines, n, key)
            elif key == "ACT":
                current["implication"] = _norm(value, _TNORM, "t-norm", lines, n, key)
            elif key == "ACCU":
                block_accu.append((_norm(value, _SNORM, "s-norm", lines, n, key), n))
            elif key == "ACTIVATION":
                current["activation"] = value.strip() or "General"
            elif key == "ENABLED":
                current["enabled"] = _flag(value, lines, n)
            else:
                raise lines.error(n, f"RULEBLOCK: unknown key {key!r} (expected AND, OR, ACT, ACCU, ENABLED or RULE)")
            continue
        # FUZZIFY / DEFUZZIFY
        m = re.fullmatch(r"TERM\s+(\S+)\s*:=\s*(.*)", stmt, re.I | re.S)
        if head == "TERM":
            if not m:
                raise lines.error(n, f"TERM: expected 'TERM name := value;', got {stmt!r}")
            t = _term(m.group(1), m.group(2), lines, n)
            current["terms"].append(t)
            lines.mark(("input" if block == "FUZZIFY" else "output", current["name"], t["name"]), n)
            continue
        m = re.fullmatch(r"([A-Za-z_]+)\s*(:=|:)\s*(.*)", stmt, re.S)
        if not m:
            raise lines.error(n, f"{block} {current['name']}: expected 'KEY : value;' or 'KEY := value;', got {stmt!r}")
        key, value = m.group(1).upper(), m.group(3).strip()
        if key == "RANGE":
            r = re.fullmatch(r"\(\s*(\S+)\s*\.\.\s*(\S+)\s*\)", value)
            try:
                if not r:
                    raise ValueError(f"expected (min .. max), got {value!r}")
                current["range"] = (parse_number(r.group(1)), parse_number(r.group(2)))
            except ValueError as e:
                raise lines.error(n, f"RANGE: {e}") from None
        elif key == "ENABLED":
            current["enabled"] = _flag(value, lines, n)
        elif key == "LOCK":
            for w in (x.strip().upper() for x in value.split("|")):
                if w == "RANGE":
                    current["lock_range"] = True
                elif w in ("PREVIOUS", "VALID") and block == "DEFUZZIFY":
                    current["lock_previous"] = True
                else:
                    raise lines.error(n, f"LOCK: unknown {w!r} (expected RANGE{', PREVIOUS or VALID' if block == 'DEFUZZIFY' else ''})")
        elif block == "DEFUZZIFY" and key == "METHOD":
            if value.upper() not in _DEFUZZ and value not in _DEFUZZ.values():
                raise lines.error(n, f"METHOD: unknown defuzzifier {value!r} (expected one of {', '.join(list(_DEFUZZ)[:7])})")
            current["defuzzifier"] = _DEFUZZ.get(value.upper(), value)
            lines.mark(("method", current["name"]), n)
        elif block == "DEFUZZIFY" and key == "ACCU":
            current["aggregation"] = _norm(value, _SNORM, "s-norm", lines, n, key)
        elif block == "DEFUZZIFY" and key == "DEFAULT":
            v, _, nc = value.partition("|")
            if nc and nc.strip().upper() != "NC":
                raise lines.error(n, f"DEFAULT: expected 'value' or 'value | NC', got {value!r}")
            try:
                current["default"] = parse_number(v)
            except ValueError as e:
                raise lines.error(n, f"DEFAULT: {e}") from None
            if nc:
                current["lock_previous"] = True
        elif block == "DEFUZZIFY" and key in ("RESOLUTION", "SAMPLES"):
            try:
                k = parse_number(value)
                if not (k == int(k) and k >= 2):
                    raise ValueError(f"must be a whole number >= 2, got {value}")
            except ValueError as e:
                raise lines.error(n, f"{key}: {e}") from None
            samples[id(current)] = (key, int(k), n)
        else:
            raise lines.error(n, f"{block} {current['name']}: unknown key {key!r}")
    if not seen_fb:
        raise lines.error(1, "no FUNCTION_BLOCK")
    if not ended:
        raise lines.error(len(text.splitlines()) or 1, "missing END_FUNCTION_BLOCK" if block == "FUNCTION_BLOCK"
                          else f"missing END_{block.replace('VAR_INPUT', 'VAR').replace('VAR_OUTPUT', 'VAR')}")
    for name, (kind, n) in declared.items():
        group = spec["inputs"] if kind == "input" else spec["outputs"]
        if not any(v["name"] == name for v in group):
            raise lines.error(n, f"{name} is declared but has no {'FUZZIFY' if kind == 'input' else 'DEFUZZIFY'} block")
    for o in spec["outputs"]:
        if block_accu and o["aggregation"] is None:
            o["aggregation"] = block_accu[0][0]
        d = o["defuzzifier"]
        key, k, _ = samples.get(id(o), ("RESOLUTION", None, 0))
        if d is None:
            continue
        if d in ("WeightedAverage", "WeightedSum"):
            o["defuzzifier"] = f"{d} Automatic"
        elif key == "SAMPLES":
            o["defuzzifier"] = f"Discrete{d} {k if resolution is None else resolution}"
        else:
            o["defuzzifier"] = f"{d} {resolution or k or DEFAULT_RESOLUTION}"
    return spec, lines


def _flag(value: str, lines: Lines, n: int) -> bool:
    v = value.strip().upper()
    if v in ("TRUE", "1"):
        return True
    if v in ("FALSE", "0"):
        return False
    raise lines.error(n, f"ENABLED: expected TRUE or FALSE, got {value.strip()!r}")


def read_fcl(path: str | Path, resolution: int | None = None, no_rule_fired=None):
    """Read an IEC 61131-7 FCL file into a `FuzzySystem` (fuzzylite's semantics).

    Parameters
    ----------
    path : str or Path
        The .fcl file (UTF-8).
    resolution : int, optional
        Samples of the integral defuzzifiers, over the file's (``RESOLUTION``, ``SAMPLES``; else 100).
    no_rule_fired : str, float or dict, optional
        As for `adaptfuzz.io.read_fis`.

    Returns
    -------
    FuzzySystem
        The system.

    Raises
    ------
    FormatError
        When the file is not UTF-8 or is malformed, naming the file and line.
    """
    path, text = read_text(path)
    return loads_fcl(text, path, resolution=resolution, no_rule_fired=no_rule_fired)


def loads_fcl(text: str, path: str | Path = "<string>", resolution: int | None = None, no_rule_fired=None):
    """A `FuzzySystem` from FCL text.

    Parameters
    ----------
    text : str
        The FCL text.
    path : str or Path, default "<string>"
        Only names the source in errors.
    resolution : int, optional
        As for `read_fcl`.
    no_rule_fired : str, float or dict, optional
        As for `adaptfuzz.io.read_fis`.

    Returns
    -------
    FuzzySystem
        The system.

    Raises
    ------
    FormatError
        When the text is malformed, naming the line.
    """
    spec, lines = parse_fcl(text, path, resolution)
    return with_no_rule_fired(build_system(spec, lines), no_rule_fired)


# ---------------------------------------------------------------- writing

def _term_text(t: dict) -> str:
    kind, p = t["kind"], t["params"]
    if kind == "Function":
        return f"Function {t['text']}"
    if kind == "Constant" and len(p) == 1:
        return fmt_number(p[0])
    if kind == "Discrete" and len(p) % 2 == 0 and p:
        return " ".join(f"({fmt_number(p[i])}, {fmt_number(p[i + 1])})" for i in range(0, len(p), 2))
    return f"{kind} {' '.join(fmt_number(v) for v in p)}".rstrip()


def dumps_fcl(system) -> str:
    """The FCL text of a fuzzy system.

    Parameters
    ----------
    system : FuzzySystem or dict
        The system, or its specification dict (`FuzzySystem.spec`).

    Returns
    -------
    str
        The FCL text, numbers at full precision.

    Raises
    ------
    ExportError
        When an input or output has no FCL form (non-singleton fuzzification, a defuzzifier
        FCL does not name), naming it.
    """
    spec = system if isinstance(system, dict) else system.spec()
    no_extensions(spec, "FCL")
    ind = "  "
    out = [f"FUNCTION_BLOCK {spec.get('name', '')}".rstrip(), ""]
    if spec.get("firing_threshold", FUZZYLITE_THRESHOLD) != FUZZYLITE_THRESHOLD:
        out += [f"FIRING_THRESHOLD := {fmt_number(spec['firing_threshold'])};", ""]
    out.append("VAR_INPUT")
    out += [f"{ind}{v['name']} : REAL;" for v in spec["inputs"]]
    out += ["END_VAR", "", "VAR_OUTPUT"]
    out += [f"{ind}{v['name']} : REAL;" for v in spec["outputs"]]
    out += ["END_VAR", ""]

    def common(v):
        if not v.get("enabled", True):
            out.append(f"{ind}ENABLED : FALSE;")
        lo, hi = v["range"]
        out.append(f"{ind}RANGE := ({fmt_number(lo)} .. {fmt_number(hi)});")
        out.extend(f"{ind}TERM {t['name']} := {_term_text(t)};" for t in v["terms"])

    for v in spec["inputs"]:
        if v.get("fuzzifier", "singleton") != "singleton":
            raise ExportError(f"input {v['name']!r}", "non-singleton fuzzification has no FCL form")
        out.append(f"FUZZIFY {v['name']}")
        common(v)
        if v.get("lock_range"):
            out.append(f"{ind}LOCK : RANGE;")
        out += ["END_FUZZIFY", ""]
    for v in spec["outputs"]:
        out.append(f"DEFUZZIFY {v['name']}")
        common(v)
        d = (v.get("defuzzifier") or "").split()
        if d:
            name = d[0]
            discrete = name.startswith("Discrete")
            base = name[len("Discrete"):] if discrete else name
            if base not in _DEFUZZ_BACK:
                raise ExportError(f"output {v['name']!r}", f"{name} has no FCL form")
            out.append(f"{ind}METHOD : {_DEFUZZ_BACK[base]};")
            if discrete:
                out.append(f"{ind}SAMPLES := {d[1]};")
            elif len(d) > 1 and d[1].isdigit() and int(d[1]) != DEFAULT_RESOLUTION:
                out.append(f"{ind}RESOLUTION := {d[1]};")
            elif len(d) > 1 and not d[1].isdigit() and d[1] != "Automatic":
                # COGS reads back as Automatic: the same when every term is of the named kind
                crisp = [t["kind"] in ("Constant", "Linear", "Function") for t in v["terms"]]
                if not all(crisp) if d[1] == "TakagiSugeno" else any(crisp):
                    raise ExportError(f"output {v['name']!r}", f"{' '.join(d)} over these terms has no FCL form "
                                      "(COGS infers Takagi-Sugeno or Tsukamoto per term)")
        if v.get("aggregation"):
            out.append(f"{ind}ACCU : {_SNORM_BACK[v['aggregation']]};")
        nc = " | NC" if v.get("lock_previous") else ""
        out.append(f"{ind}DEFAULT := {fmt_number(v.get('default', math.nan))}{nc};")
        if v.get("lock_range"):
            out.append(f"{ind}LOCK : RANGE;")
        out += ["END_DEFUZZIFY", ""]
    for b in spec.get("rule_blocks", []):
        out.append(f"RULEBLOCK {b.get('name', '')}".rstrip())
        if not b.get("enabled", True):
            out.append(f"{ind}ENABLED : FALSE;")
        for key, field, table in (("AND", "conjunction", _TNORM_BACK), ("OR", "disjunction", _SNORM_BACK),
                                  ("ACT", "implication", _TNORM_BACK)):
            if b.get(field):
                out.append(f"{ind}{key} : {table[b[field]]};")
        if (b.get("activation") or "General") != "General":
            out.append(f"{ind}ACTIVATION : {b['activation']};")
        out.extend(f"{ind}RULE {k + 1} : {r.split('#', 1)[0].strip()};" for k, r in enumerate(b["rules"]))
        out += ["END_RULEBLOCK", ""]
    out.append("END_FUNCTION_BLOCK")
    return "\n".join(out) + "\n"


def write_fcl(system, path: str | Path) -> None:
    """Write a fuzzy system as an FCL file (numbers at full precision).

    Parameters
    ----------
    system : FuzzySystem or dict
        The system, or its specification dict.
    path : str or Path
        The file to write (UTF-8).
    """
    Path(path).write_text(dumps_fcl(system), encoding="utf-8")
