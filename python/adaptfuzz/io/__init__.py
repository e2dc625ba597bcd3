"""Fuzzy-system files: MATLAB .fis and fuzzylite .fll.

>>> from adaptfuzz import io
>>> system = io.read_fll("tipper.fll")          # or io.read_fis("tipper.fis", resolution=200)
>>> system.evaluate([[5.0, 5.0]])
>>> io.write_fis(system, "tipper.fis")

Malformed files raise :class:`FormatError` (a ``ValueError``) naming the file and the line.
"""

from __future__ import annotations

from pathlib import Path

from ._common import FormatError
from .fis import DEFAULT_RESOLUTION, dumps_fis, loads_fis, read_fis, write_fis
from .fll import dumps_fll, loads_fll, read_fll, write_fll

__all__ = ["FormatError", "DEFAULT_RESOLUTION", "read_fis", "read_fll", "write_fis", "write_fll",
           "loads_fis", "loads_fll", "dumps_fis", "dumps_fll", "read_system", "write_system"]


def read_system(path: str | Path, resolution: int | None = None):
    """Read a .fis or .fll file, by extension."""
    suffix = Path(path).suffix.lower()
    if suffix == ".fis":
        return read_fis(path, resolution)
    if suffix == ".fll":
        return read_fll(path)
    raise ValueError(f"{path}: unknown fuzzy-system format {suffix!r} (expected .fis or .fll)")


def write_system(system, path: str | Path) -> None:
    """Write a .fis or .fll file, by extension."""
    suffix = Path(path).suffix.lower()
    if suffix == ".fis":
        return write_fis(system, path)
    if suffix == ".fll":
        return write_fll(system, path)
    raise ValueError(f"{path}: unknown fuzzy-system format {suffix!r} (expected .fis or .fll)")
