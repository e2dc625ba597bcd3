"""Fuzzy-system files: MATLAB .fis, fuzzylite .fll and IEC 61131-7 FCL.

>>> from adaptfuzz import io
>>> system = io.read_fis("tipper.fis")          # doctest: +SKIP
>>> system = io.read_fis("tipper.fis", semantics="fuzzylite", resolution=200)  # doctest: +SKIP
>>> system.evaluate([[5.0, 5.0]])               # doctest: +SKIP
>>> io.write_fcl(system, "tipper.fcl")          # doctest: +SKIP

A .fis is read as MATLAB means it by default (``semantics="matlab"``: evalfis's numbers) or as
fuzzylite reads it (``semantics="fuzzylite"``); .fll and .fcl follow fuzzylite. Malformed files
raise `FormatError` (a ``ValueError``) naming the file and the line.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import ParameterError
from ._common import SEMANTICS, FormatError, with_no_rule_fired
from .fcl import dumps_fcl, loads_fcl, read_fcl, write_fcl
from .fis import DEFAULT_RESOLUTION, MATLAB_SAMPLE_POINTS, dumps_fis, loads_fis, read_fis, write_fis
from .fll import dumps_fll, loads_fll, read_fll, write_fll

__all__ = ["FormatError", "DEFAULT_RESOLUTION", "MATLAB_SAMPLE_POINTS", "SEMANTICS", "read_fis", "read_fll",
           "read_fcl", "write_fis", "write_fll", "write_fcl", "loads_fis", "loads_fll", "loads_fcl", "dumps_fis",
           "dumps_fll", "dumps_fcl", "read_system", "write_system", "with_no_rule_fired"]

_FORMATS = ".fis, .fll or .fcl"


def read_system(path: str | Path, resolution: int | None = None, semantics: str | None = None, no_rule_fired=None):
    """Read a .fis, .fll or .fcl file, by extension.

    Parameters
    ----------
    path : str or Path
        The file; its suffix selects the reader.
    resolution : int, optional
        Samples of the integral defuzzifiers (see `read_fis`, `read_fcl`; a .fll carries its own).
    semantics : {"matlab", "fuzzylite"}, optional
        None: the file's own (MATLAB's for .fis). Applies to .fis; .fll and .fcl are fuzzylite's
        and take only "fuzzylite".
    no_rule_fired : str, float or dict, optional
        What an output gives when no rule activates it (see `read_fis`).

    Returns
    -------
    FuzzySystem
        The system.

    Raises
    ------
    ParameterError
        When the suffix is none of .fis, .fll and .fcl, ``semantics`` is invalid or "matlab"
        for a fuzzylite file.
    FormatError
        When the file is malformed.
    """
    suffix = Path(path).suffix.lower()
    if semantics is not None and semantics not in SEMANTICS:
        raise ParameterError(f"semantics: must be 'matlab' or 'fuzzylite', got {semantics!r}", "semantics",
                             f"must be 'matlab' or 'fuzzylite', got {semantics!r}")
    if suffix == ".fis":
        return read_fis(path, semantics=semantics or "matlab", resolution=resolution, no_rule_fired=no_rule_fired)
    if suffix in (".fll", ".fcl"):
        if semantics == "matlab":
            raise ParameterError(f"semantics: {path} is a fuzzylite {suffix} file; 'matlab' applies to .fis only",
                                 "semantics", f"'matlab' applies to .fis only, not {suffix}")
        if suffix == ".fll":
            return with_no_rule_fired(read_fll(path), no_rule_fired)
        return read_fcl(path, resolution=resolution, no_rule_fired=no_rule_fired)
    raise _unknown_format(path, suffix)


def _unknown_format(path, suffix: str) -> ParameterError:
    reason = f"unknown fuzzy-system format {suffix!r} (expected {_FORMATS})"
    return ParameterError(f"{path}: {reason}", "path", reason)


def write_system(system, path: str | Path) -> None:
    """Write a .fis, .fll or .fcl file, by extension.

    Parameters
    ----------
    system : FuzzySystem or dict
        The system, or its specification dict.
    path : str or Path
        The file; its suffix selects the writer.

    Returns
    -------
    None
        The file is written.

    Raises
    ------
    ParameterError
        When the suffix is none of .fis, .fll and .fcl.
    ExportError
        When the system has no form in the format the suffix names.
    """
    suffix = Path(path).suffix.lower()
    if suffix == ".fis":
        return write_fis(system, path)
    if suffix == ".fll":
        return write_fll(system, path)
    if suffix == ".fcl":
        return write_fcl(system, path)
    raise _unknown_format(path, suffix)
