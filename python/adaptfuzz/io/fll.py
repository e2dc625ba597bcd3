"""fuzzylite's FuzzyLite Language (.fll): read and write.

Sections ``Engine:``, ``InputVariable:``, ``OutputVariable:`` and ``RuleBlock:``, each followed by
``key: value`` lines (indentation optional, ``#`` starts a comment). As in fuzzylite, a rule fires only when its degree reaches 1e-6
(``firing_threshold`` of the spec). Keys of fuzzylite 5
(``accumulation``, ``lock-valid``, an ``activation`` naming a t-norm) are read as their
fuzzylite 6 counterparts (``aggregation``, ``lock-previous``, ``implication``).
"""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import ParameterError
from ._common import FUZZYLITE_THRESHOLD, FormatError, Lines, build_system, fmt_number, parse_number, read_text

__all__ = ["read_fll", "write_fll", "loads_fll", "dumps_fll", "parse_fll"]

_TNORMS = {"Minimum", "AlgebraicProduct", "BoundedDifference", "DrasticProduct", "EinsteinProduct",
           "HamacherProduct", "NilpotentMinimum"}
_SECTIONS = ("Engine", "InputVariable", "OutputVariable", "RuleBlock")
_KEYS = {
    "Engine": {"description", "firing-threshold", "hedge"},
    "InputVariable": {"description", "enabled", "range", "lock-range", "term", "fuzzifier"},
    "OutputVariable": {"description", "enabled", "range", "lock-range", "aggregation", "accumulation",
                       "defuzzifier", "default", "lock-previous", "lock-valid", "term"},
    "RuleBlock": {"description", "enabled", "conjunction", "disjunction", "implication", "activation", "rule"},
}


def _bool(text: str, lines: Lines, n: int, key: str) -> bool:
    t = text.strip().lower()
    if t in ("true", "1"):
        return True
    if t in ("false", "0"):
        return False
    raise lines.error(n, f"{key}: expected true or false, got {text.strip()!r}")


def _none(text: str) -> str | None:
    t = text.strip()
    return None if t in ("", "none") else t


def parse_fll(text: str, path: str | Path = "<string>"):
    """Parse FLL text into a specification dict, without building the system.

    Parameters
    ----------
    text : str
        The FLL text.
    path : str or Path, default "<string>"
        The source, named in errors.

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
    """
    lines = Lines(path)
    spec: dict = {"name": "", "inputs": [], "outputs": [], "rule_blocks": [], "firing_threshold": FUZZYLITE_THRESHOLD}
    section = None
    current: dict | None = None
    seen_engine = False
    for n, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        key, sep, value = line.partition(":")
        key = key.strip()
        if not sep:
            raise lines.error(n, f"expected 'key: value', got {line!r}")
        if key in _SECTIONS:
            name = value.strip()
            section = key
            if key == "Engine":
                if seen_engine:
                    raise lines.error(n, "a second Engine section")
                seen_engine = True
                spec["name"] = name
                lines.first = n
                current = None
            elif key == "InputVariable":
                current = {"name": name, "enabled": True, "range": (0.0, 1.0), "lock_range": False,
                           "fuzzifier": "singleton", "terms": []}
                spec["inputs"].append(current)
                lines.mark(("input", name), n)
                lines.mark(("input", len(spec["inputs"])), n)
            elif key == "OutputVariable":
                current = {"name": name, "enabled": True, "range": (0.0, 1.0), "lock_range": False,
                           "aggregation": None, "defuzzifier": None, "default": math.nan,
                           "lock_previous": False, "terms": []}
                spec["outputs"].append(current)
                lines.mark(("output", name), n)
                lines.mark(("output", len(spec["outputs"])), n)
            else:
                current = {"name": name, "enabled": True, "conjunction": None, "disjunction": None,
                           "implication": None, "activation": "General", "rules": []}
                spec["rule_blocks"].append(current)
                lines.mark(("rule block", len(spec["rule_blocks"])), n)
            continue
        if section is None:
            raise lines.error(n, f"{key!r} outside of any section (expected Engine:, InputVariable:, "
                                 "OutputVariable: or RuleBlock:)")
        if key not in _KEYS[section]:
            raise lines.error(n, f"unknown key {key!r} in {section} (expected one of "
                                 f"{', '.join(sorted(_KEYS[section]))})")
        if key == "description":
            continue
        if key == "hedge":  # adaptfuzz extension: `hedge: NAME HedgeFunction EXPRESSION` (fuzzylite writes none)
            parts = value.split(None, 2)
            if len(parts) != 3 or parts[1] != "HedgeFunction":
                raise lines.error(n, f"hedge: expected 'hedge: NAME HedgeFunction EXPRESSION', got {value.strip()!r}")
            spec.setdefault("hedges", {})[parts[0]] = parts[2].strip()
            lines.mark(("hedge", parts[0]), n)
            continue
        if key == "firing-threshold":  # adaptfuzz extension, written only when not fuzzylite's 1e-6
            try:
                spec["firing_threshold"] = parse_number(value)
            except ValueError as e:
                raise lines.error(n, f"firing-threshold: {e}") from None
            continue
        v = value.strip()
        if key == "enabled":
            current["enabled"] = _bool(v, lines, n, key)
        elif key == "range":
            parts = v.split()
            try:
                if len(parts) != 2:
                    raise ValueError(f"expected two numbers, got {len(parts)}")
                current["range"] = (parse_number(parts[0]), parse_number(parts[1]))
            except ValueError as e:
                raise lines.error(n, f"range: {e}") from None
        elif key == "fuzzifier":  # adaptfuzz extension: non-singleton fuzzification
            current["fuzzifier"] = v
        elif key == "lock-range":
            current["lock_range"] = _bool(v, lines, n, key)
        elif key in ("lock-previous", "lock-valid"):
            current["lock_previous"] = _bool(v, lines, n, key)
        elif key in ("aggregation", "accumulation"):
            current["aggregation"] = _none(v)
        elif key == "defuzzifier":
            current["defuzzifier"] = _none(v)
        elif key == "default":
            try:
                current["default"] = parse_number(v)
            except ValueError as e:
                raise lines.error(n, f"default: {e}") from None
        elif key in ("conjunction", "disjunction", "implication"):
            current[key] = _none(v)
        elif key == "activation":
            if v in _TNORMS:  # fuzzylite 5: the activation was the implication
                current["implication"] = v
            else:
                current["activation"] = v or "General"
        elif key == "rule":
            current["rules"].append(v)
            lines.mark(("rule", v), n)
        elif key == "term":
            parts = v.split(None, 2)
            if len(parts) < 2:
                raise lines.error(n, f"term: expected 'term: NAME TYPE parameters...', got {v!r}")
            tname, kind = parts[0], parts[1]
            rest = parts[2] if len(parts) > 2 else ""
            term = {"name": tname, "kind": kind, "params": [], "text": ""}
            if kind == "Function":
                term["text"] = rest.strip()
            else:
                try:
                    term["params"] = [parse_number(p) for p in rest.split()]
                except ValueError as e:
                    raise lines.error(n, f"term {tname}: parameter {e}") from None
            current["terms"].append(term)
            kindvar = "input" if section == "InputVariable" else "output"
            lines.mark((kindvar, current["name"], tname), n)
    if not seen_engine and not (spec["inputs"] or spec["outputs"]):
        raise lines.error(1, "no Engine, InputVariable or OutputVariable section")
    return spec, lines


DIALECTS = {"fuzzylite": "fmod", "pyfuzzylite": "floored"}
"""Who wrote a .fll file, and what ``%`` means in its Function terms: C++ fuzzylite's ``fmod``
(the sign of the dividend) or pyfuzzylite's numpy ``remainder`` (the sign of the divisor)."""


def _remainder(dialect: str) -> str:
    if dialect not in DIALECTS:
        raise ParameterError(f"dialect: must be 'fuzzylite' or 'pyfuzzylite', got {dialect!r}", "dialect",
                             f"must be 'fuzzylite' or 'pyfuzzylite', got {dialect!r}")
    return DIALECTS[dialect]


def read_fll(path: str | Path, dialect: str = "fuzzylite"):
    """Read a fuzzylite .fll file into a `FuzzySystem`.

    Parameters
    ----------
    path : str or Path
        The .fll file (UTF-8).
    dialect : {"fuzzylite", "pyfuzzylite"}, default "fuzzylite"
        Whose semantics the file has: ``%`` in Function terms is C's ``fmod`` for fuzzylite,
        numpy's floored ``remainder`` for pyfuzzylite.

    Returns
    -------
    FuzzySystem
        The system.

    Raises
    ------
    FormatError
        When the file is not UTF-8 or is malformed, naming the file and line.
    ParameterError
        When ``dialect`` is neither "fuzzylite" nor "pyfuzzylite".
    """
    path, text = read_text(path)
    return loads_fll(text, path, dialect=dialect)


def loads_fll(text: str, path: str | Path = "<string>", dialect: str = "fuzzylite"):
    """A `FuzzySystem` from FLL text.

    Parameters
    ----------
    text : str
        The FLL text.
    path : str or Path, default "<string>"
        Only names the source in errors.
    dialect : {"fuzzylite", "pyfuzzylite"}, default "fuzzylite"
        As for `read_fll`.

    Returns
    -------
    FuzzySystem
        The system.

    Raises
    ------
    FormatError
        When the text is malformed, naming the line.
    ParameterError
        When ``dialect`` is neither "fuzzylite" nor "pyfuzzylite".
    """
    remainder = _remainder(dialect)
    spec, lines = parse_fll(text, path)
    spec["remainder"] = remainder
    return build_system(spec, lines)


def _bool_text(b: bool) -> str:
    return "true" if b else "false"


def dumps_fll(system) -> str:
    """The FLL text of a fuzzy system.

    Parameters
    ----------
    system : FuzzySystem or dict
        The system, or its specification dict (`FuzzySystem.spec`).

    Returns
    -------
    str
        The FLL text, numbers at full precision.
    """
    spec = system if isinstance(system, dict) else system.spec()
    out = [f"Engine: {spec.get('name', '')}"]
    if spec.get("firing_threshold", FUZZYLITE_THRESHOLD) != FUZZYLITE_THRESHOLD:
        out.append(f"  firing-threshold: {fmt_number(spec['firing_threshold'])}")
    for name, text in spec.get("hedges", {}).items():
        out.append(f"  hedge: {name} HedgeFunction {text}")

    def terms(v):
        for t in v["terms"]:
            if t["kind"] == "Function":
                if list(t.get("params") or []) not in ([], [1.0]):
                    raise ParameterError(f"term {t['name']}: a Function's height cannot be written in FLL (fuzzylite's "
                                         "Function has none)", "system", "a Function's height has no FLL form")
                out.append(f"  term: {t['name']} Function {t['text']}")
            else:
                params = " ".join(fmt_number(p) for p in t["params"])
                out.append(f"  term: {t['name']} {t['kind']} {params}".rstrip())

    for v in spec["inputs"]:
        out += [f"InputVariable: {v['name']}", f"  enabled: {_bool_text(v.get('enabled', True))}",
                f"  range: {fmt_number(v['range'][0])} {fmt_number(v['range'][1])}",
                f"  lock-range: {_bool_text(v.get('lock_range', False))}"]
        if v.get("fuzzifier", "singleton") != "singleton":
            out.append(f"  fuzzifier: {v['fuzzifier']}")
        terms(v)
    for v in spec["outputs"]:
        out += [f"OutputVariable: {v['name']}", f"  enabled: {_bool_text(v.get('enabled', True))}",
                f"  range: {fmt_number(v['range'][0])} {fmt_number(v['range'][1])}",
                f"  lock-range: {_bool_text(v.get('lock_range', False))}",
                f"  aggregation: {v.get('aggregation') or 'none'}",
                f"  defuzzifier: {v.get('defuzzifier') or 'none'}",
                f"  default: {fmt_number(v.get('default', math.nan))}",
                f"  lock-previous: {_bool_text(v.get('lock_previous', False))}"]
        terms(v)
    for b in spec.get("rule_blocks", []):
        out += [f"RuleBlock: {b.get('name', '')}".rstrip(), f"  enabled: {_bool_text(b.get('enabled', True))}",
                f"  conjunction: {b.get('conjunction') or 'none'}",
                f"  disjunction: {b.get('disjunction') or 'none'}",
                f"  implication: {b.get('implication') or 'none'}",
                f"  activation: {b.get('activation') or 'General'}"]
        out += [f"  rule: {r}" for r in b["rules"]]
    return "\n".join(out) + "\n"


def write_fll(system, path: str | Path) -> None:
    """Write a fuzzy system as a fuzzylite .fll file (numbers at full precision).

    Parameters
    ----------
    system : FuzzySystem or dict
        The system, or its specification dict.
    path : str or Path
        The file to write (UTF-8).
    """
    Path(path).write_text(dumps_fll(system), encoding="utf-8")
