"""Controllers and the fuzzy systems they adapt (core classes)."""

from ._core import AdaptiveFuzzyController, Controller, GridFls, TriangularPartition

__all__ = ["Controller", "AdaptiveFuzzyController", "GridFls", "TriangularPartition"]
