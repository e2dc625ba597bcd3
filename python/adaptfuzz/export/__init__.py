"""Code generation from a designed controller: C99 (`adaptfuzz.export.c`) and FMI co-simulation units
(`adaptfuzz.export.fmu`), rendered from the C templates shipped in ``templates/`` (`adaptfuzz.export.render`)."""

from .c import export_c
from .fmu import export_fmu

__all__ = ["export_c", "export_fmu"]
