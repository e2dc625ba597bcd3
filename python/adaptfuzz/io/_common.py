"""Shared pieces of the file formats: the error type, numbers, and mapping core errors to lines."""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

from .. import _core

#: fuzzylite's tolerance: a rule whose degree is below it does not fire (the readers set it).
FUZZYLITE_THRESHOLD = 1e-6

__all__ = ["FUZZYLITE_THRESHOLD", "FormatError", "Lines", "read_text", "fmt_number", "parse_number", "build_system",
           "SEMANTICS", "with_no_rule_fired", "no_extensions"]

#: How a file's numbers are meant: MATLAB's evalfis or fuzzylite's engine.
SEMANTICS = ("matlab", "fuzzylite")


from ..errors import ExportError, FormatError, ParameterError


def parse_number(text: str) -> float:
    """A float as fuzzylite and MATLAB write them (also nan, inf, -inf); ValueError otherwise."""
    t = text.strip()
    low = t.lower()
    if low in ("nan", "+nan", "-nan"):
        return math.nan
    if low in ("inf", "+inf", "infinity"):
        return math.inf
    if low in ("-inf", "-infinity"):
        return -math.inf
    if not re.fullmatch(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?", t):
        raise ValueError(f"{text!r} is not a number")
    return float(t)


def fmt_number(v: float) -> str:
    """Shortest text that reads back to the same float."""
    v = float(v)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    if v == int(v) and abs(v) < 1e15:
        return f"{int(v)}.0" if v != 0 or math.copysign(1, v) > 0 else "-0.0"
    return repr(v)


class Lines:
    """Where each part of a system was read, to name the line of a core error."""

    def __init__(self, path: str | Path):
        self.path = str(path)
        self.where: dict[tuple, int] = {}
        self.first = 1

    def mark(self, key: tuple, line: int) -> None:
        self.where.setdefault(key, line)

    def error(self, line: int, reason: str) -> FormatError:
        return FormatError(self.path, line, reason)

    def locate(self, message: str, field: str) -> int:
        m = re.search(r'in rule "(.*)"\)?$', message)
        if m and ("rule", m.group(1)) in self.where:
            return self.where[("rule", m.group(1))]
        m = re.match(r'(input|output) "([^"]*)"(?: term "([^"]*)")?', field or message)
        if m:
            kind, var, term = m.groups()
            if term is not None and (kind, var, term) in self.where:
                return self.where[(kind, var, term)]
            if (kind, var) in self.where:
                return self.where[(kind, var)]
        m = re.match(r"(input|output|rule block) (\d+)", field or message)
        if m and (m.group(1), int(m.group(2))) in self.where:
            return self.where[(m.group(1), int(m.group(2)))]
        m = re.search(r"blocks (\d+)[^,]* and", message)
        if m and ("rule block", int(m.group(1))) in self.where:
            return self.where[("rule block", int(m.group(1)))]
        return self.first


def build_system(spec: dict, lines: Lines):
    """The core FuzzySystem of ``spec``; a core validation error becomes a FormatError at its line."""
    try:
        return _core.FuzzySystem(spec)
    except ParameterError as e:
        message, field = str(e), e.field
        raise lines.error(lines.locate(message, field), message) from None


def with_no_rule_fired(system, policy):
    """A system with a no-rule-fired policy applied.

    Parameters
    ----------
    system : FuzzySystem
        The system.
    policy : str, float, dict or None
        None (keep the file's), one policy for every output ("midpoint", "nan", "previous" or a
        number, the default value), or a dict from output name to policy.

    Returns
    -------
    FuzzySystem
        ``system`` itself for None, else a copy with the policy.

    Raises
    ------
    ParameterError
        When a policy or an output name is invalid.
    """
    if policy is None:
        return system
    if isinstance(policy, dict):
        for name, p in policy.items():
            system = system.with_no_rule_fired(p, name)
        return system
    return system.with_no_rule_fired(policy)


#: The largest fuzzy-system file read (bytes; ``ADAPTFUZZ_MAX_FILE_BYTES``).
MAX_FILE_BYTES = 64 * 2 ** 20


def read_text(path: str | Path) -> tuple[Path, str]:
    """The text of a fuzzy-system file, which must be UTF-8.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    path : Path
        The file as a `Path`.
    text : str
        Its text.

    Raises
    ------
    FormatError
        When the file is not UTF-8 (line 1, with the byte), or larger than the file budget
        (``ADAPTFUZZ_MAX_FILE_BYTES``, 64 MiB by default): at most that many bytes and one are
        read, so an endless file (a pipe, a device) is refused too.
    """
    path = Path(path)
    raw = os.environ.get("ADAPTFUZZ_MAX_FILE_BYTES", "").strip()
    try:
        most = int(float(raw)) if raw else MAX_FILE_BYTES
    except ValueError:
        raise FormatError(path, 1, f"ADAPTFUZZ_MAX_FILE_BYTES must be a number of bytes, got {raw!r}") from None
    with open(path, "rb") as f:
        data = f.read(most + 1)
    if len(data) > most:
        raise FormatError(path, 1, f"the file is larger than the budget of {most:,} bytes (a fuzzy system is a few kB): "
                                   "is it the right file? Raise ADAPTFUZZ_MAX_FILE_BYTES to read it")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise FormatError(path, 1, f"not UTF-8 text ({e.reason} at byte {e.start})") from None
    # the newlines as a text-mode read gives them (universal newlines)
    return path, text.replace("\r\n", "\n").replace("\r", "\n")


def no_extensions(spec: dict, fmt: str) -> None:
    """Refuse what `fmt` cannot say: NormFunction norms, HedgeFunction hedges, exact defuzzification."""
    for b in spec.get("rule_blocks", []):
        for key in ("conjunction", "disjunction", "implication"):
            if (b.get(key) or "").startswith("NormFunction"):
                raise ExportError(f"rule block {b.get('name') or ''}".rstrip(), f"{key} {b[key]!r} has no {fmt} form")
    for o in spec["outputs"]:
        if (o.get("aggregation") or "").startswith("NormFunction"):
            raise ExportError(f"output {o['name']!r}", f"aggregation {o['aggregation']!r} has no {fmt} form")
        if (o.get("defuzzifier") or "").endswith(" exact"):
            raise ExportError(f"output {o['name']!r}", f"exact defuzzification has no {fmt} form")
    if spec.get("hedges"):
        raise ExportError("hedges", f"hedge functions ({', '.join(spec['hedges'])}) have no {fmt} form")
