"""adaptfuzz: Lyapunov-based adaptive fuzzy control (Chaoui & Gualous) with a Rust core.

>>> import adaptfuzz
>>> result = adaptfuzz.simulate(adaptfuzz.Experiment.load("paper"))
>>> result.status, round(result.metrics["rms_e1_steady"], 5)
('ok', 0.00082)

The public names are imported on first use (PEP 562), so that ``import adaptfuzz`` and a command
that needs only part of the package do not pay for the rest (the tuning search, the file
readers, the analysis modules).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from . import _core
from ._core import FuzzySystem
from .errors import AdaptfuzzError, ConfigError, DesignError, ExportError, FormatError, ParameterError
from .version import __version__

if TYPE_CHECKING:
    from . import analysis, controllers, design, fuzzy, io, metrics, plants, signals
    from .config import Experiment, build_controller
    from .simulation import Result, simulate, simulate_many
    from .reports import tune

__all__ = ["Experiment", "build_controller", "simulate", "simulate_many", "Result", "AdaptfuzzError", "ConfigError", "ParameterError",
           "DesignError", "FormatError", "ExportError", "FuzzySystem", "plants", "controllers", "signals", "fuzzy", "io",
           "design", "metrics", "analysis", "tune"]

#: The public modules, imported on first access.
_MODULES = frozenset({"plants", "controllers", "signals", "fuzzy", "io", "design", "metrics", "analysis"})

#: The public names defined in a module of the package, imported from it on first access.
_NAMES = {"Experiment": "config", "build_controller": "config", "Result": "simulation", "simulate": "simulation",
          "simulate_many": "simulation", "tune": "reports"}


def __getattr__(name: str):
    if name in _MODULES:
        return importlib.import_module(f"{__name__}.{name}")
    if name in _NAMES:
        value = getattr(importlib.import_module(f"{__name__}.{_NAMES[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
